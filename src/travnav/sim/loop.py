"""The closed navigation loop in simulation (the paper's Algorithm 1): sense, process, plan,
move.

The parse and the detector are given (built by ``get_parser`` / ``get_detector``, see
:func:`sim_detector`); each step the simulator publishes its sensors as ROS messages
(:mod:`travnav.sim.sensors`), the same :class:`~travnav.io.assemble.FrameAssembler` a bag replay
uses turns them into a :class:`~travnav.frames.Frame`, the :class:`~travnav.navigator.Navigator`
folds it into the costmap and replans, and a speed-limited follower moves along the plan,
until the robot is within the goal tolerance or the step budget ends.
When no path exists the robot turns in place through one full circle (in turns within its yaw
rate limit, see :func:`look_turns`) to look for the landmarks it was told about before it gives
up; it never moves into unknown or lethal cells.

Collisions are checked against solid footprints (walls and solid objects) with the robot's
radius; passing a soft object is allowed. A collision stops the robot where its bumper
touched, as a real bumper would: the contact goes to the navigator (its contact layer marks
the touched cells LETHAL), the robot backs off a little and replans, and the run counts the
collision (``success`` is then false even if the goal is reached later). Other metrics are
ground truth from the scenario, never fed back to the navigator.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Protocol

import numpy as np
from scipy.spatial import cKDTree

from travnav.costmap import Costmap2D, CostmapConfig, LayeredCostmap
from travnav.costmap.cost_values import INSCRIBED_INFLATED_OBSTACLE, LETHAL_OBSTACLE
from travnav.costmap.grid import world_to_cells
from travnav.errors import InputError
from travnav.instruction import parse_instruction
from travnav.instruction.types import ParseResult
from travnav.io.assemble import FrameAssembler
from travnav.names import normalise
from travnav.navigator import FrameResult, Navigator
from travnav.perception import get_detector
from travnav.perception.sim_detector import CatalogueEntry, DetectorNoise
from travnav.perception.types import Detection, Detector
from travnav.planning import NoPath, Path, PlannerConfig, plan
from travnav.segmentation import SegmentationOptions
from travnav.sim.scenario import Scenario
from travnav.sim.sensors import SensorMessages, SimSensors
from travnav.sim.shapes import Footprint, min_distance, robot_footprints
from travnav.sim.static_map import solid_mask, static_map_for
from travnav.sim.world import SimWorld

MODES = ("baseline", "action_aware")


@dataclass
class Snapshot:
    """One frame kept for the figures."""

    rgb: np.ndarray
    detections: list[Detection]
    points_world: np.ndarray
    traversable: np.ndarray
    pose: tuple[float, float, float]


@dataclass
class RunResult:
    """One run of one mode. :meth:`report` gives the report.json record."""

    mode: str
    path_found: bool = False
    reached_goal: bool = False
    collisions: int = 0
    path_length_m: float | None = None
    steps: int = 0
    min_clearance_m: float | None = None
    cleared_solid_cells: int = 0
    wall_time_s: float = 0.0
    gave_up: str | None = None
    contacts: list[dict] = field(default_factory=list)
    recoveries: list[str] = field(default_factory=list)
    trajectory: list[tuple[float, float, float]] = field(default_factory=list)
    first_plan: np.ndarray | None = None
    last_plan: np.ndarray | None = None
    snapshot: Snapshot | None = None
    final_costmap: Costmap2D | None = None
    final_cleared: np.ndarray | None = None
    final_plan: Path | NoPath | None = None
    final_pose: tuple[float, float, float] | None = None
    stage_ms: dict[str, float] = field(default_factory=dict)

    @property
    def success(self) -> bool:
        """Reached the goal without touching anything solid (a bump fails the episode)."""
        return self.reached_goal and self.collisions == 0

    def report(self) -> dict:
        length = None if self.path_length_m is None else round(self.path_length_m, 3)
        return {"path_found": self.path_found, "reached_goal": self.reached_goal,
                "success": self.success, "collisions": int(self.collisions),
                "contacts": self.contacts, "gave_up": self.gave_up,
                "recoveries": len(self.recoveries),
                "driven_path": [[round(x, 3), round(y, 3)] for x, y, _ in self.trajectory],
                "path_length_m": length,
                "steps": int(self.steps),
                "min_clearance_m": (None if self.min_clearance_m is None
                                    else round(self.min_clearance_m, 3)),
                "cleared_solid_cells": int(self.cleared_solid_cells),
                "wall_time_s": round(self.wall_time_s, 3)}


def parse_instruction_text(text: str, backend: str = "rules") -> ParseResult:
    """Parse once with the instruction stage (its ``rules`` backend by default)."""
    return parse_instruction(text, backend=backend)


def sim_detector(sc: Scenario, noise: DetectorNoise | None = None,
                 masks: bool = False) -> Detector:
    """The simulated detector for ``sc``'s objects, through the detector factory: boxes only
    with scores spread as Grounding DINO's (its default noise), as a real detector gives
    them; ``masks=True`` adds each object's pixel mask (what a promptable segmenter adds)."""
    catalogue = [CatalogueEntry(o.name, o.aliases) for o in sc.objects]
    return get_detector("sim", catalogue=catalogue, noise=noise, masks=masks)


