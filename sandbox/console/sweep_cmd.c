// SPDX-License-Identifier: MIT
// amphibox — the `sweep` command: one fresh experiment per value of a
// physics parameter, on a thread pool (sweep.c), its CSV to a file or to the
// console's output.
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "console.h"
#include "csv.h"
#include "lexer.h"
#include "file_sink.h"
#include "sweep.h"
#include "amph_units.h"

/* ---------------------------------------------------------------- sweep */

typedef struct progress_ctx {
    FILE *to;
    int tty;            ///< 1: one line rewritten in place
    double wall0, last, every;
    amph_console *c;    ///< asked to confirm a long sweep (amph_console_confirm)
} progress_ctx;

/* Points done, the rate, and about how long is left. */
static void show_progress(void *ctx, size_t done, size_t n) {
    progress_ctx *pc = ctx;
    double now = amph_clock_seconds();
    if (done < n && now - pc->last < pc->every) return;
    pc->last = now;
    double wall = now - pc->wall0, left = done > 0 ? wall * (double)(n - done) / (double)done : NAN;
    char eta[32];
    if (isfinite(left))
        snprintf(eta, sizeof eta, "about %.0f s left", ceil(left));
    else
        snprintf(eta, sizeof eta, "time left not known yet");
    fprintf(pc->to, "%ssweep: %zu/%zu points, %.1f s, %s%s", pc->tty ? "\r" : "", done, n, wall,
            done == n ? "done" : eta, pc->tty ? (done == n ? "\033[K\n" : "\033[K") : "\n");
    fflush(pc->to);
}

/// Parses a sweep time option (settle, measure).
static int parse_time(const char *opt, const char *text, double *s, amph_err *err) {
    return amph_value_parse(text, opt, "s", s, err);
}

static int show_estimate(void *ctx, double first_s, size_t n, int threads) {
    progress_ctx *pc = ctx;
    double est = first_s * (double)(n - 1) / (double)threads;
    fprintf(pc->to, "%ssweep: %zu points; the first took %.2f s, so about %.2g s more on %d thread%s%s",
            pc->tty ? "\r" : "", n, first_s, est, threads, threads == 1 ? "" : "s", pc->tty ? "\033[K\n" : "\n");
    fflush(pc->to);
    /* at the prompt, a sweep of more than a minute asks first (scripts do not) */
    if (est > AMPH_SWEEP_ASK_S) {
        char q[128];
        snprintf(q, sizeof q, "sweep: about %.0f s more; go on?", est);
        if (!amph_console_confirm(pc->c, q)) return 1;
    }
    return 0;
}

static int is_option(const char *w) {
    return !strcmp(w, "settle") || !strcmp(w, "measure") || !strcmp(w, "out") || !strcmp(w, "threads") ||
           !strcmp(w, "shard") || !strcmp(w, "with") || !strcmp(w, "continue");
}

/* The parameter a sweep names, or an error that says what it is instead. */
static const amph_param *swept_param(amph_console *c, const char *name, amph_err *err) {
    const amph_param *p = amph_param_find(name);
    if (p) return p;
    if (amph_console_param_find(c, name))
        amph_errf(err, "%s is a view setting, not a physics parameter: sweeping it would change no result", name);
    else if (amph_console_suggest(c, name, AMPH_SUGGEST_PARAMS))
        amph_errf(err, "unknown parameter '%s' (did you mean '%s'?)", name,
                  amph_console_suggest(c, name, AMPH_SUGGEST_PARAMS));
    else
        amph_errf(err, "unknown parameter '%s' (list shows them all)", name);
    return NULL;
}

/* One axis from argv[*i]: NAME FROM TO STEP, or NAME V1,V2,... (its
   outlines, on a shape row, into def) */
