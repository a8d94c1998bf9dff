/* test_file.c — the file helper (src/io/file.c): bounded reads with their errors (folder, missing, too
 * large), output-path checks (empty, "-", folder, FIFO, character device, symlink, dangling link), atomic
 * writes (bytes, kept permissions, a link kept as a link, a simulated full disk leaving the old file and
 * no temporary), results folders swapped as a whole (new, replaced, foreign entries kept, stale set files
 * dropped, abort, refusal of a folder that is not a results folder, a failed swap), the lock, and the
 * growable buffer. Each test works in its own mkdtemp folder. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "rbs/file.h"
#include "testutil.h"

static char g_dir[256]; /* the test's scratch folder (set up per test; not shared between threads) */

static int setup(void **state)
{
    (void)state;
    return test_scratch_new(g_dir, sizeof g_dir, "rbs-test-file");
}

static int teardown(void **state)
{
    (void)state;
    unsetenv("RBS_TEST_FAULT");
    return rbs_file_remove_tree(g_dir, NULL) == RBS_OK ? 0 : -1;
}

static void path_in(char *out, size_t n, const char *name) { snprintf(out, n, "%s/%s", g_dir, name); }

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static char *get(const char *path)
{
    char *d = NULL;
    size_t n = 0;
    rbs_error e;
    assert_int_equal(rbs_file_read(path, 1 << 20, &d, &n, &e), RBS_OK);
    return d;
}

static size_t count_prefix(const char *dir, const char *prefix)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    size_t n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += !strncmp(e->d_name, prefix, strlen(prefix));
    closedir(d);
    return n;
}

static void test_read(void **state)
{
    (void)state;
    char p[512];
    path_in(p, sizeof p, "in.txt");
    const char text[] = "2.385,0.7193\n# high-entropy bytes \x01\x7f\n";
    put(p, text);
    char *d = NULL;
    size_t n = 0;
    rbs_error e = RBS_ERROR_INIT;
    assert_int_equal(rbs_file_read(p, 4096, &d, &n, &e), RBS_OK);
    assert_int_equal(n, strlen(text));
    assert_memory_equal(d, text, n);
    assert_int_equal(d[n], '\0');
    free(d);
    /* exactly the limit is fine, one byte less is not */
    assert_int_equal(rbs_file_read(p, strlen(text), &d, &n, &e), RBS_OK);
    free(d);
    assert_int_equal(rbs_file_read(p, strlen(text) - 1, &d, &n, &e), RBS_EINVAL);
    assert_null(d);
    assert_non_null(strstr(e.msg, "larger than the limit"));
    assert_non_null(strstr(e.msg, "in.txt"));
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_read(g_dir, 4096, &d, &n, &e), RBS_EIO);
    assert_non_null(strstr(e.msg, "is a directory"));
    path_in(p, sizeof p, "missing.txt");
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_read(p, 4096, &d, &n, &e), RBS_EIO);
    assert_non_null(strstr(e.msg, "missing.txt: cannot open: No such file or directory"));
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_read("", 4096, &d, &n, &e), RBS_EINVAL);
    /* an empty file gives an empty, NUL-terminated buffer */
    path_in(p, sizeof p, "empty");
    put(p, "");
    assert_int_equal(rbs_file_read(p, 4096, &d, &n, &e), RBS_OK);
    assert_int_equal(n, 0);
    assert_int_equal(d[0], '\0');
    free(d);
}

