"""The navigator: detections of a frame are applied to that frame's scan, traversable points
clear the static map only with the action-aware layer on, the safety rules (now segmentation
options every caller gets) keep the edge of an object to avoid out of a neighbouring
traversable box, and a new instruction forgets what the old one cleared."""

from __future__ import annotations

import numpy as np
import pytest

from travnav.costmap import Costmap2D, CostmapConfig, LayeredCostmap
from travnav.costmap.cost_values import FREE_SPACE, LETHAL_OBSTACLE
from travnav.errors import ConfigError, InputError
from travnav.frames import Frame
from travnav.geometry import T_OPTICAL_FROM_BODY, PinholeCamera
from travnav.instruction.types import Landmark, ParseResult
from travnav.navigator import Navigator
from travnav.perception.types import Detection
from travnav.segmentation import SegmentationOptions

# Centred camera_info intrinsics (OpenCV: pixel centres at integers): box u = 50 at the axis.
CAM = PinholeCamera(fx=100.0, fy=100.0, cx=49.5, cy=49.5, width=100, height=100)
PARSE = ParseResult("go through the curtain and watch out for the chair",
                    (Landmark("curtain", True), Landmark("chair", False)))


class ScriptedDetector:
    """Returns the detections scripted for each image object, and records what it saw."""

    def __init__(self):
        self.script: dict[int, list[Detection]] = {}
        self.seen: list[tuple[int, list[str]]] = []

    def detect(self, image, prompts):
        self.seen.append((id(image), list(prompts)))
        return self.script.get(id(image), [])


def _static() -> Costmap2D:
    cm = Costmap2D.filled(100, 100, 0.05, -2.5, -2.5, value=int(FREE_SPACE))
    mx = int((2.0 - cm.origin_x) / cm.resolution)  # a "curtain" the SLAM map saw at x = 2.0
    cm.data[:, mx] = LETHAL_OBSTACLE
    return cm


def _scan(n=41):
    # a scan line on the curtain at x = 2.01 m, y from -0.8 to 0.8 (u = 50 -/+ 40 px)
    y = np.linspace(-0.8, 0.8, n)
    return np.stack([np.full(n, 2.01), y, np.zeros(n)], axis=1)


class _Pipe:
    """Feeds (image, points) pairs to a Navigator as frames with fixed transforms."""

    def __init__(self, nav: Navigator) -> None:
        self.nav = nav

    @property
    def segmentation_options(self) -> SegmentationOptions:
        return self.nav.segmentation

    @segmentation_options.setter
    def segmentation_options(self, value: SegmentationOptions) -> None:
        self.nav.segmentation = value

    def process(self, img, pts, T_world_lidar, hit=None):
        pts = np.asarray(pts, dtype=np.float64)
        hit = np.ones(len(pts), bool) if hit is None else hit
        return self.nav.process(Frame(0, img, CAM, pts, hit, T_world_lidar,
                                      T_OPTICAL_FROM_BODY))


PAPER_CM = CostmapConfig(robot_radius=0.1, min_obstacle_height=-1.0).paper()


def _pipe(action_aware=True, margin=2.0, trust=0.0, use_masks=False):
    det = ScriptedDetector()
    lc = LayeredCostmap(_static(), CostmapConfig(robot_radius=0.1, action_aware=action_aware,
                                                 min_obstacle_height=-1.0).paper())
    opts = SegmentationOptions(avoid_margin_px=margin, trust_margin_px=trust,
                               use_masks=use_masks, depth_gate_m=None)
    return det, lc, _Pipe(Navigator(lc, det, parse=PARSE, segmentation=opts))


def _cells(lc, pts):
    return [lc.costmap.world_to_map(x, y) for x, y, _ in pts]


def test_traversable_box_clears_the_static_map_and_baseline_does_not():
    pts = _scan()
    for aware in (True, False):
        det, lc, pipe = _pipe(action_aware=aware)
        img = np.zeros((100, 100, 3), np.uint8)
        det.script[id(img)] = [Detection("curtain", 50, 50, 60, 60)]  # u in [20, 80]
        fr = pipe.process(img, pts, np.eye(4))
        inside = np.abs(100 * pts[:, 1] / 2.01) < 30  # u within the box [20, 80]
        np.testing.assert_array_equal(fr.traversable, inside)
        # cells well inside the box (an edge cell shared with an untraversable point is marked)
        inner = np.abs(100 * pts[:, 1] / 2.01) < 25
        cleared = [lc.cleared[c[1], c[0]] for c in _cells(lc, pts[inner])]
        assert all(cleared) if aware else not any(cleared)
        assert det.seen == [(id(img), ["curtain", "chair"])]


