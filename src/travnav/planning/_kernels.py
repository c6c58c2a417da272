"""Compiled inner loops of the planner (numba, cached on disk).

Hand-written rather than taken from a library because this search is the product's core: no
maintained Python library offers an 8-connected A* with nav2's cost model and corner rule at
C++ speed (see benchmarks/planner.py for the comparison against pyastar2d and scikit-image).

Graph: node = flat cell index ``my * W + mx``. Move k goes by (DX[k], DY[k]); moves 0-3 are
straight, 4-7 diagonal. Entering a cell of cost c from a cell of cost c0 costs
``a * step_cost[c0] + b * step_cost[c]`` where ``step_cost`` is ``cost_s`` (straight) or
``cost_d`` (diagonal), a negative entry meaning "blocked" (nav2 model: a=0, b=1).

Corner rule (``check_corners``): a diagonal move from (x, y) to (x+dx, y+dy) is forbidden when
both (x+dx, y) and (x, y+dy) are blocked; one blocked side is allowed, as in nav2 Smac.

Workspace: ``state`` (uint32 per cell) = ``gen << 4 | closed << 3 | parent move``; a cell whose
``state >> 4 != gen`` is unvisited in this search, so buffers are reused across calls without
clearing. ``g`` (float64) is valid only for visited cells. ``heap`` is a 4-ary min-heap of
(f, node) rows in one float64 array; stale rows are skipped by the closed flag (lazy deletion).
"""

from __future__ import annotations

import numpy as np
from numba import njit

DX = np.array([1, -1, 0, 0, 1, 1, -1, -1], dtype=np.int64)
DY = np.array([0, 0, 1, -1, 1, -1, 1, -1], dtype=np.int64)
# For diagonal move k (4..7): the straight moves whose cells are its two sides.
SIDE_X = np.array([0, 0, 0, 0, 0, 0, 1, 1], dtype=np.int64)  # move index with the same dx
SIDE_Y = np.array([0, 0, 0, 0, 2, 3, 2, 3], dtype=np.int64)  # move index with the same dy

CLOSED = np.uint32(8)
DIR_MASK = np.uint32(7)
MAX_GEN = (1 << 28) - 1


@njit(cache=True, nogil=True)
def _heap_grow(heap: np.ndarray) -> np.ndarray:
    bigger = np.empty((heap.shape[0] * 2, 2), dtype=np.float64)
    bigger[: heap.shape[0]] = heap
    return bigger


