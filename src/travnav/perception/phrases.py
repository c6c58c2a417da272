"""Mapping what a detector says back to what it was asked: each returned phrase to exactly
one requested landmark, or to none (then the detection is dropped, or stays an obstacle).

Grounding DINO decodes its labels from token positions, so it returns fragments ("glass
oil" for "glass oil lamp"), word pieces ("##van"), empty strings and two prompts merged
("curtain chair"); recorded detections carry whatever class_id the recorder wrote. The rule,
most specific first: the prompt whose normalised name equals the phrase; else the single
prompt every word of which occurs in the phrase (a merged phrase naming two prompts is
ambiguous: none; of nested ones, "curtain" and "red curtain" in "big red curtain", the most
specific); else the single prompt whose words contain every word of the phrase
(a fragment of one prompt only). Word pieces and empty phrases map to none.
"""

from __future__ import annotations

from collections.abc import Sequence

from travnav.names import normalise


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
        return exact[0] if len({names[i] for i in exact}) == 1 else None
    words = set(key.split())
    within = [i for i, n in enumerate(names) if n and set(n.split()) <= words]
    if within:
        # nested candidates ("curtain" in "red curtain"): the most specific one; otherwise
        # (two different landmarks merged) ambiguous
        best = max(within, key=lambda i: len(set(names[i].split())))
        nested = all(set(names[i].split()) <= set(names[best].split()) for i in within)
        return best if nested else None
    fragment = [i for i, n in enumerate(names) if n and words <= set(n.split())]
    return fragment[0] if len(fragment) == 1 else None
