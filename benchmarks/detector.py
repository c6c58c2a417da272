"""Detector latency: the real-size Grounding DINO and OWLv2 architectures on one 640x480 image,
through travnav's backends (preprocess + forward + post-processing + phrase mapping), on this
CPU and, when present, on CUDA (fp16, the backends' default there, and fp32).

The architectures are transformers' defaults, built here with random weights (timing does not
depend on the weights; nothing is downloaded): ``GroundingDinoConfig()`` is Grounding DINO
tiny (Swin-T backbone, BERT-base text encoder, 900 queries, images resized to 800 px on the
short side); ``Owlv2Config()`` is OWLv2 base/16, here with the 960 px input of
``google/owlv2-base-patch16-ensemble`` (the config's own default is 768 px). Each model and a
synthetic tokenizer with the real vocabulary sizes and special-token ids are saved to a
temporary directory and loaded by the backend exactly as a user's model directory is.

    python benchmarks/detector.py                 # both backends, cpu (+ cuda), 3 repeats
    python benchmarks/detector.py --repeats 10 --backends owlv2 --devices cuda

Then the navigator's scan-update rate with the first backend's detector beside it (``--rate-s``
seconds each, 0 to skip): 720-beam scans + 640x480 images fed as fast as ``process()`` returns,
(a) with no detector (LiDAR only: the reference), (b) with the detector run synchronously in
``process()``, (c) with ``async_detection=True`` (a worker thread; every scan updates the
obstacle layer at once, the detections land on their own frames when they come).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
import torch
from PIL import Image

from travnav.perception import get_detector

PROMPTS = ["curtain", "chair"]
IMAGE = Path(__file__).resolve().parent.parent / "docs" / "img" / "mrc_medical_camera.png"


def test_image() -> np.ndarray:
    """A 640x480 RGB frame: the shipped camera figure when present, else noise."""
    if IMAGE.is_file():
        im = np.asarray(Image.open(IMAGE).convert("RGB"))
        if im.shape == (480, 640, 3):
            return im
    return np.random.default_rng(0).integers(0, 256, (480, 640, 3), dtype=np.uint8)


def save_grounding_dino(path: Path) -> None:
    """Grounding DINO tiny's architecture (random weights) and a BERT-sized tokenizer."""
    from transformers import (
        BertTokenizerFast,
        GroundingDinoConfig,
        GroundingDinoForObjectDetection,
        GroundingDinoProcessor,
    )
    from transformers.models.grounding_dino.image_processing_pil_grounding_dino import (
        GroundingDinoImageProcessorPil,
    )

    special = {"[PAD]": 0, "[UNK]": 100, "[CLS]": 101, "[SEP]": 102, "[MASK]": 103, ".": 1012,
               "?": 1029, "curtain": 2000, "chair": 2001}
    inv = {i: t for t, i in special.items()}
    vocab = {inv.get(i, f"[unused{i}]"): i for i in range(30522)}  # bert-base-uncased's size
    proc = GroundingDinoProcessor(image_processor=GroundingDinoImageProcessorPil(),
                                  tokenizer=BertTokenizerFast(vocab=vocab))
    torch.manual_seed(0)
    GroundingDinoForObjectDetection(GroundingDinoConfig()).save_pretrained(path)
    proc.save_pretrained(path)


def save_owlv2(path: Path) -> None:
    """OWLv2 base/16's architecture at 960 px (random weights) and a CLIP-sized tokenizer
    (end-of-text the highest id, as OWL's text pooling needs)."""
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
        vocab[c + "</w>"] = len(vocab)
    while len(vocab) < 49406:
        vocab[f"<unused{len(vocab)}>"] = len(vocab)
    vocab["<|startoftext|>"], vocab["<|endoftext|>"] = 49406, 49407
    tok = CLIPTokenizerFast(vocab=vocab, merges=[], pad_token="!", model_max_length=16)
    proc = Owlv2Processor(image_processor=Owlv2ImageProcessorPil(), tokenizer=tok)
    cfg = Owlv2Config(vision_config={"image_size": 960})
    torch.manual_seed(0)
    Owlv2ForObjectDetection(cfg).save_pretrained(path)
    proc.save_pretrained(path)


def time_detect(det, image: np.ndarray, repeats: int, cuda: bool) -> list[float]:
    """Seconds per ``detect`` call, after one warm-up call."""
    det.detect(image, PROMPTS)
    out = []
    for _ in range(repeats):
        if cuda:
            torch.cuda.synchronize()
        t = time.perf_counter()
        det.detect(image, PROMPTS)
        if cuda:
            torch.cuda.synchronize()
        out.append(time.perf_counter() - t)
    return out


