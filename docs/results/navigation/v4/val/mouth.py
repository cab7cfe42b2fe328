"""v4 policy at junction mouths: its steering against the told branch's label and the other's."""
import json, sys
import numpy as np
from privnav.navigation import make_network_env, reset_options, load_network_map
from privnav.runs import load_model, load_run_config
run = sys.argv[1]
model = load_model(run)
cfg = load_run_config(run)
import glob
from privnav.config import to_mapping
base = to_mapping(cfg.env)
rows = []
for room_id in range(1000000, 1000016):
    f = glob.glob(f"runs/nav-maps/*/{room_id}.npz")[0]
    edges = load_network_map(f).edges
    room = {**base, "room": room_id}
    env = make_network_env(cfg.hash, room, max_steps=400)
    for edge, spec in edges.items():
        if len(spec["successors"]) < 2: continue
        for branch in spec["successors"]:
            for before in (3.0, 4.0):
                obs, info = env.reset(options=reset_options(room, route=[edge, branch], s_m=max(0.0, spec["length_m"] - before)))
                ex = env.unwrapped.route_expert()
                trace = []
                for _ in range(400):
                    alts = ex.alternatives(info["pos"], info["yaw"])
                    told = ex.act(info["pos"], info["yaw"])
                    action, _ = model.predict(obs, deterministic=True)
                    if alts:
                        trace.append((float(action[0]), float(told[0]), float(alts[0][1][0])))
                    obs, _, term, trunc, info = env.step(action)
                    if len(info["edges_driven"]) > 1 or term or trunc: break
                taken = info["edges_driven"][1] if len(info["edges_driven"]) > 1 else None
                t = np.array(trace) if trace else np.zeros((0, 3))
                # where the labels differ: is the policy nearer the told label, the other, or between?
                differ = np.abs(t[:, 1] - t[:, 2]) > 0.2 if len(t) else np.zeros(0, bool)
                if differ.any():
                    a, l1, l2 = t[differ].T
                    frac = (a - l1) / (l2 - l1)  # 0: the told label, 1: the other's
                    rows.append({"room": room_id, "edge": edge, "branch": branch, "taken": taken, "ok": taken == branch,
                                 "frac_median": float(np.median(frac)), "n": int(differ.sum())})
    env.close()
for r in rows: print(r)
ok = [r["frac_median"] for r in rows if r["ok"]]
lost = [r["frac_median"] for r in rows if r["taken"] is None]
wrong = [r["frac_median"] for r in rows if r["taken"] is not None and not r["ok"]]
print("median position between told (0) and other (1) label, where the labels differ by > 0.2:")
for name, v in (("obeyed", ok), ("lane lost", lost), ("other branch", wrong)):
    print(name, len(v), np.round(np.percentile(v, [25, 50, 75]), 2) if v else None)
