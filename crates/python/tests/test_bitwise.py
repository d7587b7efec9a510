"""Issue 32: a run stepped from Python with the built-in controller's efforts is the CLI's
run, bit for bit: the same trace as `erector.run` and as `erector run`'s trace.csv."""
import json
import subprocess

import numpy as np
import pytest

import erector
from conftest import PAPER


def read_csv_trace(path):
    """trace.csv as {column: array}: numbers parsed with float() (the writer's shortest
    round-trip form gives back the same float64), `mode` as strings."""
    with open(path) as f:
        header = f.readline().rstrip("\n").split(",")
        cells = [line.rstrip("\n").split(",") for line in f]
    cols = list(zip(*cells))
    return {
        n: np.array(c) if n == "mode" else np.array([float(x) for x in c], dtype=np.float64)
        for n, c in zip(header, cols)
    }


def assert_same_columns(a, b, names, what):
    for n in names:
        if n == "mode":
            assert np.array_equal(np.asarray(a[n]), np.asarray(b[n])), f"{what}: mode differs"
        else:
            assert np.array_equal(a[n], b[n], equal_nan=True), f"{what}: column {n} differs"


def test_stepping_with_builtin_efforts_is_the_cli_run(cli, tmp_path):
    sc = erector.load(PAPER)
    summary, trace = erector.run(sc)
    assert summary["pass"], summary["stop_reason"]

    sim = erector.Simulation(sc)
    periods = 0
    while not sim.done:
        sim.step(sim.builtin_efforts())
        periods += 1
    stepped = sim.trace()
    assert stepped.dtype == trace.dtype and len(stepped) == len(trace) == periods
    # bit for bit between the two in-memory traces (NaNs and signed zeros included)
    for n in trace.dtype.names:
        if n != "mode":
            assert np.array_equal(stepped[n].view(np.uint64), trace[n].view(np.uint64)), n
    assert_same_columns(stepped, trace, trace.dtype.names, "step vs run")
    s2 = sim.summary()
    for s in (summary, s2):
        s.pop("wall_s")
    assert s2 == summary

    out = tmp_path / "paper"
    r = subprocess.run([cli, "run", str(PAPER), "--out", str(out), "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    csv = read_csv_trace(out / "trace.csv")
    assert list(csv) == list(trace.dtype.names)
    assert_same_columns(csv, trace, trace.dtype.names, "trace.csv vs erector.run")
    on_disk = json.loads((out / "summary.json").read_text())
    on_disk.pop("wall_s")
    assert on_disk == summary


def test_run_writes_the_cli_run_directory_only_when_asked(cli, tmp_path):
    sc = erector.load(PAPER, set={"sim.t_end_s": 2.0})
    summary, trace = erector.run(sc, out=tmp_path / "py")
    assert (tmp_path / "py" / "summary.json").is_file()
    r = subprocess.run(
        [cli, "run", str(PAPER), "--set", "sim.t_end_s=2.0", "--out", str(tmp_path / "cli"), "--quiet"],
        capture_output=True, text=True,
    )
    assert r.returncode in (0, 1), r.stderr
    for name in ("trace.csv",):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    a = json.loads((tmp_path / "py" / "summary.json").read_text())
    b = json.loads((tmp_path / "cli" / "summary.json").read_text())
    a.pop("wall_s"), b.pop("wall_s")
    assert a == b
    assert len(trace) == summary["trace_rows"] and trace.columns[:2] == ("t_s", "mode")


def test_to_pandas():
    pd = pytest.importorskip("pandas")
    _, trace = erector.run(erector.load(PAPER, set={"sim.t_end_s": 0.1}))
    df = trace.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == list(trace.columns)


def test_montecarlo_rows_are_runs_of_their_seeds():
    sc = erector.load(PAPER, set={"sim.t_end_s": 3.0})
    table = erector.montecarlo(sc, runs=2, jobs=2)
    assert list(table["index"]) == [0, 1]
    for row in table:
        s, _ = erector.run(erector.load(PAPER, set={"sim.t_end_s": 3.0}, seed=int(row["seed"])))
        assert row["stable"] == s["stable"] and row["pass"] == s["pass"]
        assert row["face_angle_final_rad"] == s["face_angle_final_rad"]
