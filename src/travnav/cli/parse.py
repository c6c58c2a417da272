"""``travnav parse``: instruction -> landmarks with traversability, and the goal.

    travnav parse "TEXT" [--backend rules|openai] [--json] [--explain]
    travnav parse --jsonl FILE          one JSON object per input line {"text": ...}, in order
    travnav parse --audio FILE.wav      speech -> text (travnav[speech]) -> landmarks

``--explain`` prints, for each landmark, the cue and the clause that decided it (with
``--json``: a "clause" key per landmark), so a user sees why the robot will pass something
before it does. For an LLM backend the clause is the rules backend's reading of the same name.

Exit codes: 0 parsed, 1 bad input or a backend error (message on stderr).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from travnav.cli._app import app
from travnav.instruction.types import ParseResult

EXIT_ERROR = 1


@app.command("parse")
def parse_command(
    text: Annotated[str | None, typer.Argument(help="The instruction.")] = None,
    backend: Annotated[str, typer.Option(help="rules (offline, default) or openai.")] = "rules",
    as_json: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
    explain: Annotated[bool, typer.Option(
        "--explain", help="For each landmark, the cue and the clause that decided it.")] = False,
    jsonl: Annotated[Path | None, typer.Option(help="Parse each {'text': ...} line.")] = None,
    audio: Annotated[Path | None, typer.Option(help="Recognise a spoken instruction.")] = None,
    model: Annotated[str | None, typer.Option(help="openai: model name.")] = None,
    base_url: Annotated[str | None, typer.Option(help="openai: endpoint base URL.")] = None,
    timeout: Annotated[float, typer.Option(help="openai: seconds per request.")] = 30.0,
    structured: Annotated[bool, typer.Option(
        help="openai: send response_format (JSON schema); --no-structured for servers "
             "that reject it.")] = True,
    model_dir: Annotated[Path | None, typer.Option(
        help="--audio: a faster-whisper model directory (default: packaged Whisper base).")
    ] = None,
) -> None:
    """Parse an instruction into landmarks (traversable or not) and the goal."""
    from travnav.errors import TravnavError
    from travnav.instruction import get_parser

    given = [x is not None for x in (text, jsonl, audio)]
    if sum(given) != 1:
        _fail("give exactly one of TEXT, --jsonl FILE or --audio FILE")
    options: dict = {}
    if backend == "openai":
        options = {"model": model, "base_url": base_url, "timeout": timeout,
                   "structured": structured}
        options = {k: v for k, v in options.items() if v is not None}
    try:
        parser = get_parser(backend, **options)
        if jsonl is not None:
            for obj in _read_jsonl(jsonl):
                row = parser.parse(obj["text"])
                out_row = row.to_dict()
                if explain:
                    _add_clauses(out_row, row)
                typer.echo(json.dumps(out_row, ensure_ascii=False))
            return
        heard = None
        if audio is not None:
            from travnav.instruction.speech import transcribe

            heard = transcribe(audio, model_dir=model_dir)
            text = heard
        assert text is not None
        res = parser.parse(text)
    except TravnavError as e:
        _fail(str(e))
    if as_json:
        out = res.to_dict()
        if explain:
            _add_clauses(out, res)
        if heard is not None:
            out["transcript"] = heard
        typer.echo(json.dumps(out, ensure_ascii=False))
        return
    if heard is not None:
        typer.echo(f"heard: {heard}")
    if not res.landmarks:
        typer.echo("no landmarks")
    clauses = _clauses(res) if explain else {}
    for lm in res.landmarks:
        state = "traversable" if lm.traversable else "not traversable"
        if explain:
            typer.echo(f"{lm.name}: {state}")
            typer.echo(f"  cue:    {lm.cue!r}" if lm.cue else "  cue:    none")
            typer.echo(f"  clause: {clauses.get(lm.name) or '(none found)'!r}")
            continue
        cue = f"  (cue: {lm.cue!r})" if lm.cue else ""
        typer.echo(f"{lm.name}: {state}{cue}")
    if res.goal:
        typer.echo(f"goal: {res.goal}")


def _clauses(res: ParseResult) -> dict[str, str]:
    """Landmark name -> the clause that decided it, from the rules backend's reading (the
    same name, else one that matches it)."""
    from travnav.instruction.matching import names_match
    from travnav.instruction.rules import RulesParser

    analysis = RulesParser().analyse(res.text)
    out = {}
    for lm in res.landmarks:
        clause = analysis.clauses.get(lm.name)
        if clause is None:
            clause = next((c for name, c in analysis.clauses.items()
                           if names_match(name, lm.name)), "")
        out[lm.name] = clause
    return out


def _add_clauses(out: dict, res: ParseResult) -> None:
    clauses = _clauses(res)
    for d in out["landmarks"]:
        d["clause"] = clauses.get(d["name"], "")


def _read_jsonl(path: Path) -> list[dict]:
    """All lines of ``path`` as objects with a string "text"; errors name file and line."""
    from travnav.errors import ConfigError, InputError

    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as e:
        raise InputError(f"{path}: cannot read ({e.strerror})") from None
    rows = []
    for k, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            obj = json.loads(line)
        except json.JSONDecodeError as e:
            raise ConfigError(f"line {k}: not JSON ({e.msg})", source=str(path)) from None
        if not isinstance(obj, dict) or not isinstance(obj.get("text"), str):
            raise ConfigError(f"line {k}: needs a string 'text'", source=str(path),
                              field="text", value=obj.get("text") if isinstance(obj, dict)
                              else obj)
        rows.append(obj)
    return rows


def _fail(message: str) -> None:
    typer.echo(f"travnav parse: error: {message}", err=True)
    raise typer.Exit(EXIT_ERROR)
