// SPDX-License-Identifier: MIT
// amphibox — foot outlines: built-in shapes, `.foot` files, checks, area
// properties and convex pieces (see amph_outline.h).
#include "amph_outline.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define MIN_AREA 1e-8 /* m^2, 0.01 mm^2 */
#define MM 1000.0     /* mm per m */

/* ---------------------------------------------------------------- geometry */

static double dist2(const double *a, const double *b) {
    double dx = b[0] - a[0], dy = b[1] - a[1];
    return dx * dx + dy * dy;
}

/* Twice the signed area of the triangle a b c (> 0: counterclockwise). */
static double cross3(const double *a, const double *b, const double *c) {
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* Which side of the line a -> b the point c lies on: 1 left, -1 right, 0 on
   the line (seen from a, within an angle of 1e-9 rad: rounding, not geometry). */
static int turn(const double *a, const double *b, const double *c) {
    double k = cross3(a, b, c);
    if (k * k <= 1e-18 * dist2(a, b) * dist2(a, c)) return 0;
    return k > 0 ? 1 : -1;
}

static double signed_area(const double (*p)[2], int n) {
    double a = 0.0;
    for (int i = 0; i < n; i++) {
        const double *u = p[i], *v = p[(i + 1) % n];
        a += u[0] * v[1] - v[0] * u[1];
    }
    return 0.5 * a;
}

/* Squared distance from p to the segment a-b. */
static double segment_dist2(const double *p, const double *a, const double *b) {
    double ab2 = dist2(a, b);
    double s = ab2 > 0.0 ? ((p[0] - a[0]) * (b[0] - a[0]) + (p[1] - a[1]) * (b[1] - a[1])) / ab2 : 0.0;
    s = s < 0.0 ? 0.0 : s > 1.0 ? 1.0 : s;
    double q[2] = {a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])};
    return dist2(p, q);
}

/* c within the bounding box of a and b (it lies on the segment when it is on its line). */
static int within_box(const double *a, const double *b, const double *c) {
    return fmin(a[0], b[0]) <= c[0] && c[0] <= fmax(a[0], b[0]) && fmin(a[1], b[1]) <= c[1] &&
           c[1] <= fmax(a[1], b[1]);
}

enum { APART, CROSS, TOUCH };

/* How the segments p1-p2 and q1-q2 meet: APART, CROSS (interiors cross at
   one point) or TOUCH (an end on the other segment, or collinear overlap). */
static int segments_meet(const double *p1, const double *p2, const double *q1, const double *q2) {
    int d1 = turn(q1, q2, p1), d2 = turn(q1, q2, p2), d3 = turn(p1, p2, q1), d4 = turn(p1, p2, q2);
    if (d1 * d2 < 0 && d3 * d4 < 0) return CROSS;
    if ((d1 == 0 && within_box(q1, q2, p1)) || (d2 == 0 && within_box(q1, q2, p2)) ||
        (d3 == 0 && within_box(p1, p2, q1)) || (d4 == 0 && within_box(p1, p2, q2)))
        return TOUCH;
    return APART;
}

/* The first pair of non-adjacent edges (edge i runs from vertex i to i + 1)
   that meet as `how` (CROSS or TOUCH); returns 1 and them in *ei < *ej.
   Two adjacent edges that fold back onto each other need no test of their
   own: the vertex after the fold lies on the edge before it (or the one
   before the fold on the edge after it), an end touching a non-adjacent
   edge, and a folded triangle has no area. */
static int find_meeting(const double (*p)[2], int n, int how, int *ei, int *ej) {
    for (int i = 0; i < n; i++)
        for (int j = i + 2; j < n; j++) {
            if (i == 0 && j == n - 1) continue; /* adjacent through vertex 0 */
            if (segments_meet(p[i], p[i + 1], p[j], p[(j + 1) % n]) == how) {
                *ei = i, *ej = j;
                return 1;
            }
        }
    return 0;
}

/* A simple polygon, counterclockwise, of positive area. */
static int is_simple_ccw(const double (*p)[2], int n) {
    int i, j;
    return n >= 3 && signed_area(p, n) > 0.0 && !find_meeting(p, n, CROSS, &i, &j) &&
           !find_meeting(p, n, TOUCH, &i, &j);
}

