#!/usr/bin/env bash
# Build the shoulderlab wheel, install it in a fresh venv and run its pytest tests
# (.ci/run calls this after `cargo test`; a developer can run it as it is).
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/python-venv
rm -rf "$venv" target/wheels
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check maturin numpy pandas pytest "dask[distributed]"
started=$(date +%s)
# The dev profile: every crate at opt-level 2 (Cargo.toml), the build verified with these tests;
# `pip install ./python` builds with the `python` profile (release, no debug information).
"$venv/bin/maturin" build --manifest-path python/Cargo.toml --profile dev --out target/wheels --quiet
echo "python: wheel built in $(( $(date +%s) - started )) s: $(ls target/wheels)"
"$venv/bin/pip" install --quiet --disable-pip-version-check target/wheels/shoulderlab-*.whl
# The command line the tests compare with: the one `cargo test` built, else build it.
if [ -z "${SHOULDERLAB_CLI:-}" ]; then
  if [ ! -x target/debug/shoulderlab ]; then cargo build --quiet --bin shoulderlab; fi
  export SHOULDERLAB_CLI="$PWD/target/debug/shoulderlab"
fi
set +e
(cd python/tests && "../../$venv/bin/python" -m pytest -q -p no:cacheprovider .)
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
  echo "python: pytest collected no test in python/tests: the CI set-up is broken" >&2
  exit 1
fi
exit "$rc"
