#!/usr/bin/env bash
# End to end on a real (throw-away, single-node) Slurm cluster: a sharded Monte Carlo and a
# sharded sweep submitted with deploy/slurm/submit.sh, merged by the dependent merge job and
# compared byte for byte with the unsharded runs; then the faults a cluster brings, each
# ending in the identical merged result after requeue or in a clear error:
#   - a running task cancelled (scancel) and a pending one cancelled before it ran: the
#     merge names both (stopped, missing); the first requeued (it resumes), the second
#     resubmitted alone (--array=3: a task cancelled while pending leaves no job to
#     requeue); the merge is identical
#   - a task on a bad node (a wrapper that kills erector after its first run and exits 1):
#     the merge names the unfinished shard; requeued, it resumes; the merge is identical
#   - the same shard given twice, a copy of a shard: refused, naming them
#
#   deploy/slurm/test_e2e.sh      # needs root, the Slurm packages (cluster.sh install) and
#                                 # a release build ($ERECTOR or target/release/erector)
#
# Every wait is bounded ($E2E_TIMEOUT s a job, default 180). Exits 1 with the reason if the
# cluster does not start or any check fails; closes with "slurm-e2e: N passed, M failed".
set -uo pipefail
cd "$(dirname "$0")/../.." || exit 1
root=$(pwd)
t0=$(date +%s.%N)
timeout=${E2E_TIMEOUT:-180}
erector=${ERECTOR:-${CARGO_TARGET_DIR:-$root/target}/release/erector}
if ! [ -x "$erector" ]; then
	echo "slurm-e2e: FAILED: no erector binary at $erector: cargo build --release first" >&2
	exit 1
fi
erector=$(cd "$(dirname "$erector")" && pwd)/$(basename "$erector")
export ERECTOR=$erector
work=$(mktemp -d /tmp/erector-slurm-e2e.XXXXXX)
cluster=$work/cluster
trap '"$root/deploy/slurm/cluster.sh" down "$cluster"; rm -rf "$work"' EXIT
conf=$("$root/deploy/slurm/cluster.sh" up "$cluster") || {
	echo "slurm-e2e: FAILED: the Slurm cluster did not start (the reason is above)" >&2
	exit 1
}
export "${conf?}"
t_up=$(date +%s.%N)

# shellcheck source=deploy/checks.sh
. deploy/checks.sh # the working directory is the repository root (above)

# One line per task of job $1: "<task id> <state> <exit code> <restarts>" (scontrol keeps
# finished jobs for MinJobAge); a non-array job's task id is N/A.
tasks() {
	scontrol show job -o "$1" 2>/dev/null | while read -r line; do
		f() { grep -o " $1=[^ ]*" <<<" $line" | head -n 1 | cut -d= -f2; }
		local id
		id=$(f ArrayTaskId)
		echo "${id:-N/A} $(f JobState) $(f ExitCode) $(f Restarts)"
	done
}

# Waits until every task of job $1 has ended (bounded); prints its tasks.
wait_job() {
	local start=$SECONDS
	if ! [[ $1 =~ ^[0-9]+$ ]]; then
		bad "no job id ('$1'): sbatch failed"
		return 1
	fi
	while tasks "$1" | awk '{print $2}' | grep -qvE '^(COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY|BOOT_FAIL|DEADLINE|PREEMPTED)$'; do
		if ((SECONDS - start > timeout)); then
			bad "job $1 not finished after $timeout s: $(tasks "$1" | tr '\n' ';')"
			squeue -t all >&2
			return 1
		fi
		sleep 0.3
	done
	tasks "$1"
}

# The state of task $2 of job $1, e.g. "COMPLETED 0:0 0".
task() { tasks "$1" | awk -v t="$2" '$1 == t {print $2, $3, $4}'; }

# Checks that every line of job $1's tasks (from wait_job, in $2) is COMPLETED with exit 0.
all_completed() {
	if [ -n "$2" ] && ! grep -qv ' COMPLETED 0:0 ' <<<"$2"; then
		ok "$3: every task COMPLETED, exit 0"
	else
		bad "$3: tasks of job $1: $(tr '\n' ';' <<<"$2")"
	fi
}

