"""Landmark-name matching for the instruction stage: the shared normaliser of
:mod:`travnav.names` (kept here so instruction code imports it from its own package)."""

from travnav.names import (
    head_and_modifiers,
    name_words,
    names_match,
    normalise,
    occurs_in,
    singular,
)

__all__ = ["head_and_modifiers", "name_words", "names_match", "normalise", "occurs_in",
           "singular"]
