"""Layer rules of the action-aware layered costmap, checked against nav2's semantics."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

from travnav.costmap import (
    FREE_SPACE,
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
    NO_INFORMATION,
    Costmap2D,
    CostmapConfig,
    LayeredCostmap,
    inflate,
)
from travnav.costmap.layers import Bounds
from travnav.costmap.layers.inflation_layer import compute_cost, inflation_kernel
from travnav.costmap.layers.obstacle_layer import raytrace_line
from travnav.costmap.render import COLOURS, costmap_to_rgb, save_costmap_png
from travnav.errors import ConfigError, InputError

RES = 0.05


def room(width: int = 120, height: int = 80, curtain_x: int | None = 60) -> Costmap2D:
    """A walled room; an optional full-height 'curtain' column splits it (a SLAM map)."""
    d = np.zeros((height, width), np.uint8)
    d[0, :] = d[-1, :] = d[:, 0] = d[:, -1] = LETHAL_OBSTACLE
    if curtain_x is not None:
        d[:, curtain_x] = LETHAL_OBSTACLE
    return Costmap2D(d, RES)


def fan(origin: tuple[float, float], x_hit: float, n: int = 181, z: float = 0.3,
        half_angle: float = 0.9) -> np.ndarray:
    """Points of a scan fan hitting the vertical line x = x_hit."""
    ang = np.linspace(-half_angle, half_angle, n)
    dx = x_hit - origin[0]
    return np.stack([np.full(n, x_hit), origin[1] + np.tan(ang) * dx, np.full(n, z)], axis=1)


def connected(costmap: Costmap2D, a: tuple[float, float], b: tuple[float, float]) -> bool:
    """Are a and b joined through cells the robot centre may enter (< 253), 8-connected?"""
    labels, _ = ndimage.label(costmap.data < INSCRIBED_INFLATED_OBSTACLE, np.ones((3, 3)))
    ca, cb = costmap.world_to_map(*a), costmap.world_to_map(*b)
    return bool(labels[ca[1], ca[0]] != 0 and labels[ca[1], ca[0]] == labels[cb[1], cb[0]])


# --- inflation ---------------------------------------------------------------------------

def test_inflation_values_match_nav2_formula() -> None:
    # inscribed 0.2 m, factor 10: 92 at 0.3 m, 7 at 0.55 m (the check values).
    assert compute_cost(6, RES, 0.2, 10.0) == 92
    assert compute_cost(11, RES, 0.2, 10.0) == 7
    assert compute_cost(0, RES, 0.2, 10.0) == LETHAL_OBSTACLE
    assert compute_cost(4, RES, 0.2, 10.0) == INSCRIBED_INFLATED_OBSTACLE
    k = inflation_kernel(RES, 0.2, 0.55, 10.0)
    r = (k.shape[0] - 1) // 2
    assert r == 11
    assert k[r, r + 11] == 7 and k[r + 11, r + 1] == 0  # beyond 0.55 m: no cost


def test_inflation_always_reaches_the_inscribed_radius() -> None:
    # inflation_radius < robot radius must not let a 0.22 m robot's centre near a wall.
    cm = Costmap2D(np.zeros((41, 41), np.uint8), RES)
    cm.data[20, 20] = LETHAL_OBSTACLE
    out = inflate(cm, robot_radius=0.22, inflation_radius=0.1).data
    assert out[20, 24] == INSCRIBED_INFLATED_OBSTACLE  # 0.20 m away
    assert out[20, 25] == FREE_SPACE  # 0.25 m: beyond both radii


def _reference_inflation(data: np.ndarray, res: float, inscribed: float, radius: float,
                         factor: float, inflate_unknown: bool) -> np.ndarray:
    """Independent reference: exact Euclidean distance transform + nav2's combination rule."""
    lethal = data == LETHAL_OBSTACLE
    out = data.copy()
    if not lethal.any():
        return out
    dist = ndimage.distance_transform_edt(~lethal)
    cost = np.zeros(data.shape, np.int64)
    for idx in np.ndindex(data.shape):
        d = dist[idx]
        if d * res <= max(radius, inscribed) + 1e-9:
            cost[idx] = compute_cost(d, res, inscribed, factor)
    unknown = data == NO_INFORMATION
    strong = cost >= INSCRIBED_INFLATED_OBSTACLE
    take_unknown = unknown & (strong | (inflate_unknown & (cost > 0)))
    out[take_unknown] = cost[take_unknown]
    known = ~unknown
    out[known] = np.maximum(data[known], cost[known]).astype(np.uint8)
    return out


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(3, 40), st.integers(3, 40),
       st.floats(0.0, 0.3), st.floats(0.05, 0.6), st.sampled_from([1.0, 3.0, 10.0]),
       st.booleans())
def test_inflate_matches_distance_transform_reference(seed, w, h, inscribed, radius, factor,
                                                       inflate_unknown) -> None:
    rng = np.random.default_rng(seed)
    data = rng.choice(np.array([0, 0, 0, 0, 40, 254, 255], np.uint8), size=(h, w))
    cm = Costmap2D(data, RES)
    got = inflate(cm, inscribed, radius, factor, inflate_unknown).data
    want = _reference_inflation(data, RES, inscribed, radius, factor, inflate_unknown)
    np.testing.assert_array_equal(got, want)


def test_cleared_cells_are_not_inflation_sources() -> None:
    lc = LayeredCostmap(room(), CostmapConfig(robot_radius=0.2).paper())
    origin = np.array([1.5, 2.0, 0.3])
    lc.update(origin, fan((1.5, 2.0), 60 * RES + RES / 2), np.ones(181, bool))
    cm = lc.costmap
    # The curtain cells in view and their neighbours are free (not inscribed) now.
    row = cm.data[40, 55:66]
    assert (row == FREE_SPACE).all(), row


# --- raytracing --------------------------------------------------------------------------

def _nav2_raytrace_reference(x0, y0, x1, y1, max_len=2**31, min_len=0) -> list[tuple[int, int]]:
    """A line-by-line Python transcription of nav2 Costmap2D::raytraceLine + bresenham2D."""
    dx_full, dy_full = x1 - x0, y1 - y0
    dist = math.hypot(dx_full, dy_full)
    if dist < min_len:
        return []
    if dist > 0:
        sx, sy = int(x0 + dx_full / dist * min_len), int(y0 + dy_full / dist * min_len)
    else:
        sx, sy = x0, y0
    dx, dy = x1 - sx, y1 - sy
    adx, ady = abs(dx), abs(dy)
    ox, oy = (dx > 0) - (dx < 0), (dy > 0) - (dy < 0)
    scale = 1.0 if dist == 0 else min(1.0, max_len / dist)
    cells = []
    x, y = sx, sy
    if adx >= ady:
        err, end = adx // 2, min(int(scale * adx), adx)
        for _ in range(end):
            cells.append((x, y))
            x += ox
            err += ady
            if err >= adx:
                y += oy
                err -= adx
    else:
        err, end = ady // 2, min(int(scale * ady), ady)
        for _ in range(end):
            cells.append((x, y))
            y += oy
            err += adx
            if err >= ady:
                x += ox
                err -= ady
    cells.append((x, y))
    return cells


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 39), st.integers(0, 29), st.integers(0, 39), st.integers(0, 29),
       st.integers(0, 60), st.integers(0, 10))
def test_raytrace_line_is_nav2s(x0, y0, x1, y1, max_len, min_len) -> None:
    grid = np.full((30, 40), 7, np.uint8)
    bb = np.array([2**62, 2**62, -(2**62), -(2**62)], np.int64)
    raytrace_line(grid, np.uint8(0), x0, y0, x1, y1, max_len, min_len, bb)
    want = _nav2_raytrace_reference(x0, y0, x1, y1, max_len, min_len)
    got = {(int(x), int(y)) for y, x in zip(*np.nonzero(grid == 0), strict=True)}
    assert got == set(want)
    if min_len == 0 and max_len >= math.hypot(x1 - x0, y1 - y0):
        # Full lines: start and end cell included, 8-connected, one cell per major step.
        assert want[0] == (x0, y0) and want[-1] == (x1, y1)
        assert len(want) == max(abs(x1 - x0), abs(y1 - y0)) + 1
        steps = np.abs(np.diff(np.array(want), axis=0))
        assert (steps <= 1).all()


