"""CLI hardening (issue 14): sizes checked against the map, --out checked before any work and
replaced whole, concurrent runs refused, --check's exit code."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from travnav.cli import app
from travnav.cli._outdir import MARKER, OutputFolder, check_out
from travnav.cli.demo import EXIT_CHECK_FAILED, expectation_failures
from travnav.errors import InputError
from travnav.sim.scenario import scenario_path

STEPS = "40"


def _room(tmp_path: Path) -> Path:
    """An 8 x 6 m room at 5 cm: walls around, free inside."""
    img = np.full((120, 160), 254, np.uint8)
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = 0
    Image.fromarray(img).save(tmp_path / "room.pgm")
    (tmp_path / "room.yaml").write_text(
        "image: room.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return tmp_path / "room.yaml"


def _plan(*args: str):
    return CliRunner().invoke(app, ["plan", *args])


# --- sizes against the map ------------------------------------------------------------------

@pytest.mark.parametrize("args, needle", [
    (["--robot-radius", "1e9"], "larger than the map's diagonal"),
    (["--start", "1e308,1e308"], "--start must be within"),
    (["--goal", "-1e300,2"], "--goal must be within"),
])
def test_plan_sizes_are_bad_input(tmp_path, args, needle) -> None:
    m = _room(tmp_path)
    opts = {"--start": "1,1", "--goal": "7,5"}
    for k, v in zip(args[::2], args[1::2], strict=True):
        opts[k] = v
    r = _plan("--map", str(m), *[x for kv in opts.items() for x in kv])
    assert r.exit_code == 1, r.output
    assert needle in r.output and "Traceback" not in r.output


def test_huge_inflation_radius_is_clipped_to_the_diagonal(tmp_path) -> None:
    """--inflation-radius 1e9 / 1000 inflate exactly as the diagonal (10 m) does, quickly."""
    m = _room(tmp_path)
    base = ["--map", str(m), "--start", "1,1", "--goal", "7,5", "--json"]
    docs = []
    for radius in ("10.0", "1000", "1e9"):
        t0 = time.perf_counter()
        r = _plan(*base, "--inflation-radius", radius, "--cost-scaling-factor", "0.5")
        assert r.exit_code == 0, r.output
        assert time.perf_counter() - t0 < 20
        docs.append(json.loads(r.stdout))
    assert docs[0]["cost"] == docs[1]["cost"] == docs[2]["cost"]
    assert docs[0]["waypoints"] == docs[2]["waypoints"]


# --- --out ----------------------------------------------------------------------------------

def test_check_out_refuses_files_and_foreign_folders(tmp_path) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    with pytest.raises(InputError, match="is a file, not a folder"):
        check_out(f)
    with pytest.raises(InputError, match=r"lies inside .* which is a file"):
        check_out(f / "sub" / "deeper")
    mine = tmp_path / "thesis"
    mine.mkdir()
    (mine / "chapter1.tex").write_text("...")
    with pytest.raises(InputError, match="holds files travnav did not write"):
        check_out(mine)
    assert check_out(tmp_path / "new") == tmp_path / "new"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes anywhere")
def test_check_out_refuses_a_read_only_parent(tmp_path) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        with pytest.raises(InputError, match="not writable"):
            check_out(ro / "out")
    finally:
        ro.chmod(0o755)


def test_output_folder_replaces_the_old_set_whole(tmp_path) -> None:
    out = tmp_path / "out"
    with OutputFolder(out) as f:
        assert f.staging is not None
        (f.staging / "report.json").write_text("old")
        (f.staging / "stale.png").write_bytes(b"png")
        f.commit()
    assert (out / "report.json").read_text() == "old" and (out / MARKER).exists()
    with OutputFolder(out) as f:
        assert f.staging is not None
        (f.staging / "report.json").write_text("new")
        f.commit()
    assert (out / "report.json").read_text() == "new"
    assert not (out / "stale.png").exists()  # old results never sit beside new ones
    # a failure before commit leaves the old set and no staging folder or lock
    with pytest.raises(RuntimeError), OutputFolder(out) as f:
        assert f.staging is not None
        (f.staging / "report.json").write_text("half")
        raise RuntimeError("killed")
    assert (out / "report.json").read_text() == "new"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_concurrent_run_is_refused_and_a_stale_lock_taken_over(tmp_path) -> None:
    out = tmp_path / "out"
    with OutputFolder(out) as f, pytest.raises(InputError, match="another travnav run"):
        OutputFolder(out).__enter__()
    assert f.staging is None
    # a lock and staging folder left by a killed process (a pid that does not exist)
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    (tmp_path / ".out.lock").write_text(dead + "\n")
    (tmp_path / f".out.tmp-{dead}-abc").mkdir()
    with OutputFolder(out) as f:
        f.commit()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_demo_out_is_checked_before_any_work(tmp_path) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    t0 = time.perf_counter()
    r = CliRunner().invoke(app, ["demo", "--out", str(f / "x")])
    assert r.exit_code == 1 and "lies inside" in r.output and "Traceback" not in r.output
    assert time.perf_counter() - t0 < 5  # no simulation ran


def test_sigkill_mid_demo_leaves_the_old_complete_set(tmp_path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / MARKER).write_text("")
    (out / "report.json").write_text('{"old": true}')
    cmd = [sys.executable, "-c", "from travnav.cli import main; main()", "demo",
           "--out", str(out), "--max-steps", STEPS]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        while not list(tmp_path.glob(".out.tmp-*")) and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(0.5)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(30)
    assert json.loads((out / "report.json").read_text()) == {"old": True}
    # the next run cleans up after the killed one and replaces the set
    r = CliRunner().invoke(app, ["demo", "--out", str(out), "--max-steps", STEPS, "--check"])
    assert r.exit_code == 0, r.output
    assert "scenario" in json.loads((out / "report.json").read_text())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


# --- --check --------------------------------------------------------------------------------

def _runs(**aware):
    base = {"path_found": False, "reached_goal": False, "collisions": 0,
            "cleared_solid_cells": 0, "path_length_m": None}
    a = {"path_found": True, "reached_goal": True, "collisions": 0, "cleared_solid_cells": 0,
         "path_length_m": 5.0, **aware}
    return {"baseline": base, "action_aware": a}


def _expected(**kw):
    d = {"baseline_path_found": False, "action_aware_reaches_goal": True, "collisions": 0,
         "path_length_m": None, **kw}
    return SimpleNamespace(**d)


def test_expectation_failures() -> None:
    assert expectation_failures(_expected(), _runs()) == []
    assert "reached_goal" in expectation_failures(_expected(), _runs(reached_goal=False))[0]
    assert "1 collision" in expectation_failures(_expected(), _runs(collisions=1))[0]
    # exactly the expected number: one too few fails too
    assert expectation_failures(_expected(collisions=1), _runs(collisions=1,
                                                             cleared_solid_cells=3)) == []
    assert "0 collision" in expectation_failures(_expected(collisions=1), _runs())[0]
    assert "solid cell" in expectation_failures(_expected(), _runs(cleared_solid_cells=2))[0]
    assert "path_length_m" in expectation_failures(_expected(path_length_m=(6.0, 7.0)),
                                                   _runs())[0]
    assert expectation_failures(_expected(path_length_m=(4.0, 7.0)), _runs()) == []
    assert "path_length_m is None" in expectation_failures(
        _expected(path_length_m=(4.0, 7.0)), _runs(path_length_m=None))[0]


def test_run_check_exits_3_when_expected_is_not_met(tmp_path) -> None:
    text = scenario_path("hospital_ward").read_text().replace(
        "expected: {baseline_path_found: false, action_aware_reaches_goal: true}",
        "expected: {baseline_path_found: false, action_aware_reaches_goal: true, "
        "path_length_m: [0.5, 1.0]}")
    sc = tmp_path / "short.yaml"
    sc.write_text(text)
    r = CliRunner().invoke(app, ["run", str(sc), "--max-steps", STEPS, "--check"])
    assert r.exit_code == EXIT_CHECK_FAILED, r.output
    assert "check failed" in r.output and "path_length_m" in r.output


# --- instruction options --------------------------------------------------------------------

@pytest.mark.parametrize("args, needle", [
    (["--timeout", "nan"], "--timeout must be"),
    (["--timeout", "-1"], "--timeout must be"),
    (["--audio", "."], "is a directory"),
    (["--audio", "/dev/null"], "not a regular file"),
])
def test_instruction_options_checked_first(args, needle) -> None:
    r = CliRunner().invoke(app, ["demo", *args])
    assert r.exit_code == 1 and needle in r.output, r.output


def test_record_and_noise_checked_before_any_work(tmp_path) -> None:
    f = tmp_path / "file"
    f.write_text("x")
    r = CliRunner().invoke(app, ["demo", "--record", str(f / "run.mcap")])
    assert r.exit_code == 1 and "--record" in r.output
    r = CliRunner().invoke(app, ["demo", "--record", str(tmp_path)])
    assert r.exit_code == 1 and "is a folder" in r.output
    r = CliRunner().invoke(app, ["demo", "--detector-noise", "wobble=1",
                                 "--out", str(tmp_path / "o")])
    assert r.exit_code == 1 and "wobble" in r.output
    assert not (tmp_path / "o").exists() and not list(tmp_path.glob(".o.*"))


def test_output_folder_through_a_symlink(tmp_path) -> None:
    real = tmp_path / "real"
    with OutputFolder(real) as f:
        f.commit()
    link = tmp_path / "link"
    link.symlink_to(real)
    with OutputFolder(link) as f:
        assert f.staging is not None
        (f.staging / "report.json").write_text("via link")
        f.commit()
    assert link.is_symlink() and (link / "report.json").read_text() == "via link"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "real"]


def test_full_disk_keeps_the_old_set(tmp_path, monkeypatch) -> None:
    """ENOSPC while writing the figures: a one-line error, the old set intact, no staging."""
    import errno

    import travnav.sim.figures as figures

    out = tmp_path / "out"
    out.mkdir()
    (out / MARKER).write_text("")
    (out / "report.json").write_text('{"old": true}')

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(figures, "write_figures", full)
    r = CliRunner().invoke(app, ["demo", "--out", str(out), "--max-steps", "3"])
    assert r.exit_code == 1 and "No space left on device" in r.output, r.output
    assert "Traceback" not in r.output
    assert json.loads((out / "report.json").read_text()) == {"old": True}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_a_killed_unreaped_run_does_not_hold_the_lock(tmp_path) -> None:
    """kill -9 of a background run leaves a zombie until its parent reaps it: signal 0 still
    reaches it, but it writes nothing, so its lock is stale and the next run proceeds."""
    out = tmp_path / "out"
    child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        (tmp_path / ".out.lock").write_text(str(child.pid))
        with pytest.raises(InputError, match="another travnav run"):
            OutputFolder(out).__enter__()
        child.kill()
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:  # dead, not reaped: a zombie
            with open(f"/proc/{child.pid}/stat", "rb") as fh:
                if fh.read().rsplit(b")", 1)[1].split()[0] == b"Z":
                    break
            time.sleep(0.05)
        with OutputFolder(out) as f:
            assert f.staging is not None
            (f.staging / "report.json").write_text("{}")
            f.commit()
        assert (out / "report.json").read_text() == "{}"
    finally:
        child.kill()
        child.wait()


# ---------------------------------------------------------------- output files (not folders)

def _small_map(tmp_path: Path) -> Path:
    Image.fromarray(np.full((20, 20), 254, np.uint8)).save(tmp_path / "m.pgm")
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return tmp_path / "m.yaml"


@pytest.mark.parametrize(("command", "option"), [
    (["plan", "--map", "{map}", "--start", "0.2,0.2", "--goal", "0.8,0.8"], "--png"),
    (["sim-ros", "lab_curtain_1"], "--params-out"),
    (["sim-ros", "lab_curtain_1"], "--out"),
    (["detect", "{map}", "--landmarks", "chair"], "--png"),
])
def test_an_output_file_is_checked_before_any_work(tmp_path, command, option) -> None:
    """A folder, or a path inside a file, is one line naming the option, exit 1, before the
    planning / the node / the model (detect has no model here and still names --png)."""
    afile = tmp_path / "afile"
    afile.write_text("x")
    args = [a.replace("{map}", str(_small_map(tmp_path))) for a in command]
    for bad, says in ((tmp_path, "is a folder"), (afile / "x.png", "which is a file")):
        r = CliRunner().invoke(app, [*args, option, str(bad)])
        assert r.exit_code == 1, r.output
        assert len(r.stderr.splitlines()) == 1 and option in r.stderr and says in r.stderr
        assert r.stdout == ""


def test_plan_png_and_sim_ros_params_are_written_whole(tmp_path) -> None:
    """Missing folders are made; the file appears by rename (no .partial left behind)."""
    png = tmp_path / "new" / "plan.png"
    r = CliRunner().invoke(app, ["plan", "--map", str(_small_map(tmp_path)), "--start",
                                 "0.2,0.2", "--goal", "0.8,0.8", "--png", str(png)])
    assert r.exit_code == 0, r.output
    assert Image.open(png).format == "PNG" and os.listdir(png.parent) == ["plan.png"]
    params = tmp_path / "p" / "params.yaml"
    r = CliRunner().invoke(app, ["sim-ros", "lab_curtain_1", "--params-out", str(params)])
    assert r.exit_code == 0, r.output
    assert "ros__parameters" in params.read_text() and os.listdir(params.parent) == [
        "params.yaml"]


def test_write_atomic_keeps_the_old_file_on_a_full_disk(tmp_path, monkeypatch) -> None:
    import errno
    import io

    from travnav.cli import _outdir

    target = tmp_path / "report.json"
    target.write_text("old")

    class Full(io.BytesIO):
        def write(self, data) -> int:  # type: ignore[override]
            raise OSError(errno.ENOSPC, "No space left on device")

    def fdopen(fd: int, mode: str) -> Full:
        os.close(fd)
        return Full()

    monkeypatch.setattr(_outdir.os, "fdopen", fdopen)
    with pytest.raises(InputError, match=r"--out: cannot write .*No space left"):
        _outdir.write_atomic(target, "new", "--out")
    monkeypatch.undo()
    assert target.read_text() == "old" and os.listdir(tmp_path) == ["report.json"]


def test_bag_errors_are_one_line_without_a_progress_residue(tmp_path) -> None:
    """`travnav bag` with a bad --map: exactly one stderr line (the transient progress bar
    left a blank line before it when stderr is not a terminal)."""
    from test_io_bag import robot_log, write

    log = write(tmp_path, "mcap", robot_log(2, n_beams=90, size=(16, 12)))
    bad = tmp_path / "bad.yaml"
    bad.write_bytes(b"image: m.pgm\nresolution: 0.05\n# caf\xe9\n")
    r = CliRunner().invoke(app, ["bag", str(log), "--map", str(bad)])
    assert r.exit_code == 1
    assert r.stderr.splitlines() == [f"travnav bag: error: {bad}: map YAML is not UTF-8 text: "
                                     "byte 0xe9 at offset 35 (line 3)"]
