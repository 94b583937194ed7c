// SPDX-License-Identifier: MIT
// The simulation against analytic limits: static draft, conservation of the
// centre of mass without external forces, the torque needed to lift the
// eccentric over the top, determinism, and a clear error when it blows up.
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <stdint.h>
#include <string.h>

#include "amph_modes.h"
#include "amph_sim.h"
#include "compiled.h"
#include "ensure.h"

static amph_spec defaults(void) {
    amph_spec m;
    amph_spec_default(&m);
    return m;
}

/* The robot in vacuum: no gravity, no water, no ground. */
static amph_spec vacuum(void) {
    amph_spec m = defaults();
    m.g = 0.0;
    m.water_model = AMPH_WATER_NONE;
    m.ground = 0;
    return m;
}

AMPH_TEST(sim, static_draft) {
    /* Motor still: the mean draft of the two feet is m_tot / (2 rho L_p r2,eq)
       = 0.0075 / (2*1000*0.09*5.49779e-3) = 7.5788 mm (eqs 19, 42-43). */
    amph_spec m = defaults();
    m.motor_omega = 0.0;
    amph_err e;
    amph_model s_cm;
    amph_sim *s = sim_from(&m, &s_cm, &e);
    ENSURE(s != NULL);
    ENSURE(amph_sim_run(s, 3.0, NULL, &e) == 0);
    amph_state st;
    amph_sim_state(s, &st);
    double draft = -0.5 * (st.front.y_low + st.hind.y_low);
    amph_sim_destroy(s);
    ENSURE_NEAR(draft, 7.58e-3, 0.02 * 7.58e-3);
    ENSURE_NEAR(draft, 7.5788e-3, 0.002 * 7.5788e-3); /* and close to the formula itself */
}

AMPH_TEST(sim, rectangular_feet_float_at_their_closed_form_draft) {
    /* Geometric water model, rect feet (pi r2 / 4 = 5.4978 mm wide, 20 mm
       tall, 90 mm long): Archimedes on the cut outline holds 7.5 g when
       m_tot = 2 rho L_p w d, so d = 0.0075 / (2*1000*0.09*5.4978e-3) =
       7.5788 mm, the paper's cuboid draft (the rect is that cuboid); the
       mean of the two feet (the robot tilts a little: its centre of mass is
       forward of the middle) to 0.1 %. */
    amph_spec m = defaults();
    m.motor_omega = 0.0;
    m.water_model = AMPH_WATER_GEOMETRIC;
    m.foot[0].shape = m.foot[1].shape = AMPH_SHAPE_RECT;
    amph_err e;
    amph_model cm;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    ENSURE(amph_sim_run(s, 3.0, NULL, &e) == 0);
    amph_state st;
    amph_sim_state(s, &st);
    amph_sim_destroy(s);
    const double draft = -0.5 * (st.front.y_low + st.hind.y_low);
    fprintf(stderr, "  rect feet: draft %.5f mm, pitch %.4f deg\n", 1e3 * draft, st.pitch * 180.0 / M_PI);
    ENSURE_NEAR(draft, 7.5788e-3, 1e-3 * 7.5788e-3);
}

static double static_pitch(int force_point) {
    amph_spec m = defaults();
    m.motor_omega = 0.0;
    m.force_point = force_point;
    amph_err e;
    amph_model cm;
    amph_sim *s = sim_from(&m, &cm, &e);
    if (!s || amph_sim_run(s, 3.0, NULL, &e) != 0) return NAN;
    amph_state st;
    amph_sim_state(s, &st);
    amph_sim_destroy(s);
    return st.pitch;
}

AMPH_TEST(sim, floats_level_with_the_forces_on_the_legs) {
    /* water.force_point leg: the only tilt left is the feet's mass, 2.97 mm
       forward of their legs, which puts the centre of mass x_G = 0.3169 mm
       ahead of the middle (model.lumped_geometry). Level, the two
       buoyancies of m g / 2 then turn the robot nose down by m g x_G =
       0.073575 * 3.169e-4 = 2.3316e-5 N*m against the pitch stiffness of
       eq 35 with the forces at the feet's bottoms: 4.8540 * (0.042183^2 +
       0.042817^2) - 0.073575 * (0.059421 + 0.0075788) = 0.012607 N*m/rad,
       so -1.849e-3 rad = -0.106 degrees (the linear estimate, to 3 %).
       At the cuboid's centroid, 2.75 mm forward of the legs, the buoyancy
       tilts it the other way, nose up by about 0.8 degrees. */
    const double leg = static_pitch(AMPH_FORCE_LEG), centroid = static_pitch(AMPH_FORCE_CENTROID);
    fprintf(stderr, "  static pitch: leg %.4f deg, centroid %.4f deg\n", leg * 180.0 / M_PI, centroid * 180.0 / M_PI);
    ENSURE_NEAR(leg, -1.849e-3, 0.03 * 1.849e-3);
    ENSURE_RANGE(centroid * 180.0 / M_PI, 0.6, 1.0);
}

AMPH_TEST(sim, centre_of_mass_kept_without_forces) {
    /* No gravity, no water, no ground: only internal forces act, so the
       system's centre of mass stays put while the eccentric spins. The motor
       axis itself swings: the eccentric alone would move it by
       m_p r_p / m_tot = 0.7*25/7.5 = 2.33 mm, more as the frame turns. */
    amph_spec m = vacuum();
    m.motor_omega = 34.0;
    amph_err e;
    amph_model s_cm;
    amph_sim *s = sim_from(&m, &s_cm, &e);
    ENSURE(s != NULL);
    amph_state st;
    amph_sim_state(s, &st);
    const double x0 = st.com_x, y0 = st.com_y;
    double worst = 0.0, worst_y = 0.0, axis_min = INFINITY, axis_max = -INFINITY;
    for (int k = 0; k < 5000; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        amph_sim_state(s, &st);
        worst = fmax(worst, fabs(st.com_x - x0));
        worst_y = fmax(worst_y, fabs(st.com_y - y0));
        if (st.body_x < axis_min) axis_min = st.body_x;
        if (st.body_x > axis_max) axis_max = st.body_x;
    }
    amph_sim_destroy(s);
    fprintf(stderr, "  centre of mass moved %.3g m in x, %.3g m in y over 5 s\n", worst, worst_y);
    /* measured: 1.7e-7 m and 1.4e-7 m (float positions in Box2D) */
    ENSURE_SMALL(worst, 1e-6);
    ENSURE_SMALL(worst_y, 1e-6);
    ENSURE(axis_max - axis_min > 2.0 * 2.0e-3); /* the frame did swing */
}

/* Largest eccentric angle reached (relative to its start) from rest. */
static double torque_swing(double tau, double seconds, int *err) {
    amph_spec m = defaults();
    m.motor_mode = AMPH_MOTOR_TORQUE;
    m.motor_torque = tau;
    m.motor_omega0 = 0.0;
    amph_err e;
    amph_model s_cm;
    amph_sim *s = sim_from(&m, &s_cm, &e);
    if (!s) {
        *err = 1;
        return 0.0;
    }
    double top = 0.0;
    amph_state st;
    for (double t = 0.0; t < seconds; t += m.dt) {
        if (amph_sim_step(s, &e) < 0) {
            *err = 1;
            break;
        }
        amph_sim_state(s, &st);
        double a = st.rotor_angle - m.rotor_angle0;
        if (a > top) top = a;
    }
    amph_sim_destroy(s);
    return top;
}

AMPH_TEST(sim, torque_over_the_top) {
    /* From rest, hanging down, a constant torque lifts the eccentric over the
       top only if tau*pi >= 2 m_p g r_p: tau >= 2*0.7e-3*9.81*0.025/pi
       = 1.0929e-4 N*m. */
    int err = 0;
    double below = torque_swing(1.0e-4, 8.0, &err);
    ENSURE(!err);
    ENSURE(below < M_PI);         /* never reaches the top */
    /* but swings well up: on a fixed frame to 1.364 rad, where
       tau*theta = m_p g r_p (1 - cos theta); the floating frame gives way a
       little and takes some of the work */
    ENSURE_RANGE(below, 1.0, 1.364 + 0.05);
    double above = torque_swing(1.3e-4, 8.0, &err);
    ENSURE(!err);
    ENSURE(above > 2.0 * M_PI);   /* completes at least one turn */
}

static uint64_t run_hash(void) {
    amph_spec m = defaults();
    m.motor_omega = 30.0;
    amph_err e;
    amph_model s_cm;
    amph_sim *s = sim_from(&m, &s_cm, &e);
    if (!s) return 0;
    amph_trace tr = {0};
    uint64_t h = 1469598103934665603ull;
    if (amph_sim_run(s, 2.0, &tr, &e) == 0) h = fnv(h, tr.s, tr.n * sizeof tr.s[0]);
    amph_trace_free(&tr);
    amph_sim_destroy(s);
    return h;
}

AMPH_TEST(sim, deterministic) {
    uint64_t a = run_hash(), b = run_hash();
    ENSURE(a != 0 && a == b);
}

