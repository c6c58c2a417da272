"""The pinhole camera model and its loaders (ROS camera_info YAML, sensor_msgs/CameraInfo).

Projection of a point (X, Y, Z) in the camera's *optical* frame (z forward, x right, y down):
``x, y = X/Z, Y/Z`` -> distortion -> ``u = fx*x_d + skew*y_d + cx``, ``v = fy*y_d + cy``,
with the distortion models of OpenCV (which ROS uses):

- ``"none"``: ``x_d, y_d = x, y``.
- ``"plumb_bob"`` (radtan, D = k1 k2 p1 p2 k3) and ``"rational_polynomial"``
  (D = k1 k2 p1 p2 k3 k4 k5 k6), as ``cv2.projectPoints``.
- ``"equidistant"`` (fisheye, D = k1 k2 k3 k4), as ``cv2.fisheye.projectPoints``.

Distortion polynomials fold back beyond some radius (a point far outside the field of view
would land in the middle of the image). :attr:`PinholeCamera.max_radius` is the normalised
radius ``sqrt(x^2 + y^2)`` up to which the radial part is monotonic; :func:`project` treats
points beyond it as not valid, so a folded point can never land inside a detection box.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import KW_ONLY, dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from travnav.errors import ConfigError

#: Distortion models and the number of coefficients each takes.
DISTORTION_SIZES: dict[str, int] = {
    "none": 0, "plumb_bob": 5, "rational_polynomial": 8, "equidistant": 4,
}
_ALIASES = {"": "none", "radtan": "plumb_bob", "radial-tangential": "plumb_bob",
            "fisheye": "equidistant", "kannala_brandt": "equidistant"}
#: Integer codes the projection kernel switches on.
MODEL_CODES: dict[str, int] = {"none": 0, "plumb_bob": 1, "rational_polynomial": 1,
                               "equidistant": 2}
#: Normalised radius (tan of ~87 degrees) beyond which a distorted pinhole model is not trusted.
_RADIUS_CAP = 20.0


@dataclass(frozen=True)
class PinholeCamera:
    """Intrinsics of one camera: focal lengths, principal point and skew in pixels, image size,
    and distortion. ``fx fy cx cy`` may be positional; everything else is keyword-only so a
    call can never silently swap ``skew`` and ``width``."""

    fx: float
    fy: float
    cx: float
    cy: float
    _: KW_ONLY
    width: int
    height: int
    skew: float = 0.0
    distortion_model: str = "none"
    D: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        src = "PinholeCamera"
        for name in ("fx", "fy", "cx", "cy", "skew"):
            value = getattr(self, name)
            if isinstance(value, bool) or not _is_real(value) or not math.isfinite(value):
                raise ConfigError("must be a finite number", source=src, field=name, value=value)
            object.__setattr__(self, name, float(value))
        for name in ("fx", "fy"):
            if getattr(self, name) <= 0:
                raise ConfigError("must be > 0", source=src, field=name, value=getattr(self, name))
        for name in ("width", "height"):
            value = getattr(self, name)
            if not _is_positive_int(value):
                raise ConfigError("must be a positive integer", source=src, field=name,
                                  value=value)
            object.__setattr__(self, name, int(value))
        model, coeffs = _normalise_distortion(self.distortion_model, self.D, src, "D")
        object.__setattr__(self, "distortion_model", model)
        object.__setattr__(self, "D", coeffs)

    @property
    def K(self) -> np.ndarray:  # noqa: N802 - the standard name of the camera matrix
        """The 3x3 camera matrix ``[[fx, skew, cx], [0, fy, cy], [0, 0, 1]]``."""
        return np.array([[self.fx, self.skew, self.cx], [0.0, self.fy, self.cy],
                         [0.0, 0.0, 1.0]])

    @property
    def model_code(self) -> int:
        """Integer code of the distortion model for the numba kernel."""
        return MODEL_CODES[self.distortion_model]

    @property
    def coefficients8(self) -> np.ndarray:
        """D padded with zeros to 8 float64 values (the kernel's fixed layout)."""
        out = np.zeros(8)
        out[: len(self.D)] = self.D
        return out

    @cached_property
    def max_radius(self) -> float:
        """Largest normalised radius ``sqrt((X/Z)^2 + (Y/Z)^2)`` up to which the radial
        distortion is monotonic (``inf`` without distortion). Tangential terms are small
        and not part of the check."""
        return _monotonic_radius(self.distortion_model, self.D)

    @classmethod
    def from_camera_info_yaml(cls, path: str | Path, *, rectified: bool = False) -> PinholeCamera:
        """Load a ROS ``camera_info`` YAML (as written by camera_calibration / camera_info_manager).

        ``rectified=True`` builds the camera of the *rectified* image from
        ``projection_matrix`` (no distortion) instead of the raw one from ``camera_matrix`` + D.
        """
        from travnav.safe_load import load_yaml_file  # bounded, UTF-8-checked, strict keys

        src = str(path)
        data = load_yaml_file(path, "camera_info file", max_bytes=1024 * 1024)
        if not isinstance(data, Mapping):
            raise ConfigError("top level must be a mapping of camera_info fields", source=src,
                              value=type(data).__name__)
        return _from_yaml_mapping(data, src, rectified)

    @classmethod
    def from_camera_info(cls, info: Mapping[str, Any] | Any, *,
                         rectified: bool = False) -> PinholeCamera:
        """Build from a ``sensor_msgs/CameraInfo``-like dict (keys width height K D R P
        distortion_model, or the ROS 2 lowercase k d r p), from a message object with those
        attributes (e.g. rosbags), or from a dict in camera_info YAML layout."""
        src = "camera_info"
        if not isinstance(info, Mapping):
            names = ("width", "height", "distortion_model", "K", "D", "R", "P",
                     "k", "d", "r", "p")
            if not hasattr(info, "width"):
                raise ConfigError("expected a mapping or a CameraInfo message", source=src,
                                  value=type(info).__name__)
            info = {n: getattr(info, n) for n in names if hasattr(info, n)}
        if "image_width" in info or "camera_matrix" in info:
            return _from_yaml_mapping(info, src, rectified)
        return _from_msg_mapping(info, src, rectified)


# --- parsing helpers -------------------------------------------------------------------------

def _is_real(value: object) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating))