def test_points_no_box_holds_reach_the_costmap_as_undetected() -> None:
    """The navigator hands segmentation's ``undetected`` points to the costmap: outside the
    curtain's box they weigh ``evidence_undetected_hit`` (a cell the box cleared survives one
    frame the box ends short of it, by hysteresis and the weak vote), inside a chair's box in
    full (the cell is re-marked at once)."""
    pts = _scan()
    cfg = CostmapConfig(robot_radius=0.1, min_obstacle_height=-1.0)  # evidence over time
    img = [np.zeros((100, 100, 3), np.uint8) for _ in range(4)]
    det = ScriptedDetector()
    lc = LayeredCostmap(_static(), cfg)
    nav = Navigator(lc, det, parse=PARSE, segmentation=SegmentationOptions(
        avoid_margin_px=0.0, trust_margin_px=0.0, depth_gate_m=None))
    pipe = _Pipe(nav)
    for k in (0, 1):  # two frames: the whole scan cleared
        det.script[id(img[k])] = [Detection("curtain", 50, 50, 98, 98)]
        pipe.process(img[k], pts, np.eye(4))
    edge = lc.costmap.world_to_map(*pts[0, :2])
    assert lc.cleared[edge[1], edge[0]]
    det.script[id(img[2])] = [Detection("curtain", 50, 50, 60, 60)]  # ends short of the edge
    pipe.process(img[2], pts, np.eye(4))
    assert lc.cleared[edge[1], edge[0]]  # 2 - 0.5: still cleared
    det.script[id(img[3])] = [Detection("curtain", 50, 50, 60, 60),  # chairs at both ends
                              Detection("chair", 5, 50, 20, 98), Detection("chair", 95, 50, 20, 98)]
    pipe.process(img[3], pts, np.eye(4))
    assert not lc.cleared[edge[1], edge[0]]  # 1.5 - 2: condemned


def test_detections_apply_only_to_the_scan_of_their_image():
    det, lc, pipe = _pipe()
    img_a, img_b = np.zeros((100, 100, 3), np.uint8), np.zeros((100, 100, 3), np.uint8)
    det.script[id(img_a)] = [Detection("curtain", 50, 50, 100, 100)]
    a = pipe.process(img_a, _scan(), np.eye(4))
    b = pipe.process(img_b, _scan(), np.eye(4))  # same points, an image with no detections
    assert a.traversable.all()
    assert not b.traversable.any() and b.untraversable.all()
    c = lc.costmap.world_to_map(2.01, 0.0)
    # Frame b detected nothing traversable: a missed detection judges nothing, so the
    # curtain stays cleared (its points are marked by the obstacle layer, and overwritten).
    assert lc.cleared[c[1], c[0]]
    # Frame c sees the curtain elsewhere in the image: its points here are condemned.
    img_c = np.zeros((100, 100, 3), np.uint8)
    det.script[id(img_c)] = [Detection("curtain", 90, 50, 10, 100)]
    pipe.process(img_c, _scan(), np.eye(4))
    assert not lc.cleared[c[1], c[0]]


def test_avoid_margin_keeps_the_edge_of_an_untraversable_object():
    pts = np.array([[2.01, 0.0, 0.0]])  # u = 50
    for margin, expect in ((0.0, True), (2.0, False)):
        det, _lc, pipe = _pipe(margin=margin)
        img = np.zeros((100, 100, 3), np.uint8)
        # the chair's box ends one pixel left of the point; the curtain's box holds it
        det.script[id(img)] = [Detection("curtain", 50, 50, 100, 100),
                               Detection("chair", 44.5, 50, 10, 20)]
        fr = pipe.process(img, pts, np.eye(4))
        assert bool(fr.traversable[0]) is expect


def test_trust_margin_keeps_the_rim_of_a_traversable_region_untraversable():
    # Points at u = 50 -/+ 100 * y / 2.01; the curtain box spans u in [20, 80).
    y = np.array([0.0, 0.5, 0.58, 0.62])  # u = 50, 25.1, 21.1, 19.2
    pts = np.stack([np.full(4, 2.01), y, np.zeros(4)], axis=1)
    for trust, expect in ((0.0, [True, True, True, False]), (4.0, [True, True, False, False])):
        det, _lc, pipe = _pipe(trust=trust)
        img = np.zeros((100, 100, 3), np.uint8)
        mask = np.zeros((100, 100), bool)
        mask[20:80, 20:80] = True
        det.script[id(img)] = [Detection("curtain", 50, 50, 60, 60, mask=mask)]
        assert pipe.process(img, pts, np.eye(4)).traversable.tolist() == expect
        # the mask is eroded like the box (SegmentationOptions(use_masks=True))
        pipe.segmentation_options = SegmentationOptions(use_masks=True, trust_margin_px=trust,
                                                        depth_gate_m=None)
        assert pipe.process(img, pts, np.eye(4)).traversable.tolist() == expect
    # A traversable detection narrower than twice the margin clears nothing.
    det, _lc, pipe = _pipe(trust=4.0)
    img = np.zeros((100, 100, 3), np.uint8)
    det.script[id(img)] = [Detection("curtain", 50, 50, 7, 60)]
    assert not pipe.process(img, pts[:1], np.eye(4)).traversable.any()


