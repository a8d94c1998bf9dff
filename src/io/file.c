/* file.c — the one file helper of the project (rbs/file.h): bounded whole-file reads, atomic writes,
 * output-path checks, results folders replaced as a whole under a lock, a growable buffer.
 *
 * Method. An output appears only complete: the bytes go to a temporary file `.NAME.XXXXXX` (mkstemp)
 * in the folder of the file being replaced, which is fsync'ed, renamed over the target, and the folder is
 * fsync'ed so the rename survives a crash. Before anything is written the target is checked with lstat:
 * a missing path or a regular file is replaced; a symlink is resolved (realpath) and its target replaced
 * beside the target, so the link stays a link; a device, FIFO, socket or folder is refused. A results
 * folder is a set: it is built in a temporary folder beside it and exchanged with the old one by
 * renameat2(RENAME_EXCHANGE) (Linux >= 3.15), or, where the file system lacks it, by two renames
 * (old -> .NAME.old-XXXXXX, new -> NAME; the second failing puts the old one back). Runs are serialised
 * by flock on `.NAME.lock` beside the folder (the folder's own inode changes at every swap). A folder
 * that cannot be swapped (a mount point: EBUSY, EXDEV) gets its set replaced inside it, results.json last,
 * under a marker (SET_MARKER below), so no mixed set is ever read. Outputs never destroy inputs: an
 * output that is an input by st_dev/st_ino (a link, a hard link) is refused (rbs_file_check_not_input).
 * References: POSIX mkstemp, fsync, rename, nftw, flock(2), renameat2(2). */
#define _GNU_SOURCE
#include "rbs/file.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

/* ------------------------------------------------------------------------------------------------ */
/* test-only fault injection                                                                        */

static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

/* RBS_TEST_FAULT=kind:NAME[,kind:NAME...] (see rbs/file.h): does one entry name this path? */
static int fault(const char *kind, const char *path)
{
    const char *f = getenv("RBS_TEST_FAULT");
    const size_t n = strlen(kind), bl = strlen(base_name(path));
    for (; f && *f; f = strchr(f, ',') ? strchr(f, ',') + 1 : NULL) {
        const char *end = strchr(f, ',');
        const size_t len = end ? (size_t)(end - f) : strlen(f);
        if (len == n + 1 + bl && !strncmp(f, kind, n) && f[n] == ':' && !strncmp(f + n + 1, base_name(path), bl))
            return 1;
    }
    return 0;
}

/* ------------------------------------------------------------------------------------------------ */
/* reading                                                                                          */

int rbs_file_read_named(const char *path, size_t max, const char *what, char **data, size_t *len, rbs_error *err)
{
    int st = rbs_file_read(path, max, data, len, err);
    if (st == RBS_OK || !err || !what || !path)
        return st;
    /* "PATH: reason" becomes "PATH: cannot read WHAT: reason" (the path once, then what it was for) */
    const size_t pl = strlen(path);
    if (!strncmp(err->msg, path, pl) && err->msg[pl] == ':' && err->msg[pl + 1] == ' ') {
        char reason[sizeof err->msg];
        snprintf(reason, sizeof reason, "%s", err->msg + pl + 2);
        rbs_error_clear(err); /* the same failure worded anew (first error wins otherwise) */
        rbs_error_set(err, st, "%s: cannot read %s: %s", path, what, reason);
    }
    return st;
}

int rbs_file_read(const char *path, size_t max, char **data, size_t *len, rbs_error *err)
{
    *data = NULL;
    *len = 0;
    if (!path || !path[0])
        return rbs_error_set(err, RBS_EINVAL, "empty file name");
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return rbs_error_set(err, RBS_EIO, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return rbs_error_set(err, RBS_EIO, "%s: cannot stat: %s", path, strerror(e));
    }
    if (S_ISDIR(st.st_mode)) {
        close(fd);
        return rbs_error_set(err, RBS_EIO, "%s: is a directory, not a file", path);
    }
    if (S_ISREG(st.st_mode) && (uintmax_t)st.st_size > (uintmax_t)max) {
        close(fd);
        return rbs_error_set(err, RBS_EINVAL, "%s: %jd bytes, larger than the limit of %zu bytes", path,
                             (intmax_t)st.st_size, max);
    }
    size_t cap = S_ISREG(st.st_mode) ? (size_t)st.st_size + 1 : (max < 65536 ? max + 1 : 65536), n = 0;
    char *buf = malloc(cap);
    if (!buf) {
        close(fd);
        return rbs_error_set(err, RBS_ENOMEM, "%s: out of memory reading %zu bytes", path, cap);
    }
    for (;;) {
        if (n + 1 >= cap) {
            if (n >= max) { /* full at the limit: one more byte would be too many */
                char c;
                ssize_t r;
                while ((r = read(fd, &c, 1)) < 0 && errno == EINTR)
                    ;
                if (r == 0)
                    break;
                free(buf);
                close(fd);
                return rbs_error_set(err, RBS_EINVAL, "%s: larger than the limit of %zu bytes", path, max);
            }
            size_t nc = cap * 2 > max + 1 ? max + 1 : cap * 2;
            char *b2 = realloc(buf, nc);
            if (!b2) {
                free(buf);
                close(fd);
                return rbs_error_set(err, RBS_ENOMEM, "%s: out of memory reading", path);
            }
            buf = b2;
            cap = nc;
        }
        ssize_t r = read(fd, buf + n, cap - 1 - n);
        if (r < 0) {
            if (errno == EINTR)
                continue;
            int e = errno;
            free(buf);
            close(fd);
            return rbs_error_set(err, RBS_EIO, "%s: read error: %s", path, strerror(e));
        }
        if (r == 0)
            break;
        n += (size_t)r;
    }
    close(fd);
    buf[n] = '\0';
    *data = buf;
    *len = n;
    return RBS_OK;
}

