// SPDX-License-Identifier: MIT
// amphibox — the shallows, inside the water models: an edge's parts above
// the bottom (amph_hydro_shallow.c). The public part is in amph_hydro.h.
#ifndef AMPH_HYDRO_SHALLOW_H
#define AMPH_HYDRO_SHALLOW_H

#include "amph_hydro.h"

/// Most pieces an edge is cut into by a bottom.
#define AMPH_HYDRO_PIECES AMPH_HYDRO_BOTTOM_MAX

/// The parts of the segment a-e (world, m) that lie above the bottom, as
/// pieces from[k]-to[k]; returns how many (0 to AMPH_HYDRO_PIECES). A bottom
/// NULL or empty gives the whole segment.
int amph_hydro_above_bottom(const double a[2], const double e[2], const amph_hydro_bottom *bottom,
                            double (*from)[2], double (*to)[2]);

#endif
