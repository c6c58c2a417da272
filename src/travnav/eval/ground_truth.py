"""Ground truth of an episode from the world itself, never from travnav's pipeline.

The true geometry is the simulator's own (:mod:`travnav.sim.shapes`: walls and every object,
whether or not the SLAM map has it). A point is free for the robot when its distance to every
obstacle is at least the robot's radius (the configuration space of a disc). Obstacles are the
walls and solid objects plus the soft objects the instruction does not allow. The shortest path
is a Dijkstra search over an 8-connected grid of cell centres (``scipy.sparse.csgraph``, the
library's, not travnav's A*) at ``resolution`` (2.5 cm, finer than the costmap), then
shortened by line-of-sight string pulling on the same free grid, so its length is close to
the continuous shortest path rather than the grid's octile length (up to 8 % longer).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from travnav.sim.scenario import Scenario
from travnav.sim.shapes import Footprint, all_footprints


@dataclass(frozen=True)
class PathTruth:
    """Whether a collision-free path exists and, if so, its length and waypoints (m)."""

    exists: bool
    length_m: float | None
    waypoints: np.ndarray | None


@dataclass(frozen=True)
class GroundTruth:
    """One episode's truth: the allowed soft objects (object indices), the shortest path
    through allowed soft objects only (``allowed``), and through no soft object at all
    (``no_soft``: the baseline could succeed)."""

    allowed_soft: tuple[int, ...]
    forbidden_soft: tuple[int, ...]
    allowed: PathTruth
    no_soft: PathTruth
    straight_m: float

    @property
    def category(self) -> str:
        """"open" (no soft object needs passing), "soft" (only through allowed soft
        objects) or "blocked" (no allowed path: the right answer is to give up)."""
        if self.no_soft.exists:
            return "open"
        return "soft" if self.allowed.exists else "blocked"

    def to_dict(self) -> dict:
        def p(t: PathTruth) -> dict:
            return {"exists": t.exists,
                    "length_m": None if t.length_m is None else round(t.length_m, 4)}

        return {"allowed_soft": list(self.allowed_soft),
                "forbidden_soft": list(self.forbidden_soft), "category": self.category,
                "allowed_path": p(self.allowed), "no_soft_path": p(self.no_soft),
                "straight_m": round(self.straight_m, 4)}


def grid_centres(sc: Scenario, resolution: float) -> tuple[np.ndarray, np.ndarray]:
    """x and y coordinates of the cell centres covering the room."""
    sx, sy = sc.world.size
    xs = (np.arange(int(math.ceil(sx / resolution))) + 0.5) * resolution
    ys = (np.arange(int(math.ceil(sy / resolution))) + 0.5) * resolution
    return xs, ys


def free_grid(sc: Scenario, obstacles: list[Footprint], resolution: float) -> np.ndarray:
    """(ny, nx) bool: cell centres at least ``robot.radius`` from every obstacle."""
    xs, ys = grid_centres(sc, resolution)
    gx, gy = np.meshgrid(xs, ys)
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    d = np.full(len(pts), np.inf)
    for f in obstacles:
        d = np.minimum(d, f.signed_distance(pts))
    return (d >= sc.robot.radius).reshape(len(ys), len(xs))


def _cell(xy: tuple[float, float], resolution: float, shape: tuple[int, int]) -> tuple[int, int]:
    i = min(max(int(xy[1] / resolution), 0), shape[0] - 1)
    j = min(max(int(xy[0] / resolution), 0), shape[1] - 1)
    return i, j


def grid_graph(free: np.ndarray, resolution: float) -> coo_matrix:
    """8-connected graph of the free cells (edge weights in metres); a diagonal step needs
    both cells it cuts past free, as the planner's rule."""
    ny, nx = free.shape
    idx = np.arange(ny * nx).reshape(ny, nx)
    rows, cols, w = [], [], []
    for di, dj in ((0, 1), (1, 0), (1, 1), (1, -1)):
        # pairs (i, j) -> (i + di, j + dj) over the index ranges where both exist
        j0, j1 = max(0, -dj), nx - max(0, dj)
        here = (slice(0, ny - di), slice(j0, j1))
        there = (slice(di, ny), slice(j0 + dj, j1 + dj))
        ok = free[here] & free[there]
        if di and dj:  # diagonal: no corner cutting
            ok &= free[slice(di, ny), slice(j0, j1)] & free[slice(0, ny - di),
                                                           slice(j0 + dj, j1 + dj)]
        ia = idx[here][ok]
        ib = idx[there][ok]
        rows += [ia, ib]
        cols += [ib, ia]
        step = resolution * (math.sqrt(2) if di and dj else 1.0)
        w += [np.full(len(ia), step), np.full(len(ia), step)]
    r = np.concatenate(rows)
    c = np.concatenate(cols)
    return coo_matrix((np.concatenate(w), (r, c)), shape=(ny * nx, ny * nx))


