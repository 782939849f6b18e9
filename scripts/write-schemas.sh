#!/usr/bin/env bash
# Rewrites schema/scene.schema.json and schema/sweep.schema.json from the readers' parameter
# tables (settler scene schema), and the key references docs/reference/{scene,sweep}-keys.md
# from them (scripts/schema_keys.py), after a key was added or changed. The test suite fails while
# the committed files differ from what the tables give.
#   bash scripts/write-schemas.sh [BUILD_DIR]      (default build/)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build}/cli/settler"
mkdir -p docs/reference
for doc in scene sweep; do
  "$bin" scene schema "$doc" > "schema/$doc.schema.json"
  echo "schema/$doc.schema.json written"
  title="$(tr '[:lower:]' '[:upper:]' <<< "${doc:0:1}")${doc:1} document keys"
  /usr/bin/python3 scripts/schema_keys.py "schema/$doc.schema.json" "$title" \
    > "docs/reference/$doc-keys.md"
  echo "docs/reference/$doc-keys.md written"
done
