#!/usr/bin/env bash
# Symmetry breaking as a knob (issue 17): the Figure 12 point (I* 5.97e-3, Re 100, theta0 60,
# d2 2.82) released without a perturbation and with seeded tilts, classified; the table says
# whether each left its plane of release (phi, the X* range) and what it was labelled.
#   bench/symmetry.sh OUTDIR [DEQ] [THREADS]     (d_eq 8: ~5 min a run on one thread)
# SETTLER_CASES: "tilt seed;..." (default "0 1;0.5 1;0.5 2").
set -euo pipefail
out=${1:?usage: bench/symmetry.sh OUTDIR [DEQ] [THREADS]}
deq=${2:-8}
threads=${3:-1}
bin=${SETTLER_BUILD:-build}/cli/settler
mkdir -p "$out"
IFS=';' read -ra cases <<< "${SETTLER_CASES:-0 1;0.5 1;0.5 2}"
for c in "${cases[@]}"; do
  read -r tilt seed <<< "$c"
  name="fig12_deq${deq}_tilt${tilt}_seed${seed}"
  dir="$out/$name"
  [ -f "$dir/result.json" ] && { echo "== $name: done already" >&2; continue; }
  echo "== $name" >&2
  "$bin" scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --deq "$deq" \
    --tilt "$tilt" --seed "$seed" > "$out/$name.json"
  "$bin" run "$out/$name.json" --out "$dir" --quiet --threads "$threads" || echo "run ended with $?" >&2
done
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
print(f"{'run':>28} {'Re':>6} {'pattern':>12} {'contacts':>9}  motion (why)")
for name in sorted(os.listdir(out)):
    path = os.path.join(out, name, "result.json")
    if not os.path.isfile(path):
        continue
    r = json.load(open(path))
    m = r.get("classification", {}).get("decisions", {}).get("motion", {})
    print(f"{name:>28} {r['re_measured']:6.1f} {str(r['pattern']):>12} {r['contact_regime']:>9}  "
          f"{m.get('value', '?')} ({m.get('why', '')})")
PY
