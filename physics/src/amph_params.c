// SPDX-License-Identifier: MIT
// amphibox — the one parameter table. Defaults are Table 1 of the reference
// paper (Section 2) and the coefficients of Section 4; everything is SI.
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amph_model.h"
#include "amph_spec.h"
#include "amph_robot.h"

const char *amph_version(void) { return AMPH_VERSION_STRING; }

int amph_errf(amph_err *err, const char *fmt, ...) {
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return -1;
}

#define REAL(...) AMPH_ROW_REAL(amph_spec, __VA_ARGS__)
#define REAL_T(...) AMPH_ROW_REAL_T(amph_spec, __VA_ARGS__)
#define INT(...) AMPH_ROW_INT(amph_spec, __VA_ARGS__)
#define BOOL(...) AMPH_ROW_BOOL(amph_spec, __VA_ARGS__)
#define ENUM(...) AMPH_ROW_ENUM(amph_spec, __VA_ARGS__)
/* a real row that no world reads (see amph_param.no_world) */
#define REAL_NO_WORLD(name, unit, f, def, lo, hi, doc) \
    {name, unit, AMPH_REAL, offsetof(amph_spec, f), def, lo, hi, 0, NULL, doc, 0, 1, 0, 0}

/* A foot row three times: foot.X sets both feet (and reads the front one),
   foot.front.X and foot.hind.X one each. */
#define FOOT_ROWS(fld, unit, kind, def, lo, hi, tlo, thi, rb, choices, doc)                                      \
    {"foot." #fld, unit, kind, offsetof(amph_spec, foot[0].fld), def, lo, hi, rb, choices, doc " (both feet)",    \
     offsetof(amph_spec, foot[1].fld), 0, tlo, thi},                                                             \
        {"foot.front." #fld, unit, kind, offsetof(amph_spec, foot[0].fld), def, lo, hi, rb, choices,              \
         doc " (front foot)", 0, 0, tlo, thi},                                                                     \
        {"foot.hind." #fld, unit, kind, offsetof(amph_spec, foot[1].fld), def, lo, hi, rb, choices,               \
         doc " (hind foot)", 0, 0, tlo, thi}
#define FOOT_REAL(fld, unit, def, lo, hi, rb, doc) FOOT_ROWS(fld, unit, AMPH_REAL, def, lo, hi, 0, 0, rb, NULL, doc)
/* a foot row with its typical range */
#define FOOT_REAL_T(fld, unit, def, lo, hi, tlo, thi, rb, doc) \
    FOOT_ROWS(fld, unit, AMPH_REAL, def, lo, hi, tlo, thi, rb, NULL, doc)
#define FOOT_ENUM(fld, def, choices, n, rb, doc) FOOT_ROWS(fld, "-", AMPH_ENUM, def, 0, (n) - 1, 0, 0, rb, choices, doc)

