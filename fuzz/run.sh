#!/usr/bin/env bash
# Runs every fuzz target built in BUILD_DIR: first the seed corpus fuzz/corpus/<t> and the kept
# regressions tests/data/fuzz_regressions/<t> once each, then SECONDS of fuzzing into a scratch
# corpus BUILD_DIR/corpus/<t>. Crashes go to BUILD_DIR/artifacts/; any crash fails the script.
# Usage: fuzz/run.sh BUILD_DIR [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
build=$1
seconds=${2:-60}
mkdir -p "$build/artifacts"
for t in model_json eval_input urdf teleop_scenario rt_line serve_message; do
  bin="$build/fuzz/fuzz_$t"
  [ -x "$bin" ] || { echo "fuzz_$t: not built, skipped"; continue; }
  seeds=(fuzz/corpus/$t)
  [ -d tests/data/fuzz_regressions/$t ] && seeds+=(tests/data/fuzz_regressions/$t)
  mkdir -p "$build/corpus/$t"
  # a fixed seed (FUZZ_SEED, default 1) and a cap on executions (FUZZ_RUNS, default 1e5) make a
  # CI run repeatable: the same mutations in the same order, whichever of time and count ends first
  common=(-seed="${FUZZ_SEED:-1}" -runs="${FUZZ_RUNS:-100000}" -timeout=10 -rss_limit_mb=2048 -max_len=8192 -artifact_prefix="$build/artifacts/$t-")
  if ! "$bin" "${common[@]}" -runs=0 "${seeds[@]}" > "$build/fuzz_${t}_seeds.log" 2>&1; then
    tail -n 60 "$build/fuzz_${t}_seeds.log"
    echo "fuzz_$t: a seed or kept regression input fails"
    exit 1
  fi
  log="$build/fuzz_$t.log"
  if ! "$bin" "${common[@]}" -max_total_time="$seconds" -print_final_stats=1 "$build/corpus/$t" "${seeds[@]}" > "$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz_$t: FAILED (input in $build/artifacts/, log $log)"
    exit 1
  fi
  grep -E "^stat::(number_of_executed_units|peak_rss_mb|new_units_added)|^Done" "$log" || true
  echo "fuzz_$t: clean (at most ${seconds} s or ${FUZZ_RUNS:-100000} executions, seed ${FUZZ_SEED:-1})"
done
