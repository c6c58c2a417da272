"""The transformers detectors (grounding-dino, owlv2), offline: tiny random models built and
``save_pretrained`` here, loaded through the backends as a user's model is, and crafted model
outputs (known logits -> known boxes) checked against transformers' own post-processing."""

from __future__ import annotations

import inspect
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")
transformers = pytest.importorskip("transformers")

from travnav.errors import ConfigError, InputError, ModelNotFoundError  # noqa: E402
from travnav.perception import get_detector  # noqa: E402
from travnav.perception.grounding_dino import (  # noqa: E402
    GroundingDinoDetector,
    TextPass,
    caption_piece,
    grounded_boxes,
)
from travnav.perception.hf import resolve_model  # noqa: E402
from travnav.perception.owlv2 import Owlv2Detector, owl_boxes  # noqa: E402
from travnav.perception.phrases import match_phrase  # noqa: E402

# Grounding DINO's text encoder is BERT: [CLS], [SEP], "." and "?" must sit at these ids
# (the model splits phrases by them), so the tiny vocabulary is large enough to hold them.
BERT_SPECIAL = {"[PAD]": 0, "[UNK]": 100, "[CLS]": 101, "[SEP]": 102, "[MASK]": 103, ",": 1010,
                ".": 1012, "?": 1029}
WORDS = ["curtain", "chair", "glass", "oil", "lamp", "red", "big", "warning", "sign", "door",
         "wall", "a", "photo", "of", "##s", "##van", "cara"]
GD_VOCAB = 1100


def bert_vocab() -> dict[str, int]:
    vocab = {f"[unused{i}]": i for i in range(GD_VOCAB)}
    ids = dict(BERT_SPECIAL)
    ids.update({w: 1030 + k for k, w in enumerate(WORDS)})
    inv = {i: t for t, i in ids.items()}
    return {inv.get(i, t): i for t, i in vocab.items()}


def build_grounding_dino(path: Path) -> Path:
    """A tiny random Grounding DINO with its processor, saved as a model directory."""
    from transformers import (
        BertTokenizerFast,
        GroundingDinoConfig,
        GroundingDinoForObjectDetection,
        GroundingDinoProcessor,
    )
    from transformers.models.grounding_dino.image_processing_pil_grounding_dino import (
        GroundingDinoImageProcessorPil,
    )

    tok = BertTokenizerFast(vocab=bert_vocab())
    proc = GroundingDinoProcessor(
        image_processor=GroundingDinoImageProcessorPil(size={"shortest_edge": 64,
                                                             "longest_edge": 96}),
        tokenizer=tok)
    cfg = GroundingDinoConfig(
        backbone_config={"model_type": "swin", "embed_dim": 16, "depths": [1, 1, 1, 1],
                         "num_heads": [1, 1, 1, 1], "window_size": 4, "image_size": 64,
                         "out_indices": [2, 3, 4]},
        text_config={"model_type": "bert", "vocab_size": GD_VOCAB, "hidden_size": 32,
                     "num_hidden_layers": 1, "num_attention_heads": 2,
                     "intermediate_size": 37, "max_position_embeddings": 300},
        d_model=32, encoder_layers=1, decoder_layers=2, encoder_ffn_dim=32, decoder_ffn_dim=32,
        encoder_attention_heads=2, decoder_attention_heads=2, num_queries=12,
        encoder_n_points=2, decoder_n_points=2)
    torch.manual_seed(0)
    GroundingDinoForObjectDetection(cfg).save_pretrained(path)
    proc.save_pretrained(path)
    return path


