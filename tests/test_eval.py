"""travnav eval: the generator (seeded, schema-validated, the issue's ingredients), the
instruction intent, the ground truth checked against an independent occupancy grid and plain
Dijkstra searches, the metrics and intervals, and a 10-episode suite end to end."""

from __future__ import annotations

import heapq
import itertools
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import shortest_path as cs_shortest_path
from typer.testing import CliRunner

from travnav.cli import app
from travnav.costmap.cost_values import FREE_SPACE, LETHAL_OBSTACLE, NO_INFORMATION
from travnav.errors import ConfigError, InputError
from travnav.eval.generator import generate_episode, write_episode
from travnav.eval.ground_truth import ground_truth
from travnav.eval.instructions import allowed_indices, phrase_covers
from travnav.eval.metrics import entered, mean_ci, parse_allows, spl, wilson
from travnav.eval.runner import Ablation, EvalOptions, noise_text
from travnav.perception.sim_detector import DetectorNoise
from travnav.sim.scenario import SimSettings, load_scenario, parse_scenario, scenario_path
from travnav.sim.static_map import generate_static_map, solid_mask, static_map_for

# --- an independent geometry: distances from the scenario mapping, not travnav.sim.shapes ---


def _dist_box(px, py, cx, cy, yaw, hx, hy):
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = px - cx, py - cy
    u = np.abs(c * dx + s * dy) - hx
    v = np.abs(-s * dx + c * dy) - hy
    return np.hypot(np.maximum(u, 0), np.maximum(v, 0)) + np.minimum(np.maximum(u, v), 0)


def _obstacle_distance(data: dict, allowed: set[int], px, py, soft: bool = True):
    """Distance from points to the nearest wall, solid object or (``soft``) non-allowed soft
    object, straight from the YAML mapping."""
    sx, sy = data["world"]["size"]
    t = data["world"].get("wall_thickness", 0.1)
    d = np.full(px.shape, np.inf)
    # the room's outside is solid
    d = np.minimum(d, np.minimum.reduce([px, py, sx - px, sy - py]))
    for w in data["world"].get("walls", []):
        (x0, y0), (x1, y1) = w["start"], w["end"]
        d = np.minimum(d, _dist_box(px, py, (x0 + x1) / 2, (y0 + y1) / 2,
                                    math.atan2(y1 - y0, x1 - x0),
                                    math.dist((x0, y0), (x1, y1)) / 2,
                                    w.get("thickness", t) / 2))
    for i, o in enumerate(data["objects"]):
        if not o.get("solid", True) and (i in allowed or not soft):
            continue
        p = o["pose"]
        if o.get("shape", "box") == "cylinder":
            d = np.minimum(d, np.hypot(px - p["x"], py - p["y"]) - o["size"]["l"] / 2)
        else:
            d = np.minimum(d, _dist_box(px, py, p["x"], p["y"], p.get("yaw", 0.0),
                                        o["size"]["l"] / 2, o["size"]["w"] / 2))
    return d


def _free(data, allowed, res):
    sx, sy = data["world"]["size"]
    xs = (np.arange(int(math.ceil(sx / res))) + 0.5) * res
    ys = (np.arange(int(math.ceil(sy / res))) + 0.5) * res
    gx, gy = np.meshgrid(xs, ys)
    return _obstacle_distance(data, allowed, gx, gy) >= data["robot"]["radius"]


def _neighbours(free, i, j):
    ny, nx = free.shape
    for di in (-1, 0, 1):
        for dj in (-1, 0, 1):
            if (di or dj) and 0 <= i + di < ny and 0 <= j + dj < nx and free[i + di, j + dj]:
                if di and dj and not (free[i + di, j] and free[i, j + dj]):
                    continue
                yield i + di, j + dj, math.sqrt(2) if di and dj else 1.0


def _heap_dijkstra(free, s, g):
    """A plain textbook Dijkstra (heapq) on the 8-connected grid, in cells."""
    best = {s: 0.0}
    heap = [(0.0, s)]
    while heap:
        d, u = heapq.heappop(heap)
        if u == g:
            return d
        if d > best[u]:
            continue
        for a, b, w in _neighbours(free, *u):
            nd = d + w
            if nd < best.get((a, b), math.inf):
                best[(a, b)] = nd
                heapq.heappush(heap, (nd, (a, b)))
    return None


