"""Cue attachment, layer 6: cues and their explicit objects.

Cue phrases (``match_cue``: motion verb + preposition, transitive cues, phrase cues,
"careful of", "give X a wide berth"; a particle after its pronoun, "push it through"),
prepositions whose meaning depends on the clause's verb (``preposition``), pronouns
(``pronoun``: the antecedent takes the cue's role; "the X one" takes the antecedent's head),
noun phrases (``noun_phrase`` -> ``governed``: the role the current cue gives), possessives,
and negated verbs that are no cue ("do not ram the door": ``note_negated_verb``).

Word lists: ``MOTION_VERBS``, ``TRAVERSE_PREPS``, ``AROUND_PREPS``, ``GOAL_PREPS``,
``TRANSITIVE_CUES``, ``PHRASE_CUES``, ``CAREFUL_WORDS``.
"""

from __future__ import annotations

from dataclasses import replace

from travnav.instruction import lexicon as lx
from travnav.instruction.attach.clauses import ClauseRules
from travnav.instruction.attach.state import (
    COPULA,
    HARD,
    PREP_SKIP_ADVERBS,
    SOFT_PUNCT,
    Mention,
)
from travnav.instruction.chunker import (
    NounPhrase,
    chunk_at,
    is_content,
    is_participle,
    placeholder_named,
    speech_clause_at,
)
from travnav.instruction.matching import singular
from travnav.instruction.roles import LANDMARK_MODES, Mode, Role
from travnav.instruction.segment import vocabulary
from travnav.names import normalise


def contrastable(word: str) -> bool:
    """An attribute "the X one" replaces rather than keeps: a colour, size, side or state,
    also inside a compound ("left-hand", "dark-blue", "near-side") or compared ("lighter",
    "heaviest")."""
    w = word.lower()
    return w in lx.ELLIPTICAL_ADJECTIVES or w in lx.COMMON_ADJECTIVES or any(
        part in lx.ELLIPTICAL_ADJECTIVES for part in w.split("-")) or any(
        b in lx.ELLIPTICAL_ADJECTIVES or b in lx.COMMON_ADJECTIVES for b in lx.adjective_bases(w))



def _kind(word: str) -> int | None:
    """Index of the attribute kind of ``word`` (colour, size, side, pattern; materials
    last), else None."""
    w = word.lower()
    kinds = (*lx.ATTRIBUTE_KINDS, lx.MATERIAL_WORDS)
    for k, kind in enumerate(kinds):
        if w in kind or any(b in kind for b in lx.adjective_bases(w)):
            return k
    return None


def _ordered(modifiers: list[str]) -> list[str]:
    """Modifiers in English order: side, size, pattern, colour, material, then noun
    modifiers ("small rubber ramp", "clear shower curtain"); stable otherwise."""
    rank = {0: 2, 1: 0, 2: 3, 3: 1, 4: 4}  # _kind index -> position (side, size first)

    def position(word: str) -> int:
        kind = _kind(word)
        return 5 if kind is None else rank[kind]

    return sorted(modifiers, key=position)


def replaced(word: str, new_mods: tuple[str, ...], other: bool = False) -> bool:
    """Whether "the X one" (modifiers ``new_mods``) replaces the antecedent's ``word``: a
    contrastable attribute, unless it is of a known kind and every new modifier is of other
    known kinds ("the little bridge ..., the wooden one" keeps "little"). ``other``: "the X
    one" names another object (a correction or an exclusion: "the green rug, or rather the
    striped one"), so every contrastable attribute goes."""
    if not contrastable(word):
        return False
    if other:
        return True
    kind = _kind(word)
    new_kinds = [_kind(m) for m in new_mods]
    return kind is None or not new_kinds or None in new_kinds or kind in new_kinds


