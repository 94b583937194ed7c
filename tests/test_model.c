// SPDX-License-Identifier: MIT
// The parameter table: Table 1 defaults, ranges and messages.
#include <math.h>
#include <string.h>

#include "amph_spec.h"
#include "amph_robot.h"
#include "ensure.h"

AMPH_TEST(model, table1_defaults) {
    amph_spec m;
    amph_spec_default(&m);
    amph_robot_geom g;
    ENSURE(amph_robot_geometry(&m, &g, NULL) == 0);
    ENSURE_NEAR(g.m_tot, 7.5e-3, 1e-12); /* Table 1: m_tot = 7.5 g */
    ENSURE_NEAR(m.rotor_m, 0.7e-3, 1e-15);
    ENSURE_NEAR(m.rotor_r, 0.025, 1e-15);
    ENSURE_NEAR(m.I_top, 1114e-9, 1e-15); /* 1114 g*mm^2 */
    ENSURE_NEAR(m.k_L, 4.3e6, 1e-6);
    ENSURE(m.rigid == 1 && m.motor_mode == AMPH_MOTOR_SPEED && m.water_model == AMPH_WATER_PAPER);
    ENSURE(m.added_mass == 0);
    ENSURE(amph_spec_check(&m, NULL) == 0);
}

AMPH_TEST(model, every_required_name) {
    static const char *names[] = {
        "motor.mode", "motor.omega", "motor.torque", "motor.omega0", "robot.m_motor", "robot.m_spine",
        "robot.m_leg", "robot.L_v", "robot.L_h", "robot.k_theta", "robot.rigid", "rotor.m", "rotor.r", "foot.m",
        "foot.r1", "foot.r2", "foot.length", "foot.cx_fwd", "foot.cx_back", "foot.cy_fwd", "foot.cy_back",
        "foot.cl", "water.rho", "water.model", "water.added_mass", "world.g", "sim.dt", "foot.attach"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) ENSURE(amph_param_find(names[i]) != NULL);
    /* every row: a default inside its own range, a unit and a doc line */
    for (size_t i = 0; i < amph_param_count(); i++) {
        const amph_param *p = amph_param_at(i);
        ENSURE(p->def >= p->min && p->def <= p->max);
        ENSURE(p->unit && p->unit[0] && p->doc && p->doc[0]);
        ENSURE(amph_param_find(p->name) == p);
    }
}

AMPH_TEST(model, out_of_range_message) {
    amph_spec m;
    amph_spec_default(&m);
    amph_err e;
    const amph_param *p = amph_param_find("foot.r1");
    ENSURE(amph_param_set(&m, p, -0.01, &e) < 0);
    ENSURE(strcmp(e.msg, "foot.r1: value -0.01 m is out of range [0.0001, 0.02] m") == 0);
    ENSURE_NEAR(m.foot[0].r1, 0.01, 0.0); /* unchanged */
    ENSURE(amph_param_set(&m, amph_param_find("sim.vel_iters"), 2.5, &e) < 0);
    ENSURE(strstr(e.msg, "whole number") != NULL);
    ENSURE(amph_param_set(&m, p, 0.012, &e) == 0);
    ENSURE_NEAR(m.foot[0].r1, 0.012, 0.0);
    ENSURE_NEAR(m.foot[1].r1, 0.012, 0.0); /* foot.r1 sets both feet */
    ENSURE(amph_param_set(&m, amph_param_find("foot.hind.r1"), 0.008, &e) == 0);
    ENSURE(m.foot[0].r1 == 0.012 && m.foot[1].r1 == 0.008);
    ENSURE(amph_param_feet_differ(&m, p) && amph_param_foot_row(p, AMPH_FOOT_HIND) == amph_param_find("foot.hind.r1"));
}

AMPH_TEST(model, enums_and_format) {
    const amph_param *p = amph_param_find("motor.mode");
    ENSURE(amph_param_choice(p, "torque") == AMPH_MOTOR_TORQUE);
    ENSURE(amph_param_choice(p, "speed") == AMPH_MOTOR_SPEED);
    ENSURE(amph_param_choice(p, "spee") < 0);
    amph_spec m;
    amph_spec_default(&m);
    char buf[64];
    amph_param_format(&m, p, buf, sizeof buf);
    ENSURE(strcmp(buf, "speed") == 0);
    amph_param_format(&m, amph_param_find("water.model"), buf, sizeof buf);
    ENSURE(strcmp(buf, "paper") == 0);
}

AMPH_TEST(model, sinking_robot_refused) {
    amph_spec m;
    amph_spec_default(&m);
    m.m_motor = 0.05; /* 50 g motor: the draft exceeds the 20 mm foot */
    amph_err e;
    ENSURE(amph_spec_check(&m, &e) < 0);
    ENSURE(strstr(e.msg, "sinks") != NULL);
}

