"""travnav.io.tf.TransformBuffer against an independent reference (scipy Slerp, explicit
matrix chains) and the tf2 behaviours it copies."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation, Slerp

from travnav.errors import InputError, TransformError
from travnav.io.tf import TransformBuffer

S = 1_000_000_000  # ns per second


def rigid(rng: np.random.Generator) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.random(random_state=rng).as_matrix()
    T[:3, 3] = rng.uniform(-3, 3, 3)
    return T


def reason_of(excinfo) -> str:
    return excinfo.value.reason


# ----------------------------------------------------------------------------- reference

class RefGapError(Exception):
    def __init__(self, reason: str) -> None:
        self.reason = reason


def ref_link(link: dict, t: int) -> np.ndarray:
    """One link at t, written independently: exact sample, scipy Slerp + np.interp, or gap."""
    if link["static"]:
        return link["mats"][0]
    stamps, mats = link["stamps"], link["mats"]
    if t == 0:
        return mats[-1]
    if t in stamps:
        return mats[stamps.index(t)]
    if t < stamps[0]:
        raise RefGapError("too_old")
    if t > stamps[-1] or len(stamps) == 1:
        raise RefGapError("in_future")
    rot = Slerp(np.array(stamps, float), Rotation.from_matrix([m[:3, :3] for m in mats]))
    out = np.eye(4)
    out[:3, :3] = rot([float(t)]).as_matrix()[0]
    for k in range(3):
        out[k, 3] = np.interp(t, stamps, [m[k, 3] for m in mats])
    return out


def ancestors(parent: list[int | None], k: int) -> list[int]:
    out = [k]
    while parent[out[-1]] is not None:
        out.append(parent[out[-1]])
    return out


def ref_lookup(parent, links, target: int, source: int, t: int):
    """T_target_source by explicit chains to the lowest common ancestor, or the set of
    reasons a correct implementation may give."""
    up_s, up_t = ancestors(parent, source), ancestors(parent, target)
    lca = next(f for f in up_s if f in up_t)
    path = up_s[:up_s.index(lca)] + up_t[:up_t.index(lca)]
    if t == 0:
        newest = [links[f]["stamps"][-1] for f in path if not links[f]["static"]]
        t = min(newest) if newest else 0
    reasons = set()
    for f in path + up_t[up_t.index(lca):-1]:
        try:
            ref_link(links[f], t)
        except RefGapError as gap:
            if f in path or reasons:
                reasons.add(gap.reason)
    if reasons:
        return None, reasons
    T_lca_source = np.eye(4)
    for f in reversed(up_s[:up_s.index(lca)]):
        T_lca_source = T_lca_source @ ref_link(links[f], t)
    T_lca_target = np.eye(4)
    for f in reversed(up_t[:up_t.index(lca)]):
        T_lca_target = T_lca_target @ ref_link(links[f], t)
    return np.linalg.inv(T_lca_target) @ T_lca_source, set()


@st.composite
def trees(draw):
    """A random tree of 2-6 frames: each non-root frame has a static link or 1-5 samples."""
    n = draw(st.integers(2, 6))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    parent: list[int | None] = [None] + [draw(st.integers(0, k - 1)) for k in range(1, n)]
    links: list[dict | None] = [None]
    for _ in range(1, n):
        if draw(st.booleans()):
            links.append({"static": True, "mats": [rigid(rng)]})
        else:
            stamps = sorted(draw(st.sets(st.integers(1, 40), min_size=1, max_size=5)))
            links.append({"static": False, "stamps": [s * S // 10 for s in stamps],
                          "mats": [rigid(rng) for _ in stamps]})
    slashes = [draw(st.booleans()) for _ in range(n)]
    return parent, links, slashes


def build(parent, links, slashes) -> TransformBuffer:
    buf = TransformBuffer()
    names = [("/" if sl else "") + f"f{k}" for k, sl in enumerate(slashes)]
    for k in range(1, len(parent)):
        link = links[k]
        if link["static"]:
            buf.set_transform(link["mats"][0], 123, names[parent[k]], names[k], static=True)
        else:
            # Insert out of order: the buffer must sort.
            for stamp, M in reversed(list(zip(link["stamps"], link["mats"], strict=True))):
                assert buf.set_transform(M, stamp, names[parent[k]], names[k])
    return buf


@settings(max_examples=250, deadline=None)
@given(trees(), st.data())
def test_lookup_matches_reference_on_random_trees(tree, data):
    parent, links, slashes = tree
    buf = build(parent, links, slashes)
    n = len(parent)
    assert buf.frames() == {f"f{k}" for k in range(n)}
    sample_stamps = sorted({s for link in links[1:] if not link["static"]
                            for s in link["stamps"]})
    for _ in range(6):
        target = data.draw(st.integers(0, n - 1))
        source = data.draw(st.integers(0, n - 1))
        t = data.draw(st.one_of(st.integers(1, 45 * S // 10), st.sampled_from([0, 1])
                                | st.sampled_from(sample_stamps or [7]).map(int)))
        if target == source:
            assert np.array_equal(buf.lookup(f"f{target}", f"f{source}", t), np.eye(4))
            continue
        expected, reasons = ref_lookup(parent, links, target, source, t)
        if expected is None:
            with pytest.raises(TransformError) as excinfo:
                buf.lookup(f"f{target}", f"f{source}", t)
            assert reason_of(excinfo) in reasons
            assert f"[f{source}]" in str(excinfo.value) and f"[f{target}]" in str(excinfo.value)
            assert not buf.can_transform(f"f{target}", f"f{source}", t)
        else:
            got = buf.lookup(f"f{target}", f"/f{source}", t)
            np.testing.assert_allclose(got, expected, atol=1e-9)
            assert buf.can_transform(f"/f{target}", f"f{source}", t)


@settings(max_examples=150, deadline=None)
@given(trees())
def test_exact_stamp_returns_stored_matrix_bit_for_bit(tree):
    parent, links, slashes = tree
    buf = build(parent, links, slashes)
    for k in range(1, len(parent)):
        link = links[k]
        if link["static"]:
            for t in (0, 1, 10**18):
                assert np.array_equal(buf.lookup(f"f{parent[k]}", f"f{k}", t), link["mats"][0])
            continue
        for stamp, M in zip(link["stamps"], link["mats"], strict=True):
            got = buf.lookup(f"f{parent[k]}", f"f{k}", stamp)
            assert np.array_equal(got, M)
            np.testing.assert_allclose(buf.lookup(f"f{k}", f"f{parent[k]}", stamp),
                                       np.linalg.inv(M), atol=1e-12)
        assert buf.latest_stamp(f"f{k}") == link["stamps"][-1]


# ------------------------------------------------------------------- the robot's tree

@pytest.fixture
def robot():
    """map->odom at 1 Hz (1..5 s), odom->base_link at 10 Hz (0.5..6 s), base_link->laser,
    base_link->camera_link->camera_optical static."""
    rng = np.random.default_rng(42)
    buf = TransformBuffer()
    map_odom = {s * S: rigid(rng) for s in range(1, 6)}
    odom_base = {s * S // 10: rigid(rng) for s in range(5, 61)}
    base_laser, base_cam, cam_opt = rigid(rng), rigid(rng), rigid(rng)
    for t, M in map_odom.items():
        buf.set_transform(M, t, "map", "odom")
    for t, M in odom_base.items():
        buf.set_transform(M, t, "odom", "base_link")
    buf.set_transform(base_laser, 0, "base_link", "laser", static=True)
    buf.set_transform(base_cam, 0, "base_link", "camera_link", static=True)
    buf.set_transform(cam_opt, 0, "camera_link", "camera_optical", static=True)
    links = {"odom": {"static": False, "stamps": list(map_odom), "mats": list(map_odom.values())},
             "base_link": {"static": False, "stamps": list(odom_base),
                           "mats": list(odom_base.values())},
             "laser": {"static": True, "mats": [base_laser]},
             "camera_link": {"static": True, "mats": [base_cam]},
             "camera_optical": {"static": True, "mats": [cam_opt]}}
    return buf, links


def test_robot_chain_interpolated(robot):
    buf, L = robot
    for t in (1 * S, 1_234_567_891, 2_500_000_000, 4_999_999_999, 5 * S):
        T_map_laser = ref_link(L["odom"], t) @ ref_link(L["base_link"], t) @ L["laser"]["mats"][0]
        np.testing.assert_allclose(buf.lookup("map", "laser", t), T_map_laser, atol=1e-12)
        T_opt_laser = (np.linalg.inv(L["camera_link"]["mats"][0] @ L["camera_optical"]["mats"][0])
                       @ L["laser"]["mats"][0])
        np.testing.assert_allclose(buf.lookup("camera_optical", "laser", t), T_opt_laser,
                                   atol=1e-12)
        p = np.array([1.0, -2.0, 0.5, 1.0])
        np.testing.assert_allclose(buf.lookup("laser", "map", t) @ (T_map_laser @ p), p,
                                   atol=1e-12)


def test_robot_chain_exact_is_the_product_of_stored_matrices(robot):
    buf, L = robot
    t = 3 * S  # both dynamic links have a sample here
    M1 = L["odom"]["mats"][L["odom"]["stamps"].index(t)]
    M2 = L["base_link"]["mats"][L["base_link"]["stamps"].index(t)]
    assert np.array_equal(buf.lookup("map", "base_link", t), M1 @ M2)
    assert np.array_equal(buf.lookup("odom", "base_link", t), M2)


def test_same_samples_any_insertion_order_give_identical_results(robot):
    buf, L = robot
    other = TransformBuffer()
    for child, parent in (("camera_optical", "camera_link"), ("laser", "base_link"),
                          ("camera_link", "base_link")):
        other.set_transform(L[child]["mats"][0], 9, parent, child, static=True)
    for child, parent in (("base_link", "odom"), ("odom", "map")):
        link = L[child]
        order = np.random.default_rng(1).permutation(len(link["stamps"]))
        for i in order:
            other.set_transform(link["mats"][i], link["stamps"][i], parent, child)
    for t in (1_700_000_001, 2 * S, 3_333_333_333, 0):
        assert np.array_equal(buf.lookup("camera_optical", "map", t),
                              other.lookup("camera_optical", "map", t))


def test_static_only_chain_works_at_any_time(robot):
    buf, L = robot
    expected = np.linalg.inv(L["laser"]["mats"][0]) @ L["camera_link"]["mats"][0]
    for t in (0, 1, 10**18):
        np.testing.assert_allclose(buf.lookup("laser", "camera_link", t), expected, atol=1e-12)
    assert buf.latest_common_time("laser", "camera_optical") == 0
    assert buf.latest_stamp("laser") is None and buf.latest_stamp("map") is None


def test_links_above_the_common_ancestor_are_not_needed(robot):
    buf, L = robot
    t = 5_500_000_000  # map->odom ends at 5 s, odom->base_link has data
    with pytest.raises(TransformError) as excinfo:
        buf.lookup("map", "laser", t)
    assert reason_of(excinfo) == "in_future"
    np.testing.assert_allclose(buf.lookup("odom", "camera_optical", t),
                               ref_link(L["base_link"], t) @ L["camera_link"]["mats"][0]
                               @ L["camera_optical"]["mats"][0], atol=1e-12)


def test_latest_common_time(robot):
    buf, _ = robot
    assert buf.latest_common_time("map", "laser") == 5 * S  # min(5 s, 6 s)
    assert buf.latest_common_time("odom", "camera_optical") == 6 * S
    assert np.array_equal(buf.lookup("map", "laser", 0), buf.lookup("map", "laser", 5 * S))
    assert np.array_equal(buf.lookup("laser", "odom", 0), buf.lookup("laser", "odom", 6 * S))
    assert buf.latest_common_time("map", "map") == 0


def test_extrapolation_errors_name_frames_stamp_and_range(robot):
    buf, _ = robot
    with pytest.raises(TransformError) as excinfo:
        buf.lookup("map", "laser", 400_000_000)
    msg = str(excinfo.value)
    assert reason_of(excinfo) == "too_old"
    assert "into the past" in msg and "0.400000000" in msg
    assert "[laser]" in msg and "[map]" in msg and "odom -> base_link" in msg
    assert "0.500000000" in msg and "6.000000000" in msg
    with pytest.raises(TransformError) as excinfo:
        buf.lookup("laser", "odom", 6 * S + 1)
    assert reason_of(excinfo) == "in_future"
    assert "into the future" in str(excinfo.value) and "6.000000001" in str(excinfo.value)
    assert isinstance(excinfo.value, LookupError)


def test_unknown_and_not_connected(robot):
    buf, _ = robot
    with pytest.raises(TransformError) as excinfo:
        buf.lookup("map", "gripper", S)
    assert reason_of(excinfo) == "unknown_frame" and "gripper" in str(excinfo.value)
    with pytest.raises(TransformError) as excinfo:
        buf.lookup("world", "map", S)
    assert reason_of(excinfo) == "unknown_frame" and "world" in str(excinfo.value)
    with pytest.raises(TransformError) as excinfo:
        buf.latest_stamp("world")
    assert reason_of(excinfo) == "unknown_frame"
    buf.set_transform(np.eye(4), S, "arm_base", "gripper", static=True)
    with pytest.raises(TransformError) as excinfo:
        buf.lookup("map", "gripper", 2 * S)
    assert reason_of(excinfo) == "not_connected"
    assert "'map'" in str(excinfo.value) and "'gripper'" in str(excinfo.value)
    with pytest.raises(TransformError) as excinfo:
        buf.lookup("gripper", "laser", 0)
    assert reason_of(excinfo) == "not_connected"
    assert not buf.can_transform("map", "gripper", 2 * S)
    assert buf.can_transform("map", "laser", 2 * S)


def test_identity_for_same_frame_even_unknown():
    buf = TransformBuffer()
    assert np.array_equal(buf.lookup("nowhere", "nowhere", 5), np.eye(4))  # tf2 skips checks
    assert np.array_equal(buf.lookup("/a", "a", 0), np.eye(4))
    assert buf.can_transform("nowhere", "/nowhere", 5)


# ------------------------------------------------------------------------- set_transform

def test_invalid_transforms_refused():
    buf = TransformBuffer()
    bad = [np.diag([2.0, 1.0, 1.0, 1.0]), np.full((4, 4), np.nan), np.eye(3),
           np.diag([1.0, 1.0, -1.0, 1.0]), "eye"]
    for M in bad:
        with pytest.raises(TransformError) as excinfo:
            buf.set_transform(M, S, "a", "b")
        assert reason_of(excinfo) == "invalid" and "a -> b" in str(excinfo.value)
    for args in ((np.eye(4), S, "a", "a"), (np.eye(4), S, "/a", "a"), (np.eye(4), S, "", "b"),
                 (np.eye(4), S, "/", "b"), (np.eye(4), -1, "a", "b"), (np.eye(4), 1.5, "a", "b"),
                 (np.eye(4), True, "a", "b"), (np.eye(4), S, "a", None)):
        with pytest.raises(TransformError) as excinfo:
            buf.set_transform(*args)
        assert reason_of(excinfo) == "invalid"
    assert buf.frames() == set()
    with pytest.raises(TransformError) as excinfo:
        buf.lookup("a", "b", -5)
    assert reason_of(excinfo) == "invalid"
    assert not buf.can_transform("a", "", 5)
    with pytest.raises(InputError):
        TransformBuffer(cache_time_ns=-1)


def test_stored_matrix_is_a_copy():
    buf = TransformBuffer()
    M = np.eye(4)
    buf.set_transform(M, S, "a", "b")
    M[0, 3] = 5.0
    got = buf.lookup("a", "b", S)
    assert got[0, 3] == 0.0
    got[1, 3] = 7.0  # the caller may scribble on what it gets
    assert buf.lookup("a", "b", S)[1, 3] == 0.0


def test_single_sample_only_at_its_stamp():
    buf = TransformBuffer()
    M = rigid(np.random.default_rng(0))
    buf.set_transform(M, 2 * S, "odom", "base_link")
    assert np.array_equal(buf.lookup("odom", "base_link", 2 * S), M)
    assert np.array_equal(buf.lookup("odom", "base_link", 0), M)
    for t, reason in ((2 * S - 1, "too_old"), (2 * S + 1, "in_future")):
        with pytest.raises(TransformError) as excinfo:
            buf.lookup("odom", "base_link", t)
        assert reason_of(excinfo) == reason
        assert "only time 2.000000000 is in the buffer" in str(excinfo.value)


def test_pruning_keeps_cache_time_before_newest():
    buf = TransformBuffer(cache_time_ns=S)
    for k in range(7):  # 0, 0.5, ... 3 s
        assert buf.set_transform(np.eye(4), k * S // 2, "odom", "base_link")
    assert buf.can_transform("odom", "base_link", 2 * S)  # exactly newest - cache_time: kept
    assert buf.can_transform("odom", "base_link", 2_200_000_000)
    with pytest.raises(TransformError) as excinfo:
        buf.lookup("odom", "base_link", 1_999_999_999)
    assert reason_of(excinfo) == "too_old" and "earliest data is at time 2.000000000" in str(
        excinfo.value)
    # Arriving already older than the cache: ignored (tf2's TF_OLD_DATA), reported by False.
    assert not buf.set_transform(np.eye(4), 1_999_999_999, "odom", "base_link")
    assert buf.set_transform(np.eye(4), 2_100_000_000, "odom", "base_link")  # late but in range
    assert buf.latest_stamp("base_link") == 3 * S


def test_duplicate_stamp_replaces_sample():
    buf = TransformBuffer()
    rng = np.random.default_rng(5)
    A, B, C = rigid(rng), rigid(rng), rigid(rng)
    buf.set_transform(A, S, "odom", "base_link")
    buf.set_transform(C, 3 * S, "odom", "base_link")
    buf.set_transform(B, S, "odom", "base_link")
    assert np.array_equal(buf.lookup("odom", "base_link", S), B)
    ref = ref_link({"static": False, "stamps": [S, 3 * S], "mats": [B, C]}, 2 * S)
    np.testing.assert_allclose(buf.lookup("odom", "base_link", 2 * S), ref, atol=1e-12)


def test_leading_slash_stripped():
    buf = TransformBuffer()
    T = np.eye(4)
    T[:3, 3] = [1.0, 2.0, 3.0]
    buf.set_transform(T, S, "/map", "/odom")
    assert buf.frames() == {"map", "odom"}
    for target, source in (("map", "odom"), ("/map", "odom"), ("map", "/odom")):
        assert np.array_equal(buf.lookup(target, source, S), T)
    assert buf.latest_stamp("/odom") == S


def test_slerp_takes_the_short_way_round():
    buf = TransformBuffer()
    A, B = np.eye(4), np.eye(4)
    A[:3, :3] = Rotation.from_euler("z", 170, degrees=True).as_matrix()
    B[:3, :3] = Rotation.from_euler("z", -170, degrees=True).as_matrix()
    buf.set_transform(A, S, "odom", "base_link")
    buf.set_transform(B, 2 * S, "odom", "base_link")
    mid = buf.lookup("odom", "base_link", 1_500_000_000)
    np.testing.assert_allclose(mid[:3, :3], Rotation.from_euler("z", 180, degrees=True)
                               .as_matrix(), atol=1e-12)
    quarter = Rotation.from_matrix(buf.lookup("odom", "base_link", 1_250_000_000)[:3, :3])
    assert quarter.as_euler("xyz", degrees=True)[2] == pytest.approx(175.0)
    # Nearly identical rotations (tiny angle) interpolate without blowing up.
    C = np.eye(4)
    C[:3, :3] = Rotation.from_rotvec([0.0, 0.0, 1e-12]).as_matrix()
    buf.set_transform(np.eye(4), 3 * S, "odom", "laser")
    buf.set_transform(C, 4 * S, "odom", "laser")
    np.testing.assert_allclose(buf.lookup("odom", "laser", 3_500_000_000), np.eye(4), atol=1e-12)


def test_reparenting_over_time_like_tf2():
    # tf2 stores the parent per sample: a child may move to another parent.
    buf = TransformBuffer()
    rng = np.random.default_rng(9)
    W_A, W_B = rigid(rng), rigid(rng)
    buf.set_transform(W_A, 0, "world", "shelf", static=True)
    buf.set_transform(W_B, 0, "world", "robot", static=True)
    S1, S2, R3, R4 = rigid(rng), rigid(rng), rigid(rng), rigid(rng)
    buf.set_transform(S1, 1 * S, "shelf", "box")
    buf.set_transform(S2, 2 * S, "shelf", "box")
    buf.set_transform(R3, 3 * S, "robot", "box")
    buf.set_transform(R4, 4 * S, "robot", "box")
    ref = ref_link({"static": False, "stamps": [S, 2 * S], "mats": [S1, S2]}, 1_500_000_000)
    np.testing.assert_allclose(buf.lookup("shelf", "box", 1_500_000_000), ref, atol=1e-12)
    # Between samples with different parents: the older sample as is (tf2's getData).
    assert np.array_equal(buf.lookup("shelf", "box", 2_500_000_000), S2)
    np.testing.assert_allclose(buf.lookup("world", "box", 2_500_000_000), W_A @ S2, atol=1e-12)
    np.testing.assert_allclose(buf.lookup("world", "box", 3 * S), W_B @ R3, atol=1e-12)
    assert buf.lookup("robot", "box", 3_500_000_000).shape == (4, 4)
    # At 1.5 s the box hangs under the shelf: robot is reached only via world.
    np.testing.assert_allclose(buf.lookup("robot", "box", 1_500_000_000),
                               np.linalg.inv(W_B) @ W_A @ ref, atol=1e-12)


def test_static_and_dynamic_replace_each_other_like_tf2():
    buf = TransformBuffer()
    rng = np.random.default_rng(11)
    D1, D2, Q = rigid(rng), rigid(rng), rigid(rng)
    buf.set_transform(D1, S, "a", "b")
    buf.set_transform(D2, 2 * S, "a", "b")
    buf.set_transform(Q, 5, "a", "b", static=True)
    assert np.array_equal(buf.lookup("a", "b", 10 * S), Q)
    assert buf.latest_stamp("b") is None
    buf.set_transform(D1, 7 * S, "a", "b")
    assert buf.latest_stamp("b") == 7 * S
    with pytest.raises(TransformError) as excinfo:
        buf.lookup("a", "b", 8 * S)
    assert reason_of(excinfo) == "in_future"


def test_loop_is_reported_at_lookup():
    # tf2 accepts the edges and fails the lookup ("the tf tree is invalid ... loop").
    buf = TransformBuffer()
    buf.set_transform(np.eye(4), 0, "a", "b", static=True)
    buf.set_transform(np.eye(4), 0, "b", "c", static=True)
    buf.set_transform(np.eye(4), 0, "c", "a", static=True)
    buf.set_transform(np.eye(4), 0, "x", "y", static=True)
    for t in (0, S):
        with pytest.raises(TransformError) as excinfo:
            buf.lookup("y", "a", t)
        assert reason_of(excinfo) == "invalid" and "loop" in str(excinfo.value)


# ------------------------------------------------------------------------ add_tf_message

def ns_transform(parent, child, sec, nanosec, xyz, quat):
    return SimpleNamespace(
        header=SimpleNamespace(stamp=SimpleNamespace(sec=sec, nanosec=nanosec),
                               frame_id=parent),
        child_frame_id=child,
        transform=SimpleNamespace(translation=SimpleNamespace(x=xyz[0], y=xyz[1], z=xyz[2]),
                                  rotation=SimpleNamespace(x=quat[0], y=quat[1], z=quat[2],
                                                           w=quat[3])))


def expected_matrix(xyz, quat) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(quat).as_matrix()
    T[:3, 3] = xyz
    return T


def test_add_tf_message_simple_namespace():
    q = Rotation.from_euler("xyz", [0.1, -0.2, 0.3]).as_quat()
    msg = SimpleNamespace(transforms=[
        ns_transform("odom", "base_link", 1_700_000_000, 123_456_789, (1.0, 2.0, 0.0), q),
        ns_transform("/map", "/odom", 1_700_000_000, 123_456_789, (0.0, 0.0, 0.0),
                     (0.0, 0.0, 0.0, 1.0)),
    ])
    buf = TransformBuffer()
    assert buf.add_tf_message(msg, static=False) == 2
    stamp = 1_700_000_000 * S + 123_456_789
    assert buf.latest_stamp("base_link") == stamp
    np.testing.assert_allclose(buf.lookup("odom", "base_link", stamp),
                               expected_matrix((1.0, 2.0, 0.0), q), atol=1e-15)
    assert buf.frames() == {"map", "odom", "base_link"}
    # A quaternion slightly off unit length is normalised; one far off is refused.
    near = ns_transform("base_link", "laser", 0, 0, (0.1, 0, 0.2), 1.0005 * q)
    assert buf.add_tf_message(SimpleNamespace(transforms=[near]), static=True) == 1
    np.testing.assert_allclose(buf.lookup("base_link", "laser", 5),
                               expected_matrix((0.1, 0, 0.2), q), atol=1e-12)


def test_add_tf_message_bad_entries_skipped_rest_stored():
    good = ns_transform("base_link", "laser", 0, 0, (0, 0, 0), (0, 0, 0, 1))
    far = ns_transform("base_link", "camera", 0, 0, (0, 0, 0), (0, 0, 0, 1.01))
    nan = ns_transform("base_link", "imu", 0, 0, (float("nan"), 0, 0), (0, 0, 0, 1))
    selfie = ns_transform("base_link", "base_link", 0, 0, (0, 0, 0), (0, 0, 0, 1))
    buf = TransformBuffer()
    with pytest.raises(TransformError) as excinfo:
        buf.add_tf_message(SimpleNamespace(transforms=[far, good, nan, selfie]), static=True)
    assert reason_of(excinfo) == "invalid"
    text = str(excinfo.value)
    assert "3 of 4" in text and "1 stored" in text and "norm 1.01" in text
    assert "transforms[2]" in text and "not finite" in text
    assert buf.frames() == {"base_link", "laser"}
    for msg in (object(), SimpleNamespace(transforms=[SimpleNamespace(header=None)]),
                SimpleNamespace(transforms=[ns_transform("a", "b", 1.5, 0, (0, 0, 0),
                                                         (0, 0, 0, 1))]),
                SimpleNamespace(transforms=[ns_transform("a", "b", -1, 0, (0, 0, 0),
                                                         (0, 0, 0, 1))])):
        with pytest.raises(TransformError) as excinfo:
            buf.add_tf_message(msg, static=False)
        assert reason_of(excinfo) == "invalid"


def test_add_tf_message_rosbags_messages_roundtrip_cdr():
    ts = get_typestore(Stores.ROS2_JAZZY)
    T = ts.types
    Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
    Vector3, Quaternion = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Quaternion"]
    Transform = T["geometry_msgs/msg/Transform"]
    TransformStamped, TFMessage = T["geometry_msgs/msg/TransformStamped"], \
        T["tf2_msgs/msg/TFMessage"]

    def stamped(parent, child, sec, nanosec, xyz, quat):
        return TransformStamped(
            header=Header(stamp=Time(sec=sec, nanosec=nanosec), frame_id=parent),
            child_frame_id=child,
            transform=Transform(translation=Vector3(x=xyz[0], y=xyz[1], z=xyz[2]),
                                rotation=Quaternion(x=quat[0], y=quat[1], z=quat[2],
                                                    w=quat[3])))

    rng = np.random.default_rng(2)
    q1, q2 = Rotation.random(2, random_state=rng).as_quat()
    tf = TFMessage(transforms=[stamped("odom", "base_link", 10, 0, (1, 0, 0), q1),
                               stamped("odom", "base_link", 10, 500_000_000, (2, 0, 0), q2)])
    tf_static = TFMessage(transforms=[stamped("base_link", "laser", 0, 0, (0.2, 0, 0.3),
                                              (0, 0, 0, 1))])
    buf = TransformBuffer()
    for msg, static in ((tf, False), (tf_static, True)):
        raw = ts.serialize_cdr(msg, "tf2_msgs/msg/TFMessage")
        assert buf.add_tf_message(ts.deserialize_cdr(raw, "tf2_msgs/msg/TFMessage"),
                                  static=static) == len(msg.transforms)
    assert buf.latest_stamp("base_link") == 10 * S + 500_000_000
    np.testing.assert_allclose(buf.lookup("odom", "base_link", 10 * S),
                               expected_matrix((1, 0, 0), q1), atol=1e-15)
    mid = buf.lookup("odom", "laser", 10 * S + 250_000_000)
    ref = ref_link({"static": False, "stamps": [10 * S, 10 * S + 500_000_000],
                    "mats": [expected_matrix((1, 0, 0), q1), expected_matrix((2, 0, 0), q2)]},
                   10 * S + 250_000_000)
    np.testing.assert_allclose(mid, ref @ expected_matrix((0.2, 0, 0.3), (0, 0, 0, 1)),
                               atol=1e-12)
