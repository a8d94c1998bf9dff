/* rbs/file.h — the one way files are read and written (src/io/file.c):
 *   - rbs_file_read: a whole file into memory with a size limit (clear errors naming the path);
 *   - rbs_file_write / rbs_file_open + rbs_file_commit: outputs that appear only complete — a temporary
 *     file beside the target (mkstemp), fsync of the file, rename into place, fsync of the folder;
 *   - rbs_file_check_output: what may be replaced (a missing path or a regular file; a symlink is followed
 *     and its target replaced beside the target, never the link; devices, FIFOs, sockets and folders are
 *     refused with RBS_EINVAL); "-" means standard output for the outputs that are one file;
 *   - rbs_file_set_*: a results folder (results.json, CSVs, report.pdf) built as a whole in a temporary
 *     folder beside it and swapped into place, under an advisory lock;
 *   - rbs_buf: a growable byte buffer.
 * Status: RBS_EINVAL for a path that may not be written (empty, not a regular file, a dangling link),
 * RBS_EIO for an input that cannot be read, RBS_EWRITE for an output that could not be written (the
 * command exits 1), RBS_ENOMEM.
 *
 * Tests only: RBS_TEST_FAULT=write:NAME makes every write of a file whose last path component is NAME
 * fail as a full disk would (ENOSPC), after its temporary file was created; RBS_TEST_FAULT=swap:NAME makes
 * the swap of the results folder NAME fail; swap-busy:NAME makes NAME behave as a mount point (the set is
 * replaced inside it); inplace-stop:FILE stops that replacement at the rename of FILE (as a crash would);
 * slow:NAME holds the commit of NAME for a second (after "rbsreport: test: committing NAME" on stderr), so a
 * signal can be sent into the final write. Several faults: comma-separated. */
#ifndef RBS_FILE_H
#define RBS_FILE_H

#include <stddef.h>
#include <stdio.h>
#include "rbs/error.h"

#define RBS_FILE_PATH_MAX 4096
#define RBS_FILE_INPUT_MAX ((size_t)256 << 20) /* default size limit of an input file [bytes] */

/* Read the whole file at path (at most max bytes; larger is RBS_EINVAL "larger than the limit"). On
 * success *data is malloc'ed (caller frees) with a NUL after the *len bytes. A folder is RBS_EIO
 * "is a directory"; open/read errors are RBS_EIO with strerror. */
int rbs_file_read(const char *path, size_t max, char **data, size_t *len, rbs_error *err);
/* rbs_file_read, with the message saying what the file was for: "PATH: cannot read WHAT: reason". */
int rbs_file_read_named(const char *path, size_t max, const char *what, char **data, size_t *len, rbs_error *err);

/* May path be written as an output? Fills real (length RBS_FILE_PATH_MAX) with the path to replace: path
 * itself, or a symlink's final target. "" is refused; "-" is allowed only with allow_stdout (real = "-"). */
int rbs_file_check_output(const char *path, int allow_stdout, char *real, rbs_error *err);

/* Outputs never destroy inputs: RBS_EINVAL when the existing output path out is one of inputs[] (the same
 * file by st_dev/st_ino after following links: the path itself, a symlink or a hard link to it), the
 * message naming both. A missing out, "-" and NULL or missing inputs pass. Call before any work. */
int rbs_file_check_not_input(const char *out, const char *const *inputs, size_t n_inputs, rbs_error *err);
/* The same for a results folder: each DIR/names[k] the set replaces, and the lock file beside DIR. */
int rbs_file_set_check_not_input(const char *dir, const char *const *names, size_t n_names,
                                 const char *const *inputs, size_t n_inputs, rbs_error *err);

/* Write len bytes to path atomically ("-": standard output). */
int rbs_file_write(const char *path, const void *data, size_t len, rbs_error *err);

/* A stream written atomically: open, fprintf to f, commit (or abort, which removes the temporary file;
 * abort after commit does nothing). path "-" writes to standard output directly. */
typedef struct rbs_file_out {
    FILE *f;
    char path[RBS_FILE_PATH_MAX];  /* the file replaced (a symlink's target) */
    char tmp[RBS_FILE_PATH_MAX + 64];
    int is_stdout;
} rbs_file_out;
int rbs_file_open(rbs_file_out *o, const char *path, rbs_error *err);
int rbs_file_commit(rbs_file_out *o, rbs_error *err);
void rbs_file_abort(rbs_file_out *o);

