"""Planar footprints of the world's walls and objects: signed distances for collision checks,
clearance metrics and rasterising the static map. Hand-written because it is a few lines of
vectorised numpy (an exact box/circle distance), lighter than pulling in a geometry library."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from travnav.sim.scenario import Scenario, World, WorldObject


@dataclass(frozen=True)
class Footprint:
    """An oriented rectangle (half extents hx, hy) or a circle (radius) in the world plane.

    ``index`` is the scenario object's index, or -1 for a wall; ``solid`` says whether it
    is physically rigid. ``z0``/``z1`` are its bottom and top above the floor (metres): a
    solid blocks the robot only where that extent overlaps the robot's (:func:`blocks_robot`),
    and a 2-D LiDAR sees it only where it crosses the scan plane (:func:`crosses_plane`).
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
    z0: float = 0.0
    z1: float = math.inf

    def crosses_plane(self, z: float) -> bool:
        """True when the horizontal plane at height ``z`` cuts this footprint's body."""
        return self.z0 <= z <= self.z1

    def overlaps_height(self, height: float) -> bool:
        """True when the body's vertical extent overlaps [0, ``height``) (a robot that
        tall hits it; an object whose bottom is at ``height`` or above passes over it)."""
        return self.z0 < height and self.z1 > 0.0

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
                         obj.length / 2, index, obj.solid, obj.name, obj.z, obj.top)
    return Footprint(obj.pose.x, obj.pose.y, obj.pose.yaw, obj.length / 2, obj.width / 2, None,
                     index, obj.solid, obj.name, obj.z, obj.top)


def wall_footprints(sc: Scenario | World) -> list[Footprint]:
    """The four perimeter walls (outside the room rectangle) and the interior walls, of a
    scenario or of a world alone (the eval generator's, before the scenario exists)."""
    world = sc.world if isinstance(sc, Scenario) else sc
    sx, sy = world.size
    t = world.wall_thickness
    h = world.wall_height
    out = [
        Footprint(sx / 2, -t / 2, 0.0, sx / 2 + t, t / 2, None, -1, True, "wall", 0.0, h),
        Footprint(sx / 2, sy + t / 2, 0.0, sx / 2 + t, t / 2, None, -1, True, "wall", 0.0, h),
        Footprint(-t / 2, sy / 2, 0.0, t / 2, sy / 2 + t, None, -1, True, "wall", 0.0, h),
        Footprint(sx + t / 2, sy / 2, 0.0, t / 2, sy / 2 + t, None, -1, True, "wall", 0.0, h),
    ]
    for w in world.walls:
        (x0, y0), (x1, y1) = w.start, w.end
        out.append(Footprint((x0 + x1) / 2, (y0 + y1) / 2, math.atan2(y1 - y0, x1 - x0),
                             math.dist(w.start, w.end) / 2, w.thickness / 2, None, -1, True,
                             "wall", 0.0, w.height))
    return out


def all_footprints(sc: Scenario) -> list[Footprint]:
    return wall_footprints(sc) + [object_footprint(o, i) for i, o in enumerate(sc.objects)]


def robot_footprints(sc: Scenario) -> list[Footprint]:
    """The footprints the robot's body can touch: walls, and objects whose bottom is below
    ``robot.height`` (a curtain hung above the robot, a shelf over it, passes over). What
    collisions, the bumper and clearance are measured against."""
    return [f for f in all_footprints(sc) if f.index < 0 or f.overlaps_height(sc.robot.height)]


def lidar_plane_footprints(sc: Scenario) -> list[Footprint]:
    """The footprints the 2-D LiDAR's plane (``sensors.lidar.height``) cuts: what its scans,
    and so a SLAM map built from them, can show. Walls always count (safety first: a map
    never shows a wall as free)."""
    z = sc.sensors.lidar.height
    return [f for f in all_footprints(sc) if f.index < 0 or f.crosses_plane(z)]


def min_distance(footprints: list[Footprint], xy: np.ndarray) -> np.ndarray:
    """Smallest signed distance from each point to any of ``footprints`` (+inf if none)."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    d = np.full(len(xy), np.inf)
    for f in footprints:
        d = np.minimum(d, f.signed_distance(xy))
    return d
