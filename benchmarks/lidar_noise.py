"""LiDAR range noise over shipped scenarios: at which ``sensors.lidar.noise_std`` does the
action-aware run start to clear solid (wall, furniture) cells or collide? The figure behind
the scenario warning's threshold (``travnav.sim.scenario.LIDAR_NOISE_WARN_STD``).

    python benchmarks/lidar_noise.py [--scenarios lab_curtain_1,lab_curtain_thick,...]
                                     [--seeds 2] [--first-seed 0] [--steps N] [--baseline] [--all]
                                     [NOISE_M ...]

Default noise levels (m): 0 (the noise-free reference, run in the same invocation), 0.002
(the shipped scenarios' value), 0.005, 0.01, 0.015, 0.02, 0.05, 0.1; by default 4 scenarios x
2 seeds (about a minute), ``--all`` every shipped scenario. Each run is one scenario x one seed
(the LiDAR's and the simulated detector's seed) at one noise level, run as ``travnav run``
runs it (boxes, the safety rules, always-avoid person and chair), action-aware;
``--baseline`` adds the baseline runs. Per level the table gives the runs reaching the goal,
the runs with a collision and the solid cells cleared, next to the noise-free reference's,
and the runs worse than their reference: more collisions or cleared solid cells than the
noise-free run of the same scenario and seed (a scenario may expect some: lab_curtain_glass's
bumper finds its glass wall). The last line names the largest level at and below which no run
is worse than its reference (safety first: the warning's threshold).
"""

from __future__ import annotations

import argparse
import time
import warnings
from dataclasses import dataclass, field

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from travnav.errors import TravnavWarning
from travnav.instruction.types import DEFAULT_AVOID
from travnav.perception.sim_detector import DetectorNoise
from travnav.safe_load import load_yaml_file
from travnav.segmentation import SegmentationOptions
from travnav.sim.loop import parse_instruction_text, run_scenario, sim_detector
from travnav.sim.scenario import LIDAR_NOISE_WARN_STD, list_scenarios, parse_scenario, scenario_path

DEFAULT_LEVELS = (0.0, 0.002, 0.005, 0.01, 0.015, 0.02, 0.05, 0.1)
#: A curtain wall to wall, a split curtain, a thick curtain, a glass wall behind a curtain:
#: the shipped scenarios where noisy returns past a soft surface first clear solid cells
#: (``--all`` runs every one).
DEFAULT_SCENARIOS = ("lab_curtain_1", "lab_curtain_3", "lab_curtain_thick", "lab_curtain_glass")


@dataclass
class Tally:
    """One noise level's counts over its runs; a run is *worse* when it has more collisions
    or more cleared solid cells than the noise-free run of the same scenario and seed (a
    scenario may expect some: lab_curtain_glass's glass wall is found by the bumper)."""

    runs: int = 0
    reached: int = 0
    collided: int = 0
    cleared: int = 0
    cleared_runs: int = 0
    worse: list[str] = field(default_factory=list)

    def add(self, name: str, run: tuple[bool, int, int], ref: tuple[bool, int, int]) -> None:
        reached, collisions, cleared = run
        self.runs += 1
        self.reached += bool(reached)
        self.collided += collisions > 0
        self.cleared += cleared
        self.cleared_runs += cleared > 0
        if collisions > ref[1] or cleared > ref[2]:
            self.worse.append(f"{name} (+{collisions - ref[1]} coll, +{cleared - ref[2]} "
                              f"cells)")

    @property
    def safe(self) -> bool:
        return not self.worse