def _csgraph_dijkstra(free, s, g):
    """The same search through scipy.sparse.csgraph on an edge list built here."""
    ny, nx = free.shape
    rows, cols, w = [], [], []
    for i, j in zip(*np.nonzero(free), strict=True):
        for a, b, c in _neighbours(free, i, j):
            rows.append(i * nx + j)
            cols.append(a * nx + b)
            w.append(c)
    g_ = coo_matrix((w, (rows, cols)), shape=(ny * nx, ny * nx)).tocsr()
    d = cs_shortest_path(g_, method="D", indices=s[0] * nx + s[1])[g[0] * nx + g[1]]
    return None if not np.isfinite(d) else float(d)


def _cell(x, y, res):
    return int(y / res), int(x / res)


def _episode(seed, index, size="small"):
    ep = generate_episode(seed, index, size)
    return ep, allowed_indices(ep.plan, ep.data["objects"])


# --- the generator ---


def test_generator_is_a_pure_function_of_seed_and_index():
    a = generate_episode(11, 4).data
    b = generate_episode(11, 4).data
    assert a == b
    assert generate_episode(11, 5).data != a
    assert generate_episode(12, 4).data != a


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), index=st.integers(0, 500),
       size=st.sampled_from(["small", "default"]))
@example(seed=459, index=185, size="default")  # "white curtain" also named the allowed one
@example(seed=0, index=147, size="default")  # the same in the README's suite
def test_generated_episodes_have_the_issues_ingredients(seed, index, size):
    ep = generate_episode(seed, index, size)
    sc = ep.scenario
    # through the schema's own validation: the mapping parses as a hand-written file does
    assert parse_scenario(ep.data) == sc.model_copy(update={"source": "<scenario>"})
    assert ep.start_room != ep.goal_room
    (sx0, sy0, sx1, sy1), (gx0, gy0, gx1, gy1) = ep.rooms[ep.start_room], ep.rooms[ep.goal_room]
    assert sx0 < sc.robot.start.x < sx1 and sy0 < sc.robot.start.y < sy1
    assert gx0 < sc.goal.x < gx1 and gy0 < sc.goal.y < gy1
    assert ep.soft, "every episode has a soft object closing a doorway"
    assert len(ep.doorways) >= 1 and len(sc.world.walls) >= 2
    for g in ep.soft:
        assert 0.02 <= g.depth <= 0.30
        for i in g.indices:
            o = sc.objects[i]
            assert not o.solid and o.name == g.name
    # the intent: each soft group allowed / forbidden / unmentioned, and the phrases name
    # exactly the allowed groups (the documented matching rule)
    allowed = allowed_indices(ep.plan, ep.data["objects"])
    want = {i for g in ep.soft if ep.plan.status[g.name] == "allowed" for i in g.indices}
    assert allowed == want
    for phrase in ep.plan.absent:
        assert not any(phrase_covers(phrase, o) for o in ep.data["objects"])
    for phrase in ep.plan.forbidden:
        assert phrase.split()[-1] in sc.instruction


def _inside_any(footprints, xy):
    return bool(footprints) and bool(
        (np.min([f.signed_distance(xy) for f in footprints], axis=0) < 0).any())


def _fill(f, step=0.005):
    """Points every ``step`` over a rectangle footprint (its own sampling, not the
    generator's)."""
    u, v = np.meshgrid(np.arange(-f.hx, f.hx + 1e-9, step), np.arange(-f.hy, f.hy + 1e-9, step))
    c, s = math.cos(f.yaw), math.sin(f.yaw)
    return np.c_[(f.cx + c * u - s * v).ravel(), (f.cy + s * u + c * v).ravel()]


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), index=st.integers(0, 500),
       size=st.sampled_from(["small", "default"]))
