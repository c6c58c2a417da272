"""``travnav ros``: the rclpy node around :class:`~travnav.ros.core.NodeCore`.

Messages cross rclpy as serialized CDR (``raw=True`` subscriptions, ``publish(bytes)``) and
are (de)serialised with rosbags' typestore, so the node uses exactly the message classes and
conversions of a bag replay (:mod:`travnav.io.msgs`). Every type's RIHS01 hash is the same in
both (``tests/test_ros_interfaces.py``), so the bytes are those rclpy itself would write.

QoS: scan, image and camera_info sensor-data (best effort, keep last 5: matches reliable and
best-effort publishers); /tf reliable depth 100; /tf_static, the map and /travnav/costmap
transient local (as map_server and nav2 publish maps); the rest reliable. The bumper's
contacts (``contact_topic``, default /travnav/contact, PointCloud2) are an event stream:
reliable, volatile, depth 100, as sim-ros publishes them (a best-effort bumper publisher does
not match a reliable reader: rclpy logs the incompatible QoS instead of dropping contacts).
"""

from __future__ import annotations

import contextlib
import importlib
import json
import signal
import threading
import time
from collections.abc import Sequence
from typing import Any

from travnav.errors import ConfigError, TravnavError
from travnav.io.typestore import msg_class, typestore
from travnav.ros.core import OUTPUTS, NodeCore

__all__ = ["OUTPUTS", "TravnavRosNode", "have_interface", "qos_profiles", "ros_class", "run"]
from travnav.ros.params import NodeParams, flat_defaults, from_flat

NODE_NAME = "travnav"


def ros_class(typename: str) -> type:
    """The rclpy message class of ``pkg/msg/Name`` (tf2_msgs/vision_msgs need the local
    build: ``travnav ros --build-interfaces``)."""
    pkg, _, name = typename.split("/")
    cls: type = getattr(importlib.import_module(f"{pkg}.msg"), name)
    return cls


def have_interface(typename: str) -> bool:
    """True when rclpy can use ``typename`` (its package imports)."""
    try:
        ros_class(typename)
    except (ImportError, AttributeError):
        return False
    return True


def qos_profiles() -> dict[str, Any]:
    """The QoS of each kind of topic (see the module docstring)."""
    from rclpy.qos import (
        DurabilityPolicy,
        HistoryPolicy,
        QoSProfile,
        ReliabilityPolicy,
        qos_profile_sensor_data,
    )

    latched = QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    return {
        "sensor": qos_profile_sensor_data,
        "tf": QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE),
        "tf_static": QoSProfile(depth=100, history=HistoryPolicy.KEEP_LAST,
                                reliability=ReliabilityPolicy.RELIABLE,
                                durability=DurabilityPolicy.TRANSIENT_LOCAL),
        "latched": latched,
        "reliable": QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE),
        "deep": QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE),
    }


