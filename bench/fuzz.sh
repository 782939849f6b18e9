#!/usr/bin/env bash
# A long fuzzing run: HOURS split evenly over the harnesses named (default all four), each
# corpus kept and grown in build-fuzz/corpus/NAME across runs. Prints each harness's executions.
#   bash bench/fuzz.sh HOURS [HARNESS...]      e.g. bench/fuzz.sh 1 http
# SETTLER_FUZZ_RUNS=1000000 stops each harness at that many executions if it gets there first.
set -euo pipefail
cd "$(dirname "$0")/.."
hours=${1:?HOURS}
shift
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(scene sweep http checkpoint)
seconds=$(awk -v h="$hours" -v n="${#harnesses[@]}" 'BEGIN { printf "%d", h * 3600 / n }')
SETTLER_FUZZ_CORPUS="$PWD/build-fuzz/corpus" bash scripts/fuzz.sh "$seconds" "${harnesses[@]}"
