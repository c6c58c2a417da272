"""McapSink writes ROS 2 MCAP files that rosbags, the mcap reader and mcap_ros2 all decode."""

from __future__ import annotations

import gc
from pathlib import Path

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader
from rosbags.interfaces import QosDurability, QosReliability

import bagkit
from travnav.errors import InputError, MessageError, TravnavError
from travnav.io.mcap_sink import McapSink, qos_profiles_yaml
from travnav.io.typestore import msg_class, typestore

T0 = 1_700_000_000 * 10**9
SEP = "=" * 80


def all_messages() -> list[tuple[str, str, int, object, bool]]:
    """The bagkit sample plus OccupancyGrid (latched /map), PointCloud2 and Path."""
    grid = np.array([[0, 100, -1], [50, 0, 0]], dtype=np.int8)
    xyz = np.array([[1.0, 2.0, 3.0], [-0.5, 0.25, 0.0]], dtype=np.float32)
    extra = [
        ("/map", "nav_msgs/msg/OccupancyGrid", T0 + 10**8, bagkit.occupancy_grid(T0, grid)),
        ("/points", "sensor_msgs/msg/PointCloud2", T0 + 2 * 10**8,
         bagkit.point_cloud(T0 + 2 * 10**8, xyz)),
        ("/plan", "nav_msgs/msg/Path", T0 + 3 * 10**8,
         bagkit.path(T0 + 3 * 10**8, [(0.0, 0.0), (1.0, 0.5), (2.0, 1.0)])),
    ]
    latched = {"/tf_static", "/map"}
    return [(t, ty, s, m, t in latched) for t, ty, s, m in bagkit.sample_messages(T0) + extra]


def write_all(path: Path, compression: str = "zstd") -> list[tuple[str, str, int, object, bool]]:
    """Write :func:`all_messages` to ``path`` through one sink; return what was written."""
    msgs = all_messages()
    with McapSink(path, compression=compression) as sink:
        for topic, _, stamp, msg, latched in msgs:
            sink.write(topic, msg, stamp, latched=latched)
    return msgs


def string(text: str) -> object:
    """A ``std_msgs/msg/String``."""
    return msg_class("std_msgs/msg/String")(data=text)


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_round_trip_through_anyreader(tmp_path: Path, compression: str) -> None:
    """Every message type reads back through rosbags with the same topic, type, stamp, value."""
    out = tmp_path / "run.mcap"
    msgs = write_all(out, compression)
    with AnyReader([out], default_typestore=typestore()) as reader:
        back = [(c.topic, c.msgtype, t, reader.deserialize(raw, c.msgtype))
                for c, t, raw in reader.messages()]
    want = sorted(msgs, key=lambda m: m[2])
    assert [b[:3] for b in back] == [m[:3] for m in want]
    for (topic, _, stamp, got), (_, _, _, expected, _) in zip(back, want, strict=True):
        bagkit.assert_msg_equal(got, expected, f"{topic}@{stamp}")
    grid = next(b[3] for b in back if b[0] == "/map")
    assert grid.data.tolist() == [0, 100, -1, 50, 0, 0]


