"""A suite's results do not depend on the executor or the number of workers (a process pool
and, when ray is installed, a local Ray instance bound to 127.0.0.1 only)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from travnav.eval.runner import EvalOptions, process_pool, run_suite, worker_threads

OPTIONS = EvalOptions(episodes=3, seed=9, noise=("none", "jitter=2,miss=0.2"), size="small",
                      max_steps=12)
TIMING = {"wall_time_s", "ms_per_step"}


def _outcome(records: list[dict]) -> list[dict]:
    """The records less their timings."""
    out = []
    for r in records:
        r = dict(r)
        r["runs"] = {m: {k: v for k, v in x.items() if k not in TIMING}
                     for m, x in r["runs"].items()}
        out.append(r)
    return out


@pytest.fixture(scope="module")
def serial(tmp_path_factory) -> list[dict]:
    res = run_suite(OPTIONS, tmp_path_factory.mktemp("serial"), executor="serial")
    assert res.executor == "serial" and len(res.records) == 6
    assert all("error" not in r for r in res.records), res.records
    return _outcome(res.records)


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((folder / "scenarios").iterdir())}


def test_pool_workers_start_with_one_numba_thread_and_leave_ours_alone():
    """Workers get NUMBA_NUM_THREADS=1 at start (set after numba's import, it would make
    numba refuse to compile: "Cannot set NUMBA_NUM_THREADS to a different value once the
    threads have been launched"); this process's environment is restored."""
    import numba

    before = os.environ.get("NUMBA_NUM_THREADS")
    ours = numba.config.NUMBA_NUM_THREADS
    with process_pool(2) as pool:
        probes = [pool.submit(worker_threads).result() for _ in range(4)]
    assert probes == [(1, 1)] * 4
    assert os.environ.get("NUMBA_NUM_THREADS") == before
    assert ours == numba.config.NUMBA_NUM_THREADS


def test_a_process_pool_gives_the_same_results(serial, tmp_path):
    res = run_suite(OPTIONS, tmp_path / "pool", workers=2, executor="pool")
    assert res.executor == "pool"
    assert _outcome(res.records) == serial


def _listening(pids: set[int]) -> list[str]:
    """Local addresses of the TCP sockets ``pids`` listen on (from /proc, no psutil)."""
    inodes: dict[str, int] = {}
    for pid in pids:
        try:
            for fd in os.listdir(f"/proc/{pid}/fd"):
                link = os.readlink(f"/proc/{pid}/fd/{fd}")
                if link.startswith("socket:["):
                    inodes[link[8:-1]] = pid
        except OSError:
            continue
    out = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            f = line.split()
            if f[3] == "0A" and f[9] in inodes:  # LISTEN
                out.append(f[1].split(":")[0])
    return out


def _descendants(root: int) -> set[int]:
    parent = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                stat = Path(f"/proc/{d}/stat").read_text()
                parent[int(d)] = int(stat.rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
    out, frontier = set(), {root}
    while frontier:
        frontier = {p for p, pp in parent.items() if pp in frontier} - out
        out |= frontier
    return out


LOOPBACK = {"0100007F", "0000000000000000FFFF00000100007F", "00000000000000000000000001000000"}


def test_ray_on_loopback_gives_the_same_results(serial, tmp_path):
    pytest.importorskip("ray")
    import ray

    from travnav.eval.runner import init_local_ray

    init_local_ray(2)
    try:
        assert ray.util.get_node_ip_address() == "127.0.0.1"
        assert all(n["NodeManagerAddress"] == "127.0.0.1" for n in ray.nodes())
        res = run_suite(OPTIONS, tmp_path / "ray", workers=2, executor="ray")
        addrs = _listening(_descendants(os.getpid()) | {os.getpid()})
    finally:
        ray.shutdown()
    assert res.executor == "ray"
    assert _outcome(res.records) == serial
    assert addrs, "the Ray services listen somewhere"
    assert set(addrs) <= LOOPBACK, f"a Ray service listens beyond 127.0.0.1: {addrs}"
