"""Objects with a height offset (``objects[].z``) and a robot height (``robot.height``).

The pybullet body spans [z, z + h]; the 2-D LiDAR sees an object only where its plane
(``sensors.lidar.height``) crosses it, and so does the static (SLAM) map; the robot's body
touches an object only when its bottom is below ``robot.height``. A solid overhang that the
LiDAR scans under is found by the bumper, marked by the contact layer and reported as a
collision, in the in-process loop and in the sim-ros bridge (the same bumper code).
"""

from __future__ import annotations

import json
import math
import threading
import time

import numpy as np
import pybullet as p
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from travnav.costmap.cost_values import LETHAL_OBSTACLE
from travnav.errors import TravnavWarning
from travnav.sim import loop
from travnav.sim.loop import parse_instruction_text, run_both, run_scenario, sim_detector
from travnav.sim.scenario import load_scenario, parse_scenario, scenario_path
from travnav.sim.shapes import (
    lidar_plane_footprints,
    object_footprint,
    robot_footprints,
    wall_footprints,
)
from travnav.sim.static_map import footprint_mask, generate_static_map, solid_mask
from travnav.sim.world import STRUCTURE, SimWorld

# the rooms here put solids where the LiDAR cannot see them on purpose (asserted in _overhang)
pytestmark = pytest.mark.filterwarnings("ignore:.*only the bumper can find it")
STEPS = 60
BOARD_X, BOARD_DEPTH = 1.8, 0.3  # the shelf board's centre x and its depth along x


def _room(objects, lidar_height=0.3, robot_height=0.5, instruction="go"):
    """A bare 6 m x 4 m room, the robot at (1, 2) facing +x, a full-circle LiDAR."""
    return parse_scenario({
        "name": "t", "world": {"size": [6.0, 4.0]}, "objects": objects,
        "robot": {"start": {"x": 1.0, "y": 2.0}, "height": robot_height},
        "sensors": {"camera": {"fx": 160.0, "fy": 160.0, "cx": 159.5, "cy": 119.5,
                               "width": 320, "height": 240},
                    "lidar": {"height": lidar_height, "fov": 2 * math.pi, "beams": 360}},
        "goal": {"x": 5.0, "y": 2.0}, "instruction": instruction}, source="test")


def _panel(z, h, x=3.0, solid=True, w=3.0, in_map=True):
    return {"name": "panel", "shape": "box", "pose": {"x": x, "y": 2.0},
            "size": {"l": 0.1, "w": w, "h": h}, "z": z, "solid": solid, "in_map": in_map}


def _overhang(board_z=0.25, lidar_height=0.2, robot_height=0.5):
    """lab_curtain_1 on a robot ``robot_height`` tall with its LiDAR at ``lidar_height``, and
    a solid shelf board (0.3 m deep, 1.2 m wide, 0.2 m thick) at ``board_z`` across the way
    to the curtain: at 0.25 m it spans 0.25-0.45 m, above the LiDAR's plane, below the
    robot's top."""
    d = yaml.safe_load(scenario_path("lab_curtain_1").read_text())
    d["robot"]["height"] = robot_height
    d["sensors"]["lidar"]["height"] = lidar_height
    d["objects"].append({"name": "shelf board", "aliases": ["board"], "shape": "box",
                         "pose": {"x": BOARD_X, "y": 2.5},
                         "size": {"l": BOARD_DEPTH, "w": 1.2, "h": 0.2}, "z": board_z,
                         "colour": [0.5, 0.35, 0.2, 1.0]})
    if board_z >= robot_height:
        return parse_scenario(d, "overhang")
    with pytest.warns(TravnavWarning, match=r"objects\[4\].*only the bumper can find it"):
        return parse_scenario(d, "overhang")


# -- the world ----------------------------------------------------------------------------------


