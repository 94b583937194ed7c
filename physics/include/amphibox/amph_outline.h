// SPDX-License-Identifier: MIT
// amphibox — foot outlines: the built-in shapes, `.foot` files, their checks,
// area properties and convex pieces for Box2D. Pure C (no Box2D, no I/O: the
// caller reads the file and hands its text over).
//
// All lengths are metres, in the foot frame: origin at the lower end of the
// leg the foot hangs on, x forward, y up. Outlines are simple polygons,
// counterclockwise.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err ("NAME:LINE: ..." where a
// line of the file applies, else "NAME: ...").
#ifndef AMPH_OUTLINE_H
#define AMPH_OUTLINE_H

#include "amph_error.h"
#include "amph_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Most vertices of one outline.
#define AMPH_OUTLINE_MAX 256
/// m: every vertex lies within |x|, |y| <= this of the leg's end.
#define AMPH_OUTLINE_EXTENT 0.05
/// Segments on a built-in curved side (the D's arc, the whole ellipse).
#define AMPH_OUTLINE_ARC 64

/// The foot shapes (foot.shape). Every built-in one has the area of the
/// default D, pi r1 r2 / 2, so all displace the same water fully submerged.
typedef enum amph_foot_shape {
    AMPH_SHAPE_D = 0,      ///< the paper's D: flat face on the leg line, bulge forward
    AMPH_SHAPE_D_REVERSED, ///< the D mirrored: bulge backward
    AMPH_SHAPE_RECT,       ///< rectangle pi r2 / 4 wide, 2 r1 high, centred on the leg
    AMPH_SHAPE_WEDGE_FWD,  ///< triangle: flat back face on the leg line, apex forward
    AMPH_SHAPE_WEDGE_BACK, ///< wedge_fwd mirrored: apex backward
    AMPH_SHAPE_ELLIPSE,    ///< full ellipse, semi-axes r2 / 2 (x) and r1 (y)
    AMPH_SHAPE_PLATE,      ///< thin vertical plate r2 / 4 thick, 2 pi r1 high
    AMPH_SHAPE_FILE,       ///< an outline read from a `.foot` file
    AMPH_SHAPE_COUNT
} amph_foot_shape;

/// The shapes' names in enum order, as a parameter's choices.
#define AMPH_FOOT_SHAPE_CHOICES "d|d_reversed|rect|wedge_fwd|wedge_back|ellipse|plate|file"

/// One foot outline.
typedef struct amph_outline {
    int n;                         ///< vertices, counterclockwise, not repeated at the end
    double p[AMPH_OUTLINE_MAX][2]; ///< m, foot frame
    int line[AMPH_OUTLINE_MAX];    ///< source line of each vertex in its file, 0 for built-ins
} amph_outline;

/// Area properties of an outline.
typedef struct amph_outline_props {
    double area;                   ///< m^2
    double cx, cy;                 ///< m, centroid
    double J;                      ///< m^4, polar second moment of area about the centroid (Ixx + Iyy)
    double xmin, xmax, ymin, ymax; ///< m, bounding box
} amph_outline_props;

/// One convex piece of an outline, 3..8 vertices (Box2D's most), m,
/// counterclockwise, no three consecutive vertices collinear.
typedef struct amph_convex {
    int n;          ///< vertices, 3..8
    double p[8][2]; ///< m, foot frame
} amph_convex;

/// A built-in shape from r1 (m, half-height), r2 (m, bulge of the D; sets
/// every shape's width) and attach (-, 0..1: where the leg's end sits on the
/// height, 0 at the bottom; the shape's bottom is at y = -attach * height).
/// A curved side (AMPH_OUTLINE_ARC segments) is stretched in x by the small
/// factor that gives the polygon the exact area pi r1 r2 / 2 (under 0.2 %);
/// heights are exact. Refuses AMPH_SHAPE_FILE, unknown shapes, r1, r2 not
/// > 0, attach outside [0, 1], and outlines amph_outline_check refuses
/// (a plate attached near an end reaches beyond AMPH_OUTLINE_EXTENT).
AMPH_API int amph_outline_builtin(int shape, double r1, double r2, double attach, amph_outline *out, amph_err *err);

/// Parses the text of a `.foot` file (name: the file's name, for messages):
/// one vertex a line, "x y" in mm (a comma between them allowed), `#` starts
/// a comment, blank lines ignored; the last vertex repeats the first (it is
/// dropped); clockwise input is reversed. The stored outline is in m with
/// each vertex's line, and passes amph_outline_check.
AMPH_API int amph_outline_parse(const char *text, const char *name, amph_outline *out, amph_err *err);

/// Refuses an outline with fewer than 3 or more than AMPH_OUTLINE_MAX
/// vertices, a non-finite coordinate, a vertex beyond AMPH_OUTLINE_EXTENT
/// (m), area below 1e-8 m^2, edges that cross or touch (or fold back onto
/// each other), or clockwise order. name: used in messages, with the
/// vertices' lines where they are known.
AMPH_API int amph_outline_check(const amph_outline *o, const char *name, amph_err *err);

/// Area (m^2), centroid (m), polar second moment about the centroid (m^4)
/// and bounding box (m) of a counterclockwise outline (shoelace formulas).
AMPH_API void amph_outline_props_of(const amph_outline *o, amph_outline_props *out);

/// Cuts a checked outline into convex pieces for Box2D: Douglas-Peucker
/// simplification at tol (m, about 1e-4; never letting it cross itself),
/// then a fan of a convex outline or ear clipping merged into convex pieces
/// of at most 8 vertices; pieces under tol^2 (m^2) are dropped. Where that
/// changes the area by over 1 % (the kept pieces hold under 99 % of it, or
/// the simplified outline over 101 %), tol is halved and the cut retried, at
/// last with the whole outline. Writes at most max_pieces pieces; returns
/// their number (> 0), or negative with a message (too many pieces, ...).
AMPH_API int amph_outline_convex_pieces(const amph_outline *o, double tol, amph_convex *pieces, int max_pieces,
                                        amph_err *err);

/// Most convex pieces a foot's collision shape may take (Box2D fixtures on
/// its body).
#define AMPH_FOOT_MAX_PIECES 16

/// 1 when the outline turns left (or goes straight) at every corner.
AMPH_API int amph_outline_is_convex(const amph_outline *o);

/// A foot's collision pieces as a world builds them: a convex outline of
/// more than 8 points as one 8-gon of its points, evenly spread along it;
/// any other as amph_outline_convex_pieces at 0.1 mm (Box2D's polygon skin
/// at its scale), at most AMPH_FOOT_MAX_PIECES of them. pieces holds
/// AMPH_FOOT_MAX_PIECES. Their number (> 0), or negative with a message
/// that says how many the outline needs.
AMPH_API int amph_outline_collision_pieces(const amph_outline *o, amph_convex *pieces, amph_err *err);

/// A shape's name, "d" ... "file" (AMPH_FOOT_SHAPE_CHOICES); "?" out of range.
AMPH_API const char *amph_foot_shape_name(int shape);

#ifdef __cplusplus
}
#endif

#endif
