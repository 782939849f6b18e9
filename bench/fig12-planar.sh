#!/usr/bin/env bash
# The planar motion of the Fig 12 pair (I* 5.97e-3, theta0 60, d2 2.82; issue 35): released
# exactly in the plane (no seed), so with the mirror symmetry kept it stays planar, and what it
# does in the plane is the model's answer to the paper's steady Y. One run per variant, one
# change at a time from the campaign's default, 30 000 steps at d_eq 8 (Y* ~150, ~5 min a run on
# one core; u_ref 0.02 three times that), classified; then one row per run: measured Re, the half ranges of both pitches and
# the range of D* over the second half of the fall, |phi|, and the labels.
#   bench/fig12-planar.sh OUTDIR [DEQ] [THREADS]
set -euo pipefail
out=${1:?usage: bench/fig12-planar.sh OUTDIR [DEQ] [THREADS]}
deq=${2:-8}
threads=${3:-1}
bin=${SETTLER_BUILD:-build}/cli/settler
here=$(dirname "$0")
mkdir -p "$out"
steps=$(/usr/bin/python3 -c "print(int(30000 * $deq / 8))")
# The builder's bases: Re 100, 90, 80 at u_ref 0.04, and Re 100 at u_ref 0.06 and 0.02 (the
# same fall: the steps scale as 1 / u_ref).
for base in "100 0.04" "90 0.04" "80 0.04" "100 0.06" "100 0.02"; do
  set -- $base
  n=$(/usr/bin/python3 -c "print(int($steps * 0.04 / $2))")
  "$bin" scene two-disk --istar 5.97e-3 --re "$1" --theta0 60 --d2 2.82 --deq "$deq" --tilt 0 \
    --settle-cap 1 --u-ref "$2" --steps "$n" > "$out/base-re$1-u$2.json" 2>/dev/null
done
# name=base:edit (s: the scene, f: its fidelity, c: its contacts); SETTLER_VARIANTS replaces it
# (bench/*.variants hold other sets, one variant a line: SETTLER_VARIANTS="$(cat FILE)").
variants="default=re100-u0.04:pass
re_90=re90-u0.04:pass
re_80=re80-u0.04:pass
restitution_0.5=re100-u0.04:c['restitution']=0.5
paper_contacts=re100-u0.04:c['handoff_body']=0; c['handoff_face']=0; c['handoff_wall']=0
no_lubrication=re100-u0.04:c['lubrication']=False
no_tank_force=re100-u0.04:s['tank_bottom']=False
mrt_magic_q=re100-u0.04:f['mrt_magic_q']=True
linear=re100-u0.04:f['interpolation']='linear'
trt=re100-u0.04:f['collision']='trt'
u_ref_0.06=re100-u0.06:pass
u_ref_0.02=re100-u0.02:pass"
runs=()
while IFS= read -r line; do
  [ -n "$line" ] || continue
  name=${line%%=*} rest=${line#*=}
  base=${rest%%:*} edit=${rest#*:}
  /usr/bin/python3 - "$out/base-$base.json" "$out/$name.json" "$edit" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); f, c = s["fidelity"], s["contacts"]
exec(sys.argv[3])
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
  if [ ! -f "$out/$name/result.json" ]; then
    "$bin" run "$out/$name.json" --out "$out/$name" --threads "$threads" --quiet || true
  fi
  "$bin" classify "$out/$name" > "$out/$name.class.json" 2>/dev/null || true
  runs+=("$out/$name")
done <<< "${SETTLER_VARIANTS:-$variants}"
/usr/bin/python3 "$here/planar_swing.py" "${runs[@]}"
