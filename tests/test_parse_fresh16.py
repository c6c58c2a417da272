"""Issue 13, sixteenth fresh set (``instructions_heldout_fresh16.jsonl``): the failure classes
its first run showed (benchmarks/results/instructions_fresh16_first_run.txt), each fixed as a
class and tested here on new wordings (none of these sentences is in a labelled file)."""

from __future__ import annotations

import pytest

from parsekit import attrs


# ----------------------------------------------- false traversables at the first run
@pytest.mark.parametrize(("text", "expected"), [
    # a bare negation right after a question answers it
    ("Over the footbridge? Definitely not, the footbridge is closed.", {"footbridge": False}),
    # a question's inverted copula: the phrase after it is the subject, its location inner
    ("Is the rug by the fireplace fine to cross? Yes, cross it.", {"rug": True}),
    ("Is the rug by the fireplace fine to cross? No.", {"rug": False}),
])
def test_first_run_false_traversable_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# --------------------------------------------------------------- other classes
@pytest.mark.parametrize(("text", "expected"), [
    # partitives, materials, words that name no object
    ("There's a jumble of cables behind the telly, keep away.", {"cables": False}),
    ("Avoid the metal shelf; the acrylic one is fine to go past, but don't touch it.",
     {"metal shelf": False, "acrylic shelf": False}),
    ("The red line on the floor marks a hazard, stay off it.", {"red line": False}),
    # a plural subject's verb before a subordinator ends its phrase
    ("Mind the vases, the lids rattle when you pass them.", {"vases": False, "lids": False}),
    # an adverb after a listed noun keeps the list open
    ("Don't knock the lamp again, and the side table too.",
     {"lamp": False, "side table": False}),
    # a subject's own motion verb is a description, not a cue
    ("The hose runs across the yard, so don't roll over that.", {"hose": False}),
    # "that's the X <participle>" introduces X
    ("That's the fire bucket standing there, leave it alone.", {"fire bucket": False}),
    # "her"/"him" refer to a person or an animal only
    ("The cat's asleep on the step, go around her.", {"cat": False}),
    ("Shh, go through the curtain and don't wake him.", {"curtain": True}),
    # a dislocated topic resumed by "that" is no object of the earlier cue
    ("Go round the chair, and the play mat, you can roll over that.",
     {"chair": False, "play mat": True}),
    # a noun already said to avoid does not compete for an implicit object
    ("Avoid the pram, but the blanket spread out beside it, you can drive over.",
     {"pram": False, "blanket": True}),
    # more motion verbs
    ("Pop over the doormat and nip through the flaps.", {"doormat": True, "flaps": True}),
])
def test_other_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


@pytest.mark.parametrize(("text", "expected"), [
    # "skirt round"; -ly adjectives are adjectives, not adverbs
    ("Skirt around the umbrella stand.", {"umbrella stand": False}),
    ("That frilly lamp shade, keep clear.", {"frilly lamp shade": False}),
    ("The step's wobbly, don't use it; the side ramp is safe to cross.",
     {"step": False, "side ramp": True}),
    # the floor competes with no topic for an implicit object or a pronoun
    # (the evidence gate: the floor, an area the robot is on anyway, is no competitor for "it")
    ("The throw's on the floor again; roll over it.", {"throw": True}),
    ("The jigsaw pieces on the floor, drive across, no bother.", {"jigsaw pieces": True}),
    # a leading location ends at its comma
    ("In the lab, the anti-static mat by the bench is fine to drive on.",
     {"anti-static mat": True}),
    # "take/use the <path>" traverses it; a carried object is no path
    ("There are stairs and a ramp; take the ramp.", {"ramp": True}),
    ("Use the walkway, not the lawn.", {"walkway": True, "lawn": False}),
    ("Take the parcel to reception.", {}),
    # an object-less negated "go in" is about the topic
    ("The store room door is ajar, don't go in.", {"store room door": False}),
])
def test_more_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected
