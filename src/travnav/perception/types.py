"""The detector interface: what an open-vocabulary detector (Grounding DINO, the simulated
detector) returns for a list of prompt phrases."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np


@dataclass(frozen=True)
class Detection:
    """One detected region, in pixels of the image it came from.

    ``label`` is the prompt phrase (landmark name) it answers; the box is centre/size
    (cx, cy, w, h) like Grounding DINO's output scaled to pixels; ``mask`` is an optional
    boolean (height, width) pixel mask of the same image.
    """

    label: str
    cx: float
    cy: float
    w: float
    h: float
    score: float = 1.0
    mask: np.ndarray | None = None

    @property
    def xyxy(self) -> tuple[float, float, float, float]:
        """Box corners (x_min, y_min, x_max, y_max) in pixels."""
        half_w, half_h = self.w / 2, self.h / 2
        return (self.cx - half_w, self.cy - half_h, self.cx + half_w, self.cy + half_h)


@runtime_checkable
class Detector(Protocol):
    """Finds the regions of ``image`` that match each phrase in ``prompts``."""

    def detect(self, image: np.ndarray, prompts: list[str]) -> list[Detection]: ...
