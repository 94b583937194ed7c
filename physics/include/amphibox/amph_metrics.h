// SPDX-License-Identifier: MIT
// amphibox — what a run measures, and the one table of metrics (name, unit,
// meaning) from which the console's `metrics`, the sweep CSV's header and
// columns, and every other listing of metrics are produced.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_METRICS_H
#define AMPH_METRICS_H

#include <stddef.h>

#include "amph_compiled.h"
#include "amph_error.h"
#include "amph_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/// What a run measured over its window.
typedef struct amph_metrics {
    double t0, t1;        ///< s, the window used (whole periods of the eccentric)
    int periods;          ///< whole periods in the window
    double speed;         ///< m/s, mean forward speed of the centre of mass
    double speed_bl;      ///< body lengths (L_h) per second
    double pitch_min, pitch_max, pitch_amp; ///< deg; amp = (max - min) / 2
    double omega_mean;    ///< rad/s, mean eccentric speed relative to the body
    double power;         ///< W, mean motor power
    double cot;           ///< -, cost of transport P/(m_tot g v); NaN when v <= 0
    double phase_fy;      ///< deg, (-180, 180]: first-harmonic phase of the front
                          ///< foot's vertical force minus the hind foot's
} amph_metrics;

/// One row of the metric table: a double field of amph_metrics.
typedef struct amph_metric_def {
    const char *name;   ///< e.g. "speed" (two rows may share a name in different units)
    const char *unit;   ///< e.g. "m/s", "BL/s", "-"
    const char *doc;    ///< one line: what it is and how it is computed
    size_t offset;      ///< offsetof(amph_metrics, field)
    int in_csv;         ///< 1: a column of sweep CSVs (0: derived from other columns)
} amph_metric_def;

/// Number of rows of the metric table.
AMPH_API size_t amph_metric_count(void);
/// Row i (0 <= i < count), or NULL.
AMPH_API const amph_metric_def *amph_metric_at(size_t i);
/// The value of row d in m.
AMPH_API double amph_metric_value(const amph_metrics *m, const amph_metric_def *d);

struct amph_trace;

/// Computes the metrics from the samples with t >= t_begin. The window is cut
/// to a whole number of eccentric turns ending at the last sample; when it
/// holds no whole turn (a stalled or rocking eccentric in torque mode, or a
/// motor at rest) the whole span is used and `periods` is 0. Fails when fewer
/// than two samples lie after t_begin, and in speed mode with the eccentric
/// turning when the window holds no whole turn (the run was too short).
AMPH_API int amph_metrics_compute(const struct amph_trace *tr, double t_begin, const amph_compiled *cm,
                                  amph_metrics *out, amph_err *err);

#ifdef __cplusplus
}
#endif

#endif
