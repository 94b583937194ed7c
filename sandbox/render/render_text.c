// SPDX-License-Identifier: MIT
// amphibox — FreeType glyph atlas and UTF-8 layout.
#include "render_text.h"

#include <ft2build.h>
#include FT_FREETYPE_H
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

// Code points in the atlas, as ranges [first, last].
static const uint32_t k_ranges[][2] = {
    {0x20, 0x7E},     // ASCII
    {0xA0, 0xFF},     // Latin-1: ° ± µ · × ...
    {0x391, 0x3A9},   // Greek capitals
    {0x3B1, 0x3C9},   // Greek small: ω θ τ ...
    {0x2013, 0x2014}, // – —
    {0x2026, 0x2026}, // …
    {0x2190, 0x2193}, // ← ↑ → ↓
    {0x2212, 0x2212}, // − (minus)
};
#define NRANGES (int)(sizeof k_ranges / sizeof k_ranges[0])

typedef struct glyph {
    uint16_t x, y, w, h; ///< atlas rectangle, px
    int16_t left, top;   ///< bitmap offset from the pen: right, up (px)
    float advance;       ///< px
} glyph;

typedef struct face_size {
    int px;
    double ascent, descent, line;
    glyph *g; ///< one per code point in k_ranges order
} face_size;

struct amph_text_atlas {
    int nsizes, nglyphs;
    face_size size[AMPH_TEXT_MAX_SIZES];
    int w, h;
    unsigned char *pix;
};

static int glyph_count(void) {
    int n = 0;
    for (int i = 0; i < NRANGES; i++) n += (int)(k_ranges[i][1] - k_ranges[i][0] + 1);
    return n;
}

// Index of code point cp in the atlas, or -1.
static int glyph_index(uint32_t cp) {
    int base = 0;
    for (int i = 0; i < NRANGES; i++) {
        if (cp >= k_ranges[i][0] && cp <= k_ranges[i][1]) return base + (int)(cp - k_ranges[i][0]);
        base += (int)(k_ranges[i][1] - k_ranges[i][0] + 1);
    }
    return -1;
}

static uint32_t glyph_codepoint(int index) {
    for (int i = 0; i < NRANGES; i++) {
        int n = (int)(k_ranges[i][1] - k_ranges[i][0] + 1);
        if (index < n) return k_ranges[i][0] + (uint32_t)index;
        index -= n;
    }
    return '?';
}

void amph_text_atlas_close(amph_text_atlas *a) {
    if (!a) return;
    for (int i = 0; i < a->nsizes; i++) free(a->size[i].g);
    free(a->pix);
    free(a);
}