class Recorder(Protocol):
    """Receives what the loop publishes (e.g. :class:`travnav.sim.record.SimRecorder`)."""

    def start(self, sensors: SimSensors, parse: ParseResult, goal: tuple[float, float]) -> None:
        ...

    def step(self, messages: SensorMessages, detections: list[Detection]) -> None: ...


def costmap_config(sc: Scenario, action_aware: bool) -> CostmapConfig:
    """The scenario's costmap settings; obstacle heights admit the 2D LiDAR's plane; the
    footprint is padded by half a map cell's diagonal (the centre of a lethal cell may lie
    that much farther than the face that made it lethal)."""
    cm = sc.costmap
    lid = sc.sensors.lidar
    return CostmapConfig(robot_radius=sc.robot.radius,
                         footprint_padding=0.5 * math.sqrt(2.0) * sc.map.resolution,
                         inflation_radius=cm.inflation_radius,
                         cost_scaling_factor=cm.cost_scaling_factor,
                         obstacle_min_range=lid.min_range,
                         obstacle_max_range=cm.obstacle_max_range,
                         raytrace_max_range=cm.raytrace_max_range,
                         min_obstacle_height=min(0.0, lid.height - 0.05),
                         max_obstacle_height=max(2.0, lid.height + 0.05),
                         traversable_depth_m=cm.traversable_depth_m, action_aware=action_aware)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


BACK_OFF_M = 0.2
"""How far the robot reverses after a bump before it replans: far enough that the contact
arc it marked (half a cell beyond its rim) leaves the padded inscribed radius
(``costmap_config``) also beside it."""
BUMPER_HALF_ANGLE = math.radians(90)
"""The bumper arc that reports a contact: the front half of the robot's rim (a side graze
is reported too)."""
APPROACH_M = 1.0
"""Exploring towards a traversable landmark seen, the robot stops this far before it."""
EXPLORE_PATIENCE_STEPS = 10
"""Exploring stops after this many steps in a row without progress (:class:`_Progress`)."""
PROGRESS_M = 0.05
"""Progress while exploring: the plan followed got this much shorter than its best so far."""
MAX_RESETS = 3
"""How many times per exploration a plan lengthened by what was seen counts as progress."""


class _Monitor:
    """Ground-truth collision and clearance bookkeeping along the driven path."""

    def __init__(self, sc: Scenario, avoid: list[int]) -> None:
        fps = robot_footprints(sc)  # what the robot's body can touch (robot.height)
        self.radius = sc.robot.radius
        self.solid: list[Footprint] = [f for f in fps if f.solid]
        self.untraversable = [f for f in fps if f.index >= 0 and (f.solid or f.index in avoid)]
        self.in_contact = False
        self.collisions = 0
        self.min_clearance: float | None = None

    def visit(self, xy: np.ndarray) -> None:
        xy = np.atleast_2d(xy)
        contact = min_distance(self.solid, xy) < self.radius - 1e-9
        for c in contact:
            if c and not self.in_contact:
                self.collisions += 1
            self.in_contact = bool(c)
        if self.untraversable:
            d = float(np.min(min_distance(self.untraversable, xy))) - self.radius
            self.min_clearance = d if self.min_clearance is None else min(self.min_clearance, d)

    def first_contact(self, xy: np.ndarray) -> int | None:
        """Index of the first sample of ``xy`` (N, 2) where the robot touches a solid."""
        if not self.solid:
            return None
        touching = np.flatnonzero(min_distance(self.solid, np.atleast_2d(xy))
                                  < self.radius - 1e-9)
        return int(touching[0]) if touching.size else None

    def touched(self, xy: np.ndarray) -> Footprint:
        """The solid footprint nearest to ``xy`` (what the bumper hit)."""
        d = [float(f.signed_distance(np.atleast_2d(xy))[0]) for f in self.solid]
        return self.solid[int(np.argmin(d))]


