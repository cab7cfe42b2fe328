"""Routes under dim and bright light and with two people walking (benchmarks/navigation.py --conditions), beside normal light, the same pairs; 95 % CIs with rooms resampled 2,000 times.

    python docs/results/navigation/arrival/window/v13-conditions/conditions.py ROUTES.jsonl [...]
"""
import json, numpy as np, collections, sys
rows=[json.loads(l) for p in sys.argv[1:] for l in open(p)]
by=collections.defaultdict(list)
for r in rows: by[r['condition']].append(r)
rng=np.random.default_rng(0)
normal={(r['room'],r['pair']):r['success'] for r in by['normal']}
label=" and ".join(sorted({'+'.join(d.rsplit('/',1)[-1] for d in r['driver'].split('+')) for r in rows}))
print(f"| condition ({label}, test rooms {min(r['room'] for r in rows)-2000000}-{max(r['room'] for r in rows)-2000000}) | routes | succeeded [95 % CI, rooms resampled] | paired with normal light |")
print("|---|---:|---|---|")
for cond in ['normal','dim','bright','people']:
    rs=by[cond]; rooms=sorted({r['room'] for r in rs})
    per={room:[r for r in rs if r['room']==room] for room in rooms}
    ok=sum(r['success'] for r in rs); n=len(rs)
    boots=[]; diffs=[]
    for _ in range(2000):
        pick=rng.choice(rooms, len(rooms))
        sel=[r for room in pick for r in per[room]]
        boots.append(np.mean([r['success'] for r in sel]))
        diffs.append(np.mean([r['success']-normal[(r['room'],r['pair'])] for r in sel]))
    d=np.mean([r['success']-normal[(r['room'],r['pair'])] for r in rs])
    paired='' if cond=='normal' else f"{d:+.3f} [{np.percentile(diffs,2.5):+.3f}, {np.percentile(diffs,97.5):+.3f}]"
    print(f"| {cond} | {n} | {ok}/{n} ({ok/n:.2f} [{np.percentile(boots,2.5):.2f}, {np.percentile(boots,97.5):.2f}]) | {paired} |")
