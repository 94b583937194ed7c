// SPDX-License-Identifier: MIT
// The reference integrator (see ref_integrator.h).
#include "ref_integrator.h"
#include "amph_clock.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Everything a derivative needs, from the compiled model. */
typedef struct ref_model {
    double Mb, mp, Mt, r, Io, Ib, cbx, cby, g;
    double water_y; /* the waterline */
    int speed_mode;
    double omega, torque;
    int water;
    int leg; /* water.force_point leg: the forces at the foot's bottom on its leg line */
    struct {
        double x, r1, r2, r2eq, bottom, mid;
        amph_hydro_coef c;
    } foot[2];
} ref_model;

static void model_of(const amph_model *cm, ref_model *m) {
    const amph_robot_geom *g = &cm->geom;
    m->Mb = g->m_body;
    m->mp = g->m_rotor;
    m->Mt = m->Mb + m->mp;
    m->r = g->r_rotor;
    m->Io = 0.5 * m->mp * REF_ECC_RADIUS * REF_ECC_RADIUS;
    m->Ib = g->I_body;
    m->cbx = g->com_x;
    m->cby = g->com_y;
    m->g = cm->opt.g;
    m->water_y = cm->terrain.water_y;
    m->speed_mode = cm->motor.mode == AMPH_MOTOR_SPEED;
    m->omega = cm->motor.omega;
    m->torque = cm->motor.torque;
    m->water = cm->water.model == AMPH_WATER_PAPER;
    m->leg = cm->water.force_point == AMPH_FORCE_LEG;
    for (int i = 0; i < 2; i++) {
        const amph_foot_geom *f = &g->foot[i];
        m->foot[i].x = f->x;
        m->foot[i].r1 = f->r1;
        m->foot[i].r2 = f->r2;
        m->foot[i].r2eq = f->r2eq;
        m->foot[i].bottom = f->bottom_y;
        m->foot[i].mid = f->mid_y;
        m->foot[i].c = cm->water.foot[i];
    }
}

/* Solves the n x n system a x = b (n <= 5) by Gaussian elimination with
   partial pivoting; a and b are overwritten. 0, or -1 if singular. */
static int solve(int n, double a[5][5], double b[5]) {
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(a[i][k]) > fabs(a[p][k])) p = i;
        if (!(fabs(a[p][k]) > 0.0)) return -1;
        if (p != k) {
            for (int j = 0; j < n; j++) {
                double t = a[k][j];
                a[k][j] = a[p][j];
                a[p][j] = t;
            }
            double t = b[k];
            b[k] = b[p];
            b[p] = t;
        }
        for (int i = k + 1; i < n; i++) {
            double f = a[i][k] / a[k][k];
            for (int j = k; j < n; j++) a[i][j] -= f * a[k][j];
            b[i] -= f * b[k];
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (int j = i + 1; j < n; j++) s -= a[i][j] * b[j];
        b[i] = s / a[i][i];
    }
    return 0;
}

/* The mass matrix at angles phi, psi. */
static void mass_matrix(const ref_model *m, double phi, double psi, double M[5][5]) {
    const double c = cos(phi), s = sin(phi);
    const double cwx = c * m->cbx - s * m->cby, cwy = s * m->cbx + c * m->cby;
    const double cp = cos(psi), sp = sin(psi);
    memset(M, 0, sizeof(double) * 25);
    M[0][0] = M[1][1] = m->Mt;
    M[0][2] = M[2][0] = -m->Mb * cwy;
    M[1][2] = M[2][1] = m->Mb * cwx;
    M[0][3] = M[3][0] = -m->mp * m->r * sp;
    M[1][3] = M[3][1] = m->mp * m->r * cp;
    M[2][2] = m->Ib + m->Mb * (m->cbx * m->cbx + m->cby * m->cby);
    M[3][3] = m->Io + m->mp * m->r * m->r;
}

/* Height above the waterline of the lowest point of foot i's D (the arc
   x = r2 cos t, y = mid + r1 sin t, |t| <= pi/2, and the flat face joining
   its ends), for the frame at height y, angle phi (sin s, cos c). */
