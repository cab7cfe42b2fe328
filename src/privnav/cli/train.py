"""``privnav train``: train a policy (PPO, DAgger or SAC) into a run folder."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def cmd_train(args: argparse.Namespace) -> None:
    from privnav.training.runs import default_run_name, load_run_config
    from privnav.training.train import train
    from privnav.training.train_config import load_train_config

    if args.resume:
        if not args.out:
            raise ValueError("--resume needs --out RUN_FOLDER (the run to continue)")
        config = load_run_config(args.out)
    else:
        env_kwargs = json.loads(args.env_kwargs) if args.env_kwargs else None
        config = load_train_config(
            args.config,
            args.set or [],
            hash=args.hash,
            total_steps=args.steps,
            seed=args.seed,
            env_id=args.env,
            env_kwargs=env_kwargs,
            algo=args.algo,
            init_from=args.init_from,
            rooms=args.rooms,
            val_rooms=args.val_rooms,
        )
    out = Path(args.out) if args.out else default_run_name(config)
    print(f"training {config.hash} ({config.algo}) for {config.total_steps} steps into {out}")
    run_dir = train(
        config,
        out,
        resume=args.resume,
        progress_bar=not args.no_progress,
        command=" ".join(sys.argv),
    )
    from privnav.training.runs import result_model_path

    print(f"done: {result_model_path(run_dir)}")


def add_parsers(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add this module's commands to the ``privnav`` parser (light imports only)."""
    from privnav.config import field_defaults
    from privnav.training.train_config import ALGOS, TrainConfig

    train_defaults = field_defaults(TrainConfig, "hash", "total_steps", "seed", "algo")

    p = sub.add_parser(
        "train",
        help="train a policy (PPO, DAgger or SAC) from a hash (or raw frames) on the room loop",
    )
    p.add_argument(
        "--algo",
        choices=ALGOS,
        default=None,
        help="trainer: ppo or sac (the reward) or dagger (imitate the privileged expert) "
        f"(default: the config's, {train_defaults['algo']})",
    )
    p.add_argument(
        "--init-from",
        default=None,
        metavar="RUN",
        help="start from the policy weights of this run folder (e.g. a DAgger run, to fine-tune "
        "with PPO; --set ppo.value_warmup_steps=N fits its value head first); same hash, "
        "features and ppo.action",
    )
    p.add_argument(
        "--rooms",
        type=int,
        default=None,
        help="train in this many rooms of the train split (a room per episode; default: the "
        "config's, 0 = its one room)",
    )
    p.add_argument(
        "--val-rooms",
        type=int,
        default=None,
        help="keep best_model.zip by validation on this many validation-split rooms every "
        "val_every steps (default: the config's, 0 = none)",
    )
    p.add_argument(
        "--hash",
        default=None,
        help=f"hash spec, or 'none' for raw frames (default: the config's, {train_defaults['hash']})",
    )
    p.add_argument(
        "--steps",
        type=int,
        default=None,
        help=f"training steps (default: {train_defaults['total_steps']})",
    )
    p.add_argument(
        "--seed", type=int, default=None, help=f"seed (default: {train_defaults['seed']})"
    )
    p.add_argument(
        "--env",
        default=None,
        help="any registered Gymnasium image env instead of privnav's room, e.g. CarRacing-v3 "
        "(its frames go through HashObservation)",
    )
    p.add_argument(
        "--env-kwargs",
        default=None,
        help="JSON keyword arguments of gym.make for --env, e.g. '{\"continuous\": true}'",
    )
    p.add_argument(
        "--config", default=None, help="YAML with TrainConfig fields (ppo: {...}, env: {...})"
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        help="override a config field, e.g. ppo.batch_size=256 (repeatable)",
    )
    p.add_argument(
        "--out",
        default=None,
        help="run folder (default: runs/<hash>-s<seed>-<time>); never overwritten",
    )
    p.add_argument(
        "--resume", action="store_true", help="continue the run in --out from its last checkpoint"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_train)
