"""Planner benchmark: travnav's numba A* against pyastar2d (C++), scikit-image's MCP_Geometric
(Cython Dijkstra) and a plain-Python heapq A*, interleaved on nav2-benchmark-like maps.

Maps: 100 m x 100 m at 0.05 m (2000x2000 cells) with rooms, thin and thick walls, doorways,
clutter and unknown patches, inflated with nav2's inflation (travnav.costmap.inflate), plus a
4000x4000 map built the same way. Queries: 20 random start/goal pairs in the largest connected
free region (fixed seed) plus the corner-to-corner worst case.

Like-for-like comparisons: pyastar2d charges the entered cell's weight, diagonal = straight,
and does not forbid corner cutting, so it is compared with ``PlannerConfig(cost_model=
"pyastar2d")`` on the same weights w(c) = 1 + m*c/252; MCP_Geometric charges
``length * mean(w_from, w_to)``, compared with ``cost_model="skimage"``. The headline time is
travnav's default nav2 model. All optimal methods must agree on cost (checked, reported).

    python benchmarks/planner.py            # full run (several minutes)
    python benchmarks/planner.py --quick    # under a minute
"""

from __future__ import annotations

import argparse
import heapq
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pyastar2d
from scipy import ndimage
from skimage.graph import MCP_Geometric

from travnav.costmap import Costmap2D, inflate
from travnav.planning import PlannerConfig, cell_weights, plan

RES = 0.05
ROBOT_RADIUS = 0.22
SEED = 20240


