// SPDX-License-Identifier: MIT
// amphibox — `optimize` and `fit` (study_cmd.h), on NLopt's BOBYQA.
#include "study_cmd.h"

#include <errno.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "console.h"
#include "file_sink.h"
#include "sweep.h"
#include "units.h"

#define MAX_VARS AMPH_SWEEP_MAX_AXES
#define MAX_EVALS 2000

/* ---------------------------------------------------------------- shared */

/* Every evaluation kept, as a sweep result (so it is written as a sweep's
   CSV: one column per variable, the metrics, the status). */
typedef struct eval_log {
    amph_sweep_result r;
    size_t cap;
} eval_log;

static int log_add(eval_log *lg, const double *x, const amph_metrics *m, int status, const char *why) {
    if (lg->r.n == lg->cap) {
        size_t cap = lg->cap ? 2 * lg->cap : 64;
        double *nx = realloc(lg->r.x, cap * (size_t)lg->r.naxes * sizeof *nx);
        if (nx) lg->r.x = nx;
        amph_metrics *nm = realloc(lg->r.m, cap * sizeof *nm);
        if (nm) lg->r.m = nm;
        int *ns = realloc(lg->r.status, cap * sizeof *ns);
        if (ns) lg->r.status = ns;
        char(*nw)[160] = realloc(lg->r.why, cap * sizeof *nw);
        if (nw) lg->r.why = nw;
        if (!nx || !nm || !ns || !nw) return -1;
        lg->cap = cap;
    }
    size_t i = lg->r.n++;
    memcpy(lg->r.x + i * (size_t)lg->r.naxes, x, (size_t)lg->r.naxes * sizeof *x);
    lg->r.m[i] = *m;
    lg->r.status[i] = status;
    snprintf(lg->r.why[i], sizeof lg->r.why[i], "%.159s", why ? why : "");
    if (status != AMPH_POINT_OK) lg->r.nfailed++;
    return 0;
}

static void nan_metrics(amph_metrics *m) {
    for (size_t k = 0; k < amph_metric_count(); k++)
        *(double *)((char *)m + amph_metric_at(k)->offset) = NAN;
    m->t0 = m->t1 = NAN;
    m->periods = 0;
}

/* The metric a user names: "speed[BL/s]", or a name only one row has. */
static const amph_metric_def *find_metric(const char *want, amph_err *err) {
    const char *br = strchr(want, '[');
    size_t nl = br ? (size_t)(br - want) : strlen(want);
    const amph_metric_def *found = NULL;
    for (size_t i = 0; i < amph_metric_count(); i++) {
        const amph_metric_def *d = amph_metric_at(i);
        if (strlen(d->name) != nl || strncmp(d->name, want, nl)) continue;
        if (br && (strlen(d->unit) != strlen(br + 1) - 1 || strncmp(d->unit, br + 1, strlen(d->unit)))) continue;
        if (found) {
            amph_errf(err, "'%s' is %s[%s] or %s[%s]: name one with its unit", want, found->name, found->unit, d->name,
                      d->unit);
            return NULL;
        }
        found = d;
    }
    if (!found) amph_errf(err, "no metric '%s' (metrics lists them)", want);
    return found;
}

static int parse_time_opt(const char *opt, const char *v, double *t, amph_err *err) {
    if (amph_value_parse(v, opt, "s", t, err) != 0) return -1;
    if (!(*t >= 0.0) || !isfinite(*t) || (!strcmp(opt, "measure") && !(*t > 0.0)))
        return amph_errf(err, "%s must be a time %s 0, got %g s", opt, !strcmp(opt, "measure") ? ">" : ">=", *t);
    return 0;
}

static int parse_evals(const char *v, int *n, amph_err *err) {
    char *end;
    long k = strtol(v, &end, 10);
    if (end == v || *end || k < 2 || k > MAX_EVALS) return amph_errf(err, "evals: '%s' is not a whole number in [2, %d]", v, MAX_EVALS);
    *n = (int)k;
    return 0;
}

/* The options that follow a study from argv[i]: settle S, measure S,
   evals N, out FILE.csv (`what` says what the CSV holds). 0 or negative. */
