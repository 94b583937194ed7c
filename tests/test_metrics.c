// SPDX-License-Identifier: MIT
// The metrics on a trace made by hand, where every figure is known in closed
// form: the window of whole turns, the speed, the pitch extremes, the mean
// eccentric speed and power, the cost of transport, and the sign of the
// feet's phase; and what they refuse or leave undefined.
#include <math.h>
#include <stdio.h>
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

static amph_model model(void) {
    amph_spec m;
    amph_spec_default(&m);
    amph_model cm;
    amph_err e;
    amph_compile(&m, &cm, &e);
    return cm;
}

AMPH_TEST(metrics, figures_of_a_known_trace) {
    const amph_model cm = model();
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
    const amph_model cm = model();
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
    amph_model torque = cm;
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
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = 34.0;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    amph_trace tr = {0};
    ENSURE(amph_sim_run(s, 0.1, &tr, &e) == 0);
    amph_metrics r;
    ENSURE(amph_metrics_compute(&tr, 0.0, &cm, &r, &e) < 0 && strstr(e.msg, "no whole turn") &&
           strstr(e.msg, "0.185 s"));
    amph_trace_free(&tr);
    amph_sim_destroy(s);
    m.motor_omega = 0.0;
    s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    ENSURE(amph_sim_run(s, 0.1, &tr, &e) == 0);
    ENSURE(amph_metrics_compute(&tr, 0.0, &cm, &r, &e) == 0 && r.periods == 0);
    amph_trace_free(&tr);
    amph_sim_destroy(s);
}

/* ---------------------------------------------------------------- the meter */

/* The metrics by their definition, over every sample (the test's own
   oracle, written from the contract in amph_metrics.h): the window starts at
   the last time the eccentric stood `periods` whole turns before its final
   angle; sums and extremes run over the samples from the first one after
   that time. */
typedef struct oracle {
    int periods;
    double t0, speed, pmin, pmax, omega, power, phase;
} oracle;

static oracle by_definition(const amph_trace *tr, double t_begin) {
    oracle o = {0};
    size_t first = 0;
    while (tr->s[first].t < t_begin) first++;
    const amph_sample *s = tr->s;
    const size_t last = tr->n - 1;
    const double th1 = s[last].rotor_angle, thf = s[first].rotor_angle;
    o.periods = (int)floor(fabs(th1 - thf) / (2.0 * M_PI) + 1e-9);
    const double dir = th1 >= thf ? 1.0 : -1.0;
    double t0 = s[first].t, x0 = s[first].com_x, th0 = thf;
    size_t k0 = first;
    if (o.periods > 0) {
        const double target = th1 - dir * 2.0 * M_PI * o.periods;
        for (size_t k = last; k-- > first;) {
            double a = s[k].rotor_angle - target, b = s[k + 1].rotor_angle - target;
            if (a * b <= 0.0) {
                double u = a == b ? 0.0 : a / (a - b);
                t0 = s[k].t + u * (s[k + 1].t - s[k].t);
                x0 = s[k].com_x + u * (s[k + 1].com_x - s[k].com_x);
                th0 = target;
                k0 = k + 1;
                break;
            }
        }
    }
    double pmin = INFINITY, pmax = -INFINITY, psum = 0.0, fr = 0, fi = 0, hr = 0, hi = 0;
    for (size_t k = k0; k <= last; k++) {
        pmin = fmin(pmin, s[k].pitch);
        pmax = fmax(pmax, s[k].pitch);
        psum += s[k].motor_power;
        double a = dir * s[k].rotor_angle;
        fr += s[k].fy_front * cos(a), fi -= s[k].fy_front * sin(a);
        hr += s[k].fy_hind * cos(a), hi -= s[k].fy_hind * sin(a);
    }
    o.t0 = t0;
    o.speed = (s[last].com_x - x0) / (s[last].t - t0);
    o.pmin = pmin * 180.0 / M_PI, o.pmax = pmax * 180.0 / M_PI;
    o.omega = (th1 - th0) / (s[last].t - t0);
    o.power = psum / (double)(last - k0 + 1);
    double ph = (atan2(fi, fr) - atan2(hi, hr)) * 180.0 / M_PI;
    o.phase = ph <= -180.0 ? ph + 360.0 : ph > 180.0 ? ph - 360.0 : ph;
    return o;
}

