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
from typing import Annotated, NoReturn

import typer

from travnav.cli._app import app
from travnav.cli._output import fail
from travnav.instruction.types import ParseResult

EXIT_ERROR = 1
#: Largest --jsonl file read (bytes): the repository's instruction sets are 45 kB together.
MAX_JSONL_BYTES = 16 * 1024 * 1024
#: Deepest JSON nesting accepted on a --jsonl line (a row is one flat object).
MAX_JSON_DEPTH = 16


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
    from travnav.errors import InputError, TravnavError
    from travnav.instruction import check_text, get_parser

    given = [x is not None for x in (text, jsonl, audio)]
    if sum(given) != 1:
        _fail("give exactly one of TEXT, --jsonl FILE or --audio FILE")
    options: dict = {}
    if backend == "openai":
        options = {"model": model, "base_url": base_url, "timeout": timeout,
                   "structured": structured}
        options = {k: v for k, v in options.items() if v is not None}
    try:
        from travnav.cli._instruction import InstructionSource

        # --timeout finite in (0, 1 h], --audio a non-empty regular file: before any work
        InstructionSource(parser=backend, timeout=timeout, audio=audio).check()
        parser = get_parser(backend, **options)
        if jsonl is not None:
            for k, obj in _read_jsonl(jsonl):
                try:
                    row = parser.parse(obj["text"])
                except InputError as e:
                    raise InputError(f"{jsonl}: line {k}: {e}") from None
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
        # argv bytes that are not UTF-8 arrive as surrogates (surrogateescape): refused here,
        # never printed as invalid JSON
        text = check_text(text)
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


def _read_jsonl(path: Path) -> list[tuple[int, dict]]:
    """(line number, object) for each non-blank line of ``path``, each an object with a string
    "text" that passes :func:`check_text`; all lines are checked before any is parsed, so a bad
    line prints nothing. Read through :mod:`travnav.safe_load`: a regular file of at most
    ``MAX_JSONL_BYTES``, strict UTF-8, JSON nested at most ``MAX_JSON_DEPTH`` deep per line
    (a line of 100k brackets is an error naming the line, not a RecursionError)."""
    from travnav.errors import ConfigError, InputError
    from travnav.instruction import check_text
    from travnav.safe_load import load_json, read_text

    text = read_text(path, "JSONL file", max_bytes=MAX_JSONL_BYTES)
    rows = []
    for k, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            obj = load_json(line, "", max_depth=MAX_JSON_DEPTH)
        except ConfigError as e:
            raise ConfigError(f"line {k}: {str(e).replace('not valid JSON', 'not JSON', 1)}",
                              source=str(path)) from None
        if not isinstance(obj, dict) or not isinstance(obj.get("text"), str):
            raise ConfigError(f"line {k}: needs a string 'text'", source=str(path),
                              field="text", value=obj.get("text") if isinstance(obj, dict)
                              else obj)
        try:
            obj["text"] = check_text(obj["text"], "text")
        except InputError as e:
            raise ConfigError(f"line {k}: {e}", source=str(path)) from None
        rows.append((k, obj))
    return rows


def _fail(message: str) -> NoReturn:
    raise fail("parse", message, EXIT_ERROR)
