// SPDX-License-Identifier: MIT
// Foot outlines: the built-in shapes' areas, boxes, centroids and second
// moments against closed forms; `.foot` files read and refused with their
// lines; convex pieces that are convex, counterclockwise and cover the area.
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "amph_outline.h"
#include "amph_spec.h"
#include "ensure.h"

#define PI 3.14159265358979323846
/* the default foot: m */
#define R1 0.01
#define R2 0.007
#define A_D (PI * R1 * R2 / 2.0)

/* Signed area of a polygon (counterclockwise positive), m^2: the shoelace
   sum written out here, not the module's. */
static double area(const double (*p)[2], int n) {
    double a = 0.0;
    for (int i = 0; i < n; i++) {
        const double *u = p[i], *v = p[(i + 1) % n];
        a += u[0] * v[1] - v[0] * u[1];
    }
    return 0.5 * a;
}

/* Every corner turns left (strictly: no three consecutive collinear). */
static int convex_ccw(const double (*p)[2], int n) {
    for (int i = 0; i < n; i++) {
        const double *a = p[(i + n - 1) % n], *b = p[i], *c = p[(i + 1) % n];
        if (!((b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]) > 0.0)) return 0;
    }
    return 1;
}

/* The parse of `text` is refused with a message containing `want`. */
static int refused_with(const char *text, const char *want) {
    static amph_outline o;
    amph_err e = {{0}};
    int rc = amph_outline_parse(text, "feet/x.foot", &o, &e);
    if (rc < 0 && strstr(e.msg, want)) return 1;
    fprintf(stderr, "  parse gave %d \"%s\", wanted a refusal with \"%s\"\n", rc, e.msg, want);
    return 0;
}

/* The stretch of a curved side: N chords over the angle `span` of an
   ellipse hold (N / 2) a b sin(span / N) (N triangles from the centre, the
   affine image of a circle's), the arc (span / 2) a b; the module stretches
   x by their ratio so that the polygon has the exact area. */
static double stretch(double span) {
    double d = span / AMPH_OUTLINE_ARC;
    return d / sin(d);
}

AMPH_TEST(outline, builtin_areas) {
    /* Every built-in at the defaults holds pi r1 r2 / 2 (so all displace the
       same water): exactly for the straight ones, and for the curved ones too
       because their arcs are stretched to the exact area; 1e-12 relative
       covers rounding. Each passes the check and runs counterclockwise. */
    const int nverts[] = {AMPH_OUTLINE_ARC + 1, AMPH_OUTLINE_ARC + 1, 4, 3, 3, AMPH_OUTLINE_ARC, 4};
    for (int s = AMPH_SHAPE_D; s <= AMPH_SHAPE_PLATE; s++) {
        amph_outline o;
        amph_err e = {{0}};
        ENSURE(amph_outline_builtin(s, R1, R2, 0.5, &o, &e) == 0);
        ENSURE(o.n == nverts[s]);
        ENSURE(amph_outline_check(&o, "built-in", &e) == 0);
        ENSURE(o.line[0] == 0 && o.line[o.n - 1] == 0);
        ENSURE_NEAR(area((const double(*)[2])o.p, o.n), A_D, 1e-12 * A_D);
        amph_outline_props p;
        amph_outline_props_of(&o, &p);
        ENSURE_NEAR(p.area, A_D, 1e-12 * A_D);
    }
}

