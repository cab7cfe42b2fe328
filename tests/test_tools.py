from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest
import yaml

TOOLS = Path(__file__).resolve().parents[1] / "tools"


def _tool(name: str, folder: Path = TOOLS):
    spec = importlib.util.spec_from_file_location(name, folder / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _run(root: Path) -> Path:
    """A run folder's files as run_at reads them (checkpoints hold their step count)."""
    run = root / "run"
    (run / "checkpoints").mkdir(parents=True)
    for steps in range(2048, 16385, 2048):
        (run / "checkpoints" / f"model_{steps}_steps.zip").write_text(str(steps))
    (run / "config.yaml").write_text(yaml.safe_dump({"total_steps": 16384, "val_rooms": 4}))
    (run / "validation.csv").write_text(
        "timestep,success,mean_coverage,laps,attempts,rooms,best\n"
        "4096,0.5,1.0,8,8,4,1\n"
        "8192,0.75,0.9,6,8,4,1\n"
        "12288,0.75,0.9,6,8,4,1\n"
        "16384,1.0,1.0,8,8,4,1\n"
    )
    return run


def test_run_at_keeps_the_model_a_shorter_run_would_have_kept(tmp_path: Path):
    run_at = _tool("run_at").run_at
    run = _run(tmp_path)
    out = tmp_path / "at"
    # up to 14,336 steps the best score is 0.75, reached at 8,192 and again at 12,288: the later
    assert run_at(run, 14336, out)["best_model_steps"] == 12288
    assert (out / "best_model.zip").read_text() == "12288"
    assert (out / "model.zip").read_text() == "14336"
    assert yaml.safe_load((out / "config.yaml").read_text())["total_steps"] == 14336
    assert [r.split(",")[0] for r in (out / "validation.csv").read_text().split()][1:] == [
        "4096",
        "8192",
        "12288",
    ]
    assert json.loads((out / "run_at.json").read_text())["steps"] == 14336
    with pytest.raises(FileExistsError, match="choose another OUT"):
        run_at(run, 14336, out)
    with pytest.raises(FileNotFoundError, match="no checkpoint at 5000 steps"):
        run_at(run, 5000, tmp_path / "odd")
    assert not (tmp_path / "odd").exists()  # nothing half-written
    with pytest.raises(ValueError, match="no validation at or before 2048"):
        run_at(run, 2048, tmp_path / "early")


def test_compare_suites_pairs_attempts_by_room_and_start_and_refuses_other_suites():
    module = _tool("compare_suites", TOOLS.parent / "benchmarks")

    def suite(outcomes):
        attempts = [{"room": r, "start": s, "success": ok} for (r, s), ok in outcomes.items()]
        return {"conditions": [{"name": "test rooms", "attempts": attempts}]}

    new = suite({(1, 0.0): True, (1, 0.5): True, (2, 0.0): True, (2, 0.5): False})
    old = suite({(2, 0.5): False, (2, 0.0): False, (1, 0.5): True, (1, 0.0): False})
    (row,) = module.paired(new, old)
    assert (row["new_successes"], row["old_successes"], row["attempts"]) == (3, 1, 4)
    assert row["difference"]["estimate"] == 0.5
    assert row["won"] == [[1, 0.0], [2, 0.0]] and row["lost"] == []
    with pytest.raises(ValueError, match="not the same suite"):
        module.paired(new, suite({(1, 0.0): True}))