static int parse_axis(amph_console *c, amph_sweep_def *def, int argc, char **argv, int *i, amph_sweep_axis *ax,
                      amph_err *err) {
    memset(ax, 0, sizeof *ax);
    if (!(ax->param = swept_param(c, argv[*i], err))) return -1;
    if (*i + 1 >= argc) return amph_errf(err, "%s needs FROM TO STEP or a list V1,V2,...", argv[*i]);
    const char *first = argv[*i + 1];
    int is_list = strchr(first, ',') != NULL || *i + 2 >= argc || is_option(argv[*i + 2]) ||
                  amph_param_find(argv[*i + 2]) != NULL;
    if (is_list) {
        (*i)++;
        return amph_sweep_parse_list(c, def, ax, argc, argv, i, err);
    }
    if (*i + 3 >= argc) return amph_errf(err, "%s needs FROM TO STEP or a list V1,V2,...", ax->param->name);
    if (amph_param_parse(ax->param, argv[*i + 1], &ax->from, err) != 0) return -1;
    if (amph_param_parse(ax->param, argv[*i + 2], &ax->to, err) != 0) return -1;
    int numeric = ax->param->kind == AMPH_REAL || ax->param->kind == AMPH_INT;
    if (amph_value_parse(argv[*i + 3], "STEP", numeric ? ax->param->unit : "-", &ax->step, err) != 0) return -1;
    *i += 4;
    return 0;
}

/* The words of a `sweep` command (argv[0] "sweep") into *def, its `out`
   into *out_path (NULL without one). 0 or negative. */
static int parse_sweep(amph_console *c, int argc, char **argv, amph_sweep_def *def, const char **out_path,
                       amph_err *err) {
    *def = amph_sweep_default_def();
    int i = 1;
    while (i < argc && !is_option(argv[i])) {
        /* after the first axis, a word that names no parameter is a
           mistyped option, not a mistyped parameter */
        if (def->naxes > 0 && !amph_param_find(argv[i]) && !amph_console_param_find(c, argv[i])) break;
        if (def->naxes == AMPH_SWEEP_MAX_AXES)
            return amph_errf(err, "a sweep varies %d parameters at most", AMPH_SWEEP_MAX_AXES);
        if (parse_axis(c, def, argc, argv, &i, &def->axis[def->naxes], err) != 0) return -1;
        def->naxes++;
    }
    if (def->naxes == 0) return amph_errf(err, "no parameter to sweep");
    *out_path = NULL;
    for (; i < argc; i += 2) {
        const char *opt = argv[i];
        if (!is_option(opt))
            return amph_errf(err, "unknown option '%s' (settle S, measure S, out FILE.csv, threads N, shard K/N, "
                                  "with METRIC, continue)", opt);
        if (!strcmp(opt, "continue")) { /* a word alone */
            def->carry = 1;
            i--;
            continue;
        }
        if (i + 1 >= argc) return amph_errf(err, "option '%s' needs a value", opt);
        const char *val = argv[i + 1];
        if (!strcmp(opt, "settle")) {
            if (parse_time(opt, val, &def->settle, err)) return -1;
        } else if (!strcmp(opt, "measure")) {
            if (parse_time(opt, val, &def->measure, err)) return -1;
        } else if (!strcmp(opt, "out")) {
            *out_path = val;
        } else if (!strcmp(opt, "with")) {
            if (amph_sweep_parse_with(val, &def->with, err) != 0) return -1;
        } else if (!strcmp(opt, "shard")) {
            char tail;
            if (sscanf(val, "%d/%d%c", &def->shard_k, &def->shard_n, &tail) != 2 || def->shard_n < 1 ||
                def->shard_k < 1 || def->shard_k > def->shard_n)
                return amph_errf(err, "shard: '%s' is not K/N with 1 <= K <= N", val);
        } else {
            double t;
            if (amph_value_parse(val, "threads", "-", &t, err)) return -1;
            if (!(t >= 1 && t <= 256) || t != floor(t))
                return amph_errf(err, "threads: %s is not a whole number in [1, 256]", val);
            def->threads = (int)t;
        }
    }
    if (!(def->settle >= 0.0)) return amph_errf(err, "settle must be a time >= 0, got %g s", def->settle);
    if (!(def->measure > 0.0)) return amph_errf(err, "measure must be a time > 0, got %g s", def->measure);
    return 0;
}

