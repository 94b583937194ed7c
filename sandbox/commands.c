// SPDX-License-Identifier: MIT
// amphibox — the console's command table: one row per command. A command's
// function sees only console.h, so a new command (the renderer's `snapshot`,
// `record`) is one more row and one function.
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "amph_modes.h"
#include "console.h"
#include "film.h"
#include "sweep.h"
#include "units.h"

/* ---------------------------------------------------------------- helpers */

/// Formats a parameter's value: reals with %.9g, others as the table does.
static void format_value(const amph_model *m, const amph_param *p, char *buf, size_t n) {
    if (p->kind == AMPH_REAL)
        snprintf(buf, n, "%.9g", amph_param_get(m, p));
    else
        amph_param_format(m, p, buf, n);
}

/// Looks up a parameter, failing with a suggestion.
static const amph_param *find_param(const char *name, amph_err *err) {
    const amph_param *p = amph_param_find(name);
    if (p) return p;
    const char *s = amph_console_suggest(name, AMPH_SUGGEST_PARAMS);
    if (s)
        amph_errf(err, "unknown parameter '%s' (did you mean '%s'?)", name, s);
    else
        amph_errf(err, "unknown parameter '%s' (list shows them all)", name);
    return NULL;
}

int amph_console_parse_value(const amph_param *p, const char *text, double *value, amph_err *err) {
    if (p->kind == AMPH_ENUM) {
        int k = amph_param_choice(p, text);
        if (k < 0) return amph_errf(err, "%s: '%s' is not one of %s", p->name, text, p->choices);
        *value = k;
        return 0;
    }
    if (p->kind == AMPH_BOOL) {
        static const char *const yes[] = {"1", "on", "true", "yes"};
        static const char *const no[] = {"0", "off", "false", "no"};
        for (size_t i = 0; i < sizeof yes / sizeof yes[0]; i++) {
            if (strcasecmp(text, yes[i]) == 0) return *value = 1.0, 0;
            if (strcasecmp(text, no[i]) == 0) return *value = 0.0, 0;
        }
        return amph_errf(err, "%s: '%s' is not a boolean (0/1, on/off, true/false)", p->name, text);
    }
    return amph_value_parse(text, p->name, p->unit, value, err);
}

static void put_metric(FILE *out, const char *name, double v, const char *unit) {
    if (isnan(v))
        fprintf(out, "%s nan %s\n", name, unit);
    else
        fprintf(out, "%s %.6g %s\n", name, v, unit);
}

/* ---------------------------------------------------------------- parameters */

static int cmd_set(amph_console *c, int argc, char **argv, amph_err *err) {
    const amph_param *p = find_param(argv[1], err);
    if (!p) return -1;
    double v;
    if (amph_console_parse_value(p, argv[2], &v, err) != 0) return -1;
    return amph_console_set_param(c, p, v, err);
}

static int cmd_get(amph_console *c, int argc, char **argv, amph_err *err) {
    const amph_param *p = find_param(argv[1], err);
    if (!p) return -1;
    char val[64];
    format_value(amph_console_model(c), p, val, sizeof val);
    fprintf(amph_console_out(c), "%s %s %s\n", p->name, val, p->unit);
    return 0;
}

static int cmd_list(amph_console *c, int argc, char **argv, amph_err *err) {
    const char *prefix = argc > 1 ? argv[1] : "";
    size_t pl = strlen(prefix);
    FILE *out = amph_console_out(c);
    int shown = 0;
    for (size_t i = 0; i < amph_param_count(); i++) {
        const amph_param *p = amph_param_at(i);
        if (strncmp(p->name, prefix, pl) != 0) continue;
        char val[64], range[160];
        format_value(amph_console_model(c), p, val, sizeof val);
        amph_param_format_range(p, range, sizeof range);
        fprintf(out, "%-20s %-12s %-10s %-24s %s\n", p->name, val, p->unit, range, p->doc);
        shown++;
    }
    if (shown == 0) {
        const char *s = amph_console_suggest(prefix, AMPH_SUGGEST_PARAMS);
        if (s) return amph_errf(err, "no parameter starts with '%s' (did you mean '%s'?)", prefix, s);
        return amph_errf(err, "no parameter starts with '%s'", prefix);
    }
    return 0;
}

