// SPDX-License-Identifier: MIT
// amphibox — render suite: EGL platforms and limits, pixels of a known scene,
// text, PNG and MP4 writers (read back with libpng and libavformat), and
// failed writes that must leave no file behind.
#include <dirent.h>
#include <errno.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
#include <math.h>
#include <png.h>
#include <spawn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "amph_terrain.h"
#include "ensure.h"
#include "file_sink.h"
#include "png_write.h"
#include "recorder.h"
#include "render_draw.h"
#include "render_egl.h"
#include "render_text.h"
#include "video_mp4.h"

extern char **environ;

/* ---------------------------------------------------------------- helpers */

static int gl_open(amph_gl **gl, int platform, amph_err *err) {
    return amph_gl_open(gl, platform, err); /* amph_gl_open keeps Mesa's driver mapped for LSan */
}

static const amph_rgba SKY = {0.80f, 0.90f, 1.00f, 1}, WATER = {0.10f, 0.35f, 0.70f, 1},
                       GROUND = {0.45f, 0.36f, 0.25f, 1}, BODY = {0.90f, 0.20f, 0.60f, 1},
                       DISC = {0.20f, 0.85f, 0.30f, 1}, ARROW = {1.00f, 0.55f, 0.00f, 1};

// A scene (the view: x within +-0.15 m, y within +-0.084 m): sky above y = 0,
// water from x = -0.1 to 0.2 m down to y = -0.06 m, ground elsewhere, a square body above the water at (-0.08..-0.04, 0.02..0.06),
// a disc at (0.06, 0.04) r 0.01, and an arrow from (0, -0.05) of 0.1 N to +x.
static amph_scene *known_scene(void) {
    amph_scene *s = amph_scene_create(NULL); /* scenes are made with their capacities now */
    s->time = 1.25;
    s->omega = 120.0;
    s->speed_bl = 0.42;
    s->focus = (amph_vec2){0, 0};
    amph_scene_add_water_rect(s, -0.1, 0.2, -0.06, 0.0); /* water is a polygon now */
    s->sky = SKY, s->water = WATER, s->ground = GROUND;
    s->npolys = 1;
    amph_scene_poly *p = &s->poly[0];
    p->n = 4;
    p->p[0] = (amph_vec2){-0.08, 0.02};
    p->p[1] = (amph_vec2){-0.04, 0.02};
    p->p[2] = (amph_vec2){-0.04, 0.06};
    p->p[3] = (amph_vec2){-0.08, 0.06};
    p->fill = BODY;
    p->convex = 1;
    s->ncircles = 1;
    s->circle[0] = (amph_scene_circle){{0.06, 0.04}, 0.01, DISC};
    s->narrows = 1;
    s->arrow[0] = (amph_scene_arrow){{0.0, -0.05}, {0.1, 0.0}, AMPH_ARROW_DRAG_X, ARROW};
    s->nlabels = 1;
    s->label[0] = (amph_scene_label){{0.0, 0.06}, "foot", {0, 0, 0, 1}};
    s->nseries = 2;
    s->chart_span = 0.1;
    for (int k = 0; k < 2; k++) {
        amph_scene_series *se = &s->series[k];
        se->n = 100;
        se->color = k ? (amph_rgba){1, 0.4f, 0.2f, 1} : (amph_rgba){0.3f, 0.8f, 1, 1};
        snprintf(se->name, sizeof se->name, k ? "front" : "back");
        for (int i = 0; i < se->n; i++) {
            se->t[i] = s->time - 0.1 + 0.001 * i;
            se->v[i] = 0.02 * sin(60.0 * se->t[i] + k);
        }
    }
    s->ntrails = 1;
    amph_scene_trail *tr = &s->trail[0];
    tr->n = 200;
    tr->color = (amph_rgba){0.1f, 0.1f, 0.1f, 1};
    for (int i = 0; i < tr->n; i++) tr->p[i] = (amph_vec2){-0.05 + 0.0005 * i, -0.02 + 0.003 * sin(0.3 * i)};
    return s;
}

static amph_render_config fixed_camera(int w, int h) {
    amph_render_config c = amph_render_config_default();
    c.width = w, c.height = h;
    c.camera_follow = 0;
    c.camera_x = 0, c.camera_y = 0, c.camera_width = 0.30;
    c.force_scale = 0.5; // 0.1 N -> 50 mm
    return c;
}

// The pixel at (x, y) px of a w-wide image; points outside it give an opaque
// magenta that matches no colour of the scene.
static int g_h = 720;
static const uint8_t *pixel(const uint8_t *img, int w, double x, double y) {
    static const uint8_t outside[4] = {255, 0, 255, 255};
    if (!(x >= 0 && y >= 0 && x < w && y < g_h)) {
        fprintf(stderr, "  pixel (%g, %g) is outside the image\n", x, y);
        return outside;
    }
    return img + ((size_t)(int)y * (size_t)w + (size_t)(int)x) * 4;
}

static int near_rgb(const uint8_t *p, amph_rgba c, int tol) {
    int r = (int)(c.r * 255 + 0.5f), g = (int)(c.g * 255 + 0.5f), b = (int)(c.b * 255 + 0.5f);
    int ok = abs(p[0] - r) <= tol && abs(p[1] - g) <= tol && abs(p[2] - b) <= tol;
    if (!ok) fprintf(stderr, "  pixel (%d,%d,%d) is not (%d,%d,%d) +-%d\n", p[0], p[1], p[2], r, g, b, tol);
    return ok;
}

// Colour at the pixel holding world point (x, y).
static const uint8_t *at_world(const uint8_t *img, const amph_render_config *c, const amph_scene *s, double x,
                               double y) {
    double px, py;
    amph_render_world_to_px(c, s, x, y, &px, &py);
    return pixel(img, c->width, px, py);
}

// Renders s at cfg into a new RGBA buffer (rows top first); NULL on failure.
static uint8_t *render(const amph_render_config *cfg, const amph_scene *s, amph_err *err) {
    amph_gl *gl = NULL;
    amph_renderer *r = NULL;
    uint8_t *img = malloc((size_t)cfg->width * (size_t)cfg->height * 4);
    g_h = cfg->height;
    if (gl_open(&gl, cfg->platform, err) || amph_renderer_open(&r, gl, cfg, err) ||
        amph_renderer_draw(r, s, err) || amph_renderer_read_rgba(r, img, (size_t)cfg->width * 4, err)) {
        free(img);
        img = NULL;
    }
    amph_renderer_close(r);
    amph_gl_close(gl);
    return img;
}

typedef struct tmpdir {
    char path[64];
} tmpdir;

static void tmp_make(tmpdir *t) {
    snprintf(t->path, sizeof t->path, "/tmp/amph_render_XXXXXX");
    if (!mkdtemp(t->path)) t->path[0] = '\0';
}

// Entries in the folder other than . and ..
static int tmp_count(const tmpdir *t) {
    DIR *d = opendir(t->path);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    closedir(d);
    return n;
}

static void tmp_remove(tmpdir *t) {
    DIR *d = opendir(t->path);
    if (!d) return;
    struct dirent *e;
    char p[512];
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        snprintf(p, sizeof p, "%s/%s", t->path, e->d_name);
        struct stat st;
        if (stat(p, &st) == 0 && S_ISDIR(st.st_mode)) rmdir(p);
        else unlink(p);
    }
    closedir(d);
    rmdir(t->path);
}

static int exists(const char *p) {
    struct stat st;
    return stat(p, &st) == 0;
}

/// A sink into memory (seekable) that fails every write once `budget` bytes
/// have been written, as a full disk would; optionally forwarding to `inner`.
typedef struct fail_sink {
    uint8_t *buf;
    size_t size, cap, pos, written, budget;
    int failed;
    amph_sink inner; ///< inner.write == NULL: keep the bytes in buf
} fail_sink;

static int fail_write(void *ctx, const void *data, size_t n) {
    fail_sink *f = ctx;
    if (f->written + n > f->budget) {
        f->failed = 1;
        return -1;
    }
    f->written += n;
    if (f->inner.write) return f->inner.write(f->inner.ctx, data, n);
    if (f->pos + n > f->cap) {
        size_t c = f->cap ? f->cap : 65536;
        while (c < f->pos + n) c *= 2;
        uint8_t *b = realloc(f->buf, c);
        if (!b) return -1;
        f->buf = b, f->cap = c;
    }
    memcpy(f->buf + f->pos, data, n);
    f->pos += n;
    if (f->pos > f->size) f->size = f->pos;
    return 0;
}

