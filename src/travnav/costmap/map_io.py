"""map_server maps: read and write the PGM/PNG image + YAML pair that nav2's map_server
and map_saver use, and turn it into costs as nav2's static layer does.

Reading follows nav2_map_server's ``loadMapFromFile``: the pixel shade s in [0, 1] (mean of
the colour channels, with the opacity averaged in for trinary images that have an alpha
channel, as nav2 does) gives occupancy ``occ = s if negate else 1 - s``; in ``trinary`` mode
occ > occupied_thresh is occupied, occ < free_thresh is free, anything else unknown; ``scale``
keeps the grey levels in between (and a pixel that is not opaque is unknown); ``raw`` takes the
pixel value as the occupancy percentage (0..100, other values unknown). Image row 0 is the top
of the map (maximum y). The occupancy grid is then turned into costs like nav2's static layer
(``StaticLayer::interpretValue``, ``track_unknown_space: true``, ``lethal_cost_threshold: 100``):
unknown -> 255, occupancy >= 100 -> 254, everything else 0 with ``trinary_costmap: true``
(nav2's default), or ``occ/100 * 254`` with it false. The YAML fields are required as nav2
requires them: image, resolution, origin, negate, occupied_thresh, free_thresh (mode is
optional, default trinary).

Writing follows map_saver's trinary output (occupied 0, free 254, unknown 205, a ``P5`` PGM),
so ``save_map`` then ``load_map`` gives the same costs back for a static map (values 0, 254,
255), and loading then saving a map_saver map reproduces the file byte for byte.
"""

from __future__ import annotations

import math
import struct
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from PIL import Image, UnidentifiedImageError

from travnav.costmap.cost_values import (
    COST_DTYPE,
    FREE_SPACE,
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
    NO_INFORMATION,
)
from travnav.costmap.grid import Costmap2D
from travnav.errors import ConfigError
from travnav.safe_load import load_yaml_file

MapMode = Literal["trinary", "scale", "raw"]

# map_saver's pixel values for trinary images.
PGM_OCCUPIED = 0
PGM_FREE = 254
PGM_UNKNOWN = 205
OCC_UNKNOWN = -1
#: Largest map loaded (cells). A layered costmap keeps ~5 bytes a cell and the planner ~12
#: more, so this is ~3.4 GB; beyond it a clear error beats running out of memory.
MAX_MAP_CELLS = 100_000_000
#: Cell sizes accepted (metres): below a millimetre a map's inflation kernel alone would need
#: more cells than any computer has (0.55 m / 1e-9 m); above 10 m a cell is larger than any
#: robot it could describe.
MIN_RESOLUTION = 1e-3
MAX_RESOLUTION = 10.0
#: Largest |origin| accepted (metres): far beyond any building, small enough that world
#: coordinates keep millimetre precision.
MAX_ORIGIN_M = 1e6


@dataclass(frozen=True)
class MapMetadata:
    """The fields of a map_server YAML file."""

    image: str
    resolution: float
    origin: tuple[float, float, float]
    negate: bool = False
    occupied_thresh: float = 0.65
    free_thresh: float = 0.196
    mode: MapMode = "trinary"


def _number(doc: dict, key: str, source: str) -> float:
    if key not in doc:
        raise ConfigError("missing required field", source=source, field=key)
    value = doc[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError("must be a finite number", source=source, field=key, value=value)
    return float(value)


def read_map_yaml(yaml_path: str | Path) -> MapMetadata:
    """Parse and validate a map_server YAML file; errors name the file and field."""
    source = str(yaml_path)
    doc = load_yaml_file(yaml_path, "map YAML", max_bytes=1024 * 1024)
    if not isinstance(doc, dict):
        raise ConfigError("a map YAML must be a mapping of fields", source=source, value=doc)
    image = doc.get("image")
    if not isinstance(image, str) or not image:
        raise ConfigError("missing or empty image file name", source=source, field="image",
                          value=image)
    resolution = _number(doc, "resolution", source)
    if resolution <= 0:
        raise ConfigError("must be > 0", source=source, field="resolution", value=resolution)
    if not MIN_RESOLUTION <= resolution <= MAX_RESOLUTION:
        raise ConfigError(f"must be between {MIN_RESOLUTION} and {MAX_RESOLUTION} m per cell",
                          source=source, field="resolution", value=resolution)
    origin = doc.get("origin")
    if (not isinstance(origin, list | tuple) or len(origin) != 3
            or not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
                       for v in origin)):
        raise ConfigError("must be a list of three finite numbers [x, y, yaw]", source=source,
                          field="origin", value=origin)
    if any(abs(float(v)) > MAX_ORIGIN_M for v in origin[:2]):
        raise ConfigError(f"x and y must be within +-{MAX_ORIGIN_M:g} m", source=source,
                          field="origin", value=origin)
    if abs(float(origin[2])) > 1e-9:
        raise ConfigError("costmaps need an origin yaw of 0 (nav2 ignores map yaw)",
                          source=source, field="origin", value=origin)
    if "negate" not in doc:
        raise ConfigError("missing required field", source=source, field="negate")
    negate = doc["negate"]
    if negate not in (0, 1, True, False):
        raise ConfigError("must be 0 or 1", source=source, field="negate", value=negate)
    occ = _number(doc, "occupied_thresh", source)
    free = _number(doc, "free_thresh", source)
    if not (0.0 <= free <= occ <= 1.0):
        raise ConfigError("need 0 <= free_thresh <= occupied_thresh <= 1", source=source,
                          field="free_thresh", value=(free, occ))
    mode = doc.get("mode", "trinary")
    if mode not in ("trinary", "scale", "raw"):
        raise ConfigError("must be one of trinary, scale, raw", source=source, field="mode",
                          value=mode)
    return MapMetadata(image=image, resolution=resolution,
                       origin=(float(origin[0]), float(origin[1]), float(origin[2])),
                       negate=bool(negate), occupied_thresh=occ, free_thresh=free, mode=mode)


