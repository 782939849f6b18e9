#!/usr/bin/env bash
# The Fig 12 pair in a moving frame (issue 35): at a fixed tau, does the planar swing follow the
# disks' travel through the lattice, or the flow's speed relative to the lattice? d_eq 8, rr,
# exact release, the same fall (1 200 / u_ref steps). Per case:
#   ctl    the builder's scene, Reynolds controller on (the fig12-mach.sh row);
#   fixed  the same with gravity held at ctl's window mean from step 0, the controller off (it
#          measures the speed in the lattice, so it cannot run boosted);
#   boost  fixed, Galilean-boosted by V along +y: fluid, bodies and side walls start moving at V
#          (the walls keep it), gravity times G. The continuum problem is the same.
# A case is "U_REF V [G [INTERPOLATION]]": V "falling" is ctl's fall speed (the pair nearly at
# rest in the lattice), "none" runs ctl alone, a number is a boost in cells per step. Rows by
# bench/frame_table.py, in the lab frame.
#   bench/fig12-frame.sh OUTDIR [THREADS]   (u_ref 0.04: ~5 min a run on one core; 0.01: ~20)
set -euo pipefail
out=${1:?usage: bench/fig12-frame.sh OUTDIR [THREADS]}
threads=${2:-1}
bin=${SETTLER_BUILD:-build}/cli/settler
here=$(dirname "$0")
py=/usr/bin/python3
mkdir -p "$out"
cases="${SETTLER_CASES:-0.04 falling
0.01 0.04
0.01 0.04 0.8
0.01 none 1 linear}"
rows=()
run() {
  [ -f "$out/$1/result.json" ] || "$bin" run "$out/$1.json" --out "$out/$1" --threads "$threads" --quiet || true
  "$bin" classify "$out/$1" > "$out/$1.class.json" 2>/dev/null || true
  rows+=("$out/$1")
}
while read -r u boost g interp; do
  [ -n "$u" ] || continue
  g=${g:-1} interp=${interp:-quadratic}
  tag="u$u$([ "$interp" = quadratic ] || echo "-$interp")"
  n=$($py -c "print(int(30000 * 0.04 / $u))")
  "$bin" scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --deq 8 --tilt 0 \
    --settle-cap 1 --u-ref "$u" --collision rr --interpolation "$interp" --steps "$n" \
    > "$out/ctl-$tag.json" 2>/dev/null
  run "ctl-$tag"
  btag="$tag$([ "$g" = 1 ] || echo "-g$g")"
  $py - "$out" "$tag" "$btag" "$boost" "$g" <<'PY'
import copy, json, sys
out, tag, btag, boost, g = sys.argv[1:6]
s = json.load(open(f"{out}/ctl-{tag}.json"))
r = json.load(open(f"{out}/ctl-{tag}/result.json"))
s.pop("reynolds_control", None)
s["parameters"]["re_control"] = False
s["run"].pop("until_settled", None)
s["gravity"] = r["gravity_window_mean"]
json.dump(s, open(f"{out}/fixed-{tag}.json", "w"), indent=1)
if boost != "none":
    v = r["re_measured"] * s["fluid"]["viscosity"] / s["parameters"]["deq"] \
        if boost == "falling" else float(boost)
    b = copy.deepcopy(s)
    b["gravity"] = [a * float(g) for a in s["gravity"]]
    b["fluid"]["velocity"] = [0, v, 0]
    for body in b["bodies"]:
        body["velocity"] = [0, v, 0]
    for face in ("x_lo", "x_hi", "z_lo", "z_hi"):
        b["boundaries"][face] = {"kind": "wall", "velocity": [0, v, 0]}
    b["parameters"]["frame_velocity"] = v
    json.dump(b, open(f"{out}/boost-{btag}.json", "w"), indent=1)
PY
  [ "$boost" = none ] || run "fixed-$tag"
  [ "$boost" = none ] || run "boost-$btag"
done <<< "$cases"
$py "$here/frame_table.py" $(printf '%s\n' "${rows[@]}" | awk '!seen[$0]++')
