// SPDX-License-Identifier: MIT
// amphibox — MP4 clips through libavformat/libavcodec: H.264 (libx264),
// yuv420p (RGBA converted with libswscale, BT.709, limited range), one frame
// each 1/fps s of video time, pts = frame index. Written through an amph_sink
// (an AVIOContext whose write and seek callbacks call it), atomically when to
// a path: a temporary file beside it, renamed onto the path by a successful
// amph_mp4_close and removed otherwise.
//
// Defaults (amph_mp4_config_default): preset "ultrafast", CRF 28, 1 x264
// thread, x264's key-frame interval (250), BT.709 tags. For this program's
// flat shapes ultrafast at CRF 28 stays as close to the lossless picture as
// veryfast at CRF 21 (SSIM 0.9972 against 0.9967) in a third of the encoder
// time, for about twice the bytes; in the recorder, conversion and x264
// share one thread beside the drawing thread (tests/bench_render.c).
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_VIDEO_MP4_H
#define AMPH_VIDEO_MP4_H

#include <stddef.h>
#include <stdint.h>

#include "amph_error.h"
#include "file_sink.h"

#ifdef __cplusplus
extern "C" {
#endif

/// How a clip is encoded.
/// The default encoder settings (see above).
#define AMPH_MP4_PRESET_DEFAULT "ultrafast"
#define AMPH_MP4_CRF_DEFAULT 28

typedef struct amph_mp4_config {
    int width, height;  ///< px, both even (yuv420p halves the chroma planes)
    int fps;            ///< frames per second of video time, 1..240
    int crf;            ///< x264 constant rate factor, 0..51 (lower: better, bigger)
    const char *preset; ///< x264 preset: "ultrafast" .. "veryslow"
    int threads;        ///< x264 threads, 0: x264 chooses (1.5 x cores)
    int keyint;         ///< frames between key frames, 0: x264's default (250)
} amph_mp4_config;

/// The defaults for a width x height px clip at fps frames/s.
amph_mp4_config amph_mp4_config_default(int width, int height, int fps);

/// An MP4 being written.
typedef struct amph_mp4 amph_mp4;

/// Opens `path` for a width x height px clip at fps frames/s with the default
/// settings. The temporary file is made here: a missing folder, a path through
/// a regular file or odd sizes fail now.
int amph_mp4_open(amph_mp4 **out, const char *path, int width, int height, int fps, amph_err *err);

/// As amph_mp4_open, with explicit settings.
int amph_mp4_open_ex(amph_mp4 **out, const char *path, const amph_mp4_config *cfg, amph_err *err);

/// Opens a clip written to `sink`, which must be seekable (MP4 writes its
/// index at the end and patches sizes). Takes the sink: amph_mp4_close and
/// amph_mp4_abort call its finish, and so does this function when it fails.
int amph_mp4_open_sink(amph_mp4 **out, amph_sink sink, const amph_mp4_config *cfg, amph_err *err);

/// Encodes one RGBA8 frame (width x height px, rows top first, `stride` bytes
/// apart) with pts = the number of frames pushed before it. After a failure
/// every later push fails too; end with amph_mp4_close or amph_mp4_abort.
int amph_mp4_push_rgba(amph_mp4 *v, const uint8_t *rgba, size_t stride, amph_err *err);

/// A yuv420p picture in memory (BT.709, limited range), as amph_mp4_convert
/// makes it: plane 0 is Y at full size, planes 1 and 2 are U and V at half
/// width and half height.
typedef struct amph_yuv_frame {
    int width, height; ///< px
    uint8_t *plane[3];
    int stride[3];     ///< bytes between rows of each plane
} amph_yuv_frame;

/// Allocates a width x height px picture (even sizes).
int amph_yuv_frame_alloc(amph_yuv_frame *f, int width, int height, amph_err *err);
/// Frees the planes (a zeroed frame is fine).
void amph_yuv_frame_free(amph_yuv_frame *f);

/// Converts an RGBA8 frame (rows top first, `stride` bytes apart) into f with
/// libswscale, as amph_mp4_push_rgba does. It touches only the converter, so
/// one thread may convert while another pushes (amph_mp4_push_yuv); two
/// threads must not convert at once.
int amph_mp4_convert(amph_mp4 *v, const uint8_t *rgba, size_t stride, amph_yuv_frame *f, amph_err *err);

/// Converts an RGBA8 frame (full range) to yuv420p planes (BT.709, limited
/// range) in plain C: luma per pixel, chroma from the mean of each 2 x 2
/// block, 16-bit fixed point rounded to nearest. Within one level of
/// libswscale's luma everywhere and of its chroma on average (its bilinear
/// filter differs at edges), for a third of its time; amph_mp4_push_rgba
/// uses it. width and height even.
void amph_rgba_to_yuv420(const uint8_t *rgba, size_t stride, int width, int height, uint8_t *const plane[3],
                         const int plane_stride[3]);

/// Encodes a picture made by amph_mp4_convert (copied: f may be reused at
/// once); pts and failures as amph_mp4_push_rgba.
int amph_mp4_push_yuv(amph_mp4 *v, const amph_yuv_frame *f, amph_err *err);

/// Flushes the encoder, writes the MP4 index and commits the output (renames
/// the temporary file onto the path). After an earlier failure it discards the
/// output instead and returns that failure. Frees v.
int amph_mp4_close(amph_mp4 *v, amph_err *err);

/// Stops and discards the output (removes the temporary file). Frees v; NULL is fine.
void amph_mp4_abort(amph_mp4 *v);

/// Frames pushed so far.
int64_t amph_mp4_frames(const amph_mp4 *v);

/// Sets the clip's "comment" metadata tag (provenance: how to make it
/// again); takes effect when the clip is closed. NULL or "" removes it.
void amph_mp4_set_comment(amph_mp4 *v, const char *text);

#ifdef __cplusplus
}
#endif

#endif
