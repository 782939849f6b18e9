#!/usr/bin/env bash
# examples/analysis.py on a tiny two-disk job (d_eq 5, 800 steps) and a committed campaign
# export: it must run, agree with the run's observables.csv and write both figures.
#   check_analysis.sh SETTLER_BINARY SOURCE_DIR WORK_DIR
set -euo pipefail
bin=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$bin" scene two-disk --istar 0.137 --re 40 --theta0 60 --d2 2.82 --deq 5 --steps 800 |
  /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
d["run"].pop("until_settled", None)
d["output"]["trajectory_every"] = 20
print(json.dumps(d))' > "$work/scene.json"
"$bin" run "$work/scene.json" --out "$work/run" --threads 1 --quiet
/usr/bin/python3 "$src/examples/analysis.py" "$src/docs/results/paper-campaign-3.csv" \
  "$work/run" "$work/analysis"
test -s "$work/analysis-diagram.png" && test -s "$work/analysis-figure12.png"
