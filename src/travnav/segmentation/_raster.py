"""numba kernels of the segmentation rule: rasterise the detection regions into a per-pixel
lookup table, then classify each point by its pixel. Cost O(N + total region area) rather
than the O(N x M) of testing every point against every box (290 ms vs ~8 ms at 1e6 x 50)."""

from __future__ import annotations

import numba
import numpy as np

#: Lookup-table codes: -1 = pixel in no region; d >= 0 = only traversable regions, the
#: deciding one is detection d; -2 - d = at least one untraversable region, the deciding one
#: is detection d.
NO_REGION = -1


@numba.njit(cache=True, nogil=True)
def _rasterise(order, traversable, x0, x1, y0, y1, is_mask, mask_pix, mask_off, width,
               height):  # pragma: no cover - compiled
    """Per-pixel code (see NO_REGION). Regions are visited in ``order`` (highest score
    first), so the deciding detection of a pixel is the best-scoring region of the kind that
    decides it: any untraversable region beats every traversable one (the paper's eq. 3)."""
    lut = np.full(width * height + 1, NO_REGION, dtype=np.int32)  # +1: see _classify
    for k in range(order.shape[0]):
        d = order[k]
        if is_mask[d]:
            for q in range(mask_off[d], mask_off[d + 1]):
                _mark(lut, mask_pix[q], d, traversable[d])
        else:
            for row in range(y0[d], y1[d]):
                base = row * width
                for col in range(x0[d], x1[d]):
                    _mark(lut, base + col, d, traversable[d])
    return lut


@numba.njit(cache=True, nogil=True, inline="always")
def _mark(lut, p, d, traversable):  # pragma: no cover - compiled
    """Record region d at pixel p: a traversable region only claims a pixel no region holds;
    an untraversable one takes any pixel no untraversable region holds yet."""
    c = lut[p]
    if traversable:
        if c == NO_REGION:
            lut[p] = d
    elif c >= NO_REGION:
        lut[p] = -2 - d


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _classify(pixel, finite, lut, trav_out, untrav_out, decided_out):  # pragma: no cover
    """Traversable iff the point's pixel holds only traversable regions; every other finite
    point (no region, an untraversable region, not valid) is untraversable.

    Branch-free so LLVM vectorises it (7 ms -> 2.5 ms at 1e6 points): ``lut`` has one extra
    NO_REGION entry at the end that invalid points (pixel -1) look up; the unsigned index
    avoids numba's negative-index wraparound. Returns the number of pixel indices outside the
    image (a malformed Projection); they are treated as in no region.
    """
    npix = lut.shape[0] - 1
    n_bad = np.int64(0)
    for i in range(pixel.shape[0]):
        p = pixel[i]
        n_bad += np.int64(p >= npix) + np.int64(p < -1)
        q = np.uint32(p) if (p >= 0) & (p < npix) else np.uint32(npix)
        c = lut[q]
        trav = c >= 0
        trav_out[i] = trav
        untrav_out[i] = finite[i] & ~trav
        # c >= -1 is itself the decider (or -1); c <= -2 encodes detection -2 - c.
        decided_out[i] = max(c, np.int32(-2) - c)
    return n_bad


#: From this many points on, classification is split over numba's threads.
PARALLEL_MIN_POINTS = 65536
_BLOCK = 16384


@numba.njit(cache=True, nogil=True, parallel=True)
def _classify_parallel(pixel, finite, lut, trav_out, untrav_out,
                       decided_out):  # pragma: no cover - compiled
    """:func:`_classify` over blocks of points on numba's threads (same results)."""
    n = pixel.shape[0]
    n_blocks = (n + _BLOCK - 1) // _BLOCK
    n_bad = 0
    for b in numba.prange(n_blocks):
        s = b * _BLOCK
        e = min(n, s + _BLOCK)
        n_bad += _classify(pixel[s:e], finite[s:e], lut, trav_out[s:e], untrav_out[s:e],
                           decided_out[s:e])
    return n_bad


def segment_kernel(pixel, finite, order, traversable, x0, x1, y0, y1, is_mask, mask_pix,
                   mask_off, width, height):
    """Rasterise, then classify: (traversable, untraversable, decided_by, n_bad_pixels)."""
    lut = _rasterise(order, traversable, x0, x1, y0, y1, is_mask, mask_pix, mask_off, width,
                     height)
    n = pixel.shape[0]
    trav = np.empty(n, dtype=np.bool_)
    untrav = np.empty(n, dtype=np.bool_)
    decided = np.empty(n, dtype=np.int32)
    if n >= PARALLEL_MIN_POINTS and numba.get_num_threads() > 1:
        n_bad = _classify_parallel(pixel, finite, lut, trav, untrav, decided)
    else:
        n_bad = _classify(pixel, finite, lut, trav, untrav, decided)
    return trav, untrav, decided, int(n_bad)


@numba.njit(cache=True, nogil=True)
def direct_kernel(pixel, finite, order, traversable, x0, x1, y0, y1,
                  width, height):  # pragma: no cover - compiled
    """Same result as :func:`segment_kernel` for boxes only, testing each valid point against
    each box: O(N x M) but no lookup table to fill, so it wins for small scans (a 720-beam
    2D scan touches 720 pixels, the table has width x height)."""
    n = pixel.shape[0]
    npix = width * height
    trav = np.empty(n, dtype=np.bool_)
    untrav = np.empty(n, dtype=np.bool_)
    decided = np.empty(n, dtype=np.int32)
    n_bad = 0
    for i in range(n):
        p = pixel[i]
        best_trav = -1
        best_untrav = -1
        if p >= npix or p < -1:
            n_bad += 1
        elif p >= 0:
            px = p % width
            py = p // width
            for k in range(order.shape[0]):
                d = order[k]
                if x0[d] <= px < x1[d] and y0[d] <= py < y1[d]:
                    if not traversable[d]:
                        best_untrav = d
                        break
                    if best_trav < 0:
                        best_trav = d
        is_trav = best_untrav < 0 and best_trav >= 0
        trav[i] = is_trav
        untrav[i] = finite[i] and not is_trav
        decided[i] = best_untrav if best_untrav >= 0 else best_trav
    return trav, untrav, decided, n_bad
