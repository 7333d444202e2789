#!/usr/bin/env bash
# A throw-away single-node Slurm cluster on localhost, for tests (needs root and Debian's
# slurmctld, slurmd, slurm-client and munge packages; see tests/slurm/ci.sh).
#
#   tests/slurm/cluster.sh start [DIR]   # start munged, slurmctld, slurmd; wait until idle
#   tests/slurm/cluster.sh stop  [DIR]   # cancel the jobs, stop the daemons by their PIDs
#   tests/slurm/cluster.sh status [DIR]  # exit 0 if all three daemons are running
#
# Everything lives under DIR (default $PEEL_SLURM_DIR, else /tmp/peel-slurm): slurm.conf,
# a private munge key and socket, state, spool, logs and pid files; nothing under /etc,
# /run or /var is touched, and a system munged or Slurm, if any, is left alone (only the
# ports, 6817 and 6818 unless PEEL_SLURM_PORT is set, must be free). Every Slurm command
# needs SLURM_CONF=DIR/slurm.conf: `source DIR/env.sh` sets it.
#
# start is idempotent: on a running cluster it only says so; on a half-started one it
# refuses (run stop first). stop is idempotent too, and kills only the PIDs in DIR's pid
# files (never by name).
set -euo pipefail

cmd=${1:-}
DIR=${2:-${PEEL_SLURM_DIR:-/tmp/peel-slurm}}
PORT=${PEEL_SLURM_PORT:-6817}
case "$DIR" in /*) ;; *) DIR="$PWD/$DIR" ;; esac

CONF="$DIR/slurm.conf"
SOCKET="$DIR/munge/munge.socket.2"
PIDS=("$DIR/slurmd.pid" "$DIR/slurmctld.pid" "$DIR/munge/munged.pid")
export SLURM_CONF="$CONF"

log() { echo "cluster.sh: $*" >&2; }
die() { log "$*"; exit 1; }

pid_of() { [[ -s "$1" ]] && cat "$1" || true; }
alive() { local p; p=$(pid_of "$1"); [[ -n "$p" ]] && kill -0 "$p" 2>/dev/null; }

running_count() {
    local n=0 f
    for f in "${PIDS[@]}"; do
        if alive "$f"; then n=$((n + 1)); fi
    done
    echo "$n"
}

# Waits until `$@` succeeds, polling every 0.1 s, at most $1 seconds.
wait_for() {
    local limit=$1; shift
    local deadline=$((SECONDS + limit))
    until "$@" >/dev/null 2>&1; do
        ((SECONDS < deadline)) || return 1
        sleep 0.1
    done
}

node_idle() { [[ "$(sinfo -h -n localhost -o %t 2>/dev/null)" == idle ]]; }

start() {
    [[ $(id -u) -eq 0 ]] || die "start needs root (slurmd runs jobs as their users)"
    for b in munged munge unmunge slurmctld slurmd sinfo sbatch squeue; do
        command -v "$b" >/dev/null || die "$b not found: install slurmctld slurmd slurm-client munge"
    done
    local n
    n=$(running_count)
    if ((n == 3)); then
        log "already running in $DIR (SLURM_CONF=$CONF)"
        return 0
    elif ((n > 0)); then
        die "partly running in $DIR ($n of 3 daemons): run '$0 stop $DIR' first"
    fi
    mkdir -p "$DIR"/{munge/key,state,spool}
    # munged (user munge) must reach its socket: every directory on the way is 0755.
    chmod 0755 "$DIR" "$DIR/munge"
    chmod 0700 "$DIR/munge/key"
    chown munge:munge "$DIR/munge" "$DIR/munge/key"
    if [[ ! -s "$DIR/munge/key/munge.key" ]]; then
        head -c 1024 /dev/urandom >"$DIR/munge/key/munge.key"
        chown munge:munge "$DIR/munge/key/munge.key"
        chmod 0400 "$DIR/munge/key/munge.key"
    fi
    cat >"$CONF" <<EOF
# Written by tests/slurm/cluster.sh: a single-node test cluster under $DIR.
ClusterName=peeltest
SlurmctldHost=localhost
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$SOCKET
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
MailProg=/bin/true
SchedulerParameters=batch_sched_delay=0
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=localhost CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
    echo "export SLURM_CONF=$CONF" >"$DIR/env.sh"

    runuser -u munge -- munged --socket="$SOCKET" --key-file="$DIR/munge/key/munge.key" \
        --pid-file="$DIR/munge/munged.pid" --log-file="$DIR/munge/munged.log" \
        --seed-file="$DIR/munge/munged.seed" ||
        die "munged did not start: $(tail -n 3 "$DIR/munge/munged.log" 2>/dev/null)"
    wait_for 10 alive "$DIR/munge/munged.pid" || die "munged wrote no pid file"
    munge -n -S "$SOCKET" | unmunge -S "$SOCKET" >/dev/null ||
        die "munge credentials do not round-trip"

    slurmctld || die "slurmctld did not start: $(tail -n 5 "$DIR/slurmctld.log" 2>/dev/null)"
    wait_for 20 alive "$DIR/slurmctld.pid" || die "slurmctld wrote no pid file"
    slurmd -N localhost || die "slurmd did not start: $(tail -n 5 "$DIR/slurmd.log" 2>/dev/null)"
    wait_for 20 alive "$DIR/slurmd.pid" || die "slurmd wrote no pid file"
    if ! wait_for 30 node_idle; then
        log "node not idle: $(sinfo -h -n localhost -o '%t %E' 2>&1)"
        tail -n 5 "$DIR/slurmctld.log" "$DIR/slurmd.log" >&2 || true
        die "cluster did not come up"
    fi
    log "running in $DIR: munged $(pid_of "$DIR/munge/munged.pid"), slurmctld $(pid_of "$DIR/slurmctld.pid"), slurmd $(pid_of "$DIR/slurmd.pid"); SLURM_CONF=$CONF"
}

# Sends TERM to the PIDs in the pid files "$@" at once (each daemon takes about 2 s to
# notice), waits for them to go, KILLs what is left after 10 s, and removes the pid files.
stop_pids() {
    local f p left=()
    for f in "$@"; do
        p=$(pid_of "$f")
        if [[ -n "$p" ]] && kill -0 "$p" 2>/dev/null; then
            kill -TERM "$p" 2>/dev/null || true
            left+=("$p")
        fi
    done
    local deadline=$((SECONDS + 10)) killed=0
    while ((${#left[@]} > 0)); do
        local still=()
        for p in "${left[@]}"; do
            if kill -0 "$p" 2>/dev/null; then still+=("$p"); fi
        done
        left=("${still[@]+"${still[@]}"}")
        ((${#left[@]} > 0)) || break
        if ((SECONDS >= deadline)); then
            ((killed == 0)) || die "PIDs ${left[*]} do not die"
            log "PIDs ${left[*]} ignored TERM: KILL"
            kill -KILL "${left[@]}" 2>/dev/null || true
            killed=1
            deadline=$((SECONDS + 5))
        fi
        sleep 0.05
    done
    rm -f "$@"
}

stop() {
    if alive "$DIR/slurmctld.pid" && [[ -f "$CONF" ]]; then
        # Jobs first, so that no slurmstepd outlives the daemons.
        local jobs
        jobs=$(squeue -h -o %A 2>/dev/null | sort -u | tr '\n' ' ')
        if [[ -n "${jobs// /}" ]]; then
            log "cancelling jobs $jobs"
            # shellcheck disable=SC2086
            scancel $jobs 2>/dev/null || true
            wait_for 15 bash -c '[[ -z "$(squeue -h -o %A 2>/dev/null)" ]]' ||
                log "jobs still listed after 15 s"
        fi
    fi
    stop_pids "${PIDS[@]}"
    log "stopped (state and logs kept in $DIR)"
}

case "$cmd" in
    start) start ;;
    stop) stop ;;
    status) [[ $(running_count) -eq 3 ]] ;;
    *) echo "usage: $0 start|stop|status [DIR]" >&2; exit 2 ;;
esac
