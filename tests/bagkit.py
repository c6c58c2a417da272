"""Test support: write tiny recordings in every format travnav reads, read them back, damage them.

The bag-reader tests need real files, and no ROS install is around, so this writes them with
rosbags' own writers (and :class:`travnav.io.mcap_sink.McapSink` for a bare ``.mcap``):

* ``"ros1"``: a ROS 1 ``.bag``; messages are migrated field by field to the ROS 1 layout of the
  same type (a header gains ``seq=0``; ``builtin_interfaces/Time`` is ROS 1 ``time``) with
  rosbags' own converter (``rosbags.convert.converter.migrate_message``), against the Noetic
  store plus vision_msgs 4.x registered in the same layout;
* ``"sqlite3"`` / ``"mcap"``: a rosbag2 directory (metadata.yaml version 9) with that storage;
* ``"mcap-file"``: a bare ``.mcap`` written through McapSink.

:func:`truncate` and :func:`corrupt` damage the single storage file of any of these for the
fault tests; :func:`read_bag` and :func:`assert_msg_equal` check what comes back. The small
builders (:func:`string`, :func:`laser_scan`, :func:`tf_message`, :func:`detections`,
:func:`occupancy_grid`, :func:`point_cloud`, :func:`path`) make valid ROS 2 messages of the
types travnav reads and writes; :func:`sample_messages` is a ready mixed recording.
"""

from __future__ import annotations

import dataclasses
import math
import random
from collections.abc import Iterable
from functools import cache
from pathlib import Path

