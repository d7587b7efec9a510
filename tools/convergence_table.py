#!/usr/bin/env python3
"""Tables of results/convergence/: one per study (runs.csv of its sweep) and one of the
contact-handling switches (summary.json of each run). Rewrites the block between the
markers in results/convergence/README.md (the prose around it is by hand)."""
import csv, json, os, re, sys

D = os.path.join(os.path.dirname(__file__), "..", "results", "convergence")
STUDIES = [
    ("pieces", "segment.pieces", "facets along the arcs"),
    ("iterations", "sim.solver_iterations", "solver iterations"),
    ("dt", "sim.dt_s", "plant step (s)"),
    ("contact_hz", "sim.dynamic_contact_natural_frequency_hz", "tip/ring contact natural frequency (Hz)"),
    ("ring_stiffness", "ring.mount_stiffness_n_m", "ring mount stiffness (N/m)"),
    ("recycle_distance", "sim.contact_recycle_distance_m", "contact recycling distance (m)"),
]
COLS = [
    ("inplane_tangential_final_m", "tangential (mm)", 1e3, 2),
    ("inplane_radial_final_m", "radial (mm)", 1e3, 2),
    ("face_angle_final_rad", "face angle (mrad)", 1e3, 3),
    ("torque_x_align_mean_nm", "τx plateau (N m)", 1, 1),
    ("t_aligned_s", "flush at (s)", 1, 3),
    ("tip_impact_peak_n", "impact peak (N)", 1, 0),
    ("tip_impact_impulse_n_s", "impact impulse (N s)", 1, 2),
    ("tip_impact_settle_s", "impact settles (s)", 1, 3),
    ("force_y_final_std_n", "C.y std, last s (N)", 1, 2),
    ("ring_force_final_std_n", "ring std, last s (N)", 1, 2),
]


def fmt(v, k, d):
    try:
        x = float(v) * k
    except (TypeError, ValueError):
        return "-"
    if x != x:
        return "-"
    return f"{x:.{d}f}"


def study_table(name, key, label):
    path = os.path.join(D, name, "runs.csv")
    if not os.path.exists(path):
        return f"({name}: not run)\n"
    rows = list(csv.DictReader(open(path)))
    out = [f"**{label}** (`{key}`)\n", "| " + " | ".join([key] + [c[1] for c in COLS] + ["pass"]) + " |",
           "|" + "---|" * (len(COLS) + 2)]
    for r in rows:
        out.append("| " + " | ".join([r[key]] + [fmt(r[c[0]], c[2], c[3]) for c in COLS] + [r["pass"]]) + " |")
    # spread of each outcome over the study, the measure of convergence
    spread = []
    for c in COLS:
        vals = [float(r[c[0]]) * c[2] for r in rows if r[c[0]] not in ("", "NaN", "nan")]
        vals = [v for v in vals if v == v]
        spread.append(f"{max(vals) - min(vals):.{c[3]}f}" if vals else "-")
    out.append("| spread | " + " | ".join(spread) + " | |")
    return "\n".join(out) + "\n"


def switches_table():
    base = os.path.join(D, "switches")
    if not os.path.isdir(base):
        return "(switches: not run)\n"
    out = ["| run | " + " | ".join(c[1] for c in COLS) + " | pass |", "|" + "---|" * (len(COLS) + 2)]
    for name in sorted(os.listdir(base)):
        p = os.path.join(base, name, "summary.json")
        if not os.path.exists(p):
            continue
        s = json.load(open(p))
        out.append(f"| {name} | " + " | ".join(fmt(s.get(c[0]), c[2], c[3]) for c in COLS) + f" | {s['pass']} |")
    return "\n".join(out) + "\n"


def main():
    text = "\n".join(study_table(*s) for s in STUDIES) + "\n**Contact handling and contact law** (one run each, same draw)\n\n" + switches_table()
    readme = os.path.join(D, "README.md")
    begin, end = "<!-- tables: tools/convergence_table.py -->", "<!-- end of tables -->"
    old = open(readme).read() if os.path.exists(readme) else f"# Convergence\n\n{begin}\n{end}\n"
    if begin not in old:
        old += f"\n{begin}\n{end}\n"
    new = re.sub(re.escape(begin) + ".*?" + re.escape(end), lambda _: f"{begin}\n{text}{end}", old, flags=re.S)
    open(readme, "w").write(new)
    print("tables rewritten:", readme)


if __name__ == "__main__":
    sys.exit(main())
