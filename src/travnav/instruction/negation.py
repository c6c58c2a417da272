"""Stage 3 of the rules backend: negation scope, decided here and only here.

Every question "is this cue negated?" goes through :func:`cue_negated`; the word lists are
in :mod:`travnav.instruction.lexicon` (``NEGATORS``, ``NEGATION_GAP``, ``NEGATION_CANCELLERS``,
``PROHIBITIVE``, ``AVOIDING_VERBS``, ``EXCLUDING_BEFORE_CUE``, ``CLAUSE_NEGATORS``,
``NEGATIVE_ADVERBIAL_NOUNS``). Scope, widest first:

- a clause negator ("neither", "nor", "nobody", "under no circumstances") or a negation
  carried over a comma ("Never, ever go ...") negates every cue of its clause (the caller
  passes these as ``clause_negated``);
- an avoiding verb or excluding phrase right before the cue ("avoid going through",
  "refrain from crossing", "without walking on", "instead of driving over");
- a negator shortly before the cue, over auxiliaries and gap words ("you are not allowed
  to cross", "do not ever go");
- a negator or prohibitive word anywhere earlier in the clause ("it is dangerous to ...").

A negator right before a canceller ("don't forget to", "don't hesitate to") negates nothing.
Erring towards negation is the safe side.
"""

from __future__ import annotations

from collections.abc import Callable

from travnav.instruction import lexicon as lx

Norm = Callable[[int], str]  # token index -> normalised word ("" outside the text)


def cue_negated(norm: Norm, i: int, *, clause_negated: bool,
                next_is_punct: Callable[[int], bool], start: int = 0) -> bool:
    """Whether the cue starting at token ``i`` is negated (see the module docstring).
    ``start``: the first token of the cue's clause, where a clause without punctuation
    begins (a transcript's run-on "do not go through X go through Y")."""
    if clause_negated:
        return True
    j = i - 1
    while norm(j) in lx.CUE_PREFIX_ADVERBS:
        j -= 1
    prev = norm(j)
    if (lx.lemma(prev) in lx.AVOIDING_VERBS and not _noun_use(norm, j)) or (
            prev == "from" and lx.lemma(norm(j - 1)) in lx.AVOIDING_VERBS
            and not _noun_use(norm, j - 1)):
        return True
    for phrase in lx.EXCLUDING_BEFORE_CUE:  # "without going", "instead of crossing"
        m = len(phrase)
        if tuple(norm(j - m + 1 + k) for k in range(m)) == phrase:
            return True
    return negator_near(norm, i, start) or negator_in_clause(norm, i, next_is_punct, start)


def suggestion(norm: Norm, j: int) -> bool:
    """The negator at ``j`` asks "why don't you ...?": a suggestion, no negation ("Why don't
    you nip through the fly screen": issue 13, fresh22)."""
    return norm(j - 1) == "why" and norm(j) in ("don't", "dont", "not") and \
        norm(j + 1) in ("you", "u", "we", "ya")


def negator_near(norm: Norm, i: int, start: int = 0) -> bool:
    """A negator at most six auxiliary/gap words before token ``i`` (not before ``start``)."""
    j = i - 1
    steps = 0
    while j >= start and steps < 6:
        n = norm(j)
        if n in lx.NEGATORS or (n == "no" and steps == 0):
            return norm(j + 1) not in lx.NEGATION_CANCELLERS and not suggestion(norm, j)
        if n in lx.NEGATION_GAP or (n in lx.AUXILIARIES and n not in lx.NEGATORS) \
                or n in ("do", "please") or (
                    n == "and" and lx.lemma(norm(j - 1)) in lx.PSEUDO_COORD_VERBS):
            j -= 1
            steps += 1
            continue
        return False
    return False


def negator_in_clause(norm: Norm, i: int, next_is_punct: Callable[[int], bool],
                      start: int = 0) -> bool:
    """A negator, prohibitive word or avoiding verb earlier in the clause of token ``i``
    (from ``start``, the clause's first token)."""
    j = i - 1
    while j >= start:
        n = norm(j)
        if n == "and" and lx.lemma(norm(j - 1)) in lx.PSEUDO_COORD_VERBS:
            j -= 1  # "don't try and get through": one verb chain
            continue
        if n in lx.HARD_PUNCT or n in lx.SOFT_PUNCT or n in lx.CONJUNCTIONS or \
                n in lx.CORRECTION_STARTS:
            return False
        if (n in lx.NEGATORS or (n == "no" and not next_is_punct(j + 1))) and \
                norm(j + 1) not in lx.NEGATION_CANCELLERS and not suggestion(norm, j):
            return True
        if n in lx.PROHIBITIVE or (lx.lemma(n) in lx.AVOIDING_VERBS and not _noun_use(norm, j)):
            return True
        j -= 1
    return False


def _noun_use(norm: Norm, j: int) -> bool:
    """An avoiding verb's word after a determiner is a noun ("the beaded curtain at the bar is
    fine to go through", "at the bus stop"): no negation (issue 13, fresh23)."""
    prev = norm(j - 1)
    return prev in lx.DETERMINERS or (
        norm(j - 2) in lx.DETERMINERS and prev.isalpha() and lx.lemma(prev) not in lx.KNOWN_LEMMAS
        and prev not in lx.ADVERBS and prev not in lx.NEGATORS and prev not in lx.AUXILIARIES
        and prev not in lx.AGENT_NOUNS and prev not in lx.GATE_ROBOT_NOUNS
        and prev not in lx.LIVING_NOUNS)  # "the bus stop", not "the robot stop"


def is_negation_signal(norm: Norm, i: int, next_is_punct: Callable[[int], bool]) -> bool:
    """Token ``i`` negates (a negator or "no" not cancelled, and "no" not alone before a
    comma, which is an answer or a correction)."""
    n = norm(i)
    return (n in lx.NEGATORS or n == "no") and norm(i + 1) not in lx.NEGATION_CANCELLERS \
        and not (n == "no" and next_is_punct(i + 1))


def negative_adverbial(norm: Norm, i: int) -> tuple[int, bool] | None:
    """'under no circumstances', 'on no account', 'no way' at token ``i``: (end index, True:
    it negates the clause); 'under any circumstances' gives (end index, False). Else None."""
    n = norm(i)
    j = i + 1 if n in lx.PREPOSITIONS else i
    if norm(j) in ("no", "any") and norm(j + 1) in lx.NEGATIVE_ADVERBIAL_NOUNS \
            and (j > i or norm(j) == "no"):
        return j + 2, norm(j) == "no"
    return None


__all__ = ["cue_negated", "is_negation_signal", "negative_adverbial", "negator_in_clause",
           "negator_near"]
