"""SegmentationOptions: mask mode and depth gating (both opt-in), and option validation."""

from __future__ import annotations

import numpy as np
import pytest

from travnav.errors import ConfigError, InputError
from travnav.geometry import PinholeCamera, Projection, camera_extrinsic, project
from travnav.perception.types import Detection
from travnav.segmentation import SegmentationOptions, foreground_depth, segment

PAPER = SegmentationOptions.paper()  # eq. 3 as the paper states it

MASKS = SegmentationOptions.paper(use_masks=True)
W, H = 64, 48


def _proj(u, v, depth=None) -> Projection:
    u = np.asarray(u, dtype=float)
    return Projection.from_uv(u, v, np.ones_like(u) if depth is None else depth, W, H)


# --- masks ------------------------------------------------------------------------------------

def _disc_mask(cx: float, cy: float, r: float) -> np.ndarray:
    jj, ii = np.mgrid[0:H, 0:W]
    return (ii + 0.5 - cx) ** 2 + (jj + 0.5 - cy) ** 2 <= r * r


def test_mask_replaces_box_only_when_enabled() -> None:
    det = Detection("curtain", 32, 24, 40, 40, mask=_disc_mask(32, 24, 10))
    proj = _proj([32.0, 14.0, 48.0], [24.0, 24.0, 40.0])  # centre, edge of disc, box corner
    boxed = segment(proj, [det], {"curtain": True}, PAPER)
    masked = segment(proj, [det], {"curtain": True}, MASKS)
    np.testing.assert_array_equal(boxed.traversable, [True, True, True])
    np.testing.assert_array_equal(masked.traversable, [True, False, False])
    np.testing.assert_array_equal(masked.decided_by, [0, -1, -1])
    assert masked.detections_at(0) == (0,) and masked.detections_at(2) == ()


def test_mask_mode_falls_back_to_box_without_mask_and_keeps_overlap_rule() -> None:
    curtain = Detection("curtain", 32, 24, 40, 40, mask=_disc_mask(32, 24, 10))
    chair = Detection("chair", 34, 24, 4, 4)  # no mask: its box is used
    proj = _proj([28.0, 34.5, 12.5], [24.0, 24.5, 4.5])
    seg = segment(proj, [curtain, chair], {"curtain": True, "chair": False}, MASKS)
    np.testing.assert_array_equal(seg.traversable, [True, False, False])
    np.testing.assert_array_equal(seg.decided_by, [0, 1, -1])


def test_mask_validation() -> None:
    proj = _proj([1.0], [1.0])
    bad_shape = Detection("curtain", 5, 5, 3, 3, mask=np.ones((H, W + 1), bool))
    with pytest.raises(InputError, match=r"detections\[0\].*mask shape \(48, 65\) does not "
                                         r"match the image \(48, 64\)"):
        segment(proj, [bad_shape], {"curtain": True}, MASKS)
    soft = Detection("curtain", 5, 5, 3, 3, mask=np.full((H, W), 0.5))
    with pytest.raises(InputError, match=r"detections\[0\].*mask must be boolean"):
        segment(proj, [soft], {"curtain": True}, MASKS)
    ints = Detection("curtain", 5, 5, 3, 3, mask=np.ones((H, W), np.uint8))
    assert segment(proj, [ints], {"curtain": True}, MASKS).traversable.all()
    # Without use_masks a malformed mask is not looked at.
    assert segment(proj, [bad_shape], {"curtain": True}, PAPER).n_traversable == 0


# --- depth gating -----------------------------------------------------------------------------

CAM = PinholeCamera(300, 300, 320, 240, width=640, height=480)
T_CAM_LIDAR = camera_extrinsic(np.eye(4))  # camera at the LiDAR, both looking along +x


def _grid(x: float, y0: float, y1: float, z0: float, z1: float, step: float) -> np.ndarray:
    ys, zs = np.meshgrid(np.arange(y0, y1, step), np.arange(z0, z1, step))
    return np.c_[np.full(ys.size, x), ys.ravel(), zs.ravel()]


