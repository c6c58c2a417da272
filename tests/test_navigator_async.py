"""The navigator with a deliberately slow detector (0.3 s) fed frames every 20 ms: every scan
updates the costmap at once, each frame's detections are applied to that frame's own points
when they come back (in stamp order), stale frames are dropped and counted, a curtain a judged
frame cleared is not re-marked by the unjudged scans after it, and an obstacle outside the
cleared cells is marked at once. Every wait has a timeout of a few seconds."""

from __future__ import annotations

import gc
import threading
import time

import numpy as np
import pytest

from travnav.costmap import Costmap2D, CostmapConfig, LayeredCostmap
from travnav.costmap.cost_values import (
    FREE_SPACE,
    LETHAL_OBSTACLE,
)
from travnav.costmap.cost_values import INSCRIBED_INFLATED_OBSTACLE as INSCRIBED
from travnav.errors import InputError
from travnav.frames import Frame
from travnav.geometry import T_OPTICAL_FROM_BODY, PinholeCamera
from travnav.instruction.types import Landmark, ParseResult
from travnav.navigator import FrameResult, Navigator
from travnav.perception.runner import AsyncDetector
from travnav.perception.types import Detection
from travnav.segmentation import SegmentationOptions

CAM = PinholeCamera(fx=100.0, fy=100.0, cx=49.5, cy=49.5, width=100, height=100)
PARSE = ParseResult("go through the curtain and watch out for the chair",
                    (Landmark("curtain", True), Landmark("chair", False)))
TIMEOUT = 5.0
DT = 0.02  # frames every 20 ms
SLOW = 0.3  # the detector's time per image
CURTAIN_X = 2.01
CHAIR = np.array([[1.0, 1.2, 0.0]])  # outside the camera's view: an obstacle in any judgement


class SlowDetector:
    """Sleeps, then sees the whole curtain in images whose marker (pixel 0, 0) is even,
    a curtain only at the image's right edge for markers >= 100, and nothing in the others;
    records the markers it ran on."""

    def __init__(self, delay: float = SLOW) -> None:
        self.delay = delay
        self.seen: list[int] = []

    def detect(self, image, prompts):
        marker = int(image[0, 0, 0])
        self.seen.append(marker)
        time.sleep(self.delay)
        if marker >= 100:
            return [Detection("curtain", 92, 50, 16, 100, prompt_index=0)]
        if marker % 2:
            return []
        return [Detection("curtain", 50, 50, 100, 100, prompt_index=0)]


def _image(marker: int) -> np.ndarray:
    img = np.zeros((100, 100, 3), np.uint8)
    img[0, 0, 0] = marker
    return img


def _frame(k: int, pts: np.ndarray, marker: int | None = None) -> Frame:
    pts = np.asarray(pts, dtype=np.float64)
    return Frame(k * round(DT * 1e9), _image(k if marker is None else marker), CAM, pts,
                 np.ones(len(pts), bool), np.eye(4), T_OPTICAL_FROM_BODY)


def _curtain(n: int = 65) -> np.ndarray:
    y = np.linspace(-0.8, 0.8, n)  # 2.5 cm apart: a beam in every cell of the curtain
    return np.stack([np.full(n, CURTAIN_X), y, np.zeros(n)], axis=1)


def _costmap(curtain_in_map: bool) -> LayeredCostmap:
    cm = Costmap2D.filled(100, 100, 0.05, -2.5, -2.5, value=int(FREE_SPACE))
    if curtain_in_map:  # the SLAM map saw the curtain as a wall
        mx, _ = cm.world_to_map(CURTAIN_X, 0.0)
        cm.data[:, mx] = LETHAL_OBSTACLE
    return LayeredCostmap(cm, CostmapConfig(robot_radius=0.1, min_obstacle_height=-1.0).paper())


def _cell(lc: LayeredCostmap, x: float, y: float) -> tuple[int, int]:
    mx, my = lc.costmap.world_to_map(x, y)
    return my, mx  # (row, column) to index the grids


def _late(results: list[FrameResult]) -> list[FrameResult]:
    return [late for fr in results for late in fr.late]


