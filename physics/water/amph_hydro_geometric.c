// SPDX-License-Identifier: MIT
// amphibox — the geometric water model: a foot's real outline, in its
// current pose, cut at the waterline.
//
// Buoyancy: rho g L_p times the submerged area, at the submerged centroid
// (Archimedes: exact for any outline and any tilt).
//
// Pressure on each submerged edge (a strip law, as Newtonian impact theory
// with a base-pressure term). With u the local velocity of the edge's middle
// relative to the still water (the foot turns with the robot, so pitch
// counts), n its outward normal, cos = u.n / |u| and q = rho |u|^2 / 2:
//   windward edges (cos > 0): p = +C_w q cos^6 (the flow's stagnation on
//     faces that meet it square; faces it meets at a slant feel little, as
//     the flow stays attached round a curve: cos^2, Newton's law, gives a
//     round side 68 % of a flat face's push, where bluff-body tables give
//     about half);
//   leeward edges (cos < 0): p = -C_b q |cos| (the wake's suction, going to
//     zero on edges the flow runs along, so that the force is continuous).
// Each edge pushes -p n times its length times L_p. Two constants, C_w and
// C_b, and the exponent 6: fitted once so that the default D at its static
// draft gives the paper's c_x,f = 1.15 and c_x,b = 2.15 (Section 4), and,
// sinking, c_y,b = 0.85 against the paper's 0.8 (the exponent sets this one;
// 6 keeps the law in products, no pow). The same law then gives, with no
// further constant:
//   - a symmetric outline the same drag forward and backward (the edges
//     mirror one another);
//   - rising, c_y,f = 0.29: a rising foot is held only by the wake below it,
//     where the paper takes 0.8 both ways;
//   - the horizontal push of vertical flow on a slanting side (the D's
//     curved bottom): that is what eq 40's lift stands for, so no separate
//     lift term is added (it would count it twice); its size is in the
//     calibration table (`drag`), as c_l.
#include <math.h>
#include <string.h>

#include "amph_hydro.h"
#include "amph_hydro_shallow.h"

/* One submerged edge from a to b (world, m): its pressure force and moment
   about the origin of the sums. */
typedef struct sums {
    double fx, fy, mz; /* N, N, N*m about (0, 0) of the world */
} sums;

/* The pressure law's force on an edge (its normal times its length Nx,
   Ny, its length squared L2) in the flow (ux, uy) relative to it, into
   *fx, *fy. */
static void strip_force(const amph_hydro_coef *c, double Nx, double Ny, double L2, double ux, double uy, double *fx,
                        double *fy) {
    *fx = *fy = 0.0;
    const double u2 = ux * ux + uy * uy;
    if (!(u2 > 0.0)) return;
    const double un = ux * Nx + uy * Ny; /* |u| L cos */
    double k; /* the pressure over rho/2: the edge's force is -(rho/2) k L_p N */
    if (un > 0.0) {
        const double cos2 = un * un / (u2 * L2);
        k = AMPH_HYDRO_CW * u2 * cos2 * cos2 * cos2;
    } else {
        k = -AMPH_HYDRO_CB * sqrt(u2) * (-un) / sqrt(L2);
    }
    const double f = -0.5 * c->rho * c->length * k; /* times N */
    *fx = f * Nx, *fy = f * Ny;
}

/* Edge a-e of a body b: its vector (ex, ey) and length squared, its
   middle and the middle's velocity relative to the water. 0 when it has
   no length. */
static int edge_flow(const amph_hydro_body *b, const double a[2], const double e[2], double d[2], double *L2,
                     double m[2], double u[2]) {
    d[0] = e[0] - a[0], d[1] = e[1] - a[1];
    *L2 = d[0] * d[0] + d[1] * d[1];
    if (!(*L2 > 0.0)) return 0;
    m[0] = 0.5 * (a[0] + e[0]), m[1] = 0.5 * (a[1] + e[1]);
    u[0] = b->vx - b->w * (m[1] - b->cy), u[1] = b->vy + b->w * (m[0] - b->cx);
    return 1;
}

/* The same law on each axis alone (the potential model's drag): the
   horizontal force of the horizontal flow, the vertical of the vertical,
   and no push across the flow (a slanted side turns no vertical flow into
   thrust: that is the radiation's to give). */