AMPH_TEST(sim, blow_up_is_an_error) {
    /* An explicit added mass ten times the foot's share of the robot makes
       the step unstable (eq 22 with c_V = 10 gives 10.7 g per foot against
       3.75 g): the run must stop with a message, not produce numbers. */
    amph_spec m = defaults();
    m.added_mass = 1;
    m.water_cv = 10.0;
    amph_err e;
    amph_model s_cm;
    amph_sim *s = sim_from(&m, &s_cm, &e);
    ENSURE(s != NULL);
    int rc = amph_sim_run(s, 5.0, NULL, &e);
    amph_sim_destroy(s);
    ENSURE(rc < 0);
    ENSURE(strstr(e.msg, "blew up") != NULL);
}

AMPH_TEST(sim, metrics_whole_periods) {
    /* At 20 rad/s a 10 s window holds floor(10*20/(2 pi)) = 31 whole turns. */
    amph_spec m = defaults();
    m.motor_omega = 20.0;
    amph_metrics r;
    amph_err e;
    ENSURE(experiment(&m, 2.0, 10.0, &r, &e) == 0);
    ENSURE(r.periods == 31);
    ENSURE_NEAR(r.t1 - r.t0, 31 * 2.0 * M_PI / 20.0, 0.01);
    ENSURE_NEAR(r.omega_mean, 20.0, 0.01 * 20.0);
    ENSURE(r.speed > 0.0);
    /* the definition, with Table 1's 7.5 g (metrics.figures_of_a_known_trace
       checks it on a trace worked out by hand) */
    ENSURE_NEAR(r.cot, r.power / (7.5e-3 * 9.81 * r.speed), 1e-9 * fabs(r.cot));
}

#include "amph_bridge.h"
#include "amph_robot.h"
#include "amph_sim_internal.h"

/* Kinetic energy of frame and eccentric, J (white box: the frame as Box2D
   carries it, the eccentric's mass at the axis replaced by the real one). */
static double kinetic_energy(const amph_sim *s) {
    amph_body_state b;
    amph_bw_body(s->w, s->top, &b);
    double ax, ay;
    amph_bw_point_velocity(s->w, s->top, b.x, b.y, &ax, &ay);
    const double m = s->cm.geom.m_rotor, ex = ax + s->u[0], ey = ay + s->u[1];
    return 0.5 * s->top_mass * (b.vx * b.vx + b.vy * b.vy) + 0.5 * s->top_inertia * b.w * b.w -
           0.5 * m * (ax * ax + ay * ay) + 0.5 * m * (ex * ex + ey * ey) +
           0.5 * s->rotor_inertia * (b.w + s->theta_dot) * (b.w + s->theta_dot);
}

AMPH_TEST(sim, motor_work_becomes_kinetic_energy) {
    /* In vacuum (no gravity, water or ground) a constant torque from rest:
       every joule the motor puts in must show as kinetic energy of frame and
       eccentric. Box2D's own joint would lose (omega dt)^2 of the eccentric's
       energy every step (88 % of the work here); the tolerance is 2 %. */
    amph_spec m = vacuum();
    m.motor_mode = AMPH_MOTOR_TORQUE;
    m.motor_torque = 5e-5;
    amph_err e;
    amph_model s_cm;
    amph_sim *s = sim_from(&m, &s_cm, &e);
    ENSURE(s != NULL);
    double work = 0.0;
    amph_state st;
    for (int k = 0; k < 1000; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        amph_sim_state(s, &st);
        work += st.motor_power * m.dt;
    }
    double ke = kinetic_energy(s);
    amph_sim_destroy(s);
    /* after 1 s the eccentric turns at about 130 rad/s: tau t / I_A roughly */
    ENSURE(st.rotor_speed > 100.0);
    fprintf(stderr, "  kinetic energy %.6g J for %.6g J of motor work (%+.2f %%)\n", ke, work, 100.0 * (ke / work - 1));
    ENSURE_NEAR(ke, work, 0.01 * work);
}

AMPH_TEST(sim, update_refuses_a_model_of_another_build) {
    /* The world steps under its own model only: a model whose motor speed
       differs (a row that may change between steps) is taken over whole by
       amph_sim_update, one whose foot differs is refused with a message
       saying to rebuild, and the world keeps the model it had. */
    amph_spec m = defaults();
    amph_model a, b, c;
    amph_err e;
    amph_sim *s = sim_from(&m, &a, &e);
    ENSURE(s != NULL);
    m.motor_omega = 31.0;
    ENSURE(amph_compile(&m, &b, &e) == 0 && b.build_key == a.build_key);
    ENSURE(amph_sim_update(s, &b, &e) == 0);
    ENSURE(amph_sim_step(s, &e) == 0);
    ENSURE(memcmp(amph_sim_model(s), &b, sizeof b) == 0);
    m.foot[0].r1 = m.foot[1].r1 = 0.012;
    ENSURE(amph_compile(&m, &c, &e) == 0 && c.build_key != a.build_key);
    ENSURE(amph_sim_update(s, &c, &e) < 0 && strstr(e.msg, "another build") && strstr(e.msg, "rebuild"));
    ENSURE(memcmp(amph_sim_model(s), &b, sizeof b) == 0);
    amph_sim_destroy(s);
}

AMPH_TEST(sim, scene_lerp_copies_deeply) {
    /* Two scenes of one world a step apart: the frame between them lies
       halfway for every point, in memory of its own (writing it leaves b as
       it was), and a scene too small for b takes what fits. */
    amph_spec m = defaults();
    m.motor_omega = 34.0;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    amph_scene *a = amph_scene_create(NULL), *b = amph_scene_create(NULL), *out = amph_scene_create(NULL);
    ENSURE(a && b && out);
    amph_scene_opts o = {1, 0.0, 1.0, 0.0};
    ENSURE(amph_sim_run(s, 0.5, NULL, &e) == 0);
    amph_scene_fill(s, NULL, &o, a);
    ENSURE(amph_sim_step(s, &e) == 0);
    amph_scene_fill(s, NULL, &o, b);
    ENSURE(a->npolys == b->npolys && b->npolys > 3 && b->nground == 1 && b->ground_poly[0].n == 8 && b->nwater == 1);
    amph_scene_lerp(a, b, 0.5, out);
    ENSURE(out->poly[0].p != b->poly[0].p);
    for (int i = 0; i < b->npolys; i++)
        for (int k = 0; k < b->poly[i].n; k++) {
            ENSURE_NEAR(out->poly[i].p[k].x, 0.5 * (a->poly[i].p[k].x + b->poly[i].p[k].x), 1e-15);
            ENSURE_NEAR(out->poly[i].p[k].y, 0.5 * (a->poly[i].p[k].y + b->poly[i].p[k].y), 1e-15);
        }
    ENSURE_NEAR(out->time, 0.5 * (a->time + b->time), 1e-15);
    double keep = b->poly[0].p[0].x;
    out->poly[0].p[0].x = 99.0;
    ENSURE(b->poly[0].p[0].x == keep);
    amph_scene_caps small = amph_scene_default_caps();
    small.polys = 2, small.poly_pts = 3;
    amph_scene *tiny = amph_scene_create(&small);
    ENSURE(tiny != NULL);
    amph_scene_copy(tiny, b);
    ENSURE(tiny->npolys == 2 && tiny->poly[1].n <= 3 && tiny->nground == 1);
    amph_scene_destroy(tiny);
    amph_scene_destroy(a);
    amph_scene_destroy(b);
    amph_scene_destroy(out);
    amph_sim_destroy(s);
}

AMPH_TEST(sim, chart_span_follows_the_eccentric_in_torque_mode) {
    /* Torque mode with motor.omega 0 (unused there): the strip chart spans
       two turns of the eccentric at its real speed, 4 pi / |theta'|. */
    amph_spec m = defaults();
    m.motor_mode = AMPH_MOTOR_TORQUE;
    m.motor_omega = 0.0;
    m.motor_omega0 = 30.0;
    m.motor_torque = 7e-5;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    ENSURE(amph_sim_run(s, 0.2, NULL, &e) == 0);
    amph_state st;
    amph_sim_state(s, &st);
    ENSURE(fabs(st.rotor_speed) > 10.0);
    amph_scene *sc = amph_scene_create(NULL);
    ENSURE(sc != NULL);
    amph_scene_opts o = {0, 0.0, 1.0, 0.0};
    amph_scene_fill(s, NULL, &o, sc);
    ENSURE_NEAR(sc->chart_span, 4.0 * M_PI / fabs(st.rotor_speed), 1e-12);
    amph_scene_destroy(sc);
    amph_sim_destroy(s);
}