def image_to_occupancy(pixels: np.ndarray, alpha: np.ndarray | None,
                       meta: MapMetadata) -> np.ndarray:
    """Occupancy (int8-like values -1, 0..100) for image pixels, as nav2's map_server computes it.

    ``pixels`` is the mean of the colour channels in 0..255 with image row 0 at the top; the
    result is flipped so row 0 is the bottom (minimum y), as Costmap2D expects.
    """
    pixels = pixels.astype(np.float64)
    occ_grid = np.full(pixels.shape, OCC_UNKNOWN, dtype=np.int16)
    if meta.mode == "raw":
        value = np.rint(pixels)
        ok = (value >= 0) & (value <= 100)
        occ_grid[ok] = value[ok].astype(np.int16)
    else:
        shade = pixels / 255.0
        occ = shade if meta.negate else 1.0 - shade
        occupied = occ > meta.occupied_thresh
        free = occ < meta.free_thresh
        occ_grid[occupied] = 100
        occ_grid[free] = 0
        if meta.mode == "scale":
            middle = ~occupied & ~free
            span = max(meta.occupied_thresh - meta.free_thresh, 1e-12)
            occ_grid[middle] = np.rint((occ[middle] - meta.free_thresh) / span * 100.0)
            if alpha is not None:
                occ_grid[alpha < 255] = OCC_UNKNOWN
    return occ_grid[::-1].copy()


def occupancy_to_cost(occ_grid: np.ndarray, trinary: bool) -> np.ndarray:
    """nav2 static layer interpretValue with track_unknown_space and lethal threshold 100."""
    cost = np.empty(occ_grid.shape, dtype=COST_DTYPE)
    unknown = occ_grid == OCC_UNKNOWN
    lethal = occ_grid >= 100
    if trinary:
        cost[:] = FREE_SPACE
    else:
        scaled = np.clip(occ_grid, 0, 100).astype(np.float64) / 100.0 * float(LETHAL_OBSTACLE)
        cost[:] = scaled.astype(COST_DTYPE)
    cost[lethal] = LETHAL_OBSTACLE
    cost[unknown] = NO_INFORMATION
    return cost


def image_header_size(path: str | Path) -> tuple[int, int] | None:
    """(width, height) read from a PGM/PPM/PBM or PNG header without decoding anything, or None
    for other formats (PIL's lazy open reads those headers). Used to check the cell budget
    before PIL (whose own bomb check fires at 89 M pixels with a warning on stderr) allocates.
    Hand-written: PIL offers no header-only size query that skips its bomb check."""
    with open(path, "rb") as fh:
        head = fh.read(4096)
    if head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR" and len(head) >= 24:
        width, height = struct.unpack(">II", head[16:24])
        return int(width), int(height)
    if len(head) >= 2 and head[:1] == b"P" and head[1:2] in b"123456":
        tokens: list[bytes] = []
        for line in head[2:].split(b"\n"):
            tokens.extend(line.split(b"#", 1)[0].split())
            if len(tokens) >= 2:
                break
        if len(tokens) >= 2 and tokens[0].isdigit() and tokens[1].isdigit():
            return int(tokens[0]), int(tokens[1])
    return None


def _check_cells(width: int, height: int, image_path: Path) -> None:
    if width * height > MAX_MAP_CELLS:
        raise ConfigError(f"map image is {width}x{height} pixels, more than "
                          f"{MAX_MAP_CELLS:,} cells", source=str(image_path))
    if width < 1 or height < 1:
        raise ConfigError(f"map image is {width}x{height} pixels (empty)", source=str(image_path))


def _occupancy_lut(levels: int, divisor: float, meta: MapMetadata) -> np.ndarray:
    """Occupancy for every integer channel sum 0..levels-1 (the shade is sum/divisor), computed
    by :func:`image_to_occupancy` itself so the table equals the per-pixel result exactly."""
    sums = np.arange(levels, dtype=np.float64)[None, :] / divisor
    return image_to_occupancy(sums, None, meta)[0]


def load_map(yaml_path: str | Path, *, trinary_costmap: bool = True) -> Costmap2D:
    """Load a map_server map (YAML + PGM/PNG) as a Costmap2D of nav2 static-layer costs.

    ``trinary_costmap`` is nav2's static-layer parameter of that name (default true): every
    known cell below lethal becomes FREE; false keeps a scale map's grey levels as costs.
    The image's size is checked against :data:`MAX_MAP_CELLS` from its header before any
    pixel is decoded; occupancy comes from a lookup table over the integer channel sums, so a
    map costs ~4 bytes a cell while loading rather than the 24 of a float RGB copy.
    """
    meta = read_map_yaml(yaml_path)
    image_path = Path(meta.image)
    if not image_path.is_absolute():
        image_path = Path(yaml_path).parent / image_path
    try:
        if image_path.is_dir():
            raise ConfigError("is a directory, not an image", source=str(yaml_path),
                              field="image", value=str(image_path))
        if image_path.exists() and not image_path.is_file():  # a FIFO would block
            raise ConfigError("is not a regular file", source=str(yaml_path), field="image",
                              value=str(image_path))
        size = image_header_size(image_path)
        if size is not None:
            _check_cells(*size, image_path)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(image_path) as img:
                _check_cells(img.width, img.height, image_path)
                if img.mode not in ("1", "L", "LA", "P", "PA", "RGB", "RGBA"):
                    raise ConfigError(f"unsupported image mode {img.mode}; use 8-bit grey or "
                                      "RGB", source=str(image_path))
                img.load()
                alpha = None
                if img.mode in ("LA", "RGBA", "PA"):
                    alpha = np.asarray(img.getchannel("A"))
                if img.mode in ("1", "L"):
                    total = np.asarray(img.convert("L"), dtype=np.uint16)
                    levels, divisor = 256, 1.0
                else:
                    rgb = np.asarray(img.convert("RGB"))
                    total = rgb.sum(axis=2, dtype=np.uint16)
                    del rgb
                    levels, divisor = 766, 3.0
    except ConfigError:
        raise
    except FileNotFoundError as exc:
        raise ConfigError("image file not found", source=str(yaml_path), field="image",
                          value=str(image_path)) from exc
    except Image.DecompressionBombError as exc:
        raise ConfigError(f"map image too large: {exc}", source=str(image_path)) from None
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError, EOFError) as exc:
        # PIL raises SyntaxError/EOFError/ValueError on some malformed headers
        raise ConfigError(f"cannot read map image: {exc}", source=str(image_path)) from exc
    if meta.mode == "trinary" and alpha is not None:
        # nav2's map_io averages the opacity in with the colour channels in trinary mode.
        total = total + alpha
        levels, divisor = levels + 255, divisor + 1.0
    occ_grid = _occupancy_lut(levels, divisor, meta)[total[::-1]]
    if meta.mode == "scale" and alpha is not None:
        occ_grid[alpha[::-1] < 255] = OCC_UNKNOWN
    cost = occupancy_to_cost(occ_grid, trinary=trinary_costmap or meta.mode == "trinary")
    return Costmap2D(cost, meta.resolution, meta.origin[0], meta.origin[1])


def _pgm_bytes(pixels: np.ndarray, resolution: float) -> bytes:
    height, width = pixels.shape
    header = f"P5\n# CREATOR: map_saver.cpp {resolution:.3f} m/pix\n{width} {height}\n255\n"
    return header.encode("ascii") + np.ascontiguousarray(pixels, dtype=np.uint8).tobytes()


def save_map(costmap: Costmap2D, yaml_path: str | Path, *, image_name: str | None = None,
             occupied_thresh: float = 0.65, free_thresh: float = 0.196) -> Path:
    """Write ``costmap`` as a map_server trinary map (PGM + YAML) that nav2 can load.

    Cells with cost >= 253 (inscribed or lethal) are occupied, 255 unknown, everything else
    free; intermediate inflation costs are not kept (nav2's map format has no place for them).
    ``free_thresh`` defaults to ROS 1's 0.196, not nav2 map_saver's 0.25: with 0.25 the unknown
    grey 205 (occupancy 0.196) reloads as *free* (a known nav2 trap, slam_toolbox#587), and
    unknown space must stay unknown.
    Returns the path of the image written beside the YAML.
    """
    yaml_path = Path(yaml_path)
    image_name = image_name or yaml_path.with_suffix(".pgm").name
    data = costmap.data[::-1]
    pixels = np.full(data.shape, PGM_FREE, dtype=np.uint8)
    pixels[data >= INSCRIBED_INFLATED_OBSTACLE] = PGM_OCCUPIED
    pixels[data == NO_INFORMATION] = PGM_UNKNOWN
    image_path = yaml_path.parent / image_name
    image_path.write_bytes(_pgm_bytes(pixels, costmap.resolution))
    doc = (
        f"image: {image_name}\n"
        f"mode: trinary\n"
        f"resolution: {costmap.resolution!r}\n"
        f"origin: [{costmap.origin_x!r}, {costmap.origin_y!r}, 0]\n"
        f"negate: 0\n"
        f"occupied_thresh: {occupied_thresh!r}\n"
        f"free_thresh: {free_thresh!r}\n"
    )
    yaml_path.write_text(doc)
    return image_path
