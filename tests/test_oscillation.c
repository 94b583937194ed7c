// SPDX-License-Identifier: MIT
// Free oscillations: released from a small heave or pitch displacement with
// the motor still, the simulated robot oscillates at the frequencies `modes`
// prints for the simulated model (sim.heave, sim.pitch), with and without
// added mass. The frequency comes from the zero crossings of the motion
// about its mean.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "amph_bridge.h"
#include "amph_modes.h"
#include "amph_sim_internal.h"
#include "compiled.h"
#include "ensure.h"

/* Angular frequency (rad/s) of x[0..n) sampled every dt: pi per half period
   between the first and the last crossing of its mean. */
static double crossing_frequency(const double *x, int n, double dt) {
    double mean = 0.0;
    for (int i = 0; i < n; i++) mean += x[i] / n;
    double first = -1.0, last = -1.0;
    int halves = -1;
    for (int i = 1; i < n; i++) {
        double a = x[i - 1] - mean, b = x[i] - mean;
        if ((a < 0.0) != (b < 0.0)) {
            double t = (i - 1 + a / (a - b)) * dt;
            if (first < 0.0) first = t;
            last = t;
            halves++;
        }
    }
    return halves > 0 ? M_PI * halves / (last - first) : NAN;
}

/* Heave: the frame set moving up at 5 mm/s from its equilibrium at rest (a
   heave of about 0.14 mm). */
static double heave(int added_mass, double *expect) {
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = 0.0;
    m.added_mass = added_mass;
    amph_modes md;
    amph_modes_compute(&m, &md);
    *expect = md.sim_heave;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    if (!s) return NAN;
    amph_bw_set_velocity(s->w, s->top, 0.0, 0.005, 0.0);
    enum { N = 1500 };
    double *y = malloc(N * sizeof *y);
    for (int k = 0; k < N && y; k++) {
        if (amph_sim_step(s, &e) != 0) {
            free(y);
            y = NULL;
            break;
        }
        amph_state st;
        amph_sim_state(s, &st);
        y[k] = st.com_y;
    }
    double w = y ? crossing_frequency(y, N, cm.opt.dt) : NAN;
    free(y);
    amph_sim_destroy(s);
    return w;
}

AMPH_TEST(oscillation, heave_at_sim_heave) {
    double expect, w = heave(0, &expect);
    fprintf(stderr, "  free heave %.3f rad/s, modes sim.heave %.3f (%+.2f %%)\n", w, expect, 100.0 * (w / expect - 1));
    ENSURE_NEAR(w, expect, 0.02 * expect);
}

AMPH_TEST(oscillation, heave_with_added_mass) {
    /* With the added mass of eq 22 the heave slows to sqrt(2 k / (m + 2 m_a)):
       it must, and by the amount modes says. */
    double plain, with, w0 = heave(0, &plain), w = heave(1, &with);
    fprintf(stderr, "  free heave with added mass %.3f rad/s, modes %.3f (%+.2f %%); without %.3f\n", w, with,
            100.0 * (w / with - 1), w0);
    ENSURE(with < 0.9 * plain);
    ENSURE_NEAR(w, with, 0.02 * with);
}

AMPH_TEST(oscillation, pitch_at_sim_pitch) {
    /* The eccentric taken out (rotor.m 0), so that its place on the crank
       does not matter, and the frame set turning at 0.05 rad/s about its
       centre of mass from its equilibrium: a pitch of about 1.5 mrad. */
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = 0.0;
    m.rotor_m = 0.0;
    amph_modes md;
    amph_modes_compute(&m, &md);
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    amph_bw_set_velocity(s->w, s->top, 0.0, 0.0, 0.05);
    enum { N = 1500 };
    static double p[N];
    for (int k = 0; k < N; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        amph_state st;
        amph_sim_state(s, &st);
        p[k] = st.pitch;
    }
    amph_sim_destroy(s);
    double w = crossing_frequency(p, N, cm.opt.dt);
    fprintf(stderr, "  free pitch %.3f rad/s, modes sim.pitch %.3f (%+.2f %%)\n", w, md.sim_pitch,
            100.0 * (w / md.sim_pitch - 1));
    ENSURE_NEAR(w, md.sim_pitch, 0.02 * md.sim_pitch);
}
