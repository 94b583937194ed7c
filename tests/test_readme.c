// SPDX-License-Identifier: MIT
// amphibox — README.md's examples as tests. Every console example whose
// output the README shows (a fenced block of `$ ./build/amphibox ...` lines,
// the interactive one included) is run through the real program
// (AMPH_BINARY) in a fresh folder under /tmp, where `assets` links to the
// source tree's, and its standard output and error, together and in order,
// are compared line by line with the README's; a README line that is just
// `...` ends a prefix. The Quick start's lines are the demo's real output;
// the Figure 9 table and its paragraph, the sweep CSV excerpt and the "Why it
// moves" table and its paragraph are compared with the runs they come from,
// to the digits they print (rounded half away from zero). Text is compared
// exactly: the program's output is deterministic. Only wall-clock figures
// are not compared: a number followed by " s wall" matches any number, and
// the benchmarks are not run.
#include <ctype.h>
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "ensure.h"

#ifndef AMPH_BINARY
#error "AMPH_BINARY must name the amphibox program"
#endif
#ifndef AMPH_SOURCE_DIR
#error "AMPH_SOURCE_DIR must name the source tree"
#endif
#ifndef AMPH_HAS_RENDER
#define AMPH_HAS_RENDER 1
#endif

extern char **environ;

#define PROMPT "amphibox> "
#define MINUS "\xe2\x88\x92"  /* U+2212, the README's minus sign */
#define EN_DASH "\xe2\x80\x93" /* U+2013 */
#define DEGREE "\xc2\xb0"      /* U+00B0 */

/* ---------------------------------------------------------------- text */

typedef struct lines {
    char **v;
    int n, cap;
} lines;

static void lines_push(lines *l, const char *s, size_t len) {
    if (l->n == l->cap) {
        l->cap = l->cap ? 2 * l->cap : 64;
        l->v = realloc(l->v, (size_t)l->cap * sizeof *l->v);
        if (!l->v) abort();
    }
    char *c = malloc(len + 1);
    if (!c) abort();
    memcpy(c, s, len);
    c[len] = '\0';
    l->v[l->n++] = c;
}

static void lines_free(lines *l) {
    for (int i = 0; i < l->n; i++) free(l->v[i]);
    free(l->v);
    *l = (lines){0};
}

/// The lines of text, without their '\n'; a last line without one counts.
static lines split_lines(const char *text) {
    lines l = {0};
    while (text && *text) {
        const char *nl = strchr(text, '\n');
        size_t len = nl ? (size_t)(nl - text) : strlen(text);
        lines_push(&l, text, len);
        text += len + (nl != NULL);
    }
    return l;
}

/// The whole file, NUL-terminated (NULL when it cannot be read).
static char *slurp(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    char *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (cap - n < 4096) {
            cap = cap ? 2 * cap : 65536;
            buf = realloc(buf, cap);
            if (!buf) abort();
        }
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0) break;
    }
    fclose(f);
    buf[n] = '\0';
    return buf;
}

static int starts_with(const char *s, const char *prefix) { return strncmp(s, prefix, strlen(prefix)) == 0; }

/// The text with every run of white space (line breaks included) made one
/// space, so that a sentence can be found whatever its line breaks.
static char *squeeze(const char *text) {
    char *out = malloc(strlen(text) + 1), *o = out;
    if (!out) abort();
    for (const char *s = text; *s;) {
        if (isspace((unsigned char)*s)) {
            while (isspace((unsigned char)*s)) s++;
            *o++ = ' ';
        } else {
            *o++ = *s++;
        }
    }
    *o = '\0';
    return out;
}

/* ---------------------------------------------------------------- documents */

/// A fenced code block: its info string, the document's line (0-based) of
/// its opening fence, and its lines, less the fence's indentation.
typedef struct fence {
    char info[32];
    int line;
    lines body;
} fence;

typedef struct fences {
    fence v[128];
    int n;
} fences;

/// The documents whose examples are run: the README and every page under
/// assets/docs (docs.every_page_is_run checks that none is left out).
typedef struct doc {
    const char *name; /* path from the source tree's root */
    char *text;
    lines l;
    fences f;
    int loaded, fenced;
} doc;

static doc g_docs[] = {
    {.name = "README.md"},
    {.name = "assets/docs/guide.md"},
    {.name = "assets/docs/model.md"},
    {.name = "assets/docs/reference.md"},
    {.name = "assets/docs/development.md"},
};
enum { kDocs = (int)(sizeof g_docs / sizeof g_docs[0]) };
static doc *g_doc = &g_docs[0];

/// The current document's name, for messages ("assets/docs/guide.md:12: ...").
static const char *doc_name(void) { return g_doc->name; }

static const lines *readme(void);

/// Makes the named document the one the helpers below read (README.md
/// until told otherwise), and reads it. Returns 0, or -1 when it is not in
/// the list or cannot be read.
static int use_doc(const char *name) {
    for (int i = 0; i < kDocs; i++)
        if (!strcmp(g_docs[i].name, name)) {
            g_doc = &g_docs[i];
            return readme()->n > 0 && g_doc->text ? 0 : -1;
        }
    return -1;
}

static const lines *readme(void) {
    if (!g_doc->loaded) {
        g_doc->loaded = 1;
        char path[512];
        snprintf(path, sizeof path, "%s/%s", AMPH_SOURCE_DIR, g_doc->name);
        g_doc->text = slurp(path);
        g_doc->l = split_lines(g_doc->text);
    }
    return &g_doc->l;
}

static const fences *readme_fences(void) {
    fences *fs = &g_doc->f;
    if (g_doc->fenced) return fs;
    g_doc->fenced = 1;
    const lines *md = readme();
    for (int i = 0; i < md->n; i++) {
        const char *s = md->v[i];
        size_t indent = strspn(s, " ");
        if (!starts_with(s + indent, "```")) continue;
        fence f = {{0}, i, {0}};
        const char *info = s + indent + 3;
        info += strspn(info, " ");
        snprintf(f.info, sizeof f.info, "%s", info);
        for (i++; i < md->n; i++) {
            const char *b = md->v[i];
            size_t in = strspn(b, " ");
            if (starts_with(b + in, "```")) break;
            size_t drop = in < indent ? in : indent;
            lines_push(&f.body, b + drop, strlen(b + drop));
        }
        if (fs->n < (int)(sizeof fs->v / sizeof fs->v[0])) fs->v[fs->n++] = f;
        else lines_free(&f.body);
    }
    return fs;
}

/// The first line of the current document at or after `from` that starts
/// with prefix, or -1.
static int readme_find(const char *prefix, int from) {
    const lines *md = readme();
    for (int i = from < 0 ? 0 : from; i < md->n; i++)
        if (starts_with(md->v[i], prefix)) return i;
    return -1;
}

/* ---------------------------------------------------------------- words */

/// Splits a command line into words as sh does for plain words, double and
/// single quotes and backslashes. Anything sh would expand or treat as an
/// operator outside quotes ($ ` | & ; < > ( ) * ? [ ~ #) is refused, as is
/// $ or ` inside double quotes: an example must be one plain command.
/// Returns the number of words (each malloc'd), or -1.
static int split_words(const char *s, char **argv, int max) {
    int argc = 0;
    for (;;) {
        while (*s == ' ' || *s == '\t') s++;
        if (!*s) return argc;
        if (argc == max) return -1;
        char *w = malloc(strlen(s) + 1), *o = w;
        if (!w) abort();
        while (*s && *s != ' ' && *s != '\t') {
            if (*s == '"') {
                for (s++; *s != '"'; s++) {
                    if (!*s || *s == '$' || *s == '`') goto bad;
                    if (*s == '\\' && strchr("\"\\$`", s[1])) s++;
                    *o++ = *s;
                }
                s++;
            } else if (*s == '\'') {
                for (s++; *s != '\''; s++) {
                    if (!*s) goto bad;
                    *o++ = *s;
                }
                s++;
            } else if (*s == '\\') {
                if (!s[1]) goto bad;
                *o++ = s[1];
                s += 2;
            } else if (strchr("$`|&;<>()*?[", *s) || ((*s == '~' || *s == '#') && o == w)) {
                goto bad;
            } else {
                *o++ = *s++;
            }
        }
        *o = '\0';
        argv[argc++] = w;
        continue;
    bad:
        free(w);
        for (int i = 0; i < argc; i++) free(argv[i]);
        return -1;
    }
}

/* ---------------------------------------------------------------- the program */

/// A fresh folder under /tmp in which `assets` links to the source tree's
/// assets, so that the README's relative paths (assets/scripts/demo.amph)
/// work as written and what the program writes (out/...) stays there.
static int make_workdir(char *dir, size_t n) {
    snprintf(dir, n, "/tmp/amph_readme_XXXXXX");
    if (!mkdtemp(dir)) return -1;
    char link[256];
    snprintf(link, sizeof link, "%s/assets", dir);
    return symlink(AMPH_SOURCE_DIR "/assets", link);
}

