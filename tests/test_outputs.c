// SPDX-License-Identifier: MIT
// amphibox — outputs and guard rails through the real program (AMPH_BINARY):
// FIFOs, device nodes and '-' streamed in place; symlinks written through;
// a replaced file's mode and owner kept, a read-only one not replaced (by
// root either); long names; the file size limit; SIGQUIT;
// write errors on standard output; runs shorter than a step; output names
// whose extension does not match; clips kept after a failure or not left
// behind with no frames. Each case checks its message and exit status. All
// files are made in a mkdtemp folder: /dev is only opened (/dev/full, for
// writing), never created or replaced.
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <grp.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ensure.h"

#ifndef AMPH_BINARY
#error "AMPH_BINARY must name the amphibox program"
#endif

/* A sweep of one point, short and with a whole turn in its window. */
#define SWEEP1 "sweep motor.omega 24 24 1 settle 0 measure 0.5"
#define CSV_HEADER "motor.omega[rad/s],speed[m/s]"

/* A sweep CSV after its provenance comment line ("# amphibox ..."). */
static const char *csv_body(const char *csv) {
    if (strncmp(csv, "# amphibox ", 11) != 0) return csv;
    const char *nl = strchr(csv, '\n');
    return nl ? nl + 1 : csv;
}

/* ---------------------------------------------------------------- helpers */

typedef struct run_opts {
    const char *cwd; ///< the child's folder (NULL: this one)
    int out_fd;      ///< >= 0: the child's standard output; else captured
    long fsize;      ///< > 0: RLIMIT_FSIZE, bytes
    long uid;        ///< > 0: run as this user and group (when we are root)
} run_opts;

typedef struct run_result {
    int status;      ///< exit status, 128 + signal when killed, -1 when it could not run
    size_t out_n;
    char out[1 << 16];
    char err[1 << 14];
} run_result;

static run_result g_r;

static size_t slurp_fd(FILE *f, char *buf, size_t cap) {
    rewind(f);
    size_t n = fread(buf, 1, cap - 1, f);
    buf[n] = '\0';
    return n;
}

/// Runs amphibox with argv (argv[0] ignored), stdin empty; fills g_r.
static int run_amph(const char *const *argv, const run_opts *o) {
    static const run_opts none = {NULL, -1, 0, 0};
    if (!o) o = &none;
    g_r.status = -1;
    g_r.out_n = 0;
    g_r.out[0] = g_r.err[0] = '\0';
    FILE *fo = tmpfile(), *fe = tmpfile();
    if (!fo || !fe) return -1;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        int in = open("/dev/null", O_RDONLY);
        if (in >= 0) dup2(in, 0);
        dup2(o->out_fd >= 0 ? o->out_fd : fileno(fo), 1);
        dup2(fileno(fe), 2);
        if (o->cwd && chdir(o->cwd) != 0) _exit(126);
        if (o->uid > 0 && (setgroups(0, NULL) != 0 || setgid((gid_t)o->uid) != 0 || setuid((uid_t)o->uid) != 0))
            _exit(126);
        struct rlimit nocore = {0, 0};
        setrlimit(RLIMIT_CORE, &nocore);
        if (o->fsize > 0) {
            struct rlimit fs = {(rlim_t)o->fsize, (rlim_t)o->fsize};
            setrlimit(RLIMIT_FSIZE, &fs);
        }
        char *args[32];
        int n = 0;
        args[n++] = (char *)AMPH_BINARY;
        for (int i = 1; argv[i] && n < 31; i++) args[n++] = (char *)argv[i];
        args[n] = NULL;
        execv(AMPH_BINARY, args);
        _exit(127);
    }
    int st;
    if (waitpid(pid, &st, 0) != pid) return -1;
    g_r.out_n = slurp_fd(fo, g_r.out, sizeof g_r.out);
    slurp_fd(fe, g_r.err, sizeof g_r.err);
    fclose(fo);
    fclose(fe);
    g_r.status = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
    return g_r.status;
}

/// `amphibox -c TEXT` in folder cwd (may be NULL).
static int run_c_in(const char *cwd, const char *text) {
    const char *argv[] = {"amphibox", "-c", text, NULL};
    run_opts o = {cwd, -1, 0, 0};
    return run_amph(argv, &o);
}

/// Prints what the program said when a check is about to fail.
static void show(const char *what) {
    fprintf(stderr, "  %s: status %d\n  stdout: '%.300s'\n  stderr: '%s'\n", what, g_r.status, g_r.out, g_r.err);
}

static int count_lines(const char *s) {
    int n = 0;
    for (; *s; s++) n += *s == '\n';
    return n;
}

/// Entries of dir other than . and ..; *temps counts names holding ".tmp".
static int entries(const char *dir, int *temps) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0, t = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        n++;
        t += strstr(e->d_name, ".tmp") != NULL;
    }
    closedir(d);
    if (temps) *temps = t;
    return n;
}

static int no_temps(const char *dir) {
    int t = -1;
    return entries(dir, &t) >= 0 && t == 0;
}

/// Removes dir and what is in it (one level deep, then its subfolders).
static void remove_tree(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    char p[4096];
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat st;
        if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode))
            remove_tree(p);
        else
            unlink(p);
    }
    closedir(d);
    rmdir(dir);
}

