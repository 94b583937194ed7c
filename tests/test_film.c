// SPDX-License-Identifier: MIT
// Filming the simulated robot: a frame of the real scene checked pixel by
// pixel, and the console's `snapshot` and `record` writing files (or, into a
// path that cannot be written, failing and leaving nothing behind).
#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "amph_sim.h"
#include "compiled.h"
#include "console.h"
#include "film.h"
#include "ensure.h"
#include "render_draw.h"
#include "render_egl.h"

static const uint8_t *px_at(const uint8_t *img, const amph_render_config *c, const amph_scene *s, double x, double y) {
    double px, py;
    amph_render_world_to_px(c, s, x, y, &px, &py);
    int ix = (int)floor(px), iy = (int)floor(py);
    if (ix < 0) ix = 0;
    if (iy < 0) iy = 0;
    if (ix >= c->width) ix = c->width - 1;
    if (iy >= c->height) iy = c->height - 1;
    return img + 4 * ((size_t)iy * (size_t)c->width + (size_t)ix);
}

static int near(const uint8_t *p, amph_rgba c, int tol) {
    int r = (int)lround(c.r * 255), g = (int)lround(c.g * 255), b = (int)lround(c.b * 255);
    int ok = abs(p[0] - r) <= tol && abs(p[1] - g) <= tol && abs(p[2] - b) <= tol;
    if (!ok) fprintf(stderr, "  pixel %d %d %d, expected %d %d %d (+-%d)\n", p[0], p[1], p[2], r, g, b, tol);
    return ok;
}

AMPH_TEST(film, frame_of_the_floating_robot) {
    /* The robot floating at rest (motor still, so that each foot carries half
       the weight), drawn by the real renderer and read back: sky above the
       waterline, water below it, the motor's colour on the motor, the
       buoyancy arrow's colour on its shaft. */
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = 0.0;
    amph_err e;
    amph_model s_cm;
    amph_sim *s = sim_from(&m, &s_cm, &e);
    ENSURE(s != NULL);
    ENSURE(amph_sim_run(s, 2.0, NULL, &e) == 0);
    amph_scene *sc = amph_scene_create(NULL); /* scenes are made with their capacities now */
    amph_scene_opts o = {1, 0.0, 1.0, 0.045};
    amph_scene_fill(s, NULL, &o, sc); /* the world's own compiled model; camera.y was a model field */
    amph_state st;
    amph_sim_state(s, &st);

    amph_gl *gl = NULL;
    int rc = amph_gl_open(&gl, AMPH_GL_AUTO, &e);
    if (rc < 0) fprintf(stderr, "%s\n", e.msg);
    ENSURE(rc == 0);
    amph_render_config cfg = amph_render_config_default();
    cfg.show_hud = cfg.show_chart = 0;
    cfg.camera_follow = 1;
    amph_renderer *r = NULL;
    ENSURE(amph_renderer_open(&r, gl, &cfg, &e) == 0);
    uint8_t *img = malloc((size_t)cfg.width * (size_t)cfg.height * 4);
    ENSURE(img != NULL);
    ENSURE(amph_renderer_draw(r, sc, &e) == 0 && amph_renderer_read_rgba(r, img, (size_t)cfg.width * 4, &e) == 0);

    int ok = near(px_at(img, &cfg, sc, st.com_x, 0.115), sc->sky, 6) &&          /* above the robot */
             near(px_at(img, &cfg, sc, st.com_x, -0.030), sc->water, 6);         /* below the feet */
    /* the motor disc (4 mm radius), 2.5 mm from the axis away from the crank */
    double ex = sc->circle[1].c.x - sc->circle[0].c.x, ey = sc->circle[1].c.y - sc->circle[0].c.y, el = hypot(ex, ey);
    ok = ok && near(px_at(img, &cfg, sc, sc->circle[0].c.x - 0.0025 * ex / el, sc->circle[0].c.y - 0.0025 * ey / el),
                    sc->circle[0].fill, 10);
    /* the longer buoyancy arrow (the two carry the weight, 0.074 N, so it is
       0.037 N * 0.5 m/N = 18 mm long or more): a point 60 % up its shaft,
       above the waterline where the water tint does not cover it */
    const amph_scene_arrow *buoy = NULL;
    for (int i = 0; i < sc->narrows; i++)
        if (sc->arrow[i].kind == AMPH_ARROW_BUOY && (!buoy || sc->arrow[i].f.y > buoy->f.y)) buoy = &sc->arrow[i];
    ok = ok && buoy != NULL;
    if (buoy) {
        double len = buoy->f.y * cfg.force_scale;
        if (!(len > 0.012)) fprintf(stderr, "  buoyancy arrow %.4f m long\n", len);
        ok = ok && len > 0.012 && near(px_at(img, &cfg, sc, buoy->at.x, buoy->at.y + 0.6 * len), buoy->color, 40);
    }
    free(img);
    amph_renderer_close(r);
    amph_gl_close(gl);
    amph_sim_destroy(s);
    amph_scene_destroy(sc);
    ENSURE(ok);
}

/* ---------------------------------------------------------------- console */

static int file_size(const char *p) {
    struct stat st;
    return stat(p, &st) == 0 ? (int)st.st_size : -1;
}

