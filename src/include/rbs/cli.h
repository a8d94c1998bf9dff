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
int rbs_cmd_seal(int argc, char **argv);
int rbs_cmd_samples(int argc, char **argv);

/* Read and parse a variant file without its samples table (rbs_variant_parse): for seal and samples. */
struct rbs_variant;
int rbs_cli_variant_parse_only(const char *path, struct rbs_variant *v, rbs_error *err);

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

/* The front of a command at one speed of one variant (coeffs, simulate), in this order: exactly one
 * argument (the VARIANT.ini, argv[first]) after the options, else "CMD: exactly one VARIANT.ini expected"
 * and the usage on stderr; --speed given (not NaN) and 0 < speed <= 1e5 rad/s; the command's own checks
 * (check(ctx) returns an exit code after printing its message; NULL: none); then the variant loaded into
 * v. Returns RBS_EXIT_OK with v loaded (release it with rbs_variant_release), else the exit code, the
 * message printed. */
struct rbs_variant;
int rbs_cli_speed_variant(const char *cmd, int argc, char **argv, int first, double speed, void (*usage)(FILE *),
                          int (*check)(const void *ctx), const void *ctx, struct rbs_variant *v);

/* The sidecar beside a results file (DIR/results.json -> DIR/results.bin), as rbs_results_write names it. */
void rbs_cli_sidecar(const char *json, char *out, size_t len);

/* The argument getopt_long complained about (c its return value ':' or '?'): the option missing a value,
 * the unknown long option, or the whole element holding an unknown short option ("-x.ini", not the
 * element before it). For rbs_cli_option_error. */
const char *rbs_cli_bad_option(int c, int argc, char **argv);

/* Start of main: file descriptors 0-2 that are closed are opened on /dev/null read-only (so a file the
 * command opens never becomes its standard output, and writes to a closed stdout still fail), and SIGPIPE
 * is ignored (a broken pipe is the write error EPIPE). */
void rbs_cli_guard_stdio(void);

/* End of main: flush standard output; when any write to it failed (closed, full, broken pipe) print
 * "standard output: write failed" and return RBS_EXIT_RUNTIME in place of 0 or 3 (an exit code of 2 or
 * 128+N is kept, it comes first). Else code. */
int rbs_cli_stdout_status(int code);

/* Parse a finite double / positive whole number from an option argument; prints the error itself. These
 * parse helpers return RBS_OK or RBS_EINVAL (the polarity of every parse helper, rbs/number.h too). */
int rbs_cli_double(const char *opt, const char *s, double *out);
int rbs_cli_uint(const char *opt, const char *s, unsigned *out);
/* A speed as the INI takes it: "<number> [rad/s|rpm]" (bare: rad/s), into rad/s; prints the error itself. */
int rbs_cli_speed(const char *opt, const char *s, double *out);
/* --threads N: a whole number 1 .. 256 (sweeps and the report's figures); prints the error itself. */
int rbs_cli_threads(const char *s, unsigned *out);
/* The registered methods' names in report order (rank: "vp", "traditional") joined by sep into buf (truncated
 * to len), for --method's help and messages ("vp|traditional", "vp, traditional"); returns buf. */
char *rbs_cli_method_names(char *buf, size_t len, const char *sep);

#endif
