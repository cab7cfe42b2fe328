"""The junction trials split by how faint the room's edge tape is in grey: the luma difference of
tape and floor (the room's colours, before light and texture) below 45 or not. The threshold
was read off validation rooms after the trials (contrast-val.txt), not chosen beforehand.

    MUJOCO_GL=egl python docs/results/navigation/v6/bycontrast.py JUNCTIONS.jsonl [...]
"""
import json, sys, collections
from privnav.navigation import make_network_env
luma = lambda c: 0.299*c[0] + 0.587*c[1] + 0.114*c[2]
cache = {}
def contrast(room):
    if room not in cache:
        env = make_network_env(None, {"room": room}); s = env.unwrapped.scene_config; env.close()
        cache[room] = abs(luma(s.tape_edge_rgb) - luma(s.floor_rgb))
    return cache[room]
for f in sys.argv[1:]:
    g = collections.defaultdict(lambda: [0, 0, 0])
    for l in open(f):
        t = json.loads(l)
        if "untaped" in t: continue
        key = (t["driver"].split("-s")[0].split("/")[-1], "faint (<45)" if contrast(t["room"]) < 45 else "visible (>=45)")
        g[key][0] += 1; g[key][1] += t["taken"] is not None; g[key][2] += t["taken"] == t["intended"]
    for k, (n, r, o) in sorted(g.items()): print(f, k, f"trials {n}, lost {n-r}, told taken/reached {o}/{r}")
