// SPDX-License-Identifier: MIT
// amphibox — `--rerun FILE` (rerun.h): what a record may hold, and nothing else.
#include "rerun.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "console.h"
#include "csv.h"
#include "lexer.h"

/* What each command may be in a record. */
enum { SETTING, RUN, MAKES, STARTS, STOPS };

/* The command a record's words are, or -1 when a record never holds it. */
static int role_of(amph_console *c, int argc, char **argv) {
    const char *w = argv[0];
    if (!strcmp(w, "set")) return argc == 3 && amph_console_param_find(c, argv[1]) ? SETTING : -1;
    if (!strcmp(w, "caption")) return SETTING;
    if (!strcmp(w, "run")) return argc == 2 ? RUN : -1;
    if (!strcmp(w, "trace") || !strcmp(w, "record")) {
        if (argc >= 2 && !strcmp(argv[1], "start")) return STARTS;
        if (argc == 2 && !strcmp(argv[1], "stop")) return STOPS;
        return MAKES;
    }
    static const char *const makers[] = {"sweep", "snapshot", "plot", "optimize", "fit", "side"};
    for (size_t i = 0; i < sizeof makers / sizeof makers[0]; i++)
        if (!strcmp(w, makers[i])) return MAKES;
    return -1;
}

int amph_rerun_check(amph_console *c, const char *commands, amph_err *err) {
    amph_lexer lx;
    amph_words w = {0};
    amph_lexer_init(&lx, commands);
    int k = 0, made = 0, open = 0, rc = 0;
    char started[16] = "";
    for (;;) {
        int got = amph_lexer_next(&lx, &w, err);
        if (got < 0) {
            rc = -1;
            break;
        }
        if (got == 0) break;
        k++;
        if (made) {
            rc = amph_errf(err, "its record goes on after the command that made the file (command %d, '%s')", k,
                           w.argv[0]);
            break;
        }
        const int role = role_of(c, w.argc, w.argv);
        if (role < 0) {
            rc = amph_errf(err, "its record holds '%s%s%s' (command %d), which no record of this program holds: "
                           "a record sets, runs and makes one file",
                           w.argv[0], w.argc > 1 ? " " : "", w.argc > 1 ? w.argv[1] : "", k);
            break;
        }
        if (role == STARTS) {
            if (open) {
                rc = amph_errf(err, "its record starts a second file (command %d, '%s start')", k, w.argv[0]);
                break;
            }
            open = 1;
            snprintf(started, sizeof started, "%s", w.argv[0]);
        } else if (role == STOPS) {
            if (!open || strcmp(started, w.argv[0]) != 0) {
                rc = amph_errf(err, "its record stops what it did not start (command %d, '%s stop')", k, w.argv[0]);
                break;
            }
            made = 1;
        } else if (role == MAKES) {
            if (open) {
                rc = amph_errf(err, "its record makes a second file (command %d, '%s') while %s start is open", k,
                               w.argv[0], started);
                break;
            }
            made = 1;
        }
    }
    amph_words_free(&w);
    if (rc == 0 && !made)
        rc = amph_errf(err, "its record makes no file (no sweep, trace, snapshot, record, plot, optimize, fit or "
                            "side last)");
    return rc;
}

/* The record's text in the file's bytes: a CSV's provenance comment (its
   first line, or the last comment of a trace made by start ... stop), else
   the provenance in a PNG's, SVG's or MP4's text. Into a new string. */
static char *record_line(const char *path, const char *bytes, size_t n, int *line, amph_err *err) {
    const size_t pl = strlen(path);
    if (pl > 4 && !strcasecmp(path + pl - 4, ".csv")) {
        amph_csv csv;
        if (amph_csv_parse(bytes, n, path, &csv, err) != 0) return NULL;
        char *r = csv.provenance ? strdup(csv.provenance) : NULL;
        *line = csv.prov_line;
        amph_csv_free(&csv);
        if (!r) amph_errf(err, "%s: no '# %s...' provenance line", path, AMPH_PROV_PREFIX);
        return r;
    }
    size_t len;
    const char *p = amph_prov_find(bytes, n, &len);
    if (!p) {
        amph_errf(err, "%s: no '%s...' provenance in it", path, AMPH_PROV_PREFIX);
        return NULL;
    }
    *line = 0;
    return strndup(p, len);
}

char *amph_rerun_commands(amph_console *c, const char *path, amph_err *err) {
    size_t n;
    char *bytes = amph_read_file(path, &n, err);
    if (!bytes) return NULL;
    int line = 0;
    char *rec = record_line(path, bytes, n, &line, err);
    free(bytes);
    if (!rec) return NULL;
    char where[4200];
    if (line > 0)
        snprintf(where, sizeof where, "%s:%d", path, line);
    else
        snprintf(where, sizeof where, "%s", path);
    amph_prov prov;
    int rc = amph_prov_parse(rec, where, &prov, err);
    free(rec);
    if (rc != 0) return NULL;
    if (!prov.commands) {
        amph_errf(err, "%s: its provenance keeps no record to run: %s", where, prov.why);
        return NULL;
    }
    char *cmd = prov.commands;
    if (amph_rerun_check(c, cmd, err) != 0) {
        char msg[sizeof err->msg];
        snprintf(msg, sizeof msg, "%s", err->msg);
        amph_errf(err, "%s: %s", where, msg);
        amph_prov_free(&prov);
        return NULL;
    }
    if (prov.shard_n > 0) {
        /* the shard of a sweep: the sweep's own option */
        char *more = malloc(strlen(cmd) + 48);
        if (!more) {
            amph_prov_free(&prov);
            amph_errf(err, "out of memory");
            return NULL;
        }
        sprintf(more, "%s shard %d/%d", cmd, prov.shard_k, prov.shard_n);
        amph_prov_free(&prov);
        return more;
    }
    return cmd; /* prov's only allocation: the caller frees it */
}
