"""Frames from a recorded robot log: ROS 1 ``.bag``, ROS 2 bag directories (sqlite3 or MCAP)
and bare ``.mcap`` files, read with rosbags' AnyReader (no ROS installation).

Offline, the whole log is known, so the source reads it in two passes: first the light
topics (tf, tf_static, odometry, camera_info, detections, instructions, goals) and the stamps
of every scan and image; it pairs scans with images (``match_nearest``, message_filters'
ApproximateTime for a log), then reads the paired scans and images again and yields frames in
scan order. The transform buffer then holds the whole log and can interpolate at any stamp.
Everything the source cannot use is a counted skip with its reason; a log it cannot read at
all is a :class:`BagError` naming the file (and topic and stamp where known).
"""

from __future__ import annotations

import contextlib
import math
from bisect import bisect_right
from collections import Counter
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import field_validator

from travnav.errors import MessageError, TransformError, TravnavError, config_dataclass
from travnav.frames import Frame
from travnav.io.assemble import FrameAssembler
from travnav.io.msgs import detections_from_msg, pose_to_matrix, stamp_to_ns
from travnav.io.sync import match_nearest
from travnav.io.tf import TransformBuffer
from travnav.io.typestore import typestore
from travnav.perception.types import Detection

#: Message types per role, ROS 2 names (ROS 1 bags are normalised to these by rosbags).
ROLE_TYPES: dict[str, tuple[str, ...]] = {
    "scan": ("sensor_msgs/msg/LaserScan", "sensor_msgs/msg/PointCloud2"),
    "image": ("sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage"),
    "camera_info": ("sensor_msgs/msg/CameraInfo",),
    "tf": ("tf2_msgs/msg/TFMessage",),
    "odom": ("nav_msgs/msg/Odometry",),
    "detections": ("vision_msgs/msg/Detection2DArray",),
    "instruction": ("std_msgs/msg/String",),
    "goal": ("geometry_msgs/msg/PoseStamped",),
}
#: Roles a replay cannot do without.
REQUIRED = ("scan", "image", "camera_info")


class BagError(TravnavError, OSError):
    """A log that cannot be opened or read (missing, truncated, corrupt, unknown format)."""


@config_dataclass(frozen=False)
class BagOptions:
    """What to read. Topics are auto-detected by message type unless given here (role ->
    topic, roles as :data:`ROLE_TYPES`); ``slop_s`` pairs a scan with an image at most that many
    seconds apart; ``start_s`` / ``end_s`` (seconds from the log's first message) bound the
    replay."""

    topics: dict[str, str] = field(default_factory=dict)
    world_frame: str = "map"
    base_frame: str = "base_link"
    slop_s: float = 0.05  # checked by BagSource (a BagError naming --slop)
    start_s: float | None = None
    end_s: float | None = None
    recorded_detections: bool | None = None  # None: use them when the log has them

    @field_validator("topics")
    @classmethod
    def _roles(cls, topics: dict[str, str]) -> dict[str, str]:
        unknown = sorted(set(topics) - set(ROLE_TYPES))
        if unknown:
            raise ValueError(f"unknown role(s) {unknown}; expected some of {list(ROLE_TYPES)}")
        return topics

    @field_validator("start_s", "end_s")
    @classmethod
    def _seconds(cls, v: float | None) -> float | None:
        if v is not None and not (math.isfinite(v) and v >= 0):
            raise ValueError("must be None or a finite number of seconds >= 0")
        return v


@dataclass
class Timed:
    """A light message with its stamp (header stamp, or log time where it has no header) and
    the topic it came from."""

    stamp_ns: int
    msg: Any
    source: str = ""


@dataclass
class BagIndex:
    """What pass 1 found."""

    topics: dict[str, str]
    all_topics: dict[str, str]
    scan_stamps: list[int]
    image_stamps: list[int]
    camera_infos: list[Timed]
    detections: dict[int, Any]
    instructions: list[Timed]
    goals: list[Timed]
    tf_messages: list[tuple[Timed, bool]]
    start_ns: int
    end_ns: int


