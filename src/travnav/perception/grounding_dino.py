"""Grounding DINO (IDEA-Research) through transformers, offline: ``get_detector("grounding-dino",
model=DIR)``.

The prompts become one caption, lower case with a dot after each phrase ("curtain. chair."),
as the model was trained. The text encoder reads at most ``max_text_len`` (256) tokens, so
prompts that do not fit run in several passes over the same image, each pass's boxes mapped
back to the global prompt indices.

The model scores every box against every caption token. A box is kept when its best token
probability exceeds ``threshold`` (0.35, the official demo's box threshold) and is assigned to
a landmark from the tokens above ``text_threshold`` (0.25, the official text threshold):

- ``mapping="span"`` (default, needs a fast tokenizer): by position. The tokenizer's character
  offsets say which prompt each token belongs to; the prompts with a token above
  ``text_threshold`` are the candidates. One candidate: that prompt. Several (the box answers
  "curtain" and "chair"): with ``merged="drop"`` (the default) none, so its points stay
  obstacles (safety: a "curtain person" box must not become a traversable curtain box); with
  ``merged="argmax"`` the prompt holding the most probable token, as the official
  ``remove_combined`` option does. No decoded text
  is involved, so fragments ("glass oil") and word pieces ("##van") map to their prompt.
- ``mapping="phrase"`` (the fallback for slow tokenizers): the phrase transformers'
  ``post_process_grounded_object_detection`` would decode, mapped with
  :func:`travnav.perception.phrases.match_phrase` (merged, empty and word-piece phrases map to
  none).

Boxes that map to no landmark are dropped and counted in ``last_dropped``.
"""

from __future__ import annotations

import os
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from travnav.errors import BackendError, ConfigError, InputError
from travnav.perception.hf import (
    HFDetector,
    check_threshold,
    cxcywh_to_xyxy,
    pil_images,
    to_detections,
)
from travnav.perception.phrases import match_phrase
from travnav.perception.types import Detection

#: The official Grounding DINO demo thresholds (box, text).
BOX_THRESHOLD = 0.35
TEXT_THRESHOLD = 0.25
MAPPINGS = ("span", "phrase")
MERGED = ("argmax", "drop")


def caption_piece(prompt: str) -> str:
    """A prompt as it goes into the caption: lower case, single spaces, and no "." or "?"
    (the model's phrase delimiters), so one prompt stays one phrase."""
    return " ".join(prompt.lower().replace(".", " ").replace("?", " ").split())


@dataclass(frozen=True)
class TextPass:
    """One caption the model reads: the global indices of its prompts, the caption text and
    each prompt's character span in it."""

    indices: tuple[int, ...]
    text: str
    spans: tuple[tuple[int, int], ...]

    @classmethod
    def build(cls, indices: Sequence[int], pieces: Sequence[str]) -> TextPass:
        spans, pos = [], 0
        for piece in pieces:
            spans.append((pos, pos + len(piece)))
            pos += len(piece) + 2  # ". "
        return cls(tuple(indices), ". ".join(pieces) + ".", tuple(spans))


def token_prompts(offsets: Sequence[tuple[int, int]], spans: Sequence[tuple[int, int]]
                  ) -> np.ndarray:
    """The local prompt index of each token (-1: [CLS], [SEP], the dots, padding), from the
    tokenizer's character offsets and the prompts' spans."""
    out = np.full(len(offsets), -1, dtype=np.int64)
    for t, (s, e) in enumerate(offsets):
        if e <= s:
            continue  # special tokens have (0, 0)
        for k, (a, b) in enumerate(spans):
            if a <= s < b:
                out[t] = k
                break
    return out


