"""Touching traversable boxes of one landmark share one trust margin (strip doors boxed strip
by strip); checked against a brute-force pixel reference."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from travnav.errors import ConfigError
from travnav.geometry import Projection
from travnav.perception.types import Detection
from travnav.segmentation import SegmentationOptions, segment

W, H = 64, 48
SAFE = SegmentationOptions(depth_gate_m=None)  # margins and score gate on, as by default


def _every_pixel() -> Projection:
    jj, ii = np.mgrid[0:H, 0:W]
    u, v = ii.ravel() + 0.5, jj.ravel() + 0.5
    return Projection.from_uv(u, v, np.ones_like(u), W, H)


def _reference(dets: list[Detection], margin: int, gap: int = 0) -> np.ndarray:
    """Pixels whose (2r+1)^2 window lies wholly in the union of the boxes' whole pixels
    (beyond the image as far as the boxes reach), by brute force on a padded canvas; the
    union taken per connected group of touching boxes, and one box alone is the box shrunk
    (the same thing for a lone box). With ``gap``, first every background pixel between two
    boxes at most ``gap`` pixels apart along a row or a column (a seam's gap) is filled."""
    pad = 2 * margin + 2 * gap + 2
    canvas = np.zeros((H + 2 * pad, W + 2 * pad), bool)
    rects = []
    for d in dets:
        x0, x1 = int(np.ceil(d.cx - d.w / 2)), int(np.floor(d.cx + d.w / 2))
        y0, y1 = int(np.ceil(d.cy - d.h / 2)), int(np.floor(d.cy + d.h / 2))
        x0, x1, y0, y1 = (max(v + pad, 0) for v in (x0, x1, y0, y1))
        canvas[y0:y1, x0:x1] = True
        if x1 > x0 and y1 > y0:  # a box holding no whole pixel joins nothing
            rects.append((x0, x1, y0, y1))
    if gap:
        fill = canvas.copy()
        for a in rects:
            for b in rects:  # b to the right of a / below a, rows / columns shared
                if 0 < b[0] - a[1] <= gap and min(a[3], b[3]) > max(a[2], b[2]):
                    fill[max(a[2], b[2]):min(a[3], b[3]), a[1]:b[0]] = True
                if 0 < b[2] - a[3] <= gap and min(a[1], b[1]) > max(a[0], b[0]):
                    fill[a[3]:b[2], max(a[0], b[0]):min(a[1], b[1])] = True
        canvas = fill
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


@settings(max_examples=80, deadline=None)
@given(boxes, st.integers(1, 4), st.integers(0, 5))
def test_joined_boxes_match_the_brute_force_erosion(spec, margin, gap) -> None:
    dets = [Detection("curtain", cx, cy, w, h, score=0.9) for cx, cy, w, h in spec]
    opts = SegmentationOptions(depth_gate_m=None, trust_margin_px=float(margin),
                               seam_gap_px=gap)
    seg = segment(_every_pixel(), dets, {"curtain": True}, opts)
    np.testing.assert_array_equal(seg.traversable, _reference(dets, margin, gap))


def test_jittered_strips_a_few_pixels_apart_still_join() -> None:
    """Box jitter opens gaps of a few pixels between strips that touch: within
    ``seam_gap_px`` they are still one door (the gap cleared with it), beyond it not."""
    proj = _every_pixel()
    strips = [Detection("strip door", 10 + 11 * k, 24, 8, 30, score=0.7) for k in range(4)]
    for gap, across in ((0, False), (2, False), (3, True), (4, True)):
        opts = SegmentationOptions(depth_gate_m=None, seam_gap_px=gap)
        trav = segment(proj, strips, {"strip door": True}, opts).traversable.reshape(H, W)
        assert bool(trav[24, 14:40].all()) is across, gap
    for bad in (-1, 17, 10**6):
        with pytest.raises(ConfigError, match="seam_gap_px"):
            SegmentationOptions(seam_gap_px=bad)


def test_the_gap_fill_bridges_only_between_different_members() -> None:
    """A slot inside one member's mask (a pole before the curtain) stays uncleared even when
    another mask of the landmark lies within the gap; boxes 5 px apart stay apart at gap 4
    even when both are within 4 px of a third box."""
    proj = _every_pixel()
    left = np.zeros((H, W), bool)
    left[4:44, 4:34] = True
    left[4:44, 18:22] = False  # a 4 px slot
    right = np.zeros((H, W), bool)
    right[4:44, 37:60] = True  # 3 px to the right of the left mask
    dets = [Detection("curtain", 19, 24, 30, 40, score=0.9, mask=left),
            Detection("curtain", 48.5, 24, 23, 40, score=0.9, mask=right)]
    opts = SegmentationOptions(depth_gate_m=None, use_masks=True, seam_gap_px=4)
    trav = segment(proj, dets, {"curtain": True}, opts).traversable.reshape(H, W)
    assert not trav[:, 18:22].any()  # the slot is never bridged
    assert trav[24, 34:37].all()  # the 3 px seam between the masks is
    # a [0, 10), c [14, 18) in the rows below, b [19, 29): a-b 9 px apart, each 4 or 1 from c
    boxes = [Detection("curtain", 5, 20, 10, 30, score=0.9),
             Detection("curtain", 16, 40, 4, 10, score=0.9),
             Detection("curtain", 24, 20, 10, 30, score=0.9)]
    trav = segment(proj, boxes, {"curtain": True},
                   SegmentationOptions(depth_gate_m=None, trust_margin_px=1.0, seam_gap_px=4)
                   ).traversable.reshape(H, W)
    assert not trav[20, 10:19].any()  # rows without c: a and b are not bridged
