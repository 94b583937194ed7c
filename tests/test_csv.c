// SPDX-License-Identifier: MIT
// The one CSV and provenance module (sandbox/io/csv.h): comment lines, the
// header, quoted fields, rows that must match the header, numbers with the
// file and line in every error; the provenance line's grammar, written and
// parsed, shell escapes and shard suffix included; what --rerun lets a
// record hold; and, through the real program, every kind of file the
// program makes replayed by --rerun to the same bytes, writing nothing else.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "console.h"
#include "csv.h"
#include "ensure.h"
#include "rerun.h"

static int parse(const char *text, amph_csv *csv, amph_err *e) {
    return amph_csv_parse(text, strlen(text), "t.csv", csv, e);
}

AMPH_TEST(csv, reads_comments_header_quotes_and_rows) {
    amph_csv c;
    amph_err e = {{0}};
    const char *text = "# amphibox 0.1.0; reproduce: amphibox -c \"sweep motor.omega 1,2\"\n"
                       "foot.shape[-],speed[BL/s],status\n"
                       "\"0 -10, 7 0, 0 10\",0.5,ok\n"
                       "# a comment among the rows\n"
                       "\"say \"\"hi\"\"\",nan,blew_up\n";
    ENSURE(parse(text, &c, &e) == 0);
    ENSURE(c.ncols == 3 && c.nrows == 2 && c.header_line == 2 && c.prov_line == 1);
    ENSURE(!strncmp(c.provenance, "amphibox 0.1.0; reproduce:", 26));
    ENSURE(!strcmp(amph_csv_cell(&c, 0, 0), "0 -10, 7 0, 0 10"));
    ENSURE(!strcmp(amph_csv_cell(&c, 1, 0), "say \"hi\""));
    ENSURE(c.line[0] == 3 && c.line[1] == 5);
    double v;
    ENSURE(amph_csv_number(&c, 0, 1, &v, &e) == 0 && v == 0.5);
    ENSURE(amph_csv_number(&c, 1, 1, &v, &e) == 0 && v != v);
    ENSURE(amph_csv_number(&c, 1, 2, &v, &e) < 0 && !strcmp(e.msg, "t.csv:5: column 3 (status) is not a number: 'blew_up'"));
    ENSURE(amph_csv_column(&c, "speed", &e) == 1 && amph_csv_column(&c, "speed[BL/s]", &e) == 1);
    ENSURE(amph_csv_column(&c, "speed[m/s]", &e) < 0 && strstr(e.msg, "no column 'speed[m/s]'"));
    amph_csv_free(&c);
}

