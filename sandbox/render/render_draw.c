// SPDX-License-Identifier: MIT
// amphibox — scene renderer: CPU tessellation in pixels (anti-aliasing strips,
// SDF quads), two GLES 3.0 programs, one framebuffer, read-back top row first.
#include "render_draw.h"

#include <GLES3/gl3.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_text.h"

// The shader sources, embedded at build time (assets/shaders/embed_shaders.cmake).
typedef struct amph_shader_file {
    const char *name;
    const char *source;
} amph_shader_file;
extern const amph_shader_file amph_shader_files[];
extern const int amph_shader_count;

/* ---------------------------------------------------------------- types */

/// A shape vertex: pixel position, colour, anti-aliasing attribute (shape.frag).
typedef struct svtx {
    float x, y;
    uint8_t c[4];
    float u, v, r;
} svtx;

/// A glyph vertex: pixel position, colour, atlas coordinates.
typedef struct tvtx {
    float x, y;
    uint8_t c[4];
    float u, v;
} tvtx;

typedef struct c8 { uint8_t v[4]; } c8;
typedef struct p2 { double x, y; } p2;

enum { FONT_HUD = 0, FONT_SMALL = 1 };

struct amph_renderer {
    amph_gl *gl;
    amph_render_config cfg;
    char font_path[256];
    int w, h, samples, edge_aa;
    double ui; ///< scale of the scene's strokes: the frame's smaller side / 720
    double tu; ///< text unit, what panels are measured in: small text's size / 13 px
    char caption[256]; ///< cfg.caption's text

    GLuint prog_shape, prog_text;
    GLint u_shape_px, u_shape_feather, u_text_px, u_text_atlas;
    GLuint vao_shape, vbo_shape, vao_text, vbo_text, atlas_tex;
    size_t vbo_shape_bytes, vbo_text_bytes; ///< storage of the vertex buffers
    GLuint fbo, tex, fbo_ms, rb_ms;
    /* the RGB to YUV pass, made on first use (amph_renderer_read_yuv420) */
    GLuint prog_yuv, vao_yuv, fbo_yuv, tex_yuv;
    GLint u_yuv_frame, u_yuv_size;
    amph_text_atlas *atlas;

    svtx *sv;
    size_t sn, scap;
    tvtx *tv;
    size_t tn, tcap;
    int oom;
    size_t last_vertices;

    // Camera of the frame being drawn: px = w/2 + (x - cx) * s, py = h/2 - (y - cy) * s.
    double cx, cy, s;
    double wy;     ///< px row of the waterline
    double robot[4]; ///< px box (x0, y0, x1, y1) of the robot's parts, which panels keep off; x1 < x0: none
    double sub[4]; ///< px box (x0, y0, x1, y1) of what is drawn below the waterline
    // Work arrays sized to the largest scene drawn so far (grown, never shrunk):
    // polylines (trails, chart) and polygon tessellation.
    p2 *scratch;
    float *scratch_a;
    size_t scratch_cap;
    p2 *wp, *winner, *wouter;
    int *widx, *wtris;
    size_t wcap; ///< points a polygon may have here (the arrays hold wcap + 4)
    amph_render_box boxes[AMPH_RENDER_MAX_BOXES]; ///< the last frame's layout
    int nboxes;
};

// Grows the work arrays for polylines of `line` points and polygons of
// `poly` points. 0, or -1 when out of memory.
static int ensure_work(amph_renderer *r, size_t line, size_t poly) {
    if (line > r->scratch_cap) {
        p2 *a = realloc(r->scratch, line * sizeof *a);
        if (a) r->scratch = a;
        float *b = realloc(r->scratch_a, line * sizeof *b);
        if (b) r->scratch_a = b;
        if (!a || !b) return -1;
        r->scratch_cap = line;
    }
    if (poly > r->wcap) {
        size_t n = poly + 4;
        p2 *a = realloc(r->wp, n * sizeof *a), *b = NULL, *c = NULL;
        if (a) r->wp = a, b = realloc(r->winner, n * sizeof *b);
        if (b) r->winner = b, c = realloc(r->wouter, n * sizeof *c);
        if (c) r->wouter = c;
        int *d = c ? realloc(r->widx, n * sizeof *d) : NULL, *e = NULL;
        if (d) r->widx = d, e = realloc(r->wtris, 3 * n * sizeof *e);
        if (e) r->wtris = e;
        if (!e) return -1;
        r->wcap = poly;
    }
    return 0;
}

/* ---------------------------------------------------------------- config */

amph_render_config amph_render_config_default(void) {
    return (amph_render_config){
        .width = 1280, .height = 720, .fps = 60, .aa = 1, .platform = AMPH_GL_AUTO,
        .show_forces = 1, .show_trail = 1, .show_hud = 1, .show_chart = 1,
        .camera_follow = 1, .camera_x = 0.0, .camera_y = 0.0, .camera_width = 0.30,
        .force_scale = 0.5, .force_gain_x = 10.0, .record_speed = 1.0, .water_overlay = 0.25, .font_path = NULL,
        .show_legend = 1, .show_labels = 1, .show_forward = 1, .show_marks = 1, .show_rel_velocity = 0,
        .show_speed = 1, .clip_speed = 1.0, .caption = NULL,
    };
}

int amph_render_config_check(const amph_render_config *c, amph_err *err) {
    if (c->width < 1 || c->width > 16384 || c->height < 1 || c->height > 16384)
        return amph_errf(err, "render size %dx%d: width and height must be 1..16384 px", c->width, c->height);
    /* a frame is drawn, read back and converted in memory: 8192 x 4096 px is
       128 MiB of RGBA, and the most one frame may have */
    if ((long long)c->width * c->height > 8192LL * 4096LL)
        return amph_errf(err, "render size %dx%d: %.1f Mpx is more than the %.1f Mpx (8192 x 4096) a frame may have",
                         c->width, c->height, (double)c->width * c->height / 1e6, 8192.0 * 4096.0 / 1e6);
    if (c->fps < 1 || c->fps > 240) return amph_errf(err, "render.fps %d: must be 1..240", c->fps);
    if (c->aa != 0 && c->aa != 1 && c->aa != 4 && c->aa != 8)
        return amph_errf(err, "render.aa %d: must be 0 (none), 1 (edge coverage), 4 or 8 (MSAA samples)", c->aa);
    if (c->platform != AMPH_GL_AUTO && c->platform != AMPH_GL_SURFACELESS && c->platform != AMPH_GL_DEVICE)
        return amph_errf(err, "render platform %d: must be auto, surfaceless or device", c->platform);
    if (!(c->camera_width > 0.0 && c->camera_width < 1e6))
        return amph_errf(err, "camera.width %g m: must be > 0 and < 1e6 m", c->camera_width);
    if (!isfinite(c->camera_x) || !isfinite(c->camera_y))
        return amph_errf(err, "camera centre (%g, %g) m is not finite", c->camera_x, c->camera_y);
    if (!(c->force_scale > 0.0 && c->force_scale < 1e6))
        return amph_errf(err, "force scale %g m/N: must be > 0 and < 1e6", c->force_scale);
    if (!(c->force_gain_x >= 1.0 && c->force_gain_x <= 1e3))
        return amph_errf(err, "horizontal force gain %g: must be within [1, 1000]", c->force_gain_x);
    if (!(c->record_speed > 0.0 && c->record_speed <= 1e6))
        return amph_errf(err, "record.speed %g: must be > 0 (simulated s per video s)", c->record_speed);
    if (!(c->water_overlay >= 0.0 && c->water_overlay <= 1.0))
        return amph_errf(err, "water overlay %g: must be 0..1", c->water_overlay);
    if (c->font_path && strlen(c->font_path) >= 256) return amph_errf(err, "font path is longer than 255 bytes");
    if (!(c->clip_speed > 0.0 && c->clip_speed <= 1e6))
        return amph_errf(err, "clip speed %g: must be > 0 (simulated s per video s; 1 for stills)", c->clip_speed);
    if (c->caption && strlen(c->caption) >= 256)
        return amph_errf(err, "caption of %zu bytes: at most 255 fit", strlen(c->caption));
    return 0;
}

double amph_render_frame_dt(const amph_render_config *c) { return c->record_speed / (double)c->fps; }

/// Px kept clear of the robot at the top and bottom of a frame whose camera
/// is moved to hold it (the "forward" panel above, the caption or the scale
/// bar below): a fraction of the height, at least a panel's.
static double frame_band(const amph_render_config *c) { return fmax(0.09 * c->height, 34.0); }

static void camera_of(const amph_render_config *c, const amph_scene *s, double *cx, double *cy, double *scale) {
    *cx = c->camera_x;
    *cy = c->camera_y;
    /* camera.width is the view's width in a 16:9 frame; a frame shorter
       than that (a tile of a side-by-side stacked in landscape) keeps the
       16:9 view's height and shows more to each side, so what a 16:9 frame
       holds it holds too; a taller one (portrait) keeps the width */
    *scale = fmin((double)c->width / c->camera_width, (double)c->height / (c->camera_width * 9.0 / 16.0));
    if (!c->camera_follow || !isfinite(s->focus.x) || !isfinite(s->focus.y)) return;
    *cx = s->focus.x;
    *cy = s->focus.y;
    /* where the robot or the surface under it would leave the frame's
       height (or the bands kept for the panels), the camera moves up or down
       to centre on them, at the same scale */
    const amph_vec2 lo = s->frame_lo, hi = s->frame_hi;
    if (!(hi.x > lo.x && hi.y > lo.y && isfinite(lo.x + lo.y + hi.x + hi.y))) return;
    const double band = frame_band(c);
    const double top = 0.5 * c->height - (hi.y - *cy) * *scale, bottom = 0.5 * c->height - (lo.y - *cy) * *scale;
    if (top >= band && bottom <= c->height - band) return; /* it fits as it is */
    *cy = 0.5 * (lo.y + hi.y);
}

void amph_render_world_to_px(const amph_render_config *c, const amph_scene *s, double x, double y, double *px,
                             double *py) {
    double cx, cy, k;
    camera_of(c, s, &cx, &cy, &k);
    *px = 0.5 * c->width + (x - cx) * k;
    *py = 0.5 * c->height - (y - cy) * k;
}

/* ---------------------------------------------------------------- colours and vertices */

static uint8_t u8(float f) {
    if (!(f > 0.0f)) return 0;
    if (f >= 1.0f) return 255;
    return (uint8_t)(f * 255.0f + 0.5f);
}

static c8 col(amph_rgba c) { return (c8){{u8(c.r), u8(c.g), u8(c.b), u8(c.a)}}; }
static c8 rgba8(float r, float g, float b, float a) { return (c8){{u8(r), u8(g), u8(b), u8(a)}}; }
static c8 with_alpha(c8 c, double a) {
    c.v[3] = u8((float)(a * c.v[3] / 255.0));
    return c;
}

// A scene's count n clamped to its capacity.
static int count_of(int n, int cap) { return n < 0 ? 0 : n > cap ? cap : n; }

// Keeps pixel coordinates well inside float range; far-away shapes are clipped anyway.
static float fpx(double v) { return (float)(v < -1e6 ? -1e6 : v > 1e6 ? 1e6 : v); }

static int grow(void **p, size_t *cap, size_t need, size_t elem) {
    if (need <= *cap) return 0;
    size_t c = *cap ? *cap : 4096;
    while (c < need) c *= 2;
    void *q = realloc(*p, c * elem);
    if (!q) return -1;
    *p = q;
    *cap = c;
    return 0;
}

static svtx *sv_alloc(amph_renderer *r, size_t n) {
    if (r->oom || grow((void **)&r->sv, &r->scap, r->sn + n, sizeof(svtx))) {
        r->oom = 1;
        return NULL;
    }
    svtx *v = r->sv + r->sn;
    r->sn += n;
    return v;
}

static svtx V(double x, double y, c8 c, float u, float v, float rr) {
    return (svtx){fpx(x), fpx(y), {c.v[0], c.v[1], c.v[2], c.v[3]}, u, v, rr};
}

static void tri(amph_renderer *r, svtx a, svtx b, svtx c) {
    svtx *v = sv_alloc(r, 3);
    if (!v) return;
    v[0] = a, v[1] = b, v[2] = c;
}

static void quad(amph_renderer *r, svtx a, svtx b, svtx c, svtx d) { // a b c d around
    svtx *v = sv_alloc(r, 6);
    if (!v) return;
    v[0] = a, v[1] = b, v[2] = c, v[3] = a, v[4] = c, v[5] = d;
}

/* ---------------------------------------------------------------- polygons */

static double cross3(p2 a, p2 b, p2 c) { return (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x); }

