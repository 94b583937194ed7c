// SPDX-License-Identifier: MIT
// amphibox — parameter sweeps: one experiment point (amph_experiment_point)
// per value, over a range, a list or a grid of several parameters, run in
// parallel with pthreads, results kept in order so that they are the same
// whatever the number of threads. The console's `sweep` writes them as CSV
// (its own header); a program or the Python package takes them as they are.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_SWEEP_H
#define AMPH_SWEEP_H

#include <stdatomic.h>
#include <stddef.h>

#include "amph_error.h"
#include "amph_export.h"
#include "amph_metrics.h"
#include "amph_outline.h"
#include "amph_spec.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- sweeps */

/// Called after each finished point, from whichever thread ran it, never
/// concurrently (under the sweep's lock).
typedef void (*amph_sweep_progress_fn)(void *ctx, size_t done, size_t n);

/// Called once the first point has run alone, with its wall time: a place
/// to print an estimate of the rest, and to ask whether to go on. Returns 0
/// to go on; anything else stops the sweep there (an error, nothing written).
typedef int (*amph_sweep_estimate_fn)(void *ctx, double first_s, size_t n, int threads);

/// Most parameters one sweep varies together (a grid), and most values of a list.
#define AMPH_SWEEP_MAX_AXES 4
#define AMPH_SWEEP_MAX_LIST 256
/// Most outlines (`.foot` files and outlines written inline) the shape rows
/// of one sweep take, all their lists together (the same one named twice
/// counts once).
#define AMPH_SWEEP_MAX_OUTLINES 16

/// One swept parameter: a range (nlist 0) or a list of values.
typedef struct amph_sweep_axis {
    const amph_param *param;
    double from, to, step;   ///< SI: from + i*step up to `to`
    int nlist;               ///< > 0: the values are list[0..nlist), in that order
    /// SI; on a shape row (foot.shape, foot.front.shape, foot.hind.shape) a
    /// built-in outline's index in its choices, or -1 - k for the sweep's
    /// outline k (amph_sweep_def.outline)
    double list[AMPH_SWEEP_MAX_LIST];
} amph_sweep_axis;

/// An outline a shape row is swept over, from a `.foot` file or written
/// inline, as `set NAME TEXT` would give the row.
typedef struct amph_sweep_outline {
    amph_outline o;                ///< m, foot frame, checked
    /// what `set` keeps: the file's full path, or the outline as written ("x y, x y, ...", mm)
    char text[AMPH_FOOT_FILE_MAX];
} amph_sweep_outline;

/// What to sweep. Make one with amph_sweep_default_def().
typedef struct amph_sweep_def {
    /// One parameter over a range: param, from, to, step (used when naxes
    /// is 0; the same as one range axis).
    const amph_param *param;
    double from, to, step;
    /// Or up to AMPH_SWEEP_MAX_AXES axes, a grid: every combination, the
    /// first axis slowest.
    int naxes;
    amph_sweep_axis axis[AMPH_SWEEP_MAX_AXES];
    /// The outlines the shape rows' lists name (amph_sweep_parse_list puts
    /// them here): a list value -1 - k is outline[k].
    int noutlines;
    amph_sweep_outline outline[AMPH_SWEEP_MAX_OUTLINES];
    /// 1 <= shard_k <= shard_n: only the points i with i % shard_n ==
    /// shard_k - 1 (interleaved, so shards take about as long); 0: all.
    int shard_k, shard_n;
    double settle;           ///< s, simulated before measuring (default 15)
    double measure;          ///< s, measured (default 15)
    int threads;             ///< worker threads; 0: one per online core (default)
    /// Metric rows with in_csv 2 made columns too (`with NAME`): bit i for
    /// row i of the metric table.
    unsigned long long with;
    /// 1: one world carried from each point to the next, in the points'
    /// order (`continue`): each point's values are taken over between two
    /// steps, then it settles and is measured where the last one left it,
    /// so that a sweep up and one down show hysteresis. Every axis must be
    /// a row that needs no rebuild; the points run one after another on
    /// one thread; no shards. A point that fails ends the chain (the rest
    /// "failed": not run).
    int carry;
    amph_sweep_progress_fn progress; ///< may be NULL
    void *progress_ctx;
    /// When non-NULL and set (a stop asked from any thread), no more points start and
    /// the sweep fails with "interrupted after N of M points".
    const atomic_int *cancel;
    amph_sweep_estimate_fn estimate; ///< may be NULL
    void *estimate_ctx;
} amph_sweep_def;

