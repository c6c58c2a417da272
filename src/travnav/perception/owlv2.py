"""OWLv2 (Google, "Scaling Open-Vocabulary Object Detection") through transformers, offline:
``get_detector("owlv2", model=DIR)``.

Each prompt is one text query (``template`` filled with the landmark name, "a photo of a
{}" by default, the form of the transformers OWLv2 examples; "{}" sends the bare name), so a
box's best query index *is* its prompt index: no phrase mapping is needed. Queries are cut
to the text encoder's 16 tokens.

The image processor pads the image to a square (bottom and right) before resizing, so the
model's relative boxes are fractions of max(H, W), not of the width and height: they are scaled
by (max(H, W), max(H, W)) and then clipped to the image.

Default ``threshold`` 0.1: the default of transformers' OWLv2 post-processing and the value
its documented example uses (``google/owlv2-base-patch16-ensemble``, "a photo of a cat" found
at 0.61). OWLv2's per-query sigmoid scores sit well below Grounding DINO's, so Grounding
DINO's 0.35 would miss objects OWLv2 finds; raise it for fewer false positives. Segmentation's
``min_traversable_score`` (0.5) still decides which traversable detections may clear cells.
"""

from __future__ import annotations

import os
from collections import Counter
from typing import Any

import numpy as np
from scipy.special import expit

from travnav.errors import ConfigError
from travnav.perception.hf import (
    HFDetector,
    check_threshold,
    cxcywh_to_xyxy,
    pil_images,
    to_detections,
)
from travnav.perception.types import Detection

#: The transformers OWLv2 post-processing default.
THRESHOLD = 0.1
TEMPLATE = "a photo of a {}"


def owl_boxes(logits: np.ndarray, boxes: np.ndarray, *, threshold: float,
              size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One image's output -> (xyxy pixel boxes, scores, query indices), before clipping.

    ``logits`` (boxes, queries); ``boxes`` (boxes, 4) relative cx, cy, w, h of the padded
    square image; ``size`` (height, width) of the original image. The same scores, labels and
    boxes as transformers' ``post_process_grounded_object_detection`` with
    target_sizes=[(H, W)].
    """
    best = logits.argmax(axis=-1)
    scores = expit(logits.max(axis=-1).astype(np.float64))
    keep = np.flatnonzero(scores > threshold)
    side = float(max(size))
    xyxy = cxcywh_to_xyxy(boxes[keep].astype(np.float64)) * side
    return xyxy.reshape(-1, 4), scores[keep], best[keep].astype(np.int64)


class Owlv2Detector(HFDetector):
    """OWLv2 from a local directory or the local Hugging Face cache.

    ``model``: a directory or repo id (default ``google/owlv2-base-patch16-ensemble``);
    ``threshold``: the score threshold; ``template``: the query text around each landmark name;
    ``device``: auto, cpu, cuda; ``fp16``: half precision (default: on cuda only).
    """

    model_type = "owlv2"
    default_model = "google/owlv2-base-patch16-ensemble"
    backend = "owlv2"

    def __init__(self, model: str | os.PathLike[str] | None = None, *,
                 threshold: float = THRESHOLD, template: str = TEMPLATE, device: str = "auto",
                 fp16: bool | None = None, batch_size: int = 4,
                 cache_dir: str | os.PathLike[str] | None = None) -> None:
        self.threshold = check_threshold(threshold, "threshold")
        if not isinstance(template, str) or template.count("{}") != 1:
            raise ConfigError('must contain "{}" once, where the landmark name goes',
                              field="template", value=template)
        self.template = template
        super().__init__(model, device=device, fp16=fp16, batch_size=batch_size,
                         cache_dir=cache_dir)

    def _classes(self) -> tuple[Any, Any]:
        t = self.transformers
        return t.Owlv2Processor, t.Owlv2ForObjectDetection

    def queries(self, prompts: list[str]) -> list[str]:
        """The text query of each prompt."""
        return [self.template.replace("{}", " ".join(p.lower().split())) for p in prompts]

    def _detect_chunk(self, images: list[np.ndarray], prompts: list[str],
                      drops: Counter[str]) -> list[list[Detection]]:
        queries = self.queries(prompts)
        inputs = self.processor(text=[queries] * len(images), images=pil_images(images),
                                return_tensors="pt", truncation=True)
        out = self._forward(inputs)
        logits = out.logits.float().cpu().numpy()
        boxes = out.pred_boxes.float().cpu().numpy()
        result = []
        for b, im in enumerate(images):
            xyxy, scores, idx = owl_boxes(logits[b], boxes[b], threshold=self.threshold,
                                          size=im.shape[:2])
            result.append(to_detections(xyxy, scores, idx, prompts, im.shape[1], im.shape[0],
                                        drops))
        return result
