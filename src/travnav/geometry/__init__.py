"""travnav.geometry: the camera model, rigid transforms and LiDAR -> image projection."""

from travnav.geometry.camera import DISTORTION_SIZES, PinholeCamera
from travnav.geometry.projection import (
    DEPTH_EPS,
    PIXEL_CENTRE_OFFSET,
    Projection,
    project,
)
from travnav.geometry.transforms import (
    T_BODY_FROM_OPTICAL,
    T_OPTICAL_FROM_BODY,
    apply_transform,
    as_points,
    camera_extrinsic,
    check_transform,
    compose,
    invert_transform,
    transform_from_xyz_quat,
    transform_from_xyz_rpy,
)

__all__ = [
    "DEPTH_EPS",
    "DISTORTION_SIZES",
    "PIXEL_CENTRE_OFFSET",
    "T_BODY_FROM_OPTICAL",
    "T_OPTICAL_FROM_BODY",
    "PinholeCamera",
    "Projection",
    "apply_transform",
    "as_points",
    "camera_extrinsic",
    "check_transform",
    "compose",
    "invert_transform",
    "project",
    "transform_from_xyz_quat",
    "transform_from_xyz_rpy",
]