static int cmd_sweep(amph_console *c, int argc, char **argv, amph_err *err) {
    static _Thread_local amph_sweep_def def; /* large (its outlines): not on the stack */
    const char *out_path = NULL;
    if (parse_sweep(c, argc, argv, &def, &out_path, err) != 0) return -1;
    amph_sweep_axis axes[AMPH_SWEEP_MAX_AXES];
    size_t n;
    if (amph_sweep_axes(&def, axes, &n, err) < 0) return -1;
    char cost[96];
    snprintf(cost, sizeof cost, "%zu points of %g s", n, def.settle + def.measure);
    if (amph_console_check_sim(c, (double)n * (def.settle + def.measure), cost, err) != 0) return -1;

    /* no out: the console's data stream, unless outputs are redirected (a
       record replayed), where it is the sweep's one output */
    if (!out_path && amph_console_redirecting(c)) out_path = "-";
    char where[4096];
    if (out_path && amph_console_output_path(c, out_path, where, sizeof where, err) != 0) return -1;
    if (out_path) out_path = where;
    if (out_path && !strcmp(out_path, "-")) out_path = NULL; /* out -: standard output, as without out */
    if (out_path && amph_output_check_extension(out_path, ".csv", "a sweep is written as CSV", err) != 0) return -1;
    char prov[8192];
    if (amph_sweep_provenance(amph_console_spec(c), &def, prov, sizeof prov) != 0)
        return amph_errf(err, "the sweep is too long to record how to make it again");
    /* Open the output first, so that a bad path fails before the work. */
    amph_sink sink;
    if (out_path && amph_file_sink_open(&sink, out_path, err) != 0) return -1;

    double every;
    int mode = amph_console_progress(c, &every);
    progress_ctx pc = {amph_console_errout(c), mode == AMPH_PROGRESS_TTY, amph_clock_seconds(), 0.0,
                       mode == AMPH_PROGRESS_TTY ? 0.2 : every, c};
    if (mode != AMPH_PROGRESS_OFF) {
        def.progress = show_progress;
        def.progress_ctx = &pc;
    }
    /* cost before work: where someone watches (a terminal, or --progress),
       or someone may be asked */
    if (mode != AMPH_PROGRESS_OFF || amph_console_can_confirm(c)) {
        def.estimate = show_estimate;
        def.estimate_ctx = &pc;
    }
    def.cancel = amph_console_stop_flag(c);
    amph_sweep_result res;
    if (amph_sweep_run(amph_console_spec(c), &def, &res, err) != 0) {
        if (out_path) sink.finish(sink.ctx, 0, NULL);
        return -1;
    }
    int rc = 0;
    if (out_path) {
        if (amph_sweep_write_csv(&res, prov, &sink) != 0) {
            const char *why = sink.why ? sink.why(sink.ctx) : NULL;
            rc = amph_errf(err, "cannot write '%s': %s", out_path, why ? why : "write failed");
            sink.finish(sink.ctx, 0, NULL);
        } else if (sink.finish(sink.ctx, 1, err) != 0) {
            rc = -1;
        } else {
            fprintf(amph_console_out(c), "sweep: wrote %s (%zu point%s, %.1f s wall)\n", out_path, res.n,
                    res.n == 1 ? "" : "s", res.wall_s);
        }
    } else {
        /* every byte checked: a failed write or flush is an error, not a short CSV */
        amph_sink out = amph_stdio_sink(amph_console_data_out(c));
        errno = 0;
        if (amph_sweep_write_csv(&res, prov, &out) != 0)
            rc = amph_errf(err, "cannot write standard output: %s", strerror(errno ? errno : EIO));
        else if (out.finish(out.ctx, 1, err) != 0)
            rc = -1;
    }
    if (rc == 0 && res.nfailed > 0) {
        /* every row is there; the exit status says that some failed */
        char what[320];
        amph_sweep_describe_point(&res, res.first_failed, what, sizeof what);
        rc = amph_errf(err, "%zu of %zu points failed (status column; the first: %s: %s)", res.nfailed, res.n, what,
                       res.why[res.first_failed]);
    }
    amph_sweep_result_free(&res);
    return rc;
}

/* ---------------------------------------------------------------- merge */

/* A shard read back: its CSV, its provenance (the sweep's record and K/N). */
typedef struct shard_file {
    amph_csv csv;
    amph_prov prov;
    char where[4200]; /* "FILE:LINE" of its provenance */
} shard_file;

static void shard_free(shard_file *f) {
    amph_csv_free(&f->csv);
    amph_prov_free(&f->prov);
}

