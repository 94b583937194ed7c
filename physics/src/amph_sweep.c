// SPDX-License-Identifier: MIT
// amphibox — the sweep engine: the points of a range, a list or a grid, each
// run in a fresh world (amph_experiment_point) on a pool of pthreads, kept in
// order so that the result is the same whatever the number of threads.
#include "amph_sweep.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amph_clock.h"
#include "amph_model.h"
#include "amph_sim.h"

/// Most points one sweep may have.
#define MAX_POINTS 1000000u

/// Most worker threads.
#define MAX_THREADS 256

amph_sweep_def amph_sweep_default_def(void) {
    amph_sweep_def d;
    memset(&d, 0, sizeof d);
    d.settle = 15.0;
    d.measure = 15.0;
    d.threads = 0;
    return d;
}

int amph_sweep_count(double from, double to, double step, size_t *n, amph_err *err) {
    if (!isfinite(from) || !isfinite(to) || !isfinite(step))
        return amph_errf(err, "FROM, TO and STEP must be finite numbers");
    if (step == 0.0) return amph_errf(err, "STEP must not be 0");
    double q = (to - from) / step;
    if (q < 0.0)
        return amph_errf(err, "STEP %g goes away from TO (from %g to %g needs a %s step)", step, from, to,
                         to > from ? "positive" : "negative");
    double count = floor(q + 1e-9) + 1.0;
    if (!(count <= MAX_POINTS)) return amph_errf(err, "%.3g points are more than a sweep may have (%u)", count, MAX_POINTS);
    *n = (size_t)count;
    return 0;
}

/* Value i of the range from..to by step, SI, kept from overshooting `to`. */
static double range_at(double from, double to, double step, size_t i) {
    double x = from + (double)i * step;
    if (step > 0.0 && x > to) x = to;
    if (step < 0.0 && x < to) x = to;
    return x;
}

double amph_sweep_value(const amph_sweep_def *def, size_t i) { return range_at(def->from, def->to, def->step, i); }

/* ---------------------------------------------------------------- values */

/* The outline a shape row's value x stands for, or NULL (a built-in one,
   or an index that outlines[0..n) does not hold). */
const amph_sweep_outline *amph_sweep_outline_of(const amph_param *p, double x, const amph_sweep_outline *outlines,
                                            int n) {
    if (!amph_param_is_shape_row(p) || !(x < 0.0)) return NULL;
    const double k = -1.0 - x;
    return k == floor(k) && k < n ? &outlines[(int)k] : NULL;
}

/* Gives row p the value x in m: an outline as `set NAME FILE` gives it
   (shape AMPH_SHAPE_FILE, the outline and its text), any other value by
   the table (range checked). */
static int put_value(amph_spec *m, const amph_param *p, double x, const amph_sweep_outline *outlines, int n,
                     amph_err *err) {
    const amph_sweep_outline *o = amph_sweep_outline_of(p, x, outlines, n);
    if (o) return amph_spec_set_foot_outline(m, amph_param_foot_of(p), &o->o, o->text, err);
    if (amph_param_is_shape_row(p) && x < 0.0) return amph_errf(err, "%s: no outline %g in this sweep", p->name, -1.0 - x);
    return amph_param_set(m, p, x, err);
}