def test_the_body_is_placed_at_its_height():
    sc = _room([_panel(0.4, 1.2)])
    with SimWorld(sc) as world:
        body = next(b for b, i in world.body_to_object.items() if i == 0)
        lo, hi = p.getAABB(body, physicsClientId=world._cid)
    assert lo[2] == pytest.approx(0.4, abs=0.02) and hi[2] == pytest.approx(1.6, abs=0.02)


@pytest.mark.parametrize(("z", "lidar_height", "seen"), [
    (0.0, 0.3, True),  # a curtain down to the floor
    (0.4, 0.3, False),  # a floor gap above the LiDAR: it scans under
    (0.2, 0.3, True),  # a gap below the LiDAR: the plane cuts the curtain
    (0.4, 1.8, False),  # the plane above the curtain's top (1.6 m)
])
def test_the_lidar_sees_an_object_only_where_its_plane_crosses_it(z, lidar_height, seen):
    sc = _room([_panel(z, 1.2, solid=False)], lidar_height=lidar_height)
    with SimWorld(sc) as world:
        scan = world.scan((1.0, 2.0, 0.0))
    ahead = np.abs(scan.angles) < 0.3
    hits_panel = scan.object_ids[ahead] == 0
    if seen:
        assert hits_panel.all()
        assert np.allclose(scan.ranges[ahead] * np.cos(scan.angles[ahead]), 1.95, atol=0.02)
    else:  # the beams go on to the far wall, 5 m away
        assert not hits_panel.any() and (scan.object_ids[ahead] == STRUCTURE).all()
        assert np.allclose(scan.ranges[ahead] * np.cos(scan.angles[ahead]), 5.0, atol=0.02)
    cm = generate_static_map(sc)
    cells = footprint_mask(cm, [object_footprint(sc.objects[0], 0)], dilate=cm.resolution / 2)
    assert bool((cm.data[cells] == LETHAL_OBSTACLE).all()) is seen
    assert bool((cm.data[cells] == LETHAL_OBSTACLE).any()) is seen


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(z=st.floats(0.0, 1.0), h=st.floats(0.05, 1.0), lidar_height=st.floats(0.05, 1.5))
def test_map_rule_agrees_with_pybullets_rays(z, h, lidar_height):
    """Property: the static map's plane rule (shapes.Footprint.crosses_plane) against
    pybullet's ray casts, the independent reference: an object is in the map exactly where
    the LiDAR's beams hit it (heights within 5 mm of an edge are left out: a ray grazing a
    face is either)."""
    if min(abs(lidar_height - z), abs(lidar_height - z - h)) < 0.005:
        return
    sc = _room([_panel(z, h, solid=False)], lidar_height=lidar_height)
    with SimWorld(sc) as world:
        scan = world.scan((1.0, 2.0, 0.0))
    hit = bool((scan.object_ids[np.abs(scan.angles) < 0.3] == 0).any())
    in_plane = any(f.index == 0 for f in lidar_plane_footprints(sc))
    assert hit is in_plane is (z <= lidar_height <= z + h)
    cm = generate_static_map(sc)
    cells = footprint_mask(cm, [object_footprint(sc.objects[0], 0)], dilate=cm.resolution / 2)
    assert bool((cm.data[cells] == LETHAL_OBSTACLE).any()) is hit


def test_in_map_false_keeps_an_object_in_the_plane_out_of_the_map():
    sc = _room([_panel(0.0, 1.2, in_map=False)])
    cm = generate_static_map(sc)
    cells = footprint_mask(cm, [object_footprint(sc.objects[0], 0)], dilate=cm.resolution / 2)
    assert not (cm.data[cells] == LETHAL_OBSTACLE).any()
    with SimWorld(sc) as world:  # the LiDAR still sees it
        assert (world.scan((1.0, 2.0, 0.0)).object_ids[180] == 0)


