// SPDX-License-Identifier: MIT
// Traces: the CSV's columns come from the channel table, a row a step (or
// rows at exact times on a rate's grid, interpolated), each foot's forces
// add up to their components at every row, and in steady swimming the mean
// horizontal water force over whole turns vanishes (the mean speed is
// constant, so the momentum does not grow). Then what is refused, and what
// is kept when a run fails.
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amph_channels.h"
#include "console.h"
#include "csv.h"
#include "ensure.h"

typedef struct tfx {
    amph_console *c;
    FILE *out, *err;
    char dir[32];
} tfx;

static int tfx_open(tfx *f) {
    snprintf(f->dir, sizeof f->dir, "/tmp/amph_trace_XXXXXX");
    if (!mkdtemp(f->dir)) return -1;
    f->out = tmpfile();
    f->err = tmpfile();
    f->c = f->out && f->err ? amph_console_create(f->out, f->err) : NULL;
    return f->c ? 0 : -1;
}

static void tfx_close(tfx *f) {
    amph_console_destroy(f->c);
    if (f->out) fclose(f->out);
    if (f->err) fclose(f->err);
    char cmd[96];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", f->dir);
    if (system(cmd) != 0) fprintf(stderr, "  could not remove %s\n", f->dir);
}

static const char *take(FILE *f) {
    static char buf[8192];
    fflush(f);
    long n = ftell(f);
    rewind(f);
    size_t got = fread(buf, 1, n > 0 && (size_t)n < sizeof buf ? (size_t)n : sizeof buf - 1, f);
    buf[got] = '\0';
    rewind(f);
    if (ftruncate(fileno(f), 0) != 0) buf[0] = '\0';
    return buf;
}

/* A CSV read back: its header cells and its rows of numbers. */
typedef struct csv {
    int ncol;
    char names[64][48];
    long nrow;
    double *v; /* nrow x ncol */
    int comments; /* "#" lines (the provenance) */
} csv;

/* Read through the program's one CSV module (csv.h): every row must have
   the header's fields and every cell be a number. */
static int csv_read(const char *path, csv *out) {
    memset(out, 0, sizeof *out);
    amph_csv c;
    amph_err e;
    if (amph_csv_read(path, &c, &e) != 0) {
        fprintf(stderr, "  %s\n", e.msg);
        return -1;
    }
    int rc = c.ncols <= 64 ? 0 : -1;
    out->ncol = rc == 0 ? c.ncols : 0;
    out->comments = c.ncomments;
    for (int k = 0; k < out->ncol; k++) snprintf(out->names[k], sizeof out->names[0], "%s", c.names[k]);
    out->v = malloc((c.nrows + 1) * (size_t)(out->ncol ? out->ncol : 1) * sizeof *out->v);
    if (!out->v) rc = -1;
    for (size_t r = 0; r < c.nrows && rc == 0; r++)
        for (int k = 0; k < out->ncol && rc == 0; k++)
            if (amph_csv_number(&c, r, k, &out->v[r * (size_t)out->ncol + (size_t)k], &e) != 0) {
                fprintf(stderr, "  %s\n", e.msg);
                rc = -1;
            }
    out->nrow = (long)c.nrows;
    amph_csv_free(&c);
    return rc;
}

static int col(const csv *t, const char *name) {
    for (int k = 0; k < t->ncol; k++)
        if (!strcmp(t->names[k], name)) return k;
    return -1;
}

static double at(const csv *t, long r, int k) { return t->v[r * t->ncol + k]; }

