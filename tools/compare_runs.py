#!/usr/bin/env python3
"""Compares two sets of run folders (A/<name>, B/<name>): every summary.json value (wall times
excluded) to 1e-12 relative, and every series.csv cell of the columns both have, as text.
Usage: tools/compare_runs.py BEFORE_ROOT AFTER_ROOT [--roundoff]. Used to show that a refactor
or an optimisation changes no number (docs/architecture.md, docs/benchmarks.md). With
--roundoff (for a change meant to move only the last bits) it also prints, per run, the series
column that moved most: max |a − b| over the column's max |a|."""
import json,sys,os,csv
a,b=sys.argv[1],sys.argv[2]
roundoff='--roundoff' in sys.argv[3:]
skip={'wall_seconds','wall_seconds_per_simulated_second'}
bad=0
def walk(x,y,p):
    global bad
    if isinstance(x,dict):
        for k in x:
            if k in skip: continue
            if k not in y: print('missing',p+'.'+k); bad+=1; continue
            walk(x[k],y[k],p+'.'+k)
    elif isinstance(x,list):
        if len(x)!=len(y): print('len',p); bad+=1; return
        for i,(u,v) in enumerate(zip(x,y)): walk(u,v,p+'[%d]'%i)
    elif isinstance(x,float) and isinstance(y,(float,int)):
        if x!=y and abs(x-y)>1e-12*max(abs(x),abs(y)): print('diff',p,x,y); bad+=1
    elif x!=y: print('diff',p,x,y); bad+=1
for d in sorted(os.listdir(a)):
    sa=os.path.join(a,d,'summary.json'); sb=os.path.join(b,d,'summary.json')
    if not os.path.exists(sb): print(d,'no summary in new'); bad+=1; continue
    walk(json.load(open(sa)),json.load(open(sb)),d)
    ra=list(csv.DictReader(open(os.path.join(a,d,'series.csv'))))
    rb=list(csv.DictReader(open(os.path.join(b,d,'series.csv'))))
    if len(ra)!=len(rb): print(d,'series rows',len(ra),len(rb)); bad+=1; continue
    n=0
    moved={}
    for r1,r2 in zip(ra,rb):
        for k,v in r1.items():
            if k not in r2: print(d,'series col missing',k); bad+=1; break
            if v!=r2[k]: n+=1
            try: x,y=float(v),float(r2[k])
            except ValueError: continue
            m=moved.setdefault(k,[0.0,0.0]); m[0]=max(m[0],abs(x-y)); m[1]=max(m[1],abs(x))
    print(d,'summary ok' if bad==0 else '', 'series cells differing:',n)
    if roundoff:
        # Columns that are round-off themselves (max_divergence ~ 1e-14) move by their size.
        rel={k:(m[0]/m[1] if m[1]>0 else m[0]) for k,m in moved.items() if m[0]>0}
        for k in sorted(rel,key=rel.get,reverse=True)[:3]:
            print('  %s: %s moved %.2e of its largest value %.3e'%(d,k,rel[k],moved[k][1]))
print('TOTAL problems',bad)
