"""The offline, deterministic rules backend: a pipeline of small stages.

1. **Segmentation** (:mod:`.segment`): tokens with spans, informal spellings, spoken
   disfluencies dropped ("um", ", like,", "thr- through", "the, the"); sentences end at hard
   punctuation; clauses (at commas and conjunctions) are stage 4's business.
2. **Noun-phrase chunking** (:mod:`.chunker`): a closed-class grammar; a phrase ends before a
   participle or relative clause ("the ribbons | hanging from ...", "the curtain | that ..."),
   a partitive gives its inner noun ("a bit of bunting"), "the blue" is an elliptical phrase.
3. **Negation scope** (:mod:`.negation`): the one place that decides whether a cue is negated.
4. **Cue attachment** (:mod:`.attach`, one module per layer: caution lifting, topics and
   implicit objects, corrections and contrasts, predicates, clause boundaries, cues and
   explicit objects): one left-to-right pass tries the token rules in the order
   :data:`TOKEN_RULES` gives, keeping a clause state
   (``Clause``: the cue's :class:`~.roles.Mode`, its negation, the clause's subjects). Each
   noun phrase gets a :class:`~.roles.Role`: the object of a traversal/avoid cue, a goal, a
   carried object, a location (phrases inside a participle, relative or location phrase are
   *inner* locations: never landmarks, topics or antecedents), a subject, or the robot
   itself. A cue left without an object (an implicit object: "X can be pushed aside, so just
   go through", "the coat rack, stay away from") applies to the clause's subject, else to the
   sentence's topic. Pronouns take their antecedent's place; "the red one", "not the blue"
   take the antecedent's head noun. Idioms ("feel free to", "no worries") are skipped whole;
   "no need to avoid X" and a negated caution verb ("don't go around X") lift a caution
   without stating anything.
5. **Merging and veto** (:mod:`.merge`, shared with the LLM backends): names that are no noun
   phrase are dropped, repeated names merged (traversable only if every statement says so),
   and a traversable name less specific than another landmark of the same head is dropped or
   made untraversable (its prompt would also find the other).
6. **The evidence gate** (:mod:`.gate`): every traversable landmark must pass a second,
   independent reading of the raw text: no question, condition, hypothetical, hearsay or
   uncertainty in its clause, no later correction, a cue that governs it directly or through
   a pronoun/implicit object with no competing noun, a clean noun-phrase name. Whatever fails
   is untraversable (the safe default).

Safety rules, in order of precedence:
- a landmark is traversable only when a traversal cue governs it and no negation does;
- a name stated twice keeps traversable only if every statement says so, unless a correction
  ("actually", "no, ...", "I mean") came between, in which case the later statement wins, or
  the earlier was a weak caution ("pass X carefully") and the later an explicit statement of
  traversability ("it is traversable");
- a corrected statement's landmarks drop to untraversable;
- a conservative safety net over negation scope (see :mod:`.negation`): clause negators,
  prohibitive words, excluding words, carried negation; a clause that only negates
  ("Absolutely not.", "or don't,") retracts the latest statement; a gerund subject
  ("Crossing the lawn is ...") is traversable only with a positive permission predicate;
- "X is fine." without a verb lets the robot through only as the contrast of a negated
  traversal (the same head noun, or a "but" clause);
- an implicit traversal object or a pronoun whose antecedent was only introduced ("there's a
  bed by the curtain, go through it") makes nothing traversable when the sentence names
  another noun the cue could mean;
- noun phrases no cue governs (locations, carried objects, "the patient is behind it") are
  not reported; the destination is reported as ``goal``, not as a landmark.
"""

from __future__ import annotations

from dataclasses import dataclass

from travnav.instruction.attach import Attachment
from travnav.instruction.gate import Noun, gate
from travnav.instruction.merge import drop_places, finalize
from travnav.instruction.segment import clean, tokenize
from travnav.instruction.types import Landmark, ParseResult
from travnav.instruction.validate import check_text
from travnav.names import name_words


