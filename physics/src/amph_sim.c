// SPDX-License-Identifier: MIT
// amphibox — builds the robot and the pool in a Box2D world (through the
// bridge) and steps it: motor, water forces per foot, Box2D step, probes.
#include "amph_sim.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "amph_bridge.h"
#include "amph_clock.h"
#include "amph_hydro.h"
#include "amph_sim_internal.h"
#include "amph_turn.h"

/* Past these the state is a numerical runaway, not motion (m/s, rad/s, rad). */
static const double kRunawaySpeed = 2.0;
static const double kRunawaySpin = 200.0;
static const double kMaxTurnPerStep = 0.25;



static pthread_once_t g_box2d_once = PTHREAD_ONCE_INIT;

void amph_sim_global_init(void) { pthread_once(&g_box2d_once, amph_bw_global_init); }

const amph_model *amph_sim_model(const amph_sim *s) { return &s->cm; }

int amph_sim_update(amph_sim *s, const amph_model *cm, amph_err *err) {
    if (cm->build_key != s->cm.build_key)
        return amph_errf(err, "sim: the new model is of another build than the world: rebuild it instead");
    /* The whole model, not a list of its parts: a world of the same build
       key was built from equal values of every row that shapes it, so what
       differs is exactly what the table says may change between steps, and
       the step reads all of it from here (s->cm, the world's one copy). */
    s->cm = *cm;
    for (int i = 0; i < 2; i++) s->wet[i] = -1; /* friction set again at the next step */
    return 0;
}

double amph_sim_time(const amph_sim *s) { return s->t; }

struct amph_bw *amph_sim_bridge(amph_sim *s) { return s->w; }

void amph_sim_profile(amph_sim *s, int on) {
    s->profile = on;
    s->box2d_s = 0.0;
}

double amph_sim_box2d_seconds(const amph_sim *s) { return s->box2d_s; }


/* ---------------------------------------------------------------- water */

/* A body's state with the cosine and sine of its angle. */
typedef struct posed {
    amph_body_state b;
    double c, sn;
} posed;

/* ---------------------------------------------------------------- bodies */

/* The robot's bodies live in Box2D; while s->chain_on the chain holds the
   legged robot's through a step's sub-steps. These read them and push on
   them wherever they are. */
static int chain_slot(const amph_sim *s, int body) {
    return body == s->top ? 0 : body == s->foot_body[0] ? 1 : 2;
}

/* A chain body's origin (its centre of mass less its offset, turned). */
static void chain_origin(const amph_chain_body *B, double *x, double *y) {
    *x = B->x - (B->c * B->lx - B->s * B->ly);
    *y = B->y - (B->s * B->lx + B->c * B->ly);
}

static void body_read(const amph_sim *s, int body, amph_body_state *o) {
    if (!s->chain_on) {
        amph_bw_body(s->w, body, o);
        return;
    }
    const amph_chain_body *B = &s->chain.b[chain_slot(s, body)];
    chain_origin(B, &o->x, &o->y);
    o->angle = B->a;
    o->cx = B->x;
    o->cy = B->y;
    o->vx = B->vx;
    o->vy = B->vy;
    o->w = B->w;
}

static void push_force(amph_sim *s, int body, double fx, double fy, double px, double py) {
    if (s->chain_on) amph_chain_force(&s->chain, chain_slot(s, body), fx, fy, px, py);
    else amph_bw_apply_force(s->w, body, fx, fy, px, py);
}

static void push_torque(amph_sim *s, int body, double t) {
    if (s->chain_on) amph_chain_torque(&s->chain, chain_slot(s, body), t);
    else amph_bw_apply_torque(s->w, body, t);
}

/* The legged robot from Box2D into the chain, at a step's start. */
static void chain_load(amph_sim *s) {
    for (int k = 0; k < 3; k++) {
        const int body = k == 0 ? s->top : s->foot_body[k - 1];
        amph_body_state b;
        amph_bw_body(s->w, body, &b);
        amph_chain_body *B = &s->chain.b[k];
        B->x = b.cx, B->y = b.cy, B->a = b.angle;
        B->vx = b.vx, B->vy = b.vy, B->w = b.w;
        if (k == 0 && b.angle == s->top_angle) B->c = s->top_c, B->s = s->top_s;
        else B->c = cos(b.angle), B->s = sin(b.angle);
        B->fx = B->fy = B->t = 0.0;
    }
    s->chain_on = 1;
}

/* ... and back into Box2D at its end. */
static void chain_store(amph_sim *s) {
    s->chain_on = 0;
    for (int k = 0; k < 3; k++) {
        const int body = k == 0 ? s->top : s->foot_body[k - 1];
        const amph_chain_body *B = &s->chain.b[k];
        double x, y;
        chain_origin(B, &x, &y);
        amph_bw_set_body(s->w, body, x, y, B->a, B->vx, B->vy, B->w);
    }
    amph_bw_update_contacts(s->w);
}

static posed pose_of(const amph_sim *s, int body) {
    posed p;
    body_read(s, body, &p.b);
    if (s->chain_on) {
        const amph_chain_body *B = &s->chain.b[chain_slot(s, body)];
        p.c = B->c;
        p.sn = B->s;
    } else if (body == s->top && p.b.angle == s->top_angle) {
        /* the angle eccentric_step found after the last step: its cos and sin are known */
        p.c = s->top_c;
        p.sn = s->top_s;
    } else {
        p.c = cos(p.b.angle);
        p.sn = sin(p.b.angle);
    }
    return p;
}

/* World point and velocity of body point (lx, ly). */
static void point_of(const posed *p, double lx, double ly, double *x, double *y, double *vx, double *vy) {
    const amph_body_state *b = &p->b;
    *x = b->x + p->c * lx - p->sn * ly;
    *y = b->y + p->sn * lx + p->c * ly;
    *vx = b->vx - b->w * (*y - b->cy);
    *vy = b->vy + b->w * (*x - b->cx);
}

/* The convex hull of pts[0..n) into hull (Andrew's monotone chain,
   counterclockwise, collinear points dropped). Returns its size. */
static int convex_hull(const double (*pts)[2], int n, double (*hull)[2]) {
    int idx[AMPH_FOOT_MAX_PTS];
    for (int i = 0; i < n; i++) idx[i] = i;
    /* sort by x, then y (insertion sort: n <= 256, once a world) */
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0; j--) {
            const double *a = pts[idx[j - 1]], *b = pts[idx[j]];
            if (a[0] < b[0] || (a[0] == b[0] && a[1] <= b[1])) break;
            int t = idx[j];
            idx[j] = idx[j - 1];
            idx[j - 1] = t;
        }
    int h[2 * AMPH_FOOT_MAX_PTS + 1], m = 0;
    for (int pass = 0; pass < 2; pass++) {
        /* the upper chain starts at the lower one's last point, which it
           must keep: it pops only what it pushed after that point */
        const int start = pass == 0 ? 2 : m + 2;
        for (int k = 0; k < n; k++) {
            const int i = idx[pass == 0 ? k : n - 1 - k];
            while (m >= start) {
                const double *a = pts[h[m - 2]], *b = pts[h[m - 1]], *c = pts[i];
                if ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0.0) break;
                m--;
            }
            h[m++] = i;
        }
        m--; /* the last point of each chain starts the other */
    }
    for (int k = 0; k < m; k++) hull[k][0] = pts[h[k]][0], hull[k][1] = pts[h[k]][1];
    return m;
}

/* Height of hull point k on a body posed p. */
static double hull_y(const posed *p, const double (*hull)[2], int k) {
    return p->b.y + p->sn * hull[k][0] + p->c * hull[k][1];
}

/* The lowest point of a convex hull of n points: from *k walk to the
   neighbour that is lower while there is one (the height along a convex
   outline has one minimum), and keep where it stopped in *k. */
static double hull_lowest(const posed *p, const double (*hull)[2], int n, int *k) {
    int at = *k < n ? *k : 0;
    double y = hull_y(p, hull, at);
    for (int steps = 0; steps < n; steps++) {
        const int nx = at + 1 == n ? 0 : at + 1, pv = at == 0 ? n - 1 : at - 1;
        const double yn = hull_y(p, hull, nx), yp = hull_y(p, hull, pv);
        if (yn < y && yn <= yp) at = nx, y = yn;
        else if (yp < y) at = pv, y = yp;
        else break;
    }
    *k = at;
    return y;
}

/* m: how much wider than a foot's reach the span is whose highest ground a
   foot keeps (water_on_foot), so that a step in deep water asks the
   terrain nothing until the foot has moved this far. */
#define AMPH_SPAN_MARGIN 0.05

/* Foot outline fg, its leg at x = dx of the body posed p, in the world. */
static void outline_in_world(const amph_foot_geom *fg, double dx, const posed *p, double (*w)[2]) {
    for (int j = 0; j < fg->n_outline; j++) {
        const double lx = dx + fg->outline[j][0], ly = fg->outline[j][1];
        w[j][0] = p->b.x + p->c * lx - p->sn * ly;
        w[j][1] = p->b.y + p->sn * lx + p->c * ly;
    }
}

/* The water on foot i, whose leg stands at x = dx in the frame of the body
   posed p: the forces into f (the added mass apart) and the moment of the
   geometric model's edge pressure about f's point into *torque. The
   outline's lowest point comes from the hull given (its points already in
   the body's frame) with a starting guess *k, or, hull NULL, from the whole
   outline. Pure otherwise: the static pose calls it as the step does. */
