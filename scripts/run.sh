#!/usr/bin/env bash
# Sets up (Debian packages + build) and runs the main job on the default task.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="$here/build"
bash "$here/scripts/setup.sh" "$build_dir"
scene="$here/assets/environments/peg-in-hole.json"
if [ -x "$build_dir/ui/lcnp-studio" ] && [ -n "${DISPLAY:-}" ]; then
  exec "$build_dir/ui/lcnp-studio" "$scene"
fi
if [ -x "$build_dir/ui/lcnp-studio" ]; then
  echo "[run] no display: serving the web client instead"
  exec "$build_dir/app/lcnp" serve --scene "$scene"
fi
echo "[run] the studio is not built yet; showing what the engine builds for the default scene"
"$build_dir/app/lcnp" cspace "$scene"
