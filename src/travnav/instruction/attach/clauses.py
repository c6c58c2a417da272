"""Cue attachment, layer 5: clause boundaries.

Where one clause ends and the next begins, and what crosses the boundary:

- commas and conjunctions either coordinate objects of one cue ("the curtain and the grass")
  or start a clause (``soft_boundary``), which then keeps the verb ("walk through the mist
  then past the statue"), a carried negation ("Never, ever go ..."), a contrast ("but");
- a phrase with its own subject or predicate after "and" is a new clause
  (``new_subject_ahead``), as is a dislocated topic resumed by a pronoun ("..., and the play
  tunnel, just drive through it": ``resumptive_ahead``);
- a relative clause between commas (", which the gardener uses,") describes its noun and
  the main clause goes on after it (``nonrestrictive_relative``);
- a participle, relative or location phrase after a noun ("hanging from the ceiling near
  the exit sign") holds *inner* nouns: never landmarks, topics or antecedents
  (``inside_modifier``);
- a transcript's run-on "do not go through X go through Y" splits at the second imperative
  (``run_on_clause``);
- a clause that only negates ("Absolutely not.") retracts the latest statement
  (``new_clause``).
"""

from __future__ import annotations

from travnav.instruction import lexicon as lx
from travnav.instruction.attach.predicates import PredicateRules
from travnav.instruction.attach.state import (
    COORD_WORDS,
    HARD,
    SOFT_PUNCT,
    Clause,
    Mention,
)
from travnav.instruction.chunker import (
    chunk_at,
    is_content,
    speech_clause_at,
)
from travnav.instruction.roles import LANDMARK_MODES, Mode, Role


