"""Issue 13, seventeenth fresh set (``instructions_heldout_fresh17.jsonl``): the failure
classes its first run showed (benchmarks/results/instructions_fresh17_first_run.txt), each
fixed as a class and tested here on new wordings (none of these sentences is in a labelled
file)."""

from __future__ import annotations

import pytest

from parsekit import attrs


# ----------------------------------------------- false traversables at the first run
@pytest.mark.parametrize(("text", "expected"), [
    # a posture participle with an adjective complement ends the name
    ("There's a dust sheet lying loose by the door; it's fine, roll over it.",
     {"dust sheet": True}),
    # "the X one" means a thing, never the person named last
    ("Is this the drape to go through? Nurse: yes, the green one, you can go through it.",
     {"green drape": True}),
    # "the X one" adds an attribute of another kind ("little" stays beside "wooden") ...
    ("Roll over the small ramp by the door? Yes, the rubber one, it's sturdy.",
     {"small rubber ramp": True}),
    # ... and replaces one of the same kind, or every one in a correction
    ("Cross the red mat, no, the blue one.", {"red mat": False, "blue mat": True}),
    ("Cross the beige rug, or rather the striped one.",
     {"beige rug": False, "striped rug": True}),
])
def test_first_run_false_traversable_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# --------------------------------------------------------------- other classes
@pytest.mark.parametrize(("text", "expected"), [
    # more caution phrases
    ("Go slow around the ice sculpture.", {"ice sculpture": False}),
    ("The extension reel is on, keep your wheels off it.", {"extension reel": False}),
    ("The bike's in the hall, find a way round it.", {"bike": False}),
    ("Please stay this side of the barrier.", {"barrier": False}),
    # a caution's list goes on after its object's location
    ("Avoid the crates by the lift and the trolley.", {"crates": False, "trolley": False}),
    # a subject's own caution verb with an object is a description
    ("The curtains in the hall touch the radiator; you can push through them.",
     {"curtains": True}),
    # a negated implicit traversal covers every topic of the sentence
    ("The screen looks flimsy, but there's a mirror behind it, so don't go through.",
     {"screen": False, "mirror": False}),
])
def test_other_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected
