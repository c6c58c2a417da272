"""Running ROS 2 processes safely in tests and benchmarks: shared memory only, a private
domain, bounded waits, children killed on exit.

:func:`safe_env` is the environment every ROS process here must get:
``FASTDDS_BUILTIN_TRANSPORTS=SHM`` (Fast DDS opens no UDP socket, so no packet leaves the
machine), a private ``ROS_DOMAIN_ID`` and localhost-only discovery. :class:`NodeProcess` and
:class:`Probe` refuse to start without it.
"""

from __future__ import annotations

import contextlib
import os
import random
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from travnav.errors import TravnavError
from travnav.io.typestore import typestore

#: Private domains for tests and benchmarks (ROS 2 allows 0..232 with Fast DDS's defaults).
DOMAIN_RANGE = (100, 230)


class UnsafeEnvironmentError(TravnavError, RuntimeError):
    """A ROS process would start with the default transports or domain."""


def random_domain() -> int:
    """A random domain id in :data:`DOMAIN_RANGE`."""
    return random.SystemRandom().randint(*DOMAIN_RANGE)


#: A Fast DDS profile: the shared-memory transport only, with a 32 MiB segment. The builtin
#: SHM transport's 512 KiB segment overflows with camera images (a 640x480 rgb8 image is
#: 900 KiB): at 20 Hz a best-effort reader lost a third of them here, with this none.
SHM_PROFILE = """<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>travnav_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
        <maxMessageSize>16777216</maxMessageSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="travnav_shm_only" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>travnav_shm</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>
  </profiles>
</dds>
"""


