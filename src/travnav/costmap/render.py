"""Costmaps as pictures: a colour image (row 0 = top = max y) and a PNG writer."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
from PIL import Image, ImageFont

from travnav.costmap.cost_values import (
    FREE_SPACE,
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
    MAX_NON_OBSTACLE,
    NO_INFORMATION,
)
from travnav.costmap.grid import Costmap2D

COLOURS = {
    "free": (255, 255, 255),
    "unknown": (180, 180, 190),
    "lethal": (20, 20, 20),
    "inscribed": (60, 110, 230),
    "inflated_low": (255, 235, 170),
    "inflated_high": (220, 60, 40),
    "cleared": (70, 190, 90),
}


def costmap_to_rgb(costmap: Costmap2D, cleared: np.ndarray | None = None) -> np.ndarray:
    """(H, W, 3) uint8 picture: free white, inflation yellow->red, inscribed blue, lethal
    black, unknown grey, and cells the action-aware layer cleared green (while their cost
    stays below inscribed)."""
    data = costmap.data
    rgb = np.empty((*data.shape, 3), dtype=np.uint8)
    rgb[:] = COLOURS["free"]
    mid = (data > FREE_SPACE) & (data <= MAX_NON_OBSTACLE)
    t = (data[mid].astype(np.float64) / float(MAX_NON_OBSTACLE))[:, None]
    lo = np.array(COLOURS["inflated_low"], dtype=np.float64)
    hi = np.array(COLOURS["inflated_high"], dtype=np.float64)
    rgb[mid] = (lo + (hi - lo) * t).astype(np.uint8)
    rgb[data == INSCRIBED_INFLATED_OBSTACLE] = COLOURS["inscribed"]
    rgb[data == LETHAL_OBSTACLE] = COLOURS["lethal"]
    rgb[data == NO_INFORMATION] = COLOURS["unknown"]
    if cleared is not None:
        rgb[cleared & (data < INSCRIBED_INFLATED_OBSTACLE)] = COLOURS["cleared"]
    return rgb[::-1].copy()


def save_costmap_png(costmap: Costmap2D, path: str | Path, cleared: np.ndarray | None = None,
                     scale: int = 1) -> Path:
    """Write :func:`costmap_to_rgb` to a PNG, each cell ``scale`` x ``scale`` pixels."""
    rgb = costmap_to_rgb(costmap, cleared)
    if scale > 1:
        rgb = np.repeat(np.repeat(rgb, scale, axis=0), scale, axis=1)
    path = Path(path)
    Image.fromarray(rgb).save(path)
    return path


@cache
def label_font(size: int) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    """A readable TrueType font for labels drawn with PIL: DejaVu Sans as matplotlib ships it
    (a dependency), else PIL's own scalable default; never the bitmap glyphs that run
    together."""
    try:
        from matplotlib import font_manager

        return ImageFont.truetype(font_manager.findfont("DejaVu Sans"), size)
    except (OSError, ValueError, ImportError):
        return ImageFont.load_default(size)