@njit(cache=True, nogil=True)
def astar(grid: np.ndarray, W: int, H: int, cost_s: np.ndarray, cost_d: np.ndarray,
          a: float, b: float, check_corners: bool, start: int, goal: int,
          h_straight: float, h_diag_extra: float, state: np.ndarray, g: np.ndarray,
          heap: np.ndarray, gen: int) -> tuple[bool, int, np.ndarray]:
    """A* from ``start`` to ``goal`` over the flat uint8 ``grid`` (W columns, H rows).

    h(n) = h_straight * max(dx, dy) + h_diag_extra * min(dx, dy) (octile, pre-scaled by the
    resolution, the minimum cell weight 1 and epsilon). Returns (found, expansions, heap); the
    heap may have been grown and should be kept by the caller.
    """
    tag = np.uint32(gen) << np.uint32(4)
    gx = goal % W
    gy = goal // W
    size = 0
    cap = heap.shape[0]

    sx = start % W
    sy = start // W
    ddx = abs(sx - gx)
    ddy = abs(sy - gy)
    g[start] = 0.0
    state[start] = tag
    heap[0, 0] = h_straight * max(ddx, ddy) + h_diag_extra * min(ddx, ddy)
    heap[0, 1] = start
    size = 1
    expansions = 0

    while size > 0:
        # ---- pop the root of the 4-ary heap
        n = np.int64(heap[0, 1])
        size -= 1
        if size > 0:
            lf = heap[size, 0]
            ln = heap[size, 1]
            i = 0
            while True:
                c = 4 * i + 1
                if c >= size:
                    break
                m = c
                mf = heap[c, 0]
                end = min(c + 4, size)
                for k in range(c + 1, end):
                    if heap[k, 0] < mf:
                        m = k
                        mf = heap[k, 0]
                if mf >= lf:
                    break
                heap[i, 0] = mf
                heap[i, 1] = heap[m, 1]
                i = m
            heap[i, 0] = lf
            heap[i, 1] = ln

        s = state[n]
        if s & CLOSED:
            continue
        state[n] = s | CLOSED
        expansions += 1
        if n == goal:
            return True, expansions, heap

        cy = n // W
        cx = n - cy * W
        gn = g[n]
        c0 = grid[n]
        from_s = a * cost_s[c0]
        from_d = a * cost_d[c0]
        blocked = 0  # bit k set: straight neighbour k is blocked or outside the map
        for k in range(8):
            nx = cx + DX[k]
            ny = cy + DY[k]
            if nx < 0 or nx >= W or ny < 0 or ny >= H:
                blocked |= 1 << k
                continue
            if (k >= 4 and check_corners
                    and (blocked >> SIDE_X[k]) & 1 and (blocked >> SIDE_Y[k]) & 1):
                continue
            m = ny * W + nx
            cm = grid[m]
            if k < 4:
                w = cost_s[cm]
                if w < 0.0:
                    blocked |= 1 << k
                    continue
                ng = gn + from_s + b * w
            else:
                w = cost_d[cm]
                if w < 0.0:
                    continue
                ng = gn + from_d + b * w
            sm = state[m]
            if (sm >> np.uint32(4)) == np.uint32(gen):
                if sm & CLOSED:
                    continue
                if ng >= g[m]:
                    continue
            g[m] = ng
            state[m] = tag | np.uint32(k)
            ddx = abs(nx - gx)
            ddy = abs(ny - gy)
            f = ng + h_straight * max(ddx, ddy) + h_diag_extra * min(ddx, ddy)
            # ---- push (f, m)
            if size >= cap:
                heap = _heap_grow(heap)
                cap = heap.shape[0]
            i = size
            size += 1
            while i > 0:
                p = (i - 1) >> 2
                if heap[p, 0] <= f:
                    break
                heap[i, 0] = heap[p, 0]
                heap[i, 1] = heap[p, 1]
                i = p
            heap[i, 0] = f
            heap[i, 1] = m
    return False, expansions, heap


@njit(cache=True, nogil=True)
def reconstruct(state: np.ndarray, W: int, start: int, goal: int) -> np.ndarray:
    """Cells (K, 2) int64 (mx, my) from start to goal, following the parent moves."""
    count = 1
    n = goal
    while n != start:
        k = state[n] & DIR_MASK
        n = n - (DY[k] * W + DX[k])
        count += 1
    out = np.empty((count, 2), dtype=np.int64)
    n = goal
    i = count - 1
    while True:
        out[i, 0] = n % W
        out[i, 1] = n // W
        if n == start:
            break
        k = state[n] & DIR_MASK
        n = n - (DY[k] * W + DX[k])
        i -= 1
    return out


@njit(cache=True, nogil=True, inline="always")
def _move_cost(grid2d: np.ndarray, x0: int, y0: int, x1: int, y1: int, cost_s: np.ndarray,
               cost_d: np.ndarray, a: float, b: float) -> float:
    """Cost of one 8-connected move (x0,y0) -> (x1,y1): a * w(from) + b * w(to) with the
    straight or diagonal weight table; inf when the entered cell is blocked."""
    diagonal = x0 != x1 and y0 != y1
    table = cost_d if diagonal else cost_s
    w = table[grid2d[y1, x1]]
    if w < 0.0:
        return np.inf
    return a * table[grid2d[y0, x0]] + b * w


@njit(cache=True, nogil=True)
def path_cost(grid2d: np.ndarray, cells: np.ndarray, cost_s: np.ndarray, cost_d: np.ndarray,
              a: float, b: float) -> float:
    """Cost of an 8-connected cell path under the model (inf if it enters a blocked cell)."""
    total = 0.0
    for i in range(1, cells.shape[0]):
        step = _move_cost(grid2d, cells[i - 1, 0], cells[i - 1, 1], cells[i, 0], cells[i, 1],
                          cost_s, cost_d, a, b)
        if step == np.inf:
            return np.inf
        total += step
    return total


