"""The shipped driver: whole, verified, the committed recipe's, and it drives from a fresh clone."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from privnav.driver import RECIPE, load_driver, shipped_driver

ROOT = Path(__file__).resolve().parents[2]


def test_the_shipped_driver_is_whole_small_and_the_committed_recipes() -> None:
    from privnav.training.train_config import load_train_config

    driver = load_driver(shipped_driver())  # every member file against its checksum
    recipe = load_train_config(ROOT / "configs" / "navigate.yaml", [])
    assert driver.hash == recipe.hash and driver.settings == RECIPE and len(driver.members) == 3
    camera = recipe.env.scene_config().camera
    assert (driver.camera_height_px, driver.camera_width_px) == (camera.height_px, camera.width_px)
    size = sum(f.stat().st_size for f in (ROOT / "models").rglob("*") if f.is_file())
    assert size <= 10 * 2**20, f"models/ holds {size / 2**20:.1f} MiB"
    card = (driver.path / "MODEL_CARD.md").read_text()
    for heading in ("## Intended use", "## Training", "## Evaluation", "## Known limits"):
        assert heading in card
    for member in driver.members:
        trained = load_train_config(member / "config.yaml", [])
        assert trained.hash == recipe.hash and trained.total_steps == recipe.total_steps
        assert json.loads((member / "training.json").read_text())["total_steps"] == 81920


def test_its_models_load_though_they_name_the_policies_by_their_old_module() -> None:
    """Its members were saved when the feature extractors lived in ``privnav.policies``."""
    import base64
    import zipfile

    from privnav.training.policies import CommandCNN
    from privnav.training.runs import load_model

    member = load_driver(shipped_driver(), verify=False).members[0]
    with zipfile.ZipFile(member / "model.zip") as saved:
        kwargs = json.loads(saved.read("data"))["policy_kwargs"][":serialized:"]
    assert b"privnav.policies" in base64.b64decode(kwargs)
    model = load_model(member)
    assert isinstance(model.policy.features_extractor, CommandCNN)


@pytest.mark.slow
def test_the_shipped_driver_maps_a_test_room_and_reaches_a_place(tmp_path, capsys) -> None:
    """From a fresh clone with nothing trained: the README's two navigation commands."""
    from privnav.cli import main

    driver = str(shipped_driver())
    assert main(["navmap", driver, "--room", "2000001", "--out", str(tmp_path / "map.npz")]) == 0
    assert "side passes at [-0.1, 0.1] m" in capsys.readouterr().out
    argv = ["navigate", driver, "--map", str(tmp_path / "map.npz"), "--to", "table"]
    assert main([*argv, "--from-edge", "loop-a", "--from-s", "5", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "table reached" in printed, printed