static int entries(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
    closedir(d);
    return n;
}

static char *slurp(FILE *f) {
    static char buf[8192];
    fflush(f);
    rewind(f);
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    rewind(f);
    if (ftruncate(fileno(f), 0) != 0) buf[0] = '\0';
    return buf;
}

AMPH_TEST(film, snapshot_and_record_write_files) {
    char dir[] = "/tmp/amph_film_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    FILE *out = tmpfile(), *err = tmpfile();
    amph_console *c = amph_console_create(out, err);
    ENSURE(c != NULL && amph_film_register(c, NULL) == 0); /* the film is a module now */
    char cmd[512], png[160], mp4[160];
    snprintf(png, sizeof png, "%s/frame.png", dir);
    snprintf(mp4, sizeof mp4, "%s/clip.mp4", dir);
    /* 0.5 s real time then 0.25 s at quarter speed: 30 + 60 = 90 frames */
    snprintf(cmd, sizeof cmd,
             "set render.width 320; set render.height 180; set motor.omega 34; run 0.5; snapshot %s;"
             "record start %s; run 0.5; set record.speed 0.25; run 0.25; record stop",
             png, mp4);
    int rc = amph_console_exec(c, cmd, "-c");
    if (rc != 0) fprintf(stderr, "%s", slurp(err));
    ENSURE(rc == 0);
    const char *text = slurp(out);
    ENSURE(strstr(text, "snapshot: wrote ") && strstr(text, "(320x180, t = 0.500 s)"));
    ENSURE(strstr(text, "record: wrote ") && strstr(text, "(90 frames, 1.50 s at 60 fps)"));
    ENSURE(file_size(png) > 1000 && file_size(mp4) > 1000);
    ENSURE(entries(dir) == 2); /* no temporary file left */
    amph_console_destroy(c);
    fclose(out);
    fclose(err);
    remove(png);
    remove(mp4);
    rmdir(dir);
}

AMPH_TEST(film, unwritable_paths_leave_nothing) {
    /* Tests run as root, so permissions prove nothing: a folder that is
       missing two levels deep, and a path through a regular file. */
    char dir[] = "/tmp/amph_film_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char file[160];
    snprintf(file, sizeof file, "%s/plain", dir);
    FILE *f = fopen(file, "w");
    ENSURE(f != NULL);
    fclose(f);
    static const char *const cmds[][2] = {{"snapshot", "/no/such/frame.png"}, {"snapshot", "/plain/frame.png"},
                                          {"record", "/no/such/clip.mp4 0.1"}, {"record", "/plain/clip.mp4 0.1"},
                                          {"record start", "/plain/clip.mp4"}};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        FILE *out = tmpfile(), *err = tmpfile();
        amph_console *c = amph_console_create(out, err);
        ENSURE(c != NULL && amph_film_register(c, NULL) == 0); /* the film is a module now */
        char cmd[256];
        snprintf(cmd, sizeof cmd, "set render.width 64; set render.height 36; %s %s%s", cmds[i][0], dir, cmds[i][1]);
        int rc = amph_console_exec(c, cmd, "-c");
            const char *msg = slurp(err);
        int one_line = strchr(msg, '\n') == msg + strlen(msg) - 1;
        if (rc == 0 || !one_line || !strstr(msg, "cannot")) fprintf(stderr, "  %s -> rc %d, '%s'\n", cmd, rc, msg);
        amph_console_destroy(c);
        fclose(out);
        fclose(err);
        ENSURE(rc != 0 && one_line && strstr(msg, "-c: ") == msg);
    }
    ENSURE(entries(dir) == 1); /* only the regular file */
    remove(file);
    rmdir(dir);
}

/* What a tap saw of frames 0..7: the time and the eccentric's disc. */
typedef struct tap_log {
    int n;
    double t[8];
    amph_vec2 ecc[8];
} tap_log;

static void tap(void *ctx, long frame, const amph_scene *shown) {
    tap_log *l = ctx;
    if (frame < 0 || frame >= 8 || shown->ncircles < 2) return;
    l->t[frame] = shown->time;
    l->ecc[frame] = shown->circle[1].c; /* motor disc, eccentric disc, axis dot */
    if (frame + 1 > l->n) l->n = (int)frame + 1;
}

