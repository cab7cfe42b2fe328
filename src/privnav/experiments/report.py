"""``report.md`` for an experiment: the results table and every figure."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from privnav.training.runs import (
    holds_run,
    load_run_config,
    read_episodes,
    read_json,
    read_positions,
)

FINAL_EPISODES = 20
"""Episodes averaged for the "final mean reward" column."""


def _num(value: float | None) -> str:
    return "failed" if value is None else f"{value:.2f}"


def final_mean_reward(run_dir: Path, episodes: int = FINAL_EPISODES) -> float:
    """Mean reward of the last ``episodes`` training episodes (NaN if none)."""
    rewards = read_episodes(run_dir)["reward"]
    return float(np.mean(rewards[-episodes:])) if len(rewards) else float("nan")


def _run_row(run_dir: Path) -> dict[str, Any]:
    training = read_json(run_dir, "training.json")
    evaluation = read_json(run_dir, "eval.json")
    config = load_run_config(run_dir) if holds_run(run_dir) else None
    return {
        "run": run_dir.name,
        "hash": training.get("hash", "?"),
        "algo": config.algo if config else training.get("algo", "ppo"),
        "rooms": config.rooms if config else 0,
        "steps": training.get("total_steps", 0),
        "wall_min": training.get("wall_time_s", float("nan")) / 60,
        "final_reward": final_mean_reward(run_dir),
        "coverage": evaluation.get("mean_coverage", float("nan")),
        "laps": f"{evaluation.get('laps_completed', 0)}/{evaluation.get('n_starts', 0)}",
        "max_cte": evaluation.get("max_abs_cte_m", float("nan")),
        "success": evaluation.get("success", False),
    }


def privacy_utility_points(privacy: dict[str, Any], run_dirs: list[Path]) -> list[dict[str, Any]]:
    """Join a privacy table with navigation results by hash spec: one point per hash that has both.

    Privacy per hash: the strongest inversion attack's PSNR, room re-identification top-1 and
    the paired person AUC (None where that attack failed). When a hash was trained several
    times (seeds, longer follow-ups) the best coverage counts.
    """
    from privnav.privacy.table import strongest

    navigation: dict[str, dict[str, Any]] = {}
    for run_dir in run_dirs:
        row = _run_row(run_dir)
        if (run_dir / "eval.json").exists():
            best = navigation.get(row["hash"])
            if best is None or row["coverage"] > best["coverage"]:
                navigation[row["hash"]] = row
    points = []
    for result in privacy["results"]:
        nav = navigation.get(result["spec"])
        if nav is None:
            continue
        attack = strongest(result)
        people = result["people"]
        points.append(
            {
                "hash": result["spec"],
                "psnr": attack["psnr"]["estimate"] if attack else None,
                "reid": result["reidentification"]["room_top1"]["estimate"],
                "paired_auc": people["paired_auc"]["estimate"]
                if people["status"] == "ok"
                else None,
                "coverage": nav["coverage"],
                "success": nav["success"],
                "run": nav["run"],
            }
        )
    return points


def heldout_summary(
    groups: dict[tuple[str, int], list[Path]],
    rates: dict[tuple[str, int], dict[str, tuple[Any, Any]]],
) -> list[str]:
    """Markdown: per hash, both lane criteria on the test rooms and the conditions, the trainer,
    env steps and training wall time (mean over seeds).

    ``rates[(spec, steps)][condition]`` is the pooled (thesis, wheels) interval pair that
    :func:`suite_tables` computed for its own tables."""
    names = next(iter(rates.values()), {})
    wanted = [n for n in ("test rooms", "mirrored", "dim", "bright", "people") if n in names]
    if not wanted:
        return []
    lines = [
        "### Held-out summary",
        "",
        "Both lane criteria per condition (`thesis`: a lap, max |cte| <= 0.2 m, no collision; "
        "`wheels`: a lap, no collision, every wheel inside the tape), all seeds' attempts pooled, "
        "95 % bootstrap intervals over seeds; training wall time is the mean over seeds (minutes, "
        "on whatever else the machine ran). `val` is the mean validation success of the chosen "
        "checkpoints (validation rooms, never test rooms).",
        "",
        "| hash | trainer | seeds | env steps | train (min) | val | "
        + " | ".join(f"{n}: thesis | {n}: wheels" for n in wanted)
        + " |",
        "|---|---|---:|---:|---:|---:|" + "---|---|" * len(wanted),
    ]
    for (spec, steps), dirs in sorted(groups.items()):
        config = load_run_config(dirs[0])
        trainer = config.algo + (f", {config.rooms} rooms" if config.rooms else ", 1 room")
        wall = np.mean([read_json(d, "training.json").get("wall_time_s", np.nan) for d in dirs])
        chosen = [c for c in (_chosen_validation(d) for d in dirs) if c is not None]
        val = f"{np.mean(chosen):.2f}" if len(chosen) == len(dirs) else "-"
        cells = [str(ci) for name in wanted for ci in rates[(spec, steps)][name]]
        lines.append(
            f"| `{spec}` | {trainer} | {len(dirs)} | {steps} | {wall / 60:.1f} | {val} | "
            + " | ".join(cells)
            + " |"
        )
    return lines


def _chosen_validation(run_dir: Path) -> float | None:
    """Validation success of the checkpoint kept as ``best_model.zip`` (None: no validation)."""
    import csv

    path = run_dir / "validation.csv"
    if not path.is_file():
        return None
    with path.open() as handle:
        best = [float(r["success"]) for r in csv.DictReader(handle) if r["best"] == "1"]
    return best[-1] if best else None


def suite_tables(run_dirs: list[Path], suite: str) -> list[str]:
    """Markdown: per hash (runs grouped by hash and steps, seeds pooled) and per run.

    Per hash and condition: the success rate over every seed's attempts with a 95 % bootstrap
    interval that resamples seeds (the unit that varies most), and the IQM of the per-seed rates.
    """
    from privnav.evaluation.stats import bootstrap_ci, iqm_ci
    from privnav.evaluation.suite import mirror_check

    results = {d: read_json(d, f"suite_{suite}.json") for d in run_dirs}
    results = {d: r for d, r in results.items() if r}
    if not results:
        return []
    names = [c["name"] for c in next(iter(results.values()))["conditions"]]
    groups: dict[tuple[str, int], list[Path]] = {}
    for d in results:
        key = (
            read_json(d, "training.json").get("hash", "?"),
            read_json(d, "training.json").get("total_steps", 0),
        )
        groups.setdefault(key, []).append(d)
    mirror = mirror_check(sorted({spec for spec, _ in groups}))
    lines = [
        f"## Evaluation suite `{suite}`",
        "",
        "Success rate (thesis criterion: a lap, max |cte| <= 0.2 m, no collision) per condition, "
        "all seeds' attempts pooled, with a 95 % bootstrap interval over seeds; `IQM` is the "
        "interquartile mean of the per-seed rates [95 % CI]. `wheels` is the second lane "
        "criterion (every wheel inside the tape). `mirror-blind` is the fraction of training-room "
        "frames whose hash equals their mirror image's (1.00: the hash cannot tell a left turn "
        "from a right one).",
        "",
        "| hash | steps | seeds | mirror-blind | " + " | ".join(names) + " |",
        "|---|---:|---:|---:|" + "---|" * len(names),
    ]
    detail = [
        "| hash | condition | success [95 % CI] | IQM over seeds [95 % CI] | wheels inside [95 % CI] | laps | coverage |",
        "|---|---|---|---|---|---:|---:|",
    ]
    pooled_rates: dict[tuple[str, int], dict[str, tuple[Any, Any]]] = {}
    for (spec, steps), dirs in sorted(groups.items()):
        cells = []
        for i, name in enumerate(names):
            attempts = [(d, a) for d in dirs for a in results[d]["conditions"][i]["attempts"]]
            seeds = [str(d) for d, _ in attempts]
            ok = [float(a["success"]) for _, a in attempts]
            wheels = [float(a["wheels_inside"]) for _, a in attempts]
            pooled = bootstrap_ci(ok, seeds if len(dirs) > 1 else None)
            inside = bootstrap_ci(wheels, seeds if len(dirs) > 1 else None)
            pooled_rates.setdefault((spec, steps), {})[name] = (pooled, inside)
            per_seed = [results[d]["conditions"][i]["success"]["estimate"] for d in dirs]
            cells.append(f"{pooled}")
            detail.append(
                f"| `{spec}` | {name} | {pooled} | {iqm_ci(per_seed)} | {inside} | "
                f"{sum(a['end'] == 'lap' for _, a in attempts)}/{len(attempts)} | "
                f"{np.mean([a['coverage'] for _, a in attempts]):.2f} |"
            )
        lines.append(
            f"| `{spec}` | {steps} | {len(dirs)} | {mirror[spec]:.2f} | " + " | ".join(cells) + " |"
        )
    lines += ["", *heldout_summary(groups, pooled_rates)]
    lines += ["", "### Per hash and condition", "", *detail, "", "### Per run", ""]
    lines += [
        "| run | " + " | ".join(names) + " | training (min) | suite (min) |",
        "|---|" + "---:|" * (len(names) + 2),
    ]
    for d, r in results.items():
        rates = [f"{c['success']['estimate']:.2f}" for c in r["conditions"]]
        train_min = read_json(d, "training.json").get("wall_time_s", float("nan")) / 60
        lines.append(
            f"| {d.name} | "
            + " | ".join(rates)
            + f" | {train_min:.1f} | {r['wall_time_s'] / 60:.1f} |"
        )
    lines.append("")
    lines += [f"![{d.name}]({d.name}/suite_{suite}.png)" for d in results]
    return lines


def _figures(root: Path, run_dirs: list[Path], rows: list[dict[str, Any]]) -> list[str]:
    """The reward and length curves and each one-room run's positions under ``root/figures``;
    the names of the position figures."""
    from privnav.figures.plots import positions_figure, training_curves_figure
    from privnav.sim import map_geometry

    figures = root / "figures"
    figures.mkdir(exist_ok=True)
    curves = {d.name: read_episodes(d) for d in run_dirs}
    reward_fig = training_curves_figure(
        {n: (c["timestep"], c["reward"]) for n, c in curves.items()}, "mean episode reward"
    )
    reward_fig.savefig(figures / "rewards.png", dpi=110)
    length_fig = training_curves_figure(
        {n: (c["timestep"], c["length"]) for n, c in curves.items()}, "mean episode length [steps]"
    )
    length_fig.savefig(figures / "lengths.png", dpi=110)
    geometry = None
    position_figures = []
    for run_dir, row in zip(run_dirs, rows, strict=True):
        positions = read_positions(run_dir)
        if not len(positions["timestep"]) or row["rooms"]:
            continue  # a run in many rooms has no one map to draw its positions on
        if geometry is None:
            geometry = map_geometry(load_run_config(run_dir).env.scene_config())
        fig = positions_figure(
            geometry,
            np.stack([positions["x"], positions["y"]], 1),
            positions["timestep"],
            title=f"{run_dir.name}: positions visited",
        )
        name = f"positions_{run_dir.name}.png"
        fig.savefig(figures / name, dpi=100)
        position_figures.append(name)
    return position_figures


def _privacy_section(root: Path, run_dirs: list[Path], privacy: str | Path) -> list[str]:
    """The privacy-utility figure (written under ``root/figures``) and table."""
    from privnav.figures.plots import privacy_utility_figure

    table = json.loads(Path(privacy).read_text())
    points = privacy_utility_points(table, run_dirs)
    references = table["references"]
    fig = privacy_utility_figure(
        points, references["mean_image"]["psnr"]["estimate"], references["room_chance"]
    )
    fig.savefig(root / "figures" / "privacy_utility.png", dpi=110)
    lines = [
        "",
        "## Privacy and utility",
        "",
        "![privacy-utility](figures/privacy_utility.png)",
        "",
        "| hash | inversion PSNR (dB) | room re-id top-1 | paired person AUC | navigation coverage | success |",
        "|---|---:|---:|---:|---:|---|",
    ]
    return lines + [
        f"| `{p['hash']}` | {_num(p['psnr'])} | {_num(p['reid'])} | {_num(p['paired_auc'])} | "
        f"{p['coverage']:.2f} | {'yes' if p['success'] else 'no'} |"
        for p in points
    ]


def write_report(
    root: Path,
    run_dirs: list[Path],
    privacy: str | Path | None = None,
    suite: str | None = None,
) -> Path:
    """Write ``root/report.md`` with the table, reward/length curves, positions and validations.

    Args:
        privacy: a ``privacy.json``; adds the privacy-utility plot (attack SSIM and AUC against
            navigation coverage, one point per hash).
        suite: an evaluation suite the runs went through (``suite_<name>.json``); adds its
            per-hash and per-run tables.
    """
    rows = [_run_row(d) for d in run_dirs]
    position_figures = _figures(root, run_dirs, rows)
    wall = read_json(root, "timing.json").get("wall_time_s", float("nan")) / 60
    lines = [
        f"# Experiment `{root.name}`",
        "",
        f"Wall time of the whole experiment: {wall:.1f} min. Coverage: mean fraction of the loop driven "
        "forward over the validation starts; laps: starts that completed a lap; success: every start "
        "laps with max |cte| <= 0.2 m and no collision (thesis §4.5). These columns drive the "
        "run's `env` room (8 starts): for runs trained in `rooms` of the train split that room "
        "is not one they trained in. Runs that validated report their `best_model.zip`.",
        "",
        "| run | hash | trainer | steps | wall (min) | final mean reward | coverage | laps | max abs cte (m) | success |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---|",
    ]
    for r in rows:
        trainer = r["algo"] + (f", {r['rooms']} rooms" if r["rooms"] else "")
        lines.append(
            f"| {r['run']} | `{r['hash']}` | {trainer} | {r['steps']} | {r['wall_min']:.1f} | {r['final_reward']:.1f} | "
            f"{r['coverage']:.2f} | {r['laps']} | {r['max_cte']:.2f} | {'yes' if r['success'] else 'no'} |"
        )
    lines += [
        "",
        "## Training",
        "",
        "![rewards](figures/rewards.png)",
        "",
        "![lengths](figures/lengths.png)",
        "",
    ]
    lines += ["## Positions visited during training", ""]
    lines += [f"![{name}](figures/{name})" for name in position_figures]
    lines += ["", "## Validation trajectories", ""]
    lines += [
        f"![{d.name}]({d.relative_to(root)}/validation.png)"
        for d in run_dirs
        if (d / "validation.png").exists()
    ]
    if suite is not None:
        lines += ["", *suite_tables(run_dirs, suite)]
    if privacy is not None:
        lines += _privacy_section(root, run_dirs, privacy)
    (root / "results.json").write_text(json.dumps(rows, indent=2, default=float) + "\n")
    report = root / "report.md"
    report.write_text("\n".join(lines) + "\n")
    return report
