// SPDX-License-Identifier: MIT
// amphibox — PNG stills through libpng: 8-bit RGB (the alpha channel of the
// frame is dropped: frames are opaque), written atomically to a file or to an
// amph_sink.
//
// Error contract: functions return 0 on success and a negative value on error,
// with a one-line message in *err; a failed file write leaves no file behind.
#ifndef AMPH_PNG_WRITE_H
#define AMPH_PNG_WRITE_H

#include <stddef.h>
#include <stdint.h>

#include "amph_error.h"
#include "file_sink.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Writes a width x height px RGBA8 image, rows top first, `stride` bytes
/// apart (>= 4 * width), to `path`: a temporary file beside it, renamed onto
/// `path` only when every byte was written.
/// Sets the text (provenance: how to make the picture again) that the PNGs
/// written next on this thread carry in a tEXt "Comment" chunk; NULL or ""
/// for none.
void amph_png_set_comment(const char *text);

int amph_png_write(const char *path, const uint8_t *rgba, int width, int height, size_t stride, amph_err *err);

/// The same image to a sink (its write callback; seek is not used). Does not
/// call sink->finish: the caller ends the sink.
int amph_png_write_sink(const amph_sink *sink, const uint8_t *rgba, int width, int height, size_t stride,
                        amph_err *err);

#ifdef __cplusplus
}
#endif

#endif
