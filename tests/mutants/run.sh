#!/bin/sh
# SPDX-License-Identifier: MIT
# Mutation campaign: every tests/mutants/NN-name.patch is a deliberate bug in
# the physics, metrics, film or sweep code; the test suite must catch each.
#
#   sh tests/mutants/run.sh [PATTERN]
#
# Copies the repository's tracked and untracked-not-ignored files into a
# scratch folder (mktemp -d), configures one RelWithDebInfo build there
# (scratch/build, as the default preset), builds it once and checks that the
# unmutated suite passes. Then, for each patch in order (only those whose
# name contains PATTERN, when given): applies it, rebuilds incrementally, runs
# the ctest entries its "killed-by:" line names (the ones that caught it last
# time), and only if they pass `ctest --test-dir build -j2 --stop-on-failure`
# (output to a log file), and records "killed" (the build or a test failed)
# or "survived", reverts the patch and goes on. Prints a table (patch, result, what killed it, seconds)
# and the total time, removes the scratch folder, and exits 1 if any mutant
# survived or failed to apply (2 if the unmutated build or suite fails).
#
# Environment (optional):
#   MUTANTS_EXCLUDE  ctest -E regex: suites left out of every run (baseline
#                    included). Default 'determinism|ground|docs':
#                    determinism's pinned hashes catch any change at all, and
#                    docs' digits of the documents, so a mutant must be caught
#                    by a check of the code itself; ground's ensembles of
#                    walking runs take a minute and a half, which every
#                    mutant's run would wait for (no mutant here is one only
#                    it would catch); set it to '' to count all three
#   MUTANTS_TIMEOUT  seconds one mutant's ctest may take (default 300); a run
#                    cut off by it counts as killed ("timeout")
#   MUTANTS_KEEP=1   keep the scratch folder (its path is printed)
#   MUTANTS_HINTS=write  rewrite each patch's "killed-by:" line (its second
#                    line) with what caught it this time. The line is only a
#                    hint of what to run first: a stale one costs time, never
#                    a verdict, since the rest of the suite runs after it
set -eu

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
pattern=${1:-}
exclude=${MUTANTS_EXCLUDE-determinism|ground|docs}
limit=${MUTANTS_TIMEOUT:-300}

now() { date +%s; }
t_start=$(now)

# the patches to run, in order
count=0
for p in "$here"/*.patch; do
    [ -f "$p" ] || continue
    case $(basename "$p" .patch) in *"$pattern"*) count=$((count + 1)) ;; esac
done
if [ "$count" = 0 ]; then
    echo "mutants: no patch in $here matches '$pattern'" >&2
    exit 1
fi

scratch=$(mktemp -d "${TMPDIR:-/tmp}/amph-mutants.XXXXXX")
cleanup() {
    if [ "${MUTANTS_KEEP:-0}" = 1 ]; then
        echo "mutants: scratch folder kept: $scratch"
    else
        rm -rf -- "$scratch"
    fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# ---- the copy: tracked and untracked-not-ignored files that exist
src="$scratch/src"
mkdir "$src"
(cd "$root" && git ls-files -z -co --exclude-standard |
    xargs -0 sh -c 'for f; do [ -f "$f" ] || [ -L "$f" ] && printf "%s\0" "$f"; done; exit 0' sh |
    tar --null -T - -cf -) | (cd "$src" && tar -xf -)
cd "$src"

run_ctest() { # $1: log file, then extra ctest arguments
    clog=$1
    shift
    set -- --test-dir build -j2 "$@"
    [ -n "$exclude" ] && set -- "$@" -E "$exclude"
    if command -v timeout >/dev/null 2>&1; then
        timeout "$limit" ctest "$@" >"$clog" 2>&1
    else
        ctest "$@" >"$clog" 2>&1
    fi
}

# names of the failed suites in a ctest log, comma separated
failed_suites() {
    sed -n 's/^[[:space:]]*[0-9][0-9]* - \([^ ]*\) .*/\1/p' "$1" | paste -sd, -
}

