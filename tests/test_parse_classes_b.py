"""Classes of safe miss fixed in session 2026-12-25 b (issue 13): each class is tested on new
wordings made up for this file (none of these sentences is in a labelled file), with probes
around it that must stay untraversable."""

from __future__ import annotations

import pytest

from parsekit import attrs, check


# ----------------------------------------------- caution phrases the lexicon lacked
@pytest.mark.parametrize(("text", "expected"), [
    ("Steer away from the printer.", {"printer": False}),
    ("Please steer well away from the gas bottles by the shed.", {"gas bottles": False}),
    ("Take care near the fish tank and the lamp.", {"fish tank": False, "lamp": False}),
    ("Take care next to the incubator.", {"incubator": False}),
    ("Take care on the ramp, it is steep.", {"ramp": False}),
    ("You should make no contact with the drip stands.", {"drip stands": False}),
    ("No contact with the easel, please.", {"easel": False}),
    # beside a permission, each keeps its own cue
    ("Push through the flap, but steer away from the bins.", {"flap": True, "bins": False}),
    ("Take care by the piano and drive over the mat.", {"piano": False, "mat": True}),
])
def test_caution_phrases(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Steer away from the curtain.",
    "Take care near the mat, don't drive over it.",
    "There must be no contact with the curtain.",
])
def test_caution_phrases_never_traverse(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))


# ----------------------------------------------- "X; the Y is fine." after a negated traversal
@pytest.mark.parametrize(("text", "expected"), [
    ("Don't drive across the verge; the gravel path is fine.",
     {"verge": False, "gravel path": True}),
    ("Never push through the glass panel; the felt screen is fine.",
     {"glass panel": False, "felt screen": True}),
    ("The hose is charged, so don't roll over it; the rubber mat beside it is fine.",
     {"hose": False, "rubber mat": True}),
    ("Please do not go across the wet tiles; the carpet runner is okay!",
     {"wet tiles": False, "carpet runner": True}),
])
def test_semicolon_contrast_after_negated_traversal(text: str,
                                                   expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    # a full stop or a comma is no contrast (only the same head or "but" makes one)
    "Don't drive on the rug. The path is fine.",
    "Don't drive on the rug, the path is fine.",
    # the prohibition is no traversal
    "Don't touch the vase; the mat is fine.",
    "Keep away from the bins; the mat is fine.",
    # doubt, a question, the past, a time, other people, hearsay, a condition
    "Don't drive on the lawn; the path is fine, I think.",
    "Don't drive on the lawn; maybe the path is fine.",
    "Don't drive on the lawn; the path is fine?",
    "Don't drive on the lawn; the path was fine.",
    "Don't drive on the lawn; the path is fine tomorrow.",
    "Don't drive on the lawn; the path is fine for porters only.",
    "Don't drive on the lawn; the porter said the path is fine.",
    "Don't drive on the lawn; apparently the path is fine.",
    "Don't drive on the lawn; the path is fine if it's dry.",
    "Don't drive on the lawn; the path is not fine.",
    "Don't drive on the lawn; the path isn't fine either.",
    # a person is never traversable
    "Don't drive on the lawn; the gardener is fine.",
])
def test_semicolon_contrast_probes_stay_untraversable(text: str) -> None:
    got = attrs(text)
    assert not any(v for k, v in got.items() if k != "lawn" and k != "rug"), (text, got)
    assert not got.get("lawn") and not got.get("rug"), (text, got)


# ----------------------------------------------- "X is solid, cross it": the traversal decides
@pytest.mark.parametrize(("text", "expected"), [
    ("The plank's solid, so drive over it.", {"plank": True}),
    ("The steel sheets are hard, roll across them.", {"steel sheets": True}),
    ("That tissue-paper arch is breakable, push through it.", {"tissue-paper arch": True}),
    ("The pallet is solid, go over it, but keep off the ditch.",
     {"pallet": True, "ditch": False}),
])
def test_descriptive_adjective_then_traversal(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "The crate is solid.",
    "The crate is solid. Drive over it.",  # another sentence: the first statement stands
    "The crate is solid, so never drive over it.",
    "The crate is solid, don't go through it.",
    "The crate is solid, so go round it.",
    "The crate is solid, so drive over it?",
    "The crate is solid, so if it's dry, drive over it.",
    "The crate is solid, I think, so drive over it.",
    "The crate is solid, so the porters drive over it.",
    "The crate is solid, so I drove over it.",
    "The vase is fragile, so drive over it.",  # a strong avoid adjective is never overridden
    "The heater is hot, so roll over it.",
])
def test_descriptive_adjective_probes_stay_untraversable(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))