@pytest.mark.parametrize(("z", "robot_height", "touches"), [
    (0.0, 0.5, True), (0.3, 0.5, True), (0.49, 0.5, True),
    (0.5, 0.5, False),  # the bottom at the robot's top: it passes under
    (0.8, 0.5, False), (0.8, 1.2, True),
])
def test_a_collision_counts_only_where_the_robot_reaches(z, robot_height, touches):
    sc = _room([_panel(z, 0.2)], robot_height=robot_height)
    assert any(f.index == 0 for f in robot_footprints(sc)) is touches
    mon = loop.Monitor(sc, [])
    inside = np.array([[3.0, 2.0]])
    assert (mon.first_contact(inside) == 0) is touches
    mon.visit(np.array([[2.0, 2.0], [3.0, 2.0], [4.0, 2.0]]))
    assert mon.collisions == int(touches)
    cm = generate_static_map(sc)  # the safety metric's solid cells follow the same rule
    cells = footprint_mask(cm, [object_footprint(sc.objects[0], 0)], dilate=cm.resolution / 2)
    assert bool(solid_mask(sc, cm)[cells].any()) is touches


def test_a_soft_curtain_over_a_floor_gap_leaves_no_solid_cells_to_clear():
    # the wall cells a curtain with a floor gap hangs against stay solid: the LiDAR's points
    # there are the wall's, so no curtain point may clear them
    sc = _room([_panel(0.4, 1.2, solid=False, x=5.95, w=1.0)])
    cm = generate_static_map(sc)
    wall = footprint_mask(cm, [object_footprint(sc.objects[0], 0)], dilate=cm.resolution / 2)
    wall &= cm.data == LETHAL_OBSTACLE  # the room's wall cells behind the curtain
    assert wall.any() and solid_mask(sc, cm)[wall].all()


# -- the loop -----------------------------------------------------------------------------------


def test_the_floor_gap_scenario_both_runs_pass_under_the_curtain():
    sc = load_scenario(scenario_path("lab_curtain_floor_gap"))
    curtain = next(i for i, o in enumerate(sc.objects) if not o.solid)
    assert sc.objects[curtain].z > sc.sensors.lidar.height  # the LiDAR scans under it
    cm = generate_static_map(sc)
    cells = footprint_mask(cm, [object_footprint(sc.objects[curtain], curtain)],
                           dilate=cm.resolution / 2)
    cells &= ~footprint_mask(cm, wall_footprints(sc), dilate=cm.resolution / 2)  # the doorway
    assert cells.sum() > 30
    assert not (cm.data[cells] == LETHAL_OBSTACLE).any()  # not in the SLAM map
    # lift the LiDAR above the gap's top and the curtain is in the map: no path for the
    # baseline, the scenario becomes one of the usual ones
    d = yaml.safe_load(scenario_path("lab_curtain_floor_gap").read_text())
    d["sensors"]["lidar"]["height"] = 0.45
    d["sensors"]["camera"]["pose"]["xyz"][2] = 0.47
    high = parse_scenario(d, "lidar_above_the_gap")
    cm2 = generate_static_map(high)
    assert (cm2.data[cells] == LETHAL_OBSTACLE).all()
    out = run_both(high, parse_instruction_text(high.instruction), lambda: sim_detector(high),
                   max_steps=STEPS)
    assert not out.runs["baseline"].path_found
    assert out.runs["action_aware"].success