static void edge_drag_axes(const amph_hydro_coef *c, const amph_hydro_body *b, const double a[2], const double e[2],
                           sums *s) {
    double d[2], L2, m[2], u[2], fx, fy, dummy;
    if (!edge_flow(b, a, e, d, &L2, m, u)) return;
    strip_force(c, d[1], -d[0], L2, u[0], 0.0, &fx, &dummy);
    strip_force(c, d[1], -d[0], L2, 0.0, u[1], &dummy, &fy);
    s->fx += fx;
    s->fy += fy;
    s->mz += m[0] * fy - m[1] * fx;
}

static void edge_pressure(const amph_hydro_coef *c, const amph_hydro_body *b, const double a[2], const double e[2],
                          sums *s) {
    double d[2], L2, m[2], u[2], fx, fy;
    if (!edge_flow(b, a, e, d, &L2, m, u)) return;
    /* N = n L, the outward normal times the length, counterclockwise outline */
    strip_force(c, d[1], -d[0], L2, u[0], u[1], &fx, &fy);
    if (fx == 0.0 && fy == 0.0) return;
    s->fx += fx;
    s->fy += fy;
    s->mz += m[0] * fy - m[1] * fx;
}

void amph_hydro_geometric(const amph_hydro_coef *c, const double (*pts)[2], int n, const amph_hydro_body *b,
                          double water_y, amph_hydro_out *o) {
    amph_hydro_geometric_over(c, pts, n, b, water_y, NULL, o);
}

typedef void (*edge_law)(const amph_hydro_coef *, const amph_hydro_body *, const double *, const double *, sums *);

static void outline_forces(const amph_hydro_coef *c, const double (*pts)[2], int n, const amph_hydro_body *b,
                           double water_y, const amph_hydro_bottom *bottom, edge_law law, amph_hydro_out *o);

void amph_hydro_geometric_over(const amph_hydro_coef *c, const double (*pts)[2], int n, const amph_hydro_body *b,
                               double water_y, const amph_hydro_bottom *bottom, amph_hydro_out *o) {
    outline_forces(c, pts, n, b, water_y, bottom, edge_pressure, o);
}

void amph_hydro_drag_over(const amph_hydro_coef *c, const double (*pts)[2], int n, const amph_hydro_body *b,
                          double water_y, const amph_hydro_bottom *bottom, amph_hydro_out *o) {
    outline_forces(c, pts, n, b, water_y, bottom, edge_drag_axes, o);
}

static void outline_forces(const amph_hydro_coef *c, const double (*pts)[2], int n, const amph_hydro_body *b,
                           double water_y, const amph_hydro_bottom *bottom, edge_law law, amph_hydro_out *o) {
    if (bottom && bottom->n < 2) bottom = NULL;
    memset(o, 0, sizeof *o);
    /* the outline in the world, relative to the waterline, and its lowest point */
    double w[AMPH_OUTLINE_MAX][2];
    double low = INFINITY;
    if (n > AMPH_OUTLINE_MAX) n = AMPH_OUTLINE_MAX;
    for (int k = 0; k < n; k++) {
        w[k][0] = b->x + b->cos_a * pts[k][0] - b->sin_a * pts[k][1];
        w[k][1] = b->y + b->sin_a * pts[k][0] + b->cos_a * pts[k][1] - water_y;
        if (w[k][1] < low) low = w[k][1];
    }
    if (!(low < 0.0)) return;
    o->depth = -low;
    /* the submerged polygon's area and centroid (the outline cut by y <= 0,
       Sutherland-Hodgman on the fly: each edge's part under water, plus the
       waterline between them, which adds nothing to the shoelace sums at
       y = 0), and each submerged edge's pressure */
    double A2 = 0.0, Sx = 0.0, Sy = 0.0; /* 2 A, 6 A cx, 6 A cy */
    sums s = {0.0, 0.0, 0.0};
    for (int k = 0; k < n; k++) {
        const double *p = w[k], *q = w[(k + 1) % n];
        double a[2], e[2];
        const int pin = p[1] <= 0.0, qin = q[1] <= 0.0;
        if (!pin && !qin) continue;
        a[0] = p[0], a[1] = p[1], e[0] = q[0], e[1] = q[1];
        if (!pin || !qin) {
            const double t = p[1] / (p[1] - q[1]);
            const double x = p[0] + t * (q[0] - p[0]);
            if (!pin) a[0] = x, a[1] = 0.0;
            else e[0] = x, e[1] = 0.0;
        }
        const double cr = a[0] * e[1] - e[0] * a[1];
        A2 += cr;
        Sx += (a[0] + e[0]) * cr;
        Sy += (a[1] + e[1]) * cr;
        double aw[2] = {a[0], a[1] + water_y}, ew[2] = {e[0], e[1] + water_y};
        if (!bottom) {
            law(c, b, aw, ew, &s);
            continue;
        }
        /* over a bottom, only the edge's parts above it meet the water */
        double from[AMPH_HYDRO_PIECES][2], to[AMPH_HYDRO_PIECES][2];
        const int np = amph_hydro_above_bottom(aw, ew, bottom, from, to);
        for (int j = 0; j < np; j++) law(c, b, from[j], to[j], &s);
    }
    if (bottom) {
        /* the part above the bottom too (the sums above hold the part under
           the surface only) */
        for (int k = 0; k < n; k++) w[k][1] += water_y;
        double cx, cy;
        const double area = amph_hydro_cut((const double(*)[2])w, n, water_y, bottom, &cx, &cy);
        if (!(area > 0.0)) return;
        o->area = area;
        o->px = cx;
        o->py = cy;
    } else {
        if (!(A2 > 0.0)) return;
        o->area = 0.5 * A2;
        o->px = Sx / (3.0 * A2);
        o->py = Sy / (3.0 * A2) + water_y;
    }
    o->fy_buoy = c->rho * c->g * c->length * o->area;
    o->fx_drag = s.fx;
    o->fy_drag = s.fy;
    o->fx_lift = 0.0;
    /* the pressure's moment about the point where the total acts */
    o->torque = s.mz - (o->px * s.fy - o->py * s.fx);
}

