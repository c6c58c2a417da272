"""Twenty-third fresh set (``instructions_heldout_fresh23.jsonl``): the classes of the two
strict false traversables its first run showed (benchmarks/results/
instructions_fresh23_first_run.txt: 67/90 exact, 2 strict false traversables) and of the
misses found near them, each fixed as a class and tested here on new wordings (none of these
sentences is in a labelled file), with probes around each class that must keep their
reading."""

from __future__ import annotations

import pytest

from parsekit import attrs, check
from travnav.instruction import parse_instruction
from travnav.instruction.gate import name_fault
from travnav.instruction.types import Landmark


# ------------------------------------ a participle that opens a bare noun phrase is its modifier
@pytest.mark.parametrize(("text", "expected"), [
    ("Swinging doors ahead, push through them.", {"swinging doors": True}),
    ("Rolling shutters at the end, you can go under them.", {"rolling shutters": True}),
    ("Sliding doors by the lift, drive through them.", {"sliding doors": True}),
    ("Floating balloons in the hall, push through them, they're harmless.",
     {"floating balloons": True}),
    ("There are hanging beads over the arch, brush through them.", {"hanging beads": True}),
    ("Go through swinging doors at the end of the ward.", {"swinging doors": True}),
    ("Drive through hanging plastic strips.", {"hanging plastic strips": True}),
    ("Hanging ribbons are fine to brush through.", {"hanging ribbons": True}),
    ("Swinging saloon doors, push through them.", {"swinging saloon doors": True}),
    ("Hanging tinsel in the doorway, don't go through it.", {"hanging tinsel": False}),
    ("Broken glass on the floor, stay away from it.", {"broken glass": False}),
    ("Go through the curtain and hanging beads.", {"curtain": True, "hanging beads": True}),
    ("You'll see hanging tinsel, go through it.", {"hanging tinsel": True}),
    ("Cross folded mats, then stop.", {"folded mats": True}),
    ("Avoid trailing cables.", {"trailing cables": False}),
    ("Flattened boxes in the aisle, you can roll over them.", {"flattened boxes": True}),
    # a state adjective that is also a verb: a modifier where no imperative can stand
    ("There are open flaps at the door, go through them.", {"open flaps": True}),
    ("Go through open flaps.", {"open flaps": True}),
    ("Open mesh curtain ahead, push through it.", {"mesh curtain": False}),
    ("Open the flap and go through it.", {"flap": True}),
    ("Drive through the open door.", {"open door": True}),
    # probes that keep their reading: adjectives, a determiner, a participle after the noun,
    # a gerund subject with its verb, a participle clause after a comma
    ("Dangling ribbons by the door, you can push through them.", {"dangling ribbons": True}),
    ("Loose flaps at the entrance, you can push through them.", {"loose flaps": True}),
    ("Go through the hanging beads.", {"hanging beads": True}),
    ("The streamers hanging in the doorway, brush through them.", {"streamers": True}),
    ("Crossing the lawn is fine.", {"lawn": True}),
    ("Crossing cables is dangerous.", {"cables": False}),
    ("Proceed through the swinging doors, taking care around the trolley.",
     {"swinging doors": True, "trolley": False}),
])
def test_leading_participle_stays_in_the_name(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize(("text", "goal"), [
    ("Go to the ward, brushing curtains aside.", "ward"),
    ("Drive to the bay, nudging streamers aside.", "bay"),
    ("Go to the lab, pushing curtains aside as you go.", "lab"),
])
def test_participle_after_a_comma_opens_a_clause(text: str, goal: str) -> None:
    """After a comma a participle opens a participle clause, no noun phrase: the goal keeps
    its name and nothing is traversable."""
    r = parse_instruction(text)
    assert r.goal == goal and not any(lm.traversable for lm in r.landmarks), r


@pytest.mark.parametrize(("text", "dropped"), [
    ("Hanging streamers in the doorway, brush through them.", "streamers"),
    ("Go through swinging doors.", "doors"),
    ("There are rolling shutters, go under them.", "shutters"),
    ("Go through the hanging streamers.", "streamers"),
    ("Broken glass, drive over it.", "glass"),
    ("You'll see hanging tinsel, go through it.", "tinsel"),
    ("There's hanging bunting, go under it.", "bunting"),
])
def test_gate_refuses_a_name_without_its_participle(text: str, dropped: str) -> None:
    """The gate's own reading: a traversable name that left out the participle opening its
    noun phrase is less specific than the phrase the instruction used."""
    a = text.lower().rindex(dropped)
    assert name_fault(text, Landmark(dropped, True, "x", (a, a + len(dropped)))) is not None


@pytest.mark.parametrize(("text", "name", "cue"), [
    ("Go through the streamers.", "streamers", "Go through"),
    ("Keep going through the curtain.", "curtain", "going through"),
    ("Go through the hanging streamers.", "hanging streamers", "Go through"),
    # a subject's verb is no modifier, nor a gerund cue
    ("We've hung sheets to split the room; the robot is allowed through them.", "sheets",
     "allowed through"),
    ("Traversing grass is fine.", "grass", "Traversing ... is fine"),
])
def test_gate_keeps_a_name_with_nothing_dropped(text: str, name: str, cue: str) -> None:
    a = text.lower().rindex(name)
    assert name_fault(text, Landmark(name, True, cue, (a, a + len(name)))) is None


# ------------------------------------------ the bare floor named as the route is no landmark
@pytest.mark.parametrize(("text", "expected"), [
    ("Keep off the runner, please, go on the tiles instead.", {"runner": False}),
    ("Walk on the floor, not the rug.", {"rug": False}),
    ("Don't cross the lawn, roll on the tarmac instead.", {"lawn": False}),
    ("Stay off the mat and go over the tiles.", {"mat": False}),
    ("Keep off the carpet, drive on the floorboards instead.", {"carpet": False}),
    ("Go over the concrete, not the seedlings.", {"seedlings": False}),
    ("Drive across the ground to the shed.", {}),
    # probes that keep their reading: a named surface, a mat or rug on the floor, a cable
    # cover, grass and carpet (labelled traversable in the files), an avoided floor
    ("Drive over the cable cover.", {"cable cover": True}),
    ("Go over the rubber tiles.", {"rubber tiles": True}),
    ("Cross the tiled floor.", {"tiled floor": True}),
    ("Drive on the grass, not the flowerbed.", {"grass": True, "flowerbed": False}),
    ("You can go on the carpet.", {"carpet": True}),
    ("Drive on the mats only.", {"mats": True}),
    ("Stay off the tiles, they're wet.", {"tiles": False}),
    ("Don't drive on the floor by the sinks, it's wet.", {"floor": False}),
])
def test_bare_floor_route_is_no_landmark(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


def test_avoided_floor_stays_a_landmark() -> None:
    assert parse_instruction("Stay off the tiles, they're wet.").attributes == {"tiles": False}
    got = parse_instruction("Keep off the runner, please, go on the tiles instead.").attributes
    assert "tiles" not in got


# ------------------------------------ an avoiding verb's word after a determiner is a noun
@pytest.mark.parametrize(("text", "expected"), [
    ("The strip curtain behind the bar is fine to push through.", {"strip curtain": True}),
    ("Go past the bar and through the ribbon curtain.", {"ribbon curtain": True}),
    ("The plastic flaps at the bar are fine to drive through.", {"plastic flaps": True}),
    ("The bead curtain at the bus stop is fine to go through.", {"bead curtain": True}),
    # probes that keep their reading: the verbs still negate the cue after them
    ("Avoid going through the curtain.", {"curtain": False}),
    ("Refrain from crossing the lawn.", {"lawn": False}),
    ("Stop going over the rug.", {"rug": False}),
    ("Please stop driving over the cables.", {"cables": False}),
    ("Prevent it from going through the hedge.", {"hedge": False}),
    ("Make the robot stop crossing the lawn.", {"lawn": False}),
])
def test_avoiding_verb_word_as_noun(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ---------------------------------- an indefinite person as a cue's object names no landmark
@pytest.mark.parametrize(("text", "expected"), [
    ("Take the service lift, and don't bump anyone.", {}),
    ("Go over the mat and don't hit anybody.", {"mat": True}),
    ("Cross the rug, but mind everyone.", {"rug": True}),
    ("Take the ramp and don't bump into anyone.", {"ramp": True}),
    ("Push through the flaps, and watch out for everybody.", {"flaps": True}),
    ("The hedge, avoid it, and don't hit anyone.", {"hedge": False}),
    # probes: a named person stays a person (never traversable), a negation still counts
    ("The rug, don't let anyone go over it.", {"rug": False}),
    ("Don't bump the porter.", {"porter": False}),
])
def test_indefinite_person_object(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not {"anyone", "anybody", "everyone", "everybody"} & set(attrs(text))


# --------------------------------- the person a negated (or carried) "ask" names is no landmark
@pytest.mark.parametrize(("text", "expected"), [
    ("The rubber mat might be fine to cross, I'm not sure, ask the caretaker.",
     {"rubber mat": False}),
    ("The grille is probably okay to go over, not sure though, ask the porter.",
     {"grille": False}),
    ("Don't tell the nurse, but go through the curtain.", {"curtain": True}),
    ("Don't call the porter, just push through the flaps.", {"flaps": True}),
    # probes: other negated verbs still mark their object, doubt still refuses
    ("Don't ram the door.", {"door": False}),
    ("I'm not sure, go through the curtain.", {"curtain": False}),
])
def test_consulted_person_is_no_landmark(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not {"caretaker", "porter", "nurse"} & set(attrs(text))


# ------------------------------------------ "Porter here, ..." introduces the speaker
@pytest.mark.parametrize(("text", "expected"), [
    ("Porter here, the flaps are fine to push through.", {"flaps": True}),
    ("Caretaker here, the ramp and the mat are fine to cross.", {"ramp": True, "mat": True}),
    ("Teacher here: the foam mats are fine to roll over.", {"foam mats": True}),
    ("Nurse here. Avoid the drip stand.", {"drip stand": False}),
    ("Cleaner here, the runner is fine to drive on, the bucket is not.",
     {"runner": True, "bucket": False}),
    # probes: a thing pointed at stays, a person named in the instruction stays a person
    ("The dog here, avoid it.", {"dog": False}),
    ("Dog here, go round it.", {"dog": False}),
    ("Patient here, go round.", {"patient": False}),
    ("Mind the porter, then go through the flaps.", {"porter": False, "flaps": True}),
])
def test_speaker_introduction(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not {"porter", "caretaker", "teacher", "nurse", "cleaner"} & set(attrs(text)) - \
        set(expected)


# --------------------------------------- "it's not a Y." is a predicate noun, no exclusion
@pytest.mark.parametrize(("text", "expected"), [
    ("Avoid the crate, it's not a ramp.", {"crate": False}),
    ("Keep away from the beanbag, it's not a seat.", {"beanbag": False}),
    ("The bag is not a cushion, avoid it.", {"bag": False}),
    ("Go through the curtain, it's not a wall.", {"curtain": True}),
    ("Don't go over the box, it isn't a step.", {"box": False}),
    # probes: an exclusion, a phrase with its own relative clause, a contrast with "the"
    ("Go over the mat, not a rug.", {"mat": True, "rug": False}),
    ("That is not a curtain you should go through.", {"curtain": False}),
    ("Go through the curtain, not the door.", {"curtain": True, "door": False}),
])
def test_negated_predicate_noun(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not {"ramp", "seat", "cushion", "wall", "step"} & set(attrs(text)) - set(expected)


# --------------------------------------------- what a thing lacks ("has no cover") is no landmark
@pytest.mark.parametrize(("text", "expected"), [
    ("Avoid the bin, it's got no lid.", {"bin": False}),
    ("Keep off the drain, it has no grate.", {"drain": False}),
    ("The cable has no cover, so don't drive over it.", {"cable": False}),
    ("The mat has no edges, drive over it.", {"mat": True}),
    ("Stay away from the hole, it has got no cover.", {"hole": False}),
    # probes: a possessed defect still describes its owner, a thing named after "no" stays
    ("The doormat has a tear in it, avoid it.", {"doormat": False}),
    ("No, not the cable, drive over the mat.", {"cable": False, "mat": True}),
])
def test_lacked_part_is_no_landmark(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not {"lid", "grate", "cover", "edges"} & set(attrs(text))


# ------------------------------------------------------------------ "skip it" avoids it
@pytest.mark.parametrize(("text", "expected"), [
    ("The bath mat looks soggy, maybe skip it.", {"bath mat": False}),
    ("Skip the rug, go over the mat.", {"rug": False, "mat": True}),
    ("The foam wedge, skip it, go round.", {"foam wedge": False}),
    ("Skip going through the curtain.", {"curtain": False}),
    # probes: the noun ("a builders' skip") stays a noun
    ("Avoid the skip.", {"skip": False}),
    ("Skips along the wall, don't hit them; drive over the plates.",
     {"skips": False, "plates": True}),
])
def test_skip_avoids(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ------------------------------------- a room or corridor is nothing to drive over or under
@pytest.mark.parametrize(("text", "expected"), [
    ("There's a cable protector across the hallway. Drive over it.", {"cable protector": True}),
    ("There's a rope across the corridor, duck under it.", {"rope": True}),
    ("There's a threshold strip in the office; roll over it.",
     {"threshold strip": True}),
    ("There's a hose on the forecourt, you can go over it.", {"hose": True}),
    # probes: "through it" could mean the place, so it still competes; a thing still does
    ("There's a curtain across the corridor, go through it.", {"curtain": False}),
    ("There's a mat by the bin, drive over it.", {"mat": False}),
])
def test_place_is_no_rival_for_over_or_under(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ---------------------------- an ironic lead refuses the sentence's destination too
@pytest.mark.parametrize(("text", "expected"), [
    ("Oh great, sure, drive straight into the fish tank, that'll be fun.",
     {"fish tank": False}),
    ("Oh brilliant, go right into the glass cabinet.", {"glass cabinet": False}),
    ("Oh yeah, right, head into the pond.", {"pond": False}),
    ("Oh, sure, roll over the seedlings.", {"seedlings": False}),
    ("Oh absolutely, drive through the hedge, what could possibly go wrong.", {"hedge": False}),
    # probes: no irony, an ironic word later in the sentence is no lead, a sincere remark
    ("Drive into the lift, then over the mat.", {"mat": True}),
    ("Oh great, the lift is here, go into it.", {}),
])
def test_ironic_lead_refuses_destination(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert parse_instruction(text).goal in (None, "lift")
    assert "wrong" not in attrs(text)


# ------------------------------- a placeholder named at once after a comma: the name is the object
@pytest.mark.parametrize(("text", "expected"), [
    ("Push through the, the thing, the ribbon curtain, then stop.", {"ribbon curtain": True}),
    ("Go through the thing, the bead curtain.", {"bead curtain": True}),
    ("Roll over the thingy, the cable protector.", {"cable protector": True}),
    ("Avoid the whatsit, the fire extinguisher.", {"fire extinguisher": False}),
    ("Don't go through the thing, the glass door.", {"glass door": False}),
    ("If it's open, go through the thing, the bead curtain.", {"bead curtain": False}),
    # probes: a placeholder alone names nothing; a predicate after it is no object
    ("Go through the thing.", {}),
    ("Go over the stuff, the cables are fragile.", {"cables": False}),
])
def test_placeholder_then_name(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not {"thing", "thingy", "whatsit", "stuff"} & set(attrs(text))


# ------------------------- a corrected cue's alternative with a location by a pronoun
@pytest.mark.parametrize(("text", "expected"), [
    ("Go through the glass door, no, not the glass door, the flap beside it.",
     {"glass door": False, "flap": True}),
    ("Drive over the rug, er, no, not the rug, the mat next to it.", {"rug": False, "mat": True}),
    ("Push through the hedge, no, the gap by it.", {"hedge": False, "gap": True}),
    # probes: the alternative's own predicate still decides; a plain correction still reads
    ("Go through the curtain, no, the door next to it is locked.", {"curtain": False}),
    ("Go through the netting, no, not the netting, the canvas flap.",
     {"netting": False, "canvas flap": True}),
])
def test_located_alternative_after_correction(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------- "Is X a problem? It isn't, ..." denies the problem, not the thing
@pytest.mark.parametrize(("text", "expected"), [
    ("Is the rubber mat a problem for you? It isn't, so drive over it.", {"rubber mat": True}),
    ("Is the cable cover a problem? It isn't, it's flat, so roll over it.",
     {"cable cover": True}),
    ("Is the doormat an issue for you? It isn't, so go over it.", {"doormat": True}),
    # ... without "so" the gate's own reading still sees a negation left without its verb
    ("Is the doormat an issue for you? It isn't, go over it.", {"doormat": False}),
    ("Is the rug a problem? It isn't.", {}),
    ("Are the rubber mats a problem? They aren't, so drive over them.", {"rubber mats": True}),
    ("Are the cables a problem? They aren't, but don't drive over them.", {"cables": False}),
    # probes: a later caution or negation still decides; other questions keep the negation
    ("Is the glass door a problem? It isn't, but don't go through it.", {"glass door": False}),
    ("Is the rug okay? It isn't, so go round it.", {"rug": False}),
    ("Is the mat a problem? It is, avoid it.", {"mat": False}),
    ("The unit shall not, at any time, cross the lawn.", {"lawn": False}),
])
def test_denied_problem(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not {"problem", "issue"} & set(attrs(text))


# ------------------------------------------------ a speaker's verb is no part of a name
@pytest.mark.parametrize("text", [
    "My son says open streamers by the lift, you can push through them.",
    "The nurse says open curtains, go through them.",
])
def test_speech_verb_inside_a_name_never_passes(text: str) -> None:
    assert not any(lm.traversable for lm in parse_instruction(text).landmarks)


@pytest.mark.parametrize(("name", "ok"), [("son says", False), ("nurse told", False),
                                          ("bead curtain", True)])
def test_gate_name_with_speech_verb(name: str, ok: bool) -> None:
    text = f"Go through the {name}."
    a = text.index(name)
    assert (name_fault(text, Landmark(name, True, "Go through", (a, a + len(name)))) is None) \
        == ok


# ----------------------------- "don't get (too) close to X or Y" keeps away from both
@pytest.mark.parametrize(("text", "expected", "goal"), [
    ("Don't get too close to the kids or the bin.", {"kids": False, "bin": False}, None),
    ("Don't get close to the oven or the fryer.", {"oven": False, "fryer": False}, None),
    ("The guests are on the terrace, don't get too close to them or the heater.",
     {"guests": False, "heater": False}, None),
    ("Never go too close to the pond.", {"pond": False}, None),
    # probe: positive, it approaches its object
    ("Get close to the bed.", {}, "bed"),
])
def test_get_close_to(text: str, expected: dict[str, bool], goal: str | None) -> None:
    check(text, expected)
    assert set(attrs(text)) == set(expected)
    assert parse_instruction(text).goal == goal


# ------------------------- a plural head after a question's inverted copula is no verb
@pytest.mark.parametrize(("text", "name"), [
    ("Are the foam tiles a problem for you? They aren't, they're soft, so go over them.",
     "foam tiles"),
    ("Are the rubber mats an issue? No, drive over them.", "rubber mats"),
    ("Were the plastic strips a nuisance? Avoid them.", "plastic strips"),
])
def test_plural_head_after_inverted_copula(text: str, name: str) -> None:
    assert name in attrs(text), attrs(text)