def build_owlv2(path: Path) -> Path:
    """A tiny random OWLv2 with a character-level CLIP tokenizer, saved as a model directory.
    OWL pools the text at the highest token id, so the end-of-text token has the highest id."""
    from transformers import (
        CLIPTokenizerFast,
        Owlv2Config,
        Owlv2ForObjectDetection,
        Owlv2Processor,
    )
    from transformers.models.owlv2.image_processing_pil_owlv2 import Owlv2ImageProcessorPil

    vocab = {"!": 0}
    for c in "abcdefghijklmnopqrstuvwxyz":
        vocab[c] = len(vocab)
    for c in "abcdefghijklmnopqrstuvwxyz":
        vocab[c + "</w>"] = len(vocab)
    bos, eos = len(vocab), len(vocab) + 1
    vocab["<|startoftext|>"], vocab["<|endoftext|>"] = bos, eos
    tok = CLIPTokenizerFast(vocab=vocab, merges=[], pad_token="!", model_max_length=16)
    proc = Owlv2Processor(image_processor=Owlv2ImageProcessorPil(size={"height": 64,
                                                                      "width": 64}),
                          tokenizer=tok)
    cfg = Owlv2Config(
        text_config={"vocab_size": len(vocab), "hidden_size": 32, "intermediate_size": 37,
                     "num_hidden_layers": 1, "num_attention_heads": 2,
                     "max_position_embeddings": 16, "bos_token_id": bos, "eos_token_id": eos,
                     "pad_token_id": 0},
        vision_config={"hidden_size": 32, "intermediate_size": 37, "num_hidden_layers": 1,
                       "num_attention_heads": 2, "image_size": 64, "patch_size": 16},
        projection_dim=32)
    torch.manual_seed(0)
    Owlv2ForObjectDetection(cfg).save_pretrained(path)
    proc.save_pretrained(path)
    return path


@pytest.fixture(scope="module")
def gd_dir(tmp_path_factory) -> Path:
    return build_grounding_dino(tmp_path_factory.mktemp("gd") / "grounding-dino-tiny-test")


@pytest.fixture(scope="module")
def owl_dir(tmp_path_factory) -> Path:
    return build_owlv2(tmp_path_factory.mktemp("owl") / "owlv2-tiny-test")


@pytest.fixture(scope="module")
def gd(gd_dir) -> GroundingDinoDetector:
    det = get_detector("grounding-dino", model=gd_dir, device="cpu")
    assert isinstance(det, GroundingDinoDetector)
    return det


@pytest.fixture(scope="module")
def owl(owl_dir) -> Owlv2Detector:
    det = get_detector("owlv2", model=owl_dir, device="cpu")
    assert isinstance(det, Owlv2Detector)
    return det


def rgb(h: int = 48, w: int = 80, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).integers(0, 256, (h, w, 3), dtype=np.uint8)


def logit(p: float) -> float:
    return math.log(p / (1 - p))


# --- packaging: lazy imports, missing pieces -------------------------------------------------

