// SPDX-License-Identifier: MIT
// amphibox — the `plot` command (plot_cmd.h).
#include "plot_cmd.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "amph_modes.h"
#include "chart.h"
#include "chart_plplot.h"
#include "heatmap.h"
#include "console.h"
#include "file_sink.h"
#include "amph_units.h"

static int is_option(const char *w) {
    return !strcmp(w, "from") || !strcmp(w, "to") || !strcmp(w, "out") || !strcmp(w, "title") ||
           !strcmp(w, "size") || !strcmp(w, "by") || !strcmp(w, "mean");
}

/* The chart's default name: the CSV's with .png for .csv. */
static void default_out(char *out, size_t cap, const char *csv) {
    size_t n = strlen(csv);
    if (n > 4 && !strcasecmp(csv + n - 4, ".csv")) snprintf(out, cap, "%.*s.png", (int)(n - 4), csv);
    else snprintf(out, cap, "%s.png", csv);
}

/* size WxH's value into *w, *h. */
static int parse_size(const char *v, int *w, int *h, amph_err *err) {
    char tail;
    if (sscanf(v, "%dx%d%c", w, h, &tail) != 2 || *w < 320 || *h < 180 || *w > 8192 || *h > 8192)
        return amph_errf(err, "size: '%s' is not WxH in pixels, 320x180 to 8192x8192", v);
    return 0;
}

/* The picture's path (out, or the CSV's name with .png) checked and put
   where the console writes, and its format ("png" or "svg") into *format;
   what says what it is ("a chart"). */
static int picture_out(amph_console *c, char *out, size_t cap, const char *csv, const char *what, const char **format,
                       amph_err *err) {
    if (!out[0]) default_out(out, cap, csv);
    size_t n = strlen(out);
    *format = n > 4 && !strcasecmp(out + n - 4, ".svg") ? "svg" : "png";
    char why[64];
    snprintf(why, sizeof why, "%s is written as PNG or SVG", what);
    if (strcmp(out, "-") && amph_output_check_extension(out, !strcmp(*format, "svg") ? ".svg" : ".png", why, err) != 0)
        return -1;
    char where[4096];
    if (amph_console_output_path(c, out, where, sizeof where, err) != 0) return -1;
    snprintf(out, cap, "%s", where);
    return 0;
}

