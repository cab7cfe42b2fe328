"""Training throughput (env steps/s, end to end) for raw and hashed observations.

    python benchmarks/train.py [--steps 6144]

Each case trains PPO (thesis settings: 2048-step rollouts, batch 64, 10 epochs, NatureCNN) or
DAgger (2048-step rounds, 10 epochs of batch 256) into a temporary folder through
``privnav.training.train.train`` and reports env steps/s including the env, the rollout or the expert's
labels, and the update. The
``x2 concurrent`` rows run two such trainings at once (as ``privnav experiment`` does on 2 cores)
and report their summed throughput. Also splits one run's time into rollout and update.

One part alone: ``--phases [recipe|thesis]`` (one training phase by phase, no profiler),
``--recipe-ratio`` (its DAgger rate over its bare env's), ``--profile recipe|thesis|sac``
(cProfile shares), ``--layout`` (NatureCNN's update in both memory layouts).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

FAST_PPO = {"batch_size": 256, "n_epochs": 4}
"""A cheaper PPO update: 32 minibatch steps per 2048-step rollout instead of the thesis's 320."""
DAGGER = {"steps_per_round": 2048, "epochs": 10, "batch_size": 256}

CASES = [
    # (label, TrainConfig fields, concurrent runs)
    ("hline PPO, 2 dummy envs, 1 thread", {"hash": "hline"}, 1),
    ("hline PPO, 2 dummy envs, 2 threads", {"hash": "hline", "torch_threads": 2}, 1),
    (
        "hline PPO, 2 subproc envs, 2 threads",
        {"hash": "hline", "vec_env": "subproc", "torch_threads": 2},
        1,
    ),
    ("hline PPO, 2 dummy envs, 1 thread, x2 concurrent", {"hash": "hline"}, 2),
    ("hline PPO batch 256 x 4 epochs, x2 concurrent", {"hash": "hline", "ppo": FAST_PPO}, 2),
    ("hvline:regions=4 PPO, x2 concurrent", {"hash": "hvline:regions=4"}, 2),
    ("raw 64x64 PPO, x2 concurrent", {"hash": "none:height=64,width=64"}, 2),
    ("raw 120x160 PPO, 2 threads", {"hash": "none", "torch_threads": 2}, 1),
    (
        "hline DAgger, 2 dummy envs, 1 thread",
        {"hash": "hline", "algo": "dagger", "dagger": DAGGER},
        1,
    ),
    (
        "hline DAgger, x2 concurrent",
        {"hash": "hline", "algo": "dagger", "dagger": DAGGER},
        2,
    ),
    (
        "hvline:regions=4 DAgger, x2 concurrent",
        {"hash": "hvline:regions=4", "algo": "dagger", "dagger": DAGGER},
        2,
    ),
    (
        "raw 64x64 DAgger, x2 concurrent",
        {"hash": "none:height=64,width=64", "algo": "dagger", "dagger": DAGGER},
        2,
    ),
]
"""Every case: 2 envs stepped in this process (dummy), 1 torch thread, thesis PPO settings,
unless the label says otherwise."""

ONE_RUN = """
import json, sys, time
from privnav.config import from_mapping
from privnav.training.train import TrainConfig, train
fields = {{"n_envs": 2, "vec_env": "dummy", "torch_threads": 1, "checkpoint_every": 10**9}}
fields.update(json.loads(sys.argv[2]))
fields["total_steps"] = {steps}
start = time.time()
train(from_mapping(TrainConfig, fields), sys.argv[1])
print(json.dumps({{"wall": time.time() - start}}))
"""


def run_case(fields: dict[str, object], concurrent: int, steps: int) -> float:
    code = ONE_RUN.format(steps=steps)
    with tempfile.TemporaryDirectory() as tmp:
        start = time.time()
        procs = [
            subprocess.Popen(
                [sys.executable, "-c", code, str(Path(tmp) / f"run{i}"), json.dumps(fields)],
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                text=True,
            )
            for i in range(concurrent)
        ]
        for proc in procs:
            out, _ = proc.communicate()
            if proc.returncode:
                raise RuntimeError(f"training failed for {fields}")
            json.loads(out.strip().splitlines()[-1])
        return concurrent * steps / (time.time() - start)


