#!/usr/bin/env bash
# Issue 16 (in progress): the momentum observer's estimate beside the F/T sensor (open loop:
# the laws close on the F/T, the estimate is only recorded) and the placement closed on the
# estimate (controller.force_source = observer), at observer gains 5-200 rad/s, with the
# paper's 10%/1% model error and with the nominal model; the tips' stiffness; a 50-run
# Monte Carlo on each source with compliant tips. About 1.5 minutes on 2 cores.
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
python3 $D/tables.py > $D/tables.md
find $D/runs -name trace.csv -delete