AMPH_TEST(film, frames_between_steps_are_interpolated) {
    /* At 60 fps and sim.dt 1 ms, frame 1 shows t = 1/60 s, two thirds of the
       way from step 16 to step 17: the eccentric drawn there must be the
       straight-line mix of its positions at those steps (found in a second,
       identical world), not either step's (they lie 0.85 mm apart at
       34 rad/s). */
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = 34.0;
    amph_model cm;
    amph_err e;
    amph_sim *twin = sim_from(&m, &cm, &e);
    ENSURE(twin != NULL);
    double ex[20], ey[20];
    for (int k = 0; k < 20; k++) {
        amph_sim_eccentric(twin, &ex[k], &ey[k]); /* the state after k steps */
        ENSURE(amph_sim_step(twin, &e) == 0);
    }
    amph_sim_destroy(twin);

    char dir[] = "/tmp/amph_film_XXXXXX", path[64];
    ENSURE(mkdtemp(dir) != NULL);
    snprintf(path, sizeof path, "%s/clip.mp4", dir);
    amph_sim *s = sim_from(&m, &cm, &e);
    amph_film *f = amph_film_create();
    ENSURE(s != NULL && f != NULL);
    amph_view v;
    amph_view_default(&v);
    v.render_width = 64, v.render_height = 36;
    tap_log log = {0};
    amph_film_set_tap(f, tap, &log);
    int rc = amph_film_start(f, &v, path, &e);
    if (rc != 0) fprintf(stderr, "  %s\n", e.msg);
    ENSURE(rc == 0);
    ENSURE(amph_film_begin_run(f, s, &v, &e) == 0);
    ENSURE(amph_sim_run_observed(s, 0.1, NULL, amph_film_observe, f, &e) == 0);
    amph_film_end_run(f, s);
    ENSURE(amph_film_stop(f, &e) == 0);
    amph_film_destroy(f);
    amph_sim_destroy(s);
    remove(path);
    rmdir(dir);

    ENSURE(log.n >= 3);
    ENSURE_NEAR(log.t[1], 1.0 / 60.0, 1e-12);
    ENSURE_NEAR(log.t[2], 2.0 / 60.0, 1e-12);
    const double u = (1.0 / 60.0 - 0.016) / 0.001;
    ENSURE_NEAR(log.ecc[1].x, ex[16] + u * (ex[17] - ex[16]), 1e-9);
    ENSURE_NEAR(log.ecc[1].y, ey[16] + u * (ey[17] - ey[16]), 1e-9);
    ENSURE(hypot(log.ecc[1].x - ex[17], log.ecc[1].y - ey[17]) > 1e-4);
    ENSURE(hypot(log.ecc[1].x - ex[16], log.ecc[1].y - ey[16]) > 1e-4);
}

/* Every frame's time, from a tap. */
typedef struct time_log {
    int n;
    double t[256];
} time_log;

static void tap_time(void *ctx, long frame, const amph_scene *shown) {
    time_log *l = ctx;
    if (frame >= 0 && frame < 256) l->t[frame] = shown->time, l->n = (int)frame + 1;
}

AMPH_TEST(film, record_speed_per_run) {
    /* A quarter-speed run of 0.25 s then a real-time run of 0.5 s: 60 frames
       at 0.25 k / 60 s, then 30 at 0.25 + (k - 60) / 60 s; 90 in all. */
    FILE *out = tmpfile(), *err = tmpfile();
    amph_console *c = amph_console_create(out, err);
    ENSURE(c != NULL && amph_film_register(c, NULL) == 0);
    time_log log = {0};
    amph_film_set_tap(amph_console_module_ctx(c, "film"), tap_time, &log);
    char dir[] = "/tmp/amph_film_XXXXXX", cmd[256];
    ENSURE(mkdtemp(dir) != NULL);
    snprintf(cmd, sizeof cmd,
             "set render.width 64; set render.height 36; record start %s/c.mp4; set record.speed 0.25; run 0.25; "
             "set record.speed 1; run 0.5; record stop",
             dir);
    int rc = amph_console_exec(c, cmd, "-c");
    if (rc != 0) fprintf(stderr, "%s", slurp(err));
    ENSURE(rc == 0);
    ENSURE(strstr(slurp(out), "(90 frames, 1.50 s at 60 fps)") != NULL);
    ENSURE(log.n == 90);
    int bad = 0;
    for (int k = 0; k < log.n; k++) {
        double want = k <= 60 ? 0.25 * k / 60.0 : 0.25 + (k - 60) / 60.0;
        if (fabs(log.t[k] - want) > 1e-9) bad++;
    }
    ENSURE(bad == 0);
    amph_console_destroy(c);
    fclose(out);
    fclose(err);
    snprintf(cmd, sizeof cmd, "%s/c.mp4", dir);
    remove(cmd);
    rmdir(dir);
}

/* ---------------------------------------------------------------- explanations */

/// In test_render.c: faults in a frame's layout, each printed.
int amph_layout_faults(const amph_render_box *b, int n, int w, int h);

/* How many boxes of `kind` the film's last frame had. */
static int boxes_of(amph_console *c, int kind) {
    const amph_renderer *r = amph_film_renderer(amph_console_module_ctx(c, "film"));
    int n = 0, count = 0;
    const amph_render_box *b = r ? amph_renderer_boxes(r, &n) : NULL;
    for (int i = 0; i < n; i++) count += b[i].kind == kind;
    return count;
}

/* Runs cmd in console c; 0, or the error printed and -1. */
static int exec_ok(amph_console *c, FILE *err, const char *cmd) {
    if (amph_console_exec(c, cmd, "-c") == 0) return 0;
    fprintf(stderr, "  %s: %s", cmd, slurp(err));
    return -1;
}

