// SPDX-License-Identifier: MIT
// amphibox — the console's core commands: parameters, running, metrics,
// modes, scripts and help. One row per command; a command's function sees
// only console.h. Other modules register their own rows the same way
// (sweep_cmd.c, and the film's in the renderer layer).
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "amph_hydro.h"
#include "amph_modes.h"
#include "console.h"
#include "amph_units.h"

/* ---------------------------------------------------------------- helpers */

/// Formats a value of p: reals with %.9g, others as the table does.
static void format_number(const amph_param *p, double v, char *buf, size_t n) {
    if (p->kind == AMPH_REAL)
        snprintf(buf, n, "%.9g", v);
    else
        amph_param_format_number(p, v, buf, n);
}

/// Formats a parameter's current value.
static void format_value(const amph_console *c, const amph_param *p, char *buf, size_t n) {
    amph_console_param_text(c, p, 0, buf, n);
}

/// Looks up a parameter, failing with a suggestion.
static const amph_param *find_param(const amph_console *c, const char *name, amph_err *err) {
    const amph_param *p = amph_console_param_find(c, name);
    if (p) return p;
    const char *s = amph_console_suggest(c, name, AMPH_SUGGEST_PARAMS);
    if (s)
        amph_errf(err, "unknown parameter '%s' (did you mean '%s'?)", name, s);
    else
        amph_errf(err, "unknown parameter '%s' (list shows them all)", name);
    return NULL;
}

static void put_metric(FILE *out, const char *name, double v, const char *unit) {
    if (isnan(v))
        fprintf(out, "%s nan %s\n", name, unit);
    else
        fprintf(out, "%s %.6g %s\n", name, v, unit);
}

/* ---------------------------------------------------------------- parameters */

static int cmd_set(amph_console *c, int argc, char **argv, amph_err *err) {
    const amph_param *p = find_param(c, argv[1], err);
    if (!p) return -1;
    if (amph_param_is_shape_row(p) && amph_param_choice(p, argv[2]) < 0) return amph_console_set_foot_file(c, p, argv[2], err);
    if (amph_param_is_shape_row(p) && amph_param_choice(p, argv[2]) == AMPH_SHAPE_FILE)
        return amph_errf(err, "%s: give the outline's .foot file instead of 'file'", p->name);
    double v;
    if (amph_param_parse(p, argv[2], &v, err) != 0) return -1;
    return amph_console_set_param(c, p, v, err);
}

static int cmd_get(amph_console *c, int argc, char **argv, amph_err *err) {
    const amph_param *p = find_param(c, argv[1], err);
    if (!p) return -1;
    char val[300];
    FILE *out = amph_console_out(c);
    if (amph_console_param_is_physics(p) && amph_param_feet_differ(amph_console_spec(c), p)) {
        /* the feet differ: each one */
        for (int i = 0; i < 2; i++) {
            const amph_param *q = amph_param_foot_row(p, i);
            format_value(c, q, val, sizeof val);
            fprintf(out, "%s %s %s\n", q->name, val, q->unit);
        }
        return 0;
    }
    format_value(c, p, val, sizeof val);
    fprintf(out, "%s %s %s\n", p->name, val, p->unit);
    return 0;
}

/// One row of `list`.
static void list_row(const amph_console *c, const amph_param *p, FILE *out) {
    char val[300], range[160];
    format_value(c, p, val, sizeof val);
    amph_param_format_range(p, range, sizeof range);
    fprintf(out, "%-20s %-12s %-10s %-24s %s\n", p->name, val, p->unit, range, p->doc);
}