AMPH_TEST(outline, builtin_boxes) {
    /* Height 2 r1 centred on the leg's end (attach 0.5), widths from the
       spec; the curved sides reach their stretched extent at t = 0 (and pi).
       1e-15 m: rounding of 1e-2 m numbers. */
    const double kd = stretch(PI), ke = stretch(2.0 * PI), w = PI * R2 / 4.0;
    const double box[][4] = {
        {0.0, kd * R2, -R1, R1},                      /* d */
        {-kd * R2, 0.0, -R1, R1},                     /* d_reversed */
        {-w / 2.0, w / 2.0, -R1, R1},                 /* rect */
        {0.0, PI * R2 / 2.0, -R1, R1},                /* wedge_fwd */
        {-PI * R2 / 2.0, 0.0, -R1, R1},               /* wedge_back */
        {-ke * R2 / 2.0, ke * R2 / 2.0, -R1, R1},     /* ellipse */
        {-R2 / 8.0, R2 / 8.0, -PI * R1, PI * R1},     /* plate: r2 / 4 thick, 2 pi r1 high */
    };
    for (int s = AMPH_SHAPE_D; s <= AMPH_SHAPE_PLATE; s++) {
        amph_outline o;
        amph_err e = {{0}};
        ENSURE(amph_outline_builtin(s, R1, R2, 0.5, &o, &e) == 0);
        amph_outline_props p;
        amph_outline_props_of(&o, &p);
        ENSURE_NEAR(p.xmin, box[s][0], 1e-15);
        ENSURE_NEAR(p.xmax, box[s][1], 1e-15);
        ENSURE_NEAR(p.ymin, box[s][2], 1e-15);
        ENSURE_NEAR(p.ymax, box[s][3], 1e-15);
    }
    /* the D's corners lie exactly on the leg line */
    amph_outline d;
    amph_err e;
    ENSURE(amph_outline_builtin(AMPH_SHAPE_D, R1, R2, 0.5, &d, &e) == 0);
    ENSURE(d.p[0][0] == 0.0 && d.p[0][1] == -R1);
    ENSURE(d.p[d.n - 1][0] == 0.0 && d.p[d.n - 1][1] == R1);
    /* attach 0: the bottom on the leg's end; attach 1: the top */
    amph_outline_props p;
    ENSURE(amph_outline_builtin(AMPH_SHAPE_RECT, R1, R2, 0.0, &d, &e) == 0);
    amph_outline_props_of(&d, &p);
    ENSURE_NEAR(p.ymin, 0.0, 1e-15);
    ENSURE_NEAR(p.ymax, 2.0 * R1, 1e-15);
    ENSURE(amph_outline_builtin(AMPH_SHAPE_D, R1, R2, 1.0, &d, &e) == 0);
    amph_outline_props_of(&d, &p);
    ENSURE_NEAR(p.ymin, -2.0 * R1, 1e-15);
    ENSURE_NEAR(p.ymax, 0.0, 1e-15);
}

AMPH_TEST(outline, d_centroid_and_moment) {
    /* Half ellipse, semi-axes r2 (x) and r1 (y), flat side on x = 0: the
       centroid is 4 r2 / (3 pi) forward at the centre's height; about the
       centre Ixx = A r1^2 / 4 and Iyy = A r2^2 / 4, so J_c0 = A (r1^2 + r2^2)
       / 4 and, by the parallel-axis theorem, J = J_c0 - A cx^2. 0.5 %: the
       64-chord polygon (stretched to the area) against the curve. */
    amph_outline o;
    amph_err e;
    ENSURE(amph_outline_builtin(AMPH_SHAPE_D, R1, R2, 0.5, &o, &e) == 0);
    amph_outline_props p;
    amph_outline_props_of(&o, &p);
    const double cx = 4.0 * R2 / (3.0 * PI);
    const double J = A_D * (R1 * R1 + R2 * R2) / 4.0 - A_D * cx * cx;
    ENSURE_NEAR(p.cx, cx, 0.005 * cx);
    ENSURE_NEAR(p.cy, 0.0, 1e-15);
    ENSURE_NEAR(p.J, J, 0.005 * J);
    /* the reversed D is its mirror image: 1e-15 m of rounding */
    amph_outline r;
    ENSURE(amph_outline_builtin(AMPH_SHAPE_D_REVERSED, R1, R2, 0.5, &r, &e) == 0);
    amph_outline_props q;
    amph_outline_props_of(&r, &q);
    ENSURE_NEAR(q.cx, -p.cx, 1e-15);
    ENSURE_NEAR(q.J, p.J, 1e-12 * p.J);
}

AMPH_TEST(outline, rect_moment_and_symmetry) {
    /* A w x H rectangle: J = A (w^2 + H^2) / 12, exact but for rounding
       (1e-12 relative). rect, ellipse and plate are symmetric about the leg:
       centroid x = 0 (1e-15 m). */
    amph_outline o;
    amph_err e;
    ENSURE(amph_outline_builtin(AMPH_SHAPE_RECT, R1, R2, 0.5, &o, &e) == 0);
    amph_outline_props p;
    amph_outline_props_of(&o, &p);
    const double w = PI * R2 / 4.0, H = 2.0 * R1, A = w * H;
    ENSURE_NEAR(p.J, A * (w * w + H * H) / 12.0, 1e-12 * A * (w * w + H * H) / 12.0);
    ENSURE_NEAR(p.cy, 0.0, 1e-15);
    const int sym[] = {AMPH_SHAPE_RECT, AMPH_SHAPE_ELLIPSE, AMPH_SHAPE_PLATE};
    for (int i = 0; i < 3; i++) {
        ENSURE(amph_outline_builtin(sym[i], R1, R2, 0.5, &o, &e) == 0);
        amph_outline_props_of(&o, &p);
        ENSURE_NEAR(p.cx, 0.0, 1e-15);
        ENSURE_NEAR(p.cy, 0.0, 1e-15);
    }
}

