"""``travnav bag``: run the navigator over a recorded log and write what it concluded.

Joins a :class:`~travnav.io.bag.BagSource`, a :class:`~travnav.navigator.Navigator` and an
:class:`~travnav.io.mcap_sink.McapSink`. Outputs go into one directory, each written under a
temporary name and renamed when complete, so a crash never leaves a half-written file that
looks finished: ``costmap.pgm`` / ``costmap.yaml`` (map_server), ``travnav.mcap`` (ROS 2:
/travnav/costmap, /travnav/plan, /travnav/points, /travnav/detections, /tf, /tf_static) and
``summary.json``.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import field_validator

from travnav.costmap import Costmap2D, CostmapConfig, LayeredCostmap, load_map, save_map
from travnav.costmap.cost_values import NO_INFORMATION
from travnav.costmap.map_io import MAX_RESOLUTION, MIN_RESOLUTION
from travnav.errors import InputError, MessageError, config_dataclass
from travnav.instruction.types import InstructionParser, ParseResult
from travnav.io import msgs
from travnav.io.bag import BagOptions, BagSource
from travnav.io.mcap_sink import McapSink
from travnav.navigator import FrameResult, Navigator
from travnav.perception.types import Detector
from travnav.planning import NoPath, PlannerConfig
from travnav.planning import Path as PlanPath
from travnav.segmentation import SegmentationOptions

OUT_TOPICS = {"costmap": "/travnav/costmap", "plan": "/travnav/plan",
              "points": "/travnav/points", "detections": "/travnav/detections"}


@config_dataclass(frozen=False)
class ReplayConfig:
    """Everything ``travnav bag`` takes beyond the bag itself: ``resolution`` (m) of the
    unknown grid made when there is no ``map_yaml``, ``goal`` (x, y) in the world frame
    (default: the bag's goal topic), ``costmap_period_s`` between published costmaps."""

    bag: BagOptions = field(default_factory=BagOptions)
    costmap: CostmapConfig = field(default_factory=CostmapConfig)
    segmentation: SegmentationOptions = field(default_factory=SegmentationOptions)
    planner: PlannerConfig = field(default_factory=PlannerConfig)
    map_yaml: Path | None = field(default=None, metadata={"strict": False})  # str or Path
    resolution: float = 0.05
    goal: tuple[float, float] | None = field(default=None, metadata={"strict": False})
    instruction: str | None = None
    avoid: tuple[str, ...] = field(default=(), metadata={"strict": False})
    costmap_period_s: float = 1.0

    @field_validator("resolution")
    @classmethod
    def _resolution(cls, v: float) -> float:
        if not (math.isfinite(v) and MIN_RESOLUTION <= v <= MAX_RESOLUTION):
            raise ValueError(f"must be metres in [{MIN_RESOLUTION}, {MAX_RESOLUTION}]")
        return v

    @field_validator("goal")
    @classmethod
    def _goal(cls, v: tuple[float, float] | None) -> tuple[float, float] | None:
        if v is not None and not all(math.isfinite(x) and abs(x) <= 1e7 for x in v):
            raise ValueError("must be finite metres within 1e7")
        return v

    @field_validator("costmap_period_s")
    @classmethod
    def _period(cls, v: float) -> float:
        if not (math.isfinite(v) and v >= 0):
            raise ValueError("must be a finite number of seconds >= 0")
        return v


@dataclass
class ReplayResult:
    """The final state of a replay (for tests and the summary)."""

    costmap: Costmap2D
    plan: PlanPath | NoPath | None
    start: tuple[float, float, float] | None
    goal: tuple[float, float] | None
    parse: ParseResult
    summary: dict[str, Any]


def _empty_map(source: BagSource, cfg: ReplayConfig) -> Costmap2D:
    """No --map: an unknown grid covering every LiDAR pose of the log plus the raytrace
    range (nav2 without a static map tracks unknown space the same way)."""
    index = source.index
    assert index is not None
    xs: list[float] = []
    ys: list[float] = []
    for stamp in index.scan_stamps:
        pose = source.base_pose(stamp)
        if pose is not None:
            xs.append(pose[0])
            ys.append(pose[1])
    if not xs:
        raise InputError(f"{source.path}: no pose of the base frame "
                         f"{source.options.base_frame!r} in {source.options.world_frame!r} at "
                         f"any scan stamp (the bag's tf has frames "
                         f"{sorted(source.tf.frames())}); give --base-frame or --map")
    margin = max(cfg.costmap.raytrace_max_range, cfg.costmap.obstacle_max_range) + 1.0
    res = cfg.resolution
    x0, y0 = min(xs) - margin, min(ys) - margin
    nx = math.ceil((max(xs) + margin - x0) / res)
    ny = math.ceil((max(ys) + margin - y0) / res)
    if nx * ny > 50_000_000:
        raise InputError(f"the log covers {nx * res:.0f} x {ny * res:.0f} m: give --map or a "
                         f"coarser --resolution")
    return Costmap2D.filled(nx, ny, res, x0, y0, int(NO_INFORMATION))


def _stats(values: list[float]) -> dict[str, float]:
    if not values:
        return {"n": 0}
    a = np.asarray(values)
    return {"n": int(a.size), "mean": round(float(a.mean()), 3),
            "p50": round(float(np.percentile(a, 50)), 3),
            "p95": round(float(np.percentile(a, 95)), 3), "total": round(float(a.sum()), 3)}


def _atomic_write_text(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".partial", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)  # mkstemp makes it 0600; the other outputs are 0644
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _atomic_save_map(costmap: Costmap2D, yaml_path: Path) -> None:
    with tempfile.TemporaryDirectory(prefix=".costmap.", dir=yaml_path.parent) as tmp:
        save_map(costmap, Path(tmp) / yaml_path.name)
        os.replace(Path(tmp) / yaml_path.with_suffix(".pgm").name, yaml_path.with_suffix(".pgm"))
        os.replace(Path(tmp) / yaml_path.name, yaml_path)


def check_out_dir(out: Path) -> None:
    """Refuse an output folder that cannot be written before any work is done."""
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out}: exists and is not a directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=out, prefix=".travnav-probe-"):
            pass
    except OSError as exc:
        raise InputError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None


