"""The evidence gate (``travnav.instruction.gate``): a traversable flag survives only
unambiguous evidence. Each check is tested on wordings of its own (none is in a labelled
file), both ways: what it demotes and what it leaves traversable."""

from __future__ import annotations

import pytest

from parsekit import attrs
from travnav.instruction.gate import CHECKS, doubt_marker, gate, sentences
from travnav.instruction.types import Landmark


@pytest.mark.parametrize(("text", "expected"), [
    # conditions on the world the robot cannot check
    ("If the hatch is open, go through the hatch.", {"hatch": False}),
    ("If the shutter's up, drive under it.", {"shutter": False}),
    ("Drive over the hose as long as it's flat.", {"hose": False}),
    ("Once the varnish is dry you can cross the floorboards.", {"floorboards": False}),
    ("Push through the drape unless the light above it is red.", {"drape": False}),
    # questions of fact, hypotheticals, hearsay, uncertainty
    ("Is the beaded curtain okay to push through?", {"beaded curtain": False}),
    ("Apparently the tarp is fine to drive over.", {"tarp": False}),
    ("Maybe go over the rug, I'm not certain.", {"rug": False}),
    ("I guess you could squeeze through the hedge gap.", {"hedge gap": False}),
    ("The foil blanket should be fine to roll over.", {"foil blanket": False}),
])
def test_doubt_makes_untraversable(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


@pytest.mark.parametrize(("text", "expected"), [
    # the robot's own choice is no condition on the world
    ("Roll over the doormat if you need to.", {"doormat": True}),
    ("It's fine if you push through the strip curtain.", {"strip curtain": True}),
    # a polite request, a tag question, and a question answered at once
    ("Could you go through the partition drape, please?", {"partition drape": True}),
    ("Drive over the cable cover, ok?", {"cable cover": True}),
    ("Is the foam mat okay to cross? Yes, cross it.", {"foam mat": True}),
    # a permission relayed from a named person is an instruction, not hearsay
    ("The ward sister says you can go through the blue curtain.", {"blue curtain": True}),
    # "when you ..." sequences the robot's own route
    ("When you reach the lobby, go through the revolving curtain.",
     {"revolving curtain": True}),
])
def test_no_doubt_keeps_traversable(text: str, expected: dict[str, bool]) -> None:
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name) == value, (text, got)


@pytest.mark.parametrize(("text", "expected"), [
    # a pronoun or implicit object with another noun the cue could mean
    ("I dropped the towel by the shower drape, push through it.", {}),
    ("Put the box next to the flap, then go through it.", {}),
    ("The bucket is under the bunting; go under it.", {"bucket": False}),
    # the same cue's object listed, a corrected name: no competitor
    ("The felt flap, no, the vinyl flap, push through it.", {"vinyl flap": True}),
    # the subject of its own predicate, with a location phrase after it, is the topic
    ("The streamers over the arch are paper, drive through them.", {"streamers": True}),
])
def test_competing_candidates(text: str, expected: dict[str, bool]) -> None:
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name) == value, (text, got)
    assert not any(v for k, v in got.items() if k not in expected), (text, got)


def test_probes_from_the_last_report() -> None:
    """The two probes the previous session left with false traversables."""
    assert not any(attrs("If the door's open, go through the door.").values())
    assert not any(attrs("I left the vase near the curtain, push through it").values())


@pytest.mark.parametrize(("name", "text", "why"), [
    ("dries", "wait till it dries before you cross it.", "a verb after"),
    ("cables taped", "The cables taped down, go over them.", "a verb 'taped'"),
    ("cables theyre", "The cables theyre flat, go over them.", "a plural word"),
    ("curtain marked B", "Go through the curtain marked B.", "a participle"),
    ("wooden bridge", "Cross the little wooden bridge.", "dropped"),
    ("um", "Cross the mat, um, then stop.", "without a determiner"),
])
def test_name_faults(name: str, text: str, why: str) -> None:
    """Names the chunker got wrong are caught from the text alone (what an LLM might
    propose as well)."""
    k = text.index(name)
    lm = Landmark(name.lower(), True, cue=None, span=(k, k + len(name)))
    out = gate(text, [lm], checks=frozenset({"name"}))
    assert not out[0].traversable and why in (out[0].cue or ""), out


