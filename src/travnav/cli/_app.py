"""The typer application every command module registers on."""

from typing import Any

import typer
from typer.core import TyperGroup

from travnav.cli._output import EXIT_BAD_INPUT, error_line, travnav_warnings


class _UsageErrorIsBadInput(TyperGroup):
    """A usage error of any command (an unknown option, ``--max-steps 0``, a missing argument)
    is bad input like any other: one line ``travnav CMD: error: ...`` on stderr and exit 1,
    not click's framed message and exit 2, which ``plan`` and ``bag`` use for "no path" and
    "no usable frame"."""

    def invoke(self, ctx: Any) -> Any:
        try:
            return super().invoke(ctx)
        except typer.TyperException as exc:  # typer vendors click: its UsageError is one
            if getattr(exc, "exit_code", None) != 2 or not hasattr(exc, "format_message"):
                raise
            sub = getattr(exc, "ctx", None)
            path = sub.command_path if sub is not None else ctx.command_path
            command = path.removeprefix(ctx.command_path).strip() or None
            message = exc.format_message().rstrip(".")
            typer.echo(error_line(command, f"{message} (see '{path} --help')"), err=True)
            raise typer.Exit(EXIT_BAD_INPUT) from None


app = typer.Typer(
    name="travnav",
    help="Navigate through obstacles you are told you may pass (action-aware costmap + A*).",
    no_args_is_help=True,
    add_completion=False,
    cls=_UsageErrorIsBadInput,
)


@app.callback()
def _root(ctx: typer.Context) -> None:
    """travnav: language -> detection -> LiDAR segmentation -> action-aware costmap -> A*."""
    # every command shows each TravnavWarning once as "travnav CMD: warning: ..." (stderr)
    ctx.with_resource(travnav_warnings(ctx.invoked_subcommand))
