#!/usr/bin/env python3
"""Tables of results/sensorless/runs: the estimate's error against the truth (its RMS in
contact, from summary.json's sensing.estimate_C) and the placement's verdict per run."""
import json, os
D = os.path.join(os.path.dirname(__file__), "runs")
def load(name):
    return json.load(open(os.path.join(D, name, "summary.json")))
print("| model | K_O (rad/s) | laws close on | pass | failed criteria | push RMS (N) | hold RMS (N) | in-plane (mm) | estimate RMS f_y (N) | estimate RMS τ_x (N m) | F/T RMS f_y (N) |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
for model in ["paper", "nominal"]:
    for k in [5, 20, 50, 200]:
        for src in ["ft", "observer"]:
            s = load(f"{src}_{model}_k{k}")
            e = s["sensing"]["estimate_C"]
            ft = s["sensing"]["wrench_C"]["fy_n"]["rms"] if src == "ft" else float("nan")
            f = lambda v: "-" if v is None else f"{v:.1f}"
            failed = ", ".join(c["name"] for c in s["criteria"] if not c["pass"]) or "-"
            print(f"| {model} | {k} | {src} | {s['pass']} | {failed} | {f(s['force_y_push_rms_error_n'])} | {f(s['force_y_hold_rms_error_n'])} | {s['inplane_error_final_m']*1e3:.2f} | {e['fy_n']['rms']:.1f} | {e['tx_nm']['rms']:.1f} | {ft:.1f} |")

print()
print("| tips' stiffness (N/m) | laws close on | pass | failed criteria | push RMS (N) | hold RMS (N) | in-plane (mm) |")
print("|---|---|---|---|---|---|---|")
for st in ["1e5", "3e5", "1e6", "2e7"]:
    for src in ["ft", "observer"]:
        s = load(f"stiff_{src}_{st}")
        f = lambda v: "-" if v is None else f"{v:.1f}"
        failed = ", ".join(c["name"] for c in s["criteria"] if not c["pass"]) or "-"
        print(f"| {st} | {src} | {s['pass']} | {failed} | {f(s['force_y_push_rms_error_n'])} | {f(s['force_y_hold_rms_error_n'])} | {s['inplane_error_final_m']*1e3:.2f} |")
print()
print("| Monte Carlo, 50 runs, tips 3e5 N/m | passed | failed per criterion | in-plane max (mm) |")
print("|---|---|---|---|")
for src in ["ft", "observer"]:
    s = json.load(open(os.path.join(os.path.dirname(__file__), f"mc_{src}_3e5", "summary.json")))
    fails = ", ".join(f"{k} {v['failed']}" for k, v in s["criteria"].items() if v["failed"]) or "-"
    print(f"| {src} | {s['passed']} | {fails} | {s['metrics']['inplane_error_final_m']['max']*1e3:.1f} |")
