// SPDX-License-Identifier: MIT
// amphibox — charts drawn with PLplot (chart_plplot.h).
#include "chart_plplot.h"

#include <errno.h>
#include <zlib.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "amph_spec.h"
#include "file_sink.h"

/* Series colours (cmap0 indices 2..): the renderer's front orange and hind
   purple first, then others that stay apart in print. */
static const int k_palette[][3] = {{230, 97, 1}, {94, 60, 153}, {0, 114, 178}, {0, 158, 115},
                                   {204, 121, 167}, {140, 86, 40}, {86, 180, 233}, {120, 120, 120}};

static void axis_label(char *out, size_t cap, const char *name, const char *unit) {
    if (unit[0]) snprintf(out, cap, "%.127s (%.39s)", name, unit);
    else snprintf(out, cap, "%.127s", name);
}

/* A quantity in N*s written with an SI prefix that suits it. */
static void impulse_text(char *out, size_t cap, double v) {
    double a = fabs(v);
    if (a >= 1.0 || a == 0.0) snprintf(out, cap, "%+.3g N\u00b7s", v);
    else if (a >= 1e-3) snprintf(out, cap, "%+.3g mN\u00b7s", v * 1e3);
    else snprintf(out, cap, "%+.3g \u00b5N\u00b7s", v * 1e6);
}

/* The factor a y axis is drawn in (1, 1e3 or 1e6) and its unit with the
   prefix ("mN"), for values up to amax: SI units that take a prefix only. */
static double y_prefix(const char *unit, double amax, char *shown, size_t cap) {
    static const char *const plain[] = {"", "-", "deg", "rad", "rad/s", "BL/s", "s"};
    for (size_t i = 0; i < sizeof plain / sizeof plain[0]; i++)
        if (!strcmp(unit, plain[i])) {
            snprintf(shown, cap, "%s", unit);
            return 1.0;
        }
    if (amax > 0.0 && amax < 1e-3) {
        snprintf(shown, cap, "\u00b5%s", unit);
        return 1e6;
    }
    if (amax > 0.0 && amax < 1.0) {
        snprintf(shown, cap, "m%s", unit);
        return 1e3;
    }
    snprintf(shown, cap, "%s", unit);
    return 1.0;
}

/* The colour (cmap0 index 2..9) of series s: a foot's channels in the
   renderer's colours (front orange, hind purple), the rest in turn, all
   eight apart. */
static int series_colour(const amph_chart *c, int s) {
    if (!strncmp(c->s[s].name, "front.", 6)) return 2;
    if (!strncmp(c->s[s].name, "hind.", 5)) return 3;
    int other = 0;
    for (int k = 0; k < s; k++) other += strncmp(c->s[k].name, "front.", 6) && strncmp(c->s[k].name, "hind.", 5);
    return 2 + (2 + other) % 8;
}

/* Shades the area between series y and zero, above in one tint and below in
   another: a polygon for each run of one sign, closed on the axis. */
static void shade(const double *x, const double *y, size_t n, int col) {
    double *px = malloc((2 * n + 4) * sizeof *px), *py = malloc((2 * n + 4) * sizeof *py);
    if (!px || !py) {
        free(px);
        free(py);
        return;
    }
    size_t i = 0;
    while (i + 1 < n) {
        int sign = y[i] > 0.0 ? 1 : y[i] < 0.0 ? -1 : 0;
        if (sign == 0 || !isfinite(y[i])) {
            i++;
            continue;
        }
        PLINT m = 0;
        px[m] = x[i], py[m] = 0.0, m++;
        size_t j = i;
        for (; j < n && isfinite(y[j]) && (sign > 0 ? y[j] > 0.0 : y[j] < 0.0); j++) px[m] = x[j], py[m] = y[j], m++;
        double xe = x[j - 1];
        if (j < n && isfinite(y[j])) { /* where the line meets zero */
            double u = y[j - 1] / (y[j - 1] - y[j]);
            xe = x[j - 1] + u * (x[j] - x[j - 1]);
        }
        px[m] = xe, py[m] = 0.0, m++;
        plcol0(sign > 0 ? col + 8 : col + 16);
        if (m >= 3) plfill(m, px, py);
        i = j;
    }
    free(px);
    free(py);
}

