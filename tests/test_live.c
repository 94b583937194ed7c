// SPDX-License-Identifier: MIT
// Live mode, in process: a console with the film and live mode serves on a
// free loopback port; a plain-socket HTTP client checks the token, Host and
// Origin rules, bad requests and a client that leaves mid-frame (the world
// goes on stepping and the console goes on answering), and that the log of
// a session, replayed as a script in a fresh console, writes the same trace
// byte for byte.
#include <arpa/inet.h>
#include <dirent.h>
#include <errno.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "amph_clock.h"
#include "app.h"
#include "console.h"
#include "ensure.h"
#include "http_test.h"

typedef struct server {
    amph_console *c;
    FILE *out;
    char *outbuf;
    size_t outn;
    int port;
    char token[64];
} server;

static void nap(double s) {
    struct timespec ts = {(time_t)s, (long)((s - (double)(time_t)s) * 1e9)};
    nanosleep(&ts, NULL);
}

static int start_with(server *sv, const char *cmd) {
    memset(sv, 0, sizeof *sv);
    sv->out = open_memstream(&sv->outbuf, &sv->outn);
    amph_err err = {{0}};
    sv->c = amph_app_console_create(sv->out, stderr, &err);
    if (!sv->c) return -1;
    if (amph_console_exec(sv->c, cmd, "-c") != 0) return -1;
    fflush(sv->out);
    const char *u = strstr(sv->outbuf, "http://127.0.0.1:");
    if (!u || sscanf(u, "http://127.0.0.1:%d/?token=%63s", &sv->port, sv->token) != 2) return -1;
    return 0;
}

static int start(server *sv) { return start_with(sv, "live start 0"); }

static void stop(server *sv) {
    if (sv->c) {
        amph_err e;
        (void)amph_console_finish(sv->c, &e);
        amph_console_destroy(sv->c);
    }
    if (sv->out) fclose(sv->out);
    free(sv->outbuf);
}

/* One request; the status, and the body into *body (malloc'd, may be NULL). */
static int request(const server *sv, const char *method, const char *path, const char *host, const char *origin,
                   int with_token, const char *body, char **answer) {
    return http_request(sv->port, with_token ? sv->token : NULL, method, path, host, origin, body, answer);
}

static double sim_time(const server *sv) {
    char *b = NULL;
    double t = -1.0;
    if (request(sv, "GET", "/api/state", NULL, NULL, 1, NULL, &b) == 200 && b) sscanf(b, "{\"t\":%lf", &t);
    free(b);
    return t;
}

AMPH_TEST(live, refuses_what_it_must_and_keeps_running) {
    server sv;
    ENSURE(start(&sv) == 0);
    char *b = NULL;
    char origin[64];
    snprintf(origin, sizeof origin, "http://127.0.0.1:%d", sv.port);
    /* the page with the token; refused without it, with a wrong one, from another host or origin */
    ENSURE(request(&sv, "GET", "/", NULL, NULL, 1, NULL, &b) == 200);
    ENSURE(b && strstr(b, "<html") != NULL);
    free(b);
    ENSURE(request(&sv, "GET", "/", NULL, NULL, 0, NULL, NULL) == 403);
    ENSURE(request(&sv, "GET", "/api/state?token=0123456789abcdef0123456789abcdef", NULL, NULL, 0, NULL, NULL) == 403);
    {
        /* near misses of the real token: empty, half of it, one character
           less, one more, and its last character changed */
        const size_t n = strlen(sv.token);
        ENSURE(n >= 16);
        char near[5][80];
        snprintf(near[0], sizeof near[0], "%s", "");
        snprintf(near[1], sizeof near[1], "%.*s", (int)(n / 2), sv.token);
        snprintf(near[2], sizeof near[2], "%.*s", (int)(n - 1), sv.token);
        snprintf(near[3], sizeof near[3], "%s0", sv.token);
        snprintf(near[4], sizeof near[4], "%s", sv.token);
        near[4][n - 1] = near[4][n - 1] == 'a' ? 'b' : 'a';
        for (int k = 0; k < 5; k++) {
            char path[512];
            snprintf(path, sizeof path, "/api/state?token=%s", near[k]);
            const int code = request(&sv, "GET", path, NULL, NULL, 0, NULL, NULL);
            if (code != 403) fprintf(stderr, "  token '%s' got %d\n", near[k], code);
            ENSURE(code == 403);
        }
    }
    ENSURE(request(&sv, "GET", "/api/state", "evil.example:80", NULL, 1, NULL, NULL) == 421);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, "http://evil.example", 1, "set motor.omega 5", NULL) == 403);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, origin, 1, "set motor.omega 20", &b) == 200);
    ENSURE(b && strstr(b, "\"ok\":true"));
    free(b);
    /* the page may not quit, change live.* or read files */
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "quit", &b) == 200);
    ENSURE(b && strstr(b, "\"ok\":false") && strstr(b, "not from the page"));
    free(b);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "set live.allow_files 1", &b) == 200);
    ENSURE(b && strstr(b, "\"ok\":false") && strstr(b, "at the console"));
    free(b);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "snapshot x.png", &b) == 200);
    ENSURE(b && strstr(b, "\"ok\":false") && strstr(b, "live.allow_files"));
    free(b);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "source /etc/passwd", &b) == 200);
    ENSURE(b && strstr(b, "\"ok\":false") && !strstr(b, "root:"));
    free(b);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "sweep foot.shape d,/etc/passwd settle 0.1 measure 0.2",
                   &b) == 200);
    ENSURE(b && strstr(b, "\"ok\":false") && strstr(b, "live.allow_files") && !strstr(b, "root:"));
    free(b);
    /* bad requests: unknown path, wrong method, a body over 64 KiB, bytes that are not HTTP */
    ENSURE(request(&sv, "GET", "/nothing", NULL, NULL, 1, NULL, NULL) == 404);
    ENSURE(request(&sv, "GET", "/api/cmd", NULL, NULL, 1, NULL, NULL) == 405);
    char *big = malloc(70000);
    memset(big, 'x', 69999);
    big[69999] = '\0';
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, big, NULL) == 413);
    free(big);
    size_t n;
    char *junk = http_raw(sv.port, "\x01\x02 garbage\r\n\r\n", 14, &n);
    ENSURE(junk == NULL || strncmp(junk, "HTTP/1.1 200", 12) != 0);
    free(junk);
    /* a client that reads half a frame and leaves */
    {
        char req[256];
        int w = snprintf(req, sizeof req, "GET /stream.mjpg?token=%s HTTP/1.1\r\nHost: 127.0.0.1:%d\r\n\r\n", sv.token,
                         sv.port);
        int fd = socket(AF_INET, SOCK_STREAM, 0);
        struct sockaddr_in sa = {0};
        sa.sin_family = AF_INET;
        sa.sin_port = htons((uint16_t)sv.port);
        sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        ENSURE(connect(fd, (struct sockaddr *)&sa, sizeof sa) == 0);
        ENSURE(send(fd, req, (size_t)w, MSG_NOSIGNAL) == w);
        char part[2000];
        ssize_t k = recv(fd, part, sizeof part - 1, MSG_WAITALL);
        ENSURE(k > 200);
        part[k] = '\0';
        ENSURE(strstr(part, "multipart/x-mixed-replace") && strstr(part, "--amphframe"));
        close(fd);
    }
    /* the world still steps in about real time, and the console still answers */
    double t0 = sim_time(&sv);
    nap(0.6);
    double t1 = sim_time(&sv);
    ENSURE(t0 >= 0.0 && t1 - t0 > 0.3 && t1 - t0 < 1.5);
    fflush(sv.out);
    size_t before = sv.outn;
    ENSURE(amph_console_exec(sv.c, "get motor.omega", "repl") == 0);
    fflush(sv.out);
    ENSURE(strstr(sv.outbuf + before, "motor.omega 20 rad/s") != NULL);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}

