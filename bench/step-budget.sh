#!/usr/bin/env bash
# What the step budget costs in accuracy (issue 16, item 3; docs/ACCURACY.md "Fewer steps per
# job"). A job's steps are 3 L_y / u_ref: a larger u_ref is fewer steps, at a compressibility
# error that grows as Ma^2. Parts:
#   uref    one AR 0.1 disk at Re_dc 50 and 250, and the Figure 12 pair, at each u_ref of
#           UREFS (drag against the u_ref 0.04 run), d_eq DEQ
#   length  the paper's four highlighted points, run to their labels; bench/step_budget.py then
#           labels each run as it stood at half its steps (settler classify --until) and
#           compares labels and features with the whole run
# One thread per run. Usage: bench/step-budget.sh OUT_DIR [uref] [length]
# Environment: SETTLER_BUILD (build), DEQ (8), UREFS ("0.02 0.04 0.06 0.08"), LENGTH_DEQ (8).
set -euo pipefail
out=${1:?usage: bench/step-budget.sh OUT_DIR [uref] [length]}
shift
parts=${*:-uref length}
build=${SETTLER_BUILD:-build}
deq=${DEQ:-8}
py=/usr/bin/python3
mkdir -p "$out"
export OMP_NUM_THREADS=1
log() { echo "$(date +%H:%M:%S) $*" >&2; }

pair() {  # pair NAME ISTAR RE DEQ [scene options...]
  local name=$1 istar=$2 re=$3 d=$4
  shift 4
  local dir="$out/$name"
  [ -f "$dir/result.json" ] && return 0
  if ! "$build/cli/settler" scene two-disk --istar "$istar" --re "$re" --theta0 60 --d2 2.82 \
    --deq "$d" "$@" > "$dir.json" 2> "$dir.err"; then
    log "$name refused: $(cat "$dir.err")"
    return 0
  fi
  local resume=()
  [ -f "$dir/checkpoint.h5" ] && resume=(--resume)  # an interrupted study goes on
  "$build/cli/settler" run "$dir.json" --out "$dir" --quiet --threads 1 "${resume[@]}" || true
}

for part in $parts; do
  case $part in
  uref)
    for u in ${UREFS:-0.02 0.04 0.06 0.08}; do
      for re in 50 250; do
        log "disk Re_dc $re d_eq $deq u_ref $u"
        steps=$($py -c "print(round(4 * round(37.6 * $deq) / $u))")
        "$build/validation/settler-settle-disk" --deq "$deq" --re "$re" --u "$u" \
          --steps "$steps" --every 100000 --tank-bottom \
          | sed -n 's/^RESULT //p' | $py -c "
import json, sys
r = json.loads(sys.stdin.read()); r['u_ref'] = $u; print(json.dumps(r))" >> "$out/disk.jsonl"
      done
      log "Figure 12 pair d_eq $deq u_ref $u"
      pair "pair-u$u" 5.97e-3 100 "$deq" --u-ref "$u"
    done ;;
  length)
    d=${LENGTH_DEQ:-8}
    # The paper's highlighted points (examples/paper-diagram-verify.json), u_ref raised where
    # Re / d_eq would put tau too close to 1/2 at u_ref 0.04 (the builder's warning).
    for point in "fig12 5.97e-3 100 0.04" "fig14 5.97e-3 255 0.07" "fig15 2.86e-2 320 0.07" \
                 "fig16 1.37e-1 1000 0.1"; do
      read -r name istar re u <<< "$point"
      log "$name (I* $istar, Re $re, u_ref $u) d_eq $d"
      pair "length-$name" "$istar" "$re" "$d" --u-ref "$u"
    done ;;
  *) echo "unknown part $part" >&2; exit 2 ;;
  esac
done
log "wrote $out; tables: /usr/bin/python3 bench/step_budget.py $out"
