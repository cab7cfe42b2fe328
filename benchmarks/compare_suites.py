"""Two policies (runs or lane drivers) through the same suite, paired attempt for attempt.

    python benchmarks/compare_suites.py NEW OLD [--suite heldout] [--json OUT.json]

NEW and OLD are run or driver folders holding ``suite_<suite>.json`` (``privnav evaluate X
--suite heldout``), or those files themselves. A suite seeds its starts by condition, room and
start index, so both sides drove the same attempts. Per condition: each side's successes (the
thesis criterion), the paired difference with a 95 % bootstrap interval that resamples whole
rooms, and the attempts whose outcome differs.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from privnav.evaluation.stats import bootstrap_ci


def _suite(path: Path, suite: str) -> dict[str, Any]:
    file = path / f"suite_{suite}.json" if path.is_dir() else path
    if not file.is_file():
        raise FileNotFoundError(f"compare_suites: no {file}: run privnav evaluate --suite first")
    result: dict[str, Any] = json.loads(file.read_text())
    return result


def paired(new: dict[str, Any], old: dict[str, Any]) -> list[dict[str, Any]]:
    """Per condition of both: the successes and the paired difference (new minus old)."""
    old_conditions = {c["name"]: c for c in old["conditions"]}
    rows = []
    for condition in new["conditions"]:
        other = old_conditions.get(condition["name"])
        if other is None:
            continue
        before = {(a["room"], a["start"]): a["success"] for a in other["attempts"]}
        if {(a["room"], a["start"]) for a in condition["attempts"]} != set(before):
            raise ValueError(
                f"compare_suites: {condition['name']!r} drove other rooms or starts on each "
                f"side ({len(condition['attempts'])} and {len(before)} attempts): not the same suite"
            )
        pairs = [(a, before[a["room"], a["start"]]) for a in condition["attempts"]]
        difference = bootstrap_ci(
            [float(a["success"]) - float(b) for a, b in pairs], [a["room"] for a, _ in pairs]
        )
        rows.append(
            {
                "condition": condition["name"],
                "attempts": len(pairs),
                "new_successes": sum(bool(a["success"]) for a, _ in pairs),
                "old_successes": sum(bool(b) for _, b in pairs),
                "difference": difference.to_json(),
                "won": [[a["room"], a["start"]] for a, b in pairs if a["success"] and not b],
                "lost": [[a["room"], a["start"]] for a, b in pairs if b and not a["success"]],
            }
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("new", type=Path, help="a run or driver folder, or its suite JSON")
    parser.add_argument("old", type=Path, help="the one to compare against")
    parser.add_argument("--suite", default="heldout", help="the suite's name (default: heldout)")
    parser.add_argument("--json", type=Path, default=None, help="also write the result here")
    args = parser.parse_args()
    rows = paired(_suite(args.new, args.suite), _suite(args.old, args.suite))
    print(f"{'condition':16s} {'attempts':>8s} {'new':>5s} {'old':>5s}  new minus old [95% CI]")
    for row in rows:
        ci = row["difference"]
        print(
            f"{row['condition']:16s} {row['attempts']:8d} {row['new_successes']:5d} "
            f"{row['old_successes']:5d}  {ci['estimate']:+.3f} [{ci['low']:+.3f}, {ci['high']:+.3f}]"
        )
    if args.json:
        out = {"new": str(args.new), "old": str(args.old), "suite": args.suite, "rows": rows}
        args.json.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
