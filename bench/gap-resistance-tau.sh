#!/usr/bin/env bash
# The lattice's own resistance to a closing gap against tau (issue 35): a sphere of radius 4
# driven towards a wall at Re 1 (speed nu / 8), the lattice's force over Brenner's exact one by
# the gap in cells, for the taus of the Fig 12 pair at d_eq 8 and u_ref 0.01, 0.015, 0.04 and
# for 0.52. Prints the table of docs/CONTACTS.md. About 30 s a run on one core.
#   bench/gap-resistance-tau.sh OUTDIR [COLLISION] [INTERPOLATION]
set -euo pipefail
out=${1:?usage: bench/gap-resistance-tau.sh OUTDIR [COLLISION] [INTERPOLATION]}
op=${2:-rr}
interp=${3:-quadratic}
bin=${SETTLER_BUILD:-build}/validation/settler-near-contact
mkdir -p "$out"
for tau in 0.5024 0.5036 0.5096 0.52; do
  speed=$(/usr/bin/python3 -c "print(0.5 * ($tau - 0.5) / 3 / 4)")
  f="$out/sphere-wall-$op-$interp-$tau.json"
  [ -f "$f" ] || OMP_NUM_THREADS=1 "$bin" --case sphere-wall --size 4 --speed "$speed" --tau "$tau" \
    --collision "$op" --interpolation "$interp" --json > "$f"
done
/usr/bin/python3 - "$out" "$op" "$interp" <<'PY'
import json, sys
out, op, interp = sys.argv[1:]
print(f"| tau ({op}, {interp}) | " + " | ".join(["3", "2", "1.5", "1", "0.75", "0.5", "0.3", "0.1"]) + " |")
print("|---" * 9 + "|")
for tau in ["0.5024", "0.5036", "0.5096", "0.52"]:
    d = json.load(open(f"{out}/sphere-wall-{op}-{interp}-{tau}.json"))
    by = {r["gap_cells"]: r["resolved"] for r in d["resolved_by_cells"]}
    cells = [by.get(g) for g in [3.0, 2.0, 1.5, 1.0, 0.75, 0.5, 0.3, 0.1]]
    print(f"| {tau} | " + " | ".join("-" if v is None else f"{v:.2f}" for v in cells) + " |")
PY
