"""Cue attachment, layer 2: implicit objects and topics.

A cue left without an explicit object ("X can be pushed aside, so just go through", "the
coat rack, stay away from", "the autoclave, keep out") applies to the *topic*: the clause's
subject, else the sentence's (``end_clause`` -> ``topics``). A topic is never a noun inside a
participle, relative or location phrase. An implicit *traversal* object reaches a sentence
topic only when nothing else in the sentence could be meant (``clear_topic``): "there's a
stool by the drape, go through" states nothing. Definite anaphora ("a paper tablecloth ...
the tablecloth") keeps the introduction's modifiers (``introduced``). ``set_cue`` starts a new
cue in the clause, resolving a dangling one first.

To extend: a new kind of topic (a new construction that names what the clause is about) is
recorded in ``Clause.subjects``/``sent_subjects`` by the layer that reads it; ``topics`` only
chooses among them.
"""

from __future__ import annotations

from travnav.instruction import lexicon as lx
from travnav.instruction.attach.cautions import CautionRules
from travnav.instruction.attach.state import (
    COPULA,
    HARD,
    Mention,
)
from travnav.instruction.matching import singular
from travnav.instruction.roles import LANDMARK_MODES, Mode, Role


class TopicRules(CautionRules):
    """Layer: implicit objects and topics (see the module docstring)."""

    def end_clause(self) -> None:
        """A cue left without an object (an implicit object) applies to the topic: the
        clause's subject ("X can be crossed", "the tinsel curtain you can drive through"), else
        the sentence's ("X can be pushed aside, so just go through")."""
        c = self.c
        contrast = c.contrast or any(self.norm(k) in lx.CONTRAST_WORDS or self.norm(k) == "while"
                                     for k in (c.start - 1, c.start))
        permits = any(self.norm(k) in lx.BARE_PERMISSION for k in range(c.start, self.pos + 1))
        if c.mode in (None, Mode.LOC) and contrast and c.subjects and not c.neg and \
                not permits:
            # "the left-hand curtain is fine to push through, whereas the right-hand one has a
            # pallet behind it": the contrasted "X one" of a traversable landmark is not
            for m in c.subjects:
                e = self.entries.get(m.refines.lower()) if m.refines else None
                if e is not None and e.traversable and m.name.lower() != e.name.lower() \
                        and m.name.lower() not in self.entries:
                    self.begin_group((Mode.AVOID, False, "contrast"))
                    self.assign(m, False, f"contrast with {e.name!r}")
            return
        if c.mode in (None, Mode.LOC) and c.subjects and not permits:
            # "roll over the red hose, the green one, the red one's got water in it": a
            # description of "the X one" that names an earlier alternative of a later
            # restated name gives the reason not to pass it
            for m in c.subjects:
                e = self.entries.get(m.refines.lower()) if m.refines else None
                f = self.entries.get(m.name.lower())
                if e is not None and f is not None and f is not e and e.traversable and \
                        f.traversable and f.span[0] < e.span[0] and \
                        singular(e.name.split()[-1]) == \
                        singular(f.name.split()[-1]):
                    self.begin_group((Mode.AVOID, False, "contrast"))
                    self.assign(m, False, f"contrast with {e.name!r}")
        if c.mode == Mode.GOAL and c.neg and not c.cue_has_object:
            # "the pallet is not to be driven into", "the door is open, don't go in": an
            # obstacle (a positive caution, not a lifted one)
            c.mode, c.neg = Mode.AVOID, False
        if c.mode not in LANDMARK_MODES or c.cue_has_object or c.mode is None or \
                c.conditional:
            return
        if c.mode == Mode.AVOID and not c.neg and c.cue is not None and \
                lx.lemma(c.cue.lower()) == "pass":
            return  # an intransitive "pass" ("nudge it aside and pass") goes by or through
        head = self.reduced_relative_head()
        topics = [head] if head is not None else self.topics()
        passed = [m for m in self.mentions[self.sent_first_mention:]
                  if m.role == Role.TRAVERSE and not m.inner]
        if not topics and c.mode == Mode.AVOID and c.contrast and not c.neg and passed:
            # "Normally you'd go through the curtain, but today go round": the contrast's
            # caution is about what the sentence's traversal named
            self.begin_group((Mode.AVOID, False, c.cue))
            for m in passed:
                self.assign(m, False, f"{c.cue} (contrast)")
            return
        if not topics:
            if c.mode == Mode.TRAVERSE and not c.optional and c.cue is not None:
                self.implicit_pending = (c.mode, c.neg, c.cue)
                # the cue as written ("go on through"), for the gate to find it
                last = self.pos - 1
                while last > c.cue_at and self.is_punct(last):
                    last -= 1
                self.implicit_literal = self.span_text(c.cue_at, last) if c.cue_at >= 0 and \
                    last - c.cue_at <= 3 and self.norm(last) == c.cue.split()[-1].lower() \
                    else None
            return
        # "X is soft enough to drive through" yes; "X is too thick / impossible to ..." no
        ok = c.pred_adj is None or (c.pred_adj in lx.EASE_ADJECTIVES and not c.pred_too)
        if c.mode == Mode.AVOID and self.caution_lifted():
            return  # "no need to go around", "don't go around it": nothing stated
        self.begin_group((c.mode, c.neg, c.cue))
        for m in topics:
            self.assign(m, c.mode == Mode.TRAVERSE and not c.neg and ok and not c.optional,
                        c.cue, explicit=bool(c.subjects))

    def reduced_relative_head(self) -> Mention | None:
        """'it is next to the curtain you can go through': after a subject and its predicate,
        "NOUN you can CUE" is a relative clause on that noun, which is the cue's object; so is
        "NOUN, which you can CUE"."""
        c = self.c
        if self.norm(c.start) in ("which", "who") and self.norm(c.start - 1) == "," and \
                c.start >= 2:
            # "..., save for the mouse mat, which you can cross": the relative pronoun's
            # antecedent is the noun phrase before the comma
            end = self.toks[c.start - 2].end
            head = next((m for m in reversed(self.mentions) if m.span[1] == end and
                         not m.inner and m.role != Role.AGENT), None)
            if head is not None:
                return head
        if not c.predicated or c.cue_at < 1:
            return None
        k = c.cue_at - 1
        while k > 0 and (self.norm(k) in lx.AUXILIARIES or self.norm(k) in lx.ADVERBS):
            k -= 1
        if self.norm(k) not in ("you", "we", "they", "i") or k == 0:
            return None
        end = self.toks[k - 1].end
        return next((m for m in reversed(c.mentions) if m.span[1] == end), None)

    def topics(self) -> list[Mention]:
        """The topic an implicit object refers to: the clause's subjects when the last
        mention of the clause that is no location is one of them, else the sentence's."""
        c = self.c
        outer = [m for m in c.mentions if not m.inner and m.role != Role.LOC]
        if c.subjects and outer and outer[-1] in c.subjects:
            return list(c.subjects)
        if not c.mentions or all(m.inner for m in c.mentions):
            if c.mode == Mode.AVOID and len(self.prev_topic_only) > 1:
                # "the red pallet has glass on it, stay clear": a caution about a topic
                # clause takes all its nouns (the safe side)
                return list(self.prev_topic_only)
            if c.mode == Mode.TRAVERSE and c.neg:
                # "the net curtain is see-through, but there's glass behind it, so don't go
                # through": a negated traversal is about every topic (the safe side)
                every = [m for m in self.sent_subjects if m.role == Role.SUBJECT]
                if every:
                    return every
            topic = [m for m in self.sent_subjects if m.role == Role.SUBJECT][-1:]
            if topic and c.mode == Mode.TRAVERSE and not c.neg and \
                    not self.clear_topic(topic[0]):
                # "there's a chair by the curtain, go through": which one? (unless the topic
                # was pointed at, "see that X by the Y, go through", and a later "it's only
                # Y" describes it)
                if self.pointed_at(topic[0]):
                    self.unclear_topic = topic[0]
                return []
            if not topic and self.pointed is not None and c.mode == Mode.TRAVERSE and \
                    not c.neg and not self.mentions[self.sent_first_mention:]:
                # "See that bead screen? Go on through.": the thing pointed at
                pointed, clear = self.pointed
                if clear:
                    return [pointed]
                self.unclear_topic = pointed  # "See that stool by the drape? Go through."
                return []
            return topic
        return []

    def clear_topic(self, topic: Mention) -> bool:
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
                  if m.name != topic.name and m.role not in (Role.AGENT, Role.AVOID)
                  and not m.describes and m.head not in lx.GROUND_NOUNS
                  and not (topic.refines is not None and m.name == topic.refines)]
        # (a noun the sentence already said to avoid is not what "go through" means)
        # ("that rug, the striped one, you can cross": the noun it refines is the same one)
        if others and all(m.inner for m in others) and self.pointed_at(topic) and \
                self.only_material(topic):
            # "That flap at the bottom of the fence is only rubber, shove on through": the
            # thing pointed at has its own predicate saying what it is made of; its location
            # names no rival (issue 13, fresh22; "the vase by the curtain is only plastic,
            # push on through" still names nothing)
            return True
        return not others

    def only_material(self, topic: Mention) -> bool:
        """The topic's own predicate, before the current token, is "is only/just <material>"
        ("the flap ... is only rubber")."""
        k = next((k for k, t in enumerate(self.toks) if t.start >= topic.span[1]), None)
        while k is not None and k + 2 < self.pos and self.norm(k) not in HARD:
            if (self.norm(k) in COPULA or self.norm(k) in ("'s",)) and \
                    self.norm(k + 1) in lx.PREDICATE_NOMINAL_SKIP and \
                    self.norm(k + 2) in lx.MATERIAL_WORDS and (
                        self.is_punct(k + 3) or self.norm(k + 3) in lx.CONJUNCTIONS):
                return True
            k += 1
        return False

    def pointed_at(self, m: Mention) -> bool:
        """The mention has a demonstrative: "that bead screen"."""
        k = next((k for k, t in enumerate(self.toks) if t.start >= m.span[0]), 0)
        return k > 0 and self.norm(k - 1) in lx.DEMONSTRATIVES

    def confirm_topic(self, first: int, last: int) -> bool:
        """A predicate of "it" (tokens ``first``..``last``: "it's only plastic beads") after
        an implicit traversal whose topic another noun competed with: when it shares a word
        that is no adjective with that topic ("that bead screen by the till"), it describes
        the topic, which becomes the traversal's object; the predicate names nothing."""
        topic, pending = self.unclear_topic, self.implicit_pending
        if topic is None or pending is None:
            return False
        def bag(names: list[str]) -> set[str]:
            return {singular(w) for w in names
                    if w not in lx.COMMON_ADJECTIVES and w not in lx.DETERMINERS and
                    w not in lx.ADVERBS}
        said = [self.norm(k) for k in range(first, last + 1)]
        if not bag(topic.name.lower().split()) & bag(said):
            return False
        mode, negated, cue = pending
        cue = self.implicit_literal or cue
        self.implicit_pending = self.unclear_topic = None
        self.begin_group((mode, negated, cue))
        self.assign(topic, mode == Mode.TRAVERSE and not negated, cue)
        self.c.coord_ok = False
        return True

    def make_subject(self, m: Mention) -> None:
        """``m`` (the head a participle or location phrase modified) is the subject of the
        predicate that follows."""
        if m.role in (Role.SUBJECT, Role.NONE):
            m.role = Role.SUBJECT
            if m not in self.c.subjects:
                self.c.subjects.append(m)

    def competing(self, refs: list[Mention], plural: bool | None = None,
                  places: bool = True) -> bool:
        """Whether the sentence (from the antecedent's own mention on, which may be in the
        sentence before: "the lamp is behind the curtain; go through it") names another noun
        (not one describing the topic) that a pronoun could also mean. ``plural``: the
        pronoun's number ("them" cannot mean "the floor"); None: any noun competes.
        ``places``: whether a room or corridor could be meant (not by "drive over it":
        "There's a cable cover across the corridor. Drive over it", issue 13, fresh23)."""
        names = {r.name for r in refs}
        starts = [k for k, m in enumerate(self.mentions) if any(m is r for r in refs)]
        first = min([self.sent_first_mention, *starts])
        # a place named before the antecedent ("you go through the canteen, there's a ribbon
        # curtain, you can go through it") is where the new topic is, never what is meant
        begin = min((r.span[0] for r in refs), default=0)
        return any(m.name not in names and m.role != Role.AGENT and not m.describes and
                   m.head not in lx.GROUND_NOUNS and not (
                       m.head in lx.PLACE_NOUNS and (m.span[0] < begin or not places)) and (
            plural is None or (singular(m.head) != m.head) == plural)
            for m in self.mentions[first:])

    def introduced(self, head: str, mods: tuple[str, ...]) -> Mention | None:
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
            self.trav_cue_at = c.cue_at


__all__ = ["TopicRules"]