static int inside_tri(p2 p, p2 a, p2 b, p2 c) {
    // Strictly inside a positively oriented triangle.
    double d1 = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    double d2 = (c.x - b.x) * (p.y - b.y) - (c.y - b.y) * (p.x - b.x);
    double d3 = (a.x - c.x) * (p.y - c.y) - (a.y - c.y) * (p.x - c.x);
    return d1 > 0 && d2 > 0 && d3 > 0;
}

// Triangulates a positively oriented simple polygon by ear clipping into
// tris (3 indices each); returns the number of triangles. A polygon that is
// not simple ends with a fan over what is left.
static int ear_clip(const p2 *p, int n, int *idx, int *tris) {
    for (int i = 0; i < n; i++) idx[i] = i;
    int m = n, nt = 0;
    while (m > 3) {
        int found = 0;
        for (int i = 0; i < m; i++) {
            int ia = idx[(i + m - 1) % m], ib = idx[i], ic = idx[(i + 1) % m];
            double cr = cross3(p[ia], p[ib], p[ic]);
            if (cr < 0) continue; // reflex
            int ear = 1;
            if (cr > 0)
                for (int j = 0; j < m && ear; j++) {
                    int k = idx[j];
                    if (k != ia && k != ib && k != ic && inside_tri(p[k], p[ia], p[ib], p[ic])) ear = 0;
                }
            if (!ear) continue;
            if (cr > 0) {
                tris[3 * nt] = ia, tris[3 * nt + 1] = ib, tris[3 * nt + 2] = ic;
                nt++;
            }
            for (int j = i; j < m - 1; j++) idx[j] = idx[j + 1];
            m--;
            found = 1;
            break;
        }
        if (!found) break;
    }
    for (int i = 1; i + 1 < m; i++) {
        tris[3 * nt] = idx[0], tris[3 * nt + 1] = idx[i], tris[3 * nt + 2] = idx[i + 1];
        nt++;
    }
    return nt;
}

// Fills polygon p[0..n) (px). With edge coverage the fill is inset by half a
// pixel and a 1-px strip, coverage 1 inside to 0 outside, is laid around it,
// so the edge's 50 % coverage falls on the true outline.
static void fill_poly(amph_renderer *r, const p2 *in, int n, c8 c, int convex) {
    if (ensure_work(r, 0, (size_t)(n > 4 ? n : 4)) != 0) {
        r->oom = 1;
        return;
    }
    p2 *p = r->wp;
    int m = 0;
    for (int i = 0; i < n && (size_t)m < r->wcap; i++) {
        if (!isfinite(in[i].x) || !isfinite(in[i].y)) return;
        if (m > 0 && fabs(in[i].x - p[m - 1].x) < 1e-3 && fabs(in[i].y - p[m - 1].y) < 1e-3) continue;
        p[m++] = in[i];
    }
    while (m > 1 && fabs(p[0].x - p[m - 1].x) < 1e-3 && fabs(p[0].y - p[m - 1].y) < 1e-3) m--;
    if (m < 3 || c.v[3] == 0) return;
    double area = 0, x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int i = 0; i < m; i++) {
        p2 a = p[i], b = p[(i + 1) % m];
        area += a.x * b.y - b.x * a.y;
        x0 = fmin(x0, a.x), x1 = fmax(x1, a.x), y0 = fmin(y0, a.y), y1 = fmax(y1, a.y);
    }
    if (x1 < -2 || y1 < -2 || x0 > r->w + 2 || y0 > r->h + 2) return; // off screen
    if (area == 0) return;
    if (area < 0)
        for (int i = 0; i < m / 2; i++) {
            p2 t = p[i];
            p[i] = p[m - 1 - i];
            p[m - 1 - i] = t;
        }
    p2 *inner = r->winner, *outer = r->wouter;
    if (r->edge_aa) {
        for (int i = 0; i < m; i++) {
            p2 a = p[(i + m - 1) % m], b = p[i], d = p[(i + 1) % m];
            double ex = b.x - a.x, ey = b.y - a.y, fx = d.x - b.x, fy = d.y - b.y;
            double le = hypot(ex, ey), lf = hypot(fx, fy);
            // outward normals of the edges a->b and b->d (positive orientation)
            double n0x = ey / le, n0y = -ex / le, n1x = fy / lf, n1y = -fx / lf;
            double mx = n0x + n1x, my = n0y + n1y, ml = hypot(mx, my);
            if (ml < 1e-9) mx = n1x, my = n1y, ml = 1;
            mx /= ml, my /= ml;
            double k = mx * n1x + my * n1y; // cos of half the turn
            double sc = k > 0.25 ? 1.0 / k : 4.0; // miter, limited at sharp corners
            inner[i] = (p2){b.x - 0.5 * sc * mx, b.y - 0.5 * sc * my};
            outer[i] = (p2){b.x + 0.5 * sc * mx, b.y + 0.5 * sc * my};
        }
    } else {
        memcpy(inner, p, sizeof(p2) * (size_t)m);
    }
    if (convex) {
        for (int i = 1; i + 1 < m; i++)
            tri(r, V(inner[0].x, inner[0].y, c, 1, 0, 0), V(inner[i].x, inner[i].y, c, 1, 0, 0),
                V(inner[i + 1].x, inner[i + 1].y, c, 1, 0, 0));
    } else {
        int *tris = r->wtris;
        int nt = ear_clip(p, m, r->widx, tris);
        for (int t = 0; t < nt; t++) {
            p2 a = inner[tris[3 * t]], b = inner[tris[3 * t + 1]], d = inner[tris[3 * t + 2]];
            tri(r, V(a.x, a.y, c, 1, 0, 0), V(b.x, b.y, c, 1, 0, 0), V(d.x, d.y, c, 1, 0, 0));
        }
    }
    if (r->edge_aa)
        for (int i = 0; i < m; i++) {
            int j = (i + 1) % m;
            quad(r, V(inner[i].x, inner[i].y, c, 1, 0, 0), V(outer[i].x, outer[i].y, c, 0, 0, 0),
                 V(outer[j].x, outer[j].y, c, 0, 0, 0), V(inner[j].x, inner[j].y, c, 1, 0, 0));
        }
}

