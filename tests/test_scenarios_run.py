"""End to end: every shipped scenario, baseline vs action-aware (the issue's acceptance test).

Baseline (action-aware layer off) must find no path, because the soft object separates start
and goal in the SLAM map; action-aware must reach the goal without a collision and without
freeing a single cell of a solid object."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from travnav.cli import app
from travnav.costmap.cost_values import LETHAL_OBSTACLE
from travnav.segmentation import SegmentationOptions
from travnav.sim.loop import (
    costmap_config,
    look_turns,
    parse_instruction_text,
    recovery_actions,
    run_both,
    run_scenario,
    sim_detector,
)
from travnav.sim.scenario import list_scenarios, load_scenario, parse_scenario, scenario_path
from travnav.sim.shapes import object_footprint
from travnav.sim.static_map import footprint_mask

pytestmark = pytest.mark.slow
STEPS = 60  # the scenarios need 20-51 steps


@pytest.mark.parametrize("name", list_scenarios())
def test_baseline_finds_no_path_and_action_aware_reaches_the_goal(name):
    sc = load_scenario(scenario_path(name))
    out = run_both(sc, parse_instruction_text(sc.instruction),
                   lambda: sim_detector(sc), max_steps=STEPS)
    base, aware = out.runs["baseline"], out.runs["action_aware"]
    if sc.expected.baseline_path_found:  # nothing in the SLAM map blocks the way (a floor gap)
        return _check_open_way(sc, base, aware)
    assert base.path_found is sc.expected.baseline_path_found is False
    assert not base.reached_goal and base.collisions == 0
    assert base.gave_up == "disconnected"  # it tried to recover (bounded) before giving up
    # look around, explore while that makes progress (observing a landmark it explored up
    # to takes explore steps), back up, wait, look again; that whole sequence again while it
    # fits in the budget, at most sim.recovery_retries times (nav2's RecoveryNode); give up
    exploring = ("explore", "observe")
    actions = [a for a in recovery_actions(sc) if a not in exploring]
    seq = [a for a in base.recoveries if a not in exploring]
    passes = len(seq) // len(actions)
    assert 1 <= passes <= 1 + sc.sim.recovery_retries and seq == actions * passes
    assert passes == 1 + sc.sim.recovery_retries or (
        STEPS - base.steps <= len(actions) + 1)  # fewer passes only where no more fit
    assert base.steps == len(base.recoveries) + 1
    assert sum(base.recoveries.count(a) for a in exploring) <= sc.sim.max_explore_steps * passes
    assert "observe" not in base.recoveries  # looking longer gains a plain costmap nothing
    assert actions.count("look") == 2 * look_turns(sc)[0] and "back_up" in actions
    # each step within the yaw-rate limit (looks turn through two full circles in all)
    yaws = np.unwrap([p[2] for p in base.trajectory])
    assert np.all(np.abs(np.diff(yaws)) <= sc.robot.max_yaw_rate * sc.sim.dt + 1e-9)
    # backing up never entered a cell it may not (the baseline stays clear of the wall)
    assert base.collisions == 0
    assert aware.reached_goal is sc.expected.action_aware_reaches_goal is True
    assert aware.collisions == sc.expected.collisions
    assert aware.success is (sc.expected.collisions == 0)
    if sc.expected.path_length_m is not None:
        lo, hi = sc.expected.path_length_m
        assert lo <= aware.path_length_m <= hi
    assert base.cleared_solid_cells == 0
    if sc.expected.collisions:  # a solid the map joins to a soft object: found by the bumper
        assert all(c["cleared_before"] and not c["declared_traversable"]
                   for c in aware.contacts)
        assert len(aware.contacts) == sc.expected.collisions
        return
    assert aware.cleared_solid_cells == 0 and not aware.contacts
    assert aware.min_clearance_m is not None and aware.min_clearance_m > 0
    assert aware.path_length_m >= np.hypot(sc.goal.x - sc.robot.start.x,
                                           sc.goal.y - sc.robot.start.y) - sc.goal.tolerance
    # the robot ends within the goal tolerance
    x, y, _ = aware.trajectory[-1]
    assert np.hypot(x - sc.goal.x, y - sc.goal.y) <= sc.goal.tolerance


def _check_open_way(sc, base, aware):
    """A scenario whose SLAM map leaves the way open (lab_curtain_floor_gap: the LiDAR scans
    under the curtain): both runs plan and drive it; each reaches the goal as expected, with
    the expected bumps, within the path-length window and without freeing a solid cell."""
    for run in (base, aware):
        assert run.path_found and run.gave_up is None
        assert run.reached_goal is sc.expected.action_aware_reaches_goal
        assert run.collisions == len(run.contacts) == sc.expected.collisions
        assert run.success is (sc.expected.action_aware_reaches_goal
                               and sc.expected.collisions == 0)
        assert run.cleared_solid_cells == 0
        if sc.expected.path_length_m is not None:
            lo, hi = sc.expected.path_length_m
            assert lo <= run.path_length_m <= hi
        x, y, _ = run.trajectory[-1]
        if run.reached_goal:
            assert np.hypot(x - sc.goal.x, y - sc.goal.y) <= sc.goal.tolerance


def _object_cells(sc, costmap, index):
    """Cells the object touches in the static map's sense (centre within half a cell), less
    those a soft object touches too (as travnav.sim.static_map.solid_mask)."""
    cells = footprint_mask(costmap, [object_footprint(sc.objects[index], index)],
                           dilate=costmap.resolution / 2)
    if sc.objects[index].solid:
        soft = [object_footprint(o, i) for i, o in enumerate(sc.objects) if not o.solid]
        cells &= ~footprint_mask(costmap, soft, dilate=costmap.resolution / 2 + 1e-9)
    return cells


@pytest.mark.parametrize("instruction,masks", [
    ("Go through the curtain and watch out the chair.", True),  # the chair told to avoid
    ("Go through the curtain and watch out the chair.", False),  # ... with the paper's boxes
    ("Go through the curtain.", True),  # the chair not mentioned: it is environment
])
def test_a_solid_object_stays_a_wall(instruction, masks):
    sc = load_scenario(scenario_path("lab_curtain_1"))
    run = run_scenario(sc, "action_aware", parse_instruction_text(instruction),
                       detector=sim_detector(sc), max_steps=STEPS,
                       segmentation_options=SegmentationOptions(use_masks=masks))
    assert run.reached_goal and run.collisions == 0
    for i, obj in enumerate(sc.objects):
        cells = _object_cells(sc, run.final_costmap, i)
        if obj.solid:
            assert (run.final_costmap.data[cells] == LETHAL_OBSTACLE).all(), obj.name
            assert not run.final_cleared[cells].any(), obj.name
    # and the curtain really was opened: some of its cells are cleared
    soft = [i for i, o in enumerate(sc.objects) if not o.solid]
    assert run.final_cleared[_object_cells(sc, run.final_costmap, soft[0])].any()


def test_papers_box_rule_clears_an_unmentioned_object_before_the_curtain():
    # the paper's box rule without the depth gate and the static-map agreement: the chair's
    # LiDAR points fall inside the curtain's box, so the box rule frees chair cells (the
    # safety metric catches it); the defaults clear none of them
    sc = load_scenario(scenario_path("lab_curtain_1"))
    parse = parse_instruction_text("Go through the curtain.")
    cm = costmap_config(sc, True).model_copy(update={"static_map_agreement": False})
    run = run_scenario(sc, "action_aware", parse, detector=sim_detector(sc), max_steps=STEPS,
                       costmap=cm, segmentation_options=SegmentationOptions(depth_gate_m=None))
    assert run.cleared_solid_cells > 0
    safe = run_scenario(sc, "action_aware", parse, detector=sim_detector(sc), max_steps=STEPS,
                        segmentation_options=SegmentationOptions())
    assert safe.cleared_solid_cells == 0 and safe.reached_goal


def _solid_panel(x):
    """lab_curtain_1 with its curtain made a solid 2 cm panel at ``x`` that the instruction
    (wrongly) calls passable."""
    d = yaml.safe_load(scenario_path("lab_curtain_1").read_text())
    d["objects"][0]["solid"] = True
    d["objects"][0]["pose"]["x"] = x
    return parse_scenario(d, "solid_panel")


def test_driving_through_a_solid_object_is_a_collision_and_a_cleared_solid_cell():
    # the instruction calls a solid panel passable: the action-aware layer clears it and the
    # robot drives into it. The bumper stops it at the panel (it never drives through), the
    # ground-truth metrics say so (no monitor that always reports 0 passes this), and the
    # report names the object that was declared traversable; the contact layer keeps it
    # lethal, so the robot does not reach the goal through it.
    sc = _solid_panel(3.525)  # on a cell centre
    run = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc),
                       max_steps=STEPS)
    assert run.collisions >= 1 and not run.success
    assert run.contacts[0]["object"] == "blue curtain"
    assert run.contacts[0]["declared_traversable"] and run.contacts[0]["cleared_before"]
    assert run.min_clearance_m is not None and -1e-6 < run.min_clearance_m < 0.05
    assert run.cleared_solid_cells > 0
    assert all(x < 3.525 - sc.robot.radius + 1e-6 for x, _, _ in run.trajectory)


def test_cleared_solid_cells_counts_a_thin_off_centre_solid_object():
    # a 2 cm panel between two cell centres: no cell centre lies inside it, yet the static map
    # marks a column of cells (within half a cell) and the layer clears them
    sc = _solid_panel(3.5)
    run = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc),
                       max_steps=STEPS)
    panel = _object_cells(sc, run.final_costmap, 0)
    assert panel.any()
    assert run.cleared_solid_cells >= int(np.count_nonzero(run.final_cleared & panel)) > 0


def test_smallest_allowed_inflation_still_keeps_clear_of_the_avoided_sign():
    # the reviewer's case: mrc_medical with inflation 0 drove through the warning sign. The
    # schema now requires inflation_radius >= robot.radius; at exactly that the robot must keep
    # clear of every untraversable object
    d = yaml.safe_load(scenario_path("mrc_medical").read_text())
    d["costmap"] = {"inflation_radius": d["robot"]["radius"]}
    sc = parse_scenario(d, "tight_inflation")
    run = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc),
                       max_steps=STEPS)
    assert run.reached_goal and run.collisions == 0
    assert run.min_clearance_m is not None and run.min_clearance_m >= 0


def test_told_to_avoid_the_soft_object_the_robot_does_not_pass():
    # the instruction, not the simulator, decides: avoiding the curtain leaves no way through
    sc = load_scenario(scenario_path("lab_curtain_1"))
    run = run_scenario(sc, "action_aware", parse_instruction_text("Watch out for the curtain."),
                       detector=sim_detector(sc),
                       max_steps=STEPS)
    assert not run.path_found and not run.reached_goal and run.cleared_solid_cells == 0


def test_demo_cli_writes_the_report_and_figures(tmp_path):
    res = CliRunner().invoke(app, ["demo", "hospital_ward", "--out", str(tmp_path),
                                   "--max-steps", str(STEPS)])
    assert res.exit_code == 0, res.output
    rep = json.loads((tmp_path / "report.json").read_text())
    assert set(rep) == {"scenario", "instruction", "landmarks", "runs", "instruction_source",
                        "detector"}
    assert rep["detector"] == "sim"
    assert rep["scenario"] == "hospital_ward"
    src = rep["instruction_source"]  # the text and the parse that were used
    assert src["source"] == "scenario" and src["parser"] == "rules"
    assert src["text"] == rep["instruction"]
    assert src["parse"]["landmarks"] == rep["landmarks"]
    assert rep["landmarks"][0]["name"] == "orange wooden wall"
    assert rep["landmarks"][0]["traversable"] is True
    keys = {"path_found", "reached_goal", "success", "collisions", "contacts", "gave_up",
            "recoveries", "driven_path", "path_length_m", "steps", "min_clearance_m",
            "cleared_solid_cells", "wall_time_s"}
    assert set(rep["runs"]) == {"baseline", "action_aware"}
    for r in rep["runs"].values():
        assert set(r) == keys
    assert rep["runs"]["baseline"]["path_found"] is False
    assert rep["runs"]["baseline"]["path_length_m"] is None
    assert rep["runs"]["action_aware"]["reached_goal"] is True
    aware = rep["runs"]["action_aware"]
    assert aware["success"] is True and aware["contacts"] == [] and aware["gave_up"] is None
    assert len(aware["driven_path"]) == aware["steps"] + 1  # start + one pose per step
    assert aware["driven_path"][0] == [1.0, 3.0]  # the scenario's start
    assert rep["runs"]["baseline"]["gave_up"] == "disconnected"
    for png in ("camera_detections.png", "birdseye_points.png", "costmap_baseline.png",
                "costmap_action_aware.png"):
        assert (tmp_path / png).stat().st_size > 1000
    assert "action_aware" in res.output and "baseline" in res.output


def test_run_cli_with_instruction_override_and_noise(tmp_path):
    f = scenario_path("mrc_medical")
    res = CliRunner().invoke(app, ["run", str(f), "--out", str(tmp_path), "--max-steps", "12",
                                   "--instruction", "Stay away from the curtain.",
                                   "--detector-noise", "jitter=1,miss=0.1,seed=2"])
    assert res.exit_code == 0, res.output
    rep = json.loads((tmp_path / "report.json").read_text())
    assert rep["instruction"] == "Stay away from the curtain."
    assert rep["runs"]["action_aware"]["path_found"] is False
    bad = CliRunner().invoke(app, ["run", str(f), "--detector-noise", "wobble=1"])
    assert bad.exit_code == 1 and "wobble" in bad.output
    missing = CliRunner().invoke(app, ["demo", "no_such_scenario"])
    assert missing.exit_code == 1 and "unknown scenario" in missing.output


def test_static_map_round_trips_through_map_server_files(tmp_path):
    # the generated SLAM map saved as map_server PGM/YAML and given back as map.file
    import yaml

    from travnav.costmap import load_map, save_map
    from travnav.sim.static_map import generate_static_map

    src = scenario_path("lab_curtain_1")
    sc = load_scenario(src)
    cm = generate_static_map(sc)
    save_map(cm, tmp_path / "lab.yaml")
    back = load_map(tmp_path / "lab.yaml")
    np.testing.assert_array_equal(back.data, cm.data)
    assert (back.origin_x, back.origin_y, back.resolution) == (cm.origin_x, cm.origin_y,
                                                               cm.resolution)
    data = yaml.safe_load(src.read_text())
    data["map"] = {"file": "lab.yaml"}
    f = tmp_path / "from_file.yaml"
    f.write_text(yaml.safe_dump(data))
    run = run_scenario(load_scenario(f), "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(load_scenario(f)),
                       max_steps=STEPS)
    assert run.reached_goal and run.collisions == 0 and run.cleared_solid_cells == 0


@pytest.mark.parametrize(("avoid", "gate", "safe"), [
    ((), None, False),  # boxes only: the person's points fall in the curtain's box: cleared
    (("person", "chair"), None, True),  # the always-avoid prompts find the person
    ((), 0.3, True),  # the span-checked depth gate: the person is in front of the surface
])
def test_an_unmentioned_person_before_the_curtain_with_boxes_only(avoid, gate, safe):
    """Boxes only, as Grounding DINO gives them: a person standing in front of the curtain the
    robot may pass (lab_curtain_person). Noise-free, with the static-map agreement and the
    depth walk off (a mapped person's hits show no far side within the curtain's depth, so
    they would not vote either) so each remedy shows alone; under detector noise see
    benchmarks/noise_sweep.py."""
    sc = load_scenario(scenario_path("lab_curtain_person"))
    parse = parse_instruction_text(sc.instruction).with_avoid(avoid)
    cm = costmap_config(sc, True).model_copy(update={"static_map_agreement": False,
                                                     "traversable_depth_m": 0.0})
    run = run_scenario(sc, "action_aware", parse, detector=sim_detector(sc, masks=False),
                       max_steps=STEPS, costmap=cm,
                       segmentation_options=SegmentationOptions(depth_gate_m=gate))
    person = _object_cells(sc, run.final_costmap, 1)
    assert run.collisions == 0
    if safe:
        assert run.reached_goal and run.cleared_solid_cells == 0
        assert not run.final_cleared[person].any()
    else:
        assert run.cleared_solid_cells > 0 and run.final_cleared[person].any()
