// SPDX-License-Identifier: MIT
// amphibox — the manual page amphibox(1), in roff (man macros), written by
// `amphibox --man` from the program's own tables: the commands and the
// parameters of a console with every module of this build. The build runs it
// and `cmake --install` installs the result as man1/amphibox.1.
#include <stdio.h>
#include <string.h>

#include "amph_export.h"
#include "amph_spec.h"
#include "app.h"
#include "console.h"

/// Where `cmake --install` puts the scripts (the configured prefix).
#ifndef AMPH_DATADIR
#define AMPH_DATADIR "/usr/local/share/amphibox"
#endif

int amph_manpage_write(FILE *f);

/// Writes s as roff text: backslashes and minus signs escaped, and a '.' or
/// '\'' that would begin a line (a request) made plain with "\&".
static void roff(FILE *f, const char *s, int line_start) {
    for (; *s; s++) {
        if (line_start && (*s == '.' || *s == '\'')) fputs("\\&", f);
        line_start = 0;
        if (*s == '\\')
            fputs("\\e", f);
        else if (*s == '-')
            fputs("\\-", f);
        else if (*s == '\n') {
            fputc('\n', f);
            line_start = 1;
        } else
            fputc(*s, f);
    }
}

/// ".TP" with the tag in bold (word, may be empty) and italics (rest), then
/// the body line and its tail.
static void tagged(FILE *f, const char *word, const char *rest, const char *body, const char *tail) {
    fputs(".TP\n", f);
    if (*word) {
        fputs("\\fB", f);
        roff(f, word, 0);
        fputs("\\fR", f);
    }
    if (rest && *rest) {
        fputs(*word ? " \\fI" : "\\fI", f);
        roff(f, rest, 0);
        fputs("\\fR", f);
    }
    fputc('\n', f);
    roff(f, body, 1);
    if (tail) roff(f, tail, 0);
    fputc('\n', f);
}

int amph_manpage_write(FILE *f) {
    amph_err err = {{0}};
    amph_console *c = amph_app_console_create(NULL, NULL, &err);
    if (!c) {
        fprintf(stderr, "amphibox: %s\n", err.msg);
        return -1;
    }
    fprintf(f, ".TH AMPHIBOX 1 \"\" \"amphibox %s\" \"User Commands\"\n"
               ".nh\n",
            amph_version());
    fputs(".SH NAME\n"
          "amphibox \\- a planar sandbox of a vibration\\-driven amphibious robot\n"
          ".SH SYNOPSIS\n"
          ".B amphibox\n"
          "[\\fISCRIPT.amph\\fR ...] [\\fB\\-c\\fR \\fICOMMANDS\\fR] [\\fB\\-i\\fR]\n"
          ".br\n"
          ".B amphibox\n"
          "\\fB\\-\\-help\\fR | \\fB\\-\\-version\\fR | \\fB\\-\\-params\\-md\\fR | \\fB\\-\\-commands\\-md\\fR | \\fB\\-\\-man\\fR\n"
          ".SH DESCRIPTION\n"
          ".B amphibox\n"
          "simulates, in the plane (Box2D), a robot made of a U\\-shaped beam with a D\\-shaped "
          "foot at the end of each leg, driven by an eccentric mass on a motor, in the water of "
          "a pool with banks.\n"
          "It runs scripts (\\fI*.amph\\fR), command strings (\\fB\\-c\\fR) and an interactive "
          "console (\\fB\\-i\\fR) in the order given.\n"
          ".PP\n"
          "Commands go one a line or separated by ';'; '#' starts a comment.\n"
          "Commands and parameters share one namespace: typing a parameter's name prints it, "
          "and NAME VALUE sets it.\n"
          "Values may carry a unit: m g s rad N Pa W J Hz deg rpm, with the prefixes "
          "n u m c k M G, products with '*' or '.', one '/', powers '^N', e.g. 10mm, 24rad/s, "
          "5e\\-5N*m, 1114g*mm^2; a bare number is SI; rpm and Hz count turns.\n",
          f);
    if (!amph_app_has_renderer())
        fputs(".PP\nThis build has no renderer: \\fBsnapshot\\fR, \\fBrecord\\fR and \\fBcaption\\fR say so and fail.\n",
              f);

    fputs(".SH OPTIONS\n", f);
    size_t nopt;
    const amph_app_option *opt = amph_app_options(&nopt);
    for (size_t i = 0; i < nopt; i++) tagged(f, opt[i].flag, opt[i].arg, opt[i].doc, NULL);

    fputs(".SH COMMANDS\n", f);
    for (size_t i = 0; i < amph_console_command_count(c); i++) {
        const amph_command *cmd = amph_console_command_at(c, i);
        if (!cmd) continue;
        char what[160], tail[200];
        snprintf(tail, sizeof tail, " (%s.)", amph_command_flags_text(cmd->flags, what, sizeof what));
        tagged(f, cmd->name, cmd->usage, cmd->doc, tail);
    }

    fputs(".SH PARAMETERS\n"
          "Each parameter with its unit ('\\-': none), its default and its range; "
          "'help NAME' in the console says the same.\n",
          f);
    for (size_t i = 0; i < amph_console_param_count(c); i++) {
        const amph_param *p = amph_console_param_at(c, i);
        if (!p || (amph_console_param_is_physics(p) && amph_param_foot_of(p) >= 0)) continue;
        char val[64], range[128], rest[256];
        amph_param_format_number(p, p->def, val, sizeof val);
        amph_param_format_range(p, range, sizeof range);
        snprintf(rest, sizeof rest, "(%s) default %s, %s %s", p->unit, val,
                 range[0] == '[' ? "range" : "one of", range);
        char when[96];
        snprintf(when, sizeof when, " (%s)", amph_param_takes_effect(p));
        tagged(f, p->name, rest, p->doc, amph_param_takes_effect(p)[0] ? when : NULL);
    }

    fputs(".SH EXIT STATUS\n"
          "0 on success, 1 when a command fails, 2 on a usage error.\n"
          ".SH FILES\n"
          ".TP\n.I ~/.amphibox_history\n"
          "The interactive console's history.\n"
          ".TP\n.I ",
          f);
    roff(f, AMPH_DATADIR "/scripts", 0);
    fputs("\nExample scripts (\\fI*.amph\\fR): run one as \\fBamphibox\\fR \\fIFILE\\fR, or \\fBsource\\fR it.\n"
          ".SH SEE ALSO\n"
          ".BR pkg\\-config (1)\n"
          "for the physics library (amphibox.pc, \\fB#include \"amph_sim.h\"\\fR), and\n"
          "find_package(amphibox) in CMake (target amphibox::physics); the project's README.md and assets/docs (guide, model, parameters).\n",
          f);
    amph_console_destroy(c);
    if (fflush(f) != 0 || ferror(f)) {
        fprintf(stderr, "amphibox: cannot write the manual page\n");
        return -1;
    }
    return 0;
}
