// SPDX-License-Identifier: MIT
// amphibox — renderer benchmark (run by hand): frames per second at 1280x720
// for drawing alone, read-back, RGBA->yuv420p conversion, encoding, and end
// to end (draw + read-back + encode) on one thread and through the two-thread
// recorder, on a scene like the robot's.
//
//   amph_bench_render [--frames N] [--width W --height H] [--preset P] [--crf C]
//                     [--threads T] [--repeat R] [--png FILE] [--mp4 FILE] [--draw-only]
//
// llvmpipe's rasteriser threads follow LP_NUM_THREADS (default: the cores).
#include <GLES3/gl3.h>
#include <libswscale/swscale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "amph_sim.h"
#include "console.h"
#include "png_write.h"
#include "recorder.h"
#include "film.h"
#include "render_draw.h"
#include "render_egl.h"
#include "video_mp4.h"


/* ---------------------------------------------------------------- a robot-like scene */

static void poly_rect(amph_scene_poly *p, double cx, double cy, double w, double h, double ang, amph_rgba fill,
                      int per_side) {
    // a rectangle with per_side points on each side, rotated by ang
    p->n = 0;
    double c = cos(ang), s = sin(ang);
    double corner[5][2] = {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}, {-w / 2, -h / 2}};
    for (int e = 0; e < 4; e++)
        for (int i = 0; i < per_side; i++) {
            double t = (double)i / per_side;
            double x = corner[e][0] + t * (corner[e + 1][0] - corner[e][0]);
            double y = corner[e][1] + t * (corner[e + 1][1] - corner[e][1]);
            p->p[p->n++] = (amph_vec2){cx + c * x - s * y, cy + s * x + c * y};
        }
    p->fill = fill;
    p->outline = (amph_rgba){0.1f, 0.1f, 0.12f, 1};
    p->convex = 1;
}

// A "D" foot: flat face (2 r1 tall) at the back, half-ellipse of bulge r2 forward.
static void poly_foot(amph_scene_poly *p, double x, double y, double r1, double r2, amph_rgba fill) {
    p->n = 0;
    for (int i = 0; i <= 40; i++) {
        double a = -M_PI / 2 + M_PI * i / 40.0;
        p->p[p->n++] = (amph_vec2){x + r2 * cos(a), y + r1 * sin(a)};
    }
    p->fill = fill;
    p->outline = (amph_rgba){0.1f, 0.1f, 0.12f, 1};
    p->convex = 1;
}

