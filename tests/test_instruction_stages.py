"""Issue 13: the rules backend's stages (segmentation, chunking, negation, attachment,
merging) and the veto shared with the LLM backends, one failure class at a time. The
sentences here are new wordings, not copies of the labelled files."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from parsekit import attrs
from travnav.cli import app
from travnav.instruction import Landmark, parse_instruction
from travnav.instruction import negation as neg
from travnav.instruction.chunker import chunk_at, starts_modifier_clause
from travnav.instruction.merge import clean_name, finalize, is_landmark_name
from travnav.instruction.openai_backend import OpenAIParser
from travnav.instruction.roles import LANDMARK_MODES, Mode, Role
from travnav.instruction.rules import RulesParser
from travnav.instruction.segment import clean, tokenize
from travnav.names import covers


def norms(text: str) -> list[str]:
    return [t.norm for t in clean(tokenize(text))]


# ------------------------------------------------------------------ stage 1: segmentation
def test_clean_drops_fillers_restarts_and_cut_off_words() -> None:
    assert norms("Er, could you, like, go thr- through the, uh, the hedge?") == [
        "could", "you", ",", "go", "through", "the", "hedge", "?"]
    assert norms("We, um, we need to cross the mat") == ["we", "need", "to", "cross", "the",
                                                         "mat"]
    # "it, it's" is two clauses, not a restart
    assert norms("walk through it, it's soft") == ["walk", "through", "it", ",", "it", "'s",
                                                   "soft"]


@settings(max_examples=200, deadline=None)
@given(st.text(alphabet=st.sampled_from(list("abcu mhe,.-'")), max_size=60))
def test_clean_keeps_order_and_spans(text: str) -> None:
    raw = tokenize(text)
    out = clean(raw)
    starts = [t.start for t in out]
    assert starts == sorted(starts) and len(out) <= len(raw)
    for t in out:
        assert text[t.start:t.end] == t.text


# ------------------------------------------------------------------ stage 2: chunking
@pytest.mark.parametrize(("text", "name"), [
    ("the streamers dangling over the door", "streamers"),
    ("the sheet pinned to the frame", "sheet"),
    ("the screen made of paper", "screen"),
    ("the gate stays shut", "gate"),
    ("a pile of cushions", "cushions"),
    ("the oxygen tubing", "oxygen tubing"),
    ("the hanging rope", "hanging rope"),
])
def test_noun_phrase_boundaries(text: str, name: str) -> None:
    np = chunk_at(tokenize(text), 0, text=text)
    assert np is not None and np.name == name


def test_elliptical_adjective_and_modifier_clause_flags() -> None:
    np = chunk_at(tokenize("the grey, please"), 0, text="the grey, please")
    assert np is not None and np.elliptical and np.head == "grey"
    toks = tokenize("the cart that blocks the door")
    np = chunk_at(toks, 0, text="the cart that blocks the door")
    assert np is not None and np.name == "cart" and np.clause_after
    assert starts_modifier_clause(tokenize("x hanging from y"), 1)
    assert not starts_modifier_clause(tokenize("x hanging"), 1)  # "wall hanging" is a noun


# ------------------------------------------------------------------ stage 3: negation
def test_negation_module_decides_scope() -> None:
    toks = clean(tokenize("you must not ever walk over it"))

    def norm(i: int) -> str:
        return toks[i].norm if 0 <= i < len(toks) else ""

    def punct(i: int) -> bool:
        return 0 <= i < len(toks) and toks[i].is_punct

    walk = [t.norm for t in toks].index("walk")
    assert neg.cue_negated(norm, walk, clause_negated=False, next_is_punct=punct)
    toks = clean(tokenize("don't hesitate to walk over it"))
    walk = [t.norm for t in toks].index("walk")
    assert not neg.cue_negated(norm, walk, clause_negated=False, next_is_punct=punct)
    assert neg.cue_negated(norm, walk, clause_negated=True, next_is_punct=punct)


def test_enums() -> None:
    assert {Mode.TRAVERSE, Mode.AVOID} == LANDMARK_MODES
    assert Role.of(Mode.AVOID) is Role.AVOID


# ------------------------------------------------------------------ stage 4: the classes
@pytest.mark.parametrize(("text", "expected"), [
    # class 1: an idiom around a cue is no landmark
    ("Feel free to push through the foam curtain.", {"foam curtain": True}),
    ("No worries, just roll across the carpet.", {"carpet": True}),
    ("No problem at all, cross the rubber strip.", {"rubber strip": True}),
    # class 2: a participle or relative clause ends the noun phrase; its nouns inherit nothing
    ("The streamers dangling over the bin are harmless, drive through them.",
     {"streamers": True}),
    ("Drive over the mat lying by the sink.", {"mat": True}),
    ("The shutter stays down, so don't go through it.", {"shutter": False}),
    ("Go through the drape that hides the shelves.", {"drape": True}),
    # class 3: an implicit object resolves to the topic, not the nearest noun
    ("The flap made of felt can be pushed open, just go through.", {"flap": True}),
    ("The flap beside the cot can be pushed open, just go through.", {}),  # which one?
    ("The beaded strands by the sofa you can push through.", {"beaded strands": True}),
    ("The trolley, keep away from.", {"trolley": False}),
    # a reduced relative clause after a predicate: the noun before "you can" is the object
    ("Mind the cot; it is next to the drape you can push through.",
     {"cot": False, "drape": True}),
    ("There is a mesh screen ahead, just go through.", {"mesh screen": True}),
    # ... but not when the sentence names another noun the cue could mean
    ("There's a stool by the drape, go through.", {}),
    # class 4: an explicit statement of traversability after a weak caution
    ("Pass the paper screen slowly: it is passable.", {"paper screen": True}),
    # class 5: names at least as specific as the instruction's, adjectives never alone
    ("Go through the drape, the white one, not the black one.",
     {"white drape": True, "black drape": False}),
    # the corrected bare name is refined, not forbidden: only the specific one remains
    ("Push through the blind, no wait, the grey.", {"grey blind": True}),
    ("Cross the upper ramp, not the lower.", {"upper ramp": True, "lower ramp": False}),
    # lifted cautions and contrasts
    ("No need to avoid the cushion, roll over it.", {"cushion": True}),
    ("Don't go around the ribbon curtain, go through it.", {"ribbon curtain": True}),
    ("Do not cross the orange tape. The green one is fine.",
     {"orange tape": False, "green tape": True}),
    ("Drive over the doormat, never the rug.", {"doormat": True, "rug": False}),
    # a predicate noun is no object; a label after "marked" ends the phrase; "the X one"
    # keeps the antecedent's noun modifiers; a parenthetical keeps subject and predicate
    ("Roll under the garland, it's just tinsel.", {"garland": True}),
    ("Go through the flap marked staff only.", {"flap": True}),
    ("Go through the bath curtain, the green one, not the white one.",
     {"green bath curtain": True, "white bath curtain": False}),
    ("The steel shutter, however, is not passable.", {"steel shutter": False}),
    ("The cardboard screens are meant to be pushed through.", {"cardboard screens": True}),
    ("You are allowed through the gauze.", {"gauze": True}),
    ("The door to the lab is fine to go through.", {"door": True}),
    ("Avoid the stool, and the mat by the sink is fine to roll over.",
     {"stool": False, "mat": True}),
    ("There's a cone, a bin and a bag by the desk; go around all three.",
     {"cone": False, "bin": False, "bag": False}),
    ("Don't drive anywhere near the heater.", {"heater": False}),
    ("Dad's scooter is by the sofa, don't hit it.", {"scooter": False}),
    ("You may cross the zebra crossing.", {"zebra crossing": True}),
    # informal spelling, vocatives, participles of motion verbs, "hang on"; a refined name
    ("u can drive over the mats theyre flat", {"mats": True}),
    ("Go round the cot, love.", {"cot": False}),
    ("The hoses running along the floor are covered, roll over them.", {"hoses": True}),
    ("Go through the grey drape, hang on, no, the beige one.",
     {"grey drape": False, "beige drape": True}),
    ("The shutters are fine to push through, they're those paper ones.",
     {"paper shutters": True}),
    ("Go under the fairy lights.", {"fairy lights": True}),
    # what must stay untraversable
    ("Hey, through the glass door is a no-go.", {"glass door": False}),
    ("Don't bump into the cart standing by the door.", {"cart": False}),
    ("Give the heater a wide berth.", {"heater": False}),
    ("The robot must not go through the glass.", {"glass": False}),
])
def test_failure_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


def test_explanation_names_the_deciding_clause() -> None:
    a = RulesParser().analyse("Avoid the bin. The ribbons near the lamp are soft, go "
                              "through them.")
    got = {lm.name: clause for lm, clause in a.explain()}
    assert got == {"bin": "Avoid the bin", "ribbons": "go through them [them = ribbons]"}
    assert "lamp" in a.locations


# ------------------------------------------------------------------ stage 5: merge and veto
def test_is_landmark_name() -> None:
    for bad in ("free", "red", "um", "worries", "hanging", "carefully", "it", "robot"):
        assert not is_landmark_name(bad), bad
    for good in ("red curtain", "trash can", "oxygen tubing", "flower bed", "bunting"):
        assert is_landmark_name(good), good


def test_clean_name() -> None:
    assert clean_name("ribbons hanging") == "ribbons"
    assert clean_name("metal door stays closed") == "metal door"
    assert clean_name("divider made of cardboard") == "divider"
    assert clean_name("red striped curtain") == "red striped curtain"


def test_finalize_specificity() -> None:
    lm = Landmark
    out = finalize([lm("curtain", True), lm("red curtain", True), lm("blue curtain", False)])
    assert [(x.name, x.traversable) for x in out] == [("red curtain", True),
                                                      ("blue curtain", False)]
    out = finalize([lm("curtains", True), lm("red curtain", False)])
    assert [(x.name, x.traversable) for x in out] == [("curtains", False),
                                                      ("red curtain", False)]
    out = finalize([lm("curtains", False), lm("grey curtains", True)])  # explicit avoid stays
    assert [(x.name, x.traversable) for x in out] == [("curtains", False),
                                                      ("grey curtains", True)]
    out = finalize([lm("Curtain", True), lm("curtains", False), lm("free", True)])
    assert [(x.name, x.traversable) for x in out] == [("Curtain", False)]


_NAMES = st.sampled_from(["curtain", "red curtain", "blue curtain", "big red curtain", "mat",
                          "green mat", "free", "red", "hanging", "grass"])


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(_NAMES, st.booleans()), max_size=6))
def test_finalize_never_leaves_a_prompt_that_covers_an_untraversable_one(
        items: list[tuple[str, bool]]) -> None:
    """The independent reference: no traversable output name covers another output name
    that is untraversable, and every output name was proposed and is a noun phrase."""
    out = finalize([Landmark(n, t) for n, t in items])
    for a in out:
        assert a.name in {n for n, _ in items} and is_landmark_name(a.name)
        if a.traversable:
            assert all(not covers(a.name, b.name) or b.traversable for b in out if b is not a)
            # traversable only if some statement of that name said so
            assert any(t for n, t in items if n.lower() == a.name.lower())


def test_llm_veto_classes_1_2_5() -> None:
    """An LLM cannot bring back an idiom word, a participle-swallowed name, a noun inside a
    modifier phrase, or a less specific name."""
    p = OpenAIParser(base_url="http://127.0.0.1:9/v1")
    text = ("Feel free to go through the curtain, the red one, not the blue one. The ribbons "
            "hanging near the exit sign are harmless, drive through them.")
    reply = {"landmarks": [
        {"name": "free", "traversable": 1, "cue": None},
        {"name": "curtain", "traversable": 1, "cue": "go through"},
        {"name": "red curtain", "traversable": 1, "cue": None},
        {"name": "blue curtain", "traversable": 0, "cue": None},
        {"name": "ribbons hanging", "traversable": 1, "cue": None},
        {"name": "exit sign", "traversable": 1, "cue": None},
    ], "goal": None}
    got = p._to_result(text, reply).attributes
    # "curtain" is forced untraversable (the rules see a contrast on its head noun)
    assert got == {"curtain": False, "red curtain": True, "blue curtain": False,
                   "ribbons": True, "exit sign": False}


def test_cli_explain() -> None:
    runner = CliRunner()
    r = runner.invoke(app, ["parse", "--explain", "Pass the bin carefully, then go through "
                            "the tarp, the grey one, not the white."])
    assert r.exit_code == 0, r.output
    lines = r.output.splitlines()
    k = lines.index("grey tarp: traversable")
    assert lines[k + 1:k + 3] == ["  cue:    'go through'",
                                  "  clause: 'go through the tarp, the grey one, not the white'"]
    assert "white tarp: not traversable" in lines
    r = runner.invoke(app, ["parse", "--json", "--explain", "Cross the mat."])
    out = json.loads(r.output)
    assert out["landmarks"][0]["clause"] == "Cross the mat"


_HEAD = st.sampled_from(["curtain", "ribbons", "net", "drape", "beads", "tarp", "screen"])
_OTHER = st.sampled_from(["ceiling lamp", "exit sign", "window", "bed", "sink", "wall clock"])
_MODIFIER = st.sampled_from(["hanging from the", "near the", "next to the", "by the",
                             "made of the same stuff as the", "that hides the",
                             "taped to the", "beside the"])
_PREDICATE = st.sampled_from(["is harmless, drive through it", "is soft, go through it",
                              "can be pushed aside, so just go through",
                              "you can roll through"])


@settings(max_examples=200, deadline=None)
@given(_HEAD, _MODIFIER, _OTHER, _PREDICATE)
def test_a_noun_inside_a_modifier_phrase_never_inherits_the_cue(
        head: str, modifier: str, other: str, predicate: str) -> None:
    """Class 2 and 3 as a property: in "The X <modifier> the Y <predicate>", Y is a location
    and never traversable, whatever the wording."""
    text = f"The {head} {modifier} {other} {predicate}."
    r = parse_instruction(text)
    assert not any(lm.traversable and covers(other, lm.name) for lm in r.landmarks), (text, r)
    for lm in r.landmarks:
        if lm.traversable:
            assert covers(head, lm.name), (text, r)


_N = st.sampled_from(["curtain", "drape", "tarp", "net", "screen", "flap"])
_A = st.sampled_from(["red", "green", "striped", "left", "grey", "plastic"])
_B = st.sampled_from(["blue", "yellow", "plain", "right", "white", "glass"])
_CUE = st.sampled_from(["go through", "push through", "drive through", "roll under"])
_CONTRAST = st.sampled_from([
    "{C} the {n}, the {a} one, not the {b} one.", "{C} the {b} {n}, no wait, the {a}.",
    "{C} the {n}, I mean the {a} one, not the {b}.", "Don't {c} the {b} {n}. The {a} one is fine.",
    "{C} the {a} {n} but never the {b} {n}.", "{C} the {a} {n}, not the {b}."])


@settings(max_examples=300, deadline=None)
@given(_CONTRAST, _CUE, _N, _A, _B)
def test_contrasts_keep_the_modifier_of_the_traversable_one(
        form: str, cue: str, n: str, a: str, b: str) -> None:
    """Class 5 as a property: whatever the contrast or correction, a traversable name is the
    allowed one with its modifier, never the bare noun, the excluded one or an adjective."""
    text = form.format(C=cue.capitalize(), c=cue, n=n, a=a, b=b)
    r = parse_instruction(text)
    for lm in r.landmarks:
        if lm.traversable:
            assert covers(f"{a} {n}", lm.name), (text, r)


_WHERE = st.sampled_from(["by the", "near the", "next to the", "beside the", "in front of the",
                          "behind the", "under the", "over the"])
_THING = st.sampled_from(["bed", "chair", "lamp", "sink", "bin"])
_IMPLICIT = st.sampled_from([
    "The {n} {w} {o} can be pushed aside, so just go through.",
    "The {n} {w} {o}, you can just go through.", "The {n} {w} {o} is light, push through it.",
    "There's a {o} {w} {n}, go through it.", "There's a {n} {w} {o}, just go through."])


@settings(max_examples=300, deadline=None)
@given(_IMPLICIT, _N, _WHERE, _THING)
def test_implicit_objects_never_reach_a_location_noun(form: str, n: str, w: str,
                                                      o: str) -> None:
    """Class 3 as a property: an implicit object or pronoun reaches the topic or nothing,
    never the noun of a location phrase (nor, when ambiguous, either one)."""
    text = form.format(n=n, w=w, o=o)
    r = parse_instruction(text)
    for lm in r.landmarks:
        if lm.traversable:
            assert covers(n, lm.name) and not text.startswith("There's a " + o), (text, r)


_OBSTACLE = st.sampled_from(["chair", "bed", "trolley", "wheelchair", "table"])
_AVOID = st.sampled_from(["avoid", "stay away from", "don't touch", "keep clear of", "go around",
                          "mind", "watch out for", "be careful with"])
_MIXED = st.sampled_from([
    "{C} the {n} and {a} the {o}.", "{A} the {o}, then {c} the {n}.",
    "{A} the {o} next to the {n}.", "{A} the {o}; it is next to the {n} you can {c}.",
    "The {o} by the {n} must not be touched, {c} the {n} though.",
    "Um, so, like, {c} the, uh, the {n}, and {a} the {o}, yeah?",
    "Don't {c} the {o}, {c} the {n}.", "{C} the {n} that is beside the {o}."])


@settings(max_examples=300, deadline=None)
@given(_MIXED, _CUE, _N, _AVOID, _OBSTACLE)
def test_an_obstacle_next_to_a_traversable_one_never_passes(
        form: str, cue: str, n: str, avoid: str, o: str) -> None:
    """Mixed wordings: the obstacle is never traversable, only the allowed name is (this
    property found the reduced relative "it is next to the curtain you can go through")."""
    text = form.format(C=cue.capitalize(), c=cue, A=avoid.capitalize(), a=avoid, n=n, o=o)
    r = parse_instruction(text)
    for lm in r.landmarks:
        if lm.traversable:
            assert covers(n, lm.name) and "{A} the {o} next to" not in form, (text, r)


_NEGATED = st.sampled_from([
    "I don't want you to", "You shouldn't", "It's not okay to", "Make sure you don't",
    "Try not to", "Be sure not to", "Do not under any circumstances", "Absolutely do not",
    "You'd better not", "Under no condition", "It isn't safe to", "Nobody wants you to",
    "I forbid you to", "Don't even try to", "You're not allowed to", "Please never",
    "Whatever you do, don't", "It would be dangerous to", "Refrain from trying to",
    "I'd prefer you didn't", "Don't you dare", "You mustn't", "It's a bad idea to",
    "I'd rather you didn't", "Stop, don't", "No, do not"])
_TAIL = st.sampled_from(["", " please", ", it's fragile", " today", ", ok?", " at all"])


@settings(max_examples=300, deadline=None)
@given(_NEGATED, _CUE, _N, _TAIL)
def test_spoken_negations_never_leave_anything_traversable(neg_: str, cue: str, n: str,
                                                           tail: str) -> None:
    text = f"{neg_} {cue} the {n}{tail}."
    r = parse_instruction(text)
    assert not any(lm.traversable for lm in r.landmarks), (text, r)
