// SPDX-License-Identifier: MIT
// amphibox — console tests: units, lexer, every command in-process (outputs
// captured with tmpfile()), and bad inputs through the real program
// (AMPH_BINARY), checking each message and exit status. Simulations are kept
// short (about a second of simulated time) so the suite stays fast.
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "console.h"
#include "csv.h"
#include "ensure.h"
#include "lexer.h"
#include "sweep.h"
#include "amph_units.h"

#ifndef AMPH_BINARY
#error "AMPH_BINARY must name the amphibox program"
#endif

#define REL(x) (1e-12 * fabs(x))

/* ---------------------------------------------------------------- helpers */

/// Reads what was written to f since the last take, and empties f.
static char *take(FILE *f) {
    static char buf[1 << 16];
    fflush(f);
    long n = ftell(f);
    rewind(f);
    size_t got = n > 0 ? fread(buf, 1, sizeof buf - 1, f) : 0;
    buf[got] = '\0';
    rewind(f);
    if (ftruncate(fileno(f), 0) != 0) buf[0] = '\0';
    return buf;
}

typedef struct fixture {
    amph_console *c;
    FILE *out, *err;
} fixture;

static int fx_open(fixture *fx) {
    fx->out = tmpfile();
    fx->err = tmpfile();
    fx->c = fx->out && fx->err ? amph_console_create(fx->out, fx->err) : NULL;
    return fx->c ? 0 : -1;
}

static void fx_close(fixture *fx) {
    amph_console_destroy(fx->c);
    if (fx->out) fclose(fx->out);
    if (fx->err) fclose(fx->err);
}

static int starts_with(const char *s, const char *prefix) { return strncmp(s, prefix, strlen(prefix)) == 0; }

static int count_lines(const char *s) {
    int n = 0;
    for (; *s; s++) n += *s == '\n';
    return n;
}

static int write_file(const char *path, const char *text) {
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    int ok = fputs(text, f) >= 0;
    return (fclose(f) == 0 && ok) ? 0 : -1;
}

/// Runs the program with argv (argv[0] is ignored), stdin from `in` (may be
/// NULL: empty), in directory cwd (may be NULL). Returns the exit status, or
/// -1; out and err receive what it printed (NUL-terminated).
static int run_program(const char *const *argv, const char *in, const char *cwd, char *out, size_t on, char *err,
                       size_t en) {
    FILE *fi = tmpfile(), *fo = tmpfile(), *fe = tmpfile();
    if (!fi || !fo || !fe) return -1;
    if (in) fputs(in, fi);
    fflush(fi);
    rewind(fi);
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        dup2(fileno(fi), 0);
        dup2(fileno(fo), 1);
        dup2(fileno(fe), 2);
        if (cwd && chdir(cwd) != 0) _exit(126);
        char *args[32];
        int n = 0;
        args[n++] = (char *)AMPH_BINARY;
        for (int i = 1; argv[i] && n < 31; i++) args[n++] = (char *)argv[i];
        args[n] = NULL;
        execv(AMPH_BINARY, args);
        _exit(127);
    }
    int st;
    if (waitpid(pid, &st, 0) != pid) return -1;
    size_t g;
    rewind(fo);
    g = fread(out, 1, on - 1, fo);
    out[g] = '\0';
    rewind(fe);
    g = fread(err, 1, en - 1, fe);
    err[g] = '\0';
    fclose(fi);
    fclose(fo);
    fclose(fe);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/// Runs `amphibox -c TEXT`; returns the exit status.
static int run_c(const char *text, char *out, size_t on, char *err, size_t en) {
    const char *argv[] = {"amphibox", "-c", text, NULL};
    return run_program(argv, NULL, NULL, out, on, err, en);
}

/// 1 when dir holds a temporary file (a name containing ".tmp").
static int has_temp_file(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return 0;
    struct dirent *e;
    int found = 0;
    while ((e = readdir(d)) != NULL) found |= strstr(e->d_name, ".tmp") != NULL;
    closedir(d);
    return found;
}

/* ---------------------------------------------------------------- units */

AMPH_TEST(console, units_convert_to_si) {
    double v;
    ENSURE(amph_value_parse("0.7g", "rotor.m", "kg", &v, NULL) == 0);
    ENSURE_NEAR(v, 0.0007, REL(0.0007));
    ENSURE(amph_value_parse("1114g*mm^2", "robot.I_top", "kg*m^2", &v, NULL) == 0);
    ENSURE_NEAR(v, 1.114e-6, REL(1.114e-6));
    ENSURE(amph_value_parse("1114g.mm^2", NULL, "kg*m^2", &v, NULL) == 0);
    ENSURE_NEAR(v, 1.114e-6, REL(1.114e-6));
    ENSURE(amph_value_parse("24rad/s", NULL, "rad/s", &v, NULL) == 0);
    ENSURE_NEAR(v, 24.0, REL(24.0));
    ENSURE(amph_value_parse("200GPa", NULL, "Pa", &v, NULL) == 0);
    ENSURE_NEAR(v, 200e9, REL(200e9));
    ENSURE(amph_value_parse("90deg", NULL, "rad", &v, NULL) == 0);
    ENSURE_NEAR(v, M_PI / 2, REL(M_PI / 2));
    ENSURE(amph_value_parse("5e-5N*m", NULL, "N*m", &v, NULL) == 0);
    ENSURE_NEAR(v, 5e-5, REL(5e-5));
    ENSURE(amph_value_parse("2ms", NULL, "s", &v, NULL) == 0);
    ENSURE_NEAR(v, 2e-3, REL(2e-3));
    ENSURE(amph_value_parse("10mm", NULL, "m", &v, NULL) == 0);
    ENSURE_NEAR(v, 0.01, REL(0.01));
    ENSURE(amph_value_parse("300rpm", NULL, "rad/s", &v, NULL) == 0);
    ENSURE_NEAR(v, 10 * M_PI, REL(10 * M_PI));
    ENSURE(amph_value_parse("1g/cm^3", NULL, "kg/m^3", &v, NULL) == 0);
    ENSURE_NEAR(v, 1000.0, REL(1000.0));
    ENSURE(amph_value_parse("981cm/s^2", NULL, "m/s^2", &v, NULL) == 0);
    ENSURE_NEAR(v, 9.81, REL(9.81));
    ENSURE(amph_value_parse("0.17N*m/rad", NULL, "N*m/rad", &v, NULL) == 0);
    ENSURE_NEAR(v, 0.17, REL(0.17));
    ENSURE(amph_value_parse("20uN*m*s/rad", NULL, "N*m*s/rad", &v, NULL) == 0);
    ENSURE_NEAR(v, 2e-5, REL(2e-5));
    ENSURE(amph_value_parse("7\xc2\xb5m", NULL, "m", &v, NULL) == 0); /* µm */
    ENSURE_NEAR(v, 7e-6, REL(7e-6));
    ENSURE(amph_value_parse("3kJ", NULL, "N*m", &v, NULL) == 0);
    ENSURE_NEAR(v, 3000.0, REL(3000.0));
    ENSURE(amph_value_parse("-2.5e1", NULL, "m", &v, NULL) == 0); /* bare: SI */
    ENSURE_NEAR(v, -25.0, REL(25.0));
    ENSURE(amph_value_parse("4.3MN/m", NULL, "N/m", &v, NULL) == 0);
    ENSURE_NEAR(v, 4.3e6, REL(4.3e6));
}

AMPH_TEST(console, units_reject_bad_input) {
    amph_err err;
    double v;
    ENSURE(amph_value_parse("10g", "foot.r1", "m", &v, &err) < 0);
    ENSURE(strcmp(err.msg, "foot.r1 wants m, got g (mass)") == 0);
    ENSURE(amph_value_parse("3s", "foot.cx_back", "-", &v, &err) < 0);
    ENSURE(strstr(err.msg, "wants a dimensionless number, got s (time)") != NULL);
    ENSURE(amph_value_parse("10furlong", "foot.r1", "m", &v, &err) < 0);
    ENSURE(strstr(err.msg, "unknown unit 'furlong'") != NULL);
    ENSURE(amph_value_parse("1m/s/s", NULL, "m/s^2", &v, &err) < 0);
    ENSURE(strstr(err.msg, "more than one '/'") != NULL);
    ENSURE(amph_value_parse("1m^x", NULL, "m", &v, &err) < 0);
    ENSURE(strstr(err.msg, "integer power") != NULL);
    ENSURE(amph_value_parse("1m*", NULL, "m", &v, &err) < 0);
    ENSURE(amph_value_parse("1kdeg", NULL, "rad", &v, &err) < 0); /* no prefix on deg */
    ENSURE(amph_value_parse("abc", "foot.r1", "m", &v, &err) < 0);
    ENSURE(strcmp(err.msg, "foot.r1: 'abc' is not a number") == 0);
    ENSURE(amph_value_parse("nan", NULL, "m", &v, &err) < 0);
    ENSURE(amph_value_parse("inf", NULL, "m", &v, &err) < 0);
    ENSURE(amph_value_parse("1e999", NULL, "m", &v, &err) < 0);
    ENSURE(amph_value_parse("", NULL, "m", &v, &err) < 0);
    char buf[64];
    ENSURE(strcmp(amph_dim_describe((amph_dim){1, 2, -2}, buf, sizeof buf), "torque or energy") == 0);
    ENSURE(strcmp(amph_dim_describe((amph_dim){2, -1, 0}, buf, sizeof buf), "kg^2*m^-1") == 0);
}

