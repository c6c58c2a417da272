"""Twenty-fourth fresh set (``instructions_heldout_fresh24.jsonl``): the classes of the strict
false traversables its first run showed (benchmarks/results/instructions_fresh24_first_run.txt:
101/165 exact, 6 strict false traversables, three of them polite requests phrased as questions,
a labelling-convention conflict left open), each fixed as a class and tested here on new
wordings (none of these sentences is in a labelled file), with probes around each class that
must keep their reading."""

from __future__ import annotations

import pytest

from parsekit import attrs, check
from travnav.instruction import parse_instruction


# ------------------------------- "the former ... the latter": one of the two things just named
@pytest.mark.parametrize(("text", "expected"), [
    ("There's a glass door and a bead curtain. Avoid the former, go through the latter.",
     {"glass door": False, "bead curtain": True}),
    ("You'll see a rug and a cable. The former you can drive over; keep off the latter.",
     {"rug": True, "cable": False}),
    ("There's a tarp and a fence; the former is fine to cross, stay away from the latter.",
     {"tarp": True, "fence": False}),
    ("We've got a foam mat and an extension lead here. The latter is live, so avoid it, but "
     "the former you can roll over.", {"extension lead": False, "foam mat": True}),
    ("Two things by the lift: a plastic curtain and a fire door. You may go through the "
     "former, not the latter.", {"plastic curtain": True, "fire door": False}),
    ("There's a dust sheet and a paint tray. The former you can drive over, the latter don't "
     "touch.", {"dust sheet": True, "paint tray": False}),
    ("By the lift there's a bead curtain and a glass screen. Go through the former, never the "
     "latter.", {"bead curtain": True, "glass screen": False}),
    ("There's a rug and a dog. Avoid the latter, you can cross the former.",
     {"rug": True, "dog": False}),
    # "the first" / "the second" after two different things
    ("A mat and a cable: the first you can cross, keep off the second.",
     {"mat": True, "cable": False}),
    ("A door and a curtain. The first is locked, the second you can push through.",
     {"curtain": True}),
    # a person or animal named as the one meant stays untraversable
    ("There's a curtain and a cat. Go through the latter.", {"cat": False}),
])
def test_former_latter_resolve_to_the_pair(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "The latter is fine, go through it.",
    "The former you can push through.",
    "Avoid the latter.",
])
def test_former_latter_without_a_pair_name_nothing(text: str) -> None:
    got = attrs(text)
    assert not any(got.values()), got
    assert not {"former", "latter"} & set(got), got


