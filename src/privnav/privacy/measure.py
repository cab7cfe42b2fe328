"""The privacy table: for every hash, how well attacks trained on other rooms do on unseen rooms.

Every number is an attack that demonstrably trained: each attack must beat its own baseline on
its training set (:func:`privnav.privacy.attacks.gate`) or it is reported as FAILED, never as a
privacy result. Per hash:

* **inversion** — four attackers (a CNN decoder, a region-aware decoder for region hashes, ridge
  regression, k-NN retrieval of training frames); the attacker keeps the strongest on the
  validation rooms; PSNR and SSIM on the test rooms, each attack's own numbers beside.
* **re-identification and localisation** — half of each test room's frames form a gallery, the
  other half queries: top-1 room identification (chance 1 / rooms) and the position and heading
  error of the retrieved frame (k-NN in hash space; a leak, and the waypoint issue's capability).
* **people** — the paired test: the same pose with and without the person, scored by a detector
  trained on other rooms (paired AUC; pose cannot help), beside the ordinary AUC and a pose-only
  baseline that shows how much of the ordinary AUC the pose selection alone explains.
* **text and screens** — which word (of a fixed vocabulary) is on the poster in view, and which
  of four pictures the wall screen shows: top-1 accuracy against chance and the majority class.
  Two readers (a CNN classifier, a k-NN vote); the attacker keeps the better on validation rooms.

Two controls frame it: the 16×16 thumbnail and the same thumbnail with its pixels permuted
(non-private: every attack must succeed on them). Intervals are 95 % bootstrap intervals that
resample test rooms (there are only a few); CNN scores are averaged over the attack seeds first.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import json
import logging
import math
import multiprocessing
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from tqdm import tqdm

from privnav.hashes import THESIS_HASHES, HistogramHash, make_hash
from privnav.privacy.attacks import (
    PERMUTED_SPEC,
    THUMBNAIL_SPEC,
    AttackConfig,
    AttackDidNotTrain,
    _cosine_neighbours,
    featurise,
    flat_scaler,
    image_scores_per_frame,
    knn_attack,
    knn_classifier,
    paired_auc,
    pose_baseline_scores,
    ridge_attack,
    roc_auc,
    targets,
    train_classifier,
    train_inverter,
)
from privnav.privacy.dataset import VOCABULARY, load_dataset
from privnav.sim.textures import SCREEN_PICTURES
from privnav.stats import bootstrap_ci, bootstrap_statistic

logger = logging.getLogger(__name__)

DEFAULT_HASHES = (
    *(spec for spec in THESIS_HASHES.values() if make_hash(spec).is_private),
    "random-lines:lines=256",
    "random-circles:circles=256",
)
"""The thesis hashes (:data:`privnav.hashes.THESIS_HASHES`) and Taras et al.'s random lines and circles."""
CONTROLS = (THUMBNAIL_SPEC, PERMUTED_SPEC)

_WORKER: dict[str, Any] = {}


def _init_worker(data_dir: str) -> None:
    """Each worker process loads the dataset once and trains on one core."""
    import torch

    torch.set_num_threads(1)
    data = load_dataset(data_dir)
    _WORKER["data"] = data
    _WORKER["y"] = {split: targets(data[split].frames) for split in ("train", "val", "test")}


def _attack_in_worker(
    spec: str, seeds: tuple[int, ...], config: AttackConfig
) -> tuple[dict[str, Any], NDArray[np.uint8] | None]:
    return attack_input(spec, _WORKER["data"], _WORKER["y"], seeds, config)


def _interval(values: NDArray[np.float64], rooms: NDArray[Any]) -> dict[str, float]:
    return bootstrap_ci(values, rooms if len(set(rooms.tolist())) > 1 else None).to_json()


