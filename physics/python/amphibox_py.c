// SPDX-License-Identifier: MIT
// amphibox — the C side of the Python package (amphibox_py.h).
#include "amphibox_py.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amph_channels.h"
#include "amph_metrics.h"
#include "amph_model.h"
#include "amph_sim.h"
#include "amph_spec.h"
#include "amph_sweep.h"
#include "amph_units.h"

/// Most bytes of a .foot file.
#define MAX_FOOT_FILE 65536

struct amphpy_sim {
    amph_spec spec;
    amph_model cm;
    int cm_stale;      ///< spec changed since cm was compiled
    amph_sim *sim;     ///< NULL until the first run
    int rebuild;       ///< the next run builds a new world (the last one failed)
    amph_meter *meter; ///< the last run's samples
    int have_run;
    double run_settle; ///< metrics.settle the last run was measured with
};

static int fail(char *err, const char *msg) {
    if (err) snprintf(err, AMPHPY_ERR, "%s", msg);
    return -1;
}

static int fail_err(char *err, const amph_err *e) { return fail(err, e->msg[0] ? e->msg : "failed"); }

void amphpy_init(void) { amph_sim_global_init(); }

const char *amphpy_version(void) { return amph_version(); }

amphpy_sim *amphpy_new(char *err) {
    amph_err e = {{0}};
    amphpy_sim *s = calloc(1, sizeof *s);
    if (!s) return fail(err, "out of memory"), NULL;
    s->meter = amph_meter_create(&e);
    if (!s->meter) {
        free(s);
        return fail_err(err, &e), NULL;
    }
    amph_spec_default(&s->spec);
    s->cm_stale = 1;
    return s;
}

amphpy_sim *amphpy_clone_spec(const amphpy_sim *from, char *err) {
    amphpy_sim *s = amphpy_new(err);
    if (s) s->spec = from->spec;
    return s;
}

void amphpy_free(amphpy_sim *s) {
    if (!s) return;
    amph_sim_destroy(s->sim);
    amph_meter_destroy(s->meter);
    free(s);
}

/* ---------------------------------------------------------------- parameters */

size_t amphpy_param_count(void) { return amph_param_count(); }

int amphpy_param_info(size_t i, const char **name, const char **unit, const char **doc, int *kind, double *def,
                      double *lo, double *hi, double *typ_lo, double *typ_hi, const char **choices, int *rebuild) {
    const amph_param *p = amph_param_at(i);
    if (!p) return -1;
    *name = p->name, *unit = p->unit, *doc = p->doc, *kind = (int)p->kind;
    *def = p->def, *lo = p->min, *hi = p->max, *typ_lo = p->typ_lo, *typ_hi = p->typ_hi;
    *choices = p->kind == AMPH_ENUM ? p->choices : NULL;
    *rebuild = p->rebuild;
    return 0;
}

static const amph_param *row(const char *name, char *err) {
    const amph_param *p = amph_param_find(name);
    if (!p) {
        char msg[AMPHPY_ERR];
        snprintf(msg, sizeof msg, "unknown parameter '%.200s' (amphibox.params() lists them)", name);
        fail(err, msg);
    }
    return p;
}

static void changed(amphpy_sim *s) { s->cm_stale = 1; }

int amphpy_set_number(amphpy_sim *s, const char *name, double v, char *err) {
    const amph_param *p = row(name, err);
    if (!p) return -1;
    amph_err e = {{0}};
    if (amph_param_set(&s->spec, p, v, &e) != 0) return fail_err(err, &e);
    changed(s);
    return 0;
}

/* A shape row's outline from a .foot file, kept by its full path. */
static int set_foot_file(amphpy_sim *s, const amph_param *p, const char *path, char *err) {
    char msg[AMPHPY_ERR];
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(msg, sizeof msg, "%s: cannot open foot outline '%.300s'", p->name, path);
        return fail(err, msg);
    }
    char *text = malloc(MAX_FOOT_FILE + 1);
    size_t got = text ? fread(text, 1, MAX_FOOT_FILE + 1, f) : 0;
    int bad = !text || ferror(f);
    fclose(f);
    if (bad || got > MAX_FOOT_FILE || memchr(text, '\0', got)) {
        free(text);
        snprintf(msg, sizeof msg, "%s: cannot read foot outline '%.300s' (a text file of %d bytes at most)", p->name,
                 path, MAX_FOOT_FILE);
        return fail(err, msg);
    }
    text[got] = '\0';
    amph_outline o;
    amph_err e = {{0}};
    int rc = amph_outline_parse(text, path, &o, &e);
    free(text);
    if (rc != 0) return fail_err(err, &e);
    char full[PATH_MAX];
    if (!realpath(path, full)) snprintf(full, sizeof full, "%s", path);
    if (amph_spec_set_foot_outline(&s->spec, amph_param_foot_of(p), &o, full, &e) != 0) return fail_err(err, &e);
    changed(s);
    return 0;
}

