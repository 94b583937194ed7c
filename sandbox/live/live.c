// SPDX-License-Identifier: MIT
// amphibox — live mode's world thread, its command queue, its log and its
// console commands (see live.h).
#include "live.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>
#include <unistd.h>

#include "amph_clock.h"
#include "amph_outline.h"
#include "film.h"
#include "live_internal.h"
#include "sweep.h"

/// Most jobs waiting at once; a flood beyond it is refused (503).
#define MAX_JOBS 32
/// Longest the page waits for its command, s (the job still runs).
#define JOB_WAIT_S 30.0
/// Largest log ("copy as script"), bytes; commands past it are not logged.
#define LOG_LIMIT (4u << 20)
/// Most simulated time one pass of the loop may step, s of wall time: a
/// world that cannot keep up falls behind (its rate shows it) instead of
/// piling up steps.
#define MAX_BURST_S 0.1
/// Marks a forwarded REPL command among the jobs.
#define JOB_FORWARD 100

typedef struct live_job {
    int kind;
    char *text;
    int foot;
    int rc;    ///< forwarded command's result
    const char *where; ///< forwarded text's origin, for messages ("repl", "-c")
    char *body;///< the page's answer
    int status;
    int done, refs;
    struct live_job *next;
} live_job;

typedef struct amph_live {
    amph_console *c;
    int running;             ///< the world's thread is up (main thread's view)
    pthread_t th;
    pthread_mutex_t mu;
    pthread_cond_t work_cv;  ///< a job came, or stop
    pthread_cond_t done_cv;  ///< a job is done, or the thread ended
    live_job *head, *tail;
    int njobs;
    int stop;
    int ended;               ///< the world's thread has ended
    int hold;                ///< 1 until the text that started live mode is done (its thread owns the console)
    /* published state (under mu) */
    double t, omega, speed_bl, sim_rate, rate;
    int paused_pub, clients, width, height, allow_files;
    long log_lines;
    char error[600];
    char job[200];           ///< the command the world runs now ("" none), and who gave it
    char job_from[16];
    double job_t0;           ///< wall clock when it began, s
    live_frames frames;
    live_http *http;
    char token[33];
    char dir[1024];
    char addr[64];
    /* the world's thread's own */
    int paused;
    int page_cmd;            ///< running a command from the page
    int seg_open;
    long seg_steps;
    double seg_dt;
    live_buf log;
    FILE *home_err;          ///< the console's own error stream when live mode started (the REPL's): a
                             ///< refusal is told there, never where a page's command has its streams
    int saved_progress;
    double saved_every;
} amph_live;

static _Thread_local amph_live *t_world; /* set on the world's thread */

static amph_live *live_of(amph_console *c) { return amph_console_module_ctx(c, "live"); }

const char *live_token(const amph_live *L) { return L->token; }
live_frames *live_frames_of(amph_live *L) { return &L->frames; }

void live_clients_add(amph_live *L, int delta) {
    pthread_mutex_lock(&L->mu);
    L->clients += delta;
    pthread_mutex_unlock(&L->mu);
}

void live_state_json(amph_live *L, live_buf *b) {
    pthread_mutex_lock(&L->mu);
    live_buf_puts(b, "{\"t\":");
    live_buf_json_num(b, L->t);
    live_buf_puts(b, ",\"omega\":");
    live_buf_json_num(b, L->omega);
    live_buf_puts(b, ",\"speed_bl\":");
    live_buf_json_num(b, L->speed_bl);
    live_buf_printf(b, ",\"paused\":%s,\"rate\":", L->paused_pub ? "true" : "false");
    live_buf_json_num(b, L->rate);
    live_buf_puts(b, ",\"sim_rate\":");
    live_buf_json_num(b, L->sim_rate);
    pthread_mutex_lock(&L->frames.mu);
    double fps = L->frames.fps;
    long drawn = L->frames.drawn;
    char draw_err[600];
    snprintf(draw_err, sizeof draw_err, "%s", L->frames.err);
    pthread_mutex_unlock(&L->frames.mu);
    live_buf_puts(b, ",\"fps\":");
    live_buf_json_num(b, fps);
    live_buf_printf(b, ",\"frames\":%ld,\"clients\":%d,\"width\":%d,\"height\":%d,\"allow_files\":%s,\"log_lines\":%ld",
                    drawn, L->clients, L->width, L->height, L->allow_files ? "true" : "false", L->log_lines);
    live_buf_puts(b, ",\"error\":");
    live_buf_json(b, L->error[0] ? L->error : draw_err);
    live_buf_puts(b, ",\"job\":");
    live_buf_json(b, L->job);
    live_buf_puts(b, ",\"job_from\":");
    live_buf_json(b, L->job_from);
    live_buf_puts(b, ",\"job_s\":");
    live_buf_json_num(b, L->job[0] ? amph_clock_seconds() - L->job_t0 : 0.0);
    live_buf_puts(b, "}");
    pthread_mutex_unlock(&L->mu);
}

int live_stop_job(amph_live *L, char *what, size_t cap) {
    pthread_mutex_lock(&L->mu);
    int stopped = L->job[0] && amph_console_request_stop(L->c);
    snprintf(what, cap, "%s", stopped ? L->job : "");
    pthread_mutex_unlock(&L->mu);
    return stopped;
}