import numpy as np
from rosbags.convert.converter import migrate_message
from rosbags.highlevel import AnyReader
from rosbags.interfaces import (
    Connection,
    Nodetype,
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.store import Typestore

from travnav.io.mcap_sink import McapSink
from travnav.io.typestore import msg_class, register_vision_msgs, typestore

#: The formats :func:`write_bag` writes.
FORMATS = ("ros1", "sqlite3", "mcap", "mcap-file")

#: One message to write: (topic, typename, stamp_ns, ROS 2 message object).
BagMessage = tuple[str, str, int, object]

#: Topics written latched unless told otherwise (ROS 1 latching / ROS 2 transient-local).
LATCHED_TOPICS = frozenset({"/tf_static", "/map"})

_INF = QosTime(9223372036, 854775807)


def _qos(*, latched: bool) -> list[Qos]:
    """The rosbag2 offered QoS list McapSink also writes (transient-local when latched)."""
    return [Qos(QosHistory.KEEP_LAST, 1 if latched else 10, QosReliability.RELIABLE,
                QosDurability.TRANSIENT_LOCAL if latched else QosDurability.VOLATILE,
                _INF, _INF, QosLiveliness.AUTOMATIC, _INF,
                avoid_ros_namespace_conventions=False)]


@cache
def ros1_typestore() -> Typestore:
    """ROS 1 Noetic types plus vision_msgs 4.x and tf2_msgs/TFMessage, which rosbags' Noetic
    store lacks (same fields as in ROS 2; a Header inside them is ROS 1's, with ``seq``)."""
    store = register_vision_msgs(get_typestore(Stores.ROS1_NOETIC))
    _copy_missing(store, "tf2_msgs/msg/TFMessage")
    return store


def _copy_missing(store: Typestore, typename: str) -> None:
    """Register ``typename`` and its missing dependencies in ``store`` from the ROS 2 store."""
    if typename in store.fielddefs:
        return
    fielddef = typestore().fielddefs[typename]
    for _, desc in fielddef[1]:
        inner = desc[1][0] if desc[0] in {Nodetype.ARRAY, Nodetype.SEQUENCE} else desc
        if inner[0] == Nodetype.NAME:
            _copy_missing(store, inner[1])
    store.register({typename: fielddef})


def to_ros1(msg: object, typename: str) -> object:
    """``msg`` (a ROS 2 message of ``typename``) converted to the ROS 1 message of that type."""
    return migrate_message(typestore(), ros1_typestore(), typename, typename, {}, msg)


def write_bag(path: Path, fmt: str, messages: Iterable[BagMessage], *,
              latched: Iterable[str] = LATCHED_TOPICS) -> Path:
    """Write ``messages`` to a new recording at ``path`` in ``fmt`` (one of :data:`FORMATS`).

    ``path`` is the ``.bag`` file for "ros1", the bag directory for "sqlite3" and "mcap", the
    ``.mcap`` file for "mcap-file"; it must not exist yet. Topics in ``latched`` are written
    latched. Returns ``path``.
    """
    path = Path(path)
    if fmt not in FORMATS:
        raise ValueError(f"unknown bag format {fmt!r}; expected one of {FORMATS}")
    if path.exists():
        raise FileExistsError(f"{path} exists already")
    suffix = {"ros1": ".bag", "mcap-file": ".mcap"}.get(fmt)
    if suffix and path.suffix != suffix:
        raise ValueError(f"a {fmt} recording must be named *{suffix}, got {path.name}")
    latched = frozenset(latched)
    if fmt == "ros1":
        _write_ros1(path, messages, latched)
    elif fmt == "mcap-file":
        with McapSink(path) as sink:
            for topic, typename, stamp, msg in messages:
                sink.write(topic, msg, stamp, typename=typename, latched=topic in latched)
    else:
        plugin = StoragePlugin.SQLITE3 if fmt == "sqlite3" else StoragePlugin.MCAP
        _write_ros2(path, plugin, messages, latched)
    return path


def _write_ros1(path: Path, messages: Iterable[BagMessage], latched: frozenset[str]) -> None:
    store = ros1_typestore()
    conns: dict[tuple[str, str], Connection] = {}
    with Writer1(path) as writer:
        for topic, typename, stamp, msg in messages:
            conn = conns.get((topic, typename))
            if conn is None:
                conn = writer.add_connection(topic, typename, typestore=store,
                                             latching=int(topic in latched))
                conns[(topic, typename)] = conn
            writer.write(conn, stamp, store.serialize_ros1(to_ros1(msg, typename), typename))


def _write_ros2(path: Path, plugin: StoragePlugin, messages: Iterable[BagMessage],
                latched: frozenset[str]) -> None:
    store = typestore()
    conns: dict[tuple[str, str], Connection] = {}
    with Writer2(path, version=9, storage_plugin=plugin) as writer:
        for topic, typename, stamp, msg in messages:
            conn = conns.get((topic, typename))
            if conn is None:
                conn = writer.add_connection(topic, typename, typestore=store,
                                             offered_qos_profiles=_qos(latched=topic in latched))
                conns[(topic, typename)] = conn
            writer.write(conn, stamp, store.serialize_cdr(msg, typename))


def read_bag(path: Path) -> list[BagMessage]:
    """Every message of the recording at ``path`` through rosbags' AnyReader, in time order.

    ROS 1 bags come back in their ROS 1 layout (headers carry ``seq``).
    """
    with AnyReader([Path(path)], default_typestore=typestore()) as reader:
        return [(conn.topic, conn.msgtype, stamp, reader.deserialize(raw, conn.msgtype))
                for conn, stamp, raw in reader.messages()]


def storage_file(path: Path) -> Path:
    """The single storage file of a recording: the file itself, or the .db3/.mcap in a dir."""
    path = Path(path)
    if path.is_file():
        return path
    found = [p for p in path.iterdir() if p.suffix in {".db3", ".mcap"}] if path.is_dir() else []
    if len(found) != 1:
        raise ValueError(f"{path}: expected one .db3 or .mcap storage file, found {found}")
    return found[0]


def truncate(path: Path, keep_fraction: float) -> Path:
    """Cut the storage file of ``path`` to ``keep_fraction`` (0..1) of its size; return it."""
    if not 0.0 <= keep_fraction <= 1.0:
        raise ValueError(f"keep_fraction must be in [0, 1], got {keep_fraction}")
    target = storage_file(path)
    size = target.stat().st_size
    with target.open("r+b") as fh:
        fh.truncate(int(size * keep_fraction))
    return target


def corrupt(path: Path, offset: int, nbytes: int, seed: int) -> Path:
    """Change ``nbytes`` bytes of the storage file of ``path`` from ``offset`` on; return it.

    A negative ``offset`` counts from the end. Every byte in the range is XORed with a nonzero
    value drawn from ``seed``, so each one really changes and the damage is reproducible.
    """
    target = storage_file(path)
    data = bytearray(target.read_bytes())
    start = offset + len(data) if offset < 0 else offset
    if nbytes < 0 or start < 0 or start + nbytes > len(data):
        raise ValueError(f"{target}: bytes [{offset}, +{nbytes}) out of range "
                         f"(size {len(data)})")
    rng = random.Random(seed)
    for i in range(start, start + nbytes):
        data[i] ^= rng.randrange(1, 256)
    target.write_bytes(bytes(data))
    return target


def assert_msg_equal(actual: object, expected: object, where: str = "msg") -> None:
    """Assert two rosbags messages (maybe from different type stores) hold the same values.

    Compares field by field; float fields match if equal as float64 or after rounding to
    float32 (a float32 field given a Python float), arrays element-wise with NaN == NaN. A
    ``seq`` present only in ``actual`` (a ROS 1 header read back) is ignored.
    """
    if dataclasses.is_dataclass(expected):
        assert dataclasses.is_dataclass(actual), f"{where}: expected a message, got {actual!r}"
        want = {f.name for f in dataclasses.fields(expected)}
        have = {f.name for f in dataclasses.fields(actual)}
        assert have - want <= {"seq"}, f"{where}: extra fields {sorted(have - want)}"
        assert want <= have, f"{where}: missing fields {sorted(want - have)}"
        for name in sorted(want):
            assert_msg_equal(getattr(actual, name), getattr(expected, name), f"{where}.{name}")
    elif isinstance(expected, np.ndarray):
        got = np.asarray(actual)
        assert got.shape == expected.shape, f"{where}: shape {got.shape} != {expected.shape}"
        if expected.dtype.kind == "f":
            ok = np.array_equal(got.astype(expected.dtype), expected, equal_nan=True)
        else:
            ok = np.array_equal(got, expected)
        assert ok, f"{where}: {got!r} != {expected!r}"
    elif isinstance(expected, list | tuple):
        assert len(actual) == len(expected), f"{where}: length {len(actual)} != {len(expected)}"
        for i, (a, e) in enumerate(zip(actual, expected, strict=True)):
            assert_msg_equal(a, e, f"{where}[{i}]")
    elif isinstance(expected, float):
        same = (actual == expected or np.float32(actual) == np.float32(expected)
                or (math.isnan(actual) and math.isnan(expected)))
        assert same, f"{where}: {actual!r} != {expected!r}"
    else:
        assert actual == expected, f"{where}: {actual!r} != {expected!r}"


# -- message builders ---------------------------------------------------------------------------


def time_msg(stamp_ns: int) -> object:
    """``builtin_interfaces/msg/Time`` of ``stamp_ns``."""
    return msg_class("builtin_interfaces/msg/Time")(sec=stamp_ns // 10**9,
                                                    nanosec=stamp_ns % 10**9)


def header(stamp_ns: int, frame_id: str) -> object:
    """ROS 2 ``std_msgs/msg/Header``."""
    return msg_class("std_msgs/msg/Header")(stamp=time_msg(stamp_ns), frame_id=frame_id)


def pose(x: float = 0.0, y: float = 0.0, z: float = 0.0, qz: float = 0.0,
         qw: float = 1.0) -> object:
    """``geometry_msgs/msg/Pose`` at (x, y, z) with quaternion (0, 0, qz, qw)."""
    return msg_class("geometry_msgs/msg/Pose")(
        position=msg_class("geometry_msgs/msg/Point")(x=x, y=y, z=z),
        orientation=msg_class("geometry_msgs/msg/Quaternion")(x=0.0, y=0.0, z=qz, w=qw))


def string(text: str) -> object:
    """``std_msgs/msg/String``."""
    return msg_class("std_msgs/msg/String")(data=text)


def laser_scan(stamp_ns: int, ranges: Iterable[float] = (1.0, 1.5, 2.0, float("inf")),
               frame_id: str = "laser") -> object:
    """``sensor_msgs/msg/LaserScan`` over [-pi/2, pi/2] with ``ranges`` (metres)."""
    r = np.asarray(list(ranges), dtype=np.float32)
    n = max(len(r), 2)
    return msg_class("sensor_msgs/msg/LaserScan")(
        header=header(stamp_ns, frame_id), angle_min=-math.pi / 2, angle_max=math.pi / 2,
        angle_increment=math.pi / (n - 1), time_increment=0.0, scan_time=0.1,
        range_min=0.05, range_max=30.0, ranges=r,
        intensities=np.linspace(0.0, 1.0, len(r), dtype=np.float32))


def transform(stamp_ns: int, parent: str, child: str, x: float = 0.0, y: float = 0.0,
              z: float = 0.0, qz: float = 0.0, qw: float = 1.0) -> object:
    """``geometry_msgs/msg/TransformStamped`` from ``parent`` to ``child``."""
    return msg_class("geometry_msgs/msg/TransformStamped")(
        header=header(stamp_ns, parent), child_frame_id=child,
        transform=msg_class("geometry_msgs/msg/Transform")(
            translation=msg_class("geometry_msgs/msg/Vector3")(x=x, y=y, z=z),
            rotation=msg_class("geometry_msgs/msg/Quaternion")(x=0.0, y=0.0, z=qz, w=qw)))


def tf_message(*transforms: object) -> object:
    """``tf2_msgs/msg/TFMessage`` holding ``transforms``."""
    return msg_class("tf2_msgs/msg/TFMessage")(transforms=list(transforms))


def detections(stamp_ns: int, boxes: Iterable[tuple[str, float, float, float, float, float]],
               frame_id: str = "camera") -> object:
    """``vision_msgs/msg/Detection2DArray``; ``boxes`` are (class_id, score, cx, cy, w, h)."""
    items = []
    for i, (label, score, cx, cy, w, h) in enumerate(boxes):
        hyp = msg_class("vision_msgs/msg/ObjectHypothesisWithPose")(
            hypothesis=msg_class("vision_msgs/msg/ObjectHypothesis")(class_id=label,
                                                                     score=score),
            pose=msg_class("geometry_msgs/msg/PoseWithCovariance")(
                pose=pose(), covariance=np.zeros(36, dtype=np.float64)))
        bbox = msg_class("vision_msgs/msg/BoundingBox2D")(
            center=msg_class("vision_msgs/msg/Pose2D")(
                position=msg_class("vision_msgs/msg/Point2D")(x=cx, y=cy), theta=0.0),
            size_x=w, size_y=h)
        items.append(msg_class("vision_msgs/msg/Detection2D")(
            header=header(stamp_ns, frame_id), results=[hyp], bbox=bbox, id=str(i)))
    return msg_class("vision_msgs/msg/Detection2DArray")(header=header(stamp_ns, frame_id),
                                                         detections=items)


def occupancy_grid(stamp_ns: int, cells: np.ndarray, resolution: float = 0.05,
                   frame_id: str = "map") -> object:
    """``nav_msgs/msg/OccupancyGrid`` of int8 ``cells`` (rows = y), origin at (0, 0)."""
    cells = np.asarray(cells, dtype=np.int8)
    info = msg_class("nav_msgs/msg/MapMetaData")(
        map_load_time=time_msg(stamp_ns), resolution=resolution, width=cells.shape[1],
        height=cells.shape[0], origin=pose())
    return msg_class("nav_msgs/msg/OccupancyGrid")(header=header(stamp_ns, frame_id),
                                                   info=info, data=cells.ravel())


def point_cloud(stamp_ns: int, xyz: np.ndarray, frame_id: str = "lidar") -> object:
    """``sensor_msgs/msg/PointCloud2`` of float32 x, y, z points (unorganised, little endian)."""
    pts = np.ascontiguousarray(np.asarray(xyz, dtype="<f4").reshape(-1, 3))
    field = msg_class("sensor_msgs/msg/PointField")
    fields = [field(name=n, offset=4 * i, datatype=7, count=1) for i, n in enumerate("xyz")]
    return msg_class("sensor_msgs/msg/PointCloud2")(
        header=header(stamp_ns, frame_id), height=1, width=len(pts), fields=fields,
        is_bigendian=False, point_step=12, row_step=12 * len(pts),
        data=pts.view(np.uint8).ravel(), is_dense=True)


def path(stamp_ns: int, xy: Iterable[tuple[float, float]], frame_id: str = "map") -> object:
    """``nav_msgs/msg/Path`` through the (x, y) waypoints."""
    poses = [msg_class("geometry_msgs/msg/PoseStamped")(header=header(stamp_ns, frame_id),
                                                        pose=pose(x, y))
             for x, y in xy]
    return msg_class("nav_msgs/msg/Path")(header=header(stamp_ns, frame_id), poses=poses)


def sample_messages(t0_ns: int = 1_700_000_000 * 10**9) -> list[BagMessage]:
    """A small mixed recording (String, LaserScan, TFMessage on /tf and /tf_static,
    Detection2DArray), distinct stamps 10 ms apart from ``t0_ns``, in time order."""
    ms = 10**7
    tf_static = tf_message(transform(t0_ns, "base_link", "laser", x=0.2, z=0.3),
                           transform(t0_ns, "base_link", "camera", x=0.1, z=0.5))
    return [
        ("/tf_static", "tf2_msgs/msg/TFMessage", t0_ns, tf_static),
        ("/chatter", "std_msgs/msg/String", t0_ns + 1 * ms, string("go through the curtain")),
        ("/scan", "sensor_msgs/msg/LaserScan", t0_ns + 2 * ms, laser_scan(t0_ns + 2 * ms)),
        ("/tf", "tf2_msgs/msg/TFMessage", t0_ns + 3 * ms,
         tf_message(transform(t0_ns + 3 * ms, "odom", "base_link", x=1.0, qz=0.6, qw=0.8))),
        ("/detections", "vision_msgs/msg/Detection2DArray", t0_ns + 4 * ms,
         detections(t0_ns + 4 * ms, [("curtain", 0.9, 320.0, 240.0, 100.0, 200.0),
                                     ("chair", 0.25, 10.5, 20.25, 5.0, 6.0)])),
        ("/scan", "sensor_msgs/msg/LaserScan", t0_ns + 5 * ms,
         laser_scan(t0_ns + 5 * ms, ranges=[0.5, float("nan"), 3.25])),
        ("/chatter", "std_msgs/msg/String", t0_ns + 6 * ms, string("")),
    ]
