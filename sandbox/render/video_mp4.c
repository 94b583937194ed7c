// SPDX-License-Identifier: MIT
// amphibox — H.264 MP4 writer: libswscale RGBA -> yuv420p, libx264 through
// libavcodec, libavformat's mp4 muxer on an AVIOContext that calls an amph_sink.
#include "video_mp4.h"

#include <dlfcn.h>
#include <errno.h>
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define IO_BUFFER_SIZE (256 * 1024)

struct amph_mp4 {
    amph_mp4_config cfg;
    amph_sink sink;
    AVFormatContext *oc;
    AVIOContext *pb;
    AVStream *st;
    AVCodecContext *cc;
    AVFrame *frame;
    AVPacket *pkt;
    struct SwsContext *sws;
    int64_t frames;
    int header_written;
    int failed;            ///< 1 after the first failure: later calls fail, close discards
    char io_why[200];      ///< the sink's reason for the first failed write or seek
    amph_err first;        ///< the first failure
};

/* ---------------------------------------------------------------- libav messages */

// The last error libav logged on this thread (e.g. x264's reason for refusing
// an option); appended to the next message. Nothing is printed.
static _Thread_local char t_av_msg[256];
static pthread_once_t g_av_once = PTHREAD_ONCE_INIT;

/* ---------------------------------------------------------------- libav, loaded on first use */

// FFmpeg's libraries and what they pull in (x264, x265, gnutls, ...) take
// about 65 ms of every start of the program, which most runs (a sweep, a
// shard on a cluster node, a test) never need. So they are loaded when the
// first clip is opened, by the sonames this build was compiled against
// (AMPH_SO_*, from pkg-config), and called through this table.
#define AMPH_AV_FUNCS(X) \
    X(av_dict_free) \
    X(av_dict_set) \
    X(av_frame_alloc) \
    X(av_frame_free) \
    X(av_frame_get_buffer) \
    X(av_frame_make_writable) \
    X(av_free) \
    X(av_freep) \
    X(av_image_copy) \
    X(av_interleaved_write_frame) \
    X(av_log_set_callback) \
    X(av_log_set_level) \
    X(av_malloc) \
    X(av_packet_alloc) \
    X(av_packet_free) \
    X(av_packet_rescale_ts) \
    X(av_strerror) \
    X(av_write_trailer) \
    X(avcodec_alloc_context3) \
    X(avcodec_find_encoder_by_name) \
    X(avcodec_free_context) \
    X(avcodec_open2) \
    X(avcodec_parameters_from_context) \
    X(avcodec_receive_packet) \
    X(avcodec_send_frame) \
    X(avformat_alloc_output_context2) \
    X(avformat_free_context) \
    X(avformat_new_stream) \
    X(avformat_write_header) \
    X(avio_alloc_context) \
    X(avio_context_free) \
    X(avio_flush) \
    X(sws_freeContext) \
    X(sws_getCoefficients) \
    X(sws_getContext) \
    X(sws_scale) \
    X(sws_setColorspaceDetails) \

static struct {
#define AMPH_AV_SLOT(f) __typeof__(&f) f;
    AMPH_AV_FUNCS(AMPH_AV_SLOT)
#undef AMPH_AV_SLOT
} g_av;
static char g_av_error[600]; ///< why libav could not be loaded ("" when it is)
#define AV(f) (g_av.f)

/* Loads the four libraries and every function of the table; on failure
   g_av_error says which and why. */
