#!/bin/sh
# install.deb: CPack builds the Debian package; its Depends must name runtime packages only (no -dev),
# found by dpkg-shlibdeps, and it must hold the programs, the data, the module and the desktop files.
# Usage: deb.sh BUILD_DIR WORK_DIR
set -eu
build="$1"
work="$2"
fail() { echo "install.deb: FAIL: $*" >&2; exit 1; }
command -v dpkg-shlibdeps > /dev/null 2>&1 || { echo "install.deb: dpkg-dev is missing"; exit 1; }
rm -rf "$work"
mkdir -p "$work"
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work" > cpack.log 2>&1) \
  || fail "cpack: $(tail -20 "$work/cpack.log")"
deb=$(ls "$work"/lcnp-studio_*.deb | head -n 1)
[ -s "$deb" ] || fail "no lcnp-studio_*.deb"
depends=$(dpkg-deb -f "$deb" Depends)
echo "install.deb: $(basename "$deb") Depends: $depends"
echo "$depends" | tr ',' '\n' | sed 's/^ *//; s/ .*//' | grep -E -- '-dev$' && fail "a -dev package in Depends"
for lib in libc6 libstdc++6 libopencv-core; do
  echo "$depends" | grep -q "$lib" || fail "Depends lacks $lib (dpkg-shlibdeps not run?)"
done
contents="$work/contents.txt"
dpkg-deb -c "$deb" > "$contents"
for f in ./usr/bin/lcnp ./usr/bin/lcnp-rig ./usr/share/lcnp/assets/environments/peg-in-hole.json \
         ./usr/share/lcnp/assets/car/parallel-park.json ./usr/share/doc/lcnp-studio/README.md; do
  grep -q " $f\$" "$contents" || fail "$f is not in the package"
done
echo "install.deb: OK"