def replay_bag(path: Path, cfg: ReplayConfig, *, detector: Detector | None,
               parser: InstructionParser, out: Path | None = None,
               instruction_record: dict | None = None,
               on_frame: Callable[[int, int], None] | None = None) -> ReplayResult:
    """Process every synchronised frame of the bag at ``path``; write outputs into ``out``."""
    t_start = time.perf_counter()
    if out is not None:
        check_out_dir(out)
    with BagSource(path, cfg.bag) as source:
        index = source.scan_index()
        recorded = source.use_recorded_detections
        if recorded and not index.detections:
            raise InputError(f"{path}: --recorded-detections, but the bag has no "
                             f"vision_msgs/Detection2DArray topic")
        if not recorded and detector is None:
            raise InputError(f"{path}: the bag has no recorded detections "
                             f"(vision_msgs/Detection2DArray) and no --detector was given")
        static = load_map(cfg.map_yaml) if cfg.map_yaml is not None else _empty_map(source, cfg)
        layered = LayeredCostmap(static, cfg.costmap)
        nav = Navigator(layered, None if recorded else detector, parser=parser,
                        segmentation=cfg.segmentation, planner=cfg.planner, avoid=cfg.avoid)
        # The instruction: given text, else the bag's instruction topic (applied at its time).
        pending = [] if cfg.instruction is not None else sorted(
            index.instructions, key=lambda x: x.stamp_ns)
        parses: list[dict] = []
        if cfg.instruction is not None:
            parses.append({"stamp_ns": None, "text": cfg.instruction,
                           "parse": nav.instruct(cfg.instruction).to_dict()})
        goal = cfg.goal
        goal_source = "option" if goal is not None else None
        if goal is None and index.goals:
            goal, goal_source = _goal_of(path, index.goals[-1], cfg.bag.world_frame), "topic"
        sink = McapSink(out / "travnav.mcap") if out is not None else None
        try:
            if sink is not None:
                for timed, static_tf in index.tf_messages:
                    if hasattr(timed.msg, "transforms"):
                        tf = _as_ros2_tf(timed.msg)
                        if tf is not None:  # a bad one is counted in bad_transform already
                            sink.write("/tf_static" if static_tf else "/tf", tf,
                                       timed.stamp_ns, latched=static_tf)
            n_total = len(index.scan_stamps)
            timings: dict[str, list[float]] = {"detect": [], "segment": [], "costmap": [],
                                               "plan": []}
            used = 0
            last: FrameResult | None = None
            last_pub = -math.inf
            start_pose = None
            for frame in source.frames():
                while pending and pending[0].stamp_ns <= frame.stamp_ns:
                    text = pending.pop(0).msg.data
                    parses.append({"stamp_ns": frame.stamp_ns, "text": text,
                                   "parse": nav.instruct(text).to_dict()})
                fr = nav.process(frame)
                used += 1
                last = fr
                for k, v in fr.timings_ms.items():
                    timings[k].append(v)
                pose = source.base_pose(frame.stamp_ns)
                if pose is not None:
                    start_pose = pose
                if sink is not None:
                    _write_frame(sink, frame, fr)
                    if frame.stamp_ns * 1e-9 - last_pub >= cfg.costmap_period_s:
                        last_pub = frame.stamp_ns * 1e-9
                        _plan_and_publish(nav, sink, frame.stamp_ns, start_pose, goal,
                                          cfg.bag.world_frame, timings)
                if on_frame is not None:
                    on_frame(used, n_total)
            final_plan = None
            if last is not None:
                final_plan = (nav.plan(start_pose[:2], goal)
                              if start_pose is not None and goal is not None else None)
                if sink is not None:
                    _publish_costmap(sink, layered.costmap, last.stamp_ns, cfg.bag.world_frame)
                    if final_plan is not None and final_plan.found:
                        sink.write(OUT_TOPICS["plan"], msgs.path_to_msg(
                            final_plan.waypoints, last.stamp_ns, cfg.bag.world_frame),
                            last.stamp_ns)
            summary: dict[str, Any] = {
                "bag": str(path),
                "topics": index.topics,
                "frames": {"scans": len(index.scan_stamps), "images": len(index.image_stamps),
                           "used": used, "unjudged": source.unjudged,
                           "skipped": dict(sorted(source.skips.items())),
                           "skip_examples": dict(sorted(source.skip_examples.items()))},
                "detections": "recorded" if recorded else type(detector).__name__,
                "instruction": {"given": instruction_record, "applied": parses},
                "start": None if start_pose is None else [round(v, 4) for v in start_pose],
                "goal": None if goal is None else list(goal),
                "goal_source": goal_source,
                "path": _path_summary(final_plan),
                "timings_ms": {k: _stats(v) for k, v in timings.items()},
                "wall_time_s": round(time.perf_counter() - t_start, 3),
            }
            if sink is not None:
                sink.close()
        except BaseException:
            if sink is not None:
                sink.abort()
            raise
    if out is not None:
        _atomic_save_map(layered.costmap, out / "costmap.yaml")
        summary["outputs"] = ["costmap.pgm", "costmap.yaml", "travnav.mcap", "summary.json"]
        _atomic_write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    return ReplayResult(layered.costmap.copy(), final_plan, start_pose, goal, nav.parse,
                        summary)


