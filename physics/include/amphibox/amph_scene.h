// SPDX-License-Identifier: MIT
// amphibox — a plain scene description: what one frame shows, in world metres.
// The physics library fills it (amph_scene_fill); the renderer draws it and
// never includes Box2D. Fixed capacities: filling never allocates.
#ifndef AMPH_SCENE_H
#define AMPH_SCENE_H

#ifdef __cplusplus
extern "C" {
#endif

#define AMPH_SCENE_MAX_POLYS 32
#define AMPH_SCENE_MAX_POLY_PTS 64
#define AMPH_SCENE_MAX_CIRCLES 16
#define AMPH_SCENE_MAX_ARROWS 16
#define AMPH_SCENE_MAX_TRAILS 4
#define AMPH_SCENE_MAX_TRAIL_PTS 1024
#define AMPH_SCENE_MAX_LABELS 16
#define AMPH_SCENE_MAX_CHART_PTS 1024

/// RGBA colour, each channel 0..1.
typedef struct amph_rgba { float r, g, b, a; } amph_rgba;
/// A point or vector, m (or N for arrow vectors).
typedef struct amph_vec2 { double x, y; } amph_vec2;

/// A filled simple polygon (convex or not; the renderer triangulates by fan
/// only if convex flag is set, else by ear clipping), m.
typedef struct amph_scene_poly {
    int n;
    amph_vec2 p[AMPH_SCENE_MAX_POLY_PTS];
    amph_rgba fill;
    amph_rgba outline; ///< a = 0: no outline
    int convex;        ///< 1: points form a convex polygon, counterclockwise
} amph_scene_poly;

/// A filled disc, m.
typedef struct amph_scene_circle {
    amph_vec2 c;
    double r;
    amph_rgba fill;
} amph_scene_circle;

/// Which force an arrow shows (each has its own colour).
typedef enum amph_arrow_kind {
    AMPH_ARROW_DRAG_X = 0, ///< horizontal drag
    AMPH_ARROW_LIFT = 1,   ///< lift
    AMPH_ARROW_BUOY = 2,   ///< buoyancy
    AMPH_ARROW_DRAG_Y = 3, ///< vertical drag
} amph_arrow_kind;

/// A force arrow: tail at `at` (m), vector `f` in newtons; the renderer picks
/// the metres-per-newton scale.
typedef struct amph_scene_arrow {
    amph_vec2 at;
    amph_vec2 f;
    int kind; ///< amph_arrow_kind
    amph_rgba color;
} amph_scene_arrow;

/// A polyline (a foot's trail), m, oldest point first.
typedef struct amph_scene_trail {
    int n;
    amph_vec2 p[AMPH_SCENE_MAX_TRAIL_PTS];
    amph_rgba color;
} amph_scene_trail;

/// A text label anchored at a world point (m).
typedef struct amph_scene_label {
    amph_vec2 at;
    char text[64];
    amph_rgba color;
} amph_scene_label;

/// A time series for the strip chart: t in s, v in the chart's unit.
typedef struct amph_scene_series {
    int n;
    double t[AMPH_SCENE_MAX_CHART_PTS];
    double v[AMPH_SCENE_MAX_CHART_PTS];
    amph_rgba color;
    char name[32];
} amph_scene_series;

/// Everything a frame shows.
typedef struct amph_scene {
    double time;          ///< s
    double omega;         ///< rad/s, eccentric speed relative to the body
    double speed_bl;      ///< BL/s, current mean speed (for the HUD)
    amph_vec2 focus;      ///< m, the point a following camera centres on
    /* water: the region y <= water_y between x0 and x1, above floor_y */
    double water_x0, water_x1, water_y, floor_y;
    amph_rgba water, sky, ground;
    int npolys;   amph_scene_poly poly[AMPH_SCENE_MAX_POLYS];
    int ncircles; amph_scene_circle circle[AMPH_SCENE_MAX_CIRCLES];
    int narrows;  amph_scene_arrow arrow[AMPH_SCENE_MAX_ARROWS];
    int ntrails;  amph_scene_trail trail[AMPH_SCENE_MAX_TRAILS];
    int nlabels;  amph_scene_label label[AMPH_SCENE_MAX_LABELS];
    /* strip chart: both feet's horizontal force, N, over the last two periods */
    int nseries;  amph_scene_series series[2];
    double chart_span; ///< s, width of the chart window
} amph_scene;

#ifdef __cplusplus
}
#endif

#endif
