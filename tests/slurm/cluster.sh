# shellcheck shell=bash
# A real one-node Slurm cluster on this machine, entirely inside one private
# folder: its own munge key and munged, slurmctld and slurmd on 127.0.0.1 with
# free ports chosen at start, no cgroup plugins, no systemd, no /etc/slurm.
# Works as root (CI) or as an ordinary user (the daemons then run as that user,
# and so do the jobs). Debian 12 packages: slurm-wlm, munge.
#
# Sourced, not run:
#
#   . tests/slurm/cluster.sh
#   trap slurm_stop EXIT
#   slurm_start "$(mktemp -d)" || exit 1   # exports SLURM_CONF
#   sbatch --wrap 'hostname'
#
# slurm_start DIR   writes DIR/{munge,etc,spool,state,log,run}, starts munged,
#                   slurmctld and slurmd, and waits (SLURM_START_TIMEOUT, 60 s)
#                   until `sinfo` shows the node idle. On failure it prints the
#                   three daemons' logs, stops whatever it started, and returns
#                   non-zero. DIR must exist and be empty (or not exist).
# slurm_stop        cancels every job, stops slurmd, slurmctld and munged by
#                   their pid files and waits until each has exited (SIGKILL
#                   after 15 s). Idempotent; safe from a trap EXIT, also when
#                   slurm_start never ran or failed halfway.
# slurm_logs        prints the daemons' logs (to stderr).
#
# A watchdog (started by slurm_start, stopped by slurm_stop) stops the
# cluster when the shell that sourced this file ($$) is gone without calling
# slurm_stop: killed by a signal no trap sees, such as ctest's SIGKILL at a
# TIMEOUT. The daemons never outlive their test.
#
# Globals it sets: SLURM_CLUSTER_DIR, SLURM_CONF (exported), SLURM_CTLD_PORT,
# SLURM_SLURMD_PORT, SLURM_MUNGE_SOCKET; it unsets every other SLURM_*,
# SBATCH_*, SALLOC_*, SRUN_*, SQUEUE_*, SINFO_*, SCONTROL_* and SCANCEL_*
# variable of the calling shell. Call it as `slurm_start DIR || ...` (its
# steps are checked one by one; set -e must not cut them short). Nothing
# outside DIR is touched, and a system Slurm or munged (or a second cluster of
# this kind) running beside it is not disturbed.

SLURM_CLUSTER_DIR=""
SLURM_START_TIMEOUT="${SLURM_START_TIMEOUT:-60}"
_SLURM_LIB="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)/$(basename "${BASH_SOURCE[0]}")"

_slurm_say() { echo "slurm-cluster: $*" >&2; }

# Two free TCP ports on 127.0.0.1, chosen by the kernel (bind to port 0) and
# released again; the daemons bind them a moment later.
_slurm_free_ports() {
  python3 - <<'EOF'
import socket
socks = []
for _ in range(2):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.bind(("127.0.0.1", 0))
    socks.append(s)
print(" ".join(str(s.getsockname()[1]) for s in socks))
for s in socks:
    s.close()
EOF
}

# _slurm_running PID: the process exists and is not a zombie. The daemons
# are reparented to PID 1 once they detach, and a zombie waits there until
# PID 1 reaps it, which some container inits do late or never.
_slurm_running() {
  local stat
  kill -0 "$1" 2>/dev/null || return 1
  stat="$(cat "/proc/$1/stat" 2>/dev/null)" || return 1
  stat="${stat##*) }"
  [ "${stat%% *}" != Z ]
}

# _slurm_pid_alive PIDFILE: true when the file names a running process.
_slurm_pid_alive() {
  local pid
  [ -s "$1" ] || return 1
  pid="$(cat "$1" 2>/dev/null)" || return 1
  [[ "$pid" =~ ^[0-9]+$ ]] || return 1
  _slurm_running "$pid"
}

# _slurm_wait_pidfile FILE SECONDS [LOG]: waits until FILE names a live
# process; gives up early when LOG says the daemon could not bind its port or
# hit a fatal error.
_slurm_wait_pidfile() {
  local deadline=$((SECONDS + $2))
  while [ $SECONDS -lt $deadline ]; do
    _slurm_pid_alive "$1" && return 0
    if [ -n "${3:-}" ] && grep -qs -e "Address already in use" -e "fatal:" "$3"; then
      return 1
    fi
    sleep 0.2
  done
  return 1
}