/* ------------------------------------------------------------------------------------------------ */
/* output paths                                                                                     */

static int split_dir_quiet(const char *dir, char *parent, size_t np, char *name, size_t nn);

static const char *kind_name(mode_t m)
{
    if (S_ISDIR(m)) return "a directory";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISSOCK(m)) return "a socket";
    return "not a regular file";
}

int rbs_file_check_output(const char *path, int allow_stdout, char *real, rbs_error *err)
{
    real[0] = '\0';
    if (!path || !path[0])
        return rbs_error_set(err, RBS_EINVAL, "output path is empty");
    if (!strcmp(path, "-")) {
        if (!allow_stdout)
            return rbs_error_set(err, RBS_EINVAL, "output \"-\" (standard output) is not possible here: give a path");
        snprintf(real, RBS_FILE_PATH_MAX, "-");
        return RBS_OK;
    }
    if (strlen(path) >= RBS_FILE_PATH_MAX)
        return rbs_error_set(err, RBS_EINVAL, "output path too long: %.200s...", path);
    struct stat st;
    if (lstat(path, &st) != 0) {
        if (errno == ENOENT) {
            snprintf(real, RBS_FILE_PATH_MAX, "%s", path);
            return RBS_OK;
        }
        return rbs_error_set(err, RBS_EINVAL, "%s: cannot check the output path: %s", path, strerror(errno));
    }
    if (S_ISLNK(st.st_mode)) {
        char *r = realpath(path, NULL);
        if (!r)
            return rbs_error_set(err, RBS_EINVAL,
                                 "%s: is a symbolic link whose target cannot be resolved (%s); refusing to replace "
                                 "the link",
                                 path, strerror(errno));
        int toolong = strlen(r) >= RBS_FILE_PATH_MAX;
        if (!toolong)
            snprintf(real, RBS_FILE_PATH_MAX, "%s", r);
        free(r);
        if (toolong)
            return rbs_error_set(err, RBS_EINVAL, "%s: link target path too long", path);
        if (stat(real, &st) != 0)
            return rbs_error_set(err, RBS_EINVAL, "%s: cannot check the link target %s: %s", path, real,
                                 strerror(errno));
        if (!S_ISREG(st.st_mode))
            return rbs_error_set(err, RBS_EINVAL, "%s: links to %s, which is %s; refusing to replace it", path, real,
                                 kind_name(st.st_mode));
        return RBS_OK;
    }
    if (!S_ISREG(st.st_mode))
        return rbs_error_set(err, RBS_EINVAL, "%s: exists and is %s; refusing to replace it (give a file name)",
                             path, kind_name(st.st_mode));
    snprintf(real, RBS_FILE_PATH_MAX, "%s", path);
    return RBS_OK;
}

int rbs_file_check_not_input(const char *out, const char *const *inputs, size_t n_inputs, rbs_error *err)
{
    struct stat so, si;
    if (!out || !out[0] || !strcmp(out, "-") || stat(out, &so) != 0)
        return RBS_OK; /* standard output, or a new file: no input can be it */
    for (size_t i = 0; i < n_inputs; i++) {
        const char *in = inputs[i];
        if (!in || !in[0] || !strcmp(in, "-") || stat(in, &si) != 0)
            continue;
        if (si.st_dev == so.st_dev && si.st_ino == so.st_ino)
            return rbs_error_set(err, RBS_EINVAL,
                                 "output %s is the input %s%s: writing it would destroy the input; nothing was "
                                 "done (give another output path)",
                                 out, in, strcmp(out, in) ? " (the same file, by a link or another name)" : "");
    }
    return RBS_OK;
}

