// SPDX-License-Identifier: MIT
// amphibox — live mode's growing text buffer and JSON escaping.
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "live_internal.h"

void live_buf_init(live_buf *b, size_t limit) {
    memset(b, 0, sizeof *b);
    b->limit = limit;
}

void live_buf_free(live_buf *b) {
    free(b->s);
    memset(b, 0, sizeof *b);
}

static int grow(live_buf *b, size_t more) {
    if (b->failed) return -1;
    if (b->n + more + 1 > b->limit) {
        b->failed = 1;
        return -1;
    }
    if (b->n + more + 1 <= b->cap) return 0;
    size_t cap = b->cap ? b->cap : 256;
    while (cap < b->n + more + 1) cap *= 2;
    if (cap > b->limit) cap = b->limit;
    char *s = realloc(b->s, cap);
    if (!s) {
        b->failed = 1;
        return -1;
    }
    b->s = s;
    b->cap = cap;
    return 0;
}

void live_buf_add(live_buf *b, const char *s, size_t n) {
    if (grow(b, n) != 0) return;
    memcpy(b->s + b->n, s, n);
    b->n += n;
    b->s[b->n] = '\0';
}

void live_buf_puts(live_buf *b, const char *s) { live_buf_add(b, s, strlen(s)); }

void live_buf_vprintf(live_buf *b, const char *fmt, va_list ap) {
    char small[512];
    va_list again;
    va_copy(again, ap);
    int w = vsnprintf(small, sizeof small, fmt, ap);
    if (w >= 0 && (size_t)w < sizeof small)
        live_buf_add(b, small, (size_t)w);
    else if (w >= 0 && grow(b, (size_t)w) == 0) {
        vsnprintf(b->s + b->n, (size_t)w + 1, fmt, again);
        b->n += (size_t)w;
    }
    va_end(again);
}

void live_buf_printf(live_buf *b, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    live_buf_vprintf(b, fmt, ap);
    va_end(ap);
}

void live_buf_json(live_buf *b, const char *s) {
    live_buf_add(b, "\"", 1);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        char esc[8];
        switch (*p) {
        case '"': live_buf_add(b, "\\\"", 2); break;
        case '\\': live_buf_add(b, "\\\\", 2); break;
        case '\n': live_buf_add(b, "\\n", 2); break;
        case '\r': live_buf_add(b, "\\r", 2); break;
        case '\t': live_buf_add(b, "\\t", 2); break;
        default:
            if (*p < 0x20) {
                snprintf(esc, sizeof esc, "\\u%04x", *p);
                live_buf_add(b, esc, 6);
            } else {
                live_buf_add(b, (const char *)p, 1);
            }
        }
    }
    live_buf_add(b, "\"", 1);
}

void live_buf_json_num(live_buf *b, double v) {
    if (isfinite(v))
        live_buf_printf(b, "%.9g", v);
    else
        live_buf_puts(b, "null");
}

char *live_buf_take(live_buf *b) {
    char *s = b->s ? b->s : strdup("");
    memset(b, 0, sizeof *b);
    return s;
}
