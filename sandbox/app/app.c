// SPDX-License-Identifier: MIT
// amphibox — a console with every module of this build.
#include "app.h"

#include "plot_cmd.h"
#include "study_cmd.h"

amph_console *amph_app_console_create(FILE *out, FILE *errout, amph_err *err) {
    amph_console *c = amph_console_create(out, errout);
    if (!c) {
        amph_errf(err, "out of memory");
        return NULL;
    }
    if (amph_plot_register(c, err) != 0 || amph_study_register(c, err) != 0 ||
        amph_app_register_modules(c, err) != 0) {
        amph_console_destroy(c);
        return NULL;
    }
    return c;
}
