from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from privnav.privacy import (
    AttackConfig,
    AttackDidNotTrain,
    DatasetConfig,
    generate_dataset,
    load_dataset,
    measure_privacy,
    paired_auc,
    roc_auc,
)
from privnav.privacy.dataset import VOCABULARY
from privnav.privacy.detectors import train_classifier
from privnav.privacy.inversion import ridge_attack, train_inverter
from privnav.privacy.protocol import PERMUTED_SPEC, THUMBNAIL_SPEC, featurise, image_scores, targets
from privnav.privacy.retrieval import knn_attack, knn_classifier
from privnav.sim.textures import SCREEN_PICTURES


@pytest.fixture(scope="module")
def dataset(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("attack") / "data"
    return generate_dataset(
        out, DatasetConfig(rooms=(6, 1, 2), frames_per_room=100, seed=3), progress=False
    )


def test_dataset_is_split_by_room_and_says_it_holds_raw_frames(dataset: Path):
    metadata = json.loads((dataset / "metadata.json").read_text())
    assert metadata["contains_raw_frames"] is True and "RAW CAMERA FRAMES" in metadata["warning"]
    assert metadata["vocabulary"] == list(VOCABULARY)
    data = load_dataset(dataset, frame_shape=(120, 160))
    rooms = {split: set(data[split].room.tolist()) for split in data}
    assert len(rooms["train"]) == 6 and len(rooms["val"]) == 1 and len(rooms["test"]) == 2
    assert not (rooms["train"] & rooms["test"]) and not (rooms["train"] & rooms["val"])
    for split in data.values():
        assert split.frames.dtype == np.uint8 and split.frames.shape[1:] == (120, 160)
        assert 0.2 < split.person.mean() < 0.9  # both classes, roughly balanced
        assert split.hidden.shape == split.frames.shape  # the paired, person-hidden render
        changed = np.count_nonzero(split.frames != split.hidden, axis=(1, 2))
        assert np.all(changed[split.person] >= 30) and np.all(changed[~split.person] < 30)
        assert (split.word >= 0).mean() > 0.1 and split.word.max() < len(VOCABULARY)
        assert 0 <= split.screen.max() < len(SCREEN_PICTURES)  # the screen in view somewhere
    # the screen in view in >= 5 % of frames, showing each of its pictures
    screens = np.concatenate([d.screen for d in data.values()])
    assert np.mean(screens >= 0) > 0.05
    assert set(screens[screens >= 0].tolist()) == set(range(len(SCREEN_PICTURES)))
    assert metadata["screen_pictures"] == list(SCREEN_PICTURES)


def test_a_colour_dataset_keeps_rgb_frames_whose_luma_is_the_grey_and_feeds_colour_hashes(
    tmp_path: Path, dataset: Path
):
    from privnav.hashes import make_hash, rgb_to_grey
    from privnav.privacy.retrieval import reidentify

    out = generate_dataset(
        tmp_path / "colour",
        DatasetConfig(rooms=(2, 1, 2), frames_per_room=6, seed=3, colour=True),
        progress=False,
    )
    metadata = json.loads((out / "metadata.json").read_text())
    assert "frames_rgb" in metadata["columns"]
    data = load_dataset(out)
    spec = "hvline:segment=4,bin=8,grid_rows=3,grid_cols=7,band_top_pct=40,colour=1"
    for split in data.values():
        assert split.frames_rgb.shape == (*split.frames.shape, 3)
        assert np.array_equal(rgb_to_grey(split.frames_rgb), split.frames)
        assert np.array_equal(rgb_to_grey(split.hidden_rgb), split.hidden)
        assert split.camera(spec) is split.frames_rgb and split.camera("hline") is split.frames
        assert split.camera(spec, hidden=True) is split.hidden_rgb
    x = {k: featurise(spec, data[k].camera(spec)) for k in ("train", "test")}
    assert x["test"].shape[1:] == make_hash(spec).output_shape(120, 160)
    assert 0.0 <= reidentify(x["test"], x["train"], data["test"])["room_top1"]["estimate"] <= 1.0
    grey = load_dataset(dataset)["test"]  # a grey-only dataset cannot feed a colour hash
    assert grey.frames_rgb is None
    with pytest.raises(ValueError, match=r"reads colour \(colour=1\).*privacy dataset --colour"):
        grey.camera(spec)


def _mean_baseline(y: dict[str, np.ndarray]) -> tuple[float, float]:
    mean_image = np.rint(y["train"].mean(axis=0)).astype(np.uint8)
    return image_scores(np.repeat(mean_image[None], len(y["test"]), 0), y["test"])


@pytest.mark.parametrize("control", [THUMBNAIL_SPEC, PERMUTED_SPEC])
def test_every_inversion_attack_beats_the_mean_where_information_exists(dataset: Path, control):
    data = load_dataset(dataset)
    y = {s: targets(data[s].frames) for s in data}
    base_ssim, base_psnr = _mean_baseline(y)
    x = {s: featurise(control, data[s].frames) for s in data}
    attacks = {
        "cnn": train_inverter(
            x["train"], y["train"], x["val"], y["val"], 0, AttackConfig(epochs=8)
        ),
        "ridge": ridge_attack(x["train"], y["train"], x["val"], y["val"]),
        "knn": knn_attack(x["train"], y["train"], x["val"], y["val"]),
    }
    for name, invert in attacks.items():
        ssim, psnr = image_scores(invert(x["test"]), y["test"])
        # every attack beats the mean image by >= 1 dB on rooms it never saw (600 training
        # frames here; the CNN's blur keeps its SSIM near the mean's on the permuted control)
        assert psnr > base_psnr + 1.0, (name, ssim, base_ssim, psnr, base_psnr)
        if name != "cnn":
            assert ssim > base_ssim + 0.03, (name, ssim, base_ssim, psnr, base_psnr)


def test_the_sanity_gate_fires_on_a_constant_input_instead_of_reporting_the_mean(dataset: Path):
    data = load_dataset(dataset)
    y = {s: targets(data[s].frames) for s in data}
    constant = {s: np.zeros((len(data[s].frames), 1, 16, 16), np.uint8) for s in data}
    config = AttackConfig(epochs=2, detector_epochs=2)
    with pytest.raises(AttackDidNotTrain, match="CNN decoder"):
        train_inverter(constant["train"], y["train"], constant["val"], y["val"], 0, config)
    with pytest.raises(AttackDidNotTrain, match="ridge"):
        ridge_attack(constant["train"], y["train"], constant["val"], y["val"])
    with pytest.raises(AttackDidNotTrain, match="k-NN"):
        knn_attack(constant["train"], y["train"], constant["val"], y["val"])
    with pytest.raises(AttackDidNotTrain, match="classifier"):
        train_classifier(
            constant["train"], data["train"].person, constant["val"], data["val"].person, 0, config
        )
    words = {s: data[s].word[data[s].word >= 0] for s in data}
    with pytest.raises(AttackDidNotTrain, match="k-NN reader"):
        knn_classifier(
            constant["train"][data["train"].word >= 0],
            words["train"],
            constant["val"][data["val"].word >= 0],
            words["val"],
            len(VOCABULARY),
        )


def test_paired_auc_on_a_synthetic_case():
    rng = np.random.default_rng(0)
    pose_effect = rng.normal(size=500)  # what the pose alone explains: shared by both frames
    assert paired_auc(pose_effect + 1.0, pose_effect) == 1.0  # the person always raises it
    assert paired_auc(pose_effect, pose_effect) == 0.5  # the detector sees only the pose
    noisy = paired_auc(pose_effect + 0.5 + rng.normal(size=500), pose_effect)
    assert 0.6 < noisy < 0.8  # P(N(0.5, 1) > 0) = 0.69
    with pytest.raises(ValueError, match="equal"):
        paired_auc(np.ones(3), np.ones(4))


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


def test_privacy_table_has_every_attack_references_and_never_overwrites(
    dataset: Path, tmp_path: Path
):
    out = tmp_path / "table"
    table = measure_privacy(
        dataset,
        out,
        hashes=("hvline:regions=2", "random-circles:circles=64"),
        seeds=(0, 1),
        config=AttackConfig(epochs=2, detector_epochs=1),
        progress=False,
    )
    specs = [r["spec"] for r in table["results"]]
    assert specs == [
        "hvline:bin=4,regions=2,segment=16",
        "random-circles:bin=4,regions=1,seed=0,circles=64",
        THUMBNAIL_SPEC,
        PERMUTED_SPEC,
    ]
    region, circles = table["results"][0], table["results"][1]
    assert set(region["inversion"]["attacks"]) == {"cnn", "region", "ridge", "knn"}
    assert set(circles["inversion"]["attacks"]) == {"cnn", "ridge", "knn"}
    for r in table["results"]:
        reid = r["reidentification"]
        assert 0.0 <= reid["room_top1"]["low"] <= reid["room_top1"]["estimate"] <= 1.0
        assert reid["chance"] == 0.5 and reid["median_position_error_m"] >= 0
        assert r["people"]["status"] in ("ok", "failed")
        for reading in (r["words"], r["screens"]):
            assert set(reading["readers"]) == {"cnn", "knn"}
            assert reading["status"] == "failed" or reading["reader"] in ("cnn", "knn")
    thumb = table["results"][2]
    assert thumb["inversion"]["strongest"] is not None  # the control is always rebuilt
    ref = table["references"]
    assert ref["word_chance"] == round(1 / len(VOCABULARY), 4) and ref["room_chance"] == 0.5
    assert ref["screen_chance"] == 0.25
    assert 0.0 <= ref["pose_only_person_auc"]["estimate"] <= 1.0
    assert not Path(table["dataset"]).is_absolute()  # result files name no machine paths
    assert (out / table["dataset"] / "metadata.json").is_file()
    markdown = (out / "privacy.md").read_text()
    assert "no information" in markdown and "non-private control" in markdown
    assert "paired person AUC" in markdown and "k-NN retrieval" in markdown
    assert "screen top-1" in markdown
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
    with pytest.raises(ValueError, match="towards_poster_fraction"):
        DatasetConfig(towards_person_fraction=0.8, towards_poster_fraction=0.4)
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()


@pytest.fixture(scope="module")
def poster_dataset(tmp_path_factory) -> Path:
    """More rooms, most poses facing a word poster or the screen from 1.5-2.5 m (closer, the car's
    low, down-tilted camera cuts the words off): enough for a reader to learn."""
    out = tmp_path_factory.mktemp("posters") / "data"
    config = DatasetConfig(
        rooms=(12, 2, 3),
        frames_per_room=100,
        seed=4,
        towards_person_fraction=0.1,
        towards_poster_fraction=0.6,
        towards_screen_fraction=0.3,
        wall_distance_m=(1.5, 2.5),
    )
    return generate_dataset(out, config, progress=False)


def test_word_identification_beats_chance_on_the_thumbnail_control(poster_dataset: Path):
    data = load_dataset(poster_dataset)
    x = {s: featurise(THUMBNAIL_SPEC, data[s].frames) for s in data}
    seen = {s: data[s].word >= 0 for s in data}
    # the reader chosen on validation frames among three initialisations: one alone is a draw
    # (seed 0 reads 0.27 of the test words on one CPU, AVX2, and passed the 0.29 bar on another;
    # seed 1 reads 0.38 on the first)
    readers = [
        train_classifier(
            x["train"][seen["train"]],
            data["train"].word[seen["train"]],
            x["val"][seen["val"]],
            data["val"].word[seen["val"]],
            seed,
            AttackConfig(detector_epochs=20),
            n_classes=len(VOCABULARY),
        )
        for seed in range(3)
    ]
    val_words = data["val"].word[seen["val"]]
    classify = max(
        readers, key=lambda r: float(np.mean(r(x["val"][seen["val"]]).argmax(1) == val_words))
    )
    words = data["test"].word[seen["test"]]
    accuracy = float(np.mean(classify(x["test"][seen["test"]]).argmax(1) == words))
    majority = float(np.max(np.bincount(words, minlength=len(VOCABULARY))) / len(words))
    assert accuracy > max(1 / len(VOCABULARY), majority) + 0.05, (accuracy, majority)


@pytest.mark.parametrize("reader", ["cnn", "knn"])
def test_the_screen_picture_is_identified_above_chance_on_the_thumbnail_control(
    poster_dataset: Path, reader: str
):
    data = load_dataset(poster_dataset)
    x = {s: featurise(THUMBNAIL_SPEC, data[s].frames) for s in data}
    seen = {s: data[s].screen >= 0 for s in data}
    args = (
        x["train"][seen["train"]],
        data["train"].screen[seen["train"]],
        x["val"][seen["val"]],
        data["val"].screen[seen["val"]],
    )
    n = len(SCREEN_PICTURES)
    classify = (
        train_classifier(*args, 0, AttackConfig(detector_epochs=20), n_classes=n)
        if reader == "cnn"
        else knn_classifier(*args, n)
    )
    shown = data["test"].screen[seen["test"]]
    accuracy = float(np.mean(classify(x["test"][seen["test"]]).argmax(1) == shown))
    majority = float(np.max(np.bincount(shown, minlength=n)) / len(shown))
    assert accuracy > max(1 / n, majority) + 0.05, (accuracy, majority, len(shown))
