"""Last stage of the rules backend, and the safety veto on every backend's output.

``finalize`` checks landmarks, whoever proposed them:

- a name must be a noun phrase with a noun head: a name that is only an adjective ("red"), an
  adverb, a pronoun, a participle ("hanging"), a filler ("um") or an idiom word ("free",
  "worries") is dropped (issue 13, class 1), and LLM names are cut at a participle or verb
  that follows the noun ("ribbons hanging" -> "ribbons", "metal door stays closed" ->
  "metal door": class 2);
- a person or an animal ("the kids", "the dog") is never traversable;
- a room, corridor or other place (:data:`~.lexicon.PLACE_NOUNS`: "take the service
  corridor", "go through the restaurant") is a destination or a route, never a traversable
  landmark: a traversable one is dropped;
- the same name stated twice (case, articles, plurals folded) is traversable only if every
  statement says so;
- names sharing a head noun (class 5): a traversable (or corrected) name less specific than
  another landmark of the instruction is dropped when a more specific traversable name says
  the same thing ("the curtain, the green one" -> "green curtain"; "the curtain, I mean the
  red one"), else a traversable one is made untraversable, because its detector prompt would
  also find the other ("curtain" finds the blue curtain that "not the blue one" excluded).
  An explicit untraversable general name stays ("avoid the curtains; the grey ones can be
  pushed aside": "curtains" 0, "grey curtains" 1).
"""

from __future__ import annotations

from dataclasses import replace

from travnav.instruction import lexicon as lx
from travnav.instruction.chunker import is_adverb, is_participle, placeholder_named
from travnav.instruction.types import Landmark
from travnav.names import head_and_modifiers, normalise

_NOT_HEADS = (lx.PRONOUNS_REF | lx.PRONOUNS_OTHER | lx.DETERMINERS | lx.QUANTIFIERS
              | lx.PREPOSITIONS | lx.CONJUNCTIONS | (lx.AUXILIARIES - {"can"}) | lx.NEGATORS
              | lx.NEVER_LANDMARK | lx.COMMON_ADJECTIVES | lx.AGENT_NOUNS | lx.STATE_VERBS_S)


_NEVER_HEADS = _NOT_HEADS - lx.COMMON_ADJECTIVES


def is_landmark_name(name: str, ing_noun: bool = False) -> bool:
    """A noun phrase with a noun head: not an adjective, adverb, pronoun, participle, filler
    or idiom word, and no filler inside. ``ing_noun``: the head is an -ing word the rules'
    chunker read as a noun after a determiner ("the rigging", "the coaming"), which an LLM's
    bare "hanging" is not."""
    words = normalise(name).split()
    if not words:
        return False
    head = words[-1]
    if len(words) > 1 and head in lx.COMMON_ADJECTIVES and head not in _NEVER_HEADS:
        pass  # a noun after its modifiers: "fairy lights", "ceiling light"
    elif head in lx.COMMON_ADJECTIVES and head not in _NEVER_HEADS and \
            name.lower().split()[-1] != head and name.lower().endswith("s"):
        pass  # an adjective written plural is a noun: "the greens"
    elif placeholder_named(head, words[:-1]):
        pass  # "bead thing", "display case": a placeholder head after a noun modifier
    elif head in _NOT_HEADS or is_adverb(head) or head.isdigit() or (
            is_participle(head) and not _plural_as_written(name) and not (
                ing_noun and head.endswith("ing"))):
        return False  # a participle ("hanging"), but "seedlings" is a plural noun
    return not any(w in lx.FILLERS or w in lx.INTERJECTIONS for w in words)


def _plural_as_written(name: str) -> bool:
    """The name's last word was written with a plural -s ("seedlings", "beddings"): a noun,
    since participles take no plural."""
    last = name.lower().split()[-1] if name.split() else ""
    # long enough to be a derived noun ("seedling", "railing"), not a root ("swings")
    return last.endswith("s") and len(last) > 7 and is_participle(last[:-1])


def clean_name(name: str) -> str:
    """Cut what follows a noun phrase's head in a proposed name: trailing participles, verbs
    and their complements ("ribbons hanging" -> "ribbons", "metal door stays closed" ->
    "metal door", "divider made of cardboard" -> "divider")."""
    words = name.split()
    for k, w in enumerate(words[1:], 1):
        lw = w.lower()
        if lw in lx.STATE_VERBS_S or lw in lx.RELATIVE_PRONOUNS or lw in lx.AUXILIARIES or (
                is_participle(lw) and lw not in lx.ING_ED_NOUNS and k > 0 and (
                    k == len(words) - 1 or words[k + 1].lower() in lx.PREPOSITIONS
                    or words[k + 1].lower() in lx.COMMON_ADJECTIVES)) or (
                lw in lx.PREPOSITIONS and lw != "of"):
            words = words[:k]
            break
    while len(words) > 1 and (is_participle(words[-1].lower())
                              or words[-1].lower() in lx.STATE_VERBS_S):
        words = words[:-1]
    return " ".join(words)


