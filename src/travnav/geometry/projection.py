"""Project 3D points (LiDAR frame) into a camera image, in one fused numba pass.

``cv2.projectPoints`` gives the same numbers (the tests check it) but always computes the
Jacobian and is ~100x slower on bulk points, so the hot path is this hand-written kernel:
transform, divide, distort, and validity/pixel index in a single read of the points.

Validity: a point is ``valid`` iff all three coordinates are finite, its optical depth
``z > DEPTH_EPS`` (1e-6 m; points at or behind the camera plane have no image), its normalised
radius is within :attr:`PinholeCamera.max_radius` (the distortion is monotonic there), and it
lands inside the image, ``0 <= u < width`` and ``0 <= v < height``.

Image coordinates: ``u, v`` are in the continuous frame detectors report boxes in (Grounding
DINO's boxes scaled by the image size, torchvision, PIL): pixel ``(i, j)`` covers
``[i, i+1) x [j, j+1)``, so a valid point's pixel is ``(floor(u), floor(v))``. ROS
camera_info and OpenCV put pixel *centres* at integers, so ``u = u_opencv + 0.5`` (and
likewise v): :data:`PIXEL_CENTRE_OFFSET`, added to cx and cy here, once.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, TypedDict

import numba
import numpy as np

from travnav.errors import InputError
from travnav.geometry.camera import PinholeCamera
from travnav.geometry.transforms import as_points, check_transform

#: Smallest optical depth (m) a point must exceed to be projected.
DEPTH_EPS = 1e-6
#: OpenCV/ROS pixel centres are at integers, box coordinates' at i + 0.5.
PIXEL_CENTRE_OFFSET = 0.5


@dataclass(frozen=True)
class Projection:
    """Per-point projection result (all arrays length N, aligned with the input points).

    ``u, v`` pixel coordinates and ``depth`` (optical z, m) are float64 and only meaningful
    where ``valid``; ``finite`` says all three input coordinates were finite and
    ``n_nonfinite`` counts the points that were not. ``pixel`` is the flat pixel index
    ``floor(v) * width + floor(u)`` of a valid point and -1 otherwise (what segmentation
    looks up); ``width, height`` are the image size.
    """

    u: np.ndarray
    v: np.ndarray
    depth: np.ndarray
    valid: np.ndarray
    finite: np.ndarray
    n_nonfinite: int
    pixel: np.ndarray
    width: int
    height: int

    def __len__(self) -> int:
        return int(self.u.shape[0])

    @property
    def n_valid(self) -> int:
        return int(np.count_nonzero(self.valid))

    @classmethod
    def from_uv(cls, u: np.ndarray, v: np.ndarray, depth: np.ndarray, width: int,
                height: int) -> Projection:
        """A projection from already-projected pixel coordinates (tests, other sensors),
        with validity by the same rule as :func:`project` (finite, depth > eps, in image)."""
        for name, size in (("width", width), ("height", height)):
            if isinstance(size, bool) or not isinstance(size, (int, np.integer)) or size <= 0:
                raise InputError(f"Projection.from_uv: {name} must be a positive integer, "
                                 f"got {size!r}")
        if int(width) * int(height) >= 2**31:
            raise InputError(f"image {width}x{height} too large for int32 pixels")
        u, v, depth = (np.asarray(a, dtype=np.float64).ravel() for a in (u, v, depth))
        if not (u.shape == v.shape == depth.shape):
            raise InputError(f"u, v, depth must have the same length, got {u.shape[0]}, "
                             f"{v.shape[0]}, {depth.shape[0]}")
        finite = np.isfinite(u) & np.isfinite(v) & np.isfinite(depth)
        with np.errstate(invalid="ignore"):
            valid = (finite & (depth > DEPTH_EPS) & (u >= 0) & (u < width) & (v >= 0)
                     & (v < height))
        pixel = np.full(u.shape[0], -1, dtype=np.int32)
        pixel[valid] = (np.floor(v[valid]).astype(np.int64) * width
                        + np.floor(u[valid]).astype(np.int64))
        return cls(u, v, depth, valid, finite, int(u.shape[0] - np.count_nonzero(finite)),
                   pixel, int(width), int(height))


class _JitOptions(TypedDict):
    """The keyword arguments shared by the kernels' ``numba.njit`` (typed for ``**``)."""

    cache: bool
    nogil: bool
    error_model: Literal["python", "numpy"]
    fastmath: set[str]


# Performance notes (measured on this project's 2-core Xeon, 1e6 points):
# - error_model="numpy": IEEE division (1/0 = inf) instead of Python's ZeroDivisionError
#   check, so the loop bodies are branch-free and LLVM vectorises them; "contract" allows fused
#   multiply-adds (last-bit differences only). No "nnan"/"ninf": NaN handling matters here.
# - The (N, 3) input is transposed chunk by chunk into three small contiguous buffers: the
#   vectoriser handles the stride-3 loads badly (15 ms -> 3 ms), and the chunk's outputs are
#   written through slices indexed from 0 so numba's negative-index wraparound can't block it.
_JIT: _JitOptions = {
    "cache": True, "nogil": True, "error_model": "numpy", "fastmath": {"contract"},
}
_CHUNK = 1024
#: From this many points on, :func:`project` splits the work over numba's threads
#: (``NUMBA_NUM_THREADS``); below it thread start-up costs more than it saves.
PARALLEL_MIN_POINTS = 65536


@numba.njit(inline="always", **_JIT)
def atan_nonneg(x):  # pragma: no cover - compiled
    """arctan(x) for x >= 0 (or NaN), branch-free so the fisheye loop vectorises (libm's atan
    is a scalar call: 20 ms -> 6 ms at 1e6 points). Cephes' atan: range reduction at
    tan(3pi/8) and 0.66, then its degree 4/5 rational approximation; within 1 ulp of
    np.arctan (tested)."""
    big = x > 2.414213562373095
    mid = x > 0.66
    num = -1.0 if big else (x - 1.0 if mid else x)
    den = x if big else (x + 1.0 if mid else 1.0)
    y0 = 1.5707963267948966 if big else (0.7853981633974483 if mid else 0.0)
    low_bits = 6.123233995736766e-17 if big else (3.061616997868383e-17 if mid else 0.0)
    xr = num / den
    z = xr * xr
    p = ((((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z
           - 7.500855792314704667340e1) * z - 1.228866684490136173410e2) * z
         - 6.485021904942025371773e1)
    q = (((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z
           + 4.328810604912902668951e2) * z + 4.853903996359136964868e2) * z
         + 1.945506571482613964425e2)
    return y0 + (xr * (z * p / q) + xr + low_bits)


@numba.njit(inline="always", **_JIT)
def _pinhole_chunk(bx, by, bz, m, R, t, fx, fy, cx, cy, skew, c, r_max2, eps, width, height,
                   u_out, v_out, z_out, valid_out, finite_out, pixel_out):  # pragma: no cover
    """Transform + distortion + validity of one chunk (outputs are the chunk's slices).

    model: plumb_bob / rational_polynomial as OpenCV's projectPoints (none = zero D); the
    equidistant branch follows OpenCV's fisheye::projectPoints.
    """
    r00, r01, r02 = R[0, 0], R[0, 1], R[0, 2]
    r10, r11, r12 = R[1, 0], R[1, 1], R[1, 2]
    r20, r21, r22 = R[2, 0], R[2, 1], R[2, 2]
    t0, t1, t2 = t[0], t[1], t[2]
    k1, k2, p1, p2, k3, k4, k5, k6 = c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]
    rational = (k4 != 0.0) | (k5 != 0.0) | (k6 != 0.0)
    fw = np.float64(width)
    fh = np.float64(height)
    for j in range(m):
        X0, Y0, Z0 = bx[j], by[j], bz[j]
        X = r00 * X0 + r01 * Y0 + r02 * Z0 + t0
        Y = r10 * X0 + r11 * Y0 + r12 * Z0 + t1
        Z = r20 * X0 + r21 * Y0 + r22 * Z0 + t2
        # A non-finite input coordinate makes X, Y and Z all NaN or inf (R, t are finite).
        fin = abs(Z) < np.inf
        iz = 1.0 / Z if (eps < Z) & fin else np.nan  # NaN fails every check below
        x = X * iz
        y = Y * iz
        r2 = x * x + y * y
        num = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3))
        if rational:  # noqa: SIM108 - loop-invariant branch LLVM unswitches: saves a division
            radial = num / (1.0 + r2 * (k4 + r2 * (k5 + r2 * k6)))
        else:
            radial = num
        a1 = 2.0 * x * y
        xd = x * radial + p1 * a1 + p2 * (r2 + 2.0 * x * x)
        yd = y * radial + p1 * (r2 + 2.0 * y * y) + p2 * a1
        uu = fx * xd + skew * yd + cx
        vv = fy * yd + cy
        ok = (r2 <= r_max2) & (uu >= 0.0) & (uu < fw) & (vv >= 0.0) & (vv < fh)
        u_out[j] = uu
        v_out[j] = vv
        z_out[j] = Z
        finite_out[j] = fin
        valid_out[j] = ok
        # Zero before the integer conversion so NaN/inf never reach it; masked by ``ok``.
        q = np.int32(vv if ok else 0.0) * np.int32(width) + np.int32(uu if ok else 0.0)
        pixel_out[j] = q if ok else np.int32(-1)


