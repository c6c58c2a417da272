"""Stage 2 of the rules backend: the grammar-based noun-phrase chunker.

Hand-written because no offline chunker with bundled data installs from PyPI (see
:mod:`travnav.instruction.lexicon`). The grammar is small and closed-class driven:

    NP     := (DET | QUANT | NUMBER)* MOD* HEAD
    MOD    := content word (adjective, colour, material, participle, noun used as modifier)
    HEAD   := the last content word of the run
    content word := a word that is not a determiner, preposition, conjunction, auxiliary,
                    pronoun, negator, adverb (-ly or listed), interjection or number, and,
                    after the first word of the phrase, not a known verb ("the curtain turn
                    left" stops at turn), not a participle that starts a clause ("the ribbons
                    hanging from ...", "the divider made of ...") and not a third-person
                    verb ("the metal door stays closed")

A partitive ("a bit of bunting", "a pile of boxes") gives the noun after "of"; a determiner
with only an adjective that can stand for a noun ("the blue", "not the right") gives that
adjective as head with ``elliptical`` set, for the caller to complete from the antecedent.

Instructions are short imperatives, where such a chunk is the object of the cue verb; the
noun phrase keeps its distinguishing modifiers ("orange wooden wall", "lamp post") and drops
articles, numbers and non-visual words ("the damn chair" -> "chair").
"""

from __future__ import annotations

from dataclasses import dataclass

from travnav.instruction import lexicon as lx
from travnav.instruction.segment import Token, tokenize


@dataclass(frozen=True)
class NounPhrase:
    """A chunk: the token index range it covers and the name/span of its modifiers + head."""

    first: int  # first token (determiner included)
    last: int  # last token (inclusive), the head
    name: str
    span: tuple[int, int]
    head: str  # normalised head word
    modifiers: tuple[str, ...]
    elliptical: bool = False  # "the blue": an adjective standing for "the blue <noun>"
    clause_after: bool = False  # a participle/relative clause follows ("... hanging from")
    partial: bool = False  # "the left set of beads": the name lost a distinguishing modifier


def is_adverb(norm: str) -> bool:
    """Listed adverbs and -ly words (except a few -ly nouns such as "family")."""
    return norm in lx.ADVERBS or (norm.endswith("ly") and len(norm) > 4
                                  and norm not in lx.LY_NOUNS)


def is_closed_class(norm: str) -> bool:
    return (norm in lx.DETERMINERS or norm in lx.PREPOSITIONS or norm in lx.CONJUNCTIONS
            or norm in lx.AUXILIARIES or norm in lx.PRONOUNS_OTHER or norm in lx.NEGATORS
            or norm in lx.PRONOUNS_REF or norm in lx.SUBORDINATORS)


def is_content(tok: Token) -> bool:
    """Could be a modifier or head of a noun phrase."""
    n = tok.norm
    if tok.is_punct or n.isdigit():
        return False
    return not (is_closed_class(n) or is_adverb(n) or n in lx.INTERJECTIONS
                or n in lx.FILLERS)


def placeholder_named(head: str, modifiers: tuple[str, ...] | list[str]) -> bool:
    """"the bead thing", "the glass display case": a placeholder head ("thing", "stuff") or a
    relational noun that is also an object ("case", "side") is a usable name only after a
    modifier that is no adjective, participle or non-visual word (a noun used as a
    modifier: "bead", "display"); "the other thing", "the worst case" name nothing."""
    return (head in lx.PLACEHOLDER_HEADS or head in lx.MODIFIABLE_NON_LANDMARK_HEADS) and any(
        w not in lx.COMMON_ADJECTIVES and w not in lx.NON_DISTINGUISHING and
        w not in lx.NEVER_LANDMARK and not is_participle(w) and not is_adverb(w)
        for w in modifiers)


def is_participle(norm: str) -> bool:
    """-ing/-ed forms and irregular participles that are no nouns ("hanging", "made")."""
    if norm in lx.ING_ED_NOUNS:
        return False
    if norm in lx.IRREGULAR_PARTICIPLES:
        return True
    if norm in lx.ED_NOUNS:
        return False  # "the flowerbed", "the bike shed"
    return len(norm) > 4 and (norm.endswith("ing") or (norm.endswith("ed")
                                                        and not norm.endswith("eed")))


