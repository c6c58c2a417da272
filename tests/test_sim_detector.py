"""The simulated detector: phrase matching on head noun and modifiers, boxes and masks from the
object-id image, and its seeded noise model."""

from __future__ import annotations

import numpy as np
import pytest

from travnav.errors import BackendError, ConfigError, InputError
from travnav.perception.sim_detector import (
    CatalogueEntry,
    DetectorNoise,
    SimDetector,
    phrase_matches,
)
from travnav.perception.types import Detector


@pytest.mark.parametrize("prompt,name,ok", [
    ("curtain", "blue curtain", True),
    ("the curtains", "blue curtain", True),
    ("blue curtain", "blue curtain", True),
    ("red curtain", "blue curtain", False),
    ("orange wooden wall", "orange wooden wall", True),
    ("wall", "orange wooden wall", True),
    ("orange wooden wall", "wall", False),
    ("chair", "chair", True),
    ("chair", "armchair", False),
    ("warning sign", "sign", False),
    ("sign", "yellow warning sign", True),
    ("", "chair", False),
])
def test_phrase_matching(prompt, name, ok):
    assert phrase_matches(prompt, name) is ok


def _ids():
    ids = np.full((60, 100), -1, dtype=np.int32)
    ids[10:50, 5:85] = 0  # wide curtain
    ids[20:40, 88:96] = 1  # chair
    ids[0:5, 0:100] = -2  # room structure
    return ids


CAT = [CatalogueEntry("blue curtain", ("curtain", "drape")), CatalogueEntry("chair", ("seat",))]


def test_boxes_and_masks_from_the_object_id_image():
    det = SimDetector(CAT, masks=True)
    assert isinstance(det, Detector)
    img = np.zeros((60, 100, 3), np.uint8)
    ids = _ids()
    det.observe(img, ids)
    out = det.detect(img, ["curtain", "chair", "table", "wall"])
    assert [d.label for d in out] == ["curtain", "chair"]
    c = out[0]
    assert c.xyxy == (5.0, 10.0, 85.0, 50.0)  # pixel i spans [i, i+1)
    assert c.mask is not None and np.array_equal(c.mask, ids == 0)
    assert out[1].cx == pytest.approx(92.0) and out[1].w == 8


def test_detect_refuses_images_it_did_not_observe():
    det = SimDetector(CAT, masks=True)
    with pytest.raises(BackendError):
        det.detect(np.zeros((60, 100, 3), np.uint8), ["chair"])
    det.observe(np.zeros((60, 100, 3), np.uint8), _ids())
    with pytest.raises(BackendError):
        det.detect(np.zeros((60, 100, 3), np.uint8), ["chair"])
    with pytest.raises(InputError):
        det.observe(np.zeros((60, 100, 3), np.uint8), np.zeros((10, 10), np.int32))


def test_noise_is_seeded_and_does_what_it_says():
    img = np.zeros((60, 100, 3), np.uint8)

    def run(noise, n=40):
        det = SimDetector(CAT, noise, masks=True)
        det.observe(img, _ids())
        return [det.detect(img, ["curtain", "chair"]) for _ in range(n)]

    a = run(DetectorNoise(jitter=2.0, miss=0.3, split=0.5, fp=0.3, seed=7))
    b = run(DetectorNoise(jitter=2.0, miss=0.3, split=0.5, fp=0.3, seed=7))
    assert [[(d.label, d.cx, d.w) for d in f] for f in a] == \
           [[(d.label, d.cx, d.w) for d in f] for f in b]
    # splitting: some frames return the wide curtain as two boxes side by side
    split = [f for f in run(DetectorNoise(split=1.0, seed=1), 5)]
    curt = [d for d in split[0] if d.label == "curtain"]
    assert len(curt) == 2 and curt[0].xyxy[2] <= curt[1].xyxy[0] + 1
    # misses: with miss=1 nothing comes back
    assert all(f == [] for f in run(DetectorNoise(miss=1.0), 5))
    # false positives land on the other visible object with a low score
    fps = run(DetectorNoise(fp=1.0, seed=3), 3)[0]
    fp = [d for d in fps if d.label == "chair" and d.score < 0.5]
    assert fp and np.array_equal(fp[0].mask, _ids() == 0)


