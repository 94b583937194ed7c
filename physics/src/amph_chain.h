// SPDX-License-Identifier: MIT
// amphibox — a few rigid bodies joined by hinges, stepped in double
// precision without Box2D: the legged robot between Box2D's contacts (the
// sim steps it so while no Box2D contact is to be solved, as on the foam
// ground, where the feet's contact is amphibox's own). The scheme is Box2D's
// (b2Island::Solve): the velocities from the forces, the hinges' velocity
// constraints, the positions from the velocities, the hinges' position
// error taken out; but each constraint set is solved exactly, all hinges at
// once, where Box2D iterates (sim.vel_iters, sim.pos_iters). Pure functions
// over a plain struct; not a public header.
#ifndef AMPH_CHAIN_H
#define AMPH_CHAIN_H

#define AMPH_CHAIN_MAX_BODIES 4
#define AMPH_CHAIN_MAX_HINGES 3
enum { kMaxRows = 2 * AMPH_CHAIN_MAX_HINGES };

/// One body. SI, world axes.
typedef struct amph_chain_body {
    double m, I;          ///< kg; kg*m^2 about its centre of mass
    double lx, ly;        ///< m: its centre of mass in its own frame (from its origin)
    double x, y;          ///< m: its centre of mass
    double a, c, s;       ///< rad: its angle, and that angle's cos and sin
    double vx, vy, w;     ///< m/s at the centre of mass; rad/s
    double fx, fy, t;     ///< N; N*m about the centre of mass: the forces for the next step
    double im, iI;        ///< 1/m, 1/I (amph_chain_prepare)
} amph_chain_body;

/// A hinge (a pin free to turn) between bodies a and b.
typedef struct amph_chain_hinge {
    int a, b;
    double pa[2], pb[2];  ///< m: the pin in each body's frame, from its centre of mass
} amph_chain_hinge;

typedef struct amph_chain {
    int nb, nh;
    amph_chain_body b[AMPH_CHAIN_MAX_BODIES];
    amph_chain_hinge h[AMPH_CHAIN_MAX_HINGES];
    /* amph_chain_prepare: the hinge ends each body carries (hinge j's a
       end as 2 j, its b end as 2 j + 1) */
    int nend[AMPH_CHAIN_MAX_BODIES], end[AMPH_CHAIN_MAX_BODIES][2 * AMPH_CHAIN_MAX_HINGES];
    /* the hinges' effective mass at the last step, factored */
    double K[kMaxRows][kMaxRows];
    int factored;
} amph_chain;

/// Readies a chain whose masses, inertias and hinges are set: 0, or -1 when
/// a body has no mass or no inertia, or a hinge names no body of it.
int amph_chain_prepare(amph_chain *ch);

/// Adds a force (N) at a world point (m) on body k for the next step.
static inline void amph_chain_force(amph_chain *ch, int k, double fx, double fy, double px, double py) {
    amph_chain_body *b = &ch->b[k];
    b->fx += fx;
    b->fy += fy;
    b->t += (px - b->x) * fy - (py - b->y) * fx;
}

/// Adds a torque (N*m) on body k for the next step.
static inline void amph_chain_torque(amph_chain *ch, int k, double t) { ch->b[k].t += t; }

/// Advances the chain by h seconds under gravity (gx, gy), m/s^2, and the
/// forces added since the last step (then cleared). 0, or -1 when the
/// hinges' equations are singular (bodies whose hinges hold them in a
/// position they cannot leave).
int amph_chain_step(amph_chain *ch, double gx, double gy, double h);

/// Takes the hinges' position error out, all at once: one Newton step with
/// the effective mass of the last step (what is left is of the order of the
/// error times the turn since). A step leaves the ends apart by about
/// (w h)^2 times the pin's arm; one correction after a few steps keeps them
/// together (Box2D corrects after each step).
void amph_chain_correct(amph_chain *ch);

/// The largest distance (m) between the two ends of a hinge.
double amph_chain_hinge_error(const amph_chain *ch);

#endif
