#!/usr/bin/env python3
"""The cost tables of results/bench.md (issue 6): engine configurations against the paper's
fidelity criteria, cost against segment pieces, controller rate and Monte Carlo size.
Run from the crate root after `cargo build --release`; writes results/bench_tables.json
and prints the Markdown tables. About 15 minutes on 2 quiet cores."""
import json, subprocess, sys, time, os, tempfile

E = "./target/release/erector"
P = "scenarios/paper.toml"


def sh(args, check=False):
    r = subprocess.run(args, capture_output=True, text=True)
    if check and r.returncode != 0:
        sys.exit(f"{' '.join(args)}: {r.stderr}")
    return r


def sets(kv):
    out = []
    for s in kv:
        out += ["--set", s]
    return out


def loop(kv):
    r = sh([E, "bench", P, "--loop-only", "--json"] + sets(kv), check=True)
    return json.loads(r.stdout)


def run(kv):
    d = tempfile.mkdtemp()
    sh([E, "run", P, "--quiet", "--out", d] + sets(kv))
    return json.load(open(f"{d}/summary.json"))


def mc(kv, runs=50, mem=False):
    d = tempfile.mkdtemp()
    cmd = [E, "montecarlo", P, "--runs", str(runs), "--jobs", "2", "--quiet", "--out", d] + sets(kv)
    if mem:
        cmd = ["/usr/bin/time", "-f", "%M"] + cmd
    t = time.time()
    r = sh(cmd)
    wall = time.time() - t
    s = json.load(open(f"{d}/summary.json"))
    rss = int(r.stderr.strip().splitlines()[-1]) / 1024 if mem else None
    return s, wall, rss


# TIMING_ONLY=1: keep the criteria columns of results/bench_tables.json, measure the times
# again (on a quiet machine)
TIMING_ONLY = os.environ.get("TIMING_ONLY") == "1"
old = json.load(open("results/bench_tables.json")) if TIMING_ONLY else None
out = {"configs": [], "pieces": [], "rates": [], "mc": []}
configs = [
    ("4 iterations, 24 pieces, dt 1 ms (last session's default)", ["sim.solver_iterations=4", "segment.pieces=24"]),
    ("2 iterations, 24 pieces", ["sim.solver_iterations=2", "segment.pieces=24"]),
    ("1 iteration, 24 pieces", ["sim.solver_iterations=1", "segment.pieces=24"]),
    ("4 iterations, 8 pieces", ["sim.solver_iterations=4", "segment.pieces=8"]),
    ("1 iteration, 8 pieces (paper.toml now)", []),
    ("1 iteration, 8 pieces, dt 2 ms, 500 Hz controller", ["sim.dt_s=0.002", "controller.rate_hz=500"]),
    ("2 iterations, 8 pieces, dt 2 ms, 500 Hz controller", ["sim.dt_s=0.002", "controller.rate_hz=500", "sim.solver_iterations=2"]),
]
for ci, (name, kv) in enumerate(configs):
    l = loop(kv)
    if TIMING_ONLY:
        row = old["configs"][ci]
        row["loop_us_per_ms"] = l["loop_us_per_sim_ms_engine"]
        row["engine_us_per_ms"] = l["engine_us_per_sim_ms_engine"]
        out["configs"].append(row)
        continue
    p = run(kv)
    m, wall, _ = mc(kv)
    met = m["metrics"]
    fy = met["force_y_mean_n"]
    spread = (fy["max"] - fy["min"]) / fy["median"]
    row = dict(name=name, sets=kv, loop_us_per_ms=l["loop_us_per_sim_ms_engine"],
               engine_us_per_ms=l["engine_us_per_sim_ms_engine"],
               paper_pass=p["pass"], paper_align_nm=p["torque_x_align_mean_nm"],
               paper_peak_nm=p["torque_x_peak_nm"], paper_angle_mrad=p["face_angle_final_rad"] * 1e3,
               paper_force_std_n=p["force_y_std_n"], paper_inplane_mm=p["inplane_error_final_m"] * 1e3,
               mc_passed=m["passed"], mc_runs=m["runs"], mc_force_spread=spread,
               mc_peak_max_nm=met["torque_x_peak_nm"]["max"], mc_wall_s=wall)
    out["configs"].append(row)
    print(row, file=sys.stderr)
for n in [8, 16, 24, 32, 64]:
    l = loop([f"segment.pieces={n}"])
    out["pieces"].append(dict(pieces=n, engine=l["loop_us_per_sim_ms_engine"], analytic=l["loop_us_per_sim_ms_analytic"],
                              engine_step=l["engine_us_per_sim_ms_engine"]))
    print(out["pieces"][-1], file=sys.stderr)
for hz, dt in [(500, 0.001), (1000, 0.001), (2000, 0.0005)]:
    kv = [f"controller.rate_hz={hz}", f"sim.dt_s={dt}"]
    l = loop(kv)
    ok = old["rates"][len(out["rates"])]["paper_pass"] if TIMING_ONLY else run(kv)["pass"]
    out["rates"].append(dict(rate_hz=hz, dt_s=dt, engine=l["loop_us_per_sim_ms_engine"], analytic=l["loop_us_per_sim_ms_analytic"],
                             paper_pass=ok))
    print(out["rates"][-1], file=sys.stderr)
for n in [10, 50, 200]:
    m, wall, rss = mc([], runs=n, mem=True)
    out["mc"].append(dict(runs=n, wall_s=wall, runs_per_s=n / wall, peak_rss_mb=rss, passed=m["passed"]))
    print(out["mc"][-1], file=sys.stderr)
json.dump(out, open("results/bench_tables.json", "w"), indent=1)

print("| configuration | µs per simulated ms (loop / inside the engine) | paper run: pass, τx align / raw peak, face angle, C.y force std while pushed, in-plane error | Monte Carlo 50: passed, force spread, max raw τx peak |")
print("|---|---|---|---|")
for r in out["configs"]:
    print(f"| {r['name']} | {r['loop_us_per_ms']:.1f} / {r['engine_us_per_ms']:.1f} | {'yes' if r['paper_pass'] else 'no'}, {r['paper_align_nm']:.0f} / {r['paper_peak_nm']:.0f} N m, {r['paper_angle_mrad']:.2f} mrad, {r['paper_force_std_n']:.1f} N, {r['paper_inplane_mm']:.1f} mm | {r['mc_passed']}/{r['mc_runs']}, {100*r['mc_force_spread']:.2f}%, {r['mc_peak_max_nm']:.0f} N m |")
print()
print("| segment pieces | engine loop µs/ms (inside world.step) | analytic loop µs/ms |")
print("|---|---|---|")
for r in out["pieces"]:
    print(f"| {r['pieces']} | {r['engine']:.1f} ({r['engine_step']:.1f}) | {r['analytic']:.1f} |")
print()
print("| controller rate (plant dt) | engine loop µs/ms | analytic loop µs/ms | paper criteria |")
print("|---|---|---|---|")
for r in out["rates"]:
    print(f"| {r['rate_hz']} Hz ({r['dt_s']*1e3:g} ms) | {r['engine']:.1f} | {r['analytic']:.1f} | {'pass' if r['paper_pass'] else 'fail'} |")
print()
print("| Monte Carlo runs (2 jobs) | wall (s) | runs/s | peak memory (MB) | passed |")
print("|---|---|---|---|---|")
for r in out["mc"]:
    print(f"| {r['runs']} | {r['wall_s']:.1f} | {r['runs_per_s']:.2f} | {r['peak_rss_mb']:.0f} | {r['passed']} |")
