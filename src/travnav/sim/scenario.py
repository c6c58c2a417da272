"""Scenario files: the world, robot, sensors, goal and instruction of one simulated run.

A scenario is a YAML file validated by the pydantic models below (schema: docs/scenarios.md).
Every validation error becomes a :class:`travnav.errors.ConfigError` that names the file, the
dotted field and the offending value. Besides each field's type and range, the whole file is
checked for mistakes that would otherwise run silently but wrong: a start or goal inside (or
within the robot's radius of) a solid object whose bottom is below ``robot.height``, a
principal point outside the image, a given ``T_cam_lidar`` that disagrees with the sensor poses
the renderer uses, an inflation radius below the robot's radius, and a generated map too large
to allocate. Units are REP-103: metres
and radians, x forward, y left, z up; world coordinates have their origin at the room's
lower-left inner corner.
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from travnav.errors import ConfigError, FieldValueError, raise_config_errors
from travnav.geometry import camera_extrinsic, compose, invert_transform, transform_from_xyz_rpy

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNeg = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Finite = Annotated[float, Field(allow_inf_nan=False)]
Unit = Annotated[float, Field(ge=0, le=1)]

MAX_MAP_CELLS = 50_000_000
"""Cap on a generated static map's cell count (50 M uint8 cells; the costmap layers keep
several arrays of that size): a tiny ``map.resolution`` fails with a ConfigError, not a
MemoryError."""


MIN_FOCAL_PX = 1.0
MAX_FOCAL_PX = 100_000.0
"""Camera focal lengths accepted (pixels): 1 px is a 180-degree-wide view of a tiny image,
1e5 px a 0.2-degree telescope at 320 px; pybullet's renderer hangs near 1e9."""
MAX_IMAGE_PX = 2048
"""Largest camera width/height (pixels): the step time grows with the pixel count (see
docs/scenarios.md, "Bounds")."""
MAX_GENERATED_RESOLUTION = 1.0
"""Largest cell size (metres) of a generated static map: a cell larger than the robot makes
the map meaningless (every object fills cells far beyond it)."""
LIDAR_NOISE_WARN_STD = 0.015
"""LiDAR range noise (metres, std) above which a warning says it can clear wall cells: a beam
that returns past a soft object's surface marks the wall behind as traversable evidence.
Measured with ``benchmarks/lidar_noise.py --all --seeds 10 0 0.01 0.015 0.02`` (12 shipped
scenarios x 10 seeds): up to 0.015 m no run had more collisions or cleared solid cells than
its noise-free run; at 0.02 m one (five on the costmap before the session's last changes)."""


