// SPDX-License-Identifier: MIT
// amphibox — metrics of a run over whole turns of the eccentric, and the
// metric table.
#include <complex.h>
#include <stddef.h>
#include <stdlib.h>
#include <math.h>

#include "amph_metrics.h"
#include "amph_sim.h"

#define MET(name, unit, field, csv, doc) {name, unit, doc, offsetof(amph_metrics, field), csv, 0}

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
    {"thrust", "N", "mean pull of the robot on its tether (tether.on): its thrust at zero mean speed",
     offsetof(amph_metrics, thrust), 0, 1},
    {"cross_t", "s",
     "first time the hind foot was past the shore line ahead of its start, out of the water (from the water) or "
     "afloat (from dry ground); nan if never",
     offsetof(amph_metrics, cross_t), 2, 1},
    {"fx_drag", "N",
     "potential model: mean horizontal force of both feet's drag over the window, the drag's share of the thrust",
     offsetof(amph_metrics, fx_drag), 2, 1},
    {"fx_waves", "N",
     "potential model: mean horizontal force of both feet's radiated waves (damping, drift, added mass) over the "
     "window, the waves' share of the thrust",
     offsetof(amph_metrics, fx_waves), 2, 1},
};

size_t amph_metric_count(void) { return sizeof k_metrics / sizeof k_metrics[0]; }

const amph_metric_def *amph_metric_at(size_t i) { return i < amph_metric_count() ? &k_metrics[i] : NULL; }

double amph_metric_value(const amph_metrics *m, const amph_metric_def *d) {
    return *(const double *)((const char *)m + d->offset);
}

/* ---------------------------------------------------------------- meter */

/* A kept sample, with the running sums over every measured sample before it
   and the pitch range of the samples since the kept one before it. */
typedef struct kept {
    double t, com_x, theta, pitch;
    double seg_min, seg_max; /* pitch over (previous kept, this] */
    double psum;             /* motor power summed over the samples before this one */
    double tsum;             /* tether pull, the same */
    double dsum, wsum;       /* drag's and waves' horizontal force, the same */
    double complex hf, hh;   /* first-harmonic sums before this one */
    size_t n;                /* samples before this one: its index among the measured */
} kept;

struct amph_meter {
    double t_begin;
    size_t count;            /* samples added, before t_begin too */
    amph_sample first, last; /* of all samples added */
    /* the measured samples (t >= t_begin) */
    size_t n;                /* how many */
    double theta_head;       /* eccentric angle at the first: the window is measured from it */
    amph_sample head;
    double psum, pmin, pmax, tsum, dsum, wsum;
    double complex hf, hh;
    double seg_min, seg_max; /* pitch since the newest kept sample */
    double cross_t;          /* the first measured sample's t that had crossed (NaN: none yet) */
    kept cand;               /* the newest measured sample, ready to be kept */
    int cand_kept;           /* 1 when it was */
    kept *keep;
    size_t nkeep, capkeep;
    size_t merged; /* 1, or the steps one kept sample stands for */
};

amph_meter *amph_meter_create(amph_err *err) {
    amph_meter *m = calloc(1, sizeof *m);
    if (!m) {
        amph_errf(err, "metrics: out of memory");
        return NULL;
    }
    amph_meter_begin(m, 0.0);
    return m;
}

void amph_meter_destroy(amph_meter *m) {
    if (!m) return;
    free(m->keep);
    free(m);
}

void amph_meter_begin(amph_meter *m, double t_begin) {
    m->t_begin = t_begin;
    m->count = m->n = m->nkeep = 0;
    m->merged = 1;
    m->psum = m->tsum = m->dsum = m->wsum = 0.0;
    m->hf = m->hh = 0.0;
    m->pmin = m->seg_min = INFINITY;
    m->pmax = m->seg_max = -INFINITY;
    m->cand_kept = 0;
    m->cross_t = NAN;
}

size_t amph_meter_count(const amph_meter *m) { return m->count; }
const amph_sample *amph_meter_first(const amph_meter *m) { return m->count ? &m->first : NULL; }
const amph_sample *amph_meter_last(const amph_meter *m) { return m->count ? &m->last : NULL; }
double amph_meter_t_begin(const amph_meter *m) { return m->t_begin; }
size_t amph_meter_coarse(const amph_meter *m) { return m->merged; }
size_t amph_meter_kept(const amph_meter *m) { return m->nkeep; }