AMPH_TEST(film, view_rows_of_the_explanations) {
    /* The rows exist with their defaults: legend, labels, forward arrow,
       distance marks and the slow-motion marker on, velocity arrows off. */
    static const struct {
        const char *name;
        double def;
        size_t off;
    } rows[] = {{"render.legend", 1, offsetof(amph_view, render_legend)},
                {"render.labels", 1, offsetof(amph_view, render_labels)},
                {"render.forward", 1, offsetof(amph_view, render_forward)},
                {"render.marks", 1, offsetof(amph_view, render_marks)},
                {"render.rel_velocity", 0, offsetof(amph_view, render_rel_velocity)},
                {"render.slowmo", 1, offsetof(amph_view, render_slowmo)}};
    amph_view v;
    amph_view_default(&v);
    const amph_param *t = amph_view_params();
    for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
        const amph_param *p = NULL;
        for (size_t i = 0; i < amph_view_param_count(); i++)
            if (!strcmp(t[i].name, rows[k].name)) p = &t[i];
        if (!p) fprintf(stderr, "  no view row %s\n", rows[k].name);
        ENSURE(p != NULL && p->kind == AMPH_BOOL && p->def == rows[k].def && p->offset == rows[k].off);
        ENSURE(*(const int *)(const void *)((const char *)&v + rows[k].off) == (int)rows[k].def);
    }
}

AMPH_TEST(film, robot_frames_are_explained_at_four_sizes) {
    /* The real robot, swimming, at 640x360, 1280x720, 1920x1080 and
       720x1280, and at 1280x360 and 640x180 (a side-by-side's tiles), with
       every explanation on: the panels, the feet's names and the marks'
       numbers all inside the frame and clear of each other, and no panel
       over the robot. */
    FILE *out = tmpfile(), *err = tmpfile();
    amph_console *c = amph_console_create(out, err);
    ENSURE(c != NULL && amph_film_register(c, NULL) == 0);
    char dir[] = "/tmp/amph_film_XXXXXX", cmd[512];
    ENSURE(mkdtemp(dir) != NULL);
    ENSURE(exec_ok(c, err, "set motor.omega 34; run 1.5; set render.rel_velocity 1; caption the feet push back") == 0);
    /* and the short, wide frames of a side-by-side's tiles */
    static const int sizes[6][2] = {{640, 360}, {1280, 720}, {1920, 1080}, {720, 1280}, {1280, 360}, {640, 180}};
    for (int i = 0; i < 6; i++) {
        snprintf(cmd, sizeof cmd, "set render.width %d; set render.height %d; snapshot %s/f.png", sizes[i][0],
                 sizes[i][1], dir);
        ENSURE(exec_ok(c, err, cmd) == 0);
        int n;
        const amph_render_box *b = amph_renderer_boxes(amph_film_renderer(amph_console_module_ctx(c, "film")), &n);
        ENSURE(amph_layout_faults(b, n, sizes[i][0], sizes[i][1]) == 0);
        const int panels[] = {AMPH_BOX_HUD, AMPH_BOX_CHART, AMPH_BOX_LEGEND, AMPH_BOX_SCALE, AMPH_BOX_FORWARD,
                              AMPH_BOX_CAPTION};
        for (size_t k = 0; k < sizeof panels / sizeof panels[0]; k++) {
            if (boxes_of(c, panels[k]) != 1)
                fprintf(stderr, "  %dx%d: no %s\n", sizes[i][0], sizes[i][1], amph_render_box_name(panels[k]));
            ENSURE(boxes_of(c, panels[k]) == 1);
        }
        ENSURE(boxes_of(c, AMPH_BOX_FOOT_LABEL) == 2 && boxes_of(c, AMPH_BOX_MARK_LABEL) >= 2);
        ENSURE(boxes_of(c, AMPH_BOX_SPEED) == 0); /* a still */
        /* and no panel covers the robot */
        double rb[4];
        ENSURE(amph_renderer_robot_box(amph_film_renderer(amph_console_module_ctx(c, "film")), rb) == 0);
        for (int k = 0; k < n; k++) {
            if (b[k].parent >= 0 || b[k].kind > AMPH_BOX_CAPTION) continue;
            const int meets = b[k].x0 < rb[2] && rb[0] < b[k].x1 && b[k].y0 < rb[3] && rb[1] < b[k].y1;
            if (meets)
                fprintf(stderr, "  %dx%d: the %s covers the robot\n", sizes[i][0], sizes[i][1],
                        amph_render_box_name(b[k].kind));
            ENSURE(!meets);
        }
    }
    amph_console_destroy(c);
    fclose(out);
    fclose(err);
    snprintf(cmd, sizeof cmd, "%s/f.png", dir);
    remove(cmd);
    rmdir(dir);
}