static void av_load(void) {
    static const char *const libs[] = {AMPH_SO_AVUTIL, AMPH_SO_SWSCALE, AMPH_SO_AVCODEC, AMPH_SO_AVFORMAT};
    void *h[4];
    for (int i = 0; i < 4; i++)
        if (!(h[i] = dlopen(libs[i], RTLD_NOW | RTLD_LOCAL))) {
            snprintf(g_av_error, sizeof g_av_error, "cannot load %s: %s", libs[i], dlerror());
            return;
        }
    void *sym;
#define AMPH_AV_FIND(f)                                                                              \
    sym = NULL;                                                                                      \
    for (int i = 0; i < 4 && !sym; i++) sym = dlsym(h[i], #f);                                       \
    if (!sym) {                                                                                      \
        snprintf(g_av_error, sizeof g_av_error, "FFmpeg's libraries (%s, ...) have no %s", libs[3], #f); \
        return;                                                                                      \
    }                                                                                                \
    memcpy(&g_av.f, &sym, sizeof sym);
    AMPH_AV_FUNCS(AMPH_AV_FIND)
#undef AMPH_AV_FIND
}

static void on_av_log(void *avcl, int level, const char *fmt, va_list vl) {
    (void)avcl;
    if (level > AV_LOG_ERROR) return;
    vsnprintf(t_av_msg, sizeof t_av_msg, fmt, vl);
    size_t n = strlen(t_av_msg);
    while (n && (t_av_msg[n - 1] == '\n' || t_av_msg[n - 1] == ' ')) t_av_msg[--n] = '\0';
}

static void av_setup(void) {
    av_load();
    if (g_av_error[0]) return;
    AV(av_log_set_level)(AV_LOG_ERROR);
    AV(av_log_set_callback)(on_av_log);
}

static int av_fail(amph_mp4 *v, amph_err *err, const char *what, int averr) {
    char e[AV_ERROR_MAX_STRING_SIZE] = "";
    AV(av_strerror)(averr, e, sizeof e);
    if (v && v->io_why[0])
        amph_errf(err, "MP4: %s: %s", what, v->io_why);
    else if (t_av_msg[0])
        amph_errf(err, "MP4: %s: %s (%s)", what, e, t_av_msg);
    else
        amph_errf(err, "MP4: %s: %s", what, e);
    t_av_msg[0] = '\0';
    if (v && !v->failed) {
        v->failed = 1;
        if (err) v->first = *err;
        else amph_errf(&v->first, "MP4: %s: %s", what, e);
    }
    return -1;
}

static int fail(amph_mp4 *v, amph_err *err, const char *msg) {
    amph_errf(err, "MP4: %s", msg);
    if (v && !v->failed) {
        v->failed = 1;
        amph_errf(&v->first, "MP4: %s", msg);
    }
    return -1;
}

/* ---------------------------------------------------------------- AVIO on a sink */

#if LIBAVFORMAT_VERSION_MAJOR >= 61
static int io_write(void *opaque, const uint8_t *buf, int n) {
#else
static int io_write(void *opaque, uint8_t *buf, int n) {
#endif
    amph_mp4 *v = opaque;
    if (v->sink.write(v->sink.ctx, buf, (size_t)n) != 0) {
        if (!v->io_why[0]) {
            const char *why = v->sink.why ? v->sink.why(v->sink.ctx) : NULL;
            snprintf(v->io_why, sizeof v->io_why, "write failed: %s", why ? why : "the output refused the bytes");
        }
        return AVERROR(EIO);
    }
    return n;
}

static int64_t io_seek(void *opaque, int64_t offset, int whence) {
    amph_mp4 *v = opaque;
    whence &= ~AVSEEK_FORCE;
    if (whence == AVSEEK_SIZE) return AVERROR(ENOSYS);
    int64_t r = v->sink.seek(v->sink.ctx, offset, whence);
    if (r < 0) {
        if (!v->io_why[0]) {
            const char *why = v->sink.why ? v->sink.why(v->sink.ctx) : NULL;
            snprintf(v->io_why, sizeof v->io_why, "seek failed: %s", why ? why : "the output cannot seek");
        }
        return AVERROR(EIO);
    }
    return r;
}

/* ---------------------------------------------------------------- open */

amph_mp4_config amph_mp4_config_default(int width, int height, int fps) {
    /* ultrafast at CRF 28 keeps a clip of this program's flat shapes as close
       to the lossless picture as veryfast at CRF 21 did (SSIM 0.9972 against
       0.9967, 10 s at 1280x720) for a third of the encoder's time; the file
       is about twice as big (README, "Benchmarks") */
    return (amph_mp4_config){.width = width, .height = height, .fps = fps, .crf = AMPH_MP4_CRF_DEFAULT,
                             .preset = AMPH_MP4_PRESET_DEFAULT, .threads = 1, .keyint = 0};
}

static void release(amph_mp4 *v) {
    if (!v) return;
    AV(sws_freeContext)(v->sws);
    AV(av_frame_free)(&v->frame);
    AV(av_packet_free)(&v->pkt);
    AV(avcodec_free_context)(&v->cc);
    if (v->pb) {
        AV(av_freep)(&v->pb->buffer);
        AV(avio_context_free)(&v->pb);
    }
    AV(avformat_free_context)(v->oc);
    free(v);
}

static int check_config(const amph_mp4_config *c, amph_err *err) {
    if (c->width < 2 || c->height < 2 || c->width > 16384 || c->height > 16384)
        return amph_errf(err, "MP4 size %dx%d: width and height must be 2..16384 px", c->width, c->height);
    if (c->width % 2 || c->height % 2)
        return amph_errf(err, "MP4 size %dx%d: yuv420p needs an even width and height", c->width, c->height);
    if (c->fps < 1 || c->fps > 240) return amph_errf(err, "MP4 fps %d: must be 1..240", c->fps);
    if (c->crf < 0 || c->crf > 51) return amph_errf(err, "MP4 crf %d: must be 0..51", c->crf);
    if (c->threads < 0 || c->threads > 64) return amph_errf(err, "MP4 threads %d: must be 0..64", c->threads);
    if (c->keyint < 0) return amph_errf(err, "MP4 keyint %d: must be 0 or more", c->keyint);
    static const char *presets[] = {"ultrafast", "superfast", "veryfast", "faster", "fast",
                                    "medium",    "slow",      "slower",   "veryslow", "placebo"};
    for (size_t i = 0; c->preset && i < sizeof presets / sizeof presets[0]; i++)
        if (!strcmp(c->preset, presets[i])) return 0;
    return amph_errf(err, "MP4: x264 preset '%s' is not one of ultrafast superfast veryfast faster fast medium "
                          "slow slower veryslow placebo", c->preset ? c->preset : "");
}

int amph_mp4_open_sink(amph_mp4 **out, amph_sink sink, const amph_mp4_config *cfg, amph_err *err) {
    *out = NULL;
    pthread_once(&g_av_once, av_setup);
    t_av_msg[0] = '\0';
    if (g_av_error[0]) {
        if (sink.finish) sink.finish(sink.ctx, 0, NULL);
        return amph_errf(err, "MP4: %s", g_av_error);
    }
    if (check_config(cfg, err) || !sink.write || !sink.seek) {
        if (sink.write && !sink.seek) amph_errf(err, "MP4: the output cannot seek (the mp4 index is written last)");
        if (!sink.write) amph_errf(err, "MP4: no output");
        if (sink.finish) sink.finish(sink.ctx, 0, NULL);
        return -1;
    }
    amph_mp4 *v = calloc(1, sizeof *v);
    if (!v) {
        if (sink.finish) sink.finish(sink.ctx, 0, NULL);
        return amph_errf(err, "MP4: out of memory");
    }
    v->cfg = *cfg;
    v->sink = sink;
    const amph_mp4_config *c = &v->cfg;
    int r;
    const AVCodec *codec = AV(avcodec_find_encoder_by_name)("libx264");
    if (!codec) {
        fail(v, err, "libavcodec has no libx264 encoder (Debian's libavcodec59 links libx264)");
        goto failed;
    }
    if ((r = AV(avformat_alloc_output_context2)(&v->oc, NULL, "mp4", NULL)) < 0) {
        av_fail(v, err, "no mp4 muxer", r);
        goto failed;
    }
    uint8_t *buf = AV(av_malloc)(IO_BUFFER_SIZE);
    if (buf) v->pb = AV(avio_alloc_context)(buf, IO_BUFFER_SIZE, 1, v, NULL, io_write, io_seek);
    if (!v->pb) {
        AV(av_free)(buf);
        fail(v, err, "out of memory");
        goto failed;
    }
    v->oc->pb = v->pb;
    v->oc->flags |= AVFMT_FLAG_CUSTOM_IO;
    v->st = AV(avformat_new_stream)(v->oc, NULL);
    v->cc = AV(avcodec_alloc_context3)(codec);
    v->frame = AV(av_frame_alloc)();
    v->pkt = AV(av_packet_alloc)();
    if (!v->st || !v->cc || !v->frame || !v->pkt) {
        fail(v, err, "out of memory");
        goto failed;
    }
    AVCodecContext *cc = v->cc;
    cc->width = c->width;
    cc->height = c->height;
    cc->pix_fmt = AV_PIX_FMT_YUV420P;
    cc->time_base = (AVRational){1, c->fps};
    cc->framerate = (AVRational){c->fps, 1};
    cc->sample_aspect_ratio = (AVRational){1, 1};
    cc->thread_count = c->threads;
    if (c->keyint > 0) cc->gop_size = c->keyint;
    cc->color_range = AVCOL_RANGE_MPEG;
    cc->colorspace = AVCOL_SPC_BT709;
    cc->color_primaries = AVCOL_PRI_BT709;
    cc->color_trc = AVCOL_TRC_BT709;
    if (v->oc->oformat->flags & AVFMT_GLOBALHEADER) cc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary *opts = NULL;
    char crf[16];
    snprintf(crf, sizeof crf, "%d", c->crf);
    AV(av_dict_set)(&opts, "preset", c->preset, 0);
    AV(av_dict_set)(&opts, "crf", crf, 0);
    r = AV(avcodec_open2)(cc, codec, &opts);
    AV(av_dict_free)(&opts);
    if (r < 0) {
        av_fail(v, err, "opening libx264 (preset, crf, size)", r);
        goto failed;
    }
    if ((r = AV(avcodec_parameters_from_context)(v->st->codecpar, cc)) < 0) {
        av_fail(v, err, "stream parameters", r);
        goto failed;
    }
    v->st->time_base = cc->time_base;
    v->st->avg_frame_rate = cc->framerate;
    if ((r = AV(avformat_write_header)(v->oc, NULL)) < 0) {
        av_fail(v, err, "writing the mp4 header", r);
        goto failed;
    }
    v->header_written = 1;
    v->frame->format = AV_PIX_FMT_YUV420P;
    v->frame->width = c->width;
    v->frame->height = c->height;
    if ((r = AV(av_frame_get_buffer)(v->frame, 0)) < 0) {
        av_fail(v, err, "frame buffer", r);
        goto failed;
    }
    v->sws = AV(sws_getContext)(c->width, c->height, AV_PIX_FMT_RGBA, c->width, c->height, AV_PIX_FMT_YUV420P,
                            SWS_BILINEAR, NULL, NULL, NULL);
    if (!v->sws) {
        fail(v, err, "libswscale cannot convert RGBA to yuv420p");
        goto failed;
    }
    // RGB in full range -> BT.709 YUV in limited (video) range, as tagged above.
    const int *bt709 = AV(sws_getCoefficients)(SWS_CS_ITU709);
    AV(sws_setColorspaceDetails)(v->sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
    *out = v;
    return 0;
failed:
    if (v->sink.finish) v->sink.finish(v->sink.ctx, 0, NULL);
    release(v);
    return -1;
}

int amph_mp4_open_ex(amph_mp4 **out, const char *path, const amph_mp4_config *cfg, amph_err *err) {
    *out = NULL;
    if (check_config(cfg, err)) return -1; // before the temporary file exists
    amph_sink sink;
    if (amph_file_sink_open(&sink, path, err)) return -1;
    amph_err e = {{0}};
    if (amph_mp4_open_sink(out, sink, cfg, &e)) return amph_errf(err, "'%s': %s", path, e.msg);
    return 0;
}

int amph_mp4_open(amph_mp4 **out, const char *path, int width, int height, int fps, amph_err *err) {
    amph_mp4_config cfg = amph_mp4_config_default(width, height, fps);
    return amph_mp4_open_ex(out, path, &cfg, err);
}

/* ---------------------------------------------------------------- frames */

// Sends frame (NULL: flush) and writes every packet the encoder gives back.
static int encode(amph_mp4 *v, AVFrame *frame, amph_err *err) {
    int r = AV(avcodec_send_frame)(v->cc, frame);
    if (r < 0) return av_fail(v, err, "encoding a frame", r);
    for (;;) {
        r = AV(avcodec_receive_packet)(v->cc, v->pkt);
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) break;
        if (r < 0) return av_fail(v, err, "encoding a frame", r);
        AV(av_packet_rescale_ts)(v->pkt, v->cc->time_base, v->st->time_base);
        v->pkt->stream_index = v->st->index;
        r = AV(av_interleaved_write_frame)(v->oc, v->pkt); // takes the packet's data
        if (r < 0) return av_fail(v, err, "writing a packet", r);
    }
    if (v->pb->error < 0) return av_fail(v, err, "writing", v->pb->error);
    return 0;
}

int amph_yuv_frame_alloc(amph_yuv_frame *f, int width, int height, amph_err *err) {
    memset(f, 0, sizeof *f);
    if (width < 2 || height < 2 || width % 2 || height % 2)
        return amph_errf(err, "yuv420p picture %dx%d: needs an even width and height", width, height);
    f->width = width, f->height = height;
    /* packed: the three planes one after the other, no row padding, as the
       renderer's YUV read-back writes them */
    f->stride[0] = width;
    f->stride[1] = f->stride[2] = width / 2;
    size_t ysz = (size_t)f->stride[0] * (size_t)height, csz = (size_t)f->stride[1] * (size_t)(height / 2);
    uint8_t *p = AV(av_malloc)(ysz + 2 * csz);
    if (!p) return amph_errf(err, "yuv420p picture %dx%d: out of memory", width, height);
    f->plane[0] = p, f->plane[1] = p + ysz, f->plane[2] = p + ysz + csz;
    return 0;
}

void amph_yuv_frame_free(amph_yuv_frame *f) {
    AV(av_free)(f->plane[0]);
    memset(f, 0, sizeof *f);
}

int amph_mp4_convert(amph_mp4 *v, const uint8_t *rgba, size_t stride, amph_yuv_frame *f, amph_err *err) {
    if (stride < (size_t)v->cfg.width * 4 || stride > (size_t)INT32_MAX)
        return amph_errf(err, "MP4: frame stride %zu is below 4 * width %d", stride, v->cfg.width);
    if (f->width != v->cfg.width || f->height != v->cfg.height)
        return amph_errf(err, "MP4: picture %dx%d differs from the clip's %dx%d", f->width, f->height, v->cfg.width,
                         v->cfg.height);
    const uint8_t *src[4] = {rgba, NULL, NULL, NULL};
    const int src_stride[4] = {(int)stride, 0, 0, 0};
    uint8_t *dst[4] = {f->plane[0], f->plane[1], f->plane[2], NULL};
    int dst_stride[4] = {f->stride[0], f->stride[1], f->stride[2], 0};
    AV(sws_scale)(v->sws, src, src_stride, 0, v->cfg.height, dst, dst_stride);
    return 0;
}

int amph_mp4_push_yuv(amph_mp4 *v, const amph_yuv_frame *f, amph_err *err) {
    if (v->failed) return amph_errf(err, "%s", v->first.msg);
    if (f->width != v->cfg.width || f->height != v->cfg.height)
        return fail(v, err, "picture size differs from the clip's");
    int r = AV(av_frame_make_writable)(v->frame);
    if (r < 0) return av_fail(v, err, "frame buffer", r);
    const uint8_t *src[4] = {f->plane[0], f->plane[1], f->plane[2], NULL};
    const int src_stride[4] = {f->stride[0], f->stride[1], f->stride[2], 0};
    AV(av_image_copy)(v->frame->data, v->frame->linesize, src, src_stride, AV_PIX_FMT_YUV420P, f->width, f->height);
    v->frame->pts = v->frames;
    if (encode(v, v->frame, err)) return -1;
    v->frames++;
    return 0;
}

int amph_mp4_push_rgba(amph_mp4 *v, const uint8_t *rgba, size_t stride, amph_err *err) {
    if (v->failed) return amph_errf(err, "%s", v->first.msg);
    if (stride < (size_t)v->cfg.width * 4 || stride > (size_t)INT32_MAX)
        return fail(v, err, "frame stride is below 4 * width or too large");
    int r = AV(av_frame_make_writable)(v->frame);
    if (r < 0) return av_fail(v, err, "frame buffer", r);
    amph_rgba_to_yuv420(rgba, stride, v->cfg.width, v->cfg.height, v->frame->data, v->frame->linesize);
    v->frame->pts = v->frames;
    if (encode(v, v->frame, err)) return -1;
    v->frames++;
    return 0;
}

int amph_mp4_close(amph_mp4 *v, amph_err *err) {
    if (!v) return 0;
    t_av_msg[0] = '\0';
    amph_err e = {{0}};
    if (!v->failed) encode(v, NULL, &e);
    if (!v->failed) {
        int r = AV(av_write_trailer)(v->oc);
        if (r < 0) av_fail(v, &e, "writing the mp4 index", r);
        else {
            AV(avio_flush)(v->pb);
            if (v->pb->error < 0) av_fail(v, &e, "writing", v->pb->error);
        }
    }
    int ret;
    if (v->failed) {
        ret = amph_errf(err, "%s", v->first.msg);
        if (v->sink.finish) v->sink.finish(v->sink.ctx, 0, NULL);
    } else {
        ret = v->sink.finish ? v->sink.finish(v->sink.ctx, 1, err) : 0;
    }
    release(v);
    return ret;
}

void amph_mp4_abort(amph_mp4 *v) {
    if (!v) return;
    if (v->sink.finish) v->sink.finish(v->sink.ctx, 0, NULL);
    release(v);
}

int64_t amph_mp4_frames(const amph_mp4 *v) { return v->frames; }

void amph_mp4_set_comment(amph_mp4 *v, const char *text) {
    /* the mp4 muxer writes the metadata into the index, at the end */
    if (v && v->oc) AV(av_dict_set)(&v->oc->metadata, "comment", text && text[0] ? text : NULL, 0);
}
