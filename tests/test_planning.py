"""Planner tests: optimality against scipy's Dijkstra on the same graph, path validity, NoPath
reasons, goal tolerance, weighted A* bound, smoothing and workspace reuse."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from travnav.costmap.grid import Costmap2D
from travnav.errors import ConfigError, InputError
from travnav.planning import NoPath, Path, PlannerConfig, plan, workspace
from travnav.planning._kernels import MAX_GEN

MOVES = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)]


# ----------------------------------------------------------------------------- reference
def passable_and_weight(data: np.ndarray, cfg: PlannerConfig) -> tuple[np.ndarray, np.ndarray]:
    c = data.astype(np.float64)
    unknown = data == 255
    c[unknown] = cfg.unknown_cost
    passable = (data < 253) | (unknown & cfg.allow_unknown)
    return passable, 1.0 + cfg.cost_multiplier * c / 252.0


def reference_graph(data: np.ndarray, res: float, cfg: PlannerConfig) -> csr_matrix:
    """The planner's graph built independently with numpy (rows = source cell index)."""
    H, W = data.shape
    passable, w = passable_and_weight(data, cfg)
    diag_len = 1.0 if cfg.cost_model == "pyastar2d" else math.sqrt(2.0)
    corners = cfg.cost_model == "nav2"
    ys, xs = np.mgrid[0:H, 0:W]
    rows, cols, vals = [], [], []
    for dx, dy in MOVES:
        nx, ny = xs + dx, ys + dy
        ok = (nx >= 0) & (nx < W) & (ny >= 0) & (ny < H)
        ok &= passable
        nxc, nyc = np.clip(nx, 0, W - 1), np.clip(ny, 0, H - 1)
        ok &= passable[nyc, nxc]
        step = res * (diag_len if dx and dy else 1.0)
        if dx and dy and corners:
            side_a = passable[ys, nxc]
            side_b = passable[nyc, xs]
            ok &= side_a | side_b
        mean = cfg.cost_model == "skimage"
        cost = step * 0.5 * (w + w[nyc, nxc]) if mean else step * w[nyc, nxc]
        rows.append((ys * W + xs)[ok])
        cols.append((nyc * W + nxc)[ok])
        vals.append(cost[ok])
    return csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(H * W, H * W))


def reference_cost(data, res, cfg, start, goal) -> float:
    W = data.shape[1]
    dist = dijkstra(reference_graph(data, res, cfg), indices=start[1] * W + start[0])
    return float(dist[goal[1] * W + goal[0]])


def independent_path_cost(data, res, cfg, cells) -> float:
    _, w = passable_and_weight(data, cfg)
    total = 0.0
    for (x0, y0), (x1, y1) in itertools.pairwise(cells):
        diag = x0 != x1 and y0 != y1
        step = res * ((1.0 if cfg.cost_model == "pyastar2d" else math.sqrt(2)) if diag else 1.0)
        if cfg.cost_model == "skimage":
            total += step * 0.5 * (w[y0, x0] + w[y1, x1])
        else:
            total += step * w[y1, x1]
    return total


def assert_valid_path(p: Path, data: np.ndarray, cfg: PlannerConfig, start, goal) -> None:
    passable, _ = passable_and_weight(data, cfg)
    cells = p.cells
    assert tuple(cells[0]) == tuple(start)
    assert tuple(cells[-1]) == tuple(goal)
    assert passable[cells[:, 1], cells[:, 0]].all(), "path enters a blocked cell"
    steps = np.diff(cells, axis=0)
    assert (np.abs(steps).max(axis=1) == 1).all(), "consecutive cells are not 8-neighbours"
    if cfg.cost_model == "nav2":
        for (x0, y0), (dx, dy) in zip(cells[:-1], steps, strict=True):
            if dx and dy:
                assert passable[y0, x0 + dx] or passable[y0 + dy, x0], "corner cut"


def centre(cell, res=1.0, ox=0.0, oy=0.0):
    return ox + (cell[0] + 0.5) * res, oy + (cell[1] + 0.5) * res


