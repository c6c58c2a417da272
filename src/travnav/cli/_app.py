"""The typer application every command module registers on."""

import typer

app = typer.Typer(
    name="travnav",
    help="Navigate through obstacles you are told you may pass (action-aware costmap + A*).",
    no_args_is_help=True,
    add_completion=False,
)


@app.callback()
def _root() -> None:
    """travnav: language -> detection -> LiDAR segmentation -> action-aware costmap -> A*."""
