#!/usr/bin/env bash
# Single-node Slurm cluster for CI: munged + slurmctld + slurmd on loopback,
# everything (config, key, sockets, state, spool, logs, pid files) under one
# state directory. Needs root (slurmd must run as root to start jobs) and
# Debian 12's packages (Slurm 22.05; the recommends are not needed):
#   apt-get install -y --no-install-recommends slurmctld slurmd munge slurm-client
#
# Usage:
#   cluster.sh start STATE_DIR    # render config, start daemons, wait for idle node
#   cluster.sh env   STATE_DIR    # print exports for clients: eval "$(cluster.sh env DIR)"
#   cluster.sh wait  STATE_DIR TIMEOUT_S JOBID...
#                                 # wait until the jobs have ended (or can never run)
#   cluster.sh state STATE_DIR JOBID...
#                                 # one line per job / array task: ID STATE REASON EXITCODE
#   cluster.sh status STATE_DIR   # sinfo + squeue, for debugging
#   cluster.sh logs  STATE_DIR    # tail of every daemon log
#   cluster.sh stop  STATE_DIR    # cancel jobs, stop daemons by their pid files
#
# Environment knobs (all optional):
#   SLURM_CI_CTLD_PORT (6817), SLURM_CI_SLURMD_PORT (6818),
#   SLURM_CI_START_TIMEOUT (60 s), SLURM_CI_STOP_TIMEOUT (30 s)
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
TEMPLATE="$HERE/slurm.conf.in"
PROG=cluster.sh
# The daemons live in /usr/sbin, which a non-login root shell may lack.
export PATH="$PATH:/usr/sbin:/sbin"

CTLD_PORT=${SLURM_CI_CTLD_PORT:-6817}
SLURMD_PORT=${SLURM_CI_SLURMD_PORT:-6818}
START_TIMEOUT=${SLURM_CI_START_TIMEOUT:-60}
STOP_TIMEOUT=${SLURM_CI_STOP_TIMEOUT:-30}

say() { echo "$PROG: $*" >&2; }

STATE=""

