// SPDX-License-Identifier: MIT
// What a world takes over between two steps, row by row of the parameter
// table: every row that says it needs no rebuild is changed in the middle of
// a run (afloat, walking on the bank, or standing in the shallows, where the
// row acts) and must move what follows; a one-foot row must not touch the
// other foot's force in the step after it; a row that says no world reads it
// must change nothing; every row that says it rebuilds must change the build
// key. The table is the one place that says which rows are which: a row
// missing from this file's list of contexts fails the test by name.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amph_sim.h"
#include "compiled.h"
#include "ensure.h"

/* Where a row acts: settings on top of the defaults ("NAME VALUE; ..."). */
#define AFLOAT "motor.omega 34"
#define TORQUE "motor.mode torque"
#define TETHER "tether.on 1"
#define ADDED "water.added_mass 1"
#define JOINTED "robot.rigid 0"
/* walking on the bank beyond the far shore (10 m), feet dry */
#define BANK "robot.rigid 0; robot.start ground; robot.x0 10.5; motor.omega 45"
/* standing in the shallows of a 1 degree shore with one foot at the water's
   edge, walking: that foot goes in and out of the water */
#define EDGE_BOTH "robot.rigid 0; shore.angle 0.017453292519943295; robot.start ground; robot.x0 10.0; motor.omega 45"
#define EDGE_FRONT "robot.rigid 0; shore.angle 0.017453292519943295; robot.start ground; robot.x0 9.96; motor.omega 45"
#define EDGE_HIND "robot.rigid 0; shore.angle 0.017453292519943295; robot.start ground; robot.x0 10.04; motor.omega 45"

typedef struct takeover_case {
    const char *row;     /* a row of the table */
    const char *context; /* where it acts */
    const char *value;   /* the value it takes in the middle of the run */
    int water_force;     /* 1: it acts through one foot's water force in the very next step */
} takeover_case;

#define FOOT3(fld, ctx_both, ctx_front, ctx_hind, v, wf) \
    {"foot." fld, ctx_both, v, wf}, {"foot.front." fld, ctx_front, v, wf}, {"foot.hind." fld, ctx_hind, v, wf}

static const takeover_case k_cases[] = {
    {"motor.mode", AFLOAT, "torque", 0},
    {"motor.omega", AFLOAT, "30", 0},
    {"motor.torque", TORQUE, "2e-4", 0},
    FOOT3("cx_fwd", AFLOAT, AFLOAT, AFLOAT, "3.45", 1),
    FOOT3("cx_back", AFLOAT, AFLOAT, AFLOAT, "6.45", 1),
    FOOT3("cy_fwd", AFLOAT, AFLOAT, AFLOAT, "2.4", 1),
    FOOT3("cy_back", AFLOAT, AFLOAT, AFLOAT, "2.4", 1),
    FOOT3("cl", AFLOAT, AFLOAT, AFLOAT, "0.5", 1),
    FOOT3("wet_friction", EDGE_BOTH, EDGE_FRONT, EDGE_HIND, "0.05", 0),
    FOOT3("dry_time", EDGE_BOTH, EDGE_FRONT, EDGE_HIND, "0", 0),
    {"water.added_mass", AFLOAT, "1", 0},
    {"water.cv", AFLOAT "; " ADDED, "3", 0},
    {"water.omega", AFLOAT "; water.model potential", "20", 0},
    {"water.fixed_area", AFLOAT, "1", 0},
    {"tether.on", AFLOAT, "1", 0},
    {"tether.omega", AFLOAT "; " TETHER, "5", 0},
    {"tether.zeta", AFLOAT "; " TETHER, "0.2", 0},
    {"world.g", AFLOAT, "5", 0},
    {"ground.stiffness", BANK, "5e7", 0},
    {"ground.damping", BANK, "2e-3", 0},
    {"ground.presliding", BANK, "1e-4", 0},
    {"sim.dt", AFLOAT, "5e-4", 0},
    {"sim.vel_iters", AFLOAT "; " JOINTED "; sim.hinges box2d", "30", 0},
    {"sim.hinges", AFLOAT "; " JOINTED, "box2d", 0},
    {"sim.pos_iters", BANK "; ground.contact box2d", "1", 0},
    {"sim.ground_substeps", BANK, "4", 0},
};
#define NCASES (sizeof k_cases / sizeof k_cases[0])

/* Sets one row from text (an enum by its choice's name, else a number, SI). */
static int set_row(amph_spec *m, const char *name, const char *value) {
    const amph_param *p = amph_param_find(name);
    if (!p) {
        fprintf(stderr, "  no row '%s'\n", name);
        return -1;
    }
    double v;
    if (p->kind == AMPH_ENUM) {
        int k = amph_param_choice(p, value);
        if (k < 0) return -1;
        v = k;
    } else {
        char *end;
        v = strtod(value, &end);
        if (end == value || *end) return -1;
    }
    amph_err e;
    if (amph_param_set(m, p, v, &e) != 0) {
        fprintf(stderr, "  %s\n", e.msg);
        return -1;
    }
    return 0;
}

