"""travnav.planning: cost-aware 8-connected A* on the (action-aware) nav2 costmap."""

from travnav.planning.astar import cell_weights, edge_model, plan
from travnav.planning.types import COST_MODELS, NoPath, Path, PlannerConfig

__all__ = ["COST_MODELS", "NoPath", "Path", "PlannerConfig", "cell_weights", "edge_model", "plan"]
