#!/usr/bin/env bash
# Sets up (Debian packages + build, scripts/setup.sh) and runs every test with ctest.
# Usage: scripts/test.sh [BUILD_DIR]   (LCNP_SKIP_APT=1 skips the package step)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="${1:-$here/build}"
bash "$here/scripts/setup.sh" "$build_dir"
cd "$build_dir"
# GUI tests need a display; xvfb-run gives each its own (see tests/ui).
ctest --output-on-failure -j"$(nproc)" --timeout 900
