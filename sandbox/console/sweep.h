// SPDX-License-Identifier: MIT
// amphibox — parameter sweeps: one experiment point (amph_experiment_point)
// per value, run in parallel with pthreads, results kept in order so that the
// CSV is byte-identical whatever the number of threads. Files are written
// through an amph_sink (file_sink.h: atomic, temporary file then rename).
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_SWEEP_H
#define AMPH_SWEEP_H

#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#include "amph_error.h"
#include "amph_model.h"
#include "amph_sim.h"
#include "file_sink.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- sweeps */

/// Called after each finished point, from whichever thread ran it, never
/// concurrently (under the sweep's lock).
typedef void (*amph_sweep_progress_fn)(void *ctx, size_t done, size_t n);

/// What to sweep. Make one with amph_sweep_default_def().
typedef struct amph_sweep_def {
    const amph_param *param; ///< the swept parameter
    double from, to, step;   ///< SI, in param's unit; points from + i*step up to `to`
    double settle;           ///< s, simulated before measuring (default 15)
    double measure;          ///< s, measured (default 15)
    int threads;             ///< worker threads; 0: one per online core (default)
    amph_sweep_progress_fn progress; ///< may be NULL
    void *progress_ctx;
    /// When non-NULL and set (by a signal handler), no more points start and
    /// the sweep fails with "interrupted after N of M points".
    volatile sig_atomic_t *cancel;
} amph_sweep_def;

/// Most steps one point may take, settle and measure together (about two
/// minutes of wall time a point; a point's memory does not grow with it).
#define AMPH_SWEEP_MAX_POINT_STEPS 1e8

/// The defaults: no parameter, settle 15 s, measure 15 s, all cores.
amph_sweep_def amph_sweep_default_def(void);

/// Number of points: floor((to - from)/step + 1e-9) + 1, so 10..50 step 0.5
/// gives 81. Fails when step is 0, not finite, or points away from `to`.
int amph_sweep_count(double from, double to, double step, size_t *n, amph_err *err);

/// Value of point i, SI: from + i*step, kept from overshooting `to` by rounding.
double amph_sweep_value(const amph_sweep_def *def, size_t i);

/// A finished sweep: point i swept x[i] and measured m[i].
typedef struct amph_sweep_result {
    size_t n;          ///< points
    double *x;         ///< n values, SI
    amph_metrics *m;   ///< n metrics
    int threads;       ///< threads used
    double wall_s;     ///< s, wall-clock time of the whole sweep
} amph_sweep_result;

/// Checks every point (range, amph_model_check), then runs them in fresh
/// worlds on def->threads threads. The first failing point (lowest index)
/// fails the sweep with "motor.omega = 12.5 rad/s: <message>".
int amph_sweep_run(const amph_model *base, const amph_sweep_def *def, amph_sweep_result *out,
                   amph_err *err);

/// Frees a result's memory (a zeroed result is accepted).
void amph_sweep_result_free(amph_sweep_result *r);

/* ---------------------------------------------------------------- CSV */

/// Writes the CSV to out: header `NAME[unit]` then `name[unit]` of every
/// metric table row marked in_csv (speed[m/s],speed[BL/s],pitch_min[deg],
/// pitch_max[deg],omega_mean[rad/s],power[W],cot[-],phase_fy[deg]), then one
/// row per point with %.9g values (NaN as `nan`). Fails when a write fails.
int amph_sweep_write_csv(const amph_sweep_result *r, const amph_param *p, const amph_sink *out);

#ifdef __cplusplus
}
#endif

#endif
