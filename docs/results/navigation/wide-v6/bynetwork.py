"""Test routes succeeded by network, per recipe:
python docs/results/navigation/wide-v6/bynetwork.py wide-v6 colour-v6 fine-v6 rgb-v6"""

import collections
import glob
import json
import sys

for recipe in sys.argv[1:]:
    done, tried = collections.Counter(), collections.Counter()
    for path in glob.glob(f"docs/results/navigation/{recipe}/routes24/routes-s*.jsonl"):
        for line in open(path):
            route = json.loads(line)
            tried[route["network"]] += 1
            done[route["network"]] += route["success"]
    print(recipe, ", ".join(f"{k} {done[k]}/{tried[k]}" for k in sorted(tried)))
