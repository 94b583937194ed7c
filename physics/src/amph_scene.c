// SPDX-License-Identifier: MIT
// amphibox — fills the plain scene description from the sim: the robot's
// parts as polygons and discs, the pool, the water forces as arrows, the
// feet's trails and the strip chart of their horizontal forces.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "amph_sim_internal.h"

static const amph_rgba kSky = {0.86f, 0.92f, 0.97f, 1.0f};
static const amph_rgba kWater = {0.20f, 0.45f, 0.75f, 1.0f};
static const amph_rgba kGround = {0.45f, 0.36f, 0.26f, 1.0f};
static const amph_rgba kSteel = {0.30f, 0.32f, 0.36f, 1.0f};
static const amph_rgba kMotor = {0.85f, 0.55f, 0.15f, 1.0f};
static const amph_rgba kRotor = {0.80f, 0.12f, 0.12f, 1.0f};
static const amph_rgba kFoot = {0.96f, 0.90f, 0.55f, 1.0f};
static const amph_rgba kOutline = {0.10f, 0.10f, 0.10f, 1.0f};
static const amph_rgba kNone = {0.0f, 0.0f, 0.0f, 0.0f};
/* one colour per force kind (amph_arrow_kind) and per foot trail */
static const amph_rgba kArrow[4] = {
    {0.90f, 0.20f, 0.55f, 1.0f}, /* horizontal drag: magenta */
    {0.10f, 0.75f, 0.30f, 1.0f}, /* lift: green */
    {0.10f, 0.85f, 0.95f, 1.0f}, /* buoyancy: cyan */
    {0.98f, 0.85f, 0.10f, 1.0f}, /* vertical drag: yellow */
};
static const amph_rgba kTrail[2] = {{0.95f, 0.35f, 0.10f, 1.0f}, {0.55f, 0.20f, 0.85f, 1.0f}};

void amph_scene_history_reset(amph_scene_history *h) { h->n = 0; }

/* Middle of foot i's flat face, world, m. */
static void foot_mid(const amph_sim *s, int i, double *x, double *y) {
    amph_bw_world_point(s->w, s->foot_body[i], s->foot_dx[i], s->foot_dy + s->cm.geom.foot[i].mid_y, x, y);
}

void amph_scene_history_push(amph_scene_history *h, const amph_sim *s) {
    size_t k = h->n % AMPH_HISTORY_LEN;
    amph_state st;
    amph_sim_state(s, &st);
    h->t[k] = st.t;
    h->com_x[k] = st.com_x;
    for (int i = 0; i < 2; i++) {
        foot_mid(s, i, &h->foot_x[i][k], &h->foot_y[i][k]);
        h->fx[i][k] = s->foot[i].fx;
    }
    h->n++;
}

/* ---------------------------------------------------------------- shapes */

static amph_scene_poly *poly(amph_scene *sc) {
    if (sc->npolys >= AMPH_SCENE_MAX_POLYS) return NULL;
    amph_scene_poly *p = &sc->poly[sc->npolys++];
    p->n = 0;
    p->convex = 1;
    p->outline = kNone;
    return p;
}

static void put(const amph_sim *s, amph_scene_poly *p, int body, double lx, double ly) {
    if (p->n >= AMPH_SCENE_MAX_POLY_PTS) return;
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
    if (sc->ncircles >= AMPH_SCENE_MAX_CIRCLES) return;
    sc->circle[sc->ncircles++] = (amph_scene_circle){{x, y}, r, c};
}

