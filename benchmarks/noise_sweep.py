"""Detector noise over the shipped scenarios: how often the action-aware run reaches the goal,
and at what safety cost, for each noise spec (the README's noise figures).

    python benchmarks/noise_sweep.py [--seeds 3] [--steps 60] [SPEC ...]

Default specs: ``jitter=2,miss=0.2,split=0.5`` and the same with ``fp=0.1``. Each run is one
scenario x one seed with the default segmentation (masks + the safety rules).
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from rich.progress import Progress

from travnav.perception.sim_detector import DetectorNoise
from travnav.sim.loop import parse_instruction_text, run_scenario, sim_detector
from travnav.sim.scenario import list_scenarios, load_scenario, scenario_path

DEFAULT_SPECS = ("jitter=2,miss=0.2,split=0.5", "jitter=2,miss=0.2,split=0.5,fp=0.1")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("specs", nargs="*", default=list(DEFAULT_SPECS))
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=60)
    args = ap.parse_args()
    scenarios = [load_scenario(scenario_path(n)) for n in list_scenarios()]
    rows = []
    with Progress() as progress:
        for spec in args.specs:
            base = DetectorNoise.parse(spec)
            task = progress.add_task(spec, total=len(scenarios) * args.seeds)
            reached = collided = cleared_runs = cleared = 0
            failures: dict[str, int] = {}
            for sc in scenarios:
                parse = parse_instruction_text(sc.instruction)
                for seed in range(args.seeds):
                    run = run_scenario(sc, "action_aware", parse,
                                       detector=sim_detector(sc, replace(base, seed=seed)),
                                       max_steps=args.steps)
                    reached += run.reached_goal
                    collided += run.collisions > 0
                    cleared += run.cleared_solid_cells
                    cleared_runs += run.cleared_solid_cells > 0
                    if not run.reached_goal:
                        why = run.gave_up or "step budget"
                        failures[why] = failures.get(why, 0) + 1
                    progress.advance(task)
            n = len(scenarios) * args.seeds
            rows.append((spec, f"{reached}/{n}", collided, f"{cleared} in {cleared_runs} runs",
                         ", ".join(f"{k} {v}" for k, v in sorted(failures.items())) or "-"))
    print(f"{len(scenarios)} scenarios x seeds 0-{args.seeds - 1}, {args.steps} steps, "
          f"action-aware, masks + safety rules")
    print(f"{'noise':40s}{'goal':>8s}{'runs w/ collision':>19s}  {'solid cells cleared':22s}"
          f"  failures")
    for spec, goal, coll, cells, fails in rows:
        print(f"{spec:40s}{goal:>8s}{coll:>19d}  {cells:22s}  {fails}")


if __name__ == "__main__":
    main()
