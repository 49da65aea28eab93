#!/usr/bin/env python3
# Usage: python3 case_consistency.py MODEL.ron  (no dependencies). Prints the pairs of
# grid neighbours whose mean curves are closer with one of them mirrored, and what
# aligning them along a maximum spanning tree would leave.
# Are neighbouring support models of an attitude model in the same symmetric case?
# For each pair of grid neighbours A, B: distance of the mean curves with B as is and
# with B mirrored (Θ+π; lateral sign flipped), in units of the models' std (a0).
import re,sys,itertools
t=open(sys.argv[1]).read()
blocks=t.split('speed: (')[1:]
models={}
for b in blocks:
    sp=tuple(float(x) for x in b[:b.index(')')].split(','))
    sens={}
    for name in ['roll','roll_rate','pitch','pitch_rate']:
        m=re.search(r'\b'+name+r': \(\s*mean: \[([^\]]*)\],\s*std: \[([^\]]*)\]', b)
        sens[name]=([float(x) for x in m.group(1).split(',')],[float(x) for x in m.group(2).split(',')])
    models[sp]=sens
def l2(c):  # mean square of the function over a period, by Parseval
    return c[0]**2+0.5*sum(x*x for x in c[1:])
def mirror(c,lateral):
    out=[c[0]]
    for i,x in enumerate(c[1:]):
        k=i//2+1; out.append(x*(-1)**k)
    return [(-x if lateral else x) for x in out]
def dist(A,B,mirr):
    d=0
    for name in A:
        ma,sa=A[name]; mb,sb=B[name]
        if mirr: mb=mirror(mb,name.startswith('roll'))
        s2=((sa[0]+sb[0])/2)**2
        d+=l2([x-y for x,y in zip(ma,mb)])/s2
    return d/4
gx=sorted(set(s[0] for s in models)); gy=sorted(set(s[1] for s in models)); gt=sorted(set(s[2] for s in models))
axes=[gx,gy,gt]
# Every pair of grid neighbours once: (A, B, closer mirrored?, clarity of the preference).
edges=[]
for sp in models:
    for ax in range(3):
        g=axes[ax]; i=g.index(sp[ax])
        if i+1<len(g):
            nb=list(sp); nb[ax]=g[i+1]; nb=tuple(nb)
            ds=dist(models[sp],models[nb],False); dm=dist(models[sp],models[nb],True)
            edges.append((sp,nb,dm<ds,abs(ds-dm)/(ds+dm)))
            if dm<ds: print('mirrored closer:',sp,'->',nb,'same %.2f mirrored %.2f'%(ds,dm))
print(sum(e[2] for e in edges),'of',len(edges),'neighbour pairs are closer mirrored')

# Alignment as in plugins/src/case_alignment.rs (coefficient-space distance here).
weights={}
for b in blocks:
    sp=tuple(float(x) for x in b[:b.index(')')].split(','))
    weights[sp]=float(re.search(r'weight: ([0-9.e+-]+)', b).group(1))
root=max(models,key=lambda s:weights[s]); flip={root:False}
while True:
    best=None
    for a,b,w,c in edges:
        if (a in flip)==(b in flip): continue
        fr,to=(a,b) if a in flip else (b,a)
        if best is None or c>best[2]: best=(to,flip[fr]^w,c)
    if best is None: break
    flip[best[0]]=best[1]
after=sum(1 for a,b,w,c in edges if w^flip[a]^flip[b])
print('root',root,'mirrored',sum(flip.values()),'inconsistent after',after,'of',len(edges))
