"""Shared fixtures of the erector Python package's tests: the repository's paths and the
`erector` command line (ERECTOR_BIN, else the release build in CARGO_TARGET_DIR or target/)."""
import os
import pathlib
import shutil

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
PAPER = ROOT / "scenarios" / "paper.toml"


def erector_bin():
    """The CLI binary to compare with, or None."""
    env = os.environ.get("ERECTOR_BIN")
    if env:
        return env
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    for p in (target / "release" / "erector", ROOT / "target" / "release" / "erector"):
        if p.is_file():
            return str(p)
    return shutil.which("erector")


@pytest.fixture(scope="session")
def cli():
    b = erector_bin()
    if b is None:
        pytest.skip("no erector binary (set ERECTOR_BIN, or cargo build --release)")
    return b