static int parse_options(amph_console *c, int argc, char **argv, int i, double *settle, double *measure, int *evals,
                         const char **out, char *outbuf, size_t outcap, const char *what, amph_err *err) {
    for (; i < argc; i += 2) {
        if (i + 1 >= argc) return amph_errf(err, "option '%s' needs a value", argv[i]);
        if (!strcmp(argv[i], "settle") || !strcmp(argv[i], "measure")) {
            if (parse_time_opt(argv[i], argv[i + 1], !strcmp(argv[i], "settle") ? settle : measure, err)) return -1;
        } else if (!strcmp(argv[i], "evals")) {
            if (parse_evals(argv[i + 1], evals, err)) return -1;
        } else if (!strcmp(argv[i], "out")) {
            /* where the console lets it go */
            if (amph_console_output_path(c, argv[i + 1], outbuf, outcap, err) != 0) return -1;
            *out = outbuf;
            if (amph_output_check_extension(*out, ".csv", what, err) != 0) return -1;
        } else {
            return amph_errf(err, "unknown option '%s' (settle S, measure S, evals N, out FILE.csv)", argv[i]);
        }
    }
    return 0;
}

static int write_log(amph_console *c, const eval_log *lg, const char *path, const char *comment, amph_err *err) {
    amph_sink sink;
    if (amph_file_sink_open(&sink, path, err) != 0) return -1;
    if (amph_sweep_write_csv(&lg->r, comment, &sink) != 0) {
        const char *why = sink.why ? sink.why(sink.ctx) : NULL;
        sink.finish(sink.ctx, 0, NULL);
        return amph_errf(err, "cannot write '%s': %s", path, why ? why : "write failed");
    }
    if (sink.finish(sink.ctx, 1, err) != 0) return -1;
    (void)c;
    return 0;
}

/* ---------------------------------------------------------------- optimize */

typedef struct opt_ctx {
    amph_spec base;
    int n;
    const amph_param *p[MAX_VARS];
    double lo[MAX_VARS], hi[MAX_VARS];
    const amph_metric_def *metric;
    int maximize;
    double settle, measure;
    eval_log lg;
    double best;
    size_t best_i;
    int have_best, oom;
    volatile sig_atomic_t *cancel;
    nlopt_opt opt;
} opt_ctx;

/* x in [0, 1]^n, each variable scaled between its bounds */
static double opt_objective(unsigned n, const double *u, double *grad, void *data) {
    (void)grad;
    opt_ctx *o = data;
    double x[MAX_VARS];
    amph_spec m = o->base;
    for (unsigned k = 0; k < n; k++) {
        x[k] = o->lo[k] + u[k] * (o->hi[k] - o->lo[k]);
        if (o->p[k]->kind != AMPH_REAL) x[k] = round(x[k]);
        amph_param_set(&m, o->p[k], x[k], NULL);
    }
    amph_model cm;
    amph_metrics mt;
    amph_err e = {{0}};
    int rc = amph_spec_check(&m, &e);
    if (rc == 0) rc = amph_compile(&m, &cm, &e);
    if (rc == 0) rc = amph_experiment_point(&cm, o->settle, o->measure, &mt, &e);
    double v = rc == 0 ? amph_metric_value(&mt, o->metric) : NAN;
    if (rc != 0) nan_metrics(&mt);
    if (log_add(&o->lg, x, &mt, rc == 0 ? AMPH_POINT_OK : AMPH_POINT_FAILED, rc ? e.msg : NULL) != 0) o->oom = 1;
    if (isfinite(v) && (!o->have_best || (o->maximize ? v > o->best : v < o->best))) {
        o->best = v;
        o->best_i = o->lg.r.n - 1;
        o->have_best = 1;
    }
    if (o->oom || (o->cancel && *o->cancel)) nlopt_force_stop(o->opt);
    /* a point that cannot be measured is the worst there is */
    if (!isfinite(v)) return o->maximize ? -1e30 : 1e30;
    return v;
}

static void print_point(FILE *out, const eval_log *lg, size_t i) {
    char what[320];
    amph_sweep_describe_point(&lg->r, i, what, sizeof what);
    fprintf(out, "%s\n", what);
    for (size_t k = 0; k < amph_metric_count(); k++) {
        const amph_metric_def *d = amph_metric_at(k);
        double v = amph_metric_value(&lg->r.m[i], d);
        if (d->optional && isnan(v)) continue;
        fprintf(out, "  %s %.6g %s\n", d->name, v, d->unit);
    }
}

