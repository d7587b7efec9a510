#!/usr/bin/env python3
"""Compares two output trees of tools/same_outputs.sh file by file (the refactor check:
every result byte-identical before and after).

    python3 tools/same_outputs.py BASE_DIR NEW_DIR

Prints one line per differing file and a last line `same_outputs: N files identical, M
differ`; exit 0 only if M = 0 and N > 0.

The rules (everything not named here is compared byte for byte: SVG, PNG, CSV, the
scenario.toml copies, stdout captures, the exit-code list):

* JSON (summary.json, compare.json, batch.json, model inspect --json, ...): byte for byte
  after the value of each key in WALL_KEYS is replaced by a placeholder (the key itself
  must stay where it is). `wall_s` is the host's wall-clock time of a run (crates/core/src/sim/run.rs,
  `Instant::elapsed`); a second run of the same binary gives another value. It is the only
  field that differed when the same binary ran the whole list twice (into base/ and new/,
  so the output paths differ too): no timestamps, no host names, and the scenario.toml
  copies name the URDF by the same path from base/ and from new/ (the trees are siblings).
* CSV: byte for byte, unless its header holds a column named in WALL_KEYS (none today:
  runs.csv, rings.csv, compare.csv, ring.csv, placed.csv and joints.csv carry no wall time;
  the rule is there in case a refactor adds one), which is then dropped from both.
* trace.csv: when the two headers hold the same names in another order (a refactor may
  move a controller's column group), the columns are compared by name, cell by cell as
  text. Columns present in one header and not the other are all reported (and the file
  differs), the common ones compared.
"""
import csv
import json
import os
import re
import sys

WALL_KEYS = ("wall_s",)
_NUM = r"-?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?|null"
WALL_RE = re.compile(
    r'("(?:%s)"\s*:\s*)(?:%s)' % ("|".join(re.escape(k) for k in WALL_KEYS), _NUM)
)
MAX_COLS = 12  # differing columns named per file

csv.field_size_limit(1 << 30)


def walk(root):
    out = set()
    for d, _, files in os.walk(root):
        for f in files:
            out.add(os.path.relpath(os.path.join(d, f), root))
    return out


def same_bytes(a, b):
    if os.path.getsize(a) != os.path.getsize(b):
        return False
    with open(a, "rb") as fa, open(b, "rb") as fb:
        while True:
            x, y = fa.read(1 << 20), fb.read(1 << 20)
            if x != y:
                return False
            if not x:
                return True


def json_leaves(v, path=""):
    if isinstance(v, dict):
        for k, x in v.items():
            yield from json_leaves(x, f"{path}.{k}" if path else k)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            yield from json_leaves(x, f"{path}[{i}]")
    else:
        yield path, v


def compare_json(a, b):
    """None if the same but for WALL_KEYS' values, else a reason."""
    ta, tb = (open(p, "rb").read().decode("utf-8", "replace") for p in (a, b))
    na, nb = (WALL_RE.sub(r"\1<wall>", t) for t in (ta, tb))
    if na == nb:
        return None
    try:
        # the literal text of every number, so 1.0 and 1 differ as they do in the bytes
        keep = dict(parse_float=str, parse_int=str)
        la = dict(json_leaves(json.loads(na.replace("<wall>", "0"), **keep)))
        lb = dict(json_leaves(json.loads(nb.replace("<wall>", "0"), **keep)))
    except ValueError as e:
        return f"JSON differs (unparsable: {e})"
    diff = [k for k in sorted(set(la) | set(lb)) if la.get(k, "<absent>") != lb.get(k, "<absent>")]
    if not diff:
        return "JSON differs in layout only (key order or whitespace)"
    shown = "; ".join(f"{k}: {la.get(k, '<absent>')} -> {lb.get(k, '<absent>')}" for k in diff[:4])
    more = f" (+{len(diff) - 4} more)" if len(diff) > 4 else ""
    return f"JSON differs at {len(diff)} value(s): {shown}{more}"


def read_header(p):
    with open(p, newline="") as f:
        return next(csv.reader(f), [])


