/* atomic.c — temporary file + rename, so an interrupted or failing run never leaves a half-written
 * output (issue 5). The temporary name starts with '.' and ends in a random suffix from mkstemp. */
#include "rbs/atomic.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int rbs_atomic_open(rbs_atomic *a, const char *path, rbs_error *err)
{
    memset(a, 0, sizeof *a);
    if (strlen(path) >= sizeof a->path)
        return rbs_error_set(err, RBS_EINVAL, "output path too long: %s", path);
    snprintf(a->path, sizeof a->path, "%s", path);
    const char *slash = strrchr(path, '/');
    if (slash)
        snprintf(a->tmp, sizeof a->tmp, "%.*s/.%s.XXXXXX", (int)(slash - path), path, slash + 1);
    else
        snprintf(a->tmp, sizeof a->tmp, ".%s.XXXXXX", path);
    int fd = mkstemp(a->tmp);
    if (fd < 0) {
        int e = errno;
        a->tmp[0] = '\0';
        return rbs_error_set(err, RBS_EIO, "%s: cannot create a temporary file: %s", path, strerror(e));
    }
    fchmod(fd, 0644);
    a->f = fdopen(fd, "wb");
    if (!a->f) {
        close(fd);
        unlink(a->tmp);
        a->tmp[0] = '\0';
        return rbs_error_set(err, RBS_EIO, "%s: fdopen failed", path);
    }
    return RBS_OK;
}

int rbs_atomic_commit(rbs_atomic *a, rbs_error *err)
{
    if (!a->f)
        return rbs_error_set(err, RBS_EIO, "%s: not open", a->path);
    int bad = fflush(a->f) != 0 || ferror(a->f);
    if (!bad)
        bad = fsync(fileno(a->f)) != 0;
    bad |= fclose(a->f) != 0;
    a->f = NULL;
    if (bad) {
        int e = errno;
        unlink(a->tmp);
        a->tmp[0] = '\0';
        return rbs_error_set(err, RBS_EIO, "%s: write failed: %s", a->path, strerror(e));
    }
    if (rename(a->tmp, a->path) != 0) {
        int e = errno;
        unlink(a->tmp);
        a->tmp[0] = '\0';
        return rbs_error_set(err, RBS_EIO, "%s: rename failed: %s", a->path, strerror(e));
    }
    a->tmp[0] = '\0';
    return RBS_OK;
}

void rbs_atomic_abort(rbs_atomic *a)
{
    if (a->f) {
        fclose(a->f);
        a->f = NULL;
    }
    if (a->tmp[0]) {
        unlink(a->tmp);
        a->tmp[0] = '\0';
    }
}

int rbs_mkdir_p(const char *dir, rbs_error *err)
{
    char buf[4096];
    if (strlen(dir) >= sizeof buf)
        return rbs_error_set(err, RBS_EINVAL, "directory path too long");
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(buf, 0755) != 0 && errno != EEXIST)
            return rbs_error_set(err, RBS_EIO, "%s: cannot create directory: %s", buf, strerror(errno));
        *p = '/';
    }
    if (mkdir(buf, 0755) != 0 && errno != EEXIST)
        return rbs_error_set(err, RBS_EIO, "%s: cannot create directory: %s", buf, strerror(errno));
    return RBS_OK;
}
