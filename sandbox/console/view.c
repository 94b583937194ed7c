// SPDX-License-Identifier: MIT
// amphibox — the view table: one row per view setting (see view.h).
#include "view.h"

#include <string.h>

static const amph_param k_view[] = {
    AMPH_ROW_INT(amph_view, "render.width", render_width, 1280, 16, 16384, 0, "frame width in pixels (even for video)"),
    AMPH_ROW_INT(amph_view, "render.height", render_height, 720, 16, 16384, 0, "frame height in pixels (even for video)"),
    AMPH_ROW_INT(amph_view, "render.fps", render_fps, 60, 1, 240, 0, "video frames per second of video time"),
    AMPH_ROW_INT_OF(amph_view, "render.aa", render_aa, 1, 0, 8, "0|1|4|8", 0,
     "anti-aliasing: 0 none, 1 edge coverage (fast on CPUs), 4 or 8 MSAA samples"),
    AMPH_ROW_BOOL(amph_view, "render.forces", render_forces, 1, 0, "1: draw the water forces on each foot as arrows"),
    AMPH_ROW_REAL(amph_view, "render.trail", "s", render_trail, 1.0, 0.0, 8.0, 0, "seconds of foot trail to draw (0: none)"),
    AMPH_ROW_BOOL(amph_view, "render.hud", render_hud, 1, 0, "1: heads-up display (time, omega, speed), scale bar and force chart"),
    AMPH_ROW_ENUM(amph_view, "render.platform", render_platform, 0 /* AMPH_GL_AUTO */, "auto|surfaceless|device", 3, 0,
         "EGL platform: device (EGL_EXT_platform_device), surfaceless (Mesa), or auto"),
    AMPH_ROW_REAL(amph_view, "render.force_scale", "m/N", render_force_scale, 0.5, 1e-4, 100.0, 0, "arrow length per newton of force"),
    AMPH_ROW_REAL(amph_view, "render.force_gain_x", "-", render_force_gain_x, 10.0, 1.0, 1000.0, 0,
         "horizontal arrows (drag, lift: a few mN) drawn this many times longer than vertical ones"),
    AMPH_ROW_BOOL(amph_view, "render.legend", render_legend, 1, 0, "1: a legend saying what each arrow colour means"),
    AMPH_ROW_BOOL(amph_view, "render.labels", render_labels, 1, 0, "1: the words front and hind beside the feet"),
    AMPH_ROW_BOOL(amph_view, "render.forward", render_forward, 1, 0, "1: an arrow marked forward (+x) at the top"),
    AMPH_ROW_BOOL(amph_view, "render.marks", render_marks, 1, 0,
         "1: distance marks along the waterline (a tick every 10 mm, a number every 50 mm, from x = 0)"),
    AMPH_ROW_BOOL(amph_view, "render.rel_velocity", render_rel_velocity, 0, 0,
         "1: each wet foot's velocity through the water as a white arrow (0.1 s of motion long: 50 mm is 0.5 m/s)"),
    AMPH_ROW_BOOL(amph_view, "render.slowmo", render_slowmo, 1, 0,
         "1: clips say x0.25 slow motion (or fast motion) while record.speed is not 1"),
    AMPH_ROW_BOOL(amph_view, "camera.follow", camera_follow, 1, 0, "1: the camera follows the robot; 0: fixed at camera.x, camera.y"),
    AMPH_ROW_REAL(amph_view, "camera.x", "m", camera_x, 0.0, -1e4, 1e4, 0, "view centre x when camera.follow is 0"),
    AMPH_ROW_REAL(amph_view, "camera.y", "m", camera_y, 0.045, -1e4, 1e4, 0, "view centre height above the waterline (following or not)"),
    AMPH_ROW_REAL(amph_view, "camera.width", "m", camera_width, 0.30, 1e-3, 1e3, 0, "width of the view"),
    AMPH_ROW_REAL(amph_view, "record.speed", "-", record_speed, 1.0, 0.01, 100.0, 0,
         "video plays simulated time at this rate (0.25: quarter speed, slow motion)"),
    AMPH_ROW_ENUM(amph_view, "record.preset", record_preset, 0, AMPH_VIEW_PRESETS, 9, 0,
         "x264 preset: ultrafast is quickest; slower ones make smaller files at the same record.crf"),
    AMPH_ROW_INT(amph_view, "record.crf", record_crf, 28, 0, 51, 0,
         "x264 constant rate factor: lower is closer to the picture and bigger (0: lossless)"),
    AMPH_ROW_REAL_T(amph_view, "live.rate", "-", live_rate, 1.0, 0.01, 100.0, 0.05, 4.0, 0,
         "live mode: simulated seconds per wall second (1: real time, 0.1: ten times slower)"),
    AMPH_ROW_INT(amph_view, "live.fps", live_fps, 30, 1, 60, 0, "live mode: frames per second drawn for the page"),
    AMPH_ROW_INT(amph_view, "live.quality", live_quality, 80, 10, 100, 0, "live mode: JPEG quality of the page's frames"),
    AMPH_ROW_BOOL(amph_view, "live.allow_files", live_allow_files, 0, 0,
         "live mode: 1 lets commands from the page write files, under the live folder only (set at the console)"),
    AMPH_ROW_REAL(amph_view, "live.max_run", "s", live_max_run, 600.0, 0.001, 1e9, 0,
         "live mode: the most simulated time one command from the page may ask for (a run, a step, a sweep's points "
         "times settle and measure; set at the console)"),
};

size_t amph_view_param_count(void) { return sizeof k_view / sizeof k_view[0]; }

const amph_param *amph_view_params(void) { return k_view; }

void amph_view_default(amph_view *v) {
    memset(v, 0, sizeof *v);
    amph_param_defaults(v, k_view, amph_view_param_count());
}
