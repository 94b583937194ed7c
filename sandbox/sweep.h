// SPDX-License-Identifier: MIT
// amphibox — parameter sweeps: one experiment point (amph_experiment_point)
// per value, run in parallel with pthreads, results kept in order so that the
// CSV is byte-identical whatever the number of threads; and atomic file output
// (temporary file, fsync, rename).
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_SWEEP_H
#define AMPH_SWEEP_H

#include <stddef.h>
#include <stdio.h>

#include "amph_error.h"
#include "amph_model.h"
#include "amph_sim.h"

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
} amph_sweep_def;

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

/// A byte sink: writes n bytes, returns 0 or negative.
typedef int (*amph_write_fn)(void *ctx, const char *data, size_t n);

/// The amph_write_fn for a FILE * given as ctx.
int amph_write_to_file(void *ctx, const char *data, size_t n);

/// Writes the CSV: header `NAME[unit],speed[m/s],speed[BL/s],pitch_min[deg],
/// pitch_max[deg],omega_mean[rad/s],power[W],cot[-],phase_fy[deg]`, then one
/// row per point with %.9g values (NaN as `nan`). Fails when a write fails.
int amph_sweep_write_csv(const amph_sweep_result *r, const amph_param *p, amph_write_fn write,
                         void *ctx);

/* ---------------------------------------------------------------- atomic files */

/// A file being written under a temporary name beside its final path.
typedef struct amph_atomic_file {
    char *path; ///< final path
    char *tmp;  ///< temporary path, PATH.tmp.XXXXXX
    FILE *fp;   ///< open on tmp
} amph_atomic_file;

/// Creates the missing parent directories of path (as mkdir -p), then opens a
/// temporary file in path's directory. Fails with "cannot write PATH: <reason>".
int amph_atomic_open(amph_atomic_file *af, const char *path, amph_err *err);

/// Flushes, fsyncs and closes the temporary file, then renames it to the final
/// path. On failure the temporary file is removed.
int amph_atomic_commit(amph_atomic_file *af, amph_err *err);

/// Closes and removes the temporary file (after an error). Safe after commit.
void amph_atomic_abort(amph_atomic_file *af);

#ifdef __cplusplus
}
#endif

#endif