def _curtain_scene() -> tuple[np.ndarray, np.ndarray, Detection]:
    """A 1 m x 1 m curtain 2 m ahead, a wall 5 m ahead seen around it, and a loose box that
    extends 40% beyond the curtain. Returns (points, is_curtain, box)."""
    curtain = _grid(2.0, -0.5, 0.5, -0.5, 0.5, 0.02)
    wall = _grid(5.0, -3.0, 3.0, -1.5, 1.5, 0.05)
    hidden = (np.abs(wall[:, 1]) <= 1.25) & (np.abs(wall[:, 2]) <= 1.25)  # behind the curtain
    points = np.r_[curtain, wall[~hidden]]
    is_curtain = np.r_[np.ones(len(curtain), bool), np.zeros((~hidden).sum(), bool)]
    # The curtain spans u, v = 320 -+ 75 px; the box is 1.4x that.
    return points, is_curtain, Detection("curtain", 320, 240, 210, 210)


def test_depth_gate_keeps_the_wall_behind_a_curtain_box() -> None:
    points, is_curtain, box = _curtain_scene()
    proj = project(points, CAM, T_CAM_LIDAR)
    plain = segment(proj, [box], {"curtain": True}, PAPER)
    wall_in_box = ~is_curtain & (plain.decided_by == 0)
    assert wall_in_box.sum() > 100
    assert plain.traversable[wall_in_box].all()  # the paper's rule clears the wall
    gated = segment(proj, [box], {"curtain": True}, SegmentationOptions.paper(depth_gate_m=0.3))
    assert gated.traversable[is_curtain].all()
    assert not gated.traversable[~is_curtain].any()
    assert gated.untraversable[wall_in_box].all()
    np.testing.assert_array_equal(gated.gated, wall_in_box)
    assert gated.n_gated == wall_in_box.sum()
    assert (gated.decided_by[wall_in_box] == 0).all()
    assert gated.gate_depths[0] == pytest.approx(2.0, abs=1e-9)


def test_depth_gate_ignores_sparse_points_in_front_and_gates_them() -> None:
    points, is_curtain, box = _curtain_scene()
    stray = np.array([[1.0, 0.0, 0.0], [1.2, 0.05, 0.0]])  # two sparse returns in front
    proj = project(np.r_[stray, points], CAM, T_CAM_LIDAR)
    seg = segment(proj, [box], {"curtain": True}, SegmentationOptions.paper(depth_gate_m=0.3))
    assert seg.gate_depths[0] == pytest.approx(2.0, abs=1e-9)
    assert not seg.traversable[:2].any() and seg.gated[:2].all()
    assert seg.traversable[2:][is_curtain].all()


def test_depth_gate_regions_are_independent_and_untraversable_regions_untouched() -> None:
    near = _grid(2.0, -0.2, 0.2, -0.2, 0.2, 0.02)  # u ~ 290..350 at 2 m
    far = _grid(4.0, -1.6, -1.2, -0.2, 0.2, 0.02)  # u ~ 410..440 at 4 m
    wall = _grid(6.0, -3.0, 3.0, -0.2, 0.2, 0.05)
    proj = project(np.r_[near, far, wall], CAM, T_CAM_LIDAR)
    dets = [Detection("curtain", 320, 240, 80, 80), Detection("door", 425, 240, 50, 60),
            Detection("chair", 200, 240, 40, 40)]
    seg = segment(proj, dets, {"curtain": True, "door": True, "chair": False},
                  SegmentationOptions.paper(depth_gate_m=0.25))
    assert seg.gate_depths == pytest.approx({0: 2.0, 1: 4.0})
    n_near, n_far = len(near), len(far)
    assert seg.traversable[:n_near + n_far].all()
    assert not seg.traversable[n_near + n_far:].any()
    chair_pts = seg.decided_by == 2
    assert chair_pts.any() and not seg.gated[chair_pts].any()


