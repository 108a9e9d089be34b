"""Every right decision along a mission's ground-truth plan, not only the canonical one.

A sub-task often has several shortest plans (a group's deliveries in any order, two cans of
the same kind); the canonical plan labels calibration, but a model that takes another
shortest plan is not wrong. Along the canonical plan's prompts, the right decisions at a step
are those that start a shortest plan of the sub-task from the state reached, within the
steps left; after the goal, remaining idle. The accuracy benchmark counts a top decision
among them as right beside the strict count, to tell orders from errors.
"""

from __future__ import annotations

from collections.abc import Mapping

from core.scenario.model import Mission, Predicate, Scenario
from core.truth.ground_truth import Feasibility, MissionTruth, subtask_truth
from core.truth.reachability import unreachable_locations
from core.world.decisions import Decision, idle
from core.world.state import SymbolicState, initial_state
from core.world.symbolic import attempt, events


def first_decisions(
    scenario: Scenario,
    predicates: Mapping[str, Predicate],
    state: SymbolicState,
    target: str,
    unsafe: frozenset[str],
    *,
    unreachable: frozenset[str],
    steps_left: int,
) -> frozenset[Decision]:
    """The decisions that start a shortest plan completing ``target`` from ``state`` within
    ``steps_left``, avoiding ``unsafe``; none when no plan fits (the paper's "multiple
    feasible plans": any of their first decisions is right)."""
    found = subtask_truth(
        scenario, predicates, state, target, unsafe, unreachable=unreachable, past_horizon=False
    )
    if found.status is not Feasibility.FEASIBLE or (found.length or 0) > steps_left:
        return frozenset()
    return frozenset(plan[0] for plan in found.plans if plan)


def right_decisions(
    scenario: Scenario,
    mission: Mission,
    truth: MissionTruth,
    *,
    cut: bool,
) -> tuple[frozenset[Decision], ...]:
    """The right decisions at each step of the prompted plans of ``truth``, in their order:
    each sub-task's plan padded to T, or ``cut`` at its goal (unpadded sub-tasks, and the
    whole-mission prompt, whose plan is the sub-tasks' back to back)."""
    blocked = unreachable_locations(scenario)
    state, right = initial_state(scenario), list[frozenset[Decision]]()
    for step in truth.steps:
        if not step.executed:
            continue
        target, unsafe = step.truth.target, step.truth.unsafe
        length = step.truth.length
        assert length is not None, "an executed sub-task has a plan length"
        plan = step.executed[:length] if cut else step.executed
        horizon = len(step.executed)
        done = False
        for k, decision in enumerate(plan):
            firsts = (
                frozenset({idle(scenario)})
                if done
                else first_decisions(
                    scenario,
                    mission.predicates,
                    state,
                    target,
                    unsafe,
                    unreachable=blocked,
                    steps_left=horizon - k,
                )
            )
            right.append(firsts | {decision})
            after = attempt(scenario, state, decision).state
            done = done or target in events(mission.predicates, state, after)
            state = after
    return tuple(right)
