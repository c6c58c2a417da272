"""`travnav ros` / `travnav sim-ros` command-line errors and the params file sim-ros writes
(no DDS: everything here is refused or done before rclpy starts)."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from travnav.cli import app
from travnav.ros.params import from_flat, read_params_yaml


def test_sim_ros_params_out_writes_the_scenarios_node_params(tmp_path):
    out = tmp_path / "ward.yaml"
    res = CliRunner().invoke(app, ["sim-ros", "hospital_ward", "--params-out", str(out)])
    assert res.exit_code == 0, res.output
    p = from_flat(read_params_yaml(out), source=str(out))
    assert p.costmap.robot_radius == 0.2 and p.costmap.obstacle_max_range == 5.0
    assert p.goal_tolerance == 0.3
    assert [s.split()[:2] for s in p.static_transforms] == [
        ["map", "odom"], ["base_link", "laser"], ["base_link", "camera_link"],
        ["camera_link", "camera_color_optical_frame"]]


def test_bad_params_files_and_arguments_are_refused_with_a_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("travnav:\n  ros__parameters:\n    costmap:\n      robot_radius: -2\n")
    res = CliRunner().invoke(app, ["ros", "--params", str(bad)])
    assert res.exit_code == 1 and "costmap.robot_radius" in res.output
    assert "Traceback" not in res.output
    res = CliRunner().invoke(app, ["ros", "--params", str(tmp_path / "missing.yaml")])
    assert res.exit_code == 1 and "missing.yaml" in res.output
    res = CliRunner().invoke(app, ["ros", "stray"])
    assert res.exit_code != 0 and "--ros-args" in res.output
    res = CliRunner().invoke(app, ["sim-ros", "no_such_scenario"])
    assert res.exit_code == 1 and "unknown scenario" in res.output
    res = CliRunner().invoke(app, ["sim-ros", "hospital_ward", "--drive", "legs"])
    assert res.exit_code == 1 and "--drive" in res.output


def test_build_interfaces_is_a_no_op_when_the_cached_build_is_current():
    pytest.importorskip("rclpy")
    from travnav.ros.interfaces import installed

    if not installed():
        pytest.skip("interfaces not built here (travnav ros --build-interfaces)")
    res = CliRunner().invoke(app, ["ros", "--build-interfaces"])
    assert res.exit_code == 0 and "already built" in res.output


def test_shm_profile_is_written_and_names_only_the_shared_memory_transport():
    from pathlib import Path

    res = CliRunner().invoke(app, ["ros", "--shm-profile"])
    assert res.exit_code == 0
    text = Path(res.output.strip()).read_text()
    assert "<type>SHM</type>" in text and "UDPv4" not in text
    assert "<useBuiltinTransports>false</useBuiltinTransports>" in text
