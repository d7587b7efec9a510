#!/usr/bin/env bash
# Regenerates results/paper/: the reference run and its variants (traces are not committed).
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q
E=./target/release/erector
# the paper's controller exactly (§3.7), against paper.toml's additions
PAPER="--set controller.dob_hz=0 --set controller.control_point=cog --set controller.impedance.p_li=500 --set controller.impedance.d_li=250"
$E run --force scenarios/paper.toml --quiet --out results/paper || [ $? -eq 1 ]                                  # engine, perturbed (reference)
$E run --force scenarios/paper.toml --quiet --contact analytic --out results/paper/analytic || [ $? -eq 1 ]
$E run --force scenarios/paper.toml --quiet --set model_error.enabled=false --out results/paper/engine_nominal || [ $? -eq 1 ]
$E run --force scenarios/paper.toml --quiet --contact analytic --set model_error.enabled=false --out results/paper/analytic_nominal || [ $? -eq 1 ]
$E run --force scenarios/paper.toml --quiet $PAPER --out results/paper/engine_paper_laws || [ $? -eq 1 ]
$E run --force scenarios/paper.toml --quiet --contact analytic $PAPER --out results/paper/analytic_paper_laws || [ $? -eq 1 ]
$E run --force scenarios/paper.toml --quiet $PAPER --set controller.position_ki=2 --out results/paper/engine_position_ki2 || [ $? -eq 1 ]
# ring-face stiffness sensitivity (both contact modes, perturbed model)
for ke in 2.5e5 5e5 1e6 2e6 5e6; do
  $E run --force scenarios/paper.toml --quiet --set ring.mount_stiffness_n_m=$ke --out results/paper/ke/engine_$ke || [ $? -eq 1 ]
  $E run --force scenarios/paper.toml --quiet --contact analytic --set analytic.ring.ke_n_m=$ke --out results/paper/ke/analytic_$ke || [ $? -eq 1 ]
done
$E replay results/paper --stills results/paper                               # replay_{free,tips,ring}.png
find results/paper -name trace.csv -delete
