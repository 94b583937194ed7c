// SPDX-License-Identifier: MIT
// amphibox — robot geometry and lumped mass properties (see amph_robot.h).
#include "amph_robot.h"

#include <math.h>

#include "amph_hydro.h"

double amph_robot_static_draft(const amph_model *m) {
    double m_tot = m->m_motor + m->m_spine + 2.0 * m->m_leg + m->rotor_m + 2.0 * m->foot_m;
    double r2eq = amph_hydro_equivalent_width(m->foot_r2);
    return m_tot / (2.0 * m->water_rho * m->foot_length * r2eq);
}

/* One D-shaped foot on the leg at x: the arc from the bottom of the flat face
   round to its top. */
static void foot_shape(const amph_model *m, double x, amph_foot_geom *f) {
    const double h = 2.0 * m->foot_r1, a = m->foot_r2, b = m->foot_r1;
    f->x = x;
    f->r1 = m->foot_r1;
    f->r2 = m->foot_r2;
    f->r2eq = amph_hydro_equivalent_width(m->foot_r2);
    f->bottom_y = -m->L_v - m->foot_attach * h;
    f->mid_y = f->bottom_y + m->foot_r1;
    f->length = m->foot_length;
    f->mass = m->foot_m;
    f->n_outline = AMPH_FOOT_ARC_PTS;
    for (int i = 0; i < AMPH_FOOT_ARC_PTS; i++) {
        double t = -M_PI / 2 + M_PI * (double)i / (double)(AMPH_FOOT_ARC_PTS - 1);
        f->outline[i][0] = a * cos(t);
        f->outline[i][1] = f->mid_y + b * sin(t);
    }
    f->outline[0][0] = 0.0; /* exact corners on the face */
    f->outline[AMPH_FOOT_ARC_PTS - 1][0] = 0.0;
}

void amph_robot_geometry(const amph_model *m, amph_robot_geom *g) {
    foot_shape(m, 0.5 * m->L_h, &g->foot[0]);
    foot_shape(m, -0.5 * m->L_h, &g->foot[1]);
    const double foot_mid_y = g->foot[0].mid_y;

    /* One foot: a half ellipse (semi-axes r2 along x, r1 along y) whose
       centroid lies 4 r2 / (3 pi) forward of the flat face; its inertia about
       the ellipse centre is m (r1^2 + r2^2) / 4. */
    const double a = m->foot_r2, b = m->foot_r1, mf = m->foot_m;
    const double foot_cx = 4.0 * a / (3.0 * M_PI);
    const double I_foot_c = mf * (a * a + b * b) / 4.0 - mf * foot_cx * foot_cx;

    /* Leg: a uniform rod from y = 0 to y = -L_v. */
    const double ml = m->m_leg, Lv = m->L_v;
    const double I_leg_c = ml * Lv * Lv / 12.0;

    /* Top: motor and spine at the origin, inertia I_top about it (Table 1). */
    const double m_top = m->m_motor + m->m_spine;
    g->m_top_part = m_top;
    g->I_top_part = m->I_top;

    /* Leg with its foot, about their common centre (x relative to the leg). */
    const double mlp = ml + mf;
    const double lcx = (mf * foot_cx) / mlp;
    const double lcy = (ml * (-0.5 * Lv) + mf * foot_mid_y) / mlp;
    g->m_leg_part = mlp;
    g->leg_com_dx = lcx;
    g->leg_com_y = lcy;
    g->I_leg_part = I_leg_c + ml * (lcx * lcx + (-0.5 * Lv - lcy) * (-0.5 * Lv - lcy)) + I_foot_c +
                    mf * ((foot_cx - lcx) * (foot_cx - lcx) + (foot_mid_y - lcy) * (foot_mid_y - lcy));

    /* The whole rigid part. */
    g->m_body = m_top + 2.0 * mlp;
    double sx = 0.0, sy = 0.0;
    for (int i = 0; i < 2; i++) {
        sx += mlp * (g->foot[i].x + lcx);
        sy += mlp * lcy;
    }
    g->com_x = sx / g->m_body;
    g->com_y = sy / g->m_body;
    double I = m->I_top + m_top * (g->com_x * g->com_x + g->com_y * g->com_y);
    for (int i = 0; i < 2; i++) {
        double dx = g->foot[i].x + lcx - g->com_x, dy = lcy - g->com_y;
        I += g->I_leg_part + mlp * (dx * dx + dy * dy);
    }
    g->I_body = I;

    g->m_rotor = m->rotor_m;
    g->r_rotor = m->rotor_r;
    g->m_tot = g->m_body + m->rotor_m;
}
