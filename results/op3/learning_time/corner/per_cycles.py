"""Per 9 gait cycles (windows aligned to the gait phase, so that the gait's own sway
averages out; 5 s windows do not, and beat against the 0.57 s cycle): the trunk's
true mean lateral acceleration in its heading frame (second differences of
truth.trunk_x / truth.trunk_y, turned by truth.trunk_yaw), the accelerometer tilt's
mean roll error (fusion.accel_roll - truth.roll) and the fused roll's
(fusion.roll - truth.roll).
Usage: python3 per_cycles.py OUT_DIR/signals.csv"""
import csv, math, sys

rows = list(csv.DictReader(open(sys.argv[1])))


def g(r, k):
    return float(r[k]) if r.get(k, "") not in ("", "NaN") else float("nan")


t = [g(r, "t") for r in rows]
x = [g(r, "truth.trunk_x") for r in rows]
y = [g(r, "truth.trunk_y") for r in rows]
yaw = [g(r, "truth.trunk_yaw") for r in rows]
ph = [g(r, "raw.gait_phase") for r in rows]
dt = t[1] - t[0]
starts = [i for i in range(1, len(rows)) if ph[i - 1] > 2 and ph[i] < -2]
print("gait period %.4f s" % ((t[starts[-1]] - t[starts[0]]) / (len(starts) - 1)))
for k in range(0, len(starts) - 9, 9):
    a, b = max(starts[k], 1), min(starts[k + 9], len(rows) - 1)
    lat, acc, fus = [], [], []
    for i in range(a, b):
        ax = (x[i + 1] - 2 * x[i] + x[i - 1]) / dt**2
        ay = (y[i + 1] - 2 * y[i] + y[i - 1]) / dt**2
        c, s = math.cos(yaw[i]), math.sin(yaw[i])
        lat.append(-s * ax + c * ay)
        acc.append(g(rows[i], "fusion.accel_roll") - g(rows[i], "truth.roll"))
        fus.append(g(rows[i], "fusion.roll") - g(rows[i], "truth.roll"))
    mean = lambda v: sum(v) / len(v)
    print("%6.1f-%6.1f s | lateral acceleration %+.3f m/s2 | accelerometer roll error %+.2f deg | fused roll error %+.2f deg" % (
        t[a], t[b], mean(lat), math.degrees(mean(acc)), math.degrees(mean(fus))))
