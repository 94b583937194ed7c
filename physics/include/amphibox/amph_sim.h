// SPDX-License-Identifier: MIT
// amphibox — the simulation: a Box2D world holding the robot and the pool,
// built from a compiled model and stepped under it (MuJoCo style: const
// model, mutable state). Box2D's one-time set-up runs inside the library,
// once (pthread_once), before the first world is made.
//
// Error contract: functions returning int give 0 on success and a negative value
// on error, with a one-line message in *err. Stepping never allocates.
#ifndef AMPH_SIM_H
#define AMPH_SIM_H

#include <stddef.h>

#include "amph_clock.h"
#include "amph_model.h"
#include "amph_error.h"
#include "amph_export.h"
#include "amph_spec.h"
#include "amph_channels.h"
#include "amph_metrics.h"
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
    double fy_added; ///< added-mass force, eq 22 times L_p (0 unless water.added_mass)
    double fx, fy;   ///< totals: fx = fx_drag + fx_lift + fx_rad + fx_drift + fx_added, fy = fy_buoy + fy_drag + fy_rad + fy_added
    double px, py;   ///< point of application, m
    double y_low;    ///< m, height of the foot's lowest point above the waterline
    double vx, vy;   ///< m/s, velocity of the application point
    /* on the ground */
    double contact;  ///< amph_contact_state: 0 flight, 1 stick, 2 slip (a double, as a trace's channel)
    double slide;    ///< m/s, the foot's sliding speed along the ground where it touches (0 off it)
    double wet;      ///< 1 while the foot is wet (in the water, or less than its dry time out of it)
    double ground_n; ///< N, the ground's push on the foot normal to it (foam contact; 0 off the ground)
    double ground_t; ///< N, its push along the ground, forward positive: the friction (foam contact)
    /* in the shallows */
    double in_water; ///< 1 while its lowest point is under the waterline where the ground is below it
    double gap;      ///< m, its least height over the bottom where that is under its width (else +inf)
    double bottom_factor; ///< the near-bottom law's factor on its vertical drag and added mass (1: deep water)
    /* the potential model's radiation (0 under the other models) */
    double fx_rad, fy_rad; ///< N, the radiated waves' damping, against the foot's oscillation at its leg's end
    double fx_drift;       ///< N, the mean push of the waves it radiates, (rho g L_p / 4)(A_back^2 - A_fwd^2)
    double fx_added;       ///< N, the added mass's horizontal force (fy_added: its vertical one)
} amph_foot_forces;

/// A foot's contact with the ground.
typedef enum amph_contact_state {
    AMPH_CONTACT_FLIGHT = 0, ///< off the ground
    AMPH_CONTACT_STICK = 1,  ///< on it, sliding slower than AMPH_STICK_SPEED
    AMPH_CONTACT_SLIP = 2,   ///< on it, sliding
} amph_contact_state;

/// m/s: a foot on the ground sliding slower than this sticks.
#define AMPH_STICK_SPEED 1e-3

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
    double tether_fx;      ///< N, the tether's horizontal pull on the robot (0 when tether.on is 0)
} amph_state;

/// Which foot.
enum { AMPH_FRONT = 0, AMPH_HIND = 1 };

/// Creates one world from a compiled model; the robot starts at rest at its
/// static equilibrium in the water. Thread-safe. Returns NULL on error.
AMPH_API amph_sim *amph_sim_create(const amph_model *cm, amph_err *err);
/// Frees the world. NULL is accepted.
AMPH_API void amph_sim_destroy(amph_sim *s);

/// Runs Box2D's one-time lazy set-up (its contact registry) if it has not
/// run yet. amph_sim_create calls it; calling it again does nothing.
AMPH_API void amph_sim_global_init(void);

/// Advances one step of the world's own model's sim.dt, reading that model
/// and nothing else (amph_sim_model; as MuJoCo's mj_step reads its mjModel):
/// to change what may change between steps, hand a new model of the same
/// build to amph_sim_update first. Never allocates. Fails (negative) when
/// the state stops being finite or leaves the scene.
AMPH_API int amph_sim_step(amph_sim *s, amph_err *err);