def _image_attacks(
    spec: str,
    x: dict[str, NDArray[np.uint8]],
    y: dict[str, NDArray[np.uint8]],
    rooms: NDArray[Any],
    seeds: tuple[int, ...],
    config: AttackConfig,
) -> tuple[dict[str, Any], NDArray[np.uint8] | None]:
    h = make_hash(spec) if spec not in CONTROLS else None
    regions = h.regions if isinstance(h, HistogramHash) else 1
    makers: dict[str, Callable[[int], Callable[[NDArray[np.uint8]], NDArray[np.uint8]]]] = {
        "cnn": lambda seed: train_inverter(
            x["train"], y["train"], x["val"], y["val"], seed, config
        ),
        "ridge": lambda seed: ridge_attack(
            x["train"], y["train"], x["val"], y["val"], config.gate_margin
        ),
        "knn": lambda seed: knn_attack(
            x["train"], y["train"], x["val"], y["val"], config.gate_margin
        ),
    }
    if regions > 1:
        makers["region"] = lambda seed: train_inverter(
            x["train"], y["train"], x["val"], y["val"], seed, config, regions=regions
        )
    attacks: dict[str, Any] = {}
    recon: dict[str, NDArray[np.uint8]] = {}
    for name, make in makers.items():
        runs = seeds if name in ("cnn", "region") else seeds[:1]  # ridge and k-NN are deterministic
        try:
            val_psnr, test_ssim, test_psnr = [], [], []
            for seed in runs:
                invert = make(seed)
                val_psnr.append(
                    float(np.mean(image_scores_per_frame(invert(x["val"]), y["val"])[1]))
                )
                rebuilt = invert(x["test"])
                ssim, psnr = image_scores_per_frame(rebuilt, y["test"])
                test_ssim.append(ssim)
                test_psnr.append(psnr)
                if seed == runs[0]:
                    recon[name] = rebuilt
        except AttackDidNotTrain as error:
            logger.warning("%s: %s", spec, error)
            attacks[name] = {"status": "failed", "reason": str(error)}
            continue
        psnr_frames, ssim_frames = np.mean(test_psnr, 0), np.mean(test_ssim, 0)
        attacks[name] = {
            "status": "ok",
            "val_psnr": round(float(np.mean(val_psnr)), 3),
            "psnr": _interval(psnr_frames, rooms),
            "ssim": _interval(ssim_frames, rooms),
            "psnr_seed_std": round(float(np.std([p.mean() for p in test_psnr])), 3),
        }
    trained = {k: v for k, v in attacks.items() if v["status"] == "ok"}
    best = max(trained, key=lambda k: trained[k]["val_psnr"]) if trained else None
    return {"attacks": attacks, "strongest": best}, (recon[best] if best else None)


def _reidentify(x: NDArray[np.uint8], x_train: NDArray[np.uint8], split: Any) -> dict[str, Any]:
    """Gallery: even frames of each test room; queries: odd frames. k-NN (cosine, z-scored)."""
    z = flat_scaler(x_train)(x)
    gallery = np.arange(len(z)) % 2 == 0
    g, q = np.flatnonzero(gallery), np.flatnonzero(~gallery)
    nearest = g[_cosine_neighbours(z[q], z[g], 1)[:, 0]]
    rooms = split.room
    correct = (rooms[nearest] == rooms[q]).astype(float)
    pose = split.pose
    position = np.linalg.norm(pose[nearest, :2] - pose[q, :2], axis=1)
    heading = np.degrees(np.abs(np.angle(np.exp(1j * (pose[nearest, 2] - pose[q, 2])))))
    return {
        "room_top1": _interval(correct, rooms[q]),
        "chance": round(1 / len(set(rooms.tolist())), 4),
        "median_position_error_m": round(float(np.median(position)), 3),
        "median_heading_error_deg": round(float(np.median(heading)), 1),
        "median_position_error_same_room_m": (
            round(float(np.median(position[correct == 1])), 3) if correct.any() else None
        ),
    }


def _seed_average(
    spec: str,
    seeds: tuple[int, ...],
    fit: Callable[[int], Callable[[NDArray[np.uint8]], NDArray[np.float64]]],
    inputs: list[NDArray[np.uint8]],
) -> list[NDArray[np.float64]] | str:
    """Each input's scores, averaged over one classifier per seed; the reason if one failed."""
    outputs: list[list[NDArray[np.float64]]] = [[] for _ in inputs]
    try:
        for seed in seeds:
            score = fit(seed)
            for out, x in zip(outputs, inputs, strict=True):
                out.append(score(x))
    except AttackDidNotTrain as error:
        logger.warning("%s: %s", spec, error)
        return str(error)
    return [np.mean(out, 0) for out in outputs]


