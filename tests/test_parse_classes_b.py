"""Classes of safe miss fixed in session 2026-12-25 b (issue 13): each class is tested on new
wordings made up for this file (none of these sentences is in a labelled file), with probes
around it that must stay untraversable."""

from __future__ import annotations

import pytest

from parsekit import attrs, check


# ----------------------------------------------- caution phrases the lexicon lacked
@pytest.mark.parametrize(("text", "expected"), [
    ("Steer away from the printer.", {"printer": False}),
    ("Please steer well away from the gas bottles by the shed.", {"gas bottles": False}),
    ("Take care near the fish tank and the lamp.", {"fish tank": False, "lamp": False}),
    ("Take care next to the incubator.", {"incubator": False}),
    ("Take care on the ramp, it is steep.", {"ramp": False}),
    ("You should make no contact with the drip stands.", {"drip stands": False}),
    ("No contact with the easel, please.", {"easel": False}),
    # beside a permission, each keeps its own cue
    ("Push through the flap, but steer away from the bins.", {"flap": True, "bins": False}),
    ("Take care by the piano and drive over the mat.", {"piano": False, "mat": True}),
])
def test_caution_phrases(text: str, expected: dict[str, bool]) -> None:
    check(text, expected)


@pytest.mark.parametrize("text", [
    "Steer away from the curtain.",
    "Take care near the mat, don't drive over it.",
    "There must be no contact with the curtain.",
])
def test_caution_phrases_never_traverse(text: str) -> None:
    assert not any(attrs(text).values()), (text, attrs(text))
