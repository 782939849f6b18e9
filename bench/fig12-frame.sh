#!/usr/bin/env bash
# The Fig 12 pair in a moving frame (issue 35): is the planar swing made by the disks' travel
# through the lattice, or by the lattice's speeds (Mach number), at a fixed tau? For each case,
# d_eq 8, rr, exact release, the same fall (1 200 / u_ref steps):
#   ctl    the builder's scene, Reynolds controller on (the fig12-mach.sh row);
#   fixed  the same with gravity held at ctl's window mean, the controller off;
#   boost  fixed, Galilean-boosted by V along +y: fluid, bodies and side walls start moving at V
#          (the walls keep it), so the bodies travel through the lattice at V minus their fall.
# V "falling" is ctl's own fall speed (the pair nearly at rest in the lattice); a number is a
# boost in cells per step. Rows by bench/frame_table.py (Re, pitches, D* over the second half,
# in the lab frame).
#   bench/fig12-frame.sh OUTDIR [THREADS]   (u_ref 0.04: ~5 min a run on one core; 0.01: ~20)
set -euo pipefail
out=${1:?usage: bench/fig12-frame.sh OUTDIR [THREADS]}
threads=${2:-1}
bin=${SETTLER_BUILD:-build}/cli/settler
here=$(dirname "$0")
py=/usr/bin/python3
mkdir -p "$out"
cases="${SETTLER_CASES:-0.04 falling
0.01 0.04}"
rows=()
run() {
  [ -f "$out/$1/result.json" ] || "$bin" run "$out/$1.json" --out "$out/$1" --threads "$threads" --quiet || true
  "$bin" classify "$out/$1" > "$out/$1.class.json" 2>/dev/null || true
}
while read -r u boost; do
  [ -n "$u" ] || continue
  n=$($py -c "print(int(30000 * 0.04 / $u))")
  "$bin" scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --deq 8 --tilt 0 \
    --settle-cap 1 --u-ref "$u" --collision rr --steps "$n" > "$out/ctl-u$u.json" 2>/dev/null
  run "ctl-u$u"
  $py - "$out" "$u" "$boost" <<'PY'
import copy, json, sys
out, u, boost = sys.argv[1], sys.argv[2], sys.argv[3]
s = json.load(open(f"{out}/ctl-u{u}.json"))
r = json.load(open(f"{out}/ctl-u{u}/result.json"))
s.pop("reynolds_control", None)
s["parameters"]["re_control"] = False
s["run"].pop("until_settled", None)
s["gravity"] = r["gravity_window_mean"]
json.dump(s, open(f"{out}/fixed-u{u}.json", "w"), indent=1)
deq = s["parameters"]["deq"]
v = r["re_measured"] * s["fluid"]["viscosity"] / deq if boost == "falling" else float(boost)
b = copy.deepcopy(s)
b["fluid"]["velocity"] = [0, v, 0]
for body in b["bodies"]:
    body["velocity"] = [0, v, 0]
for face in ("x_lo", "x_hi", "z_lo", "z_hi"):
    b["boundaries"][face] = {"kind": "wall", "velocity": [0, v, 0]}
b["parameters"]["frame_velocity"] = v
json.dump(b, open(f"{out}/boost-u{u}.json", "w"), indent=1)
PY
  run "fixed-u$u"
  run "boost-u$u"
  rows+=("$out/ctl-u$u" "$out/fixed-u$u" "$out/boost-u$u")
done <<< "$cases"
$py "$here/frame_table.py" "${rows[@]}"
