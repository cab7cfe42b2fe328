from __future__ import annotations

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from privnav.envs import ROOM_LOOP_ID

pytest.importorskip("onnxruntime", reason='ONNX export needs: pip install "privnav[deploy]"')

from privnav.deploy import HashPilot, export_onnx, read_metadata
from privnav.training.runs import load_model
from privnav.training.train import train
from privnav.training.train_config import load_train_config

SMALL = {"scene": {"camera": {"height_px": 48, "width_px": 64}}}
PPO = {"n_steps": 128, "batch_size": 64, "n_epochs": 1}


HASH = "hvline:segment=8,regions=2"


def small_run(out: Path, steps: int = 128, hash: str = HASH, **changes) -> Path:
    """A tiny trained run on the small camera (hvline on 2 regions: a (4, 64, 64) observation)."""
    fields = {"env": SMALL, "ppo": PPO, **changes}
    config = load_train_config(
        None,
        hash=hash,
        total_steps=steps,
        n_envs=1,
        vec_env="dummy",
        checkpoint_every=steps,
        **fields,
    )
    return train(config, out)


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    return small_run(tmp_path_factory.mktemp("deploy") / "run", steps=256)


@pytest.fixture(scope="module")
def moving_run(tmp_path_factory) -> Path:
    """A tiny run whose policy drives: the symmetric throttle starts at half, where the thesis's
    clipped one starts at a standstill, so how far a 256-step policy drives is not left to how
    its floats came out."""
    return small_run(
        tmp_path_factory.mktemp("deploy") / "moving", steps=256, ppo={**PPO, "action": "symmetric"}
    )


def _recorded(
    n: int = 40, hash: str = HASH, **env: object
) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Camera frames (debug view, for the pilot) and the env's observations of the same steps."""
    env = gym.make(ROOM_LOOP_ID, hash=hash, debug_view=True, **SMALL, **env)
    obs, _ = env.reset(seed=0)
    frames, observations = [], []
    for i in range(n):
        frames.append(env.unwrapped.sim.render_camera().copy())  # type: ignore[attr-defined]
        observations.append(obs)
        obs, *_ = env.step(np.array([0.3 * np.sin(i / 5), 0.6], np.float32))
    env.close()
    return frames, observations


def test_onnx_actions_match_sb3_on_recorded_observations(run: Path, tmp_path: Path):
    import onnxruntime as ort

    path = export_onnx(run, tmp_path / "policy.onnx")
    meta = read_metadata(path)
    assert meta["hash"] == "hvline:bin=4,regions=2,segment=8"
    assert (meta["camera_height_px"], meta["camera_width_px"]) == (48, 64)
    model = load_model(run)
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    _, observations = _recorded()
    for obs in observations:
        onnx_action = session.run(["action"], {"observation": obs[None]})[0][0]
        sb3_action, _ = model.predict(obs, deterministic=True)
        assert np.max(np.abs(onnx_action - sb3_action)) <= 1e-5
    with pytest.raises(FileExistsError):
        export_onnx(run, path)


@pytest.mark.parametrize(
    "changes",
    [
        {"ppo": {**PPO, "action": "symmetric"}},
        {"algo": "sac", "sac": {"learning_starts": 64, "batch_size": 16, "buffer_size": 256}},
    ],
    ids=["symmetric-ppo", "sac"],
)
def test_onnx_maps_actions_as_predict_does_for_every_policy_kind(tmp_path: Path, changes):
    import onnxruntime as ort

    run = small_run(tmp_path / "run", **changes)
    session = ort.InferenceSession(
        str(export_onnx(run, tmp_path / "policy.onnx")), providers=["CPUExecutionProvider"]
    )
    model = load_model(run)
    _, observations = _recorded(10)
    for obs in observations:
        onnx_action = session.run(["action"], {"observation": obs[None]})[0][0]
        assert np.max(np.abs(onnx_action - model.predict(obs, deterministic=True)[0])) <= 1e-5
        assert 0.0 <= onnx_action[1] <= 1.0


