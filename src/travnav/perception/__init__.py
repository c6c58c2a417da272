"""Perception: open-vocabulary detectors behind one interface."""

from travnav.perception.types import Detection, Detector

__all__ = ["Detection", "Detector"]
