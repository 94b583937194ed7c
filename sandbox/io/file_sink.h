// SPDX-License-Identifier: MIT
// amphibox — where encoders put their bytes: a set of stb-style callbacks
// (amph_sink), and the one sink that writes a file atomically: a temporary file
// in the destination's own folder, renamed over the destination on success and
// removed on failure, so a failed write never leaves a file behind.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_FILE_SINK_H
#define AMPH_FILE_SINK_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "amph_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Byte output for the PNG and MP4 writers. Tests build their own to capture
/// bytes or to fail a write on demand, as a full disk would.
typedef struct amph_sink {
    /// Writes n bytes at the current position; 0 on success, negative on failure.
    int (*write)(void *ctx, const void *data, size_t n);
    /// Moves the position (whence: SEEK_SET, SEEK_CUR, SEEK_END); returns the
    /// new position in bytes from the start, or negative. NULL: not seekable.
    int64_t (*seek)(void *ctx, int64_t offset, int whence);
    /// Why the last write or seek failed (e.g. "No space left on device"), or
    /// NULL. May itself be NULL.
    const char *(*why)(void *ctx);
    /// Ends the output and frees ctx: ok != 0 commits (0 or negative with err),
    /// ok == 0 discards (returns 0). Called exactly once by whoever owns the
    /// sink. May be NULL.
    int (*finish)(void *ctx, int ok, amph_err *err);
    void *ctx;
} amph_sink;

/// Opens an atomic file sink for `path`: creates a temporary file
/// ".NAME.tmp-PID-N" beside it now, so a missing folder, a path through a
/// regular file or an unwritable folder fails here, before any encoding.
/// A symlink is written through: the temporary goes beside the file it leads
/// to and is renamed onto that file, the link kept. An existing file is
/// replaced only where its mode lets its owner write it and we may write it
/// (so root too leaves a file of mode 0444 alone): otherwise this fails,
/// the file untouched. A replaced file keeps its mode, given to the
/// temporary before a byte is written, and its owner and group where the
/// process may set them (root: both; anyone: a group of their own); it is
/// checked again just before the rename. A name too long for a temporary beside it
/// (NAME_MAX) gets a shortened one, ".PREFIX~HASH.tmp-PID-N".
/// `-` (standard output), a device node, a FIFO and an open file named through
/// /proc (/dev/stdout) are written in place, streamed: no temporary, no
/// rename, seekable only where the file is; finish(ok=0) cannot take back
/// what was written there.
/// The last folder of the path may be missing and is then created (so that
/// `out/fig9.csv` works in a fresh checkout); a folder missing further up is
/// an error, as a mistyped path should be.
/// finish(ok=1) flushes, fsyncs, closes and renames it onto `path`;
/// finish(ok=0) or any failure removes it.
int amph_file_sink_open(amph_sink *out, const char *path, amph_err *err);

/// Confines the sinks this thread opens from now, and the files it reads
/// with amph_file_open_read, to the folder root (NULL: lifts it): a sink's
/// path must be "ROOT/REL"; each folder of REL is opened from
/// root's descriptor without following a symbolic link (the last one made if
/// missing); the file itself must be a plain file or new, never a link; the
/// temporary is made, checked again and renamed inside that folder's
/// descriptor, so a link put in the way at any moment cannot lead the bytes
/// out of root. Live mode's page writes this way (amph_console_set_file_root).
void amph_file_sink_confine(const char *root);

/// Opens path to read ("rb"). Confined (amph_file_sink_confine), path is
/// relative to the root, without "..", and opened beneath it as a sink is:
/// no link followed on any part, a plain file only. shown gets the name to
/// print (ROOT/path when confined). NULL with errno (ENOENT: it does not
/// exist) and why in *err, without the name ("No such file or directory",
/// "'d' is a symbolic link: ..."), for the caller to name the file.
FILE *amph_file_open_read(const char *path, char *shown, size_t cap, amph_err *err);

/// A file's name says what it holds: 0 when path ends in ext (any case,
/// ".csv"), is "-" (standard output), or names what exists and is not a
/// regular file (a device, a FIFO); otherwise -1 with "'PATH': WHAT, so its
/// name must end in EXT[, not .X]".
int amph_output_check_extension(const char *path, const char *ext, const char *what, amph_err *err);

/// Makes SIGINT, SIGTERM, SIGHUP and SIGQUIT remove the temporary files of the
/// sinks open at that moment before the program ends, so that an interrupted
/// sweep or clip leaves no half-written file; and ignores SIGXFSZ, so that a
/// write past the file size limit fails with "File too large" instead of
/// ending the program. Call once, early, from the program.
void amph_file_sink_clean_on_signals(void);

/// A sink writing to an open stdio stream (standard output): no seek, and
/// finish only flushes. The stream stays open.
amph_sink amph_stdio_sink(FILE *f);

#ifdef __cplusplus
}
#endif

#endif
