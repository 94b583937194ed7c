// SPDX-License-Identifier: MIT
// amphibox — offscreen EGL: display on the device or surfaceless platform, an
// OpenGL ES 3.0 context without a surface, errors by name and hex code.
#define _GNU_SOURCE /* dl_iterate_phdr, RTLD_NODELETE */
#include "render_egl.h"

#include <dlfcn.h>
#include <link.h>
#include <malloc.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

struct amph_gl {
    EGLDisplay dpy;
    EGLContext ctx;
    amph_gl_info info;
};

/* ---------------------------------------------------------------- names */

int amph_gl_platform_parse(const char *word) {
    if (!word) return -1;
    if (!strcmp(word, "auto")) return AMPH_GL_AUTO;
    if (!strcmp(word, "surfaceless")) return AMPH_GL_SURFACELESS;
    if (!strcmp(word, "device")) return AMPH_GL_DEVICE;
    return -1;
}

const char *amph_gl_platform_name(int platform) {
    switch (platform) {
    case AMPH_GL_AUTO: return "auto";
    case AMPH_GL_SURFACELESS: return "surfaceless";
    case AMPH_GL_DEVICE: return "device";
    default: return "?";
    }
}

const char *amph_egl_error_name(int code) {
    switch (code) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE: return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP: return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW: return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST: return "EGL_CONTEXT_LOST";
    case EGL_BAD_DEVICE_EXT: return "EGL_BAD_DEVICE_EXT";
    default: return "EGL_UNKNOWN_ERROR";
    }
}

const char *amph_gl_error_name(unsigned code) {
    switch (code) {
    case GL_NO_ERROR: return "GL_NO_ERROR";
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_FRAMEBUFFER_COMPLETE: return "GL_FRAMEBUFFER_COMPLETE";
    case GL_FRAMEBUFFER_UNDEFINED: return "GL_FRAMEBUFFER_UNDEFINED";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT: return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_DIMENSIONS: return "GL_FRAMEBUFFER_INCOMPLETE_DIMENSIONS";
    case GL_FRAMEBUFFER_UNSUPPORTED: return "GL_FRAMEBUFFER_UNSUPPORTED";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE: return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    default: return "GL_UNKNOWN_ERROR";
    }
}

/* ---------------------------------------------------------------- driver messages */

// The last message the EGL driver sent through EGL_KHR_debug on this thread;
// appended to the next error so that "EGL_BAD_MATCH" comes with its reason.
static _Thread_local char t_egl_msg[256];

static void EGLAPIENTRY on_egl_debug(EGLenum error, const char *command, EGLint type,
                                     EGLLabelKHR thread_label, EGLLabelKHR object_label,
                                     const char *message) {
    (void)error; (void)type; (void)thread_label; (void)object_label;
    snprintf(t_egl_msg, sizeof t_egl_msg, "%s%s%s", command ? command : "",
             command && message ? ": " : "", message ? message : "");
}

static pthread_once_t g_debug_once = PTHREAD_ONCE_INIT;

static int has_ext(const char *list, const char *name) {
    if (!list || !name) return 0;
    size_t n = strlen(name);
    for (const char *p = list; (p = strstr(p, name)) != NULL; p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return 1;
    return 0;
}

static void install_debug(void) {
    const char *ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!has_ext(ext, "EGL_KHR_debug")) return;
    PFNEGLDEBUGMESSAGECONTROLKHRPROC control =
        (PFNEGLDEBUGMESSAGECONTROLKHRPROC)eglGetProcAddress("eglDebugMessageControlKHR");
    if (!control) return;
    const EGLAttrib attrs[] = {EGL_DEBUG_MSG_CRITICAL_KHR, EGL_TRUE, EGL_DEBUG_MSG_ERROR_KHR, EGL_TRUE,
                               EGL_NONE};
    control(on_egl_debug, attrs);
}

int amph_egl_fail(amph_err *err, const char *what) {
    EGLint code = eglGetError();
    int r;
    if (t_egl_msg[0])
        r = amph_errf(err, "%s: %s (0x%04X) [%s]", what, amph_egl_error_name(code), (unsigned)code, t_egl_msg);
    else
        r = amph_errf(err, "%s: %s (0x%04X)", what, amph_egl_error_name(code), (unsigned)code);
    t_egl_msg[0] = '\0';
    return r;
}

