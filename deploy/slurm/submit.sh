#!/usr/bin/env bash
# Submits a sharded batch and its merge: a job array of K shards (shards.sbatch) and a
# merge job (merge.sbatch) that starts after every task has ended. Run it from the erector
# checkout; sbatch's own settings come from its environment (SBATCH_PARTITION,
# SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ...).
#
#   deploy/slurm/submit.sh [SBATCH_OPTION...] K DIR montecarlo|sweep INPUT [OPTIONS]
#   deploy/slurm/submit.sh 10 mc montecarlo scenarios/paper.toml --runs 10000 --seed 1
#   deploy/slurm/submit.sh --cpus-per-task=8 --time=2:00:00 10 mc montecarlo ...
#
# Leading options (in the --opt=value form) go to the array's sbatch, after its own
# (--array=0-<K-1>) and the script's #SBATCH lines, which they override.
#
# Prints the two job ids ("<array> <merge>"); the result is DIR/all.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
opts=()
while [ $# -gt 0 ] && [[ $1 == -* ]]; do
	opts+=("$1")
	shift
done
if [ $# -lt 4 ] || ! [[ $1 =~ ^[1-9][0-9]*$ ]]; then
	echo "usage: $0 [SBATCH_OPTION...] K DIR montecarlo|sweep INPUT [OPTIONS]" >&2
	exit 2
fi
shards=$1 out=$2
array=$(sbatch --parsable --array=0-$((shards - 1)) "${opts[@]}" "$here/shards.sbatch" "$@")
array=${array%%;*}
merge=$(sbatch --parsable --dependency=afterany:"$array" "$here/merge.sbatch" "$shards" "$out")
echo "$array ${merge%%;*}"
