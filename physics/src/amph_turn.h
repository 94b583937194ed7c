// SPDX-License-Identifier: MIT
// amphibox — the cos and sin of a small turn, for the steppers that turn an
// angle's cos and sin with it instead of taking them afresh. Not a public
// header.
#ifndef AMPH_TURN_H
#define AMPH_TURN_H

#include <math.h>

/* cos and sin of an angle x that is one step's turn: Taylor series to x^10
   for |x| < 0.3 (error below 5e-14 there; the eccentric at 34 rad/s turns
   0.034 rad in a 1 ms step), libm beyond. */
static inline void amph_small_turn(double x, double *c, double *sn) {
    if (!(fabs(x) < 0.3)) {
        *c = cos(x);
        *sn = sin(x);
        return;
    }
    const double x2 = x * x;
    *c = 1.0 + x2 * (-1.0 / 2 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320 + x2 * (-1.0 / 3628800)))));
    *sn = x * (1.0 + x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040 + x2 * (1.0 / 362880)))));
}

/* (c, s) turned by the angle whose cos and sin are (tc, ts), and brought
   back to length 1 (one Newton step: the rounding of a turn, 1e-16, does
   not build up). */
static inline void amph_turn_by(double *c, double *s, double tc, double ts) {
    const double c1 = *c * tc - *s * ts, s1 = *s * tc + *c * ts;
    const double k = 1.5 - 0.5 * (c1 * c1 + s1 * s1);
    *c = c1 * k;
    *s = s1 * k;
}

#endif