def _nav_frames(image: np.ndarray):
    """A 720-beam scan on a 3 m circle in an empty 20 m map, with ``image`` (copied per frame,
    as a driver hands a new buffer each time)."""
    from travnav.costmap import Costmap2D, CostmapConfig, LayeredCostmap
    from travnav.frames import Frame
    from travnav.geometry import T_OPTICAL_FROM_BODY, PinholeCamera

    h, w = image.shape[:2]
    cam = PinholeCamera(fx=w / 2, fy=w / 2, cx=w / 2 - 0.5, cy=h / 2 - 0.5, width=w, height=h)
    a = np.linspace(-np.pi, np.pi, 720, endpoint=False)
    pts = np.stack([3 * np.cos(a), 3 * np.sin(a), np.zeros_like(a)], axis=1)
    hit = np.ones(len(pts), bool)

    def costmap() -> LayeredCostmap:
        return LayeredCostmap(Costmap2D.filled(400, 400, 0.05, -10.0, -10.0, value=0),
                              CostmapConfig(min_obstacle_height=-1.0))

    def frame(k: int) -> Frame:
        return Frame(k + 1, image.copy(), cam, pts, hit, np.eye(4), T_OPTICAL_FROM_BODY)

    return costmap, frame


def scan_rates(det, image: np.ndarray, seconds: float, name: str) -> list[tuple[str, float, str]]:
    """Scans per second of Navigator.process with no detector, the detector in line, and the
    detector on a worker thread."""
    from travnav.instruction.types import Landmark, ParseResult
    from travnav.navigator import Navigator

    costmap, frame = _nav_frames(image)
    parse = ParseResult("go through the curtain and watch out for the chair",
                        (Landmark("curtain", True), Landmark("chair", False)))
    out = []
    for label, nav in (("no detector (LiDAR only, the reference)", Navigator(costmap())),
                       (f"{name} in process() (synchronous)",
                        Navigator(costmap(), det, parse=parse)),
                       (f"{name} on a worker thread (async_detection)",
                        Navigator(costmap(), det, parse=parse, async_detection=True))):
        n, judged, t0 = 0, 0, time.perf_counter()
        with nav:
            while time.perf_counter() - t0 < seconds:
                fr = nav.process(frame(n))
                judged += (fr.mode == "sync" and bool(nav.prompts)) + len(fr.late)
                n += 1
            hz = n / (time.perf_counter() - t0)
            nav.drain(120.0)  # let the running detection finish before the worker is joined
            st = nav.async_stats
            note = "" if not nav.prompts else f"{judged} frames judged"
            if st is not None:
                note += f", {st.runner.dropped} stale frames dropped"
        out.append((label, hz, note))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3, help="timed calls per row (default 3)")
    ap.add_argument("--backends", nargs="+", default=["grounding-dino", "owlv2"],
                    choices=["grounding-dino", "owlv2"])
    ap.add_argument("--devices", nargs="+", default=None, choices=["cpu", "cuda"],
                    help="default: cpu, and cuda when available")
    ap.add_argument("--rate-s", type=float, default=20.0,
                    help="seconds per scan-rate run (default 20; 0 skips them)")
    args = ap.parse_args()
    devices = args.devices or (["cpu", "cuda"] if torch.cuda.is_available() else ["cpu"])
    image = test_image()
    print(f"torch {torch.__version__}, {torch.get_num_threads()} CPU threads"
          + (f", {torch.cuda.get_device_name()}" if torch.cuda.is_available() else ", no CUDA"))
    print(f"image 640x480, prompts {PROMPTS}, {args.repeats} timed calls after 1 warm-up\n")
    rows = []
    rates: list[tuple[str, float, str]] = []
    with tempfile.TemporaryDirectory(prefix="travnav-bench-") as tmp:
        for backend in args.backends:
            d = Path(tmp) / backend
            t = time.perf_counter()
            (save_grounding_dino if backend == "grounding-dino" else save_owlv2)(d)
            build = time.perf_counter() - t
            for device in devices:
                for fp16 in ([True, False] if device == "cuda" else [False]):
                    t = time.perf_counter()
                    det = get_detector(backend, model=d, device=device, fp16=fp16)
                    load = time.perf_counter() - t
                    n_params = sum(p.numel() for p in det.model.parameters())
                    ts = time_detect(det, image, args.repeats, device == "cuda")
                    rows.append((backend, f"{n_params / 1e6:.0f}M", device,
                                 "fp16" if fp16 else "fp32", f"{load:.1f}",
                                 f"{1e3 * statistics.median(ts):.0f}",
                                 f"{1e3 * min(ts):.0f}"))
                    del det
                    if device == "cuda":
                        torch.cuda.empty_cache()
            print(f"{backend}: built and saved in {build:.1f} s")
            if args.rate_s > 0 and not rates:
                rates = scan_rates(get_detector(backend, model=d, device=devices[0]), image,
                                   args.rate_s, backend)
    head = ("backend", "params", "device", "dtype", "load s", "median ms", "min ms")
    widths = [max(len(str(r[i])) for r in [head, *rows]) for i in range(len(head))]
    print()
    print(" | ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)))
    print("-|-".join("-" * w for w in widths))
    for r in rows:
        print(" | ".join(str(v).ljust(w) for v, w in zip(r, widths, strict=True)))
    if rates:
        print(f"\nnavigator scan-update rate, 720-beam scan + 640x480 image, {args.rate_s:.0f} s "
              f"each:")
        for label, hz, note in rates:
            print(f"  {label:44s} {hz:8.1f} scans/s  {note}")


if __name__ == "__main__":
    main()