/* Drops every vertex on the line through its neighbours; returns the count. */
static int remove_collinear(double (*p)[2], int n) {
    for (int i = 0; n > 3 && i < n;) {
        if (turn(p[(i + n - 1) % n], p[i], p[(i + 1) % n]) == 0) {
            memmove(p[i], p[i + 1], sizeof p[0] * (size_t)(n - i - 1));
            n--;
            i = 0;
        } else {
            i++;
        }
    }
    return n;
}

/* ---------------------------------------------------------------- messages */

/* "NAME:LINE" when vertex i's line is known, else "NAME". */
static const char *where(char *buf, size_t size, const char *name, const amph_outline *o, int i) {
    if (o->line[i] > 0)
        snprintf(buf, size, "%s:%d", name, o->line[i]);
    else
        snprintf(buf, size, "%s", name);
    return buf;
}

/* "vertex (x, y) mm" (its line is in the message's prefix) or "vertex 3 (x, y) mm". */
static const char *vertex_label(char *buf, size_t size, const amph_outline *o, int i) {
    if (o->line[i] > 0)
        snprintf(buf, size, "vertex (%g, %g) mm", o->p[i][0] * MM, o->p[i][1] * MM);
    else
        snprintf(buf, size, "vertex %d (%g, %g) mm", i + 1, o->p[i][0] * MM, o->p[i][1] * MM);
    return buf;
}

/* "the edge from line 5" or "the edge from vertex 5". */
static const char *edge_label(char *buf, size_t size, const amph_outline *o, int i) {
    if (o->line[i] > 0)
        snprintf(buf, size, "the edge from line %d", o->line[i]);
    else
        snprintf(buf, size, "the edge from vertex %d", i + 1);
    return buf;
}

/* ---------------------------------------------------------------- check */

/* 1 when p[0..n) turns left at every vertex and once round in all: a
   convex outline, which cannot cross itself (the O(n^2) search is then
   not needed: sweeps check thousands of built-in feet). */
static int convex_once_round(const double (*p)[2], int n) {
    double turned = 0.0;
    for (int i = 0; i < n; i++) {
        const double *a = p[(i + n - 1) % n], *b = p[i], *c = p[(i + 1) % n];
        const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - b[0], vy = c[1] - b[1];
        const double cross = ux * vy - uy * vx;
        if (!(cross > 0.0)) return 0;
        turned += atan2(cross, ux * vx + uy * vy);
    }
    return fabs(turned - 2.0 * PI) < 1e-6;
}

int amph_outline_check(const amph_outline *o, const char *name, amph_err *err) {
    char at[300], v[96], e1[48], e2[48];
    if (!name) name = "outline";
    const int n = o->n;
    if (n < 3) return amph_errf(err, "%s: fewer than 3 vertices (%d)", name, n);
    if (n > AMPH_OUTLINE_MAX)
        return amph_errf(err, "%s: more than %d vertices (%d)", name, AMPH_OUTLINE_MAX, n);
    for (int i = 0; i < n; i++)
        if (!isfinite(o->p[i][0]) || !isfinite(o->p[i][1]))
            return amph_errf(err, "%s: %s is not finite", where(at, sizeof at, name, o, i),
                             vertex_label(v, sizeof v, o, i));
    for (int i = 0; i < n; i++) {
        double d = fmax(fabs(o->p[i][0]), fabs(o->p[i][1]));
        if (d > AMPH_OUTLINE_EXTENT)
            return amph_errf(err, "%s: %s lies %.4g mm from the leg's end, beyond the %g mm limit",
                             where(at, sizeof at, name, o, i), vertex_label(v, sizeof v, o, i), d * MM,
                             AMPH_OUTLINE_EXTENT * MM);
    }
    for (int i = 0; i < n; i++) {
        int j = (i + 1) % n;
        if (o->p[i][0] == o->p[j][0] && o->p[i][1] == o->p[j][1]) {
            if (o->line[j] > 0)
                return amph_errf(err, "%s: %s repeats the one on line %d; remove one",
                                 where(at, sizeof at, name, o, j), vertex_label(v, sizeof v, o, j), o->line[i]);
            return amph_errf(err, "%s: %s repeats the one before it", name, vertex_label(v, sizeof v, o, j));
        }
    }
    const double (*p)[2] = (const double(*)[2])o->p;
    int i, j;
    const int convex = convex_once_round(p, n);
    if (!convex && find_meeting(p, n, CROSS, &i, &j))
        return amph_errf(err, "%s: the outline crosses itself: %s crosses %s", where(at, sizeof at, name, o, i),
                         edge_label(e1, sizeof e1, o, i), edge_label(e2, sizeof e2, o, j));
    double a = signed_area(p, n);
    if (fabs(a) < MIN_AREA)
        return amph_errf(err, "%s: the outline has zero area (%.3g mm^2, under the 0.01 mm^2 limit)", name,
                         fabs(a) * MM * MM);
    if (!convex && find_meeting(p, n, TOUCH, &i, &j))
        return amph_errf(err, "%s: the outline crosses itself: %s touches %s", where(at, sizeof at, name, o, i),
                         edge_label(e1, sizeof e1, o, i), edge_label(e2, sizeof e2, o, j));
    if (a < 0.0)
        return amph_errf(err, "%s: the outline runs clockwise (internal error: outlines are stored counterclockwise)",
                         name);
    return 0;
}

