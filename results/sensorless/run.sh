#!/usr/bin/env bash
# Issue 16 (in progress): the momentum observer's estimate beside the F/T sensor (open loop:
# the laws close on the F/T, the estimate is only recorded) and the placement closed on the
# estimate (controller.force_source = observer), at observer gains 5-200 rad/s, with the
# paper's 10%/1% model error and with the nominal model. About 1 minute on 2 cores.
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
python3 $D/tables.py > $D/tables.md
find $D/runs -name trace.csv -delete
