"""A seeded procedural generator of scenario files for the benchmark.

Each episode is a floor of two or three rooms, or rooms along a corridor, split by interior
walls with doorways (gaps in the walls). Some doorways are closed by a soft object (curtains of
several shapes and colours, plastic strip doors, artificial grass, hanging drapes) 2-30 cm deep,
at an arbitrary offset from the wall and angle to it, but never through the wall (a body drawn
reaching into one is cut back to end just short of it, as a real curtain hangs in the frame or
in front of the wall; before 2026-12-25 most episodes had soft bodies inside walls); solid
furniture and people stand around as distractors, some right in front of or beside a soft
object but never inside it; some objects were added after the
SLAM map was made (``in_map: false``); some episodes have unknown patches in the static map
(written as a map_server file the scenario points to). Start and goal lie in different rooms.

Everything is drawn from one ``numpy`` generator seeded by (suite seed, episode index), so an
episode does not depend on which worker builds it or in what order. The scenario is built as a
plain mapping and validated by :func:`travnav.sim.scenario.parse_scenario`, so a generated file
passes every whole-file check a hand-written one does; a draw that fails them (a start inside a
chair) is redrawn from the same stream.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import yaml

from travnav.errors import ConfigError, InputError
from travnav.eval.instructions import InstructionPlan, plan_instruction
from travnav.sim.scenario import Scenario, World, parse_scenario
from travnav.sim.shapes import Footprint, wall_footprints

Size = Literal["small", "default"]

#: Soft kinds: name pattern, aliases, shapes, depth range (m), height range (m), colours.
SOFT_KINDS: dict[str, dict[str, Any]] = {
    "curtain": {"name": "{c} curtain", "aliases": ("curtain",),
                "shapes": ("panel", "split", "bent"), "depth": (0.02, 0.12),
                "height": (1.8, 2.2), "textures": ("none", "stripes", "checker"),
                "colours": ("blue", "red", "white", "green", "yellow", "grey")},
    "shower curtain": {"name": "{c} shower curtain", "aliases": ("shower curtain",),
                       "shapes": ("panel", "bent"), "depth": (0.02, 0.05),
                       "height": (1.8, 2.0), "textures": ("none", "checker"),
                       "colours": ("white", "blue", "pink")},
    "strip door": {"name": "{c} plastic strip door", "aliases": ("strip door", "strip curtain"),
                   "shapes": ("strips",), "depth": (0.02, 0.06), "height": (2.0, 2.2),
                   "textures": ("none",), "colours": ("clear", "orange", "grey")},
    "grass": {"name": "{c} artificial grass", "aliases": ("grass", "hedge"),
              "shapes": ("panel",), "depth": (0.10, 0.30), "height": (0.5, 0.9),
              "textures": ("noise",), "colours": ("green", "yellow")},
    "drape": {"name": "{c} drape", "aliases": ("drape", "hanging drape"),
              "shapes": ("panel", "split"), "depth": (0.03, 0.15), "height": (1.9, 2.3),
              "textures": ("none", "stripes", "noise"),
              "colours": ("purple", "brown", "beige", "black")},
}

RGB: dict[str, tuple[float, float, float]] = {
    "blue": (0.15, 0.3, 0.8), "red": (0.8, 0.15, 0.15), "white": (0.95, 0.95, 0.95),
    "green": (0.2, 0.6, 0.25), "yellow": (0.9, 0.8, 0.2), "grey": (0.5, 0.5, 0.5),
    "pink": (0.95, 0.6, 0.7), "clear": (0.8, 0.85, 0.85), "orange": (0.95, 0.55, 0.15),
    "purple": (0.5, 0.2, 0.6), "brown": (0.45, 0.3, 0.15), "beige": (0.85, 0.78, 0.6),
    "black": (0.1, 0.1, 0.1),
}

#: Solid distractors: name, aliases, shape, (l, w, h).
SOLID_KINDS: tuple[tuple[str, tuple[str, ...], str, tuple[float, float, float]], ...] = (
    ("person", ("man", "woman", "nurse", "visitor"), "cylinder", (0.45, 0.45, 1.7)),
    ("chair", ("seat",), "box", (0.45, 0.45, 0.9)),
    ("table", ("desk",), "box", (1.2, 0.7, 0.75)),
    ("cabinet", ("cupboard",), "box", (0.5, 0.45, 1.8)),
    ("bed", ("hospital bed",), "box", (1.9, 0.9, 0.6)),
    ("trolley", ("cart",), "box", (0.6, 0.4, 0.9)),
    ("shelf", ("bookshelf",), "box", (0.9, 0.35, 1.6)),
    ("bench", ("workbench",), "box", (1.4, 0.6, 0.9)),
)

CAMERA = {"fx": 160.0, "fy": 160.0, "cx": 159.5, "cy": 119.5, "width": 320, "height": 240,
          "pose": {"xyz": [0.0, 0.0, 0.32], "rpy": [0.0, 0.0, 0.0]}}
ROBOT_RADIUS = 0.2
WALL_T = 0.1


@dataclass(frozen=True)
class Doorway:
    """A gap in an interior wall: the wall is ``x = coord`` (axis "x") or ``y = coord`` (axis
    "y"); the gap spans [centre - width/2, centre + width/2] along the wall."""

    axis: str
    coord: float
    centre: float
    width: float
    rooms: tuple[int, int]

    def point(self, normal_offset: float = 0.0, along: float = 0.0) -> tuple[float, float]:
        if self.axis == "x":
            return self.coord + normal_offset, self.centre + along
        return self.centre + along, self.coord + normal_offset

    @property
    def tangent_yaw(self) -> float:
        return math.pi / 2 if self.axis == "x" else 0.0


@dataclass
class SoftGroup:
    """One logical soft object (several bodies for a split curtain or a strip door)."""

    name: str
    kind: str
    colour: str
    doorway: int | None
    indices: list[int] = field(default_factory=list)
    depth: float = 0.0
    shape: str = "panel"


@dataclass
class Episode:
    """A generated episode: the scenario mapping (as written to YAML), the validated
    scenario, the instruction's intent, and the generator's bookkeeping."""

    index: int
    data: dict[str, Any]
    scenario: Scenario
    plan: InstructionPlan
    soft: list[SoftGroup]
    rooms: list[tuple[float, float, float, float]]
    doorways: list[Doorway]
    start_room: int
    goal_room: int
    unknown_patches: list[tuple[float, float, float, float]]
    layout: str

    def meta(self) -> dict[str, Any]:
        """What episodes.jsonl keeps of the generator's side (JSON types only)."""
        sx, sy = self.scenario.world.size
        start = (self.scenario.robot.start.x, self.scenario.robot.start.y)
        rng_max = self.scenario.sensors.lidar.max_range
        soft = []
        for g in self.soft:
            objs = [self.scenario.objects[i] for i in g.indices]
            d = min(math.dist(start, (o.pose.x, o.pose.y)) for o in objs)
            soft.append({"name": g.name, "kind": g.kind, "shape": g.shape,
                         "depth_m": round(g.depth, 3), "doorway": g.doorway,
                         "objects": list(g.indices), "in_map": objs[0].in_map,
                         "beyond_sensor_range_at_start": d > rng_max})
        return {"layout": self.layout, "world_size": [sx, sy], "rooms": len(self.rooms),
                "doorways": len(self.doorways), "start_room": self.start_room,
                "goal_room": self.goal_room, "soft": soft,
                "not_in_map": [o.name for o in self.scenario.objects if not o.in_map],
                "unknown_patches": len(self.unknown_patches),
                "instruction_intent": self.plan.to_dict()}