int amph_sweep_axes(const amph_sweep_def *def, amph_sweep_axis *axes, size_t *total, amph_err *err) {
    int na = def->naxes;
    if (na == 0) {
        if (!def->param) return amph_errf(err, "no parameter to sweep");
        memset(&axes[0], 0, sizeof axes[0]);
        axes[0].param = def->param;
        axes[0].from = def->from, axes[0].to = def->to, axes[0].step = def->step;
        na = 1;
    } else {
        if (na < 0 || na > AMPH_SWEEP_MAX_AXES)
            return amph_errf(err, "a sweep varies 1 to %d parameters, got %d", AMPH_SWEEP_MAX_AXES, na);
        memcpy(axes, def->axis, (size_t)na * sizeof *axes);
    }
    double count = 1.0;
    for (int a = 0; a < na; a++) {
        if (!axes[a].param) return amph_errf(err, "no parameter to sweep");
        for (int b = 0; b < a; b++)
            if (axes[b].param == axes[a].param) return amph_errf(err, "%s is swept twice", axes[a].param->name);
        size_t k;
        if (axes[a].nlist > 0) {
            if (axes[a].nlist > AMPH_SWEEP_MAX_LIST)
                return amph_errf(err, "a list holds %d values at most", AMPH_SWEEP_MAX_LIST);
            k = (size_t)axes[a].nlist;
            for (int v = 0; v < axes[a].nlist; v++)
                if (amph_param_is_shape_row(axes[a].param) && axes[a].list[v] < 0.0 &&
                    !amph_sweep_outline_of(axes[a].param, axes[a].list[v], def->outline, def->noutlines))
                    return amph_errf(err, "%s: value %d names an outline the sweep does not hold", axes[a].param->name,
                                     v + 1);
        } else if (amph_sweep_count(axes[a].from, axes[a].to, axes[a].step, &k, err) != 0) {
            return -1;
        }
        count *= (double)k;
    }
    if (!(count <= MAX_POINTS)) return amph_errf(err, "%.3g points are more than a sweep may have (%u)", count, MAX_POINTS);
    *total = (size_t)count;
    return na;
}

/* The values of global point g: the first axis slowest. */
void amph_sweep_point_values(const amph_sweep_axis *axes, int na, size_t g, double *x) {
    for (int a = na - 1; a >= 0; a--) {
        size_t k;
        if (axes[a].nlist > 0) {
            k = (size_t)axes[a].nlist;
            x[a] = axes[a].list[g % k];
        } else {
            amph_sweep_count(axes[a].from, axes[a].to, axes[a].step, &k, NULL);
            x[a] = range_at(axes[a].from, axes[a].to, axes[a].step, g % k);
        }
        g /= k;
    }
}

const char *amph_point_status_name(int st) {
    switch (st) {
    case AMPH_POINT_OK: return "ok";
    case AMPH_POINT_BLEW_UP: return "blew_up";
    case AMPH_POINT_POOL_END: return "pool_end";
    case AMPH_POINT_UNRESOLVED: return "unresolved";
    case AMPH_POINT_FELL: return "fell";
    case AMPH_POINT_NOT_MEASURED: return "not_measured";
    default: return "failed";
    }
}

/* What a point's failure message says happened. */
static int classify(const char *msg) {
    if (strstr(msg, "blew up")) return AMPH_POINT_BLEW_UP;
    if (strstr(msg, "of the pool")) return AMPH_POINT_POOL_END;
    if (strstr(msg, "not resolving")) return AMPH_POINT_UNRESOLVED;
    if (strstr(msg, "falls") || strstr(msg, "left the scene")) return AMPH_POINT_FELL;
    if (strstr(msg, "metrics:")) return AMPH_POINT_NOT_MEASURED;
    return AMPH_POINT_FAILED;
}

/* Point i's values into m (checked before the sweep started). */
static void set_point(amph_spec *m, const amph_sweep_result *r, size_t i) {
    for (int a = 0; a < r->naxes; a++)
        put_value(m, r->param[a], r->x[i * (size_t)r->naxes + (size_t)a], r->outline, r->noutlines, NULL);
}

void amph_sweep_describe_point(const amph_sweep_result *r, size_t i, char *buf, size_t n) {
    size_t len = 0;
    buf[0] = '\0';
    for (int a = 0; a < r->naxes && len < n; a++) {
        const amph_param *p = r->param[a];
        const double x = r->x[i * (size_t)r->naxes + (size_t)a];
        const amph_sweep_outline *o = amph_sweep_outline_of(p, x, r->outline, r->noutlines);
        char v[320];
        amph_param_format_number(p, x, v, sizeof v);
        if (p->kind == AMPH_REAL) snprintf(v, sizeof v, "%.9g", x);
        if (o) snprintf(v, sizeof v, amph_outline_text_is_inline(o->text) ? "\"%.300s\"" : "%.300s", o->text);
        int dimless = strcmp(p->unit, "-") == 0;
        int w = snprintf(buf + len, n - len, "%s%s = %s%s%s", a ? ", " : "", p->name, v, dimless ? "" : " ",
                         dimless ? "" : p->unit);
        if (w < 0) break;
        len += (size_t)w;
    }
}

