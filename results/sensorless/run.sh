#!/usr/bin/env bash
# Issue 16: the momentum observer's estimate beside the F/T sensor (open loop: the laws
# close on the F/T, the estimate is only recorded) and the placement closed on the estimate
# (controller.force_source = observer), at observer gains 5-200 rad/s, with the paper's
# 10%/1% model error and with the nominal model; the tips' stiffness; 50-run Monte Carlos
# over the force law's gains and the observer's; scenarios/paper_sensorless.toml against
# friction, effort noise, no tare, stiff tips and the slots. About 15 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q
E=./target/release/erector
D=results/sensorless
rm -rf $D/runs
for model in paper nominal; do
  m=""; [ "$model" = nominal ] && m="--set model_error.enabled=false"
  for k in 5 20 50 200; do
    for src in ft observer; do
      $E run --force scenarios/paper.toml --quiet $m --set controller.observer.gain_rad_s=$k \
        --set controller.force_source=$src --out $D/runs/${src}_${model}_k$k || [ $? -eq 1 ]
    done
  done
done
# the tips' oil-column stiffness (default 2e7 N/m): the push closed on the estimate
for st in 1e5 3e5 1e6 2e7; do
  for src in ft observer; do
    $E run --force scenarios/paper.toml --quiet --set controller.observer.gain_rad_s=50 \
      --set controller.force_source=$src --set cylinders.stiffness_n_m=$st \
      --out $D/runs/stiff_${src}_$st || [ $? -eq 1 ]
  done
done
# 50-run Monte Carlo with the paper's model error, compliant tips (3e5 N/m)
for src in ft observer; do
  $E montecarlo --force scenarios/paper.toml --runs 50 --jobs 2 --quiet \
    --set controller.observer.gain_rad_s=50 --set controller.force_source=$src \
    --set cylinders.stiffness_n_m=3e5 --out $D/mc_${src}_3e5 || [ $? -eq 1 ]
done
# the force law's outer gains (p_f = p_i) and the observer's gain, closed on the estimate
mc() { out=$1; shift; $E montecarlo --force scenarios/paper.toml --runs 50 --jobs 2 --quiet \
  --set cylinders.stiffness_n_m=3e5 "$@" --out $D/$out || [ $? -eq 1 ]; }
for pf in 2e-3 1e-3 5e-4; do
  mc mc_observer_k50_pf$pf --set controller.force_source=observer \
    --set controller.observer.gain_rad_s=50 --set controller.force.p_f=$pf --set controller.force.p_i=$pf
done
for k in 20 100; do
  mc mc_observer_k${k}_pf1e-3 --set controller.force_source=observer \
    --set controller.observer.gain_rad_s=$k --set controller.force.p_f=1e-3 --set controller.force.p_i=1e-3
done
# scenarios/paper_sensorless.toml's gains on the F/T, and the paper's own laws on the estimate
mc mc_ft_k100_pf1e-3 --set controller.force_source=ft \
  --set controller.observer.gain_rad_s=100 --set controller.force.p_f=1e-3 --set controller.force.p_i=1e-3
PAPER="--set controller.dob_hz=0 --set controller.control_point=cog --set controller.impedance.p_li=500 --set controller.impedance.d_li=250"
$E montecarlo --force scenarios/paper_sensorless.toml --runs 50 --jobs 2 --quiet $PAPER \
  --out $D/mc_sensorless_paper_laws || [ $? -eq 1 ]
# the controller model's task-space inertia error per run, beside the verdicts
cargo run --release -q --example task_inertia_error -- scenarios/paper.toml \
  $D/mc_observer_3e5/runs.csv > $D/task_inertia_error.csv
# scenarios/paper_sensorless.toml against what it does not know
v() { tag=$1; shift; $E run --force scenarios/paper_sensorless.toml --quiet "$@" \
  --out $D/runs/sl_$tag || [ $? -eq 1 ]; }
v base
v nominal --set model_error.enabled=false
v notare --set controller.observer.tare=false
v notare_nominal --set controller.observer.tare=false --set model_error.enabled=false
v coulomb1 --set actuators.coulomb=0.01
v coulomb1_err30 --set actuators.coulomb=0.01 --set actuators.coulomb_model_error=0.3
v coulomb1_err90 --set actuators.coulomb=0.01 --set actuators.coulomb_model_error=0.9
v coulomb3_err30 --set actuators.coulomb=0.03 --set actuators.coulomb_model_error=0.3
v viscous30 --set actuators.viscous_error=0.3
v noise1e-3 --set actuators.effort_noise=1e-3
v noise1e-2 --set actuators.effort_noise=1e-2
v resolution1e-3 --set actuators.effort_resolution=1e-3
v offset1e-2 --set actuators.effort_offset=1e-2
v tips1e6 --set cylinders.stiffness_n_m=1e6
v tips2e7 --set cylinders.stiffness_n_m=2e7
for q in 0.7853981633974483 1.5707963267948966 2.356194490192345 3.141592653589793; do
  v slot$q --set robot.q0_rad=$q
done
python3 $D/tables.py > $D/tables.md
find $D/runs -name trace.csv -delete
