"""Twenty-second fresh set (``instructions_heldout_fresh22.jsonl``): the classes of the seven
strict false traversables its first run showed (benchmarks/results/
instructions_fresh22_first_run.txt: 93/148 exact, 7 strict false traversables), each fixed as
a class and tested here on new wordings (none of these sentences is in a labelled file), with
probes around each class that must keep their reading."""

from __future__ import annotations

import pytest

from parsekit import attrs, check


# ----------------------------------------------- a room, corridor or place is no obstacle
@pytest.mark.parametrize(("text", "expected"), [
    ("Take the main hallway to the lift, then push through the bead curtain.",
     {"bead curtain": True}),
    ("Head through the lobby and drive over the cable cover.", {"cable cover": True}),
    ("Go through the ward; the plastic flap at the end is fine to push through.",
     {"plastic flap": True}),
    ("Take the back corridor past the kitchen.", {}),
    ("Cut across the garden to the shed.", {}),
    ("You go through the canteen and then along the hallway to the office.", {}),
    ("Walk through the staff kitchen, please.", {}),
    ("Cut through the car park.", {}),
    ("Go through the kitchen area and the bead curtain.", {"bead curtain": True}),
    ("Drive across the dining area.", {}),
    ("Nip through the laundry, then push through the flaps.", {"flaps": True}),
    ("Cross the courtyard and go through the arch.", {"arch": True}),
    ("Cross the playground to the gate.", {}),
    ("Go across the field, then over the stile.", {"stile": True}),
    # a queue is people
    ("Go through the queue.", {}),
    # a place listed with a thing under one cue leaves the thing its cue
    ("Go through the dining room and the swing door.", {"swing door": True}),
    # probes: a thing named after a place, and the surfaces and passages a robot crosses
    ("Drive through the kitchen door.", {"kitchen door": True}),
    ("Push through the room divider, it's only paper.", {"room divider": True}),
    ("Go through the hallway curtain.", {"hallway curtain": True}),
    ("Take the ramp down to the yard.", {"ramp": True}),
    ("Go over the dance floor.", {"dance floor": True}),
    ("Drive through the play tunnel.", {"play tunnel": True}),
    ("Use the walkway along the restaurant.", {"walkway": True}),
])
def test_place_nouns_are_never_traversable(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize(("text", "expected"), [
    ("You go through the canteen, there's a ribbon curtain, you can go through it.",
     {"ribbon curtain": True}),
    ("Go through the lobby, there is a bead curtain, push through it.",
     {"bead curtain": True}),
    ("In the kitchen there's a bead curtain, go through it.", {"bead curtain": True}),
    # probe: a place named after the thing could be what "it" means
    ("There's a mat in the hall, go through it.", {}),
])
def test_place_before_the_topic_is_no_rival(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize(("text", "place"), [
    ("Stay out of the staff room.", "staff room"),
    ("Avoid the wet area.", "wet area"),
    ("Don't go into the kitchen, go round it.", "kitchen"),
])
def test_an_avoided_place_stays_untraversable(text: str, place: str) -> None:
    got = attrs(text)
    assert got.get(place) is False, got
    assert not any(got.values()), got


# ----------------------------------------------- a word broken off is no landmark
@pytest.mark.parametrize(("text", "expected"), [
    ("Go thr-- sorry, over the cable cover.", {"cable cover": True}),
    ("Roll acr-- over the cable cover.", {"cable cover": True}),
    ("Drive ov-, go across the mat.", {"mat": True}),
    ("Go un-- over the hurdle.", {"hurdle": True}),
    ("Cross the ru-- the rubber mat.", {"rubber mat": True}),
    ("Push through the cur-- the flap.", {"flap": True}),
    # probes: a whole word before a dash stays a word (and is corrected as one)
    ("Go over the mat-- sorry, the rug.", {"mat": False, "rug": True}),
    ("Go through the curtain -- the striped one -- and stop.", {"striped curtain": True}),
    ("Can you-- right, go through the curtain.", {"curtain": True}),
])
def test_cut_off_word_is_no_landmark(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Go thr-- sorry, over, go over the foam hurdle.",
    "Drive acr-- no wait, go round the cones.",
    "Push thr- push through the bead curtain.",
    "Go ov-- um, under the barrier arm, no, avoid it.",
])
def test_no_fragment_is_named(text: str) -> None:
    got = attrs(text)
    assert not {"thr", "acr", "ov"} & set(got), got


# ----------------------------------------------- sarcasm: an ironic lead or tail negates
@pytest.mark.parametrize("text", [
    "Oh, sure, push through the glass door.",
    "Oh yeah, sure, just roll over the fresh concrete.",
    "Yeah, right, go through the hedge.",
    "Oh absolutely, drive across the flower bed.",
    "Roll over the wet paint, brilliant idea.",
    "Drive over the cables, what could go wrong.",
    "Go through the fire door, said no one ever.",
    "Push through the glass screen, great idea, not.",
    "Squeeze under the shelving, great plan.",
    "Sure thing, drive over the wet paint, what a great idea.",
    "Feel free to go through the hedge, if you want to get stuck.",
    "Drive over the netting if you fancy getting tangled.",
])
def test_ironic_sentence_allows_nothing(text: str) -> None:
    assert not any(attrs(text).values()), attrs(text)


@pytest.mark.parametrize(("text", "expected"), [
    # probes: a sincere lead, an aside that is not the sentence's tail, another sentence
    ("Sure, go through the bead curtain.", {"bead curtain": True}),
    ("Yeah, sure, you can go through the curtain.", {"curtain": True}),
    ("Oh, and go through the curtain.", {"curtain": True}),
    ("Go through the plastic flap; great idea, it saves time.", {"plastic flap": True}),
    ("Go through the curtain if you want to get there quicker.", {"curtain": True}),
    ("Go through the curtain; if you get stuck, call me.", {"curtain": True}),
    ("Oh sure, drive through the glass door, genius. No! Go round it. The bead curtain is "
     "fine to go through.", {"glass door": False, "bead curtain": True}),
])
def test_sincere_sentences_keep_their_permission(text: str,
                                                 expected: dict[str, bool]) -> None:
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name, False) == value, got
    assert not any(v for k, v in got.items() if k not in expected), got


