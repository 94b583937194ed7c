// SPDX-License-Identifier: MIT
// amphibox — the REPL: readline, history and completion. The only globals of
// the program live here, because readline's completion callback takes no
// user pointer.
#include "repl.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>

#include <strings.h>
#include <unistd.h>

#include <readline/history.h>
#include <readline/readline.h>

/// Lines kept in the history file.
#define HISTORY_LINES 1000

/* The console being completed for, and the candidates for the word being
   completed (readline callback state). */
static amph_console *g_console;
static char **g_cands;
static size_t g_ncands, g_capcands;

static void cands_clear(void) {
    for (size_t i = 0; i < g_ncands; i++) free(g_cands[i]);
    g_ncands = 0;
}

static void cands_add_n(const char *s, size_t n) {
    if (g_ncands == g_capcands) {
        size_t cap = g_capcands ? 2 * g_capcands : 64;
        char **nc = realloc(g_cands, cap * sizeof *nc);
        if (!nc) return;
        g_cands = nc;
        g_capcands = cap;
    }
    char *d = malloc(n + 1);
    if (!d) return;
    memcpy(d, s, n);
    d[n] = '\0';
    g_cands[g_ncands++] = d;
}

static void cands_add(const char *s) { cands_add_n(s, strlen(s)); }

static void add_commands(void) {
    for (size_t i = 0; i < amph_console_command_count(g_console); i++)
        cands_add(amph_console_command_at(g_console, i)->name);
}

static void add_params(void) {
    for (size_t i = 0; i < amph_console_param_count(g_console); i++)
        cands_add(amph_console_param_at(g_console, i)->name);
}

/// Choice names of an enum ("speed", "torque"), or on/off for a bool.
static void add_choices(const amph_param *p) {
    if (!p) return;
    if (p->kind == AMPH_BOOL) {
        cands_add("on");
        cands_add("off");
        return;
    }
    if (p->kind != AMPH_ENUM) return;
    const char *c = p->choices;
    for (;;) {
        const char *bar = strchr(c, '|');
        cands_add_n(c, bar ? (size_t)(bar - c) : strlen(c));
        if (!bar) break;
        c = bar + 1;
    }
}

static char *generate(const char *text, int state) {
    static size_t next;
    static size_t len;
    if (state == 0) {
        next = 0;
        len = strlen(text);
    }
    while (next < g_ncands) {
        const char *s = g_cands[next++];
        if (strncmp(s, text, len) == 0) return strdup(s);
    }
    return NULL;
}

/// Splits the current command (after the last ';') before `start` into words.
static int words_before(int start, char words[][96], int maxw) {
    int from = 0, inq = 0;
    for (int i = 0; i < start; i++) {
        char ch = rl_line_buffer[i];
        if (ch == '"') inq = !inq;
        if (ch == ';' && !inq) from = i + 1;
    }
    int n = 0, i = from;
    while (i < start && n < maxw) {
        while (i < start && (rl_line_buffer[i] == ' ' || rl_line_buffer[i] == '\t')) i++;
        if (i >= start) break;
        int k = 0;
        while (i < start && rl_line_buffer[i] != ' ' && rl_line_buffer[i] != '\t') {
            if (k < 95) words[n][k++] = rl_line_buffer[i];
            i++;
        }
        words[n][k] = '\0';
        n++;
    }
    return n;
}

static char **complete(const char *text, int start, int end) {
    (void)end;
    char w[16][96];
    int k = words_before(start, w, 16);
    int files = 0;
    cands_clear();
    if (k == 0) {
        add_commands();
        add_params();
    } else {
        const amph_command *cmd = amph_console_command_find(g_console, w[0]);
        const amph_param *bare = amph_console_param_find(g_console, w[0]);
        if (bare && k == 1) {
            add_choices(bare);
        } else if (cmd && k == 1) {
            if (cmd->arg == AMPH_ARG_PARAM) add_params();
            if (cmd->arg == AMPH_ARG_NAME) {
                add_commands();
                add_params();
            }
            if (cmd->arg == AMPH_ARG_FILE) files = 1;
        } else if (cmd && strcmp(cmd->name, "set") == 0 && k == 2) {
            add_choices(amph_console_param_find(g_console, w[1]));
        } else if (cmd && strcmp(cmd->name, "sweep") == 0) {
            if (k == 2 || k == 3) {
                const amph_param *p = amph_console_param_find(g_console, w[1]);
                if (p && p->kind == AMPH_ENUM) add_choices(p);
            } else if (k >= 5 && (k - 5) % 2 == 0) {
                cands_add("settle");
                cands_add("measure");
                cands_add("out");
                cands_add("threads");
            } else if (k >= 6 && strcmp(w[k - 1], "out") == 0) {
                files = 1;
            }
        }
    }
    rl_attempted_completion_over = !files;
    if (files) return NULL; /* readline's own file-name completion */
    rl_completion_append_character = ' ';
    char **m = rl_completion_matches(text, generate);
    /* A parameter prefix such as "foot." goes on without a space. */
    if (m && m[0] && m[1]) rl_completion_append_character = '\0';
    return m;
}

static char *history_path(void) {
    const char *home = getenv("HOME");
    if (!home || !home[0]) return NULL;
    size_t n = strlen(home) + sizeof "/.amphibox_history";
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s/.amphibox_history", home);
    return p;
}

/* Ctrl-C: stops the text running on the console, on whatever thread (in
   live mode, a command from the page too); at the prompt the loop below
   also drops the line being typed. */