def _is_positive_int(value: object) -> bool:
    return (isinstance(value, (int, np.integer)) and not isinstance(value, bool)
            and int(value) > 0)


def _normalise_distortion(model: object, coeffs: object, src: str,
                          coeff_field: str) -> tuple[str, tuple[float, ...]]:
    """Canonical model name and coefficient tuple; pads plumb_bob's 4 to 5 values, accepts
    trailing zeros beyond a model's size (some drivers always publish 8) and all-zero D for
    "none"."""
    if not isinstance(model, str):
        raise ConfigError("must be a string", source=src, field="distortion_model", value=model)
    name = _ALIASES.get(model.strip().lower(), model.strip().lower())
    if name not in DISTORTION_SIZES:
        raise ConfigError(f"unknown distortion model, expected one of {sorted(DISTORTION_SIZES)}",
                          source=src, field="distortion_model", value=model)
    values = _float_list(coeffs, src, coeff_field)
    size = DISTORTION_SIZES[name]
    if len(values) > size:
        if any(v != 0.0 for v in values[size:]):
            raise ConfigError(f"{name!r} takes {size} coefficients", source=src,
                              field=coeff_field, value=list(values))
        values = values[:size]
    if name == "plumb_bob" and len(values) not in (0, 4, 5):
        raise ConfigError("plumb_bob takes k1 k2 p1 p2 [k3]", source=src, field=coeff_field,
                          value=list(values))
    if name == "rational_polynomial" and len(values) not in (0, 5, 8):
        raise ConfigError("rational_polynomial takes k1 k2 p1 p2 k3 [k4 k5 k6]", source=src,
                          field=coeff_field, value=list(values))
    if name == "equidistant" and len(values) not in (0, 4):
        raise ConfigError("equidistant takes k1 k2 k3 k4", source=src, field=coeff_field,
                          value=list(values))
    return name, tuple(values) + (0.0,) * (size - len(values))


