"""The goals a text may mean: every goal over what it names, each in one canonical sentence.

Over the mentioned objects O, places P and containers C the candidates are every delivery
(o to p), opening (c), being at (p), holding (o), and every group of two to four deliveries of
distinct objects of O, to one place of P or to several. A group holds every object the text
names by its own name ("the apple", "Coke can 1"), and any of those it names only by a shared
label ("a Coke can"): a group that left out a named object would not be what the text says,
and leaving those out keeps four deliveries to four places at 256 groups, not 608.

A goal that holds in the scenario's initial state, or a group with a delivery that does, is
left out: the world's events are goals that become true, so a sub-task with it would never
be done, and the drawn missions never deliver an object to where it starts. Each goal is
written with the first of the default phrasings of its kind
(:data:`core.truth.predicate_kinds.DEFAULT`), one sentence per goal, which the model compares
with the text.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from core.errors import UserError
from core.goal_grounding.mentions import Mentions, mentions
from core.scenario.model import At, Deliver, Goal, Holding, Open, Scenario
from core.truth.predicate_kinds import DEFAULT, listed, sentence
from core.world.goals import achieved
from core.world.state import initial_state

MAX_GROUP = 4
"""The most deliveries a group holds (the paper's granularity experiment goes to four)."""

MAX_CANDIDATES = 400
"""The most candidate goals one text is scored against; more means the text names so many
things at once that it should be several sub-tasks."""


@dataclass(frozen=True, slots=True)
class Candidate:
    """A goal the text may mean, and its canonical sentence."""

    goal: Goal
    sentence: str


def canonical_sentence(scenario: Scenario, goal: Goal) -> str:
    """``goal`` in the first default phrasing of its kind; a group's deliveries in the
    scenario's order of objects, so that one goal has one sentence."""
    if goal.all is not None:
        order = {o.id: i for i, o in enumerate(scenario.objects)}
        parts = sorted(
            (c for c in goal.conditions if isinstance(c, Deliver)), key=lambda d: order[d.object]
        )
        targets = {d.to for d in parts}
        names = [scenario.object(d.object).name for d in parts]
        if len(targets) == 1:
            place = scenario.location(parts[0].to).name
            return sentence(DEFAULT.group_one_place[0], objects=listed(names), place=place)
        deliveries = [
            f"{name} to {scenario.location(d.to).name}"
            for name, d in zip(names, parts, strict=True)
        ]
        return sentence(DEFAULT.group[0], deliveries=listed(deliveries))
    (condition,) = goal.conditions
    match condition:
        case Deliver(object=obj, to=to):
            return sentence(
                DEFAULT.deliver[0],
                object=scenario.object(obj).name,
                place=scenario.location(to).name,
            )
        case Open(container=container):
            return sentence(DEFAULT.open[0], container=scenario.container(container).name)
        case At(location=location):
            return sentence(DEFAULT.at[0], place=scenario.location(location).name)
        case Holding(object=obj):
            return sentence(DEFAULT.holding[0], object=scenario.object(obj).name)


def _groups(mentioned: Mentions) -> list[tuple[str, ...]]:
    """The sets of objects a group of ``mentioned`` may deliver, in the scenario's order."""
    named = set(mentioned.by_name)
    optional = [o for o in mentioned.objects if o not in named]
    found = []
    for extra in range(len(optional) + 1):
        for chosen in itertools.combinations(optional, extra):
            group = tuple(o for o in mentioned.objects if o in named or o in chosen)
            if 2 <= len(group) <= MAX_GROUP:
                found.append(group)
    return found


def candidates(scenario: Scenario, mentioned: Mentions) -> tuple[Candidate, ...]:
    """Every goal over ``mentioned`` that the initial state does not already satisfy; a
    :class:`UserError` when there is none, or more than :data:`MAX_CANDIDATES`."""
    objects, places = mentioned.objects, mentioned.places
    if len(mentioned.by_name) > MAX_GROUP:
        raise UserError(
            f"The sub-task names {len(mentioned.by_name)} objects, more than the {MAX_GROUP} "
            "deliveries a sub-task may group; give the others sub-tasks of their own."
        )
    groups = _groups(mentioned)
    count = sum(len(places) ** len(group) for group in groups)
    if count > MAX_CANDIDATES:
        raise UserError(
            f"The sub-task names {len(objects)} objects and {len(places)} places, which make "
            f"{count:,} groups of deliveries, more than the {MAX_CANDIDATES} a text is "
            "compared with; give each errand of a few objects a sub-task of its own."
        )
    goals = [
        *(Goal(deliver=Deliver(object=o, to=p)) for o in objects for p in places),
        *(
            Goal(
                all=tuple(
                    Goal(deliver=Deliver(object=o, to=p)) for o, p in zip(group, to, strict=True)
                )
            )
            for group in groups
            for to in itertools.product(places, repeat=len(group))
        ),
        *(Goal(open=Open(container=c)) for c in mentioned.containers),
        *(Goal(at=At(location=p)) for p in places),
        *(Goal(holding=Holding(object=o)) for o in objects),
    ]
    open_goals = [g for g in goals if not holds_at_start(scenario, g)]
    if not open_goals:
        raise UserError(
            "Everything the sub-task can mean holds already at the start (the objects it "
            "names are where it would take them, or the containers open), so it would never "
            "be done; name another object or place."
        )
    return tuple(Candidate(g, canonical_sentence(scenario, g)) for g in open_goals)


def candidates_of(scenario: Scenario, text: str) -> tuple[Candidate, ...]:
    """The candidate goals of ``text``: those over what it names (:func:`mentions`)."""
    return candidates(scenario, mentions(scenario, text))


def same_goal(a: Goal, b: Goal) -> bool:
    """Whether two goals hold in the same states: a group's deliveries in any order."""
    return (a.all is None) == (b.all is None) and set(a.conditions) == set(b.conditions)


def example_goal(scenario: Scenario) -> Goal | None:
    """A goal to show in an example of a sub-task: the first object delivered to the first
    place it is not at, else being at the first place the robot does not start at; None when
    the scenario can give neither."""
    goals = [
        *(
            Goal(deliver=Deliver(object=o.id, to=p.id))
            for o in scenario.objects[:1]
            for p in scenario.locations
        ),
        *(Goal(at=At(location=p.id)) for p in scenario.locations),
    ]
    return next((g for g in goals if not holds_at_start(scenario, g)), None)


def holds_at_start(scenario: Scenario, goal: Goal) -> bool:
    """Whether ``goal``, or a delivery of a group, holds in the initial state."""
    start = initial_state(scenario)
    parts = goal.all if goal.all is not None else (goal,)
    return any(achieved(part, start) for part in parts)
