"""`travnav eval`: the randomized benchmark (docs/eval.md)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from travnav.cli._app import app
from travnav.cli._output import fail

#: Local workers (a process pool or a local Ray) per CPU core at most: ``--workers 1000``
#: would start a thousand interpreters of a few hundred MB each.
MAX_WORKERS_PER_CORE = 4


@app.command("eval")
def eval_(
    out: Annotated[Path, typer.Option("--out", help="output folder (episodes.jsonl, "
                                      "summary.json, table.txt, PNGs, scenarios/)")],
    episodes: Annotated[int, typer.Option("--episodes", min=1, help="episodes to run")] = 100,
    seed: Annotated[int, typer.Option("--seed", min=0, help="suite seed")] = 0,
    noise: Annotated[list[str] | None, typer.Option(
        "--noise", help="detector noise spec, repeatable (e.g. none, "
                        "jitter=2,miss=0.2,split=0.5); each episode runs at each")] = None,
    ablation: Annotated[list[str] | None, typer.Option(
        "--ablation", help="masks, no-gates, no-avoid, depth-gate=M, no-depth-gate, "
                           "paper-evidence, no-thickness, rim-abstain, no-seam-gap, "
                           "condemn-undetected, no-gap-abstain, observe, dwell, no-retries, "
                           "no-hold (repeatable or comma-separated)")] = None,
    parser: Annotated[str, typer.Option("--parser", help="instruction parser backend")] = "rules",
    workers: Annotated[int, typer.Option("--workers", min=1, help="parallel workers")] = 1,
    ray_address: Annotated[str | None, typer.Option(
        "--ray-address", help="join an existing Ray cluster (ray start --head; KubeRay)")] = None,
    executor: Annotated[str, typer.Option(
        "--executor", help="auto (Ray if installed and workers > 1), ray, pool, serial")] = "auto",
    size: Annotated[str, typer.Option("--size", help="world size: default or small")] = "default",
    max_steps: Annotated[int | None, typer.Option(
        "--max-steps", min=1, help="cap every episode's step budget")] = None,
) -> None:
    """Run a seeded suite of generated episodes, baseline and action-aware, and report
    success, SPL and safety with 95% confidence intervals."""
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from travnav.errors import TravnavError
    from travnav.eval.report import table, write_outputs
    from travnav.eval.runner import Ablation, EvalOptions, choose_executor, run_suite

    console = Console()
    if not console.is_terminal:
        console = Console(width=max(console.width, 140))
    try:
        import os

        from travnav.cli._outdir import check_folder_path

        # a file, inside a file or read-only: refused before any work (eval writes into it)
        if check_folder_path(out).is_dir() and not os.access(out, os.W_OK | os.X_OK):
            raise TravnavError(f"--out: {str(out)!r} is not writable")
        cores = os.cpu_count() or 1
        if ray_address is None and workers > MAX_WORKERS_PER_CORE * cores:
            raise TravnavError(f"--workers {workers}: at most {MAX_WORKERS_PER_CORE * cores} "
                               f"on this machine ({cores} cores; each worker is a process "
                               "of a few hundred MB); more only with --ray-address")
        if executor not in ("auto", "ray", "pool", "serial"):
            raise TravnavError(f"--executor must be auto, ray, pool or serial, got {executor!r}")
        options = EvalOptions(episodes=episodes, seed=seed, noise=tuple(noise or ["none"]),
                              ablation=Ablation.parse(ablation or []), parser=parser,
                              size=size,  # type: ignore[arg-type]  # checked by EvalOptions
                              max_steps=max_steps)
        kind = choose_executor(executor, workers, ray_address)  # type: ignore[arg-type]
        console.print(f"{episodes} episodes x {len(options.noise)} noise level(s) x 2 modes, "
                      f"executor {kind}, {workers} worker(s)")
        with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                      TimeElapsedColumn(), TimeRemainingColumn(), console=console) as progress:
            task = progress.add_task("episodes", total=episodes)
            suite = run_suite(options, out, workers=workers,
                              executor=kind,  # type: ignore[arg-type]
                              ray_address=ray_address,
                              on_done=lambda d, n: progress.update(task, completed=d))
        summary = write_outputs(out, suite, options)
    except TravnavError as exc:  # one line on stderr, as every command
        raise fail("eval", exc) from None
    console.print(table(summary))
    errors = sum("error" in r for r in suite.records)
    console.print(f"{suite.episodes_per_s:.3f} episodes/s ({suite.wall_s:.1f} s, JIT warm-up "
                  f"{suite.warm_up_s:.1f} s); results in {out}; rerun one episode with the "
                  f"line's `rerun` command from {out}")
    if errors:
        console.print(f"[red]{errors} episode run(s) failed; see their 'error' field in "
                      f"episodes.jsonl[/red]")
        raise typer.Exit(1)
