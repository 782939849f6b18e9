#!/usr/bin/env bash
# Half against float in alternating runs on the same machine (issue 16): the periodic 200^3
# lattice (MRT, 2 threads: sweep, step, ceiling, compute limit) and the paper's box at d_eq 16
# (sweep alone with no wall work, fluid-only step with the x walls in the sweep and in the pass,
# coupled step). Writes one JSON object per run to OUT (default docs/results/half-speed.json) and
# prints a table; ~4 min. Run it with the machine otherwise idle.
#   bench/half-speed.sh [OUT] [ROUNDS]
set -euo pipefail
out=${1:-docs/results/half-speed.json}
rounds=${2:-2}
bin=${SETTLER_BUILD:-build}/cli/settler
tmp=$(mktemp)
for r in $(seq "$rounds"); do
  for p in float half; do
    echo "round $r: lattice $p" >&2
    "$bin" bench lattice --size 200 --collision mrt --precision "$p" --threads 2 --repeat 5 --json \
      | /usr/bin/python3 -c "import json,sys; j=json.load(sys.stdin); j['kind']='lattice'; j['round']=$r; print(json.dumps(j))" >> "$tmp"
  done
  for p in float half; do
    echo "round $r: coupled d_eq 16 $p" >&2
    "$bin" bench coupled --deq 16 --precision "$p" --threads 2 --repeat 5 --json \
      | /usr/bin/python3 -c "import json,sys; j=json.load(sys.stdin); j['kind']='coupled'; j['round']=$r; print(json.dumps(j))" >> "$tmp"
  done
done
/usr/bin/python3 - "$tmp" "$out" <<'EOF'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
json.dump(rows, open(sys.argv[2], "w"), indent=1)
print("| round | precision | sweep MLUPS | step MLUPS | fraction of ceiling | ceiling GB/s | compute MLUPS | step / compute |")
print("|---|---|---|---|---|---|---|---|")
for r in rows:
    if r["kind"] == "lattice":
        m = r["mlups"]
        print(f"| {r['round']} | {r['precision']} | {m['sweep']:.0f} | {m['step']:.0f} | "
              f"{r['fraction_of_ceiling']:.3f} | {r['bandwidth_gbs']:.1f} | {r['compute_mlups']:.0f} | "
              f"{m['step'] / r['compute_mlups']:.2f} |")
print("\n| round | precision | sweep alone ms | fluid step ms | fluid / sweep | walls in the pass ms | pass / sweep | coupled ms | disks' own ms |")
print("|---|---|---|---|---|---|---|---|---|")
for r in rows:
    if r["kind"] == "coupled":
        print(f"| {r['round']} | {r['precision']} | {r['sweep_only_ms']:.2f} | {r['fluid_step_ms']:.2f} | "
              f"{r['fluid_over_sweep']:.3f} | {r['fluid_step_pass_ms']:.2f} | "
              f"{r['fluid_step_pass_ms'] / r['sweep_only_ms']:.3f} | {r['coupled_step_ms']:.2f} | {r['bodies_ms']:.2f} |")
EOF
rm -f "$tmp"
