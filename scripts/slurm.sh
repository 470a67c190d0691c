#!/usr/bin/env bash
# A real single-node Slurm (slurmctld + slurmd on localhost, munge auth) for the cluster tests:
#   bash scripts/slurm.sh start|stop|status
# State, logs and slurm.conf live in $MAXINFO_SLURM_DIR (default /tmp/maxinfo-slurm), never /etc;
# clients find the cluster through SLURM_CONF=$MAXINFO_SLURM_DIR/slurm.conf. Run as root.
set -uo pipefail

dir="${MAXINFO_SLURM_DIR:-/tmp/maxinfo-slurm}"
conf="$dir/slurm.conf"
ctld_pid="$dir/slurmctld.pid" slurmd_pid="$dir/slurmd.pid"
munged_pid=/run/munge/munged.pid
munged_ours="$dir/munged.started" # holds munged's pid when this script started it
export SLURM_CONF="$conf"

say() { echo "slurm.sh: $*"; }
die() { echo "slurm.sh: error: $*" >&2; exit 1; }
# pid_of FILE [PROGRAM]: the live process FILE names, when it runs PROGRAM (default: any), so that
# a stale pid file whose pid was reused is never taken for a daemon (exit 1 when none).
pid_of() {
  local pid
  [ -s "$1" ] || return 1
  read -r pid < "$1" || return 1
  [[ "$pid" =~ ^[0-9]+$ ]] && kill -0 "$pid" 2>/dev/null || return 1
  [ -z "${2:-}" ] || [ "$(readlink -f "/proc/$pid/exe")" = "$(readlink -f "$2")" ] || return 1
  echo "$pid"
}
ctld_running() { pid_of "$ctld_pid" /usr/sbin/slurmctld; }
slurmd_running() { pid_of "$slurmd_pid" /usr/sbin/slurmd; }
# stop_pid NAME PID: SIGTERM, up to 10 s for it to exit, then SIGKILL.
stop_pid() {
  local name="$1" pid="$2" i
  kill -TERM "$pid" 2>/dev/null || return 0
  for ((i = 0; i < 100; i++)); do
    kill -0 "$pid" 2>/dev/null || { say "$name ($pid) stopped"; return 0; }
    sleep 0.1
  done
  say "$name ($pid) ignored SIGTERM for 10 s: SIGKILL"
  kill -KILL "$pid" 2>/dev/null
  for ((i = 0; i < 50; i++)); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  say "warning: $name ($pid) still alive"
}
logs() {
  local f
  for f in "$dir/log/slurmctld.log" "$dir/log/slurmd.log" "$dir/log/munged.log"; do
    [ -s "$f" ] && { echo "---- last lines of $f"; tail -n 25 "$f"; } >&2
  done
}

start_munge() {
  local pid i
  [ -x /usr/sbin/munged ] || die "munged missing (bash scripts/setup.sh)"
  if pid=$(pid_of "$munged_pid" /usr/sbin/munged); then
    say "munged already running ($pid): reusing it"
  else
    mkdir -p /run/munge
    # --force: munged warns that /var/log/munge is not owned by root; harmless.
    /usr/sbin/munged --force < /dev/null >> "$dir/log/munged.log" 2>&1 ||
      { logs; die "munged failed to start"; }
    for ((i = 0; i < 50; i++)); do
      pid=$(pid_of "$munged_pid" /usr/sbin/munged) && break
      sleep 0.1
    done
    [ -n "${pid:-}" ] || { logs; die "munged wrote no pid file"; }
    echo "$pid" > "$munged_ours"
    say "munged started ($pid)"
  fi
  munge -n | unmunge | grep -q 'STATUS: *Success' || die "munge -n | unmunge does not succeed"
}

