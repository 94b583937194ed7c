// SPDX-License-Identifier: MIT
// amphibox — the simulation: a Box2D world holding the robot and the pool,
// stepped under a const model (MuJoCo style: const model, mutable state).
//
// Error contract: functions returning int give 0 on success and a negative value
// on error, with a one-line message in *err. Stepping never allocates.
#ifndef AMPH_SIM_H
#define AMPH_SIM_H

#include <stddef.h>

#include "amph_error.h"
#include "amph_model.h"
#include "amph_scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Opaque simulation state (world, bodies, time).
typedef struct amph_sim amph_sim;

/// Water forces on one foot in the last step, N, world axes.
typedef struct amph_foot_forces {
    double fx_drag;  ///< horizontal drag (eqs 38-39 without lift)
    double fx_lift;  ///< lift, eq 40 (always forward, as printed)
    double fy_buoy;  ///< buoyancy, eqs 42-43
    double fy_drag;  ///< vertical drag, eqs 44-45
    double fx, fy;   ///< totals
    double px, py;   ///< point of application, m
    double y_low;    ///< m, height of the foot's lowest point above the waterline
    double vx, vy;   ///< m/s, velocity of the application point
} amph_foot_forces;

/// A snapshot of the state, SI units, world axes (x forward, y up).
typedef struct amph_state {
    double t;              ///< s
    double com_x, com_y;   ///< m, centre of mass of the whole robot
    double com_vx, com_vy; ///< m/s
    double pitch;          ///< rad, body angle, + nose up (counterclockwise)
    double rotor_angle;    ///< rad, eccentric angle relative to the body, unwrapped
    double rotor_speed;    ///< rad/s, relative to the body
    double motor_torque;   ///< N*m, on the eccentric from the motor
    double motor_power;    ///< W, torque times relative speed
    amph_foot_forces front, hind;
    double body_x, body_y; ///< m, motor axis (spine centre)
} amph_state;

/// Which foot.
enum { AMPH_FRONT = 0, AMPH_HIND = 1 };

/// Creates one world from the model (validated with amph_model_check); the
/// robot starts at rest at its static equilibrium in the water. Call
/// amph_sim_global_init() once on the main thread before creating worlds on
/// other threads. Returns NULL on error.
amph_sim *amph_sim_create(const amph_model *m, amph_err *err);
/// Frees the world. NULL is accepted.
void amph_sim_destroy(amph_sim *s);

/// Runs Box2D's one-time lazy set-up on the calling thread (its contact
/// registry); safe to call more than once, not concurrently.
void amph_sim_global_init(void);

/// Advances one step of m->dt. Never allocates. Fails (negative) when the
/// state stops being finite or leaves the scene.
int amph_sim_step(amph_sim *s, const amph_model *m, amph_err *err);

/// Reads the state after the last step.
void amph_sim_state(const amph_sim *s, amph_state *out);
/// Simulated time, s.
double amph_sim_time(const amph_sim *s);
/// World position of the eccentric mass, m.
void amph_sim_eccentric(const amph_sim *s, double *x, double *y);

/// For benchmarks: the Box2D world (bridge handle, amph_bridge.h) inside a
/// sim, so that a bare Box2D step of the very same bodies and joints can be
/// timed beside amph_sim_step.
struct amph_bw *amph_sim_bridge(amph_sim *s);
/// For benchmarks: when on, each step also times its own Box2D step (wall
/// clock); amph_sim_box2d_seconds() returns the total since it was turned on.
void amph_sim_profile(amph_sim *s, int on);
/// Seconds spent inside Box2D's step since amph_sim_profile(s, 1).
double amph_sim_box2d_seconds(const amph_sim *s);

/* ---------------------------------------------------------------- trace */

/// One sample per step: what the metrics need.
typedef struct amph_sample {
    double t, com_x, pitch, rotor_angle, rotor_speed, motor_power;
    double fy_front, fy_hind, fx_front, fx_hind;
} amph_sample;

