// SPDX-License-Identifier: MIT
// amphibox — the C side of the Python package: a world with its owner (a
// spec, the model compiled from it, the world built from that, the meter of
// its last run), over the physics library's public API, in calls that take
// and give plain numbers and texts, so that cffi binds them without the
// library's structs. The Python module (amphibox/__init__.py) is the API.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in err (AMPHPY_ERR bytes).
#ifndef AMPHIBOX_PY_H
#define AMPHIBOX_PY_H

#include <stddef.h>

#define AMPHPY_ERR 512

typedef struct amphpy_sim amphpy_sim;

/// Once, before any world, on the importing thread (Box2D's globals).
void amphpy_init(void);
const char *amphpy_version(void);

/// A world at Table 1's defaults (built when first run), or NULL.
amphpy_sim *amphpy_new(char *err);
/// A copy of s's settings (not its world): a new Sim as s is set up.
amphpy_sim *amphpy_clone_spec(const amphpy_sim *s, char *err);
void amphpy_free(amphpy_sim *s);

/* ---------------------------------------------------------------- parameters */

size_t amphpy_param_count(void);
/// Row i of the parameter table; kind: 0 real, 1 int, 2 bool, 3 choice.
/// choices: "a|b|c" or NULL. typ_lo >= typ_hi: no typical range.
int amphpy_param_info(size_t i, const char **name, const char **unit, const char **doc, int *kind, double *def,
                      double *lo, double *hi, double *typ_lo, double *typ_hi, const char **choices, int *rebuild);
/// Sets row `name` to v (SI; a choice's index), range checked.
int amphpy_set_number(amphpy_sim *s, const char *name, double v, char *err);
/// Sets row `name` from text as `set` takes it: units ("34rad/s"), a
/// choice's name, a boolean word, or on a shape row an outline written
/// inline ("x y, x y, ..." mm) or a .foot file.
int amphpy_set_text(amphpy_sim *s, const char *name, const char *text, char *err);
/// Row `name`'s value: 0 and *v (SI) for a number; 1 and text (a choice's
/// name, or a shape row's outline file or inline text) for a choice. A
/// both-feet row whose feet differ fails, naming the two one-foot rows.
int amphpy_get(const amphpy_sim *s, const char *name, double *v, char *text, size_t cap, char *err);
/// Row `name` back to its default (NULL: every row).
int amphpy_reset(amphpy_sim *s, const char *name, char *err);
/// The `set` commands that make s's settings from the defaults ("" none).
int amphpy_sets(const amphpy_sim *s, char *buf, size_t cap, char *err);

/* ---------------------------------------------------------------- running */

/// Simulated time of the world (0 before the first run).
double amphpy_time(const amphpy_sim *s);
/// Rows that a trace of `seconds` at `rate` Hz (0: every step) holds at most.
size_t amphpy_trace_cap(const amphpy_sim *s, double seconds, double rate);
/// Runs `seconds` (whole steps of sim.dt) as the console's `run` does:
/// measured from metrics.settle after its start. With rows not NULL, the
/// trace's rows (amphpy_channel_count() values each) go there, *nrows of
/// them, at most cap. A run that fails leaves the world to be built again.
int amphpy_run(amphpy_sim *s, double seconds, double rate, double *rows, size_t cap, size_t *nrows, char *err);
/// The last run's metrics, amphpy_metric_count() values in table order
/// (NaN where undefined), its window and whole periods.
int amphpy_metrics(const amphpy_sim *s, double *values, double *t0, double *t1, int *periods, char *err);
/// The state now, one value a channel.
int amphpy_state(amphpy_sim *s, double *row, char *err);

size_t amphpy_channel_count(void);
/// Channel i's column label ("front.fx[N]") into buf, and its doc.
const char *amphpy_channel_label(size_t i, char *buf, size_t cap, const char **doc);
size_t amphpy_metric_count(void);
/// Metric i's label ("speed[BL/s]") into buf; in_csv: a sweep's column.
const char *amphpy_metric_label(size_t i, char *buf, size_t cap, int *in_csv, int *optional, const char **doc);
/// Row `name`'s column label ("motor.omega[rad/s]") into buf, or NULL.
const char *amphpy_param_label(const char *name, char *buf, size_t cap);

/* ---------------------------------------------------------------- sweeps */

/// A sweep from base's settings over naxes parameters (a grid, the first
/// slowest): axis a is names[a] over nvals[a] values vals[off..] (SI; a
/// choice's index), or, when nvals[a] is 0, the range from..to by step in
/// ranges[3a..3a+2]. out gets, for each point, the axes' values then the
/// sweep CSV's metric columns (amphpy_metric_label with in_csv) and status
/// its status word index (amphpy_status_name); cap points at most.
int amphpy_sweep(const amphpy_sim *base, int naxes, const char **names, const int *nvals, const double *vals,
                 const double *ranges, double settle, double measure, int threads, double *out, int *status,
                 size_t cap, size_t *n, double *wall_s, char *err);
/// Points a sweep of these axes has (0 with a message when it is refused).
size_t amphpy_sweep_count(int naxes, const char **names, const int *nvals, const double *vals, const double *ranges,
                          char *err);
const char *amphpy_status_name(int st);

#endif
