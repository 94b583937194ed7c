// SPDX-License-Identifier: MIT
// Hydro forces of the paper's model (eqs 38-45) against values computed by
// hand, one case per branch. Table 1 and Section 4 coefficients:
// rho 1000, L_p 0.09, r1 0.01, r2 0.007, r2,eq = pi*0.007/4 = 5.4977871e-3.
#include <math.h>

#include "amph_hydro.h"
#include "ensure.h"

static amph_hydro_coef coef(void) {
    amph_spec m;
    amph_spec_default(&m);
    amph_robot_geom g;
    amph_robot_geometry(&m, &g, NULL);
    amph_hydro_coef c;
    amph_hydro_coef_of_foot(&m, AMPH_FOOT_FRONT, &g.foot[0], &c);
    /* the formulas on Table 1's D exactly (the outline's 64-segment polygon
       gives these to 0.05 %; model.lumped_geometry checks it) */
    c.r1 = 0.01, c.r2 = 0.007, c.r2eq = M_PI * 0.007 / 4.0;
    return c;
}

AMPH_TEST(hydro, out_of_water_is_zero) {
    amph_hydro_coef c = coef();
    amph_hydro_out o;
    amph_hydro_paper(&c, 0.001, 0.3, -0.4, &o); /* y > 0: every force zero */
    ENSURE(o.depth == 0.0 && o.fx_drag == 0.0 && o.fx_lift == 0.0 && o.fy_buoy == 0.0 && o.fy_drag == 0.0);
    amph_hydro_paper(&c, 0.0, 0.3, -0.4, &o); /* y = 0: eqs 38-45 say zero too */
    ENSURE(o.fx_drag == 0.0 && o.fy_buoy == 0.0 && o.fy_drag == 0.0 && o.fx_lift == 0.0);
}

AMPH_TEST(hydro, forward_and_rising) {
    amph_hydro_coef c = coef();
    amph_hydro_out o;
    amph_hydro_paper(&c, -0.005, 0.1, 0.2, &o);
    ENSURE_NEAR(o.depth, 0.005, 1e-15);
    /* eq 38, x-dot >= 0: 1/2 rho c_x,f L_p y x-dot^2 = -0.5*1000*1.15*0.09*0.005*0.01 */
    ENSURE_NEAR(o.fx_drag, -2.5875e-3, 1e-12);
    /* eq 40: 1/2 rho c_l L_p r2 d y-dot^2, d = 0.005/0.02 = 0.25 */
    ENSURE_NEAR(o.fx_lift, 1.4175e-4, 1e-12);
    /* eq 42 with r2,eq: rho g L_p r2,eq depth = 1000*9.81*0.09*5.4977871e-3*0.005 */
    ENSURE_NEAR(o.fy_buoy, 2.426998e-2, 1e-8);
    /* eq 44, y-dot >= 0: -1/2 rho c_y,f L_p r2,eq y-dot^2 */
    ENSURE_NEAR(o.fy_drag, -7.916813e-3, 1e-9);
}

AMPH_TEST(hydro, backward_and_sinking) {
    amph_hydro_coef c = coef();
    c.cy_back = 1.2; /* tell the two vertical branches apart */
    amph_hydro_out o;
    amph_hydro_paper(&c, -0.005, -0.1, -0.2, &o);
    /* eq 38, x-dot < 0: -1/2 rho c_x,b L_p y x-dot^2 = +0.5*1000*2.15*0.09*0.005*0.01 */
    ENSURE_NEAR(o.fx_drag, 4.8375e-3, 1e-12);
    /* eq 40 as printed: forward whatever the direction of the vertical motion */
    ENSURE_NEAR(o.fx_lift, 1.4175e-4, 1e-12);
    /* eq 44, y-dot < 0: +1/2 rho c_y,b L_p r2,eq y-dot^2 with c_y,b = 1.2 */
    ENSURE_NEAR(o.fy_drag, 1.1875220e-2, 1e-9);
}