static int64_t fail_seek(void *ctx, int64_t off, int whence) {
    fail_sink *f = ctx;
    if (f->inner.write) return f->inner.seek(f->inner.ctx, off, whence);
    int64_t base = whence == SEEK_SET ? 0 : whence == SEEK_CUR ? (int64_t)f->pos : (int64_t)f->size;
    if (base + off < 0) return -1;
    f->pos = (size_t)(base + off);
    return (int64_t)f->pos;
}

static const char *fail_why(void *ctx) {
    fail_sink *f = ctx;
    return f->failed ? "No space left on device (injected)" : NULL;
}

static int fail_finish(void *ctx, int ok, amph_err *err) {
    fail_sink *f = ctx;
    return f->inner.finish ? f->inner.finish(f->inner.ctx, ok, err) : 0;
}

static amph_sink fail_sink_of(fail_sink *f) { return (amph_sink){fail_write, fail_seek, fail_why, fail_finish, f}; }

// A frame of moving coloured bands, so the encoder has bytes to write.
static void test_pattern(uint8_t *img, int w, int h, int frame) {
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            uint8_t *p = img + ((size_t)y * (size_t)w + (size_t)x) * 4;
            unsigned v = (unsigned)(x * 7 + y * 13 + frame * 31) ^ (unsigned)(x * y + frame * 977);
            p[0] = (uint8_t)v, p[1] = (uint8_t)(v >> 3), p[2] = (uint8_t)(x + frame), p[3] = 255;
        }
}

typedef struct probe {
    int codec, width, height, pix_fmt;
    int64_t packets;
    double duration;
    uint8_t first_rgb[2][3]; ///< decoded frame 0: pixel near the top centre, near the bottom centre
} probe;

// Reads an MP4 back with libavformat, counts its packets and decodes frame 0.
static int probe_mp4(const char *path, probe *out) {
    memset(out, 0, sizeof *out);
    AVFormatContext *fc = NULL;
    if (avformat_open_input(&fc, path, NULL, NULL) < 0) return -1;
    if (avformat_find_stream_info(fc, NULL) < 0 || fc->nb_streams < 1) {
        avformat_close_input(&fc);
        return -1;
    }
    AVStream *st = fc->streams[0];
    out->codec = st->codecpar->codec_id;
    out->width = st->codecpar->width;
    out->height = st->codecpar->height;
    out->pix_fmt = st->codecpar->format;
    out->duration = fc->duration > 0 ? (double)fc->duration / AV_TIME_BASE : 0;
    const AVCodec *dec = avcodec_find_decoder(st->codecpar->codec_id);
    AVCodecContext *dc = dec ? avcodec_alloc_context3(dec) : NULL;
    int decoding = dc && avcodec_parameters_to_context(dc, st->codecpar) >= 0 && avcodec_open2(dc, dec, NULL) >= 0;
    AVPacket *pkt = av_packet_alloc();
    AVFrame *fr = av_frame_alloc();
    int got = 0;
    while (av_read_frame(fc, pkt) >= 0) {
        if (pkt->stream_index == 0) {
            out->packets++;
            if (decoding && !got && avcodec_send_packet(dc, pkt) >= 0 && avcodec_receive_frame(dc, fr) >= 0) got = 1;
        }
        av_packet_unref(pkt);
    }
    if (decoding && !got) {
        avcodec_send_packet(dc, NULL);
        if (avcodec_receive_frame(dc, fr) >= 0) got = 1;
    }
    if (got) {
        struct SwsContext *sws = sws_getContext(fr->width, fr->height, fr->format, fr->width, fr->height,
                                                AV_PIX_FMT_RGB24, SWS_POINT, NULL, NULL, NULL);
        const int *bt709 = sws_getCoefficients(SWS_CS_ITU709);
        sws_setColorspaceDetails(sws, bt709, 0, bt709, 1, 0, 1 << 16, 1 << 16);
        int stride = fr->width * 3;
        uint8_t *rgb = malloc((size_t)stride * (size_t)fr->height);
        uint8_t *dst[4] = {rgb, NULL, NULL, NULL};
        int dst_stride[4] = {stride, 0, 0, 0};
        sws_scale(sws, (const uint8_t *const *)fr->data, fr->linesize, 0, fr->height, dst, dst_stride);
        memcpy(out->first_rgb[0], rgb + (size_t)(fr->height / 10) * (size_t)stride + (size_t)(fr->width / 2) * 3, 3);
        memcpy(out->first_rgb[1], rgb + (size_t)(fr->height * 9 / 10) * (size_t)stride + (size_t)(fr->width / 2) * 3, 3);
        free(rgb);
        sws_freeContext(sws);
    }
    av_frame_free(&fr);
    av_packet_free(&pkt);
    avcodec_free_context(&dc);
    avformat_close_input(&fc);
    return got ? 0 : -1;
}

/* ---------------------------------------------------------------- config and names */

AMPH_TEST(render, config_defaults_and_ranges) {
    amph_render_config c = amph_render_config_default();
    amph_err err = {{0}};
    ENSURE(amph_render_config_check(&c, &err) == 0);
    ENSURE(c.width == 1280 && c.height == 720 && c.fps == 60 && c.aa == 1 && c.platform == AMPH_GL_AUTO);
    ENSURE_NEAR(amph_render_frame_dt(&c), 1.0 / 60.0, 1e-15);
    c.aa = 2;
    ENSURE(amph_render_config_check(&c, &err) < 0 && strstr(err.msg, "render.aa 2"));
    c = amph_render_config_default();
    c.camera_width = 0;
    ENSURE(amph_render_config_check(&c, &err) < 0 && strstr(err.msg, "camera.width"));
    ENSURE(amph_gl_platform_parse("device") == AMPH_GL_DEVICE);
    ENSURE(amph_gl_platform_parse("surfaceless") == AMPH_GL_SURFACELESS);
    ENSURE(amph_gl_platform_parse("auto") == AMPH_GL_AUTO);
    ENSURE(amph_gl_platform_parse("x11") < 0);
}

AMPH_TEST(render, error_names_with_hex) {
    ENSURE(!strcmp(amph_egl_error_name(0x3009), "EGL_BAD_MATCH"));
    ENSURE(!strcmp(amph_egl_error_name(0x3001), "EGL_NOT_INITIALIZED"));
    ENSURE(!strcmp(amph_egl_error_name(0x322B), "EGL_BAD_DEVICE_EXT"));
    ENSURE(!strcmp(amph_gl_error_name(0x0502), "GL_INVALID_OPERATION"));
    ENSURE(!strcmp(amph_gl_error_name(0x8CD6), "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT"));
    amph_err err = {{0}};
    amph_gl *gl = NULL;
    ENSURE(gl_open(&gl, 7, &err) < 0 && strstr(err.msg, "platform 7"));
}

/* ---------------------------------------------------------------- EGL */

static void check_platform(int *amph_failed_, int platform) {
    amph_gl *gl = NULL;
    amph_err err = {{0}};
    int rc = gl_open(&gl, platform, &err);
    if (rc) fprintf(stderr, "  %s: %s\n", amph_gl_platform_name(platform), err.msg);
    ENSURE(rc == 0);
    const amph_gl_info *in = amph_gl_get_info(gl);
    printf("     %s -> %s (device %d): %s | %s | max renderbuffer %d, viewport %dx%d, samples %d\n",
           amph_gl_platform_name(platform), amph_gl_platform_name(in->platform), in->device_index, in->renderer,
           in->version, in->max_renderbuffer_size, in->max_viewport[0], in->max_viewport[1], in->max_samples);
    ENSURE(platform == AMPH_GL_AUTO || in->platform == platform);
    ENSURE(strstr(in->version, "OpenGL ES 3") != NULL);
    ENSURE(in->max_renderbuffer_size >= 2048 && in->max_viewport[0] >= 2048);
    // two contexts on one display: closing one must leave the other working,
    // and the renderer makes its own context current
    amph_gl *gl2 = NULL;
    ENSURE(gl_open(&gl2, platform, &err) == 0);
    amph_gl_close(gl2);
    amph_render_config c = fixed_camera(64, 36);
    amph_renderer *r = NULL;
    ENSURE(amph_renderer_open(&r, gl, &c, &err) == 0);
    amph_scene *s = known_scene();
    uint8_t img[64 * 36 * 4];
    ENSURE(amph_renderer_draw(r, s, &err) == 0 && amph_renderer_read_rgba(r, img, 64 * 4, &err) == 0);
    amph_scene_destroy(s);
    ENSURE(amph_gl_release(gl, &err) == 0);
    ENSURE(amph_renderer_draw(r, s = known_scene(), &err) == 0); // current again
    amph_scene_destroy(s);
    amph_renderer_close(r);
    amph_gl_close(gl);
}

