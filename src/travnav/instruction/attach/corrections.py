"""Cue attachment, layer 3: contrasts and corrections.

- **Corrections** ("actually", "no wait", "I mean", "my mistake", "or rather"): the latest
  statement is retracted (its landmarks untraversable) and the next bare noun phrase takes
  over its cue (``correct``, ``is_fragment``); a bare material after a correction stands for
  the antecedent's noun ("the red curtain, no wait, the glass" -> "glass curtain").
- **Exclusions** ("not the Y", "rather than the Y", "except the Y"): the next noun phrase is
  untraversable (``match_exclusion``).
- **Contrast permission**: "X is fine." lets the robot through only as the contrast of a
  negated traversal (``bare_permission``).

Word lists: ``CORRECTION_STARTS``, ``CORRECTION_PHRASES``, ``EXCLUSION_PHRASES``,
``MATERIAL_WORDS``, ``BARE_PERMISSION``.
"""

from __future__ import annotations

from travnav.instruction import lexicon as lx
from travnav.instruction.attach.state import (
    HARD,
    SOFT_PUNCT,
    Clause,
    Mention,
)
from travnav.instruction.attach.topics import TopicRules
from travnav.instruction.chunker import NounPhrase, chunk_at, is_content
from travnav.instruction.matching import singular
from travnav.instruction.roles import Mode