/* mkdir -p (mode 0777 less the umask). A component that exists and is not a folder is RBS_EINVAL. New
 * output files get 0666 less the umask (a replaced file keeps its bits), a results folder 0777 less it. */
int rbs_file_mkdir_p(const char *dir, rbs_error *err);

/* Advisory lock (flock, exclusive, not waiting) on the lock file `.NAME.lock` beside the folder dir
 * (the folder itself may be swapped, so its own inode cannot carry the lock). *fd receives the open
 * descriptor. Held by another process: RBS_EBUSY, message naming the folder. The parent folder is created
 * when missing (a path below a regular file is RBS_EINVAL). rbs_file_unlock(dir, fd) removes the lock file
 * while still holding it, then releases it (a lock won on a removed file is detected and retried, so
 * nothing is left behind); fd < 0 does nothing. */
int rbs_file_lock(const char *dir, int *fd, rbs_error *err);
void rbs_file_unlock(const char *dir, int fd);
/* The same lock on a folder that is never swapped (the root of a `run`): flock on the folder itself, which
 * must exist. Release with rbs_file_unlock(NULL, fd). */
int rbs_file_lock_folder(const char *dir, int *fd, rbs_error *err);

/* A results folder built as a whole. begin: creates DIR's parent, a temporary folder `.NAME.new-XXXXXX`
 * beside DIR (leftovers of killed runs are removed first; call it holding the lock of DIR). Files of the
 * set are written into s->tmp (rbs_file_set_path). commit: entries of the old DIR that are not part of
 * the set (names[], e.g. results.json, the CSVs, report.pdf) are moved into the new folder, then the two
 * folders are exchanged in one step (renameat2 RENAME_EXCHANGE; on a file system without it: DIR ->
 * .NAME.old-*, new -> DIR) and the old set is removed. On any failure the old DIR is left as it was and
 * the temporary folder removed (abort). An existing DIR that is not empty and holds no results.json is
 * not a results folder: RBS_EINVAL at begin (so `-o /tmp` or `-o .` of a project never swaps it). A DIR
 * that cannot be swapped (a mount point: EBUSY/EXDEV) gets the set replaced inside it: the new members
 * copied in as temporaries, the marker `.rbs-set-incomplete` created and results.json removed, the others
 * renamed into place, results.json last, the marker removed. Stopped part-way, DIR holds no results.json
 * and the marker (a folder with the marker counts as a results folder, so the next run replaces it). */
typedef struct rbs_file_set {
    char dir[RBS_FILE_PATH_MAX];   /* absolute target folder */
    char tmp[RBS_FILE_PATH_MAX + 64];
    int open;
} rbs_file_set;
int rbs_file_set_begin(rbs_file_set *s, const char *dir, rbs_error *err);
/* The checks of begin alone (before any work): dir is new, empty or a results folder (creates its parent). */
int rbs_file_set_check(const char *dir, rbs_error *err);
/* out = s->tmp + "/" + name */
void rbs_file_set_path(const rbs_file_set *s, const char *name, char *out, size_t len);
int rbs_file_set_commit(rbs_file_set *s, const char *const *names, size_t n_names, rbs_error *err);
void rbs_file_set_abort(rbs_file_set *s);

/* Remove a folder tree (nftw, no symlink followed). */
int rbs_file_remove_tree(const char *dir, rbs_error *err);

/* Growable byte buffer (always NUL-terminated once anything was added). An allocation failure sets
 * failed and makes later appends no-ops. (Also the MPI packing buffer of rbs/mpi_sweep.h.) */
typedef struct rbs_buf {
    unsigned char *data;
    size_t len, cap;
    int failed;          /* an allocation failed: the buffer content is incomplete */
} rbs_buf;
void rbs_buf_append(rbs_buf *b, const void *p, size_t n);
void rbs_buf_printf(rbs_buf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Take the bytes (caller frees; NULL after a failure, with nothing to free) and reset b. */
char *rbs_buf_take(rbs_buf *b, size_t *len);
void rbs_buf_release(rbs_buf *b);

#endif
