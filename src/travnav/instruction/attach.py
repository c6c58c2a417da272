"""Stage 4 of the rules backend: cue attachment, one left-to-right pass over the tokens.

``Attachment`` keeps a clause state (``_Clause``: the cue's :class:`~.roles.Mode`, its
negation, the clause's subjects) and gives each noun phrase (from :mod:`.chunker`) a
:class:`~.roles.Role`; negation questions go to :mod:`.negation`. The pipeline and the safety
rules are described in :mod:`travnav.instruction.rules`; the merging that follows is
:mod:`.merge`. Reading guide, in the order ``step`` tries things: hard punctuation (a new
sentence), idioms and lifted cautions, participle/relative/location phrases
(``inside_modifier``), corrections and exclusions, commas and conjunctions
(``soft_boundary``: coordination or a new clause), predicates after a subject
(``predicate``), cue phrases (``match_cue``), prepositions (``preposition``), pronouns
(``pronoun``) and noun phrases (``noun_phrase`` -> ``governed``). A cue left without an
object is resolved to the topic in ``end_clause``.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from travnav.instruction import lexicon as lx
from travnav.instruction import negation as neg
from travnav.instruction.chunker import (
    NounPhrase,
    chunk_at,
    is_content,
    is_participle,
    placeholder_named,
)
from travnav.instruction.matching import singular
from travnav.instruction.roles import LANDMARK_MODES, Mode, Role
from travnav.instruction.segment import Token
from travnav.instruction.types import Landmark, ParseResult

_HARD = lx.HARD_PUNCT
_SOFT_PUNCT = lx.SOFT_PUNCT
_COORD_WORDS = lx.COORD_WORDS
_COPULA = lx.COPULA
_NEG_COPULA = lx.NEG_COPULA
_PREP_SKIP_ADVERBS = lx.PREP_SKIP_ADVERBS


@dataclass
class _Mention:
    name: str
    head: str
    modifiers: tuple[str, ...]
    span: tuple[int, int]
    role: Role
    inner: bool = False  # inside a participle/relative/location phrase: never a topic
    carried: tuple[str, ...] | None = None  # modifiers "the X one" takes over (None: all)
    describes: bool = False  # inside a participle/relative clause about another noun
    via: str | None = None  # the pronoun that referred to it here ("them"), for --explain
    existential: bool = False  # introduced by "there is": no predicate says what it is
    refines: str | None = None  # the antecedent name "the X one" made more specific
    indefinite: bool = False  # introduced with "a"/"an": "the X" later may refer back to it


@dataclass
class _Entry:
    name: str
    traversable: bool
    cue: str | None
    span: tuple[int, int]
    stamp: int  # index of the statement that last set it
    weak: bool = False  # set by a weak caution ("pass X carefully") an explicit statement
    clause: str = ""  # the clause that decided it (for --explain)


@dataclass
class _Clause:
    mode: Mode | None = None
    neg: bool = False
    cue: str | None = None
    motion: str | None = None  # lemma of the clause's motion verb
    motion_text: str | None = None
    motion_neg: bool = False
    motion_at: int = -1
    cue_has_object: bool = False
    coord_ok: bool = False
    subjects: list[_Mention] = field(default_factory=list)
    mentions: list[_Mention] = field(default_factory=list)
    has_verb: bool = False
    start: int = 0  # token index where the clause starts
    cue_at: int = -1  # token index of the cue's first word
    neg_signal: bool = False  # a negator (not cancelled) occurs in the clause
    carry_neg: bool = False  # a verb-less negation before a comma carries into this clause
    forced_neg: bool = False  # a clause negator: nothing in this clause is traversable
    neg_verb: str | None = None  # a negated verb that is no cue: "do not ram (the door)"
    neg_verb_at: int = -1
    pred_adj: str | None = None  # "the hedge is [too] thick (to go through)"
    pred_too: bool = False  # the predicate adjective is negated or has "too"
    predicated: bool = False  # a subject already had its predicate ("it is next to ...")
    modifier_of: _Mention | None = None  # inside a participle/relative clause modifying it
    postmod_of: _Mention | None = None  # inside a location phrase after it ("X near Y")
    optional: bool = False  # "no need to", "don't have to": an avoid cue states nothing
    from_exclusion: bool = False  # the cue is an exclusion ("not the Y")
    contrast: bool = False  # the clause starts with "but", "though"


def _contrastable(word: str) -> bool:
    """An attribute "the X one" replaces rather than keeps: a colour, size, side or state,
    also inside a compound ("left-hand", "dark-blue", "near-side")."""
    w = word.lower()
    return w in lx.ELLIPTICAL_ADJECTIVES or w in lx.COMMON_ADJECTIVES or any(
        part in lx.ELLIPTICAL_ADJECTIVES for part in w.split("-"))


class Attachment:
    """State of one parse: ``run()`` reads the tokens and returns the landmarks before
    merging, and the goal."""

    def __init__(self, text: str, tokens: list[Token]) -> None:
        self.text = text
        self.toks: list[Token] = tokens
        self.entries: dict[str, _Entry] = {}
        self.mentions: list[_Mention] = []
        self.goal: str | None = None
        self.stamp = 0
        self.last_correction = -1
        self.last_group: list[str] = []  # entry keys set by the latest cue
        self.last_group_mode: tuple[Mode, bool, str | None] | None = None
        self.inherit: tuple[Mode, bool, str | None] | None = None
        self.exclude_cue: str | None = None
        self.pending_caution: str | None = None
        self.sentence_content = False  # an earlier clause of this sentence said something
        self.pos = 0  # token being processed
        self.c = _Clause()
        self.sent_subjects: list[_Mention] = []  # topics of the sentence so far
        self.sent_first_mention = 0  # index in self.mentions where the sentence starts
        self.skip: tuple[int, int] | None = None  # tokens already read ("a wide berth")
        self.last_np_end = -2  # token index where the latest noun phrase/pronoun ended
        self.fragment_cued = False  # the latest statement was a bare fragment's
        self.trav_cue: tuple[str | None, bool, set[str]] | None = None  # latest traversal
        self.clauses: dict[str, str] = {}

    # ----------------------------------------------------------------- helpers
    def norm(self, i: int) -> str:
        return self.toks[i].norm if 0 <= i < len(self.toks) else ""

    def span_text(self, a: int, b: int) -> str:
        """Original text of tokens a..b inclusive."""
        return self.text[self.toks[a].start:self.toks[b].end]

    def starts_np(self, i: int) -> bool:
        """Whether a noun phrase (or a reference pronoun) starts at token i."""
        n = self.norm(i)
        if not n:
            return False
        if n in lx.DETERMINERS or n in lx.PRONOUNS_REF or n.isdigit() or n in lx.QUANTIFIERS:
            return True
        return is_content(self.toks[i]) and lx.lemma(n) not in lx.KNOWN_LEMMAS and \
            n not in lx.CAREFUL_WORDS and n not in lx.CORRECTION_STARTS

    def negated_before(self, i: int) -> bool:
        """Whether the cue at token i is negated: :func:`negation.cue_negated`."""
        return neg.cue_negated(self.norm, i, clause_negated=self.c.carry_neg or
                               self.c.forced_neg, next_is_punct=self.is_punct,
                               start=self.c.start)

    def is_punct(self, i: int) -> bool:
        return 0 <= i < len(self.toks) and self.toks[i].is_punct

    def new_clause(self, soft: bool = False, start: int = 0) -> None:
        """End the clause. A clause that only negates retracts the latest statement
        ("Go through the hedge? Absolutely not.", "..., or don't, ..."), except a leading one
        before a comma ("Never, ever go ..."), whose negation carries into the next clause."""
        self.end_clause()
        old = self.c
        bare = old.neg_signal and not old.has_verb and old.mode in (None, Mode.LOC) and \
            not old.mentions and not old.subjects
        # a carried negation survives a parenthetical without a cue ("Do not, whatever
        # happens, cross ..."); erring towards negation is the safe side
        pending = bare or (old.carry_neg and old.mode in (None, Mode.LOC))
        if bare and (not soft or self.sentence_content):
            self.retract_last()
        if old.mentions or old.subjects or old.mode in LANDMARK_MODES:
            self.sentence_content = True
        if not soft:
            self.sentence_content = False
            if self.norm(start - 1) != ":":  # "Curtains: go through." keeps its topic
                self.sent_subjects = []
                self.sent_first_mention = len(self.mentions)
        self.c = _Clause(start=start)
        self.c.carry_neg = soft and pending

    def retract_last(self) -> None:
        """The latest statement is taken back: its landmarks become untraversable."""
        for key in self.last_group:
            e = self.entries[key]
            if e.traversable:
                e.traversable = False
                e.cue = f"{e.cue} (retracted)" if e.cue else "retracted"
        self.inherit = None

    def end_clause(self) -> None:
        """A cue left without an object (an implicit object) applies to the topic: the
        clause's subject ("X can be crossed", "the tinsel curtain you can drive through"), else
        the sentence's ("X can be pushed aside, so just go through")."""
        c = self.c
        if c.mode not in LANDMARK_MODES or c.cue_has_object or c.mode is None:
            return
        head = self.reduced_relative_head()
        topics = [head] if head is not None else self.topics()
        if not topics:
            return
        # "X is soft enough to drive through" yes; "X is too thick / impossible to ..." no
        ok = c.pred_adj is None or (c.pred_adj in lx.EASE_ADJECTIVES and not c.pred_too)
        if c.mode == Mode.AVOID and self.caution_lifted():
            return  # "no need to go around", "don't go around it": nothing stated
        self.begin_group((c.mode, c.neg, c.cue))
        for m in topics:
            self.assign(m, c.mode == Mode.TRAVERSE and not c.neg and ok and not c.optional,
                        c.cue, explicit=bool(c.subjects))

    def reduced_relative_head(self) -> _Mention | None:
        """'it is next to the curtain you can go through': after a subject and its predicate,
        "NOUN you can CUE" is a relative clause on that noun, which is the cue's object."""
        c = self.c
        if not c.predicated or c.cue_at < 1:
            return None
        k = c.cue_at - 1
        while k > 0 and (self.norm(k) in lx.AUXILIARIES or self.norm(k) in lx.ADVERBS):
            k -= 1
        if self.norm(k) not in ("you", "we", "they", "i") or k == 0:
            return None
        end = self.toks[k - 1].end
        return next((m for m in reversed(c.mentions) if m.span[1] == end), None)

    def caution_lifted(self) -> bool:
        """The clause's avoid cue is lifted, not stated: "no need to avoid", "you don't have
        to go around", "don't go around the curtain" (a negated caution verb). A negated harm
        verb ("don't hit", "don't bump into") is a caution, not a lifted one."""
        c = self.c
        if c.optional:
            return True
        if not c.neg or not c.cue or c.forced_neg:
            return False
        words = [w for w in c.cue.lower().split()
                 if w not in lx.NEGATORS and w not in lx.AUXILIARIES and w not in ("no", "do")]
        return bool(words) and lx.lemma(words[0]) in lx.LIFTABLE_AVOID and \
            words[-1] not in lx.LIFTABLE_AVOID_LAST_BLOCKERS

    def topics(self) -> list[_Mention]:
        """The topic an implicit object refers to: the clause's subjects when the last
        mention of the clause that is no location is one of them, else the sentence's."""
        c = self.c
        outer = [m for m in c.mentions if not m.inner and m.role != Role.LOC]
        if c.subjects and outer and outer[-1] in c.subjects:
            return list(c.subjects)
        if not c.mentions or all(m.inner for m in c.mentions):
            topic = [m for m in self.sent_subjects if m.role == Role.SUBJECT][-1:]
            if topic and c.mode == Mode.TRAVERSE and not c.neg and \
                    not self.clear_topic(topic[0]):
                return []  # "there's a chair by the curtain, go through": which one?
            return topic
        return []

    def clear_topic(self, topic: _Mention) -> bool:
        """Whether an implicit traversal object can safely be the sentence topic: the topic
        was already stated traversable ("X can be pushed aside, so just go through"), or the
        sentence names no other noun that the cue could mean. Nouns of a participle or
        relative clause describe the topic ("the partition made of card", "the strings
        hanging in the arch") and do not compete; a location phrase names another object
        that might be meant ("there's a stool by the drape, go through": nothing)."""
        e = self.entries.get(topic.name.lower())
        if e is not None and e.traversable:
            return True
        others = [m for m in self.mentions[self.sent_first_mention:]
                  if m.name != topic.name and m.role != Role.AGENT and not m.describes]
        return not others

    def make_subject(self, m: _Mention) -> None:
        """``m`` (the head a participle or location phrase modified) is the subject of the
        predicate that follows."""
        if m.role in (Role.SUBJECT, Role.NONE):
            m.role = Role.SUBJECT
            if m not in self.c.subjects:
                self.c.subjects.append(m)

    def match_phrase(self, i: int, phrases: tuple[tuple[str, ...], ...]) -> int | None:
        """End index of the longest of ``phrases`` starting at token ``i``, else None."""
        best = None
        for phrase in phrases:
            m = len(phrase)
            if tuple(self.norm(i + k) for k in range(m)) == phrase and (
                    best is None or i + m > best):
                best = i + m
        return best

    def inside_modifier(self, i: int) -> int | None:
        """Tokens of a participle/relative clause ("hanging from the ceiling near the exit
        sign", "that separates the two beds") or a location phrase ("next to the window")
        that modifies a noun: their noun phrases are locations, never landmarks or topics.
        Returns None where the phrase ends (a comma, a conjunction, the predicate's
        auxiliary) and the token is read as usual."""
        c = self.c
        n = self.norm(i)
        if n in _SOFT_PUNCT or (n in lx.CONJUNCTIONS and n not in lx.COMPARISON_WORDS) or \
                n in _HARD:
            c.modifier_of = c.postmod_of = None
            return None
        if n in lx.AUXILIARIES and self.norm(i - 1) not in lx.RELATIVE_PRONOUNS:
            head = c.modifier_of or c.postmod_of
            c.modifier_of = c.postmod_of = None
            if head is not None:
                self.make_subject(head)
            return None  # predicate() reads the auxiliary
        if c.modifier_of is None:
            return None  # a location phrase: noun_phrase()/pronoun() see postmod_of
        if n in lx.PRONOUNS_REF and not (i + 1 < len(self.toks) and
                                         is_content(self.toks[i + 1])):
            self.last_np_end = i
            return i + 1
        if self.starts_np(i) or n in lx.DETERMINERS:
            np = chunk_at(self.toks, i, text=self.text)
            if np is not None:
                self.inner_mention(np)
                return np.last + 1
        return i + 1

    def inner_mention(self, np: NounPhrase) -> None:
        m = _Mention(np.name, np.head, np.modifiers, np.span, Role.LOC, inner=True,
                     describes=True)
        self.c.mentions.append(m)
        self.mentions.append(m)
        self.last_np_end = np.last

    def begin_group(self, mode: tuple[Mode, bool, str | None]) -> None:
        self.stamp += 1
        self.last_group = []
        self.last_group_mode = mode

    def avoid_with(self, m: _Mention, c: _Clause, cue: str, neg: bool) -> None:
        """``m`` is the object of an avoid cue (an exclusion or a caution stated before it)."""
        self.begin_group((Mode.AVOID, neg, cue))
        c.mode, c.neg, c.cue, c.cue_has_object = Mode.AVOID, neg, cue, True
        c.from_exclusion = neg
        m.role = Role.AVOID
        self.assign(m, False, cue)

    def set_cue(self, mode: Mode, neg: bool, cue: str, at: int | None = None) -> None:
        c = self.c
        if c.mode in LANDMARK_MODES and not c.cue_has_object:
            self.end_clause()  # an earlier dangling cue in the same clause
        c.mode, c.neg, c.cue = mode, neg or c.forced_neg or c.carry_neg, cue
        c.cue_at = self.pos if at is None else at
        c.cue_has_object = False
        c.coord_ok = False
        c.has_verb = True
        c.from_exclusion = False
        c.modifier_of = c.postmod_of = None
        self.inherit = None
        self.fragment_cued = False
        self.begin_group((mode, neg, cue))
        if mode == Mode.TRAVERSE:
            self.trav_cue = (cue, c.neg, set())

    def assign(self, m: _Mention, traversable: bool, cue: str | None,
               explicit: bool = False) -> None:
        """Merge one statement about ``m`` into its entry: a name stated twice stays
        traversable only if every statement says so, unless a correction came between (the
        later wins) or the earlier was a weak caution and this an explicit statement of
        traversability ("pass the drape carefully: it is traversable")."""
        if traversable and (self.c.forced_neg or self.c.carry_neg):
            traversable = False  # the safety net: a clause negator scopes over everything
        if self.last_group_mode is not None and self.last_group_mode[0] == Mode.TRAVERSE \
                and self.trav_cue is not None:
            self.trav_cue[2].add(singular(m.head))
        weak = not traversable and not self.c.neg and bool(cue) and any(
            lx.lemma(w) in lx.WEAK_CAUTION_LEMMAS for w in (cue or "").lower().split())
        key = m.name.lower()
        e = self.entries.get(key)
        clause = self.clause_text()
        if m.via:
            clause = f"{clause} [{m.via} = {m.name}]"
        if e is None:
            self.entries[key] = _Entry(m.name, traversable, cue, m.span, self.stamp, weak,
                                       clause)
        elif e.stamp < self.last_correction <= self.stamp or (
                e.weak and traversable and explicit):
            e.traversable, e.cue, e.stamp, e.weak, e.clause = (traversable, cue, self.stamp,
                                                               weak, clause)
        else:
            if not traversable:
                e.cue, e.clause = cue, clause
                e.weak = weak if e.traversable else (e.weak and weak)
            e.traversable = e.traversable and traversable
            e.stamp = self.stamp
        if key not in self.last_group:
            self.last_group.append(key)

    def clause_text(self) -> str:
        """The sentence being read, from its clause's start to its end (for --explain)."""
        a = min(self.c.start, self.pos, len(self.toks) - 1)
        b = self.pos
        while b + 1 < len(self.toks) and self.norm(b + 1) not in _HARD:
            b += 1
        if a < 0 or not self.toks:
            return ""
        return self.span_text(a, max(a, min(b, len(self.toks) - 1)))

    def antecedent(self, plural: bool) -> list[_Mention]:
        """Mentions a pronoun refers to: the latest (plural: its coordinated group). Nouns
        inside a participle/relative/location phrase ("the ribbons near the ceiling lamp")
        and the robot itself are never antecedents."""
        live = [m for m in self.mentions if not m.inner and m.role != Role.AGENT]
        cands = [m for m in live if m.role not in (Role.LOC, Role.CARGO)]
        if not cands:  # "Don't worry about the curtain, just go through it."
            cands = [m for m in live if m.role == Role.LOC]
        if not cands:
            return []
        if not plural:
            return [cands[-1]]
        last_role = cands[-1].role
        group = []
        for m in reversed(cands):
            if m.role != last_role:
                break
            group.append(m)
        return list(reversed(group))[-4:]

    # ----------------------------------------------------------------- main loop
    def run(self) -> ParseResult:
        """Read every token; the landmarks before merging."""
        i = 0
        n = len(self.toks)
        while i < n:
            self.pos = i
            i = self.step(i)
        self.new_clause()
        entries = sorted(self.entries.values(), key=lambda e: e.span[0])
        self.clauses = {e.name: e.clause for e in entries}
        landmarks = tuple(Landmark(e.name, e.traversable, e.cue, e.span) for e in entries)
        return ParseResult(self.text, landmarks, self.goal)

    def mentioned(self) -> tuple[tuple[str, str | None, tuple[int, int]], ...]:
        """Every noun phrase the instruction named (landmark or not) as (name, the name it
        refines or None, span), for the specificity check: a traversable name must be at
        least as specific as the instruction's."""
        return tuple(dict.fromkeys((m.name, m.refines, m.span) for m in self.mentions
                                   if m.role != Role.AGENT))

    def locations(self) -> tuple[str, ...]:
        """Names read as locations: inside a modifier phrase, or governed by no cue."""
        return tuple(dict.fromkeys(
            m.name for m in self.mentions if m.inner or m.role == Role.LOC))

    def step(self, i: int) -> int:
        t = self.toks[i]
        n = t.norm
        c = self.c
        if self.skip is not None and self.skip[0] <= i < self.skip[1]:
            return self.skip[1]
        if n in _HARD:
            self.new_clause(start=i + 1)
            return i + 1
        k = self.match_phrase(i, lx.IDIOMS)
        if k is not None:  # "feel free to", "no worries", "take your time"
            c.has_verb = c.has_verb or any(lx.lemma(self.norm(j)) in lx.KNOWN_LEMMAS
                                           for j in range(i, k))
            return k
        k = self.match_phrase(i, lx.IDIOM_PREDICATES)
        if k is not None:  # "don't beat around the bush", "break a leg": a whole predicate
            c.has_verb = True
            return k
        k = self.match_phrase(i, lx.OPTIONAL_MARKERS)
        if k is not None:  # "no need to avoid X": the caution is lifted
            c.optional = True
            c.has_verb = True
            return k
        if c.modifier_of is not None or c.postmod_of is not None:
            k = self.inside_modifier(i)
            if k is not None:
                return k
        if n in lx.DIRECTION_WORDS and self.norm(i + 1) in lx.PREPOSITIONS and \
                self.norm(i + 1) not in ("of", "to") and (c.motion is not None or not c.has_verb):
            return i + 1  # "then left past the machine": a direction, not a verb
        if n in ("all", "each", "both", "any") and self.norm(i + 1) == "of" and \
                self.norm(i + 2) in lx.PRONOUNS_REF:
            return self.pronoun(i + 2, plural=True)  # "go around all of that"
        if n == "all" and self.norm(i + 1) in lx.QUANTIFIERS and (
                i + 2 >= len(self.toks) or not is_content(self.toks[i + 2])):
            return self.pronoun(i + 1, plural=True)  # "avoid all three"
        if n in lx.CLAUSE_NEGATORS:
            c.forced_neg = True
        if neg.is_negation_signal(self.norm, i, self.is_punct):
            c.neg_signal = True
        adverbial = neg.negative_adverbial(self.norm, i)
        if adverbial is not None:
            if adverbial[1]:  # "under no circumstances": nothing in the clause traversable
                c.forced_neg = c.neg_signal = True
            return adverbial[0]
        k = self.match_correction(i)
        if k is not None:
            if self.fragment_cued and (k >= len(self.toks) or self.norm(k) in _HARD):
                return k  # "..., the grey one, sorry." / "..., the curtain, I mean."
            return self.correct(k)
        k = self.match_exclusion(i)
        if k is not None:
            first = i
            while self.norm(first) in _SOFT_PUNCT:
                first += 1
            self.exclude_cue = self.span_text(first, k - 1)
            return k
        if n in _SOFT_PUNCT or n in lx.CONJUNCTIONS:
            return self.soft_boundary(i)
        if c.subjects and n in lx.AUXILIARIES:
            k = self.predicate(i)
            if k is not None:
                return k
        if n == "in" and self.norm(i + 1) == "the" and self.norm(i + 2) == "way":
            self.in_the_way(i)
            return i + 3
        if lx.lemma(n) in lx.RETRACTING_VERBS and not c.has_verb and not c.mentions and \
                not c.neg_signal and self.starts_np(i + 1):
            self.set_cue(Mode.AVOID, False, self.span_text(i, i))  # "Scratch the hedge."
            return i + 1
        k = self.verbless_predicate(i)
        if k is not None:
            return k
        if self.run_on_clause(i):
            self.new_clause(soft=True, start=i)  # "avoid the chair go through the curtain"
            c = self.c
        k = self.match_cue(i)
        if k is not None:
            return k
        if n in lx.PREPOSITIONS:
            return self.preposition(i)
        demonstrative_det = n in ("that", "this", "those", "these") and i + 1 < len(self.toks) \
            and is_content(self.toks[i + 1])
        if self.last_np_end == i - 1 and (n in lx.NUMBER_WORDS or n.isdigit() or (
                n in ("number", "no") and (self.norm(i + 1) in lx.NUMBER_WORDS or
                                          self.norm(i + 1).isdigit()))):
            k = i + 1 if n in lx.NUMBER_WORDS or n.isdigit() else i + 2
            self.last_np_end = k - 1  # "the bed number three", "bay 4": still the noun
            return k
        if n in lx.PRONOUNS_REF and not demonstrative_det:
            return self.pronoun(i)
        if self.starts_np(i):
            bare = n not in lx.DETERMINERS and n not in lx.QUANTIFIERS
            b = i  # skip degree adverbs back to the copula: "is way too dense"
            while self.norm(b - 1) in lx.DEGREE_ADVERBS or \
                    self.norm(b - 1) in lx.PREDICATE_NOMINAL_SKIP:
                b -= 1
            after_copula = (self.norm(b - 1) in _COPULA or self.norm(b - 1) in _NEG_COPULA or (
                self.norm(b - 1) == "not" and self.norm(b - 2) in _COPULA)) and \
                self.norm(b - 2) != "there" and self.norm(b - 1) != "be"
            one_word = i + 1 >= len(self.toks) or not is_content(self.toks[i + 1])
            if after_copula and bare and is_participle(n):
                c.coord_ok = False  # "are meant to be pushed through": a passive, no adjective
                return i + 1
            if after_copula and bare and one_word:
                c.coord_ok = False  # predicate adjective: "the vines are harmless"
                c.pred_adj = n
                c.pred_too = c.pred_too or "too" in (self.norm(k) for k in range(b, i)) or \
                    self.norm(b - 1) == "not"
                return i + 1
            if after_copula and n not in lx.PRONOUNS_REF:
                pred = chunk_at(self.toks, i, text=self.text)
                if pred is not None:  # a predicate noun: "it's only paper", "it's Mr Bear"
                    c.coord_ok = False
                    return pred.last + 1
            if bare and self.verb_position(i):
                c.has_verb = True  # "I misspoke", "do not attempt to": a verb, not a noun
                self.note_negated_verb(i)
                return i + 1
            np = chunk_at(self.toks, i, text=self.text)
            if np is not None:
                nxt = self.norm(np.last + 1)
                if bare and (nxt in lx.DETERMINERS or nxt in lx.PRONOUNS_REF or (
                        np.last == i and lx.lemma(nxt) in lx.KNOWN_LEMMAS and
                        nxt not in ("'s", "'re") and nxt not in lx.AUXILIARIES)):
                    c.has_verb = True  # an unknown verb before its object: "ignore the X"
                    self.note_negated_verb(i)
                    return i + 1
                return self.noun_phrase(np)
        if lx.lemma(n) in lx.KNOWN_LEMMAS:
            c.has_verb = True
            self.note_negated_verb(i)
        if n in lx.LOCATIVE_ADVERBS and self.last_np_end == i - 1:
            self.last_np_end = i  # "the curtain there, the green one": still apposable
            return i + 1
        c.coord_ok = False
        return i + 1

    def verbless_predicate(self, i: int) -> int | None:
        """A checklist's verbless predicate after its subject and a comma, colon or dash:
        "curtain to bay three, traversable; floor mats, not traversable". Only the
        traversability words themselves ("traversable", "passable", "impassable", ...) and
        only for a subject that nothing else has been said about."""
        neg_ = self.norm(i) in ("not", "non")
        k = i + 1 if neg_ else i
        word = self.norm(k)
        if word not in lx.TRAVERSE_ADJECTIVES and word not in lx.UNTRAVERSABLE_ADJECTIVES:
            return None
        before = self.norm(i - 1)
        if before not in _SOFT_PUNCT and before != ":":
            return None
        nxt = self.norm(k + 1)
        if nxt and nxt not in _HARD and nxt not in _SOFT_PUNCT:
            return None
        outer = [m for m in self.mentions if not m.inner and m.role != Role.AGENT]
        if not outer or outer[-1].role != Role.SUBJECT or outer[-1] not in self.sent_subjects \
                or outer[-1].name.lower() in self.entries:
            return None
        m = outer[-1]
        trav = word in lx.TRAVERSE_ADJECTIVES and not neg_
        cue = self.span_text(i, k)
        self.begin_group((Mode.TRAVERSE if trav else Mode.AVOID, not trav, cue))
        m.role = Role.TRAVERSE if trav else Role.AVOID
        self.assign(m, trav and not self.c.forced_neg, cue, explicit=True)
        self.c.has_verb = True
        return k + 1

    def run_on_clause(self, i: int) -> bool:
        """A transcript without punctuation ("do not go through the glass door go through the
        curtain"): an imperative cue verb right after the object of a cue starts a new
        clause, so the first clause's negation does not reach it."""
        c = self.c
        n = self.norm(i)
        lem = lx.lemma(n)
        return c.cue_has_object and c.mode in (Mode.TRAVERSE, Mode.AVOID, Mode.GOAL) and \
            self.last_np_end == i - 1 and n == lem and n not in lx.AUXILIARIES and (
                lem in lx.MOTION_VERBS or lem in lx.TRANSITIVE_CUES or
                any(p[0] == lem for p in lx.PHRASE_CUES))

    def verb_position(self, i: int) -> bool:
        """Whether a bare word at ``i`` stands where only a verb can: right after a subject
        pronoun ("I misspoke", "they've finished") or after do-support with a negator ("do
        not attempt", "don't route"). An unknown verb there is never a noun phrase."""
        prev = self.norm(i - 1)
        if prev in lx.SUBJECT_PRONOUNS:
            return True
        return prev in ("don't", "doesn't", "didn't") or (
            prev in ("not", "never") and self.norm(i - 2) in ("do", "does", "did"))

    def note_negated_verb(self, i: int) -> None:
        """A negated verb that is no cue ("do not ram", "don't even think about"): its object
        is something to keep away from."""
        n = self.norm(i)
        if n not in lx.AUXILIARIES and lx.lemma(n) not in lx.NEGATION_CANCELLERS | {"be"} and \
                self.negated_before(i):
            self.c.neg_verb, self.c.neg_verb_at = self._cue_text(i, i), i

    # ----------------------------------------------------------------- pieces
    def match_correction(self, i: int) -> int | None:
        n = self.norm(i)
        for phrase in lx.CORRECTION_PHRASES:
            if tuple(self.norm(i + k) for k in range(len(phrase))) == phrase:
                return i + len(phrase)
        if n in lx.CORRECTION_STARTS:
            return i + 1
        if n == "no" and (self.norm(i + 1) in _SOFT_PUNCT or self.norm(i + 1) in _HARD
                          or self.norm(i + 1) in lx.CORRECTION_STARTS or i + 1 >= len(self.toks)):
            return i + 1
        return None

    def correct(self, k: int) -> int:
        """Retract the latest statement; the next bare noun phrase takes over its cue."""
        self.end_clause()
        for key in self.last_group:
            e = self.entries[key]
            if e.traversable:
                e.traversable = False
                e.cue = f"{e.cue} (corrected)" if e.cue else "corrected"
        self.inherit = self.last_group_mode
        self.stamp += 1
        self.last_correction = self.stamp
        self.c = _Clause()
        # swallow "no", commas after the marker: "actually no, ..."
        while self.norm(k) in ("no", ",", "-", "\u2014", "wait", "sorry", "actually"):
            k += 1
        return k

    def match_exclusion(self, i: int) -> int | None:
        """'not the Y', 'instead of the Y', 'except the Y' -> end index of the phrase."""
        j = i
        while self.norm(j) in _SOFT_PUNCT:
            j += 1
        for phrase in lx.EXCLUSION_PHRASES:
            m = len(phrase)
            if tuple(self.norm(j + k) for k in range(m)) == phrase:
                nxt = self.norm(j + m)
                if nxt in lx.PREPOSITIONS and self.norm(j + m + 1) in lx.DETERMINERS:
                    m += 1  # "but not over the hose"
                    nxt = self.norm(j + m)
                if nxt in lx.DETERMINERS or nxt in lx.PRONOUNS_REF:
                    if phrase == ("not",) and self.norm(j - 1) in ("do", "does", "did"):
                        return None
                    return j + m
        return None

    def soft_boundary(self, i: int) -> int:
        """Comma/conjunction: coordination when a noun phrase follows, else a new clause."""
        j = i
        words = []
        while j < len(self.toks) and (self.norm(j) in _SOFT_PUNCT or self.norm(j) in
                                      lx.CONJUNCTIONS or (self.norm(j) == "well"
                                                          and self.norm(j - 1) == "as")):
            if j > i and self.match_correction(j) is not None:
                break  # ", or rather, the grass": the correction handles it
            words.append(self.norm(j))
            j += 1
        if words and set(words) <= _SOFT_PUNCT and self.norm(j) in ("which", "who") and \
                self.last_np_end == i - 1 and self.mentions and not self.states_cue(j):
            return self.nonrestrictive_relative(j)
        k = j
        while self.norm(k) in lx.PARENTHETICAL or self.norm(k) in _SOFT_PUNCT:
            k += 1
        if self.c.subjects and set(words) <= (_SOFT_PUNCT | lx.PARENTHETICAL) and \
                self.norm(k) in lx.AUXILIARIES:
            return k  # "the metal partition, though, is not passable": one clause
        coordinating = all(w in _SOFT_PUNCT or w in _COORD_WORDS or w in ("as", "well")
                           for w in words)
        if self.c.from_exclusion and not set(words) & {"and", "or", "nor"}:
            coordinating = False  # "not the glass door, the plastic one": the alternative
        if coordinating and self.new_subject_ahead(j):
            coordinating = False  # "..., and the balloons by the window you can nudge through"
        if coordinating and self.c.coord_ok and self.starts_np(j) and \
                self.match_correction(j) is None:
            self.c.coord_ok = False
            if "nor" in words:
                self.c.forced_neg = True
            return j  # keep the cue: "the curtain and the grass"
        old = self.c
        dangling_caution = old.mode == Mode.AVOID and not old.cue_has_object and not old.subjects
        self.new_clause(soft=True, start=j)
        if "nor" in words:
            self.c.forced_neg = True
        self.c.contrast = bool(set(words) & lx.CONTRAST_WORDS)
        if coordinating and old.motion is not None and (self.norm(j) in lx.PREPOSITIONS or (
                self.norm(j) in lx.DIRECTION_WORDS and self.norm(j + 1) in lx.PREPOSITIONS)):
            # "walk through the mist then past the statue": the verb carries over
            self.c.motion, self.c.motion_text = old.motion, old.motion_text
            self.c.motion_neg, self.c.motion_at = old.motion_neg, old.motion_at
        if dangling_caution:
            self.pending_caution = old.cue  # "Careful, there are toys on the floor."
        return j

    def states_cue(self, j: int) -> bool:
        """Whether the phrase from ``j`` to the next comma holds a cue verb or a
        traversability word (", which you can drive through,": a statement, read as usual)."""
        k = j
        while k < len(self.toks) and self.norm(k) not in _HARD and \
                self.norm(k) not in _SOFT_PUNCT:
            n = self.norm(k)
            lem = lx.lemma(n)
            p = self.norm(k + 1)
            motion = lem in lx.MOTION_VERBS and (
                p in lx.TRAVERSE_PREPS or p in lx.AROUND_PREPS or p in lx.SURFACE_PREPS)
            if motion or lx.TRANSITIVE_CUES.get(lem) in LANDMARK_MODES or \
                    n in lx.CAREFUL_WORDS or n in lx.TRAVERSE_ADJECTIVES or \
                    n in lx.AVOID_ADJECTIVES or n in lx.UNTRAVERSABLE_ADJECTIVES:
                return True
            k += 1
        return False

    def nonrestrictive_relative(self, j: int) -> int:
        """", which is only there to keep birds out," / ", which the gardener uses,": a
        relative clause between commas describes the noun before it; its nouns are inner
        locations (never landmarks, topics or antecedents) and the clause around it goes on
        after the closing comma as if the relative clause were not there."""
        k = j + 1
        while k < len(self.toks) and self.norm(k) not in _HARD and \
                self.norm(k) not in _SOFT_PUNCT:
            if self.starts_np(k) and self.norm(k) not in lx.PRONOUNS_REF:
                np = chunk_at(self.toks, k, text=self.text)
                if np is not None:
                    self.inner_mention(np)
                    k = np.last + 1
                    continue
            k += 1
        self.last_np_end = -2
        if self.norm(k) in _SOFT_PUNCT:
            return k + 1  # the closing comma: the main clause goes on
        return k

    def new_subject_ahead(self, j: int) -> bool:
        """Whether the phrase from ``j`` to the next comma has its own subject and modal
        ("the balloons floating by the window you can nudge through") or its own predicate
        ("..., and the cable protector on the floor is fine to drive over"): a new clause,
        not a coordinated object."""
        k = j
        while k + 1 < len(self.toks) and self.norm(k) not in _HARD and \
                self.norm(k) not in _SOFT_PUNCT:
            if k > j and self.norm(k) in ("you", "we", "it", "they") and \
                    self.norm(k + 1) in lx.AUXILIARIES and self.norm(k - 1) not in \
                    lx.PREPOSITIONS:
                return True
            if k > j and self.c.cue_has_object and self.c.mode is not None and \
                    self.norm(k) in lx.AUXILIARIES and self.norm(k) not in lx.NEGATORS \
                    and self.norm(k) not in ("do", "does", "did") and self.norm(k - 1) not in \
                    lx.RELATIVE_PRONOUNS and self.norm(k - 1) not in lx.PRONOUNS_OTHER and \
                    is_content(self.toks[k - 1]) and self.norm(k + 1) not in _HARD and \
                    self.norm(k + 1) not in _SOFT_PUNCT and self.norm(k + 1) not in \
                    lx.CONJUNCTIONS:
                return True  # "the Y (on the floor) is ...", not "the watering can."
            k += 1
        if self.norm(k) not in _SOFT_PUNCT:
            return False
        np = chunk_at(self.toks, j, text=self.text)
        return np is not None and np.last == k - 1 and self.resumptive_ahead(k + 1)

    def resumptive_ahead(self, m: int) -> bool:
        """Whether the clause from ``m`` (after a parenthetical such as "honestly,") is a cue
        whose object is "it"/"them": "..., and the play tunnel, just drive through it" makes
        "the play tunnel" a dislocated topic, not another object of the earlier cue."""
        while self.norm(m) in _SOFT_PUNCT or (
                self.norm(m + 1) in _SOFT_PUNCT and (self.norm(m) in lx.INTERJECTIONS or
                                                     self.norm(m) in lx.PARENTHETICAL or
                                                     self.norm(m) in lx.ADVERBS)):
            m += 1 if self.norm(m) in _SOFT_PUNCT else 2
        seen_cue = False
        while m < len(self.toks) and self.norm(m) not in _HARD and \
                self.norm(m) not in _SOFT_PUNCT:
            lem = lx.lemma(self.norm(m))
            if lem in lx.MOTION_VERBS or lem in lx.TRANSITIVE_CUES or \
                    any(p[0] == lem for p in lx.PHRASE_CUES):
                seen_cue = True
            elif seen_cue and self.norm(m) in ("it", "them"):
                return True
            m += 1
        return False

    def predicate(self, i: int) -> int | None:
        """After a subject: 'is traversable', 'is fragile', 'is not', 'is fine to ...'."""
        c = self.c
        if self.norm(i - 1) not in ("you", "we", "they", "i"):
            c.predicated = True  # the subject's own predicate, not "the X you can ..."
        j = i
        is_copula = self.norm(i) in _COPULA or self.norm(i) in _NEG_COPULA
        neg = self.norm(i) in lx.NEGATORS  # "isn't", "can't"
        nxt = self.norm(i + 1)
        if neg and not is_copula and (not nxt or nxt in _HARD or nxt in _SOFT_PUNCT):
            cue = self.span_text(i, i)  # "the shaggy one can't.": an elided negated predicate
            self.begin_group((Mode.AVOID, True, cue))
            for m in c.subjects:
                self.assign(m, False, cue)
            c.subjects = []
            return i + 1
        if neg and not is_copula:
            return None  # "can't be crossed": the cue that follows finds the negation
        j = i + 1
        if self.norm(j) in lx.NEGATORS:
            neg = True
            j += 1
        nj = self.norm(j)
        if is_copula and (nj in _HARD or nj in _SOFT_PUNCT or nj in lx.CONJUNCTIONS or not nj) \
                and neg:
            self.begin_group((Mode.AVOID, True, self.span_text(i, j - 1)))
            for m in c.subjects:
                self.assign(m, False, self.span_text(i, j - 1))
            c.subjects = []
            return j
        if is_copula:
            k = j
            while self.norm(k) in ("a", "an", "no", "very", "really", "quite", "totally",
                                   "completely", "easily", "safely"):
                if self.norm(k) == "no":
                    neg = not neg
                k += 1
            word = self.norm(k)
            mode = None
            if word in lx.TRAVERSE_ADJECTIVES:
                mode = Mode.TRAVERSE
            elif word in lx.AVOID_ADJECTIVES:
                mode = Mode.AVOID
            elif word in lx.OBSTACLE_NOUNS:
                mode = Mode.TRAVERSE if neg else Mode.AVOID
                neg = False
            elif word in lx.BARE_PERMISSION and not neg and (
                    not self.norm(k + 1) or self.norm(k + 1) in _HARD
                    or self.norm(k + 1) in _SOFT_PUNCT):
                return self.bare_permission(i, k)
            elif word in lx.PERMISSION_ADJECTIVES and neg and (
                    not self.norm(k + 1) or self.norm(k + 1) in _HARD
                    or self.norm(k + 1) in _SOFT_PUNCT):
                mode = Mode.AVOID  # "the cables on the floor, this is not allowed"
                cue = self.span_text(i, k)
                self.begin_group((mode, True, cue))
                for m in c.subjects:
                    self.assign(m, False, cue)
                c.subjects = []
                return k + 1
            elif (after := self.path_predicate(k)) is not None:
                return after
            elif word in lx.PERMISSION_ADJECTIVES:
                # "is fine to go through": let the cue that follows decide (negation is found
                # by looking back from it); a cue without object then applies to the subject.
                k += 1
                if self.norm(k) == "to":
                    k += 1
                return k
            if mode == Mode.AVOID and neg:
                c.subjects = []  # "is not solid" states nothing either way
                return k + 1
            if mode is not None:
                cue = self.span_text(i, k)
                self.begin_group((mode, neg, cue))
                for m in c.subjects:
                    self.assign(m, mode == Mode.TRAVERSE and not neg, cue, explicit=True)
                c.subjects = []
                c.mode = None
                return k + 1
        return None

    def path_predicate(self, k: int) -> int | None:
        """After a copula at ``k``: "the route is via the flaps" (a path subject: the cue is
        the preposition, its object what follows) or "the strip curtain is the way
        through" (the subject is traversed). Returns the next index, else None."""
        c = self.c
        if not c.subjects:
            return None
        if self.norm(k) in lx.TRAVERSE_PREPS and all(m.head in lx.PATH_NOUNS
                                                     for m in c.subjects):
            for m in c.subjects:
                m.role = Role.LOC
            c.subjects = []
            self.set_cue(Mode.TRAVERSE, self.negated_before(k), self.span_text(k, k))
            return k + 1
        j = k + 1 if self.norm(k) in ("the", "a", "your", "our", "one") else k
        if self.norm(j) in lx.PATH_NOUNS and self.norm(j + 1) in ("through", "across", "over",
                                                                 "under") and (
                not self.norm(j + 2) or self.norm(j + 2) in _HARD or
                self.norm(j + 2) in _SOFT_PUNCT):
            cue = self.span_text(k, j + 1)
            neg_ = self.negated_before(k)
            self.begin_group((Mode.TRAVERSE, neg_, cue))
            for m in c.subjects:
                if m.head not in lx.PATH_NOUNS:
                    self.assign(m, not neg_ and not c.forced_neg, cue, explicit=True)
            c.subjects = []
            return j + 2
        return None

    def bare_permission(self, i: int, k: int) -> int:
        """'X is fine.' with no verb: it lets the robot through only as the contrast of a
        negated traversal: the same head with another attribute ("Don't go through the red
        curtain. The blue one is fine.") or a clause introduced by "but" ("... must not be
        driven over, but the grass mat around it is fine"). Otherwise nothing is stated."""
        c = self.c
        if self.trav_cue is not None and c.subjects:
            cue, neg, heads = self.trav_cue
            same_head = any(singular(m.head) in heads for m in c.subjects)
            if neg and (same_head or c.contrast):
                text = f"{cue} ... {self.span_text(i, k)}" if cue else self.span_text(i, k)
                self.begin_group((Mode.TRAVERSE, False, text))
                for m in c.subjects:
                    self.assign(m, not c.forced_neg, text, explicit=True)
        c.subjects = []
        return k + 1

    def in_the_way(self, i: int) -> None:
        """'the chair (that is) in the way': an obstacle."""
        ms = [m for m in self.c.mentions if m.role in (Role.SUBJECT, Role.NONE)]
        if ms:
            self.begin_group((Mode.AVOID, False, "in the way"))
            self.assign(ms[-1], False, self.span_text(i, i + 2))

    def match_cue(self, i: int) -> int | None:
        """Cue phrases at token i: sets the clause's cue and returns the next index."""
        n = self.norm(i)
        lem = lx.lemma(n)
        c = self.c
        # "be careful with", "careful of"
        if n in lx.CAREFUL_WORDS:
            start = i - 1 if self.norm(i - 1) == "be" else i
            k = i + 1
            if self.norm(k) in ("not", "to"):
                return None
            if self.norm(k) in lx.CAREFUL_PREPS:
                k += 1
            self.set_cue(Mode.AVOID, False, self.span_text(start, k - 1))
            return k
        if lem == "give":
            berth = self.give_berth(i)
            if berth is not None:
                return berth
        best: tuple[int, Mode] | None = None
        mode: Mode | None
        gap = 0  # "stay well clear of", "keep far away from", "keep a metre off"
        while self.norm(i + 1 + gap) in lx.PHRASE_CUE_INTENSIFIERS:
            gap += 1
        if (self.norm(i + 1 + gap) in lx.MEASURE_COUNTS or self.norm(i + 1 + gap).isdigit()) \
                and self.norm(i + 2 + gap) in lx.MEASURE_UNITS:
            gap += 2
        for phrase, mode in lx.PHRASE_CUES.items():
            m = len(phrase)
            for g in {0, gap}:
                if lem == phrase[0] and all(self.norm(i + g + k) == phrase[k]
                                            for k in range(1, m)) and (
                        best is None or m + g > best[0]) and (m > 1 or g == 0):
                    best = (m + g, mode)
        if lem in lx.MOTION_VERBS:
            k = i + 1
            while self.norm(k) in _PREP_SKIP_ADVERBS and self.norm(k) != "through":
                k += 1
            p = self.norm(k)
            mode = None
            if p in ("it", "them") and self.norm(k + 1) in lx.TRAVERSE_PREPS and (
                    k + 2 >= len(self.toks) or self.is_punct(k + 2)
                    or self.norm(k + 2) in lx.CONJUNCTIONS):
                # a particle after its pronoun: "push it through", "roll them over"
                neg = self.negated_before(i)
                c.motion, c.motion_text, c.motion_neg = lem, self.span_text(i, i), neg
                c.motion_at = i
                self.set_cue(Mode.TRAVERSE, neg, self._cue_text(i, k + 1))
                self.skip = (k + 1, k + 2)
                return self.pronoun(k)
            if p in lx.TRAVERSE_PREPS or (p in lx.SURFACE_PREPS and lem in lx.SURFACE_VERBS):
                mode = Mode.TRAVERSE
            elif p in lx.GOAL_PREPS or p in lx.NEAR_PREPS or (p == "for" and lem == "head"):
                mode = Mode.GOAL
            elif p in lx.AROUND_PREPS:
                mode = Mode.AVOID
            if mode is not None and (best is None or k + 1 - i >= best[0]):
                neg = self.negated_before(i)
                c.motion, c.motion_text, c.motion_neg = lem, self.span_text(i, i), neg
                c.motion_at = i
                self.set_cue(mode, neg, self._cue_text(i, k))
                if p in lx.NEAR_PREPS and self.norm(k + 1) in ("of", "to"):
                    return k + 2  # "go near of", "go near to"
                return k + 1
        if best is not None:
            m, phrase_mode = best
            self.set_cue(phrase_mode, self.negated_before(i), self._cue_text(i, i + m - 1))
            return i + m
        if lem in lx.TRANSITIVE_CUES:
            mode = lx.TRANSITIVE_CUES[lem]
            neg = self.negated_before(i)
            if mode == Mode.CARGO or lem in lx.MOTION_VERBS:
                c.motion, c.motion_text, c.motion_neg = lem, self.span_text(i, i), neg
                c.motion_at = i
            end = i
            if mode == Mode.TRAVERSE and self.norm(i + 1) in lx.TRAVERSE_PREPS:
                end = i + 1  # "cross over the threshold strip"
            self.set_cue(mode, neg, self._cue_text(i, end))
            return end + 1
        if lem in lx.MOTION_VERBS:
            c.motion, c.motion_text, c.motion_at = lem, self.span_text(i, i), i
            c.motion_neg = self.negated_before(i)
            c.has_verb = True
            return i + 1
        return None

    def give_berth(self, i: int) -> int | None:
        """'give the oxygen cylinder a wide berth', 'give them plenty of room': an avoid cue
        whose object stands between the verb and the berth phrase."""
        k = i + 1
        while k < len(self.toks) and self.norm(k) not in _HARD and \
                self.norm(k) not in _SOFT_PUNCT and self.norm(k) not in lx.CONJUNCTIONS:
            if self.norm(k) in lx.BERTH_NOUNS:
                b = k
                while self.norm(b - 1) in ("a", "wide", "plenty", "of", "lots", "enough", "some",
                                           "extra", "big", "good", "lot", "the", "more"):
                    b -= 1
                if b <= i + 1:
                    return None
                self.set_cue(Mode.AVOID, self.negated_before(i),
                             f"{self._cue_text(i, i)} ... {self.span_text(b, k)}")
                self.skip = (b, k + 1)
                return i + 1
            k += 1
        return None

    def _cue_text(self, a: int, b: int) -> str:
        """Cue as written, with its negator when there is one ("do not go through")."""
        j = a - 1
        steps = 0
        while j >= 0 and steps < 6:
            nj = self.norm(j)
            if nj in lx.NEGATORS or nj == "no":
                if nj == "not" and self.norm(j - 1) in ("do", "does", "did", "must", "should",
                                                        "can", "may", "are", "is"):
                    j -= 1
                return self.span_text(j, b)
            if nj in lx.NEGATION_GAP or nj in lx.AUXILIARIES or nj in ("do", "please"):
                j -= 1
                steps += 1
                continue
            break
        return self.span_text(a, b)

    def preposition(self, i: int) -> int:
        """A preposition outside a cue phrase: its meaning depends on the clause's verb."""
        c = self.c
        p = self.norm(i)
        mode = Mode.LOC
        if self.last_np_end == i - 1 and c.mentions and (
                p not in lx.TRAVERSE_PREPS or c.motion is None) and (
                p in lx.TRAVERSE_PREPS or
                p in lx.POSTMODIFIER_PREPS or (p in ("to", "into") and c.motion is None
                                               and c.mode != Mode.CARGO)):
            # "the curtain under the bed" (no verb yet) is a location too
            # "the blanket on the floor", "the IV stand next to the window": a location of
            # the noun before, not a new path or goal
            c.postmod_of = c.postmod_of or c.mentions[-1]
        elif p == "to" and self.norm(i - 1) in lx.NEXT_TO_WORDS:
            pass  # "the curtain next to it": a location, not a new goal
        elif p in lx.TRAVERSE_PREPS and self.norm(i - 1) in lx.PERMISSION_ADJECTIVES:
            mode = Mode.TRAVERSE  # "the robot is allowed through them", "free to pass"
        elif c.motion is not None:
            if p in lx.TRAVERSE_PREPS or (p in lx.SURFACE_PREPS and c.motion in lx.SURFACE_VERBS):
                mode = Mode.TRAVERSE
            elif p in lx.GOAL_PREPS or p in lx.NEAR_PREPS:
                mode = Mode.GOAL
            elif p in lx.AROUND_PREPS:
                mode = Mode.AVOID
        elif not c.has_verb and not c.mentions:
            if p in ("through", "via", "across"):
                mode = Mode.TRAVERSE
            elif p in ("to", "towards", "toward"):
                mode = Mode.GOAL
            elif p in lx.AROUND_PREPS and p != "by":
                mode = Mode.AVOID  # "then left past the vending machine"
        if mode == Mode.LOC:
            c.mode = Mode.LOC
            c.coord_ok = False
            return i + 1
        neg = c.motion_neg if c.motion is not None else self.negated_before(i)
        verb = f"{c.motion_text} " if c.motion_text else ""
        if c.motion is None and self.norm(i - 1) in lx.PERMISSION_ADJECTIVES:
            verb = f"{self.toks[i - 1].text} "
        self.set_cue(mode, neg, f"{verb}{self.toks[i].text}",
                     at=c.motion_at if c.motion is not None else None)
        return i + 1

    def pronoun(self, i: int, plural: bool = False) -> int:
        """A reference word: its antecedent takes the role the current cue gives. With no
        antecedent yet ("just go through it, the curtain"), the next bare noun phrase does."""
        n = self.norm(i)
        c = self.c
        if n in ("one", "ones"):
            np = chunk_at(self.toks, i, text=self.text)
            if np is not None and np.last > i:
                return self.noun_phrase(np)
        self.last_np_end = i
        refs = self.antecedent(plural=plural or n in ("them", "those", "these", "ones"))
        nxt = self.norm(i + 1)
        if c.postmod_of is not None and c.mode == Mode.LOC:
            return i + 1  # "the grass mat around it": a location
        via = self.toks[i].text
        if nxt in lx.AUXILIARIES and nxt not in lx.NEGATORS:
            subjects = [replace(m, via=via) for m in refs]
            c.subjects = subjects
            c.mentions.extend(subjects)
            return i + 1
        if not refs and c.mode in LANDMARK_MODES and not c.cue_has_object:
            c.cue_has_object = True  # cataphora: the fragment that follows names it
            self.inherit = (c.mode, c.neg, c.cue)
            return i + 1
        if c.mode == Mode.TRAVERSE and any(r.existential for r in refs) and \
                self.competing(refs):
            # "there's a bed by the curtain, go through it": which one? neither passes
            c.cue_has_object = True
            for m in refs:
                self.assign(replace(m, via=via), False, f"{c.cue} (ambiguous {via!r})")
            return i + 1
        for m in refs:
            self.governed(_Mention(m.name, m.head, m.modifiers, m.span, m.role,
                                  carried=m.carried, via=via), record=False)
        c.coord_ok = bool(refs)
        return i + 1

    def noun_phrase(self, np: NounPhrase) -> int:
        name, head, mods, span = np.name, np.head, np.modifiers, np.span
        c = self.c
        self.last_np_end = np.last
        carried: tuple[str, ...] | None = None
        refines: str | None = None  # "the green one" refines its antecedent's name
        poss = self.possessive(np)
        if poss is not None:
            return poss
        if self.material_ellipsis(np):  # "the red curtain, no wait, the glass."
            np = replace(np, elliptical=True)
        if head in ("one", "ones") or np.elliptical:
            refs = self.antecedent(plural=False)
            if np.elliptical:  # "not the blue" -> "blue <antecedent's head>"
                mods, name = (head,), name
            if refs:
                ref = refs[0]
                # "the red one" after "curtains" -> "red curtain"
                ref_head = singular(ref.head) if head in ("one",) or np.elliptical \
                    else ref.head
                # the antecedent's noun modifiers stay ("the clear one" after "the shower
                # curtain" -> "clear shower curtain"); its contrastable attributes do not
                base = ref.carried if ref.carried is not None else tuple(ref.name.split()[:-1])
                keep = [w for w in base if not _contrastable(w) and w.lower() not in mods]
                carried = tuple(keep)
                refines = ref.name
                if np.elliptical:
                    name = " ".join((name, *keep, ref_head))
                else:
                    name = " ".join((*name.split()[:-1], *keep, ref_head)) if mods \
                        else ref.name
                head = ref_head
            elif not mods or np.elliptical:
                return np.last + 1
        elif (head in lx.NEVER_LANDMARK and not placeholder_named(head, mods)) or (
                head in lx.COMMON_ADJECTIVES and not mods):
            c.coord_ok = False
            return np.last + 1  # "a bit cluttered", "no worries": no landmark
        if head in lx.AGENT_NOUNS:  # "the robot can go through it"
            self.mentions.append(_Mention(name, head, mods, span, Role.AGENT))
            return np.last + 1
        if self.norm(np.first) == "the" and not np.elliptical and carried is None:
            intro = self.introduced(head, mods)
            if intro is not None:  # "has a paper tablecloth ...; ... the tablecloth"
                name, mods = intro.name, intro.modifiers
        m = _Mention(name, head, mods, span, Role.NONE, carried=carried,
                     existential=self.norm(np.first - 1) in _COPULA and
                     self.norm(np.first - 2) == "there", refines=refines,
                     indefinite=self.norm(np.first) in ("a", "an"))
        if c.postmod_of is not None and c.mode == Mode.LOC:
            m.role, m.inner = Role.LOC, True  # "the IV stand next to the window"
            c.mentions.append(m)
            self.mentions.append(m)
            return np.last + 1
        nxt = self.norm(np.last + 1)
        if nxt in lx.AUXILIARIES and nxt not in ("do", "does", "don't", "doesn't") and \
                self.exclude_cue is None and self.gerund_subject(m, np.last + 1):
            return np.last + 1
        if nxt in lx.AUXILIARIES and nxt not in ("do", "does", "don't", "doesn't") and \
                self.exclude_cue is None:
            # a subject: "the curtain can be crossed", "the patient is behind it"
            if c.mode is not None:
                self.new_clause()
                c = self.c
            m.role = Role.SUBJECT
            c.subjects.append(m)
            c.mentions.append(m)
            self.mentions.append(m)
            self.sent_subjects.append(m)
            return np.last + 1
        self.governed(m)
        if np.clause_after and not self.cue_follows(np.last + 1):
            c.modifier_of = m  # "the ribbons hanging from ...", "the curtain that ..."
        return np.last + 1

    def introduced(self, head: str, mods: tuple[str, ...]) -> _Mention | None:
        """Definite anaphora: "the tablecloth" after "a paper tablecloth" is that
        tablecloth, so it keeps the introduction's modifiers (a bare "tablecloth" would be
        less specific than what the instruction named). Only when exactly one earlier noun
        phrase of that head was introduced with "a"/"an", it is more specific, and no other
        noun phrase of that head was named."""
        same = [m for m in self.mentions if singular(m.head) == singular(head)
                and m.role != Role.AGENT]
        intros = [m for m in same if m.indefinite and set(mods) < set(m.modifiers)]
        names = {m.name.lower() for m in same}
        if len(intros) == 1 and names == {intros[0].name.lower()}:
            return intros[0]
        return None

    def competing(self, refs: list[_Mention]) -> bool:
        """Whether the sentence names another noun (not one describing the topic) that a
        pronoun could also mean."""
        names = {r.name for r in refs}
        return any(m.name not in names and m.role != Role.AGENT and not m.describes
                   for m in self.mentions[self.sent_first_mention:])

    def material_ellipsis(self, np: NounPhrase) -> bool:
        """A bare material after a correction stands for the antecedent's head: "go through
        the red curtain, no wait, the glass" -> "glass curtain" (a traversable "glass" would
        clear every window). After an exclusion ("not the glass") and alone ("go through the
        glass") it stays the noun "glass"."""
        if np.modifiers or np.head not in lx.MATERIAL_WORDS or np.elliptical:
            return False
        nxt = self.norm(np.last + 1)
        if nxt and nxt not in _HARD and nxt not in _SOFT_PUNCT:
            return False
        if self.inherit is None or self.exclude_cue is not None:
            return False
        refs = self.antecedent(plural=False)
        return bool(refs) and singular(refs[0].head) != singular(np.head)

    def cue_follows(self, k: int) -> bool:
        """Whether the word at ``k`` after a noun is a cue verb ("the grass avoiding the
        flowers"), not the participle of a modifier clause."""
        w = self.norm(k)
        lem = lx.lemma(w)
        if w in lx.IRREGULAR_PARTICIPLES or w in lx.STATE_VERBS_S or w in lx.RELATIVE_PRONOUNS:
            return False
        # a motion verb's -ing form after a noun is a participle ("the cables running along
        # the floor", "the hose snaking across"), not a cue
        return lem in lx.TRANSITIVE_CUES or lem in lx.AVOIDING_VERBS

    def possessive(self, np: NounPhrase) -> int | None:
        """"my dad's coat" -> the noun phrase after "'s" (the possessor is no landmark);
        "they're my wife's," -> nothing. None when "'s" is the verb ("the door's locked")."""
        k = np.last + 1
        if self.norm(k) != "'s" or np.head in lx.PRONOUNS_REF:
            return None
        nxt = self.norm(k + 1)
        if not nxt or nxt in _HARD or nxt in _SOFT_PUNCT:
            return k + 1  # "my wife's,": an elided possession
        if k + 1 >= len(self.toks) or not is_content(self.toks[k + 1]) or is_participle(nxt) \
                or nxt in lx.COMMON_ADJECTIVES or nxt in lx.DEGREE_ADVERBS or \
                nxt in lx.TRAVERSE_ADJECTIVES or nxt in lx.AVOID_ADJECTIVES or \
                nxt in lx.PERMISSION_ADJECTIVES or lx.lemma(nxt) in lx.KNOWN_LEMMAS:
            return None
        inner = chunk_at(self.toks, k + 1, text=self.text)
        if inner is None:
            return None
        return self.noun_phrase(inner)

    def gerund_subject(self, m: _Mention, k: int) -> bool:
        """'Crossing the lawn is forbidden', 'To go through the hedge is not an option': the
        cue and its object are the subject. Traversable only when the predicate is a positive
        permission ("is fine", "is allowed"); any other predicate makes it untraversable."""
        c = self.c
        at = c.cue_at
        if c.mode not in LANDMARK_MODES or c.cue_has_object or at < 0:
            return False
        lead = self.norm(at - 1) == "to" and at - 1 == c.start
        verbless = at == c.start and self.norm(at) in lx.TRAVERSE_PREPS  # "through X's a no-go"
        if not (lead or verbless or (at == c.start and self.norm(at).endswith("ing"))):
            return False
        neg, j = False, k
        while self.norm(j) in lx.AUXILIARIES or self.norm(j) in lx.NEGATORS or self.norm(j) in (
                "a", "an", "no", "totally", "perfectly", "completely", "absolutely", "really",
                "quite", "strictly", "very", "generally", "usually", "always"):
            if self.norm(j) in lx.NEGATORS or self.norm(j) == "no":
                neg = not neg
            j += 1
        word = self.norm(j)
        permitted = not neg and (word in lx.PERMISSION_ADJECTIVES or
                                 word in lx.TRAVERSE_ADJECTIVES)
        m.role = Role.of(c.mode)
        self.begin_group((c.mode, c.neg, c.cue))
        cue = f"{c.cue} ... {self.span_text(k, min(j, len(self.toks) - 1))}"
        self.assign(m, c.mode == Mode.TRAVERSE and not c.neg and permitted, cue, explicit=True)
        c.mentions.append(m)
        self.mentions.append(m)
        c.mode, c.cue_has_object, c.coord_ok = None, True, False
        return True

    def is_fragment(self, m: _Mention) -> bool:
        """The mention is a bare phrase clause ("..., actually no, the blue one."): it is
        followed by a boundary or the end, so it can take over a corrected cue."""
        k = next((k for k, t in enumerate(self.toks) if t.start >= m.span[1]), len(self.toks))
        nxt = self.norm(k)
        return not nxt or nxt in _HARD or nxt in _SOFT_PUNCT or nxt in lx.CONJUNCTIONS

    def governed(self, m: _Mention, record: bool = True) -> None:
        """Give a noun phrase the role the current cue gives it."""
        c = self.c
        cue: str | None
        if m.head in lx.NON_LANDMARK_HEADS:
            m.role = Role.LOC
            c.coord_ok = False
            return
        if c.neg_verb is not None and c.mode in (None, Mode.LOC) and \
                0 < self.pos - c.neg_verb_at <= 3:
            m.role = Role.AVOID  # "do not ram the glass door", "don't think about the hedge"
            self.begin_group((Mode.AVOID, True, c.neg_verb))
            self.assign(m, False, c.neg_verb)
        elif self.exclude_cue is not None:
            cue, self.exclude_cue = self.exclude_cue, None
            self.avoid_with(m, c, cue, neg=True)
        elif c.mode == Mode.AVOID and self.caution_lifted():
            c.cue_has_object = True  # "no need to avoid the wedge": nothing stated
        elif c.mode in LANDMARK_MODES:
            m.role = Role.of(c.mode)
            c.cue_has_object = True
            self.assign(m, c.mode == Mode.TRAVERSE and not c.neg and not c.optional, c.cue)
        elif c.mode == Mode.GOAL:
            c.cue_has_object = True
            if c.neg:
                m.role = Role.AVOID
                self.assign(m, False, c.cue)
            else:
                m.role = Role.GOAL
                self.goal = m.name
        elif c.mode == Mode.CARGO:
            m.role = Role.CARGO
        elif c.mode == Mode.LOC:
            m.role = Role.LOC
        elif self.inherit is not None and self.is_fragment(m):
            mode, neg, cue = self.inherit
            c.mode, c.neg, c.cue, c.cue_has_object = mode, neg, cue, True
            self.begin_group((mode, neg, cue))
            self.inherit = None
            self.fragment_cued = True
            if mode in LANDMARK_MODES:
                m.role = Role.of(mode)
                self.assign(m, mode == Mode.TRAVERSE and not neg, cue)
            elif mode == Mode.GOAL and not neg:
                m.role = Role.GOAL
                self.goal = m.name
        elif self.pending_caution is not None:
            cue, self.pending_caution = self.pending_caution, None
            self.avoid_with(m, c, cue, neg=False)
        else:
            m.role = Role.SUBJECT
            c.subjects.append(m)
            self.sent_subjects.append(m)
        c.coord_ok = True
        c.mentions.append(m)
        if record:
            self.mentions.append(m)


__all__ = ["Attachment"]
