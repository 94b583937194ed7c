// SPDX-License-Identifier: MIT
// Charts: the data a chart is drawn from is the CSV's (the rows in range, the
// columns named), a foot's horizontal force against time is shaded and its
// forward and backward impulses over whole turns are the integrals of the
// curve (checked against a fine numerical integration written here), and
// PLplot's PNG and SVG come out at the size asked for. Then bad input.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "chart.h"
#include "chart_plplot.h"
#include "ensure.h"

static char g_dir[32];

static const char *tmp_path(const char *name) {
    static char p[128];
    if (!g_dir[0]) {
        snprintf(g_dir, sizeof g_dir, "/tmp/amph_plot_XXXXXX");
        if (!mkdtemp(g_dir)) return NULL;
    }
    snprintf(p, sizeof p, "%s/%s", g_dir, name);
    return p;
}

static void tmp_clear(void) {
    char cmd[80];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", g_dir);
    if (g_dir[0] && system(cmd) != 0) fprintf(stderr, "  could not remove %s\n", g_dir);
    g_dir[0] = '\0';
}

/* A trace-like CSV: 2 s at 1 kHz, an eccentric at 10 rad/s, a front foot's
   fx = sin(theta) + 0.3 and a column in m. */
static int write_trace(const char *path) {
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f, "t[s],rotor_angle[rad],front.fx[N],com_x[m]\n");
    for (int k = 0; k <= 2000; k++) {
        double t = 1e-3 * k, th = 10.0 * t;
        fprintf(f, "%.12g,%.12g,%.12g,%.12g\n", t, th, sin(th) + 0.3, 0.01 * t);
    }
    return fclose(f);
}

AMPH_TEST(plot, chart_data_is_the_csv) {
    const char *p = tmp_path("trace.csv");
    ENSURE(p && write_trace(p) == 0);
    char path[128];
    snprintf(path, sizeof path, "%s", p);
    amph_chart c;
    amph_err e;
    const char *ys[] = {"front.fx", "com_x[m]"};
    ENSURE(amph_chart_from_csv(&c, path, "t", ys, 2, 0.5, 1.5, &e) == 0);
    /* rows 500..1500 */
    ENSURE(c.n == 1001);
    ENSURE_NEAR(c.x[0], 0.5, 1e-12);
    ENSURE_NEAR(c.x[1000], 1.5, 1e-12);
    ENSURE(!strcmp(c.xname, "t") && !strcmp(c.xunit, "s"));
    ENSURE(c.nseries == 2 && !strcmp(c.s[0].name, "front.fx") && !strcmp(c.s[0].unit, "N"));
    for (size_t i = 0; i < c.n; i++) {
        double t = 0.5 + 1e-3 * (double)i;
        ENSURE_NEAR(c.s[0].y[i], sin(10.0 * t) + 0.3, 1e-11);
        ENSURE_NEAR(c.s[1].y[i], 0.01 * t, 1e-13);
    }
    /* the force is shaded, the position not */
    ENSURE(c.s[0].shaded && !c.s[1].shaded);
    /* whole turns from t = 0.5: 10 rad in 1 s is 1 turn (2 pi / 10 s) */
    ENSURE(c.turns == 1);
    ENSURE_NEAR(c.turn_x0, 0.5, 1e-12);
    ENSURE_NEAR(c.turn_x1, 0.5 + 0.2 * M_PI, 1e-3);
    /* the impulses: the positive and negative parts of the curve through the
       points, integrated here by 200 sub-steps of each step */
    double pos = 0.0, neg = 0.0;
    for (size_t i = 0; i + 1 < c.n && c.x[i + 1] <= c.turn_x1 + 1e-12; i++)
        for (int k = 0; k < 200; k++) {
            double u = (k + 0.5) / 200.0, y = c.s[0].y[i] + u * (c.s[0].y[i + 1] - c.s[0].y[i]);
            double h = (c.x[i + 1] - c.x[i]) / 200.0;
            if (y > 0.0) pos += y * h; else neg += y * h;
        }
    ENSURE_NEAR(c.s[0].impulse_fwd, pos, 1e-9);
    ENSURE_NEAR(c.s[0].impulse_back, neg, 1e-9);
    /* and over one whole turn the sine's parts: 0.3 * 2 pi / 10 net */
    ENSURE_NEAR(c.s[0].impulse_fwd + c.s[0].impulse_back, 0.3 * 0.2 * M_PI, 2e-3);
    amph_chart_free(&c);
    tmp_clear();
}

