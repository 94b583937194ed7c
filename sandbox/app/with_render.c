// SPDX-License-Identifier: MIT
// amphibox — the modules of a build with the renderer: the film and live mode.
#include "app.h"

#include "console.h"
#include "film.h"
#include "live.h"

int amph_app_register_modules(amph_console *c, amph_err *err) {
    if (amph_film_register(c, err) != 0) return -1;
    return amph_live_register(c, err);
}

int amph_app_has_renderer(void) { return 1; }