# _slurm_kill PIDFILE NAME [SIGNAL]: SIGNAL (TERM), wait up to 15 s, then
# SIGKILL; waits for the process to be gone (it is not our child, so poll
# kill -0).
_slurm_kill() {
  local file="$1" name="$2" sig="${3:-TERM}" pid i
  [ -s "$file" ] || return 0
  pid="$(cat "$file" 2>/dev/null)"
  [[ "$pid" =~ ^[0-9]+$ ]] || return 0
  if _slurm_running "$pid"; then
    kill -"$sig" "$pid" 2>/dev/null
    for ((i = 0; i < 75; i++)); do
      _slurm_running "$pid" || break
      sleep 0.2
    done
    if _slurm_running "$pid"; then
      _slurm_say "$name (pid $pid) did not stop on SIGTERM within 15 s; SIGKILL"
      kill -KILL "$pid" 2>/dev/null
      for ((i = 0; i < 25; i++)); do
        _slurm_running "$pid" || break
        sleep 0.2
      done
    fi
  fi
  rm -f "$file"
}

# _slurm_port_clash DIR: a daemon of this start failed to bind its port.
_slurm_port_clash() {
  grep -qs "Address already in use" "$1/log/slurmctld.log" "$1/log/slurmd.log" \
    "$1/log/slurmctld.stderr" "$1/log/slurmd.stderr"
}

