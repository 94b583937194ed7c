// SPDX-License-Identifier: MIT
// amphibox — the console instance: running text, sourcing files, the spec
// and the view, the compiled model, the lazily built world, the last run's
// trace, and the registries of commands and modules.
#include "console.h"
#include "csv.h"
#include "file_sink.h"

#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "lexer.h"
#include "trace_cmd.h"

/// Largest script `source` reads, bytes.
#define MAX_SCRIPT_BYTES (64u << 20)

/// One text being run: where it comes from, and the directory of its file.
typedef struct frame {
    const char *where;
    char *dir;      ///< directory of the script (NULL for -c and repl)
    int show_line;  ///< 1: error lines name the line
} frame;

struct amph_console {
    FILE *out, *errout;
    FILE *data;           ///< where data given no file goes (NULL: out)
    amph_spec spec;      ///< the spec
    amph_view view;       ///< view settings (never seen by the physics)
    amph_model cm;        ///< compiled from the spec when cm_ok and !cm_stale
    int cm_ok, cm_stale;
    amph_sim *sim;
    amph_meter *meter;    ///< the last run's samples, measured as it goes
    double run_t0;        ///< s, world time at the start of the last run
    double run_settle;    ///< s, metrics.settle when it started
    int have_run;         ///< 1 once a run has fed the meter
    int rebuild;          ///< 1: rebuild the world before its next use
    char rebuild_why[160];///< what marked it, for the "world rebuilt" line
    double max_sim_seconds;
    const char *max_sim_why;   ///< where the limit comes from, for its message (NULL: "this console's limit")
    amph_confirm_fn confirm;
    void *confirm_ctx;
    /* how the world got where it is: the sets and runs since it was built,
       replayable (amph_console_provenance) */
    char recipe[8192];
    size_t recipe_len;
    int recipe_ok;         ///< 0: too long to keep
    unsigned recipe_epoch; ///< how many times the record began again (a world built)
    amph_spec recipe_spec; ///< the spec as of the recipe's last set
    amph_view recipe_view;   ///< the view as of the recipe's last set
    int writes_allowed;   ///< 1: commands may write files
    int quit;
    atomic_int stop;      ///< a stop was asked for the text running (amph_console_request_stop)
    atomic_int busy;      ///< texts given at the top now running, less those that only wait
    atomic_uint interrupts; ///< Ctrl-C at the console that found nothing to stop
    int progress;                 ///< amph_progress_mode
    double progress_every;        ///< s of wall time between two reports
    struct {
        double wall0, last, sim0, total; ///< wall start, last report; sim time at the start, length
        unsigned steps;
        int shown;                ///< a tty line is showing
    } run_progress;
    int depth;
    frame frames[AMPH_CONSOLE_MAX_DEPTH];
    const amph_command *cmds[AMPH_CONSOLE_MAX_COMMANDS];
    size_t ncmds;
    amph_console_module mods[AMPH_CONSOLE_MAX_MODULES];
    size_t nmods;
    /* live mode: commands from other threads, a guard and a log of commands */
    amph_forward_fn forward;
    void *forward_ctx;
    amph_idle_fn idle;    ///< called when a top-level text is done (depth back to 0)
    void *idle_ctx;
    amph_command_guard_fn guard;
    amph_command_done_fn done;
    void *hook_ctx;
    char file_root[1024];  ///< "" none: outputs anywhere; else relative paths under it only
    char redirect[4096];  ///< "" none; else the one file every output goes to (amph_console_redirect_outputs)
    char redirected[4096];///< the path the first output asked for, "" before it
    /* the run in progress (amph_console_run_open .. _close) */
    int run_open;
    size_t run_begun;     ///< modules whose run_begin ran
    int run_planned;      ///< 1: of a known length (progress, Ctrl-C); 0: open-ended
    int top_depth;        ///< the depth of commands given at the top (1; deeper for forwarded ones)
};

/* ---------------------------------------------------------------- life */

amph_console *amph_console_create(FILE *out, FILE *errout) {
    amph_console *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->out = out ? out : stdout;
    c->errout = errout ? errout : stderr;
    amph_spec_default(&c->spec);
    amph_view_default(&c->view);
    c->cm_stale = 1;
    c->max_sim_seconds = INFINITY;
    c->writes_allowed = 1;
    c->top_depth = 1;
    amph_err err;
    if (!(c->meter = amph_meter_create(&err)) || amph_console_core_register(c, &err) != 0 || amph_sweep_register(c, &err) != 0 ||
        amph_trace_cmd_register(c, &err) != 0) {
        amph_console_destroy(c);
        return NULL;
    }
    return c;
}

void amph_console_destroy(amph_console *c) {
    if (!c) return;
    for (size_t i = c->nmods; i-- > 0;)
        if (c->mods[i].destroy) c->mods[i].destroy(c->mods[i].ctx);
    amph_sim_destroy(c->sim);
    amph_meter_destroy(c->meter);
    free(c);
}

FILE *amph_console_out(const amph_console *c) { return c->out; }

FILE *amph_console_data_out(const amph_console *c) { return c->data ? c->data : c->out; }

void amph_console_set_data_out(amph_console *c, FILE *data) { c->data = data; }

void amph_console_set_streams(amph_console *c, FILE *out, FILE *errout) {
    c->out = out ? out : stdout;
    c->errout = errout ? errout : stderr;
}

void amph_console_set_idle(amph_console *c, amph_idle_fn fn, void *ctx) {
    c->idle = fn;
    c->idle_ctx = ctx;
}

void amph_console_set_forward(amph_console *c, amph_forward_fn fn, void *ctx) {
    c->forward = fn;
    c->forward_ctx = ctx;
}

void amph_console_set_command_hooks(amph_console *c, amph_command_guard_fn guard, amph_command_done_fn done,
                                    void *ctx) {
    c->guard = guard;
    c->done = done;
    c->hook_ctx = ctx;
}

void amph_console_set_file_root(amph_console *c, const char *dir) {
    snprintf(c->file_root, sizeof c->file_root, "%s", dir ? dir : "");
    /* and every file the outputs open on this thread is opened beneath it */
    amph_file_sink_confine(dir && dir[0] ? dir : NULL);
}

void amph_console_redirect_outputs(amph_console *c, const char *target) {
    snprintf(c->redirect, sizeof c->redirect, "%s", target ? target : "");
    c->redirected[0] = '\0';
}

int amph_console_redirecting(const amph_console *c) { return c->redirect[0] != '\0'; }

