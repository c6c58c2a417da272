"""Argument pieces several commands share: "X,Y" points, comma-separated name lists and the
always-avoid option."""

from __future__ import annotations

import math
from typing import Annotated

import typer

from travnav.errors import InputError
from travnav.instruction.types import DEFAULT_AVOID

DEFAULT_AVOID_TEXT = ",".join(DEFAULT_AVOID)
#: Largest |coordinate| an "X,Y" option accepts (metres): far beyond any map (whose origin is
#: within 1e6 m), small enough that metres / resolution never overflows a cell index.
MAX_COORDINATE_M = 1e9
AvoidOption = Annotated[str, typer.Option(
    "--avoid", help="comma-separated objects always looked for and avoided ('' for none)")]


def parse_names(text: str) -> tuple[str, ...]:
    """The non-empty, stripped items of a comma-separated list ("person, chair")."""
    return tuple(n.strip() for n in text.split(",") if n.strip())


def parse_xy(text: str, option: str) -> tuple[float, float]:
    """An "X,Y" option in metres: two finite numbers, else an InputError naming ``option``."""
    parts = text.split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        x, y = float(parts[0]), float(parts[1])
    except ValueError:
        raise InputError(f"{option} must be X,Y in metres (two numbers), got {text!r}") from None
    if not (math.isfinite(x) and math.isfinite(y)):
        raise InputError(f"{option} must be finite, got {text!r}")
    if max(abs(x), abs(y)) > MAX_COORDINATE_M:
        raise InputError(f"{option} must be within +-{MAX_COORDINATE_M:g} m, got {text!r}")
    return x, y
