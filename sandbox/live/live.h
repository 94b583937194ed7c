// SPDX-License-Identifier: MIT
// amphibox — live mode: the world steps in real time (times live.rate) on a
// thread of its own while the REPL goes on, and a web page served on
// 127.0.0.1 shows it, drawn by the same renderer as the clips, and steers it.
//
//   live start [PORT] [bind ADDR] [host NAME] [dir DIR]   start (PORT 0: any free port)
//   live stop | live status | live wait       end it, say how it runs, wait for its end
//   pause | resume | step N                   hold the world, let it go, N steps
//
// Every command, typed at the REPL or sent by the page, goes through one
// queue and runs on the world's thread between two steps, so the console is
// never touched by two threads; what it prints goes back to whoever sent it.
// The world steps in open-ended runs between two commands, each logged as
// `run T` with its exact length, so the log (`/api/script`, "copy as
// script") replayed as a script makes the same world again, step for step.
// Ctrl-C at the REPL and the page's Stop (`POST /api/stop`, answered on the
// connection's thread) end the command the world runs, wherever it came
// from; `/api/state` names it.
//
// Frames: at live.fps of wall time the world's thread fills a scene
// description (the film's, with trails and the force chart) into one of two
// buffers and swaps them; a drawing thread with its own EGL context draws
// the newest, reads it back and compresses it to JPEG (libturbojpeg); the
// page gets the newest frame only (MJPEG over multipart/x-mixed-replace), so
// a slow client skips frames and never slows the world.
//
// Security: bound to 127.0.0.1 unless `bind ADDR` says otherwise; every
// request carries the random token of the printed URL; the Host and Origin
// headers must name the server. The page cannot change live.* settings,
// quit, or start and stop live mode; commands from it that write files are
// refused unless live.allow_files was set to 1 at the console, and then
// write under the live folder (`dir`, default live-out) only; commands that
// read files by name are refused from it unless live.allow_files is 1, and
// then read from under the live folder only; every such file is opened
// beneath the folder by descriptor, no symbolic link followed. A connection
// has 5 s to send a whole request with the token and at most 16 wait for it
// at once (a new one closes the oldest), so half-sent requests cannot lock
// the page out.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_LIVE_H
#define AMPH_LIVE_H

#include "amph_error.h"
#include "console.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Registers live mode with a console that has the film (amph_film_register
/// first): the `live`, `pause` and `resume` commands and a module that stops
/// live mode when the console ends.
int amph_live_register(amph_console *c, amph_err *err);

#ifdef __cplusplus
}
#endif

#endif
