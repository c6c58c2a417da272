"""The live node's logic without rclpy: messages in, the navigator's answers out.

:class:`NodeCore` takes ROS messages as rosbags dataclasses (the types
:mod:`travnav.io.msgs` converts, the same a bag replay reads) and hands its outputs, also as
rosbags messages, to a ``publish(name, msg)`` callback. :mod:`travnav.ros.node` wires it to
rclpy topics; tests drive it directly, without DDS.

Threading, as nav2's costmap nodes: the ``on_*`` callbacks only convert, check and queue
(they never wait for the detector, the transform buffer or the planner); one worker thread
assembles frames (:class:`~travnav.io.assemble.FrameAssembler`, the bag replay's), runs the
navigator and the planner. The costmap is held under ``costmap_lock`` while it is updated,
planned on or copied for publication, as nav2's costmap mutex is.

Bad input never stops the node: each message that cannot be used is counted under
``(topic, cause)`` and the first of each cause is logged with the topic and the reason.

Bumper contacts (``contact_topic``, sensor_msgs/PointCloud2) go to
:meth:`Navigator.contact <travnav.navigator.Navigator.contact>` as in the in-process loop:
the touched cells become lethal for good, the action-aware layer stops clearing hidden depth
there, and the node replans at once. Each contact is logged (warn) with its position; a
contact that cannot be placed in the world frame is logged as an error every time.
"""

from __future__ import annotations

import contextlib
import json
import math
import queue
import re
import threading
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from travnav.costmap import Costmap2D, LayeredCostmap, load_map
from travnav.costmap.cost_values import COST_DTYPE, LETHAL_OBSTACLE, NO_INFORMATION
from travnav.costmap.grid import GRID_MAX_RESOLUTION, GRID_MIN_RESOLUTION
from travnav.errors import MessageError, TransformError, TravnavError
from travnav.frames import Frame
from travnav.instruction.types import InstructionParser
from travnav.io import msgs
from travnav.io.assemble import FrameAssembler, scan_points
from travnav.io.sync import ApproximateSync
from travnav.io.tf import TransformBuffer
from travnav.io.typestore import msg_class
from travnav.navigator import FrameResult, Navigator
from travnav.perception.types import Detection, Detector
from travnav.planning import NoPath, PlannerConfig
from travnav.planning import Path as PlanPath
from travnav.ros.params import NodeParams, static_transform_matrix
from travnav.segmentation import SegmentationOptions

#: Output names -> message type (the ROS wrapper makes one publisher per name).
OUTPUTS: dict[str, str] = {
    "costmap": "nav_msgs/msg/OccupancyGrid",
    "costmap_updates": "map_msgs/msg/OccupancyGridUpdate",
    "plan": "nav_msgs/msg/Path",
    "plan_status": "std_msgs/msg/String",
    "points": "sensor_msgs/msg/PointCloud2",
    "markers": "visualization_msgs/msg/MarkerArray",
    "annotated_image": "sensor_msgs/msg/Image",
    "landmarks": "std_msgs/msg/String",
    "stats": "std_msgs/msg/String",
}

Publish = Callable[[str, Any], None]
Log = Callable[[str, str], None]

_R = TypeVar("_R")


def occupancy_grid_to_costmap(msg: Any) -> Costmap2D:
    """A nav_msgs/OccupancyGrid (as map_server or SLAM publish it) as nav2 static-layer costs:
    -1 unknown, >= 100 lethal, anything else free (``trinary_costmap: true``, lethal threshold
    100, unknown tracked: nav2's defaults and ``load_map``'s)."""
    typ = "nav_msgs/OccupancyGrid"
    info = getattr(msg, "info", None)
    if info is None:
        raise MessageError(f"{typ}: missing field 'info'")
    try:
        width, height = int(info.width), int(info.height)
        res = float(info.resolution)
        ox, oy = float(info.origin.position.x), float(info.origin.position.y)
        q = info.origin.orientation
        qz, qw = float(q.z), float(q.w)
        qx, qy = float(q.x), float(q.y)
    except (AttributeError, TypeError, ValueError) as exc:
        raise MessageError(f"{typ}: field 'info': {exc}") from None
    if width <= 0 or height <= 0:
        raise MessageError(f"{typ}: field 'info.width/height': the map is {width}x{height} "
                           f"(size 0)")
    if not (math.isfinite(res) and GRID_MIN_RESOLUTION <= res <= GRID_MAX_RESOLUTION):
        raise MessageError(f"{typ}: field 'info.resolution': {res} m is outside "
                           f"[{GRID_MIN_RESOLUTION:g}, {GRID_MAX_RESOLUTION:g}] m")
    if not (math.isfinite(ox) and math.isfinite(oy)):
        raise MessageError(f"{typ}: field 'info.origin': ({ox}, {oy}) is not finite")
    if abs(qx) > 1e-6 or abs(qy) > 1e-6 or abs(qz) > 1e-6 or not abs(abs(qw) - 1) < 1e-6:
        raise MessageError(f"{typ}: field 'info.origin.orientation': a rotated map origin is "
                           f"not supported (nav2 costmaps have yaw 0)")
    data = np.asarray(getattr(msg, "data", ()))
    if data.size != width * height:
        raise MessageError(f"{typ}: field 'data': {data.size} cells, but width*height = "
                           f"{width * height}")
    occ = data.astype(np.int16).reshape(height, width)
    cost = np.zeros((height, width), dtype=COST_DTYPE)
    cost[occ >= 100] = LETHAL_OBSTACLE
    cost[occ < 0] = NO_INFORMATION
    frame_id = str(getattr(getattr(msg, "header", None), "frame_id", "map")) or "map"
    return Costmap2D(cost, res, ox, oy, frame_id=frame_id.lstrip("/"))