def _float_list(value: object, src: str, field: str) -> tuple[float, ...]:
    if value is None:
        return ()
    try:
        arr = np.asarray(value, dtype=np.float64).ravel()
    except (TypeError, ValueError) as exc:
        raise ConfigError("must be a list of numbers", source=src, field=field,
                          value=value) from exc
    if isinstance(value, str) or not np.all(np.isfinite(arr)):
        raise ConfigError("must be a list of finite numbers", source=src, field=field,
                          value=value)
    return tuple(float(v) for v in arr)


def _yaml_matrix(data: Mapping[str, Any], key: str, shape: tuple[int, int], src: str,
                 required: bool) -> np.ndarray | None:
    """Read a camera_info ``{rows, cols, data}`` matrix and check its declared shape."""
    if key not in data or data[key] is None:
        if required:
            raise ConfigError("missing", source=src, field=key)
        return None
    block = data[key]
    if not isinstance(block, Mapping):
        raise ConfigError("must be a mapping with rows, cols, data", source=src, field=key,
                          value=block)
    for sub in ("rows", "cols", "data"):
        if sub not in block:
            raise ConfigError("missing", source=src, field=f"{key}.{sub}")
    rows, cols = block["rows"], block["cols"]
    if (rows, cols) != shape:
        raise ConfigError(f"must be {shape[0]}x{shape[1]}", source=src, field=f"{key}.rows/cols",
                          value=(rows, cols))
    values = _float_list(block["data"], src, f"{key}.data")
    if len(values) != rows * cols:
        raise ConfigError(f"must hold rows*cols = {rows * cols} numbers", source=src,
                          field=f"{key}.data", value=len(values))
    return np.array(values).reshape(shape)


def _msg_matrix(data: Mapping[str, Any], keys: tuple[str, str], shape: tuple[int, int], src: str,
                required: bool) -> np.ndarray | None:
    key = next((k for k in keys if k in data and data[k] is not None), None)
    if key is None:
        if required:
            raise ConfigError("missing", source=src, field=keys[0])
        return None
    values = _float_list(data[key], src, key)
    if len(values) != shape[0] * shape[1]:
        raise ConfigError(f"must hold {shape[0] * shape[1]} numbers", source=src, field=key,
                          value=len(values))
    return np.array(values).reshape(shape)


def _int_field(data: Mapping[str, Any], key: str, src: str) -> int:
    if key not in data:
        raise ConfigError("missing", source=src, field=key)
    if not _is_positive_int(data[key]):
        raise ConfigError("must be a positive integer", source=src, field=key, value=data[key])
    return int(data[key])


def _from_yaml_mapping(data: Mapping[str, Any], src: str, rectified: bool) -> PinholeCamera:
    width = _int_field(data, "image_width", src)
    height = _int_field(data, "image_height", src)
    K = _yaml_matrix(data, "camera_matrix", (3, 3), src, required=True)
    assert K is not None  # required=True raises instead of returning None
    dist = data.get("distortion_coefficients")
    if isinstance(dist, Mapping):
        if "data" not in dist:
            raise ConfigError("missing", source=src, field="distortion_coefficients.data")
        coeffs = dist["data"]
    elif dist is None:
        coeffs = None
    else:
        raise ConfigError("must be a mapping with rows, cols, data", source=src,
                          field="distortion_coefficients", value=dist)
    R = _yaml_matrix(data, "rectification_matrix", (3, 3), src, required=False)
    P = _yaml_matrix(data, "projection_matrix", (3, 4), src, required=rectified)
    values = _float_list(coeffs, src, "distortion_coefficients.data")
    model = data.get("distortion_model", "plumb_bob" if any(values) else "none")
    return _build(width, height, K, model, values, R, P, src, rectified,
                  ("camera_matrix", "distortion_coefficients.data", "rectification_matrix",
                   "projection_matrix"))