static int cmd_reset(amph_console *c, int argc, char **argv, amph_err *err) {
    const amph_param *p = NULL;
    if (argc > 1 && !(p = find_param(argv[1], err))) return -1;
    amph_console_reset(c, p);
    return 0;
}

/* ---------------------------------------------------------------- simulation */

static int cmd_run(amph_console *c, int argc, char **argv, amph_err *err) {
    double seconds;
    if (amph_value_parse(argv[1], "SECONDS", "s", &seconds, err) != 0) return -1;
    return amph_console_run(c, seconds, err);
}

static int refuse_writes(amph_console *c, amph_err *err) {
    return amph_console_writes_allowed(c) ? 0 : amph_errf(err, "writing files is turned off in this console");
}

static int cmd_snapshot(amph_console *c, int argc, char **argv, amph_err *err) {
    if (refuse_writes(c, err) != 0) return -1;
    amph_sim *s = amph_console_world(c, err);
    if (!s) return -1;
    int w, h;
    if (amph_film_snapshot(amph_console_film(c), s, amph_console_model(c), argv[1], &w, &h, err) != 0) return -1;
    fprintf(amph_console_out(c), "snapshot: wrote %s (%dx%d, t = %.3f s)\n", argv[1], w, h, amph_sim_time(s));
    return 0;
}

static int record_start(amph_console *c, const char *path, amph_err *err) {
    if (refuse_writes(c, err) != 0) return -1;
    return amph_film_start(amph_console_film(c), amph_console_model(c), path, err);
}

static int record_stop(amph_console *c, amph_err *err) {
    amph_film *f = amph_console_film(c);
    char path[4096];
    snprintf(path, sizeof path, "%s", amph_film_path(f));
    long frames = amph_film_frames(f);
    int fps = amph_film_fps(f);
    if (amph_film_stop(f, err) != 0) return -1;
    fprintf(amph_console_out(c), "record: wrote %s (%ld frames, %.2f s at %d fps)\n", path, frames,
            (double)frames / fps, fps);
    return 0;
}

static int cmd_record(amph_console *c, int argc, char **argv, amph_err *err) {
    if (argc == 3 && !strcmp(argv[1], "start")) return record_start(c, argv[2], err);
    if (argc == 2 && !strcmp(argv[1], "stop")) return record_stop(c, err);
    if (argc == 3) {
        double seconds;
        if (amph_value_parse(argv[2], "SECONDS", "s", &seconds, err) != 0) return -1;
        if (!(seconds > 0.0)) return amph_errf(err, "SECONDS must be a positive time, got %g s", seconds);
        if (record_start(c, argv[1], err) != 0) return -1;
        if (amph_console_run(c, seconds, err) != 0) {
            amph_film_abort(amph_console_film(c));
            return -1;
        }
        return record_stop(c, err);
    }
    return amph_errf(err, "usage: record start FILE.mp4 | record stop | record FILE.mp4 SECONDS");
}

static int cmd_metrics(amph_console *c, int argc, char **argv, amph_err *err) {
    amph_metrics m;
    if (amph_console_metrics(c, &m, err) != 0) return -1;
    FILE *out = amph_console_out(c);
    fprintf(out, "window %.6g..%.6g s\n", m.t0, m.t1);
    fprintf(out, "periods %d -\n", m.periods);
    put_metric(out, "speed", m.speed, "m/s");
    put_metric(out, "speed", m.speed_bl, "BL/s");
    put_metric(out, "pitch_min", m.pitch_min, "deg");
    put_metric(out, "pitch_max", m.pitch_max, "deg");
    put_metric(out, "pitch_amp", m.pitch_amp, "deg");
    put_metric(out, "omega_mean", m.omega_mean, "rad/s");
    put_metric(out, "power", m.power, "W");
    put_metric(out, "cot", m.cot, "-");
    put_metric(out, "phase_fy", m.phase_fy, "deg");
    return 0;
}