def test_noise_parsing():
    assert DetectorNoise.parse("") == DetectorNoise()
    n = DetectorNoise.parse("jitter=2, miss=0.1,split=0.5,fp=0.05,seed=3")
    assert (n.jitter, n.miss, n.split, n.fp, n.seed) == (2.0, 0.1, 0.5, 0.05, 3)
    with pytest.raises(InputError, match="keys"):
        DetectorNoise.parse("wobble=3")
    with pytest.raises(InputError, match="number"):
        DetectorNoise.parse("miss=lots")
    with pytest.raises(ConfigError, match="probability"):
        DetectorNoise.parse("miss=1.5")


@pytest.mark.parametrize("spec,match", [
    ("jitter=nan", "finite"), ("jitter=inf", "finite"), ("jitter=-1", "finite"),
    ("seed=-1", "seed"), ("seed=1.5", "seed"), ("miss=nan", "probability"),
    ("split_min_frac=nan", "split_min_frac"),
])
def test_bad_noise_values_are_input_errors(spec, match):
    with pytest.raises((InputError, ConfigError), match=match):  # syntax / value
        DetectorNoise.parse(spec)
    with pytest.raises(ConfigError, match="DetectorNoise: field 'seed'"):
        DetectorNoise(seed=-1)


def test_huge_jitter_moves_masks_off_the_image_without_crashing():
    img = np.zeros((60, 100, 3), np.uint8)
    det = SimDetector(CAT, DetectorNoise(jitter=500.0, seed=4), masks=True)
    det.observe(img, _ids())
    for _ in range(20):
        for d in det.detect(img, ["curtain", "chair"]):
            assert d.mask.shape == (60, 100) and d.w >= 1 and d.h >= 1
            assert np.isfinite([d.cx, d.cy, d.w, d.h]).all()


def test_by_default_boxes_only_and_scores_can_spread_around_the_threshold():
    """Like Grounding DINO: no masks unless asked; with score_std the scores spread and a draw
    below the box threshold is not returned."""
    ids = np.full((40, 60), -1, np.int32)
    ids[10:30, 5:25] = 0
    img = np.zeros((40, 60, 3), np.uint8)
    det = SimDetector(CAT)
    det.observe(img, ids)
    scores = [d.score for _ in range(100) for d in det.detect(img, [CAT[0].name])]
    (d,) = det.detect(img, [CAT[0].name])
    assert d.mask is None and d.prompt_index == 0
    assert 0.5 < np.mean(scores) < 0.7 and 0.05 < np.std(scores) < 0.15  # mean 0.6, std 0.1
    det = SimDetector(CAT, DetectorNoise(score=0.9, score_std=0.0))
    det.observe(img, ids)
    assert [d.score for d in det.detect(img, [CAT[0].name])] == [0.9]  # a perfect detector
    det = SimDetector(CAT, DetectorNoise(score=0.4, score_std=0.1, seed=1))
    det.observe(img, ids)
    scores = [d.score for _ in range(200) for d in det.detect(img, [CAT[0].name])]
    assert 60 < len(scores) < 190 and min(scores) >= 0.35 and max(scores) <= 0.99
    assert np.std(scores) > 0.03


def test_a_detector_running_behind_finds_its_recent_frames():
    """On a worker thread the detector runs behind the renderer: it still finds the object ids
    of an image observed a few frames ago, and refuses one older than it keeps."""
    det = SimDetector(CAT)
    images = [np.zeros((60, 100, 3), np.uint8) for _ in range(SimDetector.KEEP + 2)]
    for img in images[:3]:
        det.observe(img, _ids())
    assert det.detect(images[0], ["chair"])  # two frames behind
    for img in images[3:]:
        det.observe(img, _ids())
    with pytest.raises(BackendError):
        det.detect(images[0], ["chair"])  # evicted
    assert det.detect(images[-SimDetector.KEEP], ["chair"])