AMPH_TEST(hydro, capped_at_full_submersion) {
    amph_hydro_coef c = coef();
    amph_hydro_out o;
    amph_hydro_paper(&c, -0.03, -0.1, 0.0, &o);
    ENSURE_NEAR(o.depth, 0.02, 1e-15); /* 2 r1 */
    ENSURE_NEAR(o.fy_buoy, 9.7079925e-2, 1e-9);
    ENSURE_NEAR(o.fx_drag, 0.5 * 1000 * 2.15 * 0.09 * 0.02 * 0.01, 1e-12);
    ENSURE_NEAR(o.fx_lift, 0.0, 0.0); /* no vertical motion, no lift */
}

AMPH_TEST(hydro, added_mass) {
    amph_spec m;
    amph_spec_default(&m);
    /* eq 22 times L_p, b_e = r2,eq/2: 1.4 * 0.5 * 1000 * pi * (2.7488936e-3)^2 * 0.09 */
    amph_hydro_coef c = coef(); /* added mass takes the foot's coefficients */
    ENSURE_NEAR(amph_hydro_added_mass(&c, m.water_cv), 1.4955684e-3, 1e-9);
}

AMPH_TEST(hydro, fixed_area_holds_the_horizontal_forces_on_a_fixed_depth) {
    /* water.fixed_area: at 5 mm deep with a fixed depth of 7.58 mm, drag and
       lift are those at 7.58 mm (eqs 38, 40 are linear in the depth),
       buoyancy and vertical drag those at 5 mm; out of the water, nothing */
    amph_hydro_coef c = coef();
    c.fixed_depth = 0.00758;
    amph_hydro_out o;
    amph_hydro_paper(&c, -0.005, 0.1, 0.2, &o);
    ENSURE_NEAR(o.fx_drag, -0.5 * 1000 * 1.15 * 0.09 * 0.00758 * 0.01, 1e-12);
    ENSURE_NEAR(o.fx_lift, 0.5 * 1000 * 0.045 * 0.09 * 0.007 * (0.00758 / 0.02) * 0.04, 1e-12);
    ENSURE_NEAR(o.fy_buoy, 2.426998e-2, 1e-8);
    ENSURE_NEAR(o.depth, 0.005, 1e-15);
    amph_hydro_paper(&c, 0.001, 0.1, 0.2, &o);
    ENSURE(o.fx_drag == 0.0 && o.fx_lift == 0.0 && o.fy_buoy == 0.0);
}

/* ---------------------------------------------------------------- geometric model */

/* The outline of a built-in foot (foot frame) as a point array. */
static int outline_pts(int shape, double pts[AMPH_OUTLINE_MAX][2]) {
    amph_outline o;
    if (amph_outline_builtin(shape, 0.01, 0.007, 0.5, &o, NULL) != 0) return 0;
    for (int k = 0; k < o.n; k++) pts[k][0] = o.p[k][0], pts[k][1] = o.p[k][1];
    return o.n;
}

/* The submerged area and centroid (body frame) the geometric model finds
   for the outline on a body at height y0, angle phi, water at y = 0. */
static void cut(int n, double pts[AMPH_OUTLINE_MAX][2], double y0, double phi, double *A, double *cx, double *cy) {
    amph_hydro_coef c = coef();
    amph_hydro_body b = {0.0, y0, cos(phi), sin(phi), 0.0, y0, 0.0, 0.0, 0.0};
    amph_hydro_out o;
    amph_hydro_geometric(&c, (const double(*)[2])pts, n, &b, 0.0, &o);
    *A = o.area;
    /* back into the body frame */
    const double dx = o.px, dy = o.py - y0;
    *cx = cos(phi) * dx + sin(phi) * dy;
    *cy = -sin(phi) * dx + cos(phi) * dy;
}