_FIELD = re.compile(r"field '([^']+)'")
_INDEX = re.compile(r"\[\d+\]")


def cause_of(exc: BaseException) -> str:
    """A short key per kind of failure: the transform reason, the message field, the class."""
    if isinstance(exc, TransformError):
        return f"tf_{exc.reason}"
    m = _FIELD.search(str(exc))
    if m:
        field = _INDEX.sub("[]", m.group(1))
        return f"{type(exc).__name__}:{field}"
    return type(exc).__name__


@dataclass
class _FrameJob:
    scan: Any
    image: Any
    scan_ns: int
    image_ns: int
    t_arrival: float


@dataclass
class _TextJob:
    text: str


@dataclass
class _ContactJob:
    points: np.ndarray  # (N, 3) finite, in ``frame_id``
    frame_id: str
    stamp_ns: int
    t_arrival: float


_STOP = object()


class NodeCore:
    """travnav's live loop: see the module docstring. Call :meth:`start` to run the worker and
    :meth:`close` to stop it."""

    def __init__(self, params: NodeParams, publish: Publish, log: Log, *,
                 detector: Detector | None = None, parser: InstructionParser | None = None,
                 has_subscribers: Callable[[str], bool] | None = None) -> None:
        from travnav.instruction import get_parser
        from travnav.ros.interfaces import register_types

        register_types()
        self.params = params
        self.publish = publish
        self.log = log
        self.has_subscribers = has_subscribers or (lambda name: True)
        self.parser = parser if parser is not None else get_parser(params.parser)
        self.detector = detector
        self.costmap_lock = threading.RLock()
        self.tf = TransformBuffer(cache_time_ns=round(params.tf_cache_s * 1e9))
        self.assembler = FrameAssembler(params.world_frame, self.tf)
        self._tf_lock = threading.Lock()
        self._arrived = threading.Condition()
        self._sync = ApproximateSync(round(params.slop_s * 1e9), params.sync_queue_size,
                                     on_drop=self._sync_drop)
        self._sync_lock = threading.Lock()
        self._jobs: queue.Queue[Any] = queue.Queue()
        self._detections: dict[int, Any] = {}
        self._camera_info: Any = None
        self.nav: Navigator | None = None
        self._static_map: Costmap2D | None = None
        self._pending_text: str | None = params.instruction or None
        self.goal: tuple[float, float] | None = (
            (float(params.goal[0]), float(params.goal[1])) if params.goal else None)
        self.bad: Counter[tuple[str, str]] = Counter()
        self._logged: set[tuple[str, str]] = set()
        self.counts: Counter[str] = Counter()
        self.last_stamp_ns: int | None = None
        self.costmap_version = 0
        self._published_version = -1
        self._sent_grid: tuple[Any, np.ndarray] | None = None
        self.last_plan: PlanPath | NoPath | None = None
        self.last_plan_status: dict[str, Any] | None = None
        self.latency_s: list[float] = []
        self._worker: threading.Thread | None = None
        self._closed = False
        for text in params.static_transforms:
            parent, child, T = static_transform_matrix(text)
            self.tf.set_transform(T, 0, parent, child, static=True)
        if params.map_yaml:
            self.set_static_map(load_map(params.map_yaml), source=params.map_yaml)

    # -- lifetime --------------------------------------------------------------------------
    def start(self) -> None:
        """Start the worker thread (idempotent)."""
        if self._worker is None:
            self._worker = threading.Thread(target=self._run, name="travnav-worker",
                                            daemon=True)
            self._worker.start()

    def close(self, timeout_s: float = 5.0) -> None:
        """Stop the worker; frames still queued are dropped."""
        self._closed = True
        self._jobs.put(_STOP)
        with self._arrived:
            self._arrived.notify_all()
        if self._worker is not None:
            self._worker.join(timeout_s)
        if self.nav is not None:
            self.nav.close(timeout_s)

    def idle(self) -> bool:
        """True when no job is queued (tests and the benchmark wait for it)."""
        return self._jobs.unfinished_tasks == 0

    # -- bad input --------------------------------------------------------------------------
    def bad_input(self, topic: str, exc: BaseException | str) -> None:
        """Count one unusable message under (topic, cause); log the first of each cause."""
        cause = exc if isinstance(exc, str) else cause_of(exc)
        key = (topic, cause)
        self.bad[key] += 1
        if key not in self._logged:
            self._logged.add(key)
            detail = "" if isinstance(exc, str) else f": {str(exc)[:300]}"
            with contextlib.suppress(Exception):  # logging must never take the node down
                self.log("warn", f"{topic}: ignoring bad input ({cause}){detail} (logged "
                                 f"once per cause; counted in {self.params.stats_topic})")

    def _sync_drop(self, stream: int, stamp_ns: int, item: Any) -> None:
        topic = self.params.scan_topic if stream == 0 else self.params.image_topic
        self.bad_input(topic, "unpaired_or_late")

    # -- callbacks (cheap: convert, check, queue) --------------------------------------------
    def _stamp(self, msg: Any, topic: str) -> int | None:
        try:
            ns = msgs.stamp_to_ns(msg.header.stamp)
        except (MessageError, AttributeError) as exc:
            self.bad_input(topic, exc)
            return None
        if ns <= 0:
            self.bad_input(topic, "unset_stamp")
            return None
        return ns

    def on_scan(self, msg: Any) -> None:
        topic = self.params.scan_topic
        ns = self._stamp(msg, topic)
        if ns is None:
            return
        try:  # convert now: a malformed scan is refused here, not in the worker
            pts, _hit = scan_points(msg)
        except TravnavError as exc:
            self.bad_input(topic, exc)
            return
        if hasattr(msg, "ranges") and np.isnan(np.asarray(msg.ranges, dtype=float)).any():
            # REP-117 reserves NaN for an erroneous reading: the beam is dropped, the rest kept
            self.bad_input(topic, "nan_ranges")
        if not np.isfinite(pts).all(axis=1).any() and pts.shape[0]:
            self.bad_input(topic, "no_valid_beam")
        self.counts["scans"] += 1
        self._push(0, ns, msg)

    def on_image(self, msg: Any) -> None:
        topic = self.params.image_topic
        ns = self._stamp(msg, topic)
        if ns is None:
            return
        if hasattr(msg, "encoding"):
            enc = str(msg.encoding).strip().lower()
            if enc not in msgs.COLOUR_ENCODINGS:
                self.bad_input(topic, f"encoding:{enc or 'empty'}")
                return
        self.counts["images"] += 1
        self._push(1, ns, msg)

    def _push(self, stream: int, ns: int, msg: Any) -> None:
        with self._sync_lock:
            pairs = self._sync.push(stream, ns, msg)
        now = time.monotonic()
        for scan, image in pairs:
            self._enqueue(_FrameJob(scan, image, msgs.stamp_to_ns(scan.header.stamp),
                                    msgs.stamp_to_ns(image.header.stamp), now))

    def _enqueue(self, job: Any, topic: str | None = None) -> None:
        """Queue a job for the worker; a frame beyond ``frame_queue_size`` waiting frames, or
        anything beyond ten times that many jobs (a flood of maps), is dropped and counted."""
        jobs = list(self._jobs.queue)
        if isinstance(job, _FrameJob):
            if sum(1 for j in jobs if isinstance(j, _FrameJob)) >= self.params.frame_queue_size:
                self.bad_input(self.params.scan_topic, "frame_queue_full")
                return
        elif len(jobs) >= 10 * self.params.frame_queue_size:
            self.bad_input(topic or "worker", "queue_full")
            return
        self._jobs.put(job)

    def on_camera_info(self, msg: Any) -> None:
        topic = self.params.camera_info_topic
        try:
            camera = msgs.camera_info_to_camera(msg)
        except TravnavError as exc:
            self.bad_input(topic, exc)
            return
        if camera.width <= 0 or camera.height <= 0:
            self.bad_input(topic, "empty_camera_info")
            return
        with self._arrived:
            self._camera_info = msg
            self._arrived.notify_all()

    def on_tf(self, msg: Any, *, static: bool) -> None:
        topic = self.params.tf_static_topic if static else self.params.tf_topic
        try:
            with self._tf_lock:
                self.tf.add_tf_message(msg, static=static)
        except (TransformError, MessageError, AttributeError, TypeError) as exc:
            self.bad_input(topic, exc)
        with self._arrived:
            self._arrived.notify_all()

    def on_odom(self, msg: Any) -> None:
        """nav_msgs/Odometry as the link ``header.frame_id <- child_frame_id`` (the fallback
        when no tf2_msgs is importable)."""
        topic = self.params.odom_topic
        try:
            T = msgs.pose_to_matrix(msg.pose.pose)
            ns = msgs.stamp_to_ns(msg.header.stamp)
            with self._tf_lock:
                self.tf.set_transform(T, ns, str(msg.header.frame_id),
                                      str(msg.child_frame_id))
        except (TransformError, MessageError, AttributeError, TypeError) as exc:
            self.bad_input(topic, exc)
        with self._arrived:
            self._arrived.notify_all()

    def on_map(self, msg: Any) -> None:
        topic = self.params.map_topic
        try:
            grid = occupancy_grid_to_costmap(msg)
        except TravnavError as exc:
            self.bad_input(topic, exc)
            return
        self._enqueue(grid, topic)

    def on_instruction(self, msg: Any) -> None:
        text = getattr(msg, "data", None)
        if not isinstance(text, str):
            self.bad_input(self.params.instruction_topic, "not_a_string")
            return
        self._enqueue(_TextJob(text), self.params.instruction_topic)

    def on_goal(self, msg: Any) -> None:
        topic = self.params.goal_topic
        try:
            frame_id = str(msg.header.frame_id).lstrip("/")
            x, y = float(msg.pose.position.x), float(msg.pose.position.y)
        except (AttributeError, TypeError, ValueError) as exc:
            self.bad_input(topic, exc)
            return
        if frame_id and frame_id != self.params.world_frame:
            self.bad_input(topic, f"goal_frame:{frame_id}")
            return
        if not (math.isfinite(x) and math.isfinite(y)):
            self.bad_input(topic, "goal_not_finite")
            return
        with self.costmap_lock:
            self.goal = (x, y)
        self.log("info", f"goal set to ({x:.2f}, {y:.2f})")
        self._enqueue("replan", topic)

    def on_contact(self, msg: Any) -> None:
        """A bumper contact: sensor_msgs/PointCloud2 of the touched points (the sim bridge
        sends the front arc of the robot's rim). Converted and checked here, marked and
        replanned in the worker, in arrival order with the frames. An unset stamp is taken
        (a contact is never dropped for it): the world frame needs no time, another frame is
        transformed at the latest common time."""
        topic = self.params.contact_topic
        try:
            frame_id = str(msg.header.frame_id).strip().lstrip("/")
            stamp_ns = msgs.stamp_to_ns(msg.header.stamp)
            pts = msgs.pointcloud2_to_points(msg)
        except (MessageError, AttributeError, TypeError, ValueError) as exc:
            self.bad_input(topic, exc)
            return
        pts = pts[np.isfinite(pts).all(axis=1)]
        if not len(pts):
            self.bad_input(topic, "no_finite_point")
            return
        self._enqueue(_ContactJob(pts, frame_id or self.params.world_frame, stamp_ns,
                                  time.monotonic()), topic)

    def on_detections(self, msg: Any) -> None:
        topic = self.params.detections_topic
        ns = self._stamp(msg, topic)
        if ns is None:
            return
        try:
            msgs.detections_from_msg(msg)
        except TravnavError as exc:
            self.bad_input(topic, exc)
            return
        with self._arrived:
            self._detections[ns] = msg
            while len(self._detections) > 4 * self.params.frame_queue_size:
                del self._detections[min(self._detections)]
            self._arrived.notify_all()

    # -- the map and the navigator -----------------------------------------------------------
    def set_static_map(self, grid: Costmap2D, source: str = "") -> None:
        """Install a static map: the first builds the costmap and the navigator; one of the
        same geometry replaces the static layer's map; another geometry rebuilds both."""
        with self.costmap_lock:
            old = self._static_map
            if old is not None and old.data.shape == grid.data.shape and \
                    old.resolution == grid.resolution and old.origin_x == grid.origin_x and \
                    old.origin_y == grid.origin_y:
                if np.array_equal(old.data, grid.data):
                    return
                layer = self.nav.costmap.static_layer if self.nav is not None else None
                if layer is not None:
                    layer.map = grid
                    layer.reset()
                self._static_map = grid
                return
            parse = self.nav.parse if self.nav is not None else None
            if self.nav is not None:
                self.nav.close(1.0)
                self.log("warn", f"static map geometry changed ({source}): costmap rebuilt")
            p = self.params
            layered = LayeredCostmap(grid, p.costmap)
            self.nav = Navigator(
                layered, self.detector, parser=self.parser,
                segmentation=SegmentationOptions(use_masks=p.use_masks,
                                                 min_traversable_score=p.min_traversable_score),
                planner=PlannerConfig(goal_tolerance=p.goal_tolerance),
                async_detection=self.detector is not None, avoid=p.avoid)
            self._static_map = grid
            if parse is not None and parse.text:
                self.nav.instruct(parse.text)
            elif self._pending_text is not None:
                self._instruct(self._pending_text)
                self._pending_text = None
            self.costmap_version += 1
        self.log("info", f"static map {grid.size_x}x{grid.size_y} at {grid.resolution:.4g} m "
                         f"from {source or 'the map topic'}")

    def _instruct(self, text: str) -> None:
        if self.nav is None:
            self._pending_text = text
            return
        try:
            with self.costmap_lock:
                parse = self.nav.instruct(text)
                self.costmap_version += 1
        except TravnavError as exc:
            self.bad_input(self.params.instruction_topic, exc)
            return
        self.counts["instructions"] += 1
        doc = {"text": text, **parse.to_dict(), "prompts": self.nav.prompts}
        self.publish("landmarks", msg_class("std_msgs/msg/String")(data=json.dumps(doc)))
        self.log("info", f"instruction {text!r}: landmarks "
                         f"{[(lm.name, lm.traversable) for lm in parse.landmarks]}")

    # -- the worker ------------------------------------------------------------------------
    def _run(self) -> None:
        while True:
            job = self._jobs.get()
            try:
                if job is _STOP:
                    return
                if isinstance(job, _FrameJob):
                    self._frame_job(job)
                elif isinstance(job, _TextJob):
                    self._instruct(job.text)
                elif isinstance(job, _ContactJob):
                    self._contact_job(job)
                elif isinstance(job, Costmap2D):
                    self.set_static_map(job, self.params.map_topic)
                elif job == "replan" and self.last_stamp_ns is not None:
                    self._plan(self.last_stamp_ns)
            except Exception as exc:  # the worker must survive anything a message causes
                self.bad_input("worker", exc)
            finally:
                self._jobs.task_done()

    def _wait(self, ready: Callable[[], bool], deadline: float) -> bool:
        with self._arrived:
            while not ready():
                left = deadline - time.monotonic()
                if left <= 0 or self._closed:
                    return ready()
                self._arrived.wait(min(left, 0.05))
        return True

    def _frame_job(self, job: _FrameJob) -> None:
        p = self.params
        if self.nav is None:
            self.bad_input(p.scan_topic, "no_map_yet")
            return
        if self._camera_info is None:  # topics race: give the calibration a moment
            self._wait(lambda: self._camera_info is not None, job.t_arrival + p.tf_timeout_s)
        if self._camera_info is None:
            self.bad_input(p.camera_info_topic, "no_camera_info_yet")
            return
        detections: list[Detection] | None = None
        if p.detector == "topic":
            self._wait(lambda: job.image_ns in self._detections,
                       job.t_arrival + p.detections_timeout_s)
            with self._arrived:
                rec = self._detections.pop(job.image_ns, None)
            if rec is not None:
                detections = msgs.detections_from_msg(rec)
            else:
                self.counts["unjudged"] += 1
        frame = self._assemble(job, detections)
        if frame is None:
            return
        with self.costmap_lock:
            nav = self.nav
            fr = nav.process(frame)
            self.costmap_version += 1
            self.last_stamp_ns = frame.stamp_ns
        self.counts["frames"] += 1
        self.latency_s.append(time.monotonic() - job.t_arrival)
        if len(self.latency_s) > 10_000:
            del self.latency_s[:5_000]
        for r in (*fr.late, fr):
            self._publish_frame(frame if r is fr else None, r)
        if p.replan:
            self._plan(frame.stamp_ns)

    def _assemble(self, job: _FrameJob, detections: list[Detection] | None) -> Frame | None:
        p = self.params
        deadline = job.t_arrival + p.tf_timeout_s
        try:
            self.assembler.set_camera_info(self._camera_info)
        except TravnavError as exc:
            self.bad_input(p.camera_info_topic, exc)
            return None
        try:
            return self._with_tf(deadline, lambda: self.assembler.frame(job.scan, job.image,
                                                                        detections))
        except TransformError as exc:
            self.bad_input(p.scan_topic, exc)
            return None
        except TravnavError as exc:
            self.bad_input(p.image_topic if "Image" in str(exc) else p.scan_topic, exc)
            return None

    def _with_tf(self, deadline: float, fn: Callable[[], _R]) -> _R:
        """``fn()`` under the tf lock; while it fails for a transform that may still arrive
        (tf2's MessageFilter: in the future, an unknown or unconnected frame) and the
        monotonic ``deadline`` is ahead, wait for the next tf message and try again. Raises
        its last TransformError."""
        while True:
            try:
                with self._tf_lock:
                    return fn()
            except TransformError as exc:
                if exc.reason in ("in_future", "unknown_frame", "not_connected") and \
                        time.monotonic() < deadline and not self._closed:
                    with self._arrived:
                        self._arrived.wait(0.02)
                    continue
                raise

    def _contact_job(self, job: _ContactJob) -> None:
        """Mark a contact lethal (:meth:`Navigator.contact`), log it, replan."""
        p = self.params
        topic = p.contact_topic
        where = f"{len(job.points)} points in {job.frame_id!r}"
        if self.nav is None:
            self.bad_input(topic, "no_map_yet")
            self.log("error", f"{topic}: bumper contact ({where}) before any map: not "
                              f"marked")
            return
        xy = self._contact_in_world(job)
        if xy is None:
            return
        with self.costmap_lock:
            nav = self.nav
            layer = nav.costmap.contact_layer
            before = int(np.count_nonzero(layer.marked)) if layer is not None else 0
            declared = nav.contact(xy)
            new = (int(np.count_nonzero(layer.marked)) - before) if layer is not None else 0
            self.costmap_version += 1
        self.counts["contacts"] += 1
        if declared:
            self.counts["contacts_on_cleared"] += 1
        cx, cy = (float(v) for v in xy.mean(axis=0))
        text = (f"{topic}: bumper contact at ({cx:.2f}, {cy:.2f}) in {p.world_frame} "
                f"({len(xy)} points, {new} cells newly lethal)")
        if declared:
            text += ("; the action-aware layer had cleared a cell of it: something declared "
                     "traversable is solid")
        if layer is None:
            self.log("error", f"{text}: the costmap has no contact_layer (costmap.plugins): "
                              f"nothing marked")
        else:
            self.log("warn", f"{text}; replanning")
        if self.last_stamp_ns is not None:
            self._plan(self.last_stamp_ns)

    def _contact_in_world(self, job: _ContactJob) -> np.ndarray | None:
        """(N, 2) world-frame x, y of a contact; waits for its transform up to
        ``tf_timeout_s`` as frames do; None (logged as an error) when there is none."""
        p = self.params
        if job.frame_id == p.world_frame:
            return np.ascontiguousarray(job.points[:, :2], dtype=np.float64)
        deadline = job.t_arrival + p.tf_timeout_s
        try:
            T = self._with_tf(deadline, lambda: self.tf.lookup(p.world_frame, job.frame_id,
                                                               job.stamp_ns))
        except TransformError as exc:
            self.bad_input(p.contact_topic, exc)
            self.log("error", f"{p.contact_topic}: bumper contact ({len(job.points)} "
                              f"points in {job.frame_id!r}) not marked: no transform "
                              f"{p.world_frame} <- {job.frame_id}: {exc}")
            return None
        world = job.points @ T[:3, :3].T + T[:3, 3]
        return np.ascontiguousarray(world[:, :2], dtype=np.float64)

    def base_pose(self, stamp_ns: int) -> tuple[float, float, float] | None:
        """(x, y, yaw) of the base frame in the world frame at ``stamp_ns``, if known."""
        try:
            with self._tf_lock:
                T = self.tf.lookup(self.params.world_frame, self.params.base_frame, stamp_ns)
        except TransformError:
            return None
        return float(T[0, 3]), float(T[1, 3]), math.atan2(T[1, 0], T[0, 0])

    def _plan(self, stamp_ns: int) -> None:
        if self.nav is None:
            return
        with self.costmap_lock:
            goal = self.goal
        if goal is None:
            return
        start = self.base_pose(stamp_ns)
        frame_id = self.params.world_frame
        if start is None:
            status: dict[str, Any] = {"stamp_ns": stamp_ns, "found": False,
                                      "reason": "no_start_pose", "goal": list(goal)}
            result: PlanPath | NoPath | None = None
        else:
            t0 = time.perf_counter()
            with self.costmap_lock:  # the planner reads the costmap the worker writes
                result = self.nav.plan(start[:2], goal)
            plan_ms = (time.perf_counter() - t0) * 1e3
            status = {"stamp_ns": stamp_ns, "found": bool(result.found),
                      "start": [round(v, 4) for v in start], "goal": list(goal),
                      "plan_ms": round(plan_ms, 2)}
            if isinstance(result, PlanPath):
                status.update(length_m=round(float(result.length_m), 4),
                              cost=round(float(result.cost), 4),
                              waypoints=int(len(result.waypoints)))
                self.publish("plan", msgs.path_to_msg(result.waypoints, stamp_ns, frame_id))
            else:
                status["reason"] = str(getattr(result, "reason", "no_path"))
        prev = self.last_plan_status
        if prev is None or prev.get("found") != status["found"] or \
                prev.get("reason") != status.get("reason"):
            self.log("info", "path found" if status["found"]
                     else f"no path: {status.get('reason')}")
        self.last_plan, self.last_plan_status = result, status
        self.publish("plan_status", msg_class("std_msgs/msg/String")(data=json.dumps(status)))

    def _publish_frame(self, frame: Frame | None, fr: FrameResult) -> None:
        frame_id = self.params.world_frame
        keep = fr.hit & np.isfinite(fr.points_world).all(axis=1)
        if self.has_subscribers("points"):
            self.publish("points", msgs.points_to_pointcloud2(
                fr.points_world[keep], fr.stamp_ns, frame_id,
                extra={"traversable": fr.traversable[keep].astype(np.uint8)}))
        if fr.detections and self.has_subscribers("markers"):
            self.publish("markers", detection_markers(fr, frame_id))
        if frame is not None and self.has_subscribers("annotated_image"):
            self.publish("annotated_image", annotated_image(frame, fr))

    # -- timers -------------------------------------------------------------------------------
    def costmap_outputs(self, updates: bool = True) -> list[tuple[str, Any]]:
        """What the costmap timer publishes: the whole map, or (``always_send_full_costmap``
        false, ``updates`` possible, same geometry as the last whole map) a
        map_msgs/OccupancyGridUpdate of the changed bounding box, as nav2's costmap
        publisher does; nothing when nothing changed."""
        full_always = self.params.always_send_full_costmap or not updates
        with self.costmap_lock:
            if self.nav is None or self.costmap_version == self._published_version:
                return []
            self._published_version = self.costmap_version
            stamp = self.last_stamp_ns if self.last_stamp_ns is not None else 0
            cm = self.nav.costmap.costmap
            grid = msgs.costmap_to_occupancy_grid(cm, stamp, self.params.world_frame)
        data = np.asarray(grid.data).reshape(cm.data.shape)
        prev = self._sent_grid
        geometry = (cm.data.shape, cm.resolution, cm.origin_x, cm.origin_y)
        if full_always or prev is None or prev[0] != geometry:
            self._sent_grid = (geometry, data)
            return [("costmap", grid)]
        changed = np.argwhere(data != prev[1])
        if not len(changed):
            return []
        (y0, x0), (y1, x1) = changed.min(axis=0), changed.max(axis=0) + 1
        self._sent_grid = (geometry, data)
        update = msg_class("map_msgs/msg/OccupancyGridUpdate")(
            header=grid.header, x=int(x0), y=int(y0), width=int(x1 - x0), height=int(y1 - y0),
            data=np.ascontiguousarray(data[y0:y1, x0:x1]).reshape(-1))
        return [("costmap_updates", update)]

    def stats(self) -> dict[str, Any]:
        """Counters: messages, frames, bad input per topic and cause, async detection."""
        bad: dict[str, dict[str, int]] = {}
        for (topic, cause), n in sorted(self.bad.items()):
            bad.setdefault(topic, {})[cause] = n
        lat = np.asarray(self.latency_s[-500:]) * 1e3
        out: dict[str, Any] = {
            "counts": dict(self.counts), "bad": bad, "queued": self._jobs.qsize(),
            "last_stamp_ns": self.last_stamp_ns,
            "latency_ms": ({"p50": round(float(np.percentile(lat, 50)), 2),
                            "p95": round(float(np.percentile(lat, 95)), 2)} if lat.size else {}),
            "plan": self.last_plan_status,
            "sync": {"dropped": list(self._sync.dropped), "late": list(self._sync.late),
                     "unmatched": list(self._sync.unmatched)},
        }
        if self.nav is not None and self.nav.async_stats is not None:
            a = self.nav.async_stats
            out["async"] = {"applied": a.applied, "discarded": a.discarded,
                            "buffered": a.buffered, "forgotten": a.forgotten}
        return out