# ----------------------------------------------------------------------------- strategies
cost_values = st.one_of(st.just(0), st.integers(0, 252), st.sampled_from([253, 254, 255]),
                        st.integers(0, 40))


@st.composite
def problems(draw, max_side: int = 12):
    h = draw(st.integers(1, max_side))
    w = draw(st.integers(1, max_side))
    data = draw(arrays(np.uint8, (h, w), elements=cost_values))
    start = (draw(st.integers(0, w - 1)), draw(st.integers(0, h - 1)))
    goal = (draw(st.integers(0, w - 1)), draw(st.integers(0, h - 1)))
    res = draw(st.sampled_from([0.05, 0.1, 1.0, 0.3]))
    cfg = PlannerConfig(
        cost_multiplier=draw(st.sampled_from([0.0, 1.0, 2.0, 3.7])),
        allow_unknown=draw(st.booleans()),
        unknown_cost=draw(st.sampled_from([252, 0, 100])),
    )
    frac = (draw(st.floats(0.01, 0.99)), draw(st.floats(0.01, 0.99)))
    return data, res, cfg, start, goal, frac


PROPERTY = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


# ----------------------------------------------------------------------------- properties
@PROPERTY
@given(problems(), st.sampled_from(["nav2", "pyastar2d", "skimage"]))
def test_cost_matches_dijkstra_and_path_is_valid(problem, model):
    data, res, cfg, start, goal, frac = problem
    cfg = PlannerConfig(cost_multiplier=cfg.cost_multiplier, allow_unknown=cfg.allow_unknown,
                        unknown_cost=cfg.unknown_cost, cost_model=model)
    ox, oy = -1.5, 2.25
    cm = Costmap2D(data, res, ox, oy)
    s_xy = (ox + (start[0] + frac[0]) * res, oy + (start[1] + frac[1]) * res)
    g_xy = (ox + (goal[0] + frac[1]) * res, oy + (goal[1] + frac[0]) * res)
    result = plan(cm, s_xy, g_xy, cfg)
    passable, _ = passable_and_weight(data, cfg)
    ref = reference_cost(data, res, cfg, start, goal) if passable[start[1], start[0]] else math.inf
    if not math.isfinite(ref):
        assert isinstance(result, NoPath) and not result.found
        if not passable[start[1], start[0]]:
            assert result.reason == "start_blocked"
        elif not passable[goal[1], goal[0]]:
            assert result.reason == "goal_blocked"
        else:
            assert result.reason == "disconnected"
        return
    assert isinstance(result, Path) and result.found
    assert result.cost == pytest.approx(ref, rel=1e-9, abs=1e-12)
    assert_valid_path(result, data, cfg, start, goal)
    assert result.cost == pytest.approx(independent_path_cost(data, res, cfg, result.cells),
                                        rel=1e-9, abs=1e-12)
    np.testing.assert_allclose(result.waypoints[:, 0], ox + (result.cells[:, 0] + 0.5) * res)
    np.testing.assert_allclose(result.waypoints[:, 1], oy + (result.cells[:, 1] + 0.5) * res)
    steps = np.abs(np.diff(result.cells, axis=0)).sum(axis=1)
    length = res * (np.count_nonzero(steps == 1) + math.sqrt(2) * np.count_nonzero(steps == 2))
    assert result.length_m == pytest.approx(length)
    assert result.expansions >= len(result.cells)


@PROPERTY
@given(problems(max_side=16), st.sampled_from([1.0, 1.25, 2.0, 5.0]))
def test_weighted_astar_respects_its_bound(problem, eps):
    data, res, cfg, start, goal, _ = problem
    cfg = PlannerConfig(cost_multiplier=cfg.cost_multiplier, allow_unknown=cfg.allow_unknown,
                        epsilon=eps)
    cm = Costmap2D(data, res)
    result = plan(cm, centre(start, res), centre(goal, res), cfg)
    passable, _ = passable_and_weight(data, cfg)
    ref = reference_cost(data, res, cfg, start, goal) if passable[start[1], start[0]] else math.inf
    assert result.found == math.isfinite(ref)
    if result.found:
        assert result.cost_bound == eps
        assert ref * (1 - 1e-9) <= result.cost <= eps * ref * (1 + 1e-9) + 1e-12
        assert_valid_path(result, data, cfg, start, goal)


