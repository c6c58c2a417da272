"""How every command reports a problem: one line on stderr, ``travnav CMD: error: ...`` for a
:class:`~travnav.errors.TravnavError` (exit 1) and ``travnav CMD: warning: ...`` for each
:class:`~travnav.errors.TravnavWarning` (a setting that is accepted but likely wrong), shown
once. The warning handler is installed for every command by the application's callback
(:mod:`travnav.cli._app`), so a new command gets it without a line of its own."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import typer

from travnav.errors import TravnavWarning

EXIT_BAD_INPUT = 1


def one_line(text: object) -> str:
    """``text`` with its whitespace (newlines of a YAML error, say) folded to single spaces."""
    return " ".join(str(text).split())


def warning_line(command: str | None, message: object) -> str:
    """``travnav CMD: warning: MESSAGE`` (``travnav: warning: ...`` without a command)."""
    return f"{_prog(command)}: warning: {one_line(message)}"


def error_line(command: str | None, message: object) -> str:
    """``travnav CMD: error: MESSAGE``."""
    return f"{_prog(command)}: error: {one_line(message)}"


def fail(command: str | None, message: object, code: int = EXIT_BAD_INPUT) -> typer.Exit:
    """Print :func:`error_line` on stderr and return the ``typer.Exit(code)`` to raise."""
    typer.echo(error_line(command, message), err=True)
    return typer.Exit(code)


def _prog(command: str | None) -> str:
    return f"travnav {command}" if command else "travnav"


@contextmanager
def travnav_warnings(command: str | None) -> Iterator[None]:
    """For the block: each distinct :class:`TravnavWarning` printed once, as
    :func:`warning_line` on stderr; other warnings as Python shows them. The previous filters
    and handler are restored after."""

    seen: set[str] = set()  # "once" by our own record: Python's once-registry outlives
    # catch_warnings, so a second command in one process (a test) would print nothing

    def show(message: Warning | str, category: type[Warning], filename: str, lineno: int,
             file: Any = None, line: str | None = None) -> None:
        if issubclass(category, TravnavWarning):
            text = warning_line(command, message)
            if text not in seen:
                seen.add(text)
                typer.echo(text, err=True)
        else:
            previous(message, category, filename, lineno, file, line)

    with warnings.catch_warnings():
        previous = warnings.showwarning
        warnings.simplefilter("always", TravnavWarning)
        warnings.showwarning = show
        yield
