"""The simulated world: the camera agrees with travnav.geometry's pinhole model, depth is in
metres, the LiDAR reports hits and no-hits in both frames, and the static map sees soft objects
as occupied, the way a SLAM map would."""

from __future__ import annotations

import math

import numpy as np
import pytest

from travnav.costmap.cost_values import FREE_SPACE, LETHAL_OBSTACLE, NO_INFORMATION
from travnav.geometry import PinholeCamera, apply_transform, project
from travnav.sim.scenario import parse_scenario
from travnav.sim.static_map import generate_static_map, solid_mask
from travnav.sim.world import NOTHING, STRUCTURE, SimWorld


def _scenario(objects, camera_pose=None, lidar=None, size=(8.0, 6.0)):
    cam = {"fx": 170.0, "fy": 150.0, "cx": 150.0, "cy": 125.0, "width": 320, "height": 240}
    if camera_pose:
        cam["pose"] = camera_pose
    return parse_scenario({
        "name": "t", "world": {"size": list(size)}, "objects": objects,
        "robot": {"start": {"x": 1.0, "y": 3.0}},
        "sensors": {"camera": cam, "lidar": lidar or {"fov": 6.283185307179586, "beams": 720}},
        "goal": {"x": 7.0, "y": 3.0}, "instruction": "go"}, source="test")


def _cube(x, y, z_top=0.5, s=0.06, name="marker"):
    # a small box standing on the floor: its top face centre is at height z_top
    return {"name": name, "shape": "box", "pose": {"x": x, "y": y},
            "size": {"l": s, "w": s, "h": z_top}, "colour": [1, 0, 0, 1]}


@pytest.mark.parametrize("pose,cam_pose", [
    ((1.0, 3.0, 0.0), {"xyz": [0.1, 0.0, 0.4], "rpy": [0.0, 0.0, 0.0]}),
    ((1.5, 2.5, 0.3), {"xyz": [0.05, 0.02, 0.6], "rpy": [0.02, 0.15, -0.1]}),
])
def test_rendered_pixels_agree_with_pinhole_projection(pose, cam_pose):
    # tall thin posts: the column of each post's pixels must sit where geometry.project puts
    # the post's axis, and a point on the post at LiDAR height must land on the post's pixels
    posts = [(4.0, 3.4), (3.5, 1.8), (5.5, 4.2), (3.2, 2.7)]
    sc = _scenario([_cube(x, y, z_top=1.5, s=0.08, name=f"post{i}")
                    for i, (x, y) in enumerate(posts)], camera_pose=cam_pose)
    cam = sc.sensors.camera
    pin = PinholeCamera(fx=cam.fx, fy=cam.fy, cx=cam.cx, cy=cam.cy, width=cam.width,
                        height=cam.height)
    with SimWorld(sc) as world:
        frame = world.render(pose)
        T_lidar_world = np.linalg.inv(world.T_world_lidar(pose))
    h = sc.sensors.lidar.height
    pts_w = np.array([[x, y, h] for x, y in posts])
    proj = project(apply_transform(T_lidar_world, pts_w), pin, sc.T_cam_lidar())
    checked = 0
    for i in range(len(posts)):
        if not proj.valid[i]:
            continue
        u, v = proj.u[i], proj.v[i]
        mask = frame.object_ids == i
        # geometry's convention: the point lies in pixel (floor(u), floor(v))
        assert mask[int(np.floor(v)), int(np.floor(u))], f"post {i}: pixel not on the post"
        # the post's pixels in that row are centred on u (pixel j's centre is j + 0.5)
        cols = np.flatnonzero(mask[int(np.floor(v))])
        assert abs(cols.mean() + 0.5 - u) < 0.75
        checked += 1
    assert checked >= 3


def test_depth_is_metric_along_optical_axis():
    sc = _scenario([{"name": "board", "pose": {"x": 4.0, "y": 3.0},
                     "size": {"l": 0.1, "w": 2.0, "h": 1.5}}])
    with SimWorld(sc) as world:
        frame = world.render((1.0, 3.0, 0.0))
    cam = sc.sensors.camera
    # camera at x = 1.0 (no offset), board's front face at x = 3.95
    d = frame.depth[int(cam.cy), int(cam.cx)]
    assert frame.object_ids[int(cam.cy), int(cam.cx)] == 0
    assert d == pytest.approx(2.95, abs=0.01)
    assert np.isinf(frame.depth[frame.object_ids == NOTHING]).all()
    assert frame.rgb.shape == (cam.height, cam.width, 3) and frame.rgb.dtype == np.uint8


def test_lidar_hits_in_both_frames_and_flags_no_hits():
    sc = _scenario([{"name": "box", "pose": {"x": 3.0, "y": 3.0},
                     "size": {"l": 0.2, "w": 0.2, "h": 1.0}}],
                   lidar={"fov": 2 * math.pi, "beams": 720, "max_range": 5.0, "height": 0.3})
    pose = (1.0, 3.0, 0.5)
    with SimWorld(sc) as world:
        scan = world.scan(pose)
        T = world.T_world_lidar(pose)
    np.testing.assert_allclose(apply_transform(T, scan.points_lidar), scan.points_world,
                               atol=1e-9)
    np.testing.assert_allclose(scan.points_world[:, 2], 0.3, atol=1e-9)
    # beams towards the box (world bearing 0) hit it at 1.9 m
    bearing = np.arctan2(scan.points_world[:, 1] - 3.0, scan.points_world[:, 0] - 1.0)
    front = scan.hit & (np.abs(bearing) < 0.02)
    assert front.any()
    assert (scan.object_ids[front] == 0).all()
    np.testing.assert_allclose(scan.ranges[front], 1.9 / np.cos(bearing[front]), atol=1e-3)
    # past the box the far wall is over 7 m away: beyond max range, reported as no hit
    back = np.abs(bearing - 0.3) < 0.05
    assert back.any() and not scan.hit[back].any()
    assert np.isinf(scan.ranges[back]).all()
    np.testing.assert_allclose(np.linalg.norm(scan.points_lidar[back], axis=1), 5.0)
    assert (scan.object_ids[back] == NOTHING).all()
    # everything else the beams hit is the room's walls
    assert (scan.object_ids[scan.hit & (scan.object_ids != 0)] == STRUCTURE).all()


def test_static_map_sees_soft_objects_as_occupied():
    sc = _scenario([
        {"name": "curtain", "pose": {"x": 4.025, "y": 3.0}, "size": {"l": 0.02, "w": 6.0, "h": 2},
         "solid": False},
        {"name": "table", "pose": {"x": 2.0, "y": 1.0}, "size": {"l": 1.0, "w": 0.5, "h": 0.7}},
    ])
    cm = generate_static_map(sc)
    assert cm.resolution == 0.05
    assert cm.cost_at(4.025, 2.0) == LETHAL_OBSTACLE
    assert cm.cost_at(3.975, 2.0) == FREE_SPACE  # a thin curtain is one cell thick
    assert cm.cost_at(2.0, 1.0) == LETHAL_OBSTACLE
    assert cm.cost_at(1.0, 3.0) == FREE_SPACE
    assert cm.cost_at(-0.05, 3.0) == LETHAL_OBSTACLE  # perimeter wall
    assert cm.cost_at(-0.3, 3.0) == NO_INFORMATION  # outside the walls
    solid = solid_mask(sc, cm)
    c = cm.world_to_map(4.025, 2.0)
    assert not solid[c[1], c[0]]  # the curtain is not solid
    t = cm.world_to_map(2.0, 1.0)
    assert solid[t[1], t[0]]
