"""The map file: arrays and a JSON header in one compressed ``.npz``, written whole or not at all
and never overwritten. Numpy and the standard library only (a car writes and reads these)."""

from __future__ import annotations

import inspect
import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from privnav.hashes import make_hash

_NO_PICKLE: dict[str, Any] = (
    {"allow_pickle": False}
    if "allow_pickle" in inspect.signature(np.savez_compressed).parameters
    else {}
)
"""Refuse object arrays while writing, where numpy can (2.1 on): older numpy, as a car's
donkeycar pins, would store the keyword as an array named ``allow_pickle``."""


def write_map_file(path: str | Path, header: dict[str, Any], **arrays: NDArray[Any]) -> Path:
    """A map file: ``arrays`` and a JSON ``header`` (plus ``contains_raw_frames``, from its
    ``hash``) in one compressed ``.npz``; never overwrites. The file appears whole or not at
    all: it is written beside ``path`` and linked into place, so a reader (another benchmark
    that wants the same map) never opens half a map, and a failed write leaves nothing."""
    path = Path(path)
    taken = f"{path} exists; maps are never overwritten, choose another path"
    if path.exists():  # before the work of writing it
        raise FileExistsError(taken)
    # a hash map holds no frame; the raw baseline's (``none:...``) holds thumbnails
    header = {**header, "contains_raw_frames": not make_hash(header["hash"]).is_private}
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile(dir=path.parent, prefix=f".{path.name}.", suffix=".part") as f:
        contents: dict[str, Any] = {"header": np.array(json.dumps(header)), **arrays}
        np.savez_compressed(f, **_NO_PICKLE, **contents)
        f.flush()
        try:
            os.link(f.name, path)  # fails if another writer got there first: never overwrites
        except FileExistsError:
            raise FileExistsError(taken) from None
    return path


def read_map_file(path: str | Path, expected_format: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """The header and arrays of a map file written by :func:`write_map_file`.

    Raises:
        ValueError: no header, or another format than ``expected_format``.
    """
    with np.load(path, allow_pickle=False) as data:
        if "header" not in data:
            raise ValueError(f"{path} is not a privnav map (no header)")
        header: dict[str, Any] = json.loads(str(data["header"]))
        if header.get("format") != expected_format:
            raise ValueError(
                f"{path}: expected format {expected_format!r}; got {header.get('format')!r}"
            )
        # ``allow_pickle``: an array numpy < 2.1 made of the keyword (files written before
        # :data:`_NO_PICKLE` left it out there)
        stray = ("header", "allow_pickle")
        return header, {key: data[key] for key in data.files if key not in stray}