# _slurm_retry DIR ATTEMPT: stops slurmd and slurmctld of a failed attempt
# and clears their state, keeping the logs in log/attempt-N/.
_slurm_retry() {
  _slurm_say "attempt $2: a port was taken before the daemons bound it; again with new ports"
  # SIGKILL: on SIGTERM slurmd would first try to reach the controller's
  # port, which the other program holds (MessageTimeout, 10 s). No job ran.
  _slurm_kill "$1/run/slurmd.pid" slurmd KILL
  _slurm_kill "$1/run/slurmctld.pid" slurmctld KILL
  mkdir -p "$1/log/attempt-$2"
  mv "$1"/log/slurm* "$1/log/attempt-$2/" 2>/dev/null
  rm -rf "${1:?}"/state/* "${1:?}"/spool/*
}

slurm_logs() {
  local d="$SLURM_CLUSTER_DIR" f
  [ -n "$d" ] || return 0
  for f in "$d/log/munged.log" "$d/log/slurmctld.log" "$d/log/slurmd.log" \
           "$d/log/munged.stderr" "$d/log/slurmctld.stderr" "$d/log/slurmd.stderr"; do
    [ -e "$f" ] || continue
    echo "----- $f" >&2
    tail -n 200 "$f" >&2
  done
  if [ -n "${SLURM_CONF:-}" ] && [ -e "$SLURM_CONF" ]; then
    echo "----- $SLURM_CONF" >&2
    cat "$SLURM_CONF" >&2
  fi
  echo "----- end of cluster logs" >&2
}

# _slurm_watchdog OWNER DIR: runs detached; waits for process OWNER to end,
# then stops the cluster in DIR unless slurm_stop has (it removes the
# watchdog's pid file first).
_slurm_watchdog() {
  while _slurm_running "$1"; do sleep 1; done
  [ -e "$2/run/watchdog.pid" ] || return 0
  rm -f "$2/run/watchdog.pid"
  _slurm_say "process $1 ended without slurm_stop; stopping the cluster in $2"
  SLURM_CLUSTER_DIR="$2"
  export SLURM_CONF="$2/etc/slurm.conf"
  slurm_stop
}

slurm_stop() {
  local d="$SLURM_CLUSTER_DIR" i
  [ -n "$d" ] || return 0
  # The watchdog leads its own process group (setsid): end it and its sleep.
  if _slurm_pid_alive "$d/run/watchdog.pid"; then
    kill -KILL -- -"$(cat "$d/run/watchdog.pid")" 2>/dev/null
  fi
  _slurm_kill "$d/run/watchdog.pid" watchdog KILL
  if _slurm_pid_alive "$d/run/slurmctld.pid" &&
    [ -n "$(timeout 10 squeue --noheader --format=%i 2>/dev/null)" ]; then
    # Only this user can reach the private munged, so every job is ours.
    # Cancel, and wait while slurmd still runs to kill the steps (KillWait
    # is 2 s).
    timeout 10 scancel --quiet --user="$(id -un)" >/dev/null 2>&1 || true
    for ((i = 0; i < 75; i++)); do
      [ -z "$(timeout 5 squeue --noheader --format=%i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  _slurm_kill "$d/run/slurmd.pid" slurmd
  # slurmstepd processes outlive slurmd; each keeps a socket in the spool dir
  # while it runs. They were told to end above; wait for them.
  for ((i = 0; i < 75; i++)); do
    compgen -G "$d/spool/localhost_*" >/dev/null || break
    sleep 0.2
  done
  _slurm_kill "$d/run/slurmctld.pid" slurmctld
  _slurm_kill "$d/run/munged.pid" munged
  SLURM_CLUSTER_DIR=""
  return 0
}

slurm_start() {
  if [ $# -ne 1 ] || [ -z "$1" ]; then
    _slurm_say "usage: slurm_start DIR"
    return 2
  fi
  local bin
  for bin in munged munge unmunge slurmctld slurmd sinfo sbatch squeue scontrol scancel python3; do
    if ! command -v "$bin" >/dev/null 2>&1 && ! [ -x "/usr/sbin/$bin" ]; then
      _slurm_say "$bin not found: install Debian's slurm-wlm and munge (scripts/install-deps.sh)"
      return 1
    fi
  done
  if [ -n "$SLURM_CLUSTER_DIR" ]; then
    _slurm_say "a cluster is already running in $SLURM_CLUSTER_DIR; slurm_stop first"
    return 1
  fi
  mkdir -p "$1" || return 1
  local d
  d="$(cd "$1" && pwd -P)" || return 1
  if [ -n "$(ls -A "$d")" ]; then
    _slurm_say "$d is not empty"
    return 1
  fi
  # Unix sockets are limited to 107 bytes of path.
  if [ ${#d} -gt 60 ]; then
    _slurm_say "$d is too long a path for the daemons' unix sockets (over 60 characters); use a shorter TMPDIR"
    return 1
  fi
  SLURM_CLUSTER_DIR="$d"
  # The client commands read many SLURM_*/SBATCH_*... variables (a test run
  # from inside a Slurm job, or a user's SBATCH_PARTITION): none of them may
  # leak into this cluster. SLURM_CONF is set below.
  local v
  for v in $(compgen -e); do
    case "$v" in
      SLURM_* | SBATCH_* | SALLOC_* | SRUN_* | SQUEUE_* | SINFO_* | SCONTROL_* | SCANCEL_*) unset "$v" ;;
    esac
  done
  # Private to this user: the daemons refuse group- or world-writable folders
  # for keys and sockets, and only this user may get credentials from the
  # private munged (munged.log warns "Socket is inaccessible" for others:
  # intended).
  chmod 0700 "$d"
  mkdir -m 0700 "$d/munge" "$d/etc" "$d/spool" "$d/state" "$d/log" "$d/run" "$d/tmp"
  # The watchdog: detached (setsid, its own session, stdio on a file, not on
  # the caller's pipes), so that whatever kills the caller does not reach it.
  # shellcheck disable=SC2016 # $1.. are the inner shell's arguments
  (setsid bash -c '. "$1" && _slurm_watchdog "$2" "$3"' slurm-watchdog "$_SLURM_LIB" "$$" "$d" \
    </dev/null >>"$d/log/watchdog.log" 2>&1 &
    echo $! >"$d/run/watchdog.pid")

  local sbin=/usr/sbin
  local user uid group nprocs mem_mb rc
  user="$(id -un)"
  uid="$(id -u)"
  group="$(id -gn)"
  nprocs="$(nproc)"
  # RealMemory: what the machine has, less a margin, so slurmd never finds
  # less than the config claims (it would drain the node).
  mem_mb="$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)"
  [ "${mem_mb:-0}" -ge 256 ] || mem_mb=256

  # --- munge: a private key and daemon on a private socket.
  SLURM_MUNGE_SOCKET="$d/munge/munge.socket"
  dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none || {
    _slurm_say "could not write the munge key"
    slurm_stop
    return 1
  }
  chmod 0400 "$d/munge/munge.key"
  # --force: munged is strict about the permissions of every parent folder
  # of its key, socket and log (e.g. a TMPDIR under a group-writable home);
  # the files themselves are ours and private.
  "$sbin/munged" --force \
    --key-file="$d/munge/munge.key" \
    --socket="$SLURM_MUNGE_SOCKET" \
    --pid-file="$d/run/munged.pid" \
    --log-file="$d/log/munged.log" \
    --seed-file="$d/munge/munged.seed" \
    >"$d/log/munged.stderr" 2>&1
  rc=$?
  if [ $rc -ne 0 ] || ! _slurm_wait_pidfile "$d/run/munged.pid" 10; then
    _slurm_say "munged did not start (exit $rc)"
    slurm_logs
    slurm_stop
    return 1
  fi
  local deadline=$((SECONDS + 10))
  until munge --no-input --socket="$SLURM_MUNGE_SOCKET" 2>>"$d/log/munged.stderr" |
    unmunge --socket="$SLURM_MUNGE_SOCKET" >/dev/null 2>>"$d/log/munged.stderr"; do
    if [ $SECONDS -ge $deadline ]; then
      _slurm_say "munged runs but a credential does not round-trip through $SLURM_MUNGE_SOCKET"
      slurm_logs
      slurm_stop
      return 1
    fi
    sleep 0.2
  done

  # --- slurm.conf, slurmctld, slurmd. The ports were free a moment ago;
  # should another program take one first, a daemon fails to bind: try
  # again with new ports (three attempts).
  local attempt state=""
  for attempt in 1 2 3; do
    read -r SLURM_CTLD_PORT SLURM_SLURMD_PORT < <(_slurm_free_ports) || true
    if ! [[ "${SLURM_CTLD_PORT:-}" =~ ^[0-9]+$ && "${SLURM_SLURMD_PORT:-}" =~ ^[0-9]+$ ]]; then
      _slurm_say "could not choose two free ports"
      slurm_stop
      return 1
    fi
    : >"$d/etc/plugstack.conf"
    export SLURM_CONF="$d/etc/slurm.conf"
    cat >"$SLURM_CONF" <<EOF
# Written by tests/slurm/cluster.sh for a private one-node test cluster.
ClusterName=qplantest
SlurmctldHost=localhost
SlurmctldPort=$SLURM_CTLD_PORT
SlurmdPort=$SLURM_SLURMD_PORT
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$SLURM_MUNGE_SOCKET
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/run/slurmctld.pid
SlurmdPidFile=$d/run/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
TmpFS=$d/tmp
PlugStackConfig=$d/etc/plugstack.conf
MailProg=/bin/true
# No cgroups: linuxproc tracking, no task binding, no accounting.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
# Whole CPUs as the consumable, so several 1-CPU jobs share the node.
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
# The config, not the hardware probe, describes the node.
SlurmdParameters=config_overrides
ReturnToService=2
# Short timeouts: a test cluster, one node, no network.
SlurmctldTimeout=10
SlurmdTimeout=30
MessageTimeout=10
InactiveLimit=0
KillWait=2
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$nprocs RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF

    # --- slurmctld (fresh state: -c), slurmd (-N: the node is "localhost"
    # whatever this machine's hostname).
    "$sbin/slurmctld" -c >"$d/log/slurmctld.stderr" 2>&1
    rc=$?
    if [ $rc -ne 0 ] || ! _slurm_wait_pidfile "$d/run/slurmctld.pid" 15 "$d/log/slurmctld.log"; then
      if [ $attempt -lt 3 ] && _slurm_port_clash "$d"; then
        _slurm_retry "$d" $attempt
        continue
      fi
      _slurm_say "slurmctld did not start (exit $rc)"
      slurm_logs
      slurm_stop
      return 1
    fi
    "$sbin/slurmd" -N localhost >"$d/log/slurmd.stderr" 2>&1
    rc=$?
    if [ $rc -ne 0 ] || ! _slurm_wait_pidfile "$d/run/slurmd.pid" 15 "$d/log/slurmd.log"; then
      if [ $attempt -lt 3 ] && _slurm_port_clash "$d"; then
        _slurm_retry "$d" $attempt
        continue
      fi
      _slurm_say "slurmd did not start (exit $rc)"
      slurm_logs
      slurm_stop
      return 1
    fi

    deadline=$((SECONDS + SLURM_START_TIMEOUT))
    while :; do
      # Before asking: with a port taken by another program, sinfo would
      # wait for an answer from that program instead.
      if ! _slurm_pid_alive "$d/run/slurmctld.pid" || ! _slurm_pid_alive "$d/run/slurmd.pid" ||
        _slurm_port_clash "$d"; then
        if [ $attempt -lt 3 ] && _slurm_port_clash "$d"; then
          _slurm_retry "$d" $attempt
          continue 2
        fi
        _slurm_say "a daemon exited during start (node state '${state}')"
        slurm_logs
        slurm_stop
        return 1
      fi
      state="$(timeout 5 sinfo --noheader --nodes=localhost --format=%T 2>>"$d/log/sinfo.stderr" | head -n 1)"
      [ "$state" = idle ] && break
      if [ $SECONDS -ge $deadline ]; then
        _slurm_say "the node is not idle after ${SLURM_START_TIMEOUT} s (state '${state}')"
        cat "$d/log/sinfo.stderr" >&2 2>/dev/null
        timeout 10 scontrol show node localhost >&2 2>&1 || true
        slurm_logs
        slurm_stop
        return 1
      fi
      sleep 0.3
    done
    break
  done
  _slurm_say "up in $d (slurmctld port $SLURM_CTLD_PORT, slurmd port $SLURM_SLURMD_PORT, $nprocs CPUs, ${mem_mb} MB, user $user uid $uid group $group)"
  return 0
}
