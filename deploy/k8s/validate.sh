#!/usr/bin/env bash
# Checks deploy/k8s without a Kubernetes cluster:
#   1. schema: every manifest against Kubernetes 1.29 and 1.37 (kubernetes-validate from
#      PyPI, pinned, in a throw-away venv; --strict: unknown fields are refused);
#   2. the pods' shell commands as the pods would run them: `sh -c` with JOB_COMPLETION_INDEX
#      0..9 from this checkout (the image's /erector), /data a temp dir, the batch cut from
#      10 000 runs of 30 s to 20 runs of 6 s; then the merge pod's command; the merged batch
#      byte-identical to the unsharded run, and a missing shard named by the merge pod.
# Not tested: what Kubernetes itself does (scheduling, the volume, retries per index, the
# pod failure policy). Closes with "k8s-manifests: N passed, M failed".
set -uo pipefail
cd "$(dirname "$0")/../.." || exit 1
root=$(pwd)
erector=${ERECTOR:-${CARGO_TARGET_DIR:-$root/target}/release/erector}
if ! [ -x "$erector" ]; then
	echo "k8s-manifests: FAILED: no erector binary at $erector: cargo build --release first" >&2
	exit 1
fi
# absolute: the pods' PATH gets a symlink to it (a relative target would dangle)
erector=$(cd "$(dirname "$erector")" && pwd)/$(basename "$erector")
tmp=$(mktemp -d /tmp/erector-k8s.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
# shellcheck source=deploy/checks.sh
. deploy/checks.sh # the working directory is the repository root (above)

if ! python3 -m venv "$tmp/venv" ||
	! "$tmp/venv/bin/pip" install -q --disable-pip-version-check kubernetes-validate==1.37.0; then
	echo "k8s-manifests: FAILED: could not install kubernetes-validate from PyPI" >&2
	exit 1
fi
for k in 1.29.0 1.37.0; do
	if o=$("$tmp/venv/bin/kubernetes-validate" --strict -k "$k" deploy/k8s/*.yaml 2>&1); then
		ok "schema, Kubernetes $k: $(grep -c passed <<<"$o") manifests"
	else
		bad "schema, Kubernetes $k: $o"
	fi
done

# a container's command (sh -c SCRIPT) with /data moved and the batch cut down
command_of() {
	"$tmp/venv/bin/python" -c '
import sys, yaml
c = yaml.safe_load(open(sys.argv[1]))["spec"]["template"]["spec"]["containers"][0]["command"]
assert c[:2] == ["sh", "-c"], c
print(c[2])' "$1" | sed -e "s|/data/|$tmp/data/|g" -e 's|--runs 10000 |--runs 20 --set sim.t_end_s=6 |'
}
command_of deploy/k8s/montecarlo-job.yaml >"$tmp/shard.sh"
command_of deploy/k8s/merge-job.yaml >"$tmp/merge.sh"
mkdir -p "$tmp/bin" "$tmp/data"
ln -s "$erector" "$tmp/bin/erector"
export PATH=$tmp/bin:$PATH
if ! grep -q -- "--runs 20 " "$tmp/shard.sh"; then
	bad "the shard pod's command has no '--runs 10000 ' to cut down: $(cat "$tmp/shard.sh")"
else
	codes=""
	for i in $(seq 0 9); do
		JOB_COMPLETION_INDEX=$i sh "$tmp/shard.sh" >"$tmp/shard$i.log" 2>&1
		codes+="$? "
	done
	if [ "$codes" = "0 0 0 0 0 0 0 0 0 0 " ]; then
		ok "the 10 shard pods' command (sh): each exit 0"
	else
		bad "the shard pods' exit codes: $codes($(cat "$tmp/shard0.log"))"
	fi
	sh "$tmp/merge.sh" >"$tmp/merge.log" 2>&1
	rc=$?
	"$erector" montecarlo scenarios/paper.toml --runs 20 --seed 1 --set sim.t_end_s=6 \
		--out "$tmp/ref" --quiet 2>/dev/null
	same=1
	for f in runs.csv summary.json batch.json; do
		cmp -s "$tmp/data/mc/all/$f" "$tmp/ref/$f" || same=0
	done
	if [ $rc -eq 0 ] && [ $same -eq 1 ]; then
		ok "the merge pod's command: exit 0, byte-identical to the unsharded run"
	else
		bad "the merge pod's command: exit $rc, identical $same: $(cat "$tmp/merge.log")"
	fi
	rm -rf "$tmp/data/mc/shard3" "$tmp/data/mc/all"
	o=$(sh "$tmp/merge.sh" 2>&1)
	rc=$?
	if [ $rc -eq 2 ] && [[ $o == *"shard 3/10 is missing"* ]]; then
		ok "the merge pod without shard 3: exit 2: $o"
	else
		bad "the merge pod without shard 3: exit $rc: $o"
	fi
fi
echo "k8s-manifests: $passed passed, $failed failed"
[ $failed -eq 0 ] && [ $passed -gt 0 ]