typedef struct pool {
    const amph_spec *base;
    const amph_sweep_def *def;
    amph_sweep_result *res;
    pthread_mutex_t lock;
    size_t next; ///< next point to claim
    size_t done; ///< points finished
} pool;

/* A point's row when it failed: why, and NaN in every metric. */
static void fail_point(amph_sweep_result *r, size_t i, const char *why) {
    r->status[i] = classify(why);
    snprintf(r->why[i], sizeof r->why[i], "%.159s", why);
    amph_metrics nan_m;
    for (size_t k = 0; k < amph_metric_count(); k++) *(double *)((char *)&nan_m + amph_metric_at(k)->offset) = NAN;
    nan_m.t0 = nan_m.t1 = NAN;
    nan_m.periods = 0;
    r->m[i] = nan_m;
}

static void run_point(const pool *pl, size_t i) {
    amph_sweep_result *r = pl->res;
    amph_spec m = *pl->base;
    set_point(&m, r, i);
    amph_model cm;
    amph_err err = {{0}};
    int rc = amph_compile(&m, &cm, &err);
    if (rc == 0) rc = amph_experiment_point(&cm, pl->def->settle, pl->def->measure, &r->m[i], &err);
    if (rc != 0) fail_point(r, i, err.msg);
}

/* The points in order in one world (def->carry). */
static void carry_points(const amph_spec *base, const amph_sweep_def *def, amph_sweep_result *r) {
    amph_sim *s = NULL;
    size_t i = 0;
    for (; i < r->n; i++) {
        if (def->cancel && atomic_load(def->cancel)) break;
        amph_spec m = *base;
        set_point(&m, r, i);
        amph_model cm;
        amph_err err = {{0}};
        int rc = amph_compile(&m, &cm, &err);
        if (rc == 0 && !s) {
            s = amph_sim_create(&cm, &err);
            rc = s ? 0 : -1;
            if (rc == 0) rc = amph_experiment_continue(s, &cm, def->settle, def->measure, &r->m[i], &err);
        } else if (rc == 0) {
            rc = amph_experiment_continue(s, &cm, def->settle, def->measure, &r->m[i], &err);
        }
        r->ncarried = i + 1;
        if (def->progress) def->progress(def->progress_ctx, i + 1, r->n);
        if (rc != 0) {
            fail_point(r, i, err.msg);
            for (size_t k = i + 1; k < r->n; k++) {
                char why[160];
                snprintf(why, sizeof why, "not run: the world carried through the sweep failed at point %zu", i + 1);
                fail_point(r, k, why);
            }
            r->ncarried = r->n;
            break;
        }
    }
    if (s) amph_sim_destroy(s);
}

static void *worker(void *arg) {
    pool *pl = arg;
    const amph_sweep_def *def = pl->def;
    for (;;) {
        pthread_mutex_lock(&pl->lock);
        size_t i = pl->next;
        int stop = i >= pl->res->n || (def->cancel && atomic_load(def->cancel));
        if (!stop) pl->next++;
        pthread_mutex_unlock(&pl->lock);
        if (stop) break;
        run_point(pl, i);
        pthread_mutex_lock(&pl->lock);
        pl->done++;
        if (def->progress) def->progress(def->progress_ctx, pl->done, pl->res->n);
        pthread_mutex_unlock(&pl->lock);
    }
    return NULL;
}