/* Applies "NAME VALUE; NAME VALUE; ..." to m. */
static int set_all(amph_spec *m, const char *settings) {
    char buf[512];
    snprintf(buf, sizeof buf, "%s", settings);
    for (char *save = NULL, *item = strtok_r(buf, ";", &save); item; item = strtok_r(NULL, ";", &save)) {
        char name[96], value[96];
        if (sscanf(item, " %95s %95s", name, value) != 2 || set_row(m, name, value) != 0) return -1;
    }
    return 0;
}

/* Steps after the hand-over that are compared. */
#define AFTER_STEPS 300

/* A run of `before` s under m0, then m1 handed to the world (which must take
   it without a rebuild), then AFTER_STEPS steps, the state after each into
   st[]. 0 or -1. */
static int run_handed_over(const amph_spec *m0, const amph_spec *m1, double before, amph_state *st) {
    amph_model c0, c1;
    amph_err e;
    amph_sim *s = sim_from(m0, &c0, &e);
    int rc = s ? 0 : -1;
    if (rc == 0) rc = amph_sim_run(s, before, NULL, &e);
    if (rc == 0) rc = amph_compile(m1, &c1, &e);
    if (rc == 0 && c1.build_key != c0.build_key) {
        snprintf(e.msg, sizeof e.msg, "the change made a model of another build");
        rc = -1;
    }
    if (rc == 0) rc = amph_sim_update(s, &c1, &e);
    for (int k = 0; k < AFTER_STEPS && rc == 0; k++) {
        rc = amph_sim_step(s, &e);
        amph_sim_state(s, &st[k]);
    }
    if (rc != 0) fprintf(stderr, "  %s\n", e.msg);
    amph_sim_destroy(s);
    return rc;
}

static int forces_equal(const amph_foot_forces *a, const amph_foot_forces *b) {
    return a->fx == b->fx && a->fy == b->fy;
}

/* The first step after which the two runs' foot forces differ, or -1. */
static int first_force_change(const amph_state *a, const amph_state *b) {
    for (int k = 0; k < AFTER_STEPS; k++)
        if (!forces_equal(&a[k].front, &b[k].front) || !forces_equal(&a[k].hind, &b[k].hind)) return k;
    return -1;
}

AMPH_TEST(sim, every_step_row_is_taken_over_mid_run) {
    /* Every row that needs no rebuild, changed at t = 0.3 s where it acts,
       moves the 0.3 s that follow (bit for bit against the same run without
       the change); a one-foot row of the water's coefficients leaves the
       other foot's force in the next step exactly as it was. */
    int checked = 0, missing = 0, failed = 0;
    for (size_t i = 0; i < amph_param_count(); i++) {
        const amph_param *p = amph_param_at(i);
        if (p->rebuild || p->no_world) continue;
        const takeover_case *tc = NULL;
        for (size_t k = 0; k < NCASES && !tc; k++)
            if (strcmp(k_cases[k].row, p->name) == 0) tc = &k_cases[k];
        if (!tc) {
            fprintf(stderr, "  %s: needs no rebuild, but this test has no context for it\n", p->name);
            missing++;
            continue;
        }
        amph_spec m0;
        amph_spec_default(&m0);
        ENSURE(set_all(&m0, tc->context) == 0);
        amph_spec m1 = m0;
        ENSURE(set_row(&m1, tc->row, tc->value) == 0);
        ENSURE(memcmp(&m0, &m1, sizeof m0) != 0);
        static amph_state same[AFTER_STEPS], changed[AFTER_STEPS];
        ENSURE(run_handed_over(&m0, &m0, 0.3, same) == 0);
        ENSURE(run_handed_over(&m0, &m1, 0.3, changed) == 0);
        if (memcmp(same, changed, sizeof same) == 0) {
            fprintf(stderr, "  %s = %s at t = 0.3 s (%s): the run that follows is unchanged\n", tc->row, tc->value,
                    tc->context);
            failed++;
        }
        const int foot = amph_param_foot_of(p);
        if (tc->water_force && foot >= 0) {
            /* until the first step whose forces differ the two runs are in
               the same state, so there only the row's own foot may differ */
            const int k = first_force_change(same, changed);
            const amph_foot_forces *other_a = foot == AMPH_FRONT ? &same[k].hind : &same[k].front;
            const amph_foot_forces *other_b = foot == AMPH_FRONT ? &changed[k].hind : &changed[k].front;
            if (k < 0 || !forces_equal(other_a, other_b)) {
                fprintf(stderr, "  %s: the first force it changed (step %d) was the other foot's\n", tc->row, k);
                failed++;
            }
        }
        checked++;
    }
    fprintf(stderr, "  %d rows taken over mid-run, %d without a context, %d not taken\n", checked, missing, failed);
    ENSURE(missing == 0 && failed == 0 && checked >= 30);
}

