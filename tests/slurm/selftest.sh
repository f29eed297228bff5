#!/usr/bin/env bash
# Self-test of the single-node Slurm harness (tests/slurm/cluster.sh):
# start, a job array + an afterok-dependent job, a failing task, rerunning one
# index, --chdir + an absolute program, a rejected oversized job, stop, and a
# second start/stop cycle in a fresh directory. Prints timings and a closing
# "N passed, N failed" line; exits non-zero on any failure.
#
#   bash tests/slurm/selftest.sh [WORK_DIR]     # as root, packages installed
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
CLUSTER="$HERE/cluster.sh"
WORK=${1:-$(mktemp -d /tmp/lgnc-slurm.XXXXXX)}
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)
JOB_TIMEOUT=${SLURM_CI_JOB_TIMEOUT:-60}

passed=0 failed=0
ok() { passed=$((passed + 1)); echo "ok: $*"; }
bad() { failed=$((failed + 1)); echo "FAILED: $*"; }
check() { # check DESCRIPTION COMMAND...
    local what=$1
    shift
    if "$@"; then ok "$what"; else bad "$what"; fi
}
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

STATE=""
cleanup() {
    if [ -n "$STATE" ]; then "$CLUSTER" stop "$STATE" || true; fi
}
trap cleanup EXIT

# Job state line for one job / array task, from `cluster.sh state`.
state_of() { "$CLUSTER" state "$STATE" "$1" | awk -v id="$2" '$1 == id'; }

# --- first cluster ----------------------------------------------------------
STATE="$WORK/state1"
t=$(now)
"$CLUSTER" start "$STATE"
t_start=$(secs "$t")
eval "$("$CLUSTER" env "$STATE")"
echo "SLURM_CONF=$SLURM_CONF; $(sinfo --version)"

# 1. Array + afterok-dependent merge job.
out="$WORK/array"
mkdir -p "$out"
t=$(now)
jid=$(sbatch --parsable --array=1-3 --cpus-per-task=1 -o "$out/slurm-%A_%a.out" \
    --wrap "echo \$SLURM_ARRAY_TASK_ID \$SLURM_ARRAY_TASK_COUNT > $out/out.\$SLURM_ARRAY_TASK_ID")
dep=$(sbatch --parsable --dependency=afterok:"$jid" -o "$out/slurm-%j.out" \
    --wrap "cat $out/out.* > $out/all")
"$CLUSTER" wait "$STATE" "$JOB_TIMEOUT" "$jid" "$dep"
t_array=$(secs "$t")
"$CLUSTER" state "$STATE" "$jid" "$dep"
check "array tasks COMPLETED 0:0" test "$("$CLUSTER" state "$STATE" "$jid" | awk '$2 == "COMPLETED" && $4 == "0:0"' | wc -l)" = 3
check "dependent job COMPLETED" test "$(state_of "$dep" "$dep" | awk '{ print $2, $4 }')" = "COMPLETED 0:0"
check "merged output" test "$(cat "$out/all" 2>/dev/null)" = "$(printf '1 3\n2 3\n3 3')"

# 2. Two 1-CPU tasks run at the same time on the 2-CPU node.
out="$WORK/overlap"
mkdir -p "$out"
jid=$(sbatch --parsable --array=1-2 --cpus-per-task=1 -o /dev/null \
    --wrap "date +%s.%N > $out/start.\$SLURM_ARRAY_TASK_ID; sleep 3; date +%s.%N > $out/end.\$SLURM_ARRAY_TASK_ID")
"$CLUSTER" wait "$STATE" "$JOB_TIMEOUT" "$jid"
check "two 1-CPU tasks overlap" awk -v s1="$(cat "$out/start.1")" -v s2="$(cat "$out/start.2")" \
    -v e1="$(cat "$out/end.1")" -v e2="$(cat "$out/end.2")" 'BEGIN { exit !(s2 < e1 && s1 < e2) }'

# 3. A failing task: the afterok job can never run.
out="$WORK/fail"
mkdir -p "$out"
jid=$(sbatch --parsable --array=1-3 -o /dev/null \
    --wrap "echo \$SLURM_ARRAY_TASK_ID > $out/out.\$SLURM_ARRAY_TASK_ID; [ \$SLURM_ARRAY_TASK_ID != 2 ] || exit 3")
dep=$(sbatch --parsable --dependency=afterok:"$jid" -o /dev/null --wrap "cat $out/out.* > $out/all")
"$CLUSTER" wait "$STATE" "$JOB_TIMEOUT" "$jid" "$dep"
"$CLUSTER" state "$STATE" "$jid" "$dep"
check "failed task is FAILED NonZeroExitCode 3:0" test "$(state_of "$jid" "${jid}_2" | cut -d' ' -f2-)" = "FAILED NonZeroExitCode 3:0"
check "dependent job PENDING DependencyNeverSatisfied" test "$(state_of "$dep" "$dep" | cut -d' ' -f2-3)" = "PENDING DependencyNeverSatisfied"
check "dependent job did not run" test ! -e "$out/all"
scancel "$dep"
"$CLUSTER" wait "$STATE" "$JOB_TIMEOUT" "$dep"
check "cancelled dependent job is CANCELLED" test "$(state_of "$dep" "$dep" | cut -d' ' -f2)" = CANCELLED