def _follow(pose: tuple[float, float, float], path: Path, sc: Scenario, costmap,
            dt: float) -> tuple[tuple[float, float, float], np.ndarray]:
    """One follower step along ``path``: turn towards it and, when roughly facing it, advance
    up to max_speed*dt along the polyline, then align with the direction of travel. The two
    turns share one allowance of max_yaw_rate*dt per step. Returns the new pose and the
    sampled positions passed. Stops short of any cell that is unknown, lethal or inscribed
    now (the costmap always inflates to the robot's radius, so the centre's cost bounds the
    disc)."""
    x, y, yaw = pose
    pts = np.vstack([[x, y], path.waypoints[1:]]) if len(path.waypoints) > 1 else np.array([[x, y]])
    seg = np.diff(pts, axis=0)
    seglen = np.hypot(seg[:, 0], seg[:, 1])
    cum = np.concatenate([[0.0], np.cumsum(seglen)])
    total = float(cum[-1])

    def at(s: float) -> np.ndarray:
        s = min(max(s, 0.0), total)
        i = min(int(np.searchsorted(cum, s, side="right")) - 1, len(seglen) - 1)
        if i < 0 or seglen[i] == 0:
            return pts[min(i + 1, len(pts) - 1)]
        return pts[i] + seg[i] * ((s - cum[i]) / seglen[i])

    if total < 1e-9:
        return pose, np.array([[x, y]])
    look = at(min(0.3, total))
    err = _wrap(math.atan2(look[1] - y, look[0] - x) - yaw)
    max_turn = sc.robot.max_yaw_rate * dt
    first = max(-max_turn, min(max_turn, err))
    yaw = _wrap(yaw + first)
    left = max(0.0, max_turn - abs(first))  # one yaw allowance per step, shared by both turns
    if abs(err) > math.radians(35):
        return (x, y, yaw), np.array([[x, y]])  # turn in place first
    dist = min(sc.robot.max_speed * dt, total)
    samples = [np.array([x, y])]
    n = max(2, int(math.ceil(dist / 0.02)) + 1)
    for s in np.linspace(0.0, dist, n)[1:]:
        q = at(float(s))
        c = costmap.cost_at(float(q[0]), float(q[1]))
        if c >= INSCRIBED_INFLATED_OBSTACLE:  # lethal, inscribed or unknown: never enter
            break
        samples.append(q)
    end = samples[-1]
    if len(samples) > 1:
        d = samples[-1] - samples[-2]
        if np.hypot(*d) > 1e-9:
            heading = math.atan2(d[1], d[0])
            yaw = _wrap(yaw + max(-left, min(left, _wrap(heading - yaw))))
    return (float(end[0]), float(end[1]), yaw), np.array(samples)


def _bumper(nav: Navigator, res: RunResult, mon: _Monitor, sc: Scenario, parse: ParseResult,
            start: tuple[float, float, float] | np.ndarray, new_pose: tuple[float, float, float],
            passed: np.ndarray, costmap: Costmap2D
            ) -> tuple[tuple[float, float, float], np.ndarray]:
    """The bumper on one move from ``start`` along ``passed``: if a sample touches a solid,
    the robot stops before it and reports the contact (:func:`_bump`); if it already
    touches one where it stands, that is reported and it does not move."""
    hit = mon.first_contact(passed) if len(passed) > 0 else None
    if hit is None:
        return new_pose, passed
    if hit == 0:
        here = np.asarray(passed[0], dtype=float)
        yaw = float(new_pose[2])
        ahead = here + 0.02 * np.array([math.cos(yaw), math.sin(yaw)])
        pose, back = _bump(nav, res, mon, sc, parse, np.array([here, ahead]), 1, yaw, costmap)
        return pose, back
    return _bump(nav, res, mon, sc, parse, passed, hit, new_pose[2], costmap)


def _bump(nav: Navigator, res: RunResult, mon: _Monitor, sc: Scenario, parse: ParseResult,
          passed: np.ndarray, hit: int, yaw: float,
          costmap: Costmap2D) -> tuple[tuple[float, float, float], np.ndarray]:
    """The robot's bumper touched a solid at sample ``hit`` of ``passed``: stop at the last
    free sample, report the contact arc to the navigator, back off up to BACK_OFF_M (only
    through free cells, never into another contact) and return the new pose and the samples
    driven. The contact is recorded in ``res.contacts`` with what the bumper touched."""
    stop = passed[hit - 1]
    d = passed[hit] - stop
    heading = math.atan2(d[1], d[0]) if np.hypot(*d) > 1e-12 else yaw
    reach = sc.robot.radius + 0.5 * costmap.resolution
    arc = heading + np.linspace(-BUMPER_HALF_ANGLE, BUMPER_HALF_ANGLE, 13)  # 15 deg apart
    ring = stop + reach * np.stack([np.cos(arc), np.sin(arc)], axis=1)
    contradicted = nav.contact(ring)
    fp = mon.touched(passed[hit])
    name = "wall" if fp.index < 0 else sc.objects[fp.index].name
    declared = fp.index >= 0 and any(
        lm.traversable and CatalogueEntry(sc.objects[fp.index].name,
                                          sc.objects[fp.index].aliases).matches(lm.name)
        for lm in parse.landmarks)
    res.contacts.append({"x": round(float(stop[0]), 3), "y": round(float(stop[1]), 3),
                         "object": name, "declared_traversable": bool(declared),
                         "cleared_before": bool(contradicted)})
    pose, back = _back_up((float(stop[0]), float(stop[1]), yaw), mon, costmap, heading,
                          after_bump=True)
    return pose, np.vstack([passed[:hit], back[1:]])