AMPH_TEST(sim, bridge_checks_its_indices) {
    /* Creation functions return the index of what they made, counted from
       0 in their world, and refuse indices the world does not hold. */
    amph_bw *w = amph_bw_create(0.0, -9.81);
    ENSURE(w != NULL);
    ENSURE(amph_bw_add_static_body(w) == 0);
    ENSURE(amph_bw_add_body(w, 0, 0, 0, 0.01, 0, 0, 1e-7) == 1);
    const double sq[4][2] = {{-0.01, -0.01}, {0.01, -0.01}, {0.01, 0.01}, {-0.01, 0.01}};
    ENSURE(amph_bw_add_polygon(w, 1, sq, 4, 0.5, 0) == 0);
    ENSURE(amph_bw_add_circle(w, 1, 0, 0, 0.01, 0.5, 0) == 1);
    ENSURE(amph_bw_add_polygon(w, 0, sq, 4, 0.5, 0) == 2);
    ENSURE(amph_bw_add_polygon(w, 2, sq, 4, 0.5, 0) < 0);  /* no body 2 */
    ENSURE(amph_bw_add_polygon(w, -1, sq, 4, 0.5, 0) < 0);
    ENSURE(amph_bw_add_polygon(w, 1, sq, 2, 0.5, 0) < 0);  /* too few points */
    ENSURE(amph_bw_add_circle(w, 1, 0, 0, 0.0, 0.5, 0) < 0); /* no radius */
    ENSURE(amph_bw_add_hinge(w, 1, 1, 0, 0) < 0);            /* a body to itself */
    ENSURE(amph_bw_add_hinge(w, 0, 3, 0, 0) < 0);            /* no body 3 */
    ENSURE(amph_bw_add_hinge(w, 0, 1, 0, 0) == 0);
    ENSURE(amph_bw_add_static_box(w, 0, -1, 0.0, 0.5, 0.5) < 0);
    amph_bw_destroy(w);
}

/* Angular momentum of frame and eccentric about the system's centre of mass
   (white box, as kinetic_energy), kg*m^2/s. */
static double angular_momentum(const amph_sim *s) {
    amph_body_state b;
    amph_bw_body(s->w, s->top, &b);
    double ax, ay, ex, ey;
    amph_bw_point_velocity(s->w, s->top, b.x, b.y, &ax, &ay);
    amph_sim_eccentric(s, &ex, &ey);
    amph_state st;
    amph_sim_state(s, &st);
    const double mp = s->cm.geom.m_rotor;
    /* Box2D's body holds the frame plus m_p at the axis: take the point mass
       at the axis out, put it back at the eccentric with its real velocity */
    double L = s->top_inertia * b.w + s->top_mass * ((b.cx - st.com_x) * b.vy - (b.cy - st.com_y) * b.vx);
    L -= mp * ((b.x - st.com_x) * ay - (b.y - st.com_y) * ax);
    const double evx = ax + s->u[0], evy = ay + s->u[1];
    L += mp * ((ex - st.com_x) * evy - (ey - st.com_y) * evx) + s->rotor_inertia * (b.w + s->theta_dot);
    return L;
}

AMPH_TEST(sim, motor_reaction_keeps_angular_momentum) {
    /* In vacuum the motor's torque on the eccentric comes back on the frame:
       the robot's angular momentum about its centre of mass stays at zero
       while the eccentric spins up and runs. Without the reaction it would
       grow by the eccentric's own, m_p r_p^2 omega = 1.49e-5 kg*m^2/s at
       34 rad/s, within the first step. The start itself (step 0, the
       eccentric jumping from rest to 34 rad/s) settles its books in the
       step after: measured from step 1 on, at most 0.12 % of the
       eccentric's own over 2 s. */
    amph_spec m = vacuum();
    m.motor_omega = 34.0;
    amph_err e;
    amph_model cm;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    const double own = m.rotor_m * m.rotor_r * m.rotor_r * 34.0;
    double worst = 0.0;
    for (int k = 0; k < 2000; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        if (k >= 1) worst = fmax(worst, fabs(angular_momentum(s)));
    }
    amph_sim_destroy(s);
    fprintf(stderr, "  angular momentum at most %.3g kg*m^2/s, %.3g of the eccentric's own\n", worst, worst / own);
    ENSURE(worst < 0.005 * own);
}

AMPH_TEST(sim, jointed_legs_keep_angular_momentum) {
    /* robot.rigid 0 in vacuum: each leg's spring at its hinge turns the leg
       one way and the top the other, so the robot's angular momentum about
       its centre of mass (the top's, as above, plus each leg body's) stays
       at zero while the eccentric spins up and shakes the legs. Without the
       reaction on the top the springs alone give the robot 2.9 times the
       eccentric's own within 2 s; measured from step 1 on, it stays within
       1.6 % of it (Box2D's joints work in floats), and 5 % is asked. */
    amph_spec m = vacuum();
    m.rigid = 0;
    m.motor_omega = 34.0;
    amph_err e;
    amph_model cm;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    ENSURE(s->nbodies == 3);
    const double own = m.rotor_m * m.rotor_r * m.rotor_r * 34.0;
    double worst = 0.0;
    for (int k = 0; k < 2000; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        if (k < 1) continue;
        amph_state st;
        amph_sim_state(s, &st);
        double L = angular_momentum(s);
        for (int i = 0; i < 2; i++) {
            amph_body_state b;
            amph_bw_body(s->w, s->foot_body[i], &b);
            L += cm.geom.I_leg_part[i] * b.w +
                 cm.geom.m_leg_part[i] * ((b.cx - st.com_x) * b.vy - (b.cy - st.com_y) * b.vx);
        }
        worst = fmax(worst, fabs(L));
    }
    amph_sim_destroy(s);
    fprintf(stderr, "  angular momentum at most %.3g kg*m^2/s, %.3g of the eccentric's own\n", worst, worst / own);
    ENSURE(worst < 0.05 * own);
}

AMPH_TEST(sim, leg_dampers_act_on_relative_motion_only) {
    /* robot.rigid 0 in vacuum, no eccentric mass, motor still, the whole
       robot set spinning rigidly at 2 rad/s. Its spin bends each leg out at
       its hinge until the spring holds the centrifugal load: about the
       hinge h, a leg of mass m and centre p spinning about the robot's
       centre C at w needs delta = ((p - h) x m w^2 (p - C)) / k_theta.
       The damper, on relative motion only, takes the swing out in a few
       tenths of a second and then does nothing: over the second second the
       spin stays within 2e-3 of one speed (measured: 8.6e-4, Box2D's joints
       in floats) and each leg's mean bend is delta to 10 % (7e-5 rad here,
       measured within 2.4 %). A damper on the leg's own speed,
       c_theta w, would bend it c_theta w / k_theta = 2.4e-3 rad more. */
    amph_spec m = vacuum();
    m.rigid = 0;
    m.rotor_m = 0.0;
    m.motor_omega = 0.0;
    m.c_theta = 2e-4; /* ten times the default: damped in 0.1 s */
    amph_err e;
    amph_model cm;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL && s->nbodies == 3);
    const double w0 = 2.0;
    amph_state st;
    amph_sim_state(s, &st);
    const int bodies[3] = {s->top, s->foot_body[0], s->foot_body[1]};
    double rel0[2];
    amph_body_state top;
    amph_bw_body(s->w, s->top, &top);
    for (int k = 0; k < 3; k++) {
        amph_body_state b;
        amph_bw_body(s->w, bodies[k], &b);
        amph_bw_set_velocity(s->w, bodies[k], -w0 * (b.cy - st.com_y), w0 * (b.cx - st.com_x), w0);
        if (k > 0) rel0[k - 1] = b.angle - top.angle;
    }
    ENSURE(amph_sim_run(s, 1.0, NULL, &e) == 0);
    /* the bend the load asks for, from the state after 1 s */
    amph_sim_state(s, &st);
    amph_bw_body(s->w, s->top, &top);
    double delta[2];
    for (int i = 0; i < 2; i++) {
        amph_body_state b;
        amph_bw_body(s->w, s->foot_body[i], &b);
        const double w2 = top.w * top.w, mi = cm.geom.m_leg_part[i];
        delta[i] = ((b.cx - b.x) * mi * w2 * (b.cy - st.com_y) - (b.cy - b.y) * mi * w2 * (b.cx - st.com_x)) /
                   m.k_theta;
    }
    double wmin = INFINITY, wmax = -INFINITY, bend[2] = {0.0, 0.0};
    const int n = 1000;
    for (int k = 0; k < n; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        amph_bw_body(s->w, s->top, &top);
        wmin = fmin(wmin, top.w), wmax = fmax(wmax, top.w);
        for (int i = 0; i < 2; i++) {
            amph_body_state b;
            amph_bw_body(s->w, s->foot_body[i], &b);
            bend[i] += (b.angle - top.angle - rel0[i]) / n;
        }
    }
    amph_sim_destroy(s);
    fprintf(stderr, "  spin %.6f..%.6f rad/s; bends %.3g and %.3g rad against %.3g and %.3g from the load\n", wmin, wmax,
            bend[0], bend[1], delta[0], delta[1]);
    ENSURE((wmax - wmin) < 2e-3 * wmax);
    for (int i = 0; i < 2; i++) ENSURE_NEAR(bend[i], delta[i], 0.1 * fabs(delta[i]) + 2e-6);
}

/* The speed and pitch range of spec m after settle 5 s, measure 5 s. */
static int swim(const amph_spec *m, amph_metrics *r) {
    amph_model cm;
    amph_err e;
    if (amph_compile(m, &cm, &e) != 0 || amph_experiment_point(&cm, 5.0, 5.0, r, &e) != 0) {
        fprintf(stderr, "  %s\n", e.msg);
        return -1;
    }
    return 0;
}

