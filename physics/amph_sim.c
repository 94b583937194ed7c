// SPDX-License-Identifier: MIT
// amphibox — builds the robot and the pool in a Box2D world (through the
// bridge) and steps it: motor, water forces per foot, Box2D step, probes.
#include "amph_sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "amph_bridge.h"
#include "amph_hydro.h"
#include "amph_robot.h"
#include "amph_sim_internal.h"

/* Past these the state is a numerical runaway, not motion (m/s, rad/s). */
static const double kRunawaySpeed = 5.0;
static const double kRunawaySpin = 2000.0;



void amph_sim_global_init(void) { amph_bw_global_init(); }

double amph_sim_time(const amph_sim *s) { return s->t; }

struct amph_bw *amph_sim_bridge(amph_sim *s) { return s->w; }

void amph_sim_profile(amph_sim *s, int on) {
    s->profile = on;
    s->box2d_s = 0.0;
}

double amph_sim_box2d_seconds(const amph_sim *s) { return s->box2d_s; }

static double wall_now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ---------------------------------------------------------------- water */

/* Lowest point of a D-shaped foot, m: the half ellipse (semi-axes r2 along
   the body's x, r1 along its y, centred at body point (fx, fy)) on a body at
   (ox, oy) turned by (c, s) = (cos, sin) of its angle. On the arc the lowest
   point is where the tangent is horizontal, at y_c - sqrt((r2 s)^2 + (r1 c)^2),
   if that point lies on the curved half; otherwise it is a corner of the flat
   face. Exact for the ellipse, and cheaper than scanning the outline. */
static double d_lowest(double oy, double c, double sn, double fx, double fy, double r1, double r2) {
    double yc = oy + sn * fx + c * fy;
    /* arc point at parameter t: (r2 cos t, r1 sin t) in the body frame */
    double ax = -r2 * sn, ay = -r1 * c; /* direction of the minimising (cos t, sin t) */
    if (ax >= 0.0) return yc - hypot(ax, ay);
    /* the minimiser lies on the flat side: a corner of the face (t = +-pi/2) */
    double lo = yc - c * r1, hi = yc + c * r1;
    return lo < hi ? lo : hi;
}

/* Water forces on foot i from the current state; applies them when apply. */
static void foot_forces(amph_sim *s, const amph_model *m, int i, int apply) {
    amph_foot_forces *f = &s->foot[i];
    amph_body_state b;
    amph_bw_body(s->w, s->foot_body[i], &b);
    const double c = cos(b.angle), sn = sin(b.angle);
    const double fx = s->foot_dx[i], fy = s->foot_dy + s->geo.foot_mid_y;
    const double low = d_lowest(b.y, c, sn, fx, fy, m->foot_r1, m->foot_r2);
    if (m->water_model == AMPH_WATER_NONE) {
        memset(f, 0, sizeof *f);
        f->y_low = low;
        return;
    }
    f->y_low = low;
    amph_hydro_coef hc;
    amph_hydro_coef_from_model(m, &hc);
    /* Every force acts at the centroid of the submerged part of the
       equivalent cuboid (width r2,eq, on the flat face), on its vertical
       mid-line: the depth is found first from the lowest point. */
    double depth = -low;
    if (depth < 0.0) depth = 0.0;
    if (depth > 2.0 * m->foot_r1) depth = 2.0 * m->foot_r1;
    const double lx = fx + 0.5 * s->geo.r2eq, ly = s->foot_dy + s->geo.foot_bottom_y + 0.5 * depth;
    f->px = b.x + c * lx - sn * ly;
    f->py = b.y + sn * lx + c * ly;
    f->vx = b.vx - b.w * (f->py - b.cy);
    f->vy = b.vy + b.w * (f->px - b.cx);
    amph_hydro_out o;
    amph_hydro_paper(&hc, low, f->vx, f->vy, &o);
    f->fx_drag = o.fx_drag;
    f->fx_lift = o.fx_lift;
    f->fy_buoy = o.fy_buoy;
    f->fy_drag = o.fy_drag;
    f->fx = o.fx_drag + o.fx_lift;
    f->fy = o.fy_buoy + o.fy_drag;
    if (m->added_mass && o.depth > 0.0) {
        /* eq 22 times L_p, against the foot's vertical acceleration of the
           last step (explicit: stable while m_add is well below the foot's
           share of the robot's mass). */
        double ay = (f->vy - s->vy_prev[i]) / m->dt;
        f->fy += -amph_hydro_added_mass(m) * ay;
    }
    s->vy_prev[i] = f->vy;
    if (apply && (f->fx != 0.0 || f->fy != 0.0))
        amph_bw_apply_force(s->w, s->foot_body[i], f->fx, f->fy, f->px, f->py);
}