static void water_on_foot(const amph_model *cm, int i, double dx, const posed *p, const double (*hull)[2], int nh,
                          int *k, amph_foot_forces *f, double *torque, double *low_x_out, int *seg, double *span,
                          amph_hydro_table *tab) {
    const amph_foot_geom *fg = &cm->geom.foot[i];
    const amph_hydro_coef *hc = &cm->water.foot[i];
    const double water_y = cm->terrain.water_y;
    memset(f, 0, sizeof *f);
    *torque = 0.0;
    /* the outline's lowest point */
    double low = INFINITY, low_x = 0.0;
    if (hull) {
        low = hull_lowest(p, hull, nh, k);
        low_x = p->b.x + p->c * hull[*k][0] - p->sn * hull[*k][1];
    } else {
        for (int j = 0; j < fg->n_outline; j++) {
            const double lx = dx + fg->outline[j][0], ly = fg->outline[j][1];
            const double y = p->b.y + p->sn * lx + p->c * ly;
            if (y < low) low = y, low_x = p->b.x + p->c * lx - p->sn * ly;
        }
    }
    f->y_low = low - water_y;
    if (low_x_out) *low_x_out = low_x;
    /* out of the water the point is the foot's bottom on its leg line, so
       that a trace and `where` still say where the foot is */
    point_of(p, dx, fg->bottom_y, &f->px, &f->py, &f->vx, &f->vy);
    amph_hydro_out o;
    f->gap = INFINITY;
    f->bottom_factor = 1.0;
    if (cm->water.model == AMPH_WATER_NONE) return;
    /* no water where the ground stands at or above the waterline (a bank) */
    if (cm->terrain.nprofile > 0) {
        int any = 0;
        double nrm[2];
        const double h = seg ? amph_terrain_surface_near(&cm->terrain, low_x, nrm, seg)
                             : amph_terrain_surface_near(&cm->terrain, low_x, nrm, &any);
        if (h >= water_y) return;
    }
    f->in_water = low < water_y;
    /* the bottom, where it comes within the foot's width of it: the ground
       over every x the foot can reach from its leg's end */
    amph_hydro_bottom bottom; /* its points only where n says */
    bottom.n = 0;
    const int outline_buoyancy = cm->water.model == AMPH_WATER_PAPER && cm->water.buoyancy == AMPH_BUOYANCY_OUTLINE;
    double w[AMPH_FOOT_MAX_PTS][2]; /* the outline in the world, when it is needed */
    int have_w = 0;
    if (cm->terrain.nprofile > 0) {
        const double R = cm->water.reach[i];
        double top;
        /* the ground's highest over a span a little wider than the foot's
           reach, kept (span: its ends and height) until the foot leaves it:
           in deep water that is all a step asks of the terrain */
        if (span && f->px - R >= span[0] && f->px + R <= span[1]) {
            top = span[2];
        } else {
            double pts[AMPH_HYDRO_BOTTOM_MAX][2];
            const double x0 = f->px - R - AMPH_SPAN_MARGIN, x1 = f->px + R + AMPH_SPAN_MARGIN;
            amph_terrain_span(&cm->terrain, x0, x1, pts, AMPH_HYDRO_BOTTOM_MAX, &top);
            if (span) span[0] = x0, span[1] = x1, span[2] = top;
        }
        if (low - top < cm->water.width[i])
            bottom.n = amph_terrain_span(&cm->terrain, f->px - R, f->px + R, bottom.p, AMPH_HYDRO_BOTTOM_MAX, &top);
        if (!(low - top < cm->water.width[i])) {
            bottom.n = 0; /* deep water */
        } else {
            outline_in_world(fg, dx, p, w);
            have_w = 1;
            for (int j = 0; j < fg->n_outline; j++) {
                const double g = w[j][1] - amph_terrain_height(&cm->terrain, w[j][0]);
                if (g < f->gap) f->gap = g;
            }
            if (!(f->gap < cm->water.width[i])) f->gap = INFINITY;
            f->bottom_factor = amph_hydro_bottom_factor(f->gap, cm->water.width[i]);
            if (!(low < top)) bottom.n = 0; /* the bottom is under every point: it cuts nothing */
        }
    }
    if (cm->water.model == AMPH_WATER_GEOMETRIC || cm->water.model == AMPH_WATER_POTENTIAL) {
        amph_hydro_body hb = {p->b.x, p->b.y, p->c, p->sn, p->b.cx, p->b.cy, p->b.vx, p->b.vy, p->b.w};
        /* the potential model in deep water: its table; else the outline
           in the body's frame (its leg at dx) cut afresh: the geometric
           model, or the potential model's same buoyancy and its law's
           drag on each axis alone (its radiation is added by
           radiation_on_foot) */
        const int tabled = cm->water.model == AMPH_WATER_POTENTIAL && tab && bottom.n == 0 &&
                           amph_hydro_table_forces(tab, hc, (const double(*)[2])fg->outline, fg->n_outline,
                                                   p->b.x + p->c * dx, p->b.y + p->sn * dx, p->b.angle, &hb,
                                                   -f->y_low, &o) == 0;
        if (!tabled) {
            double pts[AMPH_FOOT_MAX_PTS][2];
            for (int j = 0; j < fg->n_outline; j++) pts[j][0] = dx + fg->outline[j][0], pts[j][1] = fg->outline[j][1];
            if (cm->water.model == AMPH_WATER_GEOMETRIC)
                amph_hydro_geometric_over(hc, (const double(*)[2])pts, fg->n_outline, &hb, water_y, &bottom, &o);
            else
                amph_hydro_drag_over(hc, (const double(*)[2])pts, fg->n_outline, &hb, water_y, &bottom, &o);
        }
        /* the forces act at the submerged centroid (at the lowest point when
           none is under water) */
        const amph_body_state *b = &p->b;
        f->px = o.area > 0.0 ? o.px : b->x;
        f->py = o.area > 0.0 ? o.py : low;
        f->vx = b->vx - b->w * (f->py - b->cy);
        f->vy = b->vy + b->w * (f->px - b->cx);
        *torque = o.torque;
    } else if (cm->water.force_point == AMPH_FORCE_LEG) {
        /* Sections 3.2 and 4: one point per foot, on its leg line at the
           foot's bottom (set above); its height is eqs 38-45's y, its
           velocity theirs */
        amph_hydro_paper(hc, f->py - water_y, f->vx, f->vy, &o);
    } else {
        /* at the centroid of the submerged part of the equivalent cuboid
           (width r2,eq against the leg side of the outline), on its
           vertical mid-line; the depth from the lowest point */
        double depth = fmin(fmax(-f->y_low, 0.0), 2.0 * fg->r1);
        double cub = fg->xmin > -1e-9 ? fg->xmin + 0.5 * fg->r2eq
                     : fg->xmax < 1e-9 ? fg->xmax - 0.5 * fg->r2eq
                                       : 0.5 * (fg->xmin + fg->xmax);
        point_of(p, dx + cub, fg->bottom_y + 0.5 * depth, &f->px, &f->py, &f->vx, &f->vy);
        amph_hydro_paper(hc, f->y_low, f->vx, f->vy, &o);
    }
    if (cm->water.model == AMPH_WATER_PAPER && o.fy_buoy > 0.0) {
        if (outline_buoyancy) {
            /* the outline's own part under the surface and above the bottom */
            if (!have_w) outline_in_world(fg, dx, p, w);
            double cx, cy;
            o.fy_buoy = hc->rho * hc->g * hc->length *
                        amph_hydro_cut((const double(*)[2])w, fg->n_outline, water_y, &bottom, &cx, &cy);
        } else if (bottom.n > 0) {
            /* the cuboid stands on the foot's lowest point: the bottom cuts
               off what lies under the ground there */
            const double g = amph_terrain_height(&cm->terrain, low_x);
            if (g > low) o.fy_buoy *= fmax(0.0, fmin(water_y - g, 2.0 * fg->r1)) / o.depth;
        }
    }
    o.fy_drag *= f->bottom_factor;
    f->fx_drag = o.fx_drag;
    f->fx_lift = o.fx_lift;
    f->fy_buoy = o.fy_buoy;
    f->fy_drag = o.fy_drag;
    f->fx = o.fx_drag + o.fx_lift;
    f->fy = o.fy_buoy + o.fy_drag;
}

/* The foam contact of foot i with the ground, from the pose before the
   step: each edge of its hull, where it runs under the surface, pressed back
   by the pressure K times the depth over its width along the surface (the
   depth is linear along an edge: the force acts at the centroid of that
   trapezoid) and held there by its stick spring (amph_ground.h). The forces
   go to Box2D with the water's. */