/* ---------------------------------------------------------------- built-ins */

static const char *const shape_names[AMPH_SHAPE_COUNT] = {"d",          "d_reversed", "rect", "wedge_fwd",
                                                          "wedge_back", "ellipse",    "plate", "file"};

const char *amph_foot_shape_name(int shape) {
    return shape >= 0 && shape < AMPH_SHAPE_COUNT ? shape_names[shape] : "?";
}

static void put(amph_outline *o, double x, double y) {
    o->p[o->n][0] = x, o->p[o->n][1] = y, o->line[o->n] = 0;
    o->n++;
}

/* x -> -x, keeping the first vertex first and the order counterclockwise. */
static void mirror(amph_outline *o) {
    amph_outline m = *o;
    for (int i = 0; i < o->n; i++) {
        const double *q = m.p[(o->n - i) % o->n];
        o->p[i][0] = -q[0], o->p[i][1] = q[1];
    }
}

/* Stretches x so that the polygon's area is `area`: an arc of
   AMPH_OUTLINE_ARC chords cuts a little off the curve it follows. */
static void stretch_to_area(amph_outline *o, double area) {
    double k = area / signed_area((const double(*)[2])o->p, o->n);
    for (int i = 0; i < o->n; i++) o->p[i][0] *= k;
}

int amph_outline_builtin(int shape, double r1, double r2, double attach, amph_outline *out, amph_err *err) {
    char name[64];
    snprintf(name, sizeof name, "foot shape '%s'", amph_foot_shape_name(shape));
    if (shape == AMPH_SHAPE_FILE) return amph_errf(err, "foot shape 'file' needs an outline file");
    if (shape < 0 || shape >= AMPH_SHAPE_COUNT) return amph_errf(err, "unknown foot shape %d", shape);
    if (!(r1 > 0.0) || !isfinite(r1))
        return amph_errf(err, "%s: r1 (the half-height) must be > 0 m, got %g", name, r1);
    if (!(r2 > 0.0) || !isfinite(r2))
        return amph_errf(err, "%s: r2 (the bulge) must be > 0 m, got %g", name, r2);
    if (!(attach >= 0.0 && attach <= 1.0))
        return amph_errf(err, "%s: attach must lie in [0, 1], got %g", name, attach);
    const double H = 2.0 * r1, y0 = -attach * H, yc = y0 + r1, area = PI * r1 * r2 / 2.0;
    out->n = 0;
    switch ((amph_foot_shape)shape) {
    case AMPH_SHAPE_D:
    case AMPH_SHAPE_D_REVERSED:
        put(out, 0.0, y0);
        for (int k = 1; k < AMPH_OUTLINE_ARC; k++) {
            double t = -PI / 2.0 + PI * k / AMPH_OUTLINE_ARC;
            put(out, r2 * cos(t), yc + r1 * sin(t));
        }
        put(out, 0.0, y0 + H);
        stretch_to_area(out, area);
        if (shape == AMPH_SHAPE_D_REVERSED) mirror(out);
        break;
    case AMPH_SHAPE_RECT: {
        double w = PI * r2 / 4.0;
        put(out, -w / 2.0, y0), put(out, w / 2.0, y0), put(out, w / 2.0, y0 + H), put(out, -w / 2.0, y0 + H);
        break;
    }
    case AMPH_SHAPE_WEDGE_FWD:
    case AMPH_SHAPE_WEDGE_BACK:
        put(out, 0.0, y0), put(out, PI * r2 / 2.0, yc), put(out, 0.0, y0 + H);
        if (shape == AMPH_SHAPE_WEDGE_BACK) mirror(out);
        break;
    case AMPH_SHAPE_ELLIPSE:
        for (int k = 0; k < AMPH_OUTLINE_ARC; k++) {
            double t = -PI / 2.0 + 2.0 * PI * k / AMPH_OUTLINE_ARC;
            put(out, r2 / 2.0 * cos(t), yc + r1 * sin(t));
        }
        stretch_to_area(out, area);
        break;
    case AMPH_SHAPE_PLATE: {
        double t = r2 / 4.0, Hp = 2.0 * PI * r1, yb = -attach * Hp;
        put(out, -t / 2.0, yb), put(out, t / 2.0, yb), put(out, t / 2.0, yb + Hp), put(out, -t / 2.0, yb + Hp);
        break;
    }
    case AMPH_SHAPE_FILE:
    case AMPH_SHAPE_COUNT:
        break;
    }
    return amph_outline_check(out, name, err);
}