AMPH_TEST(sim, a_mirrored_robot_swims_the_mirrored_way) {
    /* The model has no hand: the robot mirrored front to back (each foot's
       outline mirrored, the eccentric turning the other way; the paper
       model's coefficients are those of the foot as it faces, so a turned
       D keeps its numbers) swims at minus the speed, its pitch range
       mirrored, to 1e-5 (Box2D works in floats: measured up to 1.2e-6). Both water models; the D, the wedge,
       and an outline from a file against its mirror image. */
    static const struct {
        int model, shape, mirror;
        double omega;
    } pairs[] = {
        {AMPH_WATER_PAPER, AMPH_SHAPE_D, AMPH_SHAPE_D_REVERSED, 34.0},
        {AMPH_WATER_GEOMETRIC, AMPH_SHAPE_D, AMPH_SHAPE_D_REVERSED, 36.0},
        {AMPH_WATER_GEOMETRIC, AMPH_SHAPE_WEDGE_FWD, AMPH_SHAPE_WEDGE_BACK, 36.0},
        {AMPH_WATER_GEOMETRIC, AMPH_SHAPE_FILE, AMPH_SHAPE_FILE, 36.0},
    };
    /* assets/feet/flat_nose.foot's outline, and its mirror (x to -x, the
       order reversed to keep it counterclockwise), m */
    static const double nose[][2] = {{0, -10}, {4, -10}, {4, 10}, {0, 10}, {-10, 0}};
    amph_outline o = {.n = 5}, om = {.n = 5};
    for (int k = 0; k < 5; k++) {
        o.p[k][0] = 1e-3 * nose[k][0], o.p[k][1] = 1e-3 * nose[k][1];
        om.p[4 - k][0] = -1e-3 * nose[k][0], om.p[4 - k][1] = 1e-3 * nose[k][1];
        o.line[k] = om.line[4 - k] = k + 1;
    }
    for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
        amph_spec a = defaults(), b;
        amph_err e;
        a.water_model = pairs[i].model;
        a.motor_omega = pairs[i].omega;
        b = a;
        b.motor_omega = -pairs[i].omega;
        if (pairs[i].shape == AMPH_SHAPE_FILE) {
            ENSURE(amph_spec_set_foot_outline(&a, -1, &o, "nose.foot", &e) == 0);
            ENSURE(amph_spec_set_foot_outline(&b, -1, &om, "nose_mirrored.foot", &e) == 0);
        } else {
            a.foot[0].shape = a.foot[1].shape = pairs[i].shape;
            b.foot[0].shape = b.foot[1].shape = pairs[i].mirror;
        }
        amph_metrics ra, rb;
        ENSURE(swim(&a, &ra) == 0 && swim(&b, &rb) == 0);
        fprintf(stderr, "  %s %s: %+.6f against %+.6f m/s; pitch %.4f..%.4f against %.4f..%.4f deg\n",
                pairs[i].model == AMPH_WATER_PAPER ? "paper" : "geometric", amph_foot_shape_name(pairs[i].shape),
                ra.speed, rb.speed, ra.pitch_min, ra.pitch_max, rb.pitch_min, rb.pitch_max);
        ENSURE(fabs(ra.speed) > 1e-3);
        ENSURE_NEAR(rb.speed, -ra.speed, 1e-5 * fabs(ra.speed));
        ENSURE_NEAR(rb.pitch_min, -ra.pitch_max, 1e-5 * ra.pitch_amp);
        ENSURE_NEAR(rb.pitch_max, -ra.pitch_min, 1e-5 * ra.pitch_amp);
    }
}

/* The frame's pose before a step (the water forces of that step are worked
   out from it). */
static amph_body_state top_pose(const amph_sim *s) {
    amph_body_state b;
    amph_bw_body(s->w, s->top, &b);
    return b;
}

AMPH_TEST(sim, lowest_point_of_the_d_is_close_to_the_ellipse) {
    /* The frame spun in vacuum both ways through 115 degrees: each foot's
       lowest point (the lowest of its outline's convex hull, found by
       walking from the last one) must be the lowest of the D's exact
       outline (the arc x = r2 cos t, y = mid + r1 sin t, |t| <= pi/2, and
       the flat face between its ends, sampled at 20001 points) to within
       what the 64-segment outline allows: its chords lie inside the ellipse
       by r1 (1 - cos(pi/128)) = 3.0 um at most, its points outside by the
       0.04 % stretch that gives it the D's exact area (2.8 um). */
    double worst = 0.0, worst_arc = 0.0;
    for (int dir = -1; dir <= 1; dir += 2) {
        amph_spec m = vacuum();
        m.motor_omega = 0.0;
        amph_model cm;
        amph_err e;
        amph_sim *s = sim_from(&m, &cm, &e);
        ENSURE(s != NULL);
        amph_bw_set_velocity(s->w, s->top, 0.0, 0.0, 0.5 * dir);
        for (int k = 0; k < 4000; k++) {
            amph_body_state b = top_pose(s);
            ENSURE(amph_sim_step(s, &e) == 0);
            amph_state st;
            amph_sim_state(s, &st);
            const double c = cos(b.angle), sn = sin(b.angle);
            for (int i = 0; i < 2; i++) {
                const amph_foot_geom *f = &cm.geom.foot[i];
                double low = INFINITY;
                int on_arc = 0;
                for (int j = 0; j <= 20000; j++) {
                    double t = -M_PI / 2 + M_PI * j / 20000.0;
                    double lx = f->x + 0.007 * cos(t), ly = f->mid_y + f->r1 * sin(t);
                    double y = b.y + sn * lx + c * ly;
                    if (y < low) low = y, on_arc = j > 0 && j < 20000;
                }
                const double got = i == 0 ? st.front.y_low : st.hind.y_low;
                worst = fmax(worst, fabs(got - low));
                if (on_arc) worst_arc = fmax(worst_arc, fabs(got - low));
            }
        }
        amph_sim_destroy(s);
    }
    fprintf(stderr, "  lowest point within %.3g m of the exact outline's (%.3g m where it lies on the arc)\n", worst,
            worst_arc);
    ENSURE(worst_arc > 0.0); /* the arc was lowest for part of the time */
    ENSURE(worst < 6e-6);
}

AMPH_TEST(sim, forces_act_where_the_force_point_says) {
    /* Pushed down at 1.5 m/s the feet go fully under (more than 2 r1 =
       20 mm). water.force_point leg (Sections 3.2, 4): every force acts on
       the leg line at the foot's bottom, whose depth sets the forces.
       centroid: on the cuboid's mid-line, r2,eq / 2 ahead of the flat face,
       at half the submerged height, never above the top of the foot. */
    for (int mode = 0; mode < 2; mode++) {
        amph_spec m = defaults();
        m.motor_omega = 0.0;
        m.force_point = mode == 0 ? AMPH_FORCE_LEG : AMPH_FORCE_CENTROID;
        amph_model cm;
        amph_err e;
        amph_sim *s = sim_from(&m, &cm, &e);
        ENSURE(s != NULL);
        amph_bw_set_velocity(s->w, s->top, 0.0, -1.5, 0.0);
        const amph_foot_geom *f = &cm.geom.foot[0];
        double deepest = 0.0, worst = 0.0;
        for (int k = 0; k < 300; k++) {
            amph_body_state b = top_pose(s);
            ENSURE(amph_sim_step(s, &e) == 0);
            amph_state st;
            amph_sim_state(s, &st);
            const double c = cos(b.angle), sn = sin(b.angle);
            const double dx = st.front.px - b.x, dy = st.front.py - b.y;
            const double lx = c * dx + sn * dy, ly = -sn * dx + c * dy;
            const double depth = fmin(fmax(-st.front.y_low, 0.0), 2.0 * f->r1);
            deepest = fmax(deepest, -st.front.y_low);
            if (st.front.fy_buoy > 0.0) {
                worst = fmax(worst, fabs(lx - (f->x + (mode == 0 ? 0.0 : 0.5 * f->r2eq))));
                worst = fmax(worst, fabs(ly - (f->bottom_y + (mode == 0 ? 0.0 : 0.5 * depth))));
            }
        }
        amph_sim_destroy(s);
        fprintf(stderr, "  %s: deepest %.4g m; point of application within %.3g m of where it belongs\n",
                mode == 0 ? "leg" : "centroid", deepest, worst);
        ENSURE(deepest > 2.0 * f->r1); /* the cap was reached (measured 24.9 mm) */
        ENSURE(worst < 1e-12);
    }
}

