"""Analogue-compatible image hashes (pure numpy) and their registry.

A spec is a string ``name[:key=value,...]`` or a dict ``{"name": ..., key: value}``:

>>> h = make_hash("hline:segment=16,bin=4")
>>> h.spec
'hline:bin=4,regions=1,segment=16'
>>> make_hash(h.spec) == h
True
>>> import numpy as np
>>> h.counts(np.zeros((120, 160), np.uint8)).shape
(1, 64, 64)
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from privnav.config import from_mapping
from privnav.hashes.base import (
    COLOUR_PLANES,
    ImageHash,
    RawImage,
    colour_planes,
    nonzero_bins,
    rgb_to_grey,
    to_grey,
    to_grey_batch,
    to_rgb_batch,
)
from privnav.hashes.challenge import ChallengeCirclesHash
from privnav.hashes.histogram import HistogramHash, grid_slices, region_slices
from privnav.hashes.history import HashHistory
from privnav.hashes.random_features import RandomCirclesHash, RandomLinesHash
from privnav.hashes.symmetry import mirror_identical_fraction
from privnav.hashes.tiled import HLineHash, HVLineHash, PatchHash, TiledHash, VLineHash

__all__ = [
    "COLOUR_PLANES",
    "HASHES",
    "THESIS_HASHES",
    "ChallengeCirclesHash",
    "HLineHash",
    "HVLineHash",
    "HashHistory",
    "HistogramHash",
    "ImageHash",
    "PatchHash",
    "RandomCirclesHash",
    "RandomLinesHash",
    "RawImage",
    "TiledHash",
    "VLineHash",
    "colour_planes",
    "grid_slices",
    "make_hash",
    "mirror_identical_fraction",
    "nonzero_bins",
    "region_slices",
    "rgb_to_grey",
    "to_grey",
    "to_grey_batch",
    "to_rgb_batch",
]

HASHES: dict[str, type[ImageHash]] = {
    cls.name: cls
    for cls in (
        RawImage,
        PatchHash,
        HLineHash,
        VLineHash,
        HVLineHash,
        RandomLinesHash,
        RandomCirclesHash,
        ChallengeCirclesHash,
    )
}
"""Every hash by spec name; ``none`` is the raw grey image (the non-private baseline)."""

THESIS_HASHES: dict[str, str] = {
    "raw": "none:height=64,width=64",
    "patch": "patch:bin=4,regions=1,segment=16",
    "hline": "hline:bin=4,regions=1,segment=16",
    "vline": "vline:bin=4,regions=1,segment=16",
    "hvline": "hvline:bin=4,regions=1,segment=16",
    "hvline-2regions": "hvline:bin=4,regions=2,segment=16",
    "hvline-4regions": "hvline:bin=4,regions=4,segment=16",
}
"""The thesis comparison (§5.5) as privnav specs: k=16 segments, bin 4 (64×64 histograms).

The one list of them: ``configs/thesis.yaml`` names these runs and the privacy table's defaults
derive from it. The raw baseline is the frame area-resized to 64×64, the size of the hashes, so
that both go through the same NatureCNN at the same cost (the thesis used 256×256 frames)."""


def _parse(spec: str) -> tuple[str, dict[str, str]]:
    name, _, rest = spec.strip().partition(":")
    values: dict[str, str] = {}
    for item in filter(None, (part.strip() for part in rest.split(","))):
        key, sep, value = item.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise ValueError(f"make_hash: expected key=value in spec {spec!r}; got {item!r}")
        values[key.strip()] = value.strip()
    return name.strip(), values


def make_hash(spec: str | Mapping[str, Any] | ImageHash | None) -> ImageHash:
    """Build a hash from its spec.

    Args:
        spec: ``"name:key=value,..."``, a mapping with a ``name`` entry, an existing hash
            (returned unchanged), or ``None`` (same as ``"none"``, the raw grey image).

    Raises:
        ValueError: unknown name or key (the message lists the valid ones), or a bad value.
        TypeError: a value that is not an integer.

    >>> make_hash({"name": "patch", "segment": 8}).spec
    'patch:bin=4,regions=1,segment=8'
    """
    if isinstance(spec, ImageHash):
        return spec
    if spec is None:
        spec = "none"
    if isinstance(spec, str):
        name, raw_values = _parse(spec)
        values: dict[str, Any] = dict(raw_values)
    elif isinstance(spec, Mapping):
        values = dict(spec)
        name = str(values.pop("name", ""))
    else:
        raise TypeError(
            f"make_hash: spec must be a string, a mapping or None; got {type(spec).__name__}"
        )
    if name not in HASHES:
        raise ValueError(f"make_hash: unknown hash {name!r}; valid names: {', '.join(HASHES)}")
    parsed = {}
    for key, value in values.items():
        try:
            parsed[key] = int(value) if not isinstance(value, bool) else value
        except (TypeError, ValueError):
            raise TypeError(
                f"make_hash: {name} key {key} must be an integer; got {value!r}"
            ) from None
        if isinstance(value, float) and value != parsed[key]:
            raise TypeError(f"make_hash: {name} key {key} must be an integer; got {value!r}")
    return from_mapping(HASHES[name], parsed, f"make_hash: hash {name!r}")
