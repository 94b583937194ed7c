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

/* ---------------------------------------------------------------- shallows */

/// Most points of the bottom under one foot.
#define AMPH_HYDRO_BOTTOM_MAX 16

/// The bottom under a foot: the ground's profile over the foot's extent, a
/// polyline in world axes (m, x not decreasing), as the terrain gives it.
/// n = 0: no bottom within reach (deep water). The ground lies below the
/// polyline; before its first point and past its last, the end segments go on.
typedef struct amph_hydro_bottom {
    int n;
    double p[AMPH_HYDRO_BOTTOM_MAX][2];
} amph_hydro_bottom;

/// The part of a polygon (n points, world, m, counterclockwise) that lies
/// under the water surface y = water_y and above the bottom (NULL or n = 0:
/// no bottom): its area (m^2, returned) and centroid (*cx, *cy; the
/// polygon's lowest point where the area is 0). Exact for any polygon and
/// any bottom polyline: the part under the surface, less, on each bottom
/// segment's span of x, its part under that segment's line.
AMPH_API double amph_hydro_cut(const double (*w)[2], int n, double water_y, const amph_hydro_bottom *bottom,
                               double *cx, double *cy);

/// The near-bottom law: the factor on a foot's vertical drag and on its
/// heave added mass when its lowest point is `gap` (m) above the bottom,
/// for a foot `width` (m) wide. Water pushed out from under a foot sinking
/// at v through a gap g leaves at about v width / (2 g) (continuity), so
/// its dynamic pressure grows as (width / 2g)^2 over the deep-water
/// drag's; the law counts only what exceeds its value at gap = width, where
/// it is off (exactly 1 from there down to deep water):
///     s = (width / 2) (1 / g - 1 / width),   factor = 1 + s^2   (g < width),
/// with g held at width / 4 or more (a foot that close, on the bottom or in
/// it: 3.25). The hold keeps the explicit drag stable on the lightest body
/// it acts on (a leg and its foot, 1.4 g, at sim.dt 1 ms): at width / 20 a
/// foot walking in a millimetre of water blew up. It is 1 for a width that
/// is not positive.
AMPH_API double amph_hydro_bottom_factor(double gap, double width);

/// Smallest gap the near-bottom law takes, as a fraction of the foot's width.
#define AMPH_HYDRO_BOTTOM_GAP_MIN 0.25

/// The geometric model on an outline of n points (counterclockwise, body
/// frame, m) carried by body b, in still water whose surface is at water_y.
AMPH_API void amph_hydro_geometric(const amph_hydro_coef *c, const double (*pts)[2], int n, const amph_hydro_body *b,
                                   double water_y, amph_hydro_out *out);

/// The same over a bottom (NULL or n = 0: deep water, exactly as
/// amph_hydro_geometric): buoyancy from the outline's part under the surface
/// and above the bottom (amph_hydro_cut), and the edges' pressure on their
/// parts above it only (the ground bears the rest).
AMPH_API void amph_hydro_geometric_over(const amph_hydro_coef *c, const double (*pts)[2], int n,
                                        const amph_hydro_body *b, double water_y, const amph_hydro_bottom *bottom,
                                        amph_hydro_out *out);

/// The potential model's drag: the same buoyancy, and the geometric
/// model's pressure law on each axis alone (the horizontal flow's
/// horizontal force, the vertical flow's vertical force: no lift), so that
/// its steady drag is the geometric model's calibrated c_x,f, c_x,b,
/// c_y,f and c_y,b and vertical flow pushes no foot along.
AMPH_API void amph_hydro_drag_over(const amph_hydro_coef *c, const double (*pts)[2], int n, const amph_hydro_body *b,
                                   double water_y, const amph_hydro_bottom *bottom, amph_hydro_out *o);

/// Depths and tilts of an amph_hydro_table.
#define AMPH_HYDRO_TABLE_DEPTHS 96
#define AMPH_HYDRO_TABLE_TILTS 21
/// rad: the table holds tilts of -this to +this (beyond: computed afresh)
#define AMPH_HYDRO_TABLE_TILT_MAX 0.5

/// The potential model's buoyancy and drag of one outline in deep water,
/// tabulated over the depth of its lowest point (nodes closer near it, as
/// the square of their index: the area grows as a power of the depth
/// there) and its tilt, so that a
/// step reads them instead of cutting the outline: at each node the
/// submerged area, its centroid (in the outline's frame) and the drag law
/// of amph_hydro_drag_over summed over the submerged edges for a unit
/// flow each way on each axis (the force is then -(rho/2) L_p u|u| times
/// it, u the flow at the centroid: the foot's own turning across its width
/// is left out, and so is the edges' moment about the centroid).
typedef struct amph_hydro_table {
    int ready[AMPH_HYDRO_TABLE_TILTS];     ///< 1: that tilt's row is filled (each is, when first asked for)
    double height[AMPH_HYDRO_TABLE_TILTS]; ///< m: the depth at which the tilted outline is all under
    /// area (m^2), centroid x and y (m), then s_x forward, backward, s_y up, down (m)
    double v[AMPH_HYDRO_TABLE_TILTS][AMPH_HYDRO_TABLE_DEPTHS][7];
} amph_hydro_table;