@pytest.fixture(scope="module", autouse=True)
def _warm_up():
    """Load the numba kernels once so the timing checks measure the navigator, not the JIT."""
    lc = _costmap(True)
    nav = Navigator(lc, SlowDetector(0.0), parse=PARSE)
    nav.process(_frame(0, np.vstack([_curtain(), CHAIR])))
    lc.update(np.zeros(3), _curtain(), np.zeros(65, bool), observed_by=("obstacle_layer",))


def test_slow_detections_land_on_their_own_frames_and_scans_update_at_full_rate():
    # Frame k scans one cell of a curtain the SLAM map does not know, so what a frame marks
    # and what its own detections clear are told apart by cell; from frame 10 on a chair
    # is in every scan too.
    n = 30
    ys = -0.725 + 0.05 * np.arange(n)
    lc = _costmap(False)
    det = SlowDetector()
    obstacle = lc.obstacle_layer
    assert obstacle is not None
    results: list[FrameResult] = []
    # one point per scan: no surface for the depth gate to find, so it is off here
    seg = SegmentationOptions(depth_gate_m=None)
    with Navigator(lc, det, parse=PARSE, async_detection=True, segmentation=seg) as nav:
        for k in range(n):
            pts = np.array([[CURTAIN_X, ys[k], 0.0]])
            if k >= 10:
                pts = np.vstack([pts, CHAIR])
            cell = _cell(lc, CURTAIN_X, ys[k])
            assert lc.costmap.data[cell] != LETHAL_OBSTACLE
            t0 = time.perf_counter()
            fr = nav.process(_frame(k, pts))
            took = time.perf_counter() - t0
            assert took < SLOW / 2, f"frame {k} waited for the detector ({took:.3f} s)"
            assert fr.mode == "pending" and fr.detections_stamp_ns is None
            assert not fr.traversable.any() and fr.untraversable.all()
            # this frame's scan is in the costmap now, not after its detection
            assert obstacle.grid[cell] == LETHAL_OBSTACLE
            assert lc.costmap.data[cell] == LETHAL_OBSTACLE
            if k >= 10:
                assert lc.costmap.data[_cell(lc, 1.0, 1.2)] == LETHAL_OBSTACLE
            results.append(fr)
            time.sleep(DT)
        late = _late(results) + nav.drain(TIMEOUT)
        stats = nav.async_stats
    assert stats is not None
    st = stats.runner
    judged = {round(fr.stamp_ns / (DT * 1e9)): fr for fr in late}
    # slow detector: only some frames get judged; the stale ones in between were dropped
    assert 2 <= len(judged) <= n // 2
    assert (st.submitted, st.completed, st.failed) == (n, len(judged), 0)
    assert st.dropped == n - len(judged) > 0 and st.pending == st.running == 0
    assert st.mean_latency_s >= SLOW * 0.9
    assert stats.applied == len(judged) and stats.discarded == 0 and stats.buffered == 0
    assert det.seen == sorted(judged)  # the detector ran exactly on the judged frames' images
    assert [fr.stamp_ns for fr in late] == sorted(fr.stamp_ns for fr in late)  # stamp order
    for k, fr in judged.items():
        assert fr.mode == "late" and fr.detections_stamp_ns == fr.stamp_ns
        np.testing.assert_array_equal(fr.points_world[0], [CURTAIN_X, ys[k], 0.0])
        assert bool(fr.traversable[0]) is (k % 2 == 0)  # image k's detections on scan k
        assert fr.timings_ms["latency"] >= SLOW * 0.9
    for k in range(n):
        cell = _cell(lc, CURTAIN_X, ys[k])
        cleared = k in judged and k % 2 == 0
        assert bool(lc.cleared[cell]) is cleared, k
        # (a cleared cell next to lethal ones is inflated, but never lethal)
        assert (lc.costmap.data[cell] == LETHAL_OBSTACLE) is not cleared, k
    assert lc.costmap.data[_cell(lc, 1.0, 1.2)] == LETHAL_OBSTACLE