static void foot_foam(amph_sim *s, const amph_model *cm, int i, const posed *p, int fresh) {
    s->foam_touch[i] = s->foam_slip[i] = 0;
    s->foam_slide[i] = 0.0;
    s->foot[i].ground_n = s->foot[i].ground_t = 0.0; /* this sub-step's, summed over the edges below */
    const amph_terrain *t = &cm->terrain;
    const int n = s->nhull[i];
    const double (*hull)[2] = (const double(*)[2])s->hull[i];
    /* far above the ground (afloat, or in flight): nothing to do. The
       lowest point is the water's (same pose) on a step's first sub-step */
    double low, lx, nrm[2];
    int k_low = s->low_k[i];
    if (fresh) {
        low = s->foot[i].y_low + t->water_y;
        lx = s->low_x[i];
    } else {
        low = hull_lowest(p, hull, n, &k_low);
        lx = p->b.x + p->c * hull[k_low][0] - p->sn * hull[k_low][1];
    }
    /* the segment the foot stands on (the same numbers as asking the
       terrain point by point, which is done where a point lies beyond it) */
    amph_surface_line ln;
    int on_line = amph_terrain_line(t, s->seg[i], &ln);
    double ground;
    if (on_line && lx >= ln.x0 && lx <= ln.x1) {
        ground = amph_surface_line_y(&ln, lx);
    } else {
        ground = amph_terrain_surface_near(t, lx, nrm, &s->seg[i]);
        on_line = amph_terrain_line(t, s->seg[i], &ln);
    }
    const int was_near = s->foam_near[i];
    s->foam_near[i] = !(low > ground + 2e-3);
    if (!s->foam_near[i]) {
        if (was_near) /* it has just left the ground: every anchor let go */
            for (int k = 0; k < n; k++) s->anchor[i][k].on = 0;
        s->foam_ne[i] = 0;
        return;
    }
    const double mu = sqrt((s->wet[i] > 0 ? cm->grip.wet_friction[i] : cm->grip.friction[i]) * t->friction);
    const amph_ground_law law = {cm->grip.k, cm->grip.damping, cm->grip.presliding, mu, cm->geom.foot[i].length};
    /* each hull point in the world and its depth under the surface */
    double w[AMPH_FOOT_MAX_PTS][2], d[AMPH_FOOT_MAX_PTS];
    /* the edges to look at: from edge lo, ne of them round the hull */
    int lo = 0, ne = n;
    if (on_line && ln.slope == 0.0 && p->b.x - s->hull_r[i] >= ln.x0 && p->b.x + s->hull_r[i] <= ln.x1) {
        /* on one level segment: the depth is the height under the surface,
           and the points under it are a run of the convex hull round its
           lowest point. Only that run and the point past each of its ends
           are found, and only the edges between them looked at (the rest
           lie above: they hold nothing) */
        int k = k_low, run = 0;
        do {
            w[k][0] = p->b.x + p->c * hull[k][0] - p->sn * hull[k][1];
            w[k][1] = p->b.y + p->sn * hull[k][0] + p->c * hull[k][1];
            d[k] = (amph_surface_line_y(&ln, w[k][0]) - w[k][1]) * ln.n[1];
            k = k + 1 == n ? 0 : k + 1;
        } while (d[k == 0 ? n - 1 : k - 1] > 0.0 && ++run < n);
        /* the last point found forward (the first not under, or the point
           before k_low when the run went all the way round) */
        const int last = k == 0 ? n - 1 : k - 1;
        int found = run < n ? run + 1 : n; /* points found so far, k_low first */
        lo = k_low;
        k = k_low == 0 ? n - 1 : k_low - 1;
        for (run = 0; d[k_low] > 0.0 && k != last && run < n; run++) {
            w[k][0] = p->b.x + p->c * hull[k][0] - p->sn * hull[k][1];
            w[k][1] = p->b.y + p->sn * hull[k][0] + p->c * hull[k][1];
            d[k] = (amph_surface_line_y(&ln, w[k][0]) - w[k][1]) * ln.n[1];
            lo = k;
            found++;
            if (!(d[k] > 0.0)) break;
            k = k == 0 ? n - 1 : k - 1;
        }
        /* every edge when all the points were found, else those between
           two found points */
        ne = found >= n ? n : found - 1;
        if (found >= n) lo = 0;
    } else for (int k = 0; k < n; k++) {
        w[k][0] = p->b.x + p->c * hull[k][0] - p->sn * hull[k][1];
        w[k][1] = p->b.y + p->sn * hull[k][0] + p->c * hull[k][1];
        if (on_line && w[k][0] >= ln.x0 && w[k][0] <= ln.x1) {
            d[k] = (amph_surface_line_y(&ln, w[k][0]) - w[k][1]) * ln.n[1];
        } else {
            d[k] = (amph_terrain_surface_near(t, w[k][0], nrm, &s->seg[i]) - w[k][1]) * nrm[1];
            on_line = amph_terrain_line(t, s->seg[i], &ln);
        }
    }
    /* the anchors of the edges looked at last and not now let go (an edge
       not looked at holds nothing) */
    for (int e = 0; e < s->foam_ne[i]; e++) {
        const int k = (s->foam_lo[i] + e) % n, off = (k - lo + n) % n;
        if (off >= ne) s->anchor[i][k].on = 0;
    }
    s->foam_lo[i] = lo;
    s->foam_ne[i] = ne;
    /* the edges in the order of their index (the forces add up in it) */
    const int wraps = lo + ne > n;
    const int range[2][2] = {{wraps ? 0 : lo, wraps ? lo + ne - n : lo + ne}, {wraps ? lo : 0, wraps ? n : 0}};
    double deepest = 0.0;
    for (int r = 0; r < 2; r++)
    for (int k = range[r][0]; k < range[r][1]; k++) {
        const int j = k + 1 == n ? 0 : k + 1;
        if (!(d[k] > 0.0) && !(d[j] > 0.0)) {
            s->anchor[i][k].on = 0;
            continue;
        }
        /* the part of edge k-j under the surface, and its depths */
        double a[2] = {w[k][0], w[k][1]}, b[2] = {w[j][0], w[j][1]}, da = d[k], db = d[j];
        if (da < 0.0 || db < 0.0) {
            const double u = da / (da - db);
            const double x = w[k][0] + u * (w[j][0] - w[k][0]), y = w[k][1] + u * (w[j][1] - w[k][1]);
            if (da < 0.0) a[0] = x, a[1] = y, da = 0.0;
            else b[0] = x, b[1] = y, db = 0.0;
        }
        const double mid[2] = {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])};
        if (on_line && mid[0] >= ln.x0 && mid[0] <= ln.x1) {
            nrm[0] = ln.n[0], nrm[1] = ln.n[1]; /* what amph_terrain_surface_near gives there */
        } else {
            amph_terrain_surface_near(t, mid[0], nrm, &s->seg[i]);
            on_line = amph_terrain_line(t, s->seg[i], &ln);
        }
        const double width = fabs((b[0] - a[0]) * nrm[1] - (b[1] - a[1]) * nrm[0]);
        const double mean = 0.5 * (da + db);
        const double u = mean > 0.0 ? (da + 2.0 * db) / (3.0 * (da + db)) : 0.5;
        double pt[2] = {a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])}, v[2];
        v[0] = p->b.vx - p->b.w * (pt[1] - p->b.cy);
        v[1] = p->b.vy + p->b.w * (pt[0] - p->b.cx);
        double f[2];
        int slips;
        amph_ground_point(&law, mean, nrm, pt, v, width, &s->anchor[i][k], f, &slips);
        if (!(width > 0.0)) continue;
        s->foam_touch[i] = 1;
        s->foam_slip[i] |= slips;
        if (mean > deepest) deepest = mean, s->foam_slide[i] = v[0] * nrm[1] - v[1] * nrm[0];
        if (f[0] != 0.0 || f[1] != 0.0) push_force(s, s->foot_body[i], f[0], f[1], pt[0], pt[1]);
        s->foot[i].ground_n += f[0] * nrm[0] + f[1] * nrm[1];
        s->foot[i].ground_t += f[0] * nrm[1] - f[1] * nrm[0];
    }
}

/* Foot i's ground contact (flight, stick, slip) and wetness after a step;
   its friction follows its wetness. */
static void foot_ground(amph_sim *s, const amph_model *cm, int i) {
    amph_foot_forces *f = &s->foot[i];
    double vt = 0.0, v;
    int touching = 0;
    if (cm->grip.contact == AMPH_CONTACT_FOAM) {
        touching = s->foam_touch[i];
        vt = s->foam_slide[i];
        s->contact[i] = !touching ? AMPH_CONTACT_FLIGHT : s->foam_slip[i] ? AMPH_CONTACT_SLIP : AMPH_CONTACT_STICK;
    } else {
        for (int k = 0; k < s->foot_nshapes[i]; k++)
            if (amph_bw_touching(s->w, s->foot_shape0[i] + k, &v)) {
                if (!touching || fabs(v) > fabs(vt)) vt = v;
                touching = 1;
            }
        s->contact[i] =
            !touching ? AMPH_CONTACT_FLIGHT : fabs(vt) < AMPH_STICK_SPEED ? AMPH_CONTACT_STICK : AMPH_CONTACT_SLIP;
    }
    s->slide[i] = touching ? vt : 0.0;
    const int in_water = f->in_water; /* under the waterline, over the bottom or on it */
    /* the dry time is read at every step, so that a change takes effect on
       a foot already out of the water */
    if (in_water) s->in_water_t[i] = s->t;
    const int wet = in_water || s->t < s->in_water_t[i] + cm->grip.dry_time[i];
    if (wet != s->wet[i] && cm->terrain.ground && cm->grip.contact == AMPH_CONTACT_BOX2D) {
        for (int k = 0; k < s->foot_nshapes[i]; k++)
            amph_bw_set_friction(s->w, s->foot_shape0[i] + k, wet ? cm->grip.wet_friction[i] : cm->grip.friction[i]);
    }
    s->wet[i] = wet;
    f->contact = s->contact[i];
    f->slide = s->slide[i];
    f->wet = wet;
}

static void apply_water(amph_sim *s, int i);

/* ---------------------------------------------------------------- radiation */

/* The potential model's radiation on foot i, in the step about to be
   taken (the foot's forces f from water_on_foot already hold its buoyancy
   and drag). The coefficients are those at the model's frequency omega
   (water.omega; a sweep's motion is periodic at the motor's), at the
   foot's static draft, times the share of that draft's wetted area it has
   had over the last two periods (so that they fade as it leaves the water):
     - the wave damping, -B v, against the oscillating part of the leg
       end's velocity (surge, heave, pitch): what is left once its mean over
       the last two periods is taken out (a steady drift radiates no waves
       at omega);
     - the mean push of the waves it radiates: each side's wave carries
       rho g zeta^2 / 4 of momentum per metre a second, so the foot is
       pushed by (rho g L_p / 4)(zeta_back^2 - zeta_fwd^2), zeta from the
       oscillation's complex amplitude at omega (demodulated over the same
       two periods) and the far waves of each mode;
   the added mass acts after the step (added_mass_step). */
static void radiation_on_foot(amph_sim *s, const amph_model *cm, int i, const posed *p) {
    amph_foot_forces *f = &s->foot[i];
    f->fx_rad = f->fy_rad = f->fx_drift = 0.0;
    const amph_water *wm = &cm->water;
    const double omega = wm->omega, dt = cm->opt.dt;
    double lx, ly, lvx, lvy;
    point_of(p, s->foot_dx[i], wm->rad_leg_y, &lx, &ly, &lvx, &lvy);
    s->rad_leg[i][0] = lx, s->rad_leg[i][1] = ly;
    const double v[3] = {lvx, lvy, p->b.w};
    /* the mean and the oscillation's amplitude, over about two periods */
    const double tau = 2.0 * (2.0 * M_PI / omega), k = dt / tau;
    if (s->rad_phase_t != s->t || s->rad_phase_w != omega) {
        /* once a step, for both feet */
        s->rad_phase_t = s->t, s->rad_phase_w = omega;
        s->rad_co = cos(omega * s->t), s->rad_si = sin(omega * s->t);
    }
    const double co = s->rad_co, si = s->rad_si;
    s->rad_cs[i][0] = p->c, s->rad_cs[i][1] = p->sn;
    double osc[3];
    for (int m = 0; m < 3; m++) {
        s->rad_mean[i][m] += k * (v[m] - s->rad_mean[i][m]);
        osc[m] = v[m] - s->rad_mean[i][m];
        /* U = (2 / T) int v e^{i omega t} dt, as e^{-i omega t} motion */
        s->rad_amp[i][m][0] += k * (2.0 * osc[m] * co - s->rad_amp[i][m][0]);
        s->rad_amp[i][m][1] += k * (2.0 * osc[m] * si - s->rad_amp[i][m][1]);
    }
    /* the share of the static wetted area, averaged over the same two
       periods: linear theory's coefficients are those of the mean draft,
       and a share that rose and fell with each heave would beat with the
       motion into a mean force of its own (measured: 2.9 mN of false thrust
       at 20 rad/s, more than the drag) */
    const double area = f->fy_buoy / (wm->foot[i].rho * wm->foot[i].g * wm->foot[i].length);
    s->rad_wet[i] += k * (fmin(1.0, area / wm->rad_area[i]) - s->rad_wet[i]);
    const double wet = s->rad_wet[i];
    if (!(wet > 0.0)) return;
    double F[3];
    for (int a = 0; a < 3; a++) {
        F[a] = 0.0;
        for (int b = 0; b < 3; b++) F[a] -= wet * wm->rad_b[i][a][b] * osc[b];
    }
    /* the far waves' mean push */
    const amph_hydro_coef *hc = &wm->foot[i];
    amph_radiation r;
    r.omega = omega;
    memcpy(r.wave, wm->rad_wave[i], sizeof r.wave);
    const double drift = wet * amph_hydro_wave_drift(&r, (const double(*)[2])s->rad_amp[i], hc->rho, hc->g, hc->length);
    f->fx_rad = F[0];
    f->fy_rad = F[1];
    f->fx_drift = drift;
    /* all at the leg's end: onto f's point, with their moment about it */
    const double fx = F[0] + drift, fy = F[1];
    f->fx += fx;
    f->fy += fy;
    s->foot_torque[i] += F[2] + (lx - f->px) * fy - (ly - f->py) * fx;
}

