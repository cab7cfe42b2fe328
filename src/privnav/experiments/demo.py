"""The README's main job: the shipped driver maps a room it never saw and drives to two named
places from hashes; beside it, in a process of its own, the start of the thesis's smallest
experiment (PPO on line hashes) end to end.

Everything goes into one report, ``OUT/report.md``. Running it again skips what is done: the
map, the routes and the PPO run are kept and reused.
"""

from __future__ import annotations

import concurrent.futures
import json
import re
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

DEMO_CONFIG = "configs/demo.yaml"
"""The thesis run's experiment (a short PPO training on ``hline`` in the default room)."""


@dataclass(frozen=True)
class DemoRoute:
    """The demo's drive: a test room and the places to reach, one after the other."""

    room: int = 2000001
    """A test-split room: no training, tuning or choice used it."""
    start: tuple[str, float] = ("loop-a", 5.0)
    """Where the car starts (edge, metres along it)."""
    goals: tuple[str, ...] = ("table", "desk")
    """Reached in turn, each drive starting where the last one stopped."""


def navigation_demo(
    out: Path,
    driver: str | Path,
    route: DemoRoute = DemoRoute(),
    report: Callable[[str], None] = print,
) -> list[dict[str, Any]]:
    """Map ``route.room`` with ``driver``'s recipe and drive to each goal in turn.

    Writes ``out/map.npz`` and, per goal, ``out/<k>-to-<goal>.json`` and ``.png`` (the top
    view with the route driven); the navigator's spoken decisions go to ``report``.

    Returns:
        Each drive's result (kept files are read back instead of driven again).
    """
    from privnav.config import to_mapping
    from privnav.driver import load_driver
    from privnav.navigation import (
        build_network_map,
        draw_route,
        load_network_map,
        navigate,
        save_network_map,
    )
    from privnav.training.runs import load_run_config

    loaded = load_driver(driver)
    settings = loaded.settings
    out.mkdir(parents=True, exist_ok=True)
    map_file = out / "map.npz"
    if map_file.is_file():
        network_map = load_network_map(map_file)
    else:
        sides = settings.map_sides
        report(
            f"mapping test room {route.room} with {loaded.name}'s hash: the expert drives every "
            f"edge{' and side passes' if sides else ''} once (about half a minute)"
        )
        started = time.time()
        room = {**to_mapping(load_run_config(loaded.members[0]).env), "room": route.room}
        network_map = build_network_map(loaded.hash, room, side_m=sides)
        save_network_map(network_map, map_file)
        report(
            f"wrote {map_file}: {len(network_map.s_m)} frames of hashes, no pixel; places "
            f"{', '.join(p.name for p in network_map.places)} ({time.time() - started:.0f} s)"
        )
    results = []
    start = route.start
    for k, goal in enumerate(route.goals, 1):
        stem = out / f"{k}-to-{goal}"
        if stem.with_suffix(".json").is_file():
            result = json.loads(stem.with_suffix(".json").read_text())
        else:
            report(f"driving {loaded.name} from {start[0]} at {start[1]:.1f} m to the {goal}:")
            said: list[str] = []

            def say(step: int, decision: Any, said: list[str] = said) -> None:
                line = f"[{step / 15:5.1f} s] on {decision.edge} at {decision.s_m:4.1f} m: "
                said.append(line + decision.announcement)
                report("  navigator " + said[-1])

            result = navigate(
                list(loaded.members),
                network_map,
                goal,
                start=start,
                options=settings.drive_options(),
                on_decision=say,
            )
            result["said"] = said
            draw_route(network_map, result, stem.with_suffix(".png"))
            result.pop("trail")
            stem.with_suffix(".json").write_text(json.dumps(result, indent=2) + "\n")
            verdict = "reached" if result["success"] else "NOT reached"
            report(
                f"{goal} {verdict}: stopped {result['distance_to_goal_m']} m from it after "
                f"{result['time_s']} s via {' > '.join(result['driven'])}; max |cte| "
                f"{result['max_abs_cte_m']} m; wrote {stem.with_suffix('.png')}"
            )
        results.append({**result, "picture": f"{stem.name}.png"})
        start = (result["ended_on"][0], float(result["ended_on"][1]))
    return results


