"""Perception: open-vocabulary detectors behind one interface and one factory.

``get_detector(name, **options)`` builds a backend with lazy imports, like
``travnav.instruction.get_parser``: ``sim`` (the simulator's detector, reading the renderer's
object ids), ``grounding-dino`` and ``owlv2`` (transformers models from a local directory or the
local Hugging Face cache, extra ``travnav[vlm]``; see docs/detectors.md). Importing this
package imports neither torch nor transformers.
"""

from __future__ import annotations

from typing import Any

from travnav.errors import ConfigError
from travnav.perception.types import Detection, Detector

#: Every detector backend the factory builds.
DETECTORS = ("sim", "grounding-dino", "owlv2")


def get_detector(name: str = "sim", **options: Any) -> Detector:
    """A detector for backend ``name``; ``options`` go to the backend's constructor
    (``grounding-dino`` / ``owlv2``: ``model``, ``threshold``, ``device``, ...)."""
    if name == "sim":
        from travnav.perception.sim_detector import SimDetector

        return SimDetector(**options)
    if name == "grounding-dino":
        from travnav.perception.grounding_dino import GroundingDinoDetector

        return GroundingDinoDetector(**options)
    if name == "owlv2":
        from travnav.perception.owlv2 import Owlv2Detector

        return Owlv2Detector(**options)
    raise ConfigError(f"unknown detector backend, expected one of {DETECTORS}",
                      field="detector", value=name)


__all__ = ["DETECTORS", "Detection", "Detector", "get_detector"]