AMPH_TEST(model, lumped_geometry_by_hand) {
    /* Table 1 worked out by hand. Each foot is a half ellipse whose centroid
       lies 4 r2 / (3 pi) = 2.97089 mm forward of its flat face; a leg (1 g)
       and its foot (0.4 g) then have their centre 0.4 * 2.97089 / 1.4 =
       0.848826 mm forward of the leg's line. The frame (motor 3 g and spine
       1 g at the origin, two leg+foot parts of 1.4 g at +-42.5 mm) has its
       centre at 2 * 1.4 * 0.848826 / 6.8 = 0.349517 mm; the leg+foot's
       height: (1 g * -37.5 mm + 0.4 g * -75 mm) / 1.4 g = -48.2143 mm (the
       foot's centre at the middle of its face, 75 mm down). */
    amph_spec m;
    amph_spec_default(&m);
    amph_robot_geom g;
    ENSURE(amph_robot_geometry(&m, &g, NULL) == 0);
    /* the outline is a 64-segment polygon stretched to the D's exact area:
       its centroid lies within 0.05 % of the half ellipse's */
    ENSURE_NEAR(g.leg_com_dx[0], 0.848826e-3, 5e-4 * 0.848826e-3);
    ENSURE_NEAR(g.leg_com_y[0], -67.5e-3 / 1.4, 1e-12);
    ENSURE_NEAR(g.com_x, 0.349517e-3, 5e-4 * 0.349517e-3);
    ENSURE_NEAR(g.m_body, 6.8e-3, 1e-15);
    ENSURE_NEAR(g.foot[0].x, 42.5e-3, 1e-15);
    ENSURE_NEAR(g.foot[1].x, -42.5e-3, 1e-15);
    ENSURE_NEAR(g.foot[0].bottom_y, -85e-3, 1e-15);
    ENSURE_NEAR(g.foot[0].mid_y, -75e-3, 1e-15);
    ENSURE_NEAR(g.foot[0].r2eq, M_PI * 7e-3 / 4.0, 1e-15);
}

#include "amph_model.h"

/* What a compiled model holds of foot i alone. */
typedef struct foot_slice {
    amph_foot_geom geom;
    double m_leg_part, leg_com_dx, leg_com_y, I_leg_part;
    amph_hydro_coef water;
    double m_add, friction, wet_friction, dry_time;
} foot_slice;

static void slice_of(const amph_model *cm, int i, foot_slice *out) {
    memset(out, 0, sizeof *out);
    out->geom = cm->geom.foot[i];
    out->m_leg_part = cm->geom.m_leg_part[i];
    out->leg_com_dx = cm->geom.leg_com_dx[i];
    out->leg_com_y = cm->geom.leg_com_y[i];
    out->I_leg_part = cm->geom.I_leg_part[i];
    out->water = cm->water.foot[i];
    out->m_add = cm->water.m_add[i];
    out->friction = cm->grip.friction[i];
    out->wet_friction = cm->grip.wet_friction[i];
    out->dry_time = cm->grip.dry_time[i];
}

AMPH_TEST(model, each_foot_row_reaches_its_own_foot) {
    /* Generated from the table: every one-foot row (foot.front.X,
       foot.hind.X) set apart from the other foot changes what the compiled
       model holds of its own foot and leaves the other foot's bit for bit;
       its both-feet row (foot.X) changes both. Added mass is on, so that
       eq 22 reaches each foot too. */
    amph_spec m0;
    amph_spec_default(&m0);
    m0.added_mass = 1;
    amph_model c0;
    amph_err e = {{0}};
    ENSURE(amph_compile(&m0, &c0, &e) == 0);
    foot_slice s0[2];
    for (int i = 0; i < 2; i++) slice_of(&c0, i, &s0[i]);
    int rows = 0;
    for (size_t k = 0; k < amph_param_count(); k++) {
        const amph_param *p = amph_param_at(k);
        const int own = amph_param_foot_of(p);
        if (own < 0 && !p->offset2) continue;
        /* another value in range: a built-in outline other than the D, else
           the default a tenth off */
        double v;
        if (p->kind == AMPH_ENUM) v = AMPH_SHAPE_RECT;
        else v = p->def != 0.0 && p->def * 1.1 <= p->max ? p->def * 1.1 : p->def * 0.9 + 0.1 * p->max;
        amph_spec m = m0;
        ENSURE(amph_param_set(&m, p, v, &e) == 0);
        amph_model c;
        if (amph_compile(&m, &c, &e) != 0) fprintf(stderr, "  %s = %g: %s\n", p->name, v, e.msg);
        ENSURE(amph_compile(&m, &c, &e) == 0);
        for (int i = 0; i < 2; i++) {
            foot_slice s;
            slice_of(&c, i, &s);
            const int moved = memcmp(&s, &s0[i], sizeof s) != 0;
            const int should = own < 0 || own == i;
            if (moved != should)
                fprintf(stderr, "  %s: the %s foot %s\n", p->name, i == 0 ? "front" : "hind",
                        moved ? "moved, and should not" : "did not move");
            ENSURE(moved == should);
        }
        rows++;
    }
    /* 14 rows a foot, three times (both, front, hind) */
    ENSURE(rows == 42);
}
