"""Detector noise over the shipped scenarios: how often the action-aware run reaches the goal,
and at what safety cost, for each noise spec (the README's noise figures).

    python benchmarks/noise_sweep.py [--seeds 3] [--steps 60] [--masks] [--avoid person,chair]
                                     [--depth-gate M] [--trust-margin PX] [--min-score S]
                                     [--paper-evidence] [--thickness M]
                                     [SPEC ...]

Default specs: ``none`` (scores spread as Grounding DINO's, no geometric noise),
``jitter=2,miss=0.2,split=0.5`` and the same with ``fp=0.1``. Each run is one scenario x one
seed, action-aware, with the simulation's defaults (boxes only, as Grounding DINO gives them,
the safety rules, the depth gate, the evidence model) unless ``--masks`` (the detector's
pixel masks), ``--avoid`` (always-avoid prompts added to every parse; the CLI's default is
person,chair), ``--depth-gate`` (metres, 0 = off), ``--paper-evidence`` or the other options
say otherwise.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from rich.progress import Progress

from travnav.perception.sim_detector import DetectorNoise
from travnav.segmentation import SegmentationOptions
from travnav.sim.loop import costmap_config, parse_instruction_text, run_scenario, sim_detector
from travnav.sim.scenario import list_scenarios, load_scenario, scenario_path

DEFAULT_SPECS = ("none", "jitter=2,miss=0.2,split=0.5", "jitter=2,miss=0.2,split=0.5,fp=0.1")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("specs", nargs="*", default=list(DEFAULT_SPECS))
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--masks", action="store_true",
                    help="use the simulated detector's pixel masks (SAM-like)")
    ap.add_argument("--avoid", default="")
    ap.add_argument("--depth-gate", type=float, default=None)
    ap.add_argument("--trust-margin", type=float, default=None,
                    help="px a traversable region shrinks (default: the segmentation default)")
    ap.add_argument("--min-score", type=float, default=None,
                    help="score a traversable detection needs to clear (default likewise)")
    ap.add_argument("--paper-evidence", action="store_true",
                    help="the paper's costmap rule: one frame decides a cell (no evidence over "
                         "time) and no static-map agreement")
    ap.add_argument("--thickness", type=float, default=None,
                    help="traversable_depth_m: how deep behind a traversable hit the mapped "
                         "object is cleared (default: the scenario's)")
    args = ap.parse_args()
    avoid = tuple(n.strip() for n in args.avoid.split(",") if n.strip())
    safety = {k: v for k, v in (("trust_margin_px", args.trust_margin),
                                ("min_traversable_score", args.min_score)) if v is not None}
    if args.depth_gate is not None:
        safety["depth_gate_m"] = args.depth_gate or None
    seg = SegmentationOptions(use_masks=args.masks, **safety)
    scenarios = [load_scenario(scenario_path(n)) for n in list_scenarios()]
    rows = []
    with Progress() as progress:
        for spec in args.specs:
            base = DetectorNoise.parse(spec)
            task = progress.add_task(spec, total=len(scenarios) * args.seeds)
            reached = collided = cleared_runs = cleared = 0
            bad: dict[str, int] = {}
            failures: dict[str, int] = {}
            for sc in scenarios:
                parse = parse_instruction_text(sc.instruction).with_avoid(avoid)
                for seed in range(args.seeds):
                    cm = costmap_config(sc, True)
                    if args.paper_evidence:
                        cm = cm.model_copy(update={**cm.PAPER_EVIDENCE,
                                                   "static_map_agreement": False})
                    if args.thickness is not None:
                        cm = cm.model_copy(update={"traversable_depth_m": args.thickness})
                    run = run_scenario(sc, "action_aware", parse, costmap=cm,
                                       detector=sim_detector(sc, replace(base, seed=seed),
                                                             masks=args.masks),
                                       max_steps=args.steps, segmentation_options=seg)
                    reached += run.reached_goal
                    collided += run.collisions > 0
                    cleared += run.cleared_solid_cells
                    cleared_runs += run.cleared_solid_cells > 0
                    if run.cleared_solid_cells or run.collisions:
                        bad[sc.name] = bad.get(sc.name, 0) + 1
                    if not run.reached_goal:
                        why = run.gave_up or "step budget"
                        failures[why] = failures.get(why, 0) + 1
                    progress.advance(task)
            n = len(scenarios) * args.seeds
            fails = ", ".join(f"{k} {v}" for k, v in sorted(failures.items())) or "-"
            unsafe = ", ".join(f"{k} {v}" for k, v in sorted(bad.items()))
            rows.append((spec, f"{reached}/{n}", collided, f"{cleared} in {cleared_runs} runs",
                         fails + (f"; unsafe runs: {unsafe}" if unsafe else "")))
    print(f"{len(scenarios)} scenarios x seeds 0-{args.seeds - 1}, {args.steps} steps, "
          f"action-aware, {'masks' if args.masks else 'boxes'} + safety rules, avoid "
          f"{list(avoid)}, depth gate {seg.depth_gate_m}, trust margin {seg.trust_margin_px} px, "
          f"min score {seg.min_traversable_score}, "
          f"evidence {'paper' if args.paper_evidence else 'default'}")
    print(f"{'noise':40s}{'goal':>8s}{'runs w/ collision':>19s}  {'solid cells cleared':22s}"
          f"  failures")
    for spec, goal, coll, cells, fails in rows:
        print(f"{spec:40s}{goal:>8s}{coll:>19d}  {cells:22s}  {fails}")


if __name__ == "__main__":
    main()
