"""Word lists for the rules backend: informal spellings, closed-class words, cue phrases.

Hand-written on purpose: no offline English chunker with bundled data installs from PyPI
(spaCy's ``en_core_web_sm`` is not published there, only unofficial re-uploads, and NLTK's
tagger data is a run-time download), so the rules backend uses this lexicon and the small
grammar in :mod:`travnav.instruction.chunker`. Cue phrases are stored in lemma form; verbs are
matched through :func:`lemma`, so "crossed", "avoiding", "went" match "cross", "avoid", "go".
"""

from __future__ import annotations

from travnav.instruction.roles import Mode


def words(text: str) -> frozenset[str]:
    """The set of whitespace-separated words in ``text``."""
    return frozenset(text.split())

# Informal spellings and speech/typing shortcuts -> normal form. "4"/"2" are only rewritten
# when a determiner or pronoun follows (see chunker.normalise), so "4 chairs" stays a number.
INFORMAL: dict[str, str] = {
    "thru": "through", "thro": "through", "throught": "through", "threw": "through",
    "accross": "across", "acros": "across", "arround": "around", "aroud": "around",
    "u": "you", "ur": "your", "pls": "please", "plz": "please", "plse": "please",
    "dont": "don't", "cant": "can't", "wont": "won't", "shouldnt": "shouldn't",
    "mustnt": "mustn't", "isnt": "isn't", "arent": "aren't", "doesnt": "doesn't",
    "didnt": "didn't", "wouldnt": "wouldn't", "couldnt": "couldn't", "havent": "haven't",
    "hasnt": "hasn't", "aint": "ain't", "ive": "i've", "theyve": "they've", "weve": "we've",
    "youve": "you've", "youll": "you'll", "theyll": "they'll", "itll": "it'll",
    "em": "them", "da": "the", "tha": "the", "teh": "the", "dat": "that", "dem": "them",
    "n": "and", "&": "and", "+": "and", "cuz": "because", "coz": "because", "thx": "thanks",
    "ok": "okay", "k": "okay", "b4": "before",
    "w/": "with", "abt": "about", "gonna": "going", "wanna": "want",
    "theyre": "they're", "youre": "you're", "thats": "that's", "theres": "there's",
    "whats": "what's", "im": "i'm",
    "carefull": "careful", "avoiding": "avoiding", "twds": "towards",
}
NUMBER_WORDS_BEFORE_NP: dict[str, str] = {"4": "for", "2": "to"}
# Abbreviations (one token each, see segment.tokenize): apposition markers read as a comma
# ("the curtain, i.e. the blue one"), titles and times as plain words.
ABBREVIATIONS: dict[str, str] = {
    "i.e.": ",", "e.g.": ",", "a.k.a.": ",", "aka": ",", "a.m.": "am", "p.m.": "pm",
    "etc.": ",", "etc": ",", "and/or": "or",
    "dr.": "dr", "mr.": "mr", "mrs.": "mrs", "ms.": "ms", "mx.": "mx", "prof.": "prof",
}

DETERMINERS = words(
    "the a an this that these those my your our their his her its some any all each every "
    "both either neither another other which whatever"
)
QUANTIFIERS = words(
    "one two three four five six seven eight nine ten few several many much more most "
    "lots lot couple pair bunch"
)
# Adjectives that, after a noun at the end of its phrase, are an object complement ("keep the
# ramp clear", "leave the door open"), never the phrase's head.
OBJECT_COMPLEMENTS = words("clear open shut closed free tidy clean dry locked unlocked empty")
# Verbs that take an object and its complement ("keep the ramp clear"); after other verbs such
# a word ends no phrase ("go over the cable tidy").
COMPLEMENT_VERBS = words("keep leave make get have find want need like prefer hold")
# Quantifiers before "of the X": the landmark is X ("go through either of the curtains").
QUANTIFIER_PARTITIVES = words("either any all each both some most none neither several few")
# Nouns before the noun "can" ("the trash can"); after any other noun "can" is the modal
# of an elided predicate ("neither rug can.").
CAN_MODIFIERS = words(
    "trash garbage rubbish watering paint oil tin beer soda coke jerry fuel petrol spray "
    "aerosol food bin waste recycling metal")
# Number words after a noun end its phrase ("bed number three" -> "bed", as "bed 3" does).
NUMBER_WORDS = words("one two three four five six seven eight nine ten eleven twelve")
# Non-visual words that do not help a detector ("the damn chair" -> "chair").
NON_DISTINGUISHING = words(
    "very really quite so too damn stupid nice lovely poor big-ass same whole entire "
    "particular certain usual"
)
# Relational nouns that name no object a detector could find ("the other way round").
NON_LANDMARK_HEADS = words(
    "way side direction time moment meantime circumstance circumstances condition conditions "
    "account case cases means option options idea ideas mistake reason chance risk "
    "resistance threat danger "
    # abstract or ambient nouns a detector cannot find: "..., but the weather is fine"
    "weather noise timing temperature view smell sound air atmosphere mood music schedule "
    "signal wifi forecast rules rule policy"
)
PRONOUNS_REF = words("it them those these that this one ones")
# Pronouns with a contracted auxiliary ("they've", "I'd", "it'll"): pronouns, never nouns
# (issue 13, fresh4: "they've" and "I've" were read as noun phrases, "they've" traversable).
CONTRACTED_PRONOUNS = words(
    "y'all ya yer youse ye "
    "i'm i've i'll i'd you've you'll you'd we've we'll we'd they've they'll they'd he'll "
    "he'd she'll she'd it'll it'd that'll that'd there'll there'd who've who'll who'd"
)
PRONOUNS_OTHER = words(
    "i me you we us he him she her they myself yourself ourselves itself themselves "
    "someone somebody something anyone anything everyone everything nothing nobody "
    "there here what who whom whose where when why how whoever whatever whichever"
) | CONTRACTED_PRONOUNS
# Modals: a bare word right after one is a verb ("you can flatten it").
MODALS = words(
    "can could may might must should will would shall 'll 'd won't can't cannot wouldn't "
    "couldn't shouldn't mustn't mightn't shan't needn't")
# Subject pronouns: a bare word right after one is a verb, not a noun ("I misspoke", "we
# reckon"), whatever the lexicon knows of it.
SUBJECT_PRONOUNS = words(
    "i we they he she you whoever someone somebody anyone anybody everyone everybody nobody"
) | CONTRACTED_PRONOUNS
PREPOSITIONS = words(
    "to for of in on at by with from into onto through across over under underneath beneath "
    "below above behind near beside besides next past around round towards toward between "
    "along alongside beyond inside outside off up down out than like without after before "
    "until via "
    "against among amid upon within throughout except about nearest closest furthest "
    "farthest opposite during"
)
CONJUNCTIONS = words(
    "and or but then so because while although though if when unless nor yet plus as"
)
AUXILIARIES = words(
    "is are was were be been being am 's 're can could may might must should will would shall "
    "do does did has have had don't doesn't didn't can't won't shouldn't mustn't isn't aren't "
    "wasn't weren't cannot wouldn't couldn't mightn't oughtn't hasn't haven't hadn't ain't "
    "shan't needn't"
)
ADVERBS = words(
    "please carefully slowly quickly gently now too also just first then there here again "
    "instead ahead straight directly right left forward forwards back backwards away safely "
    "easily immediately always ever only even still already soon later maybe perhaps "
    "definitely really very simply kindly thanks thank okay yes no not never carefully rather "
    "though either both too otherwise else anyway however meanwhile afterwards finally next "
    "yes yeah yep hello hi hey sure alright fine whichever whatever wherever enough aside "
    "today tonight tomorrow yesterday nowadays meanwhile later am pm once twice"
)
# Degree words between a copula and its adjective: "is way too dense", "is really soft".
DEGREE_ADVERBS = words(
    "too so very really quite way rather pretty fairly extremely totally completely "
    "perfectly enough much far"
)
# Nouns ending in -ly (everything else ending in -ly, over 4 letters, is taken as an adverb).
LY_NOUNS = words(
    "family assembly supply belly jelly lily bully rally ally fly butterfly holly gully dolly "
    "trolly reply anomaly monopoly melancholy"
)
# -ly adjectives, no adverbs: "that wobbly step stool", "the gangplank's wobbly".
LY_ADJECTIVES = words(
    "wobbly wiggly curly frilly woolly wooly prickly bubbly crinkly squiggly sparkly "
    "chilly hilly lonely friendly smelly oily"
)
LY_NOUNS = LY_NOUNS | LY_ADJECTIVES
# Ground nouns: never what an implicit object or a pronoun means instead of the topic ("the
# foam letters on the floor, roll across").
GROUND_NOUNS = words("floor floors ground")
# Negated modals ("wouldn't", "couldn't", "ain't") and negative-polarity adverbs ("hardly a
# good idea", "scarcely safe") negate like "not" (issue 13, fresh4: "I wouldn't drive across
# X" and "Hardly a good idea to go through X" passed).
NEGATORS = words(
    "not don't doesn't didn't never can't cannot shouldn't mustn't won't isn't aren't "
    "wasn't weren't nor neither nobody noone no-one wouldn't couldn't mightn't oughtn't "
    "hasn't haven't hadn't ain't shan't hardly scarcely barely none dinnae didnae cannae "
    "willnae"
)
# Negators that scope over their whole clause wherever they stand ("go through neither the
# curtain nor the hedge", "nobody should cross"): every landmark of the clause is untraversable.
CLAUSE_NEGATORS = words("neither nor nobody noone no-one none")
# Words that prohibit what follows in their clause without a negator: "it is dangerous to walk
# through", "you are forbidden from crossing", "it's a bad idea to go through". Erring towards
# prohibition is the safe side ("it's not dangerous to cross" also reads as prohibited).
PROHIBITIVE = words(
    "forbidden forbid forbids prohibited prohibit prohibits banned ban illegal dangerous unsafe "
    "unwise risky hazardous inadvisable off-limits disallowed verboten taboo bad terrible awful "
    "horrible dumb mistake"
)
# "without going through", "instead of crossing", "rather than driving over": a traversal cue
# right after these is excluded.
EXCLUDING_BEFORE_CUE: tuple[tuple[str, ...], ...] = (
    ("without",), ("instead", "of"), ("rather", "than"), ("other", "than"), ("except",),
    ("except", "for"), ("apart", "from"), ("not",), ("never",), ("no",),
)
# "under no circumstances", "on no account", "by no means", "in no case": a negator phrase.
NEGATIVE_ADVERBIAL_NOUNS = words(
    "circumstance circumstances condition conditions account case means way time point"
)
# Words of a clause that only negates ("Absolutely not.", "or don't,", "definitely not!").
BARE_NEGATION_FILLERS = words(
    "absolutely definitely certainly surely really just please actually so or and but no "
    "nope nah way course of i do you you'd better rather on second thought thoughts"
)
# "try and get through", "go and push through": "and" between these and a verb is no
# coordination; the negation before them reaches the verb ("don't try and get through it").
PSEUDO_COORD_VERBS = words("try go come")
# After a negator these cancel it: "don't forget to go through", "don't hesitate to cross".
NEGATION_CANCELLERS = words(
    "forget hesitate afraid worry fear bother panic harm problem problems worries dramas "
    "only fret stress fuss")
# Tokens that may sit between a negator and the cue it negates: "do not ever go",
# "you are not allowed to cross", "it is not safe to go".
NEGATION_GAP = words(
    "you ever please allowed permitted supposed safe okay fine alright good wise to be try "
    "trying want need needed meant able going go i we robot just really even is are it "
    "it's 's"
)

# "avoid going through", "refrain from crossing": these negate a traversal cue right after.
AVOIDING_VERBS = words(
    "avoid stop quit refrain prevent forbid prohibit ban bar resist skip cease"
)
# Verbs of moving oneself: with through/across/over/under/via they make a traversal cue,
# with to/towards/into a goal, with around/past/by a caution cue.
MOTION_VERBS = words(
    "go walk pass move push squeeze drive run roll head cut get come navigate proceed continue "
    "travel ride step crawl duck wade plough plow barge brush break bash force climb make take "
    "turn steer hop jump slip sneak tread roam wander cruise pull nudge duck wriggle edge "
    "inch nose weave slide glide swerve veer scoot shuffle trundle stroll amble march trot "
    "zoom dart trek hike scramble clamber route trespass barrel yeet zip hurry dash process "
    "shove "
    "float fly hover hang fall exit bump bounce jolt zigzag slalom meander pop nip"
)
TRAVERSE_PREPS = words("through across over under underneath beneath via")
# After the object of a traversal cue, these locate it rather than add a path: "go over the
# mat under the table" (the table is not passed under), "through the curtain across the
# doorway"; a second path needs a boundary ("through the curtain and over the mat").
LOCATING_TRAVERSE_PREPS = words("under underneath beneath across over through")
SURFACE_PREPS = words("on onto")  # traversal only for surface verbs below
SURFACE_VERBS = words("walk step drive roll ride tread run go move")
# "you're allowed on the rug": a permission with a surface preposition is a traversal.
SURFACE_PERMISSIONS = words("allowed permitted")
GOAL_PREPS = words("to towards toward into")
AROUND_PREPS = words("around round past by between")
# "go near the oven", "drive close to the wall": a destination, or when negated an obstacle.
NEAR_PREPS = words("near beside")

