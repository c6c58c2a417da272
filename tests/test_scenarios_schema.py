"""Scenario files: every shipped one validates, and bad files fail naming file, field, value."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from travnav.errors import ConfigError
from travnav.geometry import T_OPTICAL_FROM_BODY, apply_transform
from travnav.sim.scenario import list_scenarios, load_scenario, scenario_path

SHIPPED = list_scenarios()


def test_the_papers_scenarios_are_shipped():
    expected = {"hospital_ward", "lab_curtain_1", "lab_curtain_2", "lab_curtain_3",
                "lab_curtain_4", "lab_grass", "mrc_medical"}
    assert expected <= set(SHIPPED)


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_scenario_validates(name):
    sc = load_scenario(scenario_path(name))
    assert sc.name == name
    assert any(not o.solid for o in sc.objects), "each scenario has a soft object to pass"
    assert any(o.solid for o in sc.objects)
    assert sc.instruction


def _write(tmp_path: Path, mutate) -> Path:
    data = yaml.safe_load(scenario_path("hospital_ward").read_text())
    mutate(data)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


@pytest.mark.parametrize("mutate,field,value", [
    (lambda d: d["robot"].update(radius=-0.2), "robot.radius", -0.2),
    (lambda d: d["objects"][0].update(shape="sphere"), "objects.0.shape", "sphere"),
    (lambda d: d["sensors"]["camera"].update(width="wide"), "sensors.camera.width", "wide"),
    (lambda d: d["goal"].update(x=float("nan")), "goal.x", None),
    (lambda d: d["objects"][1]["size"].pop("h"), "objects.1.size.h", None),
    (lambda d: d.update(colour_of_sky="blue"), "colour_of_sky", "blue"),
    (lambda d: d["sensors"]["lidar"].update(seed=-1), "sensors.lidar.seed", -1),
    (lambda d: d["sensors"]["camera"].update(cx=5000.0), "sensors.camera.cx", 5000.0),
    (lambda d: d["sensors"]["camera"].update(cy=-3.0), "sensors.camera.cy", -3.0),
    (lambda d: d.update(map={"resolution": 1e-4}), "map.resolution", 1e-4),
    (lambda d: d.update(costmap={"inflation_radius": 0.1}), "costmap.inflation_radius", 0.1),
    # hospital_ward's cabinet: a box at (7.5, 1.0), 0.5 along x, 1.0 along y
    (lambda d: d["robot"].update(start={"x": 7.5, "y": 1.0}), "robot.start",
     {"x": 7.5, "y": 1.0}),
    (lambda d: d["robot"].update(start={"x": 7.175, "y": 1.0}), "robot.start",  # 0.075 m off
     {"x": 7.175, "y": 1.0}),
    (lambda d: d["goal"].update(x=0.1, y=3.0), "goal", {"x": 0.1, "y": 3.0}),  # the room wall
    (lambda d: d["objects"][0].update(z=-0.1), "objects.0.z", -0.1),
    (lambda d: d["objects"][0].update(z=float("inf")), "objects.0.z", None),
    (lambda d: d["robot"].update(height=0.0), "robot.height", 0.0),
    # the cabinet lifted to 0.49 m still reaches a 0.5 m robot standing under it
    (lambda d: (d["objects"][5].update(z=0.49), d["robot"].update(
        start={"x": 7.5, "y": 1.0}, height=0.5)), "robot.start", {"x": 7.5, "y": 1.0}),
])
def test_schema_errors_name_file_field_and_value(tmp_path, mutate, field, value):
    p = _write(tmp_path, mutate)
    with pytest.raises(ConfigError) as ei:
        load_scenario(p)
    err = ei.value
    assert err.source == str(p)
    assert err.field == field
    assert str(p) in str(err) and field in str(err)
    if value is not None:
        assert err.value == value
        assert repr(value) in str(err)


def test_the_robot_may_start_under_a_solid_object_above_its_height(tmp_path):
    # hospital_ward's cabinet lifted to 0.5 m over a 0.5 m robot: a table top, not an obstacle
    p = _write(tmp_path, lambda d: (d["objects"][5].update(z=0.5), d["robot"].update(
        start={"x": 7.5, "y": 1.0}, height=0.5)))
    sc = load_scenario(p)
    assert sc.objects[5].name == "cabinet"
    assert sc.objects[5].z == 0.5 and sc.objects[5].top == 0.5 + sc.objects[5].size.h
    assert sc.robot.height == 0.5


def test_messages_come_from_the_shared_converter(tmp_path):
    # parse_scenario uses travnav.errors.config_error_from_validation: pydantic's "Value
    # error, " prefix is gone and a whole-file check names the field, not the model
    p = _write(tmp_path, lambda d: d["world"].update(
        walls=[{"start": [1.0, 1.0], "end": [1.0, 1.0]}]))
    with pytest.raises(ConfigError) as ei:
        load_scenario(p)
    assert ei.value.field == "world.walls.0"
    assert "wall start and end must differ" in str(ei.value)
    assert "Value error" not in str(ei.value)


def test_goal_outside_the_room_is_rejected(tmp_path):
    p = _write(tmp_path, lambda d: d["goal"].update(x=42.0))
    with pytest.raises(ConfigError, match="outside the room"):
        load_scenario(p)


def test_unreadable_and_non_mapping_files(tmp_path):
    with pytest.raises(ConfigError, match="cannot read"):
        load_scenario(tmp_path / "missing.yaml")
    p = tmp_path / "list.yaml"
    p.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="mapping"):
        load_scenario(p)
    p.write_text("name: [unclosed\n")
    with pytest.raises(ConfigError, match="YAML"):
        load_scenario(p)
    with pytest.raises(ConfigError, match="unknown scenario"):
        scenario_path("no_such_scenario")


def test_derived_extrinsic_maps_lidar_points_into_the_optical_frame():
    sc = load_scenario(scenario_path("hospital_ward"))
    T = sc.T_cam_lidar()
    # a point 2 m ahead of the LiDAR is 2 m along the optical axis, below the camera by the
    # height difference (optical y points down)
    dz = sc.sensors.camera.pose.xyz[2] - sc.sensors.lidar.height
    q = apply_transform(T, np.array([[2.0 - sc.sensors.camera.pose.xyz[0], 0.0, 0.0]]))
    np.testing.assert_allclose(q[0], [0.0, dz, 2.0 - sc.sensors.camera.pose.xyz[0]], atol=1e-9)
    # and the rotation part is the body -> optical convention for a level camera
    np.testing.assert_allclose(T[:3, :3], T_OPTICAL_FROM_BODY[:3, :3], atol=1e-12)


def test_a_given_extrinsic_must_agree_with_the_sensor_poses(tmp_path):
    # the renderer uses the poses, so a T_cam_lidar that disagrees would silently misplace
    # every projected point; the derived one itself is accepted
    sc = load_scenario(scenario_path("lab_curtain_1"))
    derived = sc.T_cam_lidar().tolist()
    data = yaml.safe_load(scenario_path("lab_curtain_1").read_text())
    data["sensors"]["T_cam_lidar"] = derived
    ok = tmp_path / "ok.yaml"
    ok.write_text(yaml.safe_dump(data))
    np.testing.assert_allclose(load_scenario(ok).T_cam_lidar(), derived)
    bad = [row[:] for row in derived]
    bad[1][3] += 0.48  # the camera half a metre off
    data["sensors"]["T_cam_lidar"] = bad
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match="disagrees") as ei:
        load_scenario(p)
    assert ei.value.field == "sensors.T_cam_lidar" and ei.value.source == str(p)


def test_missing_map_file_names_the_scenario_and_field(tmp_path):
    from travnav.sim.static_map import static_map_for

    p = _write(tmp_path, lambda d: d.update(map={"file": "nope.yaml"}))
    with pytest.raises(ConfigError) as ei:
        static_map_for(load_scenario(p))
    err = ei.value
    assert (err.source, err.field, err.value) == (str(p), "map.file", "nope.yaml")
    assert str(tmp_path / "nope.yaml") in str(err)


def test_given_extrinsic_must_be_rigid(tmp_path):
    p = _write(tmp_path, lambda d: d["sensors"].update(T_cam_lidar=[[2, 0, 0, 0], [0, 1, 0, 0],
                                                                    [0, 0, 1, 0], [0, 0, 0, 1]]))
    with pytest.raises(ConfigError) as ei:
        load_scenario(p)
    assert ei.value.field == "sensors.T_cam_lidar"


def test_a_scenario_built_directly_raises_config_errors_too():
    """Scenario(**data) (not only parse_scenario) names the class and the field."""
    from travnav.sim.scenario import Scenario, parse_scenario

    data = yaml.safe_load(scenario_path("lab_curtain_1").read_text())
    data["robot"]["radius"] = -1
    with pytest.raises(ConfigError, match=r"^Scenario: field 'robot.radius'"):
        Scenario(**data)
    with pytest.raises(ConfigError, match=r"^mine.yaml: field 'robot.radius'.*\(got -1\)"):
        parse_scenario(data, "mine.yaml")