dump_logs() {
    [ -n "$STATE" ] && [ -d "$STATE/log" ] || return 0
    local f
    for f in "$STATE"/log/*; do
        [ -f "$f" ] || continue
        echo "----- tail -n 40 $f -----" >&2
        tail -n 40 "$f" >&2 || true
    done
    echo "----- end of logs -----" >&2
}

# Set by `start`: on failure, stop whatever it had started already.
STOP_ON_DIE=0

die() {
    echo "$PROG: ERROR: $*" >&2
    dump_logs
    if [ "$STOP_ON_DIE" = 1 ]; then
        STOP_ON_DIE=0
        say "stopping the daemons started so far"
        stop_daemons || true
    fi
    exit 1
}

now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

# Absolute path of the state directory (created when $2 = create).
set_state() {
    [ -n "${1:-}" ] || { echo "usage: $PROG $CMD STATE_DIR" >&2; exit 2; }
    if [ "${2:-}" = create ]; then mkdir -p "$1"; fi
    [ -d "$1" ] || { echo "$PROG: no such state directory: $1" >&2; exit 2; }
    STATE=$(cd "$1" && pwd)
    export SLURM_CONF="$STATE/slurm.conf"
}

node_name() { hostname -s; }

# Process id from a pid file, printed only if that process is alive and is
# the named program (guards against a stale file and a reused pid).
live_pid() {
    local file=$1 name=$2 pid comm
    [ -s "$file" ] || return 1
    pid=$(tr -dc 0-9 < "$file")
    [ -n "$pid" ] || return 1
    [ -d "/proc/$pid" ] || return 1
    comm=$(cat "/proc/$pid/comm" 2>/dev/null || true)
    [ "$comm" = "$name" ] || return 1
    echo "$pid"
}

# Something already listening on 127.0.0.1:PORT?
port_busy() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

need() {
    local c
    for c in "$@"; do
        command -v "$c" >/dev/null 2>&1 ||
            die "'$c' not found: apt-get install -y --no-install-recommends slurmctld slurmd munge slurm-client"
    done
}

real_memory_mb() {
    local mb
    # What slurmd itself detects; keep a margin so the node is never
    # invalidated for "Low RealMemory".
    mb=$(slurmd -C 2>/dev/null | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -n1)
    [ -n "$mb" ] || mb=$(awk '/^MemTotal:/ { print int($2 / 1024) }' /proc/meminfo)
    echo $(( mb * 9 / 10 ))
}

render_config() {
    local node=$1 cpus=$2 mem=$3 user=$4
    sed -e "s|@NODE@|$node|g" \
        -e "s|@CPUS@|$cpus|g" \
        -e "s|@REALMEM@|$mem|g" \
        -e "s|@STATE@|$STATE|g" \
        -e "s|@USER@|$user|g" \
        -e "s|@CTLD_PORT@|$CTLD_PORT|g" \
        -e "s|@SLURMD_PORT@|$SLURMD_PORT|g" \
        "$TEMPLATE" > "$STATE/slurm.conf"
    if grep -n '@[A-Z_]*@' "$STATE/slurm.conf" >&2; then
        die "unreplaced placeholder in $STATE/slurm.conf"
    fi
    # slurmd 22.05 loads a cgroup plugin at startup even with proctrack/pgid
    # + task/none (CgroupPlugin=disabled does not exist before 23.x, it makes
    # slurmd fail). Autodetect picks v1 or v2; IgnoreSystemd (v2 only, see
    # cgroup.conf(5)) keeps it from calling systemd over dbus, which is
    # absent here. Nothing is created under /sys/fs/cgroup by slurmd itself.
    cat > "$STATE/cgroup.conf" <<'EOF'
CgroupPlugin=autodetect
IgnoreSystemd=yes
EOF
}

start_munge() {
    local m="$STATE/munge"
    mkdir -p "$m"
    # 0755: munged wants the socket's directory searchable by everyone (so
    # non-root clients work too); the key itself stays 0600.
    chmod 0755 "$m"
    if [ ! -s "$m/munge.key" ]; then
        if command -v mungekey >/dev/null 2>&1; then
            mungekey --create --keyfile="$m/munge.key" >/dev/null
        else
            dd if=/dev/urandom of="$m/munge.key" bs=1024 count=1 status=none
        fi
    fi
    chmod 0600 "$m/munge.key"
    # munged forks only once it is ready, and reports startup errors by its
    # exit status; --force lets it run as root and under a sticky /tmp.
    munged --force \
        --socket="$m/munge.socket" \
        --key-file="$m/munge.key" \
        --pid-file="$STATE/run/munged.pid" \
        --log-file="$STATE/log/munged.log" \
        --seed-file="$m/munged.seed" \
        </dev/null >>"$STATE/log/munged.stderr" 2>&1 ||
        die "munged failed to start"
    munge -n -S "$m/munge.socket" | unmunge -S "$m/munge.socket" >/dev/null ||
        die "munge credential round trip failed on $m/munge.socket"
}

# Start a daemon (it forks itself and writes its own pid file), then wait
# until the pid file names a live process.
start_daemon() {
    local name=$1 pidfile=$2 deadline pid
    shift 2
    "$name" "$@" </dev/null >>"$STATE/log/$name.stderr" 2>&1 ||
        die "$name exited with status $? at startup"
    deadline=$((SECONDS + 15))
    until pid=$(live_pid "$pidfile" "$name"); do
        [ $SECONDS -lt $deadline ] || die "$name did not write a live pid to $pidfile"
        sleep 0.2
    done
}

cmd_start() {
    set_state "${1:-}" create
    local t0 node cpus mem user state reason deadline
    t0=$(now)
    need munged munge unmunge slurmctld slurmd sinfo scontrol squeue
    [ -f "$TEMPLATE" ] || die "missing $TEMPLATE"
    [ "$(id -u)" = 0 ] || die "must run as root (slurmd runs jobs as their submitting user)"

    if live_pid "$STATE/run/slurmctld.pid" slurmctld >/dev/null ||
        live_pid "$STATE/run/munged.pid" munged >/dev/null; then
        die "a cluster is already running in $STATE (run: $PROG stop $STATE)"
    fi
    for p in "$CTLD_PORT" "$SLURMD_PORT"; do
        port_busy "$p" && die "port 127.0.0.1:$p is in use (another slurmctld/slurmd?); set SLURM_CI_CTLD_PORT / SLURM_CI_SLURMD_PORT"
    done

    node=$(node_name)
    [ -n "$node" ] || die "hostname -s is empty"
    case "$STATE" in
        *[[:space:]\|\&\#\'\"]*) die "state directory path must not contain blanks or |&#'\": $STATE" ;;
    esac
    # Unix socket paths are limited to 107 bytes: munged's socket and each
    # job step's socket (SPOOL/NODE_JOBID.STEPID) live under STATE_DIR.
    local longest="$STATE/spool/slurmd.$node/${node}_4294967294.4294967294"
    [ ${#longest} -le 107 ] ||
        die "state directory path too long for Unix sockets (${#longest} > 107 bytes): use a shorter one, e.g. under /tmp"
    cpus=$(nproc)
    mem=$(real_memory_mb)
    user=$(id -un)
    mkdir -p "$STATE"/{ctld,run,log} "$STATE/spool/slurmd.$node"
    chmod 0755 "$STATE"
    render_config "$node" "$cpus" "$mem" "$user"
    say "config $SLURM_CONF (node $node, $cpus CPUs, ${mem} MB, ports $CTLD_PORT/$SLURMD_PORT)"

    STOP_ON_DIE=1
    start_munge
    # -i: carry on although the (fresh) state directory has no state files.
    start_daemon slurmctld "$STATE/run/slurmctld.pid" -f "$SLURM_CONF" -i
    start_daemon slurmd "$STATE/run/slurmd.$node.pid" -f "$SLURM_CONF" -N "$node"

    deadline=$((SECONDS + START_TIMEOUT))
    while :; do
        state=$(sinfo -h -n "$node" -o '%T' 2>/dev/null | head -n1 || true)
        case "$state" in
            idle) break ;;
            *inval* | *drain*)
                reason=$(scontrol show node "$node" 2>&1 | grep -i 'reason' || true)
                die "node $node is '$state': $reason" ;;
        esac
        live_pid "$STATE/run/slurmctld.pid" slurmctld >/dev/null || die "slurmctld died"
        live_pid "$STATE/run/slurmd.$node.pid" slurmd >/dev/null || die "slurmd died"
        if [ $SECONDS -ge $deadline ]; then
            scontrol show node "$node" >&2 || true
            die "node $node not idle after ${START_TIMEOUT}s (state: '${state:-no answer}')"
        fi
        sleep 0.5
    done
    STOP_ON_DIE=0
    say "started in $(elapsed "$t0") s: $(sinfo --version), node $node idle"
}

cmd_env() {
    set_state "${1:-}"
    [ -f "$STATE/slurm.conf" ] || { echo "$PROG: $STATE has no slurm.conf (not started?)" >&2; exit 1; }
    # Clients read AuthInfo (the munge socket) from this file; jobs inherit
    # SLURM_CONF through sbatch's default --export=ALL.
    printf 'export SLURM_CONF=%q\n' "$STATE/slurm.conf"
}

# Stop daemons by their pid files ("FILE:NAME" pairs), together: SIGTERM,
# a bounded wait for all of them, SIGKILL as the last resort. Each Slurm or
# munge daemon takes 1-2 s to exit after SIGTERM.
stop_pids() {
    local pair file name pid pids=() names=() deadline i alive
    for pair in "$@"; do
        file=${pair%:*} name=${pair##*:}
        if pid=$(live_pid "$file" "$name"); then
            kill -TERM "$pid" 2>/dev/null || true
            pids+=("$pid") names+=("$name")
        fi
        rm -f "$file"
    done
    deadline=$((SECONDS + STOP_TIMEOUT))
    while :; do
        alive=0
        for i in "${!pids[@]}"; do
            if [ "$(cat "/proc/${pids[$i]}/comm" 2>/dev/null || true)" = "${names[$i]}" ]; then
                alive=1
                if [ $SECONDS -ge $deadline ]; then
                    say "WARNING: ${names[$i]} (${pids[$i]}) ignored SIGTERM for ${STOP_TIMEOUT}s; sending SIGKILL"
                    kill -KILL "${pids[$i]}" 2>/dev/null || true
                fi
            fi
        done
        [ $alive = 1 ] || break
        [ $SECONDS -lt $((deadline + 5)) ] || { say "ERROR: daemons still alive after SIGKILL"; return 1; }
        sleep 0.1
    done
}

# slurmd and slurmctld together, then munged (which they talk to).
stop_daemons() {
    local f pairs=()
    for f in "$STATE"/run/slurmd.*.pid; do
        [ -e "$f" ] && pairs+=("$f:slurmd")
    done
    stop_pids "${pairs[@]}" "$STATE/run/slurmctld.pid:slurmctld"
    stop_pids "$STATE/run/munged.pid:munged"
}

# Job steps still alive on the node: slurmstepd keeps a socket
# NODE_JOBID.STEPID in the slurmd spool directory while it runs.
live_steps() {
    find "$STATE/spool" -type s -name '*_*.*' 2>/dev/null | head -n 20
}

cmd_stop() {
    # Nothing to stop (e.g. from a cleanup trap after a failed mkdir): fine.
    if [ -n "${1:-}" ] && [ ! -d "$1" ]; then
        say "no state directory $1: nothing to stop"
        return 0
    fi
    set_state "${1:-}"
    local t0 ids deadline f
    t0=$(now)
    if live_pid "$STATE/run/slurmctld.pid" slurmctld >/dev/null; then
        # Cancel whatever is left, so no job step outlives slurmd.
        ids=$(squeue -h -o '%A' 2>/dev/null | tr '\n' ' ' || true)
        if [ -n "${ids// /}" ]; then
            say "cancelling leftover jobs: $ids"
            # shellcheck disable=SC2086
            scancel $ids 2>/dev/null || true
        fi
        deadline=$((SECONDS + STOP_TIMEOUT))
        while [ -n "$(squeue -h -t running,completing -o '%A' 2>/dev/null || true)" ] || [ -n "$(live_steps)" ]; do
            if [ $SECONDS -ge $deadline ]; then
                say "WARNING: jobs still running after ${STOP_TIMEOUT}s:"
                squeue >&2 2>&1 || true
                live_steps >&2
                break
            fi
            sleep 0.2
        done
    fi
    stop_daemons
    for f in "$STATE"/run/*.pid; do
        [ -e "$f" ] || continue
        say "WARNING: pid file left: $f"
    done
    if [ -n "$(live_steps)" ]; then
        say "WARNING: job step sockets left in $STATE/spool:"
        live_steps >&2
    fi
    say "stopped in $(elapsed "$t0") s"
}

# `scontrol -o show job` for each id (one accepted per call); fails loudly
# on an unknown id (finished jobs stay visible for MinJobAge = 600 s).
show_jobs() {
    local id
    for id in "$@"; do
        scontrol -o show job "$id" || { echo "$PROG: ERROR: scontrol show job $id failed" >&2; return 1; }
    done
}

# One line per job or array task, sorted: ID STATE REASON EXITCODE, where ID
# is JOBID_TASK for array tasks (e.g. "7_2 COMPLETED None 0:0",
# "9 PENDING DependencyNeverSatisfied 0:0").
cmd_state() {
    set_state "${1:-}"
    shift || true
    [ $# -gt 0 ] || { echo "usage: $PROG state STATE_DIR JOBID..." >&2; exit 2; }
    local out
    out=$(show_jobs "$@") || exit 1
    awk '{
        id = ""; aj = ""; at = ""; st = ""; why = ""; ec = ""
        for (i = 1; i <= NF; i++) {
            k = $i; sub(/=.*/, "", k); v = $i; sub(/^[^=]*=/, "", v)
            if (k == "JobId") id = v
            else if (k == "ArrayJobId") aj = v
            else if (k == "ArrayTaskId") at = v
            else if (k == "JobState") st = v
            else if (k == "Reason") why = v
            else if (k == "ExitCode") ec = v
        }
        if (aj != "" && at != "") id = aj "_" at
        print id, st, why, ec
    }' <<<"$out" | sort -t_ -k1,1n -k2,2n
}

