"""Costmap2D conversions and map_server PGM/YAML reading and writing."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from travnav.costmap import (
    FREE_SPACE,
    INSCRIBED_INFLATED_OBSTACLE,
    LETHAL_OBSTACLE,
    MAX_NON_OBSTACLE,
    NO_INFORMATION,
    Costmap2D,
    load_map,
    save_map,
)
from travnav.errors import ConfigError, InputError


def test_nav2_cost_values() -> None:
    assert (FREE_SPACE, MAX_NON_OBSTACLE, INSCRIBED_INFLATED_OBSTACLE, LETHAL_OBSTACLE,
            NO_INFORMATION) == (0, 252, 253, 254, 255)


def test_world_map_conversions() -> None:
    cm = Costmap2D.filled(10, 5, 0.5, origin_x=-1.0, origin_y=2.0, value=0)
    assert cm.size_in_meters == (5.0, 2.5)
    assert cm.world_to_map(-1.0, 2.0) == (0, 0)
    assert cm.world_to_map(-0.51, 2.49) == (0, 0)
    assert cm.world_to_map(3.99, 4.49) == (9, 4)
    assert cm.world_to_map(4.0, 3.0) is None
    assert cm.world_to_map(-1.01, 3.0) is None
    assert cm.map_to_world(0, 0) == (-0.75, 2.25)
    assert cm.cost_at(100.0, 100.0) == NO_INFORMATION
    mx, my, inside = cm.world_to_map_array(np.array([[-1.0, 2.0], [3.99, 4.49], [4.0, 3.0]]))
    assert mx.tolist()[:2] == [0, 9] and my.tolist()[:2] == [0, 4]
    assert inside.tolist() == [True, True, False]


@pytest.mark.parametrize("kwargs", [
    {"data": np.zeros((3, 3), np.uint8), "resolution": 0.0},
    {"data": np.zeros((3, 3), np.uint8), "resolution": float("nan")},
    {"data": np.zeros((3, 3), np.int32), "resolution": 0.05},
    {"data": np.zeros((0, 3), np.uint8), "resolution": 0.05},
    {"data": np.zeros(3, np.uint8), "resolution": 0.05},
])
def test_costmap_rejects_bad_construction(kwargs: dict) -> None:
    with pytest.raises(InputError, match="Costmap2D"):
        Costmap2D(**kwargs)


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 30), st.integers(1, 30), st.integers(0, 2**32 - 1),
       st.sampled_from([0.05, 0.1, 0.025]), st.floats(-50, 50), st.floats(-50, 50))
def test_save_load_round_trip(tmp_path_factory, w, h, seed, res, ox, oy) -> None:
    rng = np.random.default_rng(seed)
    values = np.array([FREE_SPACE, LETHAL_OBSTACLE, NO_INFORMATION], np.uint8)
    data = rng.choice(values, size=(h, w))
    ox, oy = round(ox, 3), round(oy, 3)
    d = tmp_path_factory.mktemp("rt")
    save_map(Costmap2D(data, res, ox, oy), d / "map.yaml")
    back = load_map(d / "map.yaml")
    np.testing.assert_array_equal(back.data, data)
    assert back.resolution == pytest.approx(res)
    assert (back.origin_x, back.origin_y) == pytest.approx((ox, oy))
    # Writing what we read gives the same file, byte for byte.
    first = (d / "map.pgm").read_bytes()
    save_map(back, d / "again.yaml")
    assert (d / "again.pgm").read_bytes() == first


def _write(tmp_path, pixels: np.ndarray, yaml_text: str, name: str = "m.png"):
    Image.fromarray(pixels).save(tmp_path / name)
    (tmp_path / "m.yaml").write_text(yaml_text)
    return tmp_path / "m.yaml"


YAML = ("image: m.png\nresolution: 0.1\norigin: [1.0, -2.0, 0.0]\nnegate: {neg}\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: {mode}\n")


def test_trinary_reading_and_row_order(tmp_path) -> None:
    # Image row 0 is the top of the map (max y): a black pixel top-left is cell (0, H-1).
    px = np.full((3, 4), 254, np.uint8)
    px[0, 0] = 0
    px[2, 3] = 205
    cm = load_map(_write(tmp_path, px, YAML.format(neg=0, mode="trinary")))
    assert cm.data.shape == (3, 4)
    assert cm.data[2, 0] == LETHAL_OBSTACLE
    assert cm.data[0, 3] == NO_INFORMATION
    assert (cm.data == FREE_SPACE).sum() == 10
    assert (cm.origin_x, cm.origin_y, cm.resolution) == (1.0, -2.0, 0.1)


def test_negate_swaps_black_and_white(tmp_path) -> None:
    px = np.array([[0, 255]], np.uint8)
    cm = load_map(_write(tmp_path, px, YAML.format(neg=1, mode="trinary")))
    assert cm.data.tolist() == [[FREE_SPACE, LETHAL_OBSTACLE]]


def test_scale_mode_keeps_grey_levels_and_alpha_unknown(tmp_path) -> None:
    # occ = 1 - shade; occ between free (0.196) and occupied (0.65) scales to 0..100, then
    # the static layer maps occupancy o to o/100*254.
    grey = np.array([[0, 255, 128, 200]], np.uint8)
    rgba = np.zeros((1, 4, 4), np.uint8)
    rgba[..., :3] = grey[..., None]
    rgba[..., 3] = [255, 255, 255, 0]
    path = _write(tmp_path, rgba, YAML.format(neg=0, mode="scale"))
    # nav2's static layer default (trinary_costmap: true) keeps only free/lethal/unknown.
    assert load_map(path).data.tolist() == [[LETHAL_OBSTACLE, FREE_SPACE, FREE_SPACE,
                                             NO_INFORMATION]]
    cm = load_map(path, trinary_costmap=False)
    occ = 1 - 128 / 255
    expected = int(np.rint((occ - 0.196) / (0.65 - 0.196) * 100) / 100 * 254)
    assert cm.data.tolist() == [[LETHAL_OBSTACLE, FREE_SPACE, expected, NO_INFORMATION]]


def test_raw_mode(tmp_path) -> None:
    px = np.array([[0, 50, 100, 101, 255]], np.uint8)
    cm = load_map(_write(tmp_path, px, YAML.format(neg=0, mode="raw")), trinary_costmap=False)
    assert cm.data.tolist() == [[0, 127, 254, 255, 255]]


def test_trinary_with_alpha_averages_opacity_like_nav2(tmp_path) -> None:
    # nav2 map_io: shade = mean(R, G, B, opacity) in trinary mode. A transparent white pixel
    # is (255*3 + 0) / 4 = 191 -> occ 0.25: unknown; an opaque 205 grey (205*3 + 255) / 4 =
    # 217.5 -> occ 0.147: free.
    rgba = np.array([[[255, 255, 255, 0], [205, 205, 205, 255], [0, 0, 0, 255]]], np.uint8)
    cm = load_map(_write(tmp_path, rgba, YAML.format(neg=0, mode="trinary")))
    assert cm.data.tolist() == [[NO_INFORMATION, FREE_SPACE, LETHAL_OBSTACLE]]


def test_save_keeps_full_float_precision(tmp_path) -> None:
    cm = Costmap2D(np.zeros((2, 2), np.uint8), 0.0123456789, 512345.678, -4321.0987654321)
    save_map(cm, tmp_path / "m.yaml")
    back = load_map(tmp_path / "m.yaml")
    assert (back.resolution, back.origin_x, back.origin_y) == (cm.resolution, cm.origin_x,
                                                               cm.origin_y)


def test_reads_map_saver_pgm(tmp_path) -> None:
    header = b"P5\n# CREATOR: map_saver.cpp 0.100 m/pix\n3 2\n255\n"
    (tmp_path / "m.pgm").write_bytes(header + bytes([0, 205, 254, 254, 254, 0]))
    (tmp_path / "m.yaml").write_text(YAML.format(neg=0, mode="trinary").replace("m.png", "m.pgm"))
    cm = load_map(tmp_path / "m.yaml")
    assert cm.data.tolist() == [[0, 0, 254], [254, 255, 0]]
    save_map(cm, tmp_path / "out.yaml")
    assert (tmp_path / "out.pgm").read_bytes() == (tmp_path / "m.pgm").read_bytes()


def test_saved_yaml_keeps_unknown_unknown(tmp_path) -> None:
    cm = Costmap2D(np.array([[255, 0]], np.uint8), 0.05)
    save_map(cm, tmp_path / "m.yaml")
    assert "free_thresh: 0.196" in (tmp_path / "m.yaml").read_text()
    assert load_map(tmp_path / "m.yaml").data.tolist() == [[255, 0]]


REQ = "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"


@pytest.mark.parametrize(("text", "field"), [
    ("resolution: 0.05\norigin: [0, 0, 0]\n" + REQ, "image"),
    ("image: m.png\norigin: [0, 0, 0]\n" + REQ, "resolution"),
    ("image: m.png\nresolution: -1\norigin: [0, 0, 0]\n" + REQ, "resolution"),
    ("image: m.png\nresolution: abc\norigin: [0, 0, 0]\n" + REQ, "resolution"),
    ("image: m.png\nresolution: 0.05\norigin: [0, 0]\n" + REQ, "origin"),
    ("image: m.png\nresolution: 0.05\norigin: [0, 0, 0.5]\n" + REQ, "origin"),
    ("image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\nmode: fancy\n" + REQ, "mode"),
    ("image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\n"
     "negate: 2\noccupied_thresh: 0.65\nfree_thresh: 0.196\n", "negate"),
    ("image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\n"
     "occupied_thresh: 0.65\nfree_thresh: 0.196\n", "negate"),
    ("image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\nfree_thresh: 0.1\n",
     "occupied_thresh"),
    ("image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.6\n",
     "free_thresh"),
    ("image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\n"
     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.9\n", "free_thresh"),
    ("image: nothere.png\nresolution: 0.05\norigin: [0, 0, 0]\n" + REQ, "image"),
])
def test_malformed_yaml_names_file_and_field(tmp_path, text: str, field: str) -> None:
    Image.fromarray(np.zeros((2, 2), np.uint8)).save(tmp_path / "m.png")
    path = tmp_path / "m.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        load_map(path)
    assert info.value.field == field
    assert str(path) in str(info.value) and field in str(info.value)


def test_oversized_map_is_refused_before_reading_its_pixels(tmp_path, monkeypatch) -> None:
    from travnav.costmap import map_io

    monkeypatch.setattr(map_io, "MAX_MAP_CELLS", 10)
    path = _write(tmp_path, np.zeros((3, 4), np.uint8), YAML.format(neg=0, mode="trinary"))
    with pytest.raises(ConfigError, match="map image is 4x3 pixels, more than 10 cells"):
        load_map(path)


def test_not_yaml_and_not_an_image(tmp_path) -> None:
    (tmp_path / "m.yaml").write_text("image: [unclosed\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        load_map(tmp_path / "m.yaml")
    (tmp_path / "m.png").write_bytes(b"not a png")
    (tmp_path / "m.yaml").write_text("image: m.png\nresolution: 0.05\norigin: [0, 0, 0]\n" + REQ)
    with pytest.raises(ConfigError, match="cannot read map image"):
        load_map(tmp_path / "m.yaml")


def test_library_sizes_are_checked_before_any_allocation() -> None:
    """Issue 14's contracts below the CLI: a cell size from 1e-4 to 1e3 m, a far or
    non-finite point is off the map (not an OverflowError), radii beyond the map's diagonal
    are clipped to it (the same costs; 1e9 m would ask for an exabyte kernel), a NaN radius is
    an InputError; CostmapConfig refuses positional arguments as a ConfigError."""
    from travnav.costmap import CostmapConfig, LayeredCostmap, inflate
    from travnav.planning import plan

    free = np.zeros((10, 10), np.uint8)
    for res in (1e-300, 1e-5, 1e4, float("nan")):
        with pytest.raises(InputError, match="resolution"):
            Costmap2D(free, res)
    cm = Costmap2D(free.copy(), 0.1)
    assert cm.world_to_map(1e308, 0.0) is None and cm.world_to_map(float("inf"), 0.0) is None
    assert plan(cm, (1e308, 0.0), (0.5, 0.5)).reason == "start_outside_map"
    cm.data[5, 5] = 254
    huge = inflate(cm, 1e9)  # every cell within the robot's radius of the obstacle
    assert (huge.data >= INSCRIBED_INFLATED_OBSTACLE).all()
    np.testing.assert_array_equal(huge.data, inflate(cm, 1.5).data)  # the diagonal: 1.41 m
    wide = inflate(cm, 0.2, inflation_radius=1e9)  # clipped: the whole map inflated
    assert (wide.data > 0).all() and wide.data[5, 5] == 254
    np.testing.assert_array_equal(wide.data, inflate(cm, 0.2, inflation_radius=1.5).data)
    with pytest.raises(InputError, match="robot_radius"):
        inflate(cm, float("nan"))
    lc = LayeredCostmap(cm, CostmapConfig(robot_radius=1e9, inflation_radius=1e9))
    lc.update(np.array([0.5, 0.5, 0.3]), np.zeros((0, 3)), np.zeros(0, bool))
    assert (lc.costmap.data >= INSCRIBED_INFLATED_OBSTACLE).all()
    with pytest.raises(ConfigError, match="keyword"):
        CostmapConfig(1)  # type: ignore[misc]