def test_a_solid_overhang_the_lidar_cannot_see_is_found_by_the_bumper():
    """The shelf board at 0.25-0.45 m on a 0.5 m robot, its LiDAR at 0.2 m: neither the map
    nor the scans show it, the planner goes straight at it, the bumper stops the robot at its
    edge, the contact layer marks it lethal, the robot backs off and replans around it. The
    run counts the contacts as collisions and is not a success, though it reaches the goal."""
    sc = _overhang()
    board = len(sc.objects) - 1
    fp = object_footprint(sc.objects[board], board)
    cm = generate_static_map(sc)
    cells = footprint_mask(cm, [fp], dilate=cm.resolution / 2)
    assert not (cm.data[cells] == LETHAL_OBSTACLE).any()  # not in the SLAM map
    run = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc), max_steps=STEPS)
    assert run.contacts and all(c["object"] == "shelf board" for c in run.contacts)
    assert not any(c["declared_traversable"] or c["cleared_before"] for c in run.contacts)
    assert run.collisions == len(run.contacts) >= 1 and not run.success
    assert run.reached_goal  # around the board, after the bumps
    # the robot never drove into the board: each driven sample keeps its radius from it
    driven = np.array(run.report()["driven_path"])
    assert (fp.signed_distance(driven) >= sc.robot.radius - 0.002).all()
    # the first stop is where the bumper touched the board's front edge (2 cm samples)
    first = run.contacts[0]
    front = BOARD_X - BOARD_DEPTH / 2
    assert front - sc.robot.radius - 0.03 < first["x"] <= front - sc.robot.radius + 1e-3
    # the contact layer marks the touched cells lethal in the final costmap
    final = run.final_costmap
    touched = [final.world_to_map(c["x"] + sc.robot.radius + final.resolution / 2, c["y"])
               for c in run.contacts]
    assert any(final.data[my, mx] == LETHAL_OBSTACLE for mx, my in touched)
    assert (np.array([cm.data[my, mx] for mx, my in touched]) != LETHAL_OBSTACLE).all()
    # report.json records the contact as a collision
    rep = json.loads(json.dumps(run.report()))
    assert rep["collisions"] == len(rep["contacts"]) and rep["success"] is False


def test_a_board_above_the_robot_is_passed_under():
    sc = _overhang(board_z=0.5)  # bottom at the robot's top: it fits under
    run = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc), max_steps=STEPS)
    assert run.success and not run.contacts and run.collisions == 0
    fp = object_footprint(sc.objects[-1], len(sc.objects) - 1)
    driven = np.array(run.report()["driven_path"])
    assert (fp.signed_distance(driven) < 0).any()  # it drove right under the board


# -- the sim-ros bridge -------------------------------------------------------------------------


class _Context:
    def ok(self) -> bool:
        return True


class _Node:
    context = _Context()


def _bridge(sc, drive):
    """A SimRosBridge without DDS: the node's side is played by the test (a straight plan
    to the goal, or a Twist straight ahead) and what the bridge publishes is kept."""
    from travnav.io.typestore import typestore
    from travnav.ros.sim_bridge import SimRosBridge

    b = SimRosBridge.__new__(SimRosBridge)
    b.sc, b.node, b.drive, b.lockstep = sc, _Node(), drive, True
    b.step_timeout_s, b.max_steps, b.log = 1.0, 8, lambda text: None
    b.store = typestore()
    b._lock = threading.Condition()
    b.prompts, b.status, b.plan, b.costmap_msg = [], None, None, None
    b.twist = (0.4, 0.0)
    sent: list[tuple[str, object]] = []
    b._send = lambda name, msg: sent.append((name, msg))
    goal = np.array([sc.goal.x, sc.goal.y])

    def publish_step(sensors, detector, pose, stamp):
        with b._lock:
            b.plan = (stamp, np.array([pose[:2], goal]))
            b.status = {"stamp_ns": stamp, "found": True}

    b._publish_step = publish_step
    return b, sent


def _board_room(z):
    """The bare room with the shelf board (0.2 m thick at ``z``) across the straight way from
    the start to the goal, the LiDAR at 0.2 m, the robot 0.5 m tall."""
    return _room([{"name": "shelf board", "shape": "box", "pose": {"x": BOARD_X, "y": 2.0},
                   "size": {"l": BOARD_DEPTH, "w": 1.2, "h": 0.2}, "z": z}], lidar_height=0.2)