/* A line through the finite points, broken at NaN. */
static void line_with_gaps(const double *x, const double *y, size_t n) {
    size_t i = 0;
    while (i < n) {
        while (i < n && !isfinite(y[i])) i++;
        size_t j = i;
        while (j < n && isfinite(y[j])) j++;
        if (j - i >= 2) plline((PLINT)(j - i), x + i, y + i);
        else if (j - i == 1) plpoin(1, x + i, y + i, 1);
        i = j;
    }
}

/* The mean's standard error at each point: a bar from y - se to y + se. */
static void error_bars(const double *x, const double *y, const double *se, size_t n) {
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(y[i]) || !isfinite(se[i]) || !(se[i] > 0.0)) continue;
        PLFLT xi = x[i], lo = y[i] - se[i], hi = y[i] + se[i];
        plerry(1, &xi, &lo, &hi);
    }
}

/* Characters of the default size (plschr 1.0, a share of the height) that
   fit across the plot's width (the viewport spans 0.85 of the page). */
static double note_chars(int w, int h) { return 0.85 * w / (0.0201 * h); }

static size_t utf8_chars(const char *s) {
    size_t n = 0;
    for (; *s; s++) n += ((unsigned char)*s & 0xC0) != 0x80;
    return n;
}

/* The value of series s at x, between its points (NaN outside them). */
static double curve_at(const amph_chart *c, int s, double x) {
    for (size_t i = 0; i + 1 < c->n; i++)
        if (x >= c->x[i] && x <= c->x[i + 1] && c->x[i + 1] > c->x[i])
            return c->s[s].y[i] + (x - c->x[i]) / (c->x[i + 1] - c->x[i]) * (c->s[s].y[i + 1] - c->s[s].y[i]);
    return NAN;
}

/* Where marker line l's label goes: beside the line (to its left near the
   right edge), at the highest height from the top down where its box meets
   no curve and no label placed before it; the top when there is none.
   Text is about 0.0201 of the page's height a character across and 0.03
   tall; the plot spans 0.85 of the width and `plot_h` of the height. */
static void label_place(const amph_chart *c, int l, double xmin, double xmax, double ymin, double ymax, int w, int h,
                        double plot_h, double placed[][4], double *lx, double *ly, int *just_right) {
    const double xr = xmax - xmin, yr = ymax - ymin, x = c->line[l].x;
    const double char_x = 0.0201 * h / (0.85 * w) * xr, tall = 0.030 / plot_h * yr;
    const double width = (double)utf8_chars(c->line[l].label) * char_x * 0.9;
    /* first clear of every curve, label and marker line; then of curves and labels only */
    for (int pass = 0; pass < 4; pass++) {
        const int side = pass % 2, strict = pass < 2;
        /* first the side that keeps it inside, then the other */
        int left = x + 0.008 * xr + width > xmax;
        if (side) left = !left;
        if (left ? x - 0.008 * xr - width < xmin : x + 0.008 * xr + width > xmax) continue;
        const double x0 = left ? x - 0.008 * xr - width : x + 0.008 * xr, x1 = x0 + width;
        for (double y = ymax - 0.6 * tall; y > ymin + 0.6 * tall; y -= 0.25 * tall) {
            const double y0 = y - 0.6 * tall, y1 = y + 0.6 * tall;
            int clear = 1;
            for (int k = 0; k < l && clear; k++)
                clear = x1 < placed[k][0] || x0 > placed[k][1] || y1 < placed[k][2] || y0 > placed[k][3];
            for (int k = 0; k < c->nlines && clear && strict; k++) /* nor across another marker line */
                clear = k == l || c->line[k].x < x0 || c->line[k].x > x1;
            for (int s = 0; s < c->nseries && clear; s++) {
                /* the curve across the box: at its ends and at every point within */
                const double a = curve_at(c, s, x0), b = curve_at(c, s, x1);
                clear = !(a >= y0 - 0.5 * tall && a <= y1 + 0.5 * tall) && !(b >= y0 - 0.5 * tall && b <= y1 + 0.5 * tall) &&
                        !((a < y0) != (b < y0) && isfinite(a) && isfinite(b));
                for (size_t i = 0; i < c->n && clear; i++)
                    if (c->x[i] >= x0 && c->x[i] <= x1 && isfinite(c->s[s].y[i]))
                        clear = c->s[s].y[i] < y0 - 0.5 * tall || c->s[s].y[i] > y1 + 0.5 * tall;
            }
            if (!clear) continue;
            *lx = left ? x - 0.008 * xr : x + 0.008 * xr;
            *ly = y;
            *just_right = left;
            placed[l][0] = x0, placed[l][1] = x1, placed[l][2] = y0, placed[l][3] = y1;
            return;
        }
    }
    /* nowhere clear: near the top, each a line lower than the last, as before */
    *just_right = x > xmax - 0.2 * xr;
    *lx = x + (*just_right ? -0.008 : 0.008) * xr;
    *ly = ymax - (0.05 + 0.07 * l) * yr;
    placed[l][0] = placed[l][1] = x, placed[l][2] = placed[l][3] = *ly;
}

