"""Per-frame cost of the perception -> costmap path: project + segment + update + inflate.

Frames: (a) a 720-beam 2D scan and (b) a 128-beam 3D LiDAR frame of 262,144 points, on a
2000 x 2000 map (100 m x 100 m at 0.05 m) with 5 detections in a 640x480 image. Beside each
stage's median it prints the *memory bound*: the time numpy needs just to read the frame's
points once (``points.sum()``), so the ratio says how close to that floor we are. A last row
times projection + segmentation alone at 1e6 points against the same floor.

    python benchmarks/costmap_update.py [--frames N] [--quick]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable

import numba
import numpy as np
from rich.console import Console
from rich.table import Table

from travnav.costmap import Costmap2D, CostmapConfig, LayeredCostmap
from travnav.geometry import (
    PinholeCamera,
    apply_transform,
    camera_extrinsic,
    project,
    transform_from_xyz_rpy,
)
from travnav.perception import Detection
from travnav.segmentation import segment

RES = 0.05
SIZE = 2000


def building_map(rng: np.random.Generator) -> Costmap2D:
    """Rooms of 5 m with 0.1 m walls and 1 m doorways, like nav2's planner benchmark maps."""
    data = np.zeros((SIZE, SIZE), np.uint8)
    step = int(5.0 / RES)
    for k in range(0, SIZE, step):
        data[k:k + 2, :] = 254
        data[:, k:k + 2] = 254
    for k in range(0, SIZE, step):
        for j in range(step // 2, SIZE, step):
            data[k:k + 2, j - 10:j + 10] = 0
            data[j - 10:j + 10, k:k + 2] = 0
    data[rng.random(data.shape) < 0.002] = 254
    return Costmap2D(data, RES)


def scan_2d(rng: np.random.Generator, n: int = 720) -> np.ndarray:
    ang = np.linspace(-np.pi, np.pi, n, endpoint=False)
    r = rng.uniform(0.5, 6.0, n)
    return np.stack([r * np.cos(ang), r * np.sin(ang), np.zeros(n)], axis=1)


def lidar_frame(static: Costmap2D, T_map_lidar: np.ndarray, beams: int = 128,
                columns: int = 2048, max_range: float = 20.0,
                ceiling: float = 3.0) -> np.ndarray:
    """A 128-beam frame cast into the map (walls from the map, a floor at z = 0 and a
    ceiling), in the LiDAR frame: what a real frame in this building looks like."""
    az = np.linspace(-np.pi, np.pi, columns, endpoint=False)
    yaw = math.atan2(T_map_lidar[1, 0], T_map_lidar[0, 0])
    ox, oy, oz = T_map_lidar[:3, 3]
    steps = np.arange(1, int(max_range / RES)) * RES
    wx = ox + np.cos(az + yaw)[:, None] * steps[None, :]
    wy = oy + np.sin(az + yaw)[:, None] * steps[None, :]
    mx, my, inside = static.world_to_map_array(np.stack([wx.ravel(), wy.ravel()], 1))
    wall = np.zeros(mx.shape, bool)
    wall[inside] = static.data[my[inside], mx[inside]] == 254
    wall = wall.reshape(wx.shape)
    first = np.where(wall.any(axis=1), wall.argmax(axis=1), len(steps) - 1)
    d_wall = steps[first]
    el = np.deg2rad(np.linspace(-22.5, 22.5, beams))[:, None]
    tan_el = np.tan(el)
    with np.errstate(divide="ignore"):
        d_floor = np.where(tan_el < 0, oz / -tan_el, np.inf)
        d_ceil = np.where(tan_el > 0, (ceiling - oz) / tan_el, np.inf)
    d = np.minimum(np.minimum(d_wall[None, :], d_floor), d_ceil)
    pts = np.stack([d * np.cos(az)[None, :], d * np.sin(az)[None, :],
                    d * tan_el * np.ones_like(az)[None, :]], axis=-1)
    return pts.reshape(-1, 3)


def cloud_3d(rng: np.random.Generator, beams: int = 128, columns: int = 2048) -> np.ndarray:
    """Worst case: uniformly random ranges, so almost no two beams end in the same cell."""
    el = np.deg2rad(np.linspace(-22.5, 22.5, beams))[:, None]
    az = np.linspace(-np.pi, np.pi, columns, endpoint=False)[None, :]
    r = rng.uniform(1.0, 20.0, (beams, columns))
    pts = np.stack([r * np.cos(el) * np.cos(az), r * np.cos(el) * np.sin(az),
                    r * np.sin(el) * np.ones_like(az)], axis=-1)
    return pts.reshape(-1, 3)


def detections(n_boxes: int, rng: np.random.Generator) -> tuple[list[Detection], dict]:
    dets, attrs = [], {}
    for i in range(n_boxes):
        label = f"object {i}"
        attrs[label] = i % 2 == 0
        dets.append(Detection(label, cx=float(rng.uniform(100, 540)),
                              cy=float(rng.uniform(100, 380)), w=float(rng.uniform(40, 200)),
                              h=float(rng.uniform(40, 200)), score=0.9))
    return dets, attrs


def median_ms(fn: Callable[[], object], repeats: int) -> float:
    fn()  # warm-up (JIT, caches)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=30, help="timed frames per case")
    parser.add_argument("--quick", action="store_true", help="fewer frames")
    args = parser.parse_args()
    frames = 5 if args.quick else args.frames
    rng = np.random.default_rng(0)
    console = Console(width=170)

    camera = PinholeCamera(fx=500.0, fy=500.0, cx=320.0, cy=240.0, width=640, height=480)
    # Camera 0.1 m ahead of and 0.2 m above the LiDAR, looking forward (REP-103 body pose).
    T_cam_lidar = camera_extrinsic(transform_from_xyz_rpy([0.1, 0.0, 0.2], [0.0, 0.0, 0.0]))
    T_map_lidar = transform_from_xyz_rpy([52.5, 47.5, 0.3], [0.0, 0.0, 0.4])
    origin = T_map_lidar[:3, 3].copy()
    static = building_map(rng)

    table = Table(title="costmap_update: per-frame medians (ms)")
    for col in ("frame", "points", "project", "segment", "to map", "update+inflate", "total",
                "Mpts/s", "read once", "total / read", "kept pts", "beam cells", "bounds cells"):
        table.add_column(col, justify="right")

    cases = [("(a) 2D scan 720", scan_2d(rng), 5),
             ("(b) 3D 128x2048", lidar_frame(static, T_map_lidar), 5),
             ("(c) 3D random ranges", cloud_3d(rng), 5)]
    summary = {}
    for name, pts, n_boxes in cases:
        dets, attrs = detections(n_boxes, rng)
        # A 2D scan lies in the sensor plane; 3D frames drop floor and ceiling returns.
        lo, hi = (-1.0, 1.0) if np.ptp(pts[:, 2]) == 0 else (0.05, 2.0)
        config = CostmapConfig(min_obstacle_height=lo, max_obstacle_height=hi)
        lc = LayeredCostmap(static, config)
        state: dict = {}

        def stage_project(pts=pts, state=state) -> None:
            state["proj"] = project(pts, camera, T_cam_lidar)

        def stage_segment(dets=dets, attrs=attrs, state=state) -> None:
            state["seg"] = segment(state["proj"], dets, attrs)

        def stage_to_map(pts=pts, state=state) -> None:
            state["world"] = apply_transform(T_map_lidar, pts)

        def stage_update(lc=lc, state=state) -> None:
            state["stats"] = lc.update(origin, state["world"], state["seg"].traversable)

        def full_frame(stages=(stage_project, stage_segment, stage_to_map, stage_update)) -> None:
            for s in stages:
                s()

        t_proj = median_ms(stage_project, frames)
        t_seg = median_ms(stage_segment, frames)
        t_map = median_ms(stage_to_map, frames)
        t_upd = median_ms(stage_update, frames)
        t_total = median_ms(full_frame, frames)
        t_read = median_ms(lambda pts=pts: pts.sum(), max(frames, 20))
        n = len(pts)
        summary[name] = t_total
        # How much raytracing the frame asks for: points that pass the height filter, and the
        # distinct end cells their beams are traced to (beams sharing a cell are traced once).
        w = state["world"]
        kept = w[(w[:, 2] >= lo) & (w[:, 2] <= hi)]
        mx, my, inside = static.world_to_map_array(kept[:, :2])
        end_cells = np.unique(my[inside] * static.size_x + mx[inside]).size
        table.add_row(name, f"{n:,}", f"{t_proj:.3f}", f"{t_seg:.3f}", f"{t_map:.3f}",
                      f"{t_upd:.3f}", f"{t_total:.3f}", f"{n / t_total / 1e3:.1f}",
                      f"{t_read:.3f}", f"{t_total / t_read:.1f}x", f"{len(kept):,}",
                      f"{end_cells:,}", f"{state['stats'].bounds.area:,}")

    # Projection + segmentation alone at 1e6 points vs the memory bound.
    million = rng.uniform(-20, 20, (1_000_000, 3))
    million[:, 0] = np.abs(million[:, 0]) + 0.5
    dets, attrs = detections(5, rng)
    t_read = median_ms(lambda: million.sum(), max(frames, 20))  # numpy: one thread
    threads = numba.get_num_threads()
    rows = {}
    for n_threads in sorted({1, threads}):
        numba.set_num_threads(n_threads)
        rows[n_threads] = median_ms(
            lambda: segment(project(million, camera, T_cam_lidar), dets, attrs), frames)
        table.add_row(f"project+segment 1e6, {n_threads} thread(s)", "1,000,000", "", "", "",
                      "", f"{rows[n_threads]:.3f}", f"{1e6 / rows[n_threads] / 1e3:.1f}",
                      f"{t_read:.3f}", f"{rows[n_threads] / t_read:.1f}x", "", "", "")
    numba.set_num_threads(threads)
    t_ps = rows[threads]
    console.print(table)
    console.print("targets: (a) < 2 ms, (b) < 50 ms, project+segment at 1e6 within 5x of read "
                  "once; (c) is a worst case without a target. (b) is cast into the map, so its "
                  "vertical beams share end cells; (c) has random ranges, so almost none do. "
                  "'read once' is numpy on one thread; project+segment uses numba's threads.")
    print(f"costmap_update: 2D {summary['(a) 2D scan 720']:.3f} ms, "
          f"3D {summary['(b) 3D 128x2048']:.3f} ms (random ranges "
          f"{summary['(c) 3D random ranges']:.3f} ms), project+segment 1e6 {t_ps / t_read:.1f}x "
          f"memory bound")


if __name__ == "__main__":
    main()
