// SPDX-License-Identifier: MIT
// Determinism pinned, as Box2D's own determinism test does: the state of a
// fixed run, and the CSV of a fixed sweep on one thread and on several, hash
// to values written here. A change that moves any result by one bit fails
// it; when a change is meant to move results, run this suite, check the new
// results by the other tests, and write the new hashes here. The values were
// first taken from the code before the compiled model was introduced, and
// the refactor left them unchanged. The state hash changed twice since, when
// amph_foot_forces gained its fy_added field and amph_state its tether_fx
// (the bytes of amph_state, not the physics: the sweep's hash, and every
// other suite, stayed the same). The sweep's hash changed once, when its
// CSV gained the status column (its numbers stayed the same: the README's
// excerpt and tables, compared to their digits, did not move). Both changed
// when the paper model's forces moved to the leg lines (the physics, on
// purpose), and the state's once more when amph_foot_forces gained the
// ground contact's fields (its bytes again: the sweep's hash stayed). Both
// changed again when the eccentric's step lost two of its three sin/cos
// calls and solved its push in closed form instead of six rounds (the
// performance work): results moved in their last digits, the demo sweep's
// columns by 5e-6 relative at most, and no other suite noticed; the
// state's once more when the frame's angle's cos and sin were turned from
// the last step's instead of taken afresh (the sweep's printed digits stayed);
// and the state's when amph_foot_forces gained the ground's normal push and
// friction on each foot (its bytes: zeros afloat; the sweep's hash stayed);
// and the state's when it gained the shallows' fields (in_water, gap,
// bottom_factor: 1, inf, 1 afloat) and amph_sample its `crossed` (0
// afloat): a 10 s trace at 1 kHz was the same to
// every digit, and the sweep's hash stayed); and the state's when it
// gained the potential model's radiation fields (fx_rad, fy_rad, fx_drift,
// fx_added: zeros under the paper model; the sweep's hash stayed), and when
// amph_sample gained the drag's and the waves' horizontal sums (the trace's
// bytes; the sweep's hash stayed).
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "compiled.h"
#include "ensure.h"
#include "file_sink.h"
#include "amph_units.h"
#include "sweep.h"

/* 10 s at 34 rad/s, default model: every sample of the trace and the final
   state. */
static uint64_t state_hash(void) {
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = 34.0;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    if (!s) return 0;
    amph_trace tr = {0};
    uint64_t h = 1469598103934665603ull;
    if (amph_sim_run(s, 10.0, &tr, &e) == 0) {
        h = fnv(h, tr.s, tr.n * sizeof tr.s[0]);
        amph_state st;
        amph_sim_state(s, &st);
        h = fnv(h, &st, sizeof st);
    } else {
        h = 0;
    }
    amph_trace_free(&tr);
    amph_sim_destroy(s);
    return h;
}

AMPH_TEST(determinism, state_of_a_fixed_run) {
    uint64_t h = state_hash();
    if (h != 0x034ab8f8f75e7500ull) fprintf(stderr, "  state hash 0x%016llx\n", (unsigned long long)h);
    ENSURE(h == 0x034ab8f8f75e7500ull);
}

/* Collects written bytes into a hash. */
typedef struct hash_sink {
    uint64_t h;
} hash_sink;

static int hash_write(void *ctx, const void *data, size_t n) {
    hash_sink *hs = ctx;
    hs->h = fnv(hs->h, data, n);
    return 0;
}

static uint64_t sweep_hash(int threads) {
    amph_spec m;
    amph_spec_default(&m);
    amph_sweep_def def = amph_sweep_default_def();
    def.param = amph_param_find("motor.omega");
    def.from = 30.0, def.to = 36.0, def.step = 0.5;
    def.settle = 2.0, def.measure = 3.0;
    def.threads = threads;
    amph_sweep_result res;
    amph_err e;
    if (amph_sweep_run(&m, &def, &res, &e) != 0) return 0;
    hash_sink hs = {1469598103934665603ull};
    amph_sink sink = {hash_write, NULL, NULL, NULL, &hs};
    int rc = amph_sweep_write_csv(&res, NULL, &sink);
    amph_sweep_result_free(&res);
    return rc == 0 ? hs.h : 0;
}

AMPH_TEST(determinism, sweep_csv_on_one_and_three_threads) {
    uint64_t one = sweep_hash(1), three = sweep_hash(3);
    if (one != 0xd02fc38f65bcf977ull || three != one)
        fprintf(stderr, "  sweep hash 0x%016llx (1 thread), 0x%016llx (3 threads)\n", (unsigned long long)one,
                (unsigned long long)three);
    ENSURE(three == one);
    ENSURE(one == 0xd02fc38f65bcf977ull);
}

/* A rectangle foot fallen on the pool's floor (no water), three of its four
   corners in the foam: its com_x after 0.5 s. The stack under the step is
   filled with `fill` first, so that a contact that read a point it never
   computed would differ from fill to fill (it did: the level floor's quick
   path left one corner unset when all corners but one were under). */
static __attribute__((noinline)) void poison_stack(unsigned char fill) {
    volatile unsigned char junk[1 << 16];
    for (size_t i = 0; i < sizeof junk; i++) junk[i] = (unsigned char)(fill + i * 131u);
}

static double fallen_rectangle(unsigned char fill, amph_err *e) {
    amph_spec m;
    amph_spec_default(&m);
    amph_outline o;
    double none;
    if (amph_param_parse(amph_param_find("water.model"), "none", &none, e) != 0 ||
        amph_param_set(&m, amph_param_find("water.model"), none, e) != 0 ||
        amph_outline_parse_inline("0 -10, 6 -10, 6 10, 0 10", "rect", &o, e) != 0 ||
        amph_spec_set_foot_outline(&m, 0, &o, "0 -10, 6 -10, 6 10, 0 10", e) != 0)
        return NAN;
    amph_model cm;
    if (amph_compile(&m, &cm, e) != 0) return NAN;
    amph_sim *s = amph_sim_create(&cm, e);
    if (!s) return NAN;
    double x = NAN;
    poison_stack(fill);
    if (amph_sim_run(s, 0.5, NULL, e) == 0) {
        amph_state st;
        amph_sim_state(s, &st);
        x = st.com_x;
    }
    amph_sim_destroy(s);
    return x;
}

AMPH_TEST(determinism, a_foot_in_the_foam_reads_only_what_it_computed) {
    amph_err e = {{0}};
    const double a = fallen_rectangle(0x00, &e), b = fallen_rectangle(0x5a, &e), c = fallen_rectangle(0xff, &e);
    if (!(a == b && b == c)) fprintf(stderr, "  com_x %.17g, %.17g, %.17g (%s)\n", a, b, c, e.msg);
    ENSURE(isfinite(a));
    ENSURE(a == b && b == c);
    /* on the floor, left of where it started (it fell over backward) */
    ENSURE(a < -0.1);
}
