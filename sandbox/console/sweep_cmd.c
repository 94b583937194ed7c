// SPDX-License-Identifier: MIT
// amphibox — the `sweep` command: one fresh experiment per value of a
// physics parameter, on a thread pool (sweep.c), its CSV to a file or to the
// console's output.
#include <errno.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "console.h"
#include "file_sink.h"
#include "sweep.h"
#include "units.h"

/* ---------------------------------------------------------------- sweep */

typedef struct progress_ctx {
    FILE *to;
    int tty;            ///< 1: one line rewritten in place
    double wall0, last, every;
} progress_ctx;

/* Points done, the rate, and about how long is left. */
static void show_progress(void *ctx, size_t done, size_t n) {
    progress_ctx *pc = ctx;
    double now = amph_clock_seconds();
    if (done < n && now - pc->last < pc->every) return;
    pc->last = now;
    double wall = now - pc->wall0, left = done > 0 ? wall * (double)(n - done) / (double)done : NAN;
    char eta[32];
    if (isfinite(left))
        snprintf(eta, sizeof eta, "about %.0f s left", ceil(left));
    else
        snprintf(eta, sizeof eta, "time left not known yet");
    fprintf(pc->to, "%ssweep: %zu/%zu points, %.1f s, %s%s", pc->tty ? "\r" : "", done, n, wall,
            done == n ? "done" : eta, pc->tty ? (done == n ? "\033[K\n" : "\033[K") : "\n");
    fflush(pc->to);
}

/// Parses a sweep time option (settle, measure).
static int parse_time(const char *opt, const char *text, double *s, amph_err *err) {
    return amph_value_parse(text, opt, "s", s, err);
}

static int cmd_sweep(amph_console *c, int argc, char **argv, amph_err *err) {
    const amph_param *p = amph_param_find(argv[1]);
    if (!p) {
        if (amph_console_param_find(c, argv[1]))
            return amph_errf(err, "%s is a view setting, not a physics parameter: sweeping it would change no result",
                             argv[1]);
        const char *s = amph_console_suggest(c, argv[1], AMPH_SUGGEST_PARAMS);
        if (s) return amph_errf(err, "unknown parameter '%s' (did you mean '%s'?)", argv[1], s);
        return amph_errf(err, "unknown parameter '%s' (list shows them all)", argv[1]);
    }
    amph_sweep_def def = amph_sweep_default_def();
    def.param = p;
    if (amph_console_parse_value(p, argv[2], &def.from, err) != 0) return -1;
    if (amph_console_parse_value(p, argv[3], &def.to, err) != 0) return -1;
    int numeric = p->kind == AMPH_REAL || p->kind == AMPH_INT;
    if (amph_value_parse(argv[4], "STEP", numeric ? p->unit : "-", &def.step, err) != 0) return -1;
    const char *out_path = NULL;
    for (int i = 5; i < argc; i += 2) {
        const char *opt = argv[i];
        int known = !strcmp(opt, "settle") || !strcmp(opt, "measure") || !strcmp(opt, "out") ||
                    !strcmp(opt, "threads");
        if (!known) return amph_errf(err, "unknown option '%s' (settle S, measure S, out FILE.csv, threads N)", opt);
        if (i + 1 >= argc) return amph_errf(err, "option '%s' needs a value", opt);
        const char *val = argv[i + 1];
        if (!strcmp(opt, "settle")) {
            if (parse_time(opt, val, &def.settle, err)) return -1;
        } else if (!strcmp(opt, "measure")) {
            if (parse_time(opt, val, &def.measure, err)) return -1;
        } else if (!strcmp(opt, "out")) {
            out_path = val;
        } else {
            double t;
            if (amph_value_parse(val, "threads", "-", &t, err)) return -1;
            if (!(t >= 1 && t <= 256) || t != floor(t))
                return amph_errf(err, "threads: %s is not a whole number in [1, 256]", val);
            def.threads = (int)t;
        }
    }
    if (!(def.settle >= 0.0)) return amph_errf(err, "settle must be a time >= 0, got %g s", def.settle);
    if (!(def.measure > 0.0)) return amph_errf(err, "measure must be a time > 0, got %g s", def.measure);
    size_t n;
    if (amph_sweep_count(def.from, def.to, def.step, &n, err) != 0) return -1;
    double sim_s = (double)n * (def.settle + def.measure);
    double limit = amph_console_max_sim_seconds(c);
    if (sim_s > limit)
        return amph_errf(err, "%zu points of %g s are %g s of simulation, more than this console's limit of %g s",
                         n, def.settle + def.measure, sim_s, limit);

    if (out_path && !strcmp(out_path, "-")) out_path = NULL; /* out -: standard output, as without out */
    if (out_path && !amph_console_writes_allowed(c))
        return amph_errf(err, "cannot write %s: writing files is off in this console", out_path);
    if (out_path && amph_output_check_extension(out_path, ".csv", "a sweep is written as CSV", err) != 0) return -1;
    /* Open the output first, so that a bad path fails before the work. */
    amph_sink sink;
    if (out_path && amph_file_sink_open(&sink, out_path, err) != 0) return -1;

    double every;
    int mode = amph_console_progress(c, &every);
    progress_ctx pc = {amph_console_errout(c), mode == AMPH_PROGRESS_TTY, amph_clock_seconds(), 0.0,
                       mode == AMPH_PROGRESS_TTY ? 0.2 : every};
    if (mode != AMPH_PROGRESS_OFF) {
        def.progress = show_progress;
        def.progress_ctx = &pc;
    }
    def.cancel = amph_console_interrupt_flag(c);
    amph_sweep_result res;
    if (amph_sweep_run(amph_console_model(c), &def, &res, err) != 0) {
        if (out_path) sink.finish(sink.ctx, 0, NULL);
        return -1;
    }
    int rc = 0;
    if (out_path) {
        if (amph_sweep_write_csv(&res, p, &sink) != 0) {
            const char *why = sink.why ? sink.why(sink.ctx) : NULL;
            rc = amph_errf(err, "cannot write '%s': %s", out_path, why ? why : "write failed");
            sink.finish(sink.ctx, 0, NULL);
        } else if (sink.finish(sink.ctx, 1, err) != 0) {
            rc = -1;
        } else {
            fprintf(amph_console_out(c), "sweep: wrote %s (%zu point%s, %.1f s wall)\n", out_path, res.n,
                    res.n == 1 ? "" : "s", res.wall_s);
        }
    } else {
        /* every byte checked: a failed write or flush is an error, not a short CSV */
        amph_sink out = amph_stdio_sink(amph_console_out(c));
        errno = 0;
        if (amph_sweep_write_csv(&res, p, &out) != 0)
            rc = amph_errf(err, "cannot write standard output: %s", strerror(errno ? errno : EIO));
        else if (out.finish(out.ctx, 1, err) != 0)
            rc = -1;
    }
    amph_sweep_result_free(&res);
    return rc;
}

static const amph_command k_sweep_commands[] = {
    {"sweep", "NAME FROM TO STEP [settle S] [measure S] [out FILE.csv] [threads N]",
     "one fresh experiment per value of NAME, in parallel; a CSV to FILE or stdout", 4, 12, AMPH_ARG_PARAM,
     cmd_sweep},
};

int amph_sweep_register(amph_console *c, amph_err *err) {
    return amph_console_add_commands(c, k_sweep_commands, sizeof k_sweep_commands / sizeof k_sweep_commands[0], err);
}