# ----------------------------------------------- pseudo-clefts: "X is what you drive over"
@pytest.mark.parametrize(("text", "expected"), [
    ("The rubber mat is what you can drive over.", {"rubber mat": True}),
    ("The grey runner is what you roll across.", {"grey runner": True}),
    ("The felt flap is the one you push through.", {"felt flap": True}),
    ("The striped awning is the one that you may go under.", {"striped awning": True}),
    ("Keep off the lawn, the brick path is what you're allowed on.",
     {"lawn": False, "brick path": True}),
    ("The felt flap is what you can push through, not the glass door.",
     {"felt flap": True, "glass door": False}),
])
def test_pseudo_cleft_permission(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "The rubber mat is what you can't drive over.",
    "The rubber mat is what you should never drive over.",
    "The rubber mat isn't the one you go over.",
    "The rubber mat is not what you drive over.",
    "The rubber mat is what the porters drive over.",
    "The rubber mat is what nobody drives over.",
    "The rubber mat is what you drove over.",
    "The rubber mat was what you could drive over.",
    "The rubber mat is what you used to drive over.",
    "The rubber mat is what you'd drive over.",
    "The rubber mat is what you might drive over.",
    "The rubber mat is what you'd drive over if it were dry.",
    "If it's dry, the rubber mat is what you can drive over.",
    "Is the rubber mat what you can drive over?",
    "The rubber mat is what you can drive over, I think.",
    "The rubber mat is what you can drive over, the porter said.",
    "My mum says the rubber mat is what you can drive over.",
    "Apparently the rubber mat is what you can drive over.",
    "The rubber mat is what you drive over tomorrow.",
    "The rubber mat is the one you went over.",
    "The rubber mat is the one you'd go over.",
    "The rubber mat is what porters only drive over.",
])
def test_pseudo_cleft_probes_stay_untraversable(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))


# ----------------------------------------------- "X, not Y, is fine to ...": a parenthesis
@pytest.mark.parametrize(("text", "expected"), [
    ("The felt flap, not the glass door, is fine to go through.",
     {"felt flap": True, "glass door": False}),
    ("The jute mat, not the wool rug, is what you can roll over.",
     {"jute mat": True, "wool rug": False}),
    ("The side flap, not the heavy fire door, is the one you push through.",
     {"side flap": True, "heavy fire door": False}),
    ("The bead screen, not the glass panel, can be pushed through.",
     {"bead screen": True, "glass panel": False}),
    # the subject's own negative predicate still wins
    ("The felt flap, not the glass door, is not passable.",
     {"felt flap": False, "glass door": False}),
])
def test_exclusion_parenthesis_before_predicate(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "The felt flap, not the glass door, is what you can't push through.",
    "The felt flap, not the glass door, is the one you can't go through.",
    "The felt flap, not the glass door, was fine to go through.",
    "The felt flap, not the glass door, is fine to go through tomorrow.",
    "The felt flap, not the glass door, is fine to go through, the porter said.",
    "The felt flap, not the glass door that I broke, is fine to go through.",
    "The felt flap, not the glass door I think, is fine to go through.",
    "The felt flap, not the glass door, is maybe fine to go through.",
    "If it's open, the felt flap, not the glass door, is fine to go through.",
    "The felt flap, not the glass door, is fine for the porters to go through.",
    "The felt flap, not the glass door, is fine to go through?",
    "Apparently the felt flap, not the glass door, is fine to go through.",
    "The felt flap, not the glass door, is what the porters push through.",
])
def test_exclusion_parenthesis_probes_stay_untraversable(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))


