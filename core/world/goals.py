"""Machine-checkable predicate goals, evaluated on a symbolic state."""

from __future__ import annotations

from core.scenario.model import At, Condition, Deliver, Goal, Holding, Open
from core.world.state import SymbolicState


def holds(condition: Condition, state: SymbolicState) -> bool:
    """Whether ``condition`` is true in ``state``.

    ``deliver`` means the object rests at the location (not held; inside a container there
    counts), ``open`` that the container is open, ``at`` that the robot is at the location,
    ``holding`` that the robot holds the object.
    """
    match condition:
        case Deliver(object=obj, to=to):
            place = state.place_of(obj)
            return place is not None and place.location == to
        case Open(container=container):
            return container in state.open
        case At(location=location):
            return state.robot == location
        case Holding(object=obj):
            return state.holding == obj


def achieved(goal: Goal, state: SymbolicState) -> bool:
    """Whether every condition of ``goal`` holds in ``state``."""
    return all(holds(condition, state) for condition in goal.conditions)
