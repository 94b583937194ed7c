// SPDX-License-Identifier: MIT
// amphibox — chart data from a CSV (chart.h).
#include "chart.h"

#include "amph_spec.h"
#include "csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void amph_chart_free(amph_chart *c) {
    free(c->x);
    for (int i = 0; i < c->nseries; i++) free(c->s[i].y), free(c->s[i].se);
    memset(c, 0, sizeof *c);
}

void amph_chart_signed_areas(const double *x, const double *y, size_t i0, size_t i1, double *pos, double *neg) {
    double p = 0.0, q = 0.0;
    for (size_t i = i0; i < i1; i++) {
        double a = y[i], b = y[i + 1], h = x[i + 1] - x[i];
        if (!isfinite(a) || !isfinite(b) || !isfinite(h)) continue;
        if (a >= 0.0 && b >= 0.0) {
            p += 0.5 * h * (a + b);
        } else if (a <= 0.0 && b <= 0.0) {
            q += 0.5 * h * (a + b);
        } else {
            /* the line crosses zero at a fraction a / (a - b) of the step */
            double u = a / (a - b);
            if (a > 0.0) {
                p += 0.5 * h * u * a;
                q += 0.5 * h * (1.0 - u) * b;
            } else {
                q += 0.5 * h * u * a;
                p += 0.5 * h * (1.0 - u) * b;
            }
        }
    }
    *pos = p;
    *neg = q;
}

int amph_chart_add_line(amph_chart *c, double x, const char *label, amph_err *err) {
    if (c->nlines >= AMPH_CHART_MAX_LINES) return amph_errf(err, "a chart holds %d lines at most", AMPH_CHART_MAX_LINES);
    c->line[c->nlines].x = x;
    snprintf(c->line[c->nlines].label, sizeof c->line[0].label, "%s", label);
    c->nlines++;
    return 0;
}

/* Impulses of the shaded series over the whole turns in the range. */
static void impulses(amph_chart *c, const double *theta) {
    size_t i0 = 0, i1 = c->n ? c->n - 1 : 0;
    c->turns = 0;
    if (theta && c->n > 1) {
        double turns = fabs(theta[c->n - 1] - theta[0]) / (2.0 * M_PI);
        int k = (int)floor(turns + 1e-9);
        if (k > 0) {
            /* from the first row to the last one k whole turns on */
            double dir = theta[c->n - 1] >= theta[0] ? 1.0 : -1.0, end = theta[0] + dir * 2.0 * M_PI * k;
            size_t j = 0;
            while (j + 1 < c->n && dir * (theta[j + 1] - end) <= 0.0) j++;
            i1 = j;
            c->turns = k;
        }
    }
    c->turn_x0 = c->n ? c->x[i0] : 0.0;
    c->turn_x1 = c->n ? c->x[i1] : 0.0;
    for (int s = 0; s < c->nseries; s++)
        if (c->s[s].shaded)
            amph_chart_signed_areas(c->x, c->s[s].y, i0, i1, &c->s[s].impulse_fwd, &c->s[s].impulse_back);
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* v (SI, in unit) as a reader would write it: lengths under 10 cm in mm,
   masses under 100 g in g, times under 0.1 s in ms; "4 mm", "0.7 g". */
static void with_unit(char *buf, size_t n, double v, const char *unit) {
    static const struct {
        const char *si, *small;
        double below, factor;
    } k[] = {{"m", "mm", 0.1, 1e3}, {"kg", "g", 0.1, 1e3}, {"s", "ms", 0.1, 1e3}, {"N", "mN", 0.1, 1e3}};
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++)
        if (!strcmp(unit, k[i].si) && v != 0.0 && fabs(v) < k[i].below) {
            snprintf(buf, n, "%.4g %s", v * k[i].factor, k[i].small);
            return;
        }
    if (unit[0] && strcmp(unit, "-") != 0)
        snprintf(buf, n, "%.4g %s", v, unit);
    else
        snprintf(buf, n, "%.4g", v);
}

/* "NAME = VALUE" for the value v of column `name` (its unit `unit`): a
   parameter's choice by its name, a number with its unit. */