# Byte identity of a merged batch ($1) with the unsharded one ($2).
same() {
	local f diff=()
	for f in runs.csv summary.json batch.json; do
		cmp -s "$1/$f" "$2/$f" || diff+=("$f")
	done
	if [ ${#diff[@]} -eq 0 ] && [ -s "$1/runs.csv" ]; then
		ok "$3: $1 byte-identical to the unsharded run ($(($(wc -l <"$2/runs.csv") - 1)) runs; runs.csv, summary.json, batch.json)"
	else
		bad "$3: $1 differs from $2 in: ${diff[*]:-nothing (empty)}"
	fi
}

# Requeues task $1; Slurm holds a requeued job for its credential lifetime (2 min by
# default) before it may start again, so the test makes it eligible now.
requeue() {
	scontrol requeue "$1" && scontrol update jobid="$1" StartTime=now
}

# Task $2 of array $1 ran again as its restart 1 and kept the runs its shard had finished
# ("$3": "<kept> of <shard's runs>").
resumed() {
	local log=slurm-erector-shards-${1}_$2.out
	if [[ $(task "$1" "$2") == *" 1" ]] && grep -q "restart 1" "$log" &&
		grep -q "resuming: $3 runs already finished" "$log"; then
		ok "task $2 ran again (restart 1) and resumed: $(grep -o "resuming: .*" "$log" | tail -n 1)"
	else
		bad "task $2 after its requeue: $(task "$1" "$2"): $(tr '\n' ' ' <"$log")"
	fi
}

# A merge job's log, one line.
merge_log() { tr '\n' ' ' <"$jobs/slurm-erector-merge-$1.out"; }

# $1 contains every following string.
contains() {
	local text=$1 n
	shift
	for n in "$@"; do [[ $text == *"$n"* ]] || return 1; done
}

mc_args=("$root/scenarios/paper.toml" --runs 16 --seed 7 --set sim.t_end_s=8)
sw_args=("$root/scenarios/sweep_misalignment_slot.toml" --set sim.t_end_s=6)
jobs=$work/jobs
mkdir -p "$jobs"
cd "$jobs" || exit 1

# the unsharded references, on this machine, beside the cluster's jobs
(
	"$erector" montecarlo "${mc_args[@]}" --jobs 1 --out "$work/ref-mc" --quiet
	"$erector" sweep "${sw_args[@]}" --jobs 1 --out "$work/ref-sw" --quiet
) 2>"$work/ref.err" &
ref=$!

echo "== 1. a sharded Monte Carlo (4 shards) and a sharded sweep (3 shards) through sbatch"
read -r mc_array mc_merge < <("$root/deploy/slurm/submit.sh" --cpus-per-task=1 4 mc montecarlo "${mc_args[@]}")
read -r sw_array sw_merge < <("$root/deploy/slurm/submit.sh" --cpus-per-task=1 3 sw sweep "${sw_args[@]}")
echo "jobs: montecarlo $mc_array, merge $mc_merge; sweep $sw_array, merge $sw_merge"
mc_tasks=$(wait_job "$mc_array") && all_completed "$mc_array" "$mc_tasks" "montecarlo array"
sw_tasks=$(wait_job "$sw_array") && all_completed "$sw_array" "$sw_tasks" "sweep array"
for m in "$mc_merge" "$sw_merge"; do
	mt=$(wait_job "$m") && all_completed "$m" "$mt" "merge job $m ($(merge_log "$m"))"
done
wait $ref || true
if ! [ -s "$work/ref-mc/summary.json" ] || ! [ -s "$work/ref-sw/summary.json" ]; then
	bad "the unsharded references: $(cat "$work/ref.err")"
fi
same "$jobs/mc/all" "$work/ref-mc" "montecarlo"
same "$jobs/sw/all" "$work/ref-sw" "sweep"

echo "== 2. a running task cancelled, then requeued; a pending task cancelled, then resubmitted"
# one task at a time (%1), so task 1 runs while task 3 waits
c_array=$(sbatch --parsable --cpus-per-task=1 --array=0-3%1 "$root/deploy/slurm/shards.sbatch" \
	4 cut montecarlo "${mc_args[@]}")
c_merge=$(sbatch --parsable --dependency=afterany:"$c_array" "$root/deploy/slurm/merge.sbatch" 4 cut)
scancel "${c_array}_3"
# task 1 cancelled once its first run is journaled, before its last
start=$SECONDS
until [ "$(tail -n +2 cut/shard1/runs.journal 2>/dev/null | wc -l)" -ge 1 ]; do
	if ((SECONDS - start > timeout)) || [ -e cut/shard1/summary.json ]; then break; fi
	sleep 0.05
done
scancel "${c_array}_1"
wait_job "$c_array" >/dev/null
t1=$(task "$c_array" 1) t3=$(task "$c_array" 3)
kept=$(($(wc -l <cut/shard1/runs.csv 2>/dev/null || echo 1) - 1))
if [[ $t1 == CANCELLED* ]] && ((kept >= 1 && kept < 4)) &&
	grep -q '"complete": false' cut/shard1/summary.json && [ -z "$t3" ] && ! [ -e cut/shard3 ]; then
	ok "scancel: task 1 $t1 with $kept of its 4 runs kept (summary complete: false); task 3 gone before it ran"
else
	bad "scancel: task 1 '$t1' kept $kept runs (1-3 wanted: a later cancel tests nothing), task 3 '$t3'$([ -e cut/shard3 ] && echo ', ran')"
fi
wait_job "$c_merge" >/dev/null
log=$(merge_log "$c_merge")
if [[ $(task "$c_merge" N/A) == FAILED\ 2:0* ]] &&
	contains "$log" "shard 3/4 is missing (not among the 3 given)" \
		"cut/shard1/runs.csv: $kept of the 4 runs of shard 1/4: it was stopped" "finish each with --resume" &&
	! [ -e cut/all/runs.csv ]; then
	ok "merge of the incomplete set refused (exit 2), naming both shards: $log"
else
	bad "merge of the incomplete set: $(task "$c_merge" N/A): $log"
fi
# task 1 requeued; task 3, cancelled while pending, left no job to requeue: resubmitted alone
requeue "${c_array}_1"
c_again=$(sbatch --parsable --cpus-per-task=1 --array=3 "$root/deploy/slurm/shards.sbatch" \
	4 cut montecarlo "${mc_args[@]}")
ct=$(wait_job "$c_array") && all_completed "$c_array" "$ct" "requeued task 1"
ct=$(wait_job "$c_again") && all_completed "$c_again" "$ct" "task 3 resubmitted with --array=3"
resumed "$c_array" 1 "$kept of 4"
c_merge2=$(sbatch --parsable "$root/deploy/slurm/merge.sbatch" 4 cut)
mt=$(wait_job "$c_merge2") && all_completed "$c_merge2" "$mt" "merge after the requeue"
same "$jobs/cut/all" "$work/ref-mc" "montecarlo after scancel + requeue"

echo "== 3. a task on a bad node: erector killed after its first run, the task exits 1"
cat >"$work/badnode.sh" <<'EOF'
#!/bin/bash
# a bad node for array task $BAD_TASK, first attempt only: erector is killed (SIGKILL, as
# a lost node) once its first run is journaled, and the task exits 1
if [ "${SLURM_ARRAY_TASK_ID:-}" != "$BAD_TASK" ] || [ "${SLURM_RESTART_COUNT:-0}" != 0 ]; then
	exec "$REAL_ERECTOR" "$@"
fi
"$REAL_ERECTOR" "$@" &
pid=$!
out=$(sed -n 's/.*--out \([^ ]*\).*/\1/p' <<<"$*")
until [ "$(tail -n +2 "$out/runs.journal" 2>/dev/null | wc -l)" -ge 1 ] || ! kill -0 $pid 2>/dev/null; do
	sleep 0.05
done
kill -KILL $pid
echo "bad node: erector killed" >&2
exit 1
EOF
chmod +x "$work/badnode.sh"
read -r b_array b_merge < <(ERECTOR=$work/badnode.sh REAL_ERECTOR=$erector BAD_TASK=1 \
	"$root/deploy/slurm/submit.sh" --cpus-per-task=1 3 bad sweep "${sw_args[@]}")
wait_job "$b_array" >/dev/null
t1=$(task "$b_array" 1)
journaled=$(($(wc -l <bad/shard1/runs.journal 2>/dev/null || echo 1) - 1))
if [[ $t1 == FAILED\ 1:0* ]] && ((journaled >= 1)) && ! [ -e bad/shard1/runs.csv ]; then
	ok "bad node: task 1 $t1, $journaled runs in its journal, no runs.csv"
else
	bad "bad node: task 1 '$t1', $journaled runs journaled"
fi
wait_job "$b_merge" >/dev/null
log=$(merge_log "$b_merge")
if [[ $(task "$b_merge" N/A) == FAILED\ 2:0* ]] &&
	contains "$log" "bad/shard1/runs.csv" "shard 1/3 has not finished" "finish each with --resume"; then
	ok "merge after the bad node refused (exit 2), naming the shard: $log"
else
	bad "merge after the bad node: $(task "$b_merge" N/A): $log"
fi
requeue "${b_array}_1"
bt=$(wait_job "$b_array") && all_completed "$b_array" "$bt" "bad-node task requeued"
resumed "$b_array" 1 "$journaled of 8"
b_merge2=$(sbatch --parsable "$root/deploy/slurm/merge.sbatch" 3 bad)
mt=$(wait_job "$b_merge2") && all_completed "$b_merge2" "$mt" "merge after the requeue"
same "$jobs/bad/all" "$work/ref-sw" "sweep after a bad node + requeue"

echo "== 4. the same shard twice"
o=$("$erector" merge sw/shard0 sw/shard1 sw/shard1 sw/shard2 --out twice 2>&1)
rc=$?
if [ $rc -eq 2 ] && [ "$(wc -l <<<"$o")" -eq 1 ] && contains "$o" "sw/shard1: given twice (shard 1/3)" && ! [ -e twice ]; then
	ok "one shard given twice refused (exit 2): $o"
else
	bad "one shard given twice: exit $rc: $o"
fi
cp -r sw/shard1 sw/shard1-copy
o=$("$erector" merge sw/shard* --out twice 2>&1)
rc=$?
if [ $rc -eq 2 ] && contains "$o" "sw/shard1 and sw/shard1-copy: both are shard 1/3" && ! [ -e twice ]; then
	ok "a copy of a shard among the shards refused (exit 2): $o"
else
	bad "a copy of a shard: exit $rc: $o"
fi

awk -v a="$t0" -v b="$t_up" -v c="$(date +%s.%N)" \
	'BEGIN { printf "slurm-e2e: wall %.1f s, the cluster up in %.1f s of it\n", c - a, b - a }'
echo "slurm-e2e: $passed passed, $failed failed"
[ $failed -eq 0 ] && [ $passed -gt 0 ]
