"""Env speed: steps/s (render + car + contacts + hash) in one process and in SubprocVecEnv.

    python benchmarks/env.py [--steps 1500] [--switching-only | --resets-only]

The target is >= 500 steps/s on one core at 120×160 with a line hash: 25× Donkey
Simulator's 20 Hz. Also prints where a step's time goes, measured with the same env, and the
cost of a room per episode (``privnav/RandomRooms-v0``, target: within 20 % of the fixed room):
the expert drives episodes of ``--episode-steps`` steps, in the fixed room and in rooms drawn
per episode, first while every room is built for the first time (cold) and then once all are
compiled and cached (warm). Last, the cost of a reset into a road-network room this process
has not built yet (what the navigation recipe pays at every episode; ``--rooms`` of them).
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env import SubprocVecEnv

import privnav.envs  # noqa: F401
from privnav.hashes import rgb_to_grey

SIZES = [(64, 64), (120, 160), (256, 256)]
HASHES = [None, "hline", "hvline:regions=4"]
# configs/navigate.yaml's hash
RECIPE_HASH = "hvline:segment=4,bin=8,agc=1,grid_rows=3,grid_cols=7,band_top_pct=40,colour=1"


def _make(height: int, width: int, spec: str | None):
    def factory():
        return gym.make(
            "privnav/RoomLoop-v0",
            hash=spec,
            scene={"camera": {"height_px": height, "width_px": width}},
        )

    return factory


def single_process(height: int, width: int, spec: str | None, steps: int) -> float:
    env = _make(height, width, spec)()
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    actions = np.stack([rng.uniform(-0.3, 0.3, steps), rng.uniform(0.3, 0.7, steps)], 1).astype(
        np.float32
    )
    for a in actions[:20]:
        env.step(a)  # warm-up: GL context, caches
    start = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    elapsed = time.perf_counter() - start
    env.close()
    return steps / elapsed


def subprocess_envs(
    height: int, width: int, spec: str | None, steps: int, n_envs: int = 2
) -> float:
    venv = SubprocVecEnv([_make(height, width, spec) for _ in range(n_envs)])
    venv.reset()
    actions = np.tile(np.array([[0.0, 0.5]], np.float32), (n_envs, 1))
    for _ in range(20):
        venv.step(actions)
    start = time.perf_counter()
    for _ in range(steps // n_envs):
        venv.step(actions)
    elapsed = time.perf_counter() - start
    venv.close()
    return (steps // n_envs) * n_envs / elapsed


def breakdown(steps: int = 500) -> None:
    env = _make(120, 160, "hline")().unwrapped
    env.reset(seed=0)
    sim, h = env.sim, env.hash
    parts = {
        "render (MuJoCo EGL)": 0.0,
        "grey (ITU-R 601)": 0.0,
        "hash (hline)": 0.0,
        "whole step": 0.0,
    }
    for i in range(steps):
        t0 = time.perf_counter()
        rgb = sim.render_camera()
        t1 = time.perf_counter()
        grey = rgb_to_grey(rgb)
        t2 = time.perf_counter()
        h.encode(grey)
        t3 = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(np.array([0.1 * np.sin(i / 20), 0.5], np.float32))
        t4 = time.perf_counter()
        if terminated or truncated:
            env.reset()
        parts["render (MuJoCo EGL)"] += t1 - t0
        parts["grey (ITU-R 601)"] += t2 - t1
        parts["hash (hline)"] += t3 - t2
        parts["whole step"] += t4 - t3
    print("\nper-step time at 120x160, hline (µs):")
    for name, total in parts.items():
        print(f"  {name:22s} {total / steps * 1e6:8.1f}")
    ratio = parts["render (MuJoCo EGL)"] / parts["whole step"]
    print(f"  env steps/s over bare renders/s: {ratio:.2f} (target >= 0.7)")
    env.close()


def network_resets(n_rooms: int, spec: str = RECIPE_HASH) -> None:
    """Resets into road-network rooms never visited in this process (``RandomNetworks-v0``,
    the recipe's hash): each draws the room's scene, builds its MJCF and textures, compiles the
    model, uploads it to the GL context and renders the first frame."""
    from privnav.envs import RANDOM_NETWORKS_ID

    env = gym.make(RANDOM_NETWORKS_ID, hash=spec, n_rooms=256, cache_size=1)
    env.reset(seed=0)  # the process's first GL context and shaders: once per process
    times = []
    for room in env.unwrapped.room_ids[1 : n_rooms + 1]:
        start = time.perf_counter()
        env.reset(options={"room": room})
        times.append(time.perf_counter() - start)
    env.close()
    print(
        f"\nreset into a new road-network room ({n_rooms} rooms, {spec.split(':')[0]} colour "
        f"grid hash): median {np.median(times) * 1e3:.0f} ms, "
        f"p90 {np.percentile(times, 90) * 1e3:.0f} ms"
    )


def _expert_episodes(env: gym.Env, episodes: int, episode_steps: int, seed: int) -> float:
    from privnav.evaluation.policies import ExpertPolicy

    expert = ExpertPolicy()
    steps = 0
    start = time.perf_counter()
    for episode in range(episodes):
        _, info = env.reset(seed=seed + episode)
        expert.on_reset(env)
        for _ in range(episode_steps):
            _, _, terminated, truncated, info = env.step(expert(None, info))
            steps += 1
            if terminated or truncated:
                break
    return steps / (time.perf_counter() - start)


def room_switching(episodes: int, episode_steps: int, n_rooms: int) -> None:
    fixed = gym.make("privnav/RoomLoop-v0", hash="hline")
    fixed_rate = _expert_episodes(fixed, episodes, episode_steps, 0)
    fixed.close()
    rooms = gym.make("privnav/RandomRooms-v0", hash="hline", n_rooms=n_rooms, cache_size=n_rooms)
    cold_start = time.perf_counter()
    for room in rooms.unwrapped.room_ids:
        rooms.reset(options={"room": room})
        rooms.step(np.array([0.0, 0.5], np.float32))  # first render: GL context and textures
    cold_per_room = (time.perf_counter() - cold_start) / n_rooms
    warm_rate = _expert_episodes(rooms, episodes, episode_steps, 0)
    rooms.close()
    print(
        f"\nrooms per episode (hline, 120x160, expert, episodes of <= {episode_steps} steps):\n"
        f"  fixed room            {fixed_rate:8.0f} steps/s\n"
        f"  {n_rooms} rooms, cached      {warm_rate:8.0f} steps/s  ({warm_rate / fixed_rate:.2f} x fixed)\n"
        f"  first visit of a room {cold_per_room * 1e3:8.0f} ms (build + compile + GL upload), "
        f"i.e. {cold_per_room * fixed_rate:.0f} steps' worth, once per room per env"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--steps", type=int, default=1500, help="timed steps per case (default: 1500)"
    )
    parser.add_argument(
        "--episodes", type=int, default=24, help="switching: episodes (default: 24)"
    )
    parser.add_argument(
        "--episode-steps", type=int, default=300, help="switching: steps per episode (default: 300)"
    )
    parser.add_argument(
        "--rooms", type=int, default=8, help="switching: rooms drawn from (default: 8)"
    )
    parser.add_argument(
        "--switching-only", action="store_true", help="only the room-switching case"
    )
    parser.add_argument(
        "--resets-only",
        action="store_true",
        help="only the resets into new road-network rooms and the per-step split",
    )
    args = parser.parse_args()
    if args.switching_only:
        room_switching(args.episodes, args.episode_steps, args.rooms)
        return
    if args.resets_only:
        breakdown()
        network_resets(args.rooms)
        return
    print(f"{'camera':>9s} {'observation':>18s} {'1 process':>10s} {'Subproc x2':>11s}  (steps/s)")
    for height, width in SIZES:
        for spec in HASHES:
            one = single_process(height, width, spec, args.steps)
            two = subprocess_envs(height, width, spec, args.steps)
            print(f"{height:>4d}x{width:<4d} {spec or 'raw grey':>18s} {one:10.0f} {two:11.0f}")
    breakdown()
    room_switching(args.episodes, args.episode_steps, args.rooms)
    network_resets(args.rooms)


if __name__ == "__main__":
    main()
