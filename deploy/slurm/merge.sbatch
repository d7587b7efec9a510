#!/bin/bash
# Merges the shards of deploy/slurm/shards.sbatch into DIR/all, after the array:
#
#   sbatch --dependency=afterany:<array job id> deploy/slurm/merge.sbatch K DIR
#
# `afterany`, not `afterok`: the merge runs whatever became of the tasks and either writes
# the batch's result (identical bytes to the unsharded run) or refuses with one line naming
# every shard that is missing or has not finished; requeue those tasks
# (`scontrol requeue <job>_<i>`), then submit this again. The shards it passes are those of
# DIR/shard0 .. DIR/shard<K-1> that exist, so a task that never ran is named as missing.
#
# Exit status: 0 when DIR/all holds the merged batch (erector's exit 1, some runs failing
# their criteria, is a result), else erector's (2: the shards are not one whole batch).
#SBATCH --job-name=erector-merge
#SBATCH --cpus-per-task=1
#SBATCH --mem=1G
#SBATCH --output=slurm-%x-%j.out
set -uo pipefail
if [ $# -ne 2 ]; then
	echo "usage: sbatch --dependency=afterany:<array job> $0 K DIR" >&2
	exit 2
fi
shards=$1 out=$2
dirs=()
for ((i = 0; i < shards; i++)); do
	[ -e "$out/shard$i" ] && dirs+=("$out/shard$i")
done
if [ ${#dirs[@]} -eq 0 ]; then
	echo "$out/shard0 .. $out/shard$((shards - 1)): none exists: no task of the array ran" >&2
	exit 2
fi
"${ERECTOR:-erector}" merge "${dirs[@]}" --out "$out/all"
rc=$?
if [ "$rc" -le 1 ] && grep -q '"complete": true' "$out/all/summary.json" 2>/dev/null; then
	echo "$(date -Is) merged into $out/all (erector exit $rc: $([ "$rc" -eq 0 ] && echo 'every run passed' || echo 'some runs failed their criteria, see summary.json'))"
	exit 0
fi
exit $((rc == 0 ? 1 : rc))