/* ---------------------------------------------------------------- .foot files */

/* Reads "x y" or "x, y" (two finite numbers, nothing else) from a line. */
static int read_pair(const char *s, double *x, double *y) {
    char *end;
    *x = strtod(s, &end);
    if (end == s) return -1;
    s = end + strspn(end, " \t");
    if (*s == ',') s++;
    *y = strtod(s, &end);
    if (end == s) return -1;
    s = end + strspn(end, " \t");
    return *s == '\0' && isfinite(*x) && isfinite(*y) ? 0 : -1;
}

int amph_outline_parse(const char *text, const char *name, amph_outline *out, amph_err *err) {
    if (!name) name = "outline";
    if (!text) return amph_errf(err, "%s: no text", name);
    double mm[AMPH_OUTLINE_MAX + 1][2]; /* one more: the closing repeat of the first */
    int line[AMPH_OUTLINE_MAX + 1];
    int n = 0, lineno = 0;
    for (const char *s = text; *s;) {
        size_t len = strcspn(s, "\n");
        const char *next = s[len] ? s + len + 1 : s + len;
        lineno++;
        /* the line up to its comment, without surrounding blanks */
        size_t end = strcspn(s, "#\n");
        size_t start = strspn(s, " \t\r");
        if (start > end) start = end;
        while (end > start && strchr(" \t\r", s[end - 1])) end--;
        if (end == start) {
            s = next;
            continue;
        }
        char buf[128];
        if (end - start >= sizeof buf)
            return amph_errf(err, "%s:%d: expected two numbers \"x y\" in mm, got a line of %zu characters", name,
                             lineno, end - start);
        memcpy(buf, s + start, end - start);
        buf[end - start] = '\0';
        double x, y;
        if (read_pair(buf, &x, &y) < 0)
            return amph_errf(err, "%s:%d: expected two numbers \"x y\" in mm, got \"%s\"", name, lineno, buf);
        if (n == AMPH_OUTLINE_MAX + 1)
            return amph_errf(err, "%s:%d: more than %d vertices, the most an outline may have", name, lineno,
                             AMPH_OUTLINE_MAX);
        mm[n][0] = x, mm[n][1] = y, line[n] = lineno;
        n++;
        s = next;
    }
    if (n >= 2 && (mm[n - 1][0] != mm[0][0] || mm[n - 1][1] != mm[0][1]))
        return amph_errf(err,
                         "%s:%d: the outline is not closed: the last vertex (%g, %g) mm is not the first (%g, %g) mm; "
                         "repeat the first vertex on the last line",
                         name, line[n - 1], mm[n - 1][0], mm[n - 1][1], mm[0][0], mm[0][1]);
    if (n >= 2) n--; /* the closing repeat */
    if (n < 3) return amph_errf(err, "%s: fewer than 3 vertices (%d)", name, n);
    out->n = n;
    for (int i = 0; i < n; i++) {
        out->p[i][0] = mm[i][0] / MM, out->p[i][1] = mm[i][1] / MM;
        out->line[i] = line[i];
    }
    if (signed_area((const double(*)[2])out->p, n) < 0.0) { /* clockwise: reverse, the first vertex first */
        for (int i = 0; i < n; i++) {
            int k = (n - i) % n;
            out->p[i][0] = mm[k][0] / MM, out->p[i][1] = mm[k][1] / MM;
            out->line[i] = line[k];
        }
    }
    return amph_outline_check(out, name, err);
}

