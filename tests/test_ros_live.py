"""travnav ros and travnav sim-ros over real ROS 2 topics, each in its own process.

Every ROS process here (the nodes and this test's probe) runs with
FASTDDS_BUILTIN_TRANSPORTS=SHM (shared memory only: no UDP socket) in a random private
ROS_DOMAIN_ID (the ``ros_domain`` fixture); every wait is bounded and every child process is
killed in teardown. About a minute in all on two cores.
"""

from __future__ import annotations

import importlib
import json
import os
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

from travnav.costmap import save_map
from travnav.instruction import get_parser
from travnav.io import msgs
from travnav.io.bag import BagOptions
from travnav.io.replay import ReplayConfig, replay_bag
from travnav.planning import PlannerConfig
from travnav.ros.params import params_yaml
from travnav.ros.testing import NodeProcess, Probe, random_domain, safe_env
from travnav.segmentation import SegmentationOptions
from travnav.sim.loop import costmap_config, parse_instruction_text, run_scenario, sim_detector
from travnav.sim.record import SimRecorder
from travnav.sim.scenario import load_scenario, scenario_path
from travnav.sim.static_map import static_map_for

pytest.importorskip("rclpy")

STEPS = 25


@pytest.fixture(scope="module")
def interfaces() -> None:
    """tf2_msgs and vision_msgs built (a no-op when the cached build is current)."""
    from travnav.ros.interfaces import build_interfaces

    if shutil.which("cmake") is None:
        pytest.skip("cmake is needed to build tf2_msgs / vision_msgs")
    build_interfaces()
    importlib.invalidate_caches()
    importlib.import_module("tf2_msgs.msg")
    importlib.import_module("vision_msgs.msg")


@pytest.fixture
def ros_domain(monkeypatch: pytest.MonkeyPatch, interfaces: None) -> int:
    """A private domain, shared memory only, for this test's processes and its probe."""
    domain = random_domain()
    for key, value in safe_env(domain, {}).items():
        monkeypatch.setenv(key, value)
    return domain


@pytest.fixture
def procs():
    """Child processes started by a test; all stopped (SIGTERM, then SIGKILL) at teardown."""
    started: list[NodeProcess] = []
    yield started
    for p in started:
        p.stop()


def _start(procs: list, args: list[str], log: Path) -> NodeProcess:
    from travnav.ros.testing import travnav_command

    p = NodeProcess(travnav_command(*args), dict(os.environ), log)
    procs.append(p)
    return p


def _record(name: str, tmp: Path):
    from travnav.perception.sim_detector import DetectorNoise

    sc = load_scenario(scenario_path(name))
    rec = SimRecorder(tmp / f"{name}.mcap")
    run = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc, DetectorNoise(jitter=1.0, miss=0.1, seed=3)),
                       max_steps=STEPS, segmentation_options=SegmentationOptions(),
                       recorder=rec)
    rec.close()
    save_map(static_map_for(sc), tmp / f"{name}_map.yaml")
    return sc, run, tmp / f"{name}.mcap", tmp / f"{name}_map.yaml"


def _node_params(sc, tmp: Path, **extra) -> Path:
    from travnav.ros.sim_bridge import scenario_params

    values = {**scenario_params(sc), "costmap_rate_hz": 20.0, "stats_rate_hz": 10.0,
              "tf_timeout_s": 3.0, "detections_timeout_s": 3.0, **extra}
    path = tmp / "params.yaml"
    path.write_text(params_yaml(values))
    return path


def _status(probe_box: list) -> list[dict]:
    return [json.loads(m.data) for m in probe_box]


def _wait_stamp(probe: Probe, box: list, stamp: int, timeout_s: float, what: str) -> None:
    probe.wait_for(lambda: any(msgs.stamp_to_ns(m.header.stamp) >= stamp for m in box),
                   timeout_s, what)


