#!/usr/bin/env bash
# Rewrites schema/scene.schema.json and schema/sweep.schema.json from the readers' parameter
# tables (settler scene schema), after a key was added or changed. The test suite fails while
# the committed files differ from what the tables give.
#   bash scripts/write-schemas.sh [BUILD_DIR]      (default build/)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build}/cli/settler"
for doc in scene sweep; do
  "$bin" scene schema "$doc" > "schema/$doc.schema.json"
  echo "schema/$doc.schema.json written"
done