AMPH_TEST(render, egl_surfaceless) { check_platform(amph_failed_, AMPH_GL_SURFACELESS); }
AMPH_TEST(render, egl_device) { check_platform(amph_failed_, AMPH_GL_DEVICE); }
AMPH_TEST(render, egl_auto) { check_platform(amph_failed_, AMPH_GL_AUTO); }

// With no EGL vendor at all (glvnd pointed at a file that does not exist) the
// open fails with a clear message. Runs in a child process: glvnd reads its
// vendor list once per process.
AMPH_TEST(render, no_egl_child) {
    if (!getenv("AMPH_TEST_NO_EGL")) return; // only meaningful in the child started by no_egl_message
    amph_gl *gl = NULL;
    amph_err err = {{0}};
    int rc = gl_open(&gl, AMPH_GL_AUTO, &err);
    printf("child message: %s\n", err.msg);
    ENSURE(rc < 0 && gl == NULL);
    ENSURE(strstr(err.msg, "no EGL") != NULL);
}

AMPH_TEST(render, no_egl_message) {
    int fds[2];
    ENSURE(pipe(fds) == 0);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    char *argv[] = {"amph_render_tests", "render.no_egl_child", NULL};
    int n = 0;
    for (char **e = environ; *e; e++) n++;
    char **env = calloc((size_t)n + 3, sizeof *env);
    int k = 0;
    for (char **e = environ; *e; e++)
        if (strncmp(*e, "__EGL_VENDOR_LIBRARY", 20)) env[k++] = *e;
    env[k++] = "__EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/amph_no_vendor.json";
    env[k++] = "AMPH_TEST_NO_EGL=1";
    env[k] = NULL;
    pid_t pid;
    int rc = posix_spawn(&pid, "/proc/self/exe", &fa, NULL, argv, env);
    posix_spawn_file_actions_destroy(&fa);
    free(env);
    close(fds[1]);
    ENSURE(rc == 0);
    char out[4096] = "";
    size_t got = 0;
    ssize_t m;
    while (got < sizeof out - 1 && (m = read(fds[0], out + got, sizeof out - 1 - got)) > 0) got += (size_t)m;
    out[got] = '\0';
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    char *msg = strstr(out, "child message: ");
    if (msg) printf("     %.*s\n", (int)strcspn(msg, "\n"), msg);
    ENSURE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    ENSURE(msg && strstr(msg, "no EGL"));
}

AMPH_TEST(render, size_limits_refused) {
    amph_gl *gl = NULL;
    amph_err err = {{0}};
    ENSURE(gl_open(&gl, AMPH_GL_AUTO, &err) == 0);
    const amph_gl_info *in = amph_gl_get_info(gl);
    amph_render_config c = fixed_camera(in->max_renderbuffer_size + 2, 720);
    amph_renderer *r = NULL;
    int rc = amph_renderer_open(&r, gl, &c, &err);
    if (in->max_renderbuffer_size + 2 <= 16384) {
        ENSURE(rc < 0 && r == NULL);
        ENSURE(strstr(err.msg, "GL_MAX_RENDERBUFFER_SIZE") || strstr(err.msg, "GL_MAX_VIEWPORT_DIMS"));
    } else {
        ENSURE(rc < 0 && strstr(err.msg, "16384")); // the config's own bound
    }
    ENSURE(amph_gl_check_size(gl, 1280, in->max_viewport[1] + 1, 0, &err) < 0);
    ENSURE(strstr(err.msg, "GL_MAX_") != NULL);
    if (in->max_samples < 8) {
        c = fixed_camera(320, 180);
        c.aa = 8;
        ENSURE(amph_renderer_open(&r, gl, &c, &err) < 0 && strstr(err.msg, "GL_MAX_SAMPLES"));
    }
    amph_gl_close(gl);
}

/* ---------------------------------------------------------------- pixels */

AMPH_TEST(render, known_scene_pixels) {
    amph_scene *s = known_scene();
    amph_render_config c = fixed_camera(1280, 720);
    amph_err err = {{0}};
    uint8_t *img = render(&c, s, &err);
    if (!img) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(img != NULL);
    // world y = 0 (the waterline) is row 360; 1 m = 1280 / 0.30 px
    double px, py;
    amph_render_world_to_px(&c, s, 0.0, 0.0, &px, &py);
    ENSURE_NEAR(py, 360.0, 1e-9);
    ENSURE_NEAR(px, 640.0, 1e-9);
    // sky above the waterline, water below it (a row 40 px down), ground beside the pool and below its floor
    ENSURE(near_rgb(pixel(img, 1280, 640, 330), SKY, 2));
    ENSURE(near_rgb(pixel(img, 1280, 640, 300), SKY, 2));
    ENSURE(near_rgb(pixel(img, 1280, 500, 400), WATER, 2));
    ENSURE(near_rgb(pixel(img, 1280, 800, 500), WATER, 2));
    ENSURE(near_rgb(at_world(img, &c, s, -0.12, -0.03), GROUND, 2)); // left of the pool (x -0.1)
    ENSURE(near_rgb(at_world(img, &c, s, 0.05, -0.075), GROUND, 2)); // below its floor (y -0.06)
    ENSURE(near_rgb(at_world(img, &c, s, -0.12, 0.01), SKY, 2));     // above the bank
    // the body and the disc where they are
    ENSURE(near_rgb(at_world(img, &c, s, -0.06, 0.04), BODY, 2));
    ENSURE(near_rgb(at_world(img, &c, s, 0.06, 0.04), DISC, 2));
    ENSURE(near_rgb(at_world(img, &c, s, 0.076, 0.04), SKY, 2)); // just right of the disc
    // the arrow: 0.1 N * 0.5 m/N = 50 mm from (0, -0.05) along +x, under the water tint
    const uint8_t *a = at_world(img, &c, s, 0.02, -0.05);
    ENSURE(a[0] > 180 && a[1] > 90 && a[1] < 190 && a[2] < 110);
    ENSURE(near_rgb(at_world(img, &c, s, 0.02, -0.045), WATER, 2)); // beside the shaft
    // the HUD panel is darker than the sky behind it, with light text in it
    const uint8_t *hud = pixel(img, 1280, 14, 14);
    ENSURE(hud[0] < 120 && hud[1] < 120);
    int light = 0;
    for (int y = 12; y < 90; y++)
        for (int x = 12; x < 200; x++) light += pixel(img, 1280, x, y)[0] > 200;
    ENSURE(light > 100);
    free(img);
    amph_scene_destroy(s);
}

/* A sink that keeps nothing (the clip's bytes are not looked at). */
typedef struct null_sink_ctx {
    int64_t pos;
} null_sink_ctx;
static int ns_write_cb(void *ctx, const void *data, size_t n) {
    (void)data;
    ((null_sink_ctx *)ctx)->pos += (int64_t)n;
    return 0;
}
static int64_t ns_seek_cb(void *ctx, int64_t off, int whence) {
    null_sink_ctx *ns = ctx;
    if (whence == SEEK_SET) ns->pos = off;
    return ns->pos;
}

/* Two yuv420p pictures of w x h px, by their planes: the largest luma
   difference and the mean chroma difference, in levels. */