def split_update_time(steps: int) -> None:
    """Where one run's time goes: rollout (env + policy forward) vs PPO update."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    from privnav.envs import RoomLoopConfig
    from privnav.training.run_env import make_room_env

    torch.set_num_threads(1)
    venv = DummyVecEnv([lambda: make_room_env("hline", RoomLoopConfig())] * 2)
    model = PPO("CnnPolicy", venv, n_steps=1024, batch_size=64, device="cpu", verbose=0)
    times = {"rollout": 0.0, "update": 0.0}
    original_train = model.train

    def timed_train() -> None:
        start = time.time()
        original_train()
        times["update"] += time.time() - start

    model.train = timed_train  # type: ignore[method-assign]
    start = time.time()
    model.learn(steps)
    total = time.time() - start
    times["rollout"] = total - times["update"]
    print(
        f"\none hline run, 2 dummy envs, 1 thread, {steps} steps: {steps / total:.0f} steps/s; "
        f"rollout {times['rollout'] / total:.0%}, PPO update {times['update'] / total:.0%} of {total:.1f} s"
    )
    venv.close()


PROFILES = {
    "recipe": "configs/navigate.yaml",
    "thesis": None,  # configs/thesis.yaml's train section, on hline
    "sac": None,  # configs/sac.yaml's train section, on hline
}
"""What ``--profile`` trains: the navigation recipe (DAgger, colour grid hash, road networks),
the thesis PPO run, or SAC."""

PHASES = [
    # (label, the functions whose cumulative time it is; nested phases are listed after
    # the phase that holds them and say so)
    ("env step (physics, reward, info)", ["privnav/envs/room_loop.py:step"]),
    ("render (in steps and resets)", ["privnav/sim/world.py:render_camera"]),
    ("hash (in steps and resets)", ["privnav/hashes/base.py:encode"]),
    (
        "env reset (a new room: scene, model, renderer)",
        ["privnav/envs/room_loop.py:reset", "privnav/envs/road_network.py:reset"],
    ),
    (
        "policy inference while collecting",
        [
            "privnav/training/dagger.py:_student_actions",
            "stable_baselines3/common/policies.py:predict",
            "stable_baselines3/common/policies.py:forward",
        ],
    ),
    ("expert labels", ["privnav/training/dagger.py:labels"]),
    ("counterfactual labels and rows", ["privnav/training/dagger_data.py:add_alternatives"]),
    ("dataset append (with mirrors)", ["privnav/training/dagger_data.py:add_rows"]),
    ("  of which mirror", ["privnav/training/dagger_data.py:obs"]),
    (
        "update",
        [
            "privnav/training/dagger.py:_update",
            "stable_baselines3/ppo/ppo.py:train",
            "stable_baselines3/sac/sac.py:train",
        ],
    ),
    (
        "  of which densify and tensor",
        ["privnav/training/dagger_data.py:rows", "privnav/training/dagger.py:_tensor"],
    ),
    ("  of which backward", ["torch/_tensor.py:backward"]),
    (
        "round save and checkpoints",
        ["privnav/training/runs.py:save_model", "numpy/lib/_npyio_impl.py:savez"],
    ),
    ("validation", ["privnav/training/validation.py:__call__"]),
]


def _profile_fields(kind: str) -> dict[str, object]:
    """The TrainConfig fields a ``--profile`` or ``--phases`` kind trains."""
    if kind == "recipe":
        return {"__config__": PROFILES["recipe"]}
    if kind == "thesis":
        return {
            "hash": "hline",
            "n_envs": 1,
            "vec_env": "dummy",
            "torch_threads": 1,
            "features": "nature",
            "ppo": {
                "action": "symmetric",
                "log_std_init": -1.0,
                "learning_rate": 1.0e-4,
                "target_kl": 0.05,
                "normalize_reward": True,
            },
            "env": {"max_cte_m": 0.15},
        }
    return {
        "hash": "hline",
        "algo": "sac",
        "n_envs": 1,
        "vec_env": "dummy",
        "torch_threads": 1,
        "features": "nature",
    }


def _profile_code(kind: str, steps: int) -> str:
    fields = _profile_fields(kind)
    return f"""
