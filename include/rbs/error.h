/* rbs/error.h — status codes and the caller-owned error context.
 *
 * Every fallible function of librbs returns an int status (RBS_OK = 0) and, on failure, fills the
 * rbs_error the caller passed (may be NULL: then only the status is returned). No function of the
 * library prints, exits or aborts. */
#ifndef RBS_ERROR_H
#define RBS_ERROR_H

#include <stddef.h>

enum {
    RBS_OK = 0,
    RBS_EINVAL = 1,   /* bad argument or bad input value (usage / input error) */
    RBS_ENOMEM = 2,   /* allocation failed */
    RBS_EIO = 3,      /* file could not be read or written */
    RBS_EPARSE = 4,   /* malformed input file */
    RBS_ENUMERIC = 5, /* a numerical method failed (singular system, no convergence) */
    RBS_ELIB = 6,     /* a third-party library reported an error */
    RBS_EINTR = 7,    /* interrupted by a signal */
    RBS_EWRITE = 8,   /* an output could not be written (disk full, I/O error): exit 1 */
    RBS_EBUSY = 9,    /* an output folder is locked by another run */
    RBS_INTEG_DOMAIN = 10 /* the integrated state left the model's domain (the RHS kept refusing it) */
};

#define RBS_ERRMSG_LEN 1024

typedef struct rbs_error {
    int status;                 /* last status set, RBS_OK when none */
    char msg[RBS_ERRMSG_LEN];   /* human-readable message, no trailing newline */
} rbs_error;

/* Reset to "no error". Accepts NULL. */
void rbs_error_clear(rbs_error *err);

/* Record status and a printf-style message; returns status so callers can `return rbs_error_set(...)`.
 * Accepts err == NULL. */
int rbs_error_set(rbs_error *err, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Prefix the current message with "prefix: " (e.g. a file name) when err is not NULL; returns status, the
 * status of the failure being prefixed (so `return rbs_error_prefix(err, st, ...)` keeps it, err NULL too). */
int rbs_error_prefix(rbs_error *err, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Short name of a status code ("invalid input", "parse error", ...; "unknown error" for other values). */
const char *rbs_status_name(int status);

#endif