@example(seed=0, index=16, size="default")  # a grass panel drawn through a wall's end
@example(seed=0, index=121, size="default")
@example(seed=0, index=60, size="default")  # a chair drawn inside a shower curtain
def test_soft_objects_never_reach_into_walls_or_furniture_yet_close_their_doorway(
        seed, index, size):
    from scipy import ndimage

    from travnav.eval.ground_truth import free_grid, grid_centres
    from travnav.sim.shapes import object_footprint, wall_footprints

    ep = generate_episode(seed, index, size)
    sc = ep.scenario
    walls = wall_footprints(sc)
    fps = [object_footprint(o, i) for i, o in enumerate(sc.objects)]
    solid = walls + [f for f in fps if f.solid]
    for f in fps:
        if not f.solid:
            assert not _inside_any(solid, _fill(f)), f"{f.name} reaches into a solid body"
    # each closed doorway stays closed: in a window around it, the robot's disc (free_grid:
    # clearance >= radius from walls and all soft bodies) cannot get from one side to the other
    res = 0.025
    free = free_grid(sc, walls + [f for f in fps if not f.solid], res)
    xs, ys = grid_centres(sc, res)
    for g in ep.soft:
        d = ep.doorways[g.doorway]
        win_n, win_a = 0.8, d.width / 2 + 0.3
        sides = []
        for side in (-1, 1):
            px, py = d.point(side * (win_n - 0.15), 0.0)
            sides.append((int(py / res), int(px / res)))
        lo_n, hi_n = d.coord - win_n, d.coord + win_n
        lo_a, hi_a = d.centre - win_a, d.centre + win_a
        if d.axis == "x":
            box = (ys >= lo_a)[:, None] & (ys <= hi_a)[:, None] & (xs >= lo_n) & (xs <= hi_n)
        else:
            box = (ys >= lo_n)[:, None] & (ys <= hi_n)[:, None] & (xs >= lo_a) & (xs <= hi_a)
        local, _ = ndimage.label(free & box)
        a, b = (local[i, j] for i, j in sides)
        assert a and b, "both sides of the doorway are free (else the check says nothing)"
        assert a != b, f"doorway of {g.name} open past its soft object"


def test_generator_covers_the_variety_over_a_suite():
    eps = [generate_episode(3, i, "default") for i in range(40)]
    kinds = {g.kind for e in eps for g in e.soft}
    shapes = {g.shape for e in eps for g in e.soft}
    assert kinds == {"curtain", "shower curtain", "strip door", "grass", "drape"}
    assert shapes == {"panel", "split", "bent", "strips"}
    assert {e.layout for e in eps} == {"two_rooms", "three_rooms", "corridor"}
    assert any(not o.in_map for e in eps for o in e.scenario.objects)
    assert any(not o.in_map and not o.solid for e in eps for o in e.scenario.objects)
    statuses = {s for e in eps for s in e.plan.status.values()}
    assert statuses == {"allowed", "forbidden", "unmentioned"}
    assert any(e.plan.absent for e in eps) and any(e.plan.avoid for e in eps)
    assert any("n't" in e.plan.text or "not" in e.plan.text or "Never" in e.plan.text
               for e in eps)
    far = [s["beyond_sensor_range_at_start"] for e in eps for s in e.meta()["soft"]]
    assert any(far) and not all(far)
    yaws = [abs(math.remainder(o.pose.yaw, math.pi / 2)) for e in eps
            for o in e.scenario.objects if not o.solid]
    assert max(yaws) > 0.2, "soft objects at an angle to the walls"
    offs = [(o.pose.x / 0.05) % 1 for e in eps for o in e.scenario.objects if not o.solid]
    assert np.std(offs) > 0.2, "soft objects off the cell centres"
    depths = [g.depth for e in eps for g in e.soft]
    assert min(depths) < 0.04 and max(depths) > 0.15


def test_unknown_patches_are_written_to_a_map_file_the_scenario_reads(tmp_path):
    ep = next(e for e in (generate_episode(1, i, map_dir=tmp_path) for i in range(40))
              if e.unknown_patches)
    path = write_episode(ep, tmp_path)
    sc = load_scenario(path)
    assert sc.map.file == f"ep_{ep.index:05d}_map.yaml"
    m = static_map_for(sc)
    gen = generate_static_map(sc)
    unknown_inside = (m.data == NO_INFORMATION) & (gen.data == FREE_SPACE)
    assert unknown_inside.sum() > 0
    x0, y0, x1, y1 = ep.unknown_patches[0]
    i, j = m.world_to_map((x0 + x1) / 2, (y0 + y1) / 2)
    assert m.data[j, i] == NO_INFORMATION
    # everything else agrees with the generated map
    assert np.array_equal(m.data[~unknown_inside], gen.data[~unknown_inside])


