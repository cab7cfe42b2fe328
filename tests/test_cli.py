from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from privnav.cli import main
from privnav.figures.pictures import sample_image_path


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "privnav.cli", *args], capture_output=True, text=True, timeout=300
    )


def test_show_hash_writes_the_figure_and_the_bin_comparison(tmp_path: Path):
    out = tmp_path / "figs" / "h.png"
    result = run_cli(
        "show-hash",
        str(sample_image_path()),
        "--hash",
        "hvline:regions=4",
        "-o",
        str(out),
        "--bins",
        "1,4,16",
    )
    assert result.returncode == 0, result.stderr
    for path in (out, out.with_name("h_bins.png")):
        with Image.open(path) as image:
            assert image.size[0] > 400 and np.asarray(image).std() > 10


def test_show_hash_accepts_jpeg_and_rgb(tmp_path: Path):
    jpeg = tmp_path / "frame.jpg"
    Image.open(sample_image_path()).convert("RGB").save(jpeg)
    assert (
        main(["show-hash", str(jpeg), "--hash", "patch:segment=8", "-o", str(tmp_path / "p.png")])
        == 0
    )
    assert (tmp_path / "p.png").exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--hash", "hline:bin=3"], "bin must divide 256"),
        (["--hash", "octagon"], "valid names"),
        (["--hash", "none"], "not a histogram hash"),
    ],
)
def test_show_hash_bad_spec_fails_with_the_reason(tmp_path: Path, args, message):
    result = run_cli("show-hash", str(sample_image_path()), *args, "-o", str(tmp_path / "x.png"))
    assert result.returncode == 2
    assert message in result.stderr


def test_show_hash_missing_image_is_a_clear_error(tmp_path: Path):
    result = run_cli("show-hash", str(tmp_path / "nope.png"))
    assert result.returncode != 0 and "image not found" in result.stderr


def test_show_track_writes_map_top_view_and_frames(tmp_path: Path):
    result = run_cli("show-track", "-o", str(tmp_path), "--hash", "hline")
    assert result.returncode == 0, result.stderr
    for name in ("map.png", "top_view.png", "frames_hline.png"):
        assert (tmp_path / name).stat().st_size > 10_000


def test_every_subcommand_has_help():
    for command in ("show-hash", "show-track", "demo"):
        result = run_cli(command, "--help")
        assert result.returncode == 0 and "usage" in result.stdout


HEAVY = ("torch", "stable_baselines3", "mujoco", "matplotlib", "ray", "onnxruntime", "cv2")


def test_building_every_parser_imports_no_heavy_library_and_no_attack():
    code = (
        "import sys; from privnav.cli import build_parser; build_parser(); "
        "print(sorted(m for m in sys.modules if m.split('.')[0] in "
        f"{HEAVY!r} or m.startswith('privnav.privacy.') and m.split('.')[2] in "
        "('inversion', 'detectors', 'networks', 'measure')))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "[]"


def test_every_command_module_adds_its_commands_and_each_has_help():
    from privnav.cli import GROUPS, build_parser

    parser = build_parser()
    choices = parser._subparsers._group_actions[0].choices  # type: ignore[union-attr]
    assert set(choices) == {
        "show-hash",
        "show-track",
        "driver",
        "navmap",
        "navigate",
        "train",
        "evaluate",
        "report",
        "room-factors",
        "experiment",
        "demo",
        "design",
        "privacy",
        "waypoints",
        "export",
        "sim-server",
        "reproduce",
    }
    assert len(GROUPS) == 11
    for name, sub in choices.items():
        assert sub.format_help().startswith("usage: privnav " + name), name


def test_the_old_gym_notice_stays_out_of_privnav_output():
    """SB3 imports ``gym`` whenever it is installed, and gym prints a four-line notice."""
    pytest.importorskip("gym")
    code = "import privnav.training.train, stable_baselines3.common.vec_env.patch_gym"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert "unmaintained" not in result.stderr
    # ...and the notice is real: without privnav first, gym prints it
    bare = subprocess.run(
        [sys.executable, "-c", "import stable_baselines3.common.vec_env.patch_gym"],
        capture_output=True,
        text=True,
    )
    assert "unmaintained" in bare.stderr
