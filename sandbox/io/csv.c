// SPDX-License-Identifier: MIT
// amphibox — CSV files and provenance lines (csv.h): one grammar, written
// and read here.
#include "csv.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "file_sink.h"

#include "amph_export.h"

/* ---------------------------------------------------------------- provenance */

static void put(amph_prov_writer *w, const char *s, size_t n) {
    if (!w->ok) return;
    if (w->len + n + 1 > w->cap) {
        w->ok = 0;
        return;
    }
    memcpy(w->buf + w->len, s, n);
    w->len += n;
    w->buf[w->len] = '\0';
}

void amph_prov_begin_version(amph_prov_writer *w, char *buf, size_t cap, const char *version) {
    w->buf = buf;
    w->cap = cap;
    w->len = 0;
    w->ok = cap > 0;
    if (cap) buf[0] = '\0';
    amph_prov_raw(w, AMPH_PROV_PREFIX);
    amph_prov_raw(w, version);
    amph_prov_raw(w, AMPH_PROV_REPRODUCE);
}

void amph_prov_begin(amph_prov_writer *w, char *buf, size_t cap) { amph_prov_begin_version(w, buf, cap, amph_version()); }

/* The characters a shell's double quotes give a meaning to. */
static int shell_special(char ch) { return ch == '"' || ch == '\\' || ch == '$' || ch == '`'; }

void amph_prov_commands(amph_prov_writer *w, const char *text, size_t n) {
    for (size_t i = 0; i < n; i++) {
        if (shell_special(text[i])) put(w, "\\", 1);
        put(w, text + i, 1);
    }
}

void amph_prov_raw(amph_prov_writer *w, const char *text) { put(w, text, strlen(text)); }

int amph_prov_end(amph_prov_writer *w, int shard_k, int shard_n) {
    put(w, "\"", 1);
    if (shard_n > 0) {
        char s[48];
        snprintf(s, sizeof s, "; shard %d/%d", shard_k, shard_n);
        put(w, s, strlen(s));
    }
    return w->ok ? 0 : -1;
}

void amph_prov_unkept(char *buf, size_t cap, const char *why) {
    snprintf(buf, cap, "%s%s; %s", AMPH_PROV_PREFIX, amph_version(), why);
}

void amph_prov_free(amph_prov *p) {
    if (!p) return;
    free(p->commands);
    p->commands = NULL;
}

int amph_prov_parse(const char *line, const char *where, amph_prov *out, amph_err *err) {
    memset(out, 0, sizeof *out);
    if (line[0] == '#') line += line[1] == ' ' ? 2 : 1;
    const size_t np = strlen(AMPH_PROV_PREFIX);
    if (strncmp(line, AMPH_PROV_PREFIX, np) != 0)
        return amph_errf(err, "%s: not a provenance line (it does not begin with '# %s')", where, AMPH_PROV_PREFIX);
    const char *v = line + np, *semi = strchr(v, ';');
    if (!semi || semi == v || (size_t)(semi - v) >= sizeof out->version || memchr(v, ' ', (size_t)(semi - v)))
        return amph_errf(err, "%s: a provenance line names the version, then ';'", where);
    memcpy(out->version, v, (size_t)(semi - v));
    const size_t nr = strlen(AMPH_PROV_REPRODUCE);
    if (strncmp(semi, AMPH_PROV_REPRODUCE, nr) != 0) {
        /* no record: "amphibox V; WHY" */
        const char *why = semi + 1 + (semi[1] == ' ');
        size_t n = strcspn(why, "\r\n");
        if (why[n] && strspn(why + n, "\r\n") != strlen(why + n))
            return amph_errf(err, "%s: a provenance line is one line", where);
        if (n >= sizeof out->why) n = sizeof out->why - 1;
        memcpy(out->why, why, n);
        out->why[n] = '\0';
        return 0;
    }
    const char *a = semi + nr;
    char *cmd = malloc(strlen(a) + 1);
    if (!cmd) return amph_errf(err, "%s: out of memory", where);
    size_t len = 0;
    const char *b = a;
    for (; *b && *b != '"' && *b != '\n' && *b != '\r'; b++) {
        if (*b == '\\' && b[1] && shell_special(b[1])) b++;
        cmd[len++] = *b;
    }
    cmd[len] = '\0';
    if (*b != '"') {
        free(cmd);
        return amph_errf(err, "%s: its record has no closing quote", where);
    }
    b++;
    if (!strncmp(b, "; shard ", 8)) {
        int k, n, used = 0;
        if (sscanf(b + 8, "%d/%d%n", &k, &n, &used) != 2 || n < 1 || k < 1 || k > n) {
            free(cmd);
            return amph_errf(err, "%s: a shard is '; shard K/N' with 1 <= K <= N", where);
        }
        out->shard_k = k, out->shard_n = n;
        b += 8 + used;
    }
    if (strspn(b, "\r\n") != strlen(b)) {
        free(cmd);
        return amph_errf(err, "%s: text after the record's closing quote: '%.40s'", where, b);
    }
    out->commands = cmd;
    return 0;
}