def shm_profile() -> Path:
    """:data:`SHM_PROFILE` written to the cache (``FASTDDS_DEFAULT_PROFILES_FILE``)."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    path = Path(base) / "travnav" / "fastdds_shm_only.xml"
    if not path.is_file() or path.read_text() != SHM_PROFILE:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(SHM_PROFILE)
        os.replace(tmp, path)
    return path


def safe_env(domain_id: int, base: dict[str, str] | None = None) -> dict[str, str]:
    """``base`` (default ``os.environ``) with shared-memory-only transport (the builtin
    selection and :data:`SHM_PROFILE`) and the domain."""
    env = dict(os.environ if base is None else base)
    env["FASTDDS_BUILTIN_TRANSPORTS"] = "SHM"
    env["FASTDDS_DEFAULT_PROFILES_FILE"] = str(shm_profile())
    env["ROS_DOMAIN_ID"] = str(int(domain_id))
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env.setdefault("RCUTILS_COLORIZED_OUTPUT", "0")
    env.setdefault("RCUTILS_LOGGING_BUFFERED_STREAM", "0")
    env["PYTHONUNBUFFERED"] = "1"
    return env


def check_safe(env: dict[str, str] | os._Environ[str]) -> int:
    """The domain id of ``env``; raises unless it is shared-memory-only in a private domain."""
    if str(env.get("FASTDDS_BUILTIN_TRANSPORTS", "")).partition("?")[0] != "SHM":
        raise UnsafeEnvironmentError("refusing to start a ROS process without "
                                "FASTDDS_BUILTIN_TRANSPORTS=SHM")
    try:
        domain = int(env.get("ROS_DOMAIN_ID", ""))
    except ValueError:
        raise UnsafeEnvironmentError("refusing to start a ROS process without a "
                                     "ROS_DOMAIN_ID") from None
    if not DOMAIN_RANGE[0] <= domain <= DOMAIN_RANGE[1]:
        raise UnsafeEnvironmentError(f"ROS_DOMAIN_ID {domain} is outside the private range "
                                f"{DOMAIN_RANGE}")
    return domain


def travnav_command(*args: str) -> list[str]:
    """``travnav ARGS`` run by this interpreter."""
    return [sys.executable, "-c", "from travnav.cli import main; main()", *args]


class NodeProcess:
    """A child process (``travnav ros ...`` or ``travnav sim-ros ...``) in its own session,
    output to ``log_path``; :meth:`stop` sends SIGTERM, then SIGKILL after ``grace_s``."""

    def __init__(self, args: Sequence[str], env: dict[str, str], log_path: Path) -> None:
        check_safe(env)
        self.log_path = Path(log_path)
        self._log = self.log_path.open("wb")
        self.proc = subprocess.Popen(list(args), env=env, stdout=self._log,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                     start_new_session=True)

    def output(self) -> str:
        """What the process wrote so far (stdout and stderr)."""
        if not self._log.closed:
            self._log.flush()
        return self.log_path.read_text(errors="replace")

    def wait(self, timeout_s: float) -> int:
        """The exit code; kills the process and raises TimeoutError after ``timeout_s``."""
        try:
            return self.proc.wait(timeout_s)
        except subprocess.TimeoutExpired:
            self.stop()
            raise TimeoutError(f"{self.proc.args!r} still running after {timeout_s} s; "
                               f"output:\n{self.output()[-3000:]}") from None

    def stop(self, grace_s: float = 5.0) -> int | None:
        if self.proc.poll() is None:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.proc.pid, signal.SIGTERM)
            try:
                self.proc.wait(grace_s)
            except subprocess.TimeoutExpired:
                with contextlib.suppress(ProcessLookupError):
                    os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait(5.0)
        self._log.close()
        return self.proc.returncode

    def __enter__(self) -> NodeProcess:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


class Probe:
    """The other side of a node in this process: its own rclpy context in ``domain_id``,
    publishers of raw CDR and subscriptions that keep what arrives (rosbags messages)."""

    def __init__(self, domain_id: int, name: str = "travnav_probe") -> None:
        check_safe({**os.environ, "ROS_DOMAIN_ID": str(domain_id)})
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node

        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = Node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.store = typestore()
        self.received: dict[str, list[Any]] = {}
        self.cond = threading.Condition()
        self._pubs: dict[str, Any] = {}
        self._subs: list[Any] = []
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        with contextlib.suppress(Exception):
            self.executor.spin()

    def publisher(self, topic: str, typename: str, qos: str = "reliable") -> Any:
        from travnav.ros.node import qos_profiles, ros_class

        key = f"{topic}|{typename}"
        if key not in self._pubs:
            self._pubs[key] = self.node.create_publisher(ros_class(typename), topic,
                                                         qos_profiles()[qos])
        return self._pubs[key]

    def publish(self, topic: str, msg: Any, qos: str = "reliable") -> None:
        """Publish a rosbags message (serialised here)."""
        pub = self.publisher(topic, msg.__msgtype__, qos)
        pub.publish(bytes(self.store.serialize_cdr(msg, msg.__msgtype__)))

    def publish_raw(self, topic: str, typename: str, raw: bytes, qos: str = "reliable") -> None:
        self.publisher(topic, typename, qos).publish(bytes(raw))

    def subscribe(self, topic: str, typename: str, qos: str = "deep") -> list[Any]:
        """Keep every message of ``topic``; returns the (growing) list."""
        from travnav.ros.node import qos_profiles, ros_class

        box = self.received.setdefault(topic, [])

        def on_raw(raw: bytes) -> None:
            msg = self.store.deserialize_cdr(bytes(raw), typename)
            with self.cond:
                box.append(msg)
                self.cond.notify_all()

        self._subs.append(self.node.create_subscription(ros_class(typename), topic, on_raw,
                                                        qos_profiles()[qos], raw=True))
        return box

    def wait_for(self, predicate: Callable[[], bool], timeout_s: float,
                 what: str = "condition") -> None:
        """Wait until ``predicate()``; TimeoutError naming ``what`` after ``timeout_s``."""
        deadline = time.monotonic() + timeout_s
        with self.cond:
            while not predicate():
                left = deadline - time.monotonic()
                if left <= 0:
                    raise TimeoutError(f"timed out after {timeout_s} s waiting for {what}")
                self.cond.wait(min(left, 0.05))

    def wait_subscribers(self, topics: Sequence[tuple[str, str]], timeout_s: float,
                         qos: str = "reliable") -> None:
        """Wait until each (topic, type) publisher of this probe has a subscriber."""
        deadline = time.monotonic() + timeout_s
        pubs = [(t, self.publisher(t, ty, qos)) for t, ty in topics]
        while True:
            missing = [t for t, p in pubs if p.get_subscription_count() == 0]
            if not missing:
                return
            if time.monotonic() > deadline:
                raise TimeoutError(f"no subscriber on {missing} after {timeout_s} s")
            time.sleep(0.05)

    def close(self) -> None:
        import rclpy

        self.executor.shutdown(timeout_sec=2.0)
        self._thread.join(2.0)
        with contextlib.suppress(Exception):
            self.node.destroy_node()
        with contextlib.suppress(Exception):
            rclpy.shutdown(context=self.context)

    def __enter__(self) -> Probe:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def bad_messages(topics: dict[str, str], good: dict[str, Any]) -> list[tuple[str, str, Any]]:
    """Malformed messages for every topic the node subscribes: (topic, typename, message or
    raw bytes). ``topics`` maps a role (scan, image, camera_info, tf, tf_static, map,
    instruction, goal, detections, and optionally contact) to its topic; ``good`` holds one
    valid message per role (scan, image, camera_info, tf, detections) that the bad ones are
    made from."""
    from dataclasses import replace

    import numpy as np

    from travnav.costmap import Costmap2D
    from travnav.io import msgs
    from travnav.io.typestore import msg_class
    from travnav.perception.types import Detection

    C = msg_class
    scan, image, info, tf, dets = (good[k] for k in ("scan", "image", "camera_info", "tf",
                                                     "detections"))
    nan_ranges = np.asarray(scan.ranges, dtype=np.float32).copy()
    nan_ranges[::7] = np.nan
    t0 = tf.transforms[0]
    zero_q = replace(t0, transform=replace(t0.transform, rotation=C(
        "geometry_msgs/msg/Quaternion")(x=0.0, y=0.0, z=0.0, w=0.0)))
    nan_t = replace(t0, transform=replace(t0.transform, translation=C(
        "geometry_msgs/msg/Vector3")(x=float("nan"), y=0.0, z=0.0)), child_frame_id="extra")
    empty_info = replace(info, width=0, height=0, k=np.zeros(9), p=np.zeros(12), d=np.zeros(0),
                         distortion_model="")
    grid0 = msgs.costmap_to_occupancy_grid(Costmap2D.filled(2, 2, 0.05), 0, "map")
    grid0 = replace(grid0, info=replace(grid0.info, width=0, height=0),
                    data=np.zeros(0, np.int8))
    goal = msgs.path_to_msg([(1.0, 1.0)], 0, "map").poses[0]
    det0 = dets if dets.detections else msgs.detections_to_msg(
        [Detection("thing", 10.0, 10.0, 4.0, 4.0, 0.9)], msgs.stamp_to_ns(dets.header.stamp),
        dets.header.frame_id)
    d0 = det0.detections[0]
    neg = replace(det0, detections=[replace(d0, bbox=replace(d0.bbox, size_x=-1.0))])
    junk = b"\x00\x01\x00\x00\xff\xff\xff\x7f"
    out: list[tuple[str, str, Any]] = [
        (topics["scan"], "sensor_msgs/msg/LaserScan",
         replace(scan, range_min=5.0, range_max=1.0)),
        (topics["scan"], "sensor_msgs/msg/LaserScan", replace(scan, ranges=nan_ranges)),
        (topics["scan"], "sensor_msgs/msg/LaserScan", junk),
        (topics["image"], "sensor_msgs/msg/Image", replace(image, encoding="bayer_rggb8")),
        (topics["image"], "sensor_msgs/msg/Image",
         replace(image, header=replace(image.header, stamp=msgs.ns_to_stamp(0)))),
        (topics["camera_info"], "sensor_msgs/msg/CameraInfo", empty_info),
        (topics["tf"], "tf2_msgs/msg/TFMessage", replace(tf, transforms=[zero_q])),
        (topics["tf_static"], "tf2_msgs/msg/TFMessage", replace(tf, transforms=[nan_t])),
        (topics["map"], "nav_msgs/msg/OccupancyGrid", grid0),
        (topics["instruction"], "std_msgs/msg/String", junk),
        (topics["goal"], "geometry_msgs/msg/PoseStamped",
         replace(goal, header=replace(goal.header, frame_id="odom"))),
        (topics["goal"], "geometry_msgs/msg/PoseStamped",
         replace(goal, pose=replace(goal.pose, position=C("geometry_msgs/msg/Point")(
             x=float("nan"), y=0.0, z=0.0)))),
        (topics["detections"], "vision_msgs/msg/Detection2DArray", neg),
    ]
    if "contact" in topics:  # a bumper contact: no x field; only NaN points; junk bytes
        cloud = msgs.points_to_pointcloud2(np.zeros((3, 3), np.float32), 1, "map")
        no_x = replace(cloud, fields=[f for f in cloud.fields if f.name != "x"])
        nan = msgs.points_to_pointcloud2(np.full((2, 3), np.nan, np.float32), 1, "map")
        out += [(topics["contact"], "sensor_msgs/msg/PointCloud2", m)
                for m in (no_x, nan, junk)]
    return out
