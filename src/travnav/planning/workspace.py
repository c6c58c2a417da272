"""Work buffers of the search, reused across calls on maps of the same size.

Allocating and page-faulting a 16M-cell workspace costs more than many searches, so a small
module-level cache keeps the buffers of the most recently used map sizes. A workspace is taken
out of the cache while a search uses it, so concurrent searches never share one.
"""

from __future__ import annotations

import threading
from collections import OrderedDict

import numpy as np

from travnav.planning._kernels import MAX_GEN

MAX_CACHED_SHAPES = 2
_INITIAL_HEAP_ROWS = 4096


class Workspace:
    """``state`` (uint32), ``g`` (float64) per cell and a growable (f, node) heap."""

    def __init__(self, shape: tuple[int, int]) -> None:
        n = int(shape[0]) * int(shape[1])
        self.shape = (int(shape[0]), int(shape[1]))
        self.state = np.zeros(n, dtype=np.uint32)
        self.g = np.empty(n, dtype=np.float64)
        self.heap = np.empty((_INITIAL_HEAP_ROWS, 2), dtype=np.float64)
        self.gen = 0

    def next_gen(self) -> int:
        """Stamp for a new search; clears ``state`` only when the stamps wrap around."""
        self.gen += 1
        if self.gen > MAX_GEN:
            self.state.fill(0)
            self.gen = 1
        return self.gen


_cache: OrderedDict[tuple[int, int], Workspace] = OrderedDict()
_lock = threading.Lock()


def acquire(shape: tuple[int, int]) -> Workspace:
    """A workspace for a map of ``shape`` (rows, cols): the cached one if any, else a new one."""
    with _lock:
        ws = _cache.pop(shape, None)
    return ws if ws is not None else Workspace(shape)


def release(ws: Workspace) -> None:
    """Return ``ws`` to the cache, evicting the least recently used sizes beyond the limit."""
    with _lock:
        _cache[ws.shape] = ws
        _cache.move_to_end(ws.shape)
        while len(_cache) > MAX_CACHED_SHAPES:
            _cache.popitem(last=False)


def cached_shapes() -> list[tuple[int, int]]:
    """Sizes currently cached (least recently used first); for tests and diagnostics."""
    with _lock:
        return list(_cache)


def clear_cache() -> None:
    """Drop every cached workspace (frees their memory)."""
    with _lock:
        _cache.clear()
