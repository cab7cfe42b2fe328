from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from privnav.envs import ROOM_LOOP_ID
from privnav.hashes import make_hash
from privnav.sim import SceneConfig, Track, TrackConfig
from privnav.sim.scene import make_scene
from privnav.waypoints import (
    DriveSpec,
    PlaceMap,
    WaypointInfo,
    WaypointRecogniser,
    derive_waypoints,
    drive_lap,
    load_map,
    load_waypoints,
    localise,
    loop_distance,
    save_map,
)
from privnav.waypoints.evaluate import CONDITIONS, build_map, evaluate_map
from privnav.waypoints.recognise import localisation_scores


def test_an_ellipse_has_two_left_turns_at_the_ends_of_its_long_axis_and_no_furniture():
    scene = SceneConfig(
        n_obstacles=0, track=TrackConfig(scale_x_m=3.0, scale_y_m=2.2, harmonics=())
    )
    track = Track(scene.track)
    places = derive_waypoints(scene, track)
    turns = [w for w in places if w.kind == "turn"]
    # curvature a/b^2 = 0.62 /m (radius 1.6 m) at the long axis' ends; b/a^2 (4.1 m) at the others
    assert [w.name for w in turns] == ["turn 1 (left) apex", "turn 2 (left) apex"]
    apexes = np.array([w.s_m for w in turns])
    assert np.all(loop_distance(apexes, np.array([0.0, track.length_m / 2]), track.length_m) < 0.1)
    assert places[0].name == "start line" and not [w for w in places if w.kind == "furniture"]


def test_the_default_room_names_the_furniture_the_lane_passes_and_no_other():
    scene = make_scene("default")
    track = Track(scene.track)
    passed = {
        w.name.removeprefix("passing the ")
        for w in derive_waypoints(scene, track)
        if w.kind == "furniture"
    }
    from privnav.sim.layout import place_obstacles

    for obstacle in place_obstacles(scene, track):
        gap = np.linalg.norm(track.points[:, None] - obstacle.footprint()[None], axis=2).min()
        assert (obstacle.name in passed) == (gap < 0.6), (obstacle.name, gap)
    assert passed  # the default room has furniture beside its lane


def test_user_waypoints_load_from_yaml_and_bad_ones_name_the_problem(tmp_path: Path):
    path = tmp_path / "mine.yaml"
    path.write_text("- {name: dock, s_m: 0.0}\n- {name: kitchen doorway, s_m: 7.4}\n")
    assert [(w.name, w.s_m, w.kind) for w in load_waypoints(path, 18.5)] == [
        ("dock", 0.0, "user"),
        ("kitchen doorway", 7.4, "user"),
    ]
    path.write_text("- {name: far away, s_m: 30}\n")
    with pytest.raises(ValueError, match=r"'far away'.*s_m must be in \[0, 18.50\).*got 30"):
        load_waypoints(path, 18.5)
    path.write_text("- {name: x, where: 3}\n")
    with pytest.raises(ValueError, match="exactly the keys name and s_m"):
        load_waypoints(path, 18.5)


@pytest.fixture(scope="module")
def hline_map() -> PlaceMap:
    return build_map("hline")


def test_the_map_lap_itself_is_recognised_everywhere(hline_map: PlaceMap):
    lap = drive_lap(hline_map.hash, drive=DriveSpec())
    for matcher in ("nn", "sequence"):
        scores = localisation_scores(localise(hline_map, lap, matcher))
        assert scores["recall@1_0.25m"] == 1.0 and scores["median_error_m"] == 0.0, matcher


def test_recall_collapses_on_a_shuffled_map(hline_map: PlaceMap):
    lap = drive_lap(hline_map.hash, drive=DriveSpec(start=0.37))
    honest = localisation_scores(localise(hline_map, lap, "sequence"))
    order = np.random.default_rng(0).permutation(len(hline_map.s_m))
    shuffled = dataclasses.replace(hline_map, s_m=hline_map.s_m[order])  # places lose their hashes
    broken = localisation_scores(localise(shuffled, lap, "sequence"))
    assert honest["recall@1_0.5m"] > 0.95 and broken["recall@1_0.5m"] < 0.2, (honest, broken)


def test_the_map_file_holds_hashes_and_arc_lengths_only_and_is_never_overwritten(
    hline_map: PlaceMap, tmp_path: Path
):
    path = save_map(hline_map, tmp_path / "map.npz")
    with np.load(path) as data:
        assert sorted(data.files) == ["hashes", "header", "s_m"]
        header = json.loads(str(data["header"]))
        hashes = data["hashes"]
    assert header["contains_raw_frames"] is False
    space = make_hash(hline_map.hash).observation_space(120, 160)
    assert hashes.shape[1:] == space.shape and hashes.dtype == np.uint8  # hash-shaped, no frame
    # every stored place is exactly what the camera's hash emits at that point of the lap
    env = gym.make(ROOM_LOOP_ID, hash=hline_map.hash)
    obs, _ = env.reset(options={"start": 0.0})
    assert np.array_equal(hashes[0], obs)
    env.close()
    again = load_map(path)
    assert np.array_equal(again.hashes, hline_map.hashes) and again.waypoints == hline_map.waypoints
    with pytest.raises(FileExistsError, match="never overwritten"):
        save_map(hline_map, path)
    thumbnail = dataclasses.replace(hline_map, hash="none:height=16,width=16")
    with np.load(save_map(thumbnail, tmp_path / "thumb.npz")) as data:
        assert json.loads(str(data["header"]))["contains_raw_frames"] is True  # said, not hidden
    # a map appears whole or not at all: a write that fails half-way leaves nothing behind (a
    # benchmark that wants the same map meanwhile would have opened half a file, 2026-12-21)
    from privnav.waypoints.mapfile import write_map_file

    header = {"format": "x", "hash": hline_map.hash}
    with pytest.raises(ValueError, match="allow_pickle"):
        write_map_file(tmp_path / "half.npz", header, hashes=hline_map.hashes, bad=np.array([{}]))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map.npz", "thumb.npz"]


def test_the_recogniser_announces_waypoints_in_info_while_driving(hline_map: PlaceMap):
    from privnav.sim import PurePursuitDriver

    env = WaypointInfo(gym.make(ROOM_LOOP_ID, hash=hline_map.hash), WaypointRecogniser(hline_map))
    room = env.unwrapped
    expert = PurePursuitDriver(room.track, room.scene_config.car)
    _, info = env.reset(options={"start": 0.37})
    announced, errors = set(), []
    for _ in range(300):
        *_, info = env.step(expert.act(info["pos"], info["yaw"]))
        wp = info["waypoint"]
        errors.append(
            float(loop_distance(np.array(wp["s_m"]), info["s"], hline_map.track_length_m))
        )
        if wp["name"] is not None:
            announced.add(wp["name"])
    env.close()
    assert np.median(errors) < 0.1
    passed = {w.name for w in hline_map.waypoints if 0.37 * 18.47 + 1 < w.s_m < 0.37 * 18.47 + 8}
    assert passed and passed <= announced, (passed, announced)
    with pytest.raises(ValueError, match="must be the map's"):
        WaypointInfo(gym.make(ROOM_LOOP_ID, hash="vline"), WaypointRecogniser(hline_map))


def test_evaluate_reports_every_condition_and_matcher(hline_map: PlaceMap):
    result = evaluate_map(hline_map, CONDITIONS[:2]).result
    assert [c["name"] for c in result["conditions"]] == ["map lap", "other start"]
    for condition in result["conditions"]:
        assert set(condition["matchers"]) == {"nn", "sequence"} and condition["lap_completed"]
        for scores in condition["matchers"].values():
            assert (
                scores["waypoints_detected"]
                == f"{len(hline_map.waypoints)}/{len(hline_map.waypoints)}"
            )
            assert {w["name"] for w in scores["waypoints"]} == {w.name for w in hline_map.waypoints}


