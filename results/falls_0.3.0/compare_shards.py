"""Compares the outcomes of two trial journals of the same shard (trials matched by index).

    python3 compare_shards.py ../falls_0.2.0/shards/falls-2.jsonl.gz shards/falls-2.jsonl.gz
"""
import json,gzip,sys,collections
def load(p):
    op = gzip.open if p.endswith('.gz') else open
    d={}
    with op(p,'rt') as f:
        for i,l in enumerate(f):
            if i==0: continue
            t=json.loads(l); d[t['trial']]=t
    return d
a=load(sys.argv[1]); b=load(sys.argv[2])
common=sorted(set(a)&set(b))
diff=collections.Counter(); falls=collections.defaultdict(lambda:[0,0])
for k in common:
    x,y=a[k],b[k]
    key=(x['condition'],x['impulse_ns'])
    falls[key][0]+=x['fell']; falls[key][1]+=y['fell']
    if x['fell']!=y['fell']:
        diff[x['condition']]+=1
print("trials", len(common), "outcomes differ", sum(diff.values()), dict(diff))
for key in sorted(falls):
    f=falls[key]
    if f[0]!=f[1]: print(key, f[0], '->', f[1])
