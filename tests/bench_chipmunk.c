// SPDX-License-Identifier: MIT
// amphibox benchmark beside Chipmunk2D (run by hand:
// ./build/tests/amph_bench_chipmunk; built when libchipmunk-dev is
// installed). The bare step of the same rigid robot in both engines,
// interleaved in one run: one body with the mass, centre of mass and inertia
// amphibox gives Box2D (the frame with the eccentric's mass at the motor
// axis), its six collision shapes (spine, two legs, two feet as 8-gons, the
// motor's disc), no gravity, no water, no ground, the same velocities, 1 ms
// steps. amph_bench's "bare Box2D step" is this Box2D world; a full
// amph_sim_step adds the water, the eccentric and the probes to it, which a
// Chipmunk-based program would have to add too. Prints each step's cost and
// the ratio, then amph_sim_step beside both.
#include <chipmunk/chipmunk.h>
#include <stdio.h>

#include "amph_bridge.h"
#include "amph_sim.h"
#include "compiled.h"

static int fail(const char *what, const amph_err *e) {
    fprintf(stderr, "amph_bench_chipmunk: %s: %s\n", what, e->msg);
    return 1;
}

static cpShape *box(cpBody *b, double x0, double y0, double x1, double y1) {
    const cpVect v[4] = {cpv(x0, y0), cpv(x1, y0), cpv(x1, y1), cpv(x0, y1)};
    return cpPolyShapeNewRaw(b, 4, v, 0.0);
}