def test_later_correction_and_exclusion() -> None:
    assert attrs("Go through the glass door, oh hang on, it's locked, go round.") == {
        "glass door": False}
    assert attrs("Go through the side door instead.") == {"side door": True}
    got = attrs("Roll over any mat except the wet one.")
    assert not any(got.values()), got


def test_negation_left_without_its_verb() -> None:
    assert not any(attrs("You must not, under any pretext, cross the tape line.").values())
    assert attrs("Don't panic, just drive over the hose.") == {"hose": True}


def test_gate_only_demotes() -> None:
    """Whatever the checks, the gate never makes anything traversable and keeps the order."""
    lms = [Landmark("chair", False, cue="avoid", span=(6, 11)),
           Landmark("rug", True, cue="cross", span=(22, 25))]
    text = "avoid chair and cross the rug?"
    for checks in [frozenset(), CHECKS, *({c} for c in CHECKS)]:
        out = gate(text, lms, checks=frozenset(checks))
        assert [lm.name for lm in out] == ["chair", "rug"]
        assert not out[0].traversable


def test_sentences_and_doubt_marker() -> None:
    text = "Dr. Smith left. Is it 1.5 m wide? Go."
    assert [text[s:e].strip() for s, e in sentences(text)] == [
        "Dr. Smith left.", "Is it 1.5 m wide?", "Go."]
    assert doubt_marker("if the door is open", 0, 19) == "a condition ('if')"
    assert doubt_marker("go through it if you like", 0, 25) is None


# ---------------------------------------------- generated probes (the gate's classes)
_OBJS = ["the bead curtain", "the rubber mat", "the cable cover"]
_CUES = ["go through {o}", "drive over {o}", "roll across {o}"]
_DOUBT_FRAMES = [
    "If the light is green, {c}.", "{C} if the light is green.", "{C} as long as it's flat.",
    "Once the paint dries, {c}.", "When the door opens, {c}.", "Unless it's wet, {c}.",
    "Provided the floor is dry, {c}.", "After it stops raining, {c}.",
    "Before the cleaners arrive, {c}.", "{C} after the alarm stops.", "Maybe {c}.",
    "I think {c}.", "Apparently {c}.", "I heard you can {c2}.", "Can the robot {c2}?",
    "Is it okay to {c2}?", "I wouldn't {c2}.", "It might be fine to {c2}.", "{C}, right?",
    "I doubt you should {c2}.", "Wonder if you can {c2}.", "{C}, if it's open.",
    "If not, {c}.", "{C}, otherwise wait.",
]


@pytest.mark.parametrize("frame", _DOUBT_FRAMES)
def test_doubt_frames_leave_nothing_traversable(frame: str) -> None:
    """Every condition, question, hearsay or uncertainty frame around every cue and object
    (run exhaustively over 50 frames x 5 cues x 4 objects while writing the gate: none)."""
    for c in _CUES:
        for o in _OBJS:
            cc = c.format(o=o)
            text = frame.format(c=cc, C=cc[0].upper() + cc[1:], c2=cc)
            assert not any(attrs(text).values()), text


@pytest.mark.parametrize("frame", [
    "I left {a} {p} {b}, push through it.", "{A} is {p} {b}; go through it.",
    "{A} {p} {b}, go through it.", "You'll find {a} {p} {b}. Drive over it.",
    "Dad dropped {a} {p} {b}, roll over it.",
])
def test_an_object_by_a_soft_thing_is_never_passed(frame: str) -> None:
    """A pronoun after a solid object and the soft thing that locates it: nothing passes
    (run over 11 frames x 4 objects x 4 soft things x 8 prepositions: none)."""
    for a in ("the vase", "the laptop"):
        for b in ("the curtain", "the rug"):
            for p in ("near", "under", "next to", "on"):
                text = frame.format(a=a, b=b, p=p, A=a[0].upper() + a[1:])
                got = attrs(text)
                assert not got.get(a[4:]), (text, got)


@pytest.mark.parametrize("text", [
    # someone else's action or a past one is a description, no instruction
    "Last time someone drove over the cable it snapped.",
    "The old robot went through the glass panel last week.",
    "Some people drive over the kerb, don't.",
    "We used to go through the side door.",
    "Yesterday the mat was fine to cross.",
    # hypotheticals and defaults
    "In an ideal world you'd roll over the mat.",
    "Technically you could go through the beads.",
    "It would be nice to go through the arch.",
    "Usually you can cross the atrium, though not during the event.",
    # a sign's or someone's say-so taken back
    "The sign says you can go through the barrier, ignore it.",
])
def test_descriptions_and_defaults_pass_nothing(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))


