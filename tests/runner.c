// SPDX-License-Identifier: MIT
// amphibox — test runner: `amph_tests [FILTER] [-LEAVE ...]` runs every
// registered test whose "suite.name" contains FILTER and none of the LEAVE
// strings (so that a suite can be cut into ctest entries with none lost);
// exit status 1 when any fails, or when none matches.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "amph_clock.h"
#include "ensure.h"

typedef struct {
    const char *suite, *name;
    amph_test_fn fn;
} test_entry;

static test_entry g_tests[512];
static int g_ntests;

void amph_test_register(const char *suite, const char *name, amph_test_fn fn) {
    if (g_ntests < (int)(sizeof g_tests / sizeof g_tests[0]))
        g_tests[g_ntests++] = (test_entry){suite, name, fn};
}

static int by_name(const void *a, const void *b) {
    const test_entry *x = a, *y = b;
    int c = strcmp(x->suite, y->suite);
    return c ? c : strcmp(x->name, y->name);
}

int main(int argc, char **argv) {
    const char *filter = argc > 1 ? argv[1] : "";
    qsort(g_tests, (size_t)g_ntests, sizeof g_tests[0], by_name);
    int ran = 0, failed = 0;
    for (int i = 0; i < g_ntests; i++) {
        char full[256];
        snprintf(full, sizeof full, "%s.%s", g_tests[i].suite, g_tests[i].name);
        if (!strstr(full, filter)) continue;
        int leave = 0;
        for (int a = 2; a < argc; a++) leave |= argv[a][0] == '-' && strstr(full, argv[a] + 1) != NULL;
        if (leave) continue;
        double t0 = amph_clock_seconds();
        int f = 0;
        g_tests[i].fn(&f);
        double s = amph_clock_seconds() - t0;
        printf("%-4s %s (%.2f s)\n", f ? "FAIL" : "ok", full, s);
        fflush(stdout);
        ran++;
        failed += f;
    }
    printf("%d tests, %d failed\n", ran, failed);
    if (ran == 0) {
        fprintf(stderr, "amph_tests: no test matches '%s'\n", filter);
        return 1;
    }
    return failed ? 1 : 0;
}
