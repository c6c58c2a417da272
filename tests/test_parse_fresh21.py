"""Twenty-first fresh set (``instructions_heldout_fresh21.jsonl``): the classes of the two
strict false traversables its first run showed (benchmarks/results/
instructions_fresh21_first_run.txt: 44/80 exact, 2 strict false traversables), each fixed as a
class and tested here on new wordings (none of these sentences is in a labelled file)."""

from __future__ import annotations

import pytest

from parsekit import attrs, check


# ----------------------------------------------- a hesitation before "the X one" repairs
@pytest.mark.parametrize(("text", "expected"), [
    ("Drive over the blue mat, um, the grey one.", {"blue mat": False, "grey mat": True}),
    ("Go through the velvet drape, erm, the cotton one, the velvet one is heavy.",
     {"velvet drape": False, "cotton drape": True}),
    ("Push through the yellow flap, uh, that orange one.",
     {"yellow flap": False, "orange flap": True}),
    ("Cross the wool rug, er, the jute one, please.", {"wool rug": False, "jute rug": True}),
    # a hesitation before "the X one" of a name without that kind of attribute still
    # restates it
    ("Go over the mat, um, the blue one.", {"blue mat": True}),
])
def test_hesitation_before_the_x_one_is_a_correction(text: str,
                                                      expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- a later description of the first alternative
@pytest.mark.parametrize(("text", "expected"), [
    ("Go through the blue curtain, the green one, the blue one is torn.",
     {"blue curtain": False, "green curtain": True}),
    ("Roll over the black cable, the white one, the black one's got a kink in it.",
     {"black cable": False, "white cable": True}),
    ("Push through the plastic flap, the rubber one, the plastic one has a crack.",
     {"plastic flap": False, "rubber flap": True}),
    # a permission about the first keeps it
    ("Go through the blue curtain, the green one, the blue one is fine too.",
     {"blue curtain": True, "green curtain": True}),
])
def test_description_of_the_earlier_alternative_keeps_it_out(
        text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- an implicit object takes the pointed topic
@pytest.mark.parametrize(("text", "expected"), [
    ("Can you see that ribbon curtain near the lift? Push on through, it's just ribbons.",
     {"ribbon curtain": True}),
    ("That felt drape by the stage? Go through, it's only felt.", {"felt drape": True}),
    ("See that paper screen? Go on through, it's only paper.", {"paper screen": True}),
    ("See that string curtain by the bar, push on through, it's just string.",
     {"string curtain": True}),
    # the predicate does not describe the pointed thing: which one is meant?
    ("See that bin by the curtain? Go through, it's only beads.", {}),
    ("See that stool by the curtain? Go through.", {}),
    # the cue's own clause still has to pass the gate
    ("See that bead screen by the till? Maybe go on through, it's only beads.", {}),
    ("See that bead screen by the till? If it's open, go on through, it's only beads.", {}),
    ("See that bead screen by the till? Tomorrow, go on through, it's only beads.", {}),
    ("See that bead screen by the till? My son goes through, it's only beads.", {}),
    ("See that bead screen by the till? Don't go through, it's only beads.", {}),
])
def test_implicit_object_takes_the_pointed_topic(text: str,
                                                 expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Go on through, it's only plastic beads.",
    "Push through, it's just strips of vinyl.",
    "See that paper screen? Go on through, it's only paper.",
    "That felt drape by the stage? Go through, it's only felt.",
])
def test_predicate_noun_of_its_only_is_no_landmark(text: str) -> None:
    got = attrs(text)
    assert not {"plastic beads", "beads", "vinyl", "strips", "paper", "felt"} & set(got), got


def test_article_predicate_still_names_an_implicit_object_without_topic() -> None:
    check("Go straight through, it's only a rope curtain.", {"rope curtain": True})
