#!/usr/bin/env python3
"""Side by side with MuJoCo (issue 22): the same URDF and an equivalent scene, timed in the
same process run as `erector bench`, and the batch throughput of `erector montecarlo` and
`erector sweep` on 1 and 2 cores.

MuJoCo is never a dependency of the Rust build or of `cargo test`: this tool is run by hand,
in a virtual environment of its own:

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install mujoco numpy
    cargo build --release
    /tmp/venv/bin/python tools/mujoco_bench.py [--erector target/release/erector]

Run from the crate root. Writes results/bench_mujoco.json and results/bench_mujoco_scene.xml
(the MuJoCo scene as compiled, for a reader to judge the equivalence) and prints the
Markdown tables of results/bench.md's section "Side by side with MuJoCo". Takes about
2 minutes on 2 quiet cores (two thirds of it the batches).

What each side simulates (the equivalence, stated again in results/bench.md):
- the arm: models/erector.urdf compiled by MuJoCo's own URDF compiler (its mass matrix and
  gravity are checked against `erector model inspect` at q = 0 before anything is timed);
  q0 (the spine) is removed in the timed models, as erector locks it (its rapier multibody
  has the six free joints), and static links are fused into their parents, as erector's
  loader merges them (MuJoCo's URDF default; fewer bodies only helps MuJoCo).
- the segment: 8 boxes along the arc of the sector (r1 2.35, r2 2.50, 44 deg, width 1 m;
  each box one eighth of the arc, the mean-radius chord long, 0.15 m thick, massless: the
  segment link keeps the URDF's 1200 kg inertia), erector's collider a closed triangle mesh
  with 8 facets along each arc.
- the ring face: one box behind the tilted face (0.05 rad about C.x, first touch after
  0.25 m of travel, placed by the same construction as crates/core/src/scene/mod.rs `ring`), on an axial
  slide with erector's mount (5 kg, 1e6 N/m, 1e4 N s/m); erector's ring is the compound of
  the eight ring segments' convex hulls on the same mount.
- the thrust cylinders: the two acting tips as 20 kg balls of radius 0.05 m on axial slides
  with a position servo of erector's oil column (2e7 N/m, 2e4 N s/m, limited to 700 N), the
  14 idle tips as fixed balls; erector's are the same balls on prismatic joints with
  force-limited motors.
- the arm is held by position servos on its six joints (40 rad/s, damping ratio 1) with
  gravity compensation (MuJoCo has no controller here; in contact the slide is commanded
  2 mm into the ring); erector's loop runs its controller, sensors and contact probes.
- contact: frictionless (condim 1; erector's friction coefficient is 0), the same collision
  filter (robot against ring and tips, segment against ring and tips, nothing else).
- solver: MuJoCo's defaults (Newton, at most 100 iterations, tolerance 1e-8, Euler; the
  friction cone does not matter without friction), dt = 1 ms; erector: rapier's
  soft-constraint solver with one iteration (`sim.solver_iterations = 1`), dt = 1 ms,
  contact recycling within 2 mm.
"""
import argparse
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import mujoco
import numpy as np

URDF = "models/erector.urdf"
PAPER = "scenarios/paper.toml"
SWEEP = "scenarios/sweep_misalignment_slot.toml"

# the paper scene (scenarios/paper.toml and the defaults of crates/core/src/scenario/)
R1, R2, PHI, W = 2.35, 2.50, math.radians(44.0), 1.0
PIECES = 8
RING_FACE_Y, RING_ROT_X = 0.25, 0.05
RING_MASS, RING_K, RING_C = 5.0, 1.0e6, 1.0e4
CYL_COUNT, CYL_ANGLE0, CYL_GAP = 16, math.radians(11.25), 0.375
TIP_R, TIP_MASS, TIP_K, TIP_C, TIP_FMAX, STROKE = 0.05, 20.0, 2.0e7, 2.0e4, 700.0, 1.0
DT = 1e-3


def sh(args):
    r = subprocess.run(args, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"{' '.join(args)} exited {r.returncode}: {r.stderr}")
    return r