# --- obstacle layer ----------------------------------------------------------------------

def open_map(w: int = 100, h: int = 100, value: int = NO_INFORMATION) -> Costmap2D:
    return Costmap2D.filled(w, h, RES, value=value)


def test_marking_and_raytrace_clearing() -> None:
    lc = LayeredCostmap(open_map(), CostmapConfig(robot_radius=0.0, inflation_radius=0.0))
    origin = np.array([1.025, 2.525, 0.2])
    hit = np.array([[2.025, 2.525, 0.2]])
    lc.update(origin, hit, np.array([False]))
    row = lc.costmap.data[50]
    assert row[40] == LETHAL_OBSTACLE  # the hit cell: a mark beats the clear of its own beam
    assert (row[20:40] == FREE_SPACE).all()  # the beam cleared unknown cells to free
    assert row[41] == NO_INFORMATION and row[19] == NO_INFORMATION
    # The obstacle moves away: a longer beam through the old cell clears it.
    lc.update(origin, np.array([[2.525, 2.525, 0.2]]), np.array([False]))
    assert lc.costmap.data[50, 40] == FREE_SPACE and lc.costmap.data[50, 50] == LETHAL_OBSTACLE


def test_mark_beats_clear_within_one_update() -> None:
    lc = LayeredCostmap(open_map(), CostmapConfig(robot_radius=0.0, inflation_radius=0.0))
    origin = np.array([1.025, 2.525, 0.2])
    # One beam ends at x=2.0; a second, longer beam passes through the first one's cell.
    pts = np.array([[2.025, 2.525, 0.2], [3.025, 2.525, 0.2]])
    lc.update(origin, pts, np.array([False, False]))
    assert lc.costmap.data[50, 40] == LETHAL_OBSTACLE
    assert lc.costmap.data[50, 60] == LETHAL_OBSTACLE


def test_ranges_limit_marking_and_clearing() -> None:
    cfg = CostmapConfig(robot_radius=0.0, inflation_radius=0.0, obstacle_max_range=1.0,
                        raytrace_max_range=0.5)
    lc = LayeredCostmap(open_map(), cfg)
    origin = np.array([0.025, 2.525, 0.0])
    lc.update(origin, np.array([[2.025, 2.525, 0.0], [0.525, 2.525, 0.0]]),
              np.array([False, False]))
    row = lc.costmap.data[50]
    assert row[40] == NO_INFORMATION  # 2 m away: beyond obstacle_max_range, not marked
    assert row[10] == LETHAL_OBSTACLE  # 0.5 m: marked
    assert (row[0:11] != NO_INFORMATION).all() and row[11] == NO_INFORMATION  # 0.5 m cleared


def test_off_map_end_points_are_pulled_onto_the_edge() -> None:
    lc = LayeredCostmap(open_map(), CostmapConfig(robot_radius=0.0, inflation_radius=0.0,
                                                   raytrace_max_range=100.0))
    lc.update(np.array([2.525, 2.525, 0.0]), np.array([[10.0, 2.525, 0.0]]), np.array([False]))
    assert (lc.costmap.data[50, 50:] == FREE_SPACE).all()


def test_height_filter_and_nonfinite_points_are_dropped_with_counts() -> None:
    lc = LayeredCostmap(open_map(), CostmapConfig(robot_radius=0.0, inflation_radius=0.0,
                                                   min_obstacle_height=0.1))
    pts = np.array([[2.0, 2.5, 0.05], [2.0, 2.0, np.nan], [np.inf, 1.0, 0.3], [2.0, 3.0, 0.3]])
    stats = lc.update(np.array([1.0, 2.5, 0.3]), pts, np.zeros(4, bool))
    assert stats.n_points == 4 and stats.n_nonfinite == 2 and stats.n_height_filtered == 1
    assert stats.n_marked == 1


def test_no_hit_beams_only_clear() -> None:
    lc = LayeredCostmap(open_map(), CostmapConfig(robot_radius=0.0, inflation_radius=0.0))
    lc.update(np.array([1.025, 2.525, 0.2]), np.array([[2.025, 2.525, 0.2]]), np.array([False]),
              hit=np.array([False]))
    assert lc.costmap.data[50, 40] == FREE_SPACE


@pytest.mark.parametrize(("args", "match"), [
    (([0, 0], np.zeros((1, 3)), [False]), "sensor_origin"),
    (([0, 0, np.nan], np.zeros((1, 3)), [False]), "sensor_origin"),
    (([0, 0, 0], np.zeros((1, 2)), [False]), r"shape \(N, 3\)"),
    (([0, 0, 0], np.zeros((2, 3)), [False]), "traversable"),
    (([0, 0, 0], np.zeros((2, 3)), np.array([0.02, 0.9])), "traversable must be booleans"),
    (([0, 0, 0], np.zeros((1, 3)), np.array([np.nan])), "traversable must be booleans"),
    (([0, 0, 0], np.zeros((1, 3)), np.array([2])), "traversable must be booleans"),
])
def test_bad_update_input_is_rejected_clearly(args, match) -> None:
    lc = LayeredCostmap(open_map(10, 10))
    with pytest.raises(InputError, match=match):
        lc.update(*args)


def test_empty_scan_changes_nothing() -> None:
    lc = LayeredCostmap(room(), CostmapConfig().paper())
    before = lc.costmap.data.copy()
    stats = lc.update(np.array([1.0, 1.0, 0.3]), np.zeros((0, 3)), np.zeros(0, bool))
    assert stats.bounds.is_empty
    np.testing.assert_array_equal(lc.costmap.data, before)


# --- action-aware layer ------------------------------------------------------------------

START, GOAL = (1.5, 2.0), (4.5, 2.0)
CURTAIN_HIT_X = 60 * RES + RES / 2


def test_baseline_cannot_pass_the_curtain_action_aware_can() -> None:
    for action_aware, expect in ((False, False), (True, True)):
        lc = LayeredCostmap(room(), CostmapConfig(action_aware=action_aware).paper())
        trav = np.ones(181, bool)  # segmentation says every point is on the curtain
        lc.update(np.array([*START, 0.3]), fan(START, CURTAIN_HIT_X), trav)
        assert connected(lc.costmap, START, GOAL) is expect
    assert lc.cleared.sum() > 0


def test_static_map_wall_is_cleared_and_remembered_out_of_view() -> None:
    lc = LayeredCostmap(room(), CostmapConfig().paper())
    lc.update(np.array([*START, 0.3]), fan(START, CURTAIN_HIT_X), np.ones(181, bool))
    assert lc.costmap.data[40, 60] == FREE_SPACE
    # Later frames see nothing of the curtain (robot turned away): it stays passable.
    for _ in range(3):
        lc.update(np.array([*START, 0.3]), np.array([[0.3, 2.0, 0.3]]), np.array([False]))
    assert lc.costmap.data[40, 60] == FREE_SPACE
    assert connected(lc.costmap, START, GOAL)


def test_untraversable_evidence_marks_a_cleared_cell_again() -> None:
    lc = LayeredCostmap(room(), CostmapConfig().paper())
    pts = fan(START, CURTAIN_HIT_X)
    lc.update(np.array([*START, 0.3]), pts, np.ones(len(pts), bool))
    # Now the same cell is seen as untraversable (someone parked a chair in the doorway).
    lc.update(np.array([*START, 0.3]), pts[90:91], np.array([False]))
    cell = lc.costmap.world_to_map(*pts[90, :2])
    assert lc.costmap.data[cell[1], cell[0]] == LETHAL_OBSTACLE
    assert not lc.cleared[cell[1], cell[0]]


def test_lethal_wins_over_traversable_in_the_same_update_and_cell() -> None:
    lc = LayeredCostmap(room(), CostmapConfig().paper())
    p = np.array([[CURTAIN_HIT_X, 2.0, 0.3], [CURTAIN_HIT_X, 2.01, 0.3]])
    lc.update(np.array([*START, 0.3]), p, np.array([True, False]))
    cell = lc.costmap.world_to_map(CURTAIN_HIT_X, 2.0)
    assert lc.costmap.data[cell[1], cell[0]] == LETHAL_OBSTACLE