FieldError = FieldValueError
"""A whole-file check failed on one field: carries the dotted ``field`` and its ``value`` so
:func:`parse_scenario` reports them (pydantic alone would name the enclosing model)."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Pose2D(_Model):
    """A planar pose: position (x, y) in metres and heading yaw in radians (0 = +x)."""

    x: Finite
    y: Finite
    yaw: Finite = 0.0


class Size3D(_Model):
    """Box extents: l along the object's x, w along its y, h up. A cylinder uses l as its
    diameter (w must equal l or be omitted)."""

    l: Positive  # noqa: E741 - the scenario files' own name for length
    w: Positive | None = None
    h: Positive


class Wall(_Model):
    """An interior wall segment from ``start`` to ``end`` (metres); not a detectable object."""

    start: tuple[Finite, Finite]
    end: tuple[Finite, Finite]
    thickness: Positive = 0.1
    height: Positive = 2.0

    @model_validator(mode="after")
    def _not_degenerate(self) -> Wall:
        if math.dist(self.start, self.end) <= 0:
            raise ValueError("wall start and end must differ")
        return self


class WorldObject(_Model):
    """A physical object. ``solid`` objects block the robot; soft ones (curtain, grass) block
    the LiDAR and camera like anything else but the robot may pass them. ``z`` lifts the
    object's bottom off the floor (a curtain with a floor gap, a shelf board): it spans
    [z, z + size.h]; a 2-D LiDAR whose plane passes below ``z`` sees under it, and it blocks
    the robot only when ``z`` is below ``robot.height``."""

    name: str = Field(min_length=1)
    aliases: tuple[str, ...] = ()
    shape: Literal["box", "cylinder"] = "box"
    pose: Pose2D
    size: Size3D
    z: NonNeg = 0.0
    """Height of the object's bottom above the floor (metres)."""
    colour: tuple[Unit, Unit, Unit, Unit] = (0.6, 0.6, 0.6, 1.0)
    texture: Literal["none", "stripes", "checker", "noise"] = "none"
    solid: bool = True
    in_map: bool = True
    """False: the object is in the world but not in the generated static (SLAM) map, as one
    moved or added after mapping; the LiDAR still sees it. True: it is in the map where it
    crosses the LiDAR's plane (``sensors.lidar.height``), as a 2-D LiDAR SLAM map shows it;
    an object wholly above or below that plane is never in the map."""

    @property
    def top(self) -> float:
        """Height of the object's top above the floor (metres)."""
        return float(self.z + self.size.h)

    @property
    def length(self) -> float:
        return float(self.size.l)

    @property
    def width(self) -> float:
        if self.shape == "cylinder" or self.size.w is None:
            return float(self.size.l)
        return float(self.size.w)

    @model_validator(mode="after")
    def _shape_size(self) -> WorldObject:
        if self.shape == "box" and self.size.w is None:
            raise ValueError("a box needs size.w")
        if self.shape == "cylinder" and self.size.w is not None and self.size.w != self.size.l:
            raise ValueError("a cylinder's size.w must equal size.l (its diameter) or be omitted")
        return self


class World(_Model):
    """The room: an axis-aligned rectangle [0, size_x] x [0, size_y] with perimeter walls."""

    size: tuple[Positive, Positive]
    wall_thickness: Positive = 0.1
    wall_height: Positive = 2.0
    walls: tuple[Wall, ...] = ()
    floor_colour: tuple[Unit, Unit, Unit, Unit] = (0.85, 0.85, 0.8, 1.0)
    wall_colour: tuple[Unit, Unit, Unit, Unit] = (0.95, 0.95, 0.92, 1.0)


class MapSpec(_Model):
    """The static (SLAM) map: generated from the world at ``resolution`` with ``margin`` metres
    of unknown around the room, or read from a map_server YAML ``file`` (relative to the
    scenario file)."""

    resolution: Positive = 0.05
    margin: NonNeg = 0.25
    file: str | None = None


class Robot(_Model):
    """The robot: a disc of ``radius`` and ``height`` (its body spans [0, height] above the
    floor; an object whose bottom is at or above ``height`` passes over it)."""

    radius: Positive = 0.2
    height: Positive = 0.5
    start: Pose2D
    max_speed: Positive = 0.5
    max_yaw_rate: Positive = 1.5


class SensorPose(_Model):
    """A sensor's pose on the robot's base_link (REP-103 body frame, metres and radians)."""

    xyz: tuple[Finite, Finite, Finite] = (0.0, 0.0, 0.0)
    rpy: tuple[Finite, Finite, Finite] = (0.0, 0.0, 0.0)

    def matrix(self) -> np.ndarray:
        """4x4 base_link <- sensor transform."""
        return transform_from_xyz_rpy(self.xyz, self.rpy)


class Lidar(_Model):
    """A planar LiDAR at ``height`` above the floor; beams evenly spaced over ``fov`` centred
    on the sensor's x axis."""

    height: Positive = 0.3
    x: Finite = 0.0
    y: Finite = 0.0
    fov: Annotated[float, Field(gt=0, le=2 * math.pi)] = math.radians(100.0)
    beams: Annotated[int, Field(ge=1, le=16000)] = 400
    min_range: NonNeg = 0.05
    max_range: Positive = 8.0
    noise_std: NonNeg = 0.0
    seed: Annotated[int, Field(ge=0)] = 0

    @model_validator(mode="after")
    def _ranges(self) -> Lidar:
        if self.min_range >= self.max_range:
            raise ValueError("min_range must be < max_range")
        return self

    @property
    def pose(self) -> SensorPose:
        return SensorPose(xyz=(self.x, self.y, self.height))


