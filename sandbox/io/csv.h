// SPDX-License-Identifier: MIT
// amphibox — the program's CSV files and their provenance lines, read and
// written in this one place (chart, fit, merge, --rerun and the tests use it).
//
// A CSV the program writes:
//
//     # amphibox VERSION; reproduce: amphibox -c "COMMANDS"[; shard K/N]
//     name[unit],name[unit],...
//     value,value,...
//
// Lines that begin with '#' are comments, before the header or among the
// rows (a trace made by `trace start ... stop` puts its provenance last).
// Every row has as many fields as the header; a cell is a number or a word
// (a sweep's status). The provenance line's grammar:
//
//     amphibox VERSION; reproduce: amphibox -c "COMMANDS"[; shard K/N]
//     amphibox VERSION; WHY            (no record could be kept: WHY says so)
//
// where COMMANDS is console text with each " and \ of it escaped by a
// backslash, as a shell's double quotes want it.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err that names the file (and
// the line, where one is at fault).
#ifndef AMPH_CSV_H
#define AMPH_CSV_H

#include <stddef.h>

#include "amph_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- provenance */

/// What every provenance line begins with, after the comment's "# ".
#define AMPH_PROV_PREFIX "amphibox "
/// What comes before the commands of a replayable record.
#define AMPH_PROV_REPRODUCE "; reproduce: amphibox -c \""

/// A provenance line, parsed.
typedef struct amph_prov {
    char version[32];  ///< the program's version that wrote it
    char *commands;    ///< the console text it records (escapes undone), or NULL when none was kept
    char why[256];     ///< when commands is NULL: why no record was kept (the line's own words)
    int shard_k, shard_n; ///< 1..N of N for a shard of a sweep, else 0, 0
} amph_prov;

/// A provenance text being built into a caller's buffer. ok turns 0 when it
/// does not fit (every later call then does nothing).
typedef struct amph_prov_writer {
    char *buf;
    size_t cap, len;
    int ok;
} amph_prov_writer;

/// Starts "amphibox VERSION; reproduce: amphibox -c \"" in buf, this
/// program's version.
void amph_prov_begin(amph_prov_writer *w, char *buf, size_t cap);
/// The same for another version (a record read back and written again).
void amph_prov_begin_version(amph_prov_writer *w, char *buf, size_t cap, const char *version);
/// Appends console text, each " and \ escaped (n bytes of text).
void amph_prov_commands(amph_prov_writer *w, const char *text, size_t n);
/// Appends text as it is (already escaped, or holding no " or \).
void amph_prov_raw(amph_prov_writer *w, const char *text);
/// Closes the quotes, with "; shard K/N" after them when shard_n > 0.
/// 0, or -1 when the text did not fit.
int amph_prov_end(amph_prov_writer *w, int shard_k, int shard_n);
/// A line that says no record was kept: "amphibox VERSION; WHY".
void amph_prov_unkept(char *buf, size_t cap, const char *why);

/// Parses a provenance line (with or without the comment's "# ", and a line
/// break at its end). Fills *out (free with amph_prov_free). 0 or negative;
/// `where` names the line in the message ("FILE:LINE").
int amph_prov_parse(const char *line, const char *where, amph_prov *out, amph_err *err);
/// Frees what amph_prov_parse allocated. NULL is accepted.
void amph_prov_free(amph_prov *p);
/// The provenance line in a file's bytes (a CSV's comment, a PNG's text
/// chunk, an SVG's comment, an MP4's metadata): a pointer to its
/// AMPH_PROV_PREFIX and its length up to the line's end (or the closing
/// quote's shard suffix), or NULL when there is none.
const char *amph_prov_find(const char *bytes, size_t n, size_t *len);

/* ---------------------------------------------------------------- CSV */

/// A CSV file in memory. Cells point into its text.
typedef struct amph_csv {
    char path[4096];     ///< as opened, for messages
    char *text;          ///< the whole file, cut into cells
    char *provenance;    ///< its first provenance comment line (without "# "), else NULL
    int prov_line;       ///< that line's number (1-based), 0 without one
    int ncomments;       ///< lines that begin with '#'
    int ncols;
    char **names;        ///< the header's cells, e.g. "t[s]"
    size_t nrows;
    char **cells;        ///< row r, column k: cells[r * ncols + k]
    int *line;           ///< row r's line number in the file (1-based)
    int header_line;     ///< the header's line number
} amph_csv;

/// Reads path into *out: comment lines, the header (the first line that is
/// not a comment) and the rows, each with as many fields as the header.
/// A blank line, a row with more or fewer fields, a file cut short (no line
/// break after its last row) and a header holding a column twice are errors
/// that name the file and the line. Free with amph_csv_free. 0 or negative.
int amph_csv_read(const char *path, amph_csv *out, amph_err *err);
/// A whole file (at most 1 GiB) in a new string, NUL-terminated, its length
/// in *n; NULL with "cannot read 'PATH': WHY".
char *amph_read_file(const char *path, size_t *n, amph_err *err);
/// The same from text in memory (copied); path only names it in messages.
int amph_csv_parse(const char *text, size_t n, const char *path, amph_csv *out, amph_err *err);
/// Frees the file's memory. NULL is accepted.
void amph_csv_free(amph_csv *csv);

/// A header cell's name without its unit ("t[s]" -> "t") into buf, and its
/// unit (without brackets, "" when none) into unit.
void amph_csv_split_name(const char *cell, char *name, size_t nname, char *unit, size_t nunit);
/// The column a user's name means: "name" (any unit) or "name[unit]";
/// -1 with "FILE: no column 'NAME' (it has A, B, ...)", or when "name"
/// matches two units ("name one with its unit").
int amph_csv_column(const amph_csv *csv, const char *name, amph_err *err);
/// The cell at row r, column k.
const char *amph_csv_cell(const amph_csv *csv, size_t r, int k);
/// The cell at row r, column k as a number (a finite one, or "nan" and
/// "inf" as C writes them); -1 with "FILE:LINE: column K (NAME) is not a
/// number: 'CELL'".
int amph_csv_number(const amph_csv *csv, size_t r, int k, double *v, amph_err *err);

#ifdef __cplusplus
}
#endif

#endif