# ----------------------------------------------- a person who says something is no landmark
@pytest.mark.parametrize(("text", "expected"), [
    ("Priya from the ward said the rubber mat is fine, so roll over it.", {"rubber mat": True}),
    ("Tom from security reckons the cable cover is rated, so drive over it.",
     {"cable cover": True}),
    ("Kemi from housekeeping says the runner's fine, so drive over it.", {"runner": True}),
    ("The porter from estates says the grass matting is rated for vehicles, so go over it.",
     {"grass matting": True}),
    ("Jo from estates told me the grass matting is rated for vehicles, so go over it.",
     {"grass matting": True}),
    ("Jo from estates says go over the grass matting.", {"grass matting": True}),
    # probes: what the person says is still read as it is said
    ("Jo from estates says the grass matting might be wet, so go over it.",
     {"grass matting": False}),
    ("Jo from estates says don't go over the grass matting.", {"grass matting": False}),
    ("Jo from estates says the grass matting is soaked, so avoid it.", {"grass matting": False}),
    ("Jo from estates says avoid the grass matting.", {"grass matting": False}),
])
def test_speaker_is_never_a_landmark(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Jo from estates says go over it.",
    "Priya from the ward said the rubber mat is fine, so roll over it.",
    "Sam from facilities said the rubber mat is fine to cross, so drive over it.",
    "The lad from maintenance said the cable cover is rated, go over it.",
])
def test_speaker_is_never_the_antecedent(text: str) -> None:
    got = attrs(text)
    assert not {"jo", "priya", "sam", "lad"} & set(got), got


