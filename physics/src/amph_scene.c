// SPDX-License-Identifier: MIT
// amphibox — fills the plain scene description from the sim: the robot's
// parts as polygons and discs, the pool, the water forces as arrows, the
// feet's trails and the strip chart of their horizontal forces.
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amph_sim_internal.h"

static const amph_rgba kSky = {0.86f, 0.92f, 0.97f, 1.0f};
static const amph_rgba kWater = {0.20f, 0.45f, 0.75f, 1.0f};
static const amph_rgba kGround = {0.45f, 0.36f, 0.26f, 1.0f};
static const amph_rgba kSteel = {0.30f, 0.32f, 0.36f, 1.0f};
static const amph_rgba kMotor = {0.85f, 0.55f, 0.15f, 1.0f};
static const amph_rgba kRotor = {0.80f, 0.12f, 0.12f, 1.0f};
static const amph_rgba kFoot = {0.96f, 0.90f, 0.55f, 1.0f};
static const amph_rgba kFootWet = {0.66f, 0.60f, 0.34f, 1.0f}; /* out of the water, still wet */
/* the friction series, lighter than their foot's trail colour */
static const amph_rgba kTrailLight[2] = {{0.98f, 0.68f, 0.52f, 1.0f}, {0.78f, 0.62f, 0.94f, 1.0f}};
static const amph_rgba kOutline = {0.10f, 0.10f, 0.10f, 1.0f};
/* one colour per force kind (amph_arrow_kind) and per foot trail */
static const amph_rgba kArrow[AMPH_ARROW_KINDS] = {
    {0.90f, 0.20f, 0.55f, 1.0f}, /* horizontal drag: magenta */
    {0.10f, 0.75f, 0.30f, 1.0f}, /* lift: green */
    {0.10f, 0.85f, 0.95f, 1.0f}, /* buoyancy: cyan */
    {0.98f, 0.85f, 0.10f, 1.0f}, /* vertical drag: yellow */
    {0.96f, 0.96f, 0.96f, 1.0f}, /* the waves' push: white */
};
static const char *const kArrowName[AMPH_ARROW_KINDS] = {"horizontal drag", "lift", "buoyancy", "vertical drag",
                                                         "waves' push"};
static const amph_rgba kTrail[2] = {{0.95f, 0.35f, 0.10f, 1.0f}, {0.55f, 0.20f, 0.85f, 1.0f}};

amph_rgba amph_arrow_color(int kind) {
    if (kind < 0 || kind >= AMPH_ARROW_KINDS) return (amph_rgba){0.3f, 0.3f, 0.3f, 1.0f};
    return kArrow[kind];
}

const char *amph_arrow_name(int kind) { return kind >= 0 && kind < AMPH_ARROW_KINDS ? kArrowName[kind] : "force"; }

/* ---------------------------------------------------------------- memory */

amph_scene_caps amph_scene_default_caps(void) {
    return (amph_scene_caps){
        .polys = 32, .poly_pts = AMPH_FOOT_MAX_PTS, .ground = 4, .ground_pts = AMPH_TERRAIN_MAX_PROFILE + 2,
        .water = AMPH_TERRAIN_MAX_WATER, .water_pts = AMPH_TERRAIN_MAX_WATER_PTS, .circles = 16, .arrows = 32,
        .labels = 16, .trails = 4, .trail_pts = 1024, .series = 8, .series_pts = 1024, .feet = 4,
    };
}

/* Bytes for n items of size sz, rounded up to keep every array aligned. */
static size_t span_of(size_t n, size_t sz) { return (n * sz + 15u) & ~(size_t)15u; }

static int caps_ok(const amph_scene_caps *c) {
    const int v[] = {c->polys, c->poly_pts, c->ground, c->ground_pts, c->water, c->water_pts, c->circles,
                     c->arrows, c->labels, c->trails, c->trail_pts, c->series, c->series_pts, c->feet};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        if (v[i] < 0 || v[i] > (1 << 20)) return 0;
    return 1;
}