static const amph_param k_params[] = {
    /* motor */
    ENUM("motor.mode", motor_mode, AMPH_MOTOR_SPEED, "speed|torque", 2, 0,
         "speed: constant eccentric speed motor.omega; torque: constant torque motor.torque"),
    REAL_T("motor.omega", "rad/s", motor_omega, 24.0, -500.0, 500.0, -60.0, 60.0, 0,
         "eccentric speed relative to the body in speed mode, + counterclockwise (front foot at +x)"),
    REAL_T("motor.torque", "N*m", motor_torque, 5e-5, -0.01, 0.01, -5e-4, 5e-4, 0,
         "constant motor torque in torque mode, + counterclockwise"),
    REAL("motor.omega0", "rad/s", motor_omega0, 0.0, -500.0, 500.0, 1,
         "initial eccentric speed relative to the body in torque mode"),
    /* robot */
    REAL("robot.m_motor", "kg", m_motor, 3e-3, 1e-6, 1.0, 1, "motor mass, at the spine centre (Table 1)"),
    REAL("robot.m_spine", "kg", m_spine, 1e-3, 1e-6, 1.0, 1, "spine mass, uniform along L_h (Table 1)"),
    REAL("robot.m_leg", "kg", m_leg, 1e-3, 1e-6, 1.0, 1, "mass of each leg, uniform along L_v (Table 1)"),
    REAL("robot.L_v", "m", L_v, 0.075, 0.005, 1.0, 1, "leg length (Table 1)"),
    REAL("robot.L_h", "m", L_h, 0.085, 0.005, 1.0, 1, "spine length; also the body length of BL/s (Table 1)"),
    REAL("robot.k_theta", "N*m/rad", k_theta, 0.17, 1e-6, 1e3, 1,
         "leg-spine torsional stiffness (Section 3.1; robot.rigid 0)"),
    REAL("robot.c_theta", "N*m*s/rad", c_theta, 2e-5, 0.0, 1.0, 1,
         "leg-spine torsional damping (robot.rigid 0; not in the paper)"),
    REAL_NO_WORLD("robot.k_L", "N/m", k_L, 4.3e6, 1.0, 1e12, "axial leg stiffness k_s = k_L (Section 3.1; modes only)"),
    REAL("robot.I_top", "kg*m^2", I_top, 1.114e-6, 0.0, 1.0, 1,
         "moment of inertia of motor and spine about the spine centre (Table 1)"),
    REAL("robot.beam_a", "m", beam_a, 0.8e-3, 1e-5, 0.05, 1, "beam section thickness, in the plane (Table 1)"),
    REAL_NO_WORLD("robot.beam_b", "m", beam_b, 2e-3, 1e-5, 0.05, "beam section width, out of the plane (Table 1)"),
    REAL_NO_WORLD("robot.E", "Pa", beam_E, 200e9, 1e6, 1e13, "Young's modulus of the spring steel (Table 1)"),
    BOOL("robot.rigid", rigid, 1, 1, "1: beam, motor and feet are one rigid body (Section 4); 0: legs on soft joints"),
    /* rotor */
    REAL_T("rotor.m", "kg", rotor_m, 0.7e-3, 0.0, 1.0, 0.0, 3e-3, 1, "eccentric mass m_p (Table 1)"),
    REAL_T("rotor.r", "m", rotor_r, 0.025, 0.0, 0.5, 0.0, 0.05, 1, "eccentricity r_p (Table 1)"),
    REAL("rotor.angle0", "rad", rotor_angle0, -M_PI / 2, -2 * M_PI, 2 * M_PI, 1,
         "initial eccentric angle from the body's +x axis (-pi/2: hanging down)"),
    /* feet: each row three times, both feet (foot.X), front, hind */
    FOOT_ENUM(shape, AMPH_SHAPE_D, AMPH_FOOT_SHAPE_CHOICES, AMPH_SHAPE_COUNT, 1,
              "outline: d (the paper's D, flat face backward), d_reversed, rect, wedge_fwd, wedge_back, ellipse, plate, "
              "a .foot file, or an outline \"x y, x y, ...\" in mm"),
    FOOT_REAL_T(m, "kg", 0.4e-3, 1e-7, 1.0, 0.05e-3, 2e-3, 1, "mass m_f = m_h (Table 1)"),
    FOOT_REAL_T(r1, "m", 0.010, 1e-4, 0.02, 0.002, 0.02, 1, "half-height of a built-in outline: the D's flat face is 2 r1 (Table 1)"),
    FOOT_REAL_T(r2, "m", 0.007, 1e-4, 0.02, 0.001, 0.02, 1, "bulge of the D forward of its flat face; width of the other built-ins (Table 1)"),
    FOOT_REAL_T(length, "m", 0.090, 1e-3, 1.0, 0.02, 0.2, 1, "axial length L_p, out of the plane (Table 1)"),
    FOOT_REAL(attach, "-", 0.5, 0.0, 1.0, 1,
              "where the leg ends on a built-in outline, as a fraction of its height from the bottom"),
    FOOT_REAL_T(cx_fwd, "-", 1.15, 0.0, 100.0, 0.0, 3.0, 0, "paper model: horizontal drag coefficient moving forward c_x,f (Section 4)"),
    FOOT_REAL_T(cx_back, "-", 2.15, 0.0, 100.0, 0.0, 3.0, 0, "paper model: horizontal drag coefficient moving backward c_x,b (Section 4)"),
    FOOT_REAL_T(cy_fwd, "-", 0.8, 0.0, 100.0, 0.0, 3.0, 0, "paper model: vertical drag coefficient moving up c_y,f (Section 4)"),
    FOOT_REAL_T(cy_back, "-", 0.8, 0.0, 100.0, 0.0, 3.0, 0, "paper model: vertical drag coefficient moving down c_y,b (Section 4)"),
    FOOT_REAL_T(cl, "-", 0.045, 0.0, 100.0, 0.0, 0.5, 0, "paper model: lift coefficient under vertical flow c_l (eq 40)"),
    FOOT_REAL_T(friction, "-", 0.6, 0.0, 10.0, 0.0, 1.5, 1,
              "Coulomb friction of the dry foot; a contact's is sqrt(foot's x ground's), Box2D's rule"),
    FOOT_REAL_T(wet_friction, "-", 0.3, 0.0, 10.0, 0.0, 1.5, 0, "friction of the foot while wet (in the water, and after)"),
    FOOT_REAL(dry_time, "s", 60.0, 0.0, 1e4, 0, "how long a foot stays wet after leaving the water (the foam holds water)"),
    /* water */
    REAL_T("water.rho", "kg/m^3", water_rho, 1000.0, 1.0, 2e4, 700.0, 1400.0, 1, "water density"),
    ENUM("water.model", water_model, AMPH_WATER_PAPER, "paper|none|geometric|potential", 4, 1,
         "paper: eqs 38-45 of Section 4; none: no water forces; geometric: the real outline cut at the waterline "
         "(a strip law); potential: the outline's buoyancy, its radiated waves (a panel method) and a drag without lift"),
    ENUM("water.force_point", force_point, AMPH_FORCE_LEG, "leg|centroid", 2, 1,
         "paper model: each foot's forces act on its leg line (Sections 3.2, 4) or at the submerged cuboid's centroid"),
    ENUM("water.buoyancy", buoyancy, AMPH_BUOYANCY_CUBOID, "cuboid|outline", 2, 1,
         "paper model: buoyancy of eqs 42-43's equivalent cuboid, or of the outline's own part under water (both cut by the bottom)"),
    BOOL("water.added_mass", added_mass, 0, 0, "1: each foot carries the added mass of eq 22 times L_p (off in Section 4)"),
    REAL("water.cv", "-", water_cv, 1.4, 0.0, 10.0, 0, "added-mass coefficient c_V (eq 22)"),
    REAL("water.omega", "rad/s", water_omega, 0.0, 0.0, 1e4, 0,
         "potential model: the frequency its radiation coefficients are taken at (0: the motor's speed; in torque "
         "mode the robot's own heave frequency afloat)"),
    BOOL("water.fixed_area", fixed_area, 0, 0,
         "1: horizontal drag and lift act on the static draft, not the depth of the moment (tells the two effects apart)"),
    /* tether */
    BOOL("tether.on", tether_on, 0, 0, "1: a soft horizontal spring holds the robot; metrics gives its thrust"),
    REAL("tether.omega", "rad/s", tether_omega, 2.0, 0.01, 100.0, 0,
         "natural frequency of the robot on the tether (keep it below a tenth of the motor's)"),
    REAL("tether.zeta", "-", tether_zeta, 1.0, 0.0, 10.0, 0, "damping ratio of the tether"),
    /* world */
    REAL("world.g", "m/s^2", g, 9.81, 0.0, 100.0, 0, "gravitational acceleration"),
    BOOL("world.ground", ground, 1, 1, "1: the pool floor and banks collide with the robot; 0: no ground contact"),
    ENUM("ground.contact", contact, AMPH_CONTACT_FOAM, "foam|box2d", 2, 1,
         "feet on the ground: foam (compliant, pressure per depth and stick springs) or box2d (Box2D's rigid contact)"),
    REAL("ground.stiffness", "N/m^3", ground_k, 1.8e7, 1e4, 1e12, 0,
         "foam contact: pressure per metre of depth (1.8e7: the D sinks 0.05 mm under half the robot)"),
    REAL("ground.damping", "s", ground_damping, 5e-4, 0.0, 0.1, 0,
         "foam contact: the pressure's rate term over its depth term (and the stick spring's alike)"),
    REAL("ground.presliding", "m", presliding, 2e-5, 1e-7, 1e-2, 0,
         "foam contact: how far a contact moves before all its friction is used (then it slips)"),
    REAL_T("world.friction", "-", friction, 0.6, 0.0, 10.0, 0.0, 1.5, 1,
         "Coulomb friction of the ground (a contact's is sqrt(ground's x the robot part's))"),
    REAL("world.pool_length", "m", pool_length, 10.0, 0.5, 1000.0, 1, "length of the pool ahead of the robot"),
    REAL("world.pool_depth", "m", pool_depth, 0.10, 0.03, 10.0, 1, "depth of the pool"),
    REAL("world.bank", "m", bank, 1.0, 0.2, 1000.0, 1, "length of the flat ground beyond each shore of the pool"),
    REAL_T("shore.angle", "rad", shore_angle, M_PI / 2, 1.0 * M_PI / 180.0, M_PI / 2, 1.0 * M_PI / 180.0, 20.0 * M_PI / 180.0, 1,
         "slope of both shores of the pool (pi/2, 90 deg: a vertical step, which a swimming robot cannot climb)"),
    ENUM("robot.start", start, AMPH_START_WATER, "water|ground", 2, 1,
         "water: afloat at rest; ground: standing at rest on the ground at robot.x0"),
    REAL("robot.x0", "m", x0, 0.0, -100.0, 1000.0, 1,
         "where along the terrain the robot starts (the pool runs from -2 m to world.pool_length)"),
    /* simulation */
    REAL("sim.dt", "s", dt, 1e-3, 1e-5, 1e-2, 0, "time step"),
    INT("sim.vel_iters", vel_iters, 8, 1, 500, 0,
        "Box2D velocity iterations per step, where Box2D solves (its contacts; the hinges under sim.hinges box2d)"),
    INT("sim.pos_iters", pos_iters, 3, 1, 500, 0,
        "Box2D position iterations per step, where Box2D solves (its contacts; the hinges under sim.hinges box2d)"),
    ENUM("sim.hinges", hinges, AMPH_HINGES_EXACT, "exact|box2d", 2, 0,
         "legs' hinges (robot.rigid 0) while Box2D has no contact to solve: exact (all at once) or box2d (its iterations)"),
    INT("sim.ground_substeps", ground_substeps, 5, 1, 64, 0,
        "sub-steps a step while a foot is near the ground (foam contact: sim.dt / this resolves it)"),
    /* metrics */
    REAL_NO_WORLD("metrics.settle", "s", settle, 5.0, 0.0, 1e5, "time skipped at the start of a run by `metrics`"),
};