/* ---------------------------------------------------------------- lexer */

AMPH_TEST(console, lexer_splits_commands_and_words) {
    const char *text = "set a 1; get a # comment; not a command\n"
                       "\n"
                       "  ;; echo \"x ; # y\" z\"w v\" \"q\\\"\\\\\" \"\"\n"
                       "echo \"open\n";
    amph_lexer lx;
    amph_words w = {0};
    amph_err err;
    amph_lexer_init(&lx, text);
    ENSURE(amph_lexer_next(&lx, &w, &err) == 1);
    ENSURE(w.argc == 3 && w.line == 1 && !strcmp(w.argv[0], "set") && !strcmp(w.argv[2], "1"));
    ENSURE(amph_lexer_next(&lx, &w, &err) == 1);
    ENSURE(w.argc == 2 && !strcmp(w.argv[0], "get") && w.line == 1);
    ENSURE(amph_lexer_next(&lx, &w, &err) == 1);
    ENSURE(w.line == 3 && w.argc == 5);
    ENSURE(!strcmp(w.argv[1], "x ; # y"));
    ENSURE(!strcmp(w.argv[2], "zw v"));
    ENSURE(!strcmp(w.argv[3], "q\"\\"));
    ENSURE(!strcmp(w.argv[4], "") && w.argv[5] == NULL);
    ENSURE(amph_lexer_next(&lx, &w, &err) < 0);
    ENSURE(w.line == 4 && !strcmp(err.msg, "unterminated quote"));
    amph_lexer_init(&lx, "  # only a comment\n\n;\n");
    ENSURE(amph_lexer_next(&lx, &w, &err) == 0);
    amph_words_free(&w);
}

/* ---------------------------------------------------------------- parameters */

AMPH_TEST(console, set_and_get_with_units) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    ENSURE(amph_console_exec(fx.c, "set foot.r1 10mm; get foot.r1", "-c") == 0);
    ENSURE(!strcmp(take(fx.out), "foot.r1 0.01 m\n"));
    const amph_spec *m = amph_console_spec(fx.c);
    ENSURE(amph_console_exec(fx.c,
                             "set rotor.m 0.7g; set robot.I_top 1114g*mm^2; set motor.omega 24rad/s\n"
                             "set robot.E 200GPa; set rotor.angle0 90deg; set motor.torque 5e-5N*m; set sim.dt 2ms",
                             "t.amph") == 0);
    ENSURE_NEAR(m->rotor_m, 0.0007, REL(0.0007));
    ENSURE_NEAR(m->I_top, 1.114e-6, REL(1.114e-6));
    ENSURE_NEAR(m->motor_omega, 24.0, REL(24.0));
    ENSURE_NEAR(m->beam_E, 200e9, REL(200e9));
    ENSURE_NEAR(m->rotor_angle0, M_PI / 2, REL(M_PI / 2));
    ENSURE_NEAR(m->motor_torque, 5e-5, REL(5e-5));
    ENSURE_NEAR(m->dt, 2e-3, REL(2e-3));
    ENSURE(amph_console_exec(fx.c, "get rotor.m; robot.I_top", "-c") == 0);
    ENSURE(!strcmp(take(fx.out), "rotor.m 0.0007 kg\nrobot.I_top 1.114e-06 kg*m^2\n"));
    ENSURE(take(fx.err)[0] == '\0');
    fx_close(&fx);
}

AMPH_TEST(console, bare_name_prints_or_sets) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    ENSURE(amph_console_exec(fx.c, "motor.omega", "repl") == 0);
    ENSURE(!strcmp(take(fx.out), "motor.omega 24 rad/s\n"));
    ENSURE(amph_console_exec(fx.c, "motor.omega 30rad/s; motor.omega", "repl") == 0);
    ENSURE(!strcmp(take(fx.out), "motor.omega 30 rad/s\n"));
    ENSURE(amph_console_exec(fx.c, "motor.omega 1 2", "repl") < 0);
    ENSURE(strstr(take(fx.err), "repl: motor.omega: too many arguments") != NULL);
    fx_close(&fx);
}

AMPH_TEST(console, enum_and_bool_values) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    const amph_spec *m = amph_console_spec(fx.c);
    ENSURE(amph_console_exec(fx.c, "set motor.mode torque; set water.model none; motor.mode; water.model", "-c") == 0);
    ENSURE(m->motor_mode == AMPH_MOTOR_TORQUE && m->water_model == AMPH_WATER_NONE);
    ENSURE(!strcmp(take(fx.out), "motor.mode torque -\nwater.model none -\n"));
    ENSURE(amph_console_exec(fx.c, "set water.model paper; set motor.mode speed", "-c") == 0);
    ENSURE(m->motor_mode == AMPH_MOTOR_SPEED && m->water_model == AMPH_WATER_PAPER);
    const char *on[] = {"1", "on", "true"}, *off[] = {"0", "off", "false"};
    char cmd[64];
    for (int i = 0; i < 3; i++) {
        snprintf(cmd, sizeof cmd, "set water.added_mass %s", on[i]);
        ENSURE(amph_console_exec(fx.c, cmd, "-c") == 0 && m->added_mass == 1);
        snprintf(cmd, sizeof cmd, "set water.added_mass %s", off[i]);
        ENSURE(amph_console_exec(fx.c, cmd, "-c") == 0 && m->added_mass == 0);
    }
    ENSURE(amph_console_exec(fx.c, "set motor.mode fast", "-c") < 0);
    ENSURE(!strcmp(take(fx.err), "-c: set: motor.mode: 'fast' is not one of speed|torque\n"));
    ENSURE(amph_console_exec(fx.c, "set water.added_mass 2", "-c") < 0);
    ENSURE(strstr(take(fx.err), "is not a boolean") != NULL);
    ENSURE(amph_console_exec(fx.c, "set sim.vel_iters 2.5", "-c") < 0);
    ENSURE(strstr(take(fx.err), "not a whole number") != NULL);
    fx_close(&fx);
}

AMPH_TEST(console, list_shows_a_prefix) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    ENSURE(amph_console_exec(fx.c, "list foot", "-c") == 0);
    const char *out = take(fx.out);
    /* while the feet agree, one row for both of each foot parameter */
    size_t nboth = 0;
    for (size_t i = 0; i < amph_param_count(); i++) nboth += amph_param_at(i)->offset2 != 0;
    ENSURE(nboth == 14 && count_lines(out) == (int)nboth);
    for (const char *line = out; *line; line = strchr(line, '\n') + 1) ENSURE(starts_with(line, "foot."));
    ENSURE(strstr(out, "foot.r1") && strstr(out, "[0.0001, 0.02]") && strstr(out, "(both feet)"));
    /* once they differ, that parameter shows one row for each foot */
    ENSURE(amph_console_exec(fx.c, "set foot.hind.r2 6mm; list foot", "-c") == 0);
    out = take(fx.out);
    ENSURE(count_lines(out) == (int)nboth + 1 && strstr(out, "foot.front.r2 ") && strstr(out, "foot.hind.r2  ") &&
           !strstr(out, "foot.r2 "));
    ENSURE(amph_console_exec(fx.c, "get foot.r2", "-c") == 0);
    ENSURE(!strcmp(take(fx.out), "foot.front.r2 0.007 m\nfoot.hind.r2 0.006 m\n"));
    /* naming one foot lists all of its rows */
    ENSURE(amph_console_exec(fx.c, "list foot.hind", "-c") == 0);
    ENSURE(count_lines(take(fx.out)) == (int)nboth);
    fx_close(&fx);
}

/* Writes text into dir/name; the path into path. */
static int put_file(const char *dir, const char *name, const char *text, char *path, size_t n) {
    snprintf(path, n, "%s/%s", dir, name);
    return write_file(path, text);
}

