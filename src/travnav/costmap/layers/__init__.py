"""Costmap layers, one module each, behind the two-phase Layer interface."""

from travnav.costmap.layers.action_aware_layer import ActionAwareLayer
from travnav.costmap.layers.base import Bounds, Layer, Observation
from travnav.costmap.layers.contact_layer import ContactLayer
from travnav.costmap.layers.inflation_layer import InflationLayer, inflate
from travnav.costmap.layers.obstacle_layer import ObstacleLayer
from travnav.costmap.layers.static_layer import StaticLayer

__all__ = [
           "ActionAwareLayer",
           "Bounds",
           "ContactLayer",
           "InflationLayer",
           "Layer",
           "Observation",
           "ObstacleLayer",
           "StaticLayer",
           "inflate",
]