def test_the_pilot_drives_as_the_policy_and_keeps_no_frame(run: Path, tmp_path: Path):
    path = export_onnx(run, tmp_path / "policy.onnx")
    pilot = HashPilot(path)
    model = load_model(run)
    frames, observations = _recorded(12)
    for frame, obs in zip(frames, observations, strict=True):
        angle, throttle = pilot.run(frame)
        expected, _ = model.predict(obs, deterministic=True)
        assert abs(angle - expected[0]) <= 1e-5 and abs(throttle - expected[1]) <= 1e-5
        image_sized = [
            name
            for name, value in vars(pilot).items()
            if isinstance(value, np.ndarray) and value.size >= frame.shape[0] * frame.shape[1]
        ]
        assert not image_sized
    assert pilot.run(None) == (0.0, 0.0)
    with pytest.raises(ValueError, match="48x64"):
        pilot.run(np.zeros((120, 160, 3), np.uint8))
    pilot.shutdown()


def test_a_pilot_of_a_stacked_policy_keeps_the_last_hashes_as_the_env_does(tmp_path: Path):
    run = small_run(tmp_path / "run", env={**SMALL, "frame_stack": 3})
    path = export_onnx(run, tmp_path / "policy.onnx")
    assert read_metadata(path)["frame_stack"] == 3
    assert read_metadata(path)["observation_shape"][0] == 3 * 2 * 2  # 3 hashes of 2 regions x h, v
    pilot, model = HashPilot(path), load_model(run)
    frames, observations = _recorded(8, frame_stack=3)
    for frame, obs in zip(frames, observations, strict=True):
        expected, _ = model.predict(obs, deterministic=True)
        assert np.allclose(pilot.run(frame), expected, atol=1e-5)


def test_a_colour_hash_policy_exports_and_its_pilot_hashes_the_rgb_frame(tmp_path: Path):
    spec = "hvline:segment=8,regions=2,colour=1"
    run = small_run(tmp_path / "run", hash=spec)
    path = export_onnx(run, tmp_path / "policy.onnx")
    assert read_metadata(path)["observation_shape"][0] == 3 * 4  # 3 planes x 2 regions x h, v
    pilot, model = HashPilot(path), load_model(run)
    frames, observations = _recorded(6, hash=spec)
    for frame, obs in zip(frames, observations, strict=True):
        expected, _ = model.predict(obs, deterministic=True)
        assert np.allclose(pilot.run(frame), expected, atol=1e-5)


def test_training_on_carracing_through_hash_observation_produces_a_model(tmp_path: Path):
    pytest.importorskip("Box2D", reason='CarRacing needs box2d: pip install "gymnasium[box2d]"')
    import json
    import subprocess
    import sys

    run = tmp_path / "car"
    command = [
        sys.executable, "-m", "privnav.cli", "train", "--env", "CarRacing-v3",
        "--env-kwargs", '{"continuous": true, "max_episode_steps": 100}',
        "--hash", "hline:segment=8,bin=16",
        "--steps", "128", "--out", str(run), "--no-progress",
        "--set", "features=cifar", "--set", "n_envs=1", "--set", "vec_env=dummy",
        "--set", "ppo.n_steps=64", "--set", "ppo.batch_size=32", "--set", "ppo.n_epochs=1",
    ]  # fmt: skip
    result = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-2000:]
    assert (run / "model.zip").is_file()
    model = load_model(run)
    assert model.observation_space.shape == (1, 16, 16)
    assert model.action_space.shape == (3,)
    from privnav.evaluation.evaluate import evaluate_run

    report = evaluate_run(run, n_starts=1)
    assert isinstance(report, dict) and report["env_id"] == "CarRacing-v3"
    assert json.loads((run / "eval.json").read_text())["n_episodes"] == 1


def _in_donkey_env(python: str, tmp_path: Path, *args: str) -> dict:
    """``tests/donkey_vehicle.py ARGS OUT.json`` in donkeycar's own environment, privnav from
    source on its path; what it wrote."""
    import json
    import os
    import subprocess

    tests = Path(__file__).resolve().parent
    result = subprocess.run(
        [python, str(tests / "donkey_vehicle.py"), *args, str(tmp_path / "out.json")],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "PYTHONPATH": str(tests.parent / "src")},
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return json.loads((tmp_path / "out.json").read_text())