def episode_rng(seed: int, index: int, stream: int = 0) -> np.random.Generator:
    """The generator for episode ``index`` of suite ``seed`` (``stream`` separates uses)."""
    if seed < 0 or index < 0:
        raise InputError(f"seed and episode index must be >= 0, got seed={seed}, index={index}")
    return np.random.default_rng(np.random.SeedSequence([seed, index, stream]))


def derived_seed(seed: int, index: int, stream: int) -> int:
    """A non-negative 31-bit integer seed derived from (seed, index, stream)."""
    return int(np.random.SeedSequence([seed, index, stream]).generate_state(1)[0] % (2**31))


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _r(v: float) -> float:
    return round(float(v), 4)


def _layout(rng: np.random.Generator, size: Size) -> tuple[
        str, float, float, list[tuple[float, float, float, float]], list[Doorway],
        list[dict[str, Any]]]:
    """(layout name, size_x, size_y, rooms, doorways, wall mappings)."""
    small = size == "small"
    kinds = ("two_rooms",) if small else ("two_rooms", "three_rooms", "corridor")
    kind = str(rng.choice(kinds))
    if small:
        sx, sy = _u(rng, 5.0, 6.5), _u(rng, 3.5, 4.5)
    else:
        sx, sy = _u(rng, 7.0, 10.0), _u(rng, 5.0, 7.0)
    rooms: list[tuple[float, float, float, float]] = []
    doors: list[Doorway] = []
    walls: list[tuple[str, float, float, float, list[Doorway]]] = []  # axis, coord, lo, hi

    def door(axis: str, coord: float, lo: float, hi: float, a: int, b: int) -> Doorway:
        w = _u(rng, 0.8, 1.2)
        c = _u(rng, lo + 0.3 + w / 2, hi - 0.3 - w / 2)
        d = Doorway(axis, _r(coord), _r(c), _r(w), (a, b))
        doors.append(d)
        return d

    if kind == "two_rooms":
        a = _u(rng, 0.4, 0.6) * sx
        rooms = [(0.0, 0.0, a, sy), (a, 0.0, sx, sy)]
        n = 1 if small or rng.random() < 0.5 else 2
        ds: list[Doorway] = []
        if n == 1:
            ds.append(door("x", a, 0.0, sy, 0, 1))
        else:
            ds.append(door("x", a, 0.0, sy / 2, 0, 1))
            ds.append(door("x", a, sy / 2, sy, 0, 1))
        walls.append(("x", a, 0.0, sy, ds))
    elif kind == "three_rooms":
        a = _u(rng, 0.35, 0.55) * sx
        b = _u(rng, 0.4, 0.6) * sy
        rooms = [(0.0, 0.0, a, sy), (a, 0.0, sx, b), (a, b, sx, sy)]
        d1 = door("x", a, 0.0, b, 0, 1)
        d2 = door("x", a, b, sy, 0, 2) if rng.random() < 0.5 else None
        walls.append(("x", a, 0.0, sy, [d for d in (d1, d2) if d is not None]))
        d3 = door("y", b, a, sx, 1, 2)
        walls.append(("y", b, a, sx, [d3]))
    else:  # corridor along the bottom, rooms above it
        c = _u(rng, 1.3, 1.8)
        n_rooms = 2 if sx < 8.5 else 3
        xs = [0.0] + [sx * (k + 1) / n_rooms + _u(rng, -0.4, 0.4) for k in range(n_rooms - 1)]
        xs.append(sx)
        rooms = [(0.0, 0.0, sx, c)] + [(xs[k], c, xs[k + 1], sy) for k in range(n_rooms)]
        hd = [door("y", c, xs[k], xs[k + 1], 0, k + 1) for k in range(n_rooms)]
        walls.append(("y", c, 0.0, sx, hd))
        for k in range(1, n_rooms):
            vd = [door("x", xs[k], c, sy, k, k + 1)] if rng.random() < 0.3 else []
            walls.append(("x", xs[k], c, sy, vd))
    wall_maps = []
    for axis, coord, lo, hi, ds in walls:
        cuts = sorted((d.centre - d.width / 2, d.centre + d.width / 2) for d in ds)
        s = lo
        for g0, g1 in [*cuts, (hi, hi)]:
            if g0 - s > 1e-6:
                p0 = (coord, s) if axis == "x" else (s, coord)
                p1 = (coord, g0) if axis == "x" else (g0, coord)
                wall_maps.append({"start": [_r(p0[0]), _r(p0[1])], "end": [_r(p1[0]), _r(p1[1])],
                                  "thickness": WALL_T})
            s = g1
    return kind, _r(sx), _r(sy), rooms, doors, wall_maps


