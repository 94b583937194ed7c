// SPDX-License-Identifier: MIT
// amphibox — the shallows: the part of a foot under the water and above the
// bottom, and the near-bottom law (amph_hydro.h).
//
// A bottom is the ground's profile under the foot, a polyline. On the span
// of x of each of its segments the ground is one half-plane, so the part of
// the submerged polygon inside the ground is, span by span, the polygon
// clipped by three half-planes (x at or past the span's start, before its
// end, under the segment's line). Sutherland-Hodgman clipping by a half-plane
// gives a polygon whose shoelace sums are exact for any simple polygon,
// convex or not (where the cut leaves two parts, they are joined by edges
// along the cut line, which add nothing to the area or its moments).
#include "amph_hydro_shallow.h"

#include <math.h>
#include <string.h>

/// Room for a clipped polygon: each cut adds at most one point per crossing.
#define CLIP_MAX (4 * AMPH_OUTLINE_MAX + 16)

/* Keeps the part of in[0..n) where a x + b y + c <= 0 into out (at most
   CLIP_MAX points); returns its count. */
static int clip(const double (*in)[2], int n, double a, double b, double c, double (*out)[2]) {
    int m = 0;
    for (int k = 0; k < n; k++) {
        const double *p = in[k], *q = in[(k + 1) % n];
        const double fp = a * p[0] + b * p[1] + c, fq = a * q[0] + b * q[1] + c;
        if (fp <= 0.0 && m < CLIP_MAX) out[m][0] = p[0], out[m][1] = p[1], m++;
        if ((fp < 0.0 && fq > 0.0) || (fp > 0.0 && fq < 0.0)) {
            const double t = fp / (fp - fq);
            if (m < CLIP_MAX) out[m][0] = p[0] + t * (q[0] - p[0]), out[m][1] = p[1] + t * (q[1] - p[1]), m++;
        }
    }
    return m;
}

/* Twice the area and six times its first moments. */
static void shoelace(const double (*w)[2], int n, double *A2, double *Sx, double *Sy) {
    *A2 = *Sx = *Sy = 0.0;
    for (int k = 0; k < n; k++) {
        const double *p = w[k], *q = w[(k + 1) % n];
        const double cr = p[0] * q[1] - q[0] * p[1];
        *A2 += cr;
        *Sx += (p[0] + q[0]) * cr;
        *Sy += (p[1] + q[1]) * cr;
    }
}

/* Segment k of the bottom (from point k to k + 1) as its span [*x0, *x1)
   (the first from -inf, the last to +inf) and its line y = ya + (x - xa)
   slope; 0 when it is vertical (a step: the spans beside it hold it). */
static int bottom_segment(const amph_hydro_bottom *bt, int k, double *x0, double *x1, double *xa, double *ya,
                          double *slope) {
    const double *p = bt->p[k], *q = bt->p[k + 1];
    if (!(q[0] > p[0])) return 0;
    *x0 = k == 0 ? -INFINITY : p[0];
    *x1 = k + 2 == bt->n ? INFINITY : q[0];
    *xa = p[0], *ya = p[1];
    *slope = (q[1] - p[1]) / (q[0] - p[0]);
    return 1;
}

