#!/bin/sh
# Writes a help2man include file with a COMMANDS section: the usage of every `lcnp` command.
# Usage: man-commands.sh PATH/TO/lcnp > lcnp-commands.h2m
set -eu
lcnp="$1"
echo "[COMMANDS]"
"$lcnp" --help | sed -n 's/^  \([a-z][a-z-]*\) .*/\1/p' | while read -r cmd; do
  echo ".SS \"lcnp $cmd\""
  echo ".nf"
  # roff: a leading dot or quote would be read as a request; backslashes are escaped
  "$lcnp" "$cmd" --help | sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/"
  echo ".fi"
done
