"""One pure numpy conversion per ROS message type, both ways.

Readers duck-type: they take any object with the ROS field names (rosbags dataclasses of a ROS 1
or ROS 2 store, rclpy messages whose arrays may be ``array.array``, lists, bytes or numpy arrays)
and return numpy arrays or travnav types. Writers build rosbags ROS 2 messages from
:func:`travnav.io.typestore.msg_class`, ready for ``serialize_cdr`` or an MCAP writer.

Every malformed input raises :class:`~travnav.errors.MessageError` whose text names the message
type, the field and its value, e.g. ``sensor_msgs/Image: field 'step': 100 is smaller than
width*3 = 1920``. Sizes are checked against the bytes actually present before anything is
allocated, so an absurd ``width`` or ``height`` is refused rather than attempted.
"""

from __future__ import annotations

import array
import io
import math
import operator
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, SupportsIndex, cast

import numpy as np

from travnav.errors import InputError, MessageError
from travnav.geometry.camera import PinholeCamera
from travnav.geometry.transforms import check_transform, transform_from_xyz_quat
from travnav.io.typestore import msg_class
from travnav.perception.types import Detection

if TYPE_CHECKING:
    from travnav.costmap.grid import Costmap2D

__all__ = [
    "COLOUR_ENCODINGS",
    "DEPTH_ENCODINGS",
    "MAX_DECODED_PIXELS",
    "OCCUPANCY_TABLE",
    "POINTFIELD_TYPES",
    "QUAT_NORM_TOL",
    "ScanPoints",
    "camera_info_to_camera",
    "camera_to_camera_info",
    "compressed_image_to_rgb",
    "costmap_to_occupancy_grid",
    "detections_from_msg",
    "detections_to_msg",
    "header",
    "image_to_depth",
    "image_to_rgb",
    "laserscan",
    "laserscan_to_points",
    "matrix_to_transform",
    "ns_to_stamp",
    "path_to_msg",
    "pointcloud2_fields",
    "pointcloud2_to_points",
    "points_to_pointcloud2",
    "pose_to_matrix",
    "rgb_to_image",
    "stamp_to_ns",
    "tf_message",
    "transform_stamped",
    "transform_to_matrix",
]

_U8 = 2**8 - 1
_U32 = 2**32 - 1
_I32 = (-(2**31), 2**31 - 1)
_NS = 1_000_000_000
#: A compressed image declaring more pixels than this is refused before it is decoded.
MAX_DECODED_PIXELS = 64_000_000
#: A quaternion whose norm is within this of 1 is normalised; further off is refused.
QUAT_NORM_TOL = 1e-3

# --- field access helpers --------------------------------------------------------------------

_MISSING = object()


def _show(value: object, limit: int = 60) -> str:
    """A short repr for error messages (fuzzed values can be megabytes)."""
    try:
        text = repr(value)
    except Exception:  # a broken __repr__ must not hide the real error
        text = f"<{type(value).__name__}>"
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _err(typ: str, where: str, detail: str) -> MessageError:
    return MessageError(f"{typ}: field {where!r}: {detail}")


def _attr(obj: object, name: str, typ: str, where: str | None = None) -> Any:
    value = getattr(obj, name, _MISSING)
    if value is _MISSING:
        raise MessageError(f"{typ}: missing field {where or name!r} "
                           f"(got a {type(obj).__name__})")
    return value


def _int_value(value: object, typ: str, where: str, lo: int = 0, hi: int = _U32) -> int:
    if isinstance(value, (bool, np.bool_)):
        value = int(value)
    try:
        # anything without __index__ raises the TypeError handled below
        number = operator.index(cast(SupportsIndex, value))
    except TypeError:
        raise _err(typ, where, f"{_show(value)} is not an integer") from None
    if not lo <= number <= hi:
        raise _err(typ, where, f"{number} is out of range [{lo}, {hi}]")
    return number


def _int(obj: object, name: str, typ: str, where: str | None = None, lo: int = 0,
         hi: int = _U32) -> int:
    return _int_value(_attr(obj, name, typ, where), typ, where or name, lo, hi)


def _real_value(value: object, typ: str, where: str, finite: bool = True) -> float:
    if isinstance(value, (bool, np.bool_)) or not isinstance(
            value, (int, float, np.integer, np.floating)):
        raise _err(typ, where, f"{_show(value)} is not a number")
    try:
        number = float(value)
    except OverflowError:
        raise _err(typ, where, f"{_show(value)} does not fit a float64") from None
    if finite and not math.isfinite(number):
        raise _err(typ, where, f"{number} is not finite")
    return number


def _real(obj: object, name: str, typ: str, where: str | None = None,
          finite: bool = True) -> float:
    return _real_value(_attr(obj, name, typ, where), typ, where or name, finite)


def _str(obj: object, name: str, typ: str, where: str | None = None) -> str:
    value = _attr(obj, name, typ, where)
    if not isinstance(value, str):
        raise _err(typ, where or name, f"{_show(value)} is not a string")
    return value


def _seq(value: object, typ: str, where: str) -> Sequence[Any]:
    if isinstance(value, (str, bytes, bytearray, Mapping)) or not isinstance(
            value, (Sequence, np.ndarray)):
        raise _err(typ, where, f"{_show(value)} is not a sequence")
    return cast(Sequence[Any], value)  # an ndarray is sized and indexed like one


