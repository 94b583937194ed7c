// SPDX-License-Identifier: MIT
// amphibox — `--rerun FILE`: the record a file carries (its provenance
// line, csv.h), checked to hold only what a record of this program holds,
// made into the commands that make the file again.
//
// A record holds settings (`set NAME VALUE`, `caption ...`), runs (`run S`)
// and the one command that made the file: a `sweep`, `trace`, `snapshot`,
// `record`, `plot`, `optimize`, `fit` or `side` last, or a `trace start` or
// `record start` with its `stop` last. Anything else is refused with the
// command it found and where.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_RERUN_H
#define AMPH_RERUN_H

#include "amph_error.h"

struct amph_console;

/// The record of the file at path (a CSV's provenance comment, or the
/// provenance text in a PNG, SVG or MP4), checked; the commands to run, in
/// a new string (free it), or NULL with the reason in *err.
char *amph_rerun_commands(struct amph_console *c, const char *path, amph_err *err);

/// Checks that the console text `commands` (a record) holds only settings,
/// runs and one command that makes a file (see above). 0 or negative; the
/// message names the command and its place in the record.
int amph_rerun_check(struct amph_console *c, const char *commands, amph_err *err);

#endif