int main(void) {
    amph_sim_global_init();
    amph_err e;
    amph_spec m;
    bench_model(&m);
    amph_model cm;
    amph_sim *s = sim_from(&m, &cm, &e);
    if (!s) return fail("create", &e);
    /* Box2D: the bare world of amph_bench (no gravity, water or ground), one step with the motor on */
    amph_model bcm;
    amph_sim *bare = bare_sim_from(&m, &bcm, &e);
    if (!bare) return fail("create bare", &e);
    const amph_option *bm = &bcm.opt;
    struct amph_bw *bw = amph_sim_bridge(bare);
    amph_bw_set_free_steps(bw, 0); /* b2World::Step */
    /* the same world again, stepped by the free step */
    amph_model fcm;
    amph_sim *bare_free = bare_sim_from(&m, &fcm, &e);
    if (!bare_free) return fail("create bare", &e);
    struct amph_bw *fw = amph_sim_bridge(bare_free);
    amph_body_state st;
    amph_bw_body(bw, 0, &st);

    /* Chipmunk: the same body as build_robot makes it (rigid), in metres and kilograms */
    const amph_robot_geom *g = &bcm.geom;
    const amph_frame *fr = &bcm.frame;
    const double M = g->m_body + g->m_rotor, cx = g->m_body * g->com_x / M, cy = g->m_body * g->com_y / M;
    const double I = g->I_body + g->m_body * ((g->com_x - cx) * (g->com_x - cx) + (g->com_y - cy) * (g->com_y - cy)) +
                     g->m_rotor * (cx * cx + cy * cy);
    cpSpace *sp = cpSpaceNew();
    cpSpaceSetGravity(sp, cpvzero);
    cpSpaceSetIterations(sp, bm->vel_iters);
    cpSpaceSetSleepTimeThreshold(sp, INFINITY);
    cpBody *b = cpSpaceAddBody(sp, cpBodyNew(M, I));
    cpBodySetCenterOfGravity(b, cpv(cx, cy));
    cpBodySetPosition(b, cpv(st.x, st.y));
    cpBodySetAngle(b, st.angle);
    const double a = 0.5 * fr->beam_a;
    cpShape *shape[6];
    int ns = 0;
    shape[ns++] = box(b, -0.5 * fr->L_h, -a, 0.5 * fr->L_h, a);
    for (int i = 0; i < 2; i++) {
        const amph_foot_geom *f = &g->foot[i];
        shape[ns++] = box(b, f->x - a, -fr->L_v, f->x + a, 0.0);
        cpVect v[8];
        for (int k = 0; k < 8; k++) {
            const int src = (int)((double)k * (double)(f->n_outline - 1) / 7.0 + 0.5);
            v[k] = cpv(f->x + f->outline[src][0], f->outline[src][1]);
        }
        shape[ns++] = cpPolyShapeNew(b, 8, v, cpTransformIdentity, 0.0);
    }
    shape[ns++] = cpCircleShapeNew(b, 0.004, cpvzero); /* the motor (kMotorRadius) */
    for (int k = 0; k < ns; k++) cpSpaceAddShape(sp, shape[k]);
    cpBodySetVelocity(b, cpv(st.vx, st.vy)); /* of the centre of mass, as Box2D's */
    cpBodySetAngularVelocity(b, st.w);

    const int block = 20000, rounds = 7;
    const double dt = bm->dt;
    double best_full = 1e9, best_b2 = 1e9, best_cp = 1e9, best_free = 1e9;
    for (int r = 0; r < rounds; r++) {
        double t0 = amph_clock_seconds();
        for (int k = 0; k < block; k++)
            if (amph_sim_step(s, &e) < 0) return fail("step", &e);
        double t1 = amph_clock_seconds();
        for (int k = 0; k < block; k++) amph_bw_step(bw, dt, bm->vel_iters, bm->pos_iters);
        double t2 = amph_clock_seconds();
        for (int k = 0; k < block; k++) cpSpaceStep(sp, dt);
        double t3 = amph_clock_seconds();
        for (int k = 0; k < block; k++) amph_bw_step(fw, dt, bm->vel_iters, bm->pos_iters);
        double t4 = amph_clock_seconds();
        if ((t1 - t0) / block < best_full) best_full = (t1 - t0) / block;
        if ((t2 - t1) / block < best_b2) best_b2 = (t2 - t1) / block;
        if ((t3 - t2) / block < best_cp) best_cp = (t3 - t2) / block;
        if ((t4 - t3) / block < best_free) best_free = (t4 - t3) / block;
    }
    cpVect p = cpBodyGetPosition(b);
    amph_bw_body(bw, 0, &st);
    amph_body_state fst;
    amph_bw_body(fw, 0, &fst);
    printf("bare step, same body and shapes (best of %d blocks of %d): Box2D %.3f us, Chipmunk2D %.3f us, "
           "Box2D / Chipmunk %.2f\n",
           rounds, block, 1e6 * best_b2, 1e6 * best_cp, best_b2 / best_cp);
    printf("the same Box2D world by the free step (bit for bit b2World::Step's): %.3f us, %.2f x Chipmunk2D's\n",
           1e6 * best_free, best_free / best_cp);
    printf("amph_sim_step %.3f us: %.2f x the bare Box2D step, %.2f x the bare Chipmunk2D step; amphibox's own "
           "work %.3f us a step (the step less the free step)\n",
           1e6 * best_full, best_full / best_b2, best_full / best_cp, 1e6 * (best_full - best_free));
    printf("after %d steps: Box2D's body at (%.5f, %.5f) m, Chipmunk's at (%.5f, %.5f) m; the free step's %s\n",
           rounds * block, st.x, st.y, p.x, p.y,
           fst.x == st.x && fst.y == st.y && fst.angle == st.angle ? "at Box2D's, to the bit" : "ELSEWHERE");
    for (int k = 0; k < ns; k++) {
        cpSpaceRemoveShape(sp, shape[k]);
        cpShapeFree(shape[k]);
    }
    cpSpaceRemoveBody(sp, b);
    cpBodyFree(b);
    cpSpaceFree(sp);
    amph_sim_destroy(bare);
    amph_sim_destroy(bare_free);
    amph_sim_destroy(s);
    return 0;
}
