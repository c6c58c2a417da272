"""Scan / image synchronisation in the spirit of message_filters' ApproximateTime.

Both :func:`match_nearest` (offline, a whole bag) and :class:`ApproximateSync` (online, a live
node) compute the same one-to-one matching: pairs ``(a, b)`` with ``|t_a - t_b| <= slop_ns``,
chosen *globally greedily* -- repeatedly take the closest remaining pair, ties broken by the
earlier ``a`` stamp, then the lower ``a`` index, then the earlier ``b`` stamp, then the lower
``b`` index (a strict total order on pairs, so the result is unique).

Why greedy: ApproximateTime emits, among the messages it holds, the set with the smallest time
spread and never uses a message twice; it cannot see the future, so it waits until a set is
known to be the tightest possible. Offline, the whole future is known, and taking the globally
tightest pair first is the same rule applied with full knowledge: every pair is the closest
one available to both its members once tighter pairs are taken. Unlike ApproximateTime the
output may contain two pairs whose order differs between the streams; this needs two messages
of one stream within ``slop`` of each other, i.e. a slop above half the message period, which
is a misconfiguration for sensor streams. ApproximateTime has no hard slop by default; here it
is required, so a dropped camera frame leaves its scan unmatched instead of pairing it with a
frame far away.
"""

from __future__ import annotations

import heapq
from bisect import bisect_left
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from travnav.errors import InputError

__all__ = ["ApproximateSync", "SyncResult", "match_nearest"]


@dataclass(frozen=True)
class SyncResult:
    """Matched index pairs ``(i_a, i_b)`` sorted by ``i_a``, and the unmatched indices."""

    pairs: list[tuple[int, int]]
    unmatched_a: list[int]
    unmatched_b: list[int]


def _stamps(values: Sequence[int], name: str) -> list[int]:
    arr = np.asarray(values)
    if arr.ndim != 1 or (arr.size and arr.dtype.kind not in "iu"):
        raise InputError(f"{name} must be a 1-D sequence of integer nanoseconds, got "
                         f"shape {arr.shape} dtype {arr.dtype}")
    return [int(v) for v in arr.tolist()]


def _slop(slop_ns: int) -> int:
    if isinstance(slop_ns, bool) or not isinstance(slop_ns, int | np.integer) or slop_ns < 0:
        raise InputError(f"slop_ns must be an integer >= 0, got {slop_ns!r}")
    return int(slop_ns)


