"""Perception: open-vocabulary detectors behind one interface and one factory.

``get_detector(name, **options)`` builds a backend with lazy imports, like
``travnav.instruction.get_parser``: ``sim`` (the simulator's detector, reading the renderer's
object ids). The real detectors (``grounding-dino``, ``owlv2``) are names the factory knows
but that this release does not ship yet; asking for them is a clear error.
"""

from __future__ import annotations

from typing import Any

from travnav.errors import ConfigError
from travnav.perception.types import Detection, Detector

#: Every detector name the factory knows, available or not.
DETECTORS = ("sim", "grounding-dino", "owlv2")
#: Backends that exist but are not built in this release.
PLANNED = ("grounding-dino", "owlv2")


def get_detector(name: str = "sim", **options: Any) -> Detector:
    """A detector for backend ``name``; ``options`` go to the backend's constructor."""
    if name == "sim":
        from travnav.perception.sim_detector import SimDetector

        return SimDetector(**options)
    if name in PLANNED:
        raise ConfigError(f"detector backend {name!r} is not part of this travnav release yet "
                          f"(planned: the real open-vocabulary detectors); record "
                          f"vision_msgs/Detection2DArray with it elsewhere and replay the bag, "
                          f"which reads those detections", field="detector", value=name)
    raise ConfigError(f"unknown detector backend, expected one of {DETECTORS}",
                      field="detector", value=name)


__all__ = ["DETECTORS", "Detection", "Detector", "get_detector"]
