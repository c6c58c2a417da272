"""travnav.io.sync: match_nearest against a brute-force greedy reference, ApproximateSync
against match_nearest."""

from __future__ import annotations

import random
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from travnav.errors import InputError
from travnav.io.sync import ApproximateSync, SyncResult, match_nearest


def brute_force(a: list[int], b: list[int], slop: int) -> SyncResult:
    """The greedy definition spelled out: all pairs within slop, smallest key first."""
    edges = sorted((abs(ta - tb), ta, i, tb, j)
                   for i, ta in enumerate(a) for j, tb in enumerate(b) if abs(ta - tb) <= slop)
    used_a: set[int] = set()
    used_b: set[int] = set()
    pairs = []
    for _, _, i, _, j in edges:
        if i not in used_a and j not in used_b:
            used_a.add(i)
            used_b.add(j)
            pairs.append((i, j))
    return SyncResult(sorted(pairs), [i for i in range(len(a)) if i not in used_a],
                      [j for j in range(len(b)) if j not in used_b])


stamps_small = st.lists(st.integers(0, 40), max_size=12)


# ------------------------------------------------------------------------- match_nearest

@settings(max_examples=400, deadline=None)
@given(stamps_small, stamps_small, st.integers(0, 12))
def test_match_nearest_equals_brute_force_unsorted_with_ties(a, b, slop):
    assert match_nearest(a, b, slop) == brute_force(a, b, slop)


@settings(max_examples=200, deadline=None)
@given(stamps_small, stamps_small, st.integers(0, 12))
def test_match_nearest_equals_brute_force_sorted(a, b, slop):
    a, b = sorted(a), sorted(b)
    assert match_nearest(a, b, slop) == brute_force(a, b, slop)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.integers(0, 10**12), max_size=30), st.lists(st.integers(0, 10**12),
                                                                max_size=30),
       st.integers(0, 10**11))
def test_match_nearest_large_values(a, b, slop):
    assert match_nearest(a, b, slop) == brute_force(a, b, slop)


@settings(max_examples=200, deadline=None)
@given(stamps_small, stamps_small, st.integers(0, 12))
def test_match_nearest_invariants(a, b, slop):
    r = match_nearest(a, b, slop)
    ia = [i for i, _ in r.pairs]
    ib = [j for _, j in r.pairs]
    assert ia == sorted(ia) and len(set(ia)) == len(ia) and len(set(ib)) == len(ib)
    assert all(abs(a[i] - b[j]) <= slop for i, j in r.pairs)
    assert sorted(ia + r.unmatched_a) == list(range(len(a)))
    assert sorted(ib + r.unmatched_b) == list(range(len(b)))
    # Maximality: no unmatched a and unmatched b are within slop of each other.
    assert not any(abs(a[i] - b[j]) <= slop for i in r.unmatched_a for j in r.unmatched_b)


def test_match_nearest_simple_cases():
    r = match_nearest([0, 100, 200], [5, 98, 260], 10)
    assert r.pairs == [(0, 0), (1, 1)]
    assert r.unmatched_a == [2] and r.unmatched_b == [2]
    # Greedy takes the tightest pair first: b=10 goes to a=9, so a=0 stays unmatched.
    r = match_nearest([0, 9], [10], 10)
    assert r.pairs == [(1, 0)] and r.unmatched_a == [0]
    # Tie in |dt| (b=5 is 5 from both): the earlier a wins.
    assert match_nearest([0, 10], [5], 5).pairs == [(0, 0)]
    # Tie between two b for one a: the earlier b wins; equal stamps: the lower index.
    assert match_nearest([5], [0, 10], 5).pairs == [(0, 0)]
    assert match_nearest([5], [7, 7], 5).pairs == [(0, 0)]
    assert match_nearest([7, 7], [5], 5).pairs == [(0, 0)]


def test_match_nearest_slop_zero_and_boundary():
    r = match_nearest([1, 2, 3, 3], [3, 2, 5, 3, 3], 0)
    assert r.pairs == [(1, 1), (2, 0), (3, 3)]
    assert r.unmatched_a == [0] and r.unmatched_b == [2, 4]
    assert match_nearest([0], [10], 10).pairs == [(0, 0)]  # |dt| == slop matches
    assert match_nearest([0], [11], 10).pairs == []


