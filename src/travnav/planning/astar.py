"""`plan`: 8-connected A* on a nav2 costmap with nav2 Smac 2D's cost model.

Entering a cell of cost c costs ``step * (1 + m * c / 252)`` (step = resolution, or sqrt(2)
times it diagonally). Cells with c >= 253 are blocked; 255 (unknown) is blocked unless
``allow_unknown``, then charged as ``unknown_cost``. A diagonal move is forbidden when both
cells beside it are blocked (one blocked side is allowed, as in nav2 Smac). The octile
heuristic times the resolution is admissible and consistent (every move costs at least its
step length since c >= 0), so with epsilon = 1 the path is optimal.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable
from typing import Any, cast

import numpy as np

from travnav.costmap.cost_values import (
    INSCRIBED_INFLATED_OBSTACLE,
    MAX_NON_OBSTACLE,
    NO_INFORMATION,
)
from travnav.costmap.grid import Costmap2D
from travnav.errors import InputError
from travnav.planning import _kernels, workspace
from travnav.planning.types import NoPath, NoPathReason, Path, PlannerConfig

SQRT2 = math.sqrt(2.0)


def cell_weights(config: PlannerConfig) -> np.ndarray:
    """w(c) = 1 + m * c / 252 for each cost value 0..255, -1 where the cell is blocked."""
    c = np.arange(256, dtype=np.float64)
    w = 1.0 + config.cost_multiplier * c / float(MAX_NON_OBSTACLE)
    w[int(INSCRIBED_INFLATED_OBSTACLE):] = -1.0
    if config.allow_unknown:
        w[int(NO_INFORMATION)] = (1.0 + config.cost_multiplier * config.unknown_cost
                                  / float(MAX_NON_OBSTACLE))
    return w


def edge_model(config: PlannerConfig, resolution: float
               ) -> tuple[np.ndarray, np.ndarray, float, float, bool, float]:
    """Tables for the kernels: (cost_s, cost_d, a, b, check_corners, diagonal step in cells).

    A move into cell c from cell c0 costs ``a * cost[c0] + b * cost[c]`` with ``cost`` the
    straight (``cost_s``) or diagonal (``cost_d``) table; negative entries are blocked.
    """
    w = cell_weights(config)
    if config.cost_model == "nav2":
        diag, a, b, corners = SQRT2, 0.0, 1.0, True
    elif config.cost_model == "pyastar2d":
        diag, a, b, corners = 1.0, 0.0, 1.0, False
    else:  # "skimage": MCP_Geometric, step * mean of the two cells' weights
        diag, a, b, corners = SQRT2, 0.5, 0.5, False
    blocked = w < 0
    cost_s = np.where(blocked, -1.0, w * resolution)
    cost_d = np.where(blocked, -1.0, w * resolution * diag)
    return cost_s, cost_d, a, b, corners, diag


def _xy(value: object, name: str) -> tuple[float, float]:
    try:
        # not iterable, or not two numbers: TypeError/ValueError, reported below
        x, y = (float(v) for v in cast("Iterable[Any]", value))
    except (TypeError, ValueError):
        raise InputError(f"plan: {name} must be a pair of numbers (x, y) in metres, "
                         f"got {value!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InputError(f"plan: {name} must be finite, got ({x}, {y})")
    return x, y


def _goal_within_tolerance(costmap: Costmap2D, passable: np.ndarray, gx: float, gy: float,
                           tolerance: float) -> tuple[int, int] | None:
    """Nearest passable cell whose centre is within ``tolerance`` m of (gx, gy).

    Distance is Euclidean between the goal point and cell centres; ties go to the smaller
    my, then the smaller mx, so the choice is deterministic.
    """
    res = costmap.resolution
    fx = (gx - costmap.origin_x) / res  # goal in cell units
    fy = (gy - costmap.origin_y) / res
    r = tolerance / res
    x0 = max(int(math.floor(fx - r)) - 1, 0)
    x1 = min(int(math.ceil(fx + r)) + 1, costmap.size_x - 1)
    y0 = max(int(math.floor(fy - r)) - 1, 0)
    y1 = min(int(math.ceil(fy + r)) + 1, costmap.size_y - 1)
    if x0 > x1 or y0 > y1:
        return None
    ys, xs = np.mgrid[y0: y1 + 1, x0: x1 + 1]
    d2 = ((xs + 0.5 - fx) ** 2 + (ys + 0.5 - fy) ** 2) * (res * res)
    ok = passable[costmap.data[y0: y1 + 1, x0: x1 + 1]] & (d2 <= tolerance * tolerance)
    if not ok.any():
        return None
    d2o, yo, xo = d2[ok], ys[ok], xs[ok]
    best = np.lexsort((xo, yo, d2o))[0]
    return int(xo[best]), int(yo[best])


def plan(costmap: Costmap2D, start_xy: tuple[float, float], goal_xy: tuple[float, float],
         config: PlannerConfig | None = None) -> Path | NoPath:
    """Plan from ``start_xy`` to ``goal_xy`` (world metres) on ``costmap``.

    Returns a :class:`Path` (cell centres from the start cell to the goal cell) or a
    :class:`NoPath` saying why: start/goal outside the map, start/goal blocked (the goal only
    when no passable cell lies within ``goal_tolerance``), or "disconnected".
    """
    t0 = time.perf_counter()
    cfg = config if config is not None else PlannerConfig()
    if not isinstance(costmap, Costmap2D):
        raise InputError(f"plan: costmap must be a Costmap2D, got {type(costmap).__name__}")
    sx, sy = _xy(start_xy, "start_xy")
    gx, gy = _xy(goal_xy, "goal_xy")

    def nopath(reason: NoPathReason, expansions: int = 0) -> NoPath:
        return NoPath(reason, expansions, (time.perf_counter() - t0) * 1e3)

    start = costmap.world_to_map(sx, sy)
    if start is None:
        return nopath("start_outside_map")
    goal = costmap.world_to_map(gx, gy)
    if goal is None:
        return nopath("goal_outside_map")

    res = costmap.resolution
    cost_s, cost_d, a, b, corners, diag = edge_model(cfg, res)
    passable = cost_s >= 0.0
    grid2d = costmap.data
    if not passable[grid2d[start[1], start[0]]]:
        return nopath("start_blocked")
    if not passable[grid2d[goal[1], goal[0]]]:
        near = None
        if cfg.goal_tolerance > 0:
            near = _goal_within_tolerance(costmap, passable, gx, gy, cfg.goal_tolerance)
        if near is None:
            return nopath("goal_blocked")
        goal = near

    H, W = grid2d.shape
    s_idx = start[1] * W + start[0]
    g_idx = goal[1] * W + goal[0]
    h_scale = cfg.epsilon * res  # minimum cell weight is 1
    ws = workspace.acquire((H, W))
    try:
        gen = ws.next_gen()
        found, expansions, ws.heap = _kernels.astar(
            grid2d.reshape(-1), W, H, cost_s, cost_d, a, b, corners, s_idx, g_idx,
            h_scale, h_scale * (diag - 1.0), ws.state, ws.g, ws.heap, gen)
        if not found:
            return nopath("disconnected", int(expansions))
        cells = _kernels.reconstruct(ws.state, W, s_idx, g_idx)
        cost = float(ws.g[g_idx])
    finally:
        workspace.release(ws)

    smoothed = False
    if cfg.smooth and cells.shape[0] > 2:
        cells, cost = _kernels.smooth(grid2d, cells, cost_s, cost_d, a, b)
        smoothed = True
        steps = np.diff(cells, axis=0).astype(np.float64)
        length = float(np.hypot(steps[:, 0], steps[:, 1]).sum() * res)
    else:
        steps = np.abs(np.diff(cells, axis=0))
        n_diag = int(np.count_nonzero(steps.sum(axis=1) == 2))
        length = ((cells.shape[0] - 1 - n_diag) + SQRT2 * n_diag) * res
    waypoints = np.column_stack((costmap.origin_x + (cells[:, 0] + 0.5) * res,
                                 costmap.origin_y + (cells[:, 1] + 0.5) * res))
    return Path(waypoints=waypoints, cells=cells, cost=float(cost), length_m=float(length),
                expansions=int(expansions), time_ms=(time.perf_counter() - t0) * 1e3,
                cost_bound=float(cfg.epsilon), smoothed=smoothed,
                goal_cell=(int(goal[0]), int(goal[1])))
