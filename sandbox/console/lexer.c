// SPDX-License-Identifier: MIT
// amphibox — the console lexer (see lexer.h for the rules).
#include "lexer.h"

#include <stdlib.h>
#include <string.h>

void amph_lexer_init(amph_lexer *lx, const char *text) {
    lx->p = text;
    lx->line = 1;
}

void amph_words_free(amph_words *w) {
    free(w->buf);
    free(w->offs);
    free(w->argv);
    memset(w, 0, sizeof *w);
}

static int put_char(amph_words *w, char ch) {
    if (w->len + 1 >= w->cap) {
        size_t cap = w->cap ? 2 * w->cap : 256;
        char *b = realloc(w->buf, cap);
        if (!b) return -1;
        w->buf = b;
        w->cap = cap;
    }
    w->buf[w->len++] = ch;
    return 0;
}

/// Starts a new word at the current end of the buffer.
static int start_word(amph_words *w) {
    if (w->argc + 1 >= w->offs_cap) {
        int cap = w->offs_cap ? 2 * w->offs_cap : 16;
        size_t *o = realloc(w->offs, (size_t)cap * sizeof *o);
        if (!o) return -1;
        w->offs = o;
        w->offs_cap = cap;
    }
    w->offs[w->argc++] = w->len;
    return 0;
}

/// Points argv at the finished words (the buffer does not move after this).
static int finish(amph_words *w) {
    char **argv = realloc(w->argv, (size_t)(w->argc + 1) * sizeof *argv);
    if (!argv) return -1;
    w->argv = argv;
    for (int i = 0; i < w->argc; i++) argv[i] = w->buf + w->offs[i];
    argv[w->argc] = NULL;
    return 0;
}

int amph_lexer_next(amph_lexer *lx, amph_words *w, amph_err *err) {
    for (;;) {
        w->argc = 0;
        w->len = 0;
        w->line = lx->line;
        int in_word = 0;
        const char *p = lx->p;
        for (;;) {
            char ch = *p;
            if (ch == '\0') break;
            if (ch == '\n') {
                p++;
                lx->line++;
                break;
            }
            if (ch == ';') {
                p++;
                break;
            }
            if (ch == '#') {
                while (*p && *p != '\n') p++;
                continue;
            }
            if (ch == ' ' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f') {
                if (in_word && put_char(w, '\0')) goto oom;
                in_word = 0;
                p++;
                continue;
            }
            if (!in_word) {
                if (start_word(w)) goto oom;
                in_word = 1;
            }
            if (ch != '"') {
                if (put_char(w, ch)) goto oom;
                p++;
                continue;
            }
            p++; /* opening quote */
            for (;;) {
                ch = *p;
                if (ch == '\0' || ch == '\n') {
                    lx->p = p;
                    return amph_errf(err, "unterminated quote");
                }
                p++;
                if (ch == '"') break;
                if (ch == '\\' && (*p == '"' || *p == '\\')) ch = *p++;
                if (put_char(w, ch)) goto oom;
            }
        }
        lx->p = p;
        if (in_word && put_char(w, '\0')) goto oom;
        if (w->argc > 0) {
            if (finish(w)) goto oom;
            return 1;
        }
        if (*p == '\0') return 0;
    }
oom:
    return amph_errf(err, "out of memory");
}
