#!/bin/sh
# Installs what tippick needs from Debian's packages (only what is missing) and builds
# it in build/. Safe to run again: it does nothing that is already done.
set -eu
cd "$(dirname "$0")/.."

PACKAGES="cmake g++ make pkg-config libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
libompl-dev libfcl-dev catch2 libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
libpolyclipping-dev clang-14 libfuzzer-14-dev librsvg2-bin ccache libbenchmark-dev python3
ompl-demos libmujoco-dev libqhull-dev"

missing=""
for p in $PACKAGES; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "setup: installing$missing" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends $missing >&2
fi

BUILD_DIR=${TIPPICK_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DTIPPICK_WERROR=ON >/dev/null
cmake --build "$BUILD_DIR" -j2
