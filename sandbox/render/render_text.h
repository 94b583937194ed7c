// SPDX-License-Identifier: MIT
// amphibox — text through FreeType: a glyph atlas (one 8-bit coverage image
// holding every glyph of a font at a few pixel sizes: ASCII, Latin-1, Greek,
// a few symbols such as − · → …) and a layout that turns UTF-8 into textured
// quads. Knows no GL: the renderer uploads the atlas as a texture.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err.
#ifndef AMPH_RENDER_TEXT_H
#define AMPH_RENDER_TEXT_H

#include "amph_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/// The font used when none is named (Debian package fonts-dejavu-core).
#define AMPH_FONT_DEFAULT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
/// At most this many pixel sizes in one atlas.
#define AMPH_TEXT_MAX_SIZES 4

/// A font rasterised at a few sizes into one coverage image.
typedef struct amph_text_atlas amph_text_atlas;

/// Rasterises `font_path` (NULL: AMPH_FONT_DEFAULT) at each of px_sizes[0..n)
/// (pixels per em, 4..200) into a new atlas.
int amph_text_atlas_open(amph_text_atlas **out, const char *font_path, const int *px_sizes, int n, amph_err *err);

/// Frees the atlas (NULL is fine).
void amph_text_atlas_close(amph_text_atlas *a);

/// The coverage image: *w x *h px, one byte per pixel, rows top first.
const unsigned char *amph_text_atlas_pixels(const amph_text_atlas *a, int *w, int *h);

/// Line metrics of size index `size` (px): ascent above the baseline (> 0),
/// descent below it (> 0), and the distance between baselines.
void amph_text_metrics(const amph_text_atlas *a, int size, double *ascent, double *descent, double *line_height);

/// Receives one glyph quad: screen rectangle (px, y down) and its atlas
/// rectangle (normalised texture coordinates, v down).
typedef void (*amph_text_quad_fn)(void *ctx, float x0, float y0, float x1, float y1, float u0, float v0, float u1,
                                  float v1);

/// Lays out UTF-8 `text` at size index `size` with its baseline starting at
/// (x, y) px (y down), calling quad for each visible glyph (quad may be NULL
/// to measure only); glyphs the atlas lacks show as '?'. Returns the advance
/// width in px.
double amph_text_layout(const amph_text_atlas *a, int size, const char *text, double x, double y,
                        amph_text_quad_fn quad, void *ctx);

#ifdef __cplusplus
}
#endif

#endif