/* Halves the resolution: only samples whose index is a multiple of twice
   the stride stay (and the newest, which may open a bracket), the pitch
   range of those that go merged into the next that stays. From then on only
   samples on the new stride are kept. */
static void thin(amph_meter *m) {
    const size_t stride = 2 * m->merged;
    double lo = INFINITY, hi = -INFINITY;
    size_t w = 0;
    for (size_t r = 0; r < m->nkeep; r++) {
        kept k = m->keep[r];
        k.seg_min = fmin(k.seg_min, lo);
        k.seg_max = fmax(k.seg_max, hi);
        if (k.n % stride != 0 && r + 1 < m->nkeep) {
            lo = k.seg_min, hi = k.seg_max;
            continue;
        }
        lo = INFINITY, hi = -INFINITY;
        m->keep[w++] = k;
    }
    m->nkeep = w;
    m->merged = stride;
}

/* Keeps the candidate (the newest measured sample), with the pitch range
   since the kept sample before it. */
static int keep_candidate(amph_meter *m, amph_err *err) {
    if (m->cand_kept || m->cand.n % m->merged != 0) return 0;
    if (m->nkeep == m->capkeep) {
        if (m->capkeep >= AMPH_METER_KEEP) {
            thin(m);
        } else {
            size_t cap = m->capkeep ? 2 * m->capkeep : 1024;
            kept *p = realloc(m->keep, cap * sizeof *p);
            if (!p) return amph_errf(err, "metrics: out of memory for %zu kept samples", cap);
            m->keep = p;
            m->capkeep = cap;
        }
    }
    kept *k = &m->keep[m->nkeep++];
    *k = m->cand;
    k->seg_min = fmin(m->seg_min, k->pitch);
    k->seg_max = fmax(m->seg_max, k->pitch);
    m->seg_min = INFINITY;
    m->seg_max = -INFINITY;
    m->cand_kept = 1;
    return 0;
}

/* The window starts where the eccentric stood a whole number of turns
   before its final angle, which lies within one turn of the head's angle:
   only a pair of successive samples reaching into that range can hold it. */
static int reaches_first_turn(const amph_meter *m, double a, double b) {
    const double R = 2.0 * M_PI * (1.0 + 1e-9);
    return fmax(a, b) >= m->theta_head - R && fmin(a, b) <= m->theta_head + R;
}

int amph_meter_add(amph_meter *m, const amph_sample *s, amph_err *err) {
    const double theta_prev = m->last.rotor_angle;
    if (m->count == 0) m->first = *s;
    m->count++;
    m->last = *s;
    if (s->t < m->t_begin) return 0;
    if (m->n == 0) {
        m->head = *s;
        m->theta_head = s->rotor_angle;
    }
    /* the pair (previous, this) may hold the window's start: keep both */
    const int bracket = m->n == 0 || reaches_first_turn(m, theta_prev, s->rotor_angle);
    if (bracket && m->n > 0 && keep_candidate(m, err) < 0) return -1;
    m->cand = (kept){.t = s->t, .com_x = s->com_x, .theta = s->rotor_angle, .pitch = s->pitch,
                     .psum = m->psum, .tsum = m->tsum, .dsum = m->dsum, .wsum = m->wsum, .hf = m->hf, .hh = m->hh,
                     .n = m->n};
    m->cand_kept = 0;
    if (bracket && keep_candidate(m, err) < 0) return -1;
    if (!m->cand_kept) {
        m->seg_min = fmin(m->seg_min, s->pitch);
        m->seg_max = fmax(m->seg_max, s->pitch);
    }
    m->pmin = fmin(m->pmin, s->pitch);
    m->pmax = fmax(m->pmax, s->pitch);
    m->psum += s->motor_power;
    m->tsum += s->tether_fx;
    m->dsum += s->fx_drag;
    m->wsum += s->fx_waves;
    if (s->crossed && isnan(m->cross_t)) m->cross_t = s->t;
    /* first harmonic against the eccentric's own angle, so that it holds in
       torque mode too; the direction is applied when read (conjugate) */
    double complex e = cexp(-I * s->rotor_angle);
    m->hf += s->fy_front * e;
    m->hh += s->fy_hind * e;
    m->n++;
    return 0;
}

