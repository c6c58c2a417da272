"""The node's logic without DDS (travnav.ros.core, params, interfaces): fed recorded messages
it builds `travnav bag`'s costmap; bad input is counted per topic and cause and logged once;
the params YAML and the interface package sources are what ROS expects. No rclpy needed."""

from __future__ import annotations

import json
import re
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from travnav.costmap import Costmap2D, save_map
from travnav.costmap.cost_values import LETHAL_OBSTACLE, NO_INFORMATION
from travnav.errors import ConfigError, MessageError
from travnav.instruction import get_parser
from travnav.io import msgs
from travnav.io.bag import BagOptions
from travnav.io.replay import ReplayConfig, replay_bag
from travnav.io.typestore import typestore
from travnav.planning import PlannerConfig
from travnav.ros.core import NodeCore, cause_of, occupancy_grid_to_costmap
from travnav.ros.params import (
    NodeParams,
    flat_defaults,
    from_flat,
    params_yaml,
    read_params_yaml,
    static_transform_matrix,
)
from travnav.ros.testing import bad_messages
from travnav.segmentation import SegmentationOptions
from travnav.sim.loop import costmap_config, parse_instruction_text, run_scenario, sim_detector
from travnav.sim.record import SimRecorder
from travnav.sim.scenario import load_scenario, scenario_path
from travnav.sim.static_map import static_map_for

STEPS = 12


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("rec")
    sc = load_scenario(scenario_path("hospital_ward"))
    rec = SimRecorder(tmp / "hw.mcap")
    run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                 detector=sim_detector(sc), max_steps=STEPS,
                 segmentation_options=SegmentationOptions(), recorder=rec)
    rec.close()
    save_map(static_map_for(sc), tmp / "map.yaml")
    return sc, tmp / "hw.mcap", tmp / "map.yaml"


def _messages(path: Path) -> list[tuple[str, object]]:
    from rosbags.highlevel import AnyReader

    out = []
    with AnyReader([path], default_typestore=typestore()) as reader:
        for conn, _t, raw in reader.messages():
            out.append((conn.topic, reader.deserialize(raw, conn.msgtype)))
    return out


class _Sink:
    def __init__(self) -> None:
        self.out: list[tuple[str, object]] = []
        self.logs: list[tuple[str, str]] = []

    def publish(self, name: str, msg: object) -> None:
        self.out.append((name, msg))

    def log(self, level: str, text: str) -> None:
        self.logs.append((level, text))


def _core(sc, map_yaml: Path | None, **extra) -> tuple[NodeCore, _Sink]:
    from travnav.ros.sim_bridge import scenario_params

    values = {**scenario_params(sc), "tf_timeout_s": 2.0, "detections_timeout_s": 2.0, **extra}
    if map_yaml is not None:
        values["map_yaml"] = str(map_yaml)
    sink = _Sink()
    core = NodeCore(from_flat(values), sink.publish, sink.log)
    core.start()
    return core, sink


def _feed(core: NodeCore, topic: str, msg: object) -> None:
    handlers = {"/tf_static": lambda m: core.on_tf(m, static=True),
                "/tf": lambda m: core.on_tf(m, static=False), "/scan": core.on_scan,
                "/camera/color/image_raw": core.on_image,
                "/camera/color/camera_info": core.on_camera_info,
                "/detections": core.on_detections, "/instruction": core.on_instruction,
                "/goal_pose": core.on_goal}
    handlers[topic](msg)