int rbs_file_set_check_not_input(const char *dir, const char *const *names, size_t n_names,
                                 const char *const *inputs, size_t n_inputs, rbs_error *err)
{
    char p[RBS_FILE_PATH_MAX + 300];
    int st = RBS_OK;
    for (size_t k = 0; k < n_names && st == RBS_OK; k++) {
        snprintf(p, sizeof p, "%s/%s", dir, names[k]);
        st = rbs_file_check_not_input(p, inputs, n_inputs, err);
    }
    char parent[RBS_FILE_PATH_MAX], name[256];
    if (st == RBS_OK && split_dir_quiet(dir, parent, sizeof parent, name, sizeof name)) {
        snprintf(p, sizeof p, "%s/.%s.lock", parent, name); /* the lock file is removed at the end */
        st = rbs_file_check_not_input(p, inputs, n_inputs, err);
    }
    return st;
}

static void dir_of(const char *path, char *dir, size_t n)
{
    const char *s = strrchr(path, '/');
    if (!s)
        snprintf(dir, n, ".");
    else if (s == path)
        snprintf(dir, n, "/");
    else
        snprintf(dir, n, "%.*s", (int)(s - path), path);
}

/* fsync a folder so a rename in it is durable. Some file systems refuse fsync on a folder (EINVAL):
 * nothing more can be done there, that is not a failure. */
static int sync_dir(const char *dir)
{
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return errno;
    int e = fsync(fd) != 0 ? errno : 0;
    close(fd);
    return e == EINVAL || e == ENOTSUP ? 0 : e;
}

/* The process's file mode creation mask, read without changing it where the kernel shows it
 * (/proc/self/status "Umask:", Linux 4.7 and later); elsewhere umask(2) set and put back at once (files
 * are created by the main thread only). */
static mode_t current_umask(void)
{
    FILE *f = fopen("/proc/self/status", "re");
    if (f) {
        char line[256];
        unsigned int m;
        while (fgets(line, sizeof line, f))
            if (sscanf(line, "Umask: %o", &m) == 1) {
                fclose(f);
                return (mode_t)(m & 0777);
            }
        fclose(f);
    }
    const mode_t m = umask(022);
    umask(m);
    return m;
}

int rbs_file_open(rbs_file_out *o, const char *path, rbs_error *err)
{
    memset(o, 0, sizeof *o);
    int st = rbs_file_check_output(path, 1, o->path, err);
    if (st != RBS_OK)
        return st;
    if (!strcmp(o->path, "-")) {
        o->is_stdout = 1;
        o->f = stdout;
        return RBS_OK;
    }
    const char *b = base_name(o->path);
    if (b == o->path)
        snprintf(o->tmp, sizeof o->tmp, ".%s.XXXXXX", b);
    else
        snprintf(o->tmp, sizeof o->tmp, "%.*s.%s.XXXXXX", (int)(b - o->path), o->path, b);
    int fd = mkstemp(o->tmp);
    if (fd < 0) {
        int e = errno;
        o->tmp[0] = '\0';
        return rbs_error_set(err, RBS_EWRITE, "%s: cannot create a temporary file beside it: %s", o->path,
                             strerror(e));
    }
    /* a replaced file keeps its permission bits; a new one gets what open(2) would give it (0666 less the
     * umask), not mkstemp's 0600 */
    struct stat sb;
    mode_t mode = stat(o->path, &sb) == 0 ? (sb.st_mode & 07777) : (0666 & ~current_umask());
    if (fchmod(fd, mode) != 0) {
        int e = errno;
        close(fd);
        unlink(o->tmp);
        o->tmp[0] = '\0';
        return rbs_error_set(err, RBS_EWRITE, "%s: chmod of the temporary file: %s", o->path, strerror(e));
    }
    o->f = fdopen(fd, "wb");
    if (!o->f) {
        int e = errno;
        close(fd);
        unlink(o->tmp);
        o->tmp[0] = '\0';
        return rbs_error_set(err, RBS_EWRITE, "%s: fdopen: %s", o->path, strerror(e));
    }
    return RBS_OK;
}

int rbs_file_commit(rbs_file_out *o, rbs_error *err)
{
    if (!o->f)
        return rbs_error_set(err, RBS_EWRITE, "%s: not open for writing", o->path);
    if (o->is_stdout) {
        int bad = fflush(stdout) != 0 || ferror(stdout);
        int e = errno;
        o->f = NULL;
        if (bad)
            clearerr(stdout); /* reported here, with its cause: not again at exit */
        return bad ? rbs_error_set(err, RBS_EWRITE, "standard output: write failed: %s", strerror(e)) : RBS_OK;
    }
    int e = 0;
    if (fflush(o->f) != 0 || ferror(o->f))
        e = errno ? errno : EIO;
    if (!e && fault("write", o->path))
        e = ENOSPC;
    if (!e && fault("slow", o->path)) { /* a commit that takes a second, for a signal to land in it */
        fprintf(stderr, "rbsreport: test: committing %s\n", base_name(o->path));
        for (int i = 0; i < 20; i++)
            usleep(50000); /* a signal cuts one short, not the whole second */
    }
    if (!e && fsync(fileno(o->f)) != 0)
        e = errno;
    if (fclose(o->f) != 0 && !e)
        e = errno;
    o->f = NULL;
    if (!e && rename(o->tmp, o->path) != 0)
        e = errno;
    if (e) {
        unlink(o->tmp);
        o->tmp[0] = '\0';
        return rbs_error_set(err, RBS_EWRITE, "%s: write failed: %s", o->path, strerror(e));
    }
    o->tmp[0] = '\0';
    char dir[RBS_FILE_PATH_MAX];
    dir_of(o->path, dir, sizeof dir);
    if ((e = sync_dir(dir)) != 0)
        return rbs_error_set(err, RBS_EWRITE, "%s: fsync of the folder %s failed: %s", o->path, dir, strerror(e));
    return RBS_OK;
}