static long file_size(const char *path) {
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static size_t read_file(const char *path, char *buf, size_t cap) {
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    size_t n = fread(buf, 1, cap - 1, f);
    buf[n] = '\0';
    fclose(f);
    return n;
}

/// Starts a child that reads the FIFO to its end into sink; returns its pid.
static pid_t fifo_reader(const char *fifo, const char *sink) {
    pid_t pid = fork();
    if (pid != 0) return pid;
    alarm(60); /* never outlive a test that went wrong */
    int in = open(fifo, O_RDONLY);
    int out = open(sink, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    char buf[4096];
    ssize_t n;
    while (in >= 0 && out >= 0 && (n = read(in, buf, sizeof buf)) > 0)
        if (write(out, buf, (size_t)n) != n) break;
    _exit(in >= 0 && out >= 0 ? 0 : 1);
}

/// Waits for the reader; if the program never opened the FIFO, lets it go.
static int fifo_reader_wait(pid_t pid, const char *fifo) {
    int fd = open(fifo, O_WRONLY | O_NONBLOCK); /* fails (ENXIO) once it is gone */
    if (fd >= 0) close(fd);
    int st;
    return waitpid(pid, &st, 0) == pid && WIFEXITED(st) && WEXITSTATUS(st) == 0 ? 0 : -1;
}

/* ---------------------------------------------------------------- in place */

AMPH_TEST(outputs, fifo_is_streamed_not_replaced) {
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char fifo[128], got[128], cmd[512], expect[256];
    snprintf(fifo, sizeof fifo, "%s/pipe", dir);
    snprintf(got, sizeof got, "%s/got", dir);
    ENSURE(mkfifo(fifo, 0600) == 0);
    /* a sweep's CSV */
    pid_t rd = fifo_reader(fifo, got);
    ENSURE(rd > 0);
    snprintf(cmd, sizeof cmd, SWEEP1 " out %s", fifo);
    run_c_in(NULL, cmd);
    ENSURE(fifo_reader_wait(rd, fifo) == 0);
    snprintf(expect, sizeof expect, "sweep: wrote %s (1 point, ", fifo);
    if (g_r.status != 0 || strncmp(g_r.out, expect, strlen(expect)) != 0) show(cmd);
    ENSURE(g_r.status == 0 && !strncmp(g_r.out, expect, strlen(expect)) && g_r.err[0] == '\0');
    static char bytes[1 << 16];
    ENSURE(read_file(got, bytes, sizeof bytes) > 100 && !strncmp(csv_body(bytes), CSV_HEADER, strlen(CSV_HEADER)));
    ENSURE(count_lines(bytes) == 3); /* provenance, header, the point */
    struct stat st;
    ENSURE(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode)); /* still a FIFO */
    ENSURE(no_temps(dir));
#if AMPH_HAS_RENDER
    /* a snapshot's PNG */
    rd = fifo_reader(fifo, got);
    ENSURE(rd > 0);
    snprintf(cmd, sizeof cmd, "set render.width 64; set render.height 36; snapshot %s", fifo);
    run_c_in(NULL, cmd);
    ENSURE(fifo_reader_wait(rd, fifo) == 0);
    if (g_r.status != 0) show(cmd);
    ENSURE(g_r.status == 0 && strstr(g_r.out, "snapshot: wrote "));
    size_t n = read_file(got, bytes, sizeof bytes);
    ENSURE(n > 100 && !memcmp(bytes, "\x89PNG\r\n\x1a\n", 8));
    ENSURE(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
    /* an MP4 needs to seek back to its index: refused, in one line */
    rd = fifo_reader(fifo, got);
    ENSURE(rd > 0);
    snprintf(cmd, sizeof cmd, "set render.width 64; set render.height 36; record %s 0.1", fifo);
    run_c_in(NULL, cmd);
    ENSURE(fifo_reader_wait(rd, fifo) == 0);
    if (g_r.status != 1 || !strstr(g_r.err, "the output cannot seek")) show(cmd);
    ENSURE(g_r.status == 1 && count_lines(g_r.err) == 1 && strstr(g_r.err, "the output cannot seek"));
    ENSURE(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode));
#endif
    ENSURE(no_temps(dir));
    remove_tree(dir);
}

AMPH_TEST(outputs, device_node_is_written_in_place) {
    /* A null device made here (as root, where mknod is allowed), never /dev. */
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char node[128], cmd[512];
    snprintf(node, sizeof node, "%s/null", dir);
    if (mknod(node, S_IFCHR | 0666, makedev(1, 3)) != 0) {
        fprintf(stderr, "  (skipped: mknod: %s)\n", strerror(errno));
        remove_tree(dir);
        return;
    }
    snprintf(cmd, sizeof cmd, SWEEP1 " out %s", node);
    if (run_c_in(NULL, cmd) != 0) show(cmd);
    ENSURE(g_r.status == 0 && strstr(g_r.out, "sweep: wrote "));
#if AMPH_HAS_RENDER
    /* /dev/null can seek, so even a clip goes there */
    snprintf(cmd, sizeof cmd, "set render.width 64; set render.height 36; snapshot %s; record %s 0.1", node, node);
    if (run_c_in(NULL, cmd) != 0) show(cmd);
    ENSURE(g_r.status == 0 && strstr(g_r.out, "record: wrote "));
#endif
    struct stat st;
    ENSURE(lstat(node, &st) == 0 && S_ISCHR(st.st_mode) && st.st_rdev == makedev(1, 3));
    ENSURE(entries(dir, NULL) == 1);
    remove_tree(dir);
}

AMPH_TEST(outputs, dash_is_standard_output) {
    run_c_in(NULL, SWEEP1 " out -");
    if (g_r.status != 0) show("out -");
    ENSURE(g_r.status == 0 && !strncmp(csv_body(g_r.out), CSV_HEADER, strlen(CSV_HEADER)));
    ENSURE(count_lines(g_r.out) == 3 && !strstr(g_r.out, "sweep: wrote")); /* the CSV alone */
#if AMPH_HAS_RENDER
    run_c_in(NULL, "set render.width 64; set render.height 36; snapshot -");
    if (g_r.status != 0) show("snapshot -");
    ENSURE(g_r.status == 0 && g_r.out_n > 100 && !memcmp(g_r.out, "\x89PNG\r\n\x1a\n", 8));
    ENSURE(!strncmp(g_r.err, "snapshot: wrote - (64x36, ", 26)); /* the note on stderr, beside the PNG */
#endif
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    ENSURE(entries(dir, NULL) == 0);
    run_c_in(dir, SWEEP1 " out -");
    ENSURE(g_r.status == 0 && entries(dir, NULL) == 0); /* no file named '-' */
    remove_tree(dir);
}

/* ---------------------------------------------------------------- replaced files */

AMPH_TEST(outputs, symlink_is_written_through) {
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char real[128], link[128], a[128], b[128], far[128], made[128], cmd[512], buf[256];
    snprintf(real, sizeof real, "%s/real.csv", dir);
    snprintf(link, sizeof link, "%s/link.csv", dir);
    snprintf(a, sizeof a, "%s/a", dir);
    snprintf(b, sizeof b, "%s/b", dir);
    snprintf(far, sizeof far, "%s/a/far.csv", dir);
    snprintf(made, sizeof made, "%s/b/made.csv", dir);
    FILE *f = fopen(real, "w");
    ENSURE(f != NULL && fputs("old\n", f) >= 0 && fclose(f) == 0);
    ENSURE(chmod(real, 0640) == 0);
    ENSURE(symlink("real.csv", link) == 0);
    ENSURE(mkdir(a, 0755) == 0 && mkdir(b, 0755) == 0);
    ENSURE(symlink("../b/made.csv", far) == 0); /* to a file that does not exist yet, in another folder */
    snprintf(cmd, sizeof cmd, SWEEP1 " out %s; " SWEEP1 " out %s", link, far);
    if (run_c_in(NULL, cmd) != 0) show(cmd);
    ENSURE(g_r.status == 0 && g_r.err[0] == '\0');
    struct stat st;
    /* the links are kept, pointing where they did */
    ENSURE(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
    ssize_t n = readlink(link, buf, sizeof buf - 1);
    ENSURE(n == 8 && !memcmp(buf, "real.csv", 8));
    ENSURE(lstat(far, &st) == 0 && S_ISLNK(st.st_mode));
    /* the targets hold the CSV; the replaced one keeps its mode */
    static char bytes[1 << 14];
    ENSURE(read_file(real, bytes, sizeof bytes) > 100 && !strncmp(csv_body(bytes), CSV_HEADER, strlen(CSV_HEADER)));
    ENSURE(lstat(real, &st) == 0 && S_ISREG(st.st_mode) && (st.st_mode & 07777) == 0640);
    ENSURE(read_file(made, bytes, sizeof bytes) > 100 && !strncmp(csv_body(bytes), CSV_HEADER, strlen(CSV_HEADER)));
    ENSURE(lstat(made, &st) == 0 && S_ISREG(st.st_mode));
    ENSURE(entries(dir, NULL) == 4 && entries(a, NULL) == 1 && entries(b, NULL) == 1);
    ENSURE(no_temps(dir) && no_temps(a) && no_temps(b));
    remove_tree(dir);
}

AMPH_TEST(outputs, replaced_file_keeps_its_mode) {
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    static const mode_t modes[] = {0640, 0600, 0604};
    for (size_t i = 0; i < sizeof modes / sizeof modes[0]; i++) {
        char path[128], cmd[512];
        snprintf(path, sizeof path, "%s/m%zu.csv", dir, i);
        FILE *f = fopen(path, "w");
        ENSURE(f != NULL && fclose(f) == 0);
        ENSURE(chmod(path, modes[i]) == 0);
        snprintf(cmd, sizeof cmd, SWEEP1 " out %s", path);
        if (run_c_in(NULL, cmd) != 0) show(cmd);
        ENSURE(g_r.status == 0);
        struct stat st;
        ENSURE(stat(path, &st) == 0 && st.st_size > 100);
        if ((st.st_mode & 07777) != modes[i])
            fprintf(stderr, "  %s: mode %o, was %o\n", path, (unsigned)(st.st_mode & 07777), (unsigned)modes[i]);
        ENSURE((st.st_mode & 07777) == modes[i]);
    }
    ENSURE(no_temps(dir));
    remove_tree(dir);
}

/* 1 when user uid could run the program: every folder above it open to
   them (a checkout under a private folder, such as mktemp -d's, is not). */
static int runnable_by(uid_t uid) {
    pid_t pid = fork();
    if (pid < 0) return 0;
    if (pid == 0) _exit(setgid((gid_t)uid) == 0 && setuid(uid) == 0 && access(AMPH_BINARY, X_OK) == 0 ? 0 : 1);
    int st;
    return waitpid(pid, &st, 0) == pid && WIFEXITED(st) && WEXITSTATUS(st) == 0;
}

AMPH_TEST(outputs, read_only_file_is_not_replaced) {
    /* A file whose mode gives its owner no write bit is left alone, by root
       too (root may write it, but its mode says it is not to change): the
       output fails with one line naming the file, before the work, and the
       file keeps its bytes, mode and owner, reached by its name or through
       a symlink. */
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char path[128], link[128], cmd[512], expect[512];
    snprintf(path, sizeof path, "%s/keep.csv", dir);
    snprintf(link, sizeof link, "%s/link.csv", dir);
    FILE *f = fopen(path, "w");
    ENSURE(f != NULL && fputs("mine\n", f) >= 0 && fclose(f) == 0);
    ENSURE(chmod(path, 0444) == 0 && symlink("keep.csv", link) == 0);
    const int root = geteuid() == 0;
    if (root) ENSURE(chown(path, 65534, 65534) == 0); /* another user's: the owner must not become root */
    struct stat before, st;
    ENSURE(stat(path, &before) == 0);
    const char *names[2] = {path, link};
    for (int k = 0; k < 2; k++) {
        snprintf(cmd, sizeof cmd, SWEEP1 " out %s", names[k]);
        run_c_in(NULL, cmd);
        snprintf(expect, sizeof expect, "-c: sweep: cannot write '%s': it is read-only (mode 0444), so it is not "
                                        "replaced\n", names[k]);
        if (g_r.status != 1 || strcmp(g_r.err, expect) != 0) show(cmd);
        ENSURE(g_r.status == 1 && !strcmp(g_r.err, expect) && count_lines(g_r.err) == 1);
        char bytes[64];
        ENSURE(read_file(path, bytes, sizeof bytes) == 5 && !strcmp(bytes, "mine\n"));
        ENSURE(stat(path, &st) == 0 && (st.st_mode & 07777) == 0444 && st.st_uid == before.st_uid &&
               st.st_gid == before.st_gid && st.st_ino == before.st_ino);
        ENSURE(lstat(link, &st) == 0 && S_ISLNK(st.st_mode));
        ENSURE(entries(dir, NULL) == 2 && no_temps(dir));
    }
#if AMPH_HAS_RENDER
    /* a still, a clip and a chart are outputs like any other */
    char png[128];
    snprintf(png, sizeof png, "%s/keep.png", dir);
    f = fopen(png, "w");
    ENSURE(f != NULL && fputs("mine\n", f) >= 0 && fclose(f) == 0 && chmod(png, 0444) == 0);
    snprintf(cmd, sizeof cmd, "set render.width 64; set render.height 36; snapshot %s", png);
    run_c_in(NULL, cmd);
    snprintf(expect, sizeof expect, "-c: snapshot: cannot write '%s': it is read-only (mode 0444), so it is not "
                                    "replaced\n", png);
    if (g_r.status != 1 || strcmp(g_r.err, expect) != 0) show(cmd);
    ENSURE(g_r.status == 1 && !strcmp(g_r.err, expect));
    ENSURE(file_size(png) == 5 && no_temps(dir));
#endif
    if (root && !runnable_by(65534))
        fprintf(stderr, "  the part as another user is left out: user 65534 cannot reach %s from here\n", AMPH_BINARY);
    if (root && runnable_by(65534)) {
        /* another user, in a folder they may write: a file of ours of mode
           0644 is not theirs to write, so not theirs to replace either;
           one of mode 0666 is, and keeps its mode (not its owner: only
           root gives a file away) */
        char mine[128], open_to_all[128];
        snprintf(mine, sizeof mine, "%s/mine.csv", dir);
        snprintf(open_to_all, sizeof open_to_all, "%s/all.csv", dir);
        f = fopen(mine, "w");
        ENSURE(f != NULL && fputs("mine\n", f) >= 0 && fclose(f) == 0 && chmod(mine, 0644) == 0);
        f = fopen(open_to_all, "w");
        ENSURE(f != NULL && fputs("mine\n", f) >= 0 && fclose(f) == 0 && chmod(open_to_all, 0666) == 0);
        ENSURE(chmod(dir, 0777) == 0);
        snprintf(cmd, sizeof cmd, SWEEP1 " out %s", mine);
        const char *argv[] = {"amphibox", "-c", cmd, NULL};
        run_opts as_nobody = {NULL, -1, 0, 65534};
        run_amph(argv, &as_nobody);
        snprintf(expect, sizeof expect, "-c: sweep: cannot write '%s': Permission denied (mode 0644, owner 0), so it "
                                        "is not replaced\n", mine);
        if (g_r.status != 1 || strcmp(g_r.err, expect) != 0) show(cmd);
        ENSURE(g_r.status == 1 && !strcmp(g_r.err, expect));
        ENSURE(stat(mine, &st) == 0 && st.st_uid == 0 && (st.st_mode & 07777) == 0644 && st.st_size == 5);
        snprintf(cmd, sizeof cmd, SWEEP1 " out %s", open_to_all);
        if (run_amph(argv, &as_nobody) != 0) show(cmd);
        ENSURE(g_r.status == 0);
        ENSURE(stat(open_to_all, &st) == 0 && (st.st_mode & 07777) == 0666 && st.st_size > 100);
        ENSURE(no_temps(dir));
    }
    remove_tree(dir);
}

AMPH_TEST(outputs, replaced_file_keeps_its_owner_and_mode) {
    /* A writable file of mode 0640 is replaced by a new one (another inode)
       with mode 0640; as root, it keeps its owner and group too (here
       another user's, 65534). */
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char path[128], cmd[512];
    snprintf(path, sizeof path, "%s/theirs.csv", dir);
    FILE *f = fopen(path, "w");
    ENSURE(f != NULL && fputs("old\n", f) >= 0 && fclose(f) == 0);
    ENSURE(chmod(path, 0640) == 0);
    const int root = geteuid() == 0;
    if (root) ENSURE(chown(path, 65534, 65534) == 0);
    struct stat before, st;
    ENSURE(stat(path, &before) == 0);
    snprintf(cmd, sizeof cmd, SWEEP1 " out %s", path);
    if (run_c_in(NULL, cmd) != 0) show(cmd);
    ENSURE(g_r.status == 0 && g_r.err[0] == '\0');
    static char bytes[1 << 14];
    ENSURE(read_file(path, bytes, sizeof bytes) > 100 && !strncmp(csv_body(bytes), CSV_HEADER, strlen(CSV_HEADER)));
    ENSURE(stat(path, &st) == 0 && st.st_ino != before.st_ino && (st.st_mode & 07777) == 0640);
    if (root) {
        if (st.st_uid != 65534 || st.st_gid != 65534)
            fprintf(stderr, "  owner %ld:%ld, was 65534:65534\n", (long)st.st_uid, (long)st.st_gid);
        ENSURE(st.st_uid == 65534 && st.st_gid == 65534);
    }
    ENSURE(entries(dir, NULL) == 1 && no_temps(dir));
    remove_tree(dir);
}

AMPH_TEST(outputs, long_file_name_fits) {
    /* A 250-byte name is legal (NAME_MAX 255); ".NAME.tmp-PID-N" beside it is
       not, so the temporary's name is shortened. 255 bytes works too. */
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    static const int lens[] = {250, 255};
    for (size_t i = 0; i < 2; i++) {
        char name[256], path[512], cmd[1024];
        int len = lens[i];
        memset(name, 'a' + (int)i, (size_t)len - 4);
        memcpy(name + len - 4, ".csv", 5);
        ENSURE((int)strlen(name) == len);
        snprintf(path, sizeof path, "%s/%s", dir, name);
        snprintf(cmd, sizeof cmd, SWEEP1 " out %s", path);
        if (run_c_in(NULL, cmd) != 0) show(cmd);
        ENSURE(g_r.status == 0 && g_r.err[0] == '\0');
        ENSURE(file_size(path) > 100);
        /* and once more, replacing it */
        ENSURE(run_c_in(NULL, cmd) == 0 && file_size(path) > 100);
    }
    ENSURE(entries(dir, NULL) == 2 && no_temps(dir));
    remove_tree(dir);
}

AMPH_TEST(outputs, file_size_limit_fails_with_a_message) {
    /* Past RLIMIT_FSIZE the kernel sends SIGXFSZ, which would end the program
       and leave its temporary: the write fails instead, in one line. */
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char path[128], cmd[512], expect[256];
    snprintf(path, sizeof path, "%s/s.csv", dir);
    /* 21 points: about 2 KB of CSV against a limit of 1 KB */
    snprintf(cmd, sizeof cmd, "sweep motor.omega 20 30 0.5 settle 0 measure 0.7 out %s", path);
    const char *argv[] = {"amphibox", "-c", cmd, NULL};
    run_opts o = {NULL, -1, 1024, 0};
    run_amph(argv, &o);
    snprintf(expect, sizeof expect, "-c: sweep: writing '%s': File too large\n", path);
    if (g_r.status != 1 || strcmp(g_r.err, expect) != 0) show(cmd);
    ENSURE(g_r.status == 1 && !strcmp(g_r.err, expect));
    ENSURE(entries(dir, NULL) == 0);
    remove_tree(dir);
}

AMPH_TEST(outputs, sigquit_cleans_up_like_sigint) {
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char made[128], out[160];
    snprintf(made, sizeof made, "%s/made", dir);
    snprintf(out, sizeof out, "%s/f.csv", made);
    fflush(NULL);
    pid_t pid = fork();
    ENSURE(pid >= 0);
    if (pid == 0) {
        int devnull = open("/dev/null", O_WRONLY);
        if (devnull >= 0) {
            dup2(devnull, 1);
            dup2(devnull, 2);
        }
        struct rlimit nocore = {0, 0};
        setrlimit(RLIMIT_CORE, &nocore); /* SIGQUIT dumps core by default */
        char cmd[256];
        snprintf(cmd, sizeof cmd, "sweep motor.omega 10 50 0.05 settle 15 measure 15 threads 1 out %s", out);
        execl(AMPH_BINARY, "amphibox", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    /* wait until the temporary exists: the sweep is under way */
    int temps = 0;
    for (int k = 0; k < 400 && temps == 0; k++) {
        struct timespec ts = {0, 25 * 1000 * 1000};
        nanosleep(&ts, NULL);
        entries(made, &temps);
    }
    kill(pid, SIGQUIT);
    int st;
    ENSURE(waitpid(pid, &st, 0) == pid);
    ENSURE(temps == 1);
    ENSURE(WIFSIGNALED(st) && WTERMSIG(st) == SIGQUIT);
    int n = entries(dir, NULL);
    remove_tree(dir);
    ENSURE(n == 0); /* neither the temporary nor the folder made for it */
}

/* ---------------------------------------------------------------- standard output */

AMPH_TEST(outputs, failed_writes_on_stdout_are_errors) {
    /* /dev/full is opened for writing as the child's stdout (nothing in /dev
       is created or replaced): each case fails with one line on stderr. */
    int full = open("/dev/full", O_WRONLY);
    if (full < 0) {
        fprintf(stderr, "  (skipped: /dev/full: %s)\n", strerror(errno));
        return;
    }
    static const struct {
        const char *arg1, *arg2, *msg;
    } cases[] = {
        {"-c", "run 6; metrics", "-c: cannot write standard output: No space left on device\n"},
        {"-c", "echo hello", "-c: cannot write standard output: No space left on device\n"},
        {"-c", "list", "-c: cannot write standard output: No space left on device\n"},
        {"-c", "echo one; echo two", "-c: cannot write standard output: No space left on device\n"},
        {"--params-md", NULL, "amphibox: cannot write standard output: No space left on device\n"},
        {"-c", SWEEP1, "-c: sweep: cannot write standard output: No space left on device\n"},
        {"-c", SWEEP1 " out -", "-c: sweep: cannot write standard output: No space left on device\n"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *argv[] = {"amphibox", cases[i].arg1, cases[i].arg2, NULL};
        run_opts o = {NULL, full, 0, 0};
        run_amph(argv, &o);
        if (g_r.status != 1 || strcmp(g_r.err, cases[i].msg) != 0) show(cases[i].arg2 ? cases[i].arg2 : cases[i].arg1);
        ENSURE(g_r.status == 1);
        ENSURE(!strcmp(g_r.err, cases[i].msg)); /* one line, once */
    }
    close(full);
}

/* ---------------------------------------------------------------- guard rails */

AMPH_TEST(outputs, run_shorter_than_a_step_is_refused) {
    run_c_in(NULL, "run 0.0004");
    if (g_r.status != 1) show("run 0.0004");
    ENSURE(g_r.status == 1);
    ENSURE(!strcmp(g_r.err, "-c: run: 0.0004 s is shorter than one step (sim.dt 0.001 s): it would not move the world\n"));
    /* at a finer step the same time is 4 steps */
    ENSURE(run_c_in(NULL, "set sim.dt 1e-4; run 0.0004") == 0 && g_r.err[0] == '\0');
}

AMPH_TEST(outputs, sweep_csv_name_must_say_csv) {
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    run_c_in(dir, "sweep motor.omega 24 24 1 settle 0 measure 0.5 out a.txt");
    ENSURE(g_r.status == 1 &&
           !strcmp(g_r.err, "-c: sweep: 'a.txt': a sweep is written as CSV, so its name must end in .csv, not .txt\n"));
    run_c_in(dir, "sweep motor.omega 24 24 1 settle 0 measure 0.5 out table");
    ENSURE(g_r.status == 1 &&
           !strcmp(g_r.err, "-c: sweep: 'table': a sweep is written as CSV, so its name must end in .csv\n"));
    ENSURE(entries(dir, NULL) == 0);
    ENSURE(run_c_in(dir, "sweep motor.omega 24 24 1 settle 0 measure 0.5 out A.CSV") == 0);
    ENSURE(entries(dir, NULL) == 1);
    remove_tree(dir);
}

#if AMPH_HAS_RENDER

AMPH_TEST(outputs, output_names_must_match_what_is_written) {
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    static const struct {
        const char *cmd, *msg;
    } cases[] = {
        {"record x.avi 1", "-c: record: 'x.avi': a clip is written as an H.264 MP4 video, so its name must end in "
                           ".mp4, not .avi\n"},
        {"record start x.gif", "-c: record: 'x.gif': a clip is written as an H.264 MP4 video, so its name must end "
                               "in .mp4, not .gif\n"},
        {"snapshot a.jpg", "-c: snapshot: 'a.jpg': a snapshot is written as a PNG image, so its name must end in "
                           ".png, not .jpg\n"},
        {"snapshot shot", "-c: snapshot: 'shot': a snapshot is written as a PNG image, so its name must end in "
                          ".png\n"},
        {"record stop 0.1", "-c: record: stop takes no arguments, got '0.1' (a clip named 'stop' would need .mp4)\n"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char cmd[256];
        snprintf(cmd, sizeof cmd, "set render.width 64; set render.height 36; %s", cases[i].cmd);
        run_c_in(dir, cmd);
        if (g_r.status != 1 || strcmp(g_r.err, cases[i].msg) != 0) show(cases[i].cmd);
        ENSURE(g_r.status == 1 && !strcmp(g_r.err, cases[i].msg));
        ENSURE(entries(dir, NULL) == 0); /* nothing written under the wrong name */
    }
    /* the right names, in any case */
    ENSURE(run_c_in(dir, "set render.width 64; set render.height 36; snapshot a.PNG; record b.mp4 0.1") == 0);
    ENSURE(entries(dir, NULL) == 2);
    remove_tree(dir);
}

AMPH_TEST(outputs, encoder_settings_reach_the_clip) {
    /* record.crf and record.preset reach x264: a lower CRF keeps more of
       the picture in more bytes; a preset name outside x264's is refused
       with the choices. */
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    ENSURE(run_c_in(dir, "set render.width 320; set render.height 180; set record.crf 10; record a.mp4 0.5; "
                         "set record.crf 45; record b.mp4 0.5; set record.preset veryslow; record c.mp4 0.5") == 0);
    char a[128], b[128], c[128];
    snprintf(a, sizeof a, "%s/a.mp4", dir);
    snprintf(b, sizeof b, "%s/b.mp4", dir);
    snprintf(c, sizeof c, "%s/c.mp4", dir);
    ENSURE(file_size(a) > 3 * file_size(b) && file_size(b) > 1000);
    /* the same CRF 45, a slower preset: a smaller file */
    ENSURE(file_size(c) > 1000 && file_size(c) < file_size(b));
    run_c_in(dir, "set record.preset fastest");
    ENSURE(g_r.status == 1 && strstr(g_r.err, "ultrafast|superfast|veryfast") != NULL);
    remove_tree(dir);
}

/* The text after "-c \"" up to the closing quote in bytes (a PNG's tEXt
   chunk or an MP4's comment atom), into cmd; 0 when found. */
static int reproduce_command(const char *bytes, size_t n, char *cmd, size_t cap) {
    const char *key = "; reproduce: amphibox -c \"";
    for (size_t i = 0; i + strlen(key) < n; i++)
        if (!memcmp(bytes + i, key, strlen(key))) {
            const char *a = bytes + i + strlen(key), *b = memchr(a, '"', (size_t)(bytes + n - a));
            if (!b || (size_t)(b - a) >= cap) return -1;
            memcpy(cmd, a, (size_t)(b - a));
            cmd[b - a] = '\0';
            return 0;
        }
    return -1;
}

AMPH_TEST(outputs, pictures_and_clips_say_how_to_make_them_again) {
    /* a snapshot's PNG carries the commands that made it (the world's sets
       and runs, the view's sets, the snapshot): run in a fresh folder they
       make the same file, byte for byte; a clip's MP4 carries its own, with
       the record start where the clip began */
    char a[] = "/tmp/amph_out_XXXXXX", b[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(a) != NULL && mkdtemp(b) != NULL);
    ENSURE(run_c_in(a, "set foot.r2 6mm; set motor.omega 30; run 0.5; set motor.omega 34; set render.width 320; "
                       "set render.height 180; snapshot p.png; run 0.2; record start c.mp4; run 0.3; "
                       "set record.speed 0.5; run 0.2; record stop") == 0);
    static char png[1 << 20], png2[1 << 20], mp4[1 << 20];
    char path[128], cmd[4096];
    snprintf(path, sizeof path, "%s/p.png", a);
    size_t n = read_file(path, png, sizeof png);
    ENSURE(n > 100 && reproduce_command(png, n, cmd, sizeof cmd) == 0);
    ENSURE(!strcmp(cmd, "set motor.omega 30; set foot.r2 0.006; run 0.5; set motor.omega 34; set render.width 320; "
                        "set render.height 180; snapshot p.png"));
    ENSURE(run_c_in(b, cmd) == 0);
    snprintf(path, sizeof path, "%s/p.png", b);
    size_t n2 = read_file(path, png2, sizeof png2);
    ENSURE(n2 == n && !memcmp(png, png2, n));
    snprintf(path, sizeof path, "%s/c.mp4", a);
    size_t m = read_file(path, mp4, sizeof mp4);
    ENSURE(m > 1000 && reproduce_command(mp4, m, cmd, sizeof cmd) == 0);
    ENSURE(!strcmp(cmd, "set motor.omega 30; set foot.r2 0.006; run 0.5; set motor.omega 34; set render.width 320; "
                        "set render.height 180; run 0.2; record start c.mp4; run 0.3; set record.speed 0.5; run 0.2; "
                        "record stop"));
    remove_tree(a);
    remove_tree(b);
}

AMPH_TEST(outputs, clip_is_kept_when_a_later_command_fails) {
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    run_c_in(dir, "set render.width 64; set render.height 36; record start a.mp4; run 1; metrcs");
    if (g_r.status != 1) show("record start a.mp4; run 1; metrcs");
    ENSURE(g_r.status == 1);
    ENSURE(!strcmp(g_r.err, "-c: unknown command or parameter 'metrcs' (did you mean 'metrics'?)\n"
                            "record: clip kept: a.mp4 (60 frames)\n"));
    char mp4[128];
    snprintf(mp4, sizeof mp4, "%s/a.mp4", dir);
    ENSURE(file_size(mp4) > 1000);
    ENSURE(entries(dir, NULL) == 1);
    /* the short form's own run fails (the eccentric outruns the step): what
       was filmed up to there is kept, and the one error line says so */
    run_c_in(dir, "set render.width 64; set render.height 36; set motor.mode torque; set motor.torque 5e-4; "
                  "record c.mp4 2");
    ENSURE(g_r.status == 1);
    if (!strstr(g_r.err, "; record: clip kept: c.mp4 (15 frames)\n")) show("record c.mp4 2");
    ENSURE(!strncmp(g_r.err, "-c: record: sim: at t = 0.2510 s the eccentric turns 0.251 rad a step", 69) &&
           strstr(g_r.err, "; record: clip kept: c.mp4 (15 frames)\n") && count_lines(g_r.err) == 1);
    snprintf(mp4, sizeof mp4, "%s/c.mp4", dir);
    ENSURE(file_size(mp4) > 1000);
    ENSURE(entries(dir, NULL) == 2);
    remove(mp4);
    /* a clip left open by a program that succeeds is kept the same way */
    run_c_in(dir, "set render.width 64; set render.height 36; record start b.mp4; run 0.5");
    ENSURE(g_r.status == 0 && !strcmp(g_r.err, "record: clip kept: b.mp4 (30 frames)\n"));
    ENSURE(entries(dir, NULL) == 2 && no_temps(dir));
    remove_tree(dir);
}

AMPH_TEST(outputs, clip_with_no_frames_is_not_left_behind) {
    char dir[] = "/tmp/amph_out_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    /* left open at exit */
    run_c_in(dir, "set render.width 64; set render.height 36; record start a.mp4");
    if (g_r.status != 1) show("record start a.mp4");
    ENSURE(g_r.status == 1);
    ENSURE(!strcmp(g_r.err,
                   "amphibox: record: a.mp4 not written: the clip has no frames (nothing ran since record start)\n"));
    ENSURE(entries(dir, NULL) == 0);
    /* stopped by hand */
    run_c_in(dir, "set render.width 64; set render.height 36; record start b.mp4; record stop");
    if (g_r.status != 1) show("record start b.mp4; record stop");
    ENSURE(g_r.status == 1);
    ENSURE(!strcmp(g_r.err, "-c: record: b.mp4 not written: the clip has no frames (nothing ran since record start)\n"));
    ENSURE(entries(dir, NULL) == 0);
    remove_tree(dir);
}

#endif

#include "file_sink.h"

/* Writes text through a sink open on path (confined or not); 0 on success,
   else -1 with the message in why. */
static int sink_write(amph_sink *k, const char *text, char *why, size_t cap) {
    amph_err e = {{0}};
    int rc = k->write(k->ctx, text, strlen(text));
    rc = k->finish(k->ctx, rc == 0, &e) == 0 && rc == 0 ? 0 : -1;
    snprintf(why, cap, "%s", e.msg);
    return rc;
}

AMPH_TEST(outputs, a_confined_sink_never_follows_a_link) {
    /* the page's files (amph_file_sink_confine): a link in the way is
       refused when the file is opened, and a link swapped in while it is
       written (the folder, or the file) cannot lead the bytes out */
    char top[] = "/tmp/amph_confine_XXXXXX";
    ENSURE(mkdtemp(top) != NULL);
    char root[128], outside[128], p[256], q[256], why[512];
    snprintf(root, sizeof root, "%s/root", top);
    snprintf(outside, sizeof outside, "%s/outside", top);
    ENSURE(mkdir(root, 0777) == 0 && mkdir(outside, 0777) == 0);
    snprintf(p, sizeof p, "%s/linkdir", root);
    ENSURE(symlink(outside, p) == 0);
    snprintf(p, sizeof p, "%s/f.csv", root);
    snprintf(q, sizeof q, "%s/f.csv", outside);
    ENSURE(symlink(q, p) == 0);
    amph_file_sink_confine(root);
    amph_sink k;
    amph_err e = {{0}};
    /* a link on the way, or as the file: refused at once */
    snprintf(p, sizeof p, "%s/linkdir/x.csv", root);
    ENSURE(amph_file_sink_open(&k, p, &e) != 0 && strstr(e.msg, "symbolic link"));
    snprintf(p, sizeof p, "%s/f.csv", root);
    ENSURE(amph_file_sink_open(&k, p, &e) != 0 && strstr(e.msg, "symbolic link"));
    /* outside the root by name: refused */
    snprintf(p, sizeof p, "%s/x.csv", outside);
    ENSURE(amph_file_sink_open(&k, p, &e) != 0 && strstr(e.msg, "files go under"));
    /* the folder swapped for a link while the file is written: the bytes
       land in the folder that was opened, never outside */
    snprintf(p, sizeof p, "%s/sub", root);
    ENSURE(mkdir(p, 0777) == 0);
    snprintf(p, sizeof p, "%s/sub/a.csv", root);
    ENSURE(amph_file_sink_open(&k, p, &e) == 0);
    char from[256], to[256];
    snprintf(from, sizeof from, "%s/sub", root);
    snprintf(to, sizeof to, "%s/sub.old", root);
    ENSURE(rename(from, to) == 0 && symlink(outside, from) == 0);
    ENSURE(sink_write(&k, "a\n", why, sizeof why) == 0);
    snprintf(p, sizeof p, "%s/sub.old/a.csv", root);
    ENSURE(file_size(p) == 2);
    /* the file swapped for a link before the rename: refused, nothing written */
    snprintf(p, sizeof p, "%s/b.csv", root);
    ENSURE(amph_file_sink_open(&k, p, &e) == 0);
    snprintf(q, sizeof q, "%s/b.csv", outside);
    ENSURE(symlink(q, p) == 0);
    ENSURE(sink_write(&k, "b\n", why, sizeof why) != 0 && strstr(why, "symbolic link"));
    /* the last folder is made, as it is without a root */
    snprintf(p, sizeof p, "%s/new/c.csv", root);
    ENSURE(amph_file_sink_open(&k, p, &e) == 0 && sink_write(&k, "c\n", why, sizeof why) == 0 && file_size(p) == 2);
    amph_file_sink_confine(NULL);
    int out_files = 0, temps = 0;
    out_files = entries(outside, &temps);
    ENSURE(out_files == 0);
    snprintf(p, sizeof p, "%s/sub.old", root);
    ENSURE(no_temps(root) && no_temps(p));
    remove_tree(top);
}