def _bytes(value: object, typ: str, where: str = "data") -> np.ndarray:
    """``value`` (ndarray, bytes, array.array, memoryview, list of ints) as flat uint8."""
    if isinstance(value, np.ndarray):
        flat = np.ascontiguousarray(value).reshape(-1)
        if flat.dtype == np.uint8:
            return flat
        if flat.dtype == np.int8:
            return flat.view(np.uint8)
        if flat.dtype.kind in "iu":
            if flat.size and (int(flat.min()) < 0 or int(flat.max()) > _U8):
                raise _err(typ, where, "integer values outside 0..255")
            return flat.astype(np.uint8)
        raise _err(typ, where, f"dtype {flat.dtype} is not a byte array")
    if isinstance(value, array.array):
        if value.typecode not in "bB":
            raise _err(typ, where, f"array.array of typecode {value.typecode!r} is not bytes")
        return np.frombuffer(value, dtype=np.uint8)
    if isinstance(value, (bytes, bytearray, memoryview)):
        try:
            return np.frombuffer(value, dtype=np.uint8)
        except (ValueError, TypeError) as exc:
            raise _err(typ, where, f"unreadable buffer: {exc}") from None
    if isinstance(value, (list, tuple)):
        if not value:
            return np.empty(0, np.uint8)
        try:
            arr = np.asarray(value)
        except (ValueError, TypeError, OverflowError):
            raise _err(typ, where, "is not a list of byte values") from None
        if arr.ndim != 1 or arr.dtype.kind not in "iu":
            raise _err(typ, where, "is not a list of byte values")
        if int(arr.min()) < 0 or int(arr.max()) > _U8:
            raise _err(typ, where, "integer values outside 0..255")
        return arr.astype(np.uint8)
    raise _err(typ, where, f"{_show(value)} is not a byte sequence")


def _floats(value: object, typ: str, where: str) -> np.ndarray:
    """A 1-D numeric sequence as float64."""
    if isinstance(value, (str, bytes, bytearray, Mapping)) or value is None:
        raise _err(typ, where, f"{_show(value)} is not a sequence of numbers")
    if isinstance(value, (list, tuple)) and not value:
        return np.empty(0)
    try:
        arr = np.asarray(value)
    except (ValueError, TypeError, OverflowError):
        raise _err(typ, where, "is not a sequence of numbers") from None
    if arr.ndim != 1 or arr.dtype.kind not in "iuf":
        raise _err(typ, where, f"is not a 1-D sequence of numbers (shape {arr.shape}, "
                               f"dtype {arr.dtype})")
    return arr.astype(np.float64)


# --- time ------------------------------------------------------------------------------------

def stamp_to_ns(stamp: Any) -> int:
    """Nanoseconds of a ``builtin_interfaces/Time`` (``sec``/``nanosec``; rospy's
    ``secs``/``nsecs`` too)."""
    typ = "builtin_interfaces/Time"
    if hasattr(stamp, "sec"):
        sec = _int(stamp, "sec", typ, lo=_I32[0], hi=_U32)
        nsec = _int(stamp, "nanosec", typ, hi=_NS - 1)
    elif hasattr(stamp, "secs"):
        sec = _int(stamp, "secs", typ, lo=_I32[0], hi=_U32)
        nsec = _int(stamp, "nsecs", typ, hi=_NS - 1)
    else:
        raise MessageError(f"{typ}: missing field 'sec' (got a {type(stamp).__name__})")
    return sec * _NS + nsec


def ns_to_stamp(ns: int) -> Any:
    """``builtin_interfaces/msg/Time`` of ``ns`` nanoseconds (sec is floor(ns / 1e9))."""
    typ = "builtin_interfaces/Time"
    if isinstance(ns, (float, np.floating)) and math.isfinite(ns) and float(ns).is_integer():
        ns = int(ns)
    value = _int_value(ns, typ, "stamp_ns", lo=_I32[0] * _NS, hi=_I32[1] * _NS + _NS - 1)
    sec, nanosec = divmod(value, _NS)
    return msg_class("builtin_interfaces/msg/Time")(sec=sec, nanosec=nanosec)


def header(stamp_ns: int, frame_id: str) -> Any:
    """``std_msgs/msg/Header`` with the given stamp (ns) and frame."""
    if not isinstance(frame_id, str):
        raise _err("std_msgs/Header", "frame_id", f"{_show(frame_id)} is not a string")
    return msg_class("std_msgs/msg/Header")(stamp=ns_to_stamp(stamp_ns), frame_id=frame_id)


# --- sensor_msgs/LaserScan ---------------------------------------------------------------------

@dataclass(frozen=True)
class ScanPoints:
    """A LaserScan as points in the scan's own frame.

    ``hit[i]``: a return within [range_min, range_max]. A beam with no return (+inf or beyond
    range_max) has ``hit`` False and its point at range_max (for clearing only); an invalid
    beam (NaN, -inf, below range_min) has a NaN point.
    """

    points: np.ndarray
    hit: np.ndarray
    angles: np.ndarray
    ranges: np.ndarray

    @property
    def no_return(self) -> np.ndarray:
        """Beams without a return whose point lies at range_max (finite and not a hit)."""
        return ~self.hit & np.isfinite(self.points[:, 0])


def _scan_limits(range_min: float, range_max: float, typ: str) -> None:
    if range_min < 0:
        raise _err(typ, "range_min", f"{range_min} is negative")
    if range_max < range_min:
        raise _err(typ, "range_max", f"{range_max} is smaller than range_min = {range_min}")