static int cmd_modes(amph_console *c, int argc, char **argv, amph_err *err) {
    amph_modes md;
    amph_modes_compute(amph_console_model(c), &md);
    const struct {
        const char *name;
        double v;
    } rows[] = {
        {"ground.twist", md.ground_twist},     {"ground.heave", md.ground_heave},
        {"ground.pitch", md.ground_pitch},     {"floating.heave", md.floating_heave},
        {"floating.pitch", md.floating_pitch}, {"sim.heave", md.sim_heave},
        {"sim.pitch", md.sim_pitch},
    };
    FILE *out = amph_console_out(c);
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        if (isnan(rows[i].v))
            fprintf(out, "%s nan rad/s\n", rows[i].name);
        else
            fprintf(out, "%s %.1f rad/s\n", rows[i].name, rows[i].v);
    }
    return 0;
}

/* ---------------------------------------------------------------- sweep */

typedef struct progress_ctx {
    FILE *tty;
} progress_ctx;

static void show_progress(void *ctx, size_t done, size_t n) {
    progress_ctx *pc = ctx;
    fprintf(pc->tty, "\rsweep: %zu/%zu points", done, n);
    if (done == n) fputc('\n', pc->tty);
    fflush(pc->tty);
}

/// Parses a sweep time option (settle, measure).
static int parse_time(const char *opt, const char *text, double *s, amph_err *err) {
    return amph_value_parse(text, opt, "s", s, err);
}

static int cmd_sweep(amph_console *c, int argc, char **argv, amph_err *err) {
    const amph_param *p = find_param(argv[1], err);
    if (!p) return -1;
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

    if (out_path && !amph_console_writes_allowed(c))
        return amph_errf(err, "cannot write %s: writing files is off in this console", out_path);
    /* Open the output first, so that a bad path fails before the work. */
    amph_sink sink;
    if (out_path && amph_file_sink_open(&sink, out_path, err) != 0) return -1;

    progress_ctx pc = {amph_console_errout(c)};
    if (isatty(fileno(pc.tty))) {
        def.progress = show_progress;
        def.progress_ctx = &pc;
    }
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
        amph_sink out = amph_stdio_sink(amph_console_out(c));
        if (amph_sweep_write_csv(&res, p, &out) != 0)
            rc = amph_errf(err, "cannot write the CSV: %s", strerror(errno ? errno : EIO));
    }
    amph_sweep_result_free(&res);
    return rc;
}

/* ---------------------------------------------------------------- scripts and help */

static int cmd_source(amph_console *c, int argc, char **argv, amph_err *err) {
    return amph_console_source(c, argv[1], err);
}

static int cmd_echo(amph_console *c, int argc, char **argv, amph_err *err) {
    FILE *out = amph_console_out(c);
    for (int i = 1; i < argc; i++) fprintf(out, "%s%s", i > 1 ? " " : "", argv[i]);
    fputc('\n', out);
    return 0;
}

static int cmd_quit(amph_console *c, int argc, char **argv, amph_err *err) {
    amph_console_request_quit(c);
    return 0;
}

static void help_param(amph_console *c, const amph_param *p) {
    char val[64], range[160], def[64];
    const char *unit = strcmp(p->unit, "-") == 0 ? "" : p->unit;
    const char *sp = unit[0] ? " " : "";
    format_value(amph_console_model(c), p, val, sizeof val);
    amph_param_format_range(p, range, sizeof range);
    amph_model dm;
    amph_model_default(&dm);
    format_value(&dm, p, def, sizeof def);
    FILE *out = amph_console_out(c);
    fprintf(out, "%s = %s%s%s, %s %s%s%s, default %s%s%s%s\n", p->name, val, sp, unit,
            p->kind == AMPH_ENUM ? "one of" : "range", range, p->kind == AMPH_ENUM ? "" : sp,
            p->kind == AMPH_ENUM ? "" : unit, def, sp, unit, p->rebuild ? ", rebuilds the world" : "");
    fprintf(out, "  %s\n", p->doc);
}