def _box(name: str, aliases: tuple[str, ...], x: float, y: float, yaw: float, length: float,
         w: float, h: float, colour: str | tuple[float, float, float], texture: str = "none",
         solid: bool = True, in_map: bool = True, shape: str = "box") -> dict[str, Any]:
    rgb = RGB[colour] if isinstance(colour, str) else colour
    size: dict[str, float] = {"l": _r(length), "h": _r(h)}
    if shape == "box":
        size["w"] = _r(w)
    obj: dict[str, Any] = {"name": name, "aliases": list(aliases), "shape": shape,
                           "pose": {"x": _r(x), "y": _r(y), "yaw": _r(yaw)}, "size": size,
                           "colour": [*map(_r, rgb), 1.0], "texture": texture, "solid": solid}
    if not in_map:
        obj["in_map"] = False
    return obj


def _rgb(rng: np.random.Generator) -> tuple[float, float, float]:
    r, g, b = (float(v) for v in rng.uniform(0.2, 0.9, 3))
    return r, g, b


WALL_CLEARANCE = 0.01  # a trimmed soft body ends this far short of the wall it reached into
_STEP = 0.005  # sampling step along and across a body when trimming it


def _samples(x: float, y: float, yaw: float, length: float,
             depth: float) -> tuple[np.ndarray, np.ndarray]:
    """Points every ``_STEP`` over a rectangle: (their coordinate along ``yaw``, (N, 2) xy)."""
    u = np.linspace(-length / 2, length / 2, int(math.ceil(length / _STEP)) + 1)
    v = np.linspace(-depth / 2, depth / 2, max(3, int(math.ceil(depth / _STEP)) + 1))
    uu, vv = np.meshgrid(u, v)
    c, s = math.cos(yaw), math.sin(yaw)
    return uu.ravel(), np.c_[(x + c * uu - s * vv).ravel(), (y + s * uu + c * vv).ravel()]


