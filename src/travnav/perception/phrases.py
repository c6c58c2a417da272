"""Mapping what a detector says back to what it was asked: each returned phrase to exactly
one requested landmark, or to none (then the detection is dropped, or stays an obstacle).

Grounding DINO decodes its labels from token positions, so it returns fragments ("glass
oil" for "glass oil lamp"), word pieces ("##van"), empty strings and two prompts merged
("curtain chair"); recorded detections carry whatever class_id the recorder wrote. The rule
is strict, because a wrong mapping onto a traversable landmark clears what it covers: the
prompt whose normalised name equals the phrase; else the one prompt with the phrase's head
noun and compatible modifiers (:func:`travnav.names.names_match`: "blue curtain" answers
"curtain"; of nested ones, "curtain" and "red curtain" for "big red curtain", the most
specific). Anything else maps to none: fragments without the head noun ("glass oil"), a
phrase about another head ("door frame" for "door"), a phrase that also names another
requested landmark ("curtain chair", "person behind curtain" when both are asked for), word
pieces and empty phrases. Their regions then count as obstacles.
"""

from __future__ import annotations

from collections.abc import Sequence

from travnav.names import head_and_modifiers, normalise


def match_phrase(phrase: str, prompts: Sequence[str]) -> int | None:
    """Index of the one prompt ``phrase`` answers, or None (see the module docstring)."""
    if not isinstance(phrase, str) or "##" in phrase:
        return None
    key = normalise(phrase)
    if not key:
        return None
    names = [normalise(p) for p in prompts]
    exact = [i for i, n in enumerate(names) if n == key]
    if exact:
        return exact[0]
    words = set(key.split())
    head, mods = head_and_modifiers(key)
    if any(set(n.split()) <= words and head_and_modifiers(n)[0] != head
           for n in names if n):
        return None  # the phrase also names another landmark: two prompts merged
    cands = []
    for i, n in enumerate(names):
        h, m = head_and_modifiers(n)
        if h == head and (m <= mods or mods <= m):
            cands.append((i, m))
    if not cands:
        return None
    # nested modifiers ("curtain" < "red curtain"): the most specific prompt the phrase has
    # every modifier of; modifiers that conflict ("red" vs "blue curtain"): ambiguous
    within = [(i, m) for i, m in cands if m <= mods]
    if within and len(within) == len(cands):
        best = max(within, key=lambda c: len(c[1]))
        return best[0] if all(m <= best[1] for _, m in within) else None
    return cands[0][0] if len(cands) == 1 else None
