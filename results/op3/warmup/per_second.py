"""Per second of a run's signals.csv: the attitude indicator's largest tau, the
smallest speed scale, the share of ticks with slow_down / stop_walk active, the share
of ticks where capture_step has its reference (dev_x finite), and the largest true
roll. Usage: python3 per_second.py OUT_DIR/signals.csv"""
import csv, math, sys

rows = list(csv.DictReader(open(sys.argv[1])))


def g(x, k):
    v = x.get(k, "")
    return float(v) if v not in ("", "NaN") else float("nan")


print("s  | max tau | min speed scale | slow active | stop active | capture-step reference | max |roll| deg")
for a in range(int(g(rows[-1], "t")) + 1):
    sel = [x for x in rows if a <= g(x, "t") < a + 1]
    if not sel:
        continue
    share = lambda f: 100.0 * sum(1 for x in sel if f(x)) / len(sel)
    print("%2d | %.2f | %.2f | %3.0f%% | %3.0f%% | %3.0f%% | %.1f" % (
        a,
        max(g(x, "attitude.tau") for x in sel),
        min(g(x, "cmd.speed_scale") for x in sel),
        share(lambda x: g(x, "slow.activation") > 0),
        share(lambda x: g(x, "stop.activation") > 0),
        share(lambda x: not math.isnan(g(x, "step.dev_x"))),
        max(abs(math.degrees(g(x, "truth.roll"))) for x in sel),
    ))
