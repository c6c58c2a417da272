"""Segmentation's abstentions (``Segmentation.uncertain``): the untraversable points no
detection condemned, which the action-aware layer takes no evidence from."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from travnav.geometry import Projection
from travnav.perception.types import Detection
from travnav.segmentation import SegmentationOptions, segment

W, H = 64, 48
ATTR = {"curtain": True, "chair": False}
SAFE = SegmentationOptions(depth_gate_m=None)  # trust 4 px, avoid 2 px, score gate 0.5


def _proj(u, v) -> Projection:
    u = np.asarray(u, dtype=float)
    return Projection.from_uv(u, np.asarray(v, dtype=float), np.ones_like(u), W, H)


def test_a_frame_without_traversable_detections_judges_nothing() -> None:
    proj = _proj([10.0, 30.0, 50.0], [20.0, 20.0, 20.0])
    seg = segment(proj, [], ATTR, SAFE)
    assert seg.uncertain is not None
    np.testing.assert_array_equal(seg.uncertain, [True, True, True])
    # A low-scoring curtain (under the 0.5 gate) is set aside: still nothing judged.
    low = [Detection("curtain", 30, 24, 40, 40, score=0.4)]
    seg = segment(proj, low, ATTR, SAFE)
    assert not seg.traversable.any()
    np.testing.assert_array_equal(seg.uncertain, [True, True, True])


def test_points_of_an_untraversable_box_are_always_condemned() -> None:
    proj = _proj([10.0, 30.0], [20.0, 20.0])
    seg = segment(proj, [Detection("chair", 10, 20, 6, 6)], ATTR, SAFE)
    np.testing.assert_array_equal(seg.untraversable, [True, True])
    np.testing.assert_array_equal(seg.uncertain, [False, True])


def test_with_a_surviving_curtain_only_its_trust_band_abstains() -> None:
    # Curtain box u in [20, 40); trust margin 4 px keeps [24, 36). Points: inside, in the
    # band, outside the box, inside a chair box that overlaps the curtain.
    dets = [Detection("curtain", 30, 24, 20, 40, score=0.9), Detection("chair", 27, 24, 2, 4)]
    proj = _proj([30.0, 21.5, 50.0, 27.2], [30.0, 24.0, 24.0, 24.0])
    seg = segment(proj, dets, ATTR, SAFE)
    np.testing.assert_array_equal(seg.traversable, [True, False, False, False])
    np.testing.assert_array_equal(seg.uncertain, [False, True, False, False])


def test_depth_gated_points_are_condemned() -> None:
    # A person 1 m in front of a curtain 3 m away, inside the curtain's box: gated.
    u = np.concatenate([np.linspace(21, 39, 30), [30.0, 30.5, 31.0]])
    depth = np.concatenate([np.full(30, 3.0), [2.0, 2.0, 2.0]])
    proj = Projection.from_uv(u, np.full(u.shape, 24.0), depth, W, H)
    opts = SegmentationOptions(depth_gate_m=0.3)
    seg = segment(proj, [Detection("curtain", 30, 24, 20, 40, score=0.9)], ATTR, opts)
    assert seg.gated[-3:].all()
    assert not seg.uncertain[-3:].any()


coord = st.integers(0, 2 * W).map(lambda k: k / 2)
size = st.integers(2, 80).map(lambda k: k / 2)
detection = st.builds(Detection, label=st.sampled_from(["curtain", "chair", "stranger"]),
                      cx=coord, cy=coord, w=size, h=size,
                      score=st.sampled_from([0.3, 0.6, 0.9]))


def _in_box(det: Detection, u: float, v: float) -> bool:
    x0, y0, x1, y1 = det.xyxy
    px, py = np.floor(u), np.floor(v)
    return bool(x0 <= px and px + 1 <= x1 and y0 <= py and py + 1 <= y1)


@settings(max_examples=80, deadline=None)
@given(st.lists(detection, max_size=4), st.integers(0, 2**32 - 1))
def test_uncertain_matches_its_definition(dets, seed) -> None:
    """A direct reading of the rule: uncertain = untraversable, not condemned (in no
    untraversable region, not gated), and either no traversable detection survived the
    safety rules, or the point lies in a traversable detection's unshrunk box."""
    rng = np.random.default_rng(seed)
    u, v = rng.uniform(0, W, 40), rng.uniform(0, H, 40)
    proj = _proj(u, v)
    seg = segment(proj, dets, ATTR, SAFE)
    paper = segment(proj, dets, ATTR, SegmentationOptions.paper())
    trav_dets = [d for d in dets if ATTR.get(d.label) is True]
    survived = any(d.score >= SAFE.min_traversable_score
                   and d.w > 2 * SAFE.trust_margin_px and d.h > 2 * SAFE.trust_margin_px
                   and _nonempty_after_trust(d) for d in trav_dets)
    for i in range(len(u)):
        condemned = seg.decided_by[i] >= 0 and ATTR.get(dets[seg.decided_by[i]].label) is not True
        in_raw = any(_in_box(d, u[i], v[i]) for d in trav_dets)
        expect = bool(seg.untraversable[i]) and not condemned and (not survived or in_raw)
        assert bool(seg.uncertain[i]) is expect, (i, u[i], v[i])
    assert not (seg.uncertain & seg.traversable).any()
    assert paper.uncertain is not None


def _nonempty_after_trust(d: Detection) -> bool:
    """Whether the shrunk box, clipped to the image and rasterised to whole pixels, keeps a
    pixel (the segmentation's own raster rule)."""
    m = SAFE.trust_margin_px
    x0, x1 = np.ceil(d.cx - d.w / 2 + m), np.floor(d.cx + d.w / 2 - m)
    y0, y1 = np.ceil(d.cy - d.h / 2 + m), np.floor(d.cy + d.h / 2 - m)
    x0, x1 = np.clip([x0, x1], 0, W)
    y0, y1 = np.clip([y0, y1], 0, H)
    return bool(x1 > x0 and y1 > y0)
