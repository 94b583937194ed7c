// SPDX-License-Identifier: MIT
// amphibox — a plain scene description: what one frame shows, in world metres.
// The physics library fills it (amph_scene_fill); the renderer draws it and
// never includes Box2D. Its capacities are chosen when it is made
// (amph_scene_create), so that filling never allocates and no limit is fixed
// in the struct: a scene for feet of many points or a long terrain profile
// is made larger.
//
// Error contract: amph_scene_create returns NULL when out of memory.
#ifndef AMPH_SCENE_H
#define AMPH_SCENE_H

#include <stddef.h>

#include "amph_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/// RGBA colour, each channel 0..1.
typedef struct amph_rgba { float r, g, b, a; } amph_rgba;
/// A point or vector, m (or N for arrow vectors).
typedef struct amph_vec2 { double x, y; } amph_vec2;

/// A filled simple polygon (convex or not; the renderer triangulates by fan
/// only if convex flag is set, else by ear clipping), m.
typedef struct amph_scene_poly {
    int n;             ///< points used
    int cap;           ///< points p can hold
    amph_vec2 *p;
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
    AMPH_ARROW_WAVES = 4,  ///< the radiated waves' horizontal push (potential model)
    AMPH_ARROW_KINDS = 5,  ///< number of kinds
} amph_arrow_kind;

/// The one arrow palette: the colour of each kind (magenta horizontal drag,
/// green lift, cyan buoyancy, yellow vertical drag), grey for an unknown kind.
AMPH_API amph_rgba amph_arrow_color(int kind);
/// What each kind shows, for legends ("horizontal drag", ...).
AMPH_API const char *amph_arrow_name(int kind);

/// A force arrow: tail at `at` (m), vector `f` in newtons; the renderer picks
/// the metres-per-newton scale. A colour with a = 0 takes the palette's.
typedef struct amph_scene_arrow {
    amph_vec2 at;
    amph_vec2 f;
    int kind; ///< amph_arrow_kind
    amph_rgba color;
} amph_scene_arrow;

/// A polyline (a foot's trail), m, oldest point first.
typedef struct amph_scene_trail {
    int n, cap;     ///< points used; points p can hold
    amph_vec2 *p;
    amph_rgba color;
} amph_scene_trail;

/// A text label anchored at a world point (m).
typedef struct amph_scene_label {
    amph_vec2 at;
    char text[64];
    amph_rgba color;
} amph_scene_label;

/// A foot, for what the renderer may say about it: its name beside it and
/// its velocity through the water as an arrow.
typedef struct amph_scene_foot {
    amph_vec2 at;     ///< m, middle of its flat face (where its velocity is taken)
    amph_vec2 lo, hi; ///< m, lower-left and upper-right corners of the box around its outline
    amph_vec2 v_rel;  ///< m/s, velocity of `at` relative to the water (still water: its own velocity)
    int wet;          ///< 1: its lowest point is below the waterline
    char name[16];    ///< e.g. "front", "hind"
    amph_rgba color;  ///< its trail's and its chart series' colour
} amph_scene_foot;

/// A time series for the strip chart: t in s, v in `unit`.
typedef struct amph_scene_series {
    int n, cap;     ///< samples used; samples t and v can hold
    double *t;
    double *v;
    amph_rgba color;
    char name[32];  ///< legend, e.g. "front Fx"
    char unit[16];  ///< e.g. "N" (the legend names it when it differs from the chart's)
} amph_scene_series;

/// How much a scene can hold; amph_scene_default_caps() gives room for the
/// robot, its terrain and the strip chart.
typedef struct amph_scene_caps {
    int polys, poly_pts;       ///< polygons (robot parts) and points each
    int ground, ground_pts;    ///< ground polygons and points each
    int water, water_pts;      ///< bodies of water and points each
    int circles, arrows, labels;
    int trails, trail_pts;     ///< foot trails and points each
    int series, series_pts;    ///< chart series and samples each
    int feet;                  ///< feet described (labels, velocities)
} amph_scene_caps;

/// Everything a frame shows.
typedef struct amph_scene {
    amph_scene_caps caps; ///< what the arrays below can hold
    double time;          ///< s
    double omega;         ///< rad/s, eccentric speed relative to the body
    double speed_bl;      ///< BL/s, current mean speed (for the HUD)
    amph_vec2 focus;      ///< m, the point a following camera centres on
    amph_vec2 frame_lo, frame_hi; ///< m, the box a following camera keeps in the frame's height (moving up
                                  ///< or down): the robot at any pitch over the surface under it (water
                                  ///< or ground), steady as it heaves; its robot's parts are what panels
                                  ///< keep off; hi not above lo: none (a drawing of shapes)
    double water_y;       ///< m, the waterline: sky above it; NaN: nothing but sky
    amph_rgba water, sky, ground; ///< colours of the water, the sky, and the ground below the waterline
    int nwater;   amph_scene_poly *water_poly;  ///< bodies of water (their own fill is not used)
    int nground;  amph_scene_poly *ground_poly; ///< the terrain's outline: ground, banks, shores
    int npolys;   amph_scene_poly *poly;        ///< the robot's parts
    int ncircles; amph_scene_circle *circle;
    int narrows;  amph_scene_arrow *arrow;
    int ntrails;  amph_scene_trail *trail;
    int nlabels;  amph_scene_label *label;
    int nfeet;    amph_scene_foot *foot;        ///< the feet, front first
    /* strip chart: series over the last chart_span seconds */
    char chart_title[48]; ///< e.g. "foot Fx"
    char chart_unit[16];  ///< e.g. "N"
    int nseries;  amph_scene_series *series;
    double chart_span; ///< s, width of the chart window
    void *mem_;        ///< the one block every array lives in
} amph_scene;

/// Room for the robot (and 4 feet described), a terrain of up to 64 points
/// and a chart of 8 series.
AMPH_API amph_scene_caps amph_scene_default_caps(void);
/// Makes an empty scene (counts 0, colours clear) with the given
/// capacities (NULL: the defaults), in one allocation. NULL when out of memory.
AMPH_API amph_scene *amph_scene_create(const amph_scene_caps *caps);
/// Frees a scene. NULL is accepted.
AMPH_API void amph_scene_destroy(amph_scene *s);
/// Empties a scene (every count 0), keeping its memory.
AMPH_API void amph_scene_clear(amph_scene *s);
/// Copies src into dst, each array cut to dst's capacity.
AMPH_API void amph_scene_copy(amph_scene *dst, const amph_scene *src);
/// Adds a polygon of n points to one of the scene's lists (a list, its
/// count and its capacity), or NULL when the list is full; points beyond
/// the polygon's capacity are dropped. Its fill and outline are clear.
AMPH_API amph_scene_poly *amph_scene_add_poly(amph_scene_poly *list, int *count, int cap);
/// Adds a rectangle of water from x0 to x1, from floor_y up to the
/// waterline water_y (and sets the waterline), m. 0, or -1 when full.
AMPH_API int amph_scene_add_water_rect(amph_scene *s, double x0, double x1, double floor_y, double water_y);

#ifdef __cplusplus
}
#endif

#endif