static void robot_scene(amph_scene *s, double t) {
    amph_scene_clear(s);
    double omega = 110.0, x0 = 0.02 * t;
    double bob = 0.002 * sin(omega * t), tilt = 0.03 * sin(omega * t + 0.6);
    s->time = t, s->omega = omega, s->speed_bl = 0.47;
    amph_scene_add_water_rect(s, -0.12, 10.0, -0.045, 0.0);
    s->sky = (amph_rgba){0.86f, 0.92f, 0.98f, 1};
    s->water = (amph_rgba){0.16f, 0.42f, 0.72f, 1};
    s->ground = (amph_rgba){0.55f, 0.45f, 0.32f, 1};
    double cy = 0.0024 + bob;
    s->focus = (amph_vec2){x0, 0.03};
    amph_rgba steel = {0.62f, 0.64f, 0.68f, 1}, foot = {0.95f, 0.78f, 0.25f, 1}, motor = {0.25f, 0.28f, 0.34f, 1};
    int k = 0;
    poly_foot(&s->poly[k++], x0 - 0.0425, cy, 0.010, 0.007, foot);
    poly_foot(&s->poly[k++], x0 + 0.0425, cy, 0.010, 0.007, foot);
    poly_rect(&s->poly[k++], x0 - 0.0425, cy + 0.0375 + 0.01, 0.0016, 0.075, tilt, steel, 8);
    poly_rect(&s->poly[k++], x0 + 0.0425, cy + 0.0375 + 0.01, 0.0016, 0.075, -tilt, steel, 8);
    poly_rect(&s->poly[k++], x0, cy + 0.085, 0.085, 0.0016, 0.0, steel, 12);
    poly_rect(&s->poly[k++], x0, cy + 0.092, 0.012, 0.012, 0.0, motor, 10);
    // bank and pool edge, stones on the bank (non-convex and convex outlines)
    amph_scene_poly *bank = &s->poly[k++];
    bank->n = 0;
    for (int i = 0; i < 50; i++)
        bank->p[bank->n++] = (amph_vec2){-0.27 + 0.003 * i, -0.003 * sin(0.5 * i) + 0.001};
    bank->p[bank->n++] = (amph_vec2){-0.12, -0.06};
    bank->p[bank->n++] = (amph_vec2){-0.27, -0.06};
    bank->fill = (amph_rgba){0.45f, 0.37f, 0.26f, 1};
    bank->convex = 0;
    for (int j = 0; j < 5; j++) {
        amph_scene_poly *st = &s->poly[k++];
        st->n = 24 + 8 * j;
        for (int i = 0; i < st->n; i++) {
            double a = 2 * M_PI * i / st->n, r = 0.004 + 0.0006 * sin(5 * a + j);
            st->p[i] = (amph_vec2){-0.09 + 0.045 * j + r * 1.6 * cos(a), -0.041 + r * sin(a)};
        }
        st->fill = (amph_rgba){0.5f + 0.05f * j, 0.5f, 0.48f, 1};
        st->convex = 0;
    }
    s->npolys = k;
    double ang = omega * t;
    s->ncircles = 4;
    s->circle[0] = (amph_scene_circle){{x0, cy + 0.092}, 0.004, {0.8f, 0.8f, 0.85f, 1}};
    s->circle[1] = (amph_scene_circle){{x0 + 0.004 * cos(ang), cy + 0.092 + 0.004 * sin(ang)}, 0.0025, {0.85f, 0.2f, 0.2f, 1}};
    s->circle[2] = (amph_scene_circle){{x0 - 0.0425, cy + 0.01}, 0.0012, {0.2f, 0.2f, 0.2f, 1}};
    s->circle[3] = (amph_scene_circle){{x0 + 0.0425, cy + 0.01}, 0.0012, {0.2f, 0.2f, 0.2f, 1}};
    s->narrows = 6;
    for (int f = 0; f < 2; f++) {
        double fx = x0 + (f ? 0.0425 : -0.0425);
        s->arrow[3 * f + 0] = (amph_scene_arrow){{fx, cy - 0.004}, {0.02 * sin(ang + f), 0}, AMPH_ARROW_DRAG_X, {0, 0, 0, 0}};
        s->arrow[3 * f + 1] = (amph_scene_arrow){{fx, cy - 0.004}, {0, 0.07 + 0.01 * sin(ang)}, AMPH_ARROW_BUOY, {0, 0, 0, 0}};
        s->arrow[3 * f + 2] = (amph_scene_arrow){{fx + 0.003, cy}, {0, 0.015 * cos(ang + f)}, AMPH_ARROW_DRAG_Y, {0, 0, 0, 0}};
    }
    s->ntrails = 2;
    for (int f = 0; f < 2; f++) {
        amph_scene_trail *tr = &s->trail[f];
        tr->n = 500;
        tr->color = f ? (amph_rgba){0.85f, 0.3f, 0.1f, 1} : (amph_rgba){0.1f, 0.3f, 0.85f, 1};
        for (int i = 0; i < tr->n; i++) {
            double ti = t - (tr->n - 1 - i) * 0.001;
            tr->p[i] = (amph_vec2){0.02 * ti + (f ? 0.0425 : -0.0425) + 0.003 * cos(omega * ti),
                                   cy - 0.01 + 0.002 * sin(omega * ti + f)};
        }
    }
    s->nlabels = 2;
    s->label[0] = (amph_scene_label){{x0 - 0.05, cy + 0.015}, "back foot", {0.1f, 0.1f, 0.1f, 1}};
    s->label[1] = (amph_scene_label){{x0 + 0.05, cy + 0.015}, "front foot", {0.1f, 0.1f, 0.1f, 1}};
    s->nseries = 2;
    s->chart_span = 2 * 2 * M_PI / omega;
    for (int f = 0; f < 2; f++) {
        amph_scene_series *se = &s->series[f];
        se->n = 300;
        se->color = f ? (amph_rgba){1.0f, 0.5f, 0.2f, 1} : (amph_rgba){0.3f, 0.7f, 1.0f, 1};
        snprintf(se->name, sizeof se->name, f ? "front" : "back");
        for (int i = 0; i < se->n; i++) {
            se->t[i] = t - s->chart_span + s->chart_span * i / (se->n - 1);
            se->v[i] = 0.02 * sin(omega * se->t[i] + f) + 0.006 * sin(3 * omega * se->t[i]);
        }
    }
}

