// SPDX-License-Identifier: MIT
// amphibox — stills and clips of the console's world (see film.h).
#include "film.h"

#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "recorder.h"
#include "render_draw.h"
#include "render_egl.h"

struct amph_film {
    amph_gl *gl;
    int gl_platform;         /* the platform asked for when gl was opened */
    amph_renderer *r;
    amph_render_config cfg;  /* the renderer's */
    amph_recorder *rec;
    amph_scene_history *hist;
    amph_scene *prev, *cur, *out;
    int have_prev;           /* prev holds the state at prev_t */
    double prev_t;
    const amph_view *v;      /* during a run */
    double dt;               /* s, the world's step during a run */
    double speed;            /* record.speed of this run */
    double t_run0;           /* s, sim time at the start of this run */
    double vt0;              /* s, video time at the start of this run */
    double vt_end;           /* s, video time reached by the clip */
    long frame;              /* next frame index */
    char path[4096];         /* the open clip's */
    char preset[16];         /* x264 preset of the clip recording */
    size_t mark;             /* the console's record where the clip began */
    char start[4200];        /* the command that began it, as console text */
    char caption[AMPH_FILM_CAPTION_MAX + 1]; /* shown on the frames that follow ("" none) */
    amph_film_tap_fn tap;    /* sees each frame, may be NULL */
    void *tap_ctx;
};

amph_film *amph_film_create(void) {
    amph_film *f = calloc(1, sizeof *f);
    if (!f) return NULL;
    f->hist = calloc(1, sizeof *f->hist);
    f->prev = amph_scene_create(NULL);
    f->cur = amph_scene_create(NULL);
    f->out = amph_scene_create(NULL);
    if (!f->hist || !f->prev || !f->cur || !f->out) {
        amph_film_destroy(f);
        return NULL;
    }
    return f;
}

void amph_film_destroy(amph_film *f) {
    if (!f) return;
    amph_recorder_abort(f->rec);
    amph_renderer_close(f->r);
    amph_gl_close(f->gl);
    free(f->hist);
    amph_scene_destroy(f->prev);
    amph_scene_destroy(f->cur);
    amph_scene_destroy(f->out);
    free(f);
}

int amph_film_set_caption(amph_film *f, const char *text, amph_err *err) {
    size_t n = text ? strlen(text) : 0;
    if (n > AMPH_FILM_CAPTION_MAX)
        return amph_errf(err, "a caption of %zu bytes is too long: at most %d fit on one line", n,
                         AMPH_FILM_CAPTION_MAX);
    if (text && strpbrk(text, "\n\r"))
        return amph_errf(err, "a caption is one line: it may not hold a line break");
    snprintf(f->caption, sizeof f->caption, "%s", text ? text : "");
    return 0;
}

const char *amph_film_caption(const amph_film *f) { return f->caption; }

const amph_renderer *amph_film_renderer(const amph_film *f) { return f->r; }

void amph_film_forget(amph_film *f) {
    amph_scene_history_reset(f->hist);
    f->have_prev = 0;
}

/* ---------------------------------------------------------------- renderer */

amph_render_config amph_film_render_config(const amph_view *m) {
    amph_render_config c = amph_render_config_default();
    c.width = m->render_width;
    c.height = m->render_height;
    c.fps = m->render_fps;
    c.aa = m->render_aa;
    c.platform = m->render_platform;
    c.show_forces = m->render_forces;
    c.show_trail = m->render_trail > 0.0;
    c.show_hud = m->render_hud;
    c.show_chart = m->render_hud;
    c.camera_follow = m->camera_follow;
    c.camera_x = m->camera_x;
    c.camera_y = m->camera_y;
    c.camera_width = m->camera_width;
    c.force_scale = m->render_force_scale;
    c.force_gain_x = m->render_force_gain_x;
    c.record_speed = m->record_speed;
    c.show_legend = m->render_legend;
    c.show_labels = m->render_labels;
    c.show_forward = m->render_forward;
    c.show_marks = m->render_marks;
    c.show_rel_velocity = m->render_rel_velocity;
    c.show_speed = m->render_slowmo;
    return c;
}

/* Opens the context and the renderer as the model asks, or reconfigures them,
   for frames played at clip_speed (1 for stills) with the caption. While a
   clip is open its size, aa and platform stay as they were. */