static void fill_rect(amph_renderer *r, double x0, double y0, double x1, double y1, c8 c) {
    // Clip to a margin around the image: the strip then stays off screen where the rectangle does.
    x0 = fmax(x0, -4.0), y0 = fmax(y0, -4.0), x1 = fmin(x1, r->w + 4.0), y1 = fmin(y1, r->h + 4.0);
    if (x1 <= x0 || y1 <= y0) return;
    p2 p[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    fill_poly(r, p, 4, c, 1);
}

/* ---------------------------------------------------------------- lines and discs */

// A polyline of half-width hw px through p[0..n), as quads whose vertices
// carry the signed distance from the centre line (shape.frag, z < 0). Joins
// are mitred up to a limit; sharper turns get butt ends. alpha (may be NULL)
// scales the colour's alpha per point.
static void polyline(amph_renderer *r, const p2 *p, int n, int closed, double hw, c8 c, const float *alpha) {
    if (n < 2 || c.v[3] == 0) return;
    const double e = hw + 1.0; // the quad reaches one pixel past the edge for the ramp
    int segs = closed ? n : n - 1;
    for (int s = 0; s < segs; s++) {
        int ia = s, ib = (s + 1) % n;
        p2 a = p[ia], b = p[ib];
        double dx = b.x - a.x, dy = b.y - a.y, l = hypot(dx, dy);
        if (l < 1e-9) continue;
        double nx = -dy / l, ny = dx / l;
        double off[2][2];
        for (int end = 0; end < 2; end++) {
            int has = closed || (end ? ib < n - 1 : ia > 0);
            double ox = nx, oy = ny;
            if (has) {
                p2 q = end ? p[(ib + 1) % n] : p[(ia + n - 1) % n];
                double qx = end ? q.x - b.x : a.x - q.x, qy = end ? q.y - b.y : a.y - q.y;
                double ql = hypot(qx, qy);
                if (ql > 1e-9) {
                    double mx = nx + -qy / ql, my = ny + qx / ql, ml = hypot(mx, my);
                    if (ml > 1e-9) {
                        mx /= ml, my /= ml;
                        double k = mx * nx + my * ny;
                        if (k > 0.5) ox = mx / k, oy = my / k; // miter up to 2x
                    }
                }
            }
            off[end][0] = ox * e, off[end][1] = oy * e;
        }
        c8 ca = c, cb = c;
        if (alpha) ca = with_alpha(c, alpha[ia]), cb = with_alpha(c, alpha[ib]);
        float rr = (float)-hw, fe = (float)e;
        quad(r, V(a.x + off[0][0], a.y + off[0][1], ca, fe, 0, rr), V(b.x + off[1][0], b.y + off[1][1], cb, fe, 0, rr),
             V(b.x - off[1][0], b.y - off[1][1], cb, -fe, 0, rr), V(a.x - off[0][0], a.y - off[0][1], ca, -fe, 0, rr));
    }
}

// Drops the points of an open polyline p[0..n) (and of a[0..n), a value per
// point, when not NULL) that lie within tol px of the chord joining their
// kept neighbours, in place; returns how many are left (the ends stay). A
// trail sampled every step has a point every fraction of a pixel, and each
// segment is a quad of its own: thinned to 0.2 px, the robot's scene has
// 40 % fewer vertices (tests/amph_bench_render prints the count).
static int thin_polyline(p2 *p, float *a, int n, double tol) {
    if (n <= 2) return n;
    int m = 1, from = 0; /* p[m - 1] is the last kept point, the original p[from] */
    p2 last = p[0];
    for (int i = 2; i <= n; i++) {
        /* can the chord last -> p[i] stand for the points between? (i == n: the end) */
        int ok = i < n && i - from < 32;
        if (ok) {
            const double dx = p[i].x - last.x, dy = p[i].y - last.y, l = hypot(dx, dy);
            for (int j = from + 1; j < i && ok; j++) {
                const double ex = p[j].x - last.x, ey = p[j].y - last.y;
                const double t = l > 1e-9 ? (ex * dx + ey * dy) / (l * l) : 0.0;
                const double d = t < 0.0 ? hypot(ex, ey) : t > 1.0 ? hypot(p[j].x - p[i].x, p[j].y - p[i].y)
                                                                   : fabs(ex * dy - ey * dx) / l;
                ok = d <= tol;
            }
        }
        if (!ok) { /* keep p[i - 1] */
            last = p[i - 1];
            from = i - 1;
            p[m] = p[i - 1];
            if (a) a[m] = a[i - 1];
            m++;
        }
    }
    return m;
}

static void line(amph_renderer *r, double x0, double y0, double x1, double y1, double hw, c8 c) {
    p2 p[2] = {{x0, y0}, {x1, y1}};
    polyline(r, p, 2, 0, hw, c, NULL);
}

// A disc of radius rad px: one quad, coverage from the distance to the centre.
static void disc(amph_renderer *r, double x, double y, double rad, c8 c) {
    if (!isfinite(x) || !isfinite(y) || !isfinite(rad) || c.v[3] == 0) return;
    if (rad < 0.5) rad = 0.5;
    double e = rad + 1.0;
    if (x + e < 0 || y + e < 0 || x - e > r->w || y - e > r->h) return;
    float fr = (float)rad, fe = (float)e;
    quad(r, V(x - e, y - e, c, -fe, -fe, fr), V(x + e, y - e, c, fe, -fe, fr), V(x + e, y + e, c, fe, fe, fr),
         V(x - e, y + e, c, -fe, fe, fr));
}

/* ---------------------------------------------------------------- text */

typedef struct text_ctx {
    amph_renderer *r;
    c8 c;
} text_ctx;

static void on_glyph(void *ctx, float x0, float y0, float x1, float y1, float u0, float v0, float u1, float v1) {
    text_ctx *t = ctx;
    amph_renderer *r = t->r;
    if (r->oom || grow((void **)&r->tv, &r->tcap, r->tn + 6, sizeof(tvtx))) {
        r->oom = 1;
        return;
    }
    tvtx *v = r->tv + r->tn;
    r->tn += 6;
    const uint8_t *c = t->c.v;
    tvtx a = {x0, y0, {c[0], c[1], c[2], c[3]}, u0, v0}, b = {x1, y0, {c[0], c[1], c[2], c[3]}, u1, v0};
    tvtx d = {x1, y1, {c[0], c[1], c[2], c[3]}, u1, v1}, e = {x0, y1, {c[0], c[1], c[2], c[3]}, u0, v1};
    v[0] = a, v[1] = b, v[2] = d, v[3] = a, v[4] = d, v[5] = e;
}

static double text(amph_renderer *r, int font, const char *s, double x, double y, c8 c) {
    text_ctx t = {r, c};
    return amph_text_layout(r->atlas, font, s, x, y, on_glyph, &t);
}

static double text_width(amph_renderer *r, int font, const char *s) {
    return amph_text_layout(r->atlas, font, s, 0, 0, NULL, NULL);
}

// A number with `prec` decimals (g = 0) or significant digits (g = 1); a
// leading '-' becomes the typographic minus U+2212.
static const char *num(char *buf, size_t n, int g, int prec, double v) {
    char tmp[40];
    snprintf(tmp, sizeof tmp, g ? "%.*g" : "%.*f", prec, v);
    if (tmp[0] == '-') snprintf(buf, n, "\xE2\x88\x92%s", tmp + 1);
    else snprintf(buf, n, "%s", tmp);
    return buf;
}

/* ---------------------------------------------------------------- scene parts */

static p2 to_px(const amph_renderer *r, amph_vec2 w) {
    return (p2){0.5 * r->w + (w.x - r->cx) * r->s, 0.5 * r->h - (w.y - r->cy) * r->s};
}
static double px_x(const amph_renderer *r, double x) { return 0.5 * r->w + (x - r->cx) * r->s; }
static double px_y(const amph_renderer *r, double y) { return 0.5 * r->h - (y - r->cy) * r->s; }

// The world box of a polygon's points; 1 when it has 4 points that make an
// axis-aligned rectangle (a pool drawn on the fast path).
static int axis_rect(const amph_scene_poly *pg, double *x0, double *y0, double *x1, double *y1) {
    int n = pg->n < 0 ? 0 : pg->n > pg->cap ? pg->cap : pg->n;
    *x0 = *y0 = INFINITY, *x1 = *y1 = -INFINITY;
    for (int k = 0; k < n; k++) {
        *x0 = fmin(*x0, pg->p[k].x), *x1 = fmax(*x1, pg->p[k].x);
        *y0 = fmin(*y0, pg->p[k].y), *y1 = fmax(*y1, pg->p[k].y);
    }
    if (n != 4) return 0;
    for (int k = 0; k < 4; k++) {
        amph_vec2 a = pg->p[k], b = pg->p[(k + 1) % 4];
        if (a.x != b.x && a.y != b.y) return 0;
        if ((a.x != *x0 && a.x != *x1) || (a.y != *y0 && a.y != *y1)) return 0;
    }
    return *x1 > *x0 && *y1 > *y0;
}

// 1 when the scene's water is one axis-aligned rectangle whose top is the
// waterline: it is then drawn with opaque, pixel-aligned rectangles.
static int one_pool(const amph_scene *s, double *wx0, double *wy0, double *wx1, double *wy1) {
    if (s->nwater != 1 || s->caps.water < 1) return 0;
    return axis_rect(&s->water_poly[0], wx0, wy0, wx1, wy1) && *wy1 == s->water_y;
}

// Pixel rectangle of the one pool, or 0 if there is none on screen.
static int water_rect(const amph_renderer *r, const amph_scene *s, double *x0, double *y0, double *x1, double *y1) {
    double wx0, wy0, wx1, wy1;
    if (isnan(s->water_y) || !one_pool(s, &wx0, &wy0, &wx1, &wy1)) return 0;
    *x0 = fmax(px_x(r, wx0), -4.0);
    *x1 = fmin(px_x(r, wx1), r->w + 4.0);
    *y0 = fmax(px_y(r, s->water_y), -4.0);
    *y1 = fmin(px_y(r, wy0), r->h + 4.0);
    return *x1 > *x0 && *y1 > *y0;
}

// Polygon pg in pixels into r->wp; its point count, or 0 when a point is not
// finite or it does not fit.
static int poly_px(amph_renderer *r, const amph_scene_poly *pg) {
    int n = pg->n < 0 ? 0 : pg->n > pg->cap ? pg->cap : pg->n;
    if (ensure_work(r, (size_t)n, (size_t)n) != 0) {
        r->oom = 1;
        return 0;
    }
    for (int k = 0; k < n; k++) {
        r->scratch[k] = to_px(r, pg->p[k]);
        if (!isfinite(r->scratch[k].x) || !isfinite(r->scratch[k].y)) return 0;
    }
    return n;
}

// An opaque rectangle with edges on whole pixels: the background pass draws
// without blending, which saves llvmpipe reading back half the screen.
static void solid_rect(amph_renderer *r, double x0, double y0, double x1, double y1, c8 c) {
    x0 = floor(fmax(x0, 0.0) + 0.5), y0 = floor(fmax(y0, 0.0) + 0.5);
    x1 = floor(fmin(x1, (double)r->w) + 0.5), y1 = floor(fmin(y1, (double)r->h) + 0.5);
    if (x1 <= x0 || y1 <= y0) return;
    c.v[3] = 255;
    quad(r, V(x0, y0, c, 1, 0, 0), V(x1, y0, c, 1, 0, 0), V(x1, y1, c, 1, 0, 0), V(x0, y1, c, 1, 0, 0));
}

// c over the sky, as an opaque colour.
static c8 over_sky(amph_rgba c, amph_rgba sky) {
    float a = c.a < 0 ? 0 : c.a > 1 ? 1 : c.a;
    return rgba8(c.r * a + sky.r * (1 - a), c.g * a + sky.g * (1 - a), c.b * a + sky.b * (1 - a), 1);
}

// Below the waterline, the ground colour; the one pool as an opaque
// rectangle. Any other water is drawn in the first blended pass
// (draw_water_back), where its edges can be anti-aliased.
static void draw_background(amph_renderer *r, const amph_scene *s) {
    if (isnan(s->water_y)) return;
    c8 ground = over_sky(s->ground, s->sky), water = over_sky(s->water, s->sky);
    double wy = px_y(r, s->water_y);
    double x0, y0, x1, y1, b[4];
    if (one_pool(s, &b[0], &b[1], &b[2], &b[3])) {
        if (water_rect(r, s, &x0, &y0, &x1, &y1)) {
            // ground left of, right of and below the water; the water itself
            solid_rect(r, 0, wy, x0, r->h, ground);
            solid_rect(r, x1, wy, r->w, r->h, ground);
            solid_rect(r, x0, y1, x1, r->h, ground);
            solid_rect(r, x0, y0, x1, y1, water);
        } else {
            solid_rect(r, 0, wy, r->w, r->h, ground);
        }
        return;
    }
    solid_rect(r, 0, wy, r->w, r->h, ground);
}

// Water that is not the one pool: each body of water, filled, over the ground.
static void draw_water_back(amph_renderer *r, const amph_scene *s) {
    double b[4];
    if (isnan(s->water_y) || one_pool(s, &b[0], &b[1], &b[2], &b[3])) return;
    c8 water = over_sky(s->water, s->sky);
    int nw = s->nwater < 0 ? 0 : s->nwater > s->caps.water ? s->caps.water : s->nwater;
    for (int i = 0; i < nw; i++) {
        int n = poly_px(r, &s->water_poly[i]);
        if (n >= 3) fill_poly(r, r->scratch, n, water, 0);
    }
}

// Grows the box of what is drawn below the waterline by [x0, x1] x [y0, y1] px.
static void submerged(amph_renderer *r, double x0, double y0, double x1, double y1) {
    if (y1 < r->wy) return;
    r->sub[0] = fmin(r->sub[0], x0), r->sub[1] = fmin(r->sub[1], y0);
    r->sub[2] = fmax(r->sub[2], x1), r->sub[3] = fmax(r->sub[3], y1);
}

// The water tint over what is submerged, and the waterline, on any water.
static void draw_water_front_any(amph_renderer *r, const amph_scene *s) {
    c8 w = col(s->water);
    c8 wl = rgba8(0.55f + 0.45f * s->water.r, 0.55f + 0.45f * s->water.g, 0.60f + 0.40f * s->water.b, 1.0f);
    int nw = s->nwater < 0 ? 0 : s->nwater > s->caps.water ? s->caps.water : s->nwater;
    for (int i = 0; i < nw; i++) {
        int n = poly_px(r, &s->water_poly[i]);
        if (n < 3) continue;
        if (r->cfg.water_overlay > 0) fill_poly(r, r->scratch, n, with_alpha(w, r->cfg.water_overlay), 0);
        double x0, y0, x1, y1;
        axis_rect(&s->water_poly[i], &x0, &y0, &x1, &y1);
        double py = px_y(r, s->water_y);
        line(r, px_x(r, x0), py, px_x(r, x1), py, 1.0 * r->ui, wl);
    }
}

static void draw_water_front(amph_renderer *r, const amph_scene *s) {
    double x0, y0, x1, y1, b[4];
    if (isnan(s->water_y)) return;
    if (!one_pool(s, &b[0], &b[1], &b[2], &b[3])) {
        draw_water_front_any(r, s);
        return;
    }
    if (!water_rect(r, s, &x0, &y0, &x1, &y1)) return;
    c8 w = col(s->water);
    if (r->cfg.water_overlay > 0) {
        // Over plain opaque water the tint changes nothing: tint only the box
        // of what is submerged (a little larger than the bodies).
        double t0 = x0, t1 = y0, t2 = x1, t3 = y1;
        if (s->water.a >= 1.0f) {
            t0 = fmax(t0, r->sub[0] - 2), t1 = fmax(t1, r->sub[1] - 2);
            t2 = fmin(t2, r->sub[2] + 2), t3 = fmin(t3, r->sub[3] + 2);
        }
        if (t2 > t0 && t3 > t1) fill_rect(r, t0, t1, t2, t3, with_alpha(w, r->cfg.water_overlay));
    }
    // the waterline: the water's colour lightened towards white
    c8 wl = rgba8(0.55f + 0.45f * s->water.r, 0.55f + 0.45f * s->water.g, 0.60f + 0.40f * s->water.b, 1.0f);
    line(r, x0, y0, x1, y0, 1.0 * r->ui, wl);
}

static void draw_trails(amph_renderer *r, const amph_scene *s) {
    int nt = s->ntrails < 0 ? 0 : s->ntrails > s->caps.trails ? s->caps.trails : s->ntrails;
    for (int t = 0; t < nt; t++) {
        const amph_scene_trail *tr = &s->trail[t];
        int n = tr->n < 0 ? 0 : tr->n > tr->cap ? tr->cap : tr->n;
        if (ensure_work(r, (size_t)n, 0) != 0) {
            r->oom = 1;
            return;
        }
        // Points closer than 3/4 px to the last kept one add nothing but joins.
        int m = 0;
        for (int i = 0; i < n; i++) {
            if (!isfinite(tr->p[i].x) || !isfinite(tr->p[i].y)) continue;
            p2 q = to_px(r, tr->p[i]);
            if (m > 0 && i < n - 1 && hypot(q.x - r->scratch[m - 1].x, q.y - r->scratch[m - 1].y) < 0.75) continue;
            r->scratch[m] = q;
            r->scratch_a[m] = (float)i;
            m++;
        }
        m = thin_polyline(r->scratch, r->scratch_a, m, 0.2);
        // older points fade: alpha from 0.15 (oldest) to 1 (newest)
        for (int i = 0; i < m; i++) r->scratch_a[i] = 0.15f + 0.85f * (n > 1 ? r->scratch_a[i] / (float)(n - 1) : 1.0f);
        for (int i = 0; i < m; i++)
            submerged(r, r->scratch[i].x - 2, r->scratch[i].y - 2, r->scratch[i].x + 2, r->scratch[i].y + 2);
        polyline(r, r->scratch, m, 0, 0.9 * r->ui, col(tr->color), r->scratch_a);
    }
}

// A list of polygons: the ground first, then the robot's parts.
static void draw_polys(amph_renderer *r, const amph_scene_poly *list, int count, int cap) {
    int np = count < 0 ? 0 : count > cap ? cap : count;
    for (int i = 0; i < np; i++) {
        const amph_scene_poly *pg = &list[i];
        int n = poly_px(r, pg);
        if (n == 0 && pg->n > 0) continue;
        const p2 *p = r->scratch;
        for (int k = 0; k < n; k++) submerged(r, p[k].x - 2, p[k].y - 2, p[k].x + 2, p[k].y + 2);
        fill_poly(r, p, n, col(pg->fill), pg->convex);
        if (pg->outline.a > 0) polyline(r, p, n, 1, 0.6 * r->ui, col(pg->outline), NULL);
    }
}

static void draw_bodies(amph_renderer *r, const amph_scene *s) {
    draw_polys(r, s->ground_poly, s->nground, s->caps.ground);
    draw_polys(r, s->poly, s->npolys, s->caps.polys);
    int nc = s->ncircles < 0 ? 0 : s->ncircles > s->caps.circles ? s->caps.circles : s->ncircles;
    for (int i = 0; i < nc; i++) {
        const amph_scene_circle *c = &s->circle[i];
        p2 q = to_px(r, c->c);
        double rp = c->r * r->s + 2;
        if (isfinite(q.x) && isfinite(q.y) && isfinite(rp)) submerged(r, q.x - rp, q.y - rp, q.x + rp, q.y + rp);
        disc(r, q.x, q.y, c->r * r->s, col(c->fill));
    }
}

// An arrow in px from (x, y) along (dx, dy): a shaft of half-width hw and a
// head at most `head` px long (and never more than 45 % of the arrow).
static void arrow_px(amph_renderer *r, double x, double y, double dx, double dy, double hw, double head, c8 c) {
    double l = hypot(dx, dy);
    if (!(l >= 1.0) || !isfinite(x) || !isfinite(y)) return;
    double ux = dx / l, uy = dy / l;
    double hl = fmin(head, 0.45 * l), hwid = 0.45 * hl;
    double bx = x + ux * (l - hl), by = y + uy * (l - hl);
    line(r, x, y, x + ux * (l - 0.7 * hl), y + uy * (l - 0.7 * hl), hw, c);
    p2 tip[3] = {{x + dx, y + dy}, {bx - uy * hwid, by + ux * hwid}, {bx + uy * hwid, by - ux * hwid}};
    fill_poly(r, tip, 3, c, 1);
}

// 1 for the kinds drawn force_gain_x times longer (horizontal drag, lift).
static int gained(int kind) { return kind == AMPH_ARROW_DRAG_X || kind == AMPH_ARROW_LIFT || kind == AMPH_ARROW_WAVES; }

static void draw_arrows(amph_renderer *r, const amph_scene *s) {
    int na = count_of(s->narrows, s->caps.arrows);
    for (int i = 0; i < na; i++) {
        const amph_scene_arrow *a = &s->arrow[i];
        if (!isfinite(a->f.x) || !isfinite(a->f.y) || !isfinite(a->at.x) || !isfinite(a->at.y)) continue;
        c8 c = col(a->color.a > 0 ? a->color : amph_arrow_color(a->kind));
        p2 t = to_px(r, a->at);
        double k = r->cfg.force_scale * r->s; // px per N
        /* horizontal forces (drag, lift) are a few mN against the buoyancy's
           tens: drawn force_gain_x times longer, as the scale bar says */
        double kx = gained(a->kind) ? k * r->cfg.force_gain_x : k;
        arrow_px(r, t.x, t.y, a->f.x * kx, -a->f.y * k, 1.1 * r->ui, 11.0 * r->ui, c);
    }
}

static const amph_rgba kVelocity = {1.0f, 1.0f, 1.0f, 1.0f};

// A velocity arrow: white on a dark edge, so that it shows on sky and water.
static void velocity_arrow(amph_renderer *r, double x, double y, double dx, double dy) {
    double tu = r->tu;
    arrow_px(r, x, y, dx, dy, 2.0 * tu, 13.0 * tu, rgba8(0.05f, 0.05f, 0.08f, 0.85f));
    arrow_px(r, x, y, dx, dy, 1.1 * tu, 11.0 * tu, col(kVelocity));
}

// 1 when foot f is in the water with a velocity that can be drawn.
static int foot_moves_in_water(const amph_scene_foot *f) {
    return f->wet && isfinite(f->at.x) && isfinite(f->at.y) && isfinite(f->v_rel.x) && isfinite(f->v_rel.y);
}

// Each wet foot's velocity through the water, AMPH_RENDER_VELOCITY_SPAN s of motion long.
static void draw_velocities(amph_renderer *r, const amph_scene *s) {
    int nf = count_of(s->nfeet, s->caps.feet);
    for (int i = 0; i < nf; i++) {
        const amph_scene_foot *f = &s->foot[i];
        if (!foot_moves_in_water(f)) continue;
        p2 t = to_px(r, f->at);
        const double k = AMPH_RENDER_VELOCITY_SPAN * r->s; // px per m/s
        velocity_arrow(r, t.x, t.y, f->v_rel.x * k, -f->v_rel.y * k);
    }
}

/* ---------------------------------------------------------------- layout */

typedef struct box { double x0, y0, x1, y1; } box;

// px of free frame kept around the panels, and between two of them.
static double margin(const amph_renderer *r) { return 12.0 * r->tu; }
static double spacing(const amph_renderer *r) { return 6.0 * r->tu; }

static int box_inside(const amph_renderer *r, box b) {
    return b.x1 > b.x0 && b.y1 > b.y0 && b.x0 >= 0.0 && b.y0 >= 0.0 && b.x1 <= r->w && b.y1 <= r->h;
}

static int boxes_meet(box a, const amph_render_box *b) {
    return a.x0 < b->x1 && b->x0 < a.x1 && a.y0 < b->y1 && b->y0 < a.y1;
}

// Index of the first box placed on its own that b overlaps, or -1.
static int blocker(const amph_renderer *r, box b) {
    for (int i = 0; i < r->nboxes; i++)
        if (r->boxes[i].parent < 0 && boxes_meet(b, &r->boxes[i])) return i;
    return -1;
}

// Records a box of the frame's layout: its index, or -1 when the list is full.
static int add_box(amph_renderer *r, int kind, int parent, box b) {
    if (r->nboxes >= AMPH_RENDER_MAX_BOXES) return -1;
    r->boxes[r->nboxes] = (amph_render_box){kind, parent, b.x0, b.y0, b.x1, b.y1};
    return r->nboxes++;
}

// Takes b for something placed on its own when it lies inside the frame and
// overlaps nothing placed before: its index, or -1.
static int claim(amph_renderer *r, int kind, box b) {
    if (!box_inside(r, b) || blocker(r, b) >= 0) return -1;
    return add_box(r, kind, -1, b);
}

// Places a w x h panel with its top-left corner at (x, y), moved down (dir >
// 0) or up (dir < 0) past each panel it would overlap: its index, or -1 when
// it leaves the frame first.
static int place(amph_renderer *r, int kind, double x, double y, double w, double h, int dir) {
    /* off the robot too, where there is room: where it was asked, else on
       the frame's other side; else where it was asked, as if the robot were
       not there */
    for (int pass = r->robot[2] >= r->robot[0] ? 0 : 2; pass < 3; pass++) {
        const double px = pass == 1 ? r->w - x - w : x;
        if (pass == 1 && fabs(px - x) < 1.0) continue;
        box b = {px, y, px + w, y + h};
        const box rb = {r->robot[0], r->robot[1], r->robot[2], r->robot[3]};
        for (int i = 0; i <= AMPH_RENDER_MAX_BOXES + 1; i++) {
            if (!box_inside(r, b)) break;
            int k = blocker(r, b);
            const int on_robot = pass < 2 && b.x0 < rb.x1 && rb.x0 < b.x1 && b.y0 < rb.y1 && rb.y0 < b.y1;
            if (k < 0 && !on_robot) return add_box(r, kind, -1, b);
            const double past0 = k >= 0 ? r->boxes[k].y0 : rb.y0, past1 = k >= 0 ? r->boxes[k].y1 : rb.y1;
            b.y0 = dir > 0 ? past1 + spacing(r) : past0 - spacing(r) - h;
            b.y1 = b.y0 + h;
        }
    }
    return -1;
}

/* The px box of the robot's parts (its polygons and circles), a little
   larger, for the panels to keep off: in a scene of the robot, which gives
   the box a camera keeps in view (amph_scene_fill). */
static void robot_box(amph_renderer *r, const amph_scene *s) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    r->robot[0] = 1, r->robot[2] = 0; /* none */
    /* only a scene of the robot (one that says what to keep in view) has
       parts that are the robot; a drawing of shapes has none */
    if (!(s->frame_hi.x > s->frame_lo.x && s->frame_hi.y > s->frame_lo.y)) return;
    const int np = count_of(s->npolys, s->caps.polys), nc = count_of(s->ncircles, s->caps.circles);
    for (int i = 0; i < np; i++)
        for (int k = 0; k < s->poly[i].n && k < s->poly[i].cap; k++) {
            p2 q = to_px(r, s->poly[i].p[k]);
            if (!isfinite(q.x) || !isfinite(q.y)) continue;
            x0 = fmin(x0, q.x), y0 = fmin(y0, q.y), x1 = fmax(x1, q.x), y1 = fmax(y1, q.y);
        }
    for (int i = 0; i < nc; i++) {
        p2 q = to_px(r, s->circle[i].c);
        const double rad = s->circle[i].r * r->s;
        if (!isfinite(q.x) || !isfinite(q.y) || !isfinite(rad)) continue;
        x0 = fmin(x0, q.x - rad), y0 = fmin(y0, q.y - rad), x1 = fmax(x1, q.x + rad), y1 = fmax(y1, q.y + rad);
    }
    if (!(x1 >= x0)) return;
    const double g = 4.0 * r->tu;
    r->robot[0] = x0 - g, r->robot[1] = y0 - g, r->robot[2] = x1 + g, r->robot[3] = y1 + g;
}

