// SPDX-License-Identifier: MIT
// amphibox — PNG writer on libpng with a callback output.
#include "png_write.h"

#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>

typedef struct png_out {
    const amph_sink *sink;
    char msg[256]; ///< first failure, from libpng or the sink
} png_out;

static void on_png_error(png_structp png, png_const_charp msg) {
    png_out *o = png_get_error_ptr(png);
    if (!o->msg[0]) snprintf(o->msg, sizeof o->msg, "libpng: %s", msg);
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg) { (void)png, (void)msg; }

static void on_png_write(png_structp png, png_bytep data, size_t n) {
    png_out *o = png_get_io_ptr(png);
    if (o->sink->write(o->sink->ctx, data, n) != 0) {
        const char *why = o->sink->why ? o->sink->why(o->sink->ctx) : NULL;
        snprintf(o->msg, sizeof o->msg, "write failed: %s", why ? why : "the output refused the bytes");
        png_longjmp(png, 1);
    }
}

static void on_png_flush(png_structp png) { (void)png; }

/* The text the next PNG written on this thread carries (amph_png_set_comment). */
static _Thread_local char t_comment[8192];

void amph_png_set_comment(const char *text) { snprintf(t_comment, sizeof t_comment, "%s", text ? text : ""); }

int amph_png_write_sink(const amph_sink *sink, const uint8_t *rgba, int width, int height, size_t stride,
                        amph_err *err) {
    if (width < 1 || height < 1) return amph_errf(err, "PNG size %dx%d: must be at least 1x1 px", width, height);
    if (stride < (size_t)width * 4) return amph_errf(err, "PNG stride %zu is below 4 * width %d", stride, width);
    if (!sink || !sink->write) return amph_errf(err, "PNG: no output");
    png_out o = {.sink = sink};
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &o, on_png_error, on_png_warning);
    if (!png) return amph_errf(err, "PNG: out of memory");
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        return amph_errf(err, "PNG: out of memory");
    }
    // Nothing that changes after setjmp is read after a longjmp: no volatile needed.
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return amph_errf(err, "PNG: %s", o.msg[0] ? o.msg : "libpng failed");
    }
    png_set_write_fn(png, &o, on_png_write, on_png_flush);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    // Flat colours compress well with the Sub/Up filters at a modest level: a
    // 1280x720 frame takes about 60 % of the time of libpng's defaults (level
    // 6, all filters; 13 ms against 21 ms) for 1 % more bytes.
    png_set_compression_level(png, 4);
    png_set_filter(png, 0, PNG_FILTER_SUB | PNG_FILTER_UP);
    png_text text[2];
    int ntext = 0;
    text[ntext++] = (png_text){.compression = PNG_TEXT_COMPRESSION_NONE, .key = "Software", .text = "amphibox"};
    if (t_comment[0])
        text[ntext++] = (png_text){.compression = PNG_TEXT_COMPRESSION_NONE, .key = "Comment", .text = t_comment};
    png_set_text(png, info, text, ntext);
    png_write_info(png, info);
    png_set_filler(png, 0, PNG_FILLER_AFTER); // drops the 4th byte of each pixel
    for (int y = 0; y < height; y++) png_write_row(png, (png_const_bytep)(rgba + (size_t)y * stride));
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return 0;
}

int amph_png_write(const char *path, const uint8_t *rgba, int width, int height, size_t stride, amph_err *err) {
    amph_sink sink;
    if (amph_file_sink_open(&sink, path, err)) return -1;
    amph_err e = {{0}};
    if (amph_png_write_sink(&sink, rgba, width, height, stride, &e)) {
        sink.finish(sink.ctx, 0, NULL);
        return amph_errf(err, "'%s': %s", path, e.msg);
    }
    return sink.finish(sink.ctx, 1, err);
}