def test_only_confident_traversable_detections_clear():
    pts = np.array([[2.01, 0.0, 0.0], [2.01, 0.5, 0.0]])  # u = 50 and 25.1
    for score, expect in ((0.3, [False, False]), (0.5, [True, True]), (0.9, [True, True])):
        det, _lc, pipe = _pipe()
        img = np.zeros((100, 100, 3), np.uint8)
        det.script[id(img)] = [Detection("curtain", 50, 50, 60, 60, score=score)]
        assert pipe.process(img, pts, np.eye(4)).traversable.tolist() == expect
    # A detection to avoid counts at any score: a weak chair still blocks the curtain.
    det, _lc, pipe = _pipe()
    img = np.zeros((100, 100, 3), np.uint8)
    det.script[id(img)] = [Detection("curtain", 50, 50, 60, 60, score=0.9),
                           Detection("chair", 50, 50, 10, 10, score=0.05)]
    assert pipe.process(img, pts, np.eye(4)).traversable.tolist() == [False, True]


def test_no_return_and_too_close_beams_neither_clear_nor_mark():
    det, lc, pipe = _pipe()
    img = np.zeros((100, 100, 3), np.uint8)
    det.script[id(img)] = [Detection("curtain", 50, 50, 100, 100)]
    pts = np.array([[2.01, 0.0, 0.0], [np.nan, np.nan, np.nan], [2.01, 0.3, 0.0]])
    hit = np.array([True, False, False])
    fr = pipe.process(img, pts, np.eye(4), hit=hit)
    assert fr.traversable.tolist() == [True, False, False]
    assert fr.stats.n_nonfinite == 1
    c = lc.costmap.world_to_map(2.01, 0.3)
    assert not lc.cleared[c[1], c[0]]  # a no-return beam is never traversable evidence


def test_bad_input_is_reported():
    _det, _lc, pipe = _pipe()
    img = np.zeros((100, 100, 3), np.uint8)
    with pytest.raises(InputError, match=r"\(N, 3\)"):
        pipe.process(img, np.zeros((4, 2)), np.eye(4))
    with pytest.raises(InputError, match="hit"):
        pipe.process(img, np.zeros((4, 3)), np.eye(4), hit=np.ones(3, bool))
    with pytest.raises(InputError, match="T_cam_lidar"):
        Frame(0, img, CAM, np.zeros((1, 3)), np.ones(1, bool), np.eye(4), np.eye(3))
    with pytest.raises(InputError, match="image must be"):
        Frame(0, img.astype(np.float32), CAM, np.zeros((1, 3)), np.ones(1, bool), np.eye(4),
              np.eye(4))
    with pytest.raises(InputError, match="camera is 100x100"):
        Frame(0, np.zeros((50, 100, 3), np.uint8), CAM, np.zeros((1, 3)), np.ones(1, bool),
              np.eye(4), np.eye(4))
    with pytest.raises(ConfigError, match="avoid_margin"):
        SegmentationOptions(avoid_margin_px=-1)
    with pytest.raises(ConfigError, match="min_traversable_score"):
        SegmentationOptions(min_traversable_score=1.5)
    with pytest.raises(ConfigError, match="trust_margin"):
        SegmentationOptions(trust_margin_px=float("nan"))
    with pytest.raises(InputError, match="Frame"):
        pipe.nav.process((img, np.zeros((1, 3))))  # type: ignore[arg-type]


def test_a_detector_returning_garbage_is_a_clear_error():
    class Broken:
        def detect(self, image, prompts):
            return None

    lc = LayeredCostmap(_static(), PAPER_CM)
    pipe = _Pipe(Navigator(lc, Broken(), parse=PARSE))
    with pytest.raises(InputError, match="returned NoneType"):
        pipe.process(np.zeros((100, 100, 3), np.uint8), _scan(), np.eye(4))


