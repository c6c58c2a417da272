"""Inflation layer: nav2's exponential cost decay around LETHAL cells.

For a cell at distance d (cells, between cell centres) from the nearest LETHAL cell:
d = 0 -> 254; d*res <= inscribed_radius -> 253; otherwise, for d*res <= inflation_radius,
``uint8(252 * exp(-cost_scaling_factor * (d*res - inscribed_radius)))``
(nav2 ``InflationLayer::computeCost``). Only LETHAL cells are sources, so cells the
action-aware layer cleared are not. Costs are combined with the master by maximum, and an
unknown cell takes a cost only when it is >= 253 (or > 0 with ``inflate_unknown``), as in nav2.

Implementation: nav2 grows a wavefront from the sources; we stamp a precomputed kernel of
costs around each *boundary* source (a LETHAL cell with a non-lethal 4-neighbour). The nearest
lethal cell of any non-lethal cell is always a boundary cell, so this gives the exact
nearest-source cost (never lower than nav2's wavefront, which can pick a farther source), at a
cost proportional to the obstacle outline, not its area. Hand-written in numba because no
library stamps a cost kernel with nav2's unknown-cell rule.
"""

from __future__ import annotations

import logging
import math

import numpy as np
from numba import njit

from travnav.costmap.cost_values import (
    COST_DTYPE,
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
    MAX_NON_OBSTACLE,
    NO_INFORMATION,
)
from travnav.costmap.grid import Costmap2D
from travnav.costmap.layers.base import Bounds, Layer, Observation
from travnav.errors import InputError

_EPS = 1e-9
logger = logging.getLogger(__name__)


def compute_cost(distance_cells: float, resolution: float, inscribed_radius: float,
                 cost_scaling_factor: float) -> int:
    """nav2 ``computeCost`` for a distance in cells (no inflation-radius cut-off)."""
    if distance_cells == 0:
        return int(LETHAL_OBSTACLE)
    dist_m = distance_cells * resolution
    if dist_m <= inscribed_radius + _EPS:
        return int(INSCRIBED_INFLATED_OBSTACLE)
    factor = math.exp(-1.0 * cost_scaling_factor * (dist_m - inscribed_radius))
    return int(float(MAX_NON_OBSTACLE) * factor)


def inflation_kernel(resolution: float, inscribed_radius: float, inflation_radius: float,
                     cost_scaling_factor: float) -> np.ndarray:
    """(2R+1, 2R+1) uint8 costs around a source at the centre; 0 beyond inflation_radius.

    An inflation radius below the inscribed radius would leave cells the robot cannot occupy
    uninflated (nav2 only logs an error then); the kernel always reaches the inscribed radius.
    """
    reach = max(inflation_radius, inscribed_radius)
    radius_cells = int(math.floor(reach / resolution + _EPS))
    size = 2 * radius_cells + 1
    kernel = np.zeros((size, size), dtype=COST_DTYPE)
    for j in range(size):
        for i in range(size):
            d = math.hypot(i - radius_cells, j - radius_cells)
            if d * resolution <= reach + _EPS:
                kernel[j, i] = compute_cost(d, resolution, inscribed_radius, cost_scaling_factor)
    return kernel


@njit(cache=True)
def _stamp(master: np.ndarray, kernel: np.ndarray, bx0: int, by0: int, bx1: int, by1: int,
           wx0: int, wy0: int, wx1: int, wy1: int, inflate_unknown: bool) -> int:
    size_y, size_x = master.shape
    r = (kernel.shape[0] - 1) // 2
    lethal = LETHAL_OBSTACLE
    unknown = NO_INFORMATION
    inscribed = INSCRIBED_INFLATED_OBSTACLE
    sources = 0
    for y in range(wy0, wy1):
        for x in range(wx0, wx1):
            if master[y, x] != lethal:
                continue
            interior = (x > 0 and x < size_x - 1 and y > 0 and y < size_y - 1
                        and master[y, x - 1] == lethal and master[y, x + 1] == lethal
                        and master[y - 1, x] == lethal and master[y + 1, x] == lethal)
            if interior:
                continue
            sources += 1
            ya = max(by0, y - r)
            yb = min(by1, y + r + 1)
            xa = max(bx0, x - r)
            xb = min(bx1, x + r + 1)
            for yy in range(ya, yb):
                krow = yy - y + r
                for xx in range(xa, xb):
                    c = kernel[krow, xx - x + r]
                    if c == 0:
                        continue
                    old = master[yy, xx]
                    if old == unknown:
                        if c >= inscribed or inflate_unknown:
                            master[yy, xx] = c
                    elif c > old:
                        master[yy, xx] = c
    return sources