static int cmd_optimize(amph_console *c, int argc, char **argv, amph_err *err) {
    /* optimize METRIC max|min over NAME LO HI [NAME LO HI ...] [settle S] [measure S] [evals N] [out FILE.csv] */
    opt_ctx *o = calloc(1, sizeof *o);
    if (!o) return amph_errf(err, "out of memory");
    int rc = -1, evals = 60;
    const char *out = NULL;
    o->base = *amph_console_spec(c);
    o->settle = 15.0, o->measure = 15.0;
    if (argc < 7 || (strcmp(argv[2], "max") && strcmp(argv[2], "min")) || strcmp(argv[3], "over")) {
        amph_errf(err, "usage: optimize METRIC max|min over NAME LO HI [NAME LO HI ...] [settle S] [measure S] "
                       "[evals N] [out FILE.csv]");
        goto done;
    }
    if (!(o->metric = find_metric(argv[1], err))) goto done;
    o->maximize = !strcmp(argv[2], "max");
    int i = 4;
    while (i < argc && strcmp(argv[i], "settle") && strcmp(argv[i], "measure") && strcmp(argv[i], "evals") &&
           strcmp(argv[i], "out")) {
        if (o->n == MAX_VARS) {
            amph_errf(err, "at most %d parameters", MAX_VARS);
            goto done;
        }
        const amph_param *p = amph_param_find(argv[i]);
        if (!p) {
            amph_errf(err, "unknown parameter '%s'", argv[i]);
            goto done;
        }
        if (p->kind == AMPH_BOOL || p->kind == AMPH_ENUM) {
            amph_errf(err, "%s takes no values in between: sweep it instead", p->name);
            goto done;
        }
        if (i + 2 >= argc || amph_console_parse_value(p, argv[i + 1], &o->lo[o->n], err) != 0 ||
            amph_console_parse_value(p, argv[i + 2], &o->hi[o->n], err) != 0) {
            if (i + 2 >= argc) amph_errf(err, "%s needs LO HI", p->name);
            goto done;
        }
        if (!(o->lo[o->n] < o->hi[o->n]) || o->lo[o->n] < p->min || o->hi[o->n] > p->max) {
            amph_errf(err, "%s: LO < HI within its range [%g, %g] %s, got %g..%g", p->name, p->min, p->max, p->unit,
                      o->lo[o->n], o->hi[o->n]);
            goto done;
        }
        o->p[o->n++] = p;
        i += 3;
    }
    if (o->n == 0) {
        amph_errf(err, "no parameter to optimise over");
        goto done;
    }
    char outbuf[4096];
    if (parse_options(c, argc, argv, i, &o->settle, &o->measure, &evals, &out, outbuf, sizeof outbuf,
                      "the evaluations are written as CSV", err))
        goto done;
    o->lg.r.naxes = o->n;
    for (int k = 0; k < o->n; k++) o->lg.r.param[k] = o->p[k];
    o->cancel = amph_console_interrupt_flag(c);
    /* BOBYQA on the unit cube, from the model's own values (clamped) */
    o->opt = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)o->n);
    if (!o->opt) {
        amph_errf(err, "NLopt: cannot make a BOBYQA optimiser");
        goto done;
    }
    double u[MAX_VARS], lb[MAX_VARS], ub[MAX_VARS], step[MAX_VARS];
    for (int k = 0; k < o->n; k++) {
        double x0 = amph_param_get(&o->base, o->p[k]);
        u[k] = fmin(1.0, fmax(0.0, (x0 - o->lo[k]) / (o->hi[k] - o->lo[k])));
        lb[k] = 0.0, ub[k] = 1.0, step[k] = 0.2;
    }
    nlopt_set_lower_bounds(o->opt, lb);
    nlopt_set_upper_bounds(o->opt, ub);
    nlopt_set_initial_step(o->opt, step);
    nlopt_set_maxeval(o->opt, evals);
    nlopt_set_xtol_abs1(o->opt, 1e-3);
    if (o->maximize) nlopt_set_max_objective(o->opt, opt_objective, o);
    else nlopt_set_min_objective(o->opt, opt_objective, o);
    double f;
    nlopt_result r = nlopt_optimize(o->opt, u, &f);
    if (o->oom) {
        amph_errf(err, "out of memory for the evaluations");
        goto done;
    }
    if (o->cancel && *o->cancel) {
        amph_errf(err, "interrupted after %zu evaluations (nothing written)", o->lg.r.n);
        goto done;
    }
    if (!o->have_best) {
        amph_errf(err, "no evaluation could be measured (%zu tried; NLopt %s)", o->lg.r.n, nlopt_result_to_string(r));
        goto done;
    }
    FILE *fo = amph_console_out(c);
    fprintf(fo, "optimize: %s %s %.6g %s after %zu evaluations (NLopt BOBYQA: %s), at\n", o->maximize ? "max" : "min",
            o->metric->name, o->best, o->metric->unit, o->lg.r.n, nlopt_result_to_string(r));
    print_point(fo, &o->lg, o->best_i);
    rc = 0;
    if (out) {
        /* every evaluation, in order; the first line says how to make it again */
        char then[4400], comment[16384];
        if (amph_console_command_text(argc, argv, then, sizeof then) != 0 ||
            amph_console_provenance(c, then, comment, sizeof comment) != 0)
            snprintf(comment, sizeof comment, "amphibox %s; optimize %s %s: every evaluation, in order",
                     amph_version(), argv[1], argv[2]);
        rc = write_log(c, &o->lg, out, comment, err);
        if (rc == 0) fprintf(fo, "optimize: wrote %s (%zu evaluations)\n", out, o->lg.r.n);
    }