def subject_verb_s(tokens: list[Token], j: int) -> bool:
    """Whether token ``j``, after a subject noun, is its third-person verb rather than a
    plural noun: a known verb's -s form after a singular word, before a preposition, adverb
    or determiner, with no other verb before the clause ends ("the cable runs across the
    threshold;" but "the speed bumps across the car park are low")."""
    if j >= len(tokens) or j == 0:
        return False
    t = tokens[j].norm
    if not (t.endswith("s") and not t.endswith("ss") and len(t) > 3) or \
            tokens[j - 1].norm.endswith("s"):
        return False
    nxt = tokens[j + 1].norm if j + 1 < len(tokens) else ""
    after = tokens[j + 2].norm if j + 2 < len(tokens) else ""
    if nxt in ("but", "and") and (after in lx.AUXILIARIES or after in lx.NEGATORS):
        return True  # "the bubble wrap pops but won't hurt you": a verb, known or not
    lem = lx.lemma(t)
    if lem == t or lem not in lx.KNOWN_LEMMAS:
        return False
    if nxt in ("as", "when", "if", "so", "once"):
        return True  # "the bead screen parts as you go through it"
    return _verb_context(tokens, j)


def subject_verb_past(tokens: list[Token], j: int) -> bool:
    """Whether token ``j`` is a subject's past-tense verb ("the cushions fell off the sofa"):
    an irregular past of a known verb before a preposition, adverb or determiner, with no
    auxiliary before the clause ends."""
    if j >= len(tokens) or j == 0:
        return False
    t = tokens[j].norm
    if t not in lx.IRREGULAR_PAST:
        return False
    return _verb_context(tokens, j)


def subject_verb_base(tokens: list[Token], j: int) -> bool:
    """Whether token ``j``, a known verb in its base form after a plural subject noun, is
    that subject's verb ("the bamboo strips part easily") rather than a compound's head: it
    must be followed by an adverb (a preposition could start the instruction after a
    speaker's name: "Khan says go through ..."), and no other verb may follow before the
    clause ends."""
    if j >= len(tokens) or j == 0:
        return False
    t = tokens[j].norm
    prev = tokens[j - 1].norm
    nxt = tokens[j + 1].norm if j + 1 < len(tokens) else ""
    if not (prev.endswith("s") and not prev.endswith("ss")) or lx.lemma(t) != t or \
            t in lx.AUXILIARIES or t.endswith("s"):
        return False
    if t in lx.KNOWN_LEMMAS and nxt in lx.SUBORDINATORS:
        return True  # "the baubles break if you look at them": the subject's verb
    # a known verb before any adverb; an unknown word only before an -ly adverb ("sway
    # gently"): no noun compound's head is followed by one
    ly = (nxt.endswith("ly") and is_adverb(nxt)) or (
        t in lx.KNOWN_LEMMAS and nxt in lx.COMMON_ADJECTIVES)  # "the streamers hang loose"
    # ... and a known verb before a bare object noun: "the hanging chains make noise but ..."
    obj = t in lx.KNOWN_LEMMAS and j + 1 < len(tokens) and is_content(tokens[j + 1]) and \
        lx.lemma(nxt) not in lx.KNOWN_LEMMAS
    # a motion verb before its preposition after a plain plural noun ("the hoses run across the
    # floor"), but not after an inflected verb ("Khan says go through ...")
    prep = nxt in lx.PREPOSITIONS and lx.lemma(t) in lx.MOTION_VERBS and lx.lemma(prev) == prev
    if not (ly or obj or prep or (t in lx.KNOWN_LEMMAS and (
            is_adverb(nxt) or nxt in lx.DETERMINERS))) or (nxt in lx.PREPOSITIONS and not prep):
        return False
    return _verb_context(tokens, j, allow_object=obj)


def _verb_context(tokens: list[Token], j: int, allow_object: bool = False) -> bool:
    """A verb's context after token ``j``: an adverb, preposition or determiner next (or,
    with ``allow_object``, a bare object noun), and no auxiliary before the clause ends (a
    conjunction ends it: "the chains make noise but are harmless")."""
    nxt = tokens[j + 1].norm if j + 1 < len(tokens) else ""
    if nxt not in lx.PREPOSITIONS and nxt not in lx.DETERMINERS and not is_adverb(nxt) and \
            not allow_object:
        return False
    for tok in tokens[j + 1:]:
        if tok.norm in lx.HARD_PUNCT or tok.norm in lx.SOFT_PUNCT or \
                tok.norm in lx.CONJUNCTIONS:
            break
        if tok.norm in lx.AUXILIARIES:
            return False
    return True