AMPH_TEST(trace, columns_rows_and_times) {
    tfx f;
    ENSURE(tfx_open(&f) == 0);
    char cmd[512], path[128];
    snprintf(path, sizeof path, "%s/t.csv", f.dir);
    snprintf(cmd, sizeof cmd, "run 1; trace %s 0.1", path);
    ENSURE(amph_console_exec(f.c, cmd, "-c") == 0);
    char want[256];
    snprintf(want, sizeof want, "trace: wrote %s (101 rows, t = 1..1.1 s)\n", path);
    ENSURE(!strcmp(take(f.out), want));
    csv t;
    ENSURE(csv_read(path, &t) == 0);
    /* one column per channel, "name[unit]" */
    ENSURE(t.ncol == (int)amph_channel_count());
    for (size_t i = 0; i < amph_channel_count(); i++) {
        char name[64];
        snprintf(name, sizeof name, "%s[%s]", amph_channel_at(i)->name, amph_channel_at(i)->unit);
        ENSURE(!strcmp(t.names[i], name));
    }
    /* the starting state, then a row a step, at the steps' own times */
    ENSURE(t.nrow == 101);
    for (long r = 0; r < t.nrow; r++) ENSURE_NEAR(at(&t, r, 0), 1.0 + 1e-3 * (double)r, 1e-9);
    free(t.v);

    /* at a rate: rows on the grid t0 + k / rate, interpolated between steps
       (at 300 Hz every row falls between two steps of 1 ms); the centre of
       mass moves smoothly, so a row lies within the step's chord */
    snprintf(path, sizeof path, "%s/r.csv", f.dir);
    snprintf(cmd, sizeof cmd, "trace start %s rate 300; run 0.05; run 0.05; trace stop", path);
    ENSURE(amph_console_exec(f.c, cmd, "-c") == 0);
    ENSURE(csv_read(path, &t) == 0);
    ENSURE(t.nrow == 31); /* 0.1 s at 300 Hz, and the start */
    for (long r = 0; r < t.nrow; r++) ENSURE_NEAR(at(&t, r, 0), 1.1 + (double)r / 300.0, 1e-9);
    free(t.v);
    tfx_close(&f);
}

AMPH_TEST(trace, forces_add_up_and_balance_over_whole_turns) {
    /* At 34 rad/s after 15 s of settling, 20 s traced: each foot's fx and
       fy equal the sums of their components at every row (to the 9 printed
       digits), and the mean total horizontal water force over the whole
       turns is zero within 2 % of its amplitude. */
    tfx f;
    ENSURE(tfx_open(&f) == 0);
    char cmd[512], path[128];
    snprintf(path, sizeof path, "%s/f.csv", f.dir);
    snprintf(cmd, sizeof cmd, "set motor.omega 34; run 15; trace %s 20", path);
    ENSURE(amph_console_exec(f.c, cmd, "-c") == 0);
    csv t;
    ENSURE(csv_read(path, &t) == 0);
    ENSURE(t.nrow == 20001);
    const char *feet[2] = {"front", "hind"};
    int fx[2], fy[2];
    for (int i = 0; i < 2; i++) {
        char n[8][48];
        const char *parts[8] = {"fx_drag[N]", "fx_lift[N]", "fx[N]", "fy_buoy[N]", "fy_drag[N]", "fy_added[N]", "fy[N]",
                                NULL};
        int k[7];
        for (int j = 0; j < 7; j++) {
            snprintf(n[j], sizeof n[j], "%s.%s", feet[i], parts[j]);
            k[j] = col(&t, n[j]);
            ENSURE(k[j] >= 0);
        }
        fx[i] = k[2], fy[i] = k[6];
        for (long r = 0; r < t.nrow; r++) {
            double sx = at(&t, r, k[0]) + at(&t, r, k[1]), sy = at(&t, r, k[3]) + at(&t, r, k[4]) + at(&t, r, k[5]);
            /* each value printed to 9 digits: half a unit in the 9th of each */
            double ex = 1e-8 * (fabs(at(&t, r, k[0])) + fabs(at(&t, r, k[1])) + fabs(at(&t, r, k[2]))) + 1e-15;
            double ey = 1e-8 * (fabs(at(&t, r, k[3])) + fabs(at(&t, r, k[4])) + fabs(at(&t, r, k[5])) +
                                fabs(at(&t, r, k[6]))) + 1e-15;
            ENSURE_NEAR(at(&t, r, k[2]), sx, ex);
            ENSURE_NEAR(at(&t, r, k[6]), sy, ey);
        }
    }
    /* whole turns: from the first row to the last one a whole number of
       turns of the eccentric later */
    const int th = col(&t, "rotor_angle[rad]");
    const double turns = floor((at(&t, t.nrow - 1, th) - at(&t, 0, th)) / (2.0 * M_PI));
    const double end = at(&t, 0, th) + 2.0 * M_PI * turns;
    double sum = 0.0, lo = INFINITY, hi = -INFINITY;
    long n = 0;
    for (long r = 0; r < t.nrow && at(&t, r, th) < end; r++, n++) {
        double F = at(&t, r, fx[0]) + at(&t, r, fx[1]);
        sum += F;
        lo = fmin(lo, F);
        hi = fmax(hi, F);
    }
    ENSURE(turns >= 100 && n > 18000);
    const double mean = sum / (double)n, amp = 0.5 * (hi - lo);
    if (!(fabs(mean) <= 0.02 * amp)) fprintf(stderr, "  mean %g N, amplitude %g N\n", mean, amp);
    ENSURE(amp > 1e-3);
    ENSURE(fabs(mean) <= 0.02 * amp);
    (void)fy;
    free(t.v);
    tfx_close(&f);
}

AMPH_TEST(trace, refusals_and_what_is_kept) {
    tfx f;
    ENSURE(tfx_open(&f) == 0);
    static const struct {
        const char *cmd, *msg;
    } cases[] = {
        {"trace stop", "-c: trace: no trace is being written (trace start FILE.csv first)\n"},
        {"trace a.txt 1", "-c: trace: 'a.txt': a trace is written as CSV, so its name must end in .csv, not .txt\n"},
        {"trace x.csv 1 rate 0", "-c: trace: rate must be in (0, 1e7] Hz, got 0 Hz\n"},
        {"trace x.csv 1 every 5", "-c: trace: unknown option 'every' (rate HZ)\n"},
        {"trace x.csv -1", "-c: trace: SECONDS must be a positive time, got -1 s\n"},
        {"trace start", "-c: trace: usage: trace start FILE.csv [rate HZ]\n"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ENSURE(amph_console_exec(f.c, cases[i].cmd, "-c") < 0);
        const char *e = take(f.err);
        if (strcmp(e, cases[i].msg)) fprintf(stderr, "  %s -> %s", cases[i].cmd, e);
        ENSURE(!strcmp(e, cases[i].msg));
    }
    /* one at a time */
    char cmd[512], a[128], b[128];
    snprintf(a, sizeof a, "%s/a.csv", f.dir);
    snprintf(b, sizeof b, "%s/b.csv", f.dir);
    snprintf(cmd, sizeof cmd, "trace start %s; trace start %s", a, b);
    ENSURE(amph_console_exec(f.c, cmd, "-c") < 0);
    ENSURE(strstr(take(f.err), "a trace is already being written to") != NULL);
    /* left open at the end: finished and kept, and said so */
    ENSURE(amph_console_exec(f.c, "run 0.01", "-c") == 0);
    ENSURE(amph_console_finish(f.c, NULL) == 0);
    char want[256];
    snprintf(want, sizeof want, "trace: kept %s (11 rows, t = 0..0.01 s)\n", a);
    ENSURE(!strcmp(take(f.err), want));
    ENSURE(access(a, F_OK) == 0 && access(b, F_OK) != 0);
    /* the short form's run fails: the rows up to the failure are kept */
    snprintf(cmd, sizeof cmd, "set motor.mode torque; set motor.torque 5e-4; trace %s 2", b);
    ENSURE(amph_console_exec(f.c, cmd, "-c") < 0);
    const char *e = take(f.err);
    if (!strstr(e, "b.csv (231 rows, t = 0.01..0.24 s)")) fprintf(stderr, "  %s", e);
    ENSURE(strstr(e, "the eccentric turns") && strstr(e, "; trace: kept ") && strstr(e, "b.csv (231 rows, t = 0.01..0.24 s)"));
    csv t;
    ENSURE(csv_read(b, &t) == 0 && t.nrow == 231); /* the step that failed is not a row */
    free(t.v);
    tfx_close(&f);
}

static double metric_of(tfx *f, const char *cmd, const char *name) {
    if (amph_console_exec(f->c, cmd, "-c") != 0) return NAN;
    const char *out = take(f->out);
    const char *p = strstr(out, name);
    return p ? strtod(p + strlen(name), NULL) : NAN;
}

AMPH_TEST(trace, tether_thrust_balances_the_water) {
    /* Held by the tether at 34 rad/s the robot stays put (its mean speed
       under 0.1 % of its free 0.0423 m/s) and its thrust is positive; the
       mean tether pull and the mean horizontal water force over whole
       turns cancel (momentum), to 2 % of the thrust; the thrust does not
       depend on when the tether came on (1 %); with symmetric drag, a fixed
       area and no lift (eq 40's lift always points forward) what is left
       is under a tenth of it (measured: 0.23 against 2.56 mN, the
       quadratic drag of a foot whose stroke is faster one way). */
    tfx f;
    ENSURE(tfx_open(&f) == 0);
    const double thrust = metric_of(&f, "set motor.omega 34; set tether.on 1; set metrics.settle 15; run 30; metrics",
                                    "\nthrust ");
    ENSURE(thrust > 2e-3 && thrust < 3e-3); /* measured 2.56 mN */
    char cmd[512], path[128];
    snprintf(path, sizeof path, "%s/tether.csv", f.dir);
    snprintf(cmd, sizeof cmd, "trace %s 10", path);
    ENSURE(amph_console_exec(f.c, cmd, "-c") == 0);
    csv t;
    ENSURE(csv_read(path, &t) == 0);
    const int th = col(&t, "rotor_angle[rad]"), kt = col(&t, "tether_fx[N]"), kf = col(&t, "front.fx[N]"),
              kh = col(&t, "hind.fx[N]"), kx = col(&t, "com_x[m]");
    ENSURE(th >= 0 && kt >= 0 && kf >= 0 && kh >= 0 && kx >= 0);
    const double turns = floor((at(&t, t.nrow - 1, th) - at(&t, 0, th)) / (2.0 * M_PI));
    const double end = at(&t, 0, th) + 2.0 * M_PI * turns;
    double pull = 0.0, water = 0.0;
    long n = 0, last = 0;
    for (long r = 0; r < t.nrow && at(&t, r, th) < end; r++, n++, last = r) {
        pull += at(&t, r, kt);
        water += at(&t, r, kf) + at(&t, r, kh);
    }
    pull /= (double)n, water /= (double)n;
    ENSURE_NEAR(-pull, thrust, 0.02 * thrust);
    ENSURE_NEAR(pull + water, 0.0, 0.02 * thrust);
    const double drift = (at(&t, last, kx) - at(&t, 0, kx)) / (at(&t, last, 0) - at(&t, 0, 0));
    ENSURE(fabs(drift) < 1e-3 * 0.0332);
    free(t.v);
    /* on from the start of a fresh world, or switched on after 30 s free */
    const double later = metric_of(&f, "reset; set motor.omega 34; set metrics.settle 15; run 30; set tether.on 1; "
                                       "run 30; metrics", "\nthrust ");
    ENSURE_NEAR(later, thrust, 0.01 * thrust);
    const double bare = metric_of(&f, "reset; set motor.omega 34; set tether.on 1; set foot.cx_fwd 1.65; "
                                      "set foot.cx_back 1.65; set water.fixed_area 1; set foot.cl 0; "
                                      "set metrics.settle 15; run 30; metrics", "\nthrust ");
    ENSURE(fabs(bare) < 0.1 * thrust);
    /* no tether, no thrust line */
    ENSURE(amph_console_exec(f.c, "reset; run 6; metrics", "-c") == 0);
    ENSURE(strstr(take(f.out), "thrust") == NULL);
    tfx_close(&f);
}

/* The last line of a file (its provenance for `trace start ... stop`). */
static int last_line(const char *path, char *buf, size_t cap) {
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char line[16384];
    buf[0] = '\0';
    while (fgets(line, sizeof line, fp)) snprintf(buf, cap, "%s", line);
    fclose(fp);
    return 0;
}

AMPH_TEST(trace, provenance_across_a_rebuild_says_so) {
    /* A trace begun before a change that rebuilds the world (t back to 0)
       cannot be made again by one reproduce line: its last line says so,
       where it once named a garbled line (the record begins again at a
       rebuild, and the trace's place in it was lost). Without a rebuild the
       line is the commands, in order. */
    tfx f;
    ENSURE(tfx_open(&f) == 0);
    char cmd[512], path[128], last[16384];
    snprintf(path, sizeof path, "%s/a.csv", f.dir);
    snprintf(cmd, sizeof cmd, "set motor.omega 30; run 0.01; trace start %s; set motor.omega 31; run 0.01; trace stop",
             path);
    ENSURE(amph_console_exec(f.c, cmd, "-c") == 0);
    ENSURE(last_line(path, last, sizeof last) == 0);
    char want[1024];
    snprintf(want, sizeof want,
             "reproduce: amphibox -c \"set motor.omega 30; run 0.01; trace start %s; set motor.omega 31; run 0.01; "
             "trace stop\"",
             path);
    ENSURE(strstr(last, want) != NULL);
    snprintf(cmd, sizeof cmd, "run 0.01; trace start %s; set foot.r1 9mm; run 0.01; trace stop", path);
    ENSURE(amph_console_exec(f.c, cmd, "-c") == 0);
    ENSURE(last_line(path, last, sizeof last) == 0);
    ENSURE(strstr(last, "made across a rebuild of the world") != NULL && strstr(last, "reproduce") == NULL);
    tfx_close(&f);
}
