#!/usr/bin/env bash
# Disks closing face-on (issue 21, docs/CONTACTS.md "Disks face-on: the squeeze film"): a disk
# driven towards a wall and two disks driven together, AR 0.1, d_c 15, 22.5 and 30 cells, at
# tau 1, with the squeeze film (and, at d_c 15, without it); each run prints the total force over
# Reynolds' film by gap in cells and the largest step changes.
#   bash bench/face-film.sh [SIZES...]      (~6 min on one core)
set -euo pipefail
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(15 22.5 30)
bin=${SETTLER_BUILD:-build}/validation/settler-near-contact
for c in disk-wall disk-pair; do
  handoff=$([ "$c" = disk-wall ] && echo 0.5 || echo 1)
  for d in "${sizes[@]}"; do
    for film in 1 0; do
      [ "$film" = 0 ] && [ "$d" != "${sizes[0]}" ] && continue
      echo "== $c d_c $d, squeeze film hand-off $film cells"
      "$bin" --case "$c" --size "$d" --speed 0.0005 --tau 1 --start-gap 0.5 --box 6 \
        --end-gap 0.002 --handoff "$handoff" --face-handoff "$film"
    done
  done
done
