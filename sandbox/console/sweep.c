// SPDX-License-Identifier: MIT
// amphibox — parameter sweeps on a pthread pool, and their CSV.
#include "sweep.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

double amph_sweep_value(const amph_sweep_def *def, size_t i) {
    double x = def->from + (double)i * def->step;
    if (def->step > 0.0 && x > def->to) x = def->to;
    if (def->step < 0.0 && x < def->to) x = def->to;
    return x;
}

/* ---------------------------------------------------------------- running */

typedef struct pool {
    const amph_model *base;
    const amph_sweep_def *def;
    amph_sweep_result *res;
    pthread_mutex_t lock;
    size_t next;       ///< next point to claim
    size_t done;       ///< points finished
    int failed;        ///< 1 once a point failed: claim no more
    size_t fail_index; ///< lowest failed point
    amph_err fail_err; ///< its message
} pool;

static void *worker(void *arg) {
    pool *pl = arg;
    const amph_sweep_def *def = pl->def;
    for (;;) {
        pthread_mutex_lock(&pl->lock);
        size_t i = pl->next;
        int stop = pl->failed || i >= pl->res->n || (def->cancel && *def->cancel);
        if (!stop) pl->next++;
        pthread_mutex_unlock(&pl->lock);
        if (stop) break;

        amph_model m = *pl->base;
        amph_compiled cm;
        amph_err err = {{0}};
        int rc = amph_param_set(&m, def->param, pl->res->x[i], &err);
        if (rc == 0) rc = amph_compile(&m, &cm, &err);
        if (rc == 0) rc = amph_experiment_point(&cm, def->settle, def->measure, &pl->res->m[i], &err);

        pthread_mutex_lock(&pl->lock);
        if (rc != 0 && (!pl->failed || i < pl->fail_index)) {
            pl->failed = 1;
            pl->fail_index = i;
            pl->fail_err = err;
        }
        pl->done++;
        if (def->progress) def->progress(def->progress_ctx, pl->done, pl->res->n);
        pthread_mutex_unlock(&pl->lock);
    }
    return NULL;
}

/// "motor.omega = 12.5 rad/s" for messages.
static void describe_point(const amph_param *p, double x, char *buf, size_t n) {
    int dimless = strcmp(p->unit, "-") == 0;
    snprintf(buf, n, "%s = %.9g%s%s", p->name, x, dimless ? "" : " ", dimless ? "" : p->unit);
}

