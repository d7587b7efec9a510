"""The tables of results/sensing/README.md from the run and Monte Carlo summaries."""
import json, os
D = os.path.dirname(os.path.abspath(__file__))

def load(p):
    return json.load(open(os.path.join(D, p)))

print("| controller | sensor | slot | pass | face angle (mrad) | in-plane (mm) | f_y mean in contact: reading / true (N) | wrench error in contact: f_y rms / worst (N) | f_x rms (N) | f_z rms (N) | τ_x rms / worst (N m) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for ctrl in ["ours", "paper"]:
    for s in ["ideal", "flange_tare", "flange_notare"]:
        for deg in [0, 90, 180]:
            p = f"runs/{ctrl}_{s}_q{deg}/summary.json"
            if not os.path.exists(os.path.join(D, p)):
                continue
            r = load(p)
            w = (r.get("sensing") or {}).get("wrench_C", {})
            g = lambda k, f: w.get(k, {}).get(f, float("nan"))
            sg = r.get("sensing") or {}
            fy, tfy = sg.get("reading_force_y_mean_n"), sg.get("true_force_y_mean_n")
            print(f"| {ctrl} | {s} | {deg}° | {r['pass']} | {1e3*r['face_angle_final_rad']:.2f} | "
                  f"{1e3*r['inplane_error_final_m']:.1f} | {fy if fy is None else round(fy,1)} / {tfy if tfy is None else round(tfy,1)} | "
                  f"{g('fy_n','rms'):.2f} / {g('fy_n','worst'):.1f} | {g('fx_n','rms'):.2f} | {g('fz_n','rms'):.2f} | "
                  f"{g('tx_nm','rms'):.1f} / {g('tx_nm','worst'):.0f} |")
print()
print("| Monte Carlo (50 runs) | passed | stable | in-plane max (mm) | face angle max (mrad) | f_y mean median (N) |")
print("|---|---|---|---|---|---|")
for ctrl in ["ours", "paper"]:
    for s in ["ideal", "flange_tare", "flange_notare"]:
        p = f"mc_{ctrl}_{s}/summary.json"
        if not os.path.exists(os.path.join(D, p)):
            continue
        r = load(p)
        m = r["metrics"]
        def q(k, f, scale=1.0):
            v = m.get(k, {}).get(f)
            return "-" if v is None else f"{scale*v:.2f}"
        print(f"| {ctrl}, {s} | {r['passed']}/{r['runs']} | {r['stable']} | {q('inplane_error_final_m','max',1e3)} | "
              f"{q('face_angle_final_rad','max',1e3)} | {q('force_y_mean_n','median')} |")

print()
print("| variation (ours, slot 0) | sensor | pass | stable | in-plane (mm) | f_y error rms / worst (N) | τ_x error rms (N m) | stop |")
print("|---|---|---|---|---|---|---|---|")
for v in ["rate500", "lowpass30", "noise_qd_1e-4", "noise_qd_3e-4", "noise_qd_1e-3", "no_inertia", "no_identification"]:
    for s in ["ideal", "flange_tare"]:
        p = f"robust/{s}_{v}/summary.json"
        if not os.path.exists(os.path.join(D, p)):
            continue
        r = load(p)
        w = (r.get("sensing") or {}).get("wrench_C", {})
        g = lambda k, f: w.get(k, {}).get(f, float("nan"))
        stop = (r.get("stop_reason") or "").split(" (sim.")[0]
        print(f"| {v} | {s} | {r['pass']} | {r['stable']} | {1e3*r['inplane_error_final_m']:.1f} | "
              f"{g('fy_n','rms'):.1f} / {g('fy_n','worst'):.0f} | {g('tx_nm','rms'):.1f} | {stop} |")