const char *amph_prov_find(const char *bytes, size_t n, size_t *len) {
    const size_t np = strlen(AMPH_PROV_PREFIX), nr = strlen(AMPH_PROV_REPRODUCE);
    for (size_t i = 0; i + np <= n; i++) {
        const char *p = memchr(bytes + i, 'a', n - i);
        if (!p) return NULL;
        i = (size_t)(p - bytes);
        if (n - i < np || memcmp(p, AMPH_PROV_PREFIX, np) != 0) continue;
        /* the version, then "; " */
        size_t j = i + np;
        while (j < n && bytes[j] != ';' && bytes[j] != ' ' && bytes[j] != '\n' && bytes[j] != '\0' && j - i < 64) j++;
        if (j >= n || bytes[j] != ';') continue;
        /* the line: up to a line break, a NUL or the end; a record ends at
           its closing quote and an optional shard suffix */
        size_t e = j;
        while (e < n && bytes[e] != '\n' && bytes[e] != '\0' && bytes[e] != '\r') e++;
        if (e - j >= nr && memcmp(bytes + j, AMPH_PROV_REPRODUCE, nr) == 0) {
            size_t q = j + nr;
            while (q < e && bytes[q] != '"') q += bytes[q] == '\\' && q + 1 < e ? 2 : 1;
            if (q >= e) continue;
            size_t end = q + 1;
            if (e - end >= 8 && memcmp(bytes + end, "; shard ", 8) == 0) end = e;
            e = end;
        }
        *len = e - i;
        return p;
    }
    return NULL;
}

/* ---------------------------------------------------------------- CSV */

void amph_csv_free(amph_csv *csv) {
    if (!csv) return;
    free(csv->text);
    free(csv->names);
    free(csv->cells);
    free(csv->line);
    memset(csv, 0, sizeof *csv);
}

/* Splits the line at s (NUL-terminated, no line break) at its commas into
   cells[0..max), a field in double quotes taken whole (a comma in it kept,
   "" in it one quote; the quotes removed, in place). The number of fields,
   or -1 for a quoted field with no closing quote or text after it. */
static int split_fields(char *s, char **cells, int max) {
    int n = 0;
    for (;;) {
        char *cell = s;
        if (*s == '"') {
            char *w = s, *r = s + 1;
            for (;;) {
                if (!*r) return -1;
                if (*r == '"') {
                    if (r[1] != '"') break;
                    r++;
                }
                *w++ = *r++;
            }
            r++; /* past the closing quote */
            if (*r && *r != ',') return -1;
            *w = '\0';
            s = r;
        } else {
            s += strcspn(s, ",");
        }
        if (n < max) cells[n] = cell;
        n++;
        if (*s != ',') break;
        *s++ = '\0';
    }
    return n;
}

