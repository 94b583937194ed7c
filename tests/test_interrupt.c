// SPDX-License-Identifier: MIT
// Ctrl-C in the interactive console (amphibox -i, through the real program):
// a run stops at a step and the session goes on with its world and
// settings; a sweep stops and writes nothing; at the prompt the line is
// dropped and the session goes on.
#include <dirent.h>
#include <stdint.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ensure.h"

#ifndef AMPH_BINARY
#error "AMPH_BINARY must name the amphibox program"
#endif

typedef struct session {
    pid_t pid;
    int in;            /* write end of the program's standard input */
    FILE *out, *err;   /* its standard output and error, read at the end */
} session;

static int start(session *s, const char *cwd) {
    signal(SIGPIPE, SIG_IGN);
    int p[2];
    if (pipe(p) != 0) return -1;
    s->out = tmpfile();
    s->err = tmpfile();
    if (!s->out || !s->err) return -1;
    s->pid = fork();
    if (s->pid < 0) return -1;
    if (s->pid == 0) {
        dup2(p[0], 0);
        dup2(fileno(s->out), 1);
        dup2(fileno(s->err), 2);
        close(p[0]);
        close(p[1]);
        if (cwd && chdir(cwd) != 0) _exit(126);
        setenv("HOME", cwd ? cwd : "/tmp", 1); /* its history file */
        execl(AMPH_BINARY, "amphibox", "-i", (char *)NULL);
        _exit(127);
    }
    close(p[0]);
    s->in = p[1];
    return 0;
}

static void say(session *s, const char *text) {
    if (write(s->in, text, strlen(text)) < 0) perror("write"); /* EPIPE: it ended early (SIGPIPE ignored) */
}

/* Waits (up to 20 s: sanitizer builds start slowly) until the program's
   standard output holds text, so that a signal reaches the console itself
   and not a program still starting. 1 when it does. */
static int wait_for(session *s, const char *text) {
    static char buf[65536];
    for (int i = 0; i < 1000; i++) {
        ssize_t n = pread(fileno(s->out), buf, sizeof buf - 1, 0);
        if (n > 0) {
            buf[n] = '\0';
            if (strstr(buf, text)) return 1;
        }
        struct timespec t = {0, 20000000};
        nanosleep(&t, NULL);
    }
    return 0;
}

static void nap(double seconds) {
    struct timespec t = {(time_t)seconds, (long)((seconds - (double)(time_t)seconds) * 1e9)};
    nanosleep(&t, NULL);
}

/* Ends the session (closes its input), returns its exit status; *out and
   *err get what it printed (static buffers). */
static int finish(session *s, char **out, char **err) {
    static char ob[65536], eb[8192];
    close(s->in);
    int st;
    waitpid(s->pid, &st, 0);
    rewind(s->out);
    size_t n = fread(ob, 1, sizeof ob - 1, s->out);
    ob[n] = '\0';
    rewind(s->err);
    n = fread(eb, 1, sizeof eb - 1, s->err);
    eb[n] = '\0';
    fclose(s->out);
    fclose(s->err);
    *out = ob;
    *err = eb;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

AMPH_TEST(interrupt, run_stops_and_the_session_goes_on) {
    session s;
    ENSURE(start(&s, "/tmp") == 0);
    say(&s, "set world.pool_length 100; set motor.omega 34\nrun 2500\n"); /* several s of wall time */
    ENSURE(wait_for(&s, "amphibox> run 2500")); /* the run has started */
    nap(0.5);
    ENSURE(kill(s.pid, SIGINT) == 0);
    nap(0.3);
    say(&s, "get motor.omega\nmetrics\nquit\n");
    char *out, *err;
    int rc = finish(&s, &out, &err);
    if (rc != 0 || !strstr(err, "repl: run: interrupted at t = ")) fprintf(stderr, "  out: %s\n  err: %s\n", out, err);
    ENSURE(rc == 0);
    ENSURE(strstr(err, "repl: run: interrupted at t = ") && strstr(err, "(the world and every setting are kept)"));
    ENSURE(strstr(out, "motor.omega 34 rad/s"));      /* the settings kept */
    ENSURE(strstr(out, "speed 0.042") != NULL);       /* the run so far measured: 34 rad/s swims at 0.0423 m/s */
}

AMPH_TEST(interrupt, at_the_prompt_the_line_is_dropped) {
    session s;
    ENSURE(start(&s, "/tmp") == 0);
    ENSURE(wait_for(&s, "amphibox> ")); /* at the prompt */
    nap(0.2);
    ENSURE(kill(s.pid, SIGINT) == 0);
    nap(0.2);
    say(&s, "echo still here\nquit\n");
    char *out, *err;
    int rc = finish(&s, &out, &err);
    ENSURE(rc == 0 && strstr(out, "still here"));
}

AMPH_TEST(interrupt, sweep_stops_and_writes_nothing) {
    char dir[] = "/tmp/amph_int_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    session s;
    ENSURE(start(&s, dir) == 0);
    say(&s, "sweep motor.omega 10 50 0.05 out x.csv\n"); /* 801 points: about 15 s */
    ENSURE(wait_for(&s, "amphibox> sweep"));
    nap(0.5);
    ENSURE(kill(s.pid, SIGINT) == 0);
    nap(0.5);
    say(&s, "echo after\nquit\n");
    char *out, *err;
    int rc = finish(&s, &out, &err);
    if (!strstr(err, "interrupted after")) fprintf(stderr, "  err: %s\n", err);
    ENSURE(rc == 0 && strstr(out, "after"));
    ENSURE(strstr(err, "repl: sweep: interrupted after ") && strstr(err, "of 801 points (nothing written)"));
    /* nothing left behind but the history file */
    DIR *d = opendir(dir);
    ENSURE(d != NULL);
    struct dirent *e;
    int others = 0;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && strcmp(e->d_name, ".amphibox_history")) others++;
    closedir(d);
    ENSURE(others == 0);
    char path[64];
    snprintf(path, sizeof path, "%s/.amphibox_history", dir);
    remove(path);
    rmdir(dir);
}

