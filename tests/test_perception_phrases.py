"""match_phrase: a detector's phrase to exactly one requested landmark, or none."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from travnav.perception.phrases import match_phrase

PROMPTS = ["curtain", "chair", "glass oil lamp", "red curtain"]


def test_exact_normalised_names_win():
    assert match_phrase("curtain", PROMPTS) == 0
    assert match_phrase("The Curtains", PROMPTS) == 0
    assert match_phrase("red curtains", PROMPTS) == 3
    assert match_phrase("chair", PROMPTS) == 1


def test_fragments_merges_word_pieces_and_empty_phrases():
    assert match_phrase("glass oil", PROMPTS) == 2  # a fragment of one prompt only
    assert match_phrase("lamp", PROMPTS) == 2
    assert match_phrase("curtain chair", PROMPTS) is None  # two prompts merged: ambiguous
    assert match_phrase("##van", PROMPTS) is None
    assert match_phrase("", PROMPTS) is None
    assert match_phrase("the", PROMPTS) is None
    assert match_phrase("sofa", PROMPTS) is None
    assert match_phrase("red", PROMPTS) == 3  # words of one prompt only
    # "curtain" and "red curtain" both occur in the phrase: the most specific one
    assert match_phrase("big red curtain", PROMPTS) == 3
    assert match_phrase("red curtain chair", PROMPTS) is None  # nested + another: ambiguous


@given(st.lists(st.sampled_from(["curtain", "chair", "door", "red", "blue", "glass", "the",
                                 "##s", ""]), max_size=4),
       st.lists(st.sampled_from(["curtain", "chair", "red curtain", "blue door", "glass door"]),
                min_size=1, max_size=4))
def test_a_phrase_maps_to_at_most_one_prompt_that_shares_its_words(words, prompts):
    phrase = " ".join(words)
    k = match_phrase(phrase, prompts)
    if k is not None:
        assert 0 <= k < len(prompts)
        pw = set(prompts[k].split())
        assert pw & set(phrase.replace("the", "").split())  # it shares a word with the prompt
