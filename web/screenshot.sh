#!/usr/bin/env bash
# A PNG of any scenario of the browser build, once it is solved:
#   web/screenshot.sh URL OUT.png [WIDTHxHEIGHT] [webgl2|webgpu]
# URL is a served page with its share link, e.g. (after web/build.sh and web/serve.sh)
#   web/screenshot.sh 'http://127.0.0.1:8123/#subject=female-mean&az=90&el=35&dist=85&load=25&theta=0.6' lateral.png
# Needs Debian's chromium and node; installs playwright-core from web/package-lock.json on first
# use (it never downloads a browser). Waits in real time for the solved state (not virtual time,
# which catches the loading text). Will not write over an existing file unless FORCE=1.
set -euo pipefail
web="$(cd "$(dirname "$0")" && pwd)"
[ $# -ge 2 ] || { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
out="$2"
if [ -e "$out" ] && [ "${FORCE:-0}" != 1 ]; then
  echo "web/screenshot.sh: $out exists; choose another name or set FORCE=1 to replace it" >&2
  exit 2
fi
command -v node >/dev/null || { echo "web/screenshot.sh: node is missing: apt-get install -y nodejs npm" >&2; exit 2; }
[ -x "${CHROMIUM:-/usr/bin/chromium}" ] || { echo "web/screenshot.sh: chromium is missing: apt-get install -y chromium" >&2; exit 2; }
if [ ! -d "$web/node_modules/playwright-core" ]; then
  (cd "$web" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
fi
exec node "$web/screenshot.mjs" "$@"
