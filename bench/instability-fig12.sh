#!/usr/bin/env bash
# sigma at the paper's Fig 12 point (I* 5.97e-3, Re 100, theta0 60, d2 2.82; issue 35, item 3),
# one change at a time from the campaign's default, each run from a 0.001 deg seeded tilt long
# enough for the growth window (~40 d_eq of fall): one row per variant, as bench/instability-table.sh
# prints them.
#   bench/instability-fig12.sh OUTDIR [DEQ] [RE] [THREADS]   (d_eq 8: ~1 min a variant on one core,
#   d_eq 12 ~5, d_eq 16 ~15)
set -euo pipefail
out=${1:?usage: bench/instability-fig12.sh OUTDIR [DEQ] [RE] [THREADS]}
deq=${2:-8}
re=${3:-100}
threads=${4:-1}
bin=${SETTLER_BUILD:-build}/cli/settler
here=$(dirname "$0")
mkdir -p "$out"
steps=$(/usr/bin/python3 -c "print(int(40 * $deq / 0.04))")
point=(--istar 5.97e-3 --re "$re" --theta0 60 --d2 2.82 --deq "$deq" --tilt 0.001 --settle-cap 1
       --steps "$steps")
"$bin" scene two-disk "${point[@]}" > "$out/base.json"
# The variants that are scene edits (s: the scene, f: its fidelity, c: its contacts);
# SETTLER_VARIANTS replaces the list, and SETTLER_BUILDER_VARIANTS=0 leaves out the builder ones.
variants="default=pass
double=f['precision']='double'
mrt_magic_q=f['mrt_magic_q']=True
trt=f['collision']='trt'
bgk=f['collision']='bgk'
linear=f['interpolation']='linear'
simple=f['interpolation']='simple'
no_lubrication=c['lubrication']=False
restitution_0.5=c['restitution']=0.5
contact_steps_32=c['contact_steps']=32
paper_contacts=c['handoff_body']=0; c['handoff_face']=0; c['handoff_wall']=0
no_tank_force=s['tank_bottom']=False
box_14_deq=exec(\"w=int(round(14*s['parameters']['deq']))\\nfor b in s['bodies']:\\n for k in (0,2): b['position'][k]+= (w-s['domain']['cells'][k])/2\\ns['domain']['cells'][0]=s['domain']['cells'][2]=w\\ns['output']['slices']=[{'axis':'x','index':w//2}]\")
single_disk=s['bodies']=[b for b in s['bodies'] if b['name']=='leading']"
SETTLER_VARIANTS=${SETTLER_VARIANTS:-$variants} SETTLER_BUILD=${SETTLER_BUILD:-build} bash "$here/instability-table.sh" "$out/base.json" "$out" "$threads"
[ "${SETTLER_BUILDER_VARIANTS:-1}" = 1 ] || exit 0
# The variants that are builder options: another u_ref (so tau; the steps follow it), the
# Reynolds controller off.
for v in "u_ref_0.02 0.02" "u_ref_0.08 0.08" "no_re_control 0.04 --no-re-control"; do
  read -r name u flag <<< "$v"
  n=$(/usr/bin/python3 -c "print(int(40 * $deq / $u))")
  "$bin" scene two-disk --istar 5.97e-3 --re "$re" --theta0 60 --d2 2.82 --deq "$deq" --tilt 0.001 \
    --settle-cap 1 --steps "$n" --u-ref "$u" ${flag:-} > "$out/$name-base.json"
  SETTLER_VARIANTS="$name=pass" SETTLER_BUILD=${SETTLER_BUILD:-build} \
    bash "$here/instability-table.sh" "$out/$name-base.json" "$out" "$threads" | tail -n +2
done
