"""Stage 4 of the rules backend: cue attachment, as layers a newcomer can read one at a time.

Each layer is a class in its own module; each builds on the ones before it (and only on
those), so a module can be read knowing only the layers below it:

0. :mod:`.state` -- ``AttachmentState``: tokens, the current clause, the noun phrases read,
   the ledger of statements (a name stated twice is traversable only if every statement
   says so) and the antecedent of a pronoun;
1. :mod:`.cautions` -- caution lifting ("no need to avoid X", "don't go around X");
2. :mod:`.topics` -- implicit objects resolved to the clause's or sentence's topic;
3. :mod:`.corrections` -- corrections, exclusions, contrasts;
4. :mod:`.predicates` -- what a clause says about its subject ("is traversable", "is the
   way through", "floor mats, traversable", "Crossing X is forbidden");
5. :mod:`.clauses` -- clause boundaries, relative and participle phrases, run-on clauses;
6. :mod:`.objects` -- cue phrases and their explicit objects, pronouns, noun phrases;
7. :mod:`.tokens` -- ``Attachment``: the left-to-right pass that tries the *token rules* in
   the order :data:`travnav.instruction.rules.TOKEN_RULES` gives.

Negation scope is decided only in :mod:`travnav.instruction.negation`; every word list is in
:mod:`travnav.instruction.lexicon`.
"""

from travnav.instruction.attach.tokens import Attachment

__all__ = ["Attachment"]
