"""Depth gating of traversable regions (beyond the paper).

A detection box around a curtain also holds whatever is seen beside, through or in front of
it: the wall behind, the room beyond, a chair or a person standing before it. The paper's rule
clears all of them. The gate keeps only the points of the region's *traversable surface*:

1. For each traversable detection d, take the depths of the points it decided (valid
   points whose pixel holds only traversable regions, d the best-scoring of them), sorted.
2. The sorted depths are split into clusters wherever two consecutive ones are more than
   ``tol`` apart (single linkage: a curtain seen at a slant stays one cluster). A cluster is
   *dense* with at least ``max(min_points, ceil(min_fraction * n))`` points; sparse ones
   (noise, a thin stray) are never the surface. The surface is the *nearest* dense cluster
   that also *spans the region*: its points' image columns cover at least ``min_coverage`` of
   the region's width (a detector's box is fitted to the object it names, so the object
   spans it; a chair or a person in front of a curtain covers only part of the curtain's
   box, and is skipped as something in front). Cluster depth = its median.
3. The surface's points stay traversable; all others (nearer or farther) become
   untraversable, ``gated``. A region without a surface clears nothing (safety: no evidence,
   no clearing).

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


def surface_cluster(depths: np.ndarray, u: np.ndarray, width: float, tol: float,
                    min_points: int, min_fraction: float, min_coverage: float
                    ) -> tuple[int, int] | None:
    """[start, stop) of the traversable surface in ``depths`` (ascending; ``u`` the points'
    image columns in the same order), or None: depths are split where consecutive ones are
    more than ``tol`` apart (a slanted surface stays one cluster), and the surface is the
    nearest cluster with enough points whose columns span ``min_coverage`` of ``width``."""
    n = depths.shape[0]
    need = max(min_points, math.ceil(min_fraction * n))
    if n < need:
        return None
    cuts = np.flatnonzero(np.diff(depths) > tol) + 1
    for a, b in zip(np.r_[0, cuts], np.r_[cuts, n], strict=True):
        if b - a < need:
            continue
        cols = u[a:b]
        if width <= 0 or (float(cols.max()) - float(cols.min()) + 1.0) >= min_coverage * width:
            return int(a), int(b)
    return None


def depth_gate(traversable: np.ndarray, decided_by: np.ndarray, depth: np.ndarray, tol: float,
               min_points: int, min_fraction: float, u: np.ndarray | None = None,
               widths: np.ndarray | None = None, min_coverage: float = 0.0
               ) -> tuple[np.ndarray, dict[int, float]]:
    """Mask of the traversable points to turn untraversable, and each region's cluster depth
    (regions without a cluster are absent from the dict and lose all their points).
    ``u`` (per point) and ``widths`` (per region, pixels) enable the span test."""
    gated = np.zeros(traversable.shape[0], dtype=np.bool_)
    cand = np.flatnonzero(traversable)
    dec = decided_by[cand]
    z = depth[cand]
    cols = np.zeros(cand.shape[0]) if u is None else u[cand]
    if cand.size == 0:
        return gated, {}
    # Sort by (detection, depth) with one float argsort on a combined key: 5x faster than
    # np.lexsort. Adding a constant is monotonic in IEEE arithmetic, so depth order within
    # a detection is kept (ties only between depths closer than ~1e-12 m).
    z_min = float(z.min())
    span = float(z.max()) - z_min + 1.0
    order = np.argsort(dec * span + (z - z_min))
    cand, dec, z, cols = cand[order], dec[order], z[order], cols[order]
    starts = np.flatnonzero(np.r_[True, dec[1:] != dec[:-1]])
    stops = np.r_[starts[1:], cand.shape[0]]
    cluster: dict[int, float] = {}
    for a, b in zip(starts, stops, strict=True):
        d = int(dec[a])
        width = 0.0 if widths is None or min_coverage <= 0 else float(widths[d])
        found = surface_cluster(z[a:b], cols[a:b], width, tol, min_points, min_fraction,
                                min_coverage)
        gated[cand[a:b]] = True
        if found is None:
            continue
        lo, hi = a + found[0], a + found[1]
        cluster[d] = float(np.median(z[lo:hi]))
        gated[cand[lo:hi]] = False
    return gated, cluster
