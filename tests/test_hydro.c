// SPDX-License-Identifier: MIT
// Hydro forces of the paper's model (eqs 38-45) against values computed by
// hand, one case per branch. Table 1 and Section 4 coefficients:
// rho 1000, L_p 0.09, r1 0.01, r2 0.007, r2,eq = pi*0.007/4 = 5.4977871e-3.
#include <math.h>
#include <stdio.h>
#include <string.h>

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

/* ---------------------------------------------------------------- shallows */

/* A rectangle w wide, from y = -D (its bottom) to H, counterclockwise. */
static int rect_pts(double w, double D, double H, double p[4][2]) {
    const double r[4][2] = {{0.0, -D}, {w, -D}, {w, H}, {0.0, H}};
    memcpy(p, r, sizeof r);
    return 4;
}

AMPH_TEST(hydro, the_shallows_cut_a_rectangle_as_its_closed_form) {
    /* A rectangle w = 7 mm wide, its bottom D = 6 mm under the waterline,
       over a bottom that slopes up across it. By hand:
       - the line y = -D + d0 + m x (d0 = 1 mm, m = 0.2) lies inside the
         rectangle all across it: the ground holds a trapezoid of heights d0
         and d0 + m w, area w (2 d0 + m w) / 2, and the water the rest of
         w D;
       - the line y = -D - 1 mm + m x (m = 0.4) enters it at x* = 2.5 mm: the
         ground holds a triangle (w - x*) (m w - 1 mm) / 2;
       - a bottom under the whole rectangle cuts nothing (w D). */
    const double w = 0.007, D = 0.006, H = 0.01;
    double p[4][2], cx, cy;
    rect_pts(w, D, H, p);
    amph_hydro_bottom b = {2, {{-0.01, -D + 0.001 - 0.2 * 0.01}, {0.02, -D + 0.001 + 0.2 * 0.02}}};
    double A = amph_hydro_cut((const double(*)[2])p, 4, 0.0, &b, &cx, &cy);
    const double trap = w * (2.0 * 0.001 + 0.2 * w) / 2.0;
    ENSURE_NEAR(A, w * D - trap, 1e-15);
    /* the centroid: the whole's moments less the trapezoid's (two
       triangles and a rectangle, by hand) */
    const double y_lo = -D, h0 = 0.001, h1 = 0.001 + 0.2 * w;
    const double rx = w / 2.0 * w * h0, ry = (y_lo + h0 / 2.0) * w * h0; /* the rectangle under h0 */
    const double tA = w * (h1 - h0) / 2.0, tx = 2.0 * w / 3.0 * tA, ty = (y_lo + h0 + (h1 - h0) / 3.0) * tA;
    ENSURE_NEAR(cx, (w / 2.0 * w * D - rx - tx) / A, 1e-12);
    ENSURE_NEAR(cy, (-D / 2.0 * w * D - ry - ty) / A, 1e-12);
    amph_hydro_bottom b2 = {2, {{0.0, -D - 0.001}, {0.01, -D - 0.001 + 0.4 * 0.01}}};
    A = amph_hydro_cut((const double(*)[2])p, 4, 0.0, &b2, &cx, &cy);
    ENSURE_NEAR(A, w * D - (w - 0.0025) * (0.4 * w - 0.001) / 2.0, 1e-15);
    amph_hydro_bottom deep = {2, {{-1.0, -0.1}, {1.0, -0.1}}};
    ENSURE_NEAR(amph_hydro_cut((const double(*)[2])p, 4, 0.0, &deep, &cx, &cy), w * D, 1e-15);
    /* a kinked bottom (a shore meeting a level bank at the waterline, as
       the pool's far end): 2 mm deep at x = 0, up at m = 0.5 to the
       waterline at x = 4 mm, level beyond: water over the first 4 mm only,
       a triangle 4 mm x 2 mm (the rectangle's bottom lies under the ground
       there from x = 0: D = 6 mm > 2 mm) */
    amph_hydro_bottom k = {3, {{-0.001, -0.0025}, {0.004, 0.0}, {0.012, 0.0}}};
    ENSURE_NEAR(amph_hydro_cut((const double(*)[2])p, 4, 0.0, &k, &cx, &cy), 0.004 * 0.002 / 2.0, 1e-15);
    ENSURE_NEAR(cx, 0.004 / 3.0, 1e-12);
    ENSURE_NEAR(cy, -0.002 / 3.0, 1e-12);
}

