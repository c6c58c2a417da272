"""The evidence gate: the last, conservative check on every traversable landmark.

The stages before it decide *what* the instruction says; the gate asks only whether the
evidence for a traversable flag is unambiguous, re-reading the raw text with a few closed
word lists of its own (in :mod:`.lexicon`), so that a mistake of the attachment stages has
to get past a second, independent reading. Whatever fails is made untraversable, the safe
default (segmentation treats it as an obstacle). A landmark stays traversable only when

1. **no doubt marker** stands in the sentence of its cue (or of its name): a question
   ("Through the hatch?"), a condition the robot cannot check ("if the door is open", "once
   it's dry", "unless"), a hypothetical ("I wouldn't ... if I were you"), reported speech or
   hearsay ("Dr Khan says", "apparently"), uncertainty ("maybe", "I think", "should be") or
   irony, a lead that opens the sentence or a tail that ends it ("Oh yeah, sure, drive
   through ...", "..., great idea": :func:`irony_marker`). A condition about the robot's own
   choice ("if you need to", "if you like") is no doubt;
2. **no later correction** takes it back: a correction or change-of-mind marker after the
   statement ("..., oh, hang on, ...", "scratch that", "instead") leaves it traversable only
   when the name is said again after the marker;
3. **its cue governs it directly** ("go through the curtain") or, where the object is a
   pronoun, an implicit object or a subject ("..., drive through them", "the drape is fine to
   push through"), **no other noun could be meant**: no other noun phrase (of the pronoun's
   number) stands between the start of the name's clause and the cue;
4. **its name is a clean noun phrase**: no plural word before its head ("cables taped"), no
   past participle after its first word ("curtain marked B"), and no modifier of the text's
   noun phrase is dropped ("the little wooden bridge" named "wooden bridge");
5. **no elliptical "the X one" is left unresolved** while the name lacks X ("yes, that blue
   one" with the landmark "curtain");
6. **the clause that carries its cue is a whitelisted frame** (:func:`frame_fault`): a
   present permission or directive addressed to the robot ("go through X", "you can/may ...",
   "feel free to ...", "X is fine to go through", "X can be pushed through"), its verb in a
   base form, every word between cue and name accounted for, no quotation, reported speech,
   other addressee, time, hedge or tag around it. Anything the whitelist does not know fails.

Measured on every labelled file and on the 93 false traversables the first runs of the fresh
files showed: see ``docs/instruction.md``.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

from travnav.instruction import lexicon as lx
from travnav.instruction.chunker import is_participle
from travnav.instruction.matching import singular
from travnav.instruction.merge import is_landmark_name
from travnav.instruction.types import Landmark
from travnav.names import head_and_modifiers, normalise

_WORD = re.compile(r"[A-Za-z0-9][A-Za-z0-9'\u2019-]*|[?.!;:,]")


@dataclass(frozen=True)
class Noun:
    """A noun phrase of the instruction, as the chunker read it."""

    name: str
    span: tuple[int, int]
    inner: bool = False  # read as a location inside a participle/relative/location phrase
    role: str = "none"  # its Role's value ("loc", "goal", "cargo", "subject", ...)
    describes: bool = False  # inside a participle/relative clause about another noun


@dataclass(frozen=True)
class Word:
    text: str  # lower case
    start: int
    end: int


def words_of(text: str) -> list[Word]:
    return [Word(m.group().lower().replace("\u2019", "'"), m.start(), m.end())
            for m in _WORD.finditer(text)]


def sentences(text: str) -> list[tuple[int, int]]:
    """(start, end) of each sentence: hard punctuation and line breaks end one, except a
    period after a known abbreviation ("Dr.", "i.e.") or inside a number ("1.5")."""
    out: list[tuple[int, int]] = []
    start = 0
    for m in re.finditer(r"[.!?;:\n]+", text):
        k = m.start()
        if text[k] == "." and m.end() - k == 1:
            before = re.search(r"([A-Za-z.]+)$", text[start:k])
            prev = (before.group(1).lower() + ".") if before else ""
            if prev in lx.ABBREVIATIONS or (k + 1 < len(text) and text[k + 1].isdigit()):
                continue
        out.append((start, m.end()))
        start = m.end()
    if start < len(text):
        out.append((start, len(text)))
    return out or [(0, len(text))]


def _sentence_of(sents: list[tuple[int, int]], pos: int) -> tuple[int, int]:
    for s, e in sents:
        if s <= pos < e:
            return s, e
    return sents[-1]


def _has_phrase(ws: Sequence[str], phrases: Iterable[tuple[str, ...]]) -> tuple[str, ...] | None:
    for ph in phrases:
        n = len(ph)
        for k in range(len(ws) - n + 1):
            if tuple(ws[k:k + n]) == ph:
                return ph
    return None


def doubt_marker(text: str, start: int, end: int, question: bool = True) -> str | None:
    """The first doubt marker in ``text[start:end]`` (a clause or sentence), or None: a
    question (unless ``question`` is False, or it is a request: "could you go through ...?",
    or a tag: "..., ok?"), a condition on the world ("if the door is open", "once it's dry";
    not "if you need to" or "if you go through it", the robot's own action), a hypothetical,
    hearsay or uncertainty (see the module docstring)."""
    seg = text[start:end]
    ws = _without_asides([w.text for w in words_of(seg)])
    if question and "?" in seg and not _request(ws) and not _pointing(ws):
        return "a question"
    for k, w in enumerate(ws):
        nxt = ws[k + 1:k + 4]
        if w in lx.GATE_RESTRICTED_CONDITIONALS and nxt and any(
                x in lx.GATE_RESTRICTORS for x in ws[:k]) and \
                nxt[0] not in lx.GATE_ROBOT_ONLY_SUBJECTS and nxt[0] not in lx.HARD_PUNCT \
                and nxt[0] != "," and not (
                    w == "once" and nxt[0] in lx.GATE_FREQUENCY_AFTER_ONCE) and \
                not any(tuple(nxt[:len(ph)]) == ph for ph in lx.GATE_OWN_CHOICE):
            # "Only go through the paper screen when I'm standing next to it", "only while
            # the light is green": a permission restricted to a state of a person or the world
            # the robot cannot check (issue 13, fresh24; "only if you need to", "only when you
            # get there" are the robot's own)
            return f"a condition (only ... {w} {nxt[0]!r})"
        if w in lx.GATE_CONDITIONALS:
            if w == "if" and ((nxt[:1] and nxt[0] in lx.GATE_ROBOT_SUBJECTS) or any(
                    tuple(nxt[:len(ph)]) == ph for ph in lx.GATE_OWN_CHOICE)):
                continue  # "if you need to", "it's okay if you drive over it"
            return f"a condition ({w!r})"
        if w in lx.GATE_STATE_TEMPORALS and nxt and nxt[0] not in lx.GATE_ROBOT_SUBJECTS \
                and nxt[0] not in lx.HARD_PUNCT and nxt[0] != "," and not (
                    w == "once" and nxt[0] in lx.GATE_FREQUENCY_AFTER_ONCE):
            return f"a condition ({w} {nxt[0]!r})"  # "once it's dry", "when the door opens"
        if w in lx.GATE_CLAUSE_TEMPORALS and _clause_follows(ws[k + 1:]):
            return f"a condition ({w} ...)"  # "after it stops raining"
    for group, what in ((lx.GATE_CONDITIONAL_PHRASES, "a condition"),
                        (lx.GATE_HYPOTHETICAL, "a hypothetical"),
                        (lx.GATE_REPORTED, "hearsay"),
                        (lx.GATE_UNCERTAIN, "uncertainty")):
        ph = _has_phrase(ws, group)
        if ph is not None:
            return f"{what} ({' '.join(ph)!r})"
    return None


def _without_asides(ws: list[str]) -> list[str]:
    """``ws`` without a conditional aside that conditions nothing, before a comma ("If anyone
    asks, ...", "In case you were wondering, ...": issue 13, fresh22)."""
    out: list[str] = []
    k = 0
    while k < len(ws):
        ph = next((p for p in lx.GATE_ASIDES if tuple(ws[k:k + len(p)]) == p
                   and k + len(p) < len(ws) and ws[k + len(p)] == ","), None)
        if ph is not None:
            k += len(ph) + 1
            continue
        out.append(ws[k])
        k += 1
    return out


def irony_marker(text: str, start: int, end: int) -> str | None:
    """Irony in the sentence ``text[start:end]`` (issue 13, fresh22): an ironic lead that
    opens it, commas ignored ("Oh yeah, sure, drive straight through the glass partition"), or
    an ironic tail after a comma that ends it ("..., great idea.", "..., what could possibly
    go wrong"), or a wish for a bad outcome ("..., if you want to get stuck"): what it says
    is meant the other way round."""
    ws = [w.text for w in words_of(text[start:end])]
    while ws and ws[-1] in lx.HARD_PUNCT:
        ws.pop()
    lead = [w for w in ws if w != ","]
    while lead and lead[0] in lx.FILLERS:
        lead.pop(0)
    for ph in lx.GATE_IRONIC_LEADS:
        if tuple(lead[:len(ph)]) == ph:
            return f"irony ({' '.join(ph)!r})"
    for ph in lx.GATE_IRONIC_TAILS:
        n = len(ph)
        if len(ws) > n and tuple(ws[-n:]) == ph and ws[-n - 1] == ",":
            return f"irony ({' '.join(ph)!r})"
    for k in range(len(ws) - 2):
        if ws[k] == "if" and ws[k + 1] in lx.GATE_ROBOT_SUBJECTS and \
                ws[k + 2] in lx.GATE_IRONIC_WISHES:
            bad = next((w for w in ws[k + 3:k + 8] if w in lx.GATE_BAD_OUTCOMES), None)
            if bad is not None:  # "..., if you want to get stuck"
                return f"irony ('if {ws[k + 1]} {ws[k + 2]} ... {bad}')"
    return None


def inverted_condition(text: str, start: int, end: int) -> str | None:
    """A sentence that opens with an inverted condition (issue 13, fresh22): "Were the gate
    open, you could go through it", "Had the floor been dry, ...": a hypothetical."""
    ws = [w.text for w in words_of(text[start:end]) if w.text != ","]
    while ws and (ws[0] in lx.FILLERS or ws[0] in lx.GATE_CLAUSE_GLUE):
        ws.pop(0)
    verb = {"had": "been"}.get(ws[0] if ws else "")
    if len(ws) > 2 and ws[0] in lx.GATE_INVERTED_CONDITIONALS and (
            ws[1] in lx.DETERMINERS or ws[1] in ("it", "they", "that", "this")) and \
            "?" not in text[start:end] and (verb is None or verb in ws[2:7]):
        return f"a hypothetical ({ws[0]} {ws[1]} ...)"  # not "had a look at it"
    return None


def _clause_end(text: str, pos: int, end: int) -> int:
    """Where the clause at ``pos`` ends: before a contrast word after it ("..., but the gate
    after it stays shut" is another clause), unless that word brings a restriction of its own
    ("..., but only if nobody is there")."""
    ws = words_of(text[pos:end])
    for k, w in enumerate(ws):
        if w.text in lx.GATE_CLAUSE_OPENERS and w.text != "so" and not (
                k and ws[k - 1].text in lx.GATE_RESTRICTORS):  # "only while I'm ..."
            nxt = {x.text for x in ws[k + 1:k + 3]}
            if not nxt & (lx.GATE_CONDITIONALS | lx.GATE_STATE_TEMPORALS
                          | lx.GATE_CLAUSE_TEMPORALS | {"only", "not", "maybe", "perhaps"}):
                return pos + w.start
    return end


def _clause_follows(ws: Sequence[str]) -> bool:
    """A subject and its verb follow ("it stops raining", "the cleaners arrive"), not the
    robot ("before you cross it": that orders the robot's own route) nor a bare noun
    phrase ("after the lift")."""
    part: list[str] = []
    for w in ws:
        if w in lx.HARD_PUNCT or w == ",":
            break
        part.append(w)
    if not part or part[0] in lx.GATE_ROBOT_SUBJECTS:
        return False
    if part[0] in lx.GATE_SUBJECT_WORDS or part[0] in ("it's", "they're", "there's"):
        return True  # "after it stops", "until they've gone"
    # "the cleaners arrive": determiner, noun(s), then a word that is no noun-phrase word
    if part[0] in lx.DETERMINERS and len(part) >= 3:
        if _plural(part[1]) and part[2] not in lx.PREPOSITIONS | lx.CONJUNCTIONS \
                | lx.DETERMINERS and not part[2].endswith("s"):
            return True  # a plural subject and its verb: "before the cleaners arrive"
        return any(w in lx.COPULA or w in lx.AUXILIARIES or w in lx.MODALS
                   or lx.lemma(w) in lx.KNOWN_LEMMAS for w in part[2:])
    return False


def _answered(text: str, sents: list[tuple[int, int]], sent: tuple[int, int]) -> bool:
    """A question answered at once by an affirmative ("Is it okay? Yes, ...")."""
    k = sents.index(sent) if sent in sents else -1
    if k < 0 or k + 1 >= len(sents) or "?" not in text[sent[0]:sent[1]]:
        return False
    nxt = [w.text for w in words_of(text[sents[k + 1][0]:sents[k + 1][1]])
           if w.text not in lx.FILLERS and w.text not in lx.INTERJECTIONS]
    return bool(nxt) and (nxt[0] in lx.GATE_AFFIRMATIVES or any(
        tuple(nxt[:len(ph)]) == ph for ph in lx.GATE_SHORT_ANSWERS))


def _request(ws: Sequence[str]) -> bool:
    """A polite request ("could you go through the curtain?", "would you mind ...") or a
    statement with a tag ("go thru the beads ok??", "through the curtain, yes?")."""
    content = [w for w in ws if w not in lx.FILLERS and w not in lx.INTERJECTIONS
               and w not in (",", "like")]
    if _has_phrase(ws, lx.GATE_OPINION_TAGS) is not None:
        return False  # "could the robot squeeze under it, do you think?"
    if len(content) >= 2 and content[0] in lx.GATE_REQUEST_MODALS and content[1] in (
            lx.GATE_ROBOT_SUBJECTS | lx.GATE_ROBOT_NOUNS) - lx.GATE_SPEAKER_SUBJECTS:
        return True  # addressed to the robot: "could you ...?", "can your robot ...?"
    if len(content) >= 3 and content[0] in lx.GATE_REQUEST_MODALS and content[1] in \
            lx.GATE_SPEAKER_SUBJECTS and any(w in ("you", "u", "ya") for w in content[2:5]):
        return True  # "can I get you to go through ...?", "could we have you ...?"
    q = [k for k, w in enumerate(ws) if w == "?"]
    if q:
        k = q[0]
        before = ws[:k]
        tail = before[-1:] if before else []
        if tail and tail[0] in lx.GATE_QUESTION_TAGS and len(before) > 2:
            return True
    return False


def _pointing(ws: Sequence[str]) -> bool:
    """A question that only points at a thing ("See that bead screen by the till?", "That
    felt drape?"): a verb of seeing, a demonstrative and a noun phrase, no other verb,
    subject or alternative; it asks nothing about passing it."""
    content = [w for w in ws if w not in lx.FILLERS and w not in lx.INTERJECTIONS]
    if content[-1:] != ["?"] or content.count("?") != 1:
        return False
    for lead in lx.GATE_POINTING_LEADS:
        n = len(lead)
        if tuple(content[:n]) == lead and content[n:n + 1] and \
                content[n] in lx.GATE_DEMONSTRATIVES:
            rest = content[n + 1:-1]
            return bool(rest) and not any(
                w in lx.AUXILIARIES or w in lx.GATE_ROBOT_SUBJECTS or w in lx.PRONOUNS_REF
                or w in lx.GATE_SPEAKER_SUBJECTS or w in ("or", "if", ",", "not", "no")
                or w in lx.TRAVERSE_PREPS or lx.lemma(w) in lx.MOTION_VERBS
                or "'" in w for w in rest)
    return False


def _cue_position(text: str, lm: Landmark, clause: str | None) -> tuple[int, int] | None:
    """Where the landmark's cue is in the text: inside its deciding clause when that is
    known, else the occurrence nearest its name."""
    if not lm.cue:
        return None
    cue = lm.cue.split(" (")[0].strip().lower()
    if not cue:
        return None
    low = text.lower()
    base = 0
    if clause:
        plain = re.sub(r"\s*\[[^\]]*\]", "", clause).strip().lower()
        k = low.find(plain) if plain else -1
        if k >= 0:
            m = re.compile(r"\b" + re.escape(cue) + r"\b").search(low, k, k + len(plain))
            if m:
                return m.start(), m.end()
            base = k
    hits = [m.start() for m in re.finditer(r"\b" + re.escape(cue) + r"\b", low)]
    if not hits:
        return None
    anchor = lm.span[0] if lm.span else base
    j = min(hits, key=lambda h: abs(h - anchor))
    return j, j + len(cue)


def _governed(text: str, lm: Landmark, cue: tuple[int, int], clause: str | None,
              sents: list[tuple[int, int]]) -> str | None:
    """Faults in how the cue reaches the name: an excluding word between them ("go through
    any curtain but the red one"); a pronoun of the other number ("roll over those" for
    "floor"); a cue that is only a preposition inside another verb's clause ("the hose has
    been pulled out across the corridor")."""
    assert lm.span is not None
    if cue[1] <= lm.span[0]:
        between = [w.text for w in words_of(text[cue[1]:lm.span[0]])]
        while between and (between[-1] in lx.DETERMINERS or between[-1] in lx.COMMON_ADJECTIVES
                           or between[-1] in lx.FILLERS):
            between.pop()
        if between and (between[-1] in lx.GATE_EXCLUDERS
                        or tuple(between[-2:]) in lx.GATE_EXCLUDER_PHRASES):
            return f"excluded by {between[-1]!r}"
    # "anything but the glass door is fine to go through": the name is the exception
    back = [w.text for w in words_of(text[:lm.span[0]])]
    while back and (back[-1] in lx.DETERMINERS or back[-1] in lx.COMMON_ADJECTIVES):
        back.pop()
    if len(back) >= 2 and back[-1] in lx.GATE_EXCEPTION_WORDS and (
            back[-2] in lx.GATE_EXCEPTION_HEADS or back[-2].endswith("s")):
        return f"the exception of {back[-2]!r} {back[-1]!r}"
    # "drive over the other one": the other of what the text does not say
    ahead = [w.text for w in words_of(text[cue[1]:cue[1] + 40])][:3]
    if ahead[:1] == ["the"] and ahead[1:2] == ["other"] and ahead[2:3] in (["one"], ["ones"]):
        return "'the other one' names no attribute"
    # "the curtain that isn't torn": another curtain is excluded, which the name would find
    nxt = [w.text for w in words_of(text[lm.span[1]:lm.span[1] + 40])][:3]
    if any(tuple(nxt[:len(ph)]) == ph for ph in lx.GATE_NEGATIVE_RELATIVE):
        return "a negative relative clause narrows it"
    pron = _pronoun_of(clause)
    if (pron in lx.GATE_PLURAL_PRONOUNS and not _plural(lm.name)) or (
            pron in lx.GATE_SINGULAR_PRONOUNS - {"that", "this"} and _plural(lm.name)):
        return f"{pron!r} does not agree with {lm.name!r}"
    cue_words = [w.text for w in words_of(text[cue[0]:cue[1]])]
    if cue_words and all(w in lx.PREPOSITIONS or w in lx.PREP_DEGREE_ADVERBS
                         for w in cue_words):
        prev = [w.text for w in words_of(text[:cue[0]])]
        while prev and prev[-1] in lx.PARTICLES:
            prev.pop()
        if prev and (prev[-1] in lx.IRREGULAR_PARTICIPLES or (
                prev[-1].endswith(("ed", "en")) and len(prev[-1]) > 4
                and prev[-1] not in lx.ED_NOUNS)):
            return f"a bare {' '.join(cue_words)!r} after the participle {prev[-1]!r}"
    return None


def _clause_start(text: str, s0: int, pos: int) -> int:
    """The start of the clause at ``pos``: after the last contrast or result word ("but",
    "so", "whereas") between the sentence start ``s0`` and ``pos``."""
    start = s0
    for w in words_of(text[s0:pos]):
        if w.text in lx.GATE_CLAUSE_OPENERS:
            start = s0 + w.end
    return start


def _robots(text: str, start: int) -> bool:
    """The noun is the robot's own ("the robot's weight", "your wheels")."""
    before = words_of(text[:start])
    return bool(before) and before[-1].text in lx.GATE_ROBOT_POSSESSIVES


def _corrected_between(text: str, a: int, b: int) -> bool:
    """A correction between two names ("the rug, no, the runner")."""
    ws = [w.text for w in words_of(text[a:b])]
    return any(tuple(ws[k:k + len(ph)]) == ph for k in range(len(ws))
               for ph in lx.GATE_CORRECTIONS + lx.GATE_REPLACEMENTS)


def _local_start(text: str, s0: int, pos: int) -> int:
    """The start of the comma clause at ``pos``: after the last comma, semicolon or "and"
    between ``s0`` and ``pos``."""
    start = s0
    for w in words_of(text[s0:pos]):
        if w.text in lx.GATE_LOCAL_BREAKS:
            start = s0 + w.end
    return start


def _pronoun_of(clause: str | None) -> str | None:
    m = re.search(r"\[(\w+) = ", clause or "")
    return m.group(1).lower() if m else None


def _plural(name: str) -> bool:
    last = name.lower().split()[-1] if name.split() else ""
    return (last.endswith("s") and not last.endswith(("ss", "us", "is", "'s"))
            and len(last) > 3) or last in lx.GATE_PLURAL_NOUNS


def _direct(text: str, cue_end: int, name_start: int,
            listed: Sequence[tuple[int, int]] = ()) -> bool:
    """Only determiners, intensifiers and "of" between the cue and the name, or the other
    objects of the same cue listed before it ("go through the curtain and the grass")."""
    if name_start < cue_end:
        return False
    between = [w for w in words_of(text[cue_end:name_start])]
    inside = [w for w in between if not any(s <= cue_end + w.start < e for s, e in listed)]
    if len(inside) < len(between):
        return all(w.text in lx.GATE_DIRECT_FILLERS or w.text in lx.GATE_LIST_WORDS
                   for w in inside)
    return len(between) <= 4 and all(w.text in lx.GATE_DIRECT_FILLERS for w in between)


def competitors(text: str, lm: Landmark, nouns: Sequence[Noun], cue: tuple[int, int],
                pronoun: str | None, sents: list[tuple[int, int]],
                decided: frozenset[str] = frozenset(),
                listed: frozenset[str] = frozenset()) -> list[str]:
    """Other noun phrases the cue could mean: between the start of the name's clause (its
    sentence, after a contrast or result word) and the cue, of the pronoun's number, not the
    same head, no person, animal or the robot, no location phrase (unless the name is the
    object of another verb), and no landmark another statement decided (``decided``:
    normalised names)."""
    assert lm.span is not None
    s0, _ = _sentence_of(sents, min(lm.span[0], cue[0]))
    # a contrast word before the name opens a new clause: "the vase is fragile, but the drape
    # you can push through"
    s0 = _clause_start(text, s0, lm.span[0])
    local = _local_start(text, s0, lm.span[0])
    if pronoun is None:
        s0 = local  # a subject's predicate or a topic's implicit object: its own clause
    hi = max(cue[0], lm.span[0])
    # the object of another verb ("I left the vase near the curtain, push through it") is no
    # topic: a location noun after it could be meant as well (not after a verb of possession,
    # which makes its object the new topic: "the doorway has a draught excluder along ...")
    lead = [w.text for w in words_of(text[local:lm.span[0]])]
    while lead and (lead[-1] in lx.DETERMINERS | lx.COMMON_ADJECTIVES | lx.QUANTIFIERS
                    or lead[-1] in lx.PARTITIVE_HEADS or lead[-1] == "of"):
        lead.pop()
    # "X has a Y", "there's a Y": Y is introduced as the new topic; X is no competitor
    introduced = len(lead) >= 1 and lead[-1] in lx.GATE_INTRODUCERS
    object_of_verb = any(w not in lx.GATE_CLAUSE_GLUE and w not in lx.FILLERS
                         and w not in lx.INTERJECTIONS for w in lead) and not (
        lead and lead[-1] in lx.GATE_POSSESSION_VERBS)
    # a topic without a predicate of its own ("the vase near the curtain, go through it"):
    # the cue may as well mean the noun that locates it
    if not object_of_verb and pronoun is not None and lm.span[1] < cue[0]:
        gap = [w.text for w in words_of(text[lm.span[1]:cue[0]])]
        upto = gap.index(",") if "," in gap else len(gap)
        object_of_verb = not any(
            w in lx.COPULA or w in lx.AUXILIARIES or w in lx.MODALS or w.endswith("'s")
            or is_participle(w) or w in lx.STATE_VERBS_S for w in gap[:upto]) and upto > 1
    head, lm_mods = head_and_modifiers(lm.name)
    described = _described_after(text, cue[1], _sentence_of(sents, cue[0])[1])
    out = []
    for n in nouns:
        if described and _content_words(lm.name) & described and \
                not _content_words(n.name) & described:
            continue  # "See that bead screen by the till? Go on through, it's only beads."
        if not (s0 <= n.span[0] < hi) or n.span == lm.span \
                or (n.inner and not (object_of_verb and n.span[0] > lm.span[0])) \
                or n.describes or _robots(text, n.span[0]) \
                or (n.role not in lx.GATE_COMPETITOR_ROLES and not n.inner) \
                or not is_landmark_name(n.name) or n.name.lower().split()[0] in lx.GATE_TITLES \
                or n.name.lower().split()[-1] in lx.COMMON_ADJECTIVES \
                or normalise(n.name) in decided \
                or (n.role == "loc" and not n.inner and n.span[0] < lm.span[0]):
            continue
        h, m = head_and_modifiers(n.name)
        rival = h == head and m and lm_mods and not (m & lm_mods) and n.span[0] > lm.span[0]
        if introduced and n.span[0] < lm.span[0]:
            continue
        if normalise(n.name) in listed or (n.span[1] <= lm.span[0] and _corrected_between(
                text, n.span[1], lm.span[0])):
            continue  # the same cue's other object; a name corrected into this one
        if (n.inner or n.role == "loc") and (h in lx.GATE_AREA_NOUNS or h in lx.PLACE_NOUNS):
            continue  # "the tape measure on the floor, go over it": the robot is on the floor
        if n.span[0] > lm.span[1] and _in_predicate_nominal(text, lm.span[1], n.span[0]):
            continue  # "the screen is just fabric on a frame, so nudge through it"
        if not h or (h == head and not rival) or h in lx.LIVING_NOUNS \
                or h in lx.GATE_NOT_COMPETITORS or h in lx.AGENT_NOUNS \
                or h in lx.NON_LANDMARK_HEADS or h in lx.NEVER_LANDMARK:
            continue
        if pronoun in lx.GATE_SINGULAR_PRONOUNS and _plural(n.name):
            continue
        if pronoun in lx.GATE_PLURAL_PRONOUNS and not _plural(n.name):
            continue
        out.append(n.name)
    return out


def _content_words(name: str) -> set[str]:
    return {singular(w) for w in name.lower().split()
            if w not in lx.COMMON_ADJECTIVES and w not in lx.DETERMINERS}


def _described_after(text: str, start: int, end: int) -> set[str]:
    """The words of a predicate of "it" right after an implicit object's cue ("go on through,
    it's only plastic beads"): what the speaker says the thing gone through is."""
    ws = [w.text for w in words_of(text[start:end])]
    ws = _expand(ws)
    if ws[:1] != [","] or ws[1:3] != ["it", "is"]:
        return set()
    rest = ws[3:]
    while rest and rest[0] in ("only", "just", "simply", "merely", "a", "an", "some"):
        rest = rest[1:]
    out = []
    for w in rest:
        if not w[:1].isalnum():
            break
        out.append(w)
    return _content_words(" ".join(out)) if 0 < len(out) <= 3 else set()


def _in_predicate_nominal(text: str, name_end: int, noun_start: int) -> bool:
    """The noun at ``noun_start`` is inside the name's own predicate nominal: a copula right
    after the name (its clause), then a noun ("is just fabric on a frame"), not a
    preposition ("is behind the curtain": that noun locates it, and competes), with no clause
    break between."""
    ws = [w.text for w in words_of(text[name_end:noun_start])]
    if not ws or any(w in lx.HARD_PUNCT or w == "," or w in lx.GATE_CLAUSE_OPENERS
                     for w in ws):
        return False
    # the copula right after the name, or after the name's own location ("the screen round
    # bed six is ...")
    c = next((k for k, w in enumerate(ws) if w in lx.COPULA), None)
    if c is None or (c > 0 and ws[0] not in lx.PREPOSITIONS and ws[0] not in lx.AROUND_PREPS):
        return False
    k = c + 1
    while k < len(ws) and (ws[k] in lx.PREDICATE_NOMINAL_SKIP or ws[k] in ("a", "an")):
        k += 1
    return k < len(ws) and ws[k] not in lx.PREPOSITIONS and ws[k] not in lx.DETERMINERS \
        and ws[k] not in lx.NEXT_TO_WORDS and not ws[k].endswith("ly") \
        and ws[k] not in lx.COMMON_ADJECTIVES and any(w in lx.PREPOSITIONS for w in ws[k:])


def name_fault(text: str, lm: Landmark, landmarks: Sequence[Landmark] = (),
               coordinated: frozenset[frozenset[str]] = frozenset(),
               listed: Sequence[Landmark] = (),
               cue: tuple[int, int] | None = None,
               nouns: Sequence[Noun] = ()) -> str | None:
    """Why the name is no clean noun phrase of the text, or None: its head is an adjective
    ("blue"); it is less specific than another landmark of the same head ("curtain" beside
    "green curtain"); a singular name stands with no determiner before it ("..., um," or
    "it dries"; a bare name right after its cue is a command's object: "traverse foam wall");
    a plural word before its head; a participle inside it; a colour, size,
    material or pattern word of its noun phrase dropped."""
    ws = lm.name.lower().split()
    if not ws:
        return "an empty name"
    head, mods = head_and_modifiers(lm.name)
    if head in lx.ELLIPTICAL_ADJECTIVES and not mods:
        return f"an adjective {head!r} as its head"
    last = ws[-1]
    if len(ws) > 1 and (last in lx.IRREGULAR_PAST or last in lx.IRREGULAR_PARTICIPLES
                        or last in lx.GATE_PAST_VERBS or (
            last.endswith("ed") and not last.endswith("eed") and len(last) > 4
            and last not in lx.ED_NOUNS and last not in lx.ING_ED_NOUNS)):
        return f"a verb {last!r} as its last word"  # "nurse said", "cushions fell"
    speech = next((w for w in ws if w in lx.SPEECH_VERBS), None)
    if len(ws) > 1 and speech is not None:
        # "My son says open streamers ..., push through them" named "son says": a speaker's
        # verb is no part of a name (issue 13, fresh23 probes)
        return f"a speech verb {speech!r} inside it"
    spoken = next((ph for ph in lx.SPOKEN_PUNCTUATION if any(
        tuple(ws[k:k + len(ph)]) == ph for k in range(len(ws)))), None)
    if spoken is not None:
        return f"read-out punctuation {' '.join(spoken)!r} inside it"  # "bead curtain comma"
    if head in lx.PLACEHOLDER_HEADS or head in lx.PLACEHOLDER_NOUNS:
        return f"a placeholder head {head!r}"  # a prompt "thing" finds anything
    if lm.name.lower() not in text.lower():
        # a name built from an ellipsis ("the cable tidy, the black one" named "black
        # cable"): its head must end its noun phrase wherever the text says it
        tw = [x.text for x in words_of(text)]
        for k in range(len(tw) - 1):
            if tw[k] == ws[-1] and _compound_head(tw[k + 1]):
                return f"{ws[-1]!r} is a modifier in the text ({ws[-1]} {tw[k + 1]})"
    for o in landmarks:
        h, m = head_and_modifiers(o.name)
        if o is not lm and h == head and mods < m and frozenset(
                (lm.name.lower(), o.name.lower())) not in coordinated:
            return f"less specific than {o.name!r}"
    for k, w in enumerate(ws[:-1]):
        if _plural(w) and w not in lx.GATE_PLURAL_MODIFIERS and w not in lx.GATE_PLURALIA_TANTUM:
            return f"a plural word {w!r} before its head"
        if k > 0 and w.endswith("ed") and not w.endswith("eed") and len(w) > 4 \
                and w not in lx.ED_NOUNS and ws[k - 1] not in lx.COMMON_ADJECTIVES:
            return f"a participle {w!r} inside it"
    if lm.span is not None:
        back = [w for w in words_of(text[:lm.span[0]]) if not w.text.endswith("-")]
        raw_before = back[-1:]
        while len(back) > 1 and (back[-1].text in lx.COMMON_ADJECTIVES or (
                back[-1].text.endswith("y") and back[-2].text in lx.DETERMINERS)):
            back.pop()  # "the dangly bead thing": an adjective the name left out
        before = back[-1:]
        b = lx.INFORMAL.get(before[0].text, before[0].text) if before else ""
        if b in lx.GATE_SUBJECT_WORDS:
            return f"a verb after {b!r}, no noun"  # "it dries", "I misspoke"
        # a bare mass noun after a verb or preposition is English ("has new rubber flooring",
        # "over gravel"); after a comma, a modal or a negation a bare word is a filler or verb
        if not _plural(lm.name) and (b in lx.GATE_BARE_SUSPECT or b in lx.MODALS
                                     or b.endswith("n't") or b in lx.FILLERS) and not (
                b in lx.GATE_DETERMINER_WORDS or b.endswith("'s") or b.isdigit()
                or b in lx.GATE_ITEM_STARTS or not before
                or (b in lx.GATE_LIST_WORDS and any(
                    0 <= before[0].start - n.span[1] <= 2 for n in nouns))) \
                and not text[lm.span[0]:lm.span[0] + 1].isupper() and not _telegraphic(text) \
                and not (cue is not None and _direct(text, cue[1], lm.span[0])):
            return "a singular name without a determiner"
        if raw_before:
            w = raw_before[0].text
            if (w in lx.COLOUR_WORDS or w in lx.SIZE_WORDS or w in lx.MATERIAL_WORDS
                    or w in lx.PATTERN_WORDS or w in lx.STATE_ADJECTIVE_VERBS) \
                    and w not in normalise(lm.name).split() \
                    and raw_before[0].end >= lm.span[0] - 1:
                return f"the modifier {w!r} dropped"
            # a participle right before the name that is not its cue ("Hanging streamers in
            # the doorway, ..." named "streamers", "through swinging doors" named "doors",
            # "you'll see hanging tinsel, go through it" named "tinsel"): a modifier the name
            # left out (less specific than the phrase the instruction used), or a verb of its
            # own that governs it; either way no clean evidence (issue 13, fresh23). A
            # gerund cue keeps its object ("Traversing grass is fine").
            # A subject's verb is no modifier ("We've hung sheets to split the room"), nor is
            # a gerund cue with its object ("Traversing grass is fine").
            cue_words = {lx.lemma(x) for x in re.findall(r"[a-z']+", (lm.cue or "").lower())}
            lead = words_of(text[:raw_before[0].start])[-2:]
            p0 = lead[-1].text if lead else ""
            presentative = (len(lead) > 1 and lead[0].text in lx.PRESENTATIVES) or \
                p0.startswith(("there'", "here'"))
            finite = not presentative and (
                p0 in lx.SUBJECT_PRONOUNS or p0 in lx.AUXILIARIES or p0 in lx.MODALS
                or p0 in lx.PERFECT_AUXILIARIES or p0.endswith(("'ve", "'re", "'s", "'d")))
            if (is_participle(w) or w in lx.IRREGULAR_PARTICIPLES) \
                    and w not in normalise(lm.name).split() and not finite \
                    and raw_before[0].end >= lm.span[0] - 1 and lx.lemma(w) not in cue_words:
                return f"the participle {w!r} of its noun phrase dropped"
    if not is_landmark_name(lm.name, ing_noun=True):
        return "no noun phrase (an adjective, adverb, pronoun, filler or idiom word)"
    return None


def _compound_head(w: str) -> bool:
    """A word after a noun that may be the noun phrase's own head ("tidy" in "cable tidy"):
    a content word, no verb, participle, function word, adverb or number."""
    return w[:1].isalpha() and not (
        w in lx.DETERMINERS or w in lx.PREPOSITIONS or w in lx.CONJUNCTIONS
        or w in lx.PRONOUNS_REF or w in lx.PRONOUNS_OTHER or w in lx.SUBJECT_PRONOUNS
        or w in lx.AUXILIARIES or w in lx.MODALS or w in lx.COPULA or w in lx.NEGATORS
        or w in lx.ADVERBS or w in lx.FILLERS or w in lx.INTERJECTIONS or w in lx.NUMBER_WORDS
        or w in lx.RELATIVE_PRONOUNS or w in lx.PARTICLES or w in lx.PREDICATIVE_ADJECTIVES
        or w in lx.NEVER_LANDMARK or is_participle(w) or "'" in w or w.endswith("ly")
        or w.endswith("s") or lx.lemma(w) in lx.KNOWN_LEMMAS or w in ("one", "ones"))


def _telegraphic(text: str) -> bool:
    """A checklist or command style with no article at all ("traverse foam wall; avoid metal
    chair"): there a bare singular name is the norm."""
    return not any(lx.INFORMAL.get(w.text, w.text) in lx.DETERMINERS for w in words_of(text))


def unresolved_one(text: str, landmarks: Sequence[Landmark]) -> str | None:
    """An "ADJ one(s)" of the text whose adjective no landmark name has."""
    ws = words_of(text)
    names = {w for lm in landmarks for w in normalise(lm.name).split()} | {
        w for lm in landmarks for w in lm.name.lower().split()}
    for k, w in enumerate(ws[1:], 1):
        if w.text in ("one", "ones"):
            adj = ws[k - 1].text
            if (adj in lx.ELLIPTICAL_ADJECTIVES or adj in lx.MATERIAL_WORDS) \
                    and adj not in lx.GATE_NOT_ONE_ADJECTIVES and adj not in names:
                return f"{adj} {w.text}"
    return None


def later_correction(text: str, lm: Landmark, cue: tuple[int, int] | None,
                     nouns: Sequence[Noun]) -> str | None:
    """A correction marker after the statement, with the name not said again after it.
    "instead" counts only after a clause boundary ("go through the curtain instead" is the
    alternative itself), "wait" only between punctuation ("..., wait, ..."), "I mean" only
    before a word ("..., the curtain, I mean." restates)."""
    assert lm.span is not None
    after = max(lm.span[1], cue[1] if cue else 0)
    ws = words_of(text[after:])
    plain = [w.text for w in ws]
    head = head_and_modifiers(lm.name)[0]
    for k in range(len(plain)):
        ph = next((ph for ph in lx.GATE_CORRECTIONS if tuple(plain[k:k + len(ph)]) == ph), None)
        if ph is None:
            continue
        prev, nxt = plain[k - 1] if k else "", plain[k + len(ph)] if k + len(ph) < len(
            plain) else "."
        if ph == ("instead",) and not any(w in (",", ";", ".", "!", ":") for w in plain[:k]):
            continue
        if ph == ("wait",) and not (prev in (",", ".", "!", ";", "") and nxt in (",", ".", "!")):
            continue
        if ph == ("i", "mean") and (nxt in lx.HARD_PUNCT or nxt == ","):
            continue
        if ph[0] in ("don't", "not", "except") and any(
                after <= n.span[0] < after + ws[k].start for n in nouns):
            continue  # "cross it; the black hose is pressurised, don't": about another noun
        at = after + ws[k].start
        if any(n.span[0] > at and head_and_modifiers(n.name)[0] == head for n in nouns):
            return None
        return " ".join(ph)
    return None


def gate(text: str, landmarks: Sequence[Landmark], nouns: Sequence[Noun] = (),
         clauses: dict[str, str] | None = None,
         checks: frozenset[str] | None = None,
         coordinated: frozenset[frozenset[str]] = frozenset()) -> tuple[Landmark, ...]:
    """``landmarks`` with every traversable one that fails a check made untraversable, the
    reason appended to its cue. ``nouns``: the instruction's noun phrases; ``clauses``: the
    clause that decided each name (``Analysis.clauses``); ``checks``: a subset of
    :data:`CHECKS` to run (all by default; the benchmark measures each alone);
    ``coordinated``: pairs of lower-case names listed together under one cue (distinct
    things, so neither is a less specific name of the other)."""
    checks = CHECKS if checks is None else checks
    clauses = clauses or {}
    sents = sentences(text)
    out = []
    one = unresolved_one(text, landmarks) if "one" in checks else None
    for lm in landmarks:
        if not lm.traversable:
            out.append(lm)
            continue
        listed = [o for o in landmarks if o is not lm and o.traversable and frozenset(
            (lm.name.lower(), o.name.lower())) in coordinated]
        clause = clauses.get(lm.name)
        decided = frozenset(normalise(o.name) for o in landmarks if o is not lm and (
            clauses.get(o.name) != clause or o.cue != lm.cue))
        why = fault(text, lm, nouns, clause, sents, checks, listed, decided, landmarks,
                    coordinated)
        if why is None and one is not None:
            why = f"the unresolved {one!r}"
        if why is not None:
            lm = replace(lm, traversable=False, cue=f"{lm.cue or 'traversal'} "
                                                     f"(untraversable: {why})")
        out.append(lm)
    return tuple(out)


CHECKS = frozenset({"doubt", "correction", "candidates", "name", "one", "negation", "frame"})


def negated_before(text: str, cue_start: int, sents: list[tuple[int, int]]) -> str | None:
    """A negator in the cue's own clause (up to a comma, within a few words), or a negator
    left without its verb before a comma earlier in the sentence ("shall not, at any time,
    traverse"; "don't, please, drive over"), unless a canceller follows it ("don't worry")."""
    s, _ = _sentence_of(sents, cue_start)
    s = _clause_start(text, s, cue_start)
    ws = [w.text for w in words_of(text[s:cue_start])]
    last_comma = max((k for k, w in enumerate(ws) if w == ","), default=-1)
    own = ws[last_comma + 1:][-lx.GATE_NEGATION_WINDOW:]
    for k, w in enumerate(own):
        if _negator(w) and not _cancelled(own[k + 1:k + 2]):
            return f"a negation ({w!r}) before the cue"
    for k, w in enumerate(ws[:last_comma]):
        if _negator(w) and w != "no" and ws[k + 1] == ",":
            return f"a negation ({w!r}) left without its verb"
    return None


def negated_after(text: str, lm: Landmark, cue: tuple[int, int], nouns: Sequence[Noun],
                  sents: list[tuple[int, int]]) -> str | None:
    """A later negated verb on a pronoun that can only mean the name, in its sentence ("...
    then the door at the end dont open it"; not "don't worry about it", and not when another
    noun phrase stands between: "go over the mat, the vase is fragile, don't touch it")."""
    assert lm.span is not None
    after = max(cue[1], lm.span[1])
    _, e = _sentence_of(sents, after - 1)
    ws = words_of(text[after:e])
    pron = lx.GATE_PLURAL_PRONOUNS if _plural(lm.name) else lx.GATE_SINGULAR_PRONOUNS - {"this"}
    for k, w in enumerate(ws[:-1]):
        if not _negator(lx.INFORMAL.get(w.text, w.text)) or _cancelled([ws[k + 1].text]):
            continue
        rest = [x.text for x in ws[k + 1:k + 4]]
        j = next((m for m, x in enumerate(rest) if x in pron), None)
        if j is None or j == 0 or any(x in lx.AROUND_PREPS or x in lx.DETERMINERS
                                      or x in lx.HARD_PUNCT or x == "," for x in rest[:j]):
            continue
        cue_prep = (text[cue[0]:cue[1]].lower().split() or [""])[-1]
        if w.text == "not" and k > 0 and ws[k - 1].text == "," and j == 1 and \
                rest[0] in lx.TRAVERSE_PREPS and cue_prep in lx.TRAVERSE_PREPS and \
                rest[0] != cue_prep:
            continue  # "go over the foam hurdle, not under it": a manner, not a refusal
        at = after + w.start
        if any(after <= n.span[0] < at and n.span != lm.span for n in nouns):
            return None
        return f"a later negation ({w.text} {' '.join(rest[:j + 1])!r})"
    return None


def other_agent(text: str, cue: tuple[int, int]) -> str | None:
    """The cue is someone else's action or a past one ("some people drive over the kerb",
    "someone drove over the cable", "the old robot went through the panel"): a description,
    no instruction."""
    first = words_of(text[cue[0]:cue[1]])
    before = [w.text for w in words_of(text[:cue[0]])]
    while before and (before[-1] in lx.CUE_PREFIX_ADVERBS or before[-1] in lx.ADVERBS
                      or tuple(before[-3:]) == ("by", "all", "means")):
        del before[-3 if tuple(before[-3:]) == ("by", "all", "means") else -1:]
    prev = before[-1] if before else ""
    w0 = first[0].text if first else ""
    if w0.endswith("ing") and (not before or prev in (",", ";", ":", ".", "!", "?")):
        # a gerund subject ("Going through the fire door sets off the alarm"): only a
        # permission in its predicate makes it one
        rest = [w.text for w in words_of(text[cue[1]:])]
        end = next((k for k, w in enumerate(rest) if w in lx.HARD_PUNCT), len(rest))
        if not any(w in lx.GATE_GERUND_PERMISSIONS for w in rest[:end]) and not any(
                tuple(rest[k:k + len(ph)]) == ph for k in range(end)
                for ph in lx.PERMISSION_PHRASES):
            return f"a gerund subject ({w0!r}) with no permission"
    # a passive ("can be pushed through") or "you went" after "I'd rather" is no past action
    # ("yesterday you went through the flap" is one: a report, no instruction)
    subjunctive = prev in lx.GATE_ROBOT_SUBJECTS and len(before) >= 2 and (
        before[-2] in lx.GATE_SUBJUNCTIVE_WORDS)
    if w0 and prev not in lx.PASSIVE_BE and not subjunctive and (
            w0 in lx.GATE_PAST_MOTION or (w0.endswith("ed") and lx.lemma(w0) != w0
                                          and lx.lemma(w0) in lx.MOTION_VERBS)):
        return f"a past action ({w0!r})"
    if w0 in lx.GATE_PERFECT_MOTION and prev in lx.GATE_PERFECT_AUXILIARIES:
        return f"a past action ({prev!r} {w0!r})"  # "you've been through it once today"
    if before and before[-1] in lx.GATE_THIRD_PARTIES:
        return f"someone else's action ({before[-1]!r})"
    # a progressive after a subject other than the robot ("the hoover cable's running across
    # the landing", "the hoses are lying over the path"): where the subject is, no cue
    if w0.endswith("ing") and before and (
            (prev.endswith("'s") and prev not in lx.GATE_ROBOT_SUBJECTS and prev != "let's")
            or (prev in lx.COPULA and len(before) >= 2 and before[-2] not in
                lx.GATE_ROBOT_SUBJECTS and before[-2] not in lx.AGENT_NOUNS)):
        return f"the subject's progressive ({prev!r} {w0!r})"
    # a plural noun or other robots as the cue's subject ("robots go through the doors all the
    # time", "the porters push through"): a description of what others do
    if w0 and prev and not w0.endswith("ing") and lx.lemma(w0) in lx.MOTION_VERBS and (
            prev in lx.GATE_OTHER_ROBOTS or (_plural(prev) and lx.lemma(prev) == prev
                                             and prev not in lx.GATE_PLURAL_PRONOUNS)):
        return f"someone else's action ({prev!r} {w0!r})"
    # a past causative ("I had the previous robot drive over it", "we made it go through"):
    # a report of what was done
    back = before[-6:]
    for k in range(len(back) - 1, -1, -1):
        if back[k] in lx.HARD_PUNCT or back[k] == ",":
            break
        if back[k] in lx.GATE_PAST_CAUSATIVES and k + 1 < len(back) and (
                back[k + 1] in lx.DETERMINERS or back[k + 1] in lx.GATE_SUBJECT_WORDS
                or back[k + 1] in ("him", "her", "them", "me", "us")):
            return f"a past causative ({back[k]!r} ...)"
    # a directive given to someone, or one given in the past ("I told the last robot to go
    # through the glass door", "I'll ask the porter to push through"): no instruction now;
    # "tell the robot to ...", "I want you to ..." are
    if prev == "to":
        back = before[:-1][-6:]
        for k in range(len(back) - 1, -1, -1):
            verb = back[k]
            if verb == "got" and k > 0 and back[k - 1] in lx.GATE_PERFECT_AUXILIARIES:
                break  # "you've got the green light to cross": possession, no directive
            if verb in lx.GATE_DIRECTIVE_VERBS or verb in lx.GATE_PAST_DIRECTIVES:
                told = back[k + 1:]
                robot = any(w in lx.GATE_ROBOT_SUBJECTS or w in lx.GATE_THIS_ROBOT
                            for w in told) and not any(w in lx.GATE_OTHER_ROBOT_MODIFIERS
                                                       for w in told)
                if verb in lx.GATE_PAST_DIRECTIVES:
                    return f"a past directive ({verb!r} ... 'to')"
                if told and not robot:
                    return f"a directive to someone else ({verb!r} {' '.join(told)!r})"
                break
            if verb in lx.HARD_PUNCT or verb == ",":
                break
    return None


def taken_up(text: str, lm: Landmark, cue: tuple[int, int], nouns: Sequence[Noun]) -> bool:
    """A report of a past or someone else's action taken up as an instruction: a later
    clause starts with a traversal imperative on a pronoun of the name's number, and no other
    noun phrase stands between ("yesterday you went over the hose, so go over it again")."""
    assert lm.span is not None
    after = max(cue[1], lm.span[1])
    ws = words_of(text[after:])
    plural = _plural(lm.name)
    for k in range(1, len(ws) - 2):
        prev = ws[k - 1].text
        if prev not in lx.GATE_TAKE_UP_STARTS:
            continue
        verb, prep, pron = ws[k].text, ws[k + 1].text, ws[k + 2].text
        if verb not in lx.MOTION_VERBS or prep not in lx.TRAVERSE_PREPS:
            continue
        if pron not in (lx.GATE_PLURAL_PRONOUNS if plural else lx.GATE_SINGULAR_PRONOUNS):
            continue
        at = after + ws[k].start
        return not any(lm.span[1] <= n.span[0] < at and n.span != lm.span and not n.inner
                       for n in nouns)
    return False


def _negator(w: str) -> bool:
    return w in lx.NEGATORS or w in lx.GATE_NEGATORS or w.endswith("n't")


def _cancelled(nxt: Sequence[str]) -> bool:
    return bool(nxt) and (nxt[0] in lx.NEGATION_CANCELLERS
                          or nxt[0] in lx.GATE_NEGATION_CANCELLERS)


def fault(text: str, lm: Landmark, nouns: Sequence[Noun], clause: str | None,
          sents: list[tuple[int, int]], checks: frozenset[str] = CHECKS,
          listed: Sequence[Landmark] = (),
          decided: frozenset[str] = frozenset(),
          landmarks: Sequence[Landmark] = (),
          coordinated: frozenset[frozenset[str]] = frozenset()) -> str | None:
    """Why the evidence for one traversable landmark is not unambiguous, or None."""
    if lm.span is None:
        return "no span in the text" if "name" in checks else None
    cue = _cue_position(text, lm, clause)
    if "doubt" in checks:
        # the cue's clause, and the name's (a question there is answered by the cue's
        # sentence: "Is the carpet okay? Yes, roll across it")
        where = []
        if cue is not None:
            s, e = _sentence_of(sents, cue[0])
            where.append((_clause_start(text, s, min(cue[0], lm.span[0]) if
                                        lm.span[0] >= s else cue[0]), e,
                          not _answered(text, sents, (s, e))))
        s, e = _sentence_of(sents, lm.span[0])
        if cue is None or not s <= cue[0] < e:
            where.append((_clause_start(text, s, lm.span[0]), e, cue is None))
        for s, e, question in where:
            why = irony_marker(text, *_sentence_of(sents, s)) or \
                inverted_condition(text, *_sentence_of(sents, s))
            if why is not None:
                return why
            if _answered(text, sents, _sentence_of(sents, s)):
                continue  # "I think X is fine? Yes, ..."
            if "?" not in text[s:e]:
                e = _clause_end(text, max(lm.span[1], cue[1] if cue else 0), e)
            why = doubt_marker(text, s, e, question)
            if why is not None:
                return why
    if "correction" in checks:
        why = later_correction(text, lm, cue, nouns)
        if why is not None:
            return f"a later {why!r}"
    if "doubt" in checks and cue is not None:
        why = other_agent(text, cue)
        if why is not None and not taken_up(text, lm, cue, nouns):
            return why
    if "negation" in checks and cue is not None:
        why = negated_before(text, cue[0], sents)
        if why is None:
            why = negated_after(text, lm, cue, nouns, sents)
        if why is not None:
            return why
    if "name" in checks:
        why = name_fault(text, lm, landmarks, coordinated, listed, cue, nouns)
        if why is not None:
            return why
    if "candidates" in checks and cue is not None:
        why = _governed(text, lm, cue, clause, sents)
        if why is not None:
            return why
    if "candidates" in checks and cue is not None and not _direct(
            text, cue[1], lm.span[0], [o.span for o in listed if o.span is not None]):
        other = competitors(text, lm, nouns, cue, _pronoun_of(clause), sents, decided,
                            frozenset(normalise(o.name) for o in listed))
        if other:
            return f"the cue could also mean {other[0]!r}"
    if "frame" in checks and lm.cue:  # an LLM's flag has no cue: the other checks vet it
        same = [o.span for o in landmarks if o is not lm and o.traversable and o.cue == lm.cue
                and o.span is not None]
        known = frozenset(w for o in landmarks if o is not lm and o.traversable
                          for w in normalise(o.name).split())
        why = frame_fault(text, lm, cue, sents, [o.span for o in listed if o.span is not None]
                          + same, known)
        if why is not None and cue is not None and taken_up(text, lm, cue, nouns):
            why = None  # "yesterday you went over it, so go over it again": the imperative
        if why is not None:
            return f"no recognised frame: {why}"
    return None


__all__ = ["CHECKS", "Noun", "competitors", "doubt_marker", "fault", "gate", "name_fault",
           "sentences", "unresolved_one"]



def _expand(ws: Sequence[str]) -> list[str]:
    """Words with informal spellings normalised and contractions split ("you're" -> "you
    are"); cut-off words ("g-g-") dropped."""
    out: list[str] = []
    for w in ws:
        if w.endswith("-") and len(w) > 1:
            continue
        w = lx.INFORMAL.get(w, w)
        out.extend(lx.GATE_FRAME_CONTRACTIONS.get(w, (w,)))
    return out


def _lead_ok(ws: Sequence[str]) -> str | None:
    """None when the words before a cue in its clause are one of the whitelisted leads of a
    present permission or directive to the robot (fillers, adverbs, "you can", "feel free
    to", "I want you to", "Dr. Khan says" ...), else the first word nothing accounts for."""
    openers = sorted(lx.GATE_FRAME_OPENERS, key=len, reverse=True)
    modals = sorted(lx.GATE_FRAME_MODALS, key=len, reverse=True)
    k = 0
    while k < len(ws):
        w = ws[k]
        ph = next((ph for ph in openers if tuple(ws[k:k + len(ph)]) == ph), None)
        if ph is not None:
            k += len(ph)
            continue
        if w in lx.GATE_FRAME_LEAD_WORDS:
            k += 1
            continue
        subj = next((sj for sj in lx.GATE_FRAME_SUBJECTS if tuple(ws[k:k + len(sj)]) == sj),
                    None)
        if subj is not None:
            k += len(subj)
            while k < len(ws):
                md = next((md for md in modals if tuple(ws[k:k + len(md)]) == md), None)
                if md is None and ws[k] not in lx.GATE_FRAME_LEAD_WORDS:
                    break
                k += len(md) if md else 1
            continue
        # a purpose clause before the robot's own modal: "to reach the sluice room you'll
        # have to go through ...", "to get to the lockers you'll go through ..."
        if w == "to" and ws[k + 1:k + 2] and ws[k + 1] in ("get", "reach", "access"):
            j = next((j for j in range(k + 2, len(ws)) if ws[j] in ("you", "u")), None)
            if j is not None and not any(_verbish(x) or x in lx.COPULA for x in ws[k + 2:j]):
                k = j
                continue
        # a present relay: "Dr. Khan says", "reception says" (a short noun phrase)
        j = next((j for j in range(k, min(k + 4, len(ws)))
                  if ws[j] in lx.GATE_FRAME_RELAY_VERBS), None)
        if j is not None and j > k and not any(
                x in lx.SUBJECT_PRONOUNS or x in lx.MODALS or x in lx.COPULA
                or x in lx.AUXILIARIES or x in lx.RELATIVE_PRONOUNS or _negator(x)
                or (lx.lemma(x) != x and lx.lemma(x) in lx.KNOWN_LEMMAS) for x in ws[k:j]):
            k = j + 1 + (ws[j + 1:j + 2] == ["that"])
            if ws[k:k + 2] == ["you", "to"]:
                k += 2  # "Mrs. Lee asks you to ..."
            continue
        return w
    return None


def _cue_form(w0: str, before: Sequence[str]) -> str | None:
    """None when the cue's first word has a form a present directive or permission uses:
    a base form, a bare preposition, a predicate adjective ("traversable"), "allowed", or a
    participle after a passive "be" ("can be walked through"); else why not ("went": the
    past, "goes": a third person, "running": a progressive)."""
    prev = before[-1] if before else ""
    if w0 in lx.PREPOSITIONS or w0 in lx.TRAVERSE_PREPS or w0 in lx.COPULA \
            or w0 in lx.TRAVERSE_ADJECTIVES or w0 in lx.EASE_ADJECTIVES or w0 == "the" \
            or w0 in ("allowed", "permitted", "cleared"):
        return None
    if list(before[-2:]) == ["rather", "you"] and (w0 in lx.GATE_PAST_MOTION or w0.endswith(
            "ed")):
        return None  # "I'd rather you went over the rug": a wish, in the past subjunctive
    if w0 in lx.GATE_PAST_MOTION or w0 in lx.IRREGULAR_PAST:
        return f"a past verb {w0!r}"
    if (w0.endswith("ed") and lx.lemma(w0) != w0) or w0 in lx.IRREGULAR_PARTICIPLES \
            or w0 in lx.PASSIVE_TRAVERSE:
        return None if prev in ("be", "being") else f"a participle {w0!r} without 'be'"
    if w0.endswith("ing") and lx.lemma(w0) != w0 and prev not in lx.GATE_FRAME_GERUND_AFTER:
        return f"an -ing form {w0!r}"
    if w0.endswith("s") and lx.lemma(w0) != w0:
        return f"a third-person verb {w0!r}"
    return None


def _verbish(w: str) -> bool:
    """A word that may head a clause of its own inside a noun phrase's modifier ("made"
    before "of" is a material: callers drop that pair first)."""
    return w in lx.SUBJECT_PRONOUNS or w in lx.RELATIVE_PRONOUNS or _negator(w) \
        or w in lx.AUXILIARIES or w in lx.MODALS or w in lx.SPEECH_VERBS \
        or w in lx.IRREGULAR_PAST or w in ("'", '"') \
        or (lx.lemma(w) != w and lx.lemma(w) in lx.KNOWN_LEMMAS and not w.endswith("ing"))


def _gap_ok(text: str, lm: Landmark, a: int, b: int,
            listed: Sequence[tuple[int, int]], known: frozenset[str] = frozenset()) -> bool:
    """Every word between a cue (ending at ``a``) and its object (at ``b``) is accounted
    for: determiners, intensifiers, fillers, the same cue's other listed objects, words of
    another traversable landmark's name (``known``: "the curtain" restated by "the red
    curtain" elsewhere), or the name's own words with a location preposition ("the curtain
    (the blue one)", "the lane on the left" for "left lane")."""
    if _direct(text, a, b, listed):
        return True
    name = set(normalise(lm.name).split()) | set(lm.name.lower().split())
    # the same cue's other objects, wherever the list repeats them ("the grass, the grass and")
    others = {w.text for s0, e0 in listed for w in words_of(text[s0:e0])}
    for w in words_of(text[a:b]):
        if w.text in others or normalise(w.text) in known:
            continue
        t = lx.INFORMAL.get(w.text, w.text)
        if t.endswith("-") or t in ("or", "and", "either", "nor"):
            continue
        if t in lx.GATE_DIRECT_FILLERS or t in lx.FILLERS or t in lx.DETERMINERS \
                or t in name or normalise(t) in name or t in lx.POSTMODIFIER_PREPS \
                or t in ("to", "(", ")", "-", "\u2014"):
            continue
        if any(s <= w.start + a < e for s, e in listed):
            continue
        return False
    return True


def frame_fault(text: str, lm: Landmark, cue: tuple[int, int] | None,
                sents: list[tuple[int, int]],
                listed: Sequence[tuple[int, int]] = (),
                known: frozenset[str] = frozenset()) -> str | None:
    """The whitelist: a traversable flag passes only when the clause that carries its cue is
    a recognised shape of a present permission or directive addressed to the robot (see
    ``docs/instruction.md``); else the reason it is not."""
    assert lm.span is not None
    if cue is None and lm.cue and " ... " in lm.cue:
        return _compound_frame(text, lm, sents)
    split = False
    if cue is None:
        cue = _split_cue(text, lm, sents)
        if cue is None:
            return "no cue in the text"
        split = True
    s, e = _sentence_of(sents, cue[0])
    if sum(text[s:cue[0]].count(q) for q in ('"', "\u201c", "\u201d")) % 2 or (re.search(
            r"(^|\s)'(\w|$)", text[s:cue[0]]) and not re.search(r"\w'(\s|$|[.,!?])",
                                                            text[s:cue[0]])):
        return "a quotation"  # the cue inside quotation marks: someone's words, quoted
    ws = words_of(text[s:cue[0]])
    paren = _exclusion_parenthesis(text, lm.span[1], cue[0])
    k0 = 0
    for k, w in enumerate(ws):
        if paren and lm.span[1] <= s + w.start < paren:
            continue  # "the felt flap, not the glass door, is fine to ...": a parenthesis
        if w.text in lx.GATE_FRAME_BOUNDARIES:
            # "the blind or the bamboo blind can be ...", "the curtain, the drape and the
            # mat are fine to ...": a list of the cue's subjects
            if w.text in ("and", "or", ",") and any(
                    text[end:s + w.start].strip() == ""
                    for end in (lm.span[1], *(b for _, b in listed))) and any(
                    s + w.end <= a <= s + w.end + 5 + len(text[s + w.end:a].strip()) < cue[0]
                    and all(x.text in lx.DETERMINERS for x in words_of(text[s + w.end:a]))
                    for a, _ in listed):
                continue
            k0 = k + 1
    why = _reported(text, ws, k0, s, e, max(lm.span[1], cue[1])) or _not_now(
        text, s, e, cue[0]) or _narrative(ws, k0) or _vocative(
        text, ws, k0, s)
    if why is not None:
        return why
    pre = ws[k0:]
    # a run-on transcript ("avoid the bin go through the flap"): an imperative's object right
    # before a base-form cue verb ends that imperative's clause
    pw = _expand([w.text for w in pre])
    if len(pw) >= 3 and not re.search(r"[.,;:!?]", text) and (
            (lx.lemma(pw[0]) == pw[0] and pw[0] in lx.KNOWN_LEMMAS) or (
                _negator(pw[0]) and lx.lemma(pw[1]) == pw[1] and pw[1] in lx.KNOWN_LEMMAS)):
        d = max((k for k, w in enumerate(pw) if w in lx.DETERMINERS), default=-1)
        if 0 < d < len(pw) - 1 and not any(
                w in lx.DETERMINERS or w in lx.PREPOSITIONS or _verbish(w) or w in lx.MODALS
                or w in lx.COPULA for w in pw[d + 1:]) and not lm.span[0] < s + pre[0].start:
            pre = []
    span = lm.span
    if pre and not s + pre[0].start <= span[0] < cue[0]:
        # the name said again inside the cue's clause ("avoid the drape, ..., the drape is
        # fine to go through"): that mention carries the cue
        for nm in (lm.name.lower(), head_and_modifiers(lm.name)[0]):
            hits = list(re.finditer(r"\b" + re.escape(nm) + r"(?:s|es)?\b",
                                    text[s + pre[0].start:cue[0]], re.IGNORECASE)) if nm else []
            if hits:
                span = (s + pre[0].start + hits[-1].start(), s + pre[0].start + hits[-1].end())
                break
    cue_words = [w.text for w in words_of(text[cue[0]:cue[1]])]
    w0 = lx.INFORMAL.get(cue_words[0], cue_words[0]) if cue_words else ""
    in_pre = bool(pre) and s + pre[0].start <= span[0] < cue[0]
    if in_pre:
        before = _expand([w.text for w in pre if s + w.end <= span[0]])
        after_words = [w.text for w in pre if s + w.start >= max(span[1], paren)]
        # a contraction on the name's last word ("the doormat's"): its copula
        tail = [w for w in pre if s + w.start < span[1] < s + w.end]
        if tail:
            rest = text[span[1]:s + tail[0].end].lower().replace("\u2019", "'")
            if rest not in ("'s", "'re"):
                return f"the name runs into {tail[0].text!r}"
            after_words = [rest, *after_words]
        after = _expand(after_words)
        why = _before_name(before, after, text, sents, (s, e))
        if why is not None:
            return why
        why = _predicate_ok(after, w0)
        if why is not None:
            return why
    elif not split:
        lead = _expand([w.text for w in pre])
        why = _clause_lead(lead, w0, text, lm, s + pre[0].start if pre else cue[0], sents)
        if why is not None:
            return why
    why = _cue_form(w0, _expand([w.text for w in pre]))
    if why is not None:
        return why
    # a restrictive relative that sets a state as a condition: "any curtain that is open"
    rel = _expand([w.text for w in words_of(text[span[1]:span[1] + 40])][:4])
    if rel[:1] in (["that"], ["which"], ["who"]) and len(rel) > 2 and rel[1] in lx.COPULA \
            and rel[2] in lx.GATE_FRAME_STATES:
        return f"a state as a condition ({' '.join(rel[:3])!r})"
    if cue[1] <= span[0] and _sentence_of(sents, span[0]) == (s, e):
        gap = [w.text for w in words_of(text[cue[1]:span[0]])]
        if any(w in lx.HARD_PUNCT or w in (",", "and", "but", "so", "then", "or") for w in gap):
            why = _fragment_fault(text, lm, span, cue[1])
            if why is not None or not listed:
                return why
        if not _gap_ok(text, lm, cue[1], span[0], listed, known):
            return f"words between the cue and the name ({' '.join(gap)!r})"
    return None


def _exclusion_parenthesis(text: str, name_end: int, cue_start: int) -> int:
    """Where an exclusion between commas right after a subject name ends ("the felt flap,
    not the glass door, is fine to go through": the position after the second comma), or 0
    when there is none: "not", a determiner, then only modifiers and a noun (no verb,
    pronoun, negator, or word a clause could start with); or a describing relative ("the
    curtain, which is made of beads, is ...") whose words are a material or description
    only (no state a condition could name: "which is open")."""
    m = re.match(r"\s*,\s*not\s+([^,]*?)\s*,\s*", text[name_end:cue_start])
    rel = re.match(r"\s*,\s*(?:which|that)\s+(?:is|are|'s)\s+(?:made\s+of\s+|just\s+|only\s+)?"
                   r"([^,]*?)\s*,\s*", text[name_end:cue_start], re.IGNORECASE)
    if m is None and rel is not None:
        # "the curtain, which is made of beads, is easy to pass through": a describing
        # relative, its own words only a material or a description
        inner = _expand([w.text for w in words_of(rel.group(1))])
        if inner and all(re.fullmatch(r"[a-z][a-z'-]*", w) and not (
                _verbish(w) or _negator(w) or w in lx.COPULA or w in lx.MODALS
                or w in lx.PRONOUNS_OTHER or w in lx.CONJUNCTIONS or w in lx.PREPOSITIONS
                or w in lx.RELATIVE_PRONOUNS or w in lx.GATE_FRAME_STATES
                or w.endswith("ed")) for w in inner):
            return name_end + rel.end()
        return 0
    if m is None:
        return 0
    inner = _expand([w.text for w in words_of(m.group(1))])
    if len(inner) < 2 or inner[0] not in lx.DETERMINERS or not all(
            re.fullmatch(r"[a-z][a-z'-]*", w) and not (
                _verbish(w) or _negator(w) or w in lx.COPULA or w in lx.MODALS
                or w in lx.PRONOUNS_OTHER or w in lx.CONJUNCTIONS or w in lx.PREPOSITIONS
                or w in lx.RELATIVE_PRONOUNS) for w in inner[1:]):
        return 0
    return name_end + m.end()


def _reported(text: str, ws: Sequence[Word], k0: int, s: int, e: int,
              after: int) -> str | None:
    """Reported speech without quotation marks: the clause before the cue's ends in a
    reporting verb ("My mum said, go through ...", "The porter was like, ...", "He shouted:
    ..."), or a tag after the name names a speaker and a reporting verb ("Go through the
    curtain, she said.", "..., the porter told the old robot")."""
    prev: list[str] = []
    if k0 >= 2 and ws[k0 - 1].text in (",", ":", "-", "\u2014"):
        prev = [w.text for w in ws[max(0, k0 - 4):k0 - 1]]
        if not _without_asides([w.text for w in ws[:k0]]):
            prev = []  # "If anybody asks, you're allowed ...": an aside, no speaker
    elif k0 == 0 and text[:s].rstrip().endswith(":"):
        prev = [w.text for w in words_of(text[max(0, s - 40):s])][-4:-1]  # "He shouted: ..."
    if prev:
        while prev and prev[-1] in ("me", "us", "you", "him", "her", "them", "robot", "the",
                                    "it", "to", "that"):
            prev.pop()
        if prev and prev[-1] in lx.GATE_FRAME_REPORTING_VERBS and not (
                prev[-1] == "like" and not (len(prev) > 1 and prev[-2] in lx.COPULA)) and not (
                len(prev) > 1 and prev[-2] == "to"):  # "just to say, ..." is the speaker's
            return f"reported speech ({prev[-1]!r} ...)"
    nxt = next((b for a, b in _sentences_after(text, e)), e) if text[e - 1:e] == ";" else e
    tail = [w.text for w in words_of(text[after:nxt])]
    # a paratactic consequence ("go through the curtain and you die", "... and it will rip",
    # "... and the alarm goes off"): "and" + a subject + a verb after the directive's object
    for k, w in enumerate(tail[:-2]):
        if w != "and" or any(x in lx.HARD_PUNCT or x == "," for x in tail[:k]):
            continue
        rest = tail[k + 1:k + 6]
        if rest[0] in ("you", "u", "it", "they", "he", "she", "we", "you'll", "it'll",
                       "they'll", "that'll", "that"):
            vj = 1
        elif rest[0] in lx.GATE_ARTICLES:
            vj = next((j for j in range(2, len(rest)) if rest[j] in lx.COPULA
                      or rest[j] in lx.MODALS or (rest[j].endswith("s") and lx.lemma(rest[j])
                                                   != rest[j] and lx.lemma(rest[j]) in
                                                   lx.KNOWN_LEMMAS | {"go"})), 0)
        else:
            vj = 0
        # a second directive is none: "... and you will not touch the lamp", "... and you can
        # go over that too"
        directive = vj == 1 and rest[0] in ("you", "u") and len(rest) > 2 and (
            (rest[1] in lx.MODALS and (rest[2] == "not" or rest[2].endswith("n't")))
            or rest[1].endswith("n't")
            or (rest[1] in ("can", "may") and lx.lemma(rest[2]) in lx.KNOWN_LEMMAS))
        if vj and vj < len(rest) and not directive and not (
                rest[vj] in lx.PREPOSITIONS or rest[vj] in (",", "and")):
            return f"a consequence ('and {' '.join(rest[:vj + 1])}')"
    for k, w in enumerate(tail):
        if w not in (",", "-", "\u2014", ";", ":"):
            continue
        rest = tail[k + 1:k + 8]
        if any(tuple(rest[:len(ph)]) == ph for ph in lx.GATE_FRAME_REFRAMING_TAILS):
            return f"reframed by a later clause ({' '.join(rest[:3])!r})"
        if rest[:1] and rest[0] in lx.GATE_FRAME_REPORTING_VERBS and rest[0] not in (
                "say", "tell", "ask", "like", "remember", "recall") and rest[1:2] and (
                rest[1] in lx.DETERMINERS or rest[1] in lx.SUBJECT_PRONOUNS
                or rest[1] in lx.GATE_TITLES or rest[1].isalpha()):
            return f"reported speech (a tag '{' '.join(rest[:2])}')"  # "..., said the porter"
        j = next((j for j, x in enumerate(rest) if (
            x in lx.GATE_FRAME_REPORTING_VERBS and x not in (
                "like", "remember", "recall", "tell", "ask", "say", "shout", "yell"))
            or x == "says" or (x == "say" and j and rest[j - 1] in lx.MODALS)), None)
        if j is not None and 0 < j <= 5 and all(
                x in lx.DETERMINERS or x in lx.SUBJECT_PRONOUNS or x in lx.GATE_TITLES
                or x in lx.MODALS or x in ("have", "has", "had", "also", "always", "what")
                or (x.isalpha() and x not in lx.KNOWN_LEMMAS and x not in lx.COPULA
                    and not _negator(x)) for x in rest[:j]) \
                and rest[j] != "says" and rest[0] not in ("you", "u"):
            return f"reported speech (a tag '{' '.join(rest[:j + 1])}')"
        # "..., or you may not": the permission taken back at once
        if rest[:1] in (["or"], ["but"]) and any(
                x.endswith("n't") or x == "not" for x in rest[1:5]) and not any(
                x in lx.DETERMINERS for x in rest[1:6]):
            return f"taken back ({' '.join(rest[:5])!r})"
    return None


def _sentences_after(text: str, e: int) -> list[tuple[int, int]]:
    """The sentences that start at or after ``e``."""
    return [(a, b) for a, b in sentences(text) if a >= e]


def _not_now(text: str, s: int, e: int, cue_at: int | None = None) -> str | None:
    """A time or occasion the robot cannot check in the cue's sentence ("Go through the
    curtain tomorrow", "On Monday, cross the rug", "In an emergency, ..."), or a challenge
    ("if you dare"), or a hedge ("as far as I know", "in my opinion")."""
    ws = [lx.INFORMAL.get(w.text, w.text) for w in words_of(text[s:e])]
    ph = _has_phrase(ws, lx.GATE_FRAME_NOT_NOW)
    if ph is not None:
        return f"not now ({' '.join(ph)!r})"
    ph = _has_phrase(ws, lx.GATE_FRAME_HEDGES)
    if ph is not None:
        return f"a hedge ({' '.join(ph)!r})"
    ph = _has_phrase(ws, lx.GATE_FRAME_CONDITIONS)
    if ph is not None and _has_phrase(ws, lx.GATE_FRAME_CONCESSIVES) is None:
        return f"a condition ({' '.join(ph)!r})"
    # a permission restricted to other people: "porters only", "for staff (only)", in the
    # cue's own part of the sentence (not "..., that's staff only, but you may go through")
    cut = [k for k, w in enumerate(ws) if w in ("but", "whereas", "however")]
    at = len(words_of(text[s:cue_at])) if cue_at is not None else 0
    lo = max((k for k in cut if k < at), default=-1) + 1
    hi = min((k for k in cut if k >= at), default=len(ws))
    part = ws[lo:hi]
    for k, w in enumerate(part[:-1]):
        if k and part[k - 1] in lx.LABEL_PARTICIPLES:
            continue  # "the flap marked staff only": the name's label
        if (w in lx.GATE_FRAME_OTHER_PEOPLE and part[k + 1] == "only") or (
                w == "for" and part[k + 1] in lx.GATE_FRAME_OTHER_PEOPLE):
            return f"restricted to others ({w!r} {part[k + 1]!r})"
    return None


def _narrative(ws: Sequence[Word], k0: int) -> str | None:
    """A narrative: the sentence opens with a person as subject and a verb of action ("So I
    come in, go through the curtain, and trip ...", "We walk in, push through the strip door
    ..."), and the cue's clause, joined to it with no subject of its own, shares that subject."""
    if k0 < 2:
        return None
    first = _expand([w.text for w in ws[:k0]])
    while first and (first[0] in lx.GATE_FRAME_LEAD_WORDS or first[0] in lx.INTERJECTIONS):
        first.pop(0)
    if len(first) < 2 or first[0] not in ("i", "we", "he", "she", "they"):
        return None
    k = 1
    while k < len(first) and (first[k] in lx.ADVERBS or first[k].endswith("ly")):
        k += 1
    verb = first[k] if k < len(first) else ""
    if not verb or verb in lx.MODALS or verb in lx.COPULA or verb in lx.AUXILIARIES \
            or verb in lx.GATE_FRAME_COMMENT_VERBS or _negator(verb) \
            or verb in lx.GATE_FRAME_BOUNDARIES:
        return None
    if lx.lemma(verb) in lx.KNOWN_LEMMAS or lx.lemma(verb) in lx.MOTION_VERBS:
        return f"a narrative ({first[0]!r} {verb!r} ...)"
    return None


def _vocative(text: str, ws: Sequence[Word], k0: int, s: int) -> str | None:
    """The imperative is addressed to someone else: its sentence opens with a person's name
    or a person noun and a comma ("Dave, go through ...", "Nurse, push through ..."), no
    word that could be the robot ("robot", "buddy") or a greeting."""
    if k0 < 2 or ws[k0 - 1].text != "," or k0 - 1 > 3:
        return None
    voc = ws[:k0 - 1]
    if any(w.text in lx.GATE_FRAME_LEAD_WORDS or w.text in lx.GATE_FRAME_NOT_VOCATIVES
           or w.text in lx.INTERJECTIONS or w.text in lx.FILLERS or w.text.endswith("ly")
           for w in voc):
        return None
    person = [w for w in voc if w.text in lx.AGENT_NOUNS or w.text in lx.GATE_TITLES
              or w.text in lx.LIVING_NOUNS or (
                  text[s + w.start:s + w.start + 1].isupper() and w.text.isalpha()
                  and w.text not in lx.KNOWN_LEMMAS and w.text not in lx.DETERMINERS
                  and w.text not in lx.SUBJECT_PRONOUNS)]
    if person and len(person) == len(voc) - sum(w.text in lx.DETERMINERS for w in voc):
        return f"addressed to {' '.join(w.text for w in voc)!r}"
    return None


def _fragment_fault(text: str, lm: Landmark, span: tuple[int, int], after: int) -> str | None:
    """The name stands in a later clause than its cue, as a verbless fragment (an apposition
    or list item: "go through the curtain, the green one", "..., then the door"): that
    fragment must open with a comma, "and", "or" or "then" (not "but", "not", "except": an
    exception), hold only determiners, modifiers and fillers before the name, with a
    determiner unless the name is plural, and no article right after it ("a void the box":
    "void" is a verb)."""
    ws = words_of(text[after:span[0]])
    k = max((k for k, w in enumerate(ws) if w.text in lx.GATE_FRAME_BOUNDARIES
             or w.text in lx.GATE_EXCLUDERS), default=-1)
    if k < 0:
        return None
    opener = ws[k].text
    frag = [lx.INFORMAL.get(w.text, w.text) for w in ws[k + 1:]]
    if opener not in (",", "and", "or", "then", ";", "-", "\u2014", "(", ":") and not (
            opener == "but" and frag[:1] in (["only"], ["just"])):
        return f"the name after {opener!r}"  # "any curtain but the red one": an exception
    # a correction's own words ("..., I mean the red one", "or rather the striped one"):
    # the correction check reads them
    frag = [w for w in frag if w not in lx.GATE_FRAME_CORRECTION_WORDS]
    if any(w in lx.GATE_FRAME_REPORTING_VERBS or w in lx.SPEECH_VERBS
           for w in lm.name.lower().split()):
        return "a reporting verb inside the name"  # "the porter reckons"
    bad = next((w for w in frag if not (
        w in lx.DETERMINERS or w in lx.GATE_FRAME_LEAD_WORDS or w in lx.COMMON_ADJECTIVES
        or w in lx.COLOUR_WORDS or w in lx.SIZE_WORDS or w in lx.MATERIAL_WORDS
        or w in lx.QUANTIFIERS or w in ("one", "ones", "of", "then", "also") or w in lx.FILLERS
        or w in lx.TRAVERSE_PREPS
        or w.endswith("'s"))), None)
    if bad is not None:
        return f"{bad!r} before the name in its own clause"
    if not _plural(lm.name) and not any(w in lx.DETERMINERS or w.endswith("'s")
                                        for w in frag):
        return "a singular name without a determiner in its own clause"
    nxt = _expand([w.text for w in words_of(text[span[1]:span[1] + 20])][:1])[:1]
    if nxt and nxt[0] in lx.GATE_ARTICLES:
        return f"an article {nxt[0]!r} right after the name"
    if nxt and not (nxt[0] in lx.GATE_FRAME_BOUNDARIES or nxt[0] in lx.PREPOSITIONS
                    or nxt[0] in lx.TRAVERSE_PREPS or nxt[0] in lx.GATE_FRAME_LEAD_WORDS
                    or nxt[0] in lx.POSTMODIFIER_PREPS or nxt[0] in lx.PARTICLES
                    or nxt[0] in lx.GATE_FRAME_CORRECTION_WORDS or nxt[0] in lx.FILLERS
                    or nxt[0] in lx.RELATIVE_PRONOUNS or nxt[0].isdigit()
                    or nxt[0] in ("as", "to", "into", "for", "there", "here", "not", "please")):
        return f"a fragment that does not end at its name ({nxt[0]!r})"  # "the alarm goes"
    return None


def _clause_lead(lead: list[str], w0: str, text: str, lm: Landmark, start: int,
                 sents: list[tuple[int, int]]) -> str | None:
    """The lead of a cue whose name is outside its clause (a pronoun, an implicit object, a
    topic) or after it: a whitelisted lead, a pronoun and copula before a predicate
    adjective ("it is traversable"), or a predicate of permission after the name and a
    relative or apposition between commas ("the rug, which is fine to go over", "the dog
    bed, the grey one, is fine to go over")."""
    assert lm.span is not None
    if _lead_ok(lead) is None:
        return None
    if (w0 in lx.TRAVERSE_ADJECTIVES or w0 in lx.EASE_ADJECTIVES or w0 == "the") and any(
            lead == list(pc) for pc in lx.GATE_FRAME_PRONOUN_COPULAS):
        return None
    cue_text = (lm.cue or "").lower().split(" (")[0]
    if lead in (["it"], ["that"], ["this"], ["they"], ["those"], ["that", "one"]) and (
            cue_text.split()[:1] in (["'s"], ["is"], ["are"], ["'re"])) and any(
            w in lx.GATE_FRAME_PREDICATE_WORDS or w in lx.TRAVERSE_ADJECTIVES
            for w in cue_text.split()):
        return None  # "it's no obstacle", "it is traversable"
    rel = lead[1:] if lead[:1] == ["which"] else lead
    if lm.span[1] <= start and _predicate_ok(rel, w0) is None and (rel or lead[:1]):
        between = [w.text for w in words_of(text[lm.span[1]:start])]
        s0, _ = _sentence_of(sents, lm.span[0])
        # the name's own location phrase or the "one" of its apposition before the comma
        c = between.index(",") if "," in between else -1
        own = between[:c] if c >= 0 else []
        own_ok = not own or own in (["one"], ["ones"]) or (
            own[0] in lx.POSTMODIFIER_PREPS and not any(_verbish(x) for x in own))
        tail = between[c + 1:] if c >= 0 else []
        # "the dog bed, the grey one, is fine to go over": the name's own clause is an
        # apposition and the comma clause after it its predicate
        own_clause = [w.text for w in words_of(text[s0:lm.span[0]])]
        cut = max((k + 1 for k, w in enumerate(own_clause) if w in lx.GATE_FRAME_BOUNDARIES),
                  default=0)
        apposition = between == [","] and lead[:1] != ["which"] and cut > 0 and _before_name(
            _expand(own_clause[cut:]), rel, text, sents, _sentence_of(sents, lm.span[0])) is None
        if s0 <= start and c >= 0 and own_ok and apposition:
            return None
        if s0 <= start and c >= 0 and own_ok and (
                (lead[:1] == ["which"] and not tail) or (
                    tail[:1] in (["which"], ["the"], ["that"]) and not any(
                        _verbish(x) and x not in ("which", "that") for x in tail[1:]))):
            return None
    bad = _lead_ok(lead)
    return f"{bad!r} governs the cue"


def _before_name(before: list[str], after: list[str], text: str,
                 sents: list[tuple[int, int]], sent: tuple[int, int]) -> str | None:
    """The words before a subject name in its clause: determiners, modifiers and lead words;
    an introducer before a reduced relative ("there's a mat you can drive over"); a cleft
    ("it's the pink drape (that) you go through"); a question's copula answered at once ("is
    the mat okay to go over? Yes, ...")."""
    b = list(before)
    intro = next((ph for ph in lx.GATE_FRAME_INTRODUCERS
                  for k in range(len(b)) if tuple(b[k:k + len(ph)]) == ph), None)
    if intro is not None:
        k = next(k for k in range(len(b)) if tuple(b[k:k + len(intro)]) == intro)
        if _lead_ok(b[:k]) is None and (after[:1] == ["you"] or after[:2] == ["that", "you"]):
            b = b[k + len(intro):]
    elif b[:3] in (["it", "is", "the"], ["it", "is", "a"]) and (
            after[:1] == ["you"] or after[:2] == ["that", "you"]):
        b = b[2:]
    elif b[:1] in (["is"], ["are"]) and _answered(text, sents, sent):
        b = b[1:]
    elif b[:1] in [[v] for v in lx.GATE_FRAME_RELAY_VERBS]:
        b = b[1 + (b[1:2] == ["that"]):]  # "Mr Jones, the caretaker, says the mat is fine"
    elif len(b) >= 3 and b[0] in ("it", "that", "this", "they") and b[1] in lx.COPULA and (
            after[:1] == ["you"]):
        # "it is next to the drape you can push through": the name inside a location phrase,
        # the reduced relative its own
        k = 2
        while k < len(b) and (b[k] in lx.NEXT_TO_WORDS or b[k] in lx.POSTMODIFIER_PREPS
                              or b[k] == "to"):
            k += 1
        if k > 2:
            b = b[k:]
    bad = next((w for w in b if not (
        w in lx.DETERMINERS or w in lx.GATE_FRAME_LEAD_WORDS or w in lx.QUANTIFIERS
        or w in lx.COMMON_ADJECTIVES or w.endswith("'s") or w == "of")), None)
    return None if bad is None else f"{bad!r} before the name"


def _predicate_ok(ws: Sequence[str], w0: str = "") -> str | None:
    """None when the words between a subject name and its cue are a predicate of permission
    (after an optional location phrase or posture participle of the name): "is fine to",
    "are safe for you to", "is soft enough to", "can be", "is meant (for you) to (be)",
    "you may", "is" before "the way through"; else why not."""
    k = 0
    # a coordinated subject ("the grass and the shower curtain is fine to go through"): the
    # list's other names, joined by "and" (never "or": a choice), with no verb, negation,
    # pronoun or speech of their own, before the predicate
    j = next((j for j, w in enumerate(ws) if w in lx.COPULA or w in lx.MODALS), None)
    if j and "and" in ws[:j] and (ws[0] in ("and", ",") or ws[0] in lx.DETERMINERS) and not any(
            _verbish(x) or _negator(x) or x in lx.SUBJECT_PRONOUNS or x in lx.SPEECH_VERBS
            or x in lx.TRAVERSE_PREPS or x == "or" for x in ws[:j] if x not in ("and", ",")):
        k = j
    if ws[:1] == ["that"] and ws[1:2] == ["you"]:
        k = 1  # a cleft's "that": "it's the pink drape that you go through"
    # a relative clause that describes the name in the present ("the sheet that covers the
    # sofa", "the mat that the dog sleeps on"): no speech, modal, negation or traversal of its
    # own, then the predicate
    if ws[:1] in (["that"], ["which"]) and ws[1:2] != ["you"]:
        j = next((j for j in range(2, min(len(ws), 9)) if ws[j] in lx.COPULA
                  or ws[j] in lx.MODALS), None)
        body = list(ws[1:j]) if j is not None else []
        if j is not None and body and not any(
                x in lx.SPEECH_VERBS or x in lx.GATE_FRAME_REPORTING_VERBS or x in lx.MODALS
                or _negator(x) or x in lx.TRAVERSE_PREPS or x in lx.IRREGULAR_PAST
                or x in lx.GATE_PAST_MOTION or x.endswith("ed") or x in lx.SUBJECT_PRONOUNS
                for x in body):
            k = j
    # an object relative that only describes the name ("the streamers the children made"):
    # a determiner, a noun or two, a past verb that is no speech or motion verb, a time word
    if ws[:1] in (["the"], ["a"], ["my"], ["our"]):
        j = next((j for j in range(2, min(len(ws), 5)) if (
            ws[j].endswith("ed") or ws[j] in lx.IRREGULAR_PAST
            or ws[j] in lx.IRREGULAR_PARTICIPLES)), None)
        if j is not None and ws[j] not in lx.SPEECH_VERBS and not (
                j + 1 < len(ws) and ws[j + 1] in lx.TRAVERSE_PREPS) and not any(
                _verbish(x) for x in ws[1:j]):
            k = j + 1
            while k < len(ws) and ws[k] in ("yesterday", "today", "earlier", "last", "night",
                                             "this", "morning", "week"):
                k += 1
    # the name's own location phrase ("the mat in front of the sink is fine to ..."), or a
    # posture participle with one ("the hosepipe coiled on the patio", "hanging down")
    first = ws[k] if k < len(ws) else ""
    ws = [w for j, w in enumerate(ws) if not (w == "made" and ws[j + 1:j + 2] == ["of"])]
    first = ws[k] if k < len(ws) else ""
    participle = (first.endswith(("ing", "ed")) or first in lx.IRREGULAR_PARTICIPLES) \
        and first not in lx.PASSIVE_TRAVERSE and k + 1 < len(ws) and (
            ws[k + 1] in lx.POSTMODIFIER_PREPS or ws[k + 1] in lx.PARTICLES
            or ws[k + 1] in lx.PREPOSITIONS)
    if first in lx.POSTMODIFIER_PREPS or first in lx.LOCATING_PREPS or participle or first in (
            "to", "into", "across", "over", "under", "through", "close", "just", "right",
            "next", "up", "down", "round", "outside", "inside"):
        k += 1
        while k < len(ws) and not (ws[k] in lx.COPULA or ws[k] in lx.MODALS
                                   or ws[k] in ("you", "u")):
            w = ws[k]
            nxt = ws[k + 1] if k + 1 < len(ws) else ""
            modifier = w.endswith("ing") and ((bool(nxt) and not (
                nxt in lx.PREPOSITIONS or nxt in lx.DETERMINERS or nxt in lx.COPULA
                or nxt in lx.MODALS)) or ws[k - 1] in lx.DETERMINERS)
            # "the changing room", "the loading door", "the racking": no participle
            if not modifier and (_verbish(w) or is_participle(w)) and w not in lx.PARTICLES \
                    and w not in lx.SIDE_WORDS and w not in ("left", "right"):
                return f"{w!r} in the name's location phrase"
            k += 1
    rest = list(ws[k:])
    r = [w for w in rest if w not in lx.GATE_FRAME_PREDICATE_ADVERBS]
    if not r:
        return None  # "the weeds are traversable": the cue is the predicate
    if r[0] in ("was", "were", "been"):
        return f"a past predicate ({r[0]!r})"
    if r[0] in lx.COPULA:
        p = r[1:]
        if not p and (w0 in lx.TRAVERSE_ADJECTIVES or w0 in lx.EASE_ADJECTIVES
                      or w0 in ("the", "allowed", "permitted")):
            return None  # "is passable", "is the way through", "is allowed through"
        if p and p[0] in lx.GATE_FRAME_PERMISSION_ADJECTIVES | lx.EASE_ADJECTIVES and p[1:] in (
                ["to"], ["for", "you", "to"], ["for", "the", "robot", "to"], ["to", "be"],
                ["enough", "to"], ["enough", "for", "you", "to"]):
            return None
        q = p[1:] if p[:1] == ["what"] else p[2 + (p[2:3] == ["that"]):] \
            if p[:1] == ["the"] and p[1:2] in (["one"], ["bit"], ["part"]) else []
        if q[:1] in (["you"], ["u"]) and _lead_ok(q) is None:
            return None  # a pseudo-cleft: "is what you can drive over", "is the one you ..."
        if p and p[0] in lx.GATE_FRAME_PASSIVE_LEADS and (
                p[1:] in (["to", "be"], ["to"], ["for", "you", "to"])
                or (p[1:2] == ["for"] and p[-1:] == ["to"] and len(p) <= 5
                    and not any(_verbish(x) for x in p[2:-1]))):
            return None
        return f"the predicate {' '.join(r)!r}"
    if r[0] in lx.MODALS and r[1:] == ["be"]:
        return None  # "can be walked through"
    if r[0] in lx.GATE_FRAME_PERMISSION_ADJECTIVES and r[1:] in (["to"], ["for", "you", "to"]):
        return None  # "is the foam mat okay to cross? Yes, ...": the copula came first
    if _lead_ok(r) is None and r[0] in ("you", "u", "the", "robot", "your"):
        return None  # "the welcome mat at the lift you may cross"
    return f"the predicate {' '.join(r)!r}"


def _split_cue(text: str, lm: Landmark, sents: list[tuple[int, int]]) -> tuple[int, int] | None:
    """A cue whose verb and preposition stand apart ("go past the desk then through the
    drape", "push on through them", "deliver the tray to room 12 through the curtain"): the
    preposition before the name (or before a pronoun or the clause's end), when the verb
    stands earlier in its sentence with nothing between that could govern a clause of its
    own (a subject, a subordinator, a relative, a modal or copula) and the verb's lead is
    whitelisted; the preposition's position is returned."""
    assert lm.span is not None
    cw = (lm.cue or "").lower().split(" (")[0].split()
    if len(cw) < 2:
        return None
    verb, prep = lx.INFORMAL.get(cw[0], cw[0]), lx.INFORMAL.get(cw[-1], cw[-1])
    best: tuple[int, int] | None = None
    for s, e in sents:
        ws = words_of(text[s:e])
        for pk, pw in enumerate(ws):
            if lx.INFORMAL.get(pw.text, pw.text) != prep:
                continue
            nxt = [w.text for w in ws[pk + 1:]]
            while nxt and nxt[0] in lx.GATE_DIRECT_FILLERS - {","}:
                nxt.pop(0)
            at_name = s + ws[pk].end <= lm.span[0] and all(
                w.text in lx.GATE_DIRECT_FILLERS for w in words_of(
                    text[s + ws[pk].end:lm.span[0]]))
            if not (at_name or not nxt or nxt[0] in lx.GATE_SINGULAR_PRONOUNS
                    | lx.GATE_PLURAL_PRONOUNS or nxt[0] in lx.GATE_FRAME_BOUNDARIES):
                continue
            vk = next((k for k in range(pk - 1, -1, -1) if ws[k].text == verb), None)
            if vk is None:
                continue
            between = [w.text for w in ws[vk + 1:pk]]
            if verb in lx.PATH_NOUNS:
                # a path predicate: "(the) route is over the rubber ramp"
                if between in (["is"], ["'s"]) and all(
                        w.text in lx.DETERMINERS or w.text in lx.GATE_FRAME_LEAD_WORDS
                        for w in ws[:vk]):
                    cand = (s + ws[pk].start, s + ws[pk].end)
                    if best is None or abs(cand[0] - lm.span[0]) < abs(best[0] - lm.span[0]):
                        best = cand
                continue
            if any((w in lx.SUBJECT_PRONOUNS or w in lx.RELATIVE_PRONOUNS
                    or w in lx.SUBORDINATORS or w in lx.MODALS or w in lx.COPULA
                    or w in lx.AUXILIARIES or _negator(w) or w.endswith("'s")
                    or w in ("'", '"')) and not (w == "that" and m and between[m - 1] in (
                        "of", "all", "past", "round", "around"))  # "go around all of that and"
                   for m, w in enumerate(between)):
                continue
            lead = _expand([w.text for w in ws[:vk]])
            k0 = max((k + 1 for k, w in enumerate(lead) if w in lx.GATE_FRAME_BOUNDARIES),
                     default=0)
            if _lead_ok(lead[k0:]) is not None or _cue_form(verb, lead[k0:]) is not None:
                continue
            cand = (s + ws[pk].start, s + ws[pk].end)
            if best is None or abs(cand[0] - lm.span[0]) < abs(best[0] - lm.span[0]):
                best = cand
    return best


def _compound_frame(text: str, lm: Landmark, sents: list[tuple[int, int]]) -> str | None:
    """A compound cue "... is fine" ("The blue one is fine.", "crossing them is okay",
    "through it is a piece of cake"): its predicate of permission must follow the name (or
    its pronoun or "one") in the name's sentence, and every word from the clause's start to
    the predicate must be a determiner, modifier, preposition, gerund of motion, pronoun or
    lead word: no subject, subordinator, modal or verb of another clause."""
    assert lm.span is not None and lm.cue is not None
    pred = lm.cue.lower().split(" ... ")[-1].split()
    if not any(w in lx.GATE_FRAME_PREDICATE_WORDS for w in pred) and pred not in (
            ["can"], ["can", "be"], ["may"], ["may", "be"]):  # "..., the curtain can be."
        return f"no predicate of permission in {' '.join(pred)!r}"
    low = text.lower().replace("\u2019", "'")
    s, e = _sentence_of(sents, lm.span[0])
    at = low.find(" ".join(pred), lm.span[0], e)
    if at < 0:
        # the contrast of a negated traversal: "The blue one is fine." in a later sentence
        for s2, e2 in sents:
            if s2 > lm.span[0]:
                at = low.find(" ".join(pred), s2, e2)
                if at >= 0:
                    s = s2
                    break
        if at < 0:
            return "its predicate is not in the text"
    ws = words_of(text[s:at])
    k0 = max((k + 1 for k, w in enumerate(ws) if w.text in lx.GATE_FRAME_BOUNDARIES and not (
        lm.span[0] <= s + w.start < lm.span[1])), default=0)
    # the name's own location phrase ("the felt runner along the gallery is fine"): a
    # preposition right after the name, then only determiners and the words of a noun
    tail = [w for w in ws if s + w.start >= lm.span[1]]
    tt = [lx.INFORMAL.get(w.text, w.text) for w in tail]
    located = bool(tt) and tt[0] in lx.POSTMODIFIER_PREPS | lx.LOCATING_PREPS and len(tt) <= 6 \
        and not any(_verbish(t) or _negator(t) or t in lx.COPULA or t in lx.MODALS
                    or t in lx.PRONOUNS_OTHER or t in lx.CONJUNCTIONS or t in ("'", '"')
                    or not re.fullmatch(r"[a-z][a-z'-]*", t) for t in tt[1:])
    for w in ws[k0:]:
        t = lx.INFORMAL.get(w.text, w.text)
        if lm.span[0] <= s + w.start < lm.span[1] or (located and s + w.start >= lm.span[1]):
            continue
        if t in lx.DETERMINERS or t in lx.GATE_FRAME_LEAD_WORDS or t in lx.PREPOSITIONS \
                or t in lx.TRAVERSE_PREPS or t in lx.COMMON_ADJECTIVES or t in lx.COLOUR_WORDS \
                or t in lx.SIZE_WORDS or t in lx.MATERIAL_WORDS or t in ("one", "ones") \
                or t in lx.GATE_SINGULAR_PRONOUNS or t in lx.GATE_PLURAL_PRONOUNS - {"they"} \
                or (t.endswith("ing") and lx.lemma(t) in lx.MOTION_VERBS | {"cross", "traverse"}):
            continue
        if t.endswith("'s") and t[:-2] and (s + w.start) < lm.span[1] + 3:
            continue
        return f"{t!r} before its predicate"
    return None