def test_in_map_false_objects_are_in_the_world_not_in_the_static_map():
    d = yaml.safe_load(scenario_path("lab_curtain_person").read_text())
    sc = parse_scenario(d)
    d["objects"][1]["in_map"] = False  # the person came in after mapping
    sc2 = parse_scenario(d)
    m1, m2 = generate_static_map(sc), generate_static_map(sc2)
    i, j = m1.world_to_map(3.0, 2.45)
    assert m1.data[j, i] == LETHAL_OBSTACLE and m2.data[j, i] == FREE_SPACE
    assert (m1.data != m2.data).sum() > 0
    # the curtain and the walls are unchanged; the safety mask still holds the person
    assert np.array_equal(m1.data[m2.data == LETHAL_OBSTACLE],
                          m2.data[m2.data == LETHAL_OBSTACLE])
    assert np.array_equal(solid_mask(sc, m1), solid_mask(sc2, m2))
    assert sc2.objects[1].in_map is False and sc.objects[1].in_map is True


# --- ground truth against independent searches ---


@pytest.mark.parametrize("index", range(6))
def test_ground_truth_matches_a_plain_dijkstra_on_independent_occupancy(index):
    ep, allowed = _episode(21, index, "default" if index % 2 else "small")
    res = 0.05
    gt = ground_truth(ep.scenario, allowed, resolution=res)
    free = _free(ep.data, allowed, res)
    st_, go = ep.data["robot"]["start"], ep.data["goal"]
    s, g = _cell(st_["x"], st_["y"], res), _cell(go["x"], go["y"], res)
    d = _csgraph_dijkstra(free, s, g) if free[s] and free[g] else None
    assert gt.allowed.exists == (d is not None)
    if d is not None:
        centre = lambda c: ((c[1] + 0.5) * res, (c[0] + 0.5) * res)  # noqa: E731
        grid_len = (d * res + math.dist((st_["x"], st_["y"]), centre(s))
                    + math.dist((go["x"], go["y"]), centre(g)))
        # string pulling only shortens the octile path, by at most its 8 % excess
        assert gt.allowed.length_m <= grid_len + 1e-6
        assert gt.allowed.length_m >= grid_len / (1 / math.cos(math.pi / 8)) - 2 * res
        assert gt.allowed.length_m >= gt.straight_m - 1e-9
        # the pulled path keeps the robot's radius from everything on the true geometry
        w = gt.allowed.waypoints
        for a, b in itertools.pairwise(w):
            t = np.linspace(0, 1, max(2, int(np.hypot(*(b - a)) / 0.01)))[:, None]
            p = a + (b - a) * t
            dist = _obstacle_distance(ep.data, allowed, p[:, 0], p[:, 1])
            assert dist.min() >= ep.data["robot"]["radius"] - res
    # the no-soft path exists only if it also exists with allowed soft objects open
    if gt.no_soft.exists:
        assert gt.allowed.exists and gt.allowed.length_m <= gt.no_soft.length_m + 1e-6


@pytest.mark.parametrize("index", range(3))
def test_ground_truth_existence_matches_a_heapq_dijkstra(index):
    ep, allowed = _episode(5, index)
    res = 0.1
    gt = ground_truth(ep.scenario, allowed, resolution=res)
    free = _free(ep.data, allowed, res)
    st_, go = ep.data["robot"]["start"], ep.data["goal"]
    s, g = _cell(st_["x"], st_["y"], res), _cell(go["x"], go["y"], res)
    d = _heap_dijkstra(free, s, g) if free[s] and free[g] else None
    assert gt.allowed.exists == (d is not None)