static void yuv_diff(uint8_t *const a[3], const int sa[3], uint8_t *const b[3], const int sb[3], int w, int h, int *ymax,
                     double *cmean) {
    *ymax = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            int d = abs((int)a[0][(size_t)y * (size_t)sa[0] + (size_t)x] - (int)b[0][(size_t)y * (size_t)sb[0] + (size_t)x]);
            if (d > *ymax) *ymax = d;
        }
    double csum = 0.0;
    for (int p = 1; p <= 2; p++)
        for (int y = 0; y < h / 2; y++)
            for (int x = 0; x < w / 2; x++)
                csum += abs((int)a[p][(size_t)y * (size_t)sa[p] + (size_t)x] - (int)b[p][(size_t)y * (size_t)sb[p] + (size_t)x]);
    *cmean = csum / (2.0 * (w / 2) * (h / 2));
}

/* The sky (0.80, 0.90, 1.00) of the known scene in BT.709 limited range, by
   the formula: Y' = 0.2126 R + 0.7152 G + 0.0722 B = 0.8866, Y = 16 + 219 Y'
   = 210.2; Cb = 128 + 224 (B - Y') / 1.8556 = 141.7; Cr = 128 + 224 (R - Y')
   / 1.5748 = 115.7, from the 8-bit sky (204, 230, 255). */
static void sky_yuv(double out[3]) {
    const double R = 204 / 255.0, G = 230 / 255.0, B = 1.0, Yp = 0.2126 * R + 0.7152 * G + 0.0722 * B;
    out[0] = 16.0 + 219.0 * Yp;
    out[1] = 128.0 + 224.0 * (B - Yp) / 1.8556;
    out[2] = 128.0 + 224.0 * (R - Yp) / 1.5748;
}

AMPH_TEST(render, yuv420_in_c_matches_libswscale) {
    /* The converter clips use on a CPU (amph_rgba_to_yuv420) against
       libswscale's conversion of the same drawn frame (BT.709, limited
       range): every luma byte within 1 level (rounding), chroma (a 2 x 2 mean
       against swscale's bilinear filter) within 1 level on average; the
       flat sky gives the formula's values. */
    amph_scene *s = known_scene();
    amph_render_config c = fixed_camera(640, 360);
    amph_err err = {{0}};
    amph_gl *gl = NULL;
    amph_renderer *r = NULL;
    ENSURE(gl_open(&gl, c.platform, &err) == 0 && amph_renderer_open(&r, gl, &c, &err) == 0);
    ENSURE(amph_renderer_draw(r, s, &err) == 0);
    const size_t npx = 640 * 360;
    uint8_t *rgba = malloc(npx * 4);
    ENSURE(rgba != NULL);
    ENSURE(amph_renderer_read_rgba(r, rgba, 640 * 4, &err) == 0);
    amph_mp4 *v = NULL;
    amph_mp4_config mc = amph_mp4_config_default(640, 360, 30);
    null_sink_ctx ns = {0};
    ENSURE(amph_mp4_open_sink(&v, (amph_sink){ns_write_cb, ns_seek_cb, NULL, NULL, &ns}, &mc, &err) == 0);
    amph_yuv_frame ref, mine;
    ENSURE(amph_yuv_frame_alloc(&ref, 640, 360, &err) == 0 && amph_yuv_frame_alloc(&mine, 640, 360, &err) == 0);
    ENSURE(amph_mp4_convert(v, rgba, 640 * 4, &ref, &err) == 0);
    amph_rgba_to_yuv420(rgba, 640 * 4, 640, 360, mine.plane, mine.stride);
    int ymax;
    double cmean, sky[3];
    yuv_diff(mine.plane, mine.stride, ref.plane, ref.stride, 640, 360, &ymax, &cmean);
    fprintf(stderr, "  C converter against libswscale: luma max diff %d, chroma mean diff %.3f\n", ymax, cmean);
    ENSURE(ymax <= 1);
    ENSURE(cmean <= 1.0);
    sky_yuv(sky);
    for (int p = 0; p < 3; p++) ENSURE_NEAR(mine.plane[p][0], sky[p], 0.5 + 1e-9);
    amph_yuv_frame_free(&ref);
    amph_yuv_frame_free(&mine);
    amph_mp4_abort(v);
    free(rgba);
    amph_renderer_close(r);
    amph_gl_close(gl);
    amph_scene_destroy(s);
}

AMPH_TEST(render, yuv420_on_the_gpu_matches_libswscale) {
    /* The shader pass that converts a frame to yuv420p on a GPU, checked
       against libswscale's conversion of the same frame read back as RGBA
       (BT.709, limited range): every luma byte within 1 level (rounding),
       and chroma, which the two filter differently at edges (a 2 x 2 mean
       here, swscale's bilinear), within 1 level on average; a flat colour
       gives the formula's value exactly. */
    amph_scene *s = known_scene();
    amph_render_config c = fixed_camera(640, 360);
    amph_err err = {{0}};
    amph_gl *gl = NULL;
    amph_renderer *r = NULL;
    ENSURE(gl_open(&gl, c.platform, &err) == 0 && amph_renderer_open(&r, gl, &c, &err) == 0);
    ENSURE(amph_renderer_yuv420_ok(r));
    ENSURE(amph_renderer_draw(r, s, &err) == 0);
    const size_t npx = 640 * 360;
    uint8_t *rgba = malloc(npx * 4), *gpu = malloc(npx * 3 / 2);
    ENSURE(rgba && gpu);
    ENSURE(amph_renderer_read_rgba(r, rgba, 640 * 4, &err) == 0);
    ENSURE(amph_renderer_read_yuv420(r, gpu, &err) == 0);
    amph_mp4 *v = NULL;
    amph_mp4_config mc = amph_mp4_config_default(640, 360, 30);
    null_sink_ctx ns = {0};
    ENSURE(amph_mp4_open_sink(&v, (amph_sink){ns_write_cb, ns_seek_cb, NULL, NULL, &ns}, &mc, &err) == 0);
    amph_yuv_frame f;
    ENSURE(amph_yuv_frame_alloc(&f, 640, 360, &err) == 0);
    ENSURE(amph_mp4_convert(v, rgba, 640 * 4, &f, &err) == 0);
    uint8_t *const gp[3] = {gpu, gpu + npx, gpu + npx + npx / 4};
    const int gs[3] = {640, 320, 320};
    int ymax;
    double cmean, sky[3];
    yuv_diff(gp, gs, f.plane, f.stride, 640, 360, &ymax, &cmean);
    if (ymax > 1 || cmean > 1.0) fprintf(stderr, "  luma max diff %d, chroma mean diff %.3f\n", ymax, cmean);
    ENSURE(ymax <= 1);
    ENSURE(cmean <= 1.0);
    sky_yuv(sky);
    for (int p = 0; p < 3; p++) ENSURE_NEAR(gp[p][0], sky[p], 0.5 + 1e-9);
    amph_yuv_frame_free(&f);
    amph_mp4_abort(v);
    free(rgba);
    free(gpu);
    amph_renderer_close(r);
    amph_gl_close(gl);
    amph_scene_destroy(s);
}

AMPH_TEST(render, follow_camera_and_toggles) {
    amph_scene *s = known_scene();
    s->focus = (amph_vec2){-0.06, 0.04}; // the body's centre
    amph_render_config c = fixed_camera(320, 180);
    c.camera_follow = 1;
    c.show_forces = 0, c.show_hud = 0, c.show_trail = 0;
    amph_err err = {{0}};
    uint8_t *img = render(&c, s, &err);
    ENSURE(img != NULL);
    ENSURE(near_rgb(pixel(img, 320, 160, 90), BODY, 2)); // the body at the image centre
    free(img);
    // without the arrow the water under it is plain water
    s->focus = (amph_vec2){0, 0};
    img = render(&c, s, &err);
    ENSURE(img != NULL);
    ENSURE(near_rgb(at_world(img, &c, s, 0.02, -0.05), WATER, 2));
    ENSURE(near_rgb(pixel(img, 320, 3, 3), SKY, 2)); // no HUD
    free(img);
    amph_scene_destroy(s);
}