class Camera(_Model):
    """A pinhole camera (no distortion: the renderer has none). ``pose`` is the camera body
    frame (x forward, REP-103) on the robot; the optical frame follows from it."""

    fx: Positive
    fy: Positive
    cx: Finite
    cy: Finite
    width: Annotated[int, Field(ge=8, le=4096)]
    height: Annotated[int, Field(ge=8, le=4096)]
    pose: SensorPose = SensorPose(xyz=(0.0, 0.0, 0.5))
    near: Positive = 0.05
    far: Positive = 20.0

    @model_validator(mode="after")
    def _clip(self) -> Camera:
        if self.near >= self.far:
            raise ValueError("near must be < far")
        # documented renderer bounds (docs/scenarios.md, "Bounds"): pybullet's renderer
        # hangs on a focal length of 1e9 px and costs seconds per step above 2048 px
        for name in ("fx", "fy"):
            f = getattr(self, name)
            if not MIN_FOCAL_PX <= f <= MAX_FOCAL_PX:
                raise FieldError(f"focal length must be in [{MIN_FOCAL_PX:g}, "
                                 f"{MAX_FOCAL_PX:g}] px", field=name, value=f)
        for name in ("width", "height"):
            n = getattr(self, name)
            if n > MAX_IMAGE_PX:
                raise FieldError(f"at most {MAX_IMAGE_PX} px (the renderer's cost grows with "
                                 f"the pixel count; see docs/scenarios.md)", field=name, value=n)
        # ROS camera_info convention: pixel centres at integers, the image spans
        # [-0.5, width - 0.5] x [-0.5, height - 0.5]
        for name, c, size in (("cx", self.cx, self.width), ("cy", self.cy, self.height)):
            if not -0.5 <= c <= size - 0.5:
                raise FieldError(f"the principal point must lie inside the image "
                                 f"[-0.5, {size - 0.5}]", field=name, value=c)
        return self


class Sensors(_Model):
    lidar: Lidar = Lidar()
    camera: Camera
    T_cam_lidar: tuple[tuple[float, float, float, float], ...] | None = Field(
        default=None, description="optional 4x4 optical<-lidar; derived from the poses if omitted")

    @field_validator("T_cam_lidar")
    @classmethod
    def _is_rigid(cls, v):
        if v is None:
            return v
        m = np.asarray(v, dtype=float)
        if m.shape != (4, 4) or not np.all(np.isfinite(m)):
            raise ValueError("T_cam_lidar must be a finite 4x4 matrix")
        r = m[:3, :3]
        if not np.allclose(r @ r.T, np.eye(3), atol=1e-6) or not np.allclose(m[3], [0, 0, 0, 1]):
            raise ValueError("T_cam_lidar must be a rigid transform (orthonormal rotation)")
        return v


class Goal(_Model):
    x: Finite
    y: Finite
    tolerance: Positive = 0.3


class Expected(_Model):
    """What the tests (and ``--check``) assert for this scenario: the baseline finds a path
    or not, the action-aware run reaches the goal or not, with at most ``collisions`` bumps
    (0 by default) and, when given, a driven path length within ``path_length_m`` [lo, hi]
    metres."""

    baseline_path_found: bool = False
    action_aware_reaches_goal: bool = True
    collisions: Annotated[int, Field(ge=0)] = 0
    path_length_m: tuple[NonNeg, NonNeg] | None = None

    @model_validator(mode="after")
    def _window(self) -> Expected:
        if self.path_length_m is not None and self.path_length_m[0] > self.path_length_m[1]:
            raise ValueError("path_length_m must be [lo, hi] with lo <= hi")
        return self


