"""The seam between sources of sensor data and the navigator: one time-stamped ``Frame``.

The simulator, a recorded bag and (next) live ROS topics all produce this type, so the
navigator cannot tell them apart. A frame carries its own stamp and transforms; nothing
downstream reaches for a global pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from travnav.errors import InputError
from travnav.geometry import PinholeCamera, check_transform
from travnav.perception.types import Detection


@dataclass(frozen=True, eq=False)
class Frame:
    """One synchronised camera image + LiDAR scan, with the transforms at its stamp.

    ``stamp_ns``: the scan's time stamp (ROS time in integer nanoseconds, as rosbags gives it).
    ``image``: (H, W, 3) uint8 RGB, of the size ``camera`` describes.
    ``points``: (N, 3) float64 in the LiDAR frame (REP-103 metres); ``hit`` (N,) False for
    beams with no return (clearing only); NaN points carry no measurement and are dropped.
    ``T_world_lidar``: world (``map``) <- LiDAR at the stamp; ``T_cam_lidar``: camera optical
    frame <- LiDAR. ``detections``: recorded detections of this image (a bag with
    vision_msgs), or None for the navigator to run its detector.
    """

    stamp_ns: int
    image: np.ndarray
    camera: PinholeCamera
    points: np.ndarray
    hit: np.ndarray
    T_world_lidar: np.ndarray
    T_cam_lidar: np.ndarray
    world_frame: str = "map"
    lidar_frame: str = "laser"
    camera_frame: str = "camera_color_optical_frame"
    detections: tuple[Detection, ...] | None = None

    def __post_init__(self) -> None:
        where = f"Frame at stamp {self.stamp_ns}"
        if isinstance(self.stamp_ns, bool) or not isinstance(self.stamp_ns, (int, np.integer)):
            raise InputError(f"Frame: stamp_ns must be an integer (nanoseconds), got "
                             f"{self.stamp_ns!r}")
        img = self.image
        if not isinstance(img, np.ndarray) or img.ndim != 3 or img.shape[2] != 3 \
                or img.dtype != np.uint8:
            got = (f"{img.shape} {img.dtype}" if isinstance(img, np.ndarray)
                   else type(img).__name__)
            raise InputError(f"{where}: image must be (H, W, 3) uint8 RGB, got {got}")
        if not isinstance(self.camera, PinholeCamera):
            raise InputError(f"{where}: camera must be a PinholeCamera, got "
                             f"{type(self.camera).__name__}")
        if img.shape[:2] != (self.camera.height, self.camera.width):
            raise InputError(f"{where}: image is {img.shape[1]}x{img.shape[0]} but the camera "
                             f"is {self.camera.width}x{self.camera.height}")
        pts = self.points
        if not isinstance(pts, np.ndarray) or pts.ndim != 2 or pts.shape[1] != 3:
            raise InputError(f"{where}: points must be (N, 3), got "
                             f"{getattr(pts, 'shape', type(pts).__name__)}")
        if pts.dtype != np.float64:
            object.__setattr__(self, "points", pts.astype(np.float64))
        hit = self.hit
        if not isinstance(hit, np.ndarray) or hit.shape != (pts.shape[0],) \
                or hit.dtype != np.bool_:
            raise InputError(f"{where}: hit must be ({pts.shape[0]},) bool, got "
                             f"{getattr(hit, 'shape', None)} {getattr(hit, 'dtype', None)}")
        for name in ("T_world_lidar", "T_cam_lidar"):
            object.__setattr__(self, name, check_transform(getattr(self, name),
                                                           f"{where}: {name}"))
        if self.detections is not None:
            dets = tuple(self.detections)
            if not all(isinstance(d, Detection) for d in dets):
                raise InputError(f"{where}: detections must be Detection objects")
            object.__setattr__(self, "detections", dets)

    @property
    def stamp_s(self) -> float:
        """The stamp in seconds (for display)."""
        return self.stamp_ns * 1e-9
