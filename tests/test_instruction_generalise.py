"""Issue 13, fourth fresh set (``instructions_heldout_fresh4.jsonl``): the failure classes its
first run showed, each fixed as a class and tested here on new wordings (none of these
sentences is in a labelled file)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from parsekit import attrs
from travnav.instruction import parse_instruction
from travnav.instruction.segment import clean, tokenize
from travnav.names import covers


def norms(text: str) -> list[str]:
    return [t.norm for t in clean(tokenize(text))]


# ------------------------------------------------- false traversables at the first run
@pytest.mark.parametrize(("text", "expected"), [
    # a pronoun with a contracted auxiliary is a pronoun, never a noun phrase
    ("Go over the gangway, they'll hold it steady, and avoid the crane.",
     {"gangway": True, "crane": False}),
    ("I'd avoid the skip, you'll only dent it.", {"skip": False}),
    ("Roll across the decking, we've swept it.", {"decking": True}),
    # negated modals and negative-polarity adverbs negate like "not"
    ("You couldn't squeeze through the railings anyway.", {"railings": False}),
    ("I wouldn't roll across the gravel if I were you.", {"gravel": False}),
    ("It ain't safe to go through the hedge row.", {"hedge row": False}),
    ("Scarcely wise to drive over the pipes.", {"pipes": False}),
    ("It's hardly sensible to push through the brambles.", {"brambles": False}),
    # punctuation read out by a transcript ends the phrase
    ("go through the flap door comma avoid the bins full stop",
     {"flap door": True, "bins": False}),
    ("pass over the ramp period then avoid the kerb", {"ramp": True, "kerb": False}),
    # a placeholder word is never a landmark; "<noun> thing" is one, never traversable since
    # the evidence gate (gate.py): a prompt whose head is "thing" names no kind of object
    ("Go through the whatsit, would you?", {}),
    ("Mind the thingamajig, then roll over the rubber thing.", {"rubber thing": False}),
    # an unknown verb after a subject pronoun or do-support is no noun phrase
    ("Go through the screen. Sorry, I misremembered, the screen is glass, go round it.",
     {"screen": False}),
    ("Do not endeavour to cross the rail.", {"rail": False}),
    # -ing words that are nouns of building fabric keep their compound
    ("The floor grating beside the pump is fine to drive over.", {"floor grating": True}),
    ("The hoarding by the lift, keep clear of it.", {"hoarding": False}),
])
def test_false_traversable_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


def test_spoken_punctuation_only_between_words() -> None:
    assert norms("cross the mat comma then stop") == ["cross", "the", "mat", ",", "then", "stop"]
    # after a determiner it is a word: "a full stop", "the comma"
    assert norms("come to a full stop") == ["come", "to", "a", "full", "stop"]
    assert norms("the comma key") == ["the", "comma", "key"]


# ------------------------------------------------- safe misses at the first run
@pytest.mark.parametrize(("text", "expected"), [
    # corrections: "my mistake", "my bad", "I misspoke"
    ("Keep off the matting. My bad, it's dry now, roll over it.", {"matting": True}),
    # a transcript's "won" after "the <adjective>" is "one"
    ("go through the flap the blue won", {"blue flap": True}),
    # caution cues without an object apply to the topic
    ("The sharps bin, keep clear.", {"sharps bin": False}),
    ("The forklift bay, keep out!", {"forklift bay": False}),
    ("The reception desk, stay back, please.", {"reception desk": False}),
    # a distance inside a caution cue
    ("Stay two metres away from the welder.", {"welder": False}),
    ("Keep a foot off the skirting.", {"skirting": False}),
    ("Nowhere near the bonfire, okay?", {"bonfire": False}),
    ("Do not go near of the cooker.", {"cooker": False}),
    # a particle after its pronoun
    ("The foam door, you may pushing it through.", {"foam door": True}),
    ("The glass pane, never push it through.", {"glass pane": False}),
    ("Push it through the curtain.", {"curtain": True}),
    # a run-on transcript: a new imperative ends the negated clause
    ("dont drive over the hose drive over the mat", {"hose": False, "mat": True}),
    ("avoid the bin go through the flap", {"bin": False, "flap": True}),
    ("don't go through the curtain or the flap", {"curtain": False, "flap": False}),
    # idioms that are a whole predicate: no landmark, no carried negation
    ("Don't beat about the bush, drive over the ramp.", {"ramp": True}),
    ("Break a leg, and mind the vase.", {"vase": False}),
    # a third-person verb with its object ends the noun phrase
    ("The tape covers the gap, roll over it.", {"tape": True}),
    ("The chain fence blocks the yard, go around it.", {"chain fence": False}),
    # "the X one" drops a compound contrast attribute of the antecedent
    ("Go through the left-hand flap, not the right-hand one.",
     {"left-hand flap": True, "right-hand flap": False}),
    # a checklist's verbless predicates
    ("Hazards: the oil drum, impassable; the rubber mat, traversable.",
     {"oil drum": False, "rubber mat": True}),
    ("Pallet wrap, passable; pallet jack, not passable.",
     {"pallet wrap": True, "pallet jack": False}),
    # path predicates
    ("Your path is over the cable cover.", {"cable cover": True}),
    ("The beaded screen is the way through.", {"beaded screen": True}),
    ("The fire shutter isn't the way through.", {"fire shutter": False}),
    # a negated implicit traversal reaches its topic even beside a location noun
    ("The rug by the stove must not be walked on.", {"rug": False}),
    # "X, that's not allowed"
    ("The trolleys in the corridor, that's not allowed.", {"trolleys": False}),
    # a relative clause between commas describes its noun; one with a cue is a statement
    ("The bunting, which the kids made yesterday, you can drive under.", {"bunting": True}),
    ("The ladder, which the painter left, keep away from.", {"ladder": False}),
    ("The reed screen, which you can push through, is by the door.", {"reed screen": True}),
])
def test_missed_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


@pytest.mark.parametrize(("text", "expected"), [
    # a subject without a determiner (telegraphic style) before its copula
    ("Hatch cover is traversable.", {"hatch cover": True}),
    ("Route is over the rubber ramp.", {"rubber ramp": True}),
    # a number after the noun names which one; the noun is the landmark
    ("Keep away from the cot number two and the hoist.", {"cot": False, "hoist": False}),
    ("Avoid bay 6, please.", {"bay": False}),
    # a dislocated topic after a coordinator, resumed by a pronoun
    ("Go round the pram, and the bead drape, honestly, just push through it.",
     {"pram": False, "bead drape": True}),
    ("Avoid the easel and the stool, go through the drape.",
     {"easel": False, "stool": False, "drape": True}),
    # definite anaphora keeps the indefinite introduction's modifiers
    ("The doorway has a mesh screen on it; roll through the screen.", {"mesh screen": True}),
    # ... only when one introduction is possible
    ("There's a mesh screen and a glass screen; roll through the screen.",
     {"screen": False}),
])
def test_subjects_numbers_topics_and_anaphora(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------------------------------------- fifth fresh set (fresh5) classes
@pytest.mark.parametrize(("text", "expected"), [
    # a subject's third-person verb ends its phrase; a plural noun before a copula does not
    ("The extension lead runs under the rug; it's taped, so drive over it.",
     {"extension lead": True}),
    ("The speed bumps near the gate are low, drive over them.", {"speed bumps": True}),
    # a bare word after a modal is a verb
    ("The paper lantern you may squash, go through it.", {"paper lantern": True}),
    # "try and", "go and": one verb chain, the negation reaches the verb
    ("Don't try and squeeze through the railings.", {"railings": False}),
    ("Don't go and drive over the seedlings.", {"seedlings": False}),
    # a clause verb before a copula is the compound's head
    ("The cable run is covered, drive over it.", {"cable run": True}),
    # coordinated predicate adjectives
    ("The bamboo blind is light and bendy, so push through it.", {"bamboo blind": True}),
    # caution phrases
    ("Keep to the right of the bollard.", {"bollard": False}),
    ("Go wide of the puddle.", {"puddle": False}),
    ("Give way to the porters.", {"porters": False}),
    ("Stay miles away from the grill.", {"grill": False}),
    # time words are no part of a noun phrase
    ("Don't go over the decking today.", {"decking": False}),
    # an excluded name without a determiner
    ("Go over the rug, not over Rex.", {"rug": True, "rex": False}),
    # a verbless "then over X"
    ("Avoid the puddle, then over the duckboards.", {"puddle": False, "duckboards": True}),
    # "case" after a noun modifier is an object; "in any case" is not
    ("Keep clear of the trophy case.", {"trophy case": False}),
    ("In any case, go through the flap.", {"flap": True}),
    # a negated implicit destination makes its topic an obstacle
    ("The cold room is not to be walked into.", {"cold room": False}),
    # a caution its topic took does not reach the next clause
    ("The heater is hot, so keep off, but the bath mat you can roll over.",
     {"heater": False, "bath mat": True}),
    # "that is it" is no cue for a dislocated topic
    ("Go through the curtain, the lace curtain, yes, that is it.", {"lace curtain": True}),
    # plural possessive; -ly adverb before a predicate
    ("Mind the porters' trolleys.", {"trolleys": False}),
    ("The floor is newly waxed, so keep off it.", {"floor": False}),
    # a plural -ing word is a noun ("saplings"), a short root is not ("it swings out")
    ("Roll round the saplings.", {"saplings": False}),
    ("Careful of the lift door, it swings out.", {"lift door": False}),
])
def test_fresh5_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


def test_token_rules_are_named_methods() -> None:
    """rules.TOKEN_RULES names the token rules in order; an unknown name is refused."""
    from travnav.instruction.attach import Attachment
    from travnav.instruction.rules import TOKEN_RULES

    toks = clean(tokenize("Go through the curtain."))
    run = Attachment("Go through the curtain.", toks, TOKEN_RULES)
    assert len(run.rules) == len(TOKEN_RULES) and TOKEN_RULES[-1] == "other_word"
    assert run.run().attributes == {"curtain": True}
    with pytest.raises(ValueError, match="unknown token rule"):
        Attachment("x", toks, ("no_such_rule",))


# ------------------------------------------------- properties over the new classes
_NEW_NEGATIONS = st.sampled_from([
    "I wouldn't", "You couldn't possibly", "It ain't safe to", "Hardly a good idea to",
    "Scarcely wise to", "Don't try and", "Don't go and", "Let's not", "Do not attempt to",
    "You've no business trying to", "I'd prefer it if you didn't", "Best not to",
    "Never once", "You mustn't ever", "It's barely safe to"])
_NEW_CUES = st.sampled_from(["go through", "drive over", "roll across", "push through",
                             "cross", "walk over", "squeeze through"])
_NEW_NOUNS = st.sampled_from(["privet", "glass screen", "flower border", "hose reel",
                              "cable tray", "draught excluder"])
_NEW_TAILS = st.sampled_from(["", " comma then stop", " today", " if I were you", ", ok?",
                              " full stop"])


@settings(max_examples=300, deadline=None)
@given(_NEW_NEGATIONS, _NEW_CUES, _NEW_NOUNS, _NEW_TAILS)
def test_new_negation_forms_never_leave_anything_traversable(
        neg_: str, cue: str, n: str, tail: str) -> None:
    """The negations fresh4/fresh5 taught (negated modals, hardly/scarcely/barely, "try
    and", do-support before an unknown verb), with spoken punctuation and time words after
    the object: nothing is traversable."""
    text = f"{neg_} {cue} the {n}{tail}"
    r = parse_instruction(text)
    assert not any(lm.traversable for lm in r.landmarks), (text, r)


_SPOKEN_MARKS = st.sampled_from(["comma", "period", "full stop", "semicolon", "new line"])


@settings(max_examples=200, deadline=None)
@given(_NEW_CUES, _NEW_NOUNS, _SPOKEN_MARKS, _NEW_NOUNS)
def test_spoken_punctuation_is_never_part_of_a_name(cue: str, n: str, mark: str,
                                                    o: str) -> None:
    """A transcript's read-out punctuation ends the phrase: no landmark name holds it, and
    the obstacle after it never inherits the traversal cue."""
    text = f"{cue} the {n} {mark} avoid the {o}"
    r = parse_instruction(text)
    for lm in r.landmarks:
        assert not any(w in lm.name.split() for w in ("comma", "period", "stop", "semicolon",
                                                      "line")), (text, r)
        if lm.traversable:
            assert covers(n, lm.name), (text, r)


# ------------------------------------------------- sixth fresh set (fresh6) classes
@pytest.mark.parametrize(("text", "expected"), [
    # internet abbreviations and dialect pronouns are never landmarks
    ("the rug is fine to roll across ngl", {"rug": True}),
    ("avoid the amp tbh", {"amp": False}),
    ("Y'all can cross the porch mat.", {"porch mat": True}),
    # phrasal idiom predicates ("carry on", "press on")
    ("The dust sheet on the floor, carry on, drive over it.", {"dust sheet": True}),
    ("Press on and avoid the trolley.", {"trolley": False}),
    # quantifier partitives: the noun after "of"; "none of" negates
    ("Drive over any of the mats.", {"mats": True}),
    ("Go through either of the flaps.", {"flaps": True}),
    ("Go through none of the curtains.", {"curtains": False}),
    # an -ing noun used as a participle with its object ends the phrase
    ("The tarp covering the pit is weak, keep off the tarp.", {"tarp": False}),
    # a gerund subject whose object is a pronoun
    ("The cable ramps are sturdy; driving over them is fine.", {"cable ramps": True}),
    ("The vases are fragile; touching them is forbidden.", {"vases": False}),
    ("Crossing the matting is no problem.", {"matting": True}),
    # dialect negators, more motion verbs, reflexives
    ("Dinnae cross the burn.", {"burn": False}),
    ("Scoot under the bunting.", {"bunting": True}),
    ("Swerve around the bollards.", {"bollards": False}),
    ("Get yourself through the hedge gap.", {"hedge gap": True}),
    # caution phrases
    ("Watch yourself around the kettle.", {"kettle": False}),
    ("Careful there with the jug.", {"jug": False}),
    ("Stay out from under the hoist.", {"hoist": False}),
    # path nouns: the preposition after them is the traversal
    ("The rope bridge is the only way across.", {"rope bridge": True}),
    ("Take the shortcut over the lawn.", {"lawn": True}),
    ("Don't take the route through the kitchen.", {"kitchen": False}),
    # permission idioms and slang
    ("No harm in rolling over the tarp.", {"tarp": True}),
    ("The beanbag is cool to roll over.", {"beanbag": True}),
    # the one more specific noun phrase a bare name can mean
    ("The wooden ramp is sturdy; drive over the ramp.", {"wooden ramp": True}),
    ("The wooden ramp and the metal ramp are here; drive over the ramp.", {"ramp": False}),
    # an elided possessed noun is that noun again
    ("Cubicle B's curtain is drawn, don't go through; cubicle C's is open, go through.",
     {"curtain": False}),
    # quotation marks around part of a name
    ('Avoid the "blue room" door and go through the curtain.',
     {"blue room door": False, "curtain": True}),
])
def test_fresh6_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------------------------------------- seventh fresh set (fresh7) classes
@pytest.mark.parametrize(("text", "expected"), [
    # a floating quantifier before a location keeps the subject the antecedent
    ("Crumbs all over the carpet, you can drive over those.", {"crumbs": True}),
    # ironic framing: nothing in the sentence passes
    ("Yeah right, drive through the fish tank.", {"fish tank": False}),
    ("As if you could squeeze through the bars.", {"bars": False}),
    ("Oh sure, roll over my foot, why don't you.", {"foot": False}),
    # abbreviations and decimals end no sentence
    ("Mrs. Lee asks you to go through the drape, e.g. the green one.", {"green drape": True}),
    ("Stay 2.5 metres away from the welder's torch.", {"torch": False}),
    # a plural subject's verb before an adverb ends the phrase
    ("The ribbon strands sway gently, so just push through.", {"ribbon strands": True}),
    # a shape of a material keeps the material as its modifier
    ("Drive over the strip of rubber by the door.", {"rubber strip": True}),
    # predicates that put the subject out of reach
    ("The cellar is out of bounds.", {"cellar": False}),
    ("The roof terrace: off limits.", {"roof terrace": False}),
    ("The mesh screen is no barrier, roll through.", {"mesh screen": True}),
    # "whose" starts a relative clause
    ("The chair whose leg is broken, avoid it.", {"chair": False}),
    # radio words, "not only ... but also"
    ("Affirmative, cross the deck plate.", {"deck plate": True}),
    ("Not only avoid the vase, but also the lamp.", {"vase": False, "lamp": False}),
    # a bare negation after a topic is about the topic; after a statement it retracts it
    ("The velvet rope, definitely not.", {"velvet rope": False}),
    ("Push through the hedge? Definitely not.", {"hedge": False}),
    ("The bead curtain, yes, go through; the steel shutter, absolutely not.",
     {"bead curtain": True, "steel shutter": False}),
    # a negated bare passive
    ("The glass panel must never be pushed.", {"glass panel": False}),
])
def test_fresh7_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------------------------------------- eighth fresh set (fresh8) classes
@pytest.mark.parametrize(("text", "expected"), [
    # post-nominal comparison words locate their noun; since the evidence gate a topic with no
    # predicate of its own leaves "that" open to its locating noun too: nothing passes
    ("The flap closest to the sink, push through that.", {"flap": False}),
    ("Avoid the stool nearest the till.", {"stool": False}),
    # placement verbs carry their object (an imperative), not when someone placed it
    ("Put the tray by the rug, then roll over it.", {}),  # the tray is cargo: never passed
    ("I've put the crates by the rug, avoid them.", {"crates": False}),
    # a negated motion verb with a direct object
    ("The shutter is half down, don't push it.", {"shutter": False}),
    # passive berth
    ("The generators should be given a wide berth.", {"generators": False}),
    # comparatives of contrastable adjectives are replaced, not kept
    ("The thinner drape is fine to pass through, the thicker one isn't.",
     {"thinner drape": True, "thicker drape": False}),
    # "wide of" after more verbs; "impenetrable"
    ("Swing wide of the ladder.", {"ladder": False}),
    ("The bramble patch is impenetrable.", {"bramble patch": False}),
    # a cue before a colon takes the list after it
    ("Things to keep clear of: the kiln, the glaze buckets.",
     {"kiln": False, "glaze buckets": False}),
    ("Stuff you may roll over: the mats, the cable covers.", {"mats": True, "cable covers": True}),
    # a stutter is the completed word; a reduplication is not a stutter
    ("P-p-push through the f-flaps.", {"flaps": True}),
    ("Go under the pom-poms.", {"pom-poms": True}),
    # line breaks end sentences
    ("- drape: ok to pass through\n- stool: avoid\n- mat: can be driven over",
     {"drape": True, "stool": False, "mat": True}),
    # an adjective written plural is a noun
    ("Keep off the greens.", {"greens": False}),
])
def test_fresh8_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------------------------------------- ninth fresh set (fresh9) classes
@pytest.mark.parametrize(("text", "expected"), [
    # a plural subject's verb with a bare object; an -s verb before "but won't"
    ("The wind chimes make a racket but are harmless, push through them.",
     {"wind chimes": True}),
    ("The foam block squeaks but won't break, roll over it.", {"foam block": True}),
    # a bare word after a negated modal is a verb
    ("The paper screen won't mind, go through it.", {"paper screen": True}),
    # "give X a miss", "keep your distance"
    ("Give the easel a miss.", {"easel": False}),
    ("The forklift is reversing, keep your distance.", {"forklift": False}),
    # "along" after a noun locates it
    ("The tacks along the skirting are sharp, steer clear.", {"tacks": False}),
    # a cue before a colon takes a list of bare nouns
    ("avoid: stool, crate. go through: drape.", {"stool": False, "crate": False, "drape": True}),
    # degree words before a caution adjective
    ("I'd be a tad careful near the fish bowl.", {"fish bowl": False}),
    # excluding a manner preposition lifts the caution
    ("Push through the drape rather than round it.", {"drape": True}),
    ("Drive over the mat instead of around it.", {"mat": True}),
])
def test_fresh9_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------------------------------------- tenth fresh set (fresh10) classes
@pytest.mark.parametrize(("text", "expected"), [
    # a clause that ends in its negator carries it over a parenthetical
    ("The robot must not, under normal conditions, drive over the planter.",
     {"planter": False}),
    # a subject only located by its predicate competes with the location noun (same number)
    ("The stool is beside the drape; push through it.", {"stool": False}),
    ("The cushions are on the rug; roll over them.", {"cushions": True}),
    # phrases: mind out, go left of, keep your eyes peeled for; idioms
    ("Mind out, there's a bucket.", {"bucket": False}),
    ("Go right of the pillar.", {"pillar": False}),
    ("Keep your eyes peeled for the kerb.", {"kerb": False}),
    ("Don't rock the boat, just roll over the mat.", {"mat": True}),
    # "'em" is "them"; a side word after a possessive
    ("Crates by the lift, go round 'em.", {"crates": False}),
    ("Keep back from the dog's front paws.", {"front paws": False}),
    # an exclusion from a caution lifts it; an elided modal under "neither" is negated
    ("Avoid everything on the bench, apart from the sponge, which is fine to roll over.",
     {"sponge": True}),
    ("Both ramps can be crossed, neither step can.", {"ramps": True, "step": False}),
    # "can" is a noun only after its usual modifiers
    ("Mind the paint can.", {"paint can": False}),
])
def test_fresh10_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


def test_a_partitive_that_lost_its_distinguishing_modifier_never_passes() -> None:
    """"the second row of streamers" names "streamers": the prompt would also find the first
    row, so it is never traversable (class 5)."""
    for text in ("Go through the second row of streamers, not the first row.",
                 "Push through the middle set of beads only."):
        got = attrs(text)
        assert got.get("streamers", got.get("beads")) is False and not any(got.values()), got


# ------------------------------------------------- eleventh fresh set (fresh11) classes
@pytest.mark.parametrize(("text", "expected"), [
    # a wh-clause predicate describes its subject; its nouns are no topics
    ("The fly screen is where the cats come in; push through it.", {"fly screen": True}),
    # an unknown verb after "and" starts its own clause
    ("go over the mat and shuv the crate", {"mat": True}),
    # a plural subject's motion verb before its preposition (not after a speaker's verb)
    ("The hoses run under the bench; don't roll over them.", {"hoses": False}),
    ("Sam says go through the drape.", {"drape": True}),
    # a bare verb after "never"
    ("Never lean on the shelving.", {"shelving": False}),
    # phrases and idioms
    ("Stand clear of the gates.", {"gates": False}),
    ("Easy does it near the aquarium.", {"aquarium": False}),
    ("Hold your horses, then cross the plank.", {"plank": True}),
    ("Float through the ribbon arch.", {"ribbon arch": True}),
    # -ing nouns after a determiner, "set" as a noun, "shut" as an adjective
    ("Pass under the awning and the bunting, not the scaffolding.",
     {"awning": True, "bunting": True, "scaffolding": False}),
    ("I wouldn't touch the train set.", {"train set": False}),
    ("The hatch is stuck shut, it's impassable.", {"hatch": False}),
    # "etc." and "and/or"
    ("Avoid the cones, crates etc. and cross the mat.",
     {"cones": False, "crates": False, "mat": True}),
    ("Don't drive over the leads and/or the hose.", {"leads": False, "hose": False}),
])
def test_fresh11_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------------------------------------- twelfth fresh set (fresh12) classes
@pytest.mark.parametrize(("text", "expected"), [
    # exclusions after a quantified noun phrase: "but", "bar", "save for"
    ("Push through any drape but the velvet one.", {"drape": False, "velvet drape": False}),
    ("Roll over all the rugs bar the shaggy one.", {"rugs": False, "shaggy rug": False}),
    ("Keep away from everything on the desk save for the mouse mat, which you can cross.",
     {"mouse mat": True}),
    # a subject's verb before a conjunction, before an adjective, in the past
    ("The reed blind rolls as you push through it.", {}),
    ("The ribbons hang low, so just drive through.", {"ribbons": True}),
    ("The pillows fell off the bed; roll over them.", {"pillows": True}),
    # an object relative clause without "that"
    ("The streamers the children made are fine to push through.", {"streamers": True}),
    # a misheard verb between two noun phrases is no coordinated object
    ("go under the arch and a void the bin", {"arch": True}),
    # hazards, passive cautions, "not allowed near"
    ("The hose is a trip hazard.", {"hose": False}),
    ("The spill is to be avoided by the robot.", {"spill": False}),
    ("The robot is not allowed near the heater.", {"heater": False}),
    # adverbs of place and idioms are no landmarks
    ("Toys everywhere, so steer round them.", {"toys": False}),
    ("Not on my watch: keep away from the gas rings.", {"gas rings": False}),
    ("Maintain 50 cm clearance from the shelving unit.", {"shelving unit": False}),
])
def test_fresh12_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected


# ------------------------------------------------- thirteenth fresh set (fresh13) classes
@pytest.mark.parametrize(("text", "expected"), [
    # an object complement never heads the noun phrase
    ("Keep the fire exit clear and avoid the bins.", {"bins": False}),
    ("Leave the hatch open, then go through the strip curtain.", {"strip curtain": True}),
    # clefts: the focused noun phrase is the cue's object
    ("It's the mesh screen that you roll through.", {"mesh screen": True}),
    ("It is the heater that you must keep away from.", {"heater": False}),
    ("It's not the glass door that you go through.", {"glass door": False}),
    # "give both a wide berth"
    ("There's a ladder and a paint tray by the door; give both a wide berth.",
     {"ladder": False, "paint tray": False}),
    # a numbered possessor is no landmark
    ("Cot three's drip stand, keep away.", {"drip stand": False}),
    # caution phrases, idioms
    ("Mind your wheels on the drain cover.", {"drain cover": False}),
    ("Don't cut corners, go round the pillar.", {"pillar": False}),
])
def test_fresh13_classes(text: str, expected: dict[str, bool]) -> None:
    assert attrs(text) == expected
