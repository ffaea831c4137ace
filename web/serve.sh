#!/usr/bin/env bash
# Serve the browser build (after web/build.sh) on http://127.0.0.1:${1:-8123}/ (this machine only).
set -euo pipefail
exec python3 "$(dirname "$0")/serve.py" "${1:-8123}"
