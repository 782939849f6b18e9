#!/usr/bin/env bash
# Does more resistance in the gap bring the Fig 12 pair's steady Y at the default u_ref (issue
# 35)? At u_ref 0.01 (tau 0.5024 at d_eq 8) the lattice itself resists a closing gap 10.6 times
# Brenner's exact force at half a cell, at u_ref 0.04 (tau 0.5096) 3.3 times
# (settler-near-contact --collision rr, docs/VALIDATION.md). Here the model adds what the low
# tau adds, at u_ref 0.04: its lubrication at lubrication_scale times the viscosity, handed on
# at handoff_body cells. rr, d_eq 8, exact release, the fall of bench/fig12-mach.sh (Y* ~150);
# one row per run, as bench/fig12-planar.sh prints them.
#   bench/fig12-gap-resistance.sh OUTDIR [DEQ] [THREADS]   (~5 min a run on one core)
set -euo pipefail
out=${1:?usage: bench/fig12-gap-resistance.sh OUTDIR [DEQ] [THREADS]}
deq=${2:-8}
threads=${3:-1}
bin=${SETTLER_BUILD:-build}/cli/settler
here=$(dirname "$0")
mkdir -p "$out"
# name lubrication_scale handoff_body
cases="${SETTLER_CASES:-lub1-h1.5 1 1.5
lub4-h1.5 4 1.5
lub10-h1.5 10 1.5}"
runs=()
while read -r name scale handoff; do
  [ -n "$name" ] || continue
  n=$(/usr/bin/python3 -c "print(int(30000 * $deq / 8))")
  "$bin" scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --deq "$deq" --tilt 0 \
    --settle-cap 1 --u-ref 0.04 --collision rr --steps "$n" 2>/dev/null |
    /usr/bin/python3 -c "import json, sys; s = json.load(sys.stdin); s['contacts']['lubrication_scale'] = $scale; s['contacts']['handoff_body'] = $handoff; json.dump(s, sys.stdout, indent=1)" \
      > "$out/$name.json"
  if [ ! -f "$out/$name/result.json" ]; then
    "$bin" run "$out/$name.json" --out "$out/$name" --threads "$threads" --quiet || true
  fi
  "$bin" classify "$out/$name" > "$out/$name.class.json" 2>/dev/null || true
  runs+=("$out/$name")
done <<< "$cases"
/usr/bin/python3 "$here/planar_swing.py" "${runs[@]}"
