"""FrameAssembler: scan + image + camera_info + tf -> Frame, with each sensor's pose at its
own stamp."""

from __future__ import annotations

import numpy as np
import pytest

from travnav.errors import InputError, MessageError
from travnav.geometry import T_BODY_FROM_OPTICAL, PinholeCamera, compose, invert_transform
from travnav.io import msgs
from travnav.io.assemble import FrameAssembler
from travnav.sim.world import base_transform

CAM = PinholeCamera(fx=50.0, fy=50.0, cx=31.5, cy=23.5, width=64, height=48)
S = 1_000_000_000


def _assembler() -> FrameAssembler:
    a = FrameAssembler("map")
    a.tf.set_transform(np.eye(4), 0, "map", "odom", static=True)
    a.tf.set_transform(base_transform(0.0, 0.0, 0.0) @ np.eye(4), 0, "base_link", "laser",
                       static=True)
    a.tf.set_transform(T_BODY_FROM_OPTICAL, 0, "base_link", "camera", static=True)
    for k in range(5):  # the robot drives along x at 1 m/s
        a.tf.set_transform(base_transform(float(k), 0.0, 0.0), k * S, "odom", "base_link")
    a.set_camera_info(msgs.camera_to_camera_info(CAM, S, "camera"))
    return a


def _scan(stamp: int):
    return msgs.laserscan(np.full(3, 2.0, np.float32), -0.1, 0.1, 0.1, 10.0, stamp, "laser")


def _image(stamp: int):
    return msgs.rgb_to_image(np.zeros((48, 64, 3), np.uint8), stamp, "camera")


def test_each_sensor_is_posed_at_its_own_stamp():
    a = _assembler()
    f = a.frame(_scan(2 * S), _image(2 * S + S // 2))  # the image half a second later
    np.testing.assert_allclose(f.T_world_lidar[:3, 3], [2.0, 0.0, 0.0])
    # the camera moved 0.5 m on: the LiDAR origin is 0.5 m behind it in the optical frame
    T_world_cam = compose(base_transform(2.5, 0.0, 0.0), T_BODY_FROM_OPTICAL)
    np.testing.assert_allclose(f.T_cam_lidar, compose(invert_transform(T_world_cam),
                                                      f.T_world_lidar), atol=1e-12)
    np.testing.assert_allclose(f.T_cam_lidar[:3, 3], [0.0, 0.0, -0.5], atol=1e-12)
    assert f.stamp_ns == 2 * S and f.lidar_frame == "laser" and f.camera_frame == "camera"
    assert f.hit.all() and f.points.shape == (3, 3)


def test_unset_stamps_empty_frames_and_no_camera_info_are_refused():
    a = _assembler()
    with pytest.raises(MessageError, match="stamp is 0"):
        a.frame(_scan(0), _image(S))
    with pytest.raises(MessageError, match="frame_id is empty"):
        a.frame(msgs.laserscan(np.ones(3, np.float32), 0, 0.1, 0.1, 10, S, ""), _image(S))
    with pytest.raises(InputError, match="camera_info"):
        FrameAssembler().frame(_scan(S), _image(S))
    with pytest.raises(MessageError, match="LaserScan or PointCloud2"):
        a.frame(_image(S), _image(S))
