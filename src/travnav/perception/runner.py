"""An asynchronous detector runner: a slow detector on a worker thread behind a bounded queue.

Grounding DINO takes seconds per frame on a CPU while the LiDAR scans at 10-50 Hz, so the
navigator cannot wait for it. :class:`AsyncDetector` runs ``detector.detect(image, prompts)``
on one worker thread (torch and numpy release the GIL while they compute) for jobs submitted
as ``(stamp_ns, image, prompts)``. At most ``max_pending`` jobs wait behind the one running;
when a new job arrives and the queue is full the *oldest* waiting job is dropped, because a
newer image is the better use of the next detector run (its judgement is fresher).

Every submitted job ends in exactly one :class:`DetectionResult`, returned by :meth:`poll`
(which never blocks): ``done``, ``failed`` (the detector raised or returned something other
than a list of Detection; the worker carries on), ``timed_out`` (it finished after
``timeout_s``, too old to trust) or ``dropped`` (stale, never run). A consumer that keeps
per-job state (the navigator keeps each frame's points) can therefore release it on the result,
whatever the outcome. Every wait is bounded; the worker is a daemon thread, so a detector that
hangs can delay :meth:`close` by at most its ``timeout`` and never the interpreter's exit.

The image is passed to the detector as is (no copy: some detectors key on the array's
identity); like every array of a :class:`~travnav.frames.Frame` it must not be changed after it
was submitted.
"""

from __future__ import annotations

import logging
import math
import threading
import time
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field
from types import TracebackType
from typing import Literal

import numpy as np

from travnav.errors import BackendError, InputError
from travnav.perception.types import Detection, Detector, check_rgb

log = logging.getLogger(__name__)

#: How a job ended.
JobStatus = Literal["done", "failed", "timed_out", "dropped"]


@dataclass(frozen=True)
class DetectionResult:
    """The outcome of one submitted job.

    ``seq`` is the job's submission number (0, 1, ...: what :meth:`AsyncDetector.submit`
    returned), ``stamp_ns`` the stamp it was submitted with, ``prompts`` the prompts the
    detector was given (prompt indices of the detections refer to them). ``latency_s`` is the
    age of the result when it was made (submission to end: queue wait plus run), ``run_s`` the
    detector's own time (0 for a dropped job). ``error`` is the exception of a failed or
    timed-out job.
    """

    seq: int
    stamp_ns: int
    status: JobStatus
    detections: list[Detection] = field(default_factory=list)
    prompts: tuple[str, ...] = ()
    latency_s: float = 0.0
    run_s: float = 0.0
    error: BaseException | None = None

    @property
    def ok(self) -> bool:
        """True when the detector ran and its detections may be applied."""
        return self.status == "done"


@dataclass(frozen=True)
class RunnerStats:
    """Counters of an :class:`AsyncDetector` (``submitted`` = every other count + ``pending``
    + ``running``); mean latency and run time are over the ``completed`` jobs."""

    submitted: int
    completed: int
    failed: int
    timed_out: int
    dropped: int
    pending: int
    running: int
    mean_latency_s: float
    mean_run_s: float
    last_error: BaseException | None


@dataclass
class _Job:
    seq: int
    stamp_ns: int
    image: np.ndarray
    prompts: tuple[str, ...]
    submitted_at: float


def _check_detections(dets: object, detector: object) -> list[Detection]:
    if isinstance(dets, (str, bytes)) or not isinstance(dets, Sequence) or not all(
            isinstance(d, Detection) for d in dets):
        raise InputError(f"detector {type(detector).__name__} returned {type(dets).__name__}, "
                         f"expected a list of Detection")
    return list(dets)