/* ---------------------------------------------------------------- a sink that keeps nothing */

typedef struct null_sink {
    int64_t pos, size;
} null_sink;

static int ns_write(void *ctx, const void *data, size_t n) {
    null_sink *s = ctx;
    (void)data;
    s->pos += (int64_t)n;
    if (s->pos > s->size) s->size = s->pos;
    return 0;
}
static int64_t ns_seek(void *ctx, int64_t off, int whence) {
    null_sink *s = ctx;
    s->pos = (whence == SEEK_SET ? 0 : whence == SEEK_CUR ? s->pos : s->size) + off;
    return s->pos;
}

/* ---------------------------------------------------------------- timing */

static double cpu_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

typedef struct bench {
    amph_gl *gl;
    amph_renderer *r;
    amph_scene *s;
    amph_mp4_config mc;
    int frames, w, h;
    size_t stride;
    uint8_t *pix, *seq;
    const char *mp4;
    double extra; ///< a figure a run reports besides its time (draw call ms, encoder busy share)
    size_t bytes;
} bench;

enum { SEQ = 30 };

static void die(const char *what, const amph_err *e) {
    fprintf(stderr, "amph_bench_render: %s: %s\n", what, e->msg);
    exit(1);
}

static void run_draw(bench *b) {
    amph_err err = {{0}};
    double in_call = 0;
    for (int i = 0; i < b->frames; i++) {
        robot_scene(b->s, 1.0 + i / 60.0);
        double t1 = amph_clock_seconds();
        if (amph_renderer_draw(b->r, b->s, &err)) die("draw", &err);
        in_call += amph_clock_seconds() - t1;
        glFinish(); // the rasteriser's work is counted
    }
    b->extra = 1e3 * in_call / b->frames;
}

static void run_read(bench *b) {
    amph_err err = {{0}};
    for (int i = 0; i < b->frames; i++)
        if (amph_renderer_read_rgba(b->r, b->pix, b->stride, &err)) die("read-back", &err);
}

static void run_read_yuv(bench *b) {
    amph_err err = {{0}};
    uint8_t *yuv = malloc((size_t)b->w * (size_t)b->h * 3 / 2);
    for (int i = 0; i < b->frames; i++)
        if (amph_renderer_read_yuv420(b->r, yuv, &err)) die("YUV read-back", &err);
    free(yuv);
}

static void run_convert(bench *b) {
    struct SwsContext *sws = sws_getContext(b->w, b->h, AV_PIX_FMT_RGBA, b->w, b->h, AV_PIX_FMT_YUV420P, SWS_BILINEAR,
                                            NULL, NULL, NULL);
    uint8_t *yuv = malloc((size_t)b->w * (size_t)b->h * 3 / 2 + 64);
    uint8_t *planes[4] = {yuv, yuv + (size_t)b->w * b->h, yuv + (size_t)b->w * b->h * 5 / 4, NULL};
    int pstride[4] = {b->w, b->w / 2, b->w / 2, 0};
    const uint8_t *src[4] = {b->pix, NULL, NULL, NULL};
    int sstride[4] = {(int)b->stride, 0, 0, 0};
    for (int i = 0; i < b->frames; i++) sws_scale(sws, src, sstride, 0, b->h, planes, pstride);
    sws_freeContext(sws);
    free(yuv);
}

static void run_convert_c(bench *b) {
    uint8_t *yuv = malloc((size_t)b->w * (size_t)b->h * 3 / 2 + 64);
    uint8_t *const planes[3] = {yuv, yuv + (size_t)b->w * b->h, yuv + (size_t)b->w * b->h * 5 / 4};
    const int pstride[3] = {b->w, b->w / 2, b->w / 2};
    for (int i = 0; i < b->frames; i++) amph_rgba_to_yuv420(b->pix, b->stride, b->w, b->h, planes, pstride);
    free(yuv);
}

