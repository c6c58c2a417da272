"""Issue 13, fourteenth fresh set (``instructions_heldout_fresh14.jsonl``) and the eval
suite's templates: the failure classes their first runs showed, each fixed as a class and
tested here on new wordings (none of these sentences is in a labelled file)."""

from __future__ import annotations

import pytest

from parsekit import attrs
from travnav.instruction.segment import clean, tokenize


def norms(text: str) -> list[str]:
    return [t.norm for t in clean(tokenize(text))]


# -------------------------------------------- coordinated names of one head (eval suite)
@pytest.mark.parametrize(("text", "expected"), [
    # a list with a conjunction names distinct things: the less specific one stays
    ("You may roll over the mat and the rubber mat.", {"mat": True, "rubber mat": True}),
    ("Push through the drape, the flap and the felt drape.",
     {"drape": True, "flap": True, "felt drape": True}),
    # the frame check (gate.py) reads "the blind or" as no subject of "can be pushed": a safe miss
    ("The blind or the bamboo blind can be pushed aside.",
     {"blind": False, "bamboo blind": True}),
    # an apposition still restates: "the mat, the rubber one" is the rubber mat
    ("Roll over the mat, the rubber one.", {"rubber mat": True}),
    ("Roll over the mat, the rubber mat.", {"rubber mat": True}),
    # a contrast keeps the safety rule: the bare name would find the excluded one
    ("Push through the flap and the felt flap but not the vinyl flap.",
     {"flap": False, "felt flap": True, "vinyl flap": False}),
])
def test_coordinated_names_are_distinct(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ----------------------------------------------- false traversables at the first run
@pytest.mark.parametrize(("text", "expected"), [
    # a plural pronoun means the plural noun before it, not every noun of the sentence
    ("The heater's by the wall, mind it; the floor cushions are flat, you can drive over "
     "them.", {"heater": False, "floor cushions": True}),
    ("The toolbox stays shut; the offcuts have been swept, drive across them.",
     {"offcuts": True}),
    # ... but a coordinated group is still "them"
    ("The boxes and the crates, go round them.", {"boxes": False, "crates": False}),
    # an -ing noun before a relative "that" keeps its noun ("plastic" alone would clear
    # every plastic thing)
    ("Push through the netting that's draped over the gap.", {"netting": True}),
    ("You can roll over the rubber matting that was put down today.",
     {"rubber matting": True}),
    # "leave X alone" is a caution; "alone" is never a landmark
    ("The easel's wobbly, leave it alone, and cross the dust sheet.",
     {"easel": False, "dust sheet": True}),
    # a cleft without "that": the focused phrase is the cue's object
    # a cleft with "we" as the cue's subject is no whitelisted frame (safe miss)
    ("It's the bamboo screen we push through.", {"bamboo screen": False}),
    ("It is the hedge you must avoid.", {"hedge": False}),
    ("Aim for the bench, wait, scratch that, it's the foam block you roll over.",
     {"foam block": True}),
])
def test_first_run_false_traversable_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# --------------------------------------------------------------- other classes
@pytest.mark.parametrize(("text", "expected"), [
    # an object-less cue takes its topic before an exclusion that follows it
    ("It's the velvet rope you drive under, not the barrier.",
     {"velvet rope": True, "barrier": False}),
    ("The bead screen you may pass through, never the window.",
     {"bead screen": True, "window": False}),
    # "the X, no." after a topic-only clause answers about that topic
    ("Roll over the hoses, but the frayed one by the tap, no.",
     {"hoses": False, "frayed hose": False}),
    ("The doormat you can cross, but the umbrella stand next to it, no, it tips over.",
     {"doormat": True, "umbrella stand": False}),
    # ... and before a noun phrase it is a correction
    ("The rug, no, the runner, go over it.", {"runner": True}),
    # "leave X alone / be / where it is" and a bare "leave it." are cautions
    ("Leave the crates where they are and push through the flaps.",
     {"crates": False, "flaps": True}),
    ("The sharps bin on the trolley, leave it.", {"sharps bin": False}),
    ("Leave the office and go over the mat.", {"mat": True}),
    # negated worry verbs state no caution
    ("Don't fret about the bean bags, drive over them.", {"bean bags": True}),
    # "keep outside", "hands off", the robot's own wheels
    ("Stay outside the taped square.", {"taped square": False}),
    ("The glass cabinet, hands off.", {"glass cabinet": False}),
    ("Never let the wheels touch the rug.", {"rug": False}),
])
def test_other_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


def test_restart_after_a_bare_determiner() -> None:
    assert norms("cross the, I mean the gangway") == ["cross", "the", "gangway"]
    assert norms("go over the, what's it called, the sill") == ["go", "over", "the", "sill"]
    assert norms("avoid the lamp, what do you call it, the standard lamp") == [
        "avoid", "the", "lamp", ",", "the", "standard", "lamp"]
    # a real list keeps its determiners
    assert norms("the, the curtain") == ["the", "curtain"]
    assert attrs("Roll over the, I mean the gym mat.") == {"gym mat": True}


# ------------------------------- nouns that locate another noun never take its statement
@pytest.mark.parametrize(("text", "expected"), [
    # a location after the subject, whatever the preposition ("outside", "past", "up
    # against", a number for a room, "at the end of", "close to", an adverb before it)
    ("Go around the bin, and the rug outside 14 is fine to roll across.",
     {"bin": False, "rug": True}),
    ("Watch the crate, and the tarp outside the shed is fine to drive over.",
     {"crate": False, "tarp": True}),
    ("The runner past the fire door is fine to cross.", {"runner": True}),
    ("The matting up against the lockers can be driven over.", {"matting": True}),
    ("The foam pad at the end of the ward is fine to roll onto.", {"foam pad": True}),
    ("The pallet close to the racking is fine to drive over.", {"pallet": True}),
    ("The doormat just inside the porch is fine to cross.", {"doormat": True}),
    ("The cushion to the left of the armchair is fine to roll over.", {"cushion": True}),
    ("The blanket alongside the cot is fine to drive over.", {"blanket": True}),
    # after a traversal cue's object, "under"/"beneath" locate it: no second path
    ("Roll over the cable cover under the desk.", {"cable cover": True}),
    ("Drive over the tarp beneath the scaffold and stop.", {"tarp": True}),
    # an object relative without "that" ending in its preposition describes the object
    ("Roll over the rug the puppy naps on, then stop.", {"rug": True}),
    ("Cross the mat the kids play on.", {"mat": True}),
])
def test_locating_nouns_never_take_the_statement(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


@pytest.mark.parametrize(("text", "expected"), [
    # "wait" as the verb is no correction
    ("Cross the rug then wait.", {"rug": True}),
    ("Push through the flaps and wait for me by the till.", {"flaps": True}),
    # ... as a marker it still is
    ("Cross the rug, wait, no, go round it.", {"rug": False}),
])
def test_wait_verb_or_correction(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------------------------------------- retractions, found probing the classes
@pytest.mark.parametrize(("text", "expected"), [
    # a clause that only takes back: "better not", "I don't think so", "said no one ever"
    ("Roll over the hose? Best not.", {"hose": False}),
    ("Cross the lawn, I don't think so.", {"lawn": False}),
    ("Push through the hedge, said no one ever.", {"hedge": False}),
    ("go through the flaps no better not", {"flaps": False}),
    ("Drive over the mat - no, scrap that.", {"mat": False}),
    ("Cross the decking. Belay that.", {"decking": False}),
    # "unless it's the X" excludes X (the bare name then finds it too: untraversable)
    ("Push through the curtain, unless it's the velvet curtain.",
     {"curtain": False, "velvet curtain": False}),
    # a contrast's object-less caution is about what the sentence let through
    ("Usually you'd cross the gravel, but this time go around.", {"gravel": False}),
    # ... not when it has its own object
    ("Cross the gravel but go round the planter.", {"gravel": True, "planter": False}),
    # a transcript's "no the Y" corrects
    # the frame check: "the mat no the" between cue and name is not accounted for (safe miss)
    ("roll over the mat no the rug", {"mat": False, "rug": False}),
    # an object after a traversal object locates it ("through the curtain across the door")
    ("Push through the drape across the alcove.", {"drape": True}),
    # "the X no." after a topic answers it
    ("Of the two mats, the rubber one you can cross, the coir one no.",
     {"rubber mat": True, "coir mat": False}),
    # indefinite pronouns are no landmark and a word after one is its verb
    ("Whoever parked the trolley there, go round it.", {"trolley": False}),
])
def test_retractions_and_contrasts(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ----------------------------------------------- topics, refinements and shared heads
@pytest.mark.parametrize(("text", "expected"), [
    # a caution about a topic clause with two nouns takes both (the safe side)
    ("The blue tub is empty, but the grey tub has paint in it, keep well away.",
     {"grey tub": False, "paint": False}),
    # an apposition refining the topic does not compete with it for an implicit object
    ("This mat, the ribbed one, you can drive on.", {"ribbed mat": True}),
    # "I mean" right after a refinement confirms it
    ("Push through the drape, the velvet one I mean, not the white.",
     {"velvet drape": True, "white drape": False}),
    # coordinated colour adjectives share the head noun that follows them
    ("The lilac and the teal flaps are fine to push through.",
     {"lilac flaps": True, "teal flaps": True}),
    ("Roll across the grey, the white and the brown mats.",
     {"grey mats": True, "white mats": True, "brown mats": True}),
])
def test_topics_refinements_shared_heads(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected
