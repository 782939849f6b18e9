#!/usr/bin/env bash
# Near-contact forces against exact Stokes resistances (issue 21, docs/CONTACTS.md): a sphere
# driven at constant speed towards a wall, and two spheres driven towards each other, at radii
# 4, 6, 8 and 12 cells and two speeds a decade apart, plus the relaxation-time scan; each run one
# JSON line from settler-near-contact; bench/near_contact_table.py prints the tables.
#   bash bench/near-contact.sh [OUT.jsonl] [TAU] [RADII...]     (~40 min on 2 cores at tau 0.6)
set -euo pipefail
out=${1:-near-contact.jsonl}
tau=${2:-0.6}
shift 2 || true
radii=("$@")
[ ${#radii[@]} -gt 0 ] || radii=(4 6 8 12)
bin=${SETTLER_BUILD:-build}/validation/settler-near-contact
: > "$out"
nu=$(python3 -c "print(($tau - 0.5) / 3)")
for a in "${radii[@]}"; do
  for re in 0.05 0.5; do  # Re = 2 a U / nu at a = 6: the speeds are a decade apart
    u=$(python3 -c "print(round($re * $nu / 12, 7))")
    for c in sphere-wall sphere-pair; do
      echo "== $c a $a U $u tau $tau" >&2
      "$bin" --case "$c" --size "$a" --speed "$u" --tau "$tau" ${SETTLER_NEAR_CONTACT_ARGS:-} \
        --json >> "$out"
    done
  done
done
echo "wrote $out" >&2
