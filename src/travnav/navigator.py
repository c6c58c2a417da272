"""The navigator: one run of the paper's Algorithm 1, fed frame by frame.

It owns the parse (replaceable at run time), the detector, the layered costmap and the planner
settings, and knows no frame source: the simulator, a bag and a live ROS node all hand it
:class:`~travnav.frames.Frame` objects. Detector and parser are injected (build them with
``get_detector`` / ``get_parser``). The detections of a frame are applied to the scan taken
with that frame's image, never to another scan; the safety rules live in
:class:`~travnav.segmentation.SegmentationOptions`.

With a slow detector (``async_detection=True``, or an
:class:`~travnav.perception.runner.AsyncDetector` as the detector) a frame's image goes to a
worker thread and its scan updates the costmap at once as *pending* (unjudged) evidence: every
layer but the action-aware one takes it, so obstacles are marked at the scan rate while cells
a judged frame cleared stay cleared. When the frame's detections come back they are applied to
that frame's own buffered points, in stamp order, by the action-aware layer alone
(docs/async_detection.md has the design and the safety argument).
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from types import TracebackType
from typing import Literal

import numpy as np

from travnav.costmap import LayeredCostmap, UpdateStats
from travnav.costmap.layers import ActionAwareLayer
from travnav.errors import InputError
from travnav.frames import Frame
from travnav.geometry import Projection, apply_transform, project
from travnav.instruction.types import InstructionParser, ParseResult
from travnav.perception.phrases import match_phrase
from travnav.perception.runner import AsyncDetector, DetectionResult, RunnerStats
from travnav.perception.types import Detection, Detector
from travnav.planning import NoPath, Path, PlannerConfig, plan
from travnav.segmentation import SegmentationOptions, segment

#: The layers a new instruction resets: what they cleared was the old instruction's doing.
INSTRUCTION_LAYERS: tuple[str, ...] = ("action_aware_layer",)


#: How a frame's points reached the costmap: judged by its detections at once (``sync``),
#: as unjudged evidence while its detection runs (``pending``), or judged when its detections
#: came back (``late``).
DetectionMode = Literal["sync", "pending", "late", "unjudged"]


def _landmark_of(dets: Sequence[Detection], decided_by: np.ndarray) -> np.ndarray:
    """The prompt index of the detection that decided each point (-1: none, unmatched, or an
    index no prompt has: a third-party detector's bad index is no landmark, not an error)."""
    det_lm = np.array([-1 if d.prompt_index is None or int(d.prompt_index) < 0
                       else int(d.prompt_index) for d in dets]
                      + [-1], dtype=np.int64)  # the last entry answers decided_by == -1
    by = np.asarray(decided_by, dtype=np.int64)
    return det_lm[np.where(by >= 0, by, len(dets))]


@dataclass(frozen=True)
class FrameResult:
    """What one frame did: its detections, the per-point projection and traversability (of
    the frame's points, LiDAR frame), the points in the world frame and the costmap update.

    ``mode`` says how (:data:`DetectionMode`); ``detections_stamp_ns`` is the stamp of the
    frame whose detections were applied to these points (always this frame's; None while
    pending, when ``detections`` is empty, ``traversable`` all False and every hit counts as
    untraversable; likewise ``"unjudged"``: a frame without detections and no detector to run,
    e.g. a bag's scan between two recorded detections). ``late`` holds the results of earlier
    frames whose detections came back and were applied during this call, in stamp order.
    """

    stamp_ns: int
    detections: list[Detection]
    projection: Projection
    traversable: np.ndarray
    untraversable: np.ndarray
    points_world: np.ndarray
    hit: np.ndarray
    stats: UpdateStats
    timings_ms: dict[str, float] = field(default_factory=dict)
    mode: DetectionMode = "sync"
    detections_stamp_ns: int | None = None
    late: tuple[FrameResult, ...] = ()


@dataclass(frozen=True)
class AsyncStats:
    """Asynchronous detection so far: the runner's counters, the judgements ``applied`` to
    their frames, the results ``discarded`` (their frame was evicted from the buffer, the
    instruction changed meanwhile, or a newer frame was judged first) and the frames
    ``buffered`` waiting for their detections, and how often a failed or timed-out detection
    made the navigator ``forget`` what the action-aware layer had cleared."""

    runner: RunnerStats
    applied: int
    discarded: int
    buffered: int
    forgotten: int = 0


@dataclass(frozen=True)
class _Buffered:
    """A submitted frame, kept until its detections come back (or it is dropped)."""

    frame: Frame
    projection: Projection
    points_world: np.ndarray
    generation: int


class Navigator:
    """detect -> project -> segment -> costmap update per frame, and A* on the result.

    ``detector`` may be None when every frame carries recorded detections (a bag).
    ``parser`` turns text into a parse for :meth:`instruct`; ``parse`` is the initial one.
    ``segmentation`` defaults to the safe rule (``SegmentationOptions()``).
    ``avoid``: always-avoid landmarks added to every parse it is given
    (:meth:`ParseResult.with_avoid`), mentioned or not.
    ``async_detection=True`` runs ``detector`` on a worker thread (an
    :class:`~travnav.perception.runner.AsyncDetector` the navigator owns and :meth:`close`
    closes); passing an AsyncDetector as ``detector`` does the same with its settings, and the
    caller closes it. Call :meth:`process` from one thread.
    """

    def __init__(self, costmap: LayeredCostmap,
                 detector: Detector | AsyncDetector | None = None, *,
                 parser: InstructionParser | None = None, parse: ParseResult | None = None,
                 segmentation: SegmentationOptions | None = None,
                 planner: PlannerConfig | None = None, async_detection: bool = False,
                 avoid: tuple[str, ...] = ()) -> None:
        if not isinstance(costmap, LayeredCostmap):
            raise InputError(f"Navigator: costmap must be a LayeredCostmap, got "
                             f"{type(costmap).__name__}")
        if detector is not None and not isinstance(detector, (Detector, AsyncDetector)):
            raise InputError(f"Navigator: detector must have a detect(image, prompts) method, "
                             f"got {type(detector).__name__}")
        if async_detection and detector is None:
            raise InputError("Navigator: async_detection=True needs a detector")
        if segmentation is not None and not isinstance(segmentation, SegmentationOptions):
            raise InputError(f"Navigator: segmentation must be SegmentationOptions, got "
                             f"{type(segmentation).__name__}")
        self.costmap = costmap
        self.detector: Detector | None = (detector.detector if isinstance(detector, AsyncDetector)
                                          else detector)
        self.parser = parser
        self.segmentation = segmentation or SegmentationOptions()
        self.planner = planner or PlannerConfig()
        self.avoid = tuple(avoid)
        self._parse = ParseResult("")
        self._runner: AsyncDetector | None = None
        self._owns_runner = False
        self._buffer: dict[int, _Buffered] = {}
        self._generation = 0
        self._last_judged_ns: int | None = None
        self._applied = 0
        self._discarded = 0
        self._forgotten = 0
        # Unjudged scans go to every layer but the action-aware ones; judgements to those only.
        aware = tuple(la.name for la in costmap.layers if isinstance(la, ActionAwareLayer))
        self._judged_layers = aware
        self._pending_layers = tuple(la.name for la in costmap.layers if la.name not in aware)
        if parse is not None:
            self.set_parse(parse)
        if isinstance(detector, AsyncDetector):
            self._runner = detector
        elif async_detection and detector is not None:
            self._runner = AsyncDetector(detector)
            self._owns_runner = True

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
        self._parse = parse.with_avoid(self.avoid)
        # Detections still running were asked with the old prompts: never apply them.
        self._generation += 1
        self._buffer.clear()
        self._last_judged_ns = None
        if self._runner is not None:
            self._runner.cancel_pending()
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
        if not prompts or self.detector is None:  # (no detector: process() went unjudged)
            return []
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

    @property
    def async_detection(self) -> bool:
        """True when detections run on a worker thread."""
        return self._runner is not None

    @property
    def async_stats(self) -> AsyncStats | None:
        """Counters of asynchronous detection (None when detection is synchronous)."""
        if self._runner is None:
            return None
        return AsyncStats(self._runner.stats, self._applied, self._discarded, len(self._buffer),
                          self._forgotten)

    def process(self, frame: Frame) -> FrameResult:
        """Fold one frame into the costmap.

        Synchronous detection: detect, segment and update at once (``mode="sync"``).
        Asynchronous: first apply the detections that came back to their own frames' points
        (returned in ``late``), then submit this frame's image and fold its scan in as pending
        evidence (``mode="pending"``). A frame with recorded detections, or any frame before
        an instruction, has nothing to wait for and is processed synchronously.
        """
        if not isinstance(frame, Frame):
            raise InputError(f"Navigator.process: expected a Frame, got {type(frame).__name__}")
        if frame.detections is None and self.detector is None and self.prompts:
            return self._process_unjudged(frame)
        if self._runner is None:
            return self._process_sync(frame)
        return self._process_async(frame, self._runner)

    def _process_sync(self, frame: Frame) -> FrameResult:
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
        stats = self.costmap.update(frame.T_world_lidar[:3, 3], pts_w, trav, hit=hits,
                                    uncertain=seg.uncertain, groups=seg.decided_by,
                                    undetected=seg.undetected,
                                    landmarks=_landmark_of(dets, seg.decided_by))
        t3 = time.perf_counter()
        self._last_judged_ns = int(frame.stamp_ns)
        return FrameResult(stamp_ns=int(frame.stamp_ns), detections=dets, projection=proj,
                           traversable=trav, untraversable=untrav, points_world=pts_w,
                           hit=hits, stats=stats,
                           timings_ms={"detect": (t1 - t0) * 1e3, "segment": (t2 - t1) * 1e3,
                                       "costmap": (t3 - t2) * 1e3},
                           mode="sync", detections_stamp_ns=int(frame.stamp_ns))

    def _process_unjudged(self, frame: Frame) -> FrameResult:
        """A scan no detection judges (recorded detections at a lower rate than the scans):
        every hit may be an obstacle and goes to the obstacle layer at once; the action-aware
        layer does not see it, so what a judged frame cleared stays cleared until judged
        evidence says otherwise (the same rule as a pending scan in asynchronous mode)."""
        t0 = time.perf_counter()
        pts, hits = frame.points, frame.hit
        proj = project(pts, frame.camera, frame.T_cam_lidar)
        pts_w = apply_transform(frame.T_world_lidar, pts)
        unjudged = np.zeros(pts.shape[0], dtype=bool)
        t1 = time.perf_counter()
        stats = self.costmap.update(frame.T_world_lidar[:3, 3], pts_w, unjudged, hit=hits,
                                    observed_by=self._pending_layers)
        t2 = time.perf_counter()
        return FrameResult(stamp_ns=int(frame.stamp_ns), detections=[], projection=proj,
                           traversable=unjudged, untraversable=hits.copy(), points_world=pts_w,
                           hit=hits, stats=stats,
                           timings_ms={"detect": 0.0, "segment": (t1 - t0) * 1e3,
                                       "costmap": (t2 - t1) * 1e3},
                           mode="unjudged", detections_stamp_ns=None)

    def _process_async(self, frame: Frame, runner: AsyncDetector) -> FrameResult:
        late = self._fold_ready(runner)
        prompts = self.prompts
        if frame.detections is not None or not prompts:
            return replace(self._process_sync(frame), late=tuple(late))
        t0 = time.perf_counter()
        seq = runner.submit(int(frame.stamp_ns), frame.image, prompts)
        t1 = time.perf_counter()
        # Until its detections come back the scan is unjudged: every hit may be an obstacle,
        # but the action-aware layer does not see it (a cell a judged frame cleared stays so).
        fr = self._process_unjudged(frame)
        self._buffer[seq] = _Buffered(frame, fr.projection, fr.points_world, self._generation)
        # Every job ends in one result, which releases its entry; this bound is a backstop.
        while len(self._buffer) > runner.max_pending + 2:
            del self._buffer[next(iter(self._buffer))]
        late += self._fold_ready(runner)
        return replace(fr, mode="pending", late=tuple(late),
                       timings_ms={**fr.timings_ms, "detect": (t1 - t0) * 1e3})

    def _fold_ready(self, runner: AsyncDetector) -> list[FrameResult]:
        """Apply every detection result that came back to its own frame, in stamp order."""
        out: list[FrameResult] = []
        for res in sorted(runner.poll(), key=lambda r: r.seq):
            entry = self._buffer.pop(res.seq, None)
            if not res.ok:  # dropped, failed or timed out: the frame stays unjudged
                if res.status in ("failed", "timed_out") and self.costmap.cleared.any():
                    # No working judgement: forget what the detector cleared, so the
                    # obstacle layer's marks inside those cells show again (safety first).
                    self.costmap.reset(INSTRUCTION_LAYERS)
                    self._last_judged_ns = None
                    self._forgotten += 1
                continue
            if (entry is None or entry.generation != self._generation
                    or res.stamp_ns != entry.frame.stamp_ns
                    or res.prompts != tuple(self.prompts)
                    or (self._last_judged_ns is not None
                        and res.stamp_ns < self._last_judged_ns)):
                self._discarded += 1
                continue
            out.append(self._apply_late(entry, res))
        return out

    def _apply_late(self, entry: _Buffered, res: DetectionResult) -> FrameResult:
        """Segment a buffered frame's points with its own detections and hand the judgement
        to the action-aware layer alone: the obstacle layer took this scan when it was
        pending, and replaying an old scan's beams would erase newer marks."""
        t0 = time.perf_counter()
        frame = entry.frame
        hits = frame.hit
        dets = self._indexed(res.detections)
        seg = segment(entry.projection, dets, self.traversable_by_prompt, self.segmentation)
        trav = np.asarray(seg.traversable, dtype=bool) & hits
        untrav = np.asarray(seg.untraversable, dtype=bool) & hits
        t1 = time.perf_counter()
        stats = self.costmap.update(frame.T_world_lidar[:3, 3], entry.points_world, trav,
                                    hit=hits, observed_by=self._judged_layers,
                                    uncertain=seg.uncertain, groups=seg.decided_by,
                                    undetected=seg.undetected,
                                    landmarks=_landmark_of(dets, seg.decided_by))
        t2 = time.perf_counter()
        self._last_judged_ns = int(frame.stamp_ns)
        self._applied += 1
        return FrameResult(stamp_ns=int(frame.stamp_ns), detections=dets,
                           projection=entry.projection, traversable=trav, untraversable=untrav,
                           points_world=entry.points_world, hit=hits, stats=stats,
                           timings_ms={"detect": res.run_s * 1e3,
                                       "latency": res.latency_s * 1e3,
                                       "segment": (t1 - t0) * 1e3, "costmap": (t2 - t1) * 1e3},
                           mode="late", detections_stamp_ns=int(frame.stamp_ns))

    def drain(self, timeout_s: float = 5.0) -> list[FrameResult]:
        """Wait up to ``timeout_s`` for the detections in flight and apply them (end of a bag,
        tests); returns the late results. A no-op with synchronous detection."""
        if self._runner is None:
            return []
        self._runner.wait(timeout_s)
        return self._fold_ready(self._runner)

    def close(self, timeout_s: float = 5.0) -> None:
        """Stop the detector worker the navigator owns (one passed in is the caller's to
        close) and forget the frames still waiting for detections."""
        if self._runner is not None and self._owns_runner:
            self._runner.close(timeout_s)
        self._buffer.clear()

    def __enter__(self) -> Navigator:
        return self

    def __del__(self) -> None:
        # A forgotten navigator must not leave its worker thread polling forever.
        runner = getattr(self, "_runner", None)
        if runner is not None and getattr(self, "_owns_runner", False):
            runner.close(0.0)

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def clear_footprint(self, xy: tuple[float, float], radius: float | None = None) -> int:
        """The robot stands at ``xy`` (map frame) touching nothing: its footprint (a disc of
        ``radius``, default the costmap's robot_radius) is free (nav2's
        ``footprint_clearing_enabled``). Only the physical footprint: padding it would clear
        door-jamb cells beside a robot passing a doorway (measured on the eval suite). Call
        it once per cycle with the robot's pose."""
        r = self.costmap.config.robot_radius if radius is None else radius
        return self.costmap.clear_footprint(xy, r)

    def contact(self, points_xy: np.ndarray) -> bool:
        """A bumper/contact event at ``points_xy`` (N, 2) map-frame metres: the contact layer
        marks those cells LETHAL for good. Returns True when the action-aware layer had
        cleared one of them, i.e. something declared traversable turned out solid."""
        pts = np.asarray(points_xy, dtype=np.float64).reshape(-1, 2)
        cm = self.costmap.costmap
        cleared = self.costmap.cleared
        contradicted = False
        for x, y in pts:
            cell = cm.world_to_map(float(x), float(y))
            if cell is not None and cleared[cell[1], cell[0]]:
                contradicted = True
        self.costmap.add_contact(pts)
        return contradicted

    def plan(self, start_xy: tuple[float, float], goal_xy: tuple[float, float]) -> Path | NoPath:
        """A* on the current (inflated) master costmap."""
        return plan(self.costmap.costmap, start_xy, goal_xy, self.planner)