#define NPARAMS (sizeof k_params / sizeof k_params[0])

size_t amph_param_count(void) { return NPARAMS; }

const amph_param *amph_param_at(size_t i) { return i < NPARAMS ? &k_params[i] : NULL; }

const amph_param *amph_param_find(const char *name) {
    for (size_t i = 0; i < NPARAMS; i++)
        if (strcmp(k_params[i].name, name) == 0) return &k_params[i];
    return NULL;
}

int amph_param_feet_differ(const amph_spec *m, const amph_param *p) {
    if (!p->offset2) return 0;
    const char *a = (const char *)m + p->offset, *b = (const char *)m + p->offset2;
    if (p->kind == AMPH_REAL) return *(const double *)a != *(const double *)b;
    if (*(const int *)a != *(const int *)b) return 1;
    /* two outlines from files differ when their files do */
    return p->kind == AMPH_ENUM && *(const int *)a == AMPH_SHAPE_FILE && strcmp(m->foot_file[0], m->foot_file[1]) != 0;
}

const amph_param *amph_param_foot_row(const amph_param *p, int foot) {
    if (!p->offset2 || (foot != AMPH_FOOT_FRONT && foot != AMPH_FOOT_HIND)) return NULL;
    /* the table holds each both-feet row followed by its front and hind rows */
    return p + 1 + foot;
}

