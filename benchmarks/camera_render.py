"""Camera render cost against the image size, for the scenario schema's documented bound
(docs/scenarios.md, "Bounds"): pybullet's TinyRenderer on ``lab_curtain_1`` with the camera
resized (fx scaled with the width), next to the reference, the shipped 320 x 240 camera,
measured in the same run. Mean of ``--repeat`` renders after one warm-up.

    python benchmarks/camera_render.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import time

import yaml

from travnav.sim.scenario import MAX_IMAGE_PX, parse_scenario, scenario_path
from travnav.sim.world import SimWorld

SIZES = [(320, 240, 160.0, "reference: shipped camera"), (1024, 768, 512.0, ""),
         (2048, 1536, 1024.0, ""), (MAX_IMAGE_PX, MAX_IMAGE_PX, 1024.0, "schema limit"),
         (320, 240, 1e5, "largest focal length")]


def render_seconds(width: int, height: int, f: float, repeat: int) -> float:
    d = yaml.safe_load(scenario_path("lab_curtain_1").read_text())
    d["sensors"]["camera"].update(width=width, height=height, fx=f, fy=f,
                                  cx=(width - 1) / 2, cy=(height - 1) / 2)
    sc = parse_scenario(d, "camera_render benchmark")
    world = SimWorld(sc)
    pose = (sc.robot.start.x, sc.robot.start.y, sc.robot.start.yaw)
    world.render(pose)
    t0 = time.perf_counter()
    for _ in range(repeat):
        world.render(pose)
    return (time.perf_counter() - t0) / repeat


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    ref = None
    print(f"{'camera':>22} {'render ms':>10} {'x reference':>12}")
    for w, h, f, note in SIZES:
        dt = render_seconds(w, h, f, args.repeat)
        ref = dt if ref is None else ref
        print(f"{f'{w}x{h} fx={f:g}':>22} {dt * 1000:10.0f} {dt / ref:12.1f}  {note}")


if __name__ == "__main__":
    main()
