"""Shared helpers of the instruction parser's tests (imported as ``parsekit``, like
``bagkit``): a parse's landmark -> traversable mapping, and the check the fresh-set tests make."""

from __future__ import annotations

from travnav.instruction import parse_instruction


def attrs(text: str) -> dict[str, bool]:
    """The rules parser's landmark -> traversable mapping for ``text``."""
    return parse_instruction(text).attributes


def check(text: str, expected: dict[str, bool]) -> None:
    """Every expected name has its value and nothing else is traversable."""
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name, False) == value, (text, got)
    assert not any(v for k, v in got.items() if k not in expected), (text, got)