static double lowest(const ref_model *m, int i, double y, double s, double c) {
    const double yc = y + s * m->foot[i].x + c * m->foot[i].mid;
    /* y(t) - yc = A cos t + B sin t */
    const double A = s * m->foot[i].r2, B = c * m->foot[i].r1;
    if (A <= 0.0) return yc - sqrt(A * A + B * B); /* the minimum lies on the arc */
    return yc - fabs(B);                            /* else at an end of the face */
}

/* Water forces on foot i (eqs 38-45), their point of application, for the
   state (x, y, phi) and velocities (vx, vy, w). */
static void water_force(const ref_model *m, int i, const double q[4], const double v[4], double s, double c,
                        double *Fx, double *Fy, double *Px, double *Py) {
    const amph_hydro_coef *k = &m->foot[i].c;
    const double h = 2.0 * m->foot[i].r1;
    double ylow, d;
    if (m->leg) {
        /* Sections 3.2, 4: one point per foot, the leg line at the foot's
           bottom; its height is eqs 38-45's y */
        const double lx = m->foot[i].x, ly = m->foot[i].bottom;
        *Px = q[0] + c * lx - s * ly;
        *Py = q[1] + s * lx + c * ly;
        ylow = *Py - m->water_y;
        d = fmin(fmax(-ylow, 0.0), h);
    } else {
        ylow = lowest(m, i, q[1], s, c) - m->water_y;
        d = fmin(fmax(-ylow, 0.0), h);
        const double lx = m->foot[i].x + 0.5 * m->foot[i].r2eq, ly = m->foot[i].bottom + 0.5 * d;
        *Px = q[0] + c * lx - s * ly;
        *Py = q[1] + s * lx + c * ly;
    }
    *Fx = *Fy = 0.0;
    if (!m->water || !(ylow < 0.0)) return;
    const double ux = v[0] - v[2] * (*Py - q[1]), uy = v[1] + v[2] * (*Px - q[0]);
    const double cx = ux >= 0.0 ? k->cx_fwd : k->cx_back, cy = uy >= 0.0 ? k->cy_fwd : k->cy_back;
    *Fx = -0.5 * k->rho * cx * k->length * d * ux * fabs(ux)  /* drag, eqs 38-39 */
          + k->lift_dir * 0.5 * k->rho * k->cl * k->length * k->r2 * (d / h) * uy * uy; /* lift, eq 40 */
    *Fy = k->rho * k->g * k->length * m->foot[i].r2eq * d     /* buoyancy, eqs 42-43 */
          - 0.5 * k->rho * cy * k->length * m->foot[i].r2eq * uy * fabs(uy); /* drag, eqs 44-45 */
}

/* Generalized forces without the motor: gravity, water, velocity terms;
   (c, s) and (cp, sp) are the cosine and sine of phi and psi. */
static void forces_at(const ref_model *m, const double q[4], const double v[4], double c, double s, double cp,
                      double sp, double Q[4]) {
    const double cwx = c * m->cbx - s * m->cby, cwy = s * m->cbx + c * m->cby;
    Q[0] = m->Mb * cwx * v[2] * v[2] + m->mp * m->r * cp * v[3] * v[3];
    Q[1] = -m->Mt * m->g + m->Mb * cwy * v[2] * v[2] + m->mp * m->r * sp * v[3] * v[3];
    Q[2] = -m->Mb * m->g * cwx;
    Q[3] = -m->mp * m->g * m->r * cp;
    for (int i = 0; i < 2; i++) {
        double Fx, Fy, Px, Py;
        water_force(m, i, q, v, s, c, &Fx, &Fy, &Px, &Py);
        Q[0] += Fx;
        Q[1] += Fy;
        Q[2] += (Px - q[0]) * Fy - (Py - q[1]) * Fx;
    }
}

static void forces(const ref_model *m, const double q[4], const double v[4], double Q[4]) {
    forces_at(m, q, v, cos(q[2]), sin(q[2]), cos(q[3]), sin(q[3]), Q);
}

