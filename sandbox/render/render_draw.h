// SPDX-License-Identifier: MIT
// amphibox — the renderer: draws one amph_scene (amph_scene.h, in the physics library) into an
// offscreen framebuffer with OpenGL ES 3.0 shaders (assets/shaders/, embedded
// in the program at build time) and reads it back as RGBA8 rows, top first.
//
// What a frame shows: sky above scene.water_y; below it water between
// water_x0 and water_x1 above floor_y and ground elsewhere; the waterline;
// foot trails; polygons (fill, optional outline); circles; a translucent water
// tint over what is submerged; force arrows (tail at `at`, length |f| times
// force_scale); labels; and, with the HUD, a panel with time, omega and speed,
// a strip chart of scene.series over scene.chart_span seconds and a scale bar
// in millimetres (with the force scale when arrows are shown).
//
// What explains the picture, each switched on its own: a legend of the
// arrows' colours; "front" and "hind" beside the feet; an arrow marked
// "forward" (+x); distance marks along the waterline (a tick every 10 mm, a
// number every 50 mm, in world coordinates, so that progress shows while the
// camera follows); each wet foot's velocity through the water as an arrow
// (off by default); a caption line; and, in clips filmed at a speed other
// than real time, a "×0.25 slow motion" marker.
//
// Layout: text is sized from the frame's smaller side (13 px small text at
// 720 px, never under 11 px from 360 px up) and every panel from its text.
// Panels are placed first (HUD top left, chart top right, scale bar bottom
// left, the speed marker under the HUD, the legend under the chart,
// "forward" top centre, the caption bottom centre), each moved along its
// edge past those placed before it; then the feet's labels and the marks'
// numbers, each where it overlaps nothing placed. What does not fit inside
// the frame is left out, so no two boxes overlap and none is cut at an
// edge; amph_renderer_boxes gives the last frame's.
//
// Anti-aliasing (config aa): 1, the default, is edge-distance coverage: each
// polygon edge gets a 1-px feather strip whose per-vertex coverage the GPU
// interpolates, and discs and lines compute their distance in the fragment
// shader. On llvmpipe at 1280x720 it costs about 10-20 % over none, where
// 4x MSAA costs about three times the frame (tests/bench_render.c). 4 or 8 is
// MSAA (discs and lines keep their coverage ramp), 0 is none.
//
// The renderer makes its gl's context current on the calling thread when it
// is not (amph_gl_ensure_current).
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_RENDER_DRAW_H
#define AMPH_RENDER_DRAW_H

#include <stddef.h>
#include <stdint.h>

#include "amph_error.h"
#include "amph_scene.h"
#include "render_egl.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- config */

/// What the renderer needs; the parameter table's render.*, camera.* and
/// record.speed map onto it. Start from amph_render_config_default().
typedef struct amph_render_config {
    int width, height;     ///< px, framebuffer size (render.width 1280, render.height 720)
    int fps;               ///< video frames per second of video time (render.fps 60)
    int aa;                ///< 0 none, 1 edge coverage (default), 4 or 8: MSAA samples (render.aa)
    int platform;          ///< amph_gl_platform: auto, surfaceless or device
    int show_forces;       ///< 1: force arrows (render.forces)
    int show_trail;        ///< 1: foot trails (render.trail)
    int show_hud;          ///< 1: HUD panel and scale bar (render.hud)
    int show_chart;        ///< 1: strip chart of the feet's horizontal force (with the HUD)
    int camera_follow;     ///< 1: centre on scene.focus; 0: on camera_x, camera_y
    double camera_x;       ///< m, view centre when not following
    double camera_y;       ///< m, view centre when not following
    double camera_width;   ///< m, world width across the image (> 0)
    double force_scale;    ///< m/N, arrow length per newton of force (> 0)
    double force_gain_x;   ///< horizontal arrows (drag, lift) drawn this many times longer (render.force_gain_x)
    double record_speed;   ///< simulated s per video s (record.speed): 1 real time, 0.1 ten times slower
    double water_overlay;  ///< 0..1, opacity of the water tint over submerged bodies
    const char *font_path; ///< TrueType font; NULL: AMPH_FONT_DEFAULT (DejaVuSans)
    int show_legend;       ///< 1: a panel saying what each arrow colour means (render.legend)
    int show_labels;       ///< 1: each foot's name ("front", "hind") beside it (render.labels)
    int show_forward;      ///< 1: an arrow marked "forward", along +x (render.forward)
    int show_marks;        ///< 1: distance marks along the waterline, world mm (render.marks)
    int show_rel_velocity; ///< 1: each wet foot's velocity through the water, as an arrow (render.rel_velocity)
    int show_speed;        ///< 1: the "×0.25 slow motion" marker when clip_speed is not 1 (render.slowmo)
    double clip_speed;     ///< playback rate of the clip being drawn (its run's record.speed); 1 for stills
    const char *caption;   ///< one line shown at the bottom; NULL or "": none (up to 255 bytes)
} amph_render_config;

/// s of motion a foot's velocity arrow shows: its length is |v| times this.
#define AMPH_RENDER_VELOCITY_SPAN 0.1

/// 1280x720 px, 60 fps, aa 1, platform auto, arrows, trails, HUD and chart on,
/// camera following with a 0.30 m wide view, 0.5 m/N, record_speed 1,
/// water tint 0.25, the default font; legend, labels, forward arrow, marks
/// and speed marker on, velocity arrows off, clip_speed 1, no caption.
amph_render_config amph_render_config_default(void);

