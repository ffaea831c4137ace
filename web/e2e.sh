#!/usr/bin/env bash
# End-to-end test of the browser build (run by .ci/run): installs what it needs on Debian,
# builds the wasm (web/build.sh), serves web/ on 127.0.0.1 and runs web/e2e.mjs in headless
# Chromium on WebGL2 and on WebGPU. Screenshots and timings land in web/e2e-out/.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"
started=$SECONDS
step() { echo "web/e2e.sh: [$((SECONDS - started)) s] $*"; }

# Debian's Rust that builds std for wasm32, lld for its linker, and the browser.
packages=(rustc-web cargo-web rust-web-src libstd-rust-web-dev lld-22 chromium chromium-driver)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  step "apt-get install ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# wasm-bindgen-cli of the wasm-bindgen version in Cargo.lock (built with the usual cargo).
want="$(web/build.sh --wasm-bindgen-version)"
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$want" ]; then
  step "cargo install wasm-bindgen-cli --version $want"
  CARGO_TARGET_DIR="${WASM_BINDGEN_TARGET_DIR:-$repo/target/wasm-bindgen-cli}" \
    cargo install wasm-bindgen-cli --version "$want"
fi
export PATH="$HOME/.cargo/bin:$PATH"

# playwright-core and binaryen (wasm-opt, for web/build.sh) from the lock file; playwright-core
# never downloads a browser (and is told not to).
step "npm ci (playwright-core, and binaryen for web/build.sh's wasm-opt)"
(cd web && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)

step "web/build.sh"
web/build.sh

out="$repo/web/e2e-out"
rm -rf "$out"
mkdir -p "$out"
log="$out/serve.log"
SERVE_QUIET=1 python3 web/serve.py 0 >"$log" 2>&1 &
server=$!
trap 'kill "$server" 2>/dev/null || true' EXIT
url=""
for _ in $(seq 1 100); do
  url="$(sed -n 's/^serving \(http:[^ ]*\)$/\1/p' "$log")"
  [ -n "$url" ] && break
  kill -0 "$server" 2>/dev/null || { cat "$log" >&2; echo "web/e2e.sh: the server did not start" >&2; exit 1; }
  sleep 0.1
done
[ -n "$url" ] || { echo "web/e2e.sh: the server printed no address" >&2; exit 1; }

step "headless Chromium on $url"
node web/e2e.mjs "$url" "$out"