AMPH_TEST(film, caption_comes_and_goes) {
    /* `caption TEXT` shows on the frames that follow until `caption` alone
       clears it; a caption too long is refused and keeps the one before. */
    FILE *out = tmpfile(), *err = tmpfile();
    amph_console *c = amph_console_create(out, err);
    ENSURE(c != NULL && amph_film_register(c, NULL) == 0);
    amph_film *f = amph_console_module_ctx(c, "film");
    char dir[] = "/tmp/amph_film_XXXXXX", cmd[512];
    ENSURE(mkdtemp(dir) != NULL);
    snprintf(cmd, sizeof cmd, "set render.width 640; set render.height 360; snapshot %s/a.png", dir);
    ENSURE(exec_ok(c, err, cmd) == 0 && boxes_of(c, AMPH_BOX_CAPTION) == 0);
    ENSURE(exec_ok(c, err, "caption The feet   push \"back; harder\"") == 0);
    ENSURE(!strcmp(amph_film_caption(f), "The feet push back; harder"));
    snprintf(cmd, sizeof cmd, "snapshot %s/a.png", dir);
    ENSURE(exec_ok(c, err, cmd) == 0 && boxes_of(c, AMPH_BOX_CAPTION) == 1);
    ENSURE(exec_ok(c, err, cmd) == 0 && boxes_of(c, AMPH_BOX_CAPTION) == 1); /* until replaced */
    char longer[300];
    memset(longer, 'x', sizeof longer - 1);
    longer[sizeof longer - 1] = '\0';
    snprintf(cmd, sizeof cmd, "caption %s", longer);
    ENSURE(amph_console_exec(c, cmd, "-c") != 0 && strstr(slurp(err), "caption is longer than"));
    ENSURE(!strcmp(amph_film_caption(f), "The feet push back; harder"));
    snprintf(cmd, sizeof cmd, "caption; snapshot %s/a.png", dir);
    ENSURE(exec_ok(c, err, cmd) == 0 && boxes_of(c, AMPH_BOX_CAPTION) == 0 && amph_film_caption(f)[0] == '\0');
    amph_console_destroy(c);
    fclose(out);
    fclose(err);
    snprintf(cmd, sizeof cmd, "%s/a.png", dir);
    remove(cmd);
    rmdir(dir);
}

/* Which frames of a clip had the speed marker and the caption. */
typedef struct marker_log {
    amph_film *film;
    int n, speed[64], caption[64];
} marker_log;

static void tap_markers(void *ctx, long frame, const amph_scene *shown) {
    (void)shown;
    marker_log *l = ctx;
    if (frame < 0 || frame >= 64) return;
    int n;
    const amph_render_box *b = amph_renderer_boxes(amph_film_renderer(l->film), &n);
    l->speed[frame] = l->caption[frame] = 0;
    for (int i = 0; i < n; i++) {
        l->speed[frame] += b[i].kind == AMPH_BOX_SPEED;
        l->caption[frame] += b[i].kind == AMPH_BOX_CAPTION;
    }
    l->n = (int)frame + 1;
}

AMPH_TEST(film, slow_motion_marker_exactly_where_record_speed_is_not_1) {
    /* At 20 fps: 0.1 s at a quarter speed is frames 0-7, marked; 0.1 s in
       real time is frames 8-9, not marked; a caption set between the runs
       is on frames 8-9 only. A still at record.speed 0.25 is not marked, and
       render.slowmo 0 takes the marker away. */
    FILE *out = tmpfile(), *err = tmpfile();
    amph_console *c = amph_console_create(out, err);
    ENSURE(c != NULL && amph_film_register(c, NULL) == 0);
    marker_log log = {amph_console_module_ctx(c, "film"), 0, {0}, {0}};
    amph_film_set_tap(log.film, tap_markers, &log);
    char dir[] = "/tmp/amph_film_XXXXXX", cmd[512];
    ENSURE(mkdtemp(dir) != NULL);
    snprintf(cmd, sizeof cmd,
             "set render.width 640; set render.height 360; set render.fps 20; set motor.omega 34; "
             "record start %s/c.mp4; set record.speed 0.25; run 0.1; set record.speed 1; caption real time; run 0.1; "
             "record stop",
             dir);
    ENSURE(exec_ok(c, err, cmd) == 0);
    ENSURE(log.n == 10);
    for (int k = 0; k < log.n; k++) {
        if (log.speed[k] != (k < 8) || log.caption[k] != (k >= 8))
            fprintf(stderr, "  frame %d: %d speed markers, %d captions\n", k, log.speed[k], log.caption[k]);
        ENSURE(log.speed[k] == (k < 8) && log.caption[k] == (k >= 8));
    }
    snprintf(cmd, sizeof cmd, "set record.speed 0.25; snapshot %s/s.png", dir);
    ENSURE(exec_ok(c, err, cmd) == 0 && boxes_of(c, AMPH_BOX_SPEED) == 0);
    log.n = 0;
    snprintf(cmd, sizeof cmd, "set render.slowmo 0; record %s/c.mp4 0.05", dir);
    ENSURE(exec_ok(c, err, cmd) == 0 && log.n == 4);
    for (int k = 0; k < log.n; k++) ENSURE(log.speed[k] == 0);
    amph_console_destroy(c);
    fclose(out);
    fclose(err);
    snprintf(cmd, sizeof cmd, "%s/c.mp4", dir);
    remove(cmd);
    snprintf(cmd, sizeof cmd, "%s/s.png", dir);
    remove(cmd);
    rmdir(dir);
}

/* ---------------------------------------------------------------- side by side */

#include <png.h>

static int png_rgb(const char *path, int *w, int *h, uint8_t **rgb) {
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&im, path)) return -1;
    im.format = PNG_FORMAT_RGB;
    *rgb = malloc(PNG_IMAGE_SIZE(im));
    if (!*rgb || !png_image_finish_read(&im, NULL, *rgb, 0, NULL)) {
        free(*rgb);
        png_image_free(&im);
        return -1;
    }
    *w = (int)im.width, *h = (int)im.height;
    return 0;
}

