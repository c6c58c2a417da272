"""Hostile and broken inputs end in a TravnavError naming file, field and value (issue 14)."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from travnav.costmap import load_map
from travnav.errors import ConfigError
from travnav.geometry.camera import PinholeCamera
from travnav.safe_load import MAX_DEPTH, load_json, load_yaml
from travnav.sim.scenario import load_scenario, scenario_path

REQ = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
BOMB = "a: &a [x,x,x,x,x,x,x,x,x]\n" + "".join(
    f"{n}: &{n} [{','.join(['*' + p] * 9)}]\n" for p, n in zip("abcdefgh", "bcdefghi", strict=True))


def _map(tmp_path: Path, yaml_text: str, pixels: np.ndarray | None = None) -> Path:
    if pixels is not None:
        Image.fromarray(pixels).save(tmp_path / "m.pgm")
    path = tmp_path / "m.yaml"
    path.write_text(yaml_text)
    return path


# --- bounded YAML ---------------------------------------------------------------------------

def test_yaml12_floats_as_map_server_reads_them() -> None:
    doc = load_yaml("a: 5e-2\nb: 1E3\nc: 7\nd: .5\ne: x5e2\n", "f.yaml")
    assert doc == {"a": 0.05, "b": 1000.0, "c": 7, "d": 0.5, "e": "x5e2"}
    assert isinstance(doc["c"], int)


def test_duplicate_keys_are_an_error() -> None:
    with pytest.raises(ConfigError, match=r"f\.yaml: not valid YAML at line 2.*duplicate key 'a'"):
        load_yaml("a: 1\na: 2\n", "f.yaml")


def test_alias_bomb_is_refused_quickly() -> None:
    with pytest.raises(ConfigError, match="aliases expand the document beyond"):
        load_yaml(BOMB, "bomb.yaml")
    # a few honest aliases are fine
    assert load_yaml("c: &c [1, 2]\nd: *c\n", "ok.yaml") == {"c": [1, 2], "d": [1, 2]}


def test_recursive_alias_and_deep_nesting() -> None:
    with pytest.raises(ConfigError, match="recursive alias"):
        load_yaml("&a [*a]", "r.yaml")
    with pytest.raises(ConfigError, match=f"nested deeper than {MAX_DEPTH}"):
        load_yaml("[" * 100_000, "deep.yaml")


def test_json_depth_is_bounded() -> None:
    with pytest.raises(ConfigError, match="nested deeper"):
        load_json("[" * 100_000 + "]" * 100_000, "x.jsonl")
    assert load_json('{"a": "[[[["}', "x") == {"a": "[[[["}
    with pytest.raises(ConfigError, match="NaN is not JSON"):
        load_json("[NaN]", "x")


# --- map YAML / image -----------------------------------------------------------------------

def test_resolution_5e_2_is_accepted(tmp_path) -> None:
    path = _map(tmp_path, "image: m.pgm\nresolution: 5e-2\norigin: [0, 0, 0]\n" + REQ,
                np.full((3, 4), 254, np.uint8))
    assert load_map(path).resolution == 0.05


@pytest.mark.parametrize("res", ["1e-9", "1e-300", "1000"])
def test_resolution_outside_the_cell_budget(tmp_path, res) -> None:
    path = _map(tmp_path, f"image: m.pgm\nresolution: {res}\norigin: [0, 0, 0]\n" + REQ,
                np.full((3, 4), 254, np.uint8))
    with pytest.raises(ConfigError, match=r"m\.yaml: field 'resolution': must be between") as e:
        load_map(path)
    assert e.value.value == float(res)


def test_huge_pgm_header_is_refused_before_pil(tmp_path) -> None:
    (tmp_path / "m.pgm").write_bytes(b"P5\n# a comment\n100000 100000\n255\n" + b"\0" * 16)
    path = _map(tmp_path, "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + REQ)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # PIL's DecompressionBombWarning must not appear
        with pytest.raises(ConfigError, match=r"m\.pgm: map image is 100000x100000 pixels"):
            load_map(path)


def test_huge_png_header_is_refused_before_pil(tmp_path) -> None:
    import struct
    import zlib

    ihdr = struct.pack(">IIBBBBB", 60000, 60000, 8, 0, 0, 0, 0)
    chunk = struct.pack(">I", 13) + b"IHDR" + ihdr + struct.pack(">I", zlib.crc32(b"IHDR" + ihdr))
    (tmp_path / "m.png").write_bytes(b"\x89PNG\r\n\x1a\n" + chunk)
    path = _map(tmp_path, "image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\n" + REQ)
    with pytest.raises(ConfigError, match="60000x60000 pixels"):
        load_map(path)


def test_truncated_pgm(tmp_path) -> None:
    (tmp_path / "m.pgm").write_bytes(b"P5\n40 30\n255\n" + b"\xfe" * 100)
    path = _map(tmp_path, "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + REQ)
    with pytest.raises(ConfigError, match="cannot read map image"):
        load_map(path)


def test_grey_lut_matches_rgb_path(tmp_path) -> None:
    """The lookup table gives the same occupancy for a grey image and its RGB copy."""
    rng = np.random.default_rng(0)
    grey = rng.integers(0, 256, (7, 9), dtype=np.uint8)
    Image.fromarray(grey).save(tmp_path / "g.pgm")
    Image.fromarray(np.stack([grey] * 3, axis=2)).save(tmp_path / "c.png")
    for mode in ("trinary", "scale", "raw"):
        a = _map(tmp_path, f"image: g.pgm\nmode: {mode}\nresolution: 0.05\norigin: [0,0,0]\n"
                 + REQ)
        ga = load_map(a, trinary_costmap=False).data.copy()
        b = _map(tmp_path, f"image: c.png\nmode: {mode}\nresolution: 0.05\norigin: [0,0,0]\n"
                 + REQ)
        assert np.array_equal(ga, load_map(b, trinary_costmap=False).data)


@pytest.mark.parametrize("reader", ["map", "scenario", "camera"])
def test_non_utf8_files_name_the_byte(tmp_path, reader) -> None:
    path = tmp_path / "bad.yaml"
    path.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(ConfigError, match=r"bad\.yaml: .*not UTF-8 text: byte 0xe9 at offset 9"):
        if reader == "map":
            load_map(path)
        elif reader == "scenario":
            load_scenario(path)
        else:
            PinholeCamera.from_camera_info_yaml(path)


@pytest.mark.parametrize("reader", ["map", "scenario", "camera"])
def test_readers_refuse_bombs_and_duplicates(tmp_path, reader) -> None:
    path = tmp_path / "x.yaml"
    load = {"map": load_map, "scenario": load_scenario,
            "camera": PinholeCamera.from_camera_info_yaml}[reader]
    for text, match in ((BOMB, "aliases expand"), ("a: 1\na: 2\n", "duplicate key"),
                        ("[" * 5000, "nested deeper")):
        path.write_text(text)
        with pytest.raises(ConfigError, match=match):
            load(path)


def test_directory_as_file(tmp_path) -> None:
    with pytest.raises(ConfigError, match="is a directory"):
        load_scenario(tmp_path)


def test_scenario_duplicate_key_in_a_shipped_file(tmp_path) -> None:
    text = scenario_path("hospital_ward").read_text()
    path = tmp_path / "dup.yaml"
    path.write_text(text + "\ninstruction: go\n")
    with pytest.raises(ConfigError, match="duplicate key 'instruction'"):
        load_scenario(path)


def test_pil_bomb_warning_never_prints(tmp_path, monkeypatch) -> None:
    """A map between PIL's warning limit and ours loads without PIL's DecompressionBombWarning
    (here with PIL's limit lowered so a 12 x 16 map crosses it)."""
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 150)
    path = _map(tmp_path, "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n" + REQ,
                np.full((12, 16), 254, np.uint8))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert load_map(path).data.shape == (12, 16)
    # beyond twice PIL's limit PIL refuses; that too is a ConfigError naming the file
    monkeypatch.setattr(Image, "MAX_IMAGE_PIXELS", 50)
    with pytest.raises(ConfigError, match=r"m\.pgm: map image too large"):
        load_map(path)


def test_fifos_and_devices_are_not_read(tmp_path) -> None:
    import os

    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    with pytest.raises(ConfigError, match="not a regular file"):
        load_scenario(fifo)  # would block forever on open()
    path = _map(tmp_path, "image: /dev/zero\nresolution: 0.05\norigin: [0, 0, 0]\n" + REQ)
    with pytest.raises(ConfigError, match=r"field 'image': is not a regular file"):
        load_map(path)
    with pytest.raises(ConfigError, match="not a regular file"):
        PinholeCamera.from_camera_info_yaml("/dev/zero")


def test_node_budget_stops_composition_early() -> None:
    """A long flat list is refused by its node count while composing (before it is built)."""
    from travnav.safe_load import MAX_EXPANDED_NODES

    with pytest.raises(ConfigError, match=f"more than {MAX_EXPANDED_NODES:,} nodes"):
        load_yaml("[" + "1," * (MAX_EXPANDED_NODES + 5) + "1]", "long.yaml")
    assert len(load_yaml("[" + "1," * 1000 + "1]", "ok.yaml")) == 1001
