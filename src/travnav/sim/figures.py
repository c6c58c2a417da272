"""PNG figures of a run, after the paper's: the camera image with the detections (traversable
orange, untraversable red), the bird's-eye view of the segmented LiDAR points (traversable red,
untraversable blue), and the costmap without and with the action-aware layer with the planned
and driven paths. Drawn with PIL (no matplotlib state, fast, headless)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from travnav.costmap.grid import Costmap2D
from travnav.costmap.render import costmap_to_rgb
from travnav.sim.loop import RunResult, Snapshot

ORANGE = (255, 140, 0)
RED = (220, 20, 20)
BLUE = (30, 80, 230)


def camera_figure(snap: Snapshot, attributes: Mapping[str, bool], path: Path) -> Path:
    """The camera image with one box per detection, labelled."""
    img = Image.fromarray(snap.rgb).resize((snap.rgb.shape[1] * 2, snap.rgb.shape[0] * 2),
                                           Image.Resampling.NEAREST)
    d = ImageDraw.Draw(img)
    for det in snap.detections:
        col = ORANGE if attributes.get(det.label, False) else RED
        x0, y0, x1, y1 = (2 * v for v in det.xyxy)
        d.rectangle([x0, y0, x1, y1], outline=col, width=3)
        d.text((x0 + 4, max(0, y0 - 12) if y0 > 12 else y0 + 4), f"{det.label} {det.score:.2f}",
               fill=col)
    img.save(path)
    return path


def _to_px(cm: Costmap2D, xy: np.ndarray, scale: int) -> list[tuple[float, float]]:
    """World (x, y) -> pixel (col, row) of costmap_to_rgb's picture scaled by ``scale``."""
    xy = np.atleast_2d(np.asarray(xy, dtype=float))
    col = (xy[:, 0] - cm.origin_x) / cm.resolution * scale
    row = (cm.size_y - (xy[:, 1] - cm.origin_y) / cm.resolution) * scale
    return list(zip(col.tolist(), row.tolist(), strict=True))


def costmap_figure(run: RunResult, goal: tuple[float, float], path: Path, scale: int = 4) -> Path:
    """The run's final costmap (cleared cells green) with the first plan (thin solid magenta
    line), the driven trajectory (thick blue line) and start/goal markers."""
    cm = run.final_costmap
    assert cm is not None  # write_figures draws only the runs that have one
    cleared = run.final_cleared if run.mode == "action_aware" else None
    rgb = costmap_to_rgb(cm, cleared)
    img = Image.fromarray(np.repeat(np.repeat(rgb, scale, 0), scale, 1))
    d = ImageDraw.Draw(img)
    if run.first_plan is not None and len(run.first_plan) > 1:
        d.line(_to_px(cm, run.first_plan, scale), fill=(200, 0, 200), width=2)
    traj = np.array([p[:2] for p in run.trajectory])
    if len(traj) > 1:
        d.line(_to_px(cm, traj, scale), fill=(0, 90, 255), width=4)
    for (x, y), col in ((traj[0], (0, 160, 0)), (goal, (255, 0, 0))):
        (px, py), = _to_px(cm, np.array([[x, y]]), scale)
        d.ellipse([px - 7, py - 7, px + 7, py + 7], outline=col, width=3)
    label = "action-aware" if run.mode == "action_aware" else "baseline (no action-aware layer)"
    d.text((6, 6), f"{label}: {'reached goal' if run.reached_goal else 'no path'}", fill=(0, 0, 0))
    img.save(path)
    return path


def birdseye_figure(snap: Snapshot, cm: Costmap2D, path: Path, scale: int = 4) -> Path:
    """The segmented points of one frame over the map's outline, seen from above."""
    h, w = cm.size_y * scale, cm.size_x * scale
    img = Image.new("RGB", (w, h), (255, 255, 255))
    d = ImageDraw.Draw(img)
    occ = np.repeat(np.repeat((cm.data[::-1] >= 254), scale, 0), scale, 1)
    base = np.asarray(img).copy()
    base[occ] = (215, 215, 215)
    img = Image.fromarray(base)
    d = ImageDraw.Draw(img)
    for (px, py), t in zip(_to_px(cm, snap.points_world[:, :2], scale), snap.traversable,
                           strict=True):
        d.ellipse([px - 2, py - 2, px + 2, py + 2], fill=RED if t else BLUE)
    (rx, ry), = _to_px(cm, np.array([snap.pose[:2]]), scale)
    d.ellipse([rx - 6, ry - 6, rx + 6, ry + 6], outline=(0, 0, 0), width=2)
    d.text((6, 6), "segmented LiDAR points: traversable red, untraversable blue", fill=(0, 0, 0))
    img.save(path)
    return path


def write_figures(out: Path, runs: Mapping[str, RunResult], attributes: Mapping[str, bool],
                  goal: tuple[float, float]) -> list[Path]:
    """All figures of a scenario's two runs into ``out``; returns the files written."""
    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    aa = runs.get("action_aware")
    if aa is not None and aa.snapshot is not None:
        files.append(camera_figure(aa.snapshot, attributes, out / "camera_detections.png"))
        assert aa.final_costmap is not None  # run_scenario sets it on every run
        files.append(birdseye_figure(aa.snapshot, aa.final_costmap, out / "birdseye_points.png"))
    for mode, run in runs.items():
        if run.final_costmap is not None:
            files.append(costmap_figure(run, goal, out / f"costmap_{mode}.png"))
    return files
