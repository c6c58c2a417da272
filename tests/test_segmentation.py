"""segment(): the paper's eq. 3 against a naive O(N x M) reference, the overlap and safety
rules, the box pixel convention, decided_by, and bad input."""

from __future__ import annotations

from unittest.mock import patch

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from travnav.errors import InputError
from travnav.geometry import PinholeCamera, Projection, project
from travnav.instruction.types import Landmark, ParseResult
from travnav.perception.types import Detection
from travnav.segmentation import Segmentation, SegmentationOptions, rule, segment

PAPER = SegmentationOptions.paper()  # eq. 3 as the paper states it

W, H = 64, 48


def _proj(u, v, depth=None, width: int = W, height: int = H) -> Projection:
    u = np.asarray(u, dtype=float)
    return Projection.from_uv(u, v, np.ones_like(u) if depth is None else depth, width, height)


def box_counts(det: Detection, attributes: dict, px: float, py: float) -> bool:
    """Does box ``det`` count for pixel (px, py)? A traversable box where it contains the whole
    pixel [px, px+1) x [py, py+1), an untraversable one wherever it touches it."""
    x0, y0, x1, y1 = det.xyxy
    if attributes.get(det.label) is True:
        return x0 <= px and px + 1 <= x1 and y0 <= py and py + 1 <= y1
    return x0 < px + 1 and px < x1 and y0 < py + 1 and py < y1


