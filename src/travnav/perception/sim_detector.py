"""A simulated open-vocabulary detector: plays the VLM's part from the renderer's object-id image.

For each prompt phrase it returns a box (and pixel mask) for every visible object whose name or
one of its aliases matches the phrase, with a seeded noise model (box jitter, missed
detections, a wide object split into two boxes as the paper saw with a curtain, false positives
on a nearby object). It implements the :class:`~travnav.perception.types.Detector` protocol.

The detector only sees what the simulator rendered: call :meth:`SimDetector.observe` with the
RGB image and its object-id image, then :meth:`detect` with that same RGB array.
"""

from __future__ import annotations

import math
import threading
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from pydantic import field_validator

from travnav.errors import BackendError, ConfigError, InputError, config_dataclass
from travnav.names import covers
from travnav.perception.types import Detection


def phrase_matches(prompt: str, name: str) -> bool:
    """True when ``prompt`` names ``name`` (:func:`travnav.names.covers`: "curtain" matches
    "blue curtain"; "red curtain" does not)."""
    return covers(prompt, name)


@config_dataclass
class DetectorNoise:
    """Seeded noise. By default no geometric noise, and scores spread as Grounding DINO's
    are around its 0.35 box threshold (mean 0.6, std 0.1: about one true detection in six
    falls under the segmentation's 0.5 traversable gate, one in 200 under 0.35 and is not
    returned); ``score=0.9,score_std=0`` is a perfect detector.

    jitter: std of box centre/size noise in pixels; miss: probability a true detection is
    dropped; split: probability a wide object (wider than ``split_min_frac`` of the image) comes
    back as two boxes; fp: probability per prompt of a false positive on a nearby visible
    object; score / score_std: mean and spread of a true detection's score (a draw below
    ``threshold`` is not returned, as a real detector drops it); false positives score just
    above the threshold; seed: the random seed.
    """

    jitter: float = 0.0
    miss: float = 0.0
    split: float = 0.0
    split_min_frac: float = 0.25
    fp: float = 0.0
    score: float = 0.6
    score_std: float = 0.1
    threshold: float = 0.35
    seed: int = 0

    @field_validator("miss", "split", "fp", "score", "threshold")
    @classmethod
    def _probability(cls, v: float) -> float:
        if not 0.0 <= v <= 1.0:
            raise ValueError("must be a probability in [0, 1]")
        return v

    @field_validator("score_std", "jitter")
    @classmethod
    def _spread(cls, v: float) -> float:
        if not (math.isfinite(v) and v >= 0):
            raise ValueError("must be a finite number >= 0")
        return v

    @field_validator("split_min_frac")
    @classmethod
    def _fraction(cls, v: float) -> float:
        if not 0 < v <= 1:
            raise ValueError("must be a fraction of the image width in (0, 1]")
        return v

    @field_validator("seed")
    @classmethod
    def _seed(cls, v: int) -> int:
        if v < 0:
            raise ValueError("must be an integer >= 0")
        return v

    @classmethod
    def parse(cls, text: str) -> DetectorNoise:
        """Parse "jitter=2,miss=0.1,split=0.5,fp=0.05,seed=3" (any subset; "" or "none" = 0)."""
        text = text.strip()
        if text in ("", "none", "0"):
            return cls()
        known = {f.name: f.type for f in fields(cls)}
        source = f"detector noise {text!r}"
        kw: dict[str, Any] = {}  # keys checked against the fields above
        for item in text.split(","):
            key, sep, val = item.partition("=")
            key = key.strip()
            if not sep or key not in known:  # the spec's syntax: bad input, as parse_xy's
                raise InputError(f"{source}: expected key=value with keys "
                                 f"{', '.join(known)}, got {item.strip()!r}")
            try:
                kw[key] = int(val) if key == "seed" else float(val)
            except ValueError:
                raise InputError(f"{source}: {key} must be "
                                 f"{'an integer' if key == 'seed' else 'a number'}, got "
                                 f"{val.strip()!r}") from None
        try:
            return cls(**kw)
        except ConfigError as exc:  # the spec, not the class, is what the user wrote
            raise ConfigError(exc.message, source=source, field=exc.field,
                              value=exc.value) from None


@dataclass(frozen=True)
class CatalogueEntry:
    """A detectable object: its name and the other words a detector would match it by."""

    name: str
    aliases: tuple[str, ...] = ()

    def matches(self, prompt: str) -> bool:
        return any(phrase_matches(prompt, n) for n in (self.name, *self.aliases))