def segment_touches(x0, y0, x1, y1, W, H) -> list[tuple[int, int]]:
    """Cells whose closed square the segment between two cell centres meets (slab test)."""
    out = []
    ax, ay, bx, by = x0 + 0.5, y0 + 0.5, x1 + 0.5, y1 + 0.5
    for cy in range(min(y0, y1) - 1, max(y0, y1) + 2):
        for cx in range(min(x0, x1) - 1, max(x0, x1) + 2):
            if not (0 <= cx < W and 0 <= cy < H):
                continue
            t0, t1 = 0.0, 1.0
            hit = True
            for a, d, lo in ((ax, bx - ax, cx), (ay, by - ay, cy)):
                if d == 0:
                    if not (lo <= a <= lo + 1):
                        hit = False
                    continue
                ta, tb = (lo - a) / d, (lo + 1 - a) / d
                t0, t1 = max(t0, min(ta, tb)), min(t1, max(ta, tb))
            if hit and t0 <= t1 + 1e-12:
                out.append((cx, cy))
    return out


@PROPERTY
@given(problems(max_side=16), st.sampled_from([1.0, 1.5]))
def test_smoothing_never_blocked_never_costlier(problem, eps):
    data, res, cfg, start, goal, _ = problem
    cfg = PlannerConfig(cost_multiplier=cfg.cost_multiplier, allow_unknown=cfg.allow_unknown,
                        epsilon=eps)
    cm = Costmap2D(data, res)
    raw = plan(cm, centre(start, res), centre(goal, res), cfg)
    sm = plan(cm, centre(start, res), centre(goal, res),
              PlannerConfig(cost_multiplier=cfg.cost_multiplier,
                            allow_unknown=cfg.allow_unknown, epsilon=eps, smooth=True))
    assert raw.found == sm.found
    if not raw.found:
        return
    passable, _ = passable_and_weight(data, cfg)
    assert sm.cost <= raw.cost * (1 + 1e-9) + 1e-12
    assert sm.length_m <= raw.length_m * (1 + 1e-9) + 1e-12
    if eps == 1.0:  # the Bresenham path is a path of the graph, so it cannot beat the optimum
        assert sm.cost == pytest.approx(raw.cost, rel=1e-9, abs=1e-12)
    assert tuple(sm.cells[0]) == start and tuple(sm.cells[-1]) == goal
    # corners are cells of the raw path, in order
    raw_index = {tuple(c): i for i, c in enumerate(raw.cells)}
    order = [raw_index[tuple(c)] for c in sm.cells]
    assert order == sorted(order)
    H, W = data.shape
    for (x0, y0), (x1, y1) in itertools.pairwise(sm.cells):
        if max(abs(x1 - x0), abs(y1 - y0)) <= 1:
            continue  # an original A* move
        for cx, cy in segment_touches(x0, y0, x1, y1, W, H):
            assert passable[cy, cx], f"segment {(x0, y0)}->{(x1, y1)} touches blocked {(cx, cy)}"


def test_smoothing_straightens_open_space():
    data = np.zeros((40, 40), np.uint8)
    cm = Costmap2D(data, 0.1)
    raw = plan(cm, (0.05, 0.05), (3.95, 1.55))
    sm = plan(cm, (0.05, 0.05), (3.95, 1.55), PlannerConfig(smooth=True))
    assert sm.smoothed and len(sm.cells) == 2
    assert sm.length_m == pytest.approx(0.1 * math.hypot(39, 15))
    assert sm.length_m < raw.length_m
    assert sm.cost == pytest.approx(raw.cost)


