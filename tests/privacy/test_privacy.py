from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from privnav.privacy import (
    AttackConfig,
    DatasetConfig,
    generate_dataset,
    load_dataset,
    measure_privacy,
    roc_auc,
)
from privnav.privacy.attacks import (
    THUMBNAIL_SPEC,
    detector_scores,
    featurise,
    image_scores,
    reconstruct,
    targets,
    train_detector,
    train_inverter,
)


@pytest.fixture(scope="module")
def dataset(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("attack") / "data"
    return generate_dataset(
        out, DatasetConfig(rooms=(6, 1, 2), frames_per_room=100, seed=3), progress=False
    )


def test_dataset_is_split_by_room_and_says_it_holds_raw_frames(dataset: Path):
    metadata = json.loads((dataset / "metadata.json").read_text())
    assert metadata["contains_raw_frames"] is True and "RAW CAMERA FRAMES" in metadata["warning"]
    data = load_dataset(dataset, frame_shape=(120, 160))
    rooms = {split: set(data[split].room.tolist()) for split in data}
    assert len(rooms["train"]) == 6 and len(rooms["val"]) == 1 and len(rooms["test"]) == 2
    assert not (rooms["train"] & rooms["test"]) and not (rooms["train"] & rooms["val"])
    for split in data.values():
        assert split.frames.dtype == np.uint8 and split.frames.shape[1:] == (120, 160)
        assert 0.2 < split.person.mean() < 0.9  # both classes, roughly balanced


def test_attack_works_where_information_exists_and_not_where_it_does_not(dataset: Path):
    data = load_dataset(dataset)
    y = {s: targets(data[s].frames) for s in data}
    config = AttackConfig(epochs=15, detector_epochs=8)
    mean_image = np.rint(y["train"].mean(axis=0)).astype(np.uint8)
    base_ssim, base_psnr = image_scores(np.repeat(mean_image[None], len(y["test"]), 0), y["test"])

    x = {s: featurise(THUMBNAIL_SPEC, data[s].frames) for s in data}
    inverter = train_inverter(x["train"], y["train"], x["val"], y["val"], seed=0, config=config)
    ssim, psnr = image_scores(reconstruct(inverter, x["test"]), y["test"])
    assert ssim > base_ssim + 0.04 and psnr > base_psnr + 2.0, (ssim, base_ssim, psnr, base_psnr)
    detector = train_detector(
        x["train"], data["train"].person, x["val"], data["val"].person, 0, config
    )
    assert roc_auc(detector_scores(detector, x["test"]), data["test"].person) > 0.7

    constant = {s: np.zeros((len(data[s].frames), 1, 16, 16), np.uint8) for s in data}
    inverter = train_inverter(
        constant["train"], y["train"], constant["val"], y["val"], seed=0, config=config
    )
    ssim, psnr = image_scores(reconstruct(inverter, constant["test"]), y["test"])
    assert ssim <= base_ssim + 0.01 and psnr <= base_psnr + 0.3, (ssim, base_ssim, psnr, base_psnr)
    detector = train_detector(
        constant["train"], data["train"].person, constant["val"], data["val"].person, 0, config
    )
    assert roc_auc(
        detector_scores(detector, constant["test"]), data["test"].person
    ) == pytest.approx(0.5, abs=0.02)


def test_roc_auc_matches_the_pairwise_definition():
    rng = np.random.default_rng(0)
    scores = rng.normal(size=200).round(1)  # many ties
    labels = rng.random(200) < 0.4
    pos, neg = scores[labels], scores[~labels]
    pairwise = np.mean([(p > n) + 0.5 * (p == n) for p in pos for n in neg])
    assert roc_auc(scores, labels) == pytest.approx(pairwise)
    assert roc_auc(np.array([1.0, 2.0]), np.array([False, True])) == 1.0
    with pytest.raises(ValueError, match="both classes"):
        roc_auc(np.array([1.0, 2.0]), np.array([True, True]))


def test_privacy_table_has_hashes_references_and_never_overwrites(dataset: Path, tmp_path: Path):
    out = tmp_path / "table"
    table = measure_privacy(
        dataset,
        out,
        hashes=("hline", "random-lines:lines=64"),
        seeds=(0, 1),
        config=AttackConfig(epochs=1, detector_epochs=1),
        progress=False,
    )
    specs = [r["spec"] for r in table["results"]]
    assert specs == [
        "hline:bin=4,regions=1,segment=16",
        "random-lines:bin=4,regions=1,seed=0,lines=64,segment=0",
        THUMBNAIL_SPEC,
    ]
    for r in table["results"]:
        assert len(r["per_seed"]) == 2 and {"mean", "std"} <= set(r["ssim"]) and "same_room" in r
        assert 0.0 <= r["auc"]["mean"] <= 1.0
    assert table["mean_image_baseline"]["auc"] == 0.5 and table["test_rooms"]
    assert not Path(table["dataset"]).is_absolute()  # result files name no machine paths
    assert (out / table["dataset"] / "metadata.json").is_file()
    markdown = (out / "privacy.md").read_text()
    assert (
        "no information" in markdown
        and "non-private control" in markdown
        and "Least leaking" in markdown
    )
    assert (out / "reconstructions.png").stat().st_size > 10_000
    with pytest.raises(FileExistsError, match=r"privacy\.json"):
        measure_privacy(dataset, out, hashes=("hline",), seeds=(0,))


def test_bad_privacy_inputs_fail_clearly(dataset: Path, tmp_path: Path):
    with pytest.raises(ValueError, match="unknown hash"):
        measure_privacy(dataset, tmp_path / "a", hashes=("hexagon",))
    with pytest.raises(ValueError, match="raw image"):
        measure_privacy(dataset, tmp_path / "b", hashes=("none",))
    (tmp_path / "empty").mkdir()
    with pytest.raises(FileNotFoundError, match="no privnav attack dataset"):
        measure_privacy(tmp_path / "empty", tmp_path / "c", hashes=("hline",))
    with pytest.raises(ValueError, match="120x160 frames; expected 64x64"):
        load_dataset(dataset, frame_shape=(64, 64))
    with pytest.raises(FileExistsError, match="already holds a dataset"):
        generate_dataset(dataset, DatasetConfig(rooms=(1, 1, 1), frames_per_room=1))
    with pytest.raises(ValueError, match="rooms"):
        DatasetConfig(rooms=(1, 0, 1))
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()