int amph_gl_check(amph_err *err, const char *what) {
    GLenum e = glGetError();
    if (e == GL_NO_ERROR) return 0;
    char buf[256];
    int n = snprintf(buf, sizeof buf, "%s: %s (0x%04X)", what, amph_gl_error_name(e), (unsigned)e);
    // GL keeps one flag per error kind: drain them all, so the next check starts clean.
    for (int i = 0; i < 8 && (e = glGetError()) != GL_NO_ERROR; i++)
        if (n > 0 && (size_t)n < sizeof buf)
            n += snprintf(buf + n, sizeof buf - (size_t)n, ", %s (0x%04X)", amph_gl_error_name(e), (unsigned)e);
    return amph_errf(err, "%s", buf);
}

/* ---------------------------------------------------------------- display references */

// eglTerminate is not reference counted: two amph_gl on one EGLDisplay (the
// same platform and device give the same handle) must not end each other.
static pthread_mutex_t g_dpy_lock = PTHREAD_MUTEX_INITIALIZER;
static struct { EGLDisplay dpy; int refs; } g_dpys[16];

static void dpy_ref(EGLDisplay d) {
    pthread_mutex_lock(&g_dpy_lock);
    int free_slot = -1;
    for (int i = 0; i < 16; i++) {
        if (g_dpys[i].refs > 0 && g_dpys[i].dpy == d) {
            g_dpys[i].refs++;
            pthread_mutex_unlock(&g_dpy_lock);
            return;
        }
        if (g_dpys[i].refs == 0 && free_slot < 0) free_slot = i;
    }
    if (free_slot >= 0) g_dpys[free_slot].dpy = d, g_dpys[free_slot].refs = 1;
    pthread_mutex_unlock(&g_dpy_lock);
}

// Drops one reference; terminates the display when it was the last.
static void dpy_unref(EGLDisplay d) {
    pthread_mutex_lock(&g_dpy_lock);
    int last = 1;
    for (int i = 0; i < 16; i++)
        if (g_dpys[i].refs > 0 && g_dpys[i].dpy == d) {
            last = --g_dpys[i].refs == 0;
            break;
        }
    if (last) eglTerminate(d);
    pthread_mutex_unlock(&g_dpy_lock);
}

/* ---------------------------------------------------------------- open */

// Initialises dpy and makes a GLES 3 context current; on failure leaves the
// display terminated (unless shared) and writes err.
static int make_context(amph_gl *gl, EGLDisplay dpy, const char *where, amph_err *err) {
    char what[160];
    EGLint major = 0, minor = 0;
    t_egl_msg[0] = '\0';
    if (!eglInitialize(dpy, &major, &minor)) {
        snprintf(what, sizeof what, "%s: eglInitialize", where);
        return amph_egl_fail(err, what);
    }
    dpy_ref(dpy);
    const char *ext = eglQueryString(dpy, EGL_EXTENSIONS);
    if (!has_ext(ext, "EGL_KHR_surfaceless_context")) {
        dpy_unref(dpy);
        return amph_errf(err, "%s: the display lacks EGL_KHR_surfaceless_context (needed to draw without a window)",
                         where);
    }
    if (!eglBindAPI(EGL_OPENGL_ES_API)) {
        snprintf(what, sizeof what, "%s: eglBindAPI(EGL_OPENGL_ES_API)", where);
        int r = amph_egl_fail(err, what);
        dpy_unref(dpy);
        return r;
    }
    const EGLint cattrs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
    EGLConfig cfg = NULL;
    EGLint ncfg = 0;
    if (!eglChooseConfig(dpy, cattrs, &cfg, 1, &ncfg) || ncfg < 1) {
        if (!has_ext(ext, "EGL_KHR_no_config_context")) {
            dpy_unref(dpy);
            return amph_errf(err, "%s: no EGL config renders OpenGL ES 3 (EGL_OPENGL_ES3_BIT) and the display "
                                  "lacks EGL_KHR_no_config_context", where);
        }
        cfg = (EGLConfig)0; // EGL_NO_CONFIG_KHR
    }
    const EGLint xattrs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
    EGLContext ctx = eglCreateContext(dpy, cfg, EGL_NO_CONTEXT, xattrs);
    if (ctx == EGL_NO_CONTEXT) {
        snprintf(what, sizeof what, "%s: eglCreateContext(OpenGL ES 3.0)", where);
        int r = amph_egl_fail(err, what);
        dpy_unref(dpy);
        return r;
    }
    if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
        snprintf(what, sizeof what, "%s: eglMakeCurrent", where);
        int r = amph_egl_fail(err, what);
        eglDestroyContext(dpy, ctx);
        dpy_unref(dpy);
        return r;
    }
    gl->dpy = dpy;
    gl->ctx = ctx;
    amph_gl_info *in = &gl->info;
    in->egl_major = major;
    in->egl_minor = minor;
    const char *s;
    s = (const char *)glGetString(GL_VENDOR);
    snprintf(in->vendor, sizeof in->vendor, "%s", s ? s : "?");
    s = (const char *)glGetString(GL_RENDERER);
    snprintf(in->renderer, sizeof in->renderer, "%s", s ? s : "?");
    s = (const char *)glGetString(GL_VERSION);
    snprintf(in->version, sizeof in->version, "%s", s ? s : "?");
    in->software = strstr(in->renderer, "llvmpipe") || strstr(in->renderer, "softpipe") ||
                   strstr(in->renderer, "swrast") || strstr(in->renderer, "SwiftShader");
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &in->max_renderbuffer_size);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, in->max_viewport);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &in->max_texture_size);
    glGetIntegerv(GL_MAX_SAMPLES, &in->max_samples);
    int gles_major = 0;
    if (sscanf(in->version, "OpenGL ES %d", &gles_major) != 1 || gles_major < 3) {
        amph_errf(err, "%s: the context is '%s', not OpenGL ES 3.0 or later", where, in->version);
        eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(dpy, ctx);
        dpy_unref(dpy);
        gl->dpy = EGL_NO_DISPLAY;
        return -1;
    }
    snprintf(what, sizeof what, "%s: querying GL limits", where);
    if (amph_gl_check(err, what)) {
        eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        eglDestroyContext(dpy, ctx);
        dpy_unref(dpy);
        gl->dpy = EGL_NO_DISPLAY;
        return -1;
    }
    return 0;
}