// Edge coverage: a pixel half covered by the body's edge is a mix of body and
// sky; with aa 0 every pixel is one or the other.
AMPH_TEST(render, edge_coverage_antialiasing) {
    amph_scene *s = known_scene();
    s->narrows = s->nlabels = s->nseries = s->ntrails = 0;
    // left edge of the body at x = -0.08 m -> px = 640 - 0.08 * 1280 / 0.3 = 298.67
    amph_render_config c = fixed_camera(1280, 720);
    c.show_hud = 0;
    amph_err err = {{0}};
    double px, py;
    amph_render_world_to_px(&c, s, -0.08, 0.04, &px, &py);
    int edge_x = (int)px; // pixel 298 spans 298..299; its centre 298.5 is 0.17 px outside
    uint8_t *img = render(&c, s, &err);
    ENSURE(img != NULL);
    const uint8_t *e = pixel(img, 1280, edge_x, py);
    int sky_g = (int)(SKY.g * 255 + 0.5f), body_g = (int)(BODY.g * 255 + 0.5f);
    printf("     edge pixel x %d: (%d,%d,%d)\n", edge_x, e[0], e[1], e[2]);
    ENSURE(e[1] < sky_g - 20 && e[1] > body_g + 20); // between the two colours
    ENSURE(near_rgb(pixel(img, 1280, edge_x - 2, py), SKY, 2));
    ENSURE(near_rgb(pixel(img, 1280, edge_x + 2, py), BODY, 2));
    free(img);
    c.aa = 0;
    img = render(&c, s, &err);
    ENSURE(img != NULL);
    e = pixel(img, 1280, edge_x, py);
    ENSURE(near_rgb(e, SKY, 2) || near_rgb(e, BODY, 2));
    free(img);
    amph_scene_destroy(s);
}

AMPH_TEST(render, msaa4) {
    amph_scene *s = known_scene();
    amph_render_config c = fixed_camera(640, 360);
    c.aa = 4;
    amph_err err = {{0}};
    uint8_t *img = render(&c, s, &err);
    if (!img) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(img != NULL);
    ENSURE(near_rgb(at_world(img, &c, s, -0.06, 0.04), BODY, 2));
    ENSURE(near_rgb(at_world(img, &c, s, 0.0, 0.03), SKY, 2));
    ENSURE(near_rgb(at_world(img, &c, s, 0.1, -0.03), WATER, 2));
    free(img);
    amph_scene_destroy(s);
}

AMPH_TEST(render, text_atlas) {
    amph_text_atlas *a = NULL;
    amph_err err = {{0}};
    int sizes[2] = {17, 13};
    ENSURE(amph_text_atlas_open(&a, NULL, sizes, 2, &err) == 0);
    int w, h;
    const unsigned char *pix = amph_text_atlas_pixels(a, &w, &h);
    long ink = 0;
    for (int i = 0; i < w * h; i++) ink += pix[i] > 128;
    ENSURE(w == 512 && h >= 256 && ink > 5000);
    double asc, desc, lh;
    amph_text_metrics(a, 0, &asc, &desc, &lh);
    ENSURE_RANGE(asc, 10, 20);
    ENSURE(amph_text_layout(a, 0, "\xCF\x89", 0, 0, NULL, NULL) > 5); // omega
    ENSURE(amph_text_layout(a, 0, "WWW", 0, 0, NULL, NULL) > amph_text_layout(a, 0, "iii", 0, 0, NULL, NULL));
    ENSURE(amph_text_layout(a, 1, "abc", 0, 0, NULL, NULL) < amph_text_layout(a, 0, "abc", 0, 0, NULL, NULL));
    amph_text_atlas_close(a);
    ENSURE(amph_text_atlas_open(&a, "/nonexistent/font.ttf", sizes, 2, &err) < 0);
    ENSURE(strstr(err.msg, "/nonexistent/font.ttf") && strstr(err.msg, "fonts-dejavu-core"));
}

/* ---------------------------------------------------------------- PNG */

static int read_png(const char *path, int *w, int *h, uint8_t **rgb) {
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&im, path)) return -1;
    im.format = PNG_FORMAT_RGB;
    *rgb = malloc(PNG_IMAGE_SIZE(im));
    if (!png_image_finish_read(&im, NULL, *rgb, 0, NULL)) {
        free(*rgb);
        png_image_free(&im);
        return -1;
    }
    *w = (int)im.width, *h = (int)im.height;
    return 0;
}

AMPH_TEST(render, png_snapshot_roundtrip) {
    tmpdir t;
    tmp_make(&t);
    ENSURE(t.path[0]);
    amph_scene *s = known_scene();
    amph_render_config c = fixed_camera(640, 360);
    amph_gl *gl = NULL;
    amph_renderer *r = NULL;
    amph_err err = {{0}};
    ENSURE(gl_open(&gl, AMPH_GL_AUTO, &err) == 0);
    ENSURE(amph_renderer_open(&r, gl, &c, &err) == 0);
    char path[128];
    snprintf(path, sizeof path, "%s/still.png", t.path);
    int rc = amph_render_snapshot(r, s, path, &err);
    if (rc) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(rc == 0);
    ENSURE(tmp_count(&t) == 1); // the PNG and no temporary file
    int w = 0, h = 0;
    uint8_t *rgb = NULL;
    ENSURE(read_png(path, &w, &h, &rgb) == 0);
    ENSURE(w == 640 && h == 360);
    double px, py;
    amph_render_world_to_px(&c, s, -0.06, 0.04, &px, &py);
    const uint8_t *p = rgb + ((size_t)py * 640 + (size_t)px) * 3;
    ENSURE(abs(p[0] - 230) <= 2 && abs(p[1] - 51) <= 2 && abs(p[2] - 153) <= 2); // BODY
    free(rgb);
    // overwrite in place: still one file
    ENSURE(amph_render_snapshot(r, s, path, &err) == 0);
    ENSURE(tmp_count(&t) == 1);
    amph_renderer_close(r);
    amph_gl_close(gl);
    amph_scene_destroy(s);
    tmp_remove(&t);
}

AMPH_TEST(render, png_unwritable_paths) {
    tmpdir t;
    tmp_make(&t);
    uint8_t img[16 * 8 * 4];
    memset(img, 200, sizeof img);
    amph_err err = {{0}};
    char path[160], file[160];
    // a missing folder (two levels: only a missing last folder is created)
    snprintf(path, sizeof path, "%s/missing/deeper/still.png", t.path);
    ENSURE(amph_png_write(path, img, 16, 8, 64, &err) < 0);
    printf("     %s\n", err.msg);
    ENSURE(strstr(err.msg, "does not exist") && !exists(path));
    // a path through a regular file
    snprintf(file, sizeof file, "%s/plain", t.path);
    FILE *f = fopen(file, "w");
    ENSURE(f != NULL);
    fclose(f);
    snprintf(path, sizeof path, "%s/plain/still.png", t.path);
    ENSURE(amph_png_write(path, img, 16, 8, 64, &err) < 0);
    printf("     %s\n", err.msg);
    ENSURE(strstr(err.msg, "not a folder") && !exists(path));
    // a folder in the way
    snprintf(path, sizeof path, "%s/dir.png", t.path);
    ENSURE(mkdir(path, 0755) == 0);
    ENSURE(amph_png_write(path, img, 16, 8, 64, &err) < 0 && strstr(err.msg, "folder"));
    ENSURE(tmp_count(&t) == 2); // plain and dir.png only
    tmp_remove(&t);
}

AMPH_TEST(render, png_write_failure_leaves_no_file) {
    tmpdir t;
    tmp_make(&t);
    enum { W = 256, H = 128 };
    uint8_t *img = malloc(W * H * 4);
    test_pattern(img, W, H, 0);
    char path[160];
    snprintf(path, sizeof path, "%s/still.png", t.path);
    amph_err err = {{0}};
    fail_sink fs = {.budget = 5000};
    ENSURE(amph_file_sink_open(&fs.inner, path, &err) == 0);
    ENSURE(tmp_count(&t) == 1); // the temporary file exists while writing
    amph_sink sink = fail_sink_of(&fs);
    ENSURE(amph_png_write_sink(&sink, img, W, H, W * 4, &err) < 0);
    printf("     %s\n", err.msg);
    ENSURE(strstr(err.msg, "No space left on device"));
    sink.finish(sink.ctx, 0, NULL);
    ENSURE(!exists(path) && tmp_count(&t) == 0);
    // the same through memory with room enough: a PNG signature
    fail_sink mem = {.budget = SIZE_MAX};
    sink = fail_sink_of(&mem);
    ENSURE(amph_png_write_sink(&sink, img, W, H, W * 4, &err) == 0);
    ENSURE(mem.size > 100 && !memcmp(mem.buf, "\x89PNG\r\n\x1a\n", 8));
    free(mem.buf);
    free(img);
    tmp_remove(&t);
}

