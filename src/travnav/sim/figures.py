"""PNG figures of a run, after the paper's: the camera image with the detections (traversable
orange, untraversable red), the bird's-eye view of the segmented LiDAR points, and the costmap
without and with the action-aware layer with the planned and driven paths.

The map figures are drawn with matplotlib's object API (a ``Figure`` on an Agg canvas: no
pyplot state, headless) so they get axes in metres, a legend and a readable TrueType font; the
camera figure stays a PIL drawing at the image's own pixels, labelled with matplotlib's
DejaVu Sans. Every caption is derived from the run it shows, so a figure never contradicts
report.json: "no path" only when no path was found.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image, ImageDraw

from travnav.costmap.grid import Costmap2D
from travnav.costmap.render import COLOURS, costmap_to_rgb, label_font
from travnav.sim.loop import RunResult, Snapshot

ORANGE = (255, 140, 0)
RED = (220, 20, 20)
BLUE = (30, 80, 230)
FIRST_PLAN = "#ff9f1c"
LAST_PLAN = "#c800c8"
DRIVEN = "#0050ff"


def camera_figure(snap: Snapshot, attributes: Mapping[str, bool], path: Path) -> Path:
    """The camera image with one box per detection, labelled (traversable orange, else red)."""
    img = Image.fromarray(snap.rgb).resize((snap.rgb.shape[1] * 2, snap.rgb.shape[0] * 2),
                                           Image.Resampling.NEAREST)
    d = ImageDraw.Draw(img)
    font = label_font(15)
    for det in snap.detections:
        col = ORANGE if attributes.get(det.label, False) else RED
        x0, y0, x1, y1 = (2 * v for v in det.xyxy)
        d.rectangle([x0, y0, x1, y1], outline=col, width=3)
        text = f"{det.label} {det.score:.2f}"
        ty = y0 - 20 if y0 > 20 else y0 + 4
        box = d.textbbox((x0 + 4, ty), text, font=font)
        d.rectangle(box, fill=(255, 255, 255))
        d.text((x0 + 4, ty), text, fill=col, font=font)
    img.save(path)
    return path


def _to_px(cm: Costmap2D, xy: np.ndarray, scale: int) -> list[tuple[float, float]]:
    """World (x, y) -> pixel (col, row) of costmap_to_rgb's picture scaled by ``scale``."""
    xy = np.atleast_2d(np.asarray(xy, dtype=float))
    col = (xy[:, 0] - cm.origin_x) / cm.resolution * scale
    row = (cm.size_y - (xy[:, 1] - cm.origin_y) / cm.resolution) * scale
    return list(zip(col.tolist(), row.tolist(), strict=True))


def _figure(cm: Costmap2D, width_in: float = 7.5) -> tuple[Any, Any]:
    """A matplotlib Figure (Agg canvas) with one axes in metres spanning ``cm``."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    w_m, h_m = cm.size_x * cm.resolution, cm.size_y * cm.resolution
    aspect = h_m / w_m if w_m > 0 else 1.0
    fig = Figure(figsize=(width_in, max(2.5, min(12.0, width_in * aspect * 0.8 + 1.6))),
                 dpi=110)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    ax.set_xlabel("x [m] (map frame)")
    ax.set_ylabel("y [m]")
    return fig, ax


def _extent(cm: Costmap2D) -> tuple[float, float, float, float]:
    return (cm.origin_x, cm.origin_x + cm.size_x * cm.resolution,
            cm.origin_y, cm.origin_y + cm.size_y * cm.resolution)


def _save(fig: Any, path: Path) -> Path:
    fig.savefig(path, bbox_inches="tight")
    return path


def outcome_text(run: RunResult) -> str:
    """The run's outcome in words, from the same fields report.json carries."""
    if run.reached_goal:
        text = "reached the goal"
    elif run.path_found:
        text = "path found, goal not reached"
        if run.gave_up:
            text += f" (gave up: {run.gave_up})"
    else:
        text = "no path" + (f" ({run.gave_up})" if run.gave_up else "")
    if run.collisions:
        text += f", {run.collisions} collision{'s' if run.collisions != 1 else ''}"
    return text


def _colour(name: str) -> tuple[float, float, float]:
    r, g, b = COLOURS[name]
    return (r / 255, g / 255, b / 255)


def costmap_figure(run: RunResult, goal: tuple[float, float], path: Path) -> Path:
    """The run's final costmap (cleared cells green) in metres, with the last plan (magenta),
    the first plan when it differs (orange, dashed), the driven path (blue) and start/goal,
    a legend for each and a title saying the run's outcome."""
    return _save(costmap_plot(run, goal), path)


