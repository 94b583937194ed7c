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

/* The words that end a sweep's axes: its options. */
static int is_option(const char *w) {
    static const char *const k_options[] = {"settle", "measure", "out", "threads", "shard", "with"};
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
    if (rc == 0 && !amph_outline_text_is_inline(kept) && strchr(kept, ','))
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
    if (amph_param_is_shape_row(p) && amph_param_choice(p, text) == AMPH_SHAPE_FILE)
        return amph_errf(err, "%s: give the outline's .foot file instead of 'file'", p->name);
    if (amph_param_is_shape_row(p) && amph_param_choice(p, text) < 0) {
        int k = add_outline(c, def, p, text, err);
        if (k < 0) return -1;
        v = -1.0 - k;
    } else if (amph_param_parse(p, text, &v, err) != 0) {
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
    if (amph_param_is_shape_row(ax->param) && amph_outline_text_is_inline(one)) return add_value(c, def, ax, one, err);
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
            p = q && amph_param_is_shape_row(q) ? q : NULL;
            continue;
        }
        if (!p) continue;
        /* a word after a shape row, up to the next row or option: any part
           of it that is no choice and no outline written inline is a file */
        size_t n = strlen(argv[i]);
        if (n >= sizeof one) return 1;
        trimmed(argv[i], n, one, sizeof one);
        if (amph_outline_text_is_inline(one)) continue;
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
    const amph_sweep_outline *o = amph_sweep_outline_of(p, x, outlines, noutlines);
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

/// The metric table's rows that are CSV columns, in order: every one with
/// in_csv 1, and those with 2 that `with` names (bit i: row i); the count.
static size_t csv_columns(const amph_metric_def **cols, size_t cap, unsigned long long with) {
    size_t n = 0;
    for (size_t i = 0; i < amph_metric_count() && n < cap; i++) {
        const int c = amph_metric_at(i)->in_csv;
        if (c == 1 || (c == 2 && i < 64 && (with >> i & 1u))) cols[n++] = amph_metric_at(i);
    }
    return n;
}

int amph_sweep_parse_with(const char *list, unsigned long long *with, amph_err *err) {
    char buf[256];
    snprintf(buf, sizeof buf, "%s", list);
    for (char *save = NULL, *w = strtok_r(buf, ",", &save); w; w = strtok_r(NULL, ",", &save)) {
        size_t i = 0;
        while (i < amph_metric_count() && (amph_metric_at(i)->in_csv != 2 || strcmp(amph_metric_at(i)->name, w)))
            i++;
        if (i == amph_metric_count() || i >= 64) {
            char names[256] = "";
            for (size_t k = 0; k < amph_metric_count(); k++)
                if (amph_metric_at(k)->in_csv == 2)
                    snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", names[0] ? ", " : "",
                             amph_metric_at(k)->name);
            return amph_errf(err, "with: '%s' is not a metric a sweep adds on request (%s)", w, names);
        }
        *with |= 1ull << i;
    }
    return 0;
}

/* The header line (no line break): each swept row's name[unit], each
   metric column's, then status. */
static int put_header(char *line, size_t cap, size_t *len, const amph_param *const *param, int naxes,
                      unsigned long long with) {
    const amph_metric_def *cols[64];
    const size_t nc = csv_columns(cols, 64, with);
    int w;
    char label[160];
    for (int a = 0; a < naxes; a++) {
        w = snprintf(line + *len, cap - *len, "%s%s", a ? "," : "",
                     amph_column_label(param[a]->name, param[a]->unit, label, sizeof label));
        if (w < 0 || (size_t)w >= cap - *len) return -1;
        *len += (size_t)w;
    }
    for (size_t k = 0; k < nc; k++) {
        w = snprintf(line + *len, cap - *len, ",%s", amph_column_label(cols[k]->name, cols[k]->unit, label, sizeof label));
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
    return put_header(buf, cap, &len, param, na, def->with);
}

int amph_sweep_csv_keys(const amph_sweep_def *def, size_t g, char *buf, size_t cap) {
    amph_sweep_axis axes[AMPH_SWEEP_MAX_AXES];
    size_t total;
    const int na = amph_sweep_axes(def, axes, &total, NULL);
    if (na < 0 || g >= total || cap == 0) return -1;
    double x[AMPH_SWEEP_MAX_AXES];
    amph_sweep_point_values(axes, na, g, x);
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
    const size_t nc = csv_columns(cols, 64, r->with);
    if (comment) {
        if (out->write(out->ctx, "# ", 2) != 0 || out->write(out->ctx, comment, strlen(comment)) != 0 ||
            out->write(out->ctx, "\n", 1) != 0)
            return -1;
    }
    size_t len = 0;
    int w;
    if (put_header(line, sizeof line, &len, r->param, r->naxes, r->with) != 0 || out->write(out->ctx, line, len) != 0 ||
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
    const amph_sweep_outline *o = amph_sweep_outline_of(p, x, def->outline, def->noutlines);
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
                outlines |= amph_sweep_outline_of(axes[a].param, axes[a].list[k], def->outline, def->noutlines) != NULL;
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
    if (append(cmd, cap, len, " measure %s", v) != 0) return -1;
    for (size_t i = 0, first = 1; i < amph_metric_count() && i < 64; i++)
        if (def->with >> i & 1u) {
            if (append(cmd, cap, len, "%s%s", first ? " with " : ",", amph_metric_at(i)->name) != 0) return -1;
            first = 0;
        }
    return 0;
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