def starts_modifier_clause(tokens: list[Token], j: int, subject: bool = False) -> bool:
    """Whether token ``j``, right after a noun, starts a participle or relative clause that
    modifies it: "hanging from the ceiling", "made of cloth", "taped to the floor", "that
    separates the beds", "my son dropped it", "stays closed"; for a subject, also its
    third-person verb, "runs across the threshold": :func:`subject_verb_s`)."""
    if j >= len(tokens):
        return False
    if subject and (subject_verb_s(tokens, j) or subject_verb_base(tokens, j) or
                    subject_verb_past(tokens, j)):
        return True
    t = tokens[j].norm
    nxt = tokens[j + 1].norm if j + 1 < len(tokens) else ""
    if t in lx.STATE_VERBS_S or t in lx.LABEL_PARTICIPLES:
        return True
    if t in lx.SPEECH_VERBS and j > 0 and speech_clause_at(tokens, j + 1):
        return True  # "the day staff said the robot ...": the speaker's verb ends the phrase
    if j > 0 and tokens[j - 1].norm in lx.LIVING_NOUNS and _plural_word(tokens[j - 1].norm) \
            and t in lx.ACTIVITY_VERBS and nxt in lx.PREPOSITIONS:
        return True  # "people lean on it", "the kids sit under it": the people's verb
    if t in lx.NOUN_LIKE_ADJECTIVES and nxt == "to":
        return True  # an adjective with its infinitive: "is the curtain safe to pass through?"
    if t.endswith("s") and not t.endswith("ss") and len(t) > 3 and j > 0 and \
            not tokens[j - 1].norm.endswith("s") and nxt in lx.VERB_OBJECT_STARTS:
        return True  # a third-person verb with its object: "the bead screen offers no ..."
    tok2 = tokens[j + 2] if j + 2 < len(tokens) else None
    if t.endswith("s") and not t.endswith("ss") and len(t) > 3 and j > 0 and \
            not tokens[j - 1].norm.endswith("s") and ((
                lx.lemma(t) != t and lx.lemma(t) in lx.KNOWN_LEMMAS) or t in lx.LOAD_VERBS_S) \
            and nxt.endswith("s") and not nxt.endswith("ss") \
            and j + 1 < len(tokens) and is_content(tokens[j + 1]) and (
                tok2 is None or tok2.is_punct or tok2.norm in lx.CONJUNCTIONS):
        return True  # ... and a bare plural object: "the trench cover plate takes forklifts,"
    if is_participle(t):
        # ... or an adjective complement: "a rope ladder lying flat on the floor"
        return nxt in lx.PREPOSITIONS or nxt in lx.DETERMINERS or nxt in lx.PRONOUNS_REF \
            or nxt in lx.ADVERBS or nxt in ("down", "up", "off", "out", "aside") or (
                t.endswith("ed") and nxt.endswith("ing") and is_participle(nxt)) or (
                nxt in lx.COMMON_ADJECTIVES and t in lx.POSTURE_PARTICIPLES)
    # "covering the hole", "lining the wall": an -ing noun used as a participle with an object
    # ("the sheeting that's hanging there": "that" before a verb is a relative pronoun)
    after = tokens[j + 2].norm if j + 2 < len(tokens) else ""
    if nxt == "that" and (after in lx.AUXILIARIES or after in lx.COPULA or
                          lx.lemma(after) in lx.KNOWN_LEMMAS or is_participle(after)):
        return False
    return t.endswith("ing") and t in lx.ING_ED_NOUNS and (
        nxt in ("the", "a", "an", "this", "that", "it", "them", "its", "their"))