/* The forces on the outline held level with its lowest point `draft` under
   the waterline, moving steadily at (vx, vy). */
static void steady(const amph_hydro_coef *c, const double (*pts)[2], int n, double draft, double vx, double vy,
                   amph_hydro_out *o) {
    double ymin = INFINITY;
    for (int k = 0; k < n; k++) ymin = fmin(ymin, pts[k][1]);
    amph_hydro_body b = {0.0, -ymin - draft, 1.0, 0.0, 0.0, 0.0, vx, vy, 0.0};
    amph_hydro_geometric(c, pts, n, &b, 0.0, o);
}

void amph_hydro_calibrate(const amph_hydro_coef *c, const double (*pts)[2], int n, double draft,
                          amph_hydro_calibration *cal) {
    const double U = 0.1, q = 0.5 * c->rho * U * U;
    const double ax = q * c->length * draft, ay = q * c->length * c->r2eq;
    const double al = q * c->length * c->r2 * draft / (2.0 * c->r1);
    amph_hydro_out o;
    steady(c, pts, n, draft, 0.0, 0.0, &o);
    cal->buoyancy = o.fy_buoy;
    steady(c, pts, n, draft, U, 0.0, &o);
    cal->cx_fwd = -o.fx_drag / ax;
    steady(c, pts, n, draft, -U, 0.0, &o);
    cal->cx_back = o.fx_drag / ax;
    steady(c, pts, n, draft, 0.0, U, &o);
    cal->cy_up = -o.fy_drag / ay;
    cal->cl_up = o.fx_drag / al;
    steady(c, pts, n, draft, 0.0, -U, &o);
    cal->cy_down = o.fy_drag / ay;
    cal->cl_down = o.fx_drag / al;
}

