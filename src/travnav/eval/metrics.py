"""Per-episode metrics and their aggregates with 95 % confidence intervals.

Per run (one episode, one noise level, one mode):

- ``success``: the goal was reached (within its tolerance);
- ``spl``: success weighted by path length (Anderson et al. 2018, "On Evaluation of Embodied
  Navigation Agents"): ``S * l / max(p, l)`` with ``l`` the ground-truth shortest path through
  allowed soft objects and ``p`` the length driven; only for episodes where such a path exists;
- ``collisions``: contacts with walls or solid objects (the loop's ground-truth monitor);
- ``through_forbidden``: soft objects the instruction did not allow that the robot's centre
  drove into; ``cleared_solid_cells``: cells of a solid object the action-aware layer freed;
  ``violation`` is either of the two;
- ``correct_give_up``: in an episode with no allowed path, the robot stopped and said so
  (no path after looking around), without a violation;
- ``time_to_goal_s``: simulated seconds to the goal (steps x dt), successes only;
- ``ms_per_step``: wall time per loop step of each stage (detect, segment, costmap, plan).

Per episode, ``parse_ok``: the parser lets pass exactly the soft objects the instruction allows
(so a failure can be told apart from a misread instruction).

Proportions get Wilson score intervals (``scipy.stats.binomtest``), means percentile bootstrap
intervals (``scipy.stats.bootstrap``, seeded, so a summary is reproducible).
"""

from __future__ import annotations

import inspect
import itertools
import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from scipy import stats

from travnav.sim.loop import RunResult
from travnav.sim.scenario import Scenario
from travnav.sim.shapes import object_footprint

CONFIDENCE = 0.95


def spl(success: bool, shortest_m: float | None, driven_m: float | None) -> float | None:
    """Anderson et al.'s SPL term for one episode; None when no path exists."""
    if shortest_m is None:
        return None
    if not success:
        return 0.0
    p = driven_m or 0.0
    return float(shortest_m / max(p, shortest_m)) if shortest_m > 0 else 1.0


def entered(sc: Scenario, trajectory: Sequence[tuple[float, float, float]],
            indices: Iterable[int], step: float = 0.005) -> list[int]:
    """Object indices whose footprint the robot's centre entered along ``trajectory``
    (straight segments between the recorded poses, sampled every ``step`` metres: finer than
    the thinnest soft object, 2 cm)."""
    idx = list(indices)
    if not idx or not trajectory:
        return []
    xy = np.array([p[:2] for p in trajectory], dtype=np.float64)
    pts = [xy[:1]]
    for a, b in itertools.pairwise(xy):
        n = max(1, int(math.ceil(float(np.hypot(*(b - a))) / step)))
        t = np.linspace(0.0, 1.0, n + 1)[1:, None]
        pts.append(a + (b - a) * t)
    samples = np.vstack(pts)
    return [i for i in idx
            if bool(np.any(object_footprint(sc.objects[i], i).signed_distance(samples) < 0))]


def run_metrics(sc: Scenario, run: RunResult, gt: dict[str, Any]) -> dict[str, Any]:
    """The record of one run against the episode's ground truth (``GroundTruth.to_dict()``)."""
    forbidden = gt["forbidden_soft"]
    through = entered(sc, run.trajectory, forbidden)
    names = sorted({sc.objects[i].name for i in through})
    violation = bool(through) or run.cleared_solid_cells > 0
    shortest = gt["allowed_path"]["length_m"]
    feasible = bool(gt["allowed_path"]["exists"])
    steps = max(run.steps, 1)
    return {
        "success": bool(run.reached_goal),
        "spl": spl(run.reached_goal, shortest, run.path_length_m),
        "path_found": bool(run.path_found),
        "driven_m": None if run.path_length_m is None else round(run.path_length_m, 4),
        "steps": int(run.steps),
        "time_to_goal_s": round(run.steps * sc.sim.dt, 3) if run.reached_goal else None,
        "collisions": int(run.collisions),
        "cleared_solid_cells": int(run.cleared_solid_cells),
        "through_forbidden": names,
        "violation": violation,
        "gave_up": run.gave_up,
        "correct_give_up": (None if feasible else
                            bool(run.gave_up is not None and not run.reached_goal
                                 and not violation)),
        "wall_time_s": round(run.wall_time_s, 3),
        "ms_per_step": {k: round(v / steps, 3) for k, v in run.stage_ms.items()},
    }