def test_ground_truth_on_a_hand_made_scenario():
    """lab_curtain_1: the curtain from wall to wall; allowed -> a path about as long as the
    straight line; forbidden -> none."""
    sc = load_scenario(scenario_path("lab_curtain_1"))
    open_ = ground_truth(sc, {0})
    shut = ground_truth(sc, set())
    assert shut.category == "blocked" and not shut.allowed.exists
    assert open_.category == "soft"
    assert open_.straight_m <= open_.allowed.length_m <= open_.straight_m * 1.05 + 0.1


# --- metrics ---


def test_spl_is_anderson_et_al():
    assert spl(True, 5.0, 10.0) == 0.5
    assert spl(True, 5.0, 4.0) == 1.0  # stopped within tolerance before the goal point
    assert spl(False, 5.0, 3.0) == 0.0
    assert spl(True, None, 3.0) is None


def test_wilson_interval_against_the_formula():
    k, n, z = 7, 20, 1.959963984540054
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    w = wilson(k, n)
    assert w["rate"] == p
    assert w["lo"] == pytest.approx(centre - half, abs=1e-9)
    assert w["hi"] == pytest.approx(centre + half, abs=1e-9)
    assert wilson(0, 0)["rate"] is None
    assert wilson(0, 10)["lo"] == 0.0 and wilson(10, 10)["hi"] == pytest.approx(1.0)


def test_mean_ci_brackets_the_mean_and_is_seeded():
    rng = np.random.default_rng(0)
    v = list(rng.uniform(0, 1, 200))
    a, b = mean_ci(v), mean_ci(v)
    assert a == b
    assert a["lo"] < a["mean"] < a["hi"]
    assert a["hi"] - a["lo"] < 0.15
    assert mean_ci([])["mean"] is None
    assert mean_ci([0.5, 0.5])["lo"] == 0.5


def test_parse_allows_what_the_detector_would_match():
    sc = load_scenario(scenario_path("lab_curtain_1"))  # object 0: the blue curtain
    lm = [{"name": "curtain", "traversable": True}, {"name": "chair", "traversable": False}]
    assert parse_allows(sc, lm) == [0]
    assert parse_allows(sc, [{"name": "red curtain", "traversable": True}]) == []
    both = [{"name": "curtain", "traversable": True}, {"name": "blue curtain",
                                                        "traversable": False}]
    assert parse_allows(sc, both) == []  # a contradiction forbids


def test_entered_detects_driving_through_a_thin_curtain():
    sc = load_scenario(scenario_path("lab_curtain_1"))  # 2 cm curtain at x = 3.525
    across = [(3.3, 2.5, 0.0), (3.75, 2.5, 0.0)]  # one 45 cm step over it
    along = [(3.3, 1.0, 0.0), (3.3, 4.0, 0.0)]
    assert entered(sc, across, [0]) == [0]
    assert entered(sc, along, [0]) == []
    assert entered(sc, across, []) == []


# --- options ---


