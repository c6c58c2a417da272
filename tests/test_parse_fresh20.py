"""Issue 13, twentieth fresh set (``instructions_heldout_fresh20.jsonl``): the failure classes
its first run showed (benchmarks/results/instructions_fresh20_first_run.txt: 39/71 exact, 9
strict false traversables), each fixed as a class and tested here on new wordings (none of
these sentences is in a labelled file)."""

from __future__ import annotations

import pytest

from parsekit import attrs, check


# ----------------------------------------------- idioms around a cue
@pytest.mark.parametrize(("text", "expected"), [
    # an oath or idiom whose noun is no place is no landmark
    ("Cross my heart, the felt flaps are soft, push through them.", {"felt flaps": True}),
    ("Fingers crossed the lift works; roll over the threshold ramp.",
     {"threshold ramp": True}),
    ("I heard it through the grapevine, but roll over the cork mat anyway.",
     {"cork mat": True}),
    # an idiom predicate after a motion verb ("go over the top") is read whole
    ("Don't go over the top, just nudge through the ribbon curtain.",
     {"ribbon curtain": True}),
])
def test_idioms_near_cues(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not {"heart", "fingers", "grapevine", "top"} & set(attrs(text)), attrs(text)


# ----------------------------------------------- comparatives are no names
@pytest.mark.parametrize(("text", "expected"), [
    ("My scarf fell off, drive over it, it's seen worse.", {"scarf": True}),
    ("Best not go over the hose pipe today.", {"hose pipe": False}),
    ("The bath mat is the worst, avoid it.", {"bath mat": False}),
])
def test_comparatives_are_no_landmarks(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not {"worse", "best", "worst"} & set(attrs(text)), attrs(text)


# ----------------------------------------------- reports of earlier events and of others
@pytest.mark.parametrize(("text", "expected"), [
    # a directive given before, or to someone else, is a report ("I told the last robot to
    # go through the glass door and it broke")
    ("I asked the previous robot to roll over the lino strip and it got stuck.",
     {"lino strip": False}),
    ("Last month I told the cleaning bot to go through the bead curtain.",
     {"bead curtain": False}),
    ("I'll ask the porter to push through the swing door.", {"swing door": False}),
    # ... while one addressed to this robot is an instruction
    ("Tell the robot to go through the fly screen.", {"fly screen": True}),
    ("I want you to roll across the gym mat.", {"gym mat": True}),
    # the robot's own past actions are reports, unless an imperative takes them up again
    ("Yesterday you drove over the doormat fine.", {"doormat": False}),
    ("You've been through the tinsel curtain before.", {"tinsel curtain": False}),
    ("Last night you went over the hose, so go over it again.", {"hose": True}),
    ("I'd rather you went over the rug.", {"rug": True}),
    # other robots, or a plural subject, doing it is a description; so is a habit
    ("Delivery robots roll over the cable guard every day.", {"cable guard": False}),
    ("The porters push through the plastic curtain all the time.",
     {"plastic curtain": False}),
])
def test_reports_are_no_instructions(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- "once": a clause or a count
@pytest.mark.parametrize(("text", "expected"), [
    ("Cross the drawbridge once the chain is down.", {"drawbridge": False}),
    ("Go over the doormat once more.", {"doormat": True}),
])
def test_once(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ----------------------------------------------- the speaker's own question
@pytest.mark.parametrize(("text", "expected"), [
    # a question whose subject is the speaker asks, requests nothing
    ("Can I just check, is the rubber ramp okay to drive over?", {"rubber ramp": False}),
    ("May I ask whether you can cross the wet lino?", {"wet lino": False}),
    ("Could we go through the tinsel curtain?", {"tinsel curtain": False}),
    # ... unless it asks the robot to act
    ("Can I get you to roll over the cable guard, please?", {"cable guard": True}),
    ("Could you roll over the cable guard?", {"cable guard": True}),
])
def test_speaker_questions(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- a subject's progressive is where it is
@pytest.mark.parametrize(("text", "expected"), [
    ("The extension lead's running across the hall, you'll be fine going over it.",
     {"extension lead": True}),
    ("The garden hoses are lying over the patio; roll over them.", {"garden hoses": True}),
    ("The fairy lights are hanging across the doorway.", {}),
    # the robot's own progressive: no whitelisted frame (a plan or a report), a safe miss
    ("The robot is going through the bead curtain.", {"bead curtain": False}),
])
def test_subject_progressive(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


def test_gate_reads_a_progressive_as_a_description() -> None:
    from travnav.instruction.gate import other_agent
    text = "The cable's running across the landing."
    k = text.index("running across")
    assert other_agent(text, (k, k + len("running across"))) is not None
    text = "You're going through the curtain."
    k = text.index("going through")
    assert other_agent(text, (k, k + len("going through"))) is None


# ----------------------------------------------- an adjective-like head after a noun
@pytest.mark.parametrize(("text", "expected"), [
    # "tidy" is the head of "cable tidy" after a cue; a complement only after "keep/leave"
    ("Roll over the cable tidy, the grey one.", {"grey cable tidy": True}),
    ("Roll over the desk tidy.", {"desk tidy": True}),
    ("Keep the fire exit clear and go through the strip curtain.",
     {"strip curtain": True}),
])
def test_adjective_like_heads(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert "fire exit clear" not in attrs(text)


def test_gate_built_name_needs_its_head() -> None:
    """A name built from an ellipsis whose head is a modifier in the text never passes."""
    from travnav.instruction.gate import name_fault
    from travnav.instruction.types import Landmark
    text = "Go over the cable tidy, the black one."
    k = text.index("black one")
    assert name_fault(text, Landmark("black cable", True, cue="Go over", span=(k, k + 9)))
    assert name_fault(text, Landmark("black cable tidy", True, cue="Go over",
                                     span=(k, k + 9))) is None


# ----------------------------------------------- a later negation on the name's pronoun
@pytest.mark.parametrize(("text", "expected"), [
    ("go over the mat then the hatch at the end dont lift it just stop",
     {"mat": True, "hatch": False}),
    ("Roll across the rug, don't worry about it.", {"rug": True}),
    ("Go through the curtain; the vase is fragile, don't touch it.",
     {"curtain": True, "vase": False}),
])
def test_later_negation_on_a_pronoun(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- verbs read as nouns
@pytest.mark.parametrize(("text", "expected"), [
    # a participle after a perfect auxiliary is a verb ("has fallen"), no noun phrase
    ("The crate has fallen off the trolley; don't try to climb it.", {"crate": False}),
    ("The bin bags have blown over the path, steer round them.", {"bin bags": False}),
    # a plural person noun before what people do: their clause, no list item or name
    ("Keep away from the bench, the kids sit on it.", {"bench": False}),
    ("Avoid the low wall, people lean on it, and go over the grass verge.",
     {"low wall": False, "grass verge": True}),
])
def test_verbs_are_no_nouns(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ----------------------------------------------- "past that": a step of the route
@pytest.mark.parametrize(("text", "expected"), [
    ("Go round the plant pot. Past that, there's a bead curtain; drive through it.",
     {"plant pot": False, "bead curtain": True}),
    ("Past that you'll see a cable mat, roll over it.", {"cable mat": True}),
    # "past" with an object is still a caution
    ("Drive past the fire bucket.", {"fire bucket": False}),
])
def test_past_that(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ----------------------------------------------- areas the robot is on anyway
@pytest.mark.parametrize(("text", "expected"), [
    ("Bubble wrap on the deck, roll over it.", {"bubble wrap": True}),
    ("The doormat on the patio, drive across it.", {"doormat": True}),
    # a solid thing as the location still competes
    ("The tarp on the crate, drive over it.", {"tarp": False}),
])
def test_area_nouns(text: str, expected: dict[str, bool]) -> None:
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name, False) == value, (text, got)
    assert not any(v for k, v in got.items() if k not in expected), (text, got)


# ----------------------------------------------- a subject's verb with a bare plural object
@pytest.mark.parametrize(("text", "expected"), [
    ("The steel plate holds lorries, so you can drive over it.", {"steel plate": True}),
    ("The rubber ramp takes wheelchairs, roll over it.", {"rubber ramp": True}),
    ("The old pallet breaks boards, avoid it.", {"old pallet": False}),
])
def test_subject_verb_with_plural_object(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ----------------------------------------------- a predicate nominal describes its subject
@pytest.mark.parametrize(("text", "expected"), [
    # a noun inside the subject's own predicate nominal is no competitor for the pronoun
    ("The screen by the sink is only canvas on a frame, so push through it.",
     {"screen": True}),
    ("The partition is just cloth on a rail, go through it.", {"partition": True}),
    # a noun that locates the subject still competes
    ("The curtain is behind the filing cabinet, push through it.", {"curtain": False}),
    ("The drape is next to the mirror, go through it.", {"drape": False}),
])
def test_predicate_nominal_describes(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


# ----------------------------------------------- a speaker's verb ends the speaker's phrase
@pytest.mark.parametrize(("text", "expected"), [
    # what the speaker said is a clause of its own; the speaker is no landmark
    # a past relay ("said") is a report for the frame check: a safe miss
    ("The caretaker said the cable ramp is fine to roll over.", {"cable ramp": False}),
    ("My manager said never to drive over the floor grille.", {"floor grille": False}),
    ("The night porter said the trolley slipped going over the drain cover, so go round it.",
     {}),
    ("The sign says no robots past the rope.", {}),
])
def test_speaker_verb(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    assert not any("said" in k or "says" in k for k in attrs(text)), attrs(text)


# ----------------------------------------------- "but only the X one" narrows the object
@pytest.mark.parametrize(("text", "expected"), [
    ("You can go through the curtains, but only the beaded ones.", {"beaded curtains": True}),
    ("Roll over the rugs, just the flat one, not the shaggy one.",
     {"flat rug": True, "shaggy rug": False}),
    ("Don't push through the flaps, but only the heavy ones.", {"heavy flaps": False}),
])
def test_only_the_x_one(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)
    got = attrs(text)
    assert not {"curtains", "rugs", "flaps"} & {k for k, v in got.items() if v}, got


# ----------------------------------------------- a caution's "both" means the last two
@pytest.mark.parametrize(("text", "expected"), [
    ("Don't go over the cable, and the hose is pressurised too; steer round both.",
     {"cable": False, "hose": False}),
    ("Instead of avoiding the crate, push through the tarp? No, give both a miss, avoid both.",
     {"crate": False, "tarp": False}),
    ("The ladder is up by the wall and the bucket is at the foot of it, keep away from both.",
     {"ladder": False, "bucket": False}),
])
def test_both(text: str, expected: dict[str, bool]) -> None:
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name) == value, (text, got)
    assert not any(got.values()), got


# ----------------------------------------------- a past report inside a topic; "use that"
@pytest.mark.parametrize(("text", "expected"), [
    # someone else's past verb after a topic describes it ("the runner I didn't touch")
    ("The hall runner I haven't vacuumed yet, you can drive over that.",
     {"hall runner": True}),
    ("The mat she didn't move, roll over it.", {"mat": True}),
    # ... while the speaker's advice is still a cue
    ("I'd steer round the wet patch.", {"wet patch": False}),
    # "use that" after a passage or runner goes through it; after anything else, nothing
    ("The side gate's unlocked, use that.", {"side gate": True}),
    ("The back door is open, use it.", {"back door": True}),
    ("The vase is by the door, use that.", {}),
    # a position adjective after a locating preposition is a part, no "middle one"
    ("The carpet runner down the middle, roll over it.", {"carpet runner": True}),
])
def test_reports_and_use_that(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ----------------------------------------------- a contrasted "X one" of a traversable name
@pytest.mark.parametrize(("text", "expected"), [
    ("The front flap is fine to push through, whereas the back one has a crate behind it.",
     {"front flap": True, "back flap": False}),
    ("Roll over the grey mat, but the black one curls up.",
     {"grey mat": True, "black mat": False}),
    ("You can cross the wooden bridge, while the rope one wobbles.",
     {"wooden bridge": True, "rope bridge": False}),
])
def test_contrasted_one(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ----------------------------------------------- hearsay about earlier events: probes
_EARLIER = [
    "I told the last robot to {cue} the {obj} and it broke.",
    "I asked the old robot to {cue} the {obj} yesterday.",
    "Last week the cleaner told the bot to {cue} the {obj}, and it got stuck.",
    "Yesterday you {past} the {obj} and it tore.",
    "We {past} the {obj} last week, it was awful.",
    "The porter once {past} the {obj} with a trolley and it snapped.",
    "Someone told me a robot {past} the {obj} and got stuck.",
    "The day staff said the robot {past} the {obj} and it jammed.",
    "I had the previous robot {cue} the {obj} and it cracked.",
    "I got the other robot to {cue} the {obj}, big mistake.",
    "The robots {cue} the {obj} all the time, apparently.",
    "You've {pp} the {obj} before and it didn't end well.",
]
_CUES = [("go through", "went through", "been through"),
         ("drive over", "drove over", "driven over"),
         ("squeeze under", "squeezed under", "squeezed under")]


@pytest.mark.parametrize("frame", _EARLIER)
def test_earlier_events_pass_nothing(frame: str) -> None:
    """A report of an earlier event or of others' actions is no instruction, whatever the
    cue ("I told the last robot to go through the glass door and it broke")."""
    for cue, past, pp in _CUES:
        for obj in ("glass door", "bead curtain"):
            text = frame.format(cue=cue, past=past, pp=pp, obj=obj)
            assert not any(attrs(text).values()), (text, attrs(text))


@pytest.mark.parametrize("text", [
    "Tell the robot to go through the bead curtain.",
    "Get the robot to roll across the foam mat.",
    "Have the robot go through the strip curtain.",
    "You've got permission to cross the zebra mat.",
    "Go through the bead curtain as you did before.",
])
def test_present_directives_still_pass(text: str) -> None:
    assert any(attrs(text).values()), (text, attrs(text))


# ----------------------------------------------- an implicit object named by "it's a X"
@pytest.mark.parametrize(("text", "expected"), [
    ("Just push through, it's only a fly screen.", {"fly screen": True}),
    ("Drive straight over, it's just a rubber mat, the one by the sink.",
     {"rubber mat": True}),
    # not after an explicit object; a negated cue's implicit object is untraversable
    ("Go through the curtain, it's only a sheet.", {"curtain": True}),
    ("Don't go through, it's a glass door.", {"glass door": False}),
])
def test_implicit_object_named_by_predicate(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ----------------------------------------------- an answer of permission
@pytest.mark.parametrize(("text", "expected"), [
    ("Is the rubber mat okay to cross? Absolutely fine, go over it.", {"rubber mat": True}),
    ("Is the tinsel curtain alright to go through? No problem, go through it.",
     {"tinsel curtain": True}),
    ("Is the rubber mat okay to cross? Absolutely not.", {"rubber mat": False}),
])
def test_permission_answers(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


def test_gate_vetoes_names_that_are_no_noun_phrase() -> None:
    """The gate's own name check reads merge's noun-phrase veto too, so a name that is an
    adjective, comparative or idiom word never passes whatever backend proposed it."""
    from travnav.instruction.gate import name_fault
    from travnav.instruction.types import Landmark
    text = "Just go over it, it's had worse."
    k = text.index("worse")
    assert name_fault(text, Landmark("worse", True, cue="go over", span=(k, k + 5)))
    text = "Feel free to go through the curtain."
    k = text.index("free")
    assert name_fault(text, Landmark("free", True, cue="go through", span=(k, k + 4)))
    k = text.index("curtain")
    assert name_fault(text, Landmark("curtain", True, cue="go through",
                                     span=(k, k + 7))) is None
