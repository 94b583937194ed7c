// SPDX-License-Identifier: MIT
// amphibox — atomic file output: temp file in the same folder, rename() on success;
// devices, FIFOs and '-' written in place; symlinks written through.
#include "file_sink.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/vfs.h>
#endif

#ifndef NAME_MAX
#define NAME_MAX 255
#endif

typedef struct file_sink {
    FILE *f;
    char *path, *temp;
    char *target; ///< where the bytes go: path, or the file its symlinks lead to
    int err_no; ///< errno of the first failure, 0 if none
    int slot;   ///< its entry in g_temps, or -1
    char *made; ///< the folder it created, removed again on failure (or NULL)
    int stream; ///< 1: written in place (device, FIFO, '-'): no temporary, no rename
    int own_f;  ///< 1: f is ours to close (0 for standard output)
    int dirfd;  ///< opened beneath a root (amph_file_sink_confine): its folder, else -1
    const char *tbase, *base; ///< then: the temporary's and the file's names in dirfd
} file_sink;

/* The folder this thread's sinks are confined to ("" none). */
static _Thread_local char t_root[4096];

void amph_file_sink_confine(const char *root) { snprintf(t_root, sizeof t_root, "%s", root ? root : ""); }

static atomic_uint g_counter;

/* ---------------------------------------------------------------- signals */

/* Temporary files being written now, so that a program stopped by a signal
   (Ctrl-C in the middle of a sweep or a clip) removes them: unlink is
   async-signal-safe, and a slot is published only once its name is whole. */
#define MAX_TEMPS 16
static char g_temps[MAX_TEMPS][4096];
static char g_made[MAX_TEMPS][4096]; /* the folder made for it, or "" */
static atomic_int g_temp_used[MAX_TEMPS];

static int temp_register(const char *path, const char *made) {
    /* a name that does not fit is not cleaned on a signal rather than cut short */
    if (strlen(path) >= sizeof g_temps[0] || (made && strlen(made) >= sizeof g_made[0])) return -1;
    for (int i = 0; i < MAX_TEMPS; i++) {
        int expect = 0;
        if (atomic_compare_exchange_strong(&g_temp_used[i], &expect, -1)) {
            snprintf(g_temps[i], sizeof g_temps[i], "%s", path);
            snprintf(g_made[i], sizeof g_made[i], "%s", made ? made : "");
            atomic_store(&g_temp_used[i], 1);
            return i;
        }
    }
    return -1; /* more than MAX_TEMPS at once: written, but not cleaned on a signal */
}

static void temp_unregister(int slot) {
    if (slot >= 0) atomic_store(&g_temp_used[slot], 0);
}

static void on_signal(int sig) {
    for (int i = 0; i < MAX_TEMPS; i++)
        if (atomic_load(&g_temp_used[i]) == 1) {
            unlink(g_temps[i]);
            if (g_made[i][0]) rmdir(g_made[i]);
        }
    signal(sig, SIG_DFL);
    raise(sig);
}

void amph_file_sink_clean_on_signals(void) {
    /* Past RLIMIT_FSIZE a write fails with EFBIG, reported like a full disk,
       instead of the default SIGXFSZ ending the program with its temporary. */
    signal(SIGXFSZ, SIG_IGN);
    const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(sigs[i], &sa, NULL);
    }
}

static int fs_write(void *ctx, const void *data, size_t n) {
    file_sink *s = ctx;
    if (s->err_no) return -1;
    errno = 0;
    if (n && fwrite(data, 1, n, s->f) != n) {
        s->err_no = errno ? errno : EIO;
        return -1;
    }
    return 0;
}

static int64_t fs_seek(void *ctx, int64_t offset, int whence) {
    file_sink *s = ctx;
    if (s->err_no) return -1;
    errno = 0;
    if (fseeko(s->f, (off_t)offset, whence) != 0) {
        s->err_no = errno ? errno : EIO;
        return -1;
    }
    off_t pos = ftello(s->f);
    if (pos < 0) {
        s->err_no = errno ? errno : EIO;
        return -1;
    }
    return (int64_t)pos;
}