/// Removes path and, for a folder, what is in it; a link is removed, never
/// followed.
static void remove_tree(const char *path) {
    struct stat st;
    if (lstat(path, &st) != 0) return;
    if (!S_ISDIR(st.st_mode)) {
        unlink(path);
        return;
    }
    DIR *d = opendir(path);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
            char sub[1024];
            snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
            remove_tree(sub);
        }
        closedir(d);
    }
    rmdir(path);
}

/// Removes a folder made by make_workdir and what is in it (the assets link
/// itself, not what it points to).
static void remove_workdir(const char *dir) {
    if (starts_with(dir, "/tmp/amph_readme_") && !strchr(dir + 17, '/')) remove_tree(dir);
}

/// Runs the program with the given arguments (not counting the program) in
/// the folder dir, with stdin from `in` (NULL: empty) and HOME = dir (the
/// interactive console writes its history there). Standard output and error
/// go to one file, in the order they were written. Returns the exit status
/// (-1: it did not exit normally); *out receives what it printed.
static int run_in(const char *dir, char *const *args, int nargs, const char *in, char **out) {
    *out = NULL;
    FILE *fi = tmpfile(), *fo = tmpfile();
    if (!fi || !fo) {
        if (fi) fclose(fi);
        if (fo) fclose(fo);
        return -1;
    }
    if (in) fputs(in, fi);
    fflush(fi);
    rewind(fi);
    char home[300];
    snprintf(home, sizeof home, "HOME=%s", dir);
    size_t ne = 0;
    while (environ[ne]) ne++;
    char **envp = malloc((ne + 2) * sizeof *envp);
    char **argv = malloc(((size_t)nargs + 2) * sizeof *argv);
    if (!envp || !argv) abort();
    size_t k = 0;
    for (size_t i = 0; i < ne; i++)
        if (!starts_with(environ[i], "HOME=")) envp[k++] = environ[i];
    envp[k++] = home;
    envp[k] = NULL;
    argv[0] = (char *)AMPH_BINARY;
    for (int i = 0; i < nargs; i++) argv[i + 1] = args[i];
    argv[nargs + 1] = NULL;
    fflush(stdout);
    fflush(stderr);
    int status = -1;
    pid_t pid = fork();
    if (pid == 0) {
        dup2(fileno(fi), 0);
        dup2(fileno(fo), 1);
        dup2(fileno(fo), 2);
        if (chdir(dir) != 0) _exit(126);
        execve(AMPH_BINARY, argv, envp);
        _exit(127);
    }
    int st;
    if (pid > 0 && waitpid(pid, &st, 0) == pid && WIFEXITED(st)) status = WEXITSTATUS(st);
    fseek(fo, 0, SEEK_END);
    long n = ftell(fo);
    rewind(fo);
    *out = malloc(n > 0 ? (size_t)n + 1 : 1);
    if (!*out) abort();
    size_t got = n > 0 ? fread(*out, 1, (size_t)n, fo) : 0;
    (*out)[got] = '\0';
    fclose(fi);
    fclose(fo);
    free(envp);
    free(argv);
    return status;
}

/// Runs `amphibox -c CMD` in a fresh folder.
static int run_c(const char *cmd, char **out) {
    char dir[64];
    if (make_workdir(dir, sizeof dir) != 0) {
        *out = NULL;
        return -1;
    }
    char *args[2] = {"-c", (char *)cmd};
    int st = run_in(dir, args, 2, NULL, out);
    remove_workdir(dir);
    return st;
}

/* ---------------------------------------------------------------- comparing */

/// 1 when the program's line a is the README's line e: the same text, except
/// that a number followed by " s wall" (a wall-clock time) matches any number.
static int line_matches(const char *e, const char *a) {
    for (;;) {
        const char *w = strstr(e, " s wall");
        if (!w) return strcmp(e, a) == 0;
        const char *num = w;
        while (num > e && (isdigit((unsigned char)num[-1]) || num[-1] == '.')) num--;
        size_t k = (size_t)((num == w ? w + 7 : num) - e);
        if (strncmp(e, a, k) != 0) return 0;
        e += k;
        a += k;
        if (num != w) { /* the number: any number */
            const char *an = a;
            while (isdigit((unsigned char)*a) || *a == '.') a++;
            if (a == an) return 0;
            e = w;
        }
    }
}

static void print_lines(const char *title, char *const *v, int n) {
    fprintf(stderr, "  %s\n", title);
    for (int i = 0; i < n; i++) fprintf(stderr, "    |%s\n", v[i]);
}

/// Compares the program's lines with the README's: the same lines, or, when
/// the README's last line is "...", the README's lines before it followed by
/// at least one more. Prints both on a mismatch.
static int same_lines(const char *what, int line, char *const *exp, int ne, char *const *act, int na) {
    int more = ne > 0 && !strcmp(exp[ne - 1], "...");
    int shown = ne - more;
    int ok = more ? na > shown : na == shown;
    for (int i = 0; i < shown && i < na; i++) ok = ok && line_matches(exp[i], act[i]);
    if (!ok) {
        int first = 0;
        while (first < shown && first < na && line_matches(exp[first], act[first])) first++;
        fprintf(stderr, "%s:%d: %s: the output differs from the README%s, from its line %d\n", doc_name(), line, what,
                more ? " (a prefix, then more)" : "", first + 1);
        print_lines(doc_name(), exp, ne);
        print_lines("the program:", act, na);
    }
    return ok;
}

/// Rounds a decimal number written in text (as %g prints it, exponent
/// included) to `decimals` places, halves away from zero, working on its
/// digits (so 0.1845 gives 0.185 whatever its binary value). -1: not a number.
static int round_text(const char *s, int decimals, char *out, size_t n) {
    int neg = 0;
    if (*s == '-' || *s == '+') neg = *s++ == '-';
    char dig[64];
    int nd = 0, point = -1;
    for (; isdigit((unsigned char)*s) || *s == '.'; s++) {
        if (*s == '.') {
            if (point >= 0) return -1;
            point = nd;
        } else if (nd < (int)sizeof dig) {
            dig[nd++] = *s;
        } else {
            return -1;
        }
    }
    if (nd == 0) return -1;
    if (point < 0) point = nd;
    if (*s == 'e' || *s == 'E') {
        char *end;
        long ex = strtol(s + 1, &end, 10);
        if (end == s + 1 || ex < -100 || ex > 100) return -1;
        point += (int)ex;
        s = end;
    }
    if (*s || decimals < 0 || decimals > 20) return -1;
    /* the value is 0.dig[0]dig[1]... times 10^point: keep its first
       point + decimals digits, round on the next */
    int keep = point + decimals;
    char r[256];
    int nr = 0;
    for (int i = 0; i < keep; i++) r[nr++] = i < nd ? dig[i] : '0';
    int up = keep >= 0 && keep < nd && dig[keep] >= '5';
    if (nr == 0) r[nr++] = '0';
    for (int i = nr - 1; up && i >= 0; i--) {
        if (r[i] == '9') {
            r[i] = '0';
        } else {
            r[i]++;
            up = 0;
        }
    }
    if (up) {
        memmove(r + 1, r, (size_t)nr++);
        r[0] = '1';
    }
    while (nr < decimals + 1) {
        memmove(r + 1, r, (size_t)nr++);
        r[0] = '0';
    }
    int lead = 0;
    while (nr - lead > decimals + 1 && r[lead] == '0') lead++;
    int zero = 1;
    for (int i = lead; i < nr; i++) zero &= r[i] == '0';
    snprintf(out, n, "%s%.*s%s%.*s", neg && !zero ? "-" : "", nr - lead - decimals, r + lead, decimals ? "." : "",
             decimals, r + nr - decimals);
    return 0;
}

/// A number as the README prints it, "**" (bold), spaces and the unicode
/// minus (U+2212) made plain: "**−0.35**" gives "-0.35".
static void plain_number(const char *cell, char *out, size_t n) {
    size_t k = 0;
    for (const char *s = cell; *s && k + 1 < n;) {
        if (starts_with(s, MINUS)) {
            out[k++] = '-';
            s += strlen(MINUS);
        } else if (*s == '*' || *s == ' ') {
            s++;
        } else {
            out[k++] = *s++;
        }
    }
    out[k] = '\0';
}

static int g_quiet; /* same_number prints nothing (the helpers' own test) */

/// 1 when the README's number (as printed: "0.390", "+0.0332", "−0.159")
/// is value (text, as the program wrote it) rounded to the README's digits;
/// a leading '+' in the README asks for a positive value. Prints both when not.
static int same_number(const char *what, const char *printed, const char *value) {
    char p[64], r[96];
    plain_number(printed, p, sizeof p);
    const char *dot = strchr(p, '.');
    int decimals = dot ? (int)strlen(dot + 1) : 0;
    int plus = p[0] == '+';
    int ok = round_text(value, decimals, r, sizeof r) == 0;
    if (ok && plus) ok = strtod(value, NULL) > 0 && !strcmp(p + 1, r);
    else if (ok) ok = !strcmp(p, r);
    if (!ok && !g_quiet) fprintf(stderr, "%s: %s: the README prints %s, the run gives %s\n", doc_name(), what, printed, value);
    return ok;
}

/// Scales a number written in text (mm/s from m/s) and writes it back with
/// enough digits to round.
static void scaled(const char *value, double factor, char *out, size_t n) {
    snprintf(out, n, "%.12g", strtod(value, NULL) * factor);
}

