"""Benchmark: project + segment on a LiDAR-like cloud, against the memory bound.

For N points (default 1e6) and 5 / 50 detection boxes it prints the median time of
``project`` + ``segment``, points per second, and beside them the *memory bound*: the median
time numpy needs to read the points once (``points.sum()``; a copy, which reads and writes
them, is shown too), and the ratio. References in the same run: ``cv2.projectPoints`` on the
same points (projection only) and eq. 3 by numpy broadcasting of N points x M boxes.
``segment`` runs with its default options, i.e. with the safety rules (margins, score gate)
every caller gets; the check against the numpy reference turns them off (``paper()``).

    python benchmarks/projection_segmentation.py [--points 1000000] [--repeats 15]
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np

from travnav.geometry import PinholeCamera, camera_extrinsic, project, transform_from_xyz_rpy
from travnav.perception.types import Detection
from travnav.segmentation import SegmentationOptions, segment

W, H = 640, 480
GATE = SegmentationOptions(depth_gate_m=0.3)


def median_ms(fn: Callable[[], object], repeats: int) -> float:
    fn()  # warm-up (numba compile / cache load, page faults)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def lidar_cloud(n: int, rng: np.random.Generator) -> np.ndarray:
    """360-degree cloud in the REP-103 LiDAR frame: +-15 degrees elevation, 0.5..40 m, 0.1%
    NaN returns (as drivers emit for no-echo beams)."""
    az = rng.uniform(-np.pi, np.pi, n)
    el = np.deg2rad(rng.uniform(-15, 15, n))
    r = rng.uniform(0.5, 40.0, n)
    pts = np.c_[r * np.cos(el) * np.cos(az), r * np.cos(el) * np.sin(az), r * np.sin(el)]
    pts[rng.random(n) < 1e-3] = np.nan
    return pts


def boxes(m: int, rng: np.random.Generator) -> list[Detection]:
    labels = ["curtain", "chair", "door", "box"]
    return [Detection(labels[i % 4], float(rng.uniform(0, W)), float(rng.uniform(0, H)),
                      float(rng.uniform(20, 200)), float(rng.uniform(20, 200)),
                      score=float(rng.uniform(0.3, 1.0))) for i in range(m)]


def numpy_broadcast_eq3(proj, dets: list[Detection], attributes: dict) -> np.ndarray:
    """Eq. 3 by testing every point's pixel against every box at once (the O(N x M) way), with
    travnav's conservative pixel rule: a traversable box counts where it contains the whole
    pixel, an untraversable one wherever it touches it."""
    xyxy = np.array([d.xyxy for d in dets])
    trav = np.array([attributes.get(d.label) is True for d in dets])
    px = np.floor(proj.u)[:, None]
    py = np.floor(proj.v)[:, None]
    whole = ((px >= xyxy[:, 0]) & (px + 1 <= xyxy[:, 2]) & (py >= xyxy[:, 1])
             & (py + 1 <= xyxy[:, 3]))
    touch = ((px + 1 > xyxy[:, 0]) & (px < xyxy[:, 2]) & (py + 1 > xyxy[:, 1])
             & (py < xyxy[:, 3]))
    valid = proj.valid[:, None]
    return (whole & trav & valid).any(axis=1) & ~(touch & ~trav & valid).any(axis=1)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    n = args.points
    points = lidar_cloud(n, rng)
    camera = PinholeCamera(320.0, 320.0, 319.5, 239.5, width=W, height=H,
                           distortion_model="plumb_bob", D=(-0.28, 0.07, 2e-4, 2e-5, 0.0))
    fisheye = PinholeCamera(200.0, 200.0, 319.5, 239.5, width=W, height=H,
                            distortion_model="equidistant", D=(0.02, -0.006, 0.001, -2e-4))
    T_cam_lidar = camera_extrinsic(transform_from_xyz_rpy((0.1, 0.0, 0.2), (0.0, 0.05, 0.0)))
    attributes = {"curtain": True, "door": True, "chair": False}

    read_ms = median_ms(lambda: points.sum(), args.repeats)
    copy_ms = median_ms(lambda: points.copy(), args.repeats)
    proj = project(points, camera, T_cam_lidar)
    print(f"travnav project + segment, {n:,} points, {W}x{H} plumb_bob camera, "
          f"{proj.n_valid:,} in view, {proj.n_nonfinite:,} NaN")
    print(f"memory bound: read once (points.sum()) {read_ms:.2f} ms, copy {copy_ms:.2f} ms")
    print(f"{'stage':44s} {'median ms':>10s} {'Mpoints/s':>10s} {'x read':>7s} {'x copy':>7s}")

    def row(name: str, ms: float) -> None:
        print(f"{name:44s} {ms:10.2f} {n / ms / 1e3:10.1f} {ms / read_ms:7.1f} "
              f"{ms / copy_ms:7.1f}")

    row("project (plumb_bob)", median_ms(lambda: project(points, camera, T_cam_lidar),
                                         args.repeats))
    row("project (equidistant)", median_ms(lambda: project(points, fisheye, T_cam_lidar),
                                           args.repeats))
    for m in (5, 50):
        dets = boxes(m, rng)
        row(f"segment, {m} boxes", median_ms(lambda d=dets: segment(proj, d, attributes),
                                             args.repeats))
        row(f"project + segment, {m} boxes",
            median_ms(lambda d=dets: segment(project(points, camera, T_cam_lidar), d,
                                             attributes), args.repeats))
        row(f"project + segment, {m} boxes, depth gate",
            median_ms(lambda d=dets: segment(project(points, camera, T_cam_lidar), d,
                                             attributes, GATE), max(3, args.repeats // 3)))
    print("references (same points):")
    try:
        import cv2
    except ImportError:
        print("  cv2 not installed: skipped cv2.projectPoints")
    else:
        R, t = T_cam_lidar[:3, :3], T_cam_lidar[:3, 3]
        rvec, _ = cv2.Rodrigues(R)
        obj = points.reshape(-1, 1, 3)
        row("  cv2.projectPoints (projection only)",
            median_ms(lambda: cv2.projectPoints(obj, rvec, t, camera.K, np.array(camera.D)),
                      3))
    dets50 = boxes(50, rng)
    row("  numpy broadcast eq. 3, 50 boxes (segment only)",
        median_ms(lambda: numpy_broadcast_eq3(proj, dets50, attributes), 3))
    # the reference implements eq. 3 as the paper states it: compare with the safety rules off
    assert np.array_equal(numpy_broadcast_eq3(proj, dets50, attributes),
                          segment(proj, dets50, attributes, SegmentationOptions.paper())
                          .traversable)


if __name__ == "__main__":
    main()