def test_bag_played_on_topics_gives_the_replays_costmap_cell_for_cell(ros_domain, procs,
                                                                      tmp_path):
    """A recorded hospital_ward run, played onto topics frame by frame: travnav ros's
    published costmap equals `travnav bag`'s of the same recording, and its plan crosses the
    orange wooden wall (the soft object)."""
    from travnav.ros.player import BagPlayer

    sc, _run, bag, map_yaml = _record("hospital_ward", tmp_path)
    cfg = ReplayConfig(bag=BagOptions(), costmap=costmap_config(sc, action_aware=True),
                       segmentation=SegmentationOptions(),
                       planner=PlannerConfig(goal_tolerance=sc.goal.tolerance),
                       map_yaml=map_yaml)
    expected = replay_bag(bag, cfg, detector=None, parser=get_parser("rules"))
    assert expected.plan is not None and expected.plan.found

    params = _node_params(sc, tmp_path, map_yaml=str(map_yaml))
    node = _start(procs, ["ros", "--params", str(params)], tmp_path / "node.log")
    with Probe(ros_domain) as probe:
        grids = probe.subscribe("/travnav/costmap", "nav_msgs/msg/OccupancyGrid", "latched")
        status = probe.subscribe("/travnav/plan_status", "std_msgs/msg/String")
        plans = probe.subscribe("/travnav/plan", "nav_msgs/msg/Path")
        stats = probe.subscribe("/travnav/stats", "std_msgs/msg/String")
        player = BagPlayer(probe, bag, remap={"/instruction": "/travnav/instruction"})
        try:
            player.prepare(30.0)
        except TimeoutError:
            pytest.fail(f"node did not subscribe; its output:\n{node.output()}")

        def ack(stamp: int) -> None:
            probe.wait_for(lambda: any(s["stamp_ns"] >= stamp for s in _status(status)), 15.0,
                           f"the node's plan status at stamp {stamp}; stats "
                           f"{stats[-1].data if stats else None}\n{node.output()[-2000:]}")

        stamps = player.play(ack)
        last = stamps[-1]
        _wait_stamp(probe, grids, last, 10.0, "the costmap of the last scan")
        probe.wait_for(lambda: len(stats) > 0 and json.loads(stats[-1].data)["counts"]
                       .get("frames", 0) == len(stamps), 5.0, "the node's counters")
    grid = next(g for g in reversed(grids) if msgs.stamp_to_ns(g.header.stamp) == last)
    want = msgs.costmap_to_occupancy_grid(expected.costmap, last, "map")
    assert (grid.info.width, grid.info.height) == (want.info.width, want.info.height)
    np.testing.assert_array_equal(np.asarray(grid.data), np.asarray(want.data))
    counters = json.loads(stats[-1].data)
    assert counters["bad"] == {}, counters["bad"]
    assert counters["counts"]["frames"] == expected.summary["frames"]["used"] == len(stamps)
    # the node's last plan is the replay's final plan, and it goes through the soft wall
    plan = next(p for p in reversed(plans) if msgs.stamp_to_ns(p.header.stamp) == last)
    xy = np.array([[p.pose.position.x, p.pose.position.y] for p in plan.poses])
    np.testing.assert_allclose(xy, expected.plan.waypoints, atol=1e-9)
    # the first plan goes through the orange wooden wall (soft), between its ends
    wall = next(o for o in sc.objects if not o.solid)
    first = np.array([[p.pose.position.x, p.pose.position.y] for p in plans[0].poses])
    side = np.sign(first[:, 0] - wall.pose.x)
    k = int(np.flatnonzero(side[:-1] != side[1:])[0])
    (x0, y0), (x1, y1) = first[k], first[k + 1]
    y_cross = y0 + (y1 - y0) * (wall.pose.x - x0) / (x1 - x0)
    assert abs(y_cross - wall.pose.y) < wall.size.w / 2
    node.stop()
    assert node.proc.returncode == 0, node.output()


def _sim_ros(procs, tmp: Path, name: str, *extra_node: str) -> dict:
    sc = load_scenario(scenario_path(name))
    params = _node_params(sc, tmp)
    _start(procs, ["ros", "--params", str(params), *extra_node], tmp / f"{name}_node.log")
    sim = _start(procs, ["sim-ros", name, "--send-task", "--out", str(tmp / "result.json"),
                         "--step-timeout", "10"], tmp / f"{name}_sim.log")
    rc = sim.wait(150.0)
    assert rc == 0, sim.output()
    return json.loads((tmp / "result.json").read_text())


@pytest.mark.parametrize("name", ["hospital_ward", "lab_curtain_1"])
def test_sim_ros_and_travnav_ros_reach_the_goal_over_ros(ros_domain, procs, tmp_path, name):
    result = _sim_ros(procs, tmp_path, name)
    assert result["reached_goal"] is True, result
    assert result["collisions"] == 0
    assert result["timeouts"] == 0