def match_nearest(a_stamps: Sequence[int], b_stamps: Sequence[int], slop_ns: int) -> SyncResult:
    """Globally greedy one-to-one matching of two stamp lists (see the module docstring).

    O((n + m) log(n + m)): the closest remaining pair is always adjacent in the time-sorted
    merge of the remaining messages, so only adjacent pairs are ever queued. Messages of one
    stream with equal stamps form one group, used lowest index first, which keeps the tie
    rule exact. Stamps need not be sorted.
    """
    ta = _stamps(a_stamps, "a_stamps")
    tb = _stamps(b_stamps, "b_stamps")
    slop = _slop(slop_ns)

    # Groups: (stamp, stream, indices ascending); merged in (stamp, stream) order.
    groups: list[tuple[int, int, list[int]]] = []
    for stream, stamps in ((0, ta), (1, tb)):
        order = sorted(range(len(stamps)), key=stamps.__getitem__)  # stable: index ties
        for i in order:
            if groups and groups[-1][1] == stream and groups[-1][0] == stamps[i]:
                groups[-1][2].append(i)
            else:
                groups.append((stamps[i], stream, [i]))
    groups.sort(key=lambda g: (g[0], g[1]))
    n = len(groups)
    head = [0] * n  # next unused position in each group's index list
    prev = list(range(-1, n - 1))
    nxt = [*range(1, n), -1]
    alive = [True] * n

    def key(g: int, h: int) -> tuple[int, ...] | None:
        """Key of the best pair between adjacent groups g < h, None if same stream/too far."""
        tg, sg, _ = groups[g]
        th, sh, _ = groups[h]
        if sg == sh or th - tg > slop:
            return None
        ga, gb = (g, h) if sg == 0 else (h, g)
        return (abs(th - tg), groups[ga][0], groups[ga][2][head[ga]],
                groups[gb][0], groups[gb][2][head[gb]])

    heap: list[tuple[tuple[int, ...], int, int]] = []

    def push(g: int, h: int) -> None:
        if g >= 0 and h >= 0:
            k = key(g, h)
            if k is not None:
                heapq.heappush(heap, (k, g, h))

    for g in range(n - 1):
        push(g, g + 1)

    pairs: list[tuple[int, int]] = []
    while heap:
        k, g, h = heapq.heappop(heap)
        if not (alive[g] and alive[h] and nxt[g] == h):
            continue
        current = key(g, h)
        if current != k:  # a group's lowest index was used since: re-queue with the real key
            if current is not None:
                heapq.heappush(heap, (current, g, h))
            continue
        pairs.append((k[2], k[4]))
        for x in (g, h):
            head[x] += 1
            if head[x] == len(groups[x][2]):
                alive[x] = False
                p, q = prev[x], nxt[x]
                if p >= 0:
                    nxt[p] = q
                if q >= 0:
                    prev[q] = p
                if p >= 0 and q >= 0 and alive[p] and alive[q]:
                    push(p, q)
        if alive[g] and alive[h]:  # both groups have more messages: their next pair
            push(g, h)
    pairs.sort()
    used_a = {i for i, _ in pairs}
    used_b = {j for _, j in pairs}
    return SyncResult(pairs=pairs,
                      unmatched_a=[i for i in range(len(ta)) if i not in used_a],
                      unmatched_b=[j for j in range(len(tb)) if j not in used_b])