/* ---------------------------------------------------------------- MP4 */

// A 2 s clip (120 frames at 60 fps, 1280x720) through the threaded recorder,
// read back with libavformat.
AMPH_TEST(render, mp4_clip_readback) {
    tmpdir t;
    tmp_make(&t);
    amph_scene *s = known_scene();
    amph_render_config c = fixed_camera(1280, 720);
    amph_gl *gl = NULL;
    amph_renderer *r = NULL;
    amph_recorder *rec = NULL;
    amph_err err = {{0}};
    ENSURE(gl_open(&gl, AMPH_GL_AUTO, &err) == 0);
    ENSURE(amph_renderer_open(&r, gl, &c, &err) == 0);
    char path[160];
    snprintf(path, sizeof path, "%s/clip.mp4", t.path);
    ENSURE(amph_recorder_open(&rec, r, path, NULL, &err) == 0);
    ENSURE(!exists(path)); // only the temporary file until the clip is finished
    double dt = amph_render_frame_dt(&c);
    for (int i = 0; i < 120; i++) {
        s->time = i * dt;
        s->circle[0].c.x = 0.06 + 0.001 * i; // something moves
        int rc = amph_recorder_frame(rec, s, &err);
        if (rc) fprintf(stderr, "  frame %d: %s\n", i, err.msg);
        ENSURE(rc == 0);
    }
    ENSURE(amph_recorder_frames(rec) == 120);
    int rc = amph_recorder_close(rec, &err);
    if (rc) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(rc == 0);
    ENSURE(exists(path) && tmp_count(&t) == 1);
    probe pr;
    ENSURE(probe_mp4(path, &pr) == 0);
    printf("     codec %s %dx%d %s, %lld packets, %.3f s; frame 0 top (%d,%d,%d) bottom (%d,%d,%d)\n",
           avcodec_get_name(pr.codec), pr.width, pr.height, av_get_pix_fmt_name(pr.pix_fmt), (long long)pr.packets,
           pr.duration, pr.first_rgb[0][0], pr.first_rgb[0][1], pr.first_rgb[0][2], pr.first_rgb[1][0],
           pr.first_rgb[1][1], pr.first_rgb[1][2]);
    ENSURE(pr.codec == AV_CODEC_ID_H264);
    ENSURE(pr.width == 1280 && pr.height == 720 && pr.pix_fmt == AV_PIX_FMT_YUV420P);
    ENSURE_RANGE((double)pr.packets, 119, 121);
    ENSURE_NEAR(pr.duration, 2.0, 0.02);
    // decoded frame 0: sky near the top, ground near the bottom (rows not flipped)
    ENSURE(abs(pr.first_rgb[0][0] - 204) <= 8 && abs(pr.first_rgb[0][1] - 230) <= 8 && abs(pr.first_rgb[0][2] - 255) <= 8);
    ENSURE(abs(pr.first_rgb[1][0] - 115) <= 8 && abs(pr.first_rgb[1][1] - 92) <= 8 && abs(pr.first_rgb[1][2] - 64) <= 8);
    amph_renderer_close(r);
    amph_gl_close(gl);
    amph_scene_destroy(s);
    tmp_remove(&t);
}

AMPH_TEST(render, mp4_unwritable_paths_and_odd_sizes) {
    tmpdir t;
    tmp_make(&t);
    amph_mp4 *v = NULL;
    amph_err err = {{0}};
    char path[160], file[160];
    snprintf(path, sizeof path, "%s/missing/deeper/clip.mp4", t.path); // two levels missing
    ENSURE(amph_mp4_open(&v, path, 320, 180, 60, &err) < 0 && v == NULL);
    printf("     %s\n", err.msg);
    ENSURE(strstr(err.msg, "does not exist") && !exists(path));
    snprintf(file, sizeof file, "%s/plain", t.path);
    FILE *f = fopen(file, "w");
    ENSURE(f != NULL);
    fclose(f);
    snprintf(path, sizeof path, "%s/plain/clip.mp4", t.path);
    ENSURE(amph_mp4_open(&v, path, 320, 180, 60, &err) < 0);
    printf("     %s\n", err.msg);
    ENSURE(strstr(err.msg, "not a folder") && !exists(path));
    snprintf(path, sizeof path, "%s/odd.mp4", t.path);
    ENSURE(amph_mp4_open(&v, path, 321, 180, 60, &err) < 0);
    printf("     %s\n", err.msg);
    ENSURE(strstr(err.msg, "even") && !exists(path));
    ENSURE(amph_mp4_open(&v, path, 320, 181, 60, &err) < 0 && strstr(err.msg, "even"));
    amph_mp4_config cfg = amph_mp4_config_default(320, 180, 60);
    cfg.preset = "warpspeed";
    ENSURE(amph_mp4_open_ex(&v, path, &cfg, &err) < 0);
    printf("     %s\n", err.msg);
    ENSURE(!exists(path));
    ENSURE(tmp_count(&t) == 1); // only `plain`
    tmp_remove(&t);
}

// A full disk in the middle of a clip: the write callback fails after 150 kB.
// Every later call fails, and nothing is left at the path, temp file included.
AMPH_TEST(render, mp4_write_failure_mid_clip) {
    tmpdir t;
    tmp_make(&t);
    enum { W = 320, H = 180 };
    uint8_t *img = malloc(W * H * 4);
    char path[160];
    snprintf(path, sizeof path, "%s/clip.mp4", t.path);
    amph_err err = {{0}};
    fail_sink fs = {.budget = 150000};
    ENSURE(amph_file_sink_open(&fs.inner, path, &err) == 0);
    amph_mp4_config cfg = amph_mp4_config_default(W, H, 60);
    amph_mp4 *v = NULL;
    ENSURE(amph_mp4_open_sink(&v, fail_sink_of(&fs), &cfg, &err) == 0);
    int failed_at = -1;
    for (int i = 0; i < 240 && failed_at < 0; i++) {
        test_pattern(img, W, H, i);
        if (amph_mp4_push_rgba(v, img, W * 4, &err)) failed_at = i;
    }
    printf("     failed at frame %d: %s\n", failed_at, err.msg);
    ENSURE(failed_at > 0);
    ENSURE(strstr(err.msg, "No space left on device"));
    ENSURE(amph_mp4_push_rgba(v, img, W * 4, &err) < 0); // stays failed
    ENSURE(amph_mp4_close(v, &err) < 0);                  // close after a failure discards
    ENSURE(!exists(path) && tmp_count(&t) == 0);
    free(img);
    tmp_remove(&t);
}

// The same through the threaded recorder, and abort() of a healthy clip.
AMPH_TEST(render, recorder_failure_and_abort) {
    tmpdir t;
    tmp_make(&t);
    amph_scene *s = known_scene();
    amph_render_config c = fixed_camera(320, 180);
    amph_gl *gl = NULL;
    amph_renderer *r = NULL;
    amph_err err = {{0}};
    ENSURE(gl_open(&gl, AMPH_GL_AUTO, &err) == 0);
    ENSURE(amph_renderer_open(&r, gl, &c, &err) == 0);
    char path[160];
    snprintf(path, sizeof path, "%s/clip.mp4", t.path);
    fail_sink fs = {.budget = 60000};
    ENSURE(amph_file_sink_open(&fs.inner, path, &err) == 0);
    amph_mp4_config cfg = amph_mp4_config_default(320, 180, 60);
    cfg.crf = 0; // lossless: many bytes a frame
    amph_recorder *rec = NULL;
    ENSURE(amph_recorder_open_sink(&rec, r, fail_sink_of(&fs), &cfg, &err) == 0);
    uint8_t *img = malloc(320 * 180 * 4);
    int failed = 0;
    for (int i = 0; i < 300 && !failed; i++) {
        test_pattern(img, 320, 180, i);
        failed = amph_recorder_push_rgba(rec, img, 320 * 4, &err) != 0;
    }
    int rc = amph_recorder_close(rec, &err); // fails whether or not a push saw it first
    printf("     %s\n", err.msg);
    ENSURE(rc < 0 && strstr(err.msg, "No space left on device"));
    ENSURE(!exists(path) && tmp_count(&t) == 0);
    // abort of a clip that was going well
    ENSURE(amph_recorder_open(&rec, r, path, NULL, &err) == 0);
    for (int i = 0; i < 10; i++) ENSURE(amph_recorder_frame(rec, s, &err) == 0);
    amph_recorder_abort(rec);
    ENSURE(!exists(path) && tmp_count(&t) == 0);
    free(img);
    amph_renderer_close(r);
    amph_gl_close(gl);
    amph_scene_destroy(s);
    tmp_remove(&t);
}