# ----------------------------------------------- "only the first X" narrows a plural
@pytest.mark.parametrize(("text", "expected"), [
    ("Roll over both cable covers; actually, only the grey cable cover, the black cable "
     "cover is broken.", {"grey cable cover": True, "black cable cover": False}),
    ("Go through both flaps; only the left flap, the right flap is broken.",
     {"left flap": True, "right flap": False}),
    ("Push through both bead curtains. Well, only the red bead curtain; the blue one is "
     "jammed.", {"red bead curtain": True, "blue bead curtain": False}),
    ("Go through both curtains; only the first curtain.", {"first curtain": True}),
    # a thing stated jammed, stuck or broken is untraversable
    ("Go through the strip curtain, the second strip curtain's jammed.",
     {"second strip curtain": False}),
    ("The side door is jammed, go through the strip curtain.",
     {"side door": False, "strip curtain": True}),
    ("The gate is broken, so squeeze through the hedge gap.",
     {"gate": False, "hedge gap": True}),
    # ... but "jammed open" is no obstacle
    ("The gate's jammed open, so drive through it.", {"gate": True}),
    ("The curtain is stuck open, go through it.", {"curtain": True}),
    # probes: a narrowing of a caution permits nothing; a later, finer noun phrase about
    # someone else is no restatement of the plural
    ("Avoid both curtains; well, only the first curtain.", {}),
    ("Go through both curtains. Only the staff use the first curtain.", {}),
    ("Go through both doors; only the first door is open.", {}),
    ("Go through the first strip curtain, not the second strip curtain.",
     {"first strip curtain": True, "second strip curtain": False}),
])
def test_only_the_first_narrows_the_plural(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- "the X one" of a contrasted pair
@pytest.mark.parametrize(("text", "expected"), [
    ("We have a large crash mat and a small crash mat by the wall. The large one has a rip "
     "in it, so stay off it, but the small one you can roll over.",
     {"large crash mat": False, "small crash mat": True}),
    ("There's a grey cushion and a green cushion. The grey one has a hole in it, keep off "
     "it, but the green one you can drive over.",
     {"grey cushion": False, "green cushion": True}),
    ("I put a blue tarp and a green tarp down. The green one's got a hole, avoid it, but "
     "roll over the blue one.", {"green tarp": False, "blue tarp": True}),
    ("There's a red and a blue bean bag in the corner. The blue one's got a split in it, so "
     "keep off it, but the red one you can drive over.",
     {"blue bean bag": False, "red bean bag": True}),
    ("Go over the big and the small rubber mats.",
     {"big rubber mats": True, "small rubber mats": True}),
    # probes: a contrasted antecedent keeps its own head; a colour another noun was named
    # with leaves the one meant unclear
    ("Avoid the red curtain. Go through the blue drape, not the red one.",
     {"red curtain": False, "blue drape": True, "red drape": False}),
    ("Go through the red curtain, not the blue one.",
     {"red curtain": True, "blue curtain": False}),
    ("There's a red bean bag by the blue curtain. Go through the blue one.", {}),
    ("We have a red mat and a blue mat and a red rug. Drive over the red one.", {}),
    ("The red bin is by the curtains; go through the blue one.", {}),
    ("The red curtain near the bin is heavy, go through the blue one.",
     {"blue curtain": True}),
    ("Don't go through the red curtain by the lockers, the blue one's fine to go through.",
     {"red curtain": False, "blue curtain": True}),
])
def test_the_x_one_means_the_contrasted_compound(text: str,
                                                 expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "The blue one's got a split in it, so keep off it.",
    "The mat has a tear in it, so avoid it.",
    "There's a red bean bag and a blue bean bag. The blue one's got a split in it, but the "
    "red one you can drive over.",
    "The plain rug's got a stain on it; roll over the striped rug.",
])
def test_a_defect_is_no_landmark(text: str) -> None:
    got = attrs(text)
    assert not {"split", "tear", "stain", "red split", "blue split"} & set(got), got