int amph_console_output_path(amph_console *c, const char *path, char *buf, size_t cap, amph_err *err) {
    if (!c->writes_allowed) return amph_errf(err, "writing files is turned off in this console");
    if (c->redirect[0]) {
        /* one output, whatever it was called */
        if (c->redirected[0] && strcmp(c->redirected, path) != 0)
            return amph_errf(err, "'%s' would be a second output file (the first was '%s'): only one is written here",
                             path, c->redirected);
        snprintf(c->redirected, sizeof c->redirected, "%s", path);
        if (snprintf(buf, cap, "%s", c->redirect) >= (int)cap) return amph_errf(err, "the file name is too long");
        return 0;
    }
    if (!c->file_root[0] || strcmp(path, "-") == 0) {
        if (snprintf(buf, cap, "%s", path) >= (int)cap) return amph_errf(err, "the file name is too long");
        return 0;
    }
    /* under the root only: relative, no ".." component */
    if (path[0] == '/' || path[0] == '\0')
        return amph_errf(err, "'%s': files go under %s/ here: give a relative name", path, c->file_root);
    for (const char *q = path; *q;) {
        size_t n = strcspn(q, "/");
        if (n == 2 && q[0] == '.' && q[1] == '.')
            return amph_errf(err, "'%s': files go under %s/ here: '..' is not allowed", path, c->file_root);
        q += n;
        while (*q == '/') q++;
    }
    if (mkdir(c->file_root, 0777) != 0 && errno != EEXIST)
        return amph_errf(err, "cannot make the output folder '%s': %s", c->file_root, strerror(errno));
    /* and no symbolic link on the way, which would lead out of the root:
       each component that exists is looked at itself (not followed) */
    int dfd = open(c->file_root, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) return amph_errf(err, "cannot open the output folder '%s': %s", c->file_root, strerror(errno));
    for (const char *q = path; *q && dfd >= 0;) {
        size_t n = strcspn(q, "/");
        char comp[256];
        if (n >= sizeof comp) {
            close(dfd);
            return amph_errf(err, "'%s': a part of the name is too long", path);
        }
        memcpy(comp, q, n), comp[n] = '\0';
        q += n;
        while (*q == '/') q++;
        if (n == 0 || (n == 1 && comp[0] == '.')) continue;
        struct stat st;
        if (fstatat(dfd, comp, &st, AT_SYMLINK_NOFOLLOW) != 0) break; /* missing from here: made, or an error, later */
        if (S_ISLNK(st.st_mode)) {
            close(dfd);
            return amph_errf(err, "'%s': '%s' is a symbolic link: files go under %s/ here, and links are not followed",
                             path, comp, c->file_root);
        }
        if (!*q) break; /* the file itself: not a link */
        int next = openat(dfd, comp, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        close(dfd);
        dfd = next;
    }
    if (dfd >= 0) close(dfd);
    if (snprintf(buf, cap, "%s/%s", c->file_root, path) >= (int)cap) return amph_errf(err, "the file name is too long");
    return 0;
}
FILE *amph_console_errout(const amph_console *c) { return c->errout; }

void amph_console_set_max_sim_seconds(amph_console *c, double seconds) { c->max_sim_seconds = seconds; }

void amph_console_set_max_sim_why(amph_console *c, const char *why) { c->max_sim_why = why; }

const char *amph_console_max_sim_why(const amph_console *c) {
    return c->max_sim_why ? c->max_sim_why : "this console's limit";
}

void amph_console_set_confirm(amph_console *c, amph_confirm_fn fn, void *ctx) {
    c->confirm = fn;
    c->confirm_ctx = ctx;
}

int amph_console_can_confirm(const amph_console *c) { return c->confirm != NULL; }

int amph_console_confirm(amph_console *c, const char *question) {
    return c->confirm ? c->confirm(c->confirm_ctx, question) : 1;
}
double amph_console_max_sim_seconds(const amph_console *c) { return c->max_sim_seconds; }

int amph_console_check_sim(const amph_console *c, double seconds, const char *what, amph_err *err) {
    if (!(seconds > c->max_sim_seconds)) return 0;
    return amph_errf(err, "%s are %g s of simulation, more than %s of %g s", what, seconds, amph_console_max_sim_why(c),
                     c->max_sim_seconds);
}

void amph_console_allow_writes(amph_console *c, int allowed) { c->writes_allowed = allowed != 0; }
int amph_console_writes_allowed(const amph_console *c) { return c->writes_allowed; }

int amph_console_quit_requested(const amph_console *c) { return c->quit; }

int amph_console_request_stop(amph_console *c) {
    if (atomic_load(&c->busy) <= 0) return 0;
    atomic_store(&c->stop, 1);
    return 1;
}

void amph_console_waiting(amph_console *c, int on) { atomic_fetch_add(&c->busy, on ? -1 : 1); }

void amph_console_note_interrupt(amph_console *c) { atomic_fetch_add(&c->interrupts, 1u); }

unsigned amph_console_interrupts(const amph_console *c) { return atomic_load(&((amph_console *)c)->interrupts); }

void amph_console_set_progress(amph_console *c, int mode, double interval) {
    c->progress = mode;
    c->progress_every = interval > 0.0 ? interval : 5.0;
}

int amph_console_progress(const amph_console *c, double *interval) {
    if (interval) *interval = c->progress_every;
    return c->progress;
}

/* "12.3 s" or "4 min 5 s" for a time left. */
static void format_left(double s, char *buf, size_t n) {
    if (!(s >= 0.0) || !isfinite(s))
        snprintf(buf, n, "?");
    else if (s < 60.0)
        snprintf(buf, n, "%.0f s", ceil(s));
    else
        snprintf(buf, n, "%.0f min %.0f s", floor(s / 60.0), fmod(floor(s), 60.0));
}

/* One progress report of the run in progress, at sim time t. */
static void report_run_progress(amph_console *c, double t, double now) {
    double done = t - c->run_progress.sim0, wall = now - c->run_progress.wall0;
    double rate = wall > 0.0 ? done / wall : 0.0;
    char left[48];
    format_left(rate > 0.0 ? (c->run_progress.total - done) / rate : NAN, left, sizeof left);
    if (c->progress == AMPH_PROGRESS_TTY) {
        fprintf(c->errout, "\rrun: t = %.1f s, %.1f of %.4g s (%.0f %%), %.0fx real time, %s left\033[K", t, done,
                c->run_progress.total, 100.0 * done / c->run_progress.total, rate, left);
        c->run_progress.shown = 1;
    } else {
        fprintf(c->errout, "run: t = %.1f s, %.1f of %.4g s (%.0f %%), %.0fx real time, %s left\n", t, done,
                c->run_progress.total, 100.0 * done / c->run_progress.total, rate, left);
    }
    fflush(c->errout);
}

int amph_console_interrupted(const amph_console *c) { return atomic_load(&((amph_console *)c)->stop) != 0; }

const atomic_int *amph_console_stop_flag(const amph_console *c) { return &c->stop; }
void amph_console_request_quit(amph_console *c) { c->quit = 1; }

/* ---------------------------------------------------------------- registries */

char *amph_command_flags_text(unsigned flags, char *buf, size_t n) {
    static const struct {
        unsigned bit;
        const char *word;
    } k_words[] = {{AMPH_CMD_PAGE, "may run from the live page"}, {AMPH_CMD_CONSOLE, "at the console only"},
                   {AMPH_CMD_READS, "reads files"},      {AMPH_CMD_WRITES, "writes files"},
                   {AMPH_CMD_LONG, "runs long"}, {AMPH_CMD_ASKS, "may ask to go on"}};
    size_t len = 0;
    if (n) buf[0] = '\0';
    for (size_t i = 0; i < sizeof k_words / sizeof k_words[0]; i++)
        if (flags & k_words[i].bit) {
            int w = snprintf(buf + len, len < n ? n - len : 0, "%s%s", len ? ", " : "", k_words[i].word);
            if (w > 0) len += (size_t)w;
            if (len >= n) break;
        }
    return buf;
}

int amph_console_add_commands(amph_console *c, const amph_command *rows, size_t n, amph_err *err) {
    for (size_t i = 0; i < n; i++) {
        const unsigned where = rows[i].flags & (AMPH_CMD_PAGE | AMPH_CMD_CONSOLE);
        if (where != AMPH_CMD_PAGE && where != AMPH_CMD_CONSOLE)
            return amph_errf(err, "command '%s': its row must say where it may run (AMPH_CMD_PAGE or AMPH_CMD_CONSOLE)",
                             rows[i].name);
        if (amph_console_command_find(c, rows[i].name))
            return amph_errf(err, "command '%s' is registered twice", rows[i].name);
        if (c->ncmds == AMPH_CONSOLE_MAX_COMMANDS)
            return amph_errf(err, "more than %d commands", AMPH_CONSOLE_MAX_COMMANDS);
        c->cmds[c->ncmds++] = &rows[i];
    }
    return 0;
}

size_t amph_console_command_count(const amph_console *c) { return c->ncmds; }

const amph_command *amph_console_command_at(const amph_console *c, size_t i) {
    return i < c->ncmds ? c->cmds[i] : NULL;
}

const amph_command *amph_console_command_find(const amph_console *c, const char *name) {
    for (size_t i = 0; i < c->ncmds; i++)
        if (strcmp(c->cmds[i]->name, name) == 0) return c->cmds[i];
    return NULL;
}

int amph_console_add_module(amph_console *c, const amph_console_module *m, amph_err *err) {
    if (c->nmods == AMPH_CONSOLE_MAX_MODULES) return amph_errf(err, "more than %d modules", AMPH_CONSOLE_MAX_MODULES);
    c->mods[c->nmods++] = *m;
    return 0;
}

void *amph_console_module_ctx(const amph_console *c, const char *name) {
    for (size_t i = 0; i < c->nmods; i++)
        if (c->mods[i].name && strcmp(c->mods[i].name, name) == 0) return c->mods[i].ctx;
    return NULL;
}

/* ---------------------------------------------------------------- parameters */

/* Physics rows first (the spec's table), then the view's. */
size_t amph_console_param_count(const amph_console *c) { return amph_param_count() + amph_view_param_count(); }

const amph_param *amph_console_param_at(const amph_console *c, size_t i) {
    if (i < amph_param_count()) return amph_param_at(i);
    i -= amph_param_count();
    return i < amph_view_param_count() ? &amph_view_params()[i] : NULL;
}

const amph_param *amph_console_param_find(const amph_console *c, const char *name) {
    const amph_param *p = amph_param_find(name);
    if (p) return p;
    const amph_param *v = amph_view_params();
    for (size_t i = 0; i < amph_view_param_count(); i++)
        if (strcmp(v[i].name, name) == 0) return &v[i];
    return NULL;
}

int amph_console_param_is_physics(const amph_param *p) {
    return p && amph_param_count() > 0 && p >= amph_param_at(0) && p <= amph_param_at(amph_param_count() - 1);
}

/* The struct a row's offset points into. */
static void *base_of(amph_console *c, const amph_param *p) {
    return amph_console_param_is_physics(p) ? (void *)&c->spec : (void *)&c->view;
}

double amph_console_param_get(const amph_console *c, const amph_param *p) {
    return amph_param_value(base_of((amph_console *)c, p), p);
}

/* ---------------------------------------------------------------- model and world */

const amph_spec *amph_console_spec(const amph_console *c) { return &c->spec; }
const amph_view *amph_console_view(const amph_console *c) { return &c->view; }

void amph_console_restore_view(amph_console *c, const amph_view *saved) { c->view = *saved; }

amph_confirm_fn amph_console_confirm_fn(const amph_console *c, void **ctx) {
    *ctx = c->confirm_ctx;
    return c->confirm;
}

const amph_model *amph_console_model(amph_console *c, amph_err *err) {
    if (c->cm_stale) {
        c->cm_ok = amph_compile(&c->spec, &c->cm, err) == 0;
        c->cm_stale = !c->cm_ok;
        if (!c->cm_ok) return NULL;
    }
    return &c->cm;
}

/// Adds a reason ("foot.r1 changed") to the pending rebuild, once each.
static void mark_rebuild(amph_console *c, const char *why) {
    if (!c->rebuild) c->rebuild_why[0] = '\0';
    c->rebuild = 1;
    char *w = c->rebuild_why;
    size_t len = strlen(w), wl = strlen(why);
    /* already listed? */
    for (const char *s = w; (s = strstr(s, why)) != NULL; s += wl) {
        int starts = s == w || s[-1] == ' ';
        int ends = s[wl] == '\0' || s[wl] == ',';
        if (starts && ends) return;
    }
    if (len >= 4 && strcmp(w + len - 3, "...") == 0) return;
    if (len + wl + 3 < sizeof c->rebuild_why)
        snprintf(w + len, sizeof c->rebuild_why - len, "%s%s", len ? ", " : "", why);
    else if (len + 6 < sizeof c->rebuild_why)
        snprintf(w + len, sizeof c->rebuild_why - len, ", ...");
}

/* A physics row changed: compile again before the next use, and rebuild the
   world if the row says so. */
static void physics_changed(amph_console *c, const amph_param *p, const char *verb) {
    c->cm_stale = 1;
    if (p->rebuild) {
        char why[96];
        snprintf(why, sizeof why, "%s %s", p->name, verb);
        mark_rebuild(c, why);
    }
}

int amph_console_set_param(amph_console *c, const amph_param *p, double value, amph_err *err) {
    if (amph_param_store(base_of(c, p), p, value, err) != 0) return -1;
    if (amph_console_param_is_physics(p)) physics_changed(c, p, "changed");
    return 0;
}

int amph_console_load_foot_file(amph_console *c, const amph_param *p, const char *path, amph_spec *into,
                                amph_err *err) {
    const int foot = amph_param_foot_of(p); /* -1: both */
    if (amph_outline_text_is_inline(path)) {
        amph_outline o;
        if (amph_outline_parse_inline(path, p->name, &o, err) != 0) return -1;
        return amph_spec_set_foot_outline(into, foot, &o, path, err);
    }
    /* a relative path from the script that names it, else from here */
    const char *dir = NULL;
    for (int i = c->depth - 1; i >= 0 && !dir; i--) dir = c->frames[i].dir;
    char name[PATH_MAX];
    if (path[0] != '/' && dir && strcmp(dir, ".") != 0)
        snprintf(name, sizeof name, "%s/%s", dir, path);
    else
        snprintf(name, sizeof name, "%s", path);
    char shown[PATH_MAX];
    amph_err why = {{0}};
    FILE *f = amph_file_open_read(name, shown, sizeof shown, &why);
    if (!f) return amph_errf(err, "%s: cannot open foot outline '%s': %s", p->name, name, why.msg);
    snprintf(name, sizeof name, "%s", shown);
    char text[AMPH_CONSOLE_MAX_FOOT_FILE + 1];
    size_t got = fread(text, 1, sizeof text, f);
    int bad = ferror(f);
    fclose(f);
    if (bad) return amph_errf(err, "%s: cannot read foot outline '%s'", p->name, name);
    if (got > AMPH_CONSOLE_MAX_FOOT_FILE)
        return amph_errf(err, "%s: foot outline '%s' is longer than %d bytes", p->name, name,
                         AMPH_CONSOLE_MAX_FOOT_FILE);
    if (memchr(text, '\0', got)) return amph_errf(err, "%s: '%s' holds a NUL byte (not a text file)", p->name, name);
    text[got] = '\0';
    amph_outline o;
    if (amph_outline_parse(text, name, &o, err) != 0) return -1;
    /* kept by its full path, so that a record of the world replays anywhere */
    char full[PATH_MAX];
    if (!realpath(name, full)) snprintf(full, sizeof full, "%s", name);
    return amph_spec_set_foot_outline(into, foot, &o, full, err);
}

int amph_console_set_foot_file(amph_console *c, const amph_param *p, const char *path, amph_err *err) {
    if (amph_console_load_foot_file(c, p, path, &c->spec, err) != 0) return -1;
    physics_changed(c, p, "changed");
    return 0;
}

void amph_console_reset(amph_console *c, const amph_param *p) {
    if (p) {
        amph_param_store(base_of(c, p), p, p->def, NULL);
        if (amph_console_param_is_physics(p)) physics_changed(c, p, "reset");
    } else {
        amph_spec_default(&c->spec);
        amph_view_default(&c->view);
        c->cm_stale = 1;
        mark_rebuild(c, "reset");
    }
}

static void recipe_reset(amph_console *c, const amph_model *cm);

const amph_sim *amph_console_sim(const amph_console *c) { return c->sim; }

amph_sim *amph_console_world(amph_console *c, amph_err *err) {
    const amph_model *cm = amph_console_model(c, err);
    if (!cm) return NULL;
    if (c->sim && !c->rebuild && amph_sim_model(c->sim)->build_key == cm->build_key) {
        /* options, motor and water coefficients take effect from the next step */
        if (amph_sim_update(c->sim, cm, err) != 0) return NULL;
        return c->sim;
    }
    int rebuilt = c->sim != NULL;
    amph_sim *s = amph_sim_create(cm, err);
    if (!s) return NULL;
    amph_sim_destroy(c->sim);
    c->sim = s;
    if (rebuilt) {
        if (!c->rebuild_why[0]) snprintf(c->rebuild_why, sizeof c->rebuild_why, "the model changed");
        fprintf(c->out, "world rebuilt (%s): t = 0\n", c->rebuild_why);
    }
    c->rebuild = 0;
    c->rebuild_why[0] = '\0';
    for (size_t i = 0; i < c->nmods; i++)
        if (c->mods[i].world_changed) c->mods[i].world_changed(c->mods[i].ctx);
    amph_meter_begin(c->meter, 0.0);
    c->have_run = 0;
    recipe_reset(c, cm);
    return c->sim;
}

/* ---------------------------------------------------------------- provenance */

static void recipe_add(amph_console *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void recipe_add(amph_console *c, const char *fmt, ...) {
    if (!c->recipe_ok) return;
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(c->recipe + c->recipe_len, sizeof c->recipe - c->recipe_len, fmt, ap);
    va_end(ap);
    if (w < 0 || (size_t)w >= sizeof c->recipe - c->recipe_len) c->recipe_ok = 0;
    else c->recipe_len += (size_t)w;
}

int amph_console_param_text(const amph_console *c, const amph_param *p, int exact, char *buf, size_t n) {
    const void *base = amph_console_param_is_physics(p) ? (const void *)&c->spec : (const void *)&c->view;
    const char *file = amph_console_param_is_physics(p) ? amph_spec_foot_file(&c->spec, p) : NULL;
    if (file) return snprintf(buf, n, "%s", file) < (int)n ? 0 : -1;
    double v = amph_param_value(base, p);
    if (exact)
        amph_param_format_exact(p, v, buf, n);
    else if (p->kind == AMPH_REAL)
        snprintf(buf, n, "%.9g", v);
    else
        amph_param_format_number(p, v, buf, n);
    return 0;
}

/* "set NAME VALUE; " into out for each row of rows[0..n) whose value in
   `now` differs from its value in `from` (physics: the spec's rows, as
   amph_spec_write_sets writes them). */
static int diff_sets(char *out, size_t cap, size_t *len, const void *now, const void *from, const amph_param *rows,
                     size_t n, int physics) {
    if (physics) return amph_spec_write_sets(now, from, out, cap, len);
    char v[64];
    for (size_t i = 0; i < n; i++) {
        const amph_param *p = &rows[i];
        double x = amph_param_value(now, p);
        if (x == amph_param_value(from, p)) continue;
        amph_param_format_exact(p, x, v, sizeof v);
        int w = snprintf(out + *len, cap - *len, "set %s %s; ", p->name, v);
        if (w < 0 || (size_t)w >= cap - *len) return -1;
        *len += (size_t)w;
    }
    return 0;
}

/* The sets that bring the recipe's spec and view to the console's. */
static void recipe_sync(amph_console *c) {
    if (!c->recipe_ok) return;
    if (diff_sets(c->recipe, sizeof c->recipe, &c->recipe_len, &c->spec, &c->recipe_spec, amph_param_at(0),
                  amph_param_count(), 1) != 0 ||
        diff_sets(c->recipe, sizeof c->recipe, &c->recipe_len, &c->view, &c->recipe_view, amph_view_params(),
                  amph_view_param_count(), 0) != 0)
        c->recipe_ok = 0;
    c->recipe_spec = c->spec;
    c->recipe_view = c->view;
}

/* A new world: its recipe is the spec it was built from. */
static void recipe_reset(amph_console *c, const amph_model *cm) {
    (void)cm;
    c->recipe_epoch++; /* marks taken before it no longer point into the record */
    c->recipe_len = 0;
    c->recipe[0] = '\0';
    c->recipe_ok = 1;
    amph_spec_default(&c->recipe_spec);
    amph_view_default(&c->recipe_view);
    recipe_sync(c);
    /* what the modules hold that a record must set again (a caption) */
    for (size_t i = 0; i < c->nmods; i++) {
        char text[1024];
        if (c->mods[i].record_state && c->mods[i].record_state(c->mods[i].ctx, text, sizeof text) == 0)
            recipe_add(c, "%s", text);
    }
}

void amph_console_record_text(amph_console *c, const char *text) {
    if (!c->sim) return; /* no world yet: the record begins with its build, which asks the modules */
    recipe_sync(c);
    recipe_add(c, "%s", text);
}

/* A mark: the record's length, with the record's epoch above bit 16 (the
   record is under 64 KiB), so that a mark from before a rebuild is known. */
#define MARK_POS(m) ((m) & 0xffffu)
#define MARK_EPOCH(m) ((m) >> 16)

size_t amph_console_recipe_mark(amph_console *c) {
    /* a record starts with a world, and a mark comes after the sets made
       before it (they act on what follows the mark) */
    amph_err e;
    if (!c->sim) (void)amph_console_world(c, &e);
    recipe_sync(c);
    return c->recipe_ok ? ((size_t)(c->recipe_epoch & 0xffffffu) << 16) | c->recipe_len : (size_t)-1;
}

int amph_console_provenance_at(amph_console *c, size_t mark, const char *insert, const char *then, char *buf,
                               size_t cap) {
    /* a record starts with a world: build it if nothing ran yet */
    amph_err e;
    if (!c->sim) (void)amph_console_world(c, &e);
    if (mark != (size_t)-1 && MARK_EPOCH(mark) != (c->recipe_epoch & 0xffffffu)) {
        /* begun before the world was built again: the record began again there */
        amph_prov_unkept(buf, cap, "made across a rebuild of the world, which its record cannot replay in one line");
        return 0;
    }
    if (mark != (size_t)-1) mark = MARK_POS(mark);
    if (!c->recipe_ok || !c->sim || (mark != (size_t)-1 && mark > c->recipe_len)) {
        amph_prov_unkept(buf, cap, "made after more commands than its record keeps");
        return 0;
    }
    /* what changed since the last run, then the command that wrote the file */
    char tail[3 * AMPH_FOOT_FILE_MAX];
    size_t len = 0;
    amph_spec d = c->recipe_spec;
    amph_view dv = c->recipe_view;
    if (diff_sets(tail, sizeof tail, &len, &c->spec, &d, amph_param_at(0), amph_param_count(), 1) != 0 ||
        diff_sets(tail, sizeof tail, &len, &c->view, &dv, amph_view_params(), amph_view_param_count(), 0) != 0)
        return -1;
    tail[len] = '\0';
    size_t m = mark == (size_t)-1 ? c->recipe_len : mark;
    amph_prov_writer w;
    amph_prov_begin(&w, buf, cap);
    amph_prov_commands(&w, c->recipe, m);
    if (insert) amph_prov_commands(&w, insert, strlen(insert));
    amph_prov_commands(&w, c->recipe + m, c->recipe_len - m);
    amph_prov_commands(&w, tail, len);
    amph_prov_commands(&w, then, strlen(then));
    return amph_prov_end(&w, 0, 0);
}

/* The words of a command as console text: a word holding blanks, ';', '#'
   or '"' (or none) in double quotes, with \" and \\ inside them. Console
   text cannot hold a line break. */
static int quote_words(int argc, char *const *argv, char *buf, size_t cap) {
    size_t len = 0;
#define PUT(ch)                        \
    do {                               \
        if (len + 1 >= cap) return -1; \
        buf[len++] = (ch);             \
    } while (0)
    for (int k = 0; k < argc; k++) {
        if (strpbrk(argv[k], "\n\r")) return -1;
        if (k) PUT(' ');
        const int quote = argv[k][0] == '\0' || strpbrk(argv[k], " \t;#\"") != NULL;
        if (quote) PUT('"');
        for (const char *ch = argv[k]; *ch; ch++) {
            if (quote && (*ch == '"' || *ch == '\\')) PUT('\\');
            PUT(*ch);
        }
        if (quote) PUT('"');
    }
#undef PUT
    buf[len] = '\0';
    return 0;
}

int amph_console_command_text(int argc, char *const *argv, char *buf, size_t cap) {
    return quote_words(argc, argv, buf, cap);
}

int amph_console_recipe_text(amph_console *c, char *buf, size_t cap) {
    amph_err e;
    if (!c->sim) (void)amph_console_world(c, &e);
    if (!c->recipe_ok || !c->sim) return -1;
    size_t len = 0;
    amph_spec d = c->recipe_spec;
    amph_view dv = c->recipe_view;
    if (c->recipe_len >= cap) return -1;
    memcpy(buf, c->recipe, c->recipe_len);
    len = c->recipe_len;
    if (diff_sets(buf, cap, &len, &c->spec, &d, amph_param_at(0), amph_param_count(), 1) != 0 ||
        diff_sets(buf, cap, &len, &c->view, &dv, amph_view_params(), amph_view_param_count(), 0) != 0)
        return -1;
    buf[len] = '\0';
    return 0;
}

int amph_console_words_text(int argc, char *const *argv, char *buf, size_t cap) {
    return quote_words(argc, argv, buf, cap);
}

int amph_console_provenance(amph_console *c, const char *then, char *buf, size_t cap) {
    return amph_console_provenance_at(c, (size_t)-1, NULL, then, buf, cap);
}

/* After every step: each module's observer, in the order registered. */
static int observe_all(void *ctx, const amph_sim *s, amph_err *err) {
    amph_console *c = ctx;
    amph_sample smp;
    amph_sim_sample(s, &smp);
    if (amph_meter_add(c->meter, &smp, err) < 0) return -1;
    /* an open-ended run (live mode) is stopped by its owner, not by Ctrl-C */
    if (c->run_planned && amph_console_interrupted(c))
        return amph_errf(err, "interrupted at t = %.3f s (the world and every setting are kept)", amph_sim_time(s));
    if (c->progress && c->run_planned && (++c->run_progress.steps & 1023u) == 0) {
        double now = amph_clock_seconds();
        if (now - c->run_progress.last >= c->progress_every) {
            c->run_progress.last = now;
            report_run_progress(c, amph_sim_time(s), now);
        }
    }
    for (size_t i = 0; i < c->nmods; i++)
        if (c->mods[i].step && c->mods[i].step(c->mods[i].ctx, s, err) < 0) return -1;
    return 0;
}

int amph_console_run_open(amph_console *c, double planned, amph_err *err) {
    if (c->run_open) return amph_errf(err, "a run is already in progress");
    amph_sim *s = amph_console_world(c, err);
    if (!s) return -1;
    /* the record: what changed since the last run, then this run */
    recipe_sync(c);
    c->run_t0 = amph_sim_time(s);
    c->run_settle = c->spec.settle;
    /* measured from the start plus metrics.settle; the starting state is
       the first sample */
    amph_meter_begin(c->meter, c->run_t0 + c->run_settle);
    amph_sample start;
    amph_sim_sample(s, &start);
    if (amph_meter_add(c->meter, &start, err) < 0) return -1;
    c->have_run = 1;
    c->run_open = 1;
    c->run_planned = planned > 0.0;
    int rc = 0;
    for (c->run_begun = 0; c->run_begun < c->nmods && rc == 0; c->run_begun++)
        if (c->mods[c->run_begun].run_begin)
            rc = c->mods[c->run_begun].run_begin(c->mods[c->run_begun].ctx, c, s, err);
    c->run_progress.wall0 = c->run_progress.last = amph_clock_seconds();
    c->run_progress.sim0 = amph_sim_time(s);
    c->run_progress.total = planned;
    c->run_progress.steps = 0;
    c->run_progress.shown = 0;
    if (rc != 0) {
        amph_console_run_close(c, rc);
        return -1;
    }
    return 0;
}

int amph_console_run_steps(amph_console *c, long n, amph_err *err) {
    if (!c->run_open || !c->sim) return amph_errf(err, "no run is open");
    for (long k = 0; k < n; k++) {
        if (amph_sim_step(c->sim, err) < 0) return -1;
        if (observe_all(c, c->sim, err) < 0) return -1;
    }
    return 0;
}

int amph_console_run_close(amph_console *c, int rc) {
    if (!c->run_open) return rc;
    c->run_open = 0;
    amph_sim *s = c->sim;
    for (size_t i = 0; i < c->run_begun; i++)
        if (c->mods[i].run_end) c->mods[i].run_end(c->mods[i].ctx, c, s);
    c->run_begun = 0;
    {
        /* the time actually run: all of it, or up to an interruption */
        /* as whole steps of this run's sim.dt, which `run` rounds to */
        const double dt = amph_sim_model(s)->opt.dt;
        const double nsteps = floor((amph_sim_time(s) - c->run_t0) / dt + 0.5);
        if (nsteps > 0) recipe_add(c, "run %.9g; ", nsteps * dt);
    }
    if (c->run_progress.shown) { /* the terminal's line made clean again */
        fputs("\r\033[K", c->errout);
        fflush(c->errout);
        c->run_progress.shown = 0;
    }
    if (rc != 0 && amph_console_interrupted(c)) {
        /* stopped between two steps: the world is whole, and the samples
           so far are the last run's */
        return -1;
    }
    if (rc != 0) {
        mark_rebuild(c, "the last run failed");
        c->have_run = 0; /* `metrics` must not report on a run that failed */
        return -1;
    }
    return 0;
}

int amph_console_run_is_open(const amph_console *c) { return c->run_open; }

int amph_console_run(amph_console *c, double seconds, amph_err *err) {
    if (!isfinite(seconds) || seconds <= 0.0)
        return amph_errf(err, "SECONDS must be a positive time, got %g s", seconds);
    if (seconds > c->max_sim_seconds)
        return amph_errf(err, "%g s is more than %s of %g s", seconds, amph_console_max_sim_why(c), c->max_sim_seconds);
    double steps = seconds / c->spec.dt;
    /* the world steps round(seconds / dt) times: refuse a run of none */
    if (floor(steps + 0.5) < 1.0)
        return amph_errf(err, "%g s is shorter than one step (sim.dt %g s): it would not move the world", seconds,
                         c->spec.dt);
    if (steps > AMPH_CONSOLE_MAX_RUN_STEPS)
        return amph_errf(err, "%g s at sim.dt %g s is %.3g steps, more than one run may take (%.3g); split it",
                         seconds, c->spec.dt, steps, AMPH_CONSOLE_MAX_RUN_STEPS);
    if (amph_console_run_open(c, seconds, err) != 0) return -1;
    /* the world's own step, which a rebuild may have changed */
    const double n = floor(seconds / amph_sim_model(c->sim)->opt.dt + 0.5);
    int rc = amph_console_run_steps(c, (long)n, err);
    return amph_console_run_close(c, rc);
}

int amph_console_finish(amph_console *c, amph_err *err) {
    for (size_t i = 0; i < c->nmods; i++)
        if (c->mods[i].finish && c->mods[i].finish(c->mods[i].ctx, c, err) != 0) return -1;
    return 0;
}

const amph_meter *amph_console_meter(const amph_console *c) { return c->meter; }

int amph_console_metrics(amph_console *c, amph_metrics *out, amph_err *err) {
    if (!c->have_run || !c->sim) return amph_errf(err, "no run yet (run SECONDS first)");
    /* the run is measured as it goes, from the settle time it started with */
    if (c->spec.settle != c->run_settle)
        return amph_errf(err,
                         "metrics.settle is %g s but the last run was measured from %g s after its start: run again "
                         "to measure with the new value",
                         c->spec.settle, c->run_settle);
    /* the run's own model (its body length and weight) */
    return amph_meter_read(c->meter, amph_sim_model(c->sim), out, err);
}

/* ---------------------------------------------------------------- suggestions */

/// Edit distance (Levenshtein), case-insensitive, capped at 64 characters.
static int edit_distance(const char *a, const char *b) {
    size_t la = strlen(a), lb = strlen(b);
    if (la > 64 || lb > 64) return 1 << 20;
    int row[65];
    for (size_t j = 0; j <= lb; j++) row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int diag = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int ca = a[i - 1], cb = b[j - 1];
            if (ca >= 'A' && ca <= 'Z') ca += 'a' - 'A';
            if (cb >= 'A' && cb <= 'Z') cb += 'a' - 'A';
            int best = diag + (ca != cb);
            if (row[j] + 1 < best) best = row[j] + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            diag = row[j];
            row[j] = best;
        }
    }
    return row[lb];
}