def test_the_pilot_drives_a_real_donkeycar_vehicle_loop_without_torch_or_mujoco(
    run: Path, tmp_path: Path
):
    """donkeycar 5.3 pins numpy < 2, so it lives in an environment of its own (``make test``
    builds ``.venv-donkey`` and names its python in PRIVNAV_DONKEY_PYTHON): privnav's hash and
    deploy modules must import there from source, without torch, MuJoCo or Gymnasium."""
    import os

    python = os.environ.get("PRIVNAV_DONKEY_PYTHON")
    if not python:
        pytest.skip("needs donkeycar's own environment: run `make test` (it builds .venv-donkey)")
    policy = export_onnx(run, tmp_path / "policy.onnx")
    frames, _ = _recorded(10)
    np.save(tmp_path / "frames.npy", np.stack(frames))
    out = _in_donkey_env(python, tmp_path, str(policy), str(tmp_path / "frames.npy"))
    assert out["numpy"].startswith("1.") and out["heavy_modules"] == []
    assert out["recorded_types"] == ["float"]  # only the pilot's two numbers reach the recorder
    from privnav.hashes import make_hash

    for spec, counts in out["counts"].items():  # numpy 1.26 hashes as numpy 2 does
        assert counts == make_hash(spec).counts(frames[0]).tolist(), spec
    pilot = HashPilot(policy)
    expected = [pilot.run(frame) for frame in frames]
    assert len(out["actions"]) == len(frames)
    assert np.allclose(out["actions"], expected, atol=1e-5)