void amph_chart_value_label(char *buf, size_t n, const char *name, const char *unit, double v) {
    const amph_param *p = amph_param_find(name);
    char val[64];
    if (p && p->kind == AMPH_ENUM && v == floor(v) && v >= p->min && v <= p->max)
        amph_param_format_number(p, v, val, sizeof val);
    else
        with_unit(val, sizeof val, v, p ? p->unit : unit);
    snprintf(buf, n, "%s = %s", name, val);
}

#define MAX_BY 3

/* Splits the ny series of c (rows x[i]; g[i * nby + b] the value of the
   b-th `by` column) into one series per group and y column, against the
   distinct x values, sorted. A series equal to an earlier one in every
   point (a parameter that changes nothing for that group) is left out and
   named in the earlier one's label. With mean, the rows of a group that
   share an x are averaged (NaN left out), and the label says over how many
   (`over`: the column they differ in); otherwise the last of them counts. */
static int regroup(amph_chart *c, int ny, const double *g, int nby, char byname[][64], char byunit[][64],
                   const char *over, amph_err *err) {
    size_t first[AMPH_CHART_MAX_SERIES]; /* a row of each group */
    int ng = 0;
    for (size_t i = 0; i < c->n; i++) {
        int k = 0;
        while (k < ng && memcmp(&g[first[k] * (size_t)nby], &g[i * (size_t)nby], (size_t)nby * sizeof *g) != 0) k++;
        if (k < ng) continue;
        if (ng * ny >= AMPH_CHART_MAX_SERIES)
            return amph_errf(err, "by: more than %d series (%d groups times %d columns)", AMPH_CHART_MAX_SERIES,
                             ng + 1, ny);
        first[ng++] = i;
    }
    double *xs = malloc(c->n * sizeof *xs);
    size_t *cnt = over ? malloc(c->n * sizeof *cnt) : NULL, runs = 0;
    if (!xs || (over && !cnt)) {
        free(xs);
        free(cnt);
        return amph_errf(err, "chart: out of memory");
    }
    memcpy(xs, c->x, c->n * sizeof *xs);
    qsort(xs, c->n, sizeof *xs, cmp_double);
    size_t nx = 0;
    for (size_t i = 0; i < c->n; i++)
        if (nx == 0 || xs[i] != xs[nx - 1]) xs[nx++] = xs[i];
    amph_chart_series s[AMPH_CHART_MAX_SERIES];
    memset(s, 0, sizeof s);
    int ns = 0, ok = 1;
    int group_of[AMPH_CHART_MAX_SERIES], col_of[AMPH_CHART_MAX_SERIES];
    unsigned any[AMPH_CHART_MAX_SERIES]; /* by columns whose value does not matter to the series */
    for (int k = 0; k < ng && ok; k++)
        for (int j = 0; j < ny && ok; j++) {
            amph_chart_series *o = &s[ns];
            snprintf(o->unit, sizeof o->unit, "%s", c->s[j].unit);
            if (!(o->y = malloc(nx * sizeof *o->y)) || (over && !(o->se = malloc(nx * sizeof *o->se)))) {
                ok = 0;
                break;
            }
            for (size_t i = 0; i < nx; i++) o->y[i] = over ? 0.0 : NAN;
            for (size_t i = 0; i < nx && over; i++) cnt[i] = 0, o->se[i] = 0.0;
            for (size_t i = 0; i < c->n; i++) {
                if (memcmp(&g[first[k] * (size_t)nby], &g[i * (size_t)nby], (size_t)nby * sizeof *g) != 0) continue;
                const size_t at = (size_t)((const double *)bsearch(&c->x[i], xs, nx, sizeof *xs, cmp_double) - xs);
                if (!over) {
                    o->y[at] = c->s[j].y[i];
                } else if (!isnan(c->s[j].y[i])) {
                    o->y[at] += c->s[j].y[i];
                    cnt[at]++;
                }
            }
            for (size_t i = 0; i < nx && over; i++) {
                o->y[i] = cnt[i] ? o->y[i] / (double)cnt[i] : NAN;
                if (cnt[i] > runs) runs = cnt[i];
            }
            /* the standard error of each mean, from the spread about it */
            for (size_t i = 0; i < c->n && over; i++) {
                if (memcmp(&g[first[k] * (size_t)nby], &g[i * (size_t)nby], (size_t)nby * sizeof *g) != 0) continue;
                if (isnan(c->s[j].y[i])) continue;
                const size_t at = (size_t)((const double *)bsearch(&c->x[i], xs, nx, sizeof *xs, cmp_double) - xs);
                const double d = c->s[j].y[i] - o->y[at];
                o->se[at] += d * d;
            }
            for (size_t i = 0; i < nx && over; i++)
                o->se[i] = cnt[i] >= 2 ? sqrt(o->se[i] / (double)(cnt[i] - 1) / (double)cnt[i]) : NAN;
            int same = -1;
            for (int e = 0; e < ns && same < 0; e++)
                if (col_of[e] == j && !memcmp(s[e].y, o->y, nx * sizeof *o->y)) same = e;
            if (same >= 0) {
                /* the columns where the two groups differ do not matter to it */
                for (int b = 0; b < nby; b++)
                    if (g[first[group_of[same]] * (size_t)nby + (size_t)b] != g[first[k] * (size_t)nby + (size_t)b])
                        any[same] |= 1u << b;
                free(o->y);
                free(o->se);
                o->y = o->se = NULL;
                continue;
            }
            group_of[ns] = k, col_of[ns] = j, any[ns] = 0;
            ns++;
        }
    /* labels: the group's values, "(any NAME)" for a column that does not matter */
    for (int e = 0; e < ns; e++) {
        char label[128] = "";
        size_t len = 0;
        for (int b = 0; b < nby && len < sizeof label - 1; b++) {
            char v[96];
            if (any[e] & (1u << b)) {
                snprintf(v, sizeof v, "any %s", byname[b]);
            } else {
                amph_chart_value_label(v, sizeof v, byname[b], byunit[b], g[first[group_of[e]] * (size_t)nby + (size_t)b]);
            }
            len += (size_t)snprintf(label + len, sizeof label - len, "%s%s", b ? ", " : "", v);
        }
        if (nby == 0)
            snprintf(s[e].name, sizeof s[e].name, "%s", c->s[col_of[e]].name);
        else if (ny == 1)
            snprintf(s[e].name, sizeof s[e].name, "%s", label);
        else
            snprintf(s[e].name, sizeof s[e].name, "%.30s, %.100s", c->s[col_of[e]].name, label);
        if (over) {
            const size_t at = strlen(s[e].name);
            snprintf(s[e].name + at, sizeof s[e].name - at, "%smean \u00b1 s.e. of %zu %s", at ? ", " : "", runs, over);
        }
    }
    if (ny == 1) snprintf(c->yname, sizeof c->yname, "%.63s", c->s[0].name);
    free(cnt);
    for (int j = 0; j < c->nseries; j++) free(c->s[j].y), free(c->s[j].se);
    memcpy(c->s, s, sizeof s);
    c->nseries = ns;
    free(c->x);
    c->x = xs;
    c->n = nx;
    if (!ok) return amph_errf(err, "chart: out of memory");
    return 0;
}

