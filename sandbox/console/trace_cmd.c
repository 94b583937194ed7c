// SPDX-License-Identifier: MIT
// amphibox — the `trace` command: time series of the runs between `trace
// start` and `trace stop` written as CSV, one column per channel of the
// channel table (amph_channels.h), streamed as the runs go (memory does not
// grow with them) through the atomic file sink. Each says how to make it
// again: `trace FILE SECONDS` in a first line, `trace start ... stop` in a
// last one ("# amphibox VERSION; reproduce: amphibox -c \"...\"").
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "console.h"
#include "file_sink.h"
#include "trace_cmd.h"
#include "amph_units.h"

#define TRACE_BUF 65536

typedef struct tracer {
    int on;
    amph_sink sink;
    char path[4096];
    double rate;         /* Hz; 0: every step */
    amph_sampler smp;    /* the rows due: the first state, then the rate's grid */
    long rows;
    double t_first, t_last;
    size_t len;
    int failed;          /* a write failed: the trace is lost */
    int oneshot;         /* `trace FILE SECONDS`: its provenance is its first line */
    size_t mark;         /* the console's record where `trace start` came */
    char args[64];       /* " rate HZ" as given, or "" */
    char given[4096];    /* the path as the command gave it (its provenance names it so) */
    char buf[TRACE_BUF];
} tracer;

static tracer *tracer_of(amph_console *c) { return amph_console_module_ctx(c, "trace"); }

static int flush(tracer *tr, amph_err *err) {
    if (tr->len == 0) return 0;
    if (tr->sink.write(tr->sink.ctx, tr->buf, tr->len) != 0) {
        const char *why = tr->sink.why ? tr->sink.why(tr->sink.ctx) : NULL;
        tr->failed = 1;
        return amph_errf(err, "trace: cannot write %s: %s", tr->path, why ? why : "write failed");
    }
    tr->len = 0;
    return 0;
}

static int put(tracer *tr, const char *text, size_t n, amph_err *err) {
    if (tr->len + n > sizeof tr->buf && flush(tr, err) != 0) return -1;
    memcpy(tr->buf + tr->len, text, n);
    tr->len += n;
    return 0;
}

static int write_header(tracer *tr, amph_err *err) {
    for (size_t i = 0; i < amph_channel_count(); i++) {
        const amph_channel *ch = amph_channel_at(i);
        char cell[96], label[80];
        int n = snprintf(cell, sizeof cell, "%s%s", i ? "," : "", amph_column_label(ch->name, ch->unit, label, sizeof label));
        if (put(tr, cell, (size_t)n, err) != 0) return -1;
    }
    return put(tr, "\n", 1, err);
}

/* One row: the state a + u (b - a) (u = 1: b itself). Times get 12
   significant digits (a microsecond after 10^5 s), the rest 9. */
static int write_row(void *ctx, const amph_state *a, const amph_state *b, double u, amph_err *err) {
    tracer *tr = ctx;
    char line[64 * 48];
    size_t len = 0;
    for (size_t i = 0; i < amph_channel_count(); i++) {
        const double v = amph_channel_lerp(a, b, u, amph_channel_at(i));
        int n = snprintf(line + len, sizeof line - len, i == 0 ? "%.12g" : ",%.9g", v);
        if (n < 0 || (size_t)n >= sizeof line - len) return amph_errf(err, "trace: a row is too long");
        len += (size_t)n;
    }
    line[len++] = '\n';
    double t = u >= 1.0 ? b->t : a->t + u * (b->t - a->t);
    if (tr->rows == 0) tr->t_first = t;
    tr->t_last = t;
    tr->rows++;
    return put(tr, line, len, err);
}

static int tracer_run_begin(void *ctx, amph_console *c, const amph_sim *s, amph_err *err) {
    (void)c;
    tracer *tr = ctx;
    if (!tr->on || tr->failed) return 0;
    amph_state st;
    amph_sim_state(s, &st);
    /* the first run since `trace start` or since the world was rebuilt:
       its starting state is a row, and the rate's grid starts there */
    if (!tr->smp.have_prev) return amph_sampler_add(&tr->smp, &st, write_row, tr, err) < 0 ? -1 : 0;
    tr->smp.prev = st;
    return 0;
}

static int tracer_step(void *ctx, const amph_sim *s, amph_err *err) {
    tracer *tr = ctx;
    if (!tr->on || tr->failed) return 0;
    amph_state st;
    amph_sim_state(s, &st);
    return amph_sampler_add(&tr->smp, &st, write_row, tr, err) < 0 ? -1 : 0;
}