AMPH_TEST(sim, free_fall_is_not_a_blow_up) {
    /* Nothing under the robot (no water, no ground): it falls as
       y = y0 - g t^2 / 2, is not called a blow-up when it passes 2 m/s, and
       stops with a message saying why once it falls faster than Box2D can
       move a body (half of 2 cm a step: 10 m/s at 1 ms, after 1.02 s). */
    amph_spec m = defaults();
    m.water_model = AMPH_WATER_NONE;
    m.ground = 0;
    m.motor_omega = 0.0;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    amph_state st;
    amph_sim_state(s, &st);
    const double y0 = st.com_y;
    ENSURE(amph_sim_run(s, 0.9, NULL, &e) == 0); /* 8.8 m/s */
    amph_sim_state(s, &st);
    /* Box2D's semi-implicit Euler falls g dt t / 2 further than the exact
       parabola: 4.4 mm of 3.97 m at 0.9 s */
    ENSURE_NEAR(y0 - st.com_y, 0.5 * 9.81 * 0.81, 2e-3 * 0.5 * 9.81 * 0.81);
    int rc = amph_sim_run(s, 1.0, NULL, &e);
    amph_sim_destroy(s);
    ENSURE(rc < 0 && strstr(e.msg, "falls at") && strstr(e.msg, "nothing holds it") && !strstr(e.msg, "blew up"));
}

AMPH_TEST(sim, run_stops_at_the_end_of_the_pool) {
    /* A pool 0.5 m long ahead of the start: at 0.041 m/s (0.49 BL/s at
       34 rad/s) the front foot (49.5 mm
       ahead of the axis) reaches it after about 11 s, the start-up included. */
    amph_spec m = defaults();
    m.motor_omega = 34.0;
    m.pool_length = 0.5;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    int rc = amph_sim_run(s, 30.0, NULL, &e);
    double t = amph_sim_time(s);
    amph_sim_destroy(s);
    ENSURE(rc < 0 && strstr(e.msg, "reached the end of the pool") && strstr(e.msg, "world.pool_length longer"));
    ENSURE_RANGE(t, 9.0, 13.0);
}

/* Pushes the history after every step; notes the centre of mass at t_mark. */
typedef struct hist_ctx {
    amph_scene_history *h;
    double t_mark, x_mark;
} hist_ctx;

static int push_history(void *ctx, const amph_sim *s, amph_err *err) {
    hist_ctx *hc = ctx;
    amph_scene_history_push(hc->h, s);
    if (fabs(amph_sim_time(s) - hc->t_mark) < 0.5e-5) {
        amph_state st;
        amph_sim_state(s, &st);
        hc->x_mark = st.com_x;
    }
    return 0;
}

AMPH_TEST(sim, history_is_bounded_by_time_not_steps) {
    /* At sim.dt 1e-5 s (150,000 steps in 1.5 s) the pictures' history still
       spans the whole run, so a still has its 1 s trail and the HUD's speed
       is the mean over the last second: (x(1.5) - x(0.5)) / 1 s. */
    amph_spec m = defaults();
    m.motor_omega = 34.0;
    m.dt = 1e-5;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    amph_scene_history *h = calloc(1, sizeof *h);
    amph_scene *sc = amph_scene_create(NULL);
    ENSURE(h && sc);
    hist_ctx hc = {h, 0.5, NAN};
    ENSURE(amph_sim_run_observed(s, 1.5, NULL, push_history, &hc, &e) == 0);
    const size_t last = (h->n - 1) % AMPH_HISTORY_LEN;
    ENSURE(h->n < AMPH_HISTORY_LEN);                 /* every sample kept: 3000, not 150,000 */
    ENSURE_NEAR(h->t[last] - h->t[0], 1.5, 1e-3);    /* the ring spans the run */
    amph_scene_opts o = {0, 1.0, 1.0, 0.0};
    amph_scene_fill(s, h, &o, sc);
    amph_state st;
    amph_sim_state(s, &st);
    const double want = (st.com_x - hc.x_mark) / 1.0 / m.L_h;
    fprintf(stderr, "  HUD speed %.5f BL/s, over the last second %.5f\n", sc->speed_bl, want);
    ENSURE(isfinite(hc.x_mark) && want > 0.1);
    ENSURE_NEAR(sc->speed_bl, want, 0.01 * want);
    ENSURE(sc->ntrails == 2 && sc->trail[0].n > 1000); /* a trail of 1 s: 2000 samples, thinned to the cap */
    amph_scene_destroy(sc);
    free(h);
    amph_sim_destroy(s);
}

AMPH_TEST(sim, box2d_profile_timers_are_off) {
    /* The bridge replaces Box2D's b2Timer with no-ops (a step spent 43 % of
       its time in them): the world's profile of a step then reads zero.
       With the library's own timer, 2000 steps of this world add up to
       some milliseconds (about 0.8 us a step). */
    amph_spec m;
    amph_spec_default(&m);
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    double total = 0.0;
    for (int k = 0; k < 2000; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        total += amph_bw_profile_step_ms(amph_sim_bridge(s));
    }
    ENSURE(total == 0.0);
    amph_sim_destroy(s);
}

/* The twist of the robot standing on the ground, legs on their springs:
   its frequency from the motion of the top after a small push (zero
   crossings of its x about its mean over 4 s), rad/s. */
static double twist_frequency(int contact) {
    amph_spec m = defaults();
    m.water_model = AMPH_WATER_NONE;
    m.start = AMPH_START_GROUND;
    m.x0 = -2.5;
    m.motor_omega = 0.0;
    m.rigid = 0;
    m.c_theta = 0.0;
    m.contact = contact;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    if (!s) return NAN;
    for (int k = 0; k < 500; k++) amph_sim_step(s, &e); /* settled on its feet */
    amph_body_state b;
    amph_bw_body(s->w, s->top, &b);
    amph_bw_set_velocity(s->w, s->top, b.vx + 0.005, b.vy, b.w); /* 5 mm/s: some 50 um of twist */
    enum { N = 4000 };
    static double xs[N];
    double mean = 0.0;
    for (int k = 0; k < N; k++) {
        if (amph_sim_step(s, &e) != 0) break;
        amph_bw_body(s->w, s->top, &b);
        xs[k] = b.x;
        mean += b.x / N;
    }
    amph_sim_destroy(s);
    double first = 0.0, last = 0.0;
    int n = 0;
    for (int k = 1; k < N; k++)
        if (xs[k - 1] < mean && xs[k] >= mean) {
            const double t = (k - 1 + (mean - xs[k - 1]) / (xs[k] - xs[k - 1])) * cm.opt.dt;
            if (n++ == 0) first = t;
            last = t;
        }
    return n > 2 ? 2.0 * M_PI * (n - 1) / (last - first) : NAN;
}

AMPH_TEST(sim, twist_on_the_ground_matches_the_linear_model) {
    /* robot.rigid 0, standing on the bank, motor still: a push sets the
       top swaying on its legs. The linear model of the same robot
       (modes' sim.twist: legs pivoting about their feet's lowest points
       L = 85 mm below the top, the springs k_theta at the top, the
       eccentric riding on it) gives 92.1 rad/s; the simulation must sway
       at it within 5 % with either contact (the foam's stick springs add a
       little give in series: measured 87.9 and 92.1 rad/s). Eq 16, with
       the legs pivoting at their ends and half of each lumped into the top,
       gives 109.4 (ground.twist). */
    amph_spec m = defaults();
    amph_modes md;
    amph_modes_compute(&m, &md);
    ENSURE_NEAR(md.sim_twist, 92.1, 0.1);
    const double foam = twist_frequency(AMPH_CONTACT_FOAM), rigid = twist_frequency(AMPH_CONTACT_BOX2D);
    fprintf(stderr, "  twist: foam %.1f rad/s, Box2D %.1f rad/s; sim.twist %.1f, ground.twist (eq 16) %.1f\n", foam,
            rigid, md.sim_twist, md.ground_twist);
    ENSURE_NEAR(foam, md.sim_twist, 0.05 * md.sim_twist);
    ENSURE_NEAR(rigid, md.sim_twist, 0.05 * md.sim_twist);
}

/* ---------------------------------------------------------------- ground */

static amph_spec on_bank(double omega) {
    amph_spec m = defaults();
    m.start = AMPH_START_GROUND;
    m.rigid = 0;
    m.bank = 10.0;
    m.x0 = 10.5; /* on the far bank, 10 m of flat ground ahead */
    m.motor_omega = omega;
    return m;
}

AMPH_TEST(sim, standing_on_foam_feet) {
    /* Motor still on the bank: the D's curved bottom sinks into the foam
       until K L_p (2/3) sqrt(2 R) d^1.5 carries half the robot (R = r2^2/r1
       = 4.9 mm, the D's radius of curvature at its bottom): d = 0.051 mm
       (to 10 %); it sticks, does not creep (under 0.01 mm in 2 s), and is
       dry. */
    amph_spec m = on_bank(0.0);
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    ENSURE(amph_sim_run(s, 0.5, NULL, &e) == 0);
    amph_state a, b;
    amph_sim_state(s, &a);
    ENSURE(amph_sim_run(s, 2.0, NULL, &e) == 0);
    amph_sim_state(s, &b);
    amph_sim_destroy(s);
    const double R = 0.007 * 0.007 / 0.01, half = 0.5 * 7.5e-3 * 9.81;
    const double d = pow(half / (1.8e7 * 0.09 * (2.0 / 3.0) * sqrt(2.0 * R)), 2.0 / 3.0);
    fprintf(stderr, "  sunk %.4f mm (foam law %.4f mm), crept %.2g mm\n", -1e3 * b.front.y_low, 1e3 * d,
            1e3 * fabs(b.com_x - a.com_x));
    ENSURE_NEAR(-b.front.y_low, d, 0.1 * d);
    ENSURE_NEAR(-b.hind.y_low, d, 0.1 * d);
    ENSURE(fabs(b.com_x - a.com_x) < 1e-5);
    ENSURE(b.front.contact == AMPH_CONTACT_STICK && b.hind.contact == AMPH_CONTACT_STICK);
    ENSURE(b.front.wet == 0.0 && b.front.fy_buoy == 0.0); /* the bank is dry: no water at all */
}

