"""Static layer: the map_server / SLAM map, written into the master grid by overwrite.

Like nav2's StaticLayer with ``use_maximum: false`` it overwrites the master in the update
window; it reports the whole map as changed once, on the first update after a new map.
"""

from __future__ import annotations

import numpy as np

from travnav.costmap.grid import Costmap2D
from travnav.costmap.layers.base import Bounds, Layer, Observation


class StaticLayer(Layer):
    name = "static_layer"

    def __init__(self, static_map: Costmap2D) -> None:
        self.map = static_map
        self._new_map = True

    def update_bounds(self, observation: Observation | None, bounds: Bounds) -> Bounds:
        if self._new_map:
            self._new_map = False
            return bounds.union(Bounds(0, 0, self.map.size_x, self.map.size_y))
        return bounds

    def update_costs(self, master: np.ndarray, bounds: Bounds) -> None:
        master[bounds.slices] = self.map.data[bounds.slices]

    def reset(self) -> None:
        self._new_map = True
