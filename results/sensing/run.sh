#!/usr/bin/env bash
# results/sensing/: the flange F/T sensor against the ideal one (issue 15). Single runs at the
# slots 0, 90 and 180 degrees (q0) with three sensors and two controllers, and 50-run Monte
# Carlos of the paper run. About 4 minutes on 2 cores. Traces are not kept.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q
E=./target/release/erector
D=results/sensing
PAPER="--set controller.dob_hz=0 --set controller.control_point=cog --set controller.impedance.p_li=500 --set controller.impedance.d_li=250"
declare -A SENSOR=(
  [ideal]="--set sensor.model=\"ideal\""
  [flange_tare]=""
  [flange_notare]="--set sensor.tare=false"
)
for ctrl in ours paper; do
  c=""; [ "$ctrl" = paper ] && c="$PAPER"
  for s in ideal flange_tare flange_notare; do
    for q0 in 0 1.5707963267948966 3.141592653589793; do
      deg=$(python3 -c "print(round($q0*180/3.141592653589793))")
      $E run --force scenarios/paper.toml --quiet $c ${SENSOR[$s]} --set robot.q0_rad=$q0 \
        --out $D/runs/${ctrl}_${s}_q${deg} || [ $? -eq 1 ]
    done
    $E montecarlo --force scenarios/paper.toml --runs 50 --jobs 2 --quiet $c ${SENSOR[$s]} \
      --out $D/mc_${ctrl}_${s} || [ $? -eq 1 ]
  done
done
# robustness of the compensation (our controller, slot 0): what it differentiates and filters
declare -A ROB=(
  [rate500]="--set controller.rate_hz=500"
  [lowpass30]="--set sensor.lowpass_hz=30"
  [noise_qd_1e-4]="--set encoder.noise_qd=1e-4"
  [noise_qd_3e-4]="--set encoder.noise_qd=3e-4"
  [noise_qd_1e-3]="--set encoder.noise_qd=1e-3"
  [no_inertia]="--set sensor.compensate_inertia=false"
  [no_identification]="--set sensor.identify_mass=false"
)
for r in "${!ROB[@]}"; do
  for s in ideal flange_tare; do
    $E run --force scenarios/paper.toml --quiet ${SENSOR[$s]} ${ROB[$r]} --out $D/robust/${s}_${r} || [ $? -eq 1 ]
  done
done
find $D -name trace.csv -delete
python3 $D/tables.py > $D/tables.md