static int shard_read(shard_file *f, const char *path, amph_err *err) {
    memset(f, 0, sizeof *f);
    if (amph_csv_read(path, &f->csv, err) != 0) return -1;
    if (!f->csv.provenance || f->csv.prov_line != 1)
        return amph_errf(err, "%s: not a sweep's CSV (its first line is no '# %s...' provenance line)", path,
                         AMPH_PROV_PREFIX);
    snprintf(f->where, sizeof f->where, "%s:%d", path, f->csv.prov_line);
    if (amph_prov_parse(f->csv.provenance, f->where, &f->prov, err) != 0) return -1;
    if (!f->prov.commands) return amph_errf(err, "%s: its provenance keeps no record: %s", f->where, f->prov.why);
    if (f->prov.shard_n == 0) return amph_errf(err, "%s: not a shard (its provenance has no '; shard K/N')", f->where);
    return 0;
}

/* The sweep a record ends with, parsed as the sweep command parses it. */
static int record_sweep(amph_console *c, const shard_file *f, amph_sweep_def *def, amph_err *err) {
    amph_lexer lx;
    amph_words w = {0};
    amph_lexer_init(&lx, f->prov.commands);
    int got, rc = 0;
    char *text = NULL;
    while ((got = amph_lexer_next(&lx, &w, err)) == 1) {
        /* keep the last command, as console text */
        free(text);
        size_t need = 1;
        for (int k = 0; k < w.argc; k++) need += strlen(w.argv[k]) * 2 + 3;
        text = malloc(need);
        if (!text || amph_console_words_text(w.argc, w.argv, text, need) != 0) {
            rc = amph_errf(err, "out of memory");
            break;
        }
    }
    amph_words_free(&w);
    if (rc == 0 && got < 0) rc = -1;
    if (rc == 0 && !text) rc = amph_errf(err, "%s: its record holds no command", f->where);
    if (rc == 0) {
        amph_lexer_init(&lx, text);
        amph_words sw = {0};
        if (amph_lexer_next(&lx, &sw, err) != 1) {
            rc = -1;
        } else if (strcmp(sw.argv[0], "sweep") != 0) {
            rc = amph_errf(err, "%s: its record ends with '%s', not a sweep", f->where, sw.argv[0]);
        } else {
            const char *out = NULL;
            amph_err e;
            if (parse_sweep(c, sw.argc, sw.argv, def, &out, &e) != 0)
                rc = amph_errf(err, "%s: its sweep: %s", f->where, e.msg);
        }
        amph_words_free(&sw);
    }
    free(text);
    return rc;
}

/* Each cell of row r of a shard as the sweep writes it: the keys those of
   point g, every metric a number (or nan), the status a status word. */
static int check_row(const shard_file *f, const amph_sweep_def *def, int naxes, size_t r, size_t g, amph_err *err) {
    const amph_csv *csv = &f->csv;
    char keys[AMPH_SWEEP_MAX_AXES * (2 * AMPH_FOOT_FILE_MAX + 3) + 1];
    if (amph_sweep_csv_keys(def, g, keys, sizeof keys) != 0) return amph_errf(err, "%s: out of memory", csv->path);
    /* the expected keys, cut as the reader cuts a row */
    amph_csv want;
    char line[sizeof keys + 64];
    size_t at = 0;
    for (int a = 0; a <= naxes; a++) at += (size_t)snprintf(line + at, sizeof line - at, "%sk%d", a ? "," : "", a);
    snprintf(line + at, sizeof line - at, "\n%sx\n", keys);
    int rc = amph_csv_parse(line, strlen(line), csv->path, &want, err);
    if (rc != 0) return -1;
    for (int a = 0; a < naxes && rc == 0; a++) {
        const char *have = amph_csv_cell(csv, r, a), *is = amph_csv_cell(&want, 0, a);
        if (strcmp(have, is) != 0)
            rc = amph_errf(err, "%s:%d: %s is %.40s where point %zu of the sweep has %.40s (a row missing, moved or "
                                "from another sweep)",
                           csv->path, csv->line[r], csv->names[a], have, g + 1, is);
    }
    amph_csv_free(&want);
    for (int k = naxes; k < csv->ncols - 1 && rc == 0; k++) {
        double v;
        rc = amph_csv_number(csv, r, k, &v, err);
    }
    if (rc == 0) {
        const char *st = amph_csv_cell(csv, r, csv->ncols - 1);
        int known = 0;
        for (int k = AMPH_POINT_OK; k <= AMPH_POINT_FAILED && !known; k++) known = !strcmp(st, amph_point_status_name(k));
        if (!known) rc = amph_errf(err, "%s:%d: status '%.40s' is no point's status", csv->path, csv->line[r], st);
    }
    return rc;
}

