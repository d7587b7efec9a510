#!/usr/bin/env bash
# The convergence study over model draws (issue 30): every numerical setting of the study
# applied to the same 50 controller-model draws (Monte Carlo batch seed 1, the draws of
# results/montecarlo/), and the hold at every pair of plant step and controller rate that
# divides on the first 20 of them. Writes results/convergence/draws/<setting>/runs.csv, then
# the tables of results/convergence/draws/README.md (tools/convergence_draws.py).
# About 12 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q
E=./target/release/erector
D=results/convergence/draws
P=scenarios/paper.toml
mc() { # name runs sets...
  local name=$1 runs=$2; shift 2
  local sets=()
  for s in "$@"; do sets+=(--set "$s"); done
  $E montecarlo $P --seed 1 --runs "$runs" --jobs 2 --quiet --force --out "$D/$name" "${sets[@]}" || [ $? -eq 1 ]
}
# each numerical choice alone, and the finest of them together (the reference)
mc shipped 50
mc dt_0.5ms 50 sim.dt_s=0.0005
mc dt_0.25ms 50 sim.dt_s=0.00025
mc iterations_2 50 sim.solver_iterations=2
mc iterations_4 50 sim.solver_iterations=4
mc recycle_0.5mm 50 sim.contact_recycle_distance_m=0.0005
mc no_recycling 50 sim.contact_recycling=false
mc facets_16 50 segment.pieces=16
mc finest 50 sim.dt_s=0.00025 sim.solver_iterations=4 sim.contact_recycling=false
# the hold at each (plant step, controller rate) that divides: 20 draws each
for dt in 0.001 0.0005 0.00025; do
  for hz in 500 1000 2000; do
    ratio=$(python3 -c "r = 1 / ($hz * $dt); print(int(abs(r - round(r)) < 1e-9 and r >= 1))")
    [ "$ratio" = 1 ] || continue
    mc "hold_dt${dt}_${hz}hz" 20 "sim.dt_s=$dt" "controller.rate_hz=$hz"
  done
done
# the issue's other batch: seed 11's 50 draws at the shipped setting
$E montecarlo $P --seed 11 --runs 50 --jobs 2 --quiet --force --out $D/seed11 || [ $? -eq 1 ]
python3 tools/convergence_draws.py
