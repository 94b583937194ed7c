// SPDX-License-Identifier: MIT
// amphibox — one error convention for the whole project.
//
// Contract: a function that can fail returns 0 on success and a negative value
// on error; when it fails it writes one line (no trailing newline) into the
// amph_err it was given. Callers add where the error came from (FILE:LINE, -c,
// the REPL) and print it.
#ifndef AMPH_ERROR_H
#define AMPH_ERROR_H

#include <stddef.h>

#include "amph_export.h"

#ifdef __cplusplus
extern "C" {
#endif

/// One error message, filled by a failing call.
typedef struct amph_err {
    char msg[512];
} amph_err;

/// Writes a printf-style message into err (may be NULL) and returns -1.
AMPH_API int amph_errf(amph_err *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#ifdef __cplusplus
}
#endif

#endif
