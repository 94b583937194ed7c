// SPDX-License-Identifier: MIT
// amphibox — a heat map as data: a grid sweep's CSV reduced to one value a
// cell of two of its columns (the rows of a cell that differ in any other
// column, an ensemble over start angles, say, taken together), a panel per
// value of the `by` columns. Drawing it is chart_plplot.c's business.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err that names the file.
#ifndef AMPH_HEATMAP_H
#define AMPH_HEATMAP_H

#include "amph_error.h"

#define AMPH_HEATMAP_MAX_PANELS 8
#define AMPH_HEATMAP_MAX_AXIS 48

/// What a cell holds.
typedef enum amph_heatmap_mode {
    AMPH_HEATMAP_MEAN = 0,   ///< the mean of the cell's finite values (NaN: none)
    AMPH_HEATMAP_FINITE = 1, ///< the share of the cell's rows whose value is finite (a metric such as cross_t)
} amph_heatmap_mode;

/// One panel: a value of the `by` columns.
typedef struct amph_heatmap_panel {
    char name[192]; ///< "foot.shape = d, robot.start = water" ("" without by)
    double *z;      ///< ny * nx values, row iy at z[iy * nx]: NaN where the cell has no row
    int *runs;      ///< rows in each cell
    int *hits;      ///< rows with a finite value in each cell
} amph_heatmap_panel;

typedef struct amph_heatmap {
    char title[256];
    char xname[64], xunit[32], yname[64], yunit[32], zname[64], zunit[32];
    const char *comment; ///< how to make it again, put into the file (NULL: nothing)
    int mode;            ///< amph_heatmap_mode
    int nx, ny;
    double x[AMPH_HEATMAP_MAX_AXIS], y[AMPH_HEATMAP_MAX_AXIS]; ///< the distinct values, sorted
    int npanels;
    amph_heatmap_panel p[AMPH_HEATMAP_MAX_PANELS];
} amph_heatmap;

/// Reads the CSVs at paths (one, or several with commas between, each its
/// own panels; a file that has no `by` column is one panel, named by the
/// file): columns x, y and z (named as amph_csv_column takes them), and
/// `by` (NULL, or up to 3 columns with commas between; of several files,
/// one that lacks a by column goes without it). Every row counts (a
/// failed point's z is nan: a run that did not get there). 0, or negative:
/// a file or a column missing, more than AMPH_HEATMAP_MAX_AXIS values along
/// an axis, more than AMPH_HEATMAP_MAX_PANELS panels, no rows.
int amph_heatmap_from_csv(amph_heatmap *out, const char *paths, const char *x, const char *y, const char *z,
                          int mode, const char *by, amph_err *err);

/// Names the panels in order from "NAME|NAME|..."; fails unless there is
/// one name a panel.
int amph_heatmap_name_panels(amph_heatmap *h, const char *names, amph_err *err);

/// Frees what amph_heatmap_from_csv allocated (a zeroed map is fine).
void amph_heatmap_free(amph_heatmap *h);

#endif