def test_a_cleared_curtain_is_not_remarked_by_pending_scans_but_a_new_obstacle_is():
    lc = _costmap(True)
    det = SlowDetector()
    obstacle = lc.obstacle_layer
    assert obstacle is not None
    inner = [_cell(lc, x, y) for x, y, _ in _curtain()[20:45]]  # well inside the box
    chair = _cell(lc, 1.0, 1.2)
    with Navigator(lc, det, parse=PARSE, async_detection=True) as nav:
        fr = nav.process(_frame(0, _curtain()))  # marker 0: the curtain is traversable
        assert fr.mode == "pending"
        assert all(lc.costmap.data[c] == LETHAL_OBSTACLE for c in inner)  # not judged yet
        assert not nav.plan((0.0, 0.0), (2.3, 0.0)).found
        (late,) = nav.drain(TIMEOUT)
        assert late.stamp_ns == 0 and late.traversable[16:49].all()
        assert all(lc.cleared[c] and lc.costmap.data[c] < INSCRIBED for c in inner)
        assert nav.plan((0.0, 0.0), (2.3, 0.0)).found
        # Unjudged scans of the same curtain keep coming (the detector is busy on frame 1 and
        # later ones are dropped); from frame 5 on a chair stands where nothing was cleared.
        for k in range(1, 16):
            pts = _curtain() if k < 5 else np.vstack([_curtain(), CHAIR])
            fr = nav.process(_frame(k, pts, marker=2 * k))
            if fr.mode == "pending":
                assert all(obstacle.grid[c] == LETHAL_OBSTACLE for c in inner)  # evidence in
            assert all(lc.cleared[c] and lc.costmap.data[c] < INSCRIBED for c in inner), k
            assert nav.plan((0.0, 0.0), (2.3, 0.0)).found, f"the path flickered at frame {k}"
            if k >= 5:
                assert lc.costmap.data[chair] == LETHAL_OBSTACLE, k  # marked at once
            else:
                assert lc.costmap.data[chair] != LETHAL_OBSTACLE
            time.sleep(DT)
        nav.drain(TIMEOUT)
        # A judgement that sees no curtain (an odd marker: a missed detection) judges
        # nothing: the clearing stays.
        nav.process(_frame(16, _curtain(), marker=1))
        nav.drain(TIMEOUT)
        assert all(lc.cleared[c] for c in inner)
        # One that sees the curtain elsewhere condemns these points and takes it back.
        nav.process(_frame(17, _curtain(), marker=101))
        assert all(lc.cleared[c] for c in inner)  # pending: still cleared
        nav.drain(TIMEOUT)
        assert not any(lc.cleared[c] for c in inner)
        assert all(lc.costmap.data[c] == LETHAL_OBSTACLE for c in inner)
        assert not nav.plan((0.0, 0.0), (2.3, 0.0)).found
        st = nav.async_stats
        assert st is not None and st.runner.dropped > 0 and st.runner.failed == 0


def test_a_synchronous_detector_keeps_todays_behaviour():
    lc = _costmap(True)
    nav = Navigator(lc, SlowDetector(0.0), parse=PARSE)
    assert not nav.async_detection and nav.async_stats is None and nav.drain(0.1) == []
    fr = nav.process(_frame(3, _curtain(), marker=0))
    assert fr.mode == "sync" and fr.detections_stamp_ns == fr.stamp_ns and fr.late == ()
    assert fr.traversable[16:49].all()
    nav.close()  # nothing to close


def test_a_new_instruction_voids_the_detections_in_flight():
    lc = _costmap(True)
    started, gate = threading.Event(), threading.Event()

    class Gated(SlowDetector):
        def detect(self, image, prompts):
            started.set()
            gate.wait(TIMEOUT)
            return super().detect(image, prompts)

    with Navigator(lc, Gated(0.0), parse=PARSE, async_detection=True) as nav:
        nav.process(_frame(0, _curtain()))
        assert started.wait(TIMEOUT)  # frame 0 is being detected, frame 1 will wait
        nav.process(_frame(1, _curtain(), marker=2))
        nav.set_parse(ParseResult("go through the curtain", (Landmark("curtain", True),)))
        gate.set()
        assert nav.drain(TIMEOUT) == []
        assert not lc.cleared.any()  # judged under the old prompts: never applied
        st = nav.async_stats
        assert st is not None and st.discarded == 1 and st.runner.dropped == 1
        assert st.buffered == 0