def costmap_plot(run: RunResult, goal: tuple[float, float]) -> Any:
    """The matplotlib Figure of :func:`costmap_figure` (for inspection in tests)."""
    from matplotlib.patches import Patch

    cm = run.final_costmap
    if cm is None:
        raise ValueError("costmap_figure needs a run with a final costmap")
    cleared = run.final_cleared if run.mode == "action_aware" else None
    fig, ax = _figure(cm)
    ax.imshow(costmap_to_rgb(cm, cleared), extent=_extent(cm), origin="upper",
              interpolation="nearest")
    handles: list[Any] = []
    first, last = run.first_plan, run.last_plan
    if first is not None and len(first) > 1 and (
            last is None or first.shape != last.shape or not np.allclose(first, last)):
        (h,) = ax.plot(first[:, 0], first[:, 1], "--", color=FIRST_PLAN, lw=1.6,
                       label="first plan")
        handles.append(h)
    if last is not None and len(last) > 1:
        (h,) = ax.plot(last[:, 0], last[:, 1], "-", color=LAST_PLAN, lw=1.6,
                       label="planned path (last plan)")
        handles.append(h)
    traj = np.array([p[:2] for p in run.trajectory], dtype=float).reshape(-1, 2)
    if len(traj) > 1:
        # the length report.json gives (backing up included), not one recomputed here
        length = "" if run.path_length_m is None else f" ({run.path_length_m:.2f} m)"
        (h,) = ax.plot(traj[:, 0], traj[:, 1], "-", color=DRIVEN, lw=3.0, alpha=0.8,
                       label=f"driven path{length}")
        handles.append(h)
    if run.contacts:
        cx = [float(c["x"]) for c in run.contacts]
        cy = [float(c["y"]) for c in run.contacts]
        (h,) = ax.plot(cx, cy, "X", ms=12, color="#ffd000", mec="black", mew=1.2, zorder=6,
                       label=f"contact ({len(run.contacts)})")
        handles.append(h)
    if len(traj):
        (h,) = ax.plot(traj[0, 0], traj[0, 1], "o", ms=10, mfc="none", mec="#00a000", mew=2.5,
                       label="start")
        handles.append(h)
    (h,) = ax.plot(goal[0], goal[1], "*", ms=15, color="#e00000", mec="black", mew=0.8,
                   label="goal")
    handles.append(h)
    cells = [Patch(fc=_colour("lethal"), label="lethal"),
             Patch(fc=_colour("inscribed"), label="inscribed"),
             Patch(fc=_colour("inflated_high"), label="inflated"),
             Patch(fc=_colour("unknown"), ec="0.5", label="unknown")]
    if cleared is not None:
        cells.append(Patch(fc=_colour("cleared"), label="cleared (traversable)"))
    ax.legend(handles=handles + cells, loc="upper left", bbox_to_anchor=(1.01, 1.0),
              fontsize=9, frameon=False)
    label = "action-aware" if run.mode == "action_aware" else "baseline (no action-aware layer)"
    ax.set_title(f"{label}: {outcome_text(run)}", fontsize=11)
    return fig


def birdseye_figure(snap: Snapshot, cm: Costmap2D, path: Path) -> Path:
    """The segmented points of one frame over the map's occupied cells, seen from above, in
    metres; the legend counts each class, so a class with no points says 0."""
    return _save(birdseye_plot(snap, cm), path)


def birdseye_plot(snap: Snapshot, cm: Costmap2D) -> Any:
    """The matplotlib Figure of :func:`birdseye_figure`."""
    fig, ax = _figure(cm)
    occ = (cm.data[::-1] >= 254)
    base = np.full((*occ.shape, 3), 255, np.uint8)
    base[occ] = (215, 215, 215)
    ax.imshow(base, extent=_extent(cm), origin="upper", interpolation="nearest")
    pts = np.asarray(snap.points_world, dtype=float)
    pts = pts.reshape(len(pts), -1) if pts.size else np.zeros((0, 2))
    trav = np.asarray(snap.traversable, dtype=bool).reshape(-1)
    # a Snapshot that also keeps the untraversable mask gets three classes; one without it
    # (the loop's today) shows every other hit as untraversable, as the costmap treats it
    untrav_mask = getattr(snap, "untraversable", None)
    if untrav_mask is not None:
        untrav = np.asarray(untrav_mask, dtype=bool).reshape(-1) & ~trav
        other = ~trav & ~untrav
        ax.scatter(pts[other, 0], pts[other, 1], s=9, color="0.45",
                   label=f"other hits ({int(other.sum())})", zorder=3)
        blue_label = f"untraversable ({int(untrav.sum())})"
    else:
        untrav = ~trav
        blue_label = f"untraversable / other hits ({int(untrav.sum())})"
    ax.scatter(pts[untrav, 0], pts[untrav, 1], s=9, color=np.array(BLUE) / 255,
               label=blue_label, zorder=3)
    ax.scatter(pts[trav, 0], pts[trav, 1], s=9, color=np.array(RED) / 255,
               label=f"traversable ({int(trav.sum())})", zorder=4)
    ax.plot(snap.pose[0], snap.pose[1], "o", ms=11, mfc="none", mec="black", mew=2,
            label="robot", zorder=5)
    ax.plot(*_heading(snap.pose), "-", color="black", lw=2, zorder=5)
    ax.plot([], [], "s", color="0.84", label="static map: occupied")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, frameon=False)
    ax.set_title("segmented LiDAR points (one frame)", fontsize=11)
    return fig


def _heading(pose: tuple[float, float, float], length: float = 0.4) -> tuple[list, list]:
    x, y, yaw = pose
    return [x, x + length * np.cos(yaw)], [y, y + length * np.sin(yaw)]


def write_figures(out: Path, runs: Mapping[str, RunResult], attributes: Mapping[str, bool],
                  goal: tuple[float, float]) -> list[Path]:
    """All figures of a scenario's two runs into ``out``; returns the files written."""
    out.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    aa = runs.get("action_aware")
    if aa is not None and aa.snapshot is not None:
        files.append(camera_figure(aa.snapshot, attributes, out / "camera_detections.png"))
        if aa.final_costmap is not None:
            files.append(birdseye_figure(aa.snapshot, aa.final_costmap,
                                         out / "birdseye_points.png"))
    for mode, run in runs.items():
        if run.final_costmap is not None:
            files.append(costmap_figure(run, goal, out / f"costmap_{mode}.png"))
    return files