class CorrectionRules(TopicRules):
    """Layer: contrasts and corrections (see the module docstring)."""

    def match_correction(self, i: int) -> int | None:
        n = self.norm(i)
        for phrase in lx.CORRECTION_PHRASES:
            if tuple(self.norm(i + k) for k in range(len(phrase))) == phrase:
                return i + len(phrase)
        if n == "wait" and (self.norm(i - 1) in lx.WAIT_VERB_BEFORE or
                            self.norm(i + 1) in lx.WAIT_VERB_AFTER):
            return None  # "cross the mat then wait", "wait for me": the verb
        if n in lx.CORRECTION_STARTS:
            return i + 1
        if n == "no" and (self.norm(i + 1) in SOFT_PUNCT or self.norm(i + 1) in HARD
                          or self.norm(i + 1) in lx.CORRECTION_STARTS or i + 1 >= len(self.toks)):
            return i + 1
        if n == "no" and self.match_phrase(i + 1, lx.RETRACTION_PHRASES) is not None:
            return i + 1  # "go through the curtain no better not"
        if n == "no" and self.last_np_end == i - 1 and self.norm(i + 1) in ("the", "a", "an"):
            return i + 1  # a transcript's "through the red curtain no the blue curtain"
        return None

    def correct(self, k: int) -> int:
        """Retract the latest statement; the next bare noun phrase takes over its cue."""
        self.end_clause()
        # the latest statement; when the latest cue set nothing (a destination: "go through
        # the curtain into the back room, oh, hang on, ..."), the one before it
        keys = self.last_group or (self.prev_group if self.last_group_mode is not None and
                                   self.last_group_mode[0] == Mode.GOAL else [])
        for key in keys:
            e = self.entries[key]
            if e.traversable:
                e.traversable = False
                e.cue = f"{e.cue} (corrected)" if e.cue else "corrected"
        self.inherit = self.last_group_mode
        self.stamp += 1
        self.last_correction = self.stamp
        self.c = Clause()
        # swallow "no", commas after the marker: "actually no, ..."
        while self.norm(k) in ("no", ",", "-", "\u2014", "wait", "sorry", "actually"):
            k += 1
        return k

    def narrowing(self, i: int) -> int | None:
        """"Go through both strip curtains; well, only the first strip curtain, ...": an
        "only" that opens a clause and names, more specifically, one of the things the latest
        traversal allowed is a correction that restricts it (issue 13, fresh22): the earlier
        statement is retracted and only the named one takes its cue (what is said of the
        others after it, "the second strip curtain's jammed", stands). The index of the noun
        phrase, else None."""
        if self.norm(i) != "only" or self.last_group_mode is None or \
                self.last_group_mode[0] != Mode.TRAVERSE or self.last_group_mode[1]:
            return None
        b = i - 1
        while b >= 0 and self.norm(b) in lx.NARROWING_LEADS:
            b -= 1
        if b >= 0 and self.norm(b) not in HARD and self.norm(b) != ",":
            return None
        np = chunk_at(self.toks, i + 1, text=self.text)
        if np is None or np.elliptical or not np.modifiers or np.head in ("one", "ones"):
            return None
        head = singular(np.head)
        wider = [e for key in self.last_group if (e := self.entries[key]).traversable
                 and singular(e.name.lower().split()[-1]) == head
                 and not set(np.modifiers) <= set(e.name.lower().split()[:-1])]
        return i + 1 if wider else None

    def retract_last(self) -> None:
        """The latest statement is taken back: its landmarks become untraversable."""
        for key in self.last_group:
            e = self.entries[key]
            if e.traversable:
                e.traversable = False
                e.cue = f"{e.cue} (retracted)" if e.cue else "retracted"
        self.inherit = None

    def match_exclusion(self, i: int) -> int | None:
        """'not the Y', 'instead of the Y', 'except the Y' -> end index of the phrase."""
        j = i
        while self.norm(j) in SOFT_PUNCT:
            j += 1
        if self.match_phrase(j, lx.RETRACTION_PHRASES) is not None:
            return None  # "Not on your life.": a refusal, read by the retraction rule
        phrases = lx.EXCLUSION_PHRASES
        if self.norm(j) == "but" and self.last_np_end == j - 1 and self.quantified_np:
            phrases = (*phrases, ("but",))  # "any curtain but the red one"
        for phrase in phrases:
            m = len(phrase)
            if tuple(self.norm(j + k) for k in range(m)) == phrase:
                nxt = self.norm(j + m)
                manner = (("rather", "than"), ("instead", "of"), ("not",), ("than",))
                if nxt in lx.AROUND_PREPS and self.norm(j + m + 1) in ("it", "them") and \
                        phrase in manner:
                    return j + m + 2  # "through the curtain rather than round it": a manner
                if nxt in lx.TRAVERSE_PREPS and self.norm(j + m + 1) in ("it", "them") and \
                        phrase in manner and self.other_traverse_prep(nxt):
                    # "go over the foam hurdle, not under it": the way across, a manner
                    # (issue 13, fresh22); the thing is still traversed
                    return j + m + 2
                if lx.lemma(nxt) in lx.MOTION_VERBS and phrase in manner and \
                        self.norm(j + m + 1) in lx.AROUND_PREPS and \
                        self.norm(j + m + 2) in ("it", "them"):
                    return j + m + 3  # "... than go round it"
                bare_name = False
                if nxt in lx.PREPOSITIONS and self.norm(j + m + 1) in lx.DETERMINERS:
                    m += 1  # "but not over the hose"
                    nxt = self.norm(j + m)
                elif nxt in lx.TRAVERSE_PREPS and self.bare_name_at(j + m + 1):
                    m += 1  # "but not over teddy": a name without a determiner
                    nxt = self.norm(j + m)
                    bare_name = True
                if nxt in lx.DETERMINERS or nxt in lx.PRONOUNS_REF or bare_name:
                    if phrase == ("not",) and self.norm(j - 1) in ("do", "does", "did"):
                        return None
                    if phrase == ("not",) and j == i and self.norm(j - 1) in lx.COPULA and \
                            nxt in ("a", "an") and self.predicate_noun_ends(j + 1):
                        return None  # "it's not a cushion.": a negated predicate noun
                    return j + m
        return None

    def predicate_noun_ends(self, k: int) -> bool:
        """The noun phrase at ``k`` ends its clause ("it's not a cushion.", "..., so"): a
        predicate noun, not a phrase with a relative clause of its own ("That is not a
        curtain you should go through")."""
        np = chunk_at(self.toks, k, text=self.text)
        e = np.last + 1 if np is not None else k
        return np is not None and (e >= len(self.toks) or self.is_punct(e) or
                                   self.norm(e) in lx.CONJUNCTIONS)

    def other_traverse_prep(self, prep: str) -> bool:
        """The clause is a positive traversal of an object just named, by a traversal
        preposition other than ``prep`` ("go over the hurdle" before "not under it")."""
        c = self.c
        words = (c.cue or "").lower().split()
        return c.mode == Mode.TRAVERSE and not c.neg and c.cue_has_object and \
            not c.forced_neg and not c.carry_neg and bool(words) and \
            words[-1] in lx.TRAVERSE_PREPS and words[-1] != prep and \
            self.last_np_end == self.pos - 1

    def bare_name_at(self, k: int) -> bool:
        """A single content word that is no verb, adverb or adjective and ends its clause:
        a name used without a determiner ("teddy", "Lego")."""
        n = self.norm(k)
        return k < len(self.toks) and is_content(self.toks[k]) and \
            lx.lemma(n) not in lx.KNOWN_LEMMAS and n not in lx.COMMON_ADJECTIVES and \
            n not in lx.TRAVERSE_ADJECTIVES and n not in lx.UNTRAVERSABLE_ADJECTIVES and (
                k + 1 >= len(self.toks) or self.is_punct(k + 1))

    def bare_permission(self, i: int, k: int) -> int:
        """'X is fine.' with no verb: it lets the robot through only as the contrast of a
        negated traversal: the same head with another attribute ("Don't go through the red
        curtain. The blue one is fine.") or a clause introduced by "but" ("... must not be
        driven over, but the grass mat around it is fine"). Otherwise nothing is stated."""
        c = self.c
        if self.trav_cue is not None and c.subjects:
            cue, neg, heads = self.trav_cue
            same_head = any(singular(m.head) in heads for m in c.subjects)
            # a contrast word before or right after: "The doormat's fine though."
            contrast = c.contrast or self.norm(k + 1) in lx.TRAILING_CONTRAST or \
                self.semicolon_contrast(i, k)
            if neg and (same_head or contrast):
                text = f"{cue} ... {self.span_text(i, k)}" if cue else self.span_text(i, k)
                self.begin_group((Mode.TRAVERSE, False, text))
                for m in c.subjects:
                    self.assign(m, not c.forced_neg, text, explicit=True)
        c.subjects = []
        return k + 1

    def semicolon_contrast(self, i: int, end: int) -> bool:
        """The clause of the predicate at ``i`` (its last word at ``end``) follows a
        semicolon and closes its sentence, and the latest (negated) traversal cue stands
        before the semicolon with no other sentence end between: "Don't drive on the verge;
        the path is fine." (a semicolon joining a prohibition and "X is fine" is the
        contrast "but" would mark). Across a full stop, after a comma, or with more said
        after it ("...; the mat is fine, go over it": the cue that follows decides) it is
        not."""
        nxt = self.norm(end + 1)
        if nxt and nxt not in (".", "!"):
            return False
        k = self.c.start - 1
        while k >= 0 and (self.norm(k) in SOFT_PUNCT or self.norm(k) in lx.CONJUNCTIONS) \
                and self.norm(k) != ";":
            k -= 1
        if k < 0 or self.norm(k) != ";" or not 0 <= self.trav_cue_at < k:
            return False
        return not any(self.norm(j) in HARD for j in range(self.trav_cue_at, k))

    def material_ellipsis(self, np: NounPhrase) -> bool:
        """A bare material after a correction stands for the antecedent's head: "go through
        the red curtain, no wait, the glass" -> "glass curtain" (a traversable "glass" would
        clear every window). After an exclusion ("not the glass") and alone ("go through the
        glass") it stays the noun "glass"."""
        if np.modifiers or np.head not in lx.MATERIAL_WORDS or np.elliptical:
            return False
        nxt = self.norm(np.last + 1)
        if nxt and nxt not in HARD and nxt not in SOFT_PUNCT:
            return False
        if self.inherit is None or self.exclude_cue is not None:
            return False
        refs = self.antecedent(plural=False)
        return bool(refs) and singular(refs[0].head) != singular(np.head)

    def is_fragment(self, m: Mention) -> bool:
        """The mention is a bare phrase clause ("..., actually no, the blue one."): it is
        followed by a boundary or the end, so it can take over a corrected cue."""
        k = next((k for k, t in enumerate(self.toks) if t.start >= m.span[1]), len(self.toks))
        # ... also with a location by a pronoun ("not the netting, the canvas flap next to
        # it.": issue 13, fresh23)
        loc = k + 2 if self.norm(k) in lx.NEXT_TO_WORDS and self.norm(k + 1) == "to" else \
            k + 1 if self.norm(k) in ("beside", "behind", "by", "near", "past") else None
        if loc is not None and self.norm(loc) in ("it", "them"):
            k = loc + 1
        nxt = self.norm(k)
        return not nxt or nxt in HARD or nxt in SOFT_PUNCT or nxt in lx.CONJUNCTIONS


__all__ = ["CorrectionRules"]
