"""nav2 cost values (nav2_costmap_2d/cost_values.hpp). Everything in travnav imports these."""

from typing import Final

import numpy as np

FREE_SPACE: Final = np.uint8(0)
MAX_NON_OBSTACLE: Final = np.uint8(252)
INSCRIBED_INFLATED_OBSTACLE: Final = np.uint8(253)
LETHAL_OBSTACLE: Final = np.uint8(254)
NO_INFORMATION: Final = np.uint8(255)

COST_DTYPE: Final = np.uint8
