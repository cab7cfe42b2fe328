"""Inference per frame on one core: hash + policy, SB3/torch against onnxruntime.

    python benchmarks/deploy.py [--frames 500]

Trains a 64-step PPO run (the timing does not depend on the weights) with a 64×64 hash of
120×160 frames, exports it, and times, per RGB camera frame: grey + hash, then the policy via
SB3's ``predict``, via the bare torch actor, and via onnxruntime (``HashPilot.run``, the whole
donkeycar part). Target: <= 1 ms per frame. Medians of single-frame calls.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np
import torch


def _median_us(fn, inputs) -> float:
    times = []
    for x in inputs:
        start = time.perf_counter()
        fn(x)
        times.append(time.perf_counter() - start)
    return float(np.median(times) * 1e6)


def main() -> None:
    from privnav.deploy import HashPilot, export_onnx
    from privnav.deploy.export import _policy_module
    from privnav.hashes import make_hash, to_grey
    from privnav.training.runs import load_model
    from privnav.training.train import train
    from privnav.training.train_config import load_train_config

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=500, help="timed frames (default: 500)")
    parser.add_argument("--hash", default="hline", help="hash spec (default: hline)")
    args = parser.parse_args()
    torch.set_num_threads(1)
    with tempfile.TemporaryDirectory() as tmp:
        config = load_train_config(
            None, hash=args.hash, total_steps=64, n_envs=1, vec_env="dummy", ppo={"n_steps": 64}
        )
        run = train(config, Path(tmp) / "run")
        path = export_onnx(run, Path(tmp) / "policy.onnx")
        model = load_model(run)
        actor = _policy_module(model)
        pilot = HashPilot(path, threads=1)
        h = make_hash(args.hash)
        rng = np.random.default_rng(0)
        frames = [rng.integers(0, 256, (120, 160, 3), dtype=np.uint8) for _ in range(args.frames)]
        observations = [h.encode(to_grey(f)) for f in frames]
        hash_us = _median_us(lambda f: h.encode(to_grey(f)), frames)
        sb3_us = _median_us(lambda o: model.predict(o, deterministic=True), observations)

        def bare_torch(o: np.ndarray) -> None:
            with torch.no_grad():
                actor(torch.from_numpy(o[None]))

        torch_us = _median_us(bare_torch, observations)
        pilot_us = _median_us(pilot.run, frames)
        session = pilot._session
        ort_us = _median_us(
            lambda o: session.run(["action"], {"observation": o[None]}), observations
        )
    print(f"per frame, one core, {args.hash} on 120x160 RGB frames (median µs):")
    print(f"  grey + hash                 {hash_us:8.0f}")
    print(f"  policy, SB3 predict         {sb3_us:8.0f}   hash + policy {hash_us + sb3_us:8.0f}")
    print(
        f"  policy, bare torch actor    {torch_us:8.0f}   hash + policy {hash_us + torch_us:8.0f}"
    )
    print(f"  policy, onnxruntime         {ort_us:8.0f}   hash + policy {hash_us + ort_us:8.0f}")
    print(
        f"  HashPilot.run (whole part)  {pilot_us:8.0f}   target <= 1000; ratio torch/onnx {torch_us / ort_us:.1f}x"
    )


if __name__ == "__main__":
    main()
