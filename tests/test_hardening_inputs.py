"""Issue 14, second half: instruction/JSONL input, config contracts, scenario bounds and
``plan``'s exit code for a start/goal outside the map. Every bad input is a TravnavError
naming file/field/position, never a traceback, invalid JSON or a split landmark."""

from __future__ import annotations

import json
import unicodedata
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from travnav.cli import app
from travnav.errors import InputError, TravnavError
from travnav.instruction import check_text, parse_instruction

runner = CliRunner()

# ---------------------------------------------------------------- 1. instruction / JSONL


def test_deeply_nested_jsonl_line_is_an_error_naming_file_and_line(tmp_path: Path) -> None:
    f = tmp_path / "deep.jsonl"
    f.write_text('{"text": "go to the door"}\n' + "[" * 100_000 + "]" * 100_000 + "\n")
    r = runner.invoke(app, ["parse", "--jsonl", str(f)])
    assert r.exit_code == 1
    assert "deep.jsonl" in r.output and "line 2" in r.output and "nested deeper" in r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)
    assert "go to the door" not in r.output  # nothing printed before the error


def test_non_utf8_jsonl_and_argv_are_clear_errors(tmp_path: Path) -> None:
    f = tmp_path / "latin1.jsonl"
    f.write_bytes(b'{"text": "go"}\n{"text": "pass the caf\xe9 curtain"}\n')
    r = runner.invoke(app, ["parse", "--jsonl", str(f)])
    assert r.exit_code == 1 and "latin1.jsonl" in r.output and "not UTF-8" in r.output
    assert "line 2" in r.output and "0xe9" in r.output
    # argv bytes b"\xff" arrive as "\udcff" (surrogateescape): an error, never printed
    r = runner.invoke(app, ["parse", "--json", "go to the door \udcff"])
    assert r.exit_code == 1 and "not UTF-8" in r.output and "0xff" in r.output
    assert "\udcff" not in r.output and "{" not in r.output
    # a lone surrogate escape in JSON is the same: no invalid JSON out
    g = tmp_path / "sur.jsonl"
    g.write_text('{"text": "go \\ud800 now"}\n')
    r = runner.invoke(app, ["parse", "--jsonl", str(g)])
    assert r.exit_code == 1 and "line 1" in r.output and "surrogate" in r.output


def test_jsonl_control_character_names_line_and_position(tmp_path: Path) -> None:
    f = tmp_path / "ctl.jsonl"
    f.write_text('{"text": "go"}\n\n{"text": "pass the cur\\u0000tain"}\n')
    r = runner.invoke(app, ["parse", "--jsonl", str(f)])
    assert r.exit_code == 1
    assert "ctl.jsonl: line 3" in r.output and "U+0000" in r.output and "position 12" in r.output
    for bad in ("[1]", '{"text": 3}', "not json"):
        f.write_text(bad + "\n")
        r = runner.invoke(app, ["parse", "--jsonl", str(f)])
        assert r.exit_code == 1 and "line 1" in r.output, (bad, r.output)


@pytest.mark.parametrize("ch", ["\x00", "\x07", "\x1b", "\x7f", "\x9b", "\u200b", "\u00ad",
                                "\ufeff"])
def test_control_character_inside_a_word_is_refused_not_split(ch: str) -> None:
    text = f"go through the cur{ch}tain to the door"
    with pytest.raises(InputError, match=r"position 18"):
        parse_instruction(text)
    r = runner.invoke(app, ["parse", "--json", text])
    assert r.exit_code == 1 and "position 18" in r.output and '"tain"' not in r.output


def test_tab_and_newline_become_spaces_and_keep_spans() -> None:
    res = parse_instruction("walk through the\tcurtain\r\nto the door")
    assert res.text == "walk through the curtain  to the door"
    (lm,) = res.landmarks
    assert (lm.name, lm.traversable) == ("curtain", True)
    assert lm.span is not None and res.text[lm.span[0]:lm.span[1]] == "curtain"
    r = runner.invoke(app, ["parse", "--json", "walk through the\tcurtain\nto the door"])
    assert r.exit_code == 0 and json.loads(r.output)["goal"] == "door"


@pytest.mark.parametrize("value", [None, 3, b"go to the door", ["go"], 1.5])
def test_parse_instruction_non_str_is_an_input_error(value: object) -> None:
    with pytest.raises(InputError, match="must be a string"):
        parse_instruction(value)  # type: ignore[arg-type]
    from travnav.instruction.rules import RulesParser

    with pytest.raises(TravnavError):
        RulesParser().parse(value)  # type: ignore[arg-type]


