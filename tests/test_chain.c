// SPDX-License-Identifier: MIT
// The chain stepper (physics/src/amph_chain.c) on its own: momentum and the
// hinges kept by a free chain, a pendulum's period against its closed form,
// and Box2D's own solution of the same chain; then in the sim: the legged
// robot with the chain against the same robot with Box2D's iterations.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "amph_bridge.h"
#include "amph_chain.h"
#include "compiled.h"
#include "ensure.h"

/* A top body and two legs hanging from its ends, as the robot's (masses
   and sizes of its order, SI). */
static void robot_like(amph_chain *ch) {
    memset(ch, 0, sizeof *ch);
    ch->nb = 3;
    ch->nh = 2;
    ch->b[0] = (amph_chain_body){.m = 8e-3, .I = 4e-6, .c = 1.0};
    for (int i = 0; i < 2; i++) {
        const double side = i == 0 ? 1.0 : -1.0;
        /* the leg's centre of mass 40 mm under its hinge at x = +-30 mm */
        ch->b[1 + i] = (amph_chain_body){.m = 2e-3, .I = 1.2e-6, .lx = 0.0, .ly = -0.04, .x = side * 0.03,
                                         .y = -0.04, .c = 1.0};
        ch->h[i] = (amph_chain_hinge){.a = 0, .b = 1 + i, .pa = {side * 0.03, 0.0}, .pb = {0.0, 0.04}};
    }
}

static void momenta(const amph_chain *ch, double *px, double *py, double *L) {
    *px = *py = *L = 0.0;
    for (int k = 0; k < ch->nb; k++) {
        const amph_chain_body *B = &ch->b[k];
        *px += B->m * B->vx;
        *py += B->m * B->vy;
        *L += B->m * (B->x * B->vy - B->y * B->vx) + B->I * B->w;
    }
}

AMPH_TEST(chain, a_free_chain_keeps_its_momentum_and_its_hinges) {
    amph_chain ch;
    robot_like(&ch);
    ENSURE(amph_chain_prepare(&ch) == 0);
    /* flung: the top moving and spinning, the legs swinging each its way */
    ch.b[0].vx = 0.3, ch.b[0].vy = -0.1, ch.b[0].w = 4.0;
    ch.b[1].w = 30.0, ch.b[2].w = -20.0;
    /* the legs' velocities as the hinges let them start (one step's worth
       of impulses makes them so) */
    ENSURE(amph_chain_step(&ch, 0.0, 0.0, 0.0) == 0);
    double px0, py0, L0, px, py, L, worst = 0.0;
    momenta(&ch, &px0, &py0, &L0);
    for (int k = 0; k < 20000; k++) {
        ENSURE(amph_chain_step(&ch, 0.0, 0.0, 1e-4) == 0);
        if (k % 8 == 7) amph_chain_correct(&ch);
        worst = fmax(worst, amph_chain_hinge_error(&ch));
    }
    momenta(&ch, &px, &py, &L);
    fprintf(stderr, "  2 s: momentum %.3g %.3g kg*m/s off, angular %.3g of %.3g; hinges at most %.3g m apart\n",
            px - px0, py - py0, L - L0, L0, worst);
    /* the hinges' impulses are internal: only rounding moves the momentum
       (1e-16 a step on 1e-3 kg*m/s). The angular momentum moves as the
       corrections move the bodies (by the gap, 2e-7 m, against momenta of
       6e-4 kg*m/s: 1e-10 a correction, 2500 corrections): Box2D's position
       iterations do the same */
    ENSURE(fabs(px - px0) < 1e-15 && fabs(py - py0) < 1e-15);
    ENSURE(fabs(L - L0) < 0.01 * fabs(L0));
    /* between corrections the pins part as each runs along its chord, not
       its arc: at most the arm (0.04 m) times (w h)^2 / 2 (w 30 rad/s) a
       step, 8 steps: 1.4e-6 m */
    ENSURE(worst < 1.4e-6);
}