/* ---------------------------------------------------------------- build */

/* Net vertical force (N) and torque about the system's centre of mass (N*m)
   of buoyancy and weight with the frame origin at (0, y0), angle phi. */
static void pose_residual(const amph_model *m, const amph_robot_geom *g, double y0, double phi, double *fy,
                          double *tz) {
    amph_hydro_coef c;
    amph_hydro_coef_from_model(m, &c);
    double cs = cos(phi), sn = sin(phi);
    /* system centre of mass, eccentric at rotor.angle0 */
    double ra = phi + m->rotor_angle0;
    double cx = (g->m_body * (cs * g->com_x - sn * g->com_y) + g->m_rotor * g->r_rotor * cos(ra)) / g->m_tot;
    double cy = y0 + (g->m_body * (sn * g->com_x + cs * g->com_y) + g->m_rotor * g->r_rotor * sin(ra)) / g->m_tot;
    *fy = -g->m_tot * m->g;
    *tz = 0.0;
    for (int i = 0; i < 2; i++) {
        double low = INFINITY;
        for (int k = 0; k < g->n_outline; k++) {
            double lx = g->leg_x[i] + g->outline[k][0], ly = g->outline[k][1];
            double y = y0 + sn * lx + cs * ly;
            if (y < low) low = y;
        }
        amph_hydro_out o;
        amph_hydro_paper(&c, low, 0.0, 0.0, &o);
        double lx = g->leg_x[i] + 0.5 * g->r2eq, ly = g->foot_bottom_y + 0.5 * o.depth;
        double px = cs * lx - sn * ly;
        (void)cy;
        *fy += o.fy_buoy;
        *tz += (px - cx) * o.fy_buoy;
    }
}

/* Static equilibrium in the water: Newton on (heave, pitch), rigid frame. */
static void static_pose(const amph_model *m, const amph_robot_geom *g, double *y0, double *phi) {
    *phi = 0.0;
    *y0 = -g->foot_bottom_y - amph_robot_static_draft(m);
    if (m->water_model == AMPH_WATER_NONE || m->g <= 0.0) return;
    for (int it = 0; it < 30; it++) {
        double f, t, fa, ta, fb, tb;
        const double hy = 1e-6, hp = 1e-5;
        pose_residual(m, g, *y0, *phi, &f, &t);
        if (fabs(f) < 1e-12 && fabs(t) < 1e-14) break;
        pose_residual(m, g, *y0 + hy, *phi, &fa, &ta);
        pose_residual(m, g, *y0, *phi + hp, &fb, &tb);
        double j11 = (fa - f) / hy, j12 = (fb - f) / hp, j21 = (ta - t) / hy, j22 = (tb - t) / hp;
        double det = j11 * j22 - j12 * j21;
        if (!(fabs(det) > 0.0)) break;
        double dy = (f * j22 - t * j12) / det, dp = (j11 * t - j21 * f) / det;
        if (dy > 0.005) dy = 0.005;
        if (dy < -0.005) dy = -0.005;
        if (dp > 0.05) dp = 0.05;
        if (dp < -0.05) dp = -0.05;
        *y0 -= dy;
        *phi -= dp;
    }
}

static int add_foot_shape(amph_sim *s, int body, double dx, double dy, double friction) {
    /* Collision: the D as one convex 8-gon (Box2D's limit): the two face
       corners and six points on the arc. The hydro module keeps the fine
       outline. */
    const amph_robot_geom *g = &s->geo;
    double pts[8][2];
    const int n = 8;
    for (int k = 0; k < n; k++) {
        int src = (int)lround((double)k * (double)(g->n_outline - 1) / (double)(n - 1));
        pts[k][0] = dx + g->outline[src][0];
        pts[k][1] = dy + g->outline[src][1];
    }
    return amph_bw_add_polygon(s->w, body, (const double(*)[2])pts, n, friction, -1);
}

