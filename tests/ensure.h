// SPDX-License-Identifier: MIT
// amphibox — a tiny test harness (after Box2D's ENSURE / ENSURE_SMALL).
//
//   AMPH_TEST(suite, name) { ENSURE(x > 0); ENSURE_NEAR(v, 7.58e-3, 0.02 * 7.58e-3); }
//
// Tests register themselves at start-up; the runner (tests/runner.c) takes an
// optional name filter: a test runs when "suite.name" contains the filter.
// A failing ENSURE prints FILE:LINE and the expression, and ends that test.
#ifndef AMPH_ENSURE_H
#define AMPH_ENSURE_H

#include <math.h>
#include <stdio.h>

typedef void (*amph_test_fn)(int *failed);

/// Registers a test; called by AMPH_TEST's constructor.
void amph_test_register(const char *suite, const char *name, amph_test_fn fn);

#define AMPH_TEST(suite, name)                                                  \
    static void test_##suite##_##name(int *amph_failed_);                      \
    __attribute__((constructor)) static void reg_##suite##_##name(void) {      \
        amph_test_register(#suite, #name, test_##suite##_##name);              \
    }                                                                          \
    static void test_##suite##_##name(int *amph_failed_)

#define ENSURE(cond)                                                           \
    do {                                                                       \
        if (!(cond)) {                                                         \
            fprintf(stderr, "%s:%d: ENSURE failed: %s\n", __FILE__, __LINE__, #cond); \
            *amph_failed_ = 1;                                                 \
            return;                                                            \
        }                                                                      \
    } while (0)

/// |a - b| <= tol, printing both values on failure.
#define ENSURE_NEAR(a, b, tol)                                                 \
    do {                                                                       \
        double a_ = (a), b_ = (b), t_ = (tol);                                 \
        if (!(fabs(a_ - b_) <= t_)) {                                          \
            fprintf(stderr, "%s:%d: ENSURE_NEAR failed: %s = %.9g, %s = %.9g, tolerance %.3g\n", \
                    __FILE__, __LINE__, #a, a_, #b, b_, t_);                   \
            *amph_failed_ = 1;                                                 \
            return;                                                            \
        }                                                                      \
    } while (0)

/// |a| <= tol.
#define ENSURE_SMALL(a, tol) ENSURE_NEAR(a, 0.0, tol)

/// lo <= a <= hi, printing the value on failure.
#define ENSURE_RANGE(a, lo, hi)                                                \
    do {                                                                       \
        double a_ = (a), l_ = (lo), h_ = (hi);                                 \
        if (!(a_ >= l_ && a_ <= h_)) {                                         \
            fprintf(stderr, "%s:%d: ENSURE_RANGE failed: %s = %.9g not in [%.9g, %.9g]\n", \
                    __FILE__, __LINE__, #a, a_, l_, h_);                       \
            *amph_failed_ = 1;                                                 \
            return;                                                            \
        }                                                                      \
    } while (0)

#endif