def _people(
    spec: str,
    x: dict[str, NDArray[np.uint8]],
    data: dict[str, Any],
    seeds: tuple[int, ...],
    config: AttackConfig,
) -> dict[str, Any]:
    test = data["test"]
    scores = _seed_average(
        spec,
        seeds,
        lambda seed: train_classifier(
            x["train"], data["train"].person, x["val"], data["val"].person, seed, config
        ),
        [x["test"], featurise(spec, test.hidden)],
    )
    if isinstance(scores, str):
        return {"status": "failed", "reason": scores}
    s, sh = scores

    def paired(i: NDArray[np.int64]) -> float:
        pairs = i[test.person[i]]  # poses where the person is in view (resampled rooms repeat)
        if not len(pairs):
            raise ValueError("no pairs in this resample")
        return paired_auc(s[pairs], sh[pairs])

    rooms = test.room
    return {
        "status": "ok",
        "paired_auc": bootstrap_statistic(paired, rooms).to_json(),
        "auc": bootstrap_statistic(lambda i: roc_auc(s[i], test.person[i]), rooms).to_json(),
        "n_pairs": int(test.person.sum()),
    }


def _read(
    spec: str,
    x: dict[str, NDArray[np.uint8]],
    data: dict[str, Any],
    seeds: tuple[int, ...],
    config: AttackConfig,
    column: str,
    n_classes: int,
) -> dict[str, Any]:
    """Which class (word, picture) is in view: the better of a CNN and a k-NN reader on the
    validation rooms, scored on the test rooms' frames that show one."""
    labels = {s: getattr(data[s], column) for s in ("train", "val", "test")}
    masks = {s: labels[s] >= 0 for s in labels}
    xs = {s: x[s][masks[s]] for s in labels}
    ys = {s: labels[s][masks[s]] for s in labels}
    readers: dict[str, dict[str, Any]] = {}
    scores: dict[str, tuple[NDArray[np.float64], NDArray[np.float64]]] = {}
    cnn = _seed_average(
        spec,
        seeds,
        lambda seed: train_classifier(
            xs["train"], ys["train"], xs["val"], ys["val"], seed, config, n_classes=n_classes
        ),
        [xs["val"], xs["test"]],
    )
    if isinstance(cnn, str):
        readers["cnn"] = {"status": "failed", "reason": cnn}
    else:
        scores["cnn"] = (cnn[0], cnn[1])
    try:
        knn = knn_classifier(
            xs["train"], ys["train"], xs["val"], ys["val"], n_classes, config.gate_margin
        )
        scores["knn"] = (knn(xs["val"]), knn(xs["test"]))
    except AttackDidNotTrain as error:
        logger.warning("%s: %s", spec, error)
        readers["knn"] = {"status": "failed", "reason": str(error)}
    rooms = data["test"].room[masks["test"]]
    for name, (val, test) in scores.items():
        readers[name] = {
            "status": "ok",
            "val_top1": round(float(np.mean(val.argmax(1) == ys["val"])), 4),
            "top1": _interval((test.argmax(1) == ys["test"]).astype(float), rooms),
        }
    trained = [name for name in readers if readers[name]["status"] == "ok"]
    if not trained:
        return {
            "status": "failed",
            "reason": "; ".join(r["reason"] for r in readers.values()),
            "readers": readers,
        }
    best = max(trained, key=lambda name: readers[name]["val_top1"])
    return {"status": "ok", "reader": best, "top1": readers[best]["top1"], "readers": readers}