write_conf() {
  local cpus mem
  cpus=$(nproc)
  # A bit under MemTotal (MB): slurmd drains a node whose RealMemory exceeds what it finds.
  mem=$(awk '/^MemTotal:/ { m = int($2 / 1024 * 0.95); print (m > 1 ? m : 1) }' /proc/meminfo)
  cat > "$conf" << EOF
# Written by scripts/slurm.sh: a single-node cluster for the cluster tests.
ClusterName=local
SlurmctldHost=localhost(127.0.0.1)
AuthType=auth/munge
# proctrack/cgroup and task/cgroup fail in containers.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$ctld_pid
SlurmdPidFile=$slurmd_pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmUser=root
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
# Finished jobs stay visible to scontrol for 10 minutes; scancel and time-limit kills take 5 s;
# a submitted job starts within about 1 s (batch_sched_delay defaults to 3 s).
MinJobAge=600
KillWait=5
# A requeued task may start again once its old credential has expired (default 120 s; starting
# it sooner fails with "Job credential revoked"): 10 s keeps the requeue test short.
AuthInfo=cred_expire=10
SchedulerParameters=batch_sched_delay=0
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

cmd_start() {
  local pid state t0=$SECONDS
  if ctld_running > /dev/null && slurmd_running > /dev/null && [ -s "$conf" ]; then
    say "already running (slurmctld $(ctld_running), slurmd $(slurmd_running))"
  else
    # A half-running or crashed cluster: clear it out and start afresh.
    if ctld_running > /dev/null || slurmd_running > /dev/null; then cmd_stop; fi
    if [ ! -x /usr/sbin/slurmctld ] || [ ! -x /usr/sbin/slurmd ]; then
      die "slurmctld or slurmd missing (bash scripts/setup.sh)"
    fi
    mkdir -p "$dir/state" "$dir/spool" "$dir/log" || die "cannot create $dir"
    rm -rf "${dir:?}/state/"* "${dir:?}/spool/"*
    rm -f "$dir/log/slurmctld.log" "$dir/log/slurmd.log" "$dir/log/munged.log"
    start_munge
    write_conf
    /usr/sbin/slurmctld -f "$conf" < /dev/null >> "$dir/log/slurmctld.log" 2>&1 ||
      { logs; die "slurmctld failed to start"; }
    /usr/sbin/slurmd -f "$conf" < /dev/null >> "$dir/log/slurmd.log" 2>&1 ||
      { logs; die "slurmd failed to start"; }
  fi
  while :; do
    state=$(sinfo -h -o %T 2> /dev/null | head -n 1)
    [ "$state" = idle ] || [ $((SECONDS - t0)) -ge 30 ] && break
    sleep 0.2
  done
  if [ "$state" != idle ]; then
    logs
    die "node not idle after 30 s (sinfo: '${state:-no answer}')"
  fi
  say "up in $((SECONDS - t0)) s (node idle); for clients:"
  echo "export SLURM_CONF=$conf"
}

cmd_stop() {
  local pid i ids=()
  if ctld_running > /dev/null; then
    # Cancel every job first: a job's slurmstepd outlives slurmd.
    mapfile -t ids < <(squeue -h -o %A 2> /dev/null)
    if [ ${#ids[@]} -gt 0 ]; then
      say "cancelling jobs ${ids[*]}"
      scancel "${ids[@]}" 2> /dev/null
      # squeue lists unfinished jobs (COMPLETING included). KillWait=5: all end within about
      # 6 s; stop waiting after 15.
      for ((i = SECONDS + 15; SECONDS < i; )); do
        [ -n "$(squeue -h -o %i 2> /dev/null)" ] || break
        sleep 0.2
      done
    fi
  fi
  if pid=$(slurmd_running); then stop_pid slurmd "$pid"; fi
  if pid=$(ctld_running); then stop_pid slurmctld "$pid"; fi
  if [ -s "$munged_ours" ]; then
    if pid=$(pid_of "$munged_ours" /usr/sbin/munged); then stop_pid munged "$pid"; fi
    rm -f "$munged_ours"
  fi
  rm -f "$ctld_pid" "$slurmd_pid"
  [ -d "$dir" ] && rm -rf "${dir:?}/state/"* "${dir:?}/spool/"*
  say "stopped (logs kept in $dir/log)"
}

cmd_status() {
  local name file pid rc=0
  for name in slurmctld slurmd munged; do
    case $name in
      slurmctld) file="$ctld_pid" ;; slurmd) file="$slurmd_pid" ;; munged) file="$munged_pid" ;;
    esac
    if pid=$(pid_of "$file" "/usr/sbin/$name"); then
      echo "$name: running ($pid)"
    else
      echo "$name: not running"
      rc=1
    fi
  done
  [ $rc -eq 0 ] || return 1
  echo "SLURM_CONF=$conf"
  sinfo
}

case "${1:-}" in
  start) cmd_start ;;
  stop) cmd_stop ;;
  status) cmd_status ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
