"""A driver: the trained policies and the settings they drive by, as one artefact.

The navigation recipe is more than a policy: three seeds driven as one (their actions averaged
each frame), each averaged with its own mirror image, the steering scaled, the map's steering
blended in, on maps with side passes. A driver folder keeps all of it, so that
``privnav navmap DRIVER`` and ``privnav navigate DRIVER`` need no recipe flag. The lane recipe
(``task: loop``, no map) is a driver too: its seeds as one, mirror-averaged, driven through the
held-out suite by ``privnav evaluate DRIVER --suite heldout``::

    DRIVER/
      driver.json      format, hash, camera size, settings, members, checksums, provenance
      MODEL_CARD.md    what it is for, how it was trained and measured, its limits (optional)
      members/<name>/  each policy's config.yaml, model.zip, versions.txt, training.json

Loading verifies every member file against the SHA-256 in ``driver.json``, so a driver that
was changed or half-copied is refused by name. A plain run folder loads as a driver of one
member with the recipe's settings (:data:`RECIPE`).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

from privnav.training.runs import holds_run, load_run_config, result_model_path

DRIVER_FILE = "driver.json"
"""The file that makes a folder a driver."""
DRIVER_FORMAT = 1
"""The layout of ``driver.json``; a reader refuses other numbers."""
SHIPPED_DRIVER = "models/colour-grid"
"""The driver shipped with privnav, relative to the checkout (its card: MODEL_CARD.md)."""
MEMBER_FILES = ("config.yaml", "versions.txt", "training.json")
"""What a member keeps of its run besides the model (the files a run has of these)."""


@dataclass(frozen=True)
class DriverSettings:
    """How a driver's policies drive (the defaults are the navigation recipe's, chosen on
    validation routes; docs/navigation.md).

    Attributes:
        symmetric: each policy averaged with its own mirror image (the hash's cells and
            left/right swapped, the steering negated back).
        steer_gain: the averaged steering multiplied by this, clipped to [-1, 1].
        map_steer: the steering blended with the map's, ``(1 - w) * driver + w * map``.
        map_side_m: the maps it drives on have side passes this far left and right of the
            centreline (``privnav navmap``'s default for this driver); 0: the centreline only.
    """

    symmetric: bool = True
    steer_gain: float = 1.15
    map_steer: float = 0.6
    map_side_m: float = 0.1

    def __post_init__(self) -> None:
        if not isinstance(self.symmetric, bool):
            raise TypeError(
                f"DriverSettings: symmetric must be true or false; got {self.symmetric!r}"
            )
        if not self.steer_gain > 0:
            raise ValueError(f"DriverSettings: steer_gain must be > 0; got {self.steer_gain!r}")
        if not 0.0 <= self.map_steer <= 1.0:
            raise ValueError(f"DriverSettings: map_steer must be in [0, 1]; got {self.map_steer!r}")
        if not self.map_side_m >= 0.0:
            raise ValueError(f"DriverSettings: map_side_m must be >= 0 m; got {self.map_side_m!r}")

    @property
    def map_sides(self) -> tuple[float, ...]:
        """The side passes' offsets for ``build_network_map(side_m=...)``; () for none."""
        return (-self.map_side_m, self.map_side_m) if self.map_side_m else ()

    def drive_options(self, **options: Any) -> Any:
        """These settings as :func:`privnav.navigation.navigate`'s
        :class:`~privnav.navigation.drivers.DriveOptions`, with ``options``' other fields."""
        from privnav.navigation.drivers import DriveOptions

        return DriveOptions(
            symmetric=self.symmetric,
            steer_gain=self.steer_gain,
            map_steer=self.map_steer,
            **options,
        )

    def override(self, **values: Any) -> DriverSettings:
        """These settings with the given values replaced (``None`` values keep the setting)."""
        return replace(self, **{k: v for k, v in values.items() if v is not None})


RECIPE = DriverSettings()
"""The navigation recipe's settings (a plain run folder of ``task: network`` drives by them)."""
LANE_RECIPE = DriverSettings(symmetric=True, steer_gain=1.0, map_steer=0.0, map_side_m=0.0)
"""The lane recipe's settings (``task: loop``: no map), chosen on the loop's validation rooms
(docs/rooms.md): its seeds' ensemble, mirror-averaged, the steering as it is."""


def recipe_for(task: str) -> DriverSettings:
    """The settings a driver of runs trained on ``task`` drives by unless told otherwise."""
    return LANE_RECIPE if task == "loop" else RECIPE


@dataclass(frozen=True)
class Driver:
    """A loaded driver: its member run folders, their shared hash and camera, its settings."""

    path: Path
    members: tuple[Path, ...]
    settings: DriverSettings
    hash: str
    camera_height_px: int
    camera_width_px: int
    provenance: Mapping[str, Any] = field(default_factory=dict)

    @property
    def is_bundle(self) -> bool:
        """True for a driver folder, False for a plain run loaded as a driver."""
        return (self.path / DRIVER_FILE).is_file()

    @property
    def name(self) -> str:
        return self.path.name


def checkout_path(relative: str | Path) -> Path:
    """``relative`` under the working folder when it is there, else under the checkout that
    this package is installed from (so the shipped files are found from any folder)."""
    here = Path(relative)
    if here.exists() or here.is_absolute():
        return here
    return Path(__file__).resolve().parents[2] / here


def shipped_driver() -> Path:
    """The shipped driver's folder (:data:`SHIPPED_DRIVER`)."""
    return checkout_path(SHIPPED_DRIVER)


def is_driver(path: str | Path) -> bool:
    """True when ``path`` is a driver folder (it has ``driver.json``)."""
    return (Path(path) / DRIVER_FILE).is_file()


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _camera(run: Path) -> tuple[int, int]:
    camera = load_run_config(run).env.scene_config().camera
    return camera.height_px, camera.width_px


def _check_members(runs: Sequence[Path]) -> None:
    from privnav.training.run_env import observation_shape

    def sees(run: Path) -> tuple[Any, ...]:
        c = load_run_config(run)
        return (
            c.hash,
            c.task,
            observation_shape(c),
            c.env.announce_m,
            c.env.frame_stack,
            _camera(run),
        )

    for run in runs[1:]:
        if sees(run) != sees(runs[0]):
            raise ValueError(
                f"runs: every member must see what {runs[0]} sees (hash, task, observation, "
                f"announce_m, frame_stack, camera {sees(runs[0])}); {run} has {sees(run)}"
            )


def _write_model(source: Path, target: Path, half_precision: bool) -> None:
    """Copy an SB3 model zip, its entries compressed; ``half_precision``: its policy's
    floating-point weights stored as float16 (SB3 loads them back into float32 parameters).
    Tensors that SB3 keeps under several names (a shared features extractor) stay shared."""
    import io
    import zipfile

    with zipfile.ZipFile(source) as zin, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if half_precision and item.filename == "policy.pth":
                import torch

                state = torch.load(io.BytesIO(data), map_location="cpu")
                halves: dict[tuple[int, int, tuple[int, ...]], Any] = {}
                for key, tensor in state.items():
                    alias = (
                        tensor.untyped_storage().data_ptr(),
                        tensor.storage_offset(),
                        tuple(tensor.shape),
                    )
                    if alias not in halves:
                        halves[alias] = tensor.half() if tensor.is_floating_point() else tensor
                    state[key] = halves[alias]
                buffer = io.BytesIO()
                torch.save(state, buffer)
                data = buffer.getvalue()
            zout.writestr(item.filename, data)


def make_driver(
    runs: Sequence[str | Path],
    out: str | Path,
    settings: DriverSettings | None = None,
    provenance: Mapping[str, Any] | None = None,
    model_card: str | None = None,
    half_precision: bool = False,
) -> Path:
    """Bundle trained runs and their settings into a driver folder.

    Args:
        runs: finished run folders of one task, hash and camera: ``task: network`` (a
            navigation driver: ``privnav navmap`` and ``privnav navigate``) or ``task: loop``
            (a lane driver: ``privnav evaluate DRIVER --suite heldout``).
        out: the driver folder to write (it must not exist; it appears whole or not at all).
        settings: how the members drive; None: :func:`recipe_for` their task.
        provenance: what the settings were chosen on, the config and commit, figures: stored
            as given in ``driver.json``, beside each member's own ``versions.txt``.
        model_card: Markdown written as ``MODEL_CARD.md``.
        half_precision: store the policies' weights as float16 (less than half the size; they
            drive as float32 again once loaded, their actions within about 1e-3 of the
            original's). Measure a driver so stored as it is stored.

    Returns:
        ``out``.

    Raises:
        ValueError: no runs, a run twice, or runs that see differently.
        FileNotFoundError: a run without a finished model.
        FileExistsError: ``out`` exists.

    >>> make_driver([], "drivers/none")
    Traceback (most recent call last):
    ...
    ValueError: runs: expected one or more trained run folders; got none
    """
    paths = [Path(r) for r in runs]
    if not paths:
        raise ValueError("runs: expected one or more trained run folders; got none")
    if len({p.resolve() for p in paths}) != len(paths):
        raise ValueError(f"runs: each run once; got {[str(p) for p in paths]}")
    for run in paths:
        if not holds_run(run):
            raise FileNotFoundError(f"runs: {run} is not a privnav run folder (no config.yaml)")
        if not (run / "model.zip").is_file():
            raise FileNotFoundError(f"runs: {run} has no model.zip: train it to the end first")
    _check_members(paths)
    if settings is None:
        settings = recipe_for(load_run_config(paths[0]).task)
    out = Path(out)
    if out.exists():
        raise FileExistsError(f"{out} exists; a driver is never overwritten: choose another --out")
    out.parent.mkdir(parents=True, exist_ok=True)
    names = _member_names(paths)
    staging = Path(tempfile.mkdtemp(prefix=f".{out.name}-", dir=out.parent))
    try:
        checksums: dict[str, str] = {}
        for name, run in zip(names, paths, strict=True):
            member = staging / "members" / name
            member.mkdir(parents=True)
            _write_model(result_model_path(run), member / "model.zip", half_precision)
            for kept in MEMBER_FILES:
                if (run / kept).is_file():
                    shutil.copyfile(run / kept, member / kept)
            for file in sorted(member.iterdir()):
                checksums[f"members/{name}/{file.name}"] = _sha256(file)
        height, width = _camera(paths[0])
        manifest = {
            "format": DRIVER_FORMAT,
            "hash": load_run_config(paths[0]).hash,
            "camera_height_px": height,
            "camera_width_px": width,
            "members": names,
            "settings": asdict(settings),
            "weights": "float16" if half_precision else "float32",
            "checksums": checksums,
            "provenance": dict(provenance or {}),
        }
        (staging / DRIVER_FILE).write_text(json.dumps(manifest, indent=2) + "\n")
        if model_card is not None:
            (staging / "MODEL_CARD.md").write_text(model_card)
        staging.chmod(0o755)  # (mkdtemp's folder is the owner's alone)
        os.rename(staging, out)  # the whole folder at once, never half a driver
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return out


def _member_names(runs: Sequence[Path]) -> list[str]:
    names = [run.name for run in runs]
    if len(set(names)) != len(names):  # runs of one name in other folders
        names = [f"{i}-{name}" for i, name in enumerate(names)]
    return names


def load_driver(path: str | Path, verify: bool = True) -> Driver:
    """A driver folder (its checksums verified), or a plain run folder as a driver of one
    member with its task's recipe settings (:func:`recipe_for`).

    Raises:
        FileNotFoundError: neither a driver nor a run folder, or a member file missing.
        ValueError: another ``format``, or a member file whose checksum does not match.
    """
    path = Path(path)
    if not is_driver(path):
        if not holds_run(path):
            raise FileNotFoundError(
                f"{path} is neither a driver (no {DRIVER_FILE}) nor a run folder (no config.yaml)"
            )
        height, width = _camera(path)
        config = load_run_config(path)
        return Driver(path, (path,), recipe_for(config.task), str(config.hash), height, width)
    manifest = json.loads((path / DRIVER_FILE).read_text())
    if manifest.get("format") != DRIVER_FORMAT:
        raise ValueError(
            f"{path / DRIVER_FILE}: format {manifest.get('format')!r}; this privnav reads "
            f"format {DRIVER_FORMAT}"
        )
    if verify:
        for name, expected in manifest["checksums"].items():
            file = path / name
            if not file.is_file():
                raise FileNotFoundError(f"{path}: {name} is missing: copy the driver whole")
            if (actual := _sha256(file)) != expected:
                raise ValueError(
                    f"{path}: {name} does not match its checksum in {DRIVER_FILE} (expected "
                    f"sha256 {expected[:12]}..., got {actual[:12]}...): the file was changed "
                    "or half-copied"
                )
    members = tuple(path / "members" / name for name in manifest["members"])
    return Driver(
        path,
        members,
        DriverSettings(**manifest["settings"]),
        manifest["hash"],
        int(manifest["camera_height_px"]),
        int(manifest["camera_width_px"]),
        manifest.get("provenance", {}),
    )
