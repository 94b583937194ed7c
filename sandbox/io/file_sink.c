// SPDX-License-Identifier: MIT
// amphibox — atomic file output: temp file in the same folder, rename() on success.
#include "file_sink.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct file_sink {
    FILE *f;
    char *path, *temp;
    int err_no; ///< errno of the first failure, 0 if none
    int slot;   ///< its entry in g_temps, or -1
    char *made; ///< the folder it created, removed again on failure (or NULL)
} file_sink;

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
    const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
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
    free(s->made);
    free(s->path);
    free(s->temp);
    free(s);
}

static int fs_finish(void *ctx, int ok, amph_err *err) {
    file_sink *s = ctx;
    int r = 0;
    if (ok && s->err_no) {
        r = amph_errf(err, "writing '%s': %s", s->path, strerror(s->err_no));
        ok = 0;
    }
    if (ok && (fflush(s->f) != 0 || fsync(fileno(s->f)) != 0)) {
        r = amph_errf(err, "writing '%s': %s", s->path, strerror(errno));
        ok = 0;
    }
    // fclose reports late write errors (a full disk on a network file system).
    if (fclose(s->f) != 0 && ok) {
        r = amph_errf(err, "closing '%s': %s", s->path, strerror(errno));
        ok = 0;
    }
    if (ok && rename(s->temp, s->path) != 0) {
        r = amph_errf(err, "cannot replace '%s': %s", s->path, strerror(errno));
        ok = 0;
    }
    if (!ok) {
        unlink(s->temp);
        if (s->made) rmdir(s->made); /* only if empty: nothing else was put there */
    }
    fs_free(s);
    return r;
}

int amph_file_sink_open(amph_sink *out, const char *path, amph_err *err) {
    memset(out, 0, sizeof *out);
    if (!path || !path[0]) return amph_errf(err, "no output file name given");
    size_t len = strlen(path);
    if (path[len - 1] == '/') return amph_errf(err, "'%s' names a folder, not a file", path);
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) return amph_errf(err, "'%s' is a folder, not a file", path);
    const char *slash = strrchr(path, '/');
    size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0; // keeps the '/'
    const char *base = slash ? slash + 1 : path;
    file_sink *s = calloc(1, sizeof *s);
    if (s) s->slot = -1;
    if (s) s->path = strdup(path);
    if (s) s->temp = malloc(len + 64);
    if (!s || !s->path || !s->temp) {
        if (s) fs_free(s);
        return amph_errf(err, "out of memory opening '%s'", path);
    }
    int fd = -1, made_folder = 0;
    for (int tries = 0; tries < 100 && fd < 0; tries++) {
        snprintf(s->temp, len + 64, "%.*s.%s.tmp-%ld-%u", (int)dirlen, path, base, (long)getpid(),
                 atomic_fetch_add(&g_counter, 1u));
        fd = open(s->temp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno == ENOENT && !made_folder && dirlen > 1) {
            /* the last folder is missing: make it (its parent must exist) */
            char dir[4096];
            snprintf(dir, sizeof dir, "%.*s", (int)dirlen - 1, path);
            made_folder = 1;
            if (mkdir(dir, 0777) == 0) {
                s->made = strdup(dir);
                continue;
            }
            if (errno == EEXIST) continue;
            errno = ENOENT;
        }
        if (fd < 0 && errno != EEXIST) break;
    }
    if (fd < 0) {
        int e = errno;
        if (s->made) rmdir(s->made);
        char dir[512];
        snprintf(dir, sizeof dir, "%.*s", dirlen > 1 ? (int)dirlen - 1 : 1, dirlen ? path : ".");
        fs_free(s);
        if (e == ENOENT) return amph_errf(err, "cannot write '%s': folder '%s' does not exist", path, dir);
        if (e == ENOTDIR) return amph_errf(err, "cannot write '%s': a part of '%s' is a file, not a folder", path, dir);
        return amph_errf(err, "cannot write '%s': %s", path, strerror(e));
    }
    s->slot = temp_register(s->temp, s->made);
    s->f = fdopen(fd, "wb");
    if (!s->f) {
        int e = errno;
        close(fd);
        unlink(s->temp);
        fs_free(s);
        return amph_errf(err, "cannot write '%s': %s", path, strerror(e));
    }
    out->write = fs_write;
    out->seek = fs_seek;
    out->why = fs_why;
    out->finish = fs_finish;
    out->ctx = s;
    return 0;
}

/* ---------------------------------------------------------------- stdio */

static int stdio_write(void *ctx, const void *data, size_t n) {
    return fwrite(data, 1, n, (FILE *)ctx) == n ? 0 : -1;
}

static int stdio_finish(void *ctx, int ok, amph_err *err) {
    if (fflush((FILE *)ctx) != 0 && ok) return amph_errf(err, "cannot write standard output: %s", strerror(errno));
    return 0;
}

amph_sink amph_stdio_sink(FILE *f) { return (amph_sink){stdio_write, NULL, NULL, stdio_finish, f}; }