void rbs_file_abort(rbs_file_out *o)
{
    if (o->is_stdout) {
        o->f = NULL;
        return;
    }
    if (o->f) {
        fclose(o->f);
        o->f = NULL;
    }
    if (o->tmp[0]) {
        unlink(o->tmp);
        o->tmp[0] = '\0';
    }
}

int rbs_file_write(const char *path, const void *data, size_t len, rbs_error *err)
{
    rbs_file_out o;
    int st = rbs_file_open(&o, path, err);
    if (st != RBS_OK)
        return st;
    if (len && fwrite(data, 1, len, o.f) != len) {
        int e = errno;
        if (o.is_stdout)
            clearerr(stdout); /* reported here, with its cause: not again at exit */
        rbs_file_abort(&o);
        return rbs_error_set(err, RBS_EWRITE, "%s: write failed: %s", o.is_stdout ? "standard output" : o.path,
                             strerror(e));
    }
    st = rbs_file_commit(&o, err);
    if (st != RBS_OK)
        rbs_file_abort(&o);
    return st;
}

/* dir copied into buf (RBS_FILE_PATH_MAX bytes): not empty, not too long */
static int copy_dir(const char *dir, char *buf, rbs_error *err)
{
    if (!dir || !dir[0])
        return rbs_error_set(err, RBS_EINVAL, "output folder path is empty");
    if (strlen(dir) >= RBS_FILE_PATH_MAX)
        return rbs_error_set(err, RBS_EINVAL, "folder path too long: %.200s...", dir);
    snprintf(buf, RBS_FILE_PATH_MAX, "%s", dir);
    return RBS_OK;
}

int rbs_file_mkdir_p(const char *dir, rbs_error *err)
{
    char buf[RBS_FILE_PATH_MAX];
    const int cst = copy_dir(dir, buf, err);
    if (cst != RBS_OK)
        return cst;
    for (char *p = buf + 1;; p++) {
        const int last = *p == '\0';
        if (!last && *p != '/')
            continue;
        *p = '\0';
        if (mkdir(buf, 0777) != 0) { /* less the umask, as mkdir(1) */
            int e = errno;
            struct stat st;
            if (e != EEXIST)
                return rbs_error_set(err, e == ENOTDIR ? RBS_EINVAL : RBS_EWRITE, "%s: cannot create folder: %s",
                                     buf, strerror(e));
            if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode))
                return rbs_error_set(err, RBS_EINVAL, "%s: exists and is not a folder", buf);
        }
        if (last)
            break;
        *p = '/';
    }
    return RBS_OK;
}

/* ------------------------------------------------------------------------------------------------ */
/* results folders                                                                                  */

/* dir without trailing slashes -> parent folder and last component */
static int split_dir(const char *dir, char *parent, size_t np, char *name, size_t nn, rbs_error *err)
{
    char d[RBS_FILE_PATH_MAX];
    const int st = copy_dir(dir, d, err);
    if (st != RBS_OK)
        return st;
    size_t n = strlen(d);
    while (n > 1 && d[n - 1] == '/')
        d[--n] = '\0';
    const char *b = base_name(d);
    if (!strcmp(b, ".") || !strcmp(b, "..") || !strcmp(d, "/"))
        return rbs_error_set(err, RBS_EINVAL, "%s: give the results folder by its name (not \".\", \"..\" or \"/\")",
                             dir);
    snprintf(name, nn, "%s", b);
    dir_of(d, parent, np);
    return RBS_OK;
}

static int split_dir_quiet(const char *dir, char *parent, size_t np, char *name, size_t nn)
{
    return split_dir(dir, parent, np, name, nn, NULL) == RBS_OK;
}

static int lock_path(const char *dir, char *lock, size_t n, rbs_error *err)
{
    char parent[RBS_FILE_PATH_MAX], name[256];
    int st = split_dir(dir, parent, sizeof parent, name, sizeof name, err);
    if (st == RBS_OK)
        st = rbs_file_mkdir_p(parent, err);
    if (st == RBS_OK)
        snprintf(lock, n, "%s/.%s.lock", parent, name);
    return st;
}

/* flock(f) exclusive without waiting; on failure f is closed and the message names dir and what is locked
 * ("the lock file PATH" or "the folder"). */