def x_c():
    """The sector's centre of gravity from the tunnel axis (crates/core/src/scene/sector.rs)."""
    h = PHI / 2
    return 2 / 3 * (R2**3 - R1**3) / (R2**2 - R1**2) * math.sin(h) / h


def around(theta):
    """The direction of angle theta around the tunnel from the crown (crates/core/src/scene/mod.rs)."""
    return np.array([math.sin(theta), 0.0, math.cos(theta)])


def quat_axis(axis, angle):
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    return np.concatenate([[math.cos(angle / 2)], a * math.sin(angle / 2)])


def ring_pose():
    """The ring frame R in W (crates/core/src/scene/mod.rs `ring`, q0 = 0, no C.z turn or radial
    offset): turned about C.x through the slot centre on the face, then shifted along W.y so
    that the first leading-face corner to touch has 0.25 m to travel. The segment's start
    pose is the URDF's at q = 0: leading face at y = 0."""
    cx = around(0.0)
    r_mean = (R1 + R2) / 2
    q = quat_axis(cx, RING_ROT_X)
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, q)
    rot = rot.reshape(3, 3)
    p0 = cx * r_mean
    t0 = p0 - rot @ p0
    n = rot @ np.array([0.0, 1.0, 0.0])
    corners = [np.array([-r * math.sin(t), 0.0, r * math.cos(t)])
               for r in (R1, R2) for t in (-PHI / 2, PHI / 2)]
    travel = min(n @ (t0 - c) / n[1] for c in corners)
    pos = t0 + np.array([0.0, (RING_FACE_Y - 0.0) - travel, 0.0])
    return pos, q, rot, n


def urdf_spec(fuse):
    """models/erector.urdf through MuJoCo's URDF compiler (static links kept as bodies, so
    that the segment body can carry its boxes; fused at compile time when `fuse`)."""
    text = open(URDF).read().replace(
        '<robot name="erector">',
        '<robot name="erector"><mujoco><compiler fusestatic="false" '
        'discardvisual="false" balanceinertia="false"/></mujoco>', 1)
    spec = mujoco.MjSpec.from_string(text)
    spec.option.timestep = DT
    spec.compiler.fusestatic = fuse
    return spec


def check_model(erector):
    """The 7-joint model at q = 0 against the controller model's D(q) and phi(q)."""
    m = urdf_spec(False).compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    M = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, d, M)
    r = sh([erector, "model", "inspect", URDF, "--json"])
    ins = json.loads(r.stdout)
    D = np.array(ins["mass_matrix"])
    phi = np.array(ins["gravity"])
    return {
        "joints": ins["joint_names"],
        "mass_matrix_max_abs_diff": float(np.abs(M - D).max()),
        "mass_matrix_max_rel_diff": float(np.abs(M - D).max() / np.abs(D).max()),
        "gravity_max_abs_diff": float(np.abs(d.qfrc_bias - phi).max()),
        "gravity_max_rel_diff": float(np.abs(d.qfrc_bias - phi).max() / np.abs(phi).max()),
    }


def filter_robot(spec):
    """erector's collision groups: robot and segment geoms collide with the ring and the
    tips only (contype 1, conaffinity 0; ring and tips: contype 0, conaffinity 1)."""
    for g in spec.geoms:
        g.contype, g.conaffinity, g.condim = 1, 0, 1


def arm_alone(seven=False):
    """The arm alone, no scene, no gravity (as `erector bench`'s plant_step_arm_only)."""
    spec = urdf_spec(True)
    if not seven:
        spec.delete(spec.joint("q0_spine"))
    filter_robot(spec)
    spec.option.gravity = [0.0, 0.0, 0.0]
    m = spec.compile()
    return m, mujoco.MjData(m)