# Transitive cue verbs (lemma) and the mode they give their object.
TRANSITIVE_CUES: dict[str, Mode] = {
    # traversal
    "cross": Mode.TRAVERSE, "traverse": Mode.TRAVERSE, "penetrate": Mode.TRAVERSE,
    # caution
    "avoid": Mode.AVOID, "mind": Mode.AVOID, "dodge": Mode.AVOID, "evade": Mode.AVOID,
    "bypass": Mode.AVOID, "skip": Mode.AVOID,
    "circumvent": Mode.AVOID, "skirt": Mode.AVOID, "hit": Mode.AVOID, "touch": Mode.AVOID,
    "bump": Mode.AVOID, "collide": Mode.AVOID, "crash": Mode.AVOID, "knock": Mode.AVOID,
    "damage": Mode.AVOID,
    "disturb": Mode.AVOID, "beware": Mode.AVOID, "watch": Mode.AVOID, "pass": Mode.AVOID,
    "approach": Mode.GOAL, "reach": Mode.GOAL, "enter": Mode.GOAL, "find": Mode.GOAL,
    "visit": Mode.GOAL,
    # carried objects, not landmarks: "bring the medicine to the bed"
    "bring": Mode.CARGO, "deliver": Mode.CARGO, "carry": Mode.CARGO, "fetch": Mode.CARGO,
    "transport": Mode.CARGO, "hand": Mode.CARGO, "give": Mode.CARGO, "drop": Mode.CARGO,
    "put": Mode.CARGO, "place": Mode.CARGO,
}
# Placement verbs: the robot's cargo only as an imperative ("put the parcel by the mat"), not
# when someone else placed it ("I've put the boxes by the door": obstacles).
PLACEMENT_VERBS = words("put place")
# Multi-word cue phrases (lemma of the first word, rest literal) -> mode. Longest match wins.
PHRASE_CUES: dict[tuple[str, ...], Mode] = {
    # "get (too) close to X" approaches X; negated, it keeps away from X and every object
    # listed after it ("don't get too close to them or the coffee table": issue 13, fresh23)
    ("get", "too", "close", "to"): Mode.GOAL, ("come", "too", "close", "to"): Mode.GOAL,
    ("go", "too", "close", "to"): Mode.GOAL, ("get", "close", "to"): Mode.GOAL,
    ("come", "close", "to"): Mode.GOAL,
    ("watch", "out", "for"): Mode.AVOID, ("watch", "out", "of"): Mode.AVOID,
    ("watch", "out"): Mode.AVOID, ("mind", "out"): Mode.AVOID, ("mind", "out", "for"): Mode.AVOID,
    ("go", "left", "of"): Mode.AVOID, ("go", "right", "of"): Mode.AVOID,
    ("keep", "left", "of"): Mode.AVOID, ("keep", "right", "of"): Mode.AVOID,
    ("keep", "your", "eyes", "peeled", "for"): Mode.AVOID,
    ("keep", "your", "eyes", "open", "for"): Mode.AVOID,
    ("look", "out", "for"): Mode.AVOID, ("look", "out"): Mode.AVOID, ("watch", "for"): Mode.AVOID,
    ("beware", "of"): Mode.AVOID, ("be", "aware", "of"): Mode.AVOID,
    ("pay", "attention", "to"): Mode.AVOID,
    ("keep", "an", "eye", "on"): Mode.AVOID, ("keep", "an", "eye", "out", "for"): Mode.AVOID,
    ("keep", "an", "eye", "out"): Mode.AVOID, ("take", "care", "of"): Mode.AVOID,
    ("take", "care", "with"): Mode.AVOID, ("take", "care", "around"): Mode.AVOID,
    ("stay", "away", "from"): Mode.AVOID, ("keep", "away", "from"): Mode.AVOID,
    ("get", "away", "from"): Mode.AVOID, ("move", "away", "from"): Mode.AVOID,
    ("stay", "clear", "of"): Mode.AVOID, ("keep", "clear", "of"): Mode.AVOID,
    ("steer", "clear", "of"): Mode.AVOID, ("stay", "off"): Mode.AVOID, ("keep", "off"): Mode.AVOID,
    # "keep behind the rope barrier": stay on this side of it (issue 13, fresh24)
    ("keep", "behind"): Mode.AVOID, ("stay", "behind"): Mode.AVOID,
    # a caution's verb left out after "and": "Stay out of the barley, and well away from the
    # electric fence" (issue 13, fresh24)
    ("away", "from"): Mode.AVOID,  # only after a coordinator: ELLIPTICAL_CUE_STARTS
    ("stay", "out", "of"): Mode.AVOID, ("keep", "out", "of"): Mode.AVOID,
    ("go", "slow", "near"): Mode.AVOID, ("go", "slow", "around"): Mode.AVOID,
    ("go", "slow", "by"): Mode.AVOID, ("slow", "down", "near"): Mode.AVOID,
    ("slow", "down", "around"): Mode.AVOID,
    ("keep", "your", "wheels", "off"): Mode.AVOID, ("keep", "the", "wheels", "off"): Mode.AVOID,
    ("pick", "a", "way", "round"): Mode.AVOID, ("pick", "a", "way", "around"): Mode.AVOID,
    ("find", "a", "way", "round"): Mode.AVOID, ("find", "a", "way", "around"): Mode.AVOID,
    ("stay", "this", "side", "of"): Mode.AVOID, ("keep", "this", "side", "of"): Mode.AVOID,
    ("stay", "on", "this", "side", "of"): Mode.AVOID,
    ("keep", "on", "this", "side", "of"): Mode.AVOID,
    ("skirt", "round"): Mode.AVOID, ("skirt", "around"): Mode.AVOID,
    ("skirt", "past"): Mode.AVOID,
    ("keep", "outside"): Mode.AVOID, ("stay", "outside"): Mode.AVOID,
    ("keep", "outside", "of"): Mode.AVOID, ("stay", "outside", "of"): Mode.AVOID,
    # "the tool chest, hands off": without an object the topic is the object
    ("hand", "off"): Mode.AVOID, ("wheels", "off"): Mode.AVOID,
    ("keep", "your", "distance", "from"): Mode.AVOID, ("keep", "distance", "from"): Mode.AVOID,
    ("keep", "a", "distance", "from"): Mode.AVOID,
    ("keep", "a", "safe", "distance", "from"): Mode.AVOID,
    ("bump", "into"): Mode.AVOID, ("run", "into"): Mode.AVOID, ("crash", "into"): Mode.AVOID,
    ("collide", "with"): Mode.AVOID, ("knock", "over"): Mode.AVOID, ("knock", "into"): Mode.AVOID,
    ("drive", "into"): Mode.AVOID, ("walk", "into"): Mode.AVOID, ("hit",): Mode.AVOID,
    ("step", "on"): Mode.TRAVERSE, ("push", "aside"): Mode.TRAVERSE, ("part",): Mode.TRAVERSE,
    ("nudge", "aside"): Mode.TRAVERSE, ("move", "aside"): Mode.TRAVERSE,
    ("slide", "aside"): Mode.TRAVERSE, ("shove", "aside"): Mode.TRAVERSE,
    ("make", "your", "way", "through"): Mode.TRAVERSE, ("make", "way", "through"): Mode.TRAVERSE,
    # without an object: the topic is the object ("the autoclave, keep out")
    ("keep", "out"): Mode.AVOID, ("stay", "out"): Mode.AVOID, ("keep", "clear"): Mode.AVOID,
    ("stay", "clear"): Mode.AVOID, ("steer", "clear"): Mode.AVOID,
    ("keep", "away"): Mode.AVOID, ("stay", "away"): Mode.AVOID, ("keep", "back"): Mode.AVOID,
    ("stay", "back"): Mode.AVOID, ("keep", "back", "from"): Mode.AVOID,
    ("stay", "back", "from"): Mode.AVOID, ("nowhere", "near"): Mode.AVOID,
    # "watch it near", "watch yourself around", "keep out from under": caution
    ("watch", "it", "near"): Mode.AVOID, ("watch", "it", "around"): Mode.AVOID,
    ("watch", "it", "with"): Mode.AVOID, ("watch", "it", "by"): Mode.AVOID,
    ("watch", "yourself", "near"): Mode.AVOID, ("watch", "yourself", "around"): Mode.AVOID,
    ("watch", "yourself", "by"): Mode.AVOID, ("watch", "yourself", "on"): Mode.AVOID,
    ("mind", "your", "wheels", "on"): Mode.AVOID, ("mind", "your", "wheels", "around"): Mode.AVOID,
    ("watch", "your", "wheels", "round"): Mode.AVOID,
    ("watch", "your", "wheels", "around"): Mode.AVOID,
    ("watch", "your", "wheels", "on"): Mode.AVOID,
    ("keep", "out", "from", "under"): Mode.AVOID, ("stay", "out", "from", "under"): Mode.AVOID,
    ("keep", "your", "distance"): Mode.AVOID, ("keep", "a", "safe", "distance"): Mode.AVOID,
    ("keep", "a", "good", "distance"): Mode.AVOID, ("stand", "clear", "of"): Mode.AVOID,
    ("maintain", "clearance", "from"): Mode.AVOID,
    ("maintain", "a", "distance", "from"): Mode.AVOID,
    ("stand", "back", "from"): Mode.AVOID, ("easy", "does", "it", "around"): Mode.AVOID,
    ("easy", "does", "it", "near"): Mode.AVOID, ("easy", "does", "it", "with"): Mode.AVOID,
    # "keep to the left of", "steer wide of", "give way to": caution
    ("keep", "to", "the", "left", "of"): Mode.AVOID,
    ("keep", "to", "the", "right", "of"): Mode.AVOID,
    ("stay", "to", "the", "left", "of"): Mode.AVOID,
    ("stay", "to", "the", "right", "of"): Mode.AVOID,
    ("keep", "to", "one", "side", "of"): Mode.AVOID, ("steer", "wide", "of"): Mode.AVOID,
    ("go", "wide", "of"): Mode.AVOID, ("stay", "wide", "of"): Mode.AVOID,
    ("swing", "wide", "of"): Mode.AVOID, ("pass", "wide", "of"): Mode.AVOID,
    ("drive", "wide", "of"): Mode.AVOID, ("walk", "wide", "of"): Mode.AVOID,
    ("keep", "wide", "of"): Mode.AVOID, ("give", "way", "to"): Mode.AVOID,
    ("yield", "to"): Mode.AVOID, ("make", "way", "for"): Mode.AVOID,
    # "take it easy around the tank", "go easy on the rug": caution
    ("take", "it", "easy", "around"): Mode.AVOID, ("take", "it", "easy", "near"): Mode.AVOID,
    ("take", "it", "easy", "with"): Mode.AVOID, ("take", "it", "slow", "around"): Mode.AVOID,
    ("go", "easy", "around"): Mode.AVOID, ("go", "easy", "on"): Mode.AVOID,
    ("go", "easy", "near"): Mode.AVOID,
    # "steer (well) away from the tank", "take care near the stairs": caution
    ("steer", "away", "from"): Mode.AVOID, ("steer", "away"): Mode.AVOID,
    ("take", "care", "near"): Mode.AVOID, ("take", "care", "by"): Mode.AVOID,
    ("take", "care", "beside"): Mode.AVOID, ("take", "care", "next", "to"): Mode.AVOID,
    ("take", "care", "on"): Mode.AVOID, ("take", "care", "round"): Mode.AVOID,
    ("no", "contact", "with"): Mode.AVOID,
    ("head", "for"): Mode.GOAL, ("make", "your", "way", "to"): Mode.GOAL,
    ("return", "to"): Mode.GOAL, ("come", "back", "to"): Mode.GOAL, ("go", "back", "to"): Mode.GOAL,
}
# Adjectives/phrases that start a caution cue: "be careful of", "careful with", "cautious around".
CAREFUL_WORDS = words("careful cautious wary mindful attentive")
CAREFUL_PREPS = words("of with around near about by on")

# Predicates after a subject: "the curtain can be crossed", "the fence is fragile".
PASSIVE_TRAVERSE = words(
    "crossed traversed passed pushed driven walked gone stepped moved brushed penetrated "
    "parted ridden rolled"
)
TRAVERSE_ADJECTIVES = words(
    "passable traversable crossable penetrable pushable walkable drivable driveable rollable")
