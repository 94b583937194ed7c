#!/bin/sh
# SPDX-License-Identifier: MIT
# Installs the Debian 12 packages amphibox needs to build, test and run.
# Idempotent: quiet and quick when everything is present. Run as root.
set -eu

PACKAGES="
cmake make gcc g++ pkg-config
libbox2d-dev
libreadline-dev
"
# The renderer's packages (EGL/GLES on Mesa's llvmpipe, fonts, PNG, FFmpeg).
here=$(dirname "$0")
if [ -f "$here/packages-render.txt" ]; then
  PACKAGES="$PACKAGES $(grep -v '^#' "$here/packages-render.txt" | tr '\n' ' ')"
fi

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
