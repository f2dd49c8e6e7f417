#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the Slurm test and for trying `huddle experiment
# --slurm --submit` by hand: munged, slurmctld and slurmd, each started by this script from its
# own configuration in a scratch folder, and stopped by it again. Nothing outside that folder is
# written or read (no /etc/slurm, no /run/munge, no systemd).
#
# Usage: scripts/slurm-cluster.sh start|env|stop [--record FILE]
#   start  makes the folder (mktemp under /tmp), starts the daemons, waits until the node is idle
#          and prints the lines to `eval` that make Slurm's commands use this cluster:
#            eval "$(scripts/slurm-cluster.sh start)"; sbatch …; scripts/slurm-cluster.sh stop
#   env    prints those lines again, for a running cluster
#   stop   cancels the cluster's jobs, stops exactly the daemons start started (by their pids,
#          checked against their start times) and removes the folder
# The cluster is the one in $HUDDLE_SLURM_CLUSTER (what start's lines export) or, with
# `--record FILE`, the one whose folder FILE names: start writes it there (stopping first a
# cluster an earlier start left in FILE), env and stop read it. CTest's fixture uses that.
# Needs root (slurmd starts jobs as their users), and scripts/install-deps.sh --slurm.
# HUDDLE_SLURM_CPUS (default 8) is how many CPUs the node offers, whatever the machine has, so
# that a small array starts in one wave.
set -euo pipefail

usage() {
  echo "usage: scripts/slurm-cluster.sh start|env|stop [--record FILE]" >&2
  exit 2
}
die() {
  echo "slurm-cluster.sh: $*" >&2
  exit 1
}

[ $# -ge 1 ] || usage
action=$1
shift
record=""
while [ $# -gt 0 ]; do
  case "$1" in
    --record)
      [ $# -ge 2 ] || usage
      record=$2
      shift 2
      ;;
    *) usage ;;
  esac
done
case "$action" in start | env | stop) ;; *) usage ;; esac

# --- Processes: a daemon is ours while /proc/PID/stat shows the start time recorded for it.

# Field 22 of /proc/PID/stat (start time, in clock ticks since boot); the name in field 2 may hold
# spaces and parentheses, so the fields are counted after its last `)`.
start_time_of() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 1
  stat=${stat##*) }
  set -- $stat
  echo "${20}"
}
# Running and the process recorded; a zombie is dead (PID 1 may reap it late).
is_ours() {
  local pid=$1 started=$2 stat state
  [ "$(start_time_of "$pid" 2>/dev/null)" = "$started" ] || return 1
  stat=$(cat "/proc/$pid/stat" 2>/dev/null) || return 1
  stat=${stat##*) }
  state=${stat%% *}
  [ "$state" != Z ] && [ "$state" != X ]
}
# Stops one recorded daemon: TERM, up to 10 s, then KILL.
stop_daemon() {
  local name=$1 pid=$2 started=$3 i
  is_ours "$pid" "$started" || return 0
  kill -TERM "$pid" 2>/dev/null || true
  for i in $(seq 100); do
    is_ours "$pid" "$started" || return 0
    sleep 0.1
  done
  echo "slurm-cluster.sh: $name ($pid) ignored TERM for 10 s; killing it" >&2
  kill -KILL "$pid" 2>/dev/null || true
}

# --- The cluster's folder and what it records.

cluster_dir() {
  local dir=${HUDDLE_SLURM_CLUSTER:-}
  if [ -n "$record" ]; then
    [ -f "$record" ] ||
      die "no cluster recorded in $record (start one with: start --record $record)"
    dir=$(cat "$record")
  fi
  [ -n "$dir" ] ||
    die "which cluster? set HUDDLE_SLURM_CLUSTER (start prints it) or pass --record FILE"
  is_cluster_dir "$dir" || die "$dir is not a cluster this script started"
  echo "$dir"
}

# What start makes, and so the only folders stop removes.
is_cluster_dir() {
  case "$1" in /tmp/huddle-slurm.*) [ -f "$1/pids" ] ;; *) return 1 ;; esac
}

print_env() {
  printf 'export HUDDLE_SLURM_CLUSTER=%q\n' "$1"
  printf 'export SLURM_CONF=%q\n' "$1/etc/slurm.conf"
}