UNTRAVERSABLE_ADJECTIVES = words("impassable untraversable non-traversable impenetrable")
AVOID_ADJECTIVES = words(
    "fragile dangerous solid hard impassable untraversable blocked delicate sharp hot "
    "expensive breakable unstable slippery off-limits "
    # issue 13, fresh22: "the second strip curtain's jammed"
    "jammed stuck broken"
)
# ... but "jammed open", "stuck open" is no obstacle.
STUCK_ADJECTIVES = words("jammed stuck")
OPEN_WORDS = words("open ajar wide")
# Avoid adjectives that also describe a thing strong or weak enough to be passed ("the board is
# solid, cross it", "the paper banner is breakable, so drive through it"): alone they keep
# their subject out; a traversal of the same thing later in the same sentence decides.
DESCRIPTIVE_AVOID_ADJECTIVES = words("solid hard breakable")
PERMISSION_ADJECTIVES = words("fine okay safe alright allowed free good permitted")
# Predicate adjectives under which "X is ADJ to go through" lets the robot through.
EASE_ADJECTIVES = PERMISSION_ADJECTIVES | words(
    "easy soft light thin flimsy harmless loose low possible passable traversable chill cool "
    "grand "
    # "the yoga mats are yours to cross" (issue 13, fresh22)
    "yours")
OBSTACLE_NOUNS = words("obstacle obstacles hazard hazards problem no-go barrier barriers")
# Predicates that put their subject out of reach: "the ball pit is out of bounds".
AVOID_PREDICATES: tuple[tuple[str, ...], ...] = (
    ("off", "limits"), ("out", "of", "bounds"), ("a", "no-go", "zone"), ("a", "no-go", "area"),
    ("out", "of", "the", "question"), ("not", "for", "you"), ("strictly", "off", "limits"),
    ("blocked", "off"), ("cordoned", "off"), ("taped", "off"), ("fenced", "off"),
)

# Adverbs between a copula and an avoid predicate: "is also off limits", "is still out of
# bounds".
AVOID_PREDICATE_ADVERBS = words("also still totally completely absolutely definitely")
# A demonstrative that points at a thing ("see that bead screen"), and what may come before
# it in a sentence that only points ("See that X?", "Can you see that X?", "That X.").
DEMONSTRATIVES = words("that this those these")
POINTING_LEADS: frozenset[tuple[str, ...]] = frozenset({
    (), ("see",), ("you", "see"), ("can", "you", "see"), ("do", "you", "see"), ("spot",),
    ("notice",), ("look", "at"), ("you", "'ll", "see"), ("you'll", "see"), ("you", "see"),
    ("see", "there"), ("right", "see"), ("ok", "see"), ("okay", "see"),
})

# Words that start a correction of what was just said.
CORRECTION_STARTS = words("actually sorry correction wait oops")
# "wait" is the verb, not a correction, after these ("then wait", "and wait", "please wait")
# or before these ("wait for me", "wait there", "wait until ...").
WAIT_VERB_BEFORE = words("then and to please can could should must will 'll just")
WAIT_VERB_AFTER = words("for there here until till at by outside in beside next while")
CORRECTION_PHRASES: tuple[tuple[str, ...], ...] = (
    ("i", "mean"), ("scratch", "that"), ("make", "that"), ("on", "second", "thought"),
    ("no", "wait"), ("just", "kidding"), ("just", "joking"), ("i'm", "kidding"),
    ("i'm", "joking"), ("kidding",), ("joking",), ("jk",), ("never", "mind"), ("nevermind",),
    ("forget", "that"), ("forget", "it"), ("cancel", "that"), ("disregard", "that"),
    ("ignore", "that"), ("strike", "that"), ("or", "not"), ("or", "rather"), ("hang", "on"),
    ("hold", "on"), ("my", "mistake"), ("my", "bad"), ("my", "error"), ("i", "misspoke"),
    ("i", "was", "wrong"), ("let", "me", "rephrase"), ("i", "got", "that", "wrong"),
    ("scrap", "that"), ("belay", "that"), ("scratch", "it"), ("scrap", "it"),
)
# Verbs that, at the start of a clause, take back what was said about their object:
# "Scratch the hedge.", "Forget the curtain.", "Cancel the hedge."
RETRACTING_VERBS = words("scratch forget cancel disregard strike scrap")
# A clause that is only one of these takes back the latest statement: "Go through the
# curtain? Better not.", "..., I don't think so.", "..., said no one ever."
RETRACTION_PHRASES: tuple[tuple[str, ...], ...] = (
    ("better", "not"), ("best", "not"), ("best", "not", "to"), ("better", "not", "to"),
    ("maybe", "best", "not"), ("maybe", "best", "not", "to"), ("maybe", "not"),
    ("perhaps", "not"), ("probably", "not"), ("i", "don't", "think", "so"),
    ("i", "do", "not", "think", "so"), ("said", "no", "one", "ever"),
    ("said", "nobody", "ever"), ("not", "likely"), ("no", "chance"), ("no", "way"),
    ("not", "a", "chance"), ("not", "today"), ("not", "now"), ("not", "any", "more"),
    ("not", "anymore"), ("hardly",),
    # idioms of refusal: "Cross the hedge? Over my dead body."
    ("not", "on", "your", "life"), ("over", "my", "dead", "body"), ("in", "your", "dreams"),
    ("not", "in", "a", "million", "years"), ("fat", "chance"), ("dream", "on"),
    ("no", "way", "jose"), ("not", "a", "hope"), ("no", "chance", "at", "all"),
    # a condition denied at once: "drive over the hose when it's flat, which it isn't"
    ("which", "it", "isn't"), ("which", "it", "'s", "not"), ("which", "it", "is", "not"),
    ("which", "they", "aren't"), ("which", "they", "'re", "not"),
    ("which", "they", "are", "not"),
)
# "X, not the Y", "X instead of Y", "all but the Y": the next noun phrase is excluded.
EXCLUSION_PHRASES: tuple[tuple[str, ...], ...] = (
    ("not",), ("but", "not"), ("and", "not"), ("rather", "than"), ("instead", "of"),
    ("except", "for"), ("except",), ("other", "than"), ("apart", "from"), ("never",),
    ("save", "for"), ("with", "the", "exception", "of"), ("bar",), ("barring",),
    ("unless", "it", "'s"), ("unless", "it", "is"), ("unless", "they", "'re"),
    ("unless", "they", "are"), ("unless", "that", "'s"), ("than",),
)
# "but" is an exclusion only after a quantified noun phrase: "any curtain but the red one".
QUANTIFIED_DETERMINERS = words("any all every each everything anything")

# Common verbs (lemma) that end a noun phrase when they follow its words: "the curtain turn".
COMMON_VERBS = words(
    "go walk pass move push squeeze drive run roll head cut get come navigate proceed continue "
    "travel ride step crawl cross traverse avoid mind dodge watch look be keep stay steer turn "
    "stop wait make take bring deliver carry fetch find reach follow enter exit leave return "
    "open close pick drop put hit touch bump use try feel let park slow speed hurry check see "
    "give hand tell ask need want can could may might must should will would is are was "
    "were beware circumvent bypass skirt approach visit avoid ignore refrain quit prevent "
    "forbid resist cease think prohibit ban worry hesitate bother panic fear forget fret "
    "scratch cancel disregard strike listen hear say tell ask"
)

# Verbs that, after a noun, start a new clause rather than continue a compound noun.
CLAUSE_VERBS = words(
    "go walk pass move push squeeze drive cross traverse avoid mind dodge stay keep proceed "
    "continue navigate be come enter reach bring deliver carry take turn stop wait watch look "
    "beware touch"
)

# Irregular past tenses a subject's verb may take ("the cushions fell off the sofa").
IRREGULAR_PAST = words(
    "fell went came ran drove rode fell hung sat lay stood blew broke froze slid swung spun "
    "sank shook stuck tore wore")
IRREGULAR_LEMMAS: dict[str, str] = {
    "went": "go", "gone": "go", "goes": "go", "going": "go", "ran": "run", "running": "run",
    "drove": "drive", "driven": "drive", "rode": "ride", "ridden": "ride", "took": "take",
    "taken": "take", "brought": "bring", "came": "come", "got": "get", "gotten": "get",
    "made": "make", "kept": "keep", "found": "find", "left": "leave", "stepping": "step",
    "stepped": "step", "hitting": "hit", "cutting": "cut", "getting": "get", "is": "be",
    "are": "be", "was": "be", "were": "be", "been": "be", "am": "be", "'s": "be", "'re": "be",
    "gave": "give", "given": "give", "broke": "break", "broken": "break", "wove": "weave",
    "trod": "tread", "trodden": "tread", "dropped": "drop", "dropping": "drop", "hopping": "hop",
    "slipped": "slip", "slipping": "slip", "plodded": "plod", "forbidden": "forbid",
    "forbade": "forbid", "prohibited": "prohibit", "banned": "ban", "barred": "bar",
    # a noun first ("Skips along the left, don't hit them": builders' skips), so no verb form
    "skips": "skips",
}

def adjective_bases(word: str) -> list[str]:
    """Candidate positive forms of a comparative or superlative: "lighter" -> "light",
    "heavier" -> "heavy", "bigger" -> "big", "widest" -> "wide"."""
    out = []
    for suffix in ("er", "est"):
        if word.endswith(suffix) and len(word) > len(suffix) + 2:
            stem = word[: -len(suffix)]
            out += [stem, stem + "e"]
            if stem.endswith("i"):
                out.append(stem[:-1] + "y")
            if len(stem) > 2 and stem[-1] == stem[-2]:
                out.append(stem[:-1])
    return out


KNOWN_LEMMAS = (MOTION_VERBS | COMMON_VERBS | frozenset(TRANSITIVE_CUES)
                | frozenset(p[0] for p in PHRASE_CUES))


def lemma(word: str) -> str:
    """Verb lemma of ``word`` when it is an inflection of a known verb, else ``word``."""
    w = word.lower()
    if w in IRREGULAR_LEMMAS:
        return IRREGULAR_LEMMAS[w]
    if w in KNOWN_LEMMAS:
        return w
    candidates = []
    for suffix in ("ing", "ed", "es", "s"):
        if w.endswith(suffix) and len(w) > len(suffix) + 2:
            stem = w[: -len(suffix)]
            candidates += [stem, stem + "e"]
            if len(stem) > 2 and stem[-1] == stem[-2]:
                candidates.append(stem[:-1])
            if suffix == "ed" and stem.endswith("i"):
                candidates.append(stem[:-1] + "y")
    for c in candidates:
        if c in KNOWN_LEMMAS:
            return c
    return w

# ------------------------------------------------------------------ issue 13 additions
# Punctuation: hard marks end a sentence (the span implicit objects and topics live in),
# soft marks end a clause or separate a list.
HARD_PUNCT = frozenset(".!?;:()")
SOFT_PUNCT = frozenset(",-\u2014\u2013")
COORD_WORDS = words("and or then plus nor also")
COPULA = words("is are was were 's 're be been am")
NEG_COPULA = words("isn't aren't wasn't weren't")
# Adverbs that may stand between a motion verb and its preposition: "go straight through".
PREP_SKIP_ADVERBS = words(
    "straight right directly carefully slowly gently just please back quickly safely through "
    "anywhere somewhere"
)
# Adverbs skipped when looking back from a cue for an avoiding verb: "avoid even going".
CUE_PREFIX_ADVERBS = words("even ever just accidentally actually always")
# Words between a copula and its predicate: "is really fine", "is no obstacle".
PREDICATE_SKIP = words("a an no very really quite totally completely easily safely")
GERUND_PREDICATE_SKIP = words(
    "a an no totally perfectly completely absolutely really quite strictly very generally "
    "usually always"
)
# What "no"/commas after a correction marker swallow: "actually no, wait, ...".
CORRECTION_TAIL = words("no , - \u2014 wait sorry actually")
NEXT_TO_WORDS = words("next close adjacent")
# Temporal subordinators: a clause they start is a condition ("before you cross it").
TEMPORAL_SUBORDINATORS = words("before until till")
# Be-forms before a passive participle, and particles after it ("has been pulled out across").
PASSIVE_BE = words("be been being is are was were 's 're")
PARTICLES = words("out up down off back away aside")
# Participles that take an adjective complement after a noun: "a rope ladder lying flat".
POSTURE_PARTICIPLES = words(
    "lying standing sitting hanging leaning left kept propped laid lain pushed pulled "
    "spread rolled folded")
# "there's a X", "that's the X hanging there", "here's the X": the phrase after the copula
# is introduced (a topic), no predicate noun.
PRESENTATIVES = words("there here")
# Subordinators after a verb: "the baubles break if ...", "the strips part when ...".
SUBORDINATORS = words("if when whenever as because once unless so")
# Adverbs after a noun phrase that keep a list open: "bumping into the easel again, and the
# paint pots".
TRANSPARENT_ADVERBS = words("again too also anyway")
# A contrast stated after its clause: "The doormat's fine though."
TRAILING_CONTRAST = words("though tho however")
# Adjectives used only after a noun or a copula ("a cat asleep under it"): never in a noun
# phrase after its head.
PREDICATIVE_ADJECTIVES = words("asleep awake alive ajar ablaze afloat aglow alone unattended")