AMPH_TEST(outline, builtin_refusals) {
    amph_outline o;
    amph_err e = {{0}};
    ENSURE(amph_outline_builtin(AMPH_SHAPE_FILE, R1, R2, 0.5, &o, &e) < 0);
    ENSURE(strstr(e.msg, "foot shape 'file' needs an outline file"));
    ENSURE(amph_outline_builtin(99, R1, R2, 0.5, &o, &e) < 0);
    ENSURE(strstr(e.msg, "unknown foot shape 99"));
    ENSURE(amph_outline_builtin(AMPH_SHAPE_D, 0.0, R2, 0.5, &o, &e) < 0);
    ENSURE(strstr(e.msg, "r1"));
    ENSURE(amph_outline_builtin(AMPH_SHAPE_D, R1, -R2, 0.5, &o, &e) < 0);
    ENSURE(strstr(e.msg, "r2"));
    ENSURE(amph_outline_builtin(AMPH_SHAPE_D, R1, R2, 1.5, &o, &e) < 0);
    ENSURE(strstr(e.msg, "attach"));
    ENSURE(amph_outline_builtin(AMPH_SHAPE_D, R1, R2, NAN, &o, &e) < 0);
    /* a plate 2 pi r1 = 62.8 mm high hung by its bottom reaches past 50 mm */
    ENSURE(amph_outline_builtin(AMPH_SHAPE_PLATE, R1, R2, 0.0, &o, &e) < 0);
    ENSURE(strstr(e.msg, "foot shape 'plate': vertex 3 "));
    ENSURE(strstr(e.msg, "lies 62.83 mm from the leg's end, beyond the 50 mm limit"));
    ENSURE(strcmp(amph_foot_shape_name(AMPH_SHAPE_D), "d") == 0);
    ENSURE(strcmp(amph_foot_shape_name(AMPH_SHAPE_WEDGE_BACK), "wedge_back") == 0);
    ENSURE(strcmp(amph_foot_shape_name(AMPH_SHAPE_FILE), "file") == 0);
    ENSURE(strcmp(amph_foot_shape_name(AMPH_SHAPE_COUNT), "?") == 0);
    ENSURE(strcmp(amph_foot_shape_name(-1), "?") == 0);
    /* the names in enum order are the choices string */
    char choices[128] = "";
    for (int s = 0; s < AMPH_SHAPE_COUNT; s++) {
        if (s) strcat(choices, "|");
        strcat(choices, amph_foot_shape_name(s));
    }
    ENSURE(strcmp(choices, AMPH_FOOT_SHAPE_CHOICES) == 0);
}

AMPH_TEST(outline, parse_square) {
    /* A 10 mm square, clockwise in the file, with comments, blank lines,
       a tab, a comma and a CRLF: stored counterclockwise from the same first
       vertex, in metres (exact: n / 1000), each vertex with its line. */
    const char *text = "# a 10 mm square, clockwise\n"
                       "\n"
                       "0 0      # line 3\r\n"
                       "  0\t10\n"
                       "10,10\n"
                       "   # a comment alone\n"
                       "10 , 0\n"
                       "0 0\n";
    amph_outline o;
    amph_err e = {{0}};
    ENSURE(amph_outline_parse(text, "feet/sq.foot", &o, &e) == 0);
    ENSURE(o.n == 4);
    const double want[4][2] = {{0, 0}, {0.010, 0}, {0.010, 0.010}, {0, 0.010}};
    const int lines[4] = {3, 7, 5, 4};
    for (int i = 0; i < 4; i++) {
        ENSURE(o.p[i][0] == want[i][0] && o.p[i][1] == want[i][1]);
        ENSURE(o.line[i] == lines[i]);
    }
    ENSURE_NEAR(area((const double(*)[2])o.p, o.n), 1e-4, 1e-18);
    /* the most vertices: a 256-gon of radius 40 mm, its first vertex repeated
       on line 257 */
    static char most[257 * 48];
    char *s = most;
    for (int i = 0; i <= AMPH_OUTLINE_MAX; i++) {
        double t = 2.0 * PI * (i % AMPH_OUTLINE_MAX) / AMPH_OUTLINE_MAX;
        s += sprintf(s, "%.17g %.17g\n", 40.0 * cos(t), 40.0 * sin(t));
    }
    ENSURE(amph_outline_parse(most, "feet/most.foot", &o, &e) == 0);
    ENSURE(o.n == AMPH_OUTLINE_MAX && o.line[AMPH_OUTLINE_MAX - 1] == AMPH_OUTLINE_MAX);
    /* counterclockwise input is kept as it is */
    ENSURE(amph_outline_parse("0 0\n10 0\n10 10\n0 10\n0 0", "feet/ccw.foot", &o, &e) == 0);
    ENSURE(o.n == 4 && o.p[1][0] == 0.010 && o.p[1][1] == 0.0 && o.line[1] == 2);
}

