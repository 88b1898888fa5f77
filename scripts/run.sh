#!/usr/bin/env bash
# Sets up (Debian packages + build) and runs the main job: LCNP Studio on the default task.
# With no display it serves the web client instead and prints its URL.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="$here/build"
bash "$here/scripts/setup.sh" "$build_dir"
scene="$here/assets/environments/peg-in-hole.json"
if [ -x "$build_dir/ui/lcnp-studio" ] && [ -n "${DISPLAY:-}" ]; then
  exec "$build_dir/ui/lcnp-studio" "$scene" "$@"
fi
echo "[run] no display (DISPLAY is not set): serving the web client instead"
exec "$build_dir/app/lcnp" serve --scene "$scene" "$@"
