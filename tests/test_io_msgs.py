"""travnav.io.msgs: every reader against an independent reference, writer round trips through
rosbags CDR, and fuzzing (each reader returns a well-shaped result or raises MessageError)."""

from __future__ import annotations

import array
import io
import math
import struct
import zlib
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation

from travnav.costmap.grid import Costmap2D
from travnav.errors import MessageError
from travnav.geometry import PinholeCamera
from travnav.io import msgs as m
from travnav.io.typestore import typestore
from travnav.perception.types import Detection

NS = SimpleNamespace

FUZZ = settings(max_examples=250, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
PROP = settings(max_examples=60, deadline=None)

ROS1 = get_typestore(Stores.ROS1_NOETIC)


def cdr(msg: Any) -> Any:
    """``msg`` serialised to CDR and back with the shared ROS 2 store (proves it is valid)."""
    store = typestore()
    return store.deserialize_cdr(store.serialize_cdr(msg, msg.__msgtype__), msg.__msgtype__)


def outcome(fn: Any, *args: Any) -> Any:
    """``fn(*args)``, or None when it raises MessageError; any other exception fails."""
    try:
        return fn(*args)
    except MessageError as exc:
        assert str(exc)
        return None


def ros1_header() -> Any:
    t = ROS1.types
    return t["std_msgs/msg/Header"](seq=0, stamp=t["builtin_interfaces/msg/Time"](
        sec=1, nanosec=2), frame_id="f")


# --- time --------------------------------------------------------------------------------------

@PROP
@given(st.integers(-(2**31) * 10**9, (2**31 - 1) * 10**9 + 10**9 - 1))
def test_stamp_round_trip(ns: int) -> None:
    stamp = m.ns_to_stamp(ns)
    assert 0 <= stamp.nanosec < 10**9
    assert m.stamp_to_ns(stamp) == ns
    assert m.stamp_to_ns(cdr(m.header(ns, "map")).stamp) == ns


def test_stamp_duck_types() -> None:
    assert m.stamp_to_ns(NS(sec=3, nanosec=5)) == 3_000_000_005
    assert m.stamp_to_ns(NS(secs=3, nsecs=5)) == 3_000_000_005
    assert m.stamp_to_ns(ros1_header().stamp) == 1_000_000_002
    assert m.stamp_to_ns(NS(sec=np.int32(-1), nanosec=np.uint32(1))) == -999_999_999


@pytest.mark.parametrize("stamp", [NS(sec=1, nanosec=10**9), NS(sec=1.5, nanosec=0),
                                   NS(sec="1", nanosec=0), NS(nanosec=3), None,
                                   NS(sec=1, nanosec=-1)])
def test_stamp_refuses(stamp: Any) -> None:
    with pytest.raises(MessageError, match="builtin_interfaces/Time"):
        m.stamp_to_ns(stamp)


@pytest.mark.parametrize("ns", [2**31 * 10**9, -(2**31) * 10**9 - 1, 1.5, "1", None])
def test_ns_to_stamp_refuses(ns: Any) -> None:
    with pytest.raises(MessageError, match="stamp_ns"):
        m.ns_to_stamp(ns)


def test_header_refuses_non_string_frame() -> None:
    with pytest.raises(MessageError, match="frame_id"):
        m.header(0, None)  # type: ignore[arg-type]


# --- LaserScan ---------------------------------------------------------------------------------

def reference_scan(ranges: list[float], angle_min: float, inc: float, rmin: float,
                   rmax: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-beam Python loop implementing the documented rules."""
    points, hits, angles = [], [], []
    for i, value in enumerate(ranges):
        r = float(value)
        a = float(angle_min) + i * float(inc) if len(ranges) > 1 else float(angle_min)
        if rmin <= r <= rmax:
            points.append((r * math.cos(a), r * math.sin(a), 0.0))
            hits.append(True)
        elif r == math.inf:
            points.append((rmax * math.cos(a), rmax * math.sin(a), 0.0))
            hits.append(False)
        else:
            points.append((math.nan, math.nan, math.nan))
            hits.append(False)
        angles.append(a)
    return np.array(points).reshape(-1, 3), np.array(hits, bool), np.array(angles)


def scan_msg(ranges: Any, angle_min: float = -1.0, inc: float = 0.01, rmin: float = 0.1,
             rmax: float = 10.0) -> NS:
    return NS(angle_min=angle_min, angle_max=0.0, angle_increment=inc, time_increment=0.0,
              scan_time=0.0, range_min=rmin, range_max=rmax, ranges=ranges, intensities=[])


@PROP
@given(st.data())
def test_laserscan_matches_per_beam_reference(data: st.DataObject) -> None:
    rmin = data.draw(st.floats(0, 5))
    rmax = data.draw(st.floats(rmin, 60))
    special = st.sampled_from([math.nan, math.inf, -math.inf, 0.0, rmin, rmax,
                               np.nextafter(rmin, -1), np.nextafter(rmax, 99), -1.0])
    ranges = data.draw(st.lists(st.one_of(st.floats(-1, 80), special), max_size=50))
    amin = data.draw(st.floats(-4, 4))
    inc = data.draw(st.floats(-0.1, 0.1).filter(lambda v: v != 0))
    scan = m.laserscan_to_points(scan_msg(ranges, amin, inc, rmin, rmax))
    points, hits, angles = reference_scan(ranges, amin, inc, rmin, rmax)
    np.testing.assert_array_equal(scan.angles, angles)
    np.testing.assert_array_equal(scan.hit, hits)
    np.testing.assert_allclose(scan.points, points, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(scan.ranges, np.asarray(ranges, dtype=np.float64))
    assert scan.points.dtype == np.float64 and scan.points.shape == (len(ranges), 3)


def test_laserscan_rules_by_example() -> None:
    scan = m.laserscan_to_points(scan_msg([1.0, math.inf, 12.0, math.nan, -math.inf, 0.05, 10.0,
                                           0.1], angle_min=0.0, inc=math.pi / 2))
    assert scan.hit.tolist() == [True, False, False, False, False, False, True, True]
    np.testing.assert_allclose(scan.points[0], [1, 0, 0])
    np.testing.assert_allclose(scan.points[1], [0, 10, 0], atol=1e-12)  # no return: at rmax
    assert np.isnan(scan.points[2:6]).all()  # beyond rmax (finite), NaN, -inf, too close
    assert scan.no_return.tolist() == [False, True, False, False, False, False, False, False]


def test_laserscan_zero_and_one_beam() -> None:
    empty = m.laserscan_to_points(scan_msg([], inc=0.0))
    assert empty.points.shape == (0, 3) and empty.hit.shape == (0,) and empty.angles.shape == (0,)
    one = m.laserscan_to_points(scan_msg([2.0], angle_min=0.5, inc=math.nan))
    np.testing.assert_allclose(one.points, [[2 * math.cos(0.5), 2 * math.sin(0.5), 0]])


@pytest.mark.parametrize(("fields", "field"), [
    ({"inc": 0.0}, "angle_increment"), ({"inc": math.nan}, "angle_increment"),
    ({"inc": math.inf}, "angle_increment"), ({"rmin": -0.1}, "range_min"),
    ({"rmin": math.nan}, "range_min"), ({"rmax": math.inf}, "range_max"),
    ({"rmin": 5.0, "rmax": 4.0}, "range_max"), ({"angle_min": math.nan}, "angle_min"),
    ({"angle_min": "0"}, "angle_min"), ({"inc": 1e308, "angle_min": 1e308}, "angle_increment")])
def test_laserscan_refuses(fields: dict, field: str) -> None:
    with pytest.raises(MessageError, match=f"sensor_msgs/LaserScan: field '{field}'"):
        m.laserscan_to_points(scan_msg([1.0, 2.0], **fields))


def test_laserscan_duck_types_rclpy_and_ros1() -> None:
    rclpy_like = scan_msg(array.array("f", [1.0, 2.0, float("inf")]))
    expected = m.laserscan_to_points(scan_msg(np.array([1, 2, np.inf], np.float32)))
    got = m.laserscan_to_points(rclpy_like)
    np.testing.assert_array_equal(got.points, expected.points)
    ros1 = ROS1.types["sensor_msgs/msg/LaserScan"](
        header=ros1_header(), angle_min=-1.0, angle_max=-0.98, angle_increment=0.01,
        time_increment=0.0, scan_time=0.0, range_min=0.1, range_max=10.0,
        ranges=np.array([1, 2, np.inf], np.float32), intensities=np.empty(0, np.float32))
    np.testing.assert_array_equal(m.laserscan_to_points(ros1).points, expected.points)


@PROP
@given(st.lists(st.floats(allow_nan=True, width=32), max_size=40), st.floats(-3, 3),
       st.floats(0.001, 0.1), st.floats(0, 1), st.floats(1, 30))
def test_laserscan_writer_round_trip(ranges: list[float], amin: float, inc: float, rmin: float,
                                     rmax: float) -> None:
    msg = m.laserscan(ranges, amin, inc, rmin, rmax, 7, "laser", scan_time=0.1)
    back = cdr(msg)
    assert back.header.frame_id == "laser" and m.stamp_to_ns(back.header.stamp) == 7
    np.testing.assert_array_equal(back.ranges, np.asarray(ranges, np.float32))
    f32 = [float(np.float32(v)) for v in (amin, inc, rmin, rmax)]
    assert [back.angle_min, back.angle_increment, back.range_min, back.range_max] == f32
    assert back.angle_max == pytest.approx(f32[0] + max(len(ranges) - 1, 0) * f32[1], abs=1e-5)
    a, b = m.laserscan_to_points(msg), m.laserscan_to_points(back)
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.hit, b.hit)
    points, hits, _ = reference_scan(list(np.asarray(ranges, np.float32)), *f32)
    np.testing.assert_allclose(b.points, points, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(b.hit, hits)


def test_laserscan_writer_refuses() -> None:
    with pytest.raises(MessageError, match="angle_increment"):
        m.laserscan([1, 2], 0.0, 1e-50, 0.1, 5, 0, "l")  # rounds to 0 in float32
    with pytest.raises(MessageError, match="range_max"):
        m.laserscan([1, 2], 0.0, 0.1, 3, 2, 0, "l")
    with pytest.raises(MessageError, match="ranges"):
        m.laserscan([[1, 2]], 0.0, 0.1, 0, 2, 0, "l")


# --- PointCloud2 -------------------------------------------------------------------------------

STRUCT_CODES = {1: "b", 2: "B", 3: "h", 4: "H", 5: "i", 6: "I", 7: "f", 8: "d"}
SIZES = {1: 1, 2: 1, 3: 2, 4: 2, 5: 4, 6: 4, 7: 4, 8: 8}


def pf(name: str, offset: int, datatype: int, count: int = 1) -> NS:
    return NS(name=name, offset=offset, datatype=datatype, count=count)


def cloud(fields: list[NS], data: bytes, width: int, height: int = 1, point_step: int = 0,
          row_step: int | None = None, big: bool = False, **kw: Any) -> NS:
    row_step = point_step * width if row_step is None else row_step
    return NS(header=None, height=height, width=width, fields=fields, is_bigendian=big,
              point_step=point_step, row_step=row_step, data=data, is_dense=False, **kw)


def reference_fields(msg: NS) -> dict[str, list[tuple]]:
    """struct.unpack_from per point and field: the layout rules written out longhand."""
    order = ">" if msg.is_bigendian else "<"
    data = bytes(msg.data)
    out = {}
    for f in msg.fields:
        values = []
        for row in range(msg.height):
            for col in range(msg.width):
                base = row * msg.row_step + col * msg.point_step + f.offset
                values.append(struct.unpack_from(order + STRUCT_CODES[f.datatype] * f.count,
                                                 data, base))
        out[f.name] = values
    return out


@pytest.mark.parametrize("big", [False, True])
def test_pointcloud2_hand_packed_odd_offsets(big: bool) -> None:
    # intensity u16 @0, x f32 @2, y f64 @6, z i16 @14, ring u8 @16, t i32 @17, 3 bytes padding;
    # rows padded by 5 bytes, 2 rows of 3 points.
    o = ">" if big else "<"
    fields = [pf("intensity", 0, 4), pf("x", 2, 7), pf("y", 6, 8), pf("z", 14, 3),
              pf("ring", 16, 2), pf("t", 17, 5)]
    point_step, width, height = 24, 3, 2
    row_step = point_step * width + 5
    data = bytearray(row_step * height)
    expected = []
    for row in range(height):
        for col in range(width):
            k = row * width + col
            values = (100 + k, 0.5 * k - 1, -2.25 * k, -7 + k, k, -100000 * k)
            struct.pack_into(o + "H", data, row * row_step + col * point_step, values[0])
            struct.pack_into(o + "f", data, row * row_step + col * point_step + 2, values[1])
            struct.pack_into(o + "d", data, row * row_step + col * point_step + 6, values[2])
            struct.pack_into(o + "h", data, row * row_step + col * point_step + 14, values[3])
            struct.pack_into(o + "B", data, row * row_step + col * point_step + 16, values[4])
            struct.pack_into(o + "i", data, row * row_step + col * point_step + 17, values[5])
            expected.append(values)
        data[row * row_step + point_step * width: (row + 1) * row_step] = b"\xff" * 5
    msg = cloud(fields, bytes(data), width, height, point_step, row_step, big)
    got = m.pointcloud2_fields(msg)
    exp = np.array(expected)
    assert list(got) == ["intensity", "x", "y", "z", "ring", "t"]
    for k, name in enumerate(got):
        assert got[name].dtype.isnative
        np.testing.assert_array_equal(got[name], exp[:, k])
    assert got["t"].dtype == np.int32 and got["y"].dtype == np.float64
    np.testing.assert_array_equal(m.pointcloud2_to_points(msg), exp[:, [1, 2, 3]])
    np.testing.assert_array_equal(m.pointcloud2_to_points(msg, ("ring", "t", "intensity")),
                                  exp[:, [4, 5, 0]])


@st.composite
def random_cloud(draw: st.DrawFn, xyz: bool = False) -> NS:
    """A valid cloud of random layout: 1-5 fields of any type and count at random (possibly
    overlapping) offsets, point and row padding, either byte order; ``xyz`` names the first
    three fields x, y, z with count 1."""
    n_fields = draw(st.integers(3 if xyz else 1, 5))
    specs = []
    for i in range(n_fields):
        datatype = draw(st.integers(1, 8))
        count = 1 if xyz and i < 3 else draw(st.integers(1, 3))
        specs.append(("xyz"[i] if xyz and i < 3 else f"f{i}", datatype, count))
    min_step = max(SIZES[d] * c for _, d, c in specs)
    point_step = draw(st.integers(min_step, min_step + 24))
    fields = [pf(name, draw(st.integers(0, point_step - SIZES[d] * c)), d, c)
              for name, d, c in specs]  # may overlap: legal and read independently
    width, height = draw(st.integers(0, 6)), draw(st.integers(0, 3))
    row_step = point_step * width + draw(st.integers(0, 9))
    data = draw(st.binary(min_size=row_step * height, max_size=row_step * height + 4))
    return cloud(fields, data, width, height, point_step, row_step, draw(st.booleans()))


@PROP
@given(random_cloud())
def test_pointcloud2_fields_match_struct_reference(msg: NS) -> None:
    got = m.pointcloud2_fields(msg)
    ref = reference_fields(msg)
    n = msg.width * msg.height
    for f in msg.fields:
        expected = np.array(ref[f.name], dtype=got[f.name].dtype).reshape(n, f.count)
        assert got[f.name].shape == ((n,) if f.count == 1 else (n, f.count))
        np.testing.assert_array_equal(got[f.name].reshape(n, f.count), expected)


def test_pointcloud2_nan_points_kept_and_duck_typed_data() -> None:
    pts = np.array([[1, 2, 3], [np.nan, np.nan, np.nan], [4, 5, 6]], np.float32)
    raw = pts.astype("<f4").tobytes()
    fields = [pf("x", 0, 7), pf("y", 4, 7), pf("z", 8, 7)]
    for data in (raw, bytearray(raw), memoryview(raw), array.array("B", raw), list(raw),
                 np.frombuffer(raw, np.uint8), np.frombuffer(raw, np.int8)):
        out = m.pointcloud2_to_points(cloud(fields, data, 3, point_step=12))
        np.testing.assert_array_equal(out, pts.astype(np.float64))


@PROP
@given(st.integers(0, 30), st.data())
def test_points_to_pointcloud2_round_trip(n: int, data: st.DataObject) -> None:
    finite = st.floats(allow_nan=False, allow_infinity=False, width=32)
    pts = np.array(data.draw(st.lists(st.tuples(finite, finite, finite), min_size=n,
                                      max_size=n)), np.float32).reshape(n, 3)
    if n and data.draw(st.booleans()):
        pts[0, 1] = np.nan
    extra = {"label": np.arange(n, dtype=np.uint8), "hit": np.arange(n) % 2 == 0,
             "intensity": np.linspace(0, 1, n), "ring": np.arange(n, dtype=np.int32) - 5,
             "t": np.arange(n, dtype=np.int64)}
    msg = m.points_to_pointcloud2(pts, 42, "lidar", extra)
    back = cdr(msg)
    assert back.is_dense == bool(np.all(np.isfinite(pts)))
    assert not back.is_bigendian and back.height == 1 and back.width == n
    assert [(f.name, f.datatype, f.count) for f in back.fields] == [
        ("x", 7, 1), ("y", 7, 1), ("z", 7, 1), ("label", 2, 1), ("hit", 2, 1),
        ("intensity", 7, 1), ("ring", 5, 1), ("t", 5, 1)]
    for f in back.fields:  # natural alignment
        assert f.offset % SIZES[f.datatype] == 0
    got = m.pointcloud2_fields(back)
    np.testing.assert_array_equal(got["x"], pts[:, 0])
    np.testing.assert_array_equal(got["y"], pts[:, 1])
    np.testing.assert_array_equal(got["z"], pts[:, 2])
    np.testing.assert_array_equal(got["label"], extra["label"])
    np.testing.assert_array_equal(got["hit"], extra["hit"].astype(np.uint8))
    np.testing.assert_array_equal(got["intensity"], extra["intensity"].astype(np.float32))
    np.testing.assert_array_equal(got["ring"], extra["ring"])
    np.testing.assert_array_equal(got["t"], extra["t"].astype(np.int32))
    np.testing.assert_array_equal(m.pointcloud2_to_points(back), pts.astype(np.float64))
    # the struct reference reads the writer's bytes the same way
    ref = reference_fields(NS(**{k: getattr(back, k) for k in (
        "fields", "height", "width", "row_step", "point_step", "is_bigendian", "data")}))
    np.testing.assert_array_equal(np.array(ref["x"], np.float32).reshape(-1), pts[:, 0])


@pytest.mark.parametrize(("kw", "match"), [
    ({"fields": [pf("x", 0, 7), pf("y", 4, 7)]}, "no field named 'z'"),
    ({"data": b"\0" * 23}, "'data': 23 bytes is shorter than row_step\\*height = 24"),
    ({"point_step": 11, "row_step": 24}, "'point_step': 11 is smaller than the end of field 'z'"),
    ({"row_step": 20}, "'row_step': 20 is smaller than width\\*point_step = 24"),
    ({"fields": [pf("x", 0, 7), pf("y", 4, 9), pf("z", 8, 7)]}, "fields\\[1\\].datatype"),
    ({"fields": [pf("x", 0, 7), pf("x", 4, 7), pf("z", 8, 7)]}, "'x' appears twice"),
    ({"fields": [pf("x", 0, 7), pf("y", 4, 7, 2), pf("z", 8, 7)]}, "count 2"),
    ({"fields": [pf("x", -1, 7), pf("y", 4, 7), pf("z", 8, 7)]}, "fields\\[0\\].offset"),
    ({"width": 2**32 - 1, "row_step": 2**32 - 1, "height": 2**32 - 1, "point_step": 12},
     "row_step"),
    ({"width": 2**32 - 1, "row_step": 12 * (2**32 - 1), "height": 2**32 - 1, "point_step": 12},
     "row_step"),
    ({"height": 2**32 - 1, "row_step": 2**32 - 1}, "'data'"),
    ({"data": "text"}, "'data'"), ({"width": 2.0}, "'width'"), ({"fields": None}, "'fields'")])
def test_pointcloud2_refuses(kw: dict, match: str) -> None:
    base = {"fields": [pf("x", 0, 7), pf("y", 4, 7), pf("z", 8, 7)], "data": b"\0" * 24,
            "width": 2, "point_step": 12}
    base.update(kw)
    with pytest.raises(MessageError, match="sensor_msgs/PointCloud2: .*" + match):
        m.pointcloud2_to_points(cloud(**base))


def test_pointcloud2_empty_and_count_zero() -> None:
    fields = [pf("x", 0, 7), pf("y", 4, 7), pf("z", 8, 7), pf("pad", 0, 0, count=0)]
    out = m.pointcloud2_to_points(cloud(fields, b"", 0, 1, 12))
    assert out.shape == (0, 3) and out.dtype == np.float64
    assert set(m.pointcloud2_fields(cloud(fields, b"", 0, 5, 12))) == {"x", "y", "z"}


def test_points_to_pointcloud2_refuses() -> None:
    with pytest.raises(MessageError, match="points"):
        m.points_to_pointcloud2(np.zeros((3, 2)), 0, "l")
    with pytest.raises(MessageError, match="'a'"):
        m.points_to_pointcloud2(np.zeros((3, 3)), 0, "l", {"a": np.zeros(4)})
    with pytest.raises(MessageError, match="clashes"):
        m.points_to_pointcloud2(np.zeros((3, 3)), 0, "l", {"x": np.zeros(3)})
    with pytest.raises(MessageError, match="int32 range"):
        m.points_to_pointcloud2(np.zeros((1, 3)), 0, "l", {"t": np.array([2**40])})
    with pytest.raises(MessageError, match="PointField"):
        m.points_to_pointcloud2(np.zeros((1, 3)), 0, "l", {"s": np.array(["a"])})


# --- Image -------------------------------------------------------------------------------------

def image_msg(encoding: str, pixels: np.ndarray, pad: int = 0, big: bool = False) -> NS:
    """An Image whose rows hold ``pixels`` (H, W, C) in ``pixels.dtype`` plus ``pad`` bytes."""
    height, width = pixels.shape[:2]
    dtype = pixels.dtype.newbyteorder(">" if big else "<")
    rows = pixels.astype(dtype).reshape(height, width * pixels.shape[2]).view(np.uint8)
    step = rows.shape[1] + pad
    data = np.full((height, step), 0xAB, np.uint8)
    data[:, : rows.shape[1]] = rows
    return NS(header=None, height=height, width=width, encoding=encoding, is_bigendian=int(big),
              step=step, data=data.reshape(-1))


RNG = np.random.default_rng(7)
RGB = RNG.integers(0, 256, (5, 7, 3), dtype=np.uint8)


@pytest.mark.parametrize("pad", [0, 3])
def test_colour_encodings_against_slicing(pad: int) -> None:
    alpha = RNG.integers(0, 256, (5, 7, 1), dtype=np.uint8)
    cases = {"rgb8": RGB, "bgr8": RGB[:, :, ::-1], "rgba8": np.concatenate([RGB, alpha], 2),
             "bgra8": np.concatenate([RGB[:, :, ::-1], alpha], 2)}
    for encoding, pixels in cases.items():
        out = m.image_to_rgb(image_msg(encoding, np.ascontiguousarray(pixels), pad))
        assert out.dtype == np.uint8 and out.flags.c_contiguous
        np.testing.assert_array_equal(out, RGB, err_msg=encoding)
    mono = RGB[:, :, :1]
    np.testing.assert_array_equal(m.image_to_rgb(image_msg("mono8", mono, pad)),
                                  np.repeat(mono, 3, axis=2))


@pytest.mark.parametrize(("pad", "big"), [(0, False), (5, False), (0, True), (3, True)])
def test_mono16_and_depth_with_padding_and_endianness(pad: int, big: bool) -> None:
    values = RNG.integers(0, 65536, (4, 6, 1), dtype=np.uint16)
    values[0, 0, 0] = 0
    out = m.image_to_rgb(image_msg("mono16", values, pad, big))
    np.testing.assert_array_equal(out, np.repeat((values >> 8).astype(np.uint8), 3, axis=2))
    depth = m.image_to_depth(image_msg("16UC1", values, pad, big))
    expected = values[:, :, 0].astype(np.float32) / np.float32(1000)
    expected[0, 0] = np.nan
    assert depth.dtype == np.float32 and depth.shape == (4, 6)
    np.testing.assert_array_equal(depth, expected)
    metres = RNG.uniform(0, 20, (4, 6, 1)).astype(np.float32)
    metres[1, 1, 0] = np.nan
    np.testing.assert_array_equal(m.image_to_depth(image_msg("32FC1", metres, pad, big)),
                                  metres[:, :, 0])


def test_image_errors_name_field_and_value() -> None:
    msg = NS(height=480, width=640, encoding="rgb8", is_bigendian=0, step=100,
             data=b"\0" * 48000)
    with pytest.raises(MessageError) as info:
        m.image_to_rgb(msg)
    assert str(info.value) == ("sensor_msgs/Image: field 'step': 100 is smaller than "
                               "width*3 = 1920")
    with pytest.raises(MessageError, match="use image_to_depth"):
        m.image_to_rgb(image_msg("16UC1", np.zeros((2, 2, 1), np.uint16)))
    with pytest.raises(MessageError, match="use image_to_rgb"):
        m.image_to_depth(image_msg("rgb8", RGB))
    with pytest.raises(MessageError, match=r"'yuv422' is not supported.*bgr8.*32FC1"):
        m.image_to_rgb(image_msg("yuv422", RGB))
    short = image_msg("rgb8", RGB, pad=2)
    short.data = short.data[:-1]
    with pytest.raises(MessageError, match=r"'data': 114 bytes is shorter than step\*height = 115"):
        m.image_to_rgb(short)
    huge = NS(height=2**32 - 1, width=2**32 - 1, encoding="rgb8", is_bigendian=0,
              step=2**32 - 1, data=b"\0" * 10)
    with pytest.raises(MessageError, match="step"):
        m.image_to_rgb(huge)
    huge.width = 1
    with pytest.raises(MessageError, match="data"):
        m.image_to_rgb(huge)


def test_image_empty_and_duck_typed() -> None:
    assert m.image_to_rgb(NS(height=0, width=3, encoding="rgb8", is_bigendian=0, step=9,
                             data=b"")).shape == (0, 3, 3)
    raw = RGB.tobytes()
    for data in (raw, array.array("B", raw), list(raw)):
        msg = NS(height=5, width=7, encoding="RGB8", is_bigendian=False, step=21, data=data)
        np.testing.assert_array_equal(m.image_to_rgb(msg), RGB)
    ros1 = ROS1.types["sensor_msgs/msg/Image"](header=ros1_header(), height=5, width=7,
                                               encoding="rgb8", is_bigendian=0, step=21,
                                               data=np.frombuffer(raw, np.uint8))
    np.testing.assert_array_equal(m.image_to_rgb(ros1), RGB)


def test_rgb_to_image_round_trip() -> None:
    msg = cdr(m.rgb_to_image(RGB, 5, "cam"))
    assert (msg.encoding, msg.step, msg.height, msg.width) == ("rgb8", 21, 5, 7)
    np.testing.assert_array_equal(m.image_to_rgb(msg), RGB)
    with pytest.raises(MessageError, match="uint8"):
        m.rgb_to_image(RGB.astype(float), 0, "cam")


# --- CompressedImage ---------------------------------------------------------------------------

def encode(array_: np.ndarray, fmt: str, **kw: Any) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(array_).save(buf, format=fmt, **kw)
    return buf.getvalue()


PNG = encode(RGB, "PNG")
JPEG = encode(RGB, "JPEG", quality=95)


@pytest.mark.parametrize("fmt", ["png", "bgr8; png compressed bgr8", "PNG", ""])
def test_compressed_png_exact(fmt: str) -> None:
    out = m.compressed_image_to_rgb(NS(format=fmt, data=np.frombuffer(PNG, np.uint8)))
    np.testing.assert_array_equal(out, RGB)


@pytest.mark.parametrize("fmt", ["jpeg", "rgb8; jpeg compressed bgr8", "jpg"])
def test_compressed_jpeg_matches_pil(fmt: str) -> None:
    out = m.compressed_image_to_rgb(NS(format=fmt, data=JPEG))
    np.testing.assert_array_equal(out, np.asarray(Image.open(io.BytesIO(JPEG)).convert("RGB")))
    assert out.shape == RGB.shape and out.dtype == np.uint8


def test_compressed_grey_alpha_and_16bit() -> None:
    grey = RGB[:, :, 0]
    np.testing.assert_array_equal(
        m.compressed_image_to_rgb(NS(format="png", data=encode(grey, "PNG"))),
        np.repeat(grey[:, :, None], 3, axis=2))
    rgba = np.concatenate([RGB, RGB[:, :, :1]], axis=2)
    np.testing.assert_array_equal(
        m.compressed_image_to_rgb(NS(format="png", data=encode(rgba, "PNG"))), RGB)
    deep = RNG.integers(0, 65536, (3, 4), dtype=np.uint16)
    buf = io.BytesIO()
    Image.fromarray(deep).save(buf, format="PNG")
    np.testing.assert_array_equal(
        m.compressed_image_to_rgb(NS(format="mono16; png compressed mono16",
                                     data=buf.getvalue())),
        np.repeat((deep >> 8).astype(np.uint8)[:, :, None], 3, axis=2))


def test_compressed_refuses_huge_declared_size_before_decoding() -> None:
    big = encode(np.zeros((1, 9000), np.uint8), "PNG")
    # patch the IHDR height to 9000 rows (81 Mpx declared, 1 row present) and its CRC
    ihdr = big[12:20] + struct.pack(">I", 9000) + big[24:29]
    big = big[:12] + ihdr + struct.pack(">I", zlib.crc32(ihdr)) + big[33:]
    with pytest.raises(MessageError, match="refused before decoding"):
        m.compressed_image_to_rgb(NS(format="png", data=big))


@pytest.mark.parametrize(("fmt", "data", "match"), [
    ("jpeg", b"not an image", "'data'"), ("png", PNG[: len(PNG) // 2], "'data'"),
    ("jpeg", JPEG[: len(JPEG) // 3], "'data'"), ("jpeg", PNG, "'data'"),
    ("16UC1; compressedDepth png", PNG, "compressedDepth"), ("tiff", PNG, "not supported"),
    ("png", None, "'data'"), (None, PNG, "'format'")])
def test_compressed_refuses(fmt: Any, data: Any, match: str) -> None:
    with pytest.raises(MessageError, match="sensor_msgs/CompressedImage: .*" + match):
        m.compressed_image_to_rgb(NS(format=fmt, data=data))


# --- CameraInfo --------------------------------------------------------------------------------

CAMERAS = [
    PinholeCamera(500.0, 510.0, 320.5, 240.25, width=640, height=480),
    PinholeCamera(500.0, 510.0, 320.5, 240.25, width=640, height=480, skew=0.5,
                  distortion_model="plumb_bob", D=(-0.2, 0.05, 1e-3, -2e-4, 0.01)),
    PinholeCamera(400.0, 400.0, 300.0, 200.0, width=600, height=400,
                  distortion_model="rational_polynomial",
                  D=(0.1, -0.02, 0.0, 0.0, 0.001, 0.2, 0.01, 0.0)),
    PinholeCamera(300.0, 300.0, 320.0, 240.0, width=640, height=480,
                  distortion_model="equidistant", D=(0.02, -0.006, 0.001, -0.0002)),
]


@pytest.mark.parametrize("camera", CAMERAS, ids=lambda c: c.distortion_model)
def test_camera_info_round_trip(camera: PinholeCamera) -> None:
    msg = cdr(m.camera_to_camera_info(camera, 9, "cam_optical"))
    assert msg.distortion_model in ("plumb_bob", "rational_polynomial", "equidistant")
    np.testing.assert_array_equal(np.asarray(msg.p).reshape(3, 4)[:, :3], camera.K)
    np.testing.assert_array_equal(np.asarray(msg.r).reshape(3, 3), np.eye(3))
    assert m.camera_info_to_camera(msg) == camera


def test_camera_info_ros1_and_errors() -> None:
    camera = CAMERAS[1]
    t = ROS1.types
    ros1 = t["sensor_msgs/msg/CameraInfo"](
        header=ros1_header(), height=480, width=640, distortion_model="plumb_bob",
        D=np.array(camera.D), K=camera.K.reshape(-1), R=np.eye(3).reshape(-1),
        P=np.hstack([camera.K, np.zeros((3, 1))]).reshape(-1), binning_x=0, binning_y=0,
        roi=t["sensor_msgs/msg/RegionOfInterest"](x_offset=0, y_offset=0, height=0, width=0,
                                                  do_rectify=False))
    assert m.camera_info_to_camera(ros1) == camera
    bad = m.camera_to_camera_info(camera, 0, "c")
    bad.k = np.zeros(3)
    with pytest.raises(MessageError, match=r"sensor_msgs/CameraInfo: .*'k'"):
        m.camera_info_to_camera(bad)
    binned = m.camera_to_camera_info(camera, 0, "c")
    binned.binning_x = 2
    with pytest.raises(MessageError, match="binning_x"):
        m.camera_info_to_camera(binned)
    with pytest.raises(MessageError):
        m.camera_to_camera_info("camera", 0, "c")  # type: ignore[arg-type]


# --- Transform / Pose --------------------------------------------------------------------------

@PROP
@given(st.integers(0, 2**32 - 1), st.lists(st.floats(-100, 100), min_size=3, max_size=3))
def test_transform_round_trip(seed: int, xyz: list[float]) -> None:
    T = np.eye(4)
    T[:3, :3] = Rotation.random(random_state=seed).as_matrix()
    T[:3, 3] = xyz
    msg = m.transform_stamped(T, 11, "map", "base_link")
    back = cdr(m.tf_message([msg])).transforms[0]
    assert (back.header.frame_id, back.child_frame_id) == ("map", "base_link")
    assert back.transform.rotation.w >= 0
    np.testing.assert_allclose(m.transform_to_matrix(back.transform), T, atol=1e-12)
    pose = NS(position=back.transform.translation, orientation=back.transform.rotation)
    np.testing.assert_allclose(m.pose_to_matrix(pose), T, atol=1e-12)


def quat_transform(q: tuple[float, float, float, float]) -> NS:
    return NS(translation=NS(x=1.0, y=2.0, z=3.0), rotation=NS(x=q[0], y=q[1], z=q[2], w=q[3]))


def test_quaternion_tolerance() -> None:
    T = m.transform_to_matrix(quat_transform((0.0, 0.0, 0.0, 1.0009)))
    np.testing.assert_allclose(T[:3, :3], np.eye(3), atol=1e-15)
    np.testing.assert_array_equal(T[:3, 3], [1, 2, 3])
    for q, match in [((0, 0, 0, 1.01), "not a unit quaternion"), ((0, 0, 0, 0), "zero"),
                     ((math.nan, 0, 0, 1), "non-finite"), ((0, 0, 0, math.inf), "non-finite")]:
        with pytest.raises(MessageError, match="geometry_msgs/Transform: field 'rotation'.*"
                           + match):
            m.transform_to_matrix(quat_transform(q))
    with pytest.raises(MessageError, match=r"'translation\.y'"):
        m.transform_to_matrix(NS(translation=NS(x=0, y=math.nan, z=0),
                                 rotation=NS(x=0, y=0, z=0, w=1)))
    with pytest.raises(MessageError, match="'position'"):
        m.pose_to_matrix(NS(orientation=NS(x=0, y=0, z=0, w=1)))


def test_transform_writers_refuse() -> None:
    with pytest.raises(MessageError, match="'T'"):
        m.matrix_to_transform(np.ones((4, 4)))
    with pytest.raises(MessageError, match="transforms\\[0\\]"):
        m.tf_message([m.matrix_to_transform(np.eye(4))])


# --- OccupancyGrid -----------------------------------------------------------------------------

def test_occupancy_table_endpoints_and_formula() -> None:
    table = m.OCCUPANCY_TABLE
    assert table.dtype == np.int8 and table.shape == (256,)
    assert [int(table[c]) for c in (0, 1, 252, 253, 254, 255)] == [0, 1, 98, 99, 100, -1]
    for c in range(1, 253):  # nav2: static_cast<char>(1 + (97 * (i - 1)) / 251)
        assert table[c] == 1 + (97 * (c - 1)) // 251
    assert np.all(np.diff(table[:255].astype(int)) >= 0)  # monotone up to LETHAL
    assert set(table[1:253].tolist()) == set(range(1, 99))


def test_costmap_to_occupancy_grid() -> None:
    data = np.arange(12 * 5, dtype=np.uint8).reshape(5, 12) * 4 + 3
    data[0, 0], data[4, 11], data[2, 3], data[1, 7] = 0, 255, 254, 253
    costmap = Costmap2D(data, 0.05, origin_x=-1.25, origin_y=2.5, frame_id="odom")
    msg = cdr(m.costmap_to_occupancy_grid(costmap, 123))
    assert msg.header.frame_id == "odom" and m.stamp_to_ns(msg.header.stamp) == 123
    assert (msg.info.width, msg.info.height) == (12, 5)
    assert msg.info.resolution == pytest.approx(0.05, rel=1e-7)
    origin = msg.info.origin
    assert (origin.position.x, origin.position.y, origin.position.z) == (-1.25, 2.5, 0.0)
    assert (origin.orientation.x, origin.orientation.z, origin.orientation.w) == (0, 0, 1)
    assert msg.data.dtype == np.int8 and msg.data.shape == (60,)
    for my in range(5):
        for mx in range(12):
            assert msg.data[my * 12 + mx] == m.OCCUPANCY_TABLE[data[my, mx]]
    assert (msg.data[0], msg.data[59], msg.data[2 * 12 + 3], msg.data[12 + 7]) == (0, -1, 100, 99)
    assert m.costmap_to_occupancy_grid(costmap, 0, "map").header.frame_id == "map"
    with pytest.raises(MessageError, match="uint8"):
        m.costmap_to_occupancy_grid(NS(data=np.zeros((2, 2)), resolution=1.0, origin_x=0,
                                       origin_y=0), 0, "map")  # type: ignore[arg-type]


# --- Path --------------------------------------------------------------------------------------

def yaw_of(pose: Any) -> float:
    q = pose.pose.orientation
    assert q.x == 0 and q.y == 0
    return 2 * math.atan2(q.z, q.w)


def test_path_headings() -> None:
    waypoints = np.array([[0, 0], [0, 0], [1, 0], [1, 1], [1, 1], [0, 1]], float)
    msg = cdr(m.path_to_msg(waypoints, 3, "map"))
    assert len(msg.poses) == 6 and msg.header.frame_id == "map"
    yaws = [yaw_of(p) for p in msg.poses]
    np.testing.assert_allclose(yaws, [0, 0, math.pi / 2, math.pi / 2, math.pi, math.pi],
                               atol=1e-12)
    np.testing.assert_array_equal([[p.pose.position.x, p.pose.position.y] for p in msg.poses],
                                  waypoints)
    assert all(m.stamp_to_ns(p.header.stamp) == 3 for p in msg.poses)
    three = m.path_to_msg(np.array([[0, 0, 1.5], [-1, 0, 2.0]]), 0, "map")
    assert [p.pose.position.z for p in three.poses] == [1.5, 2.0]
    np.testing.assert_allclose([abs(yaw_of(p)) for p in three.poses], [math.pi, math.pi])
    assert yaw_of(m.path_to_msg(np.array([[2, 3]]), 0, "map").poses[0]) == 0
    assert m.path_to_msg(np.zeros((0, 2)), 0, "map").poses == []
    np.testing.assert_allclose(m.pose_to_matrix(msg.poses[2].pose)[:2, 3], [1, 0])
    for bad in (np.zeros((3, 4)), np.array([[0, 0], [np.nan, 1]]), "path"):
        with pytest.raises(MessageError, match="nav_msgs/Path"):
            m.path_to_msg(bad, 0, "map")


# --- Detection2DArray --------------------------------------------------------------------------

DETECTIONS = [Detection("door", 320.5, 200.25, 80.0, 160.0, 0.9),
              Detection("grass", 10.0, 400.0, 20.0, 30.5, 0.55,
                        mask=np.ones((480, 640), bool))]


def test_detections_round_trip() -> None:
    msg = cdr(m.detections_to_msg(DETECTIONS, 4, "cam"))
    assert len(msg.detections) == 2 and msg.detections[0].header.frame_id == "cam"
    got = m.detections_from_msg(msg)
    assert [(d.label, d.cx, d.cy, d.w, d.h, d.score, d.mask) for d in got] == [
        (d.label, d.cx, d.cy, d.w, d.h, d.score, None) for d in DETECTIONS]


def hyp4(label: str, score: float) -> NS:
    return NS(hypothesis=NS(class_id=label, score=score), pose=None)


def test_detections_pick_best_and_old_layouts() -> None:
    box4 = NS(center=NS(position=NS(x=5.0, y=6.0), theta=0.0), size_x=2.0, size_y=3.0)
    box3 = NS(center=NS(x=5.0, y=6.0, theta=0.0), size_x=2.0, size_y=3.0)
    msg = NS(detections=[
        NS(results=[hyp4("a", 0.2), hyp4("b", 0.7), hyp4("c", 0.7)], bbox=box4),
        NS(results=[], bbox=box4),  # skipped
        NS(results=[NS(id="chair", score=0.4), NS(id=7, score=0.1)], bbox=box3),
        NS(results=[NS(class_id="bush", score=0.3)], bbox=box3)])
    got = m.detections_from_msg(msg)
    assert [(d.label, d.score) for d in got] == [("b", 0.7), ("chair", 0.4), ("bush", 0.3)]
    assert all((d.cx, d.cy, d.w, d.h) == (5, 6, 2, 3) for d in got)


@pytest.mark.parametrize(("change", "match"), [
    ({"size_x": 0.0}, r"'detections\[0\]\.bbox\.size_x': 0\.0 is not positive"),
    ({"size_y": math.nan}, r"'detections\[0\]\.bbox\.size_y': nan is not finite"),
    ({"size_x": -1.0}, r"'detections\[0\]\.bbox\.size_x': -1\.0 is not positive")])
def test_detections_refuse_bad_size(change: dict, match: str) -> None:
    box = {"center": NS(position=NS(x=5.0, y=6.0), theta=0.0), "size_x": 2.0, "size_y": 3.0}
    box.update(change)
    with pytest.raises(MessageError, match="vision_msgs/Detection2DArray: field " + match):
        m.detections_from_msg(NS(detections=[NS(results=[hyp4("a", 1)], bbox=NS(**box))]))


def test_detections_to_msg_refuses() -> None:
    with pytest.raises(MessageError, match=r"'detections\[0\]\.w'"):
        m.detections_to_msg([Detection("a", 1, 1, 0, 1)], 0, "cam")


# --- fuzzing: a well-shaped result or MessageError, nothing else --------------------------------
#
# Each fuzz test starts from a valid message and replaces a random subset of its fields with
# junk (wrong types, NaN, huge or negative sizes, truncated or random bytes), so both the
# success path and every refusal are exercised.

JUNK = st.one_of(st.none(), st.text(max_size=3), st.binary(max_size=4),
                 st.floats(allow_nan=True, allow_infinity=True), st.booleans(),
                 st.integers(-(2**70), 2**70), st.lists(st.integers(-2, 300), max_size=3))
SIZE = st.one_of(st.integers(0, 8), st.integers(-3, 2**33), st.sampled_from([2**32 - 1, 2**31]),
                 JUNK)
FLOAT = st.one_of(st.floats(-10, 10), st.floats(allow_nan=True, allow_infinity=True), JUNK)
BYTES = st.one_of(st.binary(max_size=300), st.lists(st.integers(-1, 256), max_size=50), JUNK)


def mutate(draw: st.DrawFn, base: dict[str, Any], junk: dict[str, Any]) -> SimpleNamespace:
    """``base`` with each field named in ``junk`` replaced by a draw with probability
    1/len(junk) (so about a third of the messages stay valid)."""
    fields = dict(base)
    for key, strategy in junk.items():
        if draw(st.integers(0, len(junk) - 1)) == 0:
            fields[key] = draw(strategy)
    return NS(**fields)


def truncated(data: Any) -> Any:
    return st.integers(0, max(len(data) - 1, 0)).map(lambda k: data[:k])


@st.composite
def fuzz_image(draw: st.DrawFn) -> SimpleNamespace:
    encoding = draw(st.sampled_from([*m.COLOUR_ENCODINGS, *m.DEPTH_ENCODINGS]))
    code, channels = {**m.COLOUR_ENCODINGS, **m.DEPTH_ENCODINGS}[encoding]
    height, width = draw(st.integers(0, 5)), draw(st.integers(0, 5))
    size = height * width * channels * np.dtype(code).itemsize
    pixels = np.frombuffer(draw(st.binary(min_size=size, max_size=size)), code)
    base = vars(image_msg(encoding, pixels.reshape(height, width, channels),
                          draw(st.integers(0, 4)), draw(st.booleans())))
    encodings = st.one_of(st.sampled_from([*m.COLOUR_ENCODINGS, *m.DEPTH_ENCODINGS, "yuv422",
                                           "8UC3", "", "MONO8"]), JUNK)
    return mutate(draw, base, {"encoding": encodings, "height": SIZE, "width": SIZE,
                               "step": st.one_of(st.integers(0, 40), SIZE), "is_bigendian": SIZE,
                               "data": st.one_of(BYTES, truncated(base["data"]))})


@FUZZ
@given(fuzz_image())
def test_fuzz_image(msg: SimpleNamespace) -> None:
    rgb = outcome(m.image_to_rgb, msg)
    if rgb is not None:
        assert rgb.shape == (msg.height, msg.width, 3) and rgb.dtype == np.uint8
    depth = outcome(m.image_to_depth, msg)
    if depth is not None:
        assert depth.shape == (msg.height, msg.width) and depth.dtype == np.float32
    assert rgb is None or depth is None


@FUZZ
@given(st.sampled_from(["rgb8", "bgra8", "mono16", "16UC1", "32FC1"]), st.integers(1, 6),
       st.integers(1, 6), st.integers(0, 4), st.booleans(), st.data())
def test_fuzz_truncated_image_always_refused(encoding: str, height: int, width: int, pad: int,
                                             big: bool, data: st.DataObject) -> None:
    code, channels = {**m.COLOUR_ENCODINGS, **m.DEPTH_ENCODINGS}[encoding]
    msg = image_msg(encoding, np.zeros((height, width, channels), np.dtype(code)), pad, big)
    msg.data = data.draw(truncated(msg.data))
    reader = m.image_to_depth if encoding in m.DEPTH_ENCODINGS else m.image_to_rgb
    with pytest.raises(MessageError, match="'data'"):
        reader(msg)


JUNK_FIELD = st.builds(NS, name=st.one_of(st.sampled_from(["x", "y", "z", "i"]), JUNK),
                       offset=st.one_of(st.integers(0, 20), SIZE),
                       datatype=st.one_of(st.integers(0, 9), SIZE),
                       count=st.one_of(st.integers(0, 2), SIZE))


@st.composite
def fuzz_cloud(draw: st.DrawFn) -> SimpleNamespace:
    base = vars(draw(random_cloud(xyz=True)))
    fields = list(base["fields"])
    if fields and draw(st.booleans()):
        k = draw(st.integers(0, len(fields) - 1))
        fields[k] = draw(st.one_of(JUNK_FIELD, JUNK))
    return mutate(draw, {**base, "fields": fields}, {
        "fields": st.one_of(st.lists(JUNK_FIELD, max_size=4), JUNK), "height": SIZE,
        "width": SIZE, "point_step": st.one_of(st.integers(0, 30), SIZE),
        "row_step": st.one_of(st.integers(0, 100), SIZE), "is_bigendian": SIZE,
        "data": st.one_of(BYTES, truncated(base["data"]))})


@FUZZ
@given(fuzz_cloud())
def test_fuzz_pointcloud2(msg: SimpleNamespace) -> None:
    points = outcome(m.pointcloud2_to_points, msg)
    if points is not None:
        assert points.shape == (msg.height * msg.width, 3) and points.dtype == np.float64
    out = outcome(m.pointcloud2_fields, msg)
    if out is not None:
        assert all(len(v) == msg.height * msg.width for v in out.values())


@FUZZ
@given(st.integers(1, 20), st.data())
def test_fuzz_truncated_pointcloud2_always_refused(n: int, data: st.DataObject) -> None:
    msg = m.points_to_pointcloud2(np.zeros((n, 3)), 0, "l", {"i": np.zeros(n, np.uint8)})
    msg.data = data.draw(truncated(msg.data))
    with pytest.raises(MessageError, match="'data'"):
        m.pointcloud2_to_points(msg)


@st.composite
def fuzz_scan(draw: st.DrawFn) -> SimpleNamespace:
    rmin = draw(st.floats(0, 2))
    ranges = draw(st.one_of(st.lists(st.floats(width=32), max_size=20),
                            st.lists(st.floats(width=32), max_size=20).map(
                                lambda v: np.array(v, np.float32))))
    base = vars(scan_msg(ranges, draw(st.floats(-4, 4)), draw(st.floats(0.001, 0.1)), rmin,
                         draw(st.floats(rmin, 30))))
    return mutate(draw, base, {"ranges": st.one_of(st.lists(FLOAT, max_size=5), JUNK),
                               "angle_min": FLOAT, "angle_increment": FLOAT,
                               "range_min": FLOAT, "range_max": FLOAT})


@FUZZ
@given(fuzz_scan())
def test_fuzz_laserscan(msg: SimpleNamespace) -> None:
    scan = outcome(m.laserscan_to_points, msg)
    if scan is not None:
        n = len(msg.ranges)
        assert scan.points.shape == (n, 3) and scan.hit.shape == (n,)
        assert scan.angles.shape == (n,) and scan.ranges.shape == (n,)
        assert np.all(np.isfinite(scan.points[scan.hit]))


def flip(data: bytes) -> Any:
    return st.tuples(st.integers(0, len(data) - 1), st.integers(0, 255)).map(
        lambda kv: data[: kv[0]] + bytes([kv[1]]) + data[kv[0] + 1:])


@st.composite
def fuzz_compressed(draw: st.DrawFn) -> SimpleNamespace:
    fmt, data = draw(st.sampled_from([("png", PNG), ("rgb8; jpeg compressed bgr8", JPEG),
                                      ("jpeg", JPEG), ("", PNG)]))
    formats = st.one_of(st.sampled_from(["png", "jpeg", "tiff", "16UC1; compressedDepth png"]),
                        JUNK)
    return mutate(draw, {"format": fmt, "data": data},
                  {"format": formats, "data": st.one_of(BYTES, truncated(data), flip(data))})


@FUZZ
@given(fuzz_compressed())
def test_fuzz_compressed(msg: SimpleNamespace) -> None:
    out = outcome(m.compressed_image_to_rgb, msg)
    if out is not None:
        assert out.ndim == 3 and out.shape[2] == 3 and out.dtype == np.uint8


@st.composite
def fuzz_camera_info(draw: st.DrawFn) -> SimpleNamespace:
    camera = draw(st.sampled_from(CAMERAS))
    msg = m.camera_to_camera_info(camera, 0, "cam")
    base = {k: getattr(msg, k) for k in ("width", "height", "distortion_model", "d", "k", "r",
                                         "p", "binning_x", "binning_y", "roi")}
    numbers = st.one_of(st.lists(FLOAT, max_size=12), JUNK)
    roi = st.builds(NS, x_offset=SIZE, y_offset=SIZE, width=SIZE, height=SIZE,
                    do_rectify=st.booleans())
    return mutate(draw, base, {
        "width": SIZE, "height": SIZE, "k": numbers, "d": numbers, "r": numbers, "p": numbers,
        "distortion_model": st.one_of(st.sampled_from(["plumb_bob", "none", "fisheye", ""]),
                                      JUNK),
        "binning_x": SIZE, "binning_y": SIZE, "roi": st.one_of(roi, JUNK)})


@FUZZ
@given(fuzz_camera_info())
def test_fuzz_camera_info(msg: SimpleNamespace) -> None:
    camera = outcome(m.camera_info_to_camera, msg)
    assert camera is None or isinstance(camera, PinholeCamera)


@FUZZ
@given(st.integers(0, 2**32 - 1), st.floats(0.9985, 1.0015), st.data())
def test_fuzz_transform_and_pose(seed: int, scale: float, data: st.DataObject) -> None:
    q = Rotation.random(random_state=seed).as_quat() * scale
    base = dict(zip("xyz", data.draw(st.lists(st.floats(-50, 50), min_size=3, max_size=3)),
                    strict=True))
    t = mutate(data.draw, base, {k: FLOAT for k in "xyz"})
    r = mutate(data.draw, dict(zip("xyzw", q.tolist(), strict=True)), {k: FLOAT for k in "xyzw"})
    for T in (outcome(m.pose_to_matrix, NS(position=t, orientation=r)),
              outcome(m.transform_to_matrix, NS(translation=t, rotation=r))):
        if T is not None:
            assert T.shape == (4, 4) and np.all(np.isfinite(T))
            np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-9)


def _valid_hypothesis(label: Any, score: Any) -> st.SearchStrategy:
    return st.sampled_from([NS(hypothesis=NS(class_id=label, score=score)),
                            NS(class_id=label, score=score), NS(id=label, score=score)])


VALID_HYPOTHESIS = st.tuples(st.text(max_size=4), st.floats(0, 1)).flatmap(
    lambda a: _valid_hypothesis(*a))
HYPOTHESIS = st.one_of(VALID_HYPOTHESIS, VALID_HYPOTHESIS, VALID_HYPOTHESIS,
                       st.tuples(st.one_of(st.text(max_size=2), JUNK), FLOAT).flatmap(
                           lambda a: _valid_hypothesis(*a)), JUNK)
GOOD = st.floats(0.5, 100)
GOOD_BOX = st.one_of(
    st.builds(lambda x, y, w, h: NS(center=NS(position=NS(x=x, y=y)), size_x=w, size_y=h),
              GOOD, GOOD, GOOD, GOOD),
    st.builds(lambda x, y, w, h: NS(center=NS(x=x, y=y), size_x=w, size_y=h),
              GOOD, GOOD, GOOD, GOOD))
BOX = st.one_of(GOOD_BOX, GOOD_BOX, GOOD_BOX,
                st.builds(lambda x, y, w, h: NS(center=NS(x=x, y=y), size_x=w, size_y=h),
                          FLOAT, FLOAT, FLOAT, FLOAT), JUNK)
DETECTION = st.builds(lambda r, b: NS(results=r, bbox=b),
                      st.one_of(st.lists(HYPOTHESIS, max_size=3),
                                st.lists(HYPOTHESIS, max_size=3), JUNK), BOX)


@FUZZ
@given(st.one_of(st.lists(DETECTION, max_size=3), st.lists(DETECTION, max_size=2), JUNK))
def test_fuzz_detections(detections: Any) -> None:
    out = outcome(m.detections_from_msg, NS(detections=detections))
    if out is not None:
        assert all(isinstance(d, Detection) and d.w > 0 and d.h > 0 for d in out)


@FUZZ
@given(st.one_of(st.builds(NS, sec=st.one_of(st.integers(-(2**31), 2**32 - 1), SIZE),
                           nanosec=st.one_of(st.integers(0, 10**9 - 1), SIZE)),
                 st.builds(NS, secs=SIZE, nsecs=SIZE), JUNK))
def test_fuzz_stamp(stamp: Any) -> None:
    ns = outcome(m.stamp_to_ns, stamp)
    assert ns is None or isinstance(ns, int)
