"""Python overhead of the erector package (issue 32), measured, not a test.

    python tools/bench_python.py [SCENARIO]    # with the wheel installed (tools/ci_python.sh)

Prints the whole run from Python (`erector.run`) against the CLI (`erector run --quiet`,
ERECTOR_BIN or target/release/erector), and the cost of one controller period driven from
Python: `step()` (the built-in controller), `step(sim.builtin_efforts())`, and a user loop
`step(law(measurements()))` with a zero-cost law, each against the Rust loop's own period
(`erector.run`'s wall time over its periods). The best of `REPEAT` rounds each.
"""
import os
import pathlib
import subprocess
import sys
import time

import numpy as np

import erector

ROOT = pathlib.Path(__file__).resolve().parents[1]
REPEAT = 3


def best(f):
    return min(f() for _ in range(REPEAT))


def loop(sc, body, trace=True):
    def once():
        sim = erector.Simulation(sc, trace=trace)
        t = time.perf_counter()
        n = body(sim)
        return (time.perf_counter() - t) / n
    return best(once)


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "scenarios" / "paper.toml")
    sc = erector.load(path)
    exe = os.environ.get("ERECTOR_BIN") or str(
        pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "release" / "erector")

    def cli():
        t = time.perf_counter()
        subprocess.run([exe, "run", path, "--out", "/tmp/erector-bench-py", "--quiet", "--force"], check=False)
        return time.perf_counter() - t

    def py_run():
        t = time.perf_counter()
        s, trace = erector.run(sc)
        py_run.rows = len(trace)
        return time.perf_counter() - t

    t_cli, t_run = best(cli), best(py_run)
    periods = py_run.rows
    print(f"{sc.name}: {periods} controller periods")
    print(f"  erector run (CLI, trace.csv written):  {t_cli:.3f} s")
    print(f"  erector.run (in memory):               {t_run:.3f} s ({100 * (t_run / t_cli - 1):+.1f}% of the CLI)")
    rust = t_run / periods

    def builtin(sim):
        n = 0
        while sim.step():
            n += 1
        return n + 1

    def efforts(sim):
        n = 0
        while not sim.done:
            sim.step(sim.builtin_efforts())
            n += 1
        return n

    def user(sim):
        n = 0
        while not sim.done:
            m = sim.measurements()
            tau = sim.builtin_efforts()  # stands for a law that costs nothing
            sim.step(tau)
            n += 1
        return n

    print(f"  Rust loop per period (erector.run):    {1e6 * rust:.2f} us")
    for name, body in (("step()", builtin), ("step(sim.builtin_efforts())", efforts),
                       ("measurements() + builtin_efforts() + step(tau)", user)):
        per = loop(sc, body)
        print(f"  {name:46s} {1e6 * per:.2f} us per period, {1e6 * (per - rust):+.2f} us over Rust")
    sim = erector.Simulation(sc)
    for name, f in (("measurements()", sim.measurements), ("builtin_efforts() (cached)", sim.builtin_efforts),
                    ("truth()", sim.truth), ("summary()", sim.summary)):
        n = 20000 if name != "summary()" else 2000
        t = time.perf_counter()
        for _ in range(n):
            f()
        print(f"  {name:46s} {1e6 * (time.perf_counter() - t) / n:.2f} us per call")
    q = np.zeros(sc.nq)
    for name, f in (("model.gravity(q)", lambda: sim.model.gravity(q)),
                    ("model.jacobian(q)", lambda: sim.model.jacobian(q))):
        t = time.perf_counter()
        for _ in range(20000):
            f()
        print(f"  {name:46s} {1e6 * (time.perf_counter() - t) / 20000:.2f} us per call")


if __name__ == "__main__":
    main()
