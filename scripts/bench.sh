#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Benchmarks: set-up, a Release build of its own (build-bench/), the peak
# memory measurements, the Google Benchmark suite (JSON in build-bench/), then
# a summary with ratios to the GSL baselines and one PASS/FAIL line per
# scaling check and target (bench/bench_summary.py).
#
#   scripts/bench.sh             full run (under ~10 minutes on 2 cores)
#   scripts/bench.sh --quick     smoke run: one repetition, short min time
#   scripts/bench.sh --filter=REGEX   only the matching benchmarks
#                                     (e.g. 'tune_' for the tuning sweeps)
#   scripts/bench.sh --strict    exit 3 when a check fails
#   scripts/bench.sh --no-build  reuse build-bench/ as it is
# Other arguments go to l1s_bench (e.g. --benchmark_min_time=2,
# --l1s_max_threads=8, --l1s_reps=5, --l1s_global for the global L1 (GLPK)
# baselines, which take minutes).
set -euo pipefail
cd "$(dirname "$0")/.."

quick=0 strict=0 build=1 filter="" extra=()
for a in "$@"; do
  case "$a" in
    --quick) quick=1 ;;
    --strict) strict=1 ;;
    --no-build) build=0 ;;
    --filter=*) filter="${a#--filter=}" ;;
    *) extra+=("$a") ;;
  esac
done

dir=build-bench
if [ "$build" -eq 1 ]; then
  scripts/setup.sh
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DL1S_BUILD_TESTS=OFF -DL1S_BUILD_BENCH=ON >/dev/null
  cmake --build "$dir" -j "$(nproc 2>/dev/null || echo 2)" --target l1s_bench l1spline
fi
bin="$dir/bench/l1s_bench"
[ -x "$bin" ] || { echo "bench.sh: $bin was not built (Google Benchmark or GSL missing?)" >&2; exit 1; }

json="$dir/bench.json" mem="$dir/bench-mem.jsonl" cli="$dir/bench-cli.jsonl" md="$dir/bench-summary.md"
args=(--benchmark_out="$json" --benchmark_out_format=json)
if [ "$quick" -eq 1 ]; then
  args+=(--l1s_quick --benchmark_min_time=0.01)
fi
partial=()
if [ -n "$filter" ]; then
  args+=(--benchmark_filter="$filter")
  partial=(--partial)
fi

# Peak memory: each fit in a process of its own (getrusage ru_maxrss).
: >"$mem"
if [ -z "$filter" ] || [[ "mem" =~ $filter ]]; then
  echo "=== peak memory"
  for spec in curve,batch,1000000,3,2,2 functional,batch,1000000,1,1,2 curve,pipeline,1000000,3,2,2; do
    "$bin" --l1s_mem="$spec" | tee -a "$mem" || true
  done
fi

# The command-line program, whole process: fit --order 2 of a 1e6 x 3 .npy
# with 1 and 2 threads (bench/bench_cli.py; --filter=cli selects it alone).
: >"$cli"
if [ -z "$filter" ] || [[ "cli" =~ $filter ]]; then
  echo "=== CLI fit, whole process"
  reps=3
  [ "$quick" -eq 1 ] && reps=1
  python3 bench/bench_cli.py "$dir/l1spline" "$dir" --reps "$reps" | tee -a "$cli" || true
fi

echo "=== l1s_bench ${args[*]} ${extra[*]}"
start=$(date +%s)
"$bin" "${args[@]}" "${extra[@]}"
echo "=== suite took $(( $(date +%s) - start )) s; JSON: $json"

rc=0
python3 bench/bench_summary.py "$json" --mem "$mem" --cli "$cli" --markdown "$md" "${partial[@]}" || rc=$?
echo "markdown tables: $md"
if [ "$rc" -eq 3 ] && [ "$strict" -eq 0 ]; then rc=0; fi
exit "$rc"