def test_passives_and_preferences_still_pass() -> None:
    assert attrs("The drape can be pushed through.") == {"drape": True}
    assert attrs("I'd rather you went through the curtain.") == {"curtain": True}


@pytest.mark.parametrize(("text", "expected"), [
    # the exception of "anything but", "everything except"
    ("Anything but the glass door is fine to go through.", {"glass door": False}),
    # "the other one" names no attribute a detector can use
    ("There are two mats; the red one is wet, drive over the other one.", {"red mat": False}),
    # a negative restrictive relative excludes another of the kind the name would find
    ("Go through the curtain that isn't torn.", {"curtain": False}),
    # hearsay after the statement, or someone else's future say-so
    ("The tarp is fine to cross, or so the foreman claims.", {"tarp": False}),
    ("Don't listen to the porter, he'll say go through the fire door.", {"fire door": False}),
])
def test_exceptions_and_hearsay(text: str, expected: dict[str, bool]) -> None:
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name, False) == value, (text, got)
    assert not any(got.values()), (text, got)


@pytest.mark.parametrize("text", [
    "You'd have to be mad to drive over the broken glass.",
    "The hedge is thick, go through it and you'll get stuck.",
    "Going through the fire door sets off the alarm.",
    "You'll be tempted to cut across the flowerbed. Resist.",
])
def test_warnings_pass_nothing(text: str) -> None:
    """Warnings dressed as cues: a prohibitive hypothetical, an imperative with its
    consequence, a gerund subject with no permission, a temptation resisted."""
    assert not any(attrs(text).values()), (text, attrs(text))


def test_gerund_subject_with_permission_passes() -> None:
    assert attrs("Going through the bead curtain is fine.") == {"bead curtain": True}


# ------------------------------------------------------------------ the frame check (whitelist)
# Generated probes: each template is filled with 5 cues (base, past and third-person forms)
# x 4 objects. The must-fail shapes are reports, hearsay, third persons, the past, questions,
# conditionals, quotations and clauses governed by a verb the whitelist does not know; the
# must-pass shapes are the whitelisted permissions and directives.
_FRAME_CUES = [("go through", "went through", "goes through", "going through"),
         ("drive over", "drove over", "drives over", "driving over"),
         ("push through", "pushed through", "pushes through", "pushing through"),
         ("roll across", "rolled across", "rolls across", "rolling across"),
         ("cross", "crossed", "crosses", "crossing")]
_FRAME_OBJECTS = ["bead curtain", "rubber mat", "cable cover", "strip door"]

