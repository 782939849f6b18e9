#!/usr/bin/env bash
# The test suite: installs what it needs, builds with warnings as errors, fuzzes the readers and
# the HTTP server for a bounded time, runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
bash scripts/fuzz.sh 45   # libFuzzer harnesses under ASan + UBSan, 45 s each
ctest --test-dir build -j2 --output-on-failure --timeout 900