/// The compiled model the world steps under: the one it was built from, or
/// the last one handed to amph_sim_update.
AMPH_API const amph_model *amph_sim_model(const amph_sim *s);

/// Makes cm the world's model, whole, between two steps. cm must be of the
/// world's build (the same build key: every row that shapes the world equal,
/// so what differs is what the parameter table says may change between
/// steps); a model of another build is refused. 0 or negative.
AMPH_API int amph_sim_update(amph_sim *s, const amph_model *cm, amph_err *err);

/// Reads the state after the last step.
AMPH_API void amph_sim_state(const amph_sim *s, amph_state *out);
/// Simulated time, s.
AMPH_API double amph_sim_time(const amph_sim *s);
/// World position of the eccentric mass, m.
AMPH_API void amph_sim_eccentric(const amph_sim *s, double *x, double *y);

/// For benchmarks: the Box2D world (bridge handle, a private header) inside
/// a sim, so that a bare Box2D step of the very same bodies and joints can be
/// timed beside amph_sim_step.
AMPH_API struct amph_bw *amph_sim_bridge(amph_sim *s);
/// For benchmarks: when on, each step also times its own Box2D step (wall
/// clock); amph_sim_box2d_seconds() returns the total since it was turned on.
AMPH_API void amph_sim_profile(amph_sim *s, int on);
/// Seconds spent inside Box2D's step since amph_sim_profile(s, 1).
AMPH_API double amph_sim_box2d_seconds(const amph_sim *s);


/* ---------------------------------------------------------------- trace */

/// A growable list of every sample of a run, reserved before stepping: one
/// sample (80 bytes) a step, for tests and programs that want them all. The
/// console measures with a meter instead (amph_metrics.h), whose memory
/// does not grow with the run.
typedef struct amph_trace {
    amph_sample *s;
    size_t n, cap;
} amph_trace;

/// The sample (amph_metrics.h) of the state after the last step.
AMPH_API void amph_sim_sample(const amph_sim *s, amph_sample *out);

/// Makes room for at least n more samples. 0 or negative (out of memory).
AMPH_API int amph_trace_reserve(amph_trace *tr, size_t more, amph_err *err);
/// Empties the trace (keeps its memory).
AMPH_API void amph_trace_clear(amph_trace *tr);
/// Frees the trace's memory.
AMPH_API void amph_trace_free(amph_trace *tr);

/// Steps for `seconds` of simulated time (rounded to whole steps), appending
/// one sample per step to tr when tr is not NULL (its memory is reserved
/// first, so the loop itself does not allocate). An empty trace first gets a
/// sample of the starting state, so it holds steps + 1 samples.
AMPH_API int amph_sim_run(amph_sim *s, double seconds, amph_trace *tr, amph_err *err);

/// Called after every step of amph_sim_run_observed; a negative return stops
/// the run with that error.
typedef int (*amph_step_fn)(void *ctx, const amph_sim *s, amph_err *err);

/// amph_sim_run, calling `observe(ctx, s, err)` after each step (to film it).
AMPH_API int amph_sim_run_observed(amph_sim *s, double seconds, amph_trace *tr,
                                   amph_step_fn observe, void *ctx, amph_err *err);

/* ---------------------------------------------------------------- sampling */

/// Called with each row a sampler gives: the state a + u (b - a), u in
/// (0, 1] (u = 1: b itself). A negative return stops the sampling.
typedef int (*amph_row_fn)(void *ctx, const amph_state *a, const amph_state *b, double u, amph_err *err);

