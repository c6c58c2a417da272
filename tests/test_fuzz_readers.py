"""Fuzz every reader issue 14 hardened (map YAML + PGM/PNG, scenario, camera_info, bounded
YAML/JSON, the ROS 2 params file) with hypothesis: random bytes, truncations and mutated
valid files. The only outcomes allowed are a result or a TravnavError with a message, each
case within hypothesis's deadline (the time bound). CASES below is the number of cases run
(the README quotes it)."""

from __future__ import annotations

import io
import os
import tempfile
import warnings
from datetime import timedelta
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from travnav.costmap import load_map
from travnav.errors import TravnavError
from travnav.geometry.camera import PinholeCamera
from travnav.safe_load import load_json, load_yaml
from travnav.sim.scenario import load_scenario, scenario_path

DATA = Path(__file__).parent / "data"
SCENARIO = scenario_path("hospital_ward").read_bytes()
CAMERA = (DATA / "camera_info.yaml").read_bytes()
MAP_YAML = (b"image: m.pgm\nmode: trinary\nresolution: 0.05\norigin: [-1.0, -2.0, 0]\n"
            b"negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
_img = np.full((12, 16), 254, np.uint8)
_img[3:9, 5] = 0
_img[:2, 12:] = 205
_buf = io.BytesIO()
Image.fromarray(_img).save(_buf, format="PPM")
PGM = _buf.getvalue()
_buf = io.BytesIO()
Image.fromarray(_img).save(_buf, format="PNG")
PNG = _buf.getvalue()

#: Cases per test and in all; hypothesis may stop early only when it runs out of inputs.
N = int(os.environ.get("TRAVNAV_FUZZ_CASES", "200"))
CASES = {"yaml_text": N, "json_text": N, "map_yaml": N, "map_image": N, "scenario": N,
         "camera_info": N, "scenario_values": N, "camera_values": N, "map_values": N,
         "ros_params": N, "plan_options": int(os.environ.get("TRAVNAV_FUZZ_PLAN", "60"))}
FUZZ = settings(max_examples=N, deadline=timedelta(seconds=3), derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


@st.composite
def mutated(draw: st.DrawFn, valid: bytes) -> bytes:
    """``valid`` with a few byte flips, insertions, deletions or a truncation; or random bytes."""
    kind = draw(st.sampled_from(["flip", "insert", "delete", "truncate", "splice", "random"]))
    data = bytearray(valid)
    if kind == "random":
        return draw(st.binary(max_size=400))
    if kind == "truncate":
        return bytes(data[:draw(st.integers(0, len(data)))])
    for _ in range(draw(st.integers(1, 6))):
        i = draw(st.integers(0, max(len(data) - 1, 0)))
        if kind == "flip" and data:
            data[i] = draw(st.integers(0, 255))
        elif kind == "insert":
            data[i:i] = draw(st.sampled_from([b"&a", b"*a", b"[", b"{", b":", b"\n", b"- ",
                                              b"1e999", b"-1", b"nan", b"\xff", b"\x00", b"0",
                                              b"!!python/object:os.system", b"<<: *a", b"~",
                                              b"99999999999", b"5e-2"]))
        elif kind == "delete" and data:
            del data[i:i + draw(st.integers(1, 8))]
        elif kind == "splice":
            j = draw(st.integers(0, max(len(data) - 1, 0)))
            data[i:i] = data[j:j + draw(st.integers(1, 40))]
    return bytes(data)


def _allowed(fn, *args):
    """Run ``fn``: a result or a TravnavError with a message; anything else fails the test,
    and so does a RuntimeWarning (numpy overflow, PIL's DecompressionBombWarning), which a user
    would see as noise on stderr."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)
            return fn(*args)
    except TravnavError as exc:
        assert str(exc).strip()
        return None


@FUZZ
@given(st.one_of(st.text(max_size=300), mutated(SCENARIO).map(
    lambda b: b.decode("utf-8", "replace"))))
def test_fuzz_yaml_text(text: str) -> None:
    _allowed(load_yaml, text, "f.yaml")


@FUZZ
@given(st.one_of(st.text(alphabet='[]{}",:0123456789.eE-+ ntrufalsNI\\', max_size=300),
                 st.recursive(st.none() | st.booleans() | st.integers() | st.text(max_size=5),
                              lambda c: st.lists(c) | st.dictionaries(st.text(max_size=3), c),
                              max_leaves=20).map(repr)))
def test_fuzz_json_text(text: str) -> None:
    _allowed(load_json, text, "x.json")


@FUZZ
@given(mutated(MAP_YAML))
def test_fuzz_map_yaml(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "m.pgm").write_bytes(PGM)
        (Path(d) / "m.yaml").write_bytes(data)
        cm = _allowed(load_map, Path(d) / "m.yaml")
        if cm is not None:
            assert cm.data.shape == (12, 16)


@FUZZ
@given(st.sampled_from([PGM, PNG]).flatmap(mutated),
       st.sampled_from(["trinary", "scale", "raw"]))
def test_fuzz_map_image(data: bytes, mode: str) -> None:
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "m.pgm").write_bytes(data)
        (Path(d) / "m.yaml").write_bytes(MAP_YAML.replace(b"trinary", mode.encode()))
        cm = _allowed(load_map, Path(d) / "m.yaml")
        if cm is not None:
            assert cm.data.dtype == np.uint8 and cm.data.size <= 10_000_000


@FUZZ
@given(mutated(SCENARIO))
def test_fuzz_scenario(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "s.yaml").write_bytes(data)
        _allowed(load_scenario, Path(d) / "s.yaml")


@FUZZ
@given(mutated(CAMERA), st.booleans())
def test_fuzz_camera_info(data: bytes, rectified: bool) -> None:
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "c.yaml").write_bytes(data)
        _allowed(lambda p: PinholeCamera.from_camera_info_yaml(p, rectified=rectified),
                 Path(d) / "c.yaml")


# --- structure-aware: valid files with one to three values replaced ---------------------------

ODD_VALUES = st.one_of(
    st.sampled_from([None, True, 0, -1, 1e-300, 1e-9, 1e9, 1e308, -1e308, float("nan"),
                     float("inf"), "", "x", [], {}, [1, 2], {"a": 1}, 2**70, 4097, 5e-2])
    | st.floats() | st.integers() | st.text(max_size=8))


def _leaves(doc: object, path: tuple = ()) -> list[tuple]:
    if isinstance(doc, dict):
        return [path] + [p for k, v in doc.items() for p in _leaves(v, (*path, k))]
    if isinstance(doc, list):
        return [path] + [p for i, v in enumerate(doc) for p in _leaves(v, (*path, i))]
    return [path]


@st.composite
def value_mutated(draw: st.DrawFn, valid: bytes) -> bytes:
    import copy

    import yaml

    doc = copy.deepcopy(yaml.safe_load(valid))
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(_leaves(doc)))
        if not path:
            continue
        parent = doc
        for k in path[:-1]:
            parent = parent[k]
        parent[path[-1]] = copy.deepcopy(draw(ODD_VALUES))
    return yaml.safe_dump(doc, allow_unicode=True).encode()


@FUZZ
@given(value_mutated(SCENARIO))
def test_fuzz_scenario_values(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "s.yaml").write_bytes(data)
        _allowed(load_scenario, Path(d) / "s.yaml")


@FUZZ
@given(value_mutated(CAMERA), st.booleans())
def test_fuzz_camera_values(data: bytes, rectified: bool) -> None:
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "c.yaml").write_bytes(data)
        _allowed(lambda p: PinholeCamera.from_camera_info_yaml(p, rectified=rectified),
                 Path(d) / "c.yaml")


@FUZZ
@given(value_mutated(MAP_YAML))
def test_fuzz_map_values(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "m.pgm").write_bytes(PGM)
        (Path(d) / "m.yaml").write_bytes(data)
        _allowed(load_map, Path(d) / "m.yaml")


ROS_PARAMS = (b"travnav:\n  ros__parameters:\n    detector: topic\n    slop_s: 0.05\n"
              b"    goal: [2.0, 1.5]\n    avoid: [person, chair]\n"
              b"    static_transforms: ['base_link laser 0.1 0 0.2 0 0 0']\n"
              b"    costmap:\n      robot_radius: 0.3\n      plugins: [static_layer]\n")


@FUZZ
@given(mutated(ROS_PARAMS))
def test_fuzz_ros_params(data: bytes) -> None:
    """``travnav ros --params``: the file and the parameters it gives (NodeParams)."""
    from travnav.ros.params import from_flat, read_params_yaml

    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "p.yaml").write_bytes(data)
        flat = _allowed(read_params_yaml, Path(d) / "p.yaml")
        if flat is not None:
            _allowed(from_flat, flat, "p.yaml")


def test_case_count() -> None:
    """The README's figure: the sum of the cases above."""
    assert sum(CASES.values()) == 10 * N + CASES["plan_options"]


# --- plan's numeric options: exit 0/1/2 with a message, never a traceback -------------------

_NUM = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**12, 10**12),
                 st.sampled_from([0, 1e-300, 1e9, 1e308, -1.0, 1000.0])).map(str)


PLAN_CASES = int(os.environ.get("TRAVNAV_FUZZ_PLAN", "60"))


@settings(max_examples=PLAN_CASES, deadline=timedelta(seconds=5), derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.sampled_from(["--robot-radius", "--inflation-radius",
                                           "--cost-scaling-factor", "--goal-tolerance",
                                           "--epsilon", "--cost-multiplier"]), _NUM),
                max_size=3),
       _NUM, _NUM)
def test_fuzz_plan_options(opts: list[tuple[str, str]], sx: str, gy: str) -> None:
    from typer.testing import CliRunner

    from travnav.cli import app

    with tempfile.TemporaryDirectory() as d:
        (Path(d) / "m.pgm").write_bytes(PGM)
        (Path(d) / "m.yaml").write_bytes(MAP_YAML)
        args = ["plan", "--map", str(Path(d) / "m.yaml"), "--start", f"{sx},-1.7",
                "--goal", f"-0.2,{gy}", "--json"]
        for k, v in opts:
            args += [k, v]
        r = CliRunner().invoke(app, args)
        assert r.exit_code in (0, 1, 2), r.output
        assert r.exception is None or isinstance(r.exception, SystemExit), repr(r.exception)
        if r.exit_code == 1:
            assert "error" in r.output.lower()
