"""Training throughput (env steps/s, end to end) for raw and hashed observations.

    python benchmarks/train.py [--steps 6144]

Each case trains PPO (thesis settings: 2048-step rollouts, batch 64, 10 epochs, NatureCNN) into
a temporary folder and reports steps/s including the env, the rollout and the update. The
``x2 concurrent`` rows run two such trainings at once (as ``privnav experiment`` does on 2 cores)
and report their summed throughput. Also splits one run's time into rollout and update.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CASES = [
    # (label, hash, n_envs, vec_env, torch_threads, concurrent runs)
    ("hline, 2 dummy envs, 1 thread", "hline", 2, "dummy", 1, 1),
    ("hline, 2 dummy envs, 2 threads", "hline", 2, "dummy", 2, 1),
    ("hline, 2 subproc envs, 2 threads", "hline", 2, "subproc", 2, 1),
    ("hline, 2 dummy envs, 1 thread, x2 concurrent", "hline", 2, "dummy", 1, 2),
    (
        "hvline:regions=4, 2 dummy envs, 1 thread, x2 concurrent",
        "hvline:regions=4",
        2,
        "dummy",
        1,
        2,
    ),
    (
        "raw 64x64, 2 dummy envs, 1 thread, x2 concurrent",
        "none:height=64,width=64",
        2,
        "dummy",
        1,
        2,
    ),
    ("raw 120x160, 2 dummy envs, 2 threads", "none", 2, "dummy", 2, 1),
]

ONE_RUN = """
import json, sys, time
from privnav.train import TrainConfig, train
cfg = TrainConfig(hash={hash!r}, total_steps={steps}, n_envs={n_envs}, vec_env={vec_env!r},
                  torch_threads={threads}, checkpoint_every=10**9)
start = time.time()
train(cfg, sys.argv[1])
print(json.dumps({{"wall": time.time() - start}}))
"""


def run_case(
    hash_spec: str, n_envs: int, vec_env: str, threads: int, concurrent: int, steps: int
) -> float:
    code = ONE_RUN.format(
        hash=hash_spec, steps=steps, n_envs=n_envs, vec_env=vec_env, threads=threads
    )
    with tempfile.TemporaryDirectory() as tmp:
        start = time.time()
        procs = [
            subprocess.Popen(
                [sys.executable, "-c", code, str(Path(tmp) / f"run{i}")],
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                text=True,
            )
            for i in range(concurrent)
        ]
        for proc in procs:
            out, _ = proc.communicate()
            if proc.returncode:
                raise RuntimeError(f"training failed for {hash_spec}")
            json.loads(out.strip().splitlines()[-1])
        return concurrent * steps / (time.time() - start)


def split_update_time(steps: int) -> None:
    """Where one run's time goes: rollout (env + policy forward) vs PPO update."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    from privnav.envs import RoomLoopConfig
    from privnav.train import make_env

    torch.set_num_threads(1)
    venv = DummyVecEnv([lambda: make_env("hline", RoomLoopConfig())] * 2)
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--steps", type=int, default=6144, help="steps per training (default: 6144 = 3 updates)"
    )
    args = parser.parse_args()
    print(f"{'case':52s} {'steps/s':>8s} {'75k steps':>10s}")
    for label, spec, n_envs, vec_env, threads, concurrent in CASES:
        rate = run_case(spec, n_envs, vec_env, threads, concurrent, args.steps)
        print(f"{label:52s} {rate:8.0f} {75_000 / rate * concurrent / 60:8.1f} min", flush=True)
    split_update_time(args.steps)


if __name__ == "__main__":
    main()