/* One page command sent on a thread of its own, with its answer and when
   it came; its HTTP status is stored atomically, so that the test's thread
   may look at it before the join. */
typedef struct page_job {
    int port;
    const char *token, *cmd;
    int status;
    char *body;
    double done_at;
} page_job;

static void *page_job_main(void *p) {
    page_job *a = p;
    char *body = NULL;
    const int st = http_request(a->port, a->token, "POST", "/api/cmd", NULL, NULL, a->cmd, &body);
    a->body = body;
    a->done_at = amph_clock_seconds();
    __atomic_store_n(&a->status, st, __ATOMIC_SEQ_CST);
    return NULL;
}

/* Starts n threads, each sending cmd (the first: first, when not NULL). */
static int page_cmds_start(const server *sv, pthread_t *th, page_job *args, int n, const char *first,
                           const char *cmd) {
    for (int i = 0; i < n; i++) {
        args[i] = (page_job){sv->port, sv->token, i == 0 && first ? first : cmd, 0, NULL, 0.0};
        if (pthread_create(&th[i], NULL, page_job_main, &args[i]) != 0) return -1;
        if (i == 0 && first) nap(0.1); /* it runs first */
    }
    return 0;
}

AMPH_TEST(live, a_flood_of_commands_is_refused_in_part) {
    /* 38 commands at once (fewer than the 64 connections the server
       holds): a long one first, which holds the world while the others
       come (1000 s of a still robot: most of a second or more, however loaded the
       machine; short ones alone were sometimes all answered before the
       queue filled), then 37 of 30 s each: 32 wait, the rest get 429, and
       the world and the console come through */
    server sv;
    ENSURE(start(&sv) == 0);
    ENSURE(amph_console_exec(sv.c, "set live.max_run 1e6; set motor.omega 0", "repl") == 0);
    enum { N = 38 };
    pthread_t th[N];
    page_job args[N];
    ENSURE(page_cmds_start(&sv, th, args, N, "step 1000000", "step 30000") == 0);
    int ok = 0, refused = 0, late = 0;
    for (int i = 0; i < N; i++) {
        pthread_join(th[i], NULL);
        free(args[i].body);
        ok += args[i].status == 200;
        refused += args[i].status == 429;
        late += args[i].status == 504; /* still running after 30 s (a slow sanitizer build) */
    }
    fprintf(stderr, "  flood: %d answered, %d refused (429), %d late (504)\n", ok, refused, late);
    ENSURE(ok + refused + late == N);
    ENSURE(refused >= 1 && ok + late >= 32);
    const double t0 = sim_time(&sv);
    nap(0.3);
    ENSURE(sim_time(&sv) > t0);
    ENSURE(amph_console_exec(sv.c, "get motor.omega", "repl") == 0);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}

AMPH_TEST(live, a_world_that_cannot_be_built_pauses_and_says_why) {
    /* A change from the page that leaves no robot that floats: the answer
       fails and names the reason, the world pauses, /api/state carries the
       reason, frames go on (the last picture); undone and resumed, it runs. */
    server sv;
    ENSURE(start(&sv) == 0);
    char *b = NULL;
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "set foot.m 50g", &b) == 200);
    ENSURE(b && strstr(b, "\"ok\":false") && strstr(b, "the robot sinks"));
    free(b);
    nap(0.2);
    ENSURE(request(&sv, "GET", "/api/state", NULL, NULL, 1, NULL, &b) == 200);
    ENSURE(b && strstr(b, "\"paused\":true") && strstr(b, "the robot sinks"));
    free(b);
    ENSURE(request(&sv, "GET", "/frame.jpg", NULL, NULL, 1, NULL, NULL) == 200);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "set foot.m 0.4g; resume", &b) == 200);
    ENSURE(b && strstr(b, "\"ok\":true"));
    free(b);
    const double t0 = sim_time(&sv);
    nap(0.4);
    ENSURE(sim_time(&sv) > t0 + 0.1);
    ENSURE(request(&sv, "GET", "/api/state", NULL, NULL, 1, NULL, &b) == 200);
    ENSURE(b && strstr(b, "\"error\":\"\""));
    free(b);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}

