"""Comparing landmark names: head nouns with plural normalisation, non-contradicting modifiers.

Used by the benchmark (predicted vs labelled) and by the openai backend (does a name the LLM
returned occur in the instruction?).
"""

from __future__ import annotations

import re

_WORD_RE = re.compile(r"[a-z0-9]+(?:[-'][a-z0-9]+)*")
_F_PLURALS = {"leaves": "leaf", "shelves": "shelf", "knives": "knife", "wolves": "wolf",
              "halves": "half", "loaves": "loaf", "calves": "calf"}
_IRREGULAR = {"people": "person", "children": "child", "men": "man", "women": "woman",
              "feet": "foot", "mice": "mouse", "geese": "goose", "teeth": "tooth"}


def singular(word: str) -> str:
    """English singular of a lower-case noun, by suffix rules ("bushes" -> "bush")."""
    w = word.lower()
    if w in _IRREGULAR:
        return _IRREGULAR[w]
    if w in _F_PLURALS:
        return _F_PLURALS[w]
    if len(w) > 4 and w.endswith("ies"):
        return w[:-3] + "y"
    if len(w) > 3 and w.endswith(("ches", "shes", "xes", "sses", "zzes")):
        return w[:-2]
    if len(w) > 3 and w.endswith("s") and not w.endswith(("ss", "us", "is", "ous")):
        return w[:-1]
    return w


def name_words(name: str) -> list[str]:
    """Lower-case words of a name, singularised."""
    return [singular(w) for w in _WORD_RE.findall(name.lower())]


def head_and_modifiers(name: str) -> tuple[str, frozenset[str]]:
    """(singular head noun, set of modifiers) of a landmark name ("the red curtains")."""
    ws = [w for w in name_words(name) if w not in ("the", "a", "an")]
    if not ws:
        return "", frozenset()
    return ws[-1], frozenset(ws[:-1])


def names_match(a: str, b: str) -> bool:
    """Same head noun and modifiers that do not contradict (one set contains the other)."""
    ha, ma = head_and_modifiers(a)
    hb, mb = head_and_modifiers(b)
    return bool(ha) and ha == hb and (ma <= mb or mb <= ma)


def occurs_in(name: str, text: str) -> bool:
    """Every word of ``name`` occurs in ``text`` (plural-insensitive): not an invented name."""
    have = set(name_words(text))
    want = name_words(name)
    return bool(want) and all(w in have for w in want)
