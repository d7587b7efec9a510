# The end-to-end scripts' check counters (sourced by deploy/slurm/test_e2e.sh and
# deploy/k8s/validate.sh): `ok WHAT` and `bad WHAT` print a line and count it.
# shellcheck shell=bash
passed=0 failed=0
ok() {
	echo "ok: $*"
	passed=$((passed + 1))
}
bad() {
	echo "FAILED: $*"
	failed=$((failed + 1))
}