static void draw(const amph_chart *c0, const char *device, const char *file, int w, int h) {
    /* the y values in the unit shown (a prefix for small SI values): a copy */
    amph_chart cc = *c0, *c = &cc;
    double amax = 0.0;
    for (int s = 0; s < c0->nseries; s++)
        for (size_t i = 0; i < c0->n; i++)
            if (isfinite(c0->s[s].y[i])) amax = fmax(amax, fabs(c0->s[s].y[i]));
    char yunit[40];
    const double scale = y_prefix(c0->s[0].unit, amax, yunit, sizeof yunit);
    for (int s = 0; s < c0->nseries; s++) {
        cc.s[s].y = malloc(c0->n * sizeof(double));
        cc.s[s].se = c0->s[s].se ? malloc(c0->n * sizeof(double)) : NULL;
        if (!cc.s[s].y || (c0->s[s].se && !cc.s[s].se)) return;
        for (size_t i = 0; i < c0->n; i++) cc.s[s].y[i] = scale * c0->s[s].y[i];
        for (size_t i = 0; i < c0->n && cc.s[s].se; i++) cc.s[s].se[i] = scale * c0->s[s].se[i];
    }
    plsdev(device);
    plsfnam(file);
    plspage(0.0, 0.0, w, h, 0, 0);
    /* cmap0: 1 text, 2..9 series, 10..17 their forward shading, 18..25 their
       backward shading, 30 grey marks */
    plscmap0n(32);
    plscolbg(255, 255, 255);
    plscol0(1, 40, 40, 40);
    plscol0(30, 150, 150, 150);
    for (int k = 0; k < 8; k++) {
        plscol0(2 + k, k_palette[k][0], k_palette[k][1], k_palette[k][2]);
        plscol0a(10 + k, k_palette[k][0], k_palette[k][1], k_palette[k][2], 0.40);
        plscol0a(18 + k, k_palette[k][0], k_palette[k][1], k_palette[k][2], 0.15);
    }
    plinit();
    pladv(0);
    /* text a fixed share of the picture's height: readable at 640x360 as at
       1280x720 */
    plschr(0.0, 1.0);
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    int shaded = 0;
    for (size_t i = 0; i < c->n; i++) {
        xmin = fmin(xmin, c->x[i]);
        xmax = fmax(xmax, c->x[i]);
        for (int s = 0; s < c->nseries; s++) {
            if (!isfinite(c->s[s].y[i])) continue;
            const double e = c->s[s].se && isfinite(c->s[s].se[i]) ? c->s[s].se[i] : 0.0;
            ymin = fmin(ymin, c->s[s].y[i] - e), ymax = fmax(ymax, c->s[s].y[i] + e);
        }
    }
    for (int s = 0; s < c->nseries; s++) shaded |= c->s[s].shaded;
    if (shaded) ymin = fmin(ymin, 0.0), ymax = fmax(ymax, 0.0);
    if (!(ymax > ymin)) ymin -= 1.0, ymax += 1.0;
    if (!(xmax > xmin)) xmin -= 1.0, xmax += 1.0;
    double pad = 0.06 * (ymax - ymin);
    ymin -= pad, ymax += pad;
    /* room above the plot for the title, and one line per impulse note */
    int notes = 0;
    for (int s = 0; s < c->nseries; s++) notes += c->s[s].shaded;
    /* a legend (one row above the plot) for the curves no note names */
    const int legend = c->nseries > notes && c->nseries > 1;
    /* as many curves a row as fit their names (about 72 characters), four at most */
    size_t longest = 1;
    for (int s = 0; s < c->nseries; s++) longest = strlen(c->s[s].name) > longest ? strlen(c->s[s].name) : longest;
    int lcols = (int)(72 / (longest + 6));
    lcols = lcols < 1 ? 1 : lcols > 4 ? 4 : lcols;
    if (lcols > c->nseries) lcols = c->nseries > 0 ? c->nseries : 1;
    const int lrows = (c->nseries + lcols - 1) / lcols;
    double top = 0.88 - 0.045 * notes - (legend ? 0.05 * lrows : 0.0);
    plvpor(0.11, 0.96, 0.14, top);
    plwind(xmin, xmax, ymin, ymax);
    for (int s = 0; s < c->nseries; s++)
        if (c->s[s].shaded) shade(c->x, c->s[s].y, c->n, series_colour(c, s));
    plcol0(30);
    pllsty(2);
    plwidth(1.0);
    if (shaded && ymin < 0.0 && ymax > 0.0) pljoin(xmin, 0.0, xmax, 0.0);
    double placed[AMPH_CHART_MAX_LINES][4]; /* the labels' boxes so far: x0, x1, y0, y1 */
    for (int l = 0; l < c->nlines; l++) {
        pljoin(c->line[l].x, ymin, c->line[l].x, ymax);
        /* its label beside it, where no curve and no other label is */
        double lx, ly;
        int just_right;
        label_place(c, l, xmin, xmax, ymin, ymax, w, h, top - 0.14, placed, &lx, &ly, &just_right);
        plptex(lx, ly, 1.0, 0.0, just_right ? 1.0 : 0.0, c->line[l].label);
    }
    pllsty(1);
    plcol0(1);
    plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
    char xl[192], yl[192]; /* name and unit */
    axis_label(xl, sizeof xl, c->xname, c->xunit);
    /* the y axis names what is drawn: one series, the chart's y name, or two series by theirs */
    char ynames[136];
    snprintf(ynames, sizeof ynames, "%.63s", c->nseries == 1 ? c->s[0].name : c->yname);
    if (!ynames[0] && c->nseries == 2) snprintf(ynames, sizeof ynames, "%.60s, %.60s", c->s[0].name, c->s[1].name);
    axis_label(yl, sizeof yl, ynames, yunit);
    pllab(xl, yl, "");
    plmtex("t", 2.0 + 1.6 * notes + (legend ? 1.6 * lrows : 0.0), 0.5, 0.5, c->title);
    int line_no = 0;
    for (int s = 0; s < c->nseries; s++) {
        if (!c->s[s].shaded) continue;
        char f[48], b[48], net[48], text[256];
        impulse_text(f, sizeof f, c->s[s].impulse_fwd);
        impulse_text(b, sizeof b, c->s[s].impulse_back);
        impulse_text(net, sizeof net, c->s[s].impulse_fwd + c->s[s].impulse_back);
        if (c->turns > 0)
            snprintf(text, sizeof text, "%s over %d whole turns: forward %s, backward %s, net %s", c->s[s].name,
                     c->turns, f, b, net);
        else
            snprintf(text, sizeof text, "%s: forward %s, backward %s, net %s", c->s[s].name, f, b, net);
        /* a note too long for the plot's width is written smaller, never past its edge */
        const double fit = note_chars(w, h) / (double)utf8_chars(text);
        plcol0(series_colour(c, s));
        if (fit < 1.0) plschr(0.0, fit);
        plmtex("t", 0.8 + 1.6 * (notes - 1 - line_no), 0.0, 0.0, text);
        if (fit < 1.0) plschr(0.0, 1.0);
        line_no++;
    }
    plwidth(2.0);
    for (int s = 0; s < c->nseries; s++) {
        plcol0(series_colour(c, s));
        line_with_gaps(c->x, c->s[s].y, c->n);
        if (c->s[s].se) error_bars(c->x, c->s[s].y, c->s[s].se, c->n);
    }
    if (legend) {
        PLINT opt[AMPH_CHART_MAX_SERIES], tcol[AMPH_CHART_MAX_SERIES], lcol[AMPH_CHART_MAX_SERIES],
            lsty[AMPH_CHART_MAX_SERIES];
        PLFLT lwid[AMPH_CHART_MAX_SERIES];
        const char *text[AMPH_CHART_MAX_SERIES];
        for (int s = 0; s < c->nseries; s++) {
            opt[s] = PL_LEGEND_LINE;
            tcol[s] = 1;
            lcol[s] = series_colour(c, s);
            lsty[s] = 1;
            lwid[s] = 2.0;
            text[s] = c->s[s].name;
        }
        PLFLT lw, lh;
        pllegend(&lw, &lh, PL_LEGEND_ROW_MAJOR, PL_POSITION_TOP | PL_POSITION_OUTSIDE, 0.0, 0.01, 0.05, 0, 1, 1,
                 lrows, lcols, c->nseries, opt, 0.8, 0.8, 1.0, 0.0, tcol,
                 text, NULL, NULL, NULL, NULL, lcol, lsty, lwid, NULL, NULL, NULL, NULL);
    }
    plend();
    for (int s = 0; s < c0->nseries; s++) free(cc.s[s].y), free(cc.s[s].se);
}