AMPH_TEST(plot, by_splits_a_grid_sweep_into_curves) {
    /* A grid sweep's rows (speed against omega for each of two shapes and
       two force points, the first parameter slowest): by shape,force_point
       makes one curve per pair against the omegas sorted; a curve equal to
       an earlier one in every point (here d with either force point) is
       drawn once, its label saying which parameter does not matter. */
    const char *p = tmp_path("grid.csv");
    ENSURE(p != NULL);
    FILE *f = fopen(p, "w");
    ENSURE(f != NULL);
    fprintf(f, "# a comment\nmotor.omega[rad/s],foot.shape[-],water.force_point[-],speed[BL/s],status\n");
    const double w[3] = {30, 20, 25};
    for (int i = 0; i < 3; i++)
        for (int sh = 0; sh <= 2; sh += 2)
            for (int fp = 0; fp < 2; fp++)
                fprintf(f, "%g,%d,%d,%g,ok\n", w[i], sh, fp, sh == 0 ? 0.01 * w[i] : 0.001 * w[i] + fp);
    fclose(f);
    char path[128];
    snprintf(path, sizeof path, "%s", p);
    amph_chart c;
    amph_err e;
    const char *ys[] = {"speed"};
    ENSURE(amph_chart_from_csv_by(&c, path, "motor.omega", ys, 1, "foot.shape,water.force_point", -INFINITY,
                                  INFINITY, &e) == 0);
    ENSURE(c.n == 3 && c.x[0] == 20 && c.x[1] == 25 && c.x[2] == 30);
    ENSURE(c.nseries == 3);
    ENSURE(!strcmp(c.s[0].name, "foot.shape = d, any water.force_point"));
    ENSURE(!strcmp(c.s[1].name, "foot.shape = rect, water.force_point = leg") &&
           !strcmp(c.s[2].name, "foot.shape = rect, water.force_point = centroid"));
    ENSURE(!strcmp(c.yname, "speed") && !c.s[0].shaded);
    for (int i = 0; i < 3; i++) {
        ENSURE_NEAR(c.s[0].y[i], 0.01 * c.x[i], 1e-15);
        ENSURE_NEAR(c.s[1].y[i], 0.001 * c.x[i], 1e-15);
        ENSURE_NEAR(c.s[2].y[i], 0.001 * c.x[i] + 1, 1e-15);
    }
    amph_chart_free(&c);
    /* more curves than a chart holds */
    const char *many[] = {"speed", "speed", "speed"};
    ENSURE(amph_chart_from_csv_by(&c, path, "motor.omega", many, 3, "foot.shape,water.force_point", -INFINITY,
                                  INFINITY, &e) < 0 && strstr(e.msg, "more than 8 series"));
    tmp_clear();
}