/* Lays the arrays out in block (or, with block NULL, counts the bytes). */
static size_t layout(amph_scene *s, const amph_scene_caps *c, unsigned char *block) {
    size_t at = 0;
#define TAKE(ptr, n, type)                                        \
    do {                                                          \
        if (block) (ptr) = (type *)(void *)(block + at);          \
        at += span_of((size_t)(n), sizeof(type));                 \
    } while (0)
    TAKE(s->water_poly, c->water, amph_scene_poly);
    TAKE(s->ground_poly, c->ground, amph_scene_poly);
    TAKE(s->poly, c->polys, amph_scene_poly);
    TAKE(s->circle, c->circles, amph_scene_circle);
    TAKE(s->arrow, c->arrows, amph_scene_arrow);
    TAKE(s->trail, c->trails, amph_scene_trail);
    TAKE(s->label, c->labels, amph_scene_label);
    TAKE(s->series, c->series, amph_scene_series);
    TAKE(s->foot, c->feet, amph_scene_foot);
    const struct {
        amph_scene_poly *list;
        int n, pts;
    } lists[3] = {{s->water_poly, c->water, c->water_pts}, {s->ground_poly, c->ground, c->ground_pts},
                  {s->poly, c->polys, c->poly_pts}};
    for (int l = 0; l < 3; l++)
        for (int i = 0; i < lists[l].n; i++) {
            amph_vec2 *p = NULL;
            TAKE(p, lists[l].pts, amph_vec2);
            if (block) lists[l].list[i].p = p, lists[l].list[i].cap = lists[l].pts;
        }
    for (int i = 0; i < c->trails; i++) {
        amph_vec2 *p = NULL;
        TAKE(p, c->trail_pts, amph_vec2);
        if (block) s->trail[i].p = p, s->trail[i].cap = c->trail_pts;
    }
    for (int i = 0; i < c->series; i++) {
        double *t = NULL, *v = NULL;
        TAKE(t, c->series_pts, double);
        TAKE(v, c->series_pts, double);
        if (block) s->series[i].t = t, s->series[i].v = v, s->series[i].cap = c->series_pts;
    }
#undef TAKE
    return at;
}

amph_scene *amph_scene_create(const amph_scene_caps *caps) {
    amph_scene_caps c = caps ? *caps : amph_scene_default_caps();
    if (!caps_ok(&c)) return NULL;
    amph_scene *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    size_t bytes = layout(s, &c, NULL);
    unsigned char *block = calloc(1, bytes ? bytes : 1);
    if (!block) {
        free(s);
        return NULL;
    }
    layout(s, &c, block);
    s->caps = c;
    s->mem_ = block;
    s->water_y = 0.0;
    return s;
}

void amph_scene_destroy(amph_scene *s) {
    if (!s) return;
    free(s->mem_);
    free(s);
}

void amph_scene_clear(amph_scene *s) {
    s->nwater = s->nground = s->npolys = s->ncircles = s->narrows = s->ntrails = s->nlabels = s->nseries = 0;
    s->nfeet = 0;
}

static int clampi(int n, int cap) { return n < 0 ? 0 : n > cap ? cap : n; }

static void copy_polys(amph_scene_poly *dst, int *dn, int dcap, const amph_scene_poly *src, int sn) {
    *dn = clampi(sn, dcap);
    for (int i = 0; i < *dn; i++) {
        amph_vec2 *keep = dst[i].p;
        int cap = dst[i].cap;
        dst[i] = src[i];
        dst[i].p = keep;
        dst[i].cap = cap;
        dst[i].n = clampi(src[i].n, cap < src[i].cap ? cap : src[i].cap);
        memcpy(dst[i].p, src[i].p, (size_t)dst[i].n * sizeof *dst[i].p);
    }
}