def chunk_at(tokens: list[Token], i: int, *, text: str,
             subject: bool = False) -> NounPhrase | None:
    """The noun phrase starting at token ``i`` (determiners allowed first), or None.

    A phrase whose head would be a reference word ("one") is returned with head "one" so the
    caller can resolve it ("the grey one" -> "grey curtain"). ``subject``: the phrase stands
    where a clause's subject does (no cue yet), so a third-person verb after it ends it.
    """
    j = i
    n = len(tokens)
    if i + 2 < n and tokens[i].norm in ("either", "neither") and (
            tokens[i + 1].norm in lx.MOTION_VERBS or tokens[i + 1].norm in lx.TRANSITIVE_CUES) \
            and (tokens[i + 2].norm in lx.DETERMINERS or tokens[i + 2].norm in lx.PREPOSITIONS):
        return None  # "Either cross the rug or go round it": a conjunction before a verb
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
        if words and starts_modifier_clause(tokens, j, subject) and not (
                t.norm in lx.PARTITIVE_HEADS and j + 1 < n and tokens[j + 1].norm == "of") \
                and not _plural_after_inverted_copula(tokens, i, j):
            break  # "the ribbons hanging from ...", "the metal door stays closed"
        if had_det and not words and t.norm in lx.ELLIPTICAL_ADJECTIVES and (
                j + 1 >= n or not is_content(tokens[j + 1])) and tokens[j + 1 if j + 1 < n
                                                                 else j].norm not in ("one",
                                                                                      "ones"):
            return NounPhrase(first=i, last=j, name=_surface(t), span=(t.start, t.end),
                              head=t.norm, modifiers=(), elliptical=True)
        if (t.norm in ("left", "right", "back") or (
                t.norm == "first" and had_det and j + 1 < n
                and tokens[j + 1].norm not in ("one", "ones"))) and \
                j + 1 < n and (is_content(tokens[j + 1]) or tokens[j + 1].norm in (
                    "one", "ones")) and (had_det or words):
            words.append(j)  # "the left door", "the first strip curtain" (no adverb there)
            j += 1
            continue
        if t.norm == "can" and words and tokens[j - 1].norm in lx.CAN_MODIFIERS and (
                j + 1 >= n or tokens[j + 1].is_punct or tokens[j + 1].norm in lx.CONJUNCTIONS
                or tokens[j + 1].norm in lx.PREPOSITIONS):
            words.append(j)  # the noun "can": "the trash can", "watering can."
            j += 1
            break
        if words and (t.norm in lx.NUMBER_WORDS or (
                t.norm in ("number", "no") and j + 1 < n and (
                    tokens[j + 1].norm in lx.NUMBER_WORDS or tokens[j + 1].norm.isdigit()))):
            break  # "the bed number three", "bay four": the noun, not the number
        if not is_content(t):
            break
        if words and not t.norm.endswith("s") and lx.lemma(t.norm) == t.norm and \
                j + 1 < n and tokens[j + 1].norm in lx.SUBORDINATORS and \
                tokens[j - 1].norm.endswith("s") and not tokens[j - 1].norm.endswith("ss"):
            break  # "the baubles break if you look at them": the subject's verb
        if words and t.norm in lx.PREDICATIVE_ADJECTIVES:
            break  # "a cat asleep under it": an adjective after its noun is no part of it
        if words and t.norm in lx.NEXT_TO_WORDS and j + 1 < n and tokens[j + 1].norm == "to":
            break  # "the mat close to the oven": a location after the noun
        if words and t.norm in lx.OBJECT_COMPLEMENTS and (
                j + 1 >= n or tokens[j + 1].is_punct or tokens[j + 1].norm in lx.CONJUNCTIONS) \
                and _complement_verb_before(tokens, i):
            break  # "keep the wheelchair ramp clear": a complement, not the head
        if words and t.norm in ("bar", "barring", "save") and j + 1 < n and \
                tokens[j + 1].norm in ("the", "for", "a", "an"):
            break  # "all the mats bar the wet one": an exclusion, not a compound
        if words and _starts_clause(t.norm) and not (
                j + 1 < n and tokens[j + 1].norm in lx.AUXILIARIES):
            break  # a verb after the phrase: "the curtain turn left", "the bush avoiding"
            # (before a copula it is the compound's head: "the gravel drive is fine")
        words.append(j)
        j += 1
    if not words:
        return None
    last = words[-1]
    if (tokens[last].norm in lx.PARTITIVE_HEADS or tokens[last].norm in lx.EDGE_HEADS) and \
            last + 1 < n and tokens[last + 1].norm == "of":
        inner = chunk_at(tokens, last + 2, text=text)
        if inner is not None and not inner.elliptical and not inner.modifiers and \
                inner.head in lx.MATERIAL_WORDS and tokens[last].norm in lx.SHAPE_PARTITIVES:
            # "a sheet of plastic" -> "plastic sheet": a traversable "plastic" would clear
            # every plastic thing
            head_tok = tokens[last]
            return NounPhrase(first=i, last=inner.last,
                              name=f"{inner.name} {_surface(head_tok)}",
                              span=(head_tok.start, inner.span[1]), head=head_tok.norm,
                              modifiers=(inner.head,), clause_after=inner.clause_after)
        if inner is not None and not inner.elliptical:  # "a bit of bunting" -> "bunting"
            lost = any(tokens[k].norm not in lx.NON_DISTINGUISHING for k in words[:-1]) or \
                tokens[last].norm in lx.EDGE_HEADS  # "the edge of the rug": a part of it
            return NounPhrase(first=i, last=inner.last, name=inner.name, span=inner.span,
                              head=inner.head, modifiers=inner.modifiers,
                              clause_after=inner.clause_after, partial=lost)
    kept = [k for k in words if tokens[k].norm not in lx.NON_DISTINGUISHING] or words[-1:]
    name_words = [_surface(tokens[k]) for k in kept]
    head = tokens[words[-1]].norm
    return NounPhrase(first=i, last=words[-1], name=" ".join(name_words),
                      span=(tokens[kept[0]].start, tokens[kept[-1]].end), head=head,
                      modifiers=tuple(tokens[k].norm for k in kept[:-1]),
                      clause_after=starts_modifier_clause(tokens, words[-1] + 1, subject) or (
                          words[-1] + 1 < n and tokens[words[-1] + 1].norm in
                          lx.RELATIVE_PRONOUNS))


