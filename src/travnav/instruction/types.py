"""The instruction-understanding interface: text in, landmarks with traversability out."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Protocol, runtime_checkable


@dataclass(frozen=True)
class Landmark:
    """A landmark named in an instruction.

    ``name`` is the noun phrase a detector should look for ("red curtain"); ``traversable``
    is True only when a traversal cue governs it; ``cue`` is the verb/phrase that decided it;
    ``span`` is the (start, end) character span of the name in the instruction text.
    """

    name: str
    traversable: bool
    cue: str | None = None
    span: tuple[int, int] | None = None

    def to_dict(self) -> dict:
        d = asdict(self)
        d["span"] = list(self.span) if self.span is not None else None
        return d


@dataclass(frozen=True)
class ParseResult:
    """Landmarks in the order they appear, and the goal/destination if the text names one."""

    text: str
    landmarks: tuple[Landmark, ...] = field(default_factory=tuple)
    goal: str | None = None

    @property
    def attributes(self) -> dict[str, bool]:
        """name -> traversable, the form segmentation takes (the paper's attribute list)."""
        return {lm.name: lm.traversable for lm in self.landmarks}

    def to_dict(self) -> dict:
        return {"text": self.text, "landmarks": [lm.to_dict() for lm in self.landmarks],
                "goal": self.goal}


@runtime_checkable
class InstructionParser(Protocol):
    """Turns an instruction into landmarks and their traversability."""

    def parse(self, text: str) -> ParseResult: ...
