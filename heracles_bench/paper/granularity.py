"""Table 3's missions: one set of four deliveries, cut into predicates four ways.

The paper's phi_1 ... phi_4 deliver objects A, B, C and D in any order, with the deliveries
grouped into predicates 1+1+1+1, 2+1+1, 3+1 and 4: ``F pi_A & F pi_B & F pi_C & F pi_D``
up to ``F pi_ABCD``, where a grouped predicate holds once all of its deliveries are done.
The coarser the predicates, the less the symbolic planner decomposes and the more the LLM
must plan at once. A grouped predicate's sub-task gets T decisions per delivery in it, so
each formula has the same total horizon H = 4 T.
"""

from __future__ import annotations

import random
from collections.abc import Sequence

from core.scenario.model import Deliver, Goal, Mission, Predicate, Scenario

GROUPINGS: tuple[tuple[str, tuple[int, ...]], ...] = (
    ("phi_1", (1, 1, 1, 1)),
    ("phi_2", (2, 1, 1)),
    ("phi_3", (3, 1)),
    ("phi_4", (4,)),
)
"""The paper's four formulas: how many deliveries each of their predicates groups."""

Delivery = tuple[str, str]
"""An object id and the id of the location it must end up at."""


def deliveries(scenario: Scenario, n: int, seed: int) -> list[tuple[Delivery, ...]]:
    """``n`` draws of four distinct objects, each with a place other than where it starts."""
    drawn = []
    for index in range(n):
        rng = random.Random(f"{scenario.name}/granularity/{seed}/{index}")
        objects = rng.sample(list(scenario.objects), 4)
        drawn.append(
            tuple(
                (
                    obj.id,
                    rng.choice([loc.id for loc in scenario.locations if loc.id != obj.location]),
                )
                for obj in objects
            )
        )
    return drawn


def grouped_mission(
    scenario: Scenario, mission_id: str, todo: Sequence[Delivery], grouping: Sequence[int]
) -> Mission:
    """The mission ``F pi1 & ... & F pik`` whose ``pi<i>`` does the i-th group of ``todo``."""
    if sum(grouping) != len(todo):
        raise ValueError(f"grouping {tuple(grouping)} does not cover {len(todo)} deliveries")
    predicates: dict[str, Predicate] = {}
    start = 0
    for i, size in enumerate(grouping, start=1):
        group = todo[start : start + size]
        start += size
        goals = [Goal(deliver=Deliver(object=obj, to=to)) for obj, to in group]
        predicates[f"pi{i}"] = Predicate(
            text=_text(scenario, group),
            goal=goals[0] if size == 1 else Goal(all=tuple(goals)),
            horizon=scenario.horizon * size,
        )
    formula = " & ".join(f"F {name}" for name in predicates)
    return Mission(id=mission_id, formula=formula, predicates=predicates)


def _text(scenario: Scenario, group: Sequence[Delivery]) -> str:
    """E.g. "Deliver the apple to location A and the pen to the table, in any order"."""
    parts = [f"{scenario.object(obj).name} to {scenario.location(to).name}" for obj, to in group]
    if len(parts) == 1:
        return f"Deliver {parts[0]}"
    return f"Deliver {', '.join(parts[:-1])} and {parts[-1]}, in any order"
