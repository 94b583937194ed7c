// SPDX-License-Identifier: MIT
// amphibox — parameter sweeps on a pthread pool, and their CSV.
#include "sweep.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "console.h"
#include "csv.h"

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

/* 1 when p is a shape row (foot.shape, foot.front.shape, foot.hind.shape):
   its values may be outlines. */
static int is_shape_row(const amph_param *p) {
    const char *dot = strrchr(p->name, '.');
    return p->kind == AMPH_ENUM && dot && !strcmp(dot, ".shape") && amph_param_find(p->name) == p;
}

/* The outline a shape row's value x stands for, or NULL (a built-in one,
   or an index that outlines[0..n) does not hold). */
static const amph_sweep_outline *outline_of(const amph_param *p, double x, const amph_sweep_outline *outlines,
                                            int n) {
    if (!is_shape_row(p) || !(x < 0.0)) return NULL;
    const double k = -1.0 - x;
    return k == floor(k) && k < n ? &outlines[(int)k] : NULL;
}

/* Gives row p the value x in m: an outline as `set NAME FILE` gives it
   (shape AMPH_SHAPE_FILE, the outline and its text), any other value by
   the table (range checked). */
static int put_value(amph_spec *m, const amph_param *p, double x, const amph_sweep_outline *outlines, int n,
                     amph_err *err) {
    const amph_sweep_outline *o = outline_of(p, x, outlines, n);
    if (o) return amph_spec_set_foot_outline(m, amph_param_foot_of(p), &o->o, o->text, err);
    if (is_shape_row(p) && x < 0.0) return amph_errf(err, "%s: no outline %g in this sweep", p->name, -1.0 - x);
    return amph_param_set(m, p, x, err);
}

/* The words that end a sweep's axes: its options. */
static int is_option(const char *w) {
    static const char *const k_options[] = {"settle", "measure", "out", "threads", "shard"};
    for (size_t i = 0; i < sizeof k_options / sizeof k_options[0]; i++)
        if (!strcmp(w, k_options[i])) return 1;
    return 0;
}

/* A copy of text[0..n) without blanks at either end, into buf. */
static void trimmed(const char *text, size_t n, char *buf, size_t cap) {
    while (n > 0 && (*text == ' ' || *text == '\t')) text++, n--;
    while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\t')) n--;
    snprintf(buf, cap, "%.*s", (int)n, text);
}

/* The outline `set p TEXT` would give row p, put in def->outline (once: the
   same text again is the same outline); its index, or negative. */
static int add_outline(amph_console *c, amph_sweep_def *def, const amph_param *p, const char *text, amph_err *err) {
    amph_spec *scratch = malloc(sizeof *scratch);
    if (!scratch) return amph_errf(err, "%s: out of memory", p->name);
    amph_spec_default(scratch);
    int rc = amph_console_load_foot_file(c, p, text, scratch, err);
    const int foot = amph_param_foot_of(p) < 0 ? AMPH_FOOT_FRONT : amph_param_foot_of(p);
    const char *kept = scratch->foot_file[foot]; /* the full path, or the inline text */
    if (rc == 0 && !amph_console_inline_outline(kept) && strchr(kept, ','))
        rc = amph_errf(err, "%s: the outline file '%s' has a comma in its path, which a sweep's list cannot hold "
                            "(link it from a name without one)", p->name, kept);
    int k = 0;
    while (rc == 0 && k < def->noutlines && strcmp(def->outline[k].text, kept) != 0) k++;
    if (rc == 0 && k == def->noutlines) {
        if (k == AMPH_SWEEP_MAX_OUTLINES)
            rc = amph_errf(err, "%s: a sweep takes %d outlines (.foot files and outlines written inline) at most",
                           p->name, AMPH_SWEEP_MAX_OUTLINES);
        else {
            def->outline[k].o = scratch->foot_outline[foot];
            snprintf(def->outline[k].text, sizeof def->outline[k].text, "%s", kept);
            def->noutlines++;
        }
    }
    free(scratch);
    return rc == 0 ? k : -1;
}

