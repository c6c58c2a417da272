"""Action-aware layer, the paper's contribution: traversable points set their cells FREE.

nav2 combines layers by maximum, and a 0 can never lower a 254, so this layer *overwrites*:
it runs after the static and obstacle layers and before inflation, and sets every cell it
holds cleared to FREE_SPACE in the master grid, even a cell the static (SLAM) map marks
occupied, like the curtain Cartographer saw as a wall.

Memory: a cleared cell stays cleared across updates (a curtain out of view stays passable)
until untraversable evidence (a marking point) lands in it again. Within one update, clearing
happens first and marking after, so lethal evidence in the same cell wins.

Evidence over time: with ``min_traversable_updates = k`` a cell is cleared only once k updates
have put traversable evidence in it since the last untraversable evidence there (one vote per
update). A single frame's mistake (a missed detection of the chair before the curtain, a
jittered box reaching over a wall) then clears nothing; k = 1 is the paper's rule.

``traversable_depth_m`` (default 0, the paper's rule: only the hit cell) also clears the cells
just behind a traversable hit, along the beam, while the static map marks them LETHAL: a
mapped curtain is often a few cells thick and the LiDAR only sees its front face. It stops at
the first cell the static map does not mark lethal, and marks in the same update still win.
Use it with care: a 2D scan cannot tell a thick curtain from a curtain hung against a wall,
so anything the SLAM map marks lethal within that depth behind a traversable hit is cleared
too (keep it below the gap between soft objects and the solid ones behind them).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from travnav.costmap.cost_values import FREE_SPACE, LETHAL_OBSTACLE
from travnav.costmap.layers.base import Bounds, Layer, Observation
from travnav.costmap.layers.obstacle_layer import _touch, point_cell
from travnav.errors import InputError


@njit(cache=True)
def _apply_evidence(cleared: np.ndarray, static: np.ndarray, origin: np.ndarray,
                    points: np.ndarray, clear: np.ndarray, mark: np.ndarray, map_ox: float,
                    map_oy: float, res: float, min_range: float, max_range: float,
                    depth: float, bb: np.ndarray, votes: np.ndarray, seen: np.ndarray,
                    update: int, min_votes: int) -> tuple[int, int]:
    size_y, size_x = cleared.shape
    max_sq = max_range * max_range
    min_sq = min_range * min_range
    n_cleared = 0
    n_uncleared = 0
    for i in range(points.shape[0]):
        if not clear[i]:
            continue
        mx, my, ok = point_cell(points, i, origin, min_sq, max_sq, map_ox, map_oy, res, size_x,
                                size_y)
        if not ok:
            continue
        if seen[my, mx] != update:  # one vote per cell and update
            seen[my, mx] = update
            if votes[my, mx] < 32767:
                votes[my, mx] += 1
        if votes[my, mx] < min_votes:
            continue
        cleared[my, mx] = True
        _touch(bb, mx, my)
        n_cleared += 1
        if depth > 0.0:
            px = points[i, 0]
            py = points[i, 1]
            dx = px - origin[0]
            dy = py - origin[1]
            norm = math.sqrt(dx * dx + dy * dy)
            if norm == 0.0:
                continue
            dx /= norm
            dy /= norm
            steps = int(math.ceil(depth / (0.5 * res)))
            for s in range(1, steps + 1):
                t = min(s * 0.5 * res, depth)
                cx = int(math.floor((px + dx * t - map_ox) / res))
                cy = int(math.floor((py + dy * t - map_oy) / res))
                if not (0 <= cx < size_x and 0 <= cy < size_y):
                    break
                if static[cy, cx] != LETHAL_OBSTACLE:
                    break
                cleared[cy, cx] = True
                _touch(bb, cx, cy)
    for i in range(points.shape[0]):
        if not mark[i]:
            continue
        mx, my, ok = point_cell(points, i, origin, min_sq, max_sq, map_ox, map_oy, res, size_x,
                                size_y)
        if not ok:
            continue
        votes[my, mx] = 0  # untraversable evidence starts the count again
        if cleared[my, mx]:
            cleared[my, mx] = False
            _touch(bb, mx, my)
            n_uncleared += 1
    return n_cleared, n_uncleared


class ActionAwareLayer(Layer):
    """Holds the cells traversable evidence cleared, and overwrites them FREE in the master."""

    name = "action_aware_layer"

    def __init__(self, static: np.ndarray, resolution: float, origin_x: float, origin_y: float,
                 *, obstacle_min_range: float = 0.0, obstacle_max_range: float = 2.5,
                 traversable_depth_m: float = 0.0, min_traversable_updates: int = 1) -> None:
        if isinstance(min_traversable_updates, bool) or not isinstance(
                min_traversable_updates, int) or min_traversable_updates < 1:
            raise InputError(f"action-aware layer: min_traversable_updates must be an integer "
                             f">= 1, got {min_traversable_updates!r}")
        self.static = static
        self.cleared = np.zeros(static.shape, dtype=np.bool_)
        self.min_traversable_updates = min_traversable_updates
        self._votes = np.zeros(static.shape, dtype=np.int16)
        self._seen = np.zeros(static.shape, dtype=np.int64)
        self._update = 0
        self.resolution = resolution
        self.origin_x = origin_x
        self.origin_y = origin_y
        self.obstacle_min_range = obstacle_min_range
        self.obstacle_max_range = obstacle_max_range
        self.traversable_depth_m = traversable_depth_m
        self.last_cleared = 0
        self.last_uncleared = 0

    def update_bounds(self, observation: Observation | None, bounds: Bounds) -> Bounds:
        if observation is None or not self.enabled:
            return bounds
        bb = np.array([2**62, 2**62, -(2**62), -(2**62)], dtype=np.int64)
        clear = observation.hit & observation.traversable
        mark = observation.hit & ~observation.traversable
        self._update += 1
        self.last_cleared, self.last_uncleared = _apply_evidence(
            self.cleared, self.static, observation.origin, observation.points, clear, mark,
            self.origin_x, self.origin_y, self.resolution, self.obstacle_min_range,
            self.obstacle_max_range, self.traversable_depth_m, bb, self._votes, self._seen,
            self._update, self.min_traversable_updates)
        return bounds.union(Bounds(int(bb[0]), int(bb[1]), int(bb[2]), int(bb[3])))

    def update_costs(self, master: np.ndarray, bounds: Bounds) -> None:
        if self.enabled:
            window = master[bounds.slices]
            window[self.cleared[bounds.slices]] = FREE_SPACE

    def reset(self) -> None:
        self.cleared[:] = False
        self._votes[:] = 0
