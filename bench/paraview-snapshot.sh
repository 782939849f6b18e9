#!/usr/bin/env bash
# The two disks inside their flow in ParaView, rendered headless (docs/SCENES.md, issue 19):
# the paper's set-up at I* 2.86e-2, Re 70, d_eq 8, 3600 steps with one volume snapshot at the
# end (~25 s on one core), then bench/paraview_snapshot.py under pvbatch and a virtual X server.
# Needs Debian's paraview, python3-paraview and xvfb (apt-get install them first).
#   bash bench/paraview-snapshot.sh [OUT_DIR]      -> OUT_DIR/paraview-two-disks.png
set -euo pipefail
out=${1:-paraview-snapshot}
bin=${SETTLER_BUILD:-build}/cli/settler
mkdir -p "$out"
"$bin" scene two-disk --istar 0.0286 --re 70 --theta0 60 --d2 2.82 --deq 8 --steps 3600 |
  /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
d["output"].update({"fields_every": 3600, "volume": True, "trajectory_every": 50})
d["run"].pop("until_settled", None)  # one snapshot at step 3600, then stop
print(json.dumps(d))' > "$out/scene.json"
rm -rf "${out:?}/run"
"$bin" run "$out/scene.json" --out "$out/run" --threads "${SETTLER_THREADS:-1}" --quiet
# pvbatch embeds the system Python (its paraview module lives there): a clean environment keeps
# another python3 on PATH out of its way. Translucent rendering under Xvfb aborts now and then:
# one retry.
render() {
  env -i PATH=/usr/bin:/bin HOME="$HOME" xvfb-run -a pvbatch \
    "$(dirname "$0")/paraview_snapshot.py" "$out/run" "$out/paraview-two-disks.png"
}
render || render
