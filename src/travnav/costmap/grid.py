"""Costmap2D: a uint8 grid of nav2 costs with world<->map conversions.

Layout matches nav2's ``Costmap2D``: cell (mx, my) covers
``[origin_x + mx*res, origin_x + (mx+1)*res)`` in x, and likewise in y; the array is indexed
``data[my, mx]`` (row = y, so row 0 is the *bottom* of the map, unlike an image, whose row 0
is the top). The origin has yaw 0, as nav2 requires of costmaps.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from travnav.costmap.cost_values import COST_DTYPE, NO_INFORMATION
from travnav.errors import InputError

GRID_MIN_RESOLUTION = 1e-4
"""Smallest cell size (metres) a costmap takes: below it every radius becomes a kernel of
millions of cells (map files are held to map_server's 0.001 m by their reader)."""
GRID_MAX_RESOLUTION = 1e3
"""Largest cell size (metres)."""


@dataclass
class Costmap2D:
    """A grid of costs. ``data`` has shape (size_y, size_x) and dtype uint8."""

    data: np.ndarray
    resolution: float
    origin_x: float = 0.0
    origin_y: float = 0.0
    frame_id: str = field(default="map")

    def __post_init__(self) -> None:
        if not (np.isfinite(self.resolution) and GRID_MIN_RESOLUTION <= self.resolution
                <= GRID_MAX_RESOLUTION):
            raise InputError(f"Costmap2D: resolution must be a finite number in "
                             f"[{GRID_MIN_RESOLUTION:g}, {GRID_MAX_RESOLUTION:g}] m, got "
                             f"{self.resolution!r}")
        if not (np.isfinite(self.origin_x) and np.isfinite(self.origin_y)):
            raise InputError("Costmap2D: origin must be finite, "
                             f"got ({self.origin_x}, {self.origin_y})")
        data = np.asarray(self.data)
        if data.ndim != 2 or data.shape[0] == 0 or data.shape[1] == 0:
            raise InputError("Costmap2D: data must be a non-empty 2D array, "
                             f"got shape {data.shape}")
        if data.dtype != COST_DTYPE:
            raise InputError(f"Costmap2D: data must be uint8 nav2 costs, got dtype {data.dtype}")
        self.data = np.ascontiguousarray(data)
        self.resolution = float(self.resolution)
        self.origin_x = float(self.origin_x)
        self.origin_y = float(self.origin_y)

    @classmethod
    def filled(cls, size_x: int, size_y: int, resolution: float, origin_x: float = 0.0,
               origin_y: float = 0.0, value: int = int(NO_INFORMATION)) -> Costmap2D:
        """A map of ``size_x`` x ``size_y`` cells, every cell set to ``value``."""
        if size_x <= 0 or size_y <= 0:
            raise InputError(f"Costmap2D: size must be positive, got {size_x}x{size_y}")
        data = np.full((size_y, size_x), value, dtype=COST_DTYPE)
        return cls(data, resolution, origin_x, origin_y)

    @property
    def size_x(self) -> int:
        return int(self.data.shape[1])

    @property
    def size_y(self) -> int:
        return int(self.data.shape[0])

    @property
    def size_in_meters(self) -> tuple[float, float]:
        return self.size_x * self.resolution, self.size_y * self.resolution

    def copy(self) -> Costmap2D:
        return Costmap2D(self.data.copy(), self.resolution, self.origin_x, self.origin_y,
                         self.frame_id)

    def world_to_map(self, wx: float, wy: float) -> tuple[int, int] | None:
        """Cell (mx, my) holding world point (wx, wy), or None when it lies outside the map
        (a non-finite or astronomically far point included)."""
        fx = np.floor((wx - self.origin_x) / self.resolution)
        fy = np.floor((wy - self.origin_y) / self.resolution)
        if not (np.isfinite(fx) and np.isfinite(fy)):
            return None
        mx, my = int(fx), int(fy)
        if 0 <= mx < self.size_x and 0 <= my < self.size_y:
            return mx, my
        return None

    def map_to_world(self, mx: float, my: float) -> tuple[float, float]:
        """World coordinates of the centre of cell (mx, my)."""
        return (self.origin_x + (mx + 0.5) * self.resolution,
                self.origin_y + (my + 0.5) * self.resolution)

    def world_to_map_array(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Vectorised world->map for an (N, 2) array: (mx, my, inside) with int64 indices."""
        return world_to_cells(xy, self.origin_x, self.origin_y, self.resolution, self.size_x,
                              self.size_y)

    def cost_at(self, wx: float, wy: float) -> int:
        """Cost at a world point; NO_INFORMATION outside the map (when in doubt, unknown)."""
        cell = self.world_to_map(wx, wy)
        if cell is None:
            return int(NO_INFORMATION)
        return int(self.data[cell[1], cell[0]])


def world_to_cells(xy: np.ndarray, origin_x: float, origin_y: float, resolution: float,
                   size_x: int, size_y: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World (N, 2) points -> (mx, my, inside) int64 cell indices of a grid with this
    geometry; for layers that keep a grid's geometry but not a Costmap2D."""
    xy = np.asarray(xy, dtype=np.float64)
    mx = np.floor((xy[:, 0] - origin_x) / resolution).astype(np.int64)
    my = np.floor((xy[:, 1] - origin_y) / resolution).astype(np.int64)
    inside = (mx >= 0) & (mx < size_x) & (my >= 0) & (my < size_y)
    return mx, my, inside
