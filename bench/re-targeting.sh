#!/usr/bin/env bash
# Points at their target Re (issue 17): the paper's four highlighted points and a single disk,
# each run with the Reynolds controller (the default) and without it (--no-re-control), so the
# table shows where each lands and what gravity the controller chose (docs/SCENES.md).
#   bench/re-targeting.sh OUTDIR [DEQ] [THREADS]      (d_eq 8: about 90 min on one thread)
# Each point is "I* Re u_ref d_eq bodies": Re 1000 needs u_ref 0.08 and d_eq 12 (tau above
# 0.5025); bodies 1 keeps the leading disk only. SETTLER_POINTS overrides the list.
set -euo pipefail
out=${1:?usage: bench/re-targeting.sh OUTDIR [DEQ] [THREADS]}
deq=${2:-8}
threads=${3:-1}
bin=${SETTLER_BUILD:-build}/cli/settler
mkdir -p "$out"
points=${SETTLER_POINTS:-"5.97e-3 100 0.04 $deq 1;5.97e-3 100 0.04 $deq 2;5.97e-3 255 0.04 $deq 2;2.86e-2 320 0.04 $deq 2;1.37e-1 1000 0.08 12 2"}
IFS=';' read -ra list <<< "$points"
for p in "${list[@]}"; do
  read -r istar re u d bodies <<< "$p"
  for control in on off; do
    name="istar${istar}_re${re}_deq${d}_bodies${bodies}_control-${control}"
    dir="$out/$name"
    [ -f "$dir/result.json" ] && { echo "== $name: done already" >&2; continue; }
    echo "== $name" >&2
    flag=""; [ "$control" = off ] && flag="--no-re-control"
    "$bin" scene two-disk --istar "$istar" --re "$re" --theta0 60 --d2 2.82 --deq "$d" \
      --u-ref "$u" $flag > "$out/$name.json"
    if [ "$bodies" = 1 ]; then
      python3 - "$out/$name.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["bodies"] = [b for b in s["bodies"] if b["name"] == "leading"]
s["name"] = "one disk: " + s["name"]
json.dump(s, open(sys.argv[1], "w"), indent=1)
PY
    fi
    "$bin" run "$out/$name.json" --out "$dir" --quiet --threads "$threads" || echo "run ended with $?" >&2
  done
done
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
print(f"{'I*':>8} {'target':>6} {'bodies':>6} {'control':>7} {'Re':>7} {'off by':>7} {'g scale':>8} "
      f"{'g range after fast':>19} {'pattern':>12} {'contacts':>9} {'minutes':>7}")
for name in sorted(os.listdir(out)):
    path = os.path.join(out, name, "result.json")
    if not os.path.isfile(path):
        continue
    r = json.load(open(path))
    p = r["parameters"]
    rep = next((e["report"] for e in r["effects"] if e["name"] == "reynolds_control"), None)
    re, target = r["re_measured"], p["re"]
    scale = f"{rep['gravity_scale']:.3f}" if rep else "1"
    w = rep.get("gravity_scale_after_fast") if rep else None
    rng = f"{w['lowest']:.3f}-{w['highest']:.3f}" if w else "-"
    bodies = 1 if "one disk" in r["scene"] else 2
    print(f"{p['istar']:>8g} {target:>6g} {bodies:>6} {'on' if rep else 'off':>7} {re:7.1f} "
          f"{100 * (re / target - 1):+6.1f}% {scale:>8} {rng:>19} {str(r['pattern']):>12} "
          f"{r['contact_regime']:>9} {r['seconds'] / 60:7.1f}")
PY