void amph_scene_copy(amph_scene *dst, const amph_scene *src) {
    if (dst == src) return;
    dst->time = src->time;
    dst->omega = src->omega;
    dst->speed_bl = src->speed_bl;
    dst->focus = src->focus;
    dst->frame_lo = src->frame_lo;
    dst->frame_hi = src->frame_hi;
    dst->water_y = src->water_y;
    dst->water = src->water, dst->sky = src->sky, dst->ground = src->ground;
    copy_polys(dst->water_poly, &dst->nwater, dst->caps.water, src->water_poly, src->nwater);
    copy_polys(dst->ground_poly, &dst->nground, dst->caps.ground, src->ground_poly, src->nground);
    copy_polys(dst->poly, &dst->npolys, dst->caps.polys, src->poly, src->npolys);
    dst->ncircles = clampi(src->ncircles, dst->caps.circles);
    memcpy(dst->circle, src->circle, (size_t)dst->ncircles * sizeof *dst->circle);
    dst->narrows = clampi(src->narrows, dst->caps.arrows);
    memcpy(dst->arrow, src->arrow, (size_t)dst->narrows * sizeof *dst->arrow);
    dst->nlabels = clampi(src->nlabels, dst->caps.labels);
    memcpy(dst->label, src->label, (size_t)dst->nlabels * sizeof *dst->label);
    dst->nfeet = clampi(src->nfeet, dst->caps.feet);
    memcpy(dst->foot, src->foot, (size_t)dst->nfeet * sizeof *dst->foot);
    dst->ntrails = clampi(src->ntrails, dst->caps.trails);
    for (int i = 0; i < dst->ntrails; i++) {
        amph_scene_trail *d = &dst->trail[i];
        const amph_scene_trail *t = &src->trail[i];
        d->n = clampi(t->n, d->cap < t->cap ? d->cap : t->cap);
        d->color = t->color;
        memcpy(d->p, t->p, (size_t)d->n * sizeof *d->p);
    }
    memcpy(dst->chart_title, src->chart_title, sizeof dst->chart_title);
    memcpy(dst->chart_unit, src->chart_unit, sizeof dst->chart_unit);
    dst->chart_span = src->chart_span;
    dst->nseries = clampi(src->nseries, dst->caps.series);
    for (int i = 0; i < dst->nseries; i++) {
        amph_scene_series *d = &dst->series[i];
        const amph_scene_series *t = &src->series[i];
        d->n = clampi(t->n, d->cap < t->cap ? d->cap : t->cap);
        d->color = t->color;
        memcpy(d->name, t->name, sizeof d->name);
        memcpy(d->unit, t->unit, sizeof d->unit);
        memcpy(d->t, t->t, (size_t)d->n * sizeof *d->t);
        memcpy(d->v, t->v, (size_t)d->n * sizeof *d->v);
    }
}

amph_scene_poly *amph_scene_add_poly(amph_scene_poly *list, int *count, int cap) {
    if (*count >= cap) return NULL;
    amph_scene_poly *p = &list[(*count)++];
    p->n = 0;
    p->convex = 1;
    p->fill = (amph_rgba){0.0f, 0.0f, 0.0f, 0.0f};
    p->outline = (amph_rgba){0.0f, 0.0f, 0.0f, 0.0f};
    return p;
}

int amph_scene_add_water_rect(amph_scene *s, double x0, double x1, double floor_y, double water_y) {
    amph_scene_poly *p = amph_scene_add_poly(s->water_poly, &s->nwater, s->caps.water);
    if (!p || p->cap < 4) return -1;
    p->n = 4;
    p->p[0] = (amph_vec2){x0, water_y};
    p->p[1] = (amph_vec2){x0, floor_y};
    p->p[2] = (amph_vec2){x1, floor_y};
    p->p[3] = (amph_vec2){x1, water_y};
    s->water_y = water_y;
    return 0;
}

void amph_scene_history_reset(amph_scene_history *h) { h->n = 0; }

