// SPDX-License-Identifier: MIT
// amphibox — the world the robot moves in: a ground profile and the water
// over it, as polygons in world metres (x forward, y up, the waterline at
// y = water_y). Compiled once from the parameter table (world.*); the Box2D
// bridge builds the ground from `ground` and the scene draws both. Pure C.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_TERRAIN_H
#define AMPH_TERRAIN_H

#include "amph_error.h"
#include "amph_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Most points of the ground profile.
#define AMPH_TERRAIN_MAX_PROFILE 64
/// Most points of one water region's outline.
#define AMPH_TERRAIN_MAX_WATER_PTS (AMPH_TERRAIN_MAX_PROFILE + 2)
/// Most water regions.
#define AMPH_TERRAIN_MAX_WATER 4

/// One convex ground piece, counterclockwise, m: the ground under one segment
/// of the profile, down to the terrain's base (a quadrilateral, or a triangle
/// where the segment touches the base).
typedef struct amph_ground_piece {
    int n;
    double p[4][2];
} amph_ground_piece;

/// A body of water: a simple polygon, counterclockwise, m, whose top edge
/// lies on the waterline.
typedef struct amph_water_region {
    int n;
    double p[AMPH_TERRAIN_MAX_WATER_PTS][2];
} amph_water_region;

/// The compiled terrain.
typedef struct amph_terrain {
    int ground;          ///< 1: the ground collides with the robot (world.ground)
    double friction;     ///< -, Coulomb friction of the ground (Box2D mixes it with a foot's: sqrt of the product)
    double shore_angle;  ///< rad, slope of the pool's shores (pi/2: a vertical step)
    int nprofile;        ///< points of the ground surface, x increasing
    double profile[AMPH_TERRAIN_MAX_PROFILE][2];
    double base_y;       ///< m, bottom of every ground piece
    int npieces;         ///< convex pieces (vertical segments of the profile make none)
    amph_ground_piece piece[AMPH_TERRAIN_MAX_PROFILE - 1];
    double water_y;      ///< m, the waterline
    int nwater;          ///< water regions (0: a dry world)
    amph_water_region water[AMPH_TERRAIN_MAX_WATER];
} amph_terrain;

/// The default pool: ground level with the waterline on both banks (bank
/// metres wide) beyond x = -behind and x = ahead, each shore running down
/// from there to a flat floor `depth` below at shore_angle (rad; pi/2: a
/// vertical step), a slab `thickness` thick under everything, and water
/// filling the pool.
AMPH_API int amph_terrain_pool(amph_terrain *t, double behind, double ahead, double bank, double depth,
                               double thickness, double shore_angle, double friction, int ground, amph_err *err);

/// Builds pieces and water from t->profile (nprofile points, x not
/// decreasing), t->base_y and t->water_y: every stretch of the profile below
/// the waterline between two points on it holds water. Fails on a profile
/// that goes backwards or dips below the base.
AMPH_API int amph_terrain_build(amph_terrain *t, amph_err *err);

/// Height of the ground surface at x (m); the first or last point's height
/// beyond the ends.
AMPH_API double amph_terrain_height(const amph_terrain *t, double x);

/// Height of the ground surface at x (m), and its unit normal there in n
/// (pointing up, out of the ground).
AMPH_API double amph_terrain_surface(const amph_terrain *t, double x, double n[2]);
/// As amph_terrain_surface, trying first the profile segment *seg (index of
/// its second point) and keeping there the one x lies on: a caller that
/// asks near where it asked last finds it at once.
AMPH_API double amph_terrain_surface_near(const amph_terrain *t, double x, double n[2], int *seg);

/// One straight segment of the ground surface: from x0 to x1 (m), the
/// height ay at ax plus slope times the distance, its upward unit normal n.
typedef struct amph_surface_line {
    double x0, x1, ax, ay, slope, n[2];
} amph_surface_line;

/// The ground's profile over x0..x1 (x0 <= x1, m) into p[0..max): its
/// heights at x0 and x1 and every profile point between (a vertical step
/// gives two points at one x). Returns how many points (2 to max; the ones
/// past max - 1 are left out, the last is always x1's); *top gets the
/// highest of them, the ground's highest over the span.
AMPH_API int amph_terrain_span(const amph_terrain *t, double x0, double x1, double (*p)[2], int max, double *top);

/// The profile segment seg (index of its second point, as
/// amph_terrain_surface_near keeps it) as a line, computed as
/// amph_terrain_surface_near computes it. Returns 1, or 0 when seg is no
/// segment of the profile or a vertical one.
AMPH_API int amph_terrain_line(const amph_terrain *t, int seg, amph_surface_line *l);

/// Height of line l at x (m): for x0 <= x <= x1, the same number as
/// amph_terrain_surface_near gives on that segment.
static inline double amph_surface_line_y(const amph_surface_line *l, double x) { return l->ay + (x - l->ax) * l->slope; }

#ifdef __cplusplus
}
#endif

#endif