/* ---------------------------------------------------------------- properties */

void amph_outline_props_of(const amph_outline *o, amph_outline_props *out) {
    memset(out, 0, sizeof *out);
    const int n = o->n;
    if (n <= 0) return;
    /* sums about the vertices' mean (near the centroid: less cancellation) */
    double rx = 0.0, ry = 0.0;
    out->xmin = out->xmax = o->p[0][0], out->ymin = out->ymax = o->p[0][1];
    for (int i = 0; i < n; i++) {
        rx += o->p[i][0] / n, ry += o->p[i][1] / n;
        out->xmin = fmin(out->xmin, o->p[i][0]), out->xmax = fmax(out->xmax, o->p[i][0]);
        out->ymin = fmin(out->ymin, o->p[i][1]), out->ymax = fmax(out->ymax, o->p[i][1]);
    }
    double a = 0.0, sx = 0.0, sy = 0.0, ixx = 0.0, iyy = 0.0;
    for (int i = 0; i < n; i++) {
        double x0 = o->p[i][0] - rx, y0 = o->p[i][1] - ry;
        double x1 = o->p[(i + 1) % n][0] - rx, y1 = o->p[(i + 1) % n][1] - ry;
        double c = x0 * y1 - x1 * y0;
        a += c;
        sx += (x0 + x1) * c, sy += (y0 + y1) * c;
        ixx += (y0 * y0 + y0 * y1 + y1 * y1) * c;
        iyy += (x0 * x0 + x0 * x1 + x1 * x1) * c;
    }
    a *= 0.5;
    out->area = a;
    out->cx = rx, out->cy = ry;
    if (a == 0.0) return;
    double cx = sx / (6.0 * a), cy = sy / (6.0 * a);
    out->cx = rx + cx, out->cy = ry + cy;
    out->J = (ixx + iyy) / 12.0 - a * (cx * cx + cy * cy);
}

/* ---------------------------------------------------------------- convex pieces */

/* Douglas-Peucker on the chain of vertices i..j (indices mod n; j may be n):
   keeps the farthest vertex from the chord while it is more than tol off. */
static void keep_far_vertices(const double (*p)[2], int n, int i, int j, double tol, char *keep) {
    int best = -1;
    double dmax = tol * tol;
    for (int k = i + 1; k < j; k++) {
        double d = segment_dist2(p[k % n], p[i % n], p[j % n]);
        if (d > dmax) dmax = d, best = k;
    }
    if (best < 0) return;
    keep[best % n] = 1;
    keep_far_vertices(p, n, i, best, tol, keep);
    keep_far_vertices(p, n, best, j, tol, keep);
}

/* The closed outline p simplified at tol into q (at least 3 vertices);
   returns q's vertex count. */
static int simplify(const double (*p)[2], int n, double tol, double (*q)[2]) {
    char keep[AMPH_OUTLINE_MAX] = {0};
    int far = 1;
    for (int k = 2; k < n; k++)
        if (dist2(p[k], p[0]) > dist2(p[far], p[0])) far = k;
    keep[0] = keep[far] = 1;
    keep_far_vertices(p, n, 0, far, tol, keep);
    keep_far_vertices(p, n, far, n, tol, keep);
    int m = 0;
    for (int k = 0; k < n; k++) m += keep[k];
    if (m < 3) { /* everything within tol of the chord: keep the farthest off it */
        int best = -1;
        double dmax = -1.0;
        for (int k = 0; k < n; k++) {
            double d = segment_dist2(p[k], p[0], p[far]);
            if (!keep[k] && d > dmax) dmax = d, best = k;
        }
        keep[best] = 1;
    }
    m = 0;
    for (int k = 0; k < n; k++)
        if (keep[k]) q[m][0] = p[k][0], q[m][1] = p[k][1], m++;
    return m;
}

/* A convex piece as indices into the simplified outline. */
typedef struct index_piece {
    int n;
    int v[8];
} index_piece;

