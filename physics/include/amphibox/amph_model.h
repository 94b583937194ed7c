// SPDX-License-Identifier: MIT
// amphibox — the compiled model: what building and stepping a world use, and
// all they use. The parameter table (amph_spec.h) is the editable spec; the
// compile step turns it into this const struct, as MuJoCo's mj_compile turns
// an mjSpec into an mjModel: derived geometry, each foot's outline and mass
// properties, its water coefficients, the terrain, and the options that may
// change between steps. A world remembers the build key of the compiled
// model it was built from and refuses a step under one of another build.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_MODEL_H
#define AMPH_MODEL_H

#include <stdint.h>

#include "amph_error.h"
#include "amph_export.h"
#include "amph_hydro.h"
#include "amph_spec.h"
#include "amph_robot.h"
#include "amph_terrain.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Scene layout of the default pool, m: it runs from this far behind the
/// start to world.pool_length ahead of it, with banks of flat ground
/// world.bank long on both sides and a slab under everything.
#define AMPH_POOL_BEHIND 2.0
#define AMPH_POOL_SLAB 0.05

/// Physics options: may change between two steps of one world.
typedef struct amph_option {
    double dt;       ///< s, time step
    int vel_iters;   ///< Box2D velocity iterations
    int pos_iters;   ///< Box2D position iterations
    int hinges;      ///< amph_hinge_solver
    int ground_substeps; ///< sub-steps a step while a foot is near the ground (foam contact)
    double g;        ///< m/s^2, gravitational acceleration (down)
    double settle;   ///< s, skipped at the start of a run by the metrics
} amph_option;

/// The motor: may change between two steps (omega0 and the starting angle
/// act when the world is built).
typedef struct amph_motor {
    int mode;        ///< amph_motor_mode
    double omega;    ///< rad/s, speed mode
    double torque;   ///< N*m, torque mode
    double omega0;   ///< rad/s, initial relative speed in torque mode (build)
    double angle0;   ///< rad, initial eccentric angle (build)
} amph_motor;

/// The water on one foot: which model, its coefficients, its added mass.
typedef struct amph_water {
    int model;                 ///< amph_water_model
    int force_point;           ///< amph_force_point (paper model)
    int buoyancy;              ///< amph_buoyancy (paper model)
    double reach[2];           ///< m, farthest point of each foot's outline from its leg's end (bottom_y on the leg line)
    double width[2];           ///< m, each foot's extent along x: the near-bottom law's width
    int added_mass;            ///< 1: apply m_add[i] against each foot's vertical acceleration
    amph_hydro_coef foot[2];   ///< front [0] and hind [1]
    double m_add[2];           ///< kg, eq 22 times L_p, per foot
    /* the potential model (amph_hydro_radiation, at each foot's static
       draft, times rho L_p): modes surge, heave, pitch about the leg's end */
    double omega;              ///< rad/s, the frequency of the coefficients (0: not the potential model)
    double rad_draft[2];       ///< m, each foot's static draft under its own outline's buoyancy
    double rad_area[2];        ///< m^2, its part under water there
    double rad_leg_y;          ///< m, the pitch axis (the leg's end) in the outline's frame (x = 0)
    double rad_a[2][3][3];     ///< added mass: kg, kg*m, kg*m^2
    double rad_b[2][3][3];     ///< wave damping: N*s/m, N*s, N*m*s
    double rad_wave[2][3][2][2]; ///< far waves per unit velocity, m (amph_radiation.wave, per metre of L_p)
} amph_water;

/// The tether: a horizontal spring and damper on the robot's frame, between
/// two steps of one world. It holds the frame's centre of mass where it was
/// at the step the tether came on.
typedef struct amph_tether {
    int on;
    double k;   ///< N/m, m_tot tether.omega^2
    double c;   ///< N*s/m, 2 tether.zeta m_tot tether.omega
} amph_tether;

/// The robot's frame as Box2D builds it.
typedef struct amph_frame {
    int rigid;          ///< 1: one rigid body; 0: legs hinged to the top on springs k_theta
    double k_theta;     ///< N*m/rad, leg-spine stiffness (rigid 0)
    double c_theta;     ///< N*m*s/rad, leg-spine damping (rigid 0)
    double L_h, L_v;    ///< m, spine and leg length
    double beam_a;      ///< m, beam thickness in the plane
} amph_frame;

/// How the feet hold on the ground: may change between two steps (the dry
/// friction acts when the world is built).
typedef struct amph_grip {
    double friction[2];     ///< -, each foot dry (front [0], hind [1])
    double wet_friction[2]; ///< -, each foot wet
    double dry_time[2];     ///< s, how long a foot stays wet after leaving the water
    int contact;            ///< amph_ground_contact (build)
    double k;               ///< N/m^3, foam: pressure per metre of depth
    double damping;         ///< s, foam: rate term over depth term
    double presliding;      ///< m, foam: contact travel at which friction is all used
} amph_grip;

/// Everything a world is built and stepped from. Plain data: copy it freely.
typedef struct amph_model {
    uint64_t build_key;     ///< hash of every parameter that shapes the world
    amph_option opt;
    amph_motor motor;
    amph_frame frame;
    amph_robot_geom geom;   ///< masses, inertias and the two feet
    amph_water water;
    amph_tether tether;
    amph_grip grip;
    amph_terrain terrain;
    int start;              ///< amph_start: afloat or standing on the ground
    double x0;              ///< m, where along the terrain the robot starts
    double draft;           ///< m, static draft of each foot (paper's water model)
} amph_model;

/// Checks the spec (amph_spec_check) and compiles it into out.
AMPH_API int amph_compile(const amph_spec *spec, amph_model *out, amph_err *err);

/// 1 when a and b simulate the same thing: equal in every part a world
/// built or stepped from them reads, where parts that the mode in force
/// leaves unused (the torque in speed mode, the speed in torque mode, the
/// leg joints of a rigid robot, added mass when it is off, the metrics'
/// settle time) do not count.
AMPH_API int amph_model_same_simulation(const amph_model *a, const amph_model *b);

/// The build key of a spec: an FNV-1a hash of the values of every parameter
/// whose table row says it rebuilds the world.
AMPH_API uint64_t amph_build_key(const amph_spec *spec);

#ifdef __cplusplus
}
#endif

#endif