def test_ablation_tokens_map_to_existing_knobs():
    from travnav.costmap import CostmapConfig

    a = Ablation.parse(["masks,no-gates", "paper-evidence", "depth-gate=0.2", "no-thickness"])
    assert (a.masks, a.gates, a.paper_evidence, a.depth_gate_m, a.thickness) == (
        True, False, True, 0.2, False)
    seg = a.segmentation()
    assert seg.use_masks and seg.trust_margin_px == 0 and seg.min_traversable_score == 0
    assert seg.depth_gate_m == 0.2
    cm = a.costmap(CostmapConfig())
    assert cm.traversable_depth_m == 0 and cm.evidence_clear == 1.0  # the paper's rule
    assert a.run_flags() is None
    assert Ablation.parse(["masks", "no-avoid"]).run_flags() == ["--masks", "--avoid", "''"]
    default = Ablation()
    assert not default.segmentation().use_masks  # boxes, as the simulator's default
    assert default.segmentation().depth_gate_m == 0.15 and default.run_flags() == []
    assert default.costmap(CostmapConfig()) == CostmapConfig()
    assert Ablation.parse(["no-depth-gate"]).segmentation().depth_gate_m is None
    assert Ablation.parse(["no-depth-gate"]).label() == "no-depth-gate"
    rim = Ablation.parse(["rim-abstain"])
    assert rim.segmentation().rim_abstains and not default.segmentation().rim_abstains
    assert rim.label() == "rim-abstain" and rim.run_flags() is None
    assert default.segmentation().seam_gap_px == 4
    old = Ablation.parse(["no-seam-gap,condemn-undetected"])
    assert old.segmentation().seam_gap_px == 0
    assert old.costmap(CostmapConfig()).evidence_undetected_hit == 2.0
    assert default.costmap(CostmapConfig()).evidence_undetected_hit == 0.5
    assert old.label() == "no-seam-gap,condemn-undetected" and old.run_flags() is None
    assert default.segmentation().gap_abstains and not default.observe
    late = Ablation.parse(["no-gap-abstain,observe"])
    assert not late.segmentation().gap_abstains and late.observe
    assert late.label() == "no-gap-abstain,observe" and late.run_flags() is None
    dwell = Ablation.parse(["dwell"])
    assert dwell.dwell and not default.dwell and not late.dwell
    assert dwell.label() == "dwell" and dwell.run_flags() is None
    once = Ablation.parse(["no-retries"])
    assert default.retries and not once.retries and dwell.retries
    assert once.label() == "no-retries" and once.run_flags() is None
    hasty = Ablation.parse(["no-hold"])
    assert default.hold and not hasty.hold and hasty.label() == "no-hold"
    assert hasty.run_flags() is None
    sim = SimSettings()  # the loop knobs each ablation sets on a scenario's sim settings
    assert default.sim(sim) is sim
    assert (late.sim(sim).observe_steps, dwell.sim(sim).dwell_steps) == (4, 3)
    assert (once.sim(sim).recovery_retries, hasty.sim(sim).hold_steps) == (0, 0)
    assert dwell.sim(sim.model_copy(update={"dwell_steps": 1})).dwell_steps == 1
    assert not Ablation.parse(["no-gates"]).segmentation().gap_abstains  # the paper's rule
    paper = Ablation.parse(["paper-evidence", "condemn-undetected"]).costmap(CostmapConfig())
    assert paper.evidence_undetected_hit == paper.evidence_untraversable_hit == 1.0
    for bad in (["sideways"], ["min-updates=2"], ["depth-gate=x"], ["depth-gate=-1"]):
        with pytest.raises(InputError):
            Ablation.parse(bad)


def test_options_are_checked():
    with pytest.raises(ConfigError, match="jitter"):
        EvalOptions(episodes=2, noise=("jitter=-1",))
    with pytest.raises(ConfigError, match="episodes"):
        EvalOptions(episodes=0)
    with pytest.raises(ConfigError, match="repeat"):
        EvalOptions(episodes=2, noise=("none", "none"))
    n = DetectorNoise(jitter=2.0, miss=0.2, seed=7)
    assert DetectorNoise.parse(noise_text(n)) == n
    assert noise_text(DetectorNoise()) == "none"


def test_cli_reports_bad_options_without_a_traceback(tmp_path):
    r = CliRunner().invoke(app, ["eval", "--episodes", "2", "--ablation", "sideways",
                                 "--out", str(tmp_path)])
    assert r.exit_code == 1 and "unknown option 'sideways'" in r.output
    assert "Traceback" not in r.output


# --- a 10-episode suite end to end ---


