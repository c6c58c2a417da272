"""PinholeCamera: loading ROS camera_info (YAML and message-like dicts) and validation."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import yaml

from travnav.errors import ConfigError
from travnav.geometry import PinholeCamera

DATA = Path(__file__).parent / "data"
YAML_PATH = DATA / "camera_info.yaml"


def _yaml_dict() -> dict:
    return yaml.safe_load(YAML_PATH.read_text())


def _write(tmp_path: Path, data: object, name: str = "cam.yaml") -> Path:
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return path


def test_from_yaml_reads_every_intrinsic() -> None:
    cam = PinholeCamera.from_camera_info_yaml(YAML_PATH)
    assert (cam.width, cam.height) == (640, 480)
    assert (cam.fx, cam.fy, cam.cx, cam.cy, cam.skew) == (525.5, 523.1, 319.2, 241.7, 0.0)
    assert cam.distortion_model == "plumb_bob"
    assert cam.D == (-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0)
    np.testing.assert_array_equal(cam.K, [[525.5, 0, 319.2], [0, 523.1, 241.7], [0, 0, 1]])


def test_from_yaml_equidistant() -> None:
    cam = PinholeCamera.from_camera_info_yaml(DATA / "camera_info_equidistant.yaml")
    assert cam.distortion_model == "equidistant"
    assert cam.D == (0.021, -0.0065, 0.0011, -0.0002)


def test_rectified_uses_projection_matrix_without_distortion() -> None:
    cam = PinholeCamera.from_camera_info_yaml(YAML_PATH, rectified=True)
    assert (cam.fx, cam.fy, cam.cx, cam.cy) == (480.2, 478.9, 320.4, 240.1)
    assert cam.distortion_model == "none"
    assert cam.D == ()


def test_rectified_refuses_stereo_baseline(tmp_path: Path) -> None:
    data = _yaml_dict()
    data["projection_matrix"]["data"][3] = -48.0  # right camera of a stereo pair: -fx * B
    with pytest.raises(ConfigError, match="projection_matrix"):
        PinholeCamera.from_camera_info_yaml(_write(tmp_path, data), rectified=True)


@pytest.mark.parametrize("upper", [True, False])
def test_from_camera_info_message_dict(upper: bool) -> None:
    yaml_cam = PinholeCamera.from_camera_info_yaml(YAML_PATH)
    d = _yaml_dict()
    keys = ("K", "D", "R", "P") if upper else ("k", "d", "r", "p")
    msg = {"width": 640, "height": 480, "distortion_model": "plumb_bob",
           keys[0]: d["camera_matrix"]["data"], keys[1]: d["distortion_coefficients"]["data"],
           keys[2]: d["rectification_matrix"]["data"], keys[3]: d["projection_matrix"]["data"]}
    assert PinholeCamera.from_camera_info(msg) == yaml_cam


def test_from_camera_info_message_object_and_yaml_layout_dict() -> None:
    yaml_cam = PinholeCamera.from_camera_info_yaml(YAML_PATH)
    d = _yaml_dict()
    msg = SimpleNamespace(width=640, height=480, distortion_model="plumb_bob",
                          k=np.array(d["camera_matrix"]["data"]),
                          d=np.array(d["distortion_coefficients"]["data"]))
    assert PinholeCamera.from_camera_info(msg) == yaml_cam
    assert PinholeCamera.from_camera_info(d) == yaml_cam


def test_skew_and_distortion_aliases() -> None:
    cam = PinholeCamera.from_camera_info({"width": 10, "height": 10,
                                          "K": [100, 2.5, 5, 0, 100, 5, 0, 0, 1],
                                          "D": [0.1, 0, 0, 0], "distortion_model": "radtan"})
    assert cam.skew == 2.5
    assert cam.distortion_model == "plumb_bob"
    assert cam.D == (0.1, 0.0, 0.0, 0.0, 0.0)  # four radtan values, k3 padded
    fish = PinholeCamera(100, 100, 5, 5, width=10, height=10, distortion_model="fisheye",
                         D=(0.1, 0, 0, 0))
    assert fish.distortion_model == "equidistant"


def test_trailing_zero_coefficients_are_accepted() -> None:
    cam = PinholeCamera(1, 1, 0, 0, width=1, height=1, distortion_model="plumb_bob",
                        D=(0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    assert len(cam.D) == 5
    with pytest.raises(ConfigError, match="5 coefficients"):
        PinholeCamera(1, 1, 0, 0, width=1, height=1, distortion_model="plumb_bob",
                      D=(0.1, 0.0, 0.0, 0.0, 0.0, 0.2))


def test_max_radius_finds_the_fold_of_strong_barrel_distortion() -> None:
    # x_d = r (1 + k1 r^2) folds where d/dr = 1 + 3 k1 r^2 = 0, r = 1/sqrt(-3 k1).
    cam = PinholeCamera(100, 100, 50, 50, width=100, height=100, distortion_model="plumb_bob",
                        D=(-0.3, 0, 0, 0, 0))
    assert cam.max_radius == pytest.approx(1 / math.sqrt(0.9), abs=2e-3)
    assert cam.max_radius <= 1 / math.sqrt(0.9)
    assert PinholeCamera(1, 1, 0, 0, width=1, height=1).max_radius == math.inf


# --- malformed input names the file, the field and the value -------------------------------

def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match=r"nope\.yaml"):
        PinholeCamera.from_camera_info_yaml(tmp_path / "nope.yaml")


def test_invalid_yaml_syntax(tmp_path: Path) -> None:
    path = _write(tmp_path, "image_width: 640\ncamera_matrix: [1, 2\n")
    with pytest.raises(ConfigError, match=r"cam\.yaml.*not valid YAML at line"):
        PinholeCamera.from_camera_info_yaml(path)


def test_top_level_not_a_mapping(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="top level"):
        PinholeCamera.from_camera_info_yaml(_write(tmp_path, "- 1\n- 2\n"))


@pytest.mark.parametrize(
    ("mutate", "field", "value"),
    [
        (lambda d: d.pop("image_width"), "image_width", None),
        (lambda d: d.update(image_height=-4), "image_height", "-4"),
        (lambda d: d.update(image_width="640"), "image_width", "'640'"),
        (lambda d: d["camera_matrix"].update(rows=2), "camera_matrix.rows/cols", "(2, 3)"),
        (lambda d: d["camera_matrix"].update(data=[1, 2, 3]), "camera_matrix.data", "3"),
        (lambda d: d["camera_matrix"]["data"].__setitem__(0, "abc"), "camera_matrix.data",
         "abc"),
        (lambda d: d["camera_matrix"]["data"].__setitem__(0, -525.5), "camera_matrix", "-525.5"),
        (lambda d: d["camera_matrix"]["data"].__setitem__(8, 2.0), "camera_matrix", "2.0"),
        (lambda d: d["camera_matrix"]["data"].__setitem__(4, float("nan")),
         "camera_matrix.data", "nan"),
        (lambda d: d.update(distortion_model="kannala_unknown"), "distortion_model",
         "kannala_unknown"),
        (lambda d: d["distortion_coefficients"].update(data=[0.1, 0.2]),
         "distortion_coefficients.data", "0.1"),
        (lambda d: d.update(distortion_coefficients=[0.1]), "distortion_coefficients", "0.1"),
        (lambda d: d["rectification_matrix"].update(data=[2.0] * 9), "rectification_matrix",
         "2.0"),
        (lambda d: d.update(camera_matrix=None), "camera_matrix", None),
    ],
)
def test_malformed_field_is_named(tmp_path: Path, mutate, field: str, value: str | None) -> None:
    data = _yaml_dict()
    mutate(data)
    path = _write(tmp_path, data)
    with pytest.raises(ConfigError) as info:
        PinholeCamera.from_camera_info_yaml(path)
    message = str(info.value)
    assert str(path) in message
    assert f"field {field!r}" in message
    assert info.value.field == field
    if value is not None:
        assert value in message


def test_direct_construction_validates() -> None:
    with pytest.raises(ConfigError, match="'fx'"):
        PinholeCamera(0.0, 1.0, 0.0, 0.0, width=10, height=10)
    with pytest.raises(ConfigError, match="'width'"):
        PinholeCamera(1.0, 1.0, 0.0, 0.0, width=0, height=10)
    with pytest.raises(ConfigError, match="'cy'"):
        PinholeCamera(1.0, 1.0, 0.0, float("inf"), width=10, height=10)
    with pytest.raises(ConfigError, match="equidistant takes"):
        PinholeCamera(1.0, 1.0, 0.0, 0.0, width=10, height=10, distortion_model="equidistant",
                      D=(0.1,))
    with pytest.raises(TypeError):  # skew/width can't be swapped positionally
        PinholeCamera(1.0, 1.0, 0.0, 0.0, 0.0, 10, 10)  # type: ignore[misc]


def test_message_bad_d_is_named() -> None:
    msg = {"width": 4, "height": 4, "K": [1, 0, 2, 0, 1, 2, 0, 0, 1]}
    with pytest.raises(ConfigError, match=r"field 'd': must be a list of finite numbers"):
        PinholeCamera.from_camera_info({**msg, "d": [0.1, float("inf"), 0, 0, 0]})
    with pytest.raises(ConfigError, match=r"field 'D': plumb_bob takes"):
        PinholeCamera.from_camera_info({**msg, "D": 0.1})
    assert PinholeCamera.from_camera_info({**msg, "D": []}).distortion_model == "none"


def test_message_missing_k_is_named() -> None:
    with pytest.raises(ConfigError, match=r"camera_info: field 'K': missing"):
        PinholeCamera.from_camera_info({"width": 1, "height": 1})
    with pytest.raises(ConfigError, match="expected a mapping"):
        PinholeCamera.from_camera_info(42)