def test_detector_failures_leave_frames_unjudged_and_the_navigator_running():
    class Broken:
        def detect(self, image, prompts):
            raise RuntimeError("CUDA out of memory")

    lc = _costmap(True)
    with Navigator(lc, Broken(), parse=PARSE, async_detection=True) as nav:
        for k in range(3):
            assert nav.process(_frame(k, _curtain())).mode == "pending"
            assert nav.drain(TIMEOUT) == []
        st = nav.async_stats
        assert st is not None and st.runner.failed == 3 and st.applied == 0
        assert isinstance(st.runner.last_error, RuntimeError)
    assert not lc.cleared.any()
    assert lc.costmap.data[_cell(lc, CURTAIN_X, 0.0)] == LETHAL_OBSTACLE


def test_a_given_async_detector_is_used_and_left_to_its_owner():
    lc = _costmap(True)
    gate = threading.Event()

    class Gated(SlowDetector):
        def detect(self, image, prompts):
            gate.wait(TIMEOUT)
            return super().detect(image, prompts)

    with AsyncDetector(Gated(0.0), max_pending=2) as runner:
        nav = Navigator(lc, runner, parse=PARSE)
        assert nav.async_detection and nav.detector is runner.detector
        assert nav.process(_frame(0, _curtain())).mode == "pending"
        # a frame with recorded detections has nothing to wait for: judged at once
        rec = Frame(20, _image(1), CAM, _curtain(), np.ones(65, bool), np.eye(4),
                    T_OPTICAL_FROM_BODY, detections=(Detection("curtain", 50, 50, 100, 100),))
        fr = nav.process(rec)
        assert fr.mode == "sync" and fr.detections_stamp_ns == 20
        gate.set()
        # frame 0's judgement is older than the one applied at stamp 20: it must not win
        assert nav.drain(TIMEOUT) == []
        st = nav.async_stats
        assert st is not None and st.discarded == 1 and st.runner.completed == 1
        nav.close()
        assert not runner.closed
    with pytest.raises(InputError, match="needs a detector"):
        Navigator(lc, None, async_detection=True)


def test_a_forgotten_navigator_stops_its_worker():
    def workers() -> int:
        return sum(th.name == "travnav-detector" and th.is_alive()
                   for th in threading.enumerate())

    before = workers()
    nav = Navigator(_costmap(True), SlowDetector(0.0), parse=PARSE, async_detection=True)
    assert workers() == before + 1
    del nav
    gc.collect()
    end = time.monotonic() + TIMEOUT
    while workers() > before and time.monotonic() < end:
        time.sleep(0.05)
    assert workers() == before


def test_a_detector_that_starts_failing_makes_the_navigator_forget_what_it_cleared():
    """Cleared under a working detector, then every detection fails: nothing judges the cells
    any more, so what was cleared is forgotten and the pending scans' marks show again."""

    crash = threading.Event()

    class Flaky(SlowDetector):
        def detect(self, image, prompts):
            if int(image[0, 0, 0]) >= 2:
                crash.wait(TIMEOUT)  # the test decides when the failure comes back
                raise RuntimeError("the detector crashed")
            return super().detect(image, prompts)

    lc = _costmap(True)
    cell = _cell(lc, CURTAIN_X, 0.0)
    with Navigator(lc, Flaky(0.0), parse=PARSE, async_detection=True) as nav:
        nav.process(_frame(0, _curtain()))
        nav.drain(TIMEOUT)  # (its judgement may already have come back inside process())
        assert lc.cleared[cell]  # frame 0 judged: the curtain cleared
        nav.process(_frame(2, _curtain()))  # pending: the cleared cell is protected ...
        assert lc.costmap.data[cell] != LETHAL_OBSTACLE
        crash.set()
        nav.drain(TIMEOUT)  # ... until its judgement fails
        assert not lc.cleared.any()
        assert lc.costmap.data[cell] == LETHAL_OBSTACLE
        st = nav.async_stats
        assert st is not None and st.forgotten == 1 and st.runner.failed == 1