def test_match_nearest_empty_streams():
    assert match_nearest([], [], 5) == SyncResult([], [], [])
    assert match_nearest([1, 2], [], 5) == SyncResult([], [0, 1], [])
    assert match_nearest([], [1, 2], 5) == SyncResult([], [], [0, 1])
    assert match_nearest(np.array([], dtype=np.int64), np.array([3]), 1).unmatched_b == [0]


def test_match_nearest_accepts_numpy_and_rejects_bad_input():
    r = match_nearest(np.array([0, 100], dtype=np.int64), np.array([1, 99], dtype=np.uint64),
                      np.int64(2))
    assert r.pairs == [(0, 0), (1, 1)]
    with pytest.raises(InputError, match="slop_ns"):
        match_nearest([0], [0], -1)
    with pytest.raises(InputError, match="slop_ns"):
        match_nearest([0], [0], 1.5)
    with pytest.raises(InputError, match="a_stamps"):
        match_nearest([0.5], [0], 1)
    with pytest.raises(InputError, match="b_stamps"):
        match_nearest([0], [[1, 2]], 1)


def test_match_nearest_scales_to_bags():
    # 10 Hz scans against a 30 Hz camera with jitter and 2 % dropped frames, 2e5 messages.
    rng = np.random.default_rng(3)
    n = 50_000
    scans = (np.arange(n) * 100_000_000 + rng.integers(-2_000_000, 2_000_000, n)).tolist()
    frames = np.arange(3 * n) * 33_333_333 + rng.integers(-1_000_000, 1_000_000, 3 * n)
    frames = frames[rng.random(3 * n) > 0.02].tolist()
    t0 = time.perf_counter()
    r = match_nearest(scans, frames, 16_000_000)
    elapsed = time.perf_counter() - t0
    assert elapsed < 5.0  # about 1 s here; an O(n*m) approach would take hours
    assert len(r.pairs) > 0.97 * n
    assert all(abs(scans[i] - frames[j]) <= 16_000_000 for i, j in r.pairs)


# ------------------------------------------------------------------------ ApproximateSync

def run_online(a, b, slop, queue_size, order_seed):
    """Feed sorted a, b interleaved in a random order (each stream in order); items are
    (stream, index). Returns (pairs from push, pairs from flush, sync, dropped items)."""
    dropped: list[tuple[int, int]] = []
    sync = ApproximateSync(slop, queue_size, on_drop=lambda s, t, item: dropped.append(item))
    rnd = random.Random(order_seed)
    order = [0] * len(a) + [1] * len(b)
    rnd.shuffle(order)
    pos = [0, 0]
    pushed = []
    for s in order:
        i = pos[s]
        pos[s] += 1
        pushed += sync.push(s, (a, b)[s][i], (s, i))
        assert max(sync.pending) <= queue_size
    flushed = sync.flush()
    return pushed, flushed, sync, dropped


def index_pairs(pairs):
    out = []
    for (sa, i), (sb, j) in pairs:
        assert (sa, sb) == (0, 1)
        out.append((i, j))
    return sorted(out)


@settings(max_examples=300, deadline=None)
@given(stamps_small, stamps_small, st.integers(0, 12), st.integers(0, 10**6))
def test_online_equals_match_nearest_without_drops(a, b, slop, seed):
    # Where the definitions agree: stamps non-decreasing per stream (any interleaving of the
    # streams) and a queue that never overflows; then push + flush == match_nearest.
    a, b = sorted(a), sorted(b)
    pushed, flushed, sync, dropped = run_online(a, b, slop, len(a) + len(b) + 1, seed)
    expected = match_nearest(a, b, slop)
    assert index_pairs(pushed + flushed) == expected.pairs
    assert dropped == [] and sync.dropped == [0, 0] and sync.late == [0, 0]
    assert sync.unmatched == [len(expected.unmatched_a), len(expected.unmatched_b)]
    assert sync.pending == (0, 0)


@settings(max_examples=300, deadline=None)
@given(stamps_small, stamps_small, st.integers(0, 12), st.integers(0, 10**6),
       st.integers(1, 4))
