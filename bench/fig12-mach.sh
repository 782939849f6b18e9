#!/usr/bin/env bash
# The Fig 12 pair's planar swing against the lattice's Mach number (issue 35): released exactly
# in the plane (no seed), d_eq 8, the same fall for every u_ref (1 200 / u_ref steps, Y* ~150),
# MRT down to where it stays stable and rr (stable nearer tau 1/2) below, and the contact twice
# as short in steps (N_c 2) at the default u_ref, which makes the contact as stiff in physical
# time as N_c 8 at u_ref 0.01. One row per run, as bench/fig12-planar.sh prints them.
#   bench/fig12-mach.sh OUTDIR [DEQ] [THREADS]   (u_ref 0.04: ~5 min on one core; 0.01: ~17)
set -euo pipefail
out=${1:?usage: bench/fig12-mach.sh OUTDIR [DEQ] [THREADS]}
deq=${2:-8}
threads=${3:-1}
bin=${SETTLER_BUILD:-build}/cli/settler
here=$(dirname "$0")
mkdir -p "$out"
# name collision u_ref contact_steps
cases="${SETTLER_CASES:-mrt-u0.04 mrt 0.04 8
mrt-u0.03 mrt 0.03 8
mrt-u0.02 mrt 0.02 8
mrt-u0.015 mrt 0.015 8
mrt-u0.01 mrt 0.01 8
rr-u0.04 rr 0.04 8
rr-u0.015 rr 0.015 8
rr-u0.01 rr 0.01 8
mrt-u0.04-nc2 mrt 0.04 2
rr-u0.04-nc2 rr 0.04 2}"
runs=()
while read -r name collision u nc; do
  [ -n "$name" ] || continue
  n=$(/usr/bin/python3 -c "print(int(30000 * $deq / 8 * 0.04 / $u))")
  "$bin" scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --deq "$deq" --tilt 0 \
    --settle-cap 1 --u-ref "$u" --collision "$collision" --steps "$n" 2>/dev/null |
    /usr/bin/python3 -c "import json, sys; s = json.load(sys.stdin); s['contacts']['contact_steps'] = $nc; json.dump(s, sys.stdout, indent=1)" \
      > "$out/$name.json"
  if [ ! -f "$out/$name/result.json" ]; then
    "$bin" run "$out/$name.json" --out "$out/$name" --threads "$threads" --quiet || true
  fi
  "$bin" classify "$out/$name" > "$out/$name.class.json" 2>/dev/null || true
  runs+=("$out/$name")
done <<< "$cases"
/usr/bin/python3 "$here/planar_swing.py" "${runs[@]}"