AMPH_TEST(outline, parse_refusals) {
    /* every message names the file and, where one applies, the line */
    ENSURE(refused_with("0 0\n10 0\n10 10\n0 10\n",
                        "feet/x.foot:4: the outline is not closed: the last vertex (0, 10) mm is not the first "
                        "(0, 0) mm; repeat the first vertex on the last line"));
    ENSURE(refused_with("0 0\n# two\n12 abc\n", "feet/x.foot:3: expected two numbers \"x y\" in mm, got \"12 abc\""));
    ENSURE(refused_with("0 0\n10 0 5\n", "feet/x.foot:2: expected two numbers \"x y\" in mm, got \"10 0 5\""));
    ENSURE(refused_with("0 0\nnan 3\n", "feet/x.foot:2: expected two numbers"));
    ENSURE(refused_with("0 0\n1e999 3\n", "feet/x.foot:2: expected two numbers"));
    ENSURE(refused_with("0 0\n10,,3\n", "feet/x.foot:2: expected two numbers"));
    ENSURE(refused_with("0 0\n10 0\n0 0\n", "feet/x.foot: fewer than 3 vertices (2)"));
    ENSURE(refused_with("# nothing\n\n", "feet/x.foot: fewer than 3 vertices (0)"));
    /* a bow-tie: the edges from lines 2 and 4 cross at (5, 5) mm */
    ENSURE(refused_with("# bow-tie\n0 0\n10 10\n10 0\n0 10\n0 0\n",
                        "feet/x.foot:2: the outline crosses itself: the edge from line 2 crosses the edge "
                        "from line 4"));
    /* a vertex on another edge: touching is crossing for Box2D */
    ENSURE(refused_with("0 0\n20 0\n20 20\n10 0\n0 20\n0 0\n", "feet/x.foot:1: the outline crosses itself: the edge "
                                                               "from line 1 touches the edge from line 3"));
    /* collinear points: no area */
    ENSURE(refused_with("0 0\n10 0\n20 0\n0 0\n", "feet/x.foot: the outline has zero area"));
    ENSURE(refused_with("0 0\n10 0\n20 0\n30 0\n0 0\n", "feet/x.foot: the outline has zero area"));
    /* a spike folding back along the edge before it ends on that edge */
    ENSURE(refused_with("0 0\n20 0\n20 10\n20 5\n0 10\n0 0\n", "feet/x.foot:2: the outline crosses itself: the edge "
                                                               "from line 2 touches the edge from line 4"));
    ENSURE(refused_with("0 0\n60 0\n0 10\n0 0\n", "feet/x.foot:2: vertex (60, 0) mm lies 60 mm from the leg's end, "
                                                  "beyond the 50 mm limit"));
    ENSURE(refused_with("0 0\n10 0\n10 0\n10 10\n0 0\n", "feet/x.foot:3: vertex (10, 0) mm repeats the one on line 2"));
    /* 258 vertex lines: the 257th distinct vertex (line 258 with the repeat) is one too many */
    static char many[258 * 16];
    char *s = many;
    for (int i = 0; i < 258; i++) s += sprintf(s, "%d %d\n", i % 40, i / 40);
    ENSURE(refused_with(many, "feet/x.foot:258: more than 256 vertices"));
}

