"""Issue 32: a controller written in Python places the paper's segment (every criterion)."""
import numpy as np

import erector
from conftest import PAPER
from face_impedance import FaceImpedance


def test_a_python_controller_places_the_segment():
    sc = erector.load(PAPER)
    sim = erector.Simulation(sc, controller=None, trace=False)
    law = FaceImpedance(sim)
    while not sim.done:
        sim.step(law(sim.measurements()))
    s = sim.summary()
    print(
        f"face angle {s['face_angle_final_rad']:.3e} rad, gap {s['face_gap_final_m']:.3e} m, "
        f"in-plane {s['inplane_error_final_m']:.3e} m, push RMS {s['force_y_push_rms_error_n']} N, "
        f"hold RMS {s['force_y_hold_rms_error_n']} N, flush at {s['t_aligned_s']} s"
    )
    failing = [c["name"] for c in s["criteria"] if not c["pass"]]
    assert s["pass"], f"the Python controller fails: {failing}"


def test_the_model_is_the_controllers():
    sim = erector.Simulation(erector.load(PAPER), controller=None, trace=False)
    m, q = sim.model, sim.measurements()["q"]
    assert m.jacobian(q).shape == (6, sim.nq) and m.mass_matrix(q).shape == (sim.nq, sim.nq)
    p, r = m.frame_pose(q, "segment")
    assert p.shape == (3,) and np.allclose(r @ r.T, np.eye(3))
    # the controller's kinematics put the segment about where the truth has it
    assert np.linalg.norm(p - sim.truth()["segment_p_W"]) < 0.05
    g = m.gravity(q)
    assert g.shape == (sim.nq,) and np.all(np.isfinite(g))
