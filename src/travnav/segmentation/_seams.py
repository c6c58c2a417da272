"""Touching traversable regions of one landmark share one trust margin.

A detector often boxes a strip door strip by strip, or a split curtain half by half. The
trust margin shrinks a traversable region because its rim is where a detector is least sure;
where two regions of the same landmark meet, the seam lies inside the object, not on its rim,
and shrinking both sides leaves a band of uncleared cells across the doorway (the robot sees
the door, clears every strip, and still finds no path). So regions of one landmark that
touch, overlap or lie at most ``gap`` pixels apart (box jitter opens gaps of a few pixels
between strips that touch) are joined: their union, each row's and column's background run
of at most ``gap`` pixels between two *different* members filled, eroded by the margin,
becomes one mask region (a lone box eroded is the box shrunk, so a region that touches
nothing is left as it was; a hole or notch inside one member's mask is never filled).

Hand-written because it is a few lines over scipy's erosion; no library joins detections so.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence

import numpy as np
from scipy.ndimage import binary_erosion


def _touch(a: np.ndarray, b: np.ndarray, gap: int = 0) -> bool:
    """Do two [x0, x1, y0, y1) rectangles overlap, share an edge, or lie at most ``gap``
    pixels apart?"""
    return bool(a[0] <= b[1] + gap and b[0] <= a[1] + gap and a[2] <= b[3] + gap
                and b[2] <= a[3] + gap)


def touching_groups(keys: Sequence[Hashable | None], rects: np.ndarray,
                    gap: int = 0) -> list[list[int]]:
    """Groups (two or more) of indices whose ``keys`` are equal (None: never joined) and
    whose rectangles (M, 4: x0, x1, y0, y1) touch or lie at most ``gap`` pixels apart,
    directly or through others."""
    parent = list(range(len(keys)))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i in range(len(keys)):
        if keys[i] is None:
            continue
        for j in range(i + 1, len(keys)):
            if keys[j] == keys[i] and _touch(rects[i], rects[j], gap):
                parent[root(j)] = root(i)
    groups: dict[int, list[int]] = {}
    for i in range(len(keys)):
        if keys[i] is not None:
            groups.setdefault(root(i), []).append(i)
    return [g for g in groups.values() if len(g) > 1]


def _bridges(label: np.ndarray, gap: int) -> np.ndarray:
    """Background pixels on runs of at most ``gap`` along each row of ``label`` whose two ends
    are pixels of different members (labels > 0)."""
    flat = label.ravel()
    fg = np.flatnonzero(flat)
    out = np.zeros(flat.shape[0], dtype=np.bool_)
    if fg.size < 2:
        return out.reshape(label.shape)
    p, q = fg[:-1], fg[1:]
    w = label.shape[1]
    run = q - p - 1
    sel = (p // w == q // w) & (run >= 1) & (run <= gap) & (flat[p] != flat[q])
    for a, b in zip(p[sel].tolist(), q[sel].tolist(), strict=True):
        out[a + 1:b] = True
    return out.reshape(label.shape)


def joined_pixels(members: Sequence[int], rects: np.ndarray,
                  masks: dict[int, np.ndarray], margin: float, width: int,
                  height: int, gap: int = 0) -> np.ndarray:
    """Sorted flat pixel indices of the union of the members' raw regions (a rectangle of
    the pixels wholly inside the box, or a mask's flat pixels in ``masks``), every row's and
    column's background run of at most ``gap`` pixels whose two ends belong to different
    members filled, eroded by ``margin`` pixels (square element), clipped to the image.
    Beyond the image the regions count as they are (a box running off the image is not
    shrunk at the image's edge)."""
    r = int(math.ceil(margin))
    lo_x = min(max(int(min(rects[i, 0] for i in members)), -r), width + r) - r
    hi_x = max(min(int(max(rects[i, 1] for i in members)), width + r), -r) + r
    lo_y = min(max(int(min(rects[i, 2] for i in members)), -r), height + r) - r
    hi_y = max(min(int(max(rects[i, 3] for i in members)), height + r), -r) + r
    if hi_x <= lo_x or hi_y <= lo_y:
        return np.zeros(0, dtype=np.int32)
    label = np.zeros((hi_y - lo_y, hi_x - lo_x), dtype=np.int32)  # 1 + member, 0 none
    for k, i in enumerate(members, start=1):
        if i in masks:
            pix = masks[i]
            label[pix // width - lo_y, pix % width - lo_x] = k
            continue
        x0, x1, y0, y1 = (int(np.clip(v, lo, hi)) for v, lo, hi in
                          zip(rects[i], (lo_x, lo_x, lo_y, lo_y), (hi_x, hi_x, hi_y, hi_y),
                              strict=True))
        label[y0 - lo_y:y1 - lo_y, x0 - lo_x:x1 - lo_x] = k
    canvas = label > 0
    if gap > 0:
        canvas = canvas | _bridges(label, gap) | _bridges(label.T, gap).T
    if r > 0:
        canvas = binary_erosion(canvas, structure=np.ones((2 * r + 1, 2 * r + 1), bool))
    ys, xs = np.nonzero(canvas)
    ys, xs = ys + lo_y, xs + lo_x
    keep = (xs >= 0) & (xs < width) & (ys >= 0) & (ys < height)
    return (ys[keep] * width + xs[keep]).astype(np.int32)
