#!/usr/bin/env bash
# The main job: installs what it needs, builds, and starts the service (settler serve) on a
# small default campaign (examples/default-campaign.json: 6 points at d_eq 6; its time and
# agreement on this machine are in README.md, measured by scripts/measure-main-job.sh) with its
# embedded SQLite store in runs/service. Each job's state change is printed,
# and when the queue runs dry the text diagram and its agreement with the paper;
# `build/cli/settler status --state runs/service` shows progress and ETA from another terminal,
# `build/cli/settler export --state runs/service` the labelled results. Ctrl-C drains (every
# worker checkpoints) and a second start resumes where it stopped.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
exec build/cli/settler serve --state runs/service --submit examples/default-campaign.json "$@"
