"""What is left of a sub-task's goal, as the feedback that tells the model how far it got.

A goal of several parts (a group of deliveries, a delivery with an opening) holds once
every part holds, in any order; the decisions alone do not say how many parts are done, and
the adapted model lost count (it idled after the second of three deliveries). Templates that
have a ``progress`` part append this sentence after each step that changes which parts hold.
"""

from __future__ import annotations

from core.scenario.model import At, Condition, Deliver, Goal, Holding, Open, Scenario
from core.world.goals import holds
from core.world.state import SymbolicState


def progress(
    scenario: Scenario, goal: Goal, before: SymbolicState, after: SymbolicState
) -> str | None:
    """What is left of ``goal`` after a step that changed which of its parts hold ("Still
    to do: ...", or "The task is done."); None after a step that changed none."""
    parts = goal.conditions
    if [holds(c, before) for c in parts] == [holds(c, after) for c in parts]:
        return None
    left = [_part(scenario, c) for c in parts if not holds(c, after)]
    return "Still to do: " + "; ".join(left) + "." if left else "The task is done."


def _part(scenario: Scenario, condition: Condition) -> str:
    """One part of a goal in words: "the mug to the desk", "open the drawer"."""
    match condition:
        case Deliver(object=obj, to=to):
            return f"{scenario.object(obj).name} to {scenario.location(to).name}"
        case Open(container=container):
            return f"open {scenario.container(container).name}"
        case At(location=location):
            return f"be at {scenario.location(location).name}"
        case Holding(object=obj):
            return f"hold {scenario.object(obj).name}"