int amphpy_set_text(amphpy_sim *s, const char *name, const char *text, char *err) {
    const amph_param *p = row(name, err);
    if (!p) return -1;
    amph_err e = {{0}};
    if (amph_param_is_shape_row(p) && amph_param_choice(p, text) < 0) {
        if (!amph_outline_text_is_inline(text)) return set_foot_file(s, p, text, err);
        amph_outline o;
        if (amph_outline_parse_inline(text, p->name, &o, &e) != 0 ||
            amph_spec_set_foot_outline(&s->spec, amph_param_foot_of(p), &o, text, &e) != 0)
            return fail_err(err, &e);
        changed(s);
        return 0;
    }
    if (amph_param_is_shape_row(p) && amph_param_choice(p, text) == AMPH_SHAPE_FILE) {
        char msg[AMPHPY_ERR];
        snprintf(msg, sizeof msg, "%s: give the outline's .foot file instead of 'file'", p->name);
        return fail(err, msg);
    }
    double v;
    if (amph_param_parse(p, text, &v, &e) != 0 || amph_param_set(&s->spec, p, v, &e) != 0) return fail_err(err, &e);
    changed(s);
    return 0;
}

int amphpy_get(const amphpy_sim *s, const char *name, double *v, char *text, size_t cap, char *err) {
    const amph_param *p = row(name, err);
    if (!p) return -1;
    if (amph_param_feet_differ(&s->spec, p)) {
        /* a both-feet row whose feet differ has no one value */
        char msg[AMPHPY_ERR], a[300], b[300];
        amph_param_format(&s->spec, amph_param_foot_row(p, AMPH_FOOT_FRONT), a, sizeof a);
        amph_param_format(&s->spec, amph_param_foot_row(p, AMPH_FOOT_HIND), b, sizeof b);
        snprintf(msg, sizeof msg, "%s: the feet differ (front %.100s, hind %.100s): get %s or %s", p->name, a, b,
                 amph_param_foot_row(p, AMPH_FOOT_FRONT)->name, amph_param_foot_row(p, AMPH_FOOT_HIND)->name);
        return fail(err, msg);
    }
    *v = amph_param_get(&s->spec, p);
    if (p->kind != AMPH_ENUM) return 0;
    const char *file = amph_spec_foot_file(&s->spec, p);
    if (file) {
        snprintf(text, cap, "%s", file);
        return 1;
    }
    /* the choice's name: field k of "a|b|c" */
    const char *c = p->choices;
    for (int k = 0; k < (int)*v && c; k++) {
        c = strchr(c, '|');
        if (c) c++;
    }
    snprintf(text, cap, "%.*s", c ? (int)strcspn(c, "|") : 0, c ? c : "");
    return 1;
}

int amphpy_reset(amphpy_sim *s, const char *name, char *err) {
    if (!name) {
        amph_spec_default(&s->spec);
        changed(s);
        return 0;
    }
    const amph_param *p = row(name, err);
    if (!p) return -1;
    amph_err e = {{0}};
    if (amph_param_store(&s->spec, p, p->def, &e) != 0) return fail_err(err, &e);
    changed(s);
    return 0;
}

int amphpy_sets(const amphpy_sim *s, char *buf, size_t cap, char *err) {
    amph_spec d;
    amph_spec_default(&d);
    size_t len = 0;
    if (amph_spec_write_sets(&s->spec, &d, buf, cap, &len) != 0) return fail(err, "the settings do not fit");
    return 0;
}

/* ---------------------------------------------------------------- running */

/* The world to run: built from the settings, or the one there taking them
   over where the parameter table says it may (the same build key). */
static amph_sim *world(amphpy_sim *s, char *err) {
    amph_err e = {{0}};
    if (s->cm_stale) {
        if (amph_compile(&s->spec, &s->cm, &e) != 0) return fail_err(err, &e), NULL;
        s->cm_stale = 0;
    }
    if (s->sim && !s->rebuild && amph_sim_model(s->sim)->build_key == s->cm.build_key) {
        if (amph_sim_update(s->sim, &s->cm, &e) != 0) return fail_err(err, &e), NULL;
        return s->sim;
    }
    amph_sim *w = amph_sim_create(&s->cm, &e);
    if (!w) return fail_err(err, &e), NULL;
    amph_sim_destroy(s->sim);
    s->sim = w;
    s->rebuild = 0;
    s->have_run = 0;
    return w;
}

double amphpy_time(const amphpy_sim *s) { return s->sim ? amph_sim_time(s->sim) : 0.0; }

