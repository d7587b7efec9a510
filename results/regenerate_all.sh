#!/usr/bin/env bash
# Regenerates every committed result (about 45 minutes on 2 cores, measured 39 without results/sensing (4): results/convergence/draws 12, results/sensorless 10; results/bench.md: tools/bench_tables.py). Traces are not kept.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release -q
E=./target/release/erector
PAPER="--set controller.dob_hz=0 --set controller.control_point=cog --set controller.impedance.p_li=500 --set controller.impedance.d_li=250"
bash results/paper/regenerate.sh
$E run --force scenarios/paper.toml --quiet --plot --out results/paper || [ $? -eq 1 ]
$E montecarlo --force scenarios/paper.toml --runs 50 --jobs 2 --quiet --out results/montecarlo || [ $? -eq 1 ]
$E montecarlo --force scenarios/paper.toml --runs 50 --jobs 2 --quiet $PAPER --out results/montecarlo_paper_laws || [ $? -eq 1 ]
$E montecarlo --force scenarios/paper.toml --runs 50 --jobs 2 --quiet $PAPER --set controller.laws.rz=position --out results/montecarlo_pitch_position || [ $? -eq 1 ]
tmp=$(mktemp -d)
$E montecarlo --force scenarios/paper.toml --runs 50 --jobs 2 --quiet --traces --out "$tmp" || [ $? -eq 1 ]
$E plot "$tmp" && cp "$tmp"/fig12_montecarlo.* results/montecarlo/ && rm -rf "$tmp"
$E compare --force scenarios/paper.toml --quiet --plot --out results/compare || [ $? -eq 1 ]
$E sweep --force scenarios/sweep_misalignment_slot.toml --jobs 2 --quiet --out results/sweep_misalignment_slot || [ $? -eq 1 ]
$E plot results/sweep_misalignment_slot
$E sweep --force scenarios/sweep_segment_tolerances.toml --jobs 2 --quiet --out results/sweep_segment_tolerances || [ $? -eq 1 ]
$E plot results/sweep_segment_tolerances
for v in sweep_variants sweep_variants_doi10k; do
  $E sweep --force scenarios/$v.toml --jobs 2 --quiet --out results/$v || [ $? -eq 1 ]
  $E plot results/$v
done
bash results/convergence/run.sh
bash results/convergence/run_draws.sh
bash results/sensing/run.sh
bash results/sensorless/run.sh
bash results/erector6/run.sh
bash results/ring/run.sh
find results -name trace.csv -delete
rm -f results/compare/compare.csv
python3 tools/readme_tables.py   # the number tables of the READMEs (their prose is by hand)
