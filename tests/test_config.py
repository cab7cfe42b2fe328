from __future__ import annotations

import dataclasses
from typing import Literal

import pytest

from privnav.config import ConfigError, from_mapping, load_yaml, parse_override, replace_checked


@dataclasses.dataclass(frozen=True)
class Inner:
    pair: tuple[int, float] = (1, 2.0)
    many: tuple[float, ...] = ()


@dataclasses.dataclass(frozen=True)
class Outer:
    mode: Literal["fast", "slow"] = "fast"
    inner: Inner = dataclasses.field(default_factory=Inner)

    def __post_init__(self) -> None:
        if self.inner.pair[0] < 0:
            raise ValueError(f"Outer: inner.pair[0] must be >= 0; got {self.inner.pair[0]}")


def test_literals_fixed_tuples_and_nested_dataclasses_are_checked():
    built = from_mapping(Outer, {"mode": "slow", "inner": {"pair": [3, 4], "many": [1, 2.5]}})
    assert built == Outer("slow", Inner((3, 4.0), (1.0, 2.5)))
    with pytest.raises(ConfigError, match=r"mode must be one of 'fast', 'slow'; got 'medium'"):
        from_mapping(Outer, {"mode": "medium"})
    with pytest.raises(ConfigError, match=r"pair must have 2 items"):
        from_mapping(Outer, {"inner": {"pair": [1, 2, 3]}})
    with pytest.raises(ConfigError, match=r"Outer.inner: unknown key\(s\) pear; valid keys: pair"):
        from_mapping(Outer, {"inner": {"pear": 1}})


def test_replace_checked_merges_nested_overrides_and_names_the_component_once():
    assert replace_checked(Outer(), {"inner": {"many": [0.5]}}).inner == Inner((1, 2.0), (0.5,))
    with pytest.raises(ConfigError) as excinfo:
        replace_checked(Outer(), {"inner": {"pair": [-1, 0.0]}})
    assert str(excinfo.value) == "Outer: inner.pair[0] must be >= 0; got -1"


def test_numbers_in_exponent_form_are_numbers_in_overrides_and_files(tmp_path):
    # PyYAML (YAML 1.1) reads 1e-4 as the string '1e-4'; privnav reads it as YAML 1.2 does.
    assert parse_override("ppo.learning_rate=1e-4") == (["ppo", "learning_rate"], 0.0001)
    assert parse_override("x=-2.5E3")[1] == -2500.0
    assert parse_override("x=3")[1] == 3 and isinstance(parse_override("x=3")[1], int)
    assert parse_override("x=1e4x")[1] == "1e4x"
    path = tmp_path / "c.yaml"
    path.write_text("ppo: {learning_rate: 1e-4, n_epochs: 4}\n")
    assert load_yaml(path) == {"ppo": {"learning_rate": 0.0001, "n_epochs": 4}}