AMPH_TEST(csv, refuses_what_is_not_a_table_naming_the_line) {
    static const struct {
        const char *text, *msg;
    } bad[] = {
        {"a,b\n1,2\n3\n", "t.csv:3: 1 field where the header (line 1) has 2"},
        {"a,b\n1,2,3\n", "t.csv:2: 3 fields where the header (line 1) has 2"},
        {"a,b\n1,2\n\n3,4\n", "t.csv:3: a blank line"},
        {"a,b\n1,2\n3,4", "t.csv:3: the file is cut short"},
        {"a,a\n1,2\n", "t.csv:1: the header names column a twice"},
        {"a,b\n\"1,2\n", "t.csv:2: a quoted field is not closed"},
        {"a,b\n\"1\"x,2\n", "t.csv:2: a quoted field is not closed, or text follows its closing quote"},
        {"# only a comment\n", "t.csv: no header line"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        amph_csv c;
        amph_err e = {{0}};
        const int rc = parse(bad[i].text, &c, &e);
        if (rc == 0 || !strstr(e.msg, bad[i].msg)) fprintf(stderr, "  case %zu: '%s'\n", i, e.msg);
        ENSURE(rc < 0 && strstr(e.msg, bad[i].msg));
    }
}

AMPH_TEST(csv, provenance_written_and_parsed_in_one_grammar) {
    /* what a shell's double quotes give a meaning to is escaped, and comes
       back as it was; a shard's suffix; a line that kept no record */
    const char *text = "caption \"cost: $5 `x` \\ y\"; sweep motor.omega 1,2";
    char line[512];
    amph_prov_writer w;
    amph_prov_begin(&w, line, sizeof line);
    amph_prov_commands(&w, text, strlen(text));
    ENSURE(amph_prov_end(&w, 2, 4) == 0);
    ENSURE(strstr(line, "\\\"cost: \\$5 \\`x\\` \\\\ y\\\"") != NULL);
    ENSURE(strstr(line, "\"; shard 2/4") != NULL);
    amph_prov p;
    amph_err e = {{0}};
    ENSURE(amph_prov_parse(line, "x", &p, &e) == 0);
    ENSURE(p.commands && !strcmp(p.commands, text) && p.shard_k == 2 && p.shard_n == 4);
    amph_prov_free(&p);
    /* the shell reads it back the same way: echo "..." as sh runs it */
    char cmd[700];
    const char *q = strstr(line, "-c ") + 3;
    snprintf(cmd, sizeof cmd, "printf '%%s' %.*s", (int)(strrchr(line, '"') - q + 1), q);
    FILE *sh = popen(cmd, "r");
    ENSURE(sh != NULL);
    char back[512] = "";
    size_t n = fread(back, 1, sizeof back - 1, sh);
    back[n] = '\0';
    ENSURE(pclose(sh) == 0 && !strcmp(back, text));
    /* too small a buffer fails, it does not cut */
    char tiny[40];
    amph_prov_begin(&w, tiny, sizeof tiny);
    amph_prov_commands(&w, text, strlen(text));
    ENSURE(amph_prov_end(&w, 0, 0) < 0);
    amph_prov_unkept(line, sizeof line, "made after more commands than its record keeps");
    ENSURE(amph_prov_parse(line, "x", &p, &e) == 0 && !p.commands && !strcmp(p.why, "made after more commands than its record keeps"));
    static const char *const bad[] = {
        "# amphibox 0.1.0; reproduce: amphibox -c \"run 1",
        "# amphibox 0.1.0; reproduce: amphibox -c \"run 1\" and more",
        "# amphibox 0.1.0; reproduce: amphibox -c \"run 1\"; shard 3/2",
        "# something else",
        "# amphibox; reproduce: amphibox -c \"run 1\"",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        e.msg[0] = '\0';
        ENSURE(amph_prov_parse(bad[i], "f.csv:1", &p, &e) < 0 && !strncmp(e.msg, "f.csv:1: ", 9));
    }
    /* found in a binary file's bytes */
    char bytes[300];
    memset(bytes, 0xff, sizeof bytes);
    const char *rec = "amphibox 0.1.0; reproduce: amphibox -c \"snapshot a.png\"";
    memcpy(bytes + 100, rec, strlen(rec));
    bytes[100 + strlen(rec)] = '\0';
    size_t len;
    const char *at = amph_prov_find(bytes, sizeof bytes, &len);
    ENSURE(at == bytes + 100 && len == strlen(rec));
}

AMPH_TEST(csv, a_record_holds_settings_runs_and_one_file) {
    amph_console *c = amph_console_create(NULL, NULL);
    ENSURE(c != NULL);
    amph_err e = {{0}};
    static const char *const ok[] = {
        "set motor.omega 30; run 1; trace t.csv 2",
        "set motor.omega 30; trace start t.csv; run 1; set motor.omega 31; run 1; trace stop",
        "caption \"a b\"; record start a.mp4; run 0.2; record stop",
        "sweep motor.omega 1,2 settle 1 measure 1",
    };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) ENSURE(amph_rerun_check(c, ok[i], &e) == 0);
    static const struct {
        const char *rec, *msg;
    } bad[] = {
        {"snapshot a.png; trace x.csv 1", "goes on after the command that made the file (command 2, 'trace')"},
        {"source evil.amph; sweep motor.omega 1,2", "holds 'source evil.amph' (command 1)"},
        {"echo hi; sweep motor.omega 1,2", "holds 'echo hi' (command 1)"},
        {"set no.such 1; sweep motor.omega 1,2", "holds 'set no.such' (command 1)"},
        {"record start a.mp4; run 1; snapshot b.png; record stop", "makes a second file (command 3, 'snapshot')"},
        {"trace start a.csv; run 1; record stop", "stops what it did not start (command 3, 'record stop')"},
        {"set motor.omega 30; run 1", "makes no file"},
        {"live start; sweep motor.omega 1,2", "holds 'live start' (command 1)"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        e.msg[0] = '\0';
        const int rc = amph_rerun_check(c, bad[i].rec, &e);
        if (rc == 0 || !strstr(e.msg, bad[i].msg)) fprintf(stderr, "  case %zu: '%s'\n", i, e.msg);
        ENSURE(rc < 0 && strstr(e.msg, bad[i].msg));
    }
    amph_console_destroy(c);
}

AMPH_TEST(csv, redirected_outputs_make_one_file) {
    /* While outputs are redirected (a record replayed), every output goes
       to the one target, whatever it was called, and a second differently
       named one is refused: nothing is written under either name. */
    char dir[] = "/tmp/amph_redirect_XXXXXX";
    ENSURE(mkdtemp(dir) != NULL);
    char target[128], a[128], b[128], cmd[512];
    snprintf(target, sizeof target, "%s/target.csv", dir);
    snprintf(a, sizeof a, "%s/a.csv", dir);
    snprintf(b, sizeof b, "%s/b.csv", dir);
    FILE *out = tmpfile(), *err = tmpfile();
    ENSURE(out && err);
    amph_console *c = amph_console_create(out, err);
    ENSURE(c != NULL);
    amph_console_redirect_outputs(c, target);
    ENSURE(amph_console_redirecting(c) == 1);
    snprintf(cmd, sizeof cmd, "trace %s 0.01", a);
    ENSURE(amph_console_exec(c, cmd, "-c") == 0);
    snprintf(cmd, sizeof cmd, "trace %s 0.01", b);
    ENSURE(amph_console_exec(c, cmd, "-c") != 0);
    amph_console_destroy(c);
    fflush(err);
    rewind(err);
    char msg[1024] = "";
    size_t n = fread(msg, 1, sizeof msg - 1, err);
    msg[n] = '\0';
    fclose(out);
    fclose(err);
    struct stat st;
    ENSURE(stat(target, &st) == 0 && st.st_size > 100);
    ENSURE(stat(a, &st) != 0 && stat(b, &st) != 0);
    ENSURE(strstr(msg, "would be a second output file") != NULL);
    remove(target);
    ENSURE(rmdir(dir) == 0);
}

/* ---------------------------------------------------------------- the program */

#ifndef AMPH_BINARY
#error "AMPH_BINARY must name the amphibox program"
#endif

static char g_dir[40];

/* Runs "cd g_dir && { COMMAND; } >>log 2>&1", COMMAND being fmt with the
   program's path put in for each %s (the same path for both). */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
static int sh(const char *fmt, const char *prog) {
    char cmd[4400], inner[4000];
    snprintf(inner, sizeof inner, fmt, prog, prog);
#pragma GCC diagnostic pop
    snprintf(cmd, sizeof cmd, "cd '%s' && { %s; } >>log 2>&1", g_dir, inner);
    int rc = system(cmd);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/* The bytes of a file in g_dir (n of them), or NULL. */
static char *slurp(const char *name, size_t *n) {
    char p[128];
    snprintf(p, sizeof p, "%s/%s", g_dir, name);
    FILE *f = fopen(p, "rb");
    if (!f) return NULL;
    static char bufs[2][1 << 21];
    static int next;
    char *b = bufs[next++ % 2];
    *n = fread(b, 1, sizeof bufs[0] - 1, f);
    b[*n] = '\0';
    fclose(f);
    return b;
}

static int same_files(const char *a, const char *b) {
    size_t na, nb;
    const char *x = slurp(a, &na), *y = slurp(b, &nb);
    return x && y && na == nb && na > 0 && memcmp(x, y, na) == 0;
}

/* How many entries g_dir holds. */
static int entries(void) {
    char cmd[128];
    snprintf(cmd, sizeof cmd, "ls -A '%s' | wc -l", g_dir);
    FILE *p = popen(cmd, "r");
    int n = -1;
    if (p && fscanf(p, "%d", &n) != 1) n = -1;
    if (p) pclose(p);
    return n;
}

AMPH_TEST(rerun, every_kind_of_file_replays_to_the_same_bytes) {
    /* Each file the program makes (a trace, a trace start ... stop, a
       sweep, an optimisation, a fit, a chart as PNG and SVG, a still, a
       clip and a side-by-side still), from a console that set things first
       (the first build of the world in its record included), made again by
       --rerun from that file alone: to standard output for the CSVs, to
       --out for the rest; byte for byte the same, and nothing else
       written beside it. */
    snprintf(g_dir, sizeof g_dir, "/tmp/amph_rerun_XXXXXX");
    ENSURE(mkdtemp(g_dir) != NULL);
    ENSURE(sh("'%s' -c 'set motor.omega 30; set foot.r2 6.5mm; run 0.3; trace t.csv 0.1 rate 200; "
              "trace start u.csv; run 0.05; set motor.omega 31; run 0.05; trace stop; "
              "sweep motor.omega 20,30 settle 0.5 measure 0.5 out s.csv; "
              "optimize speed[BL/s] max over motor.omega 30 36 settle 0.5 measure 0.5 evals 3 out o.csv; "
              "fit foot.cx_fwd to s.csv settle 0.5 measure 0.5 evals 3 out f.csv; "
              "plot t.csv t front.fx out p.png; plot t.csv t front.fx out p.svg'",
              AMPH_BINARY) == 0);
    const char *csvs[] = {"t.csv", "u.csv", "s.csv", "o.csv", "f.csv"};
    for (int k = 0; k < 5; k++) {
        char cmd[256];
        snprintf(cmd, sizeof cmd, "'%%s' --rerun %s > again.csv", csvs[k]);
        ENSURE(sh(cmd, AMPH_BINARY) == 0);
        if (!same_files(csvs[k], "again.csv")) fprintf(stderr, "  %s differs made again\n", csvs[k]);
        ENSURE(same_files(csvs[k], "again.csv"));
    }
    const int before = entries();
    for (int k = 0; k < 2; k++) {
        const char *made = k ? "p.svg" : "p.png", *again = k ? "again.svg" : "again.png";
        char cmd[256];
        snprintf(cmd, sizeof cmd, "'%%s' --rerun %s --out %s", made, again);
        ENSURE(sh(cmd, AMPH_BINARY) == 0);
        ENSURE(same_files(made, again));
    }
    ENSURE(entries() == before + 2);
#if AMPH_HAS_RENDER
    ENSURE(sh("'%s' -c 'set motor.omega 40; set render.width 320; set render.height 180; caption \"a $1 `b`\"; "
              "snapshot a.png; run 0.1; record c.mp4 0.1; "
              "side d.png 0.1 \"slow: motor.omega 20\" \"fast: motor.omega 40\"; "
              "caption later; snapshot e.png'",
              AMPH_BINARY) == 0);
    ENSURE(sh("'%s' --rerun a.png --out again.png && '%s' --rerun c.mp4 --out again.mp4", AMPH_BINARY) == 0);
    ENSURE(same_files("a.png", "again.png"));
    ENSURE(same_files("c.mp4", "again.mp4"));
    ENSURE(sh("'%s' --rerun d.png --out again_d.png", AMPH_BINARY) == 0);
    ENSURE(same_files("d.png", "again_d.png"));
    size_t n;
    const char *clip = slurp("c.mp4", &n);
    size_t len;
    const char *rec = amph_prov_find(clip, n, &len);
    ENSURE(rec && strstr(rec, "caption \\\"a \\$1 \\`b\\`\\\"; run 0.1; record start c.mp4; run 0.1; record stop\""));
    /* a caption changed after the world was built is in the record where it came */
    ENSURE(sh("'%s' --rerun e.png --out again_e.png", AMPH_BINARY) == 0);
    ENSURE(same_files("e.png", "again_e.png"));
    const char *still = slurp("e.png", &n);
    rec = amph_prov_find(still, n, &len);
    ENSURE(rec && strstr(rec, "; run 0.1; run 0.1; caption later; snapshot e.png\""));
#endif
    char rm[80];
    snprintf(rm, sizeof rm, "rm -rf '%s'", g_dir);
    ENSURE(system(rm) == 0);
}

AMPH_TEST(rerun, a_crafted_record_writes_nothing) {
    /* A data file from someone else: its first line asks for a still, a
       trace and a script. --rerun refuses it whole, with the line, and
       writes nothing; a record that writes a file elsewhere writes only
       standard output. */
    snprintf(g_dir, sizeof g_dir, "/tmp/amph_rerun_XXXXXX");
    ENSURE(mkdtemp(g_dir) != NULL);
    char path[128];
    snprintf(path, sizeof path, "%s/x.csv", g_dir);
    FILE *f = fopen(path, "w");
    ENSURE(f != NULL);
    fprintf(f, "# amphibox 0.1.0; reproduce: amphibox -c \"snapshot evil.png; trace evil.csv 1; source s.amph\"\n"
               "t[s]\n1\n");
    fclose(f);
    snprintf(path, sizeof path, "%s/y.csv", g_dir);
    f = fopen(path, "w");
    ENSURE(f != NULL);
    fprintf(f, "# amphibox 0.1.0; reproduce: amphibox -c \"trace sub/evil.csv 0.01\"\nt[s]\n1\n");
    fclose(f);
    ENSURE(sh("'%s' --rerun x.csv > out.txt", AMPH_BINARY) == 2);
    ENSURE(sh("'%s' --rerun y.csv > out.csv", AMPH_BINARY) == 0);
    size_t n;
    const char *log = slurp("log", &n);
    ENSURE(log && strstr(log, "amphibox: --rerun: x.csv:1: its record goes on after the command that made the file "
                              "(command 2, 'trace')"));
    const char *out = slurp("out.csv", &n);
    ENSURE(out && strstr(out, "trace sub/evil.csv 0.01\"\nt[s],"));
    struct stat st;
    char p2[128];
    snprintf(p2, sizeof p2, "%s/evil.png", g_dir);
    ENSURE(stat(p2, &st) != 0);
    snprintf(p2, sizeof p2, "%s/sub", g_dir);
    ENSURE(stat(p2, &st) != 0);
    ENSURE(entries() == 5); /* x.csv, y.csv, out.txt, out.csv, log */
    char rm[80];
    snprintf(rm, sizeof rm, "rm -rf '%s'", g_dir);
    ENSURE(system(rm) == 0);
}