/* Accelerations and the motor torque at (q, v). */
static int accel(const ref_model *m, const double q[4], const double v[4], double a[4], double *tau) {
    double M[5][5], b[5], Q[4];
    mass_matrix(m, q[2], q[3], M);
    forces(m, q, v, Q);
    /* the motor: torque tau on the eccentric, -tau on the frame (e = 0,0,-1,1) */
    if (m->speed_mode) {
        M[0][4] = M[1][4] = M[4][0] = M[4][1] = 0.0;
        M[2][4] = 1.0, M[3][4] = -1.0; /* M a - e tau = Q */
        M[4][2] = -1.0, M[4][3] = 1.0; /* e . a = 0 */
        M[4][4] = 0.0;
        for (int i = 0; i < 4; i++) b[i] = Q[i];
        b[4] = 0.0;
        if (solve(5, M, b) != 0) return -1;
        *tau = b[4];
    } else {
        for (int i = 0; i < 4; i++) b[i] = Q[i];
        b[2] -= m->torque, b[3] += m->torque;
        if (solve(4, M, b) != 0) return -1;
        *tau = m->torque;
    }
    for (int i = 0; i < 4; i++) a[i] = b[i];
    return 0;
}

/* Net vertical force and torque about the centre of mass at rest at
   height y, angle phi (eccentric at phi + angle0). */
static void rest_residual(const ref_model *m, double y, double phi, double angle0, double *fy, double *tz) {
    const double q[4] = {0.0, y, phi, phi + angle0}, v[4] = {0.0, 0.0, 0.0, 0.0};
    const double c = cos(phi), s = sin(phi);
    const double gx = (m->Mb * (c * m->cbx - s * m->cby) + m->mp * m->r * cos(q[3])) / m->Mt;
    *fy = -m->Mt * m->g;
    *tz = 0.0;
    for (int i = 0; i < 2; i++) {
        double Fx, Fy, Px, Py;
        water_force(m, i, q, v, s, c, &Fx, &Fy, &Px, &Py);
        *fy += Fy;
        *tz += (Px - gx) * Fy;
    }
}

static int ref_integrate(const ref_model *m, double q[4], double v[4], double dt, long steps, long first,
                         double *sx, double *buf_th, double *buf_p, double *buf_pw);
static int ref_window(const amph_model *cm, double dt, long n, const double *sx, const double *buf_th,
                      const double *buf_p, const double *buf_pw, ref_result *out);

static int floor_integrate(const ref_model *m, double q[4], double v[4], double dt, long steps, long first,
                           double *sx, double *buf_th, double *buf_p, double *buf_pw, double *wall);

/* The state at rest with the motor just started, in (q, v). */
static int start_state(const amph_model *cm, const ref_model *mp, double q[4], double v[4]) {
    const ref_model m = *mp;
    /* static equilibrium: Newton on (y, phi) from the formula's draft */
    double y = m.water_y - cm->geom.foot[0].bottom_y -
               m.Mt / (2.0 * m.foot[0].c.rho * m.foot[0].c.length * m.foot[0].r2eq);
    double phi = 0.0;
    for (int it = 0; it < 50 && m.water && m.g > 0.0; it++) {
        double f, t, f1, t1, f2, t2;
        rest_residual(&m, y, phi, cm->motor.angle0, &f, &t);
        if (fabs(f) < 1e-13 && fabs(t) < 1e-15) break;
        rest_residual(&m, y + 1e-7, phi, cm->motor.angle0, &f1, &t1);
        rest_residual(&m, y, phi + 1e-6, cm->motor.angle0, &f2, &t2);
        double a = (f1 - f) / 1e-7, b = (f2 - f) / 1e-6, c = (t1 - t) / 1e-7, d = (t2 - t) / 1e-6;
        double det = a * d - b * c;
        if (!(fabs(det) > 0.0)) break;
        y -= (f * d - b * t) / det;
        phi -= (a * t - c * f) / det;
    }
    q[0] = 0.0, q[1] = y, q[2] = phi, q[3] = phi + cm->motor.angle0;
    /* the motor starts: an internal impulse J along e gives theta' = w0 */
    const double w0 = m.speed_mode ? m.omega : cm->motor.omega0;
    double M[5][5], b[5] = {0.0, 0.0, 0.0, 0.0, w0};
    mass_matrix(&m, q[2], q[3], M);
    M[2][4] = 1.0, M[3][4] = -1.0, M[4][2] = -1.0, M[4][3] = 1.0;
    if (solve(5, M, b) != 0) return -1;
    for (int i = 0; i < 4; i++) v[i] = b[i];
    return 0;
}