AMPH_TEST(film, side_by_side_tiles_are_the_worlds_alone) {
    /* Two worlds stacked in a 640x360 still: each tile (640x180) holds what a
       snapshot of that world alone (built afresh, run as long), at that size
       and with its label as the caption, holds, pixel for pixel (trails and
       HUD off: their history starts where each began), and a dark line
       parts them. */
    char dir[] = "/tmp/amph_side_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    FILE *out = tmpfile(), *err = tmpfile();
    amph_console *c = amph_console_create(out, err);
    ENSURE(c != NULL && amph_film_register(c, NULL) == 0);
    char cmd[1024], side[160], alone[2][160];
    snprintf(side, sizeof side, "%s/side.png", dir);
    snprintf(alone[0], sizeof alone[0], "%s/a.png", dir);
    snprintf(alone[1], sizeof alone[1], "%s/b.png", dir);
    snprintf(cmd, sizeof cmd,
             "set render.trail 0; set render.hud 0; set render.width 640; set render.height 360;"
             "side %s 1 settle 1 \"still: motor.omega 0\" \"swimming: motor.omega 34\";"
             "set render.height 180; caption still; set motor.omega 0; run 2; snapshot %s;"
             "reset; set render.trail 0; set render.hud 0; set render.width 640; set render.height 180;"
             "set motor.omega 34; caption swimming; run 2; snapshot %s",
             side, alone[0], alone[1]);
    int rc = amph_console_exec(c, cmd, "-c");
    if (rc != 0) fprintf(stderr, "%s", slurp(err));
    ENSURE(rc == 0);
    ENSURE(strstr(slurp(out), "side: wrote ") != NULL);
    int w, h, aw, ah;
    uint8_t *img = NULL, *one = NULL;
    ENSURE(png_rgb(side, &w, &h, &img) == 0 && w == 640 && h == 360);
    for (int t = 0; t < 2; t++) {
        ENSURE(png_rgb(alone[t], &aw, &ah, &one) == 0 && aw == 640 && ah == 180);
        long differ = 0;
        for (int y = t; y < 179; y++) /* the rows next to the line between them apart */
            for (int x = 0; x < 640 * 3; x++)
                differ += img[((size_t)(t * 180 + y) * 640) * 3 + (size_t)x] != one[(size_t)y * 640 * 3 + (size_t)x];
        free(one);
        fprintf(stderr, "  tile %d: %ld bytes differ from the world alone\n", t, differ);
        ENSURE(differ == 0);
    }
    const uint8_t *line = img + (size_t)180 * 640 * 3 + 320 * 3;
    ENSURE(line[0] == 40 && line[1] == 40 && line[2] == 40);
    free(img);
    /* a clip: 0.5 s at 60 fps, 31 frames; refusals before anything runs */
    snprintf(cmd, sizeof cmd, "set render.width 320; side %s/s.mp4 0.5 \"a: motor.omega 20\" \"b: motor.omega 30\"", dir);
    ENSURE(amph_console_exec(c, cmd, "-c") == 0);
    ENSURE(strstr(slurp(out), "(2 cases, 31 frames, 0.52 s at 60 fps)") != NULL);
    static const struct {
        const char *args, *msg;
    } bad[] = {
        {"1 \"a: motor.omega 20\"", "usage: side"},
        {"1 \"a: motor.omega 20\" \"b: sim.dt 0.5ms\"", "lock-step needs one step"},
        {"1 \"a: motor.omega 20\" \"b: motor.omgea 3\"", "case 'b': unknown parameter 'motor.omgea'"},
        {"1 \"a: motor.omega 20\" \": motor.omega 3\"", "has no label"},
        {"1 \"a: motor.omega 20\" \"b: foot.r1 1kg\"", "case 'b': foot.r1 wants m"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(cmd, sizeof cmd, "side %s/x.mp4 %s", dir, bad[i].args);
        ENSURE(amph_console_exec(c, cmd, "-c") < 0);
        const char *e = slurp(err);
        if (!strstr(e, bad[i].msg)) fprintf(stderr, "  case %zu: %s", i, e);
        ENSURE(strstr(e, bad[i].msg) != NULL);
    }
    ENSURE(entries(dir) == 4); /* side.png, a.png, b.png, s.mp4: no x.mp4, no temporary file */
    amph_console_destroy(c);
    fclose(out);
    fclose(err);
    char p[200];
    for (const char *const *n = (const char *const[]){"side.png", "a.png", "b.png", "s.mp4", NULL}; *n; n++) {
        snprintf(p, sizeof p, "%s/%s", dir, *n);
        remove(p);
    }
    rmdir(dir);
}

AMPH_TEST(film, side_case_without_a_colon_is_refused) {
    /* A case is "LABEL: SETTINGS". One with no colon used to be taken whole
       as a label, its settings dropped and its world filmed at the
       console's; it is refused with one line that names it and shows the
       form, before any world is built, and nothing is written. */
    char dir[] = "/tmp/amph_side_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    FILE *out = tmpfile(), *err = tmpfile();
    amph_console *c = amph_console_create(out, err);
    ENSURE(c != NULL && amph_film_register(c, NULL) == 0);
    static const char *const bad[] = {"fast motor.omega 40", "motor.omega 40", "fast", "set motor.omega 40"};
    char cmd[1024], want[512];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        snprintf(cmd, sizeof cmd,
                 "set render.width 320; set render.height 180; side %s/x.png 0.1 \"a: motor.omega 20\" \"%s\"", dir,
                 bad[i]);
        ENSURE(amph_console_exec(c, cmd, "-c") < 0);
        snprintf(want, sizeof want,
                 "-c: side: case '%s' has no ':' after its label (a case is \"LABEL: NAME VALUE; ...\", e.g. "
                 "\"fast: motor.omega 40; foot.r1 8mm\")\n", bad[i]);
        const char *e = slurp(err);
        if (strcmp(e, want)) fprintf(stderr, "  case '%s': %s", bad[i], e);
        ENSURE(!strcmp(e, want));
        ENSURE(entries(dir) == 0);
    }
    /* 'file' is no outline: the case names the .foot file instead */
    snprintf(cmd, sizeof cmd, "side %s/x.png 0.1 \"a: motor.omega 20\" \"b: foot.shape file\"", dir);
    ENSURE(amph_console_exec(c, cmd, "-c") < 0);
    ENSURE(!strcmp(slurp(err), "-c: side: case 'b': foot.shape: give the outline's .foot file instead of 'file'\n"));
    /* with its colon, blank or none after it, and with no settings at all */
    snprintf(cmd, sizeof cmd, "side %s/ok.png 0.1 \"a:motor.omega 20\" \"b:\"", dir);
    int rc = amph_console_exec(c, cmd, "-c");
    if (rc != 0) fprintf(stderr, "%s", slurp(err));
    ENSURE(rc == 0 && strstr(slurp(out), "side: wrote ") != NULL && entries(dir) == 1);
    amph_console_destroy(c);
    fclose(out);
    fclose(err);
    snprintf(cmd, sizeof cmd, "%s/ok.png", dir);
    remove(cmd);
    rmdir(dir);
}

