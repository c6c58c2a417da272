"""The Layer interface, after nav2_costmap_2d's ``Layer``: a two-phase update.

1. ``update_bounds(observation, bounds)``: the layer takes in new evidence and grows the
   window of cells it needs to rewrite (in nav2: ``updateBounds``).
2. ``update_costs(master, bounds)``: the layer writes its costs into the master grid, only
   inside that window (nav2: ``updateCosts``).

Bounds are half-open cell windows ``[x0, x1) x [y0, y1)``, so an update costs what it touches.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Bounds:
    """A half-open window of cells, x0 <= mx < x1 and y0 <= my < y1 (empty when x0 >= x1)."""

    x0: int
    y0: int
    x1: int
    y1: int

    @classmethod
    def empty(cls) -> Bounds:
        return cls(2**62, 2**62, -(2**62), -(2**62))

    @property
    def is_empty(self) -> bool:
        return self.x0 >= self.x1 or self.y0 >= self.y1

    def union(self, other: Bounds) -> Bounds:
        if other.is_empty:
            return self
        if self.is_empty:
            return other
        return Bounds(min(self.x0, other.x0), min(self.y0, other.y0),
                      max(self.x1, other.x1), max(self.y1, other.y1))

    def expanded(self, cells: int) -> Bounds:
        if self.is_empty:
            return self
        return Bounds(self.x0 - cells, self.y0 - cells, self.x1 + cells, self.y1 + cells)

    def clipped(self, size_x: int, size_y: int) -> Bounds:
        if self.is_empty:
            return self
        b = Bounds(max(self.x0, 0), max(self.y0, 0), min(self.x1, size_x), min(self.y1, size_y))
        return b if not b.is_empty else Bounds.empty()

    @property
    def slices(self) -> tuple[slice, slice]:
        """Index a (size_y, size_x) grid: ``grid[b.slices]``."""
        return slice(self.y0, self.y1), slice(self.x0, self.x1)

    @property
    def area(self) -> int:
        return 0 if self.is_empty else (self.x1 - self.x0) * (self.y1 - self.y0)


@dataclass(frozen=True)
class Observation:
    """One sensor frame in the map frame, already segmented.

    ``points`` (N, 3) are finite world points; ``traversable`` (N,) says which ones the
    segmentation cleared; ``hit`` (N,) is False for beams that returned nothing (a point at
    max range, used for clearing only). ``uncertain`` (N,) or None: untraversable points no
    detection condemned (segmentation's abstentions): layers that mark obstacles mark them,
    the action-aware layer takes no evidence from them. ``groups`` (N,) int or None: for
    each traversable point, the detection that cleared it (-1 none), so a layer can judge a
    detection's points together. ``undetected`` (N,) or None: untraversable points in the
    image that no detection region holds: weaker evidence against traversability (a
    detector misses a landmark in some frames, and its box may end short). ``landmarks``
    (N,) int or None: for each traversable point, the landmark (prompt) of the detection
    that cleared it (-1 none), so a layer can judge all detections of one landmark together
    (a strip door detected strip by strip is one object of one depth).
    """

    origin: np.ndarray
    points: np.ndarray
    traversable: np.ndarray
    hit: np.ndarray
    uncertain: np.ndarray | None = None
    groups: np.ndarray | None = None
    undetected: np.ndarray | None = None
    landmarks: np.ndarray | None = None


class Layer(ABC):
    """One layer of a LayeredCostmap."""

    name: str = "layer"
    enabled: bool = True

    @abstractmethod
    def update_bounds(self, observation: Observation | None, bounds: Bounds) -> Bounds:
        """Take in ``observation`` and return ``bounds`` grown by the cells this layer changed."""

    @abstractmethod
    def update_costs(self, master: np.ndarray, bounds: Bounds) -> None:
        """Write this layer's costs into ``master`` inside ``bounds``."""

    def reset(self) -> None:  # noqa: B027 - optional hook, most layers keep no state
        """Forget accumulated evidence."""