def grounded_boxes(probs: np.ndarray, boxes: np.ndarray, *, threshold: float,
                   text_threshold: float, token_prompt: np.ndarray | None = None,
                   phrase: Callable[[list[int]], str] | None = None,
                   input_ids: np.ndarray | None = None, prompts: Sequence[str] = (),
                   merged: str = "drop", size: tuple[int, int] = (1, 1),
                   drops: Counter[str] | None = None
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One image's model output -> (xyxy pixel boxes, scores, local prompt indices).

    ``probs`` (queries, max_text_len): sigmoid of the logits; ``boxes`` (queries, 4): relative
    cx, cy, w, h; ``size`` (height, width) of the image. Give ``token_prompt`` for span mapping,
    or ``phrase`` (token ids -> decoded text), ``input_ids`` and ``prompts`` for phrase
    mapping. Scores and boxes are what transformers' post-processing computes; unmapped boxes
    are counted in ``drops``.
    """
    drops = drops if drops is not None else Counter()
    scores = probs.max(axis=-1)
    keep = np.flatnonzero(scores > threshold)
    chosen: list[int] = []
    labels: list[int] = []
    for q in keep.tolist():
        p = probs[q]
        k: int | None
        if token_prompt is not None:
            k = _by_span(p, token_prompt, text_threshold, merged, drops)
        else:
            assert phrase is not None and input_ids is not None
            # transformers' get_phrases_from_posmap: the first and last positions never count
            pos = np.flatnonzero(p > text_threshold)
            pos = pos[(pos > 0) & (pos < p.shape[-1] - 1) & (pos < len(input_ids))]
            k = match_phrase(phrase([int(i) for i in input_ids[pos]]), prompts)
            if k is None:
                drops["unmatched"] += 1
        if k is not None:
            chosen.append(q)
            labels.append(k)
    H, W = size
    xyxy = cxcywh_to_xyxy(boxes[chosen].astype(np.float64)) * np.array([W, H, W, H], float)
    return xyxy.reshape(-1, 4), scores[chosen].astype(np.float64), np.array(labels, np.int64)


def _by_span(p: np.ndarray, token_prompt: np.ndarray, text_threshold: float, merged: str,
             drops: Counter[str]) -> int | None:
    n = int(token_prompt.max(initial=-1)) + 1
    tp = p[:len(token_prompt)]
    best = np.full(n, -np.inf)
    np.maximum.at(best, token_prompt[token_prompt >= 0], tp[token_prompt >= 0])
    cand = np.flatnonzero(best > text_threshold)
    if len(cand) == 1:
        return int(cand[0])
    if len(cand) == 0:
        drops["unmatched"] += 1
        return None
    if merged == "argmax":
        return int(cand[np.argmax(best[cand])])
    drops["merged"] += 1
    return None


class GroundingDinoDetector(HFDetector):
    """Grounding DINO from a local directory or the local Hugging Face cache.

    ``model``: a directory or repo id (default ``IDEA-Research/grounding-dino-tiny``; ``-base``
    works the same); ``threshold`` / ``text_threshold``: box and token thresholds; ``mapping``
    and ``merged``: how a box finds its landmark (module docstring); ``device``: auto, cpu,
    cuda; ``fp16``: half precision (default: on cuda only).
    """

    model_type = "grounding-dino"
    default_model = "IDEA-Research/grounding-dino-tiny"
    backend = "grounding-dino"

    def __init__(self, model: str | os.PathLike[str] | None = None, *,
                 threshold: float = BOX_THRESHOLD, text_threshold: float = TEXT_THRESHOLD,
                 mapping: str = "span", merged: str = "drop", device: str = "auto",
                 fp16: bool | None = None, batch_size: int = 4,
                 cache_dir: str | os.PathLike[str] | None = None) -> None:
        self.threshold = check_threshold(threshold, "threshold")
        self.text_threshold = check_threshold(text_threshold, "text_threshold")
        if mapping not in MAPPINGS:
            raise ConfigError(f"expected one of {MAPPINGS}", field="mapping", value=mapping)
        if merged not in MERGED:
            raise ConfigError(f"expected one of {MERGED}", field="merged", value=merged)
        self.merged = merged
        super().__init__(model, device=device, fp16=fp16, batch_size=batch_size,
                         cache_dir=cache_dir)
        self.tokenizer = self.processor.tokenizer
        self.max_text_len = int(getattr(self.model.config, "max_text_len", 256))
        # offsets need a fast (Rust) tokenizer; otherwise map decoded phrases
        self.mapping = mapping if getattr(self.tokenizer, "is_fast", False) else "phrase"

    def _classes(self) -> tuple[Any, Any]:
        t = self.transformers
        return t.AutoProcessor, t.AutoModelForZeroShotObjectDetection

    def passes(self, prompts: Sequence[str]) -> list[TextPass]:
        """The captions for ``prompts``: in order, as many per caption as fit in
        ``max_text_len`` tokens with [CLS], [SEP] and one dot per prompt."""
        pieces = [caption_piece(p) for p in prompts]
        out: list[TextPass] = []
        cur: list[int] = []
        used = 2  # [CLS] ... [SEP]
        for k, piece in enumerate(pieces):
            if not piece:
                raise InputError(f"prompts[{k}]: {prompts[k]!r} has no words for the caption")
            n = len(self.tokenizer(piece, add_special_tokens=False)["input_ids"]) + 1
            if n + 2 > self.max_text_len:
                raise InputError(f"prompts[{k}]: {n - 1} tokens, more than the "
                                 f"{self.max_text_len - 3} one Grounding DINO phrase can hold")
            if cur and used + n > self.max_text_len:
                out.append(TextPass.build(cur, [pieces[i] for i in cur]))
                cur, used = [], 2
            cur.append(k)
            used += n
        if cur:
            out.append(TextPass.build(cur, [pieces[i] for i in cur]))
        return out

    def _detect_chunk(self, images: list[np.ndarray], prompts: list[str],
                      drops: Counter[str]) -> list[list[Detection]]:
        torch = self.torch
        pils = pil_images(images)
        per_image: list[list[tuple[np.ndarray, np.ndarray, np.ndarray]]] = [[] for _ in images]
        for tp in self.passes(prompts):
            inputs = self.processor(images=pils, text=[tp.text] * len(pils), return_tensors="pt")
            ids = inputs["input_ids"][0].cpu().numpy()
            if len(ids) > self.max_text_len:
                raise BackendError(f"grounding-dino: caption of {len(ids)} tokens exceeds "
                                   f"{self.max_text_len} (tokenizer and model disagree)")
            token_prompt = self._token_prompts(tp, ids)
            out = self._forward(inputs)
            probs = torch.sigmoid(out.logits.float()).cpu().numpy()
            boxes = out.pred_boxes.float().cpu().numpy()
            local_prompts = [prompts[i] for i in tp.indices]
            glob = np.array(tp.indices, dtype=np.int64)
            for b, im in enumerate(images):
                xyxy, scores, local = grounded_boxes(
                    probs[b], boxes[b], threshold=self.threshold,
                    text_threshold=self.text_threshold, token_prompt=token_prompt,
                    phrase=self.tokenizer.decode, input_ids=ids, prompts=local_prompts,
                    merged=self.merged, size=im.shape[:2], drops=drops)
                per_image[b].append((xyxy, scores, glob[local]))
        result = []
        for im, parts in zip(images, per_image, strict=True):
            xyxy = np.concatenate([p[0] for p in parts])
            scores = np.concatenate([p[1] for p in parts])
            idx = np.concatenate([p[2] for p in parts])
            result.append(to_detections(xyxy, scores, idx, prompts, im.shape[1], im.shape[0],
                                        drops))
        return result

    def _token_prompts(self, tp: TextPass, ids: np.ndarray) -> np.ndarray | None:
        """Span mapping's token -> local prompt table, or None for phrase mapping (chosen, or
        the tokenizer gives no offsets or disagrees with the processor's ids)."""
        if self.mapping != "span":
            return None
        try:
            enc = self.tokenizer(tp.text, return_offsets_mapping=True)
        except (NotImplementedError, ValueError, TypeError):
            return None
        if list(enc["input_ids"]) != ids.tolist():
            return None
        return token_prompts([tuple(o) for o in enc["offset_mapping"]], tp.spans)