AMPH_TEST(sim, walking_on_flat_ground) {
    /* robot.rigid 0 at 45 rad/s on the bank: it walks forward (measured
       0.348 BL/s from 10 to 30 s; over 16 start angles 0.357, each run
       within about 0.06 of it: the floor here is 0.2), hopping (each foot
       in flight part of each turn, never the whole of it), never more than
       1 mm into the ground, and stays upright. */
    amph_spec m = on_bank(45.0);
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    ENSURE(amph_sim_run(s, 10.0, NULL, &e) == 0);
    amph_state st;
    amph_sim_state(s, &st);
    const double x0 = st.com_x;
    long flight = 0, steps = 0;
    double deepest = 0.0, worst_pitch = 0.0;
    for (int k = 0; k < 20000; k++) {
        ENSURE(amph_sim_step(s, &e) == 0);
        amph_sim_state(s, &st);
        flight += st.front.contact == AMPH_CONTACT_FLIGHT;
        steps++;
        deepest = fmax(deepest, fmax(-st.front.y_low, -st.hind.y_low));
        worst_pitch = fmax(worst_pitch, fabs(st.pitch));
    }
    amph_sim_destroy(s);
    const double speed = (st.com_x - x0) / 20.0 / 0.085;
    fprintf(stderr, "  45 rad/s: %.3f BL/s, front foot in flight %.0f %% of the time, deepest %.3f mm, pitch %.1f deg\n",
            speed, 100.0 * (double)flight / (double)steps, 1e3 * deepest, worst_pitch * 180.0 / M_PI);
    ENSURE(speed > 0.2);
    ENSURE(flight > 0 && flight < steps);
    ENSURE(deepest < 1e-3);
    ENSURE(worst_pitch < 30.0 * M_PI / 180.0);
}

AMPH_TEST(sim, swims_to_a_gentle_shore_and_walks_out) {
    /* assets/scripts/to_ground.amph: afloat at x0 9 m over a far shore that
       slopes up at 1 degree to the water's edge (the shore line) at 10 m,
       at 45 rad/s: after 60 s the robot has swum into the shallows, run
       aground and walked out, its hind foot past the shore line, both feet
       out of the water and on the ground, and still wet (foot.dry_time 60 s:
       they left the water less than a minute ago). Measured: the centre of
       mass at 10.35 m. */
    amph_spec m = defaults();
    m.rigid = 0;
    m.x0 = 9.0;
    m.shore_angle = 1.0 * M_PI / 180.0;
    m.motor_omega = 45.0;
    amph_err e;
    amph_state st;
    ENSURE(state_after(&m, 60.0, &st, &e) == 0);
    fprintf(stderr, "  after 60 s: x %.3f m, feet %.2f and %.2f mm above the ground\n", st.com_x, 1e3 * st.front.y_low,
            1e3 * st.hind.y_low);
    ENSURE(st.hind.px > 10.0);                             /* the hind foot past the shore line */
    ENSURE(st.front.fy_buoy == 0.0 && st.hind.fy_buoy == 0.0); /* out of the water */
    ENSURE(st.front.y_low < 2e-3 && st.hind.y_low < 2e-3);  /* on the bank (at y 0), hopping at most */
    ENSURE(st.front.wet == 1.0 && st.hind.wet == 1.0);
}

AMPH_TEST(sim, walks_down_the_shore_into_the_water) {
    /* assets/scripts/to_water.amph: from the bank behind the pool (x0 -2.4
       m), at 45 rad/s, down a 20 degree shore (the water's edge, the shore
       line, at -2 m): after 24 s both feet are past the shore line, the
       robot afloat, its feet wet. */
    amph_spec m = defaults();
    m.start = AMPH_START_GROUND;
    m.rigid = 0;
    m.x0 = -2.4;
    m.shore_angle = 20.0 * M_PI / 180.0;
    m.motor_omega = 45.0;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    ENSURE(amph_sim_run(s, 24.0, NULL, &e) == 0);
    amph_state st;
    amph_sim_state(s, &st);
    amph_sim_destroy(s);
    fprintf(stderr, "  after 24 s: x %.3f m, feet %.2f and %.2f mm deep\n", st.com_x, -1e3 * st.front.y_low,
            -1e3 * st.hind.y_low);
    ENSURE(st.com_x - 0.0425 > -2.0); /* the hind foot past the shore line */
    ENSURE(st.front.fy_buoy > 0.0 && st.hind.fy_buoy > 0.0 && st.front.wet == 1.0);
    ENSURE(st.front.contact == AMPH_CONTACT_FLIGHT && st.hind.contact == AMPH_CONTACT_FLIGHT); /* afloat */
}

AMPH_TEST(sim, geometric_pressure_moment_reaches_the_frame) {
    /* Geometric water model, no gravity (the edge pressure alone), no
       eccentric mass, both feet wedges pointing forward, the rigid robot
       level at its draft d = 6.8e-3 / (2 * 1000 * 0.09 * pi * 0.007 / 4)
       = 6.87145 mm (below the apex: each foot's wet part is the triangle
       (0, 0), (a d / r1, d), (0, d) above its bottom at its leg, a = pi r2 / 2
       = 10.9956 mm), pushed forward at U = 0.1 m/s. One step turns the
       frame by the whole water moment, the pressure's couple included. By
       hand, with q = rho U^2 / 2 = 5 Pa, L_p = 0.09 m and the law of
       water/amph_hydro_geometric.c: the slanted face meets the flow at
       cos^2 = r1^2 / (a^2 + r1^2) = 0.452689, cos^6 = 0.0927678, and pushes
       C_w q cos^6 d L_p (-1, a / r1) at its middle; the back face feels the
       wake's suction -C_b q d L_p along x at (0, d / 2). Per foot: Fx =
       -1.53164e-3 N, Fy = +5.96126e-4 N at the triangle's centroid
       (a d / (3 r1), 2 d / 3), and the couple about it q d^2 L_p / 6
       [C_w cos^6 (a^2 / r1^2 - 1) - C_b] = -1.00342e-6 N*m. The moment about
       the frame's centre of mass of both feet: -1.850491e-4 N*m (0.1 %). */
    amph_spec m = defaults();
    m.g = 0.0;
    m.rotor_m = 0.0;
    m.motor_omega = 0.0;
    m.ground = 0;
    m.water_model = AMPH_WATER_GEOMETRIC;
    m.foot[0].shape = m.foot[1].shape = AMPH_SHAPE_WEDGE_FWD;
    amph_model cm;
    amph_err e;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    amph_bw_set_velocity(s->w, s->top, 0.1, 0.0, 0.0);
    amph_body_state b0 = top_pose(s), b1;
    ENSURE(amph_sim_step(s, &e) == 0);
    amph_bw_body(s->w, s->top, &b1);
    const double M = s->top_inertia * (b1.w - b0.w) / cm.opt.dt;
    amph_sim_destroy(s);
    fprintf(stderr, "  moment %.7g N*m (by hand -1.850491e-4)\n", M);
    ENSURE_NEAR(M, -1.850491e-4, 1e-3 * 1.850491e-4);
}

/* The free step (amph_bw_step where nothing is to be solved) against
   b2World::Step itself: a world of spec m run `seconds` with it and without
   it gives the same trace and the same state, bit for bit. *share gets the
   fraction of the steps that were free (the Box2D steps of the sub-steps
   on the ground included). */
static int free_step_matches(const amph_spec *m, double seconds, double *share, amph_err *e) {
    uint64_t h[2] = {0, 0};
    *share = 0.0;
    for (int pass = 0; pass < 2; pass++) {
        amph_model cm;
        amph_sim *s = sim_from(m, &cm, e);
        if (!s) return -1;
        amph_bw_set_free_steps(amph_sim_bridge(s), pass == 0);
        amph_trace tr = {0};
        h[pass] = 1469598103934665603ull;
        amph_bw *w = amph_sim_bridge(s);
        int rc = amph_trace_reserve(&tr, (size_t)(seconds / cm.opt.dt) + 2, e);
        for (double t = 0.0; rc == 0 && t < seconds - 0.5 * cm.opt.dt; t += cm.opt.dt) {
            rc = amph_sim_step(s, e);
            amph_sim_sample(s, &tr.s[tr.n++]);
        }
        if (rc == 0) {
            amph_state st;
            amph_sim_state(s, &st);
            h[pass] = fnv(fnv(h[pass], tr.s, tr.n * sizeof tr.s[0]), &st, sizeof st);
        }
        if (pass == 0) *share = (double)amph_bw_free_step_count(w);
        else if (amph_bw_free_step_count(w) != 0) rc = -1;
        amph_trace_free(&tr);
        amph_sim_destroy(s);
        if (rc != 0) return -1;
    }
    return h[0] == h[1] ? 0 : 1;
}