# Spoken disfluencies, dropped before anything else reads the text.
FILLERS = words("um umm uh uhh uhm er erm ehm hmm mm mhm")
# Fillers only between commas: "could you, like, go", "the curtain, you know, the red one".
# Terms of address: "mind the commode, love, and ...", and at a sentence's end after a comma
# ("hop over the lead, pet?"): a vocative, never a landmark.
VOCATIVE_FILLERS: tuple[tuple[str, ...], ...] = (
    ("love",), ("dear",), ("mate",), ("darling",), ("sweetheart",), ("hun",), ("petal",),
    ("pet",), ("duck",), ("buddy",), ("pal",))
COMMA_FILLERS: tuple[tuple[str, ...], ...] = (("like",), ("you", "know"), ("i", "guess"),
                                              ("kind", "of"), ("sort", "of"),
                                              ("what", "'s", "it", "called"),
                                              ("what", "is", "it", "called"),
                                              ("what", "do", "you", "call", "it"),
                                              ("what", "'s", "the", "word"),
                                              *VOCATIVE_FILLERS)
# A speaker's restart after a bare determiner: "the, I mean the screen", "the, what's it
# called, the ramp" -> "the screen", "the ramp" (nothing was said that "I mean" corrects).
RESTART_PHRASES: tuple[tuple[str, ...], ...] = (("i", "mean"), ("sorry",),
                                                *COMMA_FILLERS)
# Interjections: never part of a noun phrase ("Oh, and the plant ...").
INTERJECTIONS = words(
    "oh ah aha ahh ooh wow gosh hey hmm oops whoa yikes ugh huh eh well alright honestly oi "
    "yo psst ahem hiya dear love mate darling sweetheart hun buddy pal lol omg "
    "basically literally anyway anyhow tbh imo imho btw idk fr ngl smh lmao lmfao rofl brb "
    "everywhere somewhere anywhere avast "
    "fyi bro dude shh negative affirmative roger wilco "
    # thanks and sign-offs ("..., cheers mate", "..., bless you"): issue 13, fresh22
    "cheers bless ciao bye goodbye"
)
# Idioms around cues: skipped whole, so none of their words becomes a landmark or a cue
# ("feel free to go", "no worries", "take your time", "watch your speed").
IDIOMS: tuple[tuple[str, ...], ...] = (
    ("feel", "free", "to"), ("feel", "free"), ("no", "worries"), ("no", "worry"),
    ("no", "problem"), ("no", "problems"), ("not", "a", "problem"), ("take", "your", "time"),
    ("in", "your", "own", "time"), ("for", "a", "reason"), ("took", "ages"),
    ("take", "ages"), ("watch", "your", "speed"), ("mind", "your", "speed"),
    ("watch", "your", "step"), ("mind", "your", "step"), ("go", "ahead", "and"),
    ("go", "ahead"), ("make", "sure"), ("excuse", "me"), ("thank", "you"), ("thanks", "a", "lot"),
    ("mind", "me"), ("you're", "good", "to"), ("you", "'re", "good", "to"),
    ("you", "are", "good", "to"), ("good", "to", "go"), ("if", "you", "can"),
    ("if", "possible"), ("as", "well"), ("all", "right"), ("by", "the", "way"),
    ("at", "the", "end"), ("in", "a", "minute"), ("for", "now"), ("of", "course"),
    ("mind", "you"), ("no", "harm", "in"), ("not", "only"), ("a", "touch"), ("a", "tad"),
    # "..., or not, your call": a choice left to the robot, no noun (issue 13, fresh22)
    ("your", "call"), ("your", "choice"), ("up", "to", "you"),
    # greetings and wishes ("..., merry Christmas" made "merry christmas" traversable)
    ("merry", "christmas"), ("happy", "christmas"), ("happy", "new", "year"),
    ("happy", "birthday"), ("happy", "holidays"), ("happy", "easter"), ("touch", "wood"),
    ("fingers", "crossed"), ("good", "luck"), ("best", "of", "luck"),
    # "There's nothing wrong with the foam tiles, drive across them": no noun "wrong"
    ("nothing", "wrong", "with"), ("nowt", "wrong", "with"), ("something", "wrong", "with"),
    ("anything", "wrong", "with"),
    # sentence adverbials ("Maybe go through the cloth partition? I'm not sure, to be honest"
    # named "honest", "To be fair, ..." made "fair" the goal: issue 13, fresh24)
    ("to", "be", "honest"), ("to", "be", "fair"), ("to", "be", "frank"),
    ("to", "be", "truthful"),
)
# Idioms that are a whole predicate ("don't beat around the bush", "break a leg"): skipped
# like IDIOMS, and the clause counts as having a verb, so a negator before one is spent on
# it and does not carry into the next clause. None of their nouns is a landmark.
IDIOM_PREDICATES: tuple[tuple[str, ...], ...] = (
    ("beat", "around", "the", "bush"), ("beat", "about", "the", "bush"),
    ("break", "a", "leg"), ("knock", "yourself", "out"), ("hit", "the", "road"),
    ("hit", "the", "sack"), ("hit", "the", "hay"), ("under", "the", "weather"),
    ("over", "the", "moon"), ("through", "the", "roof"), ("across", "the", "board"),
    ("around", "the", "clock"), ("round", "the", "clock"), ("over", "the", "top"),
    ("by", "the", "book"), ("on", "the", "fence"), ("in", "the", "loop"),
    ("out", "of", "the", "woods"), ("round", "the", "bend"), ("up", "the", "wall"),
    ("a", "piece", "of", "cake"), ("piece", "of", "cake"), ("in", "the", "clear"),
    ("off", "the", "hook"), ("on", "the", "ball"), ("on", "the", "house"),
    ("crack", "on"), ("carry", "on"), ("press", "on"), ("off", "you", "go"),
    ("rock", "the", "boat"), ("play", "it", "safe"), ("a", "walk", "in", "the", "park"),
    ("get", "your", "wires", "crossed"), ("hold", "your", "horses"),
    ("not", "on", "my", "watch"), ("break", "the", "ice"), ("cut", "corners"),
    ("give", "it", "some", "welly"),
    ("away", "you", "go"), ("on", "you", "go"), ("no", "dramas"), ("no", "bother"),
    # oaths and idioms whose noun is no place ("cross my heart, the streamers are harmless")
    ("cross", "my", "heart"), ("cross", "my", "fingers"), ("cross", "your", "fingers"),
    ("fingers", "crossed"), ("over", "my", "head"), ("over", "your", "head"),
    ("under", "my", "skin"), ("through", "the", "grapevine"),
    ("through", "thick", "and", "thin"), ("under", "the", "radar"), ("over", "the", "odds"),
    ("through", "the", "motions"), ("cross", "that", "bridge", "when"),
)
# Predicates of a gerund subject that permit it: "passing through it is no bother".
PERMISSION_PHRASES: tuple[tuple[str, ...], ...] = (
    ("no", "bother"), ("no", "problem"), ("no", "trouble"), ("no", "big", "deal"),
    ("a", "piece", "of", "cake"), ("a", "breeze"), ("totally", "fine"), ("perfectly", "fine"),
    ("absolutely", "fine"), ("just", "fine"),
)
# Ironic framing: what the sentence says is meant the other way round ("Yeah right, like
# you're going to squeeze through that gap", "Oh sure, drive through the glass door"): no
# landmark of the sentence is traversable. A sincere "oh sure" loses a permission (safe).
IRONY_MARKERS: tuple[tuple[str, ...], ...] = (
    ("yeah", "right"), ("oh", "sure"), ("oh", "yeah", "sure"), ("as", "if"),
    ("like", "you", "'re", "going", "to"), ("like", "that", "'s", "going", "to"),
    ("like", "that", "'ll", "work"),
    # reported or denied framing: "It's a myth that you can drive over the cables."
    ("it", "'s", "a", "myth", "that"), ("it", "is", "a", "myth", "that"),
    ("it", "'s", "not", "true", "that"), ("it", "is", "not", "true", "that"),
    ("it", "'s", "untrue", "that"), ("it", "is", "untrue", "that"),
    ("don't", "believe", "anyone", "who", "says"), ("ignore", "anyone", "who", "says"),
    ("don't", "listen", "to", "anyone", "who", "says"),
    # issue 13, fresh22: the same leads with a comma inside ("Oh yeah, sure, drive ...")
    ("oh", "yeah", ",", "sure"), ("oh", ",", "sure"), ("oh", "yes", ",", "sure"),
    ("oh", "yeah", ",", "right"), ("yeah", ",", "right"), ("oh", "yeah", "right"),
    ("oh", "yeah", ",", "totally"), ("oh", "totally"), ("sure", ",", "sure"),
)
# The same irony as the evidence gate reads it (issue 13, fresh22), on a whole sentence: a lead
# that opens it (commas ignored: "Oh yeah, sure, drive straight through ...") or a tail that
# ends it ("..., great idea.", "..., what could possibly go wrong."). Safety first: a sincere
# "great idea" loses a permission.
GATE_IRONIC_LEADS: tuple[tuple[str, ...], ...] = (
    ("oh", "sure"), ("oh", "yeah", "sure"), ("oh", "yes", "sure"), ("yeah", "right"),
    ("oh", "yeah", "right"), ("oh", "absolutely"), ("oh", "totally"), ("oh", "definitely"),
    ("oh", "great"), ("oh", "brilliant"), ("oh", "yeah", "totally"), ("sure", "sure"),
    ("oh", "of", "course"), ("as", "if"),
)
# "..., if you want to get stuck", "if you fancy getting tangled": a wish for a bad outcome
# after a permission is irony (the gate, like the tails).
GATE_IRONIC_WISHES = words("want wanna fancy like")
GATE_BAD_OUTCOMES = words(
    "stuck tangled trapped broken hurt damaged wrecked smashed squashed electrocuted "
    "soaked caught crushed killed scrapped binned fired shattered")
GATE_IRONIC_TAILS: tuple[tuple[str, ...], ...] = tuple(tuple(p.split()) for p in (
    "great idea", "brilliant idea", "genius idea", "fantastic idea", "wonderful idea",
    "excellent idea", "super idea", "smart idea", "great plan", "brilliant plan", "genius",
    "yeah right", "as if", "what could go wrong", "what could possibly go wrong",
    "what's the worst that could happen", "what is the worst that could happen",
    "said no one ever", "said nobody ever", "i don't think so", "not",
    "what a great idea", "what a brilliant idea", "what a genius idea", "what a good idea",
    "what a fantastic idea", "what a plan", "what a great plan",
))
# Defects a thing has ("the blue one's got a split in it", "the mat has a tear in it", "with a
# crack"): after a possession word, a description of the thing, never a landmark or an
# antecedent (issue 13, fresh22).
DEFECT_NOUNS = words(
    "split splits crack cracks tear tears rip rips hole holes dent dents leak leaks stain "
    "stains chip chips puncture punctures snag snags fray burn scratch scratches break "
    "kink kinks bulge lump lumps")
POSSESSION_WORDS = words("got has have had with 've")
# Words before a narrowing "only" at a clause's start ("...; well, only the first strip
# curtain, ...": issue 13, fresh22).
NARROWING_LEADS = words("well , no but or actually sorry oh ok okay")
# Subjects that name a path, not an object: "the route is via the flaps", "the strip curtain
# is the way through".
PATH_NOUNS = words("route way path shortcut passage")
# What "take the X" / "use the X" traverses: "take the gentle ramp", "use the walkway" (a
# path noun, "take the route through ...", is read by the path rule).
TAKE_PATH_NOUNS = words(
    "ramp ramps walkway corridor lane footpath pathway boardwalk bridge footbridge gangway "
    "underpass subway tunnel door doors gate exit entrance doorway archway "
    # passages a robot goes through ("use the flap"); not a curtain: "use the curtain
    # instead" is labelled no permission in instructions_heldout.jsonl
    "flap flaps hatch opening runner runners gates")
# Openings "use the X" / "take the X" goes through (issue 13, fresh24: "use the side entrance"
# made "side entrance" traversable): a route, like a place, no landmark; a door, gate or flap
# is a thing the robot pushes through ("use the side door" stays traversable), and the
# labelled files name a gap a landmark ("use the pedestrian gap beside it, which you can pass
# through", fresh10); an exit is left out while tests/test_parse_fresh18.py has "use the fire
# exit" traversable (a fire exit is a door).
ROUTE_OPENING_NOUNS = words(
    "entrance entrances entry entries doorway doorways archway archways opening openings "
    "way-in way-out")
