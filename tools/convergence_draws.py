#!/usr/bin/env python3
"""Tables of results/convergence/draws/ (issue 30): for every setting, the per-draw
difference of each headline outcome to the finest setting (dt 0.25 ms, 4 iterations,
recycling off), its largest and 95th percentile over the 50 draws; and the hold's RMS error
at every (plant step, controller rate) pair on 20 draws. Rewrites the block between the
markers in results/convergence/draws/README.md (the prose around it is by hand). Reads the
runs.csv of each batch; pairs rows by their seed, never by position."""
import csv, math, os, re, sys

D = os.path.join(os.path.dirname(__file__), "..", "results", "convergence", "draws")
SETTINGS = [
    ("shipped", "shipped: dt 1 ms, 1 iteration, recycling at 2 mm, 8 facets"),
    ("dt_0.5ms", "dt 0.5 ms"),
    ("dt_0.25ms", "dt 0.25 ms"),
    ("iterations_2", "2 solver iterations"),
    ("iterations_4", "4 solver iterations"),
    ("recycle_0.5mm", "recycling at 0.5 mm"),
    ("no_recycling", "recycling off"),
    ("facets_16", "16 facets"),
]
# (column, label, scale, unit, bound): bound is the (±1 mm, ±3%: of f_d for
# forces, of the value for τx, of the criterion's limit for the face angle)
OUTCOMES = [
    ("inplane_tangential_final_m", "tangential", 1e3, "mm", lambda ref: 1.0),
    ("inplane_radial_final_m", "radial", 1e3, "mm", lambda ref: 1.0),
    ("face_angle_final_rad", "face angle", 1e3, "mrad", lambda ref: 0.03 * 5.0),
    ("torque_x_align_mean_nm", "τx plateau", 1.0, "N m", lambda ref: 0.03 * abs(ref)),
    ("force_y_hold_rms_error_n", "hold RMS", 1.0, "N", lambda ref: 0.03 * 500.0),
]


def rows(name):
    p = os.path.join(D, name, "runs.csv")
    with open(p) as f:
        return {r["seed"]: r for r in csv.DictReader(f)}


def num(r, k):
    v = r.get(k, "")
    return float(v) if v not in ("", "NaN") else math.nan


def p95(v):
    v = sorted(v)
    return v[min(len(v) - 1, math.ceil(0.95 * len(v)) - 1)]


def table():
    ref = rows("finest")
    out = ["| setting | passed | " + " | ".join(f"{l}: max / p95 ({u})" for _, l, _, u, _ in OUTCOMES) + " |",
           "|---|---|" + "---|" * len(OUTCOMES)]
    worst_ok = True
    for name, label in SETTINGS + [("finest", "finest (reference)")]:
        r = rows(name)
        seeds = [s for s in ref if s in r]
        cells = []
        for k, _, scale, _, bound in OUTCOMES:
            # per draw against its own bound; a draw without the value on either side counts
            # as missing, said in the cell (never dropped silently)
            pairs = [(abs(num(r[s], k) - num(ref[s], k)) * scale, bound(num(ref[s], k) * scale)) for s in seeds]
            d = [x for x, _ in pairs if not math.isnan(x)]
            missing = len(pairs) - len(d)
            if not d:
                cells.append("-")
                continue
            ok = all(x <= b for x, b in pairs if not math.isnan(x)) and missing == 0
            worst_ok &= ok or name != "shipped"
            cells.append(f"{max(d):.3f} / {p95(d):.3f}" + (f" ({missing} missing)" if missing else "") + ("" if ok else " **>**"))
        passed = sum(r[s]["pass"] == "true" for s in seeds)
        out.append(f"| {label} | {passed}/{len(seeds)} | " + " | ".join(cells) + " |")
    return out, worst_ok


def hold_table():
    out = ["| plant step | controller rate | draws | passed | hold RMS: median / max (N) | push RMS: max (N) |",
           "|---|---|---|---|---|---|"]
    names = sorted(n for n in os.listdir(D) if n.startswith("hold_dt"))
    for n in sorted(names, key=lambda n: (-float(re.search(r"dt([0-9.]+)_", n).group(1)), int(re.search(r"_(\d+)hz", n).group(1)))):
        dt = float(re.search(r"dt([0-9.]+)_", n).group(1))
        hz = int(re.search(r"_(\d+)hz", n).group(1))
        r = list(rows(n).values())
        h = sorted(v for v in (num(x, "force_y_hold_rms_error_n") for x in r) if not math.isnan(v))
        p = [v for v in (num(x, "force_y_push_rms_error_n") for x in r) if not math.isnan(v)]
        # a run that never came flush has no hold: said in the draws column, not dropped
        draws = f"{len(r)}" + (f" ({len(r) - len(h)} without a hold)" if len(h) < len(r) else "")
        passed = sum(x["pass"] == "true" for x in r)
        out.append(f"| {dt * 1e3:g} ms | {hz} Hz | {draws} | {passed}/{len(r)} | {h[len(h) // 2]:.3f} / {max(h):.3f} | {max(p):.1f} |")
    return out


def seed11():
    if not os.path.exists(os.path.join(D, "seed11", "runs.csv")):
        return []
    r = list(rows("seed11").values())
    h = [num(x, "force_y_hold_rms_error_n") for x in r]
    t = [num(x, "inplane_tangential_final_m") * 1e3 for x in r]
    return ["", f"Seed 11's 50 draws (`erector montecarlo scenarios/paper.toml --seed 11 --runs 50`): "
            f"{sum(x['pass'] == 'true' for x in r)}/{len(r)} pass; hold RMS at most {max(h):.3f} N; "
            f"tangential offset {min(t):.2f} to {max(t):.2f} mm."]


def main():
    t, ok = table()
    block = ["<!-- tables: tools/convergence_draws.py -->", "", "### Each setting against the finest, per draw (50 draws)", ""] + t + \
        ["", "### The hold at every plant step and controller rate that divides (20 draws)", ""] + hold_table() + seed11() + ["", "<!-- end tables -->"]
    p = os.path.join(D, "README.md")
    text = open(p).read() if os.path.exists(p) else "<!-- tables: tools/convergence_draws.py -->\n<!-- end tables -->\n"
    text = re.sub(r"<!-- tables: tools/convergence_draws.py -->.*<!-- end tables -->", lambda _: "\n".join(block), text, flags=re.S)
    open(p, "w").write(text)
    print("\n".join(block))
    print("shipped within the bounds on every draw:", ok)


if __name__ == "__main__":
    sys.exit(main())
