#!/usr/bin/env bash
# The portable build against a native one (issue 19 item 1), same run, same machine: the
# dispatched binary's `bench lattice` (MRT, float and double) at 200^3 on two threads
# (memory-bound) and 24^3 on one thread (3.2 MB of populations in double: in cache, where code
# generation shows; one thread, so OpenMP's barriers do not add their jitter), and `bench
# coupled --deq 8`, the two binaries one after the other in each round (5 rounds; 15 short ones
# in cache), and the median of the per-round ratios (the machine's speed drifts between rounds,
# not within one). Prints a table and writes OUT/dispatch-vs-native.json.
# A native build: cmake -S . -B build-native -G Ninja -DSETTLER_NATIVE=ON && cmake --build
# build-native -j2 --target settler. ~8 min on two idle cores.
#   NATIVE=build-native/cli/settler bash bench/dispatch-vs-native.sh [OUT_DIR]
set -euo pipefail
out=${1:-dispatch-vs-native}
dispatched=${SETTLER_BUILD:-build}/cli/settler
native=${NATIVE:?set NATIVE to a settler binary built with -DSETTLER_NATIVE=ON}
rounds=${ROUNDS:-5}
mkdir -p "$out"
: > "$out/runs.jsonl"
lattice() {  # build size threads precision round repeats
  local bin=$dispatched
  [[ $1 == native ]] && bin=$native
  "$bin" bench lattice --size "$2" --threads "$3" --collision mrt --precision "$4" --repeat "$6" \
    --json | python3 -c "import json,sys; r=json.load(sys.stdin); r['build']='$1'; \
r['bench']='lattice'; r['round']=$5; print(json.dumps(r))" >> "$out/runs.jsonl"
}
for round in $(seq "$rounds"); do
  for precision in float double; do
    for build in dispatched native; do lattice $build 200 2 $precision "$round" 5; done
  done
  for build in dispatched native; do
    bin=$dispatched
    [[ $build == native ]] && bin=$native
    "$bin" bench coupled --deq 8 --precision float --repeat 3 --json | python3 -c "import json,sys; \
r=json.load(sys.stdin); r['build']='$build'; r['bench']='coupled'; r['round']=$round; \
print(json.dumps(r))" >> "$out/runs.jsonl"
  done
  echo "round $round of $rounds done" >&2
done
# In cache the speed follows the machine's level, which changes within seconds: short samples,
# the two binaries one after the other, three times as many pairs.
for round in $(seq $((3 * rounds))); do
  for precision in float double; do
    for build in dispatched native; do lattice $build 24 1 $precision "$round" 1; done
  done
done
python3 "$(dirname "$0")/dispatch_vs_native.py" "$out/runs.jsonl" "$out/dispatch-vs-native.json"
