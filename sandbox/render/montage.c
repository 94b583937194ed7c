// SPDX-License-Identifier: MIT
// amphibox — side by side (montage.h).
#include "montage.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "png_write.h"

#include "amph_sim.h"
#include "film.h"
#include "recorder.h"
#include "render_draw.h"
#include "render_egl.h"

/* One world and what filming it keeps. */
typedef struct world {
    const amph_montage_case *c;
    amph_sim *s;
    amph_scene_history *hist;
    amph_scene *prev, *cur, *out;
    amph_render_config cfg; /* its tile's */
} world;

void amph_montage_tiles(int layout, int n, int w, int h, int *cols, int *rows, int *tw, int *th) {
    if (layout == AMPH_MONTAGE_AUTO) layout = n <= 2 ? AMPH_MONTAGE_STACK : AMPH_MONTAGE_GRID;
    *cols = layout == AMPH_MONTAGE_GRID ? 2 : 1;
    *rows = layout == AMPH_MONTAGE_GRID ? (n + 1) / 2 : n;
    *tw = w / *cols;
    *th = h / *rows;
}

static void fill(world *wd, amph_scene *out) {
    const amph_view *v = &wd->c->view;
    amph_scene_opts o = {v->render_forces, v->render_trail, 1.0, v->camera_y};
    amph_scene_fill(wd->s, wd->hist, &o, out);
}

static void free_world(world *wd) {
    amph_sim_destroy(wd->s);
    free(wd->hist);
    amph_scene_destroy(wd->prev);
    amph_scene_destroy(wd->cur);
    amph_scene_destroy(wd->out);
}

/* One step of every world, each keeping its past. */
static int step_all(world *wd, int n, amph_err *err) {
    for (int i = 0; i < n; i++) {
        amph_err e;
        if (amph_sim_step(wd[i].s, &e) != 0)
            return amph_errf(err, "case '%s': %s", wd[i].c->label, e.msg);
        amph_scene_history_push(wd[i].hist, wd[i].s);
    }
    return 0;
}

/* Draws scene sc of tile i (its world's configuration) into its place in
   the frame rgba. */
static int draw_tile(amph_renderer *r, const world *w, const amph_scene *sc, int i, int cols, int tw, int th,
                     uint8_t *rgba, size_t stride, amph_err *err) {
    uint8_t *at = rgba + (size_t)((i / cols) * th) * stride + (size_t)((i % cols) * tw) * 4;
    if (amph_renderer_configure(r, &w->cfg, err) != 0 || amph_renderer_draw(r, sc, err) != 0) return -1;
    return amph_renderer_read_rgba(r, at, stride, err);
}

/* Dark lines between the tiles. */
static void borders(uint8_t *rgba, int w, int h, int cols, int rows, int tw, int th) {
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            int edge = (cols > 1 && x % tw == 0 && x > 0) || (rows > 1 && y % th == 0 && y > 0);
            edge |= (cols > 1 && (x + 1) % tw == 0 && x + 1 < w) || (rows > 1 && (y + 1) % th == 0 && y + 1 < h);
            if (!edge) continue;
            uint8_t *p = rgba + ((size_t)y * (size_t)w + (size_t)x) * 4;
            p[0] = p[1] = p[2] = 40;
            p[3] = 255;
        }
}

