"""Cue attachment, layer 0: the shared state and the statement ledger.

Every layer of :mod:`travnav.instruction.attach` reads and writes one ``AttachmentState``:

- the tokens and helpers to read them (``norm``, ``span_text``, ``starts_np``, ``is_punct``,
  ``match_phrase``), and ``negated_before``, which asks :mod:`..negation` (the only place
  negation scope is decided) about a cue;
- the current clause (``Clause``: its cue's :class:`~..roles.Mode`, negation, subjects,
  mentions) and the noun phrases read so far (``Mention``, each with a :class:`~..roles.Role`);
- the **ledger** of statements (``Entry`` per landmark name, ``assign``): a name stated twice
  stays traversable only if every statement says so, unless a correction came between (the
  later wins) or the earlier was a weak caution and the later an explicit statement of
  traversability ("pass the drape carefully: it is traversable");
- ``antecedent``: what a pronoun refers to (never an inner noun or the robot).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from travnav.instruction import lexicon as lx
from travnav.instruction import negation as neg
from travnav.instruction.chunker import NounPhrase, chunk_at, is_content, is_participle
from travnav.instruction.matching import singular
from travnav.instruction.roles import Mode, Role
from travnav.instruction.segment import Token

HARD = lx.HARD_PUNCT
SOFT_PUNCT = lx.SOFT_PUNCT
COORD_WORDS = lx.COORD_WORDS
COPULA = lx.COPULA
NEG_COPULA = lx.NEG_COPULA
PREP_SKIP_ADVERBS = lx.PREP_SKIP_ADVERBS


@dataclass
class Mention:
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
    partial: bool = False  # named without the modifier that told it apart ("the left set of")
    located: bool = False  # its predicate only located it ("the lamp is behind the curtain")


@dataclass
class Entry:
    name: str
    traversable: bool
    cue: str | None
    span: tuple[int, int]
    stamp: int  # index of the statement that last set it
    weak: bool = False  # set by a weak caution ("pass X carefully") an explicit statement
    clause: str = ""  # the clause that decided it (for --explain)
    # set by a descriptive avoid statement ("is solid", "is for the cleaners") in the
    # sentence that starts at this mention index: a traversal later in that sentence
    # overrides it
    descriptive: int = -1


@dataclass
class Clause:
    mode: Mode | None = None
    neg: bool = False
    cue: str | None = None
    motion: str | None = None  # lemma of the clause's motion verb
    motion_text: str | None = None
    motion_neg: bool = False
    motion_at: int = -1
    cue_has_object: bool = False
    coord_ok: bool = False
    subjects: list[Mention] = field(default_factory=list)
    mentions: list[Mention] = field(default_factory=list)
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
    modifier_of: Mention | None = None  # inside a participle/relative clause modifying it
    postmod_of: Mention | None = None  # inside a location phrase after it ("X near Y")
    optional: bool = False  # "no need to", "don't have to": an avoid cue states nothing
    from_exclusion: bool = False  # the cue is an exclusion ("not the Y")
    contrast: bool = False  # the clause starts with "but", "though"
    conditional: bool = False  # a temporal clause ("before you cross it"): states nothing
    denied_problem: bool = False  # "Is X a problem? It isn't, ...": no negation carries on


class AttachmentState:
    """The state of one parse and the helpers every layer shares (see the module
    docstring)."""

    def __init__(self, text: str, tokens: list[Token]) -> None:
        self.text = text
        self.toks: list[Token] = tokens
        self.entries: dict[str, Entry] = {}
        self.mentions: list[Mention] = []
        self.goal: str | None = None
        self.stamp = 0
        self.last_correction = -1
        self.last_group: list[str] = []  # entry keys set by the latest cue
        self.prev_group: list[str] = []  # ... by the latest cue that set any
        self.last_group_mode: tuple[Mode, bool, str | None] | None = None
        self.inherit: tuple[Mode, bool, str | None] | None = None
        self.exclude_cue: str | None = None
        self.pending_caution: str | None = None
        # an object-less traversal with no topic ("Go straight through, it's only a bead
        # curtain"): a predicate noun of "it" later in the sentence names its object
        self.implicit_pending: tuple[Mode, bool, str | None] | None = None
        # the thing the previous sentence pointed at ("See that bead screen by the till?"),
        # with whether no other noun of that sentence could be meant; a topic for an implicit
        # object of the next sentence
        self.pointed: tuple[Mention, bool] | None = None
        self.implicit_literal: str | None = None  # the pending cue as written
        # a topic an implicit traversal could not safely take (another noun competes): a
        # later "it's only Y" whose Y shares a word with it confirms it ("..., it's only
        # plastic beads" for "that bead screen by the till")
        self.unclear_topic: Mention | None = None
        self.sentence_content = False  # an earlier clause of this sentence said something
        self.pos = 0  # token being processed
        self.c = Clause()
        self.sent_subjects: list[Mention] = []  # topics of the sentence so far
        self.sent_first_mention = 0  # index in self.mentions where the sentence starts
        self.skip: tuple[int, int] | None = None  # tokens already read ("a wide berth")
        self.last_np_end = -2  # token index where the latest noun phrase/pronoun ended
        self.fragment_cued = False  # the latest statement was a bare fragment's
        self.trav_cue: tuple[str | None, bool, set[str]] | None = None  # latest traversal
        self.trav_cue_at = -1  # token index of the latest traversal cue
        self.clauses: dict[str, str] = {}
        self.pred_adj_at = -2  # token index of the latest predicate adjective
        self.sentence_negated = False  # an ironic marker: nothing in the sentence passes
        self.prev_topic_only: list[Mention] = []  # the last clause only named a topic
        # the previous sentence only asked about a thing ("The bouncy castle?", "That
        # curtain?"): a bare refusal that answers it ("Absolutely not.", "Off limits.") is
        # about that thing
        self.question_topic: list[Mention] = []
        self.ing_nouns: set[str] = set()  # "the rigging": an -ing head after a determiner
        self.quantified_np = False  # the latest noun phrase began "any/all/every"
        self.last_possessed: NounPhrase | None = None  # "bay 3B's curtain" -> "curtain"
        # character offsets of boundaries that coordinated two noun phrases of one cue, with
        # whether the boundary had a conjunction ("and", "or") or was a list comma
        self.coord_marks: list[tuple[int, bool]] = []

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
        if self.participle_modifier(i):
            return True  # "Hanging streamers in the doorway, ...", "through swinging doors"
        return is_content(self.toks[i]) and lx.lemma(n) not in lx.KNOWN_LEMMAS and \
            n not in lx.CAREFUL_WORDS and n not in lx.CORRECTION_STARTS

    def participle_modifier(self, i: int) -> bool:
        """Whether token ``i``, a participle of a known verb ("hanging", "swinging",
        "broken"), is the first modifier of a bare noun phrase rather than a verb (issue 13,
        fresh23: "Hanging streamers in the doorway, you can brush right through them" named
        "streamers"): a bare noun follows, and the participle stands where a noun phrase
        does: after a traversal preposition ("go through swinging doors"), after "there
        are/is" ("there are hanging streamers"), or at the start of a sentence
        whose words up to the next punctuation have no verb of their own ("Swinging doors
        ahead, ..."; a gerund subject keeps its verb: "Crossing cables is dangerous",
        "Pushing trolleys through the doors is fine"; after a comma it opens a participle
        clause: "Go to the ward, brushing curtains aside")."""
        n = self.norm(i)
        lem = lx.lemma(n)
        # a state adjective that is also a verb ("there are open flaps") only where no
        # imperative can stand ("Open door, go through": the verb, not a modifier)
        state = n in lx.STATE_ADJECTIVE_VERBS and i > 0 and not self.is_punct(i - 1)
        if not state and not (is_participle(n) and lem != n and (
                lem in lx.KNOWN_LEMMAS or n in lx.IRREGULAR_PARTICIPLES)):
            return False
        if i + 1 >= len(self.toks) or not is_content(self.toks[i + 1]):
            return False
        nxt = self.norm(i + 1)
        if lx.lemma(nxt) in lx.KNOWN_LEMMAS or is_participle(nxt) or any(
                len(ph) > 1 and ph[0] == lem and all(self.norm(i + k) == ph[k]
                                                     for k in range(1, len(ph)))
                for ph in lx.PHRASE_CUES):
            return False  # ... not a cue phrase: ", taking care around the cart"
        prev = self.norm(i - 1)
        if prev in lx.TRAVERSE_PREPS or lx.lemma(prev) in lx.TRANSITIVE_CUES or \
                lx.lemma(prev) in lx.PERCEPTION_VERBS:
            return True  # "cross folded mats", "you'll see hanging tinsel"
        if prev in ("and", "or") and self.c.cue_has_object and self.last_np_end == i - 2:
            return True  # a listed object: "go through the curtain and hanging beads"
        if prev in ("are", "is", "'s", "'re") and self.norm(i - 2) in lx.PRESENTATIVES:
            return True
        if i > 0 and self.norm(i - 1) not in HARD:
            return False  # after a comma a participle opens a clause of its own: "Go to the
            # ward, brushing curtains aside", ", avoiding cables"
        k = i + 1
        while k < len(self.toks) and not self.is_punct(k):
            w = self.norm(k)
            if (w in lx.AUXILIARIES or w in COPULA or w in lx.MODALS or w in NEG_COPULA
                    or w in lx.SUBJECT_PRONOUNS or w in lx.PRONOUNS_REF
                    or w in lx.NEGATORS) and w not in ("are", "were", "'re"):
                return False
            k += 1
        return True

    def negated_before(self, i: int) -> bool:
        """Whether the cue at token i is negated: :func:`negation.cue_negated`."""
        return neg.cue_negated(self.norm, i, clause_negated=self.c.carry_neg or
                               self.c.forced_neg, next_is_punct=self.is_punct,
                               start=self.c.start)

    def is_punct(self, i: int) -> bool:
        return 0 <= i < len(self.toks) and self.toks[i].is_punct

    def match_phrase(self, i: int, phrases: tuple[tuple[str, ...], ...]) -> int | None:
        """End index of the longest of ``phrases`` starting at token ``i``, else None."""
        best = None
        for phrase in phrases:
            m = len(phrase)
            if tuple(self.norm(i + k) for k in range(m)) == phrase and (
                    best is None or i + m > best):
                best = i + m
        return best

    def inner_mention(self, np: NounPhrase) -> None:
        """A noun inside a participle, relative or wh-clause: a location that describes."""
        m = Mention(np.name, np.head, np.modifiers, np.span, Role.LOC, inner=True,
                     describes=True)
        self.c.mentions.append(m)
        self.mentions.append(m)
        self.last_np_end = np.last

    def inner_until_break(self, k: int) -> int:
        """From token ``k`` to the next punctuation: every noun phrase is an inner mention
        (a clause that describes the noun before it: a relative between commas, "the tunnel
        curtain is how the players come out"). Returns the index of the token that ends it."""
        while k < len(self.toks) and self.norm(k) not in HARD and \
                self.norm(k) not in SOFT_PUNCT:
            if self.starts_np(k) and self.norm(k) not in lx.PRONOUNS_REF:
                np = chunk_at(self.toks, k, text=self.text)
                if np is not None:
                    self.inner_mention(np)
                    k = np.last + 1
                    continue
            k += 1
        return k

    def begin_group(self, mode: tuple[Mode, bool, str | None]) -> None:
        self.stamp += 1
        if self.last_group:
            self.prev_group = self.last_group
        self.last_group = []
        self.last_group_mode = mode

    def avoid_with(self, m: Mention, c: Clause, cue: str, neg: bool) -> None:
        """``m`` is the object of an avoid cue (an exclusion or a caution stated before it)."""
        self.begin_group((Mode.AVOID, neg, cue))
        c.mode, c.neg, c.cue, c.cue_has_object = Mode.AVOID, neg, cue, True
        c.from_exclusion = neg
        m.role = Role.AVOID
        self.assign(m, False, cue)

    def assign(self, m: Mention, traversable: bool, cue: str | None,
               explicit: bool = False, descriptive: bool = False) -> None:
        """Merge one statement about ``m`` into its entry: a name stated twice stays
        traversable only if every statement says so, unless a correction came between (the
        later wins) or the earlier was a weak caution and this an explicit statement of
        traversability ("pass the drape carefully: it is traversable")."""
        if traversable and (self.c.forced_neg or self.c.carry_neg):
            traversable = False  # the safety net: a clause negator scopes over everything
        if traversable and m.partial:
            # "push through the left set of beads": "beads" would also find the right set
            traversable = False
            cue = f"{cue} (untraversable: named without its distinguishing modifier)"
        if self.last_group_mode is not None and self.last_group_mode[0] == Mode.TRAVERSE \
                and self.trav_cue is not None:
            self.trav_cue[2].add(singular(m.head))
        weak = not traversable and not self.c.neg and bool(cue) and any(
            lx.lemma(w) in lx.WEAK_CAUTION_LEMMAS for w in (cue or "").lower().split())
        cue_words = (cue or "").lower().split()
        descr = self.sent_first_mention if not traversable and (descriptive or (
            not self.c.neg and len(cue_words) == 2
            and cue_words[0] in lx.COPULA | {"'s", "'re"}
            and cue_words[1] in lx.DESCRIPTIVE_AVOID_ADJECTIVES)) else -1
        key = m.name.lower()
        e = self.entries.get(key)
        clause = self.clause_text()
        if m.via:
            clause = f"{clause} [{m.via} = {m.name}]"
        if e is None:
            self.entries[key] = Entry(m.name, traversable, cue, m.span, self.stamp, weak,
                                       clause, descr)
        elif e.stamp < self.last_correction <= self.stamp or (
                e.weak and traversable and explicit) or (
                traversable and e.descriptive >= 0
                and e.descriptive == self.sent_first_mention):
            # ... or "the board is solid, cross it": the traversal decides
            e.traversable, e.cue, e.stamp, e.weak, e.clause = (traversable, cue, self.stamp,
                                                               weak, clause)
            e.descriptive = descr
        else:
            e.descriptive = -1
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
        while b + 1 < len(self.toks) and self.norm(b + 1) not in HARD:
            b += 1
        if a < 0 or not self.toks:
            return ""
        return self.span_text(a, max(a, min(b, len(self.toks) - 1)))

    def robots_own(self, m: Mention) -> bool:
        """The robot's own noun ("your weight", "the robot's wheels"): never an antecedent."""
        before = self.text[:m.span[0]].split()
        return bool(before) and before[-1].lower() in lx.GATE_ROBOT_POSSESSIVES

    def last_two(self) -> list[Mention]:
        """The two things named last (a caution's "both"), whatever their roles: no inner
        location, person, animal or the robot; none if fewer than two."""
        live = [m for m in self.mentions if not m.inner and m.role not in (
                    Role.AGENT, Role.LOC, Role.CARGO, Role.GOAL)
                and not self.robots_own(m) and m.head not in lx.LIVING_NOUNS
                and m.head not in lx.GATE_NOT_COMPETITORS]
        out: list[Mention] = []
        for m in reversed(live):
            if all(o.name.lower() != m.name.lower() for o in out):
                out.append(m)
            if len(out) == 2:
                return out[::-1]
        return []

    def antecedent(self, plural: bool, living: bool = True,
                   agree: bool = False, avoid: bool = False) -> list[Mention]:
        """Mentions a pronoun refers to: the latest (plural: its coordinated group). Nouns
        inside a participle/relative/location phrase ("the ribbons near the ceiling lamp")
        and the robot itself are never antecedents; with ``living`` False (a traversal's
        pronoun) nor are people and animals while another noun is there. ``agree``: a plural
        pronoun ("them", not "both") after a singular noun means a plural one named later."""
        live = [m for m in self.mentions if not m.inner and m.role != Role.AGENT
                and not self.robots_own(m)]
        if not living and any(m.head not in lx.LIVING_NOUNS for m in live):
            live = [m for m in live if m.head not in lx.LIVING_NOUNS]
        elif avoid and live and all(m.head in lx.LIVING_NOUNS for m in live):
            # a caution's pronoun after a person's own clause ("the kids left their jackets on
            # the stairs; don't go over them"): the thing in that clause, of the pronoun's
            # number, is meant; only ever made untraversable
            things = [m for m in self.mentions if m.inner and m.head not in lx.LIVING_NOUNS
                      and m.span[0] > live[-1].span[0]
                      and (singular(m.head) != m.head) == plural]
            if things:
                return [things[0]]
        cands = [m for m in live if m.role not in (Role.LOC, Role.CARGO)]
        if agree and plural and cands and singular(cands[-1].head) == cands[-1].head:
            # number agreement: "the hallway's full of shoes! Don't drive over them"
            later = [m for m in live if m.role == Role.LOC and m.span[0] > cands[-1].span[0]
                     and singular(m.head) != m.head]
            if later:
                return [later[-1]]
        if not cands:  # "Don't worry about the curtain, just go through it."
            cands = [m for m in live if m.role == Role.LOC]
        if not cands:
            return []
        if not plural:
            return [cands[-1]]
        last_role = cands[-1].role
        group: list[Mention] = []
        for m in reversed(cands):
            if m.role != last_role:
                break
            if group and any(ch in ".!?;" for ch in self.text[m.span[1]:group[-1].span[0]]):
                break  # a plural pronoun's group never reaches into another sentence: "The
                # gym has new rubber flooring ... The weights, obviously, keep away from them"
            if group and singular(group[-1].head) != group[-1].head and not any(
                    m.span[1] <= at < group[-1].span[0] for at, _ in self.coord_marks):
                break  # a plural noun not listed with the one before is "them" alone:
                # "the spill kit ...; the pads have dried, run over them"
            group.append(m)
        return list(reversed(group))[-4:]


__all__ = ["COORD_WORDS", "COPULA", "HARD", "NEG_COPULA", "PREP_SKIP_ADVERBS", "SOFT_PUNCT",
           "AttachmentState", "Clause", "Entry", "Mention"]