done:
    if (o->opt) nlopt_destroy(o->opt);
    amph_sweep_result_free(&o->lg.r);
    free(o);
    return rc;
}

/* ---------------------------------------------------------------- fit */

typedef struct fit_ctx {
    amph_spec base;
    int n;
    const amph_param *p[MAX_VARS];
    double lo[MAX_VARS], hi[MAX_VARS];
    int npts;
    double omega[AMPH_SWEEP_MAX_LIST], meas[AMPH_SWEEP_MAX_LIST], model[AMPH_SWEEP_MAX_LIST];
    const amph_metric_def *metric; /* the measured speed's column */
    double settle, measure;
    int evals_done;
    double best_sse, best_x[MAX_VARS], best_model[AMPH_SWEEP_MAX_LIST];
    int have_best;
    volatile sig_atomic_t *cancel;
    nlopt_opt opt;
    char fail[200];
} fit_ctx;

static double fit_objective(unsigned n, const double *u, double *grad, void *data) {
    (void)grad;
    fit_ctx *f = data;
    amph_spec m = f->base;
    double x[MAX_VARS];
    for (unsigned k = 0; k < n; k++) {
        x[k] = f->lo[k] + u[k] * (f->hi[k] - f->lo[k]);
        amph_param_set(&m, f->p[k], x[k], NULL);
    }
    /* the data's motor speeds as one list sweep, in parallel */
    amph_sweep_def def = amph_sweep_default_def();
    def.naxes = 1;
    def.axis[0].param = amph_param_find("motor.omega");
    def.axis[0].nlist = f->npts;
    memcpy(def.axis[0].list, f->omega, (size_t)f->npts * sizeof f->omega[0]);
    def.settle = f->settle, def.measure = f->measure;
    def.cancel = f->cancel;
    amph_sweep_result res;
    amph_err e = {{0}};
    f->evals_done++;
    if (amph_sweep_run(&m, &def, &res, &e) != 0) {
        snprintf(f->fail, sizeof f->fail, "%.199s", e.msg);
        nlopt_force_stop(f->opt);
        return 1e30;
    }
    double sse = 0.0;
    for (int i = 0; i < f->npts; i++) {
        f->model[i] = res.status[i] == AMPH_POINT_OK ? amph_metric_value(&res.m[i], f->metric) : NAN;
        double d = f->model[i] - f->meas[i];
        sse += isfinite(d) ? d * d : 1e6;
    }
    amph_sweep_result_free(&res);
    if (!f->have_best || sse < f->best_sse) {
        f->best_sse = sse;
        memcpy(f->best_x, x, sizeof x);
        memcpy(f->best_model, f->model, (size_t)f->npts * sizeof f->model[0]);
        f->have_best = 1;
    }
    if (f->cancel && *f->cancel) nlopt_force_stop(f->opt);
    return sse;
}

/* The measured points: columns motor.omega[rad/s] and speed[BL/s] (or
   speed[m/s]) of a CSV; '#' lines are comments. */