int amph_param_foot_of(const amph_param *p) {
    if (strncmp(p->name, "foot.front.", 11) == 0) return AMPH_FOOT_FRONT;
    if (strncmp(p->name, "foot.hind.", 10) == 0) return AMPH_FOOT_HIND;
    return -1;
}

double amph_param_value(const void *base, const amph_param *p) {
    const char *at = (const char *)base + p->offset;
    if (p->kind == AMPH_REAL) return *(const double *)at;
    return (double)*(const int *)at;
}

double amph_param_get(const amph_spec *m, const amph_param *p) { return amph_param_value(m, p); }

static void format_number(double v, char *buf, size_t n) { snprintf(buf, n, "%.6g", v); }

/* A value in a message about its range: as many digits as it takes to tell
   it from the bound it passes (8.0000001, not 8, against [0, 8]). */
static void format_against(double v, double lo, double hi, char *buf, size_t n) {
    for (int digits = 6; digits <= 17; digits++) {
        snprintf(buf, n, "%.*g", digits, v);
        double shown = strtod(buf, NULL);
        if ((v < lo && shown < lo) || (v > hi && shown > hi) || (v >= lo && v <= hi)) return;
    }
}

const char *amph_param_takes_effect(const amph_param *p) {
    if (p->rebuild) return "rebuilds the world";
    if (p->no_world) return "no world reads it: changes no run";
    return "";
}

