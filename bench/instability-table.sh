#!/usr/bin/env bash
# The growth rate sigma of the out-of-plane motion against every suspect, one change at a time
# (issue 35, docs/VALIDATION.md "Out of the plane"): a base scene (a single disk or a pair,
# released with a small seed out of the y-z plane) run once per variant through `settler bench
# instability --scene`, one row each: the fall reached, sigma of the offset and of the yaw (per
# d_eq of fall) with the R^2 of each fit.
#   bench/instability-table.sh BASE_SCENE OUTDIR [THREADS]
#   (examples/scenes/instability-broadside.json: ~10 s a variant on one thread)
# SETTLER_VARIANTS: lines "name=python statements" run on the scene document s, its fidelity f
# and its contacts c (default: the fluid and coupling knobs below).
set -euo pipefail
base=${1:?usage: bench/instability-table.sh BASE_SCENE OUTDIR [THREADS]}
out=${2:?usage: bench/instability-table.sh BASE_SCENE OUTDIR [THREADS]}
threads=${3:-1}
bin=${SETTLER_BUILD:-build}/cli/settler
py=/usr/bin/python3
mkdir -p "$out"
default="default=pass
double=f['precision']='double'
trt=f['collision']='trt'
bgk=f['collision']='bgk'
mrt_magic_q=f['mrt_magic_q']=True
linear=f['interpolation']='linear'
simple=f['interpolation']='simple'
conventional_exchange=f['momentum_exchange']='conventional'
no_mass_return=f['conserve_mass']=False
no_force_averaging=f['force_averaging']=False
cover_impulses_on=f['cover_impulses']='on'
impulse_relaxation_1=f['impulse_relaxation']=1
viscosity_half=s['fluid']['viscosity']*=0.5
viscosity_double=s['fluid']['viscosity']*=2"
IFS=$'\n' read -d '' -ra variants <<< "${SETTLER_VARIANTS:-$default}" || true
printf '%-24s %6s %9s %5s %9s %5s\n' variant fall sigma_x r2 sigma_yaw r2
for v in "${variants[@]}"; do
  name=${v%%=*}
  code=${v#*=}
  "$py" - "$base" "$out/$name.json" "$code" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = s.setdefault("fidelity", {})
c = s.setdefault("contacts", {})
exec(sys.argv[3])
if not c: del s["contacts"]
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
  rm -rf "${out:?}/$name"
  "$bin" bench instability --scene "$out/$name.json" --run "$out/$name" --threads "$threads" \
    > "$out/$name.out" 2> "$out/$name.log" || true
  "$py" - "$out/$name.out" "$name" <<'PY'
import json, sys
try:
    j = json.load(open(sys.argv[1]))
except Exception:
    print(f"{sys.argv[2]:<24} (no result: see the .log)")
    sys.exit()
def cell(fit):
    return (f"{fit['sigma_per_deq']:9.3f} {fit['r2']:5.2f}" if fit.get("ok")
            else f"{'-':>9} {'-':>5}")
print(f"{sys.argv[2]:<24} {j['fall_deq']:6.1f} {cell(j['offset_cells'])} {cell(j['yaw_degrees'])}")
PY
done