static char *slurp(const char *path, size_t *n) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)len + 1);
    *n = fread(s, 1, (size_t)len, f);
    s[*n] = '\0';
    fclose(f);
    return s;
}

AMPH_TEST(live, log_replayed_makes_the_same_trace) {
    char dir[] = "/tmp/amph-live-XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char cwd[4096];
    ENSURE(getcwd(cwd, sizeof cwd) != NULL);
    ENSURE(chdir(dir) == 0);
    server sv;
    ENSURE(start(&sv) == 0);
    char *b = NULL;
    /* files from the page only once the console allows them, under live-out/ */
    ENSURE(amph_console_exec(sv.c, "set live.allow_files 1", "repl") == 0);
    /* a foot drawn on the page rebuilds the world (t = 0 again) */
    ENSURE(request(&sv, "POST", "/api/foot?foot=hind", NULL, NULL, 1, "0 -10\n6 -10\n6 10\n0 10\n0 -10\n", &b) == 200);
    ENSURE(b && strstr(b, "\"ok\":true") && strstr(b, "world rebuilt"));
    free(b);
    nap(0.2);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "trace start t.csv", &b) == 200);
    ENSURE(b && strstr(b, "\"ok\":true"));
    free(b);
    nap(0.4);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "set motor.omega 20", NULL) == 200);
    nap(0.4);
    ENSURE(amph_console_exec(sv.c, "set motor.omega 30", "repl") == 0);
    nap(0.3);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "trace stop", NULL) == 200);
    char *script = NULL;
    ENSURE(request(&sv, "GET", "/api/script", NULL, NULL, 1, NULL, &script) == 200);
    ENSURE(script && strstr(script, "trace start t.csv") && strstr(script, "foot.hind.shape"));
    ENSURE(amph_console_exec(sv.c, "get foot.hind.shape", "repl") == 0);
    fflush(sv.out);
    ENSURE(strstr(sv.outbuf, "0 -10, 6 -10, 6 10, 0 10") != NULL);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
    /* the same commands at the same steps, as a script in a fresh console */
    amph_err err = {{0}};
    amph_console *c = amph_app_console_create(NULL, NULL, &err);
    ENSURE(c != NULL);
    ENSURE(amph_console_exec(c, script, "live.amph") == 0);
    amph_console_destroy(c);
    size_t na = 0, nb = 0;
    char *a = slurp("live-out/t.csv", &na), *r = slurp("t.csv", &nb);
    ENSURE(a && r && na > 1000);
    ENSURE(na == nb && memcmp(a, r, na) == 0);
    free(a);
    free(r);
    free(script);
    unlink("live-out/t.csv");
    rmdir("live-out");
    unlink("t.csv");
    ENSURE(chdir(cwd) == 0);
    ENSURE(rmdir(dir) == 0);
}

/* The JSON answer's "err" (or "out") text holds s. */
static int answer_says(const char *b, const char *s) { return b && strstr(b, s) != NULL; }

AMPH_TEST(live, the_page_policy_is_the_command_rows) {
    /* every registered command, sent bare from the page: refused "not from
       the page" exactly when its row says console only, "it reads files"
       exactly when it reads files (live.allow_files is 0), and neither
       otherwise (a bare command may still fail for want of arguments) */
    server sv;
    ENSURE(start(&sv) == 0);
    int checked = 0, bad = 0;
    for (size_t i = 0; i < amph_console_command_count(sv.c); i++) {
        const amph_command *cmd = amph_console_command_at(sv.c, i);
        if (!strcmp(cmd->name, "step") || !strcmp(cmd->name, "run")) continue; /* bare: a usage error anyway */
        char *b = NULL;
        ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, cmd->name, &b) == 200);
        const int console_only = answer_says(b, "not from the page: type it at the console"), reads = answer_says(b, "it reads files");
        const int want_console = (cmd->flags & AMPH_CMD_CONSOLE) != 0;
        const int want_reads = !want_console && (cmd->flags & AMPH_CMD_READS) != 0;
        if (console_only != want_console || reads != want_reads) {
            fprintf(stderr, "  %s from the page: %s\n", cmd->name, b ? b : "(no answer)");
            bad++;
        }
        checked++;
        free(b);
    }
    fprintf(stderr, "  %d commands sent from the page\n", checked);
    ENSURE(checked >= 20 && bad == 0);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}

AMPH_TEST(live, a_page_reset_leaves_live_settings_alone) {
    server sv;
    ENSURE(start(&sv) == 0);
    ENSURE(amph_console_exec(sv.c, "set live.rate 0.5; set live.quality 40; set motor.omega 20", "repl") == 0);
    char *b = NULL;
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "reset", &b) == 200);
    ENSURE(answer_says(b, "\"ok\":true"));
    free(b);
    const amph_view *v = amph_console_view(sv.c);
    ENSURE(v->live_rate == 0.5 && v->live_quality == 40);
    ENSURE(amph_console_spec(sv.c)->motor_omega == 24.0); /* the rest is reset */
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}

