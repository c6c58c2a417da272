"""project(): against OpenCV (independent reference) on random points, transforms and
distortion, plus validity rules and bad input."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from travnav.errors import InputError
from travnav.geometry import (
    DEPTH_EPS,
    PIXEL_CENTRE_OFFSET,
    PinholeCamera,
    Projection,
    apply_transform,
    invert_transform,
    project,
    transform_from_xyz_rpy,
)

TOL_PX = 1e-6
W, H = 640, 480


def _points_in_view(rng: np.random.Generator, n: int, half_tan: float) -> np.ndarray:
    """Optical-frame points in front of the camera within a +-atan(half_tan) field of view."""
    z = rng.uniform(0.3, 30.0, n)
    x = rng.uniform(-half_tan, half_tan, n) * z
    y = rng.uniform(-half_tan, half_tan, n) * z
    return np.c_[x, y, z]


def _random_pose(rng: np.random.Generator) -> np.ndarray:
    return transform_from_xyz_rpy(rng.uniform(-2, 2, 3), rng.uniform(-np.pi, np.pi, 3))


def _rvec_tvec(T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rvec, _ = cv2.Rodrigues(T[:3, :3])
    return rvec, T[:3, 3].copy()


def _check_against(reference_uv: np.ndarray, proj: Projection, pts_cam: np.ndarray,
                   cam: PinholeCamera) -> None:
    """Every point valid by the independent rule projects to OpenCV's pixel, and valid is
    exactly that rule. OpenCV puts pixel centres at integers, travnav's box coordinates at
    i + 0.5: the reference is shifted by PIXEL_CENTRE_OFFSET."""
    reference_uv = reference_uv + PIXEL_CENTRE_OFFSET
    r = np.hypot(pts_cam[:, 0] / pts_cam[:, 2], pts_cam[:, 1] / pts_cam[:, 2])
    u_ref, v_ref = reference_uv[:, 0], reference_uv[:, 1]
    expected = ((pts_cam[:, 2] > DEPTH_EPS) & (r <= cam.max_radius) & (u_ref >= 0)
                & (u_ref < cam.width) & (v_ref >= 0) & (v_ref < cam.height))
    # Points within 1e-6 px of the image border may go either way.
    border = (np.minimum.reduce([np.abs(u_ref), np.abs(u_ref - cam.width), np.abs(v_ref),
                                 np.abs(v_ref - cam.height)]) < TOL_PX)
    np.testing.assert_array_equal(proj.valid[~border], expected[~border])
    assert proj.valid.any()
    np.testing.assert_allclose(proj.u[proj.valid], u_ref[proj.valid], rtol=0, atol=TOL_PX)
    np.testing.assert_allclose(proj.v[proj.valid], v_ref[proj.valid], rtol=0, atol=TOL_PX)
    np.testing.assert_allclose(proj.depth, pts_cam[:, 2], rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(
        proj.pixel[proj.valid],
        np.floor(v_ref[proj.valid]).astype(int) * cam.width + np.floor(u_ref[proj.valid]))
    assert np.all(proj.pixel[~proj.valid] == -1)


plumb_bob_d = st.tuples(st.floats(-0.3, 0.3), st.floats(-0.1, 0.1), st.floats(-0.01, 0.01),
                        st.floats(-0.01, 0.01), st.floats(-0.05, 0.05))
intrinsics = st.tuples(st.floats(200, 900), st.floats(200, 900), st.floats(250, 390),
                       st.floats(190, 290))


@settings(max_examples=60, deadline=None)
@given(intrinsics, plumb_bob_d, st.integers(0, 2**32 - 1))
def test_plumb_bob_matches_cv2_project_points(k, d, seed) -> None:
    rng = np.random.default_rng(seed)
    cam = PinholeCamera(*k, width=W, height=H, distortion_model="plumb_bob", D=d)
    T_cam_src = _random_pose(rng)
    pts_cam = _points_in_view(rng, 400, 1.0)
    pts_src = apply_transform(invert_transform(T_cam_src), pts_cam)
    ref, _ = cv2.projectPoints(pts_src.reshape(-1, 1, 3), *_rvec_tvec(T_cam_src), cam.K,
                               np.array(cam.D))
    _check_against(ref.reshape(-1, 2), project(pts_src, cam, T_cam_src), pts_cam, cam)


@settings(max_examples=40, deadline=None)
@given(intrinsics, plumb_bob_d,
       st.tuples(st.floats(-0.2, 0.2), st.floats(-0.05, 0.05), st.floats(-0.02, 0.02)),
       st.integers(0, 2**32 - 1))
def test_rational_polynomial_matches_cv2(k, d, k456, seed) -> None:
    rng = np.random.default_rng(seed)
    cam = PinholeCamera(*k, width=W, height=H, distortion_model="rational_polynomial",
                        D=d + k456)
    pts_cam = _points_in_view(rng, 400, 1.0)
    ref, _ = cv2.projectPoints(pts_cam.reshape(-1, 1, 3), np.zeros(3), np.zeros(3), cam.K,
                               np.array(cam.D))
    _check_against(ref.reshape(-1, 2), project(pts_cam, cam, np.eye(4)), pts_cam, cam)


@settings(max_examples=60, deadline=None)
@given(intrinsics, st.tuples(st.floats(-0.05, 0.05), st.floats(-0.01, 0.01),
                             st.floats(-0.005, 0.005), st.floats(-0.001, 0.001)),
       st.floats(-0.01, 0.01), st.integers(0, 2**32 - 1))
def test_equidistant_matches_cv2_fisheye(k, d, alpha, seed) -> None:
    rng = np.random.default_rng(seed)
    fx = k[0]
    cam = PinholeCamera(*k, width=W, height=H, skew=alpha * fx, distortion_model="equidistant",
                        D=d)
    T_cam_src = _random_pose(rng)
    pts_cam = _points_in_view(rng, 400, 2.5)  # +-68 degrees: a fisheye sees wide
    pts_src = apply_transform(invert_transform(T_cam_src), pts_cam)
    K = cam.K.copy()
    K[0, 1] = 0.0  # cv2.fisheye takes skew as alpha, not in K
    ref, _ = cv2.fisheye.projectPoints(pts_src.reshape(-1, 1, 3), *_rvec_tvec(T_cam_src), K,
                                       np.array(cam.D), alpha=alpha)
    _check_against(ref.reshape(-1, 2), project(pts_src, cam, T_cam_src), pts_cam, cam)


def test_vectorisable_atan_is_within_one_ulp_of_numpy() -> None:
    from travnav.geometry.projection import atan_nonneg

    x = np.r_[0.0, np.geomspace(1e-12, 1e12, 20000), np.linspace(0, 5, 20001), 0.66,
              2.414213562373095, np.inf]
    got = np.array([atan_nonneg(v) for v in x])
    np.testing.assert_allclose(got, np.arctan(x), rtol=2.3e-16, atol=0)
    assert np.isnan(atan_nonneg(np.nan))


def test_skew_matches_its_formula_on_top_of_cv2() -> None:
    # cv2.projectPoints ignores K[0, 1]; skew adds skew * y_d to u, where y_d = (v - cy) / fy.
    rng = np.random.default_rng(3)
    d = (-0.2, 0.05, 0.001, -0.002, 0.01)
    cam0 = PinholeCamera(500, 480, 320, 240, width=W, height=H, distortion_model="plumb_bob",
                         D=d)
    cam = PinholeCamera(500, 480, 320, 240, width=W, height=H, skew=3.0,
                        distortion_model="plumb_bob", D=d)
    pts = _points_in_view(rng, 500, 0.5)
    ref, _ = cv2.projectPoints(pts.reshape(-1, 1, 3), np.zeros(3), np.zeros(3), cam0.K,
                               np.array(d))
    ref = ref.reshape(-1, 2)
    got = project(pts, cam, np.eye(4))
    u_cv, v_cv = got.u - PIXEL_CENTRE_OFFSET, got.v - PIXEL_CENTRE_OFFSET
    np.testing.assert_allclose(u_cv, ref[:, 0] + 3.0 * (ref[:, 1] - 240) / 480, atol=TOL_PX)
    np.testing.assert_allclose(v_cv, ref[:, 1], atol=TOL_PX)


def test_no_distortion_is_plain_pinhole() -> None:
    cam = PinholeCamera(100, 200, 50, 40, width=100, height=80)
    p = project(np.array([[1.0, -0.5, 4.0]]), cam, np.eye(4))
    # fx * x / z + cx = 75 in OpenCV's convention (pixel centres at integers): 75.5 here.
    assert (p.u[0], p.v[0], p.depth[0]) == (75.5, 15.5, 4.0)
    assert p.valid[0] and p.pixel[0] == 15 * 100 + 75


def test_behind_camera_and_at_the_camera_plane_are_not_valid() -> None:
    cam = PinholeCamera(100, 100, 50, 50, width=100, height=100)
    # The second point, mirrored behind the camera, would land on the image centre.
    pts = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [0.0, 0.0, DEPTH_EPS],
                    [0.0, 0.0, 2 * DEPTH_EPS], [0.0, 0.0, 0.0], [1e-9, 1e-9, -1e-3]])
    p = project(pts, cam, np.eye(4))
    np.testing.assert_array_equal(p.valid, [True, False, False, True, False, False])
    assert p.finite.all() and p.n_nonfinite == 0


def test_image_bounds_are_half_open() -> None:
    # cx = cy = -0.5 cancels the pixel-centre offset, so box coordinates u = 100 * x / z.
    cam = PinholeCamera(100, 100, -0.5, -0.5, width=10, height=5)
    u = np.array([0.0, 9.999, 10.0, -1e-9, 5.0, 5.0])
    v = np.array([0.0, 4.999, 1.0, 1.0, 5.0, -0.0])
    p = project(np.c_[u / 100, v / 100, np.ones(6)], cam, np.eye(4))
    np.testing.assert_array_equal(p.valid, [True, True, False, False, False, True])
    assert p.pixel[1] == 4 * 10 + 9


def test_points_beyond_the_distortion_fold_are_not_valid() -> None:
    # Strong barrel distortion: x_d = r (1 - 0.3 r^2) folds at r ~ 1.05 and returns to the
    # image centre for r = sqrt(1/0.3) ~ 1.83, i.e. a point ~61 degrees off-axis.
    cam = PinholeCamera(100, 100, 50, 50, width=100, height=100, distortion_model="plumb_bob",
                        D=(-0.3, 0, 0, 0, 0))
    r = np.sqrt(1 / 0.3) + 0.01
    p = project(np.array([[r, 0.0, 1.0], [0.5, 0.0, 1.0]]), cam, np.eye(4))
    assert 0 <= p.u[0] < 100  # it *would* land in the image...
    np.testing.assert_array_equal(p.valid, [False, True])  # ...but it is not valid


def test_nonfinite_points_are_kept_in_place_and_counted() -> None:
    cam = PinholeCamera(100, 100, 50, 50, width=100, height=100)
    T = transform_from_xyz_rpy((0.1, 0.2, 0.3), (0.1, -0.2, 0.3))
    pts = np.array([[0, 0, 2.0], [np.nan, 0, 2], [0, np.inf, 2], [0, 0, -np.inf],
                    [0.1, 0.1, 3.0], [np.inf, -np.inf, np.nan]])
    p = project(pts, cam, T)
    np.testing.assert_array_equal(p.finite, [True, False, False, False, True, False])
    assert p.n_nonfinite == 4
    assert not p.valid[~p.finite].any()
    assert np.all(p.pixel[~p.finite] == -1)
    np.testing.assert_array_equal(p.valid[p.finite],
                                  project(pts[p.finite], cam, T).valid)


@pytest.mark.parametrize("dtype", [np.float32, np.int64])
def test_other_dtypes_and_layouts(dtype) -> None:
    cam = PinholeCamera(100, 100, 50, 50, width=100, height=100)
    pts = np.array([[1, 2, 10], [0, 0, 5], [3, -1, 7]], dtype=dtype)
    ref = project(pts.astype(np.float64), cam, np.eye(4))
    for variant in (pts, np.asfortranarray(pts), pts.tolist()):
        got = project(variant, cam, np.eye(4))
        np.testing.assert_array_equal(got.u, ref.u)
        np.testing.assert_array_equal(got.valid, ref.valid)


def test_many_points_cross_chunk_boundaries() -> None:
    # The kernel works in chunks of 1024; check an odd size against a pure-numpy pinhole.
    rng = np.random.default_rng(0)
    cam = PinholeCamera(300, 310, 320, 240, width=W, height=H)
    pts = rng.normal(size=(5001, 3)) * [3, 3, 5]
    p = project(pts, cam, np.eye(4))
    with np.errstate(divide="ignore", invalid="ignore"):
        u = 300 * pts[:, 0] / pts[:, 2] + 320 + PIXEL_CENTRE_OFFSET
        v = 310 * pts[:, 1] / pts[:, 2] + 240 + PIXEL_CENTRE_OFFSET
    ok = (pts[:, 2] > DEPTH_EPS) & (u >= 0) & (u < W) & (v >= 0) & (v < H)
    np.testing.assert_array_equal(p.valid, ok)
    np.testing.assert_allclose(p.u[ok], u[ok], atol=1e-9)


@pytest.mark.parametrize("model", ["plumb_bob", "equidistant"])
def test_threaded_path_equals_the_serial_one(monkeypatch, model: str) -> None:
    # Above PARALLEL_MIN_POINTS the chunks are split over threads; results must not change.
    import travnav.geometry.projection as projection

    rng = np.random.default_rng(1)
    D = (0.05, -0.01, 0.001, -0.001, 0.0) if model == "plumb_bob" else (0.02, 0.01, 0.0, 0.0)
    cam = PinholeCamera(300, 310, 320, 240, width=W, height=H, distortion_model=model, D=D)
    pts = rng.normal(size=(70_001, 3)) * [3, 3, 5]
    pts[::997] = np.nan
    threaded = project(pts, cam, np.eye(4))
    monkeypatch.setattr(projection, "PARALLEL_MIN_POINTS", 10**12)
    serial = project(pts, cam, np.eye(4))
    for name in ("u", "v", "depth", "valid", "finite", "pixel"):
        np.testing.assert_array_equal(getattr(threaded, name), getattr(serial, name))
    assert threaded.n_nonfinite == serial.n_nonfinite == len(pts[::997])


def test_empty_input() -> None:
    cam = PinholeCamera(100, 100, 50, 50, width=100, height=100)
    p = project(np.zeros((0, 3)), cam, np.eye(4))
    assert len(p) == 0 and p.n_nonfinite == 0 and p.valid.shape == (0,)


@pytest.mark.parametrize(
    ("points", "T", "match"),
    [
        (np.zeros((4, 2)), np.eye(4), r"shape \(N, 3\), got \(4, 2\)"),
        (np.zeros(3), np.eye(4), r"shape \(N, 3\), got \(3,\)"),
        (np.zeros((2, 3), dtype=complex), np.eye(4), "dtype complex"),
        (np.array([["a", "b", "c"]]), np.eye(4), "dtype <U1"),
        (np.ones((2, 3), dtype=bool), np.eye(4), "dtype bool"),
        (np.zeros((2, 3)), np.eye(3), "T_cam_src must be a 4x4"),
        (np.zeros((2, 3)), np.diag([1.0, 1, 2, 1]), "T_cam_src: upper-left"),
    ],
)
def test_bad_input(points, T, match: str) -> None:
    cam = PinholeCamera(100, 100, 50, 50, width=100, height=100)
    with pytest.raises(InputError, match=match):
        project(points, cam, T)
    with pytest.raises(InputError, match="PinholeCamera"):
        project(np.zeros((1, 3)), "camera", np.eye(4))  # type: ignore[arg-type]


def test_from_uv_uses_the_same_rule() -> None:
    rng = np.random.default_rng(1)
    cam = PinholeCamera(300, 300, 320, 240, width=W, height=H)
    pts = _points_in_view(rng, 300, 1.5)
    pts[::7] *= -1
    pts[3] = np.nan
    p = project(pts, cam, np.eye(4))
    q = Projection.from_uv(p.u, p.v, p.depth, W, H)
    np.testing.assert_array_equal(q.valid, p.valid)
    np.testing.assert_array_equal(q.pixel, p.pixel)
    r = Projection.from_uv([1.5, np.nan, 2.0, 3.0, 639.5], [2.5, 1.0, np.inf, 4.0, 479.9],
                           [1.0, 1.0, 1.0, -1.0, 2.0], W, H)
    np.testing.assert_array_equal(r.valid, [True, False, False, False, True])
    np.testing.assert_array_equal(r.pixel, [2 * W + 1, -1, -1, -1, 479 * W + 639])
    assert r.n_nonfinite == 2
    with pytest.raises(InputError, match="width must be a positive integer"):
        Projection.from_uv([1.0], [1.0], [1.0], 0, H)
