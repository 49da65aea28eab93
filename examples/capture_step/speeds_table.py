#!/usr/bin/env python3
"""The capture-step issue's figures on scenarios/falls_speeds.ron: from one run's
trials.csv (every condition on the same seeded pushes),

- per gait speed and pooled over the speeds: the working point (where "no reaction"
  falls 10% of the time, linear between impulse levels), every condition's fall
  probability there and the share of the falls it prevents;
- per speed and push point (all impulses and phases together): the falls of each
  condition, and the new condition against "no reaction" on the paired pushes
  (McNemar's exact test); the cells where it falls more often with p < 0.05 are
  listed, and so are the single impulse levels where it does.

    python3 examples/capture_step/speeds_table.py TRIALS_CSV [CONDITION]

CONDITION defaults to "+ capture step".
"""
import os
import sys
from collections import defaultdict

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "physics_step"))
from compare import mcnemar_p  # noqa: E402
from falls_table import crossing, read as read_all, value_at  # noqa: E402

BASE = "no reaction"


def read(path):
    """The valid push trials of a trials.csv(.gz)."""
    return [r for r in read_all(path) if r["valid"] == "true" and r["disturbance"] == "push"]


def speed_of(r):
    return f"({r['speed_x']}, {r['speed_y']}, {r['speed_theta']})"


def push_key(r):
    return (speed_of(r), r["point"], r["impulse_ns"], r["support_phase"], r["repetition"])


def curve(rows):
    """[(impulse, fall probability)] sorted by impulse."""
    n, f = defaultdict(int), defaultdict(int)
    for r in rows:
        x = float(r["impulse_ns"])
        n[x] += 1
        f[x] += r["fell"] == "true"
    return [(x, f[x] / n[x]) for x in sorted(n)]


def working_point_rows(label, rows, conditions):
    by = defaultdict(list)
    for r in rows:
        by[r["condition"]].append(r)
    wp = crossing(curve(by[BASE]), 0.10)
    if wp is None:
        return [f"| {label} | – | " + " | ".join("–" for _ in conditions) + " |"]
    base = value_at(curve(by[BASE]), wp)
    cells = []
    for c in conditions:
        p = value_at(curve(by[c]), wp)
        prevented = "" if c == BASE or not base else f", {100 * (1 - p / base):.0f}% prevented"
        cells.append(f"{100 * p:.2f}%{prevented}")
    return [f"| {label} | {wp:.3f} | " + " | ".join(cells) + " |"]


def main():
    rows = read(sys.argv[1])
    new = sys.argv[2] if len(sys.argv) > 2 else "+ capture step"
    conditions = list(dict.fromkeys(r["condition"] for r in rows))
    if BASE not in conditions or new not in conditions:
        sys.exit(f"need conditions {BASE!r} and {new!r}; the file has {conditions}")
    speeds = list(dict.fromkeys(speed_of(r) for r in rows))

    print("Working point (no reaction falls 10%) and the falls there:\n")
    print("| speed | working point [N·s] | " + " | ".join(conditions) + " |")
    print("| --- | ---: | " + " | ".join("---:" for _ in conditions) + " |")
    for s in speeds:
        for line in working_point_rows(s, [r for r in rows if speed_of(r) == s], conditions):
            print(line)
    for line in working_point_rows("pooled", rows, conditions):
        print(line)

    fell = {}
    for r in rows:
        fell[(r["condition"],) + push_key(r)] = r["fell"] == "true"
    points = list(dict.fromkeys(r["point"] for r in rows))
    print("\nFalls per speed and push point (all impulses and phases):\n")
    print("| speed | point | pushes | " + " | ".join(conditions) + f" | {new} vs {BASE}: only it / only {BASE} falls, p |")
    print("| --- | --- | ---: | " + " | ".join("---:" for _ in conditions) + " | --- |")
    worse, worse_levels = [], []
    for s in speeds:
        for p in points:
            keys = [k for k in fell if k[0] == BASE and k[1] == s and k[2] == p]
            counts = [sum(fell.get((c,) + k[1:], False) for k in keys) for c in conditions]
            b = sum(1 for k in keys if fell.get((new,) + k[1:], False) and not fell[k])
            c = sum(1 for k in keys if fell[k] and not fell.get((new,) + k[1:], False))
            pv = mcnemar_p(b, c)
            if b > c and pv < 0.05:
                worse.append(f"{s} {p}: {b} / {c}, p = {pv:.3f}")
            print(f"| {s} | {p} | {len(keys)} | " + " | ".join(map(str, counts)) + f" | {b} / {c}, {pv:.3f} |")
            for imp in sorted({k[3] for k in keys}, key=float):
                ks = [k for k in keys if k[3] == imp]
                b = sum(1 for k in ks if fell.get((new,) + k[1:], False) and not fell[k])
                c = sum(1 for k in ks if fell[k] and not fell.get((new,) + k[1:], False))
                pv = mcnemar_p(b, c)
                if b > c and pv < 0.05:
                    worse_levels.append(f"{s} {p} at {imp} N·s: {b} / {c}, p = {pv:.3f}")
    print(f"\nSpeed and point cells where {new!r} falls more often than {BASE!r} (p < 0.05):\n")
    print("\n".join(f"- {w}" for w in worse) if worse else "- none")
    print("\nSingle impulse levels where it does:\n")
    print("\n".join(f"- {w}" for w in worse_levels) if worse_levels else "- none")


if __name__ == "__main__":
    main()
