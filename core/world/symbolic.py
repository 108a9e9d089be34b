"""The effect of every decision on the symbolic state, and the perception text it yields.

Applying a decision is a pure function, :func:`apply`: done, with the next state and the
perception text p(t) it produced, or blocked, with the reason its preconditions fail.
Whether the map lets the robot reach a place is a separate question
(:mod:`core.truth.reachability`, or the physical world at run time), so that the skill
effects stay the same everywhere.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

from core.scenario.model import Predicate, Scenario, Skill
from core.world.decisions import Decision
from core.world.goals import achieved
from core.world.outcome import Blocked, Done, Outcome
from core.world.state import Place, SymbolicState


def apply(scenario: Scenario, state: SymbolicState, decision: Decision) -> Outcome:
    """Apply ``decision`` to ``state`` (the map is assumed to let the robot through)."""
    match decision.skill:
        case Skill.GO_TO:
            return _go_to(scenario, state, _argument(decision))
        case Skill.PICK_UP:
            return _pick_up(scenario, state, _argument(decision))
        case Skill.PUT_DOWN:
            return _put_down(scenario, state)
        case Skill.OPEN:
            return _open(scenario, state, _argument(decision))
        case Skill.REMAIN_IDLE:
            return Done(state, "")


def attempt(scenario: Scenario, state: SymbolicState, decision: Decision) -> Done:
    """``decision`` as a world carries it out: applied, or, when its preconditions fail, a
    no-op whose perception is the reason (the robot tried and nothing changed)."""
    outcome = apply(scenario, state, decision)
    return outcome if isinstance(outcome, Done) else Done(state, outcome.reason)


def events(
    predicates: Mapping[str, Predicate], before: SymbolicState, after: SymbolicState
) -> frozenset[str]:
    """The predicates whose goal became true at this step: true after and not before.

    These are the letters that drive the mission's DFA. Predicates without a goal (judged
    by an operator) never appear.
    """
    return frozenset(
        name
        for name, predicate in predicates.items()
        if predicate.goal is not None
        and achieved(predicate.goal, after)
        and not achieved(predicate.goal, before)
    )


def where_is(scenario: Scenario, state: SymbolicState, obj: str) -> str:
    """A sentence saying where ``obj`` is now, e.g. "The pen is in the drawer.".

    A container at a place of another name says where it stands ("The ledger is in the
    mailbox at the mailroom."): the robot goes to places, and a prompt that named only the
    container left the model to guess which place holds it.
    """
    name = scenario.object(obj).name
    place = state.place_of(obj)
    if place is None:
        return f"The robot holds {name}."
    at = scenario.location(place.location).name
    if place.container is not None:
        container = scenario.container(place.container).name
        standing = "" if at == container else f" at {at}"
        return _capital(f"{name} is in {container}{standing}.")
    return _capital(f"{name} is at {at}.")


def _go_to(scenario: Scenario, state: SymbolicState, location: str) -> Outcome:
    here = [c.id for c in scenario.containers if c.location == location]
    after = replace(state, robot=location, sensed=state.sensed | frozenset(here))
    return Done(after, " ".join(_status(scenario, after, c) for c in here))


def _pick_up(scenario: Scenario, state: SymbolicState, obj: str) -> Outcome:
    name = scenario.object(obj).name
    if state.holding is not None:
        held = scenario.object(state.holding).name
        return Blocked(_capital(f"{held} is already in the gripper; put it down first."))
    place = state.place_of(obj)
    assert place is not None, "only the held object has no place"
    if place.location != state.robot:
        where = scenario.location(place.location).name
        return Blocked(_capital(f"{name} is at {where}; go there first."))
    if place.container is not None and place.container not in state.open:
        container = scenario.container(place.container).name
        return Blocked(_capital(f"{name} is inside {container}, which is closed; open it first."))
    return Done(replace(state, holding=obj, places=state._moved(obj, None)), "")


def _put_down(scenario: Scenario, state: SymbolicState) -> Outcome:
    if state.holding is None:
        return Blocked("The robot holds nothing to put down.")
    if state.robot is None:
        return Blocked("The robot is not at any location to put things down at.")
    places = state._moved(state.holding, Place(state.robot))
    return Done(replace(state, holding=None, places=places), "")


def _open(scenario: Scenario, state: SymbolicState, container: str) -> Outcome:
    spec = scenario.container(container)
    if state.robot != spec.location:
        where = scenario.location(spec.location).name
        return Blocked(_capital(f"{spec.name} is used from {where}; go there first."))
    after = replace(state, open=state.open | {container}, sensed=state.sensed | {container})
    if container in state.open:
        return Done(after, _capital(f"{spec.name} is already open."))
    return Done(after, _status(scenario, after, container))


def _status(scenario: Scenario, state: SymbolicState, container: str) -> str:
    name = scenario.container(container).name
    if container not in state.open:
        return _capital(f"{name} is closed.")
    inside = [
        scenario.object(obj).name
        for obj, place in state.places
        if place is not None and place.container == container
    ]
    if not inside:
        return _capital(f"{name} is open and empty.")
    listed = inside[0] if len(inside) == 1 else f"{', '.join(inside[:-1])} and {inside[-1]}"
    return _capital(f"{name} is open; inside it: {listed}.")


def _argument(decision: Decision) -> str:
    assert decision.argument is not None, f"{decision.skill} decisions name what they act on"
    return decision.argument


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]