static volatile sig_atomic_t g_interrupt;
static volatile sig_atomic_t g_stopped; /* a text was running and was asked to stop */

static void on_sigint(int sig) {
    (void)sig;
    g_interrupt = 1;
    if (!g_console) return;
    if (amph_console_request_stop(g_console))
        g_stopped = 1;
    else
        amph_console_note_interrupt(g_console); /* live wait ends on it */
}

/* SIGHUP (the terminal closed) and SIGTERM: stop what runs, then leave as
   `quit` does, so that an open clip or trace is finished, not deleted. */
static volatile sig_atomic_t g_hangup;

static void on_hangup(int sig) {
    g_hangup = sig;
    g_interrupt = 1;
    if (g_console) (void)amph_console_request_stop(g_console);
}

/* The line readline has finished (NULL at end of input). */
static char *g_line;
static int g_line_ready, g_eof;

static void on_line(char *line) {
    /* taken off at once, so that readline does not show the prompt again
       before the command has run (it is put back after) */
    rl_callback_handler_remove();
    if (!line) {
        g_eof = 1;
        return;
    }
    g_line = line;
    g_line_ready = 1;
}

/* Asks the person at the terminal (a long sweep: AMPH_SWEEP_ASK_S); only
   "y" or "yes" goes on, Ctrl-C or the end of input is no. */
static int ask(void *ctx, const char *question) {
    (void)ctx;
    fprintf(stderr, "%s [y/N] ", question);
    fflush(stderr);
    char answer[64];
    if (!fgets(answer, sizeof answer, stdin)) {
        clearerr(stdin);
        fputc('\n', stderr);
        return 0;
    }
    answer[strcspn(answer, "\r\n")] = '\0';
    return !strcasecmp(answer, "y") || !strcasecmp(answer, "yes");
}

/* Runs one line the user typed. */
static void run_line(amph_console *c, char *line) {
    const char *s = line;
    while (*s == ' ' || *s == '\t') s++;
    if (*s) {
        HIST_ENTRY *last = history_length > 0 ? history_get(history_base + history_length - 1) : NULL;
        if (!last || strcmp(last->line, line) != 0) add_history(line);
        amph_console_exec(c, line, "repl");
    }
}

int amph_repl(amph_console *c, const char *prompt) {
    g_console = c;
    rl_readline_name = "amphibox";
    rl_attempted_completion_function = complete;
    rl_basic_word_break_characters = " \t\n;\"";
    rl_completer_word_break_characters = " \t\n;\"";
    char *hist = history_path();
    using_history();
    stifle_history(HISTORY_LINES);
    if (hist) read_history(hist); /* best effort: a first run has none */

    /* Ctrl-C stops the command in progress at its next step and comes back
       here, the world and settings kept; at the prompt it drops the line.
       readline's own handlers stay out of it, and select() is woken by the
       signal (no SA_RESTART). */
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old);
    struct sigaction hup, old_hup, old_term;
    memset(&hup, 0, sizeof hup);
    hup.sa_handler = on_hangup;
    sigemptyset(&hup.sa_mask);
    g_hangup = 0;
    sigaction(SIGHUP, &hup, &old_hup);
    sigaction(SIGTERM, &hup, &old_term);
    rl_catch_signals = 0;
    g_interrupt = g_stopped = 0;
    /* someone to ask, where a person types (not lines piped in) */
    if (isatty(fileno(stdin))) amph_console_set_confirm(c, ask, NULL);
    g_eof = g_line_ready = 0;
    rl_callback_handler_install(prompt, on_line);
    for (;;) {
        int fd = fileno(rl_instream ? rl_instream : stdin);
        fd_set in;
        FD_ZERO(&in);
        FD_SET(fd, &in);
        int r = g_hangup ? -1 : select(fd + 1, &in, NULL, NULL, NULL);
        if (g_hangup) break;
        if (r < 0 && errno == EINTR) {
            if (g_interrupt) { /* at the prompt: a fresh, empty line */
                g_interrupt = 0;
                if (g_stopped) /* only live mode runs a text while the prompt waits */
                    fprintf(stderr, "\nlive: the command running in the world stops at its next step");
                g_stopped = 0;
                rl_free_line_state();
                rl_callback_sigcleanup();
                rl_replace_line("", 0);
                rl_crlf();
                rl_on_new_line();
                rl_redisplay();
            }
            continue;
        }
        if (r < 0) break;
        rl_callback_read_char();
        if (g_eof) {
            fputc('\n', amph_console_out(c));
            break;
        }
        if (!g_line_ready) continue;
        g_line_ready = 0;
        char *line = g_line;
        g_line = NULL;
        run_line(c, line);
        free(line);
        g_interrupt = g_stopped = 0; /* an interrupt has stopped what it was meant for */
        if (amph_console_quit_requested(c) || g_hangup) break;
        rl_callback_handler_install(prompt, on_line);
    }
    rl_callback_handler_remove();
    amph_console_set_confirm(c, NULL, NULL);
    sigaction(SIGINT, &old, NULL);
    sigaction(SIGHUP, &old_hup, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    if (g_hangup) fprintf(stderr, "amphibox: %s: finishing what is open, as quit does\n", strsignal((int)g_hangup));
    if (hist) write_history(hist); /* best effort */
    free(hist);
    cands_clear();
    free(g_cands);
    g_cands = NULL;
    g_capcands = 0;
    return 0;
}
