"""The benchmarks' robot sensors: a shipped scenario with a 720-beam LiDAR and a 640x480
camera (the intrinsics scaled with the image), so timings stand for a real robot's frames."""

from __future__ import annotations

import yaml

from travnav.sim.scenario import Scenario, parse_scenario, scenario_path


def benchmark_scenario(name: str, steps: int | None = None) -> Scenario:
    """Shipped scenario ``name`` with the benchmark sensors and, if given, a step budget."""
    data = yaml.safe_load(scenario_path(name).read_text())
    data["sensors"]["lidar"].update(beams=720)
    cam = data["sensors"]["camera"]
    scale = 640 / cam["width"]
    cam.update(width=640, height=480, fx=cam["fx"] * scale, fy=cam["fy"] * scale,
               cx=(cam["cx"] + 0.5) * scale - 0.5, cy=(cam["cy"] + 0.5) * scale - 0.5)
    if steps is not None:
        data["sim"]["max_steps"] = steps
    return parse_scenario(data, f"{name} (benchmark sensors)")