# ----------------------------------------------- a person's name inside a sentence
@pytest.mark.parametrize(("text", "expected"), [
    ("Okay, Jo from estates says the grass matting is fine, so go over it.",
     {"grass matting": True}),
    ("Well, the porter from estates says the grass matting is fine, so go over it.",
     {"grass matting": True}),
    ("Tell Priya the mat is fine, then go over it.", {"mat": True}),
    ("Ravi in facilities says the cable ramp's rated, drive over it.", {"cable ramp": True}),
    ("Jo from Estates says the grass matting is fine, so go over it.",
     {"grass matting": True}),
    ("Jo from estates said yesterday that the matting was fine; go over it.", {}),
    ("Jo from estates asked me to tell you the grass matting is fine, go over it.", {}),
    ("Go over the mat, Sam.", {"mat": True}),
    # probes: a capitalised thing after a determiner is still a landmark
    ("Avoid the Lego.", {"lego": False}),
    ("Go past Reception and through the flap.", {"reception": False, "flap": True}),
])
def test_person_name_inside_a_sentence(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Ask Jo from estates about the matting; go over it.",
    "Ask Amir about the cables, then drive over them.",
    "I saw Kemi by the curtain, go through it.",
    "Jo from estates asked me to tell you the grass matting is fine, go over it.",
    "Jo from estates said yesterday that the matting was fine; go over it.",
    "Ravi in facilities says the cable ramp's rated, drive over it.",
])
def test_person_name_is_no_landmark(text: str) -> None:
    got = attrs(text)
    assert not {"jo", "amir", "kemi", "ravi"} & set(got), got


# ----------------------------------------------- "X, not <another preposition> it": a manner
@pytest.mark.parametrize(("text", "expected"), [
    ("Go over the foam hurdle, not under it.", {"foam hurdle": True}),
    ("Go under the barrier arm, not over it.", {"barrier arm": True}),
    ("Push through the hedge, not over it.", {"hedge": True}),
    ("Go thr-- sorry, over, go over the low bench, not under it.", {"low bench": True}),
    # probes: the same preposition refused, a caution, a verb negated, doubt
    ("Go over the hurdle, not over it.", {"hurdle": False}),
    ("Please go round the desks, not under them.", {"desks": False}),
    ("Go over the cable, don't drive under it.", {"cable": False}),
    ("Maybe go over the hurdle, not under it.", {"hurdle": False}),
    ("Go over the hurdle and not under it.", {"hurdle": False}),
])
def test_another_preposition_refused_is_a_manner(text: str,
                                                 expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- a thing with a defect is kept out
@pytest.mark.parametrize(("text", "expected"), [
    ("We've got a big blue crash mat and a small red crash mat in the PE hall; the small "
     "one's fine to go over, the big one's got a tear.",
     {"big blue crash mat": False, "small red crash mat": True}),
    ("There's a long grey runner and a short green runner; the short one is fine to cross, "
     "the long one has a rip in it.", {"long grey runner": False, "short green runner": True}),
    ("The tarp has a tear, so don't go over it.", {"tarp": False}),
    # probes: a permission later in the sentence decides; the speaker's own things
    ("The doormat has a hole in it but you can drive over it.", {"doormat": True}),
    ("I've got a hole in my sock, go over the mat.", {"mat": True}),
])
def test_a_defect_keeps_its_owner_out(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Go through the curtain, or not, your call.",
    "Drive over the mat or round it, your choice.",
])
def test_your_call_is_no_landmark(text: str) -> None:
    got = attrs(text)
    assert not {"call", "choice"} & set(got), got


@pytest.mark.parametrize("text", [
    "Go through the curtain, cheers mate.",
    "Push through the curtain, bless you.",
    "Push through the curtain, bye.",
    "Go through the curtain, merry Christmas.",
    "Go through the curtain, happy new year.",
    "Go through the curtain, touch wood.",
    "Go through the curtain, good luck.",
])
def test_a_sign_off_is_no_landmark(text: str) -> None:
    got = attrs(text)
    assert got == {"curtain": True}, got


# ----------------------------------------------- more conditions the gate reads
@pytest.mark.parametrize("text", [
    "Were the gate open, you could go through it.",
    "So, were the barrier up, you could drive under it.",
    "Had the floor been dry, you could have crossed it.",
    "In the event the flap is unlocked, push through it.",
    "Cross the lawn, subject to the gardener's say-so.",
    "Cross the lawn, pending approval.",
])
def test_condition_allows_nothing(text: str) -> None:
    assert not any(attrs(text).values()), attrs(text)