void amph_param_format_range(const amph_param *p, char *buf, size_t n) {
    if (p->kind == AMPH_ENUM || (p->kind == AMPH_INT && p->choices)) {
        snprintf(buf, n, "%s", p->choices);
        return;
    }
    char lo[32], hi[32];
    format_number(p->min, lo, sizeof lo);
    format_number(p->max, hi, sizeof hi);
    snprintf(buf, n, "[%s, %s]", lo, hi);
}

void amph_param_format_typical(const amph_param *p, char *buf, size_t n) {
    if (!(p->typ_hi > p->typ_lo)) {
        snprintf(buf, n, "%s", "");
        return;
    }
    char lo[32], hi[32];
    format_number(p->typ_lo, lo, sizeof lo);
    format_number(p->typ_hi, hi, sizeof hi);
    snprintf(buf, n, "[%s, %s]", lo, hi);
}

int amph_param_set(amph_spec *m, const amph_param *p, double v, amph_err *err) {
    return amph_param_store(m, p, v, err);
}

int amph_param_store(void *m, const amph_param *p, double v, amph_err *err) {
    char range[128], val[32];
    amph_param_format_range(p, range, sizeof range);
    format_number(v, val, sizeof val);
    const char *unit = strcmp(p->unit, "-") == 0 ? "" : p->unit;
    const char *sep = unit[0] ? " " : "";
    if (!isfinite(v))
        return amph_errf(err, "%s: value %s is not a finite number", p->name, val);
    if (v < p->min || v > p->max) {
        format_against(v, p->min, p->max, val, sizeof val);
        return amph_errf(err, "%s: value %s%s%s is out of range %s%s%s", p->name, val, sep, unit, range, sep, unit);
    }
    char *base = (char *)m + p->offset, *base2 = p->offset2 ? (char *)m + p->offset2 : NULL;
    if (p->kind == AMPH_REAL) {
        *(double *)base = v;
        if (base2) *(double *)base2 = v;
        return 0;
    }
    if (v != floor(v))
        return amph_errf(err, "%s: value %s is not a whole number (allowed %s)", p->name, val, range);
    if (p->kind == AMPH_INT && p->choices && amph_param_choice(p, val) < 0)
        return amph_errf(err, "%s: value %s is not one of %s", p->name, val, p->choices);
    *(int *)base = (int)v;
    if (base2) *(int *)base2 = (int)v;
    return 0;
}

int amph_param_choice(const amph_param *p, const char *word) {
    if (!p->choices) return -1;
    size_t wl = strlen(word);
    const char *c = p->choices;
    for (int i = 0; *c; i++) {
        const char *bar = strchr(c, '|');
        size_t len = bar ? (size_t)(bar - c) : strlen(c);
        if (len == wl && strncmp(c, word, len) == 0) return i;
        if (!bar) break;
        c = bar + 1;
    }
    return -1;
}