int amph_montage_record(const amph_montage_def *def, const amph_montage_case *cases, int n, const char *path,
                        long *frames, amph_err *err) {
    *frames = 0;
    const amph_view *fv = def->frame;
    if (n < 2 || n > AMPH_MONTAGE_MAX)
        return amph_errf(err, "side by side takes 2 to %d cases, got %d", AMPH_MONTAGE_MAX, n);
    if (fv->render_width % 2 || fv->render_height % 2)
        return amph_errf(err, "video needs an even size (yuv420p), got render.width %d x render.height %d",
                         fv->render_width, fv->render_height);
    for (int i = 1; i < n; i++)
        if (cases[i].cm.opt.dt != cases[0].cm.opt.dt)
            return amph_errf(err, "case '%s' steps at sim.dt %g s, case '%s' at %g s: lock-step needs one step",
                             cases[i].label, cases[i].cm.opt.dt, cases[0].label, cases[0].cm.opt.dt);
    if (!(def->seconds > 0.0) || !(def->settle >= 0.0))
        return amph_errf(err, "SECONDS must be positive and settle not negative");
    const size_t pl = strlen(path);
    const int still = pl > 4 && !strcasecmp(path + pl - 4, ".png");
    int cols, rows, tw, th;
    amph_montage_tiles(def->layout, n, fv->render_width, fv->render_height, &cols, &rows, &tw, &th);
    if (tw < 160 || th < 90)
        return amph_errf(err, "tiles of %dx%d px are too small to read: make render.width x render.height larger",
                         tw, th);

    world wd[AMPH_MONTAGE_MAX];
    memset(wd, 0, sizeof wd);
    amph_gl *gl = NULL;
    amph_renderer *tile = NULL, *whole = NULL;
    amph_recorder *rec = NULL;
    uint8_t *rgba = NULL;
    const size_t stride = (size_t)fv->render_width * 4;
    int rc = -1;
    const double dt = cases[0].cm.opt.dt;
    /* the worlds, each settled */
    for (int i = 0; i < n; i++) {
        world *w = &wd[i];
        w->c = &cases[i];
        w->hist = calloc(1, sizeof *w->hist);
        w->prev = amph_scene_create(NULL);
        w->cur = amph_scene_create(NULL);
        w->out = amph_scene_create(NULL);
        if (!w->hist || !w->prev || !w->cur || !w->out) {
            amph_errf(err, "side: out of memory");
            goto done;
        }
        amph_err e;
        if (!(w->s = amph_sim_create(&w->c->cm, &e)) || amph_sim_run(w->s, def->settle, NULL, &e) != 0) {
            amph_errf(err, "case '%s': %s", w->c->label, e.msg);
            goto done;
        }
        amph_scene_history_push(w->hist, w->s);
        w->cfg = amph_film_render_config(&w->c->view);
        w->cfg.width = tw;
        w->cfg.height = th;
        w->cfg.aa = fv->render_aa;
        w->cfg.platform = fv->render_platform;
        w->cfg.fps = fv->render_fps;
        w->cfg.record_speed = fv->record_speed;
        w->cfg.clip_speed = fv->record_speed;
        w->cfg.caption = w->c->label;
        if (amph_render_config_check(&w->cfg, err) != 0) goto done;
    }
    /* one renderer for the tiles, one of the frame's size for the encoder */
    amph_render_config whole_cfg = amph_film_render_config(fv);
    if (amph_gl_open(&gl, fv->render_platform, err) != 0) {
        gl = NULL;
        goto done;
    }
    if (amph_renderer_open(&tile, gl, &wd[0].cfg, err) != 0) {
        tile = NULL;
        goto done;
    }
    if (!still && amph_renderer_open(&whole, gl, &whole_cfg, err) != 0) {
        whole = NULL;
        goto done;
    }
    char preset[16];
    amph_mp4_config enc = amph_film_encoder(fv, preset, sizeof preset);
    if (!still && amph_recorder_open(&rec, whole, path, &enc, err) != 0) {
        rec = NULL;
        goto done;
    }
    if (rec && def->comment) amph_recorder_set_comment(rec, def->comment);
    if (!(rgba = malloc(stride * (size_t)fv->render_height))) {
        amph_errf(err, "side: out of memory");
        goto done;
    }
    memset(rgba, 30, stride * (size_t)fv->render_height); /* an empty tile stays dark */
    if (still) {
        /* a still: every world SECONDS on, one frame */
        const long steps = lround(def->seconds / dt);
        for (long step = 0; step < steps; step++)
            if (step_all(wd, n, err) != 0) goto done;
        for (int i = 0; i < n; i++) {
            world *w = &wd[i];
            fill(w, w->cur);
            w->cfg.clip_speed = 1.0;
            if (draw_tile(tile, w, w->cur, i, cols, tw, th, rgba, stride, err) != 0) goto done;
        }
        borders(rgba, fv->render_width, fv->render_height, cols, rows, tw, th);
        amph_png_set_comment(def->comment);
        rc = amph_png_write(path, rgba, fv->render_width, fv->render_height, stride, err);
        amph_png_set_comment(NULL);
        if (rc == 0) *frames = 1;
        goto done;
    }

    const double t0 = amph_sim_time(wd[0].s), speed = fv->record_speed, fps = fv->render_fps;
    const long steps = lround(def->seconds / dt);
    const long nframes = (long)floor(def->seconds / speed * fps + 1e-9) + 1;
    long k = 0;
    double t = t0;
    for (long step = 0; step <= steps && k < nframes; step++) {
        if (step > 0) {
            /* the state before the step, where the step holds a frame */
            const double ts = t0 + (double)k / fps * speed;
            const int holds = ts <= t + dt + 1e-12;
            for (int i = 0; i < n && holds; i++) fill(&wd[i], wd[i].prev);
            if (step_all(wd, n, err) != 0) goto done;
            t = amph_sim_time(wd[0].s);
        }
        int filled = 0;
        while (k < nframes && t0 + (double)k / fps * speed <= t + 1e-9) {
            const double ts = t0 + (double)k / fps * speed;
            for (int i = 0; i < n; i++) {
                world *w = &wd[i];
                if (!filled) fill(w, w->cur);
                const amph_scene *shown = w->cur;
                if (step > 0) {
                    double u = (ts - (t - dt)) / dt;
                    u = u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
                    amph_scene_lerp(w->prev, w->cur, u, w->out);
                    w->out->time = ts;
                    shown = w->out;
                }
                if (draw_tile(tile, w, shown, i, cols, tw, th, rgba, stride, err) != 0) goto done;
            }
            filled = 1;
            borders(rgba, fv->render_width, fv->render_height, cols, rows, tw, th);
            if (amph_recorder_push_rgba(rec, rgba, stride, err) != 0) goto done;
            k++;
        }
    }
    amph_recorder *r = rec;
    rec = NULL;
    if (amph_recorder_close(r, err) != 0) goto done;
    *frames = k;
    rc = 0;
done:
    amph_recorder_abort(rec);
    free(rgba);
    amph_renderer_close(tile);
    amph_renderer_close(whole);
    amph_gl_close(gl);
    for (int i = 0; i < n; i++) free_world(&wd[i]);
    return rc;
}
