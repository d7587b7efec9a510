#!/usr/bin/env bash
# A throw-away single-node Slurm cluster on this machine, for tests: munged, slurmctld and
# slurmd from Debian's packages, run as root without systemd, with their key, config, state,
# sockets and logs in one directory.
#
#   deploy/slurm/cluster.sh install     # apt-get install the packages when they are missing
#   deploy/slurm/cluster.sh up DIR      # start (DIR: new or empty); prints SLURM_CONF=...
#   deploy/slurm/cluster.sh down DIR    # stop what `up DIR` started, then remove DIR
#
# `up` fails with the reason (and the daemons' log tails) when a daemon does not start or
# the node does not become idle within $ERECTOR_SLURM_TIMEOUT seconds (default 60). `down`
# kills only the PIDs that `up` recorded in DIR, each checked against the program started.
set -euo pipefail

PACKAGES=(munge slurmctld slurmd slurm-client)

die() {
	echo "cluster.sh: $*" >&2
	exit 1
}

install_packages() {
	local missing=()
	for p in "${PACKAGES[@]}"; do
		dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
	done
	[ ${#missing[@]} -eq 0 ] && return 0
	command -v apt-get >/dev/null || die "packages ${missing[*]} missing and no apt-get to install them"
	echo "cluster.sh: installing ${missing[*]}" >&2
	# the packages' service starts are refused without systemd; the daemons are started by `up`
	apt-get update -qq >/dev/null || die "apt-get update failed"
	DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" \
		>/dev/null || die "apt-get install ${missing[*]} failed"
}

# A TCP port on 127.0.0.1 that nothing listens on, from $1 upwards.
free_port() {
	local p=$1
	while (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; do
		p=$((p + 1))
	done
	echo "$p"
}

# Starts "$@" in the background, its output to $DIR/$name.out, and records its PID in
# $DIR/$name.started.
start() {
	local name=$1
	shift
	"$@" </dev/null >>"$DIR/$name.out" 2>&1 &
	echo $! >"$DIR/$name.started"
}

# The last lines of every daemon's output (in the foreground each also writes its log
# there), for a failure message.
logs() {
	for f in "$DIR"/*.out; do
		[ -s "$f" ] || continue
		echo "--- $f" >&2
		tail -n 15 "$f" >&2
	done
}

fail_up() {
	echo "cluster.sh: the cluster did not start: $*" >&2
	logs
	down
	exit 1
}

alive() { kill -0 "$(cat "$DIR/$1.started")" 2>/dev/null; }

up() {
	for c in munged slurmctld slurmd sbatch scontrol sinfo; do
		command -v "$c" >/dev/null || die "$c not found: run '$0 install' first"
	done
	[ "$(id -u)" -eq 0 ] || die "run as root (SlurmUser=root, slurmd starts jobs as their user)"
	mkdir -p "$DIR"
	[ -z "$(ls -A "$DIR")" ] || die "$DIR is not empty"
	chmod 700 "$DIR"
	DIR=$(cd "$DIR" && pwd)
	# the mark that lets `down` remove DIR
	echo "made by deploy/slurm/cluster.sh up" >"$DIR/cluster.sh-up"
	mkdir -p "$DIR/state" "$DIR/spool"
	# munge: a fresh key and a private socket, so no system munged is needed or disturbed
	dd if=/dev/urandom of="$DIR/munge.key" bs=1024 count=1 status=none
	chmod 400 "$DIR/munge.key"
	start munged munged --foreground --force --key-file="$DIR/munge.key" \
		--socket="$DIR/munge.socket" --pid-file="$DIR/munged.pid" \
		--log-file="$DIR/munged.log" --seed-file="$DIR/munged.seed"
	local host node ctld_port
	host=$(hostname -s)
	# the node's CPUs, cores and memory as slurmd sees them (its first line of `slurmd -C`)
	node=$(slurmd -C | head -n 1)
	[[ $node == NodeName=* ]] || fail_up "slurmd -C printed '$node'"
	ctld_port=$(free_port "${ERECTOR_SLURM_PORT:-16817}")
	cat >"$DIR/slurm.conf" <<EOF
# written by deploy/slurm/cluster.sh: a single-node test cluster
ClusterName=erector
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$(free_port $((ctld_port + 1)))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$DIR/munge.socket
StateSaveLocation=$DIR/state
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/slurmctld.log
SlurmdLogFile=$DIR/slurmd.log
# no cgroups (none here, no systemd): processes tracked by parentage, no task binding
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
# a job that asks for no memory gets 1 GB a CPU (not the whole node)
DefMemPerCPU=1024
SchedulerType=sched/backfill
# quick turnaround for tests: a cancelled job is killed 5 s after its SIGTERM, a finished
# one stays visible to squeue/scontrol for 10 min, a node that comes back takes jobs again
KillWait=5
MinJobAge=600
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
	export SLURM_CONF=$DIR/slurm.conf
	local t0=$SECONDS timeout=${ERECTOR_SLURM_TIMEOUT:-60}
	until [ -S "$DIR/munge.socket" ]; do
		alive munged || fail_up "munged exited"
		((SECONDS - t0 < timeout)) || fail_up "munged made no socket in ${timeout} s"
		sleep 0.2
	done
	start slurmctld slurmctld -D -f "$DIR/slurm.conf"
	start slurmd slurmd -D -f "$DIR/slurm.conf" -N "$host"
	until sinfo -h -N -o '%T' 2>/dev/null | grep -qx idle; do
		alive slurmctld || fail_up "slurmctld exited"
		alive slurmd || fail_up "slurmd exited"
		((SECONDS - t0 < timeout)) || fail_up "node $host not idle after ${timeout} s ($(sinfo -h -N -o '%T' 2>&1))"
		sleep 0.5
	done
	echo "cluster.sh: up in $((SECONDS - t0)) s: $(sinfo -h -N -o '%N %c CPUs %m MB %T')" >&2
	echo "SLURM_CONF=$DIR/slurm.conf"
}

# Cancels the cluster's jobs, kills each daemon `up` started (its recorded PID, if that PID
# still runs that program), SIGTERM then SIGKILL after 10 s; then removes DIR.
down() {
	[ -d "$DIR" ] || return 0
	[ -f "$DIR/cluster.sh-up" ] || die "$DIR: not made by '$0 up': left as it is"
	# the cluster's own jobs first (SLURM_CONF is this cluster's), so no job outlives it
	if [ -f "$DIR/slurm.conf" ] && alive slurmctld 2>/dev/null; then
		local jobs
		jobs=$(SLURM_CONF=$DIR/slurm.conf squeue -h -o %A 2>/dev/null || true)
		if [ -n "$jobs" ]; then
			# shellcheck disable=SC2086
			SLURM_CONF=$DIR/slurm.conf scancel $jobs 2>/dev/null || true
			for _ in $(seq 40); do
				[ -z "$(SLURM_CONF=$DIR/slurm.conf squeue -h -t R,CG -o %A 2>/dev/null)" ] && break
				sleep 0.5
			done
		fi
	fi
	local pids=()
	for name in slurmd slurmctld munged; do
		local f=$DIR/$name.started pid
		[ -f "$f" ] || continue
		pid=$(cat "$f")
		if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ]; then
			kill -TERM "$pid" 2>/dev/null || true
			pids+=("$pid")
		fi
	done
	for _ in $(seq 50); do
		local left=()
		for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && left+=("$pid"); done
		[ ${#left[@]} -eq 0 ] && break
		sleep 0.2
	done
	for name in slurmd slurmctld munged; do
		local pid
		pid=$(cat "$DIR/$name.started" 2>/dev/null) || continue
		[ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ] && kill -KILL "$pid" 2>/dev/null
	done
	rm -rf "$DIR"
}

case "${1:-}" in
install) install_packages ;;
up | down)
	[ $# -eq 2 ] || die "usage: $0 $1 DIR"
	DIR=$2
	"$1"
	;;
*) die "usage: $0 install | up DIR | down DIR" ;;
esac