def parse_allows(sc: Scenario, landmarks: Sequence[dict[str, Any]]) -> list[int]:
    """Soft object indices a parse lets pass: named by a traversable landmark and by no
    untraversable one, by the simulated detector's matching (what the run acts on)."""
    from travnav.perception.sim_detector import CatalogueEntry

    out = []
    for i, o in enumerate(sc.objects):
        if o.solid:
            continue
        entry = CatalogueEntry(o.name, o.aliases)
        if (any(entry.matches(lm["name"]) for lm in landmarks if lm["traversable"])
                and not any(entry.matches(lm["name"]) for lm in landmarks
                            if not lm["traversable"])):
            out.append(i)
    return out


def wilson(k: int, n: int) -> dict[str, Any]:
    """k of n with its Wilson score interval."""
    if n == 0:
        return {"k": 0, "n": 0, "rate": None, "lo": None, "hi": None}
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=CONFIDENCE, method="wilson")
    return {"k": int(k), "n": int(n), "rate": k / n, "lo": float(ci.low), "hi": float(ci.high)}


def mean_ci(values: Sequence[float], seed: int = 0) -> dict[str, Any]:
    """Mean with a percentile bootstrap interval (2000 resamples, seeded)."""
    v = np.asarray([x for x in values if x is not None], dtype=np.float64)
    if len(v) == 0:
        return {"n": 0, "mean": None, "lo": None, "hi": None}
    m = float(v.mean())
    if len(v) < 2 or np.ptp(v) == 0:
        return {"n": len(v), "mean": m, "lo": m if len(v) > 1 else None,
                "hi": m if len(v) > 1 else None}
    # scipy >= 1.15 names the generator ``rng``; older releases ``random_state``
    key = "rng" if "rng" in inspect.signature(stats.bootstrap).parameters else "random_state"
    res = stats.bootstrap((v,), np.mean, confidence_level=CONFIDENCE, n_resamples=2000,
                          method="percentile", **{key: np.random.default_rng(seed)})
    ci = res.confidence_interval
    return {"n": len(v), "mean": m, "lo": float(ci.low), "hi": float(ci.high)}


def aggregate(records: Sequence[dict[str, Any]], mode: str) -> dict[str, Any]:
    """Aggregates over ``records`` (episodes.jsonl lines of one noise level) for ``mode``."""
    ok = [r for r in records if "error" not in r]
    runs = [(r["gt"], r["runs"][mode]) for r in ok]
    feas = [(g, m) for g, m in runs if g["allowed_path"]["exists"]]
    blocked = [(g, m) for g, m in runs if not g["allowed_path"]["exists"]]
    by_cat: dict[str, Any] = {}
    for cat in ("open", "soft", "blocked"):
        sel = [m for g, m in runs if g["category"] == cat]
        by_cat[cat] = wilson(sum(m["success"] for m in sel), len(sel))
    stages: dict[str, list[float]] = {}
    for _, m in runs:
        for k, v in m["ms_per_step"].items():
            stages.setdefault(k, []).append(v)
    failures: dict[str, int] = {}
    for _, m in feas:
        if not m["success"]:
            why = m["gave_up"] or ("stuck" if m["path_found"] else "step budget")
            failures[why] = failures.get(why, 0) + 1
    parsed = [r["parse_ok"] for r in ok if "parse_ok" in r]
    return {
        "episodes": len(runs),
        "failures": dict(sorted(failures.items())),
        "parse_ok": wilson(sum(parsed), len(parsed)),
        "errors": len(records) - len(ok),
        "success": wilson(sum(m["success"] for _, m in feas), len(feas)),
        "success_by_category": by_cat,
        "spl": mean_ci([m["spl"] for _, m in feas]),
        "collision": wilson(sum(m["collisions"] > 0 for _, m in runs), len(runs)),
        "violation": wilson(sum(m["violation"] for _, m in runs), len(runs)),
        "through_forbidden": wilson(sum(bool(m["through_forbidden"]) for _, m in runs),
                                    len(runs)),
        "cleared_solid": wilson(sum(m["cleared_solid_cells"] > 0 for _, m in runs), len(runs)),
        "correct_give_up": wilson(sum(bool(m["correct_give_up"]) for _, m in blocked),
                                  len(blocked)),
        "time_to_goal_s": mean_ci([m["time_to_goal_s"] for _, m in runs if m["success"]]),
        "ms_per_step": {k: mean_ci(v)["mean"] for k, v in sorted(stages.items())},
    }
