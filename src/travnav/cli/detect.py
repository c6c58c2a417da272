"""``travnav detect``: find landmarks in one image with a real open-vocabulary detector.

    travnav detect IMAGE --landmarks "curtain,chair" [--traversable "curtain"]
                   [--backend grounding-dino|owlv2] [--model DIR] [--threshold T]
                   [--device auto|cpu|cuda] [--json] [--png OUT.png]

Prints the boxes (``--json``: one object with each detection's label, landmark index, cx cy
w h in pixels and score) and with ``--png`` draws them over the image, traversable landmarks
orange and untraversable red as the paper draws them, with a legend. The model comes from
``--model DIR`` or the local Hugging Face cache, never from the network (docs/detectors.md).

Exit codes: 0 done (also when nothing was found), 1 bad input, a missing model or a backend
error (one line on stderr).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer

from travnav.cli._app import app
from travnav.cli._output import fail

EXIT_ERROR = 1
BACKENDS = ("grounding-dino", "owlv2")
ORANGE = (255, 140, 0)  # the colours of travnav.sim.figures (the paper's)
RED = (220, 20, 20)


@app.command("detect")
def detect_command(
    image: Annotated[Path, typer.Argument(help="An image file (PNG, JPEG, ...).")],
    landmarks: Annotated[str, typer.Option(
        "--landmarks", help='Comma-separated landmark names, e.g. "curtain,chair".')],
    traversable: Annotated[str, typer.Option(
        "--traversable", help="Comma-separated landmarks the robot may pass (drawn orange; "
                              "the others red).")] = "",
    backend: Annotated[str, typer.Option(help="grounding-dino (default) or owlv2.")
                       ] = "grounding-dino",
    model: Annotated[str | None, typer.Option(
        help="A model directory or a repo id in the local Hugging Face cache (default: "
             "IDEA-Research/grounding-dino-tiny / google/owlv2-base-patch16-ensemble).")
    ] = None,
    threshold: Annotated[float | None, typer.Option(
        help="Box score threshold (default: grounding-dino 0.35, owlv2 0.1).")] = None,
    text_threshold: Annotated[float | None, typer.Option(
        help="grounding-dino: token threshold (default 0.25).")] = None,
    device: Annotated[str, typer.Option(help="auto, cpu or cuda (fp16 on cuda).")] = "auto",
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    png: Annotated[Path | None, typer.Option(
        "--png", help="Write the image with the boxes and a legend to this PNG.")] = None,
) -> None:
    """Detect landmarks in IMAGE (Grounding DINO or OWLv2, offline)."""
    from travnav.errors import TravnavError

    try:
        names, trav = _landmarks(landmarks, traversable)
        if png is not None:
            from travnav.cli._outdir import check_file_path

            check_file_path(png, "--png")  # before the model is loaded
        if backend not in BACKENDS:
            raise TravnavError(f"--backend: expected one of {', '.join(BACKENDS)}, "
                               f"got {backend!r}")
        if text_threshold is not None and backend != "grounding-dino":
            raise TravnavError("--text-threshold applies to --backend grounding-dino only")
        rgb = _read_image(image)
        options: dict[str, Any] = {"device": device}
        for key, value in (("model", model), ("threshold", threshold),
                           ("text_threshold", text_threshold)):
            if value is not None:
                options[key] = value
        from travnav.perception import get_detector

        detector: Any = get_detector(backend, **options)
        dets = detector.detect(rgb, names)
        if png is not None:
            _write_png(png, rgb, dets, trav)
    except TravnavError as e:
        _fail(str(e))
    h, w = rgb.shape[:2]
    rows = [{"label": d.label, "landmark": d.prompt_index,
             "traversable": trav[d.prompt_index] if d.prompt_index is not None else False,
             "cx": round(d.cx, 2), "cy": round(d.cy, 2), "w": round(d.w, 2),
             "h": round(d.h, 2), "score": round(d.score, 4)} for d in dets]
    if as_json:
        out = {"image": str(image), "width": w, "height": h, "backend": backend,
               "model": detector.model_id, "device": detector.device,
               "landmarks": [{"index": k, "name": n, "traversable": t}
                             for k, (n, t) in enumerate(zip(names, trav, strict=True))],
               "detections": rows, "dropped": detector.last_dropped}
        if png is not None:
            out["png"] = str(png)
        typer.echo(json.dumps(out, ensure_ascii=False))
        return
    typer.echo(f"{image} ({w}x{h}): {backend} {detector.model_id} on {detector.device}, "
               f"{len(rows)} detection(s), {detector.last_dropped} dropped")
    for r in rows:
        state = "traversable" if r["traversable"] else "untraversable"
        typer.echo(f"  [{r['landmark']}] {r['label']} ({state}): cx {r['cx']:.1f} "
                   f"cy {r['cy']:.1f} w {r['w']:.1f} h {r['h']:.1f} score {r['score']:.3f}")
    if png is not None:
        typer.echo(f"wrote {png}")


def _landmarks(landmarks: str, traversable: str) -> tuple[list[str], list[bool]]:
    """The landmark names and, per name, whether --traversable lists it."""
    from travnav.errors import TravnavError
    from travnav.names import normalise

    names = [n.strip() for n in landmarks.split(",") if n.strip()]
    if not names:
        raise TravnavError('--landmarks: give at least one name, e.g. "curtain,chair"')
    keys = [normalise(n) for n in names]
    for k, key in enumerate(keys):
        if not key:
            raise TravnavError(f"--landmarks: {names[k]!r} is not a landmark name")
        if key in keys[:k]:
            raise TravnavError(f"--landmarks: {names[k]!r} is listed twice")
    trav = [False] * len(names)
    for t in (t.strip() for t in traversable.split(",") if t.strip()):
        if normalise(t) not in keys:
            raise TravnavError(f"--traversable: {t!r} is not one of --landmarks "
                               f"({', '.join(names)})")
        trav[keys.index(normalise(t))] = True
    return names, trav


def _read_image(path: Path) -> Any:
    """The file as an (H, W, 3) uint8 RGB array (palette, grey and alpha images converted)."""
    import numpy as np
    from PIL import Image, UnidentifiedImageError

    from travnav.errors import InputError

    if not path.is_file():
        raise InputError(f"{path}: image file not found")
    try:
        with Image.open(path) as im:
            return np.asarray(im.convert("RGB"))
    except (UnidentifiedImageError, OSError, ValueError, Image.DecompressionBombError) as e:
        raise InputError(f"{path}: not a readable image ({e})") from None


def _write_png(path: Path, rgb: Any, dets: list, traversable: list[bool]) -> None:
    """The image with one outlined, labelled box per detection and a legend."""
    from PIL import Image, ImageDraw


    img = Image.fromarray(rgb)
    d = ImageDraw.Draw(img)
    h, w = rgb.shape[:2]
    lw = max(2, round(min(h, w) / 200))
    for det in sorted(dets, key=lambda x: x.score):  # the best on top
        k = det.prompt_index
        col = ORANGE if k is not None and traversable[k] else RED
        x0, y0, x1, y1 = det.xyxy
        d.rectangle([x0, y0, max(x0, x1 - 1), max(y0, y1 - 1)], outline=col, width=lw)
        text = f"{det.label} {det.score:.2f}"
        tx, ty = x0 + lw + 1, (y0 - 12 if y0 >= 12 else y0 + lw + 1)
        box = d.textbbox((tx, ty), text)
        d.rectangle(box, fill=(0, 0, 0))
        d.text((tx, ty), text, fill=col)
    entries = (("traversable", ORANGE), ("untraversable", RED))
    width = max(d.textbbox((0, 0), t)[2] for t, _ in entries) + 30
    d.rectangle([4, 4, 4 + width, 8 + 16 * len(entries)], fill=(255, 255, 255),
                outline=(0, 0, 0))
    for i, (text, col) in enumerate(entries):
        y = 8 + 16 * i
        d.rectangle([9, y + 2, 21, y + 12], fill=col)
        d.text((26, y + 1), text, fill=(0, 0, 0))
    import io

    from travnav.cli._outdir import write_atomic

    buf = io.BytesIO()
    img.save(buf, format="PNG")
    write_atomic(path, buf.getvalue(), "--png")  # never a truncated PNG


def _fail(message: str) -> NoReturn:
    raise fail("detect", message, EXIT_ERROR)
