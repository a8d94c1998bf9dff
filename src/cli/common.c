/* common.c — small helpers shared by the command files: error printing, option-value and argument checks,
 * loading the variant. */
#include "rbs/cli.h"
#include "rbs/variant.h"

#include <dlfcn.h>

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <signal.h>
#include <unistd.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int rbs_cli_exit_code(int status)
{
    switch (status) {
    case RBS_OK: return RBS_EXIT_OK;
    case RBS_EINVAL:
    case RBS_EPARSE: return RBS_EXIT_USAGE;
    case RBS_EIO: return RBS_EXIT_USAGE; /* a missing/unreadable input file is an input error */
    case RBS_EWRITE: return RBS_EXIT_RUNTIME; /* an output could not be written (disk full, I/O error) */
    case RBS_EBUSY: return RBS_EXIT_RUNTIME;  /* the output folder is locked by another run */
    default: return RBS_EXIT_RUNTIME;
    }
}

void rbs_cli_error(const rbs_error *err)
{
    fprintf(stderr, "rbsreport: %s\n", err && err->msg[0] ? err->msg : "unknown error");
}

void rbs_cli_errorf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("rbsreport: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

int rbs_cli_double(const char *opt, const char *s, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (end != s && *end == '\0' && errno == ERANGE) { /* a number, but not representable as a normal double */
        rbs_cli_errorf("option %s: \"%s\" %s", opt, s,
                       isinf(v) ? "overflows (larger than the largest double, 1.8e308)"
                       : v == 0.0 ? "underflows (nonzero but smaller than the smallest double: it would read as 0)"
                                  : "is subnormal (below the smallest normal double, 2.2e-308)");
        return RBS_EINVAL;
    }
    if (end == s || *end != '\0' || !isfinite(v)) {
        rbs_cli_errorf("option %s: \"%s\" is not a finite number", opt, s);
        return RBS_EINVAL;
    }
    *out = v;
    return RBS_OK;
}

int rbs_cli_speed(const char *opt, const char *s, double *out)
{
    double v = NAN;
    const int r = rbs_variant_parse_speed(s, &v); /* the file's reading of "<number> [rad/s|rpm]" */
    if (r == RBS_OK && isfinite(v)) {
        *out = v;
        return RBS_OK;
    }
    const char *u = s;
    while (isspace((unsigned char)*u))
        u++;
    const char *n0 = u;
    while (*u && (isdigit((unsigned char)*u) || strchr(".eE+-", *u)))
        u++;
    char num[64];
    snprintf(num, sizeof num, "%.*s", (int)(u - n0), n0);
    while (isspace((unsigned char)*u))
        u++;
    double tmp;
    if (r == RBS_EINVAL) /* a number and an unknown unit */
        rbs_cli_errorf("option %s: \"%s\": unknown unit \"%s\" (allowed rad/s, the default, or rpm)", opt, s, u);
    else if (!num[0] || rbs_cli_double(opt, num, &tmp) == RBS_OK) /* else rbs_cli_double said what is wrong */
        rbs_cli_errorf("option %s: \"%s\" is not a speed (a finite number, optionally with rad/s or rpm)", opt, s);
    return RBS_EINVAL;
}

int rbs_cli_uint(const char *opt, const char *s, unsigned *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE || v < 0 || v > 10000000) {
        rbs_cli_errorf("option %s: \"%s\" is not a whole number in 0 .. 10000000", opt, s);
        return RBS_EINVAL;
    }
    *out = (unsigned)v;
    return RBS_OK;
}

char *rbs_cli_method_names(char *buf, size_t len, const char *sep)
{
    int ids[RBS_MAX_METHODS];
    const size_t n = rbs_method_ids_ranked(ids, RBS_MAX_METHODS);
    if (len)
        buf[0] = '\0';
    for (size_t k = 0; k < n && len; k++) {
        const size_t u = strlen(buf);
        snprintf(buf + u, len - u, "%s%s", k ? sep : "", rbs_method_name(ids[k]));
    }
    return buf;
}

int rbs_cli_threads(const char *s, unsigned *out)
{
    unsigned u;
    if (rbs_cli_uint("--threads", s, &u) != RBS_OK)
        return RBS_EINVAL;
    if (u < 1 || u > 256) {
        rbs_cli_errorf("--threads %u: allowed 1 .. 256", u);
        return RBS_EINVAL;
    }
    *out = u;
    return RBS_OK;
}

void rbs_cli_pin_blas_threads(void)
{
    /* OpenBLAS splits even the small LU of the RBF fit over the cores it sees, and its rounding then
     * depends on that count: the same input gave critical speeds differing in the 13th digit on 1 and
     * 2 cores. One BLAS thread makes results the same bytes whatever machine size or MPI binding; the
     * sweep's parallelism is OpenMP (and MPI) over work items. Looked up at run time so that any BLAS
     * (reference LAPACK has no threads) works. */
    void (*set)(int) = (void (*)(int))dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    if (set)
        set(1);
}

