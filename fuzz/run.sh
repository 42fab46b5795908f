#!/usr/bin/env bash
# Runs every libFuzzer target of build/fuzz for a bounded number of executions from its seed
# corpus (fuzz/corpus/TARGET, read only; new inputs go to build/fuzz/work/TARGET), as many targets
# at once as there are cores (GAIA_FUZZ_JOBS). Fails on any crash, leak, sanitizer report or error
# without a message (the input is saved as build/fuzz/artifacts/TARGET-crash-*). Prints
# executions and time per target.
#   fuzz/run.sh [RUNS_PER_TARGET]   (default 200000: 15 targets, 3.0M executions)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-200000}
jobs=${GAIA_FUZZ_JOBS:-$(nproc)}
build=build/fuzz
mkdir -p "$build/artifacts"

# One target: its log in build/fuzz/work/TARGET.log, a line "TARGET EXECUTIONS MILLISECONDS" in
# TARGET.result when it passed.
run_target() {
  local binary=$1 target=${1##*/fuzz_}
  local work=$build/work/$target log=$build/work/$target.log seeds=()
  mkdir -p "$work"
  rm -f "$work.result"
  [[ -d fuzz/corpus/$target ]] && seeds=("fuzz/corpus/$target")
  local start
  start=$(date +%s%3N)
  "$binary" -runs="$runs" -seed=1 -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$target-" "$work" "${seeds[@]}" > "$log" 2>&1 || return 1
  echo "$target $(sed -n 's/^stat::number_of_executed_units: *//p' "$log") $(( $(date +%s%3N) - start + 1 ))" \
    > "$work.result"
}

targets=("$build"/fuzz/fuzz_*)
running=0
for binary in "${targets[@]}"; do
  if (( running >= jobs )); then
    wait -n || true
    running=$((running - 1))
  fi
  run_target "$binary" &
  running=$((running + 1))
done
wait

failed=0 total=0
printf '%-20s %10s %10s %10s\n' target executions seconds exec/s
for binary in "${targets[@]}"; do
  target=${binary##*/fuzz_}
  if [[ ! -s $build/work/$target.result ]]; then
    tail -n 60 "$build/work/$target.log" >&2
    echo "fuzz_$target FAILED (log: $build/work/$target.log)" >&2
    failed=1
    continue
  fi
  read -r _ executions ms < "$build/work/$target.result"
  total=$((total + executions))
  printf '%-20s %10d %8d.%01d %10d\n' "$target" "$executions" $((ms / 1000)) $((ms % 1000 / 100)) \
    $((executions * 1000 / ms))
done
(( failed == 0 )) || exit 1
echo "total executions: $total, crashes: 0"
