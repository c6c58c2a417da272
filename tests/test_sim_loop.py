"""The loop's safety machinery on its own: the ground-truth collision/clearance monitor, the
path follower (never into a lethal/unknown cell, one yaw allowance per step), the look-around,
the solid-cell metric's mask, and seeded detector noise in a whole run."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from travnav.costmap import Costmap2D, LayeredCostmap
from travnav.costmap.cost_values import (
    FREE_SPACE,
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
    NO_INFORMATION,
)
from travnav.navigator import Navigator
from travnav.perception.sim_detector import DetectorNoise
from travnav.planning.types import Path, PlannerConfig
from travnav.sim.loop import (
    APPROACH_M,
    EXPLORE_PATIENCE_STEPS,
    MAX_RESETS,
    PROGRESS_M,
    _explore,
    _face,
    _follow,
    _Monitor,
    _Progress,
    _Recovery,
    boxed_hits,
    costmap_config,
    explore_target,
    look_turns,
    parse_instruction_text,
    recovery_actions,
    run_scenario,
    seen_cleared,
    sim_detector,
)
from travnav.sim.scenario import list_scenarios, load_scenario, parse_scenario, scenario_path
from travnav.sim.shapes import all_footprints
from travnav.sim.static_map import footprint_mask, generate_static_map, solid_mask


def _scenario(mutate=None):
    d = yaml.safe_load(scenario_path("lab_curtain_1").read_text())
    if mutate is not None:
        mutate(d)
    return parse_scenario(d, "test")


def _with_crate(d):
    # a 0.4 m x 0.4 m solid crate centred at (1.0, 1.0), axis-aligned
    d["objects"].append({"name": "crate", "pose": {"x": 1.0, "y": 1.0}, "solid": True,
                         "size": {"l": 0.4, "w": 0.4, "h": 0.5}})


def _path(points) -> Path:
    wp = np.asarray(points, dtype=float)
    return Path(waypoints=wp, cells=np.zeros((len(wp), 2), int), cost=0.0,
                length_m=float(np.sum(np.hypot(*np.diff(wp, axis=0).T))), expansions=0,
                time_ms=0.0)


def _free_map(value=int(FREE_SPACE)) -> Costmap2D:
    return Costmap2D.filled(100, 100, 0.05, origin_x=-2.5, origin_y=-2.5, value=value)


# --- the ground-truth monitor ---------------------------------------------------------------

def test_monitor_counts_driving_into_a_box_and_its_clearance():
    sc = _scenario(_with_crate)
    crate = len(sc.objects) - 1
    mon = _Monitor(sc, avoid=[])
    r = sc.robot.radius  # 0.2: contact once the centre passes x = 0.8 - 0.2 = 0.6
    mon.visit(np.array([[0.3, 1.0], [0.5, 1.0]]))
    assert mon.collisions == 0
    # clearance so far: the crate's face at x = 0.8 minus the centre at 0.5, minus the radius;
    # the chair and the other solids of lab_curtain_1 are further away
    assert mon.min_clearance == pytest.approx(0.8 - 0.5 - r)
    mon.visit(np.array([[0.65, 1.0], [0.9, 1.0], [1.0, 1.0]]))  # into the crate
    assert mon.collisions == 1
    # at the crate's centre the nearest face is 0.2 m away: signed distance -0.2, minus r
    assert mon.min_clearance == pytest.approx(-0.2 - r)
    mon.visit(np.array([[0.5, 1.0], [0.3, 1.0]]))  # out again: still one contact
    assert mon.collisions == 1
    mon.visit(np.array([[0.7, 1.0]]))  # and in once more: a second one
    assert mon.collisions == 2
    assert sc.objects[crate].name == "crate"


def test_monitor_soft_objects_count_for_clearance_only_when_told_to_avoid():
    sc = _scenario()
    curtain = next(i for i, o in enumerate(sc.objects) if not o.solid)
    c = sc.objects[curtain].pose
    inside = np.array([[c.x, c.y]])
    passable = _Monitor(sc, avoid=[])
    passable.visit(inside)
    assert passable.collisions == 0 and passable.min_clearance > 0  # passing a curtain is fine
    avoided = _Monitor(sc, avoid=[curtain])
    avoided.visit(inside)
    assert avoided.collisions == 0  # soft: no physical contact ...
    assert avoided.min_clearance < 0  # ... but the robot is where it was told not to be


# --- the follower ---------------------------------------------------------------------------

@pytest.mark.parametrize("blocker", [int(LETHAL_OBSTACLE), int(NO_INFORMATION),
                                     int(INSCRIBED_INFLATED_OBSTACLE)])
def test_follow_stops_before_a_lethal_or_unknown_cell_on_the_path(blocker):
    sc = _scenario()
    cm = _free_map()
    cell = cm.world_to_map(0.12, 0.0)
    cm.data[cell[1], cell[0]] = blocker  # cell spanning x in [0.1, 0.15) on the path
    pose, passed = _follow((0.0, 0.0, 0.0), _path([[0.0, 0.0], [1.0, 0.0]]), sc, cm, sc.sim.dt)
    assert sc.robot.max_speed * sc.sim.dt > 0.15  # it would have passed the cell unblocked
    assert pose[0] < 0.1
    assert all(cm.cost_at(float(x), float(y)) < INSCRIBED_INFLATED_OBSTACLE for x, y in passed)


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n_bad=st.integers(1, 40))
def test_follow_never_enters_a_lethal_or_unknown_cell(seed, n_bad):
    rng = np.random.default_rng(seed)
    sc = _scenario()
    cm = _free_map()
    bad = rng.integers(35, 65, size=(n_bad, 2))  # cells around the start
    cm.data[bad[:, 1], bad[:, 0]] = rng.choice([int(LETHAL_OBSTACLE), int(NO_INFORMATION)],
                                               size=n_bad)
    start = (0.0, 0.0, float(rng.uniform(-math.pi, math.pi)))
    if cm.cost_at(0.0, 0.0) >= INSCRIBED_INFLATED_OBSTACLE:
        cm.data[cm.world_to_map(0.0, 0.0)[::-1]] = FREE_SPACE
    pts = np.vstack([[0.0, 0.0], rng.uniform(-0.8, 0.8, size=(3, 2))])
    pose = start
    for _ in range(6):
        pose, passed = _follow(pose, _path(np.vstack([pose[:2], pts[1:]])), sc, cm, sc.sim.dt)
        for x, y in passed[1:]:
            assert cm.cost_at(float(x), float(y)) < INSCRIBED_INFLATED_OBSTACLE


@settings(max_examples=120, deadline=None)
@given(yaw=st.floats(-math.pi, math.pi), a1=st.floats(-math.pi, math.pi),
       a2=st.floats(-math.pi, math.pi), l1=st.floats(0.01, 0.5), l2=st.floats(0.01, 1.0))
def test_follow_turns_at_most_one_yaw_allowance_per_step(yaw, a1, a2, l1, l2):
    sc = _scenario()
    p1 = np.array([l1 * math.cos(a1), l1 * math.sin(a1)])
    p2 = p1 + np.array([l2 * math.cos(a2), l2 * math.sin(a2)])
    new, _ = _follow((0.0, 0.0, yaw), _path([[0.0, 0.0], p1, p2]), sc, _free_map(), sc.sim.dt)
    turned = (new[2] - yaw + math.pi) % (2 * math.pi) - math.pi
    assert abs(turned) <= sc.robot.max_yaw_rate * sc.sim.dt + 1e-9


def test_follow_bend_case_within_the_limit():
    # the reviewer's case: a short first leg then a bend of 80 degrees turned 1.175 rad at 0.75
    sc = _scenario()
    wp = [[0, 0], [0.2, 0], [0.2 + 0.5 * math.cos(math.radians(80)), 0.5 * math.sin(1.396)]]
    new, passed = _follow((0.0, 0.0, 0.0), _path(wp), sc, _free_map(), sc.sim.dt)
    assert abs(new[2]) <= sc.robot.max_yaw_rate * sc.sim.dt + 1e-9
    assert len(passed) > 1  # and it still moved


# --- the look-around ------------------------------------------------------------------------

@pytest.mark.parametrize("max_look_turns,max_yaw_rate,dt", [
    (8, 1.5, 0.5), (2, 1.5, 0.5), (1, 1.5, 0.5), (12, 1.5, 0.5), (8, 0.3, 1.0), (3, 10.0, 0.5)])
def test_look_turns_cover_a_full_circle_within_the_yaw_limit(max_look_turns, max_yaw_rate, dt):
    sc = _scenario(lambda d: (d["sim"].update(max_look_turns=max_look_turns, dt=dt),
                              d["robot"].update(max_yaw_rate=max_yaw_rate)))
    n, step = look_turns(sc)
    allowance = max_yaw_rate * dt
    assert step <= allowance + 1e-12
    assert n * step == pytest.approx(2 * math.pi)
    assert max_look_turns <= n <= max(max_look_turns, math.ceil(2 * math.pi / allowance))


def test_no_look_turns_when_disabled():
    assert look_turns(_scenario(lambda d: d["sim"].update(max_look_turns=0))) == (0, 0.0)


def test_baseline_look_around_respects_the_yaw_limit():
    sc = _scenario(lambda d: d["sim"].update(max_look_turns=2, recovery_wait_steps=0,
                                             max_explore_steps=0, recovery_retries=0))
    run = run_scenario(sc, "baseline", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc), max_steps=20)
    yaws = np.unwrap([p[2] for p in run.trajectory])
    assert np.all(np.abs(np.diff(yaws)) <= sc.robot.max_yaw_rate * sc.sim.dt + 1e-9)
    assert abs(yaws[-1] - yaws[0]) == pytest.approx(2 * math.pi)
    assert run.steps == look_turns(sc)[0] + 1 and not run.path_found


# --- the solid-cell metric's mask -----------------------------------------------------------

def _panel(x):
    def mutate(d):
        d["objects"][0]["solid"] = True  # the curtain made a solid 2 cm panel
        d["objects"][0]["pose"]["x"] = x
    return mutate


@pytest.mark.parametrize("sc", [load_scenario(scenario_path(n)) for n in list_scenarios()]
                         + [_scenario(_panel(3.5)), _scenario(_panel(3.525))],
                         ids=[*list_scenarios(), "panel_off_centre", "panel_on_centre"])
def test_solid_mask_is_the_static_maps_solid_cells(sc):
    # independent of solid_mask's code: every cell the generated SLAM map marks lethal is
    # either touched by a soft object or belongs to the solid mask, and vice versa
    static = generate_static_map(sc)
    fps = all_footprints(sc)
    # (a soft object the LiDAR scans under, lab_curtain_floor_gap's, gives no point to clear)
    z = sc.sensors.lidar.height
    soft = footprint_mask(static, [f for f in fps if not f.solid and f.crosses_plane(z)],
                          dilate=static.resolution / 2 + 1e-9)
    lethal = static.data == LETHAL_OBSTACLE
    np.testing.assert_array_equal(solid_mask(sc, static), lethal & ~soft)


# --- seeded noise in a whole run ------------------------------------------------------------

def _detections(seed):
    sc = load_scenario(scenario_path("lab_curtain_1"))
    run = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc,
                           DetectorNoise(jitter=2.0, miss=0.2, split=0.5, seed=seed)),
                       max_steps=3)
    dets = [(d.label, round(d.cx, 6), round(d.cy, 6), round(d.w, 6), round(d.h, 6))
            for d in run.snapshot.detections]
    return dets, [tuple(round(v, 9) for v in p) for p in run.trajectory]


def test_different_noise_seeds_give_different_runs_and_equal_seeds_equal_ones():
    a, b, a2 = _detections(0), _detections(1), _detections(0)
    assert a == a2
    assert a[0] and b[0]
    assert a[0] != b[0]


# --- exploring towards what the instruction names -------------------------------------------

def test_explore_heads_for_the_traversable_landmark_it_saw_then_for_the_goal():
    """Seen but not yet passable (a strip door seen edge-on, a curtain at the end of the
    range), the landmark is approached on the real costmap before the optimistic plan takes
    over; within APPROACH_M of it the optimistic plan does."""
    sc = _scenario()
    layered = LayeredCostmap(generate_static_map(sc), costmap_config(sc, True))
    nav = Navigator(layered, sim_detector(sc), parse=parse_instruction_text(sc.instruction),
                    planner=PlannerConfig(goal_tolerance=sc.goal.tolerance))
    pose = (0.8, 2.5, 0.0)  # facing the goal (6.2, 2.5) through the curtain
    seen = np.array([[2.0, 4.0], [2.1, 4.1]])  # up and to the left, 1.6 m away
    step = _explore(nav, layered, pose, (6.2, 2.5), sc, seen)
    moved, new = step.moved, step.pose
    assert step.kind == "landmark"
    bearing = math.atan2(4.05 - 2.5, 2.05 - 0.8)
    assert moved and abs(new[2] - bearing) < abs(pose[2] - bearing)  # turning towards it
    # with nothing seen, or already within APPROACH_M of it, it heads for the goal
    for soft in (None, np.array([[0.8 + 0.9 * APPROACH_M, 2.9]])):
        step = _explore(nav, layered, pose, (6.2, 2.5), sc, soft)
        assert step.moved and step.pose[0] > pose[0] and abs(step.pose[1] - 2.5) < 0.1
        assert step.kind == "goal" and step.remaining_m > 5.0


def test_face_turns_towards_a_target_within_one_yaw_allowance():
    sc = _scenario()
    turn = sc.robot.max_yaw_rate * sc.sim.dt
    pose = (1.0, 1.0, math.pi / 2)
    x, y, yaw = _face(pose, np.array([3.0, 1.0]), sc)  # the target lies at yaw 0
    assert (x, y) == (1.0, 1.0) and yaw == pytest.approx(math.pi / 2 - turn)
    near = (1.0, 1.0, turn / 2)
    assert _face(near, np.array([3.0, 1.0]), sc)[2] == pytest.approx(0.0)  # within reach
    behind = (1.0, 1.0, 0.1)  # the short way round: through +pi, not back through 0
    assert _face(behind, np.array([1.0, 3.0]), sc)[2] == pytest.approx(0.1 + turn)


def test_arrived_before_a_landmark_with_no_path_the_robot_observes_it(monkeypatch):
    """lab_far_curtain with a wall behind the curtain: exploring approaches the curtain,
    and within APPROACH_M of it, with still no path, the robot stands facing it for
    at most ``sim.observe_steps`` cycles before it explores on, unless what it shows of the
    curtain is cleared already (``seen_cleared``: here it is, since the approach saw it for
    many frames; the rule is forced off to watch the observing itself); it stops sooner
    when a look cleared no more cells; 0 turns it off."""
    import travnav.sim.loop as loop_module

    d = yaml.safe_load(scenario_path("lab_far_curtain").read_text())
    d["world"]["walls"] = [{"start": [9.0, 0.0], "end": [9.0, 4.0]}]
    assert parse_scenario(d, "test").sim.observe_steps == 0  # off by default
    d["sim"]["observe_steps"] = 4
    sc = parse_scenario(d, "test")
    res = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc))
    assert "observe" not in res.recoveries and res.gave_up is not None  # nothing to wait for
    monkeypatch.setattr(loop_module, "seen_cleared", lambda layered, seen: False)
    for n in (4, 0):
        d["sim"]["observe_steps"] = n
        sc = parse_scenario(d, "test")
        res = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                           detector=sim_detector(sc))
        assert not res.reached_goal and res.gave_up is not None
        acts = res.recoveries
        looks = acts.count("observe")
        assert (1 <= looks <= n) if n else looks == 0
        if n:
            k = acts.index("observe")
            assert acts[k - 1] == "explore" and acts[k:k + looks] == ["observe"] * looks
            # recoveries[i] is the action of the step that produced trajectory[i + 1]
            poses = res.trajectory[k:k + looks + 1]
            assert len({(round(p[0], 6), round(p[1], 6)) for p in poses}) == 1  # in place
            assert 8.025 - poses[0][0] <= APPROACH_M + 0.1
            assert all(abs(p[2]) < 0.2 for p in poses[1:])  # facing the curtain (+x)


def test_with_no_path_the_robot_dwells_while_its_view_still_adds_evidence():
    """lab_curtain_1 starts facing the curtain: the first frame scores its cells +1, short of
    clearing (2), so no path exists yet. With ``sim.dwell_steps`` the robot senses again from
    the same pose (the second frame clears the curtain) instead of turning away on its look
    around; without it the first recovery is a look. A blank wall adds no evidence: no dwell."""
    d = yaml.safe_load(scenario_path("lab_curtain_1").read_text())
    assert parse_scenario(d, "test").sim.dwell_steps == 0  # off by default
    runs = {}
    for n in (0, 3):
        d["sim"]["dwell_steps"] = n
        sc = parse_scenario(d, "test")
        runs[n] = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                               detector=sim_detector(sc))
    assert runs[0].reached_goal and runs[3].reached_goal
    assert runs[0].recoveries[0] == "look" and "dwell" not in runs[0].recoveries
    assert runs[3].recoveries[0] == "dwell"
    assert runs[3].trajectory[1] == runs[3].trajectory[0]  # in place, still facing it
    assert runs[3].steps < runs[0].steps
    # a dwell is taken only while the rest of the recovery pass still fits in the budget (a
    # run with no path must still give up before its budget ends)
    d["sim"]["dwell_steps"] = 3
    sc = parse_scenario(d, "test")
    rest = sum(1 for a in recovery_actions(sc) if a != "explore")
    for budget, first in ((rest + 1, "look"), (rest + 2, "dwell")):
        run = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                           detector=sim_detector(sc), max_steps=budget)
        assert run.recoveries[0] == first
    # the curtain's direction blocked by a wall the instruction does not name: nothing to gain
    d["instruction"] = "Go to the goal."
    sc = parse_scenario(d, "test")
    res = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                       detector=sim_detector(sc))
    assert "dwell" not in res.recoveries and not res.reached_goal


def test_seen_cleared_is_the_fraction_of_the_hits_cells_held_free():
    sc = _scenario()
    layered = LayeredCostmap(generate_static_map(sc), costmap_config(sc, True))
    m = layered.costmap
    seen = np.array([[m.origin_x + (10 + k + 0.5) * m.resolution,
                      m.origin_y + 20.5 * m.resolution] for k in range(10)])
    assert not seen_cleared(layered, seen)
    layer = layered.action_aware_layer
    layer.cleared[20, 10:17] = True  # 7 of 10
    assert not seen_cleared(layered, seen)
    layer.cleared[20, 17] = True  # 8 of 10: OBSERVED
    assert seen_cleared(layered, seen)
    assert seen_cleared(layered, np.array([[-100.0, -100.0]]))  # off the map: nothing to see
    # each cell counts once: many hits on one cleared cell do not outvote two blocked ones
    crowd = np.vstack([np.repeat(seen[:1], 20, axis=0), seen[8:]])  # cells 10 (x20), 18, 19
    assert not seen_cleared(layered, crowd)
    plain = LayeredCostmap(generate_static_map(sc), costmap_config(sc, False))
    assert seen_cleared(plain, seen)  # no action-aware layer: looking longer gains nothing


def test_each_landmark_is_explored_towards_once():
    """Within reach of a landmark it is recorded and never a target again, even seen anew from
    farther away (the approach and the optimistic plan would pull the robot to and fro)."""
    seen = np.array([[3.0, 2.0], [3.0, 2.2]])
    approached: list = []
    assert explore_target((0.0, 2.1, 0.0), seen, approached) is seen  # far: approach it
    assert explore_target((2.2, 2.1, 0.0), seen, approached) is None  # within reach: done
    assert len(approached) == 1
    assert explore_target((0.0, 2.1, 0.0), seen + 0.1, approached) is None  # the same one
    other = np.array([[6.0, 4.0]])
    assert explore_target((0.0, 2.1, 0.0), other, approached) is other  # another landmark
    # another stretch of the same long curtain, its centre 1.2 m away, is the same landmark
    stretch = np.array([[3.0, 2.6], [3.0, 3.4]])
    assert explore_target((0.0, 2.1, 0.0), stretch, approached) is None
    assert explore_target((0.0, 0.0, 0.0), None, approached) is None


def test_exploration_progress_is_a_shorter_plan_or_a_longer_one_seen():
    """nav2's progress checker on the plan's remaining length: steps that shorten it by
    PROGRESS_M are progress, so is a plan lengthened by what was seen (more than one step
    could explain); EXPLORE_PATIENCE_STEPS steps of neither end it, whatever the robot did."""
    p = _Progress(step_m=0.25)
    assert all(p.update("goal", 8.0 - 0.2 * k) for k in range(20))  # closing in
    assert p.update("goal", 9.5)  # a hidden wall seen: a longer route, the best restarts
    # back and forth between two routes: never shorter than the best, never much longer
    results = [p.update("goal", 9.5 + (0.1 if k % 2 else 0.0))
               for k in range(EXPLORE_PATIENCE_STEPS)]
    assert all(results[:-1]) and not results[-1]
    # two plans taking turns, one much longer: a few turns count as something seen, then
    # patience runs out (a reviewer's case)
    alt = _Progress(step_m=0.25)
    turns = [alt.update("goal", 3.0 if k % 2 else 1.5) for k in range(60)]
    assert not all(turns) and turns.index(False) <= 2 * (MAX_RESETS + EXPLORE_PATIENCE_STEPS)
    q = _Progress(step_m=0.25)
    assert q.update("landmark", 3.0) and q.update("goal", 6.0)  # each kind has its own best
    assert q.update("landmark", 3.0 - 1.01 * PROGRESS_M)


def test_boxed_hits_are_the_points_inside_a_traversable_landmarks_box():
    """The explore target when the gates left no traversable point: hits projecting into a
    box labelled with a passable name, any case or number of the name."""
    from types import SimpleNamespace

    from travnav.geometry.projection import Projection
    from travnav.perception.types import Detection
    pw = np.array([[1.0, 0.0, 0.2], [2.0, 0.0, 0.2], [3.0, 0.0, 0.2], [4.0, 0.0, 0.2]])
    valid = np.array([True, True, False, True])
    pr = Projection(u=np.array([10.0, 50.0, 52.0, 200.0]), v=np.full(4, 30.0),
                    depth=np.ones(4), valid=valid, finite=np.ones(4, bool), n_nonfinite=0,
                    pixel=np.where(valid, 0, -1), width=640, height=480)
    fr = SimpleNamespace(projection=pr, points_world=pw, hit=np.ones(4, bool),
                         detections=[Detection("Curtains", 50.0, 30.0, 20.0, 20.0),
                                     Detection("chair", 200.0, 30.0, 20.0, 20.0)])
    got = boxed_hits(fr, {"curtain"})
    assert np.allclose(got, [[2.0, 0.0]])  # inside the curtain's box and valid
    assert len(boxed_hits(fr, {"drape"})) == 0
    assert len(boxed_hits(fr, {"curtain"}, min_score=1.01)) == 0  # under the score gate
    fr.hit = np.array([True, False, True, True])
    assert len(boxed_hits(fr, {"curtain"})) == 0  # no return there: not a hit
    fr.hit = np.ones(4, bool)
    fr.detections.append(Detection("chair", 45.0, 30.0, 20.0, 20.0))  # a chair's box over it
    assert len(boxed_hits(fr, {"curtain"})) == 0


def test_the_recovery_back_up_stops_before_inscribed_cells_the_bump_back_off_does_not():
    """Backing up as a recovery never enters the inscribed radius of something behind (it
    would strand the robot: start blocked); backing off after a bump may, out of the
    contact's own inscribed radius, but never into a lethal cell."""
    from travnav.sim.loop import BACK_OFF_M, _back_up

    sc = _scenario()
    mon = _Monitor(sc, [])
    cm = Costmap2D.filled(140, 100, 0.05, 0.0, 0.0, int(FREE_SPACE))
    cm.data[:, 20:22] = INSCRIBED_INFLATED_OBSTACLE  # x in [1.0, 1.1): inscribed
    cm.data[:, 15] = LETHAL_OBSTACLE  # x in [0.75, 0.8): lethal
    pose = (1.25, 2.5, 0.0)  # facing +x: backing up goes towards -x
    end, passed = _back_up(pose, mon, cm)
    assert end[0] >= 1.1 and all(cm.cost_at(*q) < INSCRIBED_INFLATED_OBSTACLE for q in passed)
    end, passed = _back_up(pose, mon, cm, after_bump=True)
    assert math.isclose(end[0], pose[0] - BACK_OFF_M) and end[2] == pose[2]
    end, _ = _back_up((0.95, 2.5, 0.0), mon, cm, after_bump=True)
    assert end[0] >= 0.8  # the lethal cell stops it


