// SPDX-License-Identifier: MIT
// amphibox — chart data from a CSV (chart.h).
#include "chart.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_COLS 256
#define MAX_LINE (1 << 16)

typedef struct column {
    char name[64], unit[32];
} column;

/* Splits a header cell "name[unit]" (unit optional). */
static void split_cell(const char *cell, column *c) {
    const char *br = strchr(cell, '[');
    size_t n = br ? (size_t)(br - cell) : strlen(cell);
    snprintf(c->name, sizeof c->name, "%.*s", (int)n, cell);
    c->unit[0] = '\0';
    if (br) {
        const char *end = strchr(br, ']');
        size_t u = end ? (size_t)(end - br - 1) : strlen(br + 1);
        snprintf(c->unit, sizeof c->unit, "%.*s", (int)u, br + 1);
    }
}

/* The column a user's name means: "name" or "name[unit]". */
static int find_column(const column *cols, int ncol, const char *want, const char *path, amph_err *err) {
    column w;
    split_cell(want, &w);
    int found = -1;
    for (int k = 0; k < ncol; k++) {
        if (strcmp(cols[k].name, w.name) != 0) continue;
        if (strchr(want, '[') && strcmp(cols[k].unit, w.unit) != 0) continue;
        if (found >= 0)
            return amph_errf(err, "%s: '%s' matches %s[%s] and %s[%s]: name one with its unit", path, want,
                             cols[found].name, cols[found].unit, cols[k].name, cols[k].unit);
        found = k;
    }
    if (found < 0) {
        char list[512] = "";
        size_t len = 0;
        for (int k = 0; k < ncol && len + 80 < sizeof list; k++)
            len += (size_t)snprintf(list + len, sizeof list - len, "%s%s", k ? ", " : "", cols[k].name);
        return amph_errf(err, "%s: no column '%s' (it has %s%s)", path, want, list, len + 80 >= sizeof list ? ", ..." : "");
    }
    return found;
}

void amph_chart_free(amph_chart *c) {
    free(c->x);
    for (int i = 0; i < c->nseries; i++) free(c->s[i].y);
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

int amph_chart_from_csv(amph_chart *out, const char *path, const char *x, const char *const *ys, int ny,
                        double from, double to, amph_err *err) {
    memset(out, 0, sizeof *out);
    if (ny < 1 || ny > AMPH_CHART_MAX_SERIES)
        return amph_errf(err, "a chart takes 1 to %d columns to plot, got %d", AMPH_CHART_MAX_SERIES, ny);
    FILE *f = fopen(path, "r");
    if (!f) return amph_errf(err, "cannot read '%s': %s", path, strerror(errno));
    char *line = malloc(MAX_LINE);
    column *cols = calloc(MAX_COLS, sizeof *cols);
    int rc = -1, ncol = 0, lineno = 1;
    size_t cap = 0;
    double *theta = NULL;
    if (!line || !cols) {
        amph_errf(err, "chart: out of memory");
        goto done;
    }
    /* the header (lines starting with # before it are comments) */
    do {
        if (!fgets(line, MAX_LINE, f)) {
            amph_errf(err, "%s: empty, no header line", path);
            goto done;
        }
    } while (line[0] == '#' && ++lineno);
    for (char *save = NULL, *cell = strtok_r(line, ",\r\n", &save); cell; cell = strtok_r(NULL, ",\r\n", &save)) {
        if (ncol == MAX_COLS) {
            amph_errf(err, "%s:%d: more than %d columns", path, lineno, MAX_COLS);
            goto done;
        }
        split_cell(cell, &cols[ncol++]);
    }
    int kx = find_column(cols, ncol, x, path, err);
    if (kx < 0) goto done;
    int ky[AMPH_CHART_MAX_SERIES];
    for (int i = 0; i < ny; i++)
        if ((ky[i] = find_column(cols, ncol, ys[i], path, err)) < 0) goto done;
    int kth = -1;
    for (int k = 0; k < ncol; k++)
        if (!strcmp(cols[k].name, "rotor_angle")) kth = k;
    snprintf(out->xname, sizeof out->xname, "%s", cols[kx].name);
    snprintf(out->xunit, sizeof out->xunit, "%s", cols[kx].unit);
    out->nseries = ny;
    for (int i = 0; i < ny; i++) {
        snprintf(out->s[i].name, sizeof out->s[i].name, "%s", cols[ky[i]].name);
        snprintf(out->s[i].unit, sizeof out->s[i].unit, "%s", cols[ky[i]].unit);
        size_t nl = strlen(cols[ky[i]].name);
        out->s[i].shaded = !strcmp(cols[kx].name, "t") && !strcmp(cols[ky[i]].unit, "N") && nl > 3 &&
                           !strcmp(cols[ky[i]].name + nl - 3, ".fx");
    }
    double *row = malloc((size_t)ncol * sizeof *row);
    if (!row) {
        amph_errf(err, "chart: out of memory");
        goto done;
    }
    while (fgets(line, MAX_LINE, f)) {
        lineno++;
        if (line[0] == '#' || line[0] == '\n') continue;
        char *s = line;
        for (int k = 0; k < ncol; k++) {
            char *end;
            row[k] = strtod(s, &end);
            int bad = end == s || (*end != ',' && *end != '\n' && *end != '\r' && *end != '\0');
            /* only the columns drawn must be numbers (a sweep's status is a word) */
            int needed = k == kx || k == kth;
            for (int j = 0; j < ny && !needed; j++) needed = k == ky[j];
            if (bad && needed) {
                amph_errf(err, "%s:%d: column %d (%s) is not a number", path, lineno, k + 1, cols[k].name);
                free(row);
                goto done;
            }
            if (bad) {
                row[k] = NAN;
                end = s + strcspn(s, ",\n\r");
            }
            s = *end == ',' ? end + 1 : end;
        }
        if (!(row[kx] >= from && row[kx] <= to)) continue;
        if (out->n == cap) {
            cap = cap ? 2 * cap : 1024;
            int bad = 0;
            double *p = realloc(out->x, cap * sizeof *p);
            if (p) out->x = p; else bad = 1;
            for (int i = 0; i < ny && !bad; i++) {
                p = realloc(out->s[i].y, cap * sizeof *p);
                if (p) out->s[i].y = p; else bad = 1;
            }
            if (!bad && kth >= 0) {
                p = realloc(theta, cap * sizeof *p);
                if (p) theta = p; else bad = 1;
            }
            if (bad) {
                amph_errf(err, "chart: out of memory for %zu rows", cap);
                free(row);
                goto done;
            }
        }
        out->x[out->n] = row[kx];
        for (int i = 0; i < ny; i++) out->s[i].y[out->n] = row[ky[i]];
        if (kth >= 0) theta[out->n] = row[kth];
        out->n++;
    }
    free(row);
    if (out->n < 2) {
        amph_errf(err, "%s: fewer than two rows with %s in [%g, %g]", path, x, from, to);
        goto done;
    }
    impulses(out, theta);
    rc = 0;
done:
    if (rc != 0) amph_chart_free(out);
    free(theta);
    free(line);
    free(cols);
    fclose(f);
    return rc;
}