void amph_param_format(const amph_spec *m, const amph_param *p, char *buf, size_t n) {
    amph_param_format_value(m, p, buf, n);
}

void amph_param_format_value(const void *m, const amph_param *p, char *buf, size_t n) {
    amph_param_format_number(p, amph_param_value(m, p), buf, n);
}

void amph_param_format_number(const amph_param *p, double v, char *buf, size_t n) {
    if (p->kind == AMPH_ENUM) {
        const char *c = p->choices;
        for (int i = 0; i < (int)v && c; i++) {
            c = strchr(c, '|');
            if (c) c++;
        }
        if (!c) c = "?";
        const char *bar = strchr(c, '|');
        int len = bar ? (int)(bar - c) : (int)strlen(c);
        snprintf(buf, n, "%.*s", len, c);
        return;
    }
    if (p->kind != AMPH_REAL) {
        snprintf(buf, n, "%d", (int)v);
        return;
    }
    format_number(v, buf, n);
}

void amph_param_format_exact(const amph_param *p, double v, char *buf, size_t n) {
    if (p->kind != AMPH_REAL) {
        amph_param_format_number(p, v, buf, n);
        return;
    }
    for (int digits = 9; digits <= 17; digits++) {
        snprintf(buf, n, "%.*g", digits, v);
        if (strtod(buf, NULL) == v) return;
    }
}

void amph_param_defaults(void *base, const amph_param *rows, size_t n) {
    for (size_t i = 0; i < n; i++) {
        const amph_param *p = &rows[i];
        for (int k = 0; k < 2; k++) {
            size_t off = k == 0 ? p->offset : p->offset2;
            if (k == 1 && off == 0) break;
            char *at = (char *)base + off;
            if (p->kind == AMPH_REAL)
                *(double *)at = p->def;
            else
                *(int *)at = (int)p->def;
        }
    }
}

int amph_param_check_all(const void *base, const amph_param *rows, size_t n, amph_err *err) {
    /* Every value must lie in its own range (a caller may have written the
       struct directly). */
    for (size_t i = 0; i < n; i++) {
        const amph_param *p = &rows[i];
        double v = amph_param_value(base, p);
        if (!(v >= p->min && v <= p->max)) {
            char range[128], val[32];
            amph_param_format_range(p, range, sizeof range);
            format_number(v, val, sizeof val);
            return amph_errf(err, "%s: value %s is out of range %s", p->name, val, range);
        }
    }
    return 0;
}

void amph_spec_default(amph_spec *m) {
    memset(m, 0, sizeof *m);
    amph_param_defaults(m, k_params, NPARAMS);
}

uint64_t amph_build_key(const amph_spec *m) {
    /* FNV-1a over the name and value of every row that rebuilds the world */
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < NPARAMS; i++) {
        const amph_param *p = &k_params[i];
        if (!p->rebuild) continue;
        double v = amph_param_value(m, p);
        unsigned char bytes[sizeof v];
        memcpy(bytes, &v, sizeof v);
        for (const char *c = p->name; *c; c++) h = (h ^ (unsigned char)*c) * 1099511628211ull;
        for (size_t k = 0; k < sizeof v; k++) h = (h ^ bytes[k]) * 1099511628211ull;
    }
    /* and the outline of a foot read from a file */
    for (int i = 0; i < 2; i++) {
        if (m->foot[i].shape != AMPH_SHAPE_FILE) continue;
        const amph_outline *o = &m->foot_outline[i];
        const unsigned char *bytes = (const unsigned char *)o->p;
        for (size_t k = 0; k < (size_t)o->n * sizeof o->p[0]; k++) h = (h ^ bytes[k]) * 1099511628211ull;
        h = (h ^ (unsigned)o->n) * 1099511628211ull;
    }
    return h;
}

