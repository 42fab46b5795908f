#!/usr/bin/env bash
# Prints docs/PERFORMANCE.md's renderer table rows: each configuration of BM_Render in its own
# process, 5 repetitions, the median frame (ms) and its preprocess / sort+bin / raster split.
#   bench/render_table.sh [build/release/bench/gaia_bench]
set -euo pipefail
bench=${1:-build/release/bench/gaia_bench}
for scene in 1 0; do
  for cfg in 65536/256/1 65536/256/2 262144/512/1 262144/512/2 262144/1024/1 262144/1024/2 262144/512/2/avx2; do
    kernel=0
    [[ $cfg == */avx2 ]] && { cfg=${cfg%/avx2}; kernel=1; }
    "$bench" --benchmark_filter="BM_Render/$cfg/$scene/$kernel/" --benchmark_repetitions=5 \
      --benchmark_report_aggregates_only=true 2>/dev/null | awk -v cfg="$cfg" -v k="$kernel" '
      /_median/ {
        for (i = 1; i <= NF; ++i) { split($i, kv, "="); if (kv[2] != "") v[kv[1]] = kv[2] }
        printf "| %s %s | %s | frame %s | pre %.1f | sort %.1f | raster %.1f | instances %s |\n",
               $(NF-1), cfg, k ? "avx2" : $NF, $2, v["pre_ms"], v["sort_ms"], v["raster_ms"], v["instances"]
      }'
  done
done