class AsyncDetector:
    """Runs ``detector`` on a worker thread; see the module docstring.

    ``max_pending`` (>= 1): jobs that may wait behind the running one before the oldest is
    dropped. ``timeout_s`` (None: no limit): a job whose result is older than this when it ends
    (queue wait plus run) comes back ``timed_out`` without detections; a thread cannot be
    killed, so this bounds what is *applied*, not how long the detector runs.
    Use it as a context manager, or call :meth:`close`.
    """

    def __init__(self, detector: Detector, *, max_pending: int = 1,
                 timeout_s: float | None = None, name: str = "travnav-detector") -> None:
        if not isinstance(detector, Detector):
            raise InputError(f"AsyncDetector: detector must have a detect(image, prompts) "
                             f"method, got {type(detector).__name__}")
        if isinstance(max_pending, bool) or not isinstance(max_pending, int) or max_pending < 1:
            raise InputError(f"AsyncDetector: max_pending must be an integer >= 1, got "
                             f"{max_pending!r}")
        if timeout_s is not None and not (math.isfinite(timeout_s) and timeout_s > 0):
            raise InputError(f"AsyncDetector: timeout_s must be a number > 0 or None, got "
                             f"{timeout_s!r}")
        self.detector = detector
        self.max_pending = max_pending
        self.timeout_s = timeout_s
        self._cond = threading.Condition()
        self._queue: deque[_Job] = deque()
        self._results: deque[DetectionResult] = deque()
        self._running: _Job | None = None
        self._closing = False
        self._seq = 0
        self._completed = self._failed = self._timed_out = self._dropped = 0
        self._latency_sum = self._run_sum = 0.0
        self._last_error: BaseException | None = None
        self._thread = threading.Thread(target=self._work, name=name, daemon=True)
        self._thread.start()

    # -- the caller's side ------------------------------------------------------------------
    def submit(self, stamp_ns: int, image: np.ndarray, prompts: Sequence[str]) -> int:
        """Queue a detection of ``image`` (taken at ``stamp_ns``) for ``prompts``; returns the
        job's ``seq``. Never blocks: a full queue drops its oldest waiting job (its result
        comes back ``dropped``). Raises BackendError once the runner is closed."""
        if isinstance(stamp_ns, bool) or not isinstance(stamp_ns, (int, np.integer)):
            raise InputError(f"AsyncDetector.submit: stamp_ns must be an integer, got "
                             f"{stamp_ns!r}")
        check_rgb(image, f"AsyncDetector.submit at stamp {stamp_ns}")
        if isinstance(prompts, str) or not all(isinstance(p, str) for p in prompts):
            raise InputError(f"AsyncDetector.submit: prompts must be a list of strings, got "
                             f"{prompts!r}")
        now = time.monotonic()
        with self._cond:
            if self._closing:
                raise BackendError("AsyncDetector.submit: the runner is closed")
            seq = self._seq
            self._seq += 1
            while len(self._queue) >= self.max_pending:
                self._drop(self._queue.popleft(), now)
            self._queue.append(_Job(seq, int(stamp_ns), image, tuple(prompts), now))
            self._cond.notify_all()
        return seq

    def poll(self) -> list[DetectionResult]:
        """The results that ended since the last poll, in the order they ended; never blocks."""
        with self._cond:
            out = list(self._results)
            self._results.clear()
        return out

    def wait(self, timeout: float) -> bool:
        """Block until every submitted job has a result (none waiting or running) or
        ``timeout`` seconds passed; True when idle. The results are left for :meth:`poll`."""
        end = time.monotonic() + max(0.0, timeout)
        with self._cond:
            while self._queue or self._running is not None:
                left = end - time.monotonic()
                if left <= 0:
                    return False
                self._cond.wait(left)
            return True

    def cancel_pending(self) -> int:
        """Drop every job still waiting (a new instruction made their prompts void); returns
        how many. The running job ends normally."""
        now = time.monotonic()
        with self._cond:
            n = len(self._queue)
            while self._queue:
                self._drop(self._queue.popleft(), now)
            self._cond.notify_all()
        return n

    @property
    def idle(self) -> bool:
        """No job waiting or running."""
        with self._cond:
            return not self._queue and self._running is None

    @property
    def closed(self) -> bool:
        with self._cond:
            return self._closing

    @property
    def stats(self) -> RunnerStats:
        with self._cond:
            n = self._completed
            return RunnerStats(
                submitted=self._seq, completed=n, failed=self._failed,
                timed_out=self._timed_out, dropped=self._dropped, pending=len(self._queue),
                running=int(self._running is not None),
                mean_latency_s=self._latency_sum / n if n else 0.0,
                mean_run_s=self._run_sum / n if n else 0.0, last_error=self._last_error)

    def close(self, timeout: float = 5.0) -> bool:
        """Drop the waiting jobs, let the running one end, and join the worker for at most
        ``timeout`` seconds (0: do not wait); True when it has stopped. Idempotent; results
        stay pollable."""
        self.cancel_pending()
        with self._cond:
            self._closing = True
            self._cond.notify_all()
        if timeout > 0:
            self._thread.join(timeout)
        alive = self._thread.is_alive()
        if alive and timeout > 0:
            log.warning("AsyncDetector.close: the detector did not return within %.1f s; "
                        "its daemon thread is left behind", timeout)
        return not alive

    def __enter__(self) -> AsyncDetector:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    # -- the worker's side ------------------------------------------------------------------
    def _drop(self, job: _Job, now: float) -> None:
        """Called with the lock held."""
        self._dropped += 1
        self._results.append(DetectionResult(job.seq, job.stamp_ns, "dropped",
                                              prompts=job.prompts,
                                              latency_s=now - job.submitted_at))

    def _work(self) -> None:
        while True:
            with self._cond:
                while not self._queue and not self._closing:
                    self._cond.wait(0.5)  # bounded: re-checks the flags even if a notify is lost
                if not self._queue:  # closing, and nothing left to run
                    return
                job = self._queue.popleft()
                self._running = job
            try:
                outcome = self._run(job)
            except BaseException as exc:  # SystemExit and the like: record it, then stop
                self._finish(job, [], exc, 0.0)
                raise
            self._finish(job, *outcome)

    def _run(self, job: _Job) -> tuple[list[Detection], BaseException | None, float]:
        t0 = time.monotonic()
        try:
            dets = _check_detections(self.detector.detect(job.image, list(job.prompts)),
                                     self.detector)
            return dets, None, time.monotonic() - t0
        except Exception as exc:  # the worker must outlive any detector failure
            log.warning("detector failed on the image of stamp %d: %s", job.stamp_ns, exc)
            return [], exc, time.monotonic() - t0

    def _finish(self, job: _Job, dets: list[Detection], error: BaseException | None,
                run_s: float) -> None:
        now = time.monotonic()
        latency = now - job.submitted_at
        status: JobStatus = "done"
        if error is not None:
            status = "failed"
        elif self.timeout_s is not None and latency > self.timeout_s:
            status, dets = "timed_out", []
            error = TimeoutError(f"the detection of stamp {job.stamp_ns} took {latency:.3f} s, "
                                 f"over timeout_s={self.timeout_s}")
        with self._cond:
            self._running = None
            if status == "done":
                self._completed += 1
                self._latency_sum += latency
                self._run_sum += run_s
            elif status == "failed":
                self._failed += 1
            else:
                self._timed_out += 1
            if error is not None:
                self._last_error = error
            self._results.append(DetectionResult(job.seq, job.stamp_ns, status, dets,
                                                  job.prompts, latency, run_s, error))
            self._cond.notify_all()


__all__ = ["AsyncDetector", "DetectionResult", "JobStatus", "RunnerStats"]
