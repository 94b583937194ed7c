// SPDX-License-Identifier: MIT
// amphibox benchmark (run by hand: ./build/tests/amph_bench). Prints:
//  1. simulated seconds per wall second for one world (default model, 34 rad/s);
//  2. the cost of one amph_sim_step beside a bare b2World::Step of the same
//     bodies and joints (no water forces, no probes), interleaved in one run;
//  3. the cost of one amph_sim_step beside the floor: the same rigid robot in
//     the same water stepped in plain C with no engine (ref_integrator.c),
//     and beside itself with every step b2World::Step (the free step off);
//  4. the wall time of the demo sweep (81 points x 30 s) on all cores and on one;
//  5. walking on the bank (robot.rigid 0, 43 rad/s): CPU per simulated second
//     at the default (the legs' hinges exact) and with Box2D's hinges at 8
//     sub-steps (as before the exact hinges), interleaved, beside swimming;
//  6. a ground ensemble sweep on 1 thread and on 2.
//  7. swimming under each water model (paper, geometric, potential) at
//     34 rad/s: CPU per simulated second, best of 5 interleaved rounds; and
//     the potential model's panel solve for the D at 64 panels.
// Targets: per-step cost <= 6x the floor; the demo sweep under 5 s on 2 cores;
// walking at most 3x swimming's cost per simulated second; the potential
// model's step at most 1.3x the paper model's; a 64-panel solve under 5 ms.
#include <math.h>
#include <stdio.h>
#include <unistd.h>

#include "amph_bridge.h"
#include "amph_hydro.h"
#include "amph_sim.h"
#include "compiled.h"
#include "ref_integrator.h"
#include "sweep.h"


static int fail(const char *what, const amph_err *e) {
    fprintf(stderr, "amph_bench: %s: %s\n", what, e->msg);
    return 1;
}

/* The robot standing on the bank, legs on springs, as lesson 6 puts it. */
static void ground_spec(amph_spec *g) {
    amph_spec_default(g);
    g->start = AMPH_START_GROUND;
    g->rigid = 0;
    g->bank = 10.0;
    g->x0 = 10.5;
}