def _overlaps(obj: dict[str, Any], others: list[Footprint]) -> bool:
    """Whether scenario object ``obj`` (a mapping, a cylinder by its bounding square) reaches
    into any of ``others``."""
    size, pose = obj["size"], obj["pose"]
    _, xy = _samples(pose["x"], pose["y"], pose["yaw"], size["l"], size.get("w", size["l"]))
    return bool(others) and bool((np.min([f.signed_distance(xy) for f in others], axis=0)
                                  < 0.0).any())


def _out_of_walls(walls: list[Footprint], x: float, y: float, yaw: float, length: float,
                  depth: float) -> tuple[float, float, float] | None:
    """A soft body (centre, yaw, length along yaw, depth across) cut back along its length so
    that no part of it is inside a wall: (centre x, centre y, length), or None when nothing of
    it is left. A curtain or strip door hangs in a doorway's frame or in front of the wall,
    never through the masonry; a body drawn reaching into a wall ends just short of it, so it
    still closes the doorway."""
    uu, xy = _samples(x, y, yaw, length, depth)
    inside = np.min([w.signed_distance(xy) for w in walls], axis=0) < 0.0
    if not inside.any():
        return x, y, length
    hit = uu[inside]
    hi = float(hit[hit > 0].min()) - WALL_CLEARANCE if (hit > 0).any() else length / 2
    lo = float(hit[hit <= 0].max()) + WALL_CLEARANCE if (hit <= 0).any() else -length / 2
    if hi - lo < 2 * _STEP:
        return None
    mid = (lo + hi) / 2
    return x + math.cos(yaw) * mid, y + math.sin(yaw) * mid, hi - lo