# ---- one build, and the unmutated suite
logs="$scratch/logs"
mkdir "$logs"
echo "mutants: building the unmutated tree in $src/build"
if ! cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$logs/configure.log" 2>&1 ||
    ! cmake --build build -j2 >"$logs/build.log" 2>&1; then
    tail -n 30 "$logs/configure.log" "$logs/build.log" 2>/dev/null || true
    echo "mutants: the unmutated tree does not build" >&2
    exit 2
fi
t0=$(now)
if ! run_ctest "$logs/baseline.log"; then
    tail -n 30 "$logs/baseline.log"
    echo "mutants: the unmutated suite fails ($(failed_suites "$logs/baseline.log")): fix it first" >&2
    exit 2
fi
echo "mutants: unmutated suite passes ($(($(now) - t0)) s; build and copy $((t0 - t_start)) s)"

# ctest starts the costliest suites first (by the times it keeps in
# CTestCostData.txt) and the ones that failed last time before those. For a
# mutant the fastest suites should go first, so that --stop-on-failure stops
# early: the baseline's times, ranked so that the fastest suite has the
# highest cost, are put back before every run. Only the order depends on it.
costs=build/Testing/Temporary/CTestCostData.txt
ranked="$scratch/costs"
if [ -f "$costs" ]; then
    sed '/^---/,$d' "$costs" | sort -k3,3g | awk '{ a[NR] = $1 } END { for (i = 1; i <= NR; i++) print a[i], 1, NR - i + 1; print "---" }' >"$ranked"
else
    : >"$ranked"
fi

# ---- the mutants
table="$scratch/table"
: >"$table"
n=0
bad=0
for p in "$here"/*.patch; do
    [ -f "$p" ] || continue
    name=$(basename "$p" .patch)
    case $name in *"$pattern"*) ;; *) continue ;; esac
    n=$((n + 1))
    t0=$(now)
    log="$logs/$name.log"
    by=""
    if ! patch -p1 -s -f -N --dry-run <"$p" >"$log" 2>&1; then
        result="no-apply"
        bad=$((bad + 1))
        sed 's/^/    /' "$log"
    else
        patch -p1 -s -f -N --no-backup-if-mismatch <"$p" >>"$log" 2>&1
        if ! cmake --build build -j2 >>"$log" 2>&1; then
            result="killed"
            by="build"
        else
            rc=0
            hint=$(sed -n '2s/^killed-by: //p' "$p" | tr , '|')
            if [ -n "$hint" ] && [ "$hint" != build ] && [ "$hint" != timeout ]; then
                run_ctest "$log.ctest" --stop-on-failure -R "^($hint)\$" || rc=$?
            fi
            if [ "$rc" = 0 ]; then
                [ -s "$ranked" ] && cp "$ranked" "$costs"
                run_ctest "$log.ctest" --stop-on-failure || rc=$?
            fi
            if [ "$rc" = 0 ]; then
                result="survived"
                bad=$((bad + 1))
            elif [ "$rc" = 124 ]; then
                result="killed"
                by="timeout"
            else
                result="killed"
                by=$(failed_suites "$log.ctest")
                [ -n "$by" ] || by="ctest rc $rc"
            fi
        fi
        if ! patch -R -p1 -s -f --no-backup-if-mismatch <"$p" >>"$log" 2>&1; then
            echo "mutants: $name does not revert; stopping (scratch tree no longer pristine)" >&2
            cat "$table"
            exit 2
        fi
    fi
    if [ "${MUTANTS_HINTS:-}" = write ] && [ "$result" = killed ] && [ -n "$by" ]; then
        # the hint, as the patch's second line (patch skips text before "---")
        awk -v by="$by" 'NR == 1 { print; print "killed-by: " by; next } NR == 2 && /^killed-by: / { next } { print }' \
            "$p" >"$p.tmp" && mv "$p.tmp" "$p"
    fi
    printf '%-36s %-9s %-24s %4d\n' "$name" "$result" "$by" "$(($(now) - t0))" >>"$table"
    printf 'mutants: %-36s %s %s\n' "$name" "$result" "$by"
done

echo
printf '%-36s %-9s %-24s %4s\n' patch result "killed by" s
cat "$table"
echo "mutants: $n run, $bad survived or did not apply; total $(($(now) - t_start)) s"
[ "$bad" = 0 ]
