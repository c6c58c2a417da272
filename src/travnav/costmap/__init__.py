"""Action-aware layered costmap in the style of nav2_costmap_2d.

One module per layer under ``layers/`` behind the two-phase Layer interface; cost values in
``cost_values``; map_server I/O in ``map_io``; pictures in ``render``.
"""

from travnav.costmap.cost_values import (
    FREE_SPACE,
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
    MAX_NON_OBSTACLE,
    NO_INFORMATION,
)
from travnav.costmap.grid import Costmap2D
from travnav.costmap.layered import CostmapConfig, LayeredCostmap, UpdateStats
from travnav.costmap.layers import inflate
from travnav.costmap.map_io import load_map, save_map

__all__ = [
    "FREE_SPACE",
    "INSCRIBED_INFLATED_OBSTACLE",
    "LETHAL_OBSTACLE",
    "MAX_NON_OBSTACLE",
    "NO_INFORMATION",
    "Costmap2D",
    "CostmapConfig",
    "LayeredCostmap",
    "UpdateStats",
    "inflate",
    "load_map",
    "save_map",
]
