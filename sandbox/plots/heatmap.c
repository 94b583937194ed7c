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

int amph_heatmap_from_csv(amph_heatmap *out, const char *path, const char *x, const char *y, const char *z,
                          int mode, const char *by, amph_err *err) {
    memset(out, 0, sizeof *out);
    out->mode = mode;
    amph_csv csv;
    if (amph_csv_read(path, &csv, err) != 0) return -1;
    int rc = -1;
    int kx = amph_csv_column(&csv, x, err), ky = kx < 0 ? -1 : amph_csv_column(&csv, y, err);
    int kz = ky < 0 ? -1 : amph_csv_column(&csv, z, err);
    int kby[MAX_BY], nby = 0;
    char keys[AMPH_HEATMAP_MAX_PANELS][256];
    if (kz < 0) goto done;
    if (by) {
        char buf[256];
        snprintf(buf, sizeof buf, "%s", by);
        for (char *save = NULL, *w = strtok_r(buf, ",", &save); w; w = strtok_r(NULL, ",", &save)) {
            if (nby == MAX_BY) {
                amph_errf(err, "by: %d columns at most", MAX_BY);
                goto done;
            }
            if ((kby[nby++] = amph_csv_column(&csv, w, err)) < 0) goto done;
        }
    }
    if (csv.nrows == 0) {
        amph_errf(err, "%s: no rows", path);
        goto done;
    }
    amph_csv_split_name(csv.names[kx], out->xname, sizeof out->xname, out->xunit, sizeof out->xunit);
    amph_csv_split_name(csv.names[ky], out->yname, sizeof out->yname, out->yunit, sizeof out->yunit);
    amph_csv_split_name(csv.names[kz], out->zname, sizeof out->zname, out->zunit, sizeof out->zunit);
    /* the axes' values, and the panels by the text of their cells */
    for (size_t r = 0; r < csv.nrows; r++) {
        double vx, vy;
        if (amph_csv_number(&csv, r, kx, &vx, err) != 0 || amph_csv_number(&csv, r, ky, &vy, err) != 0) goto done;
        if (axis_slot(out->x, &out->nx, vx) < 0 || axis_slot(out->y, &out->ny, vy) < 0) {
            amph_errf(err, "%s: more than %d values along %s or %s", path, AMPH_HEATMAP_MAX_AXIS, x, y);
            goto done;
        }
        char key[256] = "";
        for (int b = 0; b < nby; b++)
            snprintf(key + strlen(key), sizeof key - strlen(key), "%s\x1f", amph_csv_cell(&csv, r, kby[b]));
        int p = 0;
        while (p < out->npanels && strcmp(keys[p], key)) p++;
        if (p < out->npanels) continue;
        if (p == AMPH_HEATMAP_MAX_PANELS) {
            amph_errf(err, "by: more than %d panels", AMPH_HEATMAP_MAX_PANELS);
            goto done;
        }
        snprintf(keys[p], sizeof keys[p], "%s", key);
        /* its name: each by column's value as the console names it */
        amph_heatmap_panel *pn = &out->p[p];
        for (int b = 0; b < nby; b++) {
            char name[64], unit[32], one[192];
            amph_csv_split_name(csv.names[kby[b]], name, sizeof name, unit, sizeof unit);
            const char *cell = amph_csv_cell(&csv, r, kby[b]);
            char *end;
            const double v = strtod(cell, &end);
            if (end != cell && !*end) amph_chart_value_label(one, sizeof one, name, unit, v);
            else snprintf(one, sizeof one, "%s = %.100s", name, cell);
            snprintf(pn->name + strlen(pn->name), sizeof pn->name - strlen(pn->name), "%s%s", b ? ", " : "", one);
        }
        out->npanels++;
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
    for (size_t r = 0; r < csv.nrows; r++) {
        double vx, vy, vz;
        if (amph_csv_number(&csv, r, kx, &vx, err) != 0 || amph_csv_number(&csv, r, ky, &vy, err) != 0 ||
            amph_csv_number(&csv, r, kz, &vz, err) != 0)
            goto done;
        char key[256] = "";
        for (int b = 0; b < nby; b++)
            snprintf(key + strlen(key), sizeof key - strlen(key), "%s\x1f", amph_csv_cell(&csv, r, kby[b]));
        int p = 0;
        while (strcmp(keys[p], key)) p++;
        const size_t c = (size_t)find_slot(out->y, out->ny, vy) * (size_t)out->nx + (size_t)find_slot(out->x, out->nx, vx);
        amph_heatmap_panel *pn = &out->p[p];
        pn->runs[c]++;
        if (isfinite(vz)) pn->hits[c]++, pn->z[c] += vz;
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
    amph_csv_free(&csv);
    if (rc != 0) amph_heatmap_free(out);
    return rc;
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