class CostmapSpec(_Model):
    """Costmap settings for this scenario (the rest are travnav.costmap.CostmapConfig's
    defaults; the robot radius comes from ``robot.radius``). The ranges are larger than nav2's
    2.5/3.0 m defaults so the robot sees across a room."""

    obstacle_max_range: Positive = 5.0
    raytrace_max_range: Positive = 6.0
    inflation_radius: NonNeg = 0.55
    cost_scaling_factor: NonNeg = 10.0
    traversable_depth_m: NonNeg = 0.3


class SimSettings(_Model):
    dt: Positive = 0.5
    max_steps: Annotated[int, Field(ge=1)] = 80
    max_look_turns: Annotated[int, Field(ge=0)] = 8
    # Recovery when no path exists, after the first look-around (nav2's behaviours): back up,
    # wait this many cycles sensing in place, look around once more, then give up. 0 = give
    # up after the first look-around.
    recovery_wait_steps: Annotated[int, Field(ge=0)] = 4
    # Exploration within reason: after the first look-around, at most this many steps
    # towards what the SLAM map shows beyond the sensors' reach (0 = never explore); it
    # stops sooner when 10 steps in a row make no progress (sim.loop._Progress).
    max_explore_steps: Annotated[int, Field(ge=0)] = 120
    # Having explored up to a traversable landmark with still no path, the robot turns to
    # face it and senses up to this many cycles before exploring on (0 = never, the default:
    # on the eval suite 4 helped under detector noise and cost runs and a bump without it,
    # docs/eval.md); it stops after a look that cleared nothing more, or once 80 % of the
    # cells of the landmark's latest hits are cleared; the baseline never observes.
    observe_steps: Annotated[int, Field(ge=0)] = 0
    # Dwell while it pays: looking round with no path, when the frame just taken shows a
    # traversable landmark and raised the action-aware layer's evidence short of clearing,
    # the robot senses again from the same pose instead of turning on (at most this many
    # cycles in a row; 0 = never), and only while the rest of the recovery pass still fits in
    # the step budget. Each frame of a noisy detector is another vote, so the frames go where
    # they still add; exploring, backing up and waiting are not held.
    dwell_steps: Annotated[int, Field(ge=0)] = 0
    # nav2's RecoveryNode ``number_of_retries`` (6 in its default behaviour tree): run the
    # whole recovery sequence again this many times before giving up, a pass only while it
    # fits in the step budget left (so a run with no path still gives up before its budget
    # ends); a found path starts over. On the eval suite under detector noise 0 -> 6 gained
    # 10 runs and cost none (docs/eval.md); a blocked run gives up later.
    recovery_retries: Annotated[int, Field(ge=0)] = 6
    # Hold after losing the path: when the plan followed in the last step is gone (a missed
    # or jittered detection re-blocked the curtain ahead), sense again from where it was lost,
    # facing the way it went, for up to this many cycles before the recovery sequence turns
    # the robot away (0 = never); only while the rest of the recovery still fits in the
    # budget. On the eval suite under noise 2 gained 3 runs and cost none; 4 gained one more
    # and added a bump (docs/eval.md).
    hold_steps: Annotated[int, Field(ge=0)] = 2


