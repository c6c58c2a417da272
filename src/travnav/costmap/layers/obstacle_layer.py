"""Obstacle layer: untraversable points mark LETHAL, every beam clears the cells it crossed.

Semantics follow nav2's ObstacleLayer (``raytraceFreespace`` + ``raytraceLine`` +
``bresenham2D``): clearing first, marking after, so a mark beats a clear in the same update;
beam end points off the map are pulled back onto its edge; clearing is limited to
``[raytrace_min_range, raytrace_max_range]`` (in cells, ``ceil(range / resolution)``) and
marking to ``[obstacle_min_range, obstacle_max_range]`` (3D distance from the sensor origin).
The layer keeps its own grid, unknown (255) until a beam or a mark touches a cell, and is
combined into the master with nav2's default ``Max`` rule (an unknown layer cell never
overrides; a known one always overrides an unknown master cell).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from travnav.costmap.cost_values import COST_DTYPE, FREE_SPACE, LETHAL_OBSTACLE, NO_INFORMATION
from travnav.costmap.layers.base import Bounds, Layer, Observation

_FREE = np.uint8(FREE_SPACE)
_LETHAL = np.uint8(LETHAL_OBSTACLE)


@njit(cache=True, inline="always")
def _touch(bb: np.ndarray, x: int, y: int) -> None:
    if x < bb[0]:
        bb[0] = x
    if y < bb[1]:
        bb[1] = y
    if x + 1 > bb[2]:
        bb[2] = x + 1
    if y + 1 > bb[3]:
        bb[3] = y + 1


@njit(cache=True, inline="always")
def point_cell(points: np.ndarray, i: int, origin: np.ndarray, min_sq: float, max_sq: float,
               map_ox: float, map_oy: float, res: float, size_x: int,
               size_y: int) -> tuple[int, int, bool]:
    """Cell (mx, my) of point i, and whether it is on the map with its squared 3D distance
    from the sensor origin in [min_sq, max_sq] (nav2's obstacle range test)."""
    px = points[i, 0]
    py = points[i, 1]
    d2 = (px - origin[0]) ** 2 + (py - origin[1]) ** 2 + (points[i, 2] - origin[2]) ** 2
    mx = int(math.floor((px - map_ox) / res))
    my = int(math.floor((py - map_oy) / res))
    ok = min_sq <= d2 <= max_sq and 0 <= mx < size_x and 0 <= my < size_y
    return mx, my, ok


@njit(cache=True)
def raytrace_line(grid: np.ndarray, value: np.uint8, x0: int, y0: int, x1: int, y1: int,
                  max_length: int, min_length: int, bb: np.ndarray) -> None:
    """Set the cells of nav2's ``raytraceLine(x0, y0, x1, y1, max_length, min_length)``."""
    dx_full = x1 - x0
    dy_full = y1 - y0
    dist = math.sqrt(dx_full * dx_full + dy_full * dy_full)
    if dist < min_length:
        return
    if dist > 0.0:
        sx0 = int(x0 + dx_full / dist * min_length)
        sy0 = int(y0 + dy_full / dist * min_length)
    else:
        sx0 = x0
        sy0 = y0
    dx = x1 - sx0
    dy = y1 - sy0
    abs_dx = abs(dx)
    abs_dy = abs(dy)
    step_x = 1 if dx > 0 else (-1 if dx < 0 else 0)
    step_y = 1 if dy > 0 else (-1 if dy < 0 else 0)
    scale = 1.0 if dist == 0.0 else min(1.0, max_length / dist)
    x = sx0
    y = sy0
    if abs_dx >= abs_dy:
        error = abs_dx // 2
        end = min(int(scale * abs_dx), abs_dx)
        for _ in range(end):
            grid[y, x] = value
            _touch(bb, x, y)
            x += step_x
            error += abs_dy
            if error >= abs_dx:
                y += step_y
                error -= abs_dx
    else:
        error = abs_dy // 2
        end = min(int(scale * abs_dy), abs_dy)
        for _ in range(end):
            grid[y, x] = value
            _touch(bb, x, y)
            y += step_y
            error += abs_dx
            if error >= abs_dy:
                x += step_x
                error -= abs_dy
    grid[y, x] = value
    _touch(bb, x, y)


@njit(cache=True)
def _clear_and_mark(grid: np.ndarray, seen: np.ndarray, generation: int, origin: np.ndarray,
                    points: np.ndarray, mark: np.ndarray, map_ox: float, map_oy: float,
                    res: float, raytrace_min: float, raytrace_max: float,
                    obstacle_min: float, obstacle_max: float, bb: np.ndarray) -> int:
    """Clear along every beam, then mark the ``mark`` points. Returns the points marked.

    nav2's raytrace depends only on the origin cell and the (clipped) end cell, so beams
    ending in a cell already traced this update are skipped (``seen[cell] == generation``):
    exactly the same cells, far less work on dense 3D clouds whose rings share cells.
    """
    size_y, size_x = grid.shape
    ox = origin[0]
    oy = origin[1]
    end_x = map_ox + size_x * res
    end_y = map_oy + size_y * res
    x0 = int(math.floor((ox - map_ox) / res))
    y0 = int(math.floor((oy - map_oy) / res))
    origin_inside = 0 <= x0 < size_x and 0 <= y0 < size_y
    cell_rt_max = int(max(0.0, math.ceil(raytrace_max / res)))
    cell_rt_min = int(max(0.0, math.ceil(raytrace_min / res)))
    n = points.shape[0]
    if origin_inside:
        for i in range(n):
            wx = points[i, 0]
            wy = points[i, 1]
            a = wx - ox
            b = wy - oy
            if wx < map_ox:
                t = (map_ox - ox) / a
                wx = map_ox
                wy = oy + b * t
            if wy < map_oy:
                t = (map_oy - oy) / b
                wx = ox + a * t
                wy = map_oy
            if wx > end_x:
                t = (end_x - ox) / a
                wx = end_x - 0.001
                wy = oy + b * t
            if wy > end_y:
                t = (end_y - oy) / b
                wx = ox + a * t
                wy = end_y - 0.001
            x1 = int(math.floor((wx - map_ox) / res))
            y1 = int(math.floor((wy - map_oy) / res))
            if not (0 <= x1 < size_x and 0 <= y1 < size_y):
                continue
            if seen[y1, x1] == generation:
                continue
            seen[y1, x1] = generation
            raytrace_line(grid, _FREE, x0, y0, x1, y1, cell_rt_max, cell_rt_min, bb)
    marked = 0
    max_sq = obstacle_max * obstacle_max
    min_sq = obstacle_min * obstacle_min
    for i in range(n):
        if not mark[i]:
            continue
        mx, my, ok = point_cell(points, i, origin, min_sq, max_sq, map_ox, map_oy, res, size_x,
                                size_y)
        if ok:
            grid[my, mx] = _LETHAL
            _touch(bb, mx, my)
            marked += 1
    return marked


def combine_max(master: np.ndarray, layer: np.ndarray, bounds: Bounds) -> None:
    """nav2 ``updateWithMax``: unknown layer cells are skipped; known ones win over unknown."""
    m = master[bounds.slices]
    w = layer[bounds.slices]
    known = w != NO_INFORMATION
    take = known & ((m == NO_INFORMATION) | (m < w))
    m[take] = w[take]


class ObstacleLayer(Layer):
    """Marks untraversable points LETHAL and raytraces free space along every beam."""

    name = "obstacle_layer"

    def __init__(self, size_x: int, size_y: int, resolution: float, origin_x: float,
                 origin_y: float, *, obstacle_min_range: float = 0.0,
                 obstacle_max_range: float = 2.5, raytrace_min_range: float = 0.0,
                 raytrace_max_range: float = 3.0) -> None:
        self.grid = np.full((size_y, size_x), NO_INFORMATION, dtype=COST_DTYPE)
        self._seen = np.zeros((size_y, size_x), dtype=np.uint8)
        self._generation = 0
        self.resolution = resolution
        self.origin_x = origin_x
        self.origin_y = origin_y
        self.obstacle_min_range = obstacle_min_range
        self.obstacle_max_range = obstacle_max_range
        self.raytrace_min_range = raytrace_min_range
        self.raytrace_max_range = raytrace_max_range
        self.last_marked = 0

    def update_bounds(self, observation: Observation | None, bounds: Bounds) -> Bounds:
        if observation is None or not self.enabled:
            return bounds
        bb = np.array([2**62, 2**62, -(2**62), -(2**62)], dtype=np.int64)
        mark = observation.hit & ~observation.traversable
        self._generation += 1
        if self._generation > 255:  # uint8 generations: start over
            self._seen[:] = 0
            self._generation = 1
        self.last_marked = _clear_and_mark(
            self.grid, self._seen, self._generation, observation.origin, observation.points,
            mark, self.origin_x,
            self.origin_y, self.resolution, self.raytrace_min_range, self.raytrace_max_range,
            self.obstacle_min_range, self.obstacle_max_range, bb)
        return bounds.union(Bounds(int(bb[0]), int(bb[1]), int(bb[2]), int(bb[3])))

    def update_costs(self, master: np.ndarray, bounds: Bounds) -> None:
        if self.enabled:
            combine_max(master, self.grid, bounds)

    def reset(self) -> None:
        self.grid[:] = NO_INFORMATION
