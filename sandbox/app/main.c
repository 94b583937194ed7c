// SPDX-License-Identifier: MIT
// amphibox — the program: runs scripts and command strings in the order
// given, then (with -i, or with no argument on a terminal) a REPL.
//
//   amphibox [SCRIPT.amph ...] [-c "COMMANDS"] [-i]
//
// Exit status: 0 on success, 1 when a command fails, 2 on a usage error.
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amph_export.h"
#include "app.h"
#include "console.h"
#include "rerun.h"
#include "file_sink.h"
#include "repl.h"

/* One option's help: "  FLAG ARG" in a column of 16, its doc wrapped at 80. */
static void usage_option(FILE *f, const amph_app_option *o) {
    char head[64];
    snprintf(head, sizeof head, "  %s%s%s", o->flag, o->flag[0] && o->arg[0] && o->arg[0] != '[' ? " " : "", o->arg);
    fputs(head, f);
    size_t col = strlen(head);
    if (col > 15) {
        fputs("\n", f);
        col = 0;
    }
    for (; col < 16; col++) fputc(' ', f);
    for (const char *w = o->doc; *w;) {
        size_t n = strcspn(w, " ");
        if (col > 16 && col + 1 + n > 80) {
            fputs("\n                ", f);
            col = 16;
        } else if (col > 16) {
            fputc(' ', f);
            col++;
        }
        fwrite(w, 1, n, f);
        col += n;
        w += n;
        while (*w == ' ') w++;
    }
    fputc('\n', f);
}

static void usage(FILE *f) {
    fputs("usage: amphibox [SCRIPT.amph ...] [-c \"COMMANDS\"] [-i]\n"
          "\n"
          "A planar sandbox of the vibration-driven amphibious robot.\n"
          "Scripts and -c strings run in the order given; a script stops at its first error.\n"
          "\n",
          f);
    size_t n;
    const amph_app_option *o = amph_app_options(&n);
    for (size_t i = 0; i < n; i++) usage_option(f, &o[i]);
    fputs("\nType 'help' in the console for the commands, 'list' for the parameters.\n", f);
}

/// Reads all of standard input into a new string (NULL on error).
/// Reads all of standard input into a new string; NULL, with the reason in
/// why, when it cannot be read, holds a NUL byte or passes 64 MiB (as much as
/// `source` reads).
static char *read_stdin(const char **why) {
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    *why = "out of memory";
    while (buf) {
        if (len + 1 >= cap) {
            if (cap >= (64u << 20)) {
                *why = "it is larger than 64 MiB";
                break;
            }
            char *nb = realloc(buf, cap * 2);
            if (!nb) break;
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + len, 1, cap - 1 - len, stdin);
        len += got;
        if (got == 0) {
            if (ferror(stdin)) {
                *why = strerror(errno ? errno : EIO);
                break;
            }
            buf[len] = '\0';
            if (memchr(buf, '\0', len)) {
                *why = "it holds a NUL byte (not a text script)";
                break;
            }
            return buf;
        }
    }
    free(buf);
    return NULL;
}

static int run_stdin(amph_console *c) {
    const char *why;
    char *text = read_stdin(&why);
    if (!text) {
        fprintf(stderr, "amphibox: cannot read standard input: %s\n", why);
        return -1;
    }
    int rc = amph_console_exec(c, text, "<stdin>");
    free(text);
    return rc;
}

typedef struct action {
    int kind; /* 's': script, 'c': command string */
    const char *text;
} action;

/* The parameter tables (physics, then view) as Markdown (assets/docs/reference.md
   holds a copy; a test checks that the two agree). */
static void print_params_markdown(const amph_console *c, FILE *f) {
    fprintf(f, "| name | default | unit | range | typical | meaning |\n|---|---|---|---|---|---|\n");
    for (size_t i = 0; i < amph_console_param_count(c); i++) {
        const amph_param *p = amph_console_param_at(c, i);
        /* a foot's rows once, as foot.X; foot.front.X and foot.hind.X set one foot */
        if (amph_console_param_is_physics(p) && amph_param_foot_of(p) >= 0) continue;
        char val[64], range[128], typical[80];
        amph_param_format_number(p, p->def, val, sizeof val);
        amph_param_format_range(p, range, sizeof range);
        amph_param_format_typical(p, typical, sizeof typical);
        for (char *ch = range; *ch; ch++)
            if (*ch == '|') *ch = '/';
        const char *when = amph_param_takes_effect(p);
        fprintf(f, "| `%s` | %s | %s | %s | %s | %s%s%s%s%s |\n", p->name, val, p->unit, range, typical, p->doc,
                p->offset2 ? "; `foot.front.*`, `foot.hind.*` set one foot" : "", when[0] ? " (" : "", when,
                when[0] ? ")" : "");
    }
}