@raise_config_errors  # built directly (Scenario(**data)) a bad value is a ConfigError too
class Scenario(_Model):
    """One scenario file."""

    name: str = Field(min_length=1)
    description: str = ""
    world: World
    objects: tuple[WorldObject, ...] = ()
    map: MapSpec = MapSpec()
    robot: Robot
    sensors: Sensors
    goal: Goal
    instruction: str = Field(min_length=1)
    expected: Expected = Expected()
    costmap: CostmapSpec = CostmapSpec()
    sim: SimSettings = SimSettings()
    source: str | None = Field(default=None, exclude=True, description="file it was read from")

    @field_validator("instruction")
    @classmethod
    def _instruction_text(cls, v: str) -> str:
        """Refused at load time, naming the field, what the parser would refuse at run time: a
        control character inside a word, a lone surrogate (travnav.instruction.check_text)."""
        from travnav.errors import InputError
        from travnav.instruction.validate import check_text

        try:
            check_text(v)
        except InputError as exc:
            raise ValueError(str(exc).removeprefix("instruction: ")) from None
        return v

    @model_validator(mode="after")
    def _inside_room(self) -> Scenario:
        sx, sy = self.world.size
        for label, px, py in (("robot.start", self.robot.start.x, self.robot.start.y),
                              ("goal", self.goal.x, self.goal.y)):
            if not (0 < px < sx and 0 < py < sy):
                raise ValueError(f"{label} ({px}, {py}) lies outside the room [0,{sx}]x[0,{sy}]")
        return self

    @model_validator(mode="after")
    def _consistent(self) -> Scenario:
        """Whole-file checks for settings that would run silently but wrong."""
        from travnav.sim.shapes import robot_footprints  # shapes imports this module

        solid = [f for f in robot_footprints(self) if f.solid]  # what the robot's body hits
        r = self.robot.radius
        for label, px, py in (("robot.start", self.robot.start.x, self.robot.start.y),
                              ("goal", self.goal.x, self.goal.y)):
            for f in solid:
                d = float(f.signed_distance(np.array([[px, py]]))[0])
                if d < r:
                    raise FieldError(f"({px}, {py}) is {d:.3f} m from solid {f.name!r}, less "
                                     f"than robot.radius {r} (the robot would start in "
                                     f"collision or could never reach it)", field=label,
                                     value={"x": px, "y": py})
        if self.costmap.inflation_radius < r:
            raise FieldError(f"must be >= robot.radius ({r}): the follower checks the robot's "
                             f"centre against inflated costs", field="costmap.inflation_radius",
                             value=self.costmap.inflation_radius)
        if self.map.file is None:
            pad = self.map.margin + self.world.wall_thickness
            res = self.map.resolution
            cells = (math.ceil((self.world.size[0] + 2 * pad) / res)
                     * math.ceil((self.world.size[1] + 2 * pad) / res))
            if cells > MAX_MAP_CELLS:
                raise FieldError(f"the generated map would have {cells:.3g} cells, more than "
                                 f"{MAX_MAP_CELLS:.3g}", field="map.resolution", value=res)
        if self.sensors.T_cam_lidar is not None:
            given = np.asarray(self.sensors.T_cam_lidar, dtype=np.float64)
            derived = self._derived_T_cam_lidar()
            if not (np.allclose(given[:3, :3], derived[:3, :3], atol=1e-6)
                    and np.allclose(given[:3, 3], derived[:3, 3], atol=1e-4)):
                raise FieldError("disagrees with the transform derived from sensors.lidar and "
                                 "sensors.camera.pose, which the renderer uses; fix the poses "
                                 "or omit T_cam_lidar. Derived: "
                                 f"{np.round(derived, 6).tolist()}", field="sensors.T_cam_lidar",
                                 value=self.sensors.T_cam_lidar)
        return self

    @model_validator(mode="after")
    def _in_room(self) -> Scenario:
        """Objects inside the room; interior walls inside it or into the perimeter wall (an
        object or wall outside is never seen by the robot yet is in the static map)."""
        from travnav.sim.shapes import object_footprint, wall_footprints

        sx, sy = self.world.size
        t = self.world.wall_thickness
        checks = [(f"objects[{i}]", object_footprint(o, i), 1e-9, o.name)
                  for i, o in enumerate(self.objects)]
        checks += [(f"world.walls[{i}]", f, t + 1e-9, "wall")
                   for i, f in enumerate(wall_footprints(self)[4:])]
        for label, f, tol, name in checks:
            if f.radius is not None:
                ex = ey = f.radius
            else:
                c, s = abs(math.cos(f.yaw)), abs(math.sin(f.yaw))
                ex, ey = c * f.hx + s * f.hy, s * f.hx + c * f.hy
            lo_x, hi_x, lo_y, hi_y = f.cx - ex, f.cx + ex, f.cy - ey, f.cy + ey
            if lo_x < -tol or hi_x > sx + tol or lo_y < -tol or hi_y > sy + tol:
                where = ("lies outside" if hi_x < 0 or lo_x > sx or hi_y < 0 or lo_y > sy
                         else "extends beyond")
                raise FieldError(f"{name!r} {where} the room [0, {sx}] x [0, {sy}]: its "
                                 f"footprint spans [{lo_x:.3f}, {hi_x:.3f}] x "
                                 f"[{lo_y:.3f}, {hi_y:.3f}]", field=label,
                                 value={"x": f.cx, "y": f.cy})
        return self

    @model_validator(mode="after")
    def _map_bounds(self) -> Scenario:
        """A generated map's cells at most 1 m; a map file must overlap the room (error) and
        should cover it (warning)."""
        if self.map.file is None:
            if self.map.resolution > MAX_GENERATED_RESOLUTION:
                raise FieldError(f"must be <= {MAX_GENERATED_RESOLUTION} m for a generated map",
                                 field="map.resolution", value=self.map.resolution)
            return self
        cover = self._map_file_extent()
        if cover is None:
            return self
        (x0, y0, x1, y1), path = cover
        sx, sy = self.world.size
        if x1 <= 0 or y1 <= 0 or x0 >= sx or y0 >= sy:
            raise FieldError(f"the map {str(path)!r} covers [{x0:g}, {x1:g}] x [{y0:g}, {y1:g}] "
                             f"m, which does not overlap the room [0, {sx}] x [0, {sy}]: a map of "
                             "another world?", field="map.file", value=self.map.file)
        if x0 > 1e-6 or y0 > 1e-6 or x1 < sx - 1e-6 or y1 < sy - 1e-6:
            import warnings

            from travnav.errors import TravnavWarning

            warnings.warn(f"{self.source or 'scenario'}: field 'map.file': the map {str(path)!r} "
                          f"covers [{x0:g}, {x1:g}] x [{y0:g}, {y1:g}] m, not all of the room "
                          f"[0, {sx}] x [0, {sy}]; the rest cannot be planned through",
                          TravnavWarning,
                          stacklevel=2)
        return self

    def _map_file_extent(self) -> tuple[tuple[float, float, float, float], Path] | None:
        """(x0, y0, x1, y1) the map file covers and its path, or None when it cannot be read
        here (the map loader reports that, naming the file)."""
        from travnav.costmap.map_io import image_header_size, read_map_yaml

        assert self.map.file is not None
        base = Path(self.source).parent if self.source else Path.cwd()
        path = base / self.map.file
        try:
            meta = read_map_yaml(path)
            img = Path(meta.image) if Path(meta.image).is_absolute() else path.parent / meta.image
            size = image_header_size(img)
            if size is None:
                from PIL import Image

                with Image.open(img) as im:
                    size = im.size
        except (ConfigError, OSError, ValueError):
            return None
        x0, y0 = meta.origin[0], meta.origin[1]
        return (x0, y0, x0 + size[0] * meta.resolution, y0 + size[1] * meta.resolution), path

    @model_validator(mode="after")
    def _lidar_noise(self) -> Scenario:
        if self.sensors.lidar.noise_std > LIDAR_NOISE_WARN_STD:
            import warnings

            from travnav.errors import TravnavWarning

            warnings.warn(f"{self.source or 'scenario'}: field 'sensors.lidar.noise_std': "
                          f"{self.sensors.lidar.noise_std} m is above {LIDAR_NOISE_WARN_STD} m; "
                          "returns that land past a soft object's surface can clear the wall "
                          "cells beside it (see docs/scenarios.md)", TravnavWarning,
                          stacklevel=2)
        return self

    @model_validator(mode="after")
    def _unseen_solids(self) -> Scenario:
        """A solid object the robot's body reaches (bottom below ``robot.height``) that the
        2-D LiDAR's plane misses (a shelf board above it, a low step below it) is in neither
        the SLAM map nor the scans: accepted (real rooms have them), with a warning that only
        the bumper can find it."""
        import warnings

        from travnav.errors import TravnavWarning

        lz = self.sensors.lidar.height
        for i, o in enumerate(self.objects):
            if o.solid and o.z < self.robot.height and not o.z <= lz <= o.top:
                warnings.warn(f"{self.source or 'scenario'}: field 'objects[{i}]': solid "
                              f"{o.name!r} spans [{o.z:g}, {o.top:g}] m: the robot "
                              f"({self.robot.height:g} m tall) hits it but the LiDAR's plane "
                              f"({lz:g} m) misses it, so only the bumper can find it",
                              TravnavWarning, stacklevel=2)
        return self

    @model_validator(mode="after")
    def _costmap_ranges(self) -> Scenario:
        """The costmap marks obstacles from the LiDAR's min range out: a max range below it
        would be an invalid CostmapConfig at run time (and see nothing)."""
        lo = self.sensors.lidar.min_range
        for name in ("obstacle_max_range", "raytrace_max_range"):
            v = getattr(self.costmap, name)
            if v <= lo:
                raise FieldError(f"must be > sensors.lidar.min_range ({lo})",
                                 field=f"costmap.{name}", value=v)
        return self

    def _derived_T_cam_lidar(self) -> np.ndarray:  # noqa: N802
        T_lidar_camera_body = compose(invert_transform(self.T_base_lidar()),
                                      self.T_base_camera_body())
        return camera_extrinsic(T_lidar_camera_body)

    def T_base_lidar(self) -> np.ndarray:  # noqa: N802
        return self.sensors.lidar.pose.matrix()

    def T_base_camera_body(self) -> np.ndarray:  # noqa: N802
        return self.sensors.camera.pose.matrix()

    def T_cam_lidar(self) -> np.ndarray:  # noqa: N802
        """4x4 optical-frame <- LiDAR transform: given (validated to agree with the poses), or
        derived from the two poses."""
        if self.sensors.T_cam_lidar is not None:
            return np.asarray(self.sensors.T_cam_lidar, dtype=np.float64)
        return self._derived_T_cam_lidar()


