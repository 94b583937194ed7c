// SPDX-License-Identifier: MIT
// The metrics on a trace made by hand, where every figure is known in closed
// form: the window of whole turns, the speed, the pitch extremes, the mean
// eccentric speed and power, the cost of transport, and the sign of the
// feet's phase; and what they refuse or leave undefined.
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "compiled.h"
#include "ensure.h"

/* 10 s at 1 ms: theta = 10 t rad, x = 0.02 t m, pitch = 0.05 sin(10 t + 0.3),
   power = 2e-3 + 1e-3 cos(theta) W, front Fy = cos(theta + lead),
   hind Fy = cos(theta). */
static amph_trace synthetic(double lead, double v) {
    amph_trace tr = {0};
    amph_err e;
    const size_t n = 10001;
    if (amph_trace_reserve(&tr, n, &e) != 0) return tr;
    for (size_t k = 0; k < n; k++) {
        amph_sample *s = &tr.s[tr.n++];
        memset(s, 0, sizeof *s);
        const double t = 1e-3 * (double)k, th = 10.0 * t;
        s->t = t;
        s->rotor_angle = th;
        s->rotor_speed = 10.0;
        s->com_x = v * t;
        s->pitch = 0.05 * sin(th + 0.3);
        s->motor_power = 2e-3 + 1e-3 * cos(th);
        s->fy_front = cos(th + lead);
        s->fy_hind = cos(th);
    }
    return tr;
}

static amph_compiled model(void) {
    amph_model m;
    amph_model_default(&m);
    amph_compiled cm;
    amph_err e;
    amph_compile(&m, &cm, &e);
    return cm;
}

AMPH_TEST(metrics, figures_of_a_known_trace) {
    const amph_compiled cm = model();
    amph_trace tr = synthetic(0.5, 0.02);
    ENSURE(tr.n == 10001);
    amph_metrics r;
    amph_err e;
    ENSURE(amph_metrics_compute(&tr, 2.0, &cm, &r, &e) == 0);
    /* from t = 2 s the eccentric turns 80 rad: 12 whole turns, so the window
       starts 24 pi / 10 s before the end */
    ENSURE(r.periods == 12);
    ENSURE_NEAR(r.t1, 10.0, 1e-12);
    ENSURE_NEAR(r.t0, 10.0 - 24.0 * M_PI / 10.0, 1e-9);
    ENSURE_NEAR(r.speed, 0.02, 1e-12);              /* x is linear in t */
    ENSURE_NEAR(r.speed_bl, 0.02 / 0.085, 1e-10);   /* L_h = 85 mm, Table 1 */
    ENSURE_NEAR(r.omega_mean, 10.0, 1e-9);
    /* samples 1 ms apart on a 0.05 rad sine at 10 rad/s: the extremes are
       within 0.05 (1 - cos 0.005) = 6e-7 rad of +-0.05 rad */
    ENSURE_NEAR(r.pitch_max, 0.05 * 180.0 / M_PI, 1e-4);
    ENSURE_NEAR(r.pitch_min, -0.05 * 180.0 / M_PI, 1e-4);
    ENSURE_NEAR(r.pitch_amp, 0.05 * 180.0 / M_PI, 1e-4);
    /* whole turns of a cosine average to zero: the mean power is 2 mW (one
       sample in 7540 more than the turns: 1e-3 / 7540 at most) */
    ENSURE_NEAR(r.power, 2e-3, 2e-7);
    /* cost of transport P / (m g v), Table 1's m_tot = 7.5 g */
    ENSURE_NEAR(r.cot, 2e-3 / (7.5e-3 * 9.81 * 0.02), 2e-4);
    /* the front foot's force peaks 0.5 rad of the eccentric's turn before the
       hind foot's: it leads, and phase_fy is +0.5 rad (the window's one
       sample more than whole turns moves it by 1.1e-3 deg, measured) */
    ENSURE_NEAR(r.phase_fy, 0.5 * 180.0 / M_PI, 0.01);
    amph_trace_free(&tr);

    tr = synthetic(-1.0, 0.02);
    ENSURE(amph_metrics_compute(&tr, 2.0, &cm, &r, &e) == 0);
    ENSURE_NEAR(r.phase_fy, -1.0 * 180.0 / M_PI, 0.01); /* a foot that lags */
    /* the window's first sample is k = 2461 (t0 = 2.460177 s): a spike in
       the sample before it is outside, one in that sample inside */
    tr.s[2460].pitch = 0.2;
    ENSURE(amph_metrics_compute(&tr, 2.0, &cm, &r, &e) == 0);
    ENSURE_NEAR(r.pitch_max, 0.05 * 180.0 / M_PI, 1e-4);
    tr.s[2461].pitch = 0.2;
    ENSURE(amph_metrics_compute(&tr, 2.0, &cm, &r, &e) == 0);
    ENSURE_NEAR(r.pitch_max, 0.2 * 180.0 / M_PI, 1e-9);
    amph_trace_free(&tr);
}

AMPH_TEST(metrics, undefined_and_refused) {
    const amph_compiled cm = model();
    amph_metrics r;
    amph_err e;
    /* going backward: the cost of transport is not defined */
    amph_trace tr = synthetic(0.5, -0.01);
    ENSURE(amph_metrics_compute(&tr, 2.0, &cm, &r, &e) == 0);
    ENSURE_NEAR(r.speed, -0.01, 1e-12);
    ENSURE(isnan(r.cot));
    /* no whole turn after t = 9.5 s (5 rad): in torque mode (a stalling or
       rocking eccentric) the whole span, no phase; in speed mode a run too
       short to measure */
    amph_compiled torque = cm;
    torque.motor.mode = AMPH_MOTOR_TORQUE;
    ENSURE(amph_metrics_compute(&tr, 9.5, &torque, &r, &e) == 0);
    ENSURE(r.periods == 0 && isnan(r.phase_fy));
    ENSURE_NEAR(r.t0, 9.5, 1e-12);
    ENSURE(amph_metrics_compute(&tr, 9.5, &cm, &r, &e) < 0 && strstr(e.msg, "no whole turn"));
    /* nothing after the start asked for */
    ENSURE(amph_metrics_compute(&tr, 11.0, &cm, &r, &e) < 0 && strstr(e.msg, "no samples after"));
    amph_trace_free(&tr);
}

AMPH_TEST(metrics, speed_mode_needs_a_whole_turn) {
    /* At 34 rad/s a turn takes 0.185 s: 0.1 s of run cannot be measured, a
       motor at rest can (no turn is expected). */
    amph_model m;
    amph_model_default(&m);
    m.motor_omega = 34.0;
    amph_compiled cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    amph_trace tr = {0};
    ENSURE(amph_sim_run(s, &cm, 0.1, &tr, &e) == 0);
    amph_metrics r;
    ENSURE(amph_metrics_compute(&tr, 0.0, &cm, &r, &e) < 0 && strstr(e.msg, "no whole turn") &&
           strstr(e.msg, "0.185 s"));
    amph_trace_free(&tr);
    amph_sim_destroy(s);
    m.motor_omega = 0.0;
    s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    ENSURE(amph_sim_run(s, &cm, 0.1, &tr, &e) == 0);
    ENSURE(amph_metrics_compute(&tr, 0.0, &cm, &r, &e) == 0 && r.periods == 0);
    amph_trace_free(&tr);
    amph_sim_destroy(s);
}
