// SPDX-License-Identifier: MIT
// amphibox — frames to files: a PNG still of one scene (amph_render_snapshot),
// and a clip recorder that draws and reads back on the caller's thread (the
// one where the GL context is current) while an encoder thread converts to
// yuv420p and runs x264 on earlier frames, through a ring of
// AMPH_RECORDER_RING frames (on a GPU, a shader pass converts before the
// read-back and the ring carries yuv420p).
// The caller renders one frame each 1/fps s of video time, that is each
// amph_render_frame_dt() simulated seconds.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err; a clip that failed leaves
// no file behind.
#ifndef AMPH_RECORDER_H
#define AMPH_RECORDER_H

#include <stddef.h>
#include <stdint.h>

#include "amph_error.h"
#include "amph_scene.h"
#include "file_sink.h"
#include "render_draw.h"
#include "video_mp4.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Frames in flight between the drawing thread and the encoder thread.
#define AMPH_RECORDER_RING 3

/// Draws s with r, reads it back and writes it to `path` as a PNG, atomically.
int amph_render_snapshot(amph_renderer *r, const amph_scene *s, const char *path, amph_err *err);

/// A clip being recorded.
typedef struct amph_recorder amph_recorder;

/// Starts a clip at `path` of r's size and fps with enc's preset, CRF,
/// threads and key-frame interval (NULL: amph_mp4_config_default). r must
/// outlive the recorder and be used on this thread only.
int amph_recorder_open(amph_recorder **out, amph_renderer *r, const char *path, const amph_mp4_config *enc,
                       amph_err *err);

/// Starts a clip written to `sink` (taken, as amph_mp4_open_sink does) with
/// explicit encoder settings; cfg's size must be r's.
int amph_recorder_open_sink(amph_recorder **out, amph_renderer *r, amph_sink sink, const amph_mp4_config *cfg,
                            amph_err *err);

/// Draws scene s, reads it back into a free ring slot and queues it for the
/// encoder (waits while all slots are busy). Fails once the encoder has failed.
int amph_recorder_frame(amph_recorder *rec, const amph_scene *s, amph_err *err);

/// Queues an RGBA8 frame of the renderer's size (rows top first, `stride`
/// bytes apart), copied into a ring slot.
int amph_recorder_push_rgba(amph_recorder *rec, const uint8_t *rgba, size_t stride, amph_err *err);

/// Encodes what is queued, finalises the MP4 and commits it (rename onto the
/// path); after any failure discards it and returns the failure. Frees rec.
int amph_recorder_close(amph_recorder *rec, amph_err *err);

/// Stops at once and discards the clip (removes the temporary file). Frees
/// rec; NULL is fine.
void amph_recorder_abort(amph_recorder *rec);

/// Frames queued so far.
int64_t amph_recorder_frames(const amph_recorder *rec);

/// The clip's "comment" metadata tag (amph_mp4_set_comment).
void amph_recorder_set_comment(amph_recorder *rec, const char *text);

/// Seconds the encoder thread has spent encoding (x264) so far.
double amph_recorder_encode_seconds(amph_recorder *rec);

#ifdef __cplusplus
}
#endif

#endif