def test_traversable_depth_clears_a_thick_mapped_curtain_only_through_static_lethal() -> None:
    static = room()
    static.data[:, 61:63] = LETHAL_OBSTACLE  # the SLAM map saw the curtain 3 cells thick
    static.data[60:70, 64] = LETHAL_OBSTACLE  # a wall one free cell behind it
    for depth, passable in ((0.0, False), (0.15, True)):
        lc = LayeredCostmap(static, CostmapConfig(**CostmapConfig.PAPER_EVIDENCE,
                                                  traversable_depth_m=depth))
        lc.update(np.array([*START, 0.3]), fan(START, CURTAIN_HIT_X), np.ones(181, bool))
        assert connected(lc.costmap, START, GOAL) is passable  # the depth follows its surface
        assert not lc.cleared[:, 63:].any()  # never beyond the mapped curtain


def _thick_static(depth_cells: int, wall: bool) -> Costmap2D:
    """A room with a curtain ``depth_cells`` thick at columns 60.., optionally hung in a
    doorway of a wall as thick as the curtain (rows outside 30..50 are wall)."""
    static = room(curtain_x=None)
    static.data[:, 60:60 + depth_cells] = LETHAL_OBSTACLE
    if wall:
        static.data[:30, 60:60 + depth_cells] = LETHAL_OBSTACLE
    return static


def test_depth_walk_needs_free_space_behind_and_stays_in_its_row() -> None:
    cfg = CostmapConfig(**CostmapConfig.PAPER_EVIDENCE, traversable_depth_m=0.3)
    # 8 cm curtain: 2 cells; more than 0.3 m (7 cells): no free space within the depth
    for cells, cleared_behind in ((2, True), (8, False)):
        lc = LayeredCostmap(_thick_static(cells, wall=False), cfg)
        lc.update(np.array([*START, 0.3]), fan(START, 60 * RES + 0.001), np.ones(181, bool))
        assert bool(lc.cleared[40, 61]) is cleared_behind
    # with the default evidence the depth opens with its surface: after two frames, not four
    lc = LayeredCostmap(_thick_static(2, wall=False), CostmapConfig(traversable_depth_m=0.3))
    for k in range(2):
        lc.update(np.array([*START, 0.3]), fan(START, 60 * RES + 0.001), np.ones(181, bool))
        assert bool(lc.cleared[40, 61]) is bool(lc.cleared[40, 60]) is (k == 1)
    # a curtain's unknown back (the map ends behind it) clears nothing behind the surface
    static = _thick_static(2, wall=False)
    static.data[:, 62:] = NO_INFORMATION
    lc = LayeredCostmap(static, cfg)
    for _ in range(2):
        lc.update(np.array([*START, 0.3]), fan(START, 60 * RES + 0.001), np.ones(181, bool))
    assert not lc.cleared[:, 61].any()
    # a doorway curtain as thick as its wall: the depth stays in the curtain's rows, even
    # where the fan's rays run obliquely into the wall's end
    lc = LayeredCostmap(_thick_static(2, wall=True), cfg)
    pts = fan(START, 60 * RES + 0.001)
    rows = np.floor(pts[:, 1] / RES).astype(int)
    trav = (rows >= 30) & (rows < 50)
    for _ in range(2):
        lc.update(np.array([*START, 0.3]), pts, trav)
    assert lc.cleared[35:45, 61].all()
    assert not lc.cleared[:30, :].any()


def test_a_bump_marks_lethal_over_a_clearing_and_distrusts_the_depth_around_it() -> None:
    """A curtain with a solid panel right behind it: the map shows one 2-cell band, the depth
    walk clears both; the bumper's contact marks the panel LETHAL (contact layer, over the
    action-aware overwrite) and, within contact_distrust_depth_m, what was cleared only as
    hidden depth is re-marked and stays so; surface cells still clear; a new instruction's
    reset keeps the contact."""
    lc = LayeredCostmap(_thick_static(2, wall=False),
                        CostmapConfig(**CostmapConfig.PAPER_EVIDENCE, traversable_depth_m=0.3))
    pts = fan(START, 60 * RES + 0.001)
    lc.update(np.array([*START, 0.3]), pts, np.ones(181, bool))
    assert lc.cleared[40, 61] and lc.cleared[40, 60]
    assert lc.add_contact(np.array([[61 * RES + 0.01, 40 * RES + 0.01]])) == 1
    assert lc.costmap.data[40, 61] == LETHAL_OBSTACLE  # the bumped cell, whatever was cleared
    assert not lc.cleared[35:46, 61].any()  # depth near the bump: re-marked
    assert lc.cleared[5:10, 61].all()  # depth far from it: kept (more than 1 m away)
    lc.update(np.array([*START, 0.3]), pts, np.ones(181, bool))
    assert not lc.cleared[35:46, 61].any() and lc.cleared[35:46, 60].all()  # surface clears
    lc.reset(("action_aware_layer",))
    assert lc.costmap.data[40, 61] == LETHAL_OBSTACLE  # a contact is a fact: kept


def test_point_without_evidence_is_never_traversable_in_baseline() -> None:
    lc = LayeredCostmap(room(curtain_x=None), CostmapConfig(action_aware=False))
    stats = lc.update(np.array([*START, 0.3]), fan(START, CURTAIN_HIT_X), np.ones(181, bool))
    assert stats.n_traversable == 0 and stats.n_marked > 0
    assert not lc.cleared.any()


# --- update bounds -------------------------------------------------------------------------

@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 6), st.booleans())
def test_incremental_updates_equal_a_full_recompute(seed, n_updates, action_aware) -> None:
    rng = np.random.default_rng(seed)
    static = rng.choice(np.array([0, 0, 0, 254, 255], np.uint8), size=(60, 70))
    cfg = CostmapConfig(action_aware=action_aware, robot_radius=0.1, inflation_radius=0.3,
                        traversable_depth_m=float(rng.choice([0.0, 0.1])))
    lc = LayeredCostmap(Costmap2D(static, RES), cfg)
    for _ in range(n_updates):
        origin = np.array([rng.uniform(0, 3.5), rng.uniform(0, 3.0), 0.2])
        n = int(rng.integers(0, 60))
        ang = rng.uniform(-np.pi, np.pi, n)
        rng_m = rng.uniform(0.05, 4.0, n)
        pts = np.stack([origin[0] + rng_m * np.cos(ang), origin[1] + rng_m * np.sin(ang),
                        np.full(n, 0.2)], axis=1)
        lc.update(origin, pts, rng.random(n) < 0.5, hit=rng.random(n) < 0.9)
    incremental = lc.costmap.data.copy()
    full = Bounds(0, 0, 70, 60)
    master = np.full_like(incremental, NO_INFORMATION)
    for layer in lc.layers:
        layer.update_costs(master, full)
    np.testing.assert_array_equal(incremental, master)


def test_a_scan_update_touches_a_window_not_the_whole_map() -> None:
    big = Costmap2D.filled(2000, 2000, RES, value=FREE_SPACE)
    lc = LayeredCostmap(big)
    ang = np.linspace(-np.pi, np.pi, 720, endpoint=False)
    o = np.array([50.0, 50.0, 0.3])
    pts = np.stack([o[0] + 2.0 * np.cos(ang), o[1] + 2.0 * np.sin(ang), np.full(720, 0.3)], 1)
    stats = lc.update(o, pts, np.zeros(720, bool))
    assert 0 < stats.bounds.area < 200 * 200  # ~ (2 * 3 m range + 2 * 0.55 m) / 0.05 m squared
    assert stats.n_marked == 720