static int read_measurements(fit_ctx *f, const char *path, amph_err *err) {
    FILE *in = fopen(path, "r");
    if (!in) return amph_errf(err, "cannot read '%s': %s", path, strerror(errno));
    char line[4096];
    int kw = -1, ks = -1, lineno = 0, rc = 0;
    while (fgets(line, sizeof line, in)) {
        lineno++;
        if (line[0] == '#') continue;
        int col = 0;
        for (char *save = NULL, *t = strtok_r(line, ",\r\n", &save); t; t = strtok_r(NULL, ",\r\n", &save), col++) {
            if (!strcmp(t, "motor.omega[rad/s]")) kw = col;
            if (!strcmp(t, "speed[BL/s]") && ks < 0) ks = col, f->metric = find_metric("speed[BL/s]", NULL);
            if (!strcmp(t, "speed[m/s]") && ks < 0) ks = col, f->metric = find_metric("speed[m/s]", NULL);
        }
        break;
    }
    if (kw < 0 || ks < 0) rc = amph_errf(err, "%s: needs columns motor.omega[rad/s] and speed[BL/s] (or speed[m/s])", path);
    while (rc == 0 && fgets(line, sizeof line, in)) {
        lineno++;
        if (line[0] == '#' || line[0] == '\n') continue;
        double w = NAN, v = NAN;
        int col = 0;
        for (char *save = NULL, *t = strtok_r(line, ",\r\n", &save); t; t = strtok_r(NULL, ",\r\n", &save), col++) {
            char *end;
            double x = strtod(t, &end);
            if (col == kw) w = end != t ? x : NAN;
            if (col == ks) v = end != t ? x : NAN;
        }
        if (!isfinite(w) || !isfinite(v)) {
            rc = amph_errf(err, "%s:%d: motor.omega or speed is not a number", path, lineno);
            break;
        }
        if (f->npts == AMPH_SWEEP_MAX_LIST) {
            rc = amph_errf(err, "%s: more than %d points", path, AMPH_SWEEP_MAX_LIST);
            break;
        }
        f->omega[f->npts] = w, f->meas[f->npts] = v, f->npts++;
    }
    fclose(in);
    if (rc == 0 && f->npts < 2) rc = amph_errf(err, "%s: fewer than two measured points", path);
    return rc;
}

