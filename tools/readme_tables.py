#!/usr/bin/env python3
"""Rewrites the number tables of results/*/README.md from the committed summaries (run after
results/regenerate_all.sh, from the crate root). Prose around the tables is written by hand
and cites some of these numbers: read it again after a change."""
import csv, json


def S(p):
    return json.load(open(p))


def replace_table(path, first_cell, rows):
    lines = open(path).read().split("\n")
    i = next(k for k, l in enumerate(lines) if l.startswith(first_cell))
    j = next(k for k in range(i, len(lines)) if not lines[k].startswith("|"))
    lines[i:j] = rows
    open(path, "w").write("\n".join(lines))


# results/paper/README.md: the run table and the ring-stiffness table
cols = [("engine, perturbed (reference)", ""), ("engine, nominal", "engine_nominal/"),
        ("analytic, perturbed", "analytic/"), ("analytic, nominal", "analytic_nominal/"),
        ("engine, the paper's controller", "engine_paper_laws/"),
        ("analytic, the paper's controller", "analytic_paper_laws/")]
ss = [S(f"results/paper/{p}summary.json") for _, p in cols]
rows = ["| quantity | paper (§3.7, Fig. 9-11) | " + " | ".join(c for c, _ in cols) + " |",
        "|---|---|" + "---|" * len(cols)]


def row(name, paper, f):
    rows.append(f"| {name} | {paper} | " + " | ".join(f(s) for s in ss) + " |")


row("tips touch the segment", "4.8 s", lambda s: f"{s['t_cylinder_contact_s']:.3f} s")
row("segment meets the ring", "8 s", lambda s: f"{s['t_ring_contact_s']:.3f} s")
row("C.y force while pushed (mean, from t_cyl + 1 s)", "500 N (\"not influenced\")", lambda s: f"{s['force_y_mean_n']:.1f} N")
row("C.y force at the end (last 1 s)", "500 N", lambda s: f"{s['force_y_final_n']:.1f} N")
row("τx while the segment turns flush (mean)", "≈ 800 N m (hand estimate 833)", lambda s: f"{s['torque_x_align_mean_nm']:.0f} N m")
row("τx peak after ring contact (raw)", "≈ 800 N m", lambda s: f"{s['torque_x_peak_nm']:.0f} N m")
row("flush (face angle < 0.005 rad) at", "-", lambda s: f"{s['t_aligned_s']:.2f} s" if s['t_aligned_s'] else "-")
row("final face angle", "< 0.005 rad (§4)", lambda s: f"{s['face_angle_final_rad']*1e3:.2f} mrad")
row("final face gap", "< 0.01 m (§4)", lambda s: f"{s['face_gap_final_m']*1e3:.2f} mm")
row("face centre off its slot: tangential / radial", "-", lambda s: f"{s['inplane_tangential_final_m']*1e3:+.1f} / {s['inplane_radial_final_m']*1e3:+.1f} mm")
row("in-plane offset (norm)", "0.01 m (§4)", lambda s: f"{s['inplane_error_final_m']*1e3:.1f} mm")
row("largest face angle after flush (hold to 30 s)", "-", lambda s: f"{s['face_angle_max_after_flush_rad']*1e3:.2f} mrad" if s.get('face_angle_max_after_flush_rad') is not None else "-")
row("tip impact: peak / impulse over 50 ms", "-", lambda s: f"{s['tip_impact_peak_n']:.0f} N / {s['tip_impact_impulse_n_s']:.1f} N s")
row("force tracking: RMS of the true C.y force's error, push / hold (limit 25 N)", "-", lambda s: f"{s['force_y_push_rms_error_n']:.1f} / {s['force_y_hold_rms_error_n']:.1f} N")
row("pass (every criterion)", "-", lambda s: "yes" if s['pass'] else "no")
ki = S("results/paper/engine_position_ki2/summary.json")
rows.append(f"| radial offset with `controller.position_ki = 2` (paper's controller) | - | | | | | {ki['inplane_radial_final_m']*1e3:+.1f} mm | |")
replace_table("results/paper/README.md", "| quantity", rows)
ke = ["| ring stiffness K_e (N/m) | engine: raw peak / alignment mean (N m) | analytic: raw peak / alignment mean (N m) |", "|---|---|---|"]
for k in ["2.5e5", "5e5", "1e6", "2e6", "5e6"]:
    e = S(f"results/paper/ke/engine_{k}/summary.json"); a = S(f"results/paper/ke/analytic_{k}/summary.json")
    fail = lambda s: "" if s["pass"] else f" (fails: face angle {s['face_angle_final_rad']*1e3:.1f} mrad, in-plane {s['inplane_error_final_m']*1e3:.1f} mm)"
    ke.append(f"| {k}{' (default)' if k == '1e6' else ''} | {e['torque_x_peak_nm']:.0f} / {e['torque_x_align_mean_nm']:.0f}{fail(e)} | {a['torque_x_peak_nm']:.0f} / {a['torque_x_align_mean_nm']:.0f}{fail(a)} |")
