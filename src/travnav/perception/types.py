"""The detector interface: what an open-vocabulary detector (Grounding DINO, OWLv2, the
simulated detector) returns for a list of prompt phrases, and the image contract."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from travnav.errors import InputError


@dataclass(frozen=True)
class Detection:
    """One detected region, in pixels of the image it came from.

    ``label`` is the prompt phrase (landmark name) it answers and ``prompt_index`` that
    prompt's index in the list the detector was given (None when unknown, e.g. a recorded
    detection; segmentation then matches the normalised label); the box is centre/size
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
    prompt_index: int | None = None

    @classmethod
    def from_xyxy(cls, label: str, x_min: float, y_min: float, x_max: float, y_max: float,
                  score: float = 1.0, *, prompt_index: int | None = None,
                  mask: np.ndarray | None = None) -> Detection:
        """From corner coordinates (what detectors' post-processing returns)."""
        return cls(label=label, cx=(x_min + x_max) / 2.0, cy=(y_min + y_max) / 2.0,
                   w=x_max - x_min, h=y_max - y_min, score=score, mask=mask,
                   prompt_index=prompt_index)

    @property
    def xyxy(self) -> tuple[float, float, float, float]:
        """Box corners (x_min, y_min, x_max, y_max) in pixels."""
        half_w, half_h = self.w / 2, self.h / 2
        return (self.cx - half_w, self.cy - half_h, self.cx + half_w, self.cy + half_h)


def check_rgb(image: object, where: str = "image") -> np.ndarray:
    """``image`` as it must reach a detector: an (H, W, 3) uint8 RGB array. A float, BGR-sized
    or single-channel image is refused rather than silently misread (a detector cannot tell
    BGR from RGB: convert with ``travnav.io.msgs.image_to_rgb``)."""
    if not isinstance(image, np.ndarray):
        raise InputError(f"{where}: expected an (H, W, 3) uint8 RGB numpy array, got "
                         f"{type(image).__name__}")
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise InputError(f"{where}: expected (H, W, 3) uint8 RGB, got shape {image.shape} "
                         f"dtype {image.dtype}")
    if image.shape[0] == 0 or image.shape[1] == 0:
        raise InputError(f"{where}: the image is empty ({image.shape})")
    return image


@runtime_checkable
class Detector(Protocol):
    """Finds the regions of ``image`` that match each phrase in ``prompts``."""

    def detect(self, image: np.ndarray, prompts: list[str]) -> list[Detection]: ...