def _drain(core: NodeCore, timeout_s: float = 20.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not core.idle():
        assert time.monotonic() < deadline, "the worker did not finish"
        time.sleep(0.01)


def test_core_fed_a_recording_builds_the_replays_costmap(recording):
    sc, bag, map_yaml = recording
    cfg = ReplayConfig(bag=BagOptions(), costmap=costmap_config(sc, action_aware=True),
                       segmentation=SegmentationOptions(),
                       planner=PlannerConfig(goal_tolerance=sc.goal.tolerance),
                       map_yaml=map_yaml)
    expected = replay_bag(bag, cfg, detector=None, parser=get_parser("rules"))
    core, sink = _core(sc, map_yaml)
    try:
        for topic, msg in _messages(bag):
            _feed(core, topic, msg)
        _drain(core)
        assert core.counts["frames"] == expected.summary["frames"]["used"] == STEPS
        assert dict(core.bad) == {}
        np.testing.assert_array_equal(core.nav.costmap.costmap.data, expected.costmap.data)
        outputs = core.costmap_outputs()
        assert [n for n, _ in outputs] == ["costmap"]  # a whole map by default ...
        assert core.costmap_outputs() == []  # ... and only when it changed
        grid = outputs[0][1]
        np.testing.assert_array_equal(
            grid.data, msgs.costmap_to_occupancy_grid(expected.costmap, 0).data)
        assert core.last_plan is not None and expected.plan is not None
        np.testing.assert_array_equal(core.last_plan.waypoints, expected.plan.waypoints)
        names = {n for n, _ in sink.out}
        assert {"points", "plan", "plan_status", "landmarks", "markers",
                "annotated_image"} <= names
        landmarks = json.loads(next(m for n, m in sink.out if n == "landmarks").data)
        assert landmarks["prompts"][0] == "orange wooden wall"
        img = next(m for n, m in sink.out if n == "annotated_image")
        assert (img.width, img.height, img.encoding) == (sc.sensors.camera.width,
                                                         sc.sensors.camera.height, "rgb8")
        cloud = next(m for n, m in sink.out if n == "points")
        assert "traversable" in msgs.pointcloud2_fields(cloud)
    finally:
        core.close()


def test_a_new_instruction_replaces_the_old_and_forgets_what_it_cleared(recording):
    sc, bag, map_yaml = recording
    core, sink = _core(sc, map_yaml)
    try:
        for topic, msg in _messages(bag):
            _feed(core, topic, msg)
        _drain(core)
        assert core.nav.costmap.cleared.any()
        from travnav.io.typestore import msg_class

        core.on_instruction(msg_class("std_msgs/msg/String")(data="Avoid the orange wooden "
                                                                   "wall"))
        _drain(core)
        assert not core.nav.costmap.cleared.any()
        assert next((lm.name, lm.traversable) for lm in core.nav.parse.landmarks) == \
            ("orange wooden wall", False)
        docs = [json.loads(m.data) for n, m in sink.out if n == "landmarks"]
        assert docs[-1]["text"] == "Avoid the orange wooden wall"
    finally:
        core.close()


def test_bad_input_on_every_topic_is_counted_per_cause_and_logged_once(recording):
    sc, bag, _map = recording
    msgs_ = _messages(bag)
    good = {"scan": next(m for t, m in msgs_ if t == "/scan"),
            "image": next(m for t, m in msgs_ if t == "/camera/color/image_raw"),
            "camera_info": next(m for t, m in msgs_ if t == "/camera/color/camera_info"),
            "tf": next(m for t, m in msgs_ if t == "/tf"),
            "detections": next(m for t, m in msgs_ if t == "/detections")}
    p = NodeParams()
    topics = {"scan": p.scan_topic, "image": p.image_topic,
              "camera_info": p.camera_info_topic, "tf": p.tf_topic,
              "tf_static": p.tf_static_topic, "map": p.map_topic,
              "instruction": p.instruction_topic, "goal": p.goal_topic,
              "detections": p.detections_topic, "contact": p.contact_topic}
    core, sink = _core(sc, None)
    handlers = {p.scan_topic: core.on_scan, p.image_topic: core.on_image,
                p.camera_info_topic: core.on_camera_info,
                p.tf_topic: lambda m: core.on_tf(m, static=False),
                p.tf_static_topic: lambda m: core.on_tf(m, static=True),
                p.map_topic: core.on_map, p.goal_topic: core.on_goal,
                p.detections_topic: core.on_detections, p.instruction_topic: core.on_instruction,
                p.contact_topic: core.on_contact}
    try:
        bad = [b for b in bad_messages(topics, good) if not isinstance(b[2], bytes)]
        for _ in range(2):
            for topic, _typ, msg in bad:
                handlers[topic](msg)
        _drain(core)
        seen = {t for t, _c in core.bad}
        assert seen >= {p.scan_topic, p.image_topic, p.camera_info_topic, p.tf_topic,
                        p.tf_static_topic, p.map_topic, p.goal_topic, p.detections_topic,
                        p.contact_topic}
        causes = {c for _t, c in core.bad}
        assert {"nan_ranges", "encoding:bayer_rggb8", "unset_stamp", "tf_invalid",
                "goal_frame:odom", "goal_not_finite", "no_finite_point"} <= causes
        assert any(c.endswith("range_max") for c in causes)
        assert any("info.width" in c for c in causes)
        assert all(n == 2 for n in core.bad.values()), dict(core.bad)
        warned = [text for level, text in sink.logs if level == "warn"]
        assert len(warned) == len(core.bad)  # once per (topic, cause), though sent twice
        for topic, cause in core.bad:
            assert sum(w.startswith(f"{topic}: ") and f"({cause})" in w for w in warned) == 1
        assert core.nav is None and core.goal is None  # nothing bad was taken in
    finally:
        core.close()


def test_stale_and_future_transforms_are_counted_not_fatal(recording):
    sc, bag, map_yaml = recording
    msgs_ = _messages(bag)
    core, _sink = _core(sc, map_yaml, tf_timeout_s=0.2)
    try:
        for topic, msg in msgs_:
            if topic in ("/tf_static", "/camera/color/camera_info"):
                _feed(core, topic, msg)
        scan = next(m for t, m in msgs_ if t == "/scan")
        image = next(m for t, m in msgs_ if t == "/camera/color/image_raw")
        tf = next(m for t, m in msgs_ if t == "/tf")
        core.on_tf(tf, static=False)
        old = msgs.ns_to_stamp(msgs.stamp_to_ns(scan.header.stamp) - 200_000_000)
        core.on_scan(replace(scan, header=replace(scan.header, stamp=old)))
        core.on_image(replace(image, header=replace(image.header, stamp=old)))
        _drain(core)
        assert core.bad[(NodeParams().scan_topic, "tf_too_old")] == 1
        later = msgs.ns_to_stamp(msgs.stamp_to_ns(scan.header.stamp) + 10**9)
        core.on_scan(replace(scan, header=replace(scan.header, stamp=later)))
        core.on_image(replace(image, header=replace(image.header, stamp=later)))
        _drain(core)
        assert core.bad[(NodeParams().scan_topic, "tf_in_future")] == 1
        assert core.counts["frames"] == 0
    finally:
        core.close()


# -- messages -------------------------------------------------------------------------------

def test_occupancy_grid_reads_back_what_costmap_to_occupancy_grid_wrote():
    data = np.zeros((4, 5), np.uint8)
    data[1, 2] = LETHAL_OBSTACLE
    data[3, 4] = NO_INFORMATION
    cm = Costmap2D(data, 0.1, -1.0, 2.0)
    back = occupancy_grid_to_costmap(msgs.costmap_to_occupancy_grid(cm, 5, "map"))
    np.testing.assert_array_equal(back.data, data)
    assert (back.resolution, back.origin_x, back.origin_y) == pytest.approx((0.1, -1.0, 2.0))


@settings(max_examples=60, deadline=None)
@given(w=st.integers(-2, 6), h=st.integers(-2, 6), n=st.integers(0, 40),
       res=st.floats(allow_nan=True, allow_infinity=True), qz=st.floats(-1, 1))
@example(w=1, h=1, n=1, res=1001.0, qz=0.0)  # beyond Costmap2D's cell sizes: a MessageError
@example(w=1, h=1, n=1, res=1e-5, qz=0.0)
def test_occupancy_grid_reader_refuses_malformed_maps_with_a_message_error(w, h, n, res, qz):
    cm = Costmap2D(np.zeros((2, 2), np.uint8), 0.05)
    msg = msgs.costmap_to_occupancy_grid(cm, 1, "map")
    info = replace(msg.info, width=w, height=h, resolution=res,
                   origin=replace(msg.info.origin, orientation=replace(
                       msg.info.origin.orientation, z=qz)))
    msg = replace(msg, info=info, data=np.zeros(n, np.int8))
    try:
        grid = occupancy_grid_to_costmap(msg)
    except MessageError as exc:
        assert "nav_msgs/OccupancyGrid" in str(exc)
    else:
        assert grid.data.shape == (h, w) and w * h == n > 0


def test_cause_of_names_the_field_or_the_transform_reason():
    from travnav.errors import TransformError

    assert cause_of(TransformError("x", reason="too_old")) == "tf_too_old"
    assert cause_of(MessageError("sensor_msgs/Image: field 'step': 1 is smaller")) == \
        "MessageError:step"
    assert cause_of(MessageError("vision_msgs/X: field 'detections[3].bbox.size_x': -1")) == \
        "MessageError:detections[].bbox.size_x"


# -- parameters ------------------------------------------------------------------------------

def test_params_yaml_round_trips_and_bad_values_name_the_parameter(tmp_path):
    values = {"scan_topic": "/front/scan", "costmap.robot_radius": 0.3,
              "costmap.action_aware": False, "goal": [1.0, 2.0],
              "static_transforms": ["base_link laser 0.1 0 0.2 0 0 0"]}
    path = tmp_path / "p.yaml"
    path.write_text(params_yaml(values))
    flat = read_params_yaml(path)
    assert flat == values
    p = from_flat({**flat_defaults(), **flat})
    assert p.scan_topic == "/front/scan" and p.costmap.robot_radius == 0.3
    assert p.costmap.action_aware is False and p.goal == (1.0, 2.0)
    parent, child, T = static_transform_matrix(p.static_transforms[0])
    assert (parent, child) == ("base_link", "laser")
    np.testing.assert_allclose(T[:3, 3], [0.1, 0.0, 0.2])
    with pytest.raises(ConfigError, match=r"costmap\.robot_radius"):
        from_flat({"costmap.robot_radius": -1.0})
    with pytest.raises(ConfigError, match="scan_type"):
        from_flat({"scan_type": "sonar"})
    with pytest.raises(ConfigError, match="goal"):
        from_flat({"goal": [1.0]})
    with pytest.raises(ConfigError, match="static_transforms"):
        from_flat({"static_transforms": ["a b 1 2"]})
    with pytest.raises(ConfigError, match="unknown_key"):
        from_flat({"unknown_key": 1})
    bad = tmp_path / "bad.yaml"
    bad.write_text("travnav: [1, 2]\n")
    with pytest.raises(ConfigError, match="ros__parameters"):
        read_params_yaml(bad)


def test_default_params_equal_travnav_bags_defaults():
    from travnav.costmap import CostmapConfig
    from travnav.instruction.types import DEFAULT_AVOID

    p = NodeParams()
    assert p.costmap == CostmapConfig() and p.avoid == DEFAULT_AVOID
    assert (p.world_frame, p.base_frame, p.scan_topic, p.image_topic, p.camera_info_topic) == \
        ("map", "base_link", "/scan", "/camera/color/image_raw", "/camera/color/camera_info")
    assert p.slop_s == BagOptions().slop_s and p.use_masks is False


# -- interfaces ------------------------------------------------------------------------------

def test_interface_sources_are_rosidl_packages(tmp_path):
    from travnav.ros.interfaces import PACKAGES, write_sources

    pkgs = write_sources(tmp_path)
    assert sorted(p.name for p in pkgs) == sorted(PACKAGES)
    for pkg in pkgs:
        xml = (pkg / "package.xml").read_text()
        assert "<member_of_group>rosidl_interface_packages</member_of_group>" in xml
        cmake = (pkg / "CMakeLists.txt").read_text()
        assert "rosidl_generate_interfaces" in cmake and "/opt/python/" in cmake
    assert (tmp_path / "tf2_msgs" / "msg" / "TFMessage.msg").read_text().strip() == \
        "geometry_msgs/TransformStamped[] transforms"
    # the definitions are the ones rosbags hashes as upstream Jazzy's
    store = typestore()
    assert store.hash_rihs01("tf2_msgs/msg/TFMessage") == \
        "RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087"


class _BlockedDetector:
    """A detector that answers only when released (a slow VLM)."""

    def __init__(self) -> None:
        import threading

        self.release = threading.Event()
        self.calls = 0

    def detect(self, image, prompts):
        self.calls += 1
        self.release.wait(30.0)
        return []


def test_sensor_callbacks_and_the_worker_never_wait_for_an_in_process_detector(recording):
    """With a detector in the node (async runner): while it is stuck, callbacks return and
    every scan still reaches the costmap as pending evidence; released, its results land."""
    sc, bag, map_yaml = recording
    from travnav.ros.sim_bridge import scenario_params

    det = _BlockedDetector()
    sink = _Sink()
    core = NodeCore(from_flat({**scenario_params(sc), "map_yaml": str(map_yaml),
                               "detector": "owlv2", "tf_timeout_s": 2.0}),
                    sink.publish, sink.log, detector=det)
    core.start()
    try:
        assert core.nav is not None and core.nav.async_detection
        for topic, msg in _messages(bag):
            if topic != "/detections":
                _feed(core, topic, msg)
        _drain(core)  # the worker finished every frame though no detection came back
        assert core.counts["frames"] == STEPS and det.calls >= 1
        assert core.nav.async_stats is not None and core.nav.async_stats.applied == 0
        det.release.set()
        core.nav.drain(5.0)
        assert core.nav.async_stats.applied >= 1
    finally:
        det.release.set()
        core.close()


def _compressed(image) -> object:
    import io

    from PIL import Image

    from travnav.io.typestore import msg_class

    buf = io.BytesIO()
    Image.fromarray(msgs.image_to_rgb(image)).save(buf, format="PNG")
    return msg_class("sensor_msgs/msg/CompressedImage")(
        header=image.header, format="png", data=np.frombuffer(buf.getvalue(), np.uint8))


def test_compressed_images_and_pointcloud2_scans_are_taken(recording):
    """image_transport's CompressedImage (lossless PNG here, so the costmap is the raw
    image's) and a PointCloud2 LiDAR (its hits only: no missed beams to clear with)."""
    sc, bag, map_yaml = recording
    messages = _messages(bag)
    raw, _ = _core(sc, map_yaml)
    comp, _ = _core(sc, map_yaml, image_topic="/camera/color/image_raw/compressed")
    cloud, _ = _core(sc, map_yaml, scan_type="pointcloud2")
    try:
        for topic, msg in messages:
            _feed(raw, topic, msg)
            _feed(comp, topic, _compressed(msg) if topic == "/camera/color/image_raw" else msg)
            if topic == "/scan":
                sp = msgs.laserscan_to_points(msg)
                keep = sp.hit
                msg = msgs.points_to_pointcloud2(sp.points[keep], msgs.stamp_to_ns(
                    msg.header.stamp), msg.header.frame_id)
            _feed(cloud, topic, msg)
        for core in (raw, comp, cloud):
            _drain(core)
            assert core.counts["frames"] == STEPS and dict(core.bad) == {}
        np.testing.assert_array_equal(comp.nav.costmap.costmap.data,
                                      raw.nav.costmap.costmap.data)
        assert cloud.nav.costmap.cleared.any()  # the wall was judged traversable
    finally:
        for core in (raw, comp, cloud):
            core.close()


def test_costmap_updates_applied_to_the_first_map_give_the_current_one(recording):
    """always_send_full_costmap false: one whole map, then map_msgs/OccupancyGridUpdate of
    the changed box (nav2's publisher; StaticLayer subscribe_to_updates: true)."""
    sc, bag, map_yaml = recording
    core, _sink = _core(sc, map_yaml, always_send_full_costmap=False)
    try:
        first = core.costmap_outputs()
        assert [n for n, _ in first] == ["costmap"]
        g = first[0][1]
        shown = np.asarray(g.data).reshape(g.info.height, g.info.width).copy()
        kinds = []
        for topic, msg in _messages(bag):
            _feed(core, topic, msg)
            if topic == "/detections":
                _drain(core)
                for name, out in core.costmap_outputs():
                    kinds.append(name)
                    assert name == "costmap_updates"
                    shown[out.y:out.y + out.height, out.x:out.x + out.width] = np.asarray(
                        out.data).reshape(out.height, out.width)
        _drain(core)
        for _name, out in core.costmap_outputs():
            shown[out.y:out.y + out.height, out.x:out.x + out.width] = np.asarray(
                out.data).reshape(out.height, out.width)
        want = msgs.costmap_to_occupancy_grid(core.nav.costmap.costmap, 0)
        np.testing.assert_array_equal(shown.reshape(-1), np.asarray(want.data))
        assert kinds and core.costmap_outputs() == []
        # the update serialises with the registered map_msgs definition
        upd = typestore().serialize_cdr(out, "map_msgs/msg/OccupancyGridUpdate")
        assert len(upd) > 0
    finally:
        core.close()


# -- bumper contacts ------------------------------------------------------------------------


def _arc(stop: tuple[float, float], heading: float, reach: float) -> np.ndarray:
    """The bumper's front half-rim (13 points), as sim-ros publishes it."""
    a = heading + np.linspace(-np.pi / 2, np.pi / 2, 13)
    return np.asarray(stop) + reach * np.stack([np.cos(a), np.sin(a)], axis=1)


def _cloud(xy: np.ndarray, frame_id: str = "map", stamp_ns: int = 1) -> object:
    xyz = np.column_stack([xy, np.zeros(len(xy))]).astype(np.float32)
    return msgs.points_to_pointcloud2(xyz, stamp_ns, frame_id)


def _fed(recording, **extra) -> tuple[NodeCore, _Sink]:
    sc, bag, map_yaml = recording
    core, sink = _core(sc, map_yaml, **extra)
    for topic, msg in _messages(bag):
        _feed(core, topic, msg)
    _drain(core)
    return core, sink


def test_a_contact_marks_its_cells_lethal_and_the_next_plan_goes_round_it(recording):
    sc = recording[0]
    core, sink = _fed(recording)
    try:
        before = core.last_plan
        assert before is not None and before.found
        wp = np.asarray(before.waypoints)
        # a bump on free floor the plan crosses, past the curtain: the robot stopped 0.6 m
        # short of the goal's straight line end, facing along the path
        i = int(np.argmin(np.abs(wp[:, 0] - 5.5)))
        stop = wp[i - 5]
        heading = float(np.arctan2(*(wp[i] - wp[i - 5])[::-1]))
        r = sc.robot.radius
        cm = core.nav.costmap.costmap
        arc = _arc((float(stop[0]), float(stop[1])), heading, r + cm.resolution / 2)
        cells = [cm.world_to_map(float(x), float(y)) for x, y in arc]
        assert all(core.nav.costmap.costmap.data[my, mx] != LETHAL_OBSTACLE
                   for mx, my in cells)  # the floor there was free
        n_status = sum(1 for n, _m in sink.out if n == "plan_status")
        core.on_contact(_cloud(arc))
        _drain(core)
        cm = core.nav.costmap.costmap
        assert all(cm.data[my, mx] == LETHAL_OBSTACLE for mx, my in cells)
        assert core.counts["contacts"] == 1 and core.counts["contacts_on_cleared"] == 0
        # replanned at once (one more status, same stamp: the pose of the last frame)
        statuses = [json.loads(m.data) for n, m in sink.out if n == "plan_status"]
        assert len(statuses) == n_status + 1
        assert statuses[-1]["stamp_ns"] == core.last_stamp_ns and statuses[-1]["found"]
        after = np.asarray(core.last_plan.waypoints)
        # round the contact: every waypoint keeps the robot's radius from every touched point
        d = np.hypot(*(after[:, None, :] - arc[None, :, :]).transpose(2, 0, 1))
        assert d.min() >= r
        assert np.hypot(*(wp[:, None, :] - arc[None, :, :]).transpose(2, 0, 1)).min() < r
        # logged once, at warn level, with its position
        cx, cy = arc.mean(axis=0)
        logged = [t for lvl, t in sink.logs if "bumper contact" in t]
        assert logged == [t for lvl, t in sink.logs if lvl == "warn" and "bumper contact" in t]
        assert len(logged) == 1
        m = re.search(r"bumper contact at \((-?[\d.]+), (-?[\d.]+)\) in map", logged[0])
        assert m and abs(float(m[1]) - cx) <= 0.006 and abs(float(m[2]) - cy) <= 0.006
        # the mark stays: the next frames do not clear it
        for topic, msg in _messages(recording[1])[-30:]:
            _feed(core, topic, msg)
        _drain(core)
        cm = core.nav.costmap.costmap
        assert all(cm.data[my, mx] == LETHAL_OBSTACLE for mx, my in cells)
    finally:
        core.close()


def test_a_contact_on_a_cleared_curtain_says_a_traversable_thing_was_solid(recording):
    core, sink = _fed(recording)
    try:
        cleared = np.argwhere(core.nav.costmap.cleared)
        assert len(cleared)
        cm = core.nav.costmap.costmap
        my, mx = cleared[len(cleared) // 2]
        x, y = cm.map_to_world(int(mx), int(my))
        core.on_contact(_cloud(np.array([[x, y]])))
        _drain(core)
        assert core.nav.costmap.costmap.data[my, mx] == LETHAL_OBSTACLE
        assert core.counts["contacts_on_cleared"] == 1
        assert any("declared traversable is solid" in t for lvl, t in sink.logs
                   if lvl == "warn")
    finally:
        core.close()


def test_a_contact_in_another_frame_is_transformed_by_tf(recording):
    core, sink = _fed(recording)
    try:
        stamp = core.last_stamp_ns
        T = core.tf.lookup("map", "base_link", stamp)
        local = np.array([[0.3, -0.1], [0.3, 0.0], [0.3, 0.1]])  # ahead of the base
        world = local @ T[:2, :2].T + T[:2, 3]
        core.on_contact(_cloud(local, "base_link", stamp))
        _drain(core)
        cm = core.nav.costmap.costmap
        for x, y in world:
            mx, my = cm.world_to_map(float(x), float(y))
            assert cm.data[my, mx] == LETHAL_OBSTACLE
        assert core.counts["contacts"] == 1
        # a frame tf does not know: refused with an error naming it, nothing marked
        marked = int(np.count_nonzero(core.nav.costmap.contact_layer.marked))
        core.on_contact(_cloud(local + 1.0, "bumper_link", stamp))
        _drain(core)
        assert int(np.count_nonzero(core.nav.costmap.contact_layer.marked)) == marked
        assert core.counts["contacts"] == 1
        assert core.bad[(NodeParams().contact_topic, "tf_unknown_frame")] == 1
        errors = [t for lvl, t in sink.logs if lvl == "error"]
        assert any("not marked" in t and "map <- bumper_link" in t for t in errors)
    finally:
        core.close()


def test_bad_contact_messages_are_counted_and_mark_nothing(recording):
    from dataclasses import replace as dc_replace

    core, _sink = _fed(recording)
    topic = NodeParams().contact_topic
    try:
        good = _cloud(np.array([[5.0, 3.2]]))
        no_x = dc_replace(good, fields=[f for f in good.fields if f.name != "x"])
        nan = _cloud(np.array([[np.nan, 3.2]]))
        for msg in (no_x, nan, object()):
            core.on_contact(msg)
        _drain(core)
        assert core.counts["contacts"] == 0
        assert not core.nav.costmap.contact_layer.marked.any()
        causes = {c for t, c in core.bad if t == topic}
        assert "no_finite_point" in causes and any("fields" in c for c in causes)
        assert "AttributeError" in causes
    finally:
        core.close()


def test_a_contact_before_the_map_is_an_error_not_a_crash(recording):
    sc = recording[0]
    core, sink = _core(sc, None)
    try:
        core.on_contact(_cloud(np.array([[1.0, 1.0]])))
        _drain(core)
        assert core.bad[(NodeParams().contact_topic, "no_map_yet")] == 1
        assert any(lvl == "error" and "before any map" in t for lvl, t in sink.logs)
    finally:
        core.close()


def test_a_contact_without_a_contact_layer_is_an_error(recording):
    sc = recording[0]
    from travnav.ros.sim_bridge import scenario_params

    plugins = [n for n in scenario_params(sc)["costmap.plugins"] if n != "contact_layer"]
    core, sink = _fed(recording, **{"costmap.plugins": plugins})
    try:
        assert core.nav.costmap.contact_layer is None
        core.on_contact(_cloud(np.array([[5.0, 3.2]])))
        _drain(core)
        errors = [t for lvl, t in sink.logs if lvl == "error"]
        assert any("bumper contact at (5.00, 3.20)" in t and "no contact_layer" in t
                   for t in errors)
    finally:
        core.close()