int amph_chart_from_csv(amph_chart *out, const char *path, const char *x, const char *const *ys, int ny,
                        double from, double to, amph_err *err) {
    return amph_chart_from_csv_by(out, path, x, ys, ny, NULL, from, to, err);
}

int amph_chart_from_csv_by(amph_chart *out, const char *path, const char *x, const char *const *ys, int ny,
                           const char *by, double from, double to, amph_err *err) {
    return amph_chart_from_csv_over(out, path, x, ys, ny, by, NULL, from, to, err);
}

int amph_chart_from_csv_over(amph_chart *out, const char *path, const char *x, const char *const *ys, int ny,
                             const char *by, const char *over, double from, double to, amph_err *err) {
    memset(out, 0, sizeof *out);
    if (ny < 1 || ny > AMPH_CHART_MAX_SERIES)
        return amph_errf(err, "a chart takes 1 to %d columns to plot, got %d", AMPH_CHART_MAX_SERIES, ny);
    amph_csv csv;
    if (amph_csv_read(path, &csv, err) != 0) return -1;
    int rc = -1;
    size_t cap = 0;
    double *theta = NULL;
    int kx = amph_csv_column(&csv, x, err);
    if (kx < 0) goto done;
    int ky[AMPH_CHART_MAX_SERIES];
    for (int i = 0; i < ny; i++)
        if ((ky[i] = amph_csv_column(&csv, ys[i], err)) < 0) goto done;
    int kth = -1, kby[MAX_BY], nby = 0;
    for (int k = 0; k < csv.ncols; k++) {
        char n[64], u[32];
        amph_csv_split_name(csv.names[k], n, sizeof n, u, sizeof u);
        if (!strcmp(n, "rotor_angle")) kth = k;
    }
    if (by) {
        /* by A or by A,B: the columns that split the rows */
        char list[256];
        snprintf(list, sizeof list, "%s", by);
        for (char *save = NULL, *w = strtok_r(list, ",", &save); w; w = strtok_r(NULL, ",", &save)) {
            if (nby == MAX_BY) {
                amph_errf(err, "by: at most %d columns", MAX_BY);
                goto done;
            }
            if ((kby[nby++] = amph_csv_column(&csv, w, err)) < 0) goto done;
        }
        kth = -1; /* no shading when split */
    }
    if (over) {
        /* the column the averaged rows differ in: it must be there */
        if (amph_csv_column(&csv, over, err) < 0) goto done;
        kth = -1;
    }
    amph_csv_split_name(csv.names[kx], out->xname, sizeof out->xname, out->xunit, sizeof out->xunit);
    out->nseries = ny;
    for (int i = 0; i < ny; i++) {
        amph_csv_split_name(csv.names[ky[i]], out->s[i].name, sizeof out->s[i].name, out->s[i].unit,
                            sizeof out->s[i].unit);
        size_t nl = strlen(out->s[i].name);
        out->s[i].shaded = !by && !strcmp(out->xname, "t") && !strcmp(out->s[i].unit, "N") && nl > 3 &&
                           !strcmp(out->s[i].name + nl - 3, ".fx");
    }
    for (size_t r = 0; r < csv.nrows; r++) {
        /* only the columns drawn must be numbers (a sweep's status is a word) */
        double vx, vy[AMPH_CHART_MAX_SERIES], vth = NAN, vby[MAX_BY];
        if (amph_csv_number(&csv, r, kx, &vx, err) != 0) goto done;
        if (!(vx >= from && vx <= to)) continue;
        for (int i = 0; i < ny; i++)
            if (amph_csv_number(&csv, r, ky[i], &vy[i], err) != 0) goto done;
        if (kth >= 0 && amph_csv_number(&csv, r, kth, &vth, err) != 0) goto done;
        for (int b = 0; b < nby; b++)
            if (amph_csv_number(&csv, r, kby[b], &vby[b], err) != 0) goto done;
        if (out->n == cap) {
            cap = cap ? 2 * cap : 1024;
            int bad = 0;
            double *p = realloc(out->x, cap * sizeof *p);
            if (p) out->x = p; else bad = 1;
            for (int i = 0; i < ny && !bad; i++) {
                p = realloc(out->s[i].y, cap * sizeof *p);
                if (p) out->s[i].y = p; else bad = 1;
            }
            if (!bad && (kth >= 0 || nby > 0 || over)) {
                p = realloc(theta, cap * (size_t)(nby > 0 ? nby : 1) * sizeof *p);
                if (p) theta = p; else bad = 1;
            }
            if (bad) {
                amph_errf(err, "chart: out of memory for %zu rows", cap);
                goto done;
            }
        }
        out->x[out->n] = vx;
        for (int i = 0; i < ny; i++) out->s[i].y[out->n] = vy[i];
        if (kth >= 0) theta[out->n] = vth;
        for (int b = 0; b < nby; b++) theta[out->n * (size_t)nby + (size_t)b] = vby[b];
        out->n++;
    }
    if (out->n < 2) {
        amph_errf(err, "%s: fewer than two rows with %s in [%g, %g]", path, x, from, to);
        goto done;
    }
    if (nby > 0) {
        char byname[MAX_BY][64], byunit[MAX_BY][64];
        for (int b = 0; b < nby; b++)
            amph_csv_split_name(csv.names[kby[b]], byname[b], sizeof byname[b], byunit[b], sizeof byunit[b]);
        if (regroup(out, ny, theta, nby, byname, byunit, over, err) != 0) goto done;
        impulses(out, NULL);
    } else if (over) {
        if (regroup(out, ny, theta, 0, NULL, NULL, over, err) != 0) goto done;
        impulses(out, NULL);
    } else {
        impulses(out, theta);
    }
    rc = 0;
done:
    if (rc != 0) amph_chart_free(out);
    free(theta);
    amph_csv_free(&csv);
    return rc;
}