def recovery_actions(sc: Scenario) -> list[str]:
    """The recovery sequence a run without a path goes through before it gives up (an
    ``explore`` step that cannot make progress is skipped with the rest of its run)."""
    looks, _ = look_turns(sc)
    actions = ["look"] * looks + ["explore"] * sc.sim.max_explore_steps
    if sc.sim.recovery_wait_steps > 0:
        actions += ["back_up"] + ["wait"] * sc.sim.recovery_wait_steps + ["look"] * looks
    return actions


class _Recovery:
    """nav2-style recovery while no path exists: look around (spin through one full circle),
    explore (drive towards what the SLAM map shows beyond what the sensors have seen, while
    that makes progress; arrived before a traversable landmark, first face it and sense for
    ``sim.observe_steps`` of those steps), then, when ``sim.recovery_wait_steps`` > 0, back up
    once, wait that many cycles sensing in place and look around once more; then, up to
    ``sim.recovery_retries`` times while it fits in the budget left, the whole sequence
    again; then give up. A found path starts it over (the loop builds a new one)."""

    def __init__(self, sc: Scenario) -> None:
        self._actions = recovery_actions(sc)
        self._i = 0
        self._step_m = sc.robot.max_speed * sc.sim.dt
        self._progress = _Progress(self._step_m)
        self._retries = sc.sim.recovery_retries
        self._pass_steps = self.rest()  # a whole pass's steps that are not exploring

    def explored(self, kind: str, remaining_m: float) -> None:
        """An exploration step that moved along a plan of ``kind`` with ``remaining_m`` left:
        exploring ends when it is getting nowhere (:class:`_Progress`)."""
        if not self._progress.update(kind, remaining_m):
            self.stop_exploring()

    def next(self, steps_left: int | None = None) -> str | None:
        """The next action; an ``explore`` step only while more than the rest of the
        sequence fits in ``steps_left`` (the run's remaining step budget), so a run with no
        path still gives up before its budget ends."""
        if (steps_left is not None and self._i < len(self._actions)
                and self._actions[self._i] == "explore"
                and steps_left <= self.rest() + 1):
            self.stop_exploring()
        if self._i >= len(self._actions) and self._retries > 0 and (
                steps_left is None or steps_left > self._pass_steps + 1):
            self._retries -= 1  # nav2's RecoveryNode: the sequence once more, from the start
            self._i = 0
            self._progress = _Progress(self._step_m)
        if self._i >= len(self._actions):
            return None
        self._i += 1
        return self._actions[self._i - 1]

    def rest(self) -> int:
        """The actions left in this pass that take a step whatever happens (not exploring)."""
        return sum(1 for a in self._actions[self._i:] if a != "explore")

    def looking(self) -> bool:
        """Is the next action a look (a turn on the spot), not exploring, backing up or
        waiting?"""
        return self._i < len(self._actions) and self._actions[self._i] == "look"

    def stop_exploring(self) -> None:
        """Exploring made no progress: skip the rest of its steps."""
        while self._i < len(self._actions) and self._actions[self._i] == "explore":
            self._i += 1


class _Progress:
    """nav2's progress checker for exploration, on the remaining length of the plan followed
    instead of a movement radius (driving back and forth between two routes moves the robot
    but is no progress). A step makes progress when that plan is PROGRESS_M shorter than the
    best so far of its kind (towards a landmark, or the optimistic plan to the goal), or
    when it is longer than that best by more than a step could explain: what the robot saw
    lengthened it (information; the best restarts there), at most MAX_RESETS times per
    exploration, so two plans taking turns cannot keep it going. Exploring stops after
    EXPLORE_PATIENCE_STEPS steps in a row without progress."""

    def __init__(self, step_m: float) -> None:
        self._step_m = step_m
        self._best: dict[str, float] = {}
        self._stalled = 0
        self._resets = 0

    def update(self, kind: str, remaining: float) -> bool:
        """Record one exploration step; False once patience has run out."""
        best = self._best.get(kind)
        if best is None or remaining < best - PROGRESS_M:
            self._best[kind] = remaining
            self._stalled = 0
        elif remaining > best + self._step_m and self._resets < MAX_RESETS:
            self._best[kind] = remaining
            self._resets += 1
            self._stalled = 0
        else:
            self._stalled += 1
        return self._stalled < EXPLORE_PATIENCE_STEPS