def test_recorded_detections_are_used_instead_of_the_detector():
    lc = LayeredCostmap(_static(), PAPER_CM)
    nav = Navigator(lc, None, parse=PARSE)
    img = np.zeros((100, 100, 3), np.uint8)
    pts = _scan()
    frame = Frame(7, img, CAM, pts, np.ones(len(pts), bool), np.eye(4), T_OPTICAL_FROM_BODY,
                  detections=(Detection("curtain", 50, 50, 100, 100),))
    fr = nav.process(frame)
    assert fr.stamp_ns == 7 and fr.traversable.sum() > 0 and fr.mode == "sync"
    curtain = lc.costmap.world_to_map(2.01, 0.0)
    assert lc.cleared[curtain[1], curtain[0]]
    # A scan between two recorded detections (none at its stamp, no detector to run): its hits
    # mark the obstacle layer at once, but it cannot undo what a judged frame cleared.
    chair = np.array([[1.0, -1.0, 0.0]])
    fr = nav.process(Frame(8, img, CAM, np.r_[pts, chair], np.ones(len(pts) + 1, bool),
                           np.eye(4), T_OPTICAL_FROM_BODY))
    assert fr.mode == "unjudged" and not fr.traversable.any() and fr.detections == []
    c = lc.costmap.world_to_map(1.0, -1.0)
    assert lc.costmap.data[c[1], c[0]] == LETHAL_OBSTACLE
    assert lc.cleared[curtain[1], curtain[0]]
    assert lc.costmap.data[curtain[1], curtain[0]] != LETHAL_OBSTACLE


def test_a_new_instruction_forgets_what_the_old_one_cleared():
    det, lc, pipe = _pipe()
    img = np.zeros((100, 100, 3), np.uint8)
    det.script[id(img)] = [Detection("curtain", 50, 50, 100, 100)]
    pipe.process(img, _scan(), np.eye(4))
    c = lc.costmap.world_to_map(2.01, 0.0)
    assert lc.cleared[c[1], c[0]] and lc.costmap.data[c[1], c[0]] != LETHAL_OBSTACLE
    pipe.nav.set_parse(ParseResult("watch out for the curtain", (Landmark("curtain", False),)))
    assert not lc.cleared.any()
    assert lc.costmap.data[c[1], c[0]] == LETHAL_OBSTACLE  # the SLAM map's curtain is back
    assert pipe.nav.prompts == ["curtain"]


def test_instruct_uses_the_injected_parser():
    from travnav.instruction import get_parser

    lc = LayeredCostmap(_static(), PAPER_CM)
    nav = Navigator(lc, ScriptedDetector(), parser=get_parser("rules"))
    parse = nav.instruct("go through the curtain and watch out for the chair")
    assert nav.attributes == parse.attributes == {"curtain": True, "chair": False}
    with pytest.raises(InputError, match="no parser"):
        Navigator(lc).instruct("go through the curtain")


def test_labels_find_their_prompt_whatever_the_case_article_or_plural():
    """A detector's or a recording's label is mapped to the one prompt it answers; before,
    "Curtains" fell to untraversable against {"curtain": True}."""
    for label in ("curtain", "Curtains", "the curtain"):
        det, _lc, pipe = _pipe(trust=0.0)
        img = np.zeros((100, 100, 3), np.uint8)
        det.script[id(img)] = [Detection(label, 50, 50, 100, 100)]
        assert pipe.process(img, _scan(), np.eye(4)).traversable.all(), label
    # a label that answers no prompt, or two at once, stays an obstacle
    for label in ("sofa", "curtain chair"):
        det, _lc, pipe = _pipe(trust=0.0)
        img = np.zeros((100, 100, 3), np.uint8)
        det.script[id(img)] = [Detection(label, 50, 50, 100, 100)]
        fr = pipe.process(img, _scan(), np.eye(4))
        assert not fr.traversable.any() and fr.detections[0].prompt_index is None, label


def test_points_carry_the_landmark_of_the_detection_that_decided_them() -> None:
    """The action-aware layer reads an object's depth per landmark across frames, so each
    point gets its deciding detection's prompt index: two boxes of one prompt (a strip door
    detected strip by strip) are one landmark; no detection or no prompt is -1."""
    from travnav.navigator import _landmark_of
    from travnav.perception.types import Detection

    dets = [Detection("strip door", 10, 10, 4, 4, prompt_index=1),
            Detection("strip door", 30, 10, 4, 4, prompt_index=1),
            Detection("chair", 50, 10, 4, 4, prompt_index=None),
            Detection("curtain", 70, 10, 4, 4, prompt_index=-2)]  # a bad third-party index
    got = _landmark_of(dets, np.array([0, 1, -1, 2, 1, 3]))
    np.testing.assert_array_equal(got, [1, 1, -1, -1, 1, -1])
    assert _landmark_of([], np.array([-1, -1])).tolist() == [-1, -1]
