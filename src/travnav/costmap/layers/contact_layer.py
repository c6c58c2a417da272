"""Contact layer: what the robot's bumper touched stays LETHAL, whatever the cameras said.

A soft object's clearing rests on a detector's word; a bumper is the ground truth a robot
has. The layer runs after the action-aware layer and combines by maximum, so a cell the
action-aware layer overwrote FREE is LETHAL again once the robot has run into it (nav2 feeds
bumpers into its obstacle layer, where the action-aware overwrite would hide them). Marks
are physical facts: a new instruction does not reset them (``Navigator.instruct`` resets the
action-aware layer only).
"""

from __future__ import annotations

import numpy as np

from travnav.costmap.cost_values import LETHAL_OBSTACLE
from travnav.costmap.grid import world_to_cells
from travnav.costmap.layers.base import Bounds, Layer, Observation
from travnav.errors import InputError


class ContactLayer(Layer):
    """Cells marked by contact events (``mark``), written LETHAL into the master."""

    name = "contact_layer"

    def __init__(self, size_x: int, size_y: int, resolution: float, origin_x: float,
                 origin_y: float) -> None:
        self.marked = np.zeros((size_y, size_x), dtype=np.bool_)
        self.resolution = resolution
        self.origin_x = origin_x
        self.origin_y = origin_y
        self._pending = Bounds.empty()

    def mark(self, points_xy: np.ndarray) -> int:
        """Mark the cells holding ``points_xy`` (N, 2) in the map frame (metres); points off
        the map are ignored. Returns the number of cells newly marked."""
        pts = np.asarray(points_xy, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 2 or not np.isfinite(pts).all():
            raise InputError(f"contact layer: points must be finite (N, 2) map-frame x, y, got "
                             f"shape {pts.shape}")
        size_y, size_x = self.marked.shape
        mx, my, on = world_to_cells(pts, self.origin_x, self.origin_y, self.resolution,
                                    size_x, size_y)
        mx, my = mx[on], my[on]
        if mx.size == 0:
            return 0
        new = int(np.count_nonzero(~self.marked[my, mx]))
        self.marked[my, mx] = True
        self._pending = self._pending.union(Bounds(int(mx.min()), int(my.min()),
                                                   int(mx.max()) + 1, int(my.max()) + 1))
        return new

    def update_bounds(self, observation: Observation | None, bounds: Bounds) -> Bounds:
        grown = bounds.union(self._pending)
        self._pending = Bounds.empty()
        return grown

    def update_costs(self, master: np.ndarray, bounds: Bounds) -> None:
        if self.enabled:
            master[bounds.slices][self.marked[bounds.slices]] = LETHAL_OBSTACLE

    def reset(self) -> None:
        self.marked[:] = False