AMPH_TEST(plot, mean_averages_an_ensemble) {
    /* A grid over motor.omega and rotor.angle0 (three start angles), one
       run failed (nan): mean rotor.angle0 gives one curve, each omega's
       point the mean of its numbers, by hand; with by foot.shape, one such
       curve per shape. A column that is not in the file is refused. */
    const char *p = tmp_path("ens.csv");
    ENSURE(p != NULL);
    FILE *f = fopen(p, "w");
    ENSURE(f != NULL);
    fprintf(f, "motor.omega[rad/s],foot.shape[-],rotor.angle0[rad],speed[m/s],status\n");
    for (int w = 40; w <= 50; w += 10)
        for (int sh = 0; sh <= 2; sh += 2)
            for (int k = 0; k < 3; k++) {
                if (w == 50 && sh == 0 && k == 2) fprintf(f, "%d,%d,%d,nan,blew_up\n", w, sh, k);
                else fprintf(f, "%d,%d,%d,%g,ok\n", w, sh, k, 0.001 * w + 0.01 * k + 0.1 * sh);
            }
    fclose(f);
    char path[128];
    snprintf(path, sizeof path, "%s", p);
    amph_chart c;
    amph_err e;
    const char *ys[] = {"speed"};
    ENSURE(amph_chart_from_csv_over(&c, path, "motor.omega", ys, 1, "foot.shape", "rotor.angle0", -INFINITY,
                                    INFINITY, &e) == 0);
    ENSURE(c.n == 2 && c.nseries == 2);
    ENSURE(!strcmp(c.s[0].name, "foot.shape = d, mean \u00b1 s.e. of 3 rotor.angle0"));
    ENSURE_NEAR(c.s[0].y[0], 0.040 + 0.01, 1e-15);  /* (0 + 0.01 + 0.02) / 3 on top */
    ENSURE_NEAR(c.s[0].y[1], 0.050 + 0.005, 1e-15); /* the failed run left out */
    /* standard errors by hand: 0.04, 0.05, 0.06 have s = 0.01, so 0.01 / sqrt(3);
       0.05, 0.06 have s = 0.01 / sqrt(2), so 0.005 */
    ENSURE(c.s[0].se != NULL);
    ENSURE_NEAR(c.s[0].se[0], 0.01 / sqrt(3.0), 1e-15);
    ENSURE_NEAR(c.s[0].se[1], 0.005, 1e-15);
    ENSURE_NEAR(c.s[1].y[1], 0.050 + 0.01 + 0.2, 1e-15);
    amph_chart_free(&c);
    /* without by: the two shapes averaged too, six runs a point */
    ENSURE(amph_chart_from_csv_over(&c, path, "motor.omega", ys, 1, NULL, "rotor.angle0", -INFINITY, INFINITY,
                                    &e) == 0);
    ENSURE(c.n == 2 && c.nseries == 1 && !strcmp(c.s[0].name, "speed, mean \u00b1 s.e. of 6 rotor.angle0"));
    ENSURE_NEAR(c.s[0].y[0], 0.040 + 0.01 + 0.1, 1e-15);
    ENSURE_NEAR(c.s[0].y[1], (5 * 0.050 + 0.01 + 0.0 + 0.01 + 0.02 + 3 * 0.2) / 5.0, 1e-15);
    amph_chart_free(&c);
    ENSURE(amph_chart_from_csv_over(&c, path, "motor.omega", ys, 1, NULL, "rotor.phase", -INFINITY, INFINITY,
                                    &e) < 0 && strstr(e.msg, "rotor.phase"));
    tmp_clear();
}

AMPH_TEST(plot, signed_areas_by_hand) {
    /* a line from +1 to -3 over 4 s: zero at 1 s; above 0.5 N*s, below -4.5 */
    const double x[2] = {0.0, 4.0}, y[2] = {1.0, -3.0};
    double p, n;
    amph_chart_signed_areas(x, y, 0, 1, &p, &n);
    ENSURE_NEAR(p, 0.5, 1e-15);
    ENSURE_NEAR(n, -4.5, 1e-15);
}

