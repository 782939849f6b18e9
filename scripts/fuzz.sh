#!/usr/bin/env bash
# The fuzzing part of the test suite: builds the libFuzzer harnesses of tests/fuzz/ with clang-14,
# AddressSanitizer and UBSan in build-fuzz/, runs each for SECONDS (default 45) on a copy of its
# seed corpus (tests/fuzz/corpus/NAME), prints the executions each reached, and fails on the
# first crash, leak, hang or sanitizer finding (the input is left as build-fuzz/crash-NAME-*).
#   bash scripts/fuzz.sh [SECONDS] [HARNESS...]     harnesses: scene sweep http head checkpoint
# SETTLER_FUZZ_CORPUS=DIR keeps each harness's grown corpus in DIR/NAME (bench/fuzz.sh does).
# SETTLER_FUZZ_RUNS=N also stops each harness after N executions (whichever comes first).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-45}
shift || true
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(scene sweep http head checkpoint)
# Native (one SIMD target): the harnesses fuzz readers and the server, not the kernels, and the
# dispatched kernels' four targets under ASan would add minutes of compiling to every CI run.
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSETTLER_FUZZ=ON -DSETTLER_NATIVE=ON -DSETTLER_BUILD_TESTS=OFF > build-fuzz.log 2>&1 || {
  cat build-fuzz.log
  exit 1
}
cmake --build build-fuzz -j2 --target fuzz_scene fuzz_sweep fuzz_http fuzz_request_head fuzz_checkpoint \
  >> build-fuzz.log 2>&1 || { tail -50 build-fuzz.log; exit 1; }
# One harness: its own corpus copy, log and artifact prefix, so harnesses can run side by side.
fuzz_one() {
  local h=$1 work log started runs corpus
  if [ -n "${SETTLER_FUZZ_CORPUS:-}" ]; then
    work="$SETTLER_FUZZ_CORPUS/$h"
    mkdir -p "$work"
  else
    work=$(mktemp -d)
  fi
  cp -rn "tests/fuzz/corpus/$h/." "$work/"
  log="build-fuzz/fuzz_$h.log"
  local bin="build-fuzz/tests/fuzz/fuzz_$h"
  [ "$h" != head ] || bin=build-fuzz/tests/fuzz/fuzz_request_head
  started=$SECONDS
  local runs_limit=() dict=()
  [ -z "${SETTLER_FUZZ_RUNS:-}" ] || runs_limit=(-runs="$SETTLER_FUZZ_RUNS")
  # A dictionary per harness: http's own, the JSON one for the scene and sweep readers.
  case $h in
    http | head) dict=(-dict=tests/fuzz/dict/http.dict) ;;
    scene | sweep) dict=(-dict=tests/fuzz/dict/json.dict) ;;
  esac
  if ! "$bin" -max_total_time="$seconds" "${runs_limit[@]}" "${dict[@]}" -max_len=65536 -timeout=20 \
       -rss_limit_mb=4096 -print_final_stats=1 -artifact_prefix="build-fuzz/crash-$h-" "$work" \
       > "$log" 2>&1; then
    tail -80 "$log"
    echo "fuzz_$h: FAILED (input kept as build-fuzz/crash-$h-*)"
    return 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}')
  corpus=$(ls "$work" | wc -l)
  echo "fuzz_$h: ${runs:-?} executions in $((SECONDS - started)) s (limit $seconds s), corpus $corpus inputs, no finding"
  [ -n "${SETTLER_FUZZ_CORPUS:-}" ] || rm -rf "$work"
}

# Each harness is one process on one core: SETTLER_FUZZ_JOBS of them (default: one per core)
# run side by side, each for the full SECONDS.
jobs=${SETTLER_FUZZ_JOBS:-$(nproc)}
status=0
for ((i = 0; i < ${#harnesses[@]}; i += jobs)); do
  pids=()
  for h in "${harnesses[@]:i:jobs}"; do
    fuzz_one "$h" > "build-fuzz/fuzz_$h.result" 2>&1 &
    pids+=($!)
  done
  for k in "${!pids[@]}"; do
    wait "${pids[$k]}" || status=1
  done
  for h in "${harnesses[@]:i:jobs}"; do cat "build-fuzz/fuzz_$h.result"; done
  [ $status -eq 0 ] || exit 1
done