def reference(proj: Projection, dets: list[Detection], attributes: dict, use_masks: bool = False
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eq. 3 written out point by point, box by box (the slow, obvious way), per pixel:
    traversable boxes count where they contain the point's whole pixel, untraversable ones
    wherever they touch it."""
    n = len(proj)
    trav = np.zeros(n, bool)
    decided = np.full(n, -1)
    for i in range(n):
        if not proj.valid[i]:
            continue
        px, py = np.floor(proj.u[i]), np.floor(proj.v[i])
        inside = []
        for d, det in enumerate(dets):
            if use_masks and det.mask is not None:
                hit = bool(det.mask[int(py), int(px)])
            else:
                hit = box_counts(det, attributes, px, py)
            if hit:
                inside.append(d)
        if not inside:
            continue
        bad = [d for d in inside if attributes.get(dets[d].label) is not True]
        pool = bad or inside
        decided[i] = max(pool, key=lambda d: (dets[d].score, -d))
        trav[i] = not bad
    return trav, proj.finite & ~trav, decided


coord = st.integers(-40, 2 * (W + 20)).map(lambda k: k / 2)  # half-pixel steps hit edges
size = st.one_of(st.integers(1, 160).map(lambda k: k / 2), st.floats(0.01, 120))
detection = st.builds(Detection, label=st.sampled_from(["curtain", "chair", "door", "stranger"]),
                      cx=coord, cy=coord, w=size, h=size,
                      score=st.sampled_from([0.3, 0.5, 0.9]))


# segment() picks a kernel by cost: the per-pixel lookup table, or for few points x boxes a
# direct test. Both must give the reference's answer.
KERNELS = {"lookup_table": -1.0, "direct": float("inf")}


@pytest.mark.parametrize("kernel", list(KERNELS))
@settings(max_examples=100, deadline=None)
@given(dets=st.lists(detection, max_size=8), door_traversable=st.booleans(),
       seed=st.integers(0, 2**32 - 1))
def test_matches_naive_reference(kernel, dets, door_traversable, seed) -> None:
    with patch.object(rule, "_DIRECT_MAX_WORK", KERNELS[kernel]):
        _check_reference(dets, door_traversable, seed)


def _check_reference(dets, door_traversable, seed) -> None:
    rng = np.random.default_rng(seed)
    n = 300
    u = rng.uniform(-10, W + 10, n)
    v = rng.uniform(-10, H + 10, n)
    u[:50] = np.round(u[:50] * 2) / 2  # on pixel edges and centres
    depth = rng.uniform(-2, 10, n)
    u[rng.random(n) < 0.05] = np.nan
    proj = _proj(u, v, depth)
    attributes = {"curtain": True, "chair": False, "door": door_traversable}
    seg = segment(proj, dets, attributes, PAPER)
    trav, untrav, decided = reference(proj, dets, attributes)
    np.testing.assert_array_equal(seg.traversable, trav)
    np.testing.assert_array_equal(seg.untraversable, untrav)
    np.testing.assert_array_equal(seg.decided_by, decided)
    assert seg.n_traversable == trav.sum() and seg.n_untraversable == untrav.sum()
    assert seg.n_nonfinite == proj.n_nonfinite
    assert not (seg.traversable & seg.untraversable).any()
    for i in rng.choice(n, 10):
        expected = tuple(d for d, det in enumerate(dets)
                         if proj.valid[i] and box_counts(det, attributes, np.floor(u[i]),
                                                         np.floor(v[i])))
        assert seg.detections_at(int(i)) == expected


def test_overlap_rule_untraversable_box_wins() -> None:
    curtain = Detection("curtain", 20, 20, 20, 20, score=0.9)  # x 10..30
    chair = Detection("chair", 30, 20, 10, 10, score=0.4)  # x 25..35
    proj = _proj([15.2, 27.5, 33.0, 50.0], [20.0, 20.0, 20.0, 20.0])
    seg = segment(proj, [curtain, chair], {"curtain": True, "chair": False}, PAPER)
    np.testing.assert_array_equal(seg.traversable, [True, False, False, False])
    np.testing.assert_array_equal(seg.untraversable, [False, True, True, True])
    # Overlap point: the lower-scoring chair decides, it is the untraversable one.
    np.testing.assert_array_equal(seg.decided_by, [0, 1, 1, -1])
    assert seg.detections_at(1) == (0, 1)


def test_unknown_label_and_non_traversable_attribute_are_untraversable() -> None:
    proj = _proj([5.5, 5.5], [5.5, 5.5])
    for attributes in ({}, {"curtain": False}, {"other": True}):
        seg = segment(proj, [Detection("curtain", 5, 5, 10, 10)], attributes, PAPER)
        assert not seg.traversable.any() and seg.untraversable.all()
        np.testing.assert_array_equal(seg.decided_by, [0, 0])
    seg = segment(proj, [Detection("curtain", 5, 5, 10, 10)], {"curtain": np.bool_(True)}, PAPER)
    assert seg.traversable.all()


def test_landmark_attributes_from_parse_result() -> None:
    parsed = ParseResult("go through the curtain, avoid the chair",
                         (Landmark("curtain", True), Landmark("chair", False)))
    proj = _proj([5.5, 25.5], [5.5, 5.5])
    dets = [Detection("curtain", 5, 5, 10, 10), Detection("chair", 25, 5, 10, 10)]
    seg = segment(proj, dets, parsed.attributes, PAPER)
    np.testing.assert_array_equal(seg.traversable, [True, False])


def test_box_pixel_convention_is_centre_in_half_open_box() -> None:
    # Box x in [10, 20): pixels 10..19 (centres 10.5..19.5); 9 and 20 are out.
    det = Detection("curtain", 15, 15, 10, 10)
    u = np.array([9.99, 10.0, 19.99, 20.0, 15.0])
    seg = segment(_proj(u, np.full(5, 15.0)), [det], {"curtain": True}, PAPER)
    np.testing.assert_array_equal(seg.traversable, [False, True, True, False, True])
    # Box x in [10.6, 20.4): pixel 10's centre 10.5 is outside, pixel 19's 19.5 inside, 20's
    # centre 20.5 outside.
    det = Detection("curtain", 15.5, 15, 9.8, 10)
    seg = segment(_proj([10.9, 11.0, 19.2, 20.1], np.full(4, 15.0)), [det], {"curtain": True},
                  PAPER)
    np.testing.assert_array_equal(seg.traversable, [False, True, True, False])
    # A box narrower than a pixel that contains no pixel centre covers nothing.
    det = Detection("curtain", 15.2, 15.2, 0.2, 0.2)
    assert not segment(_proj([15.1], [15.1]), [det], {"curtain": True}, PAPER).traversable.any()


def test_boxes_outside_or_across_the_image_border_are_clipped() -> None:
    dets = [Detection("curtain", -100, 10, 20, 20), Detection("curtain", 10, 1000, 20, 20),
            Detection("curtain", 0, 0, 10, 10), Detection("curtain", 5e300, 5, 1e301, 10)]
    proj = _proj([1.5, 4.9, 5.0, 63.5], [1.5, 4.9, 1.0, 1.0])
    seg = segment(proj, dets, {"curtain": True}, PAPER)
    np.testing.assert_array_equal(seg.traversable, [True, True, True, True])
    np.testing.assert_array_equal(seg.decided_by, [2, 2, 3, 3])
    # Points outside the image are never inside a box, even where the box extends.
    seg = segment(_proj([-0.5, 64.0], [1.0, 1.0]), dets, {"curtain": True}, PAPER)
    assert not seg.traversable.any() and seg.untraversable.all()


def test_points_behind_camera_cannot_be_in_a_box() -> None:
    cam = PinholeCamera(50, 50, 32, 24, width=W, height=H)
    pts = np.array([[0.0, 0.0, 2.0], [0.0, 0.0, -2.0], [np.nan, 0, 1], [0, 0, 1e-9]])
    seg = segment(project(pts, cam, np.eye(4)), [Detection("curtain", 32, 24, 64, 48)],
                  {"curtain": True}, PAPER)
    np.testing.assert_array_equal(seg.traversable, [True, False, False, False])
    np.testing.assert_array_equal(seg.untraversable, [False, True, False, True])
    assert seg.n_nonfinite == 1 and seg.n_untraversable == 2


def test_no_detections_everything_finite_is_the_environment() -> None:
    proj = _proj([1.0, np.nan, 100.0], [1.0, 1.0, 1.0])
    seg = segment(proj, [], {"curtain": True}, PAPER)
    np.testing.assert_array_equal(seg.untraversable, [True, False, True])
    np.testing.assert_array_equal(seg.decided_by, [-1, -1, -1])
    assert seg.n_nonfinite == 1 and seg.detections_at(0) == ()


@pytest.mark.parametrize("dets", [[], [Detection("curtain", 5, 5, 10, 10)]])
def test_empty_point_array(dets) -> None:
    seg = segment(_proj([], []), dets, {"curtain": True}, PAPER)
    assert isinstance(seg, Segmentation) and len(seg) == 0
    assert seg.n_traversable == seg.n_untraversable == seg.n_nonfinite == 0


@pytest.mark.parametrize(
    ("det", "match"),
    [
        (Detection("curtain", 5, 5, 0.0, 3), r"detections\[1\] \('curtain'\): box w must be > 0"
                                             r" pixels, got 0\.0"),
        (Detection("curtain", 5, 5, 3, -2.0), r"detections\[1\].*box h must be > 0.*-2\.0"),
        (Detection("curtain", 5, 5, float("nan"), 3), r"detections\[1\]\.w must be finite"),
        (Detection("curtain", float("inf"), 5, 3, 3), r"detections\[1\]\.cx must be finite"),
        (Detection("curtain", 5, 5, 3, 3, score=float("nan")), r"detections\[1\]\.score"),
        (Detection("curtain", "5", 5, 3, 3), r"detections\[1\]\.cx must be a number"),
        (Detection(3, 5, 5, 3, 3), r"detections\[1\]\.label must be a string"),
        ((5, 5, 3, 3), r"detections\[1\] must be a Detection"),
    ],
)
def test_bad_detections_name_index_and_value(det, match: str) -> None:
    ok = Detection("chair", 5, 5, 3, 3)
    with pytest.raises(InputError, match=match):
        segment(_proj([1.0], [1.0]), [ok, det], {"curtain": True}, PAPER)


def test_bad_arguments() -> None:
    proj = _proj([1.0], [1.0])
    det = [Detection("curtain", 5, 5, 3, 3)]
    with pytest.raises(InputError, match=r"attributes\['curtain'\] must be a bool"):
        segment(proj, det, {"curtain": "yes"}, PAPER)
    with pytest.raises(InputError, match=r"attributes\[0\] must be a bool"):
        segment(proj, det, [("curtain", True)], PAPER)  # type: ignore[list-item]
    with pytest.raises(InputError, match="attributes must be a mapping"):
        segment(proj, det, "curtain", PAPER)
    with pytest.raises(InputError, match="prompt_index must be an integer"):
        segment(proj, [Detection("curtain", 5, 5, 3, 3, prompt_index="0")],  # type: ignore
                [True], PAPER)
    with pytest.raises(InputError, match="projection must be"):
        segment({"u": [1.0]}, det, {}, PAPER)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="detections must be a sequence"):
        segment(proj, det[0], {}, PAPER)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="options must be"):
        segment(proj, det, {}, {"use_masks": True})  # type: ignore[arg-type]
    broken = Projection(proj.u, proj.v, proj.depth[:0], proj.valid, proj.finite, 0,
                        proj.pixel, W, H)
    with pytest.raises(InputError, match=r"projection\.depth has shape \(0,\)"):
        segment(broken, det, {}, PAPER)
    outside = Projection(proj.u, proj.v, proj.depth, proj.valid, proj.finite, 0,
                         np.array([W * H + 5], dtype=np.int32), W, H)
    for work in KERNELS.values():
        with (patch.object(rule, "_DIRECT_MAX_WORK", work),
              pytest.raises(InputError, match="1 indices outside the 64x48 image")):
            segment(outside, det, {}, PAPER)


mask_st = st.integers(0, 2**32 - 1).map(
    lambda s: np.random.default_rng(s).random((H, W)) < 0.3)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(["curtain", "chair", "door"]), st.booleans(),
                          st.floats(0, W), st.floats(0, H), st.floats(1, 40), mask_st),
                max_size=5),
       st.integers(0, 2**32 - 1))
def test_mask_mode_matches_reference(specs, seed) -> None:  # masks: lookup table kernel
    dets = [Detection(lbl, cx, cy, w, w, mask=m if has else None)
            for lbl, has, cx, cy, w, m in specs]
    rng = np.random.default_rng(seed)
    proj = _proj(rng.uniform(-5, W + 5, 300), rng.uniform(-5, H + 5, 300),
                 rng.uniform(-1, 5, 300))
    attributes = {"curtain": True, "chair": False, "door": True}
    seg = segment(proj, dets, attributes, SegmentationOptions.paper(use_masks=True))
    trav, untrav, decided = reference(proj, dets, attributes, use_masks=True)
    np.testing.assert_array_equal(seg.traversable, trav)
    np.testing.assert_array_equal(seg.untraversable, untrav)
    np.testing.assert_array_equal(seg.decided_by, decided)


def test_threaded_classification_equals_the_serial_one(monkeypatch) -> None:
    # Above PARALLEL_MIN_POINTS the lookup runs on numba's threads; results must not change.
    from travnav.segmentation import _raster

    rng = np.random.default_rng(3)
    n = 100_003
    u, v = rng.uniform(-20, 660, n), rng.uniform(-20, 500, n)
    depth = rng.uniform(-1, 10, n)
    u[::101] = np.nan
    proj = Projection.from_uv(u, v, depth, 640, 480)
    dets = [Detection("curtain", 300, 240, 200, 300), Detection("chair", 350, 300, 80, 80),
            Detection("grass", 100, 400, 150, 100)]
    attrs = {"curtain": True, "chair": False, "grass": True}
    threaded = segment(proj, dets, attrs, PAPER)
    monkeypatch.setattr(_raster, "PARALLEL_MIN_POINTS", 10**12)
    serial = segment(proj, dets, attrs, PAPER)
    for name in ("traversable", "untraversable", "decided_by"):
        np.testing.assert_array_equal(getattr(threaded, name), getattr(serial, name))
    assert threaded.n_traversable == serial.n_traversable > 0


@settings(max_examples=100, deadline=None)
@given(dets=st.lists(detection, min_size=1, max_size=6), door_traversable=st.booleans(),
       seed=st.integers(0, 2**32 - 1))
def test_traversable_points_satisfy_eq3_at_their_exact_position(dets, door_traversable,
                                                                seed) -> None:
    # The lookup is per pixel; a point reported traversable must still be inside a
    # traversable box and outside every other box at its continuous (u, v).
    rng = np.random.default_rng(seed)
    n = 400
    u, v = rng.uniform(-5, W + 5, n), rng.uniform(-5, H + 5, n)
    attributes = {"curtain": True, "chair": False, "door": door_traversable}
    seg = segment(_proj(u, v), dets, attributes, PAPER)
    for i in np.flatnonzero(seg.traversable):
        inside = [d for d in dets
                  if d.xyxy[0] <= u[i] < d.xyxy[2] and d.xyxy[1] <= v[i] < d.xyxy[3]]
        assert inside, (u[i], v[i])
        assert all(attributes.get(d.label) is True for d in inside), (u[i], v[i], inside)


def test_a_point_just_inside_an_untraversable_box_is_never_traversable() -> None:
    # The reviewer's case: a chair box starting at x = 30.6 inside a curtain box; u = 30.7
    # lies in the chair box although pixel 30's centre (30.5) does not.
    curtain = Detection("curtain", 31.8, 24, 63.6, 48)  # x in [0, 63.6)
    chair = Detection("chair", 35.6, 24, 10, 10)  # x in [30.6, 40.6), y in [19, 29)
    attrs = {"curtain": True, "chair": False}
    seg = segment(_proj([30.7, 30.4, 45.2, 63.3], [24.0] * 4), [curtain, chair], attrs, PAPER)
    # 30.4: outside the chair box, but its pixel touches it; 45.2: the positive control;
    # 63.3: inside the curtain box, but pixel 63 is not wholly inside it.
    assert seg.traversable.tolist() == [False, False, True, False]
    # An untraversable box narrower than a pixel still counts.
    thin = Detection("chair", 20.3, 24.1, 0.2, 0.2)
    seg = segment(_proj([20.35, 10.5], [24.1, 10.5]), [curtain, thin], attrs, PAPER)
    assert seg.traversable.tolist() == [False, True]


def test_attributes_by_prompt_index_or_by_normalised_name() -> None:
    """A detection answers a prompt by index; by name, case, articles and plurals fold, so
    "Curtains", "the curtain" and "curtain" are one landmark. Unknown stays an obstacle."""
    proj = _proj([5.0], [5.0])
    for label in ("curtain", "Curtains", "the curtain", "THE CURTAIN"):
        det = [Detection(label, 5, 5, 4, 4)]
        assert segment(proj, det, {"curtain": True}, PAPER).traversable.all(), label
        assert segment(proj, det, {"The Curtains": True}, PAPER).traversable.all(), label
    assert not segment(proj, [Detection("red curtain", 5, 5, 4, 4)], {"curtain": True},
                       PAPER).traversable.any()  # a more specific name is another landmark
    # two names that normalise alike but disagree: untraversable (safety first)
    assert not segment(proj, [Detection("curtain", 5, 5, 4, 4)],
                       {"curtain": True, "the curtains": False}, PAPER).traversable.any()
    # by prompt index the label text does not matter; no index or an index out of range is
    # an obstacle
    by_index = [False, True]
    assert segment(proj, [Detection("whatever", 5, 5, 4, 4, prompt_index=1)], by_index,
                   PAPER).traversable.all()
    for k in (None, 0, 2, -1):
        assert not segment(proj, [Detection("curtain", 5, 5, 4, 4, prompt_index=k)], by_index,
                           PAPER).traversable.any(), k


def test_from_xyxy_is_the_box_of_its_corners() -> None:
    d = Detection.from_xyxy("curtain", 10.0, 20.0, 30.0, 60.0, 0.4, prompt_index=2)
    assert (d.cx, d.cy, d.w, d.h, d.score, d.prompt_index) == (20.0, 40.0, 20.0, 40.0, 0.4, 2)
    assert d.xyxy == (10.0, 20.0, 30.0, 60.0)
