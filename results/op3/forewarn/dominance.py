"""The paper's first finding, checked on a forewarn experiment's summary.json: for every
ZMP and tilt-threshold setting, the best forewarn time of the attitude settings whose
false-alarm rate is at most that setting's.

    python3 results/op3/forewarn/dominance.py results/op3/forewarn/summary.json
"""
import json
import sys

s = json.load(open(sys.argv[1]))
curves = s["curves"]
att = [(p["false_alarm_rate"], p["forewarn_s"], p["params"]) for p in curves["attitude"]]
unmatched = 0
for ind in ["zmp", "tilt"]:
    for p in curves[ind]:
        fa, fw = p["false_alarm_rate"], p["forewarn_s"]
        best = max((a[1] for a in att if a[0] <= fa), default=None)
        ok = best is not None and best >= fw
        unmatched += not ok
        print(
            f"{ind:5} {str(p['params']):45} false alarms {fa * 100:6.3f}%  forewarn {fw * 1000:6.1f} ms"
            f" | attitude at no more false alarms: {'-' if best is None else f'{best * 1000:6.1f}'} ms"
            f" {'matched or beaten' if ok else 'NOT MATCHED'}"
        )
print(f"{unmatched} setting(s) not matched")
