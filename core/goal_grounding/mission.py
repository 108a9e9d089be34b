"""A mission whose free-text predicates got their goals, and the header's note of how."""

from __future__ import annotations

from collections.abc import Mapping

from core.goal_grounding.candidates import Candidate
from core.goal_grounding.grounder import GoalGrounding
from core.scenario.model import MAX_HORIZON, Goal, Mission, Predicate, Scenario
from core.session_header import GroundingNote


def grounded_predicate(scenario: Scenario, predicate: Predicate, goal: Goal) -> Predicate:
    """``predicate`` with ``goal``; a group of n deliveries gets n times the scenario's
    horizon (at most :data:`MAX_HORIZON`), as drawn groups do, unless the predicate sets its
    own."""
    horizon = predicate.horizon
    if horizon is None and goal.all is not None:
        horizon = min(MAX_HORIZON, scenario.horizon * len(goal.all))
    return Predicate(text=predicate.text, goal=goal, horizon=horizon)


def grounded_mission(
    scenario: Scenario, mission: Mission, texts: Mapping[str, str], goals: Mapping[str, Goal]
) -> Mission:
    """``mission`` with the predicates ``texts`` names given those texts (an operator's
    rewrite), and those ``goals`` names given those goals."""
    predicates = {}
    for name, predicate in mission.predicates.items():
        worded = (
            Predicate(text=texts[name], horizon=predicate.horizon) if name in texts else predicate
        )
        goal = goals.get(name)
        predicates[name] = worded if goal is None else grounded_predicate(scenario, worded, goal)
    return mission.model_copy(update={"predicates": predicates})


def grounding_note(
    name: str, grounding: GoalGrounding, chosen: Candidate, *, confirmed_by_flag: bool
) -> GroundingNote:
    """What the log header keeps of how predicate ``name`` got ``chosen``'s goal."""
    scores = grounding.scores
    return GroundingNote(
        predicate=name,
        text=scores.text,
        goal=chosen.goal,
        alpha=grounding.calibration.alpha,
        q_bar=grounding.calibration.q_bar,
        offered=tuple(scores.candidates[i].sentence for i in grounding.offered),
        confirmed="yes" if confirmed_by_flag else "operator",
    )
