#!/usr/bin/env bash
# Runs every libFuzzer target of build/fuzz for a bounded number of executions from its seed
# corpus (fuzz/corpus/TARGET, read only; new inputs go to build/fuzz/work/TARGET). Fails on the
# first crash, leak, sanitizer report or error without a message (the input is saved as
# build/fuzz/artifacts/TARGET-crash-*). Prints executions and time per target.
#   fuzz/run.sh [RUNS_PER_TARGET]   (default 200000: 14 targets, 2.8M executions)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-200000}
build=build/fuzz
total=0
printf '%-20s %10s %10s %10s\n' target executions seconds exec/s
for binary in "$build"/fuzz/fuzz_*; do
  target=${binary##*/fuzz_}
  work=$build/work/$target
  mkdir -p "$work" "$build/artifacts"
  log=$build/work/$target.log
  seeds=()
  [[ -d fuzz/corpus/$target ]] && seeds=("fuzz/corpus/$target")
  start=$(date +%s%3N)
  if ! "$binary" -runs="$runs" -seed=1 -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$build/artifacts/$target-" "$work" "${seeds[@]}" > "$log" 2>&1; then
    tail -n 60 "$log" >&2
    echo "fuzz_$target FAILED (log: $log)" >&2
    exit 1
  fi
  ms=$(( $(date +%s%3N) - start + 1 ))
  executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  total=$((total + executions))
  printf '%-20s %10d %8d.%01d %10d\n' "$target" "$executions" $((ms / 1000)) $((ms % 1000 / 100)) \
    $((executions * 1000 / ms))
done
echo "total executions: $total, crashes: 0"
