"""configs/ holds one current recipe per capability, each loaded by a test or named in the docs."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = sorted((ROOT / "configs").glob("*"))


def _text(paths: list[Path]) -> str:
    return "\n".join(p.read_text() for p in paths)


def test_configs_holds_a_dozen_recipes_at_most() -> None:
    assert 1 <= len(CONFIGS) <= 12, [p.name for p in CONFIGS]


@pytest.mark.parametrize("config", CONFIGS, ids=lambda p: p.name)
def test_every_config_is_loaded_by_a_test_or_named_in_the_docs(config: Path) -> None:
    tests = _text([p for p in (ROOT / "tests").rglob("*.py") if p.name != "test_configs.py"])
    docs = _text([ROOT / "README.md", *(ROOT / "docs").glob("*.md")])
    assert f"configs/{config.name}" in docs or config.name in tests, (
        f"{config.name} is neither loaded by a test nor named in README.md or docs/*.md: "
        "a superseded recipe goes beside its results under docs/results/"
    )


def test_the_navigation_recipe_needs_no_hash_flag() -> None:
    from privnav.training.train_config import load_train_config

    config = load_train_config(ROOT / "configs" / "navigate.yaml", [])
    assert config.task == "network" and config.algo == "dagger" and config.features == "cells"
    assert "colour=1" in config.hash and "grid_rows=3" in config.hash and config.rooms == 256