def scene():
    """The arm, the segment's boxes, the ring face on its mount, the 16 tips (2 acting), the
    hold servos. Returns (model, spec XML)."""
    spec = urdf_spec(False)
    spec.delete(spec.joint("q0_spine"))
    filter_robot(spec)
    seg = spec.body("segment")
    xc, r_mid = x_c(), (R1 + R2) / 2
    dth = PHI / PIECES
    for i in range(PIECES):
        th = -PHI / 2 + dth * (i + 0.5)
        # in T: x radial, y axial, z tangential; a point at (r, th) is (r cos th - xc, y, r sin th)
        seg.add_geom(
            name=f"seg{i}", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[(R2 - R1) / 2, W / 2, r_mid * math.tan(dth / 2)],
            pos=[r_mid * math.cos(th) - xc, 0.0, r_mid * math.sin(th)],
            quat=quat_axis([0, 1, 0], -th), mass=0.0,
            contype=1, conaffinity=0, condim=1)
    pos, q, _, _ = ring_pose()
    ring = spec.worldbody.add_body(name="ring", pos=pos, quat=q)
    ring.add_joint(name="ring_mount", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 1, 0],
                   stiffness=RING_K, damping=RING_C)
    # the ring's band r1..r2 behind the face (y_R > 0), +-1.5 m around the crown (the
    # segment spans +-0.94 m)
    ring.add_geom(name="ring_face", type=mujoco.mjtGeom.mjGEOM_BOX,
                  size=[1.5, W / 2, (R2 - R1) / 2], pos=[0.0, W / 2, (R1 + R2) / 2],
                  mass=RING_MASS, contype=0, conaffinity=1, condim=1)
    y_tip = -W / 2 - 0.5 - CYL_GAP - TIP_R  # the rear face at y = -1 at the start
    spacing = 2 * math.pi / CYL_COUNT
    for k in range(CYL_COUNT):
        a = CYL_ANGLE0 + spacing * k
        p = around(a) * r_mid
        p[1] = y_tip
        acts = abs(math.remainder(a, 2 * math.pi)) <= PHI / 2
        if acts:
            b = spec.worldbody.add_body(name=f"tip{k}", pos=p)
            b.add_joint(name=f"tip{k}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 1, 0],
                        range=[0.0, STROKE], limited=mujoco.mjtLimited.mjLIMITED_TRUE)
            b.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[TIP_R, 0, 0], mass=TIP_MASS,
                       contype=0, conaffinity=1, condim=1)
            act = spec.add_actuator(name=f"tip{k}", target=f"tip{k}",
                                    trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.set_to_position(kp=TIP_K, kv=TIP_C)
            act.forcerange = [-TIP_FMAX, TIP_FMAX]
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        else:
            spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[TIP_R, 0, 0],
                                    pos=p, contype=0, conaffinity=1, condim=1)
    # the hold: a position servo per arm joint at 40 rad/s, damping ratio 1 on the diagonal
    # of the mass matrix at q = 0 (set after a first compile; at 20 rad/s the pressed
    # segment rocks on its pitch and leaves the ring face for a few steps every 0.12 s)
    m0 = spec.compile()
    d0 = mujoco.MjData(m0)
    mujoco.mj_forward(m0, d0)
    M = np.zeros((m0.nv, m0.nv))
    mujoco.mj_fullM(m0, d0, M)
    for j in ["q1_shoulder", "q2_elbow", "q3_slide", "q4_roll", "q5_pitch", "q6_yaw"]:
        dof = m0.jnt_dofadr[mujoco.mj_name2id(m0, mujoco.mjtObj.mjOBJ_JOINT, j)]
        act = spec.add_actuator(name=j, target=j, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=M[dof, dof] * 40.0**2, kv=2 * 1.0 * 40.0 * M[dof, dof])
    spec.compiler.fusestatic = True
    m = spec.compile()
    return m, spec.to_xml()


def qadr(m, name):
    return m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)]


def actid(m, name):
    return mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, name)


def box_face_points(m, d, sign):
    """The corners of the segment boxes' leading (sign +1) or rear (-1) faces, W."""
    pts = []
    for i in range(PIECES):
        g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"seg{i}")
        R = d.geom_xmat[g].reshape(3, 3)
        s = m.geom_size[g]
        for a in (-1, 1):
            for c in (-1, 1):
                pts.append(d.geom_xpos[g] + R @ np.array([a * s[0], sign * s[1], c * s[2]]))
    return pts


def hold(m, d, q_arm):
    """Servo targets at the arm pose and gravity compensation at it (rest)."""
    for j, v in q_arm.items():
        d.ctrl[actid(m, j)] = v
    d.qvel[:] = 0
    d.qfrc_applied[:] = 0
    mujoco.mj_forward(m, d)
    d.qfrc_applied[:] = d.qfrc_bias