def detection_markers(fr: FrameResult, frame_id: str) -> Any:
    """visualization_msgs/MarkerArray: per detection, its LiDAR points (green traversable,
    red not) and a text label at their centroid; a DELETEALL first clears the last frame's."""
    C = msg_class
    stamp = fr.stamp_ns
    hdr = msgs.header(stamp, frame_id)
    proj = fr.projection
    markers = [C("visualization_msgs/msg/Marker")(**_marker_fields(hdr, "", 0, 3))]
    for i, det in enumerate(fr.detections):
        inside = (proj.valid & fr.hit & (np.abs(proj.u - det.cx) <= det.w / 2)
                  & (np.abs(proj.v - det.cy) <= det.h / 2))
        pts = fr.points_world[inside]
        if not len(pts):
            continue
        trav = fr.traversable[inside]
        colours = [_colour(0.1, 0.8, 0.1) if t else _colour(0.9, 0.1, 0.1) for t in trav]
        points = [C("geometry_msgs/msg/Point")(x=float(p[0]), y=float(p[1]), z=float(p[2]))
                  for p in pts]
        m = _marker_fields(hdr, "travnav_points", i, 0, kind=7)  # SPHERE_LIST
        m.update(points=points, colors=colours,
                 scale=C("geometry_msgs/msg/Vector3")(x=0.05, y=0.05, z=0.05))
        markers.append(C("visualization_msgs/msg/Marker")(**m))
        c = pts.mean(axis=0)
        t = _marker_fields(hdr, "travnav_labels", i, 0, kind=9)  # TEXT_VIEW_FACING
        t.update(pose=msgs.path_to_msg([[c[0], c[1], c[2] + 0.4]], stamp, frame_id)
                 .poses[0].pose,
                 text=f"{det.label} {det.score:.2f} "
                      f"{'traversable' if trav.any() else 'obstacle'}",
                 scale=C("geometry_msgs/msg/Vector3")(x=0.0, y=0.0, z=0.2))
        markers.append(C("visualization_msgs/msg/Marker")(**t))
    return C("visualization_msgs/msg/MarkerArray")(markers=markers)