@pytest.mark.parametrize("compression", ["zstd", "lz4", "none"])
def test_mcap_reader_sees_ros2_profile_schemas_channels(tmp_path: Path, compression: str) -> None:
    """Header, schemas, channels, statistics and chunk compression as rosbag2 writes them."""
    out = tmp_path / "run.mcap"
    msgs = write_all(out, compression)
    with out.open("rb") as fh:
        reader = make_reader(fh)
        header = reader.get_header()
        summary = reader.get_summary()
        logged = [(ch.topic, m.log_time) for _, ch, m in reader.iter_messages()]
    assert header.profile == "ros2"
    assert header.library.startswith("travnav/")
    assert summary is not None
    types = {m[1] for m in msgs}
    assert {s.name for s in summary.schemas.values()} == types
    assert len(summary.schemas) == len(types)  # /tf and /tf_static share one schema
    for schema in summary.schemas.values():
        assert schema.encoding == "ros2msg"
        text = schema.data.decode()
        assert text == typestore().generate_msgdef(schema.name, ros_version=2)[0]
    by_topic = {ch.topic: ch for ch in summary.channels.values()}
    assert set(by_topic) == {m[0] for m in msgs}
    for topic, ch in by_topic.items():
        assert ch.message_encoding == "cdr"
        assert summary.schemas[ch.schema_id].name == next(m[1] for m in msgs if m[0] == topic)
        assert ch.metadata["topic_type_hash"].startswith("RIHS01_")
        assert "offered_qos_profiles" in ch.metadata
    counts = {ch.topic: summary.statistics.channel_message_counts[cid]
              for cid, ch in summary.channels.items()}
    assert counts["/scan"] == 2 and counts["/map"] == 1
    assert summary.statistics.message_count == len(msgs)
    assert summary.statistics.message_start_time == min(m[2] for m in msgs)
    assert summary.statistics.message_end_time == max(m[2] for m in msgs)
    assert logged == sorted(((m[0], m[2]) for m in msgs), key=lambda x: x[1])
    assert summary.chunk_indexes
    assert {c.compression for c in summary.chunk_indexes} == {
        {"zstd": "zstd", "lz4": "lz4", "none": ""}[compression]}


def test_schema_text_is_rosbag2_ros2msg(tmp_path: Path) -> None:
    """Dependencies follow 80 '=' and 'MSG: pkg/Type'; a header stamp is builtin_interfaces."""
    out = tmp_path / "scan.mcap"
    with McapSink(out) as sink:
        sink.write("/scan", bagkit.laser_scan(T0), T0)
    with out.open("rb") as fh:
        summary = make_reader(fh).get_summary()
    assert summary is not None
    text = next(iter(summary.schemas.values())).data.decode()
    blocks = text.split(SEP + "\n")
    assert blocks[0].startswith("std_msgs/Header header\n")
    assert [b.splitlines()[0] for b in blocks[1:]] == ["MSG: std_msgs/Header",
                                                       "MSG: builtin_interfaces/Time"]
    assert "builtin_interfaces/Time stamp\nstring frame_id" in blocks[1]
    assert "seq" not in text


def test_third_party_mcap_ros2_decoder(tmp_path: Path) -> None:
    """Foxglove's Python decoder (mcap_ros2) parses our schemas and decodes every message."""
    decoder = pytest.importorskip("mcap_ros2.decoder")
    out = tmp_path / "run.mcap"
    msgs = write_all(out)
    with out.open("rb") as fh:
        reader = make_reader(fh, decoder_factories=[decoder.DecoderFactory()])
        decoded = {}
        for _, channel, message, obj in reader.iter_decoded_messages():
            decoded.setdefault(channel.topic, []).append((message.log_time, obj))
    assert sum(len(v) for v in decoded.values()) == len(msgs)
    scan = decoded["/scan"][1][1]
    assert scan.header.stamp.sec == 1_700_000_000
    assert scan.ranges[0] == 0.5 and scan.ranges[2] == 3.25
    det = decoded["/detections"][0][1]
    assert [d.results[0].hypothesis.class_id for d in det.detections] == ["curtain", "chair"]
    assert det.detections[1].bbox.center.position.y == 20.25
    grid = decoded["/map"][0][1]
    assert (grid.info.width, grid.info.height) == (3, 2)
    assert list(grid.data) == [0, 100, -1, 50, 0, 0]
    cloud = decoded["/points"][0][1]
    pts = np.frombuffer(bytes(cloud.data), dtype="<f4").reshape(-1, 3)
    assert pts.tolist() == [[1.0, 2.0, 3.0], [-0.5, 0.25, 0.0]]
    plan = decoded["/plan"][0][1]
    assert [p.pose.position.x for p in plan.poses] == [0.0, 1.0, 2.0]
    tf_static = decoded["/tf_static"][0][1]
    assert [t.child_frame_id for t in tf_static.transforms] == ["laser", "camera"]