static int cmd_plot(amph_console *c, int argc, char **argv, amph_err *err) {
    const char *csv = argv[1];
    int i = 2;
    const char *cols[1 + AMPH_CHART_MAX_SERIES];
    int ncols = 0;
    for (; i < argc && !is_option(argv[i]); i++) {
        if (ncols == 1 + AMPH_CHART_MAX_SERIES)
            return amph_errf(err, "at most %d columns against X", AMPH_CHART_MAX_SERIES);
        cols[ncols++] = argv[i];
    }
    if (ncols < 2) return amph_errf(err, "usage: plot FILE.csv X Y... [from X0] [to X1] [by COLUMN] [mean COLUMN] [out FILE.png|svg] [title TEXT] [size WxH]");
    double from = -INFINITY, to = INFINITY;
    char out[4096] = "", title[256] = "";
    const char *by = NULL, *mean = NULL;
    int w = 1280, h = 720;
    for (; i < argc; i += 2) {
        const char *opt = argv[i];
        if (!is_option(opt))
            return amph_errf(err, "unknown option '%s' (from X0, to X1, by COLUMN, mean COLUMN, out FILE.png|svg, title TEXT, size WxH)", opt);
        if (i + 1 >= argc) return amph_errf(err, "option '%s' needs a value", opt);
        const char *v = argv[i + 1];
        if (!strcmp(opt, "from") || !strcmp(opt, "to")) {
            char *end;
            double x = strtod(v, &end);
            if (end == v || *end || !isfinite(x)) return amph_errf(err, "%s: '%s' is not a number", opt, v);
            if (!strcmp(opt, "from")) from = x; else to = x;
        } else if (!strcmp(opt, "out")) {
            snprintf(out, sizeof out, "%s", v);
        } else if (!strcmp(opt, "by")) {
            by = v;
        } else if (!strcmp(opt, "mean")) {
            mean = v;
        } else if (!strcmp(opt, "title")) {
            snprintf(title, sizeof title, "%s", v);
        } else if (parse_size(v, &w, &h, err) != 0) {
            return -1;
        }
    }
    if (!(from <= to)) return amph_errf(err, "from %g is after to %g", from, to);
    const char *format;
    if (picture_out(c, out, sizeof out, csv, "a chart", &format, err) != 0) return -1;
    amph_chart ch;
    if (amph_chart_from_csv_over(&ch, csv, cols[0], cols + 1, ncols - 1, by, mean, from, to, err) != 0) return -1;
    if (title[0]) {
        snprintf(ch.title, sizeof ch.title, "%s", title);
    } else {
        const char *base = strrchr(csv, '/');
        snprintf(ch.title, sizeof ch.title, "%s", base ? base + 1 : csv);
    }
    /* a sweep over the motor's speed: where the simulated model's heave and
       pitch resonate, or on the ground its legs' twist (modes, for the model
       as configured now) */
    if (!strcmp(ch.xname, "motor.omega")) {
        amph_modes md;
        amph_modes_compute(amph_console_spec(c), &md);
        char label[64];
        if (amph_console_spec(c)->start == AMPH_START_GROUND) {
            /* on the ground: the legs' twist (robot.rigid 0) */
            snprintf(label, sizeof label, "sim.twist %.1f", md.sim_twist);
            if (isfinite(md.sim_twist) && !amph_console_spec(c)->rigid && md.sim_twist >= ch.x[0] &&
                md.sim_twist <= ch.x[ch.n - 1])
                amph_chart_add_line(&ch, md.sim_twist, label, NULL);
        } else {
            snprintf(label, sizeof label, "sim.pitch %.1f", md.sim_pitch);
            if (isfinite(md.sim_pitch)) amph_chart_add_line(&ch, md.sim_pitch, label, NULL);
            snprintf(label, sizeof label, "sim.heave %.1f", md.sim_heave);
            if (isfinite(md.sim_heave)) amph_chart_add_line(&ch, md.sim_heave, label, NULL);
        }
    }
    char then[4400], prov[16384];
    if (amph_console_command_text(argc, argv, then, sizeof then) == 0 &&
        amph_console_provenance(c, then, prov, sizeof prov) == 0)
        ch.comment = prov;
    int rc = amph_chart_write(&ch, format, out, w, h, err);
    if (rc == 0) {
        FILE *note = strcmp(out, "-") ? amph_console_out(c) : amph_console_errout(c);
        fprintf(note, "plot: wrote %s (%dx%d, %zu points", out, w, h, ch.n);
        for (int s = 0; s < ch.nseries; s++)
            if (ch.s[s].shaded)
                fprintf(note, "; %s forward %.4g N*s, backward %.4g N*s over %d turns", ch.s[s].name,
                        ch.s[s].impulse_fwd, ch.s[s].impulse_back, ch.turns);
        fprintf(note, ")\n");
    }
    amph_chart_free(&ch);
    return rc;
}