static void tracer_world_changed(void *ctx) {
    tracer *tr = ctx;
    tr->smp.have_prev = 0; /* the new world's time starts at 0: a new grid */
}

static void discard(tracer *tr) {
    if (tr->on) tr->sink.finish(tr->sink.ctx, 0, NULL);
    tr->on = 0;
    tr->failed = 0;
}

/* Ends the trace and writes it in place; note gets "wrote PATH (N rows,
   t = A..B s)". A trace whose writing failed is removed (an error). One
   made by `trace start ... stop` says how to make it again in its last line
   (its runs are known only now). */
static int finish_trace(amph_console *c, tracer *tr, char *note, size_t cap, amph_err *err) {
    if (tr->failed) {
        discard(tr);
        return amph_errf(err, "trace: %s not written: a write failed", tr->path);
    }
    if (!tr->oneshot) {
        char start[4200], prov[12288];
        snprintf(start, sizeof start, "trace start %s%s; ", tr->given, tr->args);
        if (amph_console_provenance_at(c, tr->mark, start, "trace stop", prov, sizeof prov) == 0 &&
            (put(tr, "# ", 2, err) != 0 || put(tr, prov, strlen(prov), err) != 0 || put(tr, "\n", 1, err) != 0)) {
            discard(tr);
            return -1;
        }
    }
    if (flush(tr, err) != 0) {
        discard(tr);
        return -1;
    }
    tr->on = 0;
    if (tr->sink.finish(tr->sink.ctx, 1, err) != 0) return -1;
    snprintf(note, cap, "%s (%ld row%s, t = %.6g..%.6g s)", tr->path, tr->rows, tr->rows == 1 ? "" : "s",
             tr->rows ? tr->t_first : 0.0, tr->rows ? tr->t_last : 0.0);
    return 0;
}

static int tracer_finish(void *ctx, amph_console *c, amph_err *err) {
    tracer *tr = ctx;
    if (!tr->on) return 0;
    char note[4200];
    if (finish_trace(c, tr, note, sizeof note, err) != 0) return -1;
    fprintf(amph_console_errout(c), "trace: kept %s\n", note);
    fflush(amph_console_errout(c));
    return 0;
}

static void tracer_destroy(void *ctx) {
    tracer *tr = ctx;
    if (tr) discard(tr);
    free(tr);
}

/* ---------------------------------------------------------------- commands */

static int parse_rate(int argc, char **argv, int i, double *rate, amph_err *err) {
    *rate = 0.0;
    if (i >= argc) return 0;
    if (strcmp(argv[i], "rate") != 0)
        return amph_errf(err, "unknown option '%s' (rate HZ)", argv[i]);
    if (i + 1 >= argc) return amph_errf(err, "option 'rate' needs a value in Hz");
    if (i + 2 < argc) return amph_errf(err, "unexpected '%s' after the rate", argv[i + 2]);
    if (amph_value_parse(argv[i + 1], "rate", "Hz", rate, err) != 0) return -1;
    if (!(*rate > 0.0) || !isfinite(*rate) || *rate > 1e7)
        return amph_errf(err, "rate must be in (0, 1e7] Hz, got %g Hz", *rate);
    return 0;
}

/* Opens the trace; `oneshot_then` (the one-shot command, or NULL for
   `trace start`) makes its provenance the file's first line. */
static int trace_start(amph_console *c, const char *path, double rate, const char *args, const char *oneshot_then,
                       amph_err *err) {
    tracer *tr = tracer_of(c);
    if (tr->on) return amph_errf(err, "a trace is already being written to %s (trace stop first)", tr->path);
    char where[4096];
    if (strlen(path) >= sizeof tr->given) return amph_errf(err, "the path is too long");
    snprintf(tr->given, sizeof tr->given, "%s", path);
    if (amph_console_output_path(c, path, where, sizeof where, err) != 0) return -1;
    path = where;
    if (amph_output_check_extension(path, ".csv", "a trace is written as CSV", err) != 0) return -1;
    if (strlen(path) >= sizeof tr->path) return amph_errf(err, "the path is too long");
    if (!strcmp(path, "-")) {
        tr->sink = amph_stdio_sink(amph_console_data_out(c));
    } else if (amph_file_sink_open(&tr->sink, path, err) != 0) {
        return -1;
    }
    snprintf(tr->path, sizeof tr->path, "%s", path);
    tr->on = 1;
    tr->failed = 0;
    tr->rate = rate;
    amph_sampler_begin(&tr->smp, rate);
    tr->rows = 0;
    tr->len = 0;
    tr->oneshot = oneshot_then != NULL;
    /* the world the runs will step, so that its record starts here */
    amph_err e;
    (void)amph_console_world(c, &e);
    tr->mark = amph_console_recipe_mark(c);
    snprintf(tr->args, sizeof tr->args, "%s", args);
    char prov[12288];
    if (oneshot_then && amph_console_provenance(c, oneshot_then, prov, sizeof prov) == 0 &&
        (put(tr, "# ", 2, err) != 0 || put(tr, prov, strlen(prov), err) != 0 || put(tr, "\n", 1, err) != 0)) {
        discard(tr);
        return -1;
    }
    if (write_header(tr, err) != 0) {
        discard(tr);
        return -1;
    }
    return 0;
}