def test_a_donkeycar_vehicle_drives_a_car_in_the_sim_server_of_another_process(
    moving_run: Path, tmp_path: Path
):
    """The car side in donkeycar's environment, the room in privnav's, a socket between them:
    the pilot's outputs drive the car whose next frame the camera hashes."""
    import json
    import os
    import subprocess
    import sys

    python = os.environ.get("PRIVNAV_DONKEY_PYTHON")
    if not python:
        pytest.skip("needs donkeycar's own environment: run `make test` (it builds .venv-donkey)")
    policy = export_onnx(moving_run, tmp_path / "policy.onnx")
    server = subprocess.Popen(
        [sys.executable, "-m", "privnav.cli", "sim-server", "--port", "0", "--camera", "48x64"],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    try:
        line = server.stdout.readline()  # type: ignore[union-attr]
        assert "privnav sim-server: loop on 127.0.0.1:" in line, line
        port = line.strip().rsplit(":", 1)[1]
        out = _in_donkey_env(python, tmp_path, "--sim", port, str(policy), "40")
    finally:
        server.terminate()
        server.wait(timeout=30)
    assert out["heavy_modules"] == []
    rows = out["rows"]
    assert len(rows) == 40
    hashes = np.load(tmp_path / "out.json.hashes.npy")
    assert hashes.shape == (40, *read_metadata(policy)["observation_shape"])
    pilot = HashPilot(policy, from_hash=True)  # the actions are the pilot's, for those hashes
    assert np.allclose([[r["angle"], r["throttle"]] for r in rows], [pilot.run(h) for h in hashes])
    driven = np.abs(np.diff([r["pos"] for r in rows], axis=0)).sum()
    assert driven > 0.02 and np.mean([r["throttle"] for r in rows]) > 0  # by the pilot's throttle
    assert json.dumps(rows).count("image") == 0  # no frame reached the recorder
    from privnav.navigation.teach import read_recording

    # a recording written by the car's numpy (< 2) reads back in privnav's: hashes, no more
    with np.load(tmp_path / "out.json.drive.npz") as written:  # as the car's numpy wrote it
        assert sorted(written.files) == ["angle", "hashes", "header", "throttle"]
    header, arrays = read_recording(tmp_path / "out.json.drive.npz")
    assert sorted(arrays) == ["angle", "hashes", "throttle"] and header["marks"] == [[39, "end"]]
    assert np.array_equal(arrays["hashes"], hashes)


NETWORK = {"scene": {**SMALL["scene"], "track": {"network": "chord"}}}


@pytest.fixture(scope="module")
def network_runs(tmp_path_factory) -> list[Path]:
    """Two tiny road-network policies (seeds 0 and 1), told commands 0.8 m before a junction;
    seed 1 reads the hash's cells with one shared network (``features="cells"``, exported to
    read only the hash's non-zero bins) and a branch of layers per command, so the ensemble's
    export covers both kinds of network."""
    folder = tmp_path_factory.mktemp("network")
    env = {**NETWORK, "announce_m": 0.8}
    return [
        small_run(
            folder / f"run{seed}",
            task="network",
            algo="dagger",
            env=env,
            seed=seed,
            features=features,
            command_head=head,
        )
        for seed, features, head in ((0, "nature", "input"), (1, "cells", "branched"))
    ]


def test_a_road_network_policy_exports_with_its_command_and_the_pilot_takes_one(
    network_runs: list[Path], tmp_path: Path
):
    import onnxruntime as ort

    network = NETWORK
    run = network_runs[0]
    path = export_onnx(run, tmp_path / "policy.onnx")
    assert read_metadata(path)["commands"] == ["follow", "left", "right", "straight"]
    assert read_metadata(path)["announce_m"] == 0.8  # so must the car's navigator
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    model = load_model(run)
    env = gym.make("privnav/RoadNetwork-v0", hash=model_hash(run), debug_view=True, **network)
    obs, _ = env.reset(seed=0)
    pilot = HashPilot(path)
    frame = env.unwrapped.sim.render_camera().copy()
    actions = {}
    for command in range(4):
        query = {**obs, "command": command}
        expected, _ = model.predict(query, deterministic=True)
        inputs = {"observation": obs["hash"][None], "command": np.array([command], np.int64)}
        onnx_action = session.run(["action"], inputs)[0][0]
        assert np.max(np.abs(onnx_action - expected)) <= 1e-5
        actions[command] = expected
        pilot._history = type(pilot._history)(1)  # a fresh part for every command
        assert np.allclose(
            pilot.run(frame, ["follow", "left", "right", "straight"][command]), expected, atol=1e-5
        )
    assert len({tuple(np.round(a, 6)) for a in actions.values()}) > 1  # the command matters
    with pytest.raises(ValueError, match="command must be one of"):
        pilot.run(frame, "backwards")
    env.close()


def model_hash(run: Path) -> str:
    from privnav.training.runs import load_run_config

    return load_run_config(run).hash


def test_an_ensemble_exported_mirror_averaged_drives_as_the_navigator_drives_it(
    run: Path, network_runs: list[Path], tmp_path: Path, capsys
):
    """``export_onnx(ensemble=..., symmetric=True, steer_gain=1.5)``: one graph that averages
    two policies, each with its own mirror image, and scales the steering, matches :func:`privnav.navigation.navigate`'s driver (the
    same models through SB3's ``predict``) under every command."""
    import onnxruntime as ort

    from privnav.cli import main
    from privnav.navigation import ensemble_predict, mirror_averaged, with_steer_gain
    from privnav.training.dagger_data import Mirror
    from privnav.training.runs import load_run_config

    network, runs = NETWORK, network_runs
    path = tmp_path / "ensemble.onnx"
    argv = ["export", str(runs[0]), "-o", str(path), "--ensemble", str(runs[1]), "--symmetric"]
    assert main([*argv, "--steer-gain", "1.5"]) == 0
    printed = capsys.readouterr().out
    assert "2 policies averaged, each with its mirror image, steering x 1.5" in printed
    driver = {"runs": ["run0", "run1"], "symmetric": True, "steer_gain": 1.5}
    assert read_metadata(path)["driver"] == {**driver, "map_steer": 0.0, "map_side_m": 0.0}
    plain = ort.InferenceSession(
        str(export_onnx(runs[0], tmp_path / "plain.onnx")), providers=["CPUExecutionProvider"]
    )
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    drive = with_steer_gain(
        mirror_averaged(
            ensemble_predict([load_model(r) for r in runs]), Mirror(load_run_config(runs[0]))
        ),
        1.5,
    )
    env = gym.make("privnav/RoadNetwork-v0", hash=model_hash(runs[0]), **network)
    obs, _ = env.reset(seed=0)
    gaps = []
    for step in range(6):
        for command in range(4):
            inputs = {"observation": obs["hash"][None], "command": np.array([command], np.int64)}
            onnx_action = session.run(["action"], inputs)[0][0]
            expected = drive({**obs, "command": command}, {})
            assert np.max(np.abs(onnx_action - expected)) <= 1e-5
            gaps.append(np.max(np.abs(onnx_action - plain.run(["action"], inputs)[0][0])))
        obs, *_ = env.step(np.array([0.2 * np.sin(step), 0.5], np.float32))
    env.close()
    assert max(gaps) > 1e-3  # the ensemble and the mirror change what the graph does
    # a driver folder exports by its own settings: the same graph as those flags
    from privnav.driver import DriverSettings, make_driver

    bundle = make_driver(runs, tmp_path / "driver", DriverSettings(True, 1.5, 0.6, 0.1))
    assert main(["export", str(bundle), "-o", str(tmp_path / "driver.onnx")]) == 0
    assert "blend the map's steering at 0.6" in capsys.readouterr().out
    meta = read_metadata(tmp_path / "driver.onnx")["driver"]
    assert meta == {"runs": ["run0", "run1"], "symmetric": True, "steer_gain": 1.5,
                    "map_steer": 0.6, "map_side_m": 0.1}  # fmt: skip
    bundled = ort.InferenceSession(
        str(tmp_path / "driver.onnx"), providers=["CPUExecutionProvider"]
    )
    inputs = {"observation": obs["hash"][None], "command": np.array([1], np.int64)}
    assert np.array_equal(bundled.run(["action"], inputs)[0], session.run(["action"], inputs)[0])
    with pytest.raises(ValueError, match=r"ensemble: .* must see what"):
        export_onnx(runs[0], tmp_path / "mixed.onnx", ensemble=[run])  # a loop policy


def test_a_driver_of_cell_networks_reads_each_hash_once_and_drives_as_the_navigator_does(
    network_runs: list[Path], tmp_path: Path
):
    """Policies that all read cells share the graph's non-zero bins of the hash, and the
    mirror's first layer is the hash's moved to the mirrored cells (each policy drives the hash
    and its mirror as one batch): the same actions as the navigator's mirror-averaged ensemble
    under every command, empty hash included. A mirror that is no move of cells is refused."""
    import onnxruntime as ort

    from privnav.navigation import ensemble_predict, mirror_averaged, with_steer_gain
    from privnav.training.dagger_data import Mirror
    from privnav.training.runs import load_run_config

    run = network_runs[1]
    path = export_onnx(run, tmp_path / "cells.onnx", ensemble=[run], symmetric=True, steer_gain=1.2)
    ops = {node.op_type for node in __import__("onnx").load(str(path)).graph.node}
    assert "NonZero" in ops  # the sparse graph, not the dense one
    session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    model = load_model(run)
    drive = with_steer_gain(
        mirror_averaged(ensemble_predict([model, model]), Mirror(load_run_config(run))), 1.2
    )
    env = gym.make("privnav/RoadNetwork-v0", hash=model_hash(run), **NETWORK)
    obs, _ = env.reset(seed=1)
    hashes = [np.zeros_like(obs["hash"])]
    for step in range(5):
        hashes.append(obs["hash"])
        obs, *_ = env.step(np.array([0.3 * np.cos(step), 0.5], np.float32))
    env.close()
    # the car's pilot finds the bins itself (numpy) and feeds them where NonZero was
    pilot = HashPilot(path, from_hash=True)
    assert pilot._reads_bins
    for hashed in hashes:
        for command in range(4):
            inputs = {"observation": hashed[None], "command": np.array([command], np.int64)}
            expected = drive({"hash": hashed, "command": command}, {})
            assert np.max(np.abs(session.run(["action"], inputs)[0][0] - expected)) <= 1e-5
            assert np.max(np.abs(np.array(pilot.run(hashed, command)) - expected)) <= 1e-5
    from privnav.deploy.export import _mirror_cells

    cell_of, channel_of = np.repeat([0, 0, 1, 1], 3), np.tile(np.arange(6), 2)  # 2 cells, 2 kinds
    assert _mirror_cells(np.array([2, 3, 0, 1]), cell_of, channel_of).tolist() == [1, 0]
    with pytest.raises(ValueError, match="within a cell"):
        _mirror_cells(np.array([3, 2, 1, 0]), cell_of, channel_of)  # swaps the kinds too


def test_the_pilot_drives_from_the_cameras_hash_as_from_the_frame_and_obeys_the_navigator(
    network_runs: list[Path], tmp_path: Path
):
    """HashCamera hashes the frame once; HashPilot(from_hash=True) gives the frame pilot's
    action from that hash, blends the map's steering at the driver's weight and stops on
    arrival."""
    from privnav.deploy import HashCamera

    run = network_runs[1]
    path = export_onnx(run, tmp_path / "policy.onnx", map_steer=0.5)
    env = gym.make("privnav/RoadNetwork-v0", hash=model_hash(run), debug_view=True, **NETWORK)
    env.reset(seed=0)
    frame = env.unwrapped.sim.render_camera().copy()
    env.close()
    camera = HashCamera(path)
    hashed = camera.run(frame)
    assert hashed is not None and hashed.shape != frame.shape and camera.run(None) is None
    angle, throttle = HashPilot(path).run(frame, "left")
    pilot = HashPilot(path, from_hash=True)
    assert np.allclose(pilot.run(hashed, "left"), (angle, throttle), atol=1e-6)
    assert pilot.map_steer == 0.5  # the driver's weight, from the metadata
    led, _ = pilot.run(hashed, "left", prior_steering=1.0)
    assert led == pytest.approx(min(1.0, 0.5 * angle + 0.5), abs=1e-5)
    assert HashPilot(path, from_hash=True, map_steer=0.0).run(hashed, "left", 1.0)[0] == (
        pytest.approx(angle, abs=1e-6)
    )
    assert pilot.run(hashed, "left", 0.3, arrived=True) == (0.0, 0.0)
    with pytest.raises(ValueError, match="expected the camera's uint8 hash"):
        pilot.run(frame, "left")  # a frame where the hash belongs
    with pytest.raises(ValueError, match=r"trained on 48x64 frames"):
        camera.run(frame[:40])


def test_the_navigator_drives_a_real_donkeycar_vehicle_loop_to_a_place(
    network_runs: list[Path], tmp_path: Path
):
    """camera -> HashCamera -> NavigatorPart -> HashPilot in donkeycar's own loop and
    environment: the frames of the expert's drive through the junction to a place give the
    navigator's commands, its arrival and the pilot's stop, with neither torch nor MuJoCo."""
    import os

    from privnav.deploy import HashCamera, NavigatorPart
    from privnav.navigation import build_network_map, command_expert, reset_options
    from privnav.navigation.map import save_network_map
    from privnav.sim.network import COMMANDS

    python = os.environ.get("PRIVNAV_DONKEY_PYTHON")
    if not python:
        pytest.skip("needs donkeycar's own environment: run `make test` (it builds .venv-donkey)")
    run = network_runs[1]
    policy = export_onnx(run, tmp_path / "policy.onnx")
    network_map = build_network_map(model_hash(run), NETWORK)
    map_path = save_network_map(network_map, tmp_path / "room.npz")
    goal = next(p for p in network_map.places if p.edge == "chord")
    end = network_map.edges["loop-a"]["length_m"]
    route = {"route": ["loop-a", "chord"], "s_m": end - 2.5}
    env = gym.make("privnav/RoadNetwork-v0", hash=model_hash(run), debug_view=True, **NETWORK)
    _, info = env.reset(seed=0, options=reset_options(NETWORK, **route))
    expert, frames = command_expert(env), []
    to_chord = {"command": COMMANDS.index(network_map.edges["loop-a"]["commands"]["chord"])}
    for _ in range(round((2.5 + goal.s_m) / 0.04) + 20):  # about 1 m/s at 15 fps, and past it
        frames.append(env.unwrapped.sim.render_camera().copy())
        _, _, terminated, truncated, info = env.step(expert(to_chord, info))
        if terminated or truncated:
            break
    env.close()
    np.save(tmp_path / "frames.npy", np.stack(frames))
    args = [str(policy), str(map_path), goal.name, str(tmp_path / "frames.npy")]
    out = _in_donkey_env(python, tmp_path, "--navigate", *args)
    assert out["numpy"].startswith("1.") and out["heavy_modules"] == []
    rows = out["rows"]
    assert len(rows) == len(frames)
    assert network_map.edges["loop-a"]["commands"]["chord"] in {r["command"] for r in rows}
    arrived = [k for k, r in enumerate(rows) if r["arrived"]]
    assert arrived and all(rows[k]["arrived"] for k in range(arrived[0], len(rows)))
    assert all((r["angle"], r["throttle"]) == (0.0, 0.0) for r in rows[arrived[0] :])
    camera, part = HashCamera(policy), NavigatorPart(map_path, goal=goal.name, policy=policy)
    pilot = HashPilot(policy, from_hash=True)
    for frame, row in zip(frames, rows, strict=True):  # the same numbers as in this process
        hashed = camera.run(frame)
        command, prior, done, _, _ = part.run(hashed)
        assert (command, done) == (row["command"], row["arrived"])
        assert np.allclose(
            pilot.run(hashed, command, prior, done), (row["angle"], row["throttle"]), atol=1e-5
        )
