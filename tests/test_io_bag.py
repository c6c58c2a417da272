"""Recorded robot logs -> frames -> replay: :mod:`travnav.io.bag` and :mod:`travnav.io.replay`.

Every test builds a small synthetic robot log the way a robot publishes it (the frame tree and
topics of :mod:`travnav.sim.sensors`): ``map -> odom`` static, ``odom -> base_link`` on /tf,
``base_link -> laser`` and ``base_link -> camera_link -> camera_color_optical_frame`` on
/tf_static; a 720-beam /scan seeing a wall 2 m ahead and a curtain 1 m ahead, a 64x48 rgb8
image 10 ms after each scan with its camera_info and a recorded 'curtain' Detection2DArray,
an /instruction "go through the curtain" and a /goal_pose between the curtain and the wall.
The log is written with :mod:`bagkit` in each format travnav reads, then read back, damaged
and replayed.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import math
import shutil
import signal
import sqlite3
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image
from rosbags.highlevel import AnyReader

import bagkit
from travnav.costmap import Costmap2D, load_map, save_map
from travnav.costmap.cost_values import LETHAL_OBSTACLE
from travnav.errors import InputError, TravnavError
from travnav.frames import Frame
from travnav.geometry import T_BODY_FROM_OPTICAL, PinholeCamera
from travnav.instruction import get_parser
from travnav.io import msgs
from travnav.io.bag import BagError, BagOptions, BagSource
from travnav.io.replay import ReplayConfig, replay_bag
from travnav.io.typestore import msg_class, typestore
from travnav.navigator import Navigator
from travnav.perception.types import Detection

# -- the synthetic robot log --------------------------------------------------------------------

T0 = 1_700_000_000 * 10**9
MS = 10**6
PERIOD = 100 * MS
N_FRAMES = 6
N_BEAMS = 720
IMAGE_DT = 10 * MS
SPEED = 0.5  # m/s along x
YAW_RATE = 0.1  # rad/s
T_BASE_LASER = (0.2, 0.0, 0.3)
T_BASE_CAMERA = (0.1, 0.0, 0.5)
CURTAIN_BOX = (32.0, 24.0, 30.0, 40.0)  # cx, cy, w, h in pixels of the 64x48 image
GOAL = (1.9, 0.0)  # past the curtain (x ~ 1.3), before the wall (x ~ 2.3)

TOPICS = {"scan": "/scan", "image": "/camera/color/image_raw",
          "camera_info": "/camera/color/camera_info", "tf": "/tf, /tf_static",
          "detections": "/detections", "instruction": "/instruction", "goal": "/goal_pose"}
SCAN, IMAGE, INFO, DETS = (TOPICS[k] for k in ("scan", "image", "camera_info", "detections"))
NAMES = {"ros1": "log.bag", "sqlite3": "log", "mcap": "log", "mcap-file": "log.mcap"}
OPTICAL = "camera_color_optical_frame"


def scan_stamp(k: int) -> int:
    """Header stamp of frame k's scan (the image follows IMAGE_DT later)."""
    return T0 + PERIOD * (k + 1)


def pose_matrix(x: float = 0.0, y: float = 0.0, z: float = 0.0, yaw: float = 0.0) -> np.ndarray:
    M = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    M[:2, :2] = [[c, -s], [s, c]]
    M[:3, 3] = (x, y, z)
    return M


def odom_base_matrix(stamp_ns: int) -> np.ndarray:
    """Where the robot is at ``stamp_ns``: driving along x, turning slowly."""
    t = (stamp_ns - T0) * 1e-9
    return pose_matrix(SPEED * t, 0.0, 0.0, YAW_RATE * t)


def expected_world_lidar(stamp_ns: int) -> np.ndarray:
    return odom_base_matrix(stamp_ns) @ pose_matrix(*T_BASE_LASER)


def scan_ranges(n_beams: int = N_BEAMS) -> tuple[np.ndarray, float, float]:
    """(ranges, angle_min, angle_increment): a wall at x = 2 m in front of the laser, a curtain
    1 m ahead over +-0.25 rad, no return behind, one invalid (NaN) beam straight back."""
    angle_min, inc = -math.pi, 2 * math.pi / n_beams
    angles = angle_min + np.arange(n_beams) * inc
    r = np.full(n_beams, np.inf)
    c = np.cos(angles)
    r[c > 0.3] = 2.0 / c[c > 0.3]
    r[np.abs(angles) < 0.25] = 1.0
    r[0] = np.nan
    return r.astype(np.float32), angle_min, inc


def laser_scan(stamp_ns: int, frame_id: str = "laser", n_beams: int = N_BEAMS,
               ranges: np.ndarray | None = None) -> object:
    r, angle_min, inc = scan_ranges(n_beams)
    return msgs.laserscan(r if ranges is None else ranges, angle_min, inc, 0.05, 10.0,
                          stamp_ns, frame_id)


def scan_hit_points(n_beams: int = N_BEAMS) -> np.ndarray:
    """The (N, 3) points of the beams that hit something, as laserscan_to_points gives them."""
    sp = msgs.laserscan_to_points(laser_scan(T0, n_beams=n_beams))
    return sp.points[sp.hit]


