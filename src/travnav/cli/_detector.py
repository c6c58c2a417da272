"""Options every command that runs a detector shares: the backend and, for the real
open-vocabulary detectors, their model directory, device and threshold."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from travnav.perception.types import Detector

DetectorOption = Annotated[str, typer.Option(
    "--detector", help="detector backend: sim (the simulator's), grounding-dino or owlv2 "
                       "(pip install -e '.\\[vlm]'; docs/detectors.md)")]
DetectorModelOption = Annotated[Path | None, typer.Option(
    "--detector-model", help="grounding-dino / owlv2: a local model directory (default: the "
                             "model id's copy in the Hugging Face cache; never downloaded)")]
DetectorDeviceOption = Annotated[str, typer.Option(
    "--detector-device", help="grounding-dino / owlv2: auto, cpu or cuda[:N]")]
DetectorThresholdOption = Annotated[float | None, typer.Option(
    "--detector-threshold", help="grounding-dino / owlv2: box score threshold (default: the "
                                 "backend's, 0.35 / 0.1)")]


def open_vocabulary_detector(name: str, model: Path | None, device: str = "auto",
                             threshold: float | None = None) -> Detector:
    """A real detector backend built once (its weights are loaded here, not per run)."""
    from travnav.perception import get_detector

    options: dict[str, Any] = {"device": device}
    if model is not None:
        options["model"] = str(model)
    if threshold is not None:
        options["threshold"] = threshold
    return get_detector(name, **options)