# Cancels the jobs, waits (bounded) until none is left, stops the daemons newest first.
stop_cluster() {
  local dir=$1 name pid started i
  if [ -f "$dir/etc/slurm.conf" ] && [ -s "$dir/pids" ]; then
    # The cluster's own jobs only: these commands talk to its slurmctld alone.
    export SLURM_CONF="$dir/etc/slurm.conf"
    if timeout 10 squeue -h -o %A >"$dir/jobs" 2>/dev/null && [ -s "$dir/jobs" ]; then
      timeout 10 scancel $(sort -u "$dir/jobs") 2>/dev/null || true
      # A job killed with its slurmd gone would leave its slurmstepd and processes behind.
      for i in $(seq 100); do
        [ -n "$(timeout 5 squeue -h -o %A 2>/dev/null)" ] || break
        sleep 0.1
      done
    fi
  fi
  if [ -f "$dir/pids" ]; then
    tac "$dir/pids" | while read -r name pid started; do
      stop_daemon "$name" "$pid" "$started"
    done
  fi
  rm -rf "$dir"
}

# --- Starting.

# Whether anything on this machine uses TCP port $1 (any state, IPv4 or IPv6).
port_in_use() {
  local hex
  hex=$(printf '%04X' "$1")
  awk -v port="$hex" 'NR > 1 { split($2, local, ":"); if (local[2] == port) found = 1 }
                      END { exit !found }' /proc/net/tcp /proc/net/tcp6 2>/dev/null
}

# Starts "$@" as daemon $name in the background, its pid and start time appended to the record.
# Its output goes to a file: a daemon holding the caller's stdout would keep CTest waiting.
spawn() {
  local name=$1 pid started
  shift
  setsid "$@" </dev/null >"$dir/log/$name.out" 2>&1 &
  pid=$!
  started=$(start_time_of "$pid") ||
    fail_start "$name exited at once: $(tail -n 5 "$dir/log/$name.out")"
  echo "$name $pid $started" >>"$dir/pids"
}