int amph_meter_read(const amph_meter *m, const amph_model *cm, amph_metrics *out, amph_err *err) {
    if (m->n < 2)
        return amph_errf(err, "metrics: no samples after t = %.3f s (run longer than metrics.settle?)",
                         m->t_begin > 0.0 ? m->t_begin : 0.0);
    const amph_sample *last = &m->last;
    const double t1 = last->t, th1 = last->rotor_angle;
    const double turns = fabs(th1 - m->theta_head) / (2.0 * M_PI);
    const int periods = (int)floor(turns + 1e-9);
    const double dir = th1 >= m->theta_head ? 1.0 : -1.0;

    /* Start of the window: the last time the eccentric stood `periods` whole
       turns before its final angle; with no whole turn, the whole span. */
    double t0 = m->head.t, x0 = m->head.com_x, th0 = m->theta_head;
    double psum0 = 0.0, tsum0 = 0.0, dsum0 = 0.0, wsum0 = 0.0, pmin = m->pmin, pmax = m->pmax;
    double complex hf0 = 0.0, hh0 = 0.0;
    size_t n0 = 0;
    if (periods > 0) {
        const double target = th1 - dir * 2.0 * M_PI * periods;
        /* the kept samples, and the newest when it fell between strides */
        const size_t nk = m->nkeep + !m->cand_kept;
        for (size_t j = nk - 1; j-- > 0;) {
            const kept *ka = &m->keep[j], *kb = j + 1 < m->nkeep ? &m->keep[j + 1] : &m->cand;
            double a = ka->theta - target, b = kb->theta - target;
            if ((a <= 0.0 && b >= 0.0) || (a >= 0.0 && b <= 0.0)) {
                double u = a == b ? 0.0 : a / (a - b);
                t0 = ka->t + u * (kb->t - ka->t);
                x0 = ka->com_x + (t0 - ka->t) / (kb->t - ka->t) * (kb->com_x - ka->com_x);
                th0 = target;
                /* the window's first sample is kb */
                psum0 = kb->psum, tsum0 = kb->tsum, hf0 = kb->hf, hh0 = kb->hh, n0 = kb->n;
                dsum0 = kb->dsum, wsum0 = kb->wsum;
                pmin = kb->pitch, pmax = kb->pitch;
                if (kb != &m->cand) pmin = fmin(pmin, m->seg_min), pmax = fmax(pmax, m->seg_max);
                for (size_t i = j + 2; i < m->nkeep; i++) {
                    pmin = fmin(pmin, m->keep[i].seg_min);
                    pmax = fmax(pmax, m->keep[i].seg_max);
                }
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
    const size_t n = m->n - n0;
    /* summed against exp(-i theta); a backward-turning eccentric is read
       in time order by conjugating (dir = -1) */
    double complex hf = m->hf - hf0, hh = m->hh - hh0;
    if (dir < 0.0) hf = conj(hf), hh = conj(hh);

    out->t0 = t0;
    out->t1 = t1;
    out->periods = periods;
    out->speed = (last->com_x - x0) / span;
    out->speed_bl = out->speed / cm->frame.L_h;
    out->pitch_min = pmin * 180.0 / M_PI;
    out->pitch_max = pmax * 180.0 / M_PI;
    out->pitch_amp = 0.5 * (out->pitch_max - out->pitch_min);
    out->omega_mean = (th1 - th0) / span;
    out->power = (m->psum - psum0) / (double)n;
    /* the robot pulls on the tether with minus the tether's pull on it */
    out->thrust = cm->tether.on ? -(m->tsum - tsum0) / (double)n : NAN;
    double weight = cm->geom.m_tot * cm->opt.g;
    out->cross_t = m->cross_t;
    /* the split the potential model makes (nan under the others) */
    const int potential = cm->water.model == AMPH_WATER_POTENTIAL;
    out->fx_drag = potential ? (m->dsum - dsum0) / (double)n : NAN;
    out->fx_waves = potential ? (m->wsum - wsum0) / (double)n : NAN;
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

int amph_metrics_compute(const amph_trace *tr, double t_begin, const amph_model *cm, amph_metrics *out,
                         amph_err *err) {
    amph_meter *m = amph_meter_create(err);
    if (!m) return -1;
    amph_meter_begin(m, t_begin);
    int rc = 0;
    for (size_t k = 0; k < tr->n && rc == 0; k++) rc = amph_meter_add(m, &tr->s[k], err);
    if (rc == 0) rc = amph_meter_read(m, cm, out, err);
    amph_meter_destroy(m);
    return rc;
}