class TravnavRosNode:
    """Creates the rclpy node ``travnav`` with its parameters, subscriptions, publishers and
    timers, and a :class:`NodeCore` doing the work. ``spin`` runs it until shutdown."""

    def __init__(self, context: Any = None, node_name: str = NODE_NAME,
                 cli_args: Sequence[str] | None = None) -> None:
        from rcl_interfaces.msg import ParameterDescriptor
        from rclpy.node import Node

        self.node = Node(node_name, context=context, cli_args=list(cli_args or []) or None)
        node = self.node
        dyn = ParameterDescriptor(dynamic_typing=True)
        values: dict[str, Any] = {}
        for name, default in flat_defaults().items():
            value = None if default == [] else default
            param = node.declare_parameter(name, value, dyn)
            values[name] = _param_value(param, default)
        self.params = from_flat(values, source=f"node {node_name} parameters")
        self.log = node.get_logger()
        self.qos = qos_profiles()
        p = self.params
        self._pubs: dict[str, Any] = {}
        topics = {"costmap": p.costmap_topic, "costmap_updates": p.costmap_updates_topic,
                  "plan": p.plan_topic,
                  "plan_status": p.plan_status_topic, "points": p.points_topic,
                  "markers": p.markers_topic, "annotated_image": p.annotated_image_topic,
                  "landmarks": p.landmarks_topic, "stats": p.stats_topic}
        qos_of = {"costmap": "latched", "costmap_updates": "reliable", "landmarks": "latched",
                  "plan": "reliable",
                  "plan_status": "reliable", "points": "reliable", "markers": "reliable",
                  "annotated_image": "reliable", "stats": "reliable"}
        for name, typename in OUTPUTS.items():
            if not have_interface(typename):  # map_msgs not built: whole maps only
                continue
            self._pubs[name] = node.create_publisher(ros_class(typename), topics[name],
                                                     self.qos[qos_of[name]])
        self._updates = "costmap_updates" in self._pubs
        if not p.always_send_full_costmap and not self._updates:
            self.log.warning("map_msgs is not importable: publishing whole costmaps (run "
                             "`travnav ros --build-interfaces`)")
        self._store = typestore()
        detector = _build_detector(p)
        self.core = NodeCore(p, self._publish, self._log, detector=detector,
                             has_subscribers=self._has_subscribers)
        # no tf2_msgs (or use_tf false): odometry plus the static_transforms parameter
        self.tf_available = p.use_tf and have_interface("tf2_msgs/msg/TFMessage")
        self._subs: list[Any] = []
        image_type = p.image_type
        if image_type == "auto":
            image_type = "compressed" if p.image_topic.rstrip("/").endswith("compressed") \
                else "raw"
        scan_t = ("sensor_msgs/msg/LaserScan" if p.scan_type == "laserscan"
                  else "sensor_msgs/msg/PointCloud2")
        image_t = ("sensor_msgs/msg/Image" if image_type == "raw"
                   else "sensor_msgs/msg/CompressedImage")
        core = self.core
        self._sub(p.scan_topic, scan_t, core.on_scan, "sensor")
        self._sub(p.image_topic, image_t, core.on_image, "sensor")
        self._sub(p.camera_info_topic, "sensor_msgs/msg/CameraInfo", core.on_camera_info,
                  "sensor")
        use_odom = p.use_odom == "true" or (p.use_odom == "auto" and not self.tf_available)
        if self.tf_available:
            self._sub(p.tf_topic, "tf2_msgs/msg/TFMessage",
                      lambda m: core.on_tf(m, static=False), "tf")
            self._sub(p.tf_static_topic, "tf2_msgs/msg/TFMessage",
                      lambda m: core.on_tf(m, static=True), "tf_static")
        else:
            why = ("use_tf is false" if not p.use_tf else
                   "tf2_msgs is not importable (run `travnav ros --build-interfaces`)")
            self.log.warning(f"{why}: using nav_msgs/Odometry on {p.odom_topic} and the "
                             "static_transforms parameter instead of /tf")
        if use_odom:
            self._sub(p.odom_topic, "nav_msgs/msg/Odometry", core.on_odom, "sensor")
        if not p.map_yaml:
            self._sub(p.map_topic, "nav_msgs/msg/OccupancyGrid", core.on_map, "latched")
        self._sub(p.instruction_topic, "std_msgs/msg/String", core.on_instruction, "reliable")
        self._sub(p.goal_topic, "geometry_msgs/msg/PoseStamped", core.on_goal, "reliable")
        self._sub(p.contact_topic, "sensor_msgs/msg/PointCloud2", core.on_contact, "deep")
        if p.detector == "topic":
            if have_interface("vision_msgs/msg/Detection2DArray"):
                self._sub(p.detections_topic, "vision_msgs/msg/Detection2DArray",
                          core.on_detections, "deep")
            else:
                self.log.warning("vision_msgs is not importable: no detections topic, every "
                                 "scan is unjudged (run `travnav ros --build-interfaces`)")
        self._timers = [node.create_timer(1.0 / p.costmap_rate_hz, self._publish_costmap),
                        node.create_timer(1.0 / p.stats_rate_hz, self._publish_stats)]
        core.start()
        self.log.info(f"travnav ready: scan {p.scan_topic}, image {p.image_topic} "
                      f"({image_type}), contacts {p.contact_topic}, detector {p.detector}, tf "
                      f"{'yes' if self.tf_available else 'no (odometry)'}")

    # -- plumbing --------------------------------------------------------------------------
    def _sub(self, topic: str, typename: str, callback: Any, qos: str) -> None:
        store = self._store

        def on_raw(raw: bytes) -> None:
            try:
                msg = store.deserialize_cdr(bytes(raw), typename)
            except Exception:  # a message whose bytes do not decode as its type
                self.core.bad_input(topic, "undecodable")
                return
            try:
                callback(msg)
            except Exception as exc:  # converters raise TravnavError; anything else is ours
                self.core.bad_input(topic, exc)

        self._subs.append(self.node.create_subscription(ros_class(typename), topic, on_raw,
                                                        self.qos[qos], raw=True))

    def _publish(self, name: str, msg: Any) -> None:
        pub = self._pubs.get(name)
        if pub is None:
            return
        try:
            pub.publish(bytes(self._store.serialize_cdr(msg, msg.__msgtype__)))
        except Exception as exc:  # a context shut down under us at exit, or a bad message
            self.core.bad_input(f"publish:{name}", exc)

    def _has_subscribers(self, name: str) -> bool:
        try:
            return bool(self._pubs[name].get_subscription_count() > 0)
        except Exception:
            return False

    def _log(self, level: str, text: str) -> None:
        # rclpy ties a severity to each call site: one call per level
        if level == "warn":
            self.log.warning(text)
        elif level == "error":
            self.log.error(text)
        else:
            self.log.info(text)

    def _publish_costmap(self) -> None:
        for name, msg in self.core.costmap_outputs(updates=self._updates):
            self._publish(name, msg)

    def _publish_stats(self) -> None:
        self._publish("stats", msg_class("std_msgs/msg/String")(
            data=json.dumps(self.core.stats())))

    def destroy(self) -> None:
        self.core.close(2.0)
        with contextlib.suppress(Exception):
            self.node.destroy_node()


