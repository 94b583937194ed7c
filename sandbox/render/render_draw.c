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
    double ui; ///< interface scale: height / 720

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
    double sub[4]; ///< px box (x0, y0, x1, y1) of what is drawn below the waterline
    // Work arrays sized to the largest scene drawn so far (grown, never shrunk):
    // polylines (trails, chart) and polygon tessellation.
    p2 *scratch;
    float *scratch_a;
    size_t scratch_cap;
    p2 *wp, *winner, *wouter;
    int *widx, *wtris;
    size_t wcap; ///< points a polygon may have here (the arrays hold wcap + 4)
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
    return 0;
}

double amph_render_frame_dt(const amph_render_config *c) { return c->record_speed / (double)c->fps; }

static void camera_of(const amph_render_config *c, const amph_scene *s, double *cx, double *cy, double *scale) {
    *cx = c->camera_x;
    *cy = c->camera_y;
    if (c->camera_follow && isfinite(s->focus.x) && isfinite(s->focus.y)) {
        *cx = s->focus.x;
        *cy = s->focus.y;
    }
    *scale = (double)c->width / c->camera_width;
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

static void draw_arrows(amph_renderer *r, const amph_scene *s) {
    int na = s->narrows < 0 ? 0 : s->narrows > s->caps.arrows ? s->caps.arrows : s->narrows;
    for (int i = 0; i < na; i++) {
        const amph_scene_arrow *a = &s->arrow[i];
        if (!isfinite(a->f.x) || !isfinite(a->f.y) || !isfinite(a->at.x) || !isfinite(a->at.y)) continue;
        c8 c = col(a->color.a > 0 ? a->color : amph_arrow_color(a->kind));
        p2 t = to_px(r, a->at);
        double k = r->cfg.force_scale * r->s; // px per N
        /* horizontal forces (drag, lift) are a few mN against the buoyancy's
           tens: drawn force_gain_x times longer, as the scale bar says */
        double kx = a->kind == AMPH_ARROW_DRAG_X || a->kind == AMPH_ARROW_LIFT ? k * r->cfg.force_gain_x : k;
        double dx = a->f.x * kx, dy = -a->f.y * k, l = hypot(dx, dy);
        if (l < 1.0) continue;
        double ux = dx / l, uy = dy / l;
        double hl = fmin(11.0 * r->ui, 0.45 * l), hw = 0.45 * hl;
        double bx = t.x + ux * (l - hl), by = t.y + uy * (l - hl);
        line(r, t.x, t.y, t.x + ux * (l - 0.7 * hl), t.y + uy * (l - 0.7 * hl), 1.1 * r->ui, c);
        p2 head[3] = {{t.x + dx, t.y + dy}, {bx - uy * hw, by + ux * hw}, {bx + uy * hw, by - ux * hw}};
        fill_poly(r, head, 3, c, 1);
    }
}

static void draw_labels(amph_renderer *r, const amph_scene *s) {
    int nl = s->nlabels < 0 ? 0 : s->nlabels > s->caps.labels ? s->caps.labels : s->nlabels;
    for (int i = 0; i < nl; i++) {
        const amph_scene_label *lb = &s->label[i];
        if (!isfinite(lb->at.x) || !isfinite(lb->at.y)) continue;
        char t[sizeof lb->text + 1];
        memcpy(t, lb->text, sizeof lb->text);
        t[sizeof lb->text] = '\0';
        p2 q = to_px(r, lb->at);
        double x = q.x + 4 * r->ui, y = q.y - 4 * r->ui;
        text(r, FONT_SMALL, t, x + 1, y + 1, rgba8(0, 0, 0, 0.55f * lb->color.a)); // shadow for legibility
        text(r, FONT_SMALL, t, x, y, col(lb->color));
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

static void draw_scale_bar(amph_renderer *r) {
    double ui = r->ui;
    double len_m = nice_floor(0.18 * r->w / r->s); // about a fifth of the view
    double len = len_m * r->s;
    double x0 = 16 * ui, y = r->h - 18 * ui;
    c8 ink = rgba8(0.05f, 0.05f, 0.08f, 1), halo = rgba8(1, 1, 1, 0.75f);
    char buf[128], a[32], b[32], c[32];
    double mm = len_m * 1e3;
    snprintf(a, sizeof a, mm >= 1 ? "%.0f mm" : "%.2g mm", mm);
    if (r->cfg.show_forces && r->cfg.force_gain_x != 1.0)
        snprintf(buf, sizeof buf, "%s = %s N (horizontal %s N)", a,
                 (snprintf(b, sizeof b, "%.3g", len_m / r->cfg.force_scale), b),
                 (snprintf(c, sizeof c, "%.3g", len_m / (r->cfg.force_scale * r->cfg.force_gain_x)), c));
    else if (r->cfg.show_forces)
        snprintf(buf, sizeof buf, "%s = %s N", a, (snprintf(b, sizeof b, "%.3g", len_m / r->cfg.force_scale), b));
    else
        snprintf(buf, sizeof buf, "%s", a);
    double wide = fmax(len, text_width(r, FONT_SMALL, buf));
    fill_rect(r, x0 - 6 * ui, y - 30 * ui, x0 + wide + 6 * ui, y + 8 * ui, halo);
    fill_rect(r, x0, y - 2 * ui, x0 + len, y + 2 * ui, ink);
    fill_rect(r, x0, y - 7 * ui, x0 + 1.5 * ui, y + 2 * ui, ink);
    fill_rect(r, x0 + len - 1.5 * ui, y - 7 * ui, x0 + len, y + 2 * ui, ink);
    text(r, FONT_SMALL, buf, x0, y - 11 * ui, ink);
}

static void draw_hud(amph_renderer *r, const amph_scene *s) {
    double ui = r->ui, asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_HUD, &asc, &desc, &lh);
    const char *names[3] = {"t", "\xCF\x89", "v"}; // t, omega, v
    const char *units[3] = {"s", "rad/s", "BL/s"};
    char vals[3][64];
    num(vals[0], sizeof vals[0], 0, 3, s->time);
    num(vals[1], sizeof vals[1], 0, 1, s->omega);
    num(vals[2], sizeof vals[2], 0, 3, s->speed_bl);
    double wname = 0, wval = 0, wunit = 0;
    for (int i = 0; i < 3; i++) {
        wname = fmax(wname, text_width(r, FONT_HUD, names[i]));
        wval = fmax(wval, text_width(r, FONT_HUD, vals[i]));
        wunit = fmax(wunit, text_width(r, FONT_HUD, units[i]));
    }
    wval = fmax(wval, text_width(r, FONT_HUD, "\xE2\x88\x92" "000.000"));
    double pad = 9 * ui, gap = 8 * ui;
    double x0 = 12 * ui, y0 = 12 * ui;
    double w = pad * 2 + wname + gap + wval + gap * 0.6 + wunit, h = pad * 2 + lh * 3 - (lh - asc - desc);
    fill_rect(r, x0, y0, x0 + w, y0 + h, rgba8(0.02f, 0.03f, 0.06f, 0.62f));
    c8 ink = rgba8(1, 1, 1, 1), dim = rgba8(0.75f, 0.82f, 0.90f, 1);
    for (int i = 0; i < 3; i++) {
        double by = y0 + pad + asc + lh * i;
        text(r, FONT_HUD, names[i], x0 + pad, by, dim);
        double vx = x0 + pad + wname + gap + wval - text_width(r, FONT_HUD, vals[i]);
        text(r, FONT_HUD, vals[i], vx, by, ink);
        text(r, FONT_HUD, units[i], x0 + pad + wname + gap + wval + gap * 0.6, by, dim);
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

static void draw_chart(amph_renderer *r, const amph_scene *s) {
    int ns = s->nseries < 0 ? 0 : s->nseries > s->caps.series ? s->caps.series : s->nseries;
    double ui = r->ui;
    double w = fmin(fmax(0.30 * r->w, 200.0), 520.0), h = fmin(fmax(0.22 * r->h, 90.0), 220.0);
    double x0 = r->w - 12 * ui - w, y0 = 12 * ui;
    double asc, desc, lh;
    amph_text_metrics(r->atlas, FONT_SMALL, &asc, &desc, &lh);
    // the title, then the legend entries, wrapped onto more lines as they fill the width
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
    double t1 = s->time, span = s->chart_span;
    if (!(span > 0)) {
        double lo = 1e300, hi = -1e300;
        for (int k = 0; k < ns; k++)
            for (int i = 0; i < s->series[k].n && i < s->series[k].cap; i++)
                lo = fmin(lo, s->series[k].t[i]), hi = fmax(hi, s->series[k].t[i]);
        span = hi > lo ? hi - lo : 1.0;
        t1 = hi > lo ? hi : t1;
    }
    char buf[192];
    snprintf(buf, sizeof buf, "%slast %.3g s", title, span);
    int lines = 1;
    {
        char name[64];
        double x = x0 + 8 * ui + text_width(r, FONT_SMALL, buf) + 10 * ui;
        for (int k = 0; k < ns; k++) {
            legend_name(s, k, name, sizeof name);
            double item = 16 * ui + text_width(r, FONT_SMALL, name) + 10 * ui;
            if (x + item > x0 + w && x > x0 + 8 * ui) lines++, x = x0 + 8 * ui;
            x += item;
        }
    }
    h += (lines - 1) * lh;
    fill_rect(r, x0, y0, x0 + w, y0 + h, rgba8(0.02f, 0.03f, 0.06f, 0.62f));
    double px0 = x0 + 8 * ui, px1 = x0 + w - 48 * ui, py0 = y0 + 10 * ui + lh * lines, py1 = y0 + h - 8 * ui;
    if (px1 <= px0 + 10 || py1 <= py0 + 10) return; /* px1 is set again once the labels are known */
    double t0 = t1 - span, vmax = 0;
    for (int k = 0; k < ns; k++)
        for (int i = 0; i < s->series[k].n && i < s->series[k].cap; i++)
            if (s->series[k].t[i] >= t0 && s->series[k].t[i] <= t1 && isfinite(s->series[k].v[i]))
                vmax = fmax(vmax, fabs(s->series[k].v[i]));
    vmax = nice_ceil(vmax > 0 ? vmax : 1e-3);
    char lab_hi[72], lab_lo[72], v[64];
    snprintf(lab_hi, sizeof lab_hi, "+%s", num(v, sizeof v, 1, 3, vmax));
    snprintf(lab_lo, sizeof lab_lo, "%s", num(v, sizeof v, 1, 3, -vmax));
    /* room on the right for the longer value label */
    px1 = x0 + w - fmax(text_width(r, FONT_SMALL, lab_hi), text_width(r, FONT_SMALL, lab_lo)) - 12 * ui;
    if (px1 <= px0 + 10) return;
    double mid = 0.5 * (py0 + py1), half = 0.5 * (py1 - py0);
    c8 grid = rgba8(1, 1, 1, 0.22f), axis = rgba8(1, 1, 1, 0.55f), ink = rgba8(0.85f, 0.90f, 0.95f, 1);
    line(r, px0, py0, px1, py0, 0.5 * ui, grid);
    line(r, px0, py1, px1, py1, 0.5 * ui, grid);
    line(r, px0, mid, px1, mid, 0.6 * ui, axis);
    for (int k = 0; k < ns; k++) {
        const amph_scene_series *se = &s->series[k];
        int n = se->n < 0 ? 0 : se->n > se->cap ? se->cap : se->n, m = 0;
        if (ensure_work(r, (size_t)n, 0) != 0) {
            r->oom = 1;
            return;
        }
        for (int i = 0; i < n; i++) {
            if (!(se->t[i] >= t0 && se->t[i] <= t1) || !isfinite(se->v[i])) continue;
            p2 q = {px0 + (se->t[i] - t0) / span * (px1 - px0), mid - se->v[i] / vmax * half};
            if (m > 0 && i < n - 1 && fabs(q.x - r->scratch[m - 1].x) < 0.5 && fabs(q.y - r->scratch[m - 1].y) < 0.5)
                continue;
            r->scratch[m++] = q;
        }
        polyline(r, r->scratch, m, 0, 0.8 * ui, col(se->color), NULL);
    }
    double tx = px1 + 5 * ui;
    text(r, FONT_SMALL, lab_hi, tx, py0 + asc * 0.45, ink);
    text(r, FONT_SMALL, "0", tx, mid + asc * 0.45, ink);
    text(r, FONT_SMALL, lab_lo, tx, py1 + asc * 0.45, ink);
    double x = x0 + 8 * ui, by = y0 + 6 * ui + asc;
    x += text(r, FONT_SMALL, buf, x, by, ink) + 10 * ui;
    for (int k = 0; k < ns; k++) {
        char name[64];
        legend_name(s, k, name, sizeof name);
        double item = 16 * ui + text_width(r, FONT_SMALL, name) + 10 * ui;
        if (x + item > x0 + w && x > x0 + 8 * ui) x = x0 + 8 * ui, by += lh;
        line(r, x, by - asc * 0.35, x + 12 * ui, by - asc * 0.35, 1.0 * ui, col(s->series[k].color));
        x += 16 * ui;
        x += text(r, FONT_SMALL, name, x, by, ink) + 10 * ui;
    }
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
    r->ui = cfg->height / 720.0;
    if (amph_gl_ensure_current(gl, err)) {
        free(r);
        return -1;
    }
    glGetError(); // start clean: errors from before are not ours
    int sizes[2] = {(int)lround(fmin(fmax(17.0 * r->ui, 8.0), 96.0)), (int)lround(fmin(fmax(13.0 * r->ui, 7.0), 72.0))};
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
    // An opaque background without blending, then two layers, each shapes then
    // text: the scene with its labels, then the HUD.
    draw_background(r, s);
    size_t s_bg = r->sn;
    draw_water_back(r, s);
    if (r->cfg.show_trail) draw_trails(r, s);
    draw_bodies(r, s);
    draw_water_front(r, s);
    if (r->cfg.show_forces) draw_arrows(r, s);
    draw_labels(r, s);
    size_t s_scene = r->sn, t_scene = r->tn;
    if (r->cfg.show_hud) {
        draw_scale_bar(r);
        draw_hud(r, s);
    }
    if (r->cfg.show_chart && r->cfg.show_hud && s->nseries > 0) draw_chart(r, s);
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