AMPH_TEST(console, foot_shapes_from_names_and_files) {
    char dir[] = "/tmp/amph_feet_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char sub[128], feet[160], foot[200], script[200], cmd[512];
    snprintf(sub, sizeof sub, "%s/sub", dir);
    snprintf(feet, sizeof feet, "%s/sub/feet", dir);
    ENSURE(mkdir(sub, 0777) == 0 && mkdir(feet, 0777) == 0);
    ENSURE(put_file(feet, "sq.foot", "# a 10 mm square\n0 -5\n10 -5\n10 5\n0 5\n0 -5\n", foot, sizeof foot) == 0);
    ENSURE(put_file(sub, "s.amph", "set foot.front.shape feet/sq.foot\n", script, sizeof script) == 0);
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    /* a built-in name sets both feet */
    ENSURE(amph_console_exec(fx.c, "set foot.shape wedge_fwd; get foot.shape", "-c") == 0);
    ENSURE(!strcmp(take(fx.out), "foot.shape wedge_fwd -\n"));
    ENSURE(amph_console_spec(fx.c)->foot[1].shape == AMPH_SHAPE_WEDGE_FWD);
    ENSURE(amph_console_exec(fx.c, "set foot.shape file", "-c") < 0 && strstr(take(fx.err), "give the outline's .foot file"));
    /* a file named by a script is found beside the script, wherever we are */
    snprintf(cmd, sizeof cmd, "source %s", script);
    ENSURE(amph_console_exec(fx.c, cmd, "-c") == 0);
    const amph_spec *m = amph_console_spec(fx.c);
    ENSURE(m->foot[0].shape == AMPH_SHAPE_FILE && m->foot[1].shape == AMPH_SHAPE_WEDGE_FWD);
    ENSURE(m->foot_outline[0].n == 4 && fabs(m->foot_outline[0].p[1][0] - 0.010) < 1e-15);
    ENSURE(amph_console_exec(fx.c, "get foot.shape", "-c") == 0);
    const char *out = take(fx.out);
    ENSURE(starts_with(out, "foot.front.shape /") && strstr(out, "/sub/feet/sq.foot -\nfoot.hind.shape wedge_fwd -\n"));
    /* mass and the world follow: 1 cm^2 of outline, 0.09 m long, holds 9 g */
    const amph_model *cm = amph_console_model(fx.c, NULL);
    ENSURE(cm && fabs(cm->geom.foot[0].area - 1e-4) < 1e-15 && fabs(cm->geom.foot[0].cx - 0.005) < 1e-15);
    ENSURE(amph_console_exec(fx.c, "run 0.2", "-c") == 0);
    fx_close(&fx);
    remove(script);
    remove(foot);
    rmdir(feet);
    rmdir(sub);
    rmdir(dir);
}

AMPH_TEST(console, bad_foot_files_are_refused_with_file_and_line) {
    char dir[] = "/tmp/amph_badfeet_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    static const struct {
        const char *name, *text, *msg; /* msg follows "-c: set: DIR/NAME" */
    } cases[] = {
        {"few.foot", "0 0\n5 0\n0 0\n", ": fewer than 3 vertices (2)"},
        {"open.foot", "0 0\n5 0\n5 5\n", ":3: the outline is not closed"},
        {"word.foot", "0 0\n5 zero\n5 5\n0 0\n", ":2: expected two numbers"},
        {"bowtie.foot", "# crossed\n0 0\n5 5\n5 0\n0 5\n0 0\n", ":2: the outline crosses itself"},
        {"flat.foot", "0 0\n5 0\n10 0\n0 0\n", ": the outline has zero area"},
        {"big.foot", "0 0\n60 0\n60 5\n0 5\n0 0\n", ":2: vertex (60, 0) mm lies 60 mm from the leg's end, beyond the 50 mm limit"},
    };
    char out[4096], err[4096], path[200], cmd[400], expect[400];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ENSURE(put_file(dir, cases[i].name, cases[i].text, path, sizeof path) == 0);
        snprintf(cmd, sizeof cmd, "set foot.shape %s; run 0.1", path);
        int st = run_c(cmd, out, sizeof out, err, sizeof err);
        snprintf(expect, sizeof expect, "-c: set: %s%s", path, cases[i].msg);
        if (st != 1 || !starts_with(err, expect)) fprintf(stderr, "case %s: status %d, stderr '%s'\n", cases[i].name, st, err);
        ENSURE(st == 1 && starts_with(err, expect) && count_lines(err) == 1);
        remove(path);
    }
    int st = run_c("set foot.hind.shape /no/such.foot", out, sizeof out, err, sizeof err);
    ENSURE(st == 1 && !strcmp(err, "-c: set: foot.hind.shape: cannot open foot outline '/no/such.foot': No such file or directory\n"));
    rmdir(dir);
}

AMPH_TEST(console, front_and_hind_feet_apart) {
    /* a wedge in front and a D behind swims otherwise than the other way
       round; and turning them back gives the first result to the bit */
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    const char *run = "set motor.omega 30; set metrics.settle 2; run 6; metrics";
    char cmd[256], a[4096], b[4096], c2[4096];
    snprintf(cmd, sizeof cmd, "set foot.front.shape wedge_fwd; set foot.hind.shape d; %s", run);
    ENSURE(amph_console_exec(fx.c, cmd, "-c") == 0);
    snprintf(a, sizeof a, "%s", take(fx.out));
    snprintf(cmd, sizeof cmd, "set foot.front.shape d; set foot.hind.shape wedge_fwd; %s", run);
    ENSURE(amph_console_exec(fx.c, cmd, "-c") == 0);
    snprintf(b, sizeof b, "%s", take(fx.out));
    snprintf(cmd, sizeof cmd, "set foot.front.shape wedge_fwd; set foot.hind.shape d; %s", run);
    ENSURE(amph_console_exec(fx.c, cmd, "-c") == 0);
    snprintf(c2, sizeof c2, "%s", strstr(take(fx.out), "window"));
    const char *wa = strstr(a, "window"), *wb = strstr(b, "window");
    ENSURE(wa && wb && strcmp(wa, wb) != 0 && strcmp(wa, c2) == 0);
    fx_close(&fx);
}

AMPH_TEST(console, compiled_model_follows_the_spec) {
    /* A parameter that needs no rebuild reaches the world between two runs
       without a rebuild (and a reset of one does not rebuild either); one
       that rebuilds says so; a view setting never touches the world. The
       eccentric turns at exactly motor.omega in speed mode, so the last
       sample's speed tells which value the steps used. */
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    ENSURE(amph_console_exec(fx.c, "set motor.omega 20; run 0.2", "-c") == 0);
    const amph_meter *mt = amph_console_meter(fx.c);
    ENSURE_NEAR(amph_meter_last(mt)->rotor_speed, 20.0, 0.0);
    ENSURE(amph_console_exec(fx.c, "set motor.omega 30; run 0.2", "-c") == 0);
    ENSURE_NEAR(amph_meter_last(mt)->rotor_speed, 30.0, 0.0);
    ENSURE_NEAR(amph_meter_last(mt)->t, 0.4, 1e-9); /* the same world went on */
    ENSURE(amph_console_exec(fx.c, "reset motor.omega; run 0.1; set render.width 640; set camera.y 0.1; run 0.1", "-c") == 0);
    ENSURE_NEAR(amph_meter_last(mt)->rotor_speed, 24.0, 0.0);
    ENSURE_NEAR(amph_meter_last(mt)->t, 0.6, 1e-9);
    ENSURE(!strcmp(take(fx.out), ""));
    ENSURE(amph_console_exec(fx.c, "set foot.r2 6mm; run 0.1", "-c") == 0);
    ENSURE(!strcmp(take(fx.out), "world rebuilt (foot.r2 changed): t = 0\n"));
    const amph_model *cm = amph_console_model(fx.c, NULL);
    ENSURE(cm != NULL);
    ENSURE_NEAR(cm->geom.foot[0].r2eq, M_PI * 0.006 / 4.0, 1e-15);
    ENSURE_NEAR(cm->water.foot[1].r2eq, M_PI * 0.006 / 4.0, 1e-15);
    /* a view setting is not a physics parameter: a sweep over it is refused */
    ENSURE(amph_console_exec(fx.c, "sweep render.width 100 200 50", "-c") < 0);
    ENSURE(strstr(take(fx.err), "render.width is a view setting") != NULL);
    fx_close(&fx);
}

AMPH_TEST(console, modules_register_commands) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    size_t n = amph_console_command_count(fx.c);
    ENSURE(amph_console_command_find(fx.c, "sweep") && amph_console_command_find(fx.c, "set"));
    static const amph_command dup[] = {{"sweep", "", "again", 0, 0, AMPH_ARG_NONE, NULL, AMPH_CMD_PAGE}};
    amph_err e;
    ENSURE(amph_console_add_commands(fx.c, dup, 1, &e) < 0 && strstr(e.msg, "'sweep' is registered twice"));
    /* a row must say where it may run: the page or the console, one of them */
    static const amph_command none[] = {{"nowhere", "", "x", 0, 0, AMPH_ARG_NONE, NULL, AMPH_CMD_READS}};
    static const amph_command both[] = {{"both", "", "x", 0, 0, AMPH_ARG_NONE, NULL, AMPH_CMD_PAGE | AMPH_CMD_CONSOLE}};
    ENSURE(amph_console_add_commands(fx.c, none, 1, &e) < 0 && strstr(e.msg, "'nowhere': its row must say where"));
    ENSURE(amph_console_add_commands(fx.c, both, 1, &e) < 0 && strstr(e.msg, "'both': its row must say where"));
    ENSURE(amph_console_command_count(fx.c) == n);
    fx_close(&fx);
}

AMPH_TEST(console, reset_one_or_all) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    const amph_spec *m = amph_console_spec(fx.c);
    ENSURE(amph_console_exec(fx.c, "set foot.r1 12mm; set foot.r2 8mm; reset foot.r1", "-c") == 0);
    ENSURE(m->foot[0].r1 == 0.010 && fabs(m->foot[0].r2 - 0.008) < 1e-15);
    ENSURE(amph_console_exec(fx.c, "reset", "-c") == 0);
    amph_spec d;
    amph_spec_default(&d);
    ENSURE(memcmp(m, &d, sizeof d) == 0);
    ENSURE(amph_console_exec(fx.c, "reset foot.rr", "-c") < 0);
    ENSURE(!strcmp(take(fx.err), "-c: reset: unknown parameter 'foot.rr' (did you mean 'foot.r1'?)\n"));
    fx_close(&fx);
}