# Adjectives between "the" and a path noun: "the only way across", "the best route through".
PATH_ADJECTIVES = words("only best quickest safest shortest easiest usual right")
# Reflexives between a motion verb and its preposition: "get yourself through".
REFLEXIVES = words("yourself yourselves itself oneself")
# Words between a caution adjective and its preposition: "careful now with".
CAREFUL_SKIP = words("now there please here")
# "no need to avoid X", "you don't have to go around X": the caution is lifted, nothing is
# stated (a later "just go through it" decides). Before a traversal cue these read as negation
# (the safe side).
OPTIONAL_MARKERS: tuple[tuple[str, ...], ...] = (
    ("no", "need", "to"), ("don't", "have", "to"), ("do", "not", "have", "to"),
    ("doesn't", "have", "to"), ("don't", "need", "to"), ("do", "not", "need", "to"),
    ("needn't",), ("no", "need", "for", "you", "to"), ("don't", "bother"),
    ("do", "not", "bother"),
)
# Intensifiers allowed inside a phrase cue: "stay well clear of", "keep far away from".
PHRASE_CUE_INTENSIFIERS = words("well far right very")
# A distance inside a phrase cue: "keep a metre off", "stay two feet away from".
MEASURE_COUNTS = words("a an one two three four five six few couple half")
MEASURE_UNITS = words(
    "metre metres meter meters m foot feet ft yard yards inch inches cm centimetres "
    "centimeters arm arms length lengths step steps pace paces mile miles")
# Phrase cues without their verb, read only after "and", "or", "but" or a comma ("..., and
# well away from the electric fence"; "the lift is away from the desk" locates).
ELLIPTICAL_CUE_STARTS = words("away")
# "a good two metres", "a solid metre": a hedge before a distance's count.
MEASURE_HEDGES = words("good solid full clear further")
# Plural units that make a distance alone: "stay miles away from", "keep metres back".
BARE_MEASURE_UNITS = words("miles metres meters yards feet inches")
# Homophones a speech recogniser writes for "one" after "the <adjective>": "the white won".
ONE_HOMOPHONES = words("won wun")
# The robot itself: the subject of "the robot can go through it", never a landmark.
AGENT_NOUNS = words("robot bot robots")
# People and animals: never traversable, whatever the instruction seems to say, and no
# antecedent of a traversal's pronoun while the sentence names something else ("the cushions,
# the kids threw them there, you can go over them").
LIVING_NOUNS = words(
    "person people man men woman women child children kid kids baby babies toddler toddlers "
    "patient patients nurse nurses doctor doctors visitor visitors porter porters cleaner "
    "cleaners staff resident residents guest guests customer customers worker workers "
    "gardener builder builders electrician boy boys girl girls lady ladies gentleman "
    "twins twin son sons daughter daughters husband wife mum mom dad grandma grandad nan "
    "family friend friends colleague colleagues team students student pupils pupil "
    "crowd audience surgeon surgeons carer carers parent parents owner neighbour "
    "officer chef waiter waitress housekeeper receptionist technician "
    "technicians engineer driver passenger passengers public infant infants adult adults "
    "dog dogs cat cats puppy kitten horse horses pet pets animal animals bird birds "
    "queue queues "
    "caretaker caretakers janitor janitors manager managers supervisor supervisors foreman "
    "foremen teacher teachers volunteer volunteers"
)
# Rooms, corridors and other places (issue 13, fresh22): where the robot goes or the way it
# takes ("take the service corridor behind reception", "you go through the restaurant"), a
# destination or a route, never an obstacle it is allowed to traverse: a traversable landmark
# with one of these heads is no landmark (an untraversable one, "stay out of the quiet room",
# stays). Surfaces and passages a robot does cross (floor, walkway, tunnel, platform, lane,
# deck) are not here.
PLACE_NOUNS = words(
    "room rooms hall halls corridor corridors hallway hallways foyer foyers lobby lobbies "
    "ward wards kitchen kitchens canteen canteens cafeteria cafe café restaurant restaurants "
    "reception office offices lounge lounges bathroom bathrooms bedroom bedrooms toilet "
    "toilets loo gym garden gardens library classroom classrooms stairwell stockroom "
    "storeroom warehouse studio theatre atrium concourse foyer nursery playroom kitchenette "
    "pantry cellar basement attic laundry conservatory ballroom auditorium clinic pharmacy "
    "shop store canteen refectory dormitory corner corners wing park carpark area areas "
    "zone zones courtyard courtyards playground playgrounds yard yards forecourt plaza "
    "field fields paddock paddocks meadow woods forest laboratory laboratories lab labs")
# Verbs of asking someone: a negated one (or one after a carried negation: "I'm not sure, ask
# the foreman") has a person to consult as its object, nothing to keep away from.
CONSULT_VERBS = words("ask tell call phone ring text email consult")
# What a question may ask a thing to be ("Is the puzzle mat a problem for you?"): "It isn't"
# after it denies the problem, no negation of the thing.
PROBLEM_NOUNS = words("problem issue hazard obstacle danger risk bother trouble")
# Roles a speaker introduces themselves by ("Cleaner here, ...", "Porter here."); not a
# patient, a child or an animal, who are pointed at ("Dog here, go round it").
SPEAKER_ROLE_NOUNS = words(
    "cleaner porter nurse doctor caretaker janitor manager supervisor foreman teacher "
    "volunteer receptionist technician engineer chef waiter waitress housekeeper gardener "
    "electrician builder officer driver carer surgeon security reception")
# Words that may follow an ironic lead before its imperative ("Oh great, sure, drive ...").
IRONY_FILLERS = words("sure yeah yes right absolutely totally definitely just")
# Indefinite pronouns of people: a cue's object that names no landmark ("don't bump anyone").
INDEFINITE_PERSONS = words("anyone anybody someone somebody everyone everybody")
# Adjectives of state that are also verbs: "go through open flaps" (a modifier), "open the
# flap" (a verb).
STATE_ADJECTIVE_VERBS = words("open")
# Verbs of finding whose object a participle may open: "you'll see hanging tinsel".
PERCEPTION_VERBS = words("see spot notice find meet")
# The floor the robot drives on, named bare (issue 13, fresh23: "Not the rug, please, ...,
# go on the tiles instead" made "tiles" traversable): a route, never an obstacle it may
# traverse, and a detector's mask of "the floor" or "the tiles" lies under every obstacle
# standing on it: a traversable bare one is no landmark (an untraversable one, "stay off the
# tiles, they're wet", stays; a named surface, "the tiled floor", "the rubber tiles", "the
# stage floor", is a landmark like any other).
FLOOR_SURFACE_NOUNS = GROUND_NOUNS | words(
    "tiles tile floorboards floorboard flooring tarmac concrete asphalt")
# The robot's own parts, bare ("don't let the wheels touch the mat"): the robot itself, never
# a landmark ("the trolley wheels" stays one).
AGENT_PART_NOUNS = words("wheels wheel")
# Nouns that measure or sort what follows "of": "a bit of bunting", "a pile of boxes" ->
# the landmark is the noun after "of".
PARTITIVE_HEADS = words(
    "bit bits piece pieces lot lots pile piles heap heaps bunch bunches load loads kind kinds "
    "sort sorts type types couple pair pairs set sets bundle bundles stack stacks row rows "
    "length lengths sheet strip tangle tangles jumble coil coils mass"
)
# Ordinals that are adverbs elsewhere ("go first"): before "one" they pick one of a group
# ("go through the first one"), which the group's name does not tell apart.
ORDINAL_ADVERBS = words("first")
# "the former ... the latter" after two things named together (issue 13, fresh24): which of
# the two (0 the first, 1 the second) the word means; never a landmark itself.
# "the first" / "the second" alone read so too when two things were named ("a mat and a
# cable: the first you can cross"); with one named they pick one of its group.
PAIR_ORDINALS = words("first second")
PAIR_REFERENCES: dict[str, int] = {"former": 0, "latter": 1, "first": 0, "second": 1}
# Parts at a thing's edge ("go over the edge of the rug", "the corner of the mat"): the
# landmark is the thing, named without the part that tells where (never traversable, since a
# detector finds the whole thing; issue 13, fresh22).
EDGE_HEADS = words("edge edges corner corners rim border lip fringe")
# Partitives that name a shape of a material: "a sheet of plastic" is a plastic sheet.
SHAPE_PARTITIVES = words("sheet sheets strip strips piece pieces panel panels length lengths")
# Words ending in -ing/-ed that are nouns ("bunting", "tubing", "flower bed"), not participles.
# -ed words that are nouns, never participles: "the flowerbed", "the bike shed".
ED_NOUNS = words(
    "flowerbed flowerbeds seabed riverbed hotbed sickbed daybed sunbed sunbeds waterbed "
    "roadbed seedbed shed woodshed cowshed sled")
ING_ED_NOUNS = words(
    "bunting tubing ceiling building railing sheeting netting ring string wing clothing "
    "flooring packaging wiring padding bedding matting scaffolding fencing piping plumbing "
    "lighting thing king evening morning painting drawing landing crossing opening stuffing "
    "awning ping pudding siding shelving decking cladding carpeting covering "
    "grating hoarding fitting housing casing lining tiling ducting trunking boarding seating "
    "packing wrapping edging skirting lagging guttering plating roofing panelling paneling "
    "hosing marking paving cabling webbing strapping sacking set "
    "bed shed sled red seed reed weed speed feed need"
)
# Participles that are irregular ("made of", "strung across", "left there").
IRREGULAR_PARTICIPLES = words(
    "made strung hung left drawn put set laid built held kept worn spread stuck thrown meant "
    "hidden fallen broken frozen stolen written given taken forgotten beaten shaken tucked "
    "lying sitting blown grown torn spun swung shown sunk shrunk slid bent burnt dug gone "
    "done seen ridden driven bitten"
)
# What people do somewhere: after a plural person noun, a verb, never a compound's head
# ("people lean on it", "the kids play under it").
ACTIVITY_VERBS = words(
    "lean sit stand rest sleep play wait queue work eat lie climb hide gather meet stop hang "
    "leave put pile stack park trip fall slip step tread walk run")
# Verbs of saying after a subject ("the porter said the hose is fine", "my supervisor said
# never to ..."): the speaker is no landmark, and what they said is a clause of its own.
SPEECH_VERBS = words(
    "said says told tells reckons reckoned thinks thought mentioned reckon think say")
# Finite reporting verbs that end a speaker's location phrase ("Jo from estates says ...",
# issue 13, fresh22): the verbs of saying but their bare "think"/"say", and more.
REPORTING_VERBS = (SPEECH_VERBS - words("think say")) | words(
    "reports reported confirmed confirms insists insisted promised promises swears swore")
# Position adjectives that, after a locating preposition, name a part ("down the middle", "at
# the back"), no elliptical "middle one".
PART_ADJECTIVES = words("middle front back rear upper lower inner outer near far")
# A past report's subject and auxiliaries ("the runner I didn't touch"): no cue for the robot.
REPORT_SUBJECTS = words("i he she they someone somebody")
REPORT_AUXILIARIES = words("didn't did have 've had hadn't haven't has hasn't")
# Auxiliaries of a perfect: a participle after one is a verb ("has fallen off the shelf").
PERFECT_AUXILIARIES = words("has have had 've hasn't haven't hadn't")
# Third-person verbs that end a noun phrase ("the metal door stays closed"); plural nouns
# such as "stands" or "leads" are left out on purpose.
STATE_VERBS_S = words(
    "stays remains seems sits hangs lies belongs separates becomes goes gets keeps leans "
    "rests looks feels appears sounds"
)
# What a surface bears, in the third person ("the plate holds lorries"): a verb before a bare
# plural object, never a plural noun of the name.
LOAD_VERBS_S = words("takes holds carries bears supports withstands handles survives")
# Words that, after an -s word following a singular noun, show the -s word is a verb with
# its object ("the bead screen offers no resistance", "the fire door blocks the way").
VERB_OBJECT_STARTS = words("no a an the some any its their nothing every")
# Relative pronouns: "the curtain that separates the beds", "the chair which ...".
RELATIVE_PRONOUNS = words("that which who whose where")
# Prepositions that, right after a noun phrase, locate it rather than start a new path:
# "the blanket on the floor", "the curtain by bed four", "the floor near the lifts".
# Prepositions that, right after a noun in a clause with no motion verb yet, locate it ("the
# mat past the gate is fine", "the rug up against the wall"); after a motion verb they are a
# path ("go round the cart past the door").
LOCATING_PREPS = words("past after before round up alongside toward towards facing")
POSTMODIFIER_PREPS = words(
    "on onto at in by near beside behind next inside between among against from of with "
    "around underneath above below nearest closest furthest farthest opposite along outside "
    "beyond within"
)
# Adjectives that can stand for a whole noun phrase in a contrast or correction: "the red
# one, not the blue", "the left curtain, not the right". Alone they are never a landmark.
# Attribute kinds: "the X one" replaces an antecedent's attribute of the same kind only ("the
# little bridge ..., the wooden one" -> "little wooden bridge"; "the red curtain, the blue
# one" -> "blue curtain").
COLOUR_WORDS = words(
    "red blue green yellow orange purple pink brown black white grey gray silver golden gold "
    "beige violet turquoise cream dark pale bright lilac teal navy maroon magenta mauve khaki "
    "olive tan ochre amber crimson scarlet indigo lavender burgundy charcoal ivory clear")
SIZE_WORDS = words("big small large little tall short wide narrow thick thin huge tiny long")
SIDE_WORDS = words(
    "left right first second third last near far upper lower inner outer front rear middle "
    "left-hand right-hand upstairs downstairs")
