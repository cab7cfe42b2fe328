"""The whole on-car loop a frame, split by part, on one core: the camera's hash
(:class:`~privnav.deploy.HashCamera`), the navigator (:class:`~privnav.deploy.NavigatorPart`) and
the pilot (:class:`~privnav.deploy.HashPilot` on the exported driver, the map's steering
blended). Target: <= 3 ms a frame.

    python benchmarks/car_loop.py [--driver models/colour-grid] [--room 2000048] [--frames 400]

It maps a test room with the driver's hash (the privileged expert, side passes at the driver's
``map_side_m``), exports the driver to ONNX, and renders the RGB frames of the expert driving
the room's edges (held in memory to be timed, never written). Each frame then goes through the
car's parts in the order a donkeycar ``Vehicle`` runs them, each part timed on its own. The
process is pinned to one core, with numpy's BLAS and onnxruntime on one thread. Prints the
median and the 95th percentile of each part and of the whole loop, in ms.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import tempfile
import time
from pathlib import Path

for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")
os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402  (after the thread settings it must not start before)

REPO = Path(__file__).resolve().parents[1]


def host() -> str:
    """The CPU's model and caches as ``lscpu`` names them (the pilot's 14 MB of weights fit
    some last-level caches, not others); "an unknown CPU" where it cannot tell."""
    try:
        lines = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return "an unknown CPU"
    fields = dict(line.split(":", 1) for line in lines.splitlines() if ":" in line)
    named = [f"{key} {fields[key].strip()}" for key in ("L2 cache", "L3 cache") if key in fields]
    return ", ".join([fields.get("Model name", "an unknown CPU").strip(), *named])


def expert_frames(hash: str, room: dict[str, int], frames: int) -> list[np.ndarray]:
    """RGB camera frames of the route expert driving ``room``'s edges, one after another."""
    from privnav.navigation.mapping import make_network_env, reset_options

    env = make_network_env(hash, room, max_steps=5000, frame_stack=1)
    try:
        network = env.unwrapped.network
        out: list[np.ndarray] = []
        for k, name in enumerate(network.edges):
            route = [name, *network.edges[name].successors[:1]]
            _, info = env.reset(seed=k, options=reset_options(room, route=route, s_m=0.0))
            expert = env.unwrapped.route_expert(0.35, 0.6, 0.0)
            while len(out) < frames:
                out.append(env.unwrapped.sim.render_camera().copy())
                _, _, terminated, truncated, info = env.step(expert.act(info["pos"], info["yaw"]))
                if terminated or truncated or env.unwrapped.tracker.junctions_passed:
                    break
            if len(out) >= frames:
                break
        return out
    finally:
        env.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--driver", default=str(REPO / "models" / "colour-grid"), help="a driver folder"
    )
    parser.add_argument("--room", type=int, default=2000048, help="a test room (default: 2000048)")
    parser.add_argument("--frames", type=int, default=400, help="frames timed (default: 400)")
    parser.add_argument("--core", type=int, default=0, help="the core to pin to (default: 0)")
    args = parser.parse_args()
    if args.frames < 50:
        parser.error(f"--frames must be >= 50; got {args.frames}")
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {args.core})

    import torch

    torch.set_num_threads(1)
    from privnav.deploy import HashCamera, HashPilot, NavigatorPart, export_driver
    from privnav.driver import load_driver
    from privnav.navigation.map import save_network_map
    from privnav.navigation.mapping import build_network_map

    driver = load_driver(args.driver)
    settings = driver.settings
    room = {"room": args.room}
    with tempfile.TemporaryDirectory() as tmp:
        onnx = export_driver(driver, Path(tmp) / "driver.onnx")
        hash_spec = HashCamera(onnx).hash.spec
        side = (settings.map_side_m, -settings.map_side_m) if settings.map_side_m else ()
        map_path = save_network_map(
            build_network_map(hash_spec, room, side_m=side), Path(tmp) / "map.npz"
        )
        frames = expert_frames(hash_spec, room, args.frames + 20)
        camera = HashCamera(onnx)
        navigator = NavigatorPart(map_path, policy=onnx)
        goal = navigator.map.places[-1].name
        pilot = HashPilot(onnx, threads=1, from_hash=True)
        parts = ("hash", "navigator", "pilot")
        times: dict[str, list[float]] = {name: [] for name in (*parts, "loop")}
        for i, frame in enumerate(frames):
            t0 = time.perf_counter()
            hashed = camera.run(frame)
            t1 = time.perf_counter()
            command, prior, _, _, _ = navigator.run(hashed, goal)
            t2 = time.perf_counter()
            pilot.run(hashed, command, prior, False)  # timed as if driving on after arrival
            t3 = time.perf_counter()
            if i >= 20:  # warm-up: onnxruntime's first runs, the navigator's first belief
                for name, span in zip(times, (t1 - t0, t2 - t1, t3 - t2, t3 - t0), strict=True):
                    times[name].append(span * 1e3)
    mirrored = " (each with its mirror)" if settings.symmetric else ""
    print(
        f"car loop, {args.frames} frames of room {args.room}, one core: {hash_spec} on "
        f"{frames[0].shape[0]}x{frames[0].shape[1]} RGB; {len(driver.members)} policies"
        f"{mirrored} a frame; "
        f"map of {len(navigator.map.hashes)} frames, goal {goal!r}; on {host()}"
    )
    print("| part | median ms | p95 ms |")
    print("|---|---:|---:|")
    for name, values in times.items():
        print(f"| {name} | {np.median(values):.2f} | {np.percentile(values, 95):.2f} |")
    total = float(np.median(times["loop"]))
    print(f"target <= 3 ms a frame: {'met' if total <= 3.0 else 'not met'} ({total:.2f} ms)")


if __name__ == "__main__":
    main()