@dataclass(frozen=True)
class Analysis:
    """A parse with its reasons: for each landmark name the clause that decided it, and the
    noun phrases read as locations (inside a participle, relative or location phrase, or
    governed by no cue): what ``--explain`` prints and what the LLM veto checks against."""

    result: ParseResult
    clauses: dict[str, str]
    locations: tuple[str, ...]
    nouns: tuple[Noun, ...] = ()  # every noun phrase read, for the evidence gate

    def explain(self) -> list[tuple[Landmark, str]]:
        """(landmark, clause) for each landmark, in order."""
        return [(lm, self.clauses.get(lm.name, "")) for lm in self.result.landmarks]


#: Stage 4's token rules, in the order they are tried at each token (the first that consumes
#: the token wins; see :mod:`travnav.instruction.attach.tokens` for what each reads and the
#: layer it hands the work to). The order matters: fixed phrases before cues (so "feel free
#: to" is no cue), corrections and exclusions before boundaries (", or rather, ..."), cues
#: before prepositions, pronouns before noun phrases.
TOKEN_RULES: tuple[str, ...] = (
    "skipped",  # tokens another rule already read
    "sentence_end",  # hard punctuation
    "fixed_phrase",  # idioms, idiom predicates, "no need to" (cautions layer)
    "irony_marker",  # "Yeah right, ...": nothing in the sentence passes
    "modifier_phrase",  # inside a participle/relative/location phrase (clauses layer)
    "direction_word",  # "then left past ..."
    "quantified_pronoun",  # "all of that", "all three"
    "negation_mark",  # clause negators, "under no circumstances" (negation.py)
    "correction",  # "actually", "I mean", "my mistake" (corrections layer)
    "exclusion",  # "not the Y", "rather than the Y" (corrections layer)
    "boundary",  # commas, conjunctions (clauses layer)
    "subject_predicate",  # "is traversable", "is fragile" (predicates layer)
    "obstacle_phrase",  # "in the way" (predicates layer)
    "retraction",  # "Scratch the hedge." (corrections layer)
    "checklist_predicate",  # "floor mats, traversable" (predicates layer)
    "run_on",  # a new imperative after a cue's object (clauses layer)
    "bare_passive",  # "must not be pushed;" (topics layer)
    "cue",  # cue phrases (objects layer)
    "preposition_rule",  # a preposition outside a cue phrase (objects layer)
    "number_suffix",  # "bed number three"
    "reference",  # pronouns, "the red one" (objects layer)
    "content_word",  # noun phrases, predicate adjectives/nouns (objects, predicates)
    "other_word",  # anything else
)


class RulesParser:
    """Lexicon + grammar parser; see the module docstring. Stateless and thread-safe.
    ``evidence_gate=False`` leaves out stage 6 (only to measure what it does: the benchmark's
    ``--no-gate``)."""

    name = "rules"

    def __init__(self, evidence_gate: bool = True) -> None:
        self.evidence_gate = evidence_gate

    def parse(self, text: str) -> ParseResult:
        return self.analyse(text).result

    def analyse(self, text: str) -> Analysis:
        """The parse, the clause that decided each landmark, and the location phrases.
        InputError for a non-str or a control character (see :func:`check_text`)."""
        breaks = frozenset(k for k, ch in enumerate(text) if ch in "\n\r\u2028\u2029\x85") \
            if isinstance(text, str) else frozenset()
        text = check_text(text)
        tokens = clean(tokenize(text, breaks))  # 1. segmentation: tokens, disfluencies dropped
        run = Attachment(text, tokens, TOKEN_RULES)  # 2.-4. chunking, negation, attachment
        raw = run.run()
        landmarks = finalize(raw.landmarks, mentioned=run.mentioned(),  # 5. merge, veto
                             ing_nouns=frozenset(run.ing_nouns),
                             coordinated=run.coordinated(), places=False)
        # 6. the evidence gate: a second, independent reading of the text
        nouns = tuple(Noun(m.name, m.span, m.inner, m.role.value, m.describes)
                      for m in run.mentions)
        if self.evidence_gate:
            landmarks = gate(text, landmarks, nouns, run.clauses, coordinated=run.coordinated())
        landmarks = drop_places(landmarks)  # after the gate, which reads them as co-objects
        # a goal with no word a name can have ("º") names nothing a detector can look for
        goal = raw.goal if raw.goal is not None and name_words(raw.goal) else None
        return Analysis(ParseResult(text, landmarks, goal), run.clauses, run.locations(), nouns)


__all__ = ["TOKEN_RULES", "Analysis", "RulesParser"]
