"""The route driven, drawn on the room's top view."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from privnav.navigation.map import NetworkMap
from privnav.navigation.mapping import make_network_env, reset_options


def draw_route(network_map: NetworkMap, result: Mapping[str, Any], path: str | Path) -> Path:
    """The room's top view with the route driven (magenta) and the goal, as a PNG."""
    from PIL import Image, ImageDraw

    env = make_network_env(network_map.hash, network_map.room)
    try:
        env.reset(
            options=reset_options(network_map.room, edge=result["start"][0], s_m=result["start"][1])
        )
        sim = env.unwrapped.sim
        trail = np.asarray(result["trail"], np.float64)
        if len(trail) > 1:  # the car where it stopped
            (x0, y0), (x1, y1) = trail[-2], trail[-1]
            sim.set_car_pose(float(x1), float(y1), math.atan2(y1 - y0, x1 - x0))
        image = sim.render_top(trail)
        network = env.unwrapped.network
        goal = network_map.place(result["goal"])
        gx, gy, _ = network.edges[goal.edge].pose_at(goal.s_m)
        rows, cols = sim.top_view_pixels(np.array([[gx, gy]]))
        picture = Image.fromarray(image)
        draw = ImageDraw.Draw(picture)
        r, c = int(rows[0]), int(cols[0])
        draw.ellipse([c - 7, r - 7, c + 7, r + 7], outline=(0, 230, 255), width=3)
        draw.text((c + 9, r - 6), goal.name, fill=(0, 230, 255))
        verdict = "success" if result["success"] else "failed"
        draw.text(
            (8, 8),
            f"to {goal.name}: {verdict}, {result['time_s']} s, via {' > '.join(result['driven'])}",
            fill=(255, 255, 255),
        )
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        picture.save(path)
        return path
    finally:
        env.close()