# ----------------------------------------------------------------------------- maps
def building_map(size: int, seed: int) -> Costmap2D:
    """A building-like static map (0 free, 254 lethal, 255 unknown), then nav2 inflation."""
    rng = np.random.default_rng(seed)
    d = np.zeros((size, size), np.uint8)
    d[:3, :] = d[-3:, :] = d[:, :3] = d[:, -3:] = 254
    room = 200  # 10 m rooms
    for k in range(room, size - 10, room):
        thick = int(rng.choice([2, 2, 6]))  # thin (0.1 m) or thick (0.3 m) walls
        d[k: k + thick, :] = 254
        thick = int(rng.choice([2, 2, 6]))
        d[:, k: k + thick] = 254
    # doorways 0.9-1.6 m wide in every wall segment between two rooms
    n = size // room
    for i in range(n):
        for k in range(room, size - 10, room):
            lo = i * room + 20
            w = int(rng.integers(18, 33))
            pos = int(rng.integers(lo, lo + room - 40 - w))
            d[k - 1: k + 8, pos: pos + w] = 0
            pos = int(rng.integers(lo, lo + room - 40 - w))
            d[pos: pos + w, k - 1: k + 8] = 0
    # clutter: boxes and round things
    for _ in range(size * size // 4000):
        x, y = rng.integers(5, size - 5, 2)
        if rng.random() < 0.5:
            w, h = rng.integers(2, 16, 2)
            d[y: y + h, x: x + w] = 254
        else:
            r = int(rng.integers(2, 8))
            yy, xx = np.ogrid[-r: r + 1, -r: r + 1]
            disk = xx * xx + yy * yy <= r * r
            sub = d[y - r: y + r + 1, x - r: x + r + 1]
            sub[disk[: sub.shape[0], : sub.shape[1]]] = 254
    # unknown patches (unexplored)
    for _ in range(size * size // 400000):
        x, y = rng.integers(0, size - 100, 2)
        w, h = rng.integers(20, 100, 2)
        d[y: y + h, x: x + w] = 255
    return inflate(Costmap2D(d, RES), ROBOT_RADIUS, inflation_radius=0.55,
                   cost_scaling_factor=10.0)


def query_pairs(cm: Costmap2D, n: int, seed: int) -> list[tuple[tuple[int, int], ...]]:
    """n random (start, goal) cell pairs in the largest 4-connected passable region, plus the
    corner-to-corner pair (the free cells nearest two opposite corners)."""
    free = cm.data < 253
    labels, _ = ndimage.label(free)  # 4-connected: connected under every model's graph
    big = np.argmax(np.bincount(labels.ravel())[1:]) + 1
    ys, xs = np.nonzero(labels == big)
    rng = np.random.default_rng(seed)
    pairs = []
    for _ in range(n):
        i, j = rng.integers(0, len(xs), 2)
        pairs.append(((int(xs[i]), int(ys[i])), (int(xs[j]), int(ys[j]))))
    a = int(np.argmin(xs + ys))
    b = int(np.argmax(xs + ys))
    pairs.append(((int(xs[a]), int(ys[a])), (int(xs[b]), int(ys[b]))))
    return pairs


# ----------------------------------------------------------------------------- references
def python_astar(data: np.ndarray, res: float, cfg: PlannerConfig, start, goal) -> float:
    """Plain-Python heapq A* with travnav's nav2 model and corner rule (cost only)."""
    H, W = data.shape
    w = cell_weights(cfg)
    flat = data.ravel().tolist()
    wl = w.tolist()
    g = {}
    closed = bytearray(H * W)
    s = start[1] * W + start[0]
    t = goal[1] * W + goal[0]
    gx, gy = goal
    d2 = math.sqrt(2.0)
    moves = [(1, 0, 1.0), (-1, 0, 1.0), (0, 1, 1.0), (0, -1, 1.0),
             (1, 1, d2), (1, -1, d2), (-1, 1, d2), (-1, -1, d2)]
    g[s] = 0.0
    heap = [(0.0, s)]
    while heap:
        _, n = heapq.heappop(heap)
        if closed[n]:
            continue
        closed[n] = 1
        if n == t:
            return g[n]
        y, x = divmod(n, W)
        gn = g[n]
        for dx, dy, step in moves:
            nx, ny = x + dx, y + dy
            if not (0 <= nx < W and 0 <= ny < H):
                continue
            m = ny * W + nx
            wm = wl[flat[m]]
            if wm < 0 or closed[m]:
                continue
            if dx and dy and wl[flat[y * W + nx]] < 0 and wl[flat[ny * W + x]] < 0:
                continue
            ng = gn + res * step * wm
            if ng < g.get(m, math.inf):
                g[m] = ng
                ax, ay = abs(nx - gx), abs(ny - gy)
                h = res * (max(ax, ay) + (d2 - 1.0) * min(ax, ay))
                heapq.heappush(heap, (ng + h, m))
    return math.inf


def pyastar_weights(cm: Costmap2D, cfg: PlannerConfig) -> np.ndarray:
    w = cell_weights(cfg)
    lut = np.where(w < 0, np.inf, w).astype(np.float32)
    return lut[cm.data]


def mcp_costs(cm: Costmap2D, cfg: PlannerConfig) -> np.ndarray:
    w = cell_weights(cfg)
    return np.where(w < 0, np.inf, w)[cm.data]


def run_pyastar(weights: np.ndarray, res: float, start, goal) -> float:
    path = pyastar2d.astar_path(weights, (start[1], start[0]), (goal[1], goal[0]),
                                allow_diagonal=True)
    if path is None:
        return math.inf
    return float(weights[path[1:, 0], path[1:, 1]].astype(np.float64).sum() * res)


def run_mcp(mcp: MCP_Geometric, res: float, start, goal) -> float:
    """One query on an MCP built once per map (its graph set-up is not search time, as
    pyastar2d's weights and our cost tables are not rebuilt per query either)."""
    cum, _ = mcp.find_costs([(start[1], start[0])], [(goal[1], goal[0])])
    mcp.traceback((goal[1], goal[0]))
    return float(cum[goal[1], goal[0]] * res)


# ----------------------------------------------------------------------------- timing
@dataclass
class Series:
    times: list[float] = field(default_factory=list)
    expansions: list[int] = field(default_factory=list)


def timed(fn: Callable[[], float]) -> tuple[float, float]:
    t0 = time.perf_counter()
    out = fn()
    return (time.perf_counter() - t0) * 1e3, out


def centre(cm: Costmap2D, cell) -> tuple[float, float]:
    return cm.map_to_world(cell[0], cell[1])


def bench_map(name: str, cm: Costmap2D, pairs, reps: int, python_pairs: int) -> dict:
    cfg = PlannerConfig()
    cfg_py = PlannerConfig(cost_model="pyastar2d")
    cfg_sk = PlannerConfig(cost_model="skimage")
    cfg_eps = PlannerConfig(epsilon=1.25)
    wts = pyastar_weights(cm, cfg)
    costs = mcp_costs(cm, cfg)
    t0 = time.perf_counter()
    mcp = MCP_Geometric(costs, fully_connected=True)
    mcp_build_ms = (time.perf_counter() - t0) * 1e3
    series: dict[str, Series] = {k: Series() for k in
                                 ["ours", "ours_pyastar_model", "pyastar2d",
                                  "ours_skimage_model", "skimage_mcp", "ours_eps1.25",
                                  "python_heapq", "ours_for_python"]}
    mismatches: list[str] = []
    eps_cost_ratio: list[float] = []

    def ours(c: PlannerConfig, s, g, key):
        def f():
            r = plan(cm, centre(cm, s), centre(cm, g), c)
            series[key].expansions.append(r.expansions)
            return r.cost if r.found else math.inf
        return f

    for qi, (s, g) in enumerate(pairs):
        jobs: list[tuple[str, Callable[[], float]]] = [
            ("ours", ours(cfg, s, g, "ours")),
            ("ours_pyastar_model", ours(cfg_py, s, g, "ours_pyastar_model")),
            ("pyastar2d", lambda s=s, g=g: run_pyastar(wts, RES, s, g)),
            ("ours_skimage_model", ours(cfg_sk, s, g, "ours_skimage_model")),
            ("skimage_mcp", lambda s=s, g=g: run_mcp(mcp, RES, s, g)),
            ("ours_eps1.25", ours(cfg_eps, s, g, "ours_eps1.25")),
        ]
        per: dict[str, list[float]] = {k: [] for k, _ in jobs}
        result: dict[str, float] = {}
        for rep in range(reps):
            rot = (qi + rep) % len(jobs)  # interleave, rotating the order every round
            for key, fn in jobs[rot:] + jobs[:rot]:
                ms, out = timed(fn)
                per[key].append(ms)
                result[key] = out
                if key.startswith("ours") and rep:
                    series[key].expansions.pop()  # one expansion count per query
        for key, ts in per.items():
            series[key].times.append(min(ts))
        checks = [("ours", "ours_eps1.25", None), ("ours_pyastar_model", "pyastar2d", 1e-6),
                  ("ours_skimage_model", "skimage_mcp", 1e-9)]
        for a, b, tol in checks:
            if tol is None:
                eps_cost_ratio.append(result[b] / result[a] if result[a] > 0 else 1.0)
                if result[b] > 1.25 * result[a] * (1 + 1e-9):
                    mismatches.append(f"{name} q{qi}: epsilon bound broken")
            elif not math.isclose(result[a], result[b], rel_tol=tol, abs_tol=1e-9):
                mismatches.append(f"{name} q{qi}: {a} {result[a]:.9f} != {b} {result[b]:.9f}")
        if qi < python_pairs:
            ms, ref = timed(lambda s=s, g=g: python_astar(cm.data, RES, cfg, s, g))
            series["python_heapq"].times.append(ms)
            ms2, out = timed(ours(cfg, s, g, "ours_for_python"))
            series["ours_for_python"].times.append(ms2)
            if not math.isclose(ref, out, rel_tol=1e-9):
                mismatches.append(f"{name} q{qi}: python {ref:.9f} != ours {out:.9f}")
    return {"series": series, "mismatches": mismatches, "eps_cost_ratio": eps_cost_ratio,
            "mcp_build_ms": mcp_build_ms}


def report(name: str, res: dict) -> tuple[float, float, float]:
    s = res["series"]
    print(f"\n== {name}: {len(s['ours'].times)} queries (min of repeats per query)")
    print(f"{'method':22s} {'median ms':>10s} {'min':>9s} {'max':>9s} {'med exp':>10s} "
          f"{'ns/exp':>8s}")
    for key, ser in s.items():
        if not ser.times:
            continue
        med = statistics.median(ser.times)
        exp = statistics.median(ser.expansions) if ser.expansions else None
        nsx = ""
        if ser.expansions:
            nsx = f"{statistics.median(t * 1e6 / max(e, 1) for t, e in zip(ser.times, ser.expansions, strict=True)):8.0f}"  # noqa: E501
        exp_s = f"{exp:10.0f}" if exp is not None else f"{'-':>10s}"
        print(f"{key:22s} {med:10.2f} {min(ser.times):9.2f} {max(ser.times):9.2f} {exp_s} {nsx}")

    def ratio(a: str, b: str) -> float:
        return statistics.median(s[a].times) / statistics.median(s[b].times)

    r_py = ratio("ours_pyastar_model", "pyastar2d")
    r_sk = ratio("ours_skimage_model", "skimage_mcp")
    print(f"ratio ours/pyastar2d (pyastar2d model)     {r_py:.3f}")
    print(f"ratio ours/skimage MCP (MCP_Geometric model) {r_sk:.3f} "
          f"(MCP graph built once per map, {res['mcp_build_ms']:.0f} ms, not timed per query)")
    print(f"ratio ours nav2 model / pyastar2d          {ratio('ours', 'pyastar2d'):.3f}")
    if s["python_heapq"].times:
        print(f"ratio plain-Python heapq / ours (same queries) "
              f"{ratio('python_heapq', 'ours_for_python'):.1f}x slower")
    e0 = statistics.median(s["ours"].expansions)
    e1 = statistics.median(s["ours_eps1.25"].expansions)
    cr = statistics.median(res["eps_cost_ratio"])
    print(f"epsilon 1.25: median expansions {e0:.0f} -> {e1:.0f} ({e0 / max(e1, 1):.2f}x fewer), "
          f"median cost +{(cr - 1) * 100:.1f}%, max +{(max(res['eps_cost_ratio']) - 1) * 100:.1f}%")
    if res["mismatches"]:
        print("COST MISMATCHES:")
        for m in res["mismatches"]:
            print("  ", m)
    else:
        print("all optimal methods agree on cost")
    return statistics.median(s["ours"].times), r_py, r_sk


def jit_times() -> None:
    """Import + first plan() in a fresh process, with an empty and then a warm numba cache."""
    code = ("import time; t=time.perf_counter();"
            "import numpy as np; from travnav.costmap import Costmap2D;"
            "from travnav.planning import plan, PlannerConfig;"
            "cm=Costmap2D(np.zeros((50,50),np.uint8),0.05);"
            "plan(cm,(0.1,0.1),(2.4,2.4),PlannerConfig(smooth=True));"
            "print(time.perf_counter()-t)")
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, NUMBA_CACHE_DIR=tmp)
        out = []
        for _ in range(2):
            r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                               text=True, check=True)
            out.append(float(r.stdout.strip()))
    print(f"JIT: import + first plan (with smoothing) in a fresh process: {out[0]:.2f} s with an "
          f"empty numba cache, {out[1]:.2f} s with the cache warm")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer queries, no 4000x4000 map")
    args = ap.parse_args()
    if not args.quick:
        jit_times()
    plan(Costmap2D(np.zeros((8, 8), np.uint8), RES), (0.01, 0.01), (0.3, 0.3))  # warm JIT
    n_pairs, reps, py_pairs = (8, 1, 0) if args.quick else (20, 3, 3)
    t0 = time.perf_counter()
    cm = building_map(2000, SEED)
    print(f"2000x2000 map built and inflated in {time.perf_counter() - t0:.1f} s "
          f"({np.mean(cm.data >= 253) * 100:.0f}% blocked, {np.mean(cm.data == 255) * 100:.1f}% "
          "unknown)")
    pairs = query_pairs(cm, n_pairs, SEED)
    if args.quick:  # the plain-Python reference only where it finishes fast: a small map
        small = building_map(400, SEED + 1)
        report("400x400 (python reference)",
               bench_map("400", small, query_pairs(small, 3, SEED), 1, 3))
    res2000 = bench_map("2000", cm, pairs, reps, py_pairs)
    med, r_py, r_sk = report("2000x2000", res2000)
    if not args.quick:
        cm4 = building_map(4000, SEED + 2)
        report("4000x4000", bench_map("4000", cm4, query_pairs(cm4, 10, SEED), 2, 0))
    print(f"planner: 2000x2000 median {med:.1f} ms, ratio vs pyastar2d {r_py:.2f}, "
          f"vs skimage MCP {r_sk:.2f}")


if __name__ == "__main__":
    main()