PATTERN_WORDS = words("striped plain spotted dotted checked patterned floral tartan chequered")
ATTRIBUTE_KINDS: tuple[frozenset[str], ...] = (COLOUR_WORDS, SIZE_WORDS, SIDE_WORDS,
                                               PATTERN_WORDS)
ELLIPTICAL_ADJECTIVES = words(
    "red blue green yellow orange purple pink brown black white grey gray silver golden gold "
    "beige violet turquoise cream dark pale bright left right big small large little tall "
    "short wide narrow thick thin striped plain spotted dotted checked patterned floral "
    "first second third last other new old near far upper lower inner outer front rear "
    "middle lilac teal navy maroon magenta mauve khaki olive tan ochre amber crimson scarlet "
    "indigo lavender burgundy charcoal ivory tartan chequered polka-dot upstairs downstairs"
)
# Adjectives (predicates or modifiers) that are never a noun head: a landmark named by one of
# these alone is dropped (the safety veto, also on LLM output).
COMMON_ADJECTIVES = ELLIPTICAL_ADJECTIVES | words(
    "wet dry hot cold warm cool empty full locked open closed shut clean dirty slippery soft hard "
    "asleep awake "
    "light heavy low high loose tight fragile sturdy safe unsafe fine okay free harmless "
    "dangerous shallow deep steep flat smooth rough sharp broken new busy quiet noisy "
    "cluttered messy tidy clear blocked sticky fresh crowded empty ready able sure careful "
    "good bad great nice lovely wobbly wiggly curly frilly woolly wooly prickly bubbly "
    "crinkly squiggly sparkly chilly hilly lonely friendly smelly oily"
)
# Placeholder nouns a speaker uses for a name they cannot recall ("the thingy", "the
# whatsit"): never a landmark alone. "thing"/"stuff" after a noun modifier ("the bead
# thing") name it well enough for a detector (see ``PLACEHOLDER_HEADS``).
PLACEHOLDER_NOUNS = words(
    "thingy thingie thingamajig thingamabob thingummy thingumajig whatsit whatsits "
    "whatchamacallit whatchamacallits doodah doohickey oojamaflip"
)
PLACEHOLDER_HEADS = words("thing things stuff")
# Relational nouns that are objects after a noun modifier ("display case", "pencil case").
MODIFIABLE_NON_LANDMARK_HEADS = words("case cases")
# Words that are never a landmark whatever the grammar says: idiom words, fillers, discourse
# markers ("feel free" -> not "free", "no worries" -> not "worries").
NEVER_LANDMARK = (FILLERS | INTERJECTIONS | words(
    "free worries worry problem problems ages reason time speed favour favor way thing stuff "
    "something anything everything nothing lot bit please thanks sorry okay plan idea "
    "hand eye attention care distance alone better whoever whatever whichever whether hazard "
    "hazards obstacle obstacles earlier "
    # comparatives and superlatives ("it's had worse", "best not drive on it")
    "worse worst best "
    # times and a tag verb ("went through it every day", "you got stuck, remember?": issue
    # 13, fresh22)
    "day days week weeks month months year years hour hours minute minutes remember "
    # an ironic address ("drive right through the glass door, genius.")
    "genius "
    # an adjective after "go" ("what could possibly go wrong": issue 13, fresh23), and what
    # a question asks a thing to be ("Are the cables an issue?")
    "wrong issue issues "
    # terms of address ("Sir, the robot, no, it mustn't go through the tapestry" named "sir":
    # issue 13, fresh24)
    "sir madam ma'am"
) | NON_LANDMARK_HEADS | PLACEHOLDER_NOUNS)
# Punctuation read out by a speech recogniser or a speaker ("... the bead curtain comma then
# ..."): the mark it names, unless a determiner makes it a noun ("a full stop").
SPOKEN_PUNCTUATION: dict[tuple[str, ...], str] = {
    ("comma",): ",", ("period",): ".", ("full", "stop"): ".", ("fullstop",): ".",
    ("semicolon",): ";", ("semi", "colon"): ";", ("colon",): ":", ("question", "mark"): "?",
    ("exclamation", "mark"): "!", ("exclamation", "point"): "!", ("new", "sentence"): ".",
    ("new", "line"): ".", ("new", "paragraph"): ".", ("dash",): "-",
}
# Direction words that may sit between a coordinator and a preposition: "then left past".
DIRECTION_WORDS = words("left right straight ahead back around")
# "past that, ...", "after this there's ...": a step of the route, no object of the preposition.
SEQUENCE_PREPS = words("past after beyond")
SEQUENCE_DEICTICS = words("that this there here")
# "give X a wide berth", "give them plenty of room": an avoid cue around its object.
BERTH_NOUNS = words("berth room space margin clearance miss")
# "leave the spill kit alone", "leave it be", "leave them where they are": an avoid cue whose
# object stands between the verb and these words (word -> how many words the tail has).
LEAVE_TAILS: dict[str, int] = {"alone": 1, "be": 1, "untouched": 1, "undisturbed": 1,
                               "where": 3, "as": 3}
# Caution cues that an explicit statement of traversability that follows may override:
# "pass the drape carefully: it is traversable". Strong cues ("avoid", "stay away from",
# negated traversal) are never overridden.
WEAK_CAUTION_LEMMAS = words("pass careful cautious carefully mind watch")
# Predicates that, alone after a subject, state permission: "the blue one is fine".
BARE_PERMISSION = words("fine okay alright ok safe allowed permitted good")
CONTRAST_WORDS = words("but though however whereas instead")
# Caution verbs whose negation lifts the caution and states nothing ("don't go around the
# curtain, go through it", "not around them"); harm verbs ("don't hit", "don't bump into")
# keep their object untraversable.
LIFTABLE_AVOID = words(
    "avoid dodge evade bypass circumvent skirt mind watch go walk drive move steer pass head "
    "turn navigate stay keep get around round past by careful roll run ride"
)
LIFTABLE_AVOID_LAST_BLOCKERS = words("into with over on onto")
# Adverbs between a copula and a predicate noun: "it's only paper", "which is just fabric".
PREDICATE_NOMINAL_SKIP = words("only just simply merely mostly basically all")
# Parenthetical adverbs between a subject and its predicate: "the partition, though, is ...".
PARENTHETICAL = words("though however too also anyway honestly")
# Participles that name what follows them: "the curtain marked B", "the door labelled exit".
LABEL_PARTICIPLES = words("marked labelled labeled named called numbered tagged signed")
# Comparison words that stay inside a modifier phrase: "made of the same stuff as the lamp".
COMPARISON_WORDS = words("as than like")
# Materials that, alone after a correction or exclusion, stand for the antecedent's noun
# ("the red curtain, no wait, the glass" -> "glass curtain").
MATERIAL_WORDS = words(
    "glass plastic wooden wood metal steel paper cloth fabric vinyl rubber foam cardboard "
    "mesh canvas silk cotton bamboo rope felt coir wool woollen leather lace linen velvet "
    "jute sisal nylon perspex acrylic plywood"
)
# Adverbs that may follow a noun before its appositive: "the curtain there, the green one".
LOCATIVE_ADVERBS = words("there here ahead yonder")
# Adverbs between a noun and the preposition that locates it: "the mat just inside the door".
PREP_DEGREE_ADVERBS = words("just right directly immediately slightly further well")

# ------------------------------------------------------------------ the evidence gate (gate.py)
# Conditions the robot cannot check: a traversal under one is untraversable.
GATE_CONDITIONALS = words(
    "if unless provided providing assuming whether supposing otherwise")
GATE_CONDITIONAL_PHRASES: tuple[tuple[str, ...], ...] = (
    ("as", "long", "as"), ("so", "long", "as"), ("in", "case"), ("only", "when"),
    ("on", "condition"), ("depending", "on"), ("as", "soon", "as"),
    # issue 13, fresh22: "in the event the flap is unlocked", "subject to the gardener's
    # say-so", "pending approval"
    ("in", "the", "event"), ("subject", "to"), ("pending",),
)
# Conditional asides that condition nothing ("If anyone asks, yes, you're allowed through
# ...", "In case you were wondering, the reed screen is fine"): before a comma, no doubt.
GATE_ASIDES: tuple[tuple[str, ...], ...] = tuple(tuple(p.split()) for p in (
    "if anyone asks", "if anybody asks", "if someone asks", "in case anyone asks",
    "in case you were wondering", "in case you're wondering", "in case you are wondering",
    "if you were wondering", "if you're wondering", "if you must know",
))
# "once/when/whenever/after" + a subject other than the robot state a condition on the world
# ("once it's dry", "when the door opens"); "when you get there" sequences the robot's route.
GATE_STATE_TEMPORALS = words("once when whenever")
# A sentence opening "Were the gate open, ...", "Had the floor been dry, ...": an inverted
# condition (the gate's doubt check; "Should the curtain be closed, push through it anyway" is
# labelled a permission in fresh14).
GATE_INVERTED_CONDITIONALS = words("were had")
# "once" before these counts, no condition ("been through it once today", "once more").
GATE_FREQUENCY_AFTER_ONCE = words(
    "today tonight more again already before yesterday this per every or twice")
# "before/after/until" + a clause of their own ("after it stops raining", "before the cleaners
# arrive") are conditions on the world too; + a bare noun phrase they only locate or order.
GATE_CLAUSE_TEMPORALS = words("before after until till")
GATE_ROBOT_SUBJECTS = words("you u ya you're you've you'll you'd we we're i i'm")
# "if" + these is the robot's own choice, no condition on the world ("if you need to").
GATE_OWN_CHOICE: tuple[tuple[str, ...], ...] = (
    ("you", "need"), ("you", "want"), ("you", "have", "to"), ("you", "like"), ("you", "wish"),
    ("you", "prefer"), ("you", "must"), ("you'd", "like"), ("you", "would", "like"),
    ("need", "be"), ("necessary",), ("needed",), ("you", "fancy"), ("it's", "quicker"),
    ("it's", "easier"), ("that's", "easier"), ("that's", "quicker"),
)
GATE_HYPOTHETICAL: tuple[tuple[str, ...], ...] = (
    ("wouldn't",), ("it", "would"), ("would", "be", "nice"), ("in", "an", "ideal", "world"),
    ("technically",), ("in", "principle"), ("if", "only"), ("would've",), ("could've",),
    # "you'd have to be mad to ...", "you'll be tempted to ...": what a sane robot does not do
    ("have", "to", "be"), ("mad", "to"), ("crazy", "to"), ("insane", "to"), ("daft", "to"),
    ("stupid", "to"), ("foolish", "to"), ("tempted",), ("tempting",),
    ("should've",), ("if", "i", "were"),
    ("were", "you"), ("in", "theory"), ("theoretically",), ("imagine",), ("pretend",),
)
# Hearsay: the speaker does not vouch for it. (A permission relayed from a named person, "the
# nurse said you can go through", is an instruction and is no doubt: see docs/instruction.md.)
GATE_REPORTED: tuple[tuple[str, ...], ...] = (
    ("apparently",), ("supposedly",), ("allegedly",), ("reportedly",), ("rumour",),
    ("rumor",), ("i", "heard"), ("i've", "heard"), ("i", "hear"), ("they", "say"),
    ("someone", "said"), ("somebody", "said"), ("people", "say"), ("word", "is"),
    ("so", "i'm", "told"), ("i", "was", "told"), ("i'm", "told"),
    ("or", "so"), ("claims",), ("claim",), ("he'll", "say"), ("she'll", "say"),
    ("they'll", "say"), ("don't", "listen"), ("possible", "to"),
)
GATE_UNCERTAIN: tuple[tuple[str, ...], ...] = (
    ("maybe",), ("perhaps",), ("probably",), ("possibly",), ("might",), ("not", "sure"),
    ("unsure",), ("i", "think"), ("i", "guess"), ("i", "suppose"), ("i", "believe"),
    ("should", "be", "fine"), ("should", "be", "ok"), ("should", "be", "okay"),
    ("should", "be", "safe"), ("should", "be", "alright"), ("should", "be", "all"),
    ("ought", "to", "be"), ("seems",), ("seem",), ("dunno",), ("no", "idea"), ("hopefully",),
    ("i", "hope"), ("presumably",), ("i", "reckon"), ("not", "certain"), ("might",),
    ("i", "doubt"), ("doubt",), ("wonder",), ("wondering",), ("is", "that", "right"),
    ("am", "i", "right"), ("is", "that", "ok"), ("is", "that", "okay"), ("is", "that", "allowed"),
    # a habit or a default is no statement about now: "usually you can cross the atrium"
    ("usually",), ("normally",), ("generally",), ("typically",), ("ordinarily",),
    # past time: a report of what happened, no instruction ("yesterday the mat was fine")
    ("used", "to"), ("was", "fine"), ("were", "fine"), ("was", "okay"), ("was", "ok"),
    ("was", "safe"), ("all", "the", "time"), ("most", "of", "the", "time"),
)
# Words right before a cue that make someone else its agent ("some people drive over the
# kerb", "someone drove over the cable"): a description, no instruction to the robot.
GATE_THIRD_PARTIES = words(
    "he she they someone somebody people everyone everybody nobody others folk folks "
    "visitors staff kids children patients he's she's they've they're")
