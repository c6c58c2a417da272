"""The ROS message types travnav reads and writes: rosbags' ROS 2 Jazzy store plus the
vision_msgs 4.x interfaces, which rosbags does not ship.

vision_msgs is registered from its upstream .msg definitions (ros-perception/vision_msgs, ROS 2
branch, 4.x): a recording made with the real package deserialises with these, and an MCAP we
write carries the same definitions, so Foxglove and rviz2 decode it.
"""

from __future__ import annotations

from functools import cache

from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

#: vision_msgs 4.x message definitions (upstream .msg text, comments dropped).
VISION_MSGS: dict[str, str] = {
    "vision_msgs/msg/Point2D": "float64 x\nfloat64 y\n",
    "vision_msgs/msg/Pose2D": "vision_msgs/Point2D position\nfloat64 theta\n",
    "vision_msgs/msg/BoundingBox2D": "vision_msgs/Pose2D center\nfloat64 size_x\nfloat64 size_y\n",
    "vision_msgs/msg/ObjectHypothesis": "string class_id\nfloat64 score\n",
    "vision_msgs/msg/ObjectHypothesisWithPose": (
        "vision_msgs/ObjectHypothesis hypothesis\ngeometry_msgs/PoseWithCovariance pose\n"),
    "vision_msgs/msg/Detection2D": (
        "std_msgs/Header header\nvision_msgs/ObjectHypothesisWithPose[] results\n"
        "vision_msgs/BoundingBox2D bbox\nstring id\n"),
    "vision_msgs/msg/Detection2DArray": (
        "std_msgs/Header header\nvision_msgs/Detection2D[] detections\n"),
}

#: The ROS 2 distribution whose message definitions we write (the current LTS).
STORE = Stores.ROS2_JAZZY


def register_vision_msgs(store: Typestore) -> Typestore:
    """Add the vision_msgs 4.x types to ``store`` (idempotent) and return it."""
    types = {}
    for name, text in VISION_MSGS.items():
        types.update(get_types_from_msg(text, name))
    store.register(types)
    return store


@cache
def typestore() -> Typestore:
    """The shared ROS 2 type store: Jazzy's standard messages plus vision_msgs 4.x."""
    return register_vision_msgs(get_typestore(STORE))


def msg_class(typename: str) -> type:
    """The rosbags dataclass of ``typename`` (e.g. ``sensor_msgs/msg/LaserScan``)."""
    return typestore().types[typename]
