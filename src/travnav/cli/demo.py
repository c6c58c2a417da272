"""`travnav demo` and `travnav run`: the closed loop in simulation, baseline vs action-aware."""

from __future__ import annotations

import json
import math
import signal
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any

import typer

from travnav.cli._app import app
from travnav.cli._args import DEFAULT_AVOID_TEXT, AvoidOption, parse_names
from travnav.cli._detector import (
    DetectorDeviceOption,
    DetectorModelOption,
    DetectorOption,
    DetectorThresholdOption,
    open_vocabulary_detector,
)
from travnav.cli._instruction import (
    AudioOption,
    BaseUrlOption,
    InstructionSource,
    ModelOption,
    ParserOption,
    TimeoutOption,
    WhisperDirOption,
)
from travnav.cli._output import fail
from travnav.perception.types import Detector

#: Exit code of ``--check`` when a scenario's ``expected`` is not met (1 is bad input, usage
#: errors included).
EXIT_CHECK_FAILED = 3


def expectation_failures(expected: Any, runs: Mapping[str, Mapping[str, Any]]) -> list[str]:
    """What ``--check`` fails on, one sentence each (empty: the run meets ``expected``).

    The scenario's ``expected``: the baseline finds a path or not, the action-aware run
    reaches the goal or not, with exactly ``expected.collisions`` collisions and, when given,
    a driven path length in ``expected.path_length_m``. Beyond that, any collision of the
    baseline and any cleared solid cell fails, except the action-aware run's cleared solid
    cells in a scenario that expects collisions (the bumper finds those cells).
    """
    fails: list[str] = []
    base, aware = runs.get("baseline"), runs.get("action_aware")
    if base is not None:
        if bool(base["path_found"]) is not bool(expected.baseline_path_found):
            fails.append(f"baseline path_found is {base['path_found']}, expected "
                         f"{expected.baseline_path_found}")
        if base["collisions"]:
            fails.append(f"baseline had {base['collisions']} collision(s), expected 0")
        if base["cleared_solid_cells"]:
            fails.append(f"baseline cleared {base['cleared_solid_cells']} solid cell(s)")
    if aware is not None:
        if bool(aware["reached_goal"]) is not bool(expected.action_aware_reaches_goal):
            fails.append(f"action_aware reached_goal is {aware['reached_goal']}, expected "
                         f"{expected.action_aware_reaches_goal}")
        if aware["collisions"] != expected.collisions:
            fails.append(f"action_aware had {aware['collisions']} collision(s), expected "
                         f"{expected.collisions}")
        if aware["cleared_solid_cells"] and not expected.collisions:
            fails.append(f"action_aware cleared {aware['cleared_solid_cells']} solid cell(s), "
                         "expected 0")
        window = expected.path_length_m
        if window is not None:
            length = aware["path_length_m"]
            if length is None or not (math.isfinite(length) and window[0] <= length <= window[1]):
                fails.append(f"action_aware path_length_m is {length}, expected within "
                             f"[{window[0]}, {window[1]}]")
    return fails


@contextmanager
def _sigterm_as_exit() -> Iterator[None]:
    """SIGTERM raises SystemExit (143) so the staging folder and lock are cleaned up."""
    def handler(signum: int, frame: object) -> None:
        raise SystemExit(128 + signum)

    try:
        old = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def _fmt(v: object, unit: str = "") -> str:
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.2f}{unit}"
    return f"{v}{unit}"


def _run_one(path: Path, out: Path | None, instruction: str | None, noise_text: str,
             max_steps: int | None, use_masks: bool, progress, source: InstructionSource,
             detector: str, record: Path | None, real: Detector | None,
             failures: list[str]) -> dict:
    """Run one scenario's two runs, write its results into ``out`` (a staging folder) and
    append what ``--check`` fails on to ``failures``; returns the report.json record."""
    from travnav.perception.sim_detector import DetectorNoise
    from travnav.segmentation import SegmentationOptions
    from travnav.sim.figures import write_figures
    from travnav.sim.loop import MODES, run_both, sim_detector
    from travnav.sim.scenario import load_scenario

    sc = load_scenario(path)
    noise = DetectorNoise.parse(noise_text)
    parse, record_info = source.parse(instruction if instruction is not None
                                      else sc.instruction,
                                      origin="option" if instruction is not None else "scenario")
    budget = max_steps or sc.sim.max_steps
    tasks = {m: progress.add_task(f"{sc.name} ({m})", total=budget) for m in MODES}

    def on_step(mode: str, i: int, n: int) -> None:
        progress.update(tasks[mode], completed=i)

    recorder = None
    if record is not None:
        from travnav.sim.record import SimRecorder

        recorder = SimRecorder(record)
    try:
        # a real detector looks at the rendered pixels; it is built once, for both runs
        make = ((lambda: sim_detector(sc, noise, masks=use_masks)) if real is None
                else (lambda: real))
        outcome = run_both(sc, parse, make, max_steps=max_steps,
                           segmentation_options=SegmentationOptions(use_masks=use_masks),
                           on_step=on_step, recorder=recorder)
    except BaseException:
        if recorder is not None:
            recorder.abort()
        raise
    if recorder is not None:
        recorder.close()
    for m in MODES:  # the bar ends at the step the run ended, not at the budget
        steps = outcome.runs[m].steps
        progress.update(tasks[m], total=steps, completed=steps)
    report = outcome.report()
    report["instruction_source"] = record_info
    report["detector"] = detector
    failures.extend(expectation_failures(sc.expected, report["runs"]))
    if out is not None:
        from travnav.costmap import save_map
        from travnav.errors import TravnavError
        from travnav.sim.static_map import static_map_for

        try:  # a full disk or a vanished folder: a clear error, the staged set is dropped
            out.mkdir(parents=True, exist_ok=True)
            write_figures(out, outcome.runs, outcome.parse.attributes, (sc.goal.x, sc.goal.y))
            save_map(static_map_for(sc), out / "static_map.yaml")  # map_server PGM + YAML
            # report.json last: a folder with it holds the complete set
            (out / "report.json").write_text(json.dumps(report, indent=2) + "\n")
        except OSError as exc:
            raise TravnavError(f"--out: cannot write the results to {str(out)!r}: "
                               f"{exc.strerror or exc}") from None
    return report


