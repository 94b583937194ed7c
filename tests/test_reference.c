// SPDX-License-Identifier: MIT
// The sim against the independent reference integrator (ref_integrator.c):
// its own convergence, then Figure 9, the four drive cases, the pitch range
// at 24 rad/s and the torque capture.
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>

#include "compiled.h"
#include "ensure.h"
#include "ref_integrator.h"

/* The reference's step: 0.25 ms, a quarter of the sim's (RK4; halving it
   moves the speed at 34 rad/s by less than 1e-5, see convergence). */
#define REF_DT 2.5e-4

static int compile(amph_spec *m, amph_model *cm) {
    amph_err e;
    return amph_compile(m, cm, &e);
}

AMPH_TEST(reference, converges) {
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = 34.0;
    amph_model cm;
    ENSURE(compile(&m, &cm) == 0);
    ref_result a, b;
    ENSURE(ref_run(&cm, 5.0, 5.0, REF_DT, &a) == 0);
    ENSURE(ref_run(&cm, 5.0, 5.0, 0.5 * REF_DT, &b) == 0);
    fprintf(stderr, "  reference at 34 rad/s: %.6f BL/s at dt %g s, %.6f at %g s\n", a.speed_bl, REF_DT, b.speed_bl,
            0.5 * REF_DT);
    /* measured: 0.392873 and 0.392874 BL/s */
    ENSURE_NEAR(a.speed_bl, b.speed_bl, 1e-4 * fabs(b.speed_bl));
}

/* ---------------------------------------------------------------- Figure 9 */

/* Runs fn(ctx, i) for i in [0, n) on two threads; 0 when every call gave 0. */
typedef struct pfor {
    int (*fn)(void *ctx, int i);
    void *ctx;
    int n, next, bad;
    pthread_mutex_t lock;
} pfor;

static void *pfor_worker(void *arg) {
    pfor *p = arg;
    for (;;) {
        pthread_mutex_lock(&p->lock);
        int i = p->next++;
        pthread_mutex_unlock(&p->lock);
        if (i >= p->n) return NULL;
        if (p->fn(p->ctx, i) != 0) {
            pthread_mutex_lock(&p->lock);
            p->bad = 1;
            pthread_mutex_unlock(&p->lock);
        }
    }
}

static int parallel_for(int n, int (*fn)(void *ctx, int i), void *ctx) {
    pfor p = {fn, ctx, n, 0, 0, PTHREAD_MUTEX_INITIALIZER};
    pthread_t t;
    int started = pthread_create(&t, NULL, pfor_worker, &p) == 0;
    pfor_worker(&p);
    if (started) pthread_join(t, NULL);
    return p.bad ? -1 : 0;
}

/* One Figure 9 point in the reference, and in the sim (what a sweep runs). */
typedef struct fig9 {
    const amph_model *cm;
    ref_result *ref;
    amph_metrics *sim;
} fig9;

static int ref_point(void *ctx, int i) {
    fig9 *f = ctx;
    return ref_run(&f->cm[i], 15.0, 15.0, REF_DT, &f->ref[i]);
}

static int sim_point(void *ctx, int i) {
    fig9 *f = ctx;
    amph_err e;
    return amph_experiment_point(&f->cm[i], 15.0, 15.0, &f->sim[i], &e);
}

/* Within 6 % of the reference or 0.01 BL/s, whichever is larger. */
static int agrees(double sim, double ref) { return fabs(sim - ref) <= fmax(0.06 * fabs(ref), 0.01); }

AMPH_TEST(reference, figure9_sweep) {
    /* The demo's sweep: 10 to 50 rad/s by 0.5, settle 15 s, measure 15 s. */
    enum { N = 81 };
    amph_model *cm = malloc(N * sizeof *cm);
    ref_result *ref = malloc(N * sizeof *ref);
    amph_metrics *sim = malloc(N * sizeof *sim);
    ENSURE(cm && ref && sim);
    for (int i = 0; i < N; i++) {
        amph_spec m;
        amph_spec_default(&m);
        m.motor_omega = 10.0 + 0.5 * i;
        ENSURE(compile(&m, &cm[i]) == 0);
    }
    fig9 f = {cm, ref, sim};
    ENSURE(parallel_for(N, ref_point, &f) == 0);
    ENSURE(parallel_for(N, sim_point, &f) == 0);
    double ms = 0.0, mr = 0.0, worst = 0.0;
    int worst_i = 0, bad = 0;
    for (int i = 0; i < N; i++) {
        ms += sim[i].speed_bl / N;
        mr += ref[i].speed_bl / N;
        double d = fabs(sim[i].speed_bl - ref[i].speed_bl);
        if (d > worst) worst = d, worst_i = i;
        if (!agrees(sim[i].speed_bl, ref[i].speed_bl)) {
            fprintf(stderr, "  %.1f rad/s: sim %.4f BL/s, reference %.4f\n", 10.0 + 0.5 * i, sim[i].speed_bl,
                    ref[i].speed_bl);
            bad++;
        }
    }
    fprintf(stderr, "  Figure 9: mean speed sim %.5f, reference %.5f BL/s (%+.2f %%); worst point %.1f rad/s: "
                    "%.4f against %.4f (%+.2f %%)\n",
            ms, mr, 100.0 * (ms - mr) / mr, 10.0 + 0.5 * worst_i, sim[worst_i].speed_bl, ref[worst_i].speed_bl,
            100.0 * (sim[worst_i].speed_bl - ref[worst_i].speed_bl) / ref[worst_i].speed_bl);
    /* measured: the mean 0.88 % above the reference, the worst point
       (41.5 rad/s) 3.6 % above it */
    ENSURE(bad == 0);
    ENSURE(fabs(ms - mr) <= 0.02 * mr);
    free(cm);
    free(ref);
    free(sim);
}

