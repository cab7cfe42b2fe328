"""The README's main job: pictures of the hashes and the room, then a short experiment end to end."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

DEMO_CONFIG = "configs/demo.yaml"


def run_demo(
    out: str | Path = "runs/demo",
    config: str | Path = DEMO_CONFIG,
    steps: int | None = None,
    report: Callable[[str], None] = print,
) -> Path:
    """Draw the sample frame's hashes and the room, then train, validate and report ``config``.

    Args:
        out: the demo's folder (``pictures/`` and the experiment's runs and ``report.md``).
        config: the experiment YAML (default: a 40k-step hline run).
        steps: training steps instead of the config's.
        report: receives progress lines.

    Returns:
        The experiment folder, which holds ``report.md``.
    """
    from privnav.experiment import load_experiment, run_experiment
    from privnav.pictures import hash_pictures, sample_image_path, track_pictures

    out = Path(out)
    pictures = out / "pictures"
    sample = sample_image_path()
    written = hash_pictures(sample, "hvline:regions=2", pictures / "sample_hvline.png", (1, 4, 16))
    written += hash_pictures(sample, "random-lines", pictures / "sample_random_lines.png")
    written += track_pictures(pictures / "track", hashes=("hline",))
    for path in written:
        report(f"wrote {path}")
    experiment = load_experiment(config, [f"steps={steps}"] if steps else [])
    # the demo's runs go straight into `out` when it is named after the experiment
    return run_experiment(experiment, out.parent if out.name == experiment.name else out, report)