AMPH_TEST(sim, the_free_step_is_box2ds_step_bit_for_bit) {
    amph_err e = {{0}};
    double free_steps;
    /* afloat: every step free but the first (Box2D finds the new
       fixtures' pairs in it), the origin shifted as the robot swims on */
    amph_spec m;
    amph_spec_default(&m);
    m.motor_omega = 34.0;
    ENSURE(free_step_matches(&m, 10.0, &free_steps, &e) == 0);
    if (free_steps != 9999.0) fprintf(stderr, "  %g free steps of 10000\n", free_steps);
    ENSURE(free_steps == 9999.0);
    /* no water, the feet colliding in Box2D: free while it falls to the
       pool's floor, Box2D's own step once the feet's contacts begin */
    amph_spec_default(&m);
    m.water_model = AMPH_WATER_NONE;
    m.contact = AMPH_CONTACT_BOX2D;
    ENSURE(free_step_matches(&m, 1.0, &free_steps, &e) == 0);
    if (!(free_steps > 50.0 && free_steps < 500.0)) fprintf(stderr, "  %g free steps of 1000\n", free_steps);
    ENSURE(free_steps > 50.0 && free_steps < 500.0);
    /* the rigid robot walking on the foam: every Box2D step free, the
       sub-steps' shorter ones among them (1/dt kept for warm starting) */
    amph_spec_default(&m);
    m.start = AMPH_START_GROUND;
    m.bank = 10.0;
    m.x0 = 10.5;
    m.motor_omega = 43.0;
    ENSURE(free_step_matches(&m, 3.0, &free_steps, &e) == 0);
    if (!(free_steps > 3000.0)) fprintf(stderr, "  %g free steps in 3000 steps\n", free_steps);
    ENSURE(free_steps > 3000.0);
    if (e.msg[0]) fprintf(stderr, "  %s\n", e.msg);
}

/* The foam's push on a rectangle foot sunk with three of its corners under
   the level ground, the lowest in the middle of them (so the quick path
   must scan both ways round the hull from it): ground_n, the sum of the
   edges' pushes K (width x L_p) (mean depth) at rest, against that sum
   worked out here over every edge of the outline as the law states it. */
AMPH_TEST(sim, the_foam_presses_every_edge_under_a_level_ground) {
    amph_spec m;
    amph_spec_default(&m);
    amph_err e = {{0}};
    amph_outline o;
    ENSURE(amph_outline_parse_inline("0 -10, 6 -10, 6 10, 0 10", "rect", &o, &e) == 0);
    for (int i = 0; i < 2; i++) ENSURE(amph_spec_set_foot_outline(&m, i, &o, "0 -10, 6 -10, 6 10, 0 10", &e) == 0);
    m.water_model = AMPH_WATER_NONE;
    m.start = AMPH_START_GROUND;
    m.bank = 10.0;
    m.x0 = 10.5;
    m.motor_omega = 0.0;
    m.ground_substeps = 1;
    amph_model cm;
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    /* tilted nose down by 1.3 rad (the front foot nearly on its long side),
       its third lowest corner 1 mm deep */
    const double th = -1.3, c = cos(th), sn = sin(th);
    double h[4];
    ENSURE(s->nhull[0] == 4); /* the rectangle's four corners (a hull of three lost one) */
    for (int k = 0; k < 4; k++) h[k] = sn * s->hull[0][k][0] + c * s->hull[0][k][1];
    for (int a = 0; a < 4; a++) /* sort the corners' heights */
        for (int b = a + 1; b < 4; b++)
            if (h[b] < h[a]) { double t = h[a]; h[a] = h[b]; h[b] = t; }
    const double bx = 10.5, by = -1e-3 - h[2];
    amph_bw_set_body(s->w, s->top, bx, by, th, 0.0, 0.0, 0.0);
    amph_bw_update_contacts(s->w);
    s->top_angle = NAN; /* the pose's cos and sin afresh */
    /* the pose as Box2D's floats hold it */
    amph_body_state b;
    amph_bw_body(s->w, s->top, &b);
    const double pc = cos(b.angle), ps = sin(b.angle);
    /* the law over every edge: each foot's hull in the world, each edge's
       part under y = 0, its width along the ground and its mean depth */
    double want[2] = {0.0, 0.0};
    int under[2] = {0, 0};
    for (int i = 0; i < 2; i++) {
        const int n = s->nhull[i];
        for (int k = 0; k < n; k++) {
            const double *p = s->hull[i][k], *q = s->hull[i][(k + 1) % n];
            const double ax = b.x + pc * p[0] - ps * p[1], ay = b.y + ps * p[0] + pc * p[1];
            const double qx = b.x + pc * q[0] - ps * q[1], qy = b.y + ps * q[0] + pc * q[1];
            under[i] += ay < 0.0;
            double da = -ay, db = -qy, x0 = ax, x1 = qx;
            if (!(da > 0.0) && !(db > 0.0)) continue;
            if (da < 0.0) x0 = ax + da / (da - db) * (qx - ax), da = 0.0;
            if (db < 0.0) x1 = ax + da / (da - db) * (qx - ax), db = 0.0;
            want[i] += cm.grip.k * fabs(x1 - x0) * cm.geom.foot[i].length * 0.5 * (da + db);
        }
    }
    fprintf(stderr, "  front: %d corners under, push %.6g N by the law; hind: %d under\n", under[0], want[0], under[1]);
    ENSURE(under[0] == 3 && under[1] == 0);
    /* the step finds the foam's push at the pose it starts from (then the
       push, tens of newtons on a few grams, throws the robot: the step may
       well call that a blow-up; the forces it found are kept) */
    (void)amph_sim_step(s, &e);
    amph_state st;
    amph_sim_state(s, &st);
    fprintf(stderr, "  the step's foam: front %.6g N, hind %.6g N\n", st.front.ground_n, st.hind.ground_n);
    ENSURE_NEAR(st.front.ground_n, want[0], 1e-9 * want[0]);
    ENSURE(st.hind.ground_n == 0.0);
    amph_sim_destroy(s);
}

/* The legged robot (its hinges stepped by the chain while Box2D has no
   contact to solve) dropped on its back onto the bank from 6 mm: once its
   motor's disc touches the ground, Box2D's contact holds it, and the hand
   over from the chain lets it sink no deeper than Box2D's slop. */
AMPH_TEST(sim, the_legged_robot_on_its_back_lands_on_box2ds_contact) {
    amph_spec m;
    amph_spec_default(&m);
    m.rigid = 0;
    m.water_model = AMPH_WATER_NONE;
    m.start = AMPH_START_GROUND;
    m.bank = 10.0;
    m.x0 = 10.5;
    m.motor_omega = 0.0;
    amph_model cm;
    amph_err e = {{0}};
    amph_sim *s = sim_from(&m, &cm, &e);
    ENSURE(s != NULL);
    /* upside down: the top turned by pi about its origin (the motor's
       axis) 10 mm above the ground, each leg hanging up from its pin */
    const double y0 = 0.010;
    amph_bw_set_body(s->w, s->top, 10.5, y0, M_PI, 0.0, 0.0, 0.0);
    for (int i = 0; i < 2; i++)
        amph_bw_set_body(s->w, s->foot_body[i], 10.5 - cm.geom.foot[i].x, y0, M_PI, 0.0, 0.0, 0.0);
    amph_bw_update_contacts(s->w);
    s->top_angle = NAN;
    ENSURE(amph_bw_touching_count(s->w) == 0);
    ENSURE(amph_sim_run(s, 1.0, NULL, &e) == 0);
    amph_body_state top;
    amph_bw_body(s->w, s->top, &top);
    const double rest = kMotorRadius; /* the disc on the ground */
    fprintf(stderr, "  on its back after 1 s: the axis %.4f mm above the ground (the disc's radius %.1f mm), %d "
                    "contacts touching\n", 1e3 * top.y, 1e3 * rest, amph_bw_touching_count(s->w));
    ENSURE(amph_bw_touching_count(s->w) > 0);
    ENSURE(top.y > rest - 1e-4 && top.y < rest + 1e-3);
    amph_sim_destroy(s);
}

