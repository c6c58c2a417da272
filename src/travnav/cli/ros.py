"""``travnav ros`` (the live ROS 2 node) and ``travnav sim-ros`` (a scenario over ROS 2).

Both need the ``ros`` extra (``pip install -e '.[ros]'``) and, once, the locally built
interface packages: ``travnav ros --build-interfaces`` (docs/ros.md).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from travnav.cli._app import app
from travnav.cli._output import fail

_EXTRA = {"allow_extra_args": True, "ignore_unknown_options": True}


def _ros_args(ctx: typer.Context) -> list[str]:
    """What follows ``--ros-args`` on the command line (rclpy's own syntax)."""
    args = list(ctx.args)
    if args and args[0] == "--ros-args":
        args = args[1:]
    elif args:
        raise typer.BadParameter(f"unexpected arguments {args}; ROS arguments go after "
                                 "--ros-args (e.g. --ros-args -p detector:=none)")
    return args


def _seconds_for(command: str, value: float | None, option: str,
                 upper: float = 7 * 24 * 3600.0) -> None:
    """A seconds option is finite and in (0, upper] (a NaN would never time out)."""
    import math

    if value is not None and not (math.isfinite(value) and 0 < value <= upper):
        raise fail(command, f"{option} must be a number of seconds in (0, {upper:g}], got "
                            f"{value}")


def _need_rclpy() -> None:
    try:
        import rclpy  # noqa: F401
    except ImportError:
        raise fail(None, "rclpy is not installed; pip install -e '.[ros]' (or source a ROS 2 "
                         "install)") from None


@app.command("ros", context_settings=_EXTRA)
def ros_command(
    ctx: typer.Context,
    params: Annotated[Path | None, typer.Option(
        "--params", help="ROS 2 params YAML (node name travnav or /**)")] = None,
    build_interfaces: Annotated[bool, typer.Option(
        "--build-interfaces", help="build tf2_msgs, vision_msgs and map_msgs into this env "
                                   "(cached) and exit")] = False,
    force: Annotated[bool, typer.Option("--force", help="with --build-interfaces: rebuild")
                     ] = False,
    duration: Annotated[float | None, typer.Option(
        "--duration", help="stop after this many seconds (default: until Ctrl-C)")] = None,
    shm_profile: Annotated[bool, typer.Option(
        "--shm-profile", help="write a Fast DDS profile (shared memory only, 32 MiB segment "
                              "for camera images) and print its path for "
                              "FASTDDS_DEFAULT_PROFILES_FILE")] = False,
) -> None:
    """Run travnav as a ROS 2 node: sensors in, action-aware costmap and plan out.

    ROS arguments follow --ros-args, e.g. `travnav ros --params p.yaml --ros-args -p
    costmap.action_aware:=false -r /scan:=/front/scan`.
    """
    from travnav.errors import TravnavError

    if shm_profile:
        from travnav.ros.testing import shm_profile as write_profile

        typer.echo(str(write_profile()))
        return
    if build_interfaces:
        from travnav.ros.interfaces import build_interfaces as build

        try:
            res = build(force=force, progress=lambda s: typer.echo(f"  {s}", err=True))
        except TravnavError as exc:
            raise fail("ros", exc) from None
        what = (f"built {', '.join(res.packages)} into {res.prefix} in {res.seconds:.0f} s"
                if res.built else f"{', '.join(res.packages)} already built in {res.prefix}")
        typer.echo(what)
        return
    ros_args = _ros_args(ctx)
    _seconds_for("ros", duration, "--duration")
    if params is not None:
        from travnav.ros.params import from_flat, read_params_yaml

        try:  # refuse a bad file with a clear message before rclpy sees it (or is missing)
            from_flat(read_params_yaml(params), source=str(params))
        except TravnavError as exc:
            raise fail("ros", exc) from None
        ros_args = ["--params-file", str(params), *ros_args]
    _need_rclpy()
    from travnav.ros.node import run

    raise typer.Exit(run(ros_args, duration_s=duration))


@app.command("sim-ros", context_settings=_EXTRA)
def sim_ros_command(
    ctx: typer.Context,
    scenario: Annotated[str, typer.Argument(help="a shipped scenario name or a YAML file")],
    send_task: Annotated[bool, typer.Option(
        "--send-task", help="publish the scenario's instruction and goal once the node is up")
    ] = False,
    drive: Annotated[str, typer.Option(
        "--drive", help="plan: follow /travnav/plan; cmd_vel: integrate /cmd_vel")] = "plan",
    realtime: Annotated[bool, typer.Option(
        "--realtime", help="step at the scenario's dt in wall time instead of waiting for "
                           "the node's answer to each scan")] = False,
    max_steps: Annotated[int | None, typer.Option("--max-steps")] = None,
    step_timeout: Annotated[float, typer.Option(
        "--step-timeout", help="lock step: seconds to wait for the node per step")] = 5.0,
    wait_node: Annotated[float, typer.Option(
        "--wait-node", help="seconds to wait for travnav ros to subscribe")] = 30.0,
    params_out: Annotated[Path | None, typer.Option(
        "--params-out", help="write the scenario's travnav ros params YAML here and exit")
    ] = None,
    out: Annotated[Path | None, typer.Option("--out", help="write the result JSON here")
                   ] = None,
) -> None:
    """Run a scenario's world over ROS 2 topics for `travnav ros` to navigate."""
    from travnav.cli._outdir import check_file_path, write_atomic
    from travnav.errors import TravnavError
    from travnav.sim.scenario import load_scenario, scenario_path

    try:
        sc = load_scenario(scenario_path(scenario))
        for option, path in (("--params-out", params_out), ("--out", out)):
            if path is not None:
                check_file_path(path, option)  # before the node is waited for
        if params_out is not None:
            from travnav.ros.params import params_yaml
            from travnav.ros.sim_bridge import scenario_params

            write_atomic(params_out, params_yaml(scenario_params(sc)), "--params-out")
    except TravnavError as exc:
        raise fail("sim-ros", exc) from None
    if params_out is not None:
        typer.echo(f"wrote {params_out}")
        return
    _seconds_for("sim-ros", step_timeout, "--step-timeout", 3600.0)
    _seconds_for("sim-ros", wait_node, "--wait-node", 3600.0)
    if max_steps is not None and not 1 <= max_steps <= 100_000:
        raise fail("sim-ros", f"--max-steps must be in [1, 100000], got {max_steps}")
    if drive not in ("plan", "cmd_vel"):
        raise fail("sim-ros", f"--drive must be plan or cmd_vel, got {drive!r}")
    ros_args = _ros_args(ctx)
    _need_rclpy()
    from travnav.ros.sim_bridge import run_sim_ros

    try:
        result = run_sim_ros(sc, ros_args, drive=drive,  # type: ignore[arg-type]
                             send_task=send_task, lockstep=not realtime,
                             step_timeout_s=step_timeout, max_steps=max_steps,
                             wait_node_s=wait_node)
    except TravnavError as exc:
        raise fail("sim-ros", exc) from None
    text = json.dumps(result.report(), indent=2)
    if out is not None:
        try:
            write_atomic(out, text + "\n", "--out")
        except TravnavError as exc:
            typer.echo(text)  # the result is not lost
            raise fail("sim-ros", exc) from None
    typer.echo(text)
    if result.gave_up == "node_not_found":
        raise typer.Exit(2)
