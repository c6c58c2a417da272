"""The simulator's sensors as ROS messages: what a robot driver would publish.

Each step yields a sensor_msgs LaserScan, Image and CameraInfo and the tf of that instant, in
nav2's frame tree (``map -> odom -> base_link -> laser``, ``base_link -> camera_link ->
camera_color_optical_frame``; localisation is perfect, so ``map -> odom`` is a static identity).
The simulation loop turns them into a :class:`~travnav.frames.Frame` with the same
:class:`~travnav.io.assemble.FrameAssembler` a bag replay uses, and ``--record`` writes exactly
these messages, so a replay reproduces the live run.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from travnav.geometry import T_BODY_FROM_OPTICAL, PinholeCamera
from travnav.io import msgs
from travnav.sim.scenario import Scenario
from travnav.sim.world import CameraFrame, Scan, SimWorld, base_transform

MAP, ODOM, BASE = "map", "odom", "base_link"
LASER, CAMERA_LINK, OPTICAL = "laser", "camera_link", "camera_color_optical_frame"

#: Topics of the recorded sensor streams (nav2 / RealSense defaults).
TOPICS = {"scan": "/scan", "image": "/camera/color/image_raw",
          "camera_info": "/camera/color/camera_info", "tf": "/tf", "tf_static": "/tf_static",
          "detections": "/detections"}


def pinhole_of(sc: Scenario) -> PinholeCamera:
    """The scenario's camera as a distortion-free PinholeCamera."""
    c = sc.sensors.camera
    return PinholeCamera(fx=c.fx, fy=c.fy, cx=c.cx, cy=c.cy, width=c.width, height=c.height)


@dataclass(frozen=True)
class SensorMessages:
    """One step's messages plus the ground truth the simulated detector and the metrics use
    (never the navigator)."""

    stamp_ns: int
    scan: Any  # ROS message objects (rosbags dataclasses), duck-typed
    image: Any
    camera_info: Any
    tf: Any
    render: CameraFrame
    scan_truth: Scan


class SimSensors:
    """Turns a :class:`SimWorld` into time-stamped ROS messages."""

    def __init__(self, world: SimWorld) -> None:
        self.world = world
        self.scenario = world.scenario
        self.camera = pinhole_of(self.scenario)

    def static_tf(self, stamp_ns: int = 0) -> object:
        """tf2_msgs/TFMessage for /tf_static: map->odom, base_link->laser/camera_link,
        camera_link->optical."""
        sc = self.scenario
        return msgs.tf_message([
            msgs.transform_stamped(np.eye(4), stamp_ns, MAP, ODOM),
            msgs.transform_stamped(sc.T_base_lidar(), stamp_ns, BASE, LASER),
            msgs.transform_stamped(sc.T_base_camera_body(), stamp_ns, BASE, CAMERA_LINK),
            msgs.transform_stamped(T_BODY_FROM_OPTICAL, stamp_ns, CAMERA_LINK, OPTICAL),
        ])

    def camera_info(self, stamp_ns: int) -> object:
        """sensor_msgs/CameraInfo of the (distortion-free) simulated camera."""
        return msgs.camera_to_camera_info(self.camera, stamp_ns, OPTICAL)

    def sense(self, pose: tuple[float, float, float], stamp_ns: int) -> SensorMessages:
        """Render and scan at robot pose (x, y, yaw) at one instant."""
        world = self.world
        lid = self.scenario.sensors.lidar
        render = world.render(pose)
        truth = world.scan(pose)
        # REP-117: +inf no return, -inf too close / covered, the measured value otherwise.
        ranges = np.where(truth.hit, truth.ranges, np.inf)
        ranges = np.where(truth.too_close, -np.inf, ranges)
        scan = msgs.laserscan(ranges.astype(np.float32), float(world.angle_min),
                              float(world.angle_increment), lid.min_range, lid.max_range, stamp_ns,
                              LASER)
        image = msgs.rgb_to_image(render.rgb, stamp_ns, OPTICAL)
        info = self.camera_info(stamp_ns)
        tf = msgs.tf_message([msgs.transform_stamped(base_transform(*pose), stamp_ns, ODOM,
                                                     BASE)])
        return SensorMessages(stamp_ns, scan, image, info, tf, render, truth)