def _table(reports: list[dict]):
    from rich.table import Table

    t = Table(title="travnav: baseline vs action-aware costmap")
    for col in ("scenario", "run", "path", "goal", "steps", "length", "time", "collisions",
                "min clearance", "cleared solid"):
        t.add_column(col, justify="left" if col in ("scenario", "run") else "right")
    for rep in reports:
        for mode, r in rep["runs"].items():
            t.add_row(rep["scenario"], mode, _fmt(r["path_found"]), _fmt(r["reached_goal"]),
                      _fmt(r["steps"]), _fmt(r["path_length_m"], " m"),
                      _fmt(r["wall_time_s"], " s"), _fmt(r["collisions"]),
                      _fmt(r["min_clearance_m"], " m"), _fmt(r["cleared_solid_cells"]))
    return t


def _go(paths: list[Path], out: Path | None, instruction: str | None, noise: str,
        max_steps: int | None, use_masks: bool, nested: bool, source: InstructionSource,
        detector: str = "sim", record: Path | None = None,
        detector_model: Path | None = None, detector_device: str = "auto",
        detector_threshold: float | None = None, check: bool = False,
        command: str = "demo") -> None:
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from travnav.errors import TravnavError

    console = Console()
    if not console.is_terminal:
        console = Console(width=max(console.width, 120))
    reports = []
    failed: list[tuple[str, str]] = []
    folder = None
    try:
        source.check()
        if detector == "sim":
            from travnav.perception.sim_detector import DetectorNoise

            DetectorNoise.parse(noise)  # a bad --detector-noise fails before any work
        if record is not None:
            _check_record(record)
        if out is not None:
            from travnav.cli._outdir import OutputFolder

            folder = OutputFolder(out)  # checks --out before any work
        real = None
        if detector == "sim" and (detector_model is not None or detector_threshold is not None
                                  or detector_device != "auto"):
            raise TravnavError("--detector-model/-device/-threshold are options of the real "
                               "detectors (--detector grounding-dino or owlv2)")
        if detector != "sim":
            if noise.strip():
                raise TravnavError("--detector-noise applies to the simulated detector only")
            real = open_vocabulary_detector(detector, detector_model, detector_device,
                                            detector_threshold)
        with _sigterm_as_exit(), _maybe(folder) as staged, Progress(
                TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                TimeElapsedColumn(), console=console, transient=False) as progress:
            for p in paths:
                sub = None if staged is None else (staged / p.stem if nested else staged)
                fails: list[str] = []
                reports.append(_run_one(p, sub, instruction, noise, max_steps, use_masks,
                                        progress, source, detector, record, real, fails))
                failed.extend((reports[-1]["scenario"], f) for f in fails)
            if folder is not None:
                folder.commit()
    except TravnavError as exc:
        # one line on stderr, as the other commands: "travnav run: error: FILE: field 'X': ..."
        raise fail(command, exc) from None
    console.print(_table(reports))
    if out is not None:
        console.print(f"report and figures in {out}")
    if check:
        for name, f in failed:
            console.print(f"[red]check failed:[/red] {name}: {f}")
        if failed:
            raise typer.Exit(EXIT_CHECK_FAILED)
        console.print(f"check passed: {len(reports)} scenario(s) meet their expected outcome")
    if record is not None:
        console.print(f"recorded the action-aware run's sensor streams to {record}")


def _check_record(record: Path) -> None:
    """``--record`` must name a file whose nearest existing folder is writable (missing
    folders are made, as ``--out``'s are), checked before the simulation."""
    import os

    from travnav.errors import InputError

    if record.is_dir():
        raise InputError(f"--record: {str(record)!r} is a folder; name a .mcap file")
    for parent in Path(os.path.abspath(record)).parents:
        if not parent.exists():
            continue
        if not parent.is_dir():
            raise InputError(f"--record: {str(record)!r} lies inside {str(parent)!r}, which "
                             "is a file")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise InputError(f"--record: folder {str(parent)!r} is not writable")
        return


