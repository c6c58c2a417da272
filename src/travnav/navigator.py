"""The navigator: one run of the paper's Algorithm 1, fed frame by frame.

It owns the parse (replaceable at run time), the detector, the layered costmap and the planner
settings, and knows no frame source: the simulator, a bag and a live ROS node all hand it
:class:`~travnav.frames.Frame` objects. Detector and parser are injected (build them with
``get_detector`` / ``get_parser``). The detections of a frame are applied to the scan taken
with that frame's image, never to another scan; the safety rules live in
:class:`~travnav.segmentation.SegmentationOptions`.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from travnav.costmap import LayeredCostmap, UpdateStats
from travnav.errors import InputError
from travnav.frames import Frame
from travnav.geometry import Projection, apply_transform, project
from travnav.instruction.types import InstructionParser, ParseResult
from travnav.perception.phrases import match_phrase
from travnav.perception.types import Detection, Detector
from travnav.planning import NoPath, Path, PlannerConfig, plan
from travnav.segmentation import SegmentationOptions, segment

#: The layers a new instruction resets: what they cleared was the old instruction's doing.
INSTRUCTION_LAYERS: tuple[str, ...] = ("action_aware_layer",)


@dataclass(frozen=True)
class FrameResult:
    """What one frame did: its detections, the per-point projection and traversability (of
    the frame's points, LiDAR frame), the points in the world frame and the costmap update."""

    stamp_ns: int
    detections: list[Detection]
    projection: Projection
    traversable: np.ndarray
    untraversable: np.ndarray
    points_world: np.ndarray
    hit: np.ndarray
    stats: UpdateStats
    timings_ms: dict[str, float] = field(default_factory=dict)


class Navigator:
    """detect -> project -> segment -> costmap update per frame, and A* on the result.

    ``detector`` may be None when every frame carries recorded detections (a bag).
    ``parser`` turns text into a parse for :meth:`instruct`; ``parse`` is the initial one.
    ``segmentation`` defaults to the safe rule (``SegmentationOptions()``).
    """

    def __init__(self, costmap: LayeredCostmap, detector: Detector | None = None, *,
                 parser: InstructionParser | None = None, parse: ParseResult | None = None,
                 segmentation: SegmentationOptions | None = None,
                 planner: PlannerConfig | None = None) -> None:
        if not isinstance(costmap, LayeredCostmap):
            raise InputError(f"Navigator: costmap must be a LayeredCostmap, got "
                             f"{type(costmap).__name__}")
        if detector is not None and not isinstance(detector, Detector):
            raise InputError(f"Navigator: detector must have a detect(image, prompts) method, "
                             f"got {type(detector).__name__}")
        if segmentation is not None and not isinstance(segmentation, SegmentationOptions):
            raise InputError(f"Navigator: segmentation must be SegmentationOptions, got "
                             f"{type(segmentation).__name__}")
        self.costmap = costmap
        self.detector = detector
        self.parser = parser
        self.segmentation = segmentation or SegmentationOptions()
        self.planner = planner or PlannerConfig()
        self._parse = ParseResult("")
        if parse is not None:
            self.set_parse(parse)

    # -- the instruction ------------------------------------------------------------------
    @property
    def parse(self) -> ParseResult:
        """The parse in force (empty until an instruction is given)."""
        return self._parse

    @property
    def prompts(self) -> list[str]:
        """Detector prompts: the parsed landmark names, in order."""
        return [lm.name for lm in self._parse.landmarks]

    @property
    def attributes(self) -> Mapping[str, bool]:
        return self._parse.attributes

    def set_parse(self, parse: ParseResult) -> None:
        """Replace the instruction. What the action-aware layer cleared under the previous one
        is forgotten (its evidence was judged by the old attributes)."""
        if not isinstance(parse, ParseResult):
            raise InputError(f"Navigator.set_parse: expected a ParseResult, got "
                             f"{type(parse).__name__}")
        had = bool(self._parse.landmarks) or bool(self._parse.text)
        self._parse = parse
        if had:
            self.costmap.reset(INSTRUCTION_LAYERS)

    def instruct(self, text: str) -> ParseResult:
        """Parse ``text`` with the injected parser and make it the instruction in force."""
        if self.parser is None:
            raise InputError("Navigator.instruct: no parser was given; build one with "
                             "travnav.instruction.get_parser and pass parser=")
        result = self.parser.parse(text)
        self.set_parse(result)
        return result

    # -- frames ---------------------------------------------------------------------------
    @property
    def traversable_by_prompt(self) -> list[bool]:
        """The parse's attribute per prompt index (what segmentation looks detections up by)."""
        return [lm.traversable for lm in self._parse.landmarks]

    def _detect(self, frame: Frame) -> list[Detection]:
        if frame.detections is not None:
            return self._indexed(frame.detections)
        prompts = self.prompts
        if not prompts:
            return []
        if self.detector is None:
            raise InputError(f"frame at stamp {frame.stamp_ns}: it carries no detections and "
                             f"the navigator has no detector")
        dets = self.detector.detect(frame.image, prompts)
        if dets is None or isinstance(dets, (str, bytes)) or not all(
                isinstance(d, Detection) for d in dets):
            raise InputError(f"detector {type(self.detector).__name__} returned "
                             f"{type(dets).__name__}, expected a list of Detection")
        return self._indexed(dets)

    def _indexed(self, dets: Sequence[Detection]) -> list[Detection]:
        """Detections without a prompt index (recorded ones name a class, not a prompt) get
        the index of the one prompt their label answers; with no match their region stays an
        obstacle."""
        prompts = self.prompts
        return [d if d.prompt_index is not None
                else replace(d, prompt_index=match_phrase(d.label, prompts)) for d in dets]

    def process(self, frame: Frame) -> FrameResult:
        """Fold one frame into the costmap."""
        if not isinstance(frame, Frame):
            raise InputError(f"Navigator.process: expected a Frame, got {type(frame).__name__}")
        t0 = time.perf_counter()
        dets = self._detect(frame)
        t1 = time.perf_counter()
        pts, hits = frame.points, frame.hit
        proj = project(pts, frame.camera, frame.T_cam_lidar)
        seg = segment(proj, dets, self.traversable_by_prompt, self.segmentation)
        trav = np.asarray(seg.traversable, dtype=bool) & hits
        untrav = np.asarray(seg.untraversable, dtype=bool) & hits
        t2 = time.perf_counter()
        pts_w = apply_transform(frame.T_world_lidar, pts)
        stats = self.costmap.update(frame.T_world_lidar[:3, 3], pts_w, trav, hit=hits)
        t3 = time.perf_counter()
        return FrameResult(stamp_ns=int(frame.stamp_ns), detections=dets, projection=proj,
                           traversable=trav, untraversable=untrav, points_world=pts_w,
                           hit=hits, stats=stats,
                           timings_ms={"detect": (t1 - t0) * 1e3, "segment": (t2 - t1) * 1e3,
                                       "costmap": (t3 - t2) * 1e3})

    def plan(self, start_xy: tuple[float, float], goal_xy: tuple[float, float]) -> Path | NoPath:
        """A* on the current (inflated) master costmap."""
        return plan(self.costmap.costmap, start_xy, goal_xy, self.planner)
