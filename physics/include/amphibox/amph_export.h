// SPDX-License-Identifier: MIT
// amphibox — the export macro of the physics library's public API, and its
// version.
#ifndef AMPH_EXPORT_H
#define AMPH_EXPORT_H

#if defined(_WIN32) && defined(AMPH_SHARED)
#define AMPH_API __declspec(dllexport)
#elif defined(__GNUC__)
#define AMPH_API __attribute__((visibility("default")))
#else
#define AMPH_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/// The library's version, "MAJOR.MINOR.PATCH" (the project's version).
AMPH_API const char *amph_version(void);

#ifdef __cplusplus
}
#endif

#endif