def parse_scenario(data: object, source: str = "<scenario>") -> Scenario:
    """Validate a scenario mapping; errors become ConfigError(source, field, value)."""
    if not isinstance(data, dict):
        raise ConfigError("a scenario must be a YAML mapping", source=source,
                          value=type(data).__name__)
    try:
        sc = Scenario.model_validate({**data, "source": source})
    except ConfigError as exc:  # named by the class: name the file instead
        raise ConfigError(exc.message, source=source, field=exc.field,
                          value=exc.value) from None
    return sc


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario YAML file."""
    from travnav.safe_load import load_yaml_file  # bounded, UTF-8-checked, strict keys

    path = Path(path)
    data = load_yaml_file(path, "scenario")
    return parse_scenario(data, source=str(path))


def scenario_dir() -> Path:
    """The folder of the shipped scenarios (package data)."""
    return Path(str(resources.files("travnav") / "scenarios"))


def list_scenarios() -> list[str]:
    """Names of the shipped scenarios, sorted."""
    return sorted(p.stem for p in scenario_dir().glob("*.yaml"))


def scenario_path(name_or_path: str | Path) -> Path:
    """A shipped scenario's file by name, or the given path if it is a file."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml") and p.exists():
        return p
    cand = scenario_dir() / f"{name_or_path}.yaml"
    if cand.exists():
        return cand
    raise ConfigError(f"unknown scenario; shipped: {', '.join(list_scenarios())}",
                      value=str(name_or_path))