def laserscan_to_points(msg: Any) -> ScanPoints:
    """Points of a ``sensor_msgs/LaserScan`` with laser_geometry / REP-117 semantics.

    angle_i = angle_min + i*angle_increment (float64); a hit is range_min <= r <= range_max;
    +inf is "no return" (hit False, point at range_max along the beam, for clearing: nav2's
    ``inf_is_valid``); NaN, -inf, r < range_min and a finite r > range_max are invalid (NaN
    point, hit False): laser_geometry drops out-of-range values, and a finite reading beyond
    the range (a reflection off glass) must not clear what lies before it.
    """
    typ = "sensor_msgs/LaserScan"
    ranges = _floats(_attr(msg, "ranges", typ), typ, "ranges")
    range_min = _real(msg, "range_min", typ)
    range_max = _real(msg, "range_max", typ)
    _scan_limits(range_min, range_max, typ)
    n = ranges.size
    if n == 0:
        return ScanPoints(np.empty((0, 3)), np.empty(0, bool), np.empty(0), np.empty(0))
    angle_min = _real(msg, "angle_min", typ)
    if n > 1:
        inc = _real(msg, "angle_increment", typ)
        if inc == 0.0:
            raise _err(typ, "angle_increment", f"must be non-zero for {n} beams, got 0")
        with np.errstate(over="ignore", invalid="ignore"):
            angles = angle_min + np.arange(n, dtype=np.float64) * inc
        if not np.isfinite(angles[-1]):
            raise _err(typ, "angle_increment",
                       f"{inc}: angle_min + {n - 1}*angle_increment is not finite")
    else:
        angles = np.full(1, angle_min)
    hit = (ranges >= range_min) & (ranges <= range_max)
    no_return = ranges == np.inf
    rho = np.where(hit, ranges, np.where(no_return, range_max, np.nan))
    points = np.empty((n, 3))
    points[:, 0] = rho * np.cos(angles)
    points[:, 1] = rho * np.sin(angles)
    points[:, 2] = np.where(hit | no_return, 0.0, np.nan)
    return ScanPoints(points, hit, angles, ranges)


def _f32(value: float) -> float:
    """``value`` rounded to float32 (what a float32 message field holds after CDR)."""
    with np.errstate(over="ignore"):
        return float(np.float32(value))


def laserscan(ranges: Any, angle_min: float, angle_increment: float, range_min: float,
              range_max: float, stamp_ns: int, frame_id: str, scan_time: float = 0.0,
              time_increment: float = 0.0) -> Any:
    """``sensor_msgs/msg/LaserScan`` (float32 fields; angle_max = angle_min + (N-1)*inc)."""
    typ = "sensor_msgs/LaserScan"
    r = _floats(ranges, typ, "ranges").astype(np.float32)
    values = {}
    for name, value in (("angle_min", angle_min), ("angle_increment", angle_increment),
                        ("range_min", range_min), ("range_max", range_max),
                        ("scan_time", scan_time), ("time_increment", time_increment)):
        values[name] = _real_value(_f32(_real_value(value, typ, name)), typ, name)
    _scan_limits(values["range_min"], values["range_max"], typ)
    if r.size > 1 and values["angle_increment"] == 0.0:
        raise _err(typ, "angle_increment", f"must be non-zero for {r.size} beams, got 0")
    angle_max = _real_value(
        _f32(values["angle_min"] + max(r.size - 1, 0) * values["angle_increment"]), typ,
        "angle_max")
    return msg_class("sensor_msgs/msg/LaserScan")(
        header=header(stamp_ns, frame_id), angle_min=values["angle_min"], angle_max=angle_max,
        angle_increment=values["angle_increment"], time_increment=values["time_increment"],
        scan_time=values["scan_time"], range_min=values["range_min"],
        range_max=values["range_max"], ranges=r, intensities=np.empty(0, np.float32))


# --- sensor_msgs/PointCloud2 -------------------------------------------------------------------

#: PointField datatype -> numpy type code (INT8=1 ... FLOAT64=8).
POINTFIELD_TYPES: dict[int, str] = {1: "i1", 2: "u1", 3: "i2", 4: "u2", 5: "i4", 6: "u4",
                                    7: "f4", 8: "f8"}
_POINTFIELD_CODES = {code: datatype for datatype, code in POINTFIELD_TYPES.items()}


@dataclass(frozen=True)
class _Field:
    offset: int
    dtype: np.dtype
    count: int


@dataclass(frozen=True)
class _Cloud:
    height: int
    width: int
    point_step: int
    row_step: int
    data: np.ndarray
    fields: dict[str, _Field]


def _cloud(msg: Any) -> _Cloud:
    """Validated layout of a PointCloud2; the data is known to cover every field read."""
    typ = "sensor_msgs/PointCloud2"
    big = bool(_int(msg, "is_bigendian", typ, hi=_U8))
    order = ">" if big else "<"
    height = _int(msg, "height", typ)
    width = _int(msg, "width", typ)
    point_step = _int(msg, "point_step", typ)
    row_step = _int(msg, "row_step", typ)
    fields: dict[str, _Field] = {}
    for i, field in enumerate(_seq(_attr(msg, "fields", typ), typ, "fields")):
        where = f"fields[{i}]"
        name = _str(field, "name", typ, f"{where}.name")
        offset = _int(field, "offset", typ, f"{where}.offset")
        datatype = _int(field, "datatype", typ, f"{where}.datatype", hi=_U8)
        count = _int(field, "count", typ, f"{where}.count")
        if count == 0:
            continue  # holds no data (ROS's read_points reads nothing for it either)
        if datatype not in POINTFIELD_TYPES:
            raise _err(typ, f"{where}.datatype",
                       f"{datatype} is not a PointField type (1=INT8 .. 8=FLOAT64)")
        if name in fields:
            raise _err(typ, f"{where}.name", f"{name!r} appears twice")
        dtype = np.dtype(order + POINTFIELD_TYPES[datatype])
        end = offset + dtype.itemsize * count
        if end > point_step:
            raise _err(typ, "point_step", f"{point_step} is smaller than the end of field "
                       f"{name!r} (offset {offset} + {dtype.itemsize * count} bytes = {end})")
        fields[name] = _Field(offset, dtype, count)
    if height and width and row_step < width * point_step:
        raise _err(typ, "row_step",
                   f"{row_step} is smaller than width*point_step = {width * point_step}")
    data = _bytes(_attr(msg, "data", typ), typ)
    if height and width and data.size < row_step * height:
        raise _err(typ, "data", f"{data.size} bytes is shorter than row_step*height = "
                                f"{row_step * height}")
    return _Cloud(height, width, point_step, row_step, data, fields)