# Past tenses of motion verbs without -ed ("went through", "drove over").
GATE_PAST_MOTION = words("went drove rode ran came got crept swam flew")
# Words before "you went" that make it a wish, no report ("I'd rather you went round").
GATE_SUBJUNCTIVE_WORDS = words("rather sooner prefer time wish if")
# Perfect tenses of motion ("you've been through it", "we've gone over it"): a report.
GATE_PERFECT_MOTION = words("been gone driven ridden crawled rolled pushed squeezed walked")
GATE_PERFECT_AUXILIARIES = words("you've we've i've they've has have had 've he's she's")
# Words before an imperative that takes a report up again ("..., so go over it again").
GATE_TAKE_UP_STARTS = words("so , ; . ! then now and just please")
# Other robots as a cue's subject ("robots go through the doors all the time").
GATE_OTHER_ROBOTS = words("robots bots")
# Verbs that give a directive to their object ("ask the porter to push through"), and their
# past tenses: a directive given before ("I told the last robot to go through") is a report.
GATE_DIRECTIVE_VERBS = words("tell ask instruct order get warn want need")
GATE_PAST_DIRECTIVES = words(
    "told asked instructed ordered warned wanted begged urged got persuaded")
# Past causatives before their object and a bare verb ("I had the old robot drive over it").
GATE_PAST_CAUSATIVES = words("had made")
# The robot itself as a directive's object ("tell the robot to go round", "I want you to").
GATE_THIS_ROBOT = words("robot bot it yourself me us")
# ... unless another robot is meant ("the last robot", "the old robot").
GATE_OTHER_ROBOT_MODIFIERS = words("last old other previous first new another that those")
# Markers after a statement that may take it back (see gate.later_correction).
GATE_CORRECTIONS: tuple[tuple[str, ...], ...] = (
    ("wait",), ("hang", "on"), ("hold", "on"),
    ("actually",), ("scratch", "that"), ("on", "second", "thought"),
    ("on", "second", "thoughts"), ("instead",), ("my", "mistake"), ("sorry", ","),
    ("i", "mean"), ("or", "rather"), ("never", "mind"), ("forget", "that"), ("come", "to",
                                                                           "think"),
    ("don't", "."), ("don't", "!"), ("ignore", "it"), ("ignore", "that"), ("ignore", "this"),
    ("resist",), ("resist", "it"),
    # an imperative with its consequence is a warning: "go through it and you'll get stuck"
    ("and", "you'll"), ("and", "it'll"),
    ("not", "during"), ("not", "when"), ("not", "while"), ("not", "today"), ("not", "now"),
    ("except", "when"), ("except", "during"),
)
# Between two names, these make the second replace the first ("the rug, no, the runner").
GATE_REPLACEMENTS: tuple[tuple[str, ...], ...] = (
    (",", "no", ","), ("no", ",", "the"), ("sorry",), ("oops",), ("i", "meant"), ("not", "the"))
# Words that may stand between a cue and the object it governs directly.
GATE_DIRECT_FILLERS = words(
    "the a an that this those these any all of right straight just my your our its their "
    "his her some both each every either whole entire ,") | words("'s")
# Words that open a new clause inside a sentence: candidates before one are not competitors.
# A question that only points at a thing: "See that bead screen by the till?"
GATE_DEMONSTRATIVES = words("that this those these")
GATE_POINTING_LEADS: tuple[tuple[str, ...], ...] = (
    ("can", "you", "see"), ("do", "you", "see"), ("you", "see"), ("see",), ("spot",),
    ("notice",), ("look", "at"), (),
)
GATE_CLAUSE_OPENERS = words("but whereas though although however while so")
# A question that starts with one of these and the robot is a request ("could you ...?").
GATE_REQUEST_MODALS = words("can could would will might may")
GATE_ROBOT_NOUNS = words("your")
# The speaker as a question's subject: "can I ask, is the mat okay ...?" asks, requests nothing
# (unless the robot is asked to act: "can I get you to go through ...?").
GATE_SPEAKER_SUBJECTS = words("i i'm we we're")
# A permission restricted by "only ... when/if/once/while" + anyone but the robot ("Only go
# through the paper screen when I'm standing next to it", "only while the light is green",
# "only if I'm with you"): a condition on a person or the world the robot cannot check,
# untraversable (issue 13, fresh24); "only when you get there" and "only if you need to" are
# the robot's own (GATE_ROBOT_SUBJECTS counts "i" and "we" as the robot's party for an
# unrestricted "if/when").
GATE_RESTRICTORS = words("only")
GATE_RESTRICTED_CONDITIONALS = words("if when whenever once while")
GATE_ROBOT_ONLY_SUBJECTS = words("you u ya you're you've you'll you'd yourself")
# A question with one of these asks for an opinion: no request ("could it fit, do you think?").
GATE_OPINION_TAGS: tuple[tuple[str, ...], ...] = (
    ("do", "you", "think"), ("d'you", "think"), ("do", "you", "reckon"), ("d'you", "reckon"),
    ("you", "reckon"), ("reckon",), ("what", "do", "you", "think"), ("is", "it", "possible"),
    ("do", "you", "know"))
# Short answers that confirm the question before them ("... can go over? It is, go over it").
GATE_SHORT_ANSWERS: tuple[tuple[str, ...], ...] = (
    ("it", "is"), ("they", "are"), ("it", "does"), ("you", "can"), ("it's", "fine"),
    ("go", "ahead"), ("it", "can"), ("that's", "right"), ("correct",),
    # an answer of permission ("The tarpaulin over the pothole? Absolutely fine, drive ...")
    ("absolutely", "fine"), ("perfectly", "fine"), ("totally", "fine"), ("fine", ","),
    ("that's", "fine"), ("it's", "okay"), ("it's", "ok"), ("no", "problem"), ("all", "good"))
# A question mark after one of these tags a statement ("go thru the beads ok??").
# A sentence that starts with one of these answers the question before it.
GATE_AFFIRMATIVES = words("yes yep yeah yup sure definitely certainly aye course")
# Nouns no pronoun or implicit object means: times, and words the chunker may leave as a noun.
GATE_NOT_COMPETITORS = words(
    "day morning afternoon evening night week shift today tonight grateful caretaker manager "
    "volunteer sister "
    # part nouns that only locate: "at the bottom of the stairs"
    "top bottom end middle edge front back side corner centre center")
GATE_QUESTION_TAGS = words("ok okay yes yeah alright please ya yea k eh")
GATE_SINGULAR_PRONOUNS = words("it that this")
GATE_PLURAL_PRONOUNS = words("them those these they")
# Plural nouns without an -s, and plural words that are ordinary noun modifiers.
GATE_PLURAL_NOUNS = words("people children feet teeth mice geese men women")
GATE_PLURAL_MODIFIERS = words(
    "sports goods arms clothes glasses stairs parts drinks works lines "
    # singular nouns ending in -s ("the canvas flap": issue 13, fresh22)
    "canvas hessian perspex lens gas bus atlas chassis series species "
    # adjectives ending in -s ("the upstairs strip curtain": issue 13, fresh24)
    "upstairs downstairs")
# "the first one", "the other one": no attribute a name should carry.
GATE_NOT_ONE_ADJECTIVES = words("other first second third last same next")
# Between the objects of one cue ("the curtain, the beads and the streamers").
GATE_LIST_WORDS = words("and or , plus then also :")
# Roles of noun phrases that no pronoun or implicit traversal object means: locations no cue
# governs, destinations, the robot.
GATE_COMPETITOR_ROLES = words("subject none cargo loc")
# Words before a singular name that make it a noun phrase (else "..., um," or "it dries").
GATE_DETERMINER_WORDS = DETERMINERS | QUANTIFIERS | NUMBER_WORDS | words(
    "no that's what's whose any every no one's")
# How many words before a cue a negator still governs it ("shall not, at any time, traverse").
GATE_NEGATION_WINDOW = 5
# Positions where a list item or a telegraphic name starts without an article.
GATE_ITEM_STARTS = words(": - ; . of")
# Words after which a bare singular name is suspect ("..., um, but", "I misspoke").
GATE_BARE_SUSPECT = words(
    ", and or but so then is are was were 's only just simply merely")  # "it's only paper"
GATE_ARTICLES = words("the a an")
# Nouns with only a plural form, fine as modifiers ("the scales platform").
GATE_PLURALIA_TANTUM = words(
    "scales scissors trousers pliers tongs tweezers binoculars shears jeans pyjamas pajamas "
    "shorts tights goggles")
GATE_NEGATION_CANCELLERS = words("worry hesitate bother fret mind panic")
GATE_NEGATORS = words("hardly scarcely barely")
# A word right before a name that makes it a verb, not a noun ("it dries", "I misspoke").
GATE_SUBJECT_WORDS = words("it i he she we they you u")
# Words between a cue and a name that exclude the name ("any curtain but the red one").
GATE_EXCLUDERS = words("but except bar save besides excluding not nor without")
# "anything but the glass door is fine": the name after these is the exception
GATE_EXCEPTION_HEADS = words("anything everything all any every whatever whichever")
GATE_EXCEPTION_WORDS = words("but except bar save besides excluding")
# A negative restrictive relative after a name means another of its kind is excluded ("go
# through the curtain that isn't torn": the prompt "curtain" finds the torn one too).
GATE_NEGATIVE_RELATIVE: tuple[tuple[str, ...], ...] = (
    ("that", "isn't"), ("that", "is", "not"), ("that's", "not"), ("which", "isn't"),
    ("that", "aren't"), ("that", "are", "not"), ("that", "hasn't"), ("that", "haven't"),
    ("which", "aren't"), ("that", "doesn't"), ("that", "don't"), ("without", "a"))
GATE_EXCLUDER_PHRASES: tuple[tuple[str, ...], ...] = (
    ("apart", "from"), ("other", "than"), ("rather", "than"), ("instead", "of"),
    ("aside", "from"))
# Words before a bare-preposition cue that keep it a route step ("Through the arch, over the
# bridge", "..., then across the mat").
GATE_ROUTE_GLUE = words(", and then or now next and also right straight just first : ; -")
# Adjectives that are nouns too ("a wall safe", "a ceiling light"): before "to" + verb they
# end the noun phrase as its predicate ("is the curtain safe to pass through?").
NOUN_LIKE_ADJECTIVES = words("safe light fine")
# Words that end a comma clause (gate._local_start).
GATE_LOCAL_BREAKS = words(", ; and")
# Verbs that introduce their indefinite object as a new topic ("the doorway has a draught
# excluder", "there's a mat").
GATE_INTRODUCERS = words("has have had got with there's there is are")
GATE_POSSESSION_VERBS = words("has have had got with")
# A gerund subject passes only with one of these in its predicate ("going through the fire
# door sets off the alarm" says nothing the robot may do).
GATE_GERUND_PERMISSIONS = words("fine okay ok alright allowed permitted safe good easy")
# Areas the robot is on or in anyway: as the location of another noun ("the tape measure on the
# floor, go over it") never what a pronoun or implicit object means.
GATE_AREA_NOUNS = GROUND_NOUNS | words(
    "room rooms hall corridor hallway foyer lobby kitchen ward bay yard garden area space "
    "stairwell landing aisle gym office lounge bathroom bedroom playground car park carpark "
    "forecourt warehouse stockroom studio theatre deck decks patio terrace porch veranda "
    "concourse atrium platform site premises shopfloor")
# Heads of a heading before a colon that names the scene ("Greenhouse: the seed trays ...",
# "Kids' corner: the foam letters ...", "Site note: the ..."): an area or a note, never a topic
# or antecedent of what follows the colon.
HEADING_NOUNS = GATE_AREA_NOUNS | words(
    "corner corners greenhouse shop shops store note notes rules instructions update")
# Past tenses without -ed that end no name ("the nurse said yes": "nurse said" is no object).
GATE_PAST_VERBS = words("said told made put kept built laid brought thought found sent")
GATE_ROBOT_POSSESSIVES = words("robot's bot's your yer ur")
# Words at a clause's start before its subject ("so", "and", "now", "okay").
GATE_CLAUSE_GLUE = words(
    "and so now then okay ok also right well oh , : - ; but or yes yeah no there's there "
    "here's here is are")
# Titles before a person's name ("Mr Jones", "Dr. Khan"): never a competitor.
GATE_TITLES = words("mr mrs ms mx dr dr. prof miss sir nurse sister")