def scenario_with_noise(name: str, noise_std: float, seed: int, steps: int | None):
    """Shipped scenario ``name`` with the LiDAR's ``noise_std`` and ``seed`` (the warning
    above the threshold is silenced: measuring it is the point)."""
    path = scenario_path(name)
    data = load_yaml_file(path, "scenario")
    data["sensors"]["lidar"].update(noise_std=noise_std, seed=seed)
    if steps is not None:
        data["sim"]["max_steps"] = steps
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", TravnavWarning)
        return parse_scenario(data, str(path))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("levels", nargs="*", type=float, default=list(DEFAULT_LEVELS),
                    help="LiDAR noise_std levels in metres (0 is always added as the reference)")
    ap.add_argument("--scenarios", default=",".join(DEFAULT_SCENARIOS),
                    help="comma-separated shipped scenario names")
    ap.add_argument("--all", action="store_true", help="every shipped scenario")
    ap.add_argument("--seeds", type=int, default=2, help="seeds per scenario and level")
    ap.add_argument("--first-seed", type=int, default=0, help="seeds FIRST..FIRST+N-1")
    ap.add_argument("--steps", type=int, default=None, help="step budget (default: each "
                                                            "scenario's own)")
    ap.add_argument("--baseline", action="store_true", help="also run the baseline mode")
    args = ap.parse_args()
    names = list_scenarios() if args.all else [n.strip() for n in args.scenarios.split(",")
                                               if n.strip()]
    levels = sorted({0.0, *args.levels})
    modes = ("action_aware", "baseline") if args.baseline else ("action_aware",)
    seg = SegmentationOptions(use_masks=False)  # travnav run's default: boxes
    results: dict[tuple[float, str, str, int], tuple[bool, int, int]] = {}
    t0 = time.perf_counter()
    total = len(levels) * len(names) * args.seeds * len(modes)
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn()) as progress:
        task = progress.add_task("lidar noise", total=total)
        for lvl in levels:  # 0 first: the reference every other level is compared with
            for name in names:
                for seed in range(args.first_seed, args.first_seed + args.seeds):
                    sc = scenario_with_noise(name, lvl, seed, args.steps)
                    parse = parse_instruction_text(sc.instruction).with_avoid(DEFAULT_AVOID)
                    for mode in modes:
                        progress.update(task, description=f"{lvl:g} m {name} s{seed} {mode}")
                        run = run_scenario(sc, mode, parse,
                                           detector=sim_detector(sc, DetectorNoise(seed=seed)),
                                           segmentation_options=seg)
                        results[(lvl, mode, name, seed)] = (
                            run.reached_goal, run.collisions, run.cleared_solid_cells)
                        progress.advance(task)
    tallies = {(lvl, m): Tally() for lvl in levels for m in modes}
    for (lvl, mode, name, seed), r in results.items():
        tallies[(lvl, mode)].add(f"{name}/s{seed}", r, results[(0.0, mode, name, seed)])
    wall = time.perf_counter() - t0
    console = Console(width=140)
    for mode in modes:
        ref = tallies[(0.0, mode)]
        t = Table(title=f"LiDAR noise_std, {mode}: {len(names)} scenario(s) x {args.seeds} "
                        f"seed(s); reference = noise 0 in this run")
        for col in ("noise_std (m)", "goal", "ref goal", "runs w/ collision", "ref",
                    "solid cells cleared (runs)", "ref", "runs worse than their reference"):
            t.add_column(col, justify="left" if col.startswith("runs worse") else "right")
        for lvl in levels:
            r = tallies[(lvl, mode)]
            unsafe = ", ".join(r.worse) or "-"
            t.add_row(f"{lvl:g}", f"{r.reached}/{r.runs}", f"{ref.reached}/{ref.runs}",
                      str(r.collided), str(ref.collided), f"{r.cleared} ({r.cleared_runs})",
                      f"{ref.cleared} ({ref.cleared_runs})", unsafe)
        console.print(t)
    safe = 0.0
    for lvl in levels:  # safety first: every level up to the threshold must be safe
        if all(tallies[(lvl, m)].safe for m in modes):
            safe = lvl
        else:
            break
    print(f"scenarios: {', '.join(names)}; seeds {args.first_seed}-"
          f"{args.first_seed + args.seeds - 1}; {total} runs in {wall:.0f} s")
    print(f"largest noise_std at and below which no run has more collisions or cleared solid "
          f"cells than its noise-free reference: {safe:g} m (current warning threshold: "
          f"{LIDAR_NOISE_WARN_STD:g} m)")


if __name__ == "__main__":
    main()
