"""Bag replay throughput: frames per second of ``travnav bag`` on a recorded run (720-beam
scan + 640x480 rgb8 image + recorded detections per frame), side by side with the time the
same frames take in the live simulation loop, in the same run.

    python benchmarks/bag_replay.py [--steps N] [--scenario NAME]

The recording is made first by the live loop itself (``--record``), so both sides process the
very same frames. Reported per frame (median over frames, and the total):
- live loop: sense (pybullet render + ray cast + messages), process (navigator), plan, move;
- replay, no outputs: read + decode + synchronise + assemble + process;
- replay, with outputs: the same plus writing travnav.mcap (points, detections, costmap at
  1 Hz of bag time, plans) and the final costmap;
- the fixed cost of opening the bag and its index pass (rosbags reads the MCAP summary and
  QoS metadata), which a short recording does not amortise.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from _sensors import benchmark_scenario  # benchmarks/ is on sys.path when run as a script
from travnav.costmap import save_map
from travnav.instruction import get_parser
from travnav.io.bag import BagOptions, BagSource
from travnav.io.replay import ReplayConfig, replay_bag
from travnav.planning import PlannerConfig
from travnav.segmentation import SegmentationOptions
from travnav.sim.loop import costmap_config, parse_instruction_text, run_scenario, sim_detector
from travnav.sim.record import SimRecorder
from travnav.sim.scenario import load_scenario, scenario_path
from travnav.sim.static_map import static_map_for


def _scenario(name: str, steps: int):
    """The shipped scenario with the benchmark's sensors: 720 beams, a 640x480 camera, and
    a step budget."""
    return benchmark_scenario(name, steps)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--scenario", default="hospital_ward")
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    load_scenario(scenario_path(args.scenario))  # a clear error for a wrong name
    sc = _scenario(args.scenario, args.steps)
    parse = parse_instruction_text(sc.instruction)
    seg = SegmentationOptions()
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        bag = tmp_path / "run.mcap"
        # warm-up: numba compiles (or loads its cache) before anything is timed
        run_scenario(sc, "action_aware", parse, detector=sim_detector(sc), max_steps=2,
                     segmentation_options=seg)
        live_s: list[float] = []
        for k in range(args.repeats):
            # uncompressed, as `ros2 bag record` writes by default
            rec = SimRecorder(bag, compression="none") if k == 0 else None
            t0 = time.perf_counter()
            run = run_scenario(sc, "action_aware", parse, detector=sim_detector(sc),
                               segmentation_options=seg, recorder=rec)
            live_s.append(time.perf_counter() - t0)
            if rec is not None:
                rec.close()
        frames = run.steps
        process_ms = sum(v for k, v in run.stage_ms.items() if k != "plan")
        save_map(static_map_for(sc), tmp_path / "map.yaml")
        cfg = ReplayConfig(bag=BagOptions(), costmap=costmap_config(sc, action_aware=True),
                           segmentation=seg,
                           planner=PlannerConfig(goal_tolerance=sc.goal.tolerance),
                           map_yaml=tmp_path / "map.yaml")
        times: dict[str, list[float]] = {"replay": [], "replay + outputs": []}
        used = 0
        for k in range(args.repeats):
            for label, out in (("replay", None), ("replay + outputs", tmp_path / f"out{k}")):
                t0 = time.perf_counter()
                res = replay_bag(bag, cfg, detector=None, parser=get_parser("rules"), out=out)
                times[label].append(time.perf_counter() - t0)
                used = res.summary["frames"]["used"]
        size_mb = bag.stat().st_size / 1e6
        open_s = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            with BagSource(bag, BagOptions()) as src:
                src.scan_index()
            open_s.append(time.perf_counter() - t0)
    print(f"{args.scenario}: {frames} frames of a 720-beam scan + 640x480 rgb8 image + "
          f"recorded detections (recording {size_mb:.1f} MB), best of {args.repeats}")
    print(f"{'':28s}{'total s':>10s}{'ms/frame':>10s}{'frames/s':>10s}")
    rows = [("live loop (sense..move)", min(live_s), frames),
            ("  of which navigator", process_ms / 1e3, frames),
            ("replay, no outputs", min(times["replay"]), used),
            ("replay + MCAP/costmap out", min(times["replay + outputs"]), used),
            ("  of which open + index pass", min(open_s), used)]
    for label, total, n in rows:
        print(f"{label:28s}{total:10.3f}{1e3 * total / n:10.2f}{n / total:10.1f}")
    per_frame = (min(times["replay"]) - min(open_s)) / used
    print(f"replay per frame after the fixed open + index cost: {1e3 * per_frame:.2f} ms "
          f"({1 / per_frame:.0f} frames/s)")
    print(f"replay speed-up over the live loop: {min(live_s) / min(times['replay']):.1f}x "
          f"(no outputs), {min(live_s) / min(times['replay + outputs']):.1f}x (with outputs)")


if __name__ == "__main__":
    main()
