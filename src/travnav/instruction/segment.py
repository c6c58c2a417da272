"""Stage 1 of the rules backend: tokens, spoken disfluencies, sentences.

``tokenize`` splits the text into words and punctuation with character spans and normalises
informal spellings; ``clean`` drops what a speaker did not mean as words ("um", "uh",
", like,", a cut-off "thr-" before "through", a repeated "the, the"), keeping every other
token's span, so names still point into the original text. Sentences end at hard punctuation
(:data:`~travnav.instruction.lexicon.HARD_PUNCT`); clauses inside them are the attachment
stage's business (:mod:`travnav.instruction.rules`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache

from travnav.instruction import lexicon as lx

# Abbreviations with periods and decimals are one token each, so their periods end no
# sentence ("Dr. Khan says ...", "the curtain, i.e. the blue one", "stay 1.5 metres back").
_ABBREVIATION = (r"(?i:(?<![A-Za-z])(?:i\.e|e\.g|a\.m|p\.m|a\.k\.a|etc)\.)|(?i:and/or)"
                 r"|(?i:(?<![A-Za-z])(?:dr|mr|mrs|ms|mx|prof)\.(?=\s))|\d+\.\d+")
_TOKEN_RE = re.compile(_ABBREVIATION + r"|[A-Za-z0-9]+(?:[-'][A-Za-z0-9]+)*"
                       r"|[.!?;:,()\u2014\u2013-]|\n|\S")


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


def tokenize(text: str, line_breaks: frozenset[int] = frozenset()) -> list[Token]:
    """Split ``text`` into tokens with character spans, normalising informal spellings.

    Curly apostrophes become straight ones; "thru" -> "through", "u" -> "you"; "4"/"2" become
    "for"/"to" only when a determiner or pronoun follows ("watch out 4 the rocks").
    ``line_breaks``: positions where the caller's text had a line break (validation turns it
    into a space): each ends a sentence, as a list or checklist line does.
    """
    clean_text = text.replace("\u2019", "'")
    raw = [(m.group(0), m.start(), m.end()) for m in _TOKEN_RE.finditer(clean_text)]
    out: list[Token] = []
    for k, (word, s, e) in enumerate(raw):
        norm = word.lower()
        if norm == "\n":
            norm = "."  # a line break ends a sentence (a list, a checklist)
        parts = norm.split("-")
        if len(parts) > 1 and parts[-1] and all(
                p and parts[-1].startswith(p) and (
                    len(p) <= 2 or (len(p) == 3 and len(parts[-1]) - len(p) >= 3))
                for p in parts[:-1]):  # not a reduplication: "pom-poms", "tom-tom"
            norm = parts[-1]  # a stutter: "g-g-go" -> "go", "c-curtain" -> "curtain"
            s = e - len(norm)  # the token is the completed word, its span inside the text
        norm = lx.INFORMAL.get(norm, norm)
        norm = lx.ABBREVIATIONS.get(norm, norm)
        if "." in norm and norm.replace(".", "", 1).isdigit():
            norm = norm.replace(".", "", 1)  # a decimal reads as a number: "1.5" -> "15"
        if norm in lx.NUMBER_WORDS_BEFORE_NP and k + 1 < len(raw):
            nxt = raw[k + 1][0].lower()
            if nxt in lx.DETERMINERS or nxt in lx.PRONOUNS_REF or nxt in lx.PRONOUNS_OTHER:
                norm = lx.NUMBER_WORDS_BEFORE_NP[norm]
        if norm in lx.ONE_HOMOPHONES and k > 1 and raw[k - 2][0].lower() in lx.DETERMINERS \
                and raw[k - 1][0].lower() in lx.COMMON_ADJECTIVES | lx.MATERIAL_WORDS:
            norm = "one"  # "the white won" (a transcript's homophone): "the white one"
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
    if line_breaks:
        marks = [Token(text[k:k + 1], ".", k, k + 1) for k in sorted(line_breaks)
                 if 0 <= k < len(text) and not any(t.start <= k < t.end for t in split)]
        split = sorted(split + marks, key=lambda t: t.start)
    return split


def _is_soft(t: Token) -> bool:
    return t.norm in lx.SOFT_PUNCT


def spoken_punctuation(tokens: list[Token]) -> list[Token]:
    """Punctuation read out as words ("the bead curtain comma then ...", "full stop") becomes
    the mark it names: a transcript otherwise makes "bead curtain comma"
    one noun phrase. After a determiner or adjective-like word it stays a word ("a full
    stop", "the comma"); only a mark between two other words, or at the end, is read."""
    out: list[Token] = []
    k = 0
    n = len(tokens)
    while k < n:
        hit = None
        prev = out[-1].norm if out else ""
        if k > 0 and prev not in lx.DETERMINERS and prev not in lx.PREPOSITIONS and \
                not tokens[k - 1].is_punct:
            for phrase, mark in lx.SPOKEN_PUNCTUATION.items():
                m = len(phrase)
                if tuple(t.norm for t in tokens[k:k + m]) == phrase and (
                        hit is None or m > hit[0]):
                    hit = (m, mark)
        if hit is not None:
            m, mark = hit
            a = tokens[k]  # the mark keeps the first word's span (spans stay exact)
            out.append(Token(a.text, mark, a.start, a.end))
            k += m
            continue
        out.append(tokens[k])
        k += 1
    return out


_QUOTES = frozenset('"\u201c\u201d\u2018')


def drop_quotes(tokens: list[Token]) -> list[Token]:
    """Quotation marks around a name ("the 'quiet room' door") are no punctuation: a quote
    mark attached to the next word opens, one attached to the word before closes an open
    quote; an apostrophe after a plural ("the kids' toys") stays."""
    out: list[Token] = []
    open_quote = False
    for k, t in enumerate(tokens):
        if t.norm in _QUOTES:
            continue
        if t.norm == "'":
            nxt = tokens[k + 1] if k + 1 < len(tokens) else None
            prev = tokens[k - 1] if k > 0 else None
            opens = nxt is not None and nxt.start == t.end and (
                prev is None or prev.end < t.start)
            closes = open_quote and prev is not None and prev.end == t.start
            if opens or closes:
                open_quote = opens
                continue
        out.append(t)
    return out


def clean(tokens: list[Token]) -> list[Token]:
    """Drop spoken disfluencies: fillers (and one comma next to them), comma-bounded fillers
    (", like,"), a cut-off word before its completion ("thr- through"), and an immediate
    repetition of a word ("the, the curtain", "I, I don't"). Punctuation read out as words
    becomes punctuation (:func:`spoken_punctuation`); quotation marks go
    (:func:`drop_quotes`)."""
    toks = spoken_punctuation(drop_quotes(list(tokens)))
    out: list[Token] = []
    k = 0
    n = len(toks)
    while k < n:
        t = toks[k]
        if t.norm in lx.FILLERS and _self_repair(toks, k, out):
            # "the red hose, er, the green one": a hesitation before "the X one" is a
            # spoken correction, read as one ("sorry"), not dropped
            out.append(Token(t.text, "sorry", t.start, t.end))
            k += 1
            continue
        if t.norm in lx.FILLERS:
            # "X, um, Y" -> "X, Y": the comma after the filler goes with it
            k += 1
            if k < n and _is_soft(toks[k]) and (not out or _is_soft(out[-1])):
                k += 1
            continue
        if _is_soft(t) and out is not None:
            hit = _comma_filler(toks, k + 1)
            if hit is not None and hit < n and _is_soft(toks[hit]):
                out.append(t)
                k = hit + 1  # ", like," -> ","
                continue
            if hit is not None and toks[k + 1:hit] and (
                    tuple(x.norm for x in toks[k + 1:hit]) in lx.VOCATIVE_FILLERS) and (
                    hit == n or toks[hit].norm in (".", "!", "?")):
                k = hit  # "..., pet?" -> "...?": a term of address ends the sentence
                continue
        # "thr- through": a cut-off start of the next word
        if (k + 2 < n and toks[k + 1].norm == "-" and toks[k + 2].norm.startswith(t.norm)
                and toks[k + 2].norm != t.norm and t.norm[:1].isalpha()
                and toks[k + 1].start == t.end):
            k += 2
            continue
        if _cut_off(toks, k):
            # "Go thr-- sorry, over", "the ru-- the rubber mat": a word broken off is no
            # word, and its dashes go with it
            k += 1
            while k < n and toks[k].norm in _DASHES:
                k += 1
            continue
        out.append(t)
        k += 1
    # "the, the curtain" / "the the curtain": keep the last of an immediate repetition
    result: list[Token] = []
    k = 0
    while k < len(out):
        t = out[k]
        nxt = out[k + 1] if k + 1 < len(out) else None
        nxt2 = out[k + 2] if k + 2 < len(out) else None
        if not t.is_punct and nxt is not None and nxt.norm == t.norm:
            k += 1
            continue
        if not t.is_punct and t.norm in _REPEATABLE and nxt is not None and _is_soft(nxt) \
                and nxt2 is not None and nxt2.norm == t.norm:
            k += 2
            continue
        if not t.is_punct and k + 4 < len(out) and out[k + 1].norm in _DETERMINER_RESTARTS \
                and _is_soft(out[k + 2]) and out[k + 3].norm == t.norm and \
                out[k + 4].norm == out[k + 1].norm:
            k += 3  # "not the, um, not the coir one": a restart of two words
            continue
        restart = _restart(out, k) if t.norm in _DETERMINER_RESTARTS else None
        if restart is not None:
            k = restart  # "the, I mean the screen": the restart's determiner goes on
            continue
        result.append(t)
        k += 1
    return result


_DASHES = frozenset("-\u2014\u2013")


@cache
def vocabulary() -> frozenset[str]:
    """Every single word the lexicon lists (its word sets, phrase tuples and keys)."""
    out: set[str] = set()

    def add(v: object) -> None:
        if isinstance(v, str):
            out.update(v.split())
        elif isinstance(v, (frozenset, set, tuple, list)):
            for x in v:
                add(x)
        elif isinstance(v, dict):
            for x, y in v.items():
                add(x)
                add(y)

    for name, v in vars(lx).items():
        if name.isupper():
            add(v)
    return frozenset(w for w in out if w.isalpha())


# Words a cut-off start is read as the start of, besides the text's later words: the cue
# words a speaker breaks off and restates ("thr-- over", "acr- through").
_CUE_WORDS = (lx.PREPOSITIONS | lx.MOTION_VERBS | frozenset(lx.TRANSITIVE_CUES)
              | lx.TRAVERSE_PREPS | lx.AROUND_PREPS)


def _cut_off(toks: list[Token], k: int) -> bool:
    """Token ``k`` is a word broken off (issue 13, fresh22: "Go thr-- sorry, over", "drive
    ov- go over"): a dash right after it and none of it before the next word ("--", or "-"
    and a space), and it is no word of the lexicon but the start of one (or of a later word
    of the text, or two letters at most, or a determiner's phrase started again right after
    the dash: "the cur-- the flap"). A word of the lexicon, or one that starts no cue word nor
    later word ("the mat-- sorry, the rug"), stays."""
    t = toks[k]
    if not t.norm.isalpha() or k + 1 >= len(toks) or toks[k + 1].norm not in _DASHES \
            or toks[k + 1].start != t.end:
        return False
    after = toks[k + 2] if k + 2 < len(toks) else None
    if after is not None and after.start == toks[k + 1].end and after.norm not in _DASHES \
            and not after.is_punct:
        return False  # a hyphenated word written apart ("thr-ough" is one token anyway)
    w = t.norm
    if w in vocabulary() or lx.lemma(w) in vocabulary():
        return False
    starts = _CUE_WORDS | {x.norm for x in toks[k + 2:]}
    j = k + 1
    while j < len(toks) and toks[j].norm in _DASHES:
        j += 1
    # "the cur-- the flap": a determiner right after the dash starts the phrase again
    restart = j < len(toks) and toks[j].norm in lx.DETERMINERS and \
        toks[k - 1].norm in lx.DETERMINERS if k > 0 else False
    return len(w) <= 2 or restart or any(v != w and v.startswith(w) for v in starts)


def _self_repair(toks: list[Token], k: int, out: list[Token]) -> bool:
    """A filler between commas after a noun phrase, followed by an elliptical "the X one"
    ("the red hose, er, the green one", "that mat, um, no, the blue one"): the speaker
    repairs the name just said."""
    n = len(toks)
    if not out or not _is_soft(out[-1]) or len(out) < 2 or out[-2].is_punct:
        return False
    j = k + 1
    while j < n and (_is_soft(toks[j]) or toks[j].norm in lx.FILLERS):
        j += 1
    if j >= n or toks[j].norm not in _REPAIR_DETERMINERS:
        return False
    for m in range(j + 1, min(j + 5, n)):
        if toks[m].is_punct:
            return False
        if toks[m].norm in ("one", "ones"):
            return m > j + 1  # at least one attribute: "the green one"
    return False


_REPAIR_DETERMINERS = lx.words("the that this")


# Words whose repetition across a comma is a restart, not a list ("the, the curtain").
# Demonstratives and "it" are left out: "go through it, it's light" is two clauses.
_REPEATABLE = lx.words("the a an my your our their his her some i we")


_DETERMINER_RESTARTS = lx.words("the a an")


def _restart(toks: list[Token], k: int) -> int | None:
    """Index of the determiner that restarts a noun phrase after a bare determiner at ``k``
    and a hesitation between commas ("the, I mean the", "the, what's it called, the"),
    else None."""
    if k + 1 >= len(toks) or not _is_soft(toks[k + 1]):
        return None
    for phrase in lx.RESTART_PHRASES:
        j = k + 2
        m = len(phrase)
        if tuple(t.norm for t in toks[j:j + m]) != phrase:
            continue
        j += m
        if j < len(toks) and _is_soft(toks[j]):
            j += 1
        if j < len(toks) and toks[j].norm in _DETERMINER_RESTARTS:
            return j
    return None


def _comma_filler(toks: list[Token], k: int) -> int | None:
    """End index of a comma-bounded filler phrase starting at ``k``, else None."""
    for phrase in lx.COMMA_FILLERS:
        m = len(phrase)
        if tuple(t.norm for t in toks[k:k + m]) == phrase:
            return k + m
    return None


__all__ = ["Token", "clean", "drop_quotes", "spoken_punctuation", "tokenize", "vocabulary"]