/* Solves the 3 x 3 system K x = r (K positive definite) by Cramer's rule. */
static void solve3(const double K[3][3], const double r[3], double x[3]) {
    const double det = K[0][0] * (K[1][1] * K[2][2] - K[1][2] * K[2][1]) -
                       K[0][1] * (K[1][0] * K[2][2] - K[1][2] * K[2][0]) +
                       K[0][2] * (K[1][0] * K[2][1] - K[1][1] * K[2][0]);
    for (int c = 0; c < 3; c++) {
        double Kc[3][3];
        memcpy(Kc, K, sizeof Kc);
        for (int a = 0; a < 3; a++) Kc[a][c] = r[a];
        x[c] = (Kc[0][0] * (Kc[1][1] * Kc[2][2] - Kc[1][2] * Kc[2][1]) -
                Kc[0][1] * (Kc[1][0] * Kc[2][2] - Kc[1][2] * Kc[2][0]) +
                Kc[0][2] * (Kc[1][0] * Kc[2][1] - Kc[1][1] * Kc[2][0])) / det;
    }
}

/* The potential model's added mass, after a step. The water round each
   foot carries the momentum p = A u of the foot's leg-end motion u
   (surge, heave, pitch; A the foot's added mass turned with it into the
   world's axes and times its wetted share), and the robot's rigid motion
   V (about its centre of mass, u = T V) takes what keeps the sum of the
   two momenta what the step's forces made it:
       (M + A_now) V = M V_step + A_before V_before,
   M the robot's own mass and inertia, V_step its motion as the step left
   it. Implicit, so stable however large the added mass is against the
   robot (each D's surge added mass, 4.0 g at 34 rad/s, is half the whole
   robot's 7.5 g); and
   in momentum form, so that an added mass that turns and shifts with the
   robot's pitch gives no mean force of its own (the form -A du/dt alone
   gave 1.1 mN of false thrust at 20 rad/s). The legs' own flexing
   (robot.rigid 0) is not given it: only the motion they share. */
static void added_mass_step(amph_sim *s, const amph_model *cm) {
    const amph_robot_geom *g = &cm->geom;
    const int nb = s->nbodies;
    int ids[3];
    double mass[3], inertia[3];
    ids[0] = s->top;
    mass[0] = s->top_mass, inertia[0] = s->top_inertia;
    for (int k = 1; k < nb; k++) ids[k] = s->foot_body[k - 1], mass[k] = g->m_leg_part[k - 1], inertia[k] = g->I_leg_part[k - 1];
    amph_body_state b[3];
    double M = 0.0, cx = 0.0, cy = 0.0, px = 0.0, py = 0.0;
    for (int k = 0; k < nb; k++) {
        amph_bw_body(s->w, ids[k], &b[k]);
        M += mass[k];
        cx += mass[k] * b[k].cx, cy += mass[k] * b[k].cy;
        px += mass[k] * b[k].vx, py += mass[k] * b[k].vy;
    }
    cx /= M, cy /= M;
    double L = 0.0, Ic = 0.0;
    for (int k = 0; k < nb; k++) {
        const double rx = b[k].cx - cx, ry = b[k].cy - cy;
        L += inertia[k] * b[k].w + mass[k] * (rx * b[k].vy - ry * b[k].vx);
        Ic += inertia[k] + mass[k] * (rx * rx + ry * ry);
    }
    const double Md[3] = {M, M, Ic};
    const double Vs[3] = {px / M, py / M, L / Ic};
    /* each foot's added mass about the centre of mass now, T^T R A R^T T:
       R turns the foot's axes into the world's (its body's angle at the
       step's start), T takes the rigid motion to its leg end's */
    double A[3][3] = {{0}}, Af[2][3][3], T[2][3][3];
    for (int i = 0; i < 2; i++) {
        const int k = s->foot_body[i] == s->top ? 0 : 1 + i;
        const double c = s->rad_cs[i][0], sn = s->rad_cs[i][1];
        const double lx = s->foot_dx[i], ly = cm->water.rad_leg_y;
        const double ex = b[k].x + c * lx - sn * ly, ey = b[k].y + sn * lx + c * ly;
        const double rx = ex - cx, ry = ey - cy;
        const double Tm[3][3] = {{1.0, 0.0, -ry}, {0.0, 1.0, rx}, {0.0, 0.0, 1.0}};
        memcpy(T[i], Tm, sizeof Tm);
        const double w = s->rad_wet[i] > 0.0 ? s->rad_wet[i] : 0.0;
        const double (*a0)[3] = cm->water.rad_a[i]; /* symmetric (amph_compile) */
        /* R A R^T: the translations' block turned, their couplings to pitch turned as vectors */
        const double c2 = c * c, s2 = sn * sn, cs = c * sn;
        const double axx = c2 * a0[0][0] - 2.0 * cs * a0[0][1] + s2 * a0[1][1];
        const double ayy = s2 * a0[0][0] + 2.0 * cs * a0[0][1] + c2 * a0[1][1];
        const double axy = cs * (a0[0][0] - a0[1][1]) + (c2 - s2) * a0[0][1];
        const double axp = c * a0[0][2] - sn * a0[1][2], ayp = sn * a0[0][2] + c * a0[1][2], app = a0[2][2];
        const double Ar[3][3] = {{w * axx, w * axy, w * axp}, {w * axy, w * ayy, w * ayp}, {w * axp, w * ayp, w * app}};
        memcpy(Af[i], Ar, sizeof Ar);
        /* T^T Ar T, in closed form */
        const double m02 = -ry * Ar[0][0] + rx * Ar[0][1] + Ar[0][2], m12 = -ry * Ar[0][1] + rx * Ar[1][1] + Ar[1][2];
        const double m22 = ry * ry * Ar[0][0] - 2.0 * rx * ry * Ar[0][1] + rx * rx * Ar[1][1] - 2.0 * ry * Ar[0][2] +
                           2.0 * rx * Ar[1][2] + Ar[2][2];
        A[0][0] += Ar[0][0], A[0][1] += Ar[0][1], A[1][1] += Ar[1][1];
        A[0][2] += m02, A[1][2] += m12, A[2][2] += m22;
    }
    A[1][0] = A[0][1], A[2][0] = A[0][2], A[2][1] = A[1][2];
    double K[3][3], rhs[3], V[3];
    for (int r = 0; r < 3; r++) {
        for (int q = 0; q < 3; q++) K[r][q] = A[r][q] + (r == q ? Md[r] : 0.0);
        rhs[r] = Md[r] * Vs[r] + (s->am_have ? s->am_q[0][r] + s->am_q[1][r] : 0.0);
    }
    if (!s->am_have) {
        /* the first step: the water moves with the robot as it is */
        for (int r = 0; r < 3; r++) {
            rhs[r] = 0.0;
            for (int q = 0; q < 3; q++) rhs[r] += K[r][q] * Vs[q];
        }
    }
    solve3((const double(*)[3])K, rhs, V);
    /* the water's momentum now, each foot's (about the centre of mass, and
       at its leg end, whose change is the force the record shows) */
    const double dt = cm->opt.dt;
    for (int i = 0; i < 2; i++) {
        double u[3], p[3];
        for (int r = 0; r < 3; r++) u[r] = T[i][r][0] * V[0] + T[i][r][1] * V[1] + T[i][r][2] * V[2];
        for (int r = 0; r < 3; r++) p[r] = Af[i][r][0] * u[0] + Af[i][r][1] * u[1] + Af[i][r][2] * u[2];
        for (int r = 0; r < 3; r++) s->am_q[i][r] = T[i][0][r] * p[0] + T[i][1][r] * p[1] + T[i][2][r] * p[2];
        amph_foot_forces *f = &s->foot[i];
        if (s->am_have) {
            f->fx_added = -(p[0] - s->am_p[i][0]) / dt;
            f->fy_added = -(p[1] - s->am_p[i][1]) / dt;
            f->fx += f->fx_added, f->fy += f->fy_added;
        }
        memcpy(s->am_p[i], p, sizeof p);
    }
    s->am_have = 1;
    const double delta[3] = {V[0] - Vs[0], V[1] - Vs[1], V[2] - Vs[2]};
    if (delta[0] == 0.0 && delta[1] == 0.0 && delta[2] == 0.0) return;
    for (int k = 0; k < nb; k++) {
        /* each body's centre of mass moved with the rigid motion's change */
        const double rx = b[k].cx - cx, ry = b[k].cy - cy;
        const double dvx = delta[0] - delta[2] * ry, dvy = delta[1] + delta[2] * rx;
        amph_bw_nudge_body(s->w, ids[k], dt * dvx, dt * dvy, dt * delta[2], b[k].vx + dvx, b[k].vy + dvy,
                           b[k].w + delta[2]);
    }
}

/* Water forces on foot i from the current state; applies them when apply. */
static void foot_forces(amph_sim *s, const amph_model *cm, int i, const posed *p, int apply) {
    amph_foot_forces *f = &s->foot[i];
    double torque;
    water_on_foot(cm, i, s->foot_dx[i], p, (const double(*)[2])s->hull[i], s->nhull[i], &s->low_k[i], f, &torque,
                  &s->low_x[i], &s->seg[i], s->span[i], cm->water.model == AMPH_WATER_POTENTIAL ? &s->table[i] : NULL);
    if (cm->water.added_mass && f->in_water) {
        /* eq 22 times L_p, against the foot's vertical acceleration of the
           last step (explicit: stable while m_add is well below the foot's
           share of the robot's mass). */
        double ay = (f->vy - s->vy_prev[i]) / cm->opt.dt;
        f->fy_added = -cm->water.m_add[i] * f->bottom_factor * ay;
        f->fy += f->fy_added;
    }
    s->vy_prev[i] = f->vy;
    s->foot_torque[i] = torque;
    if (apply) apply_water(s, i);
}

/* Foot i's water forces, as last found, for the next Box2D step. */
static void apply_water(amph_sim *s, int i) {
    const amph_foot_forces *f = &s->foot[i];
    if (f->fx != 0.0 || f->fy != 0.0) push_force(s, s->foot_body[i], f->fx, f->fy, f->px, f->py);
    if (s->foot_torque[i] != 0.0) push_torque(s, s->foot_body[i], s->foot_torque[i]);
}

