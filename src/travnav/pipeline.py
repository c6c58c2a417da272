"""The per-frame glue of the paper's Algorithm 1: image + scan -> detections -> projection ->
segmentation -> costmap update, and planning on the result.

It depends only on the stage interfaces (Detector, ParseResult, PinholeCamera, LayeredCostmap),
so the simulator and (later) ROS bag replay drive the same code. The detections of a frame are
applied to the scan taken with that frame's image, never to another scan.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.ndimage import binary_dilation, binary_erosion

from travnav.costmap import LayeredCostmap, UpdateStats
from travnav.errors import InputError
from travnav.geometry import PinholeCamera, Projection, apply_transform, project
from travnav.instruction.types import ParseResult
from travnav.perception.types import Detection, Detector
from travnav.planning import NoPath, Path, PlannerConfig, plan
from travnav.segmentation import SegmentationOptions, segment


@dataclass(frozen=True)
class FrameResult:
    """What one frame did: its detections, the per-point projection and traversability (of
    the points as given, LiDAR frame), the points in the world frame and the costmap update."""

    detections: list[Detection]
    projection: Projection
    traversable: np.ndarray
    untraversable: np.ndarray
    points_world: np.ndarray
    hit: np.ndarray
    stats: UpdateStats
    timings_ms: dict[str, float] = field(default_factory=dict)


class FramePipeline:
    """Runs detect -> project -> segment -> costmap update for one (image, scan) pair.

    ``segmentation_options`` is passed to :func:`travnav.segmentation.segment` as is (None =
    its defaults). ``parse`` is parsed once, before the first frame (Algorithm 1, line 1).
    ``avoid_margin_px`` grows the box (and mask) of every detection that is *not* a
    traversable landmark by that many pixels on each side before segmentation: a detector's
    box ends within a pixel of the object's true silhouette, and the LiDAR points on the
    object's very edge must not fall into a neighbouring traversable box (safety first).
    ``trust_margin_px`` shrinks the box (and erodes the mask) of every *traversable* detection
    by that many pixels on each side: the rim of a region is where a detector's box or mask
    is least sure, and a point there stays untraversable (a detection shrunk to nothing
    clears nothing).
    ``min_traversable_score`` drops traversable detections scoring below it before
    segmentation, so their points stay untraversable: clearing a cell needs a confident
    detection, while a detection to avoid counts at any score (0.5 by default, above Grounding
    DINO's usual 0.35 box threshold).
    """

    def __init__(self, detector: Detector, parse: ParseResult, camera: PinholeCamera,
                 T_cam_lidar: np.ndarray, costmap: LayeredCostmap,
                 segmentation_options: SegmentationOptions | None = None,
                 planner_config: PlannerConfig | None = None,
                 avoid_margin_px: float = 2.0, trust_margin_px: float = 4.0,
                 min_traversable_score: float = 0.5) -> None:
        self.detector = detector
        self.parse = parse
        self.prompts: list[str] = [lm.name for lm in parse.landmarks]
        self.attributes: Mapping[str, bool] = parse.attributes
        self.camera = camera
        self.T_cam_lidar = np.asarray(T_cam_lidar, dtype=np.float64)
        if self.T_cam_lidar.shape != (4, 4):
            raise InputError(f"FramePipeline: T_cam_lidar must be 4x4, "
                             f"got {self.T_cam_lidar.shape}")
        self.costmap = costmap
        self.segmentation_options = segmentation_options
        self.planner_config = planner_config or PlannerConfig()
        for name, value in (("avoid_margin_px", avoid_margin_px),
                            ("trust_margin_px", trust_margin_px)):
            if not (np.isfinite(value) and value >= 0):
                raise InputError(f"FramePipeline: {name} must be >= 0, got {value}")
        self.avoid_margin_px = float(avoid_margin_px)
        self.trust_margin_px = float(trust_margin_px)
        if not (np.isfinite(min_traversable_score) and 0.0 <= min_traversable_score <= 1.0):
            raise InputError(f"FramePipeline: min_traversable_score must be in [0, 1], "
                             f"got {min_traversable_score}")
        self.min_traversable_score = float(min_traversable_score)

    def process(self, image: np.ndarray, points_lidar: np.ndarray, T_world_lidar: np.ndarray,
                hit: np.ndarray | None = None) -> FrameResult:
        """Fold one frame into the costmap. ``points_lidar`` (N, 3) were measured together with
        ``image``; ``hit`` (N,) False marks no-return beams (clearing only, never traversable)."""
        t0 = time.perf_counter()
        pts = np.asarray(points_lidar, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise InputError(f"FramePipeline.process: points must be (N, 3), got {pts.shape}")
        hits = np.ones(len(pts), bool) if hit is None else np.asarray(hit, dtype=bool)
        if hits.shape != (len(pts),):
            raise InputError(f"FramePipeline.process: hit must be ({len(pts)},), got {hits.shape}")
        dets: list[Detection] = self.detector.detect(image, self.prompts) if self.prompts else []
        t1 = time.perf_counter()
        proj = project(pts, self.camera, self.T_cam_lidar)
        seg = segment(proj, self._with_margins(dets), self.attributes, self.segmentation_options)
        trav = np.asarray(seg.traversable, dtype=bool) & hits
        untrav = np.asarray(seg.untraversable, dtype=bool) & hits
        t2 = time.perf_counter()
        pts_w = apply_transform(np.asarray(T_world_lidar, dtype=np.float64), pts)
        stats = self.costmap.update(np.asarray(T_world_lidar, dtype=np.float64)[:3, 3], pts_w,
                                    trav, hit=hits)
        t3 = time.perf_counter()
        return FrameResult(detections=list(dets), projection=proj, traversable=trav,
                           untraversable=untrav, points_world=pts_w, hit=hits, stats=stats,
                           timings_ms={"detect": (t1 - t0) * 1e3, "segment": (t2 - t1) * 1e3,
                                       "costmap": (t3 - t2) * 1e3})

    def _with_margins(self, dets: list[Detection]) -> list[Detection]:
        """Drop unconfident traversable detections; grow the regions to avoid by
        avoid_margin_px and shrink the traversable ones by trust_margin_px (on every side)."""
        out = []
        for d in dets:
            traversable = self.attributes.get(d.label, False)
            if traversable and not d.score >= self.min_traversable_score:
                continue  # not confident enough to clear anything
            m = self.trust_margin_px if traversable else self.avoid_margin_px
            if m <= 0:
                out.append(d)
                continue
            r = int(np.ceil(m))
            structure = np.ones((2 * r + 1, 2 * r + 1), bool)
            if traversable:
                if d.w <= 2 * m or d.h <= 2 * m:
                    continue  # nothing of it is trusted
                mask = None if d.mask is None else binary_erosion(d.mask, structure=structure)
                out.append(replace(d, w=d.w - 2 * m, h=d.h - 2 * m, mask=mask))
            else:
                mask = None if d.mask is None else binary_dilation(d.mask, structure=structure)
                out.append(replace(d, w=d.w + 2 * m, h=d.h + 2 * m, mask=mask))
        return out

    def plan(self, start_xy: tuple[float, float], goal_xy: tuple[float, float]) -> Path | NoPath:
        """A* on the current (inflated) master costmap."""
        return plan(self.costmap.costmap, start_xy, goal_xy, self.planner_config)