static void run_encode(bench *b) {
    amph_err err = {{0}};
    null_sink ns = {0};
    amph_mp4 *v = NULL;
    if (amph_mp4_open_sink(&v, (amph_sink){ns_write, ns_seek, NULL, NULL, &ns}, &b->mc, &err)) die("MP4", &err);
    for (int i = 0; i < b->frames; i++)
        if (amph_mp4_push_rgba(v, b->seq + b->stride * (size_t)b->h * (size_t)(i % SEQ), b->stride, &err))
            die("encode", &err);
    if (amph_mp4_close(v, &err)) die("MP4 close", &err);
    b->bytes = (size_t)ns.size;
}

static void run_serial(bench *b) {
    amph_err err = {{0}};
    null_sink ns = {0};
    amph_mp4 *v = NULL;
    if (amph_mp4_open_sink(&v, (amph_sink){ns_write, ns_seek, NULL, NULL, &ns}, &b->mc, &err)) die("MP4", &err);
    for (int i = 0; i < b->frames; i++) {
        robot_scene(b->s, 1.0 + i / 60.0);
        if (amph_renderer_draw(b->r, b->s, &err) || amph_renderer_read_rgba(b->r, b->pix, b->stride, &err) ||
            amph_mp4_push_rgba(v, b->pix, b->stride, &err))
            die("end to end", &err);
    }
    if (amph_mp4_close(v, &err)) die("MP4 close", &err);
}

static void run_recorder(bench *b) {
    amph_err err = {{0}};
    null_sink ns = {0};
    amph_recorder *rec = NULL;
    amph_sink sink = {ns_write, ns_seek, NULL, NULL, &ns};
    if (b->mp4 && amph_file_sink_open(&sink, b->mp4, &err)) die("MP4 file", &err);
    if (amph_recorder_open_sink(&rec, b->r, sink, &b->mc, &err)) die("recorder", &err);
    double t0 = amph_clock_seconds();
    for (int i = 0; i < b->frames; i++) {
        robot_scene(b->s, 1.0 + i / 60.0);
        if (amph_recorder_frame(rec, b->s, &err)) die("recorder frame", &err);
    }
    double enc = amph_recorder_encode_seconds(rec);
    if (amph_recorder_close(rec, &err)) die("recorder close", &err);
    b->extra = 100.0 * enc / (amph_clock_seconds() - t0);
}

// Runs f `repeat` times; returns the best wall time per frame (s) and the
// process CPU time per frame of that run (all threads, s).
static double measure(bench *b, void (*f)(bench *), int repeat, double *cpu) {
    double best = 1e300, best_cpu = 0, best_extra = 0;
    for (int k = 0; k < repeat; k++) {
        double c0 = cpu_s(), t0 = amph_clock_seconds();
        f(b);
        double dt = (amph_clock_seconds() - t0) / b->frames, dc = (cpu_s() - c0) / b->frames;
        if (dt < best) best = dt, best_cpu = dc, best_extra = b->extra;
    }
    b->extra = best_extra;
    *cpu = best_cpu;
    return best;
}

static void row(const char *what, double dt, double cpu, const char *more) {
    printf("  %-44s %7.1f frames/s  %6.2f ms/frame  %6.2f ms CPU/frame%s%s\n", what, 1.0 / dt, 1e3 * dt, 1e3 * cpu,
           more[0] ? "  " : "", more);
}

/* ---------------------------------------------------------------- main */

