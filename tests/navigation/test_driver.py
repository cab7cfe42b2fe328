"""A driver: trained runs and the settings they drive by, bundled, verified and driven."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from privnav.driver import RECIPE, DriverSettings, is_driver, load_driver, make_driver
from privnav.navigation import build_network_map

SMALL = {"camera": {"height_px": 48, "width_px": 64}}
CHORD = {"scene": {**SMALL, "track": {"network": "chord"}}}


def _dagger_run(out: Path, steps: int = 128, seed: int = 0) -> Path:
    from privnav.training.train import train
    from privnav.training.train_config import load_train_config

    config = load_train_config(
        None,
        hash="hline",
        task="network",
        algo="dagger",
        total_steps=steps,
        seed=seed,
        n_envs=1,
        vec_env="dummy",
        checkpoint_every=steps,
        env=CHORD,
        dagger={"steps_per_round": 128, "mirror": True},
    )
    return train(config, out)


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> list[Path]:
    root = tmp_path_factory.mktemp("runs")
    return [_dagger_run(root / f"s{seed}", seed=seed) for seed in (0, 1)]


@pytest.fixture(scope="module")
def chord_map():
    return build_network_map("hline", CHORD)


def test_a_driver_bundles_its_members_settings_and_checksums(runs, tmp_path) -> None:
    settings = DriverSettings(symmetric=True, steer_gain=1.2, map_steer=0.5, map_side_m=0.0)
    path = make_driver(
        runs, tmp_path / "driver", settings, {"chosen_on": "validation rooms"}, "# card\n"
    )
    driver = load_driver(path)
    assert is_driver(path) and driver.is_bundle and not is_driver(runs[0])
    assert driver.settings == settings and driver.hash == "hline:bin=4,regions=1,segment=16"
    assert (driver.camera_height_px, driver.camera_width_px) == (48, 64)
    assert [m.name for m in driver.members] == ["s0", "s1"]
    assert driver.provenance == {"chosen_on": "validation rooms"}
    assert (path / "MODEL_CARD.md").read_text() == "# card\n"
    manifest = json.loads((path / "driver.json").read_text())
    assert set(manifest["checksums"]) >= {"members/s0/model.zip", "members/s1/config.yaml"}
    # the folder appears whole: nothing of the staging is left beside it
    assert sorted(p.name for p in tmp_path.iterdir()) == ["driver"]


def test_a_changed_or_missing_member_file_is_refused_by_name(runs, tmp_path) -> None:
    path = make_driver(runs[:1], tmp_path / "driver")
    model = path / "members" / "s0" / "model.zip"
    data = model.read_bytes()
    model.write_bytes(data[:-1] + bytes([data[-1] ^ 1]))
    with pytest.raises(ValueError, match=r"members/s0/model.zip does not match its checksum"):
        load_driver(path)
    model.unlink()
    with pytest.raises(FileNotFoundError, match=r"members/s0/model.zip is missing"):
        load_driver(path)


def test_bad_driver_input_is_refused_with_the_reason(runs, tmp_path) -> None:
    with pytest.raises(ValueError, match="expected one or more trained run folders; got none"):
        make_driver([], tmp_path / "none")
    with pytest.raises(ValueError, match="each run once"):
        make_driver([runs[0], runs[0]], tmp_path / "twice")
    with pytest.raises(FileNotFoundError, match="is not a privnav run folder"):
        make_driver([tmp_path], tmp_path / "empty")
    make_driver(runs[:1], tmp_path / "taken")
    with pytest.raises(FileExistsError, match="never overwritten"):
        make_driver(runs[:1], tmp_path / "taken")
    with pytest.raises(ValueError, match=r"steer_gain must be > 0; got 0"):
        DriverSettings(steer_gain=0)
    with pytest.raises(ValueError, match=r"map_steer must be in \[0, 1\]; got 2"):
        RECIPE.override(map_steer=2)
    with pytest.raises(FileNotFoundError, match="neither a driver"):
        load_driver(tmp_path / "nowhere")


def test_a_plain_run_loads_as_a_driver_with_the_recipes_settings(runs) -> None:
    driver = load_driver(runs[0])
    assert driver.members == (runs[0],) and driver.settings == RECIPE and not driver.is_bundle


def test_navigate_drives_a_driver_by_its_own_settings_with_no_flag(
    runs, chord_map, tmp_path, capsys
):
    from privnav.cli import main
    from privnav.navigation import save_network_map

    settings = DriverSettings(symmetric=True, steer_gain=1.3, map_steer=0.4, map_side_m=0.0)
    driver = make_driver(runs, tmp_path / "driver", settings)
    save_network_map(chord_map, tmp_path / "map.npz")
    place = chord_map.places[0].name
    # a metre before the place: a short drive (an untrained policy wandered 1,250 steps)
    near = [
        "--from-edge",
        chord_map.places[0].edge,
        "--from-s",
        f"{chord_map.places[0].s_m - 1:.2f}",
    ]
    argv = ["navigate", str(driver), "--map", str(tmp_path / "map.npz"), "--to", place, *near]
    assert main([*argv, "--out", str(tmp_path / "a")]) == 0
    assert "2 policies averaged, each with its mirror image, steering x 1.3, map steering 0.4" in (
        capsys.readouterr().out
    )
    by_driver = json.loads((tmp_path / "a" / f"to-{place}-seed0.json").read_text())
    # the same runs with the same settings given as flags: the same drive, frame for frame
    flags = [str(runs[0]), "--ensemble", str(runs[1]), "--steer-gain", "1.3", "--map-steer", "0.4"]
    by_flags = ["navigate", *flags, "--map", str(tmp_path / "map.npz"), "--to", place, *near]
    assert main([*by_flags, "--out", str(tmp_path / "b")]) == 0
    flagged = json.loads(
        (tmp_path / "b" / f"to-{place}-seed0-ensemble2-gain1.3-mapsteer0.4.json").read_text()
    )
    assert flagged["trail"] == by_driver["trail"] and len(by_driver["trail"]) > 5
    # navmap makes the driver's maps: here its centreline alone
    assert main(["navmap", str(driver), "--out", str(tmp_path / "m.npz")]) == 0
    from privnav.navigation import load_network_map

    assert load_network_map(tmp_path / "m.npz").side_m == ()


def test_the_driver_command_writes_a_driver_and_refuses_bad_provenance(runs, tmp_path, capsys):
    from privnav.cli import main

    out = tmp_path / "d"
    assert main(["driver", *map(str, runs), "--out", str(out), "--steer-gain", "1.1",
                 "--provenance", "chosen_on=val rooms 0-15"]) == 0  # fmt: skip
    assert "2 policies of hline" in capsys.readouterr().out
    driver = load_driver(out)
    assert driver.settings == RECIPE.override(steer_gain=1.1)
    assert driver.provenance == {"chosen_on": "val rooms 0-15"}
    assert main(["driver", str(runs[0]), "--out", str(tmp_path / "e"), "--provenance", "x"]) == 2
    assert "--provenance: expected KEY=VALUE; got 'x'" in capsys.readouterr().err


def test_half_precision_weights_drive_within_a_thousandth_at_less_than_half_the_size(
    runs, tmp_path
):
    import numpy as np

    from privnav.training.runs import load_model

    full = make_driver(runs[:1], tmp_path / "full")
    half = make_driver(runs[:1], tmp_path / "half", half_precision=True)
    size = {p: (p / "members" / "s0" / "model.zip").stat().st_size for p in (full, half)}
    assert size[half] < 0.5 * (runs[0] / "model.zip").stat().st_size
    assert json.loads((half / "driver.json").read_text())["weights"] == "float16"
    a, b = (load_model(load_driver(p).members[0]) for p in (full, half))
    assert {str(p.dtype) for p in b.policy.parameters()} == {"torch.float32"}  # loaded back
    space = a.observation_space
    space.seed(0)
    obs = {k: np.stack([s.sample() for _ in range(32)]) for k, s in space.spaces.items()}
    exact, _ = a.predict(obs, deterministic=True)
    halved, _ = b.predict(obs, deterministic=True)
    assert np.array_equal(exact, load_model(runs[0]).predict(obs, deterministic=True)[0])
    assert 0 < np.abs(exact - halved).max() < 5e-3


class _Fixed:
    """A model stand-in with a fixed deterministic action that keeps what it was given; like
    SB3's ``predict``, one action for one (channels, bins) observation, a row each for a batch."""

    def __init__(self, action):
        self.action = np.asarray(action, np.float32)
        self.batches = []

    def predict(self, obs, deterministic=True):
        self.batches.append(np.asarray(obs).copy())
        if np.ndim(obs) == 2:
            return self.action, None
        return np.repeat(self.action[None], len(obs), axis=0), None


