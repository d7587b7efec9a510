#!/usr/bin/env python3
"""What a regeneration moved (issue 30): for every committed runs.csv (batches) and every
summary.json of a single run or a ring under results/, the value at git revision REV
(default HEAD) against the working tree's: pass counts, and the median and range of the
headline outcomes. Prints Markdown, one section a directory; writes nothing.

  python3 tools/what_moved.py [REV] [results/SUBDIR ...]"""
import csv, io, json, os, statistics, subprocess, sys

ROOT = os.path.join(os.path.dirname(__file__), "..")
HEAD = ["inplane_tangential_final_m", "inplane_radial_final_m", "face_angle_final_rad",
        "torque_x_align_mean_nm", "force_y_hold_rms_error_n", "force_y_push_rms_error_n",
        "tip_impact_peak_n", "t_aligned_s"]
SCALE = {"inplane_tangential_final_m": (1e3, "mm"), "inplane_radial_final_m": (1e3, "mm"),
         "face_angle_final_rad": (1e3, "mrad")}


def old(rev, path):
    try:
        return subprocess.run(["git", "show", f"{rev}:{path}"], cwd=ROOT, capture_output=True,
                              check=True, text=True).stdout
    except subprocess.CalledProcessError:
        return None


def num(v):
    try:
        x = float(v)
        return None if x != x else x
    except (TypeError, ValueError):
        return None


def stats(rows, k):
    s, u = SCALE.get(k, (1.0, ""))
    v = [num(r.get(k)) for r in rows]
    v = [x * s for x in v if x is not None]
    if not v:
        return "-"
    return f"{statistics.median(v):.3g} [{min(v):.3g}, {max(v):.3g}]{(' ' + u) if u else ''}"


def batch(rev, rel):
    new = list(csv.DictReader(open(os.path.join(ROOT, rel))))
    o = old(rev, rel)
    before = list(csv.DictReader(io.StringIO(o))) if o else []
    out = [f"### {os.path.dirname(rel)} ({len(new)} runs)", "", "| metric | before | now |", "|---|---|---|"]
    p = lambda rows: f"{sum(r.get('pass') == 'true' for r in rows)}/{len(rows)}" if rows else "-"
    out.append(f"| passed | {p(before)} | {p(new)} |")
    for k in HEAD:
        if new and k in new[0]:
            out.append(f"| {k} | {stats(before, k) if before else '-'} | {stats(new, k)} |")
    return out + [""]


def single(rev, rel):
    new = json.load(open(os.path.join(ROOT, rel)))
    o = old(rev, rel)
    before = json.loads(o) if o else {}
    keys = [k for k in ["pass"] + HEAD if k in new]
    cells = []
    for k in keys:
        s, u = SCALE.get(k, (1.0, ""))
        f = lambda d: (f"{d[k] * s:.4g}" if isinstance(d.get(k), (int, float)) and not isinstance(d.get(k), bool) else str(d.get(k, "-")))
        if f(before) != f(new):
            cells.append(f"{k}: {f(before)} -> {f(new)}{(' ' + u) if u else ''}")
    return [f"- `{rel}`: " + ("; ".join(cells) if cells else "unchanged in these keys")]


def main():
    args = sys.argv[1:]
    rev = args.pop(0) if args and not args[0].startswith("results") else "HEAD"
    dirs = args or ["results"]
    for d in dirs:
        for base, _, files in sorted(os.walk(os.path.join(ROOT, d))):
            rel = os.path.relpath(base, ROOT)
            if "runs.csv" in files:
                print("\n".join(batch(rev, os.path.join(rel, "runs.csv"))))
            elif "summary.json" in files and "/seg" not in rel:
                print("\n".join(single(rev, os.path.join(rel, "summary.json"))))


if __name__ == "__main__":
    main()