/* ---------------------------------------------------------------- other commands */

AMPH_TEST(console, echo_help_and_quit) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    ENSURE(amph_console_exec(fx.c, "echo \"a  b\" c  # not printed\necho x;echo", "-c") == 0);
    ENSURE(!strcmp(take(fx.out), "a  b c\nx\n\n"));
    ENSURE(amph_console_exec(fx.c, "help", "-c") == 0);
    const char *out = take(fx.out);
    for (size_t i = 0; i < amph_console_command_count(fx.c); i++) /* commands are registered per console */
        ENSURE(strstr(out, amph_console_command_at(fx.c, i)->name));
    ENSURE(amph_console_exec(fx.c, "help sweep", "-c") == 0);
    ENSURE(starts_with(take(fx.out), "sweep NAME FROM TO STEP"));
    ENSURE(amph_console_exec(fx.c, "help foot.r1", "-c") == 0);
    out = take(fx.out);
    ENSURE(starts_with(out, "foot.r1 = 0.01 m, range [0.0001, 0.02] m, default 0.01 m, rebuilds the world\n"));
    ENSURE(strstr(out, "half-height of a built-in outline"));
    ENSURE(amph_console_exec(fx.c, "help swep", "-c") < 0);
    ENSURE(strstr(take(fx.err), "(did you mean 'sweep'?)"));
    ENSURE(amph_console_exec(fx.c, "echo before; quit; echo after", "-c") == 0);
    ENSURE(!strcmp(take(fx.out), "before\n"));
    ENSURE(amph_console_quit_requested(fx.c));
    fx_close(&fx);
}

AMPH_TEST(console, modes_prints_one_line_each) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    ENSURE(amph_console_exec(fx.c, "modes", "-c") == 0);
    const char *out = take(fx.out);
    const char *names[] = {"ground.twist",   "ground.heave", "ground.pitch", "floating.heave",
                           "floating.pitch", "sim.heave",    "sim.pitch",    "sim.twist"};
    ENSURE(count_lines(out) == 8);
    const char *line = out;
    for (int i = 0; i < 8; i++) {
        ENSURE(starts_with(line, names[i]) && line[strlen(names[i])] == ' ');
        const char *end = strchr(line, '\n');
        ENSURE(end - line > 6 && !strncmp(end - 6, " rad/s", 6));
        line = end + 1;
    }
    fx_close(&fx);
}

/* ---------------------------------------------------------------- running */

AMPH_TEST(console, run_and_metrics) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    ENSURE(amph_console_exec(fx.c, "metrics", "-c") < 0);
    ENSURE(!strcmp(take(fx.err), "-c: metrics: no run yet (run SECONDS first)\n"));
    /* the run is measured from the settle time it started with */
    ENSURE(amph_console_exec(fx.c, "set metrics.settle 0.3; run 1; set metrics.settle 0.2; metrics", "-c") < 0);
    ENSURE(!strcmp(take(fx.err), "-c: metrics: metrics.settle is 0.2 s but the last run was measured from 0.3 s "
                                 "after its start: run again to measure with the new value\n"));
    ENSURE(amph_console_exec(fx.c, "run 1; metrics", "-c") == 0);
    const char *out = take(fx.out);
    const char *names[] = {"window ", "periods ", "speed ", "speed ", "pitch_min ", "pitch_max ",
                           "pitch_amp ", "omega_mean ", "power ", "cot ", "phase_fy "};
    const char *units[] = {" s", " -", " m/s", " BL/s", " deg", " deg", " deg", " rad/s", " W", " -", " deg"};
    ENSURE(count_lines(out) == 11);
    const char *line = out;
    for (int i = 0; i < 11; i++) {
        const char *end = strchr(line, '\n');
        size_t ul = strlen(units[i]);
        ENSURE(starts_with(line, names[i]));
        ENSURE((size_t)(end - line) > ul && !strncmp(end - ul, units[i], ul));
        line = end + 1;
    }
    /* one sample per step, and one of the starting state */
    ENSURE(amph_meter_count(amph_console_meter(fx.c)) == 1001);
    fx_close(&fx);
}

AMPH_TEST(console, run_rebuilds_only_when_needed) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    const amph_meter *mt = amph_console_meter(fx.c);
    ENSURE(amph_console_exec(fx.c, "run 0.2", "-c") == 0);
    ENSURE(take(fx.out)[0] == '\0');
    /* rebuild = 0: the running world goes on; the meter holds the last run only */
    ENSURE(amph_console_exec(fx.c, "set motor.omega 30; run 0.1", "-c") == 0);
    ENSURE(take(fx.out)[0] == '\0');
    ENSURE(amph_meter_count(mt) == 101 && amph_meter_first(mt)->t > 0.2 - 1e-9);
    /* rebuild = 1 */
    ENSURE(amph_console_exec(fx.c, "set foot.r1 11mm; run 0.1", "-c") == 0);
    ENSURE(!strcmp(take(fx.out), "world rebuilt (foot.r1 changed): t = 0\n"));
    ENSURE(amph_meter_count(mt) == 101 && amph_meter_first(mt)->t == 0.0);
    ENSURE(amph_console_exec(fx.c, "reset; run 0.1", "-c") == 0);
    ENSURE(!strcmp(take(fx.out), "world rebuilt (reset): t = 0\n"));
    ENSURE(amph_console_exec(fx.c, "run -1", "-c") < 0);
    ENSURE(!strcmp(take(fx.err), "-c: run: SECONDS must be a positive time, got -1 s\n"));
    ENSURE(amph_console_exec(fx.c, "run 1kg", "-c") < 0);
    ENSURE(!strcmp(take(fx.err), "-c: run: SECONDS wants s, got kg (mass)\n"));
    fx_close(&fx);
}

AMPH_TEST(console, max_sim_seconds_limits_runs_and_sweeps) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    ENSURE(isinf(amph_console_max_sim_seconds(fx.c)));
    amph_console_set_max_sim_seconds(fx.c, 0.5);
    ENSURE(amph_console_exec(fx.c, "run 1e9", "-c") < 0);
    ENSURE(strstr(take(fx.err), "limit of 0.5 s"));
    ENSURE(amph_console_exec(fx.c, "sweep motor.omega 10 50 0.5", "-c") < 0);
    ENSURE(strstr(take(fx.err), "81 points of 30 s are 2430 s of simulation"));
    ENSURE(amph_console_exec(fx.c, "run 0.1", "-c") == 0);
    fx_close(&fx);
}

/* A person who says no, and remembers the question. */
static char g_asked[256];
static int say_no(void *ctx, const char *q) {
    (void)ctx;
    snprintf(g_asked, sizeof g_asked, "%s", q);
    return 0;
}

AMPH_TEST(console, a_long_sweep_asks_first_where_someone_can_answer) {
    /* 20,001 points of 30 s: the first alone takes some 20 ms, so the rest
       would take minutes: a console with someone to ask asks before going
       on, and "no" stops it after the first point, writing nothing; a sweep
       of a few seconds does not ask; a console with no one to ask (scripts,
       -c) never asks */
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    amph_console_set_confirm(fx.c, say_no, NULL);
    g_asked[0] = '\0';
    ENSURE(amph_console_exec(fx.c, "sweep motor.omega 20 40 0.001 settle 0 measure 30", "-c") < 0);
    const char *e = take(fx.err);
    ENSURE(strstr(e, "not started beyond the first of 20001 points: the estimate was not accepted"));
    ENSURE(strstr(g_asked, "sweep: about ") && strstr(g_asked, " s more; go on?"));
    ENSURE(!strstr(take(fx.out), "motor.omega[rad/s]")); /* no CSV */
    g_asked[0] = '\0';
    ENSURE(amph_console_exec(fx.c, "sweep motor.omega 20,30 settle 0 measure 0.5", "-c") == 0);
    ENSURE(g_asked[0] == '\0');
    take(fx.out);
    take(fx.err);
    ENSURE(amph_console_can_confirm(fx.c) && amph_console_confirm(fx.c, "q") == 0);
    amph_console_set_confirm(fx.c, NULL, NULL);
    ENSURE(!amph_console_can_confirm(fx.c) && amph_console_confirm(fx.c, "q") == 1);
    fx_close(&fx);
}

AMPH_TEST(console, consoles_are_independent) {
    fixture a, b;
    ENSURE(fx_open(&a) == 0);
    ENSURE(fx_open(&b) == 0);
    ENSURE(amph_console_exec(a.c, "set foot.r1 12mm", "-c") == 0);
    ENSURE(amph_console_exec(b.c, "get foot.r1", "-c") == 0);
    ENSURE(!strcmp(take(b.out), "foot.r1 0.01 m\n"));
    ENSURE(fabs(amph_console_spec(a.c)->foot[0].r1 - 0.012) < 1e-15);
    fx_close(&a);
    fx_close(&b);
}