/* The provenance chunk or comment to put into the chart: a PNG's tEXt
   "Comment" chunk after its header chunk (PNG spec 11.3.4.3: keyword, NUL,
   Latin-1 text, CRC-32 over type and data), an SVG's XML comment after its
   first line ("--" may not appear in one). *at: where it goes in the file. */
static size_t provenance_block(const unsigned char *head, size_t nhead, int svg, const char *text, char *out,
                               size_t cap, size_t *at) {
    *at = 0;
    if (!text || !text[0]) return 0;
    size_t tl = strlen(text);
    if (svg) {
        const unsigned char *nl = memchr(head, '\n', nhead);
        if (!nl || tl + 16 > cap) return 0;
        *at = (size_t)(nl - head) + 1;
        size_t n = (size_t)snprintf(out, cap, "<!-- ");
        for (size_t i = 0; i < tl; i++) {
            out[n++] = text[i];
            if (text[i] == '-' && i + 1 < tl && text[i + 1] == '-') out[n++] = ' ';
        }
        n += (size_t)snprintf(out + n, cap - n, " -->\n");
        return n;
    }
    static const unsigned char sig[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    if (nhead < 33 || memcmp(head, sig, 8) != 0 || memcmp(head + 12, "IHDR", 4) != 0) return 0;
    const size_t data = 8 + tl; /* "Comment", NUL, text */
    if (data + 12 > cap) return 0;
    *at = 33; /* the signature and the 25 bytes of IHDR */
    out[0] = (char)(data >> 24), out[1] = (char)(data >> 16), out[2] = (char)(data >> 8), out[3] = (char)data;
    memcpy(out + 4, "tEXtComment", 11);
    out[15] = '\0';
    memcpy(out + 16, text, tl);
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), (const Bytef *)out + 4, (uInt)(4 + data));
    unsigned char *c4 = (unsigned char *)out + 8 + data;
    c4[0] = (unsigned char)(crc >> 24), c4[1] = (unsigned char)(crc >> 16), c4[2] = (unsigned char)(crc >> 8);
    c4[3] = (unsigned char)crc;
    return data + 12;
}