/* One value of ax's list from text (blanks trimmed, not empty), as `set`
   parses it. */
static int add_value(amph_console *c, amph_sweep_def *def, amph_sweep_axis *ax, const char *text, amph_err *err) {
    const amph_param *p = ax->param;
    if (ax->nlist == AMPH_SWEEP_MAX_LIST) return amph_errf(err, "a list holds %d values at most", AMPH_SWEEP_MAX_LIST);
    double v;
    if (is_shape_row(p) && amph_param_choice(p, text) == AMPH_SHAPE_FILE)
        return amph_errf(err, "%s: give the outline's .foot file instead of 'file'", p->name);
    if (is_shape_row(p) && amph_param_choice(p, text) < 0) {
        int k = add_outline(c, def, p, text, err);
        if (k < 0) return -1;
        v = -1.0 - k;
    } else if (amph_console_parse_value(p, text, &v, err) != 0) {
        return -1;
    }
    ax->list[ax->nlist++] = v;
    return 0;
}

/* The values of one word of a list (its final comma taken off): an outline
   written inline is one value on a shape row; any other word is cut at its
   commas. */
static int add_word(amph_console *c, amph_sweep_def *def, amph_sweep_axis *ax, const char *word, size_t n,
                    amph_err *err) {
    char one[AMPH_FOOT_FILE_MAX];
    if (n >= sizeof one)
        return amph_errf(err, "%s: a value of %zu characters is longer than any it takes", ax->param->name, n);
    trimmed(word, n, one, sizeof one);
    if (is_shape_row(ax->param) && amph_console_inline_outline(one)) return add_value(c, def, ax, one, err);
    for (const char *q = word, *end = word + n; q < end;) {
        const char *comma = memchr(q, ',', (size_t)(end - q));
        const char *stop = comma ? comma : end;
        trimmed(q, (size_t)(stop - q), one, sizeof one);
        if (one[0] && add_value(c, def, ax, one, err) != 0) return -1;
        q = comma ? comma + 1 : end;
    }
    return 0;
}

/* 1 when word ends in a comma (blanks after it aside): the list goes on in
   the next word. *n gets its length without that comma. */
static int continues(const char *word, size_t *n) {
    size_t len = strlen(word);
    while (len > 0 && (word[len - 1] == ' ' || word[len - 1] == '\t')) len--;
    *n = len;
    if (len == 0 || word[len - 1] != ',') return 0;
    *n = len - 1;
    return 1;
}

int amph_sweep_parse_list(amph_console *c, amph_sweep_def *def, amph_sweep_axis *ax, int argc, char **argv, int *i,
                          amph_err *err) {
    const amph_param *p = ax->param;
    ax->nlist = 0;
    for (;;) {
        if (*i >= argc) return amph_errf(err, "%s needs a list of values V1,V2,...", p->name);
        size_t n;
        const int more = continues(argv[*i], &n);
        if (add_word(c, def, ax, argv[*i], n, err) != 0) return -1;
        (*i)++;
        if (!more) break;
        if (*i >= argc || is_option(argv[*i]) || amph_param_find(argv[*i]) || amph_console_param_find(c, argv[*i]))
            return amph_errf(err, "%s: the list ends with a comma (nothing after '%s')", p->name, argv[*i - 1]);
    }
    if (ax->nlist == 0) return amph_errf(err, "%s: an empty list", p->name);
    return 0;
}