#if AMPH_HAS_RENDER
/* The clip of a session ended by sig while it is open: the program must
   exit 0 and leave clip.mp4 whole (an MP4's "ftyp" box first, more than a
   few frames' bytes) and no temporary. */
static void clip_survives(int *amph_failed_, int sig) {
    char dir[] = "/tmp/amph_int_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    session s;
    ENSURE(start(&s, dir) == 0);
    say(&s, "record start clip.mp4\nrun 1\necho filmed\n");
    ENSURE(wait_for(&s, "filmed\n")); /* the run is filmed; the clip is still open */
    nap(0.2);
    ENSURE(kill(s.pid, sig) == 0);
    char *out, *err;
    int rc = finish(&s, &out, &err);
    char path[96];
    snprintf(path, sizeof path, "%s/clip.mp4", dir);
    FILE *f = fopen(path, "rb");
    unsigned char head[12] = {0};
    long size = 0;
    if (f) {
        size_t got = fread(head, 1, sizeof head, f);
        (void)got;
        fseek(f, 0, SEEK_END);
        size = ftell(f);
        fclose(f);
    }
    int temps = 0;
    DIR *d = opendir(dir);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        if (strstr(e->d_name, ".tmp")) temps++;
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            char p[300];
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            remove(p);
        }
    }
    if (d) closedir(d);
    rmdir(dir);
    const int ok = rc == 0 && size > 2000 && !memcmp(head + 4, "ftyp", 4) && temps == 0;
    if (!ok) fprintf(stderr, "  signal %d: exit %d, clip %ld bytes, %d temporaries; err: %s\n", sig, rc, size, temps, err);
    ENSURE(ok);
}
#endif

AMPH_TEST(interrupt, hangup_and_term_finish_an_open_clip_as_quit_does) {
    /* closing the terminal (SIGHUP) or a SIGTERM ends the session as quit
       does: the clip opened with `record start` is finished, not deleted */
#if AMPH_HAS_RENDER
    clip_survives(amph_failed_, SIGHUP);
    if (*amph_failed_) return;
    clip_survives(amph_failed_, SIGTERM);
#endif
}

AMPH_TEST(progress, lines_on_request) {
    /* `--progress=0.2` on a log (not a terminal): a line every 0.2 s of wall
       time with the simulated time, the rate and the time left, for a run
       and for a sweep; nothing on standard output changes. */
    char out[8192], err[16384];
    FILE *fo = tmpfile(), *fe = tmpfile();
    ENSURE(fo && fe);
    pid_t pid = fork();
    ENSURE(pid >= 0);
    if (pid == 0) {
        dup2(fileno(fo), 1);
        dup2(fileno(fe), 2);
        execl(AMPH_BINARY, "amphibox", "--progress=0.2", "-c",
              "set world.pool_length 100; set sim.dt 0.25ms; run 200; "
              "sweep motor.omega 20 40 0.5 settle 4 measure 4 threads 1",
              (char *)NULL);
        _exit(127);
    }
    int st;
    waitpid(pid, &st, 0);
    rewind(fo);
    out[fread(out, 1, sizeof out - 1, fo)] = '\0';
    rewind(fe);
    err[fread(err, 1, sizeof err - 1, fe)] = '\0';
    fclose(fo);
    fclose(fe);
    ENSURE(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    ENSURE(strstr(err, "run: t = ") && strstr(err, "of 200 s (") && strstr(err, "x real time, ") &&
           strstr(err, " left\n"));
    ENSURE(strstr(err, "sweep: ") && strstr(err, "/41 points, ") && strstr(err, "41/41 points") &&
           strstr(err, "done\n"));
    ENSURE(!strstr(out, "run: t =") && strstr(out, "motor.omega[rad/s],speed[m/s]")); /* the CSV on stdout */
}
