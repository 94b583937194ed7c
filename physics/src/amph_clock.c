// SPDX-License-Identifier: MIT
// amphibox — the monotonic clock (amph_clock.h).
#include "amph_clock.h"

#include <time.h>

double amph_clock_seconds(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
