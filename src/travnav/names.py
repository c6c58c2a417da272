"""Landmark names, one normaliser for every stage: case, articles and plurals folded
("The Curtains" -> "curtain"), head nouns with non-contradicting modifiers.

The parsers, the detectors (mapping a returned phrase to a requested landmark), the simulated
catalogue and segmentation (a detection's label against the parse's attributes) all use it,
so "curtains", "Curtain" and "the curtain" are one landmark everywhere.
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


#: Words that only point at a noun: dropped by :func:`normalise`.
ARTICLES = frozenset({"the", "a", "an", "this", "that", "these", "those", "some", "my", "your",
                      "our", "their", "his", "her", "its"})


def normalise(name: str) -> str:
    """The canonical form of a landmark name: lower case, no articles or determiners, every
    word singular ("The red Curtains" -> "red curtain")."""
    return " ".join(w for w in name_words(name) if w not in ARTICLES)


def head_and_modifiers(name: str) -> tuple[str, frozenset[str]]:
    """(singular head noun, set of modifiers) of a landmark name ("the red curtains")."""
    ws = normalise(name).split()
    if not ws:
        return "", frozenset()
    return ws[-1], frozenset(ws[:-1])


def covers(prompt: str, name: str) -> bool:
    """True when ``prompt`` names ``name``: the same head noun and every modifier of the prompt
    in the name ("curtain" covers "blue curtain"; "red curtain" does not)."""
    hp, mp = head_and_modifiers(prompt)
    hn, mn = head_and_modifiers(name)
    return bool(hp) and hp == hn and mp <= mn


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