/// The cells of a Markdown table row, trimmed ("| a | b |" gives a, b).
static int table_cells(const char *row, char cells[][128], int max) {
    int n = 0;
    if (*row != '|') return 0;
    const char *s = row + 1;
    while (*s && n < max) {
        const char *bar = strchr(s, '|');
        if (!bar) break;
        const char *b = s, *e = bar;
        while (b < e && *b == ' ') b++;
        while (e > b && e[-1] == ' ') e--;
        snprintf(cells[n++], 128, "%.*s", (int)(e - b), b);
        s = bar + 1;
    }
    return n;
}

/// Reads a number (optional sign, unicode minus included, digits and one
/// point) at p into tok, plain; returns what follows it, or NULL.
static const char *take_number(const char *p, char *tok, size_t n) {
    if (!p) return NULL;
    size_t k = 0;
    if (starts_with(p, MINUS)) {
        tok[k++] = '-';
        p += strlen(MINUS);
    } else if (*p == '-' || *p == '+') {
        tok[k++] = *p++;
    }
    const char *d = p;
    while ((isdigit((unsigned char)*p) || *p == '.') && k + 1 < n) tok[k++] = *p++;
    tok[k] = '\0';
    return p == d ? NULL : p;
}

/// What follows lit at p, or NULL when p does not start with it.
static const char *take_text(const char *p, const char *lit) {
    return p && starts_with(p, lit) ? p + strlen(lit) : NULL;
}

/* ---------------------------------------------------------------- the demo */

/// The Quick start's demo, run once from a fresh folder: its output and exit
/// status, and the CSV it wrote (out/fig9.csv).
typedef struct demo_run {
    int done, status;
    char *out, *csv;
    lines csv_lines; ///< the CSV after its provenance line: the header first
    char *provenance; ///< that line ("# amphibox ..."), or NULL
    double wall_s;
} demo_run;

static demo_run g_demo;

static const demo_run *demo(void) {
    if (g_demo.done) return &g_demo;
    g_demo.done = 1;
    g_demo.status = -1;
    char dir[64];
    if (make_workdir(dir, sizeof dir) != 0) return &g_demo;
    char *args[1] = {"assets/scripts/demo.amph"};
    g_demo.status = run_in(dir, args, 1, NULL, &g_demo.out);
    char path[128];
    snprintf(path, sizeof path, "%s/out/fig9.csv", dir);
    g_demo.csv = slurp(path);
    g_demo.csv_lines = split_lines(g_demo.csv);
    if (g_demo.csv_lines.n > 0 && starts_with(g_demo.csv_lines.v[0], "# ")) {
        g_demo.provenance = g_demo.csv_lines.v[0];
        g_demo.csv_lines.v++;
        g_demo.csv_lines.n--;
    }
    remove_workdir(dir);
    return &g_demo;
}

/// The field of column `col` (by its header) in the CSV row whose first
/// field is omega; NULL when there is none.
static const char *csv_field(const lines *csv, double omega, const char *col, char *buf, size_t n) {
    if (csv->n < 2) return NULL;
    int c = -1, i = 0;
    for (const char *h = csv->v[0]; h; h = strchr(h, ','), h = h ? h + 1 : NULL, i++) {
        size_t len = strcspn(h, ",");
        if (len == strlen(col) && !strncmp(h, col, len)) {
            c = i;
            break;
        }
    }
    if (c < 0) return NULL;
    for (int r = 1; r < csv->n; r++) {
        if (fabs(strtod(csv->v[r], NULL) - omega) > 1e-9) continue;
        const char *f = csv->v[r];
        for (int k = 0; k < c && f; k++) {
            f = strchr(f, ',');
            if (f) f++;
        }
        if (!f) return NULL;
        snprintf(buf, n, "%.*s", (int)strcspn(f, ","), f);
        return buf;
    }
    return NULL;
}

/* ---------------------------------------------------------------- examples */

/// Runs one example: the `$` line at body index i of fence f, the output
/// lines following it up to j. Returns 1 when its output is the README's.
static int run_example(const fence *f, int i, int j) {
    const lines *b = &f->body;
    int line = f->line + 2 + i; /* 1-based README line of the `$` line */
    char *words[64];
    int nw = split_words(b->v[i] + 2, words, 64);
    if (nw < 1 || strcmp(words[0], "./build/amphibox") != 0) {
        fprintf(stderr, "%s:%d: not one plain ./build/amphibox command: %s\n", doc_name(), line, b->v[i]);
        for (int k = 0; k < nw; k++) free(words[k]);
        return 0;
    }
#if !AMPH_HAS_RENDER
    /* a build without the renderer has no stills or clips to show */
    for (int k = 1; k < nw; k++)
        if (!strncmp(words[k], "side ", 5) || !strncmp(words[k], "snapshot ", 9) || !strncmp(words[k], "record ", 7)) {
            for (int q = 0; q < nw; q++) free(words[q]);
            return 1;
        }
#endif
    int interactive = 0;
    for (int k = 1; k < nw; k++) interactive |= !strcmp(words[k], "-i");
    /* the interactive example's commands are its prompt lines, typed in */
    size_t inlen = 1;
    for (int k = i + 1; k < j; k++) inlen += strlen(b->v[k]) + 1;
    char *in = calloc(inlen, 1);
    if (!in) abort();
    int nprompts = 0;
    for (int k = i + 1; interactive && k < j; k++) {
        if (!starts_with(b->v[k], PROMPT)) continue;
        strcat(in, b->v[k] + strlen(PROMPT));
        strcat(in, "\n");
        nprompts++;
    }
    char dir[64];
    int ok = make_workdir(dir, sizeof dir) == 0;
    char *out = NULL;
    int status = ok ? run_in(dir, words + 1, nw - 1, interactive ? in : NULL, &out) : -1;
    if (ok) remove_workdir(dir);
    lines act = split_lines(out);
    char *const *exp = b->v + i + 1;
    int ne = j - i - 1;
    if (interactive) {
        int echoed = 0;
        for (int k = 0; k < act.n; k++) echoed |= starts_with(act.v[k], PROMPT);
        if (echoed) {
            /* readline, reading from a file, still shows each prompt with the
               line it read, as the README does; the last prompt meets the end
               of the input */
            if (act.n > 0 && !strncmp(act.v[act.n - 1], PROMPT, strlen(PROMPT) - 1) &&
                strlen(act.v[act.n - 1]) <= strlen(PROMPT))
                free(act.v[--act.n]);
            ok = ok && same_lines(b->v[i], line, exp, ne, act.v, act.n);
        } else {
            /* no prompts printed: compare the output lines only */
            lines outs = {0};
            for (int k = 0; k < ne; k++)
                if (!starts_with(exp[k], PROMPT)) lines_push(&outs, exp[k], strlen(exp[k]));
            ok = ok && same_lines(b->v[i], line, outs.v, outs.n, act.v, act.n);
            lines_free(&outs);
        }
        ok = ok && nprompts > 0;
    } else {
        ok = ok && same_lines(b->v[i], line, exp, ne, act.v, act.n);
    }
    /* an error ends a command string with exit status 1; the interactive
       console reports it and carries on */
    int shown = ne - (ne > 0 && !strcmp(exp[ne - 1], "..."));
    int want = !interactive && shown > 0 && starts_with(exp[shown - 1], "-c: ");
    if (status != want) {
        fprintf(stderr, "%s:%d: %s: exit status %d, expected %d\n", doc_name(), line, b->v[i], status, want);
        ok = 0;
    }
    lines_free(&act);
    free(out);
    free(in);
    for (int k = 0; k < nw; k++) free(words[k]);
    return ok;
}

/* Every block of `$ ./build/amphibox ...` lines in the named document: each
   command, run, prints the lines shown after it. Counts the examples and
   the interactive ones among them. */
static int doc_examples(const char *name, int *examples, int *interactive) {
    if (use_doc(name) != 0 || readme()->n == 0) {
        fprintf(stderr, "%s: cannot be read\n", name);
        return -1;
    }
    const fences *fs = readme_fences();
    int failed = 0;
    *examples = *interactive = 0;
    for (int k = 0; k < fs->n; k++) {
        const fence *f = &fs->v[k];
        if (f->body.n == 0 || !starts_with(f->body.v[0], "$ ./build/amphibox")) continue;
        for (int i = 0; i < f->body.n;) {
            int j = i + 1;
            while (j < f->body.n && !starts_with(f->body.v[j], "$ ")) j++;
            failed += !run_example(f, i, j);
            (*examples)++;
            *interactive += strstr(f->body.v[i], " -i") != NULL;
            i = j;
        }
    }
    return failed;
}

AMPH_TEST(docs, readme_examples) {
    int n, ni;
    ENSURE(doc_examples("README.md", &n, &ni) == 0);
    ENSURE(n >= 3 && ni == 1); /* the tour's console session and its two mistakes */
}

AMPH_TEST(docs, guide_examples) {
    int n, ni;
    ENSURE(doc_examples("assets/docs/guide.md", &n, &ni) == 0);
    ENSURE(n > ni && ni >= 1);
}