def compare_columns(a, b, ha, hb, names):
    """Compares the named columns of two CSVs row by row (cells as text). Returns (rows
    differing in count, first differing row, differing column names)."""
    ia = [ha.index(n) for n in names]
    ib = [hb.index(n) for n in names]
    bad, first, rows, uneven = set(), None, 0, False
    with open(a, newline="") as fa, open(b, newline="") as fb:
        ra, rb = csv.reader(fa), csv.reader(fb)
        next(ra, None)
        next(rb, None)
        while True:
            x, y = next(ra, None), next(rb, None)
            if x is None or y is None:
                uneven = x is not None or y is not None
                break
            rows += 1
            if len(x) != len(ha) or len(y) != len(hb):
                bad.add("<row length>")
                first = first or rows
                continue
            for n, i, j in zip(names, ia, ib):
                if x[i] != y[j]:
                    bad.add(n)
                    first = first or rows
    order = [n for n in names if n in bad] + (["<row length>"] if "<row length>" in bad else [])
    return (uneven, first, order)


def cols(v):
    return ", ".join(v[:MAX_COLS]) + (f" (+{len(v) - MAX_COLS} more)" if len(v) > MAX_COLS else "")


def compare_csv(a, b, rel):
    """None if equal under the CSV rules, else a reason."""
    ha, hb = read_header(a), read_header(b)
    trace = os.path.basename(rel).startswith("trace.csv")
    wall = [k for k in WALL_KEYS if k in ha or k in hb]
    if ha == hb and not wall:
        # the same header: the bytes differ; say where
        lengths, first, bad = compare_columns(a, b, ha, hb, ha)
        if lengths:
            return f"CSV differs: row counts differ; columns differing: {cols(bad) or 'none in the common rows'}"
        if not bad:
            return "CSV differs in its text only (quoting or line endings), not in any cell"
        return f"CSV differs from data row {first} in {len(bad)} column(s): {cols(bad)}"
    if not trace and not wall:
        return f"CSV header differs: {','.join(ha)[:200]} -> {','.join(hb)[:200]}"
    only_a = [c for c in ha if c not in hb and c not in WALL_KEYS]
    only_b = [c for c in hb if c not in ha and c not in WALL_KEYS]
    if not trace and (only_a or only_b or [c for c in ha if c not in WALL_KEYS] != [c for c in hb if c not in WALL_KEYS]):
        return f"CSV header differs: {','.join(ha)[:200]} -> {','.join(hb)[:200]}"
    if len(set(ha)) != len(ha) or len(set(hb)) != len(hb):
        return "CSV header differs and repeats a column name"
    common = [c for c in ha if c in hb and c not in WALL_KEYS]
    lengths, first, bad = compare_columns(a, b, ha, hb, common)
    reasons = []
    if only_a:
        reasons.append(f"columns only in base: {', '.join(only_a)}")
    if only_b:
        reasons.append(f"columns only in new: {', '.join(only_b)}")
    if lengths:
        reasons.append("row counts differ")
    if bad:
        reasons.append(f"from data row {first} {len(bad)} column(s) differ: {cols(bad)}")
    if reasons:
        return "CSV differs: " + "; ".join(reasons)
    return None  # the same cells, columns reordered (trace.csv) or a wall column dropped


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: same_outputs.py BASE_DIR NEW_DIR")
    base, new = sys.argv[1], sys.argv[2]
    fa, fb = walk(base), walk(new)
    same, differ, notes = 0, 0, []
    for rel in sorted(fa | fb):
        if rel not in fb:
            print(f"DIFF {rel}: only in base")
            differ += 1
            continue
        if rel not in fa:
            print(f"DIFF {rel}: only in new")
            differ += 1
            continue
        a, b = os.path.join(base, rel), os.path.join(new, rel)
        if same_bytes(a, b):
            same += 1
            continue
        if rel.endswith(".json"):
            why = compare_json(a, b)
            note = "identical but for wall_s"
        elif ".csv" in os.path.basename(rel):
            why = compare_csv(a, b, rel)
            note = "identical cells, columns reordered or a wall-time column dropped"
        else:
            why = "bytes differ"
        if why is None:
            same += 1
            notes.append(note)
        else:
            print(f"DIFF {rel}: {why}")
            differ += 1
    byte = same - len(notes)
    by_note = {n: notes.count(n) for n in sorted(set(notes))}
    detail = "".join(f", {c} {n}" for n, c in by_note.items())
    print(f"(of the identical: {byte} byte for byte{detail})")
    print(f"same_outputs: {same} files identical, {differ} differ")
    sys.exit(0 if differ == 0 and same > 0 else 1)


if __name__ == "__main__":
    main()
