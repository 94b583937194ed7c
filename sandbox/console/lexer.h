// SPDX-License-Identifier: MIT
// amphibox — the console lexer: splits text into commands and words.
//
// A command ends at a newline or at `;`; `#` starts a comment to the end of
// the line; words are separated by blanks; `"double quoted strings"` keep
// blanks, `;` and `#`, and know two escapes, \" and \\ (any other backslash is
// kept as written). A quote does not continue past the end of its line. Empty
// commands (blank lines, `;;`) are skipped.
//
// Error contract: amph_lexer_next returns 1 for a command, 0 at the end of the
// text and a negative value on error ("unterminated quote", out of memory),
// with the message in *err and the command's line in words->line.
#ifndef AMPH_LEXER_H
#define AMPH_LEXER_H

#include <stddef.h>

#include "amph_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Position in the text being split.
typedef struct amph_lexer {
    const char *p; ///< next character to read
    int line;      ///< line of *p, from 1
} amph_lexer;

/// One command's words, quotes removed. Reused from command to command.
typedef struct amph_words {
    int argc;     ///< number of words, >= 1 after a successful read
    char **argv;  ///< argc words, then NULL
    int line;     ///< line the command starts on, from 1
    /* storage */
    char *buf;
    size_t len, cap;
    size_t *offs;
    int offs_cap;
} amph_words;

/// Starts splitting text (NUL-terminated) at line 1.
void amph_lexer_init(amph_lexer *lx, const char *text);

/// Reads the next non-empty command into w: 1, 0 at the end, negative on error.
int amph_lexer_next(amph_lexer *lx, amph_words *w, amph_err *err);

/// Frees w's memory (w may be zero-initialised and never used).
void amph_words_free(amph_words *w);

#ifdef __cplusplus
}
#endif

#endif