static int cmd_trace(amph_console *c, int argc, char **argv, amph_err *err) {
    tracer *tr = tracer_of(c);
    char note[4200];
    if (!strcmp(argv[1], "stop")) {
        if (argc > 2) return amph_errf(err, "stop takes no arguments, got '%s'", argv[2]);
        if (!tr->on) return amph_errf(err, "no trace is being written (trace start FILE.csv first)");
        int to_stdout = !strcmp(tr->path, "-");
        if (finish_trace(c, tr, note, sizeof note, err) != 0) return -1;
        fprintf(to_stdout ? amph_console_errout(c) : amph_console_out(c), "trace: wrote %s\n", note);
        return 0;
    }
    char args[64] = "";
    for (int i = 3; i < argc; i++)
        snprintf(args + strlen(args), sizeof args - strlen(args), " %s", argv[i]);
    double rate;
    if (!strcmp(argv[1], "start")) {
        if (argc < 3) return amph_errf(err, "usage: trace start FILE.csv [rate HZ]");
        if (parse_rate(argc, argv, 3, &rate, err) != 0) return -1;
        return trace_start(c, argv[2], rate, args, NULL, err);
    }
    /* the one-shot form: trace FILE.csv SECONDS [rate HZ] */
    if (argc < 3) return amph_errf(err, "usage: trace start FILE.csv [rate HZ] | trace stop | trace FILE.csv SECONDS [rate HZ]");
    double seconds;
    if (amph_value_parse(argv[2], "SECONDS", "s", &seconds, err) != 0) return -1;
    if (!(seconds > 0.0)) return amph_errf(err, "SECONDS must be a positive time, got %g s", seconds);
    if (parse_rate(argc, argv, 3, &rate, err) != 0) return -1;
    char then[4400];
    snprintf(then, sizeof then, "trace %s %s%s", argv[1], argv[2], args);
    if (trace_start(c, argv[1], rate, args, then, err) != 0) return -1;
    int to_stdout = !strcmp(argv[1], "-");
    if (amph_console_run(c, seconds, err) != 0) {
        /* what was traced up to the failure (or Ctrl-C) is kept */
        char why[sizeof err->msg];
        snprintf(why, sizeof why, "%s", err->msg);
        amph_err e2;
        if (finish_trace(c, tr, note, sizeof note, &e2) != 0) return amph_errf(err, "%s; %s", why, e2.msg);
        return amph_errf(err, "%s; trace: kept %s", why, note);
    }
    if (finish_trace(c, tr, note, sizeof note, err) != 0) return -1;
    fprintf(to_stdout ? amph_console_errout(c) : amph_console_out(c), "trace: wrote %s\n", note);
    return 0;
}

static const amph_command k_trace_commands[] = {
    {"trace", "start FILE.csv [rate HZ] | stop | FILE.csv SECONDS [rate HZ]",
     "write the runs that follow as time series (every channel, every step or at HZ); the short form runs SECONDS",
     1, 4, AMPH_ARG_FILE, cmd_trace, AMPH_CMD_PAGE | AMPH_CMD_WRITES | AMPH_CMD_LONG},
};

int amph_trace_cmd_register(amph_console *c, amph_err *err) {
    tracer *tr = calloc(1, sizeof *tr);
    if (!tr) return amph_errf(err, "trace: out of memory");
    amph_console_module mod = {
        .name = "trace",
        .ctx = tr,
        .run_begin = tracer_run_begin,
        .step = tracer_step,
        .world_changed = tracer_world_changed,
        .finish = tracer_finish,
        .destroy = tracer_destroy,
    };
    if (amph_console_add_module(c, &mod, err) != 0) {
        free(tr);
        return -1;
    }
    return amph_console_add_commands(c, k_trace_commands, sizeof k_trace_commands / sizeof k_trace_commands[0], err);
}
