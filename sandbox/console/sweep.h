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

#include <stdatomic.h>
#include <stddef.h>
#include <stdio.h>

#include "amph_error.h"
#include "amph_spec.h"
#include "amph_sim.h"
#include "file_sink.h"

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
amph_sweep_def amph_sweep_default_def(void);

/// Number of points: floor((to - from)/step + 1e-9) + 1, so 10..50 step 0.5
/// gives 81. Fails when step is 0, not finite, or points away from `to`.
int amph_sweep_count(double from, double to, double step, size_t *n, amph_err *err);

/// Value of point i of a one-parameter range sweep, SI: from + i*step, kept
/// from overshooting `to` by rounding.
double amph_sweep_value(const amph_sweep_def *def, size_t i);

/// The axes of def (its one-parameter form as one axis) into axes; their
/// count, or negative with a message (no parameter, a bad range, an
/// outline value that def does not hold).
int amph_sweep_axes(const amph_sweep_def *def, amph_sweep_axis *axes, size_t *total, amph_err *err);

struct amph_console;
/// Parses the values of the list axis ax (its param set) from the sweep
/// command's words argv[*i..argc) into ax->list, and moves *i past them. A
/// list is one word "V1,V2,..." or several, each but the last ending in a
/// comma ("V1, V2, V3"); values are parsed as `set` parses them (units,
/// choice names), empty ones skipped. On a shape row a value is a built-in
/// outline's name, a `.foot` file (a relative path taken as `set` takes it:
/// from the script that names it, else from here) or an outline written
/// inline, "x y, x y, ..." in mm, which is one value: quote it so that it
/// stays one word (`sweep foot.shape d, feet/a.foot, "0 -10, 7 0, 0 10"`).
/// Outlines are read and checked now, into def->outline. 0 or negative
/// with a message that names the row.
int amph_sweep_parse_list(struct amph_console *c, amph_sweep_def *def, amph_sweep_axis *ax, int argc, char **argv,
                          int *i, amph_err *err);

/// 1 when the words of a `sweep` command (argv[0] "sweep") name a `.foot`
/// file as a value of a shape row, so that the command reads a file by
/// its name (erring on the side of 1); else 0. For guards that let a
/// command read no file (live mode's page).
int amph_sweep_names_files(struct amph_console *c, int argc, char **argv);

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
const char *amph_point_status_name(int s);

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
    size_t first_failed; ///< the lowest of them (when nfailed > 0)
    int threads;       ///< threads used
    double wall_s;     ///< s, wall-clock time of the whole sweep
    double first_s;    ///< s, wall time of the first point (run alone, for the estimate)
} amph_sweep_result;

/// Checks every point (range, amph_spec_check: a bad one refuses the whole
/// sweep), then runs them in fresh worlds on def->threads threads, the first
/// one alone (its time is def->estimate's, when set). A point that fails
/// (blows up, reaches the pool's end...) is kept with its status and NaN
/// metrics, and the sweep goes on: 0 even then (see nfailed).
int amph_sweep_run(const amph_spec *base, const amph_sweep_def *def, amph_sweep_result *out,
                   amph_err *err);

/// "motor.omega = 12.5 rad/s, foot.r2 = 0.006 m": point i of r.
void amph_sweep_describe_point(const amph_sweep_result *r, size_t i, char *buf, size_t n);

/// Frees a result's memory (a zeroed result is accepted).
void amph_sweep_result_free(amph_sweep_result *r);

/* ---------------------------------------------------------------- CSV */

/// The header line amph_sweep_write_csv writes for def's sweep, without its
/// line break, into buf. 0, or negative when it does not fit.
int amph_sweep_csv_header(const amph_sweep_def *def, char *buf, size_t cap);
/// The key cells of point g (0 <= g < the sweep's total) as
/// amph_sweep_write_csv writes them, each with its comma after it ("20,1.65,"),
/// into buf. 0, or negative when g is out of range or it does not fit.
int amph_sweep_csv_keys(const amph_sweep_def *def, size_t g, char *buf, size_t cap);

/// Writes the CSV to out: the comment line `# TEXT` when comment is not
/// NULL (provenance: how to make the file again), then the header, one
/// `NAME[unit]` column per swept parameter, `name[unit]` of every metric
/// table row marked in_csv (speed[m/s],speed[BL/s],pitch_min[deg],
/// pitch_max[deg],omega_mean[rad/s],power[W],cot[-],phase_fy[deg]) and
/// `status`, then one row per point with %.9g values (NaN as `nan`) and its
/// status word. A shape row's cell is, as every choice row's, the index of
/// its built-in outline in the row's choices (0: d), or, for an outline
/// from a `.foot` file or written inline, what `set` takes for it: the
/// file's full path or the outline as written, in double quotes (a quote
/// in it doubled, as RFC 4180 has it), so that a number is always a
/// built-in outline and a quoted cell never one. Fails when a write fails.
int amph_sweep_write_csv(const amph_sweep_result *r, const char *comment, const amph_sink *out);

/// The provenance of a sweep of def from base: "amphibox VERSION;
/// reproduce: amphibox -c "set NAME VALUE; ...; sweep ..."" with every
/// physics parameter that differs from its default (values exact) and the
/// sweep in canonical form (settle and measure written out, no out or
/// threads; a list holding an outline written with ", " between its
/// values, a file by its full path, an outline written inline in the
/// console's quotes); the commands escaped as a shell's double quotes want
/// them (csv.h: amph_prov_commands); a shard's ends with "; shard K/N".
/// Into buf (cap bytes); 0, or negative when it does not fit.
int amph_sweep_provenance(const amph_spec *base, const amph_sweep_def *def, char *buf, size_t cap);

#ifdef __cplusplus
}
#endif

#endif
