"""Issue 13, nineteenth fresh set (``instructions_heldout_fresh19.jsonl``), the first run with
the evidence gate: the failure classes its first run showed
(benchmarks/results/instructions_fresh19_first_run.txt), each fixed as a class and tested here
on new wordings (none of these sentences is in a labelled file)."""

from __future__ import annotations

import pytest

from parsekit import attrs


# ----------------------------------------------- false traversables at the first run
@pytest.mark.parametrize(("text", "expected"), [
    # "otherwise" is the other branch of a condition the robot cannot check
    ("If the light over the hatch is green, fine; otherwise push through the hatch.",
     {"hatch": False}),
    ("Wait for the porter, otherwise go over the ramp.", {"ramp": False}),
    # a question that asks for an opinion is no request, nor one about the robot in the third
    # person
    ("Would the robot fit under the bunting, d'you reckon?", {"bunting": False}),
    ("Can the robot roll over the grille?", {"grille": False}),
    # ... while a request addressed to it stays one
    ("Can you roll over the grille, please?", {"grille": True}),
    # a placeholder head names no kind of object: a prompt "thing" finds anything
    ("Go over the, um, the mat thing by the sink.", {"mat thing": False}),
    # a name ending in a past tense is a clause, no object ("the porter said ...")
    ("The porter said fine, so go through the double doors.", {"double doors": True}),
])
def test_first_run_false_traversables(text: str, expected: dict[str, bool]) -> None:
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name, False) == value, (text, got)
    assert not any(v for k, v in got.items() if k not in expected), (text, got)


# ----------------------------------------------- safe misses fixed as classes
@pytest.mark.parametrize(("text", "expected"), [
    # "shove" is a motion verb
    ("The foam blocks are light, shove through them.", {"foam blocks": True}),
    # "allowed/permitted on" a surface is a traversal
    ("You're permitted on the exhibition carpet.", {"exhibition carpet": True}),
    ("You're not allowed on the lawn.", {"lawn": False}),
    # "walkable", "drivable", "rollable" are traversability adjectives
    ("The rubber crumb surface is drivable.", {"rubber crumb surface": True}),
    ("The gravel bed is not rollable.", {"gravel bed": False}),
    # "use the flap / hatch" goes through it
    ("The main door sticks, use the service hatch.", {"service hatch": True}),
    # an adjective that is also a noun ends the phrase before its infinitive
    ("The tarp is safe to drive over.", {"tarp": True}),
])
def test_safe_miss_classes(text: str, expected: dict[str, bool]) -> None:
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name) == value, (text, got)


# ----------------------------------------------- pronouns
@pytest.mark.parametrize(("text", "expected"), [
    # a caution's pronoun after a person's own clause means the thing in it
    ("The twins left their scooters on the path; don't go over them.", {"scooters": False}),
    # a plural pronoun's group stays in its sentence
    ("The lobby has a new doormat. The plant pots, keep away from them.",
     {"plant pots": False}),
])
def test_pronoun_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ----------------------------------------------- the gate's competitors and answers
@pytest.mark.parametrize(("text", "expected"), [
    # the robot's own nouns compete with nothing
    ("The rubber mat can take your weight, roll across it.", {"rubber mat": True}),
    # a noun inside a participle phrase describing the antecedent competes with nothing
    ("There's a bead curtain hanging to the floor; push through it.", {"bead curtain": True}),
    # a bare mass noun after a verb is a name ("drive over sawdust"), after a copula a
    # predicate ("it's only cardboard"), never a landmark of its own
    ("We have put down fresh sawdust; drive over it.", {"fresh sawdust": True}),
    ("The tarp over the skip is only canvas, go under it.", {"tarp": True}),
    # a short answer confirms the question before it
    # the frame check: "the one you can" is no whitelisted predicate (safe miss)
    ("Is the cork floor the one you can drive on? It is, drive on it.", {"cork floor": False}),
])
def test_gate_classes(text: str, expected: dict[str, bool]) -> None:
    got = attrs(text)
    for name, value in expected.items():
        assert got.get(name) == value, (text, got)