AMPH_TEST(live, a_page_command_that_would_ask_is_refused_at_once) {
    /* a sweep from the page whose estimate passes a minute would ask "go
       on?" on the console's terminal, where no one at the page can answer:
       it is refused after its first point, with the estimate, and the world
       goes on */
    server sv;
    ENSURE(start(&sv) == 0);
    /* (past the page's cap on simulated time, which would refuse it first) */
    ENSURE(amph_console_exec(sv.c, "set live.max_run 1e9", "repl") == 0);
    char *b = NULL;
    const double t0 = amph_clock_seconds();
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "sweep motor.omega 10 50 0.01 settle 50 measure 50", &b) == 200);
    const double took = amph_clock_seconds() - t0;
    fprintf(stderr, "  answered in %.2f s\n", took);
    ENSURE(answer_says(b, "\"ok\":false") && answer_says(b, "may not ask") && answer_says(b, "s more"));
    ENSURE(took < 20.0);
    free(b);
    const double s0 = sim_time(&sv);
    nap(0.3);
    ENSURE(sim_time(&sv) > s0);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}

AMPH_TEST(live, a_full_queue_refuses_the_repl_and_runs_nothing_beside_the_world) {
    /* with the world's queue full of slow page commands, a command typed at
       the console is refused with a message, not run on its own thread
       beside the world's */
    server sv;
    ENSURE(start(&sv) == 0);
    /* the first command holds the world's thread for a few seconds (past
       the page's usual cap), so that the others fill the queue behind it
       however loaded the machine is */
    ENSURE(amph_console_exec(sv.c, "set live.max_run 1e6; set motor.omega 0", "repl") == 0);
    enum { N = 36 };
    pthread_t th[N];
    page_job args[N];
    ENSURE(page_cmds_start(&sv, th, args, N, "step 3000000", "step 150000") == 0);
    /* until one of them is refused for a full queue (while the first still
       holds the world's thread, nothing leaves the queue), then the console */
    int refused_repl = 0, full = 0;
    for (int tries = 0; tries < 1000 && !full; tries++) {
        for (int i = 1; i < N; i++) full += __atomic_load_n(&args[i].status, __ATOMIC_SEQ_CST) == 429;
        if (!full) nap(0.01);
    }
    if (full && __atomic_load_n(&args[0].status, __ATOMIC_SEQ_CST) == 0) {
        fflush(sv.out);
        const size_t before = sv.outn;
        const int rc = amph_console_exec(sv.c, "echo typed-while-full", "repl");
        fflush(sv.out);
        const int printed = strstr(sv.outbuf + before, "typed-while-full") != NULL;
        refused_repl = rc != 0 && !printed;
        if (!refused_repl) fprintf(stderr, "  the console's echo: rc %d, printed %d\n", rc, printed);
    }
    for (int i = 0; i < N; i++) pthread_join(th[i], NULL), free(args[i].body);
    fprintf(stderr, "  %d page commands refused for a full queue; the console refused: %d\n", full, refused_repl);
    ENSURE(full >= 1 && refused_repl);
    ENSURE(amph_console_exec(sv.c, "echo after", "repl") == 0);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}

AMPH_TEST(live, the_console_waits_for_the_page_and_keeps_its_own_output) {
    /* while a page command runs on the world's thread, a command typed at
       the console neither runs beside it nor writes into the page's answer:
       it waits its turn, runs with the console's streams, and a setting it
       makes lands after the page's run, not in the middle of it */
    server sv;
    ENSURE(start(&sv) == 0);
    page_job a = {sv.port, sv.token, "set motor.omega 0; step 550000; echo page-side", 0, NULL, 0.0};
    pthread_t th;
    ENSURE(pthread_create(&th, NULL, page_job_main, &a) == 0);
    nap(0.3); /* the page's command is running */
    fflush(sv.out);
    const size_t before = sv.outn;
    ENSURE(amph_console_exec(sv.c, "echo console-side; set motor.omega 40", "repl") == 0);
    const double console_done = amph_clock_seconds();
    pthread_join(th, NULL);
    fflush(sv.out);
    if (!answer_says(a.body, "page-side")) fprintf(stderr, "  page: %d %s\n", a.status, a.body ? a.body : "");
    ENSURE(a.status == 200 && answer_says(a.body, "\"ok\":true") && answer_says(a.body, "page-side"));
    ENSURE(!answer_says(a.body, "console-side"));
    ENSURE(strstr(sv.outbuf + before, "console-side") != NULL && !strstr(sv.outbuf + before, "page-side"));
    (void)console_done;
    ENSURE(amph_console_spec(sv.c)->motor_omega == 40.0);
    /* the session's log, in the order the world's thread ran them: the
       page's step, then the console's set (not in the middle of the step) */
    char *log = NULL;
    ENSURE(request(&sv, "GET", "/api/script", NULL, NULL, 1, NULL, &log) == 200 && log);
    const char *page_step = strstr(log, "step 550000"), *console_set = strstr(log, "set motor.omega 40");
    if (!page_step || !console_set || console_set < page_step) fprintf(stderr, "  the log:\n%s", log);
    ENSURE(page_step && console_set && console_set > page_step);
    free(log);
    free(a.body);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}