def test_latched_topics_offer_transient_local(tmp_path: Path) -> None:
    """latched=True writes transient-local QoS in rosbag2's YAML; other topics are volatile."""
    out = tmp_path / "run.mcap"
    write_all(out)
    with AnyReader([out], default_typestore=typestore()) as reader:
        qos = {c.topic: c.ext.offered_qos_profiles for c in reader.connections}
    for topic in ("/tf_static", "/map"):
        assert [q.durability for q in qos[topic]] == [QosDurability.TRANSIENT_LOCAL]
    for topic in ("/tf", "/scan", "/chatter"):
        assert [q.durability for q in qos[topic]] == [QosDurability.VOLATILE]
    assert {q[0].reliability for q in qos.values()} == {QosReliability.RELIABLE}
    parsed = yaml.safe_load(qos_profiles_yaml(latched=True))
    assert parsed == [{
        "history": 1, "depth": 1, "reliability": 1, "durability": 1,
        "deadline": {"sec": 9223372036, "nsec": 854775807},
        "lifespan": {"sec": 9223372036, "nsec": 854775807},
        "liveliness": 1,
        "liveliness_lease_duration": {"sec": 9223372036, "nsec": 854775807},
        "avoid_ros_namespace_conventions": False}]
    assert yaml.safe_load(qos_profiles_yaml(latched=False))[0]["durability"] == 2


def test_exception_inside_with_keeps_older_file_and_leaves_no_partial(tmp_path: Path) -> None:
    """A failure mid-write deletes the partial file and leaves the previous output intact."""
    out = tmp_path / "travnav.mcap"
    out.write_bytes(b"previous run")
    with pytest.raises(RuntimeError, match="boom"), McapSink(out) as sink:
        sink.write("/chatter", string("half"), T0)
        partials = list(tmp_path.glob(".travnav.mcap.partial-*"))
        assert len(partials) == 1
        assert not out.read_bytes().startswith(b"\x89MCAP")
        raise RuntimeError("boom")
    assert out.read_bytes() == b"previous run"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["travnav.mcap"]


def test_exception_without_older_file_leaves_nothing(tmp_path: Path) -> None:
    """A failed first write (bad stamp) inside ``with`` leaves no file at all."""
    out = tmp_path / "new.mcap"
    with pytest.raises(MessageError), McapSink(out) as sink:
        sink.write("/chatter", string("x"), -5)
    assert list(tmp_path.iterdir()) == []