@contextmanager
def _maybe(folder: Any) -> Iterator[Path | None]:
    """The staging folder of ``folder`` (an OutputFolder) for the block, or None."""
    if folder is None:
        yield None
        return
    with folder as f:
        yield f.staging


# Options shared by ``demo`` and ``run``.
OutOption = Annotated[Path | None, typer.Option("--out", help="write report.json + PNGs here")]
NoiseOption = Annotated[str, typer.Option(
    "--detector-noise", help="simulated detector noise, comma-separated KEY=VALUE of jitter "
                             "(px), miss, split, fp (probabilities), score, score_std, seed; "
                             "e.g. jitter=2,miss=0.1 ('' or none: the defaults)")]
MaxStepsOption = Annotated[int | None, typer.Option("--max-steps", min=1, max=100_000)]
CheckOption = Annotated[bool, typer.Option(
    "--check", help="exit 3 unless every scenario meets its `expected` (baseline path, goal "
                    "reached, collisions, path length) with no other collision or cleared "
                    "solid cell")]
BoxesOption = Annotated[bool, typer.Option(
    "--boxes/--masks", help="boxes only, as Grounding DINO gives them (the default), or the "
                            "simulated detector's pixel masks, as a promptable segmenter "
                            "(SAM) would add them")]
RecordOption = Annotated[Path | None, typer.Option(
    "--record", help="write the action-aware run's sensor streams (scan, image, camera_info, "
                     "tf, detections, instruction, goal) to this ROS 2 .mcap")]


@app.command()
def demo(
    scenario: Annotated[str, typer.Argument(help="shipped scenario name")] = "hospital_ward",
    out: OutOption = None,
    all_: Annotated[bool, typer.Option("--all", help="run every shipped scenario")] = False,
    detector_noise: NoiseOption = "",
    max_steps: MaxStepsOption = None,
    boxes: BoxesOption = True,
    avoid: AvoidOption = DEFAULT_AVOID_TEXT,
    instruction: Annotated[str | None, typer.Option(
        "--instruction", help="override the scenario's instruction")] = None,
    audio: AudioOption = None,
    parser: ParserOption = "rules",
    model: ModelOption = None,
    base_url: BaseUrlOption = None,
    timeout: TimeoutOption = 30.0,
    model_dir: WhisperDirOption = None,
    detector: DetectorOption = "sim",
    record: RecordOption = None,
    detector_model: DetectorModelOption = None,
    detector_device: DetectorDeviceOption = "auto",
    detector_threshold: DetectorThresholdOption = None,
    check: CheckOption = False,
) -> None:
    """Run a shipped scenario (default hospital_ward) twice: baseline and action-aware."""
    from travnav.errors import TravnavError
    from travnav.sim.scenario import list_scenarios, scenario_path

    try:
        paths = ([scenario_path(n) for n in list_scenarios()] if all_
                 else [scenario_path(scenario)])
    except TravnavError as exc:
        raise fail("demo", exc) from None
    if record is not None and all_:
        raise fail("demo", "--record writes one scenario's run; drop --all")
    source = InstructionSource(parser, model, base_url, timeout, audio, model_dir,
                               avoid=parse_names(avoid))
    _go(paths, out, instruction, detector_noise, max_steps, not boxes, nested=all_,
        source=source, detector=detector, record=record, detector_model=detector_model,
        detector_device=detector_device, detector_threshold=detector_threshold, check=check)


@app.command()
def run(
    file: Annotated[Path, typer.Argument(help="scenario YAML file (schema: docs/scenarios.md)")],
    instruction: Annotated[str | None, typer.Option(
        "--instruction", help="override the scenario's instruction")] = None,
    out: OutOption = None,
    detector_noise: NoiseOption = "",
    max_steps: MaxStepsOption = None,
    boxes: BoxesOption = True,
    avoid: AvoidOption = DEFAULT_AVOID_TEXT,
    audio: AudioOption = None,
    parser: ParserOption = "rules",
    model: ModelOption = None,
    base_url: BaseUrlOption = None,
    timeout: TimeoutOption = 30.0,
    model_dir: WhisperDirOption = None,
    detector: DetectorOption = "sim",
    record: RecordOption = None,
    detector_model: DetectorModelOption = None,
    detector_device: DetectorDeviceOption = "auto",
    detector_threshold: DetectorThresholdOption = None,
    check: CheckOption = False,
) -> None:
    """Run a scenario file twice: baseline and action-aware."""
    source = InstructionSource(parser, model, base_url, timeout, audio, model_dir,
                               avoid=parse_names(avoid))
    _go([file], out, instruction, detector_noise, max_steps, not boxes, nested=False,
        source=source, detector=detector, record=record, detector_model=detector_model,
        detector_device=detector_device, detector_threshold=detector_threshold, check=check,
        command="run")