AMPH_TEST(live, page_commands_are_capped_by_live_max_run) {
    /* a page command may ask for live.max_run simulated seconds at most (600
       by default): a longer run, step, sweep or optimisation is refused before it starts,
       naming the setting; the console's own commands are not capped */
    server sv;
    ENSURE(start(&sv) == 0);
    char *b = NULL;
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "run 700", &b) == 200);
    ENSURE(answer_says(b, "\"ok\":false") && answer_says(b, "live.max_run") && answer_says(b, "600 s"));
    free(b);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "sweep motor.omega 10 50 1 settle 10 measure 10", &b) == 200);
    ENSURE(answer_says(b, "\"ok\":false") && answer_says(b, "820 s of simulation") && answer_says(b, "live.max_run"));
    free(b);
    /* an optimisation: its evaluations times their length (40 of 30 s) */
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "optimize speed[BL/s] max over motor.omega 20 40 evals 40", &b) ==
           200);
    ENSURE(answer_says(b, "\"ok\":false") && answer_says(b, "40 evaluations of 30 s are 1200 s") &&
           answer_says(b, "live.max_run"));
    free(b);
    ENSURE(amph_console_exec(sv.c, "set live.max_run 1000", "repl") == 0);
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "set motor.omega 0; run 700", &b) == 200);
    ENSURE(answer_says(b, "\"ok\":true"));
    free(b);
    ENSURE(amph_console_exec(sv.c, "set live.max_run 1; run 5", "repl") == 0);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}

AMPH_TEST(live, bound_to_every_address_the_host_must_name_this_machine) {
    /* bound to 0.0.0.0, a request's Host must name a loopback address, one
       of the machine's own or the name given with `host`, with the port: a
       Host that merely holds a colon (a DNS name of another site pointing
       here) is refused, the token notwithstanding */
    server sv;
    ENSURE(start_with(&sv, "live start 0 bind 0.0.0.0 host amphibox.test") == 0);
    char host[128];
    snprintf(host, sizeof host, "evil.example:%d", sv.port);
    ENSURE(request(&sv, "GET", "/api/state", host, NULL, 1, NULL, NULL) == 421);
    ENSURE(request(&sv, "GET", "/api/state", "x:1", NULL, 1, NULL, NULL) == 421);
    snprintf(host, sizeof host, "amphibox.test:%d", sv.port + 1); /* the name, another port */
    ENSURE(request(&sv, "GET", "/api/state", host, NULL, 1, NULL, NULL) == 421);
    snprintf(host, sizeof host, "amphibox.test:%d", sv.port);
    ENSURE(request(&sv, "GET", "/api/state", host, NULL, 1, NULL, NULL) == 200);
    ENSURE(request(&sv, "GET", "/api/state", NULL, NULL, 1, NULL, NULL) == 200); /* 127.0.0.1:PORT */
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
    /* a host name with a port or a slash is refused up front */
    server bad;
    ENSURE(start_with(&bad, "live start 0 host evil:80") != 0);
    stop(&bad);
}

AMPH_TEST(live, page_files_never_leave_the_live_folder_through_a_link) {
    /* with live.allow_files 1, a page's file goes under the live folder: a
       symbolic link in it, to a folder or to a file outside, is refused,
       and nothing is written outside; what the page reads comes from under
       the folder too */
    char top[] = "/tmp/amph_live_links_XXXXXX";
    ENSURE(mkdtemp(top) != NULL);
    char live[128], outside[128], link1[160], link2[160], cmd[256];
    snprintf(live, sizeof live, "%s/live", top);
    snprintf(outside, sizeof outside, "%s/outside", top);
    ENSURE(mkdir(live, 0777) == 0 && mkdir(outside, 0777) == 0);
    snprintf(link1, sizeof link1, "%s/linkdir", live);
    snprintf(link2, sizeof link2, "%s/f.png", live);
    ENSURE(symlink(outside, link1) == 0);
    char target[160];
    snprintf(target, sizeof target, "%s/f.png", outside);
    ENSURE(symlink(target, link2) == 0);
    server sv;
    snprintf(cmd, sizeof cmd, "live start 0 dir %s", live);
    ENSURE(start_with(&sv, cmd) == 0);
    ENSURE(amph_console_exec(sv.c, "set live.allow_files 1", "repl") == 0);
    const char *tries[] = {"snapshot linkdir/esc.png", "snapshot f.png", "trace linkdir/t.csv 0.01",
                           "sweep motor.omega 20,30 settle 0.1 measure 0.1 out linkdir/s.csv"};
    for (int k = 0; k < 4; k++) {
        char *b = NULL;
        ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, tries[k], &b) == 200);
        if (!answer_says(b, "symbolic link")) fprintf(stderr, "  %s: %s\n", tries[k], b ? b : "");
        ENSURE(answer_says(b, "\"ok\":false") && answer_says(b, "symbolic link"));
        free(b);
    }
    /* a plain name under the folder is still written */
    char *b = NULL;
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "trace ok.csv 0.01", &b) == 200);
    ENSURE(answer_says(b, "\"ok\":true"));
    free(b);
    /* and files are read from under it only, no link followed: a foot
       outline, a script, a CSV */
    char path[256];
    snprintf(path, sizeof path, "%s/rect.foot", outside);
    FILE *ff = fopen(path, "w");
    ENSURE(ff && fputs("0 -10\n6 -10\n6 10\n0 10\n0 -10\n", ff) >= 0 && fclose(ff) == 0);
    snprintf(path, sizeof path, "%s/rect.foot", live);
    ff = fopen(path, "w");
    ENSURE(ff && fputs("0 -10\n6 -10\n6 10\n0 10\n0 -10\n", ff) >= 0 && fclose(ff) == 0);
    const char *reads[][2] = {
        {"set foot.shape linkdir/rect.foot", "symbolic link"},
        {"source /etc/hostname", "read from under"},
        {"source ../outside/rect.foot", "'..' is not allowed"},
        {"plot linkdir/none.csv t x out p.png", "symbolic link"},
    };
    for (int k = 0; k < 4; k++) {
        b = NULL;
        ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, reads[k][0], &b) == 200);
        if (!answer_says(b, reads[k][1])) fprintf(stderr, "  %s: %s\n", reads[k][0], b ? b : "");
        ENSURE(answer_says(b, "\"ok\":false") && answer_says(b, reads[k][1]));
        free(b);
    }
    b = NULL;
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "set foot.shape rect.foot", &b) == 200);
    if (!answer_says(b, "\"ok\":true")) fprintf(stderr, "  rect.foot: %s\n", b ? b : "");
    ENSURE(answer_says(b, "\"ok\":true"));
    free(b);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
    int outside_files = 0;
    DIR *d = opendir(outside);
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) outside_files += e->d_name[0] != '.' && strcmp(e->d_name, "rect.foot");
    if (d) closedir(d);
    ENSURE(outside_files == 0);
    char rm[256];
    snprintf(rm, sizeof rm, "rm -rf '%s'", top);
    ENSURE(system(rm) == 0);
}

