// SPDX-License-Identifier: MIT
// amphibox — the `plot` command: a chart of columns of a sweep's or a
// trace's CSV, drawn by PLplot (chart.h, chart_plplot.h).
#ifndef AMPH_PLOT_CMD_H
#define AMPH_PLOT_CMD_H

#include "amph_error.h"

struct amph_console;

/// Registers `plot`. 0, or negative with a message.
int amph_plot_register(struct amph_console *c, amph_err *err);

#endif