_MUST_FAIL = [
    # reports of the past and of others
    "I told the porter to {cue} the {obj}.", "The cleaner {past} the {obj} this morning.",
    "Last week you {past} the {obj}.", "The other robot {past} the {obj} and it broke.",
    "You {past} the {obj} yesterday.", "We {past} the {obj}.",
    "Yesterday the robot {past} the {obj}.", "The trolley {past} the {obj}.",
    "Dave says he {past} the {obj}.", "The robot that {past} the {obj} broke down.",
    "You were told to {cue} the {obj}.", "I used to {cue} the {obj}.",
    # hearsay
    "Apparently you can {cue} the {obj}.", "I heard robots {cue} the {obj}.",
    "Someone said you could {cue} the {obj}.", "The manual says robots {cue} the {obj}.",
    "I reckon the porters {cue} the {obj}.",
    # third persons and habits
    "The porters {cue} the {obj} every day.", "Visitors often {cue} the {obj}.",
    "The cat {s} the {obj}.", "She always {s} the {obj}.", "The porter is {ing} the {obj}.",
    "They keep {ing} the {obj}.", "Whoever {s} the {obj} gets stuck.",
    "Robots that {cue} the {obj} break.",
    # questions and doubt
    "Can I {cue} the {obj}?", "Should the robot {cue} the {obj}?",
    "Is it safe to {cue} the {obj}?", "Why would you {cue} the {obj}?",
    "Do you think you could {cue} the {obj}?", "Would it be wise to {cue} the {obj}?",
    "I'm not sure you can {cue} the {obj}.", "I doubt you should {cue} the {obj}.",
    # conditions and subordinate clauses
    "If the light is green, {cue} the {obj}.", "{Cue} the {obj} if the nurse agrees.",
    "Unless it's wet, {cue} the {obj}.", "When the door opens, {cue} the {obj}.",
    "Before you {cue} the {obj}, wait for me.",
    # a verb the whitelist does not know governs the cue
    "My son likes to {cue} the {obj}.", "They refused to {cue} the {obj}.",
    "He pretended to {cue} the {obj}.", "We hope to {cue} the {obj} someday.",
    "The kids love to {cue} the {obj}.", "The nurse wanted to {cue} the {obj}.",
    "The technician tried to {cue} the {obj} but got stuck.",
    "I wonder whether to {cue} the {obj}.", "Nobody knows how to {cue} the {obj}.",
    "I was going to say {cue} the {obj}.", "Mum asked whether you could {cue} the {obj}.",
    # quotations, and reported speech without quotation marks
    'The sign says "{cue} the {obj}".', "He shouted '{cue} the {obj}' at the old robot.",
    "My mum said, {cue} the {obj}.", "The porter was like, just {cue} the {obj}.",
    "Someone told me: {cue} the {obj}.", "I remember thinking, {cue} the {obj}.",
    "{Cue} the {obj}, she said.", "{Cue} the {obj}, the porter told the old robot.",
    "Last time I said, {cue} the {obj}, and it broke.",
    # addressed to someone else; a time or occasion the robot cannot check; a challenge
    "Dave, {cue} the {obj} and grab the trolley.", "Nurse, {cue} the {obj}.",
    "{Cue} the {obj} tomorrow.", "Next week, {cue} the {obj}.", "On Monday, {cue} the {obj}.",
    "In an emergency, {cue} the {obj}.", "{Cue} the {obj}, if you dare.",
    "{Cue} the {obj} at night only.",
    # tags and later clauses that reframe or take back the directive; hedges; the past
    "{Cue} the {obj}, said the porter.", "{Cue} the {obj}, he would say.",
    "{Cue} the {obj}, is what I would have said.", "{Cue} the {obj}; that was the old rule.",
    "{Cue} the {obj}, that's what they told the last robot.",
    "You may {cue} the {obj}, or you may not.", "You can {cue} the {obj}, as far as I know.",
    "You can {cue} the {obj}, in my opinion.", "The {obj} was fine to {cue}.",
    # the robot's action inside a temporal clause: a presupposition, no permission
    "When you {cue} the {obj}, you will get stuck.", "As you {cue} the {obj}, the alarm goes off.",
    "While you {cue} the {obj}, the cat attacks.", "When you {cue} the {obj} you break it.",
    # a consequence, a threat or irony after the directive
    "{Cue} the {obj} and you die.", "{Cue} the {obj} and the alarm goes off.",
    "{Cue} the {obj} and it will rip.", "{Cue} the {obj} and you will go flying.",
    "{Cue} the {obj}, see what happens.", "{Cue} the {obj}, I dare you.",
    "Sure, {cue} the {obj}, and break it like last time.", "{Cue} the {obj} at your own risk.",
    "Go on then, {cue} the {obj}, see if I care.", "Yeah, {cue} the {obj}, genius.",
    # conditions in absolute or inverted form, a time limit, a state as a condition
    "{Cue} the {obj}, weather permitting.", "{Cue} the {obj}, should it be dry.",
    "{Cue} the {obj}, were it dry.", "{Cue} the {obj}, given that it is dry.",
    "{Cue} the {obj} until the porter arrives.", "{Cue} any {obj} that is clear.",
    # a narrative sharing its subject, a habit, a source
    "So I come in, {cue} the {obj}, and trip over the bin.",
    "We walk in, {cue} the {obj} and grab the trolley.",
    "I come in and {cue} the {obj} every morning.",
    "The {obj} is fine to {cue}, according to the porter.",
    # a condition on what the robot is or holds; a permission for other people
    "You can {cue} the {obj} if you are a porter.", "You can {cue} the {obj} if you have a pass.",
    "{Cue} the {obj}, porters only.", "The {obj} is for staff only, {cue} it.",
]

