/* rbs/error.h — status codes and the caller-owned error context.
 *
 * Every fallible function of librbs returns an int status (RBS_OK = 0) and, on failure, fills the
 * rbs_error the caller passed (may be NULL: then only the status is returned). No function of the
 * library prints, exits or aborts.
 *
 * First error wins: a context that holds a failure (status != RBS_OK) keeps its status and message until
 * rbs_error_clear empties it; rbs_error_set on it changes nothing and only returns the status it is given.
 * The message a caller sees is therefore the first failure's (the cause), never a later one's it brought
 * about. A context starts cleared (RBS_ERROR_INIT or rbs_error_clear) before its first use; code that
 * recovers from a failure it let a callee record (a retry, a fallback), or that words a callee's failure
 * anew, calls rbs_error_clear before it goes on or sets its own message. */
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
    int status;                 /* the first failure's status since the last clear, RBS_OK when none */
    char msg[RBS_ERRMSG_LEN];   /* its human-readable message, no trailing newline */
} rbs_error;

/* A cleared context, for an initialiser: rbs_error e = RBS_ERROR_INIT; */
#define RBS_ERROR_INIT {RBS_OK, ""}

/* Reset to "no error": the one call that lets the next rbs_error_set record a new failure. Accepts NULL. */
void rbs_error_clear(rbs_error *err);

/* Record status and a printf-style message when err holds no failure yet (status RBS_OK); when it holds one,
 * leave it (first error wins, see above). Returns status either way, so callers can
 * `return rbs_error_set(...)`. Accepts err == NULL. */
int rbs_error_set(rbs_error *err, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Prefix the held message with "prefix: " (e.g. a file name) when err is not NULL, the held status unchanged;
 * returns status, the status of the failure being prefixed (so `return rbs_error_prefix(err, st, ...)` keeps
 * it, err NULL too). */
int rbs_error_prefix(rbs_error *err, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Short name of a status code ("invalid input", "parse error", ...; "unknown error" for other values). */
const char *rbs_status_name(int status);

#endif