def free_state(m):
    """The paper's start pose (q = 0): the segment 0.25 m before the ring, the tips
    0.375 m behind its rear face, all at rest."""
    d = mujoco.MjData(m)
    hold(m, d, {})
    return d


def contact_state(m):
    """The segment flush against the ring face (q6 turned by the ring's 0.05 rad, q3 moved
    until the face touches, 0.2 mm in, and its servo commanded 2 mm further), the acting tips
    on its rear face commanded 5 cm further (their servos then push at the 700 N limit),
    settled for 1 s: the face stays on the ring (34 or 36 contacts at every step)."""
    d = mujoco.MjData(m)
    d.qpos[qadr(m, "q6_yaw")] = RING_ROT_X
    mujoco.mj_kinematics(m, d)
    pos, _, _, n = ring_pose()
    travel = min(n @ (pos - c) / n[1] for c in box_face_points(m, d, +1))
    d.qpos[qadr(m, "q3_slide")] = travel + 2e-4
    mujoco.mj_kinematics(m, d)
    # the rear face's plane (the boxes' rear faces share it)
    rear = box_face_points(m, d, -1)
    n_seg = np.cross(rear[1] - rear[0], rear[2] - rear[0])
    n_seg /= np.linalg.norm(n_seg) * np.sign(n_seg[1])  # pointing into the segment (+y)
    for a in range(m.nu):
        name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, a)
        if not name.startswith("tip"):
            continue
        b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
        p = m.body_pos[b].copy()
        # the ball's centre where its surface meets the rear plane: n.(p + s y - rear0) = -r
        s = (-TIP_R - n_seg @ (p - rear[0])) / n_seg[1]
        d.qpos[qadr(m, name)] = s
        d.ctrl[a] = s + 0.05
    hold(m, d, {"q3_slide": d.qpos[qadr(m, "q3_slide")] + 2e-3, "q6_yaw": RING_ROT_X})
    mujoco.mj_step(m, d, nstep=1000)
    return d


def time_steps(m, d0, batch=100, batches=30, repeats=3):
    """The best of `repeats` medians of `batches` batches of `batch` mj_step calls, each
    repeat from the same state `d0`: (µs per step, contact counts seen at the batch ends,
    Newton iterations of the last step of each batch)."""
    best = math.inf
    ncon, niter = [], []
    for _ in range(repeats):
        d = mujoco.MjData(m)
        mujoco.mj_copyData(d, m, d0)
        per = []
        for _ in range(batches):
            t = time.perf_counter_ns()
            mujoco.mj_step(m, d, nstep=batch)
            per.append((time.perf_counter_ns() - t) / batch / 1e3)
            ncon.append(int(d.ncon))
            niter.append(int(d.solver_niter[0]))
        best = min(best, statistics.median(per))
    return best, ncon, niter


def contact_census(m, d0, steps=3000):
    """Per step over the timed window (untimed): contact count, Newton iterations, the ring's
    normal force."""
    d = mujoco.MjData(m)
    mujoco.mj_copyData(d, m, d0)
    g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "ring_face")
    ncon, niter, fring = [], [], []
    f6 = np.zeros(6)
    for _ in range(steps):
        mujoco.mj_step(m, d)
        ncon.append(int(d.ncon))
        niter.append(int(d.solver_niter[0]))
        f = 0.0
        for i in range(d.ncon):
            if g in (d.contact[i].geom1, d.contact[i].geom2):
                mujoco.mj_contactForce(m, d, i, f6)
                f += f6[0]
        fring.append(f)
    per_pair = {}
    for c in d.contact[: d.ncon]:
        other = c.geom2 if c.geom1 == g else c.geom1 if c.geom2 == g else None
        key = "ring" if other is not None else "tips"
        per_pair[key] = per_pair.get(key, 0) + 1
    return {"min": min(ncon), "median": statistics.median(ncon), "max": max(ncon),
            "histogram": {str(k): ncon.count(k) for k in sorted(set(ncon))},
            "newton_iterations_median": statistics.median(niter),
            "newton_iterations_max": max(niter), "at_end_by_source": per_pair,
            "ring_normal_force_n": {"min": min(fring), "median": statistics.median(fring),
                                    "max": max(fring)}}


