"""Planner configuration and results (`PlannerConfig`, `Path`, `NoPath`)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from pydantic import field_validator

from travnav.errors import config_dataclass

CostModel = Literal["nav2", "pyastar2d", "skimage"]
NoPathReason = Literal[
    "start_blocked", "goal_blocked", "goal_outside_map", "start_outside_map", "disconnected"
]
COST_MODELS: tuple[str, ...] = ("nav2", "pyastar2d", "skimage")


@config_dataclass
class PlannerConfig:
    """Settings of :func:`travnav.planning.plan`.

    - ``cost_multiplier`` m: entering a cell of cost c costs ``step * (1 + m * c / 252)``
      (nav2 Smac 2D's model; ``step`` = 1 or sqrt(2) cells times the resolution).
    - ``allow_unknown``: plan through NO_INFORMATION (255) cells, charged as ``unknown_cost``.
    - ``goal_tolerance`` (m): when the goal cell is blocked, aim at the nearest passable cell
      whose centre lies within this distance of the goal point instead.
    - ``epsilon`` >= 1: weighted A* (f = g + epsilon*h); the cost is <= epsilon * optimal.
    - ``smooth``: line-of-sight post-smoothing (never through a blocked cell, never costlier).
    - ``cost_model``: "nav2" (default, above). "pyastar2d" and "skimage" reproduce the graphs of
      those libraries so benchmarks compare like with like: "pyastar2d" charges
      ``resolution * w(entered)`` for straight and diagonal moves alike, "skimage" (MCP_Geometric)
      charges ``step * (w(from) + w(to)) / 2``, where ``w(c) = 1 + m * c / 252``; neither
      library forbids corner cutting, so these two models allow it.
    """

    cost_multiplier: float = 2.0
    allow_unknown: bool = False
    unknown_cost: int = 252
    goal_tolerance: float = 0.0
    epsilon: float = 1.0
    smooth: bool = False
    cost_model: CostModel = "nav2"

    @field_validator("cost_multiplier")
    @classmethod
    def _multiplier(cls, m: float) -> float:
        if not (math.isfinite(m) and m >= 0):
            raise ValueError("must be a finite number >= 0")
        return m

    @field_validator("unknown_cost")
    @classmethod
    def _unknown_cost(cls, u: int) -> int:
        if not 0 <= u <= 252:
            raise ValueError("must be an integer cost in 0..252 (253+ would be blocked)")
        return u

    @field_validator("goal_tolerance")
    @classmethod
    def _tolerance(cls, t: float) -> float:
        if not (math.isfinite(t) and t >= 0):
            raise ValueError("must be a finite distance in metres >= 0")
        return t

    @field_validator("epsilon")
    @classmethod
    def _epsilon(cls, e: float) -> float:
        if not (math.isfinite(e) and e >= 1):
            raise ValueError("must be a finite number >= 1 (1 = optimal A*)")
        return e


@dataclass(frozen=True)
class Path:
    """A plan. ``cells`` (K,2) int (mx, my) and ``waypoints`` (K,2) world cell centres, first =
    start cell, last = goal cell. Unsmoothed, consecutive cells are 8-neighbours; smoothed, they
    are the corners of a polyline whose segments touch only passable cells.

    ``cost`` is the path's cost under the planner's model (for a smoothed path, of the
    8-connected Bresenham cells along each segment); ``length_m`` its Euclidean length;
    ``cost_bound`` the factor ``epsilon`` with cost <= cost_bound * optimal cost.
    """

    waypoints: np.ndarray
    cells: np.ndarray
    cost: float
    length_m: float
    expansions: int
    time_ms: float
    cost_bound: float = 1.0
    smoothed: bool = False
    goal_cell: tuple[int, int] = field(default=(0, 0))

    @property
    def found(self) -> Literal[True]:  # a Literal, so `if result.found:` narrows Path | NoPath
        return True


@dataclass(frozen=True)
class NoPath:
    """No plan, and why (``reason``: one of :data:`NoPathReason`)."""

    reason: NoPathReason
    expansions: int = 0
    time_ms: float = 0.0

    @property
    def found(self) -> Literal[False]:
        return False
