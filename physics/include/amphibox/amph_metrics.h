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

#include "amph_model.h"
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
    double thrust;        ///< N, the mean pull the robot puts on its tether; NaN without one
    /// s, the first time in the window the robot had crossed the shore line
    /// ahead of where it started (amph_sample.crossed); NaN when it did not
    double cross_t;
    /// N, under the potential model (else NaN): the mean horizontal water
    /// force on both feet from their drag (fx_drag), and from their
    /// radiated waves (fx_rad, fx_drift, fx_added): where the thrust comes
    /// from (the two cancel in steady swimming)
    double fx_drag, fx_waves;
} amph_metrics;

/// One row of the metric table: a double field of amph_metrics.
typedef struct amph_metric_def {
    const char *name;   ///< e.g. "speed" (two rows may share a name in different units)
    const char *unit;   ///< e.g. "m/s", "BL/s", "-"
    const char *doc;    ///< one line: what it is and how it is computed
    size_t offset;      ///< offsetof(amph_metrics, field)
    int in_csv;         ///< 1: a column of every sweep CSV; 2: of a sweep that asks for it (`with NAME`); 0: none
    int optional;       ///< 1: shown by `metrics` only where defined (NaN: left out)
} amph_metric_def;

/// Number of rows of the metric table.
AMPH_API size_t amph_metric_count(void);
/// Row i (0 <= i < count), or NULL.
AMPH_API const amph_metric_def *amph_metric_at(size_t i);
/// The value of row d in m.
AMPH_API double amph_metric_value(const amph_metrics *m, const amph_metric_def *d);

/// One sample per step: what the metrics need (SI units, world axes).
typedef struct amph_sample {
    double t;            ///< s
    double com_x;        ///< m, centre of mass of the whole robot
    double pitch;        ///< rad, + nose up
    double rotor_angle;  ///< rad, eccentric relative to the body, unwrapped
    double rotor_speed;  ///< rad/s
    double motor_power;  ///< W
    double fy_front, fy_hind, fx_front, fx_hind; ///< N, water force on each foot
    double tether_fx;    ///< N, the tether's pull (0 without one)
    /// 1 once the hind foot is past the shore line ahead of where it
    /// started: out of the water beyond it (a run whose hind foot started in
    /// the water, afloat or in the shallows), or beyond it in the water with
    /// both feet off the ground (one that started on dry ground); 0 before,
    /// and where there is no such line
    double crossed;
    double fx_drag;      ///< N, both feet's drag and lift, horizontal (amph_metrics.fx_drag)
    double fx_waves;     ///< N, both feet's radiation, horizontal (amph_metrics.fx_waves)
} amph_sample;

/* ---------------------------------------------------------------- meter */

/// A meter takes a run's samples one at a time, as the run goes, and gives
/// its metrics at any point: memory does not grow with the run's length.
/// What it keeps: running sums, and the samples whose eccentric angle lies
/// within one turn of the angle at the start of the window (the window's
/// start lies among them). In a steady run that is the first turn after
/// t_begin; when that turn takes more than AMPH_METER_KEEP steps (a stalled
/// or rocking eccentric in torque mode) every second kept sample is dropped
/// as often as needed, and the window's start is then found to within as
/// many steps as were merged (amph_meter_coarse() says how many).
typedef struct amph_meter amph_meter;

/// Most samples a meter keeps (96 bytes each: 6.3 MB).
#define AMPH_METER_KEEP 65536

/// A new, empty meter measuring from t = 0. NULL (with a message) when out of memory.
AMPH_API amph_meter *amph_meter_create(amph_err *err);
/// Frees it. NULL is accepted.
AMPH_API void amph_meter_destroy(amph_meter *m);
/// Forgets every sample; the window will start at the first sample with
/// t >= t_begin (s). Keeps its memory.
AMPH_API void amph_meter_begin(amph_meter *m, double t_begin);
/// Adds the next sample (times increasing). Fails only when out of memory.
AMPH_API int amph_meter_add(amph_meter *m, const amph_sample *s, amph_err *err);
/// Samples added since amph_meter_begin (those before t_begin included).
AMPH_API size_t amph_meter_count(const amph_meter *m);
/// The first and the last sample added; NULL when none.
AMPH_API const amph_sample *amph_meter_first(const amph_meter *m);
AMPH_API const amph_sample *amph_meter_last(const amph_meter *m);
/// t_begin of the last amph_meter_begin, s.
AMPH_API double amph_meter_t_begin(const amph_meter *m);
/// Samples the meter keeps now (at most AMPH_METER_KEEP).
AMPH_API size_t amph_meter_kept(const amph_meter *m);
/// 1 when the kept samples were all consecutive (the window's start is
/// exact); otherwise the most steps one kept sample now stands for.
AMPH_API size_t amph_meter_coarse(const amph_meter *m);

/// The metrics of the samples so far, under cm (its body length, weight and
/// motor). The window is cut to a whole number of eccentric turns ending at
/// the last sample; when it holds no whole turn (a stalled or rocking
/// eccentric in torque mode, or a motor at rest) the whole span is used and
/// `periods` is 0. Fails when fewer than two samples lie after t_begin, and
/// in speed mode with the eccentric turning when the window holds no whole
/// turn (the run was too short).
AMPH_API int amph_meter_read(const amph_meter *m, const amph_model *cm, amph_metrics *out, amph_err *err);

struct amph_trace;

/// The same over a recorded trace: the samples with t >= t_begin, fed to a
/// meter (so the two give the same figures).
AMPH_API int amph_metrics_compute(const struct amph_trace *tr, double t_begin, const amph_model *cm,
                                  amph_metrics *out, amph_err *err);

#ifdef __cplusplus
}
#endif

#endif
