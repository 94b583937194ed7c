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
#include "file_sink.h"
#include "sweep.h"
#include "units.h"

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
           !strcmp(w, "shard");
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

/* One axis from argv[*i]: NAME FROM TO STEP, or NAME V1,V2,... */
static int parse_axis(amph_console *c, int argc, char **argv, int *i, amph_sweep_axis *ax, amph_err *err) {
    memset(ax, 0, sizeof *ax);
    if (!(ax->param = swept_param(c, argv[*i], err))) return -1;
    if (*i + 1 >= argc) return amph_errf(err, "%s needs FROM TO STEP or a list V1,V2,...", argv[*i]);
    const char *first = argv[*i + 1];
    int is_list = strchr(first, ',') != NULL || *i + 2 >= argc || is_option(argv[*i + 2]) ||
                  amph_param_find(argv[*i + 2]) != NULL;
    if (is_list) {
        char buf[4096];
        snprintf(buf, sizeof buf, "%s", first);
        for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
            if (ax->nlist == AMPH_SWEEP_MAX_LIST) return amph_errf(err, "a list holds %d values at most", AMPH_SWEEP_MAX_LIST);
            if (amph_console_parse_value(ax->param, tok, &ax->list[ax->nlist], err) != 0) return -1;
            ax->nlist++;
        }
        if (ax->nlist == 0) return amph_errf(err, "%s: an empty list", ax->param->name);
        *i += 2;
        return 0;
    }
    if (*i + 3 >= argc) return amph_errf(err, "%s needs FROM TO STEP or a list V1,V2,...", ax->param->name);
    if (amph_console_parse_value(ax->param, argv[*i + 1], &ax->from, err) != 0) return -1;
    if (amph_console_parse_value(ax->param, argv[*i + 2], &ax->to, err) != 0) return -1;
    int numeric = ax->param->kind == AMPH_REAL || ax->param->kind == AMPH_INT;
    if (amph_value_parse(argv[*i + 3], "STEP", numeric ? ax->param->unit : "-", &ax->step, err) != 0) return -1;
    *i += 4;
    return 0;
}

