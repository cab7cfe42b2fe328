"""How much of *where the lane is* a hash keeps: CNN probes on road-network frames.

    python tools/lane_probe.py [--hash SPEC ...] [--train-rooms 32] [--val-rooms 16]
        [--val-skip 48] [--frames 250] [--epochs 20] [--privacy DATASET]
        [--out docs/results/lane-probe]

A cheap proxy for a hash's driving utility, with no policy trained: the route expert drives
each room's road network with a slow random weave on its steering (so the car is off the lane's
centre and askew, as a learner is), junction starts half the time. Each frame is hashed by every
``--hash`` (the frames are rendered with the env's debug view and never leave this process), and
the policies' own CNN (``features: cifar``) with a linear head learns to read from the hash
alone:

- ``cte``: the signed distance of the car from the lane's centre (m), every frame;
- ``heading``: its heading error to the lane (rad), every frame;
- ``cte@j`` and ``heading@j``: the same on the approach, frames within 2 m before a junction;
- ``to_j``: on the approach, the distance to the junction (m).

Trained on 3/4 of the training rooms, its epoch chosen on the other 1/4 of them, scored (R^2,
1: all of it, 0: no better than the mean) on ``--val-rooms`` validation rooms from
``--val-skip`` on, with a 95 % bootstrap interval over those rooms. Test rooms are never used.
The raw frame is the reference a probe should rank first. (A kernel ridge probe on the hashes'
counts was tried first and failed that check: on raw frames its R^2 for ``cte`` was -0.02, as
the rooms' colours change.) ``--privacy``: the design search's fast attacks on each hash too.
Writes ``probe.json`` and ``probe.md`` to ``--out`` (resumes: finished hashes are kept).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

COLOUR = "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40,colour=1"
DEFAULT_HASHES = (
    COLOUR,
    "none:height=64,width=64,colour=1",
    "none:height=16,width=16,colour=1",
    "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40",
)
TARGETS = ("cte", "heading", "cte@j", "heading@j", "to_j")
APPROACH_TARGETS = ("cte@j", "heading@j", "to_j")  # the choice's score: their mean R^2
APPROACH_M = 2.0
WEAVE = (0.9, 0.3)  # the steering weave: AR(1) coefficient, innovation


def drive(split: str, n_rooms: int, skip: int, frames: int, seed: int) -> dict[str, np.ndarray]:
    """Camera frames and lane labels along the weaving expert's drives in ``n_rooms`` rooms."""
    import gymnasium as gym

    import privnav.envs  # noqa: F401
    from privnav.sim.rooms import room_ids
    from privnav.training.expert import expert as _expert
    from privnav.training.train_config import TrainConfig

    rng = np.random.default_rng(seed)
    config = TrainConfig(task="network", hash=COLOUR)
    ids = room_ids(split, n_rooms, skip)
    env = gym.make(
        "privnav/RandomNetworks-v0",
        hash=None,
        rooms=split,
        n_rooms=skip + n_rooms,
        cache_size=2,
        junction_starts=0.5,
        debug_view=True,
    )
    out: dict[str, list[Any]] = {k: [] for k in ("frame", "room", "cte", "heading", "to_j")}
    room = env.unwrapped
    for room_id in ids:
        _, info = env.reset(seed=int(rng.integers(2**31)), options={"room": room_id})
        expert, weave = _expert(env, config), 0.0
        for _ in range(frames):
            edge = room.network.edges[info["edge"]]
            heading = edge.pose_at(info["edge_s"])[2]
            ahead = edge.length_m - info["edge_s"] if len(edge.successors) > 1 else math.inf
            out["frame"].append(room.sim.render_camera())
            out["room"].append(room_id)
            out["cte"].append(info["cte"])
            out["heading"].append(math.remainder(info["yaw"] - heading, 2 * math.pi))
            out["to_j"].append(ahead)
            weave = WEAVE[0] * weave + WEAVE[1] * rng.standard_normal()
            action = expert.act(info["pos"], info["yaw"])
            action[0] = np.clip(action[0] + weave, -1.0, 1.0)
            _, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                _, info = env.reset(options={"room": room_id})
                expert, weave = _expert(env, config), 0.0
    env.close()
    return {k: np.asarray(v) for k, v in out.items()}


def features(spec: str, frames: np.ndarray) -> np.ndarray:
    """``spec``'s observation of each frame, ``(N, C, H, W)`` uint8, as a policy sees it."""
    from privnav.hashes import make_hash

    hash = make_hash(spec)
    return np.concatenate(
        [
            hash.encode_batch(hash.camera_batch(frames[start : start + 256]))
            for start in range(0, len(frames), 256)
        ]
    )


def _r2(y: np.ndarray, pred: np.ndarray) -> float:
    return float(1.0 - np.sum((y - pred) ** 2) / max(np.sum((y - y.mean()) ** 2), 1e-12))


