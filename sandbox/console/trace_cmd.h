// SPDX-License-Identifier: MIT
// amphibox — the `trace` command and the module that writes traces (CSV time
// series of the channel table, amph_channels.h).
#ifndef AMPH_TRACE_CMD_H
#define AMPH_TRACE_CMD_H

#include "amph_error.h"

struct amph_console;

/// Registers `trace` and its module. 0, or negative with a message.
int amph_trace_cmd_register(struct amph_console *c, amph_err *err);

#endif
