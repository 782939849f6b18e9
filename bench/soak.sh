#!/usr/bin/env bash
# Soak test of settler serve (not in CI: ~10 minutes on two cores). One campaign of small jobs
# runs undisturbed for reference; the same campaign then runs on a tmpfs state directory while
# the daemon or a random worker is killed with SIGKILL at random moments, KILLS times (default
# 100), a checkpoint is damaged (64 KiB of random bytes) a third of the way, and the disk is
# filled for 15 s half way. At the end every job must be done exactly once, and every job's
# trajectory.h5 must equal the undisturbed run's bit for bit (h5diff). Throughout the disturbed
# run, 1 000 idle connections (SETTLER_SOAK_IDLE) and 32 reconnecting ones hold the daemon's
# port (bench/soak_clients.py), and /health must answer every probe within 1 s.
#   bash bench/soak.sh [KILLS] [SEED]       (as root: it mounts a tmpfs)
set -euo pipefail
cd "$(dirname "$0")/.."
kills=${1:-100}
seed=${2:-1}
RANDOM=$seed
command -v sqlite3 > /dev/null || apt-get install -y -qq sqlite3 > /dev/null
settler=$PWD/build/cli/settler
[ -x "$settler" ] || bash scripts/build.sh
work=$(mktemp -d /tmp/settler-soak.XXXX)
echo "soak: $kills kills, seed $seed, in $work"

# Eight points of the smallest paper set-up (d_eq 4): ~30 s each on one core.
cat > "$work/sweep.json" <<'EOF'
{"settler_sweep": 1, "name": "soak", "istar": [0.0286], "re": [20, 30, 40, 50, 60, 70, 80, 90],
 "fidelity": {"deq": 4}, "max_failures": 20,
 "run": {"steps": 24000, "checkpoint_every": 1500, "trajectory_every": 50}}
EOF

wait_done() {  # STATE TIMEOUT: until every job of the campaign is done
  local state=$1 until=$((SECONDS + $2))
  while [ $SECONDS -lt $until ]; do
    local left
    left=$(sqlite3 "$state/settler.db" "SELECT COUNT(*) FROM jobs WHERE state != 'done'" 2>/dev/null || echo 9)
    [ "$left" = 0 ] && return 0
    sleep 1
  done
  return 1
}

# 1. The undisturbed reference.
ref=$work/reference
"$settler" submit "$work/sweep.json" --state "$ref" > /dev/null
"$settler" serve --state "$ref" --cores 2 --port 0 > "$work/reference.log" 2>&1 &
ref_pid=$!
wait_done "$ref" 1800 || { echo "reference run did not finish"; exit 1; }
kill -TERM $ref_pid; wait $ref_pid || true
echo "reference: 8 jobs done in $SECONDS s"