/* Runs with RK4 (floor 0) or the floor's semi-implicit Euler (floor 1). */
static int run_with(const amph_model *cm, double settle, double measure, double dt, int floor_euler,
                    ref_result *out, double *wall) {
    if (cm->water.added_mass || !cm->frame.rigid) return -1;
    if (floor_euler && cm->motor.mode != AMPH_MOTOR_SPEED) return -1;
    ref_model m;
    model_of(cm, &m);
    double q[4], v[4];
    if (start_state(cm, &m, q, v) != 0) return -1;
    const long steps = lround((settle + measure) / dt), first = lround(settle / dt);
    /* samples of the measured part: time, centre of mass x, theta, pitch */
    const long n = steps - first + 1;
    if (n < 2) return -1;
    double *mem = malloc(4 * (size_t)n * sizeof *mem);
    if (!mem) return -1;
    double *sx = mem, *buf_th = mem + n, *buf_p = mem + 2 * n, *buf_pw = mem + 3 * n;
    int rc = floor_euler ? floor_integrate(&m, q, v, dt, steps, first, sx, buf_th, buf_p, buf_pw, wall)
                         : ref_integrate(&m, q, v, dt, steps, first, sx, buf_th, buf_p, buf_pw);
    if (rc == 0) rc = ref_window(cm, dt, n, sx, buf_th, buf_p, buf_pw, out);
    free(mem);
    return rc;
}

int ref_run(const amph_model *cm, double settle, double measure, double dt, ref_result *out) {
    return run_with(cm, settle, measure, dt, 0, out, NULL);
}

int ref_floor_run(const amph_model *cm, double settle, double measure, double dt, ref_result *out,
                  double *wall) {
    return run_with(cm, settle, measure, dt, 1, out, wall);
}

/* The floor's step: in speed mode psi' = phi' + omega exactly, so the
   4 x 4 system of (x, y, phi, psi) folds to 3 x 3 (the rows and columns of
   phi and psi summed: the motor's torque, + on psi and - on phi, drops out),
   solved in closed form; then semi-implicit Euler (velocities first). One
   sine and cosine of each angle a step. */
static int floor_integrate(const ref_model *mp, double q[4], double v[4], double dt, long steps, long first,
                           double *sx, double *buf_th, double *buf_p, double *buf_pw, double *wall) {
    const ref_model m = *mp;
    const double a33 = m.Ib + m.Mb * (m.cbx * m.cbx + m.cby * m.cby) + m.Io + m.mp * m.r * m.r;
    const double t0 = amph_clock_seconds();
    for (long k = 0; k <= steps; k++) {
        const double c = cos(q[2]), s = sin(q[2]), cp = cos(q[3]), sp = sin(q[3]);
        if (k >= first) {
            long j = k - first;
            sx[j] = (m.Mb * (q[0] + c * m.cbx - s * m.cby) + m.mp * (q[0] + m.r * cp)) / m.Mt;
            buf_th[j] = q[3] - q[2];
            buf_p[j] = q[2];
            buf_pw[j] = 0.0; /* not measured by the floor */
        }
        if (k == steps) break;
        double Q[4];
        forces_at(&m, q, v, c, s, cp, sp, Q);
        const double cwx = c * m.cbx - s * m.cby, cwy = s * m.cbx + c * m.cby;
        const double a13 = -m.Mb * cwy - m.mp * m.r * sp, a23 = m.Mb * cwx + m.mp * m.r * cp;
        const double b0 = Q[0], b1 = Q[1], b2 = Q[2] + Q[3];
        const double ph = (b2 - (a13 * b0 + a23 * b1) / m.Mt) / (a33 - (a13 * a13 + a23 * a23) / m.Mt);
        v[0] += dt * (b0 - a13 * ph) / m.Mt;
        v[1] += dt * (b1 - a23 * ph) / m.Mt;
        v[2] += dt * ph;
        v[3] = v[2] + m.omega;
        for (int i = 0; i < 4; i++) q[i] += dt * v[i];
    }
    if (wall) *wall = amph_clock_seconds() - t0;
    return isfinite(q[0]) && isfinite(q[1]) && isfinite(q[2]) ? 0 : -1;
}

