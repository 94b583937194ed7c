// SPDX-License-Identifier: MIT
// amphibox — a heat map's data from a grid sweep's CSV (heatmap.h).
#include "heatmap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chart.h"
#include "csv.h"

#define MAX_BY 3

/* Index of v in the sorted distinct values xs[0..*n), added when new. -1:
   the axis is full. */
static int axis_slot(double *xs, int *n, double v) {
    int k = 0;
    while (k < *n && xs[k] < v) k++;
    if (k < *n && xs[k] == v) return k;
    if (*n == AMPH_HEATMAP_MAX_AXIS) return -1;
    memmove(xs + k + 1, xs + k, (size_t)(*n - k) * sizeof *xs);
    xs[k] = v;
    (*n)++;
    return k;
}

static int find_slot(const double *xs, int n, double v) {
    for (int k = 0; k < n; k++)
        if (xs[k] == v) return k;
    return -1;
}

#define MAX_FILES AMPH_HEATMAP_MAX_PANELS

/* One file's columns. */
typedef struct source {
    amph_csv csv;
    int kx, ky, kz, kby[MAX_BY], nby;
} source;

/* The text key of row r's by cells, and its panel (-1: none yet). */
static void row_key(const source *f, size_t r, char *key, size_t cap) {
    key[0] = '\0';
    for (int b = 0; b < f->nby; b++)
        snprintf(key + strlen(key), cap - strlen(key), "%s\x1f", amph_csv_cell(&f->csv, r, f->kby[b]));
}

