#!/usr/bin/env python3
"""Falls per condition, speed and push point of two or more runs of one experiment's
pushes (paired by push: speed, point, impulse, support phase, repetition), the second
against the first with McNemar's exact test on the paired pushes:

    python3 examples/capture_step/paired_table.py LABEL1=DIR1[:CONDITION] LABEL2=DIR2[:CONDITION] [...]

Each DIR holds a trials.csv or trials.csv.gz. Without CONDITION every condition of
the runs is tabled, paired condition by condition; with it, only that condition of
that run, so two conditions of one run can be set against each other
(`a=out/x:+ capture step` `b=out/x:+ capture step, sagittal`).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "physics_step"))
from compare import mcnemar_p  # noqa: E402
from falls_table import read as read_trials  # noqa: E402
from speeds_table import speed_of  # noqa: E402

ALL = "all"


def read(arg):
    """(label, {(condition, speed, point, impulse, phase, repetition): fell})."""
    label, rest = arg.split("=", 1)
    directory, _, condition = rest.partition(":")
    path = os.path.join(directory, "trials.csv")
    if not os.path.exists(path):
        path += ".gz"
    falls = {}
    for r in read_trials(path):
        if r["valid"] != "true" or r["disturbance"] != "push":
            continue
        if condition and r["condition"] != condition:
            continue
        name = ALL if condition else r["condition"]
        key = (name, speed_of(r), r["point"], r["impulse_ns"], r["support_phase"], r["repetition"])
        falls[key] = r["fell"] == "true"
    return label, falls


def main():
    runs = [read(a) for a in sys.argv[1:]]
    if len(runs) < 1:
        sys.exit(__doc__)
    first = runs[0][1]
    conditions = sorted({k[0] for k in first})
    speeds = sorted({k[1] for k in first})
    points = sorted({k[2] for k in first})
    print("| condition | speed | point | " + " | ".join(l for l, _ in runs)
          + " | 2nd against 1st: only 2nd falls / only 1st falls, p |")
    print("|" + " --- |" * (4 + len(runs)))
    for c in conditions:
        for sp in speeds + [ALL]:
            for pt in points + [ALL]:
                if sp == ALL and pt != ALL:
                    continue
                keys = [k for k in first if k[0] == c and sp in (ALL, k[1]) and pt in (ALL, k[2])]
                keys = [k for k in keys if all(k in m for _, m in runs)]
                if not keys:
                    continue
                falls = [sum(m[k] for k in keys) for _, m in runs]
                if len(runs) > 1:
                    a, b = runs[0][1], runs[1][1]
                    only2 = sum(b[k] and not a[k] for k in keys)
                    only1 = sum(a[k] and not b[k] for k in keys)
                    test = f"{only2} / {only1}, {mcnemar_p(only2, only1):.3f}"
                else:
                    test = "–"
                cells = " | ".join(f"{x}/{len(keys)}" for x in falls)
                print(f"| {c} | {sp} | {pt} | {cells} | {test} |")


if __name__ == "__main__":
    main()