static int flock_now(int f, const char *dir, const char *what, rbs_error *err)
{
    if (flock(f, LOCK_EX | LOCK_NB) == 0)
        return RBS_OK;
    const int e = errno;
    close(f);
    if (e == EWOULDBLOCK)
        return rbs_error_set(err, RBS_EBUSY,
                             "%s: another rbsreport is writing this folder (%s is locked); run again when it "
                             "has finished",
                             dir, what);
    return rbs_error_set(err, RBS_EWRITE, "%s: cannot lock %s: %s", dir, what, strerror(e));
}

int rbs_file_lock(const char *dir, int *fd, rbs_error *err)
{
    *fd = -1;
    char lock[RBS_FILE_PATH_MAX + 300];
    int st = lock_path(dir, lock, sizeof lock, err);
    if (st != RBS_OK)
        return st;
    /* the holder removes the lock file when it is done: a lock won on a file that is no longer the one
     * at the path is no lock, so check and try again */
    for (int attempt = 0; attempt < 100; attempt++) {
        int f = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0666); /* less the umask */
        if (f < 0) { /* a folder that cannot be written (read-only, no permission) is a write failure, exit 1 */
            const int e = errno;
            return rbs_error_set(err, e == ENOENT || e == ENOTDIR ? RBS_EINVAL : RBS_EWRITE,
                                 "%s: cannot write in the folder of %s: %s", dir, lock, strerror(e));
        }
        char what[sizeof lock + 16];
        snprintf(what, sizeof what, "the lock file %s", lock);
        if ((st = flock_now(f, dir, what, err)) != RBS_OK)
            return st;
        struct stat a, b;
        if (fstat(f, &a) == 0 && stat(lock, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
            *fd = f;
            return RBS_OK;
        }
        close(f);
    }
    return rbs_error_set(err, RBS_EBUSY, "%s: the lock %s keeps changing; run again", dir, lock);
}

void rbs_file_unlock(const char *dir, int fd)
{
    if (fd < 0)
        return;
    char lock[RBS_FILE_PATH_MAX + 300];
    if (dir && lock_path(dir, lock, sizeof lock, NULL) == RBS_OK)
        unlink(lock); /* still holding it: nobody else can be inside */
    close(fd);        /* closing the last descriptor releases the flock */
}

int rbs_file_lock_folder(const char *dir, int *fd, rbs_error *err)
{
    *fd = -1;
    int f = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (f < 0)
        return rbs_error_set(err, RBS_EINVAL, "%s: cannot open the output folder: %s", dir, strerror(errno));
    const int st = flock_now(f, dir, "the folder", err);
    if (st != RBS_OK)
        return st;
    *fd = f;
    return RBS_OK;
}


static int rm_entry(const char *p, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)ftw;
    return (flag == FTW_DP ? rmdir(p) : unlink(p)) != 0 && errno != ENOENT ? -1 : 0;
}

int rbs_file_remove_tree(const char *dir, rbs_error *err)
{
    if (nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS) != 0 && errno != ENOENT)
        return rbs_error_set(err, RBS_EWRITE, "%s: cannot remove: %s", dir, strerror(errno));
    return RBS_OK;
}

static int has_prefix(const char *s, const char *p) { return !strncmp(s, p, strlen(p)); }

/* In a results folder that cannot be swapped (a mount point), the set is replaced file by file inside it:
 * the new members are first copied in as `.rbs-set-new.NAME.XXXXXX`, then SET_MARKER is created and
 * results.json removed, the other members renamed into place, results.json renamed last and the marker
 * removed. A folder holding the marker is a half-done replacement: it has no results.json (nothing reads
 * it as a set) and the next run replaces it. */
#define SET_MARKER ".rbs-set-incomplete"
#define SET_COPY_PREFIX ".rbs-set-new."

/* Resolve dir (parent made absolute, a link to a folder followed) into real and check that it is new, empty
 * or a results folder. */
static int set_resolve(const char *dir, char *real, size_t nreal, char *name, size_t nname, rbs_error *err)
{
    char parent[RBS_FILE_PATH_MAX];
    int st = split_dir(dir, parent, sizeof parent, name, nname, err);
    if (st == RBS_OK)
        st = rbs_file_mkdir_p(parent, err);
    if (st != RBS_OK)
        return st;
    char *rp = realpath(parent, NULL);
    if (!rp)
        return rbs_error_set(err, RBS_EINVAL, "%s: cannot resolve the folder %s: %s", dir, parent, strerror(errno));
    snprintf(real, nreal, "%s%s%s", rp, strcmp(rp, "/") ? "/" : "", name);
    free(rp);
    struct stat sb;
    if (lstat(real, &sb) == 0) {
        if (S_ISLNK(sb.st_mode)) { /* a linked results folder: swap its target, keep the link */
            char *t = realpath(real, NULL);
            if (!t || stat(t, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
                free(t);
                return rbs_error_set(err, RBS_EINVAL, "%s: is a symbolic link that does not lead to a folder", dir);
            }
            snprintf(real, nreal, "%s", t);
            free(t);
            split_dir(real, parent, sizeof parent, name, nname, err);
        } else if (!S_ISDIR(sb.st_mode))
            return rbs_error_set(err, RBS_EINVAL, "%s: exists and is %s, not a results folder", dir,
                                 kind_name(sb.st_mode));
        DIR *d = opendir(real);
        if (!d)
            return rbs_error_set(err, RBS_EINVAL, "%s: cannot read the folder: %s", dir, strerror(errno));
        int entries = 0, results = 0;
        for (struct dirent *e; (e = readdir(d));) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
                continue;
            entries++;
            results |= !strcmp(e->d_name, "results.json") || !strcmp(e->d_name, SET_MARKER);
        }
        closedir(d);
        if (entries && !results)
            return rbs_error_set(err, RBS_EINVAL,
                                 "%s: exists, is not empty and holds no results.json: not a results folder (it "
                                 "would be replaced as a whole); choose a new or empty folder",
                                 dir);
    }
    return RBS_OK;
}

