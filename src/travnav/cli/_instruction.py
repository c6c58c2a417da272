"""Options every command that starts Algorithm 1 shares: where the instruction comes from
(text or ``--audio``) and which parser reads it (``--parser`` and its options)."""

from __future__ import annotations

import math
import stat
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

import typer

from travnav.errors import InputError
from travnav.instruction.types import InstructionParser, ParseResult

#: Longest ``--timeout`` accepted (seconds): an hour per request is already no answer.
MAX_TIMEOUT_S = 3600.0

AudioOption = Annotated[Path | None, typer.Option(
    "--audio", help="a spoken instruction (WAV/FLAC/...); needs pip install -e '.\\[speech]'")]
ParserOption = Annotated[str, typer.Option(
    "--parser", help="instruction parser: rules (offline, default) or openai")]
ModelOption = Annotated[str | None, typer.Option("--model", help="openai: model name")]
BaseUrlOption = Annotated[str | None, typer.Option("--base-url", help="openai: endpoint URL")]
TimeoutOption = Annotated[float, typer.Option("--timeout", help="openai: seconds per request")]
WhisperDirOption = Annotated[Path | None, typer.Option(
    "--model-dir", help="--audio: a faster-whisper model directory")]


@dataclass(frozen=True)
class InstructionSource:
    """How to obtain the instruction: the parser backend and its options, and audio if any."""

    parser: str = "rules"
    model: str | None = None
    base_url: str | None = None
    timeout: float = 30.0
    audio: Path | None = None
    model_dir: Path | None = None
    avoid: tuple[str, ...] = ()

    def check(self) -> None:
        """Check the options before any work: a finite ``--timeout`` in (0, 1 h] and an
        ``--audio`` that is a non-empty regular file (a directory or /dev/null is not "not
        found"); InputError naming the option and value otherwise."""
        if not (math.isfinite(self.timeout) and 0 < self.timeout <= MAX_TIMEOUT_S):
            raise InputError(f"--timeout must be a number of seconds in (0, {MAX_TIMEOUT_S:g}], "
                             f"got {self.timeout!r}")
        if self.audio is not None:
            try:
                st = self.audio.stat()
            except FileNotFoundError:
                raise InputError(f"--audio: file not found: {str(self.audio)!r}") from None
            except (OSError, ValueError) as exc:
                raise InputError(f"--audio: cannot read {str(self.audio)!r}: {exc}") from None
            if stat.S_ISDIR(st.st_mode):
                raise InputError(f"--audio: {str(self.audio)!r} is a directory, not an audio "
                                 "file")
            if not stat.S_ISREG(st.st_mode):
                raise InputError(f"--audio: {str(self.audio)!r} is not a regular file")
            if st.st_size == 0:
                raise InputError(f"--audio: {str(self.audio)!r} is empty")

    def build_parser(self) -> InstructionParser:
        from travnav.instruction import get_parser

        options: dict[str, Any] = {}
        if self.parser == "openai":
            options = {k: v for k, v in {"model": self.model, "base_url": self.base_url,
                                         "timeout": self.timeout}.items() if v is not None}
        return get_parser(self.parser, **options)

    def text(self, default: str | None) -> tuple[str | None, str]:
        """(instruction text, where it came from: "audio", "option" or "default")."""
        if self.audio is not None:
            from travnav.instruction.speech import transcribe

            return transcribe(self.audio, model_dir=self.model_dir), "audio"
        return default, "default"

    def parse(self, text: str | None, *, origin: str = "option") -> tuple[ParseResult, dict]:
        """Recognise (with --audio) and parse; returns the parse and the record that
        report.json / the bag summary keep: text, source, parser and the parse."""
        source = origin
        self.check()
        if self.audio is not None:
            text, source = self.text(text)
        if text is None:
            text = ""
        result = self.build_parser().parse(text).with_avoid(self.avoid)
        record = {"text": text, "source": source, "parser": self.parser,
                  "avoid": list(self.avoid), "parse": result.to_dict()}
        if self.audio is not None:
            record["audio"] = str(self.audio)
        return result, record
