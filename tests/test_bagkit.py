"""The test-recording kit writes every format travnav reads, readable back through rosbags."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from rosbags.highlevel import AnyReader
from rosbags.interfaces import QosDurability

import bagkit
from travnav.io.typestore import typestore

NAMES = {"ros1": "rec.bag", "sqlite3": "rec", "mcap": "rec", "mcap-file": "rec.mcap"}


def _write(tmp_path: Path, fmt: str, messages: list[bagkit.BagMessage] | None = None) -> Path:
    """Write ``messages`` (default: the bagkit sample) as ``fmt`` under ``tmp_path``."""
    messages = bagkit.sample_messages() if messages is None else messages
    return bagkit.write_bag(tmp_path / NAMES[fmt], fmt, messages)


@pytest.mark.parametrize("fmt", bagkit.FORMATS)
def test_round_trip_topics_types_stamps_values(tmp_path: Path, fmt: str) -> None:
    """Each format reads back with the same topics, types, stamps and field values."""
    written = bagkit.sample_messages()
    rec = _write(tmp_path, fmt, written)
    with AnyReader([rec], default_typestore=typestore()) as reader:
        assert {t: i.msgtype for t, i in reader.topics.items()} == {
            "/tf_static": "tf2_msgs/msg/TFMessage", "/tf": "tf2_msgs/msg/TFMessage",
            "/chatter": "std_msgs/msg/String", "/scan": "sensor_msgs/msg/LaserScan",
            "/detections": "vision_msgs/msg/Detection2DArray"}
        assert {t: i.msgcount for t, i in reader.topics.items()}["/scan"] == 2
    back = bagkit.read_bag(rec)
    assert [m[:3] for m in back] == [m[:3] for m in written]
    for (topic, _, stamp, got), (_, _, _, want) in zip(back, written, strict=True):
        bagkit.assert_msg_equal(got, want, f"{fmt}{topic}@{stamp}")
    det = next(m[3] for m in back if m[0] == "/detections")
    assert [d.results[0].hypothesis.class_id for d in det.detections] == ["curtain", "chair"]
    scan = next(m[3] for m in back if m[0] == "/scan")
    assert np.isinf(scan.ranges[-1])


def test_ros1_bag_uses_ros1_layout(tmp_path: Path) -> None:
    """The ROS 1 bag holds ROS 1 definitions: headers with seq=0, ``time`` stamps, latching."""
    rec = _write(tmp_path, "ros1")
    with AnyReader([rec], default_typestore=typestore()) as reader:
        conns = {c.topic: c for c in reader.connections}
        scan_def = conns["/scan"].msgdef.data
        assert "uint32 seq\ntime stamp" in scan_def
        assert conns["/tf_static"].ext.latching == 1
        assert conns["/scan"].ext.latching == 0
    scan = next(m[3] for m in bagkit.read_bag(rec) if m[0] == "/scan")
    assert scan.header.seq == 0
    assert (scan.header.stamp.sec, scan.header.stamp.nanosec) == (1_700_000_000, 20_000_000)


def test_to_ros1_adds_seq_and_keeps_stamp() -> None:
    """The converter maps a ROS 2 header to ROS 1 (seq=0) without touching the stamp."""
    msg = bagkit.laser_scan(1_500_000_123)
    ros1 = bagkit.to_ros1(msg, "sensor_msgs/msg/LaserScan")
    assert ros1.header.seq == 0
    assert (ros1.header.stamp.sec, ros1.header.stamp.nanosec) == (1, 500_000_123)
    bagkit.assert_msg_equal(ros1, msg)


@pytest.mark.parametrize("fmt", ["sqlite3", "mcap", "mcap-file"])
def test_ros2_formats_mark_latched_topics_transient_local(tmp_path: Path, fmt: str) -> None:
    """rosbag2 recordings offer transient-local QoS on /tf_static, volatile elsewhere."""
    rec = _write(tmp_path, fmt)
    with AnyReader([rec], default_typestore=typestore()) as reader:
        qos = {c.topic: c.ext.offered_qos_profiles[0].durability for c in reader.connections}
    assert qos["/tf_static"] == QosDurability.TRANSIENT_LOCAL
    assert qos["/scan"] == QosDurability.VOLATILE


@pytest.mark.parametrize("fmt", bagkit.FORMATS)
def test_out_of_order_input_reads_back_in_time_order(tmp_path: Path, fmt: str) -> None:
    """Messages handed over slightly out of order come back sorted by stamp."""
    stamps = [30, 10, 20, 15]
    msgs = [("/chatter", "std_msgs/msg/String", s, bagkit.string(str(s))) for s in stamps]
    back = bagkit.read_bag(_write(tmp_path, fmt, msgs))
    assert [m[2] for m in back] == sorted(stamps)
    assert [m[3].data for m in back] == [str(s) for s in sorted(stamps)]


@pytest.mark.parametrize(("fmt", "suffix"), [("ros1", ".bag"), ("sqlite3", ".db3"),
                                             ("mcap", ".mcap"), ("mcap-file", ".mcap")])
def test_storage_file_and_truncate(tmp_path: Path, fmt: str, suffix: str) -> None:
    """truncate cuts the one storage file of the bag to the asked fraction."""
    rec = _write(tmp_path, fmt)
    target = bagkit.storage_file(rec)
    assert target.suffix == suffix
    size = target.stat().st_size
    assert bagkit.truncate(rec, 0.5) == target
    assert target.stat().st_size == size // 2
    with pytest.raises(ValueError, match="keep_fraction"):
        bagkit.truncate(rec, 1.5)


def test_corrupt_changes_exactly_the_range_reproducibly(tmp_path: Path) -> None:
    """corrupt flips every byte of the range, nothing else, the same way for the same seed."""
    a = bagkit.write_bag(tmp_path / "a.mcap", "mcap-file", bagkit.sample_messages())
    b = bagkit.write_bag(tmp_path / "b.mcap", "mcap-file", bagkit.sample_messages())
    before = a.read_bytes()
    bagkit.corrupt(a, 100, 16, seed=7)
    bagkit.corrupt(b, 100, 16, seed=7)
    after = a.read_bytes()
    assert after == b.read_bytes()
    assert len(after) == len(before)
    diff = [i for i, (x, y) in enumerate(zip(before, after, strict=True)) if x != y]
    assert diff == list(range(100, 116))
    bagkit.corrupt(a, -8, 8, seed=1)
    assert a.read_bytes()[-8:] != after[-8:]
    with pytest.raises(ValueError, match="out of range"):
        bagkit.corrupt(a, len(after) - 4, 8, seed=1)


def test_write_bag_refuses_bad_requests(tmp_path: Path) -> None:
    """Unknown formats, wrong suffixes and existing targets are refused."""
    msgs = bagkit.sample_messages()[:1]
    with pytest.raises(ValueError, match="unknown bag format"):
        bagkit.write_bag(tmp_path / "x", "rosbag3", msgs)
    with pytest.raises(ValueError, match=r"\*\.bag"):
        bagkit.write_bag(tmp_path / "x.db3", "ros1", msgs)
    (tmp_path / "taken.mcap").write_bytes(b"old")
    with pytest.raises(FileExistsError):
        bagkit.write_bag(tmp_path / "taken.mcap", "mcap-file", msgs)
    assert (tmp_path / "taken.mcap").read_bytes() == b"old"


def test_assert_msg_equal_catches_differences() -> None:
    """The comparison helper notices a changed value deep inside a message."""
    a = bagkit.detections(5, [("door", 0.5, 1.0, 2.0, 3.0, 4.0)])
    b = bagkit.detections(5, [("door", 0.5, 1.0, 2.0, 3.0, 4.5)])
    bagkit.assert_msg_equal(a, a)
    with pytest.raises(AssertionError, match="size_y"):
        bagkit.assert_msg_equal(b, a)
