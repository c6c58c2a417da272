"""LayeredCostmap: a plugin list of layers, by default static -> obstacle -> action-aware
(overwrite) -> inflation, as nav2's ``plugins`` parameter lists them.

The default order is the design (nav2 would combine every layer by maximum, where a FREE 0 can never
lower a LETHAL 254):

1. static layer: the SLAM map, *overwrites* the update window of the master grid;
2. obstacle layer: untraversable points mark LETHAL, beams clear; combined by maximum;
3. action-aware layer: cells cleared by traversable points are *overwritten* FREE, even over
   the static map's walls (the paper's contribution); skipped when ``action_aware`` is off,
   which is the paper's baseline (every point untraversable);
4. contact layer: what the bumper touched is LETHAL again, by maximum, over any clearing;
5. inflation layer: nav2's cost decay around the LETHAL cells that remain.

Each update only rewrites the window its evidence touched (grown by the inflation radius),
like nav2's update bounds, so a scan on a 2000x2000 map touches thousands of cells, not
millions.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Collection
from dataclasses import dataclass
from typing import ClassVar, TypeVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from travnav.costmap.cost_values import FREE_SPACE, LETHAL_OBSTACLE, NO_INFORMATION
from travnav.costmap.grid import Costmap2D
from travnav.costmap.layers import (
    ActionAwareLayer,
    Bounds,
    ContactLayer,
    InflationLayer,
    Layer,
    Observation,
    ObstacleLayer,
    StaticLayer,
)
from travnav.costmap.layers.inflation_layer import bounded_radii
from travnav.errors import ConfigError, FieldValueError, InputError, raise_config_errors

#: nav2's default plugin names, in update order.
DEFAULT_PLUGINS: tuple[str, ...] = ("static_layer", "obstacle_layer", "action_aware_layer",
                                    "contact_layer", "inflation_layer")


@raise_config_errors
class CostmapConfig(BaseModel):
    """Parameters, named and defaulted as nav2's (robot_radius as nav2's tutorials' 0.22 m)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    robot_radius: float = Field(0.22, ge=0.0)
    # nav2's name; pads the inscribed radius the inflation layer keeps the robot's centre from
    # lethal cells (a cell is marked by its centre: a wall's face may lie up to half a cell's
    # diagonal nearer). The footprint clearing keeps the unpadded radius: that disc is free.
    footprint_padding: float = Field(0.0, ge=0.0, allow_inf_nan=False)
    inflation_radius: float = Field(0.55, ge=0.0)
    cost_scaling_factor: float = Field(10.0, ge=0.0)
    inflate_unknown: bool = False
    obstacle_min_range: float = Field(0.0, ge=0.0)
    obstacle_max_range: float = Field(2.5, gt=0.0)
    raytrace_min_range: float = Field(0.0, ge=0.0)
    raytrace_max_range: float = Field(3.0, gt=0.0)
    min_obstacle_height: float = 0.0
    max_obstacle_height: float = 2.0
    action_aware: bool = True
    traversable_depth_m: float = Field(0.3, ge=0.0, allow_inf_nan=False)
    # Evidence over time (see travnav.costmap.layers.action_aware_layer): votes per update
    # (a hit no detection holds weighs evidence_undetected_hit, chosen on the eval suite),
    # clamp, and the hysteresis thresholds. ``paper()`` gives the paper's one-frame rule.
    evidence_traversable_hit: float = Field(1.0, gt=0.0, allow_inf_nan=False)
    evidence_untraversable_hit: float = Field(2.0, gt=0.0, allow_inf_nan=False)
    evidence_undetected_hit: float = Field(0.5, gt=0.0, allow_inf_nan=False)
    evidence_clear: float = Field(2.0, allow_inf_nan=False)
    evidence_keep: float = Field(0.0, allow_inf_nan=False)
    evidence_min: float = Field(-4.0, le=0.0, allow_inf_nan=False)
    evidence_max: float = Field(4.0, allow_inf_nan=False)
    contact_distrust_depth_m: float = Field(1.0, ge=0.0, allow_inf_nan=False)
    # a detection's points clear only the mapped blob most of them fall in (see the
    # action-aware layer's docstring); paper() turns it off
    static_map_agreement: bool = True
    plugins: tuple[str, ...] = DEFAULT_PLUGINS


    @field_validator("robot_radius", "inflation_radius", "cost_scaling_factor",
                     "obstacle_min_range", "raytrace_min_range", "min_obstacle_height",
                     "max_obstacle_height")
    @classmethod
    def _finite(cls, v: float) -> float:
        # inf/NaN radii or heights would allocate without bound or compare false everywhere
        if not math.isfinite(v):
            raise ValueError("must be a finite number")
        return v

    @field_validator("obstacle_max_range", "raytrace_max_range")
    @classmethod
    def _not_nan(cls, v: float) -> float:
        if math.isnan(v):
            raise ValueError("must be a number (inf means unlimited)")
        return v

    @model_validator(mode="after")
    def _ranges(self) -> CostmapConfig:
        for lo, hi in (("obstacle_min_range", "obstacle_max_range"),
                       ("raytrace_min_range", "raytrace_max_range"),
                       ("min_obstacle_height", "max_obstacle_height")):
            if getattr(self, lo) > getattr(self, hi):
                raise FieldValueError(f"must be >= {lo} ({getattr(self, lo)})", field=hi,
                                      value=getattr(self, hi))
        if self.evidence_undetected_hit > self.evidence_untraversable_hit:
            raise FieldValueError(
                f"must be <= evidence_untraversable_hit ({self.evidence_untraversable_hit}): "
                "no detection is never stronger evidence than a condemnation",
                field="evidence_undetected_hit", value=self.evidence_undetected_hit)
        if not (self.evidence_min <= self.evidence_keep < self.evidence_clear
                <= self.evidence_max):
            raise FieldValueError(
                "need evidence_min <= evidence_keep < evidence_clear <= evidence_max, got "
                f"{self.evidence_min} <= {self.evidence_keep} < {self.evidence_clear} <= "
                f"{self.evidence_max}", field="evidence_clear", value=self.evidence_clear)
        return self

    #: The paper's one-frame rule: a traversable hit clears, an untraversable one re-marks.
    PAPER_EVIDENCE: ClassVar[dict[str, float]] = {
        "evidence_traversable_hit": 1.0, "evidence_untraversable_hit": 1.0,
        "evidence_undetected_hit": 1.0,
        "evidence_clear": 1.0, "evidence_keep": 0.0, "evidence_min": 0.0, "evidence_max": 1.0}

    def paper(self) -> CostmapConfig:
        """These settings with the paper's evidence rule (one frame decides a cell), only the
        hit cells cleared (``traversable_depth_m = 0``) and no static-map agreement."""
        return self.model_copy(update={**self.PAPER_EVIDENCE, "traversable_depth_m": 0.0,
                                       "static_map_agreement": False})