static void test_check_output(void **state)
{
    (void)state;
    char p[512], real[RBS_FILE_PATH_MAX];
    rbs_error e = RBS_ERROR_INIT;
    assert_int_equal(rbs_file_check_output("", 1, real, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "empty"));
    assert_int_equal(rbs_file_check_output("-", 1, real, &e), RBS_OK);
    assert_string_equal(real, "-");
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_check_output("-", 0, real, &e), RBS_EINVAL);
    path_in(p, sizeof p, "new.pdf");
    assert_int_equal(rbs_file_check_output(p, 0, real, &e), RBS_OK);
    assert_string_equal(real, p);
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_check_output(g_dir, 0, real, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "is a directory"));
    path_in(p, sizeof p, "fifo");
    assert_int_equal(mkfifo(p, 0644), 0);
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_check_output(p, 0, real, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "is a FIFO"));
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_check_output("/dev/null", 0, real, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "character device"));
    /* a link to a regular file: its target is what gets replaced */
    char target[512], link[512];
    path_in(target, sizeof target, "target.pdf");
    path_in(link, sizeof link, "link.pdf");
    put(target, "old");
    assert_int_equal(symlink("target.pdf", link), 0);
    assert_int_equal(rbs_file_check_output(link, 0, real, &e), RBS_OK);
    char *rt = realpath(target, NULL);
    assert_string_equal(real, rt);
    free(rt);
    /* a link to a device or nowhere is refused */
    path_in(link, sizeof link, "devlink");
    assert_int_equal(symlink("/dev/null", link), 0);
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_check_output(link, 0, real, &e), RBS_EINVAL);
    path_in(link, sizeof link, "dangling");
    assert_int_equal(symlink("no/such/file", link), 0);
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_check_output(link, 0, real, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "symbolic link"));
}

static void test_write(void **state)
{
    (void)state;
    char p[512];
    rbs_error e = RBS_ERROR_INIT;
    path_in(p, sizeof p, "out.csv");
    const char a[] = "speed,motion\n1.385e2,period-1\n";
    assert_int_equal(rbs_file_write(p, a, strlen(a), &e), RBS_OK);
    char *d = get(p);
    assert_string_equal(d, a);
    free(d);
    struct stat sb;
    assert_int_equal(stat(p, &sb), 0);
    assert_int_equal(sb.st_mode & 0777, 0644);
    /* a replaced file keeps its permission bits */
    assert_int_equal(chmod(p, 0600), 0);
    assert_int_equal(rbs_file_write(p, "b\n", 2, &e), RBS_OK);
    assert_int_equal(stat(p, &sb), 0);
    assert_int_equal(sb.st_mode & 0777, 0600);
    /* through a link: the link stays, its target changes */
    char link[512];
    path_in(link, sizeof link, "link.csv");
    assert_int_equal(symlink("out.csv", link), 0);
    assert_int_equal(rbs_file_write(link, "c\n", 2, &e), RBS_OK);
    assert_int_equal(lstat(link, &sb), 0);
    assert_true(S_ISLNK(sb.st_mode));
    d = get(p);
    assert_string_equal(d, "c\n");
    free(d);
    /* a full disk (simulated): the old bytes stay and no temporary file is left */
    setenv("RBS_TEST_FAULT", "write:out.csv", 1);
    assert_int_equal(rbs_file_write(p, "d\n", 2, &e), RBS_EWRITE);
    assert_non_null(strstr(e.msg, "No space left on device"));
    unsetenv("RBS_TEST_FAULT");
    d = get(p);
    assert_string_equal(d, "c\n");
    free(d);
    assert_int_equal(count_prefix(g_dir, ".out.csv."), 0);
    /* the stream form, aborted: nothing appears */
    path_in(p, sizeof p, "aborted.txt");
    rbs_file_out o;
    assert_int_equal(rbs_file_open(&o, p, &e), RBS_OK);
    fprintf(o.f, "%.17g\n", 2.385);
    rbs_file_abort(&o);
    rbs_file_abort(&o); /* twice is harmless */
    assert_int_equal(access(p, F_OK), -1);
    assert_int_equal(count_prefix(g_dir, ".aborted.txt."), 0);
    /* a folder where the target is: refused */
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_write(g_dir, "x", 1, &e), RBS_EINVAL);
    /* mkdir -p below a regular file is an input error */
    char sub[600];
    path_in(p, sizeof p, "aborted-not");
    put(p, "x");
    snprintf(sub, sizeof sub, "%s/a/b", p);
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_mkdir_p(sub, &e), RBS_EINVAL);
    snprintf(sub, sizeof sub, "%s/n1/n2/n3", g_dir);
    assert_int_equal(rbs_file_mkdir_p(sub, &e), RBS_OK);
    assert_int_equal(stat(sub, &sb), 0);
    assert_true(S_ISDIR(sb.st_mode));
}

