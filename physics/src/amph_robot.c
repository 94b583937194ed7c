// SPDX-License-Identifier: MIT
// amphibox — robot geometry and lumped mass properties (see amph_robot.h).
#include "amph_robot.h"

#include <math.h>
#include <string.h>

double amph_robot_mass(const amph_spec *m) {
    return m->m_motor + m->m_spine + 2.0 * m->m_leg + m->rotor_m + m->foot[0].m + m->foot[1].m;
}

double amph_robot_static_draft(const amph_robot_geom *g, double rho) {
    double k = 0.0;
    for (int i = 0; i < 2; i++) k += g->foot[i].length * g->foot[i].r2eq;
    return g->m_tot / (rho * k);
}

/* Foot i on the leg at x: its outline moved into the body frame, and its
   area, centroid and inertia from that outline. */
static int foot_shape(const amph_spec *m, int i, double x, amph_foot_geom *f, amph_err *err) {
    amph_outline o;
    if (amph_spec_foot_outline(m, i, &o, err) != 0) return -1;
    amph_outline_props pr;
    amph_outline_props_of(&o, &pr);
    const amph_foot_spec *fs = &m->foot[i];
    memset(f, 0, sizeof *f);
    f->shape = fs->shape;
    f->x = x;
    f->length = fs->length;
    f->mass = fs->m;
    f->area = pr.area;
    f->bottom_y = pr.ymin - m->L_v;
    f->top_y = pr.ymax - m->L_v;
    f->mid_y = 0.5 * (f->bottom_y + f->top_y);
    f->r1 = 0.5 * (pr.ymax - pr.ymin);
    f->r2 = pr.xmax - pr.xmin;
    f->r2eq = pr.area / (pr.ymax - pr.ymin);
    f->xmin = pr.xmin;
    f->xmax = pr.xmax;
    f->cx = pr.cx;
    f->cy = pr.cy - m->L_v;
    f->I_c = fs->m * pr.J / pr.area;
    f->n_outline = o.n;
    f->convex = amph_outline_is_convex(&o);
    for (int k = 0; k < o.n; k++) {
        f->outline[k][0] = o.p[k][0];
        f->outline[k][1] = o.p[k][1] - m->L_v;
    }
    return 0;
}

int amph_robot_geometry(const amph_spec *m, amph_robot_geom *g, amph_err *err) {
    memset(g, 0, sizeof *g);
    if (foot_shape(m, AMPH_FOOT_FRONT, 0.5 * m->L_h, &g->foot[0], err) != 0 ||
        foot_shape(m, AMPH_FOOT_HIND, -0.5 * m->L_h, &g->foot[1], err) != 0)
        return -1;

    /* Leg: a uniform rod from y = 0 to y = -L_v. */
    const double ml = m->m_leg, Lv = m->L_v;
    const double I_leg_c = ml * Lv * Lv / 12.0;

    /* Top: motor and spine at the origin, inertia I_top about it (Table 1). */
    const double m_top = m->m_motor + m->m_spine;
    g->m_top_part = m_top;
    g->I_top_part = m->I_top;

    /* Each leg with its foot, about their common centre (x relative to the leg). */
    g->m_body = m_top;
    double sx = 0.0, sy = 0.0;
    for (int i = 0; i < 2; i++) {
        const amph_foot_geom *f = &g->foot[i];
        const double mf = f->mass, mlp = ml + mf;
        const double lcx = mf * f->cx / mlp;
        const double lcy = (ml * (-0.5 * Lv) + mf * f->cy) / mlp;
        g->m_leg_part[i] = mlp;
        g->leg_com_dx[i] = lcx;
        g->leg_com_y[i] = lcy;
        g->I_leg_part[i] = I_leg_c + ml * (lcx * lcx + (-0.5 * Lv - lcy) * (-0.5 * Lv - lcy)) + f->I_c +
                           mf * ((f->cx - lcx) * (f->cx - lcx) + (f->cy - lcy) * (f->cy - lcy));
        g->m_body += mlp;
        sx += mlp * (f->x + lcx);
        sy += mlp * lcy;
    }

    /* The whole rigid part. */
    g->com_x = sx / g->m_body;
    g->com_y = sy / g->m_body;
    double I = m->I_top + m_top * (g->com_x * g->com_x + g->com_y * g->com_y);
    for (int i = 0; i < 2; i++) {
        double dx = g->foot[i].x + g->leg_com_dx[i] - g->com_x, dy = g->leg_com_y[i] - g->com_y;
        I += g->I_leg_part[i] + g->m_leg_part[i] * (dx * dx + dy * dy);
    }
    g->I_body = I;

    g->m_rotor = m->rotor_m;
    g->r_rotor = m->rotor_r;
    g->m_tot = g->m_body + m->rotor_m;
    return 0;
}