# 2. The disturbed run, on a tmpfs (for the full disk).
state=$work/soak
mkdir -p "$state"
mount -t tmpfs -o size=400m tmpfs "$state"
# On the way out the disturbed state is copied next to the reference (for a look), then unmounted.
trap 'cp -a "$state" "$work/soak-state" 2>/dev/null; umount -l "$state" 2>/dev/null || true' EXIT
"$settler" submit "$work/sweep.json" --state "$state" > /dev/null
daemon_kills=0 worker_kills=0 corrupted=0 disk_full=0
# One port for every daemon of the run, so that the clients below find each new one.
port=$(/usr/bin/python3 -c "import socket; s=socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])")
start_daemon() {
  "$settler" serve --state "$state" --cores 2 --port "$port" >> "$work/soak.log" 2>&1 &
  daemon=$!
}
start_daemon
# Throughout: IDLE idle connections from 40 addresses and 32 from 127.0.0.1 that reopen as soon
# as they are closed, and a health probe every 0.25 s that must be answered within 1 s.
idle=${SETTLER_SOAK_IDLE:-1000}
/usr/bin/python3 bench/soak_clients.py "$port" "$idle" 32 > "$work/clients.json" &
clients=$!
for ((i = 1; i <= kills; i++)); do
  sleep "$(awk -v r=$RANDOM 'BEGIN { printf "%.2f", 0.5 + 2.5 * r / 32767 }')"
  if [ $i -eq $((kills / 3)) ]; then
    # Damage the checkpoint of a job that has one, with the daemon down so it is resumed.
    kill -KILL $daemon; wait $daemon 2>/dev/null || true
    sleep 2  # its workers drain (SIGTERM from the dying parent)
    cp=""
    for key in $(sqlite3 "$state/settler.db" "SELECT key FROM jobs WHERE state != 'done'"); do
      if [ -f "$state/jobs/$key/checkpoint.h5" ]; then cp="$state/jobs/$key/checkpoint.h5"; break; fi
    done
    if [ -n "$cp" ]; then
      size=$(stat -c %s "$cp")
      head -c 65536 /dev/urandom | dd of="$cp" bs=1 seek=$((size / 2)) conv=notrunc status=none
      corrupted=$((corrupted + 1))
    fi
    daemon_kills=$((daemon_kills + 1))
    start_daemon
    continue
  fi
  if [ $i -eq $((kills / 2)) ]; then
    dd if=/dev/zero of="$state/filler" bs=1M count=1000 status=none 2>/dev/null || true
    sleep 15
    rm -f "$state/filler"
    disk_full=1
  fi
  workers=($(pgrep -f "settler run $state/jobs" || true))
  if [ $((RANDOM % 10)) -lt 6 ] || [ ${#workers[@]} -eq 0 ]; then
    kill -KILL $daemon 2>/dev/null || true
    wait $daemon 2>/dev/null || true
    daemon_kills=$((daemon_kills + 1))
    start_daemon
  else
    kill -KILL "${workers[$((RANDOM % ${#workers[@]}))]}" 2>/dev/null || true
    worker_kills=$((worker_kills + 1))
  fi
done
if ! kill -0 $daemon 2>/dev/null; then start_daemon; fi
wait_done "$state" 3600 || { echo "the disturbed run did not finish"; tail -40 "$work/soak.log"; exit 1; }
kill -TERM $clients; wait $clients || true
kill -TERM $daemon; wait $daemon || true

# 3. The ledger.
q() { sqlite3 "$state/settler.db" "$1"; }
done_jobs=$(q "SELECT COUNT(*) FROM jobs WHERE state = 'done'")
done_events=$(q "SELECT COUNT(*) FROM events WHERE state = 'done'")
results=$(q "SELECT COUNT(*) FROM results")
lost=$((8 - done_jobs))
duplicated=$((done_events - done_jobs + results - done_jobs))
differing=0
labels="SELECT j.key, r.status, r.steps, r.pattern, r.contact_regime, r.re_measured FROM results r JOIN jobs j ON j.id = r.job_id WHERE j.key = '%s'"
for key in $(q "SELECT key FROM jobs"); do
  # shellcheck disable=SC2059
  a=$(sqlite3 "$ref/settler.db" "$(printf "$labels" "$key")")
  # shellcheck disable=SC2059
  b=$(q "$(printf "$labels" "$key")")
  if ! h5diff -q "$ref/jobs/$key/trajectory.h5" "$state/jobs/$key/trajectory.h5" > /dev/null 2>&1 ||
     [ "$a" != "$b" ]; then
    differing=$((differing + 1))
    echo "job $key differs from the undisturbed run: '$a' vs '$b'"
  fi
done
rejected=$(cat "$state"/jobs/*/log.txt | grep -c "is not resumed" || true)
storage=$(grep -c "^storage: " "$work/soak.log" || true)
attempts=$(q "SELECT COUNT(*) FROM attempts")
echo "kills survived: $daemon_kills of the daemon, $worker_kills of workers; checkpoints damaged: $corrupted (rejected on resume: $rejected); disk filled: $disk_full time(s) (storage reports: $storage)"
echo "attempts: $attempts for 8 jobs; jobs lost: $lost, duplicated: $duplicated, results differing from the undisturbed run: $differing"
echo "clients: $(cat "$work/clients.json")"
health_failed=$(/usr/bin/python3 -c "import json; print(json.load(open('$work/clients.json'))['failed'])")
[ "$lost" = 0 ] && [ "$duplicated" = 0 ] && [ "$differing" = 0 ] && [ "$health_failed" = 0 ]
