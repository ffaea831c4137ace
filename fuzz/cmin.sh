#!/usr/bin/env bash
# Minimise each target's seeds with cargo fuzz cmin (coverage, libFuzzer's -merge=1) over the
# committed seeds and the grown corpus (corpus/<target>, when there is one): the inputs that add
# coverage, smallest first, are left in cmin-work/<target> (copy them over seeds/<target> to
# keep them; README.md). MAX_LEN: the bytes of each input read (default 65536). RUSTC_BOOTSTRAP=1
# as run_all.sh.
set -euo pipefail
cd "$(dirname "$0")"
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then
  TARGETS=(fuzz_trc fuzz_csv fuzz_c3d fuzz_landmarks fuzz_ratings fuzz_emg fuzz_trials fuzz_trc_run fuzz_contact)
fi
for t in "${TARGETS[@]}"; do
  work="cmin-work/$t"
  rm -rf "$work"
  mkdir -p "$work"
  cp seeds/"$t"/* "$work"/ 2>/dev/null || true
  if [ -d "corpus/$t" ]; then cp -n corpus/"$t"/* "$work"/ 2>/dev/null || true; fi
  before=$(ls "$work" | wc -l)
  RUSTC_BOOTSTRAP=1 cargo fuzz cmin -O -s none "$t" "$work" -- -max_len="${MAX_LEN:-65536}" -rss_limit_mb=4096 \
    > "/tmp/cmin-$t.log" 2>&1
  after=$(ls "$work" | wc -l)
  echo "$t: $before inputs -> $after, $(du -sb "$work" | cut -f1) bytes"
done
