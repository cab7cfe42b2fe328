"""privnav: privacy-preserving visual robot navigation.

Hashes (``privnav.hashes``) turn camera frames into (min, max) histograms an analogue camera
could compute; ``privnav.sim`` and ``privnav.envs`` give a MuJoCo room with a closed-loop track;
``privnav.train`` and ``privnav.evaluate`` teach and check a PPO driver that sees only hashes.
"""

from __future__ import annotations

__version__ = "0.1.0"
