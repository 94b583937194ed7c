// SPDX-License-Identifier: MIT
// amphibox — water forces on one foot, pure functions over plain structs
// (no Box2D). Two models:
//  - `paper`: Section 4 of the reference paper, eqs 38-45, on one point per
//    foot (its height y and velocity);
//  - `geometric`: the foot's real outline in its current pose cut at the
//    waterline: buoyancy rho g L_p times the submerged area at its centroid
//    (Archimedes), and a pressure law on every submerged edge (see
//    water/amph_hydro_geometric.c for the law and its calibration).
#ifndef AMPH_HYDRO_H
#define AMPH_HYDRO_H

#include "amph_export.h"
#include "amph_spec.h"
#include "amph_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/// The constants one foot's water forces need, SI.
typedef struct amph_hydro_coef {
    double rho, g;        ///< kg/m^3, m/s^2
    double length;        ///< m, L_p
    double r1, r2;        ///< m, half the outline's height (the D's r1) and its width (the D's bulge r2)
    double r2eq;          ///< m, width of the cuboid with the outline's height and area (pi r2 / 4 for the D)
    double cx_fwd, cx_back, cy_fwd, cy_back, cl; ///< -, the paper model's coefficients, as they act on this foot
    double lift_dir;      ///< +1: eq 40's lift points forward (the D); -1: backward (a foot turned round)
    /// m; 0: the horizontal drag and the lift act on the foot's depth of the
    /// moment (eqs 38-40); > 0: on this fixed depth whenever the foot is wet
    /// (water.fixed_area: the static draft), so that a lesson can tell the
    /// drag asymmetry from the dipping of the feet
    double fixed_depth;
} amph_hydro_coef;

/// Forces on one foot, N, world axes (x forward, y up).
typedef struct amph_hydro_out {
    double depth;   ///< m, submerged height (paper: min(-y, 2 r1)), 0 out of the water
    double fx_drag; ///< horizontal drag (eqs 38-39; geometric: the edges' pressure, horizontal part)
    double fx_lift; ///< lift, eq 40 (geometric: 0, the edges' pressure holds it)
    double fy_buoy; ///< buoyancy (eqs 42-43 with r2,eq; geometric: rho g L_p times the submerged area)
    double fy_drag; ///< vertical drag (eqs 44-45; geometric: the edges' pressure, vertical part)
    /* geometric model only */
    double area;    ///< m^2, submerged part of the outline
    double px, py;  ///< m, world: where the force acts (the submerged centroid)
    double torque;  ///< N*m, counterclockwise, of the edges' pressure about (px, py)
} amph_hydro_out;

/// Width of the cuboid with the D's height and area, m: pi r2 / 4 (Section 4).
AMPH_API double amph_hydro_equivalent_width(double r2);

/// Fills the coefficients of foot i (AMPH_FOOT_FRONT or AMPH_FOOT_HIND) from
/// the spec and the foot's geometry. The paper's coefficients describe the D
/// with its blunt face backward; a foot whose outline's centroid lies behind
/// its leg (d_reversed, wedge_back) is that foot turned round: c_x,f and
/// c_x,b swap and eq 40's lift points backward.
AMPH_API void amph_hydro_coef_of_foot(const amph_spec *m, int i, const amph_foot_geom *fg, amph_hydro_coef *c);

/// The paper's model. y: height of the foot's force point above the
/// waterline (negative when submerged), m; vx, vy: its velocity, m/s.
AMPH_API void amph_hydro_paper(const amph_hydro_coef *c, double y, double vx, double vy, amph_hydro_out *out);

/// A rigid body's pose and motion, SI, world axes.
typedef struct amph_hydro_body {
    double x, y;        ///< m, the body's origin
    double cos_a, sin_a;///< its angle's cosine and sine
    double cx, cy;      ///< m, its centre of mass
    double vx, vy, w;   ///< m/s at the centre of mass, rad/s
} amph_hydro_body;

/// The geometric model on an outline of n points (counterclockwise, body
/// frame, m) carried by body b, in still water whose surface is at water_y.
AMPH_API void amph_hydro_geometric(const amph_hydro_coef *c, const double (*pts)[2], int n, const amph_hydro_body *b,
                                   double water_y, amph_hydro_out *out);

/// Coefficients the geometric model gives an outline held level at a draft,
/// in steady motion, against the paper's reference areas: L_p x draft for
/// the horizontal drag and the lift, L_p r2,eq for the vertical drag.
typedef struct amph_hydro_calibration {
    double cx_fwd, cx_back;  ///< moving forward, backward
    double cy_up, cy_down;   ///< rising (the paper's c_y,f), sinking (c_y,b)
    double cl_up, cl_down;   ///< horizontal force under vertical flow, + forward, as eq 40's c_l
    double buoyancy;         ///< N at rest
} amph_hydro_calibration;

/// Fills cal for the outline pts[0..n) (foot frame) at `draft` below the
/// waterline of its lowest point, at 0.1 m/s.
AMPH_API void amph_hydro_calibrate(const amph_hydro_coef *c, const double (*pts)[2], int n, double draft,
                                   amph_hydro_calibration *cal);

/// The draft (m, of the lowest point) at which the outline held level
/// carries `weight` (N) in the geometric model; NaN if it cannot, fully under.
AMPH_API double amph_hydro_draft_for(const amph_hydro_coef *c, const double (*pts)[2], int n, double weight);

/// The geometric model's pressure law (water/amph_hydro_geometric.c).
#define AMPH_HYDRO_CW 1.89 ///< windward: C_p = C_w cos^6 of the angle between flow and edge normal
#define AMPH_HYDRO_CB 0.32 ///< leeward: C_p = -C_b |cos| (the wake's suction)

/// Added mass of one foot, kg: eq 22 (a mass per unit length) times L_p, with
/// the added-mass coefficient cv and the half-beam b_e = r2,eq / 2 (not
/// defined in the paper; this choice gives its printed heave frequency of
/// 34.2 rad/s, eq 36).
AMPH_API double amph_hydro_added_mass(const amph_hydro_coef *c, double cv);

#ifdef __cplusplus
}
#endif

#endif
