// SPDX-License-Identifier: MIT
// amphibox — Section 3 of the reference paper, computed from the model.
//
// Ground (Section 3.1): eqs 16-18 with m_top = motor + spine + half of each
// leg and k_s = k_L. Floating (Section 3.2): eqs 36-37 with the added mass of
// eq 22 times L_p (half-beam r2,eq / 2), A = r2 L_p, and I_tot, h_G from the
// lumped geometry (amph_robot.c) with the eccentric at its axis and its
// m_p r_p^2 (the time average of its inertia over a turn) added to I_tot.
// The simulated model differs from Section 3.2: its buoyancy stiffness per
// foot is rho g L_p r2,eq (eqs 42-43) and added mass is optional; its forces
// act on the leg lines at the feet's bottoms (water.force_point leg), or on
// the cuboid mid-line at the centroid of the submerged part (centroid).
// Both feet are taken as the front one where the formulas need one foot.
#include "amph_modes.h"

#include <math.h>

#include "amph_hydro.h"
#include "amph_robot.h"

static double root_or_nan(double num, double den) { return num > 0.0 && den > 0.0 ? sqrt(num / den) : NAN; }

void amph_modes_compute(const amph_spec *m, amph_modes *o) {
    amph_robot_geom g;
    if (amph_robot_geometry(m, &g, NULL) != 0) {
        const double nan = NAN;
        o->ground_twist = o->ground_heave = o->ground_pitch = o->floating_heave = o->floating_pitch = nan;
        o->sim_heave = o->sim_pitch = o->sim_twist = o->m_top = o->m_tot = o->m_add = o->I_tot = o->h_G = o->draft =
            nan;
        return;
    }
    const double grav = m->g;
    o->m_top = m->m_motor + m->m_spine + m->m_leg;
    o->m_tot = g.m_tot;

    /* eqs 16-18 */
    o->ground_twist = root_or_nan(2.0 * m->k_theta - o->m_top * grav * m->L_v, m->L_v * m->L_v * o->m_top);
    o->ground_heave = root_or_nan(2.0 * m->k_L, o->m_top);
    o->ground_pitch = root_or_nan(0.5 * m->L_h * m->L_h * m->k_L, m->I_top);

    /* system centre of mass with the eccentric at the axis (origin) */
    const double cx = g.m_body * g.com_x / g.m_tot, cy = g.m_body * g.com_y / g.m_tot;
    o->draft = amph_robot_static_draft(&g, m->water_rho);
    const double waterline = g.foot[0].bottom_y + o->draft;
    o->h_G = cy - waterline;
    double dbx = g.com_x - cx, dby = g.com_y - cy;
    o->I_tot = g.I_body + g.m_body * (dbx * dbx + dby * dby) +
               g.m_rotor * (cx * cx + cy * cy + g.r_rotor * g.r_rotor);

    /* eqs 22, 30, 36, 37 */
    amph_hydro_coef hc;
    amph_hydro_coef_of_foot(m, AMPH_FOOT_FRONT, &g.foot[0], &hc);
    o->m_add = amph_hydro_added_mass(&hc, m->water_cv);
    const double A = g.foot[0].r2 * g.foot[0].length, half = 0.5 * m->L_h;
    const double kA = m->water_rho * grav * A;
    const double I_add = o->m_add * (half * half + o->h_G * o->h_G);
    o->floating_heave = root_or_nan(2.0 * kA, o->m_tot + 2.0 * o->m_add);
    o->floating_pitch = root_or_nan(2.0 * kA * half * half - o->m_tot * grav * o->h_G, o->I_tot + 2.0 * I_add);

    /* the simulated model as configured */
    const double kb = m->water_rho * grav * g.foot[0].length * hc.r2eq;
    const double madd = m->added_mass ? o->m_add : 0.0;
    o->sim_heave = root_or_nan(2.0 * kb, o->m_tot + 2.0 * madd);
    const int leg = m->force_point == AMPH_FORCE_LEG;
    double ksum = 0.0, iadd = 0.0;
    for (int i = 0; i < 2; i++) {
        double a = g.foot[i].x + (leg ? 0.0 : 0.5 * g.foot[i].r2eq) - cx;
        ksum += kb * a * a;
        iadd += madd * a * a;
    }
    /* the buoyancy acts at the feet's bottoms (leg), or half the draft below
       the waterline (centroid) */
    const double h_app = o->h_G + (leg ? 1.0 : 0.5) * o->draft;
    o->sim_pitch = root_or_nan(ksum - o->m_tot * grav * h_app, o->I_tot + iadd);
    if (m->water_model == AMPH_WATER_NONE) o->sim_heave = o->sim_pitch = NAN;

    /* The simulated twist: the top (motor, spine and the eccentric at its
       axis) moves along x on the two legs, each leg with its foot pivoting
       about the foot's lowest point, L below the top, the joints' springs
       k_theta turning by the legs' angle. Lagrange on that angle:
       (M_top L^2 + sum I_pivot) theta'' = -(2 k_theta - g (M_top L + sum m_leg h_leg)) theta.
       Eq 16 has the legs pivot at their ends (L_v) and lumps half of each
       leg into the top. */
    {
        const double M = g.m_top_part + g.m_rotor;
        double inertia = 0.0, lift = 0.0, L = 0.0;
        for (int i = 0; i < 2; i++) {
            const double piv_y = g.foot[i].bottom_y; /* the foot's lowest point at rest */
            const double dx = g.leg_com_dx[i], dy = g.leg_com_y[i] - piv_y;
            inertia += g.I_leg_part[i] + g.m_leg_part[i] * (dx * dx + dy * dy);
            lift += g.m_leg_part[i] * dy;
            L += -0.5 * piv_y;
        }
        o->sim_twist = root_or_nan(2.0 * m->k_theta - grav * (M * L + lift), M * L * L + inertia);
    }
}