static int cmd_sweep(amph_console *c, int argc, char **argv, amph_err *err) {
    amph_sweep_def def = amph_sweep_default_def();
    int i = 1;
    while (i < argc && !is_option(argv[i])) {
        /* after the first axis, a word that names no parameter is a
           mistyped option, not a mistyped parameter */
        if (def.naxes > 0 && !amph_param_find(argv[i]) && !amph_console_param_find(c, argv[i])) break;
        if (def.naxes == AMPH_SWEEP_MAX_AXES)
            return amph_errf(err, "a sweep varies %d parameters at most", AMPH_SWEEP_MAX_AXES);
        if (parse_axis(c, argc, argv, &i, &def.axis[def.naxes], err) != 0) return -1;
        def.naxes++;
    }
    if (def.naxes == 0) return amph_errf(err, "no parameter to sweep");
    const char *out_path = NULL;
    for (; i < argc; i += 2) {
        const char *opt = argv[i];
        if (!is_option(opt))
            return amph_errf(err, "unknown option '%s' (settle S, measure S, out FILE.csv, threads N, shard K/N)", opt);
        if (i + 1 >= argc) return amph_errf(err, "option '%s' needs a value", opt);
        const char *val = argv[i + 1];
        if (!strcmp(opt, "settle")) {
            if (parse_time(opt, val, &def.settle, err)) return -1;
        } else if (!strcmp(opt, "measure")) {
            if (parse_time(opt, val, &def.measure, err)) return -1;
        } else if (!strcmp(opt, "out")) {
            out_path = val;
        } else if (!strcmp(opt, "shard")) {
            char tail;
            if (sscanf(val, "%d/%d%c", &def.shard_k, &def.shard_n, &tail) != 2 || def.shard_n < 1 ||
                def.shard_k < 1 || def.shard_k > def.shard_n)
                return amph_errf(err, "shard: '%s' is not K/N with 1 <= K <= N", val);
        } else {
            double t;
            if (amph_value_parse(val, "threads", "-", &t, err)) return -1;
            if (!(t >= 1 && t <= 256) || t != floor(t))
                return amph_errf(err, "threads: %s is not a whole number in [1, 256]", val);
            def.threads = (int)t;
        }
    }
    if (!(def.settle >= 0.0)) return amph_errf(err, "settle must be a time >= 0, got %g s", def.settle);
    if (!(def.measure > 0.0)) return amph_errf(err, "measure must be a time > 0, got %g s", def.measure);
    amph_sweep_axis axes[AMPH_SWEEP_MAX_AXES];
    size_t n;
    if (amph_sweep_axes(&def, axes, &n, err) < 0) return -1;
    double sim_s = (double)n * (def.settle + def.measure);
    double limit = amph_console_max_sim_seconds(c);
    if (sim_s > limit)
        return amph_errf(err, "%zu points of %g s are %g s of simulation, more than this console's limit of %g s",
                         n, def.settle + def.measure, sim_s, limit);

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
    def.cancel = amph_console_interrupt_flag(c);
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

/* A shard's CSV in memory: its provenance (without "; shard K/N"), K and N,
   its header and its rows. */
typedef struct shard_file {
    char *text;
    const char *path;
    char *prov;   /* the first line without "# " and the shard suffix */
    int k, n;
    char *header; /* the second line */
    char **rows;
    size_t nrows;
} shard_file;

static void shard_free(shard_file *f) {
    free(f->text);
    free(f->rows);
}

static int shard_read(shard_file *f, const char *path, amph_err *err) {
    memset(f, 0, sizeof *f);
    f->path = path;
    FILE *in = fopen(path, "rb");
    if (!in) return amph_errf(err, "cannot read '%s': %s", path, strerror(errno));
    size_t cap = 1 << 16, len = 0;
    f->text = malloc(cap + 1);
    for (size_t got; f->text && (got = fread(f->text + len, 1, cap - len, in)) > 0;) {
        len += got;
        if (len == cap) {
            char *p = cap < (1u << 30) ? realloc(f->text, 2 * cap + 1) : NULL;
            if (!p) {
                free(f->text);
                f->text = NULL;
                break;
            }
            f->text = p;
            cap *= 2;
        }
    }
    fclose(in);
    if (!f->text) return amph_errf(err, "'%s': out of memory (or larger than 1 GiB)", path);
    f->text[len] = '\0';
    char *line = f->text, *nl = strchr(line, '\n');
    const char *suffix = nl ? NULL : NULL;
    (void)suffix;
    if (strncmp(line, "# amphibox ", 11) != 0 || !nl)
        return amph_errf(err, "'%s': not a sweep's CSV (no '# amphibox' provenance line)", path);
    *nl = '\0';
    char *sh = strstr(line, "; shard ");
    char tail;
    if (!sh || sscanf(sh, "; shard %d/%d%c", &f->k, &f->n, &tail) != 2)
        return amph_errf(err, "'%s': not a shard (its provenance has no '; shard K/N')", path);
    *sh = '\0';
    f->prov = line + 2;
    f->header = nl + 1;
    char *p = strchr(f->header, '\n');
    if (!p) return amph_errf(err, "'%s': no header line", path);
    *p++ = '\0';
    size_t rcap = 1024;
    f->rows = malloc(rcap * sizeof *f->rows);
    while (f->rows && *p) {
        if (f->nrows == rcap) {
            char **q = realloc(f->rows, 2 * rcap * sizeof *q);
            if (!q) break;
            f->rows = q;
            rcap *= 2;
        }
        f->rows[f->nrows++] = p;
        char *e = strchr(p, '\n');
        if (!e) return amph_errf(err, "'%s': its last line is cut short", path);
        *e = '\0';
        p = e + 1;
    }
    if (!f->rows) return amph_errf(err, "'%s': out of memory", path);
    return 0;
}

static int cmd_merge(amph_console *c, int argc, char **argv, amph_err *err) {
    char where[4096];
    if (amph_console_output_path(c, argv[1], where, sizeof where, err) != 0) return -1;
    const char *out_path = where;
    const int ns = argc - 2;
    if (amph_output_check_extension(out_path, ".csv", "a sweep is written as CSV", err) != 0) return -1;
    shard_file *sh = calloc((size_t)ns, sizeof *sh);
    if (!sh) return amph_errf(err, "out of memory");
    int rc = 0, N = 0;
    for (int i = 0; i < ns && rc == 0; i++) {
        rc = shard_read(&sh[i], argv[2 + i], err);
        if (rc != 0) break;
        if (i == 0) N = sh[i].n;
        if (sh[i].n != N || strcmp(sh[i].prov, sh[0].prov) || strcmp(sh[i].header, sh[0].header))
            rc = amph_errf(err, "'%s' is a shard of another sweep than '%s' (their provenance or header differ)",
                           sh[i].path, sh[0].path);
        for (int j = 0; j < i && rc == 0; j++)
            if (sh[j].k == sh[i].k) rc = amph_errf(err, "'%s' and '%s' are both shard %d/%d", sh[j].path, sh[i].path, sh[i].k, N);
    }
    if (rc == 0 && ns != N) {
        char missing[256] = "";
        size_t len = 0;
        for (int k = 1; k <= N && len + 16 < sizeof missing; k++) {
            int have = 0;
            for (int i = 0; i < ns; i++) have |= sh[i].k == k;
            if (!have) len += (size_t)snprintf(missing + len, sizeof missing - len, "%s%d/%d", len ? ", " : "", k, N);
        }
        rc = amph_errf(err, "%d of %d shards given: missing %s", ns, N, missing);
    }
    /* shard k holds the points k - 1, k - 1 + N, ...: point g is row g / N
       of shard g % N + 1 */
    size_t total = 0;
    shard_file *by_k[256] = {0};
    if (rc == 0 && N > 256) rc = amph_errf(err, "more than 256 shards");
    if (rc == 0) {
        for (int i = 0; i < ns; i++) by_k[sh[i].k - 1] = &sh[i], total += sh[i].nrows;
        for (int k = 0; k < N && rc == 0; k++) {
            size_t want = total > (size_t)k ? (total - (size_t)k + (size_t)N - 1) / (size_t)N : 0;
            if (by_k[k]->nrows != want)
                rc = amph_errf(err, "'%s' (shard %d/%d) has %zu rows where %zu points make %zu", by_k[k]->path, k + 1, N,
                               by_k[k]->nrows, total, want);
        }
    }
    amph_sink sink;
    if (rc == 0 && amph_file_sink_open(&sink, out_path, err) != 0) rc = -1;
    if (rc == 0) {
        int bad = sink.write(sink.ctx, "# ", 2) || sink.write(sink.ctx, sh[0].prov, strlen(sh[0].prov)) ||
                  sink.write(sink.ctx, "\n", 1) || sink.write(sink.ctx, sh[0].header, strlen(sh[0].header)) ||
                  sink.write(sink.ctx, "\n", 1);
        for (size_t g = 0; g < total && !bad; g++) {
            const char *row = by_k[g % (size_t)N]->rows[g / (size_t)N];
            bad = sink.write(sink.ctx, row, strlen(row)) || sink.write(sink.ctx, "\n", 1);
        }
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
    {"sweep", "NAME FROM TO STEP|NAME V1,V2,... [NAME ...] [settle S] [measure S] [out FILE.csv] [threads N] [shard K/N]",
     "one fresh experiment per value (a grid over several NAMEs), in parallel; a CSV to FILE or stdout", 2, 40,
     AMPH_ARG_PARAM, cmd_sweep},
    {"merge", "OUT.csv SHARD.csv...", "recombine the shards of one sweep (sweep ... shard K/N) into its whole CSV", 2,
     257, AMPH_ARG_FILE, cmd_merge},
};

int amph_sweep_register(amph_console *c, amph_err *err) {
    return amph_console_add_commands(c, k_sweep_commands, sizeof k_sweep_commands / sizeof k_sweep_commands[0], err);
}