static int cmd_fit(amph_console *c, int argc, char **argv, amph_err *err) {
    /* fit NAME... to FILE.csv [settle S] [measure S] [evals N] [out FILE.csv] */
    fit_ctx *f = calloc(1, sizeof *f);
    if (!f) return amph_errf(err, "out of memory");
    int rc = -1, evals = 80, i = 1;
    const char *data = NULL, *out = NULL;
    f->base = *amph_console_spec(c);
    f->settle = 10.0, f->measure = 10.0;
    for (; i < argc && strcmp(argv[i], "to"); i++) {
        const amph_param *p = amph_param_find(argv[i]);
        if (!p || p->kind != AMPH_REAL) {
            amph_errf(err, p ? "%s is not a real parameter" : "unknown parameter '%s'", argv[i]);
            goto done;
        }
        if (f->n == MAX_VARS) {
            amph_errf(err, "at most %d parameters", MAX_VARS);
            goto done;
        }
        /* within a factor of 4 of today's value, and the table's range */
        double v = amph_param_get(&f->base, p);
        f->lo[f->n] = fmax(p->min, v > 0.0 ? v / 4.0 : p->min);
        f->hi[f->n] = fmin(p->max, v > 0.0 ? v * 4.0 : p->max);
        f->p[f->n++] = p;
    }
    if (f->n == 0 || i + 1 >= argc) {
        amph_errf(err, "usage: fit NAME... to FILE.csv [settle S] [measure S] [evals N] [out FILE.csv]");
        goto done;
    }
    data = argv[i + 1];
    char outbuf[4096];
    if (parse_options(c, argc, argv, i + 2, &f->settle, &f->measure, &evals, &out, outbuf, sizeof outbuf,
                      "the fitted curve is written as CSV",
                      err))
        goto done;
    if (read_measurements(f, data, err) != 0) goto done;
    f->cancel = amph_console_interrupt_flag(c);
    f->opt = nlopt_create(NLOPT_LN_BOBYQA, (unsigned)f->n);
    if (!f->opt) {
        amph_errf(err, "NLopt: cannot make a BOBYQA optimiser");
        goto done;
    }
    double u[MAX_VARS], lb[MAX_VARS], ub[MAX_VARS], step[MAX_VARS];
    for (int k = 0; k < f->n; k++) {
        double x0 = amph_param_get(&f->base, f->p[k]);
        u[k] = (x0 - f->lo[k]) / (f->hi[k] - f->lo[k]);
        lb[k] = 0.0, ub[k] = 1.0, step[k] = 0.05;
    }
    nlopt_set_lower_bounds(f->opt, lb);
    nlopt_set_upper_bounds(f->opt, ub);
    nlopt_set_initial_step(f->opt, step);
    nlopt_set_maxeval(f->opt, evals);
    nlopt_set_xtol_abs1(f->opt, 1e-5);
    nlopt_set_min_objective(f->opt, fit_objective, f);
    double sse;
    nlopt_result r = nlopt_optimize(f->opt, u, &sse);
    if (f->fail[0]) {
        amph_errf(err, "%s", f->fail);
        goto done;
    }
    if (f->cancel && *f->cancel) {
        amph_errf(err, "interrupted after %d evaluations", f->evals_done);
        goto done;
    }
    FILE *fo = amph_console_out(c);
    const double rms = sqrt(f->best_sse / f->npts);
    fprintf(fo, "fit: %d points of %s, %d evaluations (NLopt BOBYQA: %s): rms residual %.4g %s\n", f->npts, data,
            f->evals_done, nlopt_result_to_string(r), rms, f->metric->unit);
    for (int k = 0; k < f->n; k++) {
        char v[64];
        snprintf(v, sizeof v, "%.6g", f->best_x[k]);
        fprintf(fo, "  %s %s %s (was %.6g)\n", f->p[k]->name, v, f->p[k]->unit, amph_param_get(&f->base, f->p[k]));
    }
    rc = 0;
    if (out) {
        /* the fitted curve beside the data */
        amph_sink sink;
        if (amph_file_sink_open(&sink, out, err) != 0) {
            rc = -1;
            goto done;
        }
        char line[256], then[4400], prov[16384];
        int bad = 0;
        /* its first line says how to make it again */
        if (amph_console_command_text(argc, argv, then, sizeof then) == 0 &&
            amph_console_provenance(c, then, prov, sizeof prov) == 0)
            bad = sink.write(sink.ctx, "# ", 2) != 0 || sink.write(sink.ctx, prov, strlen(prov)) != 0 ||
                  sink.write(sink.ctx, "\n", 1) != 0;
        int w = snprintf(line, sizeof line, "motor.omega[rad/s],measured[%s],model[%s]\n", f->metric->unit,
                         f->metric->unit);
        bad = bad || sink.write(sink.ctx, line, (size_t)w) != 0;
        for (int k = 0; k < f->npts && !bad; k++) {
            w = snprintf(line, sizeof line, "%.9g,%.9g,%.9g\n", f->omega[k], f->meas[k], f->best_model[k]);
            bad = sink.write(sink.ctx, line, (size_t)w) != 0;
        }
        if (bad) {
            sink.finish(sink.ctx, 0, NULL);
            rc = amph_errf(err, "cannot write '%s'", out);
        } else if ((rc = sink.finish(sink.ctx, 1, err)) == 0) {
            fprintf(fo, "fit: wrote %s (the data and the fitted model)\n", out);
        }
    }
    /* the fitted values are set, so that what follows uses them */
    for (int k = 0; rc == 0 && k < f->n; k++) {
        char v[64];
        snprintf(v, sizeof v, "%.17g", f->best_x[k]);
        char cmd[160];
        snprintf(cmd, sizeof cmd, "set %s %s", f->p[k]->name, v);
        if (amph_console_exec(c, cmd, "fit") != 0) rc = amph_errf(err, "cannot set %s", f->p[k]->name);
    }
done:
    if (f->opt) nlopt_destroy(f->opt);
    free(f);
    return rc;
}

static const amph_command k_study_commands[] = {
    {"optimize", "METRIC max|min over NAME LO HI [NAME LO HI ...] [settle S] [measure S] [evals N] [out FILE.csv]",
     "find the parameters within bounds that maximise or minimise a metric (NLopt BOBYQA)", 6, 40, AMPH_ARG_NONE,
     cmd_optimize},
    {"fit", "NAME... to FILE.csv [settle S] [measure S] [evals N] [out FILE.csv]",
     "adjust parameters so the model's speed against motor.omega matches measured points (least squares, NLopt)", 3,
     40, AMPH_ARG_PARAM, cmd_fit},
};

int amph_study_register(amph_console *c, amph_err *err) {
    return amph_console_add_commands(c, k_study_commands, sizeof k_study_commands / sizeof k_study_commands[0], err);
}