def finalize(landmarks: tuple[Landmark, ...] | list[Landmark],
             mentioned: tuple[tuple[str, str | None, tuple[int, int]], ...] = (),
             ing_nouns: frozenset[str] = frozenset(),
             coordinated: frozenset[frozenset[str]] = frozenset(),
             places: bool = True) -> tuple[Landmark, ...]:
    """The veto and merge described in the module docstring; order is kept. ``mentioned``:
    every noun phrase of the instruction as (name, the name it refines, span); ``ing_nouns``:
    lower-case names whose -ing head the rules read as a noun; ``coordinated``: pairs of
    lower-case names listed together under one cue ("the curtain and the shower curtain"),
    distinct things, so the less specific one is no restatement and stays. A traversable
    name that a later "the X one" refines, or that only one more specific noun phrase (no
    landmark itself) could mean, takes the more specific name ("the blinds ..., they're
    those plastic ones" -> "plastic blinds"); one less specific than another noun phrase of
    the instruction that is no traversable landmark is made untraversable. ``places``:
    whether a traversable place is dropped here (the rules drop theirs after the evidence
    gate, which reads them as the cue's other objects: :func:`drop_places`)."""
    kept = [lm for lm in landmarks if is_landmark_name(lm.name) or (
        lm.name.lower() in ing_nouns and is_landmark_name(lm.name, ing_noun=True))]
    kept = [replace(lm, traversable=False, cue=f"{lm.cue} (untraversable: a person or animal)")
            if lm.traversable and head_and_modifiers(lm.name)[0] in lx.LIVING_NOUNS else lm
            for lm in kept]
    merged: dict[str, Landmark] = {}
    for lm in kept:
        key = normalise(lm.name)
        first = merged.get(key)
        if first is None:
            merged[key] = lm
        elif first.traversable and not lm.traversable:
            merged[key] = replace(first, traversable=False, cue=lm.cue)
    out: list[Landmark] = []
    items = list(merged.values())
    for lm in items:
        head, mods = head_and_modifiers(lm.name)
        finer = [o for o in items if o is not lm and head_and_modifiers(o.name)[0] == head
                 and mods < head_and_modifiers(o.name)[1]
                 and not (o.traversable == lm.traversable and frozenset(
                     (lm.name.lower(), o.name.lower())) in coordinated)]
        if not finer:
            fine = [(m, ref, sp) for m, ref, sp in mentioned if _finer_name(lm.name, m)
                    and frozenset((lm.name.lower(), m.lower())) not in coordinated]
            if lm.traversable and fine:
                refined = [(m, sp) for m, ref, sp in fine
                           if ref is not None and normalise(ref) == normalise(lm.name)]
                if len(refined) == 1 and len(fine) == 1:  # "..., they're those plastic ones"
                    lm = replace(lm, name=refined[0][0], span=refined[0][1])
                elif len({normalise(m) for m, _, _ in fine}) == 1 and (
                        lm.span is None or all(sp[0] < lm.span[0] for _, _, sp in fine)):
                    # "the steel plate ... is rated, roll over the plate": the one finer noun
                    # phrase, about which nothing else was stated, is the one meant (one said
                    # after it is another thing: "go through both curtains. Only the staff
                    # use the first curtain": issue 13, fresh22)
                    lm = replace(lm, name=fine[0][0])
                else:
                    lm = replace(lm, traversable=False,
                                 cue=f"{lm.cue} (untraversable: the instruction also names "
                                     f"{fine[0][0]!r})")
            out.append(lm)
            continue
        if any(o.traversable for o in finer) and (lm.traversable or "(corrected)" in (
                lm.cue or "")):
            continue  # restated more specifically: "the curtain, the green one", "the
            # curtain, I mean the red one"; an explicit "avoid the curtains" stays
        restated = {normalise(m) for m, ref, _ in mentioned
                    if ref is not None and normalise(ref) == normalise(lm.name)}
        if not lm.traversable and not any(o.traversable for o in finer) and any(
                normalise(o.name) in restated for o in finer):
            continue  # one untraversable thing restated: "the laundry bags, those blue ones"
        if lm.traversable:
            cue = f"{lm.cue} (untraversable: less specific than {finer[0].name!r})" \
                if lm.cue else f"less specific than {finer[0].name!r}"
            lm = replace(lm, traversable=False, cue=cue)
        out.append(lm)
    return drop_places(out) if places else tuple(out)


def drop_places(landmarks: tuple[Landmark, ...] | list[Landmark]) -> tuple[Landmark, ...]:
    """A room, corridor or other place is where the robot goes or the way it takes, never an
    obstacle it may traverse ("take the service corridor", "you go through the restaurant"):
    a traversable one is no landmark (issue 13, fresh22). So is the bare floor it drives on
    ("go on the tiles instead", "walk on the floor": :data:`~.lexicon.FLOOR_SURFACE_NOUNS`,
    issue 13, fresh23); a named surface ("the tiled floor", "the rubber tiles") stays."""
    def route(lm: Landmark) -> bool:
        head, mods = head_and_modifiers(lm.name)
        return head in lx.PLACE_NOUNS or (head in lx.FLOOR_SURFACE_NOUNS and not mods)

    return tuple(lm for lm in landmarks if not (lm.traversable and route(lm)))


def _finer_name(coarse: str, fine: str) -> bool:
    """``fine`` has the head of ``coarse`` and strictly more modifiers."""
    hc, mc = head_and_modifiers(coarse)
    hf, mf = head_and_modifiers(fine)
    return bool(hc) and hc == hf and mc < mf and is_landmark_name(fine)


__all__ = ["clean_name", "drop_places", "finalize", "is_landmark_name"]
