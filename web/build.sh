#!/usr/bin/env bash
# Build the browser version of ShoulderLab into web/pkg (then serve web/ with web/serve.sh): the
# module, its JS, and the anatomical bone meshes (bones.slbm, with their notice), which the page
# fetches beside the module.
#
# Needs (installs nothing itself but binaryen from npm, below):
# - Debian's Rust, which can build std for wasm32 from source (rustup's toolchains here have no
#   wasm32 target and cannot download one), and lld (/usr/bin/rust-lld links to it):
#     apt-get install -y rustc-web cargo-web rust-web-src libstd-rust-web-dev lld-22
# - wasm-bindgen-cli of exactly the wasm-bindgen version in Cargo.lock:
#     cargo install wasm-bindgen-cli --version "$(web/build.sh --wasm-bindgen-version)"
# - node and npm, for wasm-opt: binaryen from npm, pinned in web/package.json and
#   web/package-lock.json (its wasm-opt is JS and wasm, no native binary); installed with `npm ci`
#   in web/ when web/node_modules has not that version. Not Debian's wasm-opt: binaryen 108 breaks
#   the module.
# - gzip, for the gzipped size (web/gzip-size.sh).
# Every missing one is named at once, before anything is built (docs/web.md lists the steps).
# wasm-opt is skipped when its input and settings have not changed since the last build
# (its output is kept in $WASM_TARGET_DIR/wasm-opt-cache).
#
# Environment: WASM_TARGET_DIR (default target/wasm32, kept apart from native builds, which must
# not see -Zbuild-std), WASM_PROFILE (release, default: Cargo.toml's size-optimised
# wasm-release profile; native-release: the plain release profile; or dev), WASM_KEEP_NAMES=1 (keep function
# names in the module, for stack traces), WASM_OPT (0: no wasm-opt; or its optimisation flag,
# default -Oz).
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
cd "$repo"

lock_version() {
  awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock
}
if [ "${1:-}" = "--wasm-bindgen-version" ]; then
  lock_version
  exit 0
fi

fail() { echo "web/build.sh: $*" >&2; exit 1; }

# --dist DIR: also write a folder that any static host can serve (index.html and pkg/ with
# relative paths). A DIR that exists must be empty or an earlier --dist folder.
dist=""
while [ $# -gt 0 ]; do
  case "$1" in
    --dist)
      [ $# -ge 2 ] && [ -n "$2" ] || fail "--dist needs a folder: web/build.sh --dist DIR"
      dist="$2"; shift 2 ;;
    --dist=*) dist="${1#--dist=}"; [ -n "$dist" ] || fail "--dist needs a folder"; shift ;;
    *) fail "unknown argument \`$1\`; usage: web/build.sh [--dist DIR] (or --wasm-bindgen-version)" ;;
  esac
done
if [ -n "$dist" ] && [ -e "$dist" ]; then
  [ -d "$dist" ] || fail "--dist $dist exists and is not a folder"
  if [ -n "$(ls -A "$dist")" ] && [ ! -e "$dist/.shoulderlab-dist" ]; then
    fail "--dist $dist is not empty and was not written by --dist; choose an empty or new folder"
  fi
fi

# Everything the build needs is checked before anything runs, and everything missing is named
# at once, with one command for each way of installing it.
want="$(lock_version)"
[ -n "$want" ] || fail "Cargo.lock names no wasm-bindgen version"
wasm_opt="${WASM_OPT:--Oz}"
case "$wasm_opt" in
  0) ;;
  -O|-O[0-4]|-Os|-Oz) ;;
  *) fail "WASM_OPT must be 0 (no wasm-opt) or one of -O, -O0 … -O4, -Os, -Oz, not $wasm_opt" ;;
esac
apt_missing=()   # Debian packages
other_missing=() # lines of what else to do
if [ ! -x /usr/bin/cargo ] || [ ! -x /usr/bin/rustc ]; then
  apt_missing+=(rustc-web cargo-web rust-web-src libstd-rust-web-dev)
elif [ ! -d "$(/usr/bin/rustc --print sysroot)/lib/rustlib/src/rust/library" ]; then
  apt_missing+=(rust-web-src) # the Rust library source for -Zbuild-std
fi
if ! { [ -e /usr/bin/rust-lld ] && /usr/bin/rust-lld -flavor wasm --version >/dev/null 2>&1; }; then
  apt_missing+=(lld-22) # /usr/bin/rust-lld links to it