def test_render_colours() -> None:
    cm = Costmap2D(np.array([[0, 100, 253], [254, 255, 0]], np.uint8), RES)
    cleared = np.array([[False, False, False], [False, False, True]])
    rgb = costmap_to_rgb(cm, cleared)
    assert rgb.shape == (2, 3, 3)
    # Row 0 of the picture is the top of the map (the last costmap row).
    assert tuple(rgb[0, 0]) == COLOURS["lethal"] and tuple(rgb[0, 1]) == COLOURS["unknown"]
    assert tuple(rgb[0, 2]) == COLOURS["cleared"] and tuple(rgb[1, 0]) == COLOURS["free"]
    assert tuple(rgb[1, 2]) == COLOURS["inscribed"]


def test_save_costmap_png_writes_the_picture_scaled(tmp_path) -> None:
    from PIL import Image

    cm = Costmap2D(np.array([[0, 100, 253], [254, 255, 0]], np.uint8), RES)
    path = save_costmap_png(cm, tmp_path / "cm.png", scale=3)
    img = np.asarray(Image.open(path))
    assert img.shape == (6, 9, 3)
    np.testing.assert_array_equal(img[::3, ::3], costmap_to_rgb(cm))


# -- the plugin list (nav2's ``plugins`` parameter) ---------------------------------------


def test_layers_come_from_the_plugin_list_in_order():
    from travnav.costmap.layered import DEFAULT_PLUGINS

    static = Costmap2D.filled(20, 20, 0.1, value=int(FREE_SPACE))
    lc = LayeredCostmap(static)
    assert [la.name for la in lc.layers] == list(DEFAULT_PLUGINS)
    # without an inflation layer a lethal mark is not inflated; without the action-aware
    # layer the map is the baseline and nothing is ever cleared
    cfg = CostmapConfig(plugins=("static_layer", "obstacle_layer"), min_obstacle_height=-1.0)
    lc = LayeredCostmap(static, cfg)
    assert lc.inflation_layer is None and lc.action_aware_layer is None
    assert not lc.action_aware
    lc.update(np.zeros(3), np.array([[1.05, 1.05, 0.0]]), np.array([True]))
    assert lc.costmap.data[10, 10] == LETHAL_OBSTACLE  # traversable ignored without the layer
    assert lc.costmap.data[10, 11] == FREE_SPACE  # and no inflation around it
    assert not lc.cleared.any()


def test_unknown_or_repeated_plugins_are_config_errors():
    from travnav.errors import ConfigError

    static = Costmap2D.filled(10, 10, 0.1, value=int(FREE_SPACE))
    with pytest.raises(ConfigError, match=r"unknown layer plugin.*voxel_layer"):
        LayeredCostmap(static, CostmapConfig(plugins=("static_layer", "voxel_layer")))
    with pytest.raises(ConfigError, match="listed twice"):
        LayeredCostmap(static, CostmapConfig(plugins=("static_layer", "static_layer")))


def test_a_custom_layer_joins_the_two_phase_update():
    from travnav.costmap.layered import build_layers
    from travnav.costmap.layers import Bounds, Layer

    class KeepOut(Layer):
        """Marks one cell lethal, like a nav2 keepout filter."""

        name = "keepout_layer"

        def update_bounds(self, observation, bounds):
            return bounds.union(Bounds(3, 3, 4, 4))

        def update_costs(self, master, bounds):
            if bounds.x0 <= 3 < bounds.x1 and bounds.y0 <= 3 < bounds.y1:
                master[3, 3] = LETHAL_OBSTACLE

    static = Costmap2D.filled(10, 10, 0.1, value=int(FREE_SPACE))
    cfg = CostmapConfig(robot_radius=0.0, inflation_radius=0.0)
    layers = build_layers(static, cfg)
    layers.insert(3, KeepOut())  # before inflation, as a nav2 filter would sit
    lc = LayeredCostmap(static, cfg, layers=layers)
    assert lc.layer("keepout_layer") is layers[3]
    assert lc.costmap.data[3, 3] == LETHAL_OBSTACLE
    lc.reset()
    assert lc.costmap.data[3, 3] == LETHAL_OBSTACLE and lc.costmap.data[2, 2] == FREE_SPACE


def test_reset_of_one_layer_keeps_the_others():
    static = Costmap2D.filled(40, 40, 0.05, -1.0, -1.0, value=int(FREE_SPACE))
    static.data[:, 30] = LETHAL_OBSTACLE  # a wall at x = 0.525 the SLAM map saw
    lc = LayeredCostmap(static, CostmapConfig(robot_radius=0.05, inflation_radius=0.1,
                                              min_obstacle_height=-1.0).paper())
    pts = np.array([[0.52, y, 0.0] for y in np.linspace(-0.5, 0.5, 21)]
                   + [[-0.6, 0.0, 0.0]])
    trav = np.array([True] * 21 + [False])
    lc.update(np.zeros(3), pts, trav)
    assert lc.cleared.sum() > 0
    mark = lc.costmap.world_to_map(-0.6, 0.0)
    assert lc.costmap.data[mark[1], mark[0]] == LETHAL_OBSTACLE
    lc.reset(("action_aware_layer",))
    assert not lc.cleared.any()
    assert (lc.costmap.data[:, 30] == LETHAL_OBSTACLE).all()  # the wall is back
    assert lc.costmap.data[mark[1], mark[0]] == LETHAL_OBSTACLE  # the obstacle mark stays


def test_evidence_over_time_needs_two_votes_and_survives_one_miss():
    """The default evidence model: one frame's traversable evidence clears nothing, two do;
    one vote per cell and update; an untraversable vote weighs two traversable ones; a cell
    seen traversable often survives one contrary frame, not two; a reset forgets."""
    static = Costmap2D.filled(40, 40, 0.05, -1.0, -1.0, value=int(FREE_SPACE))
    static.data[:, 30] = LETHAL_OBSTACLE  # the mapped curtain at x = 0.525
    # one point has no neighbours to show a surface, so no depth walk: votes only
    cfg = CostmapConfig(robot_radius=0.05, inflation_radius=0.1, min_obstacle_height=-1.0,
                        traversable_depth_m=0.0)
    lc = LayeredCostmap(static, cfg)
    pt = np.array([[0.52, 0.0, 0.0]])
    cell = lc.costmap.world_to_map(0.52, 0.0)

    def cleared() -> bool:
        return bool(lc.cleared[cell[1], cell[0]])

    two = np.repeat(pt, 2, axis=0)  # two points in one cell and update are still one vote
    lc.update(np.zeros(3), two, np.array([True, True]))
    assert not cleared()
    assert lc.costmap.data[cell[1], cell[0]] == LETHAL_OBSTACLE
    lc.update(np.zeros(3), pt, np.array([False]))  # a frame says "obstacle": score 1 - 2 = -1
    lc.update(np.zeros(3), pt, np.array([True]))
    lc.update(np.zeros(3), pt, np.array([True]))
    assert not cleared()  # back at 1
    lc.update(np.zeros(3), pt, np.array([True]))
    assert cleared()
    assert lc.costmap.data[cell[1], cell[0]] < LETHAL_OBSTACLE  # free, inflated by its rows
    lc.update(np.zeros(3), pt, np.array([True]))
    lc.update(np.zeros(3), pt, np.array([True]))  # score at the clamp, 4
    lc.update(np.zeros(3), pt, np.array([False]))  # one miss: 2, still cleared
    assert cleared()
    lc.update(np.zeros(3), pt, np.array([False]))  # two: 0, re-marked
    assert not cleared()
    assert lc.costmap.data[cell[1], cell[0]] == LETHAL_OBSTACLE
    lc.reset(("action_aware_layer",))  # and a reset forgets the votes
    lc.update(np.zeros(3), pt, np.array([True]))
    assert not cleared()
    from travnav.errors import ConfigError

    with pytest.raises(ConfigError, match="evidence_clear"):
        CostmapConfig(evidence_clear=0.0, evidence_keep=0.0)
    with pytest.raises(ConfigError, match="evidence_untraversable_hit"):
        CostmapConfig(evidence_untraversable_hit=float("nan"))