static int ensure_renderer(amph_film *f, const amph_view *m, double clip_speed, amph_err *err) {
    amph_render_config want = amph_film_render_config(m);
    want.clip_speed = clip_speed;
    want.caption = f->caption;
    if (f->rec) {
        want.width = f->cfg.width;
        want.height = f->cfg.height;
        want.aa = f->cfg.aa;
        want.platform = f->cfg.platform;
        want.fps = f->cfg.fps;
    }
    if (amph_render_config_check(&want, err) < 0) return -1;
    if (f->gl && f->gl_platform != want.platform) {
        amph_renderer_close(f->r);
        f->r = NULL;
        amph_gl_close(f->gl);
        f->gl = NULL;
    }
    if (!f->gl) {
        if (amph_gl_open(&f->gl, want.platform, err) < 0) {
            f->gl = NULL;
            return -1;
        }
        f->gl_platform = want.platform;
    }
    if (f->r && (f->cfg.width != want.width || f->cfg.height != want.height || f->cfg.aa != want.aa)) {
        amph_renderer_close(f->r);
        f->r = NULL;
    }
    if (!f->r) {
        if (amph_renderer_open(&f->r, f->gl, &want, err) < 0) {
            f->r = NULL;
            return -1;
        }
    } else if (amph_renderer_configure(f->r, &want, err) < 0) {
        return -1;
    }
    f->cfg = want;
    return 0;
}

static void fill(amph_film *f, const amph_sim *s, const amph_view *m, amph_scene *out) {
    amph_scene_opts o = {m->render_forces, m->render_trail, 1.0, m->camera_y};
    amph_scene_fill(s, f->hist, &o, out);
}

void amph_film_fill(amph_film *f, const amph_sim *s, const amph_view *m, amph_scene *out) {
    if (f->hist->n == 0) amph_scene_history_push(f->hist, s);
    fill(f, s, m, out);
}

int amph_film_release_gl(amph_film *f, amph_err *err) {
    if (!f->gl || !amph_gl_is_current(f->gl)) return 0;
    return amph_gl_release(f->gl, err);
}

int amph_film_snapshot(amph_film *f, const amph_sim *s, const amph_view *m, const char *path, int *w, int *h,
                       amph_err *err) {
    if (ensure_renderer(f, m, 1.0, err) < 0) return -1;
    fill(f, s, m, f->cur);
    if (w) *w = f->cfg.width;
    if (h) *h = f->cfg.height;
    return amph_render_snapshot(f->r, f->cur, path, err);
}

/* ---------------------------------------------------------------- clips */

int amph_film_recording(const amph_film *f) { return f->rec != NULL; }

long amph_film_frames(const amph_film *f) { return f->rec ? f->frame : 0; }

const char *amph_film_path(const amph_film *f) { return f->rec ? f->path : ""; }

int amph_film_fps(const amph_film *f) { return f->rec ? f->cfg.fps : 0; }

amph_mp4_config amph_film_encoder(const amph_view *m, char *preset, size_t cap) {
    /* record.preset is an index into the names of AMPH_VIEW_PRESETS */
    preset[0] = '\0';
    const char *p = AMPH_VIEW_PRESETS;
    for (int k = 0; k < m->record_preset && p; k++) p = strchr(p, '|') ? strchr(p, '|') + 1 : NULL;
    if (p) snprintf(preset, cap, "%.*s", (int)(strchr(p, '|') ? strchr(p, '|') - p : (long)strlen(p)), p);
    amph_mp4_config enc = amph_mp4_config_default(m->render_width, m->render_height, m->render_fps);
    if (preset[0]) enc.preset = preset;
    enc.crf = m->record_crf;
    return enc;
}

int amph_film_start(amph_film *f, const amph_view *m, const char *path, amph_err *err) {
    if (f->rec) return amph_errf(err, "a clip is already recording (record stop first)");
    if (m->render_width % 2 || m->render_height % 2)
        return amph_errf(err, "video needs an even size (yuv420p), got render.width %d x render.height %d",
                         m->render_width, m->render_height);
    if (ensure_renderer(f, m, 1.0, err) < 0) return -1;
    amph_mp4_config enc = amph_film_encoder(m, f->preset, sizeof f->preset); /* the encoder keeps the preset's pointer */
    if (amph_recorder_open(&f->rec, f->r, path, &enc, err) < 0) {
        f->rec = NULL;
        return -1;
    }
    snprintf(f->path, sizeof f->path, "%s", path);
    f->frame = 0;
    f->vt_end = 0.0;
    f->have_prev = 0;
    return 0;
}

void amph_film_set_mark(amph_film *f, size_t mark, const char *start) {
    f->mark = mark;
    snprintf(f->start, sizeof f->start, "%s", start);
}
const char *amph_film_start_text(const amph_film *f) { return f->start; }
size_t amph_film_mark(const amph_film *f) { return f->mark; }