def _param_value(param: Any, default: Any) -> Any:
    value = param.value
    if value is None:
        return default
    if isinstance(value, (list, tuple)) or type(value).__name__ == "array":
        return list(value)
    return value


def _build_detector(p: NodeParams) -> Any:
    if p.detector in ("topic", "none"):
        return None
    from travnav.perception import get_detector

    options: dict[str, Any] = {"device": p.detector_device}
    if p.detector_model:
        options["model"] = p.detector_model
    return get_detector(p.detector, **options)


def run(ros_args: Sequence[str] = (), *, duration_s: float | None = None) -> int:
    """Start rclpy, run the node until SIGINT/SIGTERM (or ``duration_s``), shut down."""
    import rclpy
    from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor

    args = ["travnav", "--ros-args", *ros_args] if ros_args else ["travnav"]
    rclpy.init(args=args, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    # The handler only sets a flag the main thread polls: taking a lock inside a signal
    # handler (Event.set) can deadlock with the interrupted main thread.
    stopped: list[bool] = []

    def on_signal(signum: int, _frame: Any) -> None:
        stopped.append(True)

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    ros_node: TravnavRosNode | None = None
    try:
        try:
            ros_node = TravnavRosNode()
        except (TravnavError, ConfigError) as exc:
            print(f"travnav ros: error: {exc}", flush=True)
            return 1
        executor = MultiThreadedExecutor(num_threads=2)
        executor.add_node(ros_node.node)
        spin = threading.Thread(target=_spin, args=(executor, ExternalShutdownException),
                                daemon=True)
        spin.start()
        deadline = None if duration_s is None else time.monotonic() + duration_s
        while not stopped and spin.is_alive() and (deadline is None
                                                   or time.monotonic() < deadline):
            time.sleep(0.05)
        executor.shutdown(timeout_sec=2.0)
        spin.join(2.0)
        return 0
    finally:
        if ros_node is not None:
            ros_node.destroy()
        with contextlib.suppress(Exception):
            rclpy.shutdown()
        for s, h in old.items():
            signal.signal(s, h)


def _spin(executor: Any, shutdown_exc: type[BaseException]) -> None:
    with contextlib.suppress(shutdown_exc, KeyboardInterrupt):
        executor.spin()