class SimDetector:
    """Detector over rendered object-id images. ``catalogue[i]`` describes object id ``i``.

    Like Grounding DINO it returns boxes only; ``masks=True`` adds each object's pixel mask
    (what a promptable segmenter such as SAM would add)."""

    def __init__(self, catalogue: Sequence[CatalogueEntry], noise: DetectorNoise | None = None,
                 min_pixels: int = 12, masks: bool = False) -> None:
        self.catalogue = list(catalogue)
        self.masks = bool(masks)
        self.noise = noise or DetectorNoise()
        self.min_pixels = int(min_pixels)
        self._rng = np.random.default_rng(self.noise.seed)
        # The last few observed (image, object ids), by the image's identity, so a detector
        # running behind on a worker thread (travnav.perception.runner) finds its frame.
        self._observed: OrderedDict[int, tuple[np.ndarray, np.ndarray]] = OrderedDict()
        self._lock = threading.Lock()

    #: How many observed images are kept for a detector running behind.
    KEEP = 8

    def observe(self, image: np.ndarray, object_ids: np.ndarray) -> None:
        """Register the object-id image rendered together with ``image``."""
        if object_ids.shape != image.shape[:2]:
            raise InputError(f"SimDetector.observe: object_ids shape {object_ids.shape} does not "
                             f"match the image's {image.shape[:2]}")
        with self._lock:
            self._observed[id(image)] = (image, object_ids)
            self._observed.move_to_end(id(image))
            while len(self._observed) > self.KEEP:
                self._observed.popitem(last=False)

    def detect(self, image: np.ndarray, prompts: list[str]) -> list[Detection]:
        with self._lock:
            seen = self._observed.get(id(image))
        if seen is None or seen[0] is not image:
            raise BackendError("SimDetector can only detect on an image recently passed to "
                               "observe() (it reads the renderer's object-id image, not pixels)")
        ids = seen[1]
        W = ids.shape[1]
        visible = {int(i): ids == i for i in np.unique(ids) if 0 <= i < len(self.catalogue)}
        visible = {i: m for i, m in visible.items() if int(m.sum()) >= self.min_pixels}
        out: list[Detection] = []
        nz = self.noise
        for k, prompt in enumerate(prompts):
            matched = [i for i in sorted(visible) if self.catalogue[i].matches(prompt)]
            dets: list[Detection] = []
            for i in matched:
                if nz.miss and self._rng.random() < nz.miss:
                    continue
                mask = visible[i]
                cols = np.flatnonzero(mask.any(axis=0))
                if (nz.split and cols[-1] - cols[0] + 1 >= nz.split_min_frac * W
                        and self._rng.random() < nz.split):
                    cut = int(cols[0] + (cols[-1] - cols[0]) * self._rng.uniform(0.35, 0.65))
                    left, right = mask.copy(), mask.copy()
                    left[:, cut:] = False
                    right[:, :cut] = False
                    parts = [m for m in (left, right) if m.sum() >= self.min_pixels]
                else:
                    parts = [mask]
                for m in parts:
                    score = self._score()
                    if score is not None:
                        dets.append(self._box(prompt, m, score, k))
            if nz.fp and self._rng.random() < nz.fp:
                others = [i for i in visible if i not in matched]
                if others:
                    fp_score = nz.threshold if nz.score_std == 0 else max(
                        nz.threshold, min(0.99, float(self._rng.normal(nz.threshold + 0.05,
                                                                       0.05))))
                    dets.append(self._box(prompt, visible[self._nearest(others, matched, visible)],
                                          fp_score, k))
            out.extend(dets)
        return out

    def _score(self) -> float | None:
        """A true detection's score, or None when it falls below the box threshold."""
        nz = self.noise
        s = nz.score if nz.score_std == 0 else float(self._rng.normal(nz.score, nz.score_std))
        return None if s < nz.threshold else min(s, 0.99)

    @staticmethod
    def _centre(mask: np.ndarray) -> np.ndarray:
        ys, xs = np.nonzero(mask)
        return np.array([xs.mean(), ys.mean()])

    def _nearest(self, others: list[int], matched: list[int], visible: dict) -> int:
        """The visible non-matching object closest (in the image) to a matched one."""
        if not matched:
            return others[int(self._rng.integers(len(others)))]
        ref = np.mean([self._centre(visible[i]) for i in matched], axis=0)
        return min(others, key=lambda i: float(np.linalg.norm(self._centre(visible[i]) - ref)))

    def _box(self, label: str, mask: np.ndarray, score: float, index: int) -> Detection:
        ys, xs = np.nonzero(mask)
        x0, x1, y0, y1 = xs.min(), xs.max(), ys.min(), ys.max()
        # pixel i spans [i, i+1) (travnav.geometry's convention), so pixels x0..x1 span
        # [x0, x1 + 1)
        cx, cy = (x0 + x1 + 1) / 2.0, (y0 + y1 + 1) / 2.0
        w, h = float(x1 - x0 + 1), float(y1 - y0 + 1)
        j = self.noise.jitter
        mask = mask.copy()
        if j:
            dx, dy = self._rng.normal(0, j), self._rng.normal(0, j)
            cx, cy = cx + dx, cy + dy
            w = max(1.0, w + self._rng.normal(0, j))
            h = max(1.0, h + self._rng.normal(0, j))
            mask = _shift(mask, int(round(dx)), int(round(dy)))  # the mask moves with the box
        return Detection(label=label, cx=float(cx), cy=float(cy), w=float(w), h=float(h),
                         score=score, mask=mask if self.masks else None, prompt_index=index)


def _shift(mask: np.ndarray, dx: int, dy: int) -> np.ndarray:
    """``mask`` moved by (dx, dy) pixels, filling with False (empty when moved off the image)."""
    out = np.zeros_like(mask)
    H, W = mask.shape
    if abs(dx) >= W or abs(dy) >= H:
        return out
    ys, yd = (slice(0, H - dy), slice(dy, H)) if dy >= 0 else (slice(-dy, H), slice(0, H + dy))
    xs, xd = (slice(0, W - dx), slice(dx, W)) if dx >= 0 else (slice(-dx, W), slice(0, W + dx))
    out[yd, xd] = mask[ys, xs]
    return out
