// SPDX-License-Identifier: MIT
// amphibox — the program's layer: which modules this build adds to a console
// (with_render.c or no_render.c, chosen by AMPHIBOX_RENDER), and a console
// made with all of them.
#ifndef AMPH_APP_H
#define AMPH_APP_H

#include <stdio.h>

#include "amph_error.h"
#include "console.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Registers this build's modules beyond the console's own (the film, or
/// the commands that say this build has no renderer).
int amph_app_register_modules(amph_console *c, amph_err *err);
/// 1 in a build with the renderer.
int amph_app_has_renderer(void);

/// A console with every module of this build; NULL when out of memory or a
/// module failed (the message in *err).
amph_console *amph_app_console_create(FILE *out, FILE *errout, amph_err *err);

/// One option of the program's command line: `--help` and the manual page
/// are both made from the one table of them.
typedef struct amph_app_option {
    const char *flag; ///< "-c", "--rerun"; "" for a script, "merge" for the merge form
    const char *arg;  ///< its argument ("COMMANDS"), or ""
    const char *doc;  ///< what it does, sentences
} amph_app_option;

/// The table of options (n of them).
const amph_app_option *amph_app_options(size_t *n);

#ifdef __cplusplus
}
#endif

#endif
