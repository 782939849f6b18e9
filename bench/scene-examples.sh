#!/usr/bin/env bash
# Runs the scenes of examples/scenes/ (docs/WRITING-SCENES.md) and prints their figures against
# published values (bench/scene_examples.py). ~1 min on one core.
#   bash bench/scene-examples.sh [OUT_DIR]
set -euo pipefail
out=${1:-scene-examples}
bin=${SETTLER_BUILD:-build}/cli/settler
mkdir -p "$out"
for s in sphere-settling-si sphere-in-stream sphere-toward-wall couette-sphere; do
  rm -rf "${out:?}/$s"
  "$bin" run "examples/scenes/$s.json" --out "$out/$s" --threads "${SETTLER_THREADS:-1}" --quiet
done
python3 "$(dirname "$0")/scene_examples.py" "$out"
