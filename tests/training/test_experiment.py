from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from privnav.config import ConfigError
from privnav.experiment import load_experiment
from privnav.hashes import THESIS_HASHES, make_hash

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def test_smoke_experiment_runs_the_whole_path_and_skips_finished_runs(tmp_path: Path):
    command = [
        sys.executable,
        "-m",
        "privnav.cli",
        "experiment",
        str(CONFIGS / "smoke.yaml"),
        "--out",
        str(tmp_path),
    ]
    result = subprocess.run(command, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr[-3000:]
    # live progress on the terminal: the plan, then each run's result as it lands
    assert "running 3 run(s), 2 at a time" in result.stdout
    assert "raw-s0: coverage" in result.stdout and "report:" in result.stdout
    root = tmp_path / "smoke"
    assert (root / "logs" / "raw-s0.log").stat().st_size > 0
    runs = sorted(p.name for p in root.iterdir() if (p / "config.yaml").is_file())
    # three runs, then the best hash again for longer
    first = {"hline-s0", "hvline-2regions-s0", "raw-s0"}
    followups = sorted(set(runs) - first)
    assert set(runs) >= first and followups in (["hline-384-s0"], ["hvline-2regions-384-s0"])
    assert json.loads((root / followups[0] / "training.json").read_text())["total_steps"] == 384
    report = (root / "report.md").read_text()
    for name in runs:
        assert name in report
    assert "| run | hash | steps |" in report and "figures/rewards.png" in report
    for figure in ("rewards.png", "lengths.png"):
        assert (root / "figures" / figure).stat().st_size > 5_000
    results = json.loads((root / "results.json").read_text())
    assert {r["run"] for r in results} == set(runs)
    assert all(json.loads((root / r / "eval.json").read_text())["n_starts"] == 2 for r in runs)
    suite = json.loads((root / "raw-s0" / "suite_quick.json").read_text())
    assert [c["name"] for c in suite["conditions"]][:2] == ["training room", "test rooms"]
    assert "## Evaluation suite `quick`" in report and "mirror-blind" in report

    # a second call finds everything done: nothing is retrained
    stamps = {r: (root / r / "model.zip").stat().st_mtime_ns for r in runs}
    again = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr[-3000:]
    assert stamps == {r: (root / r / "model.zip").stat().st_mtime_ns for r in runs}


def test_experiment_configs_are_checked_before_anything_runs(tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nruns:\n  - {name: a, hash: 'hline:bin=3'}\n")
    with pytest.raises(ConfigError, match="bin=3"):
        load_experiment(bad)
    bad.write_text("name: x\nstepz: 4\nruns:\n  - {name: a, hash: hline}\n")
    with pytest.raises(ConfigError, match=r"stepz.*valid keys.*steps"):
        load_experiment(bad)
    bad.write_text("name: x\nruns:\n  - {name: mystery}\n")
    with pytest.raises(ConfigError, match=r"'mystery' has no hash.*raw, patch, hline"):
        load_experiment(bad)
    thesis = load_experiment(CONFIGS / "thesis.yaml")
    assert [r.name for r in thesis.runs] == list(THESIS_HASHES)
    assert [thesis.train_config(r, 0).hash for r in thesis.runs] == [
        make_hash(spec).spec for spec in THESIS_HASHES.values()
    ]
    assert (
        thesis.steps == 75_000 and thesis.followup is not None and thesis.followup.steps == 150_000
    )