# Wait until no listed job (or array task) is pending or running; a pending
# job whose dependency can never be satisfied counts as ended (it would wait
# forever). Exit 0 when all ended, 1 on timeout or an unknown job id.
cmd_wait() {
    set_state "${1:-}"
    local timeout=${2:-}
    shift 2 || true
    case "$timeout" in '' | *[!0-9]*) echo "usage: $PROG wait STATE_DIR TIMEOUT_S JOBID..." >&2; exit 2 ;; esac
    [ $# -gt 0 ] || { echo "usage: $PROG wait STATE_DIR TIMEOUT_S JOBID..." >&2; exit 2; }
    local deadline=$((SECONDS + timeout)) out busy
    while :; do
        out=$(show_jobs "$@") || { dump_logs; return 1; }
        busy=$(grep -E 'JobState=(PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED|REQUEUED|REQUEUE_HOLD|RESIZING|STOPPED|SIGNALING|STAGE_OUT)' <<<"$out" |
            grep -v 'Reason=DependencyNeverSatisfied' || true)
        [ -n "$busy" ] || return 0
        if [ $SECONDS -ge $deadline ]; then
            echo "$PROG: ERROR: jobs $* not finished after ${timeout}s:" >&2
            echo "$out" >&2
            dump_logs
            return 1
        fi
        sleep 0.5
    done
}

cmd_status() {
    set_state "${1:-}"
    sinfo || true
    squeue || true
}

cmd_logs() {
    set_state "${1:-}"
    dump_logs
}

CMD=${1:-}
shift || true
case "$CMD" in
    start) cmd_start "$@" ;;
    stop) cmd_stop "$@" ;;
    env) cmd_env "$@" ;;
    wait) cmd_wait "$@" ;;
    state) cmd_state "$@" ;;
    status) cmd_status "$@" ;;
    logs) cmd_logs "$@" ;;
    *)
        awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0" >&2
        exit 2 ;;
esac
