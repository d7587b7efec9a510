#!/usr/bin/env bash
# The convergence study of the engine setting (issue 14): each discretization choice varied
# alone about scenarios/paper.toml, the same controller-model draw everywhere; then the
# contact-handling switches and the analytic contact law at the shipped setting. Writes
# results/convergence/<study>/ and README.md's tables (tools/convergence_table.py).
# About 10 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q
E=./target/release/erector
D=results/convergence
for s in pieces iterations dt contact_hz ring_stiffness recycle_distance; do
  $E sweep --force $D/$s.toml --jobs 2 --quiet --out $D/$s || [ $? -eq 1 ]
done
# the contact-handling switches, one run each (a sweep takes numbers only)
seed=$(sed -n 2p $D/pieces/runs.csv | cut -d, -f2)   # the sweeps' common draw
for v in "no_recycling:--set sim.contact_recycling=false" \
         "no_clustering:--set sim.contact_clustering=false" \
         "no_coherence:--set sim.contact_coherence=false" \
         "compound:--set segment.collider=compound" \
         "compound_edge_flags:--set segment.collider=compound_fixed_edges" \
         "compound_recycling_5cm:--set segment.collider=compound --set sim.contact_recycle_distance_m=0.05" \
         "analytic:--contact analytic" \
         "analytic_dt_0.5ms:--contact analytic --set sim.dt_s=0.0005"; do
  name=${v%%:*}; args=${v#*:}
  # shellcheck disable=SC2086
  $E run --force scenarios/paper.toml --quiet --seed "$seed" $args --out $D/switches/$name || [ $? -eq 1 ]
  rm -f $D/switches/$name/trace.csv
done
find $D -name trace.csv -delete
python3 tools/convergence_table.py