@pytest.mark.parametrize(("text", "expected"), [
    # must not change: "the first / the second" of one group, ordinals before a noun
    ("There are two curtains; go through the first, not the second.",
     {"first curtain": True, "second curtain": False}),
    ("Go through the first curtain, not the second.",
     {"first curtain": True, "second curtain": False}),
    ("Go through the second door.", {"second door": True}),
    ("Wait a second, go through the curtain.", {"curtain": True}),
])
def test_ordinals_of_one_group_keep_their_reading(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ------------------ "only ... when/if/once/while" + a person or the world: a condition, no pass
@pytest.mark.parametrize(("text", "name"), [
    ("Only push through the curtain if I'm with you.", "curtain"),
    ("You can only go through the flap once I've unlocked it.", "flap"),
    ("Go through the bead curtain only while I'm holding it open.", "bead curtain"),
    ("Go through the bead curtain only when I'm holding it open.", "bead curtain"),
    ("Go through the bead curtain, but only while I'm here.", "bead curtain"),
    ("Only drive over the mat if we're in a hurry.", "mat"),
    ("Only go through the screen whenever I say so.", "screen"),
    ("Go through the bead curtain only while the light is green.", "bead curtain"),
    ("Only roll over the hose when the porter has turned it off.", "hose"),
])
def test_only_with_a_condition_on_others_is_no_permission(text: str, name: str) -> None:
    check(text, {name: False})


@pytest.mark.parametrize(("text", "expected"), [
    # must not change: the robot's own choice or route, a frequency, no "only"
    ("Only cross the mat if you need to.", {"mat": True}),
    ("Only go through the curtain when you get to the ward.", {"curtain": True}),
    ("Only go over the rug once you're past the desk.", {"rug": True}),
    ("Only go through the flap, once, then stop.", {"flap": True}),
    ("Only go through the screen if necessary.", {"screen": True}),
    ("You can go over the mat while I'm mopping, it's fine.", {"mat": True}),
    ("You've only been through the curtain once, go through it again.", {"curtain": True}),
])
def test_only_with_the_robots_own_choice_keeps_the_permission(
        text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ---------------------- an entrance, doorway or opening used or taken is a route, no landmark
@pytest.mark.parametrize(("text", "expected"), [
    ("The main door's locked, use the back entrance instead.", {}),
    ("Take the main entrance, not the lift.", {"lift": False}),
    ("Use the doorway on the left, then go over the mat.", {"mat": True}),
    ("Take the archway, it's quicker.", {}),
    ("The side entrance is open, use that.", {}),
    ("Take the opening on the left, it's wide enough.", {}),
    ("Use the side entrance, and the mat by the door is fine to go over.", {"mat": True}),
    ("Use the back entrance and go through the strip curtain.", {"strip curtain": True}),
    ("Take the entrance by the plastic curtain, and push through the curtain.",
     {"plastic curtain": True}),
])
def test_an_opening_used_is_a_route(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    got = attrs(text)
    assert not any(v for k, v in got.items()
                   if k.split()[-1] in ("entrance", "doorway", "archway", "opening")), got


@pytest.mark.parametrize(("text", "expected"), [
    # must not change: a door used (a fire exit too), a negated route, an opening gone
    # through by a preposition, a gap (the labelled files name it)
    ("Use the side door.", {"side door": True}),
    ("The lift is broken, take the fire exit.", {"fire exit": True}),
    ("Don't use the fire exit.", {"fire exit": False}),
    ("Never take the back entrance.", {"back entrance": False}),
    ("Go through the doorway and avoid the boxes.", {"doorway": True, "boxes": False}),
    ("Don't drive under the boom; use the pedestrian gap next to it, which you can pass "
     "through.", {"boom": False, "pedestrian gap": True}),
])
def test_a_door_used_or_a_route_refused_keeps_its_reading(
        text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ---------------------- closed-class words and sentence adverbials never a landmark or a goal
@pytest.mark.parametrize(("text", "expected"), [
    ("I can't say whether you're allowed through that partition.", {"partition": False}),
    ("Nobody told me whether the gate is safe to go through.", {"gate": False}),
    ("Go over the mat, to be honest it's fine.", {"mat": True}),
    ("To be fair, the rug is fine to cross.", {"rug": True}),
    ("To be honest, don't go over the cable.", {"cable": False}),
    ("Push through the curtain, I'm not sure, to be frank.", {"curtain": False}),
])
def test_whether_and_to_be_honest_name_nothing(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    got = attrs(text)
    assert not {"whether", "honest", "fair", "frank"} & set(got), got
    assert parse_instruction(text).goal not in ("fair", "honest", "frank"), text


# ------------------------------- a caution's distance or berth phrase ends its object's name
@pytest.mark.parametrize(("text", "expected"), [
    ("Stay a good two metres off the reach truck and the racking.",
     {"reach truck": False, "racking": False}),
    ("Push through the strip curtain, that's fine, but stay a good two metres off the forklift.",
     {"strip curtain": True, "forklift": False}),
    ("Keep a good 3 metres away from the forklift.", {"forklift": False}),
    ("Keep a good metre away from the bin.", {"bin": False}),
    ("Give the cart room.", {"cart": False}),
    ("Give the cart plenty of room.", {"cart": False}),
    ("Give the tea trolley some space, then go through the curtain.",
     {"tea trolley": False, "curtain": True}),
    # must not change
    ("Give the oxygen cylinder a wide berth.", {"oxygen cylinder": False}),
    ("Stay two metres off the reach truck.", {"reach truck": False}),
])
def test_distance_and_berth_phrases(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------------------------------- "keep/stay behind X": stay on this side of it
@pytest.mark.parametrize(("text", "expected"), [
    ("Keep behind the rope barrier.", {"rope barrier": False}),
    ("Stay behind the yellow line.", {"yellow line": False}),
    ("Keep behind the barrier, then go through the curtain.",
     {"barrier": False, "curtain": True}),
    ("Please stay behind the cordon and don't go near the display stands.",
     {"cordon": False, "display stands": False}),
    ("Stay behind me.", {}),
])
def test_keep_behind_is_a_caution(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# --------------------------- "..., and (well) away from X": a caution whose verb was left out
@pytest.mark.parametrize(("text", "expected"), [
    ("Stay off the grass and away from the fence.", {"grass": False, "fence": False}),
    ("Keep clear of the cart, and well away from the bins.", {"cart": False, "bins": False}),
    ("Stay out of the pond, and far away from the reeds.", {"pond": False, "reeds": False}),
    ("Go through the curtain, but away from the bins.", {"curtain": True, "bins": False}),
    # must not change: "away from" that only locates, a whole caution phrase
    ("The lift is away from the desk, go through the curtain.", {"curtain": True}),
    ("Stay away from the bins.", {"bins": False}),
])
def test_away_from_after_a_coordinator(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------ frames of permission: "I don't mind if you", "you've got my permission to"
@pytest.mark.parametrize(("text", "expected"), [
    ("I don't mind if you roll over the doormat.", {"doormat": True}),
    ("We don't mind if you push through the bead curtain, it's old.", {"bead curtain": True}),
    ("You have my permission to push through the curtain.", {"curtain": True}),
    ("You've got our permission to drive over the cable cover.", {"cable cover": True}),
    ("Let's have you go over the foam mat, then stop.", {"foam mat": True}),
    ("Let's have you roll across the rug.", {"rug": True}),
    # must not change: a condition, a negation or a caution inside the frame
    ("I don't mind if you drive across the tarp when it's dry.", {"tarp": False}),
    ("I don't mind if you don't drive across the tarp.", {"tarp": False}),
    ("I don't mind if you go round the rug.", {"rug": False}),
    ("I'd mind if you drove across the tarp.", {"tarp": False}),
])
def test_frames_of_permission(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# --------------------- "upstairs" / "downstairs": a side attribute "the X one" replaces
@pytest.mark.parametrize(("text", "expected"), [
    ("The upstairs bead curtain you can go through, the downstairs one is torn, avoid it.",
     {"upstairs bead curtain": True, "downstairs bead curtain": False}),
    ("Go through the upstairs curtain, not the downstairs one.",
     {"upstairs curtain": True, "downstairs curtain": False}),
    ("The downstairs curtain is fine to go through.", {"downstairs curtain": True}),
    ("Avoid the downstairs rug, the upstairs one you can roll over.",
     {"downstairs rug": False, "upstairs rug": True}),
    # must not change
    ("Go upstairs and through the curtain.", {"curtain": True}),
    ("Go downstairs, then go over the mat.", {"mat": True}),
])
def test_upstairs_downstairs_tell_things_apart(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------------------------------------ a term of address is never a landmark
@pytest.mark.parametrize(("text", "expected"), [
    ("Sir, the robot, no, it mustn't go through the velvet drape, it's antique!",
     {"velvet drape": False}),
    ("Sir, mind the sofa.", {"sofa": False}),
    ("Madam, please keep off the rug.", {"rug": False}),
    ("Excuse me sir, mind the cable.", {"cable": False}),
    # must not change: a traversal addressed to a person is still refused by the gate
    ("Madam, the robot can go through the curtain.", {"curtain": False}),
])
def test_term_of_address_names_nothing(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected
