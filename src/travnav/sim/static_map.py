"""The static map a SLAM run would have produced of a scenario's world.

Walls and *all* objects the LiDAR's plane cuts are occupied, soft ones included (Cartographer
saw the curtain as a wall: that is the problem the action-aware layer solves); the room's
inside is free and everything outside the walls is unknown. Objects with ``in_map: false``
(moved or added after mapping) are left out, and so are objects wholly above or below the
plane of ``sensors.lidar.height`` (a curtain with a floor gap the LiDAR sees under, a shelf
board above it): a 2-D LiDAR SLAM run never saw them. A cell is occupied when its centre lies
within half a cell of a footprint (the object touches the cell)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from travnav.costmap.cost_values import FREE_SPACE, LETHAL_OBSTACLE, NO_INFORMATION
from travnav.costmap.grid import Costmap2D
from travnav.costmap.map_io import load_map
from travnav.errors import ConfigError
from travnav.sim.scenario import Scenario
from travnav.sim.shapes import Footprint, lidar_plane_footprints, robot_footprints


def cell_centres(costmap: Costmap2D) -> np.ndarray:
    """(size_y*size_x, 2) world coordinates of every cell centre, row-major like data."""
    xs = costmap.origin_x + (np.arange(costmap.size_x) + 0.5) * costmap.resolution
    ys = costmap.origin_y + (np.arange(costmap.size_y) + 0.5) * costmap.resolution
    gx, gy = np.meshgrid(xs, ys)
    return np.stack([gx.ravel(), gy.ravel()], axis=1)


def footprint_mask(costmap: Costmap2D, footprints: list[Footprint],
                   dilate: float = 0.0) -> np.ndarray:
    """Boolean grid of the cells whose centre lies within ``dilate`` metres of any footprint."""
    c = cell_centres(costmap)
    mask = np.zeros(len(c), dtype=bool)
    for f in footprints:
        mask |= f.signed_distance(c) <= dilate
    return mask.reshape(costmap.size_y, costmap.size_x)


def generate_static_map(sc: Scenario) -> Costmap2D:
    """Rasterise the scenario's world into a map_server-style Costmap2D (0 / 254 / 255)."""
    res = sc.map.resolution
    sx, sy = sc.world.size
    pad = sc.map.margin + sc.world.wall_thickness
    nx = int(np.ceil((sx + 2 * pad) / res))
    ny = int(np.ceil((sy + 2 * pad) / res))
    cm = Costmap2D.filled(nx, ny, res, origin_x=-pad, origin_y=-pad, value=int(NO_INFORMATION))
    c = cell_centres(cm)
    inside = ((c[:, 0] > 0) & (c[:, 0] < sx) & (c[:, 1] > 0) & (c[:, 1] < sy)).reshape(ny, nx)
    cm.data[inside] = FREE_SPACE
    mapped = [f for f in lidar_plane_footprints(sc)
              if f.index < 0 or sc.objects[f.index].in_map]
    cm.data[footprint_mask(cm, mapped, dilate=res / 2)] = LETHAL_OBSTACLE
    return cm


def solid_mask(sc: Scenario, costmap: Costmap2D) -> np.ndarray:
    """Cells a solid footprint (walls and solid objects the robot's body can touch) touches
    and no soft object in the LiDAR's plane does.

    "Touches" is the static map's own rule (centre within half a cell), so a thin or
    off-centre solid object whose footprint misses every cell centre still counts. The
    action-aware layer must never clear these (the cleared_solid_cells safety metric). A cell
    where a curtain meets a wall holds curtain too, so a traversable curtain point may rightly
    clear it; a soft object the LiDAR sees under (a floor gap) gives no curtain point there,
    so it does not. A solid object wholly above the robot (``robot.height``) never counts."""
    solid = footprint_mask(costmap, [f for f in robot_footprints(sc) if f.solid],
                           dilate=costmap.resolution / 2)
    soft = [f for f in lidar_plane_footprints(sc) if not f.solid]
    if soft:
        solid &= ~footprint_mask(costmap, soft, dilate=costmap.resolution / 2 + 1e-9)
    return solid


def static_map_for(sc: Scenario) -> Costmap2D:
    """The scenario's static map: its ``map.file`` if given (map_server YAML, relative to the
    scenario file), else generated from the world."""
    if sc.map.file is None:
        return generate_static_map(sc)
    base = Path(sc.source).parent if sc.source else Path.cwd()
    try:
        return load_map(base / sc.map.file)
    except ConfigError as exc:  # name the scenario and its field, not only the map file
        raise ConfigError(f"cannot load the static map {str(base / sc.map.file)!r}: {exc}",
                          source=sc.source, field="map.file", value=sc.map.file) from exc