AMPH_TEST(console, errors_name_where_and_line) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    ENSURE(amph_console_exec(fx.c, "echo one\n\nset foot.r1 -0.01\necho two", "x.amph") < 0);
    ENSURE(!strcmp(take(fx.out), "one\n"));
    ENSURE(!strcmp(take(fx.err), "x.amph:3: set: foot.r1: value -0.01 m is out of range [0.0001, 0.02] m\n"));
    ENSURE(amph_console_exec(fx.c, "motor.omga", "-c") < 0);
    ENSURE(!strcmp(take(fx.err), "-c: unknown command or parameter 'motor.omga' (did you mean 'motor.omega'?)\n"));
    ENSURE(amph_console_exec(fx.c, "foot", "repl") < 0);
    ENSURE(strstr(take(fx.err), "try 'list foot'"));
    ENSURE(amph_console_exec(fx.c, "echo a\nbogus", "-c") < 0);
    ENSURE(starts_with(take(fx.err), "-c:2: unknown command or parameter 'bogus'"));
    fx_close(&fx);
}

AMPH_TEST(console, source_resolves_against_the_script) {
    char dir[] = "/tmp/amph_console_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char sub[128], a[160], b[160], bad[160], cmd[256];
    snprintf(sub, sizeof sub, "%s/sub", dir);
    snprintf(a, sizeof a, "%s/a.amph", sub);
    snprintf(b, sizeof b, "%s/b.amph", sub);
    snprintf(bad, sizeof bad, "%s/bad.amph", sub);
    ENSURE(mkdir(sub, 0777) == 0);
    ENSURE(write_file(a, "echo a1\nsource b.amph\necho a2\n") == 0);
    ENSURE(write_file(b, "# b\nset foot.r2 6mm\necho b1\n") == 0);
    ENSURE(write_file(bad, "echo bad1\nsource b.amph; set foot.r1 1kg\necho bad2\n") == 0);
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    amph_err err;
    ENSURE(amph_console_source(fx.c, a, &err) == 0);
    ENSURE(!strcmp(take(fx.out), "a1\nb1\na2\n"));
    ENSURE(fabs(amph_console_spec(fx.c)->foot[0].r2 - 0.006) < 1e-15);
    ENSURE(amph_console_source(fx.c, bad, &err) == AMPH_CONSOLE_REPORTED);
    ENSURE(!strcmp(take(fx.out), "bad1\nb1\n"));
    snprintf(cmd, sizeof cmd, "%s:2: set: foot.r1 wants m, got kg (mass)\n", bad);
    ENSURE(!strcmp(take(fx.err), cmd));
    snprintf(cmd, sizeof cmd, "source %s/nope.amph", dir);
    ENSURE(amph_console_exec(fx.c, cmd, "-c") < 0);
    ENSURE(strstr(take(fx.err), "nope.amph': No such file or directory"));
    ENSURE(amph_console_source(fx.c, "no/such/file.amph", &err) == -1);
    ENSURE(!strcmp(err.msg, "cannot open 'no/such/file.amph': No such file or directory"));
    /* a script that sources itself stops at the nesting limit */
    ENSURE(write_file(a, "source a.amph\n") == 0);
    ENSURE(amph_console_source(fx.c, a, &err) == AMPH_CONSOLE_REPORTED);
    ENSURE(strstr(take(fx.err), "nest deeper than"));
    fx_close(&fx);
    remove(a);
    remove(b);
    remove(bad);
    rmdir(sub);
    rmdir(dir);
}

/* ---------------------------------------------------------------- sweeps */

AMPH_TEST(console, sweep_counts_points) {
    size_t n;
    ENSURE(amph_sweep_count(10, 50, 0.5, &n, NULL) == 0 && n == 81);
    ENSURE(amph_sweep_count(0, 1, 0.1, &n, NULL) == 0 && n == 11);
    ENSURE(amph_sweep_count(4e-5, 2e-4, 2e-5, &n, NULL) == 0 && n == 9);
    ENSURE(amph_sweep_count(3, 3, 1, &n, NULL) == 0 && n == 1);
    ENSURE(amph_sweep_count(50, 10, -10, &n, NULL) == 0 && n == 5);
    ENSURE(amph_sweep_count(10, 50, 0, &n, NULL) < 0);
    ENSURE(amph_sweep_count(10, 50, -1, &n, NULL) < 0);
    amph_sweep_def d = amph_sweep_default_def();
    ENSURE(d.settle == 15.0 && d.measure == 15.0 && d.threads == 0);
    d.from = 0;
    d.to = 0.3;
    d.step = 0.1;
    ENSURE(amph_sweep_value(&d, 3) == 0.3); /* 3*0.1 would overshoot */
}

AMPH_TEST(console, sweep_parallel_matches_serial) {
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    static char serial[1 << 14];
    ENSURE(amph_console_exec(fx.c, "sweep motor.omega 20 30 5 settle 0.2 measure 0.8 threads 1", "-c") == 0);
    snprintf(serial, sizeof serial, "%s", take(fx.out));
    /* the provenance line, then the header */
    ENSURE(starts_with(serial, "# amphibox "));
    ENSURE(strstr(serial, "; reproduce: amphibox -c \"sweep motor.omega 20 30 5 settle 0.2 measure 0.8\"\n"
                          "motor.omega[rad/s],speed[m/s],speed[BL/s],pitch_min[deg],pitch_max[deg],"
                          "omega_mean[rad/s],power[W],cot[-],phase_fy[deg],status\n20,") != NULL);
    ENSURE(count_lines(serial) == 5 && strstr(serial, "\n25,") && strstr(serial, "\n30,"));
    ENSURE(amph_console_exec(fx.c, "sweep motor.omega 20 30 5 settle 0.2 measure 0.8 threads 3", "-c") == 0);
    ENSURE(!strcmp(take(fx.out), serial));
    fx_close(&fx);
}

AMPH_TEST(console, sweep_writes_a_file_atomically) {
    char dir[] = "/tmp/amph_sweep_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char path[160], cmd[320], sub[160];
    snprintf(sub, sizeof sub, "%s/out", dir);
    snprintf(path, sizeof path, "%s/out/s.csv", dir);
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    snprintf(cmd, sizeof cmd, "sweep motor.omega 24 24 1 settle 0 measure 0.8 out %s", path);
    ENSURE(amph_console_exec(fx.c, cmd, "-c") == 0);
    char expect[256];
    snprintf(expect, sizeof expect, "sweep: wrote %s (1 point, ", path);
    ENSURE(starts_with(take(fx.out), expect));
    struct stat st;
    ENSURE(stat(path, &st) == 0 && st.st_size > 100);
    ENSURE(!has_temp_file(sub));
    /* the path is a directory: refused before the sweep runs, no file left */
    snprintf(cmd, sizeof cmd, "sweep motor.omega 24 24 1 settle 0 measure 0.8 out %s", sub);
    ENSURE(amph_console_exec(fx.c, cmd, "-c") < 0);
    ENSURE(strstr(take(fx.err), "is a folder, not a file"));
    ENSURE(!has_temp_file(dir) && !has_temp_file(sub));
    /* a failing point: no file */
    snprintf(cmd, sizeof cmd, "sweep motor.omega 24 600 500 settle 0 measure 0.8 out %s/bad.csv", sub);
    ENSURE(amph_console_exec(fx.c, cmd, "-c") < 0);
    ENSURE(strstr(take(fx.err), "-c: sweep: motor.omega = 524 rad/s: motor.omega: value 524 rad/s is out of range"));
    snprintf(cmd, sizeof cmd, "%s/bad.csv", sub);
    ENSURE(stat(cmd, &st) != 0 && !has_temp_file(sub));
    fx_close(&fx);
    remove(path);
    rmdir(sub);
    rmdir(dir);
}

/* ---------------------------------------------------------------- outlines swept */

/* The rows of a sweep's CSV text (after its provenance and header): row r's
   key cell, unquoted (RFC 4180), into key, and the rest of its line (its
   metrics and status) into rest. 0, or -1 when there is no such row. */
static int csv_row(const char *csv, int r, char *key, size_t kn, char *rest, size_t rn) {
    const char *line = csv;
    for (int skip = 0; skip < r + 2; skip++) {
        line = strchr(line, '\n');
        if (!line) return -1;
        line++;
    }
    size_t k = 0;
    const char *q = line;
    if (*q == '"') {
        for (q++; *q && !(*q == '"' && q[1] != '"'); q++) {
            if (*q == '"') q++; /* a doubled quote is one */
            if (k + 1 < kn) key[k++] = *q;
        }
        if (*q++ != '"') return -1;
    } else {
        while (*q && *q != ',' && *q != '\n')
            if (k + 1 < kn) key[k++] = *q++;
    }
    key[k] = '\0';
    if (*q++ != ',') return -1;
    const char *nl = strchr(q, '\n');
    if (!nl) return -1;
    snprintf(rest, rn, "%.*s", (int)(nl - q), q);
    return 0;
}

/* Sets foot.shape in the console as set_cmd says, or (NULL) by sourcing
   script. */
static int set_shape(amph_console *c, const char *set_cmd, const char *script) {
    char cmd[512];
    if (set_cmd)
        snprintf(cmd, sizeof cmd, "%s", set_cmd);
    else
        snprintf(cmd, sizeof cmd, "source %s", script);
    return amph_console_exec(c, cmd, "-c");
}