int main(void) {
    amph_sim_global_init();
    amph_err e;
    amph_spec m;
    bench_model(&m);

    /* 1. one world */
    amph_model s_cm;
    amph_sim *s = sim_from(&m, &s_cm, &e);
    if (!s) return fail("create", &e);
    double t0 = amph_clock_seconds();
    if (amph_sim_run(s, 60.0, NULL, &e) < 0) return fail("run", &e);
    double wall = amph_clock_seconds() - t0;
    printf("one world: 60 s simulated in %.3f s wall: %.0f simulated s per wall s (%.2f us a step)\n", wall,
           60.0 / wall, 1e6 * wall / 60000.0);

    /* 2. full step against a bare Box2D step of the same bodies and joints:
       the bare world is the same robot built with no gravity, no water and no
       ground (so that it has no contacts either, as the floating robot). */
    amph_model bare_cm;
    amph_sim *bare = bare_sim_from(&m, &bare_cm, &e);
    if (!bare) return fail("create bare", &e);
    const amph_option *bare_m = &bare_cm.opt;
    struct amph_bw *bw = amph_sim_bridge(bare);
    amph_bw_set_free_steps(bw, 0); /* Box2D's own step, b2World::Step */
    const int block = 20000, rounds = 7;
    double best_full = 1e9, best_bare = 1e9;
    for (int r = 0; r < rounds; r++) {
        double a = amph_clock_seconds();
        for (int k = 0; k < block; k++)
            if (amph_sim_step(s, &e) < 0) return fail("step", &e);
        double b = amph_clock_seconds();
        for (int k = 0; k < block; k++) amph_bw_step(bw, bare_m->dt, bare_m->vel_iters, bare_m->pos_iters);
        double c = amph_clock_seconds();
        if ((b - a) / block < best_full) best_full = (b - a) / block;
        if ((c - b) / block < best_bare) best_bare = (c - b) / block;
    }
    printf("step cost (best of %d blocks of %d): amph_sim_step %.3f us, bare Box2D step %.3f us, ratio %.2f\n",
           rounds, block, 1e6 * best_full, 1e6 * best_bare, best_full / best_bare);
    amph_sim_destroy(bare);
    /* The bare world above turns freely (no gravity, no water) while the
       floating robot only rocks, so their broad phases do different work.
       Same world, same steps: the share of amph_sim_step spent in Box2D. */
    amph_sim_profile(s, 1);
    double a = amph_clock_seconds();
    for (int k = 0; k < 100000; k++)
        if (amph_sim_step(s, &e) < 0) return fail("step", &e);
    double total = amph_clock_seconds() - a, inside = amph_sim_box2d_seconds(s);
    printf("same world, 100000 steps: %.3f us a step, of which Box2D's step %.3f us: ratio %.2f "
           "(the clock calls count against amphibox)\n",
           1e6 * total / 1e5, 1e6 * inside / 1e5, total / inside);
    amph_sim_destroy(s);

    /* 3. the floor: the same rigid robot in the same water stepped by plain
       C with no engine (tests/ref_integrator.c), against amph_sim_step, in
       interleaved blocks of 30 s (settle 15 s, measure 15 s) each; their
       speeds side by side say that the two are the same robot. */
    double best_floor = 1e9, best_sim = 1e9, best_box2d = 1e9, v_floor = 0.0, v_sim = 0.0;
    for (int r = 0; r < 5; r++) {
        ref_result fr;
        double fw;
        if (ref_floor_run(&s_cm, 15.0, 15.0, s_cm.opt.dt, &fr, &fw) != 0) {
            fprintf(stderr, "amph_bench: the floor integrator failed\n");
            return 1;
        }
        v_floor = fr.speed_bl;
        if (fw / 30000.0 < best_floor) best_floor = fw / 30000.0;
        amph_sim *w = sim_from(&m, &s_cm, &e);
        if (!w) return fail("create", &e);
        double a0 = amph_clock_seconds();
        if (amph_sim_run(w, 30.0, NULL, &e) < 0) return fail("run", &e);
        double sw = amph_clock_seconds() - a0;
        amph_sim_destroy(w);
        if (sw / 30000.0 < best_sim) best_sim = sw / 30000.0;
        /* and with every step b2World::Step (no free step), as before it */
        w = sim_from(&m, &s_cm, &e);
        if (!w) return fail("create", &e);
        amph_bw_set_free_steps(amph_sim_bridge(w), 0);
        a0 = amph_clock_seconds();
        if (amph_sim_run(w, 30.0, NULL, &e) < 0) return fail("run", &e);
        sw = amph_clock_seconds() - a0;
        amph_sim_destroy(w);
        if (sw / 30000.0 < best_box2d) best_box2d = sw / 30000.0;
        amph_metrics mt;
        if (amph_experiment_point(&s_cm, 15.0, 15.0, &mt, &e) != 0) return fail("point", &e);
        v_sim = mt.speed_bl;
    }
    printf("floor (best of 5 runs of 30000 steps): plain C, no engine %.3f us a step, amph_sim_step %.3f us: "
           "ratio %.1f (target <= 6); speed at 34 rad/s %.3f BL/s (plain C) and %.3f (amphibox)\n",
           1e6 * best_floor, 1e6 * best_sim, best_sim / best_floor, v_floor, v_sim);
    printf("the same runs with every Box2D step b2World::Step (the free step off): %.3f us a step, ratio %.1f to "
           "the floor; the free step saves %.0f %%\n",
           1e6 * best_box2d, best_box2d / best_floor, 100.0 * (1.0 - best_sim / best_box2d));

    /* 4. the demo sweep */
    amph_spec d;
    amph_spec_default(&d);
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    for (int pass = 0; pass < 2; pass++) {
        amph_sweep_def def = amph_sweep_default_def();
        def.param = amph_param_find("motor.omega");
        def.from = 10.0;
        def.to = 50.0;
        def.step = 0.5;
        def.threads = pass == 0 ? 0 : 1;
        amph_sweep_result res = {0};
        if (amph_sweep_run(&d, &def, &res, &e) < 0) return fail("sweep", &e);
        printf("demo sweep (%zu points x %.0f s): %.2f s wall on %d thread%s (%ld cores online)%s\n", res.n,
               def.settle + def.measure, res.wall_s, res.threads, res.threads == 1 ? "" : "s", cores,
               pass == 0 ? " (target < 5 s on 2 cores)" : "");
        amph_sweep_result_free(&res);
    }

    /* 5. walking: 20 s after 5 s of settling, the default (the legs'
       hinges exact, sim.ground_substeps 5) and Box2D's hinges at 8 sub-steps
       (the default before the exact hinges) in turn, best of 3 */
    double best_walk[2] = {1e9, 1e9}, best_swim = 1e9;
    for (int r = 0; r < 3; r++) {
        /* and swimming, in the same rounds, for the ratio side by side */
        amph_model sw_cm;
        amph_sim *sw = sim_from(&m, &sw_cm, &e);
        if (!sw || amph_sim_run(sw, 5.0, NULL, &e) < 0) return fail("swim", &e);
        const double t_s = amph_clock_seconds();
        if (amph_sim_run(sw, 20.0, NULL, &e) < 0) return fail("swim", &e);
        best_swim = fmin(best_swim, (amph_clock_seconds() - t_s) / 20.0);
        amph_sim_destroy(sw);
        for (int k = 0; k < 2; k++) {
            amph_spec w;
            ground_spec(&w);
            w.motor_omega = 43.0;
            if (k == 1) w.hinges = AMPH_HINGES_BOX2D, w.ground_substeps = 8;
            amph_model w_cm;
            amph_sim *ws = sim_from(&w, &w_cm, &e);
            if (!ws || amph_sim_run(ws, 5.0, NULL, &e) < 0) return fail("walk", &e);
            const double t_a = amph_clock_seconds();
            if (amph_sim_run(ws, 20.0, NULL, &e) < 0) return fail("walk", &e);
            best_walk[k] = fmin(best_walk[k], (amph_clock_seconds() - t_a) / 20.0);
            amph_sim_destroy(ws);
        }
    }
    printf("walking at 43 rad/s (best of 3 runs of 20 s): %.2f ms a simulated second (the legs' hinges exact, "
           "%d sub-steps), %.2f with Box2D's hinges at 8 sub-steps: %.1f times cheaper; %.1f times swimming's "
           "%.2f ms (target <= 3; the same rounds)\n",
           1e3 * best_walk[0], (int)amph_param_find("sim.ground_substeps")->def,
           1e3 * best_walk[1], best_walk[1] / best_walk[0], best_walk[0] / best_swim, 1e3 * best_swim);

    /* 6. a ground ensemble sweep, as the ground figures are made: motor.omega
       40, 43, 46, 49 times 4 start angles (rotor.angle0), 5 s + 5 s each, on
       1 thread and on 2; points a second of wall time, and the ratio */
    double pps[2] = {0, 0};
    for (int pass = 0; pass < 2; pass++) {
        amph_spec g;
        ground_spec(&g);
        amph_sweep_def def = amph_sweep_default_def();
        def.naxes = 2;
        def.axis[0] = (amph_sweep_axis){amph_param_find("motor.omega"), 40.0, 49.0, 3.0, 0, {0}};
        def.axis[1] = (amph_sweep_axis){amph_param_find("rotor.angle0"), 0.0, 4.5, 1.5, 0, {0}};
        def.settle = 5.0;
        def.measure = 5.0;
        def.threads = pass + 1;
        amph_sweep_result res = {0};
        if (amph_sweep_run(&g, &def, &res, &e) < 0) return fail("ground sweep", &e);
        pps[pass] = (double)res.n / res.wall_s;
        printf("ground ensemble sweep (%zu points x %.0f s walking): %.2f s wall on %d thread%s: %.2f points a second\n",
               res.n, def.settle + def.measure, res.wall_s, res.threads, res.threads == 1 ? "" : "s", pps[pass]);
        amph_sweep_result_free(&res);
    }
    printf("ground ensemble sweep: 2 threads %.2f times 1 (%ld cores online)\n", pps[1] / pps[0], cores);

    /* 7. the water models side by side, and the panel solve */
    const int models[3] = {AMPH_WATER_PAPER, AMPH_WATER_GEOMETRIC, AMPH_WATER_POTENTIAL};
    const char *mname[3] = {"paper", "geometric", "potential"};
    double best_m[3] = {INFINITY, INFINITY, INFINITY};
    for (int round = 0; round < 5; round++)
        for (int k = 0; k < 3; k++) {
            amph_spec w;
            bench_model(&w);
            w.water_model = models[k];
            amph_model wc;
            amph_sim *ws = sim_from(&w, &wc, &e);
            if (!ws) return fail(mname[k], &e);
            if (amph_sim_run(ws, 1.0, NULL, &e) < 0) return fail(mname[k], &e);
            const double t_m = amph_clock_seconds();
            if (amph_sim_run(ws, 10.0, NULL, &e) < 0) return fail(mname[k], &e);
            best_m[k] = fmin(best_m[k], (amph_clock_seconds() - t_m) / 10.0);
            amph_sim_destroy(ws);
        }
    printf("swimming at 34 rad/s (best of 5 interleaved rounds of 10 s): paper %.3f ms a simulated second, geometric "
           "%.3f (%.2fx), potential %.3f (%.2fx the paper model's; target <= 1.3)\n",
           1e3 * best_m[0], 1e3 * best_m[1], best_m[1] / best_m[0], 1e3 * best_m[2], best_m[2] / best_m[0]);
    {
        amph_spec ds;
        amph_spec_default(&ds);
        amph_model dc;
        if (amph_compile(&ds, &dc, &e) != 0) return fail("compile", &e);
        const amph_foot_geom *fg = &dc.geom.foot[0];
        double best = INFINITY;
        amph_radiation r;
        for (int k = 0; k < 20; k++) {
            const double t_p = amph_clock_seconds();
            amph_hydro_radiation((const double(*)[2])fg->outline, fg->n_outline, dc.draft, 0.0, -ds.L_v,
                                 34.0 + 0.01 * k, ds.g, AMPH_RADIATION_PANELS, 1, &r);
            best = fmin(best, amph_clock_seconds() - t_p);
        }
        printf("panel solve, the D at %.2f mm and 34 rad/s: %d panels on the contour and %d on the lid, %.2f ms "
               "(best of 20; target < 5)\n", 1e3 * dc.draft, r.panels, r.interior, 1e3 * best);
    }
    return 0;
}