int amph_renderer_robot_box(const amph_renderer *r, double out[4]) {
    if (!(r->robot[2] >= r->robot[0])) return -1;
    memcpy(out, r->robot, sizeof r->robot);
    return 0;
}

static box box_at(const amph_renderer *r, int i) {
    const amph_render_box *b = &r->boxes[i];
    return (box){b->x0, b->y0, b->x1, b->y1};
}

// Draws s with its baseline starting at (x, y) inside panel `parent` and
// records its box; returns its advance.
static double panel_text(amph_renderer *r, int parent, int font, const char *s, double x, double y, c8 c) {
    double asc, desc, lh;
    amph_text_metrics(r->atlas, font, &asc, &desc, &lh);
    double w = text(r, font, s, x, y, c);
    if (w > 0) add_box(r, AMPH_BOX_TEXT, parent, (box){x, y - asc, x + w, y + desc});
    return w;
}

// s into buf, cut at a character and ended with "…" where it is wider than
// maxw px in font (nothing left when not even "…" fits).
static const char *fit_text(amph_renderer *r, int font, const char *s, double maxw, char *buf, size_t n) {
    snprintf(buf, n, "%s", s);
    if (n < 4 || text_width(r, font, buf) <= maxw) return buf;
    size_t len = strlen(buf);
    if (len > n - 4) len = n - 4;
    for (;;) {
        while (len > 0 && ((unsigned char)buf[len] & 0xC0) == 0x80) len--; // to a character's first byte
        memcpy(buf + len, "\xE2\x80\xA6", 4);
        if (text_width(r, font, buf) <= maxw) return buf;
        if (len == 0) break;
        len--;
    }
    buf[0] = '\0';
    return buf;
}

const char *amph_render_box_name(int kind) {
    static const char *const names[AMPH_BOX_KINDS] = {"hud", "chart", "legend", "scale bar", "forward", "speed marker",
                                                      "caption", "foot label", "mark label", "label", "text"};
    return kind >= 0 && kind < AMPH_BOX_KINDS ? names[kind] : "box";
}

const amph_render_box *amph_renderer_boxes(const amph_renderer *r, int *n) {
    *n = r->nboxes;
    return r->boxes;
}

/* ---------------------------------------------------------------- scene text */

// A name tag beside each foot ("front", "hind"), in its trail's colour: below
// it, else left, right or above it, wherever it overlaps nothing placed.
static void draw_foot_labels(amph_renderer *r, const amph_scene *s) {
    double tu = r->tu, asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_SMALL, &asc, &desc, &lh);
    int nf = count_of(s->nfeet, s->caps.feet);
    for (int i = 0; i < nf; i++) {
        const amph_scene_foot *f = &s->foot[i];
        char name[sizeof f->name + 1];
        memcpy(name, f->name, sizeof f->name), name[sizeof f->name] = '\0';
        if (!name[0] || !isfinite(f->lo.x) || !isfinite(f->lo.y) || !isfinite(f->hi.x) || !isfinite(f->hi.y)) continue;
        p2 a = to_px(r, f->lo), b = to_px(r, f->hi); // a: bottom left, b: top right
        double px = 4 * tu, py = 2 * tu, w = text_width(r, FONT_SMALL, name) + 2 * px, h = asc + desc + 2 * py;
        double cx = 0.5 * (a.x + b.x), cy = 0.5 * (a.y + b.y), g = 4 * tu;
        const box at[4] = {{cx - 0.5 * w, a.y + g, cx + 0.5 * w, a.y + g + h},
                           {a.x - g - w, cy - 0.5 * h, a.x - g, cy + 0.5 * h},
                           {b.x + g, cy - 0.5 * h, b.x + g + w, cy + 0.5 * h},
                           {cx - 0.5 * w, b.y - g - h, cx + 0.5 * w, b.y - g}};
        for (int k = 0; k < 4; k++) {
            if (claim(r, AMPH_BOX_FOOT_LABEL, at[k]) < 0) continue;
            fill_rect(r, at[k].x0, at[k].y0, at[k].x1, at[k].y1, rgba8(0.02f, 0.03f, 0.06f, 0.62f));
            amph_rgba c = f->color;
            c8 ink = rgba8(0.45f + 0.55f * c.r, 0.45f + 0.55f * c.g, 0.45f + 0.55f * c.b, 1);
            text(r, FONT_SMALL, name, at[k].x0 + px, at[k].y0 + py + asc, ink);
            break;
        }
    }
}