/* Copies the file at from to the sink for path, with the provenance text
   (may be NULL) put in. */
static int copy_out(const char *from, const char *path, int svg, const char *comment, amph_err *err) {
    FILE *f = fopen(from, "rb");
    if (!f) return amph_errf(err, "plot: PLplot wrote nothing");
    amph_sink sink;
    int rc = 0;
    if (!strcmp(path, "-")) sink = amph_stdio_sink(stdout);
    else if (amph_file_sink_open(&sink, path, err) != 0) rc = -1;
    if (rc == 0) {
        static char buf[65536], block[32768];
        size_t n, at = 0, nb = 0;
        int first = 1;
        while (rc == 0 && (n = fread(buf, 1, sizeof buf, f)) > 0) {
            if (first) nb = provenance_block((const unsigned char *)buf, n, svg, comment, block, sizeof block, &at);
            int bad = first && nb ? sink.write(sink.ctx, buf, at) != 0 || sink.write(sink.ctx, block, nb) != 0 ||
                                        sink.write(sink.ctx, buf + at, n - at) != 0
                                  : sink.write(sink.ctx, buf, n) != 0;
            first = 0;
            if (bad) {
                const char *why = sink.why ? sink.why(sink.ctx) : NULL;
                rc = amph_errf(err, "cannot write '%s': %s", path, why ? why : "write failed");
            }
        }
        if (rc == 0) rc = sink.finish ? sink.finish(sink.ctx, 1, err) : 0;
        else if (sink.finish) sink.finish(sink.ctx, 0, NULL);
    }
    fclose(f);
    return rc;
}

