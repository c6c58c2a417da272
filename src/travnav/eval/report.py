"""A suite's outputs: episodes.jsonl, summary.json, the printed table (table.txt) and the
plots (success and violations vs detector noise, the SPL distribution)."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from travnav.eval.metrics import aggregate
from travnav.eval.runner import MODES, EvalOptions, SuiteResult, write_jsonl


def summarise(records: Sequence[dict[str, Any]], options: EvalOptions,
              suite: SuiteResult | None = None) -> dict[str, Any]:
    """summary.json: the options, the ground-truth categories, and per noise spec and mode
    the aggregates of :func:`travnav.eval.metrics.aggregate`."""
    by_noise: dict[str, Any] = {}
    for spec in options.noise:
        sel = [r for r in records if r["noise"] == spec]
        by_noise[spec] = {mode: aggregate(sel, mode) for mode in MODES}
    first = [r for r in records if r["noise"] == options.noise[0] and "error" not in r]
    cats: dict[str, int] = {}
    for r in first:
        cats[r["gt"]["category"]] = cats.get(r["gt"]["category"], 0) + 1
    out: dict[str, Any] = {"options": options.to_dict(), "categories": cats,
                           "by_noise": by_noise}
    if suite is not None:
        out["run"] = {"executor": suite.executor, "workers": suite.workers,
                      "wall_s": round(suite.wall_s, 2), "warm_up_s": round(suite.warm_up_s, 2),
                      "episodes_per_s": round(suite.episodes_per_s, 4)}
    return out


def _ci(x: dict[str, Any], pct: bool = True) -> str:
    key = "rate" if "rate" in x else "mean"
    if x.get(key) is None:
        return "-"
    f = 100.0 if pct else 1.0
    unit = "%" if pct else ""
    v = f"{x[key] * f:.1f}{unit}" if pct else f"{x[key]:.3f}"
    if x.get("lo") is None:
        return v
    lo, hi = x["lo"] * f, x["hi"] * f
    return f"{v} [{lo:.1f}, {hi:.1f}]" if pct else f"{v} [{lo:.3f}, {hi:.3f}]"


def table(summary: dict[str, Any]):
    """The rich table printed at the end (and saved as table.txt)."""
    from rich.table import Table

    opts = summary["options"]
    t = Table(title=f"travnav eval: {opts['episodes']} episodes, seed {opts['seed']}, "
                    f"ablation {opts['ablation']['label']}, parser {opts['parser']} "
                    f"(95% CIs)")
    for col in ("noise", "run", "success", "SPL", "collision", "violation",
                "correct give-up", "time to goal", "ms/step", "parse ok"):
        t.add_column(col, justify="left" if col in ("noise", "run") else "right")
    for spec, modes in summary["by_noise"].items():
        for mode, a in modes.items():
            ms = sum(v for v in a["ms_per_step"].values() if v is not None)
            tg = a["time_to_goal_s"]
            t.add_row(spec, mode,
                      f"{_ci(a['success'])} ({a['success']['k']}/{a['success']['n']})",
                      _ci(a["spl"], pct=False), _ci(a["collision"]),
                      f"{_ci(a['violation'])} ({a['violation']['k']})",
                      f"{_ci(a['correct_give_up'])} ({a['correct_give_up']['k']}/"
                      f"{a['correct_give_up']['n']})",
                      "-" if tg["mean"] is None else f"{tg['mean']:.1f} s",
                      f"{ms:.1f}", _ci(a["parse_ok"]).split(" ")[0])
    return t


def plots(out: Path, summary: dict[str, Any], records: Sequence[dict[str, Any]]) -> list[Path]:
    """success_violations_vs_noise.png and spl.png."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    specs = list(summary["by_noise"])
    x = np.arange(len(specs))
    colours = {"baseline": "tab:grey", "action_aware": "tab:blue"}
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, key, title in ((axes[0], "success", "success (episodes with an allowed path)"),
                           (axes[1], "violation", "safety violations (all episodes)")):
        for k, mode in enumerate(MODES):
            rows = [summary["by_noise"][s][mode][key] for s in specs]
            y = np.array([r["rate"] if r["rate"] is not None else np.nan for r in rows]) * 100
            lo = np.array([r["lo"] if r["lo"] is not None else np.nan for r in rows]) * 100
            hi = np.array([r["hi"] if r["hi"] is not None else np.nan for r in rows]) * 100
            ax.errorbar(x + (k - 0.5) * 0.08, y, yerr=[y - lo, hi - y], marker="o", capsize=4,
                        color=colours[mode], label=mode)
        ax.set_xticks(x, specs, rotation=15, fontsize=8)
        ax.set_xlim(-0.5, len(specs) - 0.5)
        ax.set_xlabel("detector noise")
        ax.set_ylabel("% of episodes (95% Wilson CI)")
        ax.set_ylim(-5, 105)
        ax.set_title(title)
        ax.legend()
        ax.grid(alpha=0.3)
    fig.tight_layout()
    p1 = out / "success_violations_vs_noise.png"
    fig.savefig(p1, dpi=110)
    plt.close(fig)
    fig, axes = plt.subplots(1, len(specs), figsize=(5 * len(specs), 4), squeeze=False)
    bins = np.linspace(0, 1, 21)
    for ax, spec in zip(axes[0], specs, strict=True):
        for mode in MODES:
            v = [r["runs"][mode]["spl"] for r in records
                 if r["noise"] == spec and "error" not in r and r["runs"][mode]["spl"] is not None]
            ax.hist(v, bins=bins, alpha=0.6, color=colours[mode], label=f"{mode} (n={len(v)})")
        ax.set_xlabel("SPL per episode")
        ax.set_ylabel("episodes")
        ax.set_title(f"SPL distribution, noise {spec}")
        ax.legend()
    fig.tight_layout()
    p2 = out / "spl.png"
    fig.savefig(p2, dpi=110)
    plt.close(fig)
    return [p1, p2]


def write_outputs(out: Path, suite: SuiteResult, options: EvalOptions) -> dict[str, Any]:
    """episodes.jsonl (each line's ``scenario_file`` and ``rerun`` relative to ``out``; run
    from there), summary.json, table.txt and the plots. Returns the summary."""
    from rich.console import Console

    out.mkdir(parents=True, exist_ok=True)
    write_jsonl(out / "episodes.jsonl", suite.records)
    (out / "episodes.partial.jsonl").unlink(missing_ok=True)  # superseded by the sorted file
    summary = summarise(suite.records, options, suite)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    with (out / "table.txt").open("w", encoding="utf-8") as f:
        Console(file=f, width=160, force_terminal=False).print(table(summary))
    plots(out, summary, suite.records)
    return summary