static const char *fs_why(void *ctx) {
    file_sink *s = ctx;
    return s->err_no ? strerror(s->err_no) : NULL;
}

static void fs_free(file_sink *s) {
    temp_unregister(s->slot);
    if (s->dirfd >= 0) close(s->dirfd);
    free(s->made);
    free(s->path);
    free(s->temp);
    free(s->target);
    free(s);
}

/* A device, FIFO or standard output: flush (and close what was opened). */
static int stream_finish(file_sink *s, int ok, amph_err *err) {
    int r = 0;
    int is_stdout = !s->own_f;
    if (ok && s->err_no) {
        r = is_stdout ? amph_errf(err, "cannot write standard output: %s", strerror(s->err_no))
                      : amph_errf(err, "writing '%s': %s", s->path, strerror(s->err_no));
        ok = 0;
    }
    if (fflush(s->f) != 0 && ok) {
        r = is_stdout ? amph_errf(err, "cannot write standard output: %s", strerror(errno))
                      : amph_errf(err, "writing '%s': %s", s->path, strerror(errno));
        ok = 0;
    }
    if (s->own_f && fclose(s->f) != 0 && ok) r = amph_errf(err, "closing '%s': %s", s->path, strerror(errno));
    fs_free(s);
    return r;
}

/* 0 when the existing file st (at path; target, its symlinks followed) may
   be replaced: its owner may write it (the mode's owner write bit: root may
   write a file of mode 0444, but a file so marked is not meant to change,
   so root does not replace it either) and so may we (access W_OK, for the
   effective user: a file of another user's that we may not write is not
   ours to replace, though its folder is ours to write). Else -1 with
   "cannot write 'PATH': ..., so it is not replaced". */
static int replaceable_at(int dirfd, const char *path, const char *target, const struct stat *st, amph_err *err) {
    if (!(st->st_mode & S_IWUSR))
        return amph_errf(err, "cannot write '%s': it is read-only (mode %04o), so it is not replaced", path,
                         (unsigned)(st->st_mode & 07777));
    if (faccessat(dirfd, target, W_OK, AT_EACCESS | (dirfd == AT_FDCWD ? 0 : AT_SYMLINK_NOFOLLOW)) != 0 &&
        errno != EROFS)
        return amph_errf(err, "cannot write '%s': %s (mode %04o, owner %ld), so it is not replaced", path,
                         strerror(errno), (unsigned)(st->st_mode & 07777), (long)st->st_uid);
    return 0;
}

static int replaceable(const char *path, const char *target, const struct stat *st, amph_err *err) {
    return replaceable_at(AT_FDCWD, path, target, st, err);
}

/* Gives the file open as fd the mode of the file old it replaces, and its
   owner and group where we may: root gives both, any user a group of their
   own; otherwise the new file is ours (only root gives a file away). The
   mode is given while the file is still empty, so that what is written to
   a private file is never readable by more than the file was. */
static int keep_mode(int fd, const struct stat *old) {
    struct stat mine;
    if (fstat(fd, &mine) == 0 && (mine.st_uid != old->st_uid || mine.st_gid != old->st_gid))
        if (fchown(fd, old->st_uid, old->st_gid) != 0 && mine.st_gid != old->st_gid)
            if (fchown(fd, (uid_t)-1, old->st_gid) != 0) { /* not one of our groups: the group stays ours */ }
    /* after the owner: a change of owner clears the set-user-ID bit */
    return fchmod(fd, old->st_mode & 07777);
}

/* Before the rename: the file it replaces, if one has appeared or changed
   since the sink opened, must still be replaceable, and the new file takes
   its mode and owner as they are now. */
