"""Messages -> :class:`~travnav.frames.Frame`: the one place a scan, an image, a camera_info
and the transform buffer become a frame.

The bag source, the simulator and the live node all call :meth:`FrameAssembler.frame`, so a
recorded run and a live run build their frames with the same arithmetic (a replay of a
simulated recording gives the live run's costmap cell for cell).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from travnav.errors import InputError, MessageError
from travnav.frames import Frame
from travnav.geometry import PinholeCamera, compose, invert_transform
from travnav.io.msgs import (
    camera_info_to_camera,
    compressed_image_to_rgb,
    image_to_rgb,
    laserscan_to_points,
    pointcloud2_to_points,
    stamp_to_ns,
)
from travnav.io.tf import TransformBuffer
from travnav.perception.types import Detection


def _typename(msg: object) -> str:
    return str(getattr(msg, "__msgtype__", type(msg).__name__))


def scan_points(msg: object) -> tuple[np.ndarray, np.ndarray]:
    """(points (N, 3) in the sensor frame, hit (N,)) of a LaserScan or a PointCloud2.

    A PointCloud2 has no notion of a missed beam: every finite point is a hit."""
    if hasattr(msg, "ranges"):
        sp = laserscan_to_points(msg)
        return sp.points, sp.hit
    if hasattr(msg, "fields") and hasattr(msg, "point_step"):
        pts = pointcloud2_to_points(msg)
        return pts, np.isfinite(pts).all(axis=1)
    raise MessageError(f"expected sensor_msgs/LaserScan or PointCloud2, got {_typename(msg)}")


def image_rgb(msg: object) -> np.ndarray:
    """(H, W, 3) uint8 RGB of a sensor_msgs Image or CompressedImage."""
    if hasattr(msg, "format") and not hasattr(msg, "encoding"):
        return compressed_image_to_rgb(msg)
    return image_to_rgb(msg)


class FrameAssembler:
    """Builds frames from sensor messages and a :class:`TransformBuffer` it owns.

    ``world_frame`` is the fixed frame (``map``). The LiDAR pose comes from the scan's stamp,
    the camera's from the image's, so ``T_cam_lidar`` = (world <- camera at the image stamp)^-1
    (world <- LiDAR at the scan stamp): tf2's lookup with a fixed frame, which also corrects
    for the robot moving between the two stamps.
    """

    def __init__(self, world_frame: str = "map", tf: TransformBuffer | None = None) -> None:
        self.world_frame = world_frame
        self.tf = tf if tf is not None else TransformBuffer()
        self._camera: PinholeCamera | None = None
        self._camera_msg: object | None = None

    def set_camera_info(self, msg: object) -> PinholeCamera:
        """Take in a sensor_msgs/CameraInfo (the same message object is converted once)."""
        if msg is not self._camera_msg:
            self._camera = camera_info_to_camera(msg)
            self._camera_msg = msg
        assert self._camera is not None
        return self._camera

    @property
    def camera(self) -> PinholeCamera | None:
        return self._camera

    def frame(self, scan: Any, image: Any,
              detections: Sequence[Detection] | None = None) -> Frame:
        """A frame of ``scan`` (LaserScan or PointCloud2) and ``image`` (Image or
        CompressedImage); transforms are looked up at their stamps (TransformError when the
        buffer cannot answer). The camera_info must have been given first."""
        if self._camera is None:
            raise InputError("no camera_info received yet: cannot project into the image")
        scan_ns = stamp_to_ns(scan.header.stamp)
        image_ns = stamp_to_ns(image.header.stamp)
        lidar_frame = scan.header.frame_id.lstrip("/")
        camera_frame = image.header.frame_id.lstrip("/")
        for name, frame_id, ns in (("scan", lidar_frame, scan_ns),
                                   ("image", camera_frame, image_ns)):
            if not frame_id:
                raise MessageError(f"{name} at stamp {ns}: header.frame_id is empty")
            if ns == 0:  # an unset stamp; tf would read 0 as "latest" and guess a pose
                raise MessageError(f"{name} ({frame_id}): header.stamp is 0 (unset)")
        T_world_lidar = self.tf.lookup(self.world_frame, lidar_frame, scan_ns)
        T_world_cam = self.tf.lookup(self.world_frame, camera_frame, image_ns)
        T_cam_lidar = compose(invert_transform(T_world_cam), T_world_lidar)
        points, hit = scan_points(scan)
        return Frame(stamp_ns=scan_ns, image=image_rgb(image), camera=self._camera,
                     points=points, hit=hit, T_world_lidar=T_world_lidar,
                     T_cam_lidar=T_cam_lidar, world_frame=self.world_frame,
                     lidar_frame=lidar_frame, camera_frame=camera_frame,
                     detections=None if detections is None else tuple(detections))