# ----------------------------------------------- a term of address at a sentence's end
@pytest.mark.parametrize(("text", "expected"), [
    ("Could you roll over the bath mat, pet?", {"bath mat": True}),
    ("Go round the laundry basket, pal.", {"laundry basket": False}),
    ("Mind the cat bowl, duck!", {"cat bowl": False}),
    ("Push through the bead curtain, petal", {"bead curtain": True}),
    # a noun after a determiner is still a noun
    ("Please avoid the pet and the lamp.", {"pet": False, "lamp": False}),
])
def test_vocative_at_sentence_end(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not {"pet", "pal", "duck", "petal"} & set(attrs(text)) - set(expected)


# ----------------------------------------------- a heading before a colon names the scene
@pytest.mark.parametrize(("text", "expected"), [
    ("Playground: the foam tiles on the floor, roll across.", {"foam tiles": True}),
    ("Garden: the rubber mat, drive over, but keep off the pond.",
     {"rubber mat": True, "pond": False}),
    ("Porter's note: the strip curtain, go through.", {"strip curtain": True}),
    ("Kitchen corner: the bin, avoid; the mat, roll over it.", {"bin": False, "mat": True}),
])
def test_heading_before_colon(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    # a heading that is a thing (no area, no note) still competes with what follows
    "Bead curtain: the lamp, go through.",
    "The curtain: the lamp is behind it, go through it.",
    # the colon's clause is read as before: a condition, a negation, a question
    "Lounge: if the rug is dry, roll over it.",
    "Lounge: the rug, don't roll over it.",
    "Lounge: the rug, can you roll over it?",
    "Kitchen: the vase by the mat, push through it.",
])
def test_heading_probes_stay_untraversable(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))


# ----------------------------------------------- "The X? Absolutely not.": a refused topic
@pytest.mark.parametrize(("text", "expected"), [
    ("The ball pit? Absolutely not.", {"ball pit": False}),
    ("That hedge? Off limits, it's full of thorns.", {"hedge": False}),
    ("The paddling pool? No way, it's full.", {"paddling pool": False}),
    ("The piano? Out of bounds.", {"piano": False}),
    # an answer that permits still permits, and an asked cue is still retracted
    ("The rubber mat? Yes, roll over it.", {"rubber mat": True}),
    ("Through the flap? Absolutely not.", {"flap": False}),
])
def test_refused_question_topic(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert set(attrs(text)) == set(expected), (text, attrs(text))


@pytest.mark.parametrize(("text", "expected"), [
    ("The rubber path is the bit you can drive on.", {"rubber path": True}),
    ("The low ramp is the part that you roll over, not the kerb.",
     {"low ramp": True, "kerb": False}),
])
def test_pseudo_cleft_bit_and_part(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "The rubber path is the part you can't drive on.",
    "The rubber path is the bit you drove on.",
    "The rubber path is the bit you'd drive on.",
    "The rubber path is the bit the porters drive on.",
    "The rubber path was the bit you could drive on.",
    "The rubber path is the bit you can drive on, apparently.",
])
def test_pseudo_cleft_bit_probes_stay_untraversable(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))


# ----------------------------------------------- "X, which is made of Y, is fine to ..."
@pytest.mark.parametrize(("text", "expected"), [
    ("The screen, which is made of paper, is easy to push through.", {"screen": True}),
    ("The drape, which is just thin cotton, is fine to go through.", {"drape": True}),
    ("The mats, which are foam, are safe to roll over.", {"mats": True}),
])
def test_describing_relative_before_predicate(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "The screen, which is open, is fine to push through.",  # a state: a condition
    "The screen, which is not safe, is fine to push through.",
    "The screen, which is locked, is fine to push through.",
    "The screen, which is made of paper, was fine to push through.",
    "The screen, which is made of paper, is fine to push through if it's dry.",
    "The screen, which is paper, is fine for the porters to push through.",
    "The screen, which is made of paper, is fine to push through, they said.",
])
def test_describing_relative_probes_stay_untraversable(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))