def _soft_bodies(rng: np.random.Generator, d: Doorway, kind: str, colour: str,
                 in_map: bool, walls: list[Footprint]) -> tuple[list[dict[str, Any]], str, float]:
    """The bodies of a soft object closing doorway ``d``: offset from the wall plane and
    turned against it, long enough to reach past the gap's ends, and cut back where they
    would reach into a wall (:func:`_out_of_walls`)."""
    spec = SOFT_KINDS[kind]
    name = spec["name"].format(c=colour)
    aliases = spec["aliases"]
    shape = str(rng.choice(spec["shapes"]))
    lo, hi = spec["depth"]
    depth = float(math.exp(rng.uniform(math.log(lo), math.log(hi))))  # log-uniform: thin common
    h = _u(rng, *spec["height"])
    texture = str(rng.choice(spec["textures"]))
    offset = _u(rng, -0.25, 0.25)  # along the wall's normal, any value (no cell centres)
    theta = _u(rng, -0.35, 0.35)  # angle to the wall, up to 20 degrees
    length = (d.width + 2 * max(abs(offset), 0.1) + _u(rng, 0.1, 0.3)) / math.cos(theta)
    yaw = d.tangent_yaw + theta
    c, s = math.cos(yaw), math.sin(yaw)
    cx, cy = d.point(offset, _u(rng, -0.05, 0.05))
    bodies: list[dict[str, Any]] = []

    def body(u: float, n: float, ln: float, dp: float, yw: float) -> None:
        # u along the object's length, n across it, from the object's centre
        kept = _out_of_walls(walls, cx + c * u - s * n, cy + s * u + c * n, yw, ln, dp)
        if kept is None:
            return
        x, y, ln = kept
        bodies.append(_box(name, aliases, x, y, yw, ln, dp, h, colour, texture, solid=False,
                           in_map=in_map))

    if shape == "panel":
        body(0.0, 0.0, length, depth, yaw)
    elif shape == "split":  # two panels side by side, overlapping a little, one 0-3 cm behind
        half = length / 2 + 0.05
        body(-length / 4, 0.0, half, depth, yaw)
        body(length / 4, _u(rng, 0.0, 0.03), half, depth, yaw)
    elif shape == "bent":  # two panels meeting at an angle, as a curtain hangs in folds
        bend = _u(rng, 0.15, 0.35) * (1 if rng.random() < 0.5 else -1)
        half = length / 2 + 0.04
        for side in (-1, 1):
            yw = yaw + side * bend
            u = side * length / 4
            n = abs(math.sin(bend)) * length / 4 * (1 if bend > 0 else -1)
            body(u, n, half, depth, yw)
    else:  # strips: overlapping narrow strips, alternately a little in front and behind
        n_strips = int(rng.integers(6, 11))
        pitch = length / n_strips
        for k in range(n_strips):
            u = -length / 2 + (k + 0.5) * pitch
            body(u, (k % 2) * depth * 0.5, pitch + 0.03, depth, yaw)
    return bodies, shape, depth


def _in_room(rng: np.random.Generator, room: tuple[float, float, float, float],
             margin: float) -> tuple[float, float]:
    x0, y0, x1, y1 = room
    return (_u(rng, x0 + margin, max(x0 + margin, x1 - margin)),
            _u(rng, y0 + margin, max(y0 + margin, y1 - margin)))


def _clear_of(p: tuple[float, float], doors: list[Doorway], dist: float) -> bool:
    return all(math.dist(p, d.point()) > dist for d in doors)


def generate_episode(seed: int, index: int, size: Size = "default",
                     map_dir: Path | None = None, max_tries: int = 50) -> Episode:
    """Episode ``index`` of suite ``seed``. With ``map_dir`` an episode that has unknown
    patches writes its static map there (``ep_NNNNN_map.yaml`` + ``.pgm``) and its scenario
    points to it (``map.file``, relative: keep the scenario file beside it); without one the
    patches are left out."""
    rng = episode_rng(seed, index)
    last: ConfigError | None = None
    for _ in range(max_tries):
        try:
            return _draw(rng, seed, index, size, map_dir)
        except ConfigError as exc:  # a draw the schema refuses: redraw from the same stream
            last = exc
    raise ConfigError(f"episode {index}: no valid draw in {max_tries} tries: {last}",
                      source=f"seed {seed}")


