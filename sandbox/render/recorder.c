// SPDX-License-Identifier: MIT
// amphibox — PNG snapshots and the two-thread clip recorder.
#include "recorder.h"

#include "amph_clock.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "png_write.h"

int amph_render_snapshot(amph_renderer *r, const amph_scene *s, const char *path, amph_err *err) {
    const amph_render_config *c = amph_renderer_config(r);
    size_t stride = (size_t)c->width * 4;
    uint8_t *pix = malloc(stride * (size_t)c->height);
    if (!pix) return amph_errf(err, "snapshot: out of memory for %dx%d px", c->width, c->height);
    int ret = amph_renderer_draw(r, s, err);
    if (!ret) ret = amph_renderer_read_rgba(r, pix, stride, err);
    if (!ret) ret = amph_png_write(path, pix, c->width, c->height, stride, err);
    free(pix);
    return ret;
}

struct amph_recorder {
    amph_renderer *r;
    amph_mp4 *mp4;
    int w, h;
    size_t stride;
    uint8_t *rgba;                         ///< read-back buffer (drawing thread)
    amph_yuv_frame slot[AMPH_RECORDER_RING]; ///< converted frames waiting for x264
    int head, tail, count; ///< next slot to fill, next to encode, slots queued (the one encoding included)
    int closing, stop, failed;
    int64_t frames;
    double encode_s;
    amph_err err; ///< the encoder's first failure
    pthread_mutex_t lock;
    pthread_cond_t ready, freed;
    pthread_t thread;
    int thread_started;
};


static void *encoder_main(void *arg) {
    amph_recorder *rec = arg;
    pthread_mutex_lock(&rec->lock);
    for (;;) {
        while (rec->count == 0 && !rec->closing && !rec->stop) pthread_cond_wait(&rec->ready, &rec->lock);
        if (rec->stop || rec->count == 0) break;
        const amph_yuv_frame *pic = &rec->slot[rec->tail];
        int skip = rec->failed;
        pthread_mutex_unlock(&rec->lock);
        amph_err e = {{0}};
        int bad = 0;
        double t0 = amph_clock_seconds();
        if (!skip) bad = amph_mp4_push_yuv(rec->mp4, pic, &e) != 0;
        double dt = amph_clock_seconds() - t0;
        pthread_mutex_lock(&rec->lock);
        rec->encode_s += dt;
        if (bad && !rec->failed) {
            rec->failed = 1;
            rec->err = e;
        }
        rec->tail = (rec->tail + 1) % AMPH_RECORDER_RING;
        rec->count--;
        pthread_cond_signal(&rec->freed);
    }
    pthread_mutex_unlock(&rec->lock);
    return NULL;
}

static void destroy(amph_recorder *rec) {
    for (int i = 0; i < AMPH_RECORDER_RING; i++) amph_yuv_frame_free(&rec->slot[i]);
    free(rec->rgba);
    pthread_mutex_destroy(&rec->lock);
    pthread_cond_destroy(&rec->ready);
    pthread_cond_destroy(&rec->freed);
    free(rec);
}

int amph_recorder_open_sink(amph_recorder **out, amph_renderer *r, amph_sink sink, const amph_mp4_config *cfg,
                            amph_err *err) {
    *out = NULL;
    const amph_render_config *rc = amph_renderer_config(r);
    if (cfg->width != rc->width || cfg->height != rc->height) {
        if (sink.finish) sink.finish(sink.ctx, 0, NULL);
        return amph_errf(err, "recorder: clip size %dx%d differs from the renderer's %dx%d", cfg->width, cfg->height,
                         rc->width, rc->height);
    }
    amph_recorder *rec = calloc(1, sizeof *rec);
    if (!rec) {
        if (sink.finish) sink.finish(sink.ctx, 0, NULL);
        return amph_errf(err, "recorder: out of memory");
    }
    pthread_mutex_init(&rec->lock, NULL);
    pthread_cond_init(&rec->ready, NULL);
    pthread_cond_init(&rec->freed, NULL);
    rec->r = r;
    rec->w = rc->width;
    rec->h = rc->height;
    rec->stride = (size_t)rec->w * 4;
    rec->rgba = malloc(rec->stride * (size_t)rec->h);
    int bad = !rec->rgba;
    for (int i = 0; i < AMPH_RECORDER_RING && !bad; i++)
        bad = amph_yuv_frame_alloc(&rec->slot[i], rec->w, rec->h, err) != 0;
    if (bad) {
        if (sink.finish) sink.finish(sink.ctx, 0, NULL);
        destroy(rec);
        return amph_errf(err, "recorder: out of memory for %d frames of %dx%d px (or odd sizes)", AMPH_RECORDER_RING,
                         rc->width, rc->height);
    }
    if (amph_mp4_open_sink(&rec->mp4, sink, cfg, err)) { // finishes the sink on failure
        destroy(rec);
        return -1;
    }
    if (pthread_create(&rec->thread, NULL, encoder_main, rec) != 0) {
        amph_mp4_abort(rec->mp4);
        destroy(rec);
        return amph_errf(err, "recorder: cannot start the encoder thread");
    }
    rec->thread_started = 1;
    *out = rec;
    return 0;
}