void rbs_cli_sibling(const char *file, const char *name, char *out, size_t len)
{
    const char *slash = strrchr(file, '/');
    if (slash)
        snprintf(out, len, "%.*s/%s", (int)(slash - file), file, name);
    else
        snprintf(out, len, "%s", name);
}

static int one_variant(const char *cmd, int argc, int first, void (*usage)(FILE *))
{
    if (first == argc - 1)
        return RBS_EXIT_OK;
    rbs_cli_errorf("%s: exactly one VARIANT.ini expected", cmd);
    usage(stderr);
    return RBS_EXIT_USAGE;
}

static int check_speed(const char *cmd, double speed)
{
    if (isnan(speed)) {
        rbs_cli_errorf("%s: --speed is required, allowed 0 < OMEGA <= 1e5 rad/s", cmd);
        return RBS_EXIT_USAGE;
    }
    if (!(speed > 0.0 && speed <= 1e5)) {
        rbs_cli_errorf("%s: --speed %g out of range, allowed 0 < OMEGA <= 1e5 rad/s", cmd, speed);
        return RBS_EXIT_USAGE;
    }
    return RBS_EXIT_OK;
}

int rbs_cli_speed_variant(const char *cmd, int argc, char **argv, int first, double speed, void (*usage)(FILE *),
                          int (*check)(const void *ctx), const void *ctx, struct rbs_variant *v)
{
    int ex = one_variant(cmd, argc, first, usage);
    if (ex == RBS_EXIT_OK)
        ex = check_speed(cmd, speed);
    if (ex == RBS_EXIT_OK && check)
        ex = check(ctx);
    if (ex != RBS_EXIT_OK)
        return ex;
    rbs_error err;
    rbs_error_clear(&err);
    const int st = rbs_variant_load(v, argv[first], &err);
    if (st != RBS_OK)
        rbs_cli_error(&err);
    return rbs_cli_exit_code(st);
}

int rbs_cli_option_error(const char *cmd, int c, const char *opt, void (*usage)(FILE *))
{
    if (c == ':') {
        rbs_cli_errorf("%s: option %s needs a value", cmd, opt);
    } else {
        rbs_cli_errorf("%s: unknown option %s", cmd, opt);
        usage(stderr);
    }
    return RBS_EXIT_USAGE;
}

void rbs_cli_sidecar(const char *json, char *out, size_t len)
{
    const size_t n = strlen(json);
    if (n > 5 && !strcmp(json + n - 5, ".json"))
        snprintf(out, len, "%.*s.bin", (int)(n - 5), json);
    else
        snprintf(out, len, "%s.bin", json);
}

const char *rbs_cli_bad_option(int c, int argc, char **argv)
{
    const char *prev = optind >= 1 && optind - 1 < argc ? argv[optind - 1] : "?";
    if (c == ':' || !optopt)
        return prev; /* a missing value, or an unknown long option: the element getopt just passed */
    /* an unknown short option: getopt stays on its element while more letters follow ("-x.ini"), so the
     * element is the previous one only when it is a cluster of short options holding the letter */
    if (prev[0] == '-' && prev[1] && prev[1] != '-' && strchr(prev + 1, optopt))
        return prev;
    return optind < argc ? argv[optind] : prev;
}

void rbs_cli_guard_stdio(void)
{
    /* A closed 0, 1 or 2 would be the next file opened (a lock, a temporary results file) and the
     * printed table would land in it: put /dev/null there, read-only, so writes to it fail (EBADF) and
     * are reported as lost output rather than silently succeeding. */
    for (int fd = 0; fd <= 2; fd++)
        if (fcntl(fd, F_GETFD) < 0 && errno == EBADF) {
            const int n = open("/dev/null", O_RDONLY | O_CLOEXEC);
            if (n >= 0 && n != fd) {
                dup2(n, fd);
                close(n);
            }
        }
    /* a reader that went away (`| head`) is an EPIPE write error, handled where it happens; the batch of
     * `run` goes on and the exit code says the output was lost (rbs_cli_stdout_status) */
    signal(SIGPIPE, SIG_IGN);
}

int rbs_cli_stdout_status(int code)
{
    errno = 0;
    const int flush_failed = fflush(stdout) != 0;
    const int e = errno;
    if (!flush_failed && !ferror(stdout))
        return code;
    rbs_cli_errorf("standard output: write failed: %s; the printed output is incomplete (files written are "
                   "complete)",
                   flush_failed && e ? strerror(e) : "an earlier write was lost");
    return code == RBS_EXIT_OK || code == RBS_EXIT_REGRESSION ? RBS_EXIT_RUNTIME : code;
}