def test_paper_evidence_is_one_frame_per_verdict():
    static = Costmap2D.filled(40, 40, 0.05, -1.0, -1.0, value=int(FREE_SPACE))
    static.data[:, 30] = LETHAL_OBSTACLE
    cfg = CostmapConfig(robot_radius=0.05, inflation_radius=0.1,
                        min_obstacle_height=-1.0).paper()
    lc = LayeredCostmap(static, cfg)
    pt = np.array([[0.52, 0.0, 0.0]])
    cell = lc.costmap.world_to_map(0.52, 0.0)
    for verdict in (True, False, True, True, False, True):
        lc.update(np.zeros(3), pt, np.array([verdict]))
        assert bool(lc.cleared[cell[1], cell[0]]) is verdict


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from(["t", "u", "tu", ""]), max_size=25),
       st.floats(0.5, 3.0), st.floats(0.5, 3.0), st.floats(0.5, 3.0))
def test_evidence_matches_a_plain_python_reference(votes, gain, loss, clear) -> None:
    """One cell's cleared state after a sequence of updates equals a direct transcription of
    the documented rule (clamp, untraversable wins in an update, hysteresis)."""
    lo, hi, keep = -4.0, max(4.0, clear), 0.0
    static = Costmap2D.filled(20, 20, 0.05, -0.5, -0.5, value=int(FREE_SPACE))
    cfg = CostmapConfig(robot_radius=0.05, inflation_radius=0.1, min_obstacle_height=-1.0,
                        evidence_traversable_hit=gain, evidence_untraversable_hit=loss,
                        evidence_clear=clear, evidence_keep=keep, evidence_min=lo,
                        evidence_max=hi)
    lc = LayeredCostmap(static, cfg)
    cell = lc.costmap.world_to_map(0.1, 0.0)
    score, state = 0.0, False
    for v in votes:
        if not v:
            lc.update(np.zeros(3), np.zeros((0, 3)), np.zeros(0, bool))
            assert bool(lc.cleared[cell[1], cell[0]]) is state
            continue
        flags = np.array([c == "t" for c in v])
        lc.update(np.zeros(3), np.tile([0.1, 0.0, 0.0], (len(v), 1)), flags)
        score = max(score - loss, lo) if "u" in v else min(score + gain, hi)
        state = score >= clear or (state and score > keep)
        assert bool(lc.cleared[cell[1], cell[0]]) is state


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from(["t", "d", "n", "tn", "dn", "td"]), max_size=25),
       st.floats(0.1, 2.0))
def test_undetected_hits_weigh_their_own_evidence(votes, weak) -> None:
    """An untraversable hit flagged undetected ("n": the environment, or a landmark the
    detector missed in this frame) subtracts ``evidence_undetected_hit``; one a detection
    condemned ("d") subtracts ``evidence_untraversable_hit``; within an update the stronger
    verdict against wins, and any verdict against beats a traversable hit ("t"). Checked
    against a plain transcription of that rule."""
    gain, loss, lo, hi, clear, keep = 1.0, 2.0, -4.0, 4.0, 2.0, 0.0
    static = Costmap2D.filled(20, 20, 0.05, -0.5, -0.5, value=int(FREE_SPACE))
    cfg = CostmapConfig(robot_radius=0.05, inflation_radius=0.1, min_obstacle_height=-1.0,
                        evidence_undetected_hit=weak)
    lc = LayeredCostmap(static, cfg)
    cell = lc.costmap.world_to_map(0.1, 0.0)
    score, state = 0.0, False
    for v in votes:
        flags = np.array([c == "t" for c in v])
        missed = np.array([c == "n" for c in v])
        lc.update(np.zeros(3), np.tile([0.1, 0.0, 0.0], (len(v), 1)), flags, undetected=missed)
        if "d" in v:
            score = max(score - loss, lo)
        elif "n" in v:
            score = max(score - weak, lo)
        else:
            score = min(score + gain, hi)
        state = score >= clear or (state and score > keep)
        assert bool(lc.cleared[cell[1], cell[0]]) is state
    with pytest.raises(ConfigError, match="evidence_undetected_hit"):
        CostmapConfig(evidence_undetected_hit=3.0)  # never above a condemnation (2.0)
    # without the flags every untraversable hit counts as condemned (the safe reading)
    lc = LayeredCostmap(static, cfg)
    for _ in range(4):
        lc.update(np.zeros(3), np.array([[0.1, 0.0, 0.0]]), np.array([True]))
    lc.update(np.zeros(3), np.array([[0.1, 0.0, 0.0]]), np.array([False]))
    lc.update(np.zeros(3), np.array([[0.1, 0.0, 0.0]]), np.array([False]))
    assert not lc.cleared[cell[1], cell[0]]


def test_a_box_reaching_over_a_solid_edge_in_one_frame_of_three_never_clears_it() -> None:
    """With the default evidence a solid edge that a jittered traversable box covers in one
    frame of three, and that is undetected environment in the other two, never clears; a
    curtain the detector misses in one frame of three clears and stays cleared."""
    static = Costmap2D.filled(20, 20, 0.05, -0.5, -0.5, value=int(FREE_SPACE))
    cfg = CostmapConfig(robot_radius=0.05, inflation_radius=0.1, min_obstacle_height=-1.0)
    assert cfg.evidence_traversable_hit == 2 * cfg.evidence_undetected_hit
    pt = np.array([[0.1, 0.0, 0.0]])
    for seen_traversable, clears in (((True, False, False), False),
                                     ((True, True, False), True)):
        lc = LayeredCostmap(static, cfg)
        cell = lc.costmap.world_to_map(0.1, 0.0)
        states = []
        for _ in range(10):
            for trav in seen_traversable:
                lc.update(np.zeros(3), pt, np.array([trav]), undetected=np.array([not trav]))
                states.append(bool(lc.cleared[cell[1], cell[0]]))
        assert any(states[3:]) is clears and all(states[3:]) is clears


def test_footprint_clearing_frees_where_the_robot_stands_but_keeps_contacts() -> None:
    """nav2's footprint_clearing_enabled: only cells wholly inside the disc are freed (a cell
    the rim crosses may hold a wall the robot passes close to); a large enough disc frees a
    robot standing in a curtain band; a bumped cell under it stays LETHAL; the baseline
    (action-aware off) frees only its obstacle marks, never the SLAM map."""
    from travnav.planning import plan

    cfg = CostmapConfig(robot_radius=0.2, inflation_radius=0.3)
    lc = LayeredCostmap(room(), cfg)
    inside = (60 * RES + RES / 2, 2.0)
    assert plan(lc.costmap, inside, GOAL).reason == "start_blocked"
    n = lc.clear_footprint(inside, 0.2)
    ys, xs = np.nonzero(lc.cleared)
    assert n == len(xs) > 0
    for dx in (0, 1):  # every corner of every freed cell lies inside the disc
        for dy in (0, 1):
            d = np.hypot((xs + dx) * RES - inside[0], (ys + dy) * RES - inside[1])
            assert (d <= 0.2 + 1e-9).all()
    assert plan(lc.costmap, inside, GOAL).reason == "start_blocked"  # the rim's cells stay
    lc.clear_footprint(inside, 0.2 + 2 * RES)
    assert plan(lc.costmap, inside, GOAL).found
    lc.add_contact(np.array([[60 * RES + RES / 2, 2.1]]))
    lc.clear_footprint(inside, 0.2 + 2 * RES)
    cell = lc.costmap.world_to_map(60 * RES + RES / 2, 2.1)
    assert lc.costmap.data[cell[1], cell[0]] == LETHAL_OBSTACLE
    base = LayeredCostmap(room(), cfg.model_copy(update={"action_aware": False}))
    base.clear_footprint(inside, 0.2 + 2 * RES)
    assert plan(base.costmap, inside, GOAL).reason == "start_blocked"
    with pytest.raises(InputError):
        lc.clear_footprint((float("nan"), 0.0), 0.2)


