#!/bin/sh
# SPDX-License-Identifier: MIT
# Installs the Debian 12 packages amphibox needs to build, test and run.
# Idempotent: quiet and quick when everything is present. Run as root.
set -eu

# build tools; physics (Box2D 2.4.1); console (readline); renderer: EGL and
# OpenGL ES on Mesa's llvmpipe, FreeType with a Debian font, libpng, FFmpeg's
# libraries (H.264 through libx264, pulled in by libavcodec); CI's console
# fuzzer: clang with libFuzzer and the sanitizer runtimes (libclang-rt-14-dev);
# charts: PLplot with its cairo drivers (PNG, SVG) and zlib (the CRC of the
# provenance chunk put into their PNGs); sharded sweeps: GNU parallel;
# optimisation and fitting: NLopt; a single-node Slurm for the job-array test;
# live mode: libmicrohttpd (its server) and libturbojpeg (its frames), and for
# its test headless Chromium driven by Selenium; the benchmark beside
# another engine: Chipmunk2D; the Python package: Debian's python3 with its
# headers, cffi and numpy, pytest for its tests, matplotlib for its examples
PACKAGES="
cmake make gcc g++ pkg-config
libbox2d-dev
libreadline-dev
libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
libfreetype-dev fonts-dejavu-core
libpng-dev
libavformat-dev libavcodec-dev libavutil-dev libswscale-dev
clang libclang-rt-14-dev
libplplot-dev plplot-driver-cairo zlib1g-dev
parallel
libnlopt-dev
slurmctld slurmd slurm-client munge
libmicrohttpd-dev libturbojpeg0-dev
chromium chromium-driver python3-selenium
libchipmunk-dev
python3-dev python3-cffi python3-numpy python3-pytest python3-matplotlib python3-nlopt
"

missing=""
for p in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
[ -z "$missing" ] && exit 0

if [ "$(id -u)" != 0 ]; then
  echo "setup: missing Debian packages:$missing (run this script as root)" >&2
  exit 1
fi
echo "setup: installing$missing"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# shellcheck disable=SC2086
apt-get install -y -qq --no-install-recommends $missing >/dev/null