replace_table("results/paper/README.md", "| ring stiffness K_e", ke)

# results/montecarlo/README.md
A, B, C = (S(f"results/{d}/summary.json") for d in ["montecarlo", "montecarlo_paper_laws", "montecarlo_pitch_position"])


def f(s, k, sc, fmt, unit):
    x = s["metrics"].get(k)
    if not x:
        return "-"
    t = " / ".join(fmt.format(x[q] * sc) for q in ["min", "median", "max"]) + unit
    return t + (f" ({x['n']} runs)" if x["n"] != s["runs"] else "")


mrows = ["| metric (min / median / max over 50 runs) | `paper.toml` (`results/montecarlo`) | the paper's controller (`results/montecarlo_paper_laws`) | paper's controller, pitch under position control (`results/montecarlo_pitch_position`) |", "|---|---|---|---|"]
for name, g in [("stable / passed", lambda s: f"{s['stable']} / **{s['passed']}**"),
                ("C.y force while pushed", lambda s: f(s, "force_y_mean_n", 1, "{:.1f}", " N")),
                ("C.y force at the end", lambda s: f(s, "force_y_final_n", 1, "{:.1f}", " N")),
                ("ring contact", lambda s: f(s, "t_ring_contact_s", 1, "{:.3f}", " s")),
                ("τx while turning flush (mean)", lambda s: f(s, "torque_x_align_mean_nm", 1, "{:.0f}", " N m")),
                ("τx raw peak", lambda s: f(s, "torque_x_peak_nm", 1, "{:.0f}", " N m")),
                ("flush (face angle < 0.005 rad) at", lambda s: f(s, "t_aligned_s", 1, "{:.2f}", " s")),
                ("final face angle", lambda s: f(s, "face_angle_final_rad", 1e3, "{:.2f}", " mrad")),
                ("final face gap", lambda s: f(s, "face_gap_final_m", 1e3, "{:.2f}", " mm")),
                ("face centre off its slot, tangential", lambda s: f(s, "inplane_tangential_final_m", 1e3, "{:+.1f}", " mm")),
                ("face centre off its slot, radial", lambda s: f(s, "inplane_radial_final_m", 1e3, "{:+.1f}", " mm")),
                ("in-plane offset (norm)", lambda s: f(s, "inplane_error_final_m", 1e3, "{:.1f}", " mm"))]:
    mrows.append(f"| {name} | {g(A)} | {g(B)} | {g(C)} |")
replace_table("results/montecarlo/README.md", "| metric (min / median / max", mrows)

# results/sweep_misalignment_slot/README.md
r = list(csv.DictReader(open("results/sweep_misalignment_slot/runs.csv")))
by = {}
for x in r:
    by.setdefault(x["ring.rot_x_rad"], []).append(x)
srows = ["| misalignment (rad) | passed | flush at | τx while turning (mean) | worst final face angle |", "|---|---|---|---|---|"]
for k in sorted(by, key=float):
    xs = by[k]
    ta = [float(x["t_aligned_s"]) for x in xs if x["t_aligned_s"] != "NaN"]
    tq = [float(x["torque_x_align_mean_nm"]) for x in xs if x["torque_x_align_mean_nm"] != "NaN"]
    fa = [float(x["face_angle_final_rad"]) * 1e3 for x in xs]
    srows.append(f"| {float(k):+.2f} | {sum(x['pass'] == 'true' for x in xs)}/{len(xs)} | "
                 + (f"{min(ta):.2f}-{max(ta):.2f} s" if ta else "-") + " | "
                 + (f"{min(tq):.0f}-{max(tq):.0f} N m" if tq else "- (aligned at contact)") + f" | {max(fa):.2f} mrad |")
replace_table("results/sweep_misalignment_slot/README.md", "| misalignment (rad)", srows)

