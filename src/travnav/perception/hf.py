"""What the Hugging Face transformers detectors (``grounding_dino``, ``owlv2``) share: lazy
imports of torch and transformers, offline model resolution, device and precision choice, the
image and prompt contract, and the box conversion to :class:`Detection`.

Models are never downloaded: ``model`` is a local directory (what ``save_pretrained`` or
``hf download --local-dir`` writes) or a Hugging Face repo id that is already in the local
cache (``$HF_HOME/hub``, ``$HF_HUB_CACHE``), resolved with ``local_files_only=True``. Importing
this module imports neither torch nor transformers: they load when a detector is built, so
``travnav.perception`` stays light for the simulator and the CLI.
"""

from __future__ import annotations

import importlib
import json
import math
import os
import re
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from travnav.errors import BackendError, ConfigError, InputError, ModelNotFoundError
from travnav.perception.types import Detection, check_rgb

#: How to install the optional dependencies of the transformers backends.
INSTALL_HINT = 'pip install -e ".[vlm]"'
DEVICES = ("auto", "cpu", "cuda")
_REPO_ID_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*/[A-Za-z0-9][A-Za-z0-9._-]*$")


def import_vlm() -> tuple[Any, Any]:
    """(torch, transformers), imported now; a clear error naming the extra when missing."""
    try:
        torch = importlib.import_module("torch")
        transformers = importlib.import_module("transformers")
    except ImportError as e:
        raise ModelNotFoundError(f"the transformers detectors need torch and transformers, "
                                 f"which are not installed ({e}); install them with "
                                 f"{INSTALL_HINT}") from None
    return torch, transformers


def _how_to_get(model_id: str) -> str:
    return (f"on a machine with network access run `hf download {model_id} --local-dir DIR` "
            f"(or plain `hf download {model_id}` to fill the Hugging Face cache), copy DIR or "
            f"the cache ($HF_HOME/hub) here, then pass the directory (--model DIR to travnav "
            f"detect, --detector-model DIR to run/demo/bag, model=DIR in Python) or the repo id "
            f"{model_id!r} with HF_HOME pointing at the cache; travnav never downloads models")


def resolve_model(model: str | os.PathLike[str], *, default_id: str,
                  cache_dir: str | os.PathLike[str] | None = None) -> Path:
    """The local directory of ``model``: an existing directory, or a repo id ("org/name")
    looked up in the Hugging Face cache only (``cache_dir`` or the default cache).

    Raises ModelNotFoundError naming the model id and the download command when neither
    exists, or when the directory holds no ``config.json``.
    """
    text = os.fspath(model)
    path = Path(text).expanduser()
    if path.is_dir():
        if not (path / "config.json").is_file():
            raise ModelNotFoundError(f"{path}: not a Hugging Face model directory (no "
                                     f"config.json); {_how_to_get(default_id)}")
        return path
    if path.exists():
        raise ModelNotFoundError(f"{path}: is a file, expected a model directory; "
                                 f"{_how_to_get(default_id)}")
    if not _REPO_ID_RE.match(text):
        raise ModelNotFoundError(f"{path}: no such model directory; {_how_to_get(default_id)}")
    try:
        hub = importlib.import_module("huggingface_hub")
    except ImportError as e:
        raise ModelNotFoundError(f"huggingface_hub is not installed ({e}); install it with "
                                 f"{INSTALL_HINT}") from None
    try:
        found = hub.snapshot_download(text, local_files_only=True,
                                      cache_dir=None if cache_dir is None else str(cache_dir))
    except Exception as e:  # LocalEntryNotFoundError, or a broken cache entry
        where = cache_dir if cache_dir is not None else hub.constants.HF_HUB_CACHE
        raise ModelNotFoundError(f"model {text!r}: not a local directory and not in the Hugging "
                                 f"Face cache {where} ({type(e).__name__}); "
                                 f"{_how_to_get(text)}") from None
    snap = Path(found)
    if not (snap / "config.json").is_file():
        raise ModelNotFoundError(f"model {text!r}: the cached snapshot {snap} has no "
                                 f"config.json (an incomplete download?); {_how_to_get(text)}")
    return snap


