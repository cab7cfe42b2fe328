from __future__ import annotations

import json
from pathlib import Path

from privnav.experiments.report import privacy_utility_points


def _fake_run(root: Path, name: str, spec: str, coverage: float, success: bool) -> Path:
    run = root / name
    run.mkdir()
    (run / "training.json").write_text(
        json.dumps({"hash": spec, "total_steps": 10, "wall_time_s": 1.0})
    )
    (run / "eval.json").write_text(
        json.dumps(
            {
                "mean_coverage": coverage,
                "laps_completed": 0,
                "n_starts": 8,
                "success": success,
                "max_abs_cte_m": 0.3,
            }
        )
    )
    return run


def test_privacy_utility_points_join_by_spec_and_keep_the_best_run(tmp_path: Path):
    runs = [
        _fake_run(tmp_path, "hline-s0", "hline:bin=4,regions=1,segment=16", 0.4, False),
        _fake_run(tmp_path, "hline-150k-s0", "hline:bin=4,regions=1,segment=16", 0.9, False),
        _fake_run(tmp_path, "raw-s0", "none:height=64,width=64", 1.0, True),
    ]

    def result(spec: str, psnr: float, reid: float, auc: float) -> dict:
        return {
            "spec": spec,
            "inversion": {"strongest": "ridge", "attacks": {"ridge": {"psnr": {"estimate": psnr}}}},
            "reidentification": {"room_top1": {"estimate": reid}},
            "people": {"status": "ok", "paired_auc": {"estimate": auc}},
        }

    privacy = {
        "results": [
            result("hline:bin=4,regions=1,segment=16", 19.5, 0.9, 0.7),
            result("vline:bin=4,regions=1,segment=16", 19.0, 0.8, 0.6),
        ]
    }
    points = privacy_utility_points(privacy, runs)
    assert points == [
        {
            "hash": "hline:bin=4,regions=1,segment=16",
            "psnr": 19.5,
            "reid": 0.9,
            "paired_auc": 0.7,
            "coverage": 0.9,
            "success": False,
            "run": "hline-150k-s0",
        }
    ]