AMPH_TEST(hydro, geometric_cut_of_the_d_is_an_elliptical_segment) {
    /* The D: half ellipse x >= 0, (x/a)^2 + (y/b)^2 <= 1, a = r2 = 7 mm,
       b = r1 = 10 mm, centre at the leg's end. X = x b/a maps it onto a
       half disc of radius b; areas scale by b/a, centroids map to centroids.
       Level at draft d the water cuts the half disc below y = -h, h = b - d:
       half the circular segment S = b^2 acos(h/b) - h sqrt(b^2 - h^2), with
       centroid y = -(2/3)(b^2 - h^2)^(3/2) / S and X = int_{-b}^{-h}
       (b^2 - y^2)/2 dy / (S/2). Tilted, while the waterline cuts the arc
       only, the whole segment of the disc under the line (the line mapped
       too) is under water. To 0.5 % (the 64-segment outline). */
    double pts[AMPH_OUTLINE_MAX][2];
    const int n = outline_pts(AMPH_SHAPE_D, pts);
    ENSURE(n == 65);
    const double a = 0.007, b = 0.01, k = b / a;
    const double drafts[] = {0.003, 0.0075788, 0.012, 0.018};
    for (int i = 0; i < 4; i++) {
        const double d = drafts[i], h = b - d;
        const double S = b * b * acos(h / b) - h * sqrt(b * b - h * h);
        const double Y = -(2.0 / 3.0) * pow(b * b - h * h, 1.5) / S;
        const double X = 0.5 * (b * b * (b - h) - (b * b * b - h * h * h) / 3.0) / (0.5 * S);
        double A, cx, cy;
        cut(n, pts, -(-b) - d, 0.0, &A, &cx, &cy); /* the lowest point (0, -b) at -d */
        ENSURE_NEAR(A, 0.5 * S / k, 0.005 * 0.5 * S / k);
        ENSURE_NEAR(cx, X / k, 0.005 * X / k);
        ENSURE_NEAR(cy, Y, 0.005 * fabs(Y));
    }
    /* tilted nose down by 50 and 60 degrees, the bulge dipped 1 and 1.5 mm */
    const double tilts[] = {-50.0, -60.0}, depths[] = {0.001, 0.0015};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            const double phi = tilts[i] * M_PI / 180.0, sn = sin(phi), cs = cos(phi);
            /* water: sn x + cs y <= c in the body frame; in the disc's frame
               (X = k x) the unit normal N and offset C */
            const double nx = sn / k, ny = cs, len = hypot(nx, ny);
            const double Nx = nx / len, Ny = ny / len;
            /* the lowest point of the disc along N is at -b N: put it d under */
            const double C = -b + depths[j];
            const double hh = -C; /* the centre's distance above the line */
            /* both ends of the chord on the bulge side (X > 0) */
            const double half = sqrt(b * b - hh * hh);
            const double e1 = -hh * Nx + half * -Ny, e2 = -hh * Nx - half * -Ny;
            ENSURE(e1 > 0.0 && e2 > 0.0);
            const double S = b * b * acos(hh / b) - hh * sqrt(b * b - hh * hh);
            const double dist = (2.0 / 3.0) * pow(b * b - hh * hh, 1.5) / S;
            const double X = -dist * Nx, Y = -dist * Ny;
            /* the body's height that puts the line there: c = C len, and the
               world waterline y = 0 means sn x + cs y = -y0 */
            const double y0 = -C * len;
            double A, cx, cy;
            cut(n, pts, y0, phi, &A, &cx, &cy);
            ENSURE_NEAR(A, S / k, 0.005 * S / k);
            ENSURE_NEAR(cx, X / k, 0.005 * fabs(X / k));
            ENSURE_NEAR(cy, Y, 0.005 * fabs(Y));
        }
}

AMPH_TEST(hydro, geometric_cut_of_a_rectangle) {
    /* rect: w = pi r2 / 4 wide, 2 r1 tall, centred on the leg. Level at
       draft d: area w d, centroid (0, -r1 + d/2). Tilted by phi with the
       waterline across both sides: a trapezoid with sides dl, dr, area
       w (dl + dr)/2, centroid x = w (dr - dl) / (6 (dl + dr)). Exact (1e-12). */
    double pts[AMPH_OUTLINE_MAX][2];
    const int n = outline_pts(AMPH_SHAPE_RECT, pts);
    ENSURE(n == 4);
    const double w = M_PI * 0.007 / 4.0, r1 = 0.01;
    for (double d = 0.002; d < 0.02; d += 0.004) {
        double A, cx, cy;
        cut(n, pts, r1 - d, 0.0, &A, &cx, &cy);
        ENSURE_NEAR(A, w * d, 1e-12 * w * d);
        ENSURE_NEAR(cx, 0.0, 1e-15);
        ENSURE_NEAR(cy, -r1 + 0.5 * d, 1e-15);
    }
    const double phi = 10.0 * M_PI / 180.0, y0 = 0.005;
    /* depth under the line along the body's y at x: the line sn x + cs y = -y0 */
    const double yl = (-y0 - sin(phi) * (-w / 2)) / cos(phi), yr = (-y0 - sin(phi) * (w / 2)) / cos(phi);
    const double dl = yl + r1, dr = yr + r1;
    ENSURE(dl > 0.0 && dr > 0.0 && dl < 2 * r1 && dr < 2 * r1);
    double A, cx, cy;
    cut(n, pts, y0, phi, &A, &cx, &cy);
    ENSURE_NEAR(A, w * (dl + dr) / 2, 1e-12 * w * (dl + dr));
    ENSURE_NEAR(cx, w * (dr - dl) / (6 * (dl + dr)), 1e-12);
}

