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


def test_given_extrinsic_must_be_rigid(tmp_path):
    p = _write(tmp_path, lambda d: d["sensors"].update(T_cam_lidar=[[2, 0, 0, 0], [0, 1, 0, 0],
                                                                    [0, 0, 1, 0], [0, 0, 0, 1]]))
    with pytest.raises(ConfigError) as ei:
        load_scenario(p)
    assert ei.value.field == "sensors.T_cam_lidar"