static int convex_polygon(const double (*q)[2], int n) {
    for (int i = 0; i < n; i++)
        if (turn(q[(i + n - 1) % n], q[i], q[(i + 1) % n]) <= 0) return 0;
    return 1;
}

/* The piece v[0..n) of q is convex, counterclockwise, no corner straight. */
static int is_convex(const double (*q)[2], const int *v, int n) {
    for (int i = 0; i < n; i++)
        if (turn(q[v[(i + n - 1) % n]], q[v[i]], q[v[(i + 1) % n]]) <= 0) return 0;
    return 1;
}

/* Triangulates the simple ccw polygon q by ear clipping; returns the number of
   triangles, or -1 when no ear is found (rounding on a degenerate outline). */
static int clip_ears(const double (*q)[2], int m, index_piece *tri) {
    int v[AMPH_OUTLINE_MAX], k = m, nt = 0;
    for (int i = 0; i < m; i++) v[i] = i;
    while (k > 3) {
        int found = 0;
        for (int s = 0; s < k && !found; s++) {
            int a = v[(s + k - 1) % k], b = v[s], c = v[(s + 1) % k];
            int t = turn(q[a], q[b], q[c]);
            if (t < 0) continue;
            if (t > 0) { /* an ear when no other vertex lies in or on the triangle */
                int blocked = 0;
                for (int r = 0; r < k && !blocked; r++) {
                    const double *x = q[v[r]];
                    if (v[r] == a || v[r] == b || v[r] == c) continue;
                    blocked = turn(q[a], q[b], x) >= 0 && turn(q[b], q[c], x) >= 0 && turn(q[c], q[a], x) >= 0;
                }
                if (blocked) continue;
                tri[nt++] = (index_piece){3, {a, b, c}};
            } /* else b lies on the line a-c: drop it, no triangle */
            memmove(&v[s], &v[s + 1], sizeof v[0] * (size_t)(k - s - 1));
            k--;
            found = 1;
        }
        if (!found) return -1;
    }
    if (turn(q[v[0]], q[v[1]], q[v[2]]) > 0) tri[nt++] = (index_piece){3, {v[0], v[1], v[2]}};
    return nt;
}

/* The union of pieces a and b when they share an edge and it is convex with
   at most 8 vertices (collinear ones dropped); returns 1 and it in *u. */
static int merge_pieces(const double (*q)[2], const index_piece *a, const index_piece *b, index_piece *u) {
    for (int i = 0; i < a->n; i++)
        for (int j = 0; j < b->n; j++) {
            int au = a->v[i], av = a->v[(i + 1) % a->n];
            if (b->v[j] != av || b->v[(j + 1) % b->n] != au) continue;
            int w[16], n = 0;
            for (int k = 1; k <= a->n; k++) w[n++] = a->v[(i + k) % a->n]; /* v ... u round a */
            for (int k = 2; k < b->n; k++) w[n++] = b->v[(j + k) % b->n];  /* after u round b */
            for (int k = 0; n > 3 && k < n;) {
                if (turn(q[w[(k + n - 1) % n]], q[w[k]], q[w[(k + 1) % n]]) == 0) {
                    memmove(&w[k], &w[k + 1], sizeof w[0] * (size_t)(n - k - 1));
                    n--;
                    k = 0;
                } else {
                    k++;
                }
            }
            if (n > 8 || !is_convex(q, w, n)) return 0;
            u->n = n;
            memcpy(u->v, w, sizeof w[0] * (size_t)n);
            return 1;
        }
    return 0;
}

/* Greedy Hertel-Mehlhorn: merges neighbours while the union stays convex. */
static int merge_neighbours(const double (*q)[2], index_piece *pc, int np) {
    for (int changed = 1; changed;) {
        changed = 0;
        for (int i = 0; i < np; i++)
            for (int j = i + 1; j < np; j++) {
                index_piece u;
                if (!merge_pieces(q, &pc[i], &pc[j], &u)) continue;
                pc[i] = u;
                pc[j] = pc[--np];
                changed = 1;
                j = i; /* piece i grew: try every other one again */
            }
    }
    return np;
}