/* ---------------------------------------------------------------- general scenes */

// A sloping shore: the water is the polygon the terrain gives (not a
// rectangle), the ground its convex pieces; each pixel is what lies there.
AMPH_TEST(render, terrain_polygons) {
    amph_terrain t;
    memset(&t, 0, sizeof t);
    const double prof[4][2] = {{-0.2, -0.06}, {0.0, -0.06}, {0.1, 0.03}, {0.2, 0.03}};
    t.nprofile = 4;
    memcpy(t.profile, prof, sizeof prof);
    t.base_y = -0.1;
    amph_err err = {{0}};
    ENSURE(amph_terrain_build(&t, &err) == 0 && t.nwater == 1);
    amph_scene *s = amph_scene_create(NULL);
    ENSURE(s != NULL);
    s->sky = SKY, s->water = WATER, s->ground = GROUND;
    s->water_y = 0.0;
    amph_scene_poly *w = amph_scene_add_poly(s->water_poly, &s->nwater, s->caps.water);
    for (int k = 0; k < t.water[0].n; k++) w->p[w->n++] = (amph_vec2){t.water[0].p[k][0], t.water[0].p[k][1]};
    w->convex = 0;
    for (int i = 0; i < t.npieces; i++) {
        amph_scene_poly *g = amph_scene_add_poly(s->ground_poly, &s->nground, s->caps.ground);
        for (int k = 0; k < t.piece[i].n; k++) g->p[g->n++] = (amph_vec2){t.piece[i].p[k][0], t.piece[i].p[k][1]};
        g->fill = GROUND;
    }
    amph_render_config c = fixed_camera(640, 360);
    c.show_hud = 0;
    uint8_t *img = render(&c, s, &err);
    if (!img) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(img != NULL);
    ENSURE(near_rgb(at_world(img, &c, s, -0.05, -0.03), WATER, 3));  // in the pool
    ENSURE(near_rgb(at_world(img, &c, s, 0.09, -0.01), GROUND, 3));  // under the slope, below the waterline
    ENSURE(near_rgb(at_world(img, &c, s, 0.13, 0.02), GROUND, 3));   // the shore above the waterline
    ENSURE(near_rgb(at_world(img, &c, s, 0.13, 0.05), SKY, 3));      // above the shore
    ENSURE(near_rgb(at_world(img, &c, s, 0.05, 0.01), SKY, 3));      // above the water, left of the shore
    ENSURE(near_rgb(at_world(img, &c, s, -0.05, -0.08), GROUND, 3)); // below the pool's floor
    free(img);
    amph_scene_destroy(s);
}

// The lowest row of the chart panel (darker than the sky) in column x.
static int panel_bottom(const uint8_t *img, int w, int x) {
    int last = -1;
    for (int y = 0; y < 200; y++)
        if (pixel(img, w, x, y)[0] < 120 && pixel(img, w, x, y)[1] < 120 && pixel(img, w, x, y)[2] < 140) last = y;
    return last;
}

// Capacities are the scene's own: a 500-point polygon fills, six chart
// series wrap their legend onto more lines (a taller panel), and an arrow
// with no colour of its own takes the palette's.
AMPH_TEST(render, capacities_series_and_palette) {
    amph_scene_caps caps = amph_scene_default_caps();
    caps.poly_pts = 600;
    amph_scene *s = amph_scene_create(&caps);
    amph_scene *two = known_scene();
    ENSURE(s != NULL && two != NULL);
    amph_scene_copy(s, two);
    s->narrows = 0;
    amph_scene_poly *p = amph_scene_add_poly(s->poly, &s->npolys, s->caps.polys);
    ENSURE(p && p->cap == 600);
    for (int k = 0; k < 500; k++)
        p->p[p->n++] = (amph_vec2){0.03 + 0.015 * cos(2 * M_PI * k / 500), 0.05 + 0.015 * sin(2 * M_PI * k / 500)};
    p->fill = BODY;
    p->convex = 0;
    for (int k = 2; k < 6; k++) {
        amph_scene_series *se = &s->series[s->nseries++];
        *se = (amph_scene_series){0, se->cap, se->t, se->v, {0.5f, 0.9f, 0.3f, 1}, "", ""};
        snprintf(se->name, sizeof se->name, "series number %d", k);
        snprintf(se->unit, sizeof se->unit, "m/s");
        se->n = two->series[0].n;
        memcpy(se->t, two->series[0].t, (size_t)se->n * sizeof *se->t);
        memcpy(se->v, two->series[0].v, (size_t)se->n * sizeof *se->v);
    }
    s->narrows = 1;
    s->arrow[0] = (amph_scene_arrow){{-0.1, 0.02}, {0.0, 0.1}, AMPH_ARROW_BUOY, {0, 0, 0, 0}};
    amph_render_config c = fixed_camera(1280, 720);
    amph_err err = {{0}};
    uint8_t *img = render(&c, s, &err), *img2 = render(&c, two, &err);
    ENSURE(img != NULL && img2 != NULL);
    ENSURE(near_rgb(at_world(img, &c, s, 0.03, 0.05), BODY, 2));
    ENSURE(near_rgb(at_world(img, &c, s, 0.03, 0.068), SKY, 2));
    ENSURE(near_rgb(at_world(img, &c, s, -0.1, 0.045), amph_arrow_color(AMPH_ARROW_BUOY), 40));
    int x = 1280 - 12 - 384 + 4; // inside the chart panel's left edge
    int b6 = panel_bottom(img, 1280, x), b2 = panel_bottom(img2, 1280, x);
    if (!(b6 > b2 + 8)) fprintf(stderr, "  panel bottom %d px with 6 series, %d with 2\n", b6, b2);
    ENSURE(b2 > 100 && b6 > b2 + 8);
    free(img);
    free(img2);
    amph_scene_destroy(s);
    amph_scene_destroy(two);
}

/* ---------------------------------------------------------------- explanations and layout */

/// Faults in a frame's layout (amph_renderer_boxes), each printed: a box not
/// inside the w x h frame, two boxes placed on their own that overlap, a
/// text not inside its panel. Shared with test_film.c.
int amph_layout_faults(const amph_render_box *b, int n, int w, int h);

int amph_layout_faults(const amph_render_box *b, int n, int w, int h) {
    int faults = 0;
    for (int i = 0; i < n; i++) {
        const amph_render_box *p = &b[i];
        if (!(p->x0 < p->x1 && p->y0 < p->y1 && p->x0 >= 0 && p->y0 >= 0 && p->x1 <= w && p->y1 <= h)) {
            fprintf(stderr, "  %dx%d: %s box %d (%.1f, %.1f)-(%.1f, %.1f) is not inside the frame\n", w, h,
                    amph_render_box_name(p->kind), i, p->x0, p->y0, p->x1, p->y1);
            faults++;
        }
        if (p->parent >= 0) {
            const amph_render_box *q = p->parent < n ? &b[p->parent] : NULL;
            if (!q || q->parent >= 0 || p->x0 < q->x0 - 1e-6 || p->y0 < q->y0 - 1e-6 || p->x1 > q->x1 + 1e-6 ||
                p->y1 > q->y1 + 1e-6) {
                fprintf(stderr, "  %dx%d: text %d (%.1f, %.1f)-(%.1f, %.1f) is not inside its %s\n", w, h, i, p->x0,
                        p->y0, p->x1, p->y1, q ? amph_render_box_name(q->kind) : "panel");
                faults++;
            }
            continue;
        }
        for (int j = i + 1; j < n; j++) {
            const amph_render_box *o = &b[j];
            if (o->parent >= 0 || !(p->x0 < o->x1 && o->x0 < p->x1 && p->y0 < o->y1 && o->y0 < p->y1)) continue;
            fprintf(stderr, "  %dx%d: %s (%.1f, %.1f)-(%.1f, %.1f) overlaps %s (%.1f, %.1f)-(%.1f, %.1f)\n", w, h,
                    amph_render_box_name(p->kind), p->x0, p->y0, p->x1, p->y1, amph_render_box_name(o->kind), o->x0,
                    o->y0, o->x1, o->y1);
            faults++;
        }
    }
    return faults;
}