static int open_surfaceless(amph_gl *gl, const char *client_ext, amph_err *err) {
    if (!has_ext(client_ext, "EGL_MESA_platform_surfaceless"))
        return amph_errf(err, "surfaceless: EGL lacks EGL_MESA_platform_surfaceless (Mesa's EGL, package libegl-mesa0)");
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (!get_display) return amph_errf(err, "surfaceless: eglGetPlatformDisplayEXT is missing");
    t_egl_msg[0] = '\0';
    EGLDisplay dpy = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
    if (dpy == EGL_NO_DISPLAY) return amph_egl_fail(err, "surfaceless: eglGetPlatformDisplayEXT");
    if (make_context(gl, dpy, "surfaceless", err)) return -1;
    gl->info.platform = AMPH_GL_SURFACELESS;
    gl->info.device_index = -1;
    return 0;
}

static int open_device(amph_gl *gl, const char *client_ext, amph_err *err) {
    if (!has_ext(client_ext, "EGL_EXT_platform_device") || !has_ext(client_ext, "EGL_EXT_device_enumeration"))
        return amph_errf(err, "device: EGL lacks EGL_EXT_platform_device / EGL_EXT_device_enumeration");
    PFNEGLQUERYDEVICESEXTPROC query_devices = (PFNEGLQUERYDEVICESEXTPROC)eglGetProcAddress("eglQueryDevicesEXT");
    PFNEGLQUERYDEVICESTRINGEXTPROC query_string =
        (PFNEGLQUERYDEVICESTRINGEXTPROC)eglGetProcAddress("eglQueryDeviceStringEXT");
    PFNEGLGETPLATFORMDISPLAYEXTPROC get_display =
        (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
    if (!query_devices || !get_display)
        return amph_errf(err, "device: eglQueryDevicesEXT or eglGetPlatformDisplayEXT is missing");
    EGLDeviceEXT devs[16];
    EGLint n = 0;
    t_egl_msg[0] = '\0';
    if (!query_devices(16, devs, &n)) return amph_egl_fail(err, "device: eglQueryDevicesEXT");
    if (n <= 0) return amph_errf(err, "device: eglQueryDevicesEXT found no EGL device");
    // Hardware devices first, then software ones (EGL_MESA_device_software).
    int order[16], k = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; i < n; i++) {
            const char *dext = query_string ? query_string(devs[i], EGL_EXTENSIONS) : NULL;
            int soft = has_ext(dext, "EGL_MESA_device_software");
            if (soft == pass) order[k++] = i;
        }
    amph_err last = {{0}};
    for (int j = 0; j < k; j++) {
        int i = order[j];
        char where[48];
        snprintf(where, sizeof where, "device %d of %d", i, (int)n);
        t_egl_msg[0] = '\0';
        EGLDisplay dpy = get_display(EGL_PLATFORM_DEVICE_EXT, devs[i], NULL);
        if (dpy == EGL_NO_DISPLAY) {
            char what[96];
            snprintf(what, sizeof what, "%s: eglGetPlatformDisplayEXT", where);
            amph_egl_fail(&last, what);
            continue;
        }
        if (make_context(gl, dpy, where, &last) == 0) {
            gl->info.platform = AMPH_GL_DEVICE;
            gl->info.device_index = i;
            return 0;
        }
    }
    return amph_errf(err, "%s", last.msg);
}