def test_smoothing_keeps_clear_of_a_wall_corner():
    data = np.zeros((30, 30), np.uint8)
    data[0:20, 15] = 254
    cm = Costmap2D(data, 1.0)
    sm = plan(cm, (2.5, 2.5), (28.5, 2.5), PlannerConfig(smooth=True))
    assert sm.found
    passable = data < 253
    long_segments = 0
    for (x0, y0), (x1, y1) in itertools.pairwise(sm.cells):
        if max(abs(x1 - x0), abs(y1 - y0)) <= 1:
            continue  # A* moves past the wall's end corner (one blocked side, allowed)
        long_segments += 1
        for cx, cy in segment_touches(x0, y0, x1, y1, 30, 30):
            assert passable[cy, cx]
    assert long_segments == 2
    assert sm.cells[:, 1].max() == 20


def test_high_cost_band_is_avoided_when_a_detour_is_cheaper():
    data = np.zeros((21, 21), np.uint8)
    data[:, 10] = 250
    data[0, 10] = 0  # a free gap at the bottom row
    cm = Costmap2D(data, 1.0)
    p = plan(cm, (0.5, 10.5), (20.5, 10.5), PlannerConfig(cost_multiplier=50.0))
    assert tuple(p.cells[np.argmax(p.cells[:, 0] == 10)]) == (10, 0)
    p2 = plan(cm, (0.5, 10.5), (20.5, 10.5), PlannerConfig(cost_multiplier=0.0))
    assert p2.cost == pytest.approx(20.0)


# ----------------------------------------------------------------------------- reasons
def test_no_path_reasons():
    data = np.zeros((10, 10), np.uint8)
    data[:, 5] = 254
    data[2, 2] = 253
    data[7, 7] = 255
    cm = Costmap2D(data, 0.5, origin_x=1.0, origin_y=-1.0)
    assert plan(cm, (0.9, 0.0), (2.0, 0.0)).reason == "start_outside_map"
    assert plan(cm, (1.2, 0.0), (6.1, 0.0)).reason == "goal_outside_map"
    assert plan(cm, centre((2, 2), 0.5, 1.0, -1.0), (1.2, 0.0)).reason == "start_blocked"
    assert plan(cm, (1.2, 0.0), centre((2, 2), 0.5, 1.0, -1.0)).reason == "goal_blocked"
    assert plan(cm, (1.2, 0.0), centre((7, 7), 0.5, 1.0, -1.0)).reason == "goal_blocked"
    r = plan(cm, (1.2, 0.0), centre((8, 1), 0.5, 1.0, -1.0))
    assert r.reason == "disconnected" and r.expansions > 0 and not r.found
    unknown_ok = PlannerConfig(allow_unknown=True)
    assert plan(cm, centre((8, 1), 0.5, 1.0, -1.0), centre((7, 7), 0.5, 1.0, -1.0),
                unknown_ok).found


def test_corner_rule_blocks_only_two_blocked_sides():
    data = np.zeros((2, 2), np.uint8)
    data[0, 1] = 254
    data[1, 0] = 254
    cm = Costmap2D(data, 1.0)
    assert plan(cm, (0.5, 0.5), (1.5, 1.5)).reason == "disconnected"
    assert plan(cm, (0.5, 0.5), (1.5, 1.5), PlannerConfig(cost_model="pyastar2d")).found
    data[1, 0] = 0  # one blocked side: the diagonal is allowed, as in nav2 Smac
    p = plan(Costmap2D(data, 1.0), (0.5, 0.5), (1.5, 1.5))
    assert len(p.cells) == 2 and p.cost == pytest.approx(math.sqrt(2))


def test_start_equals_goal():
    cm = Costmap2D(np.full((3, 3), 100, np.uint8), 0.1)
    p = plan(cm, (0.15, 0.15), (0.12, 0.18))
    assert p.found and p.cost == 0.0 and p.length_m == 0.0 and p.cells.tolist() == [[1, 1]]