typedef struct repl_job {
    amph_console *c;
    const char *cmd;
    int rc;
    double done_at;
} repl_job;

static void *repl_job_main(void *p) {
    repl_job *a = p;
    a->rc = amph_console_exec(a->c, a->cmd, "repl");
    a->done_at = amph_clock_seconds();
    return NULL;
}

/* Waits (up to 10 s) until the world runs a command holding `want`, as
   /api/state says: a stop sent before it began would find nothing to stop. */
static int job_running(int port, const char *token, const char *want) {
    for (int i = 0; i < 500; i++) {
        char *b = NULL;
        const int ok = http_request(port, token, "GET", "/api/state", NULL, NULL, NULL, &b) == 200 && b &&
                       !strstr(b, "\"job\":\"\"") && strstr(b, want);
        free(b);
        if (ok) return 1;
        nap(0.02);
    }
    return 0;
}

/* The state's "job" field holds want (NULL: is empty). */
static int job_is(const server *sv, const char *want, const char *from) {
    char *b = NULL;
    int ok = request(sv, "GET", "/api/state", NULL, NULL, 1, NULL, &b) == 200 && b;
    if (ok && want) {
        char f[64];
        snprintf(f, sizeof f, "\"job_from\":\"%s\"", from);
        ok = strstr(b, want) && strstr(b, f);
    } else if (ok) {
        ok = strstr(b, "\"job\":\"\"") != NULL;
    }
    if (!ok) fprintf(stderr, "  state: %s\n", b ? b : "(none)");
    free(b);
    return ok;
}

/* 50,000 simulated seconds at ω = 0: about half a minute of stepping, far
   longer than any test waits */
#define LONG_RUN "set motor.omega 0; run 50000"

AMPH_TEST(live, the_page_s_stop_ends_whatever_the_world_runs) {
    /* the page's Stop (POST /api/stop) ends the command the world runs now,
       from the page or from the console, at its next step; the page that
       sent it gets its answer with the error line; the world goes on; with
       nothing running, Stop says so and stops nothing. Ctrl-C's handler
       calls amph_console_request_stop, which ends a page's command too. */
    server sv;
    ENSURE(start(&sv) == 0);
    ENSURE(amph_console_exec(sv.c, "set live.max_run 100000", "repl") == 0);
    char *b = NULL;
    ENSURE(request(&sv, "POST", "/api/stop", NULL, NULL, 1, "", &b) == 200);
    ENSURE(answer_says(b, "\"stopped\":false"));
    free(b);
    ENSURE(job_is(&sv, NULL, NULL));
    /* a page's run, stopped from the page */
    page_job pj = {sv.port, sv.token, LONG_RUN, 0, NULL, 0.0};
    pthread_t th;
    ENSURE(pthread_create(&th, NULL, page_job_main, &pj) == 0);
    ENSURE(job_running(sv.port, sv.token, "run 50000"));
    ENSURE(job_is(&sv, "run 50000", "page"));
    b = NULL;
    ENSURE(request(&sv, "POST", "/api/stop", NULL, NULL, 1, "", &b) == 200);
    const double stopped_at = amph_clock_seconds();
    ENSURE(answer_says(b, "\"stopped\":true") && answer_says(b, "run 50000"));
    free(b);
    pthread_join(th, NULL);
    if (!answer_says(pj.body, "interrupted at t")) fprintf(stderr, "  page: %d %s\n", pj.status, pj.body);
    ENSURE(pj.status == 200 && answer_says(pj.body, "\"ok\":false") && answer_says(pj.body, "interrupted at t"));
    ENSURE(pj.done_at - stopped_at < 5.0);
    free(pj.body);
    ENSURE(job_is(&sv, NULL, NULL));
    const double t1 = sim_time(&sv);
    nap(0.3);
    ENSURE(sim_time(&sv) > t1); /* the world goes on in real time */
    /* a console's run, stopped from the page */
    repl_job rj = {sv.c, "run 50000", 0, 0.0};
    ENSURE(pthread_create(&th, NULL, repl_job_main, &rj) == 0);
    ENSURE(job_running(sv.port, sv.token, "run 50000"));
    ENSURE(job_is(&sv, "run 50000", "repl"));
    b = NULL;
    ENSURE(request(&sv, "POST", "/api/stop", NULL, NULL, 1, "", &b) == 200 && answer_says(b, "\"stopped\":true"));
    free(b);
    const double stopped2 = amph_clock_seconds();
    pthread_join(th, NULL);
    ENSURE(rj.rc != 0 && rj.done_at - stopped2 < 5.0);
    /* a page's run, stopped as Ctrl-C at the console stops it */
    page_job pj2 = {sv.port, sv.token, LONG_RUN, 0, NULL, 0.0};
    ENSURE(pthread_create(&th, NULL, page_job_main, &pj2) == 0);
    ENSURE(job_running(sv.port, sv.token, "run 50000"));
    ENSURE(amph_console_request_stop(sv.c) == 1);
    const double stopped3 = amph_clock_seconds();
    pthread_join(th, NULL);
    ENSURE(answer_says(pj2.body, "interrupted at t") && pj2.done_at - stopped3 < 5.0);
    free(pj2.body);
    /* the next command is not stopped by the last one's stop */
    b = NULL;
    ENSURE(request(&sv, "POST", "/api/cmd", NULL, NULL, 1, "run 0.5; echo after", &b) == 200);
    ENSURE(answer_says(b, "\"ok\":true") && answer_says(b, "after"));
    free(b);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}