@njit(cache=True, nogil=True)
def _supercover_free(grid2d: np.ndarray, x0: int, y0: int, x1: int, y1: int,
                     cost_s: np.ndarray) -> bool:
    """True when every cell the segment between two cell centres touches is passable.

    Walks the cells the segment crosses; where it passes exactly through a cell corner, both
    cells beside the corner count as touched (conservative).
    """
    dx = x1 - x0
    dy = y1 - y0
    nx = abs(dx)
    ny = abs(dy)
    sx = 1 if dx > 0 else -1
    sy = 1 if dy > 0 else -1
    x = x0
    y = y0
    if cost_s[grid2d[y, x]] < 0.0:
        return False
    ix = 0
    iy = 0
    while ix < nx or iy < ny:
        decision = (1 + 2 * ix) * ny - (1 + 2 * iy) * nx
        if decision == 0:
            if cost_s[grid2d[y, x + sx]] < 0.0 or cost_s[grid2d[y + sy, x]] < 0.0:
                return False
            x += sx
            y += sy
            ix += 1
            iy += 1
        elif decision < 0:
            x += sx
            ix += 1
        else:
            y += sy
            iy += 1
        if cost_s[grid2d[y, x]] < 0.0:
            return False
    return True


@njit(cache=True, nogil=True)
def _bresenham_cost(grid2d: np.ndarray, x0: int, y0: int, x1: int, y1: int,
                    cost_s: np.ndarray, cost_d: np.ndarray, a: float, b: float) -> float:
    """Cost under the model of the 8-connected Bresenham cell path from (x0,y0) to (x1,y1)."""
    dx = abs(x1 - x0)
    dy = -abs(y1 - y0)
    sx = 1 if x0 < x1 else -1
    sy = 1 if y0 < y1 else -1
    err = dx + dy
    x = x0
    y = y0
    total = 0.0
    while x != x1 or y != y1:
        e2 = 2 * err
        px = x
        py = y
        if e2 >= dy:
            err += dy
            x += sx
        if e2 <= dx:
            err += dx
            y += sy
        step = _move_cost(grid2d, px, py, x, y, cost_s, cost_d, a, b)
        if step == np.inf:
            return np.inf
        total += step
    return total


@njit(cache=True, nogil=True)
def smooth(grid2d: np.ndarray, cells: np.ndarray, cost_s: np.ndarray, cost_d: np.ndarray,
           a: float, b: float) -> tuple[np.ndarray, float]:
    """Greedy line-of-sight shortcutting of an 8-connected cell path.

    From each anchor, extend the straight segment along the path while (1) every cell it
    touches is passable and (2) the cost of its Bresenham cell path is <= the cost of the path
    section it replaces (up to 1e-12 relative, so that equal costs summed in another order
    count as equal). Returns (corner cells (J, 2), total cost of the Bresenham cells).
    """
    K = cells.shape[0]
    prefix = np.zeros(K, dtype=np.float64)
    for i in range(1, K):
        prefix[i] = prefix[i - 1] + path_cost(grid2d, cells[i - 1: i + 1], cost_s, cost_d, a, b)
    keep = np.empty(K, dtype=np.int64)
    nkeep = 1
    keep[0] = 0
    total = 0.0
    i = 0
    while i < K - 1:
        best = i + 1
        best_cost = prefix[i + 1] - prefix[i]
        j = i + 2
        while j < K:
            x0 = cells[i, 0]
            y0 = cells[i, 1]
            x1 = cells[j, 0]
            y1 = cells[j, 1]
            if not _supercover_free(grid2d, x0, y0, x1, y1, cost_s):
                break
            cst = _bresenham_cost(grid2d, x0, y0, x1, y1, cost_s, cost_d, a, b)
            section = prefix[j] - prefix[i]
            if cst > section + 1e-12 * section:  # equal up to summation order counts as equal
                break
            best = j
            best_cost = cst
            j += 1
        keep[nkeep] = best
        nkeep += 1
        total += best_cost
        i = best
    out = np.empty((nkeep, 2), dtype=np.int64)
    for t in range(nkeep):
        out[t, 0] = cells[keep[t], 0]
        out[t, 1] = cells[keep[t], 1]
    return out, total
