"""The typer application every command module registers on."""

import typer

from travnav.cli._output import travnav_warnings

app = typer.Typer(
    name="travnav",
    help="Navigate through obstacles you are told you may pass (action-aware costmap + A*).",
    no_args_is_help=True,
    add_completion=False,
)


@app.callback()
def _root(ctx: typer.Context) -> None:
    """travnav: language -> detection -> LiDAR segmentation -> action-aware costmap -> A*."""
    # every command shows each TravnavWarning once as "travnav CMD: warning: ..." (stderr)
    ctx.with_resource(travnav_warnings(ctx.invoked_subcommand))
