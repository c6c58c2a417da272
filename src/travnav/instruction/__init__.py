"""Instruction understanding: landmarks and whether the instruction makes them traversable.

``get_parser("rules")`` (default) is offline and deterministic; ``get_parser("openai", ...)``
asks any OpenAI-compatible chat-completions endpoint (OpenAI, vLLM, Ollama, llama.cpp server).
Speech input lives in :mod:`travnav.instruction.speech` (extra ``travnav[speech]``).
"""

from __future__ import annotations

from typing import Any

from travnav.errors import ConfigError
from travnav.instruction.types import InstructionParser, Landmark, ParseResult
from travnav.instruction.validate import check_text

BACKENDS = ("rules", "openai")


def get_parser(backend: str = "rules", **options: Any) -> InstructionParser:
    """A parser for ``backend``; ``options`` go to the backend's constructor."""
    if backend == "rules":
        from travnav.instruction.rules import RulesParser

        if options:
            raise ConfigError("the rules backend takes no options", field="options",
                              value=sorted(options))
        return RulesParser()
    if backend == "openai":
        from travnav.instruction.openai_backend import OpenAIParser

        return OpenAIParser(**options)
    raise ConfigError(f"unknown instruction backend, expected one of {BACKENDS}",
                      field="backend", value=backend)


def parse_instruction(text: str, backend: str = "rules", **options: Any) -> ParseResult:
    """Parse one instruction with a fresh parser of ``backend``; InputError for a non-str or
    a text with control characters or non-UTF-8 bytes (see :func:`check_text`)."""
    check_text(text)  # refuse bad input before a parser is built; each backend cleans it
    return get_parser(backend, **options).parse(text)  # (the rules keep its line breaks)


__all__ = ["BACKENDS", "InstructionParser", "Landmark", "ParseResult", "check_text", "get_parser",
           "parse_instruction"]
