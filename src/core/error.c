/* error.c — the caller-owned error context of librbs (see rbs/error.h).
 * Purpose: one status and one message per failure, filled where the failure is found.
 * Method: first error wins (issue 19), the convention of the canvas (canvas.c rbs_cv_fail): once a context
 * holds a failure, rbs_error_set leaves it as it is and only returns the status it is given, so the message
 * a caller prints is the one of the first failure, not that of a later, more general one it caused; only
 * rbs_error_clear empties it (a retry that recovered, or a caller that words the same failure anew, clears
 * before it sets). rbs_error_prefix adds context to the message held. Formatting only: no I/O, no global state.
 * References: GLib's GError (g_set_error on a set error keeps the first); doc/method.md has no part here. */
#include "rbs/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void rbs_error_clear(rbs_error *err)
{
    if (!err)
        return;
    err->status = RBS_OK;
    err->msg[0] = '\0';
}

int rbs_error_set(rbs_error *err, int status, const char *fmt, ...)
{
    if (!err || err->status != RBS_OK) /* first error wins: a held failure is kept */
        return status;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->status = status;
    return status;
}

int rbs_error_prefix(rbs_error *err, int status, const char *fmt, ...)
{
    if (!err)
        return status;
    char pre[RBS_ERRMSG_LEN], old[RBS_ERRMSG_LEN];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(pre, sizeof pre, fmt, ap);
    va_end(ap);
    memcpy(old, err->msg, sizeof old);
    snprintf(err->msg, sizeof err->msg, "%s: %s", pre, old);
    return status;
}

const char *rbs_status_name(int status)
{
    switch (status) {
    case RBS_OK: return "ok";
    case RBS_EINVAL: return "invalid input";
    case RBS_ENOMEM: return "out of memory";
    case RBS_EIO: return "I/O error";
    case RBS_EPARSE: return "parse error";
    case RBS_ENUMERIC: return "numerical failure";
    case RBS_ELIB: return "library error";
    case RBS_EINTR: return "interrupted";
    case RBS_EWRITE: return "write error";
    case RBS_EBUSY: return "busy";
    case RBS_INTEG_DOMAIN: return "state outside the model's domain";
    default: return "unknown error";
    }
}