@pytest.mark.parametrize("drive", ["plan", "cmd_vel"])
def test_the_sim_ros_bridge_has_the_loops_bumper(drive):
    from travnav.io import msgs
    from travnav.ros.sim_bridge import SimRosResult

    sc = _board_room(0.25)
    board = object_footprint(sc.objects[0], 0)
    b, sent = _bridge(sc, drive)
    res = SimRosResult(scenario=sc.name)
    b._loop(sc, None, None, res)
    assert res.contacts and res.contacts[0]["object"] == "shelf board"
    assert res.collisions == len(res.contacts)
    assert not res.reached_goal
    front = BOARD_X - BOARD_DEPTH / 2
    assert front - sc.robot.radius - 0.03 < res.contacts[0]["x"] <= front - sc.robot.radius
    # never through the board: every pose keeps the robot's radius from it
    poses = np.array([q[:2] for q in res.trajectory])
    assert (board.signed_distance(poses) >= sc.robot.radius - 0.002).all()
    assert res.report()["contacts"] == res.contacts
    # each contact's arc went out on /travnav/contact, in the map frame, ahead of the robot
    clouds = [m for name, m in sent if name == "contact"]
    assert len(clouds) == len(res.contacts)
    pts = msgs.pointcloud2_to_points(clouds[0])
    assert clouds[0].header.frame_id == "map" and len(pts) == 13
    stop = np.array([res.contacts[0]["x"], res.contacts[0]["y"]])
    assert np.allclose(np.hypot(*(pts[:, :2] - stop).T), sc.robot.radius + 0.025, atol=1e-3)
    assert pts[:, 0].max() > stop[0] + sc.robot.radius


def test_the_sim_ros_bridge_reports_a_solid_the_node_had_cleared():
    # the instruction calls a solid panel passable; the node's costmap (played here: the SLAM
    # map with the panel's cells freed, as the action-aware layer does) lets the robot drive
    # at it; the bumper stops it and the contact says the panel was declared traversable and
    # its cells cleared
    from travnav.costmap.cost_values import FREE_SPACE
    from travnav.io import msgs
    from travnav.ros.sim_bridge import SimRosResult

    sc = _room([_panel(0.0, 1.5)], instruction="Go through the panel.")
    static = generate_static_map(sc)
    node_view = static.copy()
    panel = footprint_mask(static, [object_footprint(sc.objects[0], 0)],
                           dilate=static.resolution / 2)
    node_view.data[panel] = FREE_SPACE
    b, _sent = _bridge(sc, "plan")
    b.max_steps = 10  # 0.25 m a step: the panel's face is 1.95 m ahead
    b.costmap_msg = msgs.costmap_to_occupancy_grid(node_view, 0, "map")
    res = SimRosResult(scenario=sc.name)
    b._loop(sc, None, None, res)
    assert res.contacts
    assert all(c["object"] == "panel" and c["declared_traversable"] and c["cleared_before"]
               for c in res.contacts)
    fp = object_footprint(sc.objects[0], 0)
    poses = np.array([q[:2] for q in res.trajectory])
    assert (fp.signed_distance(poses) >= sc.robot.radius - 0.002).all()
    # the same panel left lethal in the node's costmap (inflated by the robot's radius, as
    # the node publishes it): the follower stops short of it and the bumper never fires
    inflated = static.copy()
    inflated.data[footprint_mask(static, [fp], dilate=sc.robot.radius + static.resolution)] = \
        LETHAL_OBSTACLE
    b, _sent = _bridge(sc, "plan")
    b.max_steps = 10
    b.costmap_msg = msgs.costmap_to_occupancy_grid(inflated, 0, "map")
    res = SimRosResult(scenario=sc.name)
    b._loop(sc, None, None, res)
    assert not res.contacts and res.collisions == 0
    assert res.final_pose is not None and res.final_pose[0] > 2.4  # it did drive up to it


