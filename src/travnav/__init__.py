"""travnav: navigate through obstacles a person says the robot may pass.

Pipeline (data flows one way):
instruction -> perception (detector) -> geometry (project LiDAR into the image)
-> segmentation (traversable / untraversable points) -> costmap (action-aware layered
costmap) -> planning (A*). ``travnav.navigator.Navigator`` joins the stages and is fed
``travnav.frames.Frame`` objects by a source: ``travnav.sim`` (a pybullet world in a closed
loop) or ``travnav.io`` (recorded ROS bags).
"""

from travnav.errors import TravnavError

__version__ = "0.1.0"
__all__ = ["TravnavError", "__version__"]