/* Middle of foot i's height on its leg line (the D's flat face), world, m. */
static void foot_mid(const amph_sim *s, int i, double *x, double *y) {
    amph_bw_world_point(s->w, s->foot_body[i], s->foot_dx[i], s->foot_dy + s->cm.geom.foot[i].mid_y, x, y);
}

void amph_scene_history_push(amph_scene_history *h, const amph_sim *s) {
    amph_state st;
    amph_sim_state(s, &st);
    /* closer than the spacing to the sample before the newest: the newest
       moves on to now instead (trails still end at the feet) */
    if (h->n >= 2 && st.t - h->t[(h->n - 2) % AMPH_HISTORY_LEN] < AMPH_HISTORY_SPACING) h->n--;
    size_t k = h->n % AMPH_HISTORY_LEN;
    h->t[k] = st.t;
    h->com_x[k] = st.com_x;
    for (int i = 0; i < 2; i++) {
        foot_mid(s, i, &h->foot_x[i][k], &h->foot_y[i][k]);
        h->fx[i][k] = s->foot[i].fx;
        h->ground_n[i][k] = s->foot[i].ground_n;
        h->ground_t[i][k] = s->foot[i].ground_t;
    }
    h->n++;
}

/* ---------------------------------------------------------------- shapes */

static amph_scene_poly *poly(amph_scene *sc) { return amph_scene_add_poly(sc->poly, &sc->npolys, sc->caps.polys); }

static void put(const amph_sim *s, amph_scene_poly *p, int body, double lx, double ly) {
    if (p->n >= p->cap) return;
    amph_bw_world_point(s->w, body, lx, ly, &p->p[p->n].x, &p->p[p->n].y);
    p->n++;
}

static void box(const amph_sim *s, amph_scene *sc, int body, double x0, double y0, double x1, double y1,
                amph_rgba c) {
    amph_scene_poly *p = poly(sc);
    if (!p) return;
    put(s, p, body, x0, y0);
    put(s, p, body, x1, y0);
    put(s, p, body, x1, y1);
    put(s, p, body, x0, y1);
    p->fill = c;
}

static void disc(amph_scene *sc, double x, double y, double r, amph_rgba c) {
    if (sc->ncircles >= sc->caps.circles) return;
    sc->circle[sc->ncircles++] = (amph_scene_circle){{x, y}, r, c};
}

/* Forces smaller than this part of the robot's weight are rounding noise
   (a robot at rest feels +-5e-12 N): drawn and charted as zero. */
#define NOISE_OF_WEIGHT 1e-6

static double denoise(double f, double floor_n) { return fabs(f) < floor_n ? 0.0 : f; }

static void arrow(amph_scene *sc, double x, double y, double fx, double fy, int kind, double floor_n) {
    fx = denoise(fx, floor_n), fy = denoise(fy, floor_n);
    if (sc->narrows >= sc->caps.arrows || (fx == 0.0 && fy == 0.0)) return;
    sc->arrow[sc->narrows++] = (amph_scene_arrow){{x, y}, {fx, fy}, kind, kArrow[kind]};
}

/* Foot i as the renderer may label it: its box (from its outline p, may be
   NULL), the middle of its face and that point's velocity (the water is
   still, so this is its velocity relative to the water). */
static void describe_foot(const amph_sim *s, int i, const amph_scene_poly *p, amph_scene *sc) {
    static const char *const names[2] = {"front", "hind"};
    if (sc->nfeet >= sc->caps.feet) return;
    amph_scene_foot *f = &sc->foot[sc->nfeet++];
    memset(f, 0, sizeof *f);
    foot_mid(s, i, &f->at.x, &f->at.y);
    f->lo = f->hi = f->at;
    for (int k = 0; p && k < p->n; k++) {
        f->lo.x = fmin(f->lo.x, p->p[k].x), f->lo.y = fmin(f->lo.y, p->p[k].y);
        f->hi.x = fmax(f->hi.x, p->p[k].x), f->hi.y = fmax(f->hi.y, p->p[k].y);
    }
    amph_body_state b;
    amph_bw_body(s->w, s->foot_body[i], &b);
    f->v_rel = (amph_vec2){b.vx - b.w * (f->at.y - b.cy), b.vy + b.w * (f->at.x - b.cx)};
    f->wet = s->foot[i].y_low < 0.0;
    snprintf(f->name, sizeof f->name, "%s", names[i]);
    f->color = kTrail[i];
}

