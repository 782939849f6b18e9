#!/usr/bin/env bash
# Which bounce-back rule survives tau near 1/2 beside thin disks (docs/VALIDATION.md, "The
# linear rule"): the points that diverged with the paper's quadratic rule, each run a fixed
# number of steps with every rule (and, for the first, with TRT and in double), and the step
# at which each diverged or the Re it reached.
#   bench/interpolation-stability.sh OUTDIR [THREADS]     (~10 min on two threads)
# SETTLER_CASES: "name|scene options|steps|variants;..." where variants are
# rule[:collision[:precision]] separated by commas.
set -euo pipefail
out=${1:?usage: bench/interpolation-stability.sh OUTDIR [THREADS]}
threads=${2:-2}
bin=${SETTLER_BUILD:-build}/cli/settler
mkdir -p "$out"
default="fig14_deq16_u05|--istar 5.97e-3 --re 255 --deq 16 --u-ref 0.05|1500|"
default+="quadratic,quadratic:trt,quadratic:mrt:double,simple,linear;"
default+="fig14_deq16_u05_long|--istar 5.97e-3 --re 255 --deq 16 --u-ref 0.05|10000|linear;"
default+="re600_deq12_u10|--istar 2.86e-2 --re 600 --deq 12 --u-ref 0.1|4000|quadratic,linear"
IFS=';' read -ra cases <<< "${SETTLER_CASES:-$default}"
for c in "${cases[@]}"; do
  IFS='|' read -r name opts steps variants <<< "$c"
  IFS=',' read -ra vs <<< "$variants"
  for v in "${vs[@]}"; do
    IFS=':' read -r rule collision precision <<< "$v"
    collision=${collision:-mrt} precision=${precision:-float}
    run="${name}_${rule}_${collision}_${precision}"
    dir="$out/$run"
    [ -f "$dir/result.json" ] && { echo "== $run: done already" >&2; continue; }
    echo "== $run" >&2
    # shellcheck disable=SC2086  # opts is a list of options
    "$bin" scene two-disk $opts --theta0 60 --d2 2.82 --steps "$steps" --settle-cap 0 \
      --interpolation "$rule" --collision "$collision" --precision "$precision" \
      > "$out/$run.json" 2> "$out/$run.scene-warnings" ||
      { echo "the builder refused $run:" >&2; cat "$out/$run.scene-warnings" >&2; exit 1; }
    "$bin" run "$out/$run.json" --out "$dir" --quiet --threads "$threads" || true
  done
done
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
print(f"{'run':>46} {'tau':>7} {'steps':>6}  ended")
for name in sorted(os.listdir(out)):
    path = os.path.join(out, name, "result.json")
    if not os.path.isfile(path):
        continue
    r = json.load(open(path))
    s = json.load(open(os.path.join(out, name + ".json")))
    tau = 0.5 + 3 * s["fluid"]["viscosity"]
    if r["status"] != "done":
        ended = f"{r['status']}: {r.get('message', '')}"
    elif r.get("re_measured") is None:
        ended = "done, Re not measured (too few trajectory rows)"
    else:
        ended = f"done, Re {r['re_measured']:.1f} for {r['re_target']:g}"
    print(f"{name:>46} {tau:7.4f} {r['steps']:6d}  {ended}")
PY
