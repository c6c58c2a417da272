"""`travnav plan` end to end: a map_server PGM+YAML written here, JSON schema, exit codes."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import typer.main
from PIL import Image
from typer.testing import CliRunner

from travnav.cli import app
from travnav.costmap import inflate, load_map
from travnav.planning import plan

RES = 0.1
ORIGIN = (-1.0, -2.0)
KEYS = {"found", "reason", "cost", "length_m", "waypoints", "expansions", "time_ms"}


def write_map(tmp_path: Path) -> Path:
    """60x40 cells. Image row 0 is the top (max y). A wall at column 30 with one gap in the
    top five image rows (world y in [1.5, 2.0)), an unknown block at the top right corner."""
    img = np.full((40, 60), 254, np.uint8)  # p = (255-254)/255 < free_thresh: free
    img[5:, 30] = 0  # p = 1 > occupied_thresh: occupied
    img[:8, 52:] = 205  # p = 0.196..: between the thresholds -> unknown
    Image.fromarray(img).save(tmp_path / "m.pgm")
    (tmp_path / "m.yaml").write_text(
        f"image: m.pgm\nresolution: {RES}\norigin: [{ORIGIN[0]}, {ORIGIN[1]}, 0.0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n")
    return tmp_path / "m.yaml"


def invoke(args: list[str]):
    # With a single registered command typer runs it without its name; with several, by name.
    prefix = ["plan"] if isinstance(typer.main.get_command(app), typer.main.TyperGroup) else []
    return CliRunner().invoke(app, prefix + args)


def test_found_json_schema_and_orientation(tmp_path):
    yaml_path = write_map(tmp_path)
    r = invoke(["--map", str(yaml_path), "--start", "-0.5,-1.5", "--goal", "4.5,-1.5",
                "--json", "--robot-radius", "0.1", "--inflation-radius", "0.3"])
    assert r.exit_code == 0, r.output
    doc = json.loads(r.stdout)
    assert set(doc) == KEYS
    assert doc["found"] is True and doc["reason"] is None
    assert isinstance(doc["cost"], float) and isinstance(doc["length_m"], float)
    assert isinstance(doc["expansions"], int) and isinstance(doc["time_ms"], float)
    wp = np.array(doc["waypoints"])
    assert wp.shape[1] == 2
    np.testing.assert_allclose(wp[0], [-0.45, -1.45])  # start cell centre
    np.testing.assert_allclose(wp[-1], [4.55, -1.45])  # goal cell centre
    # the only way through the wall is the gap at the top of the image = max y
    crossing = wp[np.argmin(np.abs(wp[:, 0] - (ORIGIN[0] + 30.5 * RES)))]
    assert crossing[1] > 1.5
    # same answer as the library on the same inflated map
    cm = inflate(load_map(yaml_path), 0.1, inflation_radius=0.3)
    lib = plan(cm, (-0.5, -1.5), (4.5, -1.5))
    assert doc["cost"] == pytest.approx(lib.cost, rel=1e-12)
    np.testing.assert_allclose(wp, lib.waypoints)


def test_inflation_options_change_the_cost(tmp_path):
    yaml_path = write_map(tmp_path)
    base = ["--map", str(yaml_path), "--start", "-0.5,-1.5", "--goal", "4.5,-1.5", "--json"]
    raw = json.loads(invoke([*base, "--no-inflation"]).stdout)
    inflated = json.loads(invoke([*base, "--robot-radius", "0.1"]).stdout)
    assert raw["found"] and inflated["found"]
    assert inflated["cost"] > raw["cost"]
    cheap = json.loads(invoke([*base, "--robot-radius", "0.1", "--cost-multiplier", "0"]).stdout)
    assert cheap["cost"] == pytest.approx(cheap["length_m"])


def test_no_path_exit_code_two(tmp_path):
    yaml_path = write_map(tmp_path)
    base = ["--map", str(yaml_path), "--start", "-0.5,-1.5", "--json", "--no-inflation"]
    r = invoke([*base, "--goal", f"{ORIGIN[0] + 30.5 * RES},0.0"])  # inside the wall
    assert r.exit_code == 2
    doc = json.loads(r.stdout)
    assert set(doc) == KEYS and doc["found"] is False and doc["reason"] == "goal_blocked"
    assert doc["waypoints"] == [] and doc["cost"] is None
    # a goal outside the map is bad input (issue 14): exit 1 and a message, not "no path"
    r = invoke([*base, "--goal", "99,0"])
    assert r.exit_code == 1 and r.stdout == "" and "--goal (99, 0) is outside the map" in r.stderr
    # a robot too wide for the 0.5 m gap: start and goal disconnected
    r = invoke(["--map", str(yaml_path), "--start", "-0.5,-1.5", "--goal", "4.5,-1.5",
                "--json", "--robot-radius", "0.55"])
    assert r.exit_code == 2 and json.loads(r.stdout)["reason"] == "disconnected"
    r = invoke(["--map", str(yaml_path), "--start", "-0.5,-1.5", "--goal", "4.5,-1.5",
                "--robot-radius", "0.55"])
    assert r.exit_code == 2 and "disconnected" in r.stdout


def test_allow_unknown(tmp_path):
    yaml_path = write_map(tmp_path)
    base = ["--map", str(yaml_path), "--start", "4.0,1.5", "--goal", "4.8,1.8", "--json",
            "--no-inflation"]
    r = invoke(base)
    assert r.exit_code == 2 and json.loads(r.stdout)["reason"] == "goal_blocked"
    r = invoke([*base, "--allow-unknown"])
    assert r.exit_code == 0 and json.loads(r.stdout)["found"]


def test_smooth_and_png(tmp_path):
    yaml_path = write_map(tmp_path)
    out = tmp_path / "plan.png"
    base = ["--map", str(yaml_path), "--start", "-0.5,-1.5", "--goal", "4.5,-1.5", "--json",
            "--robot-radius", "0.1"]
    raw = json.loads(invoke(base).stdout)
    r = invoke([*base, "--smooth", "--png", str(out), "--png-scale", "1"])
    assert r.exit_code == 0
    sm = json.loads(r.stdout)
    assert len(sm["waypoints"]) < len(raw["waypoints"])
    assert sm["length_m"] < raw["length_m"] and sm["cost"] <= raw["cost"] * (1 + 1e-9)
    pic = np.asarray(Image.open(out))
    assert pic.shape == (40, 60, 3)
    magenta = np.all(pic == (230, 0, 200), axis=2)
    assert magenta[:5, 30].any()  # the path crosses the wall in the gap at the image top
    assert math.isfinite(sm["time_ms"])


@pytest.mark.parametrize("args, needle", [
    (["--start", "1", "--goal", "4.5,-1.5"], "--start"),
    (["--start", "1,nan", "--goal", "4.5,-1.5"], "--start"),
    (["--start", "-0.5,-1.5", "--goal", "a,b"], "--goal"),
    (["--start", "-0.5,-1.5", "--goal", "4.5,-1.5", "--epsilon", "0.5"], "epsilon"),
    (["--start", "-0.5,-1.5", "--goal", "4.5,-1.5", "--robot-radius", "-1"], "--robot-radius"),
    (["--start", "-0.5,-1.5", "--goal", "4.5,-1.5", "--robot-radius", "wide"], "robot-radius"),
    (["--start", "-0.5,-1.5"], "goal"),
])
def test_bad_input_exit_code_one(tmp_path, args, needle):
    yaml_path = write_map(tmp_path)
    r = invoke(["--map", str(yaml_path), *args])
    assert r.exit_code == 1, r.output
    assert needle in r.output


def test_bad_map_file_exit_code_one(tmp_path):
    r = invoke(["--map", str(tmp_path / "missing.yaml"), "--start", "0,0", "--goal", "1,1"])
    assert r.exit_code == 1 and "missing.yaml" in r.output
    (tmp_path / "bad.yaml").write_text("image: nothere.pgm\nresolution: 0.05\n"
                                       "origin: [0, 0, 0]\nnegate: 0\n"
                                       "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    r = invoke(["--map", str(tmp_path / "bad.yaml"), "--start", "0,0", "--goal", "1,1"])
    assert r.exit_code == 1 and "nothere.pgm" in r.output
