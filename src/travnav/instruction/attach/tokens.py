"""Cue attachment, layer 7: the token rules and the pass that runs them.

``Attachment.run`` reads the tokens left to right; at each token it tries the *token rules*
in the order :data:`travnav.instruction.rules.TOKEN_RULES` gives, and the first rule that
returns an index consumes the tokens up to it. A rule returns ``None`` to let the next one
try (some only note something first: ``negation_mark`` records a negator, ``run_on``
starts a clause). Each rule is a method here, a few lines that hand the work to a layer:

======================  ===============================================  =================
rule                    reads                                            layer
======================  ===============================================  =================
``skipped``             tokens another rule already read                 --
``sentence_end``        hard punctuation: a new sentence                 clauses
``fixed_phrase``        idioms, idiom predicates, "no need to" markers   cautions
``irony_marker``        "Yeah right, ...": nothing in the sentence       --
``modifier_phrase``     inside a participle/relative/location phrase    clauses
``direction_word``      "then left past ...": a direction, not a verb    --
``quantified_pronoun``  "all of that", "avoid all three"                 objects
``negation_mark``       clause negators, "under no circumstances"        (negation.py)
``correction``          "actually", "no wait", "I mean", "my mistake"    corrections
``exclusion``           "not the Y", "rather than the Y"                 corrections
``boundary``            commas and conjunctions                          clauses
``subject_predicate``   "is traversable", "is fragile", "is not"         predicates
``obstacle_phrase``     "in the way"                                     predicates
``retraction``          "Scratch the hedge."                             corrections
``checklist_predicate``  "floor mats, traversable"                       predicates
``run_on``              a new imperative after a cue's object            clauses
``bare_passive``        "must not be pushed;" without a preposition      topics
``cue``                 cue phrases                                      objects
``preposition``         a preposition outside a cue phrase               objects
``number_suffix``       "bed number three", "bay 4"                      --
``reference``           pronouns and "one"                               objects
``content_word``        noun phrases, predicate adjectives and nouns     objects, predicates
``other_word``          anything else (a verb, an adverb)                --
======================  ===============================================  =================

To add a rule: write a method ``name(self, i) -> int | None`` here (or in the layer it
belongs to), add its name to ``TOKEN_RULES`` at the place it must be tried, and test it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from travnav.instruction import lexicon as lx
from travnav.instruction import negation as neg
from travnav.instruction.attach.objects import ObjectRules
from travnav.instruction.attach.state import COPULA, HARD, NEG_COPULA, SOFT_PUNCT, Mention
from travnav.instruction.chunker import (
    NounPhrase,
    chunk_at,
    is_adverb,
    is_content,
    is_participle,
)
from travnav.instruction.roles import Mode, Role
from travnav.instruction.segment import Token
from travnav.instruction.types import Landmark, ParseResult

Rule = Callable[[int], "int | None"]


class Attachment(ObjectRules):
    """State of one parse: ``run()`` reads the tokens with the token rules named in
    ``rules`` (in that order) and returns the landmarks before merging, and the goal."""

    def __init__(self, text: str, tokens: list[Token], rules: Sequence[str]) -> None:
        super().__init__(text, tokens)
        self.rules: list[Rule] = []
        for name in rules:
            rule = getattr(self, name, None)
            if not callable(rule):
                raise ValueError(f"unknown token rule {name!r}")
            self.rules.append(rule)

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

    def step(self, i: int) -> int:
        """The first token rule that consumes token ``i``; the index after what it read."""
        for rule in self.rules:
            k = rule(i)
            if k is not None:
                return k
        raise AssertionError("the last token rule (other_word) always consumes a token")

    def mentioned(self) -> tuple[tuple[str, str | None, tuple[int, int]], ...]:
        """Every noun phrase the instruction named (landmark or not) as (name, the name it
        refines or None, span), for the specificity check: a traversable name must be at
        least as specific as the instruction's."""
        return tuple(dict.fromkeys((m.name, m.refines, m.span) for m in self.mentions
                                   if m.role != Role.AGENT))

    def coordinated(self) -> frozenset[frozenset[str]]:
        """Pairs of names (lower case) listed together as objects of one cue ("the curtain
        and the shower curtain", "the drape, the grass and the brown drape"): a list that
        has a conjunction names distinct things, so neither restates the other."""
        live = sorted((m for m in self.mentions if not m.inner and m.role != Role.AGENT),
                      key=lambda m: m.span[0])
        pairs: set[frozenset[str]] = set()
        chain: list[Mention] = []
        conj = False

        def close() -> None:
            if conj:
                names = {m.name.lower() for m in chain}
                pairs.update(frozenset((a, b)) for a in names for b in names if a != b)

        for m in live:
            marks = [c for at, c in self.coord_marks
                     if chain and chain[-1].span[1] <= at < m.span[0]]
            if chain and len(marks) == 1 and not any(
                    o.span[0] < m.span[0] and o.span[0] >= chain[-1].span[1]
                    for o in self.mentions if o.inner):
                chain.append(m)
                conj = conj or marks[0]
                continue
            close()
            chain, conj = [m], False
        close()
        return frozenset(pairs)

    def locations(self) -> tuple[str, ...]:
        """Names read as locations: inside a modifier phrase, or governed by no cue."""
        return tuple(dict.fromkeys(
            m.name for m in self.mentions if m.inner or m.role == Role.LOC))

    # ----------------------------------------------------------------- token rules
    def skipped(self, i: int) -> int | None:
        """Tokens a rule already read ("a wide berth" after "give the X")."""
        if self.skip is not None and self.skip[0] <= i < self.skip[1]:
            return self.skip[1]
        return None

    def sentence_end(self, i: int) -> int | None:
        """Hard punctuation ends the sentence and its clause; a colon after a cue that has no
        object yet introduces its objects ("Things to avoid: the vase, the lamp")."""
        c = self.c
        if self.norm(i) == ":" and c.mode in (Mode.TRAVERSE, Mode.AVOID) and \
                not c.cue_has_object and self.starts_np(i + 1) and \
                self.norm(i + 1) not in lx.PRONOUNS_REF:
            c.coord_ok = False
            return i + 1
        if self.norm(i) in HARD:
            self.new_clause(start=i + 1)
            return i + 1
        return None

    def fixed_phrase(self, i: int) -> int | None:
        """Idioms ("feel free to", "no worries"), idiom predicates ("don't beat around the
        bush") and optional markers ("no need to avoid X": the caution is lifted), read
        whole so none of their words is a landmark or a cue."""
        c = self.c
        k = self.match_phrase(i, lx.IDIOMS)
        if k is not None and self.norm(k) == "of" and self.norm(k - 1) not in lx.PREPOSITIONS:
            k = None  # "(the mat) at the end of the corridor": a location, no idiom
        if k is not None:
            c.has_verb = c.has_verb or any(lx.lemma(self.norm(j)) in lx.KNOWN_LEMMAS
                                           for j in range(i, k))
            return k
        k = self.match_phrase(i, lx.IDIOM_PREDICATES)
        if k is None and lx.lemma(self.norm(i)) in lx.MOTION_VERBS and \
                self.norm(i + 1) in lx.PREPOSITIONS:
            k = self.match_phrase(i + 1, lx.IDIOM_PREDICATES)  # "don't go over the top"
        if k is not None:
            c.has_verb = True
            return k
        k = self.match_phrase(i, lx.OPTIONAL_MARKERS)
        if k is not None:
            c.optional = True
            c.has_verb = True
            return k
        return None

    def irony_marker(self, i: int) -> int | None:
        """"Yeah right, ...", "Oh sure, ...": nothing in the sentence is traversable."""
        k = self.match_phrase(i, lx.IRONY_MARKERS)
        if k is None:
            k = self.ironic_lead(i)
        if k is None:
            return None
        self.sentence_negated = True
        self.c.forced_neg = True
        return k

    def ironic_lead(self, i: int) -> int | None:
        """The gate's ironic leads opening a sentence, commas ignored ("Oh great, sure, drive
        right into the glass cabinet": issue 13, fresh23): the index after the lead, so the
        sentence's destination is refused too, not only its traversals."""
        if i > 0 and self.norm(i - 1) not in HARD:
            return None
        for ph in lx.GATE_IRONIC_LEADS:
            k, ok = i, True
            for w in ph:
                while self.norm(k) == ",":
                    k += 1
                if self.norm(k) != w:
                    ok = False
                    break
                k += 1
            # ... before an imperative cue ("Oh great, sure, drive right into ..."), not a
            # sincere remark ("Oh great, the lift is here, go into it")
            j = k
            while self.norm(j) == "," or self.norm(j) in lx.IRONY_FILLERS:
                j += 1
            if ok and self.match_cue_verb(j):
                return k
        return None

    def match_cue_verb(self, j: int) -> bool:
        """A cue verb in its base form at ``j``: "drive", "go", "cross", "push" ..."""
        n = self.norm(j)
        return lx.lemma(n) == n and (n in lx.MOTION_VERBS or n in lx.TRANSITIVE_CUES)

    def modifier_phrase(self, i: int) -> int | None:
        """Inside a participle, relative or location phrase after a noun."""
        if self.c.modifier_of is not None or self.c.postmod_of is not None:
            return self.inside_modifier(i)
        return None

    def direction_word(self, i: int) -> int | None:
        """"then left past the machine": a direction, not a verb."""
        c = self.c
        if self.norm(i) in lx.DIRECTION_WORDS and self.norm(i + 1) in lx.PREPOSITIONS and \
                self.norm(i + 1) not in ("of", "to") and (c.motion is not None or not c.has_verb):
            return i + 1
        if self.norm(i) in lx.SEQUENCE_PREPS and self.norm(i + 1) in lx.SEQUENCE_DEICTICS and (
                self.is_punct(i + 2) or self.norm(i + 2) in lx.PRESENTATIVES
                or self.norm(i + 2) in lx.SUBJECT_PRONOUNS
                or self.norm(i + 2) in lx.CONTRACTED_PRONOUNS) and c.mode is None:
            return i + 2  # "Past that there's a set of curtains": after that, no caution
        return None

    def quantified_pronoun(self, i: int) -> int | None:
        """"go around all of that", "avoid all three": a plural reference."""
        n = self.norm(i)
        if n in ("both", "all") and self.norm(i + 1) in ("a", "an", "plenty", "lots", "room",
                                                         "space"):
            return self.pronoun(i, plural=True)  # "give both a wide berth"
        nxt = self.norm(i + 1)
        if n == "both" and (not nxt or nxt in HARD or nxt in SOFT_PUNCT) and \
                self.c.mode == Mode.AVOID and not self.c.cue_has_object:
            pair = self.last_two()
            if pair:  # "... the mop bucket, ... the ribbon? No, go round both": the two
                self.last_np_end = i
                for m in pair:
                    self.governed(replace(m, via=self.toks[i].text), record=False)
                self.c.coord_ok = True
                return i + 1
        if n in ("both", "either") and (not nxt or nxt in HARD or nxt in SOFT_PUNCT) and \
                self.c.mode in (Mode.TRAVERSE, Mode.AVOID) and not self.c.cue_has_object:
            return self.pronoun(i, plural=True)  # "keep clear of both", "go through either"
        if n in ("all", "each", "both", "any") and self.norm(i + 1) == "of" and \
                self.norm(i + 2) in lx.PRONOUNS_REF:
            return self.pronoun(i + 2, plural=True)
        if n in lx.QUANTIFIER_PARTITIVES and self.norm(i + 1) == "of" and \
                self.norm(i + 2) in lx.DETERMINERS and self.norm(i + 2) not in lx.PRONOUNS_REF:
            if n in lx.CLAUSE_NEGATORS:
                self.c.forced_neg = True  # "none of the doors": every one untraversable
            return i + 2  # "either of the curtains": the landmark is the noun after "of"
        if n == "all" and self.norm(i + 1) in lx.QUANTIFIERS and (
                i + 2 >= len(self.toks) or not is_content(self.toks[i + 2])):
            return self.pronoun(i + 1, plural=True)
        return None

    def negation_mark(self, i: int) -> int | None:
        """Records a clause negator or a negation signal (consumes nothing); reads a
        negative adverbial ("under no circumstances": nothing in the clause traversable)."""
        c = self.c
        if self.norm(i) in lx.CLAUSE_NEGATORS:
            c.forced_neg = True
        if neg.is_negation_signal(self.norm, i, self.is_punct):
            c.neg_signal = True
        adverbial = neg.negative_adverbial(self.norm, i)
        if adverbial is not None:
            if adverbial[1]:
                c.forced_neg = c.neg_signal = True
            return adverbial[0]
        return None

    def correction(self, i: int) -> int | None:
        """A correction marker retracts the latest statement."""
        k = self.match_correction(i)
        if k is None:
            k = self.narrowing(i)
            return None if k is None else self.correct(k)
        if self.fragment_cued and (k >= len(self.toks) or self.norm(k) in HARD):
            return k  # "..., the grey one, sorry." / "..., the curtain, I mean."
        last = self.mentions[-1] if self.mentions else None
        if self.norm(i) == "i" and last is not None and last.refines is not None and \
                self.last_np_end == i - 1 and not last.inner and (
                    k >= len(self.toks) or self.is_punct(k)):
            return k  # "the curtain, the green one I mean, ...": it confirms the refinement
        if self.topic_refused(i, k):
            return k
        if self.located_alternative_refused(i, k):
            return k
        return self.correct(k)

    def located_alternative_refused(self, i: int, k: int) -> bool:
        """"Drive over the foam roller, the steel roller next to it, no.": a bare "no" that
        ends the sentence after a listed object located by the one before it ("next to it",
        "beside it") refuses that object alone (issue 13, fresh22); the earlier one keeps
        its cue."""
        if self.norm(i) != "no" or k != i + 1 or not (k >= len(self.toks) or
                                                       self.norm(k) in HARD):
            return False
        if self.last_group_mode is None or self.last_group_mode[0] != Mode.TRAVERSE or \
                len(self.last_group) < 2:
            return False
        last = self.entries[self.last_group[-1]]
        j = next((j for j, t in enumerate(self.toks) if t.start >= last.span[1]), None)
        if j is None:
            return False
        words = [self.norm(x) for x in range(j, i)]
        if len(words) < 3 or words[-1] != "," or words[-2] not in ("it", "them") or not all(
                w in lx.POSTMODIFIER_PREPS or w in lx.NEXT_TO_WORDS or w == "to"
                for w in words[:-2]):
            return False
        cue = self.span_text(i, i)
        self.begin_group((Mode.AVOID, True, cue))
        last.traversable, last.cue = False, cue
        return True

    def topic_refused(self, i: int, k: int) -> bool:
        """A bare "no" after a topic-only clause that nothing corrects ("..., but the loose
        one by the desk, no.", "the towel next to it, no, it'll wrap round your wheels"):
        the answer to that topic, an avoid statement, not a correction of what came before.
        A noun phrase after it ("the rug, no, the mat") makes it a correction."""
        c = self.c
        if self.norm(i) != "no" or k != i + 1:
            return False
        topics = self.prev_topic_only
        if c.subjects and c.mode is None and not c.has_verb and self.last_np_end == i - 1 and \
                all(m in c.subjects for m in c.mentions):
            topics = list(c.subjects)  # "..., the silk one no."
        elif c.mentions or c.has_verb or c.subjects:
            return False
        if not topics:
            return False
        j = k
        while self.norm(j) in SOFT_PUNCT:
            j += 1
        nxt = self.norm(j)
        if nxt and nxt not in HARD and nxt not in lx.SUBJECT_PRONOUNS and \
                nxt not in lx.CONJUNCTIONS and nxt not in ("it", "they", "that", "this"):
            return False
        cue = self.span_text(i, i)
        self.begin_group((Mode.AVOID, True, cue))
        for m in topics:
            self.assign(m, False, cue)
        self.prev_topic_only = []
        c.subjects = []
        c.has_verb = True  # the clause said its piece: no bare-negation retraction
        return True

    def exclusion(self, i: int) -> int | None:
        """"not the Y", "instead of the Y": the next noun phrase is excluded."""
        k = self.match_exclusion(i)
        if k is None:
            return None
        first = i
        while self.norm(first) in SOFT_PUNCT:
            first += 1
        if first > i and self.c.mode in (Mode.TRAVERSE, Mode.AVOID) and \
                not self.c.cue_has_object:
            # "It's the fly screen you go through, not the glass door": the object-less cue
            # takes its topic before the excluded phrase takes the clause's place
            self.end_clause()
        self.exclude_cue = self.span_text(first, k - 1)
        return k

    def boundary(self, i: int) -> int | None:
        """A comma or conjunction: coordination or a new clause. "and" after "try"/"go"/
        "come" before a verb is no boundary ("don't try and get through it")."""
        if self.norm(i) == "and" and lx.lemma(self.norm(i - 1)) in lx.PSEUDO_COORD_VERBS and \
                lx.lemma(self.norm(i + 1)) in lx.KNOWN_LEMMAS:
            return i + 1
        if self.norm(i) in SOFT_PUNCT or self.norm(i) in lx.CONJUNCTIONS:
            return self.soft_boundary(i)
        if self.norm(i) in lx.TEMPORAL_SUBORDINATORS and (
                self.norm(i + 1) in lx.SUBJECT_PRONOUNS or self.norm(i + 1) == "it"):
            # "wait till it dries before you cross it", "before you go through the curtain,
            # check ...": a cue in a temporal clause is a condition; it states nothing
            self.new_clause(soft=True, start=i + 1)
            self.c.conditional = True
            return i + 1
        if self.norm(i) == "once" and (self.norm(i + 1) in lx.SUBJECT_PRONOUNS or self.norm(
                i + 1) in lx.DETERMINERS or self.norm(i + 1) in ("it", "it's", "they're")):
            # "cross the strip once the attendant waves you on": a clause of its own (the
            # adverb "once today" is no boundary); the gate reads it as a condition
            self.new_clause(soft=True, start=i + 1)
            return i + 1
        return None

    def subject_predicate(self, i: int) -> int | None:
        """An auxiliary after a subject: its predicate."""
        if self.c.subjects and self.norm(i) in lx.AUXILIARIES:
            return self.predicate(i)
        return None

    def obstacle_phrase(self, i: int) -> int | None:
        """"the chair (that is) in the way": an obstacle."""
        if self.norm(i) == "in" and self.norm(i + 1) == "the" and self.norm(i + 2) == "way":
            self.in_the_way(i)
            return i + 3
        return None

    def retraction(self, i: int) -> int | None:
        """"Scratch the hedge.": a retracting verb at a clause's start."""
        c = self.c
        k = self.match_phrase(i, lx.RETRACTION_PHRASES)
        while k is not None and self.norm(k) in ("now", "today", "yet", "currently"):
            k += 1  # "..., which it isn't now."
        if k is not None and not c.has_verb and not c.mentions and not c.subjects and (
                k >= len(self.toks) or self.is_punct(k) or self.norm(k) in lx.CONJUNCTIONS):
            if self.question_topic and self.answers_question(c):
                self.refuse_question_topic(self.span_text(i, k - 1))  # "The X? No way."
            self.retract_last()  # "Go through the curtain? Better not."
            c.has_verb = True
            return k
        if lx.lemma(self.norm(i)) in lx.RETRACTING_VERBS and not c.has_verb and \
                not c.mentions and not c.neg_signal and self.starts_np(i + 1):
            self.set_cue(Mode.AVOID, False, self.span_text(i, i))
            return i + 1
        return None

    def checklist_predicate(self, i: int) -> int | None:
        """"floor mats, traversable": see ``verbless_predicate``; "That curtain? Off
        limits.": an avoid predicate alone refuses the thing the question only named."""
        end = self.match_phrase(i, lx.AVOID_PREDICATES)
        if end is not None and self.norm(i - 1) == "?" and self.question_topic and \
                self.answers_question(self.c) and (
                    not self.norm(end) or self.norm(end) in HARD
                    or self.norm(end) in SOFT_PUNCT):
            self.refuse_question_topic(self.span_text(i, end - 1))
            self.c.has_verb = True
            return end
        return self.verbless_predicate(i)

    def run_on(self, i: int) -> int | None:
        """A run-on transcript: starts a new clause (consumes nothing)."""
        if self.run_on_clause(i):
            self.new_clause(soft=True, start=i)  # "avoid the chair go through the curtain"
        return None

    def bare_passive(self, i: int) -> int | None:
        """"the door must not be pushed;": a negated passive without its preposition states
        that the topic is not to be traversed (a positive one states nothing)."""
        n = self.norm(i)
        nxt = self.norm(i + 1)
        if n in lx.PASSIVE_TRAVERSE and self.norm(i - 1) in ("be", "been", "being") and (
                not nxt or nxt in HARD or nxt in SOFT_PUNCT) and self.negated_before(i):
            self.set_cue(Mode.TRAVERSE, True, self._cue_text(i, i))
            return i + 1
        lem = lx.lemma(n)
        if n != lem and lx.TRANSITIVE_CUES.get(lem) == Mode.AVOID and \
                self.norm(i - 1) in ("be", "been", "being") and (
                    not nxt or nxt in HARD or nxt in SOFT_PUNCT or nxt == "by"):
            # "the wet area is to be avoided (by the robot)": a caution about the topic
            self.set_cue(Mode.AVOID, False, self._cue_text(i, i))
            if nxt == "by":
                self.skip = (i + 1, self.agent_end(i + 1))
            return i + 1
        return None

    def agent_end(self, k: int) -> int:
        """End of a passive's agent phrase "by the robot" at ``k`` (the robot is no object)."""
        j = k + 1
        while j < len(self.toks) and not self.is_punct(j):
            j += 1
        return j

    def cue(self, i: int) -> int | None:
        """A cue phrase: sets the clause's cue. After "than" it is a comparison ("it's quicker
        than going all the way round"): it states nothing (issue 13, fresh22)."""
        if self.participle_modifier(i):
            return None  # "Hanging streamers in the doorway": a modifier, no verb
        k = self.match_cue(i)
        if k is not None and self.norm(i - 1) == "than" and \
                self.norm(i - 2) not in ("rather", "other"):
            self.c.conditional = True
        return k

    def preposition_rule(self, i: int) -> int | None:
        """A preposition outside a cue phrase."""
        if self.norm(i) in lx.PREPOSITIONS:
            return self.preposition(i)
        return None

    def number_suffix(self, i: int) -> int | None:
        """"the bed number three", "bay 4": the number names which one; the noun stays."""
        n = self.norm(i)
        if self.last_np_end == i - 1 and (n in lx.NUMBER_WORDS or n.isdigit() or (
                n in ("number", "no") and (self.norm(i + 1) in lx.NUMBER_WORDS or
                                          self.norm(i + 1).isdigit()))):
            k = i + 1 if n in lx.NUMBER_WORDS or n.isdigit() else i + 2
            self.last_np_end = k - 1
            if self.norm(k) == "'s" and self.starts_np(k + 1) and self.c.mentions and \
                    self.c.mentions[-1].role == Role.SUBJECT:
                # "bed seven's suction unit": the numbered noun is the possessor, no landmark
                m = self.c.mentions.pop()
                for lst in (self.c.subjects, self.sent_subjects, self.mentions):
                    if lst and lst[-1] is m:
                        lst.pop()
                inner = chunk_at(self.toks, k + 1, text=self.text)
                if inner is not None:
                    return self.noun_phrase(inner)
            return k
        return None

    def reference(self, i: int) -> int | None:
        """A reference word ("it", "them", "the red one"), not a demonstrative determiner
        ("that curtain")."""
        n = self.norm(i)
        if n in lx.INDEFINITE_PERSONS and self.c.mode in (Mode.TRAVERSE, Mode.AVOID) and \
                not self.c.cue_has_object:
            # "use the lift, and don't bump anyone": people, the cue's object; no landmark,
            # and no implicit object (the lift) either (issue 13, fresh23)
            self.c.cue_has_object = True
            self.last_np_end = i
            return i + 1
        demonstrative_det = n in ("that", "this", "those", "these") and i + 1 < len(self.toks) \
            and is_content(self.toks[i + 1])
        if n in lx.PRONOUNS_REF and not demonstrative_det:
            return self.pronoun(i)
        if n in ("her", "him") and (i + 1 >= len(self.toks) or self.is_punct(i + 1) or
                                    self.norm(i + 1) in lx.CONJUNCTIONS):
            # "the dog, she's friendly, just go around her": a person or an animal only
            living = [m for m in self.mentions if m.head in lx.LIVING_NOUNS and not m.inner]
            if living and self.c.mode == Mode.AVOID and not self.c.cue_has_object:
                self.last_np_end = i
                self.governed(replace(living[-1], via=self.toks[i].text), record=False)
            return i + 1
        return None

    def content_word(self, i: int) -> int | None:
        """A content word: a predicate adjective or noun after a copula, an unknown verb
        (after a subject pronoun, or before its object), else a noun phrase."""
        if not self.starts_np(i):
            return None
        c = self.c
        n = self.norm(i)
        if n in ("the", "a", "an", "my", "your", "our", "their", "his", "her") and \
                c.mode is None and not c.has_verb and c.mentions and \
                c.mentions[-1].role == Role.SUBJECT and not c.mentions[-1].inner and \
                self.last_np_end == i - 1:
            # "the drapes the decorators hung yesterday are fine": an object relative clause
            # without "that"; its noun phrases describe the subject before it
            c.modifier_of = c.mentions[-1]
            return self.inside_modifier(i)
        if n in ("the", "a", "an", "my", "your", "our", "their", "his", "her") and \
                c.cue_has_object and c.mentions and not c.mentions[-1].inner and \
                self.last_np_end == i - 1 and self.stranded_relative(i):
            # "go over the mat the cat sleeps on": an object relative clause without "that"
            # after a cue's object; its noun phrases describe that object
            c.modifier_of = c.mentions[-1]
            return self.inside_modifier(i)
        bare = n not in lx.DETERMINERS and n not in lx.QUANTIFIERS
        b = i  # skip degree adverbs back to the copula: "is way too dense"
        while self.norm(b - 1) in lx.DEGREE_ADVERBS or \
                self.norm(b - 1) in lx.PREDICATE_NOMINAL_SKIP or (
                    self.norm(b - 1).endswith("ly") and is_adverb(self.norm(b - 1))):
            b -= 1  # ... and -ly adverbs: "is freshly seeded"
        after_copula = (self.norm(b - 1) in COPULA or self.norm(b - 1) in NEG_COPULA or (
            self.norm(b - 1) == "not" and self.norm(b - 2) in COPULA)) and \
            self.norm(b - 2) not in lx.PRESENTATIVES and self.norm(b - 1) != "be" and \
            self.exclude_cue is None and not (  # "unless it's the fire hose": excluded
                b - 1 == c.start and self.norm(b - 1) in COPULA)
        # ("is the mat by the door okay to go over?": a question's subject, no predicate)
        one_word = i + 1 >= len(self.toks) or not is_content(self.toks[i + 1])
        if bare and one_word and self.norm(i - 1) in ("and", "or", "but") and \
                self.pred_adj_at == i - 2:
            self.pred_adj_at = i  # "is see-through and flimsy": another predicate adjective
            c.coord_ok = False
            return i + 1
        if after_copula and bare and is_participle(n):
            c.coord_ok = False  # "are meant to be pushed through": a passive, no adjective
            return i + 1
        if bare and is_participle(n) and self.norm(b - 1) in lx.PERFECT_AUXILIARIES:
            c.has_verb = True  # "the roll has fallen off the shelf": a perfect, no noun
            return i + 1
        if after_copula and bare and one_word and self.norm(b - 2) == "it" and \
                self.confirm_topic(i, i):
            return i + 1  # "See that felt drape? Go through, it's only felt."
        if after_copula and bare and one_word:
            c.coord_ok = False  # predicate adjective: "the vines are harmless"
            c.pred_adj = n
            self.pred_adj_at = i
            c.pred_too = c.pred_too or "too" in (self.norm(k) for k in range(b, i)) or \
                self.norm(b - 1) == "not"
            return i + 1
        if after_copula and n not in lx.PRONOUNS_REF:
            pred = chunk_at(self.toks, i, text=self.text)
            if pred is not None and self.norm(b - 2 if self.norm(b - 1) != "not" else b - 3) \
                    == "it" and self.cleft_relative(pred.last + 1):
                return self.cleft(pred, negated=self.norm(b - 1) == "not")
            shown = pred is not None and self.norm(b - 2) in ("that", "this") and \
                n in lx.DETERMINERS and pred.head not in ("one", "ones") and (
                    pred.clause_after or n in ("a", "an"))  # "that's a glass floor panel"
            # ("that's the fire blanket hanging there, leave it": a phrase introduced)
            describes_topic = pred is not None and not shown and \
                self.implicit_pending is not None and self.norm(b - 2) == "it" and \
                not pred.elliptical and pred.head not in ("one", "ones") and \
                not pred.clause_after
            if describes_topic and pred is not None and self.confirm_topic(pred.first,
                                                                           pred.last):
                # "See that bead screen by the till? Go on through, it's only plastic
                # beads.": the predicate describes the topic, which is the implicit object;
                # the predicate noun is no landmark of its own
                return pred.last + 1
            if describes_topic and pred is not None and self.unclear_topic is None and \
                    self.norm(pred.first) in ("a", "an"):
                # "Go straight through, it's only a bead curtain": with no topic, a predicate
                # with an article names the traversal's implicit object ("it's only plastic
                # beads", "it's just fabric" describe a material: no object)
                self.inherit, self.implicit_pending = self.implicit_pending, None
                return self.noun_phrase(pred)
            if pred is not None and not shown:
                # a predicate noun: "it's only paper", "it's Mr Bear"
                c.coord_ok = False
                return pred.last + 1
        if bare and self.last_np_end == i - 1 and self.norm(i + 1) in lx.SUBORDINATORS and \
                not n.endswith("s"):
            c.has_verb = True  # "the lids rattle when you pass them": the subject's verb
            return i + 1
        if bare and self.verb_position(i):
            c.has_verb = True  # "I misspoke", "do not attempt to": a verb, not a noun
            self.note_negated_verb(i)
            return i + 1
        subject = c.mode is None and not c.has_verb and not c.mentions
        np = chunk_at(self.toks, i, text=self.text, subject=subject)
        if np is not None and self.skip is not None and np.first < self.skip[0] <= np.last:
            # "give the cart room", "give the cart plenty of room": the berth phrase a cue
            # already read ends the object (issue 13, fresh24)
            np = chunk_at(self.toks[:self.skip[0]], i, text=self.text, subject=subject)
        if np is None:
            return None
        nxt = self.norm(np.last + 1)
        floating = nxt in ("all", "both", "each") and self.norm(np.last + 2) in lx.PREPOSITIONS
        if bare and not floating and (nxt in lx.DETERMINERS or nxt in lx.PRONOUNS_REF or (
                np.last == i and lx.lemma(nxt) in lx.KNOWN_LEMMAS and
                nxt not in ("'s", "'re") and nxt not in lx.AUXILIARIES)):
            if c.cue_has_object and self.norm(i - 1) in lx.CONJUNCTIONS:
                # "go through the beads and avoide the vase": an unknown verb after "and"
                # starts its own clause; the earlier cue does not reach its object
                self.new_clause(soft=True, start=i)
                c = self.c
            c.has_verb = True  # an unknown verb before its object: "ignore the X"
            self.note_negated_verb(i)
            return i + 1
        return self.noun_phrase(np)

    def stranded_relative(self, i: int) -> bool:
        """Whether the noun phrase at ``i`` starts a relative clause that ends in a stranded
        preposition ("the cat sleeps on,", "the kids play under."): the clause's verb may be
        read into the phrase ("cat sleeps"); an apposition ("the red one") is no clause."""
        np = chunk_at(self.toks, i, text=self.text)
        if np is None or np.elliptical or np.head in ("one", "ones"):
            return False
        k = np.last + 1
        while k < len(self.toks) and not self.is_punct(k) and \
                self.norm(k) not in lx.CONJUNCTIONS and k - np.last <= 4:
            if self.norm(k) in lx.PREPOSITIONS and (
                    k + 1 >= len(self.toks) or self.is_punct(k + 1) or
                    self.norm(k + 1) in lx.CONJUNCTIONS or self.norm(k + 1) in lx.COORD_WORDS):
                return True
            if self.norm(k) in lx.DETERMINERS:
                return False
            k += 1
        return False

    def cleft_relative(self, k: int) -> bool:
        """Whether a cleft's relative clause starts at ``k``: "that/which you ...", or a
        contact clause without the pronoun, "(it's the red mat) you drive over"."""
        if self.norm(k) in ("that", "which"):
            return self.norm(k + 1) in lx.SUBJECT_PRONOUNS
        nxt = self.norm(k + 1)
        return self.norm(k) in lx.SUBJECT_PRONOUNS and (
            nxt in lx.MODALS or lx.lemma(nxt) in lx.MOTION_VERBS
            or lx.lemma(nxt) in lx.TRANSITIVE_CUES)

    def cleft(self, np: NounPhrase, negated: bool) -> int:
        """"It's the pink drape that you go through", "It is the glass that you must avoid":
        the focused noun phrase is the object of the cue in the relative clause after it
        (read as the clause's subject, so the object-less cue takes it); "It's not the X
        that ..." states nothing traversable."""
        c = self.c
        m = Mention(np.name, np.head, np.modifiers, np.span, Role.SUBJECT)
        c.subjects.append(m)
        c.mentions.append(m)
        self.mentions.append(m)
        self.sent_subjects.append(m)
        if negated:
            c.forced_neg = True
        self.last_np_end = np.last
        # past "that": "you go through" follows
        return np.last + 2 if self.norm(np.last + 1) in ("that", "which") else np.last + 1

    def other_word(self, i: int) -> int:
        """Anything else: a verb (noted, with its negation), a locative adverb that keeps
        the noun before apposable ("the curtain there, the green one"), or a word that ends
        a coordination."""
        c = self.c
        n = self.norm(i)
        if n in lx.NEXT_TO_WORDS and self.last_np_end == i - 1 and self.norm(i + 1) == "to":
            self.last_np_end = i  # "the mat close to the oven": its location follows
            return i + 1
        if lx.lemma(n) in lx.KNOWN_LEMMAS:
            c.has_verb = True
            self.note_negated_verb(i)
        if n == "here" and self.last_np_end == i - 1 and c.mentions and c.mode is None and \
                (self.is_punct(i + 1) or self.norm(i + 1) in ("speaking", "again")):
            m = c.mentions[-1]
            k = next((k for k, t in enumerate(self.toks) if t.start == m.span[0]), None)
            if k is not None and (k == 0 or self.norm(k - 1) in HARD) and \
                    m.head in lx.SPEAKER_ROLE_NOUNS and len(c.mentions) == 1:
                # "Cleaner here, the floor rug ... is fine": the speaker introduces
                # themselves; no landmark, topic or subject (issue 13, fresh23)
                self.speaker(m)
                c.mentions.remove(m)
                self.last_np_end = i
                return i + 1
        if n in lx.LOCATIVE_ADVERBS and self.last_np_end == i - 1:
            self.last_np_end = i
            return i + 1
        if n in lx.TRANSPARENT_ADVERBS and self.last_np_end == i - 1 and (
                self.is_punct(i + 1) or i + 1 >= len(self.toks)):
            self.last_np_end = i  # "into the easel again, and the paint pots": a list
            return i + 1
        if n in lx.PREP_DEGREE_ADVERBS and self.last_np_end == i - 1 and \
                self.norm(i + 1) in lx.PREPOSITIONS:
            self.last_np_end = i  # "the mat just inside the door": still its location
            return i + 1
        c.coord_ok = False
        return i + 1


__all__ = ["Attachment"]