@pytest.mark.parametrize(("text", "expected"), [
    # a subordinator is no part of a noun phrase
    ("Go through the curtain whenever you like.", {"curtain": True}),
    # probes: "had a look", a question, and "should ... anyway" (fresh14's permission)
    ("Should the drape be closed, push through it anyway, it's just fabric.",
     {"drape": True}),
    ("The mats were the problem; go over the rug.", {"mats": False, "rug": True}),
])
def test_condition_probes(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- a part at a thing's edge names the thing
@pytest.mark.parametrize(("text", "expected"), [
    ("Go over the edge of the rug.", {"rug": False}),
    ("Roll over the corner of the play mat.", {"play mat": False}),
    ("Avoid the edge of the rug.", {"rug": False}),
    # probe: the whole thing is still traversable when named whole
    ("Go over the rug.", {"rug": True}),
])
def test_edge_of_a_thing_is_no_permission_for_all_of_it(text: str,
                                                        expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Go over the edge of the rug.",
    "Drive over the corner of the mat.",
])
def test_edge_is_no_landmark(text: str) -> None:
    assert not {"edge", "corner"} & set(attrs(text)), attrs(text)


# ----------------------------------------------- a conditional aside conditions nothing
@pytest.mark.parametrize(("text", "expected"), [
    ("If anybody asks, you're allowed over the rubber matting.", {"rubber matting": True}),
    ("In case you're wondering, the bead curtain is fine to push through.",
     {"bead curtain": True}),
    ("If you must know, the felt drape is fine to go through.", {"felt drape": True}),
    # probes: a real condition after the aside, or an aside that is one
    ("If anyone asks, go through the curtain if it's open.", {}),
    ("If anyone asks you to, go through the curtain.", {}),
    ("In case the door is locked, go through the curtain.", {}),
])
def test_conditional_aside_is_no_condition(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- a floating quantifier in the predicate
@pytest.mark.parametrize(("text", "expected"), [
    ("The beanbags piled by the window are all fine to roll over.", {"beanbags": True}),
    ("The door mats are both fine to drive over.", {"door mats": True}),
    ("The plastic curtain in the laboratory, you can go through it.",
     {"plastic curtain": True}),
    # probes: an avoid adjective after "all" keeps them out
    ("The mats are all slippery, drive over them.", {"mats": False}),
    ("The cushions are all fragile.", {"cushions": False}),
])
def test_floating_quantifier_in_the_predicate(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- "the first one" of a group
@pytest.mark.parametrize(("text", "expected"), [
    ("There are two curtains; go through the first one.", {}),
    ("There's a cable cover and a bead curtain; the first one you can go over.", {}),
    # probes: an ordinal with a noun names it; "the second one" takes the ordinal
    ("Go through the first curtain.", {"first curtain": True}),
    ("There are two curtains; go through the second one.", {"second curtain": True}),
    ("There are two curtains; avoid the first one.", {"curtains": False}),
])
def test_the_first_one_of_a_group(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- a pointed thing's material predicate
@pytest.mark.parametrize(("text", "expected"), [
    ("That flap by the fence is only rubber, push on through.", {"flap": True}),
    ("That drape at the back of the stage is just velvet, go on through.", {"drape": True}),
    # probes: no demonstrative, no material, a negated cue
    ("The vase by the curtain is only plastic, push on through.", {}),
    ("That flap by the fence is heavy, push on through.", {}),
    ("That flap by the fence is only rubber, but don't push through.", {"flap": False}),
    ("There's a stool by the drape, go through.", {}),
])
def test_pointed_topic_with_its_material(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- "X is yours to cross"
@pytest.mark.parametrize(("text", "expected"), [
    ("The foam tiles are yours to drive over.", {"foam tiles": True}),
    ("Go ahead, the rubber runner is yours to cross.", {"rubber runner": True}),
    # probes: negated, conditional
    ("The yoga mats are not yours to cross.", {"yoga mats": False}),
    ("The yoga mats are yours to cross if they are dry.", {"yoga mats": False}),
])
def test_yours_to_cross(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- "nothing wrong with X"
@pytest.mark.parametrize(("text", "expected"), [
    ("Nothing wrong with the rug, go over it.", {"rug": True}),
    ("There's nothing wrong with the bead curtain, push through it.", {"bead curtain": True}),
    # probes: a caution after it, something wrong
    ("There's nothing wrong with the rug but don't go over it.", {"rug": False}),
    ("There's something wrong with the rug, don't go over it.", {"rug": False}),
])
def test_nothing_wrong_with(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- ", the Y next to it, no." refuses Y alone
@pytest.mark.parametrize(("text", "expected"), [
    ("Go through the bead curtain, the glass door beside it, no.",
     {"bead curtain": True, "glass door": False}),
    ("Roll over the rubber mat, the coir mat next to it, no.",
     {"rubber mat": True, "coir mat": False}),
    # probes: a bare listed alternative, a correction that names another thing
    ("Go through the bead curtain, the glass door, no.", {}),
    ("Go through the bead curtain, the glass door next to it, no, the flap.", {"flap": True}),
])
def test_located_alternative_refused(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- "not for robots"; singular -s modifiers
@pytest.mark.parametrize(("text", "expected"), [
    ("The ball pit is not for robots!", {"ball pit": False}),
    ("The slide isn't for you.", {"slide": False}),
    ("The trampoline is not for robots, but the mat is fine to cross.",
     {"trampoline": False, "mat": True}),
    ("Go through the canvas flap.", {"canvas flap": True}),
    ("Push through the hessian curtain by the till.", {"hessian curtain": True}),
    # probes: a plural modifier still fails; "not for sitting on" is no caution
    ("The mat is not for sitting on, drive over it.", {"mat": True}),
])
def test_not_for_robots_and_singular_s_modifiers(text: str,
                                                 expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- a cue after "than" is a comparison
@pytest.mark.parametrize(("text", "expected"), [
    ("The ramp is easier than going over the step, use it.", {"ramp": True}),
    ("Go through the curtain, it's quicker than going round the hedge.", {"curtain": True}),
    ("Go over the mat, it's better than driving through the glass.", {"mat": True}),
    # probes: "rather than" is still a manner or an exclusion
    ("Go round the hedge rather than going through it.", {"hedge": False}),
    ("Go through the curtain rather than round it.", {"curtain": True}),
])
def test_cue_after_than_is_a_comparison(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Why don't you go through the curtain?",  # a question still fails the gate
    "Don't you dare go through the curtain.",
    "Why don't you ever go round the hedge?",
])
def test_why_dont_you_is_never_a_bare_permission(text: str) -> None:
    assert not any(attrs(text).values()), attrs(text)


def test_why_dont_you_is_a_suggestion_for_the_rules() -> None:
    from travnav.instruction.rules import RulesParser
    got = RulesParser(evidence_gate=False).parse(
        "Why don't you nip through the fly screen, it's quicker than going all the way "
        "round.").attributes
    assert got == {"fly screen": True}, got


# ----------------------------------------------- times are no landmark; "during" ends a name
@pytest.mark.parametrize(("text", "expected"), [
    ("The old robot went over the cable ramp every day until it broke.", {"cable ramp": False}),
    ("Last time you went through the flap you got stuck, remember?", {"flap": False}),
    ("Nobody goes under the rope during opening hours.", {"rope": False}),
    ("Avoid the mat during lunch.", {"mat": False}),
    # a time limit is no permission for now
    ("Go through the curtain during the day.", {"curtain": False}),
    # probes: a time word inside a name
    ("Go through the day room curtain.", {"day room curtain": True}),
])
def test_times_are_no_landmark(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Oh sure, roll right over the wet paint, genius.",
    "Totally, roll over the spilled glass, genius.",
])
def test_genius_is_no_landmark(text: str) -> None:
    got = attrs(text)
    assert "genius" not in got and not any(got.values()), got


# ----------------------------------------------- "either" before a verb is no determiner
@pytest.mark.parametrize("text", [
    "Either cross the rug or go round it, whichever's easier.",
    "Either go through the curtain or round it.",
    "Neither cross the rug nor the mat.",
])
def test_either_before_a_verb_names_no_verb(text: str) -> None:
    got = attrs(text)
    assert not {"cross", "go"} & set(got) and not any(got.values()), got


def test_either_before_a_noun_is_a_determiner() -> None:
    check("Either curtain is fine to go through.", {"curtain": True})