#ifdef AMPH_BINARY
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>

/* Text the program has written to f so far (static buffer). */
static const char *file_text(FILE *f) {
    static char buf[1 << 16];
    ssize_t n = pread(fileno(f), buf, sizeof buf - 1, 0);
    buf[n > 0 ? n : 0] = '\0';
    return buf;
}

static int wait_text(FILE *f, const char *want, double seconds) {
    for (double t = 0.0; t < seconds; t += 0.02) {
        if (strstr(file_text(f), want)) return 1;
        nap(0.02);
    }
    return 0;
}

/* The part of the test below that talks to the program (pid, its standard
   input `in`, its output in `out`); an ENSURE that fails returns here, and
   the test ends the program whatever happened. */
static void ctrl_c_session(pid_t pid, int in, FILE *out, int *amph_failed_) {
    const char *start = "set live.max_run 100000\nlive start 0\nlive wait\n";
    ENSURE(write(in, start, strlen(start)) == (ssize_t)strlen(start));
    ENSURE(wait_text(out, "live: http://127.0.0.1:", 30.0));
    int port = 0;
    char token[64] = "";
    ENSURE(sscanf(strstr(file_text(out), "http://127.0.0.1:"), "http://127.0.0.1:%d/?token=%63s", &port, token) == 2);
    nap(0.3); /* live wait is waiting */
    /* Ctrl-C stops the page's run; the wait goes on */
    page_job pj = {port, token, LONG_RUN, 0, NULL, 0.0};
    pthread_t th;
    ENSURE(pthread_create(&th, NULL, page_job_main, &pj) == 0);
    const int began = job_running(port, token, "run 50000");
    const int sent_ok = kill(pid, SIGINT) == 0;
    const double sent = amph_clock_seconds();
    pthread_join(th, NULL);
    if (!answer_says(pj.body, "interrupted at t")) fprintf(stderr, "  page: %d %s\n", pj.status, pj.body);
    const int stopped = answer_says(pj.body, "interrupted at t") && pj.done_at - sent < 5.0;
    free(pj.body);
    ENSURE(began && sent_ok && stopped);
    char *b = NULL;
    ENSURE(http_request(port, token, "GET", "/api/state", NULL, NULL, NULL, &b) == 200);
    free(b);
    /* the page's Stop ends the page's run, never the wait */
    page_job pj2 = {port, token, LONG_RUN, 0, NULL, 0.0};
    ENSURE(pthread_create(&th, NULL, page_job_main, &pj2) == 0);
    const int began2 = job_running(port, token, "run 50000");
    b = NULL;
    const int st = http_request(port, token, "POST", "/api/stop", NULL, NULL, "", &b);
    const int told = st == 200 && answer_says(b, "\"stopped\":true");
    free(b);
    pthread_join(th, NULL);
    const int stopped2 = answer_says(pj2.body, "interrupted at t");
    free(pj2.body);
    ENSURE(began2 && told && stopped2);
    nap(0.3);
    b = NULL;
    ENSURE(http_request(port, token, "GET", "/api/state", NULL, NULL, NULL, &b) == 200);
    free(b);
    /* with nothing running, Ctrl-C ends the wait and live mode; the console goes on */
    ENSURE(kill(pid, SIGINT) == 0);
    ENSURE(wait_text(out, "live: stopped", 10.0));
    const char *more = "echo still-here\n";
    ENSURE(write(in, more, strlen(more)) == (ssize_t)strlen(more));
    ENSURE(wait_text(out, "still-here", 10.0));
}

AMPH_TEST(live, ctrl_c_at_the_repl_stops_a_page_command_and_live_wait_goes_on) {
    /* the real program, its console reading a pipe: in `live wait`, SIGINT
       (Ctrl-C) stops the page's run and the page is told; the page's own
       Stop never ends the wait; a Ctrl-C with nothing running ends it, and
       the console goes on. The program ends with the test, passed or not. */
    signal(SIGPIPE, SIG_IGN);
    int p[2];
    ENSURE(pipe(p) == 0);
    FILE *out = tmpfile(), *errf = tmpfile();
    ENSURE(out && errf);
    char home[] = "/tmp/amph_live_repl_XXXXXX";
    ENSURE(mkdtemp(home) != NULL);
    pid_t pid = fork();
    ENSURE(pid >= 0);
    if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL); /* and with the test's process, should it end first */
        dup2(p[0], 0);
        dup2(fileno(out), 1);
        dup2(fileno(errf), 2);
        close(p[0]);
        close(p[1]);
        if (chdir(home) != 0) _exit(126);
        setenv("HOME", home, 1);
        execl(AMPH_BINARY, "amphibox", "-i", (char *)NULL);
        _exit(127);
    }
    close(p[0]);
    int failed = 0;
    ctrl_c_session(pid, p[1], out, &failed);
    close(p[1]); /* the end of its input: it quits */
    int status = 0, done = 0;
    for (int i = 0; i < 200 && !done; i++) {
        done = waitpid(pid, &status, WNOHANG) == pid;
        if (!done) nap(0.05);
    }
    if (!done) {
        kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
    }
    if (!failed && (!WIFEXITED(status) || WEXITSTATUS(status) != 0)) fprintf(stderr, "  stderr: %s\n", file_text(errf));
    fclose(out);
    fclose(errf);
    char rm[128];
    snprintf(rm, sizeof rm, "rm -rf '%s'", home);
    ENSURE(system(rm) == 0);
    ENSURE(!failed);
    ENSURE(done && WIFEXITED(status) && WEXITSTATUS(status) == 0);
}
#endif