def test_sim_ros_without_the_action_aware_layer_reports_no_path(ros_domain, procs, tmp_path):
    result = _sim_ros(procs, tmp_path, "hospital_ward", "--ros-args", "-p",
                      "costmap.action_aware:=false")
    assert result["reached_goal"] is False
    assert result["path_found"] is False
    assert result["gave_up"] == result["no_path_reason"] == "disconnected"


def _wall_cells(sc, grid) -> np.ndarray:
    """The OccupancyGrid values on the orange wooden wall's centre line, y in [2, 4] m."""
    wall = next(o for o in sc.objects if not o.solid)
    res = grid.info.resolution
    data = np.asarray(grid.data).reshape(grid.info.height, grid.info.width)
    mx = int((wall.pose.x - grid.info.origin.position.x) / res)
    ys = [int((y - grid.info.origin.position.y) / res) for y in np.arange(2.0, 4.0, res)]
    return data[ys, mx]


def test_a_new_instruction_on_a_live_node_replaces_the_parse_and_resets_the_layer(
        ros_domain, procs, tmp_path):
    from travnav.io.typestore import msg_class
    from travnav.ros.player import BagPlayer

    sc, _run, bag, map_yaml = _record("hospital_ward", tmp_path)
    node = _start(procs, ["ros", "--params", str(_node_params(sc, tmp_path,
                                                              map_yaml=str(map_yaml)))],
                  tmp_path / "node.log")
    with Probe(ros_domain) as probe:
        grids = probe.subscribe("/travnav/costmap", "nav_msgs/msg/OccupancyGrid", "latched")
        status = probe.subscribe("/travnav/plan_status", "std_msgs/msg/String")
        landmarks = probe.subscribe("/travnav/landmarks", "std_msgs/msg/String", "latched")
        player = BagPlayer(probe, bag, remap={"/instruction": "/travnav/instruction"})
        player.prepare(30.0)

        def ack(stamp: int) -> None:
            probe.wait_for(lambda: any(s["stamp_ns"] >= stamp for s in _status(status)), 15.0,
                           f"plan status at {stamp}\n{node.output()[-2000:]}")

        half = 10 * round(sc.sim.dt * 1e9) + 1
        stamps = player.play(ack, stop_ns=half)
        _wait_stamp(probe, grids, stamps[-1], 10.0, "the costmap")
        probe.wait_for(lambda: len(landmarks) > 0, 5.0, "the landmarks")
        assert json.loads(landmarks[-1].data)["landmarks"][0]["traversable"] is True
        before = _wall_cells(sc, grids[-1])
        assert (before < 99).mean() > 0.5, before  # the wall is cleared where seen
        assert _status(status)[-1]["found"] is True
        n = len(grids)
        probe.publish("/travnav/instruction",
                      msg_class("std_msgs/msg/String")(data="Avoid the orange wooden wall"))
        probe.wait_for(lambda: len(landmarks) > 1, 10.0, "the new landmarks")
        doc = json.loads(landmarks[-1].data)
        assert doc["text"] == "Avoid the orange wooden wall"
        assert next((lm["name"], lm["traversable"]) for lm in doc["landmarks"]) == \
            ("orange wooden wall", False)
        probe.wait_for(lambda: len(grids) > n, 10.0, "the costmap after the instruction")
        after = _wall_cells(sc, grids[-1])
        assert (after >= 99).mean() > 0.5, after  # what it cleared is forgotten at once
        # the next frame, still before the wall: its detection now says "obstacle", no path
        player.play(ack, start_ns=half, stop_ns=half + round(sc.sim.dt * 1e9))
        last = _status(status)[-1]
        assert last["start"][0] < next(o for o in sc.objects if not o.solid).pose.x
        assert last["found"] is False and last["reason"] == "disconnected"
    node.stop()
    assert node.proc.returncode == 0