/// Checks every field's range (sizes 1..16384 px; aa 0, 1, 4 or 8; ...).
int amph_render_config_check(const amph_render_config *cfg, amph_err *err);

/// Simulated seconds between two video frames: record_speed / fps.
double amph_render_frame_dt(const amph_render_config *cfg);

/// Maps a world point (m) to framebuffer pixels (x right, y down, origin at
/// the top-left corner of the image) for cfg's camera on scene s.
void amph_render_world_to_px(const amph_render_config *cfg, const amph_scene *s, double x, double y, double *px,
                             double *py);

/* ---------------------------------------------------------------- renderer */

/// Shaders, buffers, glyph atlas and framebuffer for one size.
typedef struct amph_renderer amph_renderer;

/// Makes a renderer on gl (current on the calling thread) for cfg: checks
/// the size against the context's limits, compiles the shaders, builds the
/// glyph atlas and the framebuffer. gl must outlive the renderer.
int amph_renderer_open(amph_renderer **out, amph_gl *gl, const amph_render_config *cfg, amph_err *err);

/// Frees the renderer's GL objects and memory (NULL is fine); gl stays open.
void amph_renderer_close(amph_renderer *r);

/// Changes what can change between frames (camera, show_*, force_scale,
/// record_speed, clip_speed, caption, water_overlay, fps); a different size,
/// aa, platform or font is refused: open a new renderer for those.
int amph_renderer_configure(amph_renderer *r, const amph_render_config *cfg, amph_err *err);

/// The renderer's configuration.
const amph_render_config *amph_renderer_config(const amph_renderer *r);

/// Draws scene s into the framebuffer. Counts outside the scene's capacities
/// are clamped and shapes with non-finite coordinates skipped.
int amph_renderer_draw(amph_renderer *r, const amph_scene *s, amph_err *err);

/// Reads the last frame into dst: height rows of width RGBA8 pixels, top row
/// first, `stride` bytes apart (a multiple of 4, >= 4 * width).
int amph_renderer_read_rgba(amph_renderer *r, uint8_t *dst, size_t stride, amph_err *err);

/// 1 when amph_renderer_read_yuv420 can serve this size (a width that is a
/// multiple of 8, a height of 4).
int amph_renderer_yuv420_ok(const amph_renderer *r);

/// 1 when the GL underneath is a software rasteriser (llvmpipe).
int amph_renderer_software(const amph_renderer *r);

/// Converts the last frame to yuv420p on the GPU (BT.709, limited range, as
/// clips are tagged; chroma the mean of each 2 x 2 block) and reads it into
/// dst: the Y plane (width x height bytes), then Cb and Cr (width/2 x
/// height/2 each), rows top first with no padding: width * height * 3 / 2
/// bytes in all. A quarter of an RGBA read-back's bytes less, and no CPU
/// conversion.
int amph_renderer_read_yuv420(amph_renderer *r, uint8_t *dst, amph_err *err);

/// Vertices in the last frame (shapes and glyph quads), for benchmarks.
size_t amph_renderer_vertex_count(const amph_renderer *r);

/* ---------------------------------------------------------------- layout */

/// What a box of a frame's layout holds.
typedef enum amph_render_box_kind {
    AMPH_BOX_HUD = 0,        ///< panel: time, omega, speed
    AMPH_BOX_CHART = 1,      ///< panel: the strip chart
    AMPH_BOX_LEGEND = 2,     ///< panel: what each arrow colour means
    AMPH_BOX_SCALE = 3,      ///< panel: the scale bar
    AMPH_BOX_FORWARD = 4,    ///< panel: the "forward" arrow
    AMPH_BOX_SPEED = 5,      ///< panel: the "×0.25 slow motion" marker
    AMPH_BOX_CAPTION = 6,    ///< panel: the caption
    AMPH_BOX_FOOT_LABEL = 7, ///< text: a foot's name
    AMPH_BOX_MARK_LABEL = 8, ///< text: a distance mark's number
    AMPH_BOX_LABEL = 9,      ///< text: one of the scene's labels
    AMPH_BOX_TEXT = 10,      ///< text inside a panel (its parent)
    AMPH_BOX_KINDS = 11,     ///< number of kinds
} amph_render_box_kind;

/// A box of a frame's layout, px (x right, y down from the top-left corner;
/// x0 < x1, y0 < y1).
typedef struct amph_render_box {
    int kind;              ///< amph_render_box_kind
    int parent;            ///< index of the panel a text lies in; -1: placed on its own
    double x0, y0, x1, y1;
} amph_render_box;

/// Most boxes one frame records (panels, their texts, labels, numbers).
#define AMPH_RENDER_MAX_BOXES 256

/// The boxes of the last frame drawn, *n of them (0 before the first): the
/// panels and the texts placed on their own (parent -1), inside the frame and
/// overlapping no other such box, and the texts within each panel.
const amph_render_box *amph_renderer_boxes(const amph_renderer *r, int *n);

/// The px box (x0, y0, x1, y1) of the robot in the last frame drawn, with a
/// small margin: panels are placed off it where the frame has room (else
/// as if it were not there). 0, or -1 before a frame with a robot.
int amph_renderer_robot_box(const amph_renderer *r, double out[4]);

/// A kind's name ("hud", "chart", "legend", ...), for messages.
const char *amph_render_box_name(int kind);

#ifdef __cplusplus
}
#endif

#endif