def test_the_recovery_back_up_gets_out_of_an_inscribed_band_it_stands_in():
    """Standing in an inscribed band already (a reviewer's case), the recovery back-up may
    cross it, but not into a lethal cell."""
    from travnav.sim.loop import BACK_OFF_M, _back_up

    mon = _Monitor(_scenario(), [])
    cm = Costmap2D.filled(140, 100, 0.05, 0.0, 0.0, int(FREE_SPACE))
    cm.data[:, 20:30] = INSCRIBED_INFLATED_OBSTACLE  # x in [1.0, 1.5)
    end, _ = _back_up((1.3, 2.5, 0.0), mon, cm)
    assert math.isclose(end[0], 1.3 - BACK_OFF_M)
    cm.data[:, 24] = LETHAL_OBSTACLE  # x in [1.2, 1.25)
    end, _ = _back_up((1.3, 2.5, 0.0), mon, cm)
    assert end[0] >= 1.25


def test_exploring_gives_up_before_the_step_budget_ends():
    """An explore step is taken only while the rest of the recovery (back up, wait, look)
    still fits in the steps left: a run with no path gives up, it does not run out."""
    sc = _scenario(lambda d: d.setdefault("sim", {}).update(recovery_retries=0))
    rec = _Recovery(sc)
    looks, _ = look_turns(sc)
    rest = 1 + sc.sim.recovery_wait_steps + looks  # back up, waits, looks after exploring
    actions = [rec.next(1000) for _ in range(looks)]
    assert actions == ["look"] * looks
    assert rec.next(1000) == "explore"
    assert rec.next(rest + 1) == "back_up"  # no room for another explore step
    left = [rec.next(1000) for _ in range(rest - 1)]
    assert left[-1] == "look" and rec.next(1000) is None