/* One point in both: settle 15 s, measure 15 s. */
static int both(amph_spec *m, ref_result *r, amph_metrics *s) {
    amph_model cm;
    amph_err e;
    if (compile(m, &cm) != 0 || ref_run(&cm, 15.0, 15.0, REF_DT, r) != 0) return -1;
    return amph_experiment_point(&cm, 15.0, 15.0, s, &e);
}

AMPH_TEST(reference, drive_cases) {
    /* The README's table: +-34 rad/s with the paper's drag and a symmetric one. */
    static const double cases[4][3] = {{34, 1.15, 2.15}, {34, 1.65, 1.65}, {-34, 1.15, 2.15}, {-34, 1.65, 1.65}};
    for (int i = 0; i < 4; i++) {
        amph_spec m;
        amph_spec_default(&m);
        m.motor_omega = cases[i][0];
        m.foot[0].cx_fwd = m.foot[1].cx_fwd = cases[i][1];
        m.foot[0].cx_back = m.foot[1].cx_back = cases[i][2];
        ref_result r;
        amph_metrics s;
        ENSURE(both(&m, &r, &s) == 0);
        fprintf(stderr, "  %+.0f rad/s, drag %.2f/%.2f: sim %+.4f m/s, reference %+.4f (%+.2f %%)\n", cases[i][0],
                cases[i][1], cases[i][2], s.speed, r.speed, 100.0 * (s.speed - r.speed) / fabs(r.speed));
        /* measured: within 0.8 % in all four */
        ENSURE(agrees(s.speed_bl, r.speed_bl));
        ENSURE(s.speed * r.speed > 0.0);
    }
}

AMPH_TEST(reference, pitch_at_24) {
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = 24.0;
    ref_result r;
    amph_metrics s;
    ENSURE(both(&m, &r, &s) == 0);
    fprintf(stderr, "  pitch at 24 rad/s: sim %.3f..%.3f deg, reference %.3f..%.3f\n", s.pitch_min, s.pitch_max,
            r.pitch_min, r.pitch_max);
    /* measured: -2.837..4.610 against -2.884..4.659 deg (0.05 deg apart) */
    ENSURE_NEAR(s.pitch_min, r.pitch_min, 0.15);
    ENSURE_NEAR(s.pitch_max, r.pitch_max, 0.15);
}

AMPH_TEST(reference, torque_capture) {
    /* Constant torque from an eccentric turning at 30 rad/s (sim.dt 0.25 ms,
       as assets/scripts/torque.amph): 7e-5 N*m is caught at the resonance
       near 34 rad/s, 7.5e-5 N*m breaks free and runs away. */
    static const double taus[2] = {7e-5, 7.5e-5};
    for (int i = 0; i < 2; i++) {
        amph_spec m;
        amph_spec_default(&m);
        m.motor_mode = AMPH_MOTOR_TORQUE;
        m.motor_torque = taus[i];
        m.motor_omega0 = 30.0;
        m.dt = 2.5e-4;
        ref_result r;
        amph_metrics s;
        ENSURE(both(&m, &r, &s) == 0);
        fprintf(stderr, "  %.2g N*m: sim %.2f rad/s %.4f BL/s, reference %.2f rad/s %.4f BL/s\n", taus[i],
                s.omega_mean, s.speed_bl, r.omega_mean, r.speed_bl);
        /* measured: 34.21 against 34.15 rad/s, 0.319 against 0.316 BL/s;
           146.1 against 146.3 rad/s */
        if (i == 0) {
            ENSURE_RANGE(r.omega_mean, 33.0, 36.0);
            ENSURE_NEAR(s.omega_mean, r.omega_mean, 0.02 * r.omega_mean);
            ENSURE(agrees(s.speed_bl, r.speed_bl));
        } else {
            ENSURE(r.omega_mean > 100.0 && s.omega_mean > 100.0);
        }
    }
}