fi
command -v gzip >/dev/null || apt_missing+=(gzip)
if [ "$wasm_opt" != 0 ] && ! { command -v node >/dev/null && command -v npm >/dev/null; }; then
  apt_missing+=(nodejs npm) # for wasm-opt, npm's binaryen (or WASM_OPT=0 for no wasm-opt)
fi
if ! command -v wasm-bindgen >/dev/null; then
  other_missing+=("wasm-bindgen is missing: cargo install wasm-bindgen-cli --version $want")
else
  have="$(wasm-bindgen --version | awk '{print $2}')"
  [ "$have" = "$want" ] ||
    other_missing+=("wasm-bindgen $have does not match wasm-bindgen $want in Cargo.lock: cargo install wasm-bindgen-cli --version $want")
fi
if [ ${#apt_missing[@]} -gt 0 ] || [ ${#other_missing[@]} -gt 0 ]; then
  echo "web/build.sh: missing, all of it (then run web/build.sh again):" >&2
  if [ ${#apt_missing[@]} -gt 0 ]; then
    echo "  Debian packages: apt-get install -y ${apt_missing[*]}" >&2
  fi
  for line in "${other_missing[@]}"; do echo "  $line" >&2; done
  exit 1
fi

# wasm-opt from npm's binaryen (web/package.json), installed before the long build.
if [ "$wasm_opt" != 0 ]; then
  binaryen_want="$(node -p 'require("./web/package.json").dependencies.binaryen')"
  binaryen_have="$(node -p 'try { require("./web/node_modules/binaryen/package.json").version } catch { "" }')"
  if [ "$binaryen_have" != "$binaryen_want" ] || [ ! -x web/node_modules/.bin/wasm-opt ]; then
    echo "web/build.sh: npm ci in web/ (binaryen $binaryen_want for wasm-opt, from web/package-lock.json)"
    (cd web && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error) ||
      fail "npm ci in web/ failed (binaryen for wasm-opt); or WASM_OPT=0 for no wasm-opt"
  fi
  web/node_modules/.bin/wasm-opt --version >/dev/null ||
    fail "web/node_modules/.bin/wasm-opt does not run (node $(node --version))"
fi

target_dir="${WASM_TARGET_DIR:-$repo/target/wasm32}"
profile="${WASM_PROFILE:-release}"
case "$profile" in
  # Cargo.toml's wasm-release: size-optimised, fat LTO, one codegen unit, stripped.
  release) profile_flag=(--profile wasm-release); profile_dir=wasm-release ;;
  native-release) profile_flag=(--release); profile_dir=release ;;
  dev) profile_flag=(); profile_dir=debug ;;
  *) fail "WASM_PROFILE must be release, native-release or dev, not $profile" ;;
esac

echo "web/build.sh: building the wasm ($profile, $(/usr/bin/rustc --version)) into $target_dir"
# Debian's toolchain first on PATH (not rustup's proxies); RUSTC_BOOTSTRAP for -Zbuild-std.
# No debug info in the browser build (the release profile keeps line tables for native
# profiling). std is built with its `optimize_for_size` feature (smaller sorts, integer
# formatting and float parsing; 70 kB less gzipped, issue 18), in place of its default
# features, which are for unwinding and backtraces, neither of which this build has.
env PATH="/usr/bin:$PATH" RUSTC=/usr/bin/rustc RUSTDOC=/usr/bin/rustdoc RUSTC_BOOTSTRAP=1 \
  CARGO_TARGET_DIR="$target_dir" CARGO_PROFILE_RELEASE_DEBUG=false \
  /usr/bin/cargo rustc --lib "${profile_flag[@]}" --target wasm32-unknown-unknown \
  -Zbuild-std=std,panic_abort -Zbuild-std-features=optimize_for_size --crate-type cdylib