int rbs_file_set_check(const char *dir, rbs_error *err)
{
    char real[RBS_FILE_PATH_MAX], name[256];
    return set_resolve(dir, real, sizeof real, name, sizeof name, err);
}

int rbs_file_set_begin(rbs_file_set *s, const char *dir, rbs_error *err)
{
    memset(s, 0, sizeof *s);
    char name[256];
    int st = set_resolve(dir, s->dir, sizeof s->dir, name, sizeof name, err);
    if (st != RBS_OK)
        return st;
    /* leftovers of a killed run (the caller holds the lock, so no live run owns them) */
    char pr[RBS_FILE_PATH_MAX];
    dir_of(s->dir, pr, sizeof pr);
    char pre_new[300], pre_old[300];
    snprintf(pre_new, sizeof pre_new, ".%s.new-", name);
    snprintf(pre_old, sizeof pre_old, ".%s.old-", name);
    DIR *d = opendir(pr);
    if (d) {
        for (struct dirent *e; (e = readdir(d));)
            if (has_prefix(e->d_name, pre_new) || has_prefix(e->d_name, pre_old)) {
                char p[RBS_FILE_PATH_MAX + 300];
                snprintf(p, sizeof p, "%s/%s", pr, e->d_name);
                rbs_file_remove_tree(p, NULL);
            }
        closedir(d);
    }
    if ((d = opendir(s->dir))) { /* copies left inside the folder by a killed in-place replacement */
        for (struct dirent *e; (e = readdir(d));)
            if (has_prefix(e->d_name, SET_COPY_PREFIX)) {
                char p[RBS_FILE_PATH_MAX + 300];
                snprintf(p, sizeof p, "%s/%s", s->dir, e->d_name);
                unlink(p);
            }
        closedir(d);
    }
    snprintf(s->tmp, sizeof s->tmp, "%s/.%s.new-XXXXXX", pr, name);
    if (!mkdtemp(s->tmp)) {
        int e = errno;
        s->tmp[0] = '\0';
        return rbs_error_set(err, e == ENOENT || e == ENOTDIR ? RBS_EINVAL : RBS_EWRITE,
                             "%s: cannot create a temporary folder beside it: %s", dir, strerror(e));
    }
    chmod(s->tmp, 0777 & ~current_umask()); /* a folder as mkdir(2) would make it, not mkdtemp's 0700 */
    s->open = 1;
    return RBS_OK;
}

void rbs_file_set_path(const rbs_file_set *s, const char *name, char *out, size_t len)
{
    snprintf(out, len, "%s/%s", s->tmp, name);
}

void rbs_file_set_abort(rbs_file_set *s)
{
    if (s->open && s->tmp[0])
        rbs_file_remove_tree(s->tmp, NULL);
    s->open = 0;
    s->tmp[0] = '\0';
}

static int in_names(const char *n, const char *const *names, size_t k)
{
    for (size_t i = 0; i < k; i++)
        if (!strcmp(n, names[i]))
            return 1;
    return 0;
}

/* Move the entries of from that are not part of the set into to (or back). */
static int carry_over(const char *from, const char *to, const char *const *names, size_t k, int back)
{
    DIR *d = opendir(from);
    if (!d)
        return errno == ENOENT ? 0 : errno;
    int e = 0;
    for (struct dirent *de; (de = readdir(d)) && !e;) {
        if (!strcmp(de->d_name, ".") || !strcmp(de->d_name, ".."))
            continue;
        if (!back && in_names(de->d_name, names, k))
            continue;
        char a[RBS_FILE_PATH_MAX + 300], b[RBS_FILE_PATH_MAX + 300];
        snprintf(a, sizeof a, "%s/%s", from, de->d_name);
        snprintf(b, sizeof b, "%s/%s", to, de->d_name);
        if (back && in_names(de->d_name, names, k))
            continue;
        if (rename(a, b) != 0)
            e = errno;
    }
    closedir(d);
    return e;
}