/* ---------------------------------------------------------------- eccentric */

/* The eccentric is not a Box2D body. A body hung 25 mm from a revolute joint
   with almost no inertia of its own is kept on its circle by projection, and
   the projection takes a fraction (omega dt)^2 of its kinetic energy every
   step: a drag growing as omega^3 dt (in vacuum 88 % of a motor's work lost at
   1e-4 N*m); and Box2D's joint motor, solved by sequential impulses with the
   joint's point constraint, runs about 3 % slow. So its mass rides on the top
   body at the motor axis A (Box2D carries it, with gravity and the axis's own
   acceleration), and what is left is integrated here, in double precision:

     angle:   (I_o + m_p r^2) phi'' = tau + m_p [r x (g - a_A)]   about A,
              phi the eccentric's absolute angle, theta = phi - frame angle;
     frame:   the pin pushes the frame with -m_p u', u the eccentric's velocity
              relative to A, and the motor twists it with -tau.

   The push is applied as the impulse -m_p (u_new - u_old) each step, so the
   robot's momentum is kept exactly. The frame's accelerations a_A and alpha
   are the changes over the last step interval, and r is taken at the middle
   of that interval, so that the two are centred in time. */

/* Velocity u of the eccentric's centre relative to the axis (world, m/s),
   for relative angle theta and speed theta_dot on a frame at angle a turning
   at w: the chord it will run along in the next step of dt, over dt. Box2D
   moves the frame by its velocity times dt, so taking the eccentric's momentum
   along the same chord keeps the robot's centre of mass where momentum says,
   not just its momentum. */
static void ecc_velocity(double a, double w, double theta, double theta_dot, double r, double dt, double *ux,
                         double *uy) {
    double ph = a + theta, turn = (w + theta_dot) * dt;
    *ux = r * (cos(ph + turn) - cos(ph)) / dt;
    *uy = r * (sin(ph + turn) - sin(ph)) / dt;
}

/* Velocity of the motor axis (the top body's origin), m/s, the top body's
   angle and angular velocity, and its state into *b (NULL: not wanted).
   The axis's velocity is the bridge's point velocity, worked out from the
   same numbers in the same order. */
static void axis_motion(const amph_sim *s, double v[2], double *angle, double *w, amph_body_state *out) {
    amph_body_state b;
    amph_bw_body(s->w, s->top, &b);
    v[0] = b.vx - b.w * (b.y - b.cy);
    v[1] = b.vy + b.w * (b.x - b.cx);
    *angle = b.angle;
    *w = b.w;
    if (out) *out = b;
}

/* One step of the eccentric after Box2D's step: its new speed and angle, the
   motor torque, and the impulses on the frame. */
static void eccentric_step(amph_sim *s, const amph_model *cm) {
    const double dt = cm->opt.dt, mp = s->cm.geom.m_rotor, rr = s->cm.geom.r_rotor;
    /* the eccentric turned with the frame through the Box2D step just done;
       the cos and sin of its angle turn with it (and are kept of length 1:
       the rounding a step adds, 1e-16, does not build up) */
    double ct, st;
    s->theta += s->theta_dot * dt;
    amph_small_turn(s->theta_dot * dt, &ct, &st);
    amph_turn_by(&s->ctheta, &s->stheta, ct, st);
    double v[2], a, w;
    amph_body_state b;
    axis_motion(s, v, &a, &w, &b);
    /* the frame's angle: its cos and sin, turned from the last step's by
       the exact difference of the two angles (Box2D's floats) and kept of
       length 1; they serve the next step's water too (pose_of) */
    const double turn = a - s->top_angle;
    if (fabs(turn) < 0.3) {
        double tc, ts;
        amph_small_turn(turn, &tc, &ts);
        amph_turn_by(&s->top_c, &s->top_s, tc, ts);
    } else { /* the first step (top_angle NaN), or a turn too large for the series */
        s->top_c = cos(a);
        s->top_s = sin(a);
    }
    s->top_angle = a;
    const double ax = (v[0] - s->axis_v[0]) / dt, ay = (v[1] - s->axis_v[1]) / dt;
    const double alpha = (w - s->body_w) / dt;
    /* r where the push that dominates a_A was worked out: one step back (the
       frame and the eccentric each turned back by their speed times dt).
       Taken anywhere else, the one-sided difference feeds energy in (or
       takes it out) at a rate growing as omega^3 dt; here the robot's energy
       in vacuum stays within 1 % of the motor's work. */
    const double cph = s->top_c * s->ctheta - s->top_s * s->stheta;
    const double sph = s->top_s * s->ctheta + s->top_c * s->stheta;
    const double back = (w + s->theta_dot) * dt, b2 = back * back;
    const double cb = 1.0 - b2 / 2.0 + b2 * b2 / 24.0, sb = back * (1.0 - b2 / 6.0 + b2 * b2 / 120.0);
    const double rx = rr * (cph * cb + sph * sb), ry = rr * (sph * cb - cph * sb);
    const double load = mp * (rx * (-cm->opt.g - ay) - ry * (0.0 - ax)); /* m_p r x (g - a_A) */
    const double I_A = s->rotor_inertia + mp * rr * rr;
    double theta_dot, torque;
    if (cm->motor.mode == AMPH_MOTOR_SPEED) {
        theta_dot = cm->motor.omega;
        torque = I_A * (alpha + (theta_dot - s->theta_dot) / dt) - load;
    } else {
        torque = cm->motor.torque;
        theta_dot = s->theta_dot + dt * ((torque + load) / I_A - alpha);
    }
    s->theta_dot = theta_dot; /* for the next step (the angle follows it there) */
    s->motor_torque = torque;
    s->motor_power = torque * theta_dot;
    /* the motor's reaction, then the pin's push: the impulse that keeps the
       momentum of frame and eccentric what it was before. The push turns the
       frame a little, which changes u, so it is found by a few rounds on the
       frame's velocities in double precision (each round shrinks the rest by
       m_p r |A - c| / I, about 0.02), then applied once. */
    const double M = s->top_mass, I = s->top_inertia; /* b: the frame as the Box2D step left it */
    const double Px = M * b.vx + mp * s->u[0], Py = M * b.vy + mp * s->u[1];
    const double lx = b.x - b.cx, ly = b.y - b.cy; /* A - c */
    const double w0 = b.w - torque * dt / I;
    /* u at the frame's speed w0 (the chord of ecc_velocity), and its slope
       in the frame's speed (the push moves it by 1e-3 rad/s at most, so the
       linear form is exact to 1e-12); the chord's end from the angle sum,
       its turn in one step being small */
    double cd, sd;
    amph_small_turn((w0 + s->theta_dot) * dt, &cd, &sd);
    const double cend = cph * cd - sph * sd, send = sph * cd + cph * sd;
    const double ux = rr * (cend - cph) / dt, uy = rr * (send - sph) / dt;
    const double dux = -rr * send, duy = rr * cend;
    /* The push J keeps the momentum P = M v + m_p u(w) of frame and
       eccentric, and turns the frame by (A - c) x J / I, which changes u:
       J = D0 - m_p u'(w) dw with D0 = P - M v0 - m_p u(w0), and
       dw = (A - c) x J / I, solved for dw in closed form. */
    const double D0x = Px - M * b.vx - mp * ux, D0y = Py - M * b.vy - mp * uy;
    const double dw = (lx * D0y - ly * D0x) / (I + mp * (lx * duy - ly * dux));
    const double Jx = D0x - mp * dux * dw, Jy = D0y - mp * duy * dw;
    amph_bw_apply_impulse(s->w, s->top, Jx, Jy, b.x, b.y, -torque * dt);
    s->u[0] = ux + dux * dw;
    s->u[1] = uy + duy * dw;
    /* a_A and alpha of the next step are taken from the motion before this
       push, so that their interval holds this push and the next Box2D step */
    s->axis_v[0] = v[0];
    s->axis_v[1] = v[1];
    s->body_w = w;
}

/* ---------------------------------------------------------------- build */

/* Net vertical force (N) and torque about the system's centre of mass (N*m)
   of buoyancy and weight with the rigid frame's origin at (0, y0), angle phi. */
static void pose_residual(const amph_model *cm, double y0, double phi, double *fy, double *tz) {
    const amph_robot_geom *g = &cm->geom;
    posed p;
    memset(&p, 0, sizeof p);
    p.c = cos(phi);
    p.sn = sin(phi);
    p.b.y = y0;
    p.b.angle = phi;
    /* system centre of mass, eccentric at rotor.angle0 */
    double ra = phi + cm->motor.angle0;
    double cx = (g->m_body * (p.c * g->com_x - p.sn * g->com_y) + g->m_rotor * g->r_rotor * cos(ra)) / g->m_tot;
    p.b.cx = cx;
    p.b.cy = y0 + (g->m_body * (p.sn * g->com_x + p.c * g->com_y) + g->m_rotor * g->r_rotor * sin(ra)) / g->m_tot;
    *fy = -g->m_tot * cm->opt.g;
    *tz = 0.0;
    for (int i = 0; i < 2; i++) {
        amph_foot_forces f;
        double torque;
        water_on_foot(cm, i, g->foot[i].x, &p, NULL, 0, NULL, &f, &torque, NULL, NULL, NULL, NULL);
        *fy += f.fy;
        *tz += (f.px - cx) * f.fy - (f.py - p.b.cy) * f.fx + torque;
    }
}

/* Static equilibrium in the water: Newton on (heave, pitch), rigid frame. */
static void static_pose(const amph_model *cm, double *y0, double *phi) {
    *phi = 0.0;
    *y0 = cm->terrain.water_y - 0.5 * (cm->geom.foot[0].bottom_y + cm->geom.foot[1].bottom_y) - cm->draft;
    if (cm->water.model == AMPH_WATER_NONE || cm->opt.g <= 0.0) return;
    for (int it = 0; it < 30; it++) {
        double f, t, fa, ta, fb, tb;
        const double hy = 1e-6, hp = 1e-5;
        pose_residual(cm, *y0, *phi, &f, &t);
        if (fabs(f) < 1e-12 && fabs(t) < 1e-14) break;
        pose_residual(cm, *y0 + hy, *phi, &fa, &ta);
        pose_residual(cm, *y0, *phi + hp, &fb, &tb);
        double j11 = (fa - f) / hy, j12 = (fb - f) / hp, j21 = (ta - t) / hy, j22 = (tb - t) / hp;
        double det = j11 * j22 - j12 * j21;
        if (!(fabs(det) > 0.0)) break;
        double dy = (f * j22 - t * j12) / det, dp = (j11 * t - j21 * f) / det;
        if (dy > 0.005) dy = 0.005;
        if (dy < -0.005) dy = -0.005;
        if (dp > 0.05) dp = 0.05;
        if (dp < -0.05) dp = -0.05;
        *y0 -= dy;
        *phi -= dp;
    }
}

