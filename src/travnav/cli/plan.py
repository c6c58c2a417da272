"""``travnav plan``: A* on a map_server map (static layer + nav2 inflation).

Exit codes: 0 path found, 2 no path, 1 bad input (click's own usage errors included: the
application maps them to 1 for every command, see :mod:`travnav.cli._app`).
"""

from __future__ import annotations

import itertools
import json
import math
from pathlib import Path as FsPath
from typing import Annotated, Any

import typer

from travnav.cli._app import app
from travnav.cli._args import parse_xy
from travnav.cli._output import fail
from travnav.errors import InputError

EXIT_FOUND, EXIT_BAD_INPUT, EXIT_NO_PATH = 0, 1, 2


def _fail(message: object) -> typer.Exit:
    return fail("plan", message, EXIT_BAD_INPUT)


def _parse_xy(text: str, option: str) -> tuple[float, float]:
    try:
        return parse_xy(text, option)
    except InputError as exc:
        raise _fail(str(exc)) from None


#: ``--png-scale 0`` (auto) scales a map up until its longer side has this many pixels.
PNG_TARGET_PX = 600
MAX_PNG_SCALE = 16


def auto_png_scale(costmap: Any, requested: int) -> int:
    """Pixels per cell: ``requested``, or for 0 the integer that brings the longer side to
    about :data:`PNG_TARGET_PX` (1 for maps already that large, at most 16)."""
    if requested > 0:
        return requested
    longest = max(costmap.size_x, costmap.size_y, 1)
    return int(max(1, min(MAX_PNG_SCALE, PNG_TARGET_PX // longest)))


def _scale_bar_m(width_m: float) -> float:
    """A round length (1, 2, 5 x 10^k m) of about a fifth of the picture's width."""
    target = max(width_m / 5.0, 1e-9)
    base = 10.0 ** math.floor(math.log10(target))
    return max(m * base for m in (1.0, 2.0, 5.0) if m * base <= target)


def _save_png(costmap: Any, result: Any, out: FsPath, scale: int = 1) -> None:
    """The costmap picture (row 0 = top) with the path in magenta, start green, goal red,
    each cell ``scale`` x ``scale`` pixels; a scaled picture gets a caption strip with a
    legend and a scale bar in metres."""
    import numpy as np
    from PIL import Image, ImageDraw

    from travnav.costmap.render import costmap_to_rgb

    rgb = costmap_to_rgb(costmap)
    top = costmap.size_y - 1
    if result.found:
        cells = result.cells
        if result.smoothed:  # draw the straight segments between the corners
            pts = []
            for (x0, y0), (x1, y1) in itertools.pairwise(cells):
                n = max(abs(int(x1) - int(x0)), abs(int(y1) - int(y0)), 1)
                t = np.linspace(0.0, 1.0, n + 1)
                pts.append(np.column_stack((np.rint(x0 + (x1 - x0) * t),
                                            np.rint(y0 + (y1 - y0) * t))).astype(np.int64))
            cells = np.concatenate(pts)
        rgb[top - cells[:, 1], cells[:, 0]] = (230, 0, 200)
        sx, sy = result.cells[0]
        gx, gy = result.cells[-1]
        rgb[top - sy, sx] = (0, 200, 0)
        rgb[top - gy, gx] = (230, 0, 0)
    img = Image.fromarray(rgb)
    if scale > 1:
        img = _captioned(img.resize((img.width * scale, img.height * scale),
                                    Image.Resampling.NEAREST), costmap, result, scale, ImageDraw)
    import io

    from travnav.cli._outdir import write_atomic
    from travnav.errors import TravnavError

    buf = io.BytesIO()
    try:
        img.save(buf, format=Image.EXTENSION[out.suffix.lower()])
        write_atomic(out, buf.getvalue(), "--png")  # a kill never leaves a truncated picture
    except (KeyError, ValueError) as exc:
        raise _fail(f"--png: cannot write {str(out)!r}: {exc}") from None
    except TravnavError as exc:
        raise _fail(exc) from None


def _check_png(out: FsPath) -> None:
    """``--png`` before any work: a file (not a folder) that can be written, ending in an
    image format PIL writes."""
    from PIL import Image

    from travnav.cli._outdir import check_file_path

    check_file_path(out, "--png")
    Image.init()
    if out.suffix.lower() not in Image.EXTENSION:
        raise InputError(f"--png: {str(out)!r} has no image file extension (.png)")


def _captioned(img: Any, costmap: Any, result: Any, scale: int, image_draw: Any) -> Any:
    """``img`` with start/goal rings and a strip below: legend and a scale bar."""
    from PIL import Image

    from travnav.costmap.render import label_font

    draw = image_draw.Draw(img)
    top = costmap.size_y - 1
    if result.found:
        for (cx, cy), colour in ((result.cells[0], (0, 160, 0)), (result.cells[-1], (230, 0, 0))):
            px, py = (int(cx) + 0.5) * scale, (top - int(cy) + 0.5) * scale
            r = max(4, 2 * scale)
            draw.ellipse([px - r, py - r, px + r, py + r], outline=colour, width=max(2, scale // 2))
    font = label_font(14)
    strip = Image.new("RGB", (img.width, 44), (255, 255, 255))
    d = image_draw.Draw(strip)
    bar_m = _scale_bar_m(costmap.size_x * costmap.resolution)
    bar_px = int(round(bar_m / costmap.resolution * scale))
    d.rectangle([8, 8, 8 + bar_px, 14], fill=(0, 0, 0))
    d.text((8, 18), f"{bar_m:g} m", fill=(0, 0, 0), font=font)
    d.text((max(16 + bar_px, 70), 6), "path magenta, start green, goal red",
           fill=(0, 0, 0), font=font)
    d.text((max(16 + bar_px, 70), 24), f"1 cell = {costmap.resolution:g} m", fill=(0, 0, 0),
           font=font)
    out = Image.new("RGB", (img.width, img.height + strip.height), (255, 255, 255))
    out.paste(img, (0, 0))
    out.paste(strip, (0, img.height))
    return out


def map_diagonal_m(costmap: Any) -> float:
    """The map's diagonal (metres): no two cells are farther apart."""
    return float(math.hypot(costmap.size_x, costmap.size_y) * costmap.resolution)


def _check_sizes(costmap: Any, robot_radius: float, inflation_radius: float,
                 map_yaml: FsPath) -> float:
    """Check the radii against the map before the inflation kernel is allocated; returns the
    inflation radius to use. A robot wider than the map is bad input. An inflation radius
    beyond the diagonal inflates exactly as the diagonal does (no cell lies farther from any
    obstacle), so it is clipped there: ``--inflation-radius 1000`` on an 8 x 6 m map costs a
    10 m kernel, not a 1000 m one (nav2 would allocate the full kernel)."""
    diagonal = map_diagonal_m(costmap)
    if robot_radius > diagonal:
        raise InputError(f"--robot-radius {robot_radius:g} m is larger than the map's diagonal "
                         f"({diagonal:.3g} m, {map_yaml})")
    return min(inflation_radius, diagonal)


def _check_inside(costmap: Any, start: tuple[float, float], goal: tuple[float, float],
                  map_yaml: FsPath) -> None:
    """A start or goal outside the map is bad input (issue 14), not "no path": InputError
    naming the option, the point and the map's extent."""
    w, h = costmap.size_in_meters
    x0, y0 = costmap.origin_x, costmap.origin_y
    for name, (x, y) in (("--start", start), ("--goal", goal)):
        if costmap.world_to_map(x, y) is None:
            raise InputError(f"{name} ({x:g}, {y:g}) is outside the map, which covers "
                             f"[{x0:g}, {x0 + w:g}] x [{y0:g}, {y0 + h:g}] m ({map_yaml})")


@app.command("plan")
def plan_command(
    map_yaml: Annotated[FsPath, typer.Option("--map", help="map_server YAML (PGM/PNG image).")],
    start: Annotated[str, typer.Option(help="Start X,Y in metres (map frame).")],
    goal: Annotated[str, typer.Option(help="Goal X,Y in metres (map frame).")],
    cost_multiplier: Annotated[float, typer.Option(
        help="m in step*(1 + m*c/252) (nav2 Smac 2D's cost model).")] = 2.0,
    allow_unknown: Annotated[bool, typer.Option(
        "--allow-unknown", help="Plan through unknown (255) cells.")] = False,
    unknown_cost: Annotated[int, typer.Option(help="Cost of unknown cells, with --allow-unknown."
                                              )] = 252,
    goal_tolerance: Annotated[float, typer.Option(
        help="Metres: a blocked goal is replaced by the nearest passable cell this close.")] = 0.0,
    epsilon: Annotated[float, typer.Option(
        help="Weighted A* factor >= 1; the cost is <= epsilon * optimal.")] = 1.0,
    smooth: Annotated[bool, typer.Option("--smooth", help="Line-of-sight post-smoothing.")
                      ] = False,
    robot_radius: Annotated[float, typer.Option(help="Inscribed radius (m) for inflation.")
                            ] = 0.22,
    inflation_radius: Annotated[float, typer.Option(help="Inflation radius (m).")] = 0.55,
    cost_scaling_factor: Annotated[float, typer.Option(help="nav2 inflation decay.")] = 10.0,
    no_inflation: Annotated[bool, typer.Option(
        "--no-inflation", help="Plan on the map's costs as they are.")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    png: Annotated[FsPath | None, typer.Option(help="Write a picture of the plan here.")] = None,
    png_scale: Annotated[int, typer.Option(
        min=0, max=64, help="--png pixels per cell; 0 (default) scales a small map up to about "
                            "600 px and adds a legend and a scale bar.")] = 0,
) -> None:
    """Plan a path with A* on a map_server map after nav2 inflation."""
    from travnav.costmap import inflate, load_map
    from travnav.errors import TravnavError
    from travnav.planning import PlannerConfig, plan

    sxy = _parse_xy(start, "--start")
    gxy = _parse_xy(goal, "--goal")
    if png is not None:
        try:
            _check_png(png)
        except InputError as exc:
            raise _fail(exc) from None
    for name, value in (("--robot-radius", robot_radius), ("--inflation-radius", inflation_radius),
                        ("--cost-scaling-factor", cost_scaling_factor)):
        if not (math.isfinite(value) and value >= 0):
            raise _fail(f"{name} must be a finite number >= 0, got {value}")
    try:
        config = PlannerConfig(cost_multiplier=cost_multiplier, allow_unknown=allow_unknown,
                               unknown_cost=unknown_cost, goal_tolerance=goal_tolerance,
                               epsilon=epsilon, smooth=smooth)
        costmap = load_map(map_yaml)
        _check_inside(costmap, sxy, gxy, map_yaml)  # exit 1 (bad input), not 2 (no path)
        if not no_inflation:
            radius = _check_sizes(costmap, robot_radius, inflation_radius, map_yaml)
            costmap = inflate(costmap, robot_radius, inflation_radius=radius,
                              cost_scaling_factor=cost_scaling_factor)
        result = plan(costmap, sxy, gxy, config)
    except TravnavError as exc:
        raise _fail(str(exc)) from None

    if png is not None:
        _save_png(costmap, result, png, auto_png_scale(costmap, png_scale))
    if as_json:
        doc = {
            "found": result.found,
            "reason": None if result.found else result.reason,
            "cost": result.cost if result.found else None,
            "length_m": result.length_m if result.found else None,
            "waypoints": result.waypoints.tolist() if result.found else [],
            "expansions": int(result.expansions),
            "time_ms": float(result.time_ms),
        }
        typer.echo(json.dumps(doc))
    elif result.found:
        typer.echo(f"path: {len(result.cells)} waypoints, cost {result.cost:.3f}, "
                   f"length {result.length_m:.2f} m, {result.expansions} expansions, "
                   f"{result.time_ms:.1f} ms")
    else:
        typer.echo(f"no path: {result.reason} ({result.expansions} expansions, "
                   f"{result.time_ms:.1f} ms)")
    raise typer.Exit(EXIT_FOUND if result.found else EXIT_NO_PATH)