/* What the world runs now, for the page (text NULL: nothing). */
static void set_job(amph_live *L, const char *text, const char *from) {
    pthread_mutex_lock(&L->mu);
    if (text) {
        /* its first line, shortened */
        size_t n = strcspn(text, "\n");
        if (n >= sizeof L->job) n = sizeof L->job - 1;
        memcpy(L->job, text, n);
        L->job[n] = '\0';
        if (text[n] && n >= sizeof L->job - 4) memcpy(L->job + sizeof L->job - 4, "...", 4);
        snprintf(L->job_from, sizeof L->job_from, "%s", from);
        L->job_t0 = amph_clock_seconds();
    } else {
        L->job[0] = L->job_from[0] = '\0';
    }
    pthread_mutex_unlock(&L->mu);
}

/* ---------------------------------------------------------------- log */

static void log_line(amph_live *L, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void log_line(amph_live *L, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    live_buf_vprintf(&L->log, fmt, ap);
    va_end(ap);
    live_buf_add(&L->log, "\n", 1);
    pthread_mutex_lock(&L->mu);
    L->log_lines++;
    pthread_mutex_unlock(&L->mu);
}

/* ---------------------------------------------------------------- segments */

/* Ends the open-ended run stepping in real time, logged as its exact length. */
static void end_segment(amph_live *L) {
    if (!L->seg_open) return;
    L->seg_open = 0;
    (void)amph_console_run_close(L->c, 0);
    if (L->seg_steps > 0) log_line(L, "run %.12g", (double)L->seg_steps * L->seg_dt);
    L->seg_steps = 0;
}

static int begin_segment(amph_live *L, amph_err *err) {
    if (amph_console_run_open(L->c, 0.0, err) != 0) return -1;
    amph_sim *s = amph_console_world(L->c, err);
    if (!s) {
        (void)amph_console_run_close(L->c, -1);
        return -1;
    }
    L->seg_open = 1;
    L->seg_steps = 0;
    L->seg_dt = amph_sim_model(s)->opt.dt;
    return 0;
}

/* ---------------------------------------------------------------- page commands */

static int starts(const char *s, const char *prefix) { return strncmp(s, prefix, strlen(prefix)) == 0; }

/* What the page may not do (see live.h). */
static int page_guard(void *ctx, int argc, char **argv, amph_err *err) {
    amph_live *L = ctx;
    if (t_world != L || !L->page_cmd) return 0;
    const char *cmd = argv[0];
    /* the command's row says where it may run and whether it reads files */
    const amph_command *row = amph_console_command_find(L->c, cmd);
    if (row && !(row->flags & AMPH_CMD_PAGE)) return amph_errf(err, "not from the page: type it at the console");
    if ((!strcmp(cmd, "set") || !strcmp(cmd, "reset")) && argc > 1 && starts(argv[1], "live."))
        return amph_errf(err, "live.* settings are set at the console, not from the page");
    const int files = amph_console_view(L->c)->live_allow_files;
    if (!files && row && (row->flags & AMPH_CMD_READS))
        return amph_errf(err, "it reads files: not from the page unless live.allow_files is 1 at the console");
    if (!files && !strcmp(cmd, "set") && argc > 2 && starts(argv[1], "foot.") && strstr(argv[1], ".shape")) {
        const amph_param *p = amph_console_param_find(L->c, argv[1]);
        if (p && amph_param_choice(p, argv[2]) < 0 && !amph_outline_text_is_inline(argv[2]))
            return amph_errf(err, "a foot read from a file: not from the page unless live.allow_files is 1 at the "
                                  "console (draw it in the foot editor)");
    }
    if (!files && !strcmp(cmd, "sweep") && amph_sweep_names_files(L->c, argc, argv))
        return amph_errf(err, "a sweep over feet read from files: not from the page unless live.allow_files is 1 at "
                              "the console (sweep outlines written inline)");
    return 0;
}

/* Logs each command given at the top of a text on the world's thread. */
static void command_done(void *ctx, int argc, char **argv, int rc) {
    amph_live *L = ctx;
    if (t_world != L) return;
    char text[8192];
    if (amph_console_words_text(argc, argv, text, sizeof text) != 0) snprintf(text, sizeof text, "%s ...", argv[0]);
    const amph_sim *s = amph_console_sim(L->c);
    const double t = s ? amph_sim_time(s) : 0.0;
    const int control = !strcmp(argv[0], "pause") || !strcmp(argv[0], "resume") || !strcmp(argv[0], "live");
    if (rc != 0)
        log_line(L, "# failed at t = %.6f s: %s", t, text);
    else if (control)
        log_line(L, "# %s at t = %.6f s", text, t);
    else
        log_line(L, "%s  # t = %.6f s%s", text, t, L->page_cmd ? " (page)" : "");
}

/* A page command may not ask (no one at the page can answer on the
   console's terminal): the question is refused at once, and the page is
   told what it would have cost and how to lower it. */
static int page_confirm(void *ctx, const char *question) {
    amph_live *L = ctx;
    fprintf(amph_console_errout(L->c),
            "%s no: a command from the page may not ask (make it shorter: fewer points, a shorter settle or measure; "
            "or give it at the console)\n",
            question);
    return 0;
}

/* Runs text as the page's command, its output captured. */
static char *page_exec(amph_live *L, const char *text, int *ok) {
    char *obuf = NULL, *ebuf = NULL;
    size_t on = 0, en = 0;
    FILE *mo = open_memstream(&obuf, &on), *me = open_memstream(&ebuf, &en);
    FILE *out = amph_console_out(L->c), *errout = amph_console_errout(L->c);
    int rc = -1;
    if (mo && me) {
        amph_console_set_streams(L->c, mo, me);
        amph_console_set_file_root(L->c, L->dir);
        const int files = amph_console_view(L->c)->live_allow_files;
        amph_console_allow_writes(L->c, files);
        /* the page's context: it may not ask, and its live.* settings stay
           what the console made them (a page's `reset` included) */
        void *confirm_ctx;
        amph_confirm_fn confirm = amph_console_confirm_fn(L->c, &confirm_ctx);
        amph_console_set_confirm(L->c, page_confirm, L);
        const amph_view before = *amph_console_view(L->c);
        /* and it may ask for live.max_run simulated seconds at most */
        const double max_sim = amph_console_max_sim_seconds(L->c);
        const int page_limits = before.live_max_run < max_sim;
        amph_console_set_max_sim_seconds(L->c, fmin(max_sim, before.live_max_run));
        if (page_limits) amph_console_set_max_sim_why(L->c, "the page's limit (live.max_run, set at the console)");
        L->page_cmd = 1;
        rc = amph_console_exec_forwarded(L->c, text, "page");
        L->page_cmd = 0;
        amph_console_set_max_sim_seconds(L->c, max_sim);
        if (page_limits) amph_console_set_max_sim_why(L->c, NULL);
        amph_view after = *amph_console_view(L->c);
        after.live_rate = before.live_rate, after.live_fps = before.live_fps;
        after.live_quality = before.live_quality, after.live_allow_files = before.live_allow_files;
        after.live_max_run = before.live_max_run;
        amph_console_restore_view(L->c, &after);
        amph_console_set_confirm(L->c, confirm, confirm_ctx);
        /* a change that rebuilds the world does it now, and says so here */
        amph_err e;
        if (!amph_console_world(L->c, &e) && rc == 0) {
            fprintf(me, "page: %s\n", e.msg);
            rc = -1; /* the change stands, but the world cannot be built from it */
        }
        amph_console_allow_writes(L->c, 1);
        amph_console_set_file_root(L->c, NULL);
        amph_console_set_streams(L->c, out, errout);
    }
    if (mo) fclose(mo);
    if (me) fclose(me);
    live_buf b;
    live_buf_init(&b, 1u << 20);
    const amph_sim *now = amph_console_sim(L->c);
    live_buf_printf(&b, "{\"ok\":%s,\"t\":%.6f,\"out\":", rc == 0 ? "true" : "false", now ? amph_sim_time(now) : 0.0);
    live_buf_json(&b, obuf ? obuf : "");
    live_buf_puts(&b, ",\"err\":");
    if (rc != 0 && ebuf && strstr(ebuf, "writing files is turned off")) {
        char msg[1024];
        snprintf(msg, sizeof msg, "%s(the page may write files only after live.allow_files 1 at the console)\n",
                 ebuf);
        live_buf_json(&b, msg);
    } else {
        live_buf_json(&b, ebuf ? ebuf : (mo && me ? "" : "out of memory"));
    }
    live_buf_puts(&b, "}");
    free(obuf);
    free(ebuf);
    *ok = rc == 0;
    return live_buf_take(&b);
}

/* 1 for a foot's shape row. */
static int is_shape(const amph_param *p) {
    const char *dot = strrchr(p->name, '.');
    return p->kind == AMPH_ENUM && starts(p->name, "foot.") && dot && !strcmp(dot, ".shape");
}

static char *params_json(amph_live *L) {
    live_buf b;
    live_buf_init(&b, 4u << 20);
    live_buf_puts(&b, "{\"params\":[");
    const size_t n = amph_console_param_count(L->c);
    for (size_t i = 0; i < n; i++) {
        const amph_param *p = amph_console_param_at(L->c, i);
        char text[AMPH_FOOT_FILE_MAX + 16], group[64];
        if (amph_console_param_text(L->c, p, 0, text, sizeof text) != 0) text[0] = '\0';
        snprintf(group, sizeof group, "%.*s", (int)strcspn(p->name, "."), p->name);
        const char *kind = is_shape(p)               ? "shape"
                           : p->kind == AMPH_ENUM    ? "enum"
                           : p->kind == AMPH_BOOL    ? "bool"
                           : p->kind == AMPH_INT     ? "int"
                                                     : "number";
        live_buf_puts(&b, i ? ",{\"name\":" : "{\"name\":");
        live_buf_json(&b, p->name);
        live_buf_puts(&b, ",\"group\":");
        live_buf_json(&b, group);
        live_buf_puts(&b, ",\"unit\":");
        live_buf_json(&b, p->unit);
        live_buf_printf(&b, ",\"kind\":\"%s\",\"value\":", kind);
        live_buf_json_num(&b, amph_console_param_get(L->c, p));
        live_buf_puts(&b, ",\"text\":");
        live_buf_json(&b, text);
        live_buf_puts(&b, ",\"default\":");
        live_buf_json_num(&b, p->def);
        live_buf_puts(&b, ",\"min\":");
        live_buf_json_num(&b, p->min);
        live_buf_puts(&b, ",\"max\":");
        live_buf_json_num(&b, p->max);
        live_buf_puts(&b, ",\"typ_lo\":");
        live_buf_json_num(&b, p->typ_hi > p->typ_lo ? p->typ_lo : NAN);
        live_buf_puts(&b, ",\"typ_hi\":");
        live_buf_json_num(&b, p->typ_hi > p->typ_lo ? p->typ_hi : NAN);
        live_buf_puts(&b, ",\"doc\":");
        live_buf_json(&b, p->doc);
        live_buf_printf(&b, ",\"rebuild\":%s,\"choices\":[", p->rebuild ? "true" : "false");
        for (const char *q = p->choices; q && *q;) {
            size_t k = strcspn(q, "|");
            char word[64];
            snprintf(word, sizeof word, "%.*s", (int)k, q);
            live_buf_puts(&b, q == p->choices ? "" : ",");
            live_buf_json(&b, word);
            q += k;
            if (*q == '|') q++;
        }
        live_buf_puts(&b, "]}");
    }
    live_buf_puts(&b, "]}");
    return live_buf_take(&b);
}

static char *error_json(const char *msg) {
    live_buf b;
    live_buf_init(&b, 1u << 16);
    live_buf_puts(&b, "{\"ok\":false,\"err\":");
    live_buf_json(&b, msg);
    live_buf_puts(&b, "}");
    return live_buf_take(&b);
}

static char *foot_json(amph_live *L, int foot) {
    const amph_spec *m = amph_console_spec(L->c);
    amph_outline o;
    amph_err e = {{0}};
    if (amph_spec_foot_outline(m, foot, &o, &e) != 0) return error_json(e.msg);
    const amph_param *p = amph_console_param_find(L->c, foot ? "foot.hind.shape" : "foot.front.shape");
    char text[AMPH_FOOT_FILE_MAX + 16] = "";
    if (p) (void)amph_console_param_text(L->c, p, 0, text, sizeof text);
    live_buf b;
    live_buf_init(&b, 1u << 20);
    live_buf_printf(&b, "{\"ok\":true,\"foot\":\"%s\",\"shape\":\"%s\",\"text\":", foot ? "hind" : "front",
                    amph_foot_shape_name(m->foot[foot].shape));
    live_buf_json(&b, text);
    live_buf_puts(&b, ",\"vertices\":[");
    for (int k = 0; k < o.n; k++)
        live_buf_printf(&b, "%s[%.4f,%.4f]", k ? "," : "", o.p[k][0] * 1e3, o.p[k][1] * 1e3);
    live_buf_puts(&b, "]}");
    return live_buf_take(&b);
}

/* An outline in .foot text set on one foot or both, as the page's command
   `set foot.X.shape "x y, x y, ..."` (checked there, and logged). */
static char *foot_set(amph_live *L, const char *text, int foot) {
    live_buf in;
    live_buf_init(&in, AMPH_FOOT_FILE_MAX);
    int vertices = 0;
    for (const char *q = text; *q;) {
        size_t k = strcspn(q, "\n");
        char line[256];
        snprintf(line, sizeof line, "%.*s", (int)(k < sizeof line ? k : sizeof line - 1), q);
        char *hash = strchr(line, '#');
        if (hash) *hash = '\0';
        for (char *ch = line; *ch; ch++)
            if (*ch == ',' || *ch == '\r' || *ch == '\t' || *ch == '"' || *ch == ';') *ch = ' ';
        char *s = line;
        while (*s == ' ') s++;
        size_t len = strlen(s);
        while (len && s[len - 1] == ' ') s[--len] = '\0';
        if (len) {
            live_buf_puts(&in, vertices ? ", " : "");
            live_buf_puts(&in, s);
            vertices++;
        }
        q += k;
        if (*q) q++;
    }
    if (in.failed) {
        live_buf_free(&in);
        return error_json("the outline is too long for the page (draw fewer vertices or use a .foot file)");
    }
    if (vertices < 3 || !in.s || !strchr(in.s, ',')) {
        live_buf_free(&in);
        return error_json("an outline needs at least 3 vertices, one 'x y' line each (mm)");
    }
    char *cmd = malloc(in.n + 64);
    if (!cmd) {
        live_buf_free(&in);
        return error_json("out of memory");
    }
    sprintf(cmd, "set %s \"%s\"", foot < 0 ? "foot.shape" : foot ? "foot.hind.shape" : "foot.front.shape", in.s);
    live_buf_free(&in);
    int ok;
    char *body = page_exec(L, cmd, &ok);
    free(cmd);
    return body;
}

/* ---------------------------------------------------------------- the world's thread */

static void run_job(amph_live *L, live_job *j) {
    int ok = 0;
    if (j->kind == JOB_FORWARD || j->kind == LIVE_JOB_CMD || j->kind == LIVE_JOB_FOOT_SET)
        set_job(L, j->kind == LIVE_JOB_FOOT_SET ? "foot outline" : j->text,
                j->kind == JOB_FORWARD ? (j->where ? j->where : "repl") : "page");
    switch (j->kind) {
    case JOB_FORWARD:
        j->rc = amph_console_exec_forwarded(L->c, j->text, j->where ? j->where : "repl");
        break;
    case LIVE_JOB_CMD: j->body = page_exec(L, j->text, &ok); break;
    case LIVE_JOB_PARAMS: j->body = params_json(L); break;
    case LIVE_JOB_FOOT_GET: j->body = foot_json(L, j->foot); break;
    case LIVE_JOB_FOOT_SET: j->body = foot_set(L, j->text, j->foot); break;
    case LIVE_JOB_SCRIPT: {
        live_buf b;
        live_buf_init(&b, LOG_LIMIT + 4096);
        live_buf_add(&b, L->log.s ? L->log.s : "", L->log.n);
        if (L->log.failed) live_buf_puts(&b, "# (the log grew past its limit: commands after this are missing)\n");
        j->body = live_buf_take(&b);
        break;
    }
    }
    set_job(L, NULL, NULL);
    j->status = 200;
}

static void publish_state(amph_live *L, const amph_scene *sc, double sim_rate) {
    const amph_view *v = amph_console_view(L->c);
    pthread_mutex_lock(&L->mu);
    if (sc) {
        L->t = sc->time;
        L->omega = sc->omega;
        L->speed_bl = sc->speed_bl;
    }
    if (sim_rate >= 0.0) L->sim_rate = sim_rate;
    L->rate = v->live_rate;
    L->paused_pub = L->paused;
    L->width = v->render_width;
    L->height = v->render_height;
    L->allow_files = v->live_allow_files;
    pthread_mutex_unlock(&L->mu);
}

static void set_error(amph_live *L, const char *msg) {
    pthread_mutex_lock(&L->mu);
    snprintf(L->error, sizeof L->error, "%s", msg);
    pthread_mutex_unlock(&L->mu);
}

static void timed_wait(amph_live *L, double s) {
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    long ns = ts.tv_nsec + (long)(s * 1e9);
    ts.tv_sec += ns / 1000000000L;
    ts.tv_nsec = ns % 1000000000L;
    pthread_cond_timedwait(&L->work_cv, &L->mu, &ts);
}

static void *world_main(void *arg) {
    amph_live *L = arg;
    t_world = L;
    amph_film *film = amph_console_module_ctx(L->c, "film");
    double wall_base = amph_clock_seconds(), sim_base = 0.0;
    int rebase = 1;
    double next_frame = wall_base;
    double rate_wall = wall_base, rate_sim = -1.0;
    pthread_mutex_lock(&L->mu);
    /* the thread that started live mode owns the console until the text
       that started it is done (live_release) */
    while (L->hold && !L->stop) pthread_cond_wait(&L->work_cv, &L->mu);
    wall_base = next_frame = rate_wall = amph_clock_seconds();
    for (;;) {
        /* the commands first, each between two steps */
        while (L->head) {
            live_job *j = L->head;
            L->head = j->next;
            if (!L->head) L->tail = NULL;
            L->njobs--;
            pthread_mutex_unlock(&L->mu);
            /* a command (and the script, which must hold the time so far)
               comes between two runs; a look at the parameters or a foot
               does not */
            const int reads = j->kind == LIVE_JOB_PARAMS || j->kind == LIVE_JOB_FOOT_GET;
            if (!reads) end_segment(L);
            run_job(L, j);
            if (!reads) rebase = 1;
            pthread_mutex_lock(&L->mu);
            j->done = 1;
            if (--j->refs == 0) {
                free(j->text);
                free(j->body);
                free(j);
            }
            pthread_cond_broadcast(&L->done_cv);
        }
        if (L->stop) break;
        pthread_mutex_unlock(&L->mu);

        amph_err err = {{0}};
        amph_sim *s = amph_console_world(L->c, &err);
        const amph_view *v = amph_console_view(L->c);
        const double now = amph_clock_seconds();
        if (!s) {
            set_error(L, err.msg);
            L->paused = 1;
        }
        if (s && rebase) {
            wall_base = now;
            sim_base = amph_sim_time(s);
            rebase = 0;
        }
        if (s && !L->paused) {
            const double dt = amph_sim_model(s)->opt.dt;
            const double target = sim_base + (now - wall_base) * v->live_rate;
            long n = (long)floor((target - amph_sim_time(s)) / dt + 1e-6);
            const long most = (long)ceil(MAX_BURST_S * v->live_rate / dt);
            if (n > most) { /* behind: step what one pass may, and let the clock go */
                n = most;
                rebase = 1;
            }
            if (n > 0) {
                int rc = L->seg_open ? 0 : begin_segment(L, &err);
                if (rc == 0) {
                    const double t0 = amph_sim_time(s);
                    rc = amph_console_run_steps(L->c, n, &err);
                    L->seg_steps += (long)floor((amph_sim_time(s) - t0) / dt + 0.5);
                }
                if (rc != 0) {
                    if (L->seg_open) {
                        L->seg_open = 0;
                        if (L->seg_steps > 0) log_line(L, "run %.12g", (double)L->seg_steps * L->seg_dt);
                        log_line(L, "# the run failed here: %s", err.msg);
                        (void)amph_console_run_close(L->c, -1);
                    }
                    char msg[600];
                    snprintf(msg, sizeof msg, "live: %s; paused (change what made it fail, then resume)", err.msg);
                    fprintf(amph_console_errout(L->c), "%s\n", msg);
                    fflush(amph_console_errout(L->c));
                    set_error(L, msg);
                    L->paused = 1;
                }
            }
        }
        /* a frame for the page at live.fps of wall time */
        if (now >= next_frame) {
            /* the world as it is, or, while a change keeps it from being
               built, the last one: the page keeps its picture and shows why */
            const amph_sim *fs = amph_console_world(L->c, &err);
            if (!fs) fs = amph_console_sim(L->c);
            double sim_rate = -1.0;
            if (fs) {
                if (film) amph_film_fill(film, fs, v, L->frames.back);
                if (rate_sim < 0.0) {
                    rate_sim = amph_sim_time(fs);
                    rate_wall = now;
                } else if (now - rate_wall >= 1.0) {
                    sim_rate = (amph_sim_time(fs) - rate_sim) / (now - rate_wall);
                    if (sim_rate < 0.0) sim_rate = 0.0; /* rebuilt: time began again */
                    rate_sim = amph_sim_time(fs);
                    rate_wall = now;
                }
                publish_state(L, L->frames.back, sim_rate);
                if (film) live_frames_submit(&L->frames, v);
            }
            next_frame += 1.0 / v->live_fps;
            if (next_frame < now) next_frame = now + 1.0 / v->live_fps;
        }
        pthread_mutex_lock(&L->mu);
        if (!L->head && !L->stop) {
            double wait = next_frame - amph_clock_seconds();
            if (!L->paused && wait > 0.004) wait = 0.004;
            if (wait > 0.0) timed_wait(L, wait);
        }
    }
    pthread_mutex_unlock(&L->mu);
    end_segment(L);
    if (film) {
        amph_err e;
        (void)amph_film_release_gl(film, &e); /* the console's thread films again */
    }
    pthread_mutex_lock(&L->mu);
    L->ended = 1;
    pthread_cond_broadcast(&L->done_cv);
    pthread_mutex_unlock(&L->mu);
    return NULL;
}

/* Queues a job; waits for it (forever when wait_s < 0). An HTTP status. */
static int submit(amph_live *L, live_job *j, double wait_s) {
    pthread_mutex_lock(&L->mu);
    if (L->stop || L->ended) {
        pthread_mutex_unlock(&L->mu);
        return 503;
    }
    if (L->njobs >= MAX_JOBS) {
        pthread_mutex_unlock(&L->mu);
        return 429;
    }
    j->refs = 2;
    j->next = NULL;
    if (L->tail)
        L->tail->next = j;
    else
        L->head = j;
    L->tail = j;
    L->njobs++;
    pthread_cond_signal(&L->work_cv);
    struct timespec ts;
    if (wait_s >= 0.0) {
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_sec += (time_t)wait_s;
    }
    int timed_out = 0;
    while (!j->done && !L->ended && !timed_out)
        if (wait_s < 0.0)
            pthread_cond_wait(&L->done_cv, &L->mu);
        else
            timed_out = pthread_cond_timedwait(&L->done_cv, &L->mu, &ts) == ETIMEDOUT;
    int status = j->done ? 200 : timed_out ? 504 : 503;
    pthread_mutex_unlock(&L->mu);
    return status;
}

/* Drops the sender's reference to a queued job (refs 0: never queued). */
static void job_drop(amph_live *L, live_job *j) {
    pthread_mutex_lock(&L->mu);
    int last = j->refs == 0 || --j->refs == 0;
    pthread_mutex_unlock(&L->mu);
    if (last) {
        free(j->text);
        free(j->body);
        free(j);
    }
}

int live_run_job(amph_live *L, live_job_kind kind, const char *text, int foot, char **body) {
    *body = NULL;
    live_job *j = calloc(1, sizeof *j);
    if (!j || (text && !(j->text = strdup(text)))) {
        free(j);
        *body = error_json("out of memory");
        return 500;
    }
    j->kind = (int)kind;
    j->foot = foot;
    int status = submit(L, j, JOB_WAIT_S);
    if (status == 200) {
        *body = j->body;
        j->body = NULL;
    } else {
        *body = error_json(status == 429   ? "too many commands waiting: try again"
                           : status == 504 ? "the command is still running (its answer is lost; it goes on)"
                                           : "live mode is stopping");
    }
    job_drop(L, j);
    return status;
}

/* 1 for a text that is one `live` command (live stop, live wait, ...): it
   runs on the thread that gave it, which is the one that may stop the
   world's. */
static int live_control_line(const char *text) {
    while (*text == ' ' || *text == '\t') text++;
    if (strncmp(text, "live", 4) != 0 || (text[4] && text[4] != ' ' && text[4] != '\t' && text[4] != '\n')) return 0;
    const char *end = text + strcspn(text, ";\n");
    return *end == '\0' || (*end == '\n' && end[1 + strspn(end + 1, " \t\n")] == '\0');
}

/* Every text given while live mode runs, from any thread but the world's,
   is queued whole to the world's thread (Quake's Cbuf_AddText) and run
   there with the caller's streams and permissions, the caller waiting: the
   thread decides, at the entry, never what the console is doing. */
static int forward(void *ctx, const char *text, const char *where, int *rc) {
    amph_live *L = ctx;
    if (t_world == L) return 0;
    pthread_mutex_lock(&L->mu);
    const int hold = L->hold;
    pthread_mutex_unlock(&L->mu);
    if (hold || live_control_line(text)) return 0;
    live_job *j = calloc(1, sizeof *j);
    if (!j || !(j->text = strdup(text))) {
        free(j);
        fprintf(L->home_err, "%s: out of memory\n", where);
        *rc = -1;
        return 1;
    }
    j->kind = JOB_FORWARD;
    j->where = where;
    int status = submit(L, j, -1.0);
    if (status == 200) *rc = j->rc;
    job_drop(L, j);
    /* a full queue: refused, never run here beside the world's thread.
       Once that thread has ended (503) nothing else touches the console,
       and the text runs here */
    if (status == 503) return 0;
    if (status != 200) {
        fprintf(L->home_err, "%s: not run: the world's thread has too many commands waiting (from the page); try "
                             "again\n", where);
        *rc = -1;
    }
    return 1;
}

/* The idle hook: the text that started live mode is done; the world's
   thread takes the console from here. */
static void live_release(void *ctx) {
    amph_live *L = ctx;
    pthread_mutex_lock(&L->mu);
    L->hold = 0;
    pthread_cond_broadcast(&L->work_cv);
    pthread_mutex_unlock(&L->mu);
}

/* ---------------------------------------------------------------- start, stop */

static int make_token(char *out) {
    unsigned char raw[16];
    size_t got = 0;
    while (got < sizeof raw) {
        ssize_t n = getrandom(raw + got, sizeof raw - got, 0);
        if (n < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        got += (size_t)n;
    }
    for (size_t i = 0; i < sizeof raw; i++) sprintf(out + 2 * i, "%02x", raw[i]);
    return 0;
}

static void live_stop(amph_live *L) {
    if (!L->running) return;
    pthread_mutex_lock(&L->mu);
    L->stop = 1;
    pthread_cond_broadcast(&L->work_cv);
    pthread_mutex_unlock(&L->mu);
    /* the thread runs every job queued before it ends; later ones are refused */
    pthread_join(L->th, NULL);
    live_frames_wake(&L->frames);
    live_http_stop(L->http);
    L->http = NULL;
    live_frames_stop(&L->frames);
    pthread_cond_destroy(&L->work_cv);
    pthread_cond_destroy(&L->done_cv);
    pthread_mutex_destroy(&L->mu);
    amph_console_set_forward(L->c, NULL, NULL);
    amph_console_set_idle(L->c, NULL, NULL);
    amph_console_set_command_hooks(L->c, NULL, NULL, NULL);
    amph_console_set_progress(L->c, L->saved_progress, L->saved_every);
    L->running = 0;
}

static int live_start(amph_live *L, int port, const char *addr, const char *host, const char *dir, amph_err *err) {
    if (L->running) return amph_errf(err, "live mode is already running (live stop first)");
    amph_console *c = L->c;
    amph_film *film = amph_console_module_ctx(c, "film");
    if (!film) return amph_errf(err, "live mode needs the film module");
    amph_sim *s = amph_console_world(c, err);
    if (!s) return -1;
    if (make_token(L->token) != 0) return amph_errf(err, "cannot make a token: %s", strerror(errno));
    snprintf(L->dir, sizeof L->dir, "%s", dir);
    snprintf(L->addr, sizeof L->addr, "%s", addr);
    pthread_mutex_init(&L->mu, NULL);
    pthread_cond_init(&L->work_cv, NULL);
    pthread_cond_init(&L->done_cv, NULL);
    /* the log begins with what made the world as it is now */
    live_buf_free(&L->log);
    live_buf_init(&L->log, LOG_LIMIT);
    L->log_lines = 0;
    L->error[0] = '\0';
    char *recipe = malloc(1u << 16);
    if (!recipe) {
        amph_errf(err, "out of memory");
        goto fail;
    }
    log_line(L, "# amphibox live session: replayed as a script, this makes the same world again");
    if (amph_console_recipe_text(c, recipe, 1u << 16) == 0) {
        if (recipe[0]) log_line(L, "%s", recipe);
    } else {
        log_line(L, "# (what came before live start is longer than the console's record keeps)");
    }
    free(recipe);
    if (amph_film_release_gl(film, err) != 0) goto fail;
    if (live_frames_start(&L->frames, amph_console_view(c), err) != 0) goto fail;
    L->stop = L->ended = 0;
    L->paused = 0;
    L->clients = 0;
    L->saved_progress = amph_console_progress(c, &L->saved_every);
    publish_state(L, NULL, 0.0);
    if (live_http_start(&L->http, L, addr, host, port, err) != 0) {
        live_frames_stop(&L->frames);
        goto fail;
    }
    amph_console_set_command_hooks(c, page_guard, command_done, L);
    amph_console_set_forward(c, forward, L);
    amph_console_set_progress(c, AMPH_PROGRESS_OFF, 0.0);
    L->hold = 1;
    L->home_err = amph_console_errout(c);
    amph_console_set_idle(c, live_release, L);
    if (pthread_create(&L->th, NULL, world_main, L) != 0) {
        int e = errno;
        live_http_stop(L->http);
        L->http = NULL;
        live_frames_stop(&L->frames);
        amph_console_set_idle(c, NULL, NULL);
        amph_console_set_forward(c, NULL, NULL);
        amph_console_set_command_hooks(c, NULL, NULL, NULL);
        amph_console_set_progress(c, L->saved_progress, L->saved_every);
        amph_errf(err, "cannot start the world's thread: %s", strerror(e));
        goto fail;
    }
    L->running = 1;
    const char *shown = strcmp(addr, "0.0.0.0") ? addr : "127.0.0.1";
    fprintf(amph_console_out(c), "live: http://%s:%d/?token=%s\n", shown, live_http_port(L->http), L->token);
    fflush(amph_console_out(c));
    return 0;
fail:
    pthread_cond_destroy(&L->work_cv);
    pthread_cond_destroy(&L->done_cv);
    pthread_mutex_destroy(&L->mu);
    return -1;
}

/* ---------------------------------------------------------------- commands */

static int cmd_live(amph_console *c, int argc, char **argv, amph_err *err) {
    amph_live *L = live_of(c);
    const char *sub = argv[1];
    if (t_world == L && strcmp(sub, "status") != 0)
        return amph_errf(err, "'live %s' goes on a line of its own at the console (this line ran on the world's "
                              "thread)", sub);
    if (!strcmp(sub, "start")) {
        int port = 8000;
        const char *addr = "127.0.0.1", *dir = "live-out", *host = "";
        int i = 2;
        if (i < argc && strcmp(argv[i], "bind") && strcmp(argv[i], "dir")) {
            char *end;
            long p = strtol(argv[i], &end, 10);
            if (end == argv[i] || *end || p < 0 || p > 65535)
                return amph_errf(err, "PORT must be 0 (any free port) to 65535, got '%s'", argv[i]);
            port = (int)p;
            i++;
        }
        for (; i < argc; i += 2) {
            if (i + 1 >= argc)
                return amph_errf(err, "'%s' needs a value (live start [PORT] [bind ADDR] [host NAME] [dir DIR])", argv[i]);
            if (!strcmp(argv[i], "bind"))
                addr = argv[i + 1];
            else if (!strcmp(argv[i], "host"))
                host = argv[i + 1];
            else if (!strcmp(argv[i], "dir"))
                dir = argv[i + 1];
            else
                return amph_errf(err, "unknown option '%s' (live start [PORT] [bind ADDR] [host NAME] [dir DIR])", argv[i]);
        }
        if (strlen(host) > 200 || strpbrk(host, " :/\\@"))
            return amph_errf(err, "host: give a plain host name (no port), got '%s'", host);
        if (!dir[0]) return amph_errf(err, "dir: give a folder name");
        return live_start(L, port, addr, host, dir, err);
    }
    if (argc != 2) return amph_errf(err, "'live %s' takes no more arguments", sub);
    if (!strcmp(sub, "stop")) {
        if (!L->running) return amph_errf(err, "live mode is not running");
        live_stop(L);
        fprintf(amph_console_out(c), "live: stopped\n");
        return 0;
    }
    if (!strcmp(sub, "status")) {
        if (!L->running) {
            fprintf(amph_console_out(c), "live: not running\n");
            return 0;
        }
        live_buf b;
        live_buf_init(&b, 1u << 16);
        live_state_json(L, &b);
        fprintf(amph_console_out(c), "live: http://%s:%d/?token=%s\nlive: %s\n",
                strcmp(L->addr, "0.0.0.0") ? L->addr : "127.0.0.1", live_http_port(L->http), L->token,
                b.s ? b.s : "");
        live_buf_free(&b);
        return 0;
    }
    if (!strcmp(sub, "wait")) {
        if (!L->running) return amph_errf(err, "live mode is not running");
        live_release(L); /* this thread only waits from here: the world's takes the console */
        /* Ctrl-C stops the command running in the world, if one is; with
           none, it ends the wait (the page's Stop never does) */
        amph_console_waiting(c, 1);
        const unsigned seen = amph_console_interrupts(c);
        pthread_mutex_lock(&L->mu);
        while (!L->ended && amph_console_interrupts(c) == seen) {
            struct timespec ts;
            clock_gettime(CLOCK_REALTIME, &ts);
            ts.tv_nsec += 100000000L;
            if (ts.tv_nsec >= 1000000000L) {
                ts.tv_sec++;
                ts.tv_nsec -= 1000000000L;
            }
            pthread_cond_timedwait(&L->done_cv, &L->mu, &ts);
        }
        pthread_mutex_unlock(&L->mu);
        amph_console_waiting(c, 0);
        live_stop(L);
        fprintf(amph_console_out(c), "live: stopped\n");
        return 0;
    }
    return amph_errf(err, "unknown subcommand '%s' (start, stop, status, wait)", sub);
}

static int cmd_pause(amph_console *c, int argc, char **argv, amph_err *err) {
    amph_live *L = live_of(c);
    if (!L->running || t_world != L) return amph_errf(err, "live mode is not running (live start first)");
    L->paused = !strcmp(argv[0], "pause");
    if (!L->paused) set_error(L, "");
    publish_state(L, NULL, -1.0);
    fprintf(amph_console_out(c), "live: %s\n", L->paused ? "paused" : "running");
    return 0;
}

static const amph_command k_live_cmds[] = {
    {"live", "start [PORT] [bind ADDR] [host NAME] [dir DIR] | stop | status | wait",
     "run the world in real time and serve a page that shows and steers it (see the user guide)", 1, 8, AMPH_ARG_NONE,
     cmd_live, AMPH_CMD_CONSOLE},
    {"pause", "", "live mode: hold the world (commands still run; step N moves it)", 0, 0, AMPH_ARG_NONE, cmd_pause, AMPH_CMD_PAGE},
    {"resume", "", "live mode: let the world run again in real time", 0, 0, AMPH_ARG_NONE, cmd_pause, AMPH_CMD_PAGE},
};

static void live_destroy(void *ctx) {
    amph_live *L = ctx;
    live_stop(L);
    live_buf_free(&L->log);
    free(L);
}

static int live_finish(void *ctx, amph_console *c, amph_err *err) {
    live_stop(ctx);
    return 0;
}

int amph_live_register(amph_console *c, amph_err *err) {
    amph_live *L = calloc(1, sizeof *L);
    if (!L) return amph_errf(err, "out of memory");
    L->c = c;
    amph_console_module m = {0};
    m.name = "live";
    m.ctx = L;
    m.finish = live_finish;
    m.destroy = live_destroy;
    if (amph_console_add_module(c, &m, err) != 0) {
        free(L);
        return -1;
    }
    return amph_console_add_commands(c, k_live_cmds, sizeof k_live_cmds / sizeof k_live_cmds[0], err);
}
