// SPDX-License-Identifier: MIT
// amphibox — the film's commands in a build without a renderer
// (AMPHIBOX_RENDER=OFF): `snapshot`, `record`, `caption`, `side`, `live`, `pause` and `resume` exist, so that help lists
// them and a script that films stops with a message saying why, instead of
// "unknown command".
#include "app.h"

#include "console.h"

static int cmd_no_renderer(amph_console *c, int argc, char **argv, amph_err *err) {
    return amph_errf(err, "this amphibox was built without a renderer (AMPHIBOX_RENDER=OFF): "
                          "rebuild with -DAMPHIBOX_RENDER=ON to make stills and clips");
}

static const amph_command k_no_film[] = {
    {"snapshot", "FILE.png", "write the current frame as a PNG (not in this build: no renderer)", 1, 1,
     AMPH_ARG_FILE, cmd_no_renderer, AMPH_CMD_PAGE | AMPH_CMD_WRITES},
    {"record", "start FILE.mp4 | stop | FILE.mp4 SECONDS",
     "film the runs that follow into an MP4 (not in this build: no renderer)", 1, 2, AMPH_ARG_FILE,
     cmd_no_renderer, AMPH_CMD_PAGE | AMPH_CMD_WRITES | AMPH_CMD_LONG},
    {"caption", "[TEXT...]", "show TEXT on the stills and clips that follow (not in this build: no renderer)", 0, -1,
     AMPH_ARG_NONE, cmd_no_renderer, AMPH_CMD_PAGE},
    {"side", "FILE.mp4|FILE.png SECONDS [settle S] [stack|grid] CASE...",
     "film two to four worlds side by side (not in this build: no renderer)", 2, -1, AMPH_ARG_FILE, cmd_no_renderer, AMPH_CMD_PAGE | AMPH_CMD_READS | AMPH_CMD_WRITES | AMPH_CMD_LONG},
    {"live", "start [PORT] [bind ADDR] [host NAME] [dir DIR] | stop | status | wait",
     "run the world in real time behind a web page (not in this build: no renderer)", 1, 8, AMPH_ARG_NONE,
     cmd_no_renderer, AMPH_CMD_CONSOLE},
    {"pause", "", "live mode: hold the world (not in this build: no renderer)", 0, 0, AMPH_ARG_NONE, cmd_no_renderer, AMPH_CMD_PAGE},
    {"resume", "", "live mode: let the world run again (not in this build: no renderer)", 0, 0, AMPH_ARG_NONE,
     cmd_no_renderer, AMPH_CMD_PAGE},
};

int amph_app_register_modules(amph_console *c, amph_err *err) {
    return amph_console_add_commands(c, k_no_film, sizeof k_no_film / sizeof k_no_film[0], err);
}

int amph_app_has_renderer(void) { return 0; }