static size_t common_start(const char *a, const char *b) {
    size_t n = 0;
    while (a[n] && a[n] == b[n]) n++;
    return n;
}

static void consider(const char *word, const char *name, const char **best, int *best_d) {
    size_t wl = strlen(word);
    int d = edit_distance(word, name);
    /* A name that word begins (motor.om -> motor.omega) is as near as one edit. */
    if (wl >= 3 && strncmp(name, word, wl) == 0 && d > 1) d = 1;
    /* a tie goes to the name that shares the longer start with word
       (swep: sweep before step) */
    if (d < *best_d || (d == *best_d && *best && common_start(word, name) > common_start(word, *best))) {
        *best_d = d;
        *best = name;
    }
}

const char *amph_console_suggest(const amph_console *c, const char *word, int which) {
    const char *best = NULL;
    int best_d = 1 << 20;
    if (which & AMPH_SUGGEST_COMMANDS)
        for (size_t i = 0; i < c->ncmds; i++) consider(word, c->cmds[i]->name, &best, &best_d);
    if (which & AMPH_SUGGEST_PARAMS)
        for (size_t i = 0; i < amph_console_param_count(c); i++)
            consider(word, amph_console_param_at(c, i)->name, &best, &best_d);
    int wl = (int)strlen(word);
    int limit = wl / 3 > 2 ? wl / 3 : 2;
    if (best_d > limit || best_d >= wl) return NULL;
    return best;
}