def test_depth_gate_clears_nothing_without_enough_support() -> None:
    proj = _proj([10.5, 11.5], [10.5, 10.5], [2.0, 2.05])
    box = Detection("curtain", 12, 12, 10, 10)
    seg = segment(proj, [box], {"curtain": True},
                  SegmentationOptions.paper(depth_gate_m=0.3, depth_gate_min_points=3,
                                            depth_gate_min_coverage=0.0))
    assert not seg.traversable.any() and seg.gated.all() and seg.gate_depths == {}
    seg = segment(proj, [box], {"curtain": True},
                  SegmentationOptions.paper(depth_gate_m=0.3, depth_gate_min_points=2,
                                            depth_gate_min_coverage=0.0))
    assert seg.traversable.all() and seg.gate_depths == {0: pytest.approx(2.025)}
    # two points 1 px apart do not span a 10 px box: with the span test, nothing is cleared
    seg = segment(proj, [box], {"curtain": True},
                  SegmentationOptions.paper(depth_gate_m=0.3, depth_gate_min_points=2))
    assert not seg.traversable.any() and seg.gate_depths == {}


def test_depth_gate_gates_an_object_standing_in_front_of_the_curtain() -> None:
    """The nearest dense cluster in a curtain's box is a chair in front of it: the paper's rule
    and a nearest-cluster gate clear the chair; the span test keeps only the curtain."""
    points, is_curtain, box = _curtain_scene()
    chair = _grid(1.2, -0.15, 0.15, -0.3, 0.0, 0.01)  # 0.3 m wide, 0.8 m before the curtain
    proj = project(np.r_[chair, points], CAM, T_CAM_LIDAR)
    n = len(chair)
    nearest = segment(proj, [box], {"curtain": True},
                      SegmentationOptions.paper(depth_gate_m=0.3, depth_gate_min_coverage=0.0))
    assert nearest.traversable[:n].all()  # the old rule: the chair is the "foreground"
    seg = segment(proj, [box], {"curtain": True}, SegmentationOptions.paper(depth_gate_m=0.3))
    assert seg.gate_depths[0] == pytest.approx(2.0, abs=1e-9)
    assert not seg.traversable[:n].any() and seg.untraversable[:n].all()
    visible = seg.decided_by[n:] == 0
    assert seg.traversable[n:][is_curtain & visible].all()


def test_foreground_depth() -> None:
    z = np.sort(np.r_[0.5, 3.0 + 0.01 * np.arange(20), 8.0 + 0.001 * np.arange(200)])
    assert foreground_depth(z, 0.3, 3, 0.05) == pytest.approx(3.095)
    # With a 20% density demand the 20-point surface (9%) is not a cluster; the far one is.
    assert foreground_depth(z, 0.3, 3, 0.2) == pytest.approx(8.0995)
    assert foreground_depth(z[:2], 0.3, 3, 0.0) is None
    assert foreground_depth(np.array([1.0, 2.0, 3.0, 4.0]), 0.3, 2, 0.0) is None


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"depth_gate_m": 0.0}, "depth_gate_m"),
        ({"depth_gate_m": -1.0}, "depth_gate_m"),
        ({"depth_gate_m": float("nan")}, "depth_gate_m"),
        ({"depth_gate_m": "0.3"}, "depth_gate_m"),
        ({"depth_gate_min_points": 0}, "depth_gate_min_points"),
        ({"depth_gate_min_fraction": 1.5}, "depth_gate_min_fraction"),
        ({"depth_gate_min_coverage": -0.1}, "depth_gate_min_coverage"),
        ({"use_masks": "yes"}, "use_masks"),
        ({"avoid_margin_px": -1}, "avoid_margin_px"),
        ({"trust_margin_px": float("nan")}, "trust_margin_px"),
        ({"min_traversable_score": 1.5}, "min_traversable_score"),
        ({"min_traversable_score": True}, "min_traversable_score"),
    ],
)
def test_option_validation(kwargs, match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        SegmentationOptions(**kwargs)


def test_defaults_are_safe_and_paper_turns_the_safety_rules_off() -> None:
    opts = SegmentationOptions()
    assert opts.use_masks is False and opts.depth_gate_m == 0.15
    assert (opts.avoid_margin_px, opts.trust_margin_px, opts.min_traversable_score) == (
        2.0, 4.0, 0.5)
    paper = SegmentationOptions.paper(use_masks=True)
    assert (paper.avoid_margin_px, paper.trust_margin_px, paper.min_traversable_score) == (
        0.0, 0.0, 0.0)
    assert paper.depth_gate_m is None
    assert paper.use_masks is True
