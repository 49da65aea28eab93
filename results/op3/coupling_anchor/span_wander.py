"""Usage: python3 span_wander.py OUT_DIR/signals.csv (a run with truth and the fusion's signals). Per tilt: the mean fused error after 20 s, the standard deviation of its 9-gait-cycle means (span-sd), the RMS error; then the mean error over 10-40, 40-80 and 100-200 s (settling); the true tilt's sway per gait cycle."""
import csv,sys,math
rows=list(csv.DictReader(open(sys.argv[1])))
g=lambda r,k: float(r[k])
t=[g(r,"t") for r in rows]; ph=[g(r,"raw.gait_phase") for r in rows]
starts=[i for i in range(1,len(rows)) if ph[i-1]>2 and ph[i]<-2]
out=[]
for ax in ["roll","pitch"]:
    e=[g(r,"fusion."+ax)-g(r,"truth."+ax) for r in rows]
    spans=[]
    for k in range(0,len(starts)-9,9):
        a,b=starts[k],starts[k+9]
        spans.append((t[a],math.degrees(sum(e[a:b])/(b-a))))
    late=[m for (tt,m) in spans if tt>=20]
    mu=sum(late)/len(late); sd=math.sqrt(sum((m-mu)**2 for m in late)/len(late))
    rms=math.degrees(math.sqrt(sum(x*x for x,tt in zip(e,t) if tt>=20)/sum(1 for tt in t if tt>=20)))
    out.append("%s mean %+.2f span-sd %.2f rms %.2f first-span %+.2f" % (ax,mu,sd,rms,spans[0][1]))
tau=[g(r,"attitude.tau") for r in rows] if "attitude.tau" in rows[0] else None
fa = 100*sum(1 for x,tt in zip(tau,t) if tt>=20 and x>0.5)/sum(1 for tt in t if tt>=20) if tau else float('nan')
print(sys.argv[1], " | ".join(out), "| ticks with attitude tau > 0.5 after 20 s: %.1f%%"%fa)
for ax in ["roll","pitch"]:
    e=[(tt,g(r,"fusion."+ax)-g(r,"truth."+ax)) for r,tt in zip(rows,t)]
    m=lambda a,b: math.degrees(sum(x for tt,x in e if a<=tt<b)/sum(1 for tt,x in e if a<=tt<b))
    print("    %s mean 10-40 s %+.2f, 40-80 %+.2f, 100-200 %+.2f" % (ax, m(10,40), m(40,80), m(100,200)))
# The gait's own sway: half the true tilt's peak-to-peak per gait cycle after 20 s (median).
cycles = [i for i in starts if t[i] > 20]
for ax in ["roll", "pitch"]:
    amps = sorted(
        (max(v) - min(v)) / 2
        for a, b in zip(cycles, cycles[1:])
        for v in [[g(rows[i], "truth." + ax) for i in range(a, b)]]
    )
    print("    true %s sway: +-%.2f deg per cycle (median)" % (ax, math.degrees(amps[len(amps) // 2])))