class InflationLayer(Layer):
    name = "inflation_layer"

    def __init__(self, resolution: float, inscribed_radius: float, inflation_radius: float = 0.55,
                 cost_scaling_factor: float = 10.0, inflate_unknown: bool = False) -> None:
        for field, value in (("inscribed_radius", inscribed_radius),
                             ("inflation_radius", inflation_radius),
                             ("cost_scaling_factor", cost_scaling_factor)):
            if not (math.isfinite(value) and value >= 0):
                raise InputError(f"inflation layer: {field} must be finite and >= 0, got {value!r}")
        if inflation_radius < inscribed_radius:
            logger.warning("inflation_radius %.3f m is smaller than the inscribed radius %.3f m;"
                           " inflating to the inscribed radius so the robot keeps clear",
                           inflation_radius, inscribed_radius)
        self.resolution = resolution
        self.inscribed_radius = inscribed_radius
        self.inflation_radius = inflation_radius
        self.cost_scaling_factor = cost_scaling_factor
        self.inflate_unknown = inflate_unknown
        self.kernel = inflation_kernel(resolution, inscribed_radius, inflation_radius,
                                       cost_scaling_factor)
        self.radius_cells = (self.kernel.shape[0] - 1) // 2
        self.last_sources = 0

    def update_bounds(self, observation: Observation | None, bounds: Bounds) -> Bounds:
        # A change anywhere in the window can change costs up to one radius around it.
        return bounds.expanded(self.radius_cells) if self.enabled else bounds

    def update_costs(self, master: np.ndarray, bounds: Bounds) -> None:
        if not self.enabled or bounds.is_empty:
            return
        size_y, size_x = master.shape
        window = bounds.expanded(self.radius_cells).clipped(size_x, size_y)
        self.last_sources = _stamp(master, self.kernel, bounds.x0, bounds.y0, bounds.x1,
                                   bounds.y1, window.x0, window.y0, window.x1, window.y1,
                                   self.inflate_unknown)


def bounded_radii(size_x: int, size_y: int, resolution: float, robot_radius: float,
                  inflation_radius: float) -> tuple[float, float]:
    """The radii checked against a map of ``size_x`` x ``size_y`` cells before any kernel is
    allocated, and clipped at its diagonal: no cell lies farther than that from a lethal one,
    so a radius beyond it inflates exactly as the diagonal does (every cell within the robot's
    radius is inscribed either way), and 1e9 m would otherwise ask for an exabyte kernel."""
    diagonal = math.hypot(size_x, size_y) * resolution
    for name, value in (("robot_radius", robot_radius), ("inflation_radius", inflation_radius)):
        if isinstance(value, bool) or not isinstance(value, int | float) or not (
                math.isfinite(value) and value >= 0):
            raise InputError(f"inflation: {name} must be a finite number >= 0 (metres), "
                             f"got {value!r}")
    return float(min(robot_radius, diagonal)), float(min(inflation_radius, diagonal))


def inflate(costmap: Costmap2D, robot_radius: float, inflation_radius: float = 0.55,
            cost_scaling_factor: float = 10.0, inflate_unknown: bool = False) -> Costmap2D:
    """A new costmap: ``costmap`` with nav2 inflation around its LETHAL cells.

    The inscribed radius of a circular footprint is its ``robot_radius``; both radii are
    checked and clipped to the map first (:func:`bounded_radii`).
    """
    robot_radius, inflation_radius = bounded_radii(costmap.size_x, costmap.size_y,
                                                   costmap.resolution, robot_radius,
                                                   inflation_radius)
    layer = InflationLayer(costmap.resolution, robot_radius, inflation_radius,
                           cost_scaling_factor, inflate_unknown)
    out = costmap.copy()
    layer.update_costs(out.data, Bounds(0, 0, out.size_x, out.size_y))
    return out


__all__ = ["InflationLayer", "compute_cost", "inflate", "inflation_kernel"]