static int png_size(const char *path, int *w, int *h) {
    unsigned char b[24];
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    size_t got = fread(b, 1, sizeof b, f);
    fclose(f);
    if (got != sizeof b || memcmp(b, "\x89PNG\r\n\x1a\n", 8) || memcmp(b + 12, "IHDR", 4)) return -1;
    *w = (b[16] << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
    *h = (b[20] << 24) | (b[21] << 16) | (b[22] << 8) | b[23];
    return 0;
}

AMPH_TEST(plot, png_and_svg_of_the_size_asked) {
    const char *p = tmp_path("trace.csv");
    ENSURE(p && write_trace(p) == 0);
    char csv[128], png[128], svg[128];
    snprintf(csv, sizeof csv, "%s", p);
    snprintf(png, sizeof png, "%s", tmp_path("a.png"));
    snprintf(svg, sizeof svg, "%s", tmp_path("a.svg"));
    amph_chart c;
    amph_err e;
    const char *ys[] = {"front.fx"};
    ENSURE(amph_chart_from_csv(&c, csv, "t", ys, 1, -INFINITY, INFINITY, &e) == 0);
    snprintf(c.title, sizeof c.title, "a test");
    int w = 0, h = 0;
    ENSURE(amph_chart_write(&c, "png", png, 640, 360, &e) == 0);
    ENSURE(png_size(png, &w, &h) == 0 && w == 640 && h == 360);
    ENSURE(amph_chart_write(&c, "png", png, 1280, 720, &e) == 0);
    ENSURE(png_size(png, &w, &h) == 0 && w == 1280 && h == 720);
    ENSURE(amph_chart_write(&c, "svg", svg, 1280, 720, &e) == 0);
    FILE *f = fopen(svg, "r");
    char head[512] = "";
    ENSURE(f != NULL);
    size_t got = fread(head, 1, sizeof head - 1, f);
    head[got] = '\0';
    fclose(f);
    ENSURE(strstr(head, "<svg") && strstr(head, "width=\"1280pt\"") && strstr(head, "height=\"720pt\""));
    /* a folder that does not exist: no file, a message */
    char bad[160];
    snprintf(bad, sizeof bad, "%s/no/such/a.png", g_dir);
    ENSURE(amph_chart_write(&c, "png", bad, 640, 360, &e) < 0 && access(bad, F_OK) != 0);
    amph_chart_free(&c);
    tmp_clear();
}

AMPH_TEST(plot, bad_columns_and_files) {
    const char *p = tmp_path("sweep.csv");
    FILE *f = fopen(p, "w");
    ENSURE(f != NULL);
    fprintf(f, "motor.omega[rad/s],speed[m/s],speed[BL/s]\n10,0.004,0.05\n20,0.012,0.145\nx,1,2\n");
    fclose(f);
    char csv[128];
    snprintf(csv, sizeof csv, "%s", p);
    amph_chart c;
    amph_err e;
    const char *amb[] = {"speed"}, *none[] = {"spede"}, *ok[] = {"speed[BL/s]"};
    ENSURE(amph_chart_from_csv(&c, csv, "motor.omega", amb, 1, -INFINITY, INFINITY, &e) < 0);
    ENSURE(strstr(e.msg, "'speed' matches speed[m/s] and speed[BL/s]: name one with its unit") != NULL);
    ENSURE(amph_chart_from_csv(&c, csv, "motor.omega", none, 1, -INFINITY, INFINITY, &e) < 0);
    ENSURE(strstr(e.msg, "no column 'spede' (it has motor.omega, speed, speed)") != NULL);
    /* the row that is not a number is named by its line */
    ENSURE(amph_chart_from_csv(&c, csv, "motor.omega", ok, 1, -INFINITY, INFINITY, &e) < 0);
    ENSURE(strstr(e.msg, "sweep.csv:4: column 1 (motor.omega) is not a number") != NULL);
    /* in range the bad row is still read: a range cannot hide it */
    ENSURE(amph_chart_from_csv(&c, csv, "motor.omega", ok, 1, 10, 20, &e) < 0);
    ENSURE(amph_chart_from_csv(&c, "/nonexistent/x.csv", "t", ok, 1, 0, 1, &e) < 0);
    ENSURE(strstr(e.msg, "cannot read '/nonexistent/x.csv': No such file or directory") != NULL);
    tmp_clear();
}

#include "app.h"

AMPH_TEST(plot, command_in_the_console) {
    FILE *out = tmpfile(), *err = tmpfile();
    ENSURE(out && err);
    amph_err e;
    amph_console *c = amph_app_console_create(out, err, &e);
    ENSURE(c != NULL);
    const char *p = tmp_path("f.csv");
    char cmd[512], png[160];
    snprintf(cmd, sizeof cmd, "set motor.omega 34; run 2; trace %s 1; plot %s t front.fx hind.fx", p, p);
    ENSURE(amph_console_exec(c, cmd, "-c") == 0);
    snprintf(png, sizeof png, "%s/f.png", g_dir); /* the CSV's name, .png */
    int w = 0, h = 0;
    ENSURE(png_size(png, &w, &h) == 0 && w == 1280 && h == 720);
    char text[2048] = "";
    fflush(out);
    rewind(out);
    size_t got = fread(text, 1, sizeof text - 1, out);
    text[got] = '\0';
    ENSURE(strstr(text, "plot: wrote ") && strstr(text, "f.png (1280x720, 1001 points; front.fx forward "));
    ENSURE(strstr(text, "over 5 turns; hind.fx forward ") != NULL);
    snprintf(cmd, sizeof cmd, "plot %s t front.fx out %s/x.jpg", p, g_dir);
    ENSURE(amph_console_exec(c, cmd, "-c") < 0);
    snprintf(cmd, sizeof cmd, "plot %s t front.fx size 100x100", p);
    ENSURE(amph_console_exec(c, cmd, "-c") < 0);
    fflush(err);
    rewind(err);
    got = fread(text, 1, sizeof text - 1, err);
    text[got] = '\0';
    ENSURE(strstr(text, "x.jpg': a chart is written as PNG or SVG, so its name must end in .png, not .jpg") != NULL);
    ENSURE(strstr(text, "size: '100x100' is not WxH in pixels, 320x180 to 8192x8192") != NULL);
    amph_console_destroy(c);
    fclose(out);
    fclose(err);
    tmp_clear();
}

AMPH_TEST(plot, paper_figures_script_makes_its_files) {
    /* assets/scripts/paper_figures.amph, as the README runs it, in a fresh
       folder: every chart and CSV (and, with the renderer, the eight stills
       of Figure 6) */
    char dir[] = "/tmp/amph_figs_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char cmd[1024];
    /* Under ASan, LeakSanitizer's own tracer crashes (signal 11, "LeakSanitizer
       has encountered a fatal error") at the end of this long script, after
       EGL and the PLplot child processes; ASan itself finds nothing, and the
       other suites check for leaks, so leaks are not checked here. */
    snprintf(cmd, sizeof cmd,
             "cd '%s' && ln -s '%s/assets' assets && ASAN_OPTIONS=detect_leaks=0 '%s' assets/scripts/paper_figures.amph "
             ">log 2>&1",
             dir, AMPH_SOURCE_DIR, AMPH_BINARY);
    int rc = system(cmd);
    static const char *const files[] = {"fig7.csv", "fig7_fx.png", "fig7_fy.png", "fig8.csv", "fig8_motor.png",
                                        "fig8_robot.png", "fig9.csv", "fig9.png", "fig10_water.csv", "fig10_water.png",
                                        "fig10_ground.csv", "fig10_ground.png", "fig11.csv", "fig11_x.png",
                                        "fig11_y.png"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char p[256];
        snprintf(p, sizeof p, "%s/out/%s", dir, files[i]);
        if (access(p, F_OK) != 0) fprintf(stderr, "  missing %s\n", p);
        ENSURE(access(p, F_OK) == 0);
    }
#if AMPH_HAS_RENDER
    ENSURE(rc == 0);
    for (char k = 'a'; k <= 'h'; k++) {
        char p[256];
        snprintf(p, sizeof p, "%s/out/fig6%c.png", dir, k);
        ENSURE(access(p, F_OK) == 0);
    }
#else
    ENSURE(rc != 0); /* the stills need the renderer: the script stops there */
#endif
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ENSURE(system(cmd) == 0);
}

/* Runs a script as the lessons' README does, in dir; its output in dir/log. */
static int run_script(const char *dir, const char *script) {
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "cd '%s' && ASAN_OPTIONS=detect_leaks=0 '%s' %s >log 2>&1", dir, AMPH_BINARY, script);
    return system(cmd);
}