static int add_box_shape(amph_sim *s, int body, double x0, double y0, double x1, double y1, double friction) {
    const double pts[4][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    return amph_bw_add_polygon(s->w, body, pts, 4, friction, -1);
}

static int build_scene(amph_sim *s, const amph_model *m) {
    if (!m->ground) return 0;
    const double d = m->pool_depth, th = kSlabThickness, mu = m->friction;
    const double x0 = -kPoolBehind, x1 = m->pool_length;
    int r = 0;
    /* floor, then the two banks whose tops are level with the waterline */
    r |= amph_bw_add_static_box(s->w, 0.5 * (x0 + x1), -d - 0.5 * th, 0.5 * (x1 - x0) + kBankLength, 0.5 * th, mu);
    r |= amph_bw_add_static_box(s->w, x0 - 0.5 * kBankLength, -0.5 * d, 0.5 * kBankLength, 0.5 * d, mu);
    r |= amph_bw_add_static_box(s->w, x1 + 0.5 * kBankLength, -0.5 * d, 0.5 * kBankLength, 0.5 * d, mu);
    return r < 0 ? -1 : 0;
}

static int build_robot(amph_sim *s, const amph_model *m) {
    const amph_robot_geom *g = &s->geo;
    const double mu = m->friction, a = 0.5 * m->beam_a;
    double y0, phi;
    static_pose(m, g, &y0, &phi);
    int r = 0;
    if (m->rigid) {
        s->top = amph_bw_add_body(s->w, 0.0, y0, phi, g->m_body, g->com_x, g->com_y, g->I_body);
        if (s->top < 0) return -1;
        r |= add_box_shape(s, s->top, -0.5 * m->L_h, -a, 0.5 * m->L_h, a, mu);
        for (int i = 0; i < 2; i++) {
            s->foot_body[i] = s->top;
            s->foot_dx[i] = g->leg_x[i];
            r |= add_box_shape(s, s->top, g->leg_x[i] - a, -m->L_v, g->leg_x[i] + a, 0.0, mu);
            r |= add_foot_shape(s, s->top, g->leg_x[i], 0.0, mu);
        }
        s->foot_dy = 0.0;
    } else {
        /* The top part (motor and spine), and each leg with its foot as a body
           whose origin is the leg's upper end, welded with stiffness k_theta. */
        s->top = amph_bw_add_body(s->w, 0.0, y0, phi, g->m_top_part, 0.0, 0.0, g->I_top_part);
        if (s->top < 0) return -1;
        r |= add_box_shape(s, s->top, -0.5 * m->L_h, -a, 0.5 * m->L_h, a, mu);
        for (int i = 0; i < 2; i++) {
            double ox = cos(phi) * g->leg_x[i], oy = y0 + sin(phi) * g->leg_x[i];
            int b = amph_bw_add_body(s->w, ox, oy, phi, g->m_leg_part, g->leg_com_dx, g->leg_com_y, g->I_leg_part);
            if (b < 0) return -1;
            s->foot_body[i] = b;
            s->foot_dx[i] = 0.0;
            r |= add_box_shape(s, b, -a, -m->L_v, a, 0.0, mu);
            r |= add_foot_shape(s, b, 0.0, 0.0, mu);
            if (amph_bw_add_weld(s->w, s->top, b, ox, oy, m->k_theta, m->c_theta) < 0) return -1;
        }
        s->foot_dy = 0.0;
    }
    r |= amph_bw_add_circle(s->w, s->top, 0.0, 0.0, kMotorRadius, mu, -1);
    /* The eccentric: its own body turning about the motor axis; the whole of
       its mass at r_p (a small disc, so that its inertia is not zero). */
    double ra = phi + m->rotor_angle0;
    double Irot = 0.5 * g->m_rotor * kRotorRadius * kRotorRadius;
    double mr = g->m_rotor > 0.0 ? g->m_rotor : 1e-9;
    s->rotor_inertia = Irot > 0.0 ? Irot : 1e-15;
    s->rotor = amph_bw_add_body(s->w, 0.0, y0, ra, mr, g->r_rotor, 0.0, s->rotor_inertia);
    if (s->rotor < 0) return -1;
    r |= amph_bw_add_circle(s->w, s->rotor, g->r_rotor, 0.0, kRotorRadius, mu, -1);
    s->rotor_joint = amph_bw_add_revolute(s->w, s->top, s->rotor, 0.0, y0);
    if (s->rotor_joint < 0 || r < 0) return -1;
    s->rel_prev = m->rotor_angle0;
    s->rel_unwrapped = m->rotor_angle0;
    if (m->motor_mode == AMPH_MOTOR_TORQUE && m->motor_omega0 != 0.0) {
        /* start spinning: the eccentric's centre moves on its circle */
        double w0 = m->motor_omega0;
        amph_bw_set_velocity(s->w, s->rotor, -w0 * g->r_rotor * sin(ra), w0 * g->r_rotor * cos(ra), w0);
    }
    return 0;
}

amph_sim *amph_sim_create(const amph_model *m, amph_err *err) {
    if (amph_model_check(m, err) < 0) return NULL;
    amph_sim *s = calloc(1, sizeof *s);
    if (!s) {
        amph_errf(err, "sim: out of memory");
        return NULL;
    }
    amph_robot_geometry(m, &s->geo);
    s->rigid = m->rigid;
    s->w = amph_bw_create(0.0, -m->g);
    if (!s->w || build_scene(s, m) < 0 || build_robot(s, m) < 0) {
        amph_errf(err, "sim: Box2D refused to build the world");
        amph_sim_destroy(s);
        return NULL;
    }
    for (int i = 0; i < 2; i++) foot_forces(s, m, i, 0);
    return s;
}

void amph_sim_destroy(amph_sim *s) {
    if (!s) return;
    amph_bw_destroy(s->w);
    free(s);
}

/* ---------------------------------------------------------------- step */

/* Speed mode holds the eccentric's relative speed exactly. Box2D's joint
   motor is solved by sequential impulses along with the joint's point
   constraint, and with the eccentric's centre far from its axis those
   converge slowly (about 3 % slow at 34 rad/s with 8 iterations). So after
   each step the velocities of the top body and the eccentric are projected
   onto "relative speed = omega, joint point at rest relative to both",
   keeping their total linear momentum and their angular momentum: an internal
   impulse, as a stiff motor would give. Returns the motor's angular impulse
   on the eccentric about the axis, N*m*s. */
static double hold_motor_speed(amph_sim *s, double omega) {
    const amph_robot_geom *g = &s->geo;
    const double M = s->rigid ? g->m_body : g->m_top_part;
    const double IB = s->rigid ? g->I_body : g->I_top_part;
    const double m = s->geo.m_rotor, IR = s->rotor_inertia;
    amph_body_state b, r;
    amph_bw_body(s->w, s->top, &b);
    amph_bw_body(s->w, s->rotor, &r);
    const double px = b.x, py = b.y; /* the axis is the top body's origin */
    const double dx = r.cx - b.cx, dy = r.cy - b.cy, ex = r.cx - px, ey = r.cy - py;
    /* momenta now, about the top body's centre of mass */
    const double Px = M * b.vx + m * r.vx, Py = M * b.vy + m * r.vy;
    const double L0 = IB * b.w + IR * r.w + m * (dx * r.vy - dy * r.vx);
    /* relative velocity of the eccentric's centre from omega alone */
    const double ux = -omega * ey, uy = omega * ex;
    double Lw[2];
    for (int k = 0; k < 2; k++) {
        double w = (double)k;
        double vrx_rel = -w * dy + ux, vry_rel = w * dx + uy; /* v_R - v_B */
        double vbx = (Px - m * vrx_rel) / (M + m), vby = (Py - m * vry_rel) / (M + m);
        double vrx = vbx + vrx_rel, vry = vby + vry_rel;
        Lw[k] = IB * w + IR * (w + omega) + m * (dx * vry - dy * vrx);
    }
    const double wb = (L0 - Lw[0]) / (Lw[1] - Lw[0]);
    const double vrx_rel = -wb * dy + ux, vry_rel = wb * dx + uy;
    const double vbx = (Px - m * vrx_rel) / (M + m), vby = (Py - m * vry_rel) / (M + m);
    const double vrx = vbx + vrx_rel, vry = vby + vry_rel, wr = wb + omega;
    const double J = IR * (wr - r.w) + m * (ex * (vry - r.vy) - ey * (vrx - r.vx));
    amph_bw_set_velocity(s->w, s->top, vbx, vby, wb);
    amph_bw_set_velocity(s->w, s->rotor, vrx, vry, wr);
    return J;
}

int amph_sim_step(amph_sim *s, const amph_model *m, amph_err *err) {
    amph_bw_set_gravity(s->w, 0.0, -m->g);
    if (m->motor_mode == AMPH_MOTOR_SPEED) {
        amph_bw_revolute_motor(s->w, s->rotor_joint, 1, m->motor_omega, kMotorMaxTorque);
    } else {
        amph_bw_revolute_motor(s->w, s->rotor_joint, 0, 0.0, 0.0);
        amph_bw_apply_torque(s->w, s->rotor, m->motor_torque);
        amph_bw_apply_torque(s->w, s->top, -m->motor_torque);
    }
    for (int i = 0; i < 2; i++) foot_forces(s, m, i, 1);

    if (s->profile) {
        double t0 = wall_now();
        amph_bw_step(s->w, m->dt, m->vel_iters, m->pos_iters);
        s->box2d_s += wall_now() - t0;
    } else {
        amph_bw_step(s->w, m->dt, m->vel_iters, m->pos_iters);
    }
    s->t += m->dt;
    amph_bw_follow(s->w, s->top, 0.2);
    double motor_impulse = 0.0;
    if (m->motor_mode == AMPH_MOTOR_SPEED) motor_impulse = hold_motor_speed(s, m->motor_omega);

    amph_body_state top, rot;
    amph_bw_body(s->w, s->top, &top);
    amph_bw_body(s->w, s->rotor, &rot);
    double rel = rot.angle - top.angle, d = rel - s->rel_prev;
    d = remainder(d, 2.0 * M_PI);
    s->rel_unwrapped += d;
    s->rel_prev = rel;
    if (fabs(rot.angle) > 4.0 * M_PI) {
        int k = (int)lround(rot.angle / (2.0 * M_PI));
        amph_bw_unwind(s->w, s->rotor, k);
        s->rel_prev -= 2.0 * M_PI * k;
    }
    s->rotor_speed = rot.w - top.w;
    s->motor_torque = m->motor_mode == AMPH_MOTOR_SPEED
                          ? amph_bw_revolute_torque(s->w, s->rotor_joint, m->dt) + motor_impulse / m->dt
                          : m->motor_torque;
    s->motor_power = s->motor_torque * s->rotor_speed;

    /* Box2D clamps each body to b2_maxTranslation a step (20 m/s here), so a
       runaway stays finite: a frame faster than kRunawaySpeed (the robot's own
       speeds are below 0.2 m/s, the eccentric's reaction below 1.5 m/s at the
       highest motor.omega) is a simulation that has blown up. */
    if (!isfinite(top.x) || !isfinite(top.y) || !isfinite(top.angle) || !isfinite(rot.w) ||
        hypot(top.vx, top.vy) > kRunawaySpeed || fabs(top.w) > kRunawaySpin || fabs(top.y) > 100.0)
        return amph_errf(err, "sim: the simulation blew up at t = %.4f s (non-finite or runaway state); "
                              "try a smaller sim.dt", s->t);
    return 0;
}

void amph_sim_state(const amph_sim *s, amph_state *o) {
    memset(o, 0, sizeof *o);
    o->t = s->t;
    int bodies[4] = {s->top, s->rotor, s->foot_body[0], s->foot_body[1]};
    int nb = s->rigid ? 2 : 4;
    double mt = 0.0;
    const double mass[4] = {s->rigid ? s->geo.m_body : s->geo.m_top_part, s->geo.m_rotor, s->geo.m_leg_part,
                            s->geo.m_leg_part};
    for (int k = 0; k < nb; k++) {
        amph_body_state b;
        amph_bw_body(s->w, bodies[k], &b);
        o->com_x += mass[k] * b.cx;
        o->com_y += mass[k] * b.cy;
        o->com_vx += mass[k] * b.vx;
        o->com_vy += mass[k] * b.vy;
        mt += mass[k];
        if (k == 0) {
            o->pitch = b.angle;
            o->body_x = b.x;
            o->body_y = b.y;
        }
    }
    o->com_x /= mt;
    o->com_y /= mt;
    o->com_vx /= mt;
    o->com_vy /= mt;
    o->rotor_angle = s->rel_unwrapped;
    o->rotor_speed = s->rotor_speed;
    o->motor_torque = s->motor_torque;
    o->motor_power = s->motor_power;
    o->front = s->foot[AMPH_FRONT];
    o->hind = s->foot[AMPH_HIND];
}

/* ---------------------------------------------------------------- trace */

int amph_trace_reserve(amph_trace *tr, size_t more, amph_err *err) {
    if (tr->n + more <= tr->cap) return 0;
    size_t cap = tr->n + more;
    amph_sample *p = realloc(tr->s, cap * sizeof *p);
    if (!p) return amph_errf(err, "sim: out of memory for %zu samples", cap);
    tr->s = p;
    tr->cap = cap;
    return 0;
}

void amph_trace_clear(amph_trace *tr) { tr->n = 0; }

void amph_trace_free(amph_trace *tr) {
    free(tr->s);
    tr->s = NULL;
    tr->n = tr->cap = 0;
}

static void record(const amph_sim *s, amph_trace *tr) {
    amph_state st;
    amph_sim_state(s, &st);
    amph_sample *p = &tr->s[tr->n++];
    p->t = st.t;
    p->com_x = st.com_x;
    p->pitch = st.pitch;
    p->rotor_angle = st.rotor_angle;
    p->rotor_speed = st.rotor_speed;
    p->motor_power = st.motor_power;
    p->fy_front = st.front.fy;
    p->fy_hind = st.hind.fy;
    p->fx_front = st.front.fx;
    p->fx_hind = st.hind.fx;
}

int amph_sim_run_observed(amph_sim *s, const amph_model *m, double seconds, amph_trace *tr, amph_step_fn observe,
                          void *ctx, amph_err *err) {
    if (!(seconds >= 0.0) || !isfinite(seconds)) return amph_errf(err, "run: time %g s is not >= 0", seconds);
    double steps_d = floor(seconds / m->dt + 0.5);
    if (steps_d > 1e9) return amph_errf(err, "run: %g s at sim.dt %g s is too many steps", seconds, m->dt);
    size_t steps = (size_t)steps_d;
    if (tr) {
        if (amph_trace_reserve(tr, steps + 1, err) < 0) return -1;
        if (tr->n == 0) record(s, tr);
    }
    for (size_t k = 0; k < steps; k++) {
        if (amph_sim_step(s, m, err) < 0) return -1;
        if (tr) record(s, tr);
        if (observe && observe(ctx, s, err) < 0) return -1;
    }
    return 0;
}

int amph_sim_run(amph_sim *s, const amph_model *m, double seconds, amph_trace *tr, amph_err *err) {
    return amph_sim_run_observed(s, m, seconds, tr, NULL, NULL, err);
}

int amph_experiment_point(const amph_model *m, double settle, double measure, amph_metrics *out, amph_err *err) {
    amph_sim *s = amph_sim_create(m, err);
    if (!s) return -1;
    amph_trace tr = {0};
    int rc = amph_sim_run(s, m, settle, NULL, err);
    if (rc == 0) rc = amph_sim_run(s, m, measure, &tr, err);
    if (rc == 0) rc = amph_metrics_compute(&tr, amph_sim_time(s) - measure - 0.5 * m->dt, m, out, err);
    amph_trace_free(&tr);
    amph_sim_destroy(s);
    return rc;
}