/* ---------------------------------------------------------------- slowloris */

typedef struct loris {
    int port, nsock;
    double seconds, topup_s;
    /* what it saw */
    int opened, most_held;
    double longest; /* s, the longest a half-sent request stayed open */
} loris;

/* Holds up to nsock connections open on one address, each a request whose
   headers never end, one more header line every topup_s (the slowloris
   attack); a connection the server closes is opened again at once. */
static void *loris_main(void *p) {
    loris *a = p;
    enum { MAXS = 128 };
    int fd[MAXS];
    double opened_at[MAXS], last[MAXS];
    for (int i = 0; i < MAXS; i++) fd[i] = -1;
    char head[128];
    snprintf(head, sizeof head, "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1:%d\r\n", a->port);
    const double t0 = amph_clock_seconds();
    while (amph_clock_seconds() - t0 < a->seconds) {
        const double now = amph_clock_seconds();
        int held = 0;
        for (int i = 0; i < a->nsock && i < MAXS; i++) {
            if (fd[i] >= 0) {
                char c;
                ssize_t k = recv(fd[i], &c, 1, MSG_DONTWAIT);
                int closed = k == 0 || (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK) || k > 0;
                if (!closed && now - last[i] >= a->topup_s) {
                    closed = send(fd[i], "X-a: b\r\n", 8, MSG_NOSIGNAL | MSG_DONTWAIT) != 8;
                    last[i] = now;
                }
                if (closed) {
                    if (now - opened_at[i] > a->longest) a->longest = now - opened_at[i];
                    close(fd[i]);
                    fd[i] = -1;
                }
            }
            if (fd[i] < 0) {
                int s = socket(AF_INET, SOCK_STREAM, 0);
                struct sockaddr_in sa = {0};
                sa.sin_family = AF_INET;
                sa.sin_port = htons((uint16_t)a->port);
                sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
                if (s >= 0 && connect(s, (struct sockaddr *)&sa, sizeof sa) == 0 &&
                    send(s, head, strlen(head), MSG_NOSIGNAL) == (ssize_t)strlen(head)) {
                    fd[i] = s;
                    opened_at[i] = last[i] = now;
                    a->opened++;
                } else if (s >= 0) {
                    close(s);
                }
            }
            held += fd[i] >= 0;
        }
        if (held > a->most_held) a->most_held = held;
        nap(0.05);
    }
    const double end = amph_clock_seconds();
    for (int i = 0; i < MAXS; i++)
        if (fd[i] >= 0) {
            if (end - opened_at[i] > a->longest) a->longest = end - opened_at[i];
            close(fd[i]);
        }
    return NULL;
}

/* The page asks for its state n times while the attack runs; how many were
   answered, and the slowest (s). */
static int page_asks(const server *sv, int n, double *slowest) {
    int served = 0;
    *slowest = 0.0;
    for (int k = 0; k < n; k++) {
        const double t = amph_clock_seconds();
        char *b = NULL;
        const int st = request(sv, "GET", "/api/state", NULL, NULL, 1, NULL, &b);
        const double took = amph_clock_seconds() - t;
        if (st == 200 && b && strstr(b, "\"t\":")) served++;
        if (took > *slowest) *slowest = took;
        free(b);
        nap(0.4);
    }
    return served;
}

AMPH_TEST(live, a_flood_of_half_sent_requests_cannot_lock_the_page_out) {
    /* connections from the page's own address (loopback), each a request
       whose headers never end, topped up every second (slowloris). A few
       (8, fewer than the 16 that may wait for the token) are each dropped
       at the deadline for a whole request, 5 s, though they are never idle;
       80, opened again as soon as the server drops one, cannot keep a
       client with the token out: it is answered at once, every time */
    server sv;
    ENSURE(start(&sv) == 0);
    loris few = {sv.port, 8, 6.0, 1.0, 0, 0, 0.0};
    pthread_t th;
    ENSURE(pthread_create(&th, NULL, loris_main, &few) == 0);
    nap(0.5);
    double slow1;
    const int served1 = page_asks(&sv, 5, &slow1);
    pthread_join(th, NULL);
    fprintf(stderr, "  slowloris, %d sockets: %d held at most, %d opened in %.1f s, the longest open %.2f s; the page: "
                    "%d of 5 answered, the slowest in %.3f s\n",
            few.nsock, few.most_held, few.opened, few.seconds, few.longest, served1, slow1);
    ENSURE(few.longest > 5.0 - 0.1 && few.longest < 5.0 + 1.0);
    ENSURE(served1 == 5 && slow1 < 2.0);
    loris many = {sv.port, 80, 2.5, 1.0, 0, 0, 0.0};
    ENSURE(pthread_create(&th, NULL, loris_main, &many) == 0);
    nap(0.5); /* the attack holds its sockets */
    double slow2;
    const int served2 = page_asks(&sv, 5, &slow2);
    pthread_join(th, NULL);
    fprintf(stderr, "  slowloris, %d sockets: %d held at most, %d opened in %.1f s, the longest open %.2f s; the page: "
                    "%d of 5 answered, the slowest in %.3f s\n",
            many.nsock, many.most_held, many.opened, many.seconds, many.longest, served2, slow2);
    ENSURE(served2 == 5 && slow2 < 2.0);
    ENSURE(many.longest < 5.0 + 1.0);
    ENSURE(amph_console_exec(sv.c, "live stop", "repl") == 0);
    stop(&sv);
}
