"""Play a recording onto live ROS 2 topics, frame by frame (what ``ros2 bag play`` does, with
pacing on the node's answer so a test can compare the node with a replay exactly).

Messages go out as the raw CDR stored in the log (rosbags' AnyReader), in log-time order,
grouped by log time; latched topics (``/tf_static`` and anything recorded transient local)
are published transient local. After each group holding a scan, :meth:`BagPlayer.play` calls
``ack(scan_stamp_ns)``, which waits for the node to have processed it.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from itertools import groupby
from pathlib import Path
from typing import Any

from travnav.io.msgs import stamp_to_ns
from travnav.io.typestore import typestore
from travnav.ros.testing import Probe

SCAN_TYPES = ("sensor_msgs/msg/LaserScan", "sensor_msgs/msg/PointCloud2")
SENSOR_TYPES = (*SCAN_TYPES, "sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage",
                "sensor_msgs/msg/CameraInfo")
#: Within one log time: transforms, calibration and detections before the scan and image.
_ORDER = {"tf2_msgs/msg/TFMessage": 0, "sensor_msgs/msg/CameraInfo": 1,
          "vision_msgs/msg/Detection2DArray": 2, "nav_msgs/msg/Odometry": 0}


@dataclass(frozen=True)
class Recorded:
    topic: str
    typename: str
    log_ns: int
    raw: bytes
    latched: bool


def read_recording(path: str | Path) -> list[Recorded]:
    """Every message of the log with its raw CDR, in log-time order."""
    from rosbags.highlevel import AnyReader

    out = []
    with AnyReader([Path(path)], default_typestore=typestore()) as reader:
        for conn, t, raw in reader.messages():
            profiles = getattr(getattr(conn, "ext", None), "offered_qos_profiles", None) or []
            latched = conn.topic == "/tf_static" or any(
                getattr(getattr(q, "durability", None), "name", "") == "TRANSIENT_LOCAL"
                for q in profiles)
            out.append(Recorded(conn.topic, conn.msgtype, int(t), bytes(raw), latched))
    out.sort(key=lambda r: r.log_ns)
    return out


class BagPlayer:
    """Publishes a recording through a :class:`Probe`; ``remap`` renames topics."""

    def __init__(self, probe: Probe, path: str | Path,
                 remap: dict[str, str] | None = None) -> None:
        self.probe = probe
        self.messages = read_recording(path)
        self.remap = remap or {}
        self.store = typestore()

    def topics(self) -> list[tuple[str, str]]:
        """(topic after remapping, type) of every topic played."""
        seen: dict[str, str] = {}
        for m in self.messages:
            seen.setdefault(self.remap.get(m.topic, m.topic), m.typename)
        return sorted(seen.items())

    def _qos(self, m: Recorded) -> str:
        if m.latched:
            return "tf_static" if m.typename == "tf2_msgs/msg/TFMessage" else "latched"
        if m.typename == "tf2_msgs/msg/TFMessage":
            return "tf"
        return "reliable"

    def prepare(self, timeout_s: float = 30.0, settle_s: float = 1.0) -> None:
        """Make every publisher (with the QoS it plays with) and wait until each has a
        subscriber, then ``settle_s`` more for the subscriber's side of discovery (a
        best-effort reader drops what arrives before it has matched the writer)."""
        pubs = {}
        for m in self.messages:
            topic = self.remap.get(m.topic, m.topic)
            if topic not in pubs:
                pubs[topic] = (m.typename, self._qos(m))
        for topic, (typename, qos) in pubs.items():
            self.probe.publisher(topic, typename, qos)
        self.probe.wait_subscribers([(t, ty) for t, (ty, _q) in pubs.items()], timeout_s)
        time.sleep(settle_s)

    def groups(self) -> Iterator[list[Recorded]]:
        for _t, items in groupby(self.messages, key=lambda r: r.log_ns):
            yield sorted(items, key=lambda r: _ORDER.get(r.typename, 3))

    def play(self, ack: Callable[[int], Any] | None = None,
             skip: Callable[[Recorded], bool] | None = None, start_ns: int | None = None,
             stop_ns: int | None = None) -> list[int]:
        """Publish every group with log time in [start_ns, stop_ns); after one with a scan,
        ``ack(scan stamp)``. Returns the scan stamps played."""
        stamps = []
        for group in self.groups():
            t = group[0].log_ns
            if (start_ns is not None and t < start_ns) or (stop_ns is not None and t >= stop_ns):
                continue
            scan_ns = None
            for m in group:
                if skip is not None and skip(m):
                    continue
                topic = self.remap.get(m.topic, m.topic)
                self.probe.publish_raw(topic, m.typename, m.raw, self._qos(m))
                if m.typename in SCAN_TYPES:
                    msg: Any = self.store.deserialize_cdr(m.raw, m.typename)
                    scan_ns = stamp_to_ns(msg.header.stamp)
            if scan_ns is not None:
                stamps.append(scan_ns)
                if ack is not None:
                    ack(scan_ns)
        return stamps
