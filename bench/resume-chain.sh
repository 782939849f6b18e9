#!/usr/bin/env bash
# Is a resume bit-exact from every step? For each step D given (default: 256 512 1020 1023 1024
# 1025 1037), a run checkpoints at D, stops at D+1, resumes to the end, and its trajectory is
# compared with a straight run's (h5diff, bit for bit). Before restore_pose (docs/ROBUSTNESS.md)
# D = 1024, 1026 and 1100 differed here; all are IDENTICAL since.   bash bench/resume-chain.sh [D...]
set -euo pipefail
cd "$(dirname "$0")/.."
settler=$PWD/build/cli/settler
dir=$(mktemp -d /tmp/settler-resume-chain.XXXX)
cd "$dir"
steps=("$@")
[ ${#steps[@]} -gt 0 ] || steps=(256 512 1020 1023 1024 1025 1037)
scene() {
  "$settler" scene two-disk --istar 0.0286 --re 20 --theta0 60 --d2 2.82 --deq 4 --steps 3000 \
    --trajectory-every 10 --checkpoint-every "$1" 2> /dev/null
}
scene 1000 > straight.json
"$settler" run straight.json --out straight --quiet --threads 1 > /dev/null 2>&1
for d in "${steps[@]}"; do
  scene "$d" > "s$d.json"
  "$settler" run "s$d.json" --out "r$d" --quiet --threads 1 --steps $((d + 1)) > /dev/null 2>&1
  "$settler" run "s$d.json" --out "r$d" --quiet --threads 1 --resume > /dev/null 2>&1
  if h5diff -q straight/trajectory.h5 "r$d/trajectory.h5" > /dev/null; then
    echo "resumed from $d: IDENTICAL"
  else
    echo "resumed from $d: DIFFERENT"
  fi
done
