"""Map loading: travnav's load_map (header check, integer lookup table) against the reference,
nav2's per-pixel rule in float64 on an RGB copy (travnav's loader before issue 14, which is
what map_server computes), on the same PGM in the same run. Prints time and peak memory
(tracemalloc, numpy's allocations included) side by side and checks the costs are identical.

    python benchmarks/map_load.py [--size 4000] [--repeat 3]
"""

from __future__ import annotations

import argparse
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np
from PIL import Image

from travnav.costmap.grid import Costmap2D
from travnav.costmap.map_io import image_to_occupancy, load_map, occupancy_to_cost, read_map_yaml


def reference_load(yaml_path: Path) -> Costmap2D:
    """nav2's loadMapFromFile rule per pixel in float64 (the pre-issue-14 loader)."""
    meta = read_map_yaml(yaml_path)
    with Image.open(yaml_path.parent / meta.image) as img:
        img.load()
        rgb = np.asarray(img.convert("RGB"), dtype=np.float64)
    occ = image_to_occupancy(rgb.mean(axis=2), None, meta)
    cost = occupancy_to_cost(occ, trinary=True)
    return Costmap2D(cost, meta.resolution, meta.origin[0], meta.origin[1])


def measure(fn, path: Path, repeat: int) -> tuple[float, float, Costmap2D]:
    best = float("inf")
    peak = 0.0
    result = None
    for _ in range(repeat):
        tracemalloc.start()
        t0 = time.perf_counter()
        result = fn(path)
        best = min(best, time.perf_counter() - t0)
        peak = max(peak, tracemalloc.get_traced_memory()[1] / 2**20)
        tracemalloc.stop()
    assert result is not None
    return best, peak, result


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--size", type=int, default=4000, help="map side in cells")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    img = rng.choice(np.array([0, 205, 254], np.uint8), size=(args.size, args.size),
                     p=[0.1, 0.2, 0.7])
    with tempfile.TemporaryDirectory() as d:
        Image.fromarray(img).save(Path(d) / "m.pgm")
        path = Path(d) / "m.yaml"
        path.write_text("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
        t_ref, m_ref, ref = measure(reference_load, path, args.repeat)
        t_new, m_new, new = measure(load_map, path, args.repeat)
    assert np.array_equal(ref.data, new.data), "costs differ from the reference"
    cells = args.size * args.size
    print(f"map {args.size}x{args.size} ({cells / 1e6:.1f} M cells), best of {args.repeat}")
    print(f"{'loader':<36}{'time [s]':>10}{'peak [MiB]':>12}{'B/cell':>8}")
    for name, t, m in (("reference: nav2 rule, float64 RGB", t_ref, m_ref),
                       ("travnav load_map (lookup table)", t_new, m_new)):
        print(f"{name:<36}{t:>10.2f}{m:>12.0f}{m * 2**20 / cells:>8.1f}")
    print("costs identical: yes")


if __name__ == "__main__":
    main()