def test_openai_backend_checks_before_any_request() -> None:
    from travnav.instruction.openai_backend import OpenAIParser

    p = OpenAIParser(model="m", base_url="http://127.0.0.1:9/v1", timeout=0.1)
    with pytest.raises(InputError, match=r"U\+0007"):
        p.parse("pass the cur\x07tain")


_REFUSED = ("Cc", "Cf", "Cs")


def _reference_check(text: str) -> str | None:
    """Independent reference: the cleaned text, or None when it must be refused."""
    out = []
    for ch in text:
        if ch in "\t\n\x0b\x0c\r\x85\u2028\u2029":
            out.append(" ")
        elif unicodedata.category(ch) in _REFUSED:
            return None
        else:
            out.append(ch)
    return "".join(out)


@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.text(alphabet=st.characters(exclude_categories=()), max_size=60))  # surrogates too
def test_check_text_matches_the_category_reference(text: str) -> None:
    want = _reference_check(text)
    if want is None:
        with pytest.raises(InputError, match="position"):
            check_text(text)
    else:
        assert check_text(text) == want


_WORD = st.text(alphabet="abcdefghijklmnopqrstuvwxyz", min_size=2, max_size=8)
_CTRL = st.characters(categories=["Cc", "Cf"]).filter(
    lambda c: c not in "\t\n\x0b\x0c\r\x85\u2028\u2029")


@settings(max_examples=150, deadline=None, derandomize=True)
@given(_WORD, _WORD, _CTRL)
def test_a_control_character_never_yields_a_traversable_fragment(a: str, b: str,
                                                                 c: str) -> None:
    """Safety: a word broken by a control character never becomes landmarks."""
    with pytest.raises(InputError):
        parse_instruction(f"go through the {a}{c}{b} and stop")


@settings(max_examples=150, deadline=None, derandomize=True)
@given(st.binary(max_size=300))
def test_fuzz_jsonl_reader(data: bytes) -> None:
    import tempfile

    from travnav.cli.parse import _read_jsonl

    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "f.jsonl"
        f.write_bytes(data)
        try:
            rows = _read_jsonl(f)
        except TravnavError as e:
            assert str(e)
            return
    for k, obj in rows:
        assert k >= 1 and isinstance(obj["text"], str)
        json.dumps(obj, ensure_ascii=False).encode("utf-8")  # writable as UTF-8


# ---------------------------------------------------------------- 2. contracts


@pytest.mark.parametrize(("kwargs", "field"), [
    ({"robot_radius": -1}, "robot_radius"),
    ({"robot_radius": float("nan")}, "robot_radius"),
    ({"inflation_radius": float("inf")}, "inflation_radius"),
    ({"robot_radius": "wide"}, "robot_radius"),
    ({"no_such_field": 1}, "no_such_field"),
    ({"obstacle_max_range": float("nan")}, "obstacle_max_range"),
    ({"obstacle_min_range": 3.0}, "obstacle_max_range"),
    ({"min_obstacle_height": 3.0}, "max_obstacle_height"),
    ({"evidence_clear": 0.0, "evidence_keep": 0.0}, "evidence_clear"),
])
def test_costmap_config_raises_config_error_naming_field(kwargs: dict, field: str) -> None:
    from travnav.costmap import CostmapConfig
    from travnav.errors import ConfigError

    with pytest.raises(ConfigError) as info:
        CostmapConfig(**kwargs)
    assert info.value.field == field and f"field {field!r}" in str(info.value)
    with pytest.raises(ConfigError, match=field):
        CostmapConfig.model_validate(kwargs)
    assert isinstance(info.value, ValueError)  # callers catching ValueError still do


def test_costmap_config_still_accepts_good_values() -> None:
    from travnav.costmap import CostmapConfig

    c = CostmapConfig(robot_radius=0.3, inflation_radius=0.6, raytrace_max_range=float("inf"))
    assert (c.robot_radius, c.raytrace_max_range) == (0.3, float("inf"))
    assert CostmapConfig() == CostmapConfig.model_validate({})


def test_ros_parameters_name_the_costmap_field() -> None:
    from travnav.errors import ConfigError
    from travnav.ros.params import from_flat

    with pytest.raises(ConfigError, match=r"costmap\.robot_radius") as info:
        from_flat({"costmap.robot_radius": -1.0})
    assert info.value.value == -1.0


def _scenario(name: str = "lab_curtain_1") -> dict:
    import yaml

    from travnav.sim.scenario import scenario_path

    return yaml.safe_load(scenario_path(name).read_text())


