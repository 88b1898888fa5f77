#!/usr/bin/env bash
# Installs every Debian package LCNP Studio uses (one apt-get line), then configures and builds.
# Usage: scripts/setup.sh [--no-build] [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="$here/build"
do_build=1
for a in "$@"; do
  case "$a" in
    --no-build) do_build=0 ;;
    *) build_dir="$a" ;;
  esac
done

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
if [ -z "${LCNP_SKIP_APT:-}" ]; then
  echo "[setup] apt-get update"
  $SUDO apt-get update -qq
  echo "[setup] installing Debian packages"
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    build-essential cmake pkg-config ccache git clang \
    libimgui-dev libglfw3-dev libgl-dev libegl-dev libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev \
    libboost-dev libopencv-dev libcivetweb-dev civetweb nlohmann-json3-dev libnanoflann-dev \
    libgtest-dev libgmock-dev libbenchmark-dev libstb-dev libompl-dev openmpi-bin libopenmpi-dev \
    xvfb xauth libgl1-mesa-dri mesa-utils chromium curl \
    python3-numpy python3-scipy >/dev/null
fi

# The browser test's driver (playwright-core, pinned by tests/browser/package-lock.json; no browser
# download: the test drives Debian's /usr/bin/chromium).
if command -v npm >/dev/null 2>&1; then
  echo "[setup] npm ci in tests/browser"
  (cd "$here/tests/browser" && npm ci --no-audit --no-fund) \
    || echo "[setup] npm ci failed: the web.browser test will be skipped"
fi

if [ "$do_build" -eq 1 ]; then
  # Let ccache hit across clones in different folders (CI builds a fresh clone).
  export CCACHE_BASEDIR="$here"
  echo "[setup] configuring in $build_dir"
  cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
  echo "[setup] building with $(nproc) jobs"
  cmake --build "$build_dir" -j"$(nproc)"
fi
