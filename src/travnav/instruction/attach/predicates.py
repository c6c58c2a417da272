"""Cue attachment, layer 4: predicates about a subject.

What a clause says about its subject without a cue verb: "the curtain is traversable", "the
vase is fragile", "the woven one can be driven over; the shaggy one can't.", "the cables ...,
this is not allowed", "the route is via the flaps", "the strip curtain is the way through"
(``predicate``, ``path_predicate``); a checklist's verbless "floor mats, traversable"
(``verbless_predicate``); a gerund or infinitive subject ("Crossing the lawn is forbidden")
traversable only under a positive permission (``gerund_subject``); "the chair in the way".

Word lists: ``TRAVERSE_ADJECTIVES``, ``UNTRAVERSABLE_ADJECTIVES``, ``AVOID_ADJECTIVES``,
``PERMISSION_ADJECTIVES``, ``OBSTACLE_NOUNS``, ``PATH_NOUNS``.
"""

from __future__ import annotations

from travnav.instruction import lexicon as lx
from travnav.instruction.attach.corrections import CorrectionRules
from travnav.instruction.attach.state import (
    COPULA,
    HARD,
    NEG_COPULA,
    SOFT_PUNCT,
    Mention,
)
from travnav.instruction.matching import singular
from travnav.instruction.roles import LANDMARK_MODES, Mode, Role