def test_optimistic_map_frees_only_what_no_sensor_marked() -> None:
    """Exploration's what-if map: a mapped curtain no scan has marked is free there (its
    inflation gone too), a marked one and a bumped cell stay LETHAL; the real map is
    untouched."""
    from travnav.planning import plan

    lc = LayeredCostmap(room(), CostmapConfig().paper())
    assert not plan(lc.costmap, START, GOAL).found
    opt = lc.optimistic()
    assert plan(opt, START, GOAL).found
    assert (opt.data[1:-1, 1:-1] == FREE_SPACE).all()  # room walls unmarked too: what-if
    assert not plan(lc.costmap, START, GOAL).found  # the real map unchanged
    lc.update(np.array([*START, 0.3]), fan(START, CURTAIN_HIT_X), np.zeros(181, bool))
    assert not plan(lc.optimistic(), START, GOAL).found  # seen as an obstacle: stays
    lc2 = LayeredCostmap(room(), CostmapConfig().paper())
    lc2.add_contact(np.array([[CURTAIN_HIT_X, y] for y in np.arange(0.05, 4.0, 0.05)]))
    assert not plan(lc2.optimistic(), START, GOAL).found  # bumped: stays


def test_static_map_agreement_clears_only_the_detections_main_mapped_blob() -> None:
    """A curtain's box also holds a trolley's face at the same depth: the SLAM map has them
    as two blobs; the detection's points clear the blob most of them fall in, not the
    other; off (as the paper's rule), both are cleared."""
    static = room(curtain_x=None)
    static.data[10:70, 60] = LETHAL_OBSTACLE  # the curtain, mapped
    static.data[20:24, 55:57] = LETHAL_OBSTACLE  # a trolley before it, a blob of its own
    pts = np.array([[60 * RES + 0.01, y * RES + 0.01, 0.3] for y in range(25, 65)]
                   + [[55 * RES + 0.01, y * RES + 0.01, 0.3] for y in range(20, 24)])
    groups = np.zeros(len(pts), dtype=np.int32)  # one detection
    for agree, trolley_cleared in ((True, False), (False, True)):
        cfg = CostmapConfig(**CostmapConfig.PAPER_EVIDENCE, static_map_agreement=agree)
        lc = LayeredCostmap(static, cfg)
        lc.update(np.array([1.0, 2.0, 0.3]), pts, np.ones(len(pts), bool), groups=groups)
        # (a run's two end hits have no surface on one side to show the depth: no vote)
        assert lc.cleared[26:64, 60].all() and not lc.cleared[[25, 64], 60].any()
        assert bool(lc.cleared[20:24, 55].any()) is trolley_cleared
    with pytest.raises(InputError):
        lc.update(np.zeros(3), pts, np.ones(len(pts), bool), groups=np.zeros(3, np.int32))


def test_depth_walk_respects_evidence_mapped_fronts_and_bumps_across_resets() -> None:
    """Review findings, kept as regressions: (1) a depth cell that earlier frames saw solid
    is not lifted by the walk; (2) a traversable hit in a mapped-free cell (an unmapped
    curtain before a thin wall) lends no depth into the wall; (3) a reset (a new
    instruction) keeps the depth distrusted where the bumper hit."""
    cfg = CostmapConfig(traversable_depth_m=0.3, static_map_agreement=False)
    fan_pts = fan(START, 60 * RES + 0.001)
    # (1) cell 61 behind the surface was seen solid three times (from the far side)
    lc = LayeredCostmap(_thick_static(2, wall=False), cfg)
    far = np.array([[61 * RES + 0.01, y * RES + 0.01, 0.3] for y in range(35, 46)])
    for _ in range(3):
        lc.update(np.array([4.5, 2.0, 0.3]), far, np.zeros(len(far), bool))
    for _ in range(3):
        lc.update(np.array([*START, 0.3]), fan_pts, np.ones(181, bool))
    assert lc.cleared[35:46, 60].all() and not lc.cleared[35:46, 61].any()
    assert lc.cleared[5:10, 61].all()  # elsewhere the depth opens as before
    # (2) the hit lands one cell before a 3-cell wall the map has (free cell 59)
    static = room(curtain_x=None)
    static.data[:, 60:63] = LETHAL_OBSTACLE
    lc = LayeredCostmap(static, cfg)
    before = fan(START, 59 * RES + 0.01)
    for _ in range(3):
        lc.update(np.array([*START, 0.3]), before, np.ones(181, bool))
    assert not lc.cleared[:, 60:63].any()
    # (3) a bump distrusts depth; a reset of the action-aware layer keeps that
    lc = LayeredCostmap(_thick_static(2, wall=False),
                        CostmapConfig(**CostmapConfig.PAPER_EVIDENCE, traversable_depth_m=0.3))
    lc.update(np.array([*START, 0.3]), fan_pts, np.ones(181, bool))
    lc.add_contact(np.array([[61 * RES + 0.01, 40 * RES + 0.01]]))
    lc.reset(("action_aware_layer",))
    lc.update(np.array([*START, 0.3]), fan_pts, np.ones(181, bool))
    assert lc.cleared[35:46, 60].all() and not lc.cleared[35:46, 61].any()


def test_depth_walk_stops_at_the_objects_own_depth_not_the_wall_behind_a_drape() -> None:
    """A drape 2 cells thick hangs before a wall 3 cells thick that has a doorway behind the
    drape's middle (rows 30..50). Where the doorway is, the walk shows the drape's depth (one
    hidden cell, then free); where the wall is, the same walk runs on through the wall into
    the next room. The wall is not the drape: the deeper walks carry nothing."""
    static = room(curtain_x=None)
    static.data[10:70, 60:62] = LETHAL_OBSTACLE  # the drape, mapped
    static.data[1:30, 62:65] = LETHAL_OBSTACLE  # the wall it hangs before
    static.data[50:79, 62:65] = LETHAL_OBSTACLE
    cfg = CostmapConfig(traversable_depth_m=0.3)  # 6 cells: enough for drape and wall
    lc = LayeredCostmap(static, cfg)
    pts = fan(START, 60 * RES + 0.001)
    rows = np.floor(pts[:, 1] / RES).astype(int)
    trav = (rows >= 10) & (rows < 70)
    for _ in range(2):
        lc.update(np.array([*START, 0.3]), pts, trav)
    assert lc.cleared[32:48, 60:62].all()  # the drape before the doorway, whole
    assert not lc.cleared[:, 62:65].any()  # never the wall behind it
    assert connected(lc.costmap, START, GOAL)


def test_a_traversable_hit_before_another_mapped_blob_is_no_evidence() -> None:
    """A trolley stands before a curtain and the curtain's box reaches down over it: at the
    LiDAR's height most of the box's points are the trolley's. The beam continued past the
    trolley meets the curtain's mapped cells, so the trolley may stand before what the camera
    sees: its points clear nothing (the static map keeps it), the curtain's do."""
    static = room(curtain_x=None)
    static.data[10:70, 60] = LETHAL_OBSTACLE  # the curtain
    static.data[30:50, 50:52] = LETHAL_OBSTACLE  # a trolley 0.4 m before it
    trolley = np.array([[50 * RES + 0.001, (y + 0.5) * RES, 0.3] for y in range(30, 50)])
    curtain = np.array([[60 * RES + 0.001, (y + 0.5) * RES, 0.3]
                        for y in (*range(20, 24), *range(56, 60))])
    origin = np.array([1.0, 2.0, 0.3])
    pts = np.r_[curtain[:4], trolley, curtain[4:]]  # scan order
    groups = np.zeros(len(pts), dtype=np.int32)  # one detection
    for agree, trolley_cleared in ((True, False), (False, True)):
        cfg = CostmapConfig(**CostmapConfig.PAPER_EVIDENCE, static_map_agreement=agree)
        lc = LayeredCostmap(static, cfg)
        lc.update(origin, pts, np.ones(len(pts), bool), groups=groups)
        assert bool(lc.cleared[30:50, 50].any()) is trolley_cleared
    # a curtain with free space behind it: its points clear as before
    lc = LayeredCostmap(static, CostmapConfig(**CostmapConfig.PAPER_EVIDENCE))
    lc.update(origin, curtain, np.ones(len(curtain), bool), groups=np.zeros(8, np.int32))
    assert lc.cleared[21:23, 60].all() and lc.cleared[57:59, 60].all()  # (ends: no vote)