/* The part of a polygon under y = 0 and above a bottom, by counting the
   points of an N x N grid over its box (independent of the clipping). */
static double grid_cut(const double (*w)[2], int n, const amph_hydro_bottom *b, int N) {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (int k = 0; k < n; k++)
        x0 = fmin(x0, w[k][0]), x1 = fmax(x1, w[k][0]), y0 = fmin(y0, w[k][1]), y1 = fmax(y1, w[k][1]);
    const double hx = (x1 - x0) / N, hy = (y1 - y0) / N;
    long in = 0;
    for (int i = 0; i < N; i++) {
        const double x = x0 + (i + 0.5) * hx;
        /* the ground's height at x: its segment's line */
        double g = -INFINITY;
        for (int s = 0; s + 1 < b->n; s++)
            if ((x >= b->p[s][0] || s == 0) && (x <= b->p[s + 1][0] || s + 2 == b->n) && b->p[s + 1][0] > b->p[s][0])
                g = b->p[s][1] + (x - b->p[s][0]) * (b->p[s + 1][1] - b->p[s][1]) / (b->p[s + 1][0] - b->p[s][0]);
        for (int j = 0; j < N; j++) {
            const double y = y0 + (j + 0.5) * hy;
            if (!(y < 0.0) || !(y > g)) continue;
            int c = 0; /* crossings of a ray to +x */
            for (int k = 0; k < n; k++) {
                const double *p = w[k], *q = w[(k + 1) % n];
                if ((p[1] > y) != (q[1] > y) && x < p[0] + (y - p[1]) / (q[1] - p[1]) * (q[0] - p[0])) c ^= 1;
            }
            in += c;
        }
    }
    return (double)in * hx * hy;
}

AMPH_TEST(hydro, the_shallows_cut_a_tilted_d_as_a_grid_counts_it) {
    /* The D tilted 12 degrees nose down, 6 mm deep at its lowest point, on
       a shore rising at 8 degrees whose line crosses it, with the bank's
       kink over it: the clipped area against a 1500 x 1500 grid's count,
       to 0.2 % (the grid's error at the outline: 0.13 % of the whole part
       under water, which falls to 0.04 % at 4500). */
    double pts[AMPH_OUTLINE_MAX][2], w[AMPH_OUTLINE_MAX][2];
    const int n = outline_pts(AMPH_SHAPE_D, pts);
    const double phi = -12.0 * M_PI / 180.0, c = cos(phi), s = sin(phi);
    double low = INFINITY;
    for (int k = 0; k < n; k++) {
        w[k][0] = c * pts[k][0] - s * pts[k][1];
        w[k][1] = s * pts[k][0] + c * pts[k][1];
        low = fmin(low, w[k][1]);
    }
    for (int k = 0; k < n; k++) w[k][1] += -0.006 - low;
    const double m = tan(8.0 * M_PI / 180.0);
    amph_hydro_bottom b = {3, {{-0.02, -0.0045 - m * 0.02}, {0.005, -0.0045 + m * 0.005}, {0.03, -0.0045 + m * 0.005}}};
    double cx, cy;
    const double A = amph_hydro_cut((const double(*)[2])w, n, 0.0, &b, &cx, &cy);
    const double G = grid_cut((const double(*)[2])w, n, &b, 1500);
    const amph_hydro_bottom none = {0, {{0.0}}};
    const double whole = grid_cut((const double(*)[2])w, n, &none, 1500);
    double ex, ey;
    const double A0 = amph_hydro_cut((const double(*)[2])w, n, 0.0, NULL, &ex, &ey);
    ENSURE(A > 0.2 * whole && A < 0.9 * whole);
    ENSURE_NEAR(A, G, 0.002 * G);
    /* the part the bottom takes away, which the grid's first-order error at
       the outline (0.13 % of the whole here, a third of it at 4500) leaves
       out: to 0.05 % */
    ENSURE_NEAR(A0 - A, whole - G, 0.0005 * (whole - G));
}