/* Mesa unloads its driver (swrast_dri.so, libgallium, LLVM) at eglTerminate
   or at exit; LeakSanitizer then no longer sees the driver's globals, and the
   one-time allocations they hold show as leaks of "<unknown module>". Keeping
   each loaded GL driver mapped until the process ends lets a sanitizer build
   scan them (tests/lsan.supp lists what Mesa keeps). A reference that is never
   dropped, on modules already loaded: no cost otherwise. */
static int pin_driver(struct dl_phdr_info *info, size_t size, void *data) {
    (void)size, (void)data;
    const char *n = info->dlpi_name;
    if (n && (strstr(n, "_dri.so") || strstr(n, "libgallium") || strstr(n, "libEGL_mesa") || strstr(n, "libLLVM")))
        dlopen(n, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
    return 0;
}

/* llvmpipe's rasteriser threads (LP_NUM_THREADS, one a core by default)
   wait for each other at every read-back; beside the program's own drawing
   and encoder threads they cost more than they give: on 2 cores a 10 s clip
   took 4.1 s with them and 3.3 s with none (rasterising on the drawing
   thread). So, unless the user chose, llvmpipe gets the cores beyond those
   two, and none when that leaves fewer than two. Read when the driver
   starts its screen, so set before eglInitialize; other drivers ignore it. */
static void choose_llvmpipe_threads(void) {
    if (getenv("LP_NUM_THREADS")) return;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    long n = cores - 2 >= 2 ? cores - 2 : 0;
    if (n > 16) n = 16;
    char v[8];
    snprintf(v, sizeof v, "%ld", n);
    setenv("LP_NUM_THREADS", v, 0);
}

/* llvmpipe mallocs about 1.3 MB for each frame it draws (its bins) and
   frees it at the read-back; glibc then gives the top of the heap back to
   the kernel (brk, its trim threshold) and the next frame faults the same
   pages in again, zeroed: five brk calls and some 90 page faults a frame,
   most of the drawing thread's kernel time. Keeping up to 64 MiB of freed
   heap, and growing it 8 MiB at a time, took a 10 s clip's page faults from
   70 000 to 16 000 and its brk calls from 2 800 to 11, and its time from
   3.9-4.2 s to 3.3-3.4 s on 2 cores. Setting the trim threshold fixes the
   mmap threshold too (glibc stops adapting it), so that is raised as well,
   or blocks above 128 kB would be mapped and faulted in each frame instead.
   Process-wide, as glibc's allocator is; set once, before the first context,
   unless the user set glibc's malloc tunables. */
static void keep_freed_heap(void) {
#if defined(__GLIBC__) && defined(M_TRIM_THRESHOLD) && defined(M_TOP_PAD) && defined(M_MMAP_THRESHOLD)
    const char *t = getenv("GLIBC_TUNABLES");
    if (t && strstr(t, "glibc.malloc.")) return;
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
    mallopt(M_TOP_PAD, 8 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20); /* fixed once the trim threshold is set: frame buffers stay on the heap */
#endif
}

static pthread_once_t g_heap_once = PTHREAD_ONCE_INIT;

int amph_gl_open(amph_gl **out, int platform, amph_err *err) {
    *out = NULL;
    if (platform != AMPH_GL_AUTO && platform != AMPH_GL_SURFACELESS && platform != AMPH_GL_DEVICE)
        return amph_errf(err, "EGL platform %d is not auto, surfaceless or device", platform);
    pthread_once(&g_debug_once, install_debug);
    choose_llvmpipe_threads();
    pthread_once(&g_heap_once, keep_freed_heap);
    const char *client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!client_ext) {
        EGLint code = eglGetError();
        return amph_errf(err, "no EGL: eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS): %s (0x%04X); is an EGL "
                              "driver installed (libegl-mesa0 and libgl1-mesa-dri, or the NVIDIA driver)?",
                         amph_egl_error_name(code), (unsigned)code);
    }
    amph_gl *gl = calloc(1, sizeof *gl);
    if (!gl) return amph_errf(err, "EGL: out of memory");
    gl->dpy = EGL_NO_DISPLAY;
    amph_err e1 = {{0}}, e2 = {{0}};
    int ok;
    if (platform == AMPH_GL_SURFACELESS) {
        ok = open_surfaceless(gl, client_ext, &e1) == 0;
        if (!ok) amph_errf(err, "no EGL: %s", e1.msg);
    } else if (platform == AMPH_GL_DEVICE) {
        ok = open_device(gl, client_ext, &e1) == 0;
        if (!ok) amph_errf(err, "no EGL: %s", e1.msg);
    } else {
        ok = open_device(gl, client_ext, &e1) == 0 || open_surfaceless(gl, client_ext, &e2) == 0;
        if (!ok)
            amph_errf(err, "no EGL (platform auto): %s; %s; install libegl-mesa0 and libgl1-mesa-dri "
                           "(llvmpipe) or a GPU driver with EGL", e1.msg, e2.msg);
    }
    if (!ok) {
        free(gl);
        return -1;
    }
    dl_iterate_phdr(pin_driver, NULL);
    *out = gl;
    return 0;
}

