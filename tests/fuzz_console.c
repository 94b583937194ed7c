// SPDX-License-Identifier: MIT
// amphibox — libFuzzer target: arbitrary bytes as console text, run by a
// fresh console each time. Simulations are capped (max_sim_seconds) so that
// `run 1e9` is an error, not a hang. File writes are on (sweep CSVs, stills,
// clips, their folders and temporary files are fuzzed too), confined to a
// fresh folder: at start-up the process makes one with mkdtemp (under
// $TMPDIR, else /tmp); each input runs with that folder as its working
// folder (chdir in, then back: libFuzzer reads its corpus, dictionary and
// artifact paths relative to where it started, and a crash or timeout
// artifact goes to an absolute -artifact_prefix, the starting folder unless
// given), an input whose paths could leave the folder, or that names live
// mode, is skipped (see confined()), the folder is emptied after each input and removed at exit.
// Standard output (`out -`, `snapshot -`) goes to /dev/null.
// Build it with -DAMPH_FUZZ=ON and clang (tests/CMakeLists.txt), then e.g.
//
//   build-fuzz/tests/amph_fuzz_console -max_total_time=300 -timeout=10 \
//       -dict=tests/fuzz_console.dict corpus/ </dev/null
#define _XOPEN_SOURCE 700 /* nftw */
#include <fcntl.h>
#include <ftw.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app.h"
#include "console.h"

/// Simulated seconds one fuzzed command may ask for.
#define FUZZ_MAX_SIM_SECONDS 0.05

static FILE *g_sink;
/// The folder the outputs go to (the working folder of an input), absolute.
static char g_dir[4096];
/// The folder the process started in (libFuzzer's files are relative to it).
static int g_home = -1;
static char **g_argv;

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/// 1 when every path the input can name stays inside the working folder: no
/// ".." anywhere, and every '/' right after a letter or digit, so that no
/// word (quoted or not) can begin with '/' and be absolute. Relative names
/// with '/' ("a/b.csv", and units such as rad/s) are kept. The folder holds
/// only what the inputs wrote: no symbolic links lead out of it.
static int confined(const char *text, size_t size) {
    /* live mode serves on a port and `live wait` waits for Ctrl-C: it has
       tests of its own (test_live.c, live_browser_test.py) */
    for (size_t i = 0; i + 4 <= size; i++)
        if (!memcmp(text + i, "live", 4)) return 0;
    for (size_t i = 0; i < size; i++) {
        if (text[i] == '.' && i + 1 < size && text[i + 1] == '.') return 0;
        if (text[i] == '/') {
            unsigned char b = i ? (unsigned char)text[i - 1] : 0;
            if (!((b >= 'a' && b <= 'z') || (b >= 'A' && b <= 'Z') || (b >= '0' && b <= '9'))) return 0;
        }
    }
    return 1;
}

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw) {
    (void)st;
    (void)flag;
    if (ftw->level == 0) return 0; /* the folder itself stays */
    if (remove(path) != 0) {
        fprintf(stderr, "fuzz_console: cannot remove %s\n", path);
        abort();
    }
    return 0;
}

/// Removes everything inside g_dir: depth first, never following a link
/// (a link itself is removed), never crossing into another file system.
static void empty_dir(void) {
    if (g_dir[0] && nftw(g_dir, remove_entry, 16, FTW_DEPTH | FTW_PHYS | FTW_MOUNT) != 0) {
        fprintf(stderr, "fuzz_console: cannot empty %s\n", g_dir);
        abort();
    }
}

static void remove_dir(void) {
    empty_dir();
    if (g_dir[0]) rmdir(g_dir);
}

/// "FLAG=VALUE" with a relative VALUE made absolute against home (a new
/// string, kept for the process's life), else arg itself.
static char *absolute_flag(char *arg, const char *flag, const char *home) {
    size_t n = strlen(flag);
    if (strncmp(arg, flag, n) != 0 || arg[n] == '/') return arg;
    size_t len = strlen(home) + strlen(arg) + 2;
    char *a = malloc(len);
    if (a) snprintf(a, len, "%s%s/%s", flag, home, arg + n);
    return a ? a : arg;
}

/// libFuzzer parses its flags after LLVMFuzzerInitialize: where a crash or a
/// timeout is written (while an input runs inside g_dir) is made absolute,
/// the starting folder by default, so that emptying g_dir never takes it.
static void absolute_artifacts(int *argc, char ***argv, const char *home) {
    size_t len = strlen(home) + sizeof "-artifact_prefix=/";
    char *prefix = malloc(len);
    g_argv = calloc((size_t)*argc + 2, sizeof *g_argv);
    if (!prefix || !g_argv) {
        fprintf(stderr, "fuzz_console: out of memory\n");
        exit(1);
    }
    snprintf(prefix, len, "-artifact_prefix=%s/", home);
    int n = 0;
    g_argv[n++] = (*argv)[0];
    g_argv[n++] = prefix; /* a later -artifact_prefix wins */
    for (int i = 1; i < *argc; i++)
        g_argv[n++] = absolute_flag(absolute_flag((*argv)[i], "-artifact_prefix=", home),
                                    "-exact_artifact_path=", home);
    g_argv[n] = NULL;
    *argc = n;
    *argv = g_argv;
}

int LLVMFuzzerInitialize(int *argc, char ***argv) {
    g_sink = fopen("/dev/null", "w");
    if (!g_sink || !freopen("/dev/null", "w", stdout)) return -1;
    char home[sizeof g_dir];
    g_home = open(".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (g_home < 0 || !getcwd(home, sizeof home)) {
        fprintf(stderr, "fuzz_console: cannot open the working folder\n");
        exit(1);
    }
    absolute_artifacts(argc, argv, home);
    const char *tmp = getenv("TMPDIR");
    if (!tmp || tmp[0] != '/') tmp = "/tmp";
    char dir[sizeof g_dir];
    if (snprintf(dir, sizeof dir, "%s/amph-fuzz.XXXXXX", tmp) >= (int)sizeof dir || !mkdtemp(dir) ||
        !realpath(dir, g_dir)) {
        fprintf(stderr, "fuzz_console: cannot make a folder under %s\n", tmp);
        exit(1);
    }
    fprintf(stderr, "fuzz_console: outputs in %s\n", g_dir);
    atexit(remove_dir);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static char cwd_check[sizeof g_dir];
    if (!confined((const char *)data, size)) return 0;
    char *text = malloc(size + 1);
    if (!text) return 0;
    if (chdir(g_dir) != 0) {
        fprintf(stderr, "fuzz_console: cannot enter %s\n", g_dir);
        abort();
    }
    memcpy(text, data, size);
    text[size] = '\0';
    amph_err err;
    amph_console *c = amph_app_console_create(g_sink, g_sink, &err); /* every module of the build */
    if (c) {
        amph_console_set_max_sim_seconds(c, FUZZ_MAX_SIM_SECONDS);
        amph_console_allow_writes(c, 1);
        if (amph_console_exec(c, text, "fuzz") == 0) amph_console_finish(c, &err); /* as main does */
        amph_console_destroy(c);
    }
    free(text);
    if (getcwd(cwd_check, sizeof cwd_check) == NULL || strcmp(cwd_check, g_dir) != 0) {
        fprintf(stderr, "fuzz_console: the working folder changed\n");
        abort();
    }
    if (fchdir(g_home) != 0) abort();
    empty_dir();
    return 0;
}