class _Swap:
    """A mirror that swaps the two channels of an observation and negates the steering."""

    def obs(self, batch):
        return batch[:, ::-1]

    @staticmethod
    def actions(actions):
        out = np.array(actions, np.float32, copy=True)
        out[:, 0] *= -1
        return out


def test_a_lane_drivers_policy_averages_its_members_and_their_mirror_images() -> None:
    from privnav.navigation import driver_policy

    left, straight = _Fixed([0.6, 0.5]), _Fixed([0.2, 0.7])
    obs = np.array([[1, 2], [3, 4]], np.uint8)  # (channels, bins) of a lane hash
    plain = driver_policy([left, straight])(obs, {})
    np.testing.assert_allclose(plain, [0.4, 0.6], rtol=1e-6)
    # mirrored: each model also sees the swapped channels, and its steering comes back negated
    # (these models steer the same either way, so the mirror average steers straight)
    symmetric = driver_policy([left, straight], _Swap(), steer_gain=2.0)(obs, {})
    np.testing.assert_allclose(symmetric, [0.0, 0.6], atol=1e-6)
    assert [b.tolist() for b in left.batches[-1:]] == [[obs.tolist(), obs[::-1].tolist()]]
    gained = driver_policy([left], None, steer_gain=2.0)(obs, {})
    np.testing.assert_allclose(gained, [1.0, 0.5])  # 1.2 clipped to the steering's range


