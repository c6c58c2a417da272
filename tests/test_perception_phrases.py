"""match_phrase: a detector's phrase to exactly one requested landmark, or none (strictly:
a wrong mapping onto a traversable landmark clears what it covers)."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from travnav.names import head_and_modifiers
from travnav.perception.phrases import match_phrase

PROMPTS = ["curtain", "chair", "glass oil lamp", "red curtain"]


def test_exact_normalised_names_win():
    assert match_phrase("curtain", PROMPTS) == 0
    assert match_phrase("The Curtains", PROMPTS) == 0
    assert match_phrase("red curtains", PROMPTS) == 3
    assert match_phrase("chair", PROMPTS) == 1
    assert match_phrase("glass oil lamps", PROMPTS) == 2


def test_the_head_noun_decides():
    # "curtain" and "red curtain" are nested: the most specific the phrase has
    assert match_phrase("big red curtain", PROMPTS) == 3
    assert match_phrase("blue curtain", PROMPTS) == 0  # only "curtain" is compatible
    assert match_phrase("oil lamp", PROMPTS) == 2  # a less specific name of the same head
    # another head noun: never mapped, however many words it shares
    assert match_phrase("person behind curtain", [*PROMPTS, "person"]) is None  # merged
    assert match_phrase("door frame", ["door"]) is None
    assert match_phrase("chair", ["chair cushion"]) is None


def test_fragments_merges_word_pieces_and_empty_phrases_map_to_none():
    assert match_phrase("glass oil", PROMPTS) is None  # the head noun is missing
    assert match_phrase("curtain chair", PROMPTS) is None  # two prompts merged
    assert match_phrase("##van", PROMPTS) is None
    assert match_phrase("", PROMPTS) is None
    assert match_phrase("the", PROMPTS) is None
    assert match_phrase("sofa", PROMPTS) is None
    assert match_phrase("red", PROMPTS) is None  # an adjective is never a landmark
    # conflicting modifiers of one head: ambiguous
    assert match_phrase("curtain", ["red curtain", "blue curtain"]) is None


@given(st.lists(st.sampled_from(["curtain", "chair", "door", "red", "blue", "glass", "the",
                                 "##s", ""]), max_size=4),
       st.lists(st.sampled_from(["curtain", "chair", "red curtain", "blue door", "glass door"]),
                min_size=1, max_size=4))
def test_a_phrase_maps_only_to_a_prompt_with_its_head_noun(words, prompts):
    phrase = " ".join(words)
    k = match_phrase(phrase, prompts)
    if k is not None:
        assert 0 <= k < len(prompts)
        assert head_and_modifiers(prompts[k])[0] == head_and_modifiers(phrase)[0]