/* A shape row set to a file: the file's name. */
static const char *foot_file_of(const amph_spec *m, const amph_param *p) {
    if (p->kind != AMPH_ENUM || (int)amph_param_value(m, p) != AMPH_SHAPE_FILE) return NULL;
    const char *dot = strrchr(p->name, '.');
    if (!dot || strcmp(dot, ".shape") != 0) return NULL;
    int foot = amph_param_foot_of(p);
    return m->foot_file[foot < 0 ? AMPH_FOOT_FRONT : foot];
}

const char *amph_spec_foot_file(const amph_spec *m, const amph_param *p) { return foot_file_of(m, p); }

/* Whether row p holds the same value in a and b (a foot's file outline by
   its file and its points). */
static int same_value(const amph_spec *a, const amph_spec *b, const amph_param *p) {
    if (amph_param_value(a, p) != amph_param_value(b, p)) return 0;
    const char *fa = foot_file_of(a, p), *fb = foot_file_of(b, p);
    if (!fa || !fb) return 1;
    const int foot = amph_param_foot_of(p) < 0 ? AMPH_FOOT_FRONT : amph_param_foot_of(p);
    const amph_outline *oa = &a->foot_outline[foot], *ob = &b->foot_outline[foot];
    return strcmp(fa, fb) == 0 && oa->n == ob->n && memcmp(oa->p, ob->p, (size_t)oa->n * sizeof oa->p[0]) == 0;
}

int amph_spec_write_sets(const amph_spec *now, const amph_spec *from, char *out, size_t cap, size_t *len) {
    char v[2 * AMPH_FOOT_FILE_MAX + 8];
    for (size_t i = 0; i < NPARAMS; i++) {
        const amph_param *p = &k_params[i];
        if (p->offset2) {
            /* a both-feet row stands for its two one-foot rows while the feet agree */
            const amph_param *f = amph_param_foot_row(p, AMPH_FOOT_FRONT), *h = amph_param_foot_row(p, AMPH_FOOT_HIND);
            int changed = !same_value(now, from, f) || !same_value(now, from, h);
            if (!changed || amph_param_feet_differ(now, p)) continue;
            i += 2;
        } else if (same_value(now, from, p)) {
            continue;
        }
        const char *file = foot_file_of(now, p);
        if (file && !strpbrk(file, " \t;#\"")) {
            snprintf(v, sizeof v, "%s", file);
        } else if (file) {
            /* in the console's quotes, with \" and \\ (an inline outline has blanks) */
            size_t k = 0;
            v[k++] = '"';
            for (const char *q = file; *q && k + 3 < sizeof v; q++) {
                if (*q == '"' || *q == '\\') v[k++] = '\\';
                v[k++] = *q;
            }
            v[k++] = '"';
            v[k] = '\0';
        } else

            amph_param_format_exact(p, amph_param_value(now, p), v, sizeof v);
        int w = snprintf(out + *len, cap - *len, "set %s %s; ", p->name, v);
        if (w < 0 || (size_t)w >= cap - *len) return -1;
        *len += (size_t)w;
    }
    return 0;
}

/* An outline a world can collide: at most AMPH_FOOT_MAX_PIECES convex pieces. */
static int collidable(const amph_outline *o, const char *file, amph_err *err) {
    amph_convex piece[AMPH_FOOT_MAX_PIECES];
    amph_err e;
    if (amph_outline_collision_pieces(o, piece, &e) > 0) return 0;
    /* an outline written inline is named by its start */
    return amph_errf(err, "%.48s%s: %s", file, strlen(file) > 48 ? "..." : "", e.msg);
}

/* 1 when p is a shape row (foot.shape, foot.front.shape, foot.hind.shape):
   its values may be outlines. */
int amph_param_is_shape_row(const amph_param *p) {
    const char *dot = strrchr(p->name, '.');
    return p->kind == AMPH_ENUM && dot && !strcmp(dot, ".shape") && amph_param_find(p->name) == p;
}

int amph_outline_text_is_inline(const char *text) {
    while (*text == ' ' || *text == '\t') text++;
    return strchr("+-.0123456789", *text) && *text && strchr(text, ',') && !strpbrk(text, "/\n");
}

