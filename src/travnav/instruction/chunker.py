"""Tokeniser and grammar-based noun-phrase chunker for the rules backend.

Hand-written because no offline chunker with bundled data installs from PyPI (see
:mod:`travnav.instruction.lexicon`). The grammar is small and closed-class driven:

    NP     := (DET | QUANT | NUMBER)* MOD* HEAD
    MOD    := content word (adjective, colour, material, participle, noun used as modifier)
    HEAD   := the last content word of the run
    content word := a word that is not a determiner, preposition, conjunction, auxiliary,
                    pronoun, negator, adverb (-ly or listed) or number, and, after the first
                    word of the phrase, not a known verb ("the curtain turn left" stops at turn)

Instructions are short imperatives, where such a chunk is the object of the cue verb; the
noun phrase keeps its distinguishing modifiers ("orange wooden wall", "lamp post") and drops
articles, numbers and non-visual words ("the damn chair" -> "chair").
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from travnav.instruction import lexicon as lx

_TOKEN_RE = re.compile(r"[A-Za-z0-9]+(?:[-'][A-Za-z0-9]+)*|[.!?;:,()\u2014\u2013-]|\S")


@dataclass(frozen=True)
class Token:
    """A word or punctuation mark: ``text`` as written, ``norm`` normalised, char span."""

    text: str
    norm: str
    start: int
    end: int

    @property
    def is_punct(self) -> bool:
        return not self.norm[:1].isalnum() and self.norm not in ("'s", "'re")


@dataclass(frozen=True)
class NounPhrase:
    """A chunk: the token index range it covers and the name/span of its modifiers + head."""

    first: int  # first token (determiner included)
    last: int  # last token (inclusive), the head
    name: str
    span: tuple[int, int]
    head: str  # normalised head word
    modifiers: tuple[str, ...]


def tokenize(text: str) -> list[Token]:
    """Split ``text`` into tokens with character spans, normalising informal spellings.

    Curly apostrophes become straight ones; "thru" -> "through", "u" -> "you"; "4"/"2" become
    "for"/"to" only when a determiner or pronoun follows ("watch out 4 the rocks").
    """
    clean = text.replace("\u2019", "'")
    raw = [(m.group(0), m.start(), m.end()) for m in _TOKEN_RE.finditer(clean)]
    out: list[Token] = []
    for k, (word, s, e) in enumerate(raw):
        norm = word.lower()
        norm = lx.INFORMAL.get(norm, norm)
        if norm in lx.NUMBER_WORDS_BEFORE_NP and k + 1 < len(raw):
            nxt = raw[k + 1][0].lower()
            if nxt in lx.DETERMINERS or nxt in lx.PRONOUNS_REF or nxt in lx.PRONOUNS_OTHER:
                norm = lx.NUMBER_WORDS_BEFORE_NP[norm]
        out.append(Token(text[s:e], norm, s, e))
    # Split "'s"/"'re" contractions of be ("it's", "they're") into their own token.
    split: list[Token] = []
    for t in out:
        for suffix in ("'s", "'re"):
            if t.norm.endswith(suffix) and len(t.norm) > len(suffix) and t.norm not in ("let's",):
                cut = t.end - len(suffix)
                split.append(Token(t.text[: -len(suffix)], t.norm[: -len(suffix)], t.start, cut))
                split.append(Token(t.text[-len(suffix):], suffix, cut, t.end))
                break
        else:
            split.append(t)
    return split


def is_adverb(norm: str) -> bool:
    """Listed adverbs and -ly words (except a few -ly nouns such as "family")."""
    return norm in lx.ADVERBS or (norm.endswith("ly") and len(norm) > 4
                                  and norm not in lx.LY_NOUNS)


def is_closed_class(norm: str) -> bool:
    return (norm in lx.DETERMINERS or norm in lx.PREPOSITIONS or norm in lx.CONJUNCTIONS
            or norm in lx.AUXILIARIES or norm in lx.PRONOUNS_OTHER or norm in lx.NEGATORS
            or norm in lx.PRONOUNS_REF)


def is_content(tok: Token) -> bool:
    """Could be a modifier or head of a noun phrase."""
    n = tok.norm
    if tok.is_punct or n.isdigit():
        return False
    return not (is_closed_class(n) or is_adverb(n))


def chunk_at(tokens: list[Token], i: int, *, text: str) -> NounPhrase | None:
    """The noun phrase starting at token ``i`` (determiners allowed first), or None.

    A phrase whose head would be a reference word ("one") is returned with head "one" so the
    caller can resolve it ("the grey one" -> "grey curtain").
    """
    j = i
    n = len(tokens)
    had_det = False
    while j < n and (tokens[j].norm in lx.DETERMINERS or tokens[j].norm in lx.QUANTIFIERS
                     or tokens[j].norm.isdigit()):
        if tokens[j].norm in ("one", "ones") and had_det:
            break
        had_det = True
        j += 1
    words: list[int] = []
    while j < n:
        t = tokens[j]
        if t.norm in ("one", "ones") and (had_det or words):
            words.append(j)
            j += 1
            break
        if t.norm in ("left", "right") and j + 1 < n and (
                is_content(tokens[j + 1]) or tokens[j + 1].norm in ("one", "ones")) and (
                had_det or words):
            words.append(j)  # "the left door"
            j += 1
            continue
        if t.norm == "can" and words and (j + 1 >= n or tokens[j + 1].is_punct or tokens[
                j + 1].norm in lx.CONJUNCTIONS or tokens[j + 1].norm in lx.PREPOSITIONS):
            words.append(j)  # the noun "can": "the trash can", "watering can."
            j += 1
            break
        if not is_content(t):
            break
        if words and _starts_clause(t.norm):
            break  # a verb after the phrase: "the curtain turn left", "the bush avoiding"
        words.append(j)
        j += 1
    if not words:
        return None
    kept = [k for k in words if tokens[k].norm not in lx.NON_DISTINGUISHING] or words[-1:]
    name_words = [_surface(tokens[k]) for k in kept]
    head = tokens[words[-1]].norm
    return NounPhrase(first=i, last=words[-1], name=" ".join(name_words),
                      span=(tokens[kept[0]].start, tokens[kept[-1]].end), head=head,
                      modifiers=tuple(tokens[k].norm for k in kept[:-1]))


def _starts_clause(norm: str) -> bool:
    """A verb that starts a new clause when it follows a noun (plural -s forms excluded, so
    "speed bumps" and "steps" stay nouns)."""
    if norm.endswith("s") and not norm.endswith("ss") and norm not in lx.IRREGULAR_LEMMAS:
        return False
    return lx.lemma(norm) in lx.CLAUSE_VERBS


def _surface(tok: Token) -> str:
    """Lower-case unless an acronym as written ("IV pole")."""
    if len(tok.text) > 1 and tok.text.isupper():
        return tok.text
    return tok.text.lower()