AMPH_TEST(docs, model_parameters_and_development_examples) {
    /* these pages show no console session today: any they gain is run */
    int n, ni, total = 0;
    ENSURE(doc_examples("assets/docs/model.md", &n, &ni) == 0);
    total += n;
    ENSURE(doc_examples("assets/docs/reference.md", &n, &ni) == 0);
    total += n;
    ENSURE(doc_examples("assets/docs/development.md", &n, &ni) == 0);
    total += n;
    if (total) fprintf(stderr, "  %d examples on these pages\n", total);
}

AMPH_TEST(docs, every_page_is_run) {
    /* every Markdown page under assets/docs is one of the documents whose
       examples run */
    DIR *d = opendir(AMPH_SOURCE_DIR "/assets/docs");
    ENSURE(d != NULL);
    int pages = 0, missing = 0;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL) {
        size_t len = strlen(e->d_name);
        if (len < 4 || strcmp(e->d_name + len - 3, ".md") != 0) continue;
        char name[300];
        snprintf(name, sizeof name, "assets/docs/%s", e->d_name);
        pages++;
        if (use_doc(name) != 0) {
            fprintf(stderr, "%s: a page whose examples no test runs (add it to g_docs)\n", name);
            missing++;
        }
    }
    if (d) closedir(d);
    ENSURE(pages == kDocs - 1 && missing == 0);
}

/// GitHub's anchor for a heading's text: lower case, spaces to '-', and
/// anything but letters, digits, '-' and '_' left out.
static void heading_anchor(const char *text, char *out, size_t n) {
    size_t k = 0;
    for (const unsigned char *c = (const unsigned char *)text; *c && k + 1 < n; c++) {
        if (isalnum(*c) || *c == '-' || *c == '_') out[k++] = (char)tolower(*c);
        else if (*c == ' ') out[k++] = '-';
        else if (*c >= 0x80) out[k++] = (char)*c; /* letters beyond ASCII stay */
    }
    out[k] = '\0';
}

/// 1 when the document `target` (a path from the source root) has a
/// heading whose anchor is `anchor`.
static int has_anchor(const char *target, const char *anchor) {
    doc *keep = g_doc;
    int found = 0;
    if (use_doc(target) == 0) {
        const lines *md = readme();
        int in_fence = 0;
        for (int i = 0; i < md->n && !found; i++) {
            const char *s = md->v[i];
            if (starts_with(s + strspn(s, " "), "```")) in_fence = !in_fence;
            if (in_fence || s[0] != '#') continue;
            char a[256];
            heading_anchor(s + strspn(s, "#") + 1, a, sizeof a);
            found = !strcmp(a, anchor);
        }
    }
    g_doc = keep;
    return found;
}

AMPH_TEST(docs, links_lead_somewhere) {
    /* every relative link and picture of every document names a file of
       the tree, and a #anchor one of that page's headings */
    int links = 0, bad = 0;
    for (int d = 0; d < kDocs; d++) {
        g_doc = &g_docs[d];
        const char *text = readme()->n ? g_doc->text : "";
        char dir[256];
        snprintf(dir, sizeof dir, "%s", g_doc->name);
        char *slash = strrchr(dir, '/');
        if (slash) slash[1] = '\0';
        else dir[0] = '\0';
        for (const char *s = strstr(text, "]("); s; s = strstr(s + 2, "](")) {
            const char *t = s + 2, *end = strchr(t, ')');
            if (!end || end - t >= 400 || starts_with(t, "http://") || starts_with(t, "https://")) continue;
            char target[512], path[1024], anchor[256] = "";
            snprintf(target, sizeof target, "%.*s", (int)(end - t), t);
            char *hash = strchr(target, '#');
            if (hash) snprintf(anchor, sizeof anchor, "%s", hash + 1), *hash = '\0';
            /* the target as a path from the source root, ".." taken off */
            char rel[512];
            snprintf(rel, sizeof rel, "%s%s", target[0] ? dir : g_doc->name, target);
            char *up;
            while ((up = strstr(rel, "/../")) != NULL) {
                char *prev = up;
                while (prev > rel && prev[-1] != '/') prev--;
                memmove(prev, up + 4, strlen(up + 4) + 1);
            }
            snprintf(path, sizeof path, "%s/%s", AMPH_SOURCE_DIR, rel);
            struct stat st;
            links++;
            int ok = stat(path, &st) == 0;
            if (ok && anchor[0]) ok = has_anchor(rel, anchor);
            if (!ok) {
                fprintf(stderr, "%s: the link (%s) leads nowhere (%s%s%s)\n", g_doc->name, target[0] ? target : "#",
                        rel, anchor[0] ? "#" : "", anchor);
                bad++;
            }
        }
    }
    ENSURE(links > 10 && bad == 0);
}

AMPH_TEST(docs, quick_start_is_the_demo_output) {
    ENSURE(use_doc("README.md") == 0);
    /* the Quick start runs the demo and shows what it prints: all of it, a
       wall-clock time apart */
    int qs = readme_find("## Quick start", 0);
    ENSURE(qs >= 0);
    const fences *fs = readme_fences();
    int k = 0;
    while (k < fs->n && fs->v[k].line < qs) k++;
    int sh = -1;
    for (; k < fs->n && sh < 0; k++)
        for (int i = 0; i < fs->v[k].body.n; i++)
            if (!strcmp(fs->v[k].info, "sh") && strstr(fs->v[k].body.v[i], "./build/amphibox assets/scripts/demo.amph"))
                sh = k;
    ENSURE(sh >= 0 && sh + 1 < fs->n && fs->v[sh + 1].info[0] == '\0');
    const fence *f = &fs->v[sh + 1];
    ENSURE(readme_find("## ", qs + 1) > f->line); /* still the Quick start */
    const demo_run *d = demo();
    ENSURE(d->out != NULL);
    lines act = split_lines(d->out);
    int ok;
#if AMPH_HAS_RENDER
    ok = d->status == 0 && same_lines("the demo", f->line + 2, f->body.v, f->body.n, act.v, act.n);
#else
    /* no renderer: the demo stops at its snapshot, with one line saying why */
    int shown = 0;
    while (shown < f->body.n && !starts_with(f->body.v[shown], "snapshot: ")) shown++;
    ok = d->status == 1 && shown > 0 && shown < f->body.n && act.n == shown + 1 &&
         strstr(act.v[shown], "without a renderer") &&
         same_lines("the demo", f->line + 2, f->body.v, shown, act.v, shown);
#endif
    if (!ok) fprintf(stderr, "the demo: exit status %d\n", d->status);
    lines_free(&act);
    ENSURE(ok);
}

AMPH_TEST(docs, sweep_csv_excerpt_is_the_demo_csv) {
    ENSURE(use_doc("assets/docs/guide.md") == 0);
    /* the CSV excerpt (provenance, header and first row) is the start of
       out/fig9.csv */
    const fences *fs = readme_fences();
    const fence *f = NULL;
    for (int k = 0; k < fs->n && !f; k++)
        if (fs->v[k].body.n > 1 && starts_with(fs->v[k].body.v[0], "# amphibox ") &&
            starts_with(fs->v[k].body.v[1], "motor.omega[rad/s],"))
            f = &fs->v[k];
    ENSURE(f != NULL && f->body.n >= 3);
    const demo_run *d = demo();
    ENSURE(d->provenance != NULL && d->csv_lines.n >= f->body.n - 1);
    ENSURE(same_lines("out/fig9.csv", f->line + 2, f->body.v, 1, &d->provenance, 1));
    ENSURE(same_lines("out/fig9.csv", f->line + 3, f->body.v + 1, f->body.n - 1, d->csv_lines.v, f->body.n - 1));
}

AMPH_TEST(docs, figure9_table_is_the_demo_csv) {
    ENSURE(use_doc("assets/docs/guide.md") == 0);
    /* every value of the Figure 9 table is the demo's CSV at that omega,
       rounded to the digits printed */
    const lines *md = readme();
    int h = readme_find("| \xcf\x89 (rad/s) |", 0); /* ω */
    ENSURE(h >= 0 && h + 3 < md->n);
    static char omega[32][128], speed[32][128], pitch[32][128];
    int nw = table_cells(md->v[h], omega, 32);
    int sr = readme_find("| speed (BL/s) |", h), pr = readme_find("| pitch min..max (deg) |", h);
    ENSURE(sr == h + 2 && pr == h + 3);
    ENSURE(nw > 2 && table_cells(md->v[sr], speed, 32) == nw && table_cells(md->v[pr], pitch, 32) == nw);
    const demo_run *d = demo();
    ENSURE(d->csv_lines.n > 2);
    int bad = 0;
    for (int k = 1; k < nw; k++) {
        double w = strtod(omega[k], NULL);
        char v[3][64], what[96], lo[64], hi[64];
        const char *pv = csv_field(&d->csv_lines, w, "speed[BL/s]", v[0], sizeof v[0]);
        const char *pmin = csv_field(&d->csv_lines, w, "pitch_min[deg]", v[1], sizeof v[1]);
        const char *pmax = csv_field(&d->csv_lines, w, "pitch_max[deg]", v[2], sizeof v[2]);
        const char *dots = strstr(pitch[k], "..");
        if (!pv || !pmin || !pmax || !dots) {
            fprintf(stderr, "%s:%d: omega %s: no such point in the CSV, or no min..max\n", doc_name(), h + 1, omega[k]);
            bad++;
            continue;
        }
        snprintf(lo, sizeof lo, "%.*s", (int)(dots - pitch[k]), pitch[k]);
        snprintf(hi, sizeof hi, "%s", dots + 2);
        snprintf(what, sizeof what, "Figure 9, speed at %s rad/s", omega[k]);
        bad += !same_number(what, speed[k], pv);
        snprintf(what, sizeof what, "Figure 9, pitch_min at %s rad/s", omega[k]);
        bad += !same_number(what, lo, pmin);
        snprintf(what, sizeof what, "Figure 9, pitch_max at %s rad/s", omega[k]);
        bad += !same_number(what, hi, pmax);
    }
    ENSURE(bad == 0);
}