static void test_set(void **state)
{
    (void)state;
    static const char *const names[] = {"results.json", "sweep-vp.csv", "sweep-traditional.csv"};
    char dir[512], p[RBS_FILE_PATH_MAX + 64];
    rbs_error e = RBS_ERROR_INIT;
    path_in(dir, sizeof dir, "out/pump");
    rbs_file_set s;
    /* a new folder (its parent is created) */
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK);
    rbs_file_set_path(&s, "results.json", p, sizeof p);
    assert_int_equal(rbs_file_write(p, "{\"a\":1}", 7, &e), RBS_OK);
    rbs_file_set_path(&s, "sweep-traditional.csv", p, sizeof p);
    assert_int_equal(rbs_file_write(p, "t1", 2, &e), RBS_OK);
    assert_int_equal(access(dir, F_OK), -1); /* nothing visible before the commit */
    assert_int_equal(rbs_file_set_commit(&s, names, 3, &e), RBS_OK);
    snprintf(p, sizeof p, "%s/results.json", dir);
    char *d = get(p);
    assert_string_equal(d, "{\"a\":1}");
    free(d);
    /* a foreign file in the folder */
    snprintf(p, sizeof p, "%s/notes.txt", dir);
    put(p, "mine");
    /* replaced: the new set has no traditional CSV */
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK);
    rbs_file_set_path(&s, "results.json", p, sizeof p);
    assert_int_equal(rbs_file_write(p, "{\"a\":2}", 7, &e), RBS_OK);
    rbs_file_set_path(&s, "sweep-vp.csv", p, sizeof p);
    assert_int_equal(rbs_file_write(p, "v2", 2, &e), RBS_OK);
    assert_int_equal(rbs_file_set_commit(&s, names, 3, &e), RBS_OK);
    snprintf(p, sizeof p, "%s/results.json", dir);
    d = get(p);
    assert_string_equal(d, "{\"a\":2}");
    free(d);
    snprintf(p, sizeof p, "%s/sweep-traditional.csv", dir);
    assert_int_equal(access(p, F_OK), -1); /* stale member of the old set gone */
    snprintf(p, sizeof p, "%s/notes.txt", dir);
    d = get(p);
    assert_string_equal(d, "mine"); /* foreign entry kept */
    free(d);
    char parent[512];
    path_in(parent, sizeof parent, "out");
    assert_int_equal(count_prefix(parent, ".pump.new-"), 0);
    assert_int_equal(count_prefix(parent, ".pump.old-"), 0);
    /* abort: the old set stays */
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK);
    rbs_file_set_path(&s, "results.json", p, sizeof p);
    assert_int_equal(rbs_file_write(p, "{\"a\":3}", 7, &e), RBS_OK);
    rbs_file_set_abort(&s);
    snprintf(p, sizeof p, "%s/results.json", dir);
    d = get(p);
    assert_string_equal(d, "{\"a\":2}");
    free(d);
    assert_int_equal(count_prefix(parent, ".pump.new-"), 0);
    /* a failed swap: old set and foreign entries as they were */
    setenv("RBS_TEST_FAULT", "swap:pump", 1);
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK);
    rbs_file_set_path(&s, "results.json", p, sizeof p);
    assert_int_equal(rbs_file_write(p, "{\"a\":4}", 7, &e), RBS_OK);
    assert_int_equal(rbs_file_set_commit(&s, names, 3, &e), RBS_EWRITE);
    unsetenv("RBS_TEST_FAULT");
    snprintf(p, sizeof p, "%s/results.json", dir);
    d = get(p);
    assert_string_equal(d, "{\"a\":2}");
    free(d);
    snprintf(p, sizeof p, "%s/notes.txt", dir);
    assert_int_equal(access(p, F_OK), 0);
    assert_int_equal(count_prefix(parent, ".pump.new-"), 0);
    /* leftovers of a killed run are removed at the next begin */
    snprintf(p, sizeof p, "%s/.pump.new-ABC123", parent);
    assert_int_equal(mkdir(p, 0755), 0);
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK);
    assert_int_equal(count_prefix(parent, ".pump.new-"), 1); /* only the new one */
    rbs_file_set_abort(&s);
    /* not a results folder: refused, untouched */
    char other[512];
    path_in(other, sizeof other, "project");
    assert_int_equal(mkdir(other, 0755), 0);
    snprintf(p, sizeof p, "%s/src.c", other);
    put(p, "int x;");
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_set_begin(&s, other, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "not a results folder"));
    assert_int_equal(access(p, F_OK), 0);
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_set_begin(&s, "", &e), RBS_EINVAL);
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_set_begin(&s, ".", &e), RBS_EINVAL);
}

