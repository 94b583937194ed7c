// SPDX-License-Identifier: MIT
// amphibox — design optimisation and calibration with NLopt: `optimize` (a
// metric maximised or minimised over parameters within bounds: BOBYQA from
// the current values, a local search, or with `search global` MLSL over all
// the bounds) and `fit` (parameters adjusted so the model's
// speed-against-omega curve matches measured points, by BOBYQA), all
// derivative-free, every evaluation a fresh experiment.
#ifndef AMPH_STUDY_CMD_H
#define AMPH_STUDY_CMD_H

#include "amph_error.h"

struct amph_console;

/// Registers `optimize` and `fit`. 0, or negative with a message.
int amph_study_register(struct amph_console *c, amph_err *err);

#endif