# 4. Rerun only index 2, then merge after it.
jid=$(sbatch --parsable --array=2 -o /dev/null \
    --wrap "echo \$SLURM_ARRAY_TASK_ID \$SLURM_ARRAY_TASK_COUNT > $out/out.\$SLURM_ARRAY_TASK_ID")
dep=$(sbatch --parsable --dependency=afterok:"$jid" -o /dev/null --wrap "cat $out/out.* > $out/all")
"$CLUSTER" wait "$STATE" "$JOB_TIMEOUT" "$jid" "$dep"
check "rerun of index 2 COMPLETED" test "$(state_of "$jid" "${jid}_2" | cut -d' ' -f2)" = COMPLETED
# SLURM_ARRAY_TASK_COUNT is 1 for --array=2: a rerun must not derive N from it.
check "rerun sees TASK_ID=2, TASK_COUNT=1" test "$(cat "$out/out.2")" = "2 1"
check "merge after rerun" test "$(cat "$out/all" 2>/dev/null)" = "$(printf '1\n2 1\n3')"

# 5. An absolute program run in a --chdir working directory.
out="$WORK/chdir"
mkdir -p "$out/bin" "$out/wd"
cat > "$out/bin/prog.sh" <<'EOF'
#!/bin/sh
echo "pwd=$(pwd) args=$*"
EOF
chmod +x "$out/bin/prog.sh"
jid=$(cd / && sbatch --parsable --chdir="$out/wd" -o rel.out --wrap "$out/bin/prog.sh a b > wrap.txt")
jid2=$(cd / && sbatch --parsable --chdir="$out/wd" -o script.out "$out/bin/prog.sh" x y)
"$CLUSTER" wait "$STATE" "$JOB_TIMEOUT" "$jid" "$jid2"
check "--wrap program ran in --chdir" test "$(cat "$out/wd/wrap.txt" 2>/dev/null)" = "pwd=$out/wd args=a b"
check "batch script by absolute path ran in --chdir (relative -o too)" test "$(cat "$out/wd/script.out" 2>/dev/null)" = "pwd=$out/wd args=x y"

# 6. More CPUs than the node has: rejected at submit (EnforcePartLimits=ALL).
if sbatch --parsable --cpus-per-task=$(($(nproc) + 1)) -o /dev/null --wrap true 2>"$WORK/oversize.err"; then
    bad "oversized job rejected at submit"
else
    ok "oversized job rejected at submit: $(cat "$WORK/oversize.err")"
fi

# --- stop, and nothing is left ----------------------------------------------
pids=$(cat "$STATE"/run/*.pid | tr '\n' ' ')
t=$(now)
"$CLUSTER" stop "$STATE"
t_stop=$(secs "$t")
left=""
for p in $pids; do [ -d "/proc/$p" ] && left="$left $p"; done
check "no daemon left after stop (were: $pids)" test -z "$left"
check "no pid file left" test -z "$(ls "$STATE/run")"

# --- a second cluster in a fresh directory ----------------------------------
STATE="$WORK/state2"
t=$(now)
"$CLUSTER" start "$STATE"
t_start2=$(secs "$t")
eval "$("$CLUSTER" env "$STATE")"
check "second cluster runs a job (sbatch --wait)" timeout "$JOB_TIMEOUT" sbatch --wait -o /dev/null --wrap true
# A job still running at stop time is cancelled by stop.
sbatch --parsable -o /dev/null --wrap "echo \$\$ > $WORK/sleeper.pid; exec sleep 300" >/dev/null
for _ in $(seq 50); do [ -s "$WORK/sleeper.pid" ] && break; sleep 0.2; done
sleeper=$(cat "$WORK/sleeper.pid" 2>/dev/null || true)
pids=$(cat "$STATE"/run/*.pid | tr '\n' ' ')
"$CLUSTER" stop "$STATE"
STATE=""
left=""
for p in $pids; do [ -d "/proc/$p" ] && left="$left $p"; done
check "second stop leaves no daemon" test -z "$left"
check "running job was started (pid ${sleeper:-none})" test -n "$sleeper"
check "running job killed by stop" test ! -d "/proc/${sleeper:-0}"

echo "timings: start ${t_start} s, 3-task array + dependent job ${t_array} s, stop ${t_stop} s, second start ${t_start2} s"
echo "$passed passed, $failed failed"
[ "$failed" = 0 ]
