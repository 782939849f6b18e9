#!/usr/bin/env bash
# Read-heavy load on the HTTP API while a campaign runs (docs/PERFORMANCE.md): settler serve on
# the default campaign (both cores busy with simulations at nice 10), then wrk for 30 s on the
# diagram and job endpoints, paced near 1000 requests/s (12 connections, 10 ms between a
# connection's requests), and once unpaced for the ceiling. Prints wrk's latency distribution.
#   bench/web-load.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-30}
bin=${SETTLER_BUILD:-build}/cli/settler
state=$(mktemp -d /tmp/settler-web-load.XXXXXX)
port=18${RANDOM:0:3}
"$bin" serve --state "$state" --port "$port" --submit examples/default-campaign.json \
  > "$state/serve.log" 2>&1 &
daemon=$!
trap 'kill $daemon 2>/dev/null; wait $daemon 2>/dev/null; rm -rf "$state"' EXIT
for _ in $(seq 100); do curl -sf "http://127.0.0.1:$port/api/v1/health" >/dev/null && break; sleep 0.1; done
sleep 2  # the first jobs are running
cat > "$state/paced.lua" <<'LUA'
local paths = {"/api/v1/diagram", "/api/v1/jobs/1", "/api/v1/diagram.svg", "/api/v1/campaigns"}
local n = 0
request = function()
  n = n + 1
  return wrk.format("GET", paths[(n % #paths) + 1])
end
delay = function() return 10 end
LUA
sed '/^delay/d' "$state/paced.lua" > "$state/unpaced.lua"
echo "== paced: 12 connections, 10 ms apart (~1000 req/s), ${secs} s, while the campaign runs"
wrk -t2 -c12 -d"${secs}s" --latency -s "$state/paced.lua" "http://127.0.0.1:$port"
echo "== unpaced: 10 connections as fast as they go, ${secs} s"
wrk -t2 -c10 -d"${secs}s" --latency -s "$state/unpaced.lua" "http://127.0.0.1:$port"
echo "== jobs running during the load:"
"$bin" status --state "$state" | head -12
