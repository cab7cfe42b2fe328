"""The design search's fast attacks on one hash, as lane_probe.py --privacy scores them (detector
3 epochs, seed 0, the colour attack dataset's validation rooms): python docs/results/navigation/wide-v6/fastattack.py SPEC OUT (it wrote fast-attacks.json)"""
import json
import sys
import time

from privnav.design.scoring import privacy_scores
from privnav.privacy.dataset import load_dataset

spec, out = sys.argv[1], sys.argv[2]
t0 = time.time()
scores = privacy_scores(spec, load_dataset("runs/privacy-colour"), 3, 0)
json.dump({"hash": spec, "dataset": "runs/privacy-colour (privnav privacy dataset --colour --rooms 12,6,1 --frames 100)",
           "detector_epochs": 3, "seed": 0, "scores": scores, "seconds": round(time.time() - t0)}, open(out, "w"), indent=1)
print(spec, scores, f"{time.time() - t0:.0f} s")
