#!/usr/bin/env bash
# Run every fuzz target for SECONDS each (default 60) on its corpus (grown in corpus/, started
# from the committed seeds/) and append the seconds run
# and the outcome to fuzz/log.tsv (cumulative time per target: sum that column).
# RUSTC_BOOTSTRAP=1 lets cargo-fuzz's nightly flags work on a stable toolchain.
set -uo pipefail
cd "$(dirname "$0")"
SECONDS_EACH="${1:-60}"
shift || true
TARGETS=("$@")
if [ ${#TARGETS[@]} -eq 0 ]; then
  TARGETS=(fuzz_trc fuzz_csv fuzz_c3d fuzz_landmarks fuzz_ratings fuzz_emg fuzz_trials fuzz_trc_run fuzz_contact)
fi
[ -f log.tsv ] || printf 'date\ttarget\tseconds\truns\tresult\n' > log.tsv
for t in "${TARGETS[@]}"; do
  mkdir -p "corpus/$t" "seeds/$t"
  start=$(date +%s)
  # New inputs go to the first folder (corpus/, not committed); seeds/ is read only.
  RUSTC_BOOTSTRAP=1 cargo fuzz run -O "$t" "corpus/$t" "seeds/$t" -- \
    -max_total_time="$SECONDS_EACH" -max_len=65536 -rss_limit_mb=4096 > "/tmp/fuzz-$t.log" 2>&1
  rc=$?
  secs=$(( $(date +%s) - start ))
  runs=$(grep -o 'Done [0-9]* runs' "/tmp/fuzz-$t.log" | grep -o '[0-9]*' | tail -1)
  if [ $rc -eq 0 ]; then result=ok; else result="crash (rc $rc, see artifacts/$t)"; fi
  printf '%s\t%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$t" "$secs" "${runs:-?}" "$result" >> log.tsv
  echo "$t: $secs s, ${runs:-?} runs, $result"
done
