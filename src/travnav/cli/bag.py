"""``travnav bag``: replay a recorded robot log (ROS 1 .bag, ROS 2 bag, .mcap) through the
navigator and write the costmap, an MCAP for Foxglove / rviz2 and a JSON summary.

Exit codes: 0 replayed (a path may or may not exist: see the summary), 1 bad input, 2 no
frame of the bag could be used (the summary says why).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from travnav.cli._app import app
from travnav.cli._args import DEFAULT_AVOID_TEXT, AvoidOption, parse_names, parse_xy
from travnav.cli._detector import (
    DetectorDeviceOption,
    DetectorModelOption,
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

EXIT_NO_FRAMES = 2


def _xy(text: str | None, name: str) -> tuple[float, float] | None:
    """An optional "X,Y" in metres, bounded to 1e7 (a map, not astronomy)."""
    from travnav.errors import InputError

    if text is None:
        return None
    x, y = parse_xy(text, name)
    if not all(abs(v) < 1e7 for v in (x, y)):
        raise InputError(f"{name}: X,Y must be finite metres within 1e7, got {text!r}")
    return x, y


def _check_options(start: float | None, end: float | None, slop: float) -> None:
    import math

    from travnav.errors import InputError

    for name, value in (("--start", start), ("--end", end)):
        if value is not None and not (math.isfinite(value) and 0 <= value <= 1e7):
            raise InputError(f"{name}: seconds from the bag start in [0, 1e7], got {value}")
    if start is not None and end is not None and end <= start:
        raise InputError(f"--end ({end}) must come after --start ({start})")
    if not (math.isfinite(slop) and 0 <= slop <= 3600):
        raise InputError(f"--slop: seconds in [0, 3600], got {slop}")


@app.command("bag")
def bag_command(
    bag: Annotated[Path, typer.Argument(help="a ROS 1 .bag, a ROS 2 bag directory or an .mcap")],
    instruction: Annotated[str | None, typer.Option(
        "--instruction", help="the instruction (default: the bag's instruction topic)")] = None,
    instruction_topic: Annotated[str | None, typer.Option(
        "--instruction-topic", help="std_msgs/String topic with the instruction")] = None,
    goal: Annotated[str | None, typer.Option("--goal", help="goal X,Y in the map frame")] = None,
    goal_topic: Annotated[str | None, typer.Option(
        "--goal-topic", help="geometry_msgs/PoseStamped goal topic")] = None,
    map_yaml: Annotated[Path | None, typer.Option(
        "--map", help="map_server MAP.yaml (default: unknown space around the log)")] = None,
    out: Annotated[Path | None, typer.Option("--out", help="write outputs here")] = None,
    start: Annotated[float | None, typer.Option("--start", help="seconds from the bag start")
                     ] = None,
    end: Annotated[float | None, typer.Option("--end", help="seconds from the bag start")
                   ] = None,
    scan_topic: Annotated[str | None, typer.Option("--scan-topic")] = None,
    image_topic: Annotated[str | None, typer.Option("--image-topic")] = None,
    camera_info_topic: Annotated[str | None, typer.Option("--camera-info-topic")] = None,
    detections_topic: Annotated[str | None, typer.Option(
        "--detections-topic", help="vision_msgs/Detection2DArray topic")] = None,
    detector: Annotated[str | None, typer.Option(
        "--detector", help="run this detector backend (grounding-dino, owlv2) instead of the "
                           "bag's detections")] = None,
    detector_model: DetectorModelOption = None,
    detector_device: DetectorDeviceOption = "auto",
    detector_threshold: DetectorThresholdOption = None,
    world_frame: Annotated[str, typer.Option("--world-frame")] = "map",
    base_frame: Annotated[str, typer.Option("--base-frame")] = "base_link",
    slop: Annotated[float, typer.Option(
        "--slop", help="scan/image pairing tolerance, seconds")] = 0.05,
    boxes: Annotated[bool, typer.Option(
        "--boxes/--masks", help="segment by boxes (recorded detections have no masks)")] = True,
    robot_radius: Annotated[float, typer.Option("--robot-radius")] = 0.22,
    inflation_radius: Annotated[float, typer.Option("--inflation-radius")] = 0.55,
    baseline: Annotated[bool, typer.Option(
        "--baseline", help="the paper's baseline: every point untraversable")] = False,
    avoid: AvoidOption = DEFAULT_AVOID_TEXT,
    audio: AudioOption = None,
    parser: ParserOption = "rules",
    model: ModelOption = None,
    base_url: BaseUrlOption = None,
    timeout: TimeoutOption = 30.0,
    model_dir: WhisperDirOption = None,
    as_json: Annotated[bool, typer.Option("--json", help="print the summary as JSON")] = False,
) -> None:
    """Replay a recorded log through the action-aware costmap and plan to the goal."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from travnav.costmap import CostmapConfig
    from travnav.errors import InputError, TravnavError
    from travnav.io.bag import BagOptions
    from travnav.io.replay import ReplayConfig, replay_bag
    from travnav.segmentation import SegmentationOptions

    console = Console(stderr=True)
    try:
        topics = {k: v for k, v in {"scan": scan_topic, "image": image_topic,
                                     "camera_info": camera_info_topic,
                                     "detections": detections_topic,
                                     "instruction": instruction_topic,
                                     "goal": goal_topic}.items() if v is not None}
        source = InstructionSource(parser, model, base_url, timeout, audio, model_dir)
        record = None
        text = instruction
        if audio is not None:
            _, record = source.parse(instruction)
            text = record["text"]
        elif instruction is not None:
            record = {"text": instruction, "source": "option", "parser": parser}
        _check_options(start, end, slop)
        for name, value in (("--robot-radius", robot_radius),
                            ("--inflation-radius", inflation_radius)):
            if not value <= 50.0:  # also refuses NaN
                raise InputError(f"{name}: metres in [0, 50], got {value}")
        # a bad value is a ConfigError naming the field (CostmapConfig's own conversion)
        costmap_cfg = CostmapConfig(robot_radius=robot_radius, inflation_radius=inflation_radius,
                                    action_aware=not baseline)
        cfg = ReplayConfig(
            bag=BagOptions(topics=topics, world_frame=world_frame, base_frame=base_frame,
                           slop_s=slop, start_s=start, end_s=end,
                           recorded_detections=None if detector is None else False),
            costmap=costmap_cfg,
            segmentation=SegmentationOptions(use_masks=not boxes),
            map_yaml=map_yaml, goal=_xy(goal, "--goal"), instruction=text,
            avoid=parse_names(avoid))
        det = None
        if detector is not None:
            if detector == "sim":
                raise TravnavError("--detector sim needs the simulator's object ids, which a "
                                   "bag does not have; replay the recorded detections instead")
            det = open_vocabulary_detector(detector, detector_model, detector_device,
                                           detector_threshold)
        with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                      TimeElapsedColumn(), console=console, transient=True,
                      disable=not console.is_terminal) as progress:  # no blank line in a log
            task = progress.add_task(f"replaying {bag.name}", total=None)

            def on_frame(i: int, n: int) -> None:
                progress.update(task, completed=i, total=n)

            result = replay_bag(bag, cfg, detector=det, parser=source.build_parser(), out=out,
                                instruction_record=record, on_frame=on_frame)
    except TravnavError as exc:
        raise fail("bag", exc) from None
    summary = result.summary
    if as_json:
        typer.echo(json.dumps(summary, indent=2))
        if summary["frames"]["used"] == 0:
            raise typer.Exit(EXIT_NO_FRAMES)
        return
    f = summary["frames"]
    skipped = ", ".join(f"{k} {v}" for k, v in f["skipped"].items()) or "none"
    typer.echo(f"frames: {f['used']} used of {f['scans']} scans / {f['images']} images; "
               f"skipped: {skipped}")
    parses = summary["instruction"]["applied"]
    typer.echo(f"instruction: {parses[-1]['text']!r}" if parses else "instruction: none")
    p = summary["path"]
    typer.echo(f"path: found, {p['length_m']:.2f} m" if p["found"]
               else f"path: none ({p['reason']})")
    for reason, text in summary["frames"]["skip_examples"].items():
        typer.echo(f"  first {reason}: {text}")
    if out is not None:
        typer.echo(f"wrote {', '.join(summary['outputs'])} to {out}")
    if f["used"] == 0:
        raise fail("bag", "no frame could be used (see the skip reasons above)",
                   EXIT_NO_FRAMES)