/// A growable list of samples, reserved before stepping.
typedef struct amph_trace {
    amph_sample *s;
    size_t n, cap;
} amph_trace;

/// Makes room for at least n more samples. 0 or negative (out of memory).
int amph_trace_reserve(amph_trace *tr, size_t more, amph_err *err);
/// Empties the trace (keeps its memory).
void amph_trace_clear(amph_trace *tr);
/// Frees the trace's memory.
void amph_trace_free(amph_trace *tr);

/// Steps for `seconds` of simulated time (rounded to whole steps), appending
/// one sample per step to tr when tr is not NULL (its memory is reserved
/// first, so the loop itself does not allocate). An empty trace first gets a
/// sample of the starting state, so it holds steps + 1 samples.
int amph_sim_run(amph_sim *s, const amph_model *m, double seconds, amph_trace *tr,
                 amph_err *err);

/// Called after every step of amph_sim_run_observed; a negative return stops
/// the run with that error.
typedef int (*amph_step_fn)(void *ctx, const amph_sim *s, amph_err *err);

/// amph_sim_run, calling `observe(ctx, s, err)` after each step (to film it).
int amph_sim_run_observed(amph_sim *s, const amph_model *m, double seconds, amph_trace *tr,
                          amph_step_fn observe, void *ctx, amph_err *err);

/* ---------------------------------------------------------------- metrics */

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

/// Computes the metrics from the samples with t >= t_begin. The window is cut
/// to a whole number of eccentric turns ending at the last sample; when it
/// holds no whole turn (a stalled or rocking eccentric) the whole span is used
/// and `periods` is 0. Fails when fewer than two samples lie after t_begin.
int amph_metrics_compute(const amph_trace *tr, double t_begin, const amph_model *m,
                         amph_metrics *out, amph_err *err);

/// Runs one experiment point in a fresh world: settle, then measure, and fills
/// out. Thread-safe after amph_sim_global_init().
int amph_experiment_point(const amph_model *m, double settle, double measure,
                          amph_metrics *out, amph_err *err);

/* ---------------------------------------------------------------- scene */

/// A frame between two steps: out = a + u (b - a) for every point, disc,
/// arrow, time and speed (0 <= u <= 1); trails and chart come from b. Shapes
/// that differ in count between a and b come from b. out may alias b.
void amph_scene_lerp(const amph_scene *a, const amph_scene *b, double u, amph_scene *out);

/// Samples kept for trails and the strip chart (one per step, newest last).
#define AMPH_HISTORY_LEN 8192

/// What a frame shows of the past: each foot's path and horizontal force.
/// Push once a step (amph_scene_history_push) while filming.
typedef struct amph_scene_history {
    size_t n;     ///< samples pushed so far (the ring holds the last AMPH_HISTORY_LEN)
    double t[AMPH_HISTORY_LEN];
    double foot_x[2][AMPH_HISTORY_LEN], foot_y[2][AMPH_HISTORY_LEN]; ///< m, middle of each flat face
    double fx[2][AMPH_HISTORY_LEN];                                  ///< N, horizontal water force
    double com_x[AMPH_HISTORY_LEN];                                  ///< m
} amph_scene_history;

/// Forgets every sample.
void amph_scene_history_reset(amph_scene_history *h);
/// Appends the sim's current state.
void amph_scene_history_push(amph_scene_history *h, const amph_sim *s);

/// What to put in a frame.
typedef struct amph_scene_opts {
    int forces;          ///< 1: force arrows on each foot
    double trail_s;      ///< s of foot trail to draw (0: none)
    double speed_window; ///< s over which the HUD speed is averaged
} amph_scene_opts;

/// Fills a frame from the sim, the model and the history (h may be NULL).
/// Never allocates.
void amph_scene_fill(const amph_sim *s, const amph_model *m, const amph_scene_history *h,
                     const amph_scene_opts *opts, amph_scene *out);

#ifdef __cplusplus
}
#endif

#endif
