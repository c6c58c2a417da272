"""Planar footprints of the world's walls and objects: signed distances for collision checks,
clearance metrics and rasterising the static map. Hand-written because it is a few lines of
vectorised numpy (an exact box/circle distance), lighter than pulling in a geometry library."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from travnav.sim.scenario import Scenario, WorldObject


@dataclass(frozen=True)
class Footprint:
    """An oriented rectangle (half extents hx, hy) or a circle (radius) in the world plane.

    ``index`` is the scenario object's index, or -1 for a wall; ``solid`` says whether it
    physically blocks the robot.
    """

    cx: float
    cy: float
    yaw: float
    hx: float
    hy: float
    radius: float | None
    index: int
    solid: bool
    name: str

    def signed_distance(self, xy: np.ndarray) -> np.ndarray:
        """Distance from each (N, 2) point to the footprint's boundary; negative inside."""
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        dx = xy[:, 0] - self.cx
        dy = xy[:, 1] - self.cy
        if self.radius is not None:
            return np.hypot(dx, dy) - self.radius
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        lx = np.abs(c * dx + s * dy) - self.hx
        ly = np.abs(-s * dx + c * dy) - self.hy
        outside = np.hypot(np.maximum(lx, 0.0), np.maximum(ly, 0.0))
        inside = np.minimum(np.maximum(lx, ly), 0.0)
        return outside + inside


def object_footprint(obj: WorldObject, index: int) -> Footprint:
    if obj.shape == "cylinder":
        return Footprint(obj.pose.x, obj.pose.y, 0.0, obj.length / 2, obj.length / 2,
                         obj.length / 2, index, obj.solid, obj.name)
    return Footprint(obj.pose.x, obj.pose.y, obj.pose.yaw, obj.length / 2, obj.width / 2, None,
                     index, obj.solid, obj.name)


def wall_footprints(sc: Scenario) -> list[Footprint]:
    """The four perimeter walls (outside the room rectangle) and the interior walls."""
    sx, sy = sc.world.size
    t = sc.world.wall_thickness
    out = [
        Footprint(sx / 2, -t / 2, 0.0, sx / 2 + t, t / 2, None, -1, True, "wall"),
        Footprint(sx / 2, sy + t / 2, 0.0, sx / 2 + t, t / 2, None, -1, True, "wall"),
        Footprint(-t / 2, sy / 2, 0.0, t / 2, sy / 2 + t, None, -1, True, "wall"),
        Footprint(sx + t / 2, sy / 2, 0.0, t / 2, sy / 2 + t, None, -1, True, "wall"),
    ]
    for w in sc.world.walls:
        (x0, y0), (x1, y1) = w.start, w.end
        out.append(Footprint((x0 + x1) / 2, (y0 + y1) / 2, math.atan2(y1 - y0, x1 - x0),
                             math.dist(w.start, w.end) / 2, w.thickness / 2, None, -1, True,
                             "wall"))
    return out


def all_footprints(sc: Scenario) -> list[Footprint]:
    return wall_footprints(sc) + [object_footprint(o, i) for i, o in enumerate(sc.objects)]


def min_distance(footprints: list[Footprint], xy: np.ndarray) -> np.ndarray:
    """Smallest signed distance from each point to any of ``footprints`` (+inf if none)."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    d = np.full(len(xy), np.inf)
    for f in footprints:
        d = np.minimum(d, f.signed_distance(xy))
    return d
