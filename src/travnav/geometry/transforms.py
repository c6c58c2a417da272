"""Rigid transforms as 4x4 float64 homogeneous matrices.

Naming: ``T_a_b`` maps coordinates in frame ``b`` to frame ``a`` (``p_a = T_a_b @ p_b``), so
``T_a_c = compose(T_a_b, T_b_c)``. The paper's extrinsic is ``T_cam_lidar``: camera *optical*
frame <- LiDAR frame. Rotations use scipy's well-tested :class:`Rotation` (roll-pitch-yaw as
ROS/tf: fixed axes x, y, z, i.e. ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``; quaternions x y z w).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from scipy.spatial.transform import Rotation

from travnav.errors import InputError

#: Optical frame (x right, y down, z forward) <- REP-103 body frame (x forward, y left, z up).
#: ROS names it ``<camera>_optical_frame``; tf publishes it as rpy (-pi/2, 0, -pi/2).
T_OPTICAL_FROM_BODY: np.ndarray = np.array([
    [0.0, -1.0, 0.0, 0.0],
    [0.0, 0.0, -1.0, 0.0],
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
])
T_OPTICAL_FROM_BODY.setflags(write=False)
#: REP-103 body frame <- optical frame (the inverse of :data:`T_OPTICAL_FROM_BODY`).
T_BODY_FROM_OPTICAL: np.ndarray = T_OPTICAL_FROM_BODY.T.copy()
T_BODY_FROM_OPTICAL.setflags(write=False)


def _vector(value: Sequence[float] | np.ndarray, size: int, name: str) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be {size} numbers, got {value!r}") from exc
    if arr.shape != (size,) or not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be {size} finite numbers, got {value!r}")
    return arr


def _from_rotation(xyz: np.ndarray, R: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = xyz
    return T


def transform_from_xyz_rpy(xyz: Sequence[float] | np.ndarray,
                           rpy: Sequence[float] | np.ndarray) -> np.ndarray:
    """Transform from a translation (m) and roll, pitch, yaw (rad) as in URDF / tf."""
    t = _vector(xyz, 3, "xyz")
    angles = _vector(rpy, 3, "rpy")
    return _from_rotation(t, Rotation.from_euler("xyz", angles).as_matrix())


def transform_from_xyz_quat(xyz: Sequence[float] | np.ndarray,
                            quat_xyzw: Sequence[float] | np.ndarray) -> np.ndarray:
    """Transform from a translation (m) and a quaternion (x, y, z, w), normalised here."""
    t = _vector(xyz, 3, "xyz")
    q = _vector(quat_xyzw, 4, "quat_xyzw")
    norm = float(np.linalg.norm(q))
    if norm < 1e-9:
        raise InputError(f"quat_xyzw must be a non-zero quaternion, got {quat_xyzw!r}")
    return _from_rotation(t, Rotation.from_quat(q / norm).as_matrix())


def check_transform(T: np.ndarray, name: str = "T") -> np.ndarray:
    """``T`` as a float64 4x4 rigid transform; raises InputError if it is not one."""
    try:
        M = np.asarray(T, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a 4x4 numeric matrix, got {type(T).__name__}") from exc
    if M.shape != (4, 4):
        raise InputError(f"{name} must be a 4x4 matrix, got shape {M.shape}")
    if not np.all(np.isfinite(M)):
        raise InputError(f"{name} must be finite, got {M.tolist()}")
    if not np.array_equal(M[3], [0.0, 0.0, 0.0, 1.0]):
        raise InputError(f"{name}: last row must be [0, 0, 0, 1], got {M[3].tolist()}")
    R = M[:3, :3]
    if not np.allclose(R.T @ R, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
        raise InputError(f"{name}: upper-left 3x3 must be a rotation, got {R.tolist()}")
    return M


def compose(*Ts: np.ndarray) -> np.ndarray:
    """Product ``Ts[0] @ Ts[1] @ ...`` (``compose(T_a_b, T_b_c) = T_a_c``); identity if empty."""
    out = np.eye(4)
    for i, T in enumerate(Ts):
        out = out @ check_transform(T, f"Ts[{i}]")
    return out


def invert_transform(T: np.ndarray) -> np.ndarray:
    """Inverse of a rigid transform (``R.T``, ``-R.T @ t``), exact rather than ``np.linalg.inv``."""
    M = check_transform(T)
    R, t = M[:3, :3], M[:3, 3]
    return _from_rotation(-R.T @ t, R.T)


def as_points(points: object, name: str = "points") -> np.ndarray:
    """``points`` as a C-contiguous float64 (N, 3) array (no copy when it already is one)."""
    if isinstance(points, np.ndarray) and points.dtype.kind not in "iuf":
        raise InputError(f"{name} must be a real numeric array, got dtype {points.dtype}")
    try:
        P = np.ascontiguousarray(points, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a numeric (N, 3) array, got {type(points).__name__}") \
            from exc
    if P.ndim != 2 or P.shape[1] != 3:
        raise InputError(f"{name} must have shape (N, 3), got {P.shape}")
    return P


def apply_transform(T: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Points (N, 3) mapped by ``T``: ``points @ R.T + t`` (float64, a new array)."""
    M = check_transform(T)
    return as_points(points) @ M[:3, :3].T + M[:3, 3]


def camera_extrinsic(T_src_camera_body: np.ndarray) -> np.ndarray:
    """``T_cam_src`` (optical frame <- source frame) from the camera's REP-103 *body* pose in
    the source frame, e.g. a URDF ``camera_link`` mounted on the LiDAR. This is where the
    optical convention enters: ``T_OPTICAL_FROM_BODY @ inv(T_src_camera_body)``."""
    return compose(T_OPTICAL_FROM_BODY, invert_transform(T_src_camera_body))
