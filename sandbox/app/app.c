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

static const amph_app_option k_options[] = {
    {"", "SCRIPT.amph", "Run the commands of a script file; a script stops at its first error. "
                        "'-' reads the commands from standard input."},
    {"-c", "COMMANDS", "Run a command string, e.g. -c \"set motor.omega 34; run 20; metrics\"."},
    {"-i", "", "Then open the interactive console, with readline history and completion of "
               "commands and parameter names. It is the default with no argument on a terminal; "
               "without a terminal, the commands are read from standard input."},
    {"--", "", "End the options: every argument after it is a script."},
    {"--help", "", "Show this help and exit (also -h)."},
    {"--version", "", "Show the version and exit."},
    {"--params-md", "", "Print the parameter table as Markdown and exit."},
    {"--commands-md", "", "Print the command table (this build's) as Markdown and exit."},
    {"--man", "", "Print the manual page amphibox(1) (roff) and exit."},
    {"--rerun", "FILE", "Make FILE again from the record it carries (a CSV's '# amphibox' provenance line; "
                        "a PNG's, SVG's or MP4's provenance text): only its settings, runs and the one command "
                        "that made it, anything else refused; a CSV to standard output. Alone: no scripts, "
                        "-c or -i with it."},
    {"--out", "OUT", "With --rerun: write the file made again to OUT (an image or a clip needs it)."},
    {"--progress", "[=S]", "Report the progress of run, record and sweep every S seconds (default 5) as lines "
                           "on standard error; on a terminal it shows as one line rewritten in place without "
                           "this option."},
    {"merge", "OUT.csv SHARD.csv...", "As the first argument: recombine the shards of one sweep "
                                      "(as -c \"merge ...\"), each row checked against the sweep."},
};

const amph_app_option *amph_app_options(size_t *n) {
    *n = sizeof k_options / sizeof k_options[0];
    return k_options;
}