/// Fills t for the outline pts[0..n) (counterclockwise, its own frame):
/// every row (all 0: none, each filled when first asked for).
AMPH_API void amph_hydro_table_build(const amph_hydro_coef *c, const double (*pts)[2], int n, amph_hydro_table *t,
                                     int all);

/// The potential model's forces in deep water from t: the outline's frame
/// turned by its body's angle (rad; b's cos_a, sin_a are its cosine and
/// sine) and placed at (ox, oy), its
/// lowest point `depth` (m) under the surface at water_y; the flow at the
/// centroid from the body b's motion. Fills o as amph_hydro_drag_over
/// would (torque 0). 0, or -1 when the tilt is beyond the table (the
/// caller computes afresh).
AMPH_API int amph_hydro_table_forces(amph_hydro_table *t, const amph_hydro_coef *c, const double (*pts)[2], int n,
                                     double ox, double oy, double angle, const amph_hydro_body *b, double depth,
                                     amph_hydro_out *o);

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

/* ------------------------------------------------------------- radiation */

/// Most panels amph_hydro_radiation puts on a wetted contour.
#define AMPH_RADIATION_MAX_PANELS 256

/// Panels the potential model puts on each foot's wetted contour.
#define AMPH_RADIATION_PANELS 64

/// Linear radiation of a 2-D section at the surface of deep water, per unit
/// length and per unit density (multiply by rho L_p for a foot): modes 0
/// surge (x), 1 heave (y), 2 pitch (counterclockwise about the reference
/// point). a[i][k], b[i][k]: the force (moment) in mode i per unit
/// acceleration, velocity of mode k: m^2, m^2/s for the translations, one m
/// more for each pitch index. The force on the section is
/// -a xddot - b xdot for a motion at omega.
typedef struct amph_radiation {
    double omega, K;        ///< rad/s; omega^2 / g, 1/m
    double a[3][3];         ///< added mass over rho
    double b[3][3];         ///< wave damping over rho
    /// far-field waves of each mode per unit velocity: the potential tends
    /// to wave[k][s] e^{K y} e^{i K |x|} toward +x (s = 0) and -x (s = 1),
    /// (re, im), m^2/s per m/s; time as e^{-i omega t}
    double wave[3][2][2];
    double beam, draft;     ///< m: waterline width; the lowest point's depth
    double ref_x, ref_y;    ///< m: the pitch axis, in axes whose y = 0 is the waterline
    int panels, interior;   ///< panels on the wetted contour; on the interior waterline
} amph_radiation;

/// The radiation coefficients of the outline pts[0..n) (counterclockwise,
/// any frame), held level with its lowest point `draft` under the surface,
/// pitching about (ref_x, ref_y) of the same frame, at omega (rad/s;
/// INFINITY: the high-frequency limit, where the surface is a node of the
/// potential) under gravity g: Frank's close-fit source method with
/// `panels` panels on the wetted contour, and with irregular != 0 sources
/// on the interior waterline under which no water may flow up (an extended
/// condition that takes out the irregular frequencies). Returns 0, or -1
/// on bad input or an outline that crosses the surface more than twice.
AMPH_API int amph_hydro_radiation(const double (*pts)[2], int n, double draft, double ref_x, double ref_y,
                                  double omega, double g, int panels, int irregular, amph_radiation *out);

/// The mean horizontal push (N, + forward) on a section of length L_p (m)
/// whose modes move with complex velocity amplitudes u[k] (re, im; m/s,
/// rad/s; time as e^{-i omega t}) at r->omega: each side's wave, of
/// amplitude zeta = (omega / g) |sum_k u_k wave[k][side]|, carries
/// rho g zeta^2 / 4 of momentum a metre each second away from it, so the
/// section is pushed away from the side of the larger wave:
///     F = (rho g L_p / 4) (zeta_back^2 - zeta_fwd^2).
AMPH_API double amph_hydro_wave_drift(const amph_radiation *r, const double u[3][2], double rho, double g,
                                      double length);

/// The wave source of deep water at (xi, eta) (eta <= 0) seen at (x, y)
/// (y <= 0), with the time factor e^{-i omega t} and K = omega^2 / g (1/m):
/// G = ln r1 + ln r2 + 2 ln K + R + 2 pi e^{KY} sin(K|X|) - 2 pi i e^{KY} cos(KX),
/// X = x - xi, Y = y + eta (water/amph_hydro_radiation.c); G and its x and
/// y derivatives as (re, im).
AMPH_API void amph_hydro_wave_source(double K, double x, double y, double xi, double eta, double G[2], double Gx[2],
                                     double Gy[2]);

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