// The known scene with what the explanations are about: an arrow of each
// kind, two feet (front at +x) in the water, and six chart series.
static amph_scene *explained_scene(void) {
    amph_scene *s = known_scene();
    s->narrows = 0;
    for (int k = 0; k < AMPH_ARROW_KINDS; k++)
        s->arrow[s->narrows++] =
            (amph_scene_arrow){{0.04, -0.01}, {k % 2 ? 0.0 : 0.004, k % 2 ? 0.03 : 0.0}, k, {0, 0, 0, 0}};
    const char *names[2] = {"front", "hind"};
    for (int i = 0; i < 2; i++) {
        amph_scene_foot *f = &s->foot[s->nfeet++];
        double x = i ? -0.05 : 0.04;
        *f = (amph_scene_foot){{x, -0.005}, {x, -0.015}, {x + 0.007, 0.005}, {i ? -0.2 : 0.25, 0.1}, 1, "",
                               {0, 0, 0, 0}};
        snprintf(f->name, sizeof f->name, "%s", names[i]);
        f->color = i ? (amph_rgba){0.55f, 0.20f, 0.85f, 1} : (amph_rgba){0.95f, 0.35f, 0.10f, 1};
    }
    for (int k = 2; k < 6; k++) {
        amph_scene_series *se = &s->series[s->nseries++];
        *se = (amph_scene_series){s->series[0].n, se->cap, se->t, se->v, {0.5f, 0.9f, 0.3f, 1}, "", ""};
        snprintf(se->name, sizeof se->name, "series number %d", k);
        memcpy(se->t, s->series[0].t, (size_t)se->n * sizeof *se->t);
        memcpy(se->v, s->series[0].v, (size_t)se->n * sizeof *se->v);
    }
    return s;
}

static const int k_sizes[4][2] = {{640, 360}, {1280, 720}, {1920, 1080}, {720, 1280}};
#define LONG_CAPTION "Drag on the feet is larger backward than forward, so the robot swims forward, as the paper says"

// Draws s at w x h with cfg's switches and counts the boxes of each kind
// in seen; the smallest text's height in *text_h. 0, or -1 on an error.
static int draw_counting(amph_gl *gl, amph_render_config c, const amph_scene *s, int seen[AMPH_BOX_KINDS],
                         double *text_h, int *faults) {
    amph_err err = {{0}};
    amph_renderer *r = NULL;
    if (amph_renderer_open(&r, gl, &c, &err) || amph_renderer_draw(r, s, &err)) {
        fprintf(stderr, "  %s\n", err.msg);
        amph_renderer_close(r);
        return -1;
    }
    int n;
    const amph_render_box *b = amph_renderer_boxes(r, &n);
    memset(seen, 0, sizeof(int) * AMPH_BOX_KINDS);
    *text_h = 1e9;
    for (int k = 0; k < n; k++) {
        seen[b[k].kind]++;
        if (b[k].kind >= AMPH_BOX_FOOT_LABEL) *text_h = fmin(*text_h, b[k].y1 - b[k].y0);
    }
    *faults = amph_layout_faults(b, n, c.width, c.height);
    amph_renderer_close(r);
    return 0;
}

AMPH_TEST(render, layout_fits_640x360_to_1080p_and_portrait) {
    /* Everything on (a caption too long for the smaller frames, a clip at a
       quarter speed, six chart series): at each size every panel and label
       is drawn, inside the frame, overlapping nothing, its texts inside it,
       no text under 11 px tall. */
    amph_scene *s = explained_scene();
    amph_err err = {{0}};
    amph_gl *gl = NULL;
    ENSURE(gl_open(&gl, AMPH_GL_AUTO, &err) == 0);
    for (int i = 0; i < 4; i++) {
        amph_render_config c = fixed_camera(k_sizes[i][0], k_sizes[i][1]);
        c.show_rel_velocity = 1;
        c.clip_speed = 0.25;
        c.caption = LONG_CAPTION;
        int seen[AMPH_BOX_KINDS], faults;
        double text_h;
        ENSURE(draw_counting(gl, c, s, seen, &text_h, &faults) == 0);
        printf("     %dx%d: %d texts in panels, %d mark numbers, smallest text %.1f px\n", c.width, c.height,
               seen[AMPH_BOX_TEXT], seen[AMPH_BOX_MARK_LABEL], text_h);
        ENSURE(faults == 0);
        for (int k = AMPH_BOX_HUD; k <= AMPH_BOX_CAPTION; k++) {
            if (seen[k] != 1)
                fprintf(stderr, "  %dx%d: %d %s panels\n", c.width, c.height, seen[k], amph_render_box_name(k));
            ENSURE(seen[k] == 1);
        }
        ENSURE(seen[AMPH_BOX_FOOT_LABEL] == 2 && seen[AMPH_BOX_LABEL] == 1 && seen[AMPH_BOX_MARK_LABEL] >= 2);
        ENSURE(text_h >= 11.0);
    }
    amph_gl_close(gl);
    amph_scene_destroy(s);
}

AMPH_TEST(render, explanations_switch_on_and_off) {
    /* Each switch takes its part away; the speed marker shows only for a
       clip at a speed other than 1, the caption only when there is one. */
    amph_scene *s = explained_scene();
    amph_err err = {{0}};
    amph_gl *gl = NULL;
    ENSURE(gl_open(&gl, AMPH_GL_AUTO, &err) == 0);
    amph_render_config c = fixed_camera(1280, 720);
    int seen[AMPH_BOX_KINDS], faults;
    double text_h;
    ENSURE(draw_counting(gl, c, s, seen, &text_h, &faults) == 0 && faults == 0);
    ENSURE(seen[AMPH_BOX_LEGEND] == 1 && seen[AMPH_BOX_FORWARD] == 1 && seen[AMPH_BOX_FOOT_LABEL] == 2);
    ENSURE(seen[AMPH_BOX_MARK_LABEL] >= 3 && seen[AMPH_BOX_SPEED] == 0 && seen[AMPH_BOX_CAPTION] == 0);
    int legend_texts = seen[AMPH_BOX_TEXT];
    c.show_rel_velocity = 1; /* one more line in the legend */
    ENSURE(draw_counting(gl, c, s, seen, &text_h, &faults) == 0 && faults == 0);
    ENSURE(seen[AMPH_BOX_TEXT] == legend_texts + 1);
    c = fixed_camera(1280, 720);
    c.show_legend = c.show_labels = c.show_forward = c.show_marks = 0;
    c.clip_speed = 4.0;
    c.caption = "";
    ENSURE(draw_counting(gl, c, s, seen, &text_h, &faults) == 0 && faults == 0);
    ENSURE(seen[AMPH_BOX_LEGEND] == 0 && seen[AMPH_BOX_FORWARD] == 0 && seen[AMPH_BOX_FOOT_LABEL] == 0);
    ENSURE(seen[AMPH_BOX_MARK_LABEL] == 0 && seen[AMPH_BOX_SPEED] == 1 && seen[AMPH_BOX_CAPTION] == 0);
    c.show_speed = 0;
    c.caption = "hello";
    ENSURE(draw_counting(gl, c, s, seen, &text_h, &faults) == 0 && faults == 0);
    ENSURE(seen[AMPH_BOX_SPEED] == 0 && seen[AMPH_BOX_CAPTION] == 1);
    /* no arrows drawn, no legend */
    c = fixed_camera(1280, 720);
    c.show_forces = 0;
    ENSURE(draw_counting(gl, c, s, seen, &text_h, &faults) == 0 && faults == 0 && seen[AMPH_BOX_LEGEND] == 0);
    c.clip_speed = 0.0;
    ENSURE(amph_render_config_check(&c, &err) < 0 && strstr(err.msg, "clip speed"));
    amph_gl_close(gl);
    amph_scene_destroy(s);
}