int amph_text_atlas_open(amph_text_atlas **out, const char *font_path, const int *px_sizes, int n, amph_err *err) {
    *out = NULL;
    if (!font_path) font_path = AMPH_FONT_DEFAULT;
    if (n < 1 || n > AMPH_TEXT_MAX_SIZES) return amph_errf(err, "text: %d font sizes (1..%d allowed)", n, AMPH_TEXT_MAX_SIZES);
    for (int i = 0; i < n; i++)
        if (px_sizes[i] < 4 || px_sizes[i] > 200) return amph_errf(err, "text: font size %d px is not in 4..200", px_sizes[i]);
    FT_Library lib;
    FT_Error fe = FT_Init_FreeType(&lib);
    if (fe) return amph_errf(err, "text: FreeType init failed (error %d)", fe);
    FT_Face face;
    fe = FT_New_Face(lib, font_path, 0, &face);
    if (fe) {
        FT_Done_FreeType(lib);
        return amph_errf(err, "text: cannot load font '%s' (FreeType error 0x%02X%s)", font_path, (unsigned)fe,
                         fe == FT_Err_Cannot_Open_Resource ? ": no such file; install fonts-dejavu-core" : "");
    }
    amph_text_atlas *a = calloc(1, sizeof *a);
    if (!a) goto oom;
    a->nsizes = n;
    a->nglyphs = glyph_count();
    // Rasterise each glyph into a shelf-packed atlas 512 px wide, growing in height.
    a->w = 512;
    a->h = 256;
    a->pix = calloc((size_t)a->w * (size_t)a->h, 1);
    if (!a->pix) goto oom;
    int pen_x = 1, pen_y = 1, shelf = 0;
    for (int s = 0; s < n; s++) {
        face_size *fs = &a->size[s];
        fs->px = px_sizes[s];
        fs->g = calloc((size_t)a->nglyphs, sizeof *fs->g);
        if (!fs->g) goto oom;
        if ((fe = FT_Set_Pixel_Sizes(face, 0, (FT_UInt)fs->px))) {
            amph_errf(err, "text: font '%s' cannot be set to %d px (FreeType error 0x%02X)", font_path, fs->px, (unsigned)fe);
            goto fail;
        }
        fs->ascent = (double)face->size->metrics.ascender / 64.0;
        fs->descent = -(double)face->size->metrics.descender / 64.0;
        fs->line = (double)face->size->metrics.height / 64.0;
        for (int i = 0; i < a->nglyphs; i++) {
            uint32_t cp = glyph_codepoint(i);
            FT_UInt gi = FT_Get_Char_Index(face, cp);
            if (gi == 0 && cp != ' ') continue; // not in the font: w = 0, advance = 0
            if (FT_Load_Glyph(face, gi, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT)) continue;
            FT_GlyphSlot slot = face->glyph;
            FT_Bitmap *bm = &slot->bitmap;
            glyph *g = &fs->g[i];
            g->advance = (float)slot->advance.x / 64.0f;
            g->left = (int16_t)slot->bitmap_left;
            g->top = (int16_t)slot->bitmap_top;
            g->w = (uint16_t)bm->width;
            g->h = (uint16_t)bm->rows;
            if (!bm->width || !bm->rows) continue;
            if (pen_x + (int)bm->width + 1 > a->w) {
                pen_x = 1;
                pen_y += shelf + 1;
                shelf = 0;
            }
            while (pen_y + (int)bm->rows + 1 > a->h) {
                if (a->h >= 4096) {
                    amph_errf(err, "text: glyphs of '%s' do not fit a 512x4096 atlas", font_path);
                    goto fail;
                }
                unsigned char *p = realloc(a->pix, (size_t)a->w * (size_t)a->h * 2);
                if (!p) goto oom;
                memset(p + (size_t)a->w * (size_t)a->h, 0, (size_t)a->w * (size_t)a->h);
                a->pix = p;
                a->h *= 2;
            }
            for (unsigned r = 0; r < bm->rows; r++)
                memcpy(a->pix + (size_t)(pen_y + (int)r) * (size_t)a->w + (size_t)pen_x,
                       bm->buffer + (ptrdiff_t)r * bm->pitch, bm->width);
            g->x = (uint16_t)pen_x;
            g->y = (uint16_t)pen_y;
            pen_x += (int)bm->width + 1;
            if ((int)bm->rows > shelf) shelf = (int)bm->rows;
        }
    }
    FT_Done_Face(face);
    FT_Done_FreeType(lib);
    *out = a;
    return 0;
oom:
    amph_errf(err, "text: out of memory");
fail:
    amph_text_atlas_close(a);
    FT_Done_Face(face);
    FT_Done_FreeType(lib);
    return -1;
}

const unsigned char *amph_text_atlas_pixels(const amph_text_atlas *a, int *w, int *h) {
    *w = a->w;
    *h = a->h;
    return a->pix;
}

void amph_text_metrics(const amph_text_atlas *a, int size, double *ascent, double *descent, double *line_height) {
    if (size < 0) size = 0;
    if (size >= a->nsizes) size = a->nsizes - 1;
    const face_size *fs = &a->size[size];
    if (ascent) *ascent = fs->ascent;
    if (descent) *descent = fs->descent;
    if (line_height) *line_height = fs->line;
}

// Decodes one UTF-8 sequence at *s, advancing it; malformed bytes give U+FFFD.
static uint32_t utf8_next(const unsigned char **s) {
    const unsigned char *p = *s;
    uint32_t c = *p++;
    int extra = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : -1;
    if (extra < 0) {
        *s = p;
        return 0xFFFD;
    }
    c &= extra == 0 ? 0x7F : (0x3F >> extra);
    for (int i = 0; i < extra; i++) {
        if ((*p & 0xC0) != 0x80) {
            *s = p;
            return 0xFFFD;
        }
        c = (c << 6) | (*p++ & 0x3F);
    }
    *s = p;
    return c;
}

double amph_text_layout(const amph_text_atlas *a, int size, const char *text, double x, double y,
                        amph_text_quad_fn quad, void *ctx) {
    if (!text) return 0.0;
    if (size < 0) size = 0;
    if (size >= a->nsizes) size = a->nsizes - 1;
    const face_size *fs = &a->size[size];
    const float iw = 1.0f / (float)a->w, ih = 1.0f / (float)a->h;
    double pen = x;
    const float by = (float)floor(y + 0.5); // whole pixels keep hinted glyphs crisp
    const unsigned char *s = (const unsigned char *)text;
    int qmark = glyph_index('?');
    while (*s) {
        uint32_t cp = utf8_next(&s);
        int i = glyph_index(cp);
        const glyph *g = i >= 0 ? &fs->g[i] : NULL;
        if (!g || (g->advance == 0.0f && g->w == 0)) g = &fs->g[qmark];
        if (quad && g->w && g->h) {
            float gx = (float)floor(pen + 0.5) + (float)g->left;
            float gy = by - (float)g->top;
            quad(ctx, gx, gy, gx + (float)g->w, gy + (float)g->h, (float)g->x * iw, (float)g->y * ih,
                 (float)(g->x + g->w) * iw, (float)(g->y + g->h) * ih);
        }
        pen += g->advance;
    }
    return pen - x;
}
