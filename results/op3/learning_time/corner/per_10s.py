"""Per 10 s of a run's signals.csv: the fused roll's and the accelerometer's mean
error against the truth, the fusion's roll-gyro bias estimate, the attitude
indicator's mean roll deviation (σ) and its false alarms (τ > 0.5).
Usage: python3 per_10s.py OUT_DIR/signals.csv"""
import csv, math, sys

rows = list(csv.DictReader(open(sys.argv[1])))


def g(r, k):
    return float(r[k]) if r[k] not in ("", "NaN") else float("nan")


for a in range(0, int(g(rows[-1], "t")), 10):
    sel = [r for r in rows if a <= g(r, "t") < a + 10]
    m = lambda k: sum(g(r, k) for r in sel) / len(sel)
    fa = 100 * sum(g(r, "attitude.tau") > 0.5 for r in sel) / len(sel)
    print("%3d-%3d s | fused - true roll %+.2f deg | accel - true roll %+.2f deg | roll bias %+.2f deg/s | mean delta roll %+.2f | false alarms %.1f%%" % (
        a, a + 10,
        math.degrees(m("fusion.roll") - m("truth.roll")),
        math.degrees(m("fusion.accel_roll") - m("truth.roll")),
        math.degrees(m("fusion.roll_bias")),
        m("attitude.delta_roll"), fa))