size_t amphpy_trace_cap(const amphpy_sim *s, double seconds, double rate) {
    const double steps = floor(seconds / s->spec.dt + 0.5);
    const double rows = rate > 0.0 ? floor(seconds * rate * (1.0 + 1e-9)) + 2.0 : steps + 1.0;
    return rows > 0.0 && rows < 1e12 ? (size_t)rows : 0;
}

typedef struct rows_out {
    double *rows;
    size_t cap, n;
} rows_out;

static int put_row(void *ctx, const amph_state *a, const amph_state *b, double u, amph_err *err) {
    rows_out *o = ctx;
    if (o->n >= o->cap) return amph_errf(err, "trace: more rows than room for them (%zu)", o->cap);
    double *r = o->rows + o->n * amph_channel_count();
    for (size_t i = 0; i < amph_channel_count(); i++) r[i] = amph_channel_lerp(a, b, u, amph_channel_at(i));
    o->n++;
    return 0;
}

int amphpy_run(amphpy_sim *s, double seconds, double rate, double *rows, size_t cap, size_t *nrows, char *err) {
    char msg[AMPHPY_ERR];
    if (nrows) *nrows = 0;
    if (!isfinite(seconds) || seconds <= 0.0) {
        snprintf(msg, sizeof msg, "SECONDS must be a positive time, got %g s", seconds);
        return fail(err, msg);
    }
    if (floor(seconds / s->spec.dt + 0.5) < 1.0) {
        snprintf(msg, sizeof msg, "%g s is shorter than one step (sim.dt %g s): it would not move the world", seconds,
                 s->spec.dt);
        return fail(err, msg);
    }
    amph_sim *w = world(s, err);
    if (!w) return -1;
    const double steps = floor(seconds / amph_sim_model(w)->opt.dt + 0.5);
    if (steps > 1e9) {
        snprintf(msg, sizeof msg, "%g s at sim.dt %g s is %.3g steps, more than one run may take (1e9); split it",
                 seconds, amph_sim_model(w)->opt.dt, steps);
        return fail(err, msg);
    }
    amph_err e = {{0}};
    /* measured as the console's `run` measures: from metrics.settle after
       its start, the starting state the first sample */
    amph_meter_begin(s->meter, amph_sim_time(w) + s->spec.settle);
    s->run_settle = s->spec.settle;
    s->have_run = 1;
    amph_sample smp;
    amph_sim_sample(w, &smp);
    rows_out out = {rows, cap, 0};
    amph_sampler g;
    amph_sampler_begin(&g, rate);
    amph_state st;
    int rc = amph_meter_add(s->meter, &smp, &e);
    if (rc == 0 && rows) {
        amph_sim_state(w, &st);
        rc = amph_sampler_add(&g, &st, put_row, &out, &e);
    }
    for (long k = 0; rc == 0 && k < (long)steps; k++) {
        rc = amph_sim_step(w, &e);
        if (rc == 0) {
            amph_sim_sample(w, &smp);
            rc = amph_meter_add(s->meter, &smp, &e);
        }
        if (rc == 0 && rows) {
            amph_sim_state(w, &st);
            rc = amph_sampler_add(&g, &st, put_row, &out, &e);
        }
    }
    if (nrows) *nrows = out.n;
    if (rc != 0) {
        /* as the console: the next run starts in a new world */
        s->rebuild = 1;
        s->have_run = 0;
        snprintf(msg, sizeof msg, "run: %.500s", e.msg);
        return fail(err, msg);
    }
    return 0;
}

int amphpy_metrics(const amphpy_sim *s, double *values, double *t0, double *t1, int *periods, char *err) {
    char msg[AMPHPY_ERR];
    if (!s->have_run || !s->sim) return fail(err, "no run yet (run SECONDS first)");
    if (s->spec.settle != s->run_settle) {
        snprintf(msg, sizeof msg,
                 "metrics.settle is %g s but the last run was measured from %g s after its start: run again to "
                 "measure with the new value",
                 s->spec.settle, s->run_settle);
        return fail(err, msg);
    }
    amph_metrics m;
    amph_err e = {{0}};
    if (amph_meter_read(s->meter, amph_sim_model(s->sim), &m, &e) != 0) return fail_err(err, &e);
    for (size_t i = 0; i < amph_metric_count(); i++) values[i] = amph_metric_value(&m, amph_metric_at(i));
    *t0 = m.t0, *t1 = m.t1, *periods = m.periods;
    return 0;
}

int amphpy_state(amphpy_sim *s, double *row_out, char *err) {
    amph_sim *w = world(s, err);
    if (!w) return -1;
    amph_state st;
    amph_sim_state(w, &st);
    for (size_t i = 0; i < amph_channel_count(); i++) row_out[i] = amph_channel_value(&st, amph_channel_at(i));
    return 0;
}

size_t amphpy_channel_count(void) { return amph_channel_count(); }