/* A trace whose eccentric follows theta(t) and whose other channels are
   smooth functions of t and theta, n samples at 1 ms. */
static amph_trace shaped(size_t n, double (*theta)(double)) {
    amph_trace tr = {0};
    amph_err e;
    if (amph_trace_reserve(&tr, n, &e) != 0) return tr;
    for (size_t k = 0; k < n; k++) {
        amph_sample *s = &tr.s[tr.n++];
        memset(s, 0, sizeof *s);
        const double t = 1e-3 * (double)k, th = theta(t);
        s->t = t;
        s->rotor_angle = th;
        s->com_x = 0.01 * t + 1e-3 * sin(th);
        s->pitch = 0.04 * sin(th + 0.2) + 0.01 * sin(0.37 * t);
        s->motor_power = 1e-3 * (2.0 + cos(th) + 0.3 * sin(1.3 * t));
        s->fy_front = cos(th + 0.7) + 0.1 * cos(2.0 * th);
        s->fy_hind = cos(th) + 0.2 * sin(0.5 * t);
    }
    return tr;
}

static double steady(double t) { return 20.0 * t; }
/* turns forward, then back one and a half turns, then on again */
static double reversing(double t) { return 6.0 * t - 14.0 * sin(0.6 * t); }
/* backward throughout */
static double backward(double t) { return -15.0 * t + 0.5 * sin(40.0 * t); }
/* rocks about a turn and a half without ever completing two */
static double rocking(double t) { return 9.0 * sin(1.1 * t); }

static int agrees(const amph_metrics *r, const oracle *o, double tol) {
    return r->periods == o->periods && fabs(r->t0 - o->t0) <= tol && fabs(r->speed - o->speed) <= tol &&
           fabs(r->pitch_min - o->pmin) <= tol && fabs(r->pitch_max - o->pmax) <= tol &&
           fabs(r->omega_mean - o->omega) <= tol * fmax(1.0, fabs(o->omega)) && fabs(r->power - o->power) <= tol &&
           (o->periods == 0 || fabs(r->phase_fy - o->phase) <= 1e3 * tol);
}

AMPH_TEST(metrics, meter_agrees_with_the_definition) {
    /* The meter keeps only the samples near the first turn after t_begin;
       over forward, reversing, backward and rocking eccentrics it gives the
       figures computed over every sample (to rounding: its sums are running
       sums less the sums before the window, 1e-12 is a thousand times the
       rounding error measured) and keeps every sample's neighbourhood exact
       (amph_meter_coarse() == 1). */
    amph_model cm = model();
    cm.motor.mode = AMPH_MOTOR_TORQUE; /* the rocking one has no whole turn */
    double (*const shapes[])(double) = {steady, reversing, backward, rocking};
    const double begins[] = {0.0, 1.234, 7.0};
    for (size_t i = 0; i < sizeof shapes / sizeof shapes[0]; i++) {
        amph_trace tr = shaped(30001, shapes[i]);
        ENSURE(tr.n == 30001);
        for (size_t b = 0; b < 3; b++) {
            amph_metrics r;
            amph_err e;
            ENSURE(amph_metrics_compute(&tr, begins[b], &cm, &r, &e) == 0);
            oracle o = by_definition(&tr, begins[b]);
            if (!agrees(&r, &o, 1e-12))
                fprintf(stderr, "  shape %zu from %g s: periods %d/%d t0 %.15g/%.15g speed %.15g/%.15g\n", i,
                        begins[b], r.periods, o.periods, r.t0, o.t0, r.speed, o.speed);
            ENSURE(agrees(&r, &o, 1e-12));
        }
        amph_trace_free(&tr);
    }
}