static void test_lock(void **state)
{
    (void)state;
    char dir[512];
    path_in(dir, sizeof dir, "locked/pump");
    int a = -1, b = -1;
    rbs_error e = RBS_ERROR_INIT;
    assert_int_equal(rbs_file_lock(dir, &a, &e), RBS_OK);
    assert_true(a >= 0);
    /* a second lock (another open file description, as another process would have) is refused */
    assert_int_equal(rbs_file_lock(dir, &b, &e), RBS_EBUSY);
    assert_int_equal(b, -1);
    assert_non_null(strstr(e.msg, "another rbsreport is writing this folder"));
    char lock[600];
    path_in(lock, sizeof lock, "locked/.pump.lock");
    assert_int_equal(access(lock, F_OK), 0);
    /* a descriptor on the lock file opened before the holder lets go (a process about to lock) */
    int early = open(lock, O_RDWR);
    assert_true(early >= 0);
    rbs_file_unlock(dir, a);
    assert_int_equal(access(lock, F_OK), -1); /* nothing left behind */
    assert_int_equal(rbs_file_lock(dir, &b, &e), RBS_OK);
    /* the removed file can still be flock'ed, but it is no longer the lock: the live one is held */
    assert_int_equal(flock(early, LOCK_EX | LOCK_NB), 0);
    int c = -1;
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_lock(dir, &c, &e), RBS_EBUSY);
    close(early);
    rbs_file_unlock(dir, b);
    assert_int_equal(rbs_file_lock_folder(g_dir, &a, &e), RBS_OK);
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_lock_folder(g_dir, &b, &e), RBS_EBUSY);
    rbs_file_unlock(NULL, a);
    assert_int_equal(access(g_dir, F_OK), 0);
    /* below a regular file: an input error */
    char below[700];
    path_in(lock, sizeof lock, "plain");
    put(lock, "x");
    snprintf(below, sizeof below, "%s/sub/pump", lock);
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_lock(below, &a, &e), RBS_EINVAL);
}

static void test_buf(void **state)
{
    (void)state;
    rbs_buf b = {0};
    char expect[20000];
    size_t n = 0;
    for (int i = 0; i < 700; i++) {
        rbs_buf_printf(&b, "%d:%.4f;", i, 2.385 * i);
        n += (size_t)snprintf(expect + n, sizeof expect - n, "%d:%.4f;", i, 2.385 * i);
    }
    rbs_buf_append(&b, "\0tail", 5);
    memcpy(expect + n, "\0tail", 5);
    n += 5;
    assert_false(b.failed);
    assert_int_equal(b.len, n);
    size_t len = 0;
    char *s = rbs_buf_take(&b, &len);
    assert_non_null(s);
    assert_int_equal(len, n);
    assert_memory_equal(s, expect, n);
    assert_int_equal(s[n], '\0');
    assert_null(b.data);
    free(s);
    rbs_buf_release(&b); /* on an empty buffer */
    s = rbs_buf_take(&b, &len); /* nothing added: an empty string */
    assert_non_null(s);
    assert_int_equal(len, 0);
    free(s);
}


/* Outputs never destroy inputs: the output is refused when it is an input by its own name, through a
 * symlink or as a hard link; other and missing paths pass; a results folder's members and its lock too. */