int amph_sweep_run(const amph_model *base, const amph_sweep_def *def, amph_sweep_result *out, amph_err *err) {
    memset(out, 0, sizeof *out);
    if (!def->param) return amph_errf(err, "no parameter to sweep");
    if (!(def->settle >= 0.0) || !isfinite(def->settle))
        return amph_errf(err, "settle must be a time >= 0, got %g s", def->settle);
    if (!(def->measure > 0.0) || !isfinite(def->measure))
        return amph_errf(err, "measure must be a time > 0, got %g s", def->measure);
    size_t n;
    if (amph_sweep_count(def->from, def->to, def->step, &n, err) != 0) return -1;
    const double steps = (def->settle + def->measure) / base->dt;
    if (steps > AMPH_SWEEP_MAX_POINT_STEPS)
        return amph_errf(err,
                         "settle %g s + measure %g s at sim.dt %g s is %.3g steps a point, more than a point may take "
                         "(%.3g)",
                         def->settle, def->measure, base->dt, steps, AMPH_SWEEP_MAX_POINT_STEPS);

    double t0 = amph_clock_seconds();
    out->x = malloc(n * sizeof *out->x);
    out->m = calloc(n, sizeof *out->m);
    if (!out->x || !out->m) {
        amph_sweep_result_free(out);
        return amph_errf(err, "out of memory for %zu points", n);
    }
    out->n = n;

    /* Check every point before running any. */
    char what[160];
    for (size_t i = 0; i < n; i++) {
        out->x[i] = amph_sweep_value(def, i);
        amph_model m = *base;
        amph_err e = {{0}};
        if (amph_param_set(&m, def->param, out->x[i], &e) != 0 || amph_model_check(&m, &e) != 0) {
            describe_point(def->param, out->x[i], what, sizeof what);
            amph_errf(err, "%s: %s", what, e.msg);
            amph_sweep_result_free(out);
            return -1;
        }
    }
    /* A parameter that changes nothing a world reads (robot.E, or
       motor.torque in speed mode) would give n identical rows. */
    if (n > 1) {
        amph_model a = *base, b = *base;
        amph_param_set(&a, def->param, out->x[0], NULL);
        amph_param_set(&b, def->param, out->x[n - 1], NULL);
        amph_compiled ca, cb;
        if (amph_compile(&a, &ca, NULL) == 0 && amph_compile(&b, &cb, NULL) == 0 &&
            amph_compiled_same_simulation(&ca, &cb)) {
            amph_errf(err, "%s does not change the simulation as set up here (motor.mode %s, robot.rigid %d, "
                           "water.added_mass %d): every point would give the same numbers",
                      def->param->name, base->motor_mode == AMPH_MOTOR_SPEED ? "speed" : "torque", base->rigid,
                      base->added_mass);
            amph_sweep_result_free(out);
            return -1;
        }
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
    out->wall_s = amph_clock_seconds() - t0;
    if (!pl.failed && def->cancel && *def->cancel && pl.done < n) {
        amph_errf(err, "interrupted after %zu of %zu points (nothing written)", pl.done, n);
        amph_sweep_result_free(out);
        return -1;
    }
    if (pl.failed) {
        describe_point(def->param, out->x[pl.fail_index], what, sizeof what);
        amph_errf(err, "%s: %s", what, pl.fail_err.msg);
        amph_sweep_result_free(out);
        return -1;
    }
    return 0;
}

void amph_sweep_result_free(amph_sweep_result *r) {
    free(r->x);
    free(r->m);
    memset(r, 0, sizeof *r);
}

/* ---------------------------------------------------------------- CSV */

/// Appends one number (%.9g, NaN as "nan") and a separator.
static int put_num(char *buf, size_t cap, size_t *len, double v, char sep) {
    int w;
    if (isnan(v))
        w = snprintf(buf + *len, cap - *len, "nan%c", sep);
    else
        w = snprintf(buf + *len, cap - *len, "%.9g%c", v, sep);
    if (w < 0 || (size_t)w >= cap - *len) return -1;
    *len += (size_t)w;
    return 0;
}

/// The metric table's rows that are CSV columns, in order; returns the count.
static size_t csv_columns(const amph_metric_def **cols, size_t cap) {
    size_t n = 0;
    for (size_t i = 0; i < amph_metric_count() && n < cap; i++)
        if (amph_metric_at(i)->in_csv) cols[n++] = amph_metric_at(i);
    return n;
}

int amph_sweep_write_csv(const amph_sweep_result *r, const amph_param *p, const amph_sink *out) {
    char line[1024];
    const amph_metric_def *cols[64];
    if (amph_metric_count() > 64) return -1; /* more metrics than this writer was made for */
    const size_t nc = csv_columns(cols, 64);
    int w = snprintf(line, sizeof line, "%s[%s]%s", p->name, p->unit, nc ? "" : "\n");
    if (w < 0 || (size_t)w >= sizeof line) return -1;
    size_t len = (size_t)w;
    for (size_t k = 0; k < nc; k++) {
        w = snprintf(line + len, sizeof line - len, ",%s[%s]%s", cols[k]->name, cols[k]->unit, k + 1 < nc ? "" : "\n");
        if (w < 0 || (size_t)w >= sizeof line - len) return -1;
        len += (size_t)w;
    }
    if (out->write(out->ctx, line, len) != 0) return -1;
    for (size_t i = 0; i < r->n; i++) {
        len = 0;
        if (put_num(line, sizeof line, &len, r->x[i], nc ? ',' : '\n') != 0) return -1;
        for (size_t k = 0; k < nc; k++)
            if (put_num(line, sizeof line, &len, amph_metric_value(&r->m[i], cols[k]), k + 1 < nc ? ',' : '\n') != 0)
                return -1;
        if (out->write(out->ctx, line, len) != 0) return -1;
    }
    return 0;
}
