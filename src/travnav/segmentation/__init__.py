"""travnav.segmentation: split projected LiDAR points into traversable / untraversable by the
detected landmarks and their attributes (the paper's eq. 3)."""

from travnav.segmentation.depth_gate import depth_gate, foreground_depth
from travnav.segmentation.rule import Segmentation, SegmentationOptions, segment

__all__ = ["Segmentation", "SegmentationOptions", "depth_gate", "foreground_depth", "segment"]