def _navigation_section(
    results: Sequence[Mapping[str, Any]], driver: str | Path, route: DemoRoute, folder: str
) -> list[str]:
    lines = [
        "## Navigation: the shipped driver in a room it never saw",
        "",
        f"`{driver}` mapped test room {route.room} (no training, tuning or choice used it) "
        "from hashes alone, then drove to each place in turn, the navigator localising the car "
        "on its map of hashes, planning and commanding each junction.",
        "",
        "| to | reached | stopped from it (m) | time (s) | route driven | max abs cte (m) |",
        "|---|---|---:|---:|---|---:|",
    ]
    for r in results:
        lines.append(
            f"| {r['goal']} | {'yes' if r['success'] else 'no'} | {r['distance_to_goal_m']} | "
            f"{r['time_s']} | {' > '.join(r['driven'])} | {r['max_abs_cte_m']} |"
        )
    for r in results:
        lines += ["", f"![to {r['goal']}]({folder}/{r['picture']})", "", "The navigator said:", ""]
        lines += [f"- {line}" for line in r.get("said", [])]
    return lines


def _thesis_intro(steps: int, evaluation: Mapping[str, Any]) -> str:
    """What the thesis run reached, from its ``eval.json``."""
    laps, starts = evaluation["laps_completed"], evaluation["n_starts"]
    reached = (
        f"PPO trained for {steps:,} steps lapped {laps} of {starts} starts (mean coverage "
        f"{evaluation['mean_coverage']:.2f} of the loop)."
    )
    if laps == starts:
        return reached
    return (
        f"{reached} With SB3's PPO defaults the run lapped every start at a checkpoint between "
        "24,000 and 32,000 steps on two of three seeds, and at none up to 40,960 on the third "
        "(docs/benchmarks.md); `privnav experiment configs/thesis.yaml` trains the thesis's runs "
        "to the lap."
    )


def _prefixed(prefix: str, text: str) -> str:
    """Every line of ``text`` after ``prefix``."""
    return "\n".join(prefix + line for line in text.splitlines())


def run_demo(
    out: str | Path = "runs/demo",
    config: str | Path = DEMO_CONFIG,
    steps: int | None = None,
    report: Callable[[str], None] = print,
    driver: str | Path | None = None,
    route: DemoRoute = DemoRoute(),
) -> Path:
    """The shipped driver's drives and the hash pictures while the thesis run trains beside
    them; one report.

    Args:
        out: the demo's folder: ``navigation/``, ``pictures/``, ``thesis/`` and ``report.md``.
        config: the thesis run's experiment YAML.
        steps: its training steps instead of the config's.
        report: receives progress lines.
        driver: the driver that navigates (default: the shipped one, ``models/colour-grid``).
        route: the room and the places it drives to.

    Returns:
        ``out``, which holds ``report.md``.
    """
    from privnav.driver import checkout_path, shipped_driver
    from privnav.experiments.experiment import load_experiment, run_experiment
    from privnav.figures.pictures import hash_pictures, sample_image_path, track_pictures
    from privnav.training.runs import read_json

    out = Path(out)
    driver = driver if driver is not None else shipped_driver()
    experiment = load_experiment(checkout_path(config), [f"steps={steps}"] if steps else [])
    report(
        f"the thesis run trains in the background: PPO on {experiment.runs[0].hash} in the "
        f"default room, {experiment.steps:,} steps"
    )
    # the training runs in a process of its own, so it overlaps the drives (one core's work)
    with concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="thesis") as pool:
        thesis_run = pool.submit(
            run_experiment, experiment, out, lambda text: report(_prefixed("thesis run | ", text))
        )
        results = navigation_demo(out / "navigation", driver, route, report)
        pictures = out / "pictures"
        sample = sample_image_path()
        written = hash_pictures(
            sample, "hvline:regions=2", pictures / "sample_hvline.png", (1, 4, 16)
        )
        written += hash_pictures(sample, "random-lines", pictures / "sample_random_lines.png")
        written += track_pictures(pictures / "track", hashes=("hline",))
        report(f"wrote {len(written)} pictures of hashes and the room under {pictures}")
        if not thesis_run.done():
            report("waiting for the thesis run")
        root = thesis_run.result()
    thesis = (root / "report.md").read_text().partition("\n")[2]  # less its title
    # its links are relative to its own folder, its headings a level down
    thesis = re.sub(r"\]\((?!https?:)", f"]({root.relative_to(out)}/", thesis)
    thesis = re.sub(r"^(#+) ", r"#\1 ", thesis, flags=re.M)
    lines = ["# privnav demo", ""]
    lines += _navigation_section(results, driver, route, "navigation")
    lines += [
        "",
        "## The thesis's smallest experiment",
        "",
        _thesis_intro(
            experiment.steps,
            read_json(root / f"{experiment.runs[0].name}-s{experiment.seeds[0]}", "eval.json"),
        ),
        thesis,
    ]
    lines += ["", "Pictures of the hashes and the room: `pictures/`."]
    (out / "report.md").write_text("\n".join(lines) + "\n")
    return out