def test_the_sim_ros_bridge_drives_under_a_board_above_the_robot():
    from travnav.ros.sim_bridge import SimRosResult

    sc = _board_room(0.5)
    b, sent = _bridge(sc, "plan")
    b.max_steps = 30
    res = SimRosResult(scenario=sc.name)
    b._loop(sc, None, None, res)
    assert not res.contacts and res.collisions == 0 and not sent
    assert res.reached_goal


def _overhang_over_ros(tmp_path, domain, contact_topic, max_steps):
    """sim-ros on the overhang (lab_curtain_1, the shelf board at 0.25-0.45 m, LiDAR at
    0.2 m) and travnav ros taking contacts on ``contact_topic``, in separate processes over
    real ROS 2 topics (shared memory only, the private ``domain``). Returns sim-ros's result,
    the contact clouds a probe saw on /travnav/contact, the node's last /travnav/costmap and
    its log."""
    import os

    from travnav.ros.params import params_yaml
    from travnav.ros.sim_bridge import CONTACT_TOPIC, scenario_params
    from travnav.ros.testing import NodeProcess, Probe, travnav_command

    tmp_path.mkdir(parents=True, exist_ok=True)
    d = yaml.safe_load(scenario_path("lab_curtain_1").read_text())
    d["robot"]["height"], d["sensors"]["lidar"]["height"] = 0.5, 0.2
    d["objects"].append({"name": "shelf board", "shape": "box", "pose": {"x": BOARD_X, "y": 2.5},
                         "size": {"l": BOARD_DEPTH, "w": 1.2, "h": 0.2}, "z": 0.25})
    scenario = tmp_path / "overhang.yaml"
    scenario.write_text(yaml.safe_dump(d))
    sc = parse_scenario(d, str(scenario))
    params = tmp_path / "params.yaml"
    params.write_text(params_yaml({**scenario_params(sc), "costmap_rate_hz": 20.0,
                                   "tf_timeout_s": 3.0, "detections_timeout_s": 3.0,
                                   "contact_topic": contact_topic}))
    procs: list[NodeProcess] = []
    try:
        with Probe(domain) as probe:
            contacts = probe.subscribe(CONTACT_TOPIC, "sensor_msgs/msg/PointCloud2")
            costmaps = probe.subscribe("/travnav/costmap", "nav_msgs/msg/OccupancyGrid")
            # sim-ros first: it waits for the node; the probe discovers its contact publisher
            # before the node starts and the run (a few seconds) begins, so no cloud is lost
            sim = NodeProcess(travnav_command("sim-ros", str(scenario), "--send-task",
                                              "--max-steps", str(max_steps),
                                              "--step-timeout", "10", "--wait-node", "90",
                                              "--out", str(tmp_path / "result.json")),
                              dict(os.environ), tmp_path / "sim.log")
            procs.append(sim)
            probe.wait_for(lambda: probe.node.count_publishers(CONTACT_TOPIC) > 0, 60.0,
                           f"sim-ros's {CONTACT_TOPIC} publisher\n{sim.output()}")
            node = NodeProcess(travnav_command("ros", "--params", str(params)),
                               dict(os.environ), tmp_path / "node.log")
            procs.append(node)
            assert sim.wait(240.0) == 0, sim.output()
            result = json.loads((tmp_path / "result.json").read_text())
            probe.wait_for(lambda: len(contacts) >= len(result["contacts"]), 10.0,
                           f"every contact cloud ({len(contacts)} so far); result {result}")
            probe.wait_for(lambda: bool(costmaps), 10.0, "the node's costmap")
            time.sleep(0.3)  # the costmap timer (20 Hz) publishes the last contact's marks
            costmap = costmaps[-1]
    finally:
        for proc in procs:
            proc.stop()
    return sc, result, list(contacts), costmap, node.output()


