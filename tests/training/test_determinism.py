"""A fixed seed and config reproduce the same episodes: alone, longer, or in the experiment runner."""

from __future__ import annotations

import csv
from pathlib import Path

import yaml

from privnav.experiments.experiment import load_experiment, run_experiment
from privnav.training.train import train
from privnav.training.train_config import load_train_config

SMALL = {"scene": {"camera": {"height_px": 48, "width_px": 64}}}
RECIPE = {
    "hash": "hline:segment=8",
    "n_envs": 1,
    "vec_env": "dummy",
    "checkpoint_every": 256,
    "env": SMALL,
    "ppo": {"n_steps": 256, "batch_size": 64, "n_epochs": 2},
}


def episodes(run: Path, upto: int) -> list[tuple[str, str, str, str]]:
    with (run / "episodes.csv").open() as handle:
        rows = [r for r in csv.DictReader(handle) if int(r["timestep"]) <= upto]
    return [(r["timestep"], r["reward"], r["length"], r["max_abs_cte"]) for r in rows]


def test_a_seed_reproduces_its_episodes_whatever_the_length_or_the_runner(tmp_path: Path):
    short = train(load_train_config(None, total_steps=768, **RECIPE), tmp_path / "short")
    longer = train(load_train_config(None, total_steps=1280, **RECIPE), tmp_path / "longer")
    reference = episodes(short, 768)
    assert len(reference) >= 8
    assert episodes(longer, 768) == reference  # the total step count changes nothing before it
    other = train(load_train_config(None, total_steps=768, seed=1, **RECIPE), tmp_path / "other")
    assert episodes(other, 768) != reference  # ...and the seed does change it

    experiment = tmp_path / "exp.yaml"
    experiment.write_text(
        yaml.safe_dump(
            {
                "name": "det",
                "steps": 768,
                "parallel": 1,
                "n_starts": 1,
                "eval_max_steps": 5,
                "train": {k: v for k, v in RECIPE.items() if k != "hash"},
                "runs": [{"name": "hline", "hash": RECIPE["hash"]}],
            }
        )
    )
    root = run_experiment(load_experiment(experiment), tmp_path / "runs", report=lambda _: None)
    assert episodes(root / "hline-s0", 768) == reference  # a forked worker of the runner
