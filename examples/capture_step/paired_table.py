#!/usr/bin/env python3
"""Falls per condition, speed and push point of two or more runs of one experiment on
the same pushes (paired by the trials' seeds), the second against the first with
McNemar's exact test on the paired pushes:

    python3 examples/capture_step/paired_table.py LABEL1=DIR1 LABEL2=DIR2 [...]

Each DIR holds a trials.csv or trials.csv.gz.
"""
import csv, gzip, sys, os
from collections import defaultdict
sys.path.insert(0, os.path.join(os.path.dirname(__file__), '..', 'physics_step'))
from compare import mcnemar_p
runs=[]
for a in sys.argv[1:]:
    lab,d=a.split('=')
    path=os.path.join(d,'trials.csv')
    f=open(path) if os.path.exists(path) else gzip.open(path+'.gz','rt')
    rows=[r for r in csv.DictReader(f) if r['valid']=='true' and r['disturbance']=='push']
    runs.append((lab,{(r['condition'],r['speed_x'],r['speed_y'],r['speed_theta'],r['point'],r['impulse_ns'],r['support_phase'],r['repetition']):r['fell']=='true' for r in rows}))
conds=sorted({k[0] for _,m in runs for k in m})
speeds=sorted({k[1:4] for _,m in runs for k in m})
points=sorted({k[4] for _,m in runs for k in m})
print('| condition | speed | point | ' + ' | '.join(l for l,_ in runs) + ' | 2nd vs 1st: only 2nd / only 1st, p |')
print('|'+' --- |'*(4+len(runs)))
for c in conds:
  for sp in speeds+['all']:
    for pt in points+['all']:
      if sp=='all' and pt!='all': continue
      ks=[k for k in runs[0][1] if k[0]==c and (sp=='all' or k[1:4]==sp) and (pt=='all' or k[4]==pt)]
      ks=[k for k in ks if all(k in m for _,m in runs)]
      if not ks: continue
      f=[sum(m[k] for k in ks) for _,m in runs]
      b=sum(runs[1][1][k] and not runs[0][1][k] for k in ks) if len(runs)>1 else 0
      a=sum(runs[0][1][k] and not runs[1][1][k] for k in ks) if len(runs)>1 else 0
      p=mcnemar_p(b,a) if len(runs)>1 else 1
      print(f"| {c} | {sp if sp=='all' else '('+', '.join(sp)+')'} | {pt} | "+' | '.join(f'{x}/{len(ks)}' for x in f)+f" | {b} / {a}, {p:.3f} |")