int amph_recorder_open(amph_recorder **out, amph_renderer *r, const char *path, amph_err *err) {
    *out = NULL;
    const amph_render_config *rc = amph_renderer_config(r);
    amph_mp4_config cfg = amph_mp4_config_default(rc->width, rc->height, rc->fps);
    if (rc->width % 2 || rc->height % 2)
        return amph_errf(err, "'%s': MP4 size %dx%d: yuv420p needs an even width and height", path, rc->width,
                         rc->height);
    amph_sink sink;
    if (amph_file_sink_open(&sink, path, err)) return -1;
    amph_err e = {{0}};
    if (amph_recorder_open_sink(out, r, sink, &cfg, &e)) return amph_errf(err, "'%s': %s", path, e.msg);
    return 0;
}

// Waits for a free slot; returns it, or NULL (with err) once the encoder failed.
static amph_yuv_frame *acquire(amph_recorder *rec, amph_err *err) {
    pthread_mutex_lock(&rec->lock);
    while (rec->count == AMPH_RECORDER_RING && !rec->failed) pthread_cond_wait(&rec->freed, &rec->lock);
    amph_yuv_frame *p = rec->failed ? NULL : &rec->slot[rec->head];
    if (!p) amph_errf(err, "%s", rec->err.msg);
    pthread_mutex_unlock(&rec->lock);
    return p;
}

static void submit(amph_recorder *rec) {
    pthread_mutex_lock(&rec->lock);
    rec->head = (rec->head + 1) % AMPH_RECORDER_RING;
    rec->count++;
    rec->frames++;
    pthread_cond_signal(&rec->ready);
    pthread_mutex_unlock(&rec->lock);
}

int amph_recorder_frame(amph_recorder *rec, const amph_scene *s, amph_err *err) {
    // Draw, read back and convert here while the encoder thread runs x264 on
    // earlier frames: the ring carries yuv420p, 1.5 bytes a pixel.
    if (amph_renderer_draw(rec->r, s, err)) return -1;
    if (amph_renderer_read_rgba(rec->r, rec->rgba, rec->stride, err)) return -1;
    return amph_recorder_push_rgba(rec, rec->rgba, rec->stride, err);
}

int amph_recorder_push_rgba(amph_recorder *rec, const uint8_t *rgba, size_t stride, amph_err *err) {
    if (stride < rec->stride) return amph_errf(err, "recorder: stride %zu is below 4 * width %d", stride, rec->w);
    amph_yuv_frame *p = acquire(rec, err);
    if (!p) return -1;
    if (amph_mp4_convert(rec->mp4, rgba, stride, p, err)) return -1;
    submit(rec);
    return 0;
}

static void join(amph_recorder *rec, int stop) {
    pthread_mutex_lock(&rec->lock);
    rec->closing = 1;
    if (stop) rec->stop = 1;
    pthread_cond_signal(&rec->ready);
    pthread_mutex_unlock(&rec->lock);
    if (rec->thread_started) pthread_join(rec->thread, NULL);
    rec->thread_started = 0;
}

int amph_recorder_close(amph_recorder *rec, amph_err *err) {
    if (!rec) return 0;
    join(rec, 0);
    int ret;
    if (rec->failed) {
        ret = amph_errf(err, "%s", rec->err.msg);
        amph_mp4_abort(rec->mp4);
    } else {
        ret = amph_mp4_close(rec->mp4, err);
    }
    destroy(rec);
    return ret;
}

void amph_recorder_abort(amph_recorder *rec) {
    if (!rec) return;
    join(rec, 1);
    amph_mp4_abort(rec->mp4);
    destroy(rec);
}

int64_t amph_recorder_frames(const amph_recorder *rec) { return rec->frames; }

double amph_recorder_encode_seconds(amph_recorder *rec) {
    pthread_mutex_lock(&rec->lock);
    double s = rec->encode_s;
    pthread_mutex_unlock(&rec->lock);
    return s;
}