static void arrow(amph_scene *sc, double x, double y, double fx, double fy, int kind) {
    if (sc->narrows >= AMPH_SCENE_MAX_ARROWS || (fx == 0.0 && fy == 0.0)) return;
    sc->arrow[sc->narrows++] = (amph_scene_arrow){{x, y}, {fx, fy}, kind, kArrow[kind]};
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

/* Ring indices of the last n + 1 samples, oldest first, thinned evenly to at
   most cap (the newest always kept). Returns the count. */
static int pick(size_t last, size_t n, size_t *idx, int cap) {
    size_t stride = n / (size_t)cap + 1;
    int m = 0;
    for (size_t j = n + 1; j-- > 0;) {
        if (j % stride && j != 0) continue;
        if (m >= cap) break;
        idx[m++] = back(last, j);
    }
    return m;
}

/* ---------------------------------------------------------------- fill */

void amph_scene_fill(const amph_sim *s, const amph_scene_history *h, const amph_scene_opts *opts,
                     amph_scene *sc) {
    const amph_compiled *m = &s->cm;
    const amph_robot_geom *g = &m->geom;
    amph_state st;
    amph_sim_state(s, &st);
    sc->time = st.t;
    sc->omega = st.rotor_speed;
    /* the camera follows along x only, so that heave shows against the
       waterline */
    sc->focus = (amph_vec2){st.com_x, opts ? opts->focus_y : 0.0};
    sc->npolys = sc->ncircles = sc->narrows = sc->ntrails = sc->nlabels = sc->nseries = 0;

    /* the terrain */
    const amph_terrain *ter = &m->terrain;
    sc->water_y = ter->water_y;
    sc->water_x0 = sc->water_x1 = 0.0;
    sc->floor_y = ter->water_y;
    if (ter->nwater > 0) {
        const amph_water_region *w = &ter->water[0];
        sc->water_x0 = INFINITY, sc->water_x1 = -INFINITY;
        for (int k = 0; k < w->n; k++) {
            sc->water_x0 = fmin(sc->water_x0, w->p[k][0]);
            sc->water_x1 = fmax(sc->water_x1, w->p[k][0]);
            sc->floor_y = fmin(sc->floor_y, w->p[k][1]);
        }
    }
    sc->water = kWater;
    sc->sky = kSky;
    sc->ground = kGround;
    for (int i = 0; i < ter->npieces; i++) {
        amph_scene_poly *p = poly(sc);
        if (!p) break;
        p->n = ter->piece[i].n;
        for (int k = 0; k < p->n; k++) p->p[k] = (amph_vec2){ter->piece[i].p[k][0], ter->piece[i].p[k][1]};
        p->fill = kGround;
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
            p->fill = kFoot;
            p->outline = kOutline;
        }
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
    if (opts && opts->forces) {
        for (int i = 0; i < 2; i++) {
            const amph_foot_forces *f = &s->foot[i];
            arrow(sc, f->px, f->py, f->fx_drag, 0.0, AMPH_ARROW_DRAG_X);
            arrow(sc, f->px, f->py, f->fx_lift, 0.0, AMPH_ARROW_LIFT);
            arrow(sc, f->px, f->py, 0.0, f->fy_buoy, AMPH_ARROW_BUOY);
            arrow(sc, f->px, f->py, 0.0, f->fy_drag, AMPH_ARROW_DRAG_Y);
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
        for (int i = 0; i < 2 && sc->ntrails < AMPH_SCENE_MAX_TRAILS; i++) {
            amph_scene_trail *tr = &sc->trail[sc->ntrails++];
            tr->color = kTrail[i];
            size_t idx[AMPH_SCENE_MAX_TRAIL_PTS];
            tr->n = pick(last, nt, idx, AMPH_SCENE_MAX_TRAIL_PTS);
            for (int j = 0; j < tr->n; j++) tr->p[j] = (amph_vec2){h->foot_x[i][idx[j]], h->foot_y[i][idx[j]]};
        }
    }
    size_t nc = within(h, have, last, sc->chart_span);
    static const char *names[2] = {"front Fx", "hind Fx"};
    for (int i = 0; i < 2; i++) {
        amph_scene_series *se = &sc->series[sc->nseries++];
        se->color = kTrail[i];
        snprintf(se->name, sizeof se->name, "%s", names[i]);
        size_t idx[AMPH_SCENE_MAX_CHART_PTS];
        se->n = pick(last, nc, idx, AMPH_SCENE_MAX_CHART_PTS);
        for (int j = 0; j < se->n; j++) {
            se->t[j] = h->t[idx[j]];
            se->v[j] = h->fx[i][idx[j]];
        }
    }
}

/* ---------------------------------------------------------------- between steps */

static double mix(double a, double b, double u) { return a + u * (b - a); }

static amph_vec2 mix2(amph_vec2 a, amph_vec2 b, double u) { return (amph_vec2){mix(a.x, b.x, u), mix(a.y, b.y, u)}; }

void amph_scene_lerp(const amph_scene *a, const amph_scene *b, double u, amph_scene *out) {
    if (out != b) *out = *b;
    out->time = mix(a->time, b->time, u);
    out->omega = mix(a->omega, b->omega, u);
    out->speed_bl = mix(a->speed_bl, b->speed_bl, u);
    out->focus = mix2(a->focus, b->focus, u);
    if (a->npolys == b->npolys)
        for (int i = 0; i < b->npolys; i++)
            if (a->poly[i].n == b->poly[i].n)
                for (int k = 0; k < b->poly[i].n; k++) out->poly[i].p[k] = mix2(a->poly[i].p[k], b->poly[i].p[k], u);
    if (a->ncircles == b->ncircles)
        for (int i = 0; i < b->ncircles; i++) out->circle[i].c = mix2(a->circle[i].c, b->circle[i].c, u);
    if (a->narrows == b->narrows)
        for (int i = 0; i < b->narrows; i++) {
            out->arrow[i].at = mix2(a->arrow[i].at, b->arrow[i].at, u);
            out->arrow[i].f = mix2(a->arrow[i].f, b->arrow[i].f, u);
        }
}