int main(int argc, char **argv) {
    int frames = 240, w = 1280, h = 720, crf = -1, threads = -1, repeat = 3, draw_only = 0;
    const char *preset = NULL, *png = NULL, *mp4 = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--frames") && v) frames = atoi(v), i++;
        else if (!strcmp(a, "--width") && v) w = atoi(v), i++;
        else if (!strcmp(a, "--height") && v) h = atoi(v), i++;
        else if (!strcmp(a, "--preset") && v) preset = v, i++;
        else if (!strcmp(a, "--crf") && v) crf = atoi(v), i++;
        else if (!strcmp(a, "--threads") && v) threads = atoi(v), i++;
        else if (!strcmp(a, "--repeat") && v) repeat = atoi(v), i++;
        else if (!strcmp(a, "--png") && v) png = v, i++;
        else if (!strcmp(a, "--draw-only")) draw_only = 1;
        else if (!strcmp(a, "--mp4") && v) mp4 = v, i++;
        else {
            fprintf(stderr, "usage: amph_bench_render [--frames N] [--width W --height H] [--preset P] [--crf C] "
                            "[--threads T] [--repeat R] [--png FILE] [--mp4 FILE] [--draw-only]\n");
            return 2;
        }
    }
    if (frames < 10) frames = 10;
    if (repeat < 1) repeat = 1;
    amph_err err = {{0}};
    bench b = {.frames = frames, .w = w, .h = h, .stride = (size_t)w * 4, .mp4 = mp4};
    if (amph_gl_open(&b.gl, AMPH_GL_AUTO, &err)) die("EGL", &err);
    const amph_gl_info *in = amph_gl_get_info(b.gl);
    const char *lp = getenv("LP_NUM_THREADS");
    printf("amph_bench_render: %dx%d, %d frames, best of %d; %s on the %s platform; LP_NUM_THREADS %s\n", w, h,
           frames, repeat, in->renderer, amph_gl_platform_name(in->platform), lp ? lp : "unset (one per core)");
    b.s = amph_scene_create(NULL);
    robot_scene(b.s, 1.0);
    amph_render_config cfg = amph_render_config_default();
    cfg.width = w, cfg.height = h;
    b.mc = amph_mp4_config_default(w, h, cfg.fps);
    if (preset) b.mc.preset = preset;
    if (crf >= 0) b.mc.crf = crf;
    if (threads >= 0) b.mc.threads = threads;
    b.pix = malloc(b.stride * (size_t)h);
    double dt, cpu;
    char more[160];

    // drawing alone, by anti-aliasing mode
    const int aas[3] = {1, 0, 4};
    for (int k = 0; k < 3; k++) {
        cfg.aa = aas[k];
        if (amph_renderer_open(&b.r, b.gl, &cfg, &err)) die("renderer", &err);
        for (int i = 0; i < 10; i++) amph_renderer_draw(b.r, b.s, &err); // llvmpipe compiles its shader variants
        glFinish();
        dt = measure(&b, run_draw, repeat, &cpu);
        snprintf(more, sizeof more, "(%.2f ms in the draw call, %zu vertices)", b.extra,
                 amph_renderer_vertex_count(b.r));
        char what[64];
        snprintf(what, sizeof what, "draw only, aa %d %s", aas[k],
                 aas[k] == 1 ? "(edge coverage)" : aas[k] == 0 ? "(none)" : "(4x MSAA)");
        row(what, dt, cpu, more);
        amph_renderer_close(b.r);
        b.r = NULL;
    }
    cfg.aa = 1; // the rest uses the default
    if (amph_renderer_open(&b.r, b.gl, &cfg, &err)) die("renderer", &err);
    if (draw_only) {
        amph_renderer_close(b.r);
        amph_gl_close(b.gl);
        free(b.pix);
        amph_scene_destroy(b.s);
        return 0;
    }
    double t0 = amph_clock_seconds();
    for (int i = 0; i < frames; i++) robot_scene(b.s, 1.0 + i / 60.0);
    double t_scene = (amph_clock_seconds() - t0) / frames;

    amph_renderer_draw(b.r, b.s, &err);
    amph_renderer_read_rgba(b.r, b.pix, b.stride, &err);
    dt = measure(&b, run_read, repeat, &cpu);
    row("read-back (glReadPixels)", dt, cpu, "");
    if (png) {
        t0 = amph_clock_seconds();
        if (amph_png_write(png, b.pix, w, h, b.stride, &err)) die("PNG", &err);
        printf("  PNG still %s: %.1f ms\n", png, 1e3 * (amph_clock_seconds() - t0));
    }
    dt = measure(&b, run_convert, repeat, &cpu);
    row("RGBA -> yuv420p (libswscale, bilinear)", dt, cpu, "");
    dt = measure(&b, run_convert_c, repeat, &cpu);
    row("RGBA -> yuv420p (amphibox's C, the recorder's)", dt, cpu, "");
    if (amph_renderer_yuv420_ok(b.r)) {
        dt = measure(&b, run_read_yuv, repeat, &cpu);
        row("yuv420p read-back (shader pass + glReadPixels)", dt, cpu, "");
    }

    // encoding alone: a pre-rendered sequence of frames through libavcodec's libx264
    b.seq = malloc(b.stride * (size_t)h * SEQ);
    for (int i = 0; i < SEQ; i++) {
        robot_scene(b.s, 1.0 + i / 60.0);
        amph_renderer_draw(b.r, b.s, &err);
        amph_renderer_read_rgba(b.r, b.seq + b.stride * (size_t)h * (size_t)i, b.stride, &err);
    }
    amph_mp4_config keep = b.mc;
    const char *presets[3] = {"ultrafast", "superfast", "veryfast"};
    for (int p = 0; p < 3; p++)
        for (int th = 1; th <= 2; th++) {
            if (preset && strcmp(preset, presets[p])) continue;
            b.mc.preset = presets[p];
            b.mc.threads = th;
            dt = measure(&b, run_encode, repeat, &cpu);
            char what[64];
            snprintf(what, sizeof what, "convert + encode, %s crf %d, %d thread%s", presets[p], b.mc.crf, th,
                     th > 1 ? "s" : "");
            snprintf(more, sizeof more, "(%.0f kbit/s)", 8.0 * (double)b.bytes / 1e3 / (frames / (double)b.mc.fps));
            row(what, dt, cpu, more);
        }
    b.mc = keep;
    char what[96];
    dt = measure(&b, run_serial, repeat, &cpu);
    snprintf(what, sizeof what, "end to end, one thread (%s, %d x264 thr)", b.mc.preset, b.mc.threads);
    row(what, dt, cpu, "");
    dt = measure(&b, run_recorder, repeat, &cpu);
    snprintf(what, sizeof what, "end to end, recorder (%s, %d x264 thr)", b.mc.preset, b.mc.threads);
    snprintf(more, sizeof more, "(x264 thread busy %.0f %%)%s%s", b.extra, mp4 ? " -> " : "", mp4 ? mp4 : "");
    row(what, dt, cpu, more);
    printf("  (building the scene itself: %.3f ms/frame)\n", 1e3 * t_scene);
    /* The console's `record` end to end: the simulated robot at 34 rad/s,
       stepped, its scene built and interpolated at each frame time, drawn,
       encoded and written, as a user runs it. */
    {
        char cmd[256], path[64];
        snprintf(path, sizeof path, "/tmp/amph_bench_%ld.mp4", (long)getpid());
        snprintf(cmd, sizeof cmd, "set render.width %d; set render.height %d; set motor.omega 34; run 2; record %s 10",
                 w, h, path);
        FILE *quiet = tmpfile();
        amph_console *c = amph_console_create(quiet, stderr);
        if (!c || !quiet || amph_film_register(c, &err) != 0) die("console", &err);
        /* open the context and the renderer first, as an earlier snapshot would */
        char warm[256], png_path[64];
        snprintf(png_path, sizeof png_path, "/tmp/amph_bench_%ld.png", (long)getpid());
        snprintf(warm, sizeof warm, "set render.width %d; set render.height %d; snapshot %s", w, h, png_path);
        if (amph_console_exec(c, warm, "bench") != 0) return 1;
        remove(png_path);
        double t_start = amph_clock_seconds();
        if (amph_console_exec(c, cmd, "bench") != 0) return 1;
        double wall = amph_clock_seconds() - t_start;
        amph_console_destroy(c);
        fclose(quiet);
        remove(path);
        printf("  record end to end (console, 10 s clip at 60 fps, 600 frames)  %.1f frames/s   %.2f s wall: "
               "real-time factor %.2f\n",
               600.0 / wall, wall, 10.0 / wall);
    }
    amph_renderer_close(b.r);
    amph_gl_close(b.gl);
    free(b.seq);
    free(b.pix);
    amph_scene_destroy(b.s);
    return 0;
}
