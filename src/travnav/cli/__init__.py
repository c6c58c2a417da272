"""travnav's command line: a thin layer over the library. One module per command group;
heavy imports happen inside the commands so ``travnav --help`` stays fast."""

from __future__ import annotations

import importlib

from travnav.cli._app import app

# Each name is a module of this package that registers its commands on ``app``.
_COMMAND_MODULES: tuple[str, ...] = ("plan", "demo", "parse", "bag", "detect", "eval", "ros")

for _name in _COMMAND_MODULES:
    importlib.import_module(f"travnav.cli.{_name}")


def main() -> None:
    """Console-script entry point."""
    app()


__all__ = ["app", "main"]
