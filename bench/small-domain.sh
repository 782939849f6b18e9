#!/usr/bin/env bash
# Where a small domain's step goes (issue 21 item 7): one sphere (d 12 and d 24 cells) falling
# in a closed 72 x 120 x 72 box, and a fixed sphere (d 8) in a 48 x 24 x 24 stream. Prints the
# seconds per step of each effect, the cost per unit of its work (per wall link, per body link
# and solid cell, per cell swept) and its share of the sweep. With OLD=<settler binary> the same
# scenes run with that binary too, alternating, for a before/after. ~1 min on one core.
#   bash bench/small-domain.sh [OUT_DIR]        OLD=path/to/settler bash bench/small-domain.sh
set -euo pipefail
out=${1:-small-domain}
bin=${SETTLER_BUILD:-build}/cli/settler
mkdir -p "$out"
python3 "$(dirname "$0")/small_domain.py" scenes "$out"
for s in box-sphere-d12 box-sphere-d24 stream-sphere-d8; do
  for round in 1 2 3; do
    rm -rf "${out:?}/$s-new-$round"
    "$bin" run "$out/$s.json" --out "$out/$s-new-$round" --threads 1 --quiet
    if [[ -n "${OLD:-}" ]]; then
      rm -rf "${out:?}/$s-old-$round"
      "$OLD" run "$out/$s.json" --out "$out/$s-old-$round" --threads 1 --quiet
    fi
  done
done
python3 "$(dirname "$0")/small_domain.py" report "$out"