def test_bad_inputs_raise_travnav_errors():
    cm = Costmap2D(np.zeros((3, 3), np.uint8), 0.1)
    with pytest.raises(InputError, match="start_xy"):
        plan(cm, (float("nan"), 0.0), (0.1, 0.1))
    with pytest.raises(InputError, match="goal_xy"):
        plan(cm, (0.1, 0.1), "here")  # type: ignore[arg-type]
    with pytest.raises(InputError, match="Costmap2D"):
        plan(np.zeros((3, 3)), (0.1, 0.1), (0.1, 0.1))  # type: ignore[arg-type]
    for kwargs, fieldname in [({"epsilon": 0.9}, "epsilon"),
                              ({"cost_multiplier": -1}, "cost_multiplier"),
                              ({"unknown_cost": 253}, "unknown_cost"),
                              ({"goal_tolerance": float("inf")}, "goal_tolerance"),
                              ({"cost_model": "dijkstra"}, "cost_model")]:
        with pytest.raises(ConfigError, match=fieldname):
            PlannerConfig(**kwargs)


# ----------------------------------------------------------------------------- tolerance
def brute_force_goal(data, res, gxy, tol, cfg):
    passable, _ = passable_and_weight(data, cfg)
    best = None
    for my in range(data.shape[0]):
        for mx in range(data.shape[1]):
            if not passable[my, mx]:
                continue
            d = math.hypot((mx + 0.5) * res - gxy[0], (my + 0.5) * res - gxy[1])
            if d <= tol and (best is None or (d, my, mx) < best):
                best = (d, my, mx)
    return None if best is None else (best[2], best[1])


@settings(max_examples=100, deadline=None)
@given(arrays(np.uint8, (9, 11), elements=st.sampled_from([0, 0, 254, 253, 255, 10])),
       st.floats(0.0, 1.09), st.floats(0.0, 0.89), st.sampled_from([0.0, 0.1, 0.25, 0.5]))
def test_goal_tolerance_picks_the_nearest_passable_cell(data, gx, gy, tol):
    res = 0.1
    data[0, 0] = 0
    cm = Costmap2D(data, res)
    cfg = PlannerConfig(goal_tolerance=tol)
    result = plan(cm, (0.05, 0.05), (gx, gy), cfg)
    goal_cell = cm.world_to_map(gx, gy)
    assert goal_cell is not None
    if data[goal_cell[1], goal_cell[0]] < 253:
        expect = goal_cell
    else:
        expect = brute_force_goal(data, res, (gx, gy), tol, cfg)
    if expect is None:
        assert result.reason == "goal_blocked"
        return
    ref = reference_cost(data, res, cfg, (0, 0), expect)
    if not math.isfinite(ref):
        assert result.reason == "disconnected"
        return
    assert result.goal_cell == expect and tuple(result.cells[-1]) == expect
    assert result.cost == pytest.approx(ref, rel=1e-9)


def test_goal_tolerance_tie_is_deterministic():
    data = np.zeros((5, 5), np.uint8)
    data[2, 2] = 254
    cm = Costmap2D(data, 1.0)
    p = plan(cm, (0.5, 0.5), (2.5, 2.5), PlannerConfig(goal_tolerance=1.0))
    assert p.goal_cell == (2, 1)  # four cells at 1 m: smallest my, then smallest mx
    assert plan(cm, (0.5, 0.5), (2.5, 2.5), PlannerConfig(goal_tolerance=0.99)).reason \
        == "goal_blocked"