/* Copy the file src to a new temporary `.rbs-set-new.NAME.XXXXXX` in the folder dir (fsync'ed, mode of
 * src); its path goes to out. 0 or errno (nothing left behind). */
static int copy_into(const char *src, const char *dir, const char *name, char *out, size_t n)
{
    snprintf(out, n, "%s/" SET_COPY_PREFIX "%s.XXXXXX", dir, name);
    int in = open(src, O_RDONLY | O_CLOEXEC);
    if (in < 0)
        return errno;
    int fd = mkstemp(out), e = 0;
    if (fd < 0) {
        e = errno;
        close(in);
        out[0] = '\0';
        return e;
    }
    struct stat sb;
    if (fstat(in, &sb) == 0)
        fchmod(fd, sb.st_mode & 07777);
    char buf[65536];
    for (;;) {
        ssize_t r = read(in, buf, sizeof buf);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0) {
            e = r < 0 ? errno : 0;
            break;
        }
        for (ssize_t w = 0; w < r && !e;) {
            ssize_t k = write(fd, buf + w, (size_t)(r - w));
            if (k < 0 && errno != EINTR)
                e = errno;
            else if (k > 0)
                w += k;
        }
        if (e)
            break;
    }
    if (!e && fault("write", name))
        e = ENOSPC;
    if (!e && fsync(fd) != 0)
        e = errno;
    if (close(fd) != 0 && !e)
        e = errno;
    close(in);
    if (e) {
        unlink(out);
        out[0] = '\0';
    }
    return e;
}

/* The set replaced inside s->dir (see SET_MARKER). Returns 0, or errno with *half set when the folder
 * was left marked incomplete (a failure after the first member was replaced). */
static int replace_inside(rbs_file_set *s, const char *const *names, size_t k, int *half)
{
    *half = 0;
    char(*copy)[RBS_FILE_PATH_MAX + 300] = calloc(k ? k : 1, sizeof *copy);
    if (!copy)
        return ENOMEM;
    char src[RBS_FILE_PATH_MAX + 300], dst[RBS_FILE_PATH_MAX + 300];
    int e = 0;
    for (size_t i = 0; i < k && !e; i++) { /* 1. every new member copied in beside the old one */
        snprintf(src, sizeof src, "%s/%s", s->tmp, names[i]);
        if (access(src, F_OK) == 0)
            e = copy_into(src, s->dir, names[i], copy[i], sizeof copy[i]);
    }
    char marker[RBS_FILE_PATH_MAX + 64];
    snprintf(marker, sizeof marker, "%s/" SET_MARKER, s->dir);
    if (!e) { /* 2. from here the folder is marked and has no results.json until the new one is in */
        int fd = open(marker, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0 || fsync(fd) != 0)
            e = errno;
        if (fd >= 0)
            close(fd);
        if (!e)
            e = sync_dir(s->dir);
    }
    if (!e) {
        *half = 1;
        snprintf(dst, sizeof dst, "%s/results.json", s->dir);
        if (in_names("results.json", names, k) && unlink(dst) != 0 && errno != ENOENT)
            e = errno;
    }
    for (int last = 0; last < 2 && !e; last++) /* 3. the members, results.json (naming the sidecar) last */
        for (size_t i = 0; i < k && !e; i++) {
            if ((strcmp(names[i], "results.json") == 0) != last)
                continue;
            snprintf(dst, sizeof dst, "%s/%s", s->dir, names[i]);
            if (fault("inplace-stop", names[i]))
                e = EIO;
            else if (copy[i][0])
                e = rename(copy[i], dst) != 0 ? errno : 0;
            else if (unlink(dst) != 0 && errno != ENOENT) /* a member of the old set the new one lacks */
                e = errno;
            if (!e)
                copy[i][0] = '\0';
        }
    if (!e)
        e = sync_dir(s->dir);
    if (!e && unlink(marker) != 0) /* 4. complete */
        e = errno;
    if (!e)
        e = sync_dir(s->dir);
    else if (!*half)
        unlink(marker);
    for (size_t i = 0; i < k; i++)
        if (copy[i][0])
            unlink(copy[i]);
    free(copy);
    return e;
}