// The scene's own labels: above right of their point, else above left,
// wherever they overlap nothing placed.
static void draw_labels(amph_renderer *r, const amph_scene *s) {
    double asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_SMALL, &asc, &desc, &lh);
    int nl = count_of(s->nlabels, s->caps.labels);
    for (int i = 0; i < nl; i++) {
        const amph_scene_label *lb = &s->label[i];
        if (!isfinite(lb->at.x) || !isfinite(lb->at.y)) continue;
        char t[sizeof lb->text + 1];
        memcpy(t, lb->text, sizeof lb->text);
        t[sizeof lb->text] = '\0';
        p2 q = to_px(r, lb->at);
        double w = text_width(r, FONT_SMALL, t), y = q.y - 4 * r->ui;
        const double xs[2] = {q.x + 4 * r->ui, q.x - 4 * r->ui - w - 1};
        for (int k = 0; k < 2; k++) {
            if (claim(r, AMPH_BOX_LABEL, (box){xs[k], y - asc, xs[k] + w + 1, y + desc + 1}) < 0) continue;
            text(r, FONT_SMALL, t, xs[k] + 1, y + 1, rgba8(0, 0, 0, 0.55f * lb->color.a)); // shadow for legibility
            text(r, FONT_SMALL, t, xs[k], y, col(lb->color));
            break;
        }
    }
}

// The largest 1, 2 or 5 x 10^k not above v.
static double nice_floor(double v) {
    double e = pow(10.0, floor(log10(v)));
    double m = v / e;
    return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * e;
}
// The smallest 1, 2 or 5 x 10^k not below v.
static double nice_ceil(double v) {
    double e = pow(10.0, floor(log10(v)));
    double m = v / e;
    return (m <= 1 ? 1 : m <= 2 ? 2 : m <= 5 ? 5 : 10) * e;
}

// World x range (m) of the scene's water that the view shows; 0 when none.
static int marks_span(const amph_renderer *r, const amph_scene *s, double *x0, double *x1) {
    double lo = INFINITY, hi = -INFINITY, b[4];
    int nw = count_of(s->nwater, s->caps.water);
    for (int i = 0; i < nw; i++) {
        axis_rect(&s->water_poly[i], &b[0], &b[1], &b[2], &b[3]);
        lo = fmin(lo, b[0]), hi = fmax(hi, b[2]);
    }
    *x0 = fmax(lo, r->cx - 0.5 * r->w / r->s);
    *x1 = fmin(hi, r->cx + 0.5 * r->w / r->s);
    return isfinite(*x0) && isfinite(*x1) && *x1 > *x0;
}

// A distance mark's number: "150 mm", "0", "−50 mm".
static void mark_text(char *buf, size_t n, double x_m) {
    char v[48];
    double mm = round(x_m * 1e3);
    if (mm == 0.0) snprintf(buf, n, "0");
    else snprintf(buf, n, "%s mm", num(v, sizeof v, 0, 0, mm));
}

#define MARKS_FEET 8

// The feet's boxes in px, a little larger (at most MARKS_FEET): the marks keep off them.
static int feet_px(const amph_renderer *r, const amph_scene *s, box *out) {
    int n = 0, nf = count_of(s->nfeet, s->caps.feet);
    const double g = 3.0 * r->tu;
    for (int i = 0; i < nf && n < MARKS_FEET; i++) {
        p2 a = to_px(r, s->foot[i].lo), b = to_px(r, s->foot[i].hi);
        if (isfinite(a.x) && isfinite(a.y) && isfinite(b.x) && isfinite(b.y))
            out[n++] = (box){fmin(a.x, b.x) - g, fmin(a.y, b.y) - g, fmax(a.x, b.x) + g, fmax(a.y, b.y) + g};
    }
    return n;
}

// 1 when b meets something placed or one of the n boxes of feet.
static int marks_blocked(const amph_renderer *r, box b, const box *feet, int n) {
    for (int i = 0; i < n; i++)
        if (b.x0 < feet[i].x1 && feet[i].x0 < b.x1 && b.y0 < feet[i].y1 && feet[i].y0 < b.y1) return 1;
    return blocker(r, b) >= 0;
}

// Distance marks along the waterline, in world coordinates: a tick every
// 10 mm (more apart when that is under 5 px), a longer one with its number
// every 50 mm (more apart when the numbers would touch). Ticks and numbers
// that would meet a foot or something placed are left out.
static void draw_marks(amph_renderer *r, const amph_scene *s) {
    double a, b, tu = r->tu, asc, desc, lh;
    if (isnan(s->water_y) || !marks_span(r, s, &a, &b)) return;
    const double y = px_y(r, s->water_y);
    if (!(y > -20.0 && y < r->h + 20.0)) return;
    amph_text_metrics(r->atlas, FONT_SMALL, &asc, &desc, &lh);
    double tick = 0.010;
    while (tick * r->s < 5.0 * tu) tick = nice_ceil(tick * 1.01);
    char t[64];
    double wide = 0.0;
    for (int e = 0; e < 2; e++) mark_text(t, sizeof t, e ? b : a), wide = fmax(wide, text_width(r, FONT_SMALL, t));
    wide = fmax(wide, text_width(r, FONT_SMALL, "\xE2\x88\x92" "0000 mm"));
    double step = nice_ceil(5.0 * tick);
    while (step * r->s < wide + 12.0 * tu) step = nice_ceil(step * 1.01);
    const long k0 = lround(ceil(a / tick)), k1 = lround(floor(b / tick));
    if (k1 - k0 > 4096) return;
    c8 ink = rgba8(1, 1, 1, 0.85f), shadow = rgba8(0, 0, 0, 0.55f);
    box feet[MARKS_FEET];
    const int nfeet = feet_px(r, s, feet);
    for (long k = k0; k <= k1; k++) {
        const double xm = (double)k * tick, x = px_x(r, xm);
        const int major = fabs(xm / step - round(xm / step)) < 1e-6;
        const double len = (major ? 9.0 : 5.0) * tu;
        if (marks_blocked(r, (box){x - tu, y, x + tu, y + len}, feet, nfeet)) continue;
        line(r, x, y, x, y + len, (major ? 0.8 : 0.6) * tu, ink);
        if (!major) continue;
        mark_text(t, sizeof t, xm);
        double w = text_width(r, FONT_SMALL, t), ty = y + len + 2.0 * tu + asc;
        box lb = {x - 0.5 * w, ty - asc, x + 0.5 * w + 1, ty + desc + 1};
        if (marks_blocked(r, lb, feet, nfeet) || claim(r, AMPH_BOX_MARK_LABEL, lb) < 0) continue;
        text(r, FONT_SMALL, t, x - 0.5 * w + 1, ty + 1, shadow);
        text(r, FONT_SMALL, t, x - 0.5 * w, ty, ink);
    }
}

/* ---------------------------------------------------------------- panels */

// Each panel function measures its panel into *pw x *ph px and, when `at` is
// the index of its box (-1: measure only), draws it there.

static const float kPanel[4] = {0.02f, 0.03f, 0.06f, 0.62f}; // the dark panels' colour
static c8 panel_color(void) { return rgba8(kPanel[0], kPanel[1], kPanel[2], kPanel[3]); }

// The scale bar's text: its length, and the forces (and velocity) that length stands for.
static void scale_text(const amph_renderer *r, double len_m, char *buf, size_t n) {
    char a[32], b[32], c[32], v[48] = "";
    double mm = len_m * 1e3;
    snprintf(a, sizeof a, mm >= 1 ? "%.0f mm" : "%.2g mm", mm);
    snprintf(b, sizeof b, "%.3g", len_m / r->cfg.force_scale);
    snprintf(c, sizeof c, "%.3g", len_m / (r->cfg.force_scale * r->cfg.force_gain_x));
    if (r->cfg.show_rel_velocity) snprintf(v, sizeof v, ", velocity %.3g m/s", len_m / AMPH_RENDER_VELOCITY_SPAN);
    if (r->cfg.show_forces && r->cfg.force_gain_x != 1.0)
        snprintf(buf, n, "%s = %s N (horizontal %s N)%s", a, b, c, v);
    else if (r->cfg.show_forces)
        snprintf(buf, n, "%s = %s N%s", a, b, v);
    else
        snprintf(buf, n, "%s%s", a, v);
}

static void scale_panel(amph_renderer *r, int at, double *pw, double *ph) {
    double tu = r->tu, asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_SMALL, &asc, &desc, &lh);
    double len_m = nice_floor(0.18 * r->w / r->s); // about a fifth of the view
    double len = len_m * r->s;
    char full[160], buf[160];
    scale_text(r, len_m, full, sizeof full);
    fit_text(r, FONT_SMALL, full, r->w - 2 * margin(r) - 12 * tu, buf, sizeof buf);
    *pw = fmax(len, text_width(r, FONT_SMALL, buf)) + 12 * tu;
    *ph = 25 * tu + asc;
    if (at < 0) return;
    box bx = box_at(r, at);
    c8 ink = rgba8(0.05f, 0.05f, 0.08f, 1), halo = rgba8(1, 1, 1, 0.75f);
    double x0 = bx.x0 + 6 * tu, ty = bx.y0 + 6 * tu + asc, y = ty + 11 * tu;
    fill_rect(r, bx.x0, bx.y0, bx.x1, bx.y1, halo);
    fill_rect(r, x0, y - 2 * tu, x0 + len, y + 2 * tu, ink);
    fill_rect(r, x0, y - 7 * tu, x0 + 1.5 * tu, y + 2 * tu, ink);
    fill_rect(r, x0 + len - 1.5 * tu, y - 7 * tu, x0 + len, y + 2 * tu, ink);
    panel_text(r, at, FONT_SMALL, buf, x0, ty, ink);
}

static void hud_panel(amph_renderer *r, const amph_scene *s, int at, double *pw, double *ph) {
    double tu = r->tu, asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_HUD, &asc, &desc, &lh);
    const char *names[3] = {"t", "\xCF\x89", "v"}; // t, omega, v
    const char *units[3] = {"s", "rad/s", "BL/s"};
    char vals[3][64];
    num(vals[0], sizeof vals[0], 0, 3, s->time);
    /* a value that rounds to zero at the digits shown is 0, not -0 */
    num(vals[1], sizeof vals[1], 0, 1, fabs(s->omega) < 0.05 ? 0.0 : s->omega);
    num(vals[2], sizeof vals[2], 0, 3, fabs(s->speed_bl) < 5e-4 ? 0.0 : s->speed_bl);
    double wname = 0, wval = 0, wunit = 0;
    for (int i = 0; i < 3; i++) {
        wname = fmax(wname, text_width(r, FONT_HUD, names[i]));
        wval = fmax(wval, text_width(r, FONT_HUD, vals[i]));
        wunit = fmax(wunit, text_width(r, FONT_HUD, units[i]));
    }
    wval = fmax(wval, text_width(r, FONT_HUD, "\xE2\x88\x92" "000.000"));
    double pad = 9 * tu, gap = 8 * tu;
    *pw = pad * 2 + wname + gap + wval + gap * 0.6 + wunit;
    *ph = pad * 2 + lh * 3 - (lh - asc - desc);
    if (at < 0) return;
    box b = box_at(r, at);
    fill_rect(r, b.x0, b.y0, b.x1, b.y1, panel_color());
    c8 ink = rgba8(1, 1, 1, 1), dim = rgba8(0.75f, 0.82f, 0.90f, 1);
    for (int i = 0; i < 3; i++) {
        double by = b.y0 + pad + asc + lh * i;
        panel_text(r, at, FONT_HUD, names[i], b.x0 + pad, by, dim);
        double vx = b.x0 + pad + wname + gap + wval - text_width(r, FONT_HUD, vals[i]);
        panel_text(r, at, FONT_HUD, vals[i], vx, by, ink);
        panel_text(r, at, FONT_HUD, units[i], b.x0 + pad + wname + gap + wval + gap * 0.6, by, dim);
    }
}

