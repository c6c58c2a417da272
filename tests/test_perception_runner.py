"""The asynchronous detector runner: a bounded queue that drops the oldest waiting job, one
result per job whatever happens, detector failures captured, and nothing that can hang (every
wait here has a timeout of a few seconds)."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from travnav.errors import BackendError, InputError
from travnav.perception.runner import AsyncDetector
from travnav.perception.types import Detection

TIMEOUT = 5.0


def _img(marker: int) -> np.ndarray:
    img = np.zeros((8, 8, 3), np.uint8)
    img[0, 0, 0] = marker
    return img


class GatedDetector:
    """Blocks in detect() until released; says which image it is working on."""

    def __init__(self) -> None:
        self.started = threading.Event()
        self.release = threading.Event()
        self.seen: list[int] = []

    def detect(self, image, prompts):
        self.seen.append(int(image[0, 0, 0]))
        self.started.set()
        if not self.release.wait(TIMEOUT):
            raise TimeoutError("the test never released the detector")
        return [Detection(prompts[0], 4, 4, 2, 2, prompt_index=0)]


class FlakyDetector:
    """Raises on marker 1, returns garbage on marker 2, a detection otherwise."""

    def detect(self, image, prompts):
        marker = int(image[0, 0, 0])
        if marker == 1:
            raise RuntimeError("out of memory")
        if marker == 2:
            return "not a list"
        return [Detection(prompts[0], 4, 4, 2, 2, prompt_index=0)]


def test_a_full_queue_drops_its_oldest_waiting_job_and_counts_it():
    det = GatedDetector()
    with AsyncDetector(det, max_pending=1) as run:
        assert run.submit(100, _img(0), ["curtain"]) == 0
        assert det.started.wait(TIMEOUT)  # job 0 is running, the queue is empty
        t0 = time.monotonic()
        for k in (1, 2, 3):
            assert run.submit(100 + k, _img(k), ["curtain"]) == k
        assert time.monotonic() - t0 < 0.5  # submit never blocks on the detector
        st = run.stats
        assert (st.submitted, st.running, st.pending, st.dropped) == (4, 1, 1, 2)
        assert run.poll() and not run.idle  # the two dropped jobs already have results
        det.release.set()
        assert run.wait(TIMEOUT)
        st = run.stats
        assert (st.submitted, st.completed, st.dropped, st.failed, st.pending) == (4, 2, 2, 0, 0)
        assert st.mean_latency_s > 0 and st.mean_run_s > 0
    assert det.seen == [0, 3]  # the newest image is the one run next


def test_every_job_ends_in_exactly_one_result():
    det = GatedDetector()
    run = AsyncDetector(det, max_pending=2)
    try:
        run.submit(10, _img(0), ["a", "b"])
        assert det.started.wait(TIMEOUT)
        for k in (1, 2, 3):
            run.submit(10 + k, _img(k), ["a", "b"])
        dropped = run.poll()
        assert [(r.seq, r.stamp_ns, r.status) for r in dropped] == [(1, 11, "dropped")]
        assert not dropped[0].ok and dropped[0].detections == [] and dropped[0].run_s == 0.0
        det.release.set()
        assert run.wait(TIMEOUT)
        done = run.poll()
        assert [(r.seq, r.stamp_ns, r.status) for r in done] == [(0, 10, "done"),
                                                                 (2, 12, "done"),
                                                                 (3, 13, "done")]
        assert all(r.ok and r.prompts == ("a", "b") and r.detections[0].label == "a"
                   for r in done)
        assert run.poll() == []
    finally:
        assert run.close(TIMEOUT)


def test_detector_errors_are_captured_and_the_worker_carries_on():
    with AsyncDetector(FlakyDetector(), max_pending=4) as run:
        for k in (0, 1, 2, 3):
            run.submit(k, _img(k), ["curtain"])
        assert run.wait(TIMEOUT)
        res = {r.seq: r for r in run.poll()}
        assert [res[k].status for k in range(4)] == ["done", "failed", "failed", "done"]
        assert isinstance(res[1].error, RuntimeError) and "out of memory" in str(res[1].error)
        assert isinstance(res[2].error, InputError) and "returned str" in str(res[2].error)
        assert res[1].detections == [] and res[3].detections
        st = run.stats
        assert (st.completed, st.failed, st.dropped) == (2, 2, 0)
        assert st.last_error is res[2].error


def test_a_result_older_than_timeout_s_is_not_trusted():
    class Slow:
        def detect(self, image, prompts):
            time.sleep(0.15)
            return [Detection(prompts[0], 4, 4, 2, 2)]

    with AsyncDetector(Slow(), timeout_s=0.05) as run:
        run.submit(1, _img(0), ["curtain"])
        assert run.wait(TIMEOUT)
        (res,) = run.poll()
        assert res.status == "timed_out" and res.detections == []
        assert isinstance(res.error, TimeoutError) and res.latency_s > 0.05
        assert run.stats.timed_out == 1 and run.stats.completed == 0


def test_poll_never_blocks_and_close_joins_the_worker():
    det = GatedDetector()
    run = AsyncDetector(det, max_pending=1)
    run.submit(1, _img(0), ["curtain"])
    assert det.started.wait(TIMEOUT)
    run.submit(2, _img(1), ["curtain"])
    t0 = time.monotonic()
    assert run.poll() == []
    assert not run.wait(0.05)  # busy: wait gives up on its timeout
    assert time.monotonic() - t0 < 1.0
    threading.Timer(0.1, det.release.set).start()
    assert run.close(TIMEOUT)  # the waiting job is dropped, the running one ends
    assert not run._thread.is_alive() and run.closed
    assert sorted((r.seq, r.status) for r in run.poll()) == [(0, "done"), (1, "dropped")]
    with pytest.raises(BackendError, match="closed"):
        run.submit(3, _img(0), ["curtain"])
    assert run.close(TIMEOUT)  # idempotent


def test_close_gives_up_on_a_hung_detector_within_its_timeout():
    det = GatedDetector()
    run = AsyncDetector(det)
    run.submit(1, _img(0), ["curtain"])
    assert det.started.wait(TIMEOUT)
    t0 = time.monotonic()
    assert run.close(0.1) is False
    assert time.monotonic() - t0 < 1.0
    assert run._thread.daemon  # cannot keep the interpreter alive
    det.release.set()
    run._thread.join(TIMEOUT)
    assert not run._thread.is_alive()


def test_cancel_pending_drops_every_waiting_job():
    det = GatedDetector()
    with AsyncDetector(det, max_pending=3) as run:
        run.submit(1, _img(0), ["curtain"])
        assert det.started.wait(TIMEOUT)
        run.submit(2, _img(1), ["curtain"])
        run.submit(3, _img(2), ["curtain"])
        assert run.cancel_pending() == 2
        det.release.set()
        assert run.wait(TIMEOUT)
        assert sorted((r.seq, r.status) for r in run.poll()) == [(0, "done"), (1, "dropped"),
                                                                 (2, "dropped")]


def test_bad_arguments_are_refused():
    with pytest.raises(InputError, match="detect"):
        AsyncDetector(object())  # type: ignore[arg-type]
    for bad in (0, -1, 1.5, True):
        with pytest.raises(InputError, match="max_pending"):
            AsyncDetector(FlakyDetector(), max_pending=bad)  # type: ignore[arg-type]
    with pytest.raises(InputError, match="timeout_s"):
        AsyncDetector(FlakyDetector(), timeout_s=0.0)
    with AsyncDetector(FlakyDetector()) as run:
        with pytest.raises(InputError, match="uint8"):
            run.submit(1, np.zeros((8, 8, 3), np.float32), ["curtain"])
        with pytest.raises(InputError, match="stamp_ns"):
            run.submit(1.5, _img(0), ["curtain"])  # type: ignore[arg-type]
        with pytest.raises(InputError, match="prompts"):
            run.submit(1, _img(0), "curtain")
        assert run.stats.submitted == 0
