"""travnav: navigate through obstacles a person says the robot may pass.

Pipeline (data flows one way):
instruction -> perception (detector) -> geometry (project LiDAR into the image)
-> segmentation (traversable / untraversable points) -> costmap (action-aware layered
costmap) -> planning (A*). ``travnav.sim`` closes the loop in a pybullet world and
``travnav.pipeline`` joins the stages.
"""

from travnav.errors import TravnavError

__version__ = "0.1.0"
__all__ = ["TravnavError", "__version__"]
