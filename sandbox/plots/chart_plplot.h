// SPDX-License-Identifier: MIT
// amphibox — a chart (chart.h) drawn by PLplot through its cairo drivers,
// as PNG or SVG.
//
// PLplot ends the process on a fatal error (plexit) and keeps global state,
// so each chart is drawn in a child process of its own, into a private
// temporary file; what it wrote is then copied to the destination through
// the atomic file sink. A failed drawing leaves no file and comes back as an
// error with PLplot's own message.
#ifndef AMPH_CHART_PLPLOT_H
#define AMPH_CHART_PLPLOT_H

#include "amph_error.h"
#include "chart.h"
#include "heatmap.h"

/// Draws c as a width x height px PNG ("png") or SVG ("svg") at path
/// (through the file sink: "-" is standard output). 0, or negative.
int amph_chart_write(const amph_chart *c, const char *format, const char *path, int width, int height,
                     amph_err *err);

/// Draws heat map m the same way: a panel per value of its `by` columns,
/// each cell coloured by its value (pale red 0 ... green the largest, or 1
/// for a share) and labelled with it ("3/4" for a share).
int amph_heatmap_write(const amph_heatmap *m, const char *format, const char *path, int width, int height,
                       amph_err *err);

#endif