AMPH_TEST(hydro, the_near_bottom_law_at_its_limits) {
    /* factor = 1 + s^2, s = (w / 2)(1/g - 1/w): exactly 1 from g = w on (and
       for any g without a width), 1.25 at g = w / 2 (s = 1/2), 3.25 at w / 4
       (s = 3/2) and held there nearer (on the bottom, in it); it joins 1 at
       g = w with no step and no kink (s ~ (w - g) / 2w there). */
    const double w = 0.007;
    ENSURE(amph_hydro_bottom_factor(w, w) == 1.0);
    ENSURE(amph_hydro_bottom_factor(0.1, w) == 1.0);
    ENSURE(amph_hydro_bottom_factor(INFINITY, w) == 1.0);
    ENSURE(amph_hydro_bottom_factor(0.001, 0.0) == 1.0);
    ENSURE_NEAR(amph_hydro_bottom_factor(w / 2.0, w), 1.25, 1e-12);
    ENSURE_NEAR(amph_hydro_bottom_factor(w / 4.0, w), 3.25, 1e-12);
    ENSURE_NEAR(amph_hydro_bottom_factor(0.0, w), 3.25, 1e-12);
    ENSURE_NEAR(amph_hydro_bottom_factor(-0.001, w), 3.25, 1e-12);
    const double e = 1e-4;
    ENSURE_NEAR(amph_hydro_bottom_factor(w * (1.0 - e), w), 1.0 + 0.25 * e * e / ((1 - e) * (1 - e)), 1e-15);
    /* it grows as the gap closes */
    double prev = 1.0;
    for (int k = 1; k <= 20; k++) {
        const double f = amph_hydro_bottom_factor(w * (1.0 - 0.0375 * k), w);
        ENSURE(f > prev);
        prev = f;
    }
}

AMPH_TEST(hydro, the_geometric_model_over_a_bottom) {
    /* Over a bottom that cuts nothing the geometric model is what it is in
       deep water, to the bit; over one that cuts the D its buoyancy is
       rho g L_p times the cut (amph_hydro_cut), and the edges' pressure
       acts on their parts above the bottom only: sinking onto a bottom
       that hides the D's lower half, its vertical drag is less. */
    amph_hydro_coef c = coef();
    double pts[AMPH_OUTLINE_MAX][2];
    const int n = outline_pts(AMPH_SHAPE_D, pts);
    const double y0 = 0.01 - 0.008; /* the lowest point 8 mm deep */
    amph_hydro_body body = {0.0, y0, 1.0, 0.0, 0.003, y0, 0.01, -0.05, 0.0};
    amph_hydro_out deep, over, cutb;
    amph_hydro_geometric(&c, (const double(*)[2])pts, n, &body, 0.0, &deep);
    amph_hydro_bottom far = {2, {{-0.02, -0.0081}, {0.02, -0.0081}}};
    amph_hydro_geometric_over(&c, (const double(*)[2])pts, n, &body, 0.0, &far, &over);
    ENSURE(memcmp(&deep.fy_drag, &over.fy_drag, sizeof deep.fy_drag) == 0);
    ENSURE(memcmp(&deep.fx_drag, &over.fx_drag, sizeof deep.fx_drag) == 0);
    ENSURE_NEAR(over.fy_buoy, deep.fy_buoy, 1e-15);
    amph_hydro_bottom half = {2, {{-0.02, -0.004}, {0.02, -0.004}}};
    amph_hydro_geometric_over(&c, (const double(*)[2])pts, n, &body, 0.0, &half, &cutb);
    double w[AMPH_OUTLINE_MAX][2], cx, cy;
    for (int k = 0; k < n; k++) w[k][0] = pts[k][0], w[k][1] = pts[k][1] + y0;
    const double A = amph_hydro_cut((const double(*)[2])w, n, 0.0, &half, &cx, &cy);
    ENSURE_NEAR(cutb.fy_buoy, c.rho * c.g * c.length * A, 1e-12);
    ENSURE_NEAR(cutb.area, A, 1e-15);
    ENSURE(A > 0.5 * deep.area && A < 0.75 * deep.area);
    ENSURE(cutb.fy_drag > 0.0 && cutb.fy_drag < deep.fy_drag);
}