// A series' legend text: its name, and its unit where it differs from the chart's.
static void legend_name(const amph_scene *s, int k, char *buf, size_t n) {
    const amph_scene_series *se = &s->series[k];
    char name[sizeof se->name + 1], unit[sizeof se->unit + 1], cu[sizeof s->chart_unit + 1];
    memcpy(name, se->name, sizeof se->name), name[sizeof se->name] = '\0';
    memcpy(unit, se->unit, sizeof se->unit), unit[sizeof se->unit] = '\0';
    memcpy(cu, s->chart_unit, sizeof s->chart_unit), cu[sizeof s->chart_unit] = '\0';
    if (!name[0]) snprintf(name, sizeof name, "series %d", k + 1);
    if (unit[0] && strcmp(unit, cu) != 0)
        snprintf(buf, n, "%s (%s)", name, unit);
    else
        snprintf(buf, n, "%s", name);
}

/// What the chart shows, worked out once a frame: its header, its time
/// window [t1 - span, t1] and its value range +-vmax with their labels.
typedef struct chart_plan {
    int ns;
    double t1, span, vmax, wlab;
    char head[192];
    char lab_hi[72], lab_lo[72];
} chart_plan;

static void chart_prepare(amph_renderer *r, const amph_scene *s, chart_plan *c) {
    c->ns = count_of(s->nseries, s->caps.series);
    // the title ("foot Fx (N), last 0.37 s")
    char title[128], t_s[sizeof s->chart_title + 1], u_s[sizeof s->chart_unit + 1];
    memcpy(t_s, s->chart_title, sizeof s->chart_title), t_s[sizeof s->chart_title] = '\0';
    memcpy(u_s, s->chart_unit, sizeof s->chart_unit), u_s[sizeof s->chart_unit] = '\0';
    if (t_s[0] && u_s[0])
        snprintf(title, sizeof title, "%s (%s), ", t_s, u_s);
    else if (t_s[0] || u_s[0])
        snprintf(title, sizeof title, "%s, ", t_s[0] ? t_s : u_s);
    else
        title[0] = '\0';
    // time window [t1 - span, t1]; with no span, the data's own range
    c->t1 = s->time, c->span = s->chart_span;
    if (!(c->span > 0)) {
        double lo = 1e300, hi = -1e300;
        for (int k = 0; k < c->ns; k++)
            for (int i = 0; i < s->series[k].n && i < s->series[k].cap; i++)
                lo = fmin(lo, s->series[k].t[i]), hi = fmax(hi, s->series[k].t[i]);
        c->span = hi > lo ? hi - lo : 1.0;
        c->t1 = hi > lo ? hi : c->t1;
    }
    snprintf(c->head, sizeof c->head, "%slast %.3g s", title, c->span);
    double t0 = c->t1 - c->span, vmax = 0;
    for (int k = 0; k < c->ns; k++)
        for (int i = 0; i < s->series[k].n && i < s->series[k].cap; i++)
            if (s->series[k].t[i] >= t0 && s->series[k].t[i] <= c->t1 && isfinite(s->series[k].v[i]))
                vmax = fmax(vmax, fabs(s->series[k].v[i]));
    c->vmax = nice_ceil(vmax > 0 ? vmax : 1e-3);
    char v[64];
    snprintf(c->lab_hi, sizeof c->lab_hi, "+%s", num(v, sizeof v, 1, 3, c->vmax));
    snprintf(c->lab_lo, sizeof c->lab_lo, "%s", num(v, sizeof v, 1, 3, -c->vmax));
    c->wlab = fmax(text_width(r, FONT_SMALL, c->lab_hi), text_width(r, FONT_SMALL, c->lab_lo));
}

// The chart's header in a panel w px wide at (x0, y0): the title, then each
// series' entry, wrapped onto more lines as they fill the width (each cut to
// fit a line). Returns its lines; draws it too when `at` is the panel's box.
static int chart_header(amph_renderer *r, const amph_scene *s, const chart_plan *c, double x0, double y0, double w,
                        int at) {
    double tu = r->tu, asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_SMALL, &asc, &desc, &lh);
    c8 ink = rgba8(0.85f, 0.90f, 0.95f, 1);
    // x from the panel's left edge, so that measuring and drawing wrap alike
    const double left = 8 * tu, right = w - 8 * tu;
    char name[64], fit[192];
    fit_text(r, FONT_SMALL, c->head, right - left, fit, sizeof fit);
    double x = left, by = y0 + 6 * tu + asc;
    x += (at >= 0 ? panel_text(r, at, FONT_SMALL, fit, x0 + x, by, ink) : text_width(r, FONT_SMALL, fit)) + 10 * tu;
    int lines = 1;
    for (int k = 0; k < c->ns; k++) {
        legend_name(s, k, name, sizeof name);
        fit_text(r, FONT_SMALL, name, right - left - 16 * tu, fit, sizeof fit);
        double tw = text_width(r, FONT_SMALL, fit);
        if (x + 16 * tu + tw > right && x > left) x = left, by += lh, lines++;
        if (at >= 0) {
            line(r, x0 + x, by - asc * 0.35, x0 + x + 12 * tu, by - asc * 0.35, 1.0 * tu, col(s->series[k].color));
            panel_text(r, at, FONT_SMALL, fit, x0 + x + 16 * tu, by, ink);
        }
        x += 16 * tu + tw + 10 * tu;
    }
    return lines;
}

// The chart's size: 30 % of the frame's width (at most 400 text units),
// widened for its longest header entry and room to plot, narrowed to `side`
// px (the room beside the HUD) when that is enough, never wider than the
// frame; 22 % of its height within 6 lines and 220 text units, plus a line
// for each more the header takes.
static void chart_size(amph_renderer *r, const amph_scene *s, const chart_plan *c, double side, double *pw,
                       double *ph) {
    double tu = r->tu, asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_SMALL, &asc, &desc, &lh);
    char name[64];
    double need = 16 * tu + text_width(r, FONT_SMALL, c->head);
    for (int k = 0; k < c->ns; k++) {
        legend_name(s, k, name, sizeof name);
        need = fmax(need, 32 * tu + text_width(r, FONT_SMALL, name));
    }
    need = fmax(need, 8 * lh + c->wlab + 20 * tu);
    const double most = r->w - 2 * margin(r);
    double w = fmin(fmax(fmin(0.30 * r->w, 400 * tu), need), most);
    if (w > side && side >= fmin(need, most)) w = side;
    int lines = chart_header(r, s, c, 0, 0, w, -1);
    *pw = w;
    *ph = fmin(fmax(0.22 * r->h, 6 * lh), 220 * tu) + (lines - 1) * lh;
}

static void chart_panel(amph_renderer *r, const amph_scene *s, const chart_plan *c, int at) {
    double tu = r->tu, asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_SMALL, &asc, &desc, &lh);
    box b = box_at(r, at);
    fill_rect(r, b.x0, b.y0, b.x1, b.y1, panel_color());
    int lines = chart_header(r, s, c, b.x0, b.y0, b.x1 - b.x0, at);
    // the plot, with room on the right for the longer value label and below for the lower one
    double px0 = b.x0 + 8 * tu, px1 = b.x1 - c->wlab - 12 * tu;
    double py0 = b.y0 + 10 * tu + lh * lines, py1 = b.y1 - fmax(8 * tu, 0.45 * asc + desc + 4 * tu);
    if (px1 <= px0 + 10 || py1 <= py0 + 10) return;
    const double t0 = c->t1 - c->span, vmax = c->vmax;
    double mid = 0.5 * (py0 + py1), half = 0.5 * (py1 - py0);
    c8 grid = rgba8(1, 1, 1, 0.22f), axis = rgba8(1, 1, 1, 0.55f), ink = rgba8(0.85f, 0.90f, 0.95f, 1);
    line(r, px0, py0, px1, py0, 0.5 * tu, grid);
    line(r, px0, py1, px1, py1, 0.5 * tu, grid);
    line(r, px0, mid, px1, mid, 0.6 * tu, axis);
    for (int k = 0; k < c->ns; k++) {
        const amph_scene_series *se = &s->series[k];
        int n = count_of(se->n, se->cap), m = 0;
        if (ensure_work(r, (size_t)n, 0) != 0) {
            r->oom = 1;
            return;
        }
        for (int i = 0; i < n; i++) {
            if (!(se->t[i] >= t0 && se->t[i] <= c->t1) || !isfinite(se->v[i])) continue;
            p2 q = {px0 + (se->t[i] - t0) / c->span * (px1 - px0), mid - se->v[i] / vmax * half};
            if (m > 0 && i < n - 1 && fabs(q.x - r->scratch[m - 1].x) < 0.5 && fabs(q.y - r->scratch[m - 1].y) < 0.5)
                continue;
            r->scratch[m++] = q;
        }
        m = thin_polyline(r->scratch, NULL, m, 0.2);
        polyline(r, r->scratch, m, 0, 0.8 * tu, col(se->color), NULL);
    }
    double tx = px1 + 5 * tu;
    panel_text(r, at, FONT_SMALL, c->lab_hi, tx, py0 + asc * 0.45, ink);
    panel_text(r, at, FONT_SMALL, "0", tx, mid + asc * 0.45, ink);
    panel_text(r, at, FONT_SMALL, c->lab_lo, tx, py1 + asc * 0.45, ink);
}

/// One line of the arrows' legend.
typedef struct legend_item {
    c8 color;
    int velocity; ///< 1: the feet's velocity arrow; 0: a force
    char name[64];
} legend_item;

#define LEGEND_MAX (AMPH_ARROW_KINDS + 2)

// The legend's lines: each kind of force the scene has arrows of (drawn in
// the first such arrow's colour), then the feet's velocity when it is drawn.
static int legend_items(const amph_renderer *r, const amph_scene *s, legend_item *it) {
    int n = 0, na = count_of(s->narrows, s->caps.arrows), nf = count_of(s->nfeet, s->caps.feet);
    for (int kind = 0; kind <= AMPH_ARROW_KINDS && r->cfg.show_forces; kind++) {
        int first = -1; // kind AMPH_ARROW_KINDS: any other
        for (int i = 0; i < na && first < 0; i++) {
            const int k = s->arrow[i].kind;
            if (k == kind || (kind == AMPH_ARROW_KINDS && (k < 0 || k >= kind))) first = i;
        }
        if (first < 0) continue;
        const amph_scene_arrow *a = &s->arrow[first];
        it[n].color = col(a->color.a > 0 ? a->color : amph_arrow_color(a->kind));
        it[n].velocity = 0;
        if (gained(kind) && r->cfg.force_gain_x != 1.0)
            snprintf(it[n].name, sizeof it[n].name, "%s (drawn \xC3\x97%.3g)", amph_arrow_name(kind),
                     r->cfg.force_gain_x);
        else
            snprintf(it[n].name, sizeof it[n].name, "%s", amph_arrow_name(kind));
        n++;
    }
    int moving = 0;
    for (int i = 0; i < nf; i++) moving |= foot_moves_in_water(&s->foot[i]);
    if (r->cfg.show_rel_velocity && moving) {
        it[n] = (legend_item){col(kVelocity), 1, ""};
        snprintf(it[n].name, sizeof it[n].name, "foot velocity in the water");
        n++;
    }
    return n;
}

static void legend_panel(amph_renderer *r, const legend_item *it, int n, int at, double *pw, double *ph) {
    double tu = r->tu, asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_SMALL, &asc, &desc, &lh);
    const char *title = "arrows on the feet";
    const double pad = 8 * tu, sw = 24 * tu, indent = sw + 8 * tu, most = r->w - 2 * margin(r) - 2 * pad;
    char fit[64];
    double w = text_width(r, FONT_SMALL, title);
    for (int i = 0; i < n; i++) w = fmax(w, indent + text_width(r, FONT_SMALL, it[i].name));
    *pw = 2 * pad + fmin(w, most);
    *ph = 2 * pad + lh * (n + 1) - (lh - asc - desc);
    if (at < 0) return;
    box b = box_at(r, at);
    fill_rect(r, b.x0, b.y0, b.x1, b.y1, panel_color());
    double x = b.x0 + pad, by = b.y0 + pad + asc;
    panel_text(r, at, FONT_SMALL, title, x, by, rgba8(0.75f, 0.82f, 0.90f, 1));
    for (int i = 0; i < n; i++) {
        by += lh;
        double ay = by - 0.35 * asc;
        if (it[i].velocity)
            velocity_arrow(r, x, ay, sw, 0);
        else
            arrow_px(r, x, ay, sw, 0, 1.1 * tu, 9 * tu, it[i].color);
        fit_text(r, FONT_SMALL, it[i].name, most - indent, fit, sizeof fit);
        panel_text(r, at, FONT_SMALL, fit, x + indent, by, rgba8(0.85f, 0.90f, 0.95f, 1));
    }
}