LayerT = TypeVar("LayerT", bound=Layer)


@dataclass(frozen=True)
class UpdateStats:
    """What one update did: points in, points dropped and why, cells touched, time."""

    n_points: int
    n_nonfinite: int
    n_height_filtered: int
    n_traversable: int
    n_marked: int
    n_cleared: int
    bounds: Bounds
    time_ms: float


def _as_flags(values: np.ndarray, name: str) -> np.ndarray:
    """Boolean flags, or integer 0/1; anything else (a score, NaN) is refused: a cell is
    cleared only on explicit evidence."""
    if values.dtype == np.bool_:
        return values
    if values.dtype.kind in "iu" and np.isin(values, (0, 1)).all():
        return values.astype(np.bool_)
    raise InputError(f"costmap update: {name} must be booleans (or 0/1 integers), got dtype "
                     f"{values.dtype}")


def _point_flags(values: np.ndarray, name: str, n: int) -> np.ndarray:
    """One flag per point (see :func:`_as_flags`), or an InputError naming ``name``."""
    arr = np.asarray(values)
    if arr.shape != (n,):
        raise InputError(f"costmap update: {name} must have shape ({n},), got {arr.shape}")
    return _as_flags(arr, name)


def _point_ids(values: np.ndarray, name: str, what: str, n: int) -> np.ndarray:
    """One index per point (-1: none) as int64, or an InputError naming ``name``."""
    ids = np.asarray(values)
    if ids.shape != (n,) or ids.dtype.kind not in "iu":
        raise InputError(f"costmap update: {name} must be ({n},) integers, got "
                         f"{ids.shape} {ids.dtype}")
    if ids.size and (ids.min() < -1 or ids.max() > np.iinfo(np.int64).max // 2):
        raise InputError(f"costmap update: {name} must be {what} indices >= -1 "
                         f"(-1: none), got {ids.min()}..{ids.max()}")
    return ids.astype(np.int64)


def _static_layer(m: Costmap2D, c: CostmapConfig) -> Layer:
    return StaticLayer(m)


def _obstacle_layer(m: Costmap2D, c: CostmapConfig) -> Layer:
    return ObstacleLayer(
        m.size_x, m.size_y, m.resolution, m.origin_x, m.origin_y,
        obstacle_min_range=c.obstacle_min_range, obstacle_max_range=c.obstacle_max_range,
        raytrace_min_range=c.raytrace_min_range, raytrace_max_range=c.raytrace_max_range)


def _action_aware_layer(m: Costmap2D, c: CostmapConfig) -> Layer:
    layer = ActionAwareLayer(
        m.data, m.resolution, m.origin_x, m.origin_y,
        obstacle_min_range=c.obstacle_min_range, obstacle_max_range=c.obstacle_max_range,
        traversable_depth_m=c.traversable_depth_m,
        evidence_traversable_hit=c.evidence_traversable_hit,
        evidence_untraversable_hit=c.evidence_untraversable_hit,
        evidence_undetected_hit=c.evidence_undetected_hit,
        evidence_clear=c.evidence_clear, evidence_keep=c.evidence_keep,
        evidence_min=c.evidence_min, evidence_max=c.evidence_max,
        static_map_agreement=c.static_map_agreement)
    layer.enabled = c.action_aware
    return layer


def _contact_layer(m: Costmap2D, c: CostmapConfig) -> Layer:
    return ContactLayer(m.size_x, m.size_y, m.resolution, m.origin_x, m.origin_y)


def _inflation_layer(m: Costmap2D, c: CostmapConfig) -> Layer:
    inscribed, radius = bounded_radii(m.size_x, m.size_y, m.resolution,
                                      c.robot_radius + c.footprint_padding, c.inflation_radius)
    return InflationLayer(m.resolution, inscribed, radius, c.cost_scaling_factor,
                          c.inflate_unknown)


#: Plugin name -> factory(static_map, config), as nav2 resolves ``plugin`` types by name.
LAYER_PLUGINS: dict[str, Callable[[Costmap2D, CostmapConfig], Layer]] = {
    "static_layer": _static_layer,
    "obstacle_layer": _obstacle_layer,
    "action_aware_layer": _action_aware_layer,
    "contact_layer": _contact_layer,
    "inflation_layer": _inflation_layer,
}


def build_layers(static_map: Costmap2D, config: CostmapConfig) -> list[Layer]:
    """The layers named by ``config.plugins``, in that order (unknown or repeated names are
    a ConfigError)."""
    if len(set(config.plugins)) != len(config.plugins):
        raise ConfigError("a plugin is listed twice", field="costmap.plugins",
                          value=list(config.plugins))
    unknown = [n for n in config.plugins if n not in LAYER_PLUGINS]
    if unknown:
        raise ConfigError(f"unknown layer plugin, expected some of {sorted(LAYER_PLUGINS)}",
                          field="costmap.plugins", value=unknown)
    return [LAYER_PLUGINS[name](static_map, config) for name in config.plugins]


class LayeredCostmap:
    """The action-aware layered costmap over a static map (map frame, metres).

    ``layers`` (default: built from ``config.plugins``) are updated in list order, each with
    nav2's two phases (``update_bounds`` for every layer, then ``update_costs``); any
    :class:`~travnav.costmap.layers.Layer` may be added. Without an action-aware layer, or
    with it disabled, the map is the paper's baseline.
    """

    def __init__(self, static_map: Costmap2D, config: CostmapConfig | None = None,
                 layers: list[Layer] | None = None) -> None:
        self.config = config or CostmapConfig()
        m = static_map
        self.layers: list[Layer] = (build_layers(m, self.config) if layers is None
                                    else list(layers))
        names = [layer.name for layer in self.layers]
        if len(set(names)) != len(names):
            raise ConfigError("two layers share a name", field="layers", value=names)
        self._master = Costmap2D.filled(m.size_x, m.size_y, m.resolution, m.origin_x, m.origin_y,
                                        int(NO_INFORMATION))
        self.last_stats: UpdateStats | None = None
        self._update(None)

    def layer(self, name: str) -> Layer | None:
        """The layer called ``name`` (nav2's plugin name), or None."""
        return next((layer for layer in self.layers if layer.name == name), None)

    def _of_type(self, kind: type[LayerT]) -> LayerT | None:
        return next((la for la in self.layers if isinstance(la, kind)), None)

    @property
    def static_layer(self) -> StaticLayer | None:
        return self._of_type(StaticLayer)

    @property
    def obstacle_layer(self) -> ObstacleLayer | None:
        return self._of_type(ObstacleLayer)

    @property
    def action_aware_layer(self) -> ActionAwareLayer | None:
        return self._of_type(ActionAwareLayer)

    @property
    def inflation_layer(self) -> InflationLayer | None:
        return self._of_type(InflationLayer)

    @property
    def action_aware(self) -> bool:
        """False is the paper's baseline: every point is treated as untraversable."""
        layer = self.action_aware_layer
        return layer is not None and layer.enabled

    @property
    def costmap(self) -> Costmap2D:
        """The master costmap (live: ``.copy()`` it to keep a snapshot)."""
        return self._master

    @property
    def cleared(self) -> np.ndarray:
        """(size_y, size_x) bool grid of the cells the action-aware layer holds FREE."""
        layer = self.action_aware_layer
        if layer is None:
            return np.zeros(self._master.data.shape, dtype=np.bool_)
        return layer.cleared

    def update(self, sensor_origin: np.ndarray, points: np.ndarray, traversable: np.ndarray,
               hit: np.ndarray | None = None, *,
               observed_by: Collection[str] | None = None,
               uncertain: np.ndarray | None = None,
               groups: np.ndarray | None = None,
               undetected: np.ndarray | None = None,
               landmarks: np.ndarray | None = None) -> UpdateStats:
        """Fold one segmented sensor frame (map-frame points) into the costmap.

        ``points`` (N, 3) in metres in the map frame; ``traversable`` (N,) from segmentation;
        ``hit`` (N,) False for beams that returned nothing (used for clearing only; default all
        True). Non-finite points are dropped and counted; points outside
        [min_obstacle_height, max_obstacle_height] are dropped as in nav2's observation buffer.
        ``observed_by`` (default: every layer) names the layers that take in this evidence, as
        nav2 gives each layer its own observation sources; the others keep their state and only
        rewrite their costs in the window (asynchronous detection sends an unjudged scan to all
        but the action-aware layer, and its later judgement to the action-aware layer only).
        ``uncertain`` (N,) flags, default none: untraversable points that are no evidence
        against traversability (:attr:`travnav.segmentation.Segmentation.uncertain`); they
        are marked as obstacles but the action-aware layer abstains on them. ``groups`` (N,)
        ints, default none: the detection each traversable point is in (segmentation's
        ``decided_by``), so the action-aware layer clears a detection's points only in the
        mapped object most of them fall in. ``undetected`` (N,) flags, default none:
        untraversable points in the image that no detection region holds
        (:attr:`travnav.segmentation.Segmentation.undetected`); the action-aware layer weighs
        them with ``evidence_undetected_hit`` instead of ``evidence_untraversable_hit``.
        ``landmarks`` (N,) ints, default none: the landmark (prompt index, -1 none) of the
        detection each traversable point is in; the action-aware layer remembers each
        landmark's depth across frames (without them it judges each frame's depth alone:
        detection indices are the frame's own).
        """
        t0 = time.perf_counter()
        if observed_by is not None:
            names = {layer.name for layer in self.layers}
            unknown = sorted(set(observed_by) - names)
            if unknown:
                raise InputError(f"costmap update: observed_by names no layer: {unknown} "
                                 f"(layers: {sorted(names)})")
        origin = np.asarray(sensor_origin, dtype=np.float64).reshape(-1)
        if origin.shape != (3,) or not np.isfinite(origin).all():
            raise InputError(f"costmap update: sensor_origin must be 3 finite numbers (x, y, z), "
                             f"got {np.asarray(sensor_origin).tolist()!r}")
        pts = np.asarray(points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise InputError(f"costmap update: points must have shape (N, 3), got {pts.shape}")
        n = pts.shape[0]
        trav = np.asarray(traversable)
        if trav.shape != (n,):
            raise InputError(f"costmap update: traversable must have shape ({n},) to match "
                             f"the points, got {trav.shape}")
        trav = _as_flags(trav, "traversable")
        hits = np.ones(n, dtype=np.bool_) if hit is None else _point_flags(hit, "hit", n)
        unsure = None if uncertain is None else _point_flags(uncertain, "uncertain", n) & ~trav
        missed = None
        if undetected is not None:
            missed = _point_flags(undetected, "undetected", n) & ~trav
            if unsure is not None:
                missed &= ~unsure
        grp = None if groups is None else _point_ids(groups, "groups", "detection", n)
        lms = None if landmarks is None else _point_ids(landmarks, "landmarks", "prompt", n)
        finite = np.isfinite(pts).all(axis=1)
        c = self.config
        in_height = (pts[:, 2] >= c.min_obstacle_height) & (pts[:, 2] <= c.max_obstacle_height)
        keep = finite & np.where(finite, in_height, False)
        if not keep.all():
            pts, trav, hits = pts[keep], trav[keep], hits[keep]
            unsure = None if unsure is None else unsure[keep]
            missed = None if missed is None else missed[keep]
            grp = None if grp is None else grp[keep]
            lms = None if lms is None else lms[keep]
        if not self.action_aware:
            trav = np.zeros(pts.shape[0], dtype=np.bool_)
        pts = np.ascontiguousarray(pts)
        obs = Observation(origin=origin, points=pts, traversable=trav, hit=hits,
                          uncertain=unsure, groups=grp, undetected=missed, landmarks=lms)
        bounds = self._update(obs, observed_by)
        ol, al = self.obstacle_layer, self.action_aware_layer
        stats = UpdateStats(
            n_points=n, n_nonfinite=int(n - finite.sum()),
            n_height_filtered=int(finite.sum() - keep.sum()), n_traversable=int(trav.sum()),
            n_marked=0 if ol is None or (observed_by is not None and ol.name not in observed_by)
            else ol.last_marked,
            n_cleared=0 if al is None or not al.enabled
            or (observed_by is not None and al.name not in observed_by) else al.last_cleared,
            bounds=bounds, time_ms=(time.perf_counter() - t0) * 1e3)
        self.last_stats = stats
        return stats

    def _update(self, obs: Observation | None,
                observed_by: Collection[str] | None = None) -> Bounds:
        bounds = Bounds.empty()
        for layer in self.layers:
            seen = obs if observed_by is None or layer.name in observed_by else None
            bounds = layer.update_bounds(seen, bounds)
        return self._rewrite(bounds)

    def add_contact(self, points_xy: np.ndarray) -> int:
        """A bumper touched something at ``points_xy`` (N, 2) map-frame metres: the contact
        layer marks those cells LETHAL over anything the action-aware layer cleared. Returns
        the cells newly marked (0 without a contact layer: a ConfigError would hide the
        event, so the caller checks ``contact_layer``). Within ``contact_distrust_depth_m``
        of the contact the action-aware layer stops clearing hidden depth (what it cleared
        there as depth is re-marked): the mapped band there is not all soft."""
        layer = self._of_type(ContactLayer)
        if layer is None:
            return 0
        new = layer.mark(points_xy)
        aware = self.action_aware_layer
        if aware is not None and self.config.contact_distrust_depth_m > 0:
            aware.distrust_depth(points_xy, self.config.contact_distrust_depth_m)
        self._update(None)
        return new

    def clear_footprint(self, xy: tuple[float, float], radius: float) -> int:
        """The robot stands at ``xy`` and touches nothing: the cells wholly inside its
        circular footprint are free (nav2's ``footprint_clearing_enabled``). The obstacle
        layer frees them; the action-aware layer holds them cleared, even over the static map
        (the robot inside a curtain it is passing is the best evidence that the curtain is
        passable); contact marks stay. Returns the number of footprint cells."""
        if not (math.isfinite(xy[0]) and math.isfinite(xy[1]) and math.isfinite(radius)
                and radius >= 0):
            raise InputError(f"clear_footprint: need a finite position and radius >= 0, got "
                             f"{xy!r}, {radius!r}")
        m = self._master
        r = int(math.ceil(radius / m.resolution))
        cx = int(math.floor((xy[0] - m.origin_x) / m.resolution))
        cy = int(math.floor((xy[1] - m.origin_y) / m.resolution))
        x0, x1 = max(cx - r, 0), min(cx + r + 1, m.size_x)
        y0, y1 = max(cy - r, 0), min(cy + r + 1, m.size_y)
        if x0 >= x1 or y0 >= y1:
            return 0
        yy, xx = np.mgrid[y0:y1, x0:x1]
        wx = m.origin_x + (xx + 0.5) * m.resolution
        wy = m.origin_y + (yy + 0.5) * m.resolution
        # only cells wholly inside the disc: a cell the rim only crosses may hold the wall
        # the robot passes 1 cm from
        whole = radius - m.resolution * math.sqrt(0.5)
        inside = (wx - xy[0]) ** 2 + (wy - xy[1]) ** 2 <= max(whole, 0.0) ** 2
        win = (slice(y0, y1), slice(x0, x1))
        obstacle = self.obstacle_layer
        if obstacle is not None:
            obstacle.grid[win][inside] = FREE_SPACE
        aware = self.action_aware_layer
        if aware is not None and aware.enabled:
            aware.hold_cleared(win, inside)
        bounds = Bounds(x0, y0, x1, y1).expanded(
            int(math.ceil(self.config.inflation_radius / m.resolution)) + 1)
        self._rewrite(bounds)
        return int(inside.sum())

    def optimistic(self) -> Costmap2D:
        """A what-if map for exploration: this costmap as it would be if every cell the SLAM
        map marks occupied that no scan has marked as an obstacle (beyond the obstacle range,
        or not seen yet) were free: a door the map shows beyond sensor range may turn out
        passable. Sensor marks, the action-aware layer's verdicts and contacts stay. Never
        for driving: the robot follows such a plan through the real costmap."""
        static = self.static_layer
        obstacle = self.obstacle_layer
        m = self._master
        out = Costmap2D.filled(m.size_x, m.size_y, m.resolution, m.origin_x, m.origin_y,
                               int(NO_INFORMATION))
        full = Bounds(0, 0, m.size_x, m.size_y)
        for layer in self.layers:
            if layer is static and static is not None:
                opt = static.map.data.copy()
                if obstacle is not None:
                    opt[(opt == LETHAL_OBSTACLE) & (obstacle.grid != LETHAL_OBSTACLE)] = FREE_SPACE
                out.data[...] = opt
            else:
                layer.update_costs(out.data, full)
        return out

    def _rewrite(self, bounds: Bounds) -> Bounds:
        """Recompute the master in ``bounds`` (clipped) from every layer's costs."""
        m = self._master
        bounds = bounds.clipped(m.size_x, m.size_y)
        if bounds.is_empty:
            return bounds
        m.data[bounds.slices] = NO_INFORMATION
        for layer in self.layers:
            layer.update_costs(m.data, bounds)
        return bounds

    @property
    def contact_layer(self) -> ContactLayer | None:
        return self._of_type(ContactLayer)

    def reset(self, layers: tuple[str, ...] | None = None) -> None:
        """Forget the sensor evidence of the named layers (default: all) and rewrite the whole
        map (nav2's ``resetLayers``)."""
        for layer in self.layers:
            if layers is None or layer.name in layers:
                layer.reset()
        m = self._master
        full = Bounds(0, 0, m.size_x, m.size_y)
        m.data[...] = NO_INFORMATION
        for layer in self.layers:
            layer.update_bounds(None, Bounds.empty())
        for layer in self.layers:
            layer.update_costs(m.data, full)