int amph_sweep_names_files(amph_console *c, int argc, char **argv) {
    char one[AMPH_FOOT_FILE_MAX];
    const amph_param *p = NULL;
    for (int i = 1; i < argc; i++) {
        const amph_param *q = amph_param_find(argv[i]);
        if (q || is_option(argv[i]) || amph_console_param_find(c, argv[i])) {
            p = q && is_shape_row(q) ? q : NULL;
            continue;
        }
        if (!p) continue;
        /* a word after a shape row, up to the next row or option: any part
           of it that is no choice and no outline written inline is a file */
        size_t n = strlen(argv[i]);
        if (n >= sizeof one) return 1;
        trimmed(argv[i], n, one, sizeof one);
        if (amph_console_inline_outline(one)) continue;
        for (char *save = NULL, *tok = strtok_r(one, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
            char part[AMPH_FOOT_FILE_MAX], *end;
            trimmed(tok, strlen(tok), part, sizeof part);
            if (!part[0] || amph_param_choice(p, part) >= 0) continue;
            (void)strtod(part, &end);
            if (*end != '\0') return 1; /* not a number (a range's step) either */
        }
    }
    return 0;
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
                if (is_shape_row(axes[a].param) && axes[a].list[v] < 0.0 &&
                    !outline_of(axes[a].param, axes[a].list[v], def->outline, def->noutlines))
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
static void point_values(const amph_sweep_axis *axes, int na, size_t g, double *x) {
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
        const amph_sweep_outline *o = outline_of(p, x, r->outline, r->noutlines);
        char v[320];
        amph_param_format_number(p, x, v, sizeof v);
        if (p->kind == AMPH_REAL) snprintf(v, sizeof v, "%.9g", x);
        if (o) snprintf(v, sizeof v, amph_console_inline_outline(o->text) ? "\"%.300s\"" : "%.300s", o->text);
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

static void run_point(const pool *pl, size_t i) {
    amph_sweep_result *r = pl->res;
    amph_spec m = *pl->base;
    set_point(&m, r, i);
    amph_model cm;
    amph_err err = {{0}};
    int rc = amph_compile(&m, &cm, &err);
    if (rc == 0) rc = amph_experiment_point(&cm, pl->def->settle, pl->def->measure, &r->m[i], &err);
    if (rc != 0) {
        r->status[i] = classify(err.msg);
        snprintf(r->why[i], sizeof r->why[i], "%.159s", err.msg);
        amph_metrics nan_m;
        for (size_t k = 0; k < amph_metric_count(); k++)
            *(double *)((char *)&nan_m + amph_metric_at(k)->offset) = NAN;
        nan_m.t0 = nan_m.t1 = NAN;
        nan_m.periods = 0;
        r->m[i] = nan_m;
    }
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
        point_values(axes, na, k0 + i * N, out->x + i * (size_t)na);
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
    for (int a = 0; a < na; a++) {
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
        point_values(axes, na, 0, xa);
        point_values(axes, na, (ka - 1) * stride, xb);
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

/// Appends a swept value's cell and a comma: a number, or an outline's text
/// in double quotes (a quote in it doubled).
static int put_key(char *buf, size_t cap, size_t *len, const amph_param *p, double x,
                   const amph_sweep_outline *outlines, int noutlines) {
    const amph_sweep_outline *o = outline_of(p, x, outlines, noutlines);
    if (!o) return put_num(buf, cap, len, x, ',');
    if (*len + 1 >= cap) return -1;
    buf[(*len)++] = '"';
    for (const char *q = o->text; *q; q++) {
        if (*len + 3 >= cap) return -1;
        if (*q == '"') buf[(*len)++] = '"';
        buf[(*len)++] = *q;
    }
    if (*len + 2 >= cap) return -1;
    buf[(*len)++] = '"';
    buf[(*len)++] = ',';
    buf[*len] = '\0';
    return 0;
}

/// The metric table's rows that are CSV columns, in order; returns the count.
static size_t csv_columns(const amph_metric_def **cols, size_t cap) {
    size_t n = 0;
    for (size_t i = 0; i < amph_metric_count() && n < cap; i++)
        if (amph_metric_at(i)->in_csv) cols[n++] = amph_metric_at(i);
    return n;
}

/* The header line (no line break): each swept row's name[unit], each
   metric column's, then status. */
static int put_header(char *line, size_t cap, size_t *len, const amph_param *const *param, int naxes) {
    const amph_metric_def *cols[64];
    const size_t nc = csv_columns(cols, 64);
    int w;
    for (int a = 0; a < naxes; a++) {
        w = snprintf(line + *len, cap - *len, "%s%s[%s]", a ? "," : "", param[a]->name, param[a]->unit);
        if (w < 0 || (size_t)w >= cap - *len) return -1;
        *len += (size_t)w;
    }
    for (size_t k = 0; k < nc; k++) {
        w = snprintf(line + *len, cap - *len, ",%s[%s]", cols[k]->name, cols[k]->unit);
        if (w < 0 || (size_t)w >= cap - *len) return -1;
        *len += (size_t)w;
    }
    w = snprintf(line + *len, cap - *len, ",status");
    if (w < 0 || (size_t)w >= cap - *len) return -1;
    *len += (size_t)w;
    return 0;
}

int amph_sweep_csv_header(const amph_sweep_def *def, char *buf, size_t cap) {
    amph_sweep_axis axes[AMPH_SWEEP_MAX_AXES];
    size_t total;
    const int na = amph_sweep_axes(def, axes, &total, NULL);
    if (na < 0 || cap == 0) return -1;
    const amph_param *param[AMPH_SWEEP_MAX_AXES];
    for (int a = 0; a < na; a++) param[a] = axes[a].param;
    size_t len = 0;
    buf[0] = '\0';
    return put_header(buf, cap, &len, param, na);
}

int amph_sweep_csv_keys(const amph_sweep_def *def, size_t g, char *buf, size_t cap) {
    amph_sweep_axis axes[AMPH_SWEEP_MAX_AXES];
    size_t total;
    const int na = amph_sweep_axes(def, axes, &total, NULL);
    if (na < 0 || g >= total || cap == 0) return -1;
    double x[AMPH_SWEEP_MAX_AXES];
    point_values(axes, na, g, x);
    size_t len = 0;
    buf[0] = '\0';
    for (int a = 0; a < na; a++)
        if (put_key(buf, cap, &len, axes[a].param, x[a], def->outline, def->noutlines) != 0) return -1;
    return 0;
}

int amph_sweep_write_csv(const amph_sweep_result *r, const char *comment, const amph_sink *out) {
    /* a row: its metrics, and each key an outline's text at most, quoted */
    char line[2048 + AMPH_SWEEP_MAX_AXES * (2 * AMPH_FOOT_FILE_MAX + 3)];
    const amph_metric_def *cols[64];
    if (amph_metric_count() > 64) return -1; /* more metrics than this writer was made for */
    const size_t nc = csv_columns(cols, 64);
    if (comment) {
        if (out->write(out->ctx, "# ", 2) != 0 || out->write(out->ctx, comment, strlen(comment)) != 0 ||
            out->write(out->ctx, "\n", 1) != 0)
            return -1;
    }
    size_t len = 0;
    int w;
    if (put_header(line, sizeof line, &len, r->param, r->naxes) != 0 || out->write(out->ctx, line, len) != 0 ||
        out->write(out->ctx, "\n", 1) != 0)
        return -1;
    for (size_t i = 0; i < r->n; i++) {
        len = 0;
        for (int a = 0; a < r->naxes; a++)
            if (put_key(line, sizeof line, &len, r->param[a], r->x[i * (size_t)r->naxes + (size_t)a], r->outline,
                        r->noutlines) != 0)
                return -1;
        for (size_t k = 0; k < nc; k++)
            if (put_num(line, sizeof line, &len, amph_metric_value(&r->m[i], cols[k]), ',') != 0) return -1;
        w = snprintf(line + len, sizeof line - len, "%s\n", amph_point_status_name(r->status[i]));
        if (w < 0 || (size_t)w >= sizeof line - len) return -1;
        len += (size_t)w;
        if (out->write(out->ctx, line, len) != 0) return -1;
    }
    return 0;
}

static void exact_value(const amph_param *p, double v, char *buf, size_t n) { amph_param_format_exact(p, v, buf, n); }

static int append(char *buf, size_t cap, size_t *len, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
static int append(char *buf, size_t cap, size_t *len, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(buf + *len, cap - *len, fmt, ap);
    va_end(ap);
    if (w < 0 || (size_t)w >= cap - *len) return -1;
    *len += (size_t)w;
    return 0;
}

/* One value of a list as the console reads it back: an outline by its
   text (in the console's quotes where it holds a blank, a quote, a comma or
   what ends a command), any other value exact. */
static void list_value(const amph_sweep_def *def, const amph_param *p, double x, char *buf, size_t n) {
    const amph_sweep_outline *o = outline_of(p, x, def->outline, def->noutlines);
    if (!o) {
        exact_value(p, x, buf, n);
        return;
    }
    if (!strpbrk(o->text, " \t;#\"\\,")) {
        snprintf(buf, n, "%s", o->text);
        return;
    }
    size_t k = 0;
    buf[k++] = '"';
    for (const char *q = o->text; *q && k + 4 < n; q++) {
        if (*q == '"' || *q == '\\') buf[k++] = '\\';
        buf[k++] = *q;
    }
    buf[k++] = '"';
    buf[k] = '\0';
}

/* The sweep's commands as console text into cmd: the sets that make base
   from the defaults, then the sweep in canonical form. */
static int sweep_commands(const amph_spec *base, const amph_sweep_def *def, char *cmd, size_t cap, size_t *len) {
    char v[2 * AMPH_FOOT_FILE_MAX + 8];
    amph_spec *d = malloc(sizeof *d);
    if (!d) return -1;
    amph_spec_default(d);
    int rc = amph_spec_write_sets(base, d, cmd, cap, len);
    free(d);
    if (rc != 0) return -1;
    amph_sweep_axis axes[AMPH_SWEEP_MAX_AXES];
    size_t total;
    int na = amph_sweep_axes(def, axes, &total, NULL);
    if (na < 0) return -1;
    if (append(cmd, cap, len, "sweep") != 0) return -1;
    for (int a = 0; a < na; a++) {
        if (append(cmd, cap, len, " %s ", axes[a].param->name) != 0) return -1;
        if (axes[a].nlist > 0) {
            /* ", " between the values where one is an outline: a quoted one
               is a word of its own */
            int outlines = 0;
            for (int k = 0; k < axes[a].nlist; k++)
                outlines |= outline_of(axes[a].param, axes[a].list[k], def->outline, def->noutlines) != NULL;
            for (int k = 0; k < axes[a].nlist; k++) {
                list_value(def, axes[a].param, axes[a].list[k], v, sizeof v);
                if (append(cmd, cap, len, "%s%s", k ? (outlines ? ", " : ",") : "", v) != 0) return -1;
            }
        } else {
            char f[32], t[32], s[32];
            exact_value(axes[a].param, axes[a].from, f, sizeof f);
            exact_value(axes[a].param, axes[a].to, t, sizeof t);
            amph_param ps = *axes[a].param;
            ps.kind = AMPH_REAL; /* a step is a number even for an int */
            exact_value(&ps, axes[a].step, s, sizeof s);
            if (append(cmd, cap, len, "%s %s %s", f, t, s) != 0) return -1;
        }
    }
    exact_value(&(amph_param){.kind = AMPH_REAL}, def->settle, v, sizeof v);
    if (append(cmd, cap, len, " settle %s", v) != 0) return -1;
    exact_value(&(amph_param){.kind = AMPH_REAL}, def->measure, v, sizeof v);
    return append(cmd, cap, len, " measure %s", v);
}

int amph_sweep_provenance(const amph_spec *base, const amph_sweep_def *def, char *buf, size_t cap) {
    char *cmd = malloc(cap);
    if (!cmd) return -1;
    size_t n = 0;
    int rc = sweep_commands(base, def, cmd, cap, &n);
    /* inside the shell's double quotes, escaped (csv.h's grammar) */
    amph_prov_writer w;
    amph_prov_begin(&w, buf, cap);
    if (rc == 0) amph_prov_commands(&w, cmd, n);
    free(cmd);
    return rc == 0 ? amph_prov_end(&w, def->shard_n ? def->shard_k : 0, def->shard_n) : -1;
}
