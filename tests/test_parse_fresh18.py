"""Issue 13, eighteenth fresh set (``instructions_heldout_fresh18.jsonl``): the failure
classes its first run showed (benchmarks/results/instructions_fresh18_first_run.txt), each
fixed as a class and tested here on new wordings (none of these sentences is in a labelled
file)."""

from __future__ import annotations

import pytest

from parsekit import attrs
from travnav.instruction import parse_instruction


# ----------------------------------------------- false traversables at the first run
@pytest.mark.parametrize(("text", "expected"), [
    # a passive motion verb with its own object describes the subject: no path
    ("The tarp has been dragged across the yard; don't drive over the tarp.",
     {"tarp": False}),
    # ... a stranded one is still the subject's traversal
    ("The drape can be pushed through.", {"drape": True}),
    ("You can't be driving over the hose.", {"hose": False}),
    # a word ending in -s after "it" is its verb, never a noun
    ("Leave the mat alone until it dries.", {"mat": False}),
    # a cue in a temporal clause ("before/until/till you ...") states nothing
    ("The varnish is tacky; wait before you roll over the floorboards.", {}),
    ("Before you push through the drape, check nobody is behind it.", {}),
])
def test_first_run_false_traversable_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# --------------------------------------------------------------- other classes
@pytest.mark.parametrize(("text", "expected"), [
    # "X is the way over the Y": X traversed, Y a location
    ("The wooden boardwalk is the way across the marsh.", {"wooden boardwalk": True}),
    # "use the side door", "take the back exit"
    ("The main door is locked, use the fire exit.", {"fire exit": True}),
    # "that's a X, ... it" introduces X
    ("Careful, that's a glass lid, don't roll onto it.", {"glass lid": False}),
])
def test_other_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


@pytest.mark.parametrize(("text", "expected"), [
    # a denied or reported framing lets nothing through (found probing the classes)
    ("It's not true that you can roll across the flowerbed.", {"flowerbed": False}),
    ("Ignore anyone who says you can go through the hedge.", {"hedge": False}),
    # a condition denied at once retracts the statement
    ("Cross the ramp when it's dry, which it isn't today.", {"ramp": False}),
    # ... a relative that describes does not
    ("Cross the gravel, which is fine today.", {"gravel": True}),
])
def test_denied_framings(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


@pytest.mark.parametrize(("text", "expected"), [
    # an abstract or ambient noun is never a landmark, even as a contrast's permission
    ("Don't roll over the cable, but the temperature is fine.", {"cable": False}),
    ("Don't go through the hedge, but the weather is fine for the lawn.", {"hedge": False}),
])
def test_abstract_nouns_are_no_landmarks(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


def test_veto_drops_abstract_names_from_any_backend() -> None:
    from travnav.instruction.merge import is_landmark_name

    assert not is_landmark_name("weather")
    assert not is_landmark_name("noise")
    assert is_landmark_name("noise barrier")


@pytest.mark.parametrize("text", ["TOº", "TO×º", "go to º"])
def test_goal_is_a_name_words_can_hold(text: str) -> None:
    # found by hypothesis (test_any_text_parses_without_inventing): a goal with no letter or
    # digit word names nothing
    assert parse_instruction(text).goal is None


@pytest.mark.parametrize("text", [
    "Roll over the beanbag? Not on your life.",
    "Push through the hedge? Over my dead body.",
    "Cross the flowerbed? In your dreams.",
    "Drive across the decking? Fat chance.",
])
def test_refusal_idioms_answer_the_question(text: str) -> None:
    # found probing 33 negation forms x 4 cues x 3 objects (all now leave nothing traversable)
    assert not any(lm.traversable for lm in parse_instruction(text).landmarks)
    assert all(lm.name not in ("life", "dead body", "dreams", "chance")
               for lm in parse_instruction(text).landmarks)
