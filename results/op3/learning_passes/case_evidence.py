#!/usr/bin/env python3
"""Per gait period, the case evidence of each sensor (eqn 7, P_x,s2) recomputed from a
run's signals.csv against a model's mean at one support speed, next to the detector's
case and filtered P_s2: which sensor decides the case.

    python3 case_evidence.py MODEL.ron "vx,vy,vt" signals.csv [t_from t_to]

Bins the fused attitude (fusion.*) of each period (periods split where the gait phase
wraps) on 16 phase bins, compares it with the model mean as it is (e1) and mirrored
(e2) and prints e1 / (e1 + e2) per sensor, and the period's mean fused roll less the
model's roll mean (a0): roll, roll rate, pitch, pitch rate, as the
paper's eqn 7 compares (everything, the tilts with their means). A reading of the
signals, not the detector's own numbers (it bins on 64 bins and uses the model of the
period's speed).
"""
import csv
import math
import re
import sys

NAMES = ["roll", "roll_rate", "pitch", "pitch_rate"]


def model_means(path, speed):
    text = open(path).read()
    for block in re.split(r"\n        \(\n            speed: ", text)[1:]:
        sp = tuple(float(v) for v in re.match(r"\(([^)]*)\)", block).group(1).split(","))
        if sp != speed:
            continue
        means = {}
        for name in NAMES:
            m = re.search(name + r": \(\s*mean: \[([^\]]*)\]", block)
            means[name] = [float(v) for v in m.group(1).split(",") if v.strip()]
        return means
    sys.exit(f"{path}: no support model at {speed}")


def fourier(c, th):
    s = c[0]
    for k in range(1, (len(c) - 1) // 2 + 1):
        s += c[2 * k - 1] * math.cos(k * th) + c[2 * k] * math.sin(k * th)
    return s


def main():
    means = model_means(sys.argv[1], tuple(float(v) for v in sys.argv[2].split(",")))
    t0, t1 = (float(sys.argv[4]), float(sys.argv[5])) if len(sys.argv) > 5 else (20.0, 1e9)
    rows = list(csv.DictReader(open(sys.argv[3])))
    n = 16
    periods, cur, prev = [], [], None
    for x in rows:
        if float(x["t"]) < 20.0:
            continue
        ph = float(x["raw.gait_phase"]) % (2 * math.pi)
        if prev is not None and ph < prev - math.pi:
            periods.append(cur)
            cur = []
        cur.append(x)
        prev = ph
    print("t_start case p_s2 | P_s2: roll roll_rate pitch pitch_rate | roll mean - model's, deg"
          f" (model's {math.degrees(means['roll'][0]):+.2f})")
    for p in periods:
        t = float(p[0]["t"])
        if not t0 <= t <= t1:
            continue
        bins = {k: [[] for _ in range(n)] for k in NAMES}
        for x in p:
            j = int((float(x["raw.gait_phase"]) % (2 * math.pi)) / (2 * math.pi) * n) % n
            for k in NAMES:
                bins[k][j].append(float(x["fusion." + k]))
        if any(not b for b in bins["roll"]):
            continue
        out = []
        for k in NAMES:
            d = [sum(b) / len(b) for b in bins[k]]
            th = [2 * math.pi * (j + 0.5) / n for j in range(n)]
            sign = -1 if k.startswith("roll") else 1
            m = [fourier(means[k], a) for a in th]
            e1 = sum((a - b) ** 2 for a, b in zip(d, m)) / n
            e2 = sum((sign * d[(j + n // 2) % n] - m[j]) ** 2 for j in range(n)) / n
            out.append(e1 / (e1 + e2))
        roll_mean = sum(float(x["fusion.roll"]) for x in p) / len(p)
        print(f"{t:7.2f} {p[-1]['attitude.case']} {float(p[-1]['attitude.p_s2']):.2f} | "
              + " ".join(f"{v:.2f}" for v in out)
              + f" | {math.degrees(roll_mean - means['roll'][0]):+.2f}")


if __name__ == "__main__":
    main()