int amph_sweep_run(const amph_spec *base, const amph_sweep_def *def, amph_sweep_result *out, amph_err *err) {
    memset(out, 0, sizeof *out);
    amph_sweep_axis axes[AMPH_SWEEP_MAX_AXES];
    size_t total;
    int na = amph_sweep_axes(def, axes, &total, err);
    if (na < 0) return -1;
    if (!(def->settle >= 0.0) || !isfinite(def->settle))
        return amph_errf(err, "settle must be a time >= 0, got %g s", def->settle);
    if (!(def->measure > 0.0) || !isfinite(def->measure))
        return amph_errf(err, "measure must be a time > 0, got %g s", def->measure);
    if (def->shard_n != 0 && !(def->shard_n >= 1 && def->shard_k >= 1 && def->shard_k <= def->shard_n))
        return amph_errf(err, "shard %d/%d: K must be 1 to N", def->shard_k, def->shard_n);
    const double steps = (def->settle + def->measure) / base->dt;
    if (steps > AMPH_SWEEP_MAX_POINT_STEPS)
        return amph_errf(err,
                         "settle %g s + measure %g s at sim.dt %g s is %.3g steps a point, more than a point may take "
                         "(%.3g)",
                         def->settle, def->measure, base->dt, steps, AMPH_SWEEP_MAX_POINT_STEPS);
    /* this shard's points: g = k - 1, k - 1 + N, ... */
    const size_t N = def->shard_n ? (size_t)def->shard_n : 1, k0 = def->shard_n ? (size_t)def->shard_k - 1 : 0;
    const size_t n = total > k0 ? (total - k0 + N - 1) / N : 0;
    if (n == 0) return amph_errf(err, "shard %d/%d of %zu points holds none", def->shard_k, def->shard_n, total);

    double t0 = amph_clock_seconds();
    out->x = malloc(n * (size_t)na * sizeof *out->x);
    out->m = calloc(n, sizeof *out->m);
    out->status = calloc(n, sizeof *out->status);
    out->why = calloc(n, sizeof *out->why);
    out->noutlines = def->noutlines;
    out->outline = def->noutlines > 0 ? malloc((size_t)def->noutlines * sizeof *out->outline) : NULL;
    if (out->outline) memcpy(out->outline, def->outline, (size_t)def->noutlines * sizeof *out->outline);
    if (!out->x || !out->m || !out->status || !out->why || (def->noutlines > 0 && !out->outline)) {
        amph_sweep_result_free(out);
        return amph_errf(err, "out of memory for %zu points", n);
    }
    out->n = n;
    out->total = total;
    out->naxes = na;
    for (int a = 0; a < na; a++) out->param[a] = axes[a].param;

    /* Check every point before running any. */
    char what[320];
    for (size_t i = 0; i < n; i++) {
        amph_sweep_point_values(axes, na, k0 + i * N, out->x + i * (size_t)na);
        amph_spec m = *base;
        amph_err e = {{0}};
        int bad = 0;
        for (int a = 0; a < na && !bad; a++)
            bad = put_value(&m, axes[a].param, out->x[i * (size_t)na + (size_t)a], def->outline, def->noutlines,
                            &e) != 0;
        if (bad || amph_spec_check(&m, &e) != 0) {
            amph_sweep_describe_point(out, i, what, sizeof what);
            amph_errf(err, "%s: %s", what, e.msg);
            amph_sweep_result_free(out);
            return -1;
        }
    }
    /* An axis that changes nothing a world reads (robot.E, or motor.torque
       in speed mode) would give identical rows: its two ends, the other
       axes at their first values, compiled the same. */
    for (int a = 0; a < na && !def->carry; a++) { /* (carried, one value twice is a longer run) */
        amph_spec lo = *base, hi = *base;
        double xa[AMPH_SWEEP_MAX_AXES], xb[AMPH_SWEEP_MAX_AXES];
        size_t stride = 1, ka;
        for (int b = na - 1; b > a; b--) {
            size_t kb;
            if (axes[b].nlist > 0) kb = (size_t)axes[b].nlist;
            else amph_sweep_count(axes[b].from, axes[b].to, axes[b].step, &kb, NULL);
            stride *= kb;
        }
        if (axes[a].nlist > 0) ka = (size_t)axes[a].nlist;
        else amph_sweep_count(axes[a].from, axes[a].to, axes[a].step, &ka, NULL);
        if (ka < 2) continue;
        amph_sweep_point_values(axes, na, 0, xa);
        amph_sweep_point_values(axes, na, (ka - 1) * stride, xb);
        for (int b = 0; b < na; b++) {
            put_value(&lo, axes[b].param, xa[b], def->outline, def->noutlines, NULL);
            put_value(&hi, axes[b].param, xb[b], def->outline, def->noutlines, NULL);
        }
        amph_model ca, cb;
        if (amph_compile(&lo, &ca, NULL) == 0 && amph_compile(&hi, &cb, NULL) == 0 &&
            amph_model_same_simulation(&ca, &cb)) {
            amph_errf(err, "%s does not change the simulation as set up here (motor.mode %s, robot.rigid %d, "
                           "water.added_mass %d): every point would give the same numbers",
                      axes[a].param->name, base->motor_mode == AMPH_MOTOR_SPEED ? "speed" : "torque", base->rigid,
                      base->added_mass);
            amph_sweep_result_free(out);
            return -1;
        }
    }

    if (def->carry) {
        if (def->shard_n != 0) {
            amph_sweep_result_free(out);
            return amph_errf(err, "continue carries one world through every point: it cannot be cut in shards");
        }
        for (int a = 0; a < na; a++)
            if (axes[a].param->rebuild) {
                amph_errf(err, "continue carries one world from point to point, but %s rebuilds it (sweep it "
                               "without continue: a fresh world a point)", axes[a].param->name);
                amph_sweep_result_free(out);
                return -1;
            }
        carry_points(base, def, out);
        out->threads = 1;
        out->with = def->with;
        out->wall_s = amph_clock_seconds() - t0;
        if (def->cancel && atomic_load(def->cancel) && out->ncarried < n) {
            amph_errf(err, "interrupted after %zu of %zu points (nothing written)", out->ncarried, n);
            amph_sweep_result_free(out);
            return -1;
        }
        for (size_t i = 0; i < n; i++)
            if (out->status[i] != AMPH_POINT_OK && out->nfailed++ == 0) out->first_failed = i;
        return 0;
    }

    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    int threads = def->threads > 0 ? def->threads : (cores > 0 ? (int)cores : 1);
    if (threads > MAX_THREADS) threads = MAX_THREADS;
    if ((size_t)threads > n) threads = (int)n;

    pool pl;
    memset(&pl, 0, sizeof pl);
    pl.base = base;
    pl.def = def;
    pl.res = out;
    pthread_mutex_init(&pl.lock, NULL);
    /* the first point alone: its time says how long the rest will take */
    double f0 = amph_clock_seconds();
    run_point(&pl, 0);
    out->first_s = amph_clock_seconds() - f0;
    pl.next = pl.done = 1;
    if (def->progress) def->progress(def->progress_ctx, 1, n);
    if (def->estimate && n > 1 && def->estimate(def->estimate_ctx, out->first_s, n, threads) != 0) {
        pthread_mutex_destroy(&pl.lock);
        amph_sweep_result_free(out);
        return amph_errf(err, "not started beyond the first of %zu points: the estimate was not accepted (nothing "
                              "written)", n);
    }

    pthread_t tid[MAX_THREADS];
    int started = 0;
    for (int k = 1; k < threads; k++) {
        if (pthread_create(&tid[started], NULL, worker, &pl) != 0) break;
        started++;
    }
    worker(&pl); /* this thread works too */
    for (int k = 0; k < started; k++) pthread_join(tid[k], NULL);
    pthread_mutex_destroy(&pl.lock);

    out->threads = started + 1;
    out->with = def->with;
    out->wall_s = amph_clock_seconds() - t0;
    if (def->cancel && atomic_load(def->cancel) && pl.done < n) {
        amph_errf(err, "interrupted after %zu of %zu points (nothing written)", pl.done, n);
        amph_sweep_result_free(out);
        return -1;
    }
    for (size_t i = 0; i < n; i++)
        if (out->status[i] != AMPH_POINT_OK && out->nfailed++ == 0) out->first_failed = i;
    return 0;
}

void amph_sweep_result_free(amph_sweep_result *r) {
    free(r->outline);
    free(r->x);
    free(r->m);
    free(r->status);
    free(r->why);
    memset(r, 0, sizeof *r);
}
