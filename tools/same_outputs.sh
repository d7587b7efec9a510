#!/usr/bin/env bash
# The refactor check: every committed result byte-identical before and after.
#
#   tools/same_outputs.sh BASE_BIN NEW_BIN [WORKDIR]     (WORKDIR default /tmp/same_outputs)
#
# Runs one fixed list of commands (below, `commands`) with each binary, from the repo root
# (relative scenario paths), into WORKDIR/base/ and WORKDIR/new/ (siblings, so the
# scenario.toml copies name the URDF by the same path), then compares the two trees file by
# file (tools/same_outputs.py: byte for byte, but for the `wall_s` values in JSON and
# trace.csv columns compared by name when only their order changed). Prints one line per
# differing file and `same_outputs: N files identical, M differ`.
# Exit 0: M = 0 and N > 0; 1: differences; 2: a harness failure (a command exited other
# than 0 or 1, a missing binary). Each command's stdout/stderr: WORKDIR/logs/{base,new}/.
# Each tree also holds exit_codes.txt (every command's exit code, compared as a file: a run
# that passed before and fails after is a difference). About 4 minutes a binary on 2 cores
# (41 commands), half a minute for the comparison; 3.1 GB a tree (the traces).
# Proven (tools/same_outputs.sh on f61243f): the same binary twice gives 0 differ; a NEW_BIN
# wrapper adding `--set controller.f_d_n=501` to `run` only gives every `run` output differing.
set -uo pipefail