# ----------------------------------------------------------------------------- workspace
def test_workspace_reused_across_calls_and_sizes():
    workspace.clear_cache()
    rng = np.random.default_rng(3)
    maps = {shape: rng.choice([0, 0, 0, 50, 254], size=shape).astype(np.uint8)
            for shape in [(30, 40), (41, 29), (200, 180)]}
    for d in maps.values():
        d[0, 0] = d[-1, -1] = 0
    cfg = PlannerConfig()
    expected = {s: reference_cost(d, 0.1, cfg, (0, 0), (s[1] - 1, s[0] - 1))
                for s, d in maps.items()}
    first = plan(Costmap2D(maps[(30, 40)], 0.1), (0.05, 0.05), (3.95, 2.95))
    ws = workspace._cache[(30, 40)]
    for _ in range(3):
        for shape, d in maps.items():
            cm = Costmap2D(d, 0.1)
            goal = centre((shape[1] - 1, shape[0] - 1), 0.1)
            r = plan(cm, (0.05, 0.05), goal)
            assert r.found == math.isfinite(expected[shape])
            if r.found:
                assert r.cost == pytest.approx(expected[shape], rel=1e-9)
    assert len(workspace.cached_shapes()) <= workspace.MAX_CACHED_SHAPES
    # two sizes are cached, so (30, 40) was evicted by the later ones and got fresh buffers,
    # which must not change the answer
    assert workspace._cache.get((30, 40)) is not ws
    r = plan(Costmap2D(maps[(30, 40)], 0.1), (0.05, 0.05), (3.95, 2.95))
    assert r.found == first.found
    if r.found:
        assert r.cost == first.cost
        np.testing.assert_array_equal(r.cells, first.cells)


def test_same_size_reuses_the_same_buffers():
    workspace.clear_cache()
    cm = Costmap2D(np.zeros((20, 20), np.uint8), 0.1)
    plan(cm, (0.05, 0.05), (1.95, 1.95))
    ws = workspace._cache[(20, 20)]
    plan(cm, (1.95, 0.05), (0.05, 1.95))
    assert workspace._cache[(20, 20)] is ws and ws.gen == 2


def test_heap_grows_and_is_kept(monkeypatch):
    workspace.clear_cache()
    monkeypatch.setattr(workspace, "_INITIAL_HEAP_ROWS", 2)
    rng = np.random.default_rng(5)
    data = rng.integers(0, 253, size=(60, 70)).astype(np.uint8)
    cm = Costmap2D(data, 0.1)
    r = plan(cm, centre((35, 30), 0.1), centre((0, 59), 0.1))
    assert r.cost == pytest.approx(reference_cost(data, 0.1, PlannerConfig(), (35, 30), (0, 59)),
                                   rel=1e-9)
    grown = workspace._cache[(60, 70)].heap
    assert grown.shape[0] > 2
    plan(cm, centre((0, 0), 0.1), centre((69, 59), 0.1))
    assert workspace._cache[(60, 70)].heap.shape[0] >= grown.shape[0]


def test_generation_wraparound_clears_state():
    workspace.clear_cache()
    data = np.zeros((15, 15), np.uint8)
    data[3:12, 7] = 254
    cm = Costmap2D(data, 1.0)
    before = plan(cm, (0.5, 7.5), (14.5, 7.5))
    workspace._cache[(15, 15)].gen = MAX_GEN
    after = plan(cm, (0.5, 7.5), (14.5, 7.5))
    assert workspace._cache[(15, 15)].gen == 1
    assert after.cost == before.cost
    np.testing.assert_array_equal(after.cells, before.cells)


def test_large_random_map_matches_dijkstra():
    rng = np.random.default_rng(11)
    data = rng.integers(0, 253, size=(150, 170)).astype(np.uint8)
    data[rng.random(data.shape) < 0.25] = 254
    data[rng.random(data.shape) < 0.05] = 255
    cfg = PlannerConfig(allow_unknown=True, unknown_cost=200)
    cm = Costmap2D(data, 0.05)
    for _ in range(5):
        s = (int(rng.integers(170)), int(rng.integers(150)))
        g = (int(rng.integers(170)), int(rng.integers(150)))
        data[s[1], s[0]] = data[g[1], g[0]] = 0
        ref = reference_cost(data, 0.05, cfg, s, g)
        r = plan(cm, centre(s, 0.05), centre(g, 0.05), cfg)
        assert r.found == math.isfinite(ref)
        if r.found:
            assert r.cost == pytest.approx(ref, rel=1e-9)
            assert_valid_path(r, data, cfg, s, g)