AMPH_TEST(console, sweep_over_outlines_matches_set_and_single_runs) {
    /* foot.shape swept, by the program running a script from another
       folder, over a built-in outline, a .foot file named by a path
       relative to the script, and an outline written inline. Each row must
       hold the numbers of `set foot.shape X` (the file named the same way,
       from a script beside it) and a sweep of that one point: the same spec
       gives the same world, so the cells agree to the last of their 9
       digits (tolerance 0). */
    char dir[] = "/tmp/amph_swept_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char sub[128], feet[160], foot[200], script[200], set_script[200], csv_path[200], cmd[8192], real[4096];
    snprintf(sub, sizeof sub, "%s/sub", dir);
    snprintf(feet, sizeof feet, "%s/sub/feet", dir);
    snprintf(csv_path, sizeof csv_path, "%s/o.csv", dir);
    ENSURE(mkdir(sub, 0777) == 0 && mkdir(feet, 0777) == 0);
    /* a D with a notch under it (assets/feet/stepped.foot) */
    ENSURE(put_file(feet, "step.foot", "0 -10\n3 -10\n3 -6\n6 -5\n7 -2\n7 2\n6 5\n4 8\n0 10\n0 -10\n", foot,
                    sizeof foot) == 0);
    ENSURE(realpath(foot, real) != NULL);
    snprintf(cmd, sizeof cmd,
             "sweep foot.shape d, feet/step.foot, \"0 -10, 7 0, 0 10\" settle 0.2 measure 0.8 threads 2 out %s\n",
             csv_path);
    ENSURE(put_file(sub, "s.amph", cmd, script, sizeof script) == 0);
    ENSURE(put_file(sub, "set.amph", "set foot.shape feet/step.foot\n", set_script, sizeof set_script) == 0);
    static char out[1 << 14], err[4096], csv[1 << 14];
    const char *argv[] = {"amphibox", script, NULL};
    int st = run_program(argv, NULL, "/", out, sizeof out, err, sizeof err);
    if (st != 0) fprintf(stderr, "  %s", err);
    ENSURE(st == 0 && err[0] == '\0');
    FILE *f = fopen(csv_path, "r");
    ENSURE(f != NULL);
    csv[fread(csv, 1, sizeof csv - 1, f)] = '\0';
    fclose(f);
    ENSURE(count_lines(csv) == 5);
    /* the key column says which outline: the built-in's index, the file's
       full path and the inline outline as written, quoted */
    const char *want_key[3] = {"0", real, "0 -10, 7 0, 0 10"};
    const char *set_cmd[3] = {"set foot.shape d", NULL, "set foot.shape \"0 -10, 7 0, 0 10\""};
    char key[3][4096], rest[3][1024];
    for (int r = 0; r < 3; r++) {
        ENSURE(csv_row(csv, r, key[r], sizeof key[r], rest[r], sizeof rest[r]) == 0);
        if (strcmp(key[r], want_key[r])) fprintf(stderr, "  row %d: key '%s', want '%s'\n", r, key[r], want_key[r]);
        ENSURE(!strcmp(key[r], want_key[r]));
    }
    snprintf(cmd, sizeof cmd, "\n\"%s\",", real);
    ENSURE(strstr(csv, "\n0,") && strstr(csv, cmd) && strstr(csv, "\n\"0 -10, 7 0, 0 10\","));
    /* the same three by `set`, each one point */
    double speed[3];
    for (int r = 0; r < 3; r++) {
        fixture one;
        ENSURE(fx_open(&one) == 0);
        ENSURE(set_shape(one.c, set_cmd[r], set_script) == 0);
        ENSURE(amph_console_exec(one.c, "sweep motor.omega 24 settle 0.2 measure 0.8", "-c") == 0);
        char *got = take(one.out), *row = strstr(got, "\n24,");
        ENSURE(row != NULL);
        row += 4;
        row[strcspn(row, "\n")] = '\0';
        if (strcmp(row, rest[r])) fprintf(stderr, "  row %d: swept '%s'\n          set   '%s'\n", r, rest[r], row);
        ENSURE(!strcmp(row, rest[r]));
        speed[r] = strtod(row, NULL);
        fx_close(&one);
    }
    /* three outlines that swim apart: the comparison is not of one number */
    for (int r = 0; r < 3; r++)
        ENSURE(speed[r] > 0.005 && fabs(speed[r] - speed[(r + 1) % 3]) > 0.02 * speed[r]);
    /* each key reads back as `set` takes it, to the same outline */
    for (int r = 1; r < 3; r++) {
        fixture a, b;
        ENSURE(fx_open(&a) == 0 && fx_open(&b) == 0);
        snprintf(cmd, sizeof cmd, "set foot.shape \"%s\"", key[r]);
        ENSURE(amph_console_exec(a.c, cmd, "-c") == 0 && set_shape(b.c, set_cmd[r], set_script) == 0);
        const amph_spec *ma = amph_console_spec(a.c), *mb = amph_console_spec(b.c);
        ENSURE(ma->foot[0].shape == AMPH_SHAPE_FILE && ma->foot_outline[0].n == mb->foot_outline[0].n);
        ENSURE(!memcmp(ma->foot_outline[0].p, mb->foot_outline[0].p,
                       sizeof ma->foot_outline[0].p[0] * (size_t)ma->foot_outline[0].n));
        fx_close(&a);
        fx_close(&b);
    }
    /* the provenance records the list so that it parses back to the same
       values (a file by its full path, the inline outline in quotes), and
       --rerun, from yet another folder, makes the same bytes */
    char text[2048];
    amph_prov prov;
    snprintf(text, sizeof text, "%.*s", (int)strcspn(csv, "\n"), csv);
    ENSURE(amph_prov_parse(text, "csv:1", &prov, NULL) == 0 && prov.commands != NULL);
    snprintf(text, sizeof text, "%s", prov.commands);
    amph_prov_free(&prov);
    snprintf(cmd, sizeof cmd, "sweep foot.shape d, %s, \"0 -10, 7 0, 0 10\" settle 0.2 measure 0.8", real);
    if (strcmp(text, cmd)) fprintf(stderr, "  recorded '%s'\n  expected '%s'\n", text, cmd);
    ENSURE(!strcmp(text, cmd));
    fixture fx;
    ENSURE(fx_open(&fx) == 0);
    amph_lexer lx;
    amph_words w = {0};
    amph_lexer_init(&lx, text);
    ENSURE(amph_lexer_next(&lx, &w, NULL) == 1 && w.argc == 9);
    static amph_sweep_def again;
    again = amph_sweep_default_def();
    again.axis[0].param = amph_param_find("foot.shape");
    int i = 2;
    ENSURE(amph_sweep_parse_list(fx.c, &again, &again.axis[0], w.argc, w.argv, &i, NULL) == 0 && i == 5);
    amph_words_free(&w);
    ENSURE(again.axis[0].nlist == 3 && again.noutlines == 2);
    ENSURE(again.axis[0].list[0] == AMPH_SHAPE_D && again.axis[0].list[1] == -1.0 && again.axis[0].list[2] == -2.0);
    ENSURE(!strcmp(again.outline[0].text, real) && again.outline[0].o.n == 9);
    ENSURE(!strcmp(again.outline[1].text, "0 -10, 7 0, 0 10") && again.outline[1].o.n == 3);
    const char *rerun[] = {"amphibox", "--rerun", csv_path, NULL};
    st = run_program(rerun, NULL, "/", out, sizeof out, err, sizeof err);
    if (st != 0 || strcmp(out, csv)) fprintf(stderr, "  --rerun: %d %s\n%s", st, err, out);
    ENSURE(st == 0 && !strcmp(out, csv));
    /* refusals name the row */
    static const struct {
        const char *cmd, *msg;
    } bad[] = {
        {"sweep foot.shape d, file", "-c: sweep: foot.shape: give the outline's .foot file instead of 'file'\n"},
        {"sweep foot.shape d,no.foot",
         "-c: sweep: foot.shape: cannot open foot outline 'no.foot': No such file or directory\n"},
        {"sweep foot.shape d, \"0 -10, 7 0\"", "-c: sweep: foot.shape: fewer than 3 vertices (2)\n"},
        {"sweep foot.hind.shape rect, settle 1",
         "-c: sweep: foot.hind.shape: the list ends with a comma (nothing after 'rect,')\n"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        ENSURE(amph_console_exec(fx.c, bad[k].cmd, "-c") < 0);
        const char *e = take(fx.err);
        if (strcmp(e, bad[k].msg)) fprintf(stderr, "  %s: '%s'\n", bad[k].cmd, e);
        ENSURE(!strcmp(e, bad[k].msg));
    }
    /* a list may have blanks after its commas on any row */
    ENSURE(amph_console_exec(fx.c, "sweep motor.omega 24, 26.5rad/s, 30 settle 0.2 measure 0.8", "-c") == 0);
    const char *rows = take(fx.out);
    ENSURE(count_lines(rows) == 5 && strstr(rows, "\n24,") && strstr(rows, "\n26.5,") && strstr(rows, "\n30,"));
    /* a sweep that names a file is one that reads one (live mode's page guard) */
    char *files[] = {"sweep", "foot.shape", "d,", "feet/step.foot", "motor.omega", "24,30", NULL};
    char *none[] = {"sweep",       "foot.front.shape", "d,rect", "0 -10, 7 0, 0 10", "settle", "1",
                    "motor.omega", "x.foot",           NULL};
    char *range[] = {"sweep", "foot.shape", "d", "plate", "1", NULL};
    ENSURE(amph_sweep_names_files(fx.c, 6, files) == 1 && amph_sweep_names_files(fx.c, 8, none) == 0 &&
           amph_sweep_names_files(fx.c, 5, range) == 0);
    fx_close(&fx);
    remove(csv_path);
    remove(script);
    remove(set_script);
    remove(foot);
    rmdir(feet);
    rmdir(sub);
    rmdir(dir);
}

/* ---------------------------------------------------------------- the program */

#define OUT_ERR out, sizeof out, err, sizeof err

AMPH_TEST(console, program_runs_commands) {
    char out[4096], err[4096];
    ENSURE(run_c("echo ok; set foot.r1 10mm; foot.r1", OUT_ERR) == 0);
    ENSURE(!strcmp(out, "ok\nfoot.r1 0.01 m\n") && err[0] == '\0');
    const char *v[] = {"amphibox", "--version", NULL};
    ENSURE(run_program(v, NULL, NULL, OUT_ERR) == 0 && starts_with(out, "amphibox "));
    const char *h[] = {"amphibox", "--help", NULL};
    ENSURE(run_program(h, NULL, NULL, OUT_ERR) == 0 && starts_with(out, "usage: amphibox"));
    const char *none[] = {"amphibox", NULL};
    ENSURE(run_program(none, "echo from stdin\nmotor.omega\n", NULL, OUT_ERR) == 0);
    ENSURE(!strcmp(out, "from stdin\nmotor.omega 24 rad/s\n"));
    ENSURE(run_program(none, "echo a\n\nbogus\necho b\n", NULL, OUT_ERR) == 1);
    ENSURE(!strcmp(out, "a\n") && starts_with(err, "<stdin>:3: unknown command or parameter 'bogus'"));
    const char *bad[] = {"amphibox", "--frobnicate", NULL};
    ENSURE(run_program(bad, NULL, NULL, OUT_ERR) == 2 && strstr(err, "unknown option '--frobnicate'"));
}

AMPH_TEST(console, program_reports_bad_input) {
    char out[4096], err[4096];
    static const struct {
        const char *cmd, *msg;
    } cases[] = {
        {"frobnicate", "-c: unknown command or parameter 'frobnicate'\n"},
        {"motor.omga", "-c: unknown command or parameter 'motor.omga' (did you mean 'motor.omega'?)\n"},
        {"set motor.omga 3", "-c: set: unknown parameter 'motor.omga' (did you mean 'motor.omega'?)\n"},
        {"set foot.r1 10furlong",
         "-c: set: foot.r1: unknown unit 'furlong' (known: m g s rad N Pa W J Hz deg rpm; prefixes n u m c k M G)\n"},
        {"set foot.r1 10g", "-c: set: foot.r1 wants m, got g (mass)\n"},
        {"set foot.r1 -0.01", "-c: set: foot.r1: value -0.01 m is out of range [0.0001, 0.02] m\n"},
        {"set foot.r1 abc", "-c: set: foot.r1: 'abc' is not a number\n"},
        {"set foot.r1", "-c: set: missing argument (usage: set NAME VALUE)\n"},
        {"modes now", "-c: modes: too many arguments (usage: modes)\n"},
        {"source no_such_file.amph", "-c: source: cannot open 'no_such_file.amph': No such file or directory\n"},
        {"echo \"abc", "-c: unterminated quote\n"},
        {"run -1", "-c: run: SECONDS must be a positive time, got -1 s\n"},
        {"run", "-c: run: missing argument (usage: run SECONDS)\n"},
        {"sweep motor.omega 10 50 0", "-c: sweep: STEP must not be 0\n"},
        {"sweep motor.omega 10 50 -1", "-c: sweep: STEP -1 goes away from TO (from 10 to 50 needs a positive step)\n"},
        {"sweep motor.omega 10 50 1 out /etc/passwd/x.csv", "-c: sweep: cannot write '/etc/passwd/x.csv': a part of '/etc/passwd' is a file, not a folder\n"},
        {"sweep motor.omega 10 50 1 speed 3", "-c: sweep: unknown option 'speed' (settle S, measure S, out FILE.csv, threads N, shard K/N, with METRIC, continue)\n"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int st = run_c(cases[i].cmd, OUT_ERR);
        if (st != 1 || strcmp(err, cases[i].msg) != 0)
            fprintf(stderr, "case '%s': status %d, stderr '%s'\n", cases[i].cmd, st, err);
        ENSURE(st == 1);
        ENSURE(!strcmp(err, cases[i].msg));
        ENSURE(out[0] == '\0');
    }
    struct stat st;
    ENSURE(stat("/etc/passwd", &st) == 0 && S_ISREG(st.st_mode));
    ENSURE(!has_temp_file("/etc"));
}

AMPH_TEST(console, program_stops_a_script_at_its_first_error) {
    char dir[] = "/tmp/amph_script_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char path[160], expect[256], out[4096], err[4096];
    snprintf(path, sizeof path, "%s/x.amph", dir);
    ENSURE(write_file(path, "# a script\necho one\nset foot.r1 10g\necho two\n") == 0);
    const char *argv[] = {"amphibox", path, "-c", "echo three", NULL};
    ENSURE(run_program(argv, NULL, NULL, OUT_ERR) == 1);
    ENSURE(!strcmp(out, "one\n"));
    snprintf(expect, sizeof expect, "%s:3: set: foot.r1 wants m, got g (mass)\n", path);
    ENSURE(!strcmp(err, expect));
    /* relative to the current directory, and a missing script argument */
    const char *rel[] = {"amphibox", "x.amph", NULL};
    ENSURE(run_program(rel, NULL, dir, OUT_ERR) == 1);
    ENSURE(!strcmp(err, "x.amph:3: set: foot.r1 wants m, got g (mass)\n"));
    const char *missing[] = {"amphibox", "missing.amph", "-c", "echo never", NULL};
    ENSURE(run_program(missing, NULL, dir, OUT_ERR) == 1);
    ENSURE(out[0] == '\0' && !strcmp(err, "amphibox: cannot open 'missing.amph': No such file or directory\n"));
    /* scripts and -c run in order */
    ENSURE(write_file(path, "echo one\n") == 0);
    const char *order[] = {"amphibox", "-c", "echo zero", "x.amph", "-c", "echo two", NULL};
    ENSURE(run_program(order, NULL, dir, OUT_ERR) == 0);
    ENSURE(!strcmp(out, "zero\none\ntwo\n"));
    remove(path);
    rmdir(dir);
}

/* 1 when assets/docs/reference.md holds, between "<!-- TAG:begin -->" and
   "<!-- TAG:end -->", exactly what `amphibox OPTION` prints. */
static int reference_holds(const char *option, const char *tag, const char *starts) {
    static char out[65536], err[4096], page[1 << 18];
    const char *argv[] = {"amphibox", option, NULL};
    if (run_program(argv, NULL, NULL, out, sizeof out, err, sizeof err) != 0 || strncmp(out, starts, strlen(starts)))
        return 0;
    FILE *f = fopen(AMPH_SOURCE_DIR "/assets/docs/reference.md", "rb");
    if (!f) return 0;
    size_t got = fread(page, 1, sizeof page - 1, f);
    fclose(f);
    page[got] = '\0';
    char b[64], e[64];
    snprintf(b, sizeof b, "<!-- %s:begin -->\n", tag);
    snprintf(e, sizeof e, "<!-- %s:end -->", tag);
    const char *begin = strstr(page, b), *end = strstr(page, e);
    const size_t nb = strlen(b);
    int same = begin && end && end > begin && (size_t)(end - begin - nb) == strlen(out) &&
               memcmp(begin + nb, out, strlen(out)) == 0;
    if (!same) fprintf(stderr, "assets/docs/reference.md: its %s table differs from `amphibox %s`\n", tag, option);
    return same;
}

AMPH_TEST(console, parameter_page_is_current) {
    /* the reference page's parameter table is `amphibox --params-md`: the
       documentation comes from the one parameter table */
    ENSURE(reference_holds("--params-md", "params", "| name |"));
}

AMPH_TEST(console, command_page_is_current) {
    /* and its command table is `amphibox --commands-md`, the rows every
       module registers (the full build's: without the renderer, the film's
       and live mode's rows say they are not in the build) */
#if AMPH_HAS_RENDER
    ENSURE(reference_holds("--commands-md", "commands", "| command |"));
#else
    ENSURE(!reference_holds("--commands-md", "commands", "| command |"));
#endif
}

AMPH_TEST(console, same_script_twice_same_bytes) {
    /* Determinism end to end: the same script run twice by the real program
       writes byte-identical CSV, in parallel (all cores) and serially. */
    char dir[] = "/tmp/amph_det_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char script[128], csv[3][160], body[1024];
    snprintf(script, sizeof script, "%s/det.amph", dir);
    for (int k = 0; k < 3; k++) snprintf(csv[k], sizeof csv[k], "%s/run%d.csv", dir, k);
    snprintf(body, sizeof body,
             "set motor.omega 30\n"
             "sweep motor.omega 22 38 4 settle 3 measure 4 out %s/run0.csv\n"
             "sweep motor.omega 22 38 4 settle 3 measure 4 out %s/run1.csv threads 1\n",
             dir, dir);
    ENSURE(write_file(script, body) == 0);
    static char out[8192], err[8192];
    const char *argv[] = {"amphibox", script, NULL};
    ENSURE(run_program(argv, NULL, NULL, out, sizeof out, err, sizeof err) == 0);
    ENSURE(rename(csv[0], csv[2]) == 0); /* keep the first parallel run */
    ENSURE(run_program(argv, NULL, NULL, out, sizeof out, err, sizeof err) == 0);
    static char bytes[3][8192];
    size_t len[3];
    for (int k = 0; k < 3; k++) {
        FILE *f = fopen(csv[k], "rb");
        ENSURE(f != NULL);
        len[k] = fread(bytes[k], 1, sizeof bytes[k], f);
        fclose(f);
        remove(csv[k]);
    }
    remove(script);
    rmdir(dir);
    ENSURE(len[0] > 200 && count_lines(bytes[0]) == 7); /* provenance, header and 5 points */
    ENSURE(len[0] == len[2] && memcmp(bytes[0], bytes[2], len[0]) == 0); /* parallel, twice */
    ENSURE(len[0] == len[1] && memcmp(bytes[0], bytes[1], len[0]) == 0); /* parallel = serial */
}

AMPH_TEST(console, interrupted_program_leaves_no_file) {
    /* Ctrl-C (SIGINT) or SIGTERM in the middle of a sweep writing a CSV: the
       program ends by the signal and leaves neither the file nor its
       temporary, nor the folder it made for it. */
    static const int sigs[2] = {SIGINT, SIGTERM};
    for (int k = 0; k < 2; k++) {
        char dir[] = "/tmp/amph_signal_XXXXXX";
        ENSURE(mkdtemp(dir) != NULL);
        char out[160];
        snprintf(out, sizeof out, "%s/made/f.csv", dir);
        pid_t pid = fork();
        ENSURE(pid >= 0);
        if (pid == 0) {
            int devnull = open("/dev/null", O_WRONLY);
            if (devnull >= 0) {
                dup2(devnull, 1);
                dup2(devnull, 2);
            }
            char cmd[256];
            snprintf(cmd, sizeof cmd, "sweep motor.omega 10 50 0.05 settle 15 measure 15 threads 1 out %s", out);
            execl(AMPH_BINARY, "amphibox", "-c", cmd, (char *)NULL);
            _exit(127);
        }
        usleep(400 * 1000); /* the sweep (801 points) is under way, the temporary open */
        kill(pid, sigs[k]);
        int st;
        ENSURE(waitpid(pid, &st, 0) == pid);
        ENSURE(WIFSIGNALED(st) && WTERMSIG(st) == sigs[k]);
        DIR *d = opendir(dir);
        ENSURE(d != NULL);
        int n = 0;
        struct dirent *e;
        while ((e = readdir(d)) != NULL) n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
        closedir(d);
        rmdir(dir);
        ENSURE(n == 0);
    }
}

AMPH_TEST(console, film_commands_in_this_build) {
    /* The program registers the film's commands where it has a renderer;
       a console-only build (AMPHIBOX_RENDER=OFF) keeps `snapshot` and
       `record` in help, and using one fails with one line saying why,
       before anything is written. */
    char out[8192], err[1024];
    ENSURE(run_c("help", out, sizeof out, err, sizeof err) == 0);
    ENSURE(strstr(out, "snapshot FILE.png") && strstr(out, "record start FILE.mp4"));
    char dir[] = "/tmp/amph_nr_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "set render.width 64; set render.height 36; snapshot %s/a.png", dir);
    int rc = run_c(cmd, out, sizeof out, err, sizeof err);
    char png[64];
    snprintf(png, sizeof png, "%s/a.png", dir);
    struct stat st;
    int made = stat(png, &st) == 0;
#if AMPH_HAS_RENDER
    ENSURE(rc == 0 && made && strstr(out, "snapshot: wrote "));
#else
    ENSURE(rc == 1 && !made);
    ENSURE(!strcmp(err, "-c: snapshot: this amphibox was built without a renderer (AMPHIBOX_RENDER=OFF): "
                        "rebuild with -DAMPHIBOX_RENDER=ON to make stills and clips\n"));
#endif
    remove(png);
    rmdir(dir);
}

AMPH_TEST(console, sweep_of_a_parameter_with_no_effect_is_refused) {
    /* robot.E feeds only `modes`; motor.torque is unused in speed mode;
       metrics.settle is not what a sweep settles by: each would give
       identical rows. In torque mode motor.torque is swept as usual. */
    char out[4096], err[1024];
    static const char *const refused[] = {"sweep robot.E 1e9 2e11 5e10 settle 1 measure 1",
                                          "sweep motor.torque 1e-5 5e-5 1e-5 settle 1 measure 1",
                                          "sweep metrics.settle 1 5 1 settle 1 measure 1"};
    for (size_t i = 0; i < sizeof refused / sizeof refused[0]; i++) {
        ENSURE(run_c(refused[i], out, sizeof out, err, sizeof err) == 1);
        ENSURE(strstr(err, "does not change the simulation") && strstr(err, "every point would give the same numbers"));
    }
    ENSURE(run_c("set motor.mode torque; sweep motor.torque 1e-5 5e-5 2e-5 settle 1 measure 1", out, sizeof out, err,
                 sizeof err) == 0);
    ENSURE(strstr(out, "motor.torque[N*m],speed[m/s]") != NULL);
}

AMPH_TEST(console, sizes_are_refused_up_front) {
    /* What a user can ask for has a limit, refused before anything is
       allocated, the limit in the message. */
    char out[4096], err[1024];
    ENSURE(run_c("sweep motor.omega 20 30 5 measure 1e6 threads 2", out, sizeof out, err, sizeof err) == 1);
    ENSURE(strstr(err, "settle 15 s + measure 1e+06 s at sim.dt 0.001 s is 1e+09 steps a point, more than a point "
                       "may take (1e+08)") != NULL);
    ENSURE(run_c("set render.width 16384; set render.height 16384; snapshot big.png", out, sizeof out, err,
                 sizeof err) == 1);
#if AMPH_HAS_RENDER
    ENSURE(strstr(err, "more than the 33.6 Mpx (8192 x 4096) a frame may have") != NULL);
#endif
    ENSURE(run_c("run 2e6", out, sizeof out, err, sizeof err) == 1);
    ENSURE(strstr(err, "2e+06 s at sim.dt 0.001 s is 2e+09 steps, more than one run may take (1e+09); split it") !=
           NULL);
}

AMPH_TEST(console, messages_say_what_matters) {
    /* a value just past a bound shows the digits that put it there; an
       unknown word of 2000 characters is named by its start only */
    char out[4096], err[4096];
    ENSURE(run_c("set render.trail 8.0000001", out, sizeof out, err, sizeof err) == 1);
    ENSURE(!strcmp(err, "-c: set: render.trail: value 8.0000001 s is out of range [0, 8] s\n"));
    char word[2001];
    memset(word, 'q', 2000);
    word[2000] = '\0';
    ENSURE(run_c(word, out, sizeof out, err, sizeof err) == 1);
    ENSURE(strlen(err) < 120 && strstr(err, "unknown command or parameter 'qqqq") && strstr(err, "...'"));
}

/* The state after the commands in a fresh console, and what it printed. */
static int state_after_commands(const char *commands, amph_state *st, char *printed, size_t n) {
    fixture fx;
    if (fx_open(&fx) != 0) return -1;
    int rc = amph_console_exec(fx.c, commands, "-c");
    if (rc == 0) amph_sim_state(amph_console_sim(fx.c), st);
    fflush(fx.out);
    rewind(fx.out);
    size_t got = fread(printed, 1, n - 1, fx.out);
    printed[got] = '\0';
    fx_close(&fx);
    return rc;
}

AMPH_TEST(console, ground_rows_set_mid_run_change_the_walk) {
    /* On the bank, walking: ground.stiffness, ground.damping and
       ground.presliding set between two runs act from the next step on
       (the world is not rebuilt, and what follows differs from not setting
       them). */
    const char *walk = "set robot.rigid 0; set robot.start ground; set robot.x0 10.5; set motor.omega 45; run 0.3; ";
    static const char *const sets[] = {"set ground.stiffness 5e7; ", "set ground.damping 2e-3; ",
                                       "set ground.presliding 1e-4; "};
    char cmd[512];
    static char printed[4096];
    amph_state base, st;
    snprintf(cmd, sizeof cmd, "%srun 0.3", walk);
    ENSURE(state_after_commands(cmd, &base, printed, sizeof printed) == 0);
    for (size_t i = 0; i < sizeof sets / sizeof sets[0]; i++) {
        snprintf(cmd, sizeof cmd, "%s%srun 0.3", walk, sets[i]);
        ENSURE(state_after_commands(cmd, &st, printed, sizeof printed) == 0);
        if (!strstr(printed, "world rebuilt") && st.com_x == base.com_x && st.com_y == base.com_y)
            fprintf(stderr, "  %s changed nothing\n", sets[i]);
        ENSURE(!strstr(printed, "world rebuilt"));
        ENSURE(st.t == base.t && (st.com_x != base.com_x || st.com_y != base.com_y || st.pitch != base.pitch));
    }
}