/* Draws with drawfn(ctx, device, file, w, h) in a child process into a
   private temporary file, then copies it to path with the provenance text
   comment put in. */
typedef void (*draw_fn)(const void *ctx, const char *device, const char *file, int w, int h);

static int plot_out(draw_fn drawfn, const void *ctx, const char *comment, const char *format, const char *path,
                    int width, int height, amph_err *err);

static void draw_chart(const void *ctx, const char *device, const char *file, int w, int h) {
    draw(ctx, device, file, w, h);
}

int amph_chart_write(const amph_chart *c, const char *format, const char *path, int width, int height,
                     amph_err *err) {
    return plot_out(draw_chart, c, c->comment, format, path, width, height, err);
}

/* ---------------------------------------------------------------- heat map */

/* An axis value as its tick label: a row's choice by name, an angle in
   degrees, else the number. */
typedef struct axis_ticks {
    const char *name, *unit;
    const double *v;
    int n;
} axis_ticks;

static void tick_text(const axis_ticks *a, double v, char *out, size_t cap) {
    const amph_param *p = amph_param_find(a->name);
    if (p && p->kind == AMPH_ENUM && v == floor(v) && v >= p->min && v <= p->max) amph_param_format_number(p, v, out, cap);
    else if (!strcmp(a->unit, "rad")) snprintf(out, cap, "%.3g", v * 180.0 / M_PI);
    else snprintf(out, cap, "%.4g", v);
}

static void tick_label(PLINT axis, PLFLT value, char *label, PLINT length, PLPointer data) {
    const axis_ticks *t = (const axis_ticks *)data + (axis == PL_Y_AXIS);
    const int k = (int)lround(value);
    label[0] = '\0';
    if (k >= 0 && k < t->n && fabs(value - k) < 1e-6) tick_text(t, t->v[k], label, (size_t)length);
}

static void heat_axis_label(char *out, size_t cap, const char *name, const char *unit) {
    axis_label(out, cap, name, !strcmp(unit, "rad") ? "deg" : unit);
}

