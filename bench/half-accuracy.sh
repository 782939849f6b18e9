#!/usr/bin/env bash
# 16-bit population storage against float where it matters (issue 16, docs/ACCURACY.md "Half
# precision"): the analytic cases (settler-verify-half), one AR 0.1 disk settling at Re_dc 50
# and 250 (Appendix A2's case: C_D against the float run of the same d_eq), and the Figure 12
# pair (Y*-trajectories and labels). One thread per run; ~15 min for "verify disk pair" at
# d_eq 8, about 1 h more with DISK_DEQ="8 12".
#   bench/half-accuracy.sh OUT_DIR [verify] [disk] [pair]
# Environment: SETTLER_BUILD (build), DISK_DEQ (8), PAIR_DEQ (8), PRECISIONS (float half),
# DISK_POINTS ("Re_dc u_ref" pairs, comma-separated; "50 0.04,250 0.06"). The d_eq 16 check of
# the finer preset: DISK_DEQ=16 DISK_POINTS="50 0.06" OMP_NUM_THREADS=2 (~35 min, machine idle).
set -euo pipefail
out=${1:?usage: bench/half-accuracy.sh OUT_DIR [verify] [disk] [pair]}
shift
parts=${*:-verify disk pair}
build=${SETTLER_BUILD:-build}
precisions=${PRECISIONS:-float half}
py=/usr/bin/python3
mkdir -p "$out"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
log() { echo "$(date +%H:%M:%S) $*" >&2; }

for part in $parts; do
  case $part in
  verify)
    log "analytic cases"
    "$build/validation/settler-verify-half" > "$out/verify-half.md" ;;
  disk)
    # Re_dc and the speed budget as bench/disk-drag.sh: 0.06 at Re_dc 250 keeps tau > 0.506.
    for deq in ${DISK_DEQ:-8}; do
      IFS=, read -ra points <<< "${DISK_POINTS:-50 0.04,250 0.06}"
      for point in "${points[@]}"; do
        read -r re u <<< "$point"
        steps=$($py -c "print(round(4 * round(37.6 * $deq) / $u))")
        for prec in $precisions; do
          log "disk Re_dc $re d_eq $deq $prec"
          "$build/validation/settler-settle-disk" --deq "$deq" --re "$re" --u "$u" \
            --steps "$steps" --every 100000 --tank-bottom --precision "$prec" \
            | sed -n 's/^RESULT //p' >> "$out/disk.jsonl"
        done
      done
    done ;;
  pair)
    for deq in ${PAIR_DEQ:-8}; do
      for prec in $precisions; do
        log "Figure 12 pair d_eq $deq $prec"
        dir="$out/pair-deq$deq-$prec"
        "$build/cli/settler" scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 \
          --deq "$deq" --precision "$prec" > "$dir.json"
        "$build/cli/settler" run "$dir.json" --out "$dir" --quiet --threads 1 || true
      done
      # Float again from another seed of the release tilt: how far chaos alone moves the pair.
      log "Figure 12 pair d_eq $deq float, seed 2"
      dir="$out/pair-deq$deq-float-seed2"
      "$build/cli/settler" scene two-disk --istar 5.97e-3 --re 100 --theta0 60 --d2 2.82 \
        --deq "$deq" --precision float --seed 2 > "$dir.json"
      "$build/cli/settler" run "$dir.json" --out "$dir" --quiet --threads 1 || true
    done ;;
  *) echo "unknown part $part" >&2; exit 2 ;;
  esac
done
log "wrote $out; tables: /usr/bin/python3 bench/half_accuracy.py $out"