int amph_csv_parse(const char *text, size_t n, const char *path, amph_csv *out, amph_err *err) {
    memset(out, 0, sizeof *out);
    snprintf(out->path, sizeof out->path, "%s", path);
    if (memchr(text, '\0', n)) return amph_errf(err, "%s: holds a NUL byte (not a CSV file)", path);
    out->text = malloc(n + 1);
    if (!out->text) return amph_errf(err, "%s: out of memory", path);
    memcpy(out->text, text, n);
    out->text[n] = '\0';
    if (n > 0 && out->text[n - 1] != '\n') {
        int lines = 1;
        for (size_t i = 0; i < n; i++) lines += out->text[i] == '\n';
        amph_csv_free(out);
        return amph_errf(err, "%s:%d: the file is cut short (no line break after its last line)", path, lines);
    }
    /* count the lines, to size the tables */
    size_t nlines = 0;
    for (size_t i = 0; i < n; i++) nlines += out->text[i] == '\n';
    size_t cap_cells = 0;
    int rc = 0, lineno = 0;
    char *s = out->text;
    while (rc == 0 && *s) {
        char *nl = strchr(s, '\n');
        *nl = '\0';
        if (nl > s && nl[-1] == '\r') nl[-1] = '\0';
        lineno++;
        if (s[0] == '#') {
            out->ncomments++;
            const char *c = s + 1 + (s[1] == ' ');
            if (!out->provenance && !strncmp(c, AMPH_PROV_PREFIX, strlen(AMPH_PROV_PREFIX))) {
                out->provenance = (char *)c;
                out->prov_line = lineno;
            }
        } else if (s[0] == '\0') {
            rc = amph_errf(err, "%s:%d: a blank line", path, lineno);
        } else if (!out->names) {
            /* count first, on a copy: splitting cuts the line */
            char *copy = strdup(s);
            int k = copy ? split_fields(copy, NULL, 0) : -1;
            free(copy);
            if (k < 0) {
                rc = amph_errf(err, "%s:%d: a quoted header field is not closed", path, lineno);
                break;
            }
            out->names = malloc((size_t)k * sizeof *out->names);
            if (!out->names) {
                rc = amph_errf(err, "%s: out of memory", path);
                break;
            }
            out->ncols = split_fields(s, out->names, k);
            out->header_line = lineno;
            for (int a = 0; a < k && rc == 0; a++) {
                if (!out->names[a][0]) rc = amph_errf(err, "%s:%d: header column %d has no name", path, lineno, a + 1);
                for (int b = 0; b < a && rc == 0; b++)
                    if (!strcmp(out->names[a], out->names[b]))
                        rc = amph_errf(err, "%s:%d: the header names column %s twice", path, lineno, out->names[a]);
            }
            cap_cells = (nlines + 1) * (size_t)k;
            out->cells = malloc(cap_cells * sizeof *out->cells);
            out->line = malloc((nlines + 1) * sizeof *out->line);
            if (rc == 0 && (!out->cells || !out->line)) rc = amph_errf(err, "%s: out of memory", path);
        } else {
            char **row = out->cells + out->nrows * (size_t)out->ncols;
            int k = split_fields(s, row, out->ncols);
            if (k < 0)
                rc = amph_errf(err, "%s:%d: a quoted field is not closed, or text follows its closing quote", path,
                               lineno);
            else if (k != out->ncols)
                rc = amph_errf(err, "%s:%d: %d field%s where the header (line %d) has %d", path, lineno, k,
                               k == 1 ? "" : "s", out->header_line, out->ncols);
            out->line[out->nrows++] = lineno;
        }
        s = nl + 1;
    }
    if (rc == 0 && !out->names) rc = amph_errf(err, "%s: no header line", path);
    if (rc != 0) amph_csv_free(out);
    return rc;
}