class ClauseRules(PredicateRules):
    """Layer: clause boundaries (see the module docstring)."""

    def pointing_topic(self) -> tuple[Mention, bool] | None:
        """The thing the sentence that ends here only points at ("See that bead screen by
        the till?", "That drape over there."): its one outer noun phrase, with a
        demonstrative, after nothing but a verb of seeing; it states nothing. Returned with
        whether no other noun of the sentence could be meant (a location noun could)."""
        ms = self.mentions[self.sent_first_mention:]
        if any(m.role not in (Role.SUBJECT, Role.NONE, Role.LOC) for m in ms):
            return None
        outer = [m for m in ms if not m.inner and m.role != Role.LOC]
        if len(outer) != 1 or self.c.neg or self.c.neg_signal:
            return None
        m = outer[0]
        k = next((k for k, t in enumerate(self.toks) if t.start >= m.span[0]), None)
        if k is None or k < 1 or self.norm(k - 1) not in lx.DEMONSTRATIVES:
            return None
        j = k - 1
        while j > 0 and self.norm(j - 1) not in HARD:
            j -= 1
        lead = tuple(self.norm(x) for x in range(j, k - 1))
        if lead not in lx.POINTING_LEADS:
            return None
        if any(self.norm(x) in SOFT_PUNCT or self.norm(x) in lx.AUXILIARIES or
               self.norm(x) in lx.PRONOUNS_REF for x in range(k, self.pos)):
            return None  # "See that X, is it safe?": more than a pointing
        others = [o for o in ms if o is not m and o.role != Role.AGENT and not o.describes
                  and o.head not in lx.GROUND_NOUNS]
        return m, not others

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
        pending = bare or (old.carry_neg and (old.mode in (None, Mode.LOC) or (
            not old.cue_has_object and not old.mentions))) or (
            soft and self.norm(self.pos - 1) in lx.NEGATORS and old.mode in (None, Mode.LOC)
            and not old.denied_problem)
        # ... and a clause that ends in its negator: "The unit shall not, at any time, cross"
        if bare and self.norm(old.start + 1) in lx.NEG_COPULA and \
                self.denies_problem(old.start + 1):
            # "Are the rubber mats a problem? They aren't, so drive over them": the problem
            # is denied, nothing is (issue 13, fresh23)
            bare = pending = False
        if bare and self.prev_topic_only:
            # "the metal flaps, absolutely not.": the bare negation is about that topic
            cue = self.span_text(old.start, max(old.start, self.pos - 1))
            self.begin_group((Mode.AVOID, True, cue))
            for m in self.prev_topic_only:
                self.assign(m, False, cue)
            bare = pending = False
        elif bare and self.answers_question(old) and self.question_topic:
            # "The bouncy castle? Absolutely not.": the refusal is about the thing asked about
            self.refuse_question_topic(self.span_text(old.start, max(old.start, self.pos - 1)))
        elif bare and (not soft or self.sentence_content or self.answers_question(old)):
            self.retract_last()  # ... also "Through the hatch? Absolutely not, ..."

        # ... a located topic too: "the towel next to it, no"
        self.prev_topic_only = list(old.subjects) if (
            soft and old.subjects and not old.has_verb and old.mode in (None, Mode.LOC)) else []
        if old.mentions or old.subjects or old.mode in LANDMARK_MODES:
            self.sentence_content = True
        if not soft:
            self.question_topic = list(old.subjects) if (
                self.norm(start - 1) == "?" and old.subjects and not old.has_verb
                and old.mode in (None, Mode.LOC) and not old.neg_signal
                and all(m in old.subjects for m in old.mentions)
                and not any(m.name.lower() in self.entries for m in old.subjects)) else []
            self.pointed = self.pointing_topic()
            self.unclear_topic = None
            self.sentence_content = False
            self.implicit_pending = None
            heading = self.norm(start - 1) == ":" and self.norm(start) in lx.DETERMINERS \
                and bool(old.subjects) and not old.has_verb and old.mode in (None, Mode.LOC) \
                and not old.neg_signal and all(m in old.subjects for m in old.mentions) \
                and all(m.head in lx.HEADING_NOUNS for m in old.subjects)
            if heading:
                # "Greenhouse: the seed trays ...", "Kids' corner: the foam letters ...": a
                # heading of an area or a note names the scene, not a topic (an area is never
                # what a pronoun or implicit object means); what follows the colon is read
                # alone
                for m in old.subjects:
                    m.inner, m.role = True, Role.LOC
            if self.norm(start - 1) != ":" or heading:  # "Curtains: go through." keeps its
                self.sent_subjects = []                # topic
                self.sent_first_mention = len(self.mentions)
        self.c = Clause(start=start)
        self.c.carry_neg = soft and pending
        if not soft:
            self.sentence_negated = False
        elif self.sentence_negated:
            self.c.forced_neg = True

    def refuse_question_topic(self, cue: str) -> None:
        """The thing the previous sentence only asked about ("That curtain?") is refused by
        a bare answer ("No.", "Off limits.", "No way, ..."): untraversable."""
        self.begin_group((Mode.AVOID, True, cue))
        for m in self.question_topic:
            m.role = Role.AVOID
            self.assign(m, False, cue)
        self.question_topic = []

    def answers_question(self, old: Clause) -> bool:
        """Whether the clause ``old`` opens the sentence right after a question: a bare
        negation there answers it ("Through the hatch? Absolutely not, the hatch is ...")."""
        return old.start > 0 and self.norm(old.start - 1) == "?"

    def soft_boundary(self, i: int) -> int:
        """Comma/conjunction: coordination when a noun phrase follows, else a new clause."""
        j = i
        words = []
        while j < len(self.toks) and (self.norm(j) in SOFT_PUNCT or self.norm(j) in
                                      lx.CONJUNCTIONS or (self.norm(j) == "well"
                                                          and self.norm(j - 1) == "as")):
            if j > i and self.match_correction(j) is not None:
                break  # ", or rather, the grass": the correction handles it
            words.append(self.norm(j))
            j += 1
        if words and set(words) <= SOFT_PUNCT and self.norm(j) in ("which", "who") and \
                self.last_np_end == i - 1 and self.mentions and not self.states_cue(j):
            return self.nonrestrictive_relative(j)
        if "but" in words and self.norm(j) == "also":
            words = [w for w in words if w != "but"] + ["and"]  # "not only X, but also Y"
            j += 1
        if set(words) <= SOFT_PUNCT | {"but"} and self.norm(j) in ("only", "just") and \
                self.c.mode == Mode.TRAVERSE and self.c.cue_has_object and \
                self.last_np_end == i - 1 and self.restricting_one(j + 1):
            # "allowed on the play mat but only the alphabet one": the cue's object narrowed
            # to the "one" phrase, which restates it (the less specific name then goes)
            self.c.coord_ok = True
            return j + 1
        k = j
        while self.norm(k) in lx.PARENTHETICAL or self.norm(k) in SOFT_PUNCT:
            k += 1
        if self.c.subjects and set(words) <= (SOFT_PUNCT | lx.PARENTHETICAL) and \
                self.norm(k) in lx.AUXILIARIES:
            if self.c.from_exclusion and set(words) <= SOFT_PUNCT:
                # "the felt flap, not the glass door, is fine to go through": the exclusion
                # was a parenthesis; the subject's predicate is a clause of its own, out of
                # the exclusion's negation
                subjects = [m for m in self.c.subjects if m.role != Role.AVOID]
                self.new_clause(soft=True, start=k)
                self.c.subjects = subjects
                self.sent_subjects = [m for m in self.sent_subjects if m.role != Role.AVOID]
            return k  # "the metal partition, though, is not passable": one clause
        coordinating = all(w in SOFT_PUNCT or w in COORD_WORDS or w in ("as", "well")
                           for w in words) and self.match_phrase(j, lx.RETRACTION_PHRASES) is None
        # ("..., said no one ever": a retraction, no coordinated object)
        if coordinating and self.starts_np(j) and self.match_correction(j) is None and \
                self.last_np_end == i - 1:
            # a list: "the curtain and the grass", "the boxes and the crates, go round them"
            self.coord_marks.append((self.toks[i].start, bool(set(words) & {"and", "or"})))
        if self.c.from_exclusion and not set(words) & {"and", "or", "nor"}:
            coordinating = False  # "not the glass door, the plastic one": the alternative
        if coordinating and self.new_subject_ahead(j):
            coordinating = False  # "..., and the balloons by the window you can nudge through"
        if coordinating and self.np_then_np(j):
            coordinating = False  # "... and a void the box": two noun phrases, no object
        if coordinating and self.c.coord_ok and self.starts_np(j) and \
                self.match_correction(j) is None:
            self.c.coord_ok = False
            if "nor" in words:
                self.c.forced_neg = True
            return j  # keep the cue: "the curtain and the grass"
        old = self.c
        dangling_caution = old.mode == Mode.AVOID and not old.cue_has_object and \
            not old.subjects and not self.topics()  # a topic takes it: "X is live, so keep off"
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

    def restricting_one(self, j: int) -> bool:
        """An elliptical "the X one(s)" at ``j`` with nothing after it in its clause."""
        np = chunk_at(self.toks, j, text=self.text)
        if np is None or not (np.head in ("one", "ones") or np.elliptical) or \
                (not np.modifiers and not np.elliptical):
            return False
        k = np.last + 1
        return k >= len(self.toks) or self.norm(k) in HARD or self.norm(k) in SOFT_PUNCT or \
            self.norm(k) in lx.CONJUNCTIONS or self.norm(k) in ("not", "never")

    def new_subject_ahead(self, j: int) -> bool:
        """Whether the phrase from ``j`` to the next comma has its own subject and modal
        ("the balloons floating by the window you can nudge through") or its own predicate
        ("..., and the cable protector on the floor is fine to drive over"): a new clause,
        not a coordinated object."""
        np0 = chunk_at(self.toks, j, text=self.text)
        if np0 is not None and np0.head in lx.LIVING_NOUNS and \
                self.norm(np0.last + 1) in lx.ACTIVITY_VERBS and \
                self.norm(np0.last + 2) in lx.PREPOSITIONS:
            return True  # "don't go near the desk, people lean on it": their own clause
        k = j
        while k + 1 < len(self.toks) and self.norm(k) not in HARD and \
                self.norm(k) not in SOFT_PUNCT:
            if k > j and self.norm(k) in ("you", "we", "it", "they") and \
                    self.norm(k + 1) in lx.AUXILIARIES and self.norm(k - 1) not in \
                    lx.PREPOSITIONS:
                return True
            if k > j and ((self.c.cue_has_object and self.c.mode is not None) or
                          self.c.neg_verb is not None) and \
                    self.norm(k) in lx.AUXILIARIES and self.norm(k) not in lx.NEGATORS \
                    and self.norm(k) not in ("do", "does", "did") and self.norm(k - 1) not in \
                    lx.RELATIVE_PRONOUNS and self.norm(k - 1) not in lx.PRONOUNS_OTHER and \
                    (is_content(self.toks[k - 1]) or self.norm(k - 1).isdigit() or (
                        self.norm(k - 1) in ("it", "them") and
                        self.norm(k - 2) in lx.PREPOSITIONS)) and \
                    self.norm(k + 1) not in HARD and \
                    self.norm(k + 1) not in SOFT_PUNCT and self.norm(k + 1) not in \
                    lx.CONJUNCTIONS:
                return True  # "the Y (on the floor) is ...", not "the watering can."
            k += 1
        if self.norm(k) not in SOFT_PUNCT:
            return False
        np = chunk_at(self.toks, j, text=self.text)
        return np is not None and np.last == k - 1 and self.resumptive_ahead(k + 1)

    def np_then_np(self, j: int) -> bool:
        """Whether a noun phrase at ``j`` is followed at once by another one with a
        determiner ("and a void the box", a transcript's "avoid"): a misheard verb, so the
        phrase is no coordinated object of the earlier cue."""
        if not self.starts_np(j) or self.norm(j) in lx.PRONOUNS_REF:
            return False
        np = chunk_at(self.toks, j, text=self.text)
        return np is not None and self.norm(np.last + 1) in ("the", "a", "an", "this", "that")

    def resumptive_ahead(self, m: int) -> bool:
        """Whether the clause from ``m`` (after a parenthetical such as "honestly,") is a cue
        whose object is "it"/"them": "..., and the play tunnel, just drive through it" makes
        "the play tunnel" a dislocated topic, not another object of the earlier cue."""
        while self.norm(m) in SOFT_PUNCT or (
                self.norm(m + 1) in SOFT_PUNCT and (self.norm(m) in lx.INTERJECTIONS or
                                                     self.norm(m) in lx.PARENTHETICAL or
                                                     self.norm(m) in lx.ADVERBS)):
            m += 1 if self.norm(m) in SOFT_PUNCT else 2
        seen_cue = False
        while m < len(self.toks) and self.norm(m) not in HARD and \
                self.norm(m) not in SOFT_PUNCT:
            if self.cue_word(m):
                seen_cue = True
            elif seen_cue and self.norm(m) in ("it", "them", "that", "those") and (
                    self.is_punct(m + 1) or m + 1 >= len(self.toks)):
                return True  # ("..., and the dog bed, you can drive over that")
            elif seen_cue and self.norm(m) in ("it", "them"):
                return True
            m += 1
        return False

    def cue_word(self, m: int) -> bool:
        """Token ``m`` starts a cue: a motion verb before its preposition, a transitive
        traversal/caution verb, or a whole phrase cue ("keep clear of")."""
        lem = lx.lemma(self.norm(m))
        if lem in lx.MOTION_VERBS and (self.norm(m + 1) in lx.TRAVERSE_PREPS or
                                       self.norm(m + 1) in lx.AROUND_PREPS or
                                       self.norm(m + 1) in lx.SURFACE_PREPS or
                                       self.norm(m + 1) in lx.PREP_SKIP_ADVERBS):
            return True
        if lx.TRANSITIVE_CUES.get(lem) in LANDMARK_MODES:
            return True
        return any(p[0] == lem and all(self.norm(m + k) == p[k] for k in range(1, len(p)))
                   and lx.PHRASE_CUES[p] in LANDMARK_MODES for p in lx.PHRASE_CUES)

    def nonrestrictive_relative(self, j: int) -> int:
        """", which is only there to keep birds out," / ", which the gardener uses,": a
        relative clause between commas describes the noun before it; its nouns are inner
        locations (never landmarks, topics or antecedents) and the clause around it goes on
        after the closing comma as if the relative clause were not there."""
        k = self.inner_until_break(j + 1)
        self.last_np_end = -2
        if self.norm(k) in SOFT_PUNCT:
            return k + 1  # the closing comma: the main clause goes on
        return k

    def states_cue(self, j: int) -> bool:
        """Whether the phrase from ``j`` to the next comma holds a cue verb or a
        traversability word (", which you can drive through,": a statement, read as usual)."""
        k = j
        while k < len(self.toks) and self.norm(k) not in HARD and \
                self.norm(k) not in SOFT_PUNCT:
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

    def inside_modifier(self, i: int) -> int | None:
        """Tokens of a participle/relative clause ("hanging from the ceiling near the exit
        sign", "that separates the two beds") or a location phrase ("next to the window")
        that modifies a noun: their noun phrases are locations, never landmarks or topics.
        Returns None where the phrase ends (a comma, a conjunction, the predicate's
        auxiliary) and the token is read as usual."""
        c = self.c
        n = self.norm(i)
        if n in SOFT_PUNCT or (n in lx.CONJUNCTIONS and n not in lx.COMPARISON_WORDS) or \
                n in HARD:
            if n == "and" and c.postmod_of is not None and c.mode == Mode.LOC and \
                    c.cue is not None and c.postmod_of.role == Role.AVOID and not c.neg:
                # "avoid the pigeons on the platform and the yellow line": the caution's
                # list goes on after its object's location (the safe reading)
                c.mode, c.coord_ok = Mode.AVOID, True
            c.modifier_of = c.postmod_of = None
            return None
        if n in lx.AUXILIARIES and self.norm(i - 1) not in lx.RELATIVE_PRONOUNS:
            head = c.modifier_of or c.postmod_of
            c.modifier_of = c.postmod_of = None
            if head is not None:
                self.make_subject(head)
            return None  # predicate() reads the auxiliary
        if n in lx.REPORTING_VERBS and c.postmod_of is not None and \
                (c.postmod_of in c.subjects or c.postmod_of.inner) and \
                c.mode in (None, Mode.LOC) and \
                speech_clause_at(self.toks, i + 1):
            # "Jo from estates says the grass matting ...", "the porter from facilities told
            # me ...", "Jo from estates says go over it": the speaker's location phrase ends at
            # the reporting verb; what is reported is read as usual
            head = c.postmod_of
            c.modifier_of = c.postmod_of = None
            self.speaker(head)
            self.new_clause(soft=True, start=i + 1)
            return i + 1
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

    def speaker(self, m: Mention) -> None:
        """``m`` says what follows ("Jo from estates says ...", "the day staff said ..."): a
        person, never a landmark, topic or antecedent (issue 13, fresh22)."""
        m.inner, m.role = True, Role.LOC
        for lst in (self.c.subjects, self.sent_subjects):
            if m in lst:
                lst.remove(m)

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


__all__ = ["ClauseRules"]