wasm="$target_dir/wasm32-unknown-unknown/$profile_dir/shoulderlab.wasm"
[ -f "$wasm" ] || fail "the build left no $wasm"
rm -rf web/pkg
# The name section (function names for stack traces, 1.6 MB) stays out unless WASM_KEEP_NAMES=1;
# panic messages keep their file and line either way.
names=(--remove-name-section)
if [ "${WASM_KEEP_NAMES:-0}" = 1 ]; then names=(); fi
wasm-bindgen --target web --no-typescript "${names[@]}" --out-dir web/pkg --out-name shoulderlab "$wasm"
module=web/pkg/shoulderlab_bg.wasm
# Sizes as web/gzip-size.sh measures them (the one measure: gzip -9 -n).
sizes() {
  local size gz
  size=$(stat -c %s "$1")
  gz=$(web/gzip-size.sh "$1")
  echo "$size bytes ($(awk "BEGIN { printf \"%.2f\", $size / 1e6 }") MB), $gz bytes gzipped ($(awk "BEGIN { printf \"%.2f\", $gz / 1e6 }") MB, web/gzip-size.sh)"
}
if [ "$wasm_opt" = 0 ]; then
  echo "web/build.sh: $module is $(sizes "$module"); no wasm-opt (WASM_OPT=0)"
else
  echo "web/build.sh: $module from wasm-bindgen is $(sizes "$module")"
  # The features are those rustc wrote into the module's target_features section (bulk memory,
  # sign extension, mutable globals, non-trapping float-to-int, reference types, multivalue …),
  # which wasm-opt reads; -g keeps the names that WASM_KEEP_NAMES=1 kept.
  opt_names=()
  if [ "${WASM_KEEP_NAMES:-0}" = 1 ]; then opt_names=(-g); fi
  # wasm-opt takes 2–3 minutes: its output is kept in the target folder under the hash of its
  # input and of how it was run, and taken from there when neither changed.
  opt_key="$(
    { sha256sum <"$module"; echo "wasm-opt $wasm_opt ${opt_names[*]} binaryen $binaryen_want"; } |
      sha256sum | cut -c1-32
  )"
  opt_cache="$target_dir/wasm-opt-cache"
  opt_started=$SECONDS
  if [ -f "$opt_cache/$opt_key.wasm" ]; then
    cp "$opt_cache/$opt_key.wasm" "$module"
    opt_how="unchanged input: taken from $opt_cache/$opt_key.wasm"
  else
    web/node_modules/.bin/wasm-opt "$wasm_opt" "${opt_names[@]}" "$module" -o "$module.opt" ||
      fail "wasm-opt $wasm_opt failed on $module (WASM_OPT=0 builds without it)"
    mv "$module.opt" "$module"
    # Only the latest output is kept.
    rm -rf "$opt_cache"
    mkdir -p "$opt_cache"
    cp "$module" "$opt_cache/$opt_key.wasm.part" && mv "$opt_cache/$opt_key.wasm.part" "$opt_cache/$opt_key.wasm"
    opt_how="$((SECONDS - opt_started)) s"
  fi
  echo "web/build.sh: $module after wasm-opt $wasm_opt ($opt_how, binaryen $binaryen_want) is $(sizes "$module")"
fi
# The anatomical bone meshes are not in the module: the page fetches them beside it
# (src/app/platform/web.rs), with the notice of the DAS4 meshes they are derived from.
# The solver's Web Worker (src/app/platform/web.rs starts it beside the module).
cp web/solver-worker.js web/pkg/solver-worker.js
cp assets/model/bones.slbm web/pkg/bones.slbm
cp assets/model/LICENSE-DAS4 web/pkg/LICENSE-DAS4
echo "web/build.sh: web/pkg/bones.slbm (the anatomical bone meshes, fetched by the page) is $(stat -c %s web/pkg/bones.slbm) bytes"

if [ -n "$dist" ]; then
  mkdir -p "$dist"
  rm -rf "$dist/pkg" "$dist/index.html"
  cp web/index.html "$dist/index.html"
  cp -r web/pkg "$dist/pkg"
  cat >"$dist/.shoulderlab-dist" <<'NOTE'
Written by ShoulderLab's web/build.sh --dist. Serve this folder as static files; the host must
send pkg/shoulderlab_bg.wasm as application/wasm (for streaming instantiation) and
pkg/shoulderlab.js and pkg/solver-worker.js (the solver's Web Worker, a module worker) as
text/javascript. The page fetches pkg/bones.slbm (the anatomical bone
meshes, beside the module; any type will do, application/octet-stream is right; without it the
page shows the procedural bones); pkg/LICENSE-DAS4 is the notice of the meshes they are derived
from. Share links are fragments (#subject=...) of index.html.
NOTE
  echo "web/build.sh: wrote a static site into $dist (index.html, pkg/ with the module and bones.slbm)"
fi