char *amph_read_file(const char *path, size_t *n, amph_err *err) {
    char shown[4096];
    amph_err why = {{0}};
    FILE *f = amph_file_open_read(path, shown, sizeof shown, &why);
    if (!f) {
        amph_errf(err, "cannot read '%s': %s", path, why.msg);
        return NULL;
    }
    size_t cap = 1 << 16, len = 0;
    char *text = malloc(cap + 1);
    for (size_t got; text && (got = fread(text + len, 1, cap - len, f)) > 0;) {
        len += got;
        if (len == cap) {
            char *p = cap < ((size_t)1 << 30) ? realloc(text, 2 * cap + 1) : NULL;
            if (!p) {
                free(text);
                text = NULL;
                break;
            }
            text = p;
            cap *= 2;
        }
    }
    const int bad = ferror(f);
    fclose(f);
    if (!text || bad) {
        free(text);
        amph_errf(err, "cannot read '%s': %s", path, bad ? "read error" : "out of memory (or larger than 1 GiB)");
        return NULL;
    }
    text[len] = '\0';
    *n = len;
    return text;
}

int amph_csv_read(const char *path, amph_csv *out, amph_err *err) {
    memset(out, 0, sizeof *out);
    size_t len;
    char *text = amph_read_file(path, &len, err);
    if (!text) return -1;
    int rc = amph_csv_parse(text, len, path, out, err);
    free(text);
    return rc;
}

void amph_csv_split_name(const char *cell, char *name, size_t nname, char *unit, size_t nunit) {
    const char *br = strchr(cell, '[');
    size_t n = br ? (size_t)(br - cell) : strlen(cell);
    snprintf(name, nname, "%.*s", (int)n, cell);
    if (br) {
        const char *end = strchr(br, ']');
        snprintf(unit, nunit, "%.*s", (int)(end ? (size_t)(end - br - 1) : strlen(br + 1)), br + 1);
    } else if (nunit) {
        unit[0] = '\0';
    }
}

int amph_csv_column(const amph_csv *csv, const char *want, amph_err *err) {
    char wn[256], wu[64];
    amph_csv_split_name(want, wn, sizeof wn, wu, sizeof wu);
    const int with_unit = strchr(want, '[') != NULL;
    int found = -1;
    for (int k = 0; k < csv->ncols; k++) {
        char n[256], u[64];
        amph_csv_split_name(csv->names[k], n, sizeof n, u, sizeof u);
        if (strcmp(n, wn) != 0 || (with_unit && strcmp(u, wu) != 0)) continue;
        if (found >= 0)
            return amph_errf(err, "%s: '%s' matches %s and %s: name one with its unit", csv->path, want,
                             csv->names[found], csv->names[k]);
        found = k;
    }
    if (found >= 0) return found;
    char list[512] = "";
    size_t len = 0;
    for (int k = 0; k < csv->ncols && len + 80 < sizeof list; k++) {
        char n[256], u[64];
        amph_csv_split_name(csv->names[k], n, sizeof n, u, sizeof u);
        len += (size_t)snprintf(list + len, sizeof list - len, "%s%.70s", k ? ", " : "", n);
    }
    return amph_errf(err, "%s: no column '%s' (it has %s%s)", csv->path, want, list, len + 80 >= sizeof list ? ", ..." : "");
}

const char *amph_csv_cell(const amph_csv *csv, size_t r, int k) { return csv->cells[r * (size_t)csv->ncols + (size_t)k]; }

int amph_csv_number(const amph_csv *csv, size_t r, int k, double *v, amph_err *err) {
    const char *s = amph_csv_cell(csv, r, k);
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (end == s || *end || (errno == ERANGE && isinf(*v))) {
        char n[256], u[64];
        amph_csv_split_name(csv->names[k], n, sizeof n, u, sizeof u);
        return amph_errf(err, "%s:%d: column %d (%s) is not a number: '%.40s'", csv->path, csv->line[r], k + 1, n, s);
    }
    return 0;
}
