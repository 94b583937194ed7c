// SPDX-License-Identifier: MIT
// Reproduction of the paper's Section 4 and Figure 9 with the `paper` water
// model: where the speed peaks, how much the robot pitches, and that the
// default time step is converged.
#include <math.h>
#include <stdio.h>

#include "amph_sim.h"
#include "compiled.h"
#include "ensure.h"
#include "ref_integrator.h"

static int point(double omega, double dt, amph_metrics *r) {
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = omega;
    m.dt = dt;
    amph_err e;
    int rc = experiment(&m, 15.0, 15.0, r, &e);
    if (rc < 0) fprintf(stderr, "omega %g: %s\n", omega, e.msg);
    return rc;
}

AMPH_TEST(paper, figure9_peak) {
    /* The demo's sweep (10-50 rad/s by 0.5, settle 15 s, measure 15 s): the
       global maximum lies between 32 and 36 rad/s (paper: resonance at
       33-35 rad/s; linear heave 34.2 rad/s; this model's own heave 36.0 and
       pitch 31.8 rad/s). */
    double best = -INFINITY, at = 0.0;
    for (int i = 0; i <= 80; i++) {
        double w = 10.0 + 0.5 * i;
        amph_metrics r;
        ENSURE(point(w, 1e-3, &r) == 0);
        if (r.speed > best) {
            best = r.speed;
            at = w;
        }
    }
    printf("figure 9 peak: %.1f rad/s, %.4f m/s (%.3f BL/s)\n", at, best, best / 0.085);
    ENSURE_RANGE(at, 32.0, 36.0);
    /* and how high: the independent reference integrator's speed there
       (measured at 34.5 rad/s: 0.0425 m/s, 0.500 BL/s, against 0.0425) */
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = at;
    amph_model cm;
    amph_err e;
    ref_result ref;
    ENSURE(amph_compile(&m, &cm, &e) == 0 && ref_run(&cm, 15.0, 15.0, 2.5e-4, &ref) == 0);
    ENSURE_NEAR(best, ref.speed, 0.02 * ref.speed);
}

AMPH_TEST(paper, pitch_at_24) {
    /* Paper, Figure 6: about +-2.5 deg at 24 rad/s. */
    amph_metrics r;
    ENSURE(point(24.0, 1e-3, &r) == 0);
    printf("24 rad/s: pitch %.2f .. %.2f deg, amplitude %.2f deg, phase_fy %.1f deg\n", r.pitch_min, r.pitch_max,
           r.pitch_amp, r.phase_fy);
    /* measured 3.36 deg with the forces on the leg lines; the reference
       integrator gives 3.41 (reference.pitch_at_24) */
    ENSURE_RANGE(r.pitch_amp, 3.20, 3.55);
}

AMPH_TEST(paper, time_step_converged) {
    /* Default sim.dt 1 ms, Box2D 8 velocity and 3 position iterations:
       halving the step changes the speed at 34 rad/s by less than 2 %. */
    amph_metrics a, b;
    ENSURE(point(34.0, 1e-3, &a) == 0);
    ENSURE(point(34.0, 0.5e-3, &b) == 0);
    printf("34 rad/s: %.5f m/s at 1 ms, %.5f m/s at 0.5 ms\n", a.speed, b.speed);
    ENSURE(a.speed > 0.0);
    /* measured: 0.4 % */
    ENSURE_SMALL((a.speed - b.speed) / b.speed, 0.01);
}
