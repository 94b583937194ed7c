// SPDX-License-Identifier: MIT
// amphibox — live mode's drawing thread: its own EGL context and renderer
// draw the newest scene the world's thread handed over, read it back and
// compress it to JPEG (libturbojpeg); senders take the newest JPEG by
// reference. The world's thread never waits for a frame: handing a scene
// over is a pointer swap under a lock the drawing thread holds only to copy
// the scene out.
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <turbojpeg.h>

#include "amph_clock.h"
#include "film.h"
#include "live_internal.h"
#include "render_draw.h"
#include "render_egl.h"

static void deadline_in(struct timespec *ts, double s) {
    clock_gettime(CLOCK_REALTIME, ts);
    double whole = floor(s);
    ts->tv_sec += (time_t)whole;
    ts->tv_nsec += (long)((s - whole) * 1e9);
    if (ts->tv_nsec >= 1000000000L) {
        ts->tv_sec++;
        ts->tv_nsec -= 1000000000L;
    }
}

/* The renderer for view v: opened, reopened for another size, or set up. */
static int ensure_renderer(amph_renderer **r, amph_gl *gl, const amph_view *v, const char *caption, amph_err *err) {
    amph_render_config cfg = amph_film_render_config(v);
    cfg.caption = caption;
    if (amph_render_config_check(&cfg, err) < 0) return -1;
    if (*r) {
        const amph_render_config *now = amph_renderer_config(*r);
        if (now->width != cfg.width || now->height != cfg.height || now->aa != cfg.aa) {
            amph_renderer_close(*r);
            *r = NULL;
        }
    }
    if (!*r) return amph_renderer_open(r, gl, &cfg, err);
    return amph_renderer_configure(*r, &cfg, err);
}

static void publish(live_frames *F, unsigned char *jpg, unsigned long n, double t) {
    live_blob *b = malloc(sizeof *b + n);
    if (!b) return;
    b->refs = 1; /* the slot's */
    b->n = n;
    b->t = t;
    memcpy(b->data, jpg, n);
    pthread_mutex_lock(&F->mu);
    b->seq = F->jpg ? F->jpg->seq + 1 : 1;
    live_blob *old = F->jpg;
    F->jpg = b;
    if (old && --old->refs == 0) free(old);
    pthread_cond_broadcast(&F->jpg_cv);
    pthread_mutex_unlock(&F->mu);
}

static void fail(live_frames *F, const char *msg) {
    pthread_mutex_lock(&F->mu);
    snprintf(F->err, sizeof F->err, "%s", msg);
    if (F->ready == 0) F->ready = -1;
    pthread_cond_broadcast(&F->jpg_cv);
    pthread_mutex_unlock(&F->mu);
}

static void *draw_main(void *arg) {
    live_frames *F = arg;
    amph_err err = {{0}};
    amph_gl *gl = NULL;
    amph_renderer *r = NULL;
    amph_scene *mine = amph_scene_create(NULL);
    tjhandle tj = tjInitCompress();
    uint8_t *rgba = NULL;
    size_t rgba_cap = 0;
    unsigned char *jpg = NULL;
    unsigned long jpg_cap = 0;
    pthread_mutex_lock(&F->mu);
    amph_view v = F->view;
    pthread_mutex_unlock(&F->mu);
    if (!mine || !tj) {
        fail(F, "out of memory");
        goto done;
    }
    if (amph_gl_open(&gl, v.render_platform, &err) < 0) {
        gl = NULL;
        fail(F, err.msg);
        goto done;
    }
    pthread_mutex_lock(&F->mu);
    F->ready = 1;
    pthread_cond_broadcast(&F->jpg_cv);
    pthread_mutex_unlock(&F->mu);

    unsigned long drawn_seq = 0;
    double t_window = amph_clock_seconds();
    long window_frames = 0;
    for (;;) {
        pthread_mutex_lock(&F->mu);
        while (!F->stop && F->scene_seq == drawn_seq) pthread_cond_wait(&F->scene_cv, &F->mu);
        if (F->stop) {
            pthread_mutex_unlock(&F->mu);
            break;
        }
        amph_scene_copy(mine, F->front);
        v = F->view;
        drawn_seq = F->scene_seq;
        pthread_mutex_unlock(&F->mu);

        if (ensure_renderer(&r, gl, &v, NULL, &err) < 0) {
            fail(F, err.msg);
            break;
        }
        const int w = v.render_width, h = v.render_height;
        const size_t need = (size_t)w * (size_t)h * 4u;
        if (need > rgba_cap) {
            free(rgba);
            rgba = malloc(need);
            rgba_cap = rgba ? need : 0;
            if (!rgba) {
                fail(F, "out of memory for a frame");
                break;
            }
        }
        if (amph_renderer_draw(r, mine, &err) < 0 || amph_renderer_read_rgba(r, rgba, (size_t)w * 4u, &err) < 0) {
            fail(F, err.msg);
            break;
        }
        /* into the same buffer frame after frame (turbojpeg grows it) */
        unsigned long size = jpg_cap;
        if (tjCompress2(tj, rgba, w, w * 4, h, TJPF_RGBA, &jpg, &size, TJSAMP_420, v.live_quality,
                        TJFLAG_FASTDCT) != 0) {
            char msg[256];
            snprintf(msg, sizeof msg, "JPEG: %s", tjGetErrorStr2(tj));
            fail(F, msg);
            break;
        }
        if (size > jpg_cap) jpg_cap = size;
        publish(F, jpg, size, mine->time);
        window_frames++;
        const double now = amph_clock_seconds();
        pthread_mutex_lock(&F->mu);
        F->drawn++;
        if (now - t_window >= 1.0) {
            F->fps = window_frames / (now - t_window);
            t_window = now;
            window_frames = 0;
        }
        pthread_mutex_unlock(&F->mu);
    }
done:
    amph_renderer_close(r);
    amph_gl_close(gl);
    amph_scene_destroy(mine);
    if (tj) tjDestroy(tj);
    tjFree(jpg);
    free(rgba);
    return NULL;
}

