// SPDX-License-Identifier: MIT
// amphibox — the modules of a build with the renderer: the film.
#include "app.h"

#include "console.h"
#include "film.h"

int amph_app_register_modules(amph_console *c, amph_err *err) { return amph_film_register(c, err); }

int amph_app_has_renderer(void) { return 1; }
