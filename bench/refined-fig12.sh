#!/usr/bin/env bash
# Issue 36, stage c: the Fig 12 point (I* 5.97e-3, Re 100, theta0 60, d2 2.82) from a 0.001 deg
# seeded tilt over 40 d_eq of fall (the growth-rate window of bench/instability-fig12.sh),
# refined (d_eq 32 at the disks in a box that follows them, 16 outside) against uniform d_eq 24,
# both half precision, MRT, on THREADS threads; then both runs side by side against the fall
# (bench/compare_fall.py, with docs/figures/refined_fig12.svg) and their labels at that length.
#   bash bench/refined-fig12.sh OUTDIR [THREADS]   (2 threads: ~50 min each on this machine)
set -euo pipefail
out=${1:?usage: bench/refined-fig12.sh OUTDIR [THREADS]}
threads=${2:-2}
bin=${SETTLER_BUILD:-build}/cli/settler
mkdir -p "$out"
point=(--istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 --precision half --tilt 0.001
       --settle-cap 1)
"$bin" scene two-disk "${point[@]}" --deq 16 --refine-levels 2 --steps 32000 > "$out/refined.json"
"$bin" scene two-disk "${point[@]}" --deq 24 --steps 24000 > "$out/uniform24.json"
for n in refined uniform24; do
  [ -f "$out/$n/result.json" ] && continue
  "$bin" bench instability --scene "$out/$n.json" --run "$out/$n" --threads "$threads" \
    > "$out/$n.out" 2> "$out/$n.log"
  "$bin" classify "$out/$n" > "$out/$n.class.json" || true
done
for n in refined uniform24; do
  /usr/bin/python3 -c "import json,sys; j=json.load(open(sys.argv[1])); o=j['offset_cells']; y=j['yaw_degrees']; print(f\"{sys.argv[2]}: fall {j['fall_deq']:.1f} d_eq, sigma offset {o.get('sigma_per_deq', float('nan')):.3f} (R2 {o.get('r2', float('nan')):.2f}), sigma yaw {y.get('sigma_per_deq', float('nan')):.3f} (R2 {y.get('r2', float('nan')):.2f})\")" "$out/$n.out" "$n"
done
/usr/bin/python3 "$(dirname "$0")/compare_fall.py" "$out/refined" "$out/uniform24" \
  --labels "$out/refined.class.json" "$out/uniform24.class.json" --svg docs/figures/refined_fig12.svg
