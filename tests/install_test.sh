#!/bin/sh
# SPDX-License-Identifier: MIT
# The install test (ctest: install): `cmake --install` of this build into a
# fresh temporary prefix (mktemp -d, removed at the end, never a system
# folder), then checks what was installed:
#   - the program runs (--version) and its scripts are in share/amphibox;
#   - the man page amphibox(1) starts with .TH, lists every command of
#     `amphibox -c help` and every parameter of `--params-md`, and renders
#     (man -l, when man is there; groff's warnings, when groff is there);
#   - a ten-line C program built with `pkg-config --cflags --libs amphibox`
#     (PKG_CONFIG_PATH inside the prefix) steps a world with amph_compile and
#     amph_experiment_point and prints the speed at 34 rad/s: 0.0423 m/s;
#   - the same program built by a tiny CMake project with
#     find_package(amphibox) and the imported target amphibox::physics.
#
#   sh tests/install_test.sh BUILD_DIR SOURCE_DIR CC [FLAG ...]
#
# FLAGs go to every compile and link (the asan build passes its sanitizers,
# which its installed library needs); empty ones are ignored.
set -eu

if [ $# -lt 3 ]; then
    echo "usage: $0 BUILD_DIR SOURCE_DIR CC [FLAG ...]" >&2
    exit 2
fi
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
cc=$3
shift 3
flags=""
for f; do [ -n "$f" ] && flags="$flags $f"; done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/amphibox-install.XXXXXX")
trap 'rm -rf -- "$tmp"' EXIT
trap 'exit 130' INT TERM
prefix=$tmp/prefix

fail() {
    echo "install: FAIL: $*" >&2
    exit 1
}
ok() { echo "install: ok: $*"; }

# ---- install
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 ||
    { cat "$tmp/install.log"; fail "cmake --install $build --prefix $prefix"; }
ok "cmake --install into a temporary prefix ($(wc -l <"$tmp/install.log") lines of log)"

# ---- the program and its assets
exe=$prefix/bin/amphibox
[ -x "$exe" ] || fail "no bin/amphibox"
ok "bin/amphibox: $("$exe" --version)"
scripts=$(ls "$prefix/share/amphibox/scripts/"*.amph 2>/dev/null | wc -l)
[ "$scripts" -gt 0 ] || fail "no scripts in share/amphibox/scripts"
ok "share/amphibox/scripts: $scripts scripts"
if [ -d "$src/assets/feet" ]; then
    [ -d "$prefix/share/amphibox/feet" ] || fail "assets/feet not installed"
    ok "share/amphibox/feet"
fi

# ---- the library, its headers, pkg-config and CMake files
lib=$(find "$prefix" -name libamph_physics.a | head -n 1)
[ -n "$lib" ] || fail "no libamph_physics.a"
for h in amph_sim.h amph_spec.h amph_model.h amph_metrics.h amph_export.h; do
    [ -f "$prefix/include/amphibox/$h" ] || fail "no include/amphibox/$h"
done
ok "${lib#"$prefix"/} and $(ls "$prefix/include/amphibox" | wc -l) headers in include/amphibox"
pc=$(find "$prefix" -name amphibox.pc | head -n 1)
[ -n "$pc" ] || fail "no amphibox.pc"
config=$(find "$prefix" -name amphiboxConfig.cmake | head -n 1)
[ -n "$config" ] || fail "no amphiboxConfig.cmake"
[ -f "$(dirname "$config")/amphiboxConfigVersion.cmake" ] || fail "no amphiboxConfigVersion.cmake"
ok "${pc#"$prefix"/}, ${config#"$prefix"/} and its version file"

# ---- the man page
man=$prefix/share/man/man1/amphibox.1
[ -f "$man" ] || fail "no share/man/man1/amphibox.1"
head -n 1 "$man" | grep -q '^\.TH AMPHIBOX 1 ' || fail "amphibox.1 does not start with .TH"
for s in NAME SYNOPSIS DESCRIPTION OPTIONS COMMANDS PARAMETERS FILES "SEE ALSO"; do
    grep -q "^\.SH $s\$" "$man" || fail "amphibox.1 has no section $s"
done
# every command of `help` as a tag (\fBNAME\fR at the start of a line)
"$exe" -c help >"$tmp/help.txt"
ncmd=0
for c in $(sed -n '/^commands/,/^parameters/p' "$tmp/help.txt" | sed -n 's/^  \([a-z][a-z_]*\).*/\1/p'); do
    grep -q "^\\\\fB$c\\\\fR" "$man" || fail "amphibox.1 does not list the command $c"
    ncmd=$((ncmd + 1))
done
[ "$ncmd" -ge 10 ] || fail "only $ncmd commands found in 'help'"
npar=0
for p in $("$exe" --params-md | sed -n 's/^| `\([^`]*\)`.*/\1/p'); do
    grep -q "^\\\\fB$p\\\\fR" "$man" || fail "amphibox.1 does not list the parameter $p"
    npar=$((npar + 1))
done
[ "$npar" -ge 10 ] || fail "only $npar parameters found in --params-md"
how="checked without man"
if command -v man >/dev/null 2>&1; then
    MANWIDTH=80 MANPAGER=cat PAGER=cat man -l "$man" >"$tmp/man.txt" 2>"$tmp/man.err" ||
        { cat "$tmp/man.err"; fail "man -l amphibox.1"; }
    [ ! -s "$tmp/man.err" ] || { cat "$tmp/man.err"; fail "man -l amphibox.1 warns"; }
    grep -q "^COMMANDS" "$tmp/man.txt" && grep -q "motor.omega" "$tmp/man.txt" ||
        fail "man -l amphibox.1 renders no COMMANDS or no motor.omega"
    how="renders with man -l, $(wc -l <"$tmp/man.txt") lines"
fi
if command -v groff >/dev/null 2>&1; then
    groff -man -ww -z "$man" 2>"$tmp/groff.err" || { cat "$tmp/groff.err"; fail "groff -man"; }
    [ ! -s "$tmp/groff.err" ] || { cat "$tmp/groff.err"; fail "groff -man -ww warns"; }
    how="$how, no groff warnings"
fi
ok "share/man/man1/amphibox.1: .TH, $ncmd commands, $npar parameters; $how"

# ---- a ten-line C program against the installed library
mkdir "$tmp/embed"
cat >"$tmp/embed/speed.c" <<'EOF'
#include <stdio.h>
#include "amph_sim.h"
int main(void) { /* the mean speed at 34 rad/s, settle 15 s, measure 15 s */
    amph_spec m; amph_model cm; amph_metrics out; amph_err err;
    amph_spec_default(&m);
    m.motor_omega = 34;
    if (amph_compile(&m, &cm, &err) || amph_experiment_point(&cm, 15, 15, &out, &err))
        return fprintf(stderr, "%s\n", err.msg), 1;
    return printf("speed %.3g m/s (%.6f), amphibox %s\n", out.speed, out.speed, amph_version()) < 0;
}
EOF
PKG_CONFIG_PATH=$(dirname "$pc")
export PKG_CONFIG_PATH
pcflags=$(pkg-config --cflags --libs amphibox) || fail "pkg-config --cflags --libs amphibox"
echo "install: pkg-config --cflags --libs amphibox: $pcflags"
# shellcheck disable=SC2086
"$cc" $flags -o "$tmp/embed/speed" "$tmp/embed/speed.c" $pcflags || fail "building speed.c with pkg-config"
"$tmp/embed/speed" >"$tmp/speed.txt" || fail "speed (pkg-config build) failed"
echo "install: speed (pkg-config): $(cat "$tmp/speed.txt")"
grep -q '^speed 0\.0423 m/s ' "$tmp/speed.txt" || fail "the speed at 34 rad/s is not 0.0423 m/s"
ok "pkg-config build steps a world: speed 0.0423 m/s at 34 rad/s"

# ---- the same with find_package(amphibox)
cat >"$tmp/embed/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.25)
project(embed LANGUAGES C)
find_package(amphibox 0.1 REQUIRED)
message(STATUS "amphibox ${amphibox_VERSION} from ${amphibox_DIR}")
add_executable(speed speed.c)
target_link_libraries(speed PRIVATE amphibox::physics)
EOF
cmake -S "$tmp/embed" -B "$tmp/embed/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >"$tmp/cmake.log" 2>&1 ||
    { cat "$tmp/cmake.log"; fail "configuring a project with find_package(amphibox)"; }
grep -q "amphibox .* from $prefix/" "$tmp/cmake.log" ||
    { cat "$tmp/cmake.log"; fail "find_package(amphibox) did not find the temporary prefix"; }
cmake --build "$tmp/embed/build" >>"$tmp/cmake.log" 2>&1 ||
    { cat "$tmp/cmake.log"; fail "building a project with amphibox::physics"; }
"$tmp/embed/build/speed" >"$tmp/speed2.txt" || fail "speed (CMake build) failed"
echo "install: speed (CMake): $(cat "$tmp/speed2.txt")"
cmp -s "$tmp/speed.txt" "$tmp/speed2.txt" || fail "the two builds print different speeds"
ok "find_package(amphibox) and amphibox::physics: the same speed"

pkg=$(find "$prefix" -path '*/dist-packages/amphibox/__init__.py' | head -n 1)
if [ -n "$pkg" ]; then
    site=$(dirname "$(dirname "$pkg")")
    [ -f "$(dirname "$lib")/libamph_physics.so" ] || fail "no libamph_physics.so beside libamph_physics.a"
    # the installed package, and the installed shared library under it (its rpath, not the build's)
    PYTHONPATH=$site /usr/bin/python3 -c '
import sys, amphibox
s = amphibox.Sim(); s.set("motor.omega", "34rad/s"); s.run(30)
maps = open("/proc/self/maps").read()
lib = [l.split()[-1] for l in maps.splitlines() if "/libamph_physics.so" in l]
print("speed %.3g m/s %s %s" % (s.metrics()["speed[m/s]"], amphibox.__file__, lib[0] if lib else "?"))
' >"$tmp/py.txt" 2>&1 || { cat "$tmp/py.txt"; fail "import amphibox from $site"; }
    echo "install: python: $(cat "$tmp/py.txt")"
    grep -q "^speed 0\.0423 m/s $site/amphibox/__init__.py $prefix/" "$tmp/py.txt" ||
        fail "the installed package did not give 0.0423 m/s from the installed library"
    ok "import amphibox from ${site#"$prefix"/}: speed 0.0423 m/s at 34 rad/s, libamph_physics.so from the prefix"
fi

rm -rf -- "$tmp"
[ ! -e "$tmp" ] || fail "cannot remove $tmp"
ok "temporary prefix removed"