void amph_gl_close(amph_gl *gl) {
    if (!gl) return;
    if (eglGetCurrentContext() == gl->ctx) eglMakeCurrent(gl->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(gl->dpy, gl->ctx);
    dpy_unref(gl->dpy);
    // Drop this thread's EGL state unless another context is still current here.
    if (eglGetCurrentContext() == EGL_NO_CONTEXT) eglReleaseThread();
    free(gl);
}

int amph_gl_is_current(const amph_gl *gl) { return eglGetCurrentContext() == gl->ctx; }

int amph_gl_ensure_current(amph_gl *gl, amph_err *err) {
    if (eglGetCurrentContext() == gl->ctx) return 0;
    return amph_gl_make_current(gl, err);
}

const amph_gl_info *amph_gl_get_info(const amph_gl *gl) { return &gl->info; }

int amph_gl_make_current(amph_gl *gl, amph_err *err) {
    t_egl_msg[0] = '\0';
    if (!eglBindAPI(EGL_OPENGL_ES_API)) return amph_egl_fail(err, "eglBindAPI(EGL_OPENGL_ES_API)");
    if (!eglMakeCurrent(gl->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, gl->ctx)) return amph_egl_fail(err, "eglMakeCurrent");
    return 0;
}

int amph_gl_release(amph_gl *gl, amph_err *err) {
    t_egl_msg[0] = '\0';
    if (!eglMakeCurrent(gl->dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT))
        return amph_egl_fail(err, "eglMakeCurrent(EGL_NO_CONTEXT)");
    return 0;
}

int amph_gl_check_size(const amph_gl *gl, int width, int height, int samples, amph_err *err) {
    const amph_gl_info *in = &gl->info;
    if (width < 1 || height < 1) return amph_errf(err, "render size %dx%d: width and height must be at least 1 px", width, height);
    if (width > in->max_renderbuffer_size || height > in->max_renderbuffer_size)
        return amph_errf(err, "render size %dx%d exceeds GL_MAX_RENDERBUFFER_SIZE %d of %s", width, height,
                         in->max_renderbuffer_size, in->renderer);
    if (width > in->max_viewport[0] || height > in->max_viewport[1])
        return amph_errf(err, "render size %dx%d exceeds GL_MAX_VIEWPORT_DIMS %dx%d of %s", width, height,
                         in->max_viewport[0], in->max_viewport[1], in->renderer);
    if (samples > in->max_samples)
        return amph_errf(err, "%dx MSAA exceeds GL_MAX_SAMPLES %d of %s (use aa 1, edge coverage, or aa %d)", samples,
                         in->max_samples, in->renderer, in->max_samples);
    return 0;
}