void amph_film_set_comment(amph_film *f, const char *text) {
    if (f->rec) amph_recorder_set_comment(f->rec, text);
}

int amph_film_stop(amph_film *f, amph_err *err) {
    if (!f->rec) return amph_errf(err, "no clip is recording (record start FILE.mp4 first)");
    if (f->frame == 0) { /* an MP4 of no frames is no clip: leave nothing */
        amph_film_abort(f);
        return amph_errf(err, "%s not written: the clip has no frames (nothing ran since record start)", f->path);
    }
    amph_recorder *rec = f->rec;
    f->rec = NULL;
    return amph_recorder_close(rec, err);
}

void amph_film_abort(amph_film *f) {
    amph_recorder_abort(f->rec);
    f->rec = NULL;
}

/* Video time of frame k, s. */
static double frame_time(const amph_film *f, long k) { return (double)k / (double)f->cfg.fps; }

/* Sim time shown by frame k of this run, s. */
static double frame_sim_time(const amph_film *f, long k) {
    return f->t_run0 + (frame_time(f, k) - f->vt0) * f->speed;
}

void amph_film_set_tap(amph_film *f, amph_film_tap_fn fn, void *ctx) {
    f->tap = fn;
    f->tap_ctx = ctx;
}

static int emit(amph_film *f, const amph_scene *s, amph_err *err) {
    if (amph_recorder_frame(f->rec, s, err) < 0) {
        amph_film_abort(f);
        return -1;
    }
    if (f->tap) f->tap(f->tap_ctx, f->frame, s);
    f->frame++;
    return 0;
}

/* Keeps the current state as `prev` when the next step will hold a frame. */
static void look_ahead(amph_film *f, const amph_sim *s, double t, int cur_is_now) {
    double next_t = t + f->dt;
    f->have_prev = 0;
    if (frame_sim_time(f, f->frame) <= next_t + 1e-12) {
        if (cur_is_now)
            amph_scene_copy(f->prev, f->cur);
        else
            fill(f, s, f->v, f->prev);
        f->prev_t = t;
        f->have_prev = 1;
    }
}

int amph_film_begin_run(amph_film *f, const amph_sim *s, const amph_view *m, amph_err *err) {
    f->v = m;
    f->dt = amph_sim_model(s)->opt.dt;
    f->t_run0 = amph_sim_time(s);
    if (f->hist->n == 0) amph_scene_history_push(f->hist, s);
    if (!f->rec) return 0;
    if (ensure_renderer(f, m, m->record_speed, err) < 0) {
        amph_film_abort(f);
        return -1;
    }
    f->speed = m->record_speed;
    f->vt0 = f->vt_end;
    int drew = 0;
    while (frame_time(f, f->frame) <= f->vt0 + 1e-9) { /* due at the run's start */
        if (!drew) fill(f, s, m, f->cur);
        drew = 1;
        if (emit(f, f->cur, err) < 0) return -1;
    }
    look_ahead(f, s, f->t_run0, drew);
    return 0;
}

int amph_film_observe(void *film, const amph_sim *s, amph_err *err) {
    amph_film *f = film;
    amph_scene_history_push(f->hist, s);
    if (!f->rec || !f->v) return 0;
    const double t = amph_sim_time(s);
    int drew = 0;
    /* frames in [previous step, this step): the one at a run's very end is
       the next run's first, so a 10 s clip at 60 fps holds 600 frames */
    while (frame_sim_time(f, f->frame) < t - 1e-9) {
        double ts = frame_sim_time(f, f->frame);
        if (!drew) fill(f, s, f->v, f->cur);
        drew = 1;
        const amph_scene *shown = f->cur;
        if (f->have_prev && t > f->prev_t) {
            double u = (ts - f->prev_t) / (t - f->prev_t);
            if (u < 0.0) u = 0.0;
            if (u > 1.0) u = 1.0;
            amph_scene_lerp(f->prev, f->cur, u, f->out);
            f->out->time = ts;
            shown = f->out;
        }
        if (emit(f, shown, err) < 0) return -1;
    }
    look_ahead(f, s, t, drew);
    return 0;
}

void amph_film_end_run(amph_film *f, const amph_sim *s) {
    if (f->rec && f->v) f->vt_end = f->vt0 + (amph_sim_time(s) - f->t_run0) / f->speed;
    f->v = NULL;
    f->have_prev = 0;
}