def _config_error(data: dict):
    from travnav.errors import ConfigError
    from travnav.sim.scenario import parse_scenario

    with pytest.raises(ConfigError) as info:
        parse_scenario(data, "s.yaml")
    return info.value


@pytest.mark.parametrize("name", ["obstacle_max_range", "raytrace_max_range"])
def test_scenario_costmap_range_below_lidar_min_range(name: str) -> None:
    d = _scenario()
    d.setdefault("sensors", {}).setdefault("lidar", {})["min_range"] = 0.2
    d.setdefault("costmap", {})[name] = 0.1
    e = _config_error(d)
    assert e.field == f"costmap.{name}" and e.value == 0.1 and "min_range" in str(e)


# A detector returning None: already an InputError ("returned NoneType"), asserted in
# tests/test_navigator.py.


# ---------------------------------------------------------------- 3. scenario bounds


@pytest.mark.parametrize(("field", "value"), [("fx", 1e-9), ("fy", 1e9), ("fx", 0.5),
                                              ("fy", 100_001.0)])
def test_camera_focal_length_bounds(field: str, value: float) -> None:
    d = _scenario()
    d["sensors"]["camera"][field] = value
    e = _config_error(d)
    assert e.field == f"sensors.camera.{field}" and e.value == value and "focal" in str(e)


def test_camera_image_size_bound() -> None:
    from travnav.sim.scenario import MAX_IMAGE_PX, parse_scenario

    d = _scenario()
    cam = d["sensors"]["camera"]
    cam.update(width=4096, cx=2047.5)
    e = _config_error(d)
    assert e.field == "sensors.camera.width" and e.value == 4096
    cam.update(width=MAX_IMAGE_PX, height=MAX_IMAGE_PX, cx=1023.5, cy=1023.5, fx=1e5, fy=1.0)
    sc = parse_scenario(d, "s.yaml")  # the limits themselves are accepted
    assert sc.sensors.camera.width == MAX_IMAGE_PX


def _box(x: float, y: float, length: float = 0.4, yaw: float = 0.0) -> dict:
    return {"name": "crate", "pose": {"x": x, "y": y, "yaw": yaw},
            "size": {"l": length, "w": 0.4, "h": 0.5}}


@pytest.mark.parametrize(("obj", "word"), [
    (_box(50.0, 2.0), "lies outside"),        # wholly outside the 7 x 5 m room
    (_box(-3.0, -3.0), "lies outside"),
    (_box(6.9, 1.0), "extends beyond"),       # through the east wall
    (_box(3.5, 4.9, length=0.4, yaw=0.8), "extends beyond"),  # rotated corner pokes out
])
def test_object_outside_the_room_names_objects_index(obj: dict, word: str) -> None:
    d = _scenario()
    d["objects"] = [*d.get("objects", []), obj]
    i = len(d["objects"]) - 1
    e = _config_error(d)
    assert e.field == f"objects[{i}]" and word in str(e) and "crate" in str(e)


def test_interior_wall_outside_the_room() -> None:
    from travnav.sim.scenario import parse_scenario

    d = _scenario()
    d["world"]["walls"] = [{"start": [3.0, -0.1], "end": [3.0, 1.0]}]  # into the wall: fine
    assert len(parse_scenario(d, "s.yaml").world.walls) == 1
    d["world"]["walls"] = [{"start": [3.0, 1.0], "end": [3.0, 1.5]},
                           {"start": [3.0, 1.0], "end": [3.0, 9.0]}]
    e = _config_error(d)
    assert e.field == "world.walls[1]" and "extends beyond" in str(e)


def test_generated_map_resolution_at_most_one_metre() -> None:
    from travnav.sim.scenario import parse_scenario

    d = _scenario()
    d["map"] = {"resolution": 10.0}
    e = _config_error(d)
    assert e.field == "map.resolution" and e.value == 10.0
    d["map"] = {"resolution": 1.0}
    assert parse_scenario(d, "s.yaml").map.resolution == 1.0