def test_the_orb_bag_of_words_baseline_localises_raw_frames():
    pytest.importorskip("cv2")
    from privnav.waypoints.matchers import OrbBow

    raw_map = build_map("none")  # raw frames: the conventional baseline, never a privnav map
    features = OrbBow(raw_map.hashes)
    assert features.map.shape == (len(raw_map.s_m), 256)
    lap = drive_lap("none", drive=DriveSpec(start=0.37, offset_m=0.1))
    scores = localisation_scores(localise(raw_map, lap, "sequence", features))
    assert scores["recall@1_0.5m"] > 0.9, scores
    shuffled = dataclasses.replace(raw_map, s_m=np.roll(raw_map.s_m, len(raw_map.s_m) // 2))
    broken = localisation_scores(localise(shuffled, lap, "sequence", features))
    assert broken["recall@1_0.5m"] < 0.2, broken  # it is the frames that localise, not chance


def test_the_learned_embedding_trains_on_training_rooms_and_embeds_a_map(hline_map: PlaceMap):
    from privnav.waypoints.embedding import EmbeddingConfig, train_embedding

    embedding, summary = train_embedding("hline", EmbeddingConfig(n_rooms=2, steps=120, dim=16))
    assert summary["loss_last_100"] < 0.5 * summary["loss_chance"], summary
    features = embedding.features_for(hline_map)
    assert features.map.shape == (len(hline_map.s_m), 16)
    assert np.allclose(np.linalg.norm(features.map, axis=1), 1.0, atol=1e-5)
    lap = drive_lap(hline_map.hash, drive=DriveSpec(start=0.37))
    scores = localisation_scores(localise(hline_map, lap, "sequence", features))
    assert scores["recall@1_0.5m"] > 0.5, scores  # a room it never saw, same line and light


def test_validation_laps_announce_every_waypoint_correctly(hline_map: PlaceMap):
    from privnav.envs import RoomLoopConfig
    from privnav.evaluation.policies import ExpertPolicy
    from privnav.waypoints.validation import validation_waypoints

    config = RoomLoopConfig()
    result = validation_waypoints(
        ExpertPolicy(config), hline_map.hash, config, hline_map, n_starts=2
    )
    assert [s["end"] for s in result["starts"]] == ["lap", "lap"]
    names = {w.name for w in hline_map.waypoints}
    for start in result["starts"]:
        announced = [e["name"] for e in start["announced"]]
        # each once; the start line may come again as the lap closes on it
        assert set(announced) == names and len(announced) <= len(names) + 1, announced
        assert start["median_error_m"] < 0.05
    assert result["correct"] == result["announcements"] >= 2 * len(names)


def test_a_run_maps_its_own_room_and_its_validation_laps_announce_waypoints(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
):
    from privnav.cli import main
    from privnav.config import from_mapping
    from privnav.training.train import TrainConfig, train

    config = from_mapping(
        TrainConfig,
        {
            "hash": "hline:segment=8",
            "total_steps": 64,
            "n_envs": 1,
            "vec_env": "dummy",
            "checkpoint_every": 64,
            "env": {"scene": {"camera": {"height_px": 48, "width_px": 64}}},
            "ppo": {"n_steps": 64, "batch_size": 32, "n_epochs": 1},
        },
    )
    run = train(config, tmp_path / "run")
    assert main(["waypoints", "map", "--run", str(run), "--out", str(tmp_path / "m.npz")]) == 0
    args = ["evaluate", str(run), "--starts", "2", "--max-steps", "20"]
    assert main([*args, "--waypoints", str(tmp_path / "m.npz")]) == 0
    out = capsys.readouterr().out
    assert "start 0.000 waypoints:" in out and "announcements correct" in out
    result = json.loads((run / "waypoints.json").read_text())
    assert len(result["starts"]) == 2 and (run / "waypoints.png").stat().st_size > 5_000
    table = tmp_path / "eval"
    assert (
        main(["waypoints", "eval", str(tmp_path / "m.npz"), "--out", str(table), "--matcher", "nn"])
        == 0
    )
    conditions = json.loads((table / "waypoints.json").read_text())["results"][0]["conditions"]
    assert [c["name"] for c in conditions] == [c.name for c in CONDITIONS]
    assert conditions[0]["matchers"]["nn"]["recall@1_0.5m"] == 1.0  # the map lap itself
    assert (table / "similarity.png").is_file() and "| nn | dim |" in (
        table / "waypoints.md"
    ).read_text()
    other = tmp_path / "default-room.npz"
    assert main(["waypoints", "map", "--hash", "hline:segment=8", "--out", str(other)]) == 0
    assert main([*args, "--waypoints", str(other)]) == 2
    assert "was made in another room" in capsys.readouterr().err


def test_similarity_from_the_filled_bins_is_the_dense_product():
    """Features.similarity (the navigator's per-frame scores, read from a hash's filled bins)
    equals the cosine of the standardised hashes over the whole map, for a map place, a new
    hash, one filling bins the map never varied, and an empty one."""
    from privnav.waypoints.matchers import Features

    rng = np.random.default_rng(0)
    counts = rng.poisson(3.0, (40, 6, 8, 8)) * (rng.random((40, 6, 8, 8)) < 0.1)
    counts[:, 0] = 5  # bins constant over the map: dropped
    features = Features(counts.astype(np.uint8))
    query = rng.poisson(3.0, (6, 8, 8)) * (rng.random((6, 8, 8)) < 0.1)
    outside = query.copy()
    outside[0] = 9  # a bin the map kept constant, filled differently
    for hash in (counts[7], query, outside, np.zeros_like(query)):
        hash = hash.astype(np.uint8)
        dense = features.map @ features(hash[None])[0]
        np.testing.assert_allclose(features.similarity(hash), dense, atol=1e-5)
    assert int(np.argmax(features.similarity(counts[7].astype(np.uint8)))) == 7