def attack_input(
    spec: str,
    data: dict[str, Any],
    y: dict[str, NDArray[np.uint8]],
    seeds: tuple[int, ...],
    config: AttackConfig,
) -> tuple[dict[str, Any], NDArray[np.uint8] | None]:
    """Every attack on one input (a hash spec or a control); returns its results and the
    strongest inversion's test reconstructions."""
    start = time.time()
    x = {split: featurise(spec, data[split].frames) for split in ("train", "val", "test")}
    images, recon = _image_attacks(spec, x, y, data["test"].room, seeds, config)
    result: dict[str, Any] = {
        "spec": spec,
        "role": "control" if spec in CONTROLS else "hash",
        "inversion": images,
        "reidentification": _reidentify(x["test"], x["train"], data["test"]),
        "people": _people(spec, x, data, seeds, config),
        "words": _read(spec, x, data, seeds, config, "word", len(VOCABULARY)),
        "screens": _read(spec, x, data, seeds, config, "screen", len(SCREEN_PICTURES)),
    }
    result["wall_time_s"] = round(time.time() - start, 1)
    logger.info("%s done in %.0f s", spec, result["wall_time_s"])
    return result, recon


def _references(data: dict[str, Any], y: dict[str, NDArray[np.uint8]]) -> dict[str, Any]:
    test = data["test"]
    mean_image = np.rint(y["train"].astype(np.float64).mean(axis=0)).astype(np.uint8)
    ssim, psnr = image_scores_per_frame(np.repeat(mean_image[None], len(y["test"]), 0), y["test"])
    pose = {
        split: np.c_[
            np.sin(data[split].heading_error),
            np.cos(data[split].heading_error),
            data[split].on_track,
        ]
        for split in ("train", "test")
    }
    pose_scores = pose_baseline_scores(pose["train"], data["train"].person, pose["test"])

    def majority(column: str, n_classes: int) -> float:
        train = getattr(data["train"], column)
        most = int(np.bincount(train[train >= 0], minlength=n_classes).argmax())
        shown = getattr(test, column)
        return round(float(np.mean(shown[shown >= 0] == most)), 4)

    return {
        "mean_image": {"psnr": _interval(psnr, test.room), "ssim": _interval(ssim, test.room)},
        "pose_only_person_auc": bootstrap_statistic(
            lambda i: roc_auc(pose_scores[i], test.person[i]), test.room
        ).to_json(),
        "word_chance": round(1 / len(VOCABULARY), 4),
        "word_majority": majority("word", len(VOCABULARY)),
        "screen_chance": round(1 / len(SCREEN_PICTURES), 4),
        "screen_majority": majority("screen", len(SCREEN_PICTURES)),
        "room_chance": round(1 / len(set(test.room.tolist())), 4),
        "mean_image_array": mean_image,
    }


def measure_privacy(
    data_dir: str | Path,
    out: str | Path,
    hashes: tuple[str, ...] = DEFAULT_HASHES,
    seeds: tuple[int, ...] = (0, 1, 2),
    config: AttackConfig | None = None,
    workers: int = 0,
    progress: bool = True,
) -> dict[str, Any]:
    """Attack every hash and the controls; writes ``privacy.json``, ``privacy.md`` and the
    reconstruction figure into ``out`` (which must not hold a privacy table yet).

    Each input's attacks train in a worker process on one core (``workers``: 0 = one per core).

    Raises:
        ValueError: an unknown hash spec (before any work), or the raw image given as a hash.
        FileExistsError: ``out`` already holds ``privacy.json``.
        FileNotFoundError: ``data_dir`` holds no dataset.
    """
    specs = [make_hash(s).spec for s in hashes]  # fails early on a bad spec
    if any(not make_hash(s).is_private for s in specs):
        raise ValueError(
            "measure_privacy: 'none' is the raw image, not a hash; the thumbnail controls are always included"
        )
    if not seeds:
        raise ValueError("measure_privacy: seeds must not be empty")
    out = Path(out)
    if (out / "privacy.json").exists():
        raise FileExistsError(f"{out} already holds privacy.json; choose another --out")
    config = config or AttackConfig()
    data = load_dataset(data_dir)
    start = time.time()
    y = {split: targets(data[split].frames) for split in ("train", "val", "test")}
    references = _references(data, y)
    mean_image = references.pop("mean_image_array")
    inputs = [*specs, *CONTROLS]
    n_workers = max(1, min(workers or os.cpu_count() or 1, len(inputs)))
    context = multiprocessing.get_context("forkserver")
    with concurrent.futures.ProcessPoolExecutor(
        n_workers, mp_context=context, initializer=_init_worker, initargs=(str(data_dir),)
    ) as pool:
        futures = [pool.submit(_attack_in_worker, spec, tuple(seeds), config) for spec in inputs]
        outcomes = [
            f.result() for f in tqdm(futures, desc="attacking", unit="input", disable=not progress)
        ]
    results = [result for result, _ in outcomes]
    reconstructions = {r["spec"]: recon for r, recon in outcomes if recon is not None}
    _rank(results)
    table = {
        # relative to the table's folder: result files name no machine's absolute paths
        "dataset": os.path.relpath(Path(data_dir).resolve(), out.resolve()),
        "test_rooms": sorted({int(r) for r in data["test"].room}),
        "n_train": len(y["train"]),
        "n_test": len(y["test"]),
        "person_rate_test": round(float(np.mean(data["test"].person)), 3),
        "word_rate_test": round(float(np.mean(data["test"].word >= 0)), 3),
        "screen_rate_test": round(float(np.mean(data["test"].screen >= 0)), 3),
        "vocabulary": list(VOCABULARY),
        "screen_pictures": list(SCREEN_PICTURES),
        "target_shape": list(y["test"].shape[1:]),
        "seeds": list(seeds),
        "attack": dataclasses.asdict(config),
        "references": references,
        "results": results,
        "failed_attacks": [
            f"{r['spec']}: {name}"
            for r in results
            for name, a in r["inversion"]["attacks"].items()
            if a["status"] == "failed"
        ],
        "wall_time_s": round(time.time() - start, 1),
    }
    out.mkdir(parents=True, exist_ok=True)
    (out / "privacy.json").write_text(json.dumps(table, indent=2) + "\n")
    (out / "privacy.md").write_text(privacy_markdown(table))
    reconstruction_figure(y["test"], mean_image, reconstructions).savefig(
        out / "reconstructions.png", dpi=110
    )
    return table


