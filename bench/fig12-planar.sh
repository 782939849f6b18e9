#!/usr/bin/env bash
# The planar motion of the Fig 12 pair (I* 5.97e-3, theta0 60, d2 2.82; issue 35): released
# exactly in the plane (no seed), so with the mirror symmetry kept it stays planar, and what it
# does in the plane is the model's answer to the paper's steady Y. One run per variant, one
# change at a time from the campaign's default, 30 000 steps at d_eq 8 (Y* ~150, ~5 min a run on
# one core), classified; then one row per run: measured Re, the half ranges of both pitches and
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
for re in 100 90 80; do
  "$bin" scene two-disk --istar 5.97e-3 --re "$re" --theta0 60 --d2 2.82 --deq "$deq" --tilt 0 \
    --settle-cap 1 --steps "$steps" > "$out/base-re$re.json"
done
# name=base:edit (s: the scene, f: its fidelity, c: its contacts); SETTLER_VARIANTS replaces it.
variants="default=100:pass
re_90=90:pass
re_80=80:pass
restitution_0.5=100:c['restitution']=0.5
paper_contacts=100:c['handoff_body']=0; c['handoff_face']=0; c['handoff_wall']=0
no_lubrication=100:c['lubrication']=False
no_tank_force=100:s['tank_bottom']=False
mrt_magic_q=100:f['mrt_magic_q']=True
linear=100:f['interpolation']='linear'
trt=100:f['collision']='trt'"
runs=()
while IFS= read -r line; do
  [ -n "$line" ] || continue
  name=${line%%=*} rest=${line#*=}
  base=${rest%%:*} edit=${rest#*:}
  /usr/bin/python3 - "$out/base-re$base.json" "$out/$name.json" "$edit" <<'PY'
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