def _from_msg_mapping(data: Mapping[str, Any], src: str, rectified: bool) -> PinholeCamera:
    width = _int_field(data, "width", src)
    height = _int_field(data, "height", src)
    K = _msg_matrix(data, ("K", "k"), (3, 3), src, required=True)
    assert K is not None  # required=True raises instead of returning None
    d_key = "D" if data.get("D") is not None else "d"
    values = _float_list(data.get(d_key), src, d_key)
    R = _msg_matrix(data, ("R", "r"), (3, 3), src, required=False)
    P = _msg_matrix(data, ("P", "p"), (3, 4), src, required=rectified)
    model = data.get("distortion_model", "plumb_bob" if any(values) else "none")
    return _build(width, height, K, model, values, R, P, src, rectified, ("K", d_key, "R", "P"))


def _build(width: int, height: int, K: np.ndarray, model: object, coeffs: object,
           R: np.ndarray | None, P: np.ndarray | None, src: str, rectified: bool,
           names: tuple[str, str, str, str]) -> PinholeCamera:
    k_name, d_name, r_name, p_name = names
    model_name, D = _normalise_distortion(model, coeffs, src, d_name)
    # entries of a rotation lie in [-1, 1]; checked first so R @ R.T cannot overflow
    if R is not None and (not np.all(np.abs(R) <= 1 + 1e-6)
                          or not np.allclose(R @ R.T, np.eye(3), atol=1e-6)):
        raise ConfigError("must be a rotation matrix", source=src, field=r_name,
                          value=R.ravel().tolist())
    if rectified:
        assert P is not None
        if R is not None and not np.allclose(R, np.eye(3), atol=1e-9):
            raise ConfigError("rectified=True assumes a monocular camera (identity R); "
                              "compose R into T_cam_src instead", source=src, field=r_name,
                              value=R.ravel().tolist())
        if P[0, 3] != 0 or P[1, 3] != 0:
            raise ConfigError("rectified=True does not apply a stereo baseline (Tx, Ty); "
                              "compose it into T_cam_src instead", source=src, field=p_name,
                              value=P.ravel().tolist())
        K, model_name, D, k_name = P[:, :3], "none", (), p_name
    if K[1, 0] != 0 or K[2, 0] != 0 or K[2, 1] != 0 or K[2, 2] != 1:
        raise ConfigError("must be [[fx, s, cx], [0, fy, cy], [0, 0, 1]]", source=src,
                          field=k_name, value=K.ravel().tolist())
    if K[0, 0] <= 0 or K[1, 1] <= 0:
        raise ConfigError("focal lengths fx, fy must be > 0", source=src, field=k_name,
                          value=K.ravel().tolist())
    # Every field was checked above, so this cannot raise with a less precise message.
    return PinholeCamera(K[0, 0], K[1, 1], K[0, 2], K[1, 2], width=width, height=height,
                         skew=K[0, 1], distortion_model=model_name, D=D)


def _monotonic_radius(model: str, D: tuple[float, ...]) -> float:
    """See :attr:`PinholeCamera.max_radius`. Scans the radial map on a fine grid and returns
    the last radius before its slope (or, for the rational model, its denominator) stops
    being positive."""
    if model == "none" or not any(D):
        return math.inf
    c = np.zeros(8)
    c[: len(D)] = D
    if model == "equidistant":
        theta = np.linspace(0.0, math.pi / 2, 20001)[:-1]
        t2 = theta * theta
        f = theta * (1 + t2 * (c[0] + t2 * (c[1] + t2 * (c[2] + t2 * c[3]))))
        bad = np.flatnonzero(np.diff(f) <= 0)
        return math.tan(theta[bad[0]]) if bad.size else math.inf
    r = np.linspace(0.0, _RADIUS_CAP, 20001)
    r2 = r * r
    num = 1 + r2 * (c[0] + r2 * (c[1] + r2 * c[4]))
    den = 1 + r2 * (c[5] + r2 * (c[6] + r2 * c[7]))
    f = r * num / np.where(den > 0, den, np.nan)
    step = np.diff(f)
    bad = np.flatnonzero(~(step > 0) | ~(den[1:] > 0))
    return float(r[bad[0]]) if bad.size else _RADIUS_CAP
