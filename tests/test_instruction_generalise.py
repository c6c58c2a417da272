"""Issue 13, fourth fresh set (``instructions_heldout_fresh4.jsonl``): the failure classes its
first run showed, each fixed as a class and tested here on new wordings (none of these
sentences is in a labelled file)."""

from __future__ import annotations

import pytest

from travnav.instruction import parse_instruction
from travnav.instruction.segment import clean, tokenize


def attrs(text: str) -> dict[str, bool]:
    return parse_instruction(text).attributes


def norms(text: str) -> list[str]:
    return [t.norm for t in clean(tokenize(text))]


# ------------------------------------------------- false traversables at the first run
@pytest.mark.parametrize(("text", "expected"), [
    # a pronoun with a contracted auxiliary is a pronoun, never a noun phrase
    ("Go over the gangway, they'll hold it steady, and avoid the crane.",
     {"gangway": True, "crane": False}),
    ("I'd avoid the skip, you'll only dent it.", {"skip": False}),
    ("Roll across the decking, we've swept it.", {"decking": True}),
    # negated modals and negative-polarity adverbs negate like "not"
    ("You couldn't squeeze through the railings anyway.", {"railings": False}),
    ("I wouldn't roll across the gravel if I were you.", {"gravel": False}),
    ("It ain't safe to go through the hedge row.", {"hedge row": False}),
    ("Scarcely wise to drive over the pipes.", {"pipes": False}),
    ("It's hardly sensible to push through the brambles.", {"brambles": False}),
    # punctuation read out by a transcript ends the phrase
    ("go through the flap door comma avoid the bins full stop",
     {"flap door": True, "bins": False}),
    ("pass over the ramp period then avoid the kerb", {"ramp": True, "kerb": False}),
    # a placeholder word is never a landmark; "<noun> thing" is one
    ("Go through the whatsit, would you?", {}),
    ("Mind the thingamajig, then roll over the rubber thing.", {"rubber thing": True}),
    # an unknown verb after a subject pronoun or do-support is no noun phrase
    ("Go through the screen. Sorry, I misremembered, the screen is glass, go round it.",
     {"screen": False}),
    ("Do not endeavour to cross the rail.", {"rail": False}),
    # -ing words that are nouns of building fabric keep their compound
    ("The floor grating beside the pump is fine to drive over.", {"floor grating": True}),
    ("The hoarding by the lift, keep clear of it.", {"hoarding": False}),
])
def test_false_traversable_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


def test_spoken_punctuation_only_between_words() -> None:
    assert norms("cross the mat comma then stop") == ["cross", "the", "mat", ",", "then", "stop"]
    # after a determiner it is a word: "a full stop", "the comma"
    assert norms("come to a full stop") == ["come", "to", "a", "full", "stop"]
    assert norms("the comma key") == ["the", "comma", "key"]