class PredicateRules(CorrectionRules):
    """Layer: predicates about a subject (see the module docstring)."""

    def predicate(self, i: int) -> int | None:
        """After a subject: 'is traversable', 'is fragile', 'is not', 'is fine to ...'."""
        c = self.c
        if self.norm(i - 1) not in ("you", "we", "they", "i"):
            c.predicated = True  # the subject's own predicate, not "the X you can ..."
        j = i
        is_copula = self.norm(i) in COPULA or self.norm(i) in NEG_COPULA
        neg = self.norm(i) in lx.NEGATORS  # "isn't", "can't"
        nxt = self.norm(i + 1)
        if (neg or c.forced_neg) and not is_copula and (
                not nxt or nxt in HARD or nxt in SOFT_PUNCT):
            # "the shaggy one can't.", "neither rug can.": an elided negated predicate
            cue = self.span_text(i, i)
            self.begin_group((Mode.AVOID, True, cue))
            for m in c.subjects:
                self.assign(m, False, cue)
            c.subjects = []
            return i + 1
        if neg and not is_copula:
            return None  # "can't be crossed": the cue that follows finds the negation
        elided_end = i + 1 if nxt == "be" else i
        elided_next = self.norm(elided_end + 1)
        if not neg and not c.forced_neg and self.norm(i) in ("can", "may") and (
                not elided_next or elided_next in HARD or elided_next in SOFT_PUNCT) and \
                c.subjects and \
                not any(m.head in lx.LIVING_NOUNS for m in c.subjects):
            # "the glass door must never be pushed through; the curtain can (be).": an
            # elided permission, read like "X is fine" (only as a negated traversal's
            # contrast)
            return self.bare_permission(i, elided_end)
        j = i + 1
        if self.norm(j) in lx.NEGATORS:
            neg = True
            j += 1
        nj = self.norm(j)
        if is_copula and (nj in HARD or nj in SOFT_PUNCT or nj in lx.CONJUNCTIONS or not nj) \
                and neg and self.denies_problem(i):
            # "Is the puzzle mat a problem for you? It isn't, ...": the problem is denied,
            # nothing is said against the thing, and no negation carries on (issue 13,
            # fresh23)
            c.subjects = []
            c.neg_signal = False
            c.has_verb = c.denied_problem = True
            return j
        if is_copula and (nj in HARD or nj in SOFT_PUNCT or nj in lx.CONJUNCTIONS or not nj) \
                and neg:
            self.begin_group((Mode.AVOID, True, self.span_text(i, j - 1)))
            for m in c.subjects:
                self.assign(m, False, self.span_text(i, j - 1))
            c.subjects = []
            return j
        if is_copula and not neg and self.norm(j) == "what" and c.subjects and (
                self.norm(j + 1) == "you" or (self.norm(j + 1) in lx.CONTRACTED_PRONOUNS
                                              and self.norm(j + 1).startswith("you"))):
            # "the rubber mat is what you (can) drive over": a pseudo-cleft; the cue that
            # follows without an object applies to the subject (as after "is fine to")
            return j + 1
        if is_copula and self.norm(j) in ("how", "where", "what", "why", "when") and c.subjects:
            # "the tunnel curtain is how the players come out": the clause describes it
            return self.inner_until_break(j + 1)
        if is_copula and self.norm(j) in lx.POSTMODIFIER_PREPS and self.norm(j) != "of":
            for m in c.subjects:
                m.located = True  # "the lamp is behind the curtain": a location, no statement
        ja = j
        while self.norm(ja) in lx.AVOID_PREDICATE_ADVERBS:
            ja += 1  # "is also off limits"
        jf = ja + 1 if self.norm(ja) == "for" and self.norm(ja + 1) == "the" else ja
        if is_copula and not neg and self.norm(ja) == "for" and (
                self.norm(jf + 1) in lx.LIVING_NOUNS and (
                    singular(self.norm(jf + 1)) != self.norm(jf + 1)
                    or self.norm(jf + 1) in ("staff", "people", "children", "men", "women"))) \
                and self.norm(jf + 2) in ("only", "", *HARD, *SOFT_PUNCT):
            # "the turnstiles are for people", "the stairs are for staff only", "the gate is
            # for the porters": for others, not the robot
            end_ = jf + 2 + (self.norm(jf + 2) == "only")
            cue = self.span_text(i, end_ - 1)
            self.begin_group((Mode.AVOID, False, cue))
            for m in c.subjects:
                # a permission later in the sentence decides ("..., and you're allowed to
                # drive under it")
                self.assign(m, False, cue, descriptive=True)
            c.subjects = []
            c.mode = None
            return end_
        if is_copula and neg and self.norm(ja) == "for" and (
                self.norm(jf + 1) in lx.AGENT_NOUNS or self.norm(jf + 1) in ("you", "machines")) \
                and self.norm(jf + 2) in ("", *HARD, *SOFT_PUNCT):
            # "the bouncy castle is not for robots!" (issue 13, fresh22): not for the robot
            end_ = jf + 2
            cue = self.span_text(i, end_ - 1)
            self.begin_group((Mode.AVOID, False, cue))
            for m in c.subjects:
                self.assign(m, False, cue)
            c.subjects = []
            c.mode = None
            return end_
        if is_copula and not neg and (end := self.match_phrase(ja, lx.AVOID_PREDICATES)):
            cue = self.span_text(i, end - 1)  # "is off limits", "is out of bounds"
            self.begin_group((Mode.AVOID, False, cue))
            for m in c.subjects:
                self.assign(m, False, cue)
            c.subjects = []
            c.mode = None
            return end
        if is_copula:
            k = j
            while self.norm(k) in ("a", "an", "no", "very", "really", "quite", "totally",
                                   "completely", "easily", "safely") or (
                    self.norm(k) in ("all", "both") and k == j):  # "are all slippery"
                if self.norm(k) == "no":
                    neg = not neg
                k += 1
            word = self.norm(k)
            # "is fine any time": a bare permission that holds whenever
            kk = k + 2 if (self.norm(k + 1), self.norm(k + 2)) == ("any", "time") else \
                k + 1 if self.norm(k + 1) == "anytime" else k
            mode = None
            if word in lx.TRAVERSE_ADJECTIVES:
                mode = Mode.TRAVERSE
            elif (word in lx.AVOID_ADJECTIVES or word in lx.UNTRAVERSABLE_ADJECTIVES) and not (
                    word in lx.STUCK_ADJECTIVES and self.norm(k + 1) in lx.OPEN_WORDS):
                mode = Mode.AVOID  # ("the gate's jammed open": no obstacle)
            elif word in lx.OBSTACLE_NOUNS or (
                    self.norm(k + 1) in lx.OBSTACLE_NOUNS and word not in lx.PREDICATE_SKIP):
                k += 0 if word in lx.OBSTACLE_NOUNS else 1  # "a trip hazard", "a fire risk"
                mode = Mode.TRAVERSE if neg else Mode.AVOID
                neg = False
            elif word in lx.BARE_PERMISSION and not neg and (
                    not self.norm(kk + 1) or self.norm(kk + 1) in HARD
                    or self.norm(kk + 1) in SOFT_PUNCT
                    or self.norm(kk + 1) in lx.TRAILING_CONTRAST):
                return self.bare_permission(i, kk)
            elif word in lx.PERMISSION_ADJECTIVES and neg and (
                    not self.norm(k + 1) or self.norm(k + 1) in HARD
                    or self.norm(k + 1) in SOFT_PUNCT):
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
        while self.norm(j) in lx.PATH_ADJECTIVES and self.norm(j + 1) not in lx.TRAVERSE_PREPS:
            j += 1  # "the only way across"
        located = self.norm(j + 2) in ("the", "a", "an", "those", "these")
        if self.norm(j) in lx.PATH_NOUNS and self.norm(j + 1) in ("through", "across", "over",
                                                                 "under") and (
                not self.norm(j + 2) or self.norm(j + 2) in HARD or
                self.norm(j + 2) in SOFT_PUNCT or located):
            cue = self.span_text(k, j + 1)
            neg_ = self.negated_before(k)
            self.begin_group((Mode.TRAVERSE, neg_, cue))
            for m in c.subjects:
                if m.head not in lx.PATH_NOUNS:
                    self.assign(m, not neg_ and not c.forced_neg, cue, explicit=True)
            c.subjects = []
            if located:  # "the cable ramp is the way over the leads": the leads locate it
                c.mode, c.cue_has_object, c.coord_ok = Mode.LOC, True, False
            return j + 2
        return None

    def verbless_predicate(self, i: int) -> int | None:
        """A checklist's verbless predicate after its subject and a comma, colon or dash:
        "curtain to bay three, traversable; floor mats, not traversable". Only the
        traversability words themselves ("traversable", "passable", "impassable", ...) and
        only for a subject that nothing else has been said about."""
        neg_ = self.norm(i) in ("not", "non")
        k = i + 1 if neg_ else i
        word = self.norm(k)
        phrase_end = self.match_phrase(i, lx.AVOID_PREDICATES)
        if phrase_end is not None:  # "the keeper-only gate: not for you"
            neg_, k, word = True, phrase_end - 1, "untraversable"
        if word not in lx.TRAVERSE_ADJECTIVES and word not in lx.UNTRAVERSABLE_ADJECTIVES:
            return None
        before = self.norm(i - 1)
        if before not in SOFT_PUNCT and before != ":":
            return None
        nxt = self.norm(k + 1)
        if nxt and nxt not in HARD and nxt not in SOFT_PUNCT:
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

    def denies_problem(self, i: int) -> bool:
        """The elided negated copula at ``i`` ("It isn't", "They're not") opens the sentence
        right after a question that asks whether its subject is a problem ("Is the puzzle mat
        a problem for you?", "Are the cables an issue?"): it denies the problem."""
        k = i - 1
        if self.norm(k) not in ("it", "they", "that"):
            return False
        if self.norm(k - 1) != "?":
            return False
        q = k - 2
        while q >= 0 and self.norm(q) not in HARD:
            q -= 1
        words = [self.norm(x) for x in range(q + 1, k - 1)]
        return bool(words) and words[0] in ("is", "are", "isn't", "aren't") and \
            bool(set(words) & lx.PROBLEM_NOUNS)

    def gerund_subject(self, m: Mention, k: int) -> bool:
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
        while self.norm(j) in lx.AUXILIARIES and self.norm(j) not in lx.NEGATORS:
            j += 1
        phrase_end = self.match_phrase(j, lx.PERMISSION_PHRASES)
        if phrase_end is not None:  # "is no bother", "is a piece of cake"
            return self.gerund_statement(m, k, phrase_end - 1, True)
        j = k
        while self.norm(j) in lx.AUXILIARIES or self.norm(j) in lx.NEGATORS or self.norm(j) in (
                "a", "an", "no", "totally", "perfectly", "completely", "absolutely", "really",
                "quite", "strictly", "very", "generally", "usually", "always"):
            if self.norm(j) in lx.NEGATORS or self.norm(j) == "no":
                neg = not neg
            j += 1
        word = self.norm(j)
        permitted = not neg and (word in lx.PERMISSION_ADJECTIVES or
                                 word in lx.TRAVERSE_ADJECTIVES)
        return self.gerund_statement(m, k, j, permitted)

    def gerund_statement(self, m: Mention, k: int, j: int, permitted: bool) -> bool:
        """Record the gerund subject's statement: its predicate runs from ``k`` to ``j``."""
        c = self.c
        assert c.mode is not None
        m.role = Role.of(c.mode)
        self.begin_group((c.mode, c.neg, c.cue))
        cue = f"{c.cue} ... {self.span_text(k, min(j, len(self.toks) - 1))}"
        self.assign(m, c.mode == Mode.TRAVERSE and not c.neg and permitted, cue, explicit=True)
        c.mentions.append(m)
        self.mentions.append(m)
        c.mode, c.cue_has_object, c.coord_ok = None, True, False
        return True

    def in_the_way(self, i: int) -> None:
        """'the chair (that is) in the way': an obstacle."""
        ms = [m for m in self.c.mentions if m.role in (Role.SUBJECT, Role.NONE)]
        if ms:
            self.begin_group((Mode.AVOID, False, "in the way"))
            self.assign(ms[-1], False, self.span_text(i, i + 2))


__all__ = ["PredicateRules"]