def test_online_with_drops_equals_match_nearest_of_kept(a, b, slop, seed, queue_size):
    a, b = sorted(a), sorted(b)
    pushed, flushed, sync, dropped = run_online(a, b, slop, queue_size, seed)
    assert sum(sync.dropped) == len(dropped)
    kept = [[i for i in range(len(x)) if (s, i) not in set(dropped)] for s, x in enumerate((a, b))]
    expected = match_nearest([a[i] for i in kept[0]], [b[j] for j in kept[1]], slop)
    want = sorted((kept[0][i], kept[1][j]) for i, j in expected.pairs)
    assert index_pairs(pushed + flushed) == want


def test_online_emits_only_when_certain():
    sync = ApproximateSync(slop_ns=10)
    assert sync.push(0, 100, "a0") == []
    assert sync.push(1, 103, "b0") == []  # a later a in (100, 106) could suit b0 better
    assert sync.push(0, 105, "a1") == []  # a1-b0 (2) is best, but a b in (103, 107) may come
    assert sync.push(0, 107, "a2") == []  # b has not advanced: still unsure
    assert sync.push(1, 111, "b1") == [("a1", "b0")]  # b passed 105 + 2, a passed 103 + 2
    # a0 has no b left within slop and b passed 100 + 10: it can never match.
    assert sync.unmatched == [1, 0]
    assert sync.pending == (1, 1)  # a2-b1 (4) waits for a to pass 111 + 4
    assert sync.push(0, 116, "a3") == [("a2", "b1")]  # a3 is farther from b1 than a2
    assert sync.flush() == []
    assert sync.unmatched == [2, 0]


def test_online_live_rates_emit_promptly_and_keep_queues_short():
    rng = np.random.default_rng(7)
    slop = 16_000_000
    scans = np.arange(200) * 100_000_000 + rng.integers(-2_000_000, 2_000_000, 200)
    frames = np.arange(600) * 33_333_333 + rng.integers(-1_000_000, 1_000_000, 600)
    events = sorted([(int(t), 0, i) for i, t in enumerate(scans)]
                    + [(int(t), 1, j) for j, t in enumerate(frames)])
    sync = ApproximateSync(slop, queue_size=8)
    pairs, worst = [], 0
    for t, s, i in events:
        pairs += sync.push(s, t, i)
        worst = max(worst, *sync.pending)
    pairs += sync.flush()
    assert sorted(pairs) == match_nearest(scans, frames, slop).pairs
    assert sync.dropped == [0, 0]
    # A frame after its scan waits for the next scan (a closer one might come): at most
    # about 100 ms of 30 Hz frames are held.
    assert worst <= 4


def test_online_stalled_stream_is_bounded_and_counted():
    dropped = []
    sync = ApproximateSync(slop_ns=5, queue_size=3, on_drop=lambda s, t, x: dropped.append(x))
    for k in range(10):
        assert sync.push(0, k * 100, k) == []
        assert sync.pending[0] <= 3
    assert sync.dropped == [7, 0] and dropped == list(range(7))
    # The camera comes back at 902: a at 700 and 800 become hopeless, 900 pairs with it
    # once stream a has passed 902 + 2.
    assert sync.push(1, 902, "b") == []
    assert sync.unmatched[0] == 2
    assert sync.push(0, 1000, 10) == [(9, "b")]


def test_online_late_message_refused():
    seen = []
    sync = ApproximateSync(slop_ns=5, on_drop=lambda s, t, x: seen.append((s, t, x)))
    sync.push(0, 100, "a")
    assert sync.push(0, 90, "old") == []
    assert sync.late == [1, 0] and seen == [(0, 90, "old")]
    assert sync.push(0, 100, "same stamp is fine") == []
    assert sync.pending == (2, 0)


def test_online_rejects_bad_arguments():
    with pytest.raises(InputError):
        ApproximateSync(-1)
    with pytest.raises(InputError):
        ApproximateSync(5, queue_size=0)
    sync = ApproximateSync(5)
    with pytest.raises(InputError, match="stream"):
        sync.push(2, 0, None)
    with pytest.raises(InputError, match="stamp_ns"):
        sync.push(0, 1.5, None)