AMPH_TEST(docs, figure9_paragraph_is_the_demo_csv) {
    ENSURE(use_doc("assets/docs/guide.md") == 0);
    /* the numbers of the paragraph under the table: the peak, its speed and
       the frequencies it lies between, the shoulder and its phase, the pitch
       at 24 rad/s */
    ENSURE(readme()->n > 0);
    char *text = squeeze(g_doc->text);
    const demo_run *d = demo();
    const lines *csv = &d->csv_lines;
    int bad = 0;
    char w[32], bl[32], mm[32], pp[32], ph[32], v[64] = "", s[64] = "";

    /* "The speed peaks at 34 rad/s (0.390 BL/s, 33.2 mm/s), between the
       simulated model's pitch (32.2 rad/s) and heave (36.0 rad/s) frequencies" */
    const char *p = take_text(strstr(text, "The speed peaks at "), "The speed peaks at ");
    p = take_text(take_number(p, w, sizeof w), " rad/s (");
    p = take_text(take_number(p, bl, sizeof bl), " BL/s, ");
    p = take_text(take_number(p, mm, sizeof mm), " mm/s), between the simulated model's pitch (");
    p = take_text(take_number(p, pp, sizeof pp), " rad/s) and heave (");
    p = take_text(take_number(p, ph, sizeof ph), " rad/s) frequencies");
    if (!p) free(text);
    ENSURE(p != NULL && csv->n > 2);
    double best = -1e300, best_w = 0;
    for (int r = 1; r < csv->n; r++) {
        double ww = strtod(csv->v[r], NULL);
        if (csv_field(csv, ww, "speed[BL/s]", v, sizeof v) && strtod(v, NULL) > best) best = strtod(v, NULL), best_w = ww;
    }
    if (fabs(best_w - strtod(w, NULL)) > 1e-9) {
        fprintf(stderr, "%s: the speed peaks at %g rad/s, not %s\n", doc_name(), best_w, w);
        bad++;
    }
    bad += !csv_field(csv, best_w, "speed[BL/s]", v, sizeof v) || !same_number("peak speed (BL/s)", bl, v);
    if (csv_field(csv, best_w, "speed[m/s]", v, sizeof v)) scaled(v, 1000.0, s, sizeof s);
    bad += !same_number("peak speed (mm/s)", mm, s);
    char want[2][72];
    snprintf(want[0], sizeof want[0], "sim.pitch %s rad/s", pp);
    snprintf(want[1], sizeof want[1], "sim.heave %s rad/s", ph);
    for (int k = 0; k < 2; k++) {
        char needle[160];
        snprintf(needle, sizeof needle, "\n%s\n", want[k]);
        if (!d->out || !strstr(d->out, needle)) {
            fprintf(stderr, "%s: the demo does not print '%s'\n", doc_name(), want[k]);
            bad++;
        }
    }

    /* "appears here only as a shoulder (0.19–0.20 BL/s from 25 to 28 rad/s),
       where the phase of the feet's vertical forces swings through 90°" */
    char lo[32], hi[32], w0[32], w1[32], deg[32];
    p = take_text(strstr(text, "only as a shoulder ("), "only as a shoulder (");
    p = take_text(take_number(p, lo, sizeof lo), EN_DASH);
    p = take_text(take_number(p, hi, sizeof hi), " BL/s from ");
    p = take_text(take_number(p, w0, sizeof w0), " to ");
    p = take_text(take_number(p, w1, sizeof w1), " rad/s), where the phase of the feet's vertical forces swings through ");
    p = take_text(take_number(p, deg, sizeof deg), DEGREE);
    if (!p) free(text);
    ENSURE(p != NULL);
    double vmin = 1e300, vmax = -1e300, a = strtod(w0, NULL), b = strtod(w1, NULL), f0 = 0, f1 = 0;
    char smin[64] = "", smax[64] = "";
    int npts = 0;
    for (int r = 1; r < csv->n; r++) {
        double ww = strtod(csv->v[r], NULL);
        if (ww < a - 1e-9 || ww > b + 1e-9 || !csv_field(csv, ww, "speed[BL/s]", v, sizeof v)) continue;
        npts++;
        if (strtod(v, NULL) < vmin) vmin = strtod(v, NULL), snprintf(smin, sizeof smin, "%s", v);
        if (strtod(v, NULL) > vmax) vmax = strtod(v, NULL), snprintf(smax, sizeof smax, "%s", v);
    }
    bad += npts < 2 || !same_number("shoulder, lowest speed", lo, smin) || !same_number("shoulder, highest speed", hi, smax);
    if (csv_field(csv, a, "phase_fy[deg]", v, sizeof v)) f0 = strtod(v, NULL);
    if (csv_field(csv, b, "phase_fy[deg]", v, sizeof v)) f1 = strtod(v, NULL);
    double through = strtod(deg, NULL);
    if (!((f0 - through) * (f1 - through) < 0)) {
        fprintf(stderr, "%s: phase_fy goes from %g to %g deg: not through %s\n", doc_name(), f0, f1, deg);
        bad++;
    }

    /* "At 24 rad/s the robot pitches between −2.8° and +4.6° (amplitude 3.7°" */
    char pw[32], pmin[32], pmax[32], amp[32], vmn[64], vmx[64];
    const char *q = strstr(text, " rad/s the robot pitches between ");
    p = NULL;
    if (q) {
        p = q;
        while (p > text && (isdigit((unsigned char)p[-1]) || p[-1] == '.')) p--;
    }
    p = take_text(take_number(p, pw, sizeof pw), " rad/s the robot pitches between ");
    p = take_text(take_number(p, pmin, sizeof pmin), DEGREE " and ");
    p = take_text(take_number(p, pmax, sizeof pmax), DEGREE " (amplitude ");
    p = take_text(take_number(p, amp, sizeof amp), DEGREE);
    free(text);
    ENSURE(p != NULL);
    double pwv = strtod(pw, NULL);
    ENSURE(csv_field(csv, pwv, "pitch_min[deg]", vmn, sizeof vmn) && csv_field(csv, pwv, "pitch_max[deg]", vmx, sizeof vmx));
    bad += !same_number("pitch_min at 24 rad/s", pmin, vmn) + !same_number("pitch_max at 24 rad/s", pmax, vmx);
    snprintf(s, sizeof s, "%.12g", (strtod(vmx, NULL) - strtod(vmn, NULL)) / 2.0);
    bad += !same_number("pitch amplitude at 24 rad/s", amp, s);
    ENSURE(bad == 0);
}

/* ---------------------------------------------------------------- why it moves */

/// The number of `NAME X UNIT` in a metrics listing, or NULL.
static const char *metric(const char *out, const char *name, const char *unit, char *buf, size_t n) {
    lines l = split_lines(out);
    const char *found = NULL;
    size_t nl = strlen(name), ul = strlen(unit);
    for (int i = 0; i < l.n && !found; i++) {
        const char *s = l.v[i];
        size_t len = strlen(s);
        if (len > nl + ul + 2 && !strncmp(s, name, nl) && s[nl] == ' ' && s[len - ul - 1] == ' ' &&
            !strcmp(s + len - ul, unit)) {
            snprintf(buf, n, "%.*s", (int)(len - ul - 1 - nl - 1), s + nl + 1);
            found = buf;
        }
    }
    lines_free(&l);
    return found;
}

AMPH_TEST(docs, readme_figure9_sentence_is_the_guide_s) {
    /* the README's tour quotes the guide's sentence on the Figure 9 peak
       (which docs.figure9_paragraph_is_the_demo_csv checks against the
       run): word for word, so that it cannot go stale on its own */
    ENSURE(use_doc("assets/docs/guide.md") == 0);
    char *guide = squeeze(g_doc->text);
    ENSURE(use_doc("README.md") == 0);
    char *readme_text = squeeze(g_doc->text);
    const char *a = strstr(guide, "The speed peaks at "), *b = a ? strstr(a, " frequencies") : NULL;
    ENSURE(a && b);
    char sentence[512];
    snprintf(sentence, sizeof sentence, "%.*s", (int)(b - a) + 12, a);
    const int same = strstr(readme_text, sentence) != NULL;
    if (!same) fprintf(stderr, "  README.md does not say, as the guide does: \"%s\"\n", sentence);
    free(guide);
    free(readme_text);
    ENSURE(same);
}

