// SPDX-License-Identifier: MIT
// amphibox — the console's side of sweeps (amph_sweep.h runs them): the
// values of a list as the `sweep` command's words give them, and the CSV
// and provenance of a result. Files are written through an amph_sink
// (file_sink.h: atomic, temporary file then rename), so that the CSV is
// byte-identical whatever the number of threads.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_SWEEP_CONSOLE_H
#define AMPH_SWEEP_CONSOLE_H

#include <stddef.h>

#include "amph_error.h"
#include "amph_spec.h"
#include "amph_sweep.h"
#include "file_sink.h"

#ifdef __cplusplus
extern "C" {
#endif

struct amph_console;
/// Parses the values of the list axis ax (its param set) from the sweep
/// command's words argv[*i..argc) into ax->list, and moves *i past them. A
/// list is one word "V1,V2,..." or several, each but the last ending in a
/// comma ("V1, V2, V3"); values are parsed as `set` parses them (units,
/// choice names), empty ones skipped. On a shape row a value is a built-in
/// outline's name, a `.foot` file (a relative path taken as `set` takes it:
/// from the script that names it, else from here) or an outline written
/// inline, "x y, x y, ..." in mm, which is one value: quote it so that it
/// stays one word (`sweep foot.shape d, feet/a.foot, "0 -10, 7 0, 0 10"`).
/// Outlines are read and checked now, into def->outline. 0 or negative
/// with a message that names the row.
int amph_sweep_parse_list(struct amph_console *c, amph_sweep_def *def, amph_sweep_axis *ax, int argc, char **argv,
                          int *i, amph_err *err);

/// 1 when the words of a `sweep` command (argv[0] "sweep") name a `.foot`
/// file as a value of a shape row, so that the command reads a file by
/// its name (erring on the side of 1); else 0. For guards that let a
/// command read no file (live mode's page).
int amph_sweep_names_files(struct amph_console *c, int argc, char **argv);

/* ---------------------------------------------------------------- CSV */

/// The header line amph_sweep_write_csv writes for def's sweep, without its
/// line break, into buf. 0, or negative when it does not fit.
/// `with`'s value, "NAME[,NAME...]" (metric rows with in_csv 2), into the
/// bits of *with (row i: bit i). 0, or negative naming the word at fault.
int amph_sweep_parse_with(const char *list, unsigned long long *with, amph_err *err);

int amph_sweep_csv_header(const amph_sweep_def *def, char *buf, size_t cap);
/// The key cells of point g (0 <= g < the sweep's total) as
/// amph_sweep_write_csv writes them, each with its comma after it ("20,1.65,"),
/// into buf. 0, or negative when g is out of range or it does not fit.
int amph_sweep_csv_keys(const amph_sweep_def *def, size_t g, char *buf, size_t cap);

/// Writes the CSV to out: the comment line `# TEXT` when comment is not
/// NULL (provenance: how to make the file again), then the header, one
/// `NAME[unit]` column per swept parameter, `name[unit]` of every metric
/// table row marked in_csv (speed[m/s],speed[BL/s],pitch_min[deg],
/// pitch_max[deg],omega_mean[rad/s],power[W],cot[-],phase_fy[deg]) and
/// `status`, then one row per point with %.9g values (NaN as `nan`) and its
/// status word. A shape row's cell is, as every choice row's, the index of
/// its built-in outline in the row's choices (0: d), or, for an outline
/// from a `.foot` file or written inline, what `set` takes for it: the
/// file's full path or the outline as written, in double quotes (a quote
/// in it doubled, as RFC 4180 has it), so that a number is always a
/// built-in outline and a quoted cell never one. Fails when a write fails.
int amph_sweep_write_csv(const amph_sweep_result *r, const char *comment, const amph_sink *out);

/// The provenance of a sweep of def from base: "amphibox VERSION;
/// reproduce: amphibox -c "set NAME VALUE; ...; sweep ..."" with every
/// physics parameter that differs from its default (values exact) and the
/// sweep in canonical form (settle and measure written out, no out or
/// threads; a list holding an outline written with ", " between its
/// values, a file by its full path, an outline written inline in the
/// console's quotes); the commands escaped as a shell's double quotes want
/// them (csv.h: amph_prov_commands); a shard's ends with "; shard K/N".
/// Into buf (cap bytes); 0, or negative when it does not fit.
int amph_sweep_provenance(const amph_spec *base, const amph_sweep_def *def, char *buf, size_t cap);

#ifdef __cplusplus
}
#endif

#endif