/* A value of row p other than its default, in its range. */
static double another_value(const amph_param *p) {
    if (p->kind == AMPH_ENUM || p->kind == AMPH_BOOL || p->kind == AMPH_INT) {
        double v = p->def + 1.0 > p->max ? p->min : p->def + 1.0;
        if (p->kind == AMPH_ENUM && strstr(p->name, "shape") && v == AMPH_SHAPE_FILE) v = AMPH_SHAPE_D_REVERSED;
        return v;
    }
    double v = p->def != 0.0 ? p->def * 1.1 : p->min + 0.1 * (p->max - p->min);
    return v <= p->max ? v : p->def * 0.9;
}

AMPH_TEST(sim, rebuild_rows_change_the_build_key) {
    /* The build key is what tells a world to rebuild: every row that says
       it rebuilds changes it, every other row leaves it as it was. */
    amph_spec m0;
    amph_spec_default(&m0);
    const uint64_t k0 = amph_build_key(&m0);
    int bad = 0;
    for (size_t i = 0; i < amph_param_count(); i++) {
        const amph_param *p = amph_param_at(i);
        amph_spec m = m0;
        amph_err e;
        ENSURE(amph_param_set(&m, p, another_value(p), &e) == 0);
        const int moved = amph_build_key(&m) != k0;
        if (moved != (p->rebuild != 0)) {
            fprintf(stderr, "  %s: rebuild %d in the table, but the build key %s\n", p->name, p->rebuild,
                    moved ? "moved" : "stayed");
            bad++;
        }
    }
    ENSURE(bad == 0);
}

AMPH_TEST(sim, no_world_rows_change_no_run) {
    /* A row that says no world reads it, changed in the middle of a run,
       leaves every sample of what follows bit for bit as it was. */
    int n = 0;
    for (size_t i = 0; i < amph_param_count(); i++) {
        const amph_param *p = amph_param_at(i);
        if (!p->no_world) continue;
        ENSURE(!p->rebuild);
        amph_spec m0;
        amph_spec_default(&m0);
        m0.motor_omega = 34.0;
        amph_spec m1 = m0;
        amph_err e;
        ENSURE(amph_param_set(&m1, p, another_value(p), &e) == 0);
        static amph_state sa[AFTER_STEPS], sb[AFTER_STEPS];
        ENSURE(run_handed_over(&m0, &m0, 0.2, sa) == 0);
        ENSURE(run_handed_over(&m0, &m1, 0.2, sb) == 0);
        const int eq = memcmp(sa, sb, sizeof sa) == 0;
        if (!eq) fprintf(stderr, "  %s: no world should read it, but the run moved\n", p->name);
        ENSURE(eq);
        n++;
    }
    ENSURE(n >= 4);
}

AMPH_TEST(sim, a_foot_stays_wet_for_its_dry_time_from_leaving_the_water) {
    /* The wet timer runs from the event that starts it, the foot leaving
       the water, not from t = 0: walking at a 1 degree shore's edge, the
       hind foot goes in and out of the water; at every step it is wet
       exactly while it is in the water or less than foot.hind.dry_time
       (0.05 s) after it was last in it. */
    amph_spec m;
    amph_spec_default(&m);
    ENSURE(set_all(&m, EDGE_HIND) == 0);
    m.foot[AMPH_FOOT_HIND].dry_time = 0.05;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    double last_in = -INFINITY;
    int exits = 0, dried = 0, wet_out = 0, was_in = 0;
    for (int k = 0; k < 3000; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        amph_state st;
        amph_sim_state(s, &st);
        const int in = st.hind.fy_buoy > 0.0;
        if (in) last_in = st.t;
        exits += was_in && !in;
        was_in = in;
        const int want = in || st.t < last_in + 0.05;
        if ((st.hind.wet > 0.5) != want) {
            fprintf(stderr, "  t = %.3f s: wet %g, in the water %d, last in it at %.3f s\n", st.t, st.hind.wet, in,
                    last_in);
            amph_sim_destroy(s);
            ENSURE(0);
        }
        wet_out += !in && want;
        dried += !in && !want && isfinite(last_in);
    }
    amph_sim_destroy(s);
    fprintf(stderr, "  3 s: the hind foot left the water %d times; out of it %d steps wet, %d dry again\n", exits,
            wet_out, dried);
    /* the case was one that tests it: the foot left the water, stayed wet
       out of it, and dried again */
    ENSURE(exits >= 1 && wet_out >= 1 && dried >= 1);
}
