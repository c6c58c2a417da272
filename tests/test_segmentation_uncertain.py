"""Segmentation's abstentions (``Segmentation.uncertain``): the untraversable points no
detection condemned, which the action-aware layer takes no evidence from."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from travnav.geometry import Projection
from travnav.perception.types import Detection
from travnav.segmentation import SegmentationOptions, segment
from travnav.segmentation.rule import _regions

W, H = 64, 48
ATTR = {"curtain": True, "chair": False}
SAFE = SegmentationOptions(depth_gate_m=None)  # trust 4 px, avoid 2 px, score gate 0.5
RIM = SegmentationOptions(depth_gate_m=None, rim_abstains=True)
NOGAP = SegmentationOptions(depth_gate_m=None, gap_abstains=False)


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


def test_points_in_no_region_are_undetected_the_rest_is_not() -> None:
    """``undetected``: the untraversable points no region holds (weighed as weak evidence
    over time); a point a chair's box condemns, a depth-gated one, a traversable one and an
    abstention are not undetected. Points are: in the curtain, in its trust band, outside
    every box, in the chair, outside the image (never judged: it counts in full)."""
    dets = [Detection("curtain", 30, 24, 20, 40, score=0.9), Detection("chair", 50, 24, 4, 4)]
    u = np.array([30.0, 21.5, 10.0, 50.0, 80.0])
    v = np.array([30.0, 24.0, 24.0, 24.0, 24.0])
    seg = segment(_proj(u, v), dets, ATTR, SAFE)
    np.testing.assert_array_equal(seg.traversable, [True, False, False, False, False])
    np.testing.assert_array_equal(seg.uncertain, [False, True, False, False, False])
    np.testing.assert_array_equal(seg.undetected, [False, False, True, False, False])
    # depth-gated points are condemned by their region, not undetected
    depth = np.array([1.0] * 6 + [3.0])
    uu, vv = np.array([26.0, 28, 30, 32, 34, 30, 30.5]), np.full(7, 24.0)
    gated = segment(Projection.from_uv(uu, vv, depth, W, H), dets[:1], ATTR,
                    SegmentationOptions(depth_gate_min_coverage=0.0))
    assert gated.gated[-1] and not gated.undetected[-1]
    # a frame without a surviving traversable detection: everything abstains instead
    none = segment(_proj(u, v), dets[1:], ATTR, SAFE)
    assert not none.undetected.any() and none.uncertain[[0, 1, 2, 4]].all()


def test_with_rim_abstains_the_trust_margin_just_outside_a_box_abstains_too() -> None:
    """``rim_abstains``: a jittered box that ends a pixel or two short of the curtain's
    edge is no evidence that the edge is solid: within the trust margin (4 px) outside the
    box a point abstains; farther out it is condemned as before."""
    dets = [Detection("curtain", 30, 24, 20, 40, score=0.9)]  # u in [20, 40)
    proj = _proj([41.5, 43.2, 45.0, 17.0, 15.0], [24.0] * 5)
    seg = segment(proj, dets, ATTR, RIM)
    assert not seg.traversable.any()
    np.testing.assert_array_equal(seg.uncertain, [True, True, False, True, False])
    # a chair's box there still condemns its points
    seg = segment(proj, [*dets, Detection("chair", 42, 24, 3, 4)], ATTR, RIM)
    assert not seg.uncertain[0] and not seg.uncertain[1]
    # off by default: the rim outside the box is condemned
    assert not segment(proj, dets, ATTR, SAFE).uncertain.any()


def test_depth_gated_points_are_condemned() -> None:
    # A person 1 m in front of a curtain 3 m away, inside the curtain's box: gated.
    u = np.concatenate([np.linspace(21, 39, 30), [30.0, 30.5, 31.0]])
    depth = np.concatenate([np.full(30, 3.0), [2.0, 2.0, 2.0]])
    proj = Projection.from_uv(u, np.full(u.shape, 24.0), depth, W, H)
    opts = SegmentationOptions(depth_gate_m=0.3)
    seg = segment(proj, [Detection("curtain", 30, 24, 20, 40, score=0.9)], ATTR, opts)
    assert seg.gated[-3:].all()
    assert not seg.uncertain[-3:].any()


def test_a_missed_strip_between_two_found_abstains_a_wider_gap_does_not() -> None:
    """Two strips of a strip door boxed at u [8, 20) and [32, 44): the 12 px between them
    (no wider than either strip) is a strip the detector missed, so its points beyond the
    trust margin (4 px) of both boxes abstain
    instead of counting as undetected; a gap wider than the narrower box (a wall between
    two doorways), a gap on other rows, or ``gap_abstains=False`` leaves them undetected."""
    attr = {"strip door": True}
    strips = [Detection("strip door", 14, 24, 12, 30, score=0.9),
              Detection("strip door", 38, 24, 12, 30, score=0.9)]
    proj = _proj([25.0, 25.0, 60.0], [24.0, 45.0, 24.0])  # in the gap, below it, far right
    seg = segment(proj, strips, attr, SAFE)
    np.testing.assert_array_equal(seg.uncertain, [True, False, False])
    np.testing.assert_array_equal(seg.undetected, [False, True, True])
    off = segment(proj, strips, attr, NOGAP)
    np.testing.assert_array_equal(off.undetected, [True, True, True])
    wide = [strips[0], Detection("strip door", 48, 24, 12, 30, score=0.9)]  # 22 px apart
    assert segment(proj, wide, attr, SAFE).undetected[0]
    # boxes of two different landmarks are no gap of one
    other = [strips[0], Detection("curtain", 38, 24, 12, 30, score=0.9)]
    assert segment(proj, other, {"strip door": True, "curtain": True}, SAFE).undetected[0]
    # never in the paper's rule
    assert not SegmentationOptions.paper().gap_abstains
    # the gap is measured against the narrower box: a 4 px sliver and a 12 px strip 8 px
    # apart are no missed strip between them
    sliver = [Detection("strip door", 6, 24, 4, 30, score=0.9),  # [4, 8) and [18, 30):
              Detection("strip door", 24, 24, 12, 30, score=0.9)]  # 10 px, wider than 4
    assert segment(_proj([13.0], [24.0]), sliver, attr, SAFE).undetected[0]
    # within the trust margin of a box the gap stays undetected (a solid edge touching it)
    edge = segment(_proj([21.0, 30.0], [24.0, 24.0]), strips, attr, SAFE)
    np.testing.assert_array_equal(edge.undetected, [True, True])
    # a point behind the camera whose (u, v) falls in the gap was never judged
    behind = Projection.from_uv(np.array([25.0]), np.array([24.0]), np.array([-1.0]), W, H)
    assert not segment(behind, strips, attr, SAFE).uncertain[0]


def _in_gap(dets: list[Detection], u: float, v: float, margin: float) -> bool:
    """A plain transcription of the gap rule: between two boxes of one label (clipped to the
    image's columns) on shared rows, the gap no wider than the narrower box, more than the
    trust margin from either."""
    for a in dets:
        for b in dets:
            if a.label != b.label:
                continue
            ax0, ay0, ax1, ay1 = a.xyxy
            bx0, by0, bx1, by1 = b.xyxy
            ax0, ax1, bx0, bx1 = (min(max(x, 0.0), W) for x in (ax0, ax1, bx0, bx1))
            if ax1 <= ax0 or bx1 <= bx0:
                continue
            gap = bx0 - ax1
            if 0 < gap <= min(ax1 - ax0, bx1 - bx0) and ax1 + margin <= u < bx0 - margin \
                    and max(ay0, by0) <= v < min(ay1, by1):
                return True
    return False


coord = st.integers(0, 2 * W).map(lambda k: k / 2)
size = st.integers(2, 80).map(lambda k: k / 2)
detection = st.builds(Detection, label=st.sampled_from(["curtain", "chair", "stranger"]),
                      cx=coord, cy=coord, w=size, h=size,
                      score=st.sampled_from([0.3, 0.6, 0.9]))


def _in_box(det: Detection, u: float, v: float, grow: int = 0) -> bool:
    """Is the point's pixel in the box's raster (whole pixels inside it), grown by ``grow``
    pixels on each side and clipped to the image?"""
    x0, y0, x1, y1 = det.xyxy
    cx0, cy0 = max(np.ceil(x0), 0), max(np.ceil(y0), 0)  # the raster, clipped to the image
    cx1, cy1 = min(np.floor(x1), W), min(np.floor(y1), H)
    if not (cx1 > cx0 and cy1 > cy0):
        return False  # an empty raster stays empty
    rx0, ry0 = max(cx0 - grow, 0), max(cy0 - grow, 0)
    rx1, ry1 = min(cx1 + grow, W), min(cy1 + grow, H)
    px, py = np.floor(u), np.floor(v)
    return bool(rx0 <= px and px + 1 <= rx1 and ry0 <= py and py + 1 <= ry1)


@settings(max_examples=80, deadline=None)
@given(st.lists(detection, max_size=4), st.integers(0, 2**32 - 1),
       st.sampled_from([SAFE, RIM, NOGAP]))
def test_uncertain_matches_its_definition(dets, seed, opts) -> None:
    """A direct reading of the rule: uncertain = untraversable, not condemned (in no
    untraversable region, not gated), and either no traversable detection survived the
    safety rules, or the point lies in a traversable detection's unshrunk box (grown by the
    trust margin with ``rim_abstains``: a box's rim is uncertain both ways), or, with
    ``gap_abstains``, in the gap between two of its boxes (:func:`_in_gap`)."""
    rng = np.random.default_rng(seed)
    u, v = rng.uniform(0, W, 40), rng.uniform(0, H, 40)
    proj = _proj(u, v)
    seg = segment(proj, dets, ATTR, opts)
    paper = segment(proj, dets, ATTR, SegmentationOptions.paper())
    trav_dets = [d for d in dets if ATTR.get(d.label) is True]
    # Whether a traversable region survived the safety rules is the segmentation's own
    # reading (touching boxes of one landmark are joined first: tests/test_segmentation_seams
    # checks that rule); this test checks what follows from it.
    regions, _ = _regions(dets, ATTR, W, H, opts)
    survived = bool((regions.traversable & (
        (regions.x1 > regions.x0) & (regions.y1 > regions.y0)
        | (regions.is_mask & (np.diff(regions.mask_off) > 0)))).any())
    for i in range(len(u)):
        condemned = seg.decided_by[i] >= 0 and ATTR.get(dets[seg.decided_by[i]].label) is not True
        grow = int(np.ceil(opts.trust_margin_px)) if opts.rim_abstains else 0
        in_raw = any(_in_box(d, u[i], v[i], grow) for d in trav_dets) or (
            opts.gap_abstains and _in_gap(trav_dets, u[i], v[i], opts.trust_margin_px))
        expect = bool(seg.untraversable[i]) and not condemned and (not survived or in_raw)
        assert bool(seg.uncertain[i]) is expect, (i, u[i], v[i])
    assert not (seg.uncertain & seg.traversable).any()
    assert paper.uncertain is not None