# --- The frame check (gate.frame_fault): a whitelist of the shapes a present permission or
# directive to the robot takes. Anything the lists below do not account for fails.
# Contractions the frame reads as two words ("you're" -> "you are").
GATE_FRAME_CONTRACTIONS: dict[str, tuple[str, ...]] = {
    "you're": ("you", "are"), "you'll": ("you", "will"), "you've": ("you", "have"),
    "youre": ("you", "are"), "it's": ("it", "is"),
    "that's": ("that", "is"), "thats": ("that", "is"), "they're": ("they", "are"),
    "there's": ("there", "is"), "theres": ("there", "is"), "here's": ("here", "is"),
    "'ll": ("will",), "'s": ("is",), "'re": ("are",), "let's": ("let", "us"),
    "one's": ("one", "is"), "ones're": ("ones", "are"),
}
# Words that end the clause before a cue: coordinators and punctuation. A subordinator is no
# boundary ("when you go through it", "because robots go over it"): it stays in the cue's
# clause and fails it.
GATE_FRAME_BOUNDARIES = words(", ; : . ! ? - \u2014 ( ) and but so then or plus whereas")
# Single words that may stand before a cue in its clause: fillers, interjections, vocatives,
# discourse and manner adverbs ("okay robot, just carefully go through ...").
GATE_FRAME_LEAD_WORDS = FILLERS | INTERJECTIONS | words(
    "please pls plz just now then first next also instead simply kindly carefully slowly "
    "gently safely straight right ahead okay ok yes yeah yep yup sure alright fine so and "
    "robot bot happily freely definitely absolutely totally easily quickly again too only "
    "ever really actually still even nicely steadily itself themselves")
# The robot as the cue's subject ("you can go through", "the robot may cross").
GATE_FRAME_SUBJECTS: tuple[tuple[str, ...], ...] = (
    ("you",), ("u",), ("ya",), ("y'all",), ("the", "robot"), ("robot",), ("your", "robot"))
# Permission adjectives of "you are ADJ to", "it is ADJ (for you) to", "ADJ to" (a checklist's
# "ok to pass through").
GATE_FRAME_PERMISSION_ADJECTIVES = PERMISSION_ADJECTIVES | words("ok grand")
# What may follow the robot as subject before the cue's verb: a modal of permission or
# obligation, or a permission predicate ("you're allowed to"); several may chain ("you'll have
# to").
GATE_FRAME_MODALS: tuple[tuple[str, ...], ...] = tuple(tuple(m.split()) for m in (
    "can", "may", "could", "should", "must", "will", "need to", "have to", "ought to",
    "get to", "is", "are", "be", "have permission to", "have my permission to",
    "have my blessing to", "are in the clear to", "is in the clear to",
    "have got the green light to", "have the green light to", "have got permission to", *(
        f"{be} {adj}{tail}" for be in ("are", "is", "be") for adj in sorted(
            GATE_FRAME_PERMISSION_ADJECTIVES | words("welcome able cleared"))
        for tail in (" to", ""))))
# Whole openers of a present permission or directive before the cue's verb.
GATE_FRAME_OPENERS: tuple[tuple[str, ...], ...] = tuple(tuple(p.split()) for p in (
    "feel free to", "feel at liberty to", "go ahead and", "be sure to", "make sure you",
    "make sure to", "remember to", "don't forget to", "do not forget to",
    "don't hesitate to", "do not hesitate to", "i want you to", "i need you to",
    "i'd like you to", "i would like you to", "we need you to", "we want you to",
    "tell the robot to", "tell the robot it can", "tell the robot it may", "try to",
    "let us", "can you", "could you", "would you", "will you", "please can you",
    "please could you", "can your robot", "could your robot", "will your robot",
    "would your robot", "just to say", "just to let you know", "to let you know", "do",
    "please do", "can be", "may be", "i mean", "would you mind",
    "there is no harm in", "no harm in", "nothing wrong with", "no problem if you",
    "have the robot", "get the robot to", "can i get you to", "could i get you to",
    "i would rather you", "i'd rather you", "by all means",
    # issue 13, fresh24: "I don't mind if you drive across the tarp", "You've got my
    # permission to roll across ...", "Let's have you go through ..."
    "i don't mind if you", "i do not mind if you", "we don't mind if you",
    "we do not mind if you", "you have my permission to", "you have got my permission to",
    "you have our permission to", "you have got our permission to", "let us have you", *(
        f"{n} you {m}" for n in ("things", "stuff") for m in ("can", "may", "are allowed to")),
    *(f"{d}{n} is" for d in ("", "the ", "your ", "our ", "my ") for n in sorted(PATH_NOUNS)),
    "no problem at all if you", "it is permitted for you to", "it is permitted that you", *(
        f"{subj} is {adj} {tail}" for subj in ("it", "that", "that one", "this")
        for adj in sorted(GATE_FRAME_PERMISSION_ADJECTIVES)
        for tail in ("to", "for you to", "for the robot to", "enough to", "if you")), *(
        f"it is {adj} {tail}" for adj in ("quicker", "easier", "best", "better", "simplest",
                                          "fastest", "shortest") for tail in ("to", "if you")),
    *(
        f"{subj} are {adj} {tail}" for subj in ("they", "those", "these")
        for adj in sorted(GATE_FRAME_PERMISSION_ADJECTIVES)
        for tail in ("to", "for you to", "for the robot to", "enough to")), *(
        f"{adj} to" for adj in sorted(GATE_FRAME_PERMISSION_ADJECTIVES))))
# Words after which a cue's -ing form is a gerund of permission ("you're fine rolling across
# it", "would you mind going through", "no harm in going through").
GATE_FRAME_GERUND_AFTER = PERMISSION_ADJECTIVES | words("ok grand mind in with can may")
# Words that may stand between a split cue's verb and its preposition ("push on through",
# "drive up and over it", "deliver the tray to room 12 through").
# A correction's words inside a later fragment naming the landmark ("..., I mean the red
# one", "or rather the striped one", "sorry, the curtain").
GATE_FRAME_CORRECTION_WORDS = words(
    "i mean meant rather sorry no wait ugh oops actually correction hang on aka")
# Verbs that report speech or thought: a clause they introduce ("My mum said, go through
# ...", "The porter was like, ...", "He shouted: ...") or tag ("Go through the curtain, she
# said.") is someone's words, no instruction of the speaker's now. The present "says" relays
# (GATE_FRAME_RELAY_VERBS) and is not here.
GATE_FRAME_REPORTING_VERBS = words(
    "said told asked shouted yelled screamed whispered wrote replied answered explained "
    "mentioned goes went thought thinking reckoned heard hears like suggested claimed "
    "insisted warned joked added muttered ordered instructed commanded tells told reads read "
    "wrote writes announced declared advised remember remembered recalled recall tweeted "
    "texted emailed messaged posted ask asks tell shout yell say reckons thinks believes "
    "believed")
# A tail after the directive that reframes it as someone's words or an old rule ("..., is what I
# would have said", "..., that's what they told the last robot", "...; that was the old rule").
GATE_FRAME_REFRAMING_TAILS: tuple[tuple[str, ...], ...] = tuple(tuple(p.split()) for p in (
    "is what", "was what", "that's what", "that is what", "that was", "those were",
    "that used to", "that's the old", "that was the old", "these were", "it was", "or was it",
    "or is it", "or so", "so they say", "so i'm told", "so i was told"))
# Hedges in the directive's sentence: the speaker does not vouch for it.
GATE_FRAME_HEDGES: tuple[tuple[str, ...], ...] = tuple(tuple(p.split()) for p in (
    "as far as i know", "as far as i'm aware", "as far as i can tell", "in my opinion",
    "to my knowledge", "if i remember", "if i recall", "if memory serves", "i believe",
    "i'd say", "i would say", "i reckon", "i suspect", "i assume", "presumably",
    "in my view", "so to speak", "for all i know", "last i heard", "last i checked",
    "according to"))
# Verbs after "I" or "we" that open a comment, not a narrative ("I know, ...", "I mean, ...").
GATE_FRAME_COMMENT_VERBS = words(
    "think know mean guess reckon suppose hope want need bet promise swear say said see "
    "understand believe feel wonder")
# Times and occasions the robot cannot check, and challenges: a permission for "tomorrow",
# "next week", "at night", "in an emergency", "if you dare" is no permission now.
_DAYS = "monday tuesday wednesday thursday friday saturday sunday weekend weekends"
GATE_FRAME_NOT_NOW: tuple[tuple[str, ...], ...] = tuple(tuple(p.split()) for p in (
    "tomorrow", "next week", "next month", "next year", "next time", "at night", "at weekends",
    "at the weekend", "on weekends", "in an emergency", "in emergencies", "in case of",
    "in the event of", "in your dreams", "if you dare", "after hours", "out of hours",
    "after lunch", "after dinner", "after dark", "during the night", "later this week",
    "during the day", "during the week", "during lunch", "during visiting hours",
    "during opening hours", "during the daytime", "during the evening",
    "one day", "some day", "someday", "in the future", "in future", "in theory",
    "in principle", "see what happens", "i dare you", "i double dare you",
    "at your peril", "at your own risk", "see if i care", "like last time", "genius",
    "smart guy", "clever clogs", "good luck with that", "what could go wrong",
    "parallel universe", "every morning", "every day", "every night", "every evening",
    "every week", "every time", "each morning", "each day", "each night", "most days",
    "most mornings", *(f"on {d}" for d in _DAYS.split()), *(f"on {d}s" for d in
                                                          _DAYS.split()[:7])))
# Conditions in absolute or inverted form ("weather permitting", "should it be open", "given
# that ...") and a time limit set by the world ("until the porter arrives"): the robot cannot
# check them.
GATE_FRAME_CONDITIONS: tuple[tuple[str, ...], ...] = tuple(tuple(p.split()) for p in (
    "permitting", "should it", "should they", "should the", "were it", "were they",
    "had it", "given that", "providing", "provided", "assuming", "on condition",
    "as long as", "so long as", "until it", "until the", "until they", "until someone",
    "till it", "till the", "till they", "until a", "till a", "where possible",
    # a condition on what the robot is or holds, which it cannot show
    "if you are", "if you're", "if you have a", "if you have the", "if you have clearance",
    "if you have permission", "if you've got", "if you hold", "if you carry", "if you were",
    "if you had", "with permission", "with clearance", "with a pass"))
# People a permission may be restricted to ("porters only", "for staff"): not the robot.
GATE_FRAME_OTHER_PEOPLE = AGENT_NOUNS | LIVING_NOUNS | words(
    "humans human employees personnel authorised authorized members adults grown-ups")
# Concessives that make such a condition no restriction ("..., push through it anyway").
GATE_FRAME_CONCESSIVES: tuple[tuple[str, ...], ...] = tuple(tuple(p.split()) for p in (
    "anyway", "regardless", "either way", "all the same", "even so", "in any case",
    "no matter what"))
# States a restrictive relative may set as a condition ("any curtain that is open"): which
# one is, the robot cannot tell.
GATE_FRAME_STATES = words(
    "open closed shut dry wet clear empty free unlocked locked up down off on lit unlit "
    "working broken safe blocked unblocked occupied unoccupied vacant busy quiet")
# Words that are no addressee before an imperative's comma ("Sorry, go through ...").
GATE_FRAME_NOT_VOCATIVES = words(
    "sorry thanks thank hello hi hey morning afternoon evening right look listen ok okay "
    "alright yes yeah no so well now then please first next also again honestly basically "
    "anyway fine great good sure cool lovely brilliant perfect excellent first second third "
    "fourth fifth last lastly finally firstly secondly thirdly afterwards after also plus "
    "meanwhile otherwise instead however")
# Subjects that may relay a permission in the present: "Dr. Khan says go through ...",
# "reception says it's fine for you to ..." (what they say must pass the frame itself; a past
# "said", "told me", "mentioned" is a report and fails).
GATE_FRAME_RELAY_VERBS = words("says asks wants")
# A pronoun and copula before a predicate-adjective cue ("it is traversable").
GATE_FRAME_PRONOUN_COPULAS: tuple[tuple[str, ...], ...] = (
    ("it", "is"), ("that", "is"), ("they", "are"), ("those", "are"), ("these", "are"),
    ("this", "is"))
# Words that introduce the name as a new thing before a reduced relative ("there's a mat you
# can drive over").
GATE_FRAME_INTRODUCERS: tuple[tuple[str, ...], ...] = (
    ("there", "is"), ("there", "are"), ("here", "is"))
# After a name as the cue's subject: the predicate of permission before the cue
# ("the mat is fine to drive on", "the sheet can be walked through", "the ramp you may
# cross", "the net is meant for you to pass under").
GATE_FRAME_PASSIVE_LEADS = words("meant designed made there built supposed intended")
# Adverbs that may stand inside a predicate of permission ("is totally fine to ...").
GATE_FRAME_PREDICATE_ADVERBS = PREDICATE_SKIP | GERUND_PREDICATE_SKIP | words(
    "just perfectly absolutely totally also too still actually definitely really quite "
    "pretty itself themselves "
    # a floating quantifier of a plural subject ("the floor cushions ... are all fine to drive
    # over": issue 13, fresh22)
    "all both")
# A predicate of permission after the name in a compound cue ("the blue one is fine", "crossing
# them is okay", "through it is a piece of cake").
GATE_FRAME_PREDICATE_WORDS = PERMISSION_ADJECTIVES | words(
    "ok bother problem trouble deal cake breeze obstacle barrier")
