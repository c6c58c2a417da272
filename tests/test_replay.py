"""A simulated run recorded with --record and replayed through `travnav bag` gives the live
run's costmap cell for cell and the same path; the CLI writes what it promises."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from travnav.cli import app
from travnav.costmap import load_map, save_map
from travnav.instruction import get_parser
from travnav.io.bag import BagOptions
from travnav.io.replay import ReplayConfig, replay_bag
from travnav.io.typestore import typestore
from travnav.planning import PlannerConfig
from travnav.segmentation import SegmentationOptions
from travnav.sim.loop import costmap_config, parse_instruction_text, run_scenario, sim_detector
from travnav.sim.record import SimRecorder
from travnav.sim.scenario import load_scenario, scenario_path
from travnav.sim.static_map import static_map_for

STEPS = 40


def _record(name: str, tmp: Path, noise=None):
    sc = load_scenario(scenario_path(name))
    rec = SimRecorder(tmp / f"{name}.mcap")
    # Recorded detections are boxes (vision_msgs has no masks): the live run uses boxes too.
    run = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc, noise), max_steps=STEPS,
                       segmentation_options=SegmentationOptions(), recorder=rec)
    rec.close()
    save_map(static_map_for(sc), tmp / f"{name}_map.yaml")
    return sc, run, tmp / f"{name}.mcap", tmp / f"{name}_map.yaml"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["lab_curtain_1", "hospital_ward"])
def test_replay_of_a_recorded_run_gives_the_live_costmap_and_path(name, tmp_path):
    from travnav.perception.sim_detector import DetectorNoise

    sc, run, bag, map_yaml = _record(name, tmp_path, DetectorNoise(jitter=1.0, miss=0.1,
                                                                   seed=3))
    cfg = ReplayConfig(bag=BagOptions(), costmap=costmap_config(sc, action_aware=True),
                       segmentation=SegmentationOptions(),
                       planner=PlannerConfig(goal_tolerance=sc.goal.tolerance),
                       map_yaml=map_yaml)
    res = replay_bag(bag, cfg, detector=None, parser=get_parser("rules"))
    assert res.summary["frames"]["used"] == run.steps > 0
    assert res.summary["frames"]["skipped"] == {}
    np.testing.assert_array_equal(res.costmap.data, run.final_costmap.data)
    # the pose went through tf's quaternion: equal to the last bits of its yaw
    assert res.start == pytest.approx(run.final_pose, abs=1e-12)
    assert res.goal == (sc.goal.x, sc.goal.y)
    assert res.plan is not None and run.final_plan is not None
    assert res.plan.found == run.final_plan.found
    if res.plan.found:
        np.testing.assert_array_equal(res.plan.waypoints, run.final_plan.waypoints)
    assert res.parse.attributes == parse_instruction_text(sc.instruction).attributes


def test_demo_record_then_bag_cli(tmp_path):
    bag = tmp_path / "rec" / "rec.mcap"  # its folder is made, as --out's is
    res = CliRunner().invoke(app, ["demo", "lab_curtain_1", "--boxes", "--record", str(bag),
                                   "--max-steps", str(STEPS)])
    assert res.exit_code == 0, res.output
    assert bag.is_file() and not list(bag.parent.glob(".*partial*"))
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["bag", str(bag), "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "path: found" in res.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["frames"]["used"] == summary["frames"]["scans"] > 0
    assert summary["detections"] == "recorded"
    assert summary["instruction"]["applied"][0]["text"].startswith("Go through the curtain")
    assert summary["path"]["found"] is True
    for stage in ("segment", "costmap", "plan"):
        assert summary["timings_ms"][stage]["n"] > 0
    cm = load_map(out / "costmap.yaml")
    assert cm.data.shape[0] > 0
    # The output MCAP opens with rosbags and a third-party ROS 2 decoder (Foxglove's).
    from rosbags.highlevel import AnyReader

    with AnyReader([out / "travnav.mcap"], default_typestore=typestore()) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        assert types["/travnav/costmap"] == "nav_msgs/msg/OccupancyGrid"
        assert types["/travnav/plan"] == "nav_msgs/msg/Path"
        assert types["/travnav/points"] == "sensor_msgs/msg/PointCloud2"
        assert types["/travnav/detections"] == "vision_msgs/msg/Detection2DArray"
        assert types["/tf_static"] == "tf2_msgs/msg/TFMessage"
        grids = [reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages()
                 if c.topic == "/travnav/costmap"]
        values = set(np.unique(grids[-1].data).tolist())
        assert values <= set(range(-1, 101)) and 100 in values and 0 in values
    mcap_ros2 = pytest.importorskip("mcap_ros2.decoder")
    from mcap.reader import make_reader

    with (out / "travnav.mcap").open("rb") as fh:
        reader = make_reader(fh, decoder_factories=[mcap_ros2.DecoderFactory()])
        n = sum(1 for _ in reader.iter_decoded_messages(topics=["/travnav/points"]))
    assert n == summary["frames"]["used"]


def test_bag_cli_errors_are_clear(tmp_path):
    res = CliRunner().invoke(app, ["bag", str(tmp_path / "nope.mcap")])
    assert res.exit_code == 1 and "no such bag" in res.output
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all")
    res = CliRunner().invoke(app, ["bag", str(junk)])
    assert res.exit_code == 1 and "junk.mcap" in res.output
    assert "Traceback" not in res.output
    res = CliRunner().invoke(app, ["bag", str(junk), "--detector", "sim"])
    assert res.exit_code == 1 and "object ids" in res.output
    res = CliRunner().invoke(app, ["bag", str(junk), "--goal", "1,x"])
    assert res.exit_code == 1 and "--goal" in res.output


def test_demo_takes_the_parser_and_instruction_options(tmp_path):
    res = CliRunner().invoke(app, ["demo", "lab_curtain_1", "--out", str(tmp_path),
                                   "--max-steps", "12", "--instruction",
                                   "Watch out for the curtain.", "--parser", "rules"])
    assert res.exit_code == 0, res.output
    rep = json.loads((tmp_path / "report.json").read_text())
    assert rep["instruction_source"]["source"] == "option"
    assert rep["instruction_source"]["parse"]["landmarks"][0]["traversable"] is False
    assert rep["runs"]["action_aware"]["path_found"] is False
    res = CliRunner().invoke(app, ["demo", "lab_curtain_1", "--parser", "nope"])
    assert res.exit_code == 1 and "nope" in res.output
    res = CliRunner().invoke(app, ["demo", "lab_curtain_1", "--detector", "nope"])
    assert res.exit_code == 1 and "unknown detector backend" in res.output
    res = CliRunner().invoke(app, ["demo", "lab_curtain_1", "--detector", "owlv2",
                                   "--detector-noise", "jitter=2"])
    assert res.exit_code == 1 and "simulated detector only" in res.output
