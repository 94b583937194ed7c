// SPDX-License-Identifier: MIT
// amphibox — the one clock every timing in the project reads.
#ifndef AMPH_CLOCK_H
#define AMPH_CLOCK_H

#include "amph_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Seconds on a monotonic clock (CLOCK_MONOTONIC; its zero is arbitrary).
AMPH_API double amph_clock_seconds(void);

#ifdef __cplusplus
}
#endif

#endif