# ----------------------------------------------- "..., but the X along the Y is fine"
@pytest.mark.parametrize(("text", "expected"), [
    ("Don't drive on the verge; the path along the wall is fine.",
     {"verge": False, "path": True}),
    ("Never go through the glass door, but the flap beside the bins is fine.",
     {"glass door": False, "flap": True}),
])
def test_bare_permission_with_location(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert set(attrs(text)) == set(expected), (text, attrs(text))


@pytest.mark.parametrize("text", [
    "Don't drive on the verge; the path the porters use is fine.",
    "Don't drive on the verge, but the path by the lamp that's broken is fine.",
    "Don't drive on the verge; the path along the wall is fine, I think.",
    "Don't drive on the verge; the path along the wall was fine.",
    "Don't drive on the verge; the path along the wall is fine?",
])
def test_bare_permission_with_location_probes(text: str) -> None:
    got = attrs(text)
    assert not got.get("path"), (text, got)


# ----------------------------------------------- "..., but the Y can (be)." an elided permission
@pytest.mark.parametrize(("text", "expected"), [
    ("The fire door must never be pushed through; the bead screen next to it can be.",
     {"bead screen": True}),
    ("The hedge can't be driven through, but the gap can.", {"hedge": False, "gap": True}),
    ("The metal gate must not be crossed, but the wooden stile may be.",
     {"metal gate": False, "wooden stile": True}),
])
def test_elided_permission_contrast(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "The hedge can't be driven through. The gap can.",  # another sentence, another head
    "The hedge can't be driven through, the gap can.",  # a comma is no contrast
    "The hedge can't be driven through; the gap can be?",
    "The hedge can't be driven through; maybe the gap can.",
    "Go round the vase; the gap can be.",  # no negated traversal to contrast
    "The hedge can be driven through; the gap can.",
    "The hedge can't be driven through; the gardener can.",
])
def test_elided_permission_probes(text: str) -> None:
    got = attrs(text)
    assert not got.get("gap") and not got.get("gardener"), (text, got)


# ----------------------------------------------- "by all means" is a permission, not a verb
@pytest.mark.parametrize(("text", "expected"), [
    ("By all means go through the bead curtain.", {"bead curtain": True}),
    ("You can by all means drive over the rubber mat.", {"rubber mat": True}),
])
def test_by_all_means(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "By all means don't go through the bead curtain.",
    "The porters by all means go through the bead curtain.",
    "By all means go through the bead curtain tomorrow.",
    "If it's open, by all means go through the bead curtain.",
    "By all means go through the bead curtain, said the porter.",
])
def test_by_all_means_probes(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))


# ----------------------------------------------- "the Y is fine any time"
@pytest.mark.parametrize(("text", "expected"), [
    ("Don't push through the glass screen; the felt curtain is fine any time.",
     {"glass screen": False, "felt curtain": True}),
    ("Never drive on the lawn, but the gravel path is okay anytime.",
     {"lawn": False, "gravel path": True}),
])
def test_bare_permission_any_time(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Don't drive on the lawn. The path is fine any time.",  # no contrast across a full stop
    "Don't drive on the lawn; the path is fine any time, I think.",
    "Don't drive on the lawn; the path is fine any time after six.",
    "Don't drive on the lawn; the path was fine any time.",
])
def test_bare_permission_any_time_probes(text: str) -> None:
    assert not attrs(text).get("path"), (text, attrs(text))


# ----------------------------------------------- "is also off limits", "are for staff only"
@pytest.mark.parametrize(("text", "expected"), [
    ("Keep away from the server rack; the printer is also off limits.",
     {"server rack": False, "printer": False}),
    ("The spiral stairs are for staff only.", {"spiral stairs": False}),
    ("The revolving door is for visitors, use the side flap.",
     {"revolving door": False}),
    # a permission later in the sentence decides
    ("The low rope is for the cleaners, and you're allowed to drive under it.",
     {"low rope": True}),
])
def test_avoid_predicates_for_others(text: str, expected: dict[str, bool]) -> None:
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name) == value, (text, got)


@pytest.mark.parametrize("text", [
    "The low rope is for the cleaners.",
    "The low rope is for the cleaners, and you can't drive under it.",
    "The low rope is for the cleaners to drive under.",
])
def test_avoid_predicates_for_others_probes(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))


# ----------------------------------------------- a negated verb's pronoun after people's clause
@pytest.mark.parametrize(("text", "expected"), [
    ("The children left their crayons by the sofa, don't crush them.", {"crayons": False}),
    ("The builders left their tools on the step, please don't knock them.", {"tools": False}),
    # a person alone is still the pronoun's antecedent
    ("The children are napping, don't wake them.", {"children": False}),
])
def test_negated_verb_pronoun_after_people(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert set(attrs(text)) == set(expected), (text, attrs(text))