double amph_hydro_cut(const double (*w)[2], int n, double water_y, const amph_hydro_bottom *bottom, double *cx,
                      double *cy) {
    double sub[CLIP_MAX][2], s1[CLIP_MAX][2], s2[CLIP_MAX][2];
    if (n > AMPH_OUTLINE_MAX) n = AMPH_OUTLINE_MAX;
    /* the lowest point, where the force acts when nothing is under water */
    int low = 0;
    for (int k = 1; k < n; k++)
        if (w[k][1] < w[low][1]) low = k;
    *cx = n > 0 ? w[low][0] : 0.0, *cy = n > 0 ? w[low][1] : 0.0;
    const int ns = clip(w, n, 0.0, 1.0, -water_y, sub);
    double A2, Sx, Sy;
    shoelace((const double(*)[2])sub, ns, &A2, &Sx, &Sy);
    if (bottom && bottom->n >= 2) {
        for (int k = 0; k + 1 < bottom->n; k++) {
            double x0, x1, xa, ya, slope;
            if (!bottom_segment(bottom, k, &x0, &x1, &xa, &ya, &slope)) continue;
            int m = ns;
            const double(*cur)[2] = (const double(*)[2])sub;
            if (isfinite(x0)) m = clip(cur, m, -1.0, 0.0, x0, s1), cur = (const double(*)[2])s1; /* x >= x0 */
            if (isfinite(x1)) m = clip(cur, m, 1.0, 0.0, -x1, s2), cur = (const double(*)[2])s2; /* x <= x1 */
            /* under the line: y - ya - slope (x - xa) <= 0 */
            double (*dst)[2] = cur == (const double(*)[2])s1 ? s2 : s1;
            m = clip(cur, m, -slope, 1.0, slope * xa - ya, dst);
            if (m < 3) continue;
            double a2, sx, sy;
            shoelace((const double(*)[2])dst, m, &a2, &sx, &sy);
            A2 -= a2, Sx -= sx, Sy -= sy;
        }
    }
    if (!(A2 > 0.0)) return 0.0;
    *cx = Sx / (3.0 * A2);
    *cy = Sy / (3.0 * A2);
    return 0.5 * A2;
}

int amph_hydro_above_bottom(const double a[2], const double e[2], const amph_hydro_bottom *bottom, double (*from)[2],
                            double (*to)[2]) {
    if (!bottom || bottom->n < 2) {
        from[0][0] = a[0], from[0][1] = a[1], to[0][0] = e[0], to[0][1] = e[1];
        return 1;
    }
    const double dx = e[0] - a[0], dy = e[1] - a[1];
    int m = 0;
    for (int k = 0; k + 1 < bottom->n && m < AMPH_HYDRO_PIECES; k++) {
        double x0, x1, xa, ya, slope;
        if (!bottom_segment(bottom, k, &x0, &x1, &xa, &ya, &slope)) continue;
        /* the edge's parameters u in [0, 1] within the span */
        double u0 = 0.0, u1 = 1.0;
        if (dx != 0.0) {
            double ta = (x0 - a[0]) / dx, tb = (x1 - a[0]) / dx;
            if (ta > tb) { const double t = ta; ta = tb; tb = t; }
            if (ta > u0) u0 = ta;
            if (tb < u1) u1 = tb;
        } else if (!(a[0] >= x0 && a[0] < x1)) {
            continue;
        }
        if (!(u1 > u0)) continue;
        /* its height above the line, linear in u: keep where it is >= 0 */
        const double h0 = a[1] + u0 * dy - ya - slope * (a[0] + u0 * dx - xa);
        const double h1 = a[1] + u1 * dy - ya - slope * (a[0] + u1 * dx - xa);
        if (h0 < 0.0 && h1 < 0.0) continue;
        if (h0 < 0.0) u0 = u0 + (u1 - u0) * h0 / (h0 - h1);
        else if (h1 < 0.0) u1 = u0 + (u1 - u0) * h0 / (h0 - h1);
        if (!(u1 > u0)) continue;
        /* an end that is the edge's own is kept as it is, to the bit */
        from[m][0] = u0 == 0.0 ? a[0] : a[0] + u0 * dx, from[m][1] = u0 == 0.0 ? a[1] : a[1] + u0 * dy;
        to[m][0] = u1 == 1.0 ? e[0] : a[0] + u1 * dx, to[m][1] = u1 == 1.0 ? e[1] : a[1] + u1 * dy;
        m++;
    }
    return m;
}

double amph_hydro_bottom_factor(double gap, double width) {
    if (!(width > 0.0) || !(gap < width)) return 1.0;
    const double g = fmax(gap, AMPH_HYDRO_BOTTOM_GAP_MIN * width);
    const double s = 0.5 * width * (1.0 / g - 1.0 / width);
    return 1.0 + s * s;
}