AMPH_TEST(docs, drive_table_is_the_runs) {
    ENSURE(use_doc("assets/docs/guide.md") == 0);
    /* each row of the "Why it moves" table, run as the README's command does
       it (set metrics.settle 15; run 30; metrics): speed in m/s and BL/s to
       the digits printed; then the drag asymmetry's bias of the paragraph */
    const lines *md = readme();
    int h = readme_find("| rotation | drag c_x,f / c_x,b | speed (m/s) | speed (BL/s) |", 0);
    ENSURE(h >= 0 && h + 2 < md->n && starts_with(md->v[h + 1], "|---"));
    const fences *fs = readme_fences();
    const fence *sh = NULL;
    for (int k = 0; k < fs->n && !sh; k++)
        if (fs->v[k].line > h && !strcmp(fs->v[k].info, "sh")) sh = &fs->v[k];
    ENSURE(sh != NULL);
    struct {
        double omega, fwd, back;
        char ms[64];
    } rows[8];
    int nrows = 0, bad = 0, command_shown = 0;
    for (int r = h + 2; r < md->n && md->v[r][0] == '|' && nrows < 8; r++, nrows++) {
        char cells[8][128], om[32], fwd[32], back[32], cmd[256], ms[64], bls[64];
        ENSURE(table_cells(md->v[r], cells, 8) == 4);
        const char *paren = strchr(cells[0], '(');
        ENSURE(paren && take_text(take_number(paren + 1, om, sizeof om), ")"));
        const char *q = take_text(take_number(cells[1], fwd, sizeof fwd), " / ");
        ENSURE(q && take_number(q, back, sizeof back));
        snprintf(cmd, sizeof cmd,
                 "set motor.omega %s; set foot.cx_fwd %s; set foot.cx_back %s; set metrics.settle 15; run 30; metrics",
                 om + (om[0] == '+'), fwd, back);
        char line[300];
        snprintf(line, sizeof line, "./build/amphibox -c \"%s\"", cmd);
        for (int i = 0; i < sh->body.n; i++) command_shown |= !strcmp(sh->body.v[i], line);
        char *out = NULL;
        int st = run_c(cmd, &out);
        int got = st == 0 && out && metric(out, "speed", "m/s", ms, sizeof ms) && metric(out, "speed", "BL/s", bls, sizeof bls);
        if (!got) fprintf(stderr, "%s:%d: %s: exit status %d, output:\n%s", doc_name(), r + 1, cmd, st, out ? out : "");
        char what[160];
        snprintf(what, sizeof what, "line %d, omega %s, drag %s / %s, speed (m/s)", r + 1, om, fwd, back);
        bad += !got || !same_number(what, cells[2], ms);
        snprintf(what, sizeof what, "line %d, omega %s, drag %s / %s, speed (BL/s)", r + 1, om, fwd, back);
        bad += !got || !same_number(what, cells[3], bls);
        free(out);
        rows[nrows].omega = strtod(om, NULL);
        rows[nrows].fwd = strtod(fwd, NULL);
        rows[nrows].back = strtod(back, NULL);
        snprintf(rows[nrows].ms, sizeof rows[nrows].ms, "%s", got ? ms : "nan");
    }
    ENSURE(nrows >= 2);
    if (!command_shown) fprintf(stderr, "%s:%d: the command shown is none of the table's runs\n", doc_name(), sh->line + 2);
    ENSURE(command_shown);

    /* "The drag asymmetry adds a forward bias of +0.008 to +0.011 m/s
       whichever way the eccentric turns": asymmetric minus symmetric drag at
       the same rotation */
    char *text = squeeze(g_doc->text);
    char lo[32], hi[32];
    const char *p = take_text(strstr(text, "adds a forward bias of "), "adds a forward bias of ");
    p = take_text(take_number(p, lo, sizeof lo), " to ");
    p = take_text(take_number(p, hi, sizeof hi), " m/s whichever way the eccentric turns");
    free(text);
    ENSURE(p != NULL);
    double bmin = 1e300, bmax = -1e300;
    int pairs = 0;
    for (int i = 0; i < nrows; i++)
        for (int j = 0; j < nrows; j++)
            if (rows[i].omega == rows[j].omega && rows[i].fwd != rows[i].back && rows[j].fwd == rows[j].back) {
                double bias = strtod(rows[i].ms, NULL) - strtod(rows[j].ms, NULL);
                bmin = fmin(bmin, bias);
                bmax = fmax(bmax, bias);
                pairs++;
            }
    char smin[64], smax[64];
    snprintf(smin, sizeof smin, "%.12g", bmin);
    snprintf(smax, sizeof smax, "%.12g", bmax);
    bad += pairs < 2 || !same_number("smallest drag bias (m/s)", lo, smin) || !same_number("largest drag bias (m/s)", hi, smax);
    ENSURE(bad == 0);
}

AMPH_TEST(docs, rounding_and_matching_helpers) {
    /* the test's own tools: halves away from zero on the printed digits, and
       the wall-clock pattern */
    char r[64];
    ENSURE(round_text("0.1845", 3, r, sizeof r) == 0 && !strcmp(r, "0.185"));
    ENSURE(round_text("0.184564059", 3, r, sizeof r) == 0 && !strcmp(r, "0.185"));
    ENSURE(round_text("-0.3500949", 2, r, sizeof r) == 0 && !strcmp(r, "-0.35"));
    ENSURE(round_text("-0.125", 2, r, sizeof r) == 0 && !strcmp(r, "-0.13"));
    ENSURE(round_text("0.0497393579", 3, r, sizeof r) == 0 && !strcmp(r, "0.050"));
    ENSURE(round_text("9.996", 2, r, sizeof r) == 0 && !strcmp(r, "10.00"));
    ENSURE(round_text("1.64146823e-05", 7, r, sizeof r) == 0 && !strcmp(r, "0.0000164"));
    ENSURE(round_text("-0.0004", 3, r, sizeof r) == 0 && !strcmp(r, "0.000"));
    ENSURE(round_text("33.1638277", 1, r, sizeof r) == 0 && !strcmp(r, "33.2"));
    ENSURE(round_text("2.5", 0, r, sizeof r) == 0 && !strcmp(r, "3"));
    ENSURE(round_text("abc", 2, r, sizeof r) < 0 && round_text("1.2.3", 2, r, sizeof r) < 0);
    ENSURE(same_number("t", "**0.390**", "0.390162679") && same_number("t", MINUS "0.0135", "-0.0135481"));
    g_quiet = 1;
    int differ = !same_number("t", "+0.0135", "-0.0135481") && !same_number("t", "0.184", "0.184564059") &&
                 !same_number("t", "-0.0135", "0.0135481");
    g_quiet = 0;
    ENSURE(same_number("t", "+0.0332", "0.0331638") && differ);
    ENSURE(line_matches("sweep: wrote x (81 points, 1.7 s wall)", "sweep: wrote x (81 points, 12.25 s wall)"));
    ENSURE(!line_matches("sweep: wrote x (81 points, 1.7 s wall)", "sweep: wrote x (80 points, 1.7 s wall)"));
    ENSURE(!line_matches("a 1.7 s wall", "a s wall"));
    ENSURE(line_matches("t = 10.000 s", "t = 10.000 s") && !line_matches("t = 10.000 s", "t = 10.001 s"));
    char *w[8];
    int n = split_words("./build/amphibox -c \"set a \\\"b\\\"; c\" 'x y' z\\ q", w, 8);
    ENSURE(n == 5);
    int ok = !strcmp(w[0], "./build/amphibox") && !strcmp(w[2], "set a \"b\"; c") && !strcmp(w[3], "x y") &&
             !strcmp(w[4], "z q");
    for (int i = 0; i < n; i++) free(w[i]);
    ENSURE(ok);
    ENSURE(split_words("./build/amphibox -c modes | head", w, 8) < 0);
    ENSURE(split_words("./build/amphibox -c \"$HOME\"", w, 8) < 0);
}

/* ---------------------------------------------------------------- constant torque */

#include "sweep.h"

/* A torque as the README writes it: 1.25e-4, 7e-5. */
static void torque_text(double v, char *out, size_t n) {
    int e = (int)floor(log10(v) + 1e-9);
    double m = v / pow(10.0, e);
    char mant[32];
    snprintf(mant, sizeof mant, "%.3f", m);
    char *end = mant + strlen(mant) - 1;
    while (*end == '0') *end-- = '\0';
    if (*end == '.') *end = '\0';
    snprintf(out, n, "%se%d", mant, e);
}

/* Runs torque.amph's sweep from motor.omega0 = w0 (5e-6 N*m steps, 0.25 ms). */
static int torque_sweep(double w0, amph_sweep_result *res) {
    amph_spec m;
    amph_spec_default(&m);
    m.motor_mode = AMPH_MOTOR_TORQUE;
    m.dt = 2.5e-4;
    m.motor_omega0 = w0;
    amph_sweep_def def = amph_sweep_default_def();
    def.param = amph_param_find("motor.torque");
    def.from = 4e-5, def.to = 2e-4, def.step = 5e-6;
    amph_err e;
    int rc = amph_sweep_run(&m, &def, res, &e);
    if (rc != 0) fprintf(stderr, "  torque sweep: %s\n", e.msg);
    return rc;
}