def _targets(labels: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The probe's outputs (cte, heading, distance to the junction) and which of them count:
    the distance only on the approach."""
    approach = labels["to_j"] <= APPROACH_M
    y = np.stack([labels["cte"], labels["heading"], np.where(approach, labels["to_j"], 0.0)], 1)
    mask = np.stack([np.ones_like(approach), np.ones_like(approach), approach], 1)
    return y.astype(np.float32), mask.astype(np.float32)


def probe(
    x: np.ndarray,
    labels: dict[str, np.ndarray],
    fit: np.ndarray,
    hold: np.ndarray,
    val: np.ndarray,
    seed: int,
    epochs: int,
) -> dict[str, Any]:
    """The policies' CNN (:class:`~privnav.training.extractors.CifarCNN`) and a linear head, trained on
    rows ``fit`` to predict the lane's targets, the epoch best on ``hold`` kept; R^2 on ``val``
    with a 95 % bootstrap interval over the validation rooms."""
    import torch
    from gymnasium import spaces

    from privnav.training.extractors import CifarCNN

    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    y, mask = _targets(labels)
    scale = y[fit].std(axis=0, where=mask[fit].astype(bool)) + 1e-6
    y_t, m_t = torch.as_tensor(y / scale), torch.as_tensor(mask)
    net = torch.nn.Sequential(
        CifarCNN(spaces.Box(0, 255, x.shape[1:], np.uint8)), torch.nn.Linear(84, 3)
    )
    optimiser = torch.optim.Adam(net.parameters(), lr=1e-3)

    def predict(rows: np.ndarray) -> np.ndarray:
        with torch.no_grad():
            return np.concatenate(
                [
                    net(torch.as_tensor(x[rows[i : i + 512]], dtype=torch.float32) / 255).numpy()
                    for i in range(0, len(rows), 512)
                ]
            )

    def loss_on(rows: np.ndarray) -> float:
        err = (predict(rows) - y_t[rows].numpy()) ** 2 * mask[rows]
        return float(err.sum() / mask[rows].sum())

    best, best_state, history = math.inf, None, []
    for _ in range(epochs):
        net.train()
        for batch in np.array_split(rng.permutation(fit), max(1, len(fit) // 64)):
            obs = torch.as_tensor(x[batch], dtype=torch.float32) / 255
            err = (net(obs) - y_t[batch]) ** 2 * m_t[batch]
            optimiser.zero_grad()
            (err.sum() / m_t[batch].sum()).backward()
            optimiser.step()
        net.eval()
        history.append(round(loss_on(hold), 4))
        if history[-1] < best:
            best = history[-1]
            best_state = {k: v.clone() for k, v in net.state_dict().items()}
    net.load_state_dict(best_state)
    pred = predict(val) * scale
    approach = labels["to_j"][val] <= APPROACH_M
    rooms = labels["room"][val]
    out: dict[str, Any] = {"hold_loss": history, "epoch": int(np.argmin(history)) + 1}
    columns = {"cte": 0, "heading": 1, "to_j": 2}
    for target in TARGETS:
        keep = approach if (target.endswith("@j") or target == "to_j") else np.ones_like(approach)
        column = columns[target.split("@")[0]]
        truth, guess, where = y[val][keep, column], pred[keep, column], rooms[keep]
        unique = np.unique(where)
        rows_of = {r: np.flatnonzero(where == r) for r in unique}
        boot = []
        for _ in range(1000):
            idx = np.concatenate([rows_of[r] for r in rng.choice(unique, len(unique))])
            boot.append(_r2(truth[idx], guess[idx]))
        lo, hi = np.percentile(boot, [2.5, 97.5])
        out[target] = {
            "r2": round(_r2(truth, guess), 3),
            "ci": [round(float(lo), 3), round(float(hi), 3)],
            "n": int(keep.sum()),
        }
    return out


def markdown(result: dict[str, Any]) -> str:
    lines = [
        "# Lane probes: how much of where the lane is each hash keeps",
        "",
        result["about"],
        "",
        *([result["privacy_about"], ""] if "privacy_about" in result else []),
        "| hash | channels | "
        + " | ".join(f"{t} R^2" for t in TARGETS)
        + " | approach mean | room re-id | inversion dB | person AUC |",
        "|---|---:|" + "---|" * len(TARGETS) + "---:|---:|---:|---:|",
    ]
    for spec, row in result["hashes"].items():
        cells = [
            f"{row[t]['r2']:.2f} [{row[t]['ci'][0]:.2f}, {row[t]['ci'][1]:.2f}]" for t in TARGETS
        ]
        cells.append(f"{np.mean([row[t]['r2'] for t in APPROACH_TARGETS]):.3f}")
        privacy = row.get("privacy")
        cells += (
            [
                f"{privacy['room_reid']:.2f} ({privacy['room_reid_chance']:.2f})",
                f"{privacy['inversion_db']:.2f}",
                f"{privacy['person_auc']:.2f}",
            ]
            if privacy
            else ["-"] * 3
        )
        lines.append(f"| `{spec}` | {row['channels']} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hash", action="append", default=None, help="repeatable")
    parser.add_argument("--train-rooms", type=int, default=32)
    parser.add_argument("--val-rooms", type=int, default=16)
    parser.add_argument("--val-skip", type=int, default=48)
    parser.add_argument("--frames", type=int, default=250, help="frames per room")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--epochs", type=int, default=20, help="the probe's most epochs")
    parser.add_argument("--out", default="docs/results/lane-probe")
    parser.add_argument(
        "--privacy",
        default=None,
        help="a privacy dataset (privnav privacy dataset --colour): also the design search's fast "
        "attacks on each hash, on its validation rooms",
    )
    parser.add_argument("--detector-epochs", type=int, default=3)
    args = parser.parse_args()
    for name in ("train_rooms", "val_rooms", "frames"):
        if getattr(args, name) < 2:
            parser.error(f"--{name.replace('_', '-')} must be >= 2; got {getattr(args, name)}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "probe.json"
    result = json.loads(path.read_text()) if path.is_file() else {"hashes": {}}
    wanted = list(args.hash or DEFAULT_HASHES)
    specs = [s for s in wanted if s not in result["hashes"]]
    if specs:
        _probe_all(args, specs, result, path)
    if args.privacy:
        _attack_all(args, wanted, result, path)
    (out / "probe.md").write_text(markdown(result))
    print(markdown(result))


def _attack_all(
    args: argparse.Namespace, specs: list[str], result: dict[str, Any], path: Path
) -> None:
    """The fast attacks (:func:`privnav.design.scoring.privacy_scores`) on each hash without."""
    from privnav.design.scoring import privacy_scores
    from privnav.privacy.split import load_dataset

    data = load_dataset(args.privacy)
    for spec in specs:
        if "privacy" in result["hashes"][spec]:
            continue
        t0 = time.time()
        scores = privacy_scores(spec, data, args.detector_epochs, args.seed)
        result["hashes"][spec]["privacy"] = scores
        path.write_text(json.dumps(result, indent=1) + "\n")
        print(f"{spec}: {scores} ({time.time() - t0:.0f} s)", flush=True)
    result["privacy_about"] = (
        f"Privacy: the design search's fast attacks, trained on the training rooms of "
        f"`{args.privacy}` and scored on its validation rooms: room re-identification top-1 "
        "(chance in brackets), ridge inversion in dB over the mean image, paired person AUC "
        f"(0.5: the person is invisible; detector {args.detector_epochs} epochs)."
    )
    path.write_text(json.dumps(result, indent=1) + "\n")


def _probe_all(
    args: argparse.Namespace, specs: list[str], result: dict[str, Any], path: Path
) -> None:
    start = time.time()
    train = drive("train", args.train_rooms, 0, args.frames, args.seed)
    val = drive("val", args.val_rooms, args.val_skip, args.frames, args.seed + 1)
    labels = {k: np.concatenate([train[k], val[k]]) for k in train if k != "frame"}
    frames = np.concatenate([train["frame"], val["frame"]])
    n_train = len(train["room"])
    held = np.isin(train["room"], np.unique(train["room"])[3 * args.train_rooms // 4 :])
    fit, hold = np.flatnonzero(~held), np.flatnonzero(held)
    val_rows = np.arange(n_train, len(frames))
    print(f"drove {len(frames)} frames in {time.time() - start:.0f} s", flush=True)
    result["about"] = (
        f"The policies' CNN (cifar) and a linear head; trained on {len(fit)} frames of "
        f"{args.train_rooms * 3 // 4} training rooms, its epoch (of {args.epochs}) chosen on "
        f"{len(hold)} frames of {args.train_rooms - args.train_rooms * 3 // 4} others, scored "
        f"on {len(val_rows)} frames "
        f"of validation rooms {args.val_skip}-{args.val_skip + args.val_rooms - 1} (R^2, 95 % "
        f"bootstrap over rooms). `@j`: frames within {APPROACH_M} m before a junction; `to_j`: "
        "the distance to it there. The expert drives the routes with a random weave on its "
        f"steering (AR(1) {WEAVE[0]}, {WEAVE[1]}), junction starts half the time; "
        f"{args.frames} frames a room, seed {args.seed}."
    )
    for spec in specs:
        t0 = time.time()
        x = features(spec, frames)
        row = probe(x, labels, fit, hold, val_rows, args.seed, args.epochs)
        result["hashes"][spec] = {"channels": int(x.shape[1]), **row}
        path.write_text(json.dumps(result, indent=1) + "\n")
        summary = ", ".join(f"{t} {row[t]['r2']:.2f}" for t in TARGETS)
        print(f"{spec}: {summary} ({time.time() - t0:.0f} s)", flush=True)


if __name__ == "__main__":
    main()
