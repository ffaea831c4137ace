#!/usr/bin/env bash
# The one measure of the browser module's gzipped size, which web/build.sh, web/e2e.mjs and
# docs/web.md quote: the bytes of `gzip -9 -n` (GNU gzip at its best level, no file name and no
# time stamp in the header, so the same bytes give the same number whether they come from a file
# or a pipe). Prints that number alone.
#   web/gzip-size.sh FILE      or      ... | web/gzip-size.sh
# (The three figures of issue 33 for one module came from `gzip -9 -c FILE`, which stores the
# file's name, 20 bytes more for shoulderlab_bg.wasm, and from a pipe, which does not.)
set -euo pipefail
command -v gzip >/dev/null || { echo "web/gzip-size.sh: gzip is missing: apt-get install -y gzip" >&2; exit 2; }
if [ $# -ge 1 ]; then
  [ -f "$1" ] || { echo "web/gzip-size.sh: $1 is not a file" >&2; exit 2; }
  exec <"$1"
fi
gzip -9 -n -c | wc -c | tr -d ' '