static int recheck_target(file_sink *s, amph_err *err) {
    struct stat old;
    if (s->dirfd >= 0) {
        /* beneath a root: what is there now must still be a plain file, not a link */
        if (fstatat(s->dirfd, s->base, &old, AT_SYMLINK_NOFOLLOW) != 0) return 0;
        if (!S_ISREG(old.st_mode))
            return amph_errf(err, "cannot write '%s': it became a %s meanwhile, so it is not replaced", s->path,
                             S_ISLNK(old.st_mode) ? "symbolic link" : "folder or device");
        if (replaceable_at(s->dirfd, s->path, s->base, &old, err) != 0) return -1;
    } else {
        if (stat(s->target, &old) != 0 || !S_ISREG(old.st_mode)) return 0; /* gone, or never there */
        if (replaceable(s->path, s->target, &old, err) != 0) return -1;
    }
    if (keep_mode(fileno(s->f), &old) != 0)
        return amph_errf(err, "cannot write '%s': cannot give the new file mode %04o: %s", s->path,
                         (unsigned)(old.st_mode & 07777), strerror(errno));
    return 0;
}

static int fs_finish(void *ctx, int ok, amph_err *err) {
    file_sink *s = ctx;
    if (s->stream) return stream_finish(s, ok, err);
    int r = 0;
    if (ok && s->err_no) {
        r = amph_errf(err, "writing '%s': %s", s->path, strerror(s->err_no));
        ok = 0;
    }
    if (ok && (fflush(s->f) != 0 || fsync(fileno(s->f)) != 0)) {
        r = amph_errf(err, "writing '%s': %s", s->path, strerror(errno));
        ok = 0;
    }
    if (ok && recheck_target(s, err) != 0) {
        r = -1;
        ok = 0;
    }
    // fclose reports late write errors (a full disk on a network file system).
    if (fclose(s->f) != 0 && ok) {
        r = amph_errf(err, "closing '%s': %s", s->path, strerror(errno));
        ok = 0;
    }
    if (ok && (s->dirfd >= 0 ? renameat(s->dirfd, s->tbase, s->dirfd, s->base) : rename(s->temp, s->target)) != 0) {
        r = amph_errf(err, "cannot replace '%s': %s", s->path, strerror(errno));
        ok = 0;
    }
    if (!ok) {
        if (s->dirfd >= 0)
            unlinkat(s->dirfd, s->tbase, 0);
        else
            unlink(s->temp);
        if (s->made) rmdir(s->made); /* only if empty: nothing else was put there */
    }
    fs_free(s);
    return r;
}

/* 64-bit FNV-1a of a name, to shorten a temporary name that would be too long. */
static uint64_t fnv1a(const char *s) {
    uint64_t h = 0xcbf29ce484222325u;
    for (; *s; s++) h = (h ^ (unsigned char)*s) * 0x100000001b3u;
    return h;
}

/* The temporary beside target (dirlen bytes of folder, then base): ".BASE.tmp-PID-N",
   or, where that passes NAME_MAX, ".PREFIX~HASH.tmp-PID-N" with a hash of the whole base. */
static void temp_name(char *out, size_t cap, const char *target, size_t dirlen, const char *base) {
    char suffix[64];
    snprintf(suffix, sizeof suffix, ".tmp-%ld-%u", (long)getpid(), atomic_fetch_add(&g_counter, 1u));
    size_t blen = strlen(base), slen = strlen(suffix);
    if (1 + blen + slen <= NAME_MAX)
        snprintf(out, cap, "%.*s.%s%s", (int)dirlen, target, base, suffix);
    else
        snprintf(out, cap, "%.*s.%.*s~%016llx%s", (int)dirlen, target, (int)(NAME_MAX - 1 - 17 - slen), base,
                 (unsigned long long)fnv1a(base), suffix);
}

/* Follows the symlinks that path names to the file they lead to (which may not
   exist yet): a new string, or NULL with errno. *magic is set when a link lives
   in /proc (/dev/stdout, /dev/fd/N lead there): that is an open file to write
   in place, not a file to replace. */