AMPH_TEST(metrics, meter_memory_does_not_grow_with_the_run) {
    /* 1000 s at 1 ms of a steady eccentric at 20 rad/s: one turn is 314
       samples, and the meter keeps that turn's and its two ends, no more,
       however long the run. */
    amph_meter *m = amph_meter_create(NULL);
    ENSURE(m != NULL);
    amph_meter_begin(m, 2.0);
    amph_sample s;
    memset(&s, 0, sizeof s);
    for (long k = 0; k <= 1000000; k++) {
        s.t = 1e-3 * (double)k;
        s.rotor_angle = steady(s.t);
        s.com_x = 0.01 * s.t;
        s.motor_power = 1e-3;
        ENSURE(amph_meter_add(m, &s, NULL) == 0);
        if (k == 10000) ENSURE(amph_meter_kept(m) <= 316);
    }
    ENSURE(amph_meter_count(m) == 1000001);
    ENSURE(amph_meter_kept(m) <= 316 && amph_meter_coarse(m) == 1);
    amph_model cm = model();
    amph_metrics r;
    ENSURE(amph_meter_read(m, &cm, &r, NULL) == 0);
    /* 998 s at 20 rad/s: floor(19960 / 2 pi) = 3176 whole turns */
    ENSURE(r.periods == 3176);
    ENSURE_NEAR(r.speed, 0.01, 1e-12);
    ENSURE_NEAR(r.omega_mean, 20.0, 1e-9);
    ENSURE_NEAR(r.power, 1e-3, 1e-12); /* a million additions of 1e-3 */
    amph_meter_destroy(m);
}

static double stalled(double t) { return t < 200.0 ? 6.0 * t / 200.0 : 6.0 + 8.0 * (t - 200.0); }

AMPH_TEST(metrics, meter_thins_a_first_turn_too_long_to_keep) {
    /* An eccentric that creeps for 200 s (200,000 steps, within a turn)
       before it spins: more than AMPH_METER_KEEP samples lie within the first
       turn, so the meter halves what it keeps until they fit, and the
       window's start is then found to within one kept sample's span (coarse
       steps, 1 ms each). Its angle moves 3e-5 rad a step while creeping, so
       the start's time may be off by coarse ms; the figures over the 200+ s
       window move by a like fraction. */
    amph_model cm = model();
    cm.motor.mode = AMPH_MOTOR_TORQUE;
    amph_trace tr = shaped(260001, stalled);
    ENSURE(tr.n == 260001);
    /* pitch spikes on samples that the thinning drops (odd indices, kept
       neither at the 2 ms nor at the 4 ms stride): inside the window
       (t0 = 73 s) they must count, merged into the next kept sample's
       range; before it (50 s) not */
    tr.s[100001].pitch = 0.3;
    tr.s[90001].pitch = -0.3;
    tr.s[50001].pitch = 0.5;
    amph_meter *m = amph_meter_create(NULL);
    ENSURE(m != NULL);
    amph_meter_begin(m, 0.0);
    for (size_t k = 0; k < tr.n; k++) ENSURE(amph_meter_add(m, &tr.s[k], NULL) == 0);
    ENSURE(amph_meter_kept(m) <= AMPH_METER_KEEP);
    const size_t coarse = amph_meter_coarse(m);
    ENSURE(coarse == 4); /* 65,536 at 1 ms, 32,768 more at 2 ms, then 4 ms */
    amph_metrics r;
    ENSURE(amph_meter_read(m, &cm, &r, NULL) == 0);
    oracle o = by_definition(&tr, 0.0);
    ENSURE(r.periods == o.periods && r.periods == 77); /* (6 + 480) rad / 2 pi */
    ENSURE_NEAR(r.t0, o.t0, 1e-3 * (double)coarse);
    ENSURE_NEAR(r.speed, o.speed, 1e-6);
    ENSURE_NEAR(r.power, o.power, 1e-8);
    ENSURE_NEAR(o.t0, 73.0, 1.0);
    ENSURE_NEAR(o.pmax, 0.3 * 180.0 / M_PI, 1e-12);
    ENSURE_NEAR(o.pmin, -0.3 * 180.0 / M_PI, 1e-12);
    ENSURE_NEAR(r.pitch_max, o.pmax, 1e-12);
    ENSURE_NEAR(r.pitch_min, o.pmin, 1e-12);
    amph_meter_destroy(m);
    amph_trace_free(&tr);
}
