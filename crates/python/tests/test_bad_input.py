"""Issue 32: bad input from Python is one Python exception each, naming what is wrong; the
process never aborts."""
import subprocess

import numpy as np
import pytest

import erector
from conftest import PAPER


@pytest.fixture(scope="module")
def sim():
    return erector.Simulation(erector.load(PAPER, set={"sim.t_end_s": 0.05}), trace=False)


def test_wrong_shape(sim):
    with pytest.raises(ValueError, match=r"shape \(7,\).*\(6,\)"):
        sim.step(np.zeros(6))
    with pytest.raises(ValueError, match="shape"):
        sim.step(np.zeros((7, 1)))
    with pytest.raises(ValueError, match="7 values"):
        sim.step([0.0] * 8)


def test_wrong_dtype_or_type(sim):
    with pytest.raises(TypeError, match="float64.*int64"):
        sim.step(np.zeros(7, dtype=np.int64))
    with pytest.raises(TypeError, match="float64.*float32"):
        sim.step(np.zeros(7, dtype=np.float32))
    with pytest.raises(TypeError, match="str"):
        sim.step("efforts")


def test_non_finite_efforts(sim):
    tau = sim.builtin_efforts()
    tau[3] = np.nan
    with pytest.raises(ValueError, match=r"tau\[3\] \(q3_slide\) is NaN.*finite"):
        sim.step(tau)
    tau[3] = np.inf
    with pytest.raises(ValueError, match="finite"):
        sim.step(tau)
    # nothing was stepped: the sample is still the first
    assert sim.t == 0.0 and not sim.done


def test_stepping_a_finished_simulation():
    sim = erector.Simulation(erector.load(PAPER, set={"sim.t_end_s": 0.01}), trace=False)
    while sim.step():
        pass
    assert sim.done
    with pytest.raises(erector.SimulationDone, match="has ended"):
        sim.step()
    with pytest.raises(RuntimeError):
        sim.builtin_efforts()
    assert sim.summary()["steps"] == 10


def test_no_controller_no_builtin_efforts():
    sim = erector.Simulation(erector.load(PAPER, set={"sim.t_end_s": 0.01}), controller=None)
    with pytest.raises(RuntimeError, match="no controller"):
        sim.builtin_efforts()
    with pytest.raises(ValueError, match="controller must be"):
        erector.Simulation(erector.load(PAPER, set={"sim.t_end_s": 0.01}), controller="pid")


def test_model_bad_frame_and_q(sim):
    q = np.zeros(7)
    with pytest.raises(ValueError, match="no frame 'nope'|no frame \"nope\""):
        sim.model.jacobian(q, "nope")
    with pytest.raises(ValueError, match=r"q must have shape \(7,\)"):
        sim.model.gravity(np.zeros(3))


def test_unknown_key_is_the_cli_message(cli):
    with pytest.raises(erector.ScenarioError) as e:
        erector.load(PAPER, set={"robot.q0_radd": 1.0})
    assert isinstance(e.value, ValueError)
    assert e.value.key == "robot.q0_radd" and e.value.kind == "scenario"
    assert "did you mean `robot.q0_rad`" in str(e.value)
    r = subprocess.run(
        [cli, "check", str(PAPER), "--set", "robot.q0_radd=1.0"], capture_output=True, text=True
    )
    assert r.returncode == 2
    assert r.stderr.strip() == f"error: {e.value}"


def test_bad_values_name_their_key():
    with pytest.raises(erector.ScenarioError) as e:
        erector.load(PAPER, set={"segment.pieces": 0})
    assert e.value.key == "segment.pieces", str(e.value)
    with pytest.raises(erector.ScenarioError) as e:
        erector.load(PAPER, set={"robot.segment_link": "nope"})
    assert e.value.key == "robot.segment_link" and e.value.kind == "setup", str(e.value)
    with pytest.raises(erector.ScenarioError) as e:
        erector.load(PAPER.parent / "no_such.toml")
    assert e.value.key is None and "cannot read the file" in str(e.value)
    with pytest.raises(ValueError, match="at least one run"):
        erector.montecarlo(erector.load(PAPER, set={"sim.t_end_s": 0.01}), runs=0)


def test_ctrl_c_stops_a_batch_with_keyboard_interrupt():
    """The GIL is released while a batch runs, and Ctrl-C still stops it (KeyboardInterrupt
    once the runs in flight have stopped at their next sample)."""
    import signal
    import sys
    import time

    code = (
        "import signal, time, erector\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
        f"sc = erector.load({str(PAPER)!r})\n"
        "print('ready', flush=True)\n"
        "t = time.time()\n"
        "try:\n"
        "    erector.montecarlo(sc, runs=16, jobs=2)\n"
        "    print('finished')\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', round(time.time() - t, 2))\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "ready"
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 0 and out.startswith("interrupted"), out