/* Steps from (q, v), keeping the samples from step `first` on. */
static int ref_integrate(const ref_model *mp, double q[4], double v[4], double dt, long steps, long first, double *sx,
                         double *buf_th, double *buf_p, double *buf_pw) {
    const ref_model m = *mp;
    double tau = 0.0;
    for (long k = 0; k <= steps; k++) {
        if (k >= first) {
            long j = k - first;
            const double c = cos(q[2]), s = sin(q[2]);
            sx[j] = (m.Mb * (q[0] + c * m.cbx - s * m.cby) + m.mp * (q[0] + m.r * cos(q[3]))) / m.Mt;
            buf_th[j] = q[3] - q[2];
            buf_p[j] = q[2];
            double a[4];
            if (accel(&m, q, v, a, &tau) != 0) return -1;
            buf_pw[j] = tau * (v[3] - v[2]);
        }
        if (k == steps) break;
        /* classical RK4 on (q, v) */
        double k1q[4], k1v[4], k2q[4], k2v[4], k3q[4], k3v[4], k4q[4], k4v[4], qt[4], vt[4], t_;
        for (int i = 0; i < 4; i++) k1q[i] = v[i];
        if (accel(&m, q, v, k1v, &t_) != 0) return -1;
        for (int i = 0; i < 4; i++) qt[i] = q[i] + 0.5 * dt * k1q[i], vt[i] = v[i] + 0.5 * dt * k1v[i];
        for (int i = 0; i < 4; i++) k2q[i] = vt[i];
        if (accel(&m, qt, vt, k2v, &t_) != 0) return -1;
        for (int i = 0; i < 4; i++) qt[i] = q[i] + 0.5 * dt * k2q[i], vt[i] = v[i] + 0.5 * dt * k2v[i];
        for (int i = 0; i < 4; i++) k3q[i] = vt[i];
        if (accel(&m, qt, vt, k3v, &t_) != 0) return -1;
        for (int i = 0; i < 4; i++) qt[i] = q[i] + dt * k3q[i], vt[i] = v[i] + dt * k3v[i];
        for (int i = 0; i < 4; i++) k4q[i] = vt[i];
        if (accel(&m, qt, vt, k4v, &t_) != 0) return -1;
        for (int i = 0; i < 4; i++) {
            q[i] += dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]);
            v[i] += dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
        if (!isfinite(q[0]) || !isfinite(q[1]) || !isfinite(q[2]) || !isfinite(v[3])) return -1;
    }
    return 0;
}

/* The metrics over the last whole turns of the n samples. */
static int ref_window(const amph_model *cm, double dt, long n, const double *sx, const double *buf_th,
                      const double *buf_p, const double *buf_pw, ref_result *out) {
    /* the window: whole turns of theta ending at the last sample */
    const long last = n - 1;
    const double th1 = buf_th[last], dth = th1 - buf_th[0];
    const int turns = (int)floor(fabs(dth) / (2.0 * M_PI) + 1e-9);
    const double dir = dth >= 0.0 ? 1.0 : -1.0;
    double t0 = 0.0, x0 = sx[0];
    long k0 = 0;
    if (turns > 0) {
        const double target = th1 - dir * 2.0 * M_PI * turns;
        for (long k = last; k-- > 0;) {
            double a = buf_th[k] - target, b = buf_th[k + 1] - target;
            if ((a <= 0.0 && b >= 0.0) || (a >= 0.0 && b <= 0.0)) {
                double u = a == b ? 0.0 : a / (a - b);
                t0 = ((double)k + u) * dt;
                x0 = sx[k] + u * (sx[k + 1] - sx[k]);
                k0 = k + 1;
                break;
            }
        }
    }
    const double span = (double)last * dt - t0;
    if (!(span > 0.0)) return -1;
    double pmin = INFINITY, pmax = -INFINITY, pw = 0.0;
    for (long k = k0; k <= last; k++) {
        pmin = fmin(pmin, buf_p[k]);
        pmax = fmax(pmax, buf_p[k]);
        pw += buf_pw[k];
    }
    out->speed = (sx[last] - x0) / span;
    out->speed_bl = out->speed / cm->frame.L_h;
    out->pitch_min = pmin * 180.0 / M_PI;
    out->pitch_max = pmax * 180.0 / M_PI;
    out->omega_mean = (th1 - (turns > 0 ? th1 - dir * 2.0 * M_PI * turns : buf_th[0])) / span;
    out->power = pw / (double)(last - k0 + 1);
    out->turns = turns;
    return 0;
}
