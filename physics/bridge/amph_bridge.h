// SPDX-License-Identifier: MIT
// amphibox — the narrow C API over Box2D 2.4.1 (the only file that includes
// Box2D is amph_bridge.cpp). Every value crossing this API is SI (m, kg, s, N,
// rad); the bridge scales to Box2D's units at its border (see AMPH_B2_*).
// Moving to Box2D 3 replaces amph_bridge.cpp only.
//
// Error contract: creation functions return an index >= 0 (of a body, a
// shape or a joint, each counted from 0 in its world), or a negative value
// when the arguments are out of bounds (a body index the world does not hold,
// too few or too many vertices) or Box2D refuses. A private header: only the
// physics library and its tests include it.
#ifndef AMPH_BRIDGE_H
#define AMPH_BRIDGE_H

#ifdef __cplusplus
extern "C" {
#endif

/// Box2D length units per metre. Box2D 2.4.1's tolerances are compiled for
/// metre-sized objects (linear slop 5 mm); at 1 unit = 1 cm the slop is
/// 0.05 mm and b2_maxTranslation (2 units a step) allows 20 m/s at 1 ms.
#define AMPH_B2_LENGTH 100.0
/// Box2D mass units per kilogram (1 unit = 1 g keeps the robot's masses near 1).
#define AMPH_B2_MASS 1000.0

/// A Box2D world with its bodies and joints, by index.
typedef struct amph_bw amph_bw;

/// Pose and velocity of one body, SI, world axes.
typedef struct amph_body_state {
    double x, y, angle;  ///< m, m, rad: the body origin
    double cx, cy;       ///< m, its centre of mass
    double vx, vy, w;    ///< m/s at the centre of mass; rad/s
} amph_body_state;

/// Creates a world with gravity (m/s^2); sleeping is off. NULL on failure.
amph_bw *amph_bw_create(double gx, double gy);
/// Destroys the world. NULL is accepted.
void amph_bw_destroy(amph_bw *w);
/// Sets gravity, m/s^2.
void amph_bw_set_gravity(amph_bw *w, double gx, double gy);

/// Adds a static body at the world origin (shapes in world metres). Returns
/// its body index.
int amph_bw_add_static_body(amph_bw *w);
/// Adds a static axis-aligned box (centre, half extents, m). Returns its body index.
int amph_bw_add_static_box(amph_bw *w, double cx, double cy, double hw, double hh, double friction);
/// Adds a dynamic body with its origin at (x, y), angle a (rad), and the given
/// mass (kg), centre of mass (body frame, m) and inertia about it (kg*m^2).
int amph_bw_add_body(amph_bw *w, double x, double y, double a, double mass, double cx, double cy, double I);
/// Adds a convex polygon (3 <= n <= 8 points, body frame, m,
/// counterclockwise) for collision only (mass comes from amph_bw_add_body).
/// Refused (negative) when Box2D could not make it: fewer than three points
/// more than half its linear slop (0.025 mm) apart, or all on one line.
/// group < 0: never collides with shapes of the same group. Returns its shape
/// index.
int amph_bw_add_polygon(amph_bw *w, int body, const double (*pts)[2], int n, double friction, int group);
/// Adds a circle for collision only (centre in body frame, radius > 0, m).
/// Returns its shape index.
int amph_bw_add_circle(amph_bw *w, int body, double cx, double cy, double r, double friction, int group);

/// Adds a hinge (a revolute joint, free to turn: no motor, no limit) at a
/// world point. Returns its joint index.
int amph_bw_add_hinge(amph_bw *w, int a, int b, double x, double y);

/// Sets a shape's Coulomb friction, and that of the contacts it has now
/// (Box2D mixes two shapes' as the square root of their product).
void amph_bw_set_friction(amph_bw *w, int shape, double friction);
/// 1 when the shape touches a static shape (the ground); *vt then gets the
/// largest speed, m/s, at which a point of contact slides along it.
int amph_bw_touching(const amph_bw *w, int shape, double *vt);

/// Applies a force (N) at a world point (m) for the next step.
void amph_bw_apply_force(amph_bw *w, int body, double fx, double fy, double px, double py);
/// Applies at once a linear impulse (N*s) at a world point (m) and an angular
/// impulse (N*m*s).
void amph_bw_apply_impulse(amph_bw *w, int body, double jx, double jy, double px, double py, double ang);
/// Applies a torque (N*m) for the next step.
void amph_bw_apply_torque(amph_bw *w, int body, double t);
/// Sets a body's velocity: linear at its centre of mass (m/s) and angular (rad/s).
void amph_bw_set_velocity(amph_bw *w, int body, double vx, double vy, double av);
/// Advances the world by dt seconds. Where there is nothing to solve (no
/// joints, no contacts, and no contact about to begin) the step is done
/// without Box2D's solver, in the same float operations, so that the world
/// after it is bit for bit the one b2World::Step leaves.
void amph_bw_step(amph_bw *w, double dt, int vel_iters, int pos_iters);
/// 0: every step is b2World::Step (benchmarks and the test of the free
/// step compare the two); 1, the default: the free step where it applies.
void amph_bw_set_free_steps(amph_bw *w, int on);
/// How many of the world's steps were free steps.
long amph_bw_free_step_count(const amph_bw *w);
/// Box2D's own profile of the last step (step + collide + solve + TOI, ms):
/// zero while the bridge's no-op b2Timer is in effect.
double amph_bw_profile_step_ms(const amph_bw *w);
/// Keeps Box2D's float coordinates small: when the focus body strays more than
/// `reach` metres from the float origin, the origin moves to it. Positions read
/// through this API stay in the original world frame.
void amph_bw_follow(amph_bw *w, int focus_body, double reach);

/// Puts a body at origin (x, y), angle a (m, rad), moving at (vx, vy) at
/// its centre of mass and turning at w (m/s, rad/s).
void amph_bw_set_body(amph_bw *w, int body, double x, double y, double a, double vx, double vy, double av);
/// Moves a body's centre of mass by (dx, dy) and turns it by da (m, rad),
/// a correction within a step far below Box2D's fattened boxes (a few
/// micrometres, where they hold 1 mm), and sets its velocity (as
/// amph_bw_set_body) without telling the broad phase: the next step does.
void amph_bw_nudge_body(amph_bw *w, int body, double dx, double dy, double da, double vx, double vy, double av);
/// Finds the contacts that bodies put by amph_bw_set_body begin, and which
/// of the world's contacts touch (what a step does first).
void amph_bw_update_contacts(amph_bw *w);
/// How many contacts the world has (pairs of shapes whose boxes overlap,
/// touching or not).
int amph_bw_contact_count(const amph_bw *w);
/// How many of them touch (Box2D would solve them).
int amph_bw_touching_count(const amph_bw *w);

/// Reads a body's state.
void amph_bw_body(const amph_bw *w, int body, amph_body_state *out);
/// World point of a body-frame point (m).
void amph_bw_world_point(const amph_bw *w, int body, double lx, double ly, double *x, double *y);
/// Velocity of a body at a world point (m/s).
void amph_bw_point_velocity(const amph_bw *w, int body, double px, double py, double *vx, double *vy);

/// Box2D's lazily built contact registry: build it on this thread now.
void amph_bw_global_init(void);

#ifdef __cplusplus
}
#endif

#endif