/// The rows of a trace: the first state it is given, then, at rate Hz, the
/// states at exact times on a grid from it (t0 + k / rate), each
/// interpolated between the two steps around it; at rate 0, every state.
typedef struct amph_sampler {
    double rate;      ///< Hz; 0: every step
    double t_origin;  ///< s, time of the first row
    long k_next;      ///< the next grid index
    int have_prev;    ///< 0: the next state is a first row
    amph_state prev;  ///< the last state given
} amph_sampler;

/// Starts a sampler at rate Hz (0: every step).
AMPH_API void amph_sampler_begin(amph_sampler *g, double rate);
/// Gives the sampler the state after a step (or a first state), calling
/// row() for each row due up to it. 0, or row()'s negative return.
AMPH_API int amph_sampler_add(amph_sampler *g, const amph_state *st, amph_row_fn row, void *ctx, amph_err *err);
/* ---------------------------------------------------------------- experiments */

/// Runs one experiment point in a fresh world: settle, then measure, and fills
/// out (amph_metrics.h). Thread-safe.
AMPH_API int amph_experiment_point(const amph_model *cm, double settle, double measure,
                                   amph_metrics *out, amph_err *err);

/// The same in the world s as it is (a continuation): cm becomes its model
/// (amph_sim_update: of its build), then settle and measure from where it
/// stands. 0 or negative.
AMPH_API int amph_experiment_continue(amph_sim *s, const amph_model *cm, double settle, double measure,
                                      amph_metrics *out, amph_err *err);

/* ---------------------------------------------------------------- scene */

/// A frame between two steps: out = a + u (b - a) for every point, disc,
/// arrow, foot (place, box, velocity), time and speed (0 <= u <= 1); trails
/// and chart come from b. Shapes
/// that differ in count between a and b come from b. out may alias b.
AMPH_API void amph_scene_lerp(const amph_scene *a, const amph_scene *b, double u, amph_scene *out);

/// Samples kept for trails and the strip chart (newest last): one a step,
/// but never closer than AMPH_HISTORY_SPACING in simulated time, so that
/// what the ring holds is bounded by time, not by steps: 16384 samples of
/// at least 0.5 ms are 8.2 s, the longest trail (render.trail 8 s) at any
/// sim.dt.
#define AMPH_HISTORY_LEN 16384
/// s, the least simulated time between two kept samples (a step shorter
/// than this replaces the newest sample instead of adding one).
#define AMPH_HISTORY_SPACING 5e-4

/// What a frame shows of the past: each foot's path and horizontal force.
/// Push once a step (amph_scene_history_push) while filming.
typedef struct amph_scene_history {
    size_t n;     ///< samples pushed so far (the ring holds the last AMPH_HISTORY_LEN)
    double t[AMPH_HISTORY_LEN];
    double foot_x[2][AMPH_HISTORY_LEN], foot_y[2][AMPH_HISTORY_LEN]; ///< m, middle of each flat face
    double fx[2][AMPH_HISTORY_LEN];                                  ///< N, horizontal water force
    double ground_n[2][AMPH_HISTORY_LEN], ground_t[2][AMPH_HISTORY_LEN]; ///< N, the ground's normal push and friction
    double com_x[AMPH_HISTORY_LEN];                                  ///< m
} amph_scene_history;

/// Forgets every sample.
AMPH_API void amph_scene_history_reset(amph_scene_history *h);
/// Appends the sim's current state.
AMPH_API void amph_scene_history_push(amph_scene_history *h, const amph_sim *s);

/// What to put in a frame.
typedef struct amph_scene_opts {
    int forces;          ///< 1: force arrows on each foot
    double trail_s;      ///< s of foot trail to draw (0: none)
    double speed_window; ///< s over which the HUD speed is averaged
    double focus_y;      ///< m, height of the point a following camera centres on
} amph_scene_opts;

/// Fills a frame from the sim (its own compiled model) and the history (h may
/// be NULL). Never allocates.
AMPH_API void amph_scene_fill(const amph_sim *s, const amph_scene_history *h, const amph_scene_opts *opts,
                              amph_scene *out);

#ifdef __cplusplus
}
#endif

#endif
