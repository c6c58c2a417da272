"""Instructions for generated episodes, from varied templates, with their intent.

Each soft object is allowed, forbidden by name ("don't go through the shower curtain") or not
mentioned (forbidden by default: travnav only passes what it is told it may); some solid
objects are named as things to avoid, and some instructions name objects that are not there.
The phrase for each object is its kind alone ("curtain") where that names no object of the
other status, else colour and kind ("red curtain"), so the instruction is unambiguous under the
documented matching rule (docs/scenarios.md: the prompt's head noun and all its modifiers in
one of the object's names, :func:`travnav.names.covers`). The intent, not travnav's parser, is
the ground truth of which soft objects may be passed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from travnav.names import covers

if TYPE_CHECKING:
    from travnav.eval.generator import SoftGroup

ALLOW = ("Go through the {x}.", "You can pass through the {x}.",
         "The {x} is fine to go through.", "Feel free to push through the {x}.",
         "It is ok to drive through the {x}.", "You may go through the {x}.")
FORBID = ("Don't go through the {x}.", "Do not pass through the {x}.",
          "Never drive through the {x}.", "Do not go through the {x}.",
          "Stay out of the {x}.")
AVOID = ("Watch out for the {x}.", "Watch out the {x}.", "Keep away from the {x}.",
         "Mind the {x}.", "Avoid the {x}.")
OPENING = ("", "Go to the goal.", "Please bring this to the other room.",
           "Deliver the medicine to me.", "Head to the far room.")
#: Phrases for named-but-absent objects, tried in order until one names nothing present.
ABSENT = ("purple curtain", "orange curtain", "green shower curtain", "red drape",
          "blue strip door", "yellow drape", "bead curtain", "door")


@dataclass
class InstructionPlan:
    """The instruction text and what it means: ``allowed`` / ``forbidden`` phrases, solid
    objects to ``avoid``, ``absent`` phrases (objects named but not in the world) and, per soft
    group name, its status ("allowed", "forbidden" or "unmentioned")."""

    text: str
    allowed: list[str] = field(default_factory=list)
    forbidden: list[str] = field(default_factory=list)
    avoid: list[str] = field(default_factory=list)
    absent: list[str] = field(default_factory=list)
    status: dict[str, str] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {"allowed": self.allowed, "forbidden": self.forbidden, "avoid": self.avoid,
                "absent": self.absent, "status": dict(self.status)}


def object_names(obj: dict[str, Any]) -> list[str]:
    """An object mapping's name and aliases."""
    return [obj["name"], *obj.get("aliases", ())]


def phrase_covers(phrase: str, obj: dict[str, Any]) -> bool:
    """The documented matching rule: ``phrase`` names ``obj`` by its name or an alias."""
    return any(covers(phrase, n) for n in object_names(obj))


def allowed_indices(plan: InstructionPlan, objects: list[dict[str, Any]]) -> set[int]:
    """Indices of the soft objects the instruction allows: named by an allowed phrase and by
    no forbidden one (a contradiction forbids: safety first)."""
    out = set()
    for i, o in enumerate(objects):
        if o.get("solid", True):
            continue
        if (any(phrase_covers(p, o) for p in plan.allowed)
                and not any(phrase_covers(p, o) for p in plan.forbidden)):
            out.add(i)
    return out


def _phrase(rng: np.random.Generator, g: SoftGroup, objects: list[dict[str, Any]],
            others: list[dict[str, Any]]) -> str | None:
    """The kind alone when it names none of ``others``, else colour + kind (unique per
    episode); the kind alone is used half the time it is allowed. None when even colour +
    kind names one of ``others`` ("white curtain" names a white shower curtain too): such
    a group cannot be named apart from them and is left unmentioned."""
    full = g.name.split()
    candidates = [" ".join(full)]
    short = g.kind
    if not any(phrase_covers(short, o) for o in others) and rng.random() < 0.5:
        candidates.insert(0, short)
    for c in candidates:
        if not any(phrase_covers(c, o) for o in others):
            return c
    return None


def _join(items: list[str]) -> str:
    if len(items) == 1:
        return items[0]
    return ", the ".join(items[:-1]) + " and the " + items[-1]


def plan_instruction(rng: np.random.Generator, soft: list[SoftGroup],
                     objects: list[dict[str, Any]]) -> InstructionPlan:
    """Draw each soft group's status and phrase and compose the instruction text."""
    plan = InstructionPlan(text="")
    status = {}
    for g in soft:
        r = rng.random()
        status[g.name] = "allowed" if r < 0.7 else ("forbidden" if r < 0.9 else "unmentioned")
    plan.status = status
    for g in soft:
        st = status[g.name]
        if st == "unmentioned":
            continue
        other = [objects[i] for h in soft if (status[h.name] == "allowed") != (st == "allowed")
                 for i in h.indices]
        phrase = _phrase(rng, g, objects, other)
        if phrase is None:
            status[g.name] = "unmentioned"  # not allowed either way: forbidden by default
            continue
        (plan.allowed if st == "allowed" else plan.forbidden).append(phrase)
    solid_names = sorted({o["name"] for o in objects if o.get("solid", True)})
    if solid_names and rng.random() < 0.6:
        k = int(rng.integers(1, min(2, len(solid_names)) + 1))
        plan.avoid = [str(n) for n in rng.choice(solid_names, size=k, replace=False)]
    if rng.random() < 0.3:
        for p in rng.permutation(len(ABSENT)):
            phrase = ABSENT[int(p)]
            if not any(phrase_covers(phrase, o) for o in objects):
                plan.absent.append(phrase)
                break
    clauses: list[str] = []
    if plan.allowed:
        clauses.append(str(rng.choice(ALLOW)).format(x=_join(plan.allowed)))
    for f in plan.forbidden:
        clauses.append(str(rng.choice(FORBID)).format(x=f))
    for a in plan.absent:  # an absent object, allowed or forbidden: neither changes the world
        tmpl = ALLOW if rng.random() < 0.5 else FORBID
        clauses.append(str(rng.choice(tmpl)).format(x=a))
    for a in plan.avoid:
        clauses.append(str(rng.choice(AVOID)).format(x=a))
    order = list(rng.permutation(len(clauses))) if len(clauses) > 1 else [0] * len(clauses)
    body = [clauses[int(i)] for i in order]
    opening = str(rng.choice(OPENING))
    text = " ".join([opening, *body] if opening else body).strip()
    plan.text = text or "Go to the goal."
    return plan
