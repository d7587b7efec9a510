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
HERE = os.path.dirname(__file__)
def batch(name):
    return json.load(open(os.path.join(HERE, name, "summary.json")))
print("| Monte Carlo, 50 runs, tips 3e5 N/m | laws close on | K_O (rad/s) | p_f = p_i | passed | failed per criterion | in-plane max (mm) |")
print("|---|---|---|---|---|---|---|")
rows = [("mc_ft_3e5", "ft", 50, "5e-3"), ("mc_observer_3e5", "observer", 50, "5e-3"),
        ("mc_observer_k50_pf2e-3", "observer", 50, "2e-3"), ("mc_observer_k50_pf1e-3", "observer", 50, "1e-3"),
        ("mc_observer_k50_pf5e-4", "observer", 50, "5e-4"), ("mc_observer_k20_pf1e-3", "observer", 20, "1e-3"),
        ("mc_observer_k100_pf1e-3", "observer", 100, "1e-3"), ("mc_ft_k100_pf1e-3", "ft", 100, "1e-3"),
        ("mc_sensorless_paper_laws", "observer, paper's laws", 100, "1e-3")]
for name, src, k, pf in rows:
    s = batch(name)
    fails = ", ".join(f"{k2} {v['failed']}" for k2, v in s["criteria"].items() if v["failed"]) or "-"
    print(f"| `{name}` | {src} | {k} | {pf} | {s['passed']} | {fails} | {s['metrics']['inplane_error_final_m']['max']*1e3:.1f} |")

# the verdicts of mc_observer_3e5 by the model's task-space inertia error along W.y
print()
import csv
err = {r["seed"]: float(r["dL_y_kg"]) for r in csv.DictReader(open(os.path.join(HERE, "task_inertia_error.csv")))}
runs = list(csv.DictReader(open(os.path.join(HERE, "mc_observer_3e5", "runs.csv"))))
print("| Λ̂_yy − Λ_yy (kg), `mc_observer_3e5` | runs | passed | failed ring_held |")
print("|---|---|---|---|")
for lo, hi in [(-130, -60), (-60, 0), (0, 60), (60, 105), (105, 130)]:
    sel = [r for r in runs if lo <= err[r["seed"]] < hi]
    print(f"| [{lo}, {hi}) | {len(sel)} | {sum(r['pass'] == 'true' for r in sel)} | {sum('ring_held' in r['failed'].split() for r in sel)} |")

print()
print("| `paper_sensorless.toml` with | pass | failed criteria | push RMS (N) | hold RMS (N) | in-plane (mm) | estimate RMS f_y in contact (N) | estimate's mean C.y force in the hold (N) |")
print("|---|---|---|---|---|---|---|---|")
for tag in sorted(n[3:] for n in os.listdir(D) if n.startswith("sl_")):
    s = load("sl_" + tag)
    f = lambda v: "-" if v is None else f"{v:.1f}"
    failed = ", ".join(c["name"] for c in s["criteria"] if not c["pass"]) or "-"
    m = s["sensing"].get("estimate_force_y_mean_n")
    print(f"| {tag} | {s['pass']} | {failed} | {f(s['force_y_push_rms_error_n'])} | {f(s['force_y_hold_rms_error_n'])} | {s['inplane_error_final_m']*1e3:.2f} | {s['sensing']['estimate_C']['fy_n']['rms']:.1f} | {f(m)} |")