# results/sweep_variants*/README.md: the points that fail, if any
for v in ["sweep_variants", "sweep_variants_doi10k"]:
    rr = list(csv.DictReader(open(f"results/{v}/runs.csv")))
    keys = ["segment.phi_deg", "segment.thickness_m", "segment.r1_m", "segment.mass_kg", "ring.rot_x_rad", "ring.rot_z_rad"]
    vrows = ["| point | arc (°) | wall (m) | r1 (m) | mass (kg) | rot C.x / C.z (mrad) | face angle (mrad) | gap (mm) | in-plane (mm) | flush at (s) | pass |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for x in rr:
        ta = x["t_aligned_s"]
        vrows.append(f"| {x['index']} | {float(x[keys[0]]):.1f} | {float(x[keys[1]]):.3f} | {float(x[keys[2]]):.3f} | {float(x[keys[3]]):.0f} | {float(x[keys[4]])*1e3:+.1f} / {float(x[keys[5]])*1e3:+.1f} | {float(x['face_angle_final_rad'])*1e3:.2f} | {float(x['face_gap_final_m'])*1e3:.2f} | {float(x['inplane_error_final_m'])*1e3:.1f} | " + (f"{float(ta):.1f}" if ta != "NaN" else "-") + f" | {x['pass']} |")
    replace_table(f"results/{v}/README.md", "| point | arc", vrows)

# results/compare/README.md
c = S("results/compare/compare.json")
e, a, d, t = c["engine"], c["analytic"], c["difference_engine_minus_analytic"], c["traces"]
replace_table("results/compare/README.md", "| quantity", f"""| quantity | engine | analytic | difference | tolerance we hold them to |
|---|---|---|---|---|
| tips touch | {e['t_cylinder_contact_s']:.3f} s | {a['t_cylinder_contact_s']:.3f} s | {d['t_cylinder_contact_s']*1e3:+.0f} ms | one controller sample |
| ring contact | {e['t_ring_contact_s']:.3f} s | {a['t_ring_contact_s']:.3f} s | {d['t_ring_contact_s']*1e3:+.0f} ms | 50 ms |
| C.y force while pushed | {e['force_y_mean_n']:.1f} N | {a['force_y_mean_n']:.1f} N | {d['force_y_mean_n']:+.2f} N | 1% |
| τx while turning flush (mean) | {e['torque_x_align_mean_nm']:.0f} N m | {a['torque_x_align_mean_nm']:.0f} N m | {d['torque_x_align_mean_nm']:+.0f} N m | 10% |
| τx raw peak | {e['torque_x_peak_nm']:.0f} N m | {a['torque_x_peak_nm']:.0f} N m | {d['torque_x_peak_nm']:+.0f} N m | - (impact, see below) |
| flush at | {e['t_aligned_s']:.2f} s | {a['t_aligned_s']:.2f} s | {d['t_aligned_s']:+.2f} s | - |
| final face angle | {e['face_angle_final_rad']*1e3:.2f} mrad | {a['face_angle_final_rad']*1e3:.2f} mrad | {d['face_angle_final_rad']*1e3:+.2f} mrad | both < 5 mrad |
| final face gap | {e['face_gap_final_m']*1e3:.2f} mm | {a['face_gap_final_m']*1e3:.2f} mm | {d['face_gap_final_m']*1e3:+.2f} mm | both < 10 mm |
| face centre off its slot, tangential | {e['inplane_tangential_final_m']*1e3:+.2f} mm | {a['inplane_tangential_final_m']*1e3:+.2f} mm | {(e['inplane_tangential_final_m']-a['inplane_tangential_final_m'])*1e3:+.2f} mm | 5 mm |
| face centre off its slot, radial | {e['inplane_radial_final_m']*1e3:+.2f} mm | {a['inplane_radial_final_m']*1e3:+.2f} mm | {(e['inplane_radial_final_m']-a['inplane_radial_final_m'])*1e3:+.2f} mm | 5 mm |
| ring impulse over the first 0.1 s | {t['ring_impulse_engine_n_s']:.1f} N s | {t['ring_impulse_analytic_n_s']:.1f} N s | {100*(t['ring_impulse_engine_n_s']/t['ring_impulse_analytic_n_s']-1):+.1f}% | 5% |
| RMS difference of the C.y force after tip contact | | | {t['force_y_rms_diff_n']:.1f} N | (dominated by the two impact transients) |""".split("\n"))
print("tables rewritten")
