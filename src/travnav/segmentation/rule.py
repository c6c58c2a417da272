"""The paper's point segmentation rule (its eq. 3), travnav's safety rules and two opt-in
refinements.

A point is **traversable** iff it is valid (projected into the image), lies inside at least
one detection region, and *every* region containing it belongs to a traversable landmark
(``attributes[label]`` is True). Everything else that is finite is **untraversable**: points
in an untraversable region, in a traversable and an untraversable region at once, in no
region (the environment), outside the image or behind the camera. A label missing from
``attributes`` counts as untraversable (safety).

Region membership (pixel convention of :mod:`travnav.geometry.projection`): a valid point
belongs to the pixel ``(floor(u), floor(v))``, pixel ``(i, j)`` covering
``[i, i+1) x [j, j+1)``. The lookup works per pixel, so boxes are rasterised conservatively:
a *traversable* box ``[x_min, x_max) x [y_min, y_max)`` covers only the pixels it contains
whole, an *untraversable* one every pixel it touches; boxes are clipped to the image. Hence a
point reported traversable satisfies eq. 3 at its exact (u, v); a point within a pixel of a
traversable box's edge may be reported untraversable (safe). With ``use_masks`` a detection's
mask (``mask[j, i]`` True) replaces its box. Before rasterising, the safety rules of
:class:`SegmentationOptions` (on by default) grow the regions to avoid, shrink the traversable
ones and drop unconfident traversable detections; ``SegmentationOptions.paper()`` is eq. 3 on
the detections as given.

``decided_by[i]`` is the detection that decided point ``i``: for a traversable point the
highest-scoring traversable region containing it; for a point in an untraversable region
the highest-scoring untraversable region containing it; -1 for points in no region.
:meth:`Segmentation.detections_at` lists every region containing a point.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from pydantic import field_validator
from scipy.ndimage import binary_dilation, binary_erosion

from travnav.errors import InputError, config_dataclass
from travnav.geometry.projection import Projection
from travnav.names import normalise
from travnav.perception.types import Detection
from travnav.segmentation._raster import direct_kernel, segment_kernel
from travnav.segmentation._seams import joined_pixels, touching_groups
from travnav.segmentation.depth_gate import depth_gate


@config_dataclass
class SegmentationOptions:
    """The safety rules and refinements beyond the paper.

    The three safety rules are on by default, so every caller (navigator, benchmarks, a
    user's script) gets the same safe rule; :meth:`paper` turns them off (the paper's eq. 3):

    ``avoid_margin_px`` grows the box (and mask) of every detection that is *not* a
    traversable landmark by that many pixels on each side: a detector's box ends within a
    pixel of the object's silhouette, and points on its very edge must not fall into a
    neighbouring traversable box. ``trust_margin_px`` shrinks the box (and erodes the mask) of
    every *traversable* detection by that many pixels on each side: a region's rim is where a
    detector is least sure, so a point there stays untraversable (a region shrunk to nothing
    clears nothing). ``rim_abstains`` (off by default): the trust margin *outside* a
    traversable box abstains too (:attr:`Segmentation.uncertain`): under 2 px box jitter it
    lets a narrow doorway's curtain open, at a measured safety cost (docs/eval.md).
    ``min_traversable_score``: a traversable detection scoring below it
    clears nothing (its points stay untraversable), while a detection to avoid counts at any
    score (0.5 by default, above Grounding DINO's usual 0.35 box threshold).

    ``seam_gap_px``: regions of one traversable landmark at most this many pixels apart are
    joined as if they touched (box jitter opens gaps of a few pixels between strips of a
    strip door, or between the halves of a split curtain; see :mod:`._seams`).

    ``gap_abstains`` (on by default): points in the horizontal gap between two boxes of one
    traversable landmark on the same rows, no wider than the narrower box, abstain (the
    strip or panel the detector missed in this frame between two it found), except within
    the trust margin of either box; wider gaps stay undetected.

    ``use_masks`` (off by default): use a detection's pixel mask instead of its box where it
    has one.
    ``depth_gate_m`` (0.15 m by default, None turns it off): inside a traversable region only
    points within this many metres of the region's surface (the nearest dense depth cluster
    that spans the region) stay traversable (see
    :func:`travnav.segmentation.depth_gate.depth_gate`), so a wall seen through or beside a
    loose box is not cleared. ``depth_gate_min_points`` / ``depth_gate_min_fraction``: how
    dense (absolute / as a fraction of the region's points) a cluster must be;
    ``depth_gate_min_coverage`` what fraction of the region's width the surface must span
    (a chair in front of a curtain spans less of the curtain's box, and is gated).
    """

    use_masks: bool = False
    depth_gate_m: float | None = 0.15
    depth_gate_min_points: int = 3
    depth_gate_min_fraction: float = 0.1
    depth_gate_min_coverage: float = 0.5
    avoid_margin_px: float = 2.0
    trust_margin_px: float = 4.0
    rim_abstains: bool = False
    seam_gap_px: int = 4
    gap_abstains: bool = True
    min_traversable_score: float = 0.5

    @classmethod
    def paper(cls, **changes: object) -> SegmentationOptions:
        """The paper's rule: eq. 3 on the detections as given, no margins, no score gate, no
        depth gate."""
        base: dict[str, Any] = {"avoid_margin_px": 0.0, "trust_margin_px": 0.0,
                                "min_traversable_score": 0.0, "depth_gate_m": None,
                                "gap_abstains": False}
        base.update(changes)  # values are validated by the constructor
        return cls(**base)

    @field_validator("avoid_margin_px", "trust_margin_px")
    @classmethod
    def _margin(cls, value: float) -> float:
        if not (math.isfinite(value) and value >= 0):
            raise ValueError("must be a finite number >= 0 (pixels)")
        return value

    @field_validator("min_traversable_score", "depth_gate_min_fraction",
                     "depth_gate_min_coverage")
    @classmethod
    def _fraction(cls, value: float) -> float:
        if not 0.0 <= value <= 1.0:
            raise ValueError("must be in [0, 1]")
        return value

    @field_validator("depth_gate_m")
    @classmethod
    def _gate(cls, gate: float | None) -> float | None:
        if gate is not None and not (math.isfinite(gate) and gate > 0):
            raise ValueError("must be None or a finite number > 0 (metres)")
        return gate

    @field_validator("seam_gap_px")
    @classmethod
    def _gap(cls, n: int) -> int:
        if not 0 <= n <= 16:  # a wide gap would join separate objects of one name
            raise ValueError("must be an integer in [0, 16] (pixels)")
        return n

    @field_validator("depth_gate_min_points")
    @classmethod
    def _points(cls, n: int) -> int:
        if n < 1:
            raise ValueError("must be an integer >= 1")
        return n


@dataclass(frozen=True)
class _Regions:
    """Detection regions as pixel rectangles (exclusive ends) or flat mask pixel lists."""

    traversable: np.ndarray  # bool (M,)
    x0: np.ndarray
    x1: np.ndarray
    y0: np.ndarray
    y1: np.ndarray
    is_mask: np.ndarray  # bool (M,)
    mask_pix: np.ndarray  # int32, concatenated flat pixel indices of the masks
    mask_off: np.ndarray  # int64 (M + 1,), mask d is mask_pix[mask_off[d]:mask_off[d + 1]]
    width: int


@dataclass(frozen=True)
class Segmentation:
    """Per-point result of :func:`segment` (arrays aligned with the projected points).

    ``traversable`` and ``untraversable`` are disjoint; their union is the finite points.
    ``uncertain`` (a subset of ``untraversable``) marks the points the detections neither
    clear nor condemn: inside a traversable detection that the safety rules set aside (its
    trust-margin band, a score under the gate), with ``rim_abstains`` also within the trust
    margin outside its box (a box's rim is uncertain both ways: a jittered box that ends 2 px
    short of a curtain's edge in one frame is no evidence that the edge is solid), or
    with ``gap_abstains`` also in the gap between two boxes of one landmark (a strip missed
    between two found), or anywhere in a frame in which no
    traversable detection survived the rules (a missed detection). They stay untraversable
    (the obstacle layer marks them) but carry no evidence against traversability over time
    (the action-aware layer abstains on them), so a missed frame does not undo what earlier
    frames saw. Points in an untraversable detection and depth-gated points are never
    uncertain.
    ``undetected`` (a subset of ``untraversable``, disjoint from ``uncertain``) marks the
    points in the image that no detection region holds (the environment, a landmark the
    detector missed in this frame, the rim of a box that ended short of its object): a
    detector misses a landmark in some frames and jitters its box by a few pixels, so no
    detection is weaker evidence than a detection that condemns a point, and the
    action-aware layer weighs it with ``evidence_undetected_hit``. A point outside the image
    or behind the camera was never judged and still counts in full (safety).
    ``decided_by`` (int32) is the deciding detection's index into the ``detections`` given
    to :func:`segment`, -1 for none. ``gated`` marks points of a traversable region that the
    depth gate turned untraversable (their ``decided_by`` is that region);
    ``gate_depths`` maps each gated region's index to its cluster depth (m).
    """

    traversable: np.ndarray
    untraversable: np.ndarray
    decided_by: np.ndarray
    gated: np.ndarray
    n_traversable: int
    n_untraversable: int
    n_nonfinite: int
    n_gated: int
    gate_depths: dict[int, float] = field(default_factory=dict)
    uncertain: np.ndarray | None = None
    undetected: np.ndarray | None = None
    _pixel: np.ndarray | None = field(default=None, repr=False, compare=False)
    _regions: _Regions | None = field(default=None, repr=False, compare=False)

    def __len__(self) -> int:
        return int(self.traversable.shape[0])

    def detections_at(self, i: int) -> tuple[int, ...]:
        """Indices of every detection region that counts for point ``i`` (empty if none or
        if the point is not valid), in input order: traversable boxes containing its whole
        pixel, untraversable ones touching it, masks holding it. O(M) for one point: for
        explanations."""
        if self._pixel is None or self._regions is None:
            return ()
        p = int(self._pixel[i])
        if p < 0:
            return ()
        r = self._regions
        px, py = p % r.width, p // r.width
        hits = []
        for d in range(r.traversable.shape[0]):
            if r.is_mask[d]:
                pix = r.mask_pix[r.mask_off[d]:r.mask_off[d + 1]]
                k = int(np.searchsorted(pix, p))
                inside = k < pix.shape[0] and int(pix[k]) == p
            else:
                inside = bool(r.x0[d] <= px < r.x1[d] and r.y0[d] <= py < r.y1[d])
            if inside:
                hits.append(d)
        return tuple(hits)


def _flag(value: object, where: str) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)) and int(value) in (0, 1):
        return bool(value)
    raise InputError(f"{where} must be a bool (traversable), got {value!r}")


class _Attributes:
    """Looks a detection's traversability up: by ``prompt_index`` in a sequence of flags (one
    per prompt), or by normalised label in a name -> flag mapping ("Curtains" finds
    "curtain"). Anything not found is untraversable (safety); two names that normalise alike
    but disagree count as untraversable."""

    def __init__(self, attributes: Mapping[str, bool] | Sequence[bool]) -> None:
        self.by_index: list[bool] | None = None
        self.by_name: dict[str, bool] = {}
        if isinstance(attributes, Mapping):
            for name, value in attributes.items():
                if not isinstance(name, str):
                    raise InputError(f"attributes: keys must be landmark names, got {name!r}")
                flag = _flag(value, f"attributes[{name!r}]")
                key = normalise(name)
                self.by_name[key] = self.by_name.get(key, flag) and flag
        elif isinstance(attributes, Sequence) and not isinstance(attributes, (str, bytes)):
            self.by_index = [_flag(v, f"attributes[{i}]") for i, v in enumerate(attributes)]
        else:
            raise InputError(f"attributes must be a mapping name -> bool or a sequence of bool "
                             f"per prompt, got {type(attributes).__name__}")

    def key(self, det: Detection) -> object:
        """What a detection names: its prompt index, or its normalised label."""
        return det.prompt_index if self.by_index is not None else normalise(det.label)

    def traversable(self, det: Detection, i: int) -> bool:
        if self.by_index is not None:
            k = det.prompt_index
            if k is None:
                return False
            if isinstance(k, bool) or not isinstance(k, (int, np.integer)):
                raise InputError(f"detections[{i}].prompt_index must be an integer, got {k!r}")
            return 0 <= int(k) < len(self.by_index) and self.by_index[int(k)]
        return self.by_name.get(normalise(det.label), False)


def _number(i: int, name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputError(f"detections[{i}].{name} must be a number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise InputError(f"detections[{i}].{name} must be finite, got {value!r}")
    return x


def _margin_mask(mask: np.ndarray, margin: float, grow: bool) -> np.ndarray:
    """Dilate (grow) or erode a mask by ``margin`` pixels with a square structuring element."""
    if margin <= 0:
        return mask
    r = int(np.ceil(margin))
    structure = np.ones((2 * r + 1, 2 * r + 1), bool)
    return binary_dilation(mask, structure=structure) if grow else binary_erosion(
        mask, structure=structure)


def _regions(detections: Sequence[Detection], attributes: Mapping[str, bool] | Sequence[bool],
             width: int, height: int, opts: SegmentationOptions
             ) -> tuple[_Regions, np.ndarray]:
    """Validate the detections and turn them into clipped pixel regions after the safety
    rules (score gate, margins); also returns the processing order (highest score first,
    stable). A traversable detection the rules reject becomes an empty region, so indices
    into ``detections`` stay valid."""
    m = len(detections)
    lookup = _Attributes(attributes)
    trav = np.zeros(m, dtype=np.bool_)
    bounds = np.zeros((4, m), dtype=np.int64)
    is_mask = np.zeros(m, dtype=np.bool_)
    scores = np.zeros(m)
    masks: list[np.ndarray] = []
    offsets = np.zeros(m + 1, dtype=np.int64)
    keys: list[object | None] = [None] * m  # accepted traversable regions, for the seams
    raw_rects = np.zeros((m, 4), dtype=np.int64)
    raw_masks: dict[int, np.ndarray] = {}
    for i, det in enumerate(detections):
        if not isinstance(det, Detection):
            raise InputError(f"detections[{i}] must be a Detection, got {type(det).__name__}")
        if not isinstance(det.label, str):
            raise InputError(f"detections[{i}].label must be a string, got {det.label!r}")
        cx, cy = _number(i, "cx", det.cx), _number(i, "cy", det.cy)
        w, h = _number(i, "w", det.w), _number(i, "h", det.h)
        scores[i] = _number(i, "score", det.score)
        for name, size in (("w", w), ("h", h)):
            if size <= 0:
                raise InputError(f"detections[{i}] ({det.label!r}): box {name} must be > 0 "
                                 f"pixels, got {size!r}")
        trav[i] = lookup.traversable(det, i)
        margin = opts.trust_margin_px if trav[i] else opts.avoid_margin_px
        if (trav[i] and margin > 0 and scores[i] >= opts.min_traversable_score
                and not (opts.use_masks and det.mask is not None)):
            # its box as given, for joining it with touching boxes of its landmark: a strip
            # seen edge-on may be too narrow for the margin alone, not within the door
            raw = np.array([math.ceil(cx - w / 2), math.floor(cx + w / 2),
                            math.ceil(cy - h / 2), math.floor(cy + h / 2)], dtype=np.float64)
            if raw[1] > raw[0] and raw[3] > raw[2]:
                keys[i] = lookup.key(det)
                raw_rects[i] = np.clip(raw, -2 * width - 2 * height, 3 * width + 3 * height)
        if trav[i] and (not scores[i] >= opts.min_traversable_score
                        or w <= 2 * margin or h <= 2 * margin):
            offsets[i + 1] = offsets[i]  # clears nothing: an empty box region
            continue
        if opts.use_masks and det.mask is not None:
            mask = np.asarray(det.mask)
            if mask.shape != (height, width):
                raise InputError(f"detections[{i}] ({det.label!r}): mask shape {mask.shape} "
                                 f"does not match the image ({height}, {width})")
            if mask.dtype != np.bool_:
                if mask.dtype.kind not in "iu" or not np.isin(mask, (0, 1)).all():
                    raise InputError(f"detections[{i}] ({det.label!r}): mask must be boolean "
                                     f"(or 0/1), got dtype {mask.dtype}")
                mask = mask.astype(np.bool_)
            if trav[i] and margin > 0:
                raw_masks[i] = np.flatnonzero(mask).astype(np.int32)
                cols, rows = raw_masks[i] % width, raw_masks[i] // width
                if raw_masks[i].size:
                    keys[i] = lookup.key(det)
                    raw_rects[i] = (cols.min(), cols.max() + 1, rows.min(), rows.max() + 1)
            mask = _margin_mask(mask, margin, grow=not trav[i])
            pix = np.flatnonzero(mask).astype(np.int32)
            is_mask[i] = True
            masks.append(pix)
            offsets[i + 1] = offsets[i] + pix.shape[0]
            continue
        offsets[i + 1] = offsets[i]
        # Pixel i covers [i, i+1). A point's pixel stands for every position inside it, so
        # boxes are rasterised conservatively: a traversable box covers only the pixels it
        # contains whole (ceil(x_min) <= i < floor(x_max)), an untraversable one every pixel it
        # touches (floor(x_min) <= i < ceil(x_max)). Then a point reported traversable is
        # inside a traversable box and outside every untraversable one at its exact (u, v).
        # Clip in float first so huge boxes cannot overflow the int cast.
        grow = -margin if trav[i] else margin
        lo = np.array([cx - w / 2 - grow, cy - h / 2 - grow])
        hi = np.array([cx + w / 2 + grow, cy + h / 2 + grow])
        lo, hi = (np.ceil(lo), np.floor(hi)) if trav[i] else (np.floor(lo), np.ceil(hi))
        edges = np.array([lo[0], hi[0], lo[1], hi[1]])
        np.clip(edges, 0, [width, width, height, height], out=edges)
        bounds[:, i] = edges.astype(np.int64)
    if any(k is not None for k in keys):
        _join_seams(keys, raw_rects, raw_masks, scores, opts.trust_margin_px, width, height,
                    bounds, is_mask, masks, offsets, opts.seam_gap_px)
    mask_pix = np.concatenate(masks) if masks else np.zeros(0, dtype=np.int32)
    order = np.argsort(-scores, kind="stable").astype(np.int64)
    regions = _Regions(trav, bounds[0], bounds[1], bounds[2], bounds[3], is_mask, mask_pix,
                       offsets, width)
    return regions, order


def _join_seams(keys: list[object | None], raw_rects: np.ndarray,
                raw_masks: dict[int, np.ndarray], scores: np.ndarray, margin: float,
                width: int, height: int, bounds: np.ndarray, is_mask: np.ndarray,
                masks: list[np.ndarray], offsets: np.ndarray, gap: int = 0) -> None:
    """Join touching traversable regions of one landmark (see :mod:`._seams`), in place: the
    best-scoring member becomes a mask region of the eroded union, the others empty."""
    groups = touching_groups(keys, raw_rects, gap)
    if not groups:
        return
    m = len(keys)
    every = np.concatenate(masks) if masks else np.zeros(0, dtype=np.int32)
    per = [every[offsets[i]:offsets[i + 1]] for i in range(m)]  # one entry per detection
    for g in groups:
        best = max(g, key=lambda i: (scores[i], -i))
        pix = joined_pixels(g, raw_rects, raw_masks, margin, width, height, gap)
        for i in g:
            per[i] = np.zeros(0, dtype=np.int32)
            is_mask[i] = i == best
            bounds[:, i] = 0
        per[best] = pix
    masks[:] = per
    for i in range(m):
        offsets[i + 1] = offsets[i] + per[i].shape[0]


def _region_widths(r: _Regions) -> np.ndarray:
    """Width in pixels of each region: its box, or its mask's column extent."""
    widths = (r.x1 - r.x0).astype(np.float64)
    for d in np.flatnonzero(r.is_mask):
        pix = r.mask_pix[r.mask_off[d]:r.mask_off[d + 1]]
        cols = pix % r.width
        widths[d] = float(cols.max() - cols.min() + 1) if cols.size else 0.0
    return widths


def _check_projection(projection: Projection) -> None:
    if not isinstance(projection, Projection):
        raise InputError(f"projection must be a travnav.geometry.Projection, got "
                         f"{type(projection).__name__}")
    n = projection.pixel.shape[0]
    for name in ("u", "v", "depth", "valid", "finite"):
        arr = getattr(projection, name)
        if arr.ndim != 1 or arr.shape[0] != n:
            raise InputError(f"projection.{name} has shape {arr.shape}, expected ({n},)")
    if projection.pixel.dtype != np.int32 or projection.finite.dtype != np.bool_:
        raise InputError("projection.pixel must be int32 and projection.finite bool; build "
                         "it with travnav.geometry.project or Projection.from_uv")


def segment(projection: Projection, detections: Sequence[Detection],
            attributes: Mapping[str, bool] | Sequence[bool],
            options: SegmentationOptions | None = None) -> Segmentation:
    """Split projected points into traversable / untraversable by the detections (eq. 3).

    ``attributes``: traversable True/False per prompt (a sequence indexed by each detection's
    ``prompt_index``, what the navigator passes), or a mapping landmark name -> flag such as
    ``ParseResult.attributes`` (matched to each detection's label after
    :func:`travnav.names.normalise`). See the module docstring for the exact rule.
    """
    opts = options if options is not None else SegmentationOptions()
    if not isinstance(opts, SegmentationOptions):
        raise InputError(f"options must be SegmentationOptions, got {type(opts).__name__}")
    _check_projection(projection)
    if isinstance(detections, (str, bytes)) or not isinstance(detections, Sequence):
        raise InputError(f"detections must be a sequence of Detection, got "
                         f"{type(detections).__name__}")
    n = projection.pixel.shape[0]
    finite = projection.finite
    n_nonfinite = int(n - np.count_nonzero(finite))
    regions, order = _regions(detections, attributes, projection.width, projection.height,
                              opts)
    if len(detections) == 0:  # fast path: everything finite is the environment
        trav = np.zeros(n, dtype=np.bool_)
        untrav = finite.copy()
        decided = np.full(n, -1, dtype=np.int32)
    else:
        trav, untrav, decided = _run(projection, regions, order)
    gated = np.zeros(n, dtype=np.bool_)
    gate_depths: dict[int, float] = {}
    if opts.depth_gate_m is not None and trav.any():
        gated, gate_depths = depth_gate(trav, decided, projection.depth, opts.depth_gate_m,
                                        opts.depth_gate_min_points,
                                        opts.depth_gate_min_fraction, projection.u,
                                        _region_widths(regions), opts.depth_gate_min_coverage)
        trav &= ~gated
        untrav |= gated
    n_trav = int(np.count_nonzero(trav))
    uncertain = _uncertain(projection, detections, attributes, opts, regions, untrav, decided,
                           gated)
    # in the image, in no region, not an abstention: the environment, or a landmark missed
    undetected = untrav & (decided < 0) & ~uncertain & projection.valid
    return Segmentation(trav, untrav, decided, gated, n_trav, int(n - n_nonfinite - n_trav),
                        n_nonfinite, int(np.count_nonzero(gated)), gate_depths, uncertain,
                        undetected, projection.pixel, regions)


def _uncertain(projection: Projection, detections: Sequence[Detection],
               attributes: Mapping[str, bool] | Sequence[bool], opts: SegmentationOptions,
               regions: _Regions, untrav: np.ndarray, decided: np.ndarray,
               gated: np.ndarray) -> np.ndarray:
    """The untraversable points no detection condemned (see :class:`Segmentation`)."""
    condemned = gated.copy()
    hit = decided >= 0
    condemned[hit] |= ~regions.traversable[decided[hit]]
    candidates = untrav & ~condemned
    accepted = regions.traversable & (
        (regions.x1 > regions.x0) & (regions.y1 > regions.y0)
        | (regions.is_mask & (np.diff(regions.mask_off) > 0)))
    if not accepted.any():
        return candidates  # no traversable detection survived: this frame judges nothing
    trav_dets = [d for d, t in zip(detections, regions.traversable, strict=True) if t]
    if not candidates.any():
        return candidates
    # Where the traversable detections lie before the safety rules shrank or dropped them.
    raw_opts = SegmentationOptions.paper(use_masks=opts.use_masks)
    raw, raw_order = _regions(trav_dets, attributes, projection.width, projection.height,
                              raw_opts)
    band = int(math.ceil(opts.trust_margin_px)) if opts.rim_abstains else 0
    if band > 0:  # a box's rim is uncertain both ways: grow the boxes (not masks) by it
        box = ~raw.is_mask & (raw.x1 > raw.x0) & (raw.y1 > raw.y0)  # an empty box stays so
        grow = np.where(box, band, 0)
        raw = replace(raw, x0=np.maximum(raw.x0 - grow, 0),
                      x1=np.where(box, np.minimum(raw.x1 + grow, projection.width), raw.x1),
                      y0=np.maximum(raw.y0 - grow, 0),
                      y1=np.where(box, np.minimum(raw.y1 + grow, projection.height), raw.y1))
    in_raw, _, _ = _run(projection, raw, raw_order)
    if opts.gap_abstains:
        in_raw |= _between(projection, trav_dets, _Attributes(attributes),
                           opts.trust_margin_px)
    return candidates & in_raw


def _between(projection: Projection, detections: Sequence[Detection],
             lookup: _Attributes, margin: float) -> np.ndarray:
    """Points in the horizontal gap between two boxes of one landmark on the same rows, where
    the gap is no wider than the narrower box (both clipped to the image): a strip or a panel
    the detector missed in this frame between two it found (a missing strip's width). The gap
    is taken ``margin`` pixels (the trust margin) away from each box, so a solid edge touching
    a box shares no cell with the box's trusted points and keeps voting as undetected. A gap
    wider than the narrower box stays undetected; a wall between two doorways whose soft
    objects share a prompt abstains only when it is narrower than both of them in the image."""
    out = np.zeros(projection.pixel.shape[0], dtype=np.bool_)
    boxes: dict[object, list[tuple[float, float, float, float]]] = {}
    w = float(projection.width)
    for d in detections:
        x0, x1 = max(d.cx - d.w / 2, 0.0), min(d.cx + d.w / 2, w)
        if x1 > x0:
            boxes.setdefault(lookup.key(d), []).append(
                (x0, x1, d.cy - d.h / 2, d.cy + d.h / 2))
    u, v = projection.u, projection.v
    for group in boxes.values():
        for a in group:
            for b in group:
                gap = b[0] - a[1]
                if not 0 < gap <= min(a[1] - a[0], b[1] - b[0]):
                    continue
                y0, y1 = max(a[2], b[2]), min(a[3], b[3])
                if y1 > y0:
                    out |= (u >= a[1] + margin) & (u < b[0] - margin) & (v >= y0) & (v < y1)
    return out & projection.valid


#: Use the direct point x box test instead of the lookup table when points x boxes is at
#: most this fraction of the image's pixels (filling the table costs ~1 pass over pixels).
_DIRECT_MAX_WORK = 0.25


def _run(projection: Projection, regions: _Regions,
         order: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n, m = projection.pixel.shape[0], order.shape[0]
    npix = projection.width * projection.height
    if not regions.is_mask.any() and n * m <= _DIRECT_MAX_WORK * npix:
        trav, untrav, decided, n_bad = direct_kernel(
            projection.pixel, projection.finite, order, regions.traversable, regions.x0,
            regions.x1, regions.y0, regions.y1, projection.width, projection.height)
    else:
        trav, untrav, decided, n_bad = segment_kernel(
            projection.pixel, projection.finite, order, regions.traversable, regions.x0,
            regions.x1, regions.y0, regions.y1, regions.is_mask, regions.mask_pix,
            regions.mask_off, projection.width, projection.height)
    if n_bad:
        raise InputError(f"projection.pixel holds {n_bad} indices outside the "
                         f"{projection.width}x{projection.height} image")
    return trav, untrav, decided