class BagSource:
    """Frames of one log. Use as a context manager; iterate :meth:`frames`.

    ``skips`` counts what could not become a frame, by reason; ``events`` yields instructions
    and goals in time order alongside frames (see :meth:`frames`).
    """

    def __init__(self, path: str | Path, options: BagOptions | None = None) -> None:
        self.path = Path(path)
        self.options = options or BagOptions()
        if not self.path.exists():
            raise BagError(f"{self.path}: no such bag (a ROS 1 .bag, a ROS 2 bag directory or "
                           f"an .mcap file)")
        if self.options.slop_s is None or not (math.isfinite(self.options.slop_s)
                                               and self.options.slop_s >= 0):
            raise BagError(f"{self.path}: --slop must be a finite number of seconds >= 0, got "
                           f"{self.options.slop_s!r}")
        self.skips: Counter[str] = Counter()
        #: The first error text of each skip reason, so a user sees why frames were skipped.
        self.skip_examples: dict[str, str] = {}
        self._info_stamps: list[int] = []
        #: Frames whose image has no recorded detection (processed as unjudged scans).
        self.unjudged = 0
        self.tf = TransformBuffer(cache_time_ns=2**62)
        self.assembler = FrameAssembler(self.options.world_frame, self.tf)
        self._reader: Any = None
        self.index: BagIndex | None = None

    # -- lifetime -------------------------------------------------------------------------
    def __enter__(self) -> BagSource:
        self.open()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def open(self) -> None:
        from rosbags.highlevel import AnyReader

        try:
            reader = AnyReader([self.path], default_typestore=typestore())
            reader.open()
        except Exception as exc:  # rosbags raises many types for damaged files
            raise BagError(f"{self.path}: cannot open the bag: "
                           f"{_reason(exc)}") from None
        self._reader = reader

    def close(self) -> None:
        if self._reader is not None:
            with contextlib.suppress(Exception):  # closing a damaged bag must not mask the cause
                self._reader.close()
            self._reader = None

    # -- pass 1 ---------------------------------------------------------------------------
    def _connections(self) -> dict[str, list[Any]]:
        """Connections per role: the given topic, else every topic of the role's types (tf:
        /tf and /tf_static)."""
        reader = self._reader
        by_topic: dict[str, list[Any]] = {}
        for c in reader.connections:
            by_topic.setdefault(c.topic, []).append(c)
        chosen: dict[str, list[Any]] = {}
        given = self.options.topics
        for role, types in ROLE_TYPES.items():
            if role in given:
                topic = given[role]
                if topic not in by_topic:
                    raise BagError(f"{self.path}: topic {topic!r} (for {role}) is not in the bag; "
                                   f"it has {_topic_list(by_topic)}")
                conns = by_topic[topic]
                if conns[0].msgtype not in types:
                    raise BagError(f"{self.path}: topic {topic!r} has type "
                                   f"{conns[0].msgtype}, but {role} needs one of {types}; "
                                   f"the bag has {_topic_list(by_topic)}")
                chosen[role] = conns
                continue
            matches = [c for c in reader.connections if c.msgtype in types]
            if role in ("tf", "odom", "detections"):
                chosen[role] = matches
                continue
            topics = sorted({c.topic for c in matches})
            if len(topics) > 1:
                preferred = [t for t in topics if t in _DEFAULT_TOPICS.get(role, ())]
                if len(preferred) != 1:
                    raise BagError(f"{self.path}: several {role} topics {topics}; choose one "
                                   f"with --{role.replace('_', '-')}-topic")
                topics = preferred
            chosen[role] = [c for c in matches if c.topic in topics]
        missing = [r for r in REQUIRED if not chosen.get(r)]
        if missing:
            raise BagError(f"{self.path}: no {' / '.join(missing)} topic found (types "
                           f"{', '.join(t for r in missing for t in ROLE_TYPES[r])}); "
                           f"the bag has {_topic_list(by_topic)}")
        return chosen

    def _messages(self, conns: Sequence[Any], start: int | None = None,
                  end: int | None = None, *,
                  count: bool = True) -> Iterator[tuple[Any, int, Any]]:
        """(connection, log time, message) with rosbags' and deserialisation errors turned
        into BagError / counted skips (``count=False``: already counted in an earlier pass)."""
        reader = self._reader
        it = reader.messages(connections=list(conns), start=start, stop=end)
        topic = "?"
        t = None
        while True:
            try:
                conn, t, raw = next(it)
            except StopIteration:
                return
            except Exception as exc:  # a truncated or corrupt chunk
                where = f" after stamp {t}" if t is not None else ""
                raise BagError(f"{self.path}: cannot read {topic}{where}: "
                               f"{_reason(exc)}") from None
            topic = conn.topic
            try:
                msg = reader.deserialize(raw, conn.msgtype)
            except Exception:  # one undecodable message is a counted skip
                if count:
                    self.skips[f"undecodable:{conn.topic}"] += 1
                continue
            yield conn, t, msg

    def scan_index(self) -> BagIndex:
        """Pass 1: light topics in full, stamps of scans and images."""
        if self._reader is None:
            self.open()
        chosen = self._connections()
        reader = self._reader
        opts = self.options
        t0 = reader.start_time
        start = None if opts.start_s is None else t0 + round(opts.start_s * 1e9)
        end = None if opts.end_s is None else t0 + round(opts.end_s * 1e9)
        role_of = {id(c): role for role, cs in chosen.items() for c in cs}
        conns = [c for cs in chosen.values() for c in cs]
        scans: list[int] = []
        images: list[int] = []
        infos: list[Timed] = []
        dets: dict[int, Any] = {}
        instructions: list[Timed] = []
        goals: list[Timed] = []
        tfs: list[tuple[Timed, bool]] = []
        light_roles = ("camera_info", "detections", "instruction", "goal", "tf", "odom")
        heavy = [c for c in conns if role_of[id(c)] in ("scan", "image")]
        light = [c for c in conns if role_of[id(c)] in light_roles]
        # Light topics over the whole log: tf before the window is needed to interpolate.
        for conn, t, msg in self._messages(light):
            role = role_of[id(conn)]
            if role == "tf":
                tfs.append((Timed(t, msg), conn.topic.endswith("tf_static")))
            elif role == "odom":
                tfs.append((Timed(t, msg, conn.topic), False))
            elif role == "camera_info":
                infos.append(Timed(_stamp(msg, t), msg))
            elif role == "detections":
                dets[_stamp(msg, t)] = msg
            elif role == "instruction":
                instructions.append(Timed(t, msg))
            elif role == "goal":
                goals.append(Timed(_stamp(msg, t), msg))
        for conn, _t, msg in self._messages(heavy, start, end):
            try:
                stamp = stamp_to_ns(msg.header.stamp)
            except (MessageError, AttributeError):
                self.skips["bad_header"] += 1
                continue
            (scans if role_of[id(conn)] == "scan" else images).append(stamp)
        self.index = BagIndex(
            topics={r: ", ".join(sorted({c.topic for c in cs})) for r, cs in chosen.items()
                    if cs},
            all_topics={c.topic: c.msgtype for c in reader.connections},
            scan_stamps=scans, image_stamps=images,
            camera_infos=sorted(infos, key=lambda x: x.stamp_ns), detections=dets,
            instructions=instructions, goals=goals, tf_messages=tfs,
            start_ns=reader.start_time, end_ns=reader.end_time)
        self._chosen = chosen
        self._role_of = role_of
        self._window = (start, end)
        self._fill_tf(tfs)
        return self.index

    def _fill_tf(self, tfs: list[tuple[Timed, bool]]) -> None:
        """tf messages first; then nav_msgs/Odometry (``header.frame_id <- child_frame_id``)
        only for child frames no tf message provides and from one Odometry source each, so
        an EKF on /tf and a raw /odom never interleave in one link."""
        tf_children: set[str] = set()
        for timed, _static in tfs:
            if hasattr(timed.msg, "transforms"):
                tf_children.update(str(getattr(t, "child_frame_id", "")).lstrip("/")
                                   for t in getattr(timed.msg, "transforms", ()))
        odom_parent: dict[str, str] = {}
        for timed, static in tfs:
            msg = timed.msg
            try:
                if hasattr(msg, "transforms"):
                    self.tf.add_tf_message(msg, static=static)
                    continue
                child = str(msg.child_frame_id).lstrip("/")
                source = f"{msg.header.frame_id}:{timed.source}"
                if child in tf_children or odom_parent.setdefault(child, source) != source:
                    self.skips["odometry_ignored"] += 1
                    continue
                self.tf.set_transform(pose_to_matrix(msg.pose.pose),
                                      stamp_to_ns(msg.header.stamp), msg.header.frame_id,
                                      child)
            except (TransformError, MessageError, AttributeError) as exc:
                self._skip("bad_transform", exc)

    # -- pass 2 ---------------------------------------------------------------------------
    @property
    def use_recorded_detections(self) -> bool:
        assert self.index is not None
        want = self.options.recorded_detections
        return bool(self.index.detections) if want is None else want

    def frames(self) -> Iterator[Frame]:
        """Every usable frame, in scan order. Unusable pairs are counted in ``skips``."""
        index = self.index if self.index is not None else self.scan_index()
        slop = round(self.options.slop_s * 1e9)
        scans, images = index.scan_stamps, index.image_stamps
        order = sorted(set(scans))
        images_sorted = sorted(set(images))
        sync = match_nearest(order, images_sorted, slop)
        for reason, n in (("duplicate_scan_stamp", len(scans) - len(order)),
                          ("duplicate_image_stamp", len(images) - len(images_sorted)),
                          ("unmatched_scan", len(sync.unmatched_a)),
                          ("unmatched_image", len(sync.unmatched_b))):
            if n:
                self.skips[reason] += n
        want_image = {images_sorted[j]: order[i] for i, j in sync.pairs}
        want_scan = {order[i]: images_sorted[j] for i, j in sync.pairs}
        if not want_scan:
            return
        pending_scans: dict[int, Any] = {}
        pending_images: dict[int, Any] = {}
        heavy = [c for r in ("scan", "image") for c in self._chosen[r]]
        start, end = self._window
        seen_scans: set[int] = set()
        seen_images: set[int] = set()
        for conn, _t, msg in self._messages(heavy, start, end, count=False):
            try:
                stamp = stamp_to_ns(msg.header.stamp)
            except (MessageError, AttributeError):
                continue  # counted in pass 1
            if self._role_of[id(conn)] == "scan":
                if stamp in seen_scans or stamp not in want_scan:
                    continue
                seen_scans.add(stamp)
                partner = want_scan[stamp]
                if partner in pending_images:
                    yield from self._frame(msg, pending_images.pop(partner))
                else:
                    pending_scans[stamp] = msg
            else:
                scan_stamp = want_image.get(stamp)
                if scan_stamp is None or stamp in seen_images:
                    continue
                seen_images.add(stamp)
                if scan_stamp in pending_scans:
                    yield from self._frame(pending_scans.pop(scan_stamp), msg)
                else:
                    pending_images[stamp] = msg

    def _skip(self, reason: str, exc: BaseException) -> None:
        self.skips[reason] += 1
        self.skip_examples.setdefault(reason, _reason(exc))

    def _camera_info_for(self, stamp: int) -> Any:
        """The latest camera_info stamped at or before ``stamp`` (else the first one)."""
        infos = self.index.camera_infos if self.index else []
        if not infos:
            return None
        if len(self._info_stamps) != len(infos):
            self._info_stamps = [t.stamp_ns for t in infos]
        k = bisect_right(self._info_stamps, stamp)
        return infos[max(k - 1, 0)].msg

    def _frame(self, scan: Any, image: Any) -> Iterator[Frame]:
        image_stamp = stamp_to_ns(image.header.stamp)
        info = self._camera_info_for(image_stamp)
        if info is None:
            self.skips["no_camera_info"] += 1
            return
        detections: list[Detection] | None = None
        try:
            self.assembler.set_camera_info(info)
            if self.use_recorded_detections:
                assert self.index is not None
                rec = self.index.detections.get(image_stamp)
                if rec is None:
                    # no detection of this image: the scan still updates the obstacle layer
                    # (the navigator's "unjudged" frames), it just clears nothing
                    self.unjudged += 1
                else:
                    detections = detections_from_msg(rec)
            frame = self.assembler.frame(scan, image, detections)
        except TransformError as exc:
            self._skip(f"tf_{exc.reason}", exc)
            return
        except (MessageError, TravnavError) as exc:
            self._skip("bad_message", exc)
            return
        yield frame

    # -- convenience ----------------------------------------------------------------------
    def base_pose(self, stamp_ns: int) -> tuple[float, float, float] | None:
        """(x, y, yaw) of the base frame in the world frame at ``stamp_ns``, if known."""
        try:
            T = self.tf.lookup(self.options.world_frame, self.options.base_frame, stamp_ns)
        except TransformError:
            return None
        return float(T[0, 3]), float(T[1, 3]), math.atan2(T[1, 0], T[0, 0])


_DEFAULT_TOPICS = {
    "scan": ("/scan",),
    "image": ("/camera/color/image_raw", "/camera/image_raw", "/image_raw"),
    "camera_info": ("/camera/color/camera_info", "/camera/camera_info", "/camera_info"),
    "instruction": ("/instruction",),
    "goal": ("/goal_pose", "/move_base_simple/goal"),
}


def _stamp(msg: Any, fallback: int) -> int:
    header = getattr(msg, "header", None)
    if header is None:
        return fallback
    try:
        return stamp_to_ns(header.stamp)
    except MessageError:
        return fallback


def _topic_list(by_topic: dict[str, list[Any]]) -> str:
    items = [f"{t} ({cs[0].msgtype})" for t, cs in sorted(by_topic.items())]
    return ", ".join(items) if items else "no topics"


def _reason(exc: BaseException) -> str:
    text = str(exc).strip() or type(exc).__name__
    return text if len(text) < 300 else text[:300] + "..."