static void test_not_input(void **state)
{
    (void)state;
    char in[512], other[512], sl[512], hl[512], missing[512];
    rbs_error e;
    path_in(in, sizeof in, "results.json");
    path_in(other, sizeof other, "report.pdf");
    path_in(sl, sizeof sl, "link.pdf");
    path_in(hl, sizeof hl, "hard.pdf");
    path_in(missing, sizeof missing, "new.pdf");
    put(in, "{\"k\":2.385}");
    put(other, "old");
    assert_int_equal(symlink("results.json", sl), 0);
    assert_int_equal(link(in, hl), 0);
    const char *ins[] = {NULL, "-", in};
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_check_not_input(in, ins, 3, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "is the input"));
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_check_not_input(sl, ins, 3, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, sl));
    assert_non_null(strstr(e.msg, in)); /* both paths named */
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_check_not_input(hl, ins, 3, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "by a link or another name"));
    assert_int_equal(rbs_file_check_not_input(other, ins, 3, &e), RBS_OK);
    assert_int_equal(rbs_file_check_not_input(missing, ins, 3, &e), RBS_OK);
    assert_int_equal(rbs_file_check_not_input("-", ins, 3, &e), RBS_OK);
    char *d = get(in);
    assert_string_equal(d, "{\"k\":2.385}");
    free(d);
    /* a results folder whose member is an input (the samples table named like a CSV of the set) */
    char dir[512], member[600], samples[512];
    path_in(dir, sizeof dir, "out/pump");
    snprintf(member, sizeof member, "%s/sweep-vp.csv", dir);
    path_in(samples, sizeof samples, "samples.csv");
    put(samples, "omega,eps\n");
    assert_int_equal(rbs_file_mkdir_p(dir, &e), RBS_OK);
    assert_int_equal(link(samples, member), 0);
    static const char *const names[] = {"results.json", "sweep-vp.csv"};
    const char *ins2[] = {samples};
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_set_check_not_input(dir, names, 2, ins2, 1, &e), RBS_EINVAL);
    assert_non_null(strstr(e.msg, "sweep-vp.csv"));
    unlink(member);
    assert_int_equal(rbs_file_set_check_not_input(dir, names, 2, ins2, 1, &e), RBS_OK);
    char lock[600];
    path_in(lock, sizeof lock, "out/.pump.lock"); /* the lock file is removed at the end: no input either */
    assert_int_equal(link(samples, lock), 0);
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_set_check_not_input(dir, names, 2, ins2, 1, &e), RBS_EINVAL);
}

/* A results folder that cannot be swapped (a mount point; simulated by swap-busy): the set is replaced
 * inside it, foreign entries stay, stale members go; a failure while copying leaves the old set; a
 * failure part-way through the renames leaves no results.json and the marker, and the next commit
 * completes the folder. */