def _draw(rng: np.random.Generator, seed: int, index: int, size: Size,
          map_dir: Path | None) -> Episode:
    kind, sx, sy, rooms, doors, walls = _layout(rng, size)
    wall_fps = wall_footprints(World.model_validate(
        {"size": [sx, sy], "wall_thickness": WALL_T, "walls": walls}))
    objects: list[dict[str, Any]] = []
    soft: list[SoftGroup] = []
    used_names: set[tuple[str, str]] = set()
    # soft objects: close most doorways, at least one
    close = [rng.random() < 0.7 for _ in doors]
    if not any(close):
        close[int(rng.integers(len(doors)))] = True
    for di, (d, shut) in enumerate(zip(doors, close, strict=True)):
        if not shut:
            continue
        for _ in range(20):
            k = str(rng.choice(list(SOFT_KINDS)))
            colour = str(rng.choice(SOFT_KINDS[k]["colours"]))
            if (k, colour) not in used_names:
                break
        used_names.add((k, colour))
        in_map = rng.random() >= 0.15  # some hung after the map was made
        bodies, shape, depth = _soft_bodies(rng, d, k, colour, in_map, wall_fps)
        if not bodies:
            raise ConfigError(f"soft object {k!r} has no body left outside the walls",
                              field="objects")
        g = SoftGroup(bodies[0]["name"], k, colour, di, shape=shape, depth=depth)
        for b in bodies:
            g.indices.append(len(objects))
            objects.append(b)
        soft.append(g)
    # start and goal in different rooms, clear of doorways
    start_room, goal_room = (int(v) for v in rng.choice(len(rooms), size=2, replace=False))
    start = _in_room(rng, rooms[start_room], 0.5)
    goal = _in_room(rng, rooms[goal_room], 0.5)
    if not (_clear_of(start, doors, 0.9) and _clear_of(goal, doors, 0.9)):
        raise ConfigError("start or goal too near a doorway", field="robot.start")
    # solid distractors: some right in front of or beside a soft object, the rest anywhere
    soft_fps = [Footprint(o["pose"]["x"], o["pose"]["y"], o["pose"]["yaw"], o["size"]["l"] / 2,
                          o["size"]["w"] / 2, None, -1, False, o["name"]) for o in objects]
    n_solid = int(rng.integers(2, 6 if size == "small" else 8))
    for j in range(n_solid):
        near = bool(soft) and j < 2 and rng.random() < 0.5
        # beside a soft object only the small ones (a person, a chair, a trolley)
        kinds = SOLID_KINDS[:2] + SOLID_KINDS[5:6] if near else SOLID_KINDS
        name, aliases, shape, (ln, w, h) = kinds[int(rng.integers(len(kinds)))]
        if near:
            g = soft[int(rng.integers(len(soft)))]
            assert g.doorway is not None
            d = doors[g.doorway]
            side = 1 if rng.random() < 0.5 else -1
            x, y = d.point(side * _u(rng, 0.45, 0.9), _u(rng, -0.8, 0.8))
        else:
            x, y = _in_room(rng, rooms[int(rng.integers(len(rooms)))], 0.3)
            if not _clear_of((x, y), doors, max(ln, w) / 2 + 0.9):
                continue  # furniture elsewhere keeps the doorways passable
        keep = max(ln, w) / 2 + ROBOT_RADIUS + 0.15
        if math.dist((x, y), start) < keep or math.dist((x, y), goal) < keep:
            continue
        obj = _box(name, aliases, x, y, _u(rng, -math.pi, math.pi), ln, w, h, _rgb(rng),
                   in_map=rng.random() >= 0.25, shape=shape)
        if near and _overlaps(obj, soft_fps):
            continue  # a chair is never inside a curtain: the draws are spent, the stream goes on
        objects.append(obj)
    plan = plan_instruction(rng, soft, objects)
    lidar_range = _u(rng, 4.0, 8.0)
    data: dict[str, Any] = {
        "name": f"eval_s{seed}_e{index:05d}",
        "description": f"generated by travnav eval: suite seed {seed}, episode {index}, "
                       f"layout {kind}",
        "world": {"size": [sx, sy], "wall_thickness": WALL_T, "walls": walls},
        "objects": objects,
        "robot": {"radius": ROBOT_RADIUS,
                  "start": {"x": _r(start[0]), "y": _r(start[1]),
                            "yaw": _r(_u(rng, -math.pi, math.pi))},
                  "max_speed": 0.5},
        "sensors": {"lidar": {"height": 0.3, "fov": 1.5, "beams": 360, "min_range": 0.1,
                              "max_range": _r(lidar_range), "noise_std": 0.002,
                              "seed": int(rng.integers(0, 2**31 - 1))},
                    "camera": CAMERA},
        "goal": {"x": _r(goal[0]), "y": _r(goal[1]), "tolerance": 0.3},
        "instruction": plan.text,
        "costmap": {"obstacle_max_range": _r(min(5.0, lidar_range)),
                    "raytrace_max_range": _r(min(6.0, lidar_range))},
    }
    sc = parse_scenario(data, source=f"eval seed {seed} episode {index}")
    _check_soft_clearance(sc)
    # unknown patches in the static map: inside rooms, away from doorways, start and goal
    patches: list[tuple[float, float, float, float]] = []
    n_patch = int(rng.integers(0, 3)) if rng.random() < 0.5 else 0
    for _ in range(n_patch):
        cx, cy = _in_room(rng, rooms[int(rng.integers(len(rooms)))], 0.4)
        hw, hh = _u(rng, 0.2, 0.6), _u(rng, 0.2, 0.6)
        far = all(math.dist((cx, cy), p) > max(hw, hh) + 0.8 for p in (start, goal))
        if far and _clear_of((cx, cy), doors, max(hw, hh) + 1.0):
            patches.append((cx - hw, cy - hh, cx + hw, cy + hh))
    if patches and map_dir is not None:
        sc, data = _with_unknown_map(sc, data, patches, map_dir, index)
    else:
        patches = []
    steps = _budget(sc)
    data["sim"] = {"dt": 0.5, "max_steps": steps, "max_look_turns": 8}
    sc = parse_scenario(data, source=sc.source or "")
    return Episode(index, data, sc, plan, soft, rooms, doors, start_room, goal_room, patches,
                   kind)