class ObjectRules(ClauseRules):
    """Layer: cues and their explicit objects (see the module docstring)."""

    def reported_subject(self, i: int) -> bool:
        """The verb at ``i`` has a subject other than the robot and a past auxiliary or tense
        ("I didn't touch", "she's already crossed", "they never went"): a report."""
        w = self.norm(i)
        past = w in lx.IRREGULAR_PAST or w in lx.GATE_PAST_MOTION or (
            w.endswith("ed") and lx.lemma(w) != w)
        k = i - 1
        while k >= 0 and (self.norm(k) in lx.REPORT_AUXILIARIES or self.norm(k) == "'s" or
                          self.norm(k) in lx.CUE_PREFIX_ADVERBS or self.norm(k) == "never"):
            past = past or self.norm(k) in lx.REPORT_AUXILIARIES
            k -= 1
        return past and k >= 0 and self.norm(k) in lx.REPORT_SUBJECTS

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
            if self.norm(k) in lx.CAREFUL_SKIP and self.norm(k + 1) in lx.CAREFUL_PREPS:
                k += 1  # "careful now with"
            if self.norm(k) in lx.CAREFUL_PREPS:
                k += 1
            self.set_cue(Mode.AVOID, False, self.span_text(start, k - 1))
            return k
        if lem in lx.KNOWN_LEMMAS and self.reported_subject(i):
            # "the runner I didn't touch", "the mat she already crossed": someone else's
            # action in the past, no cue for the robot
            c.has_verb = True
            return i + 1
        if lem == "give":
            berth = self.give_berth(i)
            if berth is not None:
                return berth
        if lem == "leave":
            alone = self.leave_alone(i)
            if alone is not None:
                return alone
        best: tuple[int, Mode] | None = None
        mode: Mode | None
        gap = 0  # "stay well clear of", "keep far away from", "keep a metre off"
        while self.norm(i + 1 + gap) in lx.PHRASE_CUE_INTENSIFIERS:
            gap += 1
        if self.norm(i + 1 + gap) in ("a", "an") and \
                self.norm(i + 2 + gap) in lx.MEASURE_HEDGES and (
                    self.norm(i + 3 + gap) in lx.MEASURE_COUNTS
                    or self.norm(i + 3 + gap).isdigit()) and \
                self.norm(i + 4 + gap) in lx.MEASURE_UNITS:
            gap += 2  # "stay a good two metres off" (issue 13, fresh24)
        elif self.norm(i + 1 + gap) in ("a", "an") and \
                self.norm(i + 2 + gap) in lx.MEASURE_HEDGES and \
                self.norm(i + 3 + gap) in lx.MEASURE_UNITS:
            gap += 3  # "keep a good metre from"
        if (self.norm(i + 1 + gap) in lx.MEASURE_COUNTS or self.norm(i + 1 + gap).isdigit()) \
                and self.norm(i + 2 + gap) in lx.MEASURE_UNITS:
            gap += 2
        elif self.norm(i + 1 + gap) in lx.BARE_MEASURE_UNITS:
            gap += 1  # "stay miles away from"
        for phrase, mode in lx.PHRASE_CUES.items():
            m = len(phrase)
            if phrase[0] in lx.ELLIPTICAL_CUE_STARTS and not self.after_coordinator(i):
                continue  # "..., and well away from the fence"; not "the lift is away from"
            for g in {0, gap}:
                if lem == phrase[0] and all(self.norm(i + g + k) == phrase[k]
                                            for k in range(1, m)) and (
                        best is None or m + g > best[0]) and (m > 1 or g == 0):
                    best = (m + g, mode)
        if lem in lx.MOTION_VERBS and n != lem and not n.endswith("ing") and \
                self.norm(i - 1) in lx.PASSIVE_BE and self.passive_with_object(i):
            # "the hose has been pulled out across the corridor": a passive motion with its
            # own object describes the subject; the object is a location, no path
            c.has_verb = True
            return i + 1
        if lem in lx.MOTION_VERBS:
            k = i + 1
            while (self.norm(k) in PREP_SKIP_ADVERBS or self.norm(k) in lx.REFLEXIVES) and \
                    self.norm(k) != "through":
                k += 1
            p = self.norm(k)
            mode = None
            if p in ("it", "them") and (self.norm(k + 1) in lx.TRAVERSE_PREPS or
                                        self.norm(k + 1) == "aside") and (
                    k + 2 >= len(self.toks) or self.is_punct(k + 2)
                    or self.norm(k + 2) in lx.CONJUNCTIONS):
                # a particle after its pronoun: "push it through", "roll them over"
                neg = self.negated_before(i)
                c.motion, c.motion_text, c.motion_neg = lem, self.span_text(i, i), neg
                c.motion_at = i
                self.set_cue(Mode.TRAVERSE, neg, self._cue_text(i, k + 1))
                self.skip = (k + 1, k + 2)
                return self.pronoun(k)
            if n != lem and n.endswith("ing") and c.mentions and self.last_np_end == i - 2 \
                    and self.norm(i - 1) in lx.COPULA and c.mode in (None, Mode.LOC) and \
                    p in lx.PREPOSITIONS and c.mentions[-1].role != Role.AGENT:
                # a subject's progressive ("the hoover cable's running across the landing",
                # "the hoses are lying over the path"): where it is, no cue
                c.has_verb = True
                c.mode = Mode.LOC
                return k + 1
            if n != lem and n.endswith("s") and not n.endswith("ss") and c.mentions and \
                    self.last_np_end == i - 1 and c.mode in (None, Mode.LOC) and \
                    self.norm(i - 1) not in lx.PRONOUNS_OTHER and \
                    self.norm(i - 1) not in lx.SUBJECT_PRONOUNS and p in lx.PREPOSITIONS:
                # a subject's own motion ("the tubing from it goes across the floor"): a
                # description, no cue; what follows locates the subject
                c.has_verb = True
                c.mode = Mode.LOC
                return k + 1
            if p in lx.TRAVERSE_PREPS or (p in lx.SURFACE_PREPS and lem in lx.SURFACE_VERBS):
                mode = Mode.TRAVERSE
            elif p in lx.GOAL_PREPS or p in lx.NEAR_PREPS or (p == "for" and lem == "head") or (
                    p == "in" and (self.is_punct(k + 1) or k + 1 >= len(self.toks))):
                mode = Mode.GOAL  # ... and an object-less "don't go in," (its topic)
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
        if lem in ("take", "use") and self.norm(i + 1) in ("it", "that", "this", "them",
                                                           "those", "these") and (
                self.is_punct(i + 2) or i + 2 >= len(self.toks)
                or self.norm(i + 2) in lx.CONJUNCTIONS or self.norm(i + 2) in lx.ADVERBS):
            refs = self.antecedent(plural=self.norm(i + 1) in ("them", "those", "these"),
                                   living=False)
            if refs and all(r.head in lx.ROUTE_OPENING_NOUNS for r in refs) and \
                    not self.negated_before(i):
                return i + 1  # "the side entrance is open, use that": a route (fresh24)
            if refs and all(singular(r.head) in lx.TAKE_PATH_NOUNS or r.head in
                            lx.TAKE_PATH_NOUNS for r in refs):
                # "the dog gate's open, use that", "the runner ..., you can use that"
                self.set_cue(Mode.TRAVERSE, self.negated_before(i), self._cue_text(i, i))
                return i + 1
        if lem in ("take", "use") and self.norm(i + 1) in lx.DETERMINERS:
            np = chunk_at(self.toks, i + 1, text=self.text)
            if np is not None and np.head in lx.ROUTE_OPENING_NOUNS and not np.elliptical \
                    and not self.negated_before(i):
                # "use the side entrance", "take the fire exit": an opening the robot goes
                # through is a route, no landmark (issue 13, fresh24; "go through the
                # doorway" names one, as the labelled files have it): never a landmark, topic
                # or antecedent
                c.has_verb = True
                self.inner_mention(np)
                return np.last + 1
            if np is not None and np.head in lx.TAKE_PATH_NOUNS and not np.elliptical:
                # "take the gentle ramp", "use the walkway": the path is traversed
                neg = self.negated_before(i)
                self.set_cue(Mode.TRAVERSE, neg, self._cue_text(i, i))
                return i + 1
        if lem in lx.PLACEMENT_VERBS and (self.norm(i - 1) in lx.SUBJECT_PRONOUNS or
                                          self.norm(i - 1) in lx.AUXILIARIES):
            return None  # "I've put the boxes there": not the robot's cargo
        if lem in lx.TRANSITIVE_CUES and lx.TRANSITIVE_CUES[lem] == Mode.AVOID and \
                c.subjects and not c.has_verb and self.last_np_end == i - 1 and \
                c.mode in (None, Mode.LOC) and not self.negated_before(i) and \
                self.norm(i + 1) in ("the", "a", "an", "its", "their"):
            # "the tablecloths in the function room touch the floor": the subject's own verb
            # (a description), not a caution; its object is a location
            c.has_verb = True
            c.mode = Mode.LOC
            return i + 1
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
            self.note_negated_verb(i)  # "don't push it", "don't climb it": its object
            return i + 1
        return None

    def passive_with_object(self, i: int) -> bool:
        """Whether the participle at ``i`` is followed (after particles) by a preposition with
        its own noun phrase ("pulled out across the corridor"), not a stranded one ("can be
        pushed through")."""
        k = i + 1
        while self.norm(k) in lx.PARTICLES:
            k += 1
        return self.norm(k) in lx.PREPOSITIONS and self.norm(k + 1) in lx.DETERMINERS

    def after_coordinator(self, i: int) -> bool:
        """Token ``i`` follows "and", "or", "but" or a comma, intensifiers between ("...,
        and well away from"): where a left-out verb is the previous clause's."""
        k = i - 1
        while k >= 0 and self.norm(k) in lx.PHRASE_CUE_INTENSIFIERS:
            k -= 1
        return k >= 0 and (self.norm(k) in lx.COORD_WORDS or self.norm(k) in ("but", ","))

    def give_berth(self, i: int) -> int | None:
        """'give the oxygen cylinder a wide berth', 'give them plenty of room': an avoid cue
        whose object stands between the verb and the berth phrase."""
        k = i + 1
        while k < len(self.toks) and self.norm(k) not in HARD and \
                self.norm(k) not in SOFT_PUNCT and self.norm(k) not in lx.CONJUNCTIONS:
            if self.norm(k) in lx.BERTH_NOUNS:
                b = k
                while self.norm(b - 1) in ("a", "wide", "plenty", "of", "lots", "enough", "some",
                                           "extra", "big", "good", "lot", "the", "more"):
                    b -= 1
                if b <= i + 1 and self.norm(i - 1) in ("be", "been", "being"):
                    # "the trolleys should be given a wide berth": the topic is the object
                    self.set_cue(Mode.AVOID, self.negated_before(i),
                                 f"{self._cue_text(i, i)} {self.span_text(b, k)}")
                    self.skip = (b, k + 1)
                    return i + 1
                if b <= i + 1:
                    return None
                self.set_cue(Mode.AVOID, self.negated_before(i),
                             f"{self._cue_text(i, i)} ... {self.span_text(b, k)}")
                self.skip = (b, k + 1)
                return i + 1
            k += 1
        return None

    def leave_alone(self, i: int) -> int | None:
        """'leave the spill kit alone', 'leave it be', 'leave them where they are', and a
        bare 'leave it.' at a clause's end: an avoid cue whose object stands between the verb
        and the tail. "leave the ward" (no tail) is no cue."""
        k = i + 1
        while k < len(self.toks) and self.norm(k) not in HARD and \
                self.norm(k) not in SOFT_PUNCT and self.norm(k) not in lx.CONJUNCTIONS:
            tail = lx.LEAVE_TAILS.get(self.norm(k))
            if tail is not None and k > i + 1 and (tail == 1 or (
                    self.norm(k + 1) in lx.SUBJECT_PRONOUNS | lx.PRONOUNS_REF and
                    self.norm(k + 2) in COPULA)):
                self.set_cue(Mode.AVOID, self.negated_before(i),
                             f"{self._cue_text(i, i)} ... {self.span_text(k, k + tail - 1)}")
                self.skip = (k, k + tail)
                return i + 1
            k += 1
        end = self.norm(i + 2)
        if self.norm(i + 1) in ("it", "them", "that", "those") and (
                not end or end in HARD or end in SOFT_PUNCT or end in lx.CONJUNCTIONS or
                end == "please"):
            self.set_cue(Mode.AVOID, self.negated_before(i), self._cue_text(i, i))
            return i + 1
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
        after_path = self.last_np_end == i - 1 and bool(c.mentions) and \
            p in lx.TRAVERSE_PREPS and c.mentions[-1].head in lx.PATH_NOUNS
        if after_path:
            mode = Mode.TRAVERSE  # "the shortcut through the tarp", "a route over the mat"
            c.mentions[-1].role = Role.LOC
        elif self.last_np_end == i - 1 and c.mentions and (
                p not in lx.TRAVERSE_PREPS or c.motion is None or (
                    p in lx.LOCATING_TRAVERSE_PREPS and c.mode == Mode.TRAVERSE and c.cue_has_object
                    and not c.mentions[-1].inner)) and (
                p in lx.TRAVERSE_PREPS or
                p in lx.POSTMODIFIER_PREPS or (p in ("to", "into") and c.motion is None
                                               and c.mode != Mode.CARGO) or (
                    p in lx.LOCATING_PREPS and c.motion is None)):
            # "the curtain under the bed" (no verb yet) is a location too
            # "the blanket on the floor", "the IV stand next to the window": a location of
            # the noun before, not a new path or goal
            c.postmod_of = c.postmod_of or c.mentions[-1]
        elif p == "to" and self.norm(i - 1) in lx.NEXT_TO_WORDS:
            pass  # "the curtain next to it": a location, not a new goal
        elif p in lx.NEAR_PREPS and self.norm(i - 1) in lx.PERMISSION_ADJECTIVES:
            mode = Mode.GOAL  # "not allowed near the pond": negated, an obstacle
        elif p in lx.TRAVERSE_PREPS and self.norm(i - 1) in lx.PERMISSION_ADJECTIVES:
            mode = Mode.TRAVERSE  # "the robot is allowed through them", "free to pass"
        elif p in lx.SURFACE_PREPS and self.norm(i - 1) in lx.SURFACE_PERMISSIONS:
            mode = Mode.TRAVERSE  # "you're allowed on the big rug"
        elif c.motion is not None:
            if p in lx.TRAVERSE_PREPS or (p in lx.SURFACE_PREPS and c.motion in lx.SURFACE_VERBS):
                mode = Mode.TRAVERSE
            elif p in lx.GOAL_PREPS or p in lx.NEAR_PREPS:
                mode = Mode.GOAL
            elif p in lx.AROUND_PREPS:
                mode = Mode.AVOID
        elif not c.has_verb and not c.mentions:
            if p in ("through", "via", "across", "over", "under"):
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
        refs = self.antecedent(plural=plural or n in ("them", "those", "these", "ones"),
                               living=c.mode != Mode.TRAVERSE,
                               agree=n in ("them", "those", "these"),
                               avoid=c.mode == Mode.AVOID or (c.mode == Mode.TRAVERSE and c.neg)
                               or (c.neg_verb is not None and 0 < i - c.neg_verb_at <= 3))
        # ... a negated verb that is no cue too ("the kids left their toys by the box, don't
        # squash them": the toys)
        nxt = self.norm(i + 1)
        if c.postmod_of is not None and c.mode == Mode.LOC:
            return i + 1  # "the grass mat around it": a location
        via = self.toks[i].text
        if n in ("one", "ones") and self.norm(i - 1) in lx.ORDINAL_ADVERBS and refs and \
                c.mode == Mode.TRAVERSE:
            # "There are two curtains; go through the first one": one of them, which the
            # antecedent's name does not tell apart (issue 13, fresh22)
            c.cue_has_object = True
            for m in refs:
                self.assign(replace(m, via=via), False,
                            f"{c.cue} (untraversable: 'the {self.norm(i - 1)} one')")
            return i + 1
        if refs and nxt in lx.AUXILIARIES and nxt not in ("do", "does", "don't", "doesn't"):
            first = replace(refs[0], via=via)
            if self.gerund_subject(first, i + 1):  # "crossing them is okay"
                for m in refs[1:]:
                    self.assign(replace(m, via=via), self.entries[first.name.lower()]
                                .traversable, c.cue)
                return i + 1
        if nxt in lx.AUXILIARIES and nxt not in lx.NEGATORS:
            subjects = [replace(m, via=via) for m in refs]
            c.subjects = subjects
            c.mentions.extend(subjects)
            return i + 1
        if not refs and c.mode in LANDMARK_MODES and not c.cue_has_object:
            c.cue_has_object = True  # cataphora: the fragment that follows names it
            self.inherit = (c.mode, c.neg, c.cue)
            return i + 1
        if c.mode == Mode.TRAVERSE and any(r.existential or r.located for r in refs) and \
                self.competing(refs, plural=n in ("them", "those", "these"),
                               places=(c.cue or "").lower().split()[-1:] not in (
                                   ["over"], ["under"], ["onto"])):
            # "there's a bed by the curtain, go through it", "the lamp is behind the curtain;
            # go through it": which one? neither passes
            c.cue_has_object = True
            for m in refs:
                self.assign(replace(m, via=via), False, f"{c.cue} (ambiguous {via!r})")
            return i + 1
        for m in refs:
            self.governed(Mention(m.name, m.head, m.modifiers, m.span, m.role,
                                  carried=m.carried, via=via), record=False)
        c.coord_ok = bool(refs)
        return i + 1

    def contrasted(self, mods: tuple[str, ...], refs: list[Mention]) -> Mention | None:
        """The contrasted compound "the X one" means (issue 13, fresh22): "There's a red bean
        bag and a blue bean bag ... The blue one's got a split in it, ..., but the red one
        you can drive over": an earlier noun phrase with the attribute X and a namesake of
        another attribute of X's kind (so a pair told apart by it), while the antecedent
        found has no attribute of that kind (the split has no colour); else None."""
        kinds = {_kind(w) for w in mods} - {None}
        if not mods or not kinds:
            return None
        if refs and any(_kind(w) in kinds for w in refs[0].modifiers):
            return None  # "the blue drape, not the red one": the antecedent is contrasted
        for m in reversed(self.mentions):
            if m.role == Role.AGENT or m.head in lx.LIVING_NOUNS or \
                    not set(mods) <= set(m.modifiers) or (refs and m is refs[0]):
                continue
            if any(o is not m and o.head == m.head and any(
                    _kind(w) in kinds and w not in mods for w in o.modifiers)
                   for o in self.mentions):
                return m
        return None

    def person_name(self, np: NounPhrase) -> bool:
        """A bare capitalised word no list of the lexicon knows, inside a sentence (not its
        first word, which a capital tells nothing about, unless "from/in/at <somewhere>"
        follows: "Jo from estates asked me ..."): a person's name ("ask Jo", "tell Priya")."""
        if np.first != np.last or np.elliptical:
            return False
        t = self.toks[np.first]
        w = t.text
        if not (w[:1].isupper() and w[1:].islower() and w.isalpha()) or \
                t.norm in vocabulary() or lx.lemma(t.norm) in vocabulary():
            return False
        if self.norm(np.last + 1) in ("from", "in", "at") and \
                self.toks[np.first].text[:1].isupper():
            return True  # "Jo from estates asked me ...", "Ravi in facilities says ..."
        k = np.first - 1
        while k >= 0 and self.toks[k].norm in ('"', "'"):
            k -= 1
        return k >= 0 and not (self.norm(k) in HARD or self.norm(k) in ("\u2014", "-"))

    def as_named(self, name: str, mods: tuple[str, ...], head: str) -> str:
        """The name "the X one" resolved to, as the text named that thing: "a big blue crash
        mat and a small red crash mat ...; the small one's fine ..., the big one's got a
        tear" -> "big blue crash mat", not "big red crash mat" (issue 13, fresh22): when no
        noun phrase was named ``name`` but exactly one of the head was named with X."""
        if not mods or any(normalise(m.name) == normalise(name) for m in self.mentions):
            return name
        same = {m.name for m in self.mentions if m.role != Role.AGENT
                and singular(m.head) == singular(head) and set(mods) <= set(m.modifiers)}
        return same.pop() if len(same) == 1 else name

    def named_with(self, mods: tuple[str, ...], refs: list[Mention]) -> bool:
        """Whether "the X one" could mean a noun phrase the text named with X other than the
        antecedent found, whose own attribute of X's kind differs ("a red bean bag by the
        blue curtain ... the blue one")."""
        kinds = {_kind(w) for w in mods} - {None}
        if not refs or not kinds or not any(_kind(w) in kinds for w in refs[0].modifiers):
            return False
        ref = refs[0]
        if any(m is not ref and m.head != ref.head and set(mods) <= set(m.modifiers)
               and m.role != Role.AGENT for m in self.mentions):
            return True
        # "The red bin is by the curtains; go through the blue one": a thing of another kind
        # named after the contrasted antecedent, not inside its noun phrase ("the red curtain
        # by the lockers"), could as well be meant
        return not set(mods) <= set(ref.modifiers) and any(
            m.span[0] > ref.span[1] and not m.inner and m.head != ref.head and singular(m.head)
            != singular(ref.head) and m.role != Role.AGENT and m.head not in lx.LIVING_NOUNS
            and m.head not in lx.GATE_AREA_NOUNS and m.head not in lx.PLACE_NOUNS
            and not m.describes for m in self.mentions)

    def pair_reference(self, np: NounPhrase) -> Mention | None:
        """The mention "the former" / "the latter" (:data:`~.lexicon.PAIR_REFERENCES`) means:
        of the last two distinct things named before it (no inner location or the robot; a
        person or animal is never made traversable, :func:`~.merge.finalize`; a name said
        again counts where it was first said), the first or the second; None when fewer than
        two were named."""
        names: list[Mention] = []
        for m in self.mentions:
            if m.span[0] >= np.span[0] or m.inner or m.role == Role.AGENT or \
                    m.head in lx.PAIR_REFERENCES:
                continue
            if any(n.name.lower() == m.name.lower() for n in names):
                continue  # named again, or by "the former" itself
            names.append(m)
        if len(names) < 2:
            return None
        if np.head in lx.PAIR_ORDINALS and (
                singular(names[-1].head) == singular(names[-2].head)
                or any(set(m.modifiers) & lx.PAIR_ORDINALS for m in names)):
            return None  # "two curtains; go through the first, not the second": of a group
        return names[-2] if lx.PAIR_REFERENCES[np.head] == 0 else names[-1]

    def noun_phrase(self, np: NounPhrase) -> int:
        name, head, mods, span = np.name, np.head, np.modifiers, np.span
        c = self.c
        self.last_np_end = np.last
        carried: tuple[str, ...] | None = None
        refines: str | None = None  # "the green one" refines its antecedent's name
        poss = self.possessive(np)
        if poss is not None:
            return poss
        if head in lx.PAIR_REFERENCES and not mods and self.norm(np.first) == "the" and \
                np.last == np.first + 1 and (np.elliptical or head not in lx.PAIR_ORDINALS):
            # "There's a hedge and a row of bushes. The former is thorny, ...; the latter you
            # may push through", "a mat and a cable: the first you can cross, the second stay
            # off": the first or second of the two things just named (issue 13, fresh24);
            # "the former/latter" is never a landmark itself; "the first/second" with one
            # thing named is one of a group ("two curtains; go through the first")
            ref = self.pair_reference(np)
            if ref is not None:
                return self.noun_phrase(replace(np, name=ref.name, head=ref.head,
                                                modifiers=ref.modifiers, elliptical=False))
            if head not in lx.PAIR_ORDINALS:
                self.inner_mention(np)
                return np.last + 1
        if self.person_name(np) and c.mode in (None, Mode.LOC) and self.exclude_cue is None:
            # "Ask Jo from estates about the matting; go over it": a person no cue governs,
            # never a landmark, topic or antecedent (issue 13, fresh22; "not over Rex" keeps
            # its caution)
            self.inner_mention(np)
            return np.last + 1
        if np.head in lx.DEFECT_NOUNS and not np.elliptical and (
                self.norm(np.first - 1) in lx.POSSESSION_WORDS
                or self.norm(np.first) in lx.POSSESSION_WORDS):
            # "the blue one's got a split in it", "the mat has a tear": a defect of the thing
            # named before, which describes it; never a landmark, topic or antecedent. The
            # clause's subject is kept out ("the big one's got a tear"); a traversal later in
            # the sentence decides ("the doormat has a hole in it but you can drive over it")
            self.inner_mention(np)
            subjects = [m for m in c.subjects if not m.inner and m.head not in lx.LIVING_NOUNS]
            if subjects and c.mode in (None, Mode.LOC) and not c.neg:
                cue = self.span_text(np.first - 1, np.last)
                self.begin_group((Mode.AVOID, False, cue))
                for m in subjects:
                    self.assign(m, False, cue, descriptive=True)
            return np.last + 1
        if self.norm(np.first - 1) == "no" and self.norm(np.first - 2) in lx.POSSESSION_WORDS \
                and not np.elliptical:
            # "the extension cord, it has no cover", "it's got no lid": what the thing lacks
            # describes it; nothing there to name (issue 13, fresh23)
            self.inner_mention(np)
            return np.last + 1
        if self.material_ellipsis(np):  # "the red curtain, no wait, the glass."
            np = replace(np, elliptical=True)
        if np.elliptical and np.head in ("left", "right") and \
                self.norm(np.last + 1) == "of" and self.norm(np.first - 1) in ("to", "on", "at"):
            return np.last + 1  # "(the mat) to the left of the sofa": a side, no landmark
        if np.elliptical and np.head in lx.PART_ADJECTIVES and \
                self.norm(np.first - 1) in lx.PREPOSITIONS and \
                self.norm(np.first - 1) not in lx.TRAVERSE_PREPS:
            return np.last + 1  # "the runner down the middle", "at the back": a part
        # (for a caution the coordinated phrase alone is enough: "avoid the big and the
        # small boxes" stays one landmark)
        if np.head in lx.PARTITIVE_HEADS and self.norm(np.last + 1) != "of":
            part = next((m for m in reversed(self.mentions) if m.partial and not m.inner), None)
            if part is not None:  # "the left set of beads ... the right set": the beads
                np = replace(np, name=part.name, head=part.head, modifiers=part.modifiers,
                             partial=True)
                name, head, mods = np.name, np.head, np.modifiers
        shared = self.shared_head(np) if np.elliptical and c.mode != Mode.AVOID else None
        if shared is not None:  # "the pink and the purple drapes" -> "pink drapes"
            *nouns, shared_head = shared.split()  # "a red and a blue bean bag": "bean bag"
            np = replace(np, name=f"{np.name} {shared}", head=shared_head,
                         modifiers=(np.head, *nouns), elliptical=False)
            name, head, mods = np.name, np.head, np.modifiers
        if head in ("one", "ones") or np.elliptical:
            # "the blue one" means a thing, not the porter named last
            refs = self.antecedent(plural=False, living=False)
            if head == "one" and not mods and c.subjects and self.norm(np.first - 1) in COPULA \
                    and c.subjects[-1].role != Role.AVOID:
                # "the felt flap, not the glass door, is the one ...": a bare "the one" after
                # the copula is its subject, not the noun named last
                refs = [c.subjects[-1]]
                span = refs[0].span  # and stands for it where it was named
            if np.elliptical:  # "not the blue" -> "blue <antecedent's head>"
                mods, name = (head,), name
            pair = self.contrasted(mods, refs)
            if pair is not None:
                refs = [pair]
            elif self.named_with(mods, refs):
                # "There's a red bean bag by the blue curtain. Go through the blue one.": the
                # blue thing the text named is another noun; which is meant is unclear
                np = replace(np, partial=True)
            if refs:
                ref = refs[0]
                # "the red one" after "curtains" -> "red curtain"
                ref_head = singular(ref.head) if head in ("one",) or np.elliptical \
                    else ref.head
                # the antecedent's noun modifiers stay ("the clear one" after "the shower
                # curtain" -> "clear shower curtain"); its contrastable attributes do not
                base = ref.carried if ref.carried is not None else tuple(ref.name.split()[:-1])
                # ... nor its material when "the X one" names another ("the rubber mat, not
                # the coir one" -> "coir mat")
                other_material = any(w in lx.MATERIAL_WORDS for w in mods)
                other = self.inherit is not None or self.exclude_cue is not None
                keep = [w for w in base if not replaced(w, mods, other) and w.lower() not in mods
                        and not (other_material and w.lower() in lx.MATERIAL_WORDS)]
                carried = tuple(keep)
                refines = ref.name
                if np.elliptical:
                    name = " ".join([*_ordered([name, *keep]), ref_head])
                else:
                    name = " ".join([*_ordered([*name.split()[:-1], *keep]), ref_head]) \
                        if mods else ref.name
                head = ref_head
                name = self.as_named(name, mods, ref_head)
            elif not mods or np.elliptical:
                return np.last + 1
        elif (head in lx.NEVER_LANDMARK and not placeholder_named(head, mods)) or (
                head in lx.COMMON_ADJECTIVES and not mods):
            # a placeholder a cue governs, named at once after a comma ("go through the, the
            # thing, the bead curtain": issue 13, fresh23): the name is the cue's object
            c.coord_ok = (head in lx.PLACEHOLDER_HEADS or head in lx.PLACEHOLDER_NOUNS) and \
                c.mode in LANDMARK_MODES and not c.cue_has_object and not mods and \
                self.norm(np.last + 1) == "," and self.norm(np.last + 2) in ("the", "a", "an")
            return np.last + 1  # "a bit cluttered", "no worries": no landmark
        if head in lx.AGENT_NOUNS or (head in lx.AGENT_PART_NOUNS and not mods):
            # "the robot can go through it", "don't let the wheels touch the mat"
            self.mentions.append(Mention(name, head, mods, span, Role.AGENT))
            return np.last + 1
        if self.norm(np.first) == "the" and not np.elliptical and carried is None:
            intro = self.introduced(head, mods)
            if intro is not None:  # "has a paper tablecloth ...; ... the tablecloth"
                name, mods = intro.name, intro.modifiers
        self.quantified_np = self.norm(np.first) in lx.QUANTIFIED_DETERMINERS or \
            self.norm(np.first - 1) in lx.QUANTIFIED_DETERMINERS  # "all the mats bar ..."
        if head.endswith("ing") and self.norm(np.first) in lx.DETERMINERS:
            self.ing_nouns.add(name.lower())  # "pass under the rigging": a noun
        m = Mention(name, head, mods, span, Role.NONE, carried=carried,
                     existential=self.norm(np.first - 1) in COPULA and
                     self.norm(np.first - 2) == "there", refines=refines,
                     indefinite=self.norm(np.first) in ("a", "an"), partial=np.partial)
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
        if self.norm(np.last + 1) in lx.SPEECH_VERBS and c.mode is None and \
                not c.has_verb and speech_clause_at(self.toks, np.last + 2):
            # "the day staff said the robot tipped ...", "my supervisor said never to ...": the
            # speaker is no landmark; what they said is a clause of its own
            self.new_clause(soft=True, start=np.last + 2)
            return np.last + 2
        self.governed(m)
        if np.clause_after and not self.cue_follows(np.last + 1):
            c.modifier_of = m  # "the ribbons hanging from ...", "the curtain that ..."
        return np.last + 1

    def shared_head(self, np: NounPhrase) -> str | None:
        """The head noun an elliptical adjective shares with the coordinated noun phrase
        after it ("the pink and the purple drapes", "the red or blue curtain"), with the noun
        modifiers after that phrase's attribute ("a red and a blue bean bag": "bean bag"),
        else None."""
        k = np.last + 1
        other: NounPhrase | None = None
        for _ in range(6):  # "the red, the blue and the green curtains"
            if self.norm(k) not in ("and", "or", ","):
                return None
            k += 1
            if self.norm(k) in ("and", "or"):
                k += 1
            other = chunk_at(self.toks, k, text=self.text)
            if other is None or not other.elliptical:
                break
            k = other.last + 1
        if other is None or other.elliptical or not other.modifiers or \
                other.head in ("one", "ones") or not contrastable(other.modifiers[0]):
            return None
        # the head with the noun modifiers after the attribute ("a red and a blue bean bag"
        # -> "bean bag": issue 13, fresh22, "red bag" would be less specific)
        nouns = [w for w in other.modifiers[1:] if not contrastable(w)]
        if len(nouns) != len(other.modifiers) - 1:
            nouns = []
        return " ".join([*nouns, self.toks[other.last].text.lower()])

    def governed(self, m: Mention, record: bool = True) -> None:
        """Give a noun phrase the role the current cue gives it."""
        c = self.c
        cue: str | None
        if m.head in lx.NON_LANDMARK_HEADS and not placeholder_named(m.head, m.modifiers):
            m.role = Role.LOC
            c.coord_ok = False
            return
        if c.conditional and c.mode in LANDMARK_MODES:
            m.role = Role.LOC  # "before you cross it": a condition states nothing
            c.cue_has_object = True
            c.mentions.append(m)
            if record:
                self.mentions.append(m)
            return
        if c.neg_verb is not None and c.mode in (None, Mode.LOC) and \
                0 < self.pos - c.neg_verb_at <= 3 and m.head not in lx.PATH_NOUNS:
            m.role = Role.AVOID  # "do not ram the glass door", "don't think about the hedge"
            self.begin_group((Mode.AVOID, True, c.neg_verb))
            self.assign(m, False, c.neg_verb)
        elif self.exclude_cue is not None and self.last_group_mode is not None and \
                self.last_group_mode[0] == Mode.AVOID and not self.last_group_mode[1] and \
                self.exclude_cue.lower().split()[0] in ("except", "apart", "other", "bar",
                                                         "barring", "save", "but"):
            # "steer clear of anything on the floor, except the rug": the caution does not
            # reach it; what follows ("which is fine to go over") decides
            self.exclude_cue = None
            m.role = Role.SUBJECT
            c.subjects.append(m)
            self.sent_subjects.append(m)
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
            if not c.has_verb and not c.subjects:
                # "In the kitchen, the mat by the hob is fine": a leading location ends at
                # its comma, no list
                c.mentions.append(m)
                if record:
                    self.mentions.append(m)
                c.coord_ok = False
                return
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

    def possessive(self, np: NounPhrase) -> int | None:
        """"my dad's coat" -> the noun phrase after "'s" (the possessor is no landmark);
        "they're my wife's," -> nothing. None when "'s" is the verb ("the door's locked")."""
        k = np.last + 1
        plural = self.norm(k) == "'" and np.head.endswith("s") and \
            self.toks[k].start == self.toks[np.last].end  # "the kids' paintings"
        if (self.norm(k) != "'s" and not plural) or np.head in lx.PRONOUNS_REF:
            return None
        nxt = self.norm(k + 1)
        if not nxt or nxt in HARD or nxt in SOFT_PUNCT:
            return k + 1  # "my wife's,": an elided possession
        if nxt in lx.AUXILIARIES and self.last_possessed is not None:
            # "bay 3B's curtain is drawn ...; bay 3A's is open": the possessed noun is elided,
            # the subject is that noun again (the possessor is no landmark)
            p = self.last_possessed
            m = Mention(p.name, p.head, p.modifiers, np.span, Role.SUBJECT)
            self.c.subjects.append(m)
            self.c.mentions.append(m)
            self.mentions.append(m)
            self.sent_subjects.append(m)
            return k + 1
        side = nxt in ("back", "left", "right") and k + 2 < len(self.toks) and \
            is_content(self.toks[k + 2])  # "the horse's back legs"
        adj_noun = nxt in lx.COMMON_ADJECTIVES and k + 2 < len(self.toks) and \
            is_content(self.toks[k + 2]) and lx.lemma(self.norm(k + 2)) not in lx.KNOWN_LEMMAS
        # ... "the dog's front paws" (an adjective before its noun; "the door's open" is a verb)
        if k + 1 >= len(self.toks) or not (is_content(self.toks[k + 1]) or side) or \
                is_participle(nxt) \
                or (nxt in lx.COMMON_ADJECTIVES and not adj_noun) or nxt in lx.DEGREE_ADVERBS or \
                nxt in lx.TRAVERSE_ADJECTIVES or nxt in lx.AVOID_ADJECTIVES or \
                nxt in lx.PERMISSION_ADJECTIVES or lx.lemma(nxt) in lx.KNOWN_LEMMAS:
            return None
        inner = chunk_at(self.toks, k + 1, text=self.text)
        if side:
            rest = chunk_at(self.toks, k + 2, text=self.text)
            inner = None if rest is None else replace(
                rest, first=k + 1, name=f"{self.toks[k + 1].text.lower()} {rest.name}",
                span=(self.toks[k + 1].start, rest.span[1]), modifiers=(nxt, *rest.modifiers))
        if inner is None:
            return None
        self.last_possessed = inner
        return self.noun_phrase(inner)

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

    def note_negated_verb(self, i: int) -> None:
        """A negated verb that is no cue ("do not ram", "don't even think about"): its object
        is something to keep away from."""
        n = self.norm(i)
        if lx.lemma(n) in lx.CONSULT_VERBS:
            return  # "I'm not sure, ask the foreman": a person to ask, nothing to avoid
        if n not in lx.AUXILIARIES and lx.lemma(n) not in lx.NEGATION_CANCELLERS | {"be"} and \
                self.negated_before(i):
            self.c.neg_verb, self.c.neg_verb_at = self._cue_text(i, i), i

    def verb_position(self, i: int) -> bool:
        """Whether a bare word at ``i`` stands where only a verb can: right after a subject
        pronoun ("I misspoke", "they've finished") or after do-support with a negator ("do
        not attempt", "don't route"). An unknown verb there is never a noun phrase."""
        prev = self.norm(i - 1)
        if prev in lx.SUBJECT_PRONOUNS:
            return True
        n = self.norm(i)
        if prev in ("it", "that", "this") and n.endswith("s") and not n.endswith("ss") and \
                len(n) > 3 and self.last_np_end == i - 1:
            return True  # "wait till it dries", "it tips": a verb after "it", no noun
        if prev in lx.MODALS and not (prev == "can" and (
                self.norm(i - 2) in lx.DETERMINERS or is_content(self.toks[i - 2])
                if i >= 2 else False)):
            return True  # "you can flatten", "it may wobble" (not "the watering can lid")
        return prev in ("don't", "doesn't", "didn't", "never") or (
            prev == "not" and self.norm(i - 2) in ("do", "does", "did"))


__all__ = ["ObjectRules"]
