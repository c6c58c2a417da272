"""The simulated world in pybullet (DIRECT mode, no GUI): bodies for the floor, walls and
objects, a pinhole camera rendered with TinyRenderer (RGB, metric depth, per-pixel object id)
and a planar LiDAR cast with ``rayTestBatch``.

The camera's OpenGL matrices are built from the scenario's intrinsics so that rendered pixels
agree with travnav.geometry's pinhole model and its pixel convention (the one segmentation looks
up): a projected point (u, v) lies in pixel (floor(u), floor(v)), i.e. pixel i spans [i, i+1).
"""

from __future__ import annotations

import contextlib
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p
from PIL import Image

from travnav.errors import BackendError
from travnav.geometry import PIXEL_CENTRE_OFFSET, T_BODY_FROM_OPTICAL
from travnav.sim.scenario import Camera, Scenario, WorldObject
from travnav.sim.shapes import object_footprint, wall_footprints

NOTHING = -1
"""Object index of pixels/beams that hit nothing."""
STRUCTURE = -2
"""Object index of the floor and the room's walls: never a detectable object."""

# Offsets (pixels) that put TinyRenderer's pixel i over [i, i+1) of travnav's box coordinates
# (camera_info cx + PIXEL_CENTRE_OFFSET); it samples pixel centres at integer positions and
# flips rows as (H - 1 - y). Measured with sphere markers: residual under 0.05 px
# (tests/test_sim_world.py checks within a pixel).
_TINY_U_OFFSET = -0.5
_TINY_V_OFFSET = 0.5


@dataclass(frozen=True)
class CameraFrame:
    """One rendered image. ``object_ids`` holds scenario object indices (NOTHING/STRUCTURE
    elsewhere); ``depth`` is metric depth along the optical axis (inf where nothing)."""

    rgb: np.ndarray
    depth: np.ndarray
    object_ids: np.ndarray


@dataclass(frozen=True)
class Scan:
    """One planar scan. ``hit`` is False for beams with no return within max range: their
    ``ranges`` are inf and their points lie at max range (use them for clearing only).
    ``too_close`` marks beams whose return was nearer than min_range (or whose window an
    object covers): like a real LiDAR they carry no measurement, so their points are NaN
    (dropped downstream) - they must neither clear nor see past what blocks them.
    ``object_ids`` is ground truth for metrics, never for the navigator."""

    angles: np.ndarray
    ranges: np.ndarray
    hit: np.ndarray
    too_close: np.ndarray
    points_lidar: np.ndarray
    points_world: np.ndarray
    origin_world: np.ndarray
    object_ids: np.ndarray


def beam_layout(beams: int, fov: float) -> tuple[np.float32, np.float32]:
    """(angle_min, angle_increment) as a LaserScan's float32 fields: a full circle is split
    into ``beams`` equal sectors sampled at their centres, a smaller ``fov`` spans
    [-fov/2, fov/2] end to end."""
    if fov >= 2 * math.pi - 1e-9:
        inc = 2 * math.pi / beams
        return np.float32(-math.pi + 0.5 * inc), np.float32(inc)
    inc = fov / (beams - 1) if beams > 1 else 0.0
    return np.float32(-fov / 2), np.float32(inc)


def base_transform(x: float, y: float, yaw: float) -> np.ndarray:
    """4x4 world <- base_link for a planar pose."""
    c, s = math.cos(yaw), math.sin(yaw)
    T = np.eye(4)
    T[:2, :2] = [[c, -s], [s, c]]
    T[0, 3], T[1, 3] = x, y
    return T


def opengl_projection(cam: Camera) -> np.ndarray:
    """4x4 OpenGL projection matching the pinhole intrinsics (row-major)."""
    W, H, n, f = cam.width, cam.height, cam.near, cam.far
    cx, cy = cam.cx + PIXEL_CENTRE_OFFSET, cam.cy + PIXEL_CENTRE_OFFSET
    return np.array([
        [2 * cam.fx / W, 0.0, 1 - 2 * (cx + _TINY_U_OFFSET) / W, 0.0],
        [0.0, 2 * cam.fy / H, 2 * (cy + _TINY_V_OFFSET) / H - 1, 0.0],
        [0.0, 0.0, -(f + n) / (f - n), -2 * f * n / (f - n)],
        [0.0, 0.0, -1.0, 0.0],
    ])


def opengl_view(T_world_optical: np.ndarray) -> np.ndarray:
    """4x4 OpenGL view matrix (GL camera: x right, y up, looking down -z) from the optical
    frame's pose in the world (x right, y down, z forward)."""
    gl_from_optical = np.diag([1.0, -1.0, -1.0, 1.0])
    return gl_from_optical @ np.linalg.inv(T_world_optical)


