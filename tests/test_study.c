// SPDX-License-Identifier: MIT
// Studies: grid and list sweeps give the rows single sweeps give, byte for
// byte; a failed point is kept with its status while the rest completes;
// the provenance line re-runs to the same bytes; shards run under GNU
// parallel merge to the unsharded sweep byte for byte. Through the real
// program (AMPH_BINARY), in a folder under /tmp.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ensure.h"

#ifndef AMPH_BINARY
#error "AMPH_BINARY must name the amphibox program"
#endif

static char g_dir[40];

static int sh(const char *cmd) {
    char full[4400];
    snprintf(full, sizeof full, "cd '%s' && %s", g_dir, cmd);
    int rc = system(full);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static int amph(const char *commands) {
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' -c '%s' >>log 2>&1", g_dir, AMPH_BINARY, commands);
    int rc = system(cmd);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static char *slurp(const char *name) {
    char p[128];
    snprintf(p, sizeof p, "%s/%s", g_dir, name);
    FILE *f = fopen(p, "rb");
    if (!f) return NULL;
    static char bufs[8][1 << 16];
    static int next;
    char *b = bufs[next++ % 8];
    size_t n = fread(b, 1, sizeof bufs[0] - 1, f);
    b[n] = '\0';
    fclose(f);
    return b;
}

/* The CSV's data rows: after its provenance and header lines. */
static const char *rows_of(const char *csv) {
    if (!csv) return "";
    int lines = 0;
    for (const char *p = csv; *p; p++)
        if (*p == '\n' && ++lines == 2) return p + 1;
    return "";
}

static void setup(void) {
    snprintf(g_dir, sizeof g_dir, "/tmp/amph_study_XXXXXX");
    if (!mkdtemp(g_dir)) g_dir[0] = '\0';
}

static void teardown(void) {
    char cmd[80];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
    if (system(cmd) != 0) fprintf(stderr, "  could not remove %s\n", g_dir);
}

#define SHORT " settle 1 measure 1"

AMPH_TEST(study, grid_and_list_rows_are_single_sweeps_rows) {
    setup();
    ENSURE(g_dir[0]);
    ENSURE(amph("sweep motor.omega 20,30 foot.cx_back 1.65 2.15 0.5" SHORT " out grid.csv") == 0);
    ENSURE(amph("set foot.cx_back 1.65; sweep motor.omega 20,30" SHORT " out a.csv") == 0);
    ENSURE(amph("set foot.cx_back 2.15; sweep motor.omega 20,30" SHORT " out b.csv") == 0);
    ENSURE(amph("sweep motor.omega 20 30 10" SHORT " out range.csv") == 0);
    ENSURE(amph("sweep motor.omega 20,30" SHORT " out list.csv") == 0);
    const char *grid = slurp("grid.csv"), *a = slurp("a.csv"), *b = slurp("b.csv");
    ENSURE(grid && a && b);
    /* header: both swept parameters, then the metrics and the status */
    ENSURE(strstr(grid, "\nmotor.omega[rad/s],foot.cx_back[-],speed[m/s],") != NULL);
    /* rows, first axis slowest: (20, 1.65), (20, 2.15), (30, 1.65), (30, 2.15) */
    char ra[2][512], rb[2][512];
    const char *pa = rows_of(a), *pb = rows_of(b);
    for (int k = 0; k < 2; k++) {
        size_t la = strcspn(pa, "\n"), lb = strcspn(pb, "\n");
        snprintf(ra[k], sizeof ra[k], "%.*s", (int)la, pa);
        snprintf(rb[k], sizeof rb[k], "%.*s", (int)lb, pb);
        pa += la + (pa[la] != '\0'), pb += lb + (pb[lb] != '\0');
    }
    /* a grid row is the single sweep's row with the second value put in */
    char want[4096];
    const char *ca = strchr(ra[0], ','), *cb = strchr(rb[0], ','), *ca1 = strchr(ra[1], ','), *cb1 = strchr(rb[1], ',');
    ENSURE(ca && cb && ca1 && cb1);
    snprintf(want, sizeof want, "20,1.65%s\n20,2.15%s\n30,1.65%s\n30,2.15%s\n", ca, cb, ca1, cb1);
    if (strcmp(rows_of(grid), want)) fprintf(stderr, "  grid:\n%s  want:\n%s", rows_of(grid), want);
    ENSURE(!strcmp(rows_of(grid), want));
    /* a list gives the range's rows */
    ENSURE(!strcmp(rows_of(slurp("range.csv")), rows_of(slurp("list.csv"))));
    teardown();
}

AMPH_TEST(study, failed_point_is_kept_and_the_rest_completes) {
    setup();
    ENSURE(g_dir[0]);
    /* 300 rad/s turns the eccentric 0.3 rad a step at 1 ms: too far */
    ENSURE(amph("sweep motor.omega 24,300,30 settle 0.2 measure 0.5 out f.csv") == 1);
    const char *csv = slurp("f.csv"), *log = slurp("log");
    ENSURE(csv && log);
    const char *r = rows_of(csv);
    ENSURE(!strncmp(r, "24,", 3) && strstr(r, ",ok\n300,nan,nan,nan,nan,nan,nan,nan,nan,unresolved\n30,") &&
           strstr(r, "\n30,") && strstr(strstr(r, "\n30,"), ",ok\n"));
    ENSURE(strstr(log, "sweep: wrote f.csv (3 points, ") != NULL);
    ENSURE(strstr(log, "-c: sweep: 1 of 3 points failed (status column; the first: motor.omega = 300 rad/s: sim: at "
                       "t = 0.0010 s the eccentric turns 0.3 rad a step") != NULL);
    teardown();
}

AMPH_TEST(study, provenance_reruns_to_the_same_bytes) {
    setup();
    ENSURE(g_dir[0]);
    ENSURE(amph("set foot.r2 0.0065; set water.cv 1.25; sweep motor.omega 20 32 4 foot.cx_fwd 1.15,1.65" SHORT
                " out p.csv threads 2") == 0);
    const char *p = slurp("p.csv");
    ENSURE(p && !strncmp(p, "# amphibox ", 11));
    /* what differs from the defaults, exactly, and the sweep without out
       or threads */
    ENSURE(strstr(p, "; reproduce: amphibox -c \"set foot.r2 0.0065; set water.cv 1.25; sweep motor.omega 20 32 4 "
                     "foot.cx_fwd 1.15,1.65 settle 1 measure 1\"\n") != NULL);
    char cmd[512];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' --rerun p.csv > again.csv 2>>log", g_dir, AMPH_BINARY);
    ENSURE(system(cmd) == 0);
    ENSURE(!strcmp(slurp("again.csv"), p));
    teardown();
}

/* The text of a PNG's tEXt "Comment" chunk, or NULL. */
static const char *png_comment(const char *png, size_t n) {
    static char text[8192];
    for (size_t i = 8; i + 12 <= n;) {
        const unsigned char *u = (const unsigned char *)png + i;
        size_t len = (size_t)u[0] << 24 | (size_t)u[1] << 16 | (size_t)u[2] << 8 | u[3];
        if (!memcmp(u + 4, "tEXtComment", 11) && len > 8 && len - 8 < sizeof text) {
            memcpy(text, u + 16, len - 8);
            text[len - 8] = '\0';
            return text;
        }
        i += 12 + len;
    }
    return NULL;
}

AMPH_TEST(study, every_file_says_how_to_make_it_again) {
    /* a one-shot trace in its first line, a trace start .. stop in its last,
       an optimisation's evaluations in their first, a chart in its PNG's
       comment and its SVG's first comment; re-run from the CSVs, the same
       bytes */
    setup();
    ENSURE(g_dir[0]);
    ENSURE(amph("set motor.omega 30; trace a.csv 0.05 rate 100; trace start b.csv; run 0.02; trace stop;"
                "optimize speed[BL/s] max over motor.omega 30 36 settle 1 measure 1 evals 4 out o.csv;"
                "plot a.csv t front.fx out a.png; plot a.csv t front.fx out a.svg") == 0);
    const char *a = slurp("a.csv"), *b = slurp("b.csv"), *o = slurp("o.csv");
    ENSURE(a && !strncmp(a, "# amphibox ", 11) &&
           strstr(a, "; reproduce: amphibox -c \"set motor.omega 30; trace a.csv 0.05 rate 100\"\n"));
    const char *last = b ? strrchr(b, '#') : NULL;
    ENSURE(last && !strncmp(last, "# amphibox ", 11) &&
           strstr(last, "; reproduce: amphibox -c \"set motor.omega 30; run 0.05; trace start b.csv; run 0.02; "
                        "trace stop\"\n"));
    ENSURE(o && strstr(o, "optimize speed[BL/s] max over motor.omega 30 36 settle 1 measure 1 evals 4 out o.csv\"\n"));
    char path[256];
    snprintf(path, sizeof path, "%s/a.png", g_dir);
    FILE *f = fopen(path, "rb");
    ENSURE(f != NULL);
    static char png[1 << 20];
    size_t n = fread(png, 1, sizeof png, f);
    fclose(f);
    const char *pc = png_comment(png, n);
    ENSURE(pc && strstr(pc, "; reproduce: amphibox -c \"set motor.omega 30; run 0.05; run 0.02; plot a.csv t front.fx "
                            "out a.png\""));
    const char *svg = slurp("a.svg");
    ENSURE(svg && strstr(svg, "?>\n<!-- amphibox ") && strstr(svg, "plot a.csv t front.fx out a.svg\" -->\n"));
    /* again from each CSV, to standard output: the same bytes, and the
       file itself left as it was */
    static const char *const made[] = {"a.csv", "b.csv", "o.csv"};
    for (int k = 0; k < 3; k++) {
        char cmd[512];
        snprintf(cmd, sizeof cmd, "cd '%s' && cp %s first.csv && '%s' --rerun %s > again.csv 2>>log", g_dir, made[k],
                 AMPH_BINARY, made[k]);
        ENSURE(system(cmd) == 0);
        const char *first = slurp("first.csv"), *again = slurp("again.csv"), *now = slurp(made[k]);
        ENSURE(first && again && now && !strcmp(first, again) && !strcmp(first, now));
    }
    teardown();
}

AMPH_TEST(study, shards_under_gnu_parallel_merge_to_the_whole) {
    /* GNU parallel runs the four shards of a grid (two at a time); merge
       puts them back: byte for byte the unsharded sweep. Missing, repeated
       or foreign shards are refused. */
    setup();
    ENSURE(g_dir[0]);
    if (system("command -v parallel >/dev/null 2>&1") != 0) {
        fprintf(stderr, "  GNU parallel is not installed (sh .ci/setup.sh installs it)\n");
        ENSURE(0);
    }
    const char *sweep = "sweep motor.omega 20 34 2 foot.cx_back 1.65,2.15" SHORT;
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s out whole.csv", sweep);
    ENSURE(amph(cmd) == 0);
    char par[2048];
    snprintf(par, sizeof par,
             "parallel --will-cite --halt now,fail=1 -j2 '%s' -c '\"%s shard {}/4 out s{}.csv\"' ::: 1 2 3 4 >>log 2>&1",
             AMPH_BINARY, sweep);
    ENSURE(sh(par) == 0);
    snprintf(cmd, sizeof cmd, "'%s' merge merged.csv s3.csv s1.csv s4.csv s2.csv >>log 2>&1", AMPH_BINARY);
    ENSURE(sh(cmd) == 0);
    const char *whole = slurp("whole.csv"), *merged = slurp("merged.csv");
    ENSURE(whole && merged && strlen(whole) > 500);
    ENSURE(!strcmp(whole, merged));
    /* a shard holds every fourth point */
    ENSURE(strstr(slurp("s2.csv"), "; shard 2/4\n") != NULL);
    snprintf(cmd, sizeof cmd, "'%s' merge bad.csv s1.csv s2.csv s3.csv >>log 2>&1", AMPH_BINARY);
    ENSURE(sh(cmd) == 1 && strstr(slurp("log"), "merge: 3 of 4 shards given: missing 4/4"));
    snprintf(cmd, sizeof cmd, "'%s' merge bad.csv s1.csv s2.csv s3.csv s3.csv >>log 2>&1", AMPH_BINARY);
    ENSURE(sh(cmd) == 1 && strstr(slurp("log"), "are both shard 3/4"));
    char bad[96];
    snprintf(bad, sizeof bad, "%s/bad.csv", g_dir);
    ENSURE(access(bad, F_OK) != 0);
    teardown();
}

/* The value after "NAME " on the first line of text that has it. */
static double value_after(const char *text, const char *name) {
    const char *p = text ? strstr(text, name) : NULL;
    return p ? strtod(p + strlen(name), NULL) : -1e300;
}

AMPH_TEST(study, optimize_finds_the_known_peak_and_a_faster_foot) {
    /* through the command path: the speed against motor.omega peaks at 34.5
       rad/s (Figure 9's sweep, 0.5 rad/s apart; paper.figure9_peak); BOBYQA
       over 26..42 must find it within half a step; over the foot's size and
       the motor's speed it must beat the default foot's 0.500 BL/s
       (measured: 0.803 BL/s, r1 5.1 mm, r2 12 mm, 40.5 rad/s) */
    setup();
    ENSURE(g_dir[0]);
    ENSURE(amph("optimize speed[BL/s] max over motor.omega 26 42 settle 10 measure 10 evals 40 out o.csv") == 0);
    const char *log = slurp("log");
    const char *result = log ? strstr(log, "optimize: max speed ") : NULL;
    ENSURE(result);
    ENSURE(fabs(value_after(result, "motor.omega = ") - 34.5) < 0.5);
    ENSURE(value_after(result, "max speed ") > 0.499);
    ENSURE(strstr(slurp("o.csv"), "\nmotor.omega[rad/s],speed[m/s],") != NULL);
    ENSURE(amph("optimize speed[BL/s] max over foot.r1 5mm 15mm foot.r2 4mm 12mm motor.omega 26 44 settle 10 "
                "measure 10 evals 80") == 0);
    log = slurp("log");
    const char *second = strstr(strstr(log, "optimize: max speed ") + 1, "optimize: max speed ");
    ENSURE(second && value_after(second, "max speed ") > 0.55);
    ENSURE(amph("optimize speed max over motor.omega 26 42") == 1);
    ENSURE(strstr(slurp("log"), "'speed' is speed[m/s] or speed[BL/s]: name one with its unit") != NULL);
    teardown();
}

AMPH_TEST(study, fit_recovers_known_drag_coefficients) {
    /* measurements made by the model itself with c_x,f 1.4 and c_x,b 2.5:
       fitted from the defaults (1.15, 2.15) they come back within 2 % */
    setup();
    ENSURE(g_dir[0]);
    ENSURE(amph("set foot.cx_fwd 1.4; set foot.cx_back 2.5; sweep motor.omega 20,26,30,34,38,44 settle 10 measure 10 "
                "out meas.csv") == 0);
    ENSURE(amph("fit foot.cx_fwd foot.cx_back to meas.csv out fitted.csv") == 0);
    const char *log = slurp("log");
    ENSURE(log && strstr(log, "fit: 6 points of meas.csv"));
    const double fwd = value_after(log, "  foot.cx_fwd "), back = value_after(log, "  foot.cx_back ");
    if (fabs(fwd - 1.4) > 0.028 || fabs(back - 2.5) > 0.05) fprintf(stderr, "  fitted %g, %g\n", fwd, back);
    ENSURE(fabs(fwd - 1.4) <= 0.02 * 1.4);
    ENSURE(fabs(back - 2.5) <= 0.02 * 2.5);
    ENSURE(strstr(slurp("fitted.csv"), "motor.omega[rad/s],measured[m/s],model[m/s]\n20,") != NULL);
    teardown();
}

/* 1 when text has `what`. */
static int has(const char *text, const char *what) { return text && strstr(text, what) != NULL; }

/* Types the lines into the interactive console, which reports each error
   ("repl: ...") and carries on: many refusals for one start. Its exit
   status. */
static int amph_typed(const char *lines) {
    char path[96];
    snprintf(path, sizeof path, "%s/typed", g_dir);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fputs(lines, f);
    fclose(f);
    char cmd[512];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' -i < typed >>log 2>&1 && rm typed", g_dir, AMPH_BINARY);
    int rc = system(cmd);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/* The names in the test folder but the log, sorted, each followed by a
   space. */
static const char *listing(void) {
    static char out[1024];
    char cmd[160];
    snprintf(cmd, sizeof cmd, "cd '%s' && ls -A | grep -v '^log$' | sort | tr '\\n' ' '", g_dir);
    FILE *p = popen(cmd, "r");
    size_t n = p ? fread(out, 1, sizeof out - 1, p) : 0;
    out[n] = '\0';
    if (p) pclose(p);
    return out;
}

AMPH_TEST(study, optimize_refuses_a_parameter_named_twice) {
    /* one parameter twice, and a both-feet row with one of the rows it
       sets: refused, one line naming them, before any evaluation; the two
       feet's own rows are two parameters */
    setup();
    ENSURE(g_dir[0]);
    ENSURE(amph("optimize speed[BL/s] max over foot.front.r1 8mm 12mm foot.hind.r1 8mm 12mm" SHORT " evals 2;"
                "optimize speed[BL/s] max over motor.omega 26 42 motor.omega 30 40" SHORT " evals 4") == 1);
    const char *log = slurp("log");
    ENSURE(has(log, "optimize: max speed ") && !has(strstr(log, "optimize: max speed ") + 1, "optimize: max "));
    ENSURE(has(log, "-c: optimize: motor.omega is named twice: give each parameter once, with one LO HI\n"));
    ENSURE(amph_typed("optimize speed[BL/s] max over foot.hind.r1 5mm 15mm foot.r1 5mm 15mm" SHORT " evals 4\n"
                      "optimize speed[BL/s] max over foot.r1 5mm 15mm motor.omega 26 42 foot.front.r1 5mm 15mm" SHORT
                      " evals 4\n") == 0);
    log = slurp("log");
    ENSURE(has(log, "repl: optimize: foot.hind.r1 and foot.r1 set the same value (foot.r1 sets both feet): name one "
                    "of them\n"));
    ENSURE(has(log, "repl: optimize: foot.r1 and foot.front.r1 set the same value (foot.r1 sets both feet): name one "
                    "of them\n"));
    ENSURE(!has(strstr(log, "optimize: max speed ") + 1, "optimize: max "));
    teardown();
}

AMPH_TEST(study, optimize_refuses_what_cannot_change_the_metric) {
    /* rows no world reads (modes only), a view setting, and metrics.settle
       (every evaluation settles for optimize's own settle, given or not,
       15 s unless given): refused before any evaluation, saying why */
    setup();
    ENSURE(g_dir[0]);
    ENSURE(amph("optimize speed[BL/s] max over motor.omega 26 42 robot.k_L 1e6 1e7" SHORT " evals 4") == 1);
    ENSURE(has(slurp("log"), "-c: optimize: robot.k_L cannot change speed[BL/s]: the simulation does not read it"));
    ENSURE(amph_typed("optimize speed[BL/s] max over robot.beam_b 1mm 3mm" SHORT " evals 4\n"
                      "optimize speed[BL/s] max over robot.E 100GPa 300GPa" SHORT " evals 4\n"
                      "optimize speed[m/s] max over metrics.settle 1 10 motor.omega 26 42 settle 2 measure 1 evals 4\n"
                      "optimize speed[m/s] max over metrics.settle 1 10 evals 4\n"
                      "optimize speed[m/s] max over render.width 320 640" SHORT " evals 4\n") == 0);
    const char *log = slurp("log");
    ENSURE(has(log, "repl: optimize: robot.beam_b cannot change speed[BL/s]: the simulation does not read it"));
    ENSURE(has(log, "repl: optimize: robot.E cannot change speed[BL/s]: the simulation does not read it"));
    ENSURE(has(log, "repl: optimize: metrics.settle is not read by optimize: each evaluation settles for its own "
                    "settle time (2 s here; the settle option sets it)\n"));
    ENSURE(has(log, "repl: optimize: metrics.settle is not read by optimize: each evaluation settles for its own "
                    "settle time (15 s here; the settle option sets it)\n"));
    ENSURE(has(log, "repl: optimize: render.width is a view setting, not a physics parameter: no evaluation reads "
                    "it\n"));
    /* not one evaluation ran */
    ENSURE(!has(log, "optimize: max ") && !has(log, "BOBYQA"));
    teardown();
}

AMPH_TEST(study, optimize_checks_its_out_file_before_the_first_evaluation) {
    /* a folder missing above the last, a folder, a path through a file:
       refused before the work starts (no plan, no result printed), nothing
       left behind */
    setup();
    ENSURE(g_dir[0]);
    ENSURE(sh("mkdir dir.csv && echo x > file") == 0);
    ENSURE(amph("optimize speed[BL/s] max over motor.omega 26 42 settle 10 measure 10 evals 30 out nope/deeper/o.csv")
           == 1);
    ENSURE(has(slurp("log"), "-c: optimize: cannot write 'nope/deeper/o.csv': folder 'nope/deeper' does not exist\n"));
    ENSURE(amph_typed("optimize speed[BL/s] max over motor.omega 26 42 settle 10 measure 10 evals 30 out dir.csv\n"
                      "optimize speed[BL/s] max over motor.omega 26 42 settle 10 measure 10 evals 30 out file/o.csv\n")
           == 0);
    const char *log = slurp("log");
    ENSURE(has(log, "repl: optimize: 'dir.csv' is a folder, not a file\n"));
    ENSURE(has(log, "repl: optimize: cannot write 'file/o.csv': a part of 'file' is a file, not a folder\n"));
    ENSURE(!has(log, "optimize: max ") && !has(log, "BOBYQA"));
    ENSURE(!strcmp(listing(), "dir.csv file "));
    ENSURE(sh("test -z \"$(ls -A dir.csv)\"") == 0);
    teardown();
}

AMPH_TEST(study, optimize_says_it_is_local_and_where_it_starts) {
    /* before the work: BOBYQA is local, and it starts from the current
       values brought within the bounds (foot.r1 12 mm as set; motor.omega's
       24 rad/s raised to LO, 26), which is the first evaluation; the usage
       an error gives is the command's help line */
    setup();
    ENSURE(g_dir[0]);
    ENSURE(amph("set foot.r1 12mm; optimize speed[BL/s] max over foot.r1 5mm 15mm motor.omega 26 44" SHORT
                " evals 3 out o.csv; help optimize; optimize speed[BL/s] max under motor.omega 26 42") == 1);
    const char *log = slurp("log");
    const char *plan = strstr(log, "optimize: BOBYQA is local: it climbs to the nearest peak from foot.r1 = 0.012 m, "
                                   "motor.omega = 26 rad/s (the current values, within the bounds); search global "
                                   "looks over all the bounds\n");
    ENSURE(plan && has(plan, "optimize: max speed "));
    ENSURE(!strncmp(rows_of(slurp("o.csv")), "0.012,26,", 9));
    const char *help = strstr(log, "\noptimize METRIC ");
    ENSURE(help && has(help, " [search local|global] [out FILE.csv]\n"));
    char want[400];
    snprintf(want, sizeof want, "-c: optimize: usage: %.*s\n", (int)strcspn(help + 1, "\n"), help + 1);
    ENSURE(has(log, want));
    teardown();
}

/* The largest value in column col (0-based) of a CSV's data rows, and the
   first column's value on its row. */
static double best_row(const char *csv, int col, double *at) {
    double best = -1e300;
    for (const char *r = rows_of(csv); *r;) {
        const char *c = r;
        for (int k = 0; k < col && c; k++) c = strchr(c, ',') ? strchr(c, ',') + 1 : NULL;
        double v = c ? strtod(c, NULL) : -1e300;
        if (v > best) best = v, *at = strtod(r, NULL);
        r += strcspn(r, "\n");
        r += *r == '\n';
    }
    return best;
}

AMPH_TEST(study, optimize_search_global_finds_the_peak_a_sweep_finds) {
    /* the speed against the spine's length at 34 rad/s has two peaks: a
       19-point sweep finds the higher one, near 30 mm (measured: 0.0593
       m/s), and the lower near 90 mm (0.0428 m/s). BOBYQA from 85 mm keeps
       to the nearer one, below 0.8 of the sweep's best; search global must
       reach the sweep's best to 0.5 %, within one step (10 mm) of its
       point. Its evaluations are the same every time: rerun, the same
       bytes. */
    setup();
    ENSURE(g_dir[0]);
    ENSURE(amph("set motor.omega 34; sweep robot.L_h 20mm 200mm 10mm settle 2 measure 2 threads 2 out s.csv; "
                "optimize speed[m/s] max over robot.L_h 20mm 200mm settle 2 measure 2; "
                "optimize speed[m/s] max over robot.L_h 20mm 200mm settle 2 measure 2 search global evals 30 "
                "out g.csv") == 0);
    double at = 0.0;
    const double best = best_row(slurp("s.csv"), 1, &at);
    ENSURE(best > 0.0);
    const char *log = slurp("log");
    const char *local = strstr(log, "optimize: max speed ");
    const char *global = local ? strstr(local + 1, "optimize: max speed ") : NULL;
    ENSURE(local && global);
    const double vl = value_after(local, "max speed "), vg = value_after(global, "max speed ");
    const double xg = value_after(global, "robot.L_h = ");
    if (!(vl < 0.8 * best) || !(vg >= 0.995 * best) || !(fabs(xg - at) <= 0.010 + 1e-9))
        fprintf(stderr, "  sweep %g m/s at %g m; local %g m/s; global %g m/s at %g m\n", best, at, vl, vg, xg);
    ENSURE(vl < 0.8 * best);
    ENSURE(vg >= 0.995 * best);
    ENSURE(fabs(xg - at) <= 0.010 + 1e-9);
    ENSURE(has(global, "after 30 evaluations (NLopt MLSL-LDS + BOBYQA: "));
    ENSURE(has(log, "optimize: searching all the bounds in 30 evaluations: the current values (robot.L_h = 0.085 m)"));
    char cmd[512];
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' --rerun g.csv --out g1.csv >>log 2>&1", g_dir, AMPH_BINARY);
    ENSURE(system(cmd) == 0);
    ENSURE(!strcmp(slurp("g1.csv"), slurp("g.csv")));
    teardown();
}

AMPH_TEST(study, fit_refuses_a_residual_that_is_not_finite) {
    /* 1e200 m/s squares past the largest double; three of 1e154 square
       each to 1e308, whose sum does not fit: each refused, naming the file
       (and the point), nothing written */
    setup();
    ENSURE(g_dir[0]);
    ENSURE(sh("printf 'motor.omega[rad/s],speed[m/s]\\n30,1e200\\n34,0.04\\n' > huge.csv && "
              "printf 'motor.omega[rad/s],speed[m/s]\\n30,1e154\\n34,-1e154\\n36,1e154\\n' > sum.csv") == 0);
    ENSURE(amph("fit foot.cx_fwd to huge.csv" SHORT " evals 10 out fitted.csv") == 1);
    ENSURE(has(slurp("log"), "-c: fit: huge.csv: the point at motor.omega = 30 rad/s, measured 1e+200 m/s, gives a "
                             "residual whose square is not finite (model "));
    ENSURE(amph("fit foot.cx_fwd to sum.csv" SHORT " evals 10 out fitted.csv") == 1);
    ENSURE(has(slurp("log"), "-c: fit: sum.csv: the sum of the squared residuals of its 3 points is not finite\n"));
    ENSURE(!has(slurp("log"), "rms residual") && !has(slurp("log"), "fit: wrote"));
    ENSURE(!strcmp(listing(), "huge.csv sum.csv "));
    teardown();
}

/* Writes text to name in g_dir. */
static int put_file(const char *name, const char *text) {
    char p[128];
    snprintf(p, sizeof p, "%s/%s", g_dir, name);
    FILE *f = fopen(p, "wb");
    if (!f) return -1;
    const int bad = fputs(text, f) < 0;
    return fclose(f) != 0 || bad ? -1 : 0;
}

/* shard with its data row `row` (0-based) edited: "del" removes it, "swap"
   swaps it with the next, "append" adds ",1" to it, "word" turns its
   second cell into "garbage"; into `to`. */
static int edit_shard(const char *from, const char *to, int row, const char *how) {
    char *text = slurp(from);
    if (!text) return -1;
    static char out[1 << 16];
    char *lines[256];
    int n = 0;
    for (char *save = NULL, *l = strtok_r(text, "\n", &save); l && n < 256; l = strtok_r(NULL, "\n", &save)) lines[n++] = l;
    const int k = 2 + row; /* after the provenance and header lines */
    if (k + 1 >= n + (strcmp(how, "swap") != 0)) return -1;
    size_t len = 0;
    out[0] = '\0';
    for (int i = 0; i < n; i++) {
        const char *l = lines[i];
        if (i == k && !strcmp(how, "del")) continue;
        if (!strcmp(how, "swap") && (i == k || i == k + 1)) l = lines[i == k ? k + 1 : k];
        if (i == k && !strcmp(how, "word")) {
            const char *comma = strchr(l, ',');
            const char *next = comma ? strchr(comma + 1, ',') : NULL;
            len += (size_t)snprintf(out + len, sizeof out - len, "%.*s,garbage%s\n", (int)(comma - l), l, next ? next : "");
            continue;
        }
        len += (size_t)snprintf(out + len, sizeof out - len, "%s%s\n", l, i == k && !strcmp(how, "append") ? ",1" : "");
    }
    return put_file(to, out);
}

AMPH_TEST(study, merge_checks_every_row_against_its_sweep) {
    /* A shard's rows are checked against the sweep its provenance names:
       a row deleted, two rows swapped, an extra field, a value that is no
       number and a status that is no status are each refused, naming the
       file and the line at fault (never another file), and nothing is
       written. 7 points in 3 shards (3, 2 and 2 rows: the count does not
       divide evenly); untouched, the merge is the unsharded sweep. */
    setup();
    ENSURE(g_dir[0]);
    const char *sweep = "sweep motor.omega 24 30 1 settle 0.5 measure 0.5";
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s out whole.csv; %s shard 1/3 out s1.csv; %s shard 2/3 out s2.csv; %s shard 3/3 out s3.csv",
             sweep, sweep, sweep, sweep);
    ENSURE(amph(cmd) == 0);
    snprintf(cmd, sizeof cmd, "'%s' merge m.csv s1.csv s2.csv s3.csv >>log 2>&1", AMPH_BINARY);
    ENSURE(sh(cmd) == 0);
    ENSURE(!strcmp(slurp("m.csv"), slurp("whole.csv")));
    static const struct {
        int row;
        const char *how, *msg;
    } bad[] = {
        {0, "del", "merge: bad.csv:3: motor.omega[rad/s] is 27 where point 1 of the sweep has 24"},
        {0, "swap", "merge: bad.csv:3: motor.omega[rad/s] is 27 where point 1 of the sweep has 24"},
        {2, "del", "merge: bad.csv: 2 rows where shard 1/3 of the sweep's 7 points holds 3"},
        {1, "append", "merge: bad.csv:4: 11 fields where the header (line 2) has 10"},
        {1, "word", "merge: bad.csv:4: column 2 (speed) is not a number: 'garbage'"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ENSURE(edit_shard("s1.csv", "bad.csv", bad[i].row, bad[i].how) == 0);
        ENSURE(sh("rm -f log out.csv") == 0);
        snprintf(cmd, sizeof cmd, "'%s' merge out.csv s2.csv bad.csv s3.csv >>log 2>&1", AMPH_BINARY);
        const int rc = sh(cmd);
        const char *log = slurp("log");
        if (rc != 1 || !log || !strstr(log, bad[i].msg)) fprintf(stderr, "  case %zu (%s): %s", i, bad[i].how, log);
        ENSURE(rc == 1 && strstr(log, bad[i].msg));
        char p[128];
        snprintf(p, sizeof p, "%s/out.csv", g_dir);
        ENSURE(access(p, F_OK) != 0);
    }
    /* a status that is no point's */
    char *s3 = slurp("s3.csv");
    char *ok = s3 ? strstr(s3, ",ok\n") : NULL;
    ENSURE(ok != NULL);
    memcpy(ok, ",ko\n", 4);
    ENSURE(put_file("bad.csv", s3) == 0);
    snprintf(cmd, sizeof cmd, "'%s' merge out.csv s1.csv s2.csv bad.csv >>log 2>&1", AMPH_BINARY);
    ENSURE(sh(cmd) == 1 && strstr(slurp("log"), "status 'ko' is no point's status"));
    teardown();
}

AMPH_TEST(study, fit_refuses_rows_with_extra_or_missing_fields) {
    /* the measurements are read as every CSV is: a row with a field more or
       less than its header is refused with its line, before any evaluation */
    setup();
    ENSURE(g_dir[0]);
    ENSURE(sh("printf 'motor.omega[rad/s],speed[m/s]\\n30,0.02\\n34,0.04,9\\n' > extra.csv && "
              "printf '# measured\\nmotor.omega[rad/s],speed[m/s]\\n30,0.02\\n34\\n' > short.csv") == 0);
    ENSURE(amph("fit foot.cx_fwd to extra.csv" SHORT " evals 10") == 1);
    ENSURE(has(slurp("log"), "-c: fit: extra.csv:3: 3 fields where the header (line 1) has 2\n"));
    ENSURE(amph("fit foot.cx_fwd to short.csv" SHORT " evals 10") == 1);
    ENSURE(has(slurp("log"), "-c: fit: short.csv:4: 1 field where the header (line 2) has 2\n"));
    ENSURE(!has(slurp("log"), "fit: 2 points"));
    teardown();
}