/* ---------------------------------------------------------------- history */

/* Ring index j samples before `last`. */
static size_t back(size_t last, size_t j) { return (last + AMPH_HISTORY_LEN - j) % AMPH_HISTORY_LEN; }

/* How many samples before the newest lie within `span` seconds of it. */
static size_t within(const amph_scene_history *h, size_t have, size_t last, double span) {
    size_t n = 0;
    while (n + 1 < have && h->t[last] - h->t[back(last, n + 1)] <= span) n++;
    return n;
}

/* The last n + 1 samples, oldest first, thinned evenly to at most cap (the
   newest always kept): thin_begin, then thin_next until it returns 0. */
typedef struct thinning {
    size_t last, stride, j;
    int left;
} thinning;

static void thin_begin(thinning *t, size_t last, size_t n, int cap) {
    t->last = last;
    t->stride = n / (size_t)(cap > 0 ? cap : 1) + 1;
    t->j = n + 1;
    t->left = cap;
}

static int thin_next(thinning *t, size_t *ring) {
    while (t->left > 0 && t->j > 0) {
        t->j--;
        if (t->j % t->stride && t->j != 0) continue;
        t->left--;
        *ring = back(t->last, t->j);
        return 1;
    }
    return 0;
}

/* ---------------------------------------------------------------- fill */

/* The top of the ground or the water at x: the surface the robot stands or
   floats on there (continuous along x: a shore meets the waterline). */
static double surface_at(const amph_terrain *t, double x) {
    double g = -INFINITY;
    if (t->nprofile >= 1) {
        g = t->profile[0][1];
        for (int k = 1; k < t->nprofile; k++) {
            const double x0 = t->profile[k - 1][0], x1 = t->profile[k][0];
            if (x < x0) break;
            g = t->profile[k][1];
            if (x <= x1 && x1 > x0) {
                g = t->profile[k - 1][1] + (x - x0) / (x1 - x0) * (t->profile[k][1] - t->profile[k - 1][1]);
                break;
            }
        }
    }
    for (int i = 0; i < t->nwater; i++) {
        double lo = INFINITY, hi = -INFINITY;
        for (int k = 0; k < t->water[i].n; k++) lo = fmin(lo, t->water[i].p[k][0]), hi = fmax(hi, t->water[i].p[k][0]);
        if (x >= lo && x <= hi && t->water_y > g) g = t->water_y;
    }
    return isfinite(g) ? g : 0.0;
}

/* The box a camera must show to hold the robot whole, whatever its pitch:
   from a foot's height below the surface under it to the top of the
   eccentric's circle above the legs, and the spine with the feet along x,
   each with a margin. The surface, not the robot, sets its height, so a
   camera that keeps it in view holds steady as the robot heaves. */
static void frame_box(const amph_model *m, double com_x, amph_scene *sc) {
    const amph_robot_geom *g = &m->geom;
    double foot_h = 0.0, foot_w = 0.0; /* the larger foot's half height and its width */
    for (int i = 0; i < 2; i++) {
        double y0 = INFINITY, y1 = -INFINITY, x0 = INFINITY, x1 = -INFINITY;
        for (int k = 0; k < g->foot[i].n_outline; k++) {
            y0 = fmin(y0, g->foot[i].outline[k][1]), y1 = fmax(y1, g->foot[i].outline[k][1]);
            x0 = fmin(x0, g->foot[i].outline[k][0]), x1 = fmax(x1, g->foot[i].outline[k][0]);
        }
        if (y1 > y0) foot_h = fmax(foot_h, 0.5 * (y1 - y0)), foot_w = fmax(foot_w, x1 - x0);
    }
    const double y = surface_at(&m->terrain, com_x), margin = 0.1 * m->frame.L_v;
    const double top = m->frame.L_v + foot_h + g->r_rotor + kRotorRadius + kMotorRadius;
    sc->frame_lo = (amph_vec2){com_x - 0.5 * m->frame.L_h - foot_w - margin, y - 2.0 * foot_h - margin};
    sc->frame_hi = (amph_vec2){com_x + 0.5 * m->frame.L_h + foot_w + margin, y + top + margin};
}

