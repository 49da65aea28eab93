#!/usr/bin/env python3
"""Compares the trials of one experiment run at two integration settings, trial by
trial (examples/physics_step/README.md).

    compare.py A B

A and B are output directories of `upright run` (each with trials.csv), or trials.csv
files (gzipped or not, as in results/physics_step/), of the same scenario and seed at
two settings. Both ran the same trials: the same pushes at
the same times with the same sensor noise, so the outcomes can be paired.

Prints per condition and push point: falls in A and in B out of n, with 95% Wilson
intervals; the discordant pairs (fell in A only, in B only) and the two-sided exact
McNemar p-value, which asks whether B falls more or less often than A on the same
pushes beyond what chance in the discordant pairs gives; then per condition and
impulse the same pooled over the points, and the mean trial duration (the cost).
"""

import csv
import gzip
import os
import math
import sys
from collections import defaultdict


def wilson(k, n, z=1.96):
    """95% Wilson score interval of k successes in n, as (low, high)."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, c - h), min(1.0, c + h))


def mcnemar_p(b, c):
    """Two-sided exact McNemar p-value for b and c discordant pairs."""
    n = b + c
    if n == 0:
        return 1.0
    k = min(b, c)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2**n
    return min(1.0, 2 * tail)


def load(d):
    """The valid trials of an output directory's trials.csv, or of a trials.csv(.gz)."""
    path = f"{d}/trials.csv" if os.path.isdir(d) else d
    opener = gzip.open if path.endswith(".gz") else open
    with opener(path, "rt", newline="") as f:
        rows = list(csv.DictReader(f))
    return {int(r["trial"]): r for r in rows if r["valid"] == "true"}


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if len(args) != 2:
        sys.exit(__doc__)
    a, b = load(args[0]), load(args[1])
    common = sorted(set(a) & set(b))
    only = (len(a) - len(common), len(b) - len(common))
    for i in common:
        ka = (a[i]["condition"], a[i]["point"], a[i]["impulse_ns"], a[i]["seed"])
        kb = (b[i]["condition"], b[i]["point"], b[i]["impulse_ns"], b[i]["seed"])
        if ka != kb:
            sys.exit(f"trial {i} differs between the runs ({ka} vs {kb}): not the same experiment")
    print(f"A = {args[0]}\nB = {args[1]}\n{len(common)} paired valid trials"
          f" ({only[0]} valid in A only, {only[1]} in B only)\n")

    def tally(trials):
        """[n, falls A, falls B, A only, B only, seconds A, seconds B] of paired trials."""
        c = [0, 0, 0, 0, 0, 0.0, 0.0]
        for i in trials:
            fa, fb = a[i]["fell"] == "true", b[i]["fell"] == "true"
            c[0] += 1
            c[1] += fa
            c[2] += fb
            c[3] += fa and not fb
            c[4] += fb and not fa
            c[5] += float(a[i]["duration_s"])
            c[6] += float(b[i]["duration_s"])
        return c

    def table(title, key):
        groups = defaultdict(list)
        for i in common:
            groups[key(a[i])].append(i)
        print(f"### {title}\n")
        print("| condition | " + title.split(" per ")[-1] + " | n | falls A (95%) | falls B (95%) | A only | B only | McNemar p | mean s A | mean s B |")
        print("| --- | --- | ---: | --- | --- | ---: | ---: | ---: | ---: | ---: |")
        for k in sorted(groups):
            n, fa, fb, ao, bo, da, db = tally(groups[k])
            la, ha = wilson(fa, n)
            lb, hb = wilson(fb, n)
            p = mcnemar_p(ao, bo)
            flag = " *" if p < 0.05 else ""
            print(f"| {k[0]} | {k[1]} | {n} | {fa} ({100*la:.0f}–{100*ha:.0f}%) | {fb} ({100*lb:.0f}–{100*hb:.0f}%) "
                  f"| {ao} | {bo} | {p:.3f}{flag} | {da/n:.2f} | {db/n:.2f} |")
        print()

    table("falls per push point", lambda r: (r["condition"], r["point"]))
    table("falls per impulse", lambda r: (r["condition"], f"{float(r['impulse_ns']):.2f}"))
    table("falls per gait target", lambda r: (r["condition"], f"({r['speed_x']}, {r['speed_y']}, {r['speed_theta']})"))
    tot = tally(common)
    print(f"all: {tot[1]}/{tot[0]} falls in A, {tot[2]}/{tot[0]} in B; discordant {tot[3]} (A only) / {tot[4]} (B only),"
          f" McNemar p = {mcnemar_p(tot[3], tot[4]):.3f}; same outcome in {tot[0]-tot[3]-tot[4]} of {tot[0]}")


if __name__ == "__main__":
    main()
