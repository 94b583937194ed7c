// SPDX-License-Identifier: MIT
// amphibox — an offscreen OpenGL ES 3.0 context through EGL, with no window:
// the surfaceless platform (EGL_MESA_platform_surfaceless: Mesa's llvmpipe, what
// CI and most servers have) or the device platform (EGL_EXT_platform_device:
// the NVIDIA driver, and Mesa's software device too). One init/close pair.
//
// Error contract: functions returning int give 0 on success and a negative
// value on error, with a one-line message in *err naming every EGL or GL error
// by name and hex code, e.g. "eglCreateContext: EGL_BAD_MATCH (0x3009)".
#ifndef AMPH_RENDER_EGL_H
#define AMPH_RENDER_EGL_H

#include "amph_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- platform */

/// Which EGL platform amph_gl_open uses.
typedef enum amph_gl_platform {
    /// The device platform first (a GPU device before Mesa's software device),
    /// then the surfaceless platform. Device first because it is the only
    /// headless path the NVIDIA driver offers, and on a Mesa-only machine it
    /// reaches the same llvmpipe as surfaceless does.
    AMPH_GL_AUTO = 0,
    AMPH_GL_SURFACELESS = 1, ///< EGL_MESA_platform_surfaceless only
    AMPH_GL_DEVICE = 2,      ///< EGL_EXT_platform_device only
} amph_gl_platform;

/// "auto", "surfaceless" or "device" to an amph_gl_platform; negative if none.
int amph_gl_platform_parse(const char *word);
/// The name of a platform ("auto", "surfaceless", "device"; "?" if invalid).
const char *amph_gl_platform_name(int platform);

/* ---------------------------------------------------------------- context */

/// An EGL display and an OpenGL ES 3.0 context, current on one thread.
typedef struct amph_gl amph_gl;

/// What the context is and what it can do (filled by amph_gl_open).
typedef struct amph_gl_info {
    int platform;              ///< AMPH_GL_SURFACELESS or AMPH_GL_DEVICE: what auto chose
    int device_index;          ///< device platform: index into eglQueryDevicesEXT; else -1
    int software;              ///< 1: a software rasteriser (llvmpipe, softpipe, swrast)
    int egl_major, egl_minor;  ///< EGL version of the display
    char vendor[64];           ///< GL_VENDOR
    char renderer[128];        ///< GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
    char version[128];         ///< GL_VERSION, e.g. "OpenGL ES 3.2 Mesa 22.3.6"
    int max_renderbuffer_size; ///< px, GL_MAX_RENDERBUFFER_SIZE
    int max_viewport[2];       ///< px, GL_MAX_VIEWPORT_DIMS (width, height)
    int max_texture_size;      ///< px, GL_MAX_TEXTURE_SIZE
    int max_samples;           ///< GL_MAX_SAMPLES (largest MSAA sample count)
} amph_gl_info;

/// Opens an EGL display on `platform` (amph_gl_platform), makes an OpenGL ES
/// 3.0 context with no surface and makes it current on the calling thread.
/// Where no EGL can be had the message says what was tried and what is missing.
int amph_gl_open(amph_gl **out, int platform, amph_err *err);

/// Releases the context and the display (NULL is fine): the display is
/// terminated when its last amph_gl closes. Another context current on the
/// calling thread stays current.
void amph_gl_close(amph_gl *gl);

/// The context's description and limits.
const amph_gl_info *amph_gl_get_info(const amph_gl *gl);

/// Makes the context current on the calling thread (after it was released on
/// another with amph_gl_release).
int amph_gl_make_current(amph_gl *gl, amph_err *err);

/// Makes the context current on the calling thread if it is not already
/// (a cheap check); the renderer calls it before its GL work.
int amph_gl_ensure_current(amph_gl *gl, amph_err *err);

/// Makes no context current on the calling thread.
int amph_gl_release(amph_gl *gl, amph_err *err);
/// 1 when gl's context is current on the calling thread.
int amph_gl_is_current(const amph_gl *gl);

/// Checks a width x height (px) framebuffer against the context's
/// GL_MAX_RENDERBUFFER_SIZE and GL_MAX_VIEWPORT_DIMS, and `samples` (0: none)
/// against GL_MAX_SAMPLES; the message names the limit that refused it.
int amph_gl_check_size(const amph_gl *gl, int width, int height, int samples, amph_err *err);

/* ---------------------------------------------------------------- errors */

/// The name of an EGL error code, e.g. "EGL_BAD_MATCH"; "EGL_UNKNOWN_ERROR" if unknown.
const char *amph_egl_error_name(int code);
/// The name of a GL error or framebuffer status, e.g. "GL_INVALID_OPERATION".
const char *amph_gl_error_name(unsigned code);

/// Writes "what: EGL_NAME (0xCODE)" for eglGetError() (plus the driver's
/// EGL_KHR_debug message if one came) into err; returns -1.
int amph_egl_fail(amph_err *err, const char *what);

/// Drains glGetError(); if any error was pending writes
/// "what: GL_NAME (0xCODE)[, ...]" into err and returns -1, else returns 0.
int amph_gl_check(amph_err *err, const char *what);

#ifdef __cplusplus
}
#endif

#endif