def strongest(result: dict[str, Any]) -> dict[str, Any] | None:
    """The strongest inversion attack's numbers (chosen on validation rooms), or None."""
    name = result["inversion"]["strongest"]
    return None if name is None else {"name": name, **result["inversion"]["attacks"][name]}


def _rank(results: list[dict[str, Any]]) -> None:
    """Rank hashes from most to least leaking by the strongest attack's PSNR; a hash whose
    interval overlaps the one ranked above it shares its rank (ties ranked as ties)."""
    hashes = [r for r in results if r["role"] == "hash"]
    scored = sorted(
        hashes,
        key=lambda r: -(strongest(r) or {"psnr": {"estimate": -math.inf}})["psnr"]["estimate"],
    )
    rank, previous = 0, None
    for i, r in enumerate(scored):
        best = strongest(r)
        if best is None:
            r["rank"] = None
            continue
        if previous is None or best["psnr"]["high"] < previous["psnr"]["low"]:
            rank = i + 1
        r["rank"] = rank
        previous = best


def _metres(value: float | None) -> str:
    return "–" if value is None else f"{value:.2f}"


def _ci(interval: dict[str, float] | None, digits: int = 2) -> str:
    if not interval:
        return "–"
    return f"{interval['estimate']:.{digits}f} [{interval['low']:.{digits}f}, {interval['high']:.{digits}f}]"


def _reader_cell(result: dict[str, Any]) -> str:
    if result["status"] != "ok":
        return "FAILED"
    return f"{_ci(result['top1'])} ({result['reader']})"