static int cmd_help(amph_console *c, int argc, char **argv, amph_err *err) {
    FILE *out = amph_console_out(c);
    if (argc > 1) {
        const amph_command *cmd = amph_command_find(argv[1]);
        if (cmd) {
            fprintf(out, "%s%s%s\n  %s\n", cmd->name, cmd->usage[0] ? " " : "", cmd->usage, cmd->doc);
            return 0;
        }
        const amph_param *p = amph_param_find(argv[1]);
        if (p) {
            help_param(c, p);
            return 0;
        }
        const char *s = amph_console_suggest(argv[1], AMPH_SUGGEST_COMMANDS | AMPH_SUGGEST_PARAMS);
        if (s) return amph_errf(err, "no command or parameter '%s' (did you mean '%s'?)", argv[1], s);
        return amph_errf(err, "no command or parameter '%s'", argv[1]);
    }
    fprintf(out, "commands (one a line or separated by ';'; '#' starts a comment):\n");
    for (size_t i = 0; i < amph_command_count(); i++) {
        const amph_command *cmd = amph_command_at(i);
        char head[128];
        snprintf(head, sizeof head, "%s %s", cmd->name, cmd->usage);
        if (strlen(head) > 22)
            fprintf(out, "  %s\n  %-22s %s\n", head, "", cmd->doc);
        else
            fprintf(out, "  %-22s %s\n", head, cmd->doc);
    }
    fprintf(out, "parameters: typing NAME prints it, NAME VALUE sets it; 'list [PREFIX]' shows them,\n"
                 "  'help NAME' explains one.\n"
                 "units: m g s rad N Pa W J Hz deg rpm, prefixes n u m c k M G, '*' or '.', one '/', '^N':\n"
                 "  10mm 0.7g 24rad/s 5e-5N*m 200GPa 1114g*mm^2 90deg 2ms; a bare number is SI;\n"
                 "  rpm and Hz count turns (1 Hz = 2*pi rad/s).\n");
    return 0;
}

/* ---------------------------------------------------------------- the table */

static const amph_command k_commands[] = {
    {"set", "NAME VALUE", "set a parameter; VALUE may carry a unit (10mm, 24rad/s, torque)", 2, 2, AMPH_ARG_PARAM,
     cmd_set},
    {"get", "NAME", "print a parameter: name, value, unit (typing NAME does the same)", 1, 1, AMPH_ARG_PARAM, cmd_get},
    {"list", "[PREFIX]", "list parameters (name, value, unit, range, doc), e.g. list foot", 0, 1, AMPH_ARG_PARAM,
     cmd_list},
    {"reset", "[NAME]", "reset one parameter, or all, to the default; the world is rebuilt", 0, 1, AMPH_ARG_PARAM,
     cmd_reset},
    {"run", "SECONDS", "simulate for SECONDS (the world is built or rebuilt first if needed)", 1, 1, AMPH_ARG_NONE,
     cmd_run},
    {"metrics", "", "measure the last run from its start + metrics.settle: speed, pitch, power, cot", 0, 0,
     AMPH_ARG_NONE, cmd_metrics},
    {"sweep", "NAME FROM TO STEP [settle S] [measure S] [out FILE.csv] [threads N]",
     "one fresh experiment per value of NAME, in parallel; a CSV to FILE or stdout", 4, 12, AMPH_ARG_PARAM,
     cmd_sweep},
    {"modes", "", "natural frequencies of Section 3 and of the simulated model, rad/s", 0, 0, AMPH_ARG_NONE,
     cmd_modes},
    {"source", "FILE", "run the commands of FILE, then go on (relative: here, then the script's directory)", 1, 1,
     AMPH_ARG_FILE, cmd_source},
    {"echo", "[TEXT...]", "print TEXT", 0, -1, AMPH_ARG_NONE, cmd_echo},
    {"help", "[COMMAND|NAME]", "list the commands, or explain one command or parameter", 0, 1, AMPH_ARG_NAME,
     cmd_help},
    {"snapshot", "FILE.png", "write the current frame as a PNG (render.*, camera.*)", 1, 1, AMPH_ARG_FILE,
     cmd_snapshot},
    {"record", "start FILE.mp4 | stop | FILE.mp4 SECONDS",
     "film the runs that follow into an H.264 MP4 at record.speed; the short form runs SECONDS", 1, 2,
     AMPH_ARG_FILE, cmd_record},
    {"quit", "", "stop (the REPL, or the script)", 0, 0, AMPH_ARG_NONE, cmd_quit},
};

size_t amph_command_count(void) { return sizeof k_commands / sizeof k_commands[0]; }

const amph_command *amph_command_at(size_t i) { return i < amph_command_count() ? &k_commands[i] : NULL; }

const amph_command *amph_command_find(const char *name) {
    for (size_t i = 0; i < amph_command_count(); i++)
        if (strcmp(k_commands[i].name, name) == 0) return &k_commands[i];
    return NULL;
}