def _write_map(folder: Path, origin: tuple[float, float], size: tuple[int, int],
               res: float = 0.1) -> str:
    w, h = size
    (folder / "m.pgm").write_bytes(b"P5 %d %d 255\n" % (w, h) + bytes([254]) * (w * h))
    (folder / "m.yaml").write_text(
        f"image: m.pgm\nresolution: {res}\norigin: [{origin[0]}, {origin[1]}, 0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    return "m.yaml"


def test_map_file_of_another_world_is_an_error_and_partial_cover_warns(tmp_path: Path) -> None:
    import warnings

    from travnav.errors import TravnavWarning
    from travnav.sim.scenario import parse_scenario

    d = _scenario()  # room 7 x 5 m
    src = str(tmp_path / "s.yaml")
    d["map"] = {"file": _write_map(tmp_path, (100.0, 100.0), (80, 60))}
    with pytest.raises(TravnavError, match="does not overlap the room") as info:
        parse_scenario(d, src)
    assert getattr(info.value, "field", None) == "map.file"
    _write_map(tmp_path, (-0.5, -0.5), (40, 60))  # x up to 3.5 m of 7
    with pytest.warns(TravnavWarning, match=r"map\.file.*not all of the room"):
        parse_scenario(d, src)
    _write_map(tmp_path, (-0.5, -0.5), (80, 60))  # covers [-0.5, 7.5] x [-0.5, 5.5]
    with warnings.catch_warnings():
        warnings.simplefilter("error", TravnavWarning)
        assert parse_scenario(d, src).map.file == "m.yaml"


def test_lidar_noise_above_the_measured_threshold_warns() -> None:
    """Above LIDAR_NOISE_WARN_STD (benchmarks/lidar_noise.py measures it) a warning, at it
    none."""
    import warnings

    from travnav.errors import TravnavWarning
    from travnav.sim.scenario import LIDAR_NOISE_WARN_STD, parse_scenario

    d = _scenario()
    d["sensors"]["lidar"]["noise_std"] = 0.05
    with pytest.warns(TravnavWarning, match=r"noise_std.*0\.05"):
        parse_scenario(d, "s.yaml")
    d["sensors"]["lidar"]["noise_std"] = LIDAR_NOISE_WARN_STD
    with warnings.catch_warnings():
        warnings.simplefilter("error", TravnavWarning)
        parse_scenario(d, "s.yaml")


def test_run_shows_a_scenario_warning_once(tmp_path: Path) -> None:
    import yaml

    d = _scenario()
    d["sensors"]["lidar"]["noise_std"] = 0.05
    f = tmp_path / "noisy.yaml"
    f.write_text(yaml.safe_dump(d))
    r = runner.invoke(app, ["run", str(f), "--max-steps", "1", "--out", str(tmp_path / "o")])
    assert r.exit_code == 0, r.output
    assert r.output.count("travnav run: warning:") == 1
    assert "sensors.lidar.noise_std" in r.output


# ---------------------------------------------------------------- 4. plan: outside the map


@pytest.mark.parametrize(("option", "point"), [("--start", "-50,0"), ("--goal", "0,40"),
                                               ("--start", "3.01,0")])  # just past the east edge
def test_plan_start_or_goal_outside_the_map_is_bad_input(tmp_path: Path, option: str,
                                                         point: str) -> None:
    _write_map(tmp_path, (-1.0, -1.0), (40, 30))  # covers [-1, 3] x [-1, 2] m
    args = {"--start": "0,0", "--goal": "2,1", option: point}
    import typer

    # with a single registered command typer runs it without its name; with several, by name
    prefix = ["plan"] if isinstance(typer.main.get_command(app), typer.main.TyperGroup) else []
    r = CliRunner().invoke(app, [*prefix, "--map", str(tmp_path / "m.yaml"), "--json",
                                 "--no-inflation", *[x for kv in args.items() for x in kv]])
    assert r.exit_code == 1, r.output
    assert f"{option} (" in r.stderr and "outside the map" in r.stderr and "[-1, 3]" in r.stderr
    assert r.stdout == ""
    ok = CliRunner().invoke(app, [*prefix, "--map", str(tmp_path / "m.yaml"), "--json",
                                  "--no-inflation", "--start", "0,0", "--goal", "2,1"])
    assert ok.exit_code == 0 and json.loads(ok.stdout)["found"] is True


def test_scenario_instruction_with_a_control_character_is_refused_at_load(tmp_path: Path) -> None:
    from travnav.errors import ConfigError
    from travnav.sim.scenario import load_scenario

    text = (tmp_path / "s.yaml")
    from travnav.sim.scenario import scenario_path

    base = scenario_path("lab_curtain_1")
    lines = [ln for ln in base.read_text().splitlines() if not ln.startswith("instruction:")]
    for esc, word in (("\\a", r"U\+0007"), ("\\udcff", "unicode|0xff")):  # pydantic: no str
        text.write_text("\n".join(lines) + f'\ninstruction: "go through the cur{esc}tain"\n')
        with pytest.raises(ConfigError, match=word) as info:
            load_scenario(text)
        assert info.value.field == "instruction"