def erector_bench(erector):
    """One round of erector's figures: `erector bench --json` (everything), and `--loop-only`
    runs ending at 4.5 s (free: the tips touch at 4.8 s) and at 8 s (the ring is met at
    8.0 s). Returns the raw outputs and the figures (µs) that only the neighbours' load can
    raise, so that the best of several rounds is the measurement."""
    full = json.loads(sh([erector, "bench", PAPER, "--json"]).stdout)
    t8 = json.loads(sh([erector, "bench", PAPER, "--loop-only", "--json",
                        "--set", "sim.t_end_s=8"]).stdout)
    t45 = json.loads(sh([erector, "bench", PAPER, "--loop-only", "--json",
                         "--set", "sim.t_end_s=4.5"]).stdout)
    figures = {
        "arm_alone": full["plant_step_arm_only"]["median_us"],
        "bare_engine_step": full["plant_step_engine"]["median_us"],
        "loop_30s": full["loop_us_per_sim_ms_engine"],
        "engine_30s": full["engine_us_per_sim_ms_engine"],
        "loop_30s_traced": full["loop_us_per_sim_ms_engine_with_trace"],
        "loop_8s": t8["loop_us_per_sim_ms_engine"],
        "engine_8s": t8["engine_us_per_sim_ms_engine"],
        "loop_4_5s": t45["loop_us_per_sim_ms_engine"],
        "engine_4_5s": t45["engine_us_per_sim_ms_engine"],
    }
    return {"bench": full, "loop_only_t_end_8": t8, "loop_only_t_end_4_5": t45}, figures


def ring_contact(f, key):
    """The loop's (or engine's) cost in ring contact, 8-30 s: the 30 s run's less its
    first 8 s, over the remaining 22 s."""
    return (f[f"{key}_30s"] * 30.0 - f[f"{key}_8s"] * 8.0) / 22.0


def mujoco_round(arm7, d7, arm6, d6, m, df, dc):
    """One round of MuJoCo's mj_step figures (µs) and the contact counts it saw."""
    f = {}
    f["arm_alone_7dof"], _, _ = time_steps(arm7, d7)
    f["arm_alone"], _, _ = time_steps(arm6, d6)
    f["free"], ncf, _ = time_steps(m, df)
    f["contact"], ncc, _ = time_steps(m, dc)
    return f, max(ncf), (min(ncc), max(ncc))


def batch_throughput(erector, runs=8, repeats=3):
    """runs/s of `erector montecarlo` (paper, `runs` runs of 30 s) with and without
    --traces, and of a third of the misalignment x slot sweep (shard 1/3: 8 of its 25
    points, 30 s each, so that 2 jobs get 4 each), on 1 and 2 jobs: the wall clock of the
    whole command, the best of `repeats` rounds through every case (a neighbour's burst
    then hits one round of each, not every repeat of one case)."""
    mc = [erector, "montecarlo", PAPER, "--runs", str(runs)]
    cases = []
    for jobs in (1, 2):
        cases.append(("montecarlo", mc, runs, jobs))
        cases.append(("montecarlo --traces", mc + ["--traces"], runs, jobs))
        cases.append(("sweep (shard 1/3)", [erector, "sweep", SWEEP, "--shard", "1/3"],
                      len(range(1, 25, 3)), jobs))
    walls = [[] for _ in cases]
    for _ in range(repeats):
        for k, (_, cmd, _, jobs) in enumerate(cases):
            d = tempfile.mkdtemp(prefix="erector-throughput-")
            t = time.perf_counter()
            sh(cmd + ["--jobs", str(jobs), "--quiet", "--force", "--out", d])
            walls[k].append(time.perf_counter() - t)
            subprocess.run(["rm", "-rf", d])
    out = []
    for (label, cmd, n, jobs), w in zip(cases, walls):
        out.append({"batch": label, "jobs": jobs, "runs": n, "wall_s": min(w), "walls_s": w,
                    "runs_per_s": n / min(w), "runs_per_s_per_core": n / min(w) / jobs,
                    "command": " ".join(["erector"] + cmd[1:] + ["--jobs", str(jobs)])})
    return out