const char *amphpy_channel_label(size_t i, char *buf, size_t cap, const char **doc) {
    const amph_channel *ch = amph_channel_at(i);
    if (!ch) return NULL;
    if (doc) *doc = ch->doc;
    return amph_column_label(ch->name, ch->unit, buf, cap);
}

size_t amphpy_metric_count(void) { return amph_metric_count(); }

const char *amphpy_metric_label(size_t i, char *buf, size_t cap, int *in_csv, int *optional, const char **doc) {
    const amph_metric_def *d = amph_metric_at(i);
    if (!d) return NULL;
    if (in_csv) *in_csv = d->in_csv;
    if (optional) *optional = d->optional;
    if (doc) *doc = d->doc;
    return amph_column_label(d->name, d->unit, buf, cap);
}

const char *amphpy_param_label(const char *name, char *buf, size_t cap) {
    const amph_param *p = amph_param_find(name);
    return p ? amph_column_label(p->name, p->unit, buf, cap) : NULL;
}

/* ---------------------------------------------------------------- sweeps */

static int make_def(int naxes, const char **names, const int *nvals, const double *vals, const double *ranges,
                    amph_sweep_def *def, char *err) {
    char msg[AMPHPY_ERR];
    *def = amph_sweep_default_def();
    if (naxes < 1 || naxes > AMPH_SWEEP_MAX_AXES) {
        snprintf(msg, sizeof msg, "a sweep varies 1 to %d parameters, got %d", AMPH_SWEEP_MAX_AXES, naxes);
        return fail(err, msg);
    }
    def->naxes = naxes;
    size_t off = 0;
    for (int a = 0; a < naxes; a++) {
        amph_sweep_axis *ax = &def->axis[a];
        ax->param = row(names[a], err);
        if (!ax->param) return -1;
        if (nvals[a] > AMPH_SWEEP_MAX_LIST) {
            snprintf(msg, sizeof msg, "%s: a list holds %d values at most, got %d (give a range)", names[a],
                     AMPH_SWEEP_MAX_LIST, nvals[a]);
            return fail(err, msg);
        }
        if (nvals[a] > 0) {
            ax->nlist = nvals[a];
            memcpy(ax->list, vals + off, (size_t)nvals[a] * sizeof *vals);
            off += (size_t)nvals[a];
        } else {
            ax->from = ranges[3 * a], ax->to = ranges[3 * a + 1], ax->step = ranges[3 * a + 2];
        }
    }
    return 0;
}

size_t amphpy_sweep_count(int naxes, const char **names, const int *nvals, const double *vals, const double *ranges,
                          char *err) {
    amph_sweep_def *def = malloc(sizeof *def);
    if (!def) return fail(err, "out of memory"), 0;
    size_t total = 0;
    amph_sweep_axis axes[AMPH_SWEEP_MAX_AXES];
    amph_err e = {{0}};
    if (make_def(naxes, names, nvals, vals, ranges, def, err) == 0 && amph_sweep_axes(def, axes, &total, &e) < 0) {
        fail_err(err, &e);
        total = 0;
    }
    free(def);
    return total;
}

int amphpy_sweep(const amphpy_sim *base, int naxes, const char **names, const int *nvals, const double *vals,
                 const double *ranges, double settle, double measure, int threads, double *out, int *status,
                 size_t cap, size_t *n, double *wall_s, char *err) {
    *n = 0;
    amph_sweep_def *def = malloc(sizeof *def);
    if (!def) return fail(err, "out of memory");
    if (make_def(naxes, names, nvals, vals, ranges, def, err) != 0) {
        free(def);
        return -1;
    }
    def->settle = settle, def->measure = measure, def->threads = threads;
    amph_sweep_result r;
    amph_err e = {{0}};
    int rc = amph_sweep_run(&base->spec, def, &r, &e);
    free(def);
    if (rc != 0) return fail_err(err, &e);
    if (r.n > cap) {
        amph_sweep_result_free(&r);
        return fail(err, "sweep: more points than room for them");
    }
    size_t width = (size_t)naxes;
    for (size_t k = 0; k < amph_metric_count(); k++) width += amph_metric_at(k)->in_csv == 1 ? 1 : 0;
    for (size_t i = 0; i < r.n; i++) {
        double *o = out + i * width;
        for (int a = 0; a < naxes; a++) *o++ = r.x[i * (size_t)naxes + (size_t)a];
        for (size_t k = 0; k < amph_metric_count(); k++)
            if (amph_metric_at(k)->in_csv == 1) *o++ = amph_metric_value(&r.m[i], amph_metric_at(k));
        status[i] = r.status[i];
    }
    *n = r.n;
    *wall_s = r.wall_s;
    amph_sweep_result_free(&r);
    return 0;
}

const char *amphpy_status_name(int st) { return amph_point_status_name(st); }