def test_bad_messages_on_every_topic_are_counted_and_the_node_keeps_working(
        ros_domain, procs, tmp_path):
    from travnav.ros.player import BagPlayer, read_recording
    from travnav.ros.testing import bad_messages

    sc, _run, bag, _map = _record("hospital_ward", tmp_path)
    # no map_yaml: the node takes /map, so a bad map can be sent too
    node = _start(procs, ["ros", "--params", str(_node_params(sc, tmp_path))],
                  tmp_path / "node.log")
    from travnav.io.typestore import typestore

    store = typestore()
    first = {}
    for r in read_recording(bag):
        first.setdefault(r.topic, store.deserialize_cdr(r.raw, r.typename))
    good = {"scan": first["/scan"], "image": first["/camera/color/image_raw"],
            "camera_info": first["/camera/color/camera_info"], "tf": first["/tf"],
            "detections": first["/detections"]}
    topics = {"scan": "/scan", "image": "/camera/color/image_raw",
              "camera_info": "/camera/color/camera_info", "tf": "/tf",
              "tf_static": "/tf_static", "map": "/map", "instruction": "/travnav/instruction",
              "goal": "/goal_pose", "detections": "/detections", "contact": "/travnav/contact"}
    bad = bad_messages(topics, good)
    qos = {"/tf_static": "tf_static", "/map": "latched", "/tf": "tf"}
    with Probe(ros_domain) as probe:
        stats = probe.subscribe("/travnav/stats", "std_msgs/msg/String")
        status = probe.subscribe("/travnav/plan_status", "std_msgs/msg/String")
        for topic, typename, _m in bad:
            probe.publisher(topic, typename, qos.get(topic, "reliable"))
        probe.wait_subscribers([(t, ty) for t, ty, _m in bad], 30.0)
        time.sleep(1.0)  # the node's side of discovery (see BagPlayer.prepare)
        for _ in range(2):
            for topic, typename, msg in bad:
                q = qos.get(topic, "reliable")
                if isinstance(msg, bytes):
                    probe.publish_raw(topic, typename, msg, q)
                else:
                    probe.publish(topic, msg, q)
                time.sleep(0.02)
        probe.wait_for(lambda: len(stats) > 0 and sum(
            n for c in json.loads(stats[-1].data)["bad"].values() for n in c.values()) >= 20,
            10.0, "the bad-input counters")
        # then the good map and the recording: the node is alive and navigates
        probe.publish("/map", msgs.costmap_to_occupancy_grid(static_map_for(sc), 0, "map"),
                      "latched")
        player = BagPlayer(probe, bag, remap={"/instruction": "/travnav/instruction"})
        player.prepare(30.0)

        def ack(stamp: int) -> None:
            probe.wait_for(lambda: any(s["stamp_ns"] >= stamp for s in _status(status)), 15.0,
                           f"plan status at {stamp}\n{node.output()[-2000:]}")

        stamps = player.play(ack)
        probe.wait_for(lambda: json.loads(stats[-1].data)["counts"].get("frames", 0)
                       == len(stamps), 5.0, "all frames processed")
        counters = json.loads(stats[-1].data)
    node.stop()
    assert node.proc.returncode == 0, node.output()
    bad_counts = counters["bad"]
    for topic in topics.values():
        assert topic in bad_counts, (topic, bad_counts)
    # sensor topics are best effort (a sample may in principle be lost); the others reliable
    assert bad_counts["/scan"]["undecodable"] >= 1
    assert bad_counts["/scan"]["nan_ranges"] >= 1
    assert bad_counts["/camera/color/image_raw"]["encoding:bayer_rggb8"] >= 1
    assert bad_counts["/goal_pose"]["goal_frame:odom"] == 2
    assert bad_counts["/goal_pose"]["goal_not_finite"] == 2
    assert bad_counts["/tf"]["tf_invalid"] == 2
    assert bad_counts["/travnav/instruction"]["undecodable"] == 2
    assert any("info.width" in c for c in bad_counts["/map"])
    assert bad_counts["/travnav/contact"]["no_finite_point"] == 2  # reliable: both arrive
    assert bad_counts["/travnav/contact"]["undecodable"] == 2
    assert any(c.endswith(":fields") for c in bad_counts["/travnav/contact"])
    log = node.output()
    for topic, causes in bad_counts.items():
        for cause in causes:
            assert log.count(f"{topic}: ignoring bad input ({cause})") == 1, (topic, cause)
    assert "Traceback" not in log
    assert "bumper contact" not in log  # no bad contact was taken as one
    assert counters["plan"]["found"] is True


def test_without_tf_the_node_navigates_on_odometry_and_static_transforms(ros_domain, procs,
                                                                         tmp_path):
    """The fallback for a ROS 2 without tf2_msgs: /odom plus the static_transforms
    parameter (which `sim-ros --params-out` writes) instead of /tf."""
    result = _sim_ros(procs, tmp_path, "hospital_ward", "--ros-args", "-p", "use_tf:=false")
    assert result["reached_goal"] is True, result
    log = (tmp_path / "hospital_ward_node.log").read_text()
    assert "use_tf is false: using nav_msgs/Odometry on /odom" in log