/* A convex polygon as a fan of pieces of at most 8 vertices round vertex 0. */
static int split_fan(int m, index_piece *pc) {
    int np = 0;
    for (int a = 1; a < m - 1;) {
        int b = a + 6 < m - 1 ? a + 6 : m - 1;
        pc[np].n = 0;
        pc[np].v[pc[np].n++] = 0;
        for (int k = a; k <= b; k++) pc[np].v[pc[np].n++] = k;
        np++;
        a = b;
    }
    return np;
}

/* The outline simplified at t (kept whole where that would make it cross
   itself) into q, cut into convex pieces pc; returns their count, or -1 when
   ear clipping finds no ear (rounding on a near-degenerate outline). */
static int cut_at(const amph_outline *o, double t, double (*q)[2], index_piece *pc) {
    const double (*p)[2] = (const double(*)[2])o->p;
    int m = simplify(p, o->n, t, q);
    if (!is_simple_ccw((const double(*)[2])q, m)) {
        memcpy(q, p, sizeof q[0] * (size_t)o->n);
        m = o->n;
    }
    m = remove_collinear(q, m);
    const double (*qc)[2] = (const double(*)[2])q;
    if (convex_polygon(qc, m)) return split_fan(m, pc);
    int np = clip_ears(qc, m, pc);
    return np < 0 ? np : merge_neighbours(qc, pc, np);
}

int amph_outline_convex_pieces(const amph_outline *o, double tol, amph_convex *pieces, int max_pieces,
                               amph_err *err) {
    if (!(tol >= 0.0) || !isfinite(tol))
        return amph_errf(err, "convex pieces: the tolerance must be >= 0 m, got %g", tol);
    if (amph_outline_check(o, "outline", err) < 0) return -1;
    const double total = signed_area((const double(*)[2])o->p, o->n);
    double q[AMPH_OUTLINE_MAX][2];
    index_piece pc[AMPH_OUTLINE_MAX];
    /* tol, halved while simplifying changes the area by over 1 % or the
       kept pieces hold under 99 % of it (a curve's chords cut off up to
       2/3 tol per unit of its length; across a notch they add), at last 0:
       the whole outline, every piece kept */
    for (int k = 0; k <= 8; k++) {
        const double t = k < 8 ? ldexp(tol, -k) : 0.0;
        int np = cut_at(o, t, q, pc);
        if (np < 0) return amph_errf(err, "convex pieces: the outline could not be triangulated (degenerate?)");
        double kept = 0.0, all = 0.0;
        int count = 0;
        for (int i = 0; i < np; i++) {
            amph_convex c = {.n = pc[i].n};
            for (int j = 0; j < c.n; j++) c.p[j][0] = q[pc[i].v[j]][0], c.p[j][1] = q[pc[i].v[j]][1];
            double a = signed_area((const double(*)[2])c.p, c.n);
            all += a;
            if (a < t * t) continue; /* too thin for Box2D */
            kept += a;
            if (count < max_pieces) pieces[count] = c;
            count++;
        }
        if (kept < 0.99 * total || all > 1.01 * total) continue;
        if (count > max_pieces)
            return amph_errf(err, "convex pieces: the outline needs %d convex pieces, more than the %d allowed; "
                                  "use fewer concave corners",
                             count, max_pieces);
        return count;
    }
    return amph_errf(err, "convex pieces: the pieces hold under 99 %% of the outline's area (rounding?)");
}

int amph_outline_is_convex(const amph_outline *o) {
    for (int k = 0; k < o->n; k++) {
        const double *a = o->p[k], *b = o->p[(k + 1) % o->n], *c = o->p[(k + 2) % o->n];
        if ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) < 0.0) return 0;
    }
    return 1;
}

int amph_outline_collision_pieces(const amph_outline *o, amph_convex *pieces, amph_err *err) {
    if (amph_outline_is_convex(o) && o->n > 8) {
        /* one polygon of 8 of its points, evenly spread along it (each
           piece is a fixture Box2D moves every step) */
        pieces[0].n = 8;
        for (int k = 0; k < 8; k++) {
            const int src = (int)lround((double)k * (double)(o->n - 1) / 7.0);
            pieces[0].p[k][0] = o->p[src][0];
            pieces[0].p[k][1] = o->p[src][1];
        }
        return 1;
    }
    return amph_outline_convex_pieces(o, 1e-4, pieces, AMPH_FOOT_MAX_PIECES, err);
}
