// SPDX-License-Identifier: MIT
// amphibox — the paper's water model (Section 4, eqs 38-45), one foot at a time.
//
// Notes on reading the paper:
//  - y is the height of the foot's lowest point above the waterline, so the
//    submerged height is -y; the paper's areas |L_p y| become L_p * depth, and
//    every force is capped at full submersion (depth = 2 r1).
//  - Eqs 42-43 print the buoyancy as rho g L_p r2 r2,eq y, which is not a force
//    (one length too many). The equivalent cuboid of width r2,eq = pi r2 / 4
//    (same height and volume as the D) gives rho g L_p r2,eq y, which is what
//    the paper's Section 3.2 stiffness rho g A with A ~ L_p r2 approximates.
//  - The lift of eq 40 is printed with y-dot squared and no sign: it points
//    forward (+x) whether the foot rises or sinks. We follow the print (for
//    a foot turned round, backward).
//  - The submerged area L_p |y| of eqs 38-39 makes the foot a cuboid 2 r1
//    tall; for an outline other than the D, 2 r1 is its height and r2,eq its
//    area over its height.
#include "amph_hydro.h"

#include <math.h>

double amph_hydro_equivalent_width(double r2) { return M_PI * r2 / 4.0; }

void amph_hydro_coef_of_foot(const amph_spec *m, int i, const amph_foot_geom *fg, amph_hydro_coef *c) {
    const amph_foot_spec *f = &m->foot[i];
    const int turned = fg->cx < -1e-9; /* the outline lies behind the leg */
    c->rho = m->water_rho;
    c->g = m->g;
    c->length = fg->length;
    c->r1 = fg->r1;
    c->r2 = fg->r2;
    c->r2eq = fg->r2eq;
    c->cx_fwd = turned ? f->cx_back : f->cx_fwd;
    c->cx_back = turned ? f->cx_fwd : f->cx_back;
    c->cy_fwd = f->cy_fwd;
    c->cy_back = f->cy_back;
    c->cl = f->cl;
    c->lift_dir = turned ? -1.0 : 1.0;
    c->fixed_depth = 0.0; /* set by the compile step for water.fixed_area */
}

void amph_hydro_paper(const amph_hydro_coef *c, double y, double vx, double vy, amph_hydro_out *o) {
    o->depth = o->fx_drag = o->fx_lift = o->fy_buoy = o->fy_drag = 0.0;
    o->area = o->px = o->py = o->torque = 0.0;
    if (!(y < 0.0)) return; /* out of the water: eqs 38, 39, 42-45 give zero */
    const double h = 2.0 * c->r1;
    const double depth = -y < h ? -y : h;
    const double r2eq = c->r2eq;
    const double half_rho = 0.5 * c->rho;
    o->depth = depth;
    /* eqs 38-39: c_x,f when moving forward (curved side leads), c_x,b backward */
    const double cx = vx >= 0.0 ? c->cx_fwd : c->cx_back;
    o->fx_drag = -half_rho * cx * c->length * depth * vx * fabs(vx);
    /* eq 40: d = submerged fraction of the foot height 2 r1 */
    o->fx_lift = c->lift_dir * half_rho * c->cl * c->length * c->r2 * (depth / h) * vy * vy;
    /* eqs 42-43, linear in the draft, equivalent width r2,eq */
    o->fy_buoy = c->rho * c->g * c->length * r2eq * depth;
    /* eqs 44-45: c_y,f rising, c_y,b sinking; always against the motion */
    const double cy = vy >= 0.0 ? c->cy_fwd : c->cy_back;
    o->fy_drag = -half_rho * cy * c->length * r2eq * vy * fabs(vy);
    /* water.fixed_area: the horizontal forces on a fixed depth (both are
       linear in it); buoyancy and the vertical drag are left as they are */
    if (c->fixed_depth > 0.0) {
        const double k = c->fixed_depth / depth;
        o->fx_drag *= k;
        o->fx_lift *= k;
    }
}

double amph_hydro_added_mass(const amph_hydro_coef *c, double cv) {
    const double be = 0.5 * c->r2eq;
    return cv * 0.5 * c->rho * M_PI * be * be * c->length;
}
