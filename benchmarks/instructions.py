"""Score an instruction backend on a labelled JSONL file.

    python benchmarks/instructions.py FILE.jsonl [--backend rules|openai] [--model M]
                                       [--base-url URL] [--no-reference] [--no-gate]
    python benchmarks/instructions.py --gate-report
    python benchmarks/instructions.py --all [--no-gate]

``--all`` scores the rules on every labelled file (one row each, and the total); neither it
nor ``--gate-report`` reads a file named in :data:`SEALED` (held-out files to be run once by
someone else). ``--no-gate`` runs the rules without their evidence gate (stage 6,
``gate.py``), to measure it. ``--gate-report`` measures the gate: each check alone and all
together on every labelled file (exact matches, strict false traversables), and how many of
the strict false traversables that the fresh files' first runs recorded (``benchmarks/results/
instructions_*first_run.txt``) it would have demoted: it replays each recorded landmark
through the gate, with the noun phrases today's chunker reads in that text and the nearest
traversal word as its cue (an approximation: the recorded runs kept no cues).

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
from travnav.instruction import gate as gt
from travnav.instruction.matching import names_match
from travnav.instruction.rules import RulesParser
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


ROOT = Path(__file__).resolve().parent.parent
_CUE_WORDS = re.compile(r"\b(thr\w*|over|across|under|cross\w*|travers\w*|pushed|passable|"
                        r"fine to|use|take)\b")


def recorded_false_traversables() -> list[tuple[str, str, str, str]]:
    """(file, text, got, name) for each strict false traversable a first-run file recorded
    (rich wraps long lines: a line that does not start with two spaces continues one)."""
    out = []
    for f in sorted((ROOT / "benchmarks" / "results").glob("instructions_*first_run.txt")):
        lines = f.read_text().splitlines()
        start = next((i for i, ln in enumerate(lines) if ln.startswith("rules: per-")), None)
        if start is None:
            continue
        joined: list[str] = []
        for ln in lines[start + 1:]:
            if ln.startswith("  ") or not joined:
                joined.append(ln)
            elif ln.strip() and not re.match(r"^\s*[\u2500-\u257f]", ln):
                joined[-1] += " " + ln
        entries: list[dict[str, str]] = []
        for ln in joined:
            if ln.startswith("    got [") and entries:
                entries[-1]["got"] = ln.strip()[5:-1]
            elif ln.startswith("    ") and entries:
                entries[-1]["prob"] = entries[-1].get("prob", "") + ln.strip() + " "
            elif ln.startswith("  ") and not ln.startswith("   "):
                entries.append({"text": ln.strip()})
        for e in entries:
            for name in re.findall(r"FALSE\s+TRAVERSABLE ['\"](.*?)['\"](?:;|$|\s)",
                                   e.get("prob", "")):
                out.append((f.name, e["text"], e.get("got", ""), name))
    return out


def _replay(text: str, got: str, name: str, checks: frozenset[str]) -> bool:
    """Whether the gate demotes a recorded traversable ``name`` (see ``--gate-report``)."""
    a = RulesParser(evidence_gate=False).analyse(text)
    low = text.lower()
    k = low.find(name.lower())
    if k < 0:
        k = low.find(name.lower().split()[-1])
    span = (k, k + len(name)) if k >= 0 else None
    cue_m = None
    if span:
        sents = gt.sentences(text)
        s0, _ = gt._sentence_of(sents, span[0])
        cues = list(_CUE_WORDS.finditer(low))
        after = [m for m in cues if m.start() >= span[1]]
        before = [m for m in cues if m.end() <= span[0] and m.start() >= s0]
        pron = [m for m in after if re.match(r"\s+(it|them|those|that|these)\b",
                                             low[m.end():])]
        cue_m = pron[0] if pron else (before[-1] if before else (after[0] if after else None))
    cue = clause = None
    if cue_m:
        cue = cue_m.group()
        pv = re.search(r"([a-z']+)\s+$", low[:cue_m.start()])
        if pv and pv.group(1) not in ("the", "a", "and", "is", "are", "it's", "to"):
            cue = pv.group(1) + " " + cue
        pron_m = re.match(r"\s+(it|them|those|that|this|these)\b", low[cue_m.end():])
        s, e = gt._sentence_of(gt.sentences(text), cue_m.start())
        clause = text[s:e].strip() + (f" [{pron_m.group(1)} = {name}]" if pron_m else "")
    recorded = [x.rsplit("=", 1) for x in re.split(r", (?=[^,]*=)", got) if "=" in x]
    zero = {n.lower() for n, v in recorded if v == "0"}
    others = []
    for n, v in recorded:
        if n == name:
            continue
        j = low.find(n.lower())
        others.append(Landmark(n, v == "1", cue=cue if v == "1" else None,
                               span=(j, j + len(n)) if j >= 0 else None))
    # the roles of the recorded run are unknown: every noun phrase is free, except those the
    # run made untraversable
    nouns = [gt.Noun(n.name, n.span, n.inner, "avoid" if n.name.lower() in zero else "subject",
                     n.describes) for n in a.nouns]
    if span:
        nouns.append(gt.Noun(name, span))
    clauses = {o.name: clause for o in others if o.traversable and clause}
    if clause:
        clauses[name] = clause
    out = gt.gate(text, [Landmark(name, True, cue=cue, span=span), *others], nouns, clauses,
                  checks)
    return not out[0].traversable


#: Held-out files written to be run once, later, by someone else: never read by any mode
#: of this script until they are unsealed (listed here by name, so a glob never reaches them).
SEALED: frozenset[str] = frozenset()


def labelled_files() -> list[Path]:
    """Every labelled file of ``tests/data``, without the sealed ones."""
    return [f for f in sorted((ROOT / "tests" / "data").glob("instructions_*.jsonl"))
            if f.name not in SEALED]


def gate_report() -> None:
    files = labelled_files()
    rows = [json.loads(ln) for f in files for ln in f.read_text().splitlines() if ln.strip()]
    rules = RulesParser(evidence_gate=False)
    cache = []
    for row in rows:
        a = rules.analyse(row["text"])
        cache.append((row, a))
    recorded = recorded_false_traversables()
    base = sum(not score_one(r["expect"], a.result.landmarks)[0] for r, a in cache)
    base_ft = sum(score_one(r["expect"], a.result.landmarks)[4] for r, a in cache)
    table = Table(title=f"evidence gate: {len(rows)} labelled instructions, {len(recorded)} "
                        f"recorded first-run false traversables")
    for col in ("checks", "exact", "strict FT", "recorded FT demoted"):
        table.add_column(col, justify="right" if col != "checks" else "left")
    table.add_row("none (rules alone)", f"{base}/{len(rows)}", str(base_ft), "0")
    for label, checks in [("all", gt.CHECKS), *((c, frozenset({c})) for c in sorted(gt.CHECKS))]:
        ex = ft = 0
        for r, a in cache:
            got = gt.gate(a.result.text, a.result.landmarks, a.nouns, a.clauses, checks)
            p = score_one(r["expect"], got)
            ex += not p[0]
            ft += p[4]
        caught = sum(_replay(t, g, n, checks) for _, t, g, n in recorded)
        table.add_row(label, f"{ex}/{len(rows)}", str(ft), f"{caught}/{len(recorded)}")
    Console().print(table)


def all_files(gated: bool = True) -> None:
    """Exact matches and strict false traversables of the rules on every labelled file."""
    parser = RulesParser(evidence_gate=gated)
    table = Table(title=f"rules{'' if gated else ' without the gate'}: every labelled file")
    for col in ("file", "exact", "strict FT"):
        table.add_column(col, justify="right" if col != "file" else "left")
    n = ex = ft = 0
    for f in labelled_files():
        rows = [json.loads(ln) for ln in f.read_text().splitlines() if ln.strip()]
        s = evaluate(rows, parser.parse)
        table.add_row(f.name, f"{s.exact}/{s.n}", str(s.false_traversable))
        n, ex, ft = n + s.n, ex + s.exact, ft + s.false_traversable
    table.add_row("all", f"{ex}/{n}", str(ft))
    Console().print(table)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", type=Path, nargs="?")
    ap.add_argument("--no-gate", action="store_true")
    ap.add_argument("--gate-report", action="store_true")
    ap.add_argument("--all", action="store_true", help="every labelled file, one row each")
    ap.add_argument("--backend", default="rules", choices=["rules", "openai"])
    ap.add_argument("--model", default=None)
    ap.add_argument("--base-url", default=None)
    ap.add_argument("--no-reference", action="store_true")
    args = ap.parse_args(argv)
    if args.gate_report:
        gate_report()
        return 0
    if args.all:
        all_files(not args.no_gate)
        return 0
    if args.file is None:
        ap.error("a FILE is needed (or --gate-report, --all)")
    rows = [json.loads(line) for line in args.file.read_text().splitlines() if line.strip()]
    options = {}
    if args.backend == "openai":
        options = {k: v for k, v in (("model", args.model), ("base_url", args.base_url)) if v}
    parser = RulesParser(evidence_gate=False) if args.no_gate and args.backend == "rules" \
        else get_parser(args.backend, **options)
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