def _plural_after_inverted_copula(tokens: list[Token], i: int, j: int) -> bool:
    """Token ``j``, an -s word in a phrase opened at ``i`` right after a question's plural
    copula, is the plural head, no verb: "Are the foam tiles a problem for you?" (issue 13,
    fresh23: it named "foam")."""
    t = tokens[j].norm
    return i > 0 and tokens[i - 1].norm in ("are", "were", "aren't", "weren't") and \
        (i == 1 or tokens[i - 2].is_punct) and t.endswith("s") and not t.endswith("ss") and \
        lx.lemma(t) == t


def _complement_verb_before(tokens: list[Token], i: int) -> bool:
    """A verb that takes an object complement ("keep", "leave", "make", a copula, "with")
    before the phrase at ``i`` in its clause: "keep the ramp clear", "is the door open?". After
    any other verb the adjective-like word is the phrase's head ("go over the cable tidy")."""
    for k in range(i - 1, max(i - 7, -1), -1):
        w = tokens[k].norm
        if tokens[k].is_punct or w in lx.CONJUNCTIONS:
            return False
        if lx.lemma(w) in lx.COMPLEMENT_VERBS or w in lx.COPULA or w in lx.NEG_COPULA \
                or w == "with":
            return True
    return False


def speech_clause_at(tokens: list[Token], j: int) -> bool:
    """What a speaker said starts at ``j``: a determiner, a subject pronoun, a negator or
    "to" ("said the ramp is fine", "said you can", "said never to"), an imperative ("says go
    over it"), also after "me"/"us" ("told me the ramp is fine")."""
    if j >= len(tokens):
        return False
    w = tokens[j].norm
    if w in ("me", "us") and j + 1 < len(tokens) and tokens[j + 1].norm != "to":
        return speech_clause_at(tokens, j + 1)  # "told me the matting is ..."
    if w in ("yesterday", "today", "earlier", "again", "that") and j + 1 < len(tokens) and \
            tokens[j + 1].norm != w:
        return speech_clause_at(tokens, j + 1)  # "said yesterday that the mat ..."
    return w in lx.DETERMINERS or w in lx.SUBJECT_PRONOUNS or w in lx.NEGATORS or \
        w in ("to", "it", "it's", "that", "there's", "you're", "yes", "no") or (
            w in lx.MOTION_VERBS or w in lx.TRANSITIVE_CUES)  # "says go over it"


def _plural_word(norm: str) -> bool:
    return norm in lx.GATE_PLURAL_NOUNS or (norm.endswith("s") and not norm.endswith("ss")) \
        or norm in ("staff", "public", "crowd", "team", "family", "audience")


def _starts_clause(norm: str) -> bool:
    """A verb that starts a new clause when it follows a noun (plural -s forms excluded, so
    "speed bumps" and "steps" stay nouns)."""
    if norm.endswith("s") and not norm.endswith("ss") and norm not in lx.IRREGULAR_LEMMAS:
        return False
    if norm in lx.ING_ED_NOUNS:
        return False  # "the painted crossing"
    return lx.lemma(norm) in lx.CLAUSE_VERBS


def _surface(tok: Token) -> str:
    """Lower-case unless an acronym as written ("IV pole")."""
    if len(tok.text) > 1 and tok.text.isupper():
        return tok.text
    return tok.text.lower()


__all__ = ["NounPhrase", "Token", "chunk_at", "is_adverb", "is_content", "is_participle",
           "placeholder_named",
           "starts_modifier_clause", "tokenize"]