/* Collision under ground.contact box2d: the outline's convex pieces
   (amph_outline_collision_pieces: Box2D 2.4 takes at most 8 vertices a
   polygon). The water models keep the fine outline. Under the foam contact
   the feet meet the ground through foot_foam and nothing else can reach
   them, so they have no Box2D shape: one would cost the broad phase a
   fifth of a water step (amph_bench) and change nothing. */
static int add_foot_shape(amph_sim *s, int foot, int body, double dx, double friction, amph_err *err) {
    const amph_foot_geom *g = &s->cm.geom.foot[foot];
    s->foot_nshapes[foot] = 0;
    if (s->cm.grip.contact == AMPH_CONTACT_FOAM) return 0;
    /* the outline in its foot's frame (the leg's end at the origin) */
    amph_outline o;
    const double Lv = s->cm.frame.L_v;
    o.n = g->n_outline;
    for (int k = 0; k < o.n; k++) {
        o.p[k][0] = g->outline[k][0];
        o.p[k][1] = g->outline[k][1] + Lv;
        o.line[k] = 0;
    }
    amph_convex piece[AMPH_FOOT_MAX_PIECES];
    const int n = amph_outline_collision_pieces(&o, piece, err);
    if (n <= 0) return -1;
    for (int k = 0; k < n; k++) {
        for (int j = 0; j < piece[k].n; j++) piece[k].p[j][0] += dx, piece[k].p[j][1] -= Lv;
        int id = amph_bw_add_polygon(s->w, body, (const double(*)[2])piece[k].p, piece[k].n, friction, -1);
        if (id < 0) return amph_errf(err, "sim: Box2D refused a piece of the %s foot (thinner than its resolution)",
                                     foot == AMPH_FRONT ? "front" : "hind");
        if (k == 0) s->foot_shape0[foot] = id;
    }
    s->foot_nshapes[foot] = n;
    return 0;
}

/* Where the robot starts: afloat in its static equilibrium, or standing on
   the ground at x0 (level, or as the ground under its two feet slopes, its
   lowest points 0.1 mm above it: it settles in the first steps). */
static void start_pose(const amph_model *cm, double *x0, double *y0, double *phi) {
    *x0 = cm->x0;
    if (cm->start != AMPH_START_GROUND || !cm->terrain.ground) {
        static_pose(cm, y0, phi);
        return;
    }
    const amph_robot_geom *g = &cm->geom;
    *phi = 0.0;
    *y0 = 0.0;
    for (int it = 0; it < 3; it++) {
        const double c = cos(*phi), sn = sin(*phi);
        double need = -INFINITY, h[2];
        for (int i = 0; i < 2; i++) {
            const amph_foot_geom *f = &g->foot[i];
            /* the foot's lowest point and the ground under it */
            double lx = 0.0, ly = INFINITY;
            for (int k = 0; k < f->n_outline; k++) {
                double px = f->x + f->outline[k][0], py = f->outline[k][1];
                double y = sn * px + c * py;
                if (y < ly) ly = y, lx = c * px - sn * py;
            }
            h[i] = amph_terrain_height(&cm->terrain, *x0 + lx);
            need = fmax(need, h[i] - ly);
        }
        *y0 = need + 1e-4;
        *phi = atan2(h[0] - h[1], g->foot[0].x - g->foot[1].x);
    }
}