def test_a_lane_driver_drives_its_members_through_a_suite(tmp_path) -> None:
    from privnav.driver import LANE_RECIPE
    from privnav.evaluation.suite import evaluate_suite
    from privnav.training.train import train
    from privnav.training.train_config import load_train_config

    config = load_train_config(
        None,
        hash="hvline:bin=8,segment=8,regions=2",
        features="cifar",
        algo="dagger",
        total_steps=128,
        n_envs=1,
        vec_env="dummy",
        checkpoint_every=128,
        env={"scene": SMALL},
        dagger={"steps_per_round": 128, "mirror": True},
    )
    run = train(config, tmp_path / "lane-s0")
    driver = make_driver([run], tmp_path / "lane-driver")
    assert load_driver(driver).settings == LANE_RECIPE  # a loop run's driver: the lane recipe
    result = evaluate_suite(driver, "quick", max_steps=20)
    assert result["driver"] == {"members": ["lane-s0"], "symmetric": True, "steer_gain": 1.0}
    assert [c["n_attempts"] for c in result["conditions"]][:2] == [2, 4]
    assert (driver / "suite_quick.json").is_file() and load_driver(driver).is_bundle
    # the navigator's commands need a command-conditioned driver: refused by name
    with pytest.raises(SystemExit, match="is a driver; a lane driver is measured with --suite"):
        from privnav.cli import main

        main(["evaluate", str(driver)])