static int says(const char *text, const char *phrase) {
    if (strstr(text, phrase)) return 1;
    fprintf(stderr, "  %s does not say \"%s\"\n", doc_name(), phrase);
    return 0;
}

AMPH_TEST(docs, torque_paragraph_is_torque_amph) {
    ENSURE(use_doc("assets/docs/model.md") == 0);
    /* The "Constant torque" paragraph, from the two sweeps of
       assets/scripts/torque.amph: the last torque that stalls, the first
       that runs away, and the ranges they reach. */
    ENSURE(readme()->n > 0);
    char *text = squeeze(g_doc->text);
    amph_sweep_result rest, spun;
    ENSURE(torque_sweep(0.0, &rest) == 0 && torque_sweep(30.0, &spun) == 0);
    ENSURE(says(text, "sweeps 4e-5 to 2e-4 N·m in steps of 5e-6 N·m at a step of 0.25 ms"));
    /* from rest: no turn up to some torque, a runaway from the next */
    size_t k = 0;
    while (k < rest.n && fabs(rest.m[k].omega_mean) < 1.0) k++;
    ENSURE(k > 0 && k < rest.n);
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = k; i < rest.n; i++) lo = fmin(lo, rest.m[i].omega_mean), hi = fmax(hi, rest.m[i].omega_mean);
    char a[32], b[32], phrase[256];
    torque_text(rest.x[k - 1], a, sizeof a);
    torque_text(rest.x[k], b, sizeof b);
    snprintf(phrase, sizeof phrase, "up to %s N·m the eccentric never completes a turn", a);
    ENSURE(says(text, phrase));
    snprintf(phrase, sizeof phrase, "from %s N·m it does and runs away to %.0f–%.0f rad/s", b, lo, hi);
    ENSURE(says(text, phrase));
    /* spun up: stalls, one torque caught at the resonance, then a runaway */
    k = 0;
    while (k < spun.n && fabs(spun.m[k].omega_mean) < 1.0) k++;
    ENSURE(k > 0 && k + 1 < spun.n);
    torque_text(spun.x[k - 1], a, sizeof a);
    snprintf(phrase, sizeof phrase, "up to %s N·m it stalls", a);
    ENSURE(says(text, phrase));
    torque_text(spun.x[k], a, sizeof a);
    snprintf(phrase, sizeof phrase, "at %s N·m it is caught at the resonance, %.1f rad/s, where the robot swims at %.2f BL/s",
             a, spun.m[k].omega_mean, spun.m[k].speed_bl);
    ENSURE(says(text, phrase));
    ENSURE_RANGE(spun.m[k].omega_mean, 33.0, 36.0);
    double wlo = INFINITY, whi = -INFINITY, vlo = INFINITY, vhi = -INFINITY;
    for (size_t i = k + 1; i < spun.n; i++) {
        wlo = fmin(wlo, spun.m[i].omega_mean), whi = fmax(whi, spun.m[i].omega_mean);
        vlo = fmin(vlo, spun.m[i].speed_bl), vhi = fmax(vhi, spun.m[i].speed_bl);
    }
    torque_text(spun.x[k + 1], a, sizeof a);
    snprintf(phrase, sizeof phrase,
             "from %s N·m it breaks free and runs away to %.0f–%.0f rad/s, and the robot slows to %.2f–%.2f BL/s", a,
             wlo, whi, vlo, vhi);
    ENSURE(says(text, phrase));
    amph_sweep_result_free(&rest);
    amph_sweep_result_free(&spun);
    free(text);
}

/* ---------------------------------------------------------------- the ground sweep */

#include "csv.h"

/// The words of a console line, split at spaces (no quotes: a sweep's).
static int plain_words(const char *s, char w[][128], int max) {
    int n = 0;
    while (*s && n < max) {
        s += strspn(s, " ");
        size_t len = strcspn(s, " ");
        if (!len) break;
        snprintf(w[n++], 128, "%.*s", (int)len, s);
        s += len;
    }
    return n;
}

/// 1 when two sweep command texts are the same sweep: word for word, a
/// number equal to a number however it is written ("3.9270", "3.927"), and
/// the `out FILE` words left out of both.
static int same_sweep(const char *a, const char *b) {
    char wa[64][128], wb[64][128];
    int na = plain_words(a, wa, 64), nb = plain_words(b, wb, 64);
    if (na >= 2 && !strcmp(wa[na - 2], "out")) na -= 2;
    if (nb >= 2 && !strcmp(wb[nb - 2], "out")) nb -= 2;
    if (na != nb) return 0;
    for (int i = 0; i < na; i++) {
        if (!strcmp(wa[i], wb[i])) continue;
        /* a list: each of its values as numbers */
        char *pa = wa[i], *pb = wb[i];
        for (;;) {
            char *ea, *eb;
            double x = strtod(pa, &ea), y = strtod(pb, &eb);
            if (ea == pa || eb == pb || x != y) return 0;
            if (*ea != *eb) return 0;
            if (!*ea) break;
            if (*ea != ',') return 0;
            pa = ea + 1, pb = eb + 1;
        }
    }
    return 1;
}

/// The row of csv whose two key columns hold x and y (as numbers), or -1.
static long find_row(const amph_csv *csv, int kx, int ky, double x, double y) {
    for (size_t r = 0; r < csv->nrows; r++)
        if (strtod(amph_csv_cell(csv, r, kx), NULL) == x && strtod(amph_csv_cell(csv, r, ky), NULL) == y)
            return (long)r;
    return -1;
}

/// Runs the program on `cmd` (-c) in a fresh folder, whose sweep writes
/// spot.csv, and reads that into *spot; its output into *out (free it). 1
/// when both worked, else 0 with what happened on stderr.
static int spot_sweep(const char *cmd, amph_csv *spot, char **out) {
    char dir[64];
    if (make_workdir(dir, sizeof dir) != 0) return 0;
    char *args[2] = {"-c", (char *)cmd};
    *out = NULL;
    int status = run_in(dir, args, 2, NULL, out);
    char spot_path[128];
    snprintf(spot_path, sizeof spot_path, "%s/spot.csv", dir);
    amph_err e;
    int got = status == 0 && amph_csv_read(spot_path, spot, &e) == 0;
    remove_workdir(dir);
    if (!got) fprintf(stderr, "  the spot sweep: exit status %d: %s", status, *out ? *out : "");
    return got;
}