class ApproximateSync:
    """Online two-stream matcher for a live node: ``push`` messages, get matched pairs.

    Stream 0 is ``a``, stream 1 is ``b``; ``push`` returns ``(a_item, b_item)`` tuples. A pair
    is emitted once it is certain: each message is the other's best partner among those held
    (by the module's greedy order), and the other stream has advanced far enough that no later
    message can be closer (``latest_b >= t_a + dt`` and ``latest_a >= t_b + dt``). A message
    with no partner within slop held, whose other stream is past ``stamp + slop``, is discarded
    (``unmatched`` counts it). Each stream's stamps must not decrease; an older message is
    refused (``late`` counts it). A stream holding more than ``queue_size`` undecided messages
    drops its oldest (``dropped`` counts it). ``on_drop(stream, stamp_ns, item)``, if given,
    is called for every refused or dropped message, so a node can log which.

    Equivalence: with non-decreasing stamps per stream, the pairs emitted by ``push`` and a
    final :meth:`flush` are exactly ``match_nearest`` of all messages minus the dropped ones
    (index = arrival order per stream); with nothing dropped, exactly ``match_nearest`` of all.
    """

    def __init__(self, slop_ns: int, queue_size: int = 32,
                 on_drop: Callable[[int, int, Any], object] | None = None) -> None:
        self.slop_ns = _slop(slop_ns)
        if isinstance(queue_size, bool) or not isinstance(queue_size, int) or queue_size < 1:
            raise InputError(f"queue_size must be an integer >= 1, got {queue_size!r}")
        self.queue_size = queue_size
        self.on_drop = on_drop
        #: Per stream: dropped when over ``queue_size``; refused as older than the last stamp;
        #: discarded without a partner (no partner possible any more, or left at ``flush``).
        self.dropped = [0, 0]
        self.late = [0, 0]
        self.unmatched = [0, 0]
        self._latest: list[int | None] = [None, None]
        self._count = [0, 0]  # arrival index per stream
        # Held messages per stream, sorted by (stamp, arrival): stamps, arrival ids, items.
        self._stamps: tuple[list[int], list[int]] = ([], [])
        self._ids: tuple[list[int], list[int]] = ([], [])
        self._items: tuple[list[Any], list[Any]] = ([], [])

    @property
    def pending(self) -> tuple[int, int]:
        """How many messages each stream holds undecided (each at most ``queue_size``)."""
        return len(self._stamps[0]), len(self._stamps[1])

    def push(self, stream: int, stamp_ns: int, item: Any) -> list[tuple[Any, Any]]:
        """Add a message of ``stream`` (0 or 1) and return the pairs that became certain."""
        if stream not in (0, 1) or isinstance(stream, bool):
            raise InputError(f"stream must be 0 or 1, got {stream!r}")
        if isinstance(stamp_ns, bool) or not isinstance(stamp_ns, int | np.integer):
            raise InputError(f"stamp_ns must be integer nanoseconds, got {stamp_ns!r}")
        stamp = int(stamp_ns)
        latest = self._latest[stream]
        if latest is not None and stamp < latest:
            self.late[stream] += 1
            if self.on_drop is not None:
                self.on_drop(stream, stamp, item)
            return []
        self._latest[stream] = stamp
        self._stamps[stream].append(stamp)
        self._ids[stream].append(self._count[stream])
        self._items[stream].append(item)
        self._count[stream] += 1
        out = self._decide(final=False)
        while len(self._stamps[stream]) > self.queue_size:
            old_stamp = self._stamps[stream][0]
            old_item = self._remove(stream, 0)
            self.dropped[stream] += 1
            if self.on_drop is not None:
                self.on_drop(stream, old_stamp, old_item)
            out += self._decide(final=False)
        return out

    def flush(self) -> list[tuple[Any, Any]]:
        """End of input: emit the best pairs among the held messages and forget the rest."""
        out = self._decide(final=True)
        for s in (0, 1):
            self.unmatched[s] += len(self._stamps[s])
            self._stamps[s].clear()
            self._ids[s].clear()
            self._items[s].clear()
        return out

    # ---------------------------------------------------------------------------- internals

    def _remove(self, stream: int, i: int) -> Any:
        del self._stamps[stream][i], self._ids[stream][i]
        return self._items[stream].pop(i)

    def _best(self, stream: int, i: int) -> tuple[int, tuple[int, ...]] | None:
        """Best partner (position, pair key) of held message ``i`` of ``stream``, if any."""
        t = self._stamps[stream][i]
        other = 1 - stream
        stamps = self._stamps[other]
        j = bisect_left(stamps, t)
        candidates = []
        if j < len(stamps):
            candidates.append(j)  # first of its equal-stamp run: lowest arrival
        if j > 0:
            candidates.append(bisect_left(stamps, stamps[j - 1]))
        best = None
        for c in candidates:
            d = abs(stamps[c] - t)
            if d > self.slop_ns:
                continue
            if stream == 0:
                k = (d, t, self._ids[0][i], stamps[c], self._ids[1][c])
            else:
                k = (d, stamps[c], self._ids[0][c], t, self._ids[1][i])
            if best is None or k < best[1]:
                best = (c, k)
        return best

    def _decide(self, *, final: bool) -> list[tuple[Any, Any]]:
        """Emit every certain pair (repeat until none), then discard hopeless messages."""
        out = []
        progress = True
        while progress:
            progress = False
            i = 0
            while i < len(self._stamps[0]):
                best = self._best(0, i)
                if best is not None:
                    j, k = best
                    back = self._best(1, j)
                    assert back is not None
                    d, ta, tb = k[0], k[1], k[3]
                    certain = final
                    if not certain:
                        l0, l1 = self._latest
                        # both streams hold a message, so both have a latest stamp
                        assert l0 is not None and l1 is not None
                        certain = l1 >= ta + d and l0 >= tb + d
                    if back[0] == i and certain:
                        out.append((self._remove(0, i), self._remove(1, j)))
                        progress = True
                        continue
                i += 1
        if not final:
            for s in (0, 1):
                horizon = self._latest[1 - s]
                if horizon is None:
                    continue
                i = 0
                while i < len(self._stamps[s]):
                    if horizon > self._stamps[s][i] + self.slop_ns and self._best(s, i) is None:
                        self._remove(s, i)
                        self.unmatched[s] += 1
                    else:
                        i += 1
        return out