static char *follow_links(const char *path, int *magic) {
    char *cur = strdup(path);
    for (int hops = 0; cur; hops++) {
        struct stat ls;
        if (lstat(cur, &ls) != 0 || !S_ISLNK(ls.st_mode)) return cur;
        if (hops == 40) {
            free(cur);
            errno = ELOOP;
            return NULL;
        }
        const char *slash = strrchr(cur, '/');
        size_t dl = slash ? (size_t)(slash - cur) + 1 : 0; // keeps the '/'
#ifdef __linux__
        char dir[PATH_MAX];
        snprintf(dir, sizeof dir, "%.*s", dl ? (int)dl : 1, dl ? cur : ".");
        struct statfs fs;
        if (statfs(dir, &fs) == 0 && fs.f_type == 0x9fa0 /* PROC_SUPER_MAGIC */) {
            *magic = 1;
            return cur;
        }
#endif
        char buf[PATH_MAX];
        ssize_t n = readlink(cur, buf, sizeof buf - 1);
        if (n < 0) {
            free(cur);
            return NULL;
        }
        buf[n] = '\0';
        char *next;
        if (buf[0] == '/') {
            next = strdup(buf);
        } else {
            size_t need = dl + (size_t)n + 1;
            next = malloc(need);
            if (next) snprintf(next, need, "%.*s%s", (int)dl, cur, buf);
        }
        free(cur);
        cur = next;
    }
    return NULL;
}

/* The callbacks of file sink s into *out (seekable or not); 0. */
static int sink_of(amph_sink *out, file_sink *s, int seekable) {
    out->write = fs_write;
    out->seek = seekable ? fs_seek : NULL;
    out->why = fs_why;
    out->finish = fs_finish;
    out->ctx = s;
    return 0;
}

/* A sink written in place: f is standard output (own = 0) or a device or FIFO
   opened here (own = 1). Seekable only where the file is (/dev/null is). */
static int open_stream(amph_sink *out, const char *path, FILE *f, int own, amph_err *err) {
    file_sink *s = calloc(1, sizeof *s);
    if (s) s->path = strdup(path);
    if (!s || !s->path) {
        free(s);
        if (own) fclose(f);
        return amph_errf(err, "out of memory opening '%s'", path);
    }
    s->f = f;
    s->slot = -1;
    s->dirfd = -1;
    s->stream = 1;
    s->own_f = own;
    return sink_of(out, s, own && lseek(fileno(f), 0, SEEK_CUR) >= 0);
}

/* The sink for path = ROOT/REL beneath t_root: every folder of REL opened
   from ROOT's descriptor without following a symbolic link (the last one
   made if missing), the file itself a plain file or new, the temporary made
   and renamed in that folder's descriptor: a link put anywhere, at any
   moment, cannot lead the bytes out of ROOT. */
