"""Issue 13, fifteenth fresh set (``instructions_heldout_fresh15.jsonl``): the failure classes
its first run showed (benchmarks/results/instructions_fresh15_first_run.txt), each fixed as a
class and tested here on new wordings (none of these sentences is in a labelled file)."""

from __future__ import annotations

import pytest

from parsekit import attrs
from travnav.instruction.segment import clean, tokenize


def norms(text: str) -> list[str]:
    return [t.norm for t in clean(tokenize(text))]


# ----------------------------------------------- false traversables at the first run
@pytest.mark.parametrize(("text", "expected"), [
    # a correction after a destination retracts the traversal before it
    ("Go through the flap into the yard, oh, hold on, the dog's out there, go round.",
     {"flap": False, "dog": False}),
    # an adjective that only follows its noun is no part of it ("a cat asleep")
    ("There's a puppy asleep by the rug, so go round the rug.", {"rug": False}),
    # people and animals are never traversable, nor a traversal's antecedent while the
    # sentence names something else
    ("The beanbags, the twins dragged them over, you can roll across them.",
     {"beanbags": True}),
    ("The toddlers are fine to go past, don't go over them.", {"toddlers": False}),
    # a size adjective distinguishes ("the little ramp" is not every ramp)
    ("Roll over the little ramp by the stage.", {"little ramp": True}),
])
def test_first_run_false_traversable_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# --------------------------------------------------------------- other classes
@pytest.mark.parametrize(("text", "expected"), [
    # a vocative between commas is transparent
    ("Watch the footstool, pet, and the slippers beside it.",
     {"footstool": False, "slippers": False}),
    # "bump/bounce over" is a traversal
    ("You can bounce over the cable ramp, it's rated.", {"cable ramp": True}),
    # compound nouns in -ed are nouns
    ("Keep off the seedbed, please.", {"seedbed": False}),
    # a negated verb's object does not coordinate with the next clause's subject
    ("There's a bench, don't shift it, the foam wedge beside it is the way over.",
     {"bench": False, "foam wedge": True}),
    # "both"/"either" at a clause's end refer back
    ("The blue crate and the red crate are full; go round both.",
     {"blue crate": False, "red crate": False}),
    ("The bead screen and the felt screen are soft, go through either.",
     {"bead screen": True, "felt screen": True}),
    # "than round it", "weave between"
    ("It's quicker to cross the tarp than go round it.", {"tarp": True}),
    ("Zigzag between the bollards and over the speed hump.",
     {"bollards": False, "speed hump": True}),
    # "the X one" with another material replaces the antecedent's material
    ("Roll over the foam mat, not the, er, not the rubber one.",
     {"foam mat": True, "rubber mat": False}),
    # number agreement: "them" after a singular noun means the plural noun named after it
    ("The porch is full of boots! Keep off them.", {"boots": False}),
    # a contrast word after the permission: "The X's fine though."
    ("Don't roll over the hose. The tarp's okay though.", {"hose": False, "tarp": True}),
    # an untraversable thing restated more specifically is one landmark
    ("Keep away from the bins, those green ones by the gate.", {"green bins": False}),
    # "nudge it aside", an intransitive "pass"
    ("The screen is light, slide it aside and pass.", {"screen": True}),
    # "the right set" after "the left set of X" is the other set of X
    ("Go through the left pair of flaps, and leave the right pair be.", {"flaps": False}),
])
def test_other_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


def test_two_word_restart() -> None:
    assert norms("cross the, cross the lawn") == ["cross", "the", "lawn"]
    assert norms("not the, not the red one") == ["not", "the", "red", "one"]