AMPH_TEST(outline, check_refusals) {
    /* the check itself: built-in outlines have no lines, so it names vertices */
    amph_outline o = {.n = 3, .p = {{0, 0}, {0, 0.01}, {0.01, 0}}};
    amph_err e = {{0}};
    ENSURE(amph_outline_check(&o, "t", &e) < 0);
    ENSURE(strstr(e.msg, "t: the outline runs clockwise"));
    o.p[1][0] = NAN;
    ENSURE(amph_outline_check(&o, "t", &e) < 0);
    ENSURE(strstr(e.msg, "t: vertex 2 (nan, 10) mm is not finite"));
    o.n = 2;
    ENSURE(amph_outline_check(&o, "t", &e) < 0);
    ENSURE(strstr(e.msg, "t: fewer than 3 vertices (2)"));
    /* a vertex 0.05 mm in from the limit passes; 0.01 mm out of it does not */
    amph_outline b = {.n = 3, .p = {{0, -0.04995}, {0.04995, 0.04995}, {0, 0.04995}}};
    ENSURE(amph_outline_check(&b, "t", &e) == 0);
    b.p[1][0] = 0.05001;
    ENSURE(amph_outline_check(&b, "t", &e) < 0);
    ENSURE(strstr(e.msg, "t: vertex 2 (50.01, 49.95) mm lies 50.01 mm from the leg's end, beyond the 50 mm limit"));
}

/* The pieces of o at tol: each 3..8 vertices, convex and counterclockwise;
   returns their count (or the call's negative value) and their area sum. */
static int pieces_of(const amph_outline *o, double tol, int max, double *sum) {
    amph_convex pc[64];
    amph_err e = {{0}};
    int n = amph_outline_convex_pieces(o, tol, pc, max, &e);
    *sum = 0.0;
    if (n < 0) fprintf(stderr, "  convex pieces: %s\n", e.msg);
    for (int i = 0; i < n; i++) {
        if (pc[i].n < 3 || pc[i].n > 8 || !convex_ccw((const double(*)[2])pc[i].p, pc[i].n)) return -100;
        *sum += area((const double(*)[2])pc[i].p, pc[i].n);
    }
    return n;
}

AMPH_TEST(outline, convex_pieces_d) {
    /* The D at 0.1 mm: a convex outline, simplified (removing the arc's
       slivers: under 1 % of the area) and fanned into at most 8 pieces. */
    amph_outline o;
    amph_err e;
    ENSURE(amph_outline_builtin(AMPH_SHAPE_D, R1, R2, 0.5, &o, &e) == 0);
    double sum;
    int n = pieces_of(&o, 1e-4, 8, &sum);
    ENSURE(n >= 1 && n <= 8);
    ENSURE(sum <= A_D * (1.0 + 1e-12));
    ENSURE_NEAR(sum, A_D, 0.01 * A_D);
    /* without simplifying, 65 vertices fan into ceil(63 / 6) = 11 pieces, exactly the area */
    n = pieces_of(&o, 0.0, 64, &sum);
    ENSURE(n == 11);
    ENSURE_NEAR(sum, A_D, 1e-12 * A_D);
    /* every built-in cuts into pieces that hold 99 % of it */
    for (int s = AMPH_SHAPE_D; s <= AMPH_SHAPE_PLATE; s++) {
        ENSURE(amph_outline_builtin(s, R1, R2, 0.5, &o, &e) == 0);
        n = pieces_of(&o, 1e-4, 8, &sum);
        ENSURE(n >= 1 && n <= 8);
        ENSURE_NEAR(sum, A_D, 0.01 * A_D);
    }
}

AMPH_TEST(outline, convex_pieces_l_shape) {
    /* An L: a 20 x 20 mm square less its 10 x 10 mm top-right quarter,
       300 mm^2, not convex. Its pieces are exact (no vertex is within
       0.1 mm of a chord): their areas sum to 3e-4 m^2 to 1e-12 relative. */
    amph_outline o;
    amph_err e;
    ENSURE(amph_outline_parse("0 0\n20 0\n20 10\n10 10\n10 20\n0 20\n0 0\n", "l.foot", &o, &e) == 0);
    double sum;
    int n = pieces_of(&o, 1e-4, 8, &sum);
    ENSURE(n == 2); /* two rectangles: the fewest convex pieces of an L */
    ENSURE_NEAR(sum, 3e-4, 1e-12 * 3e-4);
    /* a comb, three teeth on a bar: at least 4 pieces, more than 2 allowed */
    ENSURE(amph_outline_parse("0 0\n40 0\n40 20\n35 20\n35 5\n25 5\n25 20\n20 20\n20 5\n10 5\n10 20\n5 20\n5 5\n"
                              "0 5\n0 0\n",
                              "comb.foot", &o, &e) == 0);
    amph_convex pc[2];
    ENSURE(amph_outline_convex_pieces(&o, 1e-4, pc, 2, &e) < 0);
    ENSURE(strstr(e.msg, "more than the 2 allowed"));
    n = pieces_of(&o, 1e-4, 64, &sum);
    ENSURE(n >= 4);
    ENSURE_NEAR(sum, area((const double(*)[2])o.p, o.n), 1e-12 * 4e-4);
}

