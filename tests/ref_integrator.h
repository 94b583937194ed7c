// SPDX-License-Identifier: MIT
// An independent reference for the rigid robot on water: the same physics as
// the README's model section, written again in plain C doubles with no Box2D
// and no code of the sim (it reads only the compiled model's numbers), and
// integrated with classical Runge-Kutta at a small step.
//
// Coordinates: x, y of the motor axis A (the body frame's origin), the body
// angle phi and the eccentric's absolute angle psi. The frame (beam, motor,
// feet: m_body, centre c_b in the body frame, inertia I_body about it) and
// the eccentric (a disc of m_p at r_p from A, radius REF_ECC_RADIUS) make a
// 4 x 4 mass matrix from the kinetic energy; gravity, the water forces of
// eqs 38-45 on each foot (at the centroid of the submerged part of the
// equivalent cuboid, with the velocity of that point) and the motor torque
// (+ on the eccentric, - on the frame) are the generalized forces. In speed
// mode the motor torque is the Lagrange multiplier that holds
// psi' - phi' = omega; in torque mode it is given.
#ifndef AMPH_REF_INTEGRATOR_H
#define AMPH_REF_INTEGRATOR_H

#include "amph_model.h"

/// The eccentric's own radius as a disc, m (its own inertia m r^2 / 2).
#define REF_ECC_RADIUS 0.0025

/// What a reference run measured over its window (whole turns at the end).
typedef struct ref_result {
    double speed;      ///< m/s, mean forward speed of the centre of mass
    double speed_bl;   ///< body lengths per second
    double pitch_min, pitch_max; ///< deg
    double omega_mean; ///< rad/s, mean eccentric speed relative to the body
    double power;      ///< W, mean motor power
    int turns;         ///< whole turns in the window
} ref_result;

/// Runs settle + measure seconds at step dt from the static equilibrium,
/// motor started at t = 0 as the sim starts it (an internal impulse that
/// keeps the robot's momentum). Returns 0, or -1 for a model it does not
/// cover (added mass on, a robot that is not rigid) or a state that stops
/// being finite.
int ref_run(const amph_model *cm, double settle, double measure, double dt, ref_result *out);

/// The benchmark's floor: the same robot in the same water, speed mode
/// only, stepped by semi-implicit Euler at dt with one sine and cosine of
/// each angle a step and no engine; what a step costs with nothing but the
/// physics. Its figures as ref_run's (power not measured: 0); *wall (when
/// not NULL) the seconds its stepping loop took. -1 in torque mode.
int ref_floor_run(const amph_model *cm, double settle, double measure, double dt, ref_result *out,
                  double *wall);

#endif