@numba.njit(inline="always", **_JIT)
def _equidistant_chunk(bx, by, bz, m, R, t, fx, fy, cx, cy, skew, c, r_max2, eps, width,
                       height, u_out, v_out, z_out, valid_out, finite_out,
                       pixel_out):  # pragma: no cover
    """As :func:`_pinhole_chunk` for the equidistant (fisheye) model."""
    r00, r01, r02 = R[0, 0], R[0, 1], R[0, 2]
    r10, r11, r12 = R[1, 0], R[1, 1], R[1, 2]
    r20, r21, r22 = R[2, 0], R[2, 1], R[2, 2]
    t0, t1, t2 = t[0], t[1], t[2]
    k1, k2, k3, k4 = c[0], c[1], c[2], c[3]
    fw = np.float64(width)
    fh = np.float64(height)
    for j in range(m):
        X0, Y0, Z0 = bx[j], by[j], bz[j]
        X = r00 * X0 + r01 * Y0 + r02 * Z0 + t0
        Y = r10 * X0 + r11 * Y0 + r12 * Z0 + t1
        Z = r20 * X0 + r21 * Y0 + r22 * Z0 + t2
        fin = abs(Z) < np.inf
        iz = 1.0 / Z if (eps < Z) & fin else np.nan
        x = X * iz
        y = Y * iz
        r2 = x * x + y * y
        r = np.sqrt(r2)
        theta = atan_nonneg(r)
        t2_ = theta * theta
        theta_d = theta * (1.0 + t2_ * (k1 + t2_ * (k2 + t2_ * (k3 + t2_ * k4))))
        scale = theta_d / r if r > 1e-8 else 1.0
        xd = x * scale
        yd = y * scale
        uu = fx * xd + skew * yd + cx
        vv = fy * yd + cy
        ok = (r2 <= r_max2) & (uu >= 0.0) & (uu < fw) & (vv >= 0.0) & (vv < fh)
        u_out[j] = uu
        v_out[j] = vv
        z_out[j] = Z
        finite_out[j] = fin
        valid_out[j] = ok
        q = np.int32(vv if ok else 0.0) * np.int32(width) + np.int32(uu if ok else 0.0)
        pixel_out[j] = q if ok else np.int32(-1)