def _check_soft_clearance(sc: Scenario) -> None:
    """Start and goal must keep clear of soft objects too (a start inside a curtain would
    count as driving through it)."""
    from travnav.sim.shapes import object_footprint

    for i, o in enumerate(sc.objects):
        if o.solid:
            continue
        f = object_footprint(o, i)
        for label, p in (("robot.start", (sc.robot.start.x, sc.robot.start.y)),
                         ("goal", (sc.goal.x, sc.goal.y))):
            if float(f.signed_distance(np.array([p]))[0]) < ROBOT_RADIUS + 0.15:
                raise ConfigError(f"{label} too near soft object {o.name!r}", field=label)


def _budget(sc: Scenario) -> int:
    """Step budget: three times the straight-line steps plus room to turn and look around."""
    d = math.dist((sc.robot.start.x, sc.robot.start.y), (sc.goal.x, sc.goal.y))
    return int(math.ceil(3.0 * d / (sc.robot.max_speed * 0.5))) + 30


def _with_unknown_map(sc: Scenario, data: dict[str, Any],
                      patches: list[tuple[float, float, float, float]], map_dir: Path,
                      index: int) -> tuple[Scenario, dict[str, Any]]:
    from travnav.costmap import save_map
    from travnav.costmap.cost_values import FREE_SPACE, NO_INFORMATION
    from travnav.sim.static_map import cell_centres, generate_static_map

    cm = generate_static_map(sc)
    c = cell_centres(cm).reshape(cm.size_y, cm.size_x, 2)
    for x0, y0, x1, y1 in patches:
        m = (c[..., 0] >= x0) & (c[..., 0] <= x1) & (c[..., 1] >= y0) & (c[..., 1] <= y1)
        cm.data[m & (cm.data == FREE_SPACE)] = NO_INFORMATION
    map_dir.mkdir(parents=True, exist_ok=True)
    name = f"ep_{index:05d}_map.yaml"
    save_map(cm, map_dir / name)
    data = {**data, "map": {"file": name}}
    return parse_scenario(data, source=str(map_dir / f"ep_{index:05d}.yaml")), data


def write_episode(ep: Episode, folder: Path) -> Path:
    """Write the episode's scenario YAML to ``folder`` (its map file, if any, must already
    be there); returns the path, runnable with ``travnav run``."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"ep_{ep.index:05d}.yaml"
    header = (f"# travnav eval episode {ep.index} ({ep.layout}); rerun alone with "
              f"`travnav run {path.name}`. Schema: docs/scenarios.md\n")
    path.write_text(header + yaml.safe_dump(ep.data, sort_keys=False, width=100),
                    encoding="utf-8")
    return path
