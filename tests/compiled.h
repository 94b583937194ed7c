// SPDX-License-Identifier: MIT
// Test helpers: the sim API takes a compiled model (amph_compile), so tests
// that edit a spec compile it here on the way in.
#ifndef AMPH_TEST_COMPILED_H
#define AMPH_TEST_COMPILED_H

#include <stddef.h>
#include <stdint.h>

#include "amph_model.h"
#include "amph_sim.h"

/* Compiles m into *cm and builds a world from it; NULL (with the reason in
   *e) when either fails. */
static inline amph_sim *sim_from(const amph_spec *m, amph_model *cm, amph_err *e) {
    if (amph_compile(m, cm, e) != 0) return NULL;
    return amph_sim_create(cm, e);
}

/* The state of a fresh world of m after `seconds`: 0, or -1 (the reason
   in *e) when the model, the world or the run fails. */
static inline int state_after(const amph_spec *m, double seconds, amph_state *st, amph_err *e) {
    amph_model cm;
    amph_sim *s = sim_from(m, &cm, e);
    if (!s) return -1;
    const int rc = amph_sim_run(s, seconds, NULL, e);
    amph_sim_state(s, st);
    amph_sim_destroy(s);
    return rc == 0 ? 0 : -1;
}

/* The benchmarks' world: the default model at 34 rad/s in a 100 m pool
   (60 s at 0.042 m/s: 2.5 m, far from its ends). */
static inline void bench_model(amph_spec *m) {
    amph_spec_default(m);
    m->motor_omega = 34.0;
    m->pool_length = 100.0;
}

/* The benchmarks' bare world: m with no gravity, no water and no ground
   (so no contacts, as the floating robot has none), its feet's shapes in
   Box2D as ground.contact box2d gives them (six shapes in all), compiled
   into *cm, built, and stepped once so that the motor is on. NULL as
   sim_from. */
static inline amph_sim *bare_sim_from(const amph_spec *m, amph_model *cm, amph_err *e) {
    amph_spec bm = *m;
    bm.g = 0.0;
    bm.water_model = AMPH_WATER_NONE;
    bm.ground = 0;
    bm.contact = AMPH_CONTACT_BOX2D;
    amph_sim *s = sim_from(&bm, cm, e);
    if (s && amph_sim_step(s, e) < 0) {
        amph_sim_destroy(s);
        return NULL;
    }
    return s;
}

/* amph_experiment_point on the compiled m. */
static inline int experiment(const amph_spec *m, double settle, double measure, amph_metrics *out, amph_err *e) {
    amph_model cm;
    if (amph_compile(m, &cm, e) != 0) return -1;
    return amph_experiment_point(&cm, settle, measure, out, e);
}

/* FNV-1a over n bytes, continuing from h (start with 1469598103934665603). */
static inline uint64_t fnv(uint64_t h, const void *p, size_t n) {
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

#endif
