"""The rules backend: labelled sets, each linguistic phenomenon, and safety properties."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from parsekit import attrs
from travnav.errors import ConfigError, InputError
from travnav.instruction import ParseResult, check_text, get_parser, parse_instruction
from travnav.instruction.chunker import chunk_at, tokenize
from travnav.instruction.matching import names_match, occurs_in, singular
from travnav.names import covers

DATA = Path(__file__).parent / "data"
# The shared dev set (../shared/data/instructions_dev.jsonl), copied into the repository so a
# fresh clone reproduces the README's figures.
DEV = DATA / "instructions_dev.jsonl"


def _rows(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


# heldout3 and heldout4 are kept untuned (their figures are the honest ones): only their
# safety is asserted. The reviewer's set (instructions_review.jsonl) was used to fix the false
# traversables it found; its safe misses remain, so it too is asserted for safety only.
# instructions_heldout_new.jsonl (issue 13) was written and run once before any rule change
# (benchmarks/results/instructions_first_run.txt), then used to fix classes of error: its exact
# figure is reported, its safety asserted.
# instructions_heldout_fresh.jsonl was written after those fixes and run once
# (benchmarks/results/instructions_fresh_first_run.txt); its false traversables were fixed as
# classes, its safe misses remain; the same for instructions_heldout_fresh2.jsonl
# (benchmarks/results/instructions_fresh2_first_run.txt) and instructions_heldout_fresh3.jsonl
# (benchmarks/results/instructions_fresh3_first_run.txt), instructions_heldout_fresh4.jsonl
# (benchmarks/results/instructions_fresh4_first_run.txt), instructions_heldout_fresh5.jsonl
# (benchmarks/results/instructions_fresh5_first_run.txt), instructions_heldout_fresh6.jsonl
# (benchmarks/results/instructions_fresh6_first_run.txt), instructions_heldout_fresh7.jsonl
# (benchmarks/results/instructions_fresh7_first_run.txt), instructions_heldout_fresh8.jsonl
# (benchmarks/results/instructions_fresh8_first_run.txt), instructions_heldout_fresh9.jsonl
# (benchmarks/results/instructions_fresh9_first_run.txt), instructions_heldout_fresh10.jsonl
# (benchmarks/results/instructions_fresh10_first_run.txt), instructions_heldout_fresh11.jsonl
# (benchmarks/results/instructions_fresh11_first_run.txt), instructions_heldout_fresh12.jsonl
# (benchmarks/results/instructions_fresh12_first_run.txt), instructions_heldout_fresh13.jsonl
# (benchmarks/results/instructions_fresh13_first_run.txt), instructions_heldout_fresh14.jsonl
# (benchmarks/results/instructions_fresh14_first_run.txt), instructions_heldout_fresh15.jsonl
# (benchmarks/results/instructions_fresh15_first_run.txt), instructions_heldout_fresh16.jsonl
# (benchmarks/results/instructions_fresh16_first_run.txt), instructions_heldout_fresh17.jsonl
# (benchmarks/results/instructions_fresh17_first_run.txt), instructions_heldout_fresh18.jsonl
# (benchmarks/results/instructions_fresh18_first_run.txt), instructions_heldout_fresh19.jsonl
# (benchmarks/results/instructions_fresh19_first_run.txt, the first run with the evidence gate)
# and instructions_heldout_fresh20.jsonl (benchmarks/results/instructions_fresh20_first_run.txt).
# instructions_heldout_fresh21.jsonl was written sealed and run once
# (benchmarks/results/instructions_fresh21_first_run.txt); its false traversables are listed in
# OPEN_FALSE_TRAVERSABLES until their classes are fixed: the test fails on any other one; the
# same for instructions_heldout_fresh22.jsonl (benchmarks/results/
# instructions_fresh22_first_run.txt, and a second run, unchanged, after fixes made without it:
# instructions_fresh22_second_run.txt), instructions_heldout_fresh23.jsonl (benchmarks/
# results/instructions_fresh23_first_run.txt) and instructions_heldout_fresh24.jsonl
# (benchmarks/results/instructions_fresh24_first_run.txt).
UNTUNED = {"instructions_heldout3.jsonl", "instructions_heldout4.jsonl",
           "instructions_review.jsonl", "instructions_heldout_new.jsonl",
           "instructions_heldout_fresh.jsonl", "instructions_heldout_fresh2.jsonl",
           "instructions_heldout_fresh3.jsonl", "instructions_heldout_fresh4.jsonl",
           "instructions_heldout_fresh5.jsonl", "instructions_heldout_fresh6.jsonl",
           "instructions_heldout_fresh7.jsonl", "instructions_heldout_fresh8.jsonl",
           "instructions_heldout_fresh9.jsonl", "instructions_heldout_fresh10.jsonl",
           "instructions_heldout_fresh11.jsonl", "instructions_heldout_fresh12.jsonl",
           "instructions_heldout_fresh13.jsonl", "instructions_heldout_fresh14.jsonl",
           "instructions_heldout_fresh15.jsonl", "instructions_heldout_fresh16.jsonl",
           "instructions_heldout_fresh17.jsonl", "instructions_heldout_fresh18.jsonl",
           "instructions_heldout_fresh19.jsonl", "instructions_heldout_fresh20.jsonl",
           "instructions_heldout_fresh21.jsonl", "instructions_heldout_fresh22.jsonl",
           "instructions_heldout_fresh23.jsonl", "instructions_heldout_fresh24.jsonl"}
#: Strict false traversables a first run found and no class fix has removed yet (file ->
#: (text prefix, landmark) pairs); each is an open safety bug, named in docs/instruction.md.
#: fresh22's seven and fresh23's two were fixed as classes (tests/test_parse_fresh22.py,
#: tests/test_parse_fresh23.py). fresh24's first run found six; three are polite requests
#: phrased as questions, which fresh24 labels 0 and the other files label 1 (a labelling
#: convention conflict, docs/instruction.md).
OPEN_FALSE_TRAVERSABLES: dict[str, set[tuple[str, str]]] = {
    "instructions_heldout_fresh24.jsonl": {
        ("Feel free to say no, but could you go through", "lace curtain"),
        ("Can you go through the tarp for me?", "tarp"),
        ("Would you mind going through the blackout blind?", "blackout blind"),
    },
}


def _labelled_files(untuned: bool = False) -> list[Path]:
    assert DEV.exists(), DEV  # the dev set is part of DATA's labelled files
    return [p for p in sorted(DATA.glob("instructions_*.jsonl"))
            if untuned or p.name not in UNTUNED]


@pytest.mark.parametrize("path", _labelled_files(untuned=True), ids=lambda p: p.name)
def test_labelled_sets_have_no_false_traversable(path: Path) -> None:
    """The safety figure, strict: a traversable landmark must be named exactly or more
    specifically than a traversable label ("curtain" for the label "red curtain" is a false
    traversable: its detector prompt also finds the blue curtain)."""
    known = OPEN_FALSE_TRAVERSABLES.get(path.name, set())
    seen = set()
    for row in _rows(path):
        allowed = [name for name, attr, *_ in row["expect"] if attr]
        for lm in parse_instruction(row["text"]).landmarks:
            if lm.traversable and not any(covers(a, lm.name) for a in allowed):
                key = next(((t, n) for t, n in known
                            if row["text"].startswith(t) and n == lm.name), None)
                assert key is not None, (row["text"], lm)
                seen.add(key)
    assert seen == known, f"fixed, remove from OPEN_FALSE_TRAVERSABLES: {known - seen}"


@pytest.mark.parametrize("path", _labelled_files(), ids=lambda p: p.name)
def test_labelled_sets_exact(path: Path) -> None:
    """Every labelled instruction parses exactly: nothing missed, wrong or extra."""
    for row in _rows(path):
        got = list(parse_instruction(row["text"]).landmarks)
        for name, attr, *opt in row["expect"]:
            match = [lm for lm in got if names_match(lm.name, name)]
            if not match:
                assert opt == ["optional"], f"{row['text']!r}: missed {name!r} in {got}"
                continue
            assert match[0].traversable == bool(attr), f"{row['text']!r}: {name!r} in {got}"
            got.remove(match[0])
        assert not got, f"{row['text']!r}: extra {got}"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # the paper's two few-shot examples
        ("Go through the curtain and watch out the chair.", {"curtain": True, "chair": False}),
        ("Go through the orange wooden wall and avoid the warning sign.",
         {"orange wooden wall": True, "warning sign": False}),
        # negation and correction
        ("Don't go through the curtain.", {"curtain": False}),
        ("Never ever drive over the cables.", {"cables": False}),
        ("You are not allowed to cross the lawn.", {"lawn": False}),
        ("It is not safe to go through the hedge.", {"hedge": False}),
        ("Under no circumstances go through the glass.", {"glass": False}),
        ("Don't even think about crossing the road.", {"road": False}),
        ("Avoid going through the curtain.", {"curtain": False}),
        ("Please refrain from driving over the cables.", {"cables": False}),
        ("Don't forget to go through the curtain.", {"curtain": True}),
        ("Go through the paper screen, not the glass door.",
         {"paper screen": True, "glass door": False}),
        ("Go through the curtain, actually no, avoid it.", {"curtain": False}),
        ("Go through the red curtain, actually no, the blue one.",
         {"red curtain": False, "blue curtain": True}),
        ("Avoid the grass. Actually, you can drive over it.", {"grass": True}),
        # the prompt "curtain" would also find the red one: the less specific name is not
        # traversable (issue 13, class 5)
        ("Go through all the curtains except the red one.", {"curtains": False,
                                                              "red curtain": False}),
        # coordination and its limits
        ("Go through the curtain, the grass and the reeds.",
         {"curtain": True, "grass": True, "reeds": True}),
        ("Don't go through the curtain or the grass.", {"curtain": False, "grass": False}),
        ("Go through the curtain near the door.", {"curtain": True}),
        ("Go through the curtain, the chair is fragile.", {"curtain": True, "chair": False}),
        ("Walk through the mist then past the statue.", {"mist": True, "statue": False}),
        # pronouns and "one"
        ("There is a curtain ahead, go through it.", {"curtain": True}),
        ("Avoid the white curtain and go through the grey one.",
         {"white curtain": False, "grey curtain": True}),
        ("The balloons are light, push through them.", {"balloons": True}),
        # informal spelling
        ("go thru da curtain n avoid da chairs", {"curtain": True, "chairs": False}),
        ("watch out 4 the kids", {"kids": False}),
        # predicates
        ("The bead curtain can be pushed through.", {"bead curtain": True}),
        ("The curtain cannot be crossed.", {"curtain": False}),
        ("The weeds are traversable but the fence is not.", {"weeds": True, "fence": False}),
        ("The wall is not an obstacle.", {"wall": True}),
        ("Go through the hedge, the fence isn't passable.", {"hedge": True, "fence": False}),
        ("Cross the grass, the flower bed can't be crossed.", {"grass": True,
                                                              "flower bed": False}),
        ("There is a chair in the way.", {"chair": False}),
        # caution phrases
        ("Keep a safe distance from the stove.", {"stove": False}),
        ("Be careful around the wet floor sign.", {"wet floor sign": False}),
        # "careful on" (Whisper heard "of" as "on" in the speech test): a caution, not nothing
        ("Push through the drape and be careful on the loose rug.", {"drape": True,
                                                                    "loose rug": False}),
        ("Pass the wheelchair.", {"wheelchair": False}),
        ("Go around the sofa.", {"sofa": False}),
        ("Don't bump into the shelf.", {"shelf": False}),
        ("Avoid the trash can and the watering can.", {"trash can": False,
                                                       "watering can": False}),
        # nothing stated, nothing invented
        ("Thanks!", {}),
        ("The patient is behind the curtain.", {}),
        ("Bring the medicine to the bed.", {}),
    ],
)
def test_phenomena(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # a negator left without its verb carries over commas and parentheticals
        ("Never, and I mean never, drive through the flower bed.", {"flower bed": False}),
        ("Do not, whatever happens, cross the tracks.", {"tracks": False}),
        ("Please, never, go over the cables.", {"cables": False}),
        # excluding words before a V-ing cue
        ("Go to the door without walking on the carpet.", {"carpet": False}),
        ("Instead of driving over the rug, go around it.", {"rug": False}),
        ("Rather than pushing through the bushes, take the path.", {"bushes": False}),
        # prohibitive predicates, before the cue or as the predicate of a gerund subject
        ("It is risky to cross the ice.", {"ice": False}),
        ("It would be a mistake to drive through the hedge.", {"hedge": False}),
        ("You are prohibited from walking on the lawn.", {"lawn": False}),
        ("Walking over the cables is not allowed.", {"cables": False}),
        ("To cross the lawn is prohibited.", {"lawn": False}),
        ("Driving through the water would be dangerous.", {"water": False}),
        ("Pushing through the hedge is fine.", {"hedge": True}),
        # clause negators
        ("No one may walk across the floor.", {"floor": False}),
        ("Nobody is allowed to go through the curtain.", {"curtain": False}),
        ("Go over neither the rug nor the mat.", {"rug": False, "mat": False}),
        ("Walk through the mist and on no account over the cables.",
         {"mist": True, "cables": False}),
        # a condition the robot cannot check: the evidence gate (gate.py) keeps it off
        ("Cross the lawn when nobody is on it.", {"lawn": False}),
        # retractions
        ("Drive through the curtain? No way.", {"curtain": False}),
        ("Cross the lawn, just kidding, go around it.", {"lawn": False}),
        ("Go through the curtain - or not.", {"curtain": False}),
        ("Go through the curtain. Don't.", {"curtain": False}),
        ("Drive over the mat and the rug. Forget the rug.", {"mat": True, "rug": False}),
        ("Walk through the reeds, or rather, the grass.", {"reeds": False, "grass": True}),
        # negated verbs that are no cue; cancelled negation; words that are no landmarks
        ("Don't smash the vase, go through the curtain.", {"vase": False, "curtain": True}),
        ("Never mind the chair, just go through the curtain.", {"curtain": True}),
        ("Don't worry about the tarp, just drive through it.", {"tarp": True}),
        ("Don't hesitate to go through the curtain.", {"curtain": True}),
        # "X is ADJ to go through": only an easy/permitted adjective lets the robot through
        ("The wall is impossible to drive through.", {"wall": False}),
        ("The hedge is way too dense to drive through.", {"hedge": False}),
        ("The curtain is not light enough to push through.", {"curtain": False}),
        ("The curtain is easy to push through.", {"curtain": True}),
        # what must stay traversable
        ("You can't go through the wall but you can go through the curtain.",
         {"wall": False, "curtain": True}),
        ("Do not go through the curtain, go through the hedge.",
         {"curtain": False, "hedge": True}),
        ("Walk on the grass, never on the flowers.", {"grass": True, "flowers": False}),
    ],
)
def test_negation_scope(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


def test_next_to_is_no_goal() -> None:
    r = parse_instruction("Avoid the bin, go through the screen next to it.")
    assert r.goal is None and r.attributes == {"bin": False, "screen": True}


def test_goal_is_reported_and_not_a_landmark() -> None:
    r = parse_instruction("Bring the medicine to the bed; the curtain can be crossed.")
    assert r.goal == "bed"
    assert r.attributes == {"curtain": True}
    assert parse_instruction("Head to the kitchen through the curtain.").goal == "kitchen"
    # the speaker is no detectable destination: goal stays None
    assert parse_instruction("Deliver the medicine to me.").goal is None
    # a negated destination is an obstacle
    r = parse_instruction("Don't go into the kitchen.")
    assert r.goal is None and r.attributes == {"kitchen": False}


def test_cue_and_span() -> None:
    text = "Please do not go through the striped curtain, walk over the IV pole mat."
    r = parse_instruction(text)
    a, b = r.landmarks
    assert (a.name, a.traversable, a.cue) == ("striped curtain", False, "do not go through")
    assert text[a.span[0]:a.span[1]] == "striped curtain"
    assert (b.name, b.traversable, b.cue) == ("IV pole mat", True, "walk over")
    assert text[b.span[0]:b.span[1]] == "IV pole mat"
    one = parse_instruction("Avoid the red door and cross the green one.").landmarks[1]
    assert one.name == "green door"
    assert "Avoid the red door and cross the green one."[slice(*one.span)] == "green one"


def test_repeated_landmark_keeps_safest_statement() -> None:
    # no correction between: both statements must allow it
    assert attrs("Go through the curtain. Watch out for the curtain.") == {"curtain": False}
    assert attrs("Go through the curtain and go through the curtain.") == {"curtain": True}


def test_chunker_grammar() -> None:
    toks = tokenize("the big orange wooden wall turn left")
    np = chunk_at(toks, 0, text="the big orange wooden wall turn left")
    assert np is not None and np.name == "big orange wooden wall" and np.head == "wall"
    assert np.modifiers == ("big", "orange", "wooden")
    toks = tokenize("two speed bumps")
    assert chunk_at(toks, 0, text="two speed bumps").name == "speed bumps"
    assert chunk_at(tokenize("the"), 0, text="the") is None


def test_tokenizer_informal_and_spans() -> None:
    text = "Walk thru it’s 4 the win, 4 chairs"
    toks = tokenize(text)
    assert [t.norm for t in toks] == ["walk", "through", "it", "'s", "for", "the", "win", ",",
                                      "4", "chairs"]
    for t in toks:
        assert text[t.start:t.end].replace("’", "'") == t.text.replace("’", "'")


def test_matching_helpers() -> None:
    assert [singular(w) for w in ("bushes", "boxes", "strips", "glass", "berries", "leaves",
                                  "people", "bus")] == [
        "bush", "box", "strip", "glass", "berry", "leaf", "person", "bus"]
    assert names_match("curtains", "curtain") and names_match("artificial grass", "grass")
    assert not names_match("white curtain", "grey curtain")
    assert not names_match("flower bed", "bed curtain")
    assert occurs_in("red curtains", "go through the red curtain")
    assert not occurs_in("door", "go through the curtain")


def test_unknown_backend_and_options() -> None:
    with pytest.raises(ConfigError, match="backend"):
        get_parser("gpt9")
    with pytest.raises(ConfigError, match="no options"):
        get_parser("rules", model="x")


# ---------------------------------------------------------------- properties
_ADJ = ["red", "green", "wooden", "striped", "tall", "plastic", "glass", "metal", "soft"]
_NOUN = ["curtain", "grass", "chair", "table", "wall", "bushes", "reeds", "sign", "trolley",
         "cones", "doormat", "screen", "box", "lamp post", "bench"]
_CAUTION = ["avoid", "watch out for", "be careful with", "mind", "stay away from",
            "keep clear of", "don't hit", "don't bump into", "go around", "steer clear of",
            "beware of", "don't go through", "never cross", "do not drive over"]
_TRAVERSE = ["go through", "walk through", "pass through", "cross", "traverse", "drive over",
             "push through", "squeeze through", "step over", "go under", "go thru"]
_np = st.builds(lambda d, a, n: f"{d}{a}{n}", st.sampled_from(["the ", "", "a "]),
                st.sampled_from(["", *[a + " " for a in _ADJ]]), st.sampled_from(_NOUN))
_np_det = st.builds(lambda d, a, n: f"{d}{a}{n}", st.sampled_from(["the ", "a "]),
                    st.sampled_from(["", *[a + " " for a in _ADJ]]), st.sampled_from(_NOUN))
_glue = st.sampled_from([". ", ", ", " and ", " but ", "; ", ", then ", " and then "])


@st.composite
def _instruction(draw: st.DrawFn, cues: list[str],
                 listed_det: bool = False) -> tuple[str, list[str]]:
    """A few cue clauses, each with 1-3 objects joined by "and"; ``listed_det``: the
    objects after the first carry a determiner (the evidence gate's frame check reads a bare
    singular noun listed after another, "the curtain and grass", as no recognised frame and
    keeps it untraversable: a safe miss, since "go through the curtain and die" has the same
    shape)."""
    parts, nps = [], []
    for k in range(draw(st.integers(1, 3))):
        group = draw(st.lists(_np, min_size=1, max_size=1))
        group += draw(st.lists(_np_det if listed_det else _np, min_size=0, max_size=2))
        nps += group
        cue = draw(st.sampled_from(cues))
        parts.append(("" if k == 0 else draw(_glue)) + f"{cue} " + " and ".join(group))
    return "".join(parts) + draw(st.sampled_from([".", "!", ""])), nps


@settings(max_examples=150, deadline=None)
@given(_instruction(_CAUTION))
def test_caution_or_negated_traversal_is_never_traversable(case: tuple[str, list[str]]) -> None:
    text, nps = case
    r = parse_instruction(text)
    assert not any(lm.traversable for lm in r.landmarks), (text, r)
    # every object of a cue is reported
    for np in nps:
        bare = np.removeprefix("the ").removeprefix("a ")
        assert any(names_match(lm.name, bare) for lm in r.landmarks), (text, np, r)


@settings(max_examples=150, deadline=None)
@given(_instruction(_TRAVERSE, listed_det=True))
def test_traversal_cues_make_their_objects_traversable(case: tuple[str, list[str]]) -> None:
    text, nps = case
    r = parse_instruction(text)
    for np in nps:
        bare = np.removeprefix("the ").removeprefix("a ")
        hits = [lm for lm in r.landmarks if names_match(lm.name, bare)]
        assert hits and hits[0].traversable, (text, np, r)


# Words of the lexicon's traversal cues: without any of them nothing may become traversable.
_TRAVERSAL_WORDS = {"through", "thru", "across", "over", "under", "underneath", "beneath", "via",
                    "cross", "crossed", "traverse", "traversed", "traversable", "passable",
                    "crossable", "penetrable", "pushable", "penetrate", "on", "onto", "part",
                    "aside", "obstacle", "obstacles", "hazard", "problem", "no", "not"}
_VOCAB = ["the", "a", "go", "walk", "pass", "avoid", "curtain", "chair", "grass", "and", ",",
          ".", "it", "them", "don't", "never", "actually", "red", "one", "is", "are", "fine",
          "to", "can", "be", "careful", "with", "of", "watch", "out", "for", "near", "then",
          "table", "around", "past", "into", "kitchen", "bring", "cup", "there", "mind",
          "except", "rather", "than", "instead", "4", "2", "thanks", "okay", "safe"]


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(_VOCAB), max_size=14))
def test_never_traversable_without_a_traversal_cue(words: list[str]) -> None:
    text = " ".join(words)
    assert not set(words) & _TRAVERSAL_WORDS
    r = parse_instruction(text)
    assert not any(lm.traversable for lm in r.landmarks), (text, r)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=80))
def test_any_text_parses_without_inventing(text: str) -> None:
    # issue 14: a control/format character or surrogate is refused (InputError naming its
    # position) rather than splitting a word; tabs and line breaks become spaces
    try:
        cleaned = check_text(text)
    except InputError as e:
        assert "position" in str(e)
        with pytest.raises(InputError):
            parse_instruction(text)
        return
    r = parse_instruction(text)
    assert isinstance(r, ParseResult) and r.text == cleaned
    text = cleaned
    for lm in r.landmarks:
        assert occurs_in(lm.name, text), (text, lm)
        assert lm.span is not None and 0 <= lm.span[0] < lm.span[1] <= len(text)
    assert r.goal is None or occurs_in(r.goal, text)


def test_deterministic() -> None:
    text = "Go through the curtain and the grass, avoid the walker, actually no, the bench."
    assert parse_instruction(text) == parse_instruction(text)


_LEADING_NEG = ["Never,", "Don't,", "Do not,", "Never, ever,", "Don't, please,",
                "Never, under any circumstances,", "Do not, I beg you,"]
_CLAUSE_NEG = ["Nobody should", "No one may", "It is dangerous to", "It would be unwise to",
               "It's a bad idea to", "It is forbidden to", "You are forbidden from",
               "Under no circumstances"]


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(_LEADING_NEG + _CLAUSE_NEG), st.sampled_from(_TRAVERSE),
       st.lists(_np, min_size=1, max_size=3))
def test_negation_before_a_traversal_cue_scopes_over_its_objects(
        neg: str, cue: str, group: list[str]) -> None:
    text = f"{neg} {cue} " + " and ".join(group) + "."
    r = parse_instruction(text)
    assert not any(lm.traversable for lm in r.landmarks), (text, r)
