#!/bin/bash
# Collect fresh-test/PLAN.md's routes (runs/nav2-fresh-{sides0.6,v18}-K, by eval.sh here, run as runs/evalfresh.sh) into
# docs/results/navigation/fresh-test/ and compare them, paired route for route.
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)" && source .venv/bin/activate
V=docs/results/navigation; W=$V/fresh-test; E=$V/ensemble
source $V/gather.sh  # gather OUT PREFIX PARTS...
gather $W/fresh-sides0.6 runs/nav2-fresh-sides0.6 48 56 64 72 80 88
gather $W/fresh-v18 runs/nav2-fresh-v18 48 56 64 72 80 88
gather $W/fresh-seeds runs/nav2-fresh-seeds 48 56 64  # each seed alone, rooms 48-71 (added after the result)
{ echo "# stop 49's recipe on fresh test rooms 2000048-95 (PLAN.md), against v18's recipe without the map levers"; echo
  echo "## routes, paired (the recipe minus v18's recipe without the levers)"
  [ -d $W/fresh-sides0.6 ] && [ -d $W/fresh-v18 ] && python $E/paired.py --any $W/fresh-sides0.6 $W/fresh-v18
  echo; echo "## each seed alone by the recipe (rooms 48-71), against the ensemble on the same routes"
  [ -d $W/fresh-seeds ] && python $E/paired.py $W/fresh-sides0.6 $W/fresh-seeds
  [ -d $W/fresh-seeds ] && python - $W/fresh-seeds/routes.jsonl $W/fresh-sides0.6/routes.jsonl <<'PY'
import json, sys
from collections import defaultdict
rows = [json.loads(line) for path in sys.argv[1:] for line in open(path)]
by = defaultdict(list)
for r in rows:
    if r["room"] < 2000072:
        by[r["driver"]].append(r)
for driver, rs in by.items():
    wrong = sum(j["taken"] not in (None, j["intended"]) for r in rs for j in r["junctions"])
    print(f"{driver}: {sum(r['success'] for r in rs)}/{len(rs)} routes, wrong branches {wrong}, "
          f"ending 0.4 m off {sum(r['max_abs_cte_m'] >= 0.4 for r in rs)}")
PY
  echo; echo "## decisions on the routes: every junction reached, and the decision junctions alone"
  python $E/decisions.py $W/fresh-v18 $W/fresh-sides0.6 $W/fresh-seeds
  echo; echo "## first failure reasons"
  for d in $W/fresh-v18 $W/fresh-sides0.6 $W/fresh-seeds; do [ -d $d ] && python $V/colour-v6/routefail.py $d/routes.jsonl; done
  echo; echo "## where the lane was lost (within 1.5 m of a tight arc or not, the 1.5 m reaching back onto the edge before: --across)"
  for d in $W/fresh-v18 $W/fresh-sides0.6; do [ -d $d ] && { echo "${d#$V/}:"; python $V/v19/lane_spots.py --across $d/routes.jsonl | sed -n '1p;$p'; }; done
  echo; echo "## pooled: success with its 95 % CI clustered by room, time to goal"
  python $V/navigator2/summary.py $W/fresh-v18 $W/fresh-sides0.6 $W/fresh-seeds 2>/dev/null
} > $W/routes.txt 2>&1
cat $W/routes.txt