/* ---------------------------------------------------------------- running text */

static void report(amph_console *c, const frame *f, int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/// Prints one error line: "WHERE[:LINE]: message".
static void report(amph_console *c, const frame *f, int line, const char *fmt, ...) {
    fflush(c->out);
    if (f->show_line)
        fprintf(c->errout, "%s:%d: ", f->where, line);
    else
        fprintf(c->errout, "%s: ", f->where);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(c->errout, fmt, ap);
    va_end(ap);
    fputc('\n', c->errout);
    fflush(c->errout);
}

/// After a command that succeeded: what it printed must have reached the
/// output (a full disk, /dev/full, a closed pipe). One line, and the command
/// fails; the error flag is cleared so that the next command is checked anew.
static int check_output(amph_console *c, const frame *f, int line, int saved_errno) {
    errno = 0;
    int flushed = fflush(c->out) == 0;
    if (flushed && !ferror(c->out)) return 0;
    int e = !flushed && errno ? errno : saved_errno ? saved_errno : EIO;
    clearerr(c->out);
    report(c, f, line, "cannot write standard output: %s", strerror(e));
    clearerr(c->out); /* report flushes it again */
    return -1;
}

static int run_command(amph_console *c, const frame *f, const amph_words *w, const amph_command *cmd, int argc,
                       char **argv, int nargs);

/// Runs one command (a command row, or a parameter read or set).
static int dispatch(amph_console *c, const frame *f, const amph_words *w) {
    amph_err err = {{0}};
    const char *name = w->argv[0];
    const amph_command *cmd = amph_console_command_find(c, name);
    char *set_argv[4], verb[4];
    int argc = w->argc;
    char **argv = w->argv;
    if (!cmd) {
        const amph_param *p = amph_console_param_find(c, name);
        if (!p) {
            char hint[128] = "";
            /* a group name such as "foot": point at `list foot` */
            size_t nl = strlen(name);
            for (size_t i = 0; i < amph_console_param_count(c) && nl > 0 && nl < 64; i++) {
                const char *pn = amph_console_param_at(c, i)->name;
                if (strncmp(pn, name, nl) == 0 && pn[nl] == '.') {
                    snprintf(hint, sizeof hint, " (a group of parameters: try 'list %s')", name);
                    break;
                }
            }
            const char *s =
                hint[0] ? NULL : amph_console_suggest(c, name, AMPH_SUGGEST_COMMANDS | AMPH_SUGGEST_PARAMS);
            if (s) snprintf(hint, sizeof hint, " (did you mean '%s'?)", s);
            /* a long word is shown by its start only */
            report(c, f, w->line, "unknown command or parameter '%.64s%s'%s", name, strlen(name) > 64 ? "..." : "",
                   hint);
            return -1;
        }
        /* Quake cvar style: NAME prints it, NAME VALUE sets it. */
        if (argc > 2) {
            report(c, f, w->line, "%s: too many arguments (write a unit without a space: 10mm)", name);
            return -1;
        }
        snprintf(verb, sizeof verb, "%s", argc == 1 ? "get" : "set");
        cmd = amph_console_command_find(c, verb);
        set_argv[0] = verb;
        set_argv[1] = argv[0];
        set_argv[2] = argc > 1 ? argv[1] : NULL;
        set_argv[3] = NULL;
        argv = set_argv;
        argc++;
    }
    int nargs = argc - 1;
    if (c->guard && c->guard(c->hook_ctx, argc, argv, &err) < 0) {
        report(c, f, w->line, "%s: %s", cmd->name, err.msg);
        return -1;
    }
    int rc = run_command(c, f, w, cmd, argc, argv, nargs);
    if (c->done && c->depth == c->top_depth) c->done(c->hook_ctx, argc, argv, rc);
    return rc;
}

/// Runs one command row with its arguments counted.
static int run_command(amph_console *c, const frame *f, const amph_words *w, const amph_command *cmd, int argc,
                       char **argv, int nargs) {
    amph_err err = {{0}};
    if (nargs < cmd->min_args || (cmd->max_args >= 0 && nargs > cmd->max_args)) {
        report(c, f, w->line, "%s: %s (usage: %s%s%s)", cmd->name,
               nargs < cmd->min_args ? "missing argument" : "too many arguments", cmd->name,
               cmd->usage[0] ? " " : "", cmd->usage);
        return -1;
    }
    errno = 0;
    int rc = cmd->fn(c, argc, argv, &err);
    if (rc == 0) return check_output(c, f, w->line, errno);
    clearerr(c->out); /* the command's own error is the one reported */
    if (rc == AMPH_CONSOLE_REPORTED) return rc;
    if (rc < 0) {
        /* a message from below may already name the command ("metrics: ...") */
        size_t nl = strlen(cmd->name);
        int named = strncmp(err.msg, cmd->name, nl) == 0 && err.msg[nl] == ':';
        if (named)
            report(c, f, w->line, "%s", err.msg);
        else
            report(c, f, w->line, "%s: %s", cmd->name, err.msg);
        return -1;
    }
    return 0;
}

/// Runs text under frame f (already pushed).
static int exec_frame(amph_console *c, const frame *f, const char *text) {
    amph_lexer lx;
    amph_words w = {0};
    if (strncmp(text, "\xef\xbb\xbf", 3) == 0) text += 3; /* a UTF-8 byte-order mark */
    amph_lexer_init(&lx, text);
    int rc = 0;
    while (!c->quit) {
        if (amph_console_interrupted(c)) {
            report(c, f, w.line, "interrupted: the rest is not run");
            rc = -1;
            break;
        }
        amph_err err = {{0}};
        int got = amph_lexer_next(&lx, &w, &err);
        if (got < 0) {
            report(c, f, w.line, "%s", err.msg);
            rc = -1;
            break;
        }
        if (got == 0) break;
        rc = dispatch(c, f, &w);
        if (rc < 0) break;
    }
    amph_words_free(&w);
    fflush(c->out);
    return rc;
}

static int push_frame(amph_console *c, const char *where, const char *dir, int show_line, amph_err *err) {
    if (c->depth >= AMPH_CONSOLE_MAX_DEPTH)
        return amph_errf(err, "scripts nest deeper than %d (does a script source itself?)", AMPH_CONSOLE_MAX_DEPTH);
    frame *f = &c->frames[c->depth];
    f->where = where;
    f->dir = NULL;
    if (dir && !(f->dir = strdup(dir))) return amph_errf(err, "out of memory");
    f->show_line = show_line;
    c->depth++;
    return 0;
}

static void pop_frame(amph_console *c) {
    c->depth--;
    free(c->frames[c->depth].dir);
    c->frames[c->depth].dir = NULL;
}

int amph_console_exec(amph_console *c, const char *text, const char *where) {
    /* live mode: a text given on a thread other than the world's is handed
       to the world's thread whole, before anything here is touched */
    if (c->forward) {
        int frc = 0;
        if (c->forward(c->forward_ctx, text, where, &frc)) return frc < 0 ? -1 : 0;
    }
    int file_like = strcmp(where, "-c") != 0 && strcmp(where, "repl") != 0 && strcmp(where, "page") != 0;
    const char *nl = strchr(text, '\n');
    int one_line = !nl || nl[1] == '\0';
    amph_err err = {{0}};
    if (push_frame(c, where, NULL, file_like || !one_line, &err) != 0) {
        fflush(c->out);
        fprintf(c->errout, "%s: %s\n", where, err.msg);
        return -1;
    }
    /* a text given at the top starts with no stop asked; a stop asked while
       it runs stops it, whichever thread asks */
    const int top = c->depth == c->top_depth;
    if (top) {
        atomic_store(&c->stop, 0);
        atomic_fetch_add(&c->busy, 1);
    }
    int rc = exec_frame(c, &c->frames[c->depth - 1], text);
    if (top) atomic_fetch_sub(&c->busy, 1);
    pop_frame(c);
    if (c->depth == 0 && c->idle) c->idle(c->idle_ctx);
    return rc < 0 ? -1 : 0;
}

int amph_console_exec_forwarded(amph_console *c, const char *text, const char *where) {
    /* the thread that forwarded it waits inside its own text: this one's
       commands are the top ones now */
    const int saved = c->top_depth;
    c->top_depth = c->depth + 1;
    int rc = amph_console_exec(c, text, where);
    c->top_depth = saved;
    return rc;
}

/// Reads a whole script (regular file or pipe, without NUL bytes). *missing is
/// set to 1 when the file does not exist.
static int read_script(const char *path, char **text, int *missing, amph_err *err) {
    char shown[PATH_MAX];
    amph_err why = {{0}};
    FILE *fp = amph_file_open_read(path, shown, sizeof shown, &why);
    *missing = 0;
    if (!fp) {
        *missing = errno == ENOENT;
        return amph_errf(err, "cannot open '%s': %s", path, why.msg);
    }
    struct stat st;
    if (fstat(fileno(fp), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode)) {
        fclose(fp);
        return amph_errf(err, "cannot open '%s': %s", path,
                         S_ISDIR(st.st_mode) ? "Is a directory" : "not a regular file");
    }
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    if (!buf) {
        fclose(fp);
        return amph_errf(err, "out of memory");
    }
    for (;;) {
        if (len + 1 >= cap) {
            if (cap >= MAX_SCRIPT_BYTES) {
                free(buf);
                fclose(fp);
                return amph_errf(err, "cannot read '%s': larger than %u MiB", path, MAX_SCRIPT_BYTES >> 20);
            }
            char *nb = realloc(buf, cap * 2);
            if (!nb) {
                free(buf);
                fclose(fp);
                return amph_errf(err, "out of memory");
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - 1 - len, fp);
        len += got;
        if (got == 0) break;
    }
    int bad = ferror(fp);
    int saved = errno;
    fclose(fp);
    if (bad) {
        free(buf);
        return amph_errf(err, "cannot read '%s': %s", path, strerror(saved));
    }
    buf[len] = '\0';
    if (memchr(buf, '\0', len)) {
        free(buf);
        return amph_errf(err, "cannot read '%s': it holds a NUL byte (not a text script)", path);
    }
    *text = buf;
    return 0;
}

/// The directory part of path ("." when it has none), into a new string.
static char *dir_of(const char *path) {
    const char *slash = strrchr(path, '/');
    if (!slash) return strdup(".");
    if (slash == path) return strdup("/");
    size_t n = (size_t)(slash - path);
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, path, n);
        d[n] = '\0';
    }
    return d;
}