static int cmd_list(amph_console *c, int argc, char **argv, amph_err *err) {
    const char *prefix = argc > 1 ? argv[1] : "";
    size_t pl = strlen(prefix);
    FILE *out = amph_console_out(c);
    int shown = 0;
    for (size_t i = 0; i < amph_console_param_count(c); i++) {
        const amph_param *p = amph_console_param_at(c, i);
        if (strncmp(p->name, prefix, pl) != 0) continue;
        /* the feet: one row for both while they agree, else one for each;
           a prefix that names one foot lists that foot's rows */
        if (amph_console_param_is_physics(p) && amph_param_foot_of(p) >= 0) {
            const int one_foot = strncmp(prefix, "foot.front", 10) == 0 || strncmp(prefix, "foot.hind", 9) == 0;
            if (!one_foot) continue;
        } else if (amph_console_param_is_physics(p) && p->offset2 &&
                   amph_param_feet_differ(amph_console_spec(c), p)) {
            list_row(c, amph_param_foot_row(p, AMPH_FOOT_FRONT), out);
            list_row(c, amph_param_foot_row(p, AMPH_FOOT_HIND), out);
            shown += 2;
            continue;
        }
        list_row(c, p, out);
        shown++;
    }
    if (shown == 0) {
        const char *s = amph_console_suggest(c, prefix, AMPH_SUGGEST_PARAMS);
        if (s) return amph_errf(err, "no parameter starts with '%s' (did you mean '%s'?)", prefix, s);
        return amph_errf(err, "no parameter starts with '%s'", prefix);
    }
    return 0;
}

static int cmd_reset(amph_console *c, int argc, char **argv, amph_err *err) {
    const amph_param *p = NULL;
    if (argc > 1 && !(p = find_param(c, argv[1], err))) return -1;
    amph_console_reset(c, p);
    return 0;
}

/* ---------------------------------------------------------------- simulation */

static int cmd_run(amph_console *c, int argc, char **argv, amph_err *err) {
    double seconds;
    if (amph_value_parse(argv[1], "SECONDS", "s", &seconds, err) != 0) return -1;
    return amph_console_run(c, seconds, err);
}

static int cmd_step(amph_console *c, int argc, char **argv, amph_err *err) {
    char *end;
    errno = 0;
    double n = strtod(argv[1], &end);
    if (end == argv[1] || *end || errno || !(n >= 1.0) || n != floor(n) || n > AMPH_CONSOLE_MAX_RUN_STEPS)
        return amph_errf(err, "N must be a whole number of steps from 1 to %.0f, got '%s'", AMPH_CONSOLE_MAX_RUN_STEPS,
                         argv[1]);
    /* N steps of the step the world will take (a rebuild first may change it) */
    return amph_console_run(c, n * amph_console_spec(c)->dt, err);
}

static int cmd_metrics(amph_console *c, int argc, char **argv, amph_err *err) {
    amph_metrics m;
    if (amph_console_metrics(c, &m, err) != 0) return -1;
    FILE *out = amph_console_out(c);
    fprintf(out, "window %.6g..%.6g s\n", m.t0, m.t1);
    fprintf(out, "periods %d -\n", m.periods);
    for (size_t i = 0; i < amph_metric_count(); i++) {
        const amph_metric_def *d = amph_metric_at(i);
        if (d->optional && isnan(amph_metric_value(&m, d))) continue;
        put_metric(out, d->name, amph_metric_value(&m, d), d->unit);
    }
    return 0;
}

/* One foot's line of `where`: where it is, on what, and whether wet. */
static void where_foot(FILE *out, const char *name, const amph_foot_forces *f) {
    static const char *contact[3] = {"in flight", "on the ground (sticking)", "on the ground (slipping)"};
    const int k = f->contact >= 0.0 && f->contact <= 2.0 ? (int)f->contact : 0;
    fprintf(out, "%s foot: x %.4f m, %s, %s, %s\n", name, f->px, contact[k],
            f->in_water ? "in the water" : "out of the water", f->wet > 0.0 ? "wet" : "dry");
}

