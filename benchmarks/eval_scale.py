"""Episodes per second of ``travnav eval`` with 1 and 2 workers, side by side with the
reference measured in the same run: the same episodes in this process, one after the other.

    python benchmarks/eval_scale.py [--episodes 12] [--seed 0] [--size default]
                                    [--executors serial,pool,ray]

Each executor runs the same suite (identical results, checked here); the figure is episodes
per second of wall time after the JIT warm-up (each episode = both modes at the default
noise). A second worker only helps when a second core is free: on a shared 2-core machine
the speed-up is what the other load leaves.
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

from travnav.eval.runner import EvalOptions, run_suite


def _strip(records: list[dict]) -> list[dict]:
    return [{**r, "runs": {m: {k: v for k, v in x.items()
                               if k not in ("wall_time_s", "ms_per_step")}
                           for m, x in r["runs"].items()}} for r in records]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=12)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--size", default="default", choices=("small", "default"))
    ap.add_argument("--executors", default="serial,pool,ray")
    args = ap.parse_args()
    opts = EvalOptions(episodes=args.episodes, seed=args.seed, size=args.size)
    runs = []
    for ex in args.executors.split(","):
        for workers in ((1,) if ex == "serial" else (1, 2)):
            if ex == "ray":
                try:
                    import ray  # noqa: F401
                except ImportError:
                    print("ray: not installed (pip install -e '.[eval]'), skipped")
                    break
            with tempfile.TemporaryDirectory() as tmp:
                res = run_suite(opts, Path(tmp), workers=workers, executor=ex)  # type: ignore[arg-type]
            runs.append((ex, workers, res))
            print(f"  {ex:7s} {workers} worker(s): {res.episodes_per_s:.3f} episodes/s "
                  f"({res.wall_s:.1f} s)", flush=True)
    ref = runs[0][2]
    print(f"\n{args.episodes} episodes (seed {args.seed}, size {args.size}), both modes, "
          f"noise none; {os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}")
    print(f"{'executor':10s}{'workers':>8s}{'episodes/s':>12s}{'vs serial':>11s}"
          f"{'same results':>14s}")
    for ex, w, res in runs:
        same = _strip(res.records) == _strip(ref.records)
        print(f"{ex:10s}{w:>8d}{res.episodes_per_s:>12.3f}"
              f"{res.episodes_per_s / ref.episodes_per_s:>10.2f}x{'yes' if same else 'NO':>14s}")


if __name__ == "__main__":
    main()
