// SPDX-License-Identifier: MIT
// amphibox — a chart as data: the series taken from a CSV (a sweep's or a
// trace's), the axis labels with their units, marker lines, and for a foot's
// horizontal force over time its forward and backward parts with their
// impulses over whole turns. Drawing it is chart_plplot.c's business; what is
// drawn is fixed here, so that tests check the data a chart is made from.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_CHART_H
#define AMPH_CHART_H

#include <stddef.h>

#include "amph_error.h"

#define AMPH_CHART_MAX_SERIES 8
#define AMPH_CHART_MAX_LINES 4

/// One curve: y against the chart's x.
typedef struct amph_chart_series {
    char name[160]; ///< the CSV column's name, e.g. "front.fx"; split by a parameter, its name and value
                    ///< ("foot.r1 = 4 mm")
    char unit[32];  ///< e.g. "N" ("" when the column names none)
    double *y;      ///< n values (NaN: a gap)
    /// A mean over an ensemble (amph_chart_from_csv_over): each point's
    /// standard error, s / sqrt(N) with s the sample standard deviation of
    /// its N runs (NaN where N < 2); NULL otherwise.
    double *se;
    /// A foot's horizontal force against time: its forward (> 0) and
    /// backward (< 0) parts are shaded, and these are their impulses, N*s,
    /// over the whole turns of the eccentric in the range (the integrals of
    /// the curve drawn between its points, above and below zero).
    int shaded;
    double impulse_fwd, impulse_back;
} amph_chart_series;

/// A vertical marker line.
typedef struct amph_chart_line {
    double x;
    char label[64];
} amph_chart_line;

/// What a chart shows.
typedef struct amph_chart {
    char title[256];
    char xname[64], xunit[32];
    char yname[64];  ///< the y axis' name where the series do not say it ("" otherwise)
    const char *comment; ///< how to make the chart again, put into the file (NULL: nothing)
    size_t n;        ///< points
    double *x;       ///< n values, the x column from `from` to `to`
    int nseries;
    amph_chart_series s[AMPH_CHART_MAX_SERIES];
    int nlines;
    amph_chart_line line[AMPH_CHART_MAX_LINES];
    /// Whole turns found for the impulses (0: no rotor_angle column, or less
    /// than one turn: then the impulses are over the whole range), and the
    /// x range they span.
    int turns;
    double turn_x0, turn_x1;
} amph_chart;

/// Reads `path` (a CSV with a header of "name[unit]" cells, numbers below,
/// "nan" allowed) and keeps the x column and the y columns, the rows with
/// from <= x <= to. A column is named with or without its unit ("speed" or
/// "speed[BL/s]"); a name that matches two columns is refused with both.
/// Marks the foot forces against time for shading ("*.fx" in N against "t").
int amph_chart_from_csv(amph_chart *out, const char *path, const char *x, const char *const *ys, int ny,
                        double from, double to, amph_err *err);

/// As amph_chart_from_csv, with the rows split into one series per value of
/// column `by` (NULL: not split) and per y column, each against the x
/// values sorted (a grid sweep's rows, e.g. speed against motor.omega for
/// each foot.shape); a parameter's choice is named as the console names it.
/// At most AMPH_CHART_MAX_SERIES series in all.
int amph_chart_from_csv_by(amph_chart *out, const char *path, const char *x, const char *const *ys, int ny,
                           const char *by, double from, double to, amph_err *err);

/// As amph_chart_from_csv_by, with the rows of each series that share an x
/// averaged into one point (NaN left out): an ensemble, such as a grid
/// sweep over rotor.angle0, whose column `over` names (it must be in the
/// file; NULL: no averaging). The series' names say over how many, and each
/// point carries its standard error (se), drawn as an error bar.
int amph_chart_from_csv_over(amph_chart *out, const char *path, const char *x, const char *const *ys, int ny,
                             const char *by, const char *over, double from, double to, amph_err *err);

/// "NAME = VALUE" for value v of column `name` (its unit `unit`): a
/// parameter's choice by its name, a number with its unit as a reader
/// writes it ("foot.shape = d", "foot.r1 = 4 mm").
void amph_chart_value_label(char *buf, size_t n, const char *name, const char *unit, double v);

/// Adds a vertical marker line. Fails when there are AMPH_CHART_MAX_LINES.
int amph_chart_add_line(amph_chart *c, double x, const char *label, amph_err *err);

/// Frees what amph_chart_from_csv allocated (a zeroed chart is fine).
void amph_chart_free(amph_chart *c);

/// The integrals of the piecewise-linear curve through (x[i], y[i]), i0 <=
/// i <= i1, above zero (*pos >= 0) and below it (*neg <= 0).
void amph_chart_signed_areas(const double *x, const double *y, size_t i0, size_t i1, double *pos, double *neg);

#endif
