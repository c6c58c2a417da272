"""Score an instruction backend on a labelled JSONL file.

    python benchmarks/instructions.py FILE.jsonl [--backend rules|openai] [--model M]
                                       [--base-url URL] [--no-reference]

Each line is {"text": ..., "expect": [[name, 1|0, "optional"?], ...]}. Landmarks match when
their head nouns agree (plural-insensitive) and their modifiers do not contradict. Figures:
exact-match rate per instruction; missed (required label not predicted), wrong attribute,
extra (predicted, not labelled); false traversables by the strict rule: a predicted
traversable landmark that no traversable label names exactly or less specifically ("curtain"
predicted for the label "red curtain" is one: its prompt also finds the blue curtain), the
safety figure, which must be 0. The same run scores a
named reference, "keyword baseline" (the word after each "the"; traversable iff "through"
comes right before), so the backend's figures are read against it.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from rich.console import Console
from rich.table import Table

from travnav.instruction import Landmark, ParseResult, get_parser
from travnav.instruction.matching import names_match
from travnav.names import covers


@dataclass
class Score:
    n: int = 0
    exact: int = 0
    missed: int = 0
    wrong_attribute: int = 0
    extra: int = 0
    false_traversable: int = 0
    labelled: int = 0
    seconds: float = 0.0
    failures: list[str] = field(default_factory=list)


def strict_false_traversables(expect: list, got: tuple[Landmark, ...]) -> list[Landmark]:
    """Predicted traversable landmarks that no traversable label covers: the label's head and
    every label modifier must be in the predicted name (exact or more specific is safe)."""
    allowed = [e[0] for e in expect if e[1]]
    return [lm for lm in got if lm.traversable and not any(covers(a, lm.name) for a in allowed)]


def score_one(expect: list, got: tuple[Landmark, ...]) -> tuple[list[str], int, int, int, int]:
    """Problems for one instruction, and (missed, wrong, extra, strict false traversable)."""
    used: set[int] = set()
    problems: list[str] = []
    missed = wrong = 0
    order = sorted(expect, key=lambda e: len(e) > 2 and e[2] == "optional")
    for e in order:
        name, attr = e[0], bool(e[1])
        optional = len(e) > 2 and e[2] == "optional"
        k = next((k for k, lm in enumerate(got) if k not in used and names_match(lm.name, name)),
                 None)
        if k is None:
            if not optional:
                missed += 1
                problems.append(f"missed {name!r}")
            continue
        used.add(k)
        if got[k].traversable != attr:
            wrong += 1
            problems.append(f"wrong attribute {got[k].name!r}: got {int(got[k].traversable)}, "
                            f"label {int(attr)}")
    extra = 0
    for k, lm in enumerate(got):
        if k not in used:
            extra += 1
            problems.append(f"extra {lm.name!r} ({int(lm.traversable)})")
    strict = strict_false_traversables(expect, got)
    for lm in strict:
        problems.append(f"FALSE TRAVERSABLE {lm.name!r}")
    return problems, missed, wrong, extra, len(strict)


def evaluate(rows: list[dict], parse: Callable[[str], ParseResult]) -> Score:
    s = Score()
    for row in rows:
        t0 = time.perf_counter()
        res = parse(row["text"])
        s.seconds += time.perf_counter() - t0
        problems, missed, wrong, extra, ft = score_one(row["expect"], res.landmarks)
        s.n += 1
        s.labelled += sum(1 for e in row["expect"] if not (len(e) > 2 and e[2] == "optional"))
        s.missed += missed
        s.wrong_attribute += wrong
        s.extra += extra
        s.false_traversable += ft
        if problems:
            got = ", ".join(f"{lm.name}={int(lm.traversable)}" for lm in res.landmarks)
            s.failures.append(f"{row['text']}\n    got [{got}]\n    " + "; ".join(problems))
        else:
            s.exact += 1
    return s


def keyword_baseline(text: str) -> ParseResult:
    """The named reference: the word after each "the", traversable iff "through" precedes."""
    words = re.findall(r"[A-Za-z']+", text)
    lms = []
    for k, w in enumerate(words[:-1]):
        if w.lower() == "the":
            trav = k > 0 and words[k - 1].lower() in ("through", "thru")
            lms.append(Landmark(words[k + 1].lower(), trav))
    return ParseResult(text, tuple(lms), None)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", type=Path)
    ap.add_argument("--backend", default="rules", choices=["rules", "openai"])
    ap.add_argument("--model", default=None)
    ap.add_argument("--base-url", default=None)
    ap.add_argument("--no-reference", action="store_true")
    args = ap.parse_args(argv)
    rows = [json.loads(line) for line in args.file.read_text().splitlines() if line.strip()]
    options = {}
    if args.backend == "openai":
        options = {k: v for k, v in (("model", args.model), ("base_url", args.base_url)) if v}
    parser = get_parser(args.backend, **options)
    runs = [(args.backend, evaluate(rows, parser.parse))]
    if not args.no_reference:
        runs.append(("keyword baseline (reference)", evaluate(rows, keyword_baseline)))
    con = Console()
    for name, s in runs[:1]:
        con.print(f"[bold]{name}: per-instruction misses ({len(s.failures)})[/bold]")
        for f in s.failures:
            con.print(f"  {f}", highlight=False, markup=False)
    table = Table(title=f"{args.file.name}: {len(rows)} instructions")
    for col in ("backend", "exact match", "missed", "wrong attribute", "extra",
                "false traversable (strict)", "ms / instruction"):
        table.add_column(col, justify="right" if col != "backend" else "left")
    for name, s in runs:
        table.add_row(name, f"{s.exact}/{s.n} ({100 * s.exact / max(s.n, 1):.0f}%)",
                      f"{s.missed}/{s.labelled}", str(s.wrong_attribute), str(s.extra),
                      str(s.false_traversable), f"{1000 * s.seconds / max(s.n, 1):.2f}")
    con.print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
