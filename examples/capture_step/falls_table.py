#!/usr/bin/env python3
"""The capture-step issue's figures on the full falls.ron: the trials of a new
condition (examples/capture_step/falls_capture_step.ron) joined with the committed
run's (results/falls_0.3.0/trials.csv.gz) on the same pushes (a trial's seed depends on its
push only, checked here), and

- the working point (where "no reaction" falls 10% of the time, linear between
  levels) and every condition's fall probability there, with the share of the falls
  it prevents;
- falls of 60 at trunk_left and trunk_right, 0.25-0.35 N·s;
- the impulse at which each condition falls half the time;
- the lowest impulse at which each condition falls at all;
- per push point and impulse, the new condition against a reference condition
  (default "+ dynamic crouch") on the paired pushes, McNemar's exact test; the
  cells where the new one falls more often with p < 0.05 are listed.

    python3 examples/capture_step/falls_table.py NEW_TRIALS_CSV OLD_TRIALS_CSV[.gz] [REFERENCE]
"""
import csv
import gzip
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "physics_step"))
from compare import mcnemar_p  # noqa: E402


def read(path):
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt") as f:
        return list(csv.DictReader(f))


def push_key(r):
    return (r["speed_x"], r["speed_y"], r["speed_theta"], r["point"], r["impulse_ns"],
            r["support_phase"], r["repetition"])


def crossing(curve, level):
    """First impulse where the curve [(x, p)] reaches `level`, linear between levels."""
    for (x0, p0), (x1, p1) in zip(curve, curve[1:]):
        if p0 >= level:
            return x0
        if p1 >= level:
            return x0 + (x1 - x0) * (level - p0) / (p1 - p0)
    return curve[-1][0] if curve and curve[-1][1] >= level else None


def value_at(curve, x):
    for (x0, p0), (x1, p1) in zip(curve, curve[1:]):
        if x0 <= x <= x1:
            return p0 + (p1 - p0) * (x - x0) / (x1 - x0)
    return None


def main():
    new_rows, old_rows = read(sys.argv[1]), read(sys.argv[2])
    ref = sys.argv[3] if len(sys.argv) > 3 else "+ dynamic crouch"
    seeds = {push_key(r): r["seed"] for r in old_rows}
    mismatched = sum(1 for r in new_rows if seeds.get(push_key(r)) != r["seed"])
    if mismatched:
        sys.exit(f"{mismatched} trials have no push of the same seed in {sys.argv[2]}")
    rows = old_rows + new_rows
    conds = list(dict.fromkeys(r["condition"] for r in rows))
    new = list(dict.fromkeys(r["condition"] for r in new_rows))
    fell = defaultdict(dict)  # push -> condition -> fell
    for r in rows:
        if r["valid"] == "true":
            fell[push_key(r)][r["condition"]] = r["fell"] == "true"
    level = defaultdict(lambda: [0, 0])
    point_level = defaultdict(lambda: [0, 0])
    for k, by in fell.items():
        for c, f in by.items():
            level[(c, round(float(k[4]), 6))][0] += f
            level[(c, round(float(k[4]), 6))][1] += 1
            point_level[(c, k[3], round(float(k[4]), 6))][0] += f
            point_level[(c, k[3], round(float(k[4]), 6))][1] += 1
    impulses = sorted({x for (_, x) in level})
    curve = {c: [(x, level[(c, x)][0] / level[(c, x)][1]) for x in impulses if level[(c, x)][1]]
             for c in conds}
    wp = crossing(curve["no reaction"], 0.10)
    base = value_at(curve["no reaction"], wp)
    print(f"working point (no reaction falls 10%): {wp:.4f} N·s\n")
    print("| condition | falls at the working point | prevented | impulse at 50% falls [N·s] | lowest impulse with a fall [N·s] |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for c in conds:
        p = value_at(curve[c], wp)
        half = crossing(curve[c], 0.5)
        first = next((x for x, q in curve[c] if q > 0), None)
        print(f"| {c} | {100 * p:.2f}% | {100 * (1 - p / base):.0f}% | "
              f"{'–' if half is None else f'{half:.3f}'} | {first:.2f} |")
    print("\nFalls of 60 pushes per point:\n")
    print("| impulse [N·s] | point | " + " | ".join(conds) + " |")
    print("| ---: | --- | " + " | ".join("---:" for _ in conds) + " |")
    for x in (0.25, 0.3, 0.35):
        for pt in ("trunk_left", "trunk_right"):
            cells = " | ".join(f"{point_level[(c, pt, x)][0]}" for c in conds)
            print(f"| {x} | {pt} | {cells} |")
    print(f"\nAgainst {ref!r}, per point and impulse (paired pushes, McNemar's exact test);"
          " cells where the new condition falls more often with p < 0.05:\n")
    worse = []
    for c in new:
        for pt in sorted({k[3] for k in fell}):
            for x in impulses:
                pairs = [by for k, by in fell.items()
                         if k[3] == pt and round(float(k[4]), 6) == x and c in by and ref in by]
                b = sum(1 for by in pairs if by[c] and not by[ref])
                d = sum(1 for by in pairs if by[ref] and not by[c])
                p = mcnemar_p(b, d)
                if b > d and p < 0.05:
                    worse.append((c, pt, x, b, d, p))
    if worse:
        for c, pt, x, b, d, p in worse:
            print(f"- {c}, {pt} at {x} N·s: only it falls {b}, only {ref!r} falls {d}, p = {p:.3f}")
    else:
        print("- none")


if __name__ == "__main__":
    main()