static void test_set_inside(void **state)
{
    (void)state;
    static const char *const names[] = {"results.json", "results.bin", "sweep-vp.csv", "sweep-traditional.csv"};
    char dir[512], p[RBS_FILE_PATH_MAX + 64];
    rbs_error e = RBS_ERROR_INIT;
    path_in(dir, sizeof dir, "vol");
    rbs_file_set s;
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK);
    const char *old_files[][2] = {{"results.json", "{\"a\":1}"}, {"results.bin", "B1"}, {"sweep-traditional.csv", "t1"}};
    for (int i = 0; i < 3; i++) {
        rbs_file_set_path(&s, old_files[i][0], p, sizeof p);
        assert_int_equal(rbs_file_write(p, old_files[i][1], strlen(old_files[i][1]), &e), RBS_OK);
    }
    assert_int_equal(rbs_file_set_commit(&s, names, 4, &e), RBS_OK);
    snprintf(p, sizeof p, "%s/figures", dir);
    assert_int_equal(mkdir(p, 0755), 0);
    struct stat before, after;
    assert_int_equal(stat(dir, &before), 0);
    setenv("RBS_TEST_FAULT", "swap-busy:vol", 1);
    /* the new set: no traditional CSV, a VP one */
    const char *new_files[][2] = {{"results.json", "{\"a\":2}"}, {"results.bin", "B2"}, {"sweep-vp.csv", "v2"}};
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK);
    for (int i = 0; i < 3; i++) {
        rbs_file_set_path(&s, new_files[i][0], p, sizeof p);
        assert_int_equal(rbs_file_write(p, new_files[i][1], strlen(new_files[i][1]), &e), RBS_OK);
    }
    assert_int_equal(rbs_file_set_commit(&s, names, 4, &e), RBS_OK);
    assert_int_equal(stat(dir, &after), 0);
    assert_true(before.st_ino == after.st_ino); /* the folder itself was not swapped */
    for (int i = 0; i < 3; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, new_files[i][0]);
        char *d = get(p);
        assert_string_equal(d, new_files[i][1]);
        free(d);
    }
    snprintf(p, sizeof p, "%s/sweep-traditional.csv", dir);
    assert_int_equal(access(p, F_OK), -1); /* stale member removed */
    snprintf(p, sizeof p, "%s/figures", dir);
    assert_int_equal(access(p, F_OK), 0); /* foreign entry kept */
    assert_int_equal(count_prefix(dir, ".rbs-set"), 0);
    char parent[512];
    path_in(parent, sizeof parent, "");
    assert_int_equal(count_prefix(parent, ".vol.new-"), 0);
    /* a failure while copying a member in (disk full): the old set as it was, no copy left */
    setenv("RBS_TEST_FAULT", "swap-busy:vol,write:sweep-vp.csv", 1);
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK);
    for (int i = 0; i < 3; i++) {
        rbs_file_set_path(&s, new_files[i][0], p, sizeof p);
        FILE *f = fopen(p, "w"); /* not rbs_file_write: the fault is meant for the copy into the folder */
        assert_non_null(f);
        fputs("x3", f);
        fclose(f);
    }
    assert_int_equal(rbs_file_set_commit(&s, names, 4, &e), RBS_EWRITE);
    assert_non_null(strstr(e.msg, "previous one is unchanged"));
    for (int i = 0; i < 3; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, new_files[i][0]);
        char *d = get(p);
        assert_string_equal(d, new_files[i][1]);
        free(d);
    }
    assert_int_equal(count_prefix(dir, ".rbs-set"), 0);
    /* part-way through the renames (as a crash after results.bin was replaced): no results.json is left
     * (no mixed set can be read), the marker says why, and the next commit completes the folder */
    setenv("RBS_TEST_FAULT", "swap-busy:vol,inplace-stop:results.json", 1);
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK);
    for (int i = 0; i < 3; i++) {
        rbs_file_set_path(&s, new_files[i][0], p, sizeof p);
        assert_int_equal(rbs_file_write(p, "x4", 2, &e), RBS_OK);
    }
    rbs_error_clear(&e);
    assert_int_equal(rbs_file_set_commit(&s, names, 4, &e), RBS_EWRITE);
    assert_non_null(strstr(e.msg, "marked incomplete"));
    snprintf(p, sizeof p, "%s/results.json", dir);
    assert_int_equal(access(p, F_OK), -1);
    snprintf(p, sizeof p, "%s/.rbs-set-incomplete", dir);
    assert_int_equal(access(p, F_OK), 0);
    assert_int_equal(count_prefix(dir, ".rbs-set-new."), 0);
    setenv("RBS_TEST_FAULT", "swap-busy:vol", 1);
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK); /* the marked folder is a results folder */
    for (int i = 0; i < 3; i++) {
        rbs_file_set_path(&s, new_files[i][0], p, sizeof p);
        assert_int_equal(rbs_file_write(p, "x5", 2, &e), RBS_OK);
    }
    assert_int_equal(rbs_file_set_commit(&s, names, 4, &e), RBS_OK);
    for (int i = 0; i < 3; i++) {
        snprintf(p, sizeof p, "%s/%s", dir, new_files[i][0]);
        char *d = get(p);
        assert_string_equal(d, "x5");
        free(d);
    }
    assert_int_equal(count_prefix(dir, ".rbs-set"), 0);
    /* only report.pdf replaced (a cached run): results.json stays */
    assert_int_equal(rbs_file_set_begin(&s, dir, &e), RBS_OK);
    rbs_file_set_path(&s, "report.pdf", p, sizeof p);
    assert_int_equal(rbs_file_write(p, "%PDF", 4, &e), RBS_OK);
    static const char *const report_only[] = {"report.pdf"};
    assert_int_equal(rbs_file_set_commit(&s, report_only, 1, &e), RBS_OK);
    snprintf(p, sizeof p, "%s/results.json", dir);
    char *d = get(p);
    assert_string_equal(d, "x5");
    free(d);
    unsetenv("RBS_TEST_FAULT");
}

TEST_MAIN(
          cmocka_unit_test_setup_teardown(test_read, setup, teardown),
          cmocka_unit_test_setup_teardown(test_check_output, setup, teardown),
          cmocka_unit_test_setup_teardown(test_write, setup, teardown),
          cmocka_unit_test_setup_teardown(test_set, setup, teardown),
          cmocka_unit_test_setup_teardown(test_lock, setup, teardown),
          cmocka_unit_test_setup_teardown(test_not_input, setup, teardown),
          cmocka_unit_test_setup_teardown(test_set_inside, setup, teardown),
          cmocka_unit_test_setup_teardown(test_buf, setup, teardown))