// 1 when the frame is of a clip played at a speed other than real time and says so.
static int speed_shown(const amph_renderer *r) {
    double v = r->cfg.clip_speed;
    return r->cfg.show_speed && isfinite(v) && v > 0.0 && fabs(v - 1.0) > 1e-9;
}

// "×0.25 slow motion", "×4 fast motion".
static void speed_text(const amph_renderer *r, char *buf, size_t n) {
    double v = r->cfg.clip_speed;
    snprintf(buf, n, "\xC3\x97%.3g %s", v, v < 1.0 ? "slow motion" : "fast motion");
}

// A one-line panel: text in the HUD's font, dark or light behind it.
static void line_panel(amph_renderer *r, const char *s, int light, c8 ink, int at, double *pw, double *ph) {
    double tu = r->tu, asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_HUD, &asc, &desc, &lh);
    const double px = 10 * tu, py = 6 * tu;
    char fit[320];
    fit_text(r, FONT_HUD, s, r->w - 2 * margin(r) - 2 * px, fit, sizeof fit);
    *pw = 2 * px + text_width(r, FONT_HUD, fit);
    *ph = 2 * py + asc + desc;
    if (at < 0) return;
    box b = box_at(r, at);
    fill_rect(r, b.x0, b.y0, b.x1, b.y1, light ? rgba8(1, 1, 1, 0.75f) : panel_color());
    panel_text(r, at, FONT_HUD, fit, b.x0 + px, b.y0 + py + asc, ink);
}

// "forward" and an arrow along +x, on a light panel.
static void forward_panel(amph_renderer *r, int at, double *pw, double *ph) {
    double tu = r->tu, asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_HUD, &asc, &desc, &lh);
    const char *word = "forward";
    const double px = 10 * tu, py = 5 * tu, gap = 8 * tu, len = 44 * tu, tw = text_width(r, FONT_HUD, word);
    *pw = 2 * px + tw + gap + len;
    *ph = 2 * py + asc + desc;
    if (at < 0) return;
    box b = box_at(r, at);
    c8 ink = rgba8(0.05f, 0.05f, 0.08f, 1);
    fill_rect(r, b.x0, b.y0, b.x1, b.y1, rgba8(1, 1, 1, 0.75f));
    double by = b.y0 + py + asc;
    panel_text(r, at, FONT_HUD, word, b.x0 + px, by, ink);
    arrow_px(r, b.x0 + px + tw + gap, by - 0.35 * asc, len, 0, 1.6 * tu, 12 * tu, ink);
}

/// Where each panel of a frame goes: an index into the frame's boxes, or -1.
typedef struct panels {
    int hud, scale, chart, speed, caption, legend, forward;
} panels;

// Places the caption at the bottom, centred; beside the scale bar when it
// is in the way and there is room, else above what is in the way.
static int place_caption(amph_renderer *r, double w, double h) {
    const double m = margin(r), y = r->h - m - h;
    box b = {0.5 * (r->w - w), y, 0.5 * (r->w + w), y + h};
    int k = blocker(r, b);
    if (k >= 0 && box_inside(r, b)) {
        double x = r->boxes[k].x1 + spacing(r);
        box side = {x, y, x + w, y + h};
        if (side.x1 <= r->w - m && blocker(r, side) < 0) return add_box(r, AMPH_BOX_CAPTION, -1, side);
    }
    return place(r, AMPH_BOX_CAPTION, b.x0, y, w, h, -1);
}

// Measures and places every panel the frame shows, most important first.
static void place_panels(amph_renderer *r, const amph_scene *s, const chart_plan *cp, const legend_item *it, int nit,
                         panels *p) {
    const double m = margin(r), W = r->w, H = r->h;
    double w, h;
    char buf[64];
    *p = (panels){-1, -1, -1, -1, -1, -1, -1};
    if (r->cfg.show_hud) {
        hud_panel(r, s, -1, &w, &h);
        p->hud = place(r, AMPH_BOX_HUD, m, m, w, h, 1);
        scale_panel(r, -1, &w, &h);
        p->scale = place(r, AMPH_BOX_SCALE, m, H - m - h, w, h, -1);
    }
    if (cp) {
        double side = W - 2 * m - (p->hud >= 0 ? r->boxes[p->hud].x1 - m + spacing(r) : 0.0);
        chart_size(r, s, cp, side, &w, &h);
        p->chart = place(r, AMPH_BOX_CHART, W - m - w, m, w, h, 1);
    }
    if (speed_shown(r)) {
        speed_text(r, buf, sizeof buf);
        line_panel(r, buf, 0, rgba8(1, 0.82f, 0.25f, 1), -1, &w, &h);
        p->speed = place(r, AMPH_BOX_SPEED, m, m, w, h, 1);
    }
    if (r->caption[0]) {
        line_panel(r, r->caption, 0, rgba8(1, 1, 1, 1), -1, &w, &h);
        p->caption = place_caption(r, w, h);
    }
    if (r->cfg.show_legend && nit > 0) {
        legend_panel(r, it, nit, -1, &w, &h);
        p->legend = place(r, AMPH_BOX_LEGEND, W - m - w, m, w, h, 1);
    }
    if (r->cfg.show_forward) {
        forward_panel(r, -1, &w, &h);
        p->forward = place(r, AMPH_BOX_FORWARD, 0.5 * (W - w), m, w, h, 1);
    }
}

// Draws the panels placed (the frame's second layer).
static void draw_panels(amph_renderer *r, const amph_scene *s, const chart_plan *cp, const legend_item *it, int nit,
                        const panels *p) {
    double w, h;
    char buf[64];
    if (p->hud >= 0) hud_panel(r, s, p->hud, &w, &h);
    if (p->scale >= 0) scale_panel(r, p->scale, &w, &h);
    if (p->chart >= 0) chart_panel(r, s, cp, p->chart);
    if (p->speed >= 0) {
        speed_text(r, buf, sizeof buf);
        line_panel(r, buf, 0, rgba8(1, 0.82f, 0.25f, 1), p->speed, &w, &h);
    }
    if (p->caption >= 0) line_panel(r, r->caption, 0, rgba8(1, 1, 1, 1), p->caption, &w, &h);
    if (p->legend >= 0) legend_panel(r, it, nit, p->legend, &w, &h);
    if (p->forward >= 0) forward_panel(r, p->forward, &w, &h);
}

/* ---------------------------------------------------------------- GL objects */

static const char *shader_source(const char *name) {
    for (int i = 0; i < amph_shader_count; i++)
        if (!strcmp(amph_shader_files[i].name, name)) return amph_shader_files[i].source;
    return NULL;
}

static GLuint compile(GLenum type, const char *name, amph_err *err) {
    const char *src = shader_source(name);
    if (!src) {
        amph_errf(err, "shader %s is not embedded in the program", name);
        return 0;
    }
    GLuint sh = glCreateShader(type);
    glShaderSource(sh, 1, &src, NULL);
    glCompileShader(sh);
    GLint ok = 0;
    glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[400] = "";
        glGetShaderInfoLog(sh, sizeof log, NULL, log);
        for (char *p = log; *p; p++)
            if (*p == '\n') *p = ' ';
        amph_errf(err, "compiling shader %s: %s", name, log);
        glDeleteShader(sh);
        return 0;
    }
    return sh;
}

static GLuint link(const char *vs_name, const char *fs_name, amph_err *err) {
    GLuint vs = compile(GL_VERTEX_SHADER, vs_name, err);
    if (!vs) return 0;
    GLuint fs = compile(GL_FRAGMENT_SHADER, fs_name, err);
    if (!fs) {
        glDeleteShader(vs);
        return 0;
    }
    GLuint p = glCreateProgram();
    glAttachShader(p, vs);
    glAttachShader(p, fs);
    glLinkProgram(p);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[400] = "";
        glGetProgramInfoLog(p, sizeof log, NULL, log);
        for (char *q = log; *q; q++)
            if (*q == '\n') *q = ' ';
        amph_errf(err, "linking shaders %s + %s: %s", vs_name, fs_name, log);
        glDeleteProgram(p);
        return 0;
    }
    return p;
}

/* An RGBA8 texture of w x h that texelFetch reads as it is. */
static GLuint make_target_texture(int w, int h) {
    GLuint t;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, w, h);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glBindTexture(GL_TEXTURE_2D, 0);
    return t;
}

static int make_framebuffer(amph_renderer *r, amph_err *err) {
    /* the finished frame lives in a texture, so that the YUV pass can read it */
    glGenFramebuffers(1, &r->fbo);
    r->tex = make_target_texture(r->w, r->h);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, r->tex, 0);
    GLenum st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (st != GL_FRAMEBUFFER_COMPLETE)
        return amph_errf(err, "framebuffer %dx%d: %s (0x%04X)", r->w, r->h, amph_gl_error_name(st), st);
    if (r->samples > 1) {
        glGenFramebuffers(1, &r->fbo_ms);
        glGenRenderbuffers(1, &r->rb_ms);
        glBindRenderbuffer(GL_RENDERBUFFER, r->rb_ms);
        glRenderbufferStorageMultisample(GL_RENDERBUFFER, r->samples, GL_RGBA8, r->w, r->h);
        glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_ms);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, r->rb_ms);
        st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
        if (st != GL_FRAMEBUFFER_COMPLETE)
            return amph_errf(err, "%dx MSAA framebuffer %dx%d: %s (0x%04X)", r->samples, r->w, r->h,
                             amph_gl_error_name(st), st);
    }
    return amph_gl_check(err, "making the framebuffer");
}

static void attrib(GLuint index, GLint n, GLenum type, GLboolean norm, GLsizei stride, size_t off) {
    glEnableVertexAttribArray(index);
    glVertexAttribPointer(index, n, type, norm, stride, (const void *)off);
}

void amph_renderer_close(amph_renderer *r) {
    if (!r) return;
    amph_gl_ensure_current(r->gl, NULL); // GL objects are deleted in their context
    if (r->prog_shape) glDeleteProgram(r->prog_shape);
    if (r->prog_text) glDeleteProgram(r->prog_text);
    if (r->prog_yuv) glDeleteProgram(r->prog_yuv);
    GLuint vaos[3] = {r->vao_shape, r->vao_text, r->vao_yuv}, bufs[2] = {r->vbo_shape, r->vbo_text};
    glDeleteVertexArrays(3, vaos);
    glDeleteBuffers(2, bufs);
    GLuint texs[3] = {r->atlas_tex, r->tex, r->tex_yuv};
    glDeleteTextures(3, texs);
    GLuint fbos[3] = {r->fbo, r->fbo_ms, r->fbo_yuv};
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(3, fbos);
    glDeleteRenderbuffers(1, &r->rb_ms);
    glGetError(); // names of 0 are ignored; nothing here is worth reporting
    amph_text_atlas_close(r->atlas);
    free(r->sv);
    free(r->tv);
    free(r->scratch);
    free(r->scratch_a);
    free(r->wp);
    free(r->winner);
    free(r->wouter);
    free(r->widx);
    free(r->wtris);
    free(r);
}

// Pixel sizes of the HUD's and the small text for a w x h frame: 17 and 13 px
// at 720 px on the smaller side, in proportion above that, and never under
// 14 and 11 px from 360 px up (in proportion below: a tiny frame keeps tiny
// text).
static void font_sizes(int w, int h, int sizes[2]) {
    const double side = w < h ? w : h, ui = side / 720.0, low = fmin(1.0, side / 360.0);
    sizes[0] = (int)lround(fmin(fmax(fmax(17.0 * ui, 14.0 * low), 5.0), 96.0));
    sizes[1] = (int)lround(fmin(fmax(fmax(13.0 * ui, 11.0 * low), 4.0), 72.0));
}

// The stroke scale (the smaller side / 720) and the text unit (small text / 13 px).
static void set_text_scale(amph_renderer *r) {
    int sizes[2];
    font_sizes(r->w, r->h, sizes);
    r->ui = (r->w < r->h ? r->w : r->h) / 720.0;
    r->tu = sizes[1] / 13.0;
}

