// SPDX-License-Identifier: MIT
// amphibox — side by side: two to four worlds, each built from its own
// compiled model, stepped in lock-step and drawn each into its own tile of
// one MP4 clip (stacked, or in a 2 x 2 grid), each tile with its label as
// its caption. Frames are sampled by simulated time, as a film's are: frame
// k shows every world at video time k / fps times record.speed,
// interpolated between the two steps around it.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err; a clip that failed
// leaves no file behind.
#ifndef AMPH_MONTAGE_H
#define AMPH_MONTAGE_H

#include "amph_model.h"
#include "amph_error.h"
#include "view.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Most worlds side by side.
#define AMPH_MONTAGE_MAX 4

/// How the tiles are laid out.
typedef enum amph_montage_layout {
    AMPH_MONTAGE_AUTO = 0,  ///< stacked for two, a 2 x 2 grid for three or four
    AMPH_MONTAGE_STACK = 1, ///< one above the other, full width
    AMPH_MONTAGE_GRID = 2,  ///< two columns, two rows
} amph_montage_layout;

/// One world of a montage.
typedef struct amph_montage_case {
    char label[96];     ///< shown as its tile's caption
    amph_model cm;   ///< what it is built and stepped from
    amph_view view;     ///< how its tile is drawn (its size is the tile's)
} amph_montage_case;

/// The clip: the frame size, fps and encoder settings of `frame`, its
/// record.speed for every world. All cases must share sim.dt.
typedef struct amph_montage_def {
    const amph_view *frame;
    int layout;         ///< amph_montage_layout
    double settle;      ///< s, each world runs this long before the clip starts (not filmed)
    double seconds;     ///< s of simulated time filmed
    const char *comment;///< the MP4's comment tag (may be NULL)
} amph_montage_def;

/// The tile size (px) of tile i of n in layout for a frame of w x h, and its
/// top-left corner: *cols and *rows the grid.
void amph_montage_tiles(int layout, int n, int w, int h, int *cols, int *rows, int *tw, int *th);

/// Builds each case's world, settles it, films `seconds` of all of them into
/// path (a path ending in .png: one still of every world `seconds` on).
/// *frames gets the frames written. 0 or negative (the message names
/// the case that failed).
int amph_montage_record(const amph_montage_def *def, const amph_montage_case *cases, int n, const char *path,
                        long *frames, amph_err *err);

#ifdef __cplusplus
}
#endif

#endif
