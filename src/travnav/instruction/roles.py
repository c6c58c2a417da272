"""The closed sets the rules backend reasons with: what a cue does to its object (``Mode``) and
the part a noun phrase plays in its clause (``Role``)."""

from __future__ import annotations

from enum import Enum


class Mode(Enum):
    """What a cue says about the noun phrase it governs."""

    TRAVERSE = "traverse"  # "go through", "cross", "can be pushed aside"
    AVOID = "avoid"  # "avoid", "watch out for", "go around", a negated traversal
    GOAL = "goal"  # "go to", "head for": the destination
    CARGO = "cargo"  # "bring", "deliver": a carried object, not a landmark
    LOC = "loc"  # a location phrase ("behind the door"): not a landmark


#: Modes whose objects are reported as landmarks.
LANDMARK_MODES = frozenset({Mode.TRAVERSE, Mode.AVOID})


class Role(Enum):
    """The part a noun phrase plays: the mode of the cue that governs it, or one of these."""

    TRAVERSE = "traverse"
    AVOID = "avoid"
    GOAL = "goal"
    CARGO = "cargo"
    LOC = "loc"
    SUBJECT = "subject"  # a subject or fronted topic waiting for its predicate or cue
    NONE = "none"  # not decided yet
    AGENT = "agent"  # the robot itself ("the robot can go through it"): never a landmark

    @classmethod
    def of(cls, mode: Mode) -> Role:
        return cls(mode.value)