def _line_free(free: np.ndarray, a: np.ndarray, b: np.ndarray, resolution: float) -> bool:
    n = max(2, int(math.ceil(float(np.hypot(*(b - a))) / (resolution * 0.25))) + 1)
    t = np.linspace(0.0, 1.0, n)[:, None]
    p = a + (b - a) * t
    i = np.clip((p[:, 1] / resolution).astype(int), 0, free.shape[0] - 1)
    j = np.clip((p[:, 0] / resolution).astype(int), 0, free.shape[1] - 1)
    return bool(free[i, j].all())


def string_pull(free: np.ndarray, pts: np.ndarray, resolution: float) -> np.ndarray:
    """Shorten a grid path: from each kept point jump to the farthest later point in line
    of sight over free cells."""
    out = [pts[0]]
    k = 0
    while k < len(pts) - 1:
        nxt = k + 1
        for m in range(len(pts) - 1, k + 1, -1):
            if _line_free(free, pts[k], pts[m], resolution):
                nxt = m
                break
        out.append(pts[nxt])
        k = nxt
    return np.array(out)


def shortest_path(sc: Scenario, obstacles: list[Footprint],
                  resolution: float = 0.025) -> PathTruth:
    """Shortest collision-free path for the robot's disc from start to goal around
    ``obstacles`` (see the module docstring). The start and goal points are joined to their
    cells' centres."""
    free = free_grid(sc, obstacles, resolution)
    s = _cell((sc.robot.start.x, sc.robot.start.y), resolution, free.shape)
    g = _cell((sc.goal.x, sc.goal.y), resolution, free.shape)
    if not (free[s] and free[g]):
        return PathTruth(False, None, None)
    graph = grid_graph(free, resolution).tocsr()
    nx = free.shape[1]
    si, gi = s[0] * nx + s[1], g[0] * nx + g[1]
    dist, pred = dijkstra(graph, directed=False, indices=si, return_predecessors=True)
    if not np.isfinite(dist[gi]):
        return PathTruth(False, None, None)
    chain = [gi]
    while chain[-1] != si:
        chain.append(int(pred[chain[-1]]))
    chain.reverse()
    cells = np.array(chain)
    pts = np.stack([(cells % nx + 0.5) * resolution, (cells // nx + 0.5) * resolution], axis=1)
    pts = np.vstack([[sc.robot.start.x, sc.robot.start.y], pts, [sc.goal.x, sc.goal.y]])
    pulled = string_pull(free, pts, resolution)
    length = float(np.sum(np.hypot(*np.diff(pulled, axis=0).T)))
    return PathTruth(True, length, pulled)


def ground_truth(sc: Scenario, allowed_soft: set[int], resolution: float = 0.025) -> GroundTruth:
    """Ground truth for ``sc`` when the soft objects ``allowed_soft`` (object indices) may be
    passed."""
    fps = all_footprints(sc)
    solid = [f for f in fps if f.solid]
    soft = [f for f in fps if not f.solid]
    forbidden = [f for f in soft if f.index not in allowed_soft]
    straight = math.dist((sc.robot.start.x, sc.robot.start.y), (sc.goal.x, sc.goal.y))
    return GroundTruth(
        allowed_soft=tuple(sorted(allowed_soft)),
        forbidden_soft=tuple(sorted(f.index for f in forbidden)),
        allowed=shortest_path(sc, solid + forbidden, resolution),
        no_soft=shortest_path(sc, solid + soft, resolution),
        straight_m=straight)
