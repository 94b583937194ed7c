// SPDX-License-Identifier: MIT
// amphibox — the sim's state, shared by the files of the physics library that
// read it (amph_sim.c steps it, amph_scene.c draws it). Not a public header.
#ifndef AMPH_SIM_INTERNAL_H
#define AMPH_SIM_INTERNAL_H

#include "amph_bridge.h"
#include "amph_chain.h"
#include "amph_model.h"
#include "amph_ground.h"
#include "amph_hydro.h"
#include "amph_sim.h"

/* Visual and collision sizes that the paper does not give (m). */
static const double kMotorRadius = 0.004;
static const double kRotorRadius = 0.0025;


struct amph_sim {
    amph_bw *w;
    amph_model cm;      /* the compiled model the world was built from */
    int rigid;
    int top;               /* body holding the motor (the whole frame if rigid) */
    int foot_body[2];      /* body carrying each foot */
    double foot_dx[2];     /* x of each foot's flat face in its body's frame */
    double foot_dy;        /* y shift of the foot outline in its body's frame */
    int nbodies;           /* robot bodies: 1 rigid, 3 jointed (top first) */
    /* each foot's convex hull (body frame of its leg's end, counterclockwise,
       no three points on a line) and the hull point lowest at the last step:
       the lowest point is found by walking from there */
    int nhull[2], low_k[2];
    double hull_r[2]; /* m, the farthest hull point from its body's origin */
    /* each foot's collision shapes (none under the foam contact), and
       whether it is wet (in the water, or left it less than its dry time ago) */
    int foot_shape0[2], foot_nshapes[2];
    int wet[2];
    double in_water_t[2];  /* s, the last time the foot was in the water (-inf: never); wet dry_time after */
    double slide[2];       /* m/s, the foot's sliding speed on the ground (0: none; NAN: off the ground) */
    int contact[2];        /* amph_contact_state */
    double world_x0, world_x1; /* m, the ends of the terrain */
    double shore_x;        /* m, the shore line ahead of the start (NAN: none); amph_sample.crossed */
    int from_water;        /* 1: the run started afloat */
    /* foam contact: each hull edge's anchor */
    amph_ground_anchor anchor[2][AMPH_FOOT_MAX_PTS];
    int foam_touch[2], foam_slip[2], foam_near[2];
    /* the hull edges foot_foam looked at last (from edge foam_lo, foam_ne
       of them, round the hull): no anchor outside them is on */
    int foam_lo[2], foam_ne[2];
    double low_x[2];       /* m, x of each foot's lowest point at the last water step */
    int seg[2];            /* the terrain profile segment under each foot at the last look */
    double span[2][3];     /* m: a span of x round each foot and the ground's highest over it (water_on_foot) */
    double foot_torque[2]; /* N*m, the geometric water model's edge pressure about each foot's force point */
    double foam_slide[2];
    double hull[2][AMPH_FOOT_MAX_PTS][2];
    double t;
    /* the eccentric, integrated in double precision (see eccentric_step) */
    double theta, theta_dot;  /* rad, rad/s: angle and speed relative to the top body */
    double ctheta, stheta;    /* cos and sin of theta, turned with it each step */
    double top_angle, top_c, top_s; /* the top body's angle after the last step, its cos and sin */
    double u[2];              /* m/s: its velocity relative to the axis, world axes */
    double axis_v[2];         /* m/s: the axis's velocity before the last push */
    double body_w;            /* rad/s: the top body's angular velocity then */
    double rotor_inertia;     /* kg*m^2: its own inertia about its centre */
    double top_mass, top_inertia; /* kg, kg*m^2: the top body as Box2D has it (eccentric at the axis) */
    double motor_torque, motor_power;
    double vy_prev[2];
    /* the potential model's radiation (amph_sim.c, radiation_on_foot and
       added_mass_step): each foot's leg-end velocity (vx, vy, w) averaged
       over the last periods, its oscillation's complex amplitude at the
       coefficients' frequency (re, im), and the robot's rigid velocity
       (about its centre of mass: vx, vy, w) after the last step */
    double rad_mean[2][3], rad_amp[2][3][2];
    double rad_wet[2];        /* the share of its static wetted area each foot has now (at most 1) */
    double rad_leg[2][2];     /* m: each foot's leg end in the world at the last water step */
    double rad_cs[2][2];      /* the cos and sin of its body's angle then */
    double rad_phase_t, rad_phase_w, rad_co, rad_si; /* cos and sin of omega t, at t and omega */
    double am_q[2][3];        /* the water's momentum round each foot, about the robot's centre of mass */
    double am_p[2][3];        /* ... at its leg end, world axes */
    int am_have;
    amph_hydro_table table[2]; /* each foot's deep-water buoyancy and drag (potential model) */
    amph_foot_forces foot[2];
    double work;           /* J, the motor's work since the start */
    double tether_fx;      /* N, the tether's pull in the last step */
    int tether_held;       /* 1: the tether holds the frame at tether_x0 */
    double tether_x0;      /* m, where (the frame's centre of mass when it came on) */
    double com_y0;         /* m, the robot's centre of mass height at the start */
    int pool_check;        /* 1: stop at the ends of the pool the robot starts in */
    double pool_x0, pool_x1;      /* m, its ends */
    double reach;          /* m, how far the feet reach from the axis */
    /* the legged robot's bodies (top, front leg, hind leg) while the
       chain steps them (chain_on: through one step's sub-steps) */
    amph_chain chain;
    int chain_on;
    int profile;           /* time the Box2D step (benchmarks) */
    double box2d_s;
};

#endif
