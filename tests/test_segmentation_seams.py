"""Touching traversable boxes of one landmark share one trust margin (strip doors boxed strip
by strip); checked against a brute-force pixel reference."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from travnav.geometry import Projection
from travnav.perception.types import Detection
from travnav.segmentation import SegmentationOptions, segment

W, H = 64, 48
SAFE = SegmentationOptions(depth_gate_m=None)  # margins and score gate on, as by default


def _every_pixel() -> Projection:
    jj, ii = np.mgrid[0:H, 0:W]
    u, v = ii.ravel() + 0.5, jj.ravel() + 0.5
    return Projection.from_uv(u, v, np.ones_like(u), W, H)


def _reference(dets: list[Detection], margin: int) -> np.ndarray:
    """Pixels whose (2r+1)^2 window lies wholly in the union of the boxes' whole pixels
    (beyond the image as far as the boxes reach), by brute force on a padded canvas; the
    union taken per connected group of touching boxes, and one box alone is the box shrunk
    (the same thing for a lone box)."""
    pad = 2 * margin + 2
    canvas = np.zeros((H + 2 * pad, W + 2 * pad), bool)
    for d in dets:
        x0, x1 = int(np.ceil(d.cx - d.w / 2)), int(np.floor(d.cx + d.w / 2))
        y0, y1 = int(np.ceil(d.cy - d.h / 2)), int(np.floor(d.cy + d.h / 2))
        canvas[max(y0 + pad, 0):max(y1 + pad, 0), max(x0 + pad, 0):max(x1 + pad, 0)] = True
    out = np.zeros((H, W), bool)
    for y in range(H):
        for x in range(W):
            y0, x0 = y + pad - margin, x + pad - margin
            win = canvas[y0:y0 + 2 * margin + 1, x0:x0 + 2 * margin + 1]
            out[y, x] = bool(win.all())
    return out.ravel()


def test_a_strip_door_boxed_strip_by_strip_clears_across_its_seams() -> None:
    # five strips, 8 px wide each, side by side: each alone is too narrow for a 4 px margin
    strips = [Detection("strip door", 10 + 8 * k, 24, 8, 30, score=0.7) for k in range(5)]
    proj = _every_pixel()
    seg = segment(proj, strips, {"strip door": True}, SAFE)
    trav = seg.traversable.reshape(H, W)
    assert trav[24, 14:42].all()  # the door's interior, across every seam
    assert not trav[24, :10].any() and not trav[24, 46:].any()  # its rim stays uncleared
    # boxes of another landmark are not joined to it, nor are boxes that do not touch
    apart = [Detection("strip door", 10, 24, 8, 30, score=0.7),
             Detection("strip door", 30, 24, 8, 30, score=0.7)]
    assert segment(proj, apart, {"strip door": True}, SAFE).n_traversable == 0
    mixed = [Detection("strip door", 10, 24, 8, 30, score=0.7),
             Detection("curtain", 18, 24, 8, 30, score=0.7)]
    assert segment(proj, mixed, {"strip door": True, "curtain": True}, SAFE).n_traversable == 0
    # a strip under the score gate clears nothing and joins nothing
    gated = [*strips[:2], Detection("strip door", 26, 24, 8, 30, score=0.3), *strips[3:]]
    trav = segment(proj, gated, {"strip door": True}, SAFE).traversable.reshape(H, W)
    assert not trav[24, 22:30].any()


def test_an_avoided_detection_still_wins_inside_joined_boxes() -> None:
    strips = [Detection("strip door", 10 + 8 * k, 24, 8, 30, score=0.7) for k in range(5)]
    chair = Detection("chair", 26, 30, 6, 6, score=0.9)
    seg = segment(_every_pixel(), [*strips, chair], {"strip door": True, "chair": False}, SAFE)
    trav = seg.traversable.reshape(H, W)
    assert not trav[25:35, 21:31].any()  # the chair's box grown by the 2 px avoid margin
    assert trav[24, 32:42].all()  # the door beside it
    assert trav[24, 14:20].all()


boxes = st.lists(st.tuples(st.floats(-8, W + 8), st.floats(-8, H + 8), st.floats(1, 30),
                           st.floats(1, 30)), min_size=1, max_size=5)


@settings(max_examples=60, deadline=None)
@given(boxes, st.integers(1, 4))
def test_joined_boxes_match_the_brute_force_erosion(spec, margin) -> None:
    dets = [Detection("curtain", cx, cy, w, h, score=0.9) for cx, cy, w, h in spec]
    opts = SegmentationOptions(depth_gate_m=None, trust_margin_px=float(margin))
    seg = segment(_every_pixel(), dets, {"curtain": True}, opts)
    np.testing.assert_array_equal(seg.traversable, _reference(dets, margin))