def test_an_unmapped_curtain_before_a_wall_end_clears_none_of_the_wall() -> None:
    """A curtain hung after mapping (not in the SLAM map) covers a doorway and overlaps the
    end of the wall beside it: most of its points fall in mapped free space, so the few on
    the wall's cells are the wall's, whatever their walk through the thin wall shows."""
    static = room(curtain_x=None)
    static.data[1:30, 60:63] = LETHAL_OBSTACLE  # a wall 3 cells thick, ending at row 30
    pts = np.array([[60 * RES + 0.001, (y + 0.5) * RES, 0.3] for y in range(20, 61)])
    groups = np.zeros(len(pts), dtype=np.int32)
    lc = LayeredCostmap(static, CostmapConfig(traversable_depth_m=0.3))
    for _ in range(2):
        lc.update(np.array([1.0, 2.0, 0.3]), pts, np.ones(len(pts), bool), groups=groups)
    assert not lc.cleared[1:30, 60:63].any()
    assert lc.costmap.data[45, 60] < LETHAL_OBSTACLE  # the curtain itself is no obstacle


def test_footprint_padding_pads_the_inscribed_radius_not_the_footprint_clearing() -> None:
    """nav2's footprint_padding: the robot's centre keeps radius + padding from a lethal cell
    centre; the disc the robot stands on (footprint clearing) stays its true size."""
    static = Costmap2D(np.zeros((41, 41), np.uint8), RES)
    static.data[20, 20] = LETHAL_OBSTACLE
    plain = LayeredCostmap(static, CostmapConfig(robot_radius=0.2, inflation_radius=0.5))
    padded = LayeredCostmap(static, CostmapConfig(robot_radius=0.2, footprint_padding=0.05,
                                                  inflation_radius=0.5))
    for lc in (plain, padded):
        lc.update(np.array([0.1, 0.1, 0.3]), np.zeros((0, 3)), np.zeros(0, bool))
    assert plain.costmap.data[20, 25] < INSCRIBED_INFLATED_OBSTACLE  # 0.25 m away
    assert padded.costmap.data[20, 25] == INSCRIBED_INFLATED_OBSTACLE
    assert padded.costmap.data[20, 26] < INSCRIBED_INFLATED_OBSTACLE  # 0.30 m
    with pytest.raises(ConfigError):
        CostmapConfig(footprint_padding=-0.01)


def test_group_ids_are_checked_and_any_valid_ids_give_the_same_result() -> None:
    """Detection indices >= -1 (-1: none); the layer compacts them, so ids 0 and 10**12 are
    the same detection to it, and an id below -1 is refused before the kernel sees it."""
    static = room(curtain_x=None)
    static.data[10:70, 60] = LETHAL_OBSTACLE
    pts = np.array([[60 * RES + 0.001, (y + 0.5) * RES, 0.3] for y in range(20, 60)])
    out = []
    for gid in (0, 10**12):
        lc = LayeredCostmap(static, CostmapConfig(**CostmapConfig.PAPER_EVIDENCE))
        lc.update(np.array([1.0, 2.0, 0.3]), pts, np.ones(len(pts), bool),
                  groups=np.full(len(pts), gid, dtype=np.int64))
        out.append(lc.cleared.copy())
    np.testing.assert_array_equal(out[0], out[1])
    assert out[0][21:59, 60].all()
    with pytest.raises(InputError, match="groups"):
        lc.update(np.array([1.0, 2.0, 0.3]), pts, np.ones(len(pts), bool),
                  groups=np.full(len(pts), -2, dtype=np.int64))


def _curtain_before_wall_end() -> Costmap2D:
    """A curtain 2 cells thick (columns 60-61, rows 10..70) hung in a doorway (rows 30..50)
    of a wall 3 cells thick behind it (columns 62-64), which runs on past the curtain's end
    (rows 1..10): a SLAM map joins curtain and wall into one blob."""
    static = room(curtain_x=None)
    static.data[10:70, 60:62] = LETHAL_OBSTACLE
    static.data[1:30, 62:65] = LETHAL_OBSTACLE
    static.data[50:79, 62:65] = LETHAL_OBSTACLE
    return static


def test_a_view_of_only_a_curtains_end_before_a_wall_clears_none_of_the_wall() -> None:
    """Seen whole, the curtain shows its depth (one hidden cell, then the doorway's free
    space); a later frame that sees only its end, where it hangs before the wall, shows
    curtain and wall as one object 4 cells deep. The layer remembers the landmark's depth
    in that blob, and a deeper walk passes only cells with support beside them: the wall
    cells have unexplained wall beside them (the wall runs on), so they stay lethal."""
    lc = LayeredCostmap(_curtain_before_wall_end(), CostmapConfig(traversable_depth_m=0.3))
    pts = fan(START, 60 * RES + 0.001, n=721)
    rows = np.floor(pts[:, 1] / RES).astype(int)
    whole = (rows >= 10) & (rows < 70)
    for _ in range(2):
        lc.update(np.array([*START, 0.3]), pts, whole, landmarks=np.where(whole, 0, -1))
    assert lc.cleared[32:48, 60:62].all()
    assert not lc.cleared[:, 62:65].any()
    end = pts[(rows >= 10) & (rows < 12)]
    assert len(end) >= 4
    for _ in range(3):
        lc.update(np.array([*START, 0.3]), end, np.ones(len(end), bool),
                  landmarks=np.zeros(len(end), dtype=np.int64))
    assert not lc.cleared[:, 62:65].any()
    assert lc.cleared[32:48, 60:62].all()
    # a new instruction forgets the depth with the evidence
    lc.action_aware_layer.reset()
    assert not lc.action_aware_layer._depth_seen


@pytest.mark.parametrize("bad", [np.zeros(3, dtype=np.int64), np.full(5, -2),
                                 np.zeros(5, dtype=float)])
def test_landmark_ids_are_checked(bad: np.ndarray) -> None:
    lc = LayeredCostmap(room(), CostmapConfig())
    pts = np.array([[60 * RES + 0.001, (y + 0.5) * RES, 0.3] for y in range(20, 25)])
    with pytest.raises(InputError, match="landmarks"):
        lc.update(np.array([1.0, 2.0, 0.3]), pts, np.ones(len(pts), bool), landmarks=bad)


def _noisy(pts: np.ndarray, origin: tuple[float, float], seed: int, std: float = 0.002
           ) -> np.ndarray:
    """Points moved along their beams by Gaussian range noise (the simulator's LiDAR's)."""
    d = pts[:, :2] - np.asarray(origin)
    r = np.hypot(d[:, 0], d[:, 1])
    k = 1.0 + np.random.default_rng(seed).normal(0.0, std, len(r)) / r
    return np.column_stack([origin[0] + d[:, 0] * k, origin[1] + d[:, 1] * k, pts[:, 2]])


@pytest.mark.parametrize("seed", range(4))
def test_a_tilted_thick_panel_seen_by_dense_noisy_beams_clears_through_its_depth(seed) -> None:
    """A panel 5 cells thick at a tilt (its map rows step a cell every 10 rows), its front
    seen by 1441 beams a few millimetres apart with 2 mm range noise: the surface's tangent
    from the next beams alone turns with the noise, and a walk along the face from a step's
    corner reaches free space in 0-1 cells, which set the detection's shortest walk and
    rejected every true 4-cell walk (episode 9 of ``travnav eval --seed 0``). Tangents from
    hits a cell apart keep the walks across the panel."""
    static = room(curtain_x=None)
    for r in range(1, 79):
        c = 60 + (r - 1) // 10
        static.data[r, c:c + 5] = LETHAL_OBSTACLE
    ang = np.linspace(-0.9, 0.9, 1441)
    dx, dy = np.cos(ang), np.sin(ang)
    t = (3.0 - 0.005 - START[0] + START[1] / 10) / (dx - dy / 10)  # x - y/10 = 2.995
    pts = np.stack([START[0] + t * dx, START[1] + t * dy, np.full(t.shape, 0.3)], axis=1)
    pts = _noisy(pts[(pts[:, 1] > 0.1) & (pts[:, 1] < 3.85)], START, seed)
    lc = LayeredCostmap(static, CostmapConfig(traversable_depth_m=0.3))
    for _ in range(2):
        lc.update(np.array([*START, 0.3]), pts, np.ones(len(pts), bool),
                  landmarks=np.zeros(len(pts), dtype=np.int64))
    panel = static.data[10:70, 60:70] == LETHAL_OBSTACLE
    assert lc.cleared[10:70, 60:70][panel].mean() > 0.95
    assert connected(lc.costmap, START, GOAL)