def _field_view(cloud: _Cloud, field: _Field) -> np.ndarray:
    """Strided (height, width[, count]) view of one field inside the data (no copy)."""
    shape: tuple[int, ...] = (cloud.height, cloud.width)
    strides: tuple[int, ...] = (cloud.row_step, cloud.point_step)
    if field.count > 1:
        shape += (field.count,)
        strides += (field.dtype.itemsize,)
    return np.ndarray(shape, dtype=field.dtype, buffer=cloud.data, offset=field.offset,
                      strides=strides)


def pointcloud2_fields(msg: Any) -> dict[str, np.ndarray]:
    """Every field of a ``sensor_msgs/PointCloud2`` as a native-endian array, points in row
    order: shape (N,) for count 1, (N, count) otherwise. NaN points are kept."""
    cloud = _cloud(msg)
    n = cloud.height * cloud.width
    out = {}
    for name, field in cloud.fields.items():
        native = field.dtype.newbyteorder("=")
        shape = (n,) if field.count == 1 else (n, field.count)
        if n == 0:
            out[name] = np.empty(shape, native)
        else:
            with np.errstate(invalid="ignore"):  # signalling NaNs in random data
                out[name] = _field_view(cloud, field).astype(native).reshape(shape)
    return out


def pointcloud2_to_points(msg: Any, fields: Sequence[str] = ("x", "y", "z")) -> np.ndarray:
    """(N, 3) float64 of the three named fields of a ``sensor_msgs/PointCloud2`` (NaN kept)."""
    typ = "sensor_msgs/PointCloud2"
    if isinstance(fields, str) or not isinstance(fields, Sequence) or len(fields) != 3:
        raise MessageError(f"{typ}: pointcloud2_to_points needs 3 field names, got {fields!r}")
    cloud = _cloud(msg)
    for name in fields:
        if name not in cloud.fields:
            raise _err(typ, "fields", f"no field named {name!r} (has {sorted(cloud.fields)})")
        if cloud.fields[name].count != 1:
            raise _err(typ, "fields", f"field {name!r} has count {cloud.fields[name].count}, "
                                      "expected 1")
    out = np.empty((cloud.height, cloud.width, 3))
    if out.size:
        with np.errstate(invalid="ignore"):  # signalling NaNs in random data
            for k, name in enumerate(fields):
                out[..., k] = _field_view(cloud, cloud.fields[name])
    return out.reshape(-1, 3)


def _extra_field(name: str, values: Any, n: int) -> np.ndarray:
    typ = "sensor_msgs/PointCloud2"
    try:
        arr = np.asarray(values)
    except (ValueError, TypeError):
        raise _err(typ, name, "is not an array") from None
    if arr.shape != (n,):
        raise _err(typ, name, f"must have shape ({n},) like points, got {arr.shape}")
    if arr.dtype == np.bool_:
        return arr.astype("<u1")
    if arr.dtype.kind == "f":
        with np.errstate(over="ignore"):
            return arr.astype("<f4")
    if arr.dtype.kind in "iu":
        if arr.dtype.itemsize <= 4:
            return arr.astype(arr.dtype.newbyteorder("<"))
        if arr.size == 0 or (int(arr.min()) >= _I32[0] and int(arr.max()) <= _I32[1]):
            return arr.astype("<i4")
        raise _err(typ, name, f"{arr.dtype} values outside the int32 range")
    raise _err(typ, name, f"dtype {arr.dtype} has no PointField type")