def _gl(m: np.ndarray) -> list[float]:
    return m.T.reshape(-1).tolist()  # pybullet wants column-major


def _texture_png(kind: str, rgba, folder: Path, seed: int) -> Path:
    """A small procedural texture (stripes/checker/noise) tinted with the object's colour."""
    rng = np.random.default_rng(seed)
    n = 64
    yy, xx = np.mgrid[0:n, 0:n]
    if kind == "stripes":
        pat = ((xx // 8) % 2).astype(float)
    elif kind == "checker":
        pat = (((xx // 8) + (yy // 8)) % 2).astype(float)
    else:
        pat = rng.random((n, n))
    base = np.asarray(rgba[:3], dtype=float)
    img = base[None, None, :] * (0.65 + 0.35 * pat[..., None])
    path = folder / f"tex_{kind}_{seed}.png"
    Image.fromarray(np.clip(img * 255, 0, 255).astype(np.uint8)).save(path)
    return path


class SimWorld:
    """A pybullet DIRECT world built from a scenario. Use as a context manager or call close()."""

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        try:
            self._cid = p.connect(p.DIRECT)
        except Exception as exc:  # pybullet raises a bare error when it cannot start
            raise BackendError(f"pybullet could not start in DIRECT mode: {exc}") from exc
        self._tmp = tempfile.TemporaryDirectory(prefix="travnav_tex_")
        self.body_to_object: dict[int, int] = {}
        self._build()
        self._lut = self._make_lut()
        lid = scenario.sensors.lidar
        self._rng = np.random.default_rng(lid.seed)
        self.angle_min, self.angle_increment = beam_layout(lid.beams, lid.fov)
        # The angles a sensor_msgs/LaserScan of these float32 fields stands for (what
        # travnav.io.msgs.laserscan_to_points computes), so the rays cast are the beams a
        # recording of this scan describes.
        self.beam_angles = (float(self.angle_min)
                            + np.arange(lid.beams) * float(self.angle_increment))

    # -- building -------------------------------------------------------------------------
    def _box(self, half, pos, yaw, rgba, kind: int, texture: str = "none", seed: int = 0) -> int:
        c = self._cid
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=list(rgba),
                                  physicsClientId=c)
        body = p.createMultiBody(0, col, vis, basePosition=pos,
                                 baseOrientation=p.getQuaternionFromEuler([0, 0, yaw]),
                                 physicsClientId=c)
        self._texture(body, texture, rgba, seed)
        self.body_to_object[body] = kind
        return body

    def _texture(self, body: int, texture: str, rgba, seed: int) -> None:
        if texture == "none":
            return
        png = _texture_png(texture, rgba, Path(self._tmp.name), seed)
        tex = p.loadTexture(str(png), physicsClientId=self._cid)
        p.changeVisualShape(body, -1, textureUniqueId=tex, rgbaColor=[1, 1, 1, 1],
                            physicsClientId=self._cid)

    def _object(self, obj: WorldObject, index: int) -> int:
        """The object's body, its bottom ``obj.z`` above the floor (a floor gap under it)."""
        c = self._cid
        h = obj.size.h
        zc = obj.z + h / 2
        if obj.shape == "box":
            return self._box([obj.length / 2, obj.width / 2, h / 2],
                             [obj.pose.x, obj.pose.y, zc], obj.pose.yaw, obj.colour, index,
                             obj.texture, index)
        r = obj.length / 2
        col = p.createCollisionShape(p.GEOM_CYLINDER, radius=r, height=h, physicsClientId=c)
        vis = p.createVisualShape(p.GEOM_CYLINDER, radius=r, length=h, rgbaColor=list(obj.colour),
                                  physicsClientId=c)
        body = p.createMultiBody(0, col, vis, basePosition=[obj.pose.x, obj.pose.y, zc],
                                 physicsClientId=c)
        self._texture(body, obj.texture, obj.colour, index)
        self.body_to_object[body] = index
        return body

    def _build(self) -> None:

        w = self.scenario.world
        sx, sy = w.size
        self._box([sx / 2 + 1, sy / 2 + 1, 0.01], [sx / 2, sy / 2, -0.01], 0.0, w.floor_colour,
                  STRUCTURE)
        for f in wall_footprints(self.scenario):
            self._box([f.hx, f.hy, w.wall_height / 2], [f.cx, f.cy, w.wall_height / 2], f.yaw,
                      w.wall_colour, STRUCTURE)
        for i, obj in enumerate(self.scenario.objects):
            self._object(obj, i)

    def _make_lut(self) -> np.ndarray:
        lut = np.full(max(self.body_to_object, default=0) + 2, NOTHING, dtype=np.int32)
        for body, idx in self.body_to_object.items():
            lut[body] = idx
        return lut

    def _ids(self, uids: np.ndarray) -> np.ndarray:
        uids = np.asarray(uids, dtype=np.int64)
        out = np.full(uids.shape, NOTHING, dtype=np.int32)
        ok = (uids >= 0) & (uids < len(self._lut))
        out[ok] = self._lut[uids[ok]]
        return out

    # -- sensors --------------------------------------------------------------------------
    def T_world_optical(self, pose: tuple[float, float, float]) -> np.ndarray:  # noqa: N802
        T_base_cam = self.scenario.T_base_camera_body()
        return base_transform(*pose) @ T_base_cam @ T_BODY_FROM_OPTICAL

    def T_world_lidar(self, pose: tuple[float, float, float]) -> np.ndarray:  # noqa: N802
        return base_transform(*pose) @ self.scenario.T_base_lidar()

    def render(self, pose: tuple[float, float, float]) -> CameraFrame:
        """Render the camera at robot pose (x, y, yaw)."""
        cam = self.scenario.sensors.camera
        view = opengl_view(self.T_world_optical(pose))
        _, _, rgba, zbuf, seg = p.getCameraImage(
            cam.width, cam.height, viewMatrix=_gl(view),
            projectionMatrix=_gl(opengl_projection(cam)), renderer=p.ER_TINY_RENDERER,
            physicsClientId=self._cid)
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(cam.height, cam.width, 4)[..., :3].copy()
        z = np.asarray(zbuf, dtype=np.float64).reshape(cam.height, cam.width)
        n, f = cam.near, cam.far
        depth = f * n / (f - (f - n) * z)
        seg = np.asarray(seg, dtype=np.int64).reshape(cam.height, cam.width)
        depth[(seg < 0) | (z >= 1.0)] = np.inf
        return CameraFrame(rgb=rgb, depth=depth.astype(np.float32), object_ids=self._ids(seg))

    def scan(self, pose: tuple[float, float, float]) -> Scan:
        """Cast the planar LiDAR at robot pose (x, y, yaw); seeded Gaussian range noise."""
        lid = self.scenario.sensors.lidar
        T = self.T_world_lidar(pose)
        dirs_l = np.stack([np.cos(self.beam_angles), np.sin(self.beam_angles),
                           np.zeros_like(self.beam_angles)], axis=1)
        dirs_w = dirs_l @ T[:3, :3].T
        origin = T[:3, 3].copy()
        ends = origin + dirs_w * lid.max_range
        res = p.rayTestBatch([origin.tolist()] * len(ends), ends.tolist(),
                             physicsClientId=self._cid)
        uid = np.array([r[0] for r in res], dtype=np.int64)
        frac = np.array([r[2] for r in res], dtype=np.float64)
        ranges = frac * lid.max_range
        if lid.noise_std > 0:
            ranges = ranges + self._rng.normal(0.0, lid.noise_std, size=ranges.shape)
        returned = uid >= 0
        too_close = returned & (ranges < lid.min_range)
        if self._origin_covered(origin):
            too_close[:] = True  # the sensor sits inside an object: its window is covered
        hit = returned & ~too_close
        ranges = np.where(hit, np.minimum(ranges, lid.max_range), np.inf)
        geom_r = np.where(hit, ranges, lid.max_range)
        geom_r[too_close] = np.nan
        pts_l = dirs_l * geom_r[:, None]
        pts_w = pts_l @ T[:3, :3].T + origin
        return Scan(angles=self.beam_angles.copy(), ranges=np.where(too_close, np.nan, ranges),
                    hit=hit, too_close=too_close, points_lidar=pts_l, points_world=pts_w,
                    origin_world=origin,
                    object_ids=np.where(hit, self._ids(uid), NOTHING).astype(np.int32))

    def _origin_covered(self, origin: np.ndarray) -> bool:
        """True when the LiDAR's origin lies inside an object (e.g. mid-way through a curtain):
        Bullet reports no hit for rays that start inside a shape, a real sensor sees nothing."""

        for i, obj in enumerate(self.scenario.objects):
            if obj.z <= origin[2] <= obj.top and object_footprint(obj, i).signed_distance(
                    origin[None, :2])[0] <= 0.0:
                return True
        return False

    # -- lifetime -------------------------------------------------------------------------
    def close(self) -> None:
        if self._cid is not None:
            try:
                p.disconnect(physicsClientId=self._cid)
            finally:
                self._cid = None
                self._tmp.cleanup()

    def __enter__(self) -> SimWorld:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:  # best effort; close() is the contract
        with contextlib.suppress(Exception):
            self.close()