/* Runs the lessons named (assets/lessons/NAME.amph) one after the other in
   dir, a fresh folder where `assets` links to the tree's, and checks that
   each exits 0 and that the files named are made (stills and clips only
   where the renderer is built). */
static void run_lessons(int *amph_failed_, const char *dir, const char *const *lessons, size_t nl,
                        const char *const *made, size_t nm) {
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "ln -s '%s/assets' '%s/assets'", AMPH_SOURCE_DIR, dir);
    ENSURE(system(cmd) == 0);
    for (size_t i = 0; i < nl; i++) {
        char script[128];
        snprintf(script, sizeof script, "assets/lessons/%s.amph", lessons[i]);
        int rc = run_script(dir, script);
#if AMPH_HAS_RENDER
        ENSURE(rc == 0);
#else
        (void)rc; /* lesson 1's still needs the renderer */
#endif
    }
    for (size_t i = 0; i < nm; i++) {
        char p[256];
        snprintf(p, sizeof p, "%s/out/%s", dir, made[i]);
#if !AMPH_HAS_RENDER
        /* stills and clips need the renderer, and lesson 6 stops at its first */
        if (!strcmp(made[i], "l1_heave.png") || !strcmp(made[i], "l5_feet.png") || !strncmp(made[i], "l4_four", 7) ||
            !strncmp(made[i], "l6_", 3))
            continue;
#endif
        ENSURE(access(p, F_OK) == 0);
    }
}

AMPH_TEST(plot, lesson_6_runs_and_makes_its_files) {
    /* the ground lesson (its sweeps cost most of the lessons' time: a test
       of its own, so that ctest runs it beside the others) */
    char dir[] = "/tmp/amph_lessons_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    static const char *const lessons[] = {"6_ground_and_shore"};
    static const char *const made[] = {"l6_speed.png", "l6_gait.png", "l6_walk.png", "l6_walk.mp4"};
    int failed = 0;
    run_lessons(&failed, dir, lessons, 1, made, 4);
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ENSURE(system(cmd) == 0);
    ENSURE(!failed);
}