static int add_box_shape(amph_sim *s, int body, double x0, double y0, double x1, double y1, double friction) {
    const double pts[4][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    return amph_bw_add_polygon(s->w, body, pts, 4, friction, -1);
}

/* The ground: one static body holding the terrain's convex pieces. */
static int build_terrain(amph_sim *s) {
    const amph_terrain *t = &s->cm.terrain;
    if (!t->ground || t->npieces == 0) return 0;
    int b = amph_bw_add_static_body(s->w);
    if (b < 0) return -1;
    for (int i = 0; i < t->npieces; i++)
        if (amph_bw_add_polygon(s->w, b, (const double(*)[2])t->piece[i].p, t->piece[i].n, t->friction, 0) < 0)
            return -1;
    return 0;
}

static int build_robot(amph_sim *s, amph_err *err) {
    const amph_model *cm = &s->cm;
    const amph_robot_geom *g = &cm->geom;
    const amph_frame *fr = &cm->frame;
    const double mu = cm->terrain.friction, a = 0.5 * fr->beam_a;
    double x0, y0, phi;
    start_pose(cm, &x0, &y0, &phi);
    int r = 0;
    if (fr->rigid) {
        /* the eccentric's mass rides at the axis (the origin; see eccentric_step) */
        const double M = g->m_body + g->m_rotor, cx = g->m_body * g->com_x / M, cy = g->m_body * g->com_y / M;
        const double I = g->I_body + g->m_body * ((g->com_x - cx) * (g->com_x - cx) + (g->com_y - cy) * (g->com_y - cy)) +
                         g->m_rotor * (cx * cx + cy * cy);
        s->top = amph_bw_add_body(s->w, x0, y0, phi, M, cx, cy, I);
        s->top_mass = M;
        s->top_inertia = I;
        if (s->top < 0) return -1;
        r |= add_box_shape(s, s->top, -0.5 * fr->L_h, -a, 0.5 * fr->L_h, a, mu);
        for (int i = 0; i < 2; i++) {
            const double lx = g->foot[i].x;
            s->foot_body[i] = s->top;
            s->foot_dx[i] = lx;
            r |= add_box_shape(s, s->top, lx - a, -fr->L_v, lx + a, 0.0, mu);
            if (add_foot_shape(s, i, s->top, lx, cm->grip.friction[i], err) < 0) return -1;
        }
        s->foot_dy = 0.0;
    } else {
        /* The top part (motor and spine), and each leg with its foot as a body
           whose origin is the leg's upper end, hinged there to the top and
           held by the spring k_theta (leg_springs). */
        s->top = amph_bw_add_body(s->w, x0, y0, phi, g->m_top_part + g->m_rotor, 0.0, 0.0, g->I_top_part);
        s->top_mass = g->m_top_part + g->m_rotor;
        s->top_inertia = g->I_top_part;
        if (s->top < 0) return -1;
        r |= add_box_shape(s, s->top, -0.5 * fr->L_h, -a, 0.5 * fr->L_h, a, mu);
        for (int i = 0; i < 2; i++) {
            double ox = x0 + cos(phi) * g->foot[i].x, oy = y0 + sin(phi) * g->foot[i].x;
            int b = amph_bw_add_body(s->w, ox, oy, phi, g->m_leg_part[i], g->leg_com_dx[i], g->leg_com_y[i],
                                     g->I_leg_part[i]);
            if (b < 0) return -1;
            s->foot_body[i] = b;
            s->foot_dx[i] = 0.0;
            r |= add_box_shape(s, b, -a, -fr->L_v, a, 0.0, mu);
            if (add_foot_shape(s, i, b, 0.0, cm->grip.friction[i], err) < 0) return -1;
            if (amph_bw_add_hinge(s->w, s->top, b, ox, oy) < 0) return -1;
            /* the same body and hinge for the chain (amph_chain.h) */
            amph_chain_body *B = &s->chain.b[1 + i];
            B->m = g->m_leg_part[i], B->I = g->I_leg_part[i], B->lx = g->leg_com_dx[i], B->ly = g->leg_com_y[i];
            amph_chain_hinge *h = &s->chain.h[i];
            h->a = 0, h->b = 1 + i;
            h->pa[0] = g->foot[i].x, h->pa[1] = 0.0; /* the top's centre of mass is its origin */
            h->pb[0] = -g->leg_com_dx[i], h->pb[1] = -g->leg_com_y[i];
        }
        s->chain.b[0].m = s->top_mass, s->chain.b[0].I = s->top_inertia, s->chain.b[0].lx = s->chain.b[0].ly = 0.0;
        s->chain.nb = 3;
        s->chain.nh = 2;
        if (amph_chain_prepare(&s->chain) < 0) return -1;
        s->foot_dy = 0.0;
    }
    r |= amph_bw_add_circle(s->w, s->top, 0.0, 0.0, kMotorRadius, mu, -1);
    if (r < 0) return -1;
    /* the eccentric (see eccentric_step): its own inertia that of a small
       disc, so that I_A is not zero when rotor.r is */
    s->rotor_inertia = 0.5 * g->m_rotor * kRotorRadius * kRotorRadius + 1e-15;
    s->nbodies = fr->rigid ? 1 : 3;
    s->theta = cm->motor.angle0;
    s->ctheta = cos(s->theta);
    s->stheta = sin(s->theta);
    s->top_angle = NAN; /* pose_of finds the angle's cos and sin itself until the first step */
    s->theta_dot = 0.0;
    s->u[0] = s->u[1] = 0.0;
    if (cm->motor.mode == AMPH_MOTOR_TORQUE && cm->motor.omega0 != 0.0) {
        /* start spinning, the frame recoiling so that the robot as a whole
           stays at rest (its momentum kept) */
        double ux, uy;
        s->theta_dot = cm->motor.omega0;
        ecc_velocity(phi, 0.0, s->theta, s->theta_dot, g->r_rotor, cm->opt.dt, &ux, &uy);
        double M = g->m_body + g->m_rotor;
        for (int k = 0; k < s->nbodies; k++) {
            int b = k == 0 ? s->top : s->foot_body[k - 1];
            amph_bw_set_velocity(s->w, b, -g->m_rotor * ux / M, -g->m_rotor * uy / M, 0.0);
        }
        s->u[0] = ux;
        s->u[1] = uy;
    }
    double ang;
    axis_motion(s, s->axis_v, &ang, &s->body_w, NULL);
    return 0;
}

/* The shore line ahead of where the robot's hind foot starts: the far edge
   of the water it starts in (afloat, or standing in the shallows), or else
   the near edge of the first water ahead of it; NAN where there is none (no
   water model, or no water ahead). */
static void shore_ahead(const amph_model *cm, double *x, int *from_water) {
    const amph_terrain *t = &cm->terrain;
    const double xh = cm->x0 + cm->geom.foot[AMPH_FOOT_HIND].x;
    *from_water = 0;
    *x = NAN;
    if (cm->water.model == AMPH_WATER_NONE) return;
    for (int i = 0; i < t->nwater; i++) {
        double x0 = INFINITY, x1 = -INFINITY;
        for (int k = 0; k < t->water[i].n; k++) x0 = fmin(x0, t->water[i].p[k][0]), x1 = fmax(x1, t->water[i].p[k][0]);
        if (xh > x0 && xh < x1) {
            *from_water = 1, *x = x1;
            return;
        }
        if (x0 >= xh && !(*x <= x0)) *x = x0;
    }
}

amph_sim *amph_sim_create(const amph_model *cm, amph_err *err) {
    amph_sim_global_init();
    amph_sim *s = calloc(1, sizeof *s);
    if (!s) {
        amph_errf(err, "sim: out of memory");
        return NULL;
    }
    s->cm = *cm;
    s->rigid = cm->frame.rigid;
    shore_ahead(cm, &s->shore_x, &s->from_water);
    s->w = amph_bw_create(0.0, -cm->opt.g);
    amph_err why = {{0}};
    if (!s->w || build_terrain(s) < 0 || build_robot(s, &why) < 0) {
        if (why.msg[0])
            amph_errf(err, "%s", why.msg);
        else
            amph_errf(err, "sim: Box2D refused to build the world (a part thinner than 0.025 mm, such as robot.beam_a "
                           "or a foot, is below its resolution)");
        amph_sim_destroy(s);
        return NULL;
    }
    if (cm->water.model == AMPH_WATER_POTENTIAL)
        for (int i = 0; i < 2; i++) {
            /* the deep water's buoyancy and drag over depth and tilt */
            const amph_foot_geom *f = &cm->geom.foot[i];
            amph_hydro_table_build(&cm->water.foot[i], (const double(*)[2])f->outline, f->n_outline, &s->table[i], 0);
        }
    for (int i = 0; i < 2; i++) {
        /* each foot's hull in the frame of the body that carries it */
        const amph_foot_geom *f = &cm->geom.foot[i];
        double pts[AMPH_FOOT_MAX_PTS][2];
        for (int k = 0; k < f->n_outline; k++) pts[k][0] = s->foot_dx[i] + f->outline[k][0], pts[k][1] = f->outline[k][1];
        s->nhull[i] = convex_hull((const double(*)[2])pts, f->n_outline, s->hull[i]);
        s->hull_r[i] = 0.0;
        for (int k = 0; k < s->nhull[i]; k++) s->hull_r[i] = fmax(s->hull_r[i], hypot(s->hull[i][k][0], s->hull[i][k][1]));
        s->low_k[i] = 0;
        for (int k = 0; k < s->nhull[i]; k++) s->anchor[i][k].on = 0;
        posed p = pose_of(s, s->foot_body[i]);
        foot_forces(s, &s->cm, i, &p, 0);
        if (cm->water.model == AMPH_WATER_POTENTIAL) {
            /* the radiation's share of the wetted area starts as the pose's */
            const amph_hydro_coef *hc = &cm->water.foot[i];
            const double area = s->foot[i].fy_buoy / (hc->rho * hc->g * hc->length);
            s->rad_wet[i] = fmin(1.0, area / cm->water.rad_area[i]);
        }
        s->wet[i] = -1; /* its friction set by foot_ground */
        s->in_water_t[i] = -INFINITY;
        foot_ground(s, &s->cm, i);
    }
    amph_state st;
    amph_sim_state(s, &st);
    s->com_y0 = st.com_y;
    /* the pool it starts in: a run stops at its ends instead of pushing
       against a bank for ever */
    const amph_terrain *t = &cm->terrain;
    const int steep = t->shore_angle >= 0.5 * M_PI - 1e-9; /* a shore the robot cannot climb */
    s->world_x0 = t->nprofile ? t->profile[0][0] : -INFINITY;
    s->world_x1 = t->nprofile ? t->profile[t->nprofile - 1][0] : INFINITY;
    for (int i = 0; i < t->nwater && cm->water.model != AMPH_WATER_NONE && steep; i++) {
        double x0 = INFINITY, x1 = -INFINITY;
        for (int k = 0; k < t->water[i].n; k++) x0 = fmin(x0, t->water[i].p[k][0]), x1 = fmax(x1, t->water[i].p[k][0]);
        if (st.body_x > x0 && st.body_x < x1) {
            s->pool_check = 1;
            s->pool_x0 = x0;
            s->pool_x1 = x1;
        }
    }
    s->reach = 0.0;
    for (int i = 0; i < 2; i++) {
        const amph_foot_geom *f = &cm->geom.foot[i];
        s->reach = fmax(s->reach, fmax(fabs(f->x + f->xmin), fabs(f->x + f->xmax)));
    }
    return s;
}

void amph_sim_destroy(amph_sim *s) {
    if (!s) return;
    amph_bw_destroy(s->w);
    free(s);
}

/* ---------------------------------------------------------------- step */

static int check_state(amph_sim *s, const amph_model *cm, amph_err *err);

/* Each leg's spring at its hinge, k_theta times the leg's turn relative to
   the top (the two start at one angle) and c_theta times the difference of
   their spins, applied before each Box2D step. Explicit, so that the
   spring loses no energy to the integrator: Box2D's soft weld is implicit
   Euler, which adds k_theta h to its damping (at the ground's 1/4 ms step,
   twice c_theta), and the walking speed moved with the step because of it. */
static void leg_springs(amph_sim *s, const amph_frame *fr) {
    amph_body_state top, leg;
    body_read(s, s->top, &top);
    for (int i = 0; i < 2; i++) {
        body_read(s, s->foot_body[i], &leg);
        const double tau = -fr->k_theta * (leg.angle - top.angle) - fr->c_theta * (leg.w - top.w);
        push_torque(s, s->foot_body[i], tau);
        push_torque(s, s->top, -tau);
    }
}

int amph_sim_step(amph_sim *s, amph_err *err) {
    const amph_model *cm = &s->cm;
    const amph_option *o = &cm->opt;
    amph_bw_set_gravity(s->w, 0.0, -o->g);
    posed pose[2];
    pose[0] = pose_of(s, s->foot_body[0]);
    pose[1] = s->foot_body[1] != s->foot_body[0] ? pose_of(s, s->foot_body[1]) : pose[0];
    foot_forces(s, cm, 0, &pose[0], 0);
    foot_forces(s, cm, 1, &pose[1], 0);
    if (cm->water.model == AMPH_WATER_POTENTIAL)
        for (int i = 0; i < 2; i++) radiation_on_foot(s, cm, i, &pose[i]);
    if (cm->tether.on) {
        /* a horizontal spring and damper on the frame's centre of mass */
        amph_body_state b;
        amph_bw_body(s->w, s->top, &b);
        if (!s->tether_held) s->tether_x0 = b.cx, s->tether_held = 1;
        s->tether_fx = -cm->tether.k * (b.cx - s->tether_x0) - cm->tether.c * b.vx;
    } else {
        s->tether_fx = 0.0;
        s->tether_held = 0;
    }
    /* On the ground the foam contact is stiffer than the water: the step
       is cut into sim.ground_substeps while a foot is near it, the contact
       found again before each, the water's and the tether's forces held
       (the eccentric is stepped once, after all of them). Each sub-step is
       Box2D's where it has a contact to solve, else the chain's (the legged
       robot, sim.hinges exact) or the free step (the rigid one). */
    const int foam = cm->terrain.ground && cm->grip.contact == AMPH_CONTACT_FOAM;
    int near = 0;
    for (int i = 0; i < 2 && foam; i++) near |= s->foam_near[i];
    const int n = near ? o->ground_substeps : 1;
    /* the legged robot with no Box2D contact to solve (none touching: one
       that does not touch only waits in Box2D's broad phase), the chain
       steps it; a contact that begins to touch in the step is Box2D's
       from the next */
    if (!s->rigid && o->hinges == AMPH_HINGES_EXACT && amph_bw_touching_count(s->w) == 0) chain_load(s);
    for (int sub = 0; sub < n; sub++) {
        for (int i = 0; i < 2; i++) apply_water(s, i);
        if (cm->tether.on) {
            amph_body_state b;
            body_read(s, s->top, &b);
            push_force(s, s->top, s->tether_fx, 0.0, b.cx, b.cy);
        }
        if (foam) {
            /* the first sub-step's poses are the water's */
            if (sub > 0) pose[0] = pose_of(s, s->foot_body[0]);
            if (sub > 0) pose[1] = s->foot_body[1] != s->foot_body[0] ? pose_of(s, s->foot_body[1]) : pose[0];
            foot_foam(s, cm, 0, &pose[0], sub == 0);
            foot_foam(s, cm, 1, &pose[1], sub == 0);
        }
        if (!s->rigid) leg_springs(s, &cm->frame);
        if (s->chain_on) {
            if (amph_chain_step(&s->chain, 0.0, -o->g, o->dt / n) < 0) {
                chain_store(s);
                return amph_errf(err, "sim: at t = %.4f s the legs' hinges cannot be solved (a body of no mass or "
                                      "inertia)", s->t);
            }
        } else if (s->profile) {
            double t0 = amph_clock_seconds();
            amph_bw_step(s->w, o->dt / n, o->vel_iters, o->pos_iters);
            s->box2d_s += amph_clock_seconds() - t0;
        } else {
            amph_bw_step(s->w, o->dt / n, o->vel_iters, o->pos_iters);
        }
    }
    if (s->chain_on) {
        amph_chain_correct(&s->chain);
        chain_store(s);
    }
    if (cm->water.model == AMPH_WATER_POTENTIAL) added_mass_step(s, cm);
    s->t += o->dt;
    amph_bw_follow(s->w, s->top, 0.2);
    eccentric_step(s, cm);
    for (int i = 0; i < 2; i++) foot_ground(s, cm, i);

    s->work += s->motor_power * o->dt;
    return check_state(s, cm, err);
}

/* Whether the state after a step can go on. Box2D clamps each body to
   b2_maxTranslation (2 cm) and b2_maxRotation (pi/2) a step, so a runaway
   stays finite: a frame spinning faster than kRunawaySpin (this robot
   pitches at a few rad/s), an eccentric turning more than kMaxTurnPerStep a
   step, or a robot with more kinetic energy than the motor's work and its
   fall could have given it, is a simulation that has blown up. A robot that
   is fast but within that budget is falling (nothing under it): it goes on
   until it moves faster than Box2D can follow, or leaves the scene. */
static int check_state(amph_sim *s, const amph_model *cm, amph_err *err) {
    const amph_option *o = &cm->opt;
    for (int k = 0; k < s->nbodies; k++) {
        amph_body_state b;
        amph_bw_body(s->w, k == 0 ? s->top : s->foot_body[k - 1], &b);
        if (!isfinite(b.x) || !isfinite(b.y) || !isfinite(b.angle) || !isfinite(b.vx) || !isfinite(b.vy) ||
            fabs(b.w) > kRunawaySpin)
            return amph_errf(err, "sim: the simulation blew up at t = %.4f s (non-finite state, or the frame "
                                  "spinning faster than %g rad/s); try a smaller sim.dt", s->t, kRunawaySpin);
        const double v2 = b.vx * b.vx + b.vy * b.vy;
        if (v2 > kRunawaySpeed * kRunawaySpeed) {
            amph_state st;
            amph_sim_state(s, &st);
            const double m = s->cm.geom.m_tot;
            const double ke = 0.5 * m * (st.com_vx * st.com_vx + st.com_vy * st.com_vy);
            const double budget = s->work + m * o->g * (s->com_y0 - st.com_y);
            if (ke > 2.0 * budget + 1e-3)
                return amph_errf(err, "sim: the simulation blew up at t = %.4f s: the robot moves at %.3g m/s, with "
                                      "%.3g J of kinetic energy where the motor's work and its fall give %.3g J; "
                                      "try a smaller sim.dt", s->t, sqrt(v2), ke, budget);
            const double follow = 0.5 * 2.0 / AMPH_B2_LENGTH / o->dt; /* half of b2_maxTranslation a step */
            if (sqrt(v2) > follow)
                return amph_errf(err, "sim: at t = %.4f s the robot falls at %.3g m/s, faster than the simulation "
                                      "follows at sim.dt %g s (%.3g m/s): nothing holds it (water.model %s, "
                                      "world.ground %d)", s->t, sqrt(v2), o->dt, follow,
                                 cm->water.model == AMPH_WATER_NONE ? "none" : cm->water.model == AMPH_WATER_GEOMETRIC ? "geometric" : "paper",
                                 cm->terrain.ground);
        }
        if (fabs(b.y) > 100.0)
            return amph_errf(err, "sim: at t = %.4f s the robot left the scene (%.4g m %s the waterline)", s->t,
                             fabs(b.y), b.y < 0.0 ? "below" : "above");
        if (k == 0 && s->pool_check) {
            /* the feet reach this far along x from the axis (the body pitches
               a few degrees: no cosine a step) */
            const double front = b.x + s->reach, hind = b.x - s->reach;
            if (front >= s->pool_x1 - 1e-3)
                return amph_errf(err, "sim: at t = %.1f s the robot reached the end of the pool (x = %.4g m); make "
                                      "world.pool_length longer (now %g m)", s->t, front, s->pool_x1);
            if (hind <= s->pool_x0 + 1e-3)
                return amph_errf(err, "sim: at t = %.1f s the robot reached the start of the pool behind it "
                                      "(x = %.4g m)", s->t, hind);
        }
        if (k == 0 && (b.x + s->reach >= s->world_x1 || b.x - s->reach <= s->world_x0))
            return amph_errf(err, "sim: at t = %.1f s the robot reached the end of the world (x = %.4g m; the terrain "
                                  "runs from %g to %g m)", s->t, b.x, s->world_x0, s->world_x1);
    }
    if (!isfinite(s->theta_dot) || fabs(s->theta_dot) * o->dt > kMaxTurnPerStep)
        return amph_errf(err, "sim: at t = %.4f s the eccentric turns %.3g rad a step (%.4g rad/s), more than %.2g: "
                              "the simulation is not resolving it; lower sim.dt or the torque",
                         s->t, fabs(s->theta_dot) * o->dt, s->theta_dot, kMaxTurnPerStep);
    return 0;
}

void amph_sim_eccentric(const amph_sim *s, double *x, double *y) {
    amph_body_state b;
    amph_bw_body(s->w, s->top, &b);
    double ph = b.angle + s->theta;
    *x = b.x + s->cm.geom.r_rotor * cos(ph);
    *y = b.y + s->cm.geom.r_rotor * sin(ph);
}

void amph_sim_state(const amph_sim *s, amph_state *o) {
    memset(o, 0, sizeof *o);
    o->t = s->t;
    const amph_robot_geom *g = &s->cm.geom;
    /* Box2D's bodies (the eccentric's mass riding at the axis on the top
       one), then the eccentric's offset from the axis and its velocity */
    const int nb = s->nbodies;
    const double mass[3] = {(s->rigid ? g->m_body : g->m_top_part) + g->m_rotor, g->m_leg_part[0], g->m_leg_part[1]};
    double mt = 0.0;
    for (int k = 0; k < nb; k++) {
        amph_body_state b;
        amph_bw_body(s->w, k == 0 ? s->top : s->foot_body[k - 1], &b);
        o->com_x += mass[k] * b.cx;
        o->com_y += mass[k] * b.cy;
        o->com_vx += mass[k] * b.vx;
        o->com_vy += mass[k] * b.vy;
        mt += mass[k];
        if (k == 0) {
            o->pitch = b.angle;
            o->body_x = b.x;
            o->body_y = b.y;
        }
    }
    double ex, ey;
    amph_sim_eccentric(s, &ex, &ey);
    o->com_x = (o->com_x + g->m_rotor * (ex - o->body_x)) / mt;
    o->com_y = (o->com_y + g->m_rotor * (ey - o->body_y)) / mt;
    o->com_vx = (o->com_vx + g->m_rotor * s->u[0]) / mt;
    o->com_vy = (o->com_vy + g->m_rotor * s->u[1]) / mt;
    o->rotor_angle = s->theta;
    o->rotor_speed = s->theta_dot;
    o->motor_torque = s->motor_torque;
    o->motor_power = s->motor_power;
    o->front = s->foot[AMPH_FRONT];
    o->hind = s->foot[AMPH_HIND];
    o->tether_fx = s->tether_fx;
}

/* ---------------------------------------------------------------- trace */

int amph_trace_reserve(amph_trace *tr, size_t more, amph_err *err) {
    if (tr->n + more <= tr->cap) return 0;
    size_t cap = tr->n + more;
    amph_sample *p = realloc(tr->s, cap * sizeof *p);
    if (!p) return amph_errf(err, "sim: out of memory for %zu samples", cap);
    tr->s = p;
    tr->cap = cap;
    return 0;
}

void amph_trace_clear(amph_trace *tr) { tr->n = 0; }

void amph_trace_free(amph_trace *tr) {
    free(tr->s);
    tr->s = NULL;
    tr->n = tr->cap = 0;
}

void amph_sim_sample(const amph_sim *s, amph_sample *p) {
    amph_state st;
    amph_sim_state(s, &st);
    p->t = st.t;
    p->com_x = st.com_x;
    p->pitch = st.pitch;
    p->rotor_angle = st.rotor_angle;
    p->rotor_speed = st.rotor_speed;
    p->motor_power = st.motor_power;
    p->fy_front = st.front.fy;
    p->fy_hind = st.hind.fy;
    p->fx_front = st.front.fx;
    p->fx_hind = st.hind.fx;
    p->tether_fx = st.tether_fx;
    p->fx_drag = st.front.fx_drag + st.front.fx_lift + st.hind.fx_drag + st.hind.fx_lift;
    p->fx_waves = st.front.fx_rad + st.front.fx_drift + st.front.fx_added + st.hind.fx_rad + st.hind.fx_drift +
                  st.hind.fx_added;
    /* past the shore line ahead: out of the water (from it), or afloat
       (from the ground) */
    const amph_foot_forces *h = &st.hind;
    p->crossed = h->px > s->shore_x &&
                 (s->from_water ? !h->in_water
                                : h->in_water && st.front.contact == AMPH_CONTACT_FLIGHT &&
                                      h->contact == AMPH_CONTACT_FLIGHT);
}

static void record(const amph_sim *s, amph_trace *tr) { amph_sim_sample(s, &tr->s[tr->n++]); }

int amph_sim_run_observed(amph_sim *s, double seconds, amph_trace *tr,
                          amph_step_fn observe, void *ctx, amph_err *err) {
    if (!(seconds >= 0.0) || !isfinite(seconds)) return amph_errf(err, "run: time %g s is not >= 0", seconds);
    const double dt = s->cm.opt.dt;
    double steps_d = floor(seconds / dt + 0.5);
    if (steps_d > 1e9) return amph_errf(err, "run: %g s at sim.dt %g s is too many steps", seconds, dt);
    size_t steps = (size_t)steps_d;
    if (tr) {
        if (amph_trace_reserve(tr, steps + 1, err) < 0) return -1;
        if (tr->n == 0) record(s, tr);
    }
    for (size_t k = 0; k < steps; k++) {
        if (amph_sim_step(s, err) < 0) return -1;
        if (tr) record(s, tr);
        if (observe && observe(ctx, s, err) < 0) return -1;
    }
    return 0;
}

int amph_sim_run(amph_sim *s, double seconds, amph_trace *tr, amph_err *err) {
    return amph_sim_run_observed(s, seconds, tr, NULL, NULL, err);
}

/* Feeds each step's sample to a meter. */
static int feed_meter(void *ctx, const amph_sim *s, amph_err *err) {
    amph_sample smp;
    amph_sim_sample(s, &smp);
    return amph_meter_add(ctx, &smp, err);
}

/* Settles the world s (whose model is cm) for `settle` s, then measures it
   for `measure` s into out. */
static int settle_and_measure(amph_sim *s, const amph_model *cm, double settle, double measure, amph_metrics *out,
                              amph_err *err) {
    amph_meter *m = amph_meter_create(err);
    if (!m) return -1;
    int rc = amph_sim_run(s, settle, NULL, err);
    if (rc == 0) {
        /* measured from the state after settling (half a step of slack, as
           the settle time is rounded to whole steps) */
        amph_meter_begin(m, amph_sim_time(s) - 0.5 * cm->opt.dt);
        rc = feed_meter(m, s, err);
    }
    if (rc == 0) rc = amph_sim_run_observed(s, measure, NULL, feed_meter, m, err);
    if (rc == 0) rc = amph_meter_read(m, cm, out, err);
    amph_meter_destroy(m);
    return rc;
}

int amph_experiment_point(const amph_model *cm, double settle, double measure, amph_metrics *out,
                          amph_err *err) {
    amph_sim *s = amph_sim_create(cm, err);
    if (!s) return -1;
    const int rc = settle_and_measure(s, cm, settle, measure, out, err);
    amph_sim_destroy(s);
    return rc;
}

int amph_experiment_continue(amph_sim *s, const amph_model *cm, double settle, double measure, amph_metrics *out,
                             amph_err *err) {
    if (amph_sim_update(s, cm, err) != 0) return -1;
    return settle_and_measure(s, &s->cm, settle, measure, out, err);
}