def test_the_recovery_sequence_is_retried_while_it_fits_in_the_budget():
    """nav2's RecoveryNode: after the whole sequence the robot tries it again, up to
    ``sim.recovery_retries`` times, but a pass starts only while its non-exploring actions
    still fit in the steps left, so a run with no path gives up before its budget ends."""
    sc = _scenario(lambda d: d.setdefault("sim", {}).update(recovery_retries=2))
    base = [a for a in recovery_actions(sc) if a != "explore"]

    def one_pass(rec: _Recovery) -> list[str | None]:
        seq: list[str | None] = []
        while len(seq) < len(base):
            a = rec.next(1000)
            if a == "explore":
                rec.stop_exploring()  # as the loop does when exploring gets nowhere
            else:
                seq.append(a)
        return seq

    rec = _Recovery(sc)
    assert [one_pass(rec) for _ in range(3)] == [base] * 3  # the sequence and two retries
    assert rec.next(1000) is None  # then it gives up
    for steps_left, first in ((len(base) + 1, None), (len(base) + 2, "look")):
        rec = _Recovery(sc)
        one_pass(rec)
        assert rec.next(steps_left) == first  # a retry only where a whole pass still fits


def test_a_lost_path_is_held_before_the_recovery_turns_away():
    """lab_curtain_thick: the plan through the thick curtain is lost for a frame on the way.
    With ``sim.hold_steps`` (2 by default) the robot senses again from where it lost the
    path, without turning, and goes on; with 0 the recovery starts at once (a look)."""
    d = yaml.safe_load(scenario_path("lab_curtain_thick").read_text())
    runs = {}
    for n in (0, 2):
        d.setdefault("sim", {})["hold_steps"] = n
        sc = parse_scenario(d, "test")
        runs[n] = run_scenario(sc, "action_aware", parse_instruction_text(sc.instruction),
                               detector=sim_detector(sc))
    assert parse_scenario(yaml.safe_load(scenario_path("lab_curtain_thick").read_text()),
                          "test").sim.hold_steps == 2
    assert runs[0].reached_goal and runs[2].reached_goal
    assert "hold" not in runs[0].recoveries and "hold" in runs[2].recoveries
    marks = "".join("h" if a == "hold" else "." for a in runs[2].recoveries)
    assert "hhh" not in marks  # at most hold_steps in a row