AMPH_TEST(plot, lessons_run_and_say_what_their_readme_says) {
    /* lessons 1 to 5 run from the repository root's layout and make their
       charts; lesson 4's speeds and thrusts are the table of
       assets/lessons/README.md, to the digits it prints */
    char dir[] = "/tmp/amph_lessons_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char cmd[1024];
    /* (lesson 4 last: its log is read below) */
    static const char *const lessons[] = {"1_floating", "2_thrust", "3_resonance", "5_foot_shapes", "4_what_drives_it"};
    static const char *const made[] = {"l1_heave.png", "l2_forces.png", "l3_speed.png", "l3_pitch.png",
                                       "l5_speed.png", "l5_thrust.png", "l5_feet.png", "l4_cases.png", "l4_four.png", "l4_four.mp4"};
    run_lessons(amph_failed_, dir, lessons, sizeof lessons / sizeof lessons[0], made, sizeof made / sizeof made[0]);
    if (*amph_failed_) return;
    /* lesson 4 ran last: its log holds, per case, the free speed, then the
       held speed and thrust */
    char logp[256], text[16384];
    snprintf(logp, sizeof logp, "%s/log", dir);
    FILE *f = fopen(logp, "r");
    ENSURE(f != NULL);
    size_t got = fread(text, 1, sizeof text - 1, f);
    text[got] = '\0';
    fclose(f);
    static const double speed[6] = {0.498, 0.368, 0.182, 0.072, 0.033, -0.166};
    static const double thrust_mN[5] = {2.56, 2.17, 1.24, 0.53, 0.23};
    const char *p = text;
    for (int k = 0; k < 6; k++) {
        char tag[16];
        snprintf(tag, sizeof tag, "case %d:", k + 1);
        p = strstr(p, tag);
        ENSURE(p != NULL);
        const char *v = strstr(p, "BL/s");
        ENSURE(v != NULL);
        while (v > p && v[-1] != '\n') v--; /* "speed X BL/s" */
        const double s = strtod(v + 6, NULL);
        ENSURE_NEAR(s, speed[k], 0.0005 + 1e-12);
        if (k < 5) {
            const char *t = strstr(p, "\nthrust ");
            ENSURE(t != NULL);
            ENSURE_NEAR(1e3 * strtod(t + 8, NULL), thrust_mN[k], 0.005 + 1e-12);
        }
        p = v;
    }
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ENSURE(system(cmd) == 0);
}

AMPH_TEST(plot, a_split_curve_is_named_by_its_parameter_and_unit) {
    /* by foot.r1 over a sweep of 4 and 7 mm: each curve's legend says
       "foot.r1 = 4 mm", not a bare 0.004; a parameter's choice by its name */
    const char *p = tmp_path("r1.csv");
    ENSURE(p != NULL);
    FILE *f = fopen(p, "w");
    ENSURE(f != NULL);
    fprintf(f, "motor.omega[rad/s],foot.r1[m],foot.m[kg],speed[BL/s],status\n");
    for (int w = 20; w <= 30; w += 10)
        for (int r = 4; r <= 7; r += 3) fprintf(f, "%d,%g,0.0004,%g,ok\n", w, r * 1e-3, 0.01 * w + r);
    fclose(f);
    char path[128];
    snprintf(path, sizeof path, "%s", p);
    amph_chart c;
    amph_err e;
    const char *ys[] = {"speed"};
    ENSURE(amph_chart_from_csv_by(&c, path, "motor.omega", ys, 1, "foot.r1", -INFINITY, INFINITY, &e) == 0);
    ENSURE(c.nseries == 2);
    fprintf(stderr, "  legend: '%s', '%s'\n", c.s[0].name, c.s[1].name);
    ENSURE(!strcmp(c.s[0].name, "foot.r1 = 4 mm") && !strcmp(c.s[1].name, "foot.r1 = 7 mm"));
    amph_chart_free(&c);
    ENSURE(amph_chart_from_csv_by(&c, path, "motor.omega", ys, 1, "foot.m", -INFINITY, INFINITY, &e) == 0);
    ENSURE(c.nseries == 1 && !strcmp(c.s[0].name, "foot.m = 0.4 g"));
    amph_chart_free(&c);
    tmp_clear();
}