static int cmd_map(amph_console *c, int argc, char **argv, amph_err *err) {
    const char *usage = "usage: map FILE.csv[,FILE.csv...] X Y Z [share] [by COLUMN[,COLUMN...]] [names A|B|...] "
                        "[out FILE.png|svg] [title TEXT] [size WxH]";
    if (argc < 5) return amph_errf(err, "%s", usage);
    const char *csv = argv[1], *x = argv[2], *y = argv[3], *z = argv[4], *by = NULL, *names = NULL;
    int i = 5, mode = AMPH_HEATMAP_MEAN;
    if (i < argc && !strcmp(argv[i], "share")) mode = AMPH_HEATMAP_FINITE, i++;
    char out[4096] = "", title[256] = "";
    int w = 1280, h = 720;
    for (; i < argc; i += 2) {
        const char *opt = argv[i];
        if (strcmp(opt, "by") && strcmp(opt, "out") && strcmp(opt, "title") && strcmp(opt, "size") && strcmp(opt, "names"))
            return amph_errf(err, "unknown option '%s' (share, by COLUMN, names A|B|..., out FILE.png|svg, title TEXT, "
                                  "size WxH)", opt);
        if (i + 1 >= argc) return amph_errf(err, "option '%s' needs a value", opt);
        const char *v = argv[i + 1];
        if (!strcmp(opt, "by")) {
            by = v;
        } else if (!strcmp(opt, "names")) {
            names = v;
        } else if (!strcmp(opt, "out")) {
            snprintf(out, sizeof out, "%s", v);
        } else if (!strcmp(opt, "title")) {
            snprintf(title, sizeof title, "%s", v);
        } else if (parse_size(v, &w, &h, err) != 0) {
            return -1;
        }
    }
    char first[4096];
    snprintf(first, sizeof first, "%.*s", (int)strcspn(csv, ","), csv);
    const char *format;
    if (picture_out(c, out, sizeof out, first, "a map", &format, err) != 0) return -1;
    static _Thread_local amph_heatmap m; /* large: not on the stack */
    if (amph_heatmap_from_csv(&m, csv, x, y, z, mode, by, err) != 0) return -1;
    if (names && amph_heatmap_name_panels(&m, names, err) != 0) {
        amph_heatmap_free(&m);
        return -1;
    }
    if (title[0]) {
        snprintf(m.title, sizeof m.title, "%s", title);
    } else {
        const char *base = strrchr(first, '/');
        snprintf(m.title, sizeof m.title, "%.200s", base ? base + 1 : first);
    }
    char then[4400], prov[16384];
    if (amph_console_command_text(argc, argv, then, sizeof then) == 0 &&
        amph_console_provenance(c, then, prov, sizeof prov) == 0)
        m.comment = prov;
    int rc = amph_heatmap_write(&m, format, out, w, h, err);
    if (rc == 0) {
        FILE *note = strcmp(out, "-") ? amph_console_out(c) : amph_console_errout(c);
        fprintf(note, "map: wrote %s (%dx%d, %d panels of %d x %d cells)\n", out, w, h, m.npanels, m.nx, m.ny);
    }
    amph_heatmap_free(&m);
    return rc;
}

static const amph_command k_plot_commands[] = {
    {"plot", "FILE.csv X Y... [from X0] [to X1] [by COLUMN] [mean COLUMN] [out FILE.png|svg] [title TEXT] [size WxH]",
     "chart columns of a sweep's or a trace's CSV with PLplot (PNG or SVG), a curve per value of COLUMN with by, "
     "the rows that differ only in COLUMN averaged with mean", 3, 24, AMPH_ARG_FILE, cmd_plot, AMPH_CMD_PAGE | AMPH_CMD_READS | AMPH_CMD_WRITES},
    {"map", "FILE.csv[,FILE.csv...] X Y Z [share] [by COLUMN[,COLUMN...]] [names A|B|...] [out FILE.png|svg] "
            "[title TEXT] [size WxH]",
     "heat map of grid sweeps' CSVs: Z in each cell of X and Y (the mean of the rows there, or with share the "
     "fraction whose Z is finite, such as cross_t), a panel per file and value of the by columns", 4, 15, AMPH_ARG_FILE,
     cmd_map, AMPH_CMD_PAGE | AMPH_CMD_READS | AMPH_CMD_WRITES},
};

int amph_plot_register(amph_console *c, amph_err *err) {
    return amph_console_add_commands(c, k_plot_commands, sizeof k_plot_commands / sizeof k_plot_commands[0], err);
}
