from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from privnav.config import ConfigError
from privnav.experiments.experiment import load_experiment
from privnav.hashes import THESIS_HASHES, make_hash

CONFIGS = Path(__file__).resolve().parents[2] / "configs"


def _smoke(out: Path, *backend: str) -> tuple[list[str], subprocess.CompletedProcess[str]]:
    command = [
        sys.executable,
        "-m",
        "privnav.cli",
        "experiment",
        str(CONFIGS / "smoke.yaml"),
        "--out",
        str(out),
        *backend,
    ]
    result = subprocess.run(command, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr[-3000:]
    return command, result


@pytest.fixture(scope="module")
def local_smoke(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, list[str], str]:
    """configs/smoke.yaml through the local backend, once for this module."""
    out = tmp_path_factory.mktemp("local")
    command, result = _smoke(out)
    return out / "smoke", command, result.stdout


def _files(root: Path) -> list[str]:
    """The experiment's files that are not logs, tensorboard events (named by pid) or Ray's own."""
    return sorted(
        str(f.relative_to(root))
        for f in root.rglob("*")
        if f.is_file()
        and f.relative_to(root).parts[0] not in ("logs", "ray")
        and "tb" not in f.parts
    )


def _results(root: Path) -> list[dict[str, object]]:
    return [
        {k: v for k, v in r.items() if k != "wall_min"}
        for r in json.loads((root / "results.json").read_text())
    ]


def test_smoke_experiment_runs_the_whole_path_and_skips_finished_runs(
    local_smoke: tuple[Path, list[str], str],
):
    root, command, stdout = local_smoke
    # live progress on the terminal: the plan, then each run's result as it lands
    assert "running 3 run(s), 2 at a time" in stdout
    assert "raw-s0: coverage" in stdout and "report:" in stdout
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
    assert "| run | hash | trainer | steps |" in report and "figures/rewards.png" in report
    for figure in ("rewards.png", "lengths.png"):
        assert (root / "figures" / figure).stat().st_size > 5_000
    results = json.loads((root / "results.json").read_text())
    assert {r["run"] for r in results} == set(runs)
    assert all(json.loads((root / r / "eval.json").read_text())["n_starts"] == 2 for r in runs)
    for r in runs:  # eval_checkpoints: the 128-step checkpoint too, as the final model
        early = json.loads((root / r / "eval_128.json").read_text())
        assert early["checkpoint_steps"] == 128 and early["n_starts"] == 2
    suite = json.loads((root / "raw-s0" / "suite_quick.json").read_text())
    assert [c["name"] for c in suite["conditions"]][:2] == ["training room", "test rooms"]
    assert "## Evaluation suite `quick`" in report and "mirror-blind" in report
    summary = report.split("### Held-out summary")[1].split("###")[0]
    assert "| `none:height=36,width=48` | ppo, 1 room | 1 | 256 |" in summary
    assert "test rooms: wheels" in summary

    # a second call finds everything done: nothing is retrained
    stamps = {r: (root / r / "model.zip").stat().st_mtime_ns for r in runs}
    again = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr[-3000:]
    assert "raw-s0: coverage" in again.stdout and "running" not in again.stdout  # no worker
    assert stamps == {r: (root / r / "model.zip").stat().st_mtime_ns for r in runs}


def test_experiment_configs_are_checked_before_anything_runs(tmp_path: Path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nruns:\n  - {name: a, hash: 'hline:bin=3'}\n")
    with pytest.raises(ConfigError, match="bin=3"):
        load_experiment(bad)
    bad.write_text("name: x\nstepz: 4\nruns:\n  - {name: a, hash: hline}\n")
    with pytest.raises(ConfigError, match=r"stepz.*valid keys.*steps"):
        load_experiment(bad)
    bad.write_text(
        "name: x\nsteps: 300\ntrain: {checkpoint_every: 100}\neval_checkpoints: [150]\n"
        "runs:\n  - {name: a, hash: hline}\n"
    )
    with pytest.raises(ConfigError, match=r"eval_checkpoints must be multiples.*100.*150"):
        load_experiment(bad)
    bad.write_text("name: x\nruns:\n  - {name: mystery}\n")
    with pytest.raises(ConfigError, match=r"'mystery' has no hash.*raw, patch, hline"):
        load_experiment(bad)
    thesis = load_experiment(CONFIGS / "thesis.yaml")
    assert [r.name for r in thesis.runs] == list(THESIS_HASHES)
    assert [thesis.train_config(r, 0).hash for r in thesis.runs] == [
        make_hash(spec).spec for spec in THESIS_HASHES.values()
    ]
    # 150k steps with the 75k checkpoint evaluated as well, on 3 seeds; 0.1's grid kept
    assert thesis.steps == 150_000 and thesis.eval_checkpoints == (75_777,)
    assert len(thesis.seeds) == 3 and thesis.followup is None
    old = load_experiment(CONFIGS.parent / "docs/results/thesis/thesis_0.1.yaml")
    assert [r.name for r in old.runs] == list(THESIS_HASHES)
    assert old.steps == 75_000 and old.followup is not None and old.followup.steps == 150_000
    # a fine-tuning run starts each seed from that seed's run
    tune = tmp_path / "tune.yaml"
    tune.write_text(
        "name: t\nseeds: [0, 2]\nruns:\n  - {name: a, hash: hline, train: "
        "{init_from: 'runs/lane/raw-s{seed}'}}\n"
    )
    config = load_experiment(tune)
    assert [config.train_config(config.runs[0], s).init_from for s in (0, 2)] == [
        "runs/lane/raw-s0",
        "runs/lane/raw-s2",
    ]


def test_the_ray_backend_finishes_an_interrupted_sweep_into_the_same_files(
    tmp_path: Path, local_smoke: tuple[Path, list[str], str]
):
    """The local sweep, interrupted twice over: one run lost entirely (Ray trains it from
    nothing), another only its evaluation (Ray evaluates it and retrains nothing). One Ray call
    must finish exactly those two, into the files and numbers the local backend wrote."""
    pytest.importorskip("ray.tune")
    local = local_smoke[0]
    root = tmp_path / "smoke"
    shutil.copytree(local, root)
    shutil.rmtree(root / "hline-s0")
    (root / "raw-s0" / "eval.json").unlink()
    (root / "raw-s0" / "suite_quick.json").unlink()
    kept = {
        r: (root / r / "model.zip").stat().st_mtime_ns for r in ("raw-s0", "hvline-2regions-s0")
    }
    _, result = _smoke(tmp_path, "--backend", "ray")
    assert "running 2 run(s) as Ray Tune trials (1 CPU each, " in result.stdout
    assert "hline-s0: coverage" in result.stdout and "raw-s0: coverage" in result.stdout
    assert "hvline-2regions-s0: coverage" not in result.stdout
    assert "Number of trials" not in result.stdout
    assert kept == {r: (root / r / "model.zip").stat().st_mtime_ns for r in kept}
    assert _files(root) == _files(local)
    assert _results(root) == _results(local)  # same seeds, same numbers, whichever backend
    headings = [
        [line for line in (r / "report.md").read_text().splitlines() if line.startswith("#")]
        for r in (root, local)
    ]
    assert headings[0] == headings[1]


def test_a_bad_backend_or_address_is_refused_by_name(tmp_path: Path):
    from privnav.experiments.experiment import run_experiment

    config = load_experiment(CONFIGS / "smoke.yaml")
    with pytest.raises(ValueError, match=r"backend must be one of \('local', 'ray'\); got 'slurm'"):
        run_experiment(config, tmp_path, backend="slurm")
    with pytest.raises(ValueError, match="address='auto' needs backend='ray'"):
        run_experiment(config, tmp_path, address="auto")
    with pytest.raises(ConfigError, match="cpus_per_run must be >= 0"):
        load_experiment(CONFIGS / "smoke.yaml", ["cpus_per_run=-1"])