@numba.njit(**_JIT)
def _project_chunks(P, c0, c1, R, t, model, fx, fy, cx, cy, skew, c, r_max2, eps, width,
                    height, u, v, z, valid, finite, pixel):  # pragma: no cover - compiled
    """Project chunks [c0, c1): transpose each chunk of P into contiguous buffers first."""
    n = P.shape[0]
    bx = np.empty(_CHUNK)
    by = np.empty(_CHUNK)
    bz = np.empty(_CHUNK)
    for ci in range(c0, c1):
        s = ci * _CHUNK
        m = min(_CHUNK, n - s)
        Pc = P[s:s + m]
        for j in range(m):
            bx[j] = Pc[j, 0]
            by[j] = Pc[j, 1]
            bz[j] = Pc[j, 2]
        e = s + m
        if model == 2:
            _equidistant_chunk(bx, by, bz, m, R, t, fx, fy, cx, cy, skew, c, r_max2, eps,
                               width, height, u[s:e], v[s:e], z[s:e], valid[s:e], finite[s:e],
                               pixel[s:e])
        else:
            _pinhole_chunk(bx, by, bz, m, R, t, fx, fy, cx, cy, skew, c, r_max2, eps, width,
                           height, u[s:e], v[s:e], z[s:e], valid[s:e], finite[s:e], pixel[s:e])


@numba.njit(**_JIT)
def _project_kernel(P, R, t, model, fx, fy, cx, cy, skew, c, r_max2, eps, width, height,
                    u, v, z, valid, finite, pixel):  # pragma: no cover - compiled
    """Serial driver over all chunks."""
    n_chunks = (P.shape[0] + _CHUNK - 1) // _CHUNK
    _project_chunks(P, 0, n_chunks, R, t, model, fx, fy, cx, cy, skew, c, r_max2, eps, width,
                    height, u, v, z, valid, finite, pixel)


@numba.njit(parallel=True, **_JIT)
def _project_kernel_parallel(P, R, t, model, fx, fy, cx, cy, skew, c, r_max2, eps, width,
                             height, u, v, z, valid, finite, pixel,
                             n_blocks):  # pragma: no cover - compiled
    """Threaded driver: ``n_blocks`` blocks of chunks, one per thread."""
    n_chunks = (P.shape[0] + _CHUNK - 1) // _CHUNK
    per = (n_chunks + n_blocks - 1) // n_blocks
    for b in numba.prange(n_blocks):
        _project_chunks(P, min(b * per, n_chunks), min((b + 1) * per, n_chunks), R, t, model,
                        fx, fy, cx, cy, skew, c, r_max2, eps, width, height, u, v, z, valid,
                        finite, pixel)


def project(points: np.ndarray, camera: PinholeCamera, T_cam_src: np.ndarray) -> Projection:
    """Project ``points`` (N, 3) given in the source (LiDAR) frame into ``camera``.

    ``T_cam_src`` maps source coordinates to the camera's optical frame (z forward, x right,
    y down); build it with :func:`travnav.geometry.camera_extrinsic` from a REP-103 mount
    pose. Non-finite points are kept in place (not valid, ``finite`` False) and counted.
    ``u, v`` are box coordinates: OpenCV's ``projectPoints`` + :data:`PIXEL_CENTRE_OFFSET`.
    """
    if not isinstance(camera, PinholeCamera):
        raise InputError(f"camera must be a PinholeCamera, got {type(camera).__name__}")
    P = as_points(points)
    T = check_transform(T_cam_src, "T_cam_src")
    n = P.shape[0]
    if camera.width * camera.height >= 2**31:
        raise InputError(f"image {camera.width}x{camera.height} too large for int32 pixels")
    u = np.empty(n)
    v = np.empty(n)
    z = np.empty(n)
    valid = np.empty(n, dtype=np.bool_)
    finite = np.empty(n, dtype=np.bool_)
    pixel = np.empty(n, dtype=np.int32)
    r_max2 = camera.max_radius ** 2
    args = (P, np.ascontiguousarray(T[:3, :3]), np.ascontiguousarray(T[:3, 3]),
            camera.model_code, camera.fx, camera.fy, camera.cx + PIXEL_CENTRE_OFFSET,
            camera.cy + PIXEL_CENTRE_OFFSET, camera.skew,
            camera.coefficients8, r_max2, DEPTH_EPS, camera.width, camera.height,
            u, v, z, valid, finite, pixel)
    if n >= PARALLEL_MIN_POINTS and numba.get_num_threads() > 1:
        _project_kernel_parallel(*args, numba.get_num_threads())
    else:
        _project_kernel(*args)
    n_bad = n - int(np.count_nonzero(finite))
    return Projection(u, v, z, valid, finite, n_bad, pixel, camera.width, camera.height)