def test_importing_perception_and_the_cli_does_not_import_torch():
    code = ("import sys, travnav.perception, travnav.perception.hf, "
            "travnav.perception.grounding_dino, travnav.perception.owlv2, travnav.cli; "
            "bad = [m for m in ('torch', 'transformers') if m in sys.modules]; "
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_missing_torch_names_the_extra(monkeypatch, gd_dir):
    monkeypatch.setitem(sys.modules, "torch", None)  # import torch -> ImportError
    with pytest.raises(ModelNotFoundError, match=r'pip install -e "\.\[vlm\]"'):
        get_detector("grounding-dino", model=gd_dir)
    with pytest.raises(ModelNotFoundError, match=r'pip install -e "\.\[vlm\]"'):
        get_detector("owlv2", model=gd_dir)


def test_a_missing_model_names_the_id_and_the_download_command(tmp_path):
    with pytest.raises(ModelNotFoundError) as e:
        get_detector("grounding-dino", model=tmp_path / "nope", device="cpu")
    msg = str(e.value)
    assert "nope" in msg and "hf download IDEA-Research/grounding-dino-tiny" in msg
    assert "--model DIR" in msg
    # a repo id not in the (empty) cache: looked up locally only, never downloaded
    with pytest.raises(ModelNotFoundError) as e:
        get_detector("grounding-dino", model="IDEA-Research/grounding-dino-base",
                     cache_dir=tmp_path / "hub", device="cpu")
    assert "hf download IDEA-Research/grounding-dino-base" in str(e.value)
    assert "HF_HOME" in str(e.value)
    with pytest.raises(ModelNotFoundError, match="google/owlv2-base-patch16-ensemble"):
        get_detector("owlv2", cache_dir=tmp_path / "hub", device="cpu")
    (tmp_path / "empty").mkdir()
    with pytest.raises(ModelNotFoundError, match=r"no config\.json"):
        get_detector("owlv2", model=tmp_path / "empty")


def test_a_directory_without_weights_is_a_model_not_found_error(tmp_path, gd_dir):
    d = tmp_path / "config-only"
    d.mkdir()
    shutil.copy(gd_dir / "config.json", d / "config.json")
    with pytest.raises(ModelNotFoundError, match="could not be loaded"):
        get_detector("grounding-dino", model=d, device="cpu")


def test_a_repo_id_resolves_through_the_local_cache_only(tmp_path, gd_dir):
    """The HF cache layout (models--org--name/refs/main, snapshots/<commit>/) is found
    offline; the detector loads from the snapshot."""
    repo = tmp_path / "hub" / "models--IDEA-Research--grounding-dino-tiny"
    commit = "0123456789abcdef0123456789abcdef01234567"
    shutil.copytree(gd_dir, repo / "snapshots" / commit)
    (repo / "refs").mkdir()
    (repo / "refs" / "main").write_text(commit)
    assert resolve_model("IDEA-Research/grounding-dino-tiny", default_id="x",
                         cache_dir=tmp_path / "hub") == repo / "snapshots" / commit
    det = get_detector("grounding-dino", cache_dir=tmp_path / "hub", device="cpu")
    assert det.model_dir == repo / "snapshots" / commit
    assert det.detect(rgb(), ["curtain"]) is not None


def test_the_wrong_kind_of_model_is_a_config_error(gd_dir, owl_dir):
    with pytest.raises(ConfigError, match="model_type"):
        get_detector("grounding-dino", model=owl_dir, device="cpu")
    with pytest.raises(ConfigError, match="model_type"):
        get_detector("owlv2", model=gd_dir, device="cpu")


def test_options_are_checked(gd_dir, owl_dir):
    for bad in ({"threshold": 1.5}, {"text_threshold": -0.1}, {"mapping": "text"},
                {"merged": "first"}, {"device": "tpu"}, {"fp16": True, "device": "cpu"},
                {"batch_size": 0}):
        with pytest.raises(ConfigError):
            get_detector("grounding-dino", model=gd_dir, **bad)
    with pytest.raises(ConfigError, match="template"):
        get_detector("owlv2", model=owl_dir, template="a photo")
    if not torch.cuda.is_available():
        with pytest.raises(ConfigError, match="CUDA is not available"):
            get_detector("owlv2", model=owl_dir, device="cuda")
        assert get_detector("owlv2", model=owl_dir).device == "cpu"  # auto


def test_defaults_are_the_documented_thresholds(gd, owl):
    assert (gd.threshold, gd.text_threshold) == (0.35, 0.25)
    assert owl.threshold == 0.1
    assert gd.device == "cpu" and gd.dtype == torch.float32 and gd.mapping == "span"


def test_transformers_names_the_grounding_dino_thresholds_threshold_and_text_threshold(gd):
    """The signature this backend's comparison tests rely on (transformers 5)."""
    params = inspect.signature(gd.processor.post_process_grounded_object_detection).parameters
    assert "threshold" in params and "text_threshold" in params
    assert "box_threshold" not in params


def test_the_image_contract(gd, owl):
    for det in (gd, owl):
        for bad in (rgb().astype(np.float32) / 255, rgb()[..., 0], np.zeros((4, 4, 4), np.uint8),
                    rgb()[:0], rgb().tolist()):
            with pytest.raises(InputError):
                det.detect(bad, ["curtain"])
        with pytest.raises(InputError, match=r"images\[1\]"):
            det.detect_batch([rgb(), rgb()[..., ::-1].astype(np.float64)], ["curtain"])
        for prompts in ("curtain", ["curtain", ""], [3]):
            with pytest.raises(InputError):
                det.detect(rgb(), prompts)
        assert det.detect_batch([rgb(), rgb()], []) == [[], []]


# --- Grounding DINO: caption, passes, mapping -------------------------------------------------

def test_the_caption_is_lower_case_with_a_dot_after_each_prompt(gd, monkeypatch):
    assert caption_piece("  Red   Curtain. ") == "red curtain"
    (tp,) = gd.passes(["Curtain", "chair"])
    assert tp.text == "curtain. chair." and tp.indices == (0, 1)
    seen = []
    real = gd.model.forward

    def spy(*a, **kw):
        seen.append(kw["input_ids"][0].tolist())
        return real(*a, **kw)

    monkeypatch.setattr(gd.model, "forward", spy)
    gd.detect(rgb(), ["Curtain", "chair"])
    assert gd.tokenizer.decode(seen[0]) == "[CLS] curtain. chair. [SEP]"


def fake_gd_output(probs: np.ndarray, boxes: np.ndarray):
    """A GroundingDinoObjectDetectionOutput with the given token probabilities (padded with
    -inf logits to 256 as the model pads) and relative cx, cy, w, h boxes."""
    from transformers.models.grounding_dino.modeling_grounding_dino import (
        GroundingDinoObjectDetectionOutput,
    )

    q, n = probs.shape
    logits = torch.full((1, q, 256), float("-inf"))
    p = torch.tensor(probs, dtype=torch.float32).clamp(1e-6, 1 - 1e-6)
    logits[0, :, :n] = torch.log(p / (1 - p))
    return GroundingDinoObjectDetectionOutput(
        logits=logits, pred_boxes=torch.tensor(boxes, dtype=torch.float32)[None])


def patch_forward(monkeypatch, det, make):
    """The model's forward replaced: ``make(input_ids)`` returns the output."""
    monkeypatch.setattr(det.model, "forward", lambda *a, **kw: make(kw["input_ids"]))


PROMPTS = ["glass oil lamp", "chair", "curtain"]
# [CLS] glass oil lamp . chair . curtain . [SEP]
#   0     1    2    3  4   5   6    7    8   9
H, W = 48, 80


def crafted_gd():
    probs = np.full((7, 10), 0.01)
    probs[0, [1, 2]] = [0.8, 0.6]   # "glass oil": a fragment of prompt 0
    probs[1, 5] = 0.9               # "chair"
    probs[2, [5, 7]] = [0.4, 0.7]   # "chair curtain": two prompts merged, curtain stronger
    probs[3, [4, 9]] = [0.6, 0.5]   # only a dot and [SEP]: no landmark
    probs[4, 7] = 0.3               # below the 0.35 box threshold: never a box
    probs[5, 7] = 0.95              # "curtain", but the box lies left of the image
    probs[6, 1:4] = 0.5             # the whole of "glass oil lamp", the box off the corner
    boxes = np.array([[0.5, 0.5, 0.2, 0.4], [0.25, 0.5, 0.1, 0.2], [0.75, 0.25, 0.2, 0.2],
                      [0.5, 0.5, 0.5, 0.5], [0.5, 0.5, 0.1, 0.1], [-0.2, 0.5, 0.1, 0.1],
                      [0.95, 0.05, 0.2, 0.2]])
    return probs, boxes


def test_span_mapping_on_crafted_outputs(gd, monkeypatch):
    probs, boxes = crafted_gd()
    patch_forward(monkeypatch, gd, lambda ids: fake_gd_output(probs, boxes))
    dets = gd.detect(rgb(H, W), PROMPTS)
    got = sorted((d.prompt_index, d.label, round(d.score, 4)) for d in dets)
    # merged="drop" by default: the "chair curtain" box answers two prompts and is dropped
    assert got == [(0, "glass oil lamp", 0.5), (0, "glass oil lamp", 0.8), (1, "chair", 0.9)]
    assert gd.last_drop_reasons == {"unmatched": 1, "merged": 1, "outside": 1}
    assert gd.last_dropped == 3
    chair = next(d for d in dets if d.label == "chair")
    assert chair.xyxy == pytest.approx((16.0, 19.2, 24.0, 28.8))  # (0.25 +- 0.05) * 80, ...
    lamp = next(d for d in dets if d.score == pytest.approx(0.5))
    assert lamp.xyxy == pytest.approx((68.0, 0.0, 80.0, 7.2))  # clipped to the image
    monkeypatch.setattr(gd, "merged", "argmax")  # the official remove_combined behaviour
    dets = gd.detect(rgb(H, W), PROMPTS)
    assert sorted(d.prompt_index for d in dets) == [0, 0, 1, 2]
    assert gd.last_drop_reasons == {"unmatched": 1, "outside": 1}


def test_phrase_mapping_fallback_on_crafted_outputs(gd, monkeypatch):
    probs, boxes = crafted_gd()
    patch_forward(monkeypatch, gd, lambda ids: fake_gd_output(probs, boxes))
    monkeypatch.setattr(gd, "mapping", "phrase")
    dets = gd.detect(rgb(H, W), PROMPTS)
    # "chair curtain" is ambiguous as text and "glass oil" lacks its head noun: dropped; the
    # dot/[SEP] box decodes to ". [SEP]"
    assert sorted((d.prompt_index, round(d.score, 4)) for d in dets) == [(0, 0.5), (1, 0.9)]
    assert gd.last_drop_reasons == {"unmatched": 3, "outside": 1}


def test_a_tokenizer_without_offsets_falls_back_to_phrases(gd, monkeypatch):
    probs, boxes = crafted_gd()
    patch_forward(monkeypatch, gd, lambda ids: fake_gd_output(probs, boxes))
    real = gd.tokenizer

    class NoOffsets:
        decode = staticmethod(real.decode)

        def __call__(self, text, **kw):
            if kw.get("return_offsets_mapping"):
                raise NotImplementedError("slow tokenizer")
            return real(text, **kw)

    monkeypatch.setattr(gd, "tokenizer", NoOffsets())
    dets = gd.detect(rgb(H, W), PROMPTS)
    assert sorted(d.prompt_index for d in dets) == [0, 1]  # the phrase rule


def test_word_pieces_map_by_position_not_by_text(gd, monkeypatch):
    # "lamps" -> lamp ##s; a box that answers only "##s"
    (tp,) = gd.passes(["lamps", "chair"])
    ids = gd.tokenizer(tp.text)["input_ids"]
    assert gd.tokenizer.convert_ids_to_tokens(ids)[1:3] == ["lamp", "##s"]
    probs = np.full((1, len(ids)), 0.01)
    probs[0, 2] = 0.9
    patch_forward(monkeypatch, gd, lambda i: fake_gd_output(probs, np.array([[.5, .5, .2, .2]])))
    (det,) = gd.detect(rgb(), ["lamps", "chair"])
    assert det.prompt_index == 0 and det.label == "lamps"
    assert match_phrase(gd.tokenizer.decode([ids[2]]), ["lamps", "chair"]) is None  # "##s"
    monkeypatch.setattr(gd, "mapping", "phrase")
    assert gd.detect(rgb(), ["lamps", "chair"]) == [] and gd.last_dropped == 1


def test_post_processing_equals_transformers_on_the_same_tensors(gd):
    """Scores, boxes and (phrase mapping) labels as post_process_grounded_object_detection."""
    probs, boxes = crafted_gd()
    boxes[5] = [0.3, 0.5, 0.1, 0.1]  # inside the image: nothing to clip, same boxes
    rng = np.random.default_rng(1)
    probs = np.clip(probs + rng.uniform(0, 0.2, probs.shape), 0, 0.99)
    out = fake_gd_output(probs, boxes)
    (tp,) = gd.passes(PROMPTS)
    ids = torch.tensor([gd.tokenizer(tp.text)["input_ids"]])
    for thr, tthr in ((0.35, 0.25), (0.2, 0.3), (0.5, 0.5)):
        ref = gd.processor.post_process_grounded_object_detection(
            out, ids, threshold=thr, text_threshold=tthr, target_sizes=[(H, W)])[0]
        p = torch.sigmoid(out.logits[0]).numpy()
        xyxy, scores, local = grounded_boxes(
            p, out.pred_boxes[0].numpy(), threshold=thr, text_threshold=tthr,
            phrase=gd.tokenizer.decode, input_ids=ids[0].numpy(), prompts=PROMPTS,
            size=(H, W))
        ref_k = [match_phrase(t, PROMPTS) for t in ref["text_labels"]]
        keep = [i for i, k in enumerate(ref_k) if k is not None]
        assert local.tolist() == [ref_k[i] for i in keep]
        assert scores == pytest.approx(ref["scores"].numpy()[keep], abs=1e-6)
        assert xyxy == pytest.approx(ref["boxes"].numpy()[keep], abs=1e-4)


def test_prompts_that_do_not_fit_run_in_several_passes(gd, monkeypatch):
    prompts = [f"red {w}" for w in ("curtain", "chair", "door", "wall", "sign")]  # 3 tokens
    monkeypatch.setattr(gd, "max_text_len", 8)  # [CLS] + 2 x (red W .) + [SEP] = 8
    passes = gd.passes(prompts)
    assert [p.indices for p in passes] == [(0, 1), (2, 3), (4,)]
    assert passes[1].text == "red door. red wall."

    def answer_second_prompt(input_ids):
        """Each pass: one box answering the pass's last prompt ("W" of "red W")."""
        n = input_ids.shape[1]
        probs = np.full((1, n), 0.01)
        probs[0, n - 3] = 0.9
        return fake_gd_output(probs, np.array([[0.5, 0.5, 0.2, 0.2]]))

    patch_forward(monkeypatch, gd, answer_second_prompt)
    dets = gd.detect(rgb(), prompts)
    assert sorted((d.prompt_index, d.label) for d in dets) == [
        (1, "red chair"), (3, "red wall"), (4, "red sign")]
    with pytest.raises(InputError, match="tokens"):
        gd.passes(["big red warning sign door wall"])  # 6 + 3 > 8


def test_many_prompts_through_the_real_model(gd):
    prompts = [f"{a} {b}" for a in WORDS[:12] for b in WORDS[:12]][:100]  # ~ 300 tokens
    passes = gd.passes(prompts)
    assert len(passes) >= 2 and sum(len(p.indices) for p in passes) == 100
    assert all(len(gd.tokenizer(p.text)["input_ids"]) <= 256 for p in passes)
    det = GroundingDinoDetector(gd.model_dir, threshold=0.0, text_threshold=0.0, device="cpu",
                                merged="argmax")  # at text threshold 0 every box is merged
    dets = det.detect(rgb(), prompts)
    assert dets and all(0 <= d.prompt_index < 100 and d.label == prompts[d.prompt_index]
                        for d in dets)


def test_text_pass_spans():
    tp = TextPass.build([3, 7], ["glass oil lamp", "chair"])
    assert tp.text == "glass oil lamp. chair."
    assert [tp.text[a:b] for a, b in tp.spans] == ["glass oil lamp", "chair"]


# --- OWLv2 -----------------------------------------------------------------------------------

def fake_owl_output(logits: np.ndarray, boxes: np.ndarray):
    from transformers.models.owlv2.modeling_owlv2 import Owlv2ObjectDetectionOutput

    return Owlv2ObjectDetectionOutput(logits=torch.tensor(logits, dtype=torch.float32)[None],
                                      pred_boxes=torch.tensor(boxes, dtype=torch.float32)[None])


def crafted_owl():
    logits = np.full((5, 2), -8.0)
    logits[0, 0] = logit(0.6)   # curtain
    logits[1, 1] = logit(0.3)   # chair
    logits[2, :] = logit(0.05)  # below 0.1
    logits[3, 1] = logit(0.9)   # chair, in the padding below a landscape image
    logits[4, 0] = logit(0.2)   # curtain, straddling the bottom edge
    boxes = np.array([[0.5, 0.25, 0.2, 0.1], [0.25, 0.5, 0.1, 0.2], [0.5, 0.5, 0.1, 0.1],
                      [0.5, 0.9, 0.1, 0.1], [0.5, 0.6, 0.1, 0.1]])
    return logits, boxes


def test_owl_boxes_are_relative_to_the_padded_square(owl, monkeypatch):
    logits, boxes = crafted_owl()
    patch_forward(monkeypatch, owl, lambda ids: fake_owl_output(logits, boxes))
    dets = owl.detect(rgb(H, W), ["curtain", "chair"])  # padded to 80 x 80
    got = [(d.prompt_index, d.label, round(d.score, 4), tuple(round(v, 3) for v in d.xyxy))
           for d in dets]
    assert got == [(0, "curtain", 0.6, (32.0, 16.0, 48.0, 24.0)),  # cy 0.25 * 80 = 20
                   (1, "chair", 0.3, (16.0, 32.0, 24.0, 48.0)),
                   (0, "curtain", 0.2, (36.0, 44.0, 44.0, 48.0))]  # clipped at H = 48
    assert owl.last_drop_reasons == {"outside": 1}
    # a portrait image pads on the right: the same relative box scales by H
    (d,) = [d for d in owl.detect(rgb(W, H), ["curtain", "chair"]) if d.score > 0.5
            and d.prompt_index == 0]
    assert d.xyxy == pytest.approx((32.0, 16.0, 48.0, 24.0))


def test_owl_post_processing_equals_transformers(owl):
    logits, boxes = crafted_owl()
    out = fake_owl_output(logits, boxes)
    for size in ((H, W), (W, H), (50, 50)):
        for thr in (0.1, 0.25):
            ref = owl.processor.post_process_grounded_object_detection(
                out, threshold=thr, target_sizes=[size])[0]
            xyxy, scores, idx = owl_boxes(logits, boxes, threshold=thr, size=size)
            assert idx.tolist() == ref["labels"].tolist()
            assert scores == pytest.approx(ref["scores"].numpy(), abs=1e-6)
            assert xyxy == pytest.approx(ref["boxes"].numpy(), abs=1e-4)


def test_owl_queries(owl, owl_dir, monkeypatch):
    assert owl.queries(["Red  Curtain", "chair"]) == ["a photo of a red curtain",
                                                      "a photo of a chair"]
    bare = get_detector("owlv2", model=owl_dir, template="{}", device="cpu")
    assert bare.queries(["Chair"]) == ["chair"]
    seen = []
    real = owl.model.forward
    monkeypatch.setattr(owl.model, "forward",
                        lambda *a, **kw: seen.append(kw["input_ids"]) or real(*a, **kw))
    owl.detect(rgb(), ["curtain", "a very long landmark name indeed"])  # cut to 16 tokens
    assert seen[0].shape == (2, 16)


# --- both, end to end on the random models ----------------------------------------------------

@pytest.mark.parametrize("backend", ["grounding-dino", "owlv2"])
def test_detect_and_detect_batch_end_to_end(backend, gd_dir, owl_dir):
    det = get_detector(backend, model=gd_dir if backend == "grounding-dino" else owl_dir,
                       threshold=0.0, device="cpu", batch_size=2)
    prompts = ["curtain", "chair"]
    a, b = rgb(48, 80, 1), rgb(30, 20, 2)
    single = det.detect(a, prompts)
    assert single, "threshold 0 keeps every box"
    for d in single:
        assert d.label == prompts[d.prompt_index] and 0 <= d.score <= 1
        x0, y0, x1, y1 = d.xyxy
        assert 0 <= x0 < x1 <= 80 + 1e-9 and 0 <= y0 < y1 <= 48 + 1e-9
    batch = det.detect_batch([a, a, b], prompts)  # two forwards of batch_size 2
    assert len(batch) == 3

    def flat(dets):
        return [v for d in sorted(dets, key=lambda d: (d.prompt_index, round(d.cx, 2), d.cy))
                for v in (d.prompt_index, d.cx, d.cy, d.w, d.h, d.score)]

    assert flat(batch[0]) == pytest.approx(flat(batch[1]), abs=1e-4)
    assert flat(batch[0]) == pytest.approx(flat(single), abs=1e-3)
    assert all(d.xyxy[2] <= 20 + 1e-9 and d.xyxy[3] <= 30 + 1e-9 for d in batch[2])


@pytest.mark.skipif(not torch.cuda.is_available(), reason="needs CUDA")
@pytest.mark.parametrize("backend", ["grounding-dino", "owlv2"])
def test_fp16_on_cuda(backend, gd_dir, owl_dir):
    det = get_detector(backend, model=gd_dir if backend == "grounding-dino" else owl_dir,
                       threshold=0.0, device="cuda")
    assert det.dtype == torch.float16 and next(det.model.parameters()).dtype == torch.float16
    assert det.detect(rgb(), ["curtain", "chair"])


def test_saved_model_directories_look_like_a_users(gd_dir, owl_dir):
    for d, kind in ((gd_dir, "grounding-dino"), (owl_dir, "owlv2")):
        assert json.loads((d / "config.json").read_text())["model_type"] == kind
        assert (d / "model.safetensors").is_file()


def test_the_real_detector_runs_inside_the_simulation_loop(gd_dir, tmp_path):
    """`travnav run SCENARIO --detector grounding-dino --detector-model DIR`: the same path a
    user with real weights takes, here with the tiny random model (its detections are noise,
    so only the plumbing and the safety of the result are asserted)."""
    import json

    from typer.testing import CliRunner

    from travnav.cli import app
    from travnav.sim.scenario import scenario_path

    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["run", str(scenario_path("lab_curtain_1")), "--detector",
                                   "grounding-dino", "--detector-model", str(gd_dir),
                                   "--detector-device", "cpu", "--max-steps", "4",
                                   "--out", str(out)])
    assert res.exit_code == 0, res.output
    rep = json.loads((out / "report.json").read_text())
    assert rep["detector"] == "grounding-dino"
    for run in rep["runs"].values():
        assert run["steps"] >= 1 and run["collisions"] == 0
        assert run["cleared_solid_cells"] == 0
