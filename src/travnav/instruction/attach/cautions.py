"""Cue attachment, layer 1: caution lifting.

A caution cue can be *lifted* instead of stated: "no need to avoid the wedge", "you don't
have to go around the banner", "don't go around the curtain, go through it" (a negated
caution verb). A lifted caution makes nothing untraversable and nothing traversable: a later
statement ("just go through it") decides. A negated *harm* verb ("don't hit", "don't bump
into") is a caution, never lifted. The markers are ``lexicon.OPTIONAL_MARKERS`` (read by the
``fixed_phrase`` token rule) and ``lexicon.LIFTABLE_AVOID``.

To extend: add the verb to ``LIFTABLE_AVOID`` (or a marker to ``OPTIONAL_MARKERS``) and a
test in ``tests/test_instruction_stages.py``.
"""

from __future__ import annotations

from travnav.instruction import lexicon as lx
from travnav.instruction.attach.state import AttachmentState


class CautionRules(AttachmentState):
    """Layer: caution lifting (see the module docstring)."""

    def caution_lifted(self) -> bool:
        """The clause's avoid cue is lifted, not stated: "no need to avoid", "you don't have
        to go around", "don't go around the curtain" (a negated caution verb). A negated harm
        verb ("don't hit", "don't bump into") is a caution, not a lifted one."""
        c = self.c
        if c.optional:
            return True
        if not c.neg or not c.cue or c.forced_neg:
            return False
        words = [w for w in c.cue.lower().split()
                 if w not in lx.NEGATORS and w not in lx.AUXILIARIES and w not in ("no", "do")]
        return bool(words) and lx.lemma(words[0]) in lx.LIFTABLE_AVOID and \
            words[-1] not in lx.LIFTABLE_AVOID_LAST_BLOCKERS


__all__ = ["CautionRules"]