int rbs_file_set_commit(rbs_file_set *s, const char *const *names, size_t n_names, rbs_error *err)
{
    if (!s->open)
        return rbs_error_set(err, RBS_EWRITE, "%s: no results folder being built", s->dir);
    int e = sync_dir(s->tmp);
    struct stat sb;
    const int exists = lstat(s->dir, &sb) == 0;
    /* a folder that cannot be swapped (a mount point: a rename across it is EXDEV or EBUSY) gets its set
     * replaced inside it (replace_inside) */
    int inside = exists && fault("swap-busy", s->dir);
    if (!e && exists && !inside) {
        e = carry_over(s->dir, s->tmp, names, n_names, 0);
        if (e == EXDEV || e == EBUSY) {
            carry_over(s->tmp, s->dir, names, n_names, 1);
            e = 0;
            inside = 1;
        }
    }
    if (!e && fault("swap", s->dir))
        e = ENOSPC;
    char old[RBS_FILE_PATH_MAX + 64] = "";
    if (!e && inside) {
        int half = 0;
        e = replace_inside(s, names, n_names, &half);
        if (e && half) {
            rbs_file_set_abort(s);
            return rbs_error_set(err, RBS_EWRITE,
                                 "%s: replacing the results set inside the folder (it cannot be swapped: a mount "
                                 "point) failed part-way: %s; the folder holds no results.json and is marked "
                                 "incomplete (%s): run again",
                                 s->dir, strerror(e), SET_MARKER);
        }
        if (!e)
            snprintf(old, sizeof old, "%s", s->tmp); /* the folder it was built in goes */
    } else if (!e && exists) {
        if (renameat2(AT_FDCWD, s->tmp, AT_FDCWD, s->dir, RENAME_EXCHANGE) == 0) {
            snprintf(old, sizeof old, "%s", s->tmp); /* the old set now has the temporary name */
        } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {
            char pr[RBS_FILE_PATH_MAX];
            dir_of(s->dir, pr, sizeof pr);
            snprintf(old, sizeof old, "%s/.%s.old-XXXXXX", pr, base_name(s->dir));
            if (!mkdtemp(old) || rename(s->dir, old) != 0) { /* rename over the empty placeholder */
                e = errno;
                if (old[0])
                    rmdir(old);
                old[0] = '\0';
            } else if (rename(s->tmp, s->dir) != 0) {
                e = errno;
                rename(old, s->dir);
                old[0] = '\0';
            }
        } else if (errno == EBUSY || errno == EXDEV) { /* a mount point: replace the set inside it */
            carry_over(s->tmp, s->dir, names, n_names, 1);
            int half = 0;
            e = replace_inside(s, names, n_names, &half);
            if (e && half) {
                rbs_file_set_abort(s);
                return rbs_error_set(err, RBS_EWRITE,
                                     "%s: replacing the results set inside the folder (it cannot be swapped: a "
                                     "mount point) failed part-way: %s; the folder holds no results.json and is "
                                     "marked incomplete (%s): run again",
                                     s->dir, strerror(e), SET_MARKER);
            }
            if (!e)
                snprintf(old, sizeof old, "%s", s->tmp);
        } else
            e = errno;
    } else if (!e && rename(s->tmp, s->dir) != 0)
        e = errno;
    if (e) {
        if (exists)
            carry_over(s->tmp, s->dir, names, n_names, 1); /* put the foreign entries back */
        rbs_file_set_abort(s);
        return rbs_error_set(err, RBS_EWRITE, "%s: could not replace the results folder: %s (the previous one is "
                                              "unchanged)",
                             s->dir, strerror(e));
    }
    s->open = 0;
    s->tmp[0] = '\0';
    if (old[0])
        rbs_file_remove_tree(old, NULL);
    char pr[RBS_FILE_PATH_MAX];
    dir_of(s->dir, pr, sizeof pr);
    if ((e = sync_dir(pr)) != 0)
        return rbs_error_set(err, RBS_EWRITE, "%s: fsync of the folder %s failed: %s", s->dir, pr, strerror(e));
    return RBS_OK;
}

/* ------------------------------------------------------------------------------------------------ */
/* growable buffer                                                                                  */

static int buf_reserve(rbs_buf *b, size_t extra)
{
    if (b->failed)
        return 0;
    if (b->len + extra + 1 <= b->cap)
        return 1;
    size_t nc = b->cap ? b->cap : 256;
    while (nc < b->len + extra + 1) {
        if (nc > SIZE_MAX / 2) {
            b->failed = 1;
            return 0;
        }
        nc *= 2;
    }
    unsigned char *d = realloc(b->data, nc);
    if (!d) {
        b->failed = 1;
        return 0;
    }
    b->data = d;
    b->cap = nc;
    return 1;
}

void rbs_buf_append(rbs_buf *b, const void *p, size_t n)
{
    if (!buf_reserve(b, n))
        return;
    if (n)
        memcpy(b->data + b->len, p, n);
    b->len += n;
    b->data[b->len] = '\0';
}

void rbs_buf_printf(rbs_buf *b, const char *fmt, ...)
{
    if (b->failed)
        return;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0) {
        b->failed = 1;
        return;
    }
    if (!buf_reserve(b, (size_t)n))
        return;
    va_start(ap, fmt);
    vsnprintf((char *)b->data + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
}

char *rbs_buf_take(rbs_buf *b, size_t *len)
{
    char *d = NULL;
    if (!b->failed && buf_reserve(b, 0)) {
        b->data[b->len] = '\0';
        d = (char *)b->data;
        if (len)
            *len = b->len;
    } else {
        free(b->data);
        if (len)
            *len = 0;
    }
    memset(b, 0, sizeof *b);
    return d;
}

void rbs_buf_release(rbs_buf *b)
{
    free(b->data);
    memset(b, 0, sizeof *b);
}