def load():
    return open("/proc/loadavg").read().split()[:3]


def cpu():
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    default = os.path.join(os.environ.get("CARGO_TARGET_DIR", "target"), "release", "erector")
    ap.add_argument("--erector", default=default, help="the erector binary (default %(default)s)")
    ap.add_argument("--out", default="results/bench_mujoco.json")
    ap.add_argument("--scene-xml", default="results/bench_mujoco_scene.xml")
    ap.add_argument("--no-batch", action="store_true", help="skip the batch throughput")
    ap.add_argument("--mc-runs", type=int, default=8)
    ap.add_argument("--rounds", type=int, default=3, help="rounds of MuJoCo then erector")
    a = ap.parse_args()

    res = {"machine": f"{cpu()}, {os.cpu_count()} cores", "mujoco": mujoco.__version__}
    res["model_check"] = check_model(a.erector)
    mc = res["model_check"]
    print(f"MuJoCo {mujoco.__version__} against `erector model inspect` at q = 0: "
          f"D max diff {mc['mass_matrix_max_abs_diff']:.2e} ({mc['mass_matrix_max_rel_diff']:.1e} rel), "
          f"phi max diff {mc['gravity_max_abs_diff']:.2e} ({mc['gravity_max_rel_diff']:.1e} rel)",
          file=sys.stderr)

    arm7, d7 = arm_alone(seven=True)
    arm6, d6 = arm_alone()
    m, xml = scene()
    open(a.scene_xml, "w").write(xml)
    df = free_state(m)
    dc = contact_state(m)
    # rounds of MuJoCo then erector, alternated; every figure is the best of the rounds
    rounds = []
    for _ in range(a.rounds):
        r = {"load_before": load()}
        r["mujoco"], free_ncon, contact_ncon = mujoco_round(arm7, d7, arm6, d6, m, df, dc)
        r["load_after_mujoco"] = load()
        r["erector_raw"], r["erector"] = erector_bench(a.erector)
        r["load_after_erector"] = load()
        rounds.append(r)
    res["rounds"] = rounds
    mjb = {k: min(r["mujoco"][k] for r in rounds) for k in rounds[0]["mujoco"]}
    eb = {k: min(r["erector"][k] for r in rounds) for k in rounds[0]["erector"]}
    eb["loop_ring_contact"] = ring_contact(eb, "loop")
    eb["engine_ring_contact"] = ring_contact(eb, "engine")
    mj = dict(mjb)
    mj["free_ncon_max"] = free_ncon
    mj["contact_ncon_range_at_batch_ends"] = contact_ncon
    mj["contact_census"] = contact_census(m, dc)
    mj["model"] = {"nbody": int(m.nbody), "nv": int(m.nv), "ngeom": int(m.ngeom), "nu": int(m.nu),
                   "solver": int(m.opt.solver), "iterations": int(m.opt.iterations),
                   "tolerance": float(m.opt.tolerance), "integrator": int(m.opt.integrator),
                   "timestep": float(m.opt.timestep)}
    res["mujoco_us"] = mj
    res["erector_us"] = eb
    ratios = {
        "loop_ring_contact_over_mujoco_contact": eb["loop_ring_contact"] / mj["contact"],
        "engine_ring_contact_over_mujoco_contact": eb["engine_ring_contact"] / mj["contact"],
        "loop_whole_run_over_mujoco_contact": eb["loop_30s"] / mj["contact"],
        "engine_whole_run_over_mujoco_contact": eb["engine_30s"] / mj["contact"],
        "loop_free_over_mujoco_free": eb["loop_4_5s"] / mj["free"],
        "engine_free_over_mujoco_free": eb["engine_4_5s"] / mj["free"],
        "bare_engine_step_over_mujoco_free": eb["bare_engine_step"] / mj["free"],
        "arm_alone_over_mujoco_arm_alone": eb["arm_alone"] / mj["arm_alone"],
        "traced_over_untraced_loop": eb["loop_30s_traced"] / eb["loop_30s"],
    }
    res["ratios"] = ratios
    if not a.no_batch:
        res["batch"] = batch_throughput(a.erector, a.mc_runs)
        res["load_after_batch"] = load()
    with open(a.out, "w") as f:
        json.dump(res, f, indent=2)
        f.write("\n")

    cc = mj["contact_census"]
    rows = [
        ("arm alone (6 joints, no gravity, at rest)", eb["arm_alone"],
         "rapier multibody step", mj["arm_alone"], "`mj_step`"),
        ("free scene, bare engine step", eb["bare_engine_step"],
         "`world.step()` at rest", mj["free"], f"`mj_step`, {mj['free_ncon_max']} contacts"),
        ("free phase (0-4.5 s), full loop", eb["loop_4_5s"],
         "loop per simulated ms", mj["free"], "`mj_step`"),
        ("free phase (0-4.5 s), engine step in it", eb["engine_4_5s"],
         "`world.step()` in the loop", mj["free"], "`mj_step`"),
        ("ring contact (8-30 s), full loop", eb["loop_ring_contact"],
         "loop per simulated ms", mj["contact"],
         f"`mj_step`, {cc['min']}-{cc['max']} contacts"),
        ("ring contact (8-30 s), engine step in it", eb["engine_ring_contact"],
         "`world.step()` in the loop", mj["contact"], "`mj_step`"),
        ("whole paper run (0-30 s), full loop", eb["loop_30s"],
         "loop per simulated ms", mj["contact"], "`mj_step` in contact"),
        ("whole paper run, engine step in it", eb["engine_30s"],
         "`world.step()` in the loop", mj["contact"], "`mj_step` in contact"),
        ("whole paper run, full loop with the trace", eb["loop_30s_traced"],
         "loop per simulated ms", mj["contact"], "`mj_step` in contact"),
    ]
    print("| what | erector (µs) | erector: of what | MuJoCo (µs) | MuJoCo: of what | erector / MuJoCo |")
    print("|---|---|---|---|---|---|")
    for what, ev, eo, mv, mo in rows:
        print(f"| {what} | {ev:.2f} | {eo} | {mv:.2f} | {mo} | {ev / mv:.2f} × |")
    print(f"\nMuJoCo arm alone with the 7th joint (q0) free: {mj['arm_alone_7dof']:.2f} µs. "
          f"Traced / untraced loop: {ratios['traced_over_untraced_loop']:.2f} ×. "
          f"Contacts in MuJoCo's contact scene: {cc['histogram']}, at the end {cc['at_end_by_source']}; "
          f"Newton iterations median {cc['newton_iterations_median']}, max {cc['newton_iterations_max']}; "
          f"ring normal force median {cc['ring_normal_force_n']['median']:.0f} N.")
    if "batch" in res:
        print("\n| batch | jobs | runs | wall (s) | runs/s | runs/s per core | scaling 1 → 2 |")
        print("|---|---|---|---|---|---|---|")
        one = {r["batch"]: r["runs_per_s"] for r in res["batch"] if r["jobs"] == 1}
        for r in sorted(res["batch"], key=lambda r: (r["batch"], r["jobs"])):
            sc = f"{r['runs_per_s'] / one[r['batch']]:.2f} ×" if r["jobs"] == 2 else ""
            print(f"| `{r['batch']}` | {r['jobs']} | {r['runs']} | {r['wall_s']:.2f} | "
                  f"{r['runs_per_s']:.2f} | {r['runs_per_s_per_core']:.2f} | {sc} |")
    for k, r in enumerate(rounds):
        print(f"round {k}: load (1, 5, 15 min) before {' '.join(r['load_before'])}, after MuJoCo "
              f"{' '.join(r['load_after_mujoco'])}, after erector {' '.join(r['load_after_erector'])}; "
              f"MuJoCo contact {r['mujoco']['contact']:.2f} µs, erector loop (30 s run) "
              f"{r['erector']['loop_30s']:.2f} µs")
    if "batch" in res:
        print(f"after the batches: load {' '.join(res['load_after_batch'])}")


if __name__ == "__main__":
    main()