/* Pixels of tile (x0, y0, w, h) of img (RGB, width iw) near colour c
   (tolerance tol): how many, and their bounding box. */
typedef struct pix_box {
    long n;
    int x0, y0, x1, y1;
} pix_box;

static pix_box colour_box(const uint8_t *img, int iw, int x0, int y0, int w, int h, amph_rgba c, int tol) {
    pix_box b = {0, 1 << 30, 1 << 30, -1, -1};
    const int r = (int)lround(c.r * 255), g = (int)lround(c.g * 255), bl = (int)lround(c.b * 255);
    for (int y = y0; y < y0 + h; y++)
        for (int x = x0; x < x0 + w; x++) {
            const uint8_t *p = img + 3 * ((size_t)y * (size_t)iw + (size_t)x);
            if (abs(p[0] - r) > tol || abs(p[1] - g) > tol || abs(p[2] - bl) > tol) continue;
            b.n++;
            if (x < b.x0) b.x0 = x;
            if (y < b.y0) b.y0 = y;
            if (x > b.x1) b.x1 = x;
            if (y > b.y1) b.y1 = y;
        }
    return b;
}

AMPH_TEST(film, every_tile_frames_its_robot_and_the_water) {
    /* side by side in landscape (two tiles 1280x360), portrait (two tiles
       720x640) and a grid (four tiles 640x360): in every tile the water
       shows, and the robot's pixels (the beam, the motor, the eccentric,
       both feet) lie inside it with a margin, none under a panel */
    char dir[] = "/tmp/amph_frame_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    FILE *out = tmpfile(), *err = tmpfile();
    amph_console *c = amph_console_create(out, err);
    ENSURE(c != NULL && amph_film_register(c, NULL) == 0);
    static const struct {
        int w, h, n;
        const char *layout;
    } looks[] = {{1280, 720, 2, "stack"}, {720, 1280, 2, "stack"}, {1280, 720, 4, "grid"}};
    const amph_rgba foot = {0.96f, 0.90f, 0.55f, 1}, rotor = {0.80f, 0.12f, 0.12f, 1}, motor = {0.85f, 0.55f, 0.15f, 1},
                    steel = {0.30f, 0.32f, 0.36f, 1}, water = {0.20f, 0.45f, 0.75f, 1};
    for (size_t l = 0; l < sizeof looks / sizeof looks[0]; l++) {
        char cmd[1024], path[160];
        snprintf(path, sizeof path, "%s/t%zu.png", dir, l);
        snprintf(cmd, sizeof cmd,
                 "set render.trail 0; set render.forces 0; set render.width %d; set render.height %d; side %s 2 %s "
                 "\"a: motor.omega 20\" \"b: motor.omega 34\" \"c: motor.omega 40\" \"d: motor.omega 50\"",
                 looks[l].w, looks[l].h, path, looks[l].layout);
        if (looks[l].n == 2) *strstr(cmd, " \"c: ") = '\0';
        int rc = amph_console_exec(c, cmd, "-c");
        if (rc != 0) fprintf(stderr, "%s", slurp(err));
        ENSURE(rc == 0);
        int w, h;
        uint8_t *img = NULL;
        ENSURE(png_rgb(path, &w, &h, &img) == 0 && w == looks[l].w && h == looks[l].h);
        const int cols = looks[l].n == 4 ? 2 : 1, rows = looks[l].n / cols, tw = w / cols, th = h / rows;
        for (int t = 0; t < looks[l].n; t++) {
            const int x0 = (t % cols) * tw, y0 = (t / cols) * th, m = 4;
            const pix_box f = colour_box(img, w, x0, y0, tw, th, foot, 12), r = colour_box(img, w, x0, y0, tw, th, rotor, 12),
                          mo = colour_box(img, w, x0, y0, tw, th, motor, 12), st = colour_box(img, w, x0, y0, tw, th, steel, 8),
                          wa = colour_box(img, w, x0, y0, tw, th, water, 8);
            /* the robot's extent: the eccentric and the motor on top, the feet below */
            const int rx0 = f.x0 < r.x0 ? f.x0 : r.x0, rx1 = f.x1 > r.x1 ? f.x1 : r.x1;
            const int ry0 = r.y0 < mo.y0 ? r.y0 : mo.y0, ry1 = f.y1;
            const int in = rx0 >= x0 + m && rx1 < x0 + tw - m && ry0 >= y0 + m && ry1 < y0 + th - m;
            /* both feet: foot pixels on either side of the motor */
            const int mid = (mo.x0 + mo.x1) / 2;
            const pix_box fl = colour_box(img, w, x0, y0, mid - x0, th, foot, 12),
                          fr = colour_box(img, w, mid, y0, x0 + tw - mid, th, foot, 12);
            fprintf(stderr, "  %dx%d %s tile %d: robot x %d..%d y %d..%d of %dx%d, feet %ld+%ld px, eccentric %ld, "
                            "motor %ld, water %.0f %%\n",
                    w, h, looks[l].layout, t, rx0 - x0, rx1 - x0, ry0 - y0, ry1 - y0, tw, th, fl.n, fr.n, r.n, mo.n,
                    100.0 * (double)wa.n / ((double)tw * th));
            ENSURE(in);
            ENSURE(fl.n > 40 && fr.n > 40 && r.n > 20 && mo.n > 20 && st.n > 100);
            ENSURE(wa.n > (long)tw * th / 20);
        }
        free(img);
        remove(path);
    }
    amph_console_destroy(c);
    fclose(out);
    fclose(err);
    rmdir(dir);
}