def _colour(r: float, g: float, b: float) -> Any:
    return msg_class("std_msgs/msg/ColorRGBA")(r=r, g=g, b=b, a=1.0)


def _marker_fields(hdr: Any, ns: str, mid: int, action: int, kind: int = 0) -> dict[str, Any]:
    C = msg_class
    identity = msgs.path_to_msg([[0.0, 0.0]], 0, "").poses[0].pose
    return dict(header=hdr, ns=ns, id=mid, type=kind, action=action, pose=identity,
                scale=C("geometry_msgs/msg/Vector3")(x=1.0, y=1.0, z=1.0),
                color=_colour(1.0, 1.0, 1.0),
                lifetime=C("builtin_interfaces/msg/Duration")(sec=0, nanosec=0),
                frame_locked=False, points=[], colors=[], texture_resource="",
                texture=C("sensor_msgs/msg/CompressedImage")(
                    header=msgs.header(0, ""), format="", data=np.zeros(0, np.uint8)),
                uv_coordinates=[], text="", mesh_resource="",
                mesh_file=C("visualization_msgs/msg/MeshFile")(filename="",
                                                               data=np.zeros(0, np.uint8)),
                mesh_use_embedded_materials=False)


def annotated_image(frame: Frame, fr: FrameResult) -> Any:
    """sensor_msgs/Image (rgb8) of the frame's image with the detection boxes drawn (green:
    a traversable prompt, red: not) and the LiDAR points coloured by the decision."""
    from PIL import Image, ImageDraw

    img = Image.fromarray(frame.image)
    draw = ImageDraw.Draw(img)
    proj = fr.projection
    vis = proj.valid & fr.hit
    for u, v, t in zip(proj.u[vis], proj.v[vis], fr.traversable[vis], strict=True):
        draw.point((float(u), float(v)), fill=(0, 255, 0) if t else (255, 0, 0))
    for det in fr.detections:
        box = (det.cx - det.w / 2, det.cy - det.h / 2, det.cx + det.w / 2, det.cy + det.h / 2)
        draw.rectangle(box, outline=(0, 200, 255), width=2)
        draw.text((box[0] + 3, box[1] + 3), f"{det.label} {det.score:.2f}", fill=(0, 200, 255))
    return msgs.rgb_to_image(np.asarray(img), fr.stamp_ns, frame.camera_frame)
