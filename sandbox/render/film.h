// SPDX-License-Identifier: MIT
// amphibox — filming the console's world: PNG stills (`snapshot`) and MP4
// clips (`record`). It keeps the recent past of every run (foot trails, the
// feet's forces), opens the EGL context and the renderer when first needed,
// maps the view settings render.*, camera.* and record.speed onto the
// renderer, and samples frames by simulated time: frame k of a clip shows the
// state at video time k / render.fps, interpolated between the two physics
// steps around it, each run played at the record.speed in force when it
// started (and, with render.slowmo, marked "×0.25 slow motion" where that is
// not 1). A caption, once set, is shown on every frame that follows, stills
// and clips, until it is replaced or cleared.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err; a failed still or clip
// leaves no file behind.
#ifndef AMPH_FILM_H
#define AMPH_FILM_H

#include "amph_error.h"
#include "amph_sim.h"
#include "render_draw.h"
#include "video_mp4.h"
#include "view.h"

#ifdef __cplusplus
extern "C" {
#endif

/// A camera on one console's world.
typedef struct amph_film amph_film;

/// Makes a film (no GL yet). NULL when out of memory.
amph_film *amph_film_create(void);
/// Discards an unfinished clip, closes the renderer and the context.
void amph_film_destroy(amph_film *f);

/// Forgets the recorded past (the world was rebuilt).
void amph_film_forget(amph_film *f);

/// Longest caption, bytes (UTF-8); wider than the frame, it is cut with "…".
#define AMPH_FILM_CAPTION_MAX 200

/// Sets the one line of text shown on the frames that follow (NULL or "":
/// none). Refused when longer than AMPH_FILM_CAPTION_MAX bytes or when it
/// holds a line break.
int amph_film_set_caption(amph_film *f, const char *text, amph_err *err);
/// The caption ("" when none).
const char *amph_film_caption(const amph_film *f);
/// The renderer (NULL until the first still or clip), whose
/// amph_renderer_boxes give the layout of the last frame drawn.
const amph_renderer *amph_film_renderer(const amph_film *f);

/// Draws the world as it is now into a PNG at path; *w and *h (may be NULL)
/// get the size drawn (a clip being recorded keeps its own size).
int amph_film_snapshot(amph_film *f, const amph_sim *s, const amph_view *v, const char *path, int *w, int *h,
                       amph_err *err);

/// Starts a clip at path (size, fps and encoder fixed until stop); frames are
/// added by the runs that follow. Refused while one is recording.
int amph_film_start(amph_film *f, const amph_view *v, const char *path, amph_err *err);
/// Finalises the clip (renames it onto its path). Refused when none is open;
/// a clip of no frames is dropped, leaving no file, and reported as an error.
int amph_film_stop(amph_film *f, amph_err *err);
/// Where the console's record stood when the clip began (kept for its
/// provenance), and the clip's comment tag (set before amph_film_stop).
void amph_film_set_mark(amph_film *f, size_t mark, const char *start);
size_t amph_film_mark(const amph_film *f);
/// The console text that began the clip ("record start FILE; "), as set with its mark.
const char *amph_film_start_text(const amph_film *f);
void amph_film_set_comment(amph_film *f, const char *text);
/// Drops the clip being recorded, leaving no file.
void amph_film_abort(amph_film *f);
/// 1 while a clip is open.
int amph_film_recording(const amph_film *f);
/// Frames in the open clip so far.
long amph_film_frames(const amph_film *f);
/// The open clip's path ("" when none).
const char *amph_film_path(const amph_film *f);
/// The open clip's frames per second (0 when none).
int amph_film_fps(const amph_film *f);

/// Before a run's first step: notes the start and, while recording, takes the
/// record.speed for this run and draws a frame due at its start. v must stay
/// valid until amph_film_end_run.
int amph_film_begin_run(amph_film *f, const amph_sim *s, const amph_view *v, amph_err *err);
/// After each step (an amph_step_fn; ctx is the film): keeps the past and
/// draws the frames that fall within the step.
int amph_film_observe(void *film, const amph_sim *s, amph_err *err);
/// After a run (failed or not).
void amph_film_end_run(amph_film *f, const amph_sim *s);

/// Called with each frame of a clip once it is drawn and goes to the encoder:
/// its index and the scene it shows (valid during the call only); the
/// renderer's boxes (amph_film_renderer) are that frame's.
typedef void (*amph_film_tap_fn)(void *ctx, long frame, const amph_scene *shown);
/// Sets (or, with fn NULL, clears) the tap: a test reads what each frame
/// shows, a live view could show it.
void amph_film_set_tap(amph_film *f, amph_film_tap_fn fn, void *ctx);

/// Fills out with the world as it is now and the recent past the film keeps
/// (trails, the force chart), as a still would show it: what a live view
/// draws elsewhere.
void amph_film_fill(amph_film *f, const amph_sim *s, const amph_view *v, amph_scene *out);
/// Lets go of the film's EGL context on the calling thread, so that another
/// thread may film (live mode steps the world on its own thread). 0 or
/// negative.
int amph_film_release_gl(amph_film *f, amph_err *err);

/// The renderer's configuration from the view's render.*, camera.* and
/// record.speed.
amph_render_config amph_film_render_config(const amph_view *v);
/// The encoder's settings from the view (size, fps, record.preset into
/// preset[0..cap), which must outlive the clip, record.crf).
amph_mp4_config amph_film_encoder(const amph_view *v, char *preset, size_t cap);

/* ---------------------------------------------------------------- console */

struct amph_console;

/// Registers the film with a console: the `snapshot`, `record` and `caption` commands,
/// and a module whose step observer keeps the past of every run and films it
/// (film_commands.c).
int amph_film_register(struct amph_console *c, amph_err *err);

#ifdef __cplusplus
}
#endif

#endif
