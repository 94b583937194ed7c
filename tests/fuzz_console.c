// SPDX-License-Identifier: MIT
// amphibox — libFuzzer target: arbitrary bytes as console text, run by a
// fresh console each time. Simulations are capped (max_sim_seconds) so that
// `run 1e9` is an error, not a hang; file writes are off, so that a generated
// `sweep ... out PATH` cannot touch the file system. Build it with
// -DAMPH_FUZZ=ON and clang (tests/CMakeLists.txt), then for example
//
//   build-fuzz/tests/amph_fuzz_console -max_total_time=300 -timeout=10 \
//       -dict=tests/fuzz_console.dict corpus/ </dev/null
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "console.h"

/// Simulated seconds one fuzzed command may ask for.
#define FUZZ_MAX_SIM_SECONDS 0.05

static FILE *g_sink;

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv) {
    (void)argc;
    (void)argv;
    g_sink = fopen("/dev/null", "w");
    return g_sink ? 0 : -1;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char *text = malloc(size + 1);
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    amph_err err;
    amph_console *c = amph_app_console_create(g_sink, g_sink, &err); /* every module of the build */
    if (c) {
        amph_console_set_max_sim_seconds(c, FUZZ_MAX_SIM_SECONDS);
        amph_console_allow_writes(c, 0);
        amph_console_exec(c, text, "fuzz");
        amph_console_destroy(c);
    }
    free(text);
    return 0;
}
