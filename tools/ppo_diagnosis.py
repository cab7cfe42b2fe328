"""Why a PPO run laps at one checkpoint and not at the next: evidence from its checkpoints.

    python tools/ppo_diagnosis.py RUN [--starts 8] [--final-starts N]

For every checkpoint of a PPO (or SAC) run (and its final model) this drives the run's room
from evenly spaced starts twice, with the policy's deterministic mean (as the evaluation does) and with
sampled actions (as training does), and prints per checkpoint: laps of each, the policy's
Gaussian std (in env units, mean over the states it visits: gSDE's depends on them), the
fraction of steps whose deterministic throttle is 0 (the car stops; the thesis policy clips a
mean <= 0 there) and whose steering mean lies beyond +-1 (saturated), and the
update statistics TensorBoard logged nearest that step (approx KL, clip fraction, explained
variance, value loss), and where on the loop (a fraction of its length from the start line)
each deterministic attempt that did not lap got furthest. Writes ``ppo_diagnosis.json`` into the
run folder.
"""

from __future__ import annotations

import argparse
import glob
import json
from pathlib import Path
from typing import Any

import numpy as np
import torch


def tensorboard_scalars(run_dir: Path) -> dict[str, dict[int, float]]:
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    series: dict[str, dict[int, float]] = {}
    for path in glob.glob(str(run_dir / "tb" / "**" / "events.out.tfevents.*"), recursive=True):
        events = EventAccumulator(path)
        events.Reload()
        for tag in events.Tags()["scalars"]:
            series.setdefault(tag, {}).update({e.step: e.value for e in events.Scalars(tag)})
    return series


def nearest(series: dict[int, float], step: int) -> float | None:
    if not series:
        return None
    key = min(series, key=lambda s: abs(s - step))
    return round(series[key], 4)


def step_policy(model: Any, obs: np.ndarray, deterministic: bool) -> tuple[np.ndarray, ...]:
    """One forward pass (SAC: two): the policy's Gaussian mean (in its own action space), its std
    (in env units) and the action (the mean's, or a sample's, mapped as ``predict`` does).

    PPO's ``CnnPolicy`` (std on env units), the symmetric policy and SAC (std on [-1, 1]: half of
    it in throttle units), gSDE (a state-dependent std)."""
    from privnav.training.policies import env_actions

    policy = model.policy
    space = model.action_space
    with torch.no_grad():
        tensor = policy.obs_to_tensor(obs)[0]
        if hasattr(policy, "actor"):  # SAC: the Gaussian before its tanh (mean after it)
            mean, log_std, _ = policy.actor.get_action_dist_params(tensor)
            std = log_std.exp().numpy()[0] * (space.high - space.low) / 2
            action = model.predict(obs, deterministic=deterministic)[0]
            return np.tanh(mean.numpy()[0]), std, np.asarray(action, np.float32)
        distribution = policy.get_distribution(tensor)
        mean = distribution.distribution.mean.numpy()[0]
        std = distribution.distribution.stddev.numpy()[0]
        raw = mean if deterministic else distribution.get_actions(deterministic=False).numpy()[0]
    if policy.squash_output:
        std = std * (space.high - space.low) / 2
    return mean, std, env_actions(policy, raw[None])[0]


def drive(model: Any, config: Any, starts: int, deterministic: bool) -> dict[str, Any]:
    from privnav.evaluation.evaluate import STALL_STEPS, drive_attempt, evaluation_config
    from privnav.training.policies import env_actions
    from privnav.training.run_env import make_room_env

    env = make_room_env(config.hash, evaluation_config(config.env, config.env.max_steps))
    means: list[np.ndarray] = []
    stds: list[np.ndarray] = []

    def policy(obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        mean, std, action = step_policy(model, obs, deterministic)
        means.append(mean)
        stds.append(std)
        return action

    ends = []
    try:
        for k in range(starts):
            ends.append(drive_attempt(env, policy, {"start": k / starts}, stall_steps=STALL_STEPS))
    finally:
        env.close()
    stacked = np.stack(means)
    mode = env_actions(model.policy, stacked)  # the deterministic actions
    return {
        "laps": sum(d.end == "lap" for d in ends),
        "ends": [d.end for d in ends],
        # where on the loop (fraction of its length) each attempt that did not lap ended
        "failed_at": [
            round((k / starts + d.coverage) % 1.0, 3) for k, d in enumerate(ends) if d.end != "lap"
        ],
        "coverage": round(float(np.mean([d.coverage for d in ends])), 3),
        "throttle_clipped_to_0": round(float(np.mean(mode[:, 1] <= 0.0)), 3),
        "mean_throttle": round(float(np.mean(mode[:, 1])), 3),
        "steering_saturated": round(float(np.mean(np.abs(stacked[:, 0]) > 1.0)), 3),
        "std": [round(float(s), 3) for s in np.mean(stds, axis=0)],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", type=Path, help="a PPO run folder with checkpoints and tb/")
    parser.add_argument("--starts", type=int, default=8, help="starts per checkpoint")
    parser.add_argument(
        "--final-starts",
        type=int,
        default=None,
        help="starts for the final model (default: --starts); e.g. --starts 4 --final-starts 8",
    )
    parser.add_argument(
        "--no-sampled", action="store_true", help="drive only the deterministic policy"
    )
    args = parser.parse_args()
    from privnav.training.runs import checkpoints, load_model, load_run_config

    torch.set_num_threads(1)
    config = load_run_config(args.run)
    scalars = tensorboard_scalars(args.run)
    models = checkpoints(args.run)
    if (args.run / "model.zip").is_file():
        models.append(
            (
                json.loads((args.run / "training.json").read_text())["total_steps"],
                args.run / "model.zip",
            )
        )
    rows = []
    print(
        f"{'step':>7s} {'det laps':>8s} {'sampled':>8s} {'std':>11s} {'thr<=0':>7s} "
        f"{'thr':>5s} {'steer>1':>7s} {'kl':>7s} {'clip':>6s} {'ev':>6s} {'vloss':>7s}  "
        "det fails at (loop fraction)"
    )
    for step, path in models:
        model = load_model(args.run, path)
        starts = (
            args.final_starts if path.name == "model.zip" and args.final_starts else args.starts
        )
        det = drive(model, config, starts, deterministic=True)
        std = det["std"]  # mean over the states the deterministic policy visits, env units
        sampled = (
            {"laps": -1} if args.no_sampled else drive(model, config, starts, deterministic=False)
        )
        row = {
            "step": step,
            "deterministic": det,
            "sampled": sampled,
            "std": std,
            **{
                name: nearest(scalars.get(f"train/{name}", {}), step)
                for name in ("approx_kl", "clip_fraction", "explained_variance", "value_loss")
            },
        }
        rows.append(row)
        print(
            f"{step:7d} {det['laps']:>4d}/{starts:<3d} {sampled['laps']:>4d}/{starts:<3d} "
            f"{std[0]:5.2f},{std[1]:4.2f} {det['throttle_clipped_to_0']:7.2f} "
            f"{det['mean_throttle']:5.2f} {det['steering_saturated']:7.2f} "
            f"{row['approx_kl'] or 0:7.4f} {row['clip_fraction'] or 0:6.3f} "
            f"{row['explained_variance'] or 0:6.2f} {row['value_loss'] or 0:7.2f}  "
            + (",".join(f"{f:.2f}" for f in det["failed_at"]) or "-"),
            flush=True,
        )
    (args.run / "ppo_diagnosis.json").write_text(json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