static void draw_heatmap(const void *ctx, const char *device, const char *file, int w, int h) {
    const amph_heatmap *m = ctx;
    plsdev(device);
    plsfnam(file);
    plspage(0.0, 0.0, w, h, 0, 0);
    plscmap0n(16);
    plscolbg(255, 255, 255);
    plscol0(1, 40, 40, 40);
    plscol0(2, 235, 235, 235); /* a cell with no run */
    /* cmap1: 0 a pale red, 1 a full green (none ... all) */
    PLFLT pos[3] = {0.0, 0.5, 1.0}, r[3] = {0.96, 0.99, 0.10}, g[3] = {0.80, 0.93, 0.62}, b[3] = {0.78, 0.70, 0.30};
    plscmap1l(1, 3, pos, r, g, b, NULL);
    plinit();
    pladv(0);
    const int cols = m->npanels < 3 ? m->npanels : (m->npanels == 4 ? 2 : 3);
    const int rows = (m->npanels + cols - 1) / cols;
    plschr(0.0, rows > 1 || cols > 2 ? 0.62 : 0.85);
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    plcol0(1);
    plmtex("t", -1.5, 0.5, 0.5, m->title);
    axis_ticks ticks[2] = {{m->xname, m->xunit, m->x, m->nx}, {m->yname, m->yunit, m->y, m->ny}};
    plslabelfunc(tick_label, ticks);
    double zmax = 0.0;
    for (int p = 0; p < m->npanels; p++)
        for (int c = 0; c < m->nx * m->ny; c++)
            if (isfinite(m->p[p].z[c])) zmax = fmax(zmax, fabs(m->p[p].z[c]));
    if (m->mode == AMPH_HEATMAP_FINITE || !(zmax > 0.0)) zmax = 1.0;
    const double top = 0.92, bottom = 0.0;
    for (int p = 0; p < m->npanels; p++) {
        const int row = p / cols, col = p % cols;
        const double x0 = (double)col / cols, x1 = (double)(col + 1) / cols;
        const double y1 = top - (top - bottom) * row / rows, y0 = top - (top - bottom) * (row + 1) / rows;
        /* room, in the page's fractions, for the y axis' label and ticks on
           the left, the x axis' below and the panel's name above */
        plvpor(x0 + 0.075, x1 - 0.015, y0 + 0.11, y1 - 0.05);
        plwind(-0.5, m->nx - 0.5, -0.5, m->ny - 0.5);
        for (int iy = 0; iy < m->ny; iy++)
            for (int ix = 0; ix < m->nx; ix++) {
                const int c = iy * m->nx + ix;
                const double z = m->p[p].z[c];
                PLFLT px[4] = {ix - 0.5, ix + 0.5, ix + 0.5, ix - 0.5}, py[4] = {iy - 0.5, iy - 0.5, iy + 0.5, iy + 0.5};
                if (isfinite(z)) plcol1(fmin(1.0, fmax(0.0, z / zmax)));
                else plcol0(2);
                plfill(4, px, py);
                char text[32] = "";
                if (m->mode == AMPH_HEATMAP_FINITE && m->p[p].runs[c] > 0)
                    snprintf(text, sizeof text, "%d/%d", m->p[p].hits[c], m->p[p].runs[c]);
                else if (isfinite(z))
                    snprintf(text, sizeof text, "%.3g", z);
                plcol0(1);
                if (text[0]) plptex(ix, iy - 0.15, 1.0, 0.0, 0.5, text);
            }
        plcol0(1);
        plbox("bc", 0.0, 0, "bc", 0.0, 0);
        plbox("bntio", 1.0, 0, "bntivo", 1.0, 0); /* ticks outside, below and left only */
        char xl[128], yl[128];
        heat_axis_label(xl, sizeof xl, m->xname, m->xunit);
        heat_axis_label(yl, sizeof yl, m->yname, m->yunit);
        pllab(xl, yl, "");
        plmtex("t", 1.0, 0.5, 0.5, m->p[p].name);
    }
    plend();
}

int amph_heatmap_write(const amph_heatmap *m, const char *format, const char *path, int width, int height,
                       amph_err *err) {
    if (m->npanels < 1 || m->nx < 1 || m->ny < 1) return amph_errf(err, "map: nothing to draw");
    return plot_out(draw_heatmap, m, m->comment, format, path, width, height, err);
}

static int plot_out(draw_fn drawfn, const void *ctx, const char *comment, const char *format, const char *path,
                    int width, int height, amph_err *err) {
    const char *device = !strcmp(format, "png") ? "pngcairo" : !strcmp(format, "svg") ? "svgcairo" : NULL;
    if (!device) return amph_errf(err, "plot: format '%s' is not png or svg", format);
    char dir[] = "/tmp/amphibox-plot-XXXXXX";
    if (!mkdtemp(dir)) return amph_errf(err, "plot: cannot make a temporary folder: %s", strerror(errno));
    char file[64], log[64];
    snprintf(file, sizeof file, "%s/chart", dir);
    snprintf(log, sizeof log, "%s/log", dir);
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        rmdir(dir);
        return amph_errf(err, "plot: cannot start PLplot's process: %s", strerror(errno));
    }
    if (pid == 0) {
        /* PLplot's messages go to a log the parent reads back */
        if (!freopen(log, "w", stderr) || !freopen("/dev/null", "w", stdout)) _exit(3);
        drawfn(ctx, device, file, width, height);
        fflush(stderr);
        _exit(0);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    int rc = 0;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        char msg[256] = "";
        FILE *lf = fopen(log, "r");
        if (lf) {
            if (!fgets(msg, sizeof msg, lf)) msg[0] = '\0';
            fclose(lf);
        }
        msg[strcspn(msg, "\n")] = '\0';
        rc = amph_errf(err, "plot: PLplot failed%s%s", msg[0] ? ": " : "", msg);
    } else {
        rc = copy_out(file, path, !strcmp(format, "svg"), comment, err);
    }
    unlink(file);
    unlink(log);
    rmdir(dir);
    return rc;
}
