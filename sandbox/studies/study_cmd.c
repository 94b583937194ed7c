// SPDX-License-Identifier: MIT
// amphibox — `optimize` and `fit` (study_cmd.h), on NLopt's BOBYQA (and its
// MLSL for optimize's `search global`).
#include "study_cmd.h"

#include <errno.h>
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "console.h"
#include "csv.h"
#include "file_sink.h"
#include "sweep.h"
#include "amph_units.h"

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

/// How `optimize` searches its bounds (its `search` option).
typedef enum opt_search {
    SEARCH_LOCAL = 0,  ///< BOBYQA from the current values: the nearest peak (the default)
    SEARCH_GLOBAL = 1, ///< MLSL: BOBYQA from starts spread over all the bounds
} opt_search;

static int parse_search(const char *v, int *search, amph_err *err) {
    if (!strcmp(v, "local")) *search = SEARCH_LOCAL;
    else if (!strcmp(v, "global")) *search = SEARCH_GLOBAL;
    else return amph_errf(err, "search: '%s' is not local or global", v);
    return 0;
}

/* The options that follow a study from argv[i]: settle S, measure S,
   evals N, out FILE.csv (`what` says what the CSV holds) and, where search
   is not NULL, search local|global. 0 or negative. */
static int parse_options(amph_console *c, int argc, char **argv, int i, double *settle, double *measure, int *evals,
                         int *search, const char **out, char *outbuf, size_t outcap, const char *what,
                         amph_err *err) {
    for (; i < argc; i += 2) {
        if (i + 1 >= argc) return amph_errf(err, "option '%s' needs a value", argv[i]);
        if (!strcmp(argv[i], "settle") || !strcmp(argv[i], "measure")) {
            if (parse_time_opt(argv[i], argv[i + 1], !strcmp(argv[i], "settle") ? settle : measure, err)) return -1;
        } else if (!strcmp(argv[i], "evals")) {
            if (parse_evals(argv[i + 1], evals, err)) return -1;
        } else if (search && !strcmp(argv[i], "search")) {
            if (parse_search(argv[i + 1], search, err)) return -1;
        } else if (!strcmp(argv[i], "out")) {
            /* where the console lets it go */
            if (amph_console_output_path(c, argv[i + 1], outbuf, outcap, err) != 0) return -1;
            *out = outbuf;
            if (amph_output_check_extension(*out, ".csv", what, err) != 0) return -1;
        } else {
            return amph_errf(err, "unknown option '%s' (settle S, measure S, evals N, %sout FILE.csv)", argv[i],
                             search ? "search local|global, " : "");
        }
    }
    return 0;
}

/* ---------------------------------------------------------------- optimize */

/// Evaluations a local search is given when `evals` does not say.
#define LOCAL_EVALS 60
/// Evaluations a global search is given, a variable, when `evals` does not say.
#define GLOBAL_EVALS_PER_VAR 100
/// Evaluations each of a global search's local climbs may take at most.
#define GLOBAL_LOCAL_EVALS 40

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
    const atomic_int *cancel;
    nlopt_opt opt;
} opt_ctx;

/* Variable k at u in [0, 1]: between its bounds, a whole number for an
   integer row. */
static double opt_value(const opt_ctx *o, int k, double u) {
    double x = o->lo[k] + u * (o->hi[k] - o->lo[k]);
    return o->p[k]->kind == AMPH_REAL ? x : round(x);
}