int amph_heatmap_from_csv(amph_heatmap *out, const char *paths, const char *x, const char *y, const char *z,
                          int mode, const char *by, amph_err *err) {
    memset(out, 0, sizeof *out);
    out->mode = mode;
    static _Thread_local source f[MAX_FILES];
    int nf = 0, rc = -1;
    char keys[AMPH_HEATMAP_MAX_PANELS][256];
    int panel_file[AMPH_HEATMAP_MAX_PANELS];
    char list[4096];
    snprintf(list, sizeof list, "%s", paths);
    for (char *save = NULL, *path = strtok_r(list, ",", &save); path; path = strtok_r(NULL, ",", &save)) {
        if (nf == MAX_FILES) {
            amph_errf(err, "map: %d files at most", MAX_FILES);
            goto done;
        }
        source *s = &f[nf];
        memset(s, 0, sizeof *s);
        if (amph_csv_read(path, &s->csv, err) != 0) goto done;
        nf++;
        if ((s->kx = amph_csv_column(&s->csv, x, err)) < 0 || (s->ky = amph_csv_column(&s->csv, y, err)) < 0 ||
            (s->kz = amph_csv_column(&s->csv, z, err)) < 0)
            goto done;
        if (by) {
            char buf[256];
            snprintf(buf, sizeof buf, "%s", by);
            int named = 0;
            for (char *sv = NULL, *w = strtok_r(buf, ",", &sv); w; w = strtok_r(NULL, ",", &sv)) {
                if (named++ == MAX_BY) {
                    amph_errf(err, "by: %d columns at most", MAX_BY);
                    goto done;
                }
                /* of several files, one may lack a by column: it is then one panel there */
                const int k = amph_csv_column(&s->csv, w, nf > 1 || strchr(paths, ',') ? NULL : err);
                if (k >= 0) s->kby[s->nby++] = k;
                else if (!strchr(paths, ',')) goto done;
            }
            if (s->nby == 0 && named > 0 && !strchr(paths, ',')) goto done;
        }
        if (s->csv.nrows == 0) {
            amph_errf(err, "%s: no rows", path);
            goto done;
        }
    }
    if (nf == 0) {
        amph_errf(err, "map: no file");
        goto done;
    }
    if (by) { /* a by column no file has is a mistake, not a panel */
        int any = 0;
        for (int i = 0; i < nf; i++) any |= f[i].nby > 0;
        if (!any) {
            amph_errf(err, "by: no file has the column '%s'", by);
            goto done;
        }
    }
    amph_csv_split_name(f[0].csv.names[f[0].kx], out->xname, sizeof out->xname, out->xunit, sizeof out->xunit);
    amph_csv_split_name(f[0].csv.names[f[0].ky], out->yname, sizeof out->yname, out->yunit, sizeof out->yunit);
    amph_csv_split_name(f[0].csv.names[f[0].kz], out->zname, sizeof out->zname, out->zunit, sizeof out->zunit);
    /* the axes' values, and the panels: each file's, by the text of its by
       cells */
    for (int fi = 0; fi < nf; fi++) {
        const source *s = &f[fi];
        for (size_t r = 0; r < s->csv.nrows; r++) {
            double vx, vy;
            if (amph_csv_number(&s->csv, r, s->kx, &vx, err) != 0 || amph_csv_number(&s->csv, r, s->ky, &vy, err) != 0)
                goto done;
            if (axis_slot(out->x, &out->nx, vx) < 0 || axis_slot(out->y, &out->ny, vy) < 0) {
                amph_errf(err, "%s: more than %d values along %s or %s", s->csv.path, AMPH_HEATMAP_MAX_AXIS, x, y);
                goto done;
            }
            char key[256];
            row_key(s, r, key, sizeof key);
            int p = 0;
            while (p < out->npanels && (panel_file[p] != fi || strcmp(keys[p], key))) p++;
            if (p < out->npanels) continue;
            if (p == AMPH_HEATMAP_MAX_PANELS) {
                amph_errf(err, "map: more than %d panels", AMPH_HEATMAP_MAX_PANELS);
                goto done;
            }
            snprintf(keys[p], sizeof keys[p], "%s", key);
            panel_file[p] = fi;
            /* its name: each by column's value as the console names it; a
               file's name where it has none */
            amph_heatmap_panel *pn = &out->p[p];
            for (int b = 0; b < s->nby; b++) {
                char name[64], unit[32], one[192];
                amph_csv_split_name(s->csv.names[s->kby[b]], name, sizeof name, unit, sizeof unit);
                const char *cell = amph_csv_cell(&s->csv, r, s->kby[b]);
                char *end;
                const double v = strtod(cell, &end);
                if (end != cell && !*end) amph_chart_value_label(one, sizeof one, name, unit, v);
                else snprintf(one, sizeof one, "%s = %.100s", name, cell);
                snprintf(pn->name + strlen(pn->name), sizeof pn->name - strlen(pn->name), "%s%s", b ? ", " : "", one);
            }
            if (nf > 1 && s->nby == 0) {
                const char *base = strrchr(s->csv.path, '/');
                snprintf(pn->name, sizeof pn->name, "%.180s", base ? base + 1 : s->csv.path);
            }
            out->npanels++;
        }
    }
    const size_t cells = (size_t)out->nx * (size_t)out->ny;
    for (int p = 0; p < out->npanels; p++) {
        amph_heatmap_panel *pn = &out->p[p];
        pn->z = calloc(cells, sizeof *pn->z);
        pn->runs = calloc(cells, sizeof *pn->runs);
        pn->hits = calloc(cells, sizeof *pn->hits);
        if (!pn->z || !pn->runs || !pn->hits) {
            amph_errf(err, "map: out of memory");
            goto done;
        }
    }
    for (int fi = 0; fi < nf; fi++) {
        const source *s = &f[fi];
        for (size_t r = 0; r < s->csv.nrows; r++) {
            double vx, vy, vz;
            if (amph_csv_number(&s->csv, r, s->kx, &vx, err) != 0 || amph_csv_number(&s->csv, r, s->ky, &vy, err) != 0 ||
                amph_csv_number(&s->csv, r, s->kz, &vz, err) != 0)
                goto done;
            char key[256];
            row_key(s, r, key, sizeof key);
            int p = 0;
            while (panel_file[p] != fi || strcmp(keys[p], key)) p++;
            const size_t c =
                (size_t)find_slot(out->y, out->ny, vy) * (size_t)out->nx + (size_t)find_slot(out->x, out->nx, vx);
            amph_heatmap_panel *pn = &out->p[p];
            pn->runs[c]++;
            if (isfinite(vz)) pn->hits[c]++, pn->z[c] += vz;
        }
    }
    for (int p = 0; p < out->npanels; p++)
        for (size_t c = 0; c < cells; c++) {
            amph_heatmap_panel *pn = &out->p[p];
            if (pn->runs[c] == 0) pn->z[c] = NAN;
            else if (mode == AMPH_HEATMAP_FINITE) pn->z[c] = (double)pn->hits[c] / (double)pn->runs[c];
            else pn->z[c] = pn->hits[c] ? pn->z[c] / (double)pn->hits[c] : NAN;
        }
    rc = 0;
done:
    for (int i = 0; i < nf; i++) amph_csv_free(&f[i].csv);
    if (rc != 0) amph_heatmap_free(out);
    return rc;
}

int amph_heatmap_name_panels(amph_heatmap *h, const char *names, amph_err *err) {
    char buf[2048];
    snprintf(buf, sizeof buf, "%s", names);
    int p = 0;
    for (char *save = NULL, *w = strtok_r(buf, "|", &save); w; w = strtok_r(NULL, "|", &save), p++)
        if (p < h->npanels) snprintf(h->p[p].name, sizeof h->p[p].name, "%s", w);
    if (p != h->npanels) return amph_errf(err, "names: %d names for %d panels", p, h->npanels);
    return 0;
}

void amph_heatmap_free(amph_heatmap *h) {
    for (int p = 0; p < AMPH_HEATMAP_MAX_PANELS; p++) {
        free(h->p[p].z);
        free(h->p[p].runs);
        free(h->p[p].hits);
        h->p[p].z = NULL, h->p[p].runs = h->p[p].hits = NULL;
    }
    h->npanels = 0;
}
