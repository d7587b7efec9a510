#!/bin/bash
# One shard of an erector Monte Carlo or sweep per array task:
#
#   sbatch --array=0-9 deploy/slurm/shards.sbatch 10 mc montecarlo scenarios/paper.toml \
#     --runs 10000 --seed 1
#   sbatch --array=0-9 deploy/slurm/shards.sbatch 10 sw sweep scenarios/sweep_variants.toml
#
# Arguments: the shard count K (the array is 0..K-1; given, not read from the array, so that
# a single task resubmitted with --array=3 is still shard 3/K), the output directory (shard
# i goes to DIR/shard<i>), then `montecarlo` or `sweep` and their arguments. Submitted from
# the erector checkout (relative paths are the submit directory's); `erector` on PATH, or
# $ERECTOR.
#
# Always `--resume`: a requeued or resubmitted task keeps the runs its shard had finished
# (a fresh directory is a plain start; one holding another batch is refused). Not --quiet:
# the log then says how many runs a resumed shard kept.
#
# Exit 0 when the shard is complete, also when some runs failed their criteria (erector's
# exit 1 is a result); else erector's status (143 after SIGTERM, 2 bad input, 74 I/O) or 1:
# so a FAILED or CANCELLED task is one to requeue (or, exit 2, to fix).
#
# Resources: a run takes one core (--jobs is the task's CPUs) and under 15 MB.
#SBATCH --job-name=erector-shards
#SBATCH --cpus-per-task=2
#SBATCH --mem-per-cpu=256M
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=slurm-%x-%A_%a.out
set -uo pipefail
if [ $# -lt 4 ]; then
	echo "usage: sbatch --array=0-<K-1> $0 K DIR montecarlo|sweep INPUT [OPTIONS]" >&2
	exit 2
fi
shards=$1 out=$2 kind=$3
shift 3
if ! [[ $shards =~ ^[1-9][0-9]*$ ]] || ! [[ ${SLURM_ARRAY_TASK_ID:-} =~ ^[0-9]+$ ]]; then
	echo "K '$shards', array task '${SLURM_ARRAY_TASK_ID:-}': submit with --array=0-<K-1>" >&2
	exit 2
fi
i=$SLURM_ARRAY_TASK_ID
if ((i >= shards)); then
	echo "array task $i is past the $shards shards" >&2
	exit 2
fi
case $kind in montecarlo | sweep) ;; *)
	echo "'$kind': montecarlo or sweep" >&2
	exit 2
	;;
esac
dir=$out/shard$i
echo "$(date -Is) $kind shard $i/$shards -> $dir on $(hostname -s), restart ${SLURM_RESTART_COUNT:-0}"
# Slurm signals every process of the task (scancel, pre-emption, time limit): erector stops
# and writes its finished runs; the trap keeps this shell alive to report its status
trap 'echo "$(date -Is) SIGTERM" >&2' TERM
"${ERECTOR:-erector}" "$kind" "$@" --shard "$i/$shards" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
	--out "$dir" --resume
rc=$?
if [ "$rc" -le 1 ] && grep -q '"complete": true' "$dir/summary.json" 2>/dev/null; then
	echo "$(date -Is) shard $i/$shards complete (erector exit $rc)"
	exit 0
fi
if [ "$rc" -eq 2 ]; then
	echo "$(date -Is) shard $i/$shards: bad input (above): fix the arguments, a requeue will not help" >&2
else
	echo "$(date -Is) shard $i/$shards not complete (erector exit $rc): requeue this task" >&2
fi
exit $((rc == 0 ? 1 : rc))