def check_model_type(model_dir: Path, expected: str, backend: str) -> dict[str, Any]:
    """The model's config.json, after checking its ``model_type`` is ``expected`` (an OWLv2
    directory given to the Grounding DINO backend is a ConfigError, not a load traceback)."""
    cfg_path = model_dir / "config.json"
    try:
        cfg = json.loads(cfg_path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise ConfigError(f"cannot read the model config ({e})", source=str(cfg_path)) from None
    if not isinstance(cfg, dict) or cfg.get("model_type") != expected:
        got = cfg.get("model_type") if isinstance(cfg, dict) else cfg
        raise ConfigError(f"the {backend} backend needs a {expected!r} model", field="model_type",
                          source=str(cfg_path), value=got)
    return cfg


def pick_device(device: str, torch: Any) -> str:
    """``auto`` -> cuda when available, else cpu; ``cuda`` (or ``cuda:N``) must be available."""
    if not isinstance(device, str):
        raise ConfigError(f"expected one of {DEVICES} or cuda:N", field="device", value=device)
    d = device.strip().lower()
    if d == "auto":
        return "cuda" if torch.cuda.is_available() else "cpu"
    if d == "cpu":
        return d
    if d == "cuda" or re.fullmatch(r"cuda:\d+", d):
        if not torch.cuda.is_available():
            raise ConfigError("CUDA is not available here (no GPU, or a CPU-only torch build); "
                              "use --device cpu or auto", field="device", value=device)
        return d
    raise ConfigError(f"expected one of {DEVICES} or cuda:N", field="device", value=device)


def pick_dtype(fp16: bool | None, device: str, torch: Any) -> Any:
    """float16 on cuda by default (half the memory, tensor cores), float32 on cpu, where
    half-precision kernels are slow or missing; fp16=True on cpu is refused."""
    half = device.startswith("cuda") if fp16 is None else bool(fp16)
    if half and not device.startswith("cuda"):
        raise ConfigError("fp16 runs only on cuda", field="fp16", value=fp16)
    return torch.float16 if half else torch.float32


def check_threshold(value: float, name: str) -> float:
    """A probability threshold in [0, 1)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError("must be a number in [0, 1)", field=name, value=value) from None
    if not (math.isfinite(v) and 0.0 <= v < 1.0):
        raise ConfigError("must be a number in [0, 1)", field=name, value=value)
    return v


def check_prompts(prompts: Sequence[str]) -> list[str]:
    """The prompts as a list of non-empty strings (each a landmark name)."""
    if isinstance(prompts, str) or not isinstance(prompts, Sequence):
        raise InputError(f"prompts: expected a list of landmark names, got "
                         f"{type(prompts).__name__}")
    out = list(prompts)
    for k, p in enumerate(out):
        if not isinstance(p, str) or not p.strip():
            raise InputError(f"prompts[{k}]: expected a non-empty landmark name, got {p!r}")
    return out


def to_detections(xyxy: np.ndarray, scores: np.ndarray, indices: np.ndarray,
                  prompts: Sequence[str], width: int, height: int,
                  drops: Counter[str]) -> list[Detection]:
    """Pixel boxes (N, 4) x0 y0 x1 y1 -> Detections, clipped to the image (0..W, 0..H).

    A box that is not finite or has no area left inside the image is dropped and counted
    under ``drops["outside"]``; the result is sorted by score, highest first.
    """
    out: list[Detection] = []
    for (x0, y0, x1, y1), s, k in zip(xyxy.tolist(), scores.tolist(), indices.tolist(),
                                      strict=True):
        if not all(math.isfinite(v) for v in (x0, y0, x1, y1, s)):
            drops["outside"] += 1
            continue
        x0, x1 = min(max(x0, 0.0), float(width)), min(max(x1, 0.0), float(width))
        y0, y1 = min(max(y0, 0.0), float(height)), min(max(y1, 0.0), float(height))
        if x1 <= x0 or y1 <= y0:
            drops["outside"] += 1
            continue
        out.append(Detection.from_xyxy(prompts[int(k)], x0, y0, x1, y1, float(s),
                                       prompt_index=int(k)))
    out.sort(key=lambda d: -d.score)
    return out


def cxcywh_to_xyxy(boxes: np.ndarray) -> np.ndarray:
    """(N, 4) centre/size boxes -> corner boxes, in the same units."""
    cx, cy, w, h = boxes[:, 0], boxes[:, 1], boxes[:, 2], boxes[:, 3]
    return np.stack([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2], axis=1)


class HFDetector:
    """Base of the transformers detectors: model loading, devices, ``detect`` /
    ``detect_batch`` over ``_detect_chunk`` (one forward pass per chunk of images).

    After each call, ``last_dropped`` counts the boxes above the score threshold that were not
    returned and ``last_drop_reasons`` why (``unmatched``: no requested landmark; ``merged``:
    several and ``merged="drop"``; ``outside``: no area inside the image).
    """

    #: The transformers ``model_type`` a model directory must have.
    model_type: str = ""
    #: The repo id used when ``model`` is not given.
    default_model: str = ""
    #: The backend name in messages.
    backend: str = ""

    def __init__(self, model: str | os.PathLike[str] | None = None, *, device: str = "auto",
                 fp16: bool | None = None, batch_size: int = 4,
                 cache_dir: str | os.PathLike[str] | None = None) -> None:
        if isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1:
            raise ConfigError("must be an integer >= 1", field="batch_size", value=batch_size)
        self.batch_size = batch_size
        self.torch, self.transformers = import_vlm()
        self.model_id = os.fspath(model) if model is not None else self.default_model
        self.model_dir = resolve_model(self.model_id, default_id=self.default_model,
                                       cache_dir=cache_dir)
        self.config = check_model_type(self.model_dir, self.model_type, self.backend)
        self.device = pick_device(device, self.torch)
        self.dtype = pick_dtype(fp16, self.device, self.torch)
        self.processor, self.model = self._load()
        self.last_dropped = 0
        self.last_drop_reasons: Counter[str] = Counter()

    def _classes(self) -> tuple[Any, Any]:
        """(processor class, model class) to load the directory with."""
        raise NotImplementedError

    def _load(self) -> tuple[Any, Any]:
        proc_cls, model_cls = self._classes()
        d = str(self.model_dir)
        try:
            processor = proc_cls.from_pretrained(d, local_files_only=True)
            model = model_cls.from_pretrained(d, local_files_only=True, dtype=self.dtype)
        except OSError as e:  # missing weights, tokenizer or preprocessor files
            raise ModelNotFoundError(f"{d}: the {self.backend} model could not be loaded "
                                     f"({e}); {_how_to_get(self.default_model)}") from None
        except Exception as e:  # transformers raises ValueError/KeyError/RuntimeError
            raise BackendError(f"{d}: the {self.backend} model could not be loaded: "
                               f"{type(e).__name__}: {e}") from None
        return processor, model.to(self.device).eval()

    def detect(self, image: np.ndarray, prompts: list[str]) -> list[Detection]:
        """The detections of ``prompts`` in one (H, W, 3) uint8 RGB image."""
        return self.detect_batch([image], prompts)[0]

    def detect_batch(self, images: Sequence[np.ndarray],
                     prompts: list[str]) -> list[list[Detection]]:
        """``detect`` for each image (the same prompts), ``batch_size`` images per forward."""
        if isinstance(images, np.ndarray) or not isinstance(images, Sequence):
            raise InputError("images: expected a list of (H, W, 3) uint8 RGB arrays")
        imgs = [check_rgb(im, f"images[{i}]") for i, im in enumerate(images)]
        prompts = check_prompts(prompts)
        drops: Counter[str] = Counter()
        out: list[list[Detection]] = []
        if prompts:
            for i in range(0, len(imgs), self.batch_size):
                out.extend(self._detect_chunk(imgs[i:i + self.batch_size], prompts, drops))
        else:
            out = [[] for _ in imgs]
        self.last_drop_reasons = drops
        self.last_dropped = sum(drops.values())
        return out

    def _detect_chunk(self, images: list[np.ndarray], prompts: list[str],
                      drops: Counter[str]) -> list[list[Detection]]:
        raise NotImplementedError

    def _forward(self, inputs: Any) -> Any:
        """The model on ``inputs`` (a BatchFeature): moved to the device, floats cast to the
        model's precision, no autograd."""
        torch = self.torch
        moved = {}
        for k, v in inputs.items():
            if isinstance(v, torch.Tensor):
                v = v.to(self.device)
                if v.is_floating_point():
                    v = v.to(self.dtype)
            moved[k] = v
        try:
            with torch.inference_mode():
                return self.model(**moved)
        except Exception as e:  # e.g. CUDA out of memory
            raise BackendError(f"{self.backend}: the forward pass failed: "
                               f"{type(e).__name__}: {e}") from None

    def __repr__(self) -> str:
        return (f"{type(self).__name__}(model={self.model_id!r}, device={self.device!r}, "
                f"dtype={str(self.dtype).removeprefix('torch.')})")


def pil_images(images: Sequence[np.ndarray]) -> list[Any]:
    """RGB arrays as PIL images (unambiguous channel order for the image processors, even for
    images 3 pixels wide)."""
    from PIL import Image

    return [Image.fromarray(im) for im in images]
