// SPDX-License-Identifier: MIT
// amphibox — view settings: how stills and clips are drawn and filmed
// (render.*, camera.*, record.*). They are not part of the physics model (as
// MuJoCo keeps mjVisual apart from mjOption): the physics library never sees
// them, and a change never touches the world. Their table shares the
// console's namespace with the physics parameters.
#ifndef AMPH_VIEW_H
#define AMPH_VIEW_H

#include <stddef.h>

#include "amph_spec.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Every view setting; the renderer and the film read them.
typedef struct amph_view {
    int render_width, render_height; ///< pixels
    int render_fps;                  ///< frames per second of video time
    int render_aa;                   ///< 0 none, 1 edge coverage, 4 or 8 MSAA samples
    int render_forces;               ///< 1: force arrows
    double render_trail;             ///< s of foot trail (0: none)
    int render_hud;                  ///< 1: heads-up display and strip chart
    int render_platform;             ///< EGL platform: an amph_gl_platform (render_egl.h)
    double render_force_scale;       ///< m of arrow per N of force
    double render_force_gain_x;      ///< horizontal arrows drawn this many times longer
    int render_legend;               ///< 1: a legend of the arrows' colours
    int render_labels;               ///< 1: "front" and "hind" beside the feet
    int render_forward;              ///< 1: an arrow marked "forward" (+x)
    int render_marks;                ///< 1: distance marks along the waterline
    int render_rel_velocity;         ///< 1: each wet foot's velocity through the water as an arrow
    int render_slowmo;               ///< 1: clips say "×0.25 slow motion" where record.speed is not 1
    int camera_follow;               ///< 1: the camera follows the robot
    double camera_x, camera_y;       ///< m, view centre (x only when not following)
    double camera_width;             ///< m, width of the view
    double record_speed;             ///< video plays simulated time at this rate
    int record_preset;               ///< x264 preset, an index into AMPH_VIEW_PRESETS
    int record_crf;                  ///< x264 constant rate factor, 0..51
    double live_rate;                ///< live mode: simulated seconds per wall second
    int live_fps;                    ///< live mode: frames per second sent to the page
    int live_quality;                ///< live mode: JPEG quality, 1..100
    int live_allow_files;            ///< live mode: 1 lets the page's commands write files (under one folder)
    double live_max_run;             ///< live mode: s, the most simulated time one page command may ask for
} amph_view;

/// The x264 presets record.preset names, fastest first.
#define AMPH_VIEW_PRESETS "ultrafast|superfast|veryfast|faster|fast|medium|slow|slower|veryslow"

/// Number of rows of the view table.
size_t amph_view_param_count(void);
/// The rows of the view table (offsets into amph_view).
const amph_param *amph_view_params(void);
/// Fills v with the defaults.
void amph_view_default(amph_view *v);

#ifdef __cplusplus
}
#endif

#endif