def test_locally_built_interfaces_have_the_upstream_type_hashes(ros_domain):
    """tf2_msgs, vision_msgs and map_msgs built by --build-interfaces announce the RIHS01
    hashes of their upstream definitions (rosbags' Jazzy store; map_msgs: rviz2's), as do
    the wheels' types the node exchanges as raw CDR."""
    from travnav.io.typestore import typestore
    from travnav.ros.interfaces import register_types
    from travnav.ros.node import OUTPUTS

    register_types()
    store = typestore()
    upstream_map = "RIHS01_c4095b0be2e4363f8978a1570e0293ee093436f1e1c61d99b48502ac317025e8"
    names = sorted({*OUTPUTS.values(), "tf2_msgs/msg/TFMessage",
                    "vision_msgs/msg/Detection2DArray", "sensor_msgs/msg/LaserScan",
                    "sensor_msgs/msg/PointCloud2", "sensor_msgs/msg/Image",
                    "sensor_msgs/msg/CompressedImage", "sensor_msgs/msg/CameraInfo",
                    "nav_msgs/msg/Odometry", "geometry_msgs/msg/PoseStamped",
                    "geometry_msgs/msg/Twist", "rosgraph_msgs/msg/Clock"})
    with Probe(ros_domain) as probe:
        for i, typename in enumerate(names):
            topic = f"/hash_check_{i}"
            probe.publisher(topic, typename)
            info = probe.node.get_publishers_info_by_topic(topic)
            assert str(info[0].topic_type_hash) == store.hash_rihs01(typename), typename
    assert store.hash_rihs01("map_msgs/msg/OccupancyGridUpdate") == upstream_map


def test_sim_ros_drives_the_robot_from_cmd_vel(ros_domain, procs, tmp_path):
    """--drive cmd_vel --realtime: the robot integrates geometry_msgs/Twist (0.4 m/s straight
    ahead from this test) instead of following the plan."""
    from travnav.io.typestore import msg_class

    sc = load_scenario(scenario_path("hospital_ward"))
    _start(procs, ["ros", "--params", str(_node_params(sc, tmp_path))], tmp_path / "node.log")
    sim = _start(procs, ["sim-ros", "hospital_ward", "--drive", "cmd_vel", "--max-steps", "10",
                         "--send-task", "--realtime",
                         "--out", str(tmp_path / "result.json")], tmp_path / "sim.log")
    V3 = msg_class("geometry_msgs/msg/Vector3")
    twist = msg_class("geometry_msgs/msg/Twist")(linear=V3(x=0.4, y=0.0, z=0.0),
                                                  angular=V3(x=0.0, y=0.0, z=0.0))
    with Probe(ros_domain) as probe:
        probe.publisher("/cmd_vel", "geometry_msgs/msg/Twist")
        probe.wait_subscribers([("/cmd_vel", "geometry_msgs/msg/Twist")], 60.0)
        deadline = time.monotonic() + 120.0
        while sim.proc.poll() is None and time.monotonic() < deadline:
            probe.publish("/cmd_vel", twist)
            time.sleep(0.05)
    assert sim.wait(10.0) == 0, sim.output()
    result = json.loads((tmp_path / "result.json").read_text())
    x0 = sc.robot.start.x
    # 10 steps of dt 0.5 s at 0.4 m/s, less the steps before the first Twist arrived (on a
    # loaded machine the node and the probe may take several steps to connect)
    assert 0.1 < result["final_pose"][0] - x0 <= 10 * 0.5 * 0.4 + 1e-6, result
    assert abs(result["final_pose"][1] - sc.robot.start.y) < 1e-6


@pytest.mark.parametrize("sig", ["SIGTERM", "SIGINT"])
def test_the_node_stops_cleanly_on_a_signal(ros_domain, procs, tmp_path, sig):
    import signal

    node = _start(procs, ["ros"], tmp_path / "node.log")
    with Probe(ros_domain) as probe:
        probe.publisher("/scan", "sensor_msgs/msg/LaserScan")
        probe.wait_subscribers([("/scan", "sensor_msgs/msg/LaserScan")], 60.0)
    node.proc.send_signal(getattr(signal, sig))
    assert node.wait(15.0) == 0, node.output()
    assert "Traceback" not in node.output()
