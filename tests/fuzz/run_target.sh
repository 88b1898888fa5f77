#!/usr/bin/env bash
# Runs one libFuzzer target for a bounded number of inputs over its seed corpus.
# Usage: run_target.sh BINARY FUZZ_DIR TARGET RUNS WORK_DIR   (MAX_TIME=S also stops it after S seconds)
# New inputs go to WORK_DIR/corpus (the seed corpus in FUZZ_DIR/corpus/TARGET is only read), crash,
# timeout and out-of-memory inputs to WORK_DIR/artifacts; the log is WORK_DIR/log.txt. Exit status
# is libFuzzer's: non-zero on the first finding.
set -uo pipefail
bin=$1 dir=$2 target=$3 runs=$4 work=$5
[ -x "$bin" ] || { echo "run_target.sh: $bin is not built" >&2; exit 1; }
rm -rf "$work/corpus" "$work/artifacts"
mkdir -p "$work/corpus" "$work/artifacts"
args=(-runs="$runs" -seed=1 -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1
      -artifact_prefix="$work/artifacts/")
[ -f "$dir/dict/$target.dict" ] && args+=(-dict="$dir/dict/$target.dict")
[ -n "${MAX_TIME:-}" ] && args+=(-max_total_time="$MAX_TIME")
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
"$bin" "${args[@]}" "$work/corpus" "$dir/corpus/$target" 2>&1 | tee "$work/log.txt" | grep -E "^(#[0-9]+[[:space:]]+(INITED|DONE)|stat::|==[0-9]+==ERROR|SUMMARY|FUZZ FINDING|artifact_prefix|Test unit written)" 
exit "${PIPESTATUS[0]}"
