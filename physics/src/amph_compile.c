// SPDX-License-Identifier: MIT
// amphibox — the compile step: the spec (parameter table) into the const
// model that building and stepping use (amph_model.h).
#include "amph_model.h"

#include <math.h>
#include <string.h>

/* ------------------------------------------------- the potential model */

/* The last few radiation solves of this thread, by what they were solved
   from: a sweep over anything but the feet, the masses and the frequency
   solves each foot once. */
typedef struct rad_entry {
    uint64_t key;
    amph_radiation r;
} rad_entry;
static _Thread_local rad_entry g_rad_cache[8];
static _Thread_local int g_rad_next;

static uint64_t fnv(uint64_t h, const void *p, size_t n) {
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

static int radiation_cached(const amph_foot_geom *fg, double draft, double ref_y, double omega, double g,
                            amph_radiation *out) {
    uint64_t h = 1469598103934665603ull;
    h = fnv(h, &fg->n_outline, sizeof fg->n_outline);
    h = fnv(h, fg->outline, sizeof fg->outline[0] * (size_t)fg->n_outline);
    const double v[4] = {draft, ref_y, omega, g};
    h = fnv(h, v, sizeof v);
    for (int k = 0; k < 8; k++)
        if (g_rad_cache[k].key == h && h != 0) {
            *out = g_rad_cache[k].r;
            return 0;
        }
    if (amph_hydro_radiation((const double(*)[2])fg->outline, fg->n_outline, draft, 0.0, ref_y, omega, g,
                             AMPH_RADIATION_PANELS, 1, out) != 0)
        return -1;
    g_rad_cache[g_rad_next].key = h;
    g_rad_cache[g_rad_next].r = *out;
    g_rad_next = (g_rad_next + 1) % 8;
    return 0;
}

/* The potential model's coefficients of both feet (amph_model.h) at the
   frequency water.omega says. */
static int compile_potential(const amph_spec *m, amph_model *c, amph_err *err) {
    amph_water *w = &c->water;
    const double rho = m->water_rho, g = m->g;
    if (!(g > 0.0)) return amph_errf(err, "water.model potential: needs gravity (world.g > 0)");
    w->rad_leg_y = -m->L_v;
    double beam_sum = 0.0;
    for (int i = 0; i < 2; i++) {
        const amph_foot_geom *fg = &c->geom.foot[i];
        const amph_hydro_coef *hc = &w->foot[i];
        /* each foot carries half the robot, level, on its own outline */
        const double d = amph_hydro_draft_for(hc, (const double(*)[2])fg->outline, fg->n_outline,
                                              0.5 * c->geom.m_tot * g);
        if (!(d > 0.0))
            return amph_errf(err, "water.model potential: the %s foot cannot carry half the robot afloat",
                             i ? "hind" : "front");
        w->rad_draft[i] = d;
        /* its waterline there: where its edges cross the surface (twice,
           or the panel method cannot take it) */
        double ymin = INFINITY, xs[2];
        for (int k = 0; k < fg->n_outline; k++) ymin = fmin(ymin, fg->outline[k][1]);
        const double wl = ymin + d;
        int nx = 0;
        for (int k = 0; k < fg->n_outline; k++) {
            const double *a = fg->outline[k], *b = fg->outline[(k + 1) % fg->n_outline];
            if ((a[1] < wl) != (b[1] < wl)) {
                if (nx < 2) xs[nx] = a[0] + (wl - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                nx++;
            }
        }
        if (nx != 2)
            return amph_errf(err, "water.model potential: the %s foot's outline crosses the waterline more than "
                                  "twice at its draft of %.3g mm (the panel method takes one wetted contour)",
                             i ? "hind" : "front", 1e3 * d);
        beam_sum += fg->length * fabs(xs[1] - xs[0]);
    }
    double omega = m->water_omega;
    if (!(omega > 0.0) && m->motor_mode == AMPH_MOTOR_SPEED) omega = fabs(m->motor_omega);
    if (!(omega > 0.0)) {
        /* the heave frequency afloat: buoyancy's stiffness over the mass
           and the added mass at that frequency (a fixed point) */
        const double k = rho * g * beam_sum;
        omega = sqrt(k / c->geom.m_tot);
        for (int it = 0; it < 8; it++) {
            double add = 0.0;
            for (int i = 0; i < 2; i++) {
                amph_radiation r;
                if (radiation_cached(&c->geom.foot[i], w->rad_draft[i], w->rad_leg_y, omega, g, &r) != 0) return -1;
                add += rho * c->geom.foot[i].length * r.a[1][1];
            }
            omega = sqrt(k / (c->geom.m_tot + add));
        }
    }
    w->omega = omega;
    for (int i = 0; i < 2; i++) {
        const amph_foot_geom *fg = &c->geom.foot[i];
        amph_radiation r;
        if (radiation_cached(fg, w->rad_draft[i], w->rad_leg_y, omega, g, &r) != 0)
            return amph_errf(err, "water.model potential: the %s foot's radiation cannot be solved at %.4g rad/s",
                             i ? "hind" : "front", omega);
        const double s = rho * fg->length;
        /* the added mass symmetric, as it is (the panels leave it so to
           their error: a13 and a31 of the D agree within 2 %); the damping
           as solved */
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                w->rad_a[i][a][b] = 0.5 * s * (r.a[a][b] + r.a[b][a]), w->rad_b[i][a][b] = s * r.b[a][b];
        memcpy(w->rad_wave[i], r.wave, sizeof r.wave);
        /* its part under water at that draft */
        double ymin = INFINITY;
        for (int k = 0; k < fg->n_outline; k++) ymin = fmin(ymin, fg->outline[k][1]);
        double cx, cy;
        w->rad_area[i] = amph_hydro_cut((const double(*)[2])fg->outline, fg->n_outline, ymin + w->rad_draft[i], NULL,
                                        &cx, &cy);
    }
    return 0;
}

/* A copy with the parts that the modes in force leave unused cleared. */
static void effective(const amph_model *in, amph_model *out) {
    *out = *in;
    out->build_key = 0;   /* it hashes parameters that may not matter */
    out->opt.settle = 0.0; /* read by the console's `metrics`, not by a world */
    if (out->motor.mode == AMPH_MOTOR_SPEED) {
        out->motor.torque = 0.0;
        out->motor.omega0 = 0.0;
    } else {
        out->motor.omega = 0.0;
    }
    if (out->frame.rigid) out->frame.k_theta = out->frame.c_theta = 0.0;
    if (!out->water.added_mass) out->water.m_add[0] = out->water.m_add[1] = 0.0;
    if (out->water.model == AMPH_WATER_NONE) memset(&out->water.foot, 0, sizeof out->water.foot);
    if (out->water.model != AMPH_WATER_PAPER) out->water.force_point = out->water.buoyancy = 0;
    if (out->water.model == AMPH_WATER_GEOMETRIC || out->water.model == AMPH_WATER_POTENTIAL)
        for (int i = 0; i < 2; i++) {
            /* the paper's coefficients do not act */
            amph_hydro_coef *h = &out->water.foot[i];
            h->cx_fwd = h->cx_back = h->cy_fwd = h->cy_back = h->cl = h->lift_dir = h->fixed_depth = 0.0;
        }
    if (!out->tether.on) memset(&out->tether, 0, sizeof out->tether);
    if (!out->terrain.ground) memset(&out->grip, 0, sizeof out->grip);
}

int amph_model_same_simulation(const amph_model *a, const amph_model *b) {
    /* compiled structs are zeroed before they are filled, so that their
       padding compares equal too */
    amph_model ea, eb;
    effective(a, &ea);
    effective(b, &eb);
    return memcmp(&ea, &eb, sizeof ea) == 0;
}

int amph_compile(const amph_spec *m, amph_model *c, amph_err *err) {
    if (amph_spec_check(m, err) < 0) return -1;
    memset(c, 0, sizeof *c);
    c->build_key = amph_build_key(m);

    c->opt.dt = m->dt;
    c->opt.vel_iters = m->vel_iters;
    c->opt.pos_iters = m->pos_iters;
    c->opt.hinges = m->hinges;
    c->opt.ground_substeps = m->ground_substeps;
    c->opt.g = m->g;
    c->opt.settle = m->settle;

    c->motor.mode = m->motor_mode;
    c->motor.omega = m->motor_omega;
    c->motor.torque = m->motor_torque;
    c->motor.omega0 = m->motor_omega0;
    c->motor.angle0 = m->rotor_angle0;

    c->frame.rigid = m->rigid;
    c->frame.k_theta = m->k_theta;
    c->frame.c_theta = m->c_theta;
    c->frame.L_h = m->L_h;
    c->frame.L_v = m->L_v;
    c->frame.beam_a = m->beam_a;

    if (amph_robot_geometry(m, &c->geom, err) != 0) return -1;

    c->water.model = m->water_model;
    c->water.force_point = m->force_point;
    c->water.added_mass = m->added_mass;
    c->water.buoyancy = m->buoyancy;
    for (int i = 0; i < 2; i++) {
        const amph_foot_geom *fg = &c->geom.foot[i];
        double r2 = 0.0;
        for (int j = 0; j < fg->n_outline; j++) {
            const double ex = fg->outline[j][0], ey = fg->outline[j][1] - fg->bottom_y;
            if (ex * ex + ey * ey > r2) r2 = ex * ex + ey * ey;
        }
        c->water.reach[i] = sqrt(r2);
        c->water.width[i] = fg->xmax - fg->xmin;
    }
    for (int i = 0; i < 2; i++) {
        amph_hydro_coef_of_foot(m, i, &c->geom.foot[i], &c->water.foot[i]);
        c->water.m_add[i] = amph_hydro_added_mass(&c->water.foot[i], m->water_cv);
    }
    c->draft = amph_robot_static_draft(&c->geom, m->water_rho);
    if (m->water_model == AMPH_WATER_POTENTIAL && compile_potential(m, c, err) != 0) return -1;
    for (int i = 0; i < 2; i++) c->water.foot[i].fixed_depth = m->fixed_area ? c->draft : 0.0;
    c->tether.on = m->tether_on;
    c->tether.k = c->geom.m_tot * m->tether_omega * m->tether_omega;
    c->tether.c = 2.0 * m->tether_zeta * c->geom.m_tot * m->tether_omega;

    for (int i = 0; i < 2; i++) {
        c->grip.friction[i] = m->foot[i].friction;
        c->grip.wet_friction[i] = m->foot[i].wet_friction;
        c->grip.dry_time[i] = m->foot[i].dry_time;
    }
    c->grip.contact = m->contact;
    c->grip.k = m->ground_k;
    c->grip.damping = m->ground_damping;
    c->grip.presliding = m->presliding;
    c->start = m->start;
    c->x0 = m->x0;
    if (amph_terrain_pool(&c->terrain, AMPH_POOL_BEHIND, m->pool_length, m->bank, m->pool_depth,
                          AMPH_POOL_SLAB, m->shore_angle, m->friction, m->ground, err) != 0)
        return -1;
    /* where the robot starts must be water or ground as robot.start says */
    const amph_terrain *t = &c->terrain;
    const double xs[2] = {m->x0 + c->geom.foot[0].x, m->x0 + c->geom.foot[1].x};
    if (xs[1] < t->profile[0][0] || xs[0] > t->profile[t->nprofile - 1][0])
        return amph_errf(err, "robot.x0 = %g m puts the robot beyond the world (%g m to %g m)", m->x0,
                         t->profile[0][0], t->profile[t->nprofile - 1][0]);
    for (int i = 0; i < 2; i++) {
        const double h = amph_terrain_height(t, xs[i]);
        if (m->start == AMPH_START_WATER && m->water_model != AMPH_WATER_NONE &&
            h > t->water_y - c->draft - 1e-3)
            return amph_errf(err, "robot.x0 = %g m: the %s foot would stand on ground %.3g m high, not float; set "
                                  "robot.start ground, or x0 over deeper water", m->x0, i ? "hind" : "front", h);
        if (m->start == AMPH_START_GROUND && m->ground && m->water_model != AMPH_WATER_NONE &&
            h < t->water_y - c->draft)
            return amph_errf(err, "robot.x0 = %g m: the %s foot would stand %.3g m under the waterline, deeper than "
                                  "its draft (it floats there); set robot.start water, or x0 on the ground or on a "
                                  "shore where the water is shallower",
                             m->x0, i ? "hind" : "front", t->water_y - h);
    }
    return 0;
}
