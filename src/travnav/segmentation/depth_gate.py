"""Depth gating of traversable regions (opt-in, beyond the paper).

A detection box around a curtain also holds whatever is seen beside or through it: the wall
behind, the room beyond. The paper's rule clears all of them. The gate keeps only the points
at the region's *foreground* depth:

1. For each traversable detection d, take the depths of the points it decided (valid
   points whose pixel holds only traversable regions, d the best-scoring of them), sorted.
2. The foreground cluster is the *nearest dense window*: the first sorted depth ``z_i``
   whose window ``[z_i, z_i + tol]`` holds at least ``max(min_points, ceil(min_fraction *
   n))`` points. Sparse points in front (noise, a thin stray) do not start a cluster; the
   first surface with real support does. Cluster depth = median of that window.
3. Points with ``|z - cluster_depth| <= tol`` stay traversable; the others (nearer or
   farther) become untraversable, ``gated``. A region with fewer than ``min_points`` points,
   or no dense window, clears nothing (safety: no evidence, no clearing).

Cost: one sort of the traversable candidates, O(n log n), only when the gate is on.
(``depth`` of traversable points is finite: they are valid.)
"""

from __future__ import annotations

import math

import numpy as np


def foreground_depth(depths_sorted: np.ndarray, tol: float, min_points: int,
                     min_fraction: float) -> float | None:
    """Depth of the nearest dense cluster in ``depths_sorted`` (ascending), or None."""
    n = depths_sorted.shape[0]
    need = max(min_points, math.ceil(min_fraction * n))
    if n < need:
        return None
    ends = np.searchsorted(depths_sorted, depths_sorted + tol, side="right")
    counts = ends - np.arange(n)
    dense = np.flatnonzero(counts >= need)
    if dense.size == 0:
        return None
    i = int(dense[0])
    return float(np.median(depths_sorted[i:ends[i]]))


def depth_gate(traversable: np.ndarray, decided_by: np.ndarray, depth: np.ndarray, tol: float,
               min_points: int, min_fraction: float) -> tuple[np.ndarray, dict[int, float]]:
    """Mask of the traversable points to turn untraversable, and each region's cluster depth
    (regions without a cluster are absent from the dict and lose all their points)."""
    gated = np.zeros(traversable.shape[0], dtype=np.bool_)
    cand = np.flatnonzero(traversable)
    dec = decided_by[cand]
    z = depth[cand]
    if cand.size == 0:
        return gated, {}
    # Sort by (detection, depth) with one float argsort on a combined key: 5x faster than
    # np.lexsort. Adding a constant is monotonic in IEEE arithmetic, so depth order within
    # a detection is kept (ties only between depths closer than ~1e-12 m).
    z_min = float(z.min())
    span = float(z.max()) - z_min + 1.0
    order = np.argsort(dec * span + (z - z_min))
    cand, dec, z = cand[order], dec[order], z[order]
    starts = np.flatnonzero(np.r_[True, dec[1:] != dec[:-1]])
    stops = np.r_[starts[1:], cand.shape[0]]
    cluster: dict[int, float] = {}
    for a, b in zip(starts, stops, strict=True):
        d = int(dec[a])
        zc = foreground_depth(z[a:b], tol, min_points, min_fraction)
        if zc is None:
            gated[cand[a:b]] = True
            continue
        cluster[d] = zc
        gated[cand[a:b]] = np.abs(z[a:b] - zc) > tol
    return gated, cluster