def points_to_pointcloud2(points: Any, stamp_ns: int, frame_id: str,
                          extra: dict[str, np.ndarray] | None = None) -> Any:
    """``sensor_msgs/msg/PointCloud2``: x, y, z FLOAT32, then each ``extra`` field (bool/uint8
    -> UINT8, float -> FLOAT32, int32 -> INT32, other ints by size), little-endian, height 1,
    each field at its natural alignment; is_dense when every x, y, z is finite."""
    typ = "sensor_msgs/PointCloud2"
    try:
        P = np.asarray(points)
    except (ValueError, TypeError):
        raise _err(typ, "points", "is not an (N, 3) array") from None
    if P.ndim != 2 or P.shape[1] != 3 or P.dtype.kind not in "iuf":
        raise _err(typ, "points", f"must be a numeric (N, 3) array, got shape {P.shape}, "
                                  f"dtype {P.dtype}")
    n = P.shape[0]
    columns: list[tuple[str, np.ndarray]] = []
    with np.errstate(over="ignore"):
        xyz = P.astype("<f4")
    columns += [("x", xyz[:, 0]), ("y", xyz[:, 1]), ("z", xyz[:, 2])]
    if extra is not None and not isinstance(extra, Mapping):
        raise _err(typ, "extra", f"must be a dict of field name -> array, got "
                                 f"{type(extra).__name__}")
    for name, values in (extra or {}).items():
        if not isinstance(name, str) or not name:
            raise _err(typ, "extra", f"field name {_show(name)} is not a non-empty string")
        if name in ("x", "y", "z"):
            raise _err(typ, "extra", f"field name {name!r} clashes with x, y, z")
        columns.append((name, _extra_field(name, values, n)))
    offset, align, specs = 0, 1, []
    for name, col in columns:
        size = col.dtype.itemsize
        offset = -(-offset // size) * size
        specs.append((name, col.dtype, offset))
        offset += size
        align = max(align, size)
    point_step = -(-offset // align) * align
    packed = np.zeros(n, dtype=np.dtype({"names": [s[0] for s in specs],
                                         "formats": [s[1] for s in specs],
                                         "offsets": [s[2] for s in specs],
                                         "itemsize": point_step}))
    for name, col in columns:
        packed[name] = col
    PointField = msg_class("sensor_msgs/msg/PointField")
    fields = [PointField(name=name, offset=off, datatype=_POINTFIELD_CODES[dt.str[1:]],
                         count=1) for name, dt, off in specs]
    return msg_class("sensor_msgs/msg/PointCloud2")(
        header=header(stamp_ns, frame_id), height=1, width=n, fields=fields,
        is_bigendian=False, point_step=point_step, row_step=point_step * n,
        data=packed.view(np.uint8).reshape(-1).copy(),
        is_dense=bool(np.all(np.isfinite(xyz))))


# --- sensor_msgs/Image -------------------------------------------------------------------------

#: Colour encodings :func:`image_to_rgb` reads: numpy type and channels.
COLOUR_ENCODINGS: dict[str, tuple[str, int]] = {
    "rgb8": ("u1", 3), "bgr8": ("u1", 3), "rgba8": ("u1", 4), "bgra8": ("u1", 4),
    "mono8": ("u1", 1), "mono16": ("u2", 1)}
#: Depth encodings :func:`image_to_depth` reads.
DEPTH_ENCODINGS: dict[str, tuple[str, int]] = {"16UC1": ("u2", 1), "32FC1": ("f4", 1)}
_ENCODINGS = {name.lower(): name for name in (*COLOUR_ENCODINGS, *DEPTH_ENCODINGS)}
_SUPPORTED = (f"colour (image_to_rgb): {', '.join(COLOUR_ENCODINGS)}; "
              f"depth (image_to_depth): {', '.join(DEPTH_ENCODINGS)}")


def _encoding(msg: Any, typ: str) -> str:
    raw = _str(msg, "encoding", typ)
    name = _ENCODINGS.get(raw.strip().lower())
    if name is None:
        raise _err(typ, "encoding", f"{raw!r} is not supported; supported are {_SUPPORTED}")
    return name


def _image_array(msg: Any, encoding: str, typ: str) -> np.ndarray:
    """(H, W, C) native-endian copy of the pixels, honouring step and is_bigendian."""
    code, channels = {**COLOUR_ENCODINGS, **DEPTH_ENCODINGS}[encoding]
    height = _int(msg, "height", typ)
    width = _int(msg, "width", typ)
    step = _int(msg, "step", typ)
    big = bool(_int(msg, "is_bigendian", typ, hi=_U8))
    dtype = np.dtype((">" if big else "<") + code)
    pixel = dtype.itemsize * channels
    if height and width and step < width * pixel:
        raise _err(typ, "step", f"{step} is smaller than width*{pixel} = {width * pixel}")
    data = _bytes(_attr(msg, "data", typ), typ)
    if height and width and data.size < step * height:
        raise _err(typ, "data",
                   f"{data.size} bytes is shorter than step*height = {step * height}")
    native = dtype.newbyteorder("=")
    if not (height and width):
        return np.empty((height, width, channels), native)
    view = np.ndarray((height, width, channels), dtype=dtype, buffer=data,
                      strides=(step, pixel, dtype.itemsize))
    with np.errstate(invalid="ignore"):  # signalling NaNs in float data
        return view.astype(native)


def image_to_rgb(msg: Any) -> np.ndarray:
    """(H, W, 3) uint8 RGB of a ``sensor_msgs/Image`` in rgb8, bgr8, rgba8, bgra8, mono8 or
    mono16 (mono16 keeps its high byte)."""
    typ = "sensor_msgs/Image"
    encoding = _encoding(msg, typ)
    if encoding in DEPTH_ENCODINGS:
        raise _err(typ, "encoding", f"{encoding!r} is a depth encoding; use image_to_depth")
    pixels = _image_array(msg, encoding, typ)
    if encoding == "mono16":
        pixels = (pixels >> 8).astype(np.uint8)
    if pixels.shape[2] == 1:
        return np.ascontiguousarray(np.repeat(pixels, 3, axis=2))
    if encoding.startswith("bgr"):
        return np.ascontiguousarray(pixels[:, :, 2::-1])
    return np.ascontiguousarray(pixels[:, :, :3])


def image_to_depth(msg: Any) -> np.ndarray:
    """(H, W) float32 metres of a depth ``sensor_msgs/Image``: 16UC1 (millimetres, 0 = invalid
    -> NaN) or 32FC1 (metres, as stored)."""
    typ = "sensor_msgs/Image"
    encoding = _encoding(msg, typ)
    if encoding not in DEPTH_ENCODINGS:
        raise _err(typ, "encoding", f"{encoding!r} is not a depth encoding "
                                    f"({', '.join(DEPTH_ENCODINGS)}); use image_to_rgb")
    pixels = _image_array(msg, encoding, typ)[:, :, 0]
    if encoding == "32FC1":
        with np.errstate(invalid="ignore"):
            return np.ascontiguousarray(pixels, dtype=np.float32)
    depth = pixels.astype(np.float32) / np.float32(1000.0)
    depth[pixels == 0] = np.nan
    return depth


def rgb_to_image(rgb: Any, stamp_ns: int, frame_id: str) -> Any:
    """``sensor_msgs/msg/Image`` (rgb8) of an (H, W, 3) uint8 array."""
    typ = "sensor_msgs/Image"
    arr = np.asarray(rgb)
    if arr.ndim != 3 or arr.shape[2] != 3 or arr.dtype != np.uint8:
        raise _err(typ, "data", f"rgb must be an (H, W, 3) uint8 array, got shape {arr.shape}, "
                                f"dtype {arr.dtype}")
    height, width = arr.shape[:2]
    return msg_class("sensor_msgs/msg/Image")(
        header=header(stamp_ns, frame_id), height=height, width=width, encoding="rgb8",
        is_bigendian=0, step=3 * width, data=np.ascontiguousarray(arr).reshape(-1).copy())


# --- sensor_msgs/CompressedImage ---------------------------------------------------------------

def _pil_formats(fmt: str, typ: str) -> list[str]:
    text = fmt.lower()
    if "compresseddepth" in text:
        raise _err(typ, "format", f"{fmt!r} is a compressedDepth image, not colour")
    found = [name for key, name in (("jpeg", "JPEG"), ("jpg", "JPEG"), ("png", "PNG"))
             if key in text]
    if found:
        return sorted(set(found))
    if text.strip():
        raise _err(typ, "format", f"{fmt!r} is not supported; supported are jpeg and png "
                                  "(e.g. 'rgb8; jpeg compressed bgr8')")
    return ["JPEG", "PNG"]


def compressed_image_to_rgb(msg: Any) -> np.ndarray:
    """(H, W, 3) uint8 RGB of a JPEG or PNG ``sensor_msgs/CompressedImage`` (format "jpeg",
    "png" or image_transport's "rgb8; jpeg compressed bgr8"); 16-bit PNG keeps its high byte."""
    from PIL import Image

    typ = "sensor_msgs/CompressedImage"
    formats = _pil_formats(_str(msg, "format", typ), typ)
    data = _bytes(_attr(msg, "data", typ), typ).tobytes()
    try:
        with Image.open(io.BytesIO(data), formats=formats) as img:
            width, height = img.size
            if width * height > MAX_DECODED_PIXELS:
                raise _err(typ, "data", f"{width}x{height} pixels is more than "
                                        f"{MAX_DECODED_PIXELS} (refused before decoding)")
            img.load()
            if img.mode.startswith("I"):  # 16-bit grey ("I;16", "I;16B", "I")
                grey = np.clip(np.asarray(img).astype(np.int64), 0, 65535) >> 8
                return np.repeat(grey.astype(np.uint8)[..., None], 3, axis=2)
            return np.asarray(img.convert("RGB"), dtype=np.uint8).copy()
    except MessageError:
        raise
    except Exception as exc:  # PIL raises OSError, SyntaxError, ValueError, bomb errors ...
        raise _err(typ, "data", f"{len(data)} bytes do not decode as {'/'.join(formats)}: "
                                f"{type(exc).__name__}: {exc}") from None


# --- sensor_msgs/CameraInfo --------------------------------------------------------------------

def camera_info_to_camera(msg: Any) -> PinholeCamera:
    """:class:`PinholeCamera` of a ``sensor_msgs/CameraInfo`` (ROS 1 ``K D R P`` or ROS 2
    ``k d r p``). All-zero plumb_bob / rational_polynomial D reads as model "none"; binning or
    a region of interest is refused (the intrinsics would not match the image)."""
    typ = "sensor_msgs/CameraInfo"
    for name in ("binning_x", "binning_y"):
        if hasattr(msg, name) and _int(msg, name, typ) > 1:
            raise _err(typ, name, f"{getattr(msg, name)}: binned images are not supported")
    roi = getattr(msg, "roi", None)
    if roi is not None:
        box = [_int(roi, k, typ, f"roi.{k}") if hasattr(roi, k) else 0
               for k in ("x_offset", "y_offset", "width", "height")]
        full = [0, 0, getattr(msg, "width", None), getattr(msg, "height", None)]
        if any(box) and box != full:
            raise _err(typ, "roi", f"{box} (x_offset, y_offset, width, height): a region of "
                                   "interest is not supported")
    try:
        camera = PinholeCamera.from_camera_info(msg)
    except Exception as exc:  # ConfigError (its text names the field) or a stray TypeError
        text = str(exc).removeprefix("camera_info: ")
        raise MessageError(f"{typ}: {text}") from exc
    if camera.distortion_model in ("plumb_bob", "rational_polynomial") and not any(camera.D):
        camera = replace(camera, distortion_model="none", D=())
    return camera


def camera_to_camera_info(camera: PinholeCamera, stamp_ns: int, frame_id: str) -> Any:
    """``sensor_msgs/msg/CameraInfo`` of ``camera``: K, D, R = identity, P = [K | 0]; model
    "none" is written as plumb_bob with D = 0 (what ROS tools expect)."""
    if not isinstance(camera, PinholeCamera):
        raise _err("sensor_msgs/CameraInfo", "camera",
                   f"expected a PinholeCamera, got {type(camera).__name__}")
    model, D = camera.distortion_model, np.asarray(camera.D, dtype=np.float64)
    if model == "none":
        model, D = "plumb_bob", np.zeros(5)
    K = camera.K
    P = np.hstack([K, np.zeros((3, 1))])
    roi = msg_class("sensor_msgs/msg/RegionOfInterest")(x_offset=0, y_offset=0, height=0,
                                                        width=0, do_rectify=False)
    return msg_class("sensor_msgs/msg/CameraInfo")(
        header=header(stamp_ns, frame_id), height=camera.height, width=camera.width,
        distortion_model=model, d=D, k=K.reshape(-1), r=np.eye(3).reshape(-1),
        p=P.reshape(-1), binning_x=0, binning_y=0, roi=roi)


# --- geometry_msgs: Transform, Pose ------------------------------------------------------------

def _quaternion(obj: Any, typ: str, where: str) -> np.ndarray:
    q = np.array([_real(obj, k, typ, f"{where}.{k}", finite=False) for k in "xyzw"])
    with np.errstate(over="ignore", invalid="ignore"):
        norm = float(np.linalg.norm(q))
    if not math.isfinite(norm) or norm < 1e-9:
        raise _err(typ, where, f"{q.tolist()} is not a rotation (zero or non-finite)")
    if abs(norm - 1.0) > QUAT_NORM_TOL:
        raise _err(typ, where, f"{q.tolist()} is not a unit quaternion (norm {norm:.6g})")
    return q / norm


def _rigid(obj: Any, typ: str, t_name: str, q_name: str) -> np.ndarray:
    t_obj = _attr(obj, t_name, typ)
    xyz = [_real(t_obj, k, typ, f"{t_name}.{k}") for k in "xyz"]
    quat = _quaternion(_attr(obj, q_name, typ), typ, q_name)
    return transform_from_xyz_quat(xyz, quat)


def transform_to_matrix(transform: Any) -> np.ndarray:
    """4x4 float64 of a ``geometry_msgs/Transform`` (translation, rotation xyzw)."""
    return _rigid(transform, "geometry_msgs/Transform", "translation", "rotation")


def pose_to_matrix(pose: Any) -> np.ndarray:
    """4x4 float64 of a ``geometry_msgs/Pose`` (position, orientation xyzw)."""
    return _rigid(pose, "geometry_msgs/Pose", "position", "orientation")


def _quat_msg(q: Sequence[float] | np.ndarray) -> Any:
    x, y, z, w = (float(v) for v in q)
    return msg_class("geometry_msgs/msg/Quaternion")(x=x, y=y, z=z, w=w)


def _matrix_parts(T: Any, typ: str) -> tuple[np.ndarray, np.ndarray]:
    from scipy.spatial.transform import Rotation

    try:
        M = check_transform(T)
    except InputError as exc:
        raise _err(typ, "T", str(exc)) from None
    q = Rotation.from_matrix(M[:3, :3]).as_quat()
    if q[3] < 0:
        q = -q
    return M[:3, 3].copy(), q


def matrix_to_transform(T: Any) -> Any:
    """``geometry_msgs/msg/Transform`` of a 4x4 rigid transform (quaternion with w >= 0)."""
    t, q = _matrix_parts(T, "geometry_msgs/Transform")
    return msg_class("geometry_msgs/msg/Transform")(
        translation=msg_class("geometry_msgs/msg/Vector3")(x=float(t[0]), y=float(t[1]),
                                                           z=float(t[2])),
        rotation=_quat_msg(q))


def transform_stamped(T: Any, stamp_ns: int, parent: str, child: str) -> Any:
    """``geometry_msgs/msg/TransformStamped`` of ``T = T_parent_child``."""
    if not isinstance(child, str):
        raise _err("geometry_msgs/TransformStamped", "child_frame_id",
                   f"{_show(child)} is not a string")
    return msg_class("geometry_msgs/msg/TransformStamped")(
        header=header(stamp_ns, parent), child_frame_id=child,
        transform=matrix_to_transform(T))


def tf_message(transforms: Iterable[Any]) -> Any:
    """``tf2_msgs/msg/TFMessage`` of TransformStamped messages."""
    try:
        items = list(transforms)
    except TypeError:
        raise _err("tf2_msgs/TFMessage", "transforms",
                   f"{_show(transforms)} is not a list of TransformStamped") from None
    for i, item in enumerate(items):
        if getattr(item, "__msgtype__", None) != "geometry_msgs/msg/TransformStamped":
            raise _err("tf2_msgs/TFMessage", f"transforms[{i}]",
                       f"expected a geometry_msgs/msg/TransformStamped, got "
                       f"{type(item).__name__}")
    return msg_class("tf2_msgs/msg/TFMessage")(transforms=items)


def _pose_msg(x: float, y: float, z: float, q: Sequence[float]) -> Any:
    point = msg_class("geometry_msgs/msg/Point")(x=float(x), y=float(y), z=float(z))
    return msg_class("geometry_msgs/msg/Pose")(position=point, orientation=_quat_msg(q))


# --- nav_msgs: OccupancyGrid, Path -------------------------------------------------------------

def _occupancy_table() -> np.ndarray:
    """nav2 Costmap2DPublisher's cost_translation_table: 0 -> 0, 1..252 -> 1 + 97*(c-1)/251
    (integer division, so 1..98), 253 -> 99, 254 -> 100, 255 -> -1."""
    cost = np.arange(256, dtype=np.int64)
    table = 1 + (97 * (cost - 1)) // 251
    table[0], table[253], table[254], table[255] = 0, 99, 100, -1
    out = table.astype(np.int8)
    out.setflags(write=False)
    return out


#: nav2 cost (uint8) -> OccupancyGrid value (int8), indexed by cost.
OCCUPANCY_TABLE: np.ndarray = _occupancy_table()


def costmap_to_occupancy_grid(costmap: Costmap2D, stamp_ns: int,
                              frame_id: str | None = None) -> Any:
    """``nav_msgs/msg/OccupancyGrid`` of a Costmap2D as nav2 publishes it: costs through
    :data:`OCCUPANCY_TABLE`, row-major from cell (0, 0) (row 0 = lowest y), origin at the map's
    corner with yaw 0. ``frame_id`` defaults to the costmap's own."""
    typ = "nav_msgs/OccupancyGrid"
    data = np.asarray(getattr(costmap, "data", None))
    if data.ndim != 2 or data.dtype != np.uint8:
        raise _err(typ, "data", f"costmap data must be a 2-D uint8 array, got shape "
                                f"{data.shape}, dtype {data.dtype}")
    resolution = _real(costmap, "resolution", typ, "info.resolution")
    if resolution <= 0:
        raise _err(typ, "info.resolution", f"{resolution} is not positive")
    origin_x = _real(costmap, "origin_x", typ, "origin.position.x")
    origin_y = _real(costmap, "origin_y", typ, "origin.position.y")
    if frame_id is None:
        frame_id = getattr(costmap, "frame_id", "map")
    info = msg_class("nav_msgs/msg/MapMetaData")(
        map_load_time=ns_to_stamp(0), resolution=_f32(resolution), width=data.shape[1],
        height=data.shape[0], origin=_pose_msg(origin_x, origin_y, 0.0, (0.0, 0.0, 0.0, 1.0)))
    return msg_class("nav_msgs/msg/OccupancyGrid")(
        header=header(stamp_ns, frame_id), info=info, data=OCCUPANCY_TABLE[data.reshape(-1)])


def _headings(xy: np.ndarray) -> np.ndarray:
    """Yaw of each waypoint toward the next; a zero-length step keeps the previous heading
    (the first non-zero step's at the start) and the last waypoint keeps the one before."""
    n = len(xy)
    yaw = np.zeros(n)
    if n < 2:
        return yaw
    step = np.diff(xy, axis=0)
    moving = np.any(step != 0, axis=1)
    seg = np.arctan2(step[:, 1], step[:, 0])
    current = float(seg[np.argmax(moving)]) if moving.any() else 0.0
    for i in range(n - 1):
        if moving[i]:
            current = float(seg[i])
        yaw[i] = current
    yaw[-1] = yaw[-2]
    return yaw


def path_to_msg(waypoints: Any, stamp_ns: int, frame_id: str) -> Any:
    """``nav_msgs/msg/Path`` of (N, 2) or (N, 3) waypoints; each pose faces the next one."""
    typ = "nav_msgs/Path"
    try:
        W = np.asarray(waypoints, dtype=np.float64)
    except (ValueError, TypeError):
        raise _err(typ, "poses", "waypoints are not a numeric array") from None
    if W.ndim != 2 or W.shape[1] not in (2, 3):
        raise _err(typ, "poses", f"waypoints must have shape (N, 2) or (N, 3), got {W.shape}")
    if not np.all(np.isfinite(W)):
        raise _err(typ, "poses", "waypoints must be finite")
    yaw = _headings(W[:, :2])
    z = W[:, 2] if W.shape[1] == 3 else np.zeros(len(W))
    PoseStamped = msg_class("geometry_msgs/msg/PoseStamped")
    poses = [PoseStamped(header=header(stamp_ns, frame_id),
                         pose=_pose_msg(W[i, 0], W[i, 1], z[i],
                                        (0.0, 0.0, math.sin(yaw[i] / 2), math.cos(yaw[i] / 2))))
             for i in range(len(W))]
    return msg_class("nav_msgs/msg/Path")(header=header(stamp_ns, frame_id), poses=poses)


# --- vision_msgs/Detection2DArray --------------------------------------------------------------

def _hypothesis(res: Any, typ: str, where: str) -> tuple[str, float]:
    """(label, score) of one result in the 4.x (hypothesis.class_id), flat class_id or
    ROS 1 / 2.x (id) layout."""
    if hasattr(res, "hypothesis"):
        res = res.hypothesis
        where += ".hypothesis"
    key = "class_id" if hasattr(res, "class_id") else "id"
    label = _attr(res, key, typ, f"{where}.{key}")
    if isinstance(label, (bool, np.bool_)) or not isinstance(label, (str, int, np.integer)):
        raise _err(typ, f"{where}.{key}", f"{_show(label)} is not a string or integer")
    return str(label), _real(res, "score", typ, f"{where}.score")


def detections_from_msg(msg: Any) -> list[Detection]:
    """One :class:`Detection` per detection of a ``vision_msgs/Detection2DArray`` (4.x, 3.x or
    ROS 1 layout) from its highest-scoring result; detections without results are skipped."""
    typ = "vision_msgs/Detection2DArray"
    out = []
    for i, det in enumerate(_seq(_attr(msg, "detections", typ), typ, "detections")):
        where = f"detections[{i}]"
        results = _seq(_attr(det, "results", typ, f"{where}.results"), typ, f"{where}.results")
        best: tuple[str, float] | None = None
        for k, res in enumerate(results):
            label, score = _hypothesis(res, typ, f"{where}.results[{k}]")
            if best is None or score > best[1]:
                best = (label, score)
        if best is None:
            continue
        bbox = _attr(det, "bbox", typ, f"{where}.bbox")
        center = _attr(bbox, "center", typ, f"{where}.bbox.center")
        c_where = f"{where}.bbox.center"
        if hasattr(center, "position"):
            center, c_where = center.position, c_where + ".position"
        cx = _real(center, "x", typ, f"{c_where}.x")
        cy = _real(center, "y", typ, f"{c_where}.y")
        size = []
        for key in ("size_x", "size_y"):
            value = _real(bbox, key, typ, f"{where}.bbox.{key}")
            if value <= 0:
                raise _err(typ, f"{where}.bbox.{key}", f"{value} is not positive")
            size.append(value)
        out.append(Detection(best[0], cx, cy, size[0], size[1], best[1]))
    return out


def detections_to_msg(detections: Iterable[Detection], stamp_ns: int, frame_id: str) -> Any:
    """``vision_msgs/msg/Detection2DArray`` (4.x) with one result per detection (class_id =
    label); masks are not representable and are dropped."""
    typ = "vision_msgs/Detection2DArray"
    C = msg_class
    identity = _pose_msg(0.0, 0.0, 0.0, (0.0, 0.0, 0.0, 1.0))
    items = []
    for i, det in enumerate(detections):
        where = f"detections[{i}]"
        label = _str(det, "label", typ, f"{where}.label")
        cx, cy, w, h, score = (_real(det, k, typ, f"{where}.{k}")
                               for k in ("cx", "cy", "w", "h", "score"))
        for key, value in (("w", w), ("h", h)):
            if value <= 0:
                raise _err(typ, f"{where}.{key}", f"{value} is not positive")
        result = C("vision_msgs/msg/ObjectHypothesisWithPose")(
            hypothesis=C("vision_msgs/msg/ObjectHypothesis")(class_id=label, score=score),
            pose=C("geometry_msgs/msg/PoseWithCovariance")(pose=identity,
                                                           covariance=np.zeros(36)))
        bbox = C("vision_msgs/msg/BoundingBox2D")(
            center=C("vision_msgs/msg/Pose2D")(position=C("vision_msgs/msg/Point2D")(x=cx, y=cy),
                                               theta=0.0),
            size_x=w, size_y=h)
        items.append(C("vision_msgs/msg/Detection2D")(header=header(stamp_ns, frame_id),
                                                      results=[result], bbox=bbox, id=""))
    return C("vision_msgs/msg/Detection2DArray")(header=header(stamp_ns, frame_id),
                                                 detections=items)