/* An outline written inline, "x y, x y, ..." (mm, closed or not), as a
   .foot file's text: a vertex a line, the first repeated at the end. */
int amph_outline_parse_inline(const char *text, const char *name, amph_outline *o, amph_err *err) {
    char buf[AMPH_FOOT_FILE_MAX + 64];
    size_t len = 0, n = strlen(text);
    if (n >= AMPH_FOOT_FILE_MAX)
        return amph_errf(err, "%s: an outline written inline is at most %d characters (use a .foot file)", name,
                         AMPH_FOOT_FILE_MAX - 1);
    const char *first_end = strchr(text, ',');
    for (const char *q = text; *q; q++) buf[len++] = *q == ',' ? '\n' : *q;
    buf[len] = '\0';
    /* closed unless the last vertex already repeats the first */
    double x0, y0, x1, y1;
    const char *last = strrchr(text, ',');
    int closed = sscanf(text, "%lf %lf", &x0, &y0) == 2 && last && sscanf(last + 1, "%lf %lf", &x1, &y1) == 2 &&
                 x0 == x1 && y0 == y1;
    if (!closed) {
        buf[len++] = '\n';
        memcpy(buf + len, text, (size_t)(first_end - text));
        len += (size_t)(first_end - text);
        buf[len] = '\0';
    }
    /* messages name the row and the vertex ("foot.front.shape:3: ...") */
    return amph_outline_parse(buf, name, o, err);
}

int amph_spec_set_foot_outline(amph_spec *m, int foot, const amph_outline *o, const char *file, amph_err *err) {
    if (foot < -1 || foot > 1) return amph_errf(err, "model: foot %d is neither front (0) nor hind (1)", foot);
    if (amph_outline_check(o, file, err) != 0) return -1;
    if (collidable(o, file, err) != 0) return -1;
    if (strlen(file) >= sizeof m->foot_file[0])
        return amph_errf(err, "model: the foot file's name is longer than %zu characters", sizeof m->foot_file[0] - 1);
    for (int i = 0; i < 2; i++) {
        if (foot >= 0 && i != foot) continue;
        m->foot_outline[i] = *o;
        snprintf(m->foot_file[i], sizeof m->foot_file[i], "%s", file);
        m->foot[i].shape = AMPH_SHAPE_FILE;
    }
    return 0;
}

int amph_spec_foot_outline(const amph_spec *m, int i, amph_outline *out, amph_err *err) {
    const amph_foot_spec *f = &m->foot[i];
    if (f->shape != AMPH_SHAPE_FILE) return amph_outline_builtin(f->shape, f->r1, f->r2, f->attach, out, err);
    if (m->foot_outline[i].n < 3)
        return amph_errf(err, "model: the %s foot's shape is a file, but no outline was read from one",
                         i == AMPH_FOOT_FRONT ? "front" : "hind");
    *out = m->foot_outline[i];
    return 0;
}

int amph_spec_check(const amph_spec *m, amph_err *err) {
    if (amph_param_check_all(m, k_params, NPARAMS, err) != 0) return -1;
    amph_robot_geom g;
    if (amph_robot_geometry(m, &g, err) != 0) return -1;
    for (int i = 0; i < 2; i++)
        if (m->foot[i].shape == AMPH_SHAPE_FILE && collidable(&m->foot_outline[i], m->foot_file[i], err) != 0) return -1;
    if (m->water_model != AMPH_WATER_NONE && m->g > 0.0) {
        /* both feet under water hold up at most rho sum(L_p A) */
        double held = 0.0;
        for (int i = 0; i < 2; i++) held += m->water_rho * g.foot[i].length * g.foot[i].area;
        if (!(g.m_tot < held))
            return amph_errf(err,
                             "model: the robot sinks: its %.4g g weigh more than the %.4g g of water its two feet "
                             "displace fully under (make the feet larger or the robot lighter)",
                             1e3 * g.m_tot, 1e3 * held);
    }
    if (m->rotor_r >= m->L_v)
        return amph_errf(err, "model: rotor.r %.4g m must be shorter than the legs robot.L_v %.4g m", m->rotor_r,
                         m->L_v);
    return 0;
}