@pytest.fixture(scope="module")
def suite_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("eval")
    r = CliRunner().invoke(app, ["eval", "--episodes", "10", "--seed", "4", "--size", "small",
                                 "--max-steps", "45", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "success" in r.output and "episodes/s" in r.output
    return out


def test_suite_writes_lines_summary_table_and_plots(suite_dir):
    lines = [json.loads(s) for s in (suite_dir / "episodes.jsonl").read_text().splitlines()]
    assert [r["index"] for r in lines] == list(range(10))
    assert not (suite_dir / "episodes.partial.jsonl").exists()  # replaced by the sorted file
    for r in lines:
        assert "error" not in r, r.get("traceback")
        assert (suite_dir / r["scenario_file"]).is_file()
        assert set(r["runs"]) == {"baseline", "action_aware"}
        assert r["gt"]["category"] in ("open", "soft", "blocked")
        assert isinstance(r["parse_ok"], bool)
        for m in r["runs"].values():
            if r["gt"]["allowed_path"]["exists"]:
                assert 0.0 <= m["spl"] <= 1.0
                assert (m["spl"] > 0) == m["success"]
            else:
                assert m["spl"] is None and m["correct_give_up"] is not None
            assert m["violation"] == (bool(m["through_forbidden"])
                                      or m["cleared_solid_cells"] > 0)
    summary = json.loads((suite_dir / "summary.json").read_text())
    agg = summary["by_noise"]["none"]
    for mode in ("baseline", "action_aware"):
        a = agg[mode]
        assert a["episodes"] == 10
        assert a["success"]["n"] + a["correct_give_up"]["n"] == 10
        assert sum(a["failures"].values()) == a["success"]["n"] - a["success"]["k"]
        assert a["parse_ok"]["n"] == 10
        for key in ("success", "violation", "collision"):
            if a[key]["n"]:
                assert a[key]["lo"] <= a[key]["rate"] <= a[key]["hi"]
    assert sum(summary["categories"].values()) == 10
    assert "baseline" in (suite_dir / "table.txt").read_text()
    for png in ("success_violations_vs_noise.png", "spl.png"):
        assert (suite_dir / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_suite_ground_truth_checked_independently(suite_dir):
    """Each line's ground truth against this file's own occupancy and Dijkstra at the same
    2.5 cm grid: the same existence, and a pulled length within the octile bounds."""
    lines = [json.loads(s) for s in (suite_dir / "episodes.jsonl").read_text().splitlines()]
    res = 0.025
    for r in lines:
        data = yaml.safe_load((suite_dir / r["scenario_file"]).read_text())
        allowed = set(r["gt"]["allowed_soft"])
        assert allowed == {i for i, o in enumerate(data["objects"]) if not o["solid"]
                           and r["meta"]["instruction_intent"]["status"][o["name"]] == "allowed"}
        free = _free(data, allowed, res)
        st_, go = data["robot"]["start"], data["goal"]
        s, g = _cell(st_["x"], st_["y"], res), _cell(go["x"], go["y"], res)
        d = _csgraph_dijkstra(free, s, g) if free[s] and free[g] else None
        assert r["gt"]["allowed_path"]["exists"] == (d is not None), r["index"]
        if d is not None:
            length = r["gt"]["allowed_path"]["length_m"]
            assert d * res / 1.0824 - 3 * res <= length <= d * res + 2 * res


def test_a_line_reruns_alone_with_travnav_run(suite_dir):
    lines = [json.loads(s) for s in (suite_dir / "episodes.jsonl").read_text().splitlines()]
    r = next((x for x in lines if x["runs"]["action_aware"]["path_found"]), lines[0])
    assert r["rerun"].startswith("travnav run scenarios/ep_")
    args = r["rerun"].split()[2:]
    args = [a.strip("'") for a in args]
    out = suite_dir / "rerun"
    res = CliRunner().invoke(app, ["run", str(suite_dir / args[0]), *args[1:], "--out",
                                   str(out)])
    assert res.exit_code == 0, res.output
    rep = json.loads((out / "report.json").read_text())
    for mode in ("baseline", "action_aware"):
        assert rep["runs"][mode]["reached_goal"] == r["runs"][mode]["success"]
        assert rep["runs"][mode]["steps"] == r["runs"][mode]["steps"]
        assert rep["runs"][mode]["collisions"] == r["runs"][mode]["collisions"]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.text(alphabet="abcdeghiklmnoprstuvx-=,.0123456789 ", max_size=20),
                max_size=4))
def test_ablation_parser_fuzz_input_error_or_a_valid_ablation(tokens):
    try:
        a = Ablation.parse(tokens)
    except InputError as exc:
        assert "--ablation" in str(exc)
    else:
        assert isinstance(a.paper_evidence, bool) and isinstance(a.thickness, bool)
        assert a.depth_gate_m is None or a.depth_gate_m >= 0
        assert Ablation.parse([a.label()]) == a