@pytest.mark.parametrize("seed", range(4))
def test_dense_noisy_beams_on_a_drape_before_a_wall_clear_none_of_the_wall(seed) -> None:
    """The drape-before-a-wall case above, seen by dense beams with range noise: wider
    tangents must not let a walk through the drape run on into the wall."""
    static = room(curtain_x=None)
    static.data[10:70, 60:62] = LETHAL_OBSTACLE
    static.data[1:30, 62:65] = LETHAL_OBSTACLE
    static.data[50:79, 62:65] = LETHAL_OBSTACLE
    lc = LayeredCostmap(static, CostmapConfig(traversable_depth_m=0.3))
    pts = _noisy(fan(START, 60 * RES + 0.001, n=1441), START, seed)
    rows = np.floor(pts[:, 1] / RES).astype(int)
    trav = (rows >= 10) & (rows < 70)
    for _ in range(3):
        lc.update(np.array([*START, 0.3]), pts, trav, landmarks=np.where(trav, 0, -1))
    assert lc.cleared[32:48, 60:62].all()
    assert not lc.cleared[:, 62:65].any()


@pytest.mark.parametrize("wall_cells", [3, 2])
def test_a_wide_view_of_a_curtains_part_before_a_wall_clears_none_of_the_wall(wall_cells
                                                                              ) -> None:
    """As above, but the later frame sees 8 rows of the curtain where it hangs before the
    wall: the walks into the wall lie side by side, and one walk beside another is no
    support for cells deeper than the landmark has shown itself (episode 182 of ``travnav
    eval --seed 0`` cleared 8 wall cells so). With a wall 2 cells thick the walk is 3 cells,
    one past the remembered depth plus its slack: the first cell that needs the stricter
    support."""
    static = room(curtain_x=None)
    static.data[10:70, 60:62] = LETHAL_OBSTACLE
    static.data[1:30, 62:62 + wall_cells] = LETHAL_OBSTACLE
    static.data[50:79, 62:62 + wall_cells] = LETHAL_OBSTACLE
    lc = LayeredCostmap(static, CostmapConfig(traversable_depth_m=0.3))
    pts = fan(START, 60 * RES + 0.001, n=721)
    rows = np.floor(pts[:, 1] / RES).astype(int)
    whole = (rows >= 10) & (rows < 70)
    for _ in range(2):
        lc.update(np.array([*START, 0.3]), pts, whole, landmarks=np.where(whole, 0, -1))
    part = pts[(rows >= 12) & (rows < 20)]
    for _ in range(3):
        lc.update(np.array([*START, 0.3]), part, np.ones(len(part), bool),
                  landmarks=np.zeros(len(part), dtype=np.int64))
    assert not lc.cleared[:, 62:65].any()
    assert lc.cleared[32:48, 60:62].all()


def _panel_protruding_before_a_wall_end(protruding_rows: int) -> LayeredCostmap:
    """A panel 5 cells thick (columns 60-64, rows 20..60) whose front cell protrudes for
    ``protruding_rows`` rows past its end, where a wall 3 cells thick (columns 61-63, rows
    1..19) ends against it; seen by a fan on its front for three updates."""
    first = 20 - protruding_rows
    static = room(curtain_x=None)
    static.data[20:61, 60:65] = LETHAL_OBSTACLE
    static.data[first:20, 60] = LETHAL_OBSTACLE
    static.data[1:20, 61:64] = LETHAL_OBSTACLE
    lc = LayeredCostmap(static, CostmapConfig(traversable_depth_m=0.3))
    pts = fan(START, 60 * RES + 0.001, n=721)
    rows = np.floor(pts[:, 1] / RES).astype(int)
    pts, rows = pts[rows >= first], rows[rows >= first]
    for _ in range(3):
        lc.update(np.array([*START, 0.3]), pts, rows < 61, landmarks=np.where(rows < 61, 0, -1))
    return lc


def test_a_wall_end_behind_a_panels_first_cell_is_not_cleared_as_its_depth() -> None:
    """A panel 5 cells thick whose front protrudes one cell past its end, where a wall 3
    cells thick ends against it (a tilted grass panel's rasterised corner, episode 105 of
    ``travnav eval --seed 0``): the walk from that front cell runs through the wall's end at
    a depth within the panel's own, so the depth rule alone passes it; the wall's cells have
    unexplained wall beside them, and stay lethal while the panel opens whole."""
    lc = _panel_protruding_before_a_wall_end(1)
    assert not lc.cleared[1:20, 61:64].any()
    assert lc.cleared[20:61, 60:65].all()
    assert connected(lc.costmap, START, GOAL)


@pytest.mark.xfail(strict=True, reason="known limit (docs/eval.md): a walk of a rejected "
                   "row still supports its neighbour's, so a wall end behind 2 or more "
                   "protruding rows of a panel clears all but the outer row")
def test_a_wall_end_behind_three_protruding_rows_of_a_panel_is_not_cleared() -> None:
    """The case above with the panel's front protruding for 3 rows (a tilted panel's
    rasterised corner can): only the outer row has unexplained wall beside it."""
    lc = _panel_protruding_before_a_wall_end(3)
    assert not lc.cleared[1:20, 61:64].any()


def _box_hits(origin: tuple[float, float], angles: np.ndarray,
              boxes: list[tuple[float, float, float, float]]) -> np.ndarray:
    """Each beam's nearest hit on the axis-aligned boxes (x0, x1, y0, y1), in scan order."""
    out = []
    for th in angles:
        dx, dy = math.cos(th), math.sin(th)
        best = math.inf
        for x0, x1, y0, y1 in boxes:
            for t in ([(xe - origin[0]) / dx for xe in (x0, x1)] if dx else []) + (
                    [(ye - origin[1]) / dy for ye in (y0, y1)] if dy else []):
                x, y = origin[0] + t * dx, origin[1] + t * dy
                if t > 0 and x0 - 1e-9 <= x <= x1 + 1e-9 and y0 - 1e-9 <= y <= y1 + 1e-9:
                    best = min(best, t)
        if math.isfinite(best):
            out.append((origin[0] + best * dx, origin[1] + best * dy, 0.3))
    return np.array(out)


def test_a_folded_thick_panel_clears_whole_in_either_scan_direction() -> None:
    """Two halves of a panel 5 cells thick, the second set back a cell (a fold, or two
    panels side by side): hits on either side of the range step are a cell apart, so a
    tangent taken across the step turns along the face and its walks miss the panel (the
    first version of the wide tangent left 3 rows of it lethal). The tangent stops at a
    range step; and the result does not depend on the scan's direction."""
    static = room(curtain_x=None)
    static.data[20:41, 60:65] = LETHAL_OBSTACLE
    static.data[41:61, 61:66] = LETHAL_OBSTACLE
    e = 0.006  # hits a hair inside the mapped cells
    pts = _box_hits(START, np.linspace(-0.6, 0.6, 181),
                    [(60 * RES + e, 65 * RES - e, 20 * RES + e, 41 * RES - e),
                     (61 * RES + e, 66 * RES - e, 41 * RES + e, 61 * RES - e)])
    grids = []
    for p in (pts, pts[::-1].copy()):
        lc = LayeredCostmap(static, CostmapConfig(traversable_depth_m=0.3))
        for _ in range(3):
            lc.update(np.array([*START, 0.3]), p, np.ones(len(p), bool),
                      landmarks=np.zeros(len(p), dtype=np.int64))
        grids.append(lc.cleared.copy())
    rows = np.zeros_like(static.data, dtype=bool)
    rows[25:56] = True  # the rows the fan covers
    panel = (static.data == LETHAL_OBSTACLE) & rows
    panel[:, :58] = panel[:, 70:] = False
    assert grids[0][panel].all()
    assert (grids[0] == grids[1]).all()
