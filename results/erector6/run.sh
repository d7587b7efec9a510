#!/usr/bin/env bash
# Issue 17: the paper placement and a 50-run Monte Carlo (the paper's 10%/1% model error)
# with the second erector (models/erector6.urdf), beside the first's committed results
# (results/paper, results/montecarlo). About 2 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q
E=./target/release/erector
D=results/erector6
$E run --force scenarios/paper_erector6.toml --quiet --plot --out $D/paper || [ $? -eq 1 ]
$E replay $D/paper --stills $D/paper
$E montecarlo --force scenarios/paper_erector6.toml --runs 50 --jobs 2 --quiet --out $D/montecarlo || [ $? -eq 1 ]
# the first erector's paper trace (results/paper keeps no trace) for the joints' peak efforts
tmp=$(mktemp -d)
$E run --force scenarios/paper.toml --quiet --out $tmp/paper || [ $? -eq 1 ]
$E model inspect models/erector.urdf > $tmp/inspect_erector.txt
$E model inspect models/erector6.urdf > $tmp/inspect_erector6.txt
python3 $D/tables.py $tmp > $D/tables.md
rm -rf $tmp $D/paper/trace.csv
