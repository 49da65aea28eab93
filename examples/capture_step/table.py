#!/usr/bin/env python3
"""Falls per condition, push point and impulse from an experiment's trials.csv, and
each condition against a reference condition on the same pushes (paired: the trials
of every condition share seeds and push times), with McNemar's exact test.

    python3 examples/capture_step/table.py OUT_DIR [REFERENCE_CONDITION]

REFERENCE_CONDITION defaults to the first condition in the file.
"""
import csv
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "physics_step"))
from compare import mcnemar_p  # noqa: E402  (the same exact test as the physics-step study)


def main():
    out = sys.argv[1]
    rows = list(csv.DictReader(open(f"{out}/trials.csv")))
    conds = list(dict.fromkeys(r["condition"] for r in rows))
    ref = sys.argv[2] if len(sys.argv) > 2 else conds[0]
    key = lambda r: (r["speed_x"], r["speed_y"], r["speed_theta"], r["point"], r["impulse_ns"])
    cells = defaultdict(lambda: [0, 0])
    by_push = defaultdict(dict)
    for r in rows:
        if r["valid"] != "true":
            continue
        fell = r["fell"] == "true"
        c = cells[(r["condition"],) + key(r)]
        c[0] += fell
        c[1] += 1
        push = key(r) + (r["support_phase"], r["repetition"])
        by_push[push][r["condition"]] = fell
    keys = sorted(set(k[1:] for k in cells))
    print("| speed | point | impulse [N·s] | " + " | ".join(conds) + " |")
    print("| --- | --- | ---: | " + " | ".join("---:" for _ in conds) + " |")
    for k in keys:
        speed = f"({k[0]}, {k[1]}, {k[2]})"
        vals = " | ".join(f"{cells[(c,) + k][0]}/{cells[(c,) + k][1]}" for c in conds)
        print(f"| {speed} | {k[3]} | {k[4]} | {vals} |")
    print()
    print(f"| condition | falls | pushes | vs {ref}: only this falls / only {ref} falls | McNemar p |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for c in conds:
        falls = sum(v[0] for kk, v in cells.items() if kk[0] == c)
        n = sum(v[1] for kk, v in cells.items() if kk[0] == c)
        b = sum(1 for p in by_push.values() if c in p and ref in p and p[c] and not p[ref])
        d = sum(1 for p in by_push.values() if c in p and ref in p and p[ref] and not p[c])
        print(f"| {c} | {falls} | {n} | {b} / {d} | {mcnemar_p(b, d):.3f} |")


if __name__ == "__main__":
    main()
