"""privnav: privacy-preserving visual robot navigation.

Hashes (``privnav.hashes``) turn camera frames into (min, max) histograms an analogue camera
could compute; ``privnav.sim`` and ``privnav.envs`` give a MuJoCo room with a closed-loop track;
``privnav.training.train`` and ``privnav.evaluation.evaluate`` teach and check a PPO driver that sees only hashes.
"""

from __future__ import annotations

import os

# privnav's BLAS calls are tiny (grey conversion, resizing); OpenBLAS's spinning worker threads
# then only steal the cores that rendering and the PPO update need. Measured: two concurrent
# raw-64x64 trainings ran at 106 steps/s in total with OpenBLAS threads, 250 without. Takes effect
# only if numpy is not imported yet; set OPENBLAS_NUM_THREADS yourself to choose otherwise.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

__version__ = "0.1.0"


def _silence_gym_notice() -> None:
    """Keep the old ``gym`` package's "unmaintained" notice out of privnav's output.

    Stable-Baselines3 imports ``gym`` whenever it is installed (privnav's dev extra installs it
    for the gym-donkeycar test), and ``gym`` then prints a four-line notice to stderr from the
    ``gym_notices`` package, in every training log and command. That package exists only to
    hold these notices; emptying its table before ``gym`` is imported removes the print and
    nothing else.
    """
    try:
        from gym_notices import notices
    except ImportError:  # gym not installed: nothing to silence
        return
    notices.notices.clear()


_silence_gym_notice()
