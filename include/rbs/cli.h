/* rbs/cli.h — the command-line commands (src/cli/cmd_*.c). Each returns a process exit code:
 * 0 ok, 1 runtime failure, 2 usage or input error, 3 regression found (compare). Messages go to stderr
 * and start with "rbsreport:". */
#ifndef RBS_CLI_H
#define RBS_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "rbs/error.h"

enum { RBS_EXIT_OK = 0, RBS_EXIT_RUNTIME = 1, RBS_EXIT_USAGE = 2, RBS_EXIT_REGRESSION = 3 };

#include "rbs/version.h"

int rbs_cmd_coeffs(int argc, char **argv);
int rbs_cmd_simulate(int argc, char **argv);
int rbs_cmd_sweep(int argc, char **argv);
int rbs_cmd_render(int argc, char **argv);
int rbs_cmd_run(int argc, char **argv);
int rbs_cmd_figures(int argc, char **argv);
int rbs_cmd_compare(int argc, char **argv);

/* Map a library status to an exit code (input errors -> 2, others -> 1). */
int rbs_cli_exit_code(int status);

/* Print "rbsreport: <msg>" to stderr. */
void rbs_cli_error(const rbs_error *err);
void rbs_cli_errorf(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* One BLAS thread for the whole process (results must not depend on the core count). Call first in main. */
void rbs_cli_pin_blas_threads(void);

/* out = the path of `name` in the folder of `file` ("DIR/results.json", "report.pdf" -> "DIR/report.pdf"). */
void rbs_cli_sibling(const char *file, const char *name, char *out, size_t len);

/* The message of a getopt failure (c == ':' a missing value, else an unknown option; opt = argv[optind - 1];
 * usage is printed for an unknown option) and RBS_EXIT_USAGE. */
int rbs_cli_option_error(const char *cmd, int c, const char *opt, void (*usage)(FILE *));

/* RBS_EXIT_OK when exactly one argument (the VARIANT.ini) follows the options (first = optind), else the
 * message "CMD: exactly one VARIANT.ini expected", the usage on stderr and RBS_EXIT_USAGE. */
int rbs_cli_one_variant(const char *cmd, int argc, int first, void (*usage)(FILE *));

/* RBS_EXIT_OK when --speed was given (speed not NaN) and 0 < speed <= 1e5 rad/s, else the message and
 * RBS_EXIT_USAGE. */
int rbs_cli_check_speed(const char *cmd, double speed);

/* rbs_variant_load(v, path, err) after clearing err; on failure prints the error and returns its status. */
struct rbs_variant;
int rbs_cli_load_variant(struct rbs_variant *v, const char *path, rbs_error *err);

/* Parse a finite double / positive whole number from an option argument; prints the error itself. */
int rbs_cli_double(const char *opt, const char *s, double *out);
int rbs_cli_uint(const char *opt, const char *s, unsigned *out);

#endif