/// Most steps one point may take, settle and measure together (about two
/// minutes of wall time a point; a point's memory does not grow with it).
#define AMPH_SWEEP_MAX_POINT_STEPS 1e8

/// The defaults: no parameter, settle 15 s, measure 15 s, all cores.
AMPH_API amph_sweep_def amph_sweep_default_def(void);

/// Number of points: floor((to - from)/step + 1e-9) + 1, so 10..50 step 0.5
/// gives 81. Fails when step is 0, not finite, or points away from `to`.
AMPH_API int amph_sweep_count(double from, double to, double step, size_t *n, amph_err *err);

/// The outline a shape row's value x stands for in a sweep (x = -1 - k:
/// outlines[k]), or NULL (a built-in outline, or no row of outlines[0..n)).
AMPH_API const struct amph_sweep_outline *amph_sweep_outline_of(const amph_param *p, double x,
                                                                const struct amph_sweep_outline *outlines, int n);

/// Value of point i of a one-parameter range sweep, SI: from + i*step, kept
/// from overshooting `to` by rounding.
AMPH_API double amph_sweep_value(const amph_sweep_def *def, size_t i);

/// The axes of def (its one-parameter form as one axis) into axes; their
/// count, or negative with a message (no parameter, a bad range, an
/// outline value that def does not hold).
AMPH_API int amph_sweep_axes(const amph_sweep_def *def, amph_sweep_axis *axes, size_t *total, amph_err *err);

/// The values of global point g of a sweep over axes[0..na) (the first axis
/// slowest) into x[0..na), SI.
AMPH_API void amph_sweep_point_values(const amph_sweep_axis *axes, int na, size_t g, double *x);

/// A point's outcome.
typedef enum amph_point_status {
    AMPH_POINT_OK = 0,
    AMPH_POINT_BLEW_UP,     ///< the simulation diverged
    AMPH_POINT_POOL_END,    ///< the robot reached an end of the pool
    AMPH_POINT_UNRESOLVED,  ///< the step cannot follow the eccentric
    AMPH_POINT_FELL,        ///< nothing held the robot, or it left the scene
    AMPH_POINT_NOT_MEASURED,///< no metrics (too short, no whole turn)
    AMPH_POINT_FAILED,      ///< anything else
} amph_point_status;

/// The word a CSV's status column holds for s ("ok", "blew_up", ...).
AMPH_API const char *amph_point_status_name(int s);

/// A finished sweep: point i swept x[i * naxes + a] (axis a) and measured
/// m[i]; a point that failed has status[i] != OK, its message in why[i] and
/// NaN metrics.
typedef struct amph_sweep_result {
    size_t n;          ///< points in this result (a shard's share of `total`)
    size_t total;      ///< points of the whole sweep
    int naxes;
    const amph_param *param[AMPH_SWEEP_MAX_AXES];
    double *x;         ///< n * naxes values, SI (a shape row's -1 - k: outline[k])
    int noutlines;
    amph_sweep_outline *outline; ///< the sweep's outlines (a copy of its def's)
    amph_metrics *m;   ///< n metrics
    int *status;       ///< n amph_point_status
    char (*why)[160];  ///< n messages ("" when ok)
    size_t nfailed;    ///< points whose status is not ok
    size_t ncarried;   ///< carry: the points the world went through (all but a stop's)
    size_t first_failed; ///< the lowest of them (when nfailed > 0)
    int threads;       ///< threads used
    double wall_s;     ///< s, wall-clock time of the whole sweep
    double first_s;    ///< s, wall time of the first point (run alone, for the estimate)
    unsigned long long with; ///< the def's `with`: its metric columns on request
} amph_sweep_result;

/// Checks every point (range, amph_spec_check: a bad one refuses the whole
/// sweep), then runs them in fresh worlds on def->threads threads, the first
/// one alone (its time is def->estimate's, when set). A point that fails
/// (blows up, reaches the pool's end...) is kept with its status and NaN
/// metrics, and the sweep goes on: 0 even then (see nfailed).
AMPH_API int amph_sweep_run(const amph_spec *base, const amph_sweep_def *def, amph_sweep_result *out,
                   amph_err *err);

/// "motor.omega = 12.5 rad/s, foot.r2 = 0.006 m": point i of r.
AMPH_API void amph_sweep_describe_point(const amph_sweep_result *r, size_t i, char *buf, size_t n);

/// Frees a result's memory (a zeroed result is accepted).
AMPH_API void amph_sweep_result_free(amph_sweep_result *r);

#ifdef __cplusplus
}
#endif

#endif
