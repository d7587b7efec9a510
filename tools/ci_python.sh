#!/usr/bin/env bash
# The Python package's CI step (issue 32): builds the `erector` wheel with maturin in the
# shared Cargo target dir, installs it into a venv with numpy, pytest, gymnasium and pandas
# (from PyPI; pandas for `to_pandas`, whose test was skipped without it), builds the CLI the
# tests compare with (cached after the core tests) and runs the package's pytest tests
# (crates/python/tests), printing pytest's summary line. Exit code: pytest's.
#
#   bash tools/ci_python.sh            # CARGO_TARGET_DIR, else ./target
#   ERECTOR_PY_VENV=/tmp/v bash tools/ci_python.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
target=${CARGO_TARGET_DIR:-$root/target}
venv=${ERECTOR_PY_VENV:-$target/py-venv}
python=${PYTHON:-python3}

if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
"$venv/bin/pip" install --quiet --disable-pip-version-check maturin numpy pytest gymnasium pandas

cd "$root"
cargo build --release --quiet --bin erector
wheels="$target/wheels-python"
rm -rf "$wheels"
"$venv/bin/maturin" build --release --quiet -m crates/python/Cargo.toml -o "$wheels"
"$venv/bin/pip" install --quiet --disable-pip-version-check --force-reinstall --no-deps "$wheels"/erector-*.whl

cd "$root/crates/python"
ERECTOR_BIN="$target/release/erector" "$venv/bin/python" -m pytest -p no:cacheprovider -q tests