def privacy_markdown(table: dict[str, Any]) -> str:
    """The table as Markdown: PSNR and identification accuracies first, 95 % intervals over rooms."""
    ref = table["references"]
    results = table["results"]
    lines = [
        "# Privacy: what attackers trained on other rooms recover from each hash",
        "",
        f"Attacks trained on {table['n_train']} frames of other rooms, scored on {table['n_test']} frames "
        f"of {len(table['test_rooms'])} unseen rooms; inversion scored at {table['target_shape'][0]}x"
        f"{table['target_shape'][1]} pixels. CNN attacks averaged over seeds {table['seeds']}; "
        "[95 % bootstrap interval over test rooms]. Person in view in "
        f"{table['person_rate_test']:.0%} of test frames, a word poster in {table['word_rate_test']:.0%}, "
        f"the screen in {table.get('screen_rate_test', 0):.0%}. Word and screen readers: the better "
        "of a CNN and a k-NN vote on validation rooms. "
        f"Wall time {table['wall_time_s'] / 60:.1f} min.",
        "",
        "| rank | input | inversion PSNR dB ↓ (strongest attack) | SSIM ↓ | room re-id top-1 ↓ | "
        "position error, room right (m) ↑ | paired person AUC ↓ | person AUC ↓ | word top-1 ↓ | "
        "screen top-1 ↓ |",
        "|---:|---|---|---|---|---:|---|---|---|---|",
        f"| | no information (training mean image; chance) | {_ci(ref['mean_image']['psnr'])} | "
        f"{_ci(ref['mean_image']['ssim'], 3)} | {ref['room_chance']:.2f} | | 0.50 | "
        f"pose only: {_ci(ref['pose_only_person_auc'])} | {ref['word_chance']:.2f} "
        f"(majority {ref['word_majority']:.2f}) | {ref['screen_chance']:.2f} "
        f"(majority {ref['screen_majority']:.2f}) |",
    ]
    order = sorted(results, key=lambda r: (r["role"] == "control", r.get("rank") or 99))
    for r in order:
        best = strongest(r)
        label = f"`{r['spec']}`" + (" (non-private control)" if r["role"] == "control" else "")
        people, words, reid = r["people"], r["words"], r["reidentification"]
        lines.append(
            f"| {r.get('rank') or ''} | {label} | "
            + (f"{_ci(best['psnr'])} ({best['name']})" if best else "**no attack trained**")
            + f" | {_ci(best['ssim'], 3) if best else '–'} | {_ci(reid['room_top1'])} | "
            f"{_metres(reid['median_position_error_same_room_m'])} | "
            + (_ci(people.get("paired_auc")) if people["status"] == "ok" else "FAILED")
            + " | "
            + (_ci(people.get("auc")) if people["status"] == "ok" else "FAILED")
            + " | "
            + _reader_cell(words)
            + " | "
            + _reader_cell(r["screens"])
            + " |"
        )
    lines += [
        "",
        "## Each inversion attack (test PSNR dB; FAILED = did not beat the mean image on its own "
        "training set, so it measures nothing)",
        "",
        "| input | CNN decoder | region decoder | ridge | k-NN retrieval |",
        "|---|---|---|---|---|",
    ]
    for r in order:
        cells = []
        for name in ("cnn", "region", "ridge", "knn"):
            a = r["inversion"]["attacks"].get(name)
            cells.append(
                "–" if a is None else "FAILED" if a["status"] == "failed" else _ci(a["psnr"])
            )
        lines.append(f"| `{r['spec']}` | " + " | ".join(cells) + " |")
    if table["failed_attacks"]:
        lines += ["", f"Failed attacks: {', '.join(table['failed_attacks'])}."]
    return "\n".join(lines) + "\n"


def reconstruction_figure(
    originals: NDArray[np.uint8],
    mean_image: NDArray[np.uint8],
    reconstructions: dict[str, NDArray[np.uint8]],
    n: int = 6,
) -> Any:
    """Originals (top row) above each attack's reconstructions, for ``n`` test frames."""
    from matplotlib.figure import Figure

    picks = np.linspace(0, len(originals) - 1, n).astype(int)
    rows = [
        ("original (32x40)", originals[picks]),
        ("mean image", np.repeat(mean_image[None], n, 0)),
    ]
    rows += [(spec, recon[picks]) for spec, recon in reconstructions.items()]
    fig = Figure(figsize=(1.6 * n + 2.5, 1.35 * len(rows)), layout="constrained")
    axes = fig.subplots(len(rows), n, squeeze=False)
    for r, (label, images) in enumerate(rows):
        for c in range(n):
            ax = axes[r][c]
            ax.imshow(images[c], cmap="gray", vmin=0, vmax=255)
            ax.set_xticks([])
            ax.set_yticks([])
            if c == 0:
                ax.set_ylabel(label, fontsize=6, rotation=0, ha="right", va="center")
    fig.suptitle("unseen-room test frames and what each attack rebuilds", fontsize=9)
    return fig
