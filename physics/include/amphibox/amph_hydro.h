// SPDX-License-Identifier: MIT
// amphibox — water forces on one foot, pure functions over plain structs
// (no Box2D). The `paper` model is Section 4 of the reference paper, eqs 38-45.
#ifndef AMPH_HYDRO_H
#define AMPH_HYDRO_H

#include "amph_export.h"
#include "amph_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/// The constants one foot's water forces need, SI.
typedef struct amph_hydro_coef {
    double rho, g;        ///< kg/m^3, m/s^2
    double length;        ///< m, L_p
    double r1, r2;        ///< m, D semi-axes: height 2 r1, bulge r2
    double r2eq;          ///< m, equivalent cuboid width pi r2 / 4 (amph_hydro_equivalent_width)
    double cx_fwd, cx_back, cy_fwd, cy_back, cl; ///< -
    /// m; 0: the horizontal drag and the lift act on the foot's depth of the
    /// moment (eqs 38-40); > 0: on this fixed depth whenever the foot is wet
    /// (water.fixed_area: the static draft), so that a lesson can tell the
    /// drag asymmetry from the dipping of the feet
    double fixed_depth;
} amph_hydro_coef;

/// Forces on one foot, N, world axes (x forward, y up).
typedef struct amph_hydro_out {
    double depth;   ///< m, submerged height min(-y, 2 r1), 0 out of the water
    double fx_drag; ///< horizontal drag, eqs 38-39 without lift
    double fx_lift; ///< lift, eq 40
    double fy_buoy; ///< buoyancy, eqs 42-43 (with r2,eq: see water/amph_hydro_paper.c)
    double fy_drag; ///< vertical drag, eqs 44-45
} amph_hydro_out;

/// Width of the cuboid with the D's height and area, m: pi r2 / 4 (Section 4).
AMPH_API double amph_hydro_equivalent_width(double r2);

/// Fills the coefficients of a D-shaped foot from the spec (foot.*, water.*).
AMPH_API void amph_hydro_coef_from_model(const amph_model *m, amph_hydro_coef *c);

/// The paper's model. y: height of the foot's lowest point above the
/// waterline (negative when submerged), m; vx, vy: the foot's velocity, m/s.
AMPH_API void amph_hydro_paper(const amph_hydro_coef *c, double y, double vx, double vy, amph_hydro_out *out);

/// Added mass of one foot, kg: eq 22 (a mass per unit length) times L_p, with
/// the added-mass coefficient cv and the half-beam b_e = r2,eq / 2 (not
/// defined in the paper; this choice gives its printed heave frequency of
/// 34.2 rad/s, eq 36).
AMPH_API double amph_hydro_added_mass(const amph_hydro_coef *c, double cv);

#ifdef __cplusplus
}
#endif

#endif