static int cmd_where(amph_console *c, int argc, char **argv, amph_err *err) {
    (void)argc, (void)argv;
    const amph_sim *s = amph_console_world(c, err); /* built first if needed: where it starts */
    if (!s) return -1;
    amph_state st;
    amph_sim_state(s, &st);
    FILE *out = amph_console_out(c);
    fprintf(out, "t %.4g s: centre of mass x %.4f m, y %.4f m, pitch %.2f deg\n", st.t, st.com_x, st.com_y,
            st.pitch * 180.0 / M_PI);
    where_foot(out, "front", &st.front);
    where_foot(out, "hind", &st.hind);
    /* the shore lines: where each body of water meets the ground */
    const amph_terrain *t = &amph_sim_model(s)->terrain;
    for (int i = 0; i < t->nwater; i++) {
        double x0 = INFINITY, x1 = -INFINITY;
        for (int k = 0; k < t->water[i].n; k++) x0 = fmin(x0, t->water[i].p[k][0]), x1 = fmax(x1, t->water[i].p[k][0]);
        fprintf(out, "water: x %.4g m to %.4g m (its shore lines)\n", x0, x1);
    }
    return 0;
}

static int cmd_modes(amph_console *c, int argc, char **argv, amph_err *err) {
    amph_modes md;
    amph_modes_compute(amph_console_spec(c), &md);
    const struct {
        const char *name;
        double v;
    } rows[] = {
        {"ground.twist", md.ground_twist},     {"ground.heave", md.ground_heave},
        {"ground.pitch", md.ground_pitch},     {"floating.heave", md.floating_heave},
        {"floating.pitch", md.floating_pitch}, {"sim.heave", md.sim_heave},
        {"sim.pitch", md.sim_pitch},           {"sim.twist", md.sim_twist},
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

/* A foot like foot 0 of m with outline o (named name): its geometry into
   *g and its water's constants into *hc. 0, or -1 when it cannot be made. */
static int foot_like(const amph_spec *m, const amph_outline *o, const char *name, amph_robot_geom *g,
                     amph_hydro_coef *hc) {
    amph_spec mm = *m;
    amph_spec_set_foot_outline(&mm, -1, o, name, NULL);
    if (amph_robot_geometry(&mm, g, NULL) != 0) return -1;
    amph_hydro_coef_of_foot(&mm, AMPH_FOOT_FRONT, &g->foot[0], hc);
    return 0;
}

/* One row of `drag`: the geometric model on outline o of a foot like foot
   0 of m, at the draft where it carries `weight` (or the whole outline
   under, weight < 0). */
static void drag_row(FILE *out, const char *name, const amph_spec *m, const amph_outline *o, double weight,
                     const char *published) {
    amph_robot_geom g;
    amph_hydro_coef hc;
    if (foot_like(m, o, name, &g, &hc) != 0) return;
    double pts[AMPH_OUTLINE_MAX][2];
    for (int k = 0; k < o->n; k++) pts[k][0] = o->p[k][0], pts[k][1] = o->p[k][1];
    const double height = 2.0 * g.foot[0].r1;
    double draft = weight < 0.0 ? 1.5 * height : amph_hydro_draft_for(&hc, (const double(*)[2])pts, o->n, weight);
    if (isnan(draft)) {
        fprintf(out, "%-14s sinks (holds %.3g N fully under, less than %.3g N)\n", name,
                m->water_rho * m->g * g.foot[0].length * g.foot[0].area, weight);
        return;
    }
    amph_hydro_calibration cal;
    /* whole outline under: reference areas the outline's height and width */
    amph_hydro_calibrate(&hc, (const double(*)[2])pts, o->n, draft, &cal);
    if (weight < 0.0) {
        const double kx = draft / height;
        fprintf(out, "%-30s %6.2f %6.2f    %s\n", name, cal.cx_fwd * kx, cal.cx_back * kx, published);
        return;
    }
    /* (+ 0.0: no "-0.000" for a symmetric foot's zero) */
    fprintf(out, "%-14s %7.2f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f\n", name, 1e3 * draft, cal.cx_fwd + 0.0,
            cal.cx_back + 0.0, cal.cy_up + 0.0, cal.cy_down + 0.0, round(cal.cl_up * 1e3) / 1e3 + 0.0,
            round(cal.cl_down * 1e3) / 1e3 + 0.0);
}

/* One row of `drag`'s radiation table: the potential model's coefficients
   of outline o (a foot like foot 0 of m) level at the draft where it
   carries `weight`, at omega, per foot (times rho L_p), pitch about the
   leg's end. */
static void radiation_row(FILE *out, const char *name, const amph_spec *m, const amph_outline *o, double weight,
                          double omega) {
    amph_robot_geom g;
    amph_hydro_coef hc;
    if (foot_like(m, o, name, &g, &hc) != 0) return;
    const amph_foot_geom *fg = &g.foot[0];
    const double draft = amph_hydro_draft_for(&hc, (const double(*)[2])fg->outline, fg->n_outline, weight);
    amph_radiation r;
    if (isnan(draft) || amph_hydro_radiation((const double(*)[2])fg->outline, fg->n_outline, draft, 0.0, -m->L_v,
                                             omega, m->g, AMPH_RADIATION_PANELS, 1, &r) != 0) {
        fprintf(out, "%-14s (no single wetted contour at its draft)\n", name);
        return;
    }
    const double s = m->water_rho * fg->length;
    /* a symmetric outline's couplings print as 0, not -0.000 */
    const double a13 = 1e3 * s * r.a[0][1], b13 = 1e3 * s * r.b[0][1];
    fprintf(out, "%-14s %7.2f %7.3f %7.3f %7.3f %7.1f %7.1f %7.1f %7.3f\n", name, 1e3 * r.beam, 1e3 * s * r.a[0][0],
            1e3 * s * r.a[1][1], fabs(a13) < 5e-4 ? 0.0 : a13, 1e3 * s * r.b[0][0], 1e3 * s * r.b[1][1],
            fabs(b13) < 0.05 ? 0.0 : b13, 1e7 * s * r.a[2][2]);
}

static int cmd_drag(amph_console *c, int argc, char **argv, amph_err *err) {
    const amph_spec *m = amph_console_spec(c);
    FILE *out = amph_console_out(c);
    amph_robot_geom g;
    if (amph_robot_geometry(m, &g, err) != 0) return -1;
    /* each foot carries half the robot, as at rest */
    const double weight = 0.5 * g.m_tot * m->g;
    fprintf(out, "geometric water model (C_w %.2f cos^6 windward, C_b %.2f |cos| leeward), each foot level at the "
                 "draft that carries half of %.4g g, 0.1 m/s;\n", AMPH_HYDRO_CW, AMPH_HYDRO_CB, 1e3 * g.m_tot);
    fprintf(out, "reference areas as Section 4: L_p x draft (c_x, c_l), L_p x r2,eq (c_y); shapes at the front foot's "
                 "r1, r2, attach\n");
    fprintf(out, "%-14s %7s %7s %7s %7s %7s %7s %7s\n", "shape", "draft", "cx_fwd", "cx_back", "cy_up", "cy_down",
            "cl_up", "cl_down");
    fprintf(out, "%-14s %7s\n", "", "mm");
    fprintf(out, "%-14s %7.2f %7.3f %7.3f %7.3f %7.3f %7.3f %7.3f\n", "paper (Sec. 4)",
            1e3 * amph_robot_static_draft(&g, m->water_rho), m->foot[0].cx_fwd,
            m->foot[0].cx_back, m->foot[0].cy_fwd, m->foot[0].cy_back, m->foot[0].cl, m->foot[0].cl);
    const amph_foot_spec *f = &m->foot[0];
    amph_outline o;
    for (int s = 0; s < AMPH_SHAPE_FILE; s++) {
        if (amph_outline_builtin(s, f->r1, f->r2, f->attach, &o, NULL) != 0) continue;
        drag_row(out, amph_foot_shape_name(s), m, &o, weight, "");
    }
    for (int i = 0; i < 2; i++)
        if (m->foot[i].shape == AMPH_SHAPE_FILE) {
            const char *slash = strrchr(m->foot_file[i], '/');
            drag_row(out, slash ? slash + 1 : m->foot_file[i], m, &m->foot_outline[i], weight, "");
        }
    /* whole outlines in open water against bluff-body tables (Hoerner,
       Fluid-Dynamic Drag, 1965, ch. 3: two-dimensional bodies at
       Re ~ 1e4..1e5) */
    /* the potential model's radiation at the frequency it would take */
    amph_spec pm = *m;
    pm.water_model = AMPH_WATER_POTENTIAL;
    amph_model cm;
    amph_err why = {{0}};
    if (amph_compile(&pm, &cm, &why) == 0) {
        fprintf(out, "potential water model: radiation (panel method, %d panels) at %.2f rad/s (water.omega %s), the same "
                     "drafts, per foot (x rho L_p), pitch about the leg's end;\n",
                AMPH_RADIATION_PANELS, cm.water.omega,
                m->water_omega > 0.0 ? "as set" : m->motor_mode == AMPH_MOTOR_SPEED ? "0: the motor's speed"
                                                                               : "0: the heave frequency afloat");
        fprintf(out, "its drag is the table above's c_x and c_y without c_l\n");
        fprintf(out, "%-14s %7s %7s %7s %7s %7s %7s %7s %7s\n", "shape", "beam", "a11", "a33", "a13", "b11", "b33",
                "b13", "a55");
        fprintf(out, "%-14s %7s %7s %7s %7s %7s %7s %7s %7s\n", "", "mm", "g", "g", "g", "mN*s/m", "mN*s/m", "mN*s/m",
                "g*cm^2");
        for (int s = 0; s < AMPH_SHAPE_FILE; s++) {
            if (amph_outline_builtin(s, f->r1, f->r2, f->attach, &o, NULL) != 0) continue;
            radiation_row(out, amph_foot_shape_name(s), m, &o, weight, cm.water.omega);
        }
        for (int i = 0; i < 2; i++)
            if (m->foot[i].shape == AMPH_SHAPE_FILE) {
                const char *slash = strrchr(m->foot_file[i], '/');
                radiation_row(out, slash ? slash + 1 : m->foot_file[i], m, &m->foot_outline[i], weight, cm.water.omega);
            }
    } else {
        fprintf(out, "potential water model: %s\n", why.msg);
    }
    fprintf(out, "whole outline under water, drag on its frontal height   fwd   back    published (2-D, Hoerner 1965)\n");
    amph_outline plate = {.n = 4, .p = {{-0.001, -0.01}, {0.001, -0.01}, {0.001, 0.01}, {-0.001, 0.01}}, .line = {0}};
    drag_row(out, "flat plate, t = h/10", m, &plate, -1.0, "1.98 both ways (long flat plate at 90 deg)");
    if (amph_outline_builtin(AMPH_SHAPE_D, 0.01, 0.01, 0.5, &o, NULL) == 0)
        drag_row(out, "half-cylinder (r1 = r2)", m, &o, -1.0,
                 "1.20 round side first, 2.30 flat side first (hollow half-tube)");
    return 0;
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
    format_value(c, p, val, sizeof val);
    amph_param_format_range(p, range, sizeof range);
    format_number(p, p->def, def, sizeof def);
    FILE *out = amph_console_out(c);
    const char *when = amph_console_param_is_physics(p) ? amph_param_takes_effect(p) : "";
    fprintf(out, "%s = %s%s%s, %s %s%s%s, default %s%s%s%s%s\n", p->name, val, sp, unit,
            p->kind == AMPH_ENUM ? "one of" : "range", range, p->kind == AMPH_ENUM ? "" : sp,
            p->kind == AMPH_ENUM ? "" : unit, def, sp, unit, when[0] ? ", " : "", when);
    fprintf(out, "  %s\n", p->doc);
}

static int cmd_help(amph_console *c, int argc, char **argv, amph_err *err) {
    FILE *out = amph_console_out(c);
    if (argc > 1) {
        const amph_command *cmd = amph_console_command_find(c, argv[1]);
        if (cmd) {
            char what[160];
            fprintf(out, "%s%s%s\n  %s\n  (%s)\n", cmd->name, cmd->usage[0] ? " " : "", cmd->usage, cmd->doc,
                    amph_command_flags_text(cmd->flags, what, sizeof what));
            return 0;
        }
        const amph_param *p = amph_console_param_find(c, argv[1]);
        if (p) {
            help_param(c, p);
            return 0;
        }
        const char *s = amph_console_suggest(c, argv[1], AMPH_SUGGEST_COMMANDS | AMPH_SUGGEST_PARAMS);
        if (s) return amph_errf(err, "no command or parameter '%s' (did you mean '%s'?)", argv[1], s);
        return amph_errf(err, "no command or parameter '%s'", argv[1]);
    }
    fprintf(out, "commands (one a line or separated by ';'; '#' starts a comment):\n");
    for (size_t i = 0; i < amph_console_command_count(c); i++) {
        const amph_command *cmd = amph_console_command_at(c, i);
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
     cmd_set, AMPH_CMD_PAGE},
    {"get", "NAME", "print a parameter: name, value, unit (typing NAME does the same)", 1, 1, AMPH_ARG_PARAM, cmd_get, AMPH_CMD_PAGE},
    {"list", "[PREFIX]", "list parameters (name, value, unit, range, doc), e.g. list foot", 0, 1, AMPH_ARG_PARAM,
     cmd_list, AMPH_CMD_PAGE},
    {"reset", "[NAME]", "reset one parameter, or all (and rebuild the world), to the default", 0, 1, AMPH_ARG_PARAM,
     cmd_reset, AMPH_CMD_PAGE},
    {"run", "SECONDS", "simulate for SECONDS (the world is built or rebuilt first if needed)", 1, 1, AMPH_ARG_NONE,
     cmd_run, AMPH_CMD_PAGE | AMPH_CMD_LONG},
    {"step", "N", "simulate N steps of sim.dt (a run of N steps; in live mode also while paused)", 1, 1, AMPH_ARG_NONE,
     cmd_step, AMPH_CMD_PAGE | AMPH_CMD_LONG},
    {"metrics", "", "measure the last run from its start + metrics.settle: speed, pitch, power, cot", 0, 0,
     AMPH_ARG_NONE, cmd_metrics, AMPH_CMD_PAGE},
    {"modes", "", "natural frequencies of Section 3 and of the simulated model, rad/s", 0, 0, AMPH_ARG_NONE,
     cmd_modes, AMPH_CMD_PAGE},
    {"where", "",
     "where the robot is now (or starts): its centre of mass, each foot on what and whether wet, the shore lines", 0,
     0, AMPH_ARG_NONE, cmd_where, AMPH_CMD_PAGE},
    {"drag", "", "the geometric water model's drag and lift coefficients for each built-in foot (its calibration)", 0,
     0, AMPH_ARG_NONE, cmd_drag, AMPH_CMD_PAGE},
    {"source", "FILE", "run the commands of FILE, then go on (relative: here, then the script's directory)", 1, 1,
     AMPH_ARG_FILE, cmd_source, AMPH_CMD_PAGE | AMPH_CMD_READS},
    {"echo", "[TEXT...]", "print TEXT", 0, -1, AMPH_ARG_NONE, cmd_echo, AMPH_CMD_PAGE},
    {"help", "[COMMAND|NAME]", "list the commands, or explain one command or parameter", 0, 1, AMPH_ARG_NAME,
     cmd_help, AMPH_CMD_PAGE},
    {"quit", "", "stop (the REPL, or the script)", 0, 0, AMPH_ARG_NONE, cmd_quit, AMPH_CMD_CONSOLE},
};

int amph_console_core_register(amph_console *c, amph_err *err) {
    return amph_console_add_commands(c, k_commands, sizeof k_commands / sizeof k_commands[0], err);
}