import cProfile, json, sys, time
from privnav.config import from_mapping, load_yaml
from privnav.training.train import TrainConfig, train
fields = {fields!r}
if "__config__" in fields:
    fields = load_yaml(fields["__config__"])
fields.update(total_steps={steps}, checkpoint_every=10**9)
config = from_mapping(TrainConfig, fields)
profile = cProfile.Profile()
start = time.time()
profile.enable()
train(config, sys.argv[1])
profile.disable()
profile.dump_stats(sys.argv[2])
print(json.dumps({{"wall": time.time() - start}}))
"""


def profile_split(kind: str, steps: int) -> None:
    """Where one training's time goes, phase by phase (cProfile's cumulative times; the
    profiler itself adds ~10-20 %, so the shares, not the seconds, are the result)."""
    import pstats

    with tempfile.TemporaryDirectory() as tmp:
        stats_file = Path(tmp) / "train.prof"
        out = subprocess.run(
            [
                sys.executable,
                "-c",
                _profile_code(kind, steps),
                str(Path(tmp) / "run"),
                str(stats_file),
            ],
            capture_output=True,
            text=True,
            check=True,
        )
        wall = json.loads(out.stdout.strip().splitlines()[-1])["wall"]
        stats = pstats.Stats(str(stats_file)).stats  # type: ignore[attr-defined]
    cumulative: dict[str, float] = {}
    for (filename, _, name), (_, _, _, ct, _) in stats.items():
        short = filename.split("site-packages/")[-1].split("src/")[-1]
        key = f"{short}:{name}"
        cumulative[key] = max(cumulative.get(key, 0.0), ct)
    print(
        f"\n{kind}: {steps} env steps in {wall:.1f} s under the profiler ({steps / wall:.0f} steps/s)"
    )
    print(f"{'phase':52s} {'s':>7s} {'share':>6s}")
    for label, functions in PHASES:
        seconds = sum(cumulative.get(f, 0.0) for f in functions)
        if seconds:
            print(f"{label:52s} {seconds:7.1f} {seconds / wall:6.0%}")


def recipe_ratio(steps: int, overrides: list[str]) -> None:
    """The recipe's DAgger env steps/s against its bare env's (the same hash and rooms, the
    car driven straight at the expert's throttle, resets left out of the clock), in this run:
    the bare env is timed before the training and again after it, and the ratio is to their
    mean (the machine's speed drifts by as much as 30 % between minutes)."""
    from privnav.config import apply_overrides, from_mapping, load_yaml
    from privnav.training.train import TrainConfig

    fields = apply_overrides(load_yaml(PROFILES["recipe"]), overrides)
    config = from_mapping(TrainConfig, {**fields, "total_steps": steps, "checkpoint_every": 10**9})
    before = _bare_env_rate(config)
    trained = run_case(json.loads(json.dumps(fields)), 1, steps)
    after = _bare_env_rate(config)
    bare = (before + after) / 2
    print(
        f"\nrecipe: bare env {before:.0f} and {after:.0f} steps/s before and after (resets "
        f"left out); DAgger {trained:.1f} steps/s ({steps} steps, resets, labels, updates); "
        f"ratio {trained / bare:.2f}"
    )


def _bare_env_rate(config: Any, n_steps: int = 2000) -> float:
    """Env steps/s of the recipe's env stepped alone, resets left out of the clock."""
    import gymnasium as gym
    import numpy as np

    from privnav.config import to_mapping
    from privnav.envs import RANDOM_NETWORKS_ID

    env = gym.make(
        RANDOM_NETWORKS_ID,
        hash=config.hash,
        rooms="train",
        n_rooms=config.rooms,
        **to_mapping(config.env),
    )
    env.reset(seed=0)
    action = np.array([0.0, 0.6], np.float32)
    stepping, done = 0.0, 0
    while done < n_steps:
        start = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(action)
        stepping += time.perf_counter() - start
        done += 1
        if terminated or truncated:
            env.reset()
    env.close()
    return done / stepping


PHASE_TIMERS = {
    # kind: [(label, module, attribute path of the function timed)]
    "recipe": [
        ("env step (physics, render, hash, reward)", "privnav.envs.room_loop", "RoomLoopEnv.step"),
        ("  of which render", "privnav.sim.world", "RoomSim.render_camera"),
        ("env reset (a new room)", "privnav.envs.road_network", "_NetworkTask.reset"),
        ("the student's actions", "privnav.training.dagger", "_student_actions"),
        ("expert labels", "privnav.training.dagger", "_Drives.labels"),
        ("dataset append (with mirrors)", "privnav.training.dagger", "add_rows"),
        ("counterfactual rows", "privnav.training.dagger", "add_alternatives"),
        ("update", "privnav.training.dagger", "_update"),
    ],
    "thesis": [
        ("env step (physics, render, hash, reward)", "privnav.envs.room_loop", "RoomLoopEnv.step"),
        ("  of which render", "privnav.sim.world", "RoomSim.render_camera"),
        ("env reset", "privnav.envs.room_loop", "RoomLoopEnv.reset"),
        (
            "policy inference while collecting",
            "stable_baselines3.common.policies",
            "ActorCriticPolicy.forward",
        ),
        ("update (10 epochs of 64-sample minibatches)", "stable_baselines3.ppo.ppo", "PPO.train"),
        ("  of which Adam's steps", "torch.optim.adam", "Adam.step"),
    ],
}
"""What ``--phases`` times (nested phases, indented, are timed inside the one above)."""

PHASES_CODE = """
import collections, functools, importlib, json, sys, time
from privnav.config import from_mapping, load_yaml
from privnav.training.train import TrainConfig, train
seconds = collections.defaultdict(float)
for label, module, path in json.loads(sys.argv[2]):
    owner = importlib.import_module(module)
    *classes, name = path.split(".")
    for part in classes:
        owner = getattr(owner, part)
    def timed(function, label=label):
        @functools.wraps(function)
        def call(*args, **kwargs):
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                seconds[label] += time.perf_counter() - start
        return call
    setattr(owner, name, timed(getattr(owner, name)))
fields = json.loads(sys.argv[3])
if "__config__" in fields:
    fields = load_yaml(fields["__config__"])
fields.update(total_steps={steps}, checkpoint_every=10**9)
start = time.time()
train(from_mapping(TrainConfig, fields), sys.argv[1])
print(json.dumps({{"wall": time.time() - start, **seconds}}))
"""


def training_phases(kind: str, steps: int) -> None:
    """One training phase by phase (the recipe's DAgger or the thesis PPO run), each function
    timed with ``perf_counter`` around its calls (no profiler: real seconds); for the recipe
    also the rounds' collection and update from ``dagger.csv``."""
    timers = PHASE_TIMERS[kind]
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run(
            [
                sys.executable,
                "-c",
                PHASES_CODE.format(steps=steps),
                str(Path(tmp) / "run"),
                json.dumps(timers),
                json.dumps(_profile_fields(kind)),
            ],
            capture_output=True,
            text=True,
            check=True,
        )
        seconds = json.loads(out.stdout.strip().splitlines()[-1])
        rounds_file = Path(tmp) / "run" / "dagger.csv"
        rounds = rounds_file.read_text().splitlines()[1:] if rounds_file.is_file() else []
    wall = seconds.pop("wall")
    print(f"\n{kind}: {steps} env steps in {wall:.1f} s ({steps / wall:.1f} steps/s), no profiler")
    print(f"{'phase':44s} {'s':>7s} {'share':>6s}")
    for label, _, _ in timers:
        print(f"{label:44s} {seconds.get(label, 0.0):7.1f} {seconds.get(label, 0.0) / wall:6.0%}")
    timed = sum(v for k, v in seconds.items() if not k.startswith("  "))
    print(
        f"{'the rest (start, envs, model, saves)':44s} {wall - timed:7.1f} {1 - timed / wall:6.0%}"
    )
    for row in rounds:
        fields = row.split(",")
        print(f"round {fields[0]}: collect {fields[-2]} s, update {fields[-1]} s")


def layout_update(repeats: int = 8, threads: tuple[int, ...] = (1, 2)) -> None:
    """The thesis update's minibatch (64 one-channel 64x64 hashes through SB3's CNN policy:
    forward, loss, backward, Adam) with SB3's NatureCNN and Adam, with privnav's channels-last
    NatureCNN, and with that and PyTorch's fused Adam (not used in training: it does not move the
    parameters' version counters), interleaved in one process,
    ``repeats`` blocks of 10 minibatches each; median ms a minibatch and the ratio to SB3's,
    per torch thread count."""
    import numpy as np
    import torch
    from gymnasium import spaces
    from stable_baselines3.common.policies import ActorCriticCnnPolicy
    from stable_baselines3.common.torch_layers import NatureCNN

    from privnav.training.extractors import ChannelsLastNatureCNN

    observations = spaces.Box(0, 255, (1, 64, 64), np.uint8)
    actions = spaces.Box(np.array([-1, 0], np.float32), np.array([1, 1], np.float32))
    x, a = torch.rand(64, 1, 64, 64) * 255, torch.rand(64, 2)
    variants = {
        "NatureCNN": (NatureCNN, None),
        "channels-last": (ChannelsLastNatureCNN, None),
        "+ fused Adam": (ChannelsLastNatureCNN, {"eps": 1e-5, "fused": True}),
    }
    print(f"{'threads':>7s} " + " ".join(f"{name + ' ms':>17s}" for name in variants) + "  ratios")
    for n in threads:
        torch.set_num_threads(n)
        policies = {}
        for name, (cls, optimizer_kwargs) in variants.items():
            torch.manual_seed(0)
            policies[name] = ActorCriticCnnPolicy(
                observations,
                actions,
                lambda _: 3e-4,
                features_extractor_class=cls,
                optimizer_kwargs=optimizer_kwargs,
            )
        times: dict[str, list[float]] = {name: [] for name in policies}
        for _ in range(repeats):
            for name, policy in policies.items():
                start = time.perf_counter()
                for _ in range(10):
                    values, log_prob, _ = policy.evaluate_actions(x, a)
                    loss = values.pow(2).mean() - log_prob.mean()
                    policy.optimizer.zero_grad()
                    loss.backward()
                    policy.optimizer.step()
                times[name].append((time.perf_counter() - start) * 100)
        medians = [float(np.median(times[name])) for name in policies]
        ratios = " ".join(f"{m / medians[0]:.2f}" for m in medians[1:])
        print(f"{n:7d} " + " ".join(f"{m:17.1f}" for m in medians) + f"  {ratios}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--steps", type=int, default=6144, help="steps per training (default: 6144 = 3 updates)"
    )
    parser.add_argument(
        "--only", default=None, help="run only the cases whose label contains this text"
    )
    parser.add_argument("--split-only", action="store_true", help="only the rollout/update split")
    parser.add_argument(
        "--profile",
        choices=sorted(PROFILES),
        action="append",
        help="only where one training's time goes, phase by phase (repeatable)",
    )
    parser.add_argument(
        "--recipe-ratio", action="store_true", help="only the recipe's DAgger rate over its env's"
    )
    parser.add_argument(
        "--override",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="with --recipe-ratio: a change to the recipe (e.g. env.episodes_per_room=4)",
    )
    parser.add_argument(
        "--phases",
        nargs="?",
        const="recipe",
        choices=sorted(PHASE_TIMERS),
        help="only one training phase by phase, timed without the profiler: the recipe's "
        "DAgger (the default) or the thesis PPO run",
    )
    parser.add_argument(
        "--layout",
        action="store_true",
        help="only the thesis update's minibatch: SB3's NatureCNN and Adam, channels-last, fused Adam",
    )
    args = parser.parse_args()
    if args.layout:
        layout_update()
        return
    if args.recipe_ratio:
        recipe_ratio(args.steps, args.override)
        return
    if args.phases:
        training_phases(args.phases, args.steps)
        return
    if args.profile:
        for kind in args.profile:
            profile_split(kind, args.steps)
        return
    if args.split_only:
        split_update_time(args.steps)
        return
    print(f"{'case':52s} {'steps/s':>8s} {'75k steps':>10s}")
    for label, fields, concurrent in CASES:
        if args.only and args.only not in label:
            continue
        rate = run_case(fields, concurrent, args.steps)
        print(f"{label:52s} {rate:8.0f} {75_000 / rate * concurrent / 60:8.1f} min", flush=True)
    split_update_time(args.steps)


if __name__ == "__main__":
    main()
