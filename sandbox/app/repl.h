// SPDX-License-Identifier: MIT
// amphibox — the interactive console: readline with history
// (~/.amphibox_history, best effort) and tab completion of command names,
// parameter names and prefixes, enum choices and sweep options. Ctrl-C stops
// the command in progress at its next step (a run keeps its world, its
// samples and every setting; a sweep writes nothing) and returns to the
// prompt; at the prompt it drops the line being typed.
//
// Error contract: amph_repl returns 0 at `quit` or end of input; an error in a
// command is printed and the REPL carries on.
#ifndef AMPH_REPL_H
#define AMPH_REPL_H

#include "console.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Reads and runs lines until `quit` or end of input. Returns 0.
int amph_repl(amph_console *c, const char *prompt);

#ifdef __cplusplus
}
#endif

#endif
