from __future__ import annotations

import dataclasses
from typing import Literal

import pytest

from privnav.config import ConfigError, from_mapping, replace_checked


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