AMPH_TEST(sim, a_foot_on_the_bottom_under_water_is_borne_by_its_cut) {
    /* The rigid robot stood on a 3 degree shore at x0 9.95 m, motor still,
       the paper model with water.buoyancy outline: its hind foot (leg at
       9.9075 m) stands on the bottom under 4.9 mm of water. After 2 s at
       rest it is in the water, on the ground and wet (so its friction is
       the wet one), and its buoyancy is rho g L_p times the part of the D
       under the waterline and above the slope, counted here on a
       1000 x 1000 grid over the D as its half-ellipse (r1 10 mm, r2 7 mm,
       flat face on the leg line, the leg's end at its middle), posed by the
       robot's pitch from the leg line's bottom point the state gives: to
       0.5 % (the outline's 64 segments hold 0.08 % less area than the
       ellipse; the grid's count is good to about 0.1 %). Measured: 16.40
       mN against the grid's 16.41, and 22.6 mN for the cuboid. */
    amph_spec m = defaults();
    m.start = AMPH_START_GROUND;
    m.x0 = 9.95;
    m.shore_angle = 3.0 * M_PI / 180.0;
    m.motor_omega = 0.0;
    m.buoyancy = AMPH_BUOYANCY_OUTLINE;
    amph_err e;
    amph_state st;
    ENSURE(state_after(&m, 2.0, &st, &e) == 0);
    const amph_foot_forces *h = &st.hind;
    ENSURE(h->in_water == 1.0 && h->wet == 1.0 && h->contact != AMPH_CONTACT_FLIGHT);
    const double r1 = 0.01, r2 = 0.007, c = cos(st.pitch), s = sin(st.pitch), tn = tan(m.shore_angle);
    const double ox = h->px - s * r1, oy = h->py + c * r1; /* the leg's end: r1 up the leg from its bottom */
    const int N = 1000;
    long cut = 0, wet = 0;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) {
            const double x = (i + 0.5) * r2 / N, y = -r1 + (j + 0.5) * 2.0 * r1 / N; /* the D's frame */
            if ((x / r2) * (x / r2) + (y / r1) * (y / r1) > 1.0) continue;
            const double X = ox + c * x - s * y, Y = oy + s * x + c * y;
            if (!(Y < 0.0)) continue;
            wet++;
            if (Y > (X - m.pool_length) * tn) cut++;
        }
    const double cell = (r2 / N) * (2.0 * r1 / N);
    const double A = (double)cut * cell, Aw = (double)wet * cell;
    const double want = m.water_rho * m.g * m.foot[1].length * A;
    fprintf(stderr, "  hind foot at x %.4f m, %.2f mm under the waterline; buoyancy %.4f mN, the grid's cut %.4f mN "
                    "(the water alone %.4f mN)\n",
            h->px, -1e3 * h->y_low, 1e3 * h->fy_buoy, 1e3 * want, 1e3 * m.water_rho * m.g * m.foot[1].length * Aw);
    ENSURE_NEAR(h->fy_buoy, want, 0.005 * want);
    /* the slope takes what the foam lets the foot sink into it (a little:
       0.1 %), and the D's round bottom holds much less than eqs 42-43's
       cuboid of the same depth would (4.85 mN a millimetre) */
    ENSURE(A < Aw);
    const double cuboid = m.water_rho * m.g * m.foot[1].length * (M_PI * r2 / 4.0) * -h->y_low;
    ENSURE(h->fy_buoy < 0.8 * cuboid);
}

/* cross_t of one experiment of m: settle 0, measured over `seconds`. */
static double cross_time(const amph_spec *m, double seconds) {
    amph_model cm;
    amph_err e;
    amph_metrics out;
    if (amph_compile(m, &cm, &e) != 0 || amph_experiment_point(&cm, 0.0, seconds, &out, &e) != 0) return -1.0;
    return out.cross_t;
}

AMPH_TEST(sim, cross_t_says_when_the_hind_foot_crossed) {
    /* From the water up a 1 degree shore at 45 rad/s (to_ground.amph's
       run, 60 s): the hind foot leaves the water past the shore line at
       10 m after the robot has swum the metre from 9 m (over 20 s at its
       0.03-0.04 m/s) and before the end, where it is on the bank
       (sim.swims_to_a_gentle_shore_and_walks_out); up 3 degrees it never
       does. From the bank down a 20 degree shore (to_water.amph's): afloat
       past the shore line at -2 m within the 24 s after which it floats
       there (sim.walks_down_the_shore_into_the_water). Without a shore
       ahead (the whole pool behind: the robot started past the far one),
       nan. */
    amph_spec m = defaults();
    m.rigid = 0;
    m.x0 = 9.0;
    m.shore_angle = 1.0 * M_PI / 180.0;
    m.motor_omega = 45.0;
    const double t1 = cross_time(&m, 60.0);
    m.shore_angle = 3.0 * M_PI / 180.0;
    const double t3 = cross_time(&m, 60.0);
    amph_spec w = defaults();
    w.start = AMPH_START_GROUND;
    w.rigid = 0;
    w.x0 = -2.4;
    w.shore_angle = 20.0 * M_PI / 180.0;
    w.motor_omega = 45.0;
    const double tw = cross_time(&w, 24.0);
    w.x0 = 10.5;
    const double tn = cross_time(&w, 2.0);
    fprintf(stderr, "  cross_t: up 1 deg %.3f s, up 3 deg %g, down 20 deg %.3f s, no shore ahead %g\n", t1, t3, tw, tn);
    ENSURE(t1 > 20.0 && t1 < 60.0);
    ENSURE(isnan(t3));
    ENSURE(tw > 0.0 && tw < 24.0);
    ENSURE(isnan(tn));
}

/* ------------------------------------------------------------ continuation */

#include "amph_sweep.h"

/* A sweep of motor.omega over `list` (n values) from m, fresh or carried. */
static int omega_sweep(const amph_spec *m, const double *list, int n, double settle, double measure, int carry,
                       amph_sweep_result *res, amph_err *e) {
    amph_sweep_def def = amph_sweep_default_def();
    def.naxes = 1;
    def.axis[0].param = amph_param_find("motor.omega");
    def.axis[0].nlist = n;
    for (int k = 0; k < n; k++) def.axis[0].list[k] = list[k];
    def.settle = settle;
    def.measure = measure;
    def.carry = carry;
    def.threads = 1;
    return amph_sweep_run(m, &def, res, e);
}

AMPH_TEST(sim, a_continued_sweep_carries_one_world) {
    /* At one speed twice, the carried world's second point is the same
       run as a fresh world settled for all that came before it (bit for
       bit: taking over an unchanged model changes nothing) */
    amph_spec m = defaults();
    const double two[2] = {34.0, 34.0};
    amph_sweep_result r;
    amph_err e = {{0}};
    ENSURE(omega_sweep(&m, two, 2, 3.0, 2.0, 1, &r, &e) == 0);
    ENSURE(r.n == 2 && r.nfailed == 0);
    amph_model cm;
    ENSURE(amph_compile(&m, &cm, &e) == 0);
    cm.motor.omega = 34.0;
    amph_metrics a, b;
    ENSURE(amph_experiment_point(&cm, 3.0, 2.0, &a, &e) == 0);
    ENSURE(amph_experiment_point(&cm, 8.0, 2.0, &b, &e) == 0);
    ENSURE(r.m[0].speed == a.speed);
    ENSURE_NEAR(r.m[1].speed, b.speed, 1e-12);
    ENSURE(r.m[1].speed != a.speed);
    amph_sweep_result_free(&r);
    /* a row that rebuilds the world cannot be carried, nor a chain cut in shards */
    amph_sweep_def def = amph_sweep_default_def();
    def.naxes = 1;
    def.axis[0] = (amph_sweep_axis){amph_param_find("foot.m"), 4e-4, 5e-4, 1e-4, 0, {0}};
    def.carry = 1;
    ENSURE(amph_sweep_run(&m, &def, &r, &e) < 0);
    ENSURE(strstr(e.msg, "foot.m rebuilds it") != NULL);
    def.axis[0] = (amph_sweep_axis){amph_param_find("motor.omega"), 30.0, 34.0, 2.0, 0, {0}};
    def.shard_k = 1, def.shard_n = 2;
    ENSURE(amph_sweep_run(&m, &def, &r, &e) < 0);
    ENSURE(strstr(e.msg, "shards") != NULL);
}

AMPH_TEST(sim, the_potential_model_has_one_branch_for_the_d) {
    /* fresh, up and down within 0.02 BL/s (hysteresis.amph checks every
       foot over 20-50 rad/s; here three speeds of the D) */
    amph_spec m = defaults();
    m.water_model = AMPH_WATER_POTENTIAL;
    m.pool_length = 100.0;
    m.x0 = 50.0;
    const double up[3] = {28.0, 31.0, 36.0}, down[3] = {36.0, 31.0, 28.0};
    amph_sweep_result f, u, d;
    amph_err e = {{0}};
    ENSURE(omega_sweep(&m, up, 3, 30.0, 15.0, 0, &f, &e) == 0);
    ENSURE(omega_sweep(&m, up, 3, 30.0, 15.0, 1, &u, &e) == 0);
    ENSURE(omega_sweep(&m, down, 3, 30.0, 15.0, 1, &d, &e) == 0);
    for (int k = 0; k < 3; k++) {
        printf("    %.0f rad/s: fresh %.4f, up %.4f, down %.4f BL/s\n", up[k], f.m[k].speed_bl, u.m[k].speed_bl,
               d.m[2 - k].speed_bl);
        ENSURE_NEAR(u.m[k].speed_bl, f.m[k].speed_bl, 0.02);
        ENSURE_NEAR(d.m[2 - k].speed_bl, f.m[k].speed_bl, 0.02);
    }
    amph_sweep_result_free(&f);
    amph_sweep_result_free(&u);
    amph_sweep_result_free(&d);
}