def unusual_cloud(stamp_ns: int, xyz: np.ndarray, frame_id: str = "laser",
                  height: int = 2) -> tuple[object, int]:
    """A PointCloud2 the way odd drivers lay it out: intensity (float32) and ring (uint16)
    before x, padding, x/y/z as FLOAT64, big-endian, organised in ``height`` rows with 8 bytes
    of row padding. Missing cells of the last row are NaN points. Returns (msg, n padding)."""
    n = len(xyz)
    width = -(-n // height)
    pad = width * height - n
    pts = np.vstack([xyz, np.full((pad, 3), np.nan)])
    dtype = np.dtype({"names": ["intensity", "ring", "x", "y", "z"],
                      "formats": [">f4", ">u2", ">f8", ">f8", ">f8"],
                      "offsets": [0, 4, 8, 16, 24], "itemsize": 40})
    cells = np.zeros(width * height, dtype=dtype)
    cells["intensity"] = np.arange(len(pts), dtype=np.float32)
    cells["ring"] = np.arange(len(pts)) % 16
    for k, name in enumerate("xyz"):
        cells[name] = pts[:, k]
    row_step = width * 40 + 8
    data = bytearray(row_step * height)
    raw = cells.tobytes()
    for row in range(height):
        data[row * row_step: row * row_step + width * 40] = raw[row * width * 40:
                                                                (row + 1) * width * 40]
    field = msg_class("sensor_msgs/msg/PointField")
    fields = [field(name="intensity", offset=0, datatype=7, count=1),
              field(name="ring", offset=4, datatype=4, count=1),
              field(name="x", offset=8, datatype=8, count=1),
              field(name="y", offset=16, datatype=8, count=1),
              field(name="z", offset=24, datatype=8, count=1)]
    msg = msg_class("sensor_msgs/msg/PointCloud2")(
        header=msgs.header(stamp_ns, frame_id), height=height, width=width, fields=fields,
        is_bigendian=True, point_step=40, row_step=row_step,
        data=np.frombuffer(bytes(data), dtype=np.uint8), is_dense=False)
    return msg, pad


def rgb_image(k: int, width: int = 64, height: int = 48) -> np.ndarray:
    """A smooth colour gradient (JPEG keeps it close), different per frame."""
    img = np.zeros((height, width, 3), np.uint8)
    img[..., 0] = np.linspace(0, 250, width, dtype=np.uint8)[None, :]
    img[..., 1] = np.linspace(0, 200, height, dtype=np.uint8)[:, None]
    img[..., 2] = 40 + 20 * k
    return img


def image_msg(rgb: np.ndarray, stamp_ns: int, kind: str, frame_id: str = OPTICAL
              ) -> tuple[str, object]:
    """(typename, message) of ``rgb`` as an rgb8 / bgr8 Image or a jpeg / png
    CompressedImage."""
    if kind == "rgb8":
        return "sensor_msgs/msg/Image", msgs.rgb_to_image(rgb, stamp_ns, frame_id)
    if kind == "bgr8":
        h, w = rgb.shape[:2]
        return "sensor_msgs/msg/Image", msg_class("sensor_msgs/msg/Image")(
            header=msgs.header(stamp_ns, frame_id), height=h, width=w, encoding="bgr8",
            is_bigendian=0, step=3 * w, data=rgb[..., ::-1].reshape(-1).copy())
    buf = io.BytesIO()
    if kind == "jpeg":
        Image.fromarray(rgb).save(buf, "JPEG", quality=95)
        fmt = "rgb8; jpeg compressed bgr8"  # image_transport's format string
    elif kind == "png":
        Image.fromarray(rgb).save(buf, "PNG")
        fmt = "png"
    else:
        raise ValueError(kind)
    return "sensor_msgs/msg/CompressedImage", msg_class("sensor_msgs/msg/CompressedImage")(
        header=msgs.header(stamp_ns, frame_id), format=fmt,
        data=np.frombuffer(buf.getvalue(), dtype=np.uint8))


def odometry(stamp_ns: int, T: np.ndarray) -> object:
    """nav_msgs/Odometry odom -> base_link with pose ``T``."""
    tf = msgs.matrix_to_transform(T)
    t, q = tf.translation, tf.rotation
    C = msg_class
    pose = C("geometry_msgs/msg/Pose")(
        position=C("geometry_msgs/msg/Point")(x=t.x, y=t.y, z=t.z), orientation=q)
    zero3 = C("geometry_msgs/msg/Vector3")(x=0.0, y=0.0, z=0.0)
    return C("nav_msgs/msg/Odometry")(
        header=msgs.header(stamp_ns, "odom"), child_frame_id="base_link",
        pose=C("geometry_msgs/msg/PoseWithCovariance")(pose=pose, covariance=np.zeros(36)),
        twist=C("geometry_msgs/msg/TwistWithCovariance")(
            twist=C("geometry_msgs/msg/Twist")(linear=zero3, angular=zero3),
            covariance=np.zeros(36)))


def camera(width: int = 64, height: int = 48) -> PinholeCamera:
    return PinholeCamera(fx=40.0 * width / 64, fy=40.0 * width / 64, cx=width / 2,
                         cy=height / 2, width=width, height=height)


def robot_log(n: int = N_FRAMES, *, scan: str = "laserscan", image: str = "rgb8",
              odom: str = "tf", image_dt: int | Sequence[int] = IMAGE_DT,
              stamps: Sequence[int] | None = None, n_beams: int = N_BEAMS,
              size: tuple[int, int] = (64, 48), sort: bool = True) -> list[bagkit.BagMessage]:
    """The synthetic log: ``n`` frames of scan + image + camera_info + detections, tf samples
    50 ms either side of each scan, static tf, an instruction and a goal.

    ``scan``: "laserscan" or "cloud" (:func:`unusual_cloud` of the hit points); ``image``:
    rgb8, bgr8, jpeg or png; ``odom``: "tf" (odom -> base_link on /tf) or "odometry"
    (nav_msgs/Odometry on /odom); ``image_dt``: image stamp minus scan stamp, one or per frame;
    ``stamps``: scan header stamps (default :func:`scan_stamp`); log time is the header stamp
    (``sort``: messages in time order), else the messages' list order (``sort=False``, for
    clock jumps: log time then runs on while header stamps jump).
    """
    stamps = [scan_stamp(k) for k in range(n)] if stamps is None else list(stamps)
    dts = [image_dt] * n if isinstance(image_dt, int) else list(image_dt)
    cam = camera(*size)
    out: list[bagkit.BagMessage] = []

    def add(topic: str, typename: str, stamp: int, msg: object) -> None:
        out.append((topic, typename, stamp, msg))

    add("/tf_static", "tf2_msgs/msg/TFMessage", T0, msgs.tf_message([
        msgs.transform_stamped(np.eye(4), T0, "map", "odom"),
        msgs.transform_stamped(pose_matrix(*T_BASE_LASER), T0, "base_link", "laser"),
        msgs.transform_stamped(pose_matrix(*T_BASE_CAMERA), T0, "base_link", "camera_link"),
        msgs.transform_stamped(T_BODY_FROM_OPTICAL, T0, "camera_link", OPTICAL)]))
    add("/instruction", "std_msgs/msg/String", T0 + 1 * MS,
        bagkit.string("go through the curtain"))
    add("/goal_pose", "geometry_msgs/msg/PoseStamped", T0 + 2 * MS,
        msg_class("geometry_msgs/msg/PoseStamped")(header=msgs.header(T0 + 2 * MS, "map"),
                                                   pose=bagkit.pose(*GOAL)))
    tf_done: set[int] = set()
    hits = scan_hit_points(n_beams)
    for k in range(n):
        s = stamps[k]
        for ts in (s - 50 * MS, s + 50 * MS):
            if ts in tf_done:
                continue
            tf_done.add(ts)
            if odom == "tf":
                add("/tf", "tf2_msgs/msg/TFMessage", ts, msgs.tf_message(
                    [msgs.transform_stamped(odom_base_matrix(ts), ts, "odom", "base_link")]))
            else:
                add("/odom", "nav_msgs/msg/Odometry", ts, odometry(ts, odom_base_matrix(ts)))
        if scan == "laserscan":
            add(SCAN, "sensor_msgs/msg/LaserScan", s, laser_scan(s, n_beams=n_beams))
        else:
            add(SCAN, "sensor_msgs/msg/PointCloud2", s, unusual_cloud(s, hits)[0])
        si = s + dts[k]
        typename, img = image_msg(rgb_image(k, *size), si, image)
        add(IMAGE if typename.endswith("/Image") else "/camera/color/image_raw/compressed",
            typename, si, img)
        add(INFO, "sensor_msgs/msg/CameraInfo", si, msgs.camera_to_camera_info(cam, si, OPTICAL))
        cx, cy, w, h = (v * size[0] / 64 for v in CURTAIN_BOX)
        add(DETS, "vision_msgs/msg/Detection2DArray", si, msgs.detections_to_msg(
            [Detection("curtain", cx, cy, w, h, 0.9)], si, OPTICAL))
    if sort:
        out.sort(key=lambda m: m[2])
    else:
        out = [(topic, typ, T0 + i * MS, msg) for i, (topic, typ, _, msg) in enumerate(out)]
    return out


# -- editing a log ------------------------------------------------------------------------------

def _nth(messages: list[bagkit.BagMessage], topic: str, k: int) -> int:
    """List index of the k-th message on ``topic``."""
    found = [i for i, m in enumerate(messages) if m[0] == topic]
    return found[k]


def drop(messages: list[bagkit.BagMessage], topic: str, *ks: int) -> list[bagkit.BagMessage]:
    """``messages`` without the listed occurrences (k-th messages) on ``topic``."""
    gone = {_nth(messages, topic, k) for k in ks}
    return [m for i, m in enumerate(messages) if i not in gone]


def edit(messages: list[bagkit.BagMessage], topic: str, k: int,
         fn: Callable[[object], object]) -> list[bagkit.BagMessage]:
    """``messages`` with the k-th message on ``topic`` replaced by ``fn(msg)``."""
    i = _nth(messages, topic, k)
    out = list(messages)
    t, typ, stamp, msg = out[i]
    out[i] = (t, typ, stamp, fn(msg))
    return out


def rename(messages: list[bagkit.BagMessage], old: str, new: str) -> list[bagkit.BagMessage]:
    return [(new if m[0] == old else m[0], *m[1:]) for m in messages]


def with_frame_id(frame_id: str) -> Callable[[object], object]:
    def fn(msg: object) -> object:
        h = msg.header
        return dataclasses.replace(msg, header=dataclasses.replace(h, frame_id=frame_id))
    return fn


def write(tmp_path: Path, fmt: str, messages: list[bagkit.BagMessage], name: str = "") -> Path:
    folder = tmp_path / (name or fmt)
    folder.mkdir(parents=True, exist_ok=True)
    return bagkit.write_bag(folder / NAMES[fmt], fmt, messages)


def read(path: Path, **options: object) -> tuple[list[Frame], BagSource]:
    """Every frame of the log at ``path`` and the (closed) source with its skips."""
    with BagSource(path, BagOptions(**options)) as source:
        source.scan_index()
        frames = list(source.frames())
    return frames, source


def replay(path: Path, out: Path | None = None, map_yaml: Path | None = None,
           detector: object = None, **bag: object) -> object:
    cfg = ReplayConfig(bag=BagOptions(**bag), map_yaml=map_yaml)
    return replay_bag(path, cfg, detector=detector, parser=get_parser("rules"), out=out)


# -- fixtures -----------------------------------------------------------------------------------

class HangError(Exception):
    """Raised by the alarm: a read took too long."""


@contextlib.contextmanager
def deadline(seconds: int) -> Iterator[None]:
    """Fail with :class:`HangError` after ``seconds``; restores an outer alarm on exit."""
    def on_alarm(signum: int, frame: object) -> None:
        raise HangError(f"no result after {seconds} s")

    old = signal.signal(signal.SIGALRM, on_alarm)
    outer = signal.alarm(seconds)
    t0 = time.monotonic()
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
        if outer:
            signal.alarm(max(1, outer - int(time.monotonic() - t0)))


@pytest.fixture(autouse=True)
def _no_hang() -> Iterator[None]:
    """Every test here has 20 s: a damaged bag must fail, not hang."""
    with deadline(20):
        yield


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The standard robot log in every format (read-only: copy before damaging)."""
    base = tmp_path_factory.mktemp("logs")
    messages = robot_log()
    return {fmt: write(base, fmt, messages) for fmt in bagkit.FORMATS}


@pytest.fixture(scope="module")
def map_yaml(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A free 7 m x 4 m static map around the drive, saved as map_server files."""
    path = tmp_path_factory.mktemp("map") / "map.yaml"
    save_map(Costmap2D.filled(140, 80, 0.05, -2.0, -2.0, 0), path)
    return path


def copy_log(src: Path, dst_dir: Path) -> Path:
    dst = dst_dir / src.name
    if src.is_dir():
        shutil.copytree(src, dst)
    else:
        shutil.copy(src, dst)
    return dst


# -- 1. every format ----------------------------------------------------------------------------

def assert_frames_equal(a: Frame, b: Frame, where: str) -> None:
    assert a.stamp_ns == b.stamp_ns, where
    assert np.array_equal(a.points, b.points, equal_nan=True), f"{where}: points"
    assert np.array_equal(a.hit, b.hit), f"{where}: hit"
    assert np.array_equal(a.T_world_lidar, b.T_world_lidar), f"{where}: T_world_lidar"
    assert np.array_equal(a.T_cam_lidar, b.T_cam_lidar), f"{where}: T_cam_lidar"
    assert a.detections == b.detections, f"{where}: detections"
    assert np.array_equal(a.image, b.image), f"{where}: image"
    assert a.camera == b.camera, f"{where}: camera"
    assert (a.lidar_frame, a.camera_frame, a.world_frame) == \
        (b.lidar_frame, b.camera_frame, b.world_frame), where


@pytest.mark.parametrize("fmt", bagkit.FORMATS)
def test_each_format_gives_the_recorded_frames(logs: dict[str, Path], fmt: str) -> None:
    """Each format yields one frame per scan with the recorded geometry, image and boxes."""
    frames, source = read(logs[fmt])
    assert not source.skips
    assert [f.stamp_ns for f in frames] == [scan_stamp(k) for k in range(N_FRAMES)]
    index = source.index
    assert index.topics == TOPICS
    assert len(index.scan_stamps) == len(index.image_stamps) == N_FRAMES
    assert [t.msg.data for t in index.instructions] == ["go through the curtain"]
    assert index.goals[-1].msg.pose.position.x == GOAL[0]
    sp = msgs.laserscan_to_points(laser_scan(T0))
    for k, f in enumerate(frames):
        assert f.points.shape == (N_BEAMS, 3)
        assert np.array_equal(f.points, sp.points, equal_nan=True)
        assert np.array_equal(f.hit, sp.hit)
        assert f.hit.sum() == np.isfinite(scan_ranges()[0]).sum()
        np.testing.assert_allclose(f.T_world_lidar, expected_world_lidar(scan_stamp(k)),
                                   atol=1e-9)
        assert f.detections == (Detection("curtain", *CURTAIN_BOX, 0.9),)
        assert np.array_equal(f.image, rgb_image(k))
        assert f.camera == camera()
        assert (f.lidar_frame, f.camera_frame) == ("laser", OPTICAL)
        # The curtain (the beams 1 m from the laser) is in front of the camera and projects
        # inside the recorded curtain box.
        curtain = f.points[f.hit & (np.abs(np.hypot(f.points[:, 0], f.points[:, 1]) - 1.0)
                                    < 1e-6)]
        in_cam = curtain @ f.T_cam_lidar[:3, :3].T + f.T_cam_lidar[:3, 3]
        assert len(curtain) >= 20 and np.all(in_cam[:, 2] > 0.5)
        u = f.camera.fx * in_cam[:, 0] / in_cam[:, 2] + f.camera.cx
        v = f.camera.fy * in_cam[:, 1] / in_cam[:, 2] + f.camera.cy
        cx, cy, w, h = CURTAIN_BOX
        assert np.all(np.abs(u - cx) < w / 2) and np.all(np.abs(v - cy) < h / 2)


def test_formats_give_identical_frames_and_costmaps(logs: dict[str, Path],
                                                    map_yaml: Path) -> None:
    """ROS 1, ROS 2 sqlite3, ROS 2 mcap and bare mcap: same frames bit for bit, same
    final costmap and plan from replay_bag, with and without a static map."""
    frames = {fmt: read(path)[0] for fmt, path in logs.items()}
    ref = frames["ros1"]
    assert len(ref) == N_FRAMES
    for fmt, fs in frames.items():
        assert len(fs) == len(ref), fmt
        for k, (a, b) in enumerate(zip(fs, ref, strict=True)):
            assert_frames_equal(a, b, f"{fmt} frame {k}")
    for m in (map_yaml, None):
        results = {fmt: replay(path, map_yaml=m) for fmt, path in logs.items()}
        base = results["ros1"]
        assert base.summary["frames"]["used"] == N_FRAMES
        assert (base.costmap.data == LETHAL_OBSTACLE).any()
        assert base.plan is not None and (base.plan.found or m is None)
        for fmt, r in results.items():
            assert np.array_equal(r.costmap.data, base.costmap.data), (fmt, m)
            assert (r.costmap.origin_x, r.costmap.origin_y) == (base.costmap.origin_x,
                                                                base.costmap.origin_y)
            assert r.plan.found == base.plan.found, fmt
            if r.plan.found:
                assert np.array_equal(r.plan.waypoints, base.plan.waypoints), fmt
    assert results["mcap"].goal == GOAL


# -- 2. topics ----------------------------------------------------------------------------------

def test_second_scan_topic_prefers_the_default_name(tmp_path: Path) -> None:
    """/scan plus /scan_rear: the default /scan is taken without asking."""
    messages = robot_log()
    rear = [("/scan_rear", m[1], m[2], laser_scan(m[2], frame_id="laser",
                                                  ranges=np.full(N_BEAMS, 1.5, np.float32)))
            for m in messages if m[0] == SCAN]
    frames, source = read(write(tmp_path, "mcap", sorted(messages + rear, key=lambda m: m[2])))
    assert source.index.topics["scan"] == "/scan"
    assert "/scan_rear" in source.index.all_topics
    assert len(frames) == N_FRAMES
    assert frames[0].hit.sum() == np.isfinite(scan_ranges()[0]).sum()


@pytest.mark.parametrize("fmt", ["ros1", "mcap"])
def test_two_scan_topics_need_an_override(tmp_path: Path, fmt: str) -> None:
    """Two scan topics, neither the default: a BagError naming both, until one is chosen."""
    messages = rename(robot_log(), SCAN, "/front/scan")
    rear = [("/rear/scan", m[1], m[2] + 1, laser_scan(m[2], ranges=np.full(N_BEAMS, 1.5,
                                                                            np.float32)))
            for m in messages if m[0] == "/front/scan"]
    path = write(tmp_path, fmt, sorted(messages + rear, key=lambda m: m[2]))
    with pytest.raises(BagError, match="several scan topics") as err:
        read(path)
    assert "/front/scan" in str(err.value) and "/rear/scan" in str(err.value)
    assert "--scan-topic" in str(err.value) and str(path) in str(err.value)
    frames, source = read(path, topics={"scan": "/rear/scan"})
    assert source.index.topics["scan"] == "/rear/scan"
    assert len(frames) == N_FRAMES
    assert frames[0].hit.all()  # every beam of the rear scan hits at 1.5 m
    np.testing.assert_allclose(np.hypot(frames[0].points[:, 0], frames[0].points[:, 1]), 1.5,
                               rtol=1e-6)
    frames, _ = read(path, topics={"scan": "/front/scan"})
    assert frames[0].hit.sum() == np.isfinite(scan_ranges()[0]).sum()


def test_overrides_for_image_and_camera_info_topics(tmp_path: Path) -> None:
    """Non-default image / camera_info names are found by type, or chosen by override when
    there are several."""
    messages = rename(rename(robot_log(), IMAGE, "/cam/a/image"), INFO, "/cam/a/info")
    frames, source = read(write(tmp_path, "sqlite3", messages, "one"))
    assert (source.index.topics["image"], source.index.topics["camera_info"]) == \
        ("/cam/a/image", "/cam/a/info")
    assert len(frames) == N_FRAMES
    other = [("/cam/b/image", *m[1:]) for m in messages if m[0] == "/cam/a/image"]
    path = write(tmp_path, "sqlite3", sorted(messages + other, key=lambda m: m[2]), "two")
    with pytest.raises(BagError, match="several image topics") as err:
        read(path)
    assert "/cam/a/image" in str(err.value) and "/cam/b/image" in str(err.value)
    frames, source = read(path, topics={"image": "/cam/b/image"})
    assert source.index.topics["image"] == "/cam/b/image"
    assert len(frames) == N_FRAMES


@pytest.mark.parametrize(("topics", "needle"), [
    ({"scan": "/nope"}, "'/nope' (for scan) is not in the bag"),
    ({"image": "/camera/image"}, "'/camera/image' (for image) is not in the bag"),
    ({"scan": IMAGE}, "has type sensor_msgs/msg/Image, but scan needs"),
    ({"camera_info": SCAN}, "has type sensor_msgs/msg/LaserScan, but camera_info needs"),
])
def test_bad_override_lists_the_bags_topics(logs: dict[str, Path], topics: dict[str, str],
                                            needle: str) -> None:
    """An override naming a missing topic or one of the wrong type: a BagError listing the
    bag's topics with their types."""
    with pytest.raises(BagError) as err:
        read(logs["mcap"], topics=topics)
    text = str(err.value)
    assert needle in text
    assert str(logs["mcap"]) in text
    assert "/scan (sensor_msgs/msg/LaserScan)" in text
    assert f"{IMAGE} (sensor_msgs/msg/Image)" in text


def test_missing_camera_info_topic_is_a_bag_error(tmp_path: Path) -> None:
    messages = [m for m in robot_log() if m[0] != INFO]
    with pytest.raises(BagError, match="no camera_info topic found") as err:
        read(write(tmp_path, "ros1", messages))
    assert "/scan (sensor_msgs/msg/LaserScan)" in str(err.value)


# -- 3. message variants ------------------------------------------------------------------------

@pytest.mark.parametrize("fmt", ["ros1", "mcap"])
def test_unusual_pointcloud2_gives_the_scans_points(tmp_path: Path, fmt: str) -> None:
    """PointCloud2 with fields before x, padding, FLOAT64 xyz, big-endian and row padding
    gives exactly the points the LaserScan hits give; the NaN filler is no hit."""
    msg, pad = unusual_cloud(T0, scan_hit_points())
    assert pad == 1 and msg.is_bigendian and msg.fields[2].datatype == 8
    frames, source = read(write(tmp_path, fmt, robot_log(scan="cloud")))
    assert not source.skips
    assert len(frames) == N_FRAMES
    want = scan_hit_points()
    for k, f in enumerate(frames):
        n = len(want)
        assert f.points.shape == (n + pad, 3)
        assert np.array_equal(f.points[:n], want)
        assert f.hit[:n].all() and not f.hit[n:].any()
        np.testing.assert_allclose(f.T_world_lidar, expected_world_lidar(scan_stamp(k)),
                                   atol=1e-9)
    laser, _ = read(write(tmp_path, fmt, robot_log(), "laser"))
    for a, b in zip(frames, laser, strict=True):
        assert np.array_equal(a.points[a.hit], b.points[b.hit])
        assert np.array_equal(a.T_cam_lidar, b.T_cam_lidar)


@pytest.mark.parametrize("fmt", ["ros1", "mcap-file"])
@pytest.mark.parametrize("kind", ["bgr8", "png", "jpeg"])
def test_bgr8_and_compressed_images(tmp_path: Path, fmt: str, kind: str) -> None:
    """bgr8 and PNG come back as the exact RGB pixels, JPEG close to them."""
    frames, source = read(write(tmp_path, fmt, robot_log(image=kind)))
    assert not source.skips
    want_topic = IMAGE if kind == "bgr8" else "/camera/color/image_raw/compressed"
    assert source.index.topics["image"] == want_topic
    assert len(frames) == N_FRAMES
    for k, f in enumerate(frames):
        assert f.image.shape == (48, 64, 3) and f.image.dtype == np.uint8
        diff = np.abs(f.image.astype(int) - rgb_image(k).astype(int))
        if kind == "jpeg":
            assert diff.mean() < 3.0
        else:
            assert diff.max() == 0


def test_raw_and_compressed_image_topics_prefer_the_raw_one(tmp_path: Path) -> None:
    """image_transport records both /image_raw and /image_raw/compressed: the raw default
    is taken, nothing is counted twice."""
    raw = robot_log()
    compressed = [m for m in robot_log(image="png") if m[0].endswith("/compressed")]
    frames, source = read(write(tmp_path, "mcap", sorted(raw + compressed,
                                                         key=lambda m: m[2])))
    assert source.index.topics["image"] == IMAGE
    assert "/camera/color/image_raw/compressed" in source.index.all_topics
    assert not source.skips and len(frames) == N_FRAMES
    frames, source = read(write(tmp_path, "mcap", sorted(raw + compressed, key=lambda m: m[2]),
                                "override"),
                          topics={"image": "/camera/color/image_raw/compressed"})
    assert not source.skips and len(frames) == N_FRAMES
    assert np.array_equal(frames[3].image, rgb_image(3))


def test_unknown_image_encoding_is_a_counted_bad_message(tmp_path: Path) -> None:
    messages = edit(robot_log(), IMAGE, 2, lambda m: dataclasses.replace(m, encoding="yuv422"))
    frames, source = read(write(tmp_path, "mcap", messages))
    assert source.skips == {"bad_message": 1}
    assert [f.stamp_ns for f in frames] == [scan_stamp(k) for k in (0, 1, 3, 4, 5)]


def test_zero_beam_scan_gives_an_empty_frame_and_replays(tmp_path: Path) -> None:
    """A scan with no beams is a frame without points (not a crash), and replay takes it."""
    def no_beams(m: object) -> object:
        return dataclasses.replace(m, ranges=np.empty(0, np.float32),
                                   intensities=np.empty(0, np.float32))
    path = write(tmp_path, "sqlite3", edit(robot_log(), SCAN, 1, no_beams))
    frames, source = read(path)
    assert not source.skips
    assert len(frames) == N_FRAMES
    assert frames[1].points.shape == (0, 3) and frames[1].hit.shape == (0,)
    assert frames[2].points.shape == (N_BEAMS, 3)
    result = replay(path, tmp_path / "out")
    assert result.summary["frames"]["used"] == N_FRAMES


def test_undecodable_message_is_counted_once(tmp_path: Path) -> None:
    """A scan whose CDR bytes are cut short is one counted skip (not one per pass); its image
    is then unmatched and the other frames come through."""
    path = write(tmp_path, "sqlite3", robot_log())
    with contextlib.closing(sqlite3.connect(bagkit.storage_file(path))) as db:
        (topic_id,) = db.execute("SELECT id FROM topics WHERE name = ?", (SCAN,)).fetchone()
        db.execute("UPDATE messages SET data = substr(data, 1, 40) WHERE id = (SELECT id FROM "
                   "messages WHERE topic_id = ? ORDER BY timestamp LIMIT 1 OFFSET 2)",
                   (topic_id,))
        db.commit()
    frames, source = read(path)
    assert source.skips == {f"undecodable:{SCAN}": 1, "unmatched_image": 1}
    assert [f.stamp_ns for f in frames] == [scan_stamp(k) for k in (0, 1, 3, 4, 5)]


# -- 4. synchronisation -------------------------------------------------------------------------

def test_image_offsets_within_and_beyond_the_slop(tmp_path: Path) -> None:
    """Images 40 ms after their scans pair under a 50 ms slop; under 30 ms every scan and
    image is a counted unmatched skip; mixed offsets drop just those pairs."""
    path = write(tmp_path, "mcap", robot_log(image_dt=40 * MS), "all40")
    frames, source = read(path, slop_s=0.05)
    assert len(frames) == N_FRAMES and not source.skips
    frames, source = read(path, slop_s=0.03)
    assert frames == []
    assert source.skips == {"unmatched_scan": N_FRAMES, "unmatched_image": N_FRAMES}
    dts = [10 * MS, 40 * MS, 10 * MS, 10 * MS, 40 * MS, 10 * MS]
    frames, source = read(write(tmp_path, "mcap", robot_log(image_dt=dts), "mixed"),
                          slop_s=0.03)
    assert [f.stamp_ns for f in frames] == [scan_stamp(k) for k in (0, 2, 3, 5)]
    assert source.skips == {"unmatched_scan": 2, "unmatched_image": 2}
    # Each pair is the nearest: with a 60 ms slop a 40 ms image still goes to its own scan.
    frames, _ = read(write(tmp_path, "mcap", robot_log(image_dt=dts), "mixed2"), slop_s=0.06)
    assert [f.stamp_ns for f in frames] == [scan_stamp(k) for k in range(N_FRAMES)]
    assert np.array_equal(frames[1].image, rgb_image(1))


def test_dropped_scan_or_image_is_unmatched(tmp_path: Path) -> None:
    frames, source = read(write(tmp_path, "ros1", drop(robot_log(), IMAGE, 3), "noimg"))
    assert source.skips == {"unmatched_scan": 1}
    assert scan_stamp(3) not in [f.stamp_ns for f in frames] and len(frames) == N_FRAMES - 1
    frames, source = read(write(tmp_path, "ros1", drop(robot_log(), SCAN, 3), "noscan"))
    assert source.skips == {"unmatched_image": 1}
    assert len(frames) == N_FRAMES - 1


@pytest.mark.parametrize(("topic", "reason"), [(SCAN, "duplicate_scan_stamp"),
                                               (IMAGE, "duplicate_image_stamp")])
def test_duplicate_stamps_are_counted_once_used(tmp_path: Path, topic: str,
                                                reason: str) -> None:
    """A message recorded twice with the same header stamp gives one frame, one skip."""
    messages = robot_log()
    i = _nth(messages, topic, 2)
    t, typ, stamp, msg = messages[i]
    messages.insert(i + 1, (t, typ, stamp + 1, msg))
    frames, source = read(write(tmp_path, "sqlite3", messages))
    assert source.skips == {reason: 1}
    assert [f.stamp_ns for f in frames] == [scan_stamp(k) for k in range(N_FRAMES)]


def test_time_window_and_bad_slop(logs: dict[str, Path]) -> None:
    """start_s / end_s (from the log's first message) keep the scans inside; a negative or
    NaN slop is refused up front."""
    frames, _ = read(logs["mcap"], start_s=0.25, end_s=0.45)
    assert [f.stamp_ns for f in frames] == [scan_stamp(2), scan_stamp(3)]
    for slop in (-0.1, math.nan, math.inf):
        with pytest.raises(BagError, match="slop"):
            BagSource(logs["mcap"], BagOptions(slop_s=slop))


# -- 5. transforms ------------------------------------------------------------------------------

def test_scan_before_first_odom_sample_is_tf_too_old(tmp_path: Path) -> None:
    frames, source = read(write(tmp_path, "mcap", drop(robot_log(), "/tf", 0)))
    assert source.skips == {"tf_too_old": 1}
    assert [f.stamp_ns for f in frames] == [scan_stamp(k) for k in range(1, N_FRAMES)]


def test_scan_after_last_odom_sample_is_tf_in_future(tmp_path: Path) -> None:
    frames, source = read(write(tmp_path, "mcap", drop(robot_log(), "/tf", N_FRAMES)))
    assert source.skips == {"tf_in_future": 1}
    assert len(frames) == N_FRAMES - 1


@pytest.mark.parametrize("topic", [SCAN, IMAGE])
def test_frame_id_without_transform_is_tf_unknown_frame(tmp_path: Path, topic: str) -> None:
    frames, source = read(write(tmp_path, "ros1", edit(robot_log(), topic, 1,
                                                       with_frame_id("velodyne"))))
    assert source.skips == {"tf_unknown_frame": 1}
    assert scan_stamp(1) not in [f.stamp_ns for f in frames] and len(frames) == N_FRAMES - 1


def test_frame_in_another_tree_is_tf_not_connected(tmp_path: Path) -> None:
    messages = edit(robot_log(), SCAN, 4, with_frame_id("/lidar2"))  # leading / as ROS 1
    messages.append(("/tf_static", "tf2_msgs/msg/TFMessage", T0 + 3 * MS, msgs.tf_message(
        [msgs.transform_stamped(np.eye(4), T0, "mount", "lidar2")])))
    frames, source = read(write(tmp_path, "sqlite3", sorted(messages, key=lambda m: m[2])))
    assert source.skips == {"tf_not_connected": 1}
    assert len(frames) == N_FRAMES - 1


@pytest.mark.parametrize("odom", ["tf", "odometry"])
def test_nan_pose_is_a_counted_bad_transform(tmp_path: Path, odom: str) -> None:
    """A NaN odom sample (in a TFMessage or an Odometry) is refused and counted; the good
    samples either side still give every frame."""
    messages = robot_log(odom=odom)
    s = scan_stamp(2) + 20 * MS
    if odom == "tf":
        bad = ("/tf", "tf2_msgs/msg/TFMessage", s, bagkit.tf_message(
            bagkit.transform(s, "odom", "base_link", x=math.nan)))
    else:
        msg = odometry(s, np.eye(4))
        msg.pose.pose.position.x = math.nan
        bad = ("/odom", "nav_msgs/msg/Odometry", s, msg)
    frames, source = read(write(tmp_path, "ros1", sorted([*messages, bad],
                                                         key=lambda m: m[2])))
    assert source.skips == {"bad_transform": 1}
    assert len(frames) == N_FRAMES
    np.testing.assert_allclose(frames[2].T_world_lidar, expected_world_lidar(scan_stamp(2)),
                               atol=1e-9)


def test_odometry_in_place_of_tf(tmp_path: Path, logs: dict[str, Path]) -> None:
    """nav_msgs/Odometry on /odom gives the same frames as odom -> base_link on /tf."""
    frames, source = read(write(tmp_path, "mcap", robot_log(odom="odometry")))
    assert not source.skips
    assert "odom" in source.index.topics and source.index.topics["tf"] == "/tf_static"
    ref, _ = read(logs["mcap"])
    assert len(frames) == len(ref) == N_FRAMES
    for a, b in zip(frames, ref, strict=True):
        np.testing.assert_allclose(a.T_world_lidar, b.T_world_lidar, atol=1e-12)
        np.testing.assert_allclose(a.T_cam_lidar, b.T_cam_lidar, atol=1e-12)
        assert np.array_equal(a.points, b.points, equal_nan=True)


def test_odometry_is_ignored_where_tf_provides_the_link(tmp_path: Path,
                                                         logs: dict[str, Path]) -> None:
    """An /odom beside odom -> base_link on /tf (an EKF publishing tf, the raw wheel odometry
    on /odom): tf wins, the Odometry samples are counted as ignored, not interleaved."""
    wrong = [("/odom", "nav_msgs/msg/Odometry", ts, odometry(ts, pose_matrix(9.0, 9.0, 1.0)))
             for _, _, ts, _ in (m for m in robot_log() if m[0] == "/tf")]
    frames, source = read(write(tmp_path, "mcap", sorted([*robot_log(), *wrong],
                                                         key=lambda m: m[2])))
    ref, _ = read(logs["mcap"])
    assert source.skips == {"odometry_ignored": len(wrong)} and len(frames) == len(ref)
    for a, b in zip(frames, ref, strict=True):
        np.testing.assert_array_equal(a.T_world_lidar, b.T_world_lidar)


def test_clock_jump_backwards_does_not_crash(tmp_path: Path, map_yaml: Path) -> None:
    """Header stamps jump back 1 s after frame 2 (a restarted sim clock) while log time runs
    on: every frame is still assembled at its own stamp, and replay completes."""
    stamps = [scan_stamp(k) - (10**9 if k >= 3 else 0) for k in range(N_FRAMES)]
    path = write(tmp_path, "mcap", robot_log(stamps=stamps, sort=False))
    frames, source = read(path)
    assert not source.skips
    assert [f.stamp_ns for f in frames] == stamps
    for f, s in zip(frames, stamps, strict=True):
        np.testing.assert_allclose(f.T_world_lidar, expected_world_lidar(s), atol=1e-9)
    result = replay(path, tmp_path / "out", map_yaml)
    assert result.summary["frames"]["used"] == N_FRAMES
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["frames"]["used"] == \
        N_FRAMES


# -- 6. recorded detections ---------------------------------------------------------------------

def test_an_image_without_detections_gives_an_unjudged_frame(tmp_path: Path) -> None:
    """Recorded detections at a lower rate than the scans: the scan is not dropped, it comes
    as a frame without detections (the navigator folds it in as obstacles only)."""
    frames, source = read(write(tmp_path, "mcap", drop(robot_log(), DETS, 2)))
    assert source.skips == {} and source.unjudged == 1
    assert [f.stamp_ns for f in frames] == [scan_stamp(k) for k in range(N_FRAMES)]
    assert [f.detections is None for f in frames] == [k == 2 for k in range(N_FRAMES)]


def test_malformed_detections_are_a_bad_message(tmp_path: Path) -> None:
    def zero_width(m: object) -> object:
        det = m.detections[0]
        bbox = dataclasses.replace(det.bbox, size_x=0.0)
        return dataclasses.replace(m, detections=[dataclasses.replace(det, bbox=bbox)])
    frames, source = read(write(tmp_path, "mcap", edit(robot_log(), DETS, 4, zero_width)))
    assert source.skips == {"bad_message": 1}
    assert len(frames) == N_FRAMES - 1


class CurtainDetector:
    """Finds the curtain box in every image; records the prompts it was asked."""

    def __init__(self) -> None:
        self.calls: list[list[str]] = []

    def detect(self, image: np.ndarray, prompts: list[str]) -> list[Detection]:
        self.calls.append(list(prompts))
        return [Detection(p, *CURTAIN_BOX, 0.8) for p in prompts if p == "curtain"]


def test_detector_instead_of_recorded_detections(logs: dict[str, Path], tmp_path: Path
                                                 ) -> None:
    """recorded_detections=False: frames carry no boxes and replay needs a detector (an
    InputError without one, before any output is written)."""
    frames, _ = read(logs["mcap"], recorded_detections=False)
    assert len(frames) == N_FRAMES and all(f.detections is None for f in frames)
    out = tmp_path / "out"
    with pytest.raises(InputError, match="no --detector"):
        replay(logs["mcap"], out, recorded_detections=False)
    assert list(out.iterdir()) == []
    detector = CurtainDetector()
    result = replay(logs["mcap"], recorded_detections=False, detector=detector)
    assert detector.calls == [["curtain"]] * N_FRAMES
    assert result.summary["detections"] == "CurtainDetector"
    assert result.summary["frames"]["used"] == N_FRAMES


def test_bag_without_detections(tmp_path: Path) -> None:
    """No Detection2DArray topic: recorded detections are off by default, asking for them is
    an InputError, and so is replaying without a detector."""
    path = write(tmp_path, "ros1", [m for m in robot_log() if m[0] != DETS])
    frames, source = read(path)
    assert not source.use_recorded_detections
    assert len(frames) == N_FRAMES and frames[0].detections is None
    with pytest.raises(InputError, match="no vision_msgs/Detection2DArray topic"):
        replay(path, recorded_detections=True)
    with pytest.raises(InputError, match="no --detector"):
        replay(path)


# -- 7. damaged and non-bags --------------------------------------------------------------------

def read_damaged(path: Path) -> int | BagError:
    """Frames read from a damaged log, or the BagError. Any other exception fails the test
    (a TravnavError that is not a BagError also fails: readers must wrap)."""
    try:
        with BagSource(path) as source:
            source.scan_index()
            return len(list(source.frames()))
    except BagError as exc:
        assert str(path) in str(exc)
        return exc


@pytest.mark.parametrize("fmt", bagkit.FORMATS)
@pytest.mark.parametrize("damage", ["truncate-0.5", "truncate-0.9", "corrupt-middle",
                                    "corrupt-head", "corrupt-tail"])
def test_damaged_bag_is_a_bag_error_or_fewer_frames(logs: dict[str, Path], tmp_path: Path,
                                                    fmt: str, damage: str) -> None:
    path = copy_log(logs[fmt], tmp_path)
    size = bagkit.storage_file(path).stat().st_size
    if damage.startswith("truncate"):
        bagkit.truncate(path, float(damage.split("-")[1]))
    else:
        offset = {"head": 8, "middle": size // 2, "tail": -64}[damage.split("-")[1]]
        bagkit.corrupt(path, offset, 32, seed=7)
    got = read_damaged(path)
    if damage.startswith("truncate"):
        assert isinstance(got, BagError) or got < N_FRAMES
    else:
        assert isinstance(got, BagError) or got <= N_FRAMES
    # replay_bag on it: a TravnavError or a result, nothing else, and no output on error.
    out = tmp_path / "out"
    try:
        result = replay(path, out)
    except TravnavError:
        assert list(out.iterdir()) == []
    else:
        assert result.summary["frames"]["used"] <= N_FRAMES
        assert (out / "summary.json").is_file()


def test_missing_and_non_bag_paths_are_bag_errors(tmp_path: Path) -> None:
    (tmp_path / "empty_dir").mkdir()
    (tmp_path / "notes.bag").write_text("this is not a rosbag\n")
    (tmp_path / "notes.mcap").write_text("this is not an mcap file either\n")
    (tmp_path / "zeros.bag").write_bytes(bytes(4096))
    (tmp_path / "random.mcap").write_bytes(np.random.default_rng(1).bytes(4096))
    bad_dir = tmp_path / "bad_meta"
    bad_dir.mkdir()
    (bad_dir / "metadata.yaml").write_text("rosbag2_bagfile_information: [unclosed\n")
    for name in ("missing.bag", "missing_dir", "empty_dir", "notes.bag", "notes.mcap",
                 "zeros.bag", "random.mcap", "bad_meta"):
        path = tmp_path / name
        with pytest.raises(BagError) as err:
            read(path)
        assert str(path) in str(err.value), name
        assert isinstance(err.value, TravnavError) and isinstance(err.value, OSError)
    with pytest.raises(BagError, match="no such bag"):
        BagSource(tmp_path / "missing.bag")


def test_non_bag_file_through_replay_is_a_bag_error(tmp_path: Path) -> None:
    (tmp_path / "notes.bag").write_text("not a bag")
    with pytest.raises(BagError, match="cannot open the bag"):
        replay(tmp_path / "notes.bag", tmp_path / "out")
    assert list((tmp_path / "out").iterdir()) == []


# -- 8. fuzz ------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def small_logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A 2-frame, 90-beam, 16x12 log per format: headers are a larger share of the bytes."""
    base = tmp_path_factory.mktemp("small")
    messages = robot_log(2, n_beams=90, size=(16, 12))
    return {fmt: write(base, fmt, messages) for fmt in bagkit.FORMATS}


def fuzz_read(path: Path) -> None:
    """Read a damaged log under a 20 s deadline: success with at most 2 frames, or a
    BagError; anything else (or a hang) propagates and fails the example."""
    with deadline(20):
        try:
            with BagSource(path) as source:
                source.scan_index()
                assert len(list(source.frames())) <= 2
        except BagError:
            pass


FUZZ = settings(max_examples=25, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


def test_small_logs_read_intact(small_logs: dict[str, Path]) -> None:
    """The fuzz targets are valid logs to begin with."""
    for fmt, path in small_logs.items():
        frames, source = read(path)
        assert len(frames) == 2 and not source.skips, fmt
        assert frames[0].points.shape == (90, 3) and frames[0].image.shape == (12, 16, 3)


@pytest.mark.parametrize("fmt", bagkit.FORMATS)
@FUZZ
@given(where=st.floats(0.0, 1.0), nbytes=st.integers(1, 48), seed=st.integers(0, 2**16))
def test_fuzz_random_corruption(small_logs: dict[str, Path], fmt: str, where: float,
                                nbytes: int, seed: int) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = copy_log(small_logs[fmt], Path(tmp))
        size = bagkit.storage_file(path).stat().st_size
        nbytes = min(nbytes, size)
        bagkit.corrupt(path, min(int(where * size), size - nbytes), nbytes, seed)
        fuzz_read(path)


@pytest.mark.parametrize("fmt", bagkit.FORMATS)
@settings(FUZZ, max_examples=10)
@given(keep=st.floats(0.0, 1.0))
def test_fuzz_random_truncation(small_logs: dict[str, Path], fmt: str, keep: float) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = copy_log(small_logs[fmt], Path(tmp))
        bagkit.truncate(path, keep)
        fuzz_read(path)


# -- 9. replay outputs --------------------------------------------------------------------------

def test_replay_writes_summary_costmap_and_mcap(logs: dict[str, Path], map_yaml: Path,
                                                tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = replay(logs["ros1"], out, map_yaml)
    assert sorted(p.name for p in out.iterdir()) == ["costmap.pgm", "costmap.yaml",
                                                     "summary.json", "travnav.mcap"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary == json.loads(json.dumps(result.summary))
    assert set(summary) == {"bag", "topics", "frames", "detections", "instruction", "start",
                            "goal", "goal_source", "path", "timings_ms", "wall_time_s",
                            "outputs"}
    assert summary["bag"] == str(logs["ros1"])
    assert summary["topics"] == TOPICS
    assert summary["frames"] == {"scans": N_FRAMES, "images": N_FRAMES, "used": N_FRAMES,
                                 "unjudged": 0, "skipped": {}, "skip_examples": {}}
    assert summary["detections"] == "recorded"
    assert [a["text"] for a in summary["instruction"]["applied"]] == ["go through the curtain"]
    assert summary["instruction"]["applied"][0]["stamp_ns"] == scan_stamp(0)
    assert (summary["goal"], summary["goal_source"]) == (list(GOAL), "topic")
    start = expected_world_lidar(scan_stamp(N_FRAMES - 1)) @ np.linalg.inv(
        pose_matrix(*T_BASE_LASER))
    np.testing.assert_allclose(summary["start"][:2], start[:2, 3], atol=1e-4)
    assert summary["path"]["found"] and summary["path"]["waypoints"] > 2
    assert summary["timings_ms"]["segment"]["n"] == N_FRAMES
    assert summary["outputs"] == ["costmap.pgm", "costmap.yaml", "travnav.mcap",
                                  "summary.json"]

    loaded = load_map(out / "costmap.yaml")
    assert loaded.data.shape == result.costmap.data.shape
    assert (loaded.origin_x, loaded.origin_y, loaded.resolution) == (-2.0, -2.0, 0.05)
    assert np.array_equal(loaded.data == LETHAL_OBSTACLE, result.costmap.data >= 253)

    with AnyReader([out / "travnav.mcap"], default_typestore=typestore()) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        assert {k: types.get(k) for k in ("/travnav/costmap", "/travnav/points",
                                          "/travnav/detections", "/tf_static", "/tf",
                                          "/travnav/plan")} == {
            "/travnav/costmap": "nav_msgs/msg/OccupancyGrid",
            "/travnav/points": "sensor_msgs/msg/PointCloud2",
            "/travnav/detections": "vision_msgs/msg/Detection2DArray",
            "/tf_static": "tf2_msgs/msg/TFMessage", "/tf": "tf2_msgs/msg/TFMessage",
            "/travnav/plan": "nav_msgs/msg/Path"}
        got: dict[str, list] = {}
        for conn, _t, raw in reader.messages():
            got.setdefault(conn.topic, []).append(reader.deserialize(raw, conn.msgtype))
    assert len(got["/travnav/points"]) == len(got["/travnav/detections"]) == N_FRAMES
    cloud = got["/travnav/points"][-1]
    fields = msgs.pointcloud2_fields(cloud)
    assert set(fields) == {"x", "y", "z", "traversable"}
    assert cloud.header.frame_id == "map"
    # Every curtain point (x < 2 m in the map) is traversable, the instruction says go
    # through it; the wall beyond stays an obstacle outside the curtain's box.
    trav = fields["traversable"] == 1
    curtain = fields["x"] < 2.0
    assert curtain.sum() >= 20 and trav[curtain].all()
    assert not trav[~curtain].all()
    dets = got["/travnav/detections"][0]
    assert [d.results[0].hypothesis.class_id for d in dets.detections] == ["curtain"]
    grid = got["/travnav/costmap"][-1]
    assert np.array_equal(np.asarray(grid.data),
                          msgs.OCCUPANCY_TABLE[result.costmap.data.reshape(-1)])
    static = got["/tf_static"][0]
    assert {t.child_frame_id for t in static.transforms} == {"odom", "laser", "camera_link",
                                                             OPTICAL}
    assert len(got["/tf"]) == N_FRAMES + 1
    plan = got["/travnav/plan"][-1]
    end = plan.poses[-1].pose.position
    assert math.hypot(end.x - GOAL[0], end.y - GOAL[1]) < 0.1


def test_replay_without_out_writes_nothing(logs: dict[str, Path], map_yaml: Path,
                                           tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                                           ) -> None:
    monkeypatch.chdir(tmp_path)
    result = replay(logs["sqlite3"], None, map_yaml)
    assert result.summary["frames"]["used"] == N_FRAMES and "outputs" not in result.summary
    assert list(tmp_path.iterdir()) == []


def test_replay_with_no_usable_frame_still_reports(logs: dict[str, Path], map_yaml: Path,
                                                   tmp_path: Path) -> None:
    """Nothing pairs (slop 5 ms, images 10 ms late): the static map is the costmap, the
    summary says why there is no path, and every output is written."""
    out = tmp_path / "out"
    result = replay(logs["mcap-file"], out, map_yaml, slop_s=0.005)
    assert result.summary["frames"] == {
        "scans": N_FRAMES, "images": N_FRAMES, "used": 0, "unjudged": 0,
        "skipped": {"unmatched_image": N_FRAMES, "unmatched_scan": N_FRAMES},
        "skip_examples": {}}
    assert result.plan is None and result.start is None
    assert result.summary["path"] == {"found": False, "reason": "no start pose or no goal"}
    assert np.array_equal(result.costmap.data, load_map(map_yaml).data)
    assert sorted(p.name for p in out.iterdir()) == ["costmap.pgm", "costmap.yaml",
                                                     "summary.json", "travnav.mcap"]


@pytest.mark.parametrize("previous", [False, True])
def test_exception_mid_replay_leaves_no_outputs(logs: dict[str, Path], map_yaml: Path,
                                                tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                previous: bool) -> None:
    """Navigator.process raising on frame 3: nothing new or partial in the out dir (a previous
    run's outputs stay byte for byte)."""
    out = tmp_path / "out"
    before: dict[str, bytes] = {}
    if previous:
        replay(logs["mcap"], out, map_yaml)
        before = {p.name: p.read_bytes() for p in out.iterdir()}
        assert len(before) == 4
    calls = []
    original = Navigator.process

    def flaky(self: Navigator, frame: Frame) -> object:
        calls.append(frame.stamp_ns)
        if len(calls) == 3:
            raise RuntimeError("navigator blew up on frame 3")
        return original(self, frame)

    monkeypatch.setattr(Navigator, "process", flaky)
    with pytest.raises(RuntimeError, match="frame 3"):
        replay(logs["mcap"], out, map_yaml)
    assert len(calls) == 3
    after = {p.name: p.read_bytes() for p in out.iterdir()}
    assert after == before