AMPH_TEST(film, a_resting_robot_charts_no_force) {
    /* afloat with the motor still, the feet's water forces left after 3 s
       are rounding noise (about 1e-12 N against a weight of 0.05 N): below
       a millionth of the weight they are charted and drawn as zero, so the
       chart is a flat line at 0 on its smallest scale, not noise blown up.
       On the ground the chart shows what moves the robot there instead:
       each foot's normal push (their sum the weight, at rest) and friction. */
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = 0.0;
    amph_err e;
    amph_model cm;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    amph_scene_history *h = calloc(1, sizeof *h);
    ENSURE(h != NULL);
    for (int k = 0; k < 3000; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        amph_scene_history_push(h, s);
    }
    amph_scene *sc = amph_scene_create(NULL);
    amph_scene_opts o = {1, 0.0, 1.0, 0.045};
    amph_scene_fill(s, h, &o, sc);
    double raw = 0.0, shown = 0.0;
    amph_state st;
    amph_sim_state(s, &st);
    raw = fmax(fabs(st.front.fx), fabs(st.hind.fx));
    ENSURE(sc->nseries == 2);
    for (int k = 0; k < sc->nseries; k++)
        for (int i = 0; i < sc->series[k].n; i++) shown = fmax(shown, fabs(sc->series[k].v[i]));
    fprintf(stderr, "  at rest: |Fx| up to %.3g N in the world, %.3g N charted\n", raw, shown);
    ENSURE(shown == 0.0);
    for (int i = 0; i < sc->narrows; i++) ENSURE(sc->arrow[i].kind != AMPH_ARROW_DRAG_X); /* no drag drawn either */
    amph_sim_destroy(s);
    /* on the ground: four series, the normal pushes holding the weight */
    amph_spec_default(&m);
    m.motor_omega = 0.0;
    m.start = AMPH_START_GROUND;
    m.bank = 10.0, m.x0 = 10.5; /* on the bank, as lesson 6 puts it */
    s = sim_from(&m, &cm, &e);
    if (!s) fprintf(stderr, "  %s\n", e.msg);
    ENSURE(s != NULL);
    amph_scene_history_reset(h);
    for (int k = 0; k < 3000; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        amph_scene_history_push(h, s);
    }
    amph_scene_fill(s, h, &o, sc);
    ENSURE(sc->nseries == 4 && strstr(sc->chart_title, "ground") && strstr(sc->series[0].name, "normal") &&
           strstr(sc->series[2].name, "friction"));
    const double weight = cm.geom.m_tot * fabs(cm.opt.g);
    const double n_sum = sc->series[0].v[sc->series[0].n - 1] + sc->series[1].v[sc->series[1].n - 1];
    fprintf(stderr, "  on the ground at rest: normal pushes %.4g N, weight %.4g N\n", n_sum, weight);
    ENSURE(fabs(n_sum - weight) < 0.01 * weight);
    amph_scene_destroy(sc);
    free(h);
    amph_sim_destroy(s);
}