int amph_console_source(amph_console *c, const char *path, amph_err *err) {
    const char *dir = NULL;
    for (int i = c->depth - 1; i >= 0 && !dir; i--) dir = c->frames[i].dir;
    char *text = NULL;
    char *resolved = NULL;
    int missing;
    int rc = read_script(path, &text, &missing, err);
    if (rc != 0 && missing && path[0] != '/' && dir && strcmp(dir, ".") != 0) {
        amph_err err2;
        size_t n = strlen(dir) + strlen(path) + 2;
        resolved = malloc(n);
        if (!resolved) return amph_errf(err, "out of memory");
        snprintf(resolved, n, "%s/%s", dir, path);
        if (read_script(resolved, &text, &missing, &err2) == 0)
            rc = 0;
        else if (!missing)
            *err = err2;
        else
            amph_errf(err, "cannot open '%s' (nor '%s'): %s", path, resolved, strerror(ENOENT));
    }
    if (rc != 0) {
        free(resolved);
        return -1;
    }
    const char *name = resolved ? resolved : path;
    char *d = dir_of(name);
    if (!d) {
        free(text);
        free(resolved);
        return amph_errf(err, "out of memory");
    }
    rc = push_frame(c, name, d, 1, err);
    free(d);
    if (rc == 0) {
        rc = exec_frame(c, &c->frames[c->depth - 1], text) < 0 ? AMPH_CONSOLE_REPORTED : 0;
        pop_frame(c);
    }
    free(text);
    free(resolved);
    return rc;
}
