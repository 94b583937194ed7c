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
    int gpu_yuv; ///< 1: the GPU converts, slots hold yuv420p; 0: slots hold RGBA, the encoder thread converts
    uint8_t *rgba[AMPH_RECORDER_RING];        ///< frames waiting for the encoder (gpu_yuv 0)
    amph_yuv_frame slot[AMPH_RECORDER_RING]; ///< frames waiting for x264 (gpu_yuv 1)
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
        const int k = rec->tail;
        int skip = rec->failed;
        pthread_mutex_unlock(&rec->lock);
        amph_err e = {{0}};
        int bad = 0;
        double t0 = amph_clock_seconds();
        if (!skip)
            bad = (rec->gpu_yuv ? amph_mp4_push_yuv(rec->mp4, &rec->slot[k], &e)
                                : amph_mp4_push_rgba(rec->mp4, rec->rgba[k], rec->stride, &e)) != 0;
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
    for (int i = 0; i < AMPH_RECORDER_RING; i++) {
        amph_yuv_frame_free(&rec->slot[i]);
        free(rec->rgba[i]);
    }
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
    /* Where the RGB to YUV conversion runs: on a GPU, a shader pass (a
       quarter of the bytes to read back, no CPU work); on a software
       rasteriser the same pass costs three times libswscale's CPU time
       (amph_bench_render), so the encoder thread converts there, beside the
       drawing thread instead of after it. */
    rec->gpu_yuv = amph_renderer_yuv420_ok(r) && !amph_renderer_software(r);
    int bad = 0;
    for (int i = 0; i < AMPH_RECORDER_RING && !bad; i++)
        bad = rec->gpu_yuv ? amph_yuv_frame_alloc(&rec->slot[i], rec->w, rec->h, err) != 0
                           : !(rec->rgba[i] = malloc(rec->stride * (size_t)rec->h));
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

int amph_recorder_open(amph_recorder **out, amph_renderer *r, const char *path, const amph_mp4_config *enc,
                       amph_err *err) {
    *out = NULL;
    const amph_render_config *rc = amph_renderer_config(r);
    amph_mp4_config cfg = amph_mp4_config_default(rc->width, rc->height, rc->fps);
    if (enc) {
        cfg.preset = enc->preset;
        cfg.crf = enc->crf;
        cfg.threads = enc->threads;
        cfg.keyint = enc->keyint;
    }
    if (rc->width % 2 || rc->height % 2)
        return amph_errf(err, "'%s': MP4 size %dx%d: yuv420p needs an even width and height", path, rc->width,
                         rc->height);
    amph_sink sink;
    if (amph_file_sink_open(&sink, path, err)) return -1;
    amph_err e = {{0}};
    if (amph_recorder_open_sink(out, r, sink, &cfg, &e)) return amph_errf(err, "'%s': %s", path, e.msg);
    return 0;
}

// Waits for a free slot; returns its index, or -1 (with err) once the encoder failed.
static int acquire(amph_recorder *rec, amph_err *err) {
    pthread_mutex_lock(&rec->lock);
    while (rec->count == AMPH_RECORDER_RING && !rec->failed) pthread_cond_wait(&rec->freed, &rec->lock);
    int k = rec->failed ? -1 : rec->head;
    if (k < 0) amph_errf(err, "%s", rec->err.msg);
    pthread_mutex_unlock(&rec->lock);
    return k;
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
    // Draw and read back here while the encoder thread converts and runs
    // x264 on earlier frames, read straight into a free slot of the ring.
    if (amph_renderer_draw(rec->r, s, err)) return -1;
    int k = acquire(rec, err);
    if (k < 0) return -1;
    if (rec->gpu_yuv ? amph_renderer_read_yuv420(rec->r, rec->slot[k].plane[0], err)
                     : amph_renderer_read_rgba(rec->r, rec->rgba[k], rec->stride, err))
        return -1;
    submit(rec);
    return 0;
}

int amph_recorder_push_rgba(amph_recorder *rec, const uint8_t *rgba, size_t stride, amph_err *err) {
    if (stride < rec->stride) return amph_errf(err, "recorder: stride %zu is below 4 * width %d", stride, rec->w);
    int k = acquire(rec, err);
    if (k < 0) return -1;
    if (rec->gpu_yuv ? amph_mp4_convert(rec->mp4, rgba, stride, &rec->slot[k], err) : 0) return -1;
    if (!rec->gpu_yuv)
        for (int y = 0; y < rec->h; y++)
            memcpy(rec->rgba[k] + (size_t)y * rec->stride, rgba + (size_t)y * stride, rec->stride);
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

void amph_recorder_set_comment(amph_recorder *rec, const char *text) {
    /* the encoder thread never touches the metadata: no lock needed */
    amph_mp4_set_comment(rec->mp4, text);
}

double amph_recorder_encode_seconds(amph_recorder *rec) {
    pthread_mutex_lock(&rec->lock);
    double s = rec->encode_s;
    pthread_mutex_unlock(&rec->lock);
    return s;
}
