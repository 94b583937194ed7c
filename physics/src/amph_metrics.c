// SPDX-License-Identifier: MIT
// amphibox — metrics of a run over whole turns of the eccentric, and the
// metric table.
#include <complex.h>
#include <stddef.h>
#include <math.h>

#include "amph_metrics.h"
#include "amph_sim.h"

#define MET(name, unit, field, csv, doc) {name, unit, doc, offsetof(amph_metrics, field), csv}

static const amph_metric_def k_metrics[] = {
    MET("speed", "m/s", speed, 1, "mean forward speed of the centre of mass over the window"),
    MET("speed", "BL/s", speed_bl, 1, "the same in body lengths (robot.L_h) per second"),
    MET("pitch_min", "deg", pitch_min, 1, "lowest body angle in the window (+ nose up)"),
    MET("pitch_max", "deg", pitch_max, 1, "highest body angle in the window"),
    MET("pitch_amp", "deg", pitch_amp, 0, "half the pitch range, (pitch_max - pitch_min) / 2"),
    MET("omega_mean", "rad/s", omega_mean, 1, "mean eccentric speed relative to the body: turns over time"),
    MET("power", "W", power, 1, "mean motor power, torque times relative speed"),
    MET("cot", "-", cot, 1, "cost of transport P / (m_tot g v); nan when the robot does not go forward"),
    MET("phase_fy", "deg", phase_fy, 1,
        "first-harmonic phase of the front foot's vertical water force minus the hind foot's"),
};

size_t amph_metric_count(void) { return sizeof k_metrics / sizeof k_metrics[0]; }

const amph_metric_def *amph_metric_at(size_t i) { return i < amph_metric_count() ? &k_metrics[i] : NULL; }

double amph_metric_value(const amph_metrics *m, const amph_metric_def *d) {
    return *(const double *)((const char *)m + d->offset);
}

/* Linear interpolation of a sample field at time t (s), samples [lo, hi]. */
static double lerp_at(const amph_sample *s, size_t k, double t, size_t field_off) {
    const double *a = (const double *)((const char *)&s[k] + field_off);
    const double *b = (const double *)((const char *)&s[k + 1] + field_off);
    double u = (t - s[k].t) / (s[k + 1].t - s[k].t);
    return *a + u * (*b - *a);
}

int amph_metrics_compute(const amph_trace *tr, double t_begin, const amph_compiled *cm, amph_metrics *out,
                         amph_err *err) {
    size_t first = 0;
    while (first < tr->n && tr->s[first].t < t_begin) first++;
    if (tr->n < 2 || first + 1 >= tr->n)
        return amph_errf(err, "metrics: no samples after t = %.3f s (run longer than metrics.settle?)",
                         t_begin > 0.0 ? t_begin : 0.0);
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
    /* In speed mode the eccentric turns at exactly motor.omega: a window
       with no whole turn is a run too short to measure, not a stall. */
    if (periods == 0 && cm->motor.mode == AMPH_MOTOR_SPEED && cm->motor.omega != 0.0)
        return amph_errf(err,
                         "metrics: the %.3g s measured hold no whole turn of the eccentric (one turn takes %.3g s "
                         "at motor.omega %g rad/s): run longer than metrics.settle plus a turn",
                         span, 2.0 * M_PI / fabs(cm->motor.omega), cm->motor.omega);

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
    out->t0 = t0;
    out->t1 = t1;
    out->periods = periods;
    out->speed = (s[last].com_x - x0) / span;
    out->speed_bl = out->speed / cm->frame.L_h;
    out->pitch_min = pmin * 180.0 / M_PI;
    out->pitch_max = pmax * 180.0 / M_PI;
    out->pitch_amp = 0.5 * (out->pitch_max - out->pitch_min);
    out->omega_mean = (th1 - th0) / span;
    out->power = psum / (double)n;
    double weight = cm->geom.m_tot * cm->opt.g;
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