void amph_scene_fill(const amph_sim *s, const amph_scene_history *h, const amph_scene_opts *opts,
                     amph_scene *sc) {
    const amph_model *m = &s->cm;
    const amph_robot_geom *g = &m->geom;
    amph_state st;
    amph_sim_state(s, &st);
    sc->time = st.t;
    sc->omega = st.rotor_speed;
    /* the camera follows along x only, so that heave shows against the
       waterline */
    sc->focus = (amph_vec2){st.com_x, opts ? opts->focus_y : 0.0};
    frame_box(m, st.com_x, sc);
    amph_scene_clear(sc);

    /* the terrain: its water and its ground pieces, as polygons */
    const amph_terrain *ter = &m->terrain;
    sc->water_y = ter->water_y;
    sc->water = kWater;
    sc->sky = kSky;
    sc->ground = kGround;
    for (int i = 0; i < ter->nwater; i++) {
        amph_scene_poly *p = amph_scene_add_poly(sc->water_poly, &sc->nwater, sc->caps.water);
        if (!p) break;
        const amph_water_region *w = &ter->water[i];
        for (int k = 0; k < w->n && p->n < p->cap; k++) p->p[p->n++] = (amph_vec2){w->p[k][0], w->p[k][1]};
        p->fill = kWater;
        p->convex = 0;
    }
    /* the ground as one outline (its convex pieces are for collision only:
       drawn one by one, their shared edges would show as seams) */
    if (ter->nprofile >= 2) {
        amph_scene_poly *p = amph_scene_add_poly(sc->ground_poly, &sc->nground, sc->caps.ground);
        if (p && p->cap >= 2) {
            const int last = ter->nprofile - 1;
            p->p[p->n++] = (amph_vec2){ter->profile[0][0], ter->base_y};
            p->p[p->n++] = (amph_vec2){ter->profile[last][0], ter->base_y};
            for (int k = last; k >= 0 && p->n < p->cap; k--)
                p->p[p->n++] = (amph_vec2){ter->profile[k][0], ter->profile[k][1]};
            p->fill = kGround;
            p->convex = 0;
        }
    }

    /* beam: spine and legs, 0.8 mm thick as Table 1 (drawn at least 1.5 mm
       so that it stays visible at video scale) */
    double a = 0.5 * m->frame.beam_a;
    if (a < 0.75e-3) a = 0.75e-3;
    box(s, sc, s->top, -0.5 * m->frame.L_h - a, -a, 0.5 * m->frame.L_h + a, a, kSteel);
    for (int i = 0; i < 2; i++) {
        int b = s->foot_body[i];
        double lx = s->foot_dx[i];
        const amph_foot_geom *fg = &g->foot[i];
        box(s, sc, b, lx - a, -m->frame.L_v, lx + a, 0.0, kSteel);
        /* the foot: its fine outline */
        amph_scene_poly *p = poly(sc);
        if (p) {
            for (int k = 0; k < fg->n_outline; k++) put(s, p, b, lx + fg->outline[k][0], s->foot_dy + fg->outline[k][1]);
            /* a foot out of the water (no buoyancy, as `where` says) but still wet (its friction the wet one) is darker */
            p->fill = s->foot[i].wet > 0.0 && !s->foot[i].in_water ? kFootWet : kFoot;
            p->outline = kOutline;
            p->convex = 0; /* a foot's outline may be any simple polygon */
        }
        describe_foot(s, i, p, sc);
    }
    /* motor, crank and eccentric */
    double mx, my;
    amph_bw_world_point(s->w, s->top, 0.0, 0.0, &mx, &my);
    disc(sc, mx, my, kMotorRadius, kMotor);
    double ex, ey;
    amph_sim_eccentric(s, &ex, &ey);
    amph_scene_poly *crank = poly(sc);
    double cl = hypot(ex - mx, ey - my);
    if (crank && cl > 0.0) {
        /* a 1.2 mm wide bar from the axis to the eccentric, counterclockwise */
        const double hw = 0.6e-3, nx = -(ey - my) / cl * hw, ny = (ex - mx) / cl * hw;
        crank->n = 4;
        crank->p[0] = (amph_vec2){mx - nx, my - ny};
        crank->p[1] = (amph_vec2){ex - nx, ey - ny};
        crank->p[2] = (amph_vec2){ex + nx, ey + ny};
        crank->p[3] = (amph_vec2){mx + nx, my + ny};
        crank->fill = kRotor;
    }
    disc(sc, ex, ey, kRotorRadius, kRotor);
    disc(sc, mx, my, 0.8e-3, kOutline);

    /* water forces at their point of application */
    const double floor_n = NOISE_OF_WEIGHT * g->m_tot * fabs(m->opt.g);
    if (opts && opts->forces) {
        for (int i = 0; i < 2; i++) {
            const amph_foot_forces *f = &s->foot[i];
            arrow(sc, f->px, f->py, f->fx_drag, 0.0, AMPH_ARROW_DRAG_X, floor_n);
            arrow(sc, f->px, f->py, f->fx_lift, 0.0, AMPH_ARROW_LIFT, floor_n);
            arrow(sc, f->px, f->py, 0.0, f->fy_buoy, AMPH_ARROW_BUOY, floor_n);
            arrow(sc, f->px, f->py, 0.0, f->fy_drag, AMPH_ARROW_DRAG_Y, floor_n);
            /* the potential model's radiation: damping, mean push and added mass, horizontal */
            arrow(sc, f->px, f->py, f->fx_rad + f->fx_drift + f->fx_added, 0.0, AMPH_ARROW_WAVES, floor_n);
        }
    }

    /* history: trails, strip chart, mean speed */
    sc->speed_bl = 0.0;
    /* two turns of the eccentric at its real speed (torque mode too); before
       it turns, two turns at the speed asked for in speed mode, else 1 s */
    double turning = fabs(st.rotor_speed);
    if (!(turning > 0.0) && m->motor.mode == AMPH_MOTOR_SPEED) turning = fabs(m->motor.omega);
    sc->chart_span = turning > 0.0 ? 2.0 * 2.0 * M_PI / turning : 1.0;
    if (!h || h->n == 0) return;
    const size_t have = h->n < AMPH_HISTORY_LEN ? h->n : AMPH_HISTORY_LEN;
    const size_t last = (h->n - 1) % AMPH_HISTORY_LEN;
    const double tnow = h->t[last];
    size_t nspan = within(h, have, last, opts ? opts->speed_window : 0.0);
    if (nspan > 0) {
        size_t k = back(last, nspan);
        double dt = tnow - h->t[k];
        if (dt > 0.0) sc->speed_bl = (h->com_x[last] - h->com_x[k]) / dt / m->frame.L_h;
    }
    if (opts && opts->trail_s > 0.0) {
        size_t nt = within(h, have, last, opts->trail_s);
        for (int i = 0; i < 2 && sc->ntrails < sc->caps.trails; i++) {
            amph_scene_trail *tr = &sc->trail[sc->ntrails++];
            tr->color = kTrail[i];
            tr->n = 0;
            thinning th;
            size_t k;
            thin_begin(&th, last, nt, tr->cap);
            while (thin_next(&th, &k)) tr->p[tr->n++] = (amph_vec2){h->foot_x[i][k], h->foot_y[i][k]};
        }
    }
    size_t nc = within(h, have, last, sc->chart_span);
    /* in the water the feet's horizontal water force; where a foot touched
       the ground in the window, what moves the robot there: each foot's
       normal push and friction */
    int on_ground = 0;
    for (size_t j = 0; j <= nc && !on_ground; j++)
        on_ground = h->ground_n[0][back(last, j)] > floor_n || h->ground_n[1][back(last, j)] > floor_n;
    static const char *water_names[2] = {"front Fx", "hind Fx"};
    static const char *ground_names[4] = {"front normal", "hind normal", "front friction", "hind friction"};
    snprintf(sc->chart_title, sizeof sc->chart_title, on_ground ? "ground on the feet" : "foot Fx");
    snprintf(sc->chart_unit, sizeof sc->chart_unit, "N");
    for (int q = 0; q < (on_ground ? 4 : 2) && sc->nseries < sc->caps.series; q++) {
        const int i = q % 2;
        amph_scene_series *se = &sc->series[sc->nseries++];
        se->color = q < 2 ? kTrail[i] : kTrailLight[i];
        snprintf(se->name, sizeof se->name, "%s", on_ground ? ground_names[q] : water_names[q]);
        snprintf(se->unit, sizeof se->unit, "N");
        se->n = 0;
        const double *v = !on_ground ? h->fx[i] : q < 2 ? h->ground_n[i] : h->ground_t[i];
        thinning th;
        size_t k;
        thin_begin(&th, last, nc, se->cap);
        while (thin_next(&th, &k)) {
            se->t[se->n] = h->t[k];
            se->v[se->n] = denoise(v[k], floor_n);
            se->n++;
        }
    }
}