def test_sim_ros_over_ros_the_node_marks_each_bump_and_stops_bumping_the_board(tmp_path,
                                                                              monkeypatch):
    """Over real ROS 2 topics (shared memory only, a private domain: travnav.ros.testing's
    safe_env, as tests/test_ros_live.py) travnav ros plans through the shelf board it cannot
    see and sim-ros's bumper stops the robot at it, publishing each contact on
    /travnav/contact. A node deaf to that topic (contact_topic remapped) keeps planning
    through the board: the robot bumps the same spot step after step. The node that listens
    marks each contact lethal, replans, gets round the board and reaches the goal, each bump
    at a new place (as the in-process loop: 2 bumps)."""
    pytest.importorskip("rclpy")
    import importlib
    import shutil

    from travnav.ros.interfaces import build_interfaces
    from travnav.ros.params import NodeParams
    from travnav.ros.testing import random_domain, safe_env

    if shutil.which("cmake") is None:
        pytest.skip("cmake is needed to build tf2_msgs / vision_msgs")
    build_interfaces()
    importlib.invalidate_caches()
    domain = random_domain()
    for key, value in safe_env(domain, {}).items():
        monkeypatch.setenv(key, value)
    front = BOARD_X - BOARD_DEPTH / 2

    def spots(result):
        return np.array([[c["x"], c["y"]] for c in result["contacts"]])

    # before: the node does not hear the bumper (12 steps)
    sc, deaf, clouds, _cm, log = _overhang_over_ros(tmp_path / "deaf", domain,
                                                    "/travnav/contact_unheard", 12)
    assert deaf["timeouts"] == 0 and deaf["path_found"], deaf
    assert deaf["contacts"] and {c["object"] for c in deaf["contacts"]} == {"shelf board"}
    assert deaf["collisions"] == len(deaf["contacts"]) >= 4
    assert deaf["final_pose"][0] < front - sc.robot.radius + 1e-3
    assert len(clouds) == len(deaf["contacts"])
    assert all(msg.header.frame_id == "map" for msg in clouds)
    p = spots(deaf)
    # the same spot again and again: the last bumps are within 2 cm of each other
    assert np.hypot(*(p[-3:] - p[-1]).T).max() < 0.02
    assert "bumper contact" not in log

    # after: the node listens on /travnav/contact (the default)
    topic = NodeParams().contact_topic
    sc, heard, clouds, costmap, log = _overhang_over_ros(tmp_path / "heard", domain, topic, 60)
    assert heard["timeouts"] == 0 and heard["reached_goal"], heard
    assert {c["object"] for c in heard["contacts"]} == {"shelf board"}
    assert 1 <= len(heard["contacts"]) <= 3 and heard["collisions"] == len(heard["contacts"])
    assert len(heard["contacts"]) < len(deaf["contacts"])
    assert len(clouds) == len(heard["contacts"])
    p = spots(heard)
    if len(p) > 1:  # never the same spot twice: each bump is marked and planned round
        gaps = np.hypot(*(p[:, None, :] - p[None, :, :]).transpose(2, 0, 1))
        assert gaps[np.triu_indices(len(p), 1)].min() > 0.1
    # each contact logged once (warn, with its position) and its points lethal in the
    # node's published costmap (nav_msgs cost 100)
    warned = [ln for ln in log.splitlines() if "bumper contact at" in ln]
    assert len(warned) == len(heard["contacts"]) and all("WARN" in ln for ln in warned)
    from travnav.io import msgs
    from travnav.ros.core import occupancy_grid_to_costmap

    grid = occupancy_grid_to_costmap(costmap)
    for msg in clouds:
        for x, y, _z in msgs.pointcloud2_to_points(msg):
            cell = grid.world_to_map(float(x), float(y))
            assert cell is not None and grid.data[cell[1], cell[0]] == LETHAL_OBSTACLE
    print(f"over ROS, overhang: deaf node {len(deaf['contacts'])} contacts in "
          f"{deaf['steps']} steps; listening node {len(heard['contacts'])} contacts, goal "
          f"in {heard['steps']} steps")