def boxed_hits(fr: FrameResult, names: set[str], min_score: float = 0.0) -> np.ndarray:
    """World xy of the frame's LiDAR hits that project into a box of a detection labelled
    with one of ``names`` (normalised landmark names) and into no other box, judged or not:
    where the camera saw a traversable landmark even when the safety gates left none of its
    points traversable (a curtain seen at a glancing angle, a person standing before it).
    A box of a passable name
    scoring below ``min_score`` (the segmentation's score gate) is ignored. Only an explore
    target: the robot approaches it on the real costmap, nothing is cleared."""
    pr = fr.projection
    inside = np.zeros(len(pr.u), dtype=bool)
    other = np.zeros(len(pr.u), dtype=bool)
    for d in fr.detections:
        box = pr.valid & (np.abs(pr.u - d.cx) <= d.w / 2) & (np.abs(pr.v - d.cy) <= d.h / 2)
        if normalise(d.label) in names:
            if d.score >= min_score:
                inside |= box
        else:
            other |= box  # a chair before the curtain is not the curtain
    return fr.points_world[inside & ~other & fr.hit][:, :2]


def explore_target(pose: tuple[float, float, float], soft_seen: np.ndarray | None,
                   approached: list[np.ndarray]) -> np.ndarray | None:
    """The traversable landmark to explore towards (its hits), or None. Each landmark is
    approached once: when the robot is within APPROACH_M (+ 0.1 m) of one it is recorded in
    ``approached`` and never a target again, nor are hits within 0.5 m of its hits (another
    stretch of the same long curtain, seen from elsewhere), so the approach and the
    optimistic plan cannot take turns pulling the robot back and forth."""
    if soft_seen is None or not len(soft_seen):
        return None
    sample = soft_seen[::max(1, len(soft_seen) // 64)]  # bounded: dense scans stay cheap
    same = any(float(cKDTree(done).query(sample)[0].min()) < 0.5 for done in approached)
    centre = np.median(soft_seen, axis=0)
    if math.dist(pose[:2], centre) <= APPROACH_M + 0.1:
        if not same:
            approached.append(sample)
        return None
    return None if same else soft_seen


@dataclass
class ExploreStep:
    """One exploration step: whether the robot moved (1 cm or a turn), the new pose, the
    samples passed, and the plan it followed (``kind``: "landmark" or "goal", its length in
    metres; None when no plan was found)."""

    moved: bool
    pose: tuple[float, float, float]
    passed: np.ndarray
    kind: str | None = None
    remaining_m: float = math.inf


def _explore(nav: Navigator, layered: LayeredCostmap, pose: tuple[float, float, float],
             goal: tuple[float, float], sc: Scenario, soft_seen: np.ndarray | None = None
             ) -> ExploreStep:
    """One exploration step. When a traversable landmark has been seen (``soft_seen``: the
    world xy of its latest traversable hits) and the robot is farther than APPROACH_M from
    it, drive towards a point APPROACH_M before it on the real costmap: a closer look sees
    more of it (a strip door seen edge-on, a curtain at the end of the sensor's range).
    Otherwise plan on the optimistic map (the SLAM map's unseen obstacles free,
    :meth:`LayeredCostmap.optimistic`). Either way the robot follows one step through the
    real costmap, which stops it short of anything lethal, inscribed or unknown now.
    Tried and not kept (measured on the eval suite): approaching head-on, along the normal
    of the landmark's hits (worse: those hits include whatever else the box holds), and
    marking the map cells that stopped a step along the optimistic plan so the next one goes
    another way, as explore_lite blacklists frontiers (no run changed)."""
    if soft_seen is not None and len(soft_seen):
        target = np.median(soft_seen, axis=0)
        away = target - np.asarray(pose[:2])
        dist = float(np.hypot(*away))
        if dist > APPROACH_M + 0.1:
            near = target - away / dist * APPROACH_M
            found = plan(layered.costmap, pose[:2], (float(near[0]), float(near[1])),
                         replace(nav.planner, goal_tolerance=0.3))
            if found.found:
                new_pose, passed = _follow(pose, found, sc, layered.costmap, sc.sim.dt)
                if _moved(pose, new_pose):
                    return ExploreStep(True, new_pose, passed, "landmark", found.length_m)
    result = plan(layered.optimistic(), pose[:2], goal, nav.planner)
    if not result.found:
        return ExploreStep(False, pose, np.array([pose[:2]]))
    new_pose, passed = _follow(pose, result, sc, layered.costmap, sc.sim.dt)
    return ExploreStep(_moved(pose, new_pose), new_pose, passed, "goal", result.length_m)


OBSERVED = 0.8
"""Observing a landmark ends once this fraction of the cells of its latest hits is cleared
(:func:`seen_cleared`)."""


def seen_cleared(layered: LayeredCostmap, seen: np.ndarray) -> bool:
    """Whether the cells of a landmark's latest hits ``seen`` (world xy: its traversable
    hits, or the hits its boxes held when the gates judged none traversable) are, all but a
    fifth, held free by the action-aware layer, each cell counted once however many hits it
    holds: then looking at it longer gains nothing (and without the layer, as the baseline
    runs, nothing ever does)."""
    if not layered.action_aware:
        return True
    m = layered.costmap
    mx, my, inside = world_to_cells(seen, m.origin_x, m.origin_y, m.resolution, m.size_x,
                                    m.size_y)
    if not inside.any():
        return True
    cells = np.unique(np.stack([my[inside], mx[inside]], axis=1), axis=0)
    return float(layered.cleared[cells[:, 0], cells[:, 1]].mean()) >= OBSERVED


def _face(pose: tuple[float, float, float], target: np.ndarray,
          sc: Scenario) -> tuple[float, float, float]:
    """Turn in place towards ``target`` by at most one cycle's ``max_yaw_rate``."""
    want = math.atan2(float(target[1]) - pose[1], float(target[0]) - pose[0])
    turn = sc.robot.max_yaw_rate * sc.sim.dt
    return pose[0], pose[1], _wrap(pose[2] + max(-turn, min(turn, _wrap(want - pose[2]))))


def _moved(a: tuple[float, float, float], b: tuple[float, float, float]) -> bool:
    """Did a step from pose ``a`` to ``b`` move the robot at least 1 cm or turn it?"""
    return math.dist(a[:2], b[:2]) >= 0.01 or abs(_wrap(b[2] - a[2])) > 1e-3


def _back_up(pose: tuple[float, float, float], mon: _Monitor, costmap: Costmap2D,
             heading: float | None = None, after_bump: bool = False
             ) -> tuple[tuple[float, float, float], np.ndarray]:
    """Reverse up to BACK_OFF_M against ``heading`` (default: the pose's yaw) through cells
    the robot may enter and touching nothing; returns the new pose (yaw kept) and the
    samples passed, the start first. The recovery back-up enters only cells below
    INSCRIBED, as the follower does (backing into the inscribed radius of a wall behind
    would leave the start blocked), unless the robot already stands in such a cell.
    ``after_bump`` allows inscribed cells too (never lethal or unknown ones): right after a
    bump the robot stands inside the padded inscribed radius of the contact it just marked,
    and backing away from it is how it gets out."""
    x, y, yaw = pose
    start = np.array([x, y])
    h = yaw if heading is None else heading
    back = -np.array([math.cos(h), math.sin(h)])
    inside = costmap.cost_at(x, y) >= INSCRIBED_INFLATED_OBSTACLE  # already in a band
    limit = LETHAL_OBSTACLE if after_bump or inside else INSCRIBED_INFLATED_OBSTACLE
    samples = [start]
    for s in np.linspace(0.02, BACK_OFF_M, 5):
        q = start + s * back
        if (mon.first_contact(q[None, :]) is not None
                or costmap.cost_at(float(q[0]), float(q[1])) >= limit):
            break
        samples.append(q)
    end = samples[-1]
    return (float(end[0]), float(end[1]), yaw), np.array(samples)


def look_turns(sc: Scenario, dt: float | None = None) -> tuple[int, float]:
    """The look-around when no path exists: (number of in-place turns, angle of each).

    The turns cover one full circle in equal steps of at most max_yaw_rate*dt: at least
    ``sim.max_look_turns`` of them, more when the yaw-rate limit needs it (0 = never look)."""
    n = sc.sim.max_look_turns
    if n == 0:
        return 0, 0.0
    allowance = sc.robot.max_yaw_rate * (sc.sim.dt if dt is None else dt)
    n = max(n, math.ceil(2 * math.pi / allowance - 1e-9))
    return n, 2 * math.pi / n


def run_scenario(sc: Scenario, mode: str, parse: ParseResult, *, detector: Detector,
                 max_steps: int | None = None,
                 segmentation_options: SegmentationOptions | None = None,
                 on_step: Callable[[int, int], None] | None = None,
                 recorder: Recorder | None = None,
                 costmap: CostmapConfig | None = None) -> RunResult:
    """Run the loop once in ``mode`` ("baseline": action-aware layer off; "action_aware").

    ``detector``: a fresh detector per run (the simulated one keeps a seeded noise stream).
    ``segmentation_options`` default: ``SegmentationOptions()``, the safe rule on boxes (the
    depth gate keeps an unmentioned object standing in front of a traversable one from being
    cleared), using a detection's pixel mask where the detector gives one.
    ``recorder`` receives every step's sensor messages and the detections used.
    ``costmap`` replaces the scenario's costmap settings (its ``action_aware`` flag is set by
    ``mode``).
    """
    if segmentation_options is None:
        segmentation_options = SegmentationOptions(use_masks=True)  # masks only where given
    if mode not in MODES:
        raise InputError(f"run_scenario: mode must be one of {MODES}, got {mode!r}")
    t_start = time.perf_counter()
    res = RunResult(mode=mode)
    budget = max_steps or sc.sim.max_steps
    static = static_map_for(sc)
    aware = mode == "action_aware"
    config = (costmap_config(sc, action_aware=aware) if costmap is None
              else costmap.model_copy(update={"action_aware": aware}))
    layered = LayeredCostmap(static, config)
    solid = solid_mask(sc, static)
    ever_cleared = np.zeros(static.data.shape, dtype=bool)
    avoid = [i for i, o in enumerate(sc.objects)
             if any(CatalogueEntry(o.name, o.aliases).matches(lm.name)
                    for lm in parse.landmarks if not lm.traversable)]
    mon = _Monitor(sc, avoid)
    passable = {normalise(lm.name) for lm in parse.landmarks if lm.traversable}
    nav = Navigator(layered, detector, parse=parse, segmentation=segmentation_options,
                    planner=PlannerConfig(goal_tolerance=sc.goal.tolerance))
    pose = (sc.robot.start.x, sc.robot.start.y, sc.robot.start.yaw)
    goal = (sc.goal.x, sc.goal.y)
    res.trajectory.append(pose)
    mon.visit(np.array(pose[:2]))
    driven = 0.0
    _, look_step = look_turns(sc)
    recovery = _Recovery(sc)
    soft_seen: np.ndarray | None = None  # where a traversable landmark was last seen
    approached: list[np.ndarray] = []  # landmarks explored up to (not approached again)
    observing, observe_at = 0, np.zeros(2)  # cycles left facing the landmark just approached
    observe_cleared = -1  # cells cleared when the last look was taken
    evidence = 0.0  # the action-aware layer's positive evidence, capped at clearing
    dwelt = 0  # frames in a row sensed again from one pose (sim.dwell_steps)
    held, lost = 0, False  # frames held since the path was lost (sim.hold_steps)
    stage_ms: dict[str, float] = {}
    dt_ns = round(sc.sim.dt * 1e9)
    with SimWorld(sc) as world:
        sensors = SimSensors(world)
        assembler = FrameAssembler()
        assembler.tf.add_tf_message(sensors.static_tf(), static=True)
        assembler.set_camera_info(sensors.camera_info(0))
        if recorder is not None:
            recorder.start(sensors, parse, goal)
        for step in range(budget):
            if math.dist(pose[:2], goal) <= sc.goal.tolerance:
                res.reached_goal = True
                break
            res.steps = step + 1
            # sense: scan and image from the same pose, at the same instant
            m = sensors.sense(pose, (step + 1) * dt_ns)
            assembler.tf.add_tf_message(m.tf, static=False)
            frame = assembler.frame(m.scan, m.image)
            observe = getattr(detector, "observe", None)
            if observe is not None:  # the simulated detector reads the renderer's object ids
                observe(frame.image, m.render.object_ids)
            fr = nav.process(frame)  # process
            for k, v in fr.timings_ms.items():
                stage_ms[k] = stage_ms.get(k, 0.0) + v
            if recorder is not None:
                recorder.step(m, fr.detections)
            ever_cleared |= layered.cleared
            gained = False
            if sc.sim.dwell_steps > 0 and layered.action_aware_layer is not None:
                layer = layered.action_aware_layer  # evidence still short of clearing
                now = float(np.clip(layer.score, 0.0, layer.evidence[4]).sum())
                gained = now > evidence + 1e-9 and bool(np.any(fr.hit & fr.traversable))
                evidence = now
            seen = fr.points_world[fr.hit & fr.traversable][:, :2]
            if not len(seen):
                seen = boxed_hits(fr, passable, segmentation_options.min_traversable_score)
            if len(seen):
                soft_seen = seen
            if res.snapshot is None or (fr.traversable.sum() > res.snapshot.traversable.sum()
                                        and step < 3):
                res.snapshot = Snapshot(frame.image, fr.detections, fr.points_world[fr.hit],
                                        fr.traversable[fr.hit], pose)
            nav.clear_footprint(pose[:2])  # where the robot stands is free (nav2's rule)
            t_plan = time.perf_counter()
            result = nav.plan(pose[:2], goal)  # plan
            stage_ms["plan"] = stage_ms.get("plan", 0.0) + (time.perf_counter() - t_plan) * 1e3
            res.final_plan, res.final_pose = result, pose
            if result.found:  # move
                res.path_found = True
                if res.first_plan is None:
                    res.first_plan = result.waypoints.copy()
                res.last_plan = result.waypoints.copy()
                recovery = _Recovery(sc)
                observing = dwelt = held = 0
                lost = True
                new_pose, passed = _follow(pose, result, sc, layered.costmap, sc.sim.dt)
                new_pose, passed = _bumper(nav, res, mon, sc, parse, pose, new_pose, passed,
                                           layered.costmap)
                mon.visit(passed)
                driven += float(np.sum(np.hypot(*np.diff(passed, axis=0).T))) if len(passed) > 1 \
                    else 0.0
                pose = new_pose
            elif (lost and held < sc.sim.hold_steps and aware
                  and budget - step > recovery.rest() + 1):
                held += 1  # the path was just lost: sense again where it was, facing it
                res.recoveries.append("hold")
            elif (gained and dwelt < sc.sim.dwell_steps and aware and recovery.looking()
                  and budget - step > recovery.rest() + 1):  # the rest must still fit
                dwelt += 1  # looking round, this view still adds evidence: sense it again
                res.recoveries.append("dwell")
            else:
                # no path: look, explore, back up, wait, look, give up
                dwelt = 0
                lost = False
                action = recovery.next(budget - step)
                if action is None:
                    res.gave_up = getattr(result, "reason", "no_path")
                    break
                if action == "explore":
                    n_approached = len(approached)
                    target = explore_target(pose, soft_seen, approached)
                    if (len(approached) > n_approached and soft_seen is not None
                            and not seen_cleared(layered, soft_seen)):
                        observing = sc.sim.observe_steps  # arrived before it: look at it first
                        observe_at = np.median(soft_seen, axis=0)
                        observe_cleared = -1  # the first look is always taken
                n_cleared = int(np.count_nonzero(layered.cleared)) if observing > 0 else 0
                if action == "explore" and observing > 0 and (
                        n_cleared <= observe_cleared
                        or (soft_seen is not None and seen_cleared(layered, soft_seen))):
                    observing = 0  # the last look opened nothing more, or it is open
                if action == "explore" and observing > 0:
                    observing -= 1
                    observe_cleared = n_cleared
                    pose = _face(pose, observe_at, sc)
                    action = "observe"
                elif action == "explore":
                    ex = _explore(nav, layered, pose, goal, sc, target)
                    pose, passed = ex.pose, ex.passed
                    if ex.moved and ex.kind is not None:
                        recovery.explored(ex.kind, ex.remaining_m)
                    if not ex.moved:
                        recovery.stop_exploring()
                        action = recovery.next(budget - step)
                        if action is None:
                            res.gave_up = getattr(result, "reason", "no_path")
                            break
                    else:
                        pose, passed = _bumper(nav, res, mon, sc, parse, passed[0], pose,
                                               passed, layered.costmap)
                        mon.visit(passed)
                        driven += float(np.sum(np.hypot(*np.diff(passed, axis=0).T)))
                if action == "look":
                    pose = (pose[0], pose[1], _wrap(pose[2] + look_step))
                elif action == "back_up":
                    pose, passed = _back_up(pose, mon, layered.costmap)
                    mon.visit(passed)
                    driven += float(np.hypot(*(passed[-1] - passed[0])))
                res.recoveries.append(action)
            res.trajectory.append(pose)
            if on_step is not None:
                on_step(step + 1, budget)
        else:
            if math.dist(pose[:2], goal) <= sc.goal.tolerance:
                res.reached_goal = True
    res.collisions = mon.collisions + len(res.contacts)
    res.min_clearance_m = mon.min_clearance
    res.path_length_m = driven if res.path_found else None
    res.cleared_solid_cells = int(np.count_nonzero(ever_cleared & solid))
    res.final_costmap = layered.costmap.copy()
    res.final_cleared = layered.cleared.copy()
    res.stage_ms = {k: round(v, 3) for k, v in stage_ms.items()}
    res.wall_time_s = time.perf_counter() - t_start
    return res


@dataclass
class ScenarioOutcome:
    """Both runs of one scenario; :meth:`report` is report.json."""

    scenario: Scenario
    parse: ParseResult
    runs: dict[str, RunResult]

    def report(self) -> dict:
        return {"scenario": self.scenario.name, "instruction": self.parse.text,
                "landmarks": [lm.to_dict() for lm in self.parse.landmarks],
                "runs": {mode: run.report() for mode, run in self.runs.items()}}


def run_both(sc: Scenario, parse: ParseResult, make_detector: Callable[[], Detector], *,
             max_steps: int | None = None,
             segmentation_options: SegmentationOptions | None = None,
             on_step: Callable[[str, int, int], None] | None = None,
             recorder: Recorder | None = None) -> ScenarioOutcome:
    """Run baseline and action-aware with the same parse, identical sensors and a fresh
    detector each from ``make_detector`` (so both see the same seeded noise). ``recorder``
    records the action-aware run."""
    runs: dict[str, RunResult] = {}
    for mode in MODES:
        cb = None if on_step is None else (lambda i, n, m=mode: on_step(m, i, n))
        runs[mode] = run_scenario(sc, mode, parse, detector=make_detector(), max_steps=max_steps,
                                  segmentation_options=segmentation_options, on_step=cb,
                                  recorder=recorder if mode == "action_aware" else None)
    return ScenarioOutcome(sc, parse, runs)


# Public names for the sim-ros bridge (travnav.ros.sim_bridge), which drives the same follower,
# bumper and ground-truth monitor as this loop; the loop keeps using the private names.
Monitor = _Monitor
follow = _follow
bumper = _bumper
back_up = _back_up
wrap_angle = _wrap