/* ---------------------------------------------------------------- between steps */

static double mix(double a, double b, double u) { return a + u * (b - a); }

static amph_vec2 mix2(amph_vec2 a, amph_vec2 b, double u) { return (amph_vec2){mix(a.x, b.x, u), mix(a.y, b.y, u)}; }

void amph_scene_lerp(const amph_scene *a, const amph_scene *b, double u, amph_scene *out) {
    amph_scene_copy(out, b);
    out->time = mix(a->time, b->time, u);
    out->omega = mix(a->omega, b->omega, u);
    out->speed_bl = mix(a->speed_bl, b->speed_bl, u);
    out->focus = mix2(a->focus, b->focus, u);
    out->frame_lo = mix2(a->frame_lo, b->frame_lo, u);
    out->frame_hi = mix2(a->frame_hi, b->frame_hi, u);
    if (a->npolys == b->npolys)
        for (int i = 0; i < out->npolys; i++)
            if (a->poly[i].n == b->poly[i].n)
                for (int k = 0; k < out->poly[i].n; k++) out->poly[i].p[k] = mix2(a->poly[i].p[k], b->poly[i].p[k], u);
    if (a->ncircles == b->ncircles)
        for (int i = 0; i < out->ncircles; i++) out->circle[i].c = mix2(a->circle[i].c, b->circle[i].c, u);
    if (a->narrows == b->narrows)
        for (int i = 0; i < out->narrows; i++) {
            out->arrow[i].at = mix2(a->arrow[i].at, b->arrow[i].at, u);
            out->arrow[i].f = mix2(a->arrow[i].f, b->arrow[i].f, u);
        }
    if (a->nfeet == b->nfeet)
        for (int i = 0; i < out->nfeet; i++) {
            amph_scene_foot *f = &out->foot[i];
            f->at = mix2(a->foot[i].at, b->foot[i].at, u);
            f->lo = mix2(a->foot[i].lo, b->foot[i].lo, u);
            f->hi = mix2(a->foot[i].hi, b->foot[i].hi, u);
            f->v_rel = mix2(a->foot[i].v_rel, b->foot[i].v_rel, u);
        }
}