AMPH_TEST(hydro, geometric_calibration_and_symmetry) {
    /* The D at the draft where it carries half the robot (8.09 mm, a little
       deeper than the paper's cuboid gives: the D narrows at its bottom):
       c_x,f, c_x,b and the sinking c_y,b within 10 % of the paper's 1.15,
       2.15 and 0.8 (Section 4). A symmetric outline drags the same both
       ways. Against Hoerner's two-dimensional bodies (Fluid-Dynamic Drag,
       1965): a half-cylinder round side first 1.20 (10 %), flat side first
       2.30 (the hollow half-tube, 10 %); a long flat plate across the flow
       1.98 (15 %: the law gives 2.21). */
    amph_hydro_coef c = coef();
    double pts[AMPH_OUTLINE_MAX][2];
    int n = outline_pts(AMPH_SHAPE_D, pts);
    const double half_weight = 0.5 * 7.5e-3 * 9.81;
    const double d = amph_hydro_draft_for(&c, (const double(*)[2])pts, n, half_weight);
    ENSURE_RANGE(d, 0.0080, 0.0082);
    amph_hydro_calibration cal;
    amph_hydro_calibrate(&c, (const double(*)[2])pts, n, d, &cal);
    fprintf(stderr, "  D at %.3f mm: cx_fwd %.3f cx_back %.3f cy_up %.3f cy_down %.3f cl_up %.3f cl_down %.3f\n",
            1e3 * d, cal.cx_fwd, cal.cx_back, cal.cy_up, cal.cy_down, cal.cl_up, cal.cl_down);
    ENSURE_NEAR(cal.buoyancy, half_weight, 1e-9);
    ENSURE_NEAR(cal.cx_fwd, 1.15, 0.115);
    ENSURE_NEAR(cal.cx_back, 2.15, 0.215);
    ENSURE_NEAR(cal.cy_down, 0.8, 0.08);
    ENSURE(cal.cy_up < cal.cy_down); /* a rising foot has only the wake below it */
    for (int shape = AMPH_SHAPE_RECT; shape <= AMPH_SHAPE_PLATE; shape++) {
        if (shape == AMPH_SHAPE_WEDGE_FWD || shape == AMPH_SHAPE_WEDGE_BACK) continue;
        n = outline_pts(shape, pts);
        amph_hydro_calibrate(&c, (const double(*)[2])pts, n, 0.006, &cal);
        ENSURE_NEAR(cal.cx_fwd, cal.cx_back, 1e-12 * cal.cx_back);
        ENSURE_NEAR(cal.cl_up, 0.0, 1e-9);
    }
    /* whole outlines under water: the drag on their frontal height */
    amph_outline o;
    ENSURE(amph_outline_builtin(AMPH_SHAPE_D, 0.01, 0.01, 0.5, &o, NULL) == 0);
    for (int k = 0; k < o.n; k++) pts[k][0] = o.p[k][0], pts[k][1] = o.p[k][1];
    amph_hydro_calibrate(&c, (const double(*)[2])pts, o.n, 0.03, &cal);
    const double kx = 0.03 / 0.02; /* reference L_p x draft, frontal height 20 mm */
    ENSURE_NEAR(cal.cx_fwd * kx, 1.20, 0.12);
    ENSURE_NEAR(cal.cx_back * kx, 2.30, 0.23);
    const double plate[4][2] = {{-0.001, -0.01}, {0.001, -0.01}, {0.001, 0.01}, {-0.001, 0.01}};
    amph_hydro_calibrate(&c, plate, 4, 0.03, &cal);
    ENSURE_NEAR(cal.cx_fwd * kx, 1.98, 0.15 * 1.98);
}