if [ $# -lt 2 ] || [ $# -gt 3 ]; then
  echo "usage: $0 BASE_BIN NEW_BIN [WORKDIR]" >&2
  exit 2
fi
abs() { case $1 in /*) printf '%s\n' "$1" ;; *) printf '%s/%s\n' "$PWD" "$1" ;; esac; }
BASE_BIN=$(abs "$1")
NEW_BIN=$(abs "$2")
W=$(abs "${3:-/tmp/same_outputs}")
for b in "$BASE_BIN" "$NEW_BIN"; do
  [ -x "$b" ] || { echo "same_outputs: $b: not an executable" >&2; exit 2; }
done
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT" || exit 2

# the paper's controller exactly (results/paper/regenerate.sh, results/montecarlo_paper_laws)
PAPER=(--set controller.dob_hz=0 --set controller.control_point=cog
       --set controller.impedance.p_li=500 --set controller.impedance.d_li=250)

# x NAME ARGS...: runs "$E" ARGS (exit 0 or 1 accepted), its output in the log NAME.log
x() {
  local name=$1; shift
  local t0=$SECONDS rc
  "$E" "$@" >"$L/$name.log" 2>&1
  rc=$?
  echo "$name $rc" >>"$O/exit_codes.txt"
  printf '  %-26s exit %d  %3ds\n' "$name" "$rc" $((SECONDS - t0))
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 1 ]; then
    echo "same_outputs: harness failure: '$(basename "$E") $*' exited $rc (log $L/$name.log):" >&2
    tail -5 "$L/$name.log" >&2
    exit 2
  fi
}
# s NAME ARGS...: the same, stdout kept in the tree as NAME (compared), stderr in the log
s() {
  local name=$1; shift
  local rc
  "$E" "$@" >"$O/$name" 2>"$L/$name.log"
  rc=$?
  echo "$name $rc" >>"$O/exit_codes.txt"
  printf '  %-26s exit %d\n' "$name" "$rc"
  [ "$rc" -eq 0 ] || { echo "same_outputs: harness failure: '$*' exited $rc" >&2; exit 2; }
}

# The fixed list: what results/regenerate_all.sh and results/*/run.sh write, made small
# (Monte Carlos of 2-4 runs; the ring and its Monte Carlo whole: 25 s each).
commands() {
  # results/paper: the paper run in both contact modes, its figures and stills
  x run_paper        run scenarios/paper.toml --quiet --plot --out "$O/run_paper"
  x replay_paper     replay "$O/run_paper" --stills "$O/run_paper"
  x run_analytic     run scenarios/paper.toml --quiet --plot --contact analytic --out "$O/run_analytic"
  x run_paper_laws   run scenarios/paper.toml --quiet "${PAPER[@]}" --out "$O/run_paper_laws"
  x run_analytic_paper_laws run scenarios/paper.toml --quiet --contact analytic "${PAPER[@]}" \
                       --out "$O/run_analytic_paper_laws"
  x run_nominal      run scenarios/paper.toml --quiet --set model_error.enabled=false --out "$O/run_nominal"
  x run_position_ki2 run scenarios/paper.toml --quiet "${PAPER[@]}" --set controller.position_ki=2 \
                       --out "$O/run_position_ki2"
  x run_ke_engine    run scenarios/paper.toml --quiet --set ring.mount_stiffness_n_m=1e6 --out "$O/run_ke_engine"
  x run_ke_analytic  run scenarios/paper.toml --quiet --contact analytic --set analytic.ring.ke_n_m=1e6 \
                       --out "$O/run_ke_analytic"
  # README "Another erector": all seven joints free (the pseudo-inverse and null space)
  x run_redundant    run scenarios/paper.toml --quiet --set 'robot.locked_joints=[]' --out "$O/run_redundant"
  # faults (tests/faults.rs): F/T dropout, F/T bias step, encoder glitch together; tip retreat
  x run_faults       run scenarios/paper.toml --quiet --plot \
                       --set faults.ft_dropout.enabled=true \
                       --set faults.ft_bias_step.enabled=true --set 'faults.ft_bias_step.force_n=[0.0, 100.0, 0.0]' \
                       --set faults.encoder_glitch.enabled=true --out "$O/run_faults"
  x run_tip_retreat  run scenarios/paper.toml --quiet --set faults.tip_retreat.enabled=true \
                       --set sim.t_end_s=8 --out "$O/run_tip_retreat"
  # results/sensing and results/convergence: the ideal sensor, the compound collider
  x run_ideal_sensor run scenarios/paper.toml --quiet --set 'sensor.model="ideal"' --out "$O/run_ideal_sensor"
  x run_compound     run scenarios/paper.toml --quiet --set 'segment.collider="compound"' --out "$O/run_compound"
  x run_rate500      run scenarios/paper.toml --quiet --set controller.rate_hz=500 --set encoder.noise_qd=3e-4 \
                       --out "$O/run_rate500"
  # results/montecarlo: Fig. 12 from a Monte Carlo with traces
  x mc_traces        montecarlo scenarios/paper.toml --runs 4 --jobs 2 --quiet --traces --out "$O/mc_traces"
  x plot_mc          plot "$O/mc_traces"
  x mc_paper_laws    montecarlo scenarios/paper.toml --runs 2 --jobs 2 --quiet "${PAPER[@]}" --out "$O/mc_paper_laws"
  # shards and their merge (identical bytes to the unsharded batch by design)
  x mc_shard0        montecarlo scenarios/paper.toml --runs 4 --jobs 2 --quiet --shard 0/2 --out "$O/mc_shard0"
  x mc_shard1        montecarlo scenarios/paper.toml --runs 4 --jobs 2 --quiet --shard 1/2 --out "$O/mc_shard1"
  x mc_merge         merge "$O/mc_shard0" "$O/mc_shard1" --out "$O/mc_merge"
  # results/compare
  x compare          compare scenarios/paper.toml --quiet --plot --out "$O/compare"
  # results/sweep_*: a grid (25 points), Latin hypercubes (16 and 40), with the pass/fail maps;
  # results/convergence: a common-seeds sweep
  x sweep_grid       sweep scenarios/sweep_misalignment_slot.toml --jobs 2 --quiet --out "$O/sweep_grid"
  x plot_sweep_grid  plot "$O/sweep_grid"
  x sweep_lhs        sweep scenarios/sweep_segment_tolerances.toml --jobs 2 --quiet --out "$O/sweep_lhs"
  x plot_sweep_lhs   plot "$O/sweep_lhs"
  x sweep_variants   sweep scenarios/sweep_variants.toml --jobs 2 --quiet --out "$O/sweep_variants"
  x plot_sweep_variants plot "$O/sweep_variants"
  x sweep_ring_stiffness sweep results/convergence/ring_stiffness.toml --jobs 2 --quiet \
                       --out "$O/sweep_ring_stiffness"
  # results/ring: the default ring, a 2-ring Monte Carlo, a variant without alignment sensing,
  # a key inserted alone
  x ring             ring scenarios/ring.toml --quiet --out "$O/ring"
  x ring_mc          ring scenarios/ring.toml --quiet --runs 2 --jobs 2 --out "$O/ring_mc"
  x ring_no_alignment ring scenarios/ring.toml --quiet --set ring_build.alignment_hz=0.0 \
                       --out "$O/ring_no_alignment"
  x ring_key_only    ring scenarios/ring.toml --quiet --set 'ring_build.order=[0]' --set ring_build.prebuilt=true \
                       --out "$O/ring_key_only"
  # results/erector6: the second erector's run, figures, stills and a Monte Carlo
  x erector6         run scenarios/paper_erector6.toml --quiet --plot --out "$O/erector6"
  x replay_erector6  replay "$O/erector6" --stills "$O/erector6"
  x erector6_mc      montecarlo scenarios/paper_erector6.toml --runs 2 --jobs 2 --quiet --out "$O/erector6_mc"
  s inspect_erector.json  model inspect models/erector.urdf --json
  s inspect_erector6.json model inspect models/erector6.urdf --json
  # results/sensorless: its scenario, and the paper run closed on the observer
  x sensorless       run scenarios/paper_sensorless.toml --quiet --plot --out "$O/sensorless"
  x run_observer     run scenarios/paper.toml --quiet --set controller.force_source=observer \
                       --set controller.observer.gain_rad_s=50 --set cylinders.stiffness_n_m=3e5 \
                       --out "$O/run_observer"
  x sensorless_friction run scenarios/paper_sensorless.toml --quiet --set actuators.coulomb=0.01 \
                       --set actuators.coulomb_model_error=0.3 --set actuators.effort_noise=1e-3 \
                       --out "$O/sensorless_friction"
}

for side in base new; do
  if [ $side = base ]; then E=$BASE_BIN; else E=$NEW_BIN; fi
  O=$W/$side
  L=$W/logs/$side
  rm -rf "$O" "$L"
  mkdir -p "$O" "$L" || exit 2
  echo "same_outputs: $side: $E -> $O"
  t0=$SECONDS
  commands
  echo "same_outputs: $side: $((SECONDS - t0)) s"
done

python3 "$ROOT/tools/same_outputs.py" "$W/base" "$W/new"
