#!/bin/sh
# install.staged: `cmake --install` into a temporary DESTDIR (prefix /usr), then the installed programs
# run from another folder with no LCNP_ASSETS and must use the installed data: a scene that only the
# installed assets hold is run, planned, served and opened. Checks lcnp run, lcnp serve (127.0.0.1),
# lcnp-rig, lcnp-studio (under xvfb-run, when present), the Python module, man pages, .desktop, icon.
# Usage: staged.sh BUILD_DIR WORK_DIR
set -eu
build="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work/elsewhere"
DESTDIR="$work/stage" cmake --install "$build" --prefix /usr > "$work/install.log"
root="$work/stage/usr"
fail() { echo "install.staged: FAIL: $*" >&2; exit 1; }
unset LCNP_ASSETS
cd "$work/elsewhere"

for f in bin/lcnp bin/lcnp-rig share/lcnp/assets/environments/peg-in-hole.json share/lcnp/assets/shapes \
         share/lcnp/assets/car/parallel-park.json share/doc/lcnp-studio/README.md; do
  [ -e "$root/$f" ] || fail "$f was not installed"
done
# Only the installed copy has this scene (and this web file): finding them proves which copy is used.
env_dir="$root/share/lcnp/assets/environments"
sed 's/"name": "peg-in-hole"/"name": "installed-only"/' "$env_dir/peg-in-hole.json" > "$env_dir/installed-only.json"

"$root/bin/lcnp" run installed-only --seed 1 --json > run.json || fail "lcnp run installed-only exited $?"
/usr/bin/python3 -c 'import json,sys; m=json.load(open("run.json")); m=m.get("metrics", m); sys.exit(0 if m["success"] else 1)' \
  || fail "lcnp run installed-only did not succeed: $(head -c 400 run.json)"
echo "install.staged: lcnp run installed-only: success"
# LCNP_ASSETS still wins over the installed copy.
code=0
LCNP_ASSETS="$work/no-assets" "$root/bin/lcnp" run installed-only > /dev/null 2>&1 || code=$?
[ "$code" -eq 2 ] || fail "LCNP_ASSETS did not override the installed assets (exit $code, expected 2)"

"$root/bin/lcnp-rig" --help | grep -q "usage" || fail "lcnp-rig --help"

# lcnp serve on a free loopback port, with a token; stopped with SIGTERM.
if [ -e "$root/share/lcnp/web/index.html" ]; then
  echo "installed web copy" > "$root/share/lcnp/web/installed-marker.txt"
  "$root/bin/lcnp" serve --port 0 --token t0ken > serve.out 2> serve.err &
  pid=$!
  url=""
  for _ in $(seq 1 100); do
    url=$(sed -n 's|.*web client: \(http://127\.0\.0\.1:[0-9]*\)/.*|\1|p' serve.out | head -n 1)
    [ -n "$url" ] && break
    sleep 0.1
  done
  [ -n "$url" ] || { kill "$pid"; fail "lcnp serve printed no URL: $(cat serve.out serve.err)"; }
  curl -fsS --max-time 10 "$url/installed-marker.txt" | grep -q "installed web copy" \
    || { kill "$pid"; fail "lcnp serve does not serve the installed web client"; }
  curl -fsS --max-time 10 "$url/" | grep -qi "<html" || { kill "$pid"; fail "lcnp serve: no index.html"; }
  curl -fsS --max-time 10 -H "Authorization: Bearer t0ken" "$url/api/scenes" | grep -q '"installed-only"' \
    || { kill "$pid"; fail "lcnp serve does not list the installed scenes"; }
  kill -TERM "$pid"
  wait "$pid" || fail "lcnp serve exited $? on SIGTERM"
  grep -q "stopped" serve.out || fail "lcnp serve did not stop cleanly"
  echo "install.staged: lcnp serve $url: installed client and scenes, clean stop"
fi

if [ -e "$root/bin/lcnp-studio" ]; then
  [ -s "$root/share/applications/lcnp-studio.desktop" ] || fail "no .desktop file"
  [ -s "$root/share/icons/hicolor/scalable/apps/lcnp-studio.svg" ] || fail "no icon"
  grep -q '^Exec=lcnp-studio' "$root/share/applications/lcnp-studio.desktop" || fail ".desktop Exec"
  if command -v desktop-file-validate > /dev/null 2>&1; then
    desktop-file-validate "$root/share/applications/lcnp-studio.desktop" || fail "desktop-file-validate"
  fi
  if command -v xvfb-run > /dev/null 2>&1; then
    xvfb-run -a -s "-screen 0 1280x800x24" "$root/bin/lcnp-studio" installed-only --window-size 800x600 \
      --frames 3 --screenshot studio.png > studio.out 2>&1 || fail "lcnp-studio exited $?: $(tail -5 studio.out)"
    [ -s studio.png ] || fail "lcnp-studio wrote no screenshot"
    echo "install.staged: lcnp-studio installed-only: screenshot written"
  fi
fi

if [ -d "$root/share/man/man1" ]; then
  for p in lcnp lcnp-rig; do
    [ -s "$root/share/man/man1/$p.1" ] || fail "no man page $p.1"
  done
  grep -q 'lcnp run' "$root/share/man/man1/lcnp.1" || fail "lcnp.1 lacks the commands' usage"
fi

pydir="$root/lib/python3/dist-packages"
if ls "$pydir"/lcnp*.so > /dev/null 2>&1; then
  PYTHONPATH="$pydir" /usr/bin/python3 - "$pydir" << 'PY' || fail "the installed Python module"
import sys
import lcnp
assert lcnp.__file__.startswith(sys.argv[1]), lcnp.__file__
assert "installed-only" in lcnp.environments(), lcnp.asset_dir()
s = lcnp.Session("installed-only")
assert s.plan()["found"]
print("install.staged: python3 -c 'import lcnp': plans installed-only from", lcnp.asset_dir())
PY
fi
echo "install.staged: OK"
