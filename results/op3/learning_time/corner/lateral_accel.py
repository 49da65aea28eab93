"""Per 5 s of a run's signals.csv: the trunk's true mean lateral acceleration in its
heading frame (second differences of truth.trunk_x, truth.trunk_y per tick, turned by
truth.trunk_yaw), as m/s² and as the roll an accelerometer reads from it, beside the
accelerometer tilt's mean roll error (fusion.accel_roll - truth.roll).
Usage: python3 lateral_accel.py OUT_DIR/signals.csv"""
import csv, math, sys

rows = list(csv.DictReader(open(sys.argv[1])))


def g(r, k):
    return float(r[k]) if r.get(k, "") not in ("", "NaN") else float("nan")


t = [g(r, "t") for r in rows]
x = [g(r, "truth.trunk_x") for r in rows]
y = [g(r, "truth.trunk_y") for r in rows]
yaw = [g(r, "truth.trunk_yaw") for r in rows]
dt = t[1] - t[0]
lat = []
for i in range(1, len(rows) - 1):
    ax = (x[i + 1] - 2 * x[i] + x[i - 1]) / dt**2
    ay = (y[i + 1] - 2 * y[i] + y[i - 1]) / dt**2
    c, s = math.cos(yaw[i]), math.sin(yaw[i])
    lat.append((t[i], -s * ax + c * ay))
for a in range(0, int(t[-1]) - 4, 5):
    sel = [v for (tt, v) in lat if a <= tt < a + 5]
    rs = [r for r in rows if a <= g(r, "t") < a + 5]
    m = sum(sel) / len(sel)
    err = sum(g(r, "fusion.accel_roll") - g(r, "truth.roll") for r in rs) / len(rs)
    print("%3d-%3d s | trunk's mean lateral acceleration %+.3f m/s2 (%+.2f deg of roll) | accelerometer roll error %+.2f deg" % (
        a, a + 5, m, math.degrees(m / 9.81), math.degrees(err)))