static int open_beneath(amph_sink *out, const char *path, amph_err *err) {
    const size_t rl = strlen(t_root);
    if (strncmp(path, t_root, rl) != 0 || path[rl] != '/' || !path[rl + 1])
        return amph_errf(err, "cannot write '%s': files go under %s/ here", path, t_root);
    const char *rel = path + rl + 1;
    const size_t plen = strlen(path);
    if (path[plen - 1] == '/') return amph_errf(err, "'%s' names a folder, not a file", path);
    int dfd = open(t_root, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) return amph_errf(err, "cannot write '%s': cannot open the folder '%s': %s", path, t_root, strerror(errno));
    char *made = NULL;
    const char *q = rel;
    for (;;) {
        size_t n = strcspn(q, "/");
        if (!q[n]) break; /* q is the file's name */
        char comp[NAME_MAX + 1];
        if (n > NAME_MAX) {
            close(dfd);
            return amph_errf(err, "cannot write '%s': a part of the name is too long", path);
        }
        memcpy(comp, q, n);
        comp[n] = '\0';
        q += n;
        while (*q == '/') q++;
        if (n == 0 || !strcmp(comp, ".")) continue;
        if (!strcmp(comp, "..")) {
            close(dfd);
            return amph_errf(err, "cannot write '%s': '..' is not allowed under %s/", path, t_root);
        }
        int next = openat(dfd, comp, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (next < 0 && errno == ENOENT && !strchr(q, '/') && !made) {
            /* the last folder is missing: made, as without a root */
            if (mkdirat(dfd, comp, 0777) == 0) {
                made = malloc((size_t)(q - path) + 1);
                if (made) snprintf(made, (size_t)(q - path) + 1, "%.*s", (int)(q - path), path);
            }
            next = openat(dfd, comp, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        }
        if (next < 0) {
            const int e = errno;
            struct stat ls;
            const int link = fstatat(dfd, comp, &ls, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(ls.st_mode);
            close(dfd);
            if (made) rmdir(made);
            free(made);
            if (link)
                return amph_errf(err, "cannot write '%s': '%s' is a symbolic link: files go under %s/ here, and links "
                                      "are not followed",
                                 path, comp, t_root);
            if (e == ENOTDIR)
                return amph_errf(err, "cannot write '%s': '%s' is a file, not a folder", path, comp);
            if (e == ENOENT) return amph_errf(err, "cannot write '%s': folder '%s' does not exist", path, comp);
            return amph_errf(err, "cannot write '%s': %s", path, strerror(e));
        }
        close(dfd);
        dfd = next;
    }
    const char *base = q;
    struct stat st;
    const int exists = fstatat(dfd, base, &st, AT_SYMLINK_NOFOLLOW) == 0;
    const char *why = !exists                ? NULL
                      : S_ISLNK(st.st_mode) ? "is a symbolic link (links are not followed here)"
                      : S_ISDIR(st.st_mode) ? "is a folder, not a file"
                      : !S_ISREG(st.st_mode) ? "is not a plain file"
                                             : NULL;
    int rc = why ? amph_errf(err, "cannot write '%s': it %s", path, why) : 0;
    if (rc == 0 && exists) rc = replaceable_at(dfd, path, base, &st, err);
    file_sink *s = rc == 0 ? calloc(1, sizeof *s) : NULL;
    if (rc == 0 && s) {
        s->slot = -1;
        s->dirfd = dfd;
        s->made = made;
        s->path = strdup(path);
        s->target = strdup(path);
        s->temp = malloc(plen + 64);
    }
    if (rc == 0 && (!s || !s->path || !s->target || !s->temp)) rc = amph_errf(err, "out of memory opening '%s'", path);
    if (rc != 0) {
        if (s) fs_free(s); /* closes dfd */
        else {
            close(dfd);
            if (made) rmdir(made);
            free(made);
        }
        return -1;
    }
    const size_t dirlen = (size_t)(base - path);
    s->base = s->target + dirlen;
    int fd = -1;
    for (int tries = 0; tries < 100 && fd < 0; tries++) {
        temp_name(s->temp, plen + 64, path, dirlen, base);
        s->tbase = s->temp + dirlen;
        const int slot = temp_register(s->temp, s->made);
        fd = openat(dfd, s->tbase, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (fd < 0) temp_unregister(slot);
        else s->slot = slot;
        if (fd < 0 && errno != EEXIST) break;
    }
    if (fd < 0 || (exists && keep_mode(fd, &st) != 0) || !(s->f = fdopen(fd, "wb"))) {
        const int e = errno;
        if (fd >= 0) {
            close(fd);
            unlinkat(dfd, s->tbase, 0);
        }
        if (s->made) rmdir(s->made);
        fs_free(s);
        return amph_errf(err, "cannot write '%s': %s", path, strerror(e));
    }
    return sink_of(out, s, 1);
}

FILE *amph_file_open_read(const char *path, char *shown, size_t cap, amph_err *err) {
    if (!t_root[0]) {
        snprintf(shown, cap, "%s", path);
        FILE *f = fopen(path, "rb");
        const int e = errno;
        if (!f) amph_errf(err, "%s", strerror(e));
        errno = e;
        return f;
    }
    snprintf(shown, cap, "%s/%s", t_root, path);
    if (path[0] == '/' || !path[0]) {
        amph_errf(err, "files are read from under %s/ here: give a relative name", t_root);
        return NULL;
    }
    int dfd = open(t_root, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) {
        amph_errf(err, "cannot open the folder '%s': %s", t_root, strerror(errno));
        return NULL;
    }
    for (const char *q = path;;) {
        size_t n = strcspn(q, "/");
        char comp[NAME_MAX + 1];
        if (n > NAME_MAX) {
            close(dfd);
            amph_errf(err, "a part of the name is too long");
            return NULL;
        }
        memcpy(comp, q, n);
        comp[n] = '\0';
        q += n;
        while (*q == '/') q++;
        if (!strcmp(comp, "..")) {
            close(dfd);
            amph_errf(err, "files are read from under %s/ here: '..' is not allowed", t_root);
            return NULL;
        }
        if (n == 0 || !strcmp(comp, ".")) {
            if (*q) continue;
            close(dfd);
            amph_errf(err, "it names a folder, not a file");
            return NULL;
        }
        const int last = !*q;
        int next = openat(dfd, comp, O_RDONLY | O_NOFOLLOW | O_CLOEXEC | (last ? O_NOCTTY | O_NONBLOCK : O_DIRECTORY));
        if (next < 0) {
            const int e = errno;
            struct stat ls;
            const int link = fstatat(dfd, comp, &ls, AT_SYMLINK_NOFOLLOW) == 0 && S_ISLNK(ls.st_mode);
            close(dfd);
            if (link)
                amph_errf(err, "'%s' is a symbolic link: files are read from under %s/ here, and links are not followed",
                          comp, t_root);
            else
                amph_errf(err, "%s", strerror(e));
            errno = link ? ELOOP : e; /* ENOENT: missing, as fopen would say */
            return NULL;
        }
        close(dfd);
        dfd = next;
        if (last) break;
    }
    struct stat st;
    if (fstat(dfd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(dfd);
        amph_errf(err, "not a plain file");
        return NULL;
    }
    (void)fcntl(dfd, F_SETFL, fcntl(dfd, F_GETFL) & ~O_NONBLOCK);
    FILE *f = fdopen(dfd, "rb");
    if (!f) {
        close(dfd);
        amph_errf(err, "%s", strerror(errno));
    }
    return f;
}

int amph_file_sink_open(amph_sink *out, const char *path, amph_err *err) {
    memset(out, 0, sizeof *out);
    if (!path || !path[0]) return amph_errf(err, "no output file name given");
    if (!strcmp(path, "-")) return open_stream(out, path, stdout, 0, err);
    if (t_root[0]) return open_beneath(out, path, err);
    size_t plen = strlen(path);
    if (path[plen - 1] == '/') return amph_errf(err, "'%s' names a folder, not a file", path);
    struct stat st;
    int exists = stat(path, &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) return amph_errf(err, "'%s' is a folder, not a file", path);
    int magic = 0;
    char *target = follow_links(path, &magic);
    if (!target) return amph_errf(err, "cannot write '%s': %s", path, strerror(errno));
    if (exists && (!S_ISREG(st.st_mode) || magic)) {
        /* a device node, a FIFO, or an open file by its /proc name: in place */
        free(target);
        int fd = open(path, O_WRONLY | O_CLOEXEC | O_NOCTTY | (S_ISREG(st.st_mode) ? O_APPEND : 0));
        if (fd < 0) return amph_errf(err, "cannot write '%s': %s", path, strerror(errno));
        FILE *f = fdopen(fd, "wb");
        if (!f) {
            int e = errno;
            close(fd);
            return amph_errf(err, "cannot write '%s': %s", path, strerror(e));
        }
        return open_stream(out, path, f, 1, err);
    }
    /* a regular file or a new one, through its symlinks: replaced atomically,
       unless it is one that is not to be replaced */
    if (exists && replaceable(path, target, &st, err) != 0) {
        free(target);
        return -1;
    }
    size_t len = strlen(target);
    const char *slash = strrchr(target, '/');
    size_t dirlen = slash ? (size_t)(slash - target) + 1 : 0; // keeps the '/'
    const char *base = slash ? slash + 1 : target;
    file_sink *s = calloc(1, sizeof *s);
    if (s) s->slot = -1, s->dirfd = -1;
    if (s) s->target = target;
    else free(target);
    if (s) s->path = strdup(path);
    if (s) s->temp = malloc(len + 64);
    if (!s || !s->path || !s->temp) {
        if (s) fs_free(s);
        return amph_errf(err, "out of memory opening '%s'", path);
    }
    int fd = -1, made_folder = 0, mkdir_errno = 0;
    for (int tries = 0; tries < 100 && fd < 0; tries++) {
        temp_name(s->temp, len + 64, target, dirlen, base);
        /* known to the signal handler before it exists: a signal from the
           moment it appears removes it (and a folder made for it) */
        const int slot = temp_register(s->temp, s->made);
        fd = open(s->temp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0) temp_unregister(slot);
        else s->slot = slot;
        if (fd < 0 && errno == ENOENT && !made_folder && dirlen > 1 && dirlen <= 4096) {
            /* the last folder is missing: make it (its parent must exist) */
            char dir[4096];
            snprintf(dir, sizeof dir, "%.*s", (int)dirlen - 1, target);
            made_folder = 1;
            if (mkdir(dir, 0777) == 0) {
                s->made = strdup(dir);
                continue;
            }
            if (errno == EEXIST) continue;
            mkdir_errno = errno; /* ENOENT: a folder further up is missing */
            errno = ENOENT;
        }
        if (fd < 0 && errno != EEXIST) break;
    }
    if (fd < 0) {
        int e = errno;
        if (s->made) rmdir(s->made);
        char dir[512];
        snprintf(dir, sizeof dir, "%.*s", dirlen > 1 ? (int)dirlen - 1 : 1, dirlen ? s->target : ".");
        fs_free(s);
        if (e == ENOENT && mkdir_errno && mkdir_errno != ENOENT)
            return amph_errf(err, "cannot write '%s': cannot make folder '%s': %s", path, dir, strerror(mkdir_errno));
        if (e == ENOENT) return amph_errf(err, "cannot write '%s': folder '%s' does not exist", path, dir);
        if (e == ENOTDIR) return amph_errf(err, "cannot write '%s': a part of '%s' is a file, not a folder", path, dir);
        return amph_errf(err, "cannot write '%s': %s", path, strerror(e));
    }
    if (exists && keep_mode(fd, &st) != 0) {
        int e = errno;
        close(fd);
        unlink(s->temp);
        fs_free(s);
        return amph_errf(err, "cannot write '%s': cannot give the new file mode %04o: %s", path,
                         (unsigned)(st.st_mode & 07777), strerror(e));
    }
    s->f = fdopen(fd, "wb");
    if (!s->f) {
        int e = errno;
        close(fd);
        unlink(s->temp);
        fs_free(s);
        return amph_errf(err, "cannot write '%s': %s", path, strerror(e));
    }
    return sink_of(out, s, 1);
}

/* ---------------------------------------------------------------- stdio */

static int stdio_write(void *ctx, const void *data, size_t n) {
    return fwrite(data, 1, n, (FILE *)ctx) == n ? 0 : -1;
}

static int stdio_finish(void *ctx, int ok, amph_err *err) {
    FILE *f = ctx;
    /* a write that failed earlier leaves the error flag (its bytes are gone) */
    if ((fflush(f) != 0 || ferror(f)) && ok)
        return amph_errf(err, "cannot write standard output: %s", strerror(errno ? errno : EIO));
    return 0;
}

amph_sink amph_stdio_sink(FILE *f) { return (amph_sink){stdio_write, NULL, NULL, stdio_finish, f}; }

int amph_output_check_extension(const char *path, const char *ext, const char *what, amph_err *err) {
    struct stat st;
    if (!strcmp(path, "-") || (stat(path, &st) == 0 && !S_ISREG(st.st_mode))) return 0;
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    size_t n = strlen(base), e = strlen(ext);
    if (n > e && !strcasecmp(base + n - e, ext)) return 0;
    const char *dot = strrchr(base, '.');
    if (dot && dot != base && dot[1])
        return amph_errf(err, "'%s': %s, so its name must end in %s, not %s", path, what, ext, dot);
    return amph_errf(err, "'%s': %s, so its name must end in %s", path, what, ext);
}
