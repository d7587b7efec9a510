#!/usr/bin/env python3
"""The two erectors side by side: the paper placement (summary.json) and the 50-run Monte
Carlo (summary.json metrics), erector6 from results/erector6, the first from results/paper
and results/montecarlo."""
import csv, json, os, re, sys
R = os.path.join(os.path.dirname(__file__), "..")
TMP = sys.argv[1]  # the first erector's paper run and both `model inspect` outputs
def load(*p):
    return json.load(open(os.path.join(R, *p)))
one = {"erector (7 joints, q0 locked)": load("paper", "summary.json"),
       "erector6 (6 joints, none locked)": load("erector6", "paper", "summary.json")}
rows = [("tips touch (s)", "t_cylinder_contact_s", 1), ("ring contact (s)", "t_ring_contact_s", 1),
        ("flush (s)", "t_aligned_s", 1), ("C.y force mean (N)", "force_y_mean_n", 1),
        ("τx peak (N m)", "torque_x_peak_nm", 1), ("τx mean while turning (N m)", "torque_x_align_mean_nm", 1),
        ("push RMS error (N)", "force_y_push_rms_error_n", 1), ("hold RMS error (N)", "force_y_hold_rms_error_n", 1),
        ("tips' impact peak (N)", "tip_impact_peak_n", 1), ("final face angle (mrad)", "face_angle_final_rad", 1e3),
        ("final face gap (mm)", "face_gap_final_m", 1e3), ("final in-plane error (mm)", "inplane_error_final_m", 1e3),
        ("largest Jacobian condition number", "cond_max", 1)]
print("| paper placement | " + " | ".join(one) + " |")
print("|---|" + "---|" * len(one))
for label, key, k in rows:
    vals = [s.get(key) for s in one.values()]
    print(f"| {label} | " + " | ".join("-" if v is None else f"{v * k:.4g}" for v in vals) + " |")
print(f"| pass | " + " | ".join(str(s["pass"]) for s in one.values()) + " |")
print()
mc = {"erector": load("montecarlo", "summary.json"), "erector6": load("erector6", "montecarlo", "summary.json")}
print("| Monte Carlo, 50 runs | " + " | ".join(mc) + " |")
print("|---|" + "---|" * len(mc))
print("| passed | " + " | ".join(str(s["passed"]) for s in mc.values()) + " |")
for key, k, unit in [("t_aligned_s", 1, "s"), ("force_y_push_rms_error_n", 1, "N"), ("force_y_hold_rms_error_n", 1, "N"),
                     ("torque_x_peak_nm", 1, "N m"), ("face_angle_final_rad", 1e3, "mrad"), ("inplane_error_final_m", 1e3, "mm")]:
    cells = []
    for s in mc.values():
        m = s["metrics"].get(key)
        cells.append("-" if m is None else f"{m['median'] * k:.3g} / {m['max'] * k:.3g}")
    print(f"| {key} median / max ({unit}) | " + " | ".join(cells) + " |")

# the task-space inertia at the start pose, Λ = (J D⁻¹ Jᵀ)⁻¹ over the free joints, from
# `erector model inspect` (q = 0: both erectors' start pose)
def inspect(name, free):
    text = open(os.path.join(TMP, f"inspect_{name}.txt")).read().splitlines()
    def block(title, rows):
        i = next(k for k, l in enumerate(text) if l.startswith(title))
        return [[float(x) for x in text[i + 1 + r].split()] for r in range(rows)]
    n = len(text[0].split(":")[1].split(","))
    D = block("mass matrix", n)
    J = block("jacobian", 6)
    D = [[D[a][b] for b in free] for a in free]
    J = [[row[b] for b in free] for row in J]
    return D, J
def inv(M):
    n = len(M)
    A = [row[:] + [float(i == j) for j in range(n)] for i, row in enumerate(M)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(A[r][c]))
        A[c], A[p] = A[p], A[c]
        A[c] = [x / A[c][c] for x in A[c]]
        for r in range(n):
            if r != c:
                A[r] = [x - A[r][c] * y for x, y in zip(A[r], A[c])]
    return [row[n:] for row in A]
def mul(A, B):
    return [[sum(a * b for a, b in zip(row, col)) for col in zip(*B)] for row in A]
def T(A):
    return [list(r) for r in zip(*A)]
print()
print("| task-space inertia at the start, Λ = (J D⁻¹ Jᵀ)⁻¹ diagonal (W axes: x tangential, y axial, z radial; kg, kg m²) | x | y | z | rx | ry | rz |")
print("|---|---|---|---|---|---|---|")
for name, free in [("erector", [1, 2, 3, 4, 5, 6]), ("erector6", [0, 1, 2, 3, 4, 5])]:
    D, J = inspect(name, free)
    L = inv(mul(mul(J, inv(D)), T(J)))
    print(f"| {name} | " + " | ".join(f"{L[i][i]:.0f}" for i in range(6)) + " |")

# the joints' peak efforts over the paper run against their URDF limits
def peaks(trace, urdf):
    lim = [float(m) for m in re.findall(r'effort="([0-9.e+]+)"', open(urdf).read())]
    rows = list(csv.DictReader(open(trace)))
    cols = [c for c in rows[0] if c.startswith("tau")]
    return [(c, max(abs(float(r[c])) for r in rows), l) for c, l in zip(cols, lim)]
print()
print("| paper run: joint, peak |effort| / limit | | | | | | |")
print("|---|---|---|---|---|---|---|---|")
for name, trace, urdf in [("erector", os.path.join(TMP, "paper", "trace.csv"), os.path.join(R, "..", "models", "erector.urdf")),
                          ("erector6", os.path.join(R, "erector6", "paper", "trace.csv"), os.path.join(R, "..", "models", "erector6.urdf"))]:
    print(f"| {name} | " + " | ".join(f"{c}: {p:.0f} / {l:.0f}" for c, p, l in peaks(trace, urdf)) + " |")