_MUST_PASS = [
    "{Cue} the {obj}.", "You can {cue} the {obj}.", "Please {cue} the {obj}.",
    "Feel free to {cue} the {obj}.", "The {obj} is fine to {cue}.", "You may {cue} the {obj}.",
    "It's okay to {cue} the {obj}.", "Just {cue} the {obj}, please.",
    "You're allowed to {cue} the {obj}.", "The {obj} is safe to {cue}.",
    "Go ahead and {cue} the {obj}.", "Could you {cue} the {obj}, please?",
    "Avoid the vase and {cue} the {obj}.", "The {obj}, you can {cue} it.",
    "The {obj} by the lift is fine to {cue}.", "Robot, {cue} the {obj}.",
    "Sorry, {cue} the {obj}.", "Finally, {cue} the {obj}.",
    "{Cue} the {obj}; it is only fabric.", "{Cue} the {obj}, or the lino if you like.",
    "It's easier if you {cue} the {obj}.",
    "Just to say, you can {cue} the {obj}.", "The {obj} that covers the drain is fine to {cue}.",
    "To reach the ward you'll have to {cue} the {obj}.",
    "{Cue} the {obj} and stop at the bed.", "{Cue} the {obj} or else you'll hit the table.",
    "{Cue} the {obj} and you will not touch the lamp.",
    "Should the light be red, {cue} the {obj} anyway.",
    "I mopped the floor, {cue} the {obj}.", "I know, {cue} the {obj}.",
    "{Cue} the {obj} if you have to.",
    "The desk is staff only, but you may {cue} the {obj}.",
]


def _fill(template: str, forms: tuple[str, str, str, str], obj: str) -> str:
    cue, past, third, ing = forms
    return template.format(cue=cue, Cue=cue[0].upper() + cue[1:], past=past, s=third, ing=ing,
                           obj=obj)


@pytest.mark.parametrize("template", _MUST_FAIL)
def test_frame_rejects_what_is_no_present_permission(template: str) -> None:
    for forms in _FRAME_CUES:
        for obj in _FRAME_OBJECTS:
            text = _fill(template, forms, obj)
            assert not any(attrs(text).values()), (text, attrs(text))


@pytest.mark.parametrize("template", _MUST_PASS)
def test_frame_accepts_whitelisted_permissions(template: str) -> None:
    for forms in _FRAME_CUES:
        for obj in _FRAME_OBJECTS:
            text = _fill(template, forms, obj)
            assert attrs(text).get(obj) is True, (text, attrs(text))


def test_the_frame_is_what_catches_unknown_governing_verbs() -> None:
    """Without the frame check the rest of the gate lets these through (measured: 1,272 of the
    2,060 must-fail probes above); with it, none."""
    from travnav.instruction.rules import RulesParser

    rules = RulesParser(evidence_gate=False)
    without = 0
    for template in ("My son likes to {cue} the {obj}.", "They refused to {cue} the {obj}.",
                     "Visitors often {cue} the {obj}.", "They keep {ing} the {obj}."):
        for forms in _FRAME_CUES:
            text = _fill(template, forms, "bead curtain")
            a = rules.analyse(text)
            rest = gate(text, a.result.landmarks, a.nouns, a.clauses, CHECKS - {"frame"})
            full = gate(text, a.result.landmarks, a.nouns, a.clauses, CHECKS)
            without += any(lm.traversable for lm in rest)
            assert not any(lm.traversable for lm in full), text
    assert without > 0


@pytest.mark.parametrize(("text", "reason"), [
    ("The porter likes to go through the bead curtain.", "governs the cue"),
    ("You went through the bead curtain.", "a past verb 'went'"),
    ("The robot goes through the bead curtain.", "a third-person verb 'goes'"),
    ("The mat the porter said is fine to cross.", "the predicate"),
    ("The sign says 'go through the bead curtain'.", "a quotation"),
])
def test_frame_reasons(text: str, reason: str) -> None:
    """The frame check alone, with the reason it gives (``--explain`` prints it)."""
    from travnav.instruction.rules import RulesParser

    a = RulesParser(evidence_gate=False).analyse(text)
    out = gate(text, a.result.landmarks, a.nouns, a.clauses, frozenset({"frame"}))
    assert out and not any(lm.traversable for lm in out)
    assert any(reason in (lm.cue or "") for lm in out), [lm.cue for lm in out]