def _path_summary(result: PlanPath | NoPath | None) -> dict[str, Any]:
    if result is None:
        return {"found": False, "reason": "no start pose or no goal"}
    if not result.found:
        return {"found": False, "reason": getattr(result, "reason", "no_path")}
    assert isinstance(result, PlanPath)
    return {"found": True, "cost": round(float(result.cost), 4),
            "length_m": round(float(result.length_m), 4), "waypoints": int(len(result.waypoints))}


def _as_ros2_tf(msg: Any) -> Any:
    """A TFMessage of any store as a ROS 2 one (ROS 1 headers carry a seq); its unusable
    transforms left out (None when none is left)."""
    out = []
    for t in msg.transforms:
        try:
            out.append(msgs.transform_stamped(msgs.transform_to_matrix(t.transform),
                                              msgs.stamp_to_ns(t.header.stamp),
                                              t.header.frame_id, t.child_frame_id))
        except (MessageError, AttributeError):
            continue
    return msgs.tf_message(out) if out else None


def _goal_of(path: Path, timed: Any, world_frame: str) -> tuple[float, float]:
    """The (x, y) of a PoseStamped goal, checked: finite and in the world frame."""
    msg = timed.msg
    frame_id = str(getattr(getattr(msg, "header", None), "frame_id", "")).lstrip("/")
    if frame_id and frame_id != world_frame:
        raise InputError(f"{path}: the goal at stamp {timed.stamp_ns} is in frame {frame_id!r}, "
                         f"not the world frame {world_frame!r}; give --goal X,Y")
    x, y = float(msg.pose.position.x), float(msg.pose.position.y)
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InputError(f"{path}: the goal at stamp {timed.stamp_ns} is not finite "
                         f"({x}, {y}); give --goal X,Y")
    return x, y


def _write_frame(sink: McapSink, frame: Any, fr: FrameResult) -> None:
    keep = fr.hit & np.isfinite(fr.points_world).all(axis=1)
    cloud = msgs.points_to_pointcloud2(fr.points_world[keep], frame.stamp_ns, frame.world_frame,
                                       extra={"traversable": fr.traversable[keep]
                                              .astype(np.uint8)})
    sink.write(OUT_TOPICS["points"], cloud, frame.stamp_ns)
    sink.write(OUT_TOPICS["detections"],
               msgs.detections_to_msg(fr.detections, frame.stamp_ns, frame.camera_frame),
               frame.stamp_ns)


def _publish_costmap(sink: McapSink, costmap: Costmap2D, stamp_ns: int, frame_id: str) -> None:
    sink.write(OUT_TOPICS["costmap"],
               msgs.costmap_to_occupancy_grid(costmap, stamp_ns, frame_id), stamp_ns)


def _plan_and_publish(nav: Navigator, sink: McapSink, stamp_ns: int,
                      start: tuple[float, float, float] | None,
                      goal: tuple[float, float] | None, frame_id: str,
                      timings: dict[str, list[float]]) -> PlanPath | NoPath | None:
    _publish_costmap(sink, nav.costmap.costmap, stamp_ns, frame_id)
    if start is None or goal is None:
        return None
    t0 = time.perf_counter()
    result = nav.plan(start[:2], goal)
    timings["plan"].append((time.perf_counter() - t0) * 1e3)
    if result.found:
        sink.write(OUT_TOPICS["plan"], msgs.path_to_msg(result.waypoints, stamp_ns, frame_id),
                   stamp_ns)
    return result