double amph_hydro_draft_for(const amph_hydro_coef *c, const double (*pts)[2], int n, double weight) {
    double ymin = INFINITY, ymax = -INFINITY;
    for (int k = 0; k < n; k++) ymin = fmin(ymin, pts[k][1]), ymax = fmax(ymax, pts[k][1]);
    double lo = 0.0, hi = ymax - ymin;
    amph_hydro_out o;
    steady(c, pts, n, hi, 0.0, 0.0, &o);
    if (!(o.fy_buoy >= weight)) return NAN;
    for (int it = 0; it < 60; it++) {
        const double mid = 0.5 * (lo + hi);
        steady(c, pts, n, mid, 0.0, 0.0, &o);
        if (o.fy_buoy < weight) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* ---------------------------------------------------------------- tables */

/* Row j of the table: its tilt's every depth. */
static void table_row(const amph_hydro_coef *c, const double (*pts)[2], int n, amph_hydro_table *t, int j) {
    const int NT = AMPH_HYDRO_TABLE_TILTS, ND = AMPH_HYDRO_TABLE_DEPTHS;
    const double q = 0.5 * c->rho * c->length;
    const double th = AMPH_HYDRO_TABLE_TILT_MAX * (2.0 * j / (NT - 1) - 1.0), ca = cos(th), sa = sin(th);
    double ymin = INFINITY, ymax = -INFINITY;
    for (int k = 0; k < n; k++) {
        const double y = sa * pts[k][0] + ca * pts[k][1];
        ymin = fmin(ymin, y), ymax = fmax(ymax, y);
    }
    t->height[j] = ymax - ymin;
    for (int k = 0; k < ND; k++) {
        /* closer near the lowest point: d = H (k / (ND - 1))^2 */
        const double u = (double)k / (ND - 1), d = t->height[j] * u * u;
        /* the outline's origin at (0, y0): its lowest point d under y = 0 */
        const double y0 = -ymin - d;
        double *v = t->v[j][k];
        amph_hydro_out o;
        const double flows[4][2] = {{1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}};
        for (int f = 0; f < 4; f++) {
            amph_hydro_body b = {0.0, y0, ca, sa, 0.0, y0, flows[f][0], flows[f][1], 0.0};
            outline_forces(c, pts, n, &b, 0.0, NULL, edge_drag_axes, &o);
            const double F = f < 2 ? o.fx_drag : o.fy_drag;
            v[3 + f] = -F * (f % 2 ? -1.0 : 1.0) / q; /* each one >= 0: the force against the flow */
        }
        v[0] = o.area;
        /* the centroid back in the outline's frame */
        const double rx = o.px, ry = o.py - y0;
        v[1] = o.area > 0.0 ? ca * rx + sa * ry : 0.0;
        v[2] = o.area > 0.0 ? -sa * rx + ca * ry : 0.0;
    }
    t->ready[j] = 1;
}

void amph_hydro_table_build(const amph_hydro_coef *c, const double (*pts)[2], int n, amph_hydro_table *t, int all) {
    for (int j = 0; j < AMPH_HYDRO_TABLE_TILTS; j++) {
        t->ready[j] = 0;
        if (all) table_row(c, pts, n, t, j);
    }
}

int amph_hydro_table_forces(amph_hydro_table *t, const amph_hydro_coef *c, const double (*pts)[2], int n, double ox,
                            double oy, double angle, const amph_hydro_body *b, double depth, amph_hydro_out *o) {
    const int NT = AMPH_HYDRO_TABLE_TILTS, ND = AMPH_HYDRO_TABLE_DEPTHS;
    memset(o, 0, sizeof *o);
    if (!(depth > 0.0)) return 0;
    /* the angle as the table's, in (-pi, pi] */
    const double th = angle - 2.0 * M_PI * floor((angle + M_PI) / (2.0 * M_PI));
    if (!(fabs(th) <= AMPH_HYDRO_TABLE_TILT_MAX)) return -1;
    double u = (th / AMPH_HYDRO_TABLE_TILT_MAX + 1.0) * 0.5 * (NT - 1);
    int j = (int)u;
    if (j > NT - 2) j = NT - 2;
    const double fj = u - j;
    if (!t->ready[j]) table_row(c, pts, n, t, j);
    if (!t->ready[j + 1]) table_row(c, pts, n, t, j + 1);
    double v[7] = {0};
    for (int r = 0; r < 2; r++) {
        const double H = t->height[j + r], w = r ? fj : 1.0 - fj;
        double kk = depth >= H ? (double)(ND - 1) : sqrt(depth / H) * (ND - 1);
        int k = (int)kk;
        if (k > ND - 2) k = ND - 2;
        const double fk = kk - k;
        const double *a = t->v[j + r][k], *e = t->v[j + r][k + 1];
        for (int m = 0; m < 7; m++) v[m] += w * (a[m] + fk * (e[m] - a[m]));
    }
    if (!(v[0] > 0.0)) return 0;
    o->depth = depth;
    o->area = v[0];
    o->px = ox + b->cos_a * v[1] - b->sin_a * v[2];
    o->py = oy + b->sin_a * v[1] + b->cos_a * v[2];
    const double ux = b->vx - b->w * (o->py - b->cy), uy = b->vy + b->w * (o->px - b->cx);
    const double q = 0.5 * c->rho * c->length;
    o->fy_buoy = c->rho * c->g * c->length * o->area;
    o->fx_drag = -q * ux * fabs(ux) * (ux >= 0.0 ? v[3] : v[4]);
    o->fy_drag = -q * uy * fabs(uy) * (uy >= 0.0 ? v[5] : v[6]);
    return 0;
}
