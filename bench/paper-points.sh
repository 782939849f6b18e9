#!/usr/bin/env bash
# The paper's highlighted (I*, Re) points (theta0 = 60 deg, d2 = 2.82 d_eq) run coarse with
# `settler run`, classified, and plotted like Figures 12 and 21-22 (docs/VALIDATION.md).
#   bench/paper-points.sh OUTDIR [DEQ]          (d_eq 8: about 10 min on 2 cores)
# Each point is "I* Re u_ref d_eq": Re 1000 needs u_ref 0.08 and d_eq 12 to keep tau above
# 0.5025 (settler scene refuses it at d_eq 8). SETTLER_POINTS overrides the list.
set -euo pipefail
out=${1:?usage: bench/paper-points.sh OUTDIR [DEQ]}
deq=${2:-8}
bin=${SETTLER_BUILD:-build}/cli/settler
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
points=${SETTLER_POINTS:-"5.97e-3 100 0.04 $deq;5.97e-3 255 0.04 $deq;2.86e-2 320 0.04 $deq;1.37e-1 1000 0.08 12"}
IFS=';' read -ra list <<< "$points"
for p in "${list[@]}"; do
  read -r istar re u d <<< "$p"
  name="istar${istar}_re${re}_deq${d}"
  dir="$out/$name"
  echo "== $name (u_ref $u)" >&2
  "$bin" scene two-disk --istar "$istar" --re "$re" --theta0 60 --d2 2.82 --deq "$d" \
    --u-ref "$u" > "$out/$name.json"
  "$bin" run "$out/$name.json" --out "$dir" --quiet || echo "run ended with $?" >&2
  "$bin" classify "$dir" > "$dir/classification.json"
  python3 -c "
import json, sys
r = json.load(open('$dir/result.json')); c = json.load(open('$dir/classification.json'))
print(json.dumps({'point': '$name', 'status': r['status'], 're_measured': r['re_measured'],
  'pattern': c['pattern'], 'contact_regime': c['contact_regime'], 'confidence': c['confidence'],
  'reason': c['reason'], 'seconds': r['seconds']}))" | tee -a "$out/summary.jsonl"
  if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
    /usr/bin/python3 "$here/plot_two_disk.py" "$dir" "$out/$name.svg" --pair "$out/${name}_pair.svg" \
      --title "I* = $istar, target Re = $re, d_eq = $d"
  fi
done
echo "wrote $out/summary.jsonl" >&2
