// SPDX-License-Identifier: MIT
// Peak memory of whole amphibox processes: each command line runs in a
// child process of its own (the program built beside this one) and its peak
// resident set comes back through wait4. The figures that matter are
// ratios: a run ten times longer should take no more memory.
//
//   amph_bench_memory [PATH-TO-AMPHIBOX]
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#ifndef AMPHIBOX_EXE
#define AMPHIBOX_EXE "amphibox"
#endif

/* Runs `exe -c script` with its output thrown away; peak RSS in KiB, or -1. */
static long peak_kib(const char *exe, const char *script, double *wall) {
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        FILE *devnull = freopen("/dev/null", "w", stdout);
        (void)devnull;
        execl(exe, exe, "-c", script, (char *)NULL);
        _exit(127);
    }
    int status;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid) return -1;
    clock_gettime(CLOCK_MONOTONIC, &b);
    *wall = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "amph_bench_memory: '%s' failed (status %d)\n", script, status);
        return -1;
    }
    return ru.ru_maxrss;
}

int main(int argc, char **argv) {
    const char *exe = argc > 1 ? argv[1] : AMPHIBOX_EXE;
    static const char *const scripts[][2] = {
        /* a pool long enough for the hour (the robot swims 0.033 m/s) */
        {"set world.pool_length 200; run 36; metrics", "36 s run"},
        {"set world.pool_length 200; run 360; metrics", "360 s run"},
        {"set world.pool_length 200; run 3600; metrics", "3600 s run"},
        {"set sim.dt 1e-5; run 36; metrics", "36 s run at sim.dt 1e-5 (3.6 M steps)"},
        {"set world.pool_length 200; sweep motor.omega 20 40 10 settle 5 measure 100 threads 2", "sweep, 3 points of 105 s, 2 threads"},
        {"set world.pool_length 200; sweep motor.omega 20 40 10 settle 5 measure 1000 threads 2", "sweep, 3 points of 1005 s, 2 threads"},
    };
    const size_t n = sizeof scripts / sizeof scripts[0];
    long kib[sizeof scripts / sizeof scripts[0]];
    printf("%-44s %12s %10s\n", "process (amphibox -c ...)", "peak RSS", "wall");
    for (size_t i = 0; i < n; i++) {
        double wall = 0.0;
        kib[i] = peak_kib(exe, scripts[i][0], &wall);
        if (kib[i] < 0) return 1;
        printf("%-44s %8.1f MiB %8.2f s\n", scripts[i][1], (double)kib[i] / 1024.0, wall);
    }
    printf("3600 s run / 360 s run: %.3f (goal: within 10 %%)\n", (double)kib[2] / (double)kib[1]);
    printf("1005 s points / 105 s points: %.3f\n", (double)kib[5] / (double)kib[4]);
    return 0;
}
