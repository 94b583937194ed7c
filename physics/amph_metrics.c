// SPDX-License-Identifier: MIT
// amphibox — metrics of a run over whole turns of the eccentric.
#include <complex.h>
#include <stddef.h>
#include <math.h>

#include "amph_robot.h"
#include "amph_sim.h"

/* Linear interpolation of a sample field at time t (s), samples [lo, hi]. */
static double lerp_at(const amph_sample *s, size_t k, double t, size_t field_off) {
    const double *a = (const double *)((const char *)&s[k] + field_off);
    const double *b = (const double *)((const char *)&s[k + 1] + field_off);
    double u = (t - s[k].t) / (s[k + 1].t - s[k].t);
    return *a + u * (*b - *a);
}

int amph_metrics_compute(const amph_trace *tr, double t_begin, const amph_model *m, amph_metrics *out,
                         amph_err *err) {
    size_t first = 0;
    while (first < tr->n && tr->s[first].t < t_begin) first++;
    if (tr->n < 2 || first + 1 >= tr->n)
        return amph_errf(err, "metrics: no samples after t = %.3f s (run longer than metrics.settle?)", t_begin);
    const amph_sample *s = tr->s;
    const size_t last = tr->n - 1;
    const double t1 = s[last].t, th1 = s[last].rotor_angle;
    const double turns = fabs(th1 - s[first].rotor_angle) / (2.0 * M_PI);
    const int periods = (int)floor(turns + 1e-9);
    const double dir = th1 >= s[first].rotor_angle ? 1.0 : -1.0;

    /* Start of the window: the last time the eccentric stood `periods` whole
       turns before its final angle; with no whole turn, the whole span. */
    double t0 = s[first].t, x0 = s[first].com_x, th0 = s[first].rotor_angle;
    size_t k0 = first;
    if (periods > 0) {
        const double target = th1 - dir * 2.0 * M_PI * periods;
        for (size_t k = last; k-- > first;) {
            double a = s[k].rotor_angle - target, b = s[k + 1].rotor_angle - target;
            if ((a <= 0.0 && b >= 0.0) || (a >= 0.0 && b <= 0.0)) {
                double u = a == b ? 0.0 : a / (a - b);
                t0 = s[k].t + u * (s[k + 1].t - s[k].t);
                x0 = lerp_at(s, k, t0, offsetof(amph_sample, com_x));
                th0 = target;
                k0 = k + 1;
                break;
            }
        }
    }
    const double span = t1 - t0;
    if (!(span > 0.0)) return amph_errf(err, "metrics: empty window");

    double pmin = INFINITY, pmax = -INFINITY, psum = 0.0;
    double complex hf = 0.0, hh = 0.0;
    size_t n = 0;
    for (size_t k = k0; k <= last; k++) {
        if (s[k].pitch < pmin) pmin = s[k].pitch;
        if (s[k].pitch > pmax) pmax = s[k].pitch;
        psum += s[k].motor_power;
        /* first harmonic against the eccentric's own angle, so that it holds
           in torque mode too; dir keeps the phase in time order */
        double complex e = cexp(-I * dir * s[k].rotor_angle);
        hf += s[k].fy_front * e;
        hh += s[k].fy_hind * e;
        n++;
    }
    amph_robot_geom g;
    amph_robot_geometry(m, &g);
    out->t0 = t0;
    out->t1 = t1;
    out->periods = periods;
    out->speed = (s[last].com_x - x0) / span;
    out->speed_bl = out->speed / m->L_h;
    out->pitch_min = pmin * 180.0 / M_PI;
    out->pitch_max = pmax * 180.0 / M_PI;
    out->pitch_amp = 0.5 * (out->pitch_max - out->pitch_min);
    out->omega_mean = (th1 - th0) / span;
    out->power = psum / (double)n;
    double weight = g.m_tot * m->g;
    out->cot = out->speed > 0.0 && weight > 0.0 ? out->power / (weight * out->speed) : NAN;
    if (periods > 0 && cabs(hf) > 0.0 && cabs(hh) > 0.0) { /* no turn, no first harmonic */
        double ph = (carg(hf) - carg(hh)) * 180.0 / M_PI;
        while (ph <= -180.0) ph += 360.0;
        while (ph > 180.0) ph -= 360.0;
        out->phase_fy = ph;
    } else {
        out->phase_fy = NAN;
    }
    return 0;
}