def test_clean_close_replaces_atomically(tmp_path: Path) -> None:
    """Until close the target keeps its old content; close swaps in the finished file."""
    out = tmp_path / "travnav.mcap"
    out.write_bytes(b"previous run")
    sink = McapSink(out, compression="none")
    sink.write("/chatter", string("new"), T0)
    assert out.read_bytes() == b"previous run"
    sink.close()
    sink.close()  # idempotent
    assert sink.closed
    assert out.read_bytes().startswith(b"\x89MCAP0\r\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["travnav.mcap"]
    with pytest.raises(TravnavError, match="closed"):
        sink.write("/chatter", string("late"), T0)


def test_abort_and_garbage_collection_remove_the_partial(tmp_path: Path) -> None:
    """abort() (idempotent) and a sink dropped without close both delete the partial file."""
    out = tmp_path / "a.mcap"
    sink = McapSink(out)
    sink.write("/chatter", string("x"), 1)
    sink.abort()
    sink.abort()
    assert list(tmp_path.iterdir()) == []
    forgotten = McapSink(tmp_path / "b.mcap")
    forgotten.write("/chatter", string("x"), 1)
    assert len(list(tmp_path.iterdir())) == 1
    del forgotten
    gc.collect()
    assert list(tmp_path.iterdir()) == []


def test_empty_sink_is_a_valid_mcap(tmp_path: Path) -> None:
    """A sink closed without messages still yields a readable MCAP."""
    out = tmp_path / "empty.mcap"
    with McapSink(out) as sink:
        assert sink.topics == {}
    with AnyReader([out], default_typestore=typestore()) as reader:
        assert list(reader.messages()) == []


def test_topics_property_counts_messages(tmp_path: Path) -> None:
    """``topics`` maps each topic to its type and message count."""
    with McapSink(tmp_path / "t.mcap") as sink:
        sink.write("/a", string("1"), 1)
        sink.write("/a", string("2"), 2)
        sink.write("/scan", bagkit.laser_scan(3), 3, typename="sensor_msgs/msg/LaserScan")
        assert sink.topics == {"/a": ("std_msgs/msg/String", 2),
                               "/scan": ("sensor_msgs/msg/LaserScan", 1)}


def test_type_conflicts_are_message_errors(tmp_path: Path) -> None:
    """A topic keeps its first type and latched flag; typename must agree with __msgtype__."""
    out = tmp_path / "t.mcap"
    with McapSink(out) as sink:
        sink.write("/a", string("1"), 1)
        with pytest.raises(MessageError, match="carries std_msgs/msg/String"):
            sink.write("/a", bagkit.laser_scan(2), 2)
        with pytest.raises(MessageError, match="does not match"):
            sink.write("/b", string("x"), 2, typename="sensor_msgs/msg/LaserScan")
        with pytest.raises(MessageError, match="latched"):
            sink.write("/a", string("1"), 3, latched=True)
        with pytest.raises(MessageError, match="unknown message type"):
            sink.write("/c", object(), 3, typename="nope_msgs/msg/Nothing")
        with pytest.raises(MessageError, match="__msgtype__"):
            sink.write("/c", object(), 3)
        with pytest.raises(MessageError, match="cannot serialise"):
            sink.write("/d", msg_class("std_msgs/msg/String")(data=5), 3)
        assert sink.topics == {"/a": ("std_msgs/msg/String", 1)}
    with AnyReader([out], default_typestore=typestore()) as reader:
        assert [c.topic for c in reader.connections] == ["/a"]
        assert len(list(reader.messages())) == 1


@pytest.mark.parametrize("stamp", [-1, 1.5, "10", None, True, 2**63])
def test_bad_stamps_are_refused(tmp_path: Path, stamp: object) -> None:
    """Negative, non-integer, bool and beyond-int64 stamps are MessageErrors."""
    with McapSink(tmp_path / "s.mcap") as sink:
        with pytest.raises(MessageError, match="stamp_ns"):
            sink.write("/a", string("x"), stamp)  # type: ignore[arg-type]
        assert sink.topics == {}


def test_numpy_int_stamps_and_out_of_order_messages(tmp_path: Path) -> None:
    """Integer-like stamps are accepted; out-of-order messages (across chunks) read sorted."""
    out = tmp_path / "o.mcap"
    stamps = [50, 10, 40, 20, 30, 0, 60]
    with McapSink(out, chunk_size=64) as sink:
        for s in stamps:
            sink.write("/a", string(str(s)), np.int64(s))
    with AnyReader([out], default_typestore=typestore()) as reader:
        back = [(t, reader.deserialize(raw, c.msgtype).data) for c, t, raw in reader.messages()]
    assert back == [(s, str(s)) for s in sorted(stamps)]
    with out.open("rb") as fh:
        reader = make_reader(fh)
        assert [m.log_time for _, _, m in reader.iter_messages()] == sorted(stamps)
        summary = reader.get_summary()
    assert summary is not None and len(summary.chunk_indexes) > 1


def test_bad_arguments_are_input_errors(tmp_path: Path) -> None:
    """Unknown compression, a missing directory or a directory target fail before writing."""
    with pytest.raises(InputError, match="compression"):
        McapSink(tmp_path / "x.mcap", compression="bz2")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="does not exist"):
        McapSink(tmp_path / "missing" / "x.mcap")
    with pytest.raises(InputError, match="directory"):
        McapSink(tmp_path)
    assert list(tmp_path.iterdir()) == []
