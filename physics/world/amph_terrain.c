// SPDX-License-Identifier: MIT
// amphibox — the terrain: a ground profile cut into convex pieces for Box2D
// and the water it holds, as polygons (see amph_terrain.h).
#include "amph_terrain.h"

#include <math.h>
#include <string.h>

double amph_terrain_height(const amph_terrain *t, double x) {
    if (t->nprofile <= 0) return t->base_y;
    if (x <= t->profile[0][0]) return t->profile[0][1];
    for (int i = 1; i < t->nprofile; i++) {
        const double *a = t->profile[i - 1], *b = t->profile[i];
        if (x <= b[0]) {
            if (b[0] == a[0]) return b[1];
            return a[1] + (x - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
        }
    }
    return t->profile[t->nprofile - 1][1];
}

int amph_terrain_span(const amph_terrain *t, double x0, double x1, double (*p)[2], int max, double *top) {
    int n = 0;
    p[n][0] = x0, p[n][1] = amph_terrain_height(t, x0), n++;
    for (int i = 0; i < t->nprofile && n < max - 1; i++)
        if (t->profile[i][0] > x0 && t->profile[i][0] < x1) p[n][0] = t->profile[i][0], p[n][1] = t->profile[i][1], n++;
    p[n][0] = x1, p[n][1] = amph_terrain_height(t, x1), n++;
    *top = -INFINITY;
    for (int k = 0; k < n; k++) *top = fmax(*top, p[k][1]);
    return n;
}

int amph_terrain_line(const amph_terrain *t, int seg, amph_surface_line *l) {
    if (seg < 1 || seg >= t->nprofile) return 0;
    const double *a = t->profile[seg - 1], *b = t->profile[seg];
    if (!(b[0] > a[0])) return 0;
    l->x0 = l->ax = a[0], l->x1 = b[0], l->ay = a[1];
    l->slope = (b[1] - a[1]) / (b[0] - a[0]);
    if (l->slope == 0.0) {
        l->n[0] = 0.0, l->n[1] = 1.0;
    } else {
        const double len = sqrt(1.0 + l->slope * l->slope);
        l->n[0] = -l->slope / len, l->n[1] = 1.0 / len;
    }
    return 1;
}

double amph_terrain_surface_near(const amph_terrain *t, double x, double n[2], int *seg) {
    /* the segment of the last call first: a foot moves little a step */
    amph_surface_line l;
    if (amph_terrain_line(t, *seg, &l) && x >= l.x0 && x <= l.x1) {
        n[0] = l.n[0], n[1] = l.n[1];
        return amph_surface_line_y(&l, x);
    }
    for (int k = 1; k < t->nprofile; k++)
        if (x <= t->profile[k][0] && t->profile[k][0] > t->profile[k - 1][0] && x >= t->profile[k - 1][0]) {
            *seg = k;
            return amph_terrain_surface_near(t, x, n, seg);
        }
    return amph_terrain_surface(t, x, n);
}

double amph_terrain_surface(const amph_terrain *t, double x, double n[2]) {
    n[0] = 0.0, n[1] = 1.0;
    if (t->nprofile <= 0) return t->base_y;
    for (int i = 1; i < t->nprofile; i++) {
        const double *a = t->profile[i - 1], *b = t->profile[i];
        if (x <= b[0] && b[0] > a[0] && x >= a[0]) {
            const double slope = (b[1] - a[1]) / (b[0] - a[0]), len = sqrt(1.0 + slope * slope);
            n[0] = -slope / len, n[1] = 1.0 / len;
            return a[1] + (x - a[0]) * slope;
        }
    }
    return amph_terrain_height(t, x);
}

/* The ground under the segment a-b, down to the base, counterclockwise. */
static void piece_under(const double *a, const double *b, double base, amph_ground_piece *p) {
    int n = 0;
    p->p[n][0] = a[0], p->p[n][1] = base, n++;
    p->p[n][0] = b[0], p->p[n][1] = base, n++;
    if (b[1] > base) p->p[n][0] = b[0], p->p[n][1] = b[1], n++;
    if (a[1] > base) p->p[n][0] = a[0], p->p[n][1] = a[1], n++;
    p->n = n;
}

/* Where segment a-b crosses the height y (a and b on either side of it). */
static double cross_x(const double *a, const double *b, double y) {
    if (b[1] == a[1]) return a[0];
    return a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
}

int amph_terrain_build(amph_terrain *t, amph_err *err) {
    if (t->nprofile < 2 || t->nprofile > AMPH_TERRAIN_MAX_PROFILE)
        return amph_errf(err, "terrain: the ground profile needs 2 to %d points, got %d", AMPH_TERRAIN_MAX_PROFILE,
                         t->nprofile);
    for (int i = 0; i < t->nprofile; i++) {
        const double *p = t->profile[i];
        if (!isfinite(p[0]) || !isfinite(p[1]))
            return amph_errf(err, "terrain: profile point %d is not finite", i + 1);
        if (i > 0 && p[0] < t->profile[i - 1][0])
            return amph_errf(err, "terrain: profile point %d (x = %g m) lies behind the one before it", i + 1, p[0]);
        if (p[1] < t->base_y)
            return amph_errf(err, "terrain: profile point %d (y = %g m) lies below the base %g m", i + 1, p[1],
                             t->base_y);
    }
    t->npieces = 0;
    for (int i = 1; i < t->nprofile; i++) {
        const double *a = t->profile[i - 1], *b = t->profile[i];
        if (!(b[0] > a[0])) continue; /* a vertical step: the pieces beside it bound it */
        if (a[1] <= t->base_y && b[1] <= t->base_y) continue;
        piece_under(a, b, t->base_y, &t->piece[t->npieces++]);
    }
    /* water: every run of profile points below the waterline, closed by the
       waterline between where the profile goes under and comes back up */
    const double wy = t->water_y;
    t->nwater = 0;
    for (int i = 0; i < t->nprofile;) {
        if (!(t->profile[i][1] < wy)) {
            i++;
            continue;
        }
        if (t->nwater == AMPH_TERRAIN_MAX_WATER)
            return amph_errf(err, "terrain: more than %d separate bodies of water", AMPH_TERRAIN_MAX_WATER);
        amph_water_region *r = &t->water[t->nwater++];
        r->n = 0;
        double x_in = i > 0 ? cross_x(t->profile[i - 1], t->profile[i], wy) : t->profile[i][0];
        r->p[r->n][0] = x_in, r->p[r->n][1] = wy, r->n++;
        int j = i;
        for (; j < t->nprofile && t->profile[j][1] < wy; j++) {
            r->p[r->n][0] = t->profile[j][0], r->p[r->n][1] = t->profile[j][1], r->n++;
        }
        double x_out = j < t->nprofile ? cross_x(t->profile[j - 1], t->profile[j], wy) : t->profile[j - 1][0];
        r->p[r->n][0] = x_out, r->p[r->n][1] = wy, r->n++;
        i = j;
    }
    return 0;
}

int amph_terrain_pool(amph_terrain *t, double behind, double ahead, double bank, double depth, double thickness,
                      double shore_angle, double friction, int ground, amph_err *err) {
    memset(t, 0, sizeof *t);
    if (!(shore_angle > 0.0) || shore_angle > 0.5 * M_PI + 1e-12)
        return amph_errf(err, "terrain: the shore's angle %g rad is not in (0, pi/2]", shore_angle);
    const double x0 = -behind, x1 = ahead;
    /* each shore runs down from the bank's edge to the floor at the angle */
    const double run = shore_angle >= 0.5 * M_PI - 1e-12 ? 0.0 : depth / tan(shore_angle);
    if (!(2.0 * run < x1 - x0))
        return amph_errf(err, "terrain: shores at %.3g deg, each %.3g m long, do not fit in a pool %.3g m long",
                         shore_angle * 180.0 / M_PI, run, x1 - x0);
    const double pts[6][2] = {{x0 - bank, 0.0}, {x0, 0.0},      {x0 + run, -depth},
                              {x1 - run, -depth}, {x1, 0.0}, {x1 + bank, 0.0}};
    t->nprofile = 6;
    memcpy(t->profile, pts, sizeof pts);
    t->base_y = -depth - thickness;
    t->water_y = 0.0;
    t->friction = friction;
    t->ground = ground;
    t->shore_angle = shore_angle;
    return amph_terrain_build(t, err);
}
