#!/usr/bin/env bash
# The recursive regularized operator (rr, issue 37) beside MRT on the body cases: the settling
# disk against Clift (Appendix A2) at d_eq 8, Re_dc 50 and at d_eq 12, Re_dc 250 (the campaigns'
# tau, u 0.06), rr with both rules; the sphere settling in a closed box (SI) against
# Schiller-Naumann; then Zick & Homsy's sphere array (settler-verify-bodies --quick, every
# operator). One row per run. ~35 min on one core.
#   bash bench/rr-accuracy.sh OUT
set -euo pipefail
out=${1:?usage: bench/rr-accuracy.sh OUT}
build=${SETTLER_BUILD:-build}
mkdir -p "$out"
disk() {  # NAME ARGS...
  local name=$1
  shift
  [ -s "$out/$name.txt" ] ||
    "$build/validation/settler-settle-disk" --tank-bottom "$@" > "$out/$name.txt" 2>&1 || true
  /usr/bin/python3 - "$name" "$out/$name.txt" <<'PY'
import json, sys
row = [l for l in open(sys.argv[2]) if l.startswith("RESULT ")]
if not row:
    print(f"| {sys.argv[1]} | did not finish | | | |")
else:
    r = json.loads(row[-1][7:])
    print(f"| {sys.argv[1]} | {r['re']:.1f} | {r['cd']:.3f} | {r['cd'] / r['cd_clift']:.3f} "
          f"| {r['spread'] * 100:.1f} % |")
PY
}
echo "| settling disk (AR 0.1, tank bottom) | Re_dc measured | C_D | ratio to Clift | speed spread |"
echo "|---|---|---|---|---|"
for op in mrt rr; do disk "deq8-re50-$op" --deq 8 --re 50 --steps 0 --collision "$op"; done
disk "deq8-re50-rr-linear" --deq 8 --re 50 --steps 0 --collision rr --interpolation linear
for op in mrt rr; do
  disk "deq12-re250-$op" --deq 12 --re 250 --u 0.06 --steps 30000 --collision "$op"
done
disk "deq12-re250-rr-linear" --deq 12 --re 250 --u 0.06 --steps 30000 --collision rr \
  --interpolation linear
echo
echo "| sphere settling in a closed box (SI) | speed mm/s | Re | ratio to Schiller-Naumann (unbounded) |"
echo "|---|---|---|---|"
for op in mrt rr; do
  d="$out/sphere-$op"
  /usr/bin/python3 -c "
import json, sys
s = json.load(open('examples/scenes/sphere-settling-si.json'))
s.setdefault('fidelity', {})['collision'] = '$op'
json.dump(s, open('$d.json', 'w'), indent=1)"
  [ -s "$d/result.json" ] || "$build/cli/settler" run "$d.json" --out "$d" --threads 1 --quiet
  /usr/bin/python3 - "$d" "$op" <<'PY'
import sys
from pathlib import Path
sys.path.insert(0, "bench")
import io, contextlib
import scene_examples as se
buf = io.StringIO()
with contextlib.redirect_stdout(buf):
    se.settling_si(Path(sys.argv[1]))
line = buf.getvalue()
import re
u, re_, ratio = re.search(r"([\d.]+) mm/s at Re ([\d.]+);.*ratio ([\d.]+)", line).groups()
print(f"| {sys.argv[2]} | {u} | {re_} | {ratio} |")
PY
done
echo
[ -s "$out/verify-bodies.md" ] || "$build/validation/settler-verify-bodies" --quick > "$out/verify-bodies.md"
cat "$out/verify-bodies.md"
