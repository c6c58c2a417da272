"""Rigid transforms: rpy/quaternion construction against hand-written formulas, compose,
invert, and the REP-103 body <-> optical convention."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from travnav.errors import InputError
from travnav.geometry import (
    T_BODY_FROM_OPTICAL,
    T_OPTICAL_FROM_BODY,
    apply_transform,
    camera_extrinsic,
    compose,
    invert_transform,
    transform_from_xyz_quat,
    transform_from_xyz_rpy,
)

angles = st.floats(-math.pi, math.pi, allow_nan=False)
coords = st.floats(-50, 50, allow_nan=False)


def _rpy_reference(r: float, p: float, y: float) -> np.ndarray:
    """URDF / tf: R = Rz(yaw) Ry(pitch) Rx(roll), written out by hand."""
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), \
        math.sin(y)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _quat_reference(x: float, y: float, z: float, w: float) -> np.ndarray:
    """The standard unit-quaternion rotation matrix."""
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


@settings(max_examples=100, deadline=None)
@given(st.tuples(coords, coords, coords), st.tuples(angles, angles, angles))
def test_rpy_matches_hand_written_formula(xyz, rpy) -> None:
    T = transform_from_xyz_rpy(xyz, rpy)
    np.testing.assert_allclose(T[:3, :3], _rpy_reference(*rpy), atol=1e-12)
    np.testing.assert_array_equal(T[:3, 3], xyz)
    np.testing.assert_array_equal(T[3], [0, 0, 0, 1])


@settings(max_examples=100, deadline=None)
@given(st.tuples(coords, coords, coords),
       st.tuples(*(st.floats(-1, 1, allow_nan=False),) * 4).filter(
           lambda q: np.linalg.norm(q) > 0.1))
def test_quaternion_matches_formula_and_is_normalised(xyz, q) -> None:
    qn = np.asarray(q) / np.linalg.norm(q)
    T = transform_from_xyz_quat(xyz, q)
    np.testing.assert_allclose(T[:3, :3], _quat_reference(*qn), atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(st.tuples(coords, coords, coords), st.tuples(angles, angles, angles),
       st.tuples(coords, coords, coords), st.tuples(angles, angles, angles))
def test_compose_invert_apply(xyz1, rpy1, xyz2, rpy2) -> None:
    A = transform_from_xyz_rpy(xyz1, rpy1)
    B = transform_from_xyz_rpy(xyz2, rpy2)
    np.testing.assert_allclose(compose(A, invert_transform(A)), np.eye(4), atol=1e-9)
    np.testing.assert_allclose(invert_transform(A), np.linalg.inv(A), atol=1e-9)
    pts = np.array([[1.0, 2.0, 3.0], [-4.0, 0.5, 9.0]])
    homog = np.c_[pts, np.ones(2)]
    np.testing.assert_allclose(apply_transform(compose(A, B), pts), (A @ B @ homog.T).T[:, :3],
                               atol=1e-9)


def test_yaw_quarter_turn_maps_x_to_y() -> None:
    T = transform_from_xyz_rpy((1, 0, 0), (0, 0, math.pi / 2))
    np.testing.assert_allclose(apply_transform(T, np.array([[1.0, 0, 0]])), [[1, 1, 0]],
                               atol=1e-12)
    Tq = transform_from_xyz_quat((1, 0, 0), (0, 0, math.sin(math.pi / 4), math.cos(math.pi / 4)))
    np.testing.assert_allclose(T, Tq, atol=1e-12)


def test_optical_convention() -> None:
    body = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])  # forward, left, up
    # forward -> +z (depth), left -> -x (image left), up -> -y (image up)
    np.testing.assert_array_equal(apply_transform(T_OPTICAL_FROM_BODY, body),
                                  [[0, 0, 1], [-1, 0, 0], [0, -1, 0]])
    # tf's static transform for <camera>_optical_frame is rpy (-pi/2, 0, -pi/2) in the body.
    np.testing.assert_allclose(T_BODY_FROM_OPTICAL,
                               transform_from_xyz_rpy((0, 0, 0), (-math.pi / 2, 0, -math.pi / 2)),
                               atol=1e-12)
    np.testing.assert_array_equal(compose(T_OPTICAL_FROM_BODY, T_BODY_FROM_OPTICAL), np.eye(4))


def test_camera_extrinsic_from_mount_pose() -> None:
    # Camera 0.2 m above the LiDAR, looking forward: a point 5 m ahead of the LiDAR at
    # camera height is on the optical axis at depth 5.
    T_cam_lidar = camera_extrinsic(transform_from_xyz_rpy((0, 0, 0.2), (0, 0, 0)))
    np.testing.assert_allclose(apply_transform(T_cam_lidar, np.array([[5.0, 0, 0.2]])),
                               [[0, 0, 5]], atol=1e-12)
    # A point above the camera has negative optical y (up in the image).
    assert apply_transform(T_cam_lidar, np.array([[5.0, 0, 1.0]]))[0, 1] < 0


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: transform_from_xyz_rpy((0, 0), (0, 0, 0)), "xyz must be 3"),
        (lambda: transform_from_xyz_rpy((0, 0, 0), (0, float("nan"), 0)), "rpy"),
        (lambda: transform_from_xyz_quat((0, 0, 0), (0, 0, 0, 0)), "non-zero quaternion"),
        (lambda: invert_transform(np.eye(3)), "4x4"),
        (lambda: invert_transform(np.diag([2.0, 1, 1, 1])), "rotation"),
        (lambda: invert_transform(np.diag([-1.0, 1, 1, 1])), "rotation"),
        (lambda: compose(np.eye(4), np.full((4, 4), np.nan)), r"Ts\[1\] must be finite"),
        (lambda: apply_transform(np.eye(4), np.zeros((5, 2))), r"\(N, 3\)"),
        (lambda: apply_transform(np.eye(4), "abc"), "numeric"),
    ],
)
def test_bad_transform_input(call, match: str) -> None:
    with pytest.raises(InputError, match=match):
        call()