# A start that failed: what the daemons said, then everything stopped.
fail_start() {
  echo "slurm-cluster.sh: $*" >&2
  local log
  for log in "$dir"/log/*; do
    [ -s "$log" ] && { echo "--- $(basename "$log"), last lines:" >&2; tail -n 15 "$log" >&2; }
  done
  stop_cluster "$dir"
  [ -z "$record" ] || rm -f "$record"
  exit 1
}

# Waits up to $2 tenths of a second for the command after them to succeed; fails the start,
# saying what did not happen ($1), when it does not or when a daemon stops meanwhile.
wait_until() {
  local what=$1 tenths=$2 i dead
  shift 2
  for i in $(seq "$tenths"); do
    "$@" >/dev/null 2>&1 && return 0
    dead=$(daemons_alive) || fail_start "$dead stopped (waiting until $what)"
    sleep 0.1
  done
  fail_start "not $what within $((tenths / 10)) s"
}

node_idle() {
  [ "$(timeout 5 sinfo -h -n "$node" -o %T 2>/dev/null)" = idle ]
}

daemons_alive() {
  local name pid started
  while read -r name pid started; do
    is_ours "$pid" "$started" || { echo "$name"; return 1; }
  done <"$dir/pids"
}

start_cluster() {
  [ "$(id -u)" = 0 ] ||
    die "needs root (slurmd runs each job as its user; uid $(id -u) cannot): run it as root"
  local tool
  for tool in munged mungekey munge slurmctld slurmd sbatch squeue sinfo scancel; do
    command -v "$tool" >/dev/null ||
      die "$tool is not installed: run scripts/install-deps.sh --slurm"
  done
  if [ -n "$record" ] && [ -f "$record" ]; then
    local old
    old=$(cat "$record")
    if is_cluster_dir "$old"; then
      echo "slurm-cluster.sh: stopping the cluster an earlier start left in $old" >&2
      stop_cluster "$old"
    fi
    rm -f "$record"
  fi

  # A short path in the system's temp folder, whatever TMPDIR says: Unix socket paths (munge's,
  # slurmd's per-step ones) hold at most 108 bytes. 0755: munged refuses a socket folder that not
  # everyone may enter.
  dir=$(mktemp -d /tmp/huddle-slurm.XXXXXX)
  chmod 0755 "$dir"
  # Recorded at once, so that a start killed half-way (CTest's timeout) can still be stopped.
  [ -z "$record" ] || echo "$dir" >"$record"
  mkdir -p "$dir/etc" "$dir/log" "$dir/state" "$dir/spool" "$dir/munge"
  chmod 0711 "$dir/munge"
  : >"$dir/pids"
  # slurmd runs each batch script from its spool folder.
  printf '#!/bin/sh\nexit 0\n' >"$dir/spool/exec-check"
  chmod 0755 "$dir/spool/exec-check"
  "$dir/spool/exec-check" 2>/dev/null ||
    fail_start "/tmp does not allow running programs (mounted noexec?); slurmd needs that"

  # A free pair of ports: a stale slurmctld on the usual ones would answer our clients instead.
  local ctld_port=6817 slurmd_port
  while port_in_use "$ctld_port" || port_in_use $((ctld_port + 1)); do
    ctld_port=$((ctld_port + 2))
    [ "$ctld_port" -lt 6917 ] || fail_start "no free pair of TCP ports between 6817 and 6918"
  done
  slurmd_port=$((ctld_port + 1))

  node=$(hostname -s)
  local memory
  memory=$(slurmd -C 2>/dev/null | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p') || memory=""
  cat >"$dir/etc/slurm.conf" <<EOF
# Written by scripts/slurm-cluster.sh: one node, everything in $dir.
ClusterName=huddle
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
# No cgroups, no accounting: neither exists without systemd, and a test needs neither.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
# Schedule each wave at once, and let sbatch --wait poll at 2 s (MinJobAge: 0 is refused).
SchedulerParameters=batch_sched_delay=0
MinJobAge=5
MailProg=/bin/true
ReturnToService=2
# The node may offer more CPUs than the machine has.
SlurmdParameters=config_overrides
NodeName=$node NodeAddr=127.0.0.1 CPUs=${HUDDLE_SLURM_CPUS:-8} RealMemory=${memory:-1000}
PartitionName=huddle Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  # slurmd 22.05 always loads a cgroup plugin; autodetection kills it on a cgroup2-only or
  # missing /sys/fs/cgroup. v1 is loaded and never used (TaskPlugin and Proctrack above).
  echo "CgroupPlugin=cgroup/v1" >"$dir/etc/cgroup.conf"
  export SLURM_CONF="$dir/etc/slurm.conf"

  mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null 2>&1 ||
    fail_start "mungekey could not create a key"
  chmod 0400 "$dir/munge/munge.key"
  spawn munged munged --foreground --socket="$dir/munge/munge.socket" \
    --key-file="$dir/munge/munge.key" --pid-file="$dir/munge/munged.pid" \
    --log-file="$dir/log/munged.log" --seed-file="$dir/munge/munged.seed"
  wait_until "munged answers on $dir/munge/munge.socket" 100 \
    munge -n --socket="$dir/munge/munge.socket"

  spawn slurmctld slurmctld -D -f "$SLURM_CONF"
  wait_until "slurmctld answers on port $ctld_port" 100 timeout 5 scontrol ping
  spawn slurmd slurmd -D -f "$SLURM_CONF"
  wait_until "node $node is idle" 300 node_idle

  print_env "$dir"
}

# The folder is assigned before use: a `die` inside "$(cluster_dir)" given straight to a command
# would only end the substitution's subshell and leave an empty folder name.
case "$action" in
  start) start_cluster ;;
  env)
    dir=$(cluster_dir)
    print_env "$dir"
    ;;
  stop)
    # Idempotent: CTest's cleanup runs this after a start that failed, too.
    if [ -n "$record" ] && [ ! -f "$record" ]; then
      echo "slurm-cluster.sh: no cluster recorded in $record: nothing to stop"
      exit 0
    fi
    dir=$(cluster_dir)
    stop_cluster "$dir"
    [ -z "$record" ] || rm -f "$record"
    ;;
esac
