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

    def with_avoid(self, names: tuple[str, ...] | list[str]) -> ParseResult:
        """This parse plus an untraversable landmark for each of ``names`` it does not name
        already (cue ``"always avoid"``): objects a user wants the detector to look for and
        keep out of every traversable region, mentioned or not. A landmark the instruction
        names keeps the instruction's attribute."""
        from travnav.names import normalise

        have = {normalise(lm.name) for lm in self.landmarks}
        extra = []
        for name in names:
            key = normalise(name)
            if key and key not in have:
                have.add(key)
                extra.append(Landmark(key, False, cue="always avoid"))
        return ParseResult(self.text, (*self.landmarks, *extra), self.goal)


#: Objects a hospital or lab robot should always look for and avoid (``--avoid``'s default).
DEFAULT_AVOID: tuple[str, ...] = ("person", "chair")


@runtime_checkable
class InstructionParser(Protocol):
    """Turns an instruction into landmarks and their traversability."""

    def parse(self, text: str) -> ParseResult: ...