/* 1, with one line on stderr, when what was printed did not all reach
   standard output (a full disk, /dev/full, a closed pipe). `printed`: the
   errno that printing left (0 when cleared before it), which names the
   cause when a write failed before the last flush (a page longer than
   stdio's buffer), where the flush itself sets none. */
static int stdout_failed(int printed) {
    errno = 0;
    if (fflush(stdout) == 0 && !ferror(stdout)) return 0;
    const int e = errno ? errno : printed ? printed : EIO;
    fprintf(stderr, "amphibox: cannot write standard output: %s\n", strerror(e));
    return 1;
}

int main(int argc, char **argv) {
    amph_file_sink_clean_on_signals();
    /* amphibox merge OUT.csv SHARD.csv...: the console's merge command */
    char *merge_cmd = NULL, *rerun_cmd = NULL;
    const char *rerun_path = NULL, *rerun_out = NULL;
    if (argc >= 2 && !strcmp(argv[1], "merge")) {
        size_t need = 8;
        for (int i = 2; i < argc; i++) need += strlen(argv[i]) * 2 + 3;
        merge_cmd = malloc(need);
        if (!merge_cmd) return 1;
        size_t len = (size_t)sprintf(merge_cmd, "merge");
        for (int i = 2; i < argc; i++) {
            merge_cmd[len++] = ' ', merge_cmd[len++] = '"';
            for (const char *q = argv[i]; *q; q++) {
                if (*q == '"' || *q == '\\') merge_cmd[len++] = '\\';
                merge_cmd[len++] = *q;
            }
            merge_cmd[len++] = '"';
        }
        merge_cmd[len] = '\0';
        argc = 1;
    }
    action *acts = calloc((size_t)argc + 1, sizeof *acts);
    if (!acts) {
        fprintf(stderr, "amphibox: out of memory\n");
        return 1;
    }
    int nacts = 0, interactive = 0, options_done = 0;
    if (merge_cmd) acts[nacts++] = (action){'c', merge_cmd};
    double progress_every = 0.0; /* > 0: --progress, lines every this many seconds */
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!options_done && a[0] == '-' && a[1] != '\0') {
            if (!strcmp(a, "--")) {
                options_done = 1;
            } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
                usage(stdout);
                free(acts);
                return 0;
            } else if (!strcmp(a, "--version")) {
                printf("amphibox %s%s\n", amph_version(), amph_app_has_renderer() ? "" : " (no renderer)");
                free(acts);
                return 0;
            } else if (!strcmp(a, "--params-md")) {
                amph_console *pc = amph_console_create(NULL, NULL);
                if (!pc) {
                    fprintf(stderr, "amphibox: out of memory\n");
                    free(acts);
                    return 1;
                }
                errno = 0;
                print_params_markdown(pc, stdout);
                const int printed = errno;
                amph_console_destroy(pc);
                free(acts);
                return stdout_failed(printed);
            } else if (!strcmp(a, "--commands-md")) {
                /* the command rows every module of this build registers, as
                   Markdown (assets/docs/reference.md holds the full build's) */
                amph_err err = {{0}};
                amph_console *cc = amph_app_console_create(NULL, NULL, &err);
                if (!cc) {
                    fprintf(stderr, "amphibox: %s\n", err.msg);
                    free(acts);
                    return 1;
                }
                errno = 0;
                printf("| command | arguments | what it does | where, and what it touches |\n|---|---|---|---|\n");
                for (size_t k = 0; k < amph_console_command_count(cc); k++) {
                    const amph_command *cmd = amph_console_command_at(cc, k);
                    if (!cmd) continue;
                    printf("| `%s` | ", cmd->name);
                    /* a usage may hold '|' (alternatives): escaped for the table */
                    for (const char *u = cmd->usage ? cmd->usage : ""; *u; u++) {
                        if (*u == '|') putchar('\\');
                        putchar(*u);
                    }
                    char what[160];
                    printf(" | %s | %s |\n", cmd->doc, amph_command_flags_text(cmd->flags, what, sizeof what));
                }
                const int printed = errno;
                amph_console_destroy(cc);
                free(acts);
                return stdout_failed(printed);
            } else if (!strcmp(a, "--man")) {
                int amph_manpage_write(FILE *f); /* manpage.c: amphibox(1) in roff */
                free(acts);
                return amph_manpage_write(stdout) != 0;
            } else if (!strcmp(a, "-i")) {
                interactive = 1;
            } else if (!strcmp(a, "--rerun") || !strcmp(a, "--out")) {
                const char **to = a[2] == 'r' ? &rerun_path : &rerun_out;
                if (i + 1 >= argc || *to) {
                    fprintf(stderr, "amphibox: %s needs one file (see --help)\n", a);
                    free(acts);
                    return 2;
                }
                *to = argv[++i];
            } else if (!strcmp(a, "--progress") || !strncmp(a, "--progress=", 11)) {
                char *end = NULL;
                progress_every = a[10] == '=' ? strtod(a + 11, &end) : 5.0;
                if (a[10] == '=' && (end == a + 11 || *end || !(progress_every > 0.0) || progress_every > 86400.0)) {
                    fprintf(stderr, "amphibox: --progress=%s: want a number of seconds in (0, 86400]\n", a + 11);
                    free(acts);
                    return 2;
                }
            } else if (!strcmp(a, "-c")) {
                if (i + 1 >= argc) {
                    fprintf(stderr, "amphibox: -c needs a command string (see --help)\n");
                    free(acts);
                    return 2;
                }
                acts[nacts++] = (action){'c', argv[++i]};
            } else {
                fprintf(stderr, "amphibox: unknown option '%s' (see --help)\n", a);
                free(acts);
                return 2;
            }
            continue;
        }
        acts[nacts++] = (action){'s', a};
    }

    if ((rerun_out && !rerun_path) || (rerun_path && (nacts > 0 || interactive))) {
        fprintf(stderr, "amphibox: %s\n", rerun_out && !rerun_path ? "--out goes with --rerun FILE"
                                                                 : "--rerun runs a file's record alone: no scripts, -c or -i with it");
        free(acts);
        return 2;
    }
    amph_err cerr = {{0}};
    /* a file made again goes to standard output: the console's notes to stderr */
    amph_console *c = amph_app_console_create(rerun_path ? stderr : stdout, stderr, &cerr);
    if (!c) {
        fprintf(stderr, "amphibox: %s\n", cerr.msg);
        free(acts);
        return 1;
    }
    if (rerun_path && !rerun_out && amph_output_check_extension(rerun_path, ".csv", "", NULL) != 0) {
        fprintf(stderr, "amphibox: --rerun: '%s' is not a CSV: give --out FILE for what it makes again\n",
                rerun_path);
        amph_console_destroy(c);
        free(acts);
        return 2;
    }
    if (rerun_path) {
        if (!(rerun_cmd = amph_rerun_commands(c, rerun_path, &cerr))) {
            fprintf(stderr, "amphibox: --rerun: %s\n", cerr.msg);
            amph_console_destroy(c);
            free(acts);
            return 2;
        }
        amph_console_set_data_out(c, stdout);
        amph_console_redirect_outputs(c, rerun_out ? rerun_out : "-");
        acts[nacts++] = (action){'c', rerun_cmd};
    }
    /* progress on a terminal by default; as lines on request (a log) */
    if (progress_every > 0.0)
        amph_console_set_progress(c, AMPH_PROGRESS_LINES, progress_every);
    else if (isatty(STDERR_FILENO))
        amph_console_set_progress(c, AMPH_PROGRESS_TTY, 0.25);
    int status = 0;
    if (nacts == 0 && !interactive) {
        if (isatty(STDIN_FILENO))
            interactive = 1;
        else
            status = run_stdin(c) != 0;
    }
    for (int i = 0; i < nacts && !status && !amph_console_quit_requested(c); i++) {
        if (acts[i].kind == 'c') {
            status = amph_console_exec(c, acts[i].text, "-c") != 0;
        } else if (!strcmp(acts[i].text, "-")) {
            status = run_stdin(c) != 0;
        } else {
            amph_err err = {{0}};
            int rc = amph_console_source(c, acts[i].text, &err);
            if (rc == -1) fprintf(stderr, "amphibox: %s\n", err.msg);
            status = rc != 0;
        }
    }
    if (!status && interactive && !amph_console_quit_requested(c)) {
        if (isatty(STDIN_FILENO))
            printf("amphibox %s: 'help' lists the commands, 'list' the parameters, Ctrl-D or 'quit' ends.\n",
                   amph_version());
        status = amph_repl(c, "amphibox> ") != 0;
    }
    {
        /* also after a failure: a clip left recording is finished and kept */
        amph_err err = {{0}};
        if (amph_console_finish(c, &err) != 0) {
            fprintf(stderr, "amphibox: %s\n", err.msg);
            status = 1;
        }
    }
    if (!status) status = stdout_failed(0);
    amph_console_destroy(c);
    free(acts);
    free(merge_cmd);
    free(rerun_cmd);
    return status;
}
