"""``travnav detect``: argument errors (one line, exit 1) without any model, and with the tiny
random models of test_perception_hf: JSON output and the PNG overlay (traversable orange,
untraversable red, a legend)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from travnav.cli import app
from travnav.cli.detect import ORANGE, RED
from travnav.perception.types import Detection

runner = CliRunner()


def one_line_error(res, *needles: str) -> None:
    assert res.exit_code == 1, res.output
    text = res.output.strip()
    assert text.startswith("travnav detect: error: ") and "\n" not in text, text
    for n in needles:
        assert n in text, text


@pytest.fixture
def image(tmp_path) -> Path:
    p = tmp_path / "scene.png"
    Image.fromarray(np.full((60, 90, 3), 128, np.uint8)).save(p)
    return p


def test_argument_errors_need_no_model(tmp_path, image):
    one_line_error(runner.invoke(app, ["detect", str(image), "--landmarks", " , "]),
                   "--landmarks")
    one_line_error(runner.invoke(app, ["detect", str(image), "--landmarks", "curtain,chair",
                                       "--traversable", "door"]), "door", "--landmarks")
    one_line_error(runner.invoke(app, ["detect", str(image), "--landmarks", "curtain,Curtains"]),
                   "twice")
    one_line_error(runner.invoke(app, ["detect", str(image), "--landmarks", "chair",
                                       "--backend", "yolo"]), "yolo")
    one_line_error(runner.invoke(app, ["detect", str(tmp_path / "no.png"), "--landmarks",
                                       "chair"]), "no.png", "not found")
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"not a png")
    one_line_error(runner.invoke(app, ["detect", str(bad), "--landmarks", "chair"]),
                   "not a readable image")
    one_line_error(runner.invoke(app, ["detect", str(image), "--landmarks", "chair",
                                       "--backend", "owlv2", "--text-threshold", "0.3"]),
                   "--text-threshold")


def test_a_missing_model_is_one_line_naming_the_download(tmp_path, image):
    pytest.importorskip("torch")
    pytest.importorskip("transformers")
    res = runner.invoke(app, ["detect", str(image), "--landmarks", "chair", "--model",
                              str(tmp_path / "missing-model"), "--device", "cpu"])
    one_line_error(res, "missing-model", "hf download IDEA-Research/grounding-dino-tiny")


def test_help_lists_the_command():
    res = runner.invoke(app, ["--help"])
    assert res.exit_code == 0 and "detect" in res.output


@pytest.fixture(scope="module")
def models(tmp_path_factory) -> dict[str, Path]:
    pytest.importorskip("torch")
    pytest.importorskip("transformers")
    from test_perception_hf import build_grounding_dino, build_owlv2

    root = tmp_path_factory.mktemp("cli-models")
    return {"grounding-dino": build_grounding_dino(root / "gd"),
            "owlv2": build_owlv2(root / "owl")}


@pytest.mark.parametrize("backend", ["grounding-dino", "owlv2"])
def test_json_and_png_through_the_tiny_models(backend, models, image, tmp_path):
    png = tmp_path / "out" / "overlay.png"
    res = runner.invoke(app, ["detect", str(image), "--landmarks", "curtain, chair",
                              "--traversable", "Curtains", "--backend", backend, "--model",
                              str(models[backend]), "--threshold", "0", "--device", "cpu",
                              "--json", "--png", str(png)])
    assert res.exit_code == 0, res.output
    out = json.loads(res.stdout)
    assert out["landmarks"] == [{"index": 0, "name": "curtain", "traversable": True},
                                {"index": 1, "name": "chair", "traversable": False}]
    assert (out["width"], out["height"], out["backend"]) == (90, 60, backend)
    assert out["detections"], "threshold 0 keeps boxes"
    for d in out["detections"]:
        assert set(d) == {"label", "landmark", "traversable", "cx", "cy", "w", "h", "score"}
        assert d["label"] == ["curtain", "chair"][d["landmark"]]
        assert d["traversable"] == (d["landmark"] == 0)
        assert d["cx"] - d["w"] / 2 >= -0.01 and d["cx"] + d["w"] / 2 <= 90 + 0.01
    assert Image.open(png).size == (90, 60)
    res = runner.invoke(app, ["detect", str(image), "--landmarks", "curtain", "--backend",
                              backend, "--model", str(models[backend]), "--device", "cpu"])
    assert res.exit_code == 0 and "detection(s)" in res.output


def test_overlay_colours_and_legend(models, tmp_path, monkeypatch):
    """Known detections (the model's forward is not the point here): the curtain box is
    outlined orange, the chair box red, and the legend shows both colours."""
    from travnav.perception.owlv2 import Owlv2Detector

    big = tmp_path / "big.png"
    Image.fromarray(np.full((240, 320, 3), 128, np.uint8)).save(big)
    known = [Detection.from_xyxy("curtain", 100, 100, 200, 220, 0.8, prompt_index=0),
             Detection.from_xyxy("chair", 220, 40, 300, 120, 0.6, prompt_index=1)]
    monkeypatch.setattr(Owlv2Detector, "detect", lambda self, image, prompts: known)
    png = tmp_path / "overlay.png"
    res = runner.invoke(app, ["detect", str(big), "--landmarks", "curtain,chair",
                              "--traversable", "curtain", "--backend", "owlv2", "--model",
                              str(models["owlv2"]), "--device", "cpu", "--png", str(png)])
    assert res.exit_code == 0, res.output
    assert "[0] curtain (traversable)" in res.output and "[1] chair (untraversable)" in res.output
    px = np.asarray(Image.open(png).convert("RGB"))
    assert tuple(px[160, 100]) == ORANGE and tuple(px[219, 150]) == ORANGE  # left, bottom
    assert tuple(px[80, 220]) == RED and tuple(px[80, 299]) == RED
    assert tuple(px[160, 150]) == (128, 128, 128)  # inside: untouched
    legend = px[4:44, 4:120].reshape(-1, 3)
    assert (legend == ORANGE).all(axis=1).any() and (legend == RED).all(axis=1).any()