AMPH_TEST(docs, ground_sweep_is_the_committed_csv) {
    /* assets/scripts/ground_sweep.amph costs about 22 CPU-s, so the suite
       does not run it whole; assets/data/ground.csv is its output. (1) The
       copy's provenance is the script's set-up and sweep: the set-up run
       again writes the same record; (2) six of its points, run again now
       from that set-up, give the copy's rows, every cell as printed (each
       point is a fresh world: study.grid_and_list_rows_are_single_sweeps_rows);
       (3) the guide's figures are the copy's ensemble means. */
    ENSURE(use_doc("assets/docs/guide.md") == 0);
    amph_csv csv;
    amph_err e;
    ENSURE(amph_csv_read(AMPH_SOURCE_DIR "/assets/data/ground.csv", &csv, &e) == 0);
    amph_prov prov;
    ENSURE(csv.provenance && amph_prov_parse(csv.provenance, "assets/data/ground.csv", &prov, &e) == 0);
    ENSURE(prov.commands != NULL);
    const char *sweep_at = strstr(prov.commands, "sweep ");
    ENSURE(sweep_at != NULL);
    /* the script: its set-up lines and its sweep */
    char *script = slurp(AMPH_SOURCE_DIR "/assets/scripts/ground_sweep.amph");
    ENSURE(script != NULL);
    lines sl = split_lines(script);
    char setup[2048] = "", sweep[1024] = "";
    for (int i = 0; i < sl.n; i++) {
        const char *l = sl.v[i];
        if (!l[0] || l[0] == '#') continue;
        if (starts_with(l, "sweep ")) {
            snprintf(sweep, sizeof sweep, "%s", l);
            break;
        }
        size_t len = strlen(setup);
        snprintf(setup + len, sizeof setup - len, "%s; ", l);
    }
    ENSURE(sweep[0] != '\0');
    ENSURE(same_sweep(sweep, sweep_at));
    /* the sweep's settle and measure, and six of its points */
    char w[64][128];
    int nw = plain_words(sweep, w, 64);
    const char *settle = NULL, *measure = NULL;
    for (int i = 0; i + 1 < nw; i++) {
        if (!strcmp(w[i], "settle")) settle = w[i + 1];
        if (!strcmp(w[i], "measure")) measure = w[i + 1];
    }
    ENSURE(settle && measure);
    char cmd[4096];
    snprintf(cmd, sizeof cmd, "%ssweep motor.omega 38,42,51 rotor.angle0 0.7854,3.927 settle %s measure %s out spot.csv",
             setup, settle, measure);
    amph_csv spot;
    char *out;
    const int got = spot_sweep(cmd, &spot, &out);
    free(out);
    ENSURE(got);
    /* (1) the same set-up, recorded the same way */
    amph_prov sp;
    ENSURE(spot.provenance && amph_prov_parse(spot.provenance, "spot.csv", &sp, &e) == 0 && sp.commands);
    const char *sp_sweep = strstr(sp.commands, "sweep ");
    ENSURE(sp_sweep && sp_sweep - sp.commands == sweep_at - prov.commands &&
           !strncmp(sp.commands, prov.commands, (size_t)(sweep_at - prov.commands)));
    /* (2) each spot row is the copy's */
    ENSURE(spot.ncols == csv.ncols && spot.nrows == 6);
    for (int k = 0; k < csv.ncols; k++) ENSURE(!strcmp(spot.names[k], csv.names[k]));
    const int kw = amph_csv_column(&csv, "motor.omega", &e), ka = amph_csv_column(&csv, "rotor.angle0", &e),
              kb = amph_csv_column(&csv, "speed[BL/s]", &e);
    ENSURE(kw >= 0 && ka >= 0 && kb >= 0);
    int differ = 0;
    for (size_t r = 0; r < spot.nrows; r++) {
        long c = find_row(&csv, kw, ka, strtod(amph_csv_cell(&spot, r, kw), NULL), strtod(amph_csv_cell(&spot, r, ka), NULL));
        ENSURE(c >= 0);
        for (int k = 0; k < csv.ncols; k++)
            if (strcmp(amph_csv_cell(&spot, r, k), amph_csv_cell(&csv, (size_t)c, k)) != 0) {
                fprintf(stderr, "  assets/data/ground.csv:%d: %s is %s; run again now it is %s (run the script again)\n",
                        csv.line[c], csv.names[k], amph_csv_cell(&csv, (size_t)c, k), amph_csv_cell(&spot, r, k));
                differ++;
            }
    }
    ENSURE(differ == 0);
    /* (3) the figures: the mean over start angles at each speed */
    double omega[64], mean[64], lo[64], hi[64];
    int n = 0, count[64] = {0};
    for (size_t r = 0; r < csv.nrows; r++) {
        double x = strtod(amph_csv_cell(&csv, r, kw), NULL), v = strtod(amph_csv_cell(&csv, r, kb), NULL);
        int i = 0;
        while (i < n && omega[i] != x) i++;
        ENSURE(i < 64);
        if (i == n) omega[n] = x, mean[n] = 0.0, lo[n] = INFINITY, hi[n] = -INFINITY, n++;
        mean[i] += v, count[i]++, lo[i] = fmin(lo[i], v), hi[i] = fmax(hi[i], v);
    }
    ENSURE(n == 41 && csv.nrows == 328);
    for (int i = 0; i < n; i++) mean[i] /= count[i];
    /* a start angle walks when it makes 0.05 BL/s */
    const double walks = 0.05;
    int first = 0, peak = 0, all = -1;
    while (first < n && !(hi[first] > walks)) first++;
    for (int i = 0; i < n; i++) if (mean[i] > mean[peak]) peak = i;
    for (int i = first; i < n && all < 0; i++) if (lo[i] > walks) all = i;
    ENSURE(first > 0 && all > first && peak > all && peak + 1 < n);
    double creep = 0.0;
    for (int i = 0; i < first; i++) creep = fmax(creep, fabs(mean[i]));
    int dip = peak + 1;
    for (int i = peak + 1; i < n; i++) if (mean[i] < mean[dip]) dip = i;
    const double spread = fmax(hi[peak] - mean[peak], mean[peak] - lo[peak]);
    char *text = squeeze(g_doc->text);
    char phrase[256];
    snprintf(phrase, sizeof phrase, "Below %g rad/s nothing walks", omega[first]);
    ENSURE(says(text, phrase));
    snprintf(phrase, sizeof phrase, "It creeps back by under %.3f BL/s", ceil(creep * 1000.0) / 1000.0);
    ENSURE(says(text, phrase));
    snprintf(phrase, sizeof phrase, "%g" EN_DASH "%g rad/s is the threshold", omega[first], omega[all - 1]);
    ENSURE(says(text, phrase));
    snprintf(phrase, sizeof phrase, "The peak is %.3f BL/s at %g rad/s** (%.3f at %g)", mean[peak], omega[peak],
             mean[peak + 1], omega[peak + 1]);
    ENSURE(says(text, phrase));
    snprintf(phrase, sizeof phrase, "speed lies within \xc2\xb1%.2f BL/s of the mean", spread);
    ENSURE(says(text, phrase));
    snprintf(phrase, sizeof phrase, "A dip to %.3f BL/s at %g rad/s**, then %.3f at %g", mean[dip], omega[dip],
             mean[n - 1], omega[n - 1]);
    ENSURE(says(text, phrase));
    free(text);
    lines_free(&sl);
    free(script);
    amph_prov_free(&sp);
    amph_prov_free(&prov);
    amph_csv_free(&spot);
    amph_csv_free(&csv);
}

/// The cell of csv's row r in the column named `name` as a number (NaN
/// where there is none).
static double cell_number(const amph_csv *csv, size_t r, const char *name) {
    amph_err e;
    const int k = amph_csv_column(csv, name, &e);
    return k < 0 ? NAN : strtod(amph_csv_cell(csv, r, k), NULL);
}

AMPH_TEST(docs, transitions_map_is_the_committed_csv) {
    /* assets/scripts/transitions.amph costs about 7 CPU-minutes, so the
       suite does not run it whole; assets/data/transitions_to_ground_*.csv
       are its output. Two points of the paper model's map are run again
       from the copy's own record, each in a fresh world as its sweep ran
       it: the D at 45 rad/s crosses a 1 degree shore (its hind foot out of
       the water past the shore line within 150 s) and stalls on a 3 degree
       one, as the map says, and each row is the copy's, every cell as
       printed. The shore line and the time are what cross_t says: the hind
       foot at 10 m (the pool's far edge), 1 m from where it started. */
    amph_csv csv;
    amph_err e;
    ENSURE(amph_csv_read(AMPH_SOURCE_DIR "/assets/data/transitions_to_ground_paper.csv", &csv, &e) == 0);
    amph_prov prov;
    ENSURE(csv.provenance && amph_prov_parse(csv.provenance, "transitions_to_ground_paper.csv", &prov, &e) == 0);
    ENSURE(prov.commands != NULL);
    const char *sweep_at = strstr(prov.commands, "sweep ");
    ENSURE(sweep_at != NULL && strstr(sweep_at, " with cross_t") != NULL);
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "%.*ssweep foot.shape d shore.angle 1deg,3deg motor.omega 45 rotor.angle0 0 settle 0 measure 150 with "
             "cross_t out spot.csv; set robot.x0 9; set shore.angle 1deg; set motor.omega 45; run 150; where",
             (int)(sweep_at - prov.commands), prov.commands);
    amph_csv spot;
    char *out;
    ENSURE(spot_sweep(cmd, &spot, &out));
    ENSURE(spot.nrows == 2 && spot.ncols == csv.ncols);
    for (int k = 0; k < csv.ncols; k++) ENSURE(!strcmp(spot.names[k], csv.names[k]));
    const int ks = amph_csv_column(&csv, "foot.shape", &e), ka = amph_csv_column(&csv, "shore.angle", &e),
              kw = amph_csv_column(&csv, "motor.omega", &e), kr = amph_csv_column(&csv, "rotor.angle0", &e);
    ENSURE(ks >= 0 && ka >= 0 && kw >= 0 && kr >= 0);
    for (size_t r = 0; r < spot.nrows; r++) {
        long c = -1;
        for (size_t i = 0; i < csv.nrows && c < 0; i++) {
            int same = 1;
            for (int k = 0; k < 4; k++) {
                const int col = (int[]){ks, ka, kw, kr}[k];
                same &= strtod(amph_csv_cell(&csv, i, col), NULL) == strtod(amph_csv_cell(&spot, r, col), NULL);
            }
            if (same) c = (long)i;
        }
        ENSURE(c >= 0);
        for (int k = 0; k < csv.ncols; k++) {
            if (strcmp(amph_csv_cell(&spot, r, k), amph_csv_cell(&csv, (size_t)c, k)) != 0)
                fprintf(stderr, "  row %zu, %s: %s now, %s in the copy\n", r, csv.names[k], amph_csv_cell(&spot, r, k),
                        amph_csv_cell(&csv, (size_t)c, k));
            ENSURE(!strcmp(amph_csv_cell(&spot, r, k), amph_csv_cell(&csv, (size_t)c, k)));
        }
    }
    /* the 1 degree shore crossed, the 3 degree one did not */
    const double t1 = cell_number(&spot, 0, "cross_t"), t3 = cell_number(&spot, 1, "cross_t");
    ENSURE(isfinite(t1) && t1 > 10.0 && t1 < 150.0);
    ENSURE(isnan(t3));
    /* the same run, watched: at the end its hind foot is past 10 m, out of
       the water */
    ENSURE(out && strstr(out, "hind foot: x 1") && strstr(strstr(out, "hind foot:"), "out of the water"));
    const char *hx = strstr(out, "hind foot: x ");
    ENSURE(hx && strtod(hx + 13, NULL) > 10.0);
    free(out);
    amph_csv_free(&spot);
    amph_csv_free(&csv);
    amph_prov_free(&prov);
}