AMPH_TEST(plot, a_heat_map_holds_each_cells_share_and_mean) {
    /* A grid sweep's rows, two panels (column k), two x and two y values,
       up to two runs a cell, a failed one among them. By hand, panel k = 0:
       share of runs with a finite z: (x 1, y 0.1) 1/2, (2, 0.1) 0/2,
       (1, 0.2) 2/2, (2, 0.2) 1/1; the mean of the finite z: 5, nan, 3.5, 7.
       Panel k = 1 has one cell of one run. Axes come sorted; y in rad is
       kept in rad (the drawing labels it in degrees). */
    char path[160];
    snprintf(path, sizeof path, "%s", tmp_path("grid.csv")); /* tmp_path's buffer is reused */
    FILE *f = fopen(path, "w");
    ENSURE(f != NULL);
    fprintf(f, "# amphibox test\nx[-],y[rad],k[-],z[s],status\n"
               "2,0.2,0,7,ok\n1,0.1,0,5,ok\n1,0.1,0,nan,ok\n2,0.1,0,nan,ok\n2,0.1,0,nan,failed\n"
               "1,0.2,0,3,ok\n1,0.2,0,4,ok\n1,0.1,1,2,ok\n");
    fclose(f);
    amph_heatmap m;
    amph_err e;
    ENSURE(amph_heatmap_from_csv(&m, path, "x", "y", "z", AMPH_HEATMAP_FINITE, "k", &e) == 0);
    ENSURE(m.nx == 2 && m.ny == 2 && m.x[0] == 1.0 && m.x[1] == 2.0 && m.y[0] == 0.1 && m.y[1] == 0.2);
    ENSURE(m.npanels == 2 && !strcmp(m.p[0].name, "k = 0") && !strcmp(m.p[1].name, "k = 1"));
    ENSURE(!strcmp(m.yunit, "rad") && !strcmp(m.zname, "z"));
    const double share[4] = {0.5, 0.0, 1.0, 1.0}; /* row y 0.1 (x 1, 2), then y 0.2 */
    const int runs[4] = {2, 2, 2, 1};
    for (int c = 0; c < 4; c++) ENSURE(m.p[0].z[c] == share[c] && m.p[0].runs[c] == runs[c]);
    ENSURE(m.p[1].z[0] == 1.0 && m.p[1].runs[0] == 1 && isnan(m.p[1].z[1]) && m.p[1].runs[1] == 0);
    amph_heatmap_free(&m);
    ENSURE(amph_heatmap_from_csv(&m, path, "x", "y", "z", AMPH_HEATMAP_MEAN, NULL, &e) == 0);
    ENSURE(m.npanels == 1 && m.p[0].name[0] == '\0');
    /* without by, k = 1's run joins cell (1, 0.1): mean of 5 and 2 */
    ENSURE(m.p[0].z[0] == 3.5 && isnan(m.p[0].z[1]) && m.p[0].z[2] == 3.5 && m.p[0].z[3] == 7.0);
    amph_heatmap_free(&m);
    /* two files: each its panels; named in order; drawn */
    char two[2 * sizeof path + 2];
    snprintf(two, sizeof two, "%s,%s", path, path);
    ENSURE(amph_heatmap_from_csv(&m, two, "x", "y", "z", AMPH_HEATMAP_FINITE, "k", &e) == 0);
    ENSURE(m.npanels == 4);
    ENSURE(amph_heatmap_name_panels(&m, "a|b|c", &e) != 0 && strstr(e.msg, "3 names for 4 panels"));
    ENSURE(amph_heatmap_name_panels(&m, "a|b|c|d", &e) == 0 && !strcmp(m.p[3].name, "d"));
    const char *png = tmp_path("grid.png");
    ENSURE(amph_heatmap_write(&m, "png", png, 640, 360, &e) == 0);
    amph_heatmap_free(&m);
    unsigned char sig[8];
    f = fopen(png, "rb");
    ENSURE(f && fread(sig, 1, 8, f) == 8 && !memcmp(sig, "\x89PNG\r\n\x1a\n", 8));
    fclose(f);
    /* bad input: a column missing, a by column no file has */
    ENSURE(amph_heatmap_from_csv(&m, path, "x", "w", "z", AMPH_HEATMAP_FINITE, NULL, &e) != 0 && strstr(e.msg, "'w'"));
    ENSURE(amph_heatmap_from_csv(&m, two, "x", "y", "z", AMPH_HEATMAP_FINITE, "q", &e) != 0 &&
           strstr(e.msg, "no file has the column 'q'"));
    tmp_clear();
}