int live_frames_start(live_frames *F, const amph_view *v, amph_err *err) {
    memset(F, 0, sizeof *F);
    pthread_mutex_init(&F->mu, NULL);
    pthread_cond_init(&F->scene_cv, NULL);
    pthread_cond_init(&F->jpg_cv, NULL);
    F->front = amph_scene_create(NULL);
    F->back = amph_scene_create(NULL);
    F->view = *v;
    if (!F->front || !F->back) {
        live_frames_stop(F);
        return amph_errf(err, "out of memory");
    }
    if (pthread_create(&F->th, NULL, draw_main, F) != 0) {
        live_frames_stop(F);
        return amph_errf(err, "cannot start the drawing thread: %s", strerror(errno));
    }
    F->started = 1;
    pthread_mutex_lock(&F->mu);
    while (F->ready == 0) pthread_cond_wait(&F->jpg_cv, &F->mu);
    int ok = F->ready > 0;
    char why[600];
    snprintf(why, sizeof why, "%s", F->err);
    pthread_mutex_unlock(&F->mu);
    if (!ok) {
        live_frames_stop(F);
        return amph_errf(err, "the drawing thread cannot draw: %s", why);
    }
    return 0;
}

void live_frames_stop(live_frames *F) {
    if (F->started) {
        pthread_mutex_lock(&F->mu);
        F->stop = 1;
        pthread_cond_broadcast(&F->scene_cv);
        pthread_cond_broadcast(&F->jpg_cv);
        pthread_mutex_unlock(&F->mu);
        pthread_join(F->th, NULL);
        F->started = 0;
    }
    if (F->jpg && --F->jpg->refs == 0) free(F->jpg);
    F->jpg = NULL;
    amph_scene_destroy(F->front);
    amph_scene_destroy(F->back);
    F->front = F->back = NULL;
    pthread_cond_destroy(&F->scene_cv);
    pthread_cond_destroy(&F->jpg_cv);
    pthread_mutex_destroy(&F->mu);
}

void live_frames_submit(live_frames *F, const amph_view *v) {
    pthread_mutex_lock(&F->mu);
    amph_scene *t = F->front;
    F->front = F->back;
    F->back = t;
    F->view = *v;
    F->scene_seq++;
    pthread_cond_signal(&F->scene_cv);
    pthread_mutex_unlock(&F->mu);
}

live_blob *live_frames_newest(live_frames *F, unsigned long after, double timeout_s) {
    struct timespec ts;
    deadline_in(&ts, timeout_s);
    pthread_mutex_lock(&F->mu);
    while (!F->stop && (!F->jpg || F->jpg->seq <= after))
        if (pthread_cond_timedwait(&F->jpg_cv, &F->mu, &ts) == ETIMEDOUT) break;
    live_blob *b = NULL;
    if (!F->stop && F->jpg && F->jpg->seq > after) {
        b = F->jpg;
        b->refs++;
    }
    pthread_mutex_unlock(&F->mu);
    return b;
}

void live_frames_release(live_frames *F, live_blob *b) {
    if (!b) return;
    pthread_mutex_lock(&F->mu);
    if (--b->refs == 0) free(b);
    pthread_mutex_unlock(&F->mu);
}

void live_frames_wake(live_frames *F) {
    pthread_mutex_lock(&F->mu);
    F->stop = 1;
    pthread_cond_broadcast(&F->jpg_cv);
    pthread_cond_broadcast(&F->scene_cv);
    pthread_mutex_unlock(&F->mu);
}