int amph_renderer_open(amph_renderer **out, amph_gl *gl, const amph_render_config *cfg, amph_err *err) {
    *out = NULL;
    if (amph_render_config_check(cfg, err)) return -1;
    int samples = cfg->aa >= 4 ? cfg->aa : 0;
    if (amph_gl_check_size(gl, cfg->width, cfg->height, samples, err)) return -1;
    amph_renderer *r = calloc(1, sizeof *r);
    if (!r) return amph_errf(err, "renderer: out of memory");
    r->gl = gl;
    r->cfg = *cfg;
    snprintf(r->font_path, sizeof r->font_path, "%s", cfg->font_path ? cfg->font_path : AMPH_FONT_DEFAULT);
    r->cfg.font_path = r->font_path;
    r->w = cfg->width;
    r->h = cfg->height;
    r->samples = samples;
    r->edge_aa = cfg->aa == 1;
    set_text_scale(r);
    snprintf(r->caption, sizeof r->caption, "%s", cfg->caption ? cfg->caption : "");
    r->cfg.caption = r->caption;
    if (amph_gl_ensure_current(gl, err)) {
        free(r);
        return -1;
    }
    glGetError(); // start clean: errors from before are not ours
    int sizes[2];
    font_sizes(cfg->width, cfg->height, sizes);
    if (amph_text_atlas_open(&r->atlas, r->font_path, sizes, 2, err)) goto fail;
    if (!(r->prog_shape = link("shape.vert", "shape.frag", err))) goto fail;
    if (!(r->prog_text = link("text.vert", "text.frag", err))) goto fail;
    r->u_shape_px = glGetUniformLocation(r->prog_shape, "u_px_to_ndc");
    r->u_shape_feather = glGetUniformLocation(r->prog_shape, "u_feather");
    r->u_text_px = glGetUniformLocation(r->prog_text, "u_px_to_ndc");
    r->u_text_atlas = glGetUniformLocation(r->prog_text, "u_atlas");

    glGenVertexArrays(1, &r->vao_shape);
    glGenBuffers(1, &r->vbo_shape);
    glBindVertexArray(r->vao_shape);
    glBindBuffer(GL_ARRAY_BUFFER, r->vbo_shape);
    attrib(0, 2, GL_FLOAT, GL_FALSE, sizeof(svtx), offsetof(svtx, x));
    attrib(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(svtx), offsetof(svtx, c));
    attrib(2, 3, GL_FLOAT, GL_FALSE, sizeof(svtx), offsetof(svtx, u));
    glGenVertexArrays(1, &r->vao_text);
    glGenBuffers(1, &r->vbo_text);
    glBindVertexArray(r->vao_text);
    glBindBuffer(GL_ARRAY_BUFFER, r->vbo_text);
    attrib(0, 2, GL_FLOAT, GL_FALSE, sizeof(tvtx), offsetof(tvtx, x));
    attrib(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(tvtx), offsetof(tvtx, c));
    attrib(2, 2, GL_FLOAT, GL_FALSE, sizeof(tvtx), offsetof(tvtx, u));
    glBindVertexArray(0);

    int aw, ah;
    const unsigned char *apix = amph_text_atlas_pixels(r->atlas, &aw, &ah);
    glGenTextures(1, &r->atlas_tex);
    glBindTexture(GL_TEXTURE_2D, r->atlas_tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, aw, ah, 0, GL_RED, GL_UNSIGNED_BYTE, apix);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    if (amph_gl_check(err, "making buffers and the glyph texture")) goto fail;
    if (make_framebuffer(r, err)) goto fail;
    *out = r;
    return 0;
fail:
    amph_renderer_close(r);
    return -1;
}

int amph_renderer_configure(amph_renderer *r, const amph_render_config *cfg, amph_err *err) {
    if (amph_render_config_check(cfg, err)) return -1;
    const char *font = cfg->font_path ? cfg->font_path : AMPH_FONT_DEFAULT;
    if (cfg->width != r->w || cfg->height != r->h || cfg->aa != r->cfg.aa || cfg->platform != r->cfg.platform ||
        strcmp(font, r->font_path) != 0)
        return amph_errf(err, "size, aa, platform and font are fixed for a renderer: open a new one for %dx%d aa %d",
                         cfg->width, cfg->height, cfg->aa);
    r->cfg = *cfg;
    r->cfg.font_path = r->font_path;
    snprintf(r->caption, sizeof r->caption, "%s", cfg->caption ? cfg->caption : "");
    r->cfg.caption = r->caption;
    return 0;
}

const amph_render_config *amph_renderer_config(const amph_renderer *r) { return &r->cfg; }

size_t amph_renderer_vertex_count(const amph_renderer *r) { return r->last_vertices; }

/* ---------------------------------------------------------------- frame */

// Copies n bytes into a vertex buffer whose storage only grows. A buffer of a
// new size each frame costs llvmpipe a fresh allocation each frame (mmap and
// page faults beyond glibc's threshold): up to 5x the time of the draw call.
static void upload(GLuint vbo, size_t *cap, const void *data, size_t n) {
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    if (n > *cap) {
        size_t c = *cap ? *cap : 256 * 1024;
        while (c < n) c *= 2;
        glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)c, NULL, GL_DYNAMIC_DRAW);
        *cap = c;
    }
    if (n) glBufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)n, data);
}

// Draws vertices [first, end) as triangles in batches of at most DRAW_BATCH.
// llvmpipe allocates and frees a buffer for the shaded vertices of each draw
// call (about 100 bytes a vertex); kept below glibc's mmap threshold (128 kB)
// it is reused from the heap instead of being mapped and faulted in anew.
#define DRAW_BATCH 1020
static void draw_triangles(size_t first, size_t end) {
    for (size_t i = first; i < end; i += DRAW_BATCH) {
        size_t n = end - i < DRAW_BATCH ? end - i : DRAW_BATCH;
        glDrawArrays(GL_TRIANGLES, (GLint)i, (GLsizei)n);
    }
}

int amph_renderer_draw(amph_renderer *r, const amph_scene *s, amph_err *err) {
    if (amph_gl_ensure_current(r->gl, err)) return -1;
    r->sn = r->tn = 0;
    r->oom = 0;
    camera_of(&r->cfg, s, &r->cx, &r->cy, &r->s);
    r->wy = px_y(r, s->water_y);
    r->sub[0] = r->sub[1] = 1e300, r->sub[2] = r->sub[3] = -1e300;
    // The panels are measured and placed first, so that the scene's texts
    // can keep clear of them.
    r->nboxes = 0;
    robot_box(r, s);
    chart_plan cp;
    const int chart = r->cfg.show_chart && r->cfg.show_hud && s->nseries > 0;
    if (chart) chart_prepare(r, s, &cp);
    legend_item items[LEGEND_MAX];
    const int nit = r->cfg.show_legend ? legend_items(r, s, items) : 0;
    panels pl;
    place_panels(r, s, chart ? &cp : NULL, items, nit, &pl);
    // An opaque background without blending, then two layers, each shapes then
    // text: the scene with its labels, then the panels.
    draw_background(r, s);
    size_t s_bg = r->sn;
    draw_water_back(r, s);
    if (r->cfg.show_trail) draw_trails(r, s);
    draw_bodies(r, s);
    draw_water_front(r, s);
    if (r->cfg.show_forces) draw_arrows(r, s);
    if (r->cfg.show_rel_velocity) draw_velocities(r, s);
    if (r->cfg.show_labels) draw_foot_labels(r, s);
    draw_labels(r, s);
    if (r->cfg.show_marks) draw_marks(r, s);
    size_t s_scene = r->sn, t_scene = r->tn;
    draw_panels(r, s, chart ? &cp : NULL, items, nit, &pl);
    if (r->oom) return amph_errf(err, "renderer: out of memory for %zu vertices", r->sn + r->tn);
    r->last_vertices = r->sn + r->tn;

    glBindFramebuffer(GL_FRAMEBUFFER, r->samples > 1 ? r->fbo_ms : r->fbo);
    glViewport(0, 0, r->w, r->h);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DITHER);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glClearColor(s->sky.r, s->sky.g, s->sky.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);

    upload(r->vbo_shape, &r->vbo_shape_bytes, r->sv, r->sn * sizeof(svtx));
    upload(r->vbo_text, &r->vbo_text_bytes, r->tv, r->tn * sizeof(tvtx));
    const float px2ndc[2] = {2.0f / (float)r->w, 2.0f / (float)r->h};

    if (s_bg > 0) {
        glDisable(GL_BLEND);
        glUseProgram(r->prog_shape);
        glUniform2fv(r->u_shape_px, 1, px2ndc);
        glUniform1f(r->u_shape_feather, 1.0f);
        glBindVertexArray(r->vao_shape);
        draw_triangles(0, s_bg);
        glEnable(GL_BLEND);
    }
    size_t sr[2][2] = {{s_bg, s_scene}, {s_scene, r->sn}}, tr[2][2] = {{0, t_scene}, {t_scene, r->tn}};
    for (int layer = 0; layer < 2; layer++) {
        if (sr[layer][1] > sr[layer][0]) {
            glUseProgram(r->prog_shape);
            glUniform2fv(r->u_shape_px, 1, px2ndc);
            glUniform1f(r->u_shape_feather, r->cfg.aa == 0 ? 1e-3f : 1.0f);
            glBindVertexArray(r->vao_shape);
            draw_triangles(sr[layer][0], sr[layer][1]);
        }
        if (tr[layer][1] > tr[layer][0]) {
            glUseProgram(r->prog_text);
            glUniform2fv(r->u_text_px, 1, px2ndc);
            glUniform1i(r->u_text_atlas, 0);
            glActiveTexture(GL_TEXTURE0);
            glBindTexture(GL_TEXTURE_2D, r->atlas_tex);
            glBindVertexArray(r->vao_text);
            draw_triangles(tr[layer][0], tr[layer][1]);
        }
    }
    glBindVertexArray(0);
    if (r->samples > 1) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo_ms);
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, r->fbo);
        glBlitFramebuffer(0, 0, r->w, r->h, 0, 0, r->w, r->h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    }
    return amph_gl_check(err, "drawing the scene");
}

int amph_renderer_read_rgba(amph_renderer *r, uint8_t *dst, size_t stride, amph_err *err) {
    if (stride % 4 || stride < (size_t)r->w * 4)
        return amph_errf(err, "read-back stride %zu: must be a multiple of 4 and at least %d", stride, r->w * 4);
    if (amph_gl_ensure_current(r->gl, err)) return -1;
    // The projection puts pixel row 0 (the top of the image) at GL's row 0, so
    // GL's bottom-up read-back comes out top row first: no flip needed.
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glPixelStorei(GL_PACK_ROW_LENGTH, (GLint)(stride / 4));
    glReadPixels(0, 0, r->w, r->h, GL_RGBA, GL_UNSIGNED_BYTE, dst);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    return amph_gl_check(err, "reading the frame back (glReadPixels)");
}

int amph_renderer_yuv420_ok(const amph_renderer *r) { return r->w % 8 == 0 && r->h % 4 == 0; }

int amph_renderer_software(const amph_renderer *r) { return amph_gl_get_info(r->gl)->software; }

/* The YUV pass's program, empty vertex array and W/4 x 3H/2 target. */
static int make_yuv_pass(amph_renderer *r, amph_err *err) {
    if (!(r->prog_yuv = link("yuv.vert", "yuv.frag", err))) return -1;
    r->u_yuv_frame = glGetUniformLocation(r->prog_yuv, "u_frame");
    r->u_yuv_size = glGetUniformLocation(r->prog_yuv, "u_size");
    glGenVertexArrays(1, &r->vao_yuv);
    r->tex_yuv = make_target_texture(r->w / 4, r->h * 3 / 2);
    glGenFramebuffers(1, &r->fbo_yuv);
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_yuv);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, r->tex_yuv, 0);
    GLenum st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (st != GL_FRAMEBUFFER_COMPLETE)
        return amph_errf(err, "YUV framebuffer %dx%d: %s (0x%04X)", r->w / 4, r->h * 3 / 2, amph_gl_error_name(st),
                         st);
    return amph_gl_check(err, "making the YUV pass");
}

int amph_renderer_read_yuv420(amph_renderer *r, uint8_t *dst, amph_err *err) {
    if (!amph_renderer_yuv420_ok(r))
        return amph_errf(err, "YUV read-back of %dx%d: needs a width that is a multiple of 8 and a height of 4",
                         r->w, r->h);
    if (amph_gl_ensure_current(r->gl, err)) return -1;
    if (!r->prog_yuv && make_yuv_pass(r, err)) return -1;
    const int tw = r->w / 4, th = r->h * 3 / 2;
    glBindFramebuffer(GL_FRAMEBUFFER, r->fbo_yuv);
    glViewport(0, 0, tw, th);
    glDisable(GL_BLEND);
    glUseProgram(r->prog_yuv);
    glUniform1i(r->u_yuv_frame, 0);
    glUniform2i(r->u_yuv_size, r->w, r->h);
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, r->tex);
    glBindVertexArray(r->vao_yuv);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    glBindTexture(GL_TEXTURE_2D, 0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    glReadPixels(0, 0, tw, th, GL_RGBA, GL_UNSIGNED_BYTE, dst);
    glEnable(GL_BLEND);
    return amph_gl_check(err, "converting the frame to YUV and reading it back");
}