/* Appends a row's cells as the sweep wrote them: keys as the writer writes
   them, the other cells as read. */
static int put_row(const amph_sink *out, const amph_sweep_def *def, const amph_csv *csv, int naxes, size_t r,
                   size_t g) {
    char keys[AMPH_SWEEP_MAX_AXES * (2 * AMPH_FOOT_FILE_MAX + 3) + 1];
    if (amph_sweep_csv_keys(def, g, keys, sizeof keys) != 0 || out->write(out->ctx, keys, strlen(keys)) != 0)
        return -1;
    for (int k = naxes; k < csv->ncols; k++) {
        const char *cell = amph_csv_cell(csv, r, k);
        if (out->write(out->ctx, cell, strlen(cell)) != 0 ||
            out->write(out->ctx, k + 1 < csv->ncols ? "," : "\n", 1) != 0)
            return -1;
    }
    return 0;
}

static int cmd_merge(amph_console *c, int argc, char **argv, amph_err *err) {
    char where[4096];
    if (amph_console_output_path(c, argv[1], where, sizeof where, err) != 0) return -1;
    const char *out_path = where;
    const int ns = argc - 2;
    if (amph_output_check_extension(out_path, ".csv", "a sweep is written as CSV", err) != 0) return -1;
    shard_file *sh = calloc((size_t)ns, sizeof *sh);
    static _Thread_local amph_sweep_def def;
    if (!sh) return amph_errf(err, "out of memory");
    int rc = 0, N = 0;
    for (int i = 0; i < ns && rc == 0; i++) {
        rc = shard_read(&sh[i], argv[2 + i], err);
        if (rc != 0) break;
        if (i == 0) N = sh[i].prov.shard_n;
        int same = sh[i].prov.shard_n == N && !strcmp(sh[i].prov.commands, sh[0].prov.commands) &&
                   !strcmp(sh[i].prov.version, sh[0].prov.version) && sh[i].csv.ncols == sh[0].csv.ncols;
        for (int k = 0; k < sh[i].csv.ncols && same; k++) same = !strcmp(sh[i].csv.names[k], sh[0].csv.names[k]);
        if (!same)
            rc = amph_errf(err, "'%s' is a shard of another sweep than '%s' (their provenance or header differ)",
                           argv[2 + i], argv[2]);
        for (int j = 0; j < i && rc == 0; j++)
            if (sh[j].prov.shard_k == sh[i].prov.shard_k)
                rc = amph_errf(err, "'%s' and '%s' are both shard %d/%d", argv[2 + j], argv[2 + i], sh[i].prov.shard_k, N);
    }
    if (rc == 0 && ns != N) {
        char missing[256] = "";
        size_t len = 0;
        for (int k = 1; k <= N && len + 16 < sizeof missing; k++) {
            int have = 0;
            for (int i = 0; i < ns; i++) have |= sh[i].prov.shard_k == k;
            if (!have) len += (size_t)snprintf(missing + len, sizeof missing - len, "%s%d/%d", len ? ", " : "", k, N);
        }
        rc = amph_errf(err, "%d of %d shards given: missing %s", ns, N, missing);
    }
    /* the sweep they are shards of: its header, its points, and each row
       against the point it must hold (shard k holds the points k - 1,
       k - 1 + N, ...: point g is row g / N of shard g % N + 1) */
    shard_file *by_k[256] = {0};
    if (rc == 0 && N > 256) rc = amph_errf(err, "more than 256 shards");
    if (rc == 0) rc = record_sweep(c, &sh[0], &def, err);
    amph_sweep_axis axes[AMPH_SWEEP_MAX_AXES];
    size_t total = 0;
    int na = 0;
    if (rc == 0 && (na = amph_sweep_axes(&def, axes, &total, err)) < 0) rc = -1;
    if (rc == 0) {
        char header[4096];
        if (amph_sweep_csv_header(&def, header, sizeof header) != 0) rc = amph_errf(err, "the header is too long");
        size_t len = 0;
        char have[4096] = "";
        for (int k = 0; k < sh[0].csv.ncols && rc == 0; k++)
            len += (size_t)snprintf(have + len, sizeof have - len, "%s%s", k ? "," : "", sh[0].csv.names[k]);
        if (rc == 0 && strcmp(header, have) != 0)
            rc = amph_errf(err, "%s:%d: its header is not the one its sweep writes (%.60s...)", argv[2],
                           sh[0].csv.header_line, header);
    }
    for (int i = 0; i < ns && rc == 0; i++) by_k[sh[i].prov.shard_k - 1] = &sh[i];
    for (int k = 0; k < N && rc == 0; k++) {
        const shard_file *f = by_k[k];
        const size_t want = total > (size_t)k ? (total - (size_t)k + (size_t)N - 1) / (size_t)N : 0;
        for (size_t r = 0; r < f->csv.nrows && r < want && rc == 0; r++)
            rc = check_row(f, &def, na, r, (size_t)k + r * (size_t)N, err);
        if (rc == 0 && f->csv.nrows != want)
            rc = amph_errf(err, "%s: %zu rows where shard %d/%d of the sweep's %zu points holds %zu", f->csv.path,
                           f->csv.nrows, k + 1, N, total, want);
    }
    amph_sink sink;
    if (rc == 0 && amph_file_sink_open(&sink, out_path, err) != 0) rc = -1;
    if (rc == 0) {
        char prov[16384];
        amph_prov_writer w;
        amph_prov_begin_version(&w, prov, sizeof prov, sh[0].prov.version);
        amph_prov_commands(&w, sh[0].prov.commands, strlen(sh[0].prov.commands));
        char header[4096];
        int bad = amph_prov_end(&w, 0, 0) != 0 || amph_sweep_csv_header(&def, header, sizeof header) != 0 ||
                  sink.write(sink.ctx, "# ", 2) || sink.write(sink.ctx, prov, strlen(prov)) ||
                  sink.write(sink.ctx, "\n", 1) || sink.write(sink.ctx, header, strlen(header)) ||
                  sink.write(sink.ctx, "\n", 1);
        for (size_t g = 0; g < total && !bad; g++)
            bad = put_row(&sink, &def, &by_k[g % (size_t)N]->csv, na, g / (size_t)N, g) != 0;
        if (bad) {
            const char *why = sink.why ? sink.why(sink.ctx) : NULL;
            sink.finish(sink.ctx, 0, NULL);
            rc = amph_errf(err, "cannot write '%s': %s", out_path, why ? why : "write failed");
        } else if (sink.finish(sink.ctx, 1, err) != 0) {
            rc = -1;
        } else {
            fprintf(amph_console_out(c), "merge: wrote %s (%zu points from %d shards)\n", out_path, total, N);
        }
    }
    for (int i = 0; i < ns; i++) shard_free(&sh[i]);
    free(sh);
    return rc;
}

static const amph_command k_sweep_commands[] = {
    {"sweep", "NAME FROM TO STEP|NAME V1,V2,... [NAME ...] [settle S] [measure S] [out FILE.csv] [threads N] [shard K/N] [with METRIC] [continue]",
     "one fresh experiment per value (a grid over several NAMEs), in parallel, or with continue one world carried from "
     "point to point in order; a CSV to FILE or stdout", 2, 43,
     AMPH_ARG_PARAM, cmd_sweep, AMPH_CMD_PAGE | AMPH_CMD_WRITES | AMPH_CMD_LONG | AMPH_CMD_ASKS},
    {"merge", "OUT.csv SHARD.csv...", "recombine the shards of one sweep (sweep ... shard K/N) into its whole CSV", 2,
     257, AMPH_ARG_FILE, cmd_merge, AMPH_CMD_PAGE | AMPH_CMD_READS | AMPH_CMD_WRITES},
};

int amph_sweep_register(amph_console *c, amph_err *err) {
    return amph_console_add_commands(c, k_sweep_commands, sizeof k_sweep_commands / sizeof k_sweep_commands[0], err);
}