/* x in [0, 1]^n, each variable scaled between its bounds */
static double opt_objective(unsigned n, const double *u, double *grad, void *data) {
    (void)grad;
    opt_ctx *o = data;
    double x[MAX_VARS];
    amph_spec m = o->base;
    for (unsigned k = 0; k < n; k++) {
        x[k] = opt_value(o, (int)k, u[k]);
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
    if (o->oom || (o->cancel && atomic_load(o->cancel))) nlopt_force_stop(o->opt);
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

/* The words that end optimize's NAME LO HI triples. */
static int is_opt_option(const char *w) {
    return !strcmp(w, "settle") || !strcmp(w, "measure") || !strcmp(w, "evals") || !strcmp(w, "search") ||
           !strcmp(w, "out");
}

/* The physics row a variable names, or an error saying what it is instead. */
static const amph_param *opt_param(amph_console *c, const char *name, amph_err *err) {
    const amph_param *p = amph_param_find(name);
    if (p && (p->kind == AMPH_BOOL || p->kind == AMPH_ENUM)) {
        amph_errf(err, "%s takes no values in between: sweep it instead", p->name);
        return NULL;
    }
    if (p) return p;
    const char *near = amph_console_suggest(c, name, AMPH_SUGGEST_PARAMS);
    if (amph_console_param_find(c, name))
        amph_errf(err, "%s is a view setting, not a physics parameter: no evaluation reads it", name);
    else if (near)
        amph_errf(err, "unknown parameter '%s' (did you mean '%s'?)", name, near);
    else
        amph_errf(err, "unknown parameter '%s' (list shows them all)", name);
    return NULL;
}

/* 1 when rows a and b set a field in common (foot.r1 sets foot.front.r1's). */
static int rows_overlap(const amph_param *a, const amph_param *b) {
    const size_t fa[2] = {a->offset, a->offset2}, fb[2] = {b->offset, b->offset2};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            if ((i == 0 || fa[i]) && (j == 0 || fb[j]) && fa[i] == fb[j]) return 1;
    return 0;
}

/* p, unless a variable before it sets the same value. 0 or negative. */
static int check_named_once(const opt_ctx *o, const amph_param *p, amph_err *err) {
    for (int k = 0; k < o->n; k++) {
        if (o->p[k] == p) return amph_errf(err, "%s is named twice: give each parameter once, with one LO HI", p->name);
        if (rows_overlap(o->p[k], p))
            return amph_errf(err, "%s and %s set the same value (%s sets both feet): name one of them", o->p[k]->name,
                             p->name, o->p[k]->offset2 ? o->p[k]->name : p->name);
    }
    return 0;
}

/* The start: each variable's current value, within its bounds, as u in
   [0, 1] and as the value it stands for. */
static void start_point(const opt_ctx *o, double *u, double *x) {
    for (int k = 0; k < o->n; k++) {
        double x0 = amph_param_get(&o->base, o->p[k]);
        u[k] = fmin(1.0, fmax(0.0, (x0 - o->lo[k]) / (o->hi[k] - o->lo[k])));
        x[k] = opt_value(o, k, u[k]);
    }
}

/* A variable that cannot change the metric: with the others at x, the model
   compiled at its LO and at its HI simulates the same thing (robot.k_L,
   robot.E: modes only; motor.torque in speed mode), or differs only in
   metrics.settle, which optimize does not read (each evaluation settles
   for its own settle time). 0 or negative. */
static int check_reads(const opt_ctx *o, const double *x, amph_err *err) {
    for (int k = 0; k < o->n; k++) {
        amph_spec a = o->base, b = o->base;
        for (int j = 0; j < o->n; j++) {
            amph_param_set(&a, o->p[j], j == k ? opt_value(o, k, 0.0) : x[j], NULL);
            amph_param_set(&b, o->p[j], j == k ? opt_value(o, k, 1.0) : x[j], NULL);
        }
        const char *unit = strcmp(o->p[k]->unit, "-") ? o->p[k]->unit : "", *sp = unit[0] ? " " : "";
        if (opt_value(o, k, 0.0) == opt_value(o, k, 1.0))
            return amph_errf(err, "%s: %g..%g%s%s holds one whole number: nothing to optimise", o->p[k]->name,
                             o->lo[k], o->hi[k], sp, unit);
        amph_model ma, mb;
        /* a point that does not compile is a point that matters */
        if (amph_compile(&a, &ma, NULL) != 0 || amph_compile(&b, &mb, NULL) != 0 ||
            !amph_model_same_simulation(&ma, &mb))
            continue;
        if (ma.opt.settle != mb.opt.settle)
            return amph_errf(err, "%s is not read by optimize: each evaluation settles for its own settle time (%g s "
                                  "here; the settle option sets it)",
                             o->p[k]->name, o->settle);
        return amph_errf(err, "%s cannot change %s[%s]: the simulation does not read it as set up here (the model "
                              "at %g and at %g%s%s is the same; motor.mode %s, robot.rigid %d, water.added_mass %d)",
                         o->p[k]->name, o->metric->name, o->metric->unit, o->lo[k], o->hi[k], sp, unit,
                         o->base.motor_mode == AMPH_MOTOR_SPEED ? "speed" : "torque", o->base.rigid,
                         o->base.added_mass);
    }
    return 0;
}

/* The variables at x as "NAME = VALUE UNIT, ...", as the result shows them. */
static void describe_x(const opt_ctx *o, const double *x, char *buf, size_t cap) {
    amph_sweep_result r = {.n = 1, .naxes = o->n, .x = (double *)x};
    for (int k = 0; k < o->n; k++) r.param[k] = o->p[k];
    amph_sweep_describe_point(&r, 0, buf, cap);
}

/* A BOBYQA optimiser on the unit cube, climbing from wherever it is started
   until it moves less than 1e-3 of each range. NULL when NLopt cannot make
   one. */
static nlopt_opt make_bobyqa(unsigned n, double step, int maxeval) {
    nlopt_opt b = nlopt_create(NLOPT_LN_BOBYQA, n);
    if (!b) return NULL;
    double lb[MAX_VARS], ub[MAX_VARS], st[MAX_VARS];
    for (unsigned k = 0; k < n; k++) lb[k] = 0.0, ub[k] = 1.0, st[k] = step;
    nlopt_set_lower_bounds(b, lb);
    nlopt_set_upper_bounds(b, ub);
    nlopt_set_initial_step(b, st);
    nlopt_set_xtol_abs1(b, 1e-3);
    if (maxeval > 0) nlopt_set_maxeval(b, maxeval);
    return b;
}

/* The optimiser a search runs: BOBYQA alone (local), or NLopt's MLSL with
   low-discrepancy (Sobol) starts over the whole cube and a BOBYQA climb
   from each promising one (global). Its evaluations stop at evals. */
static nlopt_opt make_search(int search, unsigned n, int evals) {
    if (search == SEARCH_LOCAL) return make_bobyqa(n, 0.2, evals);
    nlopt_opt g = nlopt_create(NLOPT_G_MLSL_LDS, n), local = make_bobyqa(n, 0.1, GLOBAL_LOCAL_EVALS);
    double lb[MAX_VARS], ub[MAX_VARS];
    for (unsigned k = 0; k < n; k++) lb[k] = 0.0, ub[k] = 1.0;
    if (g && local && nlopt_set_local_optimizer(g, local) == NLOPT_SUCCESS) {
        nlopt_set_lower_bounds(g, lb);
        nlopt_set_upper_bounds(g, ub);
        nlopt_set_maxeval(g, evals);
        nlopt_destroy(local); /* MLSL keeps its own copy */
        return g;
    }
    nlopt_destroy(g);
    nlopt_destroy(local);
    return NULL;
}

/* The search as the result line names it. */
static const char *search_name(int search) {
    return search == SEARCH_LOCAL ? "BOBYQA" : "MLSL-LDS + BOBYQA";
}

/* Says, before the work, what kind of search runs and from where. */
static void print_plan(FILE *fo, const opt_ctx *o, int search, int evals, const double *x0) {
    char at[320];
    describe_x(o, x0, at, sizeof at);
    if (search == SEARCH_LOCAL)
        fprintf(fo, "optimize: BOBYQA is local: it climbs to the nearest %s from %s (the current values, within "
                    "the bounds); search global looks over all the bounds\n",
                o->maximize ? "peak" : "valley", at);
    else
        fprintf(fo, "optimize: searching all the bounds in %d evaluations: the current values (%s), then NLopt "
                    "MLSL's BOBYQA climbs from Sobol points spread over the bounds\n",
                evals, at);
}

/* The parameters and their bounds from argv[*i]: NAME LO HI ... up to the
   first option. 0 or negative. */
static int parse_vars(amph_console *c, opt_ctx *o, int argc, char **argv, int *i, amph_err *err) {
    while (*i < argc && !is_opt_option(argv[*i])) {
        if (o->n == MAX_VARS) return amph_errf(err, "at most %d parameters", MAX_VARS);
        const amph_param *p = opt_param(c, argv[*i], err);
        if (!p || check_named_once(o, p, err) != 0) return -1;
        if (*i + 2 >= argc) return amph_errf(err, "%s needs LO HI", p->name);
        if (amph_param_parse(p, argv[*i + 1], &o->lo[o->n], err) != 0 ||
            amph_param_parse(p, argv[*i + 2], &o->hi[o->n], err) != 0)
            return -1;
        if (!(o->lo[o->n] < o->hi[o->n]) || o->lo[o->n] < p->min || o->hi[o->n] > p->max)
            return amph_errf(err, "%s: LO < HI within its range [%g, %g] %s, got %g..%g", p->name, p->min, p->max,
                             p->unit, o->lo[o->n], o->hi[o->n]);
        o->p[o->n++] = p;
        *i += 3;
    }
    if (o->n == 0) return amph_errf(err, "no parameter to optimise over");
    return 0;
}

/* Writes every evaluation, in order, into the sink opened before them; the
   first line says how to make it again. 0 or negative. */
static int write_evaluations(amph_console *c, const opt_ctx *o, int argc, char **argv, amph_sink *sink,
                             const char *out, amph_err *err) {
    char then[4400], comment[16384];
    if (amph_console_command_text(argc, argv, then, sizeof then) != 0 ||
        amph_console_provenance(c, then, comment, sizeof comment) != 0)
        snprintf(comment, sizeof comment, "amphibox %s; optimize %s %s: every evaluation, in order", amph_version(),
                 argv[1], argv[2]);
    if (amph_sweep_write_csv(&o->lg.r, comment, sink) != 0) {
        const char *why = sink->why ? sink->why(sink->ctx) : NULL;
        sink->finish(sink->ctx, 0, NULL);
        return amph_errf(err, "cannot write '%s': %s", out, why ? why : "write failed");
    }
    if (sink->finish(sink->ctx, 1, err) != 0) return -1;
    fprintf(amph_console_out(c), "optimize: wrote %s (%zu evaluations)\n", out, o->lg.r.n);
    return 0;
}

static int cmd_optimize(amph_console *c, int argc, char **argv, amph_err *err) {
    /* optimize METRIC max|min over NAME LO HI [NAME LO HI ...] [settle S] [measure S] [evals N]
       [search local|global] [out FILE.csv] */
    opt_ctx *o = calloc(1, sizeof *o);
    if (!o) return amph_errf(err, "out of memory");
    int rc = -1, evals = 0, search = SEARCH_LOCAL, sink_open = 0;
    const char *out = NULL;
    amph_sink sink;
    o->base = *amph_console_spec(c);
    o->settle = 15.0, o->measure = 15.0;
    if (argc < 7 || (strcmp(argv[2], "max") && strcmp(argv[2], "min")) || strcmp(argv[3], "over")) {
        const amph_command *row = amph_console_command_find(c, argv[0]);
        amph_errf(err, "usage: %s %s", argv[0], row ? row->usage : "");
        goto done;
    }
    if (!(o->metric = find_metric(argv[1], err))) goto done;
    o->maximize = !strcmp(argv[2], "max");
    int i = 4;
    if (parse_vars(c, o, argc, argv, &i, err) != 0) goto done;
    char outbuf[4096];
    if (parse_options(c, argc, argv, i, &o->settle, &o->measure, &evals, &search, &out, outbuf, sizeof outbuf,
                      "the evaluations are written as CSV", err))
        goto done;
    if (evals == 0) evals = search == SEARCH_LOCAL ? LOCAL_EVALS : GLOBAL_EVALS_PER_VAR * o->n;
    char what[96];
    snprintf(what, sizeof what, "%d evaluations of %g s", evals, o->settle + o->measure);
    if (amph_console_check_sim(c, evals * (o->settle + o->measure), what, err) != 0) goto done;
    double u[MAX_VARS], x0[MAX_VARS];
    start_point(o, u, x0);
    if (check_reads(o, x0, err) != 0) goto done;
    /* the output first, so that a bad path fails before the work */
    if (out && amph_file_sink_open(&sink, out, err) != 0) goto done;
    sink_open = out != NULL;
    o->lg.r.naxes = o->n;
    for (int k = 0; k < o->n; k++) o->lg.r.param[k] = o->p[k];
    o->cancel = amph_console_stop_flag(c);
    if (!(o->opt = make_search(search, (unsigned)o->n, evals))) {
        amph_errf(err, "NLopt: cannot make a %s optimiser", search_name(search));
        goto done;
    }
    if (o->maximize) nlopt_set_max_objective(o->opt, opt_objective, o);
    else nlopt_set_min_objective(o->opt, opt_objective, o);
    FILE *fo = amph_console_out(c);
    print_plan(fo, o, search, evals, x0);
    nlopt_srand(1); /* the same evaluations every time, so that a rerun makes the same file */
    double f;
    nlopt_result r = nlopt_optimize(o->opt, u, &f);
    if (o->oom) {
        amph_errf(err, "out of memory for the evaluations");
        goto done;
    }
    if (o->cancel && atomic_load(o->cancel)) {
        amph_errf(err, "interrupted after %zu evaluations (nothing written)", o->lg.r.n);
        goto done;
    }
    if (!o->have_best) {
        amph_errf(err, "no evaluation could be measured (%zu tried; NLopt %s)", o->lg.r.n, nlopt_result_to_string(r));
        goto done;
    }
    fprintf(fo, "optimize: %s %s %.6g %s after %zu evaluations (NLopt %s: %s), at\n", o->maximize ? "max" : "min",
            o->metric->name, o->best, o->metric->unit, o->lg.r.n, search_name(search), nlopt_result_to_string(r));
    print_point(fo, &o->lg, o->best_i);
    rc = 0;
    if (sink_open) {
        sink_open = 0;
        rc = write_evaluations(c, o, argc, argv, &sink, out, err);
    }
done:
    if (sink_open) sink.finish(sink.ctx, 0, NULL);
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
    const atomic_int *cancel;
    nlopt_opt opt;
    const char *data; /* the measurements' file, for messages */
    char fail[400];
} fit_ctx;

/* The sum of squared residuals of the model's speeds against the data's,
   in the speed's unit squared; a point the model could not measure counts
   1e6. A residual whose square, or the sum, is not finite (a mistyped
   exponent in the data, say) cannot be minimised: the file and the point
   go into f->fail and this returns negative. */
static int fit_sse(fit_ctx *f, double *sse) {
    const char *u = f->metric->unit;
    *sse = 0.0;
    for (int i = 0; i < f->npts; i++) {
        if (!isfinite(f->model[i])) {
            *sse += 1e6;
            continue;
        }
        const double d = f->model[i] - f->meas[i];
        if (!isfinite(d * d)) {
            snprintf(f->fail, sizeof f->fail,
                     "%.160s: the point at motor.omega = %g rad/s, measured %g %s, gives a residual whose square is "
                     "not finite (model %.6g %s)",
                     f->data, f->omega[i], f->meas[i], u, f->model[i], u);
            return -1;
        }
        *sse += d * d;
    }
    if (!isfinite(*sse)) {
        snprintf(f->fail, sizeof f->fail, "%.160s: the sum of the squared residuals of its %d points is not finite",
                 f->data, f->npts);
        return -1;
    }
    return 0;
}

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
        snprintf(f->fail, sizeof f->fail, "%.399s", e.msg);
        nlopt_force_stop(f->opt);
        return 1e30;
    }
    for (int i = 0; i < f->npts; i++)
        f->model[i] = res.status[i] == AMPH_POINT_OK ? amph_metric_value(&res.m[i], f->metric) : NAN;
    amph_sweep_result_free(&res);
    double sse;
    if (fit_sse(f, &sse) != 0) {
        nlopt_force_stop(f->opt);
        return 1e30;
    }
    if (!f->have_best || sse < f->best_sse) {
        f->best_sse = sse;
        memcpy(f->best_x, x, sizeof x);
        memcpy(f->best_model, f->model, (size_t)f->npts * sizeof f->model[0]);
        f->have_best = 1;
    }
    if (f->cancel && atomic_load(f->cancel)) nlopt_force_stop(f->opt);
    return sse;
}