AMPH_TEST(outline, convex_pieces_polygon) {
    /* A regular 20-gon of radius 20 mm: convex, no vertex within 0.1 mm of
       the chord past it (the sagitta is 20 (1 - cos 18 deg) = 0.98 mm), so
       it fans into ceil((20 - 2) / 6) = 3 pieces holding exactly its area
       (1e-12 relative). Two allowed is refused. */
    amph_outline o = {.n = 20};
    for (int i = 0; i < 20; i++) {
        o.p[i][0] = 0.02 * cos(2.0 * PI * i / 20.0);
        o.p[i][1] = 0.02 * sin(2.0 * PI * i / 20.0);
    }
    const double A = 10.0 * 0.02 * 0.02 * sin(2.0 * PI / 20.0); /* 20 triangles of r^2 sin(18 deg) / 2 */
    double sum;
    ENSURE(pieces_of(&o, 1e-4, 8, &sum) == 3);
    ENSURE_NEAR(sum, A, 1e-12 * A);
    amph_convex pc[2];
    amph_err e = {{0}};
    ENSURE(amph_outline_convex_pieces(&o, 1e-4, pc, 2, &e) < 0);
    ENSURE(strstr(e.msg, "needs 3 convex pieces, more than the 2 allowed"));
}

/* A saw: a flat back face 20 mm high and a front of n teeth 3 mm deep, each
   tooth a concave corner: n = 20 teeth need 21 convex pieces, at least one
   per tooth and the bar. Outline in m. */
static void saw(amph_outline *o, int teeth) {
    o->n = 0;
    o->p[o->n][0] = 0.0, o->p[o->n++][1] = -0.010;
    for (int k = 0; k < 2 * teeth; k++) {
        o->p[o->n][0] = k % 2 == 0 ? 0.007 : 0.004;
        o->p[o->n++][1] = -0.010 + 0.010 * (k + 1) / teeth;
    }
    o->p[o->n][0] = 0.0, o->p[o->n++][1] = 0.010;
    for (int k = 0; k < o->n; k++) o->line[k] = k + 1;
}

AMPH_TEST(outline, collision_limit_is_told_at_set) {
    /* A foot outline that needs more convex pieces than a world gives a foot
       (AMPH_FOOT_MAX_PIECES, 16) is refused when it is set, with the count,
       not later when a world is built; one with 8 teeth is taken. A convex
       outline of many points collides as one 8-gon. */
    amph_spec m;
    amph_spec_default(&m);
    amph_outline o;
    amph_err e = {{0}};
    saw(&o, 20);
    ENSURE(amph_outline_check(&o, "saw.foot", &e) == 0);
    ENSURE(amph_spec_set_foot_outline(&m, -1, &o, "saw.foot", &e) < 0);
    ENSURE(strstr(e.msg, "saw.foot") && strstr(e.msg, "more than the 16 allowed"));
    ENSURE(m.foot[0].shape != AMPH_SHAPE_FILE);
    saw(&o, 6);
    ENSURE(amph_spec_set_foot_outline(&m, -1, &o, "saw6.foot", &e) == 0);
    amph_convex pc[AMPH_FOOT_MAX_PIECES];
    const int n6 = amph_outline_collision_pieces(&o, pc, &e);
    ENSURE(n6 >= 7 && n6 <= AMPH_FOOT_MAX_PIECES);
    /* a spec changed behind set's back is refused by the check, as clearly */
    saw(&m.foot_outline[1], 20);
    ENSURE(amph_spec_check(&m, &e) < 0 && strstr(e.msg, "more than the 16 allowed"));
    amph_outline circle = {.n = 64};
    for (int i = 0; i < 64; i++) circle.p[i][0] = 0.005 * cos(2.0 * PI * i / 64), circle.p[i][1] = 0.005 * sin(2.0 * PI * i / 64);
    ENSURE(amph_outline_collision_pieces(&circle, pc, &e) == 1 && pc[0].n == 8);
}
