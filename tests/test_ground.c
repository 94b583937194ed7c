// SPDX-License-Identifier: MIT
// Walking on flat ground, robot.rigid 0: the mean speed against the time
// step and Box2D's velocity iterations; and the two crossing scripts, run as
// the README runs them.
//
// The hopping gait is chaotic: a start angle of the eccentric 1e-3 rad
// apart changes a 20 s mean speed by about 10 %, at any step. So a single
// run's speed is no figure to converge; the mean over start angles spread
// round the turn is (an ensemble mean), and that is what is compared here.
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amph_metrics.h"
#include "amph_sim.h"
#include "compiled.h"
#include "ensure.h"

/* one thread an ensemble: ctest runs the three speeds side by side */
enum { kPhases = 32, kThreads = 1 };

/* One ensemble: the runs on the bank (10 m of flat ground ahead) at omega,
   the eccentric starting at kPhases angles spread evenly round the turn,
   each measured over `measure` s after 5 s of settling. */
typedef struct ensemble {
    double omega, dt, measure;
    int hinges, substeps; /* sim.hinges, sim.ground_substeps */
    double speed[kPhases]; /* m/s */
    int failed;
} ensemble;

typedef struct worker {
    ensemble *en;
    int first; /* runs first, first + kThreads, ... */
} worker;

static void *run_phases(void *arg) {
    const worker *w = arg;
    ensemble *en = w->en;
    for (int k = w->first; k < kPhases; k += kThreads) {
        amph_spec m;
        amph_spec_default(&m);
        m.start = AMPH_START_GROUND;
        m.rigid = 0;
        m.bank = 10.0;
        m.x0 = 10.5;
        m.motor_omega = en->omega;
        m.dt = en->dt;
        m.hinges = en->hinges;
        m.ground_substeps = en->substeps;
        m.rotor_angle0 = 2.0 * M_PI * k / kPhases;
        amph_model cm;
        amph_err e;
        amph_metrics out;
        if (amph_compile(&m, &cm, &e) != 0 || amph_experiment_point(&cm, 5.0, en->measure, &out, &e) != 0) {
            fprintf(stderr, "  %s\n", e.msg);
            en->failed = 1;
            continue;
        }
        en->speed[k] = out.speed;
    }
    return NULL;
}

/* The ensemble's mean speed (m/s) and its standard error. */
static int ensemble_speed(double omega, double dt, int hinges, int substeps, double measure, double *mean,
                          double *se) {
    ensemble en = {omega, dt, measure, hinges, substeps, {0}, 0};
    worker w[kThreads];
    pthread_t th[kThreads];
    amph_sim_global_init(); /* Box2D's lazy globals, before the threads */
    for (int i = 0; i < kThreads; i++) {
        w[i] = (worker){&en, i};
        if (pthread_create(&th[i], NULL, run_phases, &w[i]) != 0) return -1;
    }
    for (int i = 0; i < kThreads; i++) pthread_join(th[i], NULL);
    if (en.failed) return -1;
    double sum = 0.0, sum2 = 0.0;
    for (int k = 0; k < kPhases; k++) sum += en.speed[k], sum2 += en.speed[k] * en.speed[k];
    *mean = sum / kPhases;
    const double var = (sum2 - sum * sum / kPhases) / (kPhases - 1);
    *se = sqrt(fmax(var, 0.0) / kPhases);
    return 0;
}

/* At one motor speed in the walking range (nothing walks below 35 rad/s),
   the ensemble mean speed at the default step (1 ms, cut into
   sim.ground_substeps 5 while a foot is near the ground, the legs' hinges
   solved exactly) against half of it, and against Box2D solving the
   hinges by its iterations at 8 sub-steps (the default before the exact
   hinges): each within 5 %. Thirty-two 30 s runs give each mean a
   standard error of about 0.8 % at these speeds (printed); the difference
   of two is then resolved to about 1.2 %. (Over 96 runs the half step
   moves the mean by +2.3 % at 40 rad/s, -0.4 % at 43 and +3.8 % at 60,
   Box2D's hinges alike: the step's water and eccentric, not the sub-steps.) The speeds with a wider spread from run to
   run (45-58 rad/s) need more runs: the guide's sweep gives them. One test
   a speed, so that ctest can run them side by side. */
