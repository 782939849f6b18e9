#!/usr/bin/env bash
# A real one-node Slurm cluster on loopback for the executor's tests (run as root), all state
# under one directory: munged with its own key and socket, slurmctld and slurmd in the
# foreground. The facts it relies on are in ../shared/NOTES.md ("Slurm on one machine").
#   slurm_cluster.sh start DIR   -> prints "export SLURM_CONF=DIR/slurm.conf" when it answers
#   slurm_cluster.sh stop DIR
#   slurm_cluster.sh kill-node DIR         the node dies: slurmd, every slurmstepd and its job
#   slurm_cluster.sh start-node DIR        slurmd again (ReturnToService=2 takes the node back)
#   slurm_cluster.sh stop-controller DIR   slurmctld stops (its state stays in DIR/state)
#   slurm_cluster.sh start-controller DIR  slurmctld again, waits until it answers
set -euo pipefail
cmd=$1
dir=$(realpath -m "$2")
host=$(hostname -s)
export SLURM_CONF=$dir/slurm.conf
start_slurmd() {
  slurmd -D -N "$host" -f "$dir/slurm.conf" >> "$dir/log/slurmd.out" 2>&1 &
  echo $! > "$dir/slurmd.pid"
}
start_slurmctld() {
  slurmctld -D -f "$dir/slurm.conf" >> "$dir/log/slurmctld.out" 2>&1 &
  echo $! > "$dir/slurmctld.pid"
}
wait_for() {  # a command, up to 40 s (a loaded CI machine is slow to schedule the daemons)
  for _ in $(seq 200); do
    if "$@"; then return 0; fi
    sleep 0.2
  done
  echo "slurm_cluster.sh $cmd: no answer from $1; logs in $dir/log" >&2
  for f in "$dir"/log/{munged.out,munged.log,slurmctld.out,slurmctld.log,slurmd.out,slurmd.log}; do
    [ -f "$f" ] && { echo "--- tail of $f" >&2; tail -n 15 "$f" >&2; }
  done
  return 1
}
# A port nothing listens on, below the kernel's ephemeral range (where the other tests' client
# sockets land: a slurmd port drawn inside it could be taken by one of them).
free_port() {  # lo hi
  local lo=$1 hi=$2 p
  local eph_lo
  eph_lo=$(cut -f1 /proc/sys/net/ipv4/ip_local_port_range 2>/dev/null || echo 32768)
  # An ephemeral range that starts below this one leaves the range as asked.
  if [ "$hi" -ge "$eph_lo" ] && [ "$((eph_lo - 1))" -gt "$((lo + 100))" ]; then hi=$((eph_lo - 1)); fi
  for _ in $(seq 50); do
    p=$((lo + RANDOM % (hi - lo)))
    if ! timeout 1 bash -c "exec 3<> /dev/tcp/127.0.0.1/$p" 2>/dev/null; then
      echo "$p"
      return 0
    fi
  done
  echo "slurm_cluster.sh: no free port in $lo-$hi" >&2
  return 1
}
node_up() { sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; }
controller_up() { scontrol ping 2>/dev/null | grep -q UP; }
case "$cmd" in
  kill-node)
    kill -9 "$(cat "$dir/slurmd.pid")" 2>/dev/null || true
    for p in $(pgrep -f '^slurmstepd' || true); do
      kill -9 "$p" $(pgrep -P "$p" || true) 2>/dev/null || true
    done
    exit 0 ;;
  start-node) start_slurmd; wait_for node_up; exit ;;
  stop-controller)
    kill "$(cat "$dir/slurmctld.pid")" 2>/dev/null || true
    while kill -0 "$(cat "$dir/slurmctld.pid")" 2>/dev/null; do sleep 0.1; done
    exit 0 ;;
  start-controller) start_slurmctld; wait_for controller_up; exit ;;
esac
stop() {
  for p in slurmd slurmctld munged; do
    [ -f "$dir/$p.pid" ] && kill "$(cat "$dir/$p.pid")" 2>/dev/null || true
  done
  sleep 0.5
  for p in slurmd slurmctld munged; do
    [ -f "$dir/$p.pid" ] && kill -9 "$(cat "$dir/$p.pid")" 2>/dev/null || true
    rm -f "$dir/$p.pid"
  done
}
if [ "$cmd" = stop ]; then stop; exit 0; fi
[ "$(id -u)" = 0 ] || { echo "slurm_cluster.sh: needs root (SlurmUser=root)" >&2; exit 2; }
munge_up() { [ -S "$dir/munge/munge.socket" ]; }
write_conf() {  # mem cpus ctld_port slurmd_port
  cat > "$dir/slurm.conf" <<CONF
ClusterName=settler-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid.slurm
SlurmdPidFile=$dir/slurmd.pid.slurm
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=$3
SlurmdPort=$4
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
ReturnToService=2
MinJobAge=30
# A dead node is noticed within ~20-30 s (the controller pings at a fraction of this).
SlurmdTimeout=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$2 RealMemory=$1 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}
start_cluster() {
  stop
  rm -rf "$dir"
  mkdir -p "$dir"/{munge,state,spool,log}
  chmod 0755 "$dir/munge"
  mkdir -p "$dir/key" && chmod 0700 "$dir/key"
  dd if=/dev/urandom of="$dir/key/munge.key" bs=1024 count=1 status=none
  chmod 0400 "$dir/key/munge.key"
  munged -F --key-file="$dir/key/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/seed" -f > "$dir/log/munged.out" 2>&1 &
  echo $! > "$dir/munged.pid"
  # The daemons authenticate through munge from their first message: it must answer first.
  wait_for munge_up || return 1
  local mem cpus ctld_port slurmd_port
  mem=$(awk '/MemTotal/ {printf "%d", $2 / 1024 * 0.9}' /proc/meminfo)
  cpus=$(nproc)
  ctld_port=$(free_port 20000 26000) || return 1
  slurmd_port=$(free_port 26001 32000) || return 1
  write_conf "$mem" "$cpus" "$ctld_port" "$slurmd_port"
  start_slurmctld
  start_slurmd
  wait_for node_up
}
# One more try on fresh ports and a fresh directory: a port can be taken between the check and
# the daemon's bind.
if ! start_cluster; then
  echo "slurm_cluster.sh start: trying once more" >&2
  start_cluster || { stop; exit 1; }
fi
echo "export SLURM_CONF=$dir/slurm.conf"