AMPH_TEST(chain, a_pendulum_swings_at_its_period) {
    /* a leg hung from a body a million times heavier, held up against
       gravity: T = 2 pi sqrt(I_pivot / (m g d)) at small amplitude (0.01
       rad: the amplitude's own correction, theta0^2 / 16, is 6e-6) */
    amph_chain ch;
    memset(&ch, 0, sizeof ch);
    ch.nb = 2;
    ch.nh = 1;
    const double M = 1e3, m = 2e-3, I = 1.2e-6, d = 0.04, g = 9.81, a0 = 0.01;
    ch.b[0] = (amph_chain_body){.m = M, .I = M, .c = 1.0};
    ch.b[1] = (amph_chain_body){.m = m, .I = I, .ly = -d, .x = d * sin(a0), .y = -d * cos(a0), .a = a0,
                                .c = cos(a0), .s = sin(a0)};
    ch.h[0] = (amph_chain_hinge){.a = 0, .b = 1, .pa = {0.0, 0.0}, .pb = {0.0, d}};
    ENSURE(amph_chain_prepare(&ch) == 0);
    const double T = 2.0 * M_PI * sqrt((I + m * d * d) / (m * g * d)), h = 1e-5;
    /* the times the angle crosses zero going down, by linear interpolation */
    double last = ch.b[1].a, t = 0.0, first = -1.0, latest = -1.0;
    int crossings = 0;
    while (t < 10.0 * T) {
        amph_chain_force(&ch, 0, 0.0, M * g, ch.b[0].x, ch.b[0].y);
        ENSURE(amph_chain_step(&ch, 0.0, -g, h) == 0);
        amph_chain_correct(&ch);
        t += h;
        const double a = ch.b[1].a;
        if (last > 0.0 && a <= 0.0) {
            const double tc = t - h * a / (a - last);
            if (crossings == 0) first = tc;
            latest = tc;
            crossings++;
        }
        last = a;
    }
    const double period = (latest - first) / (crossings - 1);
    fprintf(stderr, "  period %.6f s against %.6f s (%+.4f %%), %d crossings\n", period, T, 100.0 * (period / T - 1.0),
            crossings);
    ENSURE(crossings >= 9);
    /* symplectic Euler's period error at w h = 2e-3 is (w h)^2 / 24 */
    ENSURE_NEAR(period, T, 1e-4 * T);
}

AMPH_TEST(chain, it_moves_as_box2d_moves_the_same_bodies) {
    /* the flung chain of the first test, no gravity, 0.2 s at 0.125 ms: the
       chain against Box2D with iterations enough to converge (its float
       positions, 1 unit = 1 cm, hold about 1e-8 m at these sizes) */
    amph_chain ch;
    robot_like(&ch);
    ENSURE(amph_chain_prepare(&ch) == 0);
    amph_bw *w = amph_bw_create(0.0, 0.0);
    ENSURE(w != NULL);
    int body[3];
    for (int k = 0; k < 3; k++) {
        const amph_chain_body *B = &ch.b[k];
        body[k] = amph_bw_add_body(w, B->x - B->lx, B->y - B->ly, 0.0, B->m, B->lx, B->ly, B->I);
        ENSURE(body[k] >= 0);
    }
    for (int i = 0; i < 2; i++) ENSURE(amph_bw_add_hinge(w, body[0], body[1 + i], ch.b[1 + i].x, 0.0) >= 0);
    const double v[3][3] = {{0.3, -0.1, 4.0}, {0.0, 0.0, 30.0}, {0.0, 0.0, -20.0}};
    for (int k = 0; k < 3; k++) {
        ch.b[k].vx = v[k][0], ch.b[k].vy = v[k][1], ch.b[k].w = v[k][2];
        /* Box2D's velocity is the centre of mass's too */
        amph_bw_set_velocity(w, body[k], v[k][0], v[k][1], v[k][2]);
    }
    const double h = 1.25e-4;
    double worst = 0.0;
    for (int s = 0; s < 1600; s++) {
        ENSURE(amph_chain_step(&ch, 0.0, 0.0, h) == 0);
        amph_chain_correct(&ch);
        amph_bw_step(w, h, 100, 50);
        for (int k = 0; k < 3; k++) {
            amph_body_state b;
            amph_bw_body(w, body[k], &b);
            worst = fmax(worst, hypot(b.cx - ch.b[k].x, b.cy - ch.b[k].y));
        }
    }
    fprintf(stderr, "  0.2 s: the chain's centres of mass within %.3g m of Box2D's\n", worst);
    amph_bw_destroy(w);
    /* the two integrate the same equations in the same scheme, Box2D in
       floats: its positions (within 0.1 m of its origin: 10 units, an ulp
       5e-9 m) round once a step, 1600 steps */
    ENSURE(worst < 8e-6);
}