/* The measured points: columns motor.omega[rad/s] and speed[BL/s] (or
   speed[m/s]) of a CSV (csv.h: comments, the header, every row with the
   header's fields, each value a finite number). */
static int read_measurements(fit_ctx *f, const char *path, amph_err *err) {
    amph_csv csv;
    if (amph_csv_read(path, &csv, err) != 0) return -1;
    int kw = -1, ks = -1, rc = 0;
    for (int k = 0; k < csv.ncols; k++) {
        const char *t = csv.names[k];
        if (!strcmp(t, "motor.omega[rad/s]")) kw = k;
        if (!strcmp(t, "speed[BL/s]") && ks < 0) ks = k, f->metric = find_metric("speed[BL/s]", NULL);
        if (!strcmp(t, "speed[m/s]") && ks < 0) ks = k, f->metric = find_metric("speed[m/s]", NULL);
    }
    if (kw < 0 || ks < 0) rc = amph_errf(err, "%s: needs columns motor.omega[rad/s] and speed[BL/s] (or speed[m/s])", path);
    for (size_t r = 0; rc == 0 && r < csv.nrows; r++) {
        double w, v;
        if (amph_csv_number(&csv, r, kw, &w, err) != 0 || amph_csv_number(&csv, r, ks, &v, err) != 0) {
            rc = -1;
            break;
        }
        if (!isfinite(w) || !isfinite(v)) {
            rc = amph_errf(err, "%s:%d: motor.omega or speed is not a finite number", path, csv.line[r]);
            break;
        }
        if (f->npts == AMPH_SWEEP_MAX_LIST) {
            rc = amph_errf(err, "%s: more than %d points", path, AMPH_SWEEP_MAX_LIST);
            break;
        }
        f->omega[f->npts] = w, f->meas[f->npts] = v, f->npts++;
    }
    amph_csv_free(&csv);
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
    if (parse_options(c, argc, argv, i + 2, &f->settle, &f->measure, &evals, NULL, &out, outbuf, sizeof outbuf,
                      "the fitted curve is written as CSV",
                      err))
        goto done;
    if (read_measurements(f, data, err) != 0) goto done;
    char what[128];
    snprintf(what, sizeof what, "%d evaluations of %d points of %g s", evals, f->npts, f->settle + f->measure);
    if (amph_console_check_sim(c, (double)evals * f->npts * (f->settle + f->measure), what, err) != 0) goto done;
    f->data = data;
    f->cancel = amph_console_stop_flag(c);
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
    if (f->cancel && atomic_load(f->cancel)) {
        amph_errf(err, "interrupted after %d evaluations", f->evals_done);
        goto done;
    }
    const double rms = sqrt(f->best_sse / f->npts);
    if (!f->have_best || !isfinite(rms)) {
        amph_errf(err, "%s: no finite residual after %d evaluations (NLopt %s)", data, f->evals_done,
                  nlopt_result_to_string(r));
        goto done;
    }
    FILE *fo = amph_console_out(c);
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
    {"optimize",
     "METRIC max|min over NAME LO HI [NAME LO HI ...] [settle S] [measure S] [evals N] [search local|global] "
     "[out FILE.csv]",
     "find the parameters within bounds that maximise or minimise a metric (NLopt BOBYQA from the current values, "
     "or MLSL over all the bounds with search global)",
     6, 40, AMPH_ARG_NONE, cmd_optimize, AMPH_CMD_PAGE | AMPH_CMD_WRITES | AMPH_CMD_LONG},
    {"fit", "NAME... to FILE.csv [settle S] [measure S] [evals N] [out FILE.csv]",
     "adjust parameters so the model's speed against motor.omega matches measured points (least squares, NLopt)", 3,
     40, AMPH_ARG_PARAM, cmd_fit, AMPH_CMD_PAGE | AMPH_CMD_READS | AMPH_CMD_WRITES | AMPH_CMD_LONG},
};

int amph_study_register(amph_console *c, amph_err *err) {
    return amph_console_add_commands(c, k_study_commands, sizeof k_study_commands / sizeof k_study_commands[0], err);
}