static void converges_at(int *amph_failed_, double omega) {
    double v1, e1, vh, eh, vb, eb;
    ENSURE(ensemble_speed(omega, 1e-3, AMPH_HINGES_EXACT, 5, 30.0, &v1, &e1) == 0);
    ENSURE(ensemble_speed(omega, 5e-4, AMPH_HINGES_EXACT, 5, 30.0, &vh, &eh) == 0);
    ENSURE(ensemble_speed(omega, 1e-3, AMPH_HINGES_BOX2D, 8, 30.0, &vb, &eb) == 0);
    fprintf(stderr,
            "  %.0f rad/s: %.5f m/s (se %.5f) at 1 ms; %.5f (se %.5f) at 0.5 ms, %+.1f %%; %.5f (se %.5f) "
            "with Box2D's hinges at 8 sub-steps, %+.1f %%\n",
            omega, v1, e1, vh, eh, 100.0 * (vh - v1) / v1, vb, eb, 100.0 * (vb - v1) / v1);
    ENSURE(v1 > 0.02); /* it walks: 0.025-0.034 m/s at these speeds */
    ENSURE_NEAR(vh, v1, 0.05 * v1);
    ENSURE_NEAR(vb, v1, 0.05 * v1);
}

AMPH_TEST(ground, speed_converges_at_40) { converges_at(amph_failed_, 40.0); }
AMPH_TEST(ground, speed_converges_at_43) { converges_at(amph_failed_, 43.0); }
AMPH_TEST(ground, speed_converges_at_60) { converges_at(amph_failed_, 60.0); }

#if AMPH_HAS_RENDER
/* Runs assets/scripts/NAME.amph as the user guide does, from a scratch folder
   holding a link to assets/, into its log; the hind foot's x from the
   script's closing `where`, and whether it ends in the water. */
static int run_crossing(const char *dir, const char *name, double *hind_x, int *in_water) {
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "cd '%s' && ASAN_OPTIONS=detect_leaks=0 '%s' assets/scripts/%s.amph >%s.log 2>&1", dir,
             AMPH_BINARY, name, name);
    if (system(cmd) != 0) return -1;
    char path[512], line[512];
    snprintf(path, sizeof path, "%s/%s.log", dir, name);
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    int found = 0;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "hind foot: x %lf m", hind_x) == 1) {
            found = 1;
            *in_water = strstr(line, "in the water") != NULL;
        }
    fclose(f);
    return found ? 0 : -1;
}
#endif

AMPH_TEST(ground, crossing_scripts_end_past_the_shore_line) {
    /* assets/scripts/to_water.amph ends with the hind foot past the near
       shore line (x = -2 m) and in the water; to_ground.amph with it past
       the far one (x = 10 m) and out of it. Each films its crossing. */
#if AMPH_HAS_RENDER
    char dir[] = "/tmp/amph_crossing_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "ln -s '%s/assets' '%s/assets'", AMPH_SOURCE_DIR, dir);
    ENSURE(system(cmd) == 0);
    double x;
    int wet;
    ENSURE(run_crossing(dir, "to_water", &x, &wet) == 0);
    fprintf(stderr, "  to_water: the hind foot at x %.4f m, %s the water\n", x, wet ? "in" : "out of");
    ENSURE(x > -2.0 && wet);
    ENSURE(run_crossing(dir, "to_ground", &x, &wet) == 0);
    fprintf(stderr, "  to_ground: the hind foot at x %.4f m, %s the water\n", x, wet ? "in" : "out of");
    ENSURE(x > 10.0 && !wet);
    char clip[512];
    snprintf(clip, sizeof clip, "%s/out/to_water.mp4", dir);
    ENSURE(access(clip, F_OK) == 0);
    snprintf(clip, sizeof clip, "%s/out/to_ground.mp4", dir);
    ENSURE(access(clip, F_OK) == 0);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ENSURE(system(cmd) == 0);
#else
    fprintf(stderr, "  (the crossing scripts film: this build has no renderer)\n");
#endif
}
